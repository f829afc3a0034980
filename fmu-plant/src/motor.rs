//! ISG (P2, on the AMT input shaft through i1) and TM (P3, on the output
//! shaft through i2): torque follows the request with a first-order lag and
//! stays inside the torque / power / speed envelope (paper Table 1 for the
//! torque and speed limits; power limits are assumptions, see the params).

use crate::actuator::{lag_step, RPM};
use serde::{Deserialize, Serialize};

/// Electric machine parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorParams {
    /// Maximum torque at the motor shaft [N.m].
    pub t_max: f64,
    /// Maximum mechanical power [W] (motoring and generating).
    pub p_max: f64,
    /// Maximum speed [r/min]; above it the torque is zero.
    pub n_max: f64,
    /// Torque response time constant [s].
    pub tau: f64,
}

impl MotorParams {
    /// Torque limit [N.m] at motor speed `w` [rad/s]:
    /// min(t_max, p_max/|w|), zero above n_max.
    #[inline]
    pub fn torque_limit(&self, w: f64) -> f64 {
        let wa = w.abs();
        if wa > self.n_max * RPM {
            0.0
        } else if wa * self.t_max > self.p_max {
            self.p_max / wa
        } else {
            self.t_max
        }
    }
}

/// Electric machine state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MotorState {
    /// Torque delivered at the motor shaft [N.m].
    pub t: f64,
}

impl MotorState {
    /// Advance the torque lag over `h` [s] toward the request `t_req` [N.m]
    /// at motor speed `w` [rad/s]; returns the delivered torque [N.m].
    #[inline]
    pub fn update(&mut self, p: &MotorParams, t_req: f64, w: f64, h: f64) -> f64 {
        let lim = p.torque_limit(w);
        let target = t_req.clamp(-lim, lim);
        self.t = lag_step(self.t, target, p.tau, h).clamp(-lim, lim);
        self.t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tm() -> MotorParams {
        MotorParams { t_max: 225.0, p_max: 130e3, n_max: 12000.0, tau: 0.01 }
    }

    #[test]
    fn envelope_torque_power_speed() {
        let p = tm();
        assert_eq!(p.torque_limit(100.0), 225.0);
        let w = 8000.0 * RPM;
        assert!((p.torque_limit(w) - 130e3 / w).abs() < 1e-9);
        assert_eq!(p.torque_limit(12001.0 * RPM), 0.0);
    }

    #[test]
    fn lag_reaches_request_in_a_few_time_constants() {
        let p = tm();
        let mut s = MotorState::default();
        let mut t = 0.0;
        for _ in 0..10 {
            t = s.update(&p, 100.0, 50.0, 1e-3);
        }
        // after one time constant about 63 % (backward Euler: a bit less)
        assert!(t > 55.0 && t < 66.0, "{t}");
        for _ in 0..300 {
            t = s.update(&p, 400.0, 50.0, 1e-3);
        }
        assert!((t - 225.0).abs() < 1e-6);
    }
}
