//! Han's active disturbance rejection control (paper Section 3.2, Figures 7-8;
//! docs/design.md section 4): tracking differentiator (TD) with `fhan`, third-order
//! nonlinear extended state observer (ESO) with `fal`, nonlinear state error
//! feedback (NLSEF), `u = (u0 - z3)/b0`.
//!
//! The controlled quantity here is the speed difference across the
//! synchronizer, `y = dw2 = w_in - ig*w_out` [rad/s], which is first order in
//! the ISG torque: `dy/dt = (i1*T_isg - T_c)/I2 - ig*dw_out/dt`. The paper uses
//! the classical *second-order* ADRC on this first-order object; its ESO model
//! `y'' = z3 + b0*u` is consistent with `b0 = i1/I2` [rad/s^2 per N.m] when the
//! control `u` is the ISG torque *rate* [N.m/s]: the caller integrates `u` into
//! the torque command (see `strategy/coordinated/mod.rs`). The integrator gives the loop
//! integral action against the clutch torque, and `z2` estimates `dy/dt`, so
//! `(i1*T_isg - I2*z2)` estimates the clutch torque without reading it.
//!
//! The ADRC runs at the 10 ms sample (the plant input is held over the
//! communication step and the measurement is refreshed only once per step,
//! so internal substeps would only integrate a staircase measurement). The
//! ESO gains come from an observer bandwidth (see `Params::default`), not
//! from Han's step-size formulas. With `t_delay` > 0 the observer is fed the
//! control of that long ago (the measurement is that much behind the
//! control's effect: bus latency both ways, the MCU's dead time and lag)
//! and the feedback acts on the observer's state predicted forward through
//! the controls still in flight.

use super::profiles::PAPER;
use serde::{Deserialize, Serialize};

/// sign with sign(0) = 0.
#[inline]
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Han's time-optimal synthesis function (paper eq. for fhan; docs/design.md section 4):
/// d = r*h0; d0 = h0*d; y = x1 + h0*x2; a0 = sqrt(d^2 + 8*r*|y|);
/// a = x2 + (a0 - d)/2*sign(y) if |y| > d0 else x2 + y/h0;
/// fhan = -r*sign(a) if |a| > d else -r*a/d.
#[inline]
pub fn fhan(x1: f64, x2: f64, r: f64, h0: f64) -> f64 {
    let d = r * h0;
    let d0 = h0 * d;
    let y = x1 + h0 * x2;
    let a0 = (d * d + 8.0 * r * y.abs()).sqrt();
    let a = if y.abs() > d0 { x2 + 0.5 * (a0 - d) * sgn(y) } else { x2 + y / h0 };
    if a.abs() > d {
        -r * sgn(a)
    } else {
        -r * a / d
    }
}

/// Han's nonlinear gain function (paper eq. for fal):
/// e/delta^(1-alpha) if |e| <= delta else |e|^alpha*sign(e).
#[inline]
pub fn fal(e: f64, alpha: f64, delta: f64) -> f64 {
    if e.abs() <= delta {
        e / delta.powf(1.0 - alpha)
    } else {
        e.abs().powf(alpha) * sgn(e)
    }
}

/// ADRC parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// TD speed factor r [units of y per s^2].
    pub r: f64,
    /// TD / fhan filter factor h0 [s] (paper: about 6 sampling intervals;
    /// default 3, see `Default`).
    pub h0: f64,
    /// ESO gains (Han for h = 0.01 s: 1/h, 1/(1.6 h^1.5), 2/(8.6 h^2.2)).
    pub beta01: f64,
    pub beta02: f64,
    pub beta03: f64,
    /// ESO linear-segment length [units of y].
    pub delta_eso: f64,
    /// NLSEF gains on e1 and e2.
    pub beta1: f64,
    pub beta2: f64,
    /// NLSEF exponents (0 < a1 < 1 < a2).
    pub a1: f64,
    pub a2: f64,
    /// NLSEF linear-segment length [units of y].
    pub delta: f64,
    /// Plant gain b0 [d2y/dt2 per unit of u].
    pub b0: f64,
    /// Loop delay the observer compensates [s] (whole samples, at most
    /// `MAX_DELAY_SAMPLES`): the measurement is this much behind the
    /// control's effect (bus latency both ways, actuator dead time and lag).
    /// The ESO is fed the control of that many samples ago, so its model
    /// matches the delayed measurement, and the feedback acts on the state
    /// predicted forward through the controls still in the pipeline (a
    /// predictor on the ESO's own model). 0: the classical ADRC.
    #[serde(default)]
    pub t_delay: f64,
}

/// Largest loop delay the observer compensates, in samples.
pub const MAX_DELAY_SAMPLES: usize = 16;

