//! Driver model: follows the cycle's target speed and produces the
//! wheel-torque demand `T_dem` (paper Section 3.4, "driver model" block of
//! Figure 11; docs/design.md section 4).
//!
//! 1. Reference: the 1 Hz WLTC trace is piecewise linear; chasing its corners
//!    makes jerk unrelated to the mode switch. The target slope is estimated by
//!    a backward difference, low-passed (`tau_slope_s`), and used as a lead
//!    (`t_lead_s` times the slope) into a critically damped second-order filter
//!    with time constant `tau_ref_s`:
//!    `v_ref'' = (v_target + t_lead*a_slope - v_ref - 2*tau*v_ref')/tau^2`.
//!    With `t_lead = 2*tau` a ramp is followed without lag.
//! 2. Demand: `T_dem = r*(m_eq*a_ref + F_road(v_ref)) + Kp*(v_ref - v) + I`,
//!    with the integral clamped (anti-windup).
//! 3. Soft stop (as drivers and production "soft stop" functions end a
//!    stop): while the target falls to rest, the reference's deceleration
//!    is held within `a >= -sqrt(2 j_stop v_ref)` (taken at the step's end
//!    speed), the path on which a
//!    deceleration falling at the constant jerk `j_stop` reaches zero just
//!    as the speed does; the car comes to rest with no deceleration left
//!    for the brake's static hold to cut off. The same bound holds the
//!    braking demand at the measured speed (the car may reach rest before
//!    its reference). At rest the holding torque builds at `HOLD_RATE_NM_S`.

use serde::{Deserialize, Serialize};

/// Gravitational acceleration [m/s^2].
const G_MS2: f64 = 9.81;
/// Speed [m/s] below which the rolling resistance of the road-load model
/// fades to zero (no resistance at rest), and below which the reference
/// speed counts as standstill.
const V_ROLL_FADE_MS: f64 = 0.05;
/// Target speed [m/s] that counts as a stop.
const V_TARGET_STOP_MS: f64 = 1e-3;
/// Rate [N.m/s] at which the holding brake demand builds once at rest
/// (300 N.m in 0.2 s: the car is already held by the deceleration's brake).
pub const HOLD_RATE_NM_S: f64 = 1500.0;
/// Reference speed [m/s] at which a soft stop counts as come to rest (the
/// reference's deceleration there is sqrt(2 j_stop v), 0.02 m/s^2 at
/// j_stop = 2 m/s^3).
const V_REF_REST_SOFT_MS: f64 = 1e-4;

