//! Jerk-limited wheel-torque path (both controllers alike; docs/design.md
//! section 4, "Torque path").
//!
//! The torque split works on a path of the driver's demand, not on the
//! demand itself:
//!
//! - its target is the demand within what the drive can deliver in the
//!   mode it is in (`controller::Controller::deliverable`): with S0 in
//!   neutral during a switch the TM alone, at its torque and power limit at
//!   the measured output-shaft speed; with the input side engaged the TM
//!   and the ISG at their limits, plus the engine's reported torque while
//!   the torques are redistributed;
//! - its rate is bounded by the pedal filter's `j_dem*m_eq*r_wheel` and the
//!   rate itself moves by at most that bound per `t_jerk_path` (a
//!   jerk-limited path: the vehicle's jerk rises and falls over
//!   `t_jerk_path` instead of stepping); it moves at the target's own rate
//!   plus `sqrt(2 a e)` toward it (a = rate bound / `t_jerk_path`, e the
//!   distance left), so it meets the target with the target's rate, and a
//!   target whose rate changes by less than `a` per second (the demand of
//!   ordinary driving) is followed exactly.
//!
//! A step of the demand's rate (a full-pedal tip-in through the pedal
//! filter) otherwise steps the jerk and excites the driveline's shuffle
//! mode (about 5 Hz on the realistic plant): the vehicle's jerk then
//! overshoots the filter's bound by about half. A rise of the rate over one
//! period of the mode, 0.2 s, leaves no oscillation of that mode behind (a
//! ramp input of one period's length to an undamped oscillator ends with
//! its response at rest). And a demand above what the TM can carry while S0
//! is in neutral reaches the TM's limit along the same path instead of
//! running into it (the wheel torque stops rising at the jerk bound, not in
//! one step), and leaves it along the same path when the input side takes
//! torque again.
//!
//! Off by default (`t_jerk_path` = 0: the split distributes the demand
//! within what the drive delivers, with no jerk limit, as before the path
//! existed). With 0.2 s the full-pedal tip-ins of data/cycles stay at
//! about 5.0-5.3 m/s^3 in both exchange orders (7.2-7.3 without), but the
//! path also acts at ordinary corners of the WLTC where the demand's rate
//! steps by more than a*h in one sample (launches from rest excepted),
//! and the WLTC's switch figures respond to any such change
//! chaotically (a crank's slip work moves with the angle the engine last
//! stopped at, `tests/closed_loop.rs`), and with 30 ms of bus latency each
//! way the worst WLTC switch under Jacobi rises from 13.8 to 22.3 m/s^3;
//! docs/design.md section 4 has the figures.

use serde::{Deserialize, Serialize};

/// Parameters of the path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Time [s] over which the path's rate may move through its whole
    /// range, 0 to the rate bound (0: no path, the demand passes as it is).
    pub t_jerk: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the jerk-limited wheel-torque path: default, name, value reference, unit,
    /// bounds, variability and description; the struct's `Default`.
    pub TorquePathTable: Params + Default {
        // off by default (see the module docs); 0.2 s is one period of the
        // realistic plant's 5 Hz shuffle mode
        t_jerk = 0.0, real("t_jerk_path", 249, "s", 0.0, 5.0).tunable(),
            "wheel-torque path of both controllers: the path's rate moves from 0 to the pedal filter's bound \
            j_dem*m_eq*r_wheel in no less than this (0.2: one period of the realistic plant's 5 Hz shuffle mode), \
            and the path brakes its rate to meet its target, the demand within what the drive delivers in its mode \
            (TM alone while S0 is in neutral); 0 (default): the demand within that limit, no jerk limit";
    }
}

impl Params {
    pub fn validate(&self) -> Result<(), String> {
        if !(self.t_jerk >= 0.0 && self.t_jerk.is_finite()) {
            return Err(format!("parameter t_jerk_path must be >= 0 (got {})", self.t_jerk));
        }
        Ok(())
    }
}

/// State of the path.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Path value [N.m] (wheel torque).
    pub t: f64,
    /// Its rate [N.m/s].
    pub rate: f64,
    /// The target of the previous sample [N.m].
    #[serde(default)]
    pub target_prev: f64,
    /// The path differs from its target (see [`State::update`]).
    #[serde(default)]
    pub active: bool,
    /// False until the first sample.
    pub started: bool,
}

