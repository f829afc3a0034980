//! Clutch C0 engagement pressure (paper Section 3.3, Figure 9b): a low
//! pressure (10 % of p_max) while the engine is cranked, raised once the
//! engine fires and the speeds across C0 converge; zero to open.
//!
//! The command moves toward a target fraction of p_max with a rate limit
//! (infinite rate = step).
//!
//! # Crank-pressure adaptation ([`CrankParams`], [`State::crank`])
//! Both strategies crank through [`State::crank`]: the command goes to the
//! strategy's crank level (coordinated 10 %, baseline 12 % of p_max). The
//! engine needs its standstill breakaway friction plus the compression
//! torque at its resting crank angle (together up to about 50 N.m) before it
//! turns, and the crank level transmits `mu*p*A*R_c*N` with the true,
//! unknown friction coefficient: 58.75 N.m at 10 % with the nominal
//! mu = 0.12, but only 47 N.m if mu is 20 % lower. So, if the measured
//! engine speed is still below `n_turn` (30 r/min) `t_wait` (0.15 s) after
//! the command reached the crank level, the target rises at `rate`
//! (0.3 p_max/s) toward `frac_max` (25 %) for as long as the engine does
//! not turn, and holds wherever it is once the engine turns (holding
//! rather than returning to the crank level: the engine still has to pass
//! its compression peaks, and with the drag `T_f` of the engine the slip
//! work of a crank against a held input-shaft speed is
//! `T_c/(T_c - T_f)*J*w_in^2/2`, so a higher clutch torque `T_c` makes
//! less slip work, and a pressure drop would be one more torque step for
//! the ISG to absorb; S0 is in neutral in the coordinated crank, so the
//! clutch torque does not reach the wheels). With the
//! nominal plant the engine breaks away well inside `t_wait`, so the
//! adaptation does not act. On a clutch with a fill phase (the realistic
//! default: 80 ms of chamber fill after the 20 ms dead time) the pressure
//! builds only about 0.1 s after the command, `t_wait` ends as the engine
//! breaks away at the coordinated 10 % level, and the adaptation acts in
//! every coordinated crank (22 of 22 over the WLTC, both exchange orders;
//! the baseline's 12 % crank in none): there the coordinated crank is this
//! two-part profile by design, 10 % of p_max and then a rise at `rate` until
//! the engine turns (about +0.3 % of p_max), which breaks the engine away
//! sooner and keeps the slip work down (at the paper's event 743 J, against
//! 1105-1190 J with the crank held at 10 % once the pressure has built,
//! both with the input shaft held at `n_in_crank`; still 22 of 22 with the
//! coordinated led crank, `dn_crank_lead`). The
//! log names each use with a count ("the adaptation in k of n cranks"). The
//! crank timeout that aborts a switch whose
//! engine never reaches ignition speed is the mode machine's
//! (`mode::Params::t_crank_max`). The capacity estimate `mu*p*A*R_c*N` (paper
//! eq. for T_c) is model knowledge used for feedforward only; the controller
//! never reads the plant's clutch torque.

use crate::driveline::{rate_limit, RPM};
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

fmi_layer::parameter_table! {
    /// The FMI parameters of the clutch capacity estimate: default, name, value reference, unit, bounds,
    /// variability and description; the struct's `Default`.
    pub ClutchTable: Params + Default {
        p_max = 1.2e6, real("p_clutch_max", 113, "Pa", 10000.0, 10000000.0),
            "clutch maximum pressure";
        mu = 0.12, real("mu_clutch", 114, "", 0.01, 1.0),
            "clutch friction coefficient for the capacity estimate";
        area = 8e-3, real("A_clutch", 115, "m2", 0.0001, 0.1),
            "clutch piston area";
        radius = 0.085, real("R_clutch", 116, "m", 0.01, 0.5),
            "clutch mean friction radius";
        n_surf = 6.0, real("N_clutch", 117, "", 1.0, 20.0),
            "number of clutch friction surfaces";
    }
}