/// Driver parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Reference filter time constant [s] (critically damped, two poles).
    pub tau_ref_s: f64,
    /// Low-pass time constant of the target-slope estimate [s].
    pub tau_slope_s: f64,
    /// Lead time applied to the target slope [s] (2*tau_ref: no ramp lag).
    pub t_lead_s: f64,
    /// Proportional gain on speed error [N.m per m/s] (wheel torque).
    pub kp: f64,
    /// Integral gain [N.m per m] (wheel torque per integrated m/s error).
    pub ki: f64,
    /// Integral clamp [N.m].
    pub t_int_max: f64,
    /// Equivalent vehicle mass for the inertia feedforward [kg]
    /// (m plus rotating inertias reflected to the wheel).
    pub m_eq_kg: f64,
    /// Vehicle mass for the rolling-resistance feedforward [kg].
    pub m_kg: f64,
    /// Wheel rolling radius [m].
    pub r_wheel_m: f64,
    /// Rolling-resistance coefficient [-].
    pub f_roll: f64,
    /// Drag coefficient times frontal area [m^2].
    pub cda_m2: f64,
    /// Air density [kg/m^3].
    pub rho_air: f64,
    /// Holding brake torque demanded at standstill [N.m] (>= 0).
    pub t_hold: f64,
    /// Soft-stop jerk [m/s^3]: the rate at which the reference's
    /// deceleration fades to zero at the end of a stop (0: off).
    #[serde(default)]
    pub j_stop: f64,
    /// Tip-in / tip-out jerk [m/s^3]: the demand moves by at most
    /// `j_dem * m_eq * r_wheel` N.m/s (a production pedal filter; a
    /// full-pedal tip-in otherwise asks about 10 m/s^3 of the car whatever
    /// the mode). 0: off.
    #[serde(default)]
    pub j_dem: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the driver model: default, name, value reference, unit, bounds, variability
    /// and description; the struct's `Default`.
    pub DriverTable: Params + Default {
        tau_ref_s = 0.35, real("tau_ref", 120, "s", 0.01, 10.0).tunable(),
            "driver reference filter time constant (critically damped)";
        tau_slope_s = 0.2, real("tau_slope", 121, "s", 0.001, 10.0).tunable(),
            "low-pass of the target slope estimate";
        t_lead_s = 0.7, real("t_lead", 122, "s", 0.0, 10.0).tunable(),
            "lead on the target slope (2*tau_ref: no ramp lag)";
        kp = 700.0, real("kp_drv", 123, "N.m.s/m", 0.0, 100000.0).tunable(),
            "driver speed PI proportional gain (wheel torque)";
        ki = 350.0, real("ki_drv", 124, "N.m/m", 0.0, 100000.0).tunable(),
            "driver speed PI integral gain (wheel torque)";
        t_int_max = 600.0, real("T_int_max_drv", 125, "N.m", 0.0, 10000.0).tunable(),
            "driver integral clamp";
        // 1889 kg + wheels 4.48/r^2 (33 kg) + output side 0.223*i0^2/r^2
        // (25 kg) + input side in gear 1 (about 30 kg).
        m_eq_kg = 1975.0, real("m_eq", 126, "kg", 100.0, 100000.0).tunable(),
            "equivalent mass of the inertia feedforward";
        m_kg = 1889.0, real("m_veh", 127, "kg", 100.0, 100000.0).tunable(),
            "vehicle mass for the road-load feedforward (paper Table 2)";
        r_wheel_m = 0.371, real("r_wheel", 128, "m", 0.1, 2.0),
            "wheel radius (paper Table 2)";
        f_roll = 0.014, real("f_roll", 129, "", 0.0, 0.5).tunable(),
            "rolling resistance coefficient (paper Table 2)";
        cda_m2 = 0.395 * 2.705, real("CdA", 130, "m2", 0.0, 20.0).tunable(),
            "drag coefficient times frontal area (paper Table 2)";
        rho_air = 1.2, real("rho_air", 131, "kg/m3", 0.5, 2.0).tunable(),
            "air density";
        t_hold = 300.0, real("T_hold", 132, "N.m", 0.0, 10000.0).tunable(),
            "holding brake torque at standstill";
        // a comfort bound of the jerk (docs/design.md 5b, 2.5 m/s^3) with
        // margin for the brake's lag; the reference then lags the trace's
        // steepest stop (1.5 m/s^2) by at most a^2 / (2 j) = 0.56 m/s
        j_stop = 2.0, real("j_stop", 133, "m/s3", 0.0, 100.0).tunable(),
            "soft-stop jerk: the deceleration of a stop fades to zero at rest at this rate, on the reference and at \
                the \
            measured speed (0: off)";
        // the demand's own jerk below the paper's coordinated worst
        // switch (5.39 m/s^3), so no mode is asked for more
        j_dem = 5.0, real("j_dem", 248, "m/s3", 0.0, 1000.0).tunable(),
            "tip-in / tip-out jerk: the driver's demand moves by at most j_dem*m_eq*r_wheel N.m/s (pedal filter; 0: \
            off)";
    }
}

impl Params {
    pub fn validate(&self) -> Result<(), String> {
        let pos = [
            ("tau_ref", self.tau_ref_s),
            ("tau_slope", self.tau_slope_s),
            ("m_eq", self.m_eq_kg),
            ("m_veh", self.m_kg),
            ("r_wheel", self.r_wheel_m),
        ];
        for (n, v) in pos {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("parameter {n} must be > 0 (got {v})"));
            }
        }
        if self.kp < 0.0 || self.ki < 0.0 || self.t_int_max < 0.0 || self.t_lead_s < 0.0 {
            return Err("driver gains, t_lead and T_int_max must be >= 0".into());
        }
        for (n, v) in [("j_stop", self.j_stop), ("j_dem", self.j_dem)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("parameter {n} must be >= 0 (got {v})"));
            }
        }
        Ok(())
    }

    /// Road-load force [N] at speed `v` [m/s] (flat road).
    #[inline]
    pub fn road_load(&self, v: f64) -> f64 {
        let full = self.m_kg * G_MS2 * self.f_roll;
        let roll = if v > V_ROLL_FADE_MS { full } else { full * (v / V_ROLL_FADE_MS).max(0.0) };
        roll + 0.5 * self.rho_air * self.cda_m2 * v * v.abs()
    }
}

/// Driver state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Smoothed reference speed [m/s].
    pub v_ref: f64,
    /// Reference acceleration [m/s^2].
    pub a_ref: f64,
    /// Low-passed target slope [m/s^2].
    pub a_slope: f64,
    /// Previous target sample [m/s].
    pub v_target_prev: f64,
    /// Integral term [N.m].
    pub t_int: f64,
    /// Holding brake demand built up at rest [N.m] (>= 0).
    #[serde(default)]
    pub t_hold_now: f64,
    /// True while at rest (the hold applies).
    #[serde(default)]
    pub at_rest: bool,
    /// The demand of the previous sample [N.m].
    #[serde(default)]
    pub t_dem_prev: f64,
    /// False until the first sample.
    pub started: bool,
}

