//! Backlash crossing of the wheel-torque demand (both strategies alike).
//!
//! The driveline has backlash between the output shaft and the wheels:
//! when the wheel torque changes sign the flanks separate, cross the free
//! angle and meet again on the other side, a clunk that the jerk metric
//! sees. As in production driveline calibrations, the demand's rate of
//! change is limited while it is inside a band around zero, so the flanks
//! meet slowly, and after it leaves the band until it has caught up with
//! the driver's; otherwise the demand passes unchanged.

use serde::{Deserialize, Serialize};

/// Parameters of the crossing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Half width of the band around zero wheel torque [N.m].
    pub t_zone: f64,
    /// Largest rate of the demand inside the band [N.m/s]; 0 off.
    pub rate: f64,
    /// Largest rate at which the limited demand catches up with the
    /// driver's after leaving the band [N.m/s].
    #[serde(default = "default_rate_exit")]
    pub rate_exit: f64,
}

fn default_rate_exit() -> f64 {
    3000.0
}

impl Default for Params {
    fn default() -> Self {
        // 1000 N.m/s: the 1 deg free angle is crossed in about 70 ms; slower
        // crossings (600 N.m/s) meet the flanks more gently but hold the
        // demand back long enough to leave the +-2 km/h speed band at the
        // WLTC's quick brake-to-throttle transitions; 3000 N.m/s after the
        // band: the flanks are in contact again
        Params { t_zone: 150.0, rate: 1000.0, rate_exit: default_rate_exit() }
    }
}

/// Whether the limited demand still lags the driver's after the band.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub lagging: bool,
}

impl Params {
    /// The demand [N.m] after the crossing limit, from the previous
    /// sample's `prev` toward the driver's `t_dem`, over `h` [s].
    #[inline]
    pub fn limit(&self, st: &mut State, prev: f64, t_dem: f64, h: f64) -> f64 {
        let z = self.t_zone;
        let same_side_outside = prev.abs() >= z && t_dem.abs() >= z && prev.signum() == t_dem.signum();
        if self.rate <= 0.0 || (same_side_outside && !st.lagging) {
            st.lagging = false;
            return t_dem;
        }
        // free up to the band's edge, at the limited rate inside it, then at
        // the exit rate beyond its far edge until the driver's demand is
        // reached (a step there would knock the flanks that have just met)
        let start = if same_side_outside { prev } else { prev.clamp(-z, z) };
        let step = if same_side_outside { self.rate_exit } else { self.rate } * h;
        let moved = t_dem.clamp(start - step, start + step);
        st.lagging = moved != t_dem;
        moved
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
        assert_eq!(p.limit(&mut State::default(), 500.0, 800.0, h), 800.0);
        // a jump from +400 to -400 N.m crosses at 1000 N.m/s inside the band
        let mut t = 400.0;
        let mut n = 0;
        let mut st = State::default();
        while t > -400.0 {
            let next = p.limit(&mut st, t, -400.0, h);
            // free down to the band's edge, then never more than rate*h a
            // sample inside it and rate_exit*h beyond the far edge (no step
            // onto the flanks)
            if t <= p.t_zone {
                let max = if t <= -p.t_zone { p.rate_exit } else { p.rate };
                assert!(t - next <= max * h + 1e-9, "{t} -> {next}");
            }
            t = next;
            n += 1;
            assert!(n < 1000);
        }
        assert!(!st.lagging);
        assert_eq!(p.limit(&mut st, t, -420.0, h), -420.0, "caught up: passes again");
        // at least 2*150/1000 s = 0.3 s spent crossing the band
        assert!(n as f64 * h >= 0.3, "{n}");
        let off = Params { rate: 0.0, ..p };
        assert_eq!(off.limit(&mut State::default(), 400.0, -400.0, h), -400.0);
    }
}