impl Params {
    pub fn validate(&self) -> Result<(), String> {
        for (n, v) in [
            ("p_clutch_max", self.p_max),
            ("mu_clutch", self.mu),
            ("A_clutch", self.area),
            ("R_clutch", self.radius),
            ("N_clutch", self.n_surf),
        ] {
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

/// Crank-pressure adaptation, shared by both strategies (see the module
/// docs). The defaults keep the nominal crank untouched and cover a clutch
/// friction coefficient down to well below 80 % of nominal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrankParams {
    /// Time [s] the engine may take to start turning after the command
    /// reached the crank level, before the pressure rises. Default 0.15:
    /// longer than the idealised hydraulics (20 ms dead time + 3 x 30 ms
    /// lag to 95 %) plus the time the engine takes from breakaway to
    /// `n_turn` (0.05-0.14 s after the command over the 22 E-to-H switches
    /// of the WLTC on a clutch without a fill phase), so the adaptation does
    /// not act there; short enough that a stuck engine costs little slip
    /// work (about 4 kW at the input-shaft speed of 800 r/min). With the
    /// realistic plant's 80 ms chamber fill the pressure has only just built
    /// when the wait ends, and the rise that follows is the coordinated
    /// crank's second part in every switch (module docs).
    pub t_wait: f64,
    /// Engine speed [r/min] (measured `w_eng`) from which the engine counts
    /// as turning. Default 30: clearly above standstill and the speed noise
    /// of a rocking crankshaft, far below the 751 r/min ignition speed.
    pub n_turn: f64,
    /// Rise rate of the crank pressure target while the engine does not
    /// turn [fraction of p_max per s]. Default 0.3: 1.5 % of p_max (about
    /// 9 N.m of clutch capacity) per 50 ms, the hydraulic delay, so the
    /// pressure overshoots the breakaway level by only about 3 % of p_max
    /// (detection and hydraulic delay together about 0.1 s), and 10 % ->
    /// 25 % takes 0.5 s, well inside the crank timeout. Over the 46 draws
    /// with a clutch friction factor below 0.9 of the parameter-spread
    /// Monte-Carlo, 0.15 / 0.2 / 0.3 / 0.4 gave median slip work
    /// 1382 / 1309 / 1256 / 1350 J (worst 1897 / 1903 / 1841 / 1827 J) and
    /// worst switch time 1.12 / 1.13 / 1.09 / 1.10 s.
    pub rate: f64,
    /// Ceiling of the adapted crank pressure [fraction of p_max]. Default
    /// 0.25: 147 N.m with the nominal friction coefficient, three times the
    /// worst breakaway torque (30 N.m breakaway + 20 N.m compression) and
    /// still 2.3 times at 60 % of nominal friction; the ISG holds the input
    /// shaft against it with about 90 N.m of its 150 N.m.
    pub frac_max: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the crank-pressure adaptation: default, name, value reference, unit, bounds,
    /// variability and description; the struct's `Default`.
    pub CrankTable: CrankParams + Default {
        t_wait = 0.15, real("t_crank_wait", 178, "s", 0.0, 5.0).tunable(),
            "crank-pressure adaptation: time after the command reached p_crank_frac before the pressure rises if the \
            engine is not turning (0.05-0.14 s on a clutch without a fill phase; on the realistic plant, whose fill \
            delays the pressure, the rise follows in every coordinated crank)";
        n_turn = 30.0, real("n_crank_turn", 179, "rpm", 0.0, 1000.0).tunable(),
            "crank-pressure adaptation: engine counts as turning from this measured speed (far below the 751 rpm \
            ignition speed)";
        rate = 0.3, real("p_crank_rise_rate", 180, "1/s", 0.0, 100.0).tunable(),
            "crank-pressure adaptation: rise rate of the crank pressure while the engine does not turn, fraction of \
            p_max per s (1.5 % per 50 ms hydraulic delay: small overshoot of the breakaway level; 10 % to 25 % in 0.5 \
            s)";
        frac_max = 0.25, real("p_crank_max_frac", 181, "", 0.0, 1.0).tunable(),
            "crank-pressure adaptation: ceiling of the adapted crank pressure, fraction of p_max (25 %: 147 N.m \
            nominal, about 3 x the 50 N.m breakaway + compression torque)";
    }
}

impl CrankParams {
    pub fn validate(&self) -> Result<(), String> {
        for (n, v) in [("t_crank_wait", self.t_wait), ("n_crank_turn", self.n_turn), ("p_crank_rise_rate", self.rate)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("parameter {n} must be finite and >= 0 (got {v})"));
            }
        }
        if !(self.frac_max > 0.0 && self.frac_max <= 1.0) {
            return Err(format!("parameter p_crank_max_frac must be in (0, 1] (got {})", self.frac_max));
        }
        Ok(())
    }
}

/// A pressure level the command moves to: `frac` of p_max at `rate_frac`
/// [fraction of p_max per s] (infinite: a step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    pub frac: f64,
    pub rate_frac: f64,
}

/// Pressure command state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Pressure command [Pa].
    pub p_cmd: f64,
    /// A crank is running ([`State::crank`] since the last [`State::update`]).
    pub cranking: bool,
    /// Crank pressure target, fraction of p_max (the strategy's crank level,
    /// raised by the adaptation).
    pub crank_frac: f64,
    /// Time since the command reached the crank level [s] (negative before).
    pub t_at_level: f64,
    /// The adaptation has raised the crank pressure in this crank.
    pub adapted: bool,
}

impl State {
    /// Move the command toward `frac` of p_max at `rate_frac` [1/s] of p_max
    /// per second (use f64::INFINITY for a step). Returns the command [Pa].
    /// Ends a crank (the next [`State::crank`] starts a new one).
    #[inline]
    pub fn update(&mut self, p: &Params, frac: f64, rate_frac: f64, h: f64) -> f64 {
        self.cranking = false;
        self.adapted = false;
        self.move_to(p, frac, rate_frac, h)
    }