/// Driver output of one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Output {
    /// Wheel-torque demand [N.m].
    pub t_dem: f64,
    /// Feedforward part [N.m].
    pub t_ff: f64,
}

impl State {
    /// Reset to the vehicle speed `v` [m/s].
    pub fn reset(&mut self, v_target: f64, v: f64) {
        *self = State {
            v_ref: v.max(0.0),
            a_ref: 0.0,
            a_slope: 0.0,
            v_target_prev: v_target,
            t_int: 0.0,
            t_hold_now: 0.0,
            at_rest: false,
            t_dem_prev: 0.0,
            started: true,
        };
    }

    /// One sample of length `h` [s]: target `v_target` [m/s], measured speed
    /// `v` [m/s]; returns the wheel-torque demand.
    pub fn update(&mut self, p: &Params, h: f64, v_target: f64, v: f64) -> Output {
        if !self.started {
            self.reset(v_target, v);
        }
        // target slope (backward difference, low-passed)
        let slope = (v_target - self.v_target_prev) / h;
        self.v_target_prev = v_target;
        self.a_slope += (h / (p.tau_slope_s + h)) * (slope - self.a_slope);
        // critically damped second-order reference with lead
        let u = v_target + p.t_lead_s * self.a_slope;
        let tau = p.tau_ref_s;
        let jerk = (u - self.v_ref - 2.0 * tau * self.a_ref) / (tau * tau);
        self.a_ref += h * jerk;
        // soft stop: the deceleration fades to zero as the speed does, on the
        // path a = -sqrt(2 j v) taken at the step's end speed v + h a (the
        // negative root of a^2 = 2 j (v + h a): no overshoot of rest)
        let soft_stop = p.j_stop > 0.0 && u <= self.v_ref && self.a_ref < 0.0;
        if soft_stop {
            let (j, v) = (p.j_stop, self.v_ref.max(0.0));
            self.a_ref = self.a_ref.max(j * h - (j * j * h * h + 2.0 * j * v).sqrt());
        }
        self.v_ref += h * self.a_ref;
        if self.v_ref <= 0.0 {
            self.v_ref = 0.0;
            self.a_ref = self.a_ref.max(0.0);
        }
        let v_rest = if p.j_stop > 0.0 { V_REF_REST_SOFT_MS } else { V_ROLL_FADE_MS };
        let standstill = v_target <= V_TARGET_STOP_MS && self.v_ref < v_rest;
        if standstill {
            self.v_ref = 0.0;
            self.a_ref = 0.0;
            self.t_int = 0.0;
            if !self.at_rest {
                // the hold takes over from the braking demand of the stop
                self.at_rest = true;
                self.t_hold_now = (-self.t_dem_prev).clamp(0.0, p.t_hold.max(0.0));
            }
            let step = HOLD_RATE_NM_S * h;
            self.t_hold_now += (p.t_hold - self.t_hold_now).clamp(-step, step);
            self.t_dem_prev = -self.t_hold_now;
            return Output { t_dem: -self.t_hold_now, t_ff: 0.0 };
        }
        self.at_rest = false;
        let t_ff = p.r_wheel_m * (p.m_eq_kg * self.a_ref + p.road_load(self.v_ref));
        let e = self.v_ref - v;
        self.t_int = (self.t_int + h * p.ki * e).clamp(-p.t_int_max, p.t_int_max);
        let mut t_dem = t_ff + p.kp * e + self.t_int;
        if soft_stop {
            // the car's own speed: whatever the reference, the braking left at
            // the measured speed v is at most the soft-stop deceleration
            // sqrt(2 j v) (less what the road load decelerates by itself)
            let a_max = (2.0 * p.j_stop * v.max(0.0)).sqrt();
            t_dem = t_dem.max(-p.r_wheel_m * (p.m_eq_kg * a_max - p.road_load(v.max(0.0))).max(0.0));
        }
        if p.j_dem > 0.0 {
            // pedal filter: the demand's rate bounded by the jerk j_dem of the
            // equivalent mass
            let step = p.j_dem * p.m_eq_kg * p.r_wheel_m * h;
            t_dem = t_dem.clamp(self.t_dem_prev - step, self.t_dem_prev + step);
        }
        self.t_dem_prev = t_dem;
        Output { t_dem, t_ff }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Point-mass vehicle: m*dv/dt = T/r - F_road.
    fn run_ramp(p: &Params, accel: f64, t_end: f64) -> (f64, f64) {
        let h = 0.01;
        let m = 1975.0;
        let mut s = State::default();
        let mut v = 0.0;
        let mut max_err: f64 = 0.0;
        let mut t = 0.0;
        while t < t_end {
            let target = if t < 1.0 { 0.0 } else { accel * (t - 1.0) };
            let o = s.update(p, h, target, v);
            let f = (o.t_dem / p.r_wheel_m - p.road_load(v)).max(if v > 0.0 { f64::NEG_INFINITY } else { 0.0 });
            v = (v + h * f / m).max(0.0);
            t += h;
            if t > 3.0 {
                max_err = max_err.max((v - accel * (t - 1.0)).abs());
            }
        }
        (v, max_err)
    }

    #[test]
    fn follows_a_ramp_on_a_point_mass() {
        let p = Params::default();
        let (v, err) = run_ramp(&p, 1.5, 12.0);
        assert!((v - 16.5).abs() < 0.1, "v = {v}");
        // well inside the regulation's +-2 km/h
        assert!(err * 3.6 < 0.3, "max error {} km/h", err * 3.6);
    }

    #[test]
    fn reference_is_smooth_at_a_corner() {
        let p = Params::default();
        let mut s = State::default();
        let h = 0.01;
        let mut a_prev = 0.0;
        let mut jmax: f64 = 0.0;
        for k in 0..500 {
            let t = k as f64 * h;
            let target = if t < 1.0 { 0.0 } else { 1.0 * (t - 1.0) };
            s.update(&p, h, target, s.v_ref);
            jmax = jmax.max(((s.a_ref - a_prev) / h).abs());
            a_prev = s.a_ref;
        }
        assert!(jmax < 4.0, "reference jerk {jmax}");
        assert!((s.a_ref - 1.0).abs() < 0.02);
    }

    #[test]
    fn standstill_holds_the_brake() {
        let p = Params::default();
        let mut s = State::default();
        // from rest with no braking before: the hold builds at HOLD_RATE_NM_S
        let mut o = s.update(&p, 0.01, 0.0, 0.0);
        assert!((o.t_dem + HOLD_RATE_NM_S * 0.01).abs() < 1e-9, "{}", o.t_dem);
        for _ in 0..100 {
            o = s.update(&p, 0.01, 0.0, 0.0);
        }
        assert_eq!(o.t_dem, -p.t_hold);
    }

    /// A stop at 1.5 m/s^2 on the target: the reference's deceleration
    /// falls at no more than about j_stop at the end and is zero at rest.
    #[test]
    fn soft_stop_ends_the_deceleration_at_rest() {
        let p = Params::default();
        let mut s = State::default();
        let h = 0.01;
        let (mut a_prev, mut jmax, mut t_rest) = (0.0, 0.0f64, None);
        for k in 0..1500 {
            let t = k as f64 * h;
            let target = if t < 1.0 { 10.0 } else { (10.0 - 1.5 * (t - 1.0)).max(0.0) };
            s.update(&p, h, target, s.v_ref);
            if t > 6.0 {
                jmax = jmax.max(((s.a_ref - a_prev) / h).abs());
            }
            a_prev = s.a_ref;
            if s.v_ref == 0.0 && t_rest.is_none() {
                t_rest = Some(t);
                assert!(s.a_ref.abs() < 0.05, "deceleration left at rest: {}", s.a_ref);
            }
        }
        assert!(jmax < 2.0 * p.j_stop, "soft-stop jerk {jmax}");
        // the reference reaches rest within a second of the target (7.67 s)
        assert!(t_rest.unwrap() < 7.67 + 1.0, "{t_rest:?}");
    }

    /// A target that jumps by 30 km/h (a full-pedal tip-in): the demand
    /// rises at no more than j_dem*m_eq*r_wheel, and without the filter
    /// (j_dem = 0) it would rise faster.
    #[test]
    fn tip_in_demand_rate_is_bounded() {
        let rate = |p: &Params| {
            let mut s = State::default();
            let h = 0.01;
            s.reset(10.0, 10.0);
            let mut prev = s.update(p, h, 10.0, 10.0).t_dem;
            let mut worst: f64 = 0.0;
            for _ in 0..100 {
                let t = s.update(p, h, 10.0 + 30.0 / 3.6, 10.0).t_dem;
                worst = worst.max((t - prev).abs() / h);
                prev = t;
            }
            worst
        };
        let p = Params::default();
        let bound = p.j_dem * p.m_eq_kg * p.r_wheel_m;
        assert!(rate(&p) <= bound * (1.0 + 1e-9), "{} > {bound} N.m/s", rate(&p));
        assert!(rate(&Params { j_dem: 0.0, ..p }) > 2.0 * bound);
    }
}
