//! Backlash crossing of the wheel-torque demand (both strategies alike).
//!
//! The driveline has backlash between the output shaft and the wheels:
//! when the wheel torque changes sign the flanks separate, cross the free
//! angle and meet again on the other side, a clunk that the jerk metric
//! sees. As in production driveline calibrations, the demand's rate of
//! change is limited while it is inside a band around zero, so the flanks
//! meet slowly; outside the band the demand passes unchanged.

use serde::{Deserialize, Serialize};

/// Parameters of the crossing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Half width of the band around zero wheel torque [N.m].
    pub t_zone: f64,
    /// Largest rate of the demand inside the band [N.m/s]; 0 off.
    pub rate: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { t_zone: 150.0, rate: 1000.0 }
    }
}

impl Params {
    pub fn validate(&self) -> Result<(), String> {
        crate::check_non_negative(&[("T_lash_zone", self.t_zone), ("dTdt_lash", self.rate)])
    }

    /// The demand [N.m] after the crossing limit, from the previous
    /// sample's `prev` toward the driver's `t_dem`, over `h` [s].
    #[inline]
    pub fn limit(&self, prev: f64, t_dem: f64, h: f64) -> f64 {
        let z = self.t_zone;
        let same_side_outside = prev.abs() >= z && t_dem.abs() >= z && prev.signum() == t_dem.signum();
        if self.rate <= 0.0 || same_side_outside {
            return t_dem;
        }
        // free up to the band's edge, at the limited rate inside it, free
        // again beyond its far edge
        let start = prev.clamp(-z, z);
        let step = self.rate * h;
        let moved = t_dem.clamp(start - step, start + step);
        if moved.abs() >= z {
            t_dem
        } else {
            moved
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_limited_only_near_zero() {
        let p = Params::default();
        let h = 0.01;
        // far from zero: passes
        assert_eq!(p.limit(500.0, 800.0, h), 800.0);
        // a jump from +400 to -400 N.m crosses at 1000 N.m/s inside the band
        let mut t = 400.0;
        let mut n = 0;
        while t > -400.0 {
            t = p.limit(t, -400.0, h);
            n += 1;
            assert!(n < 1000);
        }
        // at least 2*150/1000 s = 0.3 s spent crossing the band
        assert!(n as f64 * h >= 0.3, "{n}");
        let off = Params { rate: 0.0, ..p };
        assert_eq!(off.limit(400.0, -400.0, h), -400.0);
    }
}