impl State {
    /// One sample of length `h` [s]: the driver's `demand` [N.m] within
    /// what the drive delivers, `target` [N.m] (at most `demand`), with the
    /// rate bound `rate_max` [N.m/s]; returns the path's value.
    ///
    /// The path acts while the target runs into the rate bound (the pedal
    /// filter of `driver.rs` is active: a tip-in or tip-out) or lies below
    /// the demand (the drive delivers less), and until it has met the
    /// target again; otherwise it is the target (ordinary driving, whose
    /// demand the pedal filter passes, is not touched).
    pub fn update(&mut self, p: &Params, target: f64, demand: f64, rate_max: f64, h: f64) -> f64 {
        let r_target = (target - self.target_prev) / h;
        self.target_prev = target;
        // from zero down the demand passes as it is: braking and holding
        // (the soft stop of driver.rs shapes them; a lag there would leave
        // deceleration for the hold to cut off at rest), and the way up
        // from there to traction (the backlash crossing of lash.rs, after
        // the path, sets the rate through zero)
        let braking = self.t <= 0.0;
        if !self.started || p.t_jerk <= 0.0 || rate_max <= 0.0 || !target.is_finite() || braking {
            self.reset(target);
            return target;
        }
        let a = rate_max / p.t_jerk;
        let limited = target < demand - LIMIT_TOL_NM;
        // the target's rate moves faster than the path's may (or beyond the
        // bound): the jerk limit acts
        let at_bound = r_target.abs() >= rate_max * (1.0 - 1e-9) || (r_target - self.rate).abs() > a * h;
        if !self.active && !limited && !at_bound {
            self.t = target;
            self.rate = r_target;
            return target;
        }
        self.active = true;
        // the rate that still stops on the target braking at a (sampled: a
        // rate r braked by a*h per sample covers r^2/(2a) + r*h/2), within
        // the bound and no faster than the distance left in one sample
        let e = target - self.t;
        let brake = a * ((0.25 * h * h + 2.0 * e.abs() / a).sqrt() - 0.5 * h);
        let r_des = brake.min(rate_max).min(e.abs() / h).copysign(e);
        let rate_before = self.rate;
        self.rate += (r_des - self.rate).clamp(-a * h, a * h);
        self.t += self.rate * h;
        // met: on the target, and its rate within one sample's change
        let met = (target - self.t).abs() <= MET_TOL_NM && (rate_before - r_target).abs() <= a * h;
        if met && !limited && !at_bound {
            self.active = false;
            self.t = target;
            self.rate = r_target;
        }
        self.t
    }

    /// Start the path at `t` [N.m] with no rate (initialization).
    pub fn reset(&mut self, t: f64) {
        *self = State { t, rate: 0.0, target_prev: t, active: false, started: true };
    }
}

/// The target counts as below the demand (the drive's limit acts) by more
/// than this [N.m].
const LIMIT_TOL_NM: f64 = 1e-6;
/// The path has met its target within this [N.m] (a step of this size in
/// one sample is about 0.5 m/s^3 for 10 ms on a 2-tonne car).
const MET_TOL_NM: f64 = 3.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// A step of the target: the rate rises and falls at no more than the
    /// bound per t_jerk, never exceeds the bound, and the path settles on
    /// the target without overshoot.
    /// The realistic plant's setting (one shuffle period).
    const ON: Params = Params { t_jerk: 0.2 };

    #[test]
    fn step_is_met_along_a_jerk_limited_path() {
        let p = ON;
        let (h, r_max) = (0.01, 3600.0);
        let mut s = State::default();
        s.reset(0.0);
        let (mut prev_rate, mut worst_dr, mut worst_r, mut top) = (0.0, 0.0f64, 0.0f64, 0.0f64);
        for _ in 0..300 {
            let t = s.update(&p, 1500.0, 1500.0, r_max, h);
            worst_dr = worst_dr.max((s.rate - prev_rate).abs() / h);
            worst_r = worst_r.max(s.rate.abs());
            top = top.max(t);
            prev_rate = s.rate;
        }
        assert!(worst_dr <= r_max / p.t_jerk * (1.0 + 1e-9), "{worst_dr}");
        assert!(worst_r <= r_max * (1.0 + 1e-9), "{worst_r}");
        assert!(top <= 1500.0 + 1.0, "overshoot to {top}");
        assert!((s.t - 1500.0).abs() < 1.0, "{}", s.t);
    }

    /// A target that falls below the path (a limit that drops) is met
    /// from above the same way; t_jerk = 0 passes the target through.
    #[test]
    fn falling_target_and_off() {
        let p = ON;
        let mut s = State::default();
        s.reset(2700.0);
        let mut low = f64::INFINITY;
        for _ in 0..200 {
            low = low.min(s.update(&p, 1800.0, 2700.0, 3600.0, 0.01));
        }
        assert!(low >= 1800.0 - 1.0 && (s.t - 1800.0).abs() < 1.0, "{low} {}", s.t);
        let off = Params { t_jerk: 0.0 };
        assert_eq!(s.update(&off, 123.0, 123.0, 3600.0, 0.01), 123.0);
    }
}
