//! Backlash crossing of the wheel-torque demand (both strategies alike).
//!
//! The driveline has backlash between the output shaft and the wheels:
//! when the wheel torque changes sign the flanks separate, cross the free
//! angle and meet again on the other side, a clunk that the jerk metric
//! sees. As in production driveline calibrations, the demand's rate of
//! change is limited while it is inside a band around zero, so the flanks
//! meet slowly, and after it leaves the band until it has caught up with
//! the driver's; otherwise the demand passes unchanged.
//!
//! On a falling crossing (tip-out, braking) the inner stage, the part of
//! the band just below zero, is crossed more slowly still: the delivered
//! torque lags the demand (actuator lags, the engine's drag with C0
//! locked), so the flanks separate after the demand has passed zero and
//! travel while it goes on below; the less torque builds up over the free
//! angle, the slower they meet. And the rate limit rises to the exit rate
//! along a ramp, not in a step, and the catch-up after the band slows down
//! along the same ramp as it reaches the driver's demand: a step in the
//! rate is a step in the jerk, which excites the driveline's shuffle (about
//! 5 Hz) just after the flanks have met.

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
    /// Depth of the inner stage below zero on a falling crossing [N.m]
    /// (the demand in [-t_inner, 0] while it falls); 0 off.
    #[serde(default = "default_t_inner")]
    pub t_inner: f64,
    /// Largest rate of the demand in the inner stage [N.m/s] (at most
    /// `rate`).
    #[serde(default = "default_rate_inner")]
    pub rate_inner: f64,
    /// Time [s] over which the rate limit would rise from `rate` to
    /// `rate_exit`: a higher limit is reached at no more than
    /// (rate_exit - rate)/t_ramp [N.m/s^2], and the catch-up after the band
    /// slows down at that rate as it nears the driver's demand; 0 steps.
    #[serde(default = "default_t_ramp")]
    pub t_ramp: f64,
}

fn default_t_inner() -> f64 {
    150.0
}

fn default_rate_inner() -> f64 {
    350.0
}

fn default_t_ramp() -> f64 {
    0.3
}

fn default_rate_exit() -> f64 {
    3000.0
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the backlash crossing of the demand: default, name, value reference, unit,
    /// bounds, variability and description; the struct's `Default`.
    pub LashTable: Params + Default {
        // 1000 N.m/s: the 1 deg free angle is crossed in about 70 ms; slower
        // crossings in both directions (600 N.m/s) meet the flanks more
        // gently but hold the demand back long enough to leave the +-2 km/h
        // speed band at the WLTC's quick brake-to-throttle transitions
        // (1382.7 s); 3000 N.m/s after the band: the flanks are in contact
        // again. Inner stage: the band's whole lower half at 350 N.m/s, on
        // falling crossings only (there the hold-back costs no speed band);
        // the exit rate reached over 0.3 s, longer than one shuffle period
        // (about 0.2 s), and the catch-up ended along the same ramp (ended
        // in a step, it excites the shuffle into the fuel cut of mode 8 at
        // 328.9 s). Over the WLTC the worst E-to-H event (1145 s, the driver
        // brakes in the torque redistribution) then peaks at 3.4..4.5 m/s^3
        // for 300..500 N.m/s, 100..150 N.m and 0.3..0.4 s in both exchange
        // orders, where the band alone gives 5.9..6.2 and the ramp alone as
        // much; a 0.25 s ramp takes the jerk of mode 8 above 3 m/s^3
        t_zone = 150.0, real("T_lash_zone", 192, "N.m", 0.0, 1000.0).tunable(),
            "backlash crossing: half width of the band around zero wheel torque in which the demand's rate is limited";
        rate = 1000.0, real("dTdt_lash", 193, "N.m/s", 0.0, 1000000.0).tunable(),
            "backlash crossing: largest rate of the wheel-torque demand inside the band (1000 N.m/s: the 1 deg free \
            angle is crossed in about 70 ms); 0 off";
        rate_exit = default_rate_exit(), real("dTdt_lash_exit", 198, "N.m/s", 1.0, 1000000.0).tunable(),
            "backlash crossing: largest rate at which the limited demand catches up with the driver's after leaving \
                the \
            band (instead of a step onto the flanks that have just met)";
        t_inner = default_t_inner(), real("T_lash_inner", 199, "N.m", 0.0, 1000.0).tunable(),
            "backlash crossing: depth below zero of the inner stage of a falling crossing (tip-out, braking), crossed \
            at dTdt_lash_inner: the delivered torque lags the demand, so the flanks separate after it has passed zero \
            and travel while it goes on below (150: the band's lower half); 0 off";
        rate_inner = default_rate_inner(), real("dTdt_lash_inner", 241, "N.m/s", 1.0, 1000000.0).tunable(),
            "backlash crossing: largest rate of the demand in the inner stage of a falling crossing, at most dTdt_lash \
            (350: less torque builds up over the free angle, the flanks meet more slowly; only on falling crossings, \
            where holding the demand back costs no speed band)";
        t_ramp = default_t_ramp(), real("t_lash_ramp", 242, "s", 0.0, 10.0).tunable(),
            "backlash crossing: a higher rate limit (band to exit rate) is reached at no more than (dTdt_lash_exit - \
            dTdt_lash)/t_lash_ramp, not in a step, and the catch-up after the band slows down at that rate as it \
            reaches the driver's demand: a step in the rate is a step in the jerk, which excites the shuffle just \
            after the flanks have met (0.3 s: longer than one shuffle period, about 0.2 s); 0 steps";
    }
}