    /// Release toward open: the capacity drops at once to `t_start` [N.m]
    /// (if it is above), then falls at `rate` [N.m/s] (capacities at the
    /// controller's friction estimate).
    pub fn release(&mut self, p: &Params, t_start: f64, rate: f64, h: f64) -> f64 {
        let per_p_max = p.capacity(p.p_max);
        self.p_cmd = self.p_cmd.min(t_start / per_p_max * p.p_max);
        self.update(p, 0.0, rate / per_p_max, h)
    }

    #[inline]
    fn move_to(&mut self, p: &Params, frac: f64, rate_frac: f64, h: f64) -> f64 {
        let target = frac.clamp(0.0, 1.0) * p.p_max;
        self.p_cmd =
            if rate_frac.is_finite() { rate_limit(self.p_cmd, target, rate_frac * p.p_max, h) } else { target };
        self.p_cmd
    }

    /// Crank pressure with adaptation: toward the strategy's crank `level`
    /// (as [`State::update`]); once the command is at
    /// that level, if the measured engine speed `w_eng` [rad/s] is still
    /// below `c.n_turn` after `c.t_wait`, the target rises at `c.rate` up to
    /// `c.frac_max` while the engine does not turn and holds while it turns.
    /// Returns the command [Pa].
    pub fn crank(&mut self, p: &Params, c: &CrankParams, level: Level, w_eng: f64, h: f64) -> f64 {
        let Level { frac, rate_frac } = level;
        if !self.cranking {
            self.cranking = true;
            self.adapted = false;
            self.crank_frac = frac;
            self.t_at_level = -1.0;
        }
        if self.t_at_level < 0.0 && self.p_cmd >= frac.clamp(0.0, 1.0) * p.p_max * (1.0 - 1e-9) {
            self.t_at_level = 0.0;
        }
        let turning = w_eng.abs() >= c.n_turn * RPM;
        if self.t_at_level >= c.t_wait - 1e-9 && !turning && self.crank_frac < c.frac_max {
            self.crank_frac = (self.crank_frac + c.rate * h).min(c.frac_max);
            self.adapted = true;
        }
        if self.t_at_level >= 0.0 {
            self.t_at_level += h;
        }
        let f = self.crank_frac;
        self.move_to(p, f, rate_frac, h)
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

    /// Samples of 10 ms until the adapted target reaches `frac`.
    fn run_crank(s: &mut State, w_eng: impl Fn(usize) -> f64, n: usize) -> Vec<f64> {
        let (p, c) = (Params::default(), CrankParams::default());
        (0..n)
            .map(|k| s.crank(&p, &c, Level { frac: 0.10, rate_frac: f64::INFINITY }, w_eng(k), 0.01) / p.p_max)
            .collect()
    }

    #[test]
    fn crank_holds_the_level_when_the_engine_turns() {
        let mut s = State::default();
        // the engine turns 80 ms after the command
        let v = run_crank(&mut s, |k| if k >= 8 { 10.0 } else { 0.0 }, 100);
        assert!(v.iter().all(|&x| (x - 0.10).abs() < 1e-12), "{v:?}");
        assert!(!s.adapted);
    }

    #[test]
    fn crank_rises_while_the_engine_does_not_turn_then_holds() {
        let mut s = State::default();
        let c = CrankParams::default();
        // stuck for 0.3 s, then turning
        let v = run_crank(&mut s, |k| if k >= 30 { 10.0 } else { 0.0 }, 100);
        let k_wait = (c.t_wait / 0.01).round() as usize;
        assert!((v[k_wait - 1] - 0.10).abs() < 1e-12, "{v:?}");
        assert!(v[k_wait + 1] > 0.10);
        let held = v[30];
        assert!(v[30..].iter().all(|&x| (x - held).abs() < 1e-12), "{v:?}");
        assert!((held - (0.10 + c.rate * 0.01 * (30 - k_wait) as f64)).abs() <= 1.5 * c.rate * 0.01, "{held}");
        assert!(s.adapted);
        // never stuck: rises to the ceiling and stays there
        let mut s = State::default();
        let v = run_crank(&mut s, |_| 0.0, 200);
        assert!((v[199] - c.frac_max).abs() < 1e-12, "{}", v[199]);
        // a new crank starts again at the crank level
        s.update(&Params::default(), 0.0, f64::INFINITY, 0.01);
        let v = run_crank(&mut s, |_| 0.0, 5);
        assert!((v[4] - 0.10).abs() < 1e-12);
    }

    #[test]
    fn crank_waits_for_a_ramped_command_to_reach_the_level() {
        let (p, c) = (Params::default(), CrankParams::default());
        let mut s = State::default();
        // ramp at 1 p_max/s to 12 %: the level is reached after 0.12 s, the
        // wait runs from there
        let mut last = 0.0;
        for k in 0..24 {
            last = s.crank(&p, &c, Level { frac: 0.12, rate_frac: 1.0 }, 0.0, 0.01) / p.p_max;
            assert!(last <= 0.12 + 1e-12, "k {k}: {last}");
        }
        assert!((last - 0.12).abs() < 1e-9);
        for _ in 0..4 {
            last = s.crank(&p, &c, Level { frac: 0.12, rate_frac: 1.0 }, 0.0, 0.01) / p.p_max;
        }
        assert!(last > 0.12);
    }
}
