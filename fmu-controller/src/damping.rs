//! Active driveline damping on the TM, shared by both strategies (a
//! feature of neither strategy as the paper defines them, so both get it
//! alike, with the same parameters).
//!
//! From S0 engagement in an E-to-H switch (stage 6) until `t_hold` into
//! hybrid drive (linear fade over the last half) the TM adds
//! `-k*(w_out/i0 - v_veh/r_wheel)/(i2*i0)`, a damper on the half-shaft
//! twist rate (the shuffle mode) built from measured speeds only, led by
//! `t_lead` (extrapolation by the backward difference) to offset the loop
//! delay, and limited to `t_max`.
//!
//! Off by default (`k` = 0): designed for a loop that answers within the
//! same step it damps the shuffle, but with the bus latency and the MCU's
//! response of the realistic plant its phase is wrong beyond about 20 ms of
//! extra command delay and it sustains the oscillation it should damp; the
//! TM fill from the engine model (`engine_model.rs`) keeps the handover
//! from exciting the shuffle in the first place. The README reports both
//! controllers with and without it.

use serde::{Deserialize, Serialize};

/// Damper parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Damping at the wheel side [N.m.s/rad]; 0 off.
    pub k: f64,
    /// Phase lead of the twist-rate signal [s].
    pub t_lead: f64,
    /// Time in hybrid drive after an E-to-H switch with damping on [s].
    pub t_hold: f64,
    /// Limit of the damping torque at the TM shaft [N.m].
    pub t_max: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the active driveline damping: default, name, value reference, unit, bounds,
    /// variability and description; the struct's `Default`.
    pub DampingTable: Params + Default {
        k = 0.0, real("k_ad", 182, "N.m.s/rad", 0.0, 10000.0).tunable(),
            "active driveline damping on the TM, both strategies alike (wheel side): T_tm += -k_ad*(w_out/i0 - \
            v_veh/r_wheel)/(i2*i0) from S0 engagement in stage 6 until t_ad_hold into hybrid; 0 off (default: designed \
            for no loop delay it sustains the shuffle beyond about 20 ms of extra command delay)";
        t_lead = 0.02, real("t_ad_lead", 183, "s", 0.0, 1.0).tunable(),
            "phase lead of the active damping signal (extrapolation of the twist rate by its backward difference)";
        t_hold = 1.5, real("t_ad_hold", 184, "s", 0.0, 10.0).tunable(),
            "active damping stays on this long in hybrid after an E-to-H switch (linear fade over the last half)";
        t_max = 30.0, real("T_ad_max", 185, "N.m", 0.0, 500.0).tunable(),
            "limit of the active damping torque at the TM shaft";
    }
}

/// Damper state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Twist rate of the previous sample [rad/s].
    pub tw_prev: f64,
    /// Armed by an E-to-H switch (stage 6 and the hold after it).
    pub on: bool,
}

impl State {
    /// Damping torque [N.m] at the TM shaft with weight `w` (0..1) for the
    /// measured twist rate `tw` = w_out/i0 - v_veh/r_wheel [rad/s]; `ratio`
    /// = i2*i0 from the TM to the wheels.
    pub fn torque(&mut self, p: &Params, tw: f64, ratio: f64, w: f64, h: f64) -> f64 {
        let tw_prev = if self.on { self.tw_prev } else { tw };
        self.tw_prev = tw;
        self.on = true;
        let tw_lead = tw + p.t_lead * (tw - tw_prev) / h;
        (-w * p.k * tw_lead / ratio).clamp(-p.t_max, p.t_max)
    }

    /// Weight of the damping `t` [s] into hybrid drive: 1 over the first
    /// half of `t_hold`, fading linearly to 0 at its end; `None` once over.
    pub fn hold_weight(&self, p: &Params, t: f64) -> Option<f64> {
        if !self.on || p.k <= 0.0 || t >= p.t_hold {
            None
        } else {
            Some((2.0 * (p.t_hold - t) / p.t_hold).min(1.0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposes_the_twist_rate_and_fades() {
        let p = Params { k: 500.0, ..Params::default() };
        let mut s = State::default();
        let t = s.torque(&p, 0.1, 8.0, 1.0, 0.01);
        assert!((t + 500.0 * 0.1 / 8.0).abs() < 1e-12, "{t}");
        assert_eq!(s.hold_weight(&p, 0.5), Some(1.0));
        assert!((s.hold_weight(&p, 1.125).unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(s.hold_weight(&p, 1.5), None);
        let off = Params::default();
        assert_eq!(s.hold_weight(&off, 0.1), None);
    }
}