/// Whether the limited demand still lags the driver's after the band, and
/// the rate limit of the previous sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub lagging: bool,
    /// Rate limit of the previous sample [N.m/s]; `None` while the demand
    /// passes unchanged.
    #[serde(default)]
    pub rate: Option<f64>,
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
            st.rate = None;
            return t_dem;
        }
        // free up to the band's edge, at the limited rate inside it (slower
        // in the inner stage of a falling crossing), then at the exit rate
        // beyond its far edge until the driver's demand is reached (a step
        // there would knock the flanks that have just met)
        let start = if same_side_outside { prev } else { prev.clamp(-z, z) };
        let inner = t_dem < start && start <= 0.0 && start > -self.t_inner;
        let rate = if same_side_outside {
            self.rate_exit
        } else if inner {
            self.rate_inner.min(self.rate)
        } else {
            self.rate
        };
        // a higher limit is reached along a ramp (a step in the rate is a
        // step in the jerk, which excites the shuffle), and beyond the band
        // the catch-up slows down along the same ramp as it nears the
        // driver's demand instead of stopping in a step
        let accel = if self.t_ramp > 0.0 { (self.rate_exit - self.rate).abs() / self.t_ramp } else { f64::INFINITY };
        let mut rate = st.rate.map_or(rate, |r| rate.min(r + accel * h));
        if same_side_outside && accel.is_finite() {
            rate = rate.min((2.0 * accel * (t_dem - start).abs()).sqrt() + accel * h);
        }
        st.rate = Some(rate);
        let step = rate * h;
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

    /// Rates [N.m/s] of a crossing from `from` toward `to`, each sample's
    /// with the demand it started from.
    fn crossing(p: &Params, from: f64, to: f64, h: f64) -> Vec<(f64, f64)> {
        let (mut t, mut st, mut out) = (from, State::default(), vec![]);
        while t != to {
            let next = p.limit(&mut st, t, to, h);
            out.push((t, (next - t).abs() / h));
            t = next;
            assert!(out.len() < 10_000);
        }
        out
    }

    #[test]
    fn inner_stage_on_falling_crossings_and_exit_ramp() {
        let p = Params::default();
        let h = 0.01;
        let rise = (p.rate_exit - p.rate) / p.t_ramp * h;
        let down = crossing(&p, 400.0, -1500.0, h);
        for w in down.windows(2) {
            let ((t, r), (_, r_next)) = (w[0], w[1]);
            if (-p.t_inner..0.0).contains(&t) {
                assert!(r <= p.rate_inner + 1e-9, "falling, inner stage: {r} at {t}");
            }
            // the limit never steps up: from the inner stage to the exit
            // rate along the ramp
            if t <= 0.0 {
                assert!(r_next <= r + rise + 1e-6, "{r} -> {r_next} at {t}");
            }
        }
        assert!(down.iter().any(|&(t, r)| t < -p.t_zone && (r - p.rate_exit).abs() < 1e-6), "reaches the exit rate");
        // rising: the band's rate all through, the inner stage is below zero
        let up = crossing(&p, -400.0, 600.0, h);
        assert!(up
            .iter()
            .filter(|(t, _)| (-p.t_zone..p.t_zone).contains(t))
            .all(|&(t, r)| (r - p.rate).abs() < 1e-6 || t + r * h >= p.t_zone));
        // the falling crossing of the band takes longer than the rising one
        let in_band = |v: &[(f64, f64)]| v.iter().filter(|(t, _)| t.abs() < p.t_zone).count();
        assert!(in_band(&down) > in_band(&up) + 10, "{} {}", in_band(&down), in_band(&up));
        // stages off: the band's rate on both sides, a step to the exit rate
        let plain = Params { t_inner: 0.0, t_ramp: 0.0, ..p };
        assert_eq!(in_band(&crossing(&plain, 400.0, -600.0, h)), in_band(&crossing(&plain, -400.0, 600.0, h)));
    }
}
