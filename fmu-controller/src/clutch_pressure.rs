//! Clutch C0 engagement pressure (paper Section 3.3, Figure 9b): a low
//! pressure (10 % of p_max) while the engine is cranked, raised once the
//! engine fires and the speeds across C0 converge; zero to open.
//!
//! The command moves toward a target fraction of p_max with a rate limit
//! (infinite rate = step). The capacity estimate `mu*p*A*R_c*N` (paper
//! eq. for T_c) is model knowledge used for feedforward only; the controller
//! never reads the plant's clutch torque.

use crate::driveline::rate_limit;
use serde::{Deserialize, Serialize};

/// Clutch parameters known to the controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Maximum pressure p_max [Pa].
    pub p_max: f64,
    /// Dynamic friction coefficient [-].
    pub mu: f64,
    /// Piston area [m^2].
    pub area: f64,
    /// Mean friction radius [m].
    pub radius: f64,
    /// Number of friction surfaces [-].
    pub n_surf: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { p_max: 1.2e6, mu: 0.12, area: 8e-3, radius: 0.085, n_surf: 6.0 }
    }
}

impl Params {
    pub fn validate(&self) -> Result<(), String> {
        for (n, v) in [("p_clutch_max", self.p_max), ("mu_clutch", self.mu), ("A_clutch", self.area), ("R_clutch", self.radius), ("N_clutch", self.n_surf)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("parameter {n} must be > 0 (got {v})"));
            }
        }
        Ok(())
    }

    /// Estimated slip torque capacity [N.m] at pressure `p` [Pa].
    #[inline]
    pub fn capacity(&self, p: f64) -> f64 {
        self.mu * p.max(0.0) * self.area * self.radius * self.n_surf
    }
}

/// Pressure command state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Pressure command [Pa].
    pub p_cmd: f64,
}

impl State {
    /// Move the command toward `frac` of p_max at `rate_frac` [1/s] of p_max
    /// per second (use f64::INFINITY for a step). Returns the command [Pa].
    #[inline]
    pub fn update(&mut self, p: &Params, frac: f64, rate_frac: f64, h: f64) -> f64 {
        let target = frac.clamp(0.0, 1.0) * p.p_max;
        self.p_cmd = if rate_frac.is_finite() { rate_limit(self.p_cmd, target, rate_frac * p.p_max, h) } else { target };
        self.p_cmd
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_percent_gives_about_58_nm() {
        let p = Params::default();
        let c = p.capacity(0.1 * p.p_max);
        assert!((c - 58.75).abs() < 0.01, "{c}");
    }

    #[test]
    fn ramps_and_steps() {
        let p = Params::default();
        let mut s = State::default();
        assert_eq!(s.update(&p, 0.1, f64::INFINITY, 0.01), 0.1 * p.p_max);
        // ramp at 1 p_max/s: 0.01 p_max per 10 ms
        let v = s.update(&p, 1.0, 1.0, 0.01);
        assert!((v - 0.11 * p.p_max).abs() < 1e-6);
        assert_eq!(s.update(&p, 0.0, f64::INFINITY, 0.01), 0.0);
    }
}