/// Sample period the ADRC's defaults are designed for [s].
const H_DESIGN_S: f64 = 0.01;
/// Observer bandwidth of the default ESO gains [rad/s]: in the linear
/// segment |e| <= delta_eso = 1 rad/s the gains are 3 w_o, 3 w_o^2, w_o^3.
/// Han's h-based gains (1/h, 1/(1.6 h^1.5), 2/(8.6 h^2.2) = 100, 625, 5843
/// for h = 0.01 s) assume unit-scale errors; with the tens of rad/s of this
/// loop they make the observer several times too slow.
const W_O_RAD_S: f64 = 40.0;

fmi_layer::parameter_table! {
    /// The FMI parameters of the ISG's ADRC: default, name, value reference, unit, bounds, variability and
    /// description; the struct's `Default`.
    pub AdrcTable: Params + Default {
        // TD: r = 5000 rad/s^3 and h0 = 3 h. Near the setpoint fhan is linear
        // and the TD a critically damped filter of time constant h0; with the
        // paper's h0 = 6 h (60 ms) that tail alone takes about 0.26 s to
        // bring the locked input shaft from 37 rad/s below ig*w_out to the
        // 20 r/min engagement window of S0, most of stage 4. With h0 = 3 h the
        // tail is halved while the ISG torque that is still accelerating the
        // shaft when S0 engages stays small (a faster approach, h0 = 2 h with
        // larger r, engages S0 with tens of N.m on the ISG and jerks the car);
        // r = 5000 bounds the TD's peak rate, about sqrt(r*|dw2|) = 430
        // rad/s^2 from 37 rad/s, i.e. about 73 N.m of ISG torque on the
        // locked shaft (limit 150 N.m).
        r = 5000.0, real("adrc_r", 210, "rad/s3", 1.0, 10000000.0).tunable(),
            "ADRC TD speed factor r";
        h0 = 3.0 * H_DESIGN_S, real("adrc_h0", 211, "s", 0.0001, 1.0).tunable().preset(PAPER, 6.0 * H_DESIGN_S),
            "ADRC TD filter factor h0 (3 Ts: halves the stage-4 synchronization tail of the paper's 6 Ts)";
        beta01 = 3.0 * W_O_RAD_S, real("adrc_beta01", 212, "1/s", 0.0, 10000.0).tunable(),
            "ESO gain beta01 (3 w_o, w_o = 40 rad/s)";
        beta02 = 3.0 * W_O_RAD_S * W_O_RAD_S, real("adrc_beta02", 213, "", 0.0, 10000000.0).tunable(),
            "ESO gain beta02 (3 w_o^2)";
        beta03 = W_O_RAD_S * W_O_RAD_S * W_O_RAD_S, real("adrc_beta03", 214, "", 0.0, 1000000000.0).tunable(),
            "ESO gain beta03 (w_o^3)";
        delta_eso = 1.0, real("adrc_delta_eso", 215, "rad/s", 1e-06, 100.0).tunable(),
            "ESO fal linear segment";
        beta1 = 200.0, real("adrc_beta1", 216, "", 0.0, 100000.0).tunable(),
            "NLSEF gain on e1";
        beta2 = 25.0, real("adrc_beta2", 217, "", 0.0, 100000.0).tunable(),
            "NLSEF gain on e2";
        a1 = 0.75, real("adrc_a1", 218, "", 0.0, 1.0).tunable(),
            "NLSEF exponent a1 (0 < a1 < 1)";
        a2 = 1.25, real("adrc_a2", 219, "", 1.0, 10.0).tunable(),
            "NLSEF exponent a2 (> 1)";
        delta = 1.0, real("adrc_delta", 220, "rad/s", 1e-06, 100.0).tunable(),
            "NLSEF fal linear segment";
        // the ISG on the input shaft with C0 open: i1/I2 of the controller's driveline
        b0 = {
            let dl = crate::driveline::Params::default();
            dl.i1 / dl.inertia_2
        },
            real("adrc_b0", 221, "rad/s2/N.m", 0.001, 10000.0).tunable(),
            "ADRC b0 with C0 open: i1/I2";
        // the realistic plant's loop (bus both ways, MCU dead time and lag)
        t_delay = 0.03, real("adrc_t_delay", 245, "s", 0.0, 1.0).tunable().preset(PAPER, 0.0),
            "loop delay the ADRC's observer compensates (whole samples, at most 16): the ESO is fed the control of \
                that \
            long ago and the feedback acts on the state predicted through the controls since; 0: the classical ADRC";
    }
}

