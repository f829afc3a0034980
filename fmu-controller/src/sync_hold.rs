//! Input-shaft speed hold while S0 engages (both strategies alike: the
//! coordinated E-to-H switch and every shift).
//!
//! Once the ISG has brought the slip across S0 inside the `dn_s0` window
//! the sleeve travels, the cone closes what remains and the dog engages.
//! The ISG then holds the torque that lets the input side follow the
//! output shaft with nothing across S0 (`driveline::Params::isg_hold_torque`),
//! but the shaft arrives in the window still accelerating relative to the
//! output shaft, and an open hold lets it drift through the window: the
//! cone then closes tens of r/min against the output shaft and kicks the
//! half shafts into their shuffle. A proportional term on the slip keeps it
//! near zero during the sleeve travel:
//!
//! T_isg = T_hold - k * (w_in - ig*w_out),
//!
//! with `k` set from the loop delay, not fitted: the loop ISG torque ->
//! input-side inertia `J` (I2, plus I1 with C0 locked) -> measured slip is an
//! integrator `i1*k/(J*s)` with dead time `t_loop`; it crosses over at
//! `w_c = i1*k/J`, where the dead time costs `w_c*t_loop` of phase, so a
//! phase margin `pm` gives `w_c = (pi/2 - pm)/t_loop` and
//! `k = w_c*J/i1` (for the realistic plant's 40 ms and 45 deg, about
//! 20 rad/s: 3.4 N.m per rad/s with C0 locked, 1.4 with it open). The
//! online loop-delay estimate's offset from nominal lengthens or shortens
//! `t_loop` (to no less than half of it).

use serde::{Deserialize, Serialize};

/// Loop timing and margin of the hold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Delay from the speed sample to the ISG torque [s]: measurement and
    /// command latency, MCU dead time and lag, half a sample of hold.
    pub t_loop: f64,
    /// Phase margin of the speed loop [deg]; 90 turns the feedback off.
    pub pm_deg: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the input-shaft speed hold while S0 engages: default, name, value reference,
    /// unit, bounds, variability and description; the struct's `Default`.
    pub SyncHoldTable: Params + Default {
        // 10 ms CAN in + 10 ms CAN out + 5 ms MCU dead time + 10 ms MCU lag
        // + 5 ms (half the 10 ms sample)
        t_loop = 0.04, real("t_sync_hold_loop", 196, "s", 0.001, 1.0).tunable(),
            "S0 engagement: delay of the ISG speed hold's loop from the speed sample to the ISG torque (10 ms CAN in + \
            10 ms CAN out + 5 ms MCU dead time + 10 ms MCU lag + half a sample); with pm_sync_hold it sets the gain of \
            the slip feedback";
        pm_deg = 45.0, real("pm_sync_hold", 197, "deg", 0.0, 90.0).tunable(),
            "S0 engagement: phase margin of the ISG speed hold (slip feedback on top of the torque that passes nothing \
            across S0, gain (90 deg - pm)/t_sync_hold_loop * J_in/i1); 90 turns the feedback off";
    }
}

impl Params {
    /// Feedback gain [N.m per rad/s of slip] at the ISG shaft for the
    /// input-side inertia `j_in` [kg.m2], ISG ratio `i1` and the loop
    /// delay's offset `t_offset` [s] from `t_loop` (the online estimate's).
    #[inline]
    pub fn gain(&self, j_in: f64, i1: f64, t_offset: f64) -> f64 {
        let w_c = (90.0 - self.pm_deg).to_radians() / (self.t_loop + t_offset).max(0.5 * self.t_loop);
        w_c * j_in / i1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The crossover follows the margin and the delay; a longer loop gets a
    /// proportionally smaller gain; 90 deg is off.
    #[test]
    fn gain_from_delay_and_margin() {
        let p = Params::default();
        let k = p.gain(0.28, 1.644, 0.0);
        assert!((k * 1.644 / 0.28 - std::f64::consts::FRAC_PI_4 / 0.04).abs() < 1e-9, "{k}");
        assert!((p.gain(0.28, 1.644, 0.04) - 0.5 * k).abs() < 1e-12);
        assert!((p.gain(0.28, 1.644, -0.1) - 2.0 * k).abs() < 1e-12, "at most twice the gain for a fast loop");
        assert_eq!(Params { pm_deg: 90.0, ..p }.gain(0.28, 1.644, 0.0), 0.0);
    }
}