impl Params {
    pub fn validate(&self) -> Result<(), String> {
        let pos = [
            ("adrc_r", self.r),
            ("adrc_h0", self.h0),
            ("adrc_beta01", self.beta01),
            ("adrc_beta02", self.beta02),
            ("adrc_beta03", self.beta03),
            ("adrc_delta_eso", self.delta_eso),
            ("adrc_delta", self.delta),
            ("adrc_b0", self.b0),
        ];
        for (n, v) in pos {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("parameter {n} must be > 0 (got {v})"));
            }
        }
        if !(self.a1 > 0.0 && self.a1 < 1.0 && self.a2 > 1.0) {
            return Err("ADRC exponents need 0 < adrc_a1 < 1 < adrc_a2".into());
        }
        if !(self.t_delay >= 0.0 && self.t_delay.is_finite()) {
            return Err(format!("parameter adrc_t_delay must be >= 0 (got {})", self.t_delay));
        }
        Ok(())
    }

    /// The loop delay in whole samples of `h` [s].
    #[inline]
    pub fn delay_samples(&self, h: f64) -> usize {
        ((self.t_delay / h).round() as usize).min(MAX_DELAY_SAMPLES)
    }
}

/// Tracking differentiator state: v1 tracks the setpoint, v2 its rate.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Td {
    pub v1: f64,
    pub v2: f64,
}

impl Td {
    /// One TD step (paper: v1 += h*v2; v2 += h*fhan(v1 - v, v2, r, h0)).
    #[inline]
    pub fn update(&mut self, setpoint: f64, r: f64, h0: f64, h: f64) {
        let f = fhan(self.v1 - setpoint, self.v2, r, h0);
        self.v1 += h * self.v2;
        self.v2 += h * f;
    }
}

/// Extended state observer: z1 ~ y, z2 ~ dy/dt, z3 ~ total disturbance.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Eso {
    pub z1: f64,
    pub z2: f64,
    pub z3: f64,
}

impl Eso {
    /// One ESO step with measurement `y` and the control `u` applied over
    /// the coming step (paper's ESO equations).
    #[inline]
    pub fn update(&mut self, p: &Params, y: f64, u: f64, h: f64) {
        let e = self.z1 - y;
        let z1 = self.z1 + h * (self.z2 - p.beta01 * e);
        let z2 = self.z2 + h * (self.z3 - p.beta02 * fal(e, 0.5, p.delta_eso) + p.b0 * u);
        let z3 = self.z3 - h * p.beta03 * fal(e, 0.25, p.delta_eso);
        self.z1 = z1;
        self.z2 = z2;
        self.z3 = z3;
    }
}

/// ADRC state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub td: Td,
    pub eso: Eso,
    /// Last NLSEF output u0.
    pub u0: f64,
    /// Controls applied but not yet seen in the measurement, oldest first
    /// (`n_pipe` of them; see `Params::t_delay`).
    #[serde(default)]
    pub pipe: [f64; MAX_DELAY_SAMPLES],
    #[serde(default)]
    pub n_pipe: usize,
}

impl State {
    /// Start from measurement `y` with rate estimate `dy` (bumpless).
    pub fn reset(&mut self, y: f64, dy: f64) {
        *self = State { td: Td { v1: y, v2: dy }, eso: Eso { z1: y, z2: dy, z3: 0.0 }, ..Default::default() };
    }

    /// The observer's state carried forward through the controls still in
    /// the pipeline: (y, dy/dt) at the time the newest of them acts.
    #[inline]
    pub fn predicted(&self, p: &Params, h: f64) -> (f64, f64) {
        let (mut z1, mut z2) = (self.eso.z1, self.eso.z2);
        for &u in &self.pipe[..self.n_pipe] {
            z1 += h * z2;
            z2 += h * (self.eso.z3 + p.b0 * u);
        }
        (z1, z2)
    }

    /// TD and NLSEF for this sample: returns the raw control
    /// `u = (u0 - z3)/b0` from the current observer state. The caller applies
    /// (possibly limited) `u_applied` and then calls [`State::observe`].
    pub fn control(&mut self, p: &Params, setpoint: f64, h: f64) -> f64 {
        self.td.update(setpoint, p.r, p.h0, h);
        let (z1, z2) = self.predicted(p, h);
        let e1 = self.td.v1 - z1;
        let e2 = self.td.v2 - z2;
        self.u0 = p.beta1 * fal(e1, p.a1, p.delta) + p.beta2 * fal(e2, p.a2, p.delta);
        (self.u0 - self.eso.z3) / p.b0
    }

    /// ESO step with measurement `y` and the control actually applied:
    /// the control enters the pipeline and the ESO is fed the one that
    /// leaves it (the control of `t_delay` ago; with no delay, this one).
    #[inline]
    pub fn observe(&mut self, p: &Params, y: f64, u_applied: f64, h: f64) {
        let n = p.delay_samples(h);
        let mut u_eso = u_applied;
        if n > 0 {
            if self.n_pipe < n {
                // filling after a reset: the ESO sees no control yet
                self.pipe[self.n_pipe] = u_applied;
                self.n_pipe += 1;
                u_eso = 0.0;
            } else {
                u_eso = self.pipe[0];
                self.pipe.copy_within(1..n, 0);
                self.pipe[n - 1] = u_applied;
            }
        }
        self.eso.update(p, y, u_eso, h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fal_hand_values() {
        // |e| <= delta: e/delta^(1-alpha): 0.05/0.1^0.5 = 0.158113883
        assert!((fal(0.05, 0.5, 0.1) - 0.158_113_883_008_418_97).abs() < 1e-12);
        // |e| > delta: |e|^alpha*sign(e): 4^0.5 = 2, (-16)^0.25 -> -2
        assert!((fal(4.0, 0.5, 0.1) - 2.0).abs() < 1e-12);
        assert!((fal(-16.0, 0.25, 0.1) + 2.0).abs() < 1e-12);
        assert_eq!(fal(0.0, 0.5, 0.1), 0.0);
        // continuity at delta
        assert!((fal(0.1, 0.5, 0.1) - 0.1f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn fhan_hand_values() {
        // r = 10, h0 = 0.1: d = 1, d0 = 0.1.
        // x1 = 1, x2 = 0: y = 1 > d0, a0 = sqrt(1 + 80) = 9, a = (9-1)/2 = 4 > d
        // -> -r*sign(a) = -10
        assert!((fhan(1.0, 0.0, 10.0, 0.1) + 10.0).abs() < 1e-12);
        // x1 = 0.05, x2 = 0: y = 0.05 <= d0, a = y/h0 = 0.5 <= d
        // -> -r*a/d = -5
        assert!((fhan(0.05, 0.0, 10.0, 0.1) + 5.0).abs() < 1e-12);
        // x1 = 0, x2 = -0.3: y = -0.03, a = -0.3 + -0.3 = -0.6 -> +6
        assert!((fhan(0.0, -0.3, 10.0, 0.1) - 6.0).abs() < 1e-12);
        assert_eq!(fhan(0.0, 0.0, 10.0, 0.1), 0.0);
    }

    #[test]
    fn td_tracks_a_step_without_overshoot() {
        let mut td = Td::default();
        let (r, h) = (100.0, 0.01);
        let mut max: f64 = 0.0;
        for _ in 0..300 {
            td.update(1.0, r, 6.0 * h, h);
            max = max.max(td.v1);
        }
        assert!((td.v1 - 1.0).abs() < 1e-3, "v1 = {}", td.v1);
        assert!(max <= 1.0 + 1e-3, "overshoot {max}");
        assert!(td.v2.abs() < 1e-2);
    }

    /// First-order plant dy/dt = b*T + d with T = integral of u, as the ISG
    /// speed loop: the ESO with b0 = b tracks y and dy/dt, so the step
    /// disturbance is recovered as d_est = z2 - b*T, and the loop rejects it.
    #[test]
    fn eso_recovers_a_step_disturbance_on_a_first_order_plant() {
        // the classical ADRC: this plant has no loop delay
        let p = Params { t_delay: 0.0, ..Params::default() };
        let h = 0.01;
        let b = p.b0;
        let mut s = State::default();
        let (mut y, mut torque) = (0.0f64, 0.0f64);
        let mut d_est = 0.0;
        let mut y_max: f64 = 0.0;
        for k in 0..300 {
            let d = if k >= 50 { -500.0 } else { 0.0 }; // rad/s^2, like 58 N.m of clutch torque on I2
            let u = s.control(&p, 0.0, h).clamp(-20_000.0, 20_000.0);
            s.observe(&p, y, u, h);
            torque += h * u;
            // plant over one step (fine substeps)
            for _ in 0..10 {
                y += h / 10.0 * (b * torque + d);
            }
            d_est = s.eso.z2 - b * torque;
            if k > 50 {
                y_max = y_max.max(y.abs());
            }
        }
        assert!((d_est + 500.0).abs() < 5.0, "disturbance estimate {d_est}");
        assert!(y.abs() < 0.05, "y not regulated: {y}");
        // torque settles at the compensating value d/b
        assert!((torque - 500.0 / b).abs() < 1.0, "torque {torque}");
        // an instantaneous 58 N.m step: about 19 rad/s peak, recovered in 0.3 s
        assert!(y_max < 25.0, "peak deviation {y_max}");
    }
}
