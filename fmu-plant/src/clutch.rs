//! Wet clutch C0 between the engine (segment 1) and the AMT input shaft
//! (segment 2).
//!
//! - hydraulics: pressure command -> dead time -> fill -> first-order lag.
//!   Fill (DESIGN section 3a): an empty piston chamber must fill before the
//!   plates touch; while the command is at or above `p_open` the fill
//!   fraction rises by h/t_fill per substep, and until it reaches 1 the
//!   pressure on the plates stays at zero; below `p_open` the chamber
//!   drains at the same rate. `t_fill` = 0: no fill phase;
//! - capacity (paper Section 2, T_c = mu*F_c*R_c*N*A*sign(dw), F_c read as
//!   the piston pressure p [Pa]): T_cap = mu*p*A*R_c*N [N.m], with the
//!   slipping coefficient rising with the slip speed as a wet clutch's does
//!   (positive gradient, no shudder):
//!   mu(dw) = mu_d * (1 + k_mu * (1 - exp(-|dw|/w_mu)));
//! - stick/slip state machine (Karnopp / Modelica `Rotational.Clutch`
//!   style): `Locked` transmits the constraint torque that keeps both sides
//!   together while it stays within the static capacity (mu_s); otherwise
//!   `Slip` with the dynamic capacity (mu_d) against the relative speed; a
//!   slip whose relative speed reaches zero or changes sign inside a substep
//!   locks at the end of it, the speeds merged with angular momentum
//!   conserved; `Open` below `p_open`. The static/dynamic gap (mu_s > mu_d)
//!   is the hysteresis that keeps a fixed-step simulation from chattering.

use crate::actuator::{lag_step, DeadTime, RPM};
use crate::driveline::{DrivelineState, Segments};
use crate::presets::IDEAL;
use fmi_layer::interface;
use fmi_layer::EventLog;
use serde::{Deserialize, Serialize};

/// Clutch parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClutchParams {
    /// Dynamic friction coefficient [-].
    pub mu_d: f64,
    /// Static friction coefficient [-].
    pub mu_s: f64,
    /// Equivalent friction radius [m].
    pub r_c: f64,
    /// Number of friction pairs [-].
    pub n_f: f64,
    /// Piston area [m^2].
    pub a_p: f64,
    /// Maximum pressure [Pa].
    pub p_max: f64,
    /// Hydraulic dead time [s].
    pub dead_time: f64,
    /// Hydraulic first-order lag [s].
    pub tau: f64,
    /// Pressure below which the plates are apart (clutch open) [Pa].
    pub p_open: f64,
    /// Fill time of the empty piston chamber [s].
    pub t_fill: f64,
    /// Relative rise of the slipping friction coefficient at high slip [-].
    pub k_mu: f64,
    /// Slip speed over which the friction coefficient rises [rad/s].
    pub w_mu: f64,
    /// Fault: the clutch carries no torque whatever the pressure.
    pub fault_stuck_open: bool,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the clutch C0: name, value reference, unit, bounds,
    /// default, preset values and the source of the default.
    pub ClutchTable: ClutchParams + Default {
        mu_d = 0.12, real("mu_d", 1020, "1", 0.0, 1.0).above_min().tunable(),
            "clutch dynamic friction coefficient; design suggestion (docs/design.md section 3): wet clutch";
        mu_s = 0.126, real("mu_s", 1021, "1", 0.0, 1.0).above_min().tunable().preset(IDEAL, 0.138),
            "clutch static friction coefficient (>= mu_d); assumption: a wet clutch's static coefficient is close to \
            its low-slip dynamic one, 1.05*mu_d (ideal preset: 1.15*mu_d)";
        r_c = 0.085, real("R_c", 1022, "m", 0.0, 0.5).above_min(),
            "clutch equivalent friction radius; design suggestion (docs/design.md section 3)";
        n_f = 6.0, real("N_c", 1023, "1", 0.0, 20.0).above_min(),
            "number of clutch friction pairs; design suggestion (docs/design.md section 3)";
        a_p = 8e-3, real("A_c", 1024, "m2", 0.0, 0.1).above_min(),
            "clutch piston area; design suggestion (docs/design.md section 3) (capacity about 580 N.m at p_max)";
        p_max = 1.2e6, real("p_clutch_max", 1025, "Pa", 0.0, 1e7).above_min(),
            "maximum clutch pressure; design suggestion (docs/design.md section 3)";
        dead_time = 0.02, real("t_clutch_dead", 1026, "s", 0.0, 1.0),
            "clutch hydraulic dead time; design suggestion (docs/design.md section 3): 20 ms";
        tau = 0.03, real("tau_clutch", 1027, "s", 0.0, 1.0),
            "clutch hydraulic first-order lag; design suggestion (docs/design.md section 3): 30 ms";
        t_fill = 0.08, real("t_clutch_fill", 1029, "s", 0.0, 1.0).preset(IDEAL, 0.0),
            "fill time of the empty clutch piston chamber: no torque until filled, drains at the same rate below \
            p_clutch_open; assumption: 50-150 ms for a wet clutch without a fast-fill pulse, 80 ms";
        k_mu = 0.15, real("k_mu_clutch", 1030, "1", 0.0, 2.0).preset(IDEAL, 0.0),
            "relative rise of the slipping friction coefficient from zero to high slip, mu(dw) = mu_d*(1 + \
            k_mu_clutch*(1 - exp(-|dw|/w_mu_clutch))); assumption: wet paper friction material in ATF has a positive \
            mu-slip gradient, +15 %";
        w_mu = 50.0, real("w_mu_clutch", 1031, "rad/s", 1e-3, 1e4),
            "slip speed over which the friction coefficient rises; assumption: about 500 rpm";
        fault_stuck_open = false, boolean("fault_clutch_stuck_open", 1032).in_presets(),
            "fault: the clutch carries no torque whatever the pressure (logged when pressure first acts); off by \
            default";
        p_open = 1.0e3, real("p_clutch_open", 1028, "Pa", 0.0, 1e5).above_min(),
            "pressure below which the clutch is open; assumption: pressure taken as effective above the return spring, \
            1 kPa is about 0.05 N.m";
    }
}

impl ClutchParams {
    /// Torque per unit friction coefficient and pressure: A*R_c*N [m^3].
    #[inline]
    pub fn gain(&self) -> f64 {
        self.a_p * self.r_c * self.n_f
    }

    /// Slipping friction coefficient at slip speed `dw` [rad/s].
    #[inline]
    pub fn mu(&self, dw: f64) -> f64 {
        if self.k_mu == 0.0 {
            self.mu_d
        } else {
            self.mu_d * (1.0 + self.k_mu * (1.0 - (-dw.abs() / self.w_mu).exp()))
        }
    }
}

/// Stick/slip mode of the clutch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ClutchMode {
    /// No pressure: transmits nothing.
    Open,
    /// Slipping; +1: engine side faster (torque from engine to input shaft),
    /// -1: input shaft faster.
    Slip(i8),
    /// Both sides stuck together.
    Locked,
}

impl ClutchMode {
    /// The state the plant reports (`clutch_state`).
    pub fn state(self) -> interface::ClutchState {
        match self {
            ClutchMode::Open => interface::ClutchState::Open,
            ClutchMode::Slip(_) => interface::ClutchState::Slipping,
            ClutchMode::Locked => interface::ClutchState::Locked,
        }
    }
}

/// A clutch slipping in direction `mode` whose slip reached zero or changed
/// sign over the substep (`next` the speeds after it) locks: the engine side
/// and the input side (with the output shaft when the synchronizer couples
/// it through `ratio`) are merged at constant angular momentum. Returns the
/// kinetic energy the merge dissipates [J], `None` when the clutch does not
/// lock.
pub fn lock_on_zero_slip(
    mode: ClutchMode,
    seg: &Segments,
    ratio: Option<f64>,
    next: &mut DrivelineState,
) -> Option<f64> {
    let ClutchMode::Slip(dir) = mode else { return None };
    let dw = next.w1 - next.w2;
    let crossed = dir as f64 * dw <= 0.0;
    if !crossed {
        return None;
    }
    Some(merge_speeds(seg, ratio, next))
}

/// Merge the engine side and the input side of the clutch (with the output
/// shaft when the synchronizer couples it through `ratio`) of `st` at
/// constant angular momentum; returns the kinetic energy the merge
/// dissipates [J]. Used when the clutch locks: after a slip substep whose
/// slip crossed zero ([`lock_on_zero_slip`]), and before the first locked
/// substep when the slip was already below [`W_LOCK_EPS`] at its start
/// (the locked solve integrates one body from the input side's speed; the
/// small remaining slip would otherwise vanish without being booked).
pub fn merge_speeds(seg: &Segments, ratio: Option<f64>, next: &mut DrivelineState) -> f64 {
    let j2 = match ratio {
        Some(r) => seg.i2 + seg.i3 / (r * r),
        None => seg.i2,
    };
    let w = (seg.i1 * next.w1 + j2 * next.w2) / (seg.i1 + j2);
    let de = 0.5 * (seg.i1 * next.w1 * next.w1 + j2 * next.w2 * next.w2) - 0.5 * (seg.i1 + j2) * w * w;
    next.w1 = w;
    next.w2 = w;
    if let Some(r) = ratio {
        next.w3 = w / r;
    }
    de
}

/// Log a change of the clutch mode from `old` to `new` at `t` [s]
/// (`w1` the engine speed [rad/s] after the substep).
pub fn log_transition(old: ClutchMode, new: ClutchMode, t: f64, w1: f64, log: &mut dyn EventLog) {
    if new == old {
        return;
    }
    match new {
        ClutchMode::Locked => log.event(format_args!("t={t:.4} s: clutch locked at {:.0} rpm", w1 / RPM)),
        ClutchMode::Open => log.event(format_args!("t={t:.4} s: clutch open")),
        ClutchMode::Slip(_) => {
            if old == ClutchMode::Locked {
                log.event(format_args!("t={t:.4} s: clutch unlocked, slipping (torque above static capacity)"));
            } else if !matches!(old, ClutchMode::Slip(_)) {
                log.event(format_args!("t={t:.4} s: clutch slipping"));
            }
        }
    }
}

/// Clutch state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ClutchState {
    pub mode: ClutchMode,
    /// Actual pressure [Pa].
    pub p: f64,
    /// Dead time of the pressure command.
    pub cmd: DeadTime,
    /// Fill fraction of the piston chamber [-], 1 = plates touching.
    pub fill: f64,
    /// The stuck-open fault has been logged.
    pub fault_logged: bool,
}

impl Default for ClutchState {
    fn default() -> Self {
        ClutchState { mode: ClutchMode::Open, p: 0.0, cmd: DeadTime::new(0.0), fill: 0.0, fault_logged: false }
    }
}

/// Relative speed below which a slipping or newly pressed clutch is tried
/// as locked [rad/s].
pub const W_LOCK_EPS: f64 = 1e-3;

impl ClutchState {
    /// Advance the hydraulics over the substep starting at `t` [s] of
    /// length `h` [s]; returns the pressure used in the substep [Pa].
    #[inline]
    pub fn update_pressure(&mut self, p: &ClutchParams, t: f64, h: f64) -> f64 {
        let cmd = self.cmd.value_at(t, p.dead_time).clamp(0.0, p.p_max);
        let filling = cmd >= p.p_open;
        let dfill = if filling { h } else { -h };
        self.fill = if p.t_fill > 0.0 {
            (self.fill + dfill / p.t_fill).clamp(0.0, 1.0)
        } else if filling {
            1.0
        } else {
            0.0
        };
        let target = if filling && self.fill < 1.0 { 0.0 } else { cmd };
        self.p = lag_step(self.p, target, p.tau, h).max(0.0);
        self.p
    }

    /// Mode to try first in a substep, given the relative speed
    /// `dw` = w_eng - w_in [rad/s]. A `Locked` trial is confirmed or
    /// refused by the caller against the static capacity.
    #[inline]
    pub fn trial_mode(&self, p: &ClutchParams, dw: f64) -> ClutchMode {
        if self.p < p.p_open || p.fault_stuck_open {
            return ClutchMode::Open;
        }
        match self.mode {
            ClutchMode::Locked => ClutchMode::Locked,
            _ if dw.abs() < W_LOCK_EPS => ClutchMode::Locked,
            _ => ClutchMode::Slip(if dw > 0.0 { 1 } else { -1 }),
        }
    }

    /// Static capacity [N.m] at the current pressure.
    #[inline]
    pub fn cap_static(&self, p: &ClutchParams) -> f64 {
        p.mu_s * self.p * p.gain()
    }

    /// Dynamic capacity [N.m] at the current pressure and the slip speed
    /// `dw` [rad/s].
    #[inline]
    pub fn cap_dynamic(&self, p: &ClutchParams, dw: f64) -> f64 {
        p.mu(dw) * self.p * p.gain()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::RPM;
    use crate::DhtPlant;
    use fmi_layer::{FmuModel, NoLog};

    #[test]
    fn capacity_matches_design_numbers() {
        let p = DhtPlant::default().p.clutch;
        let full = p.mu_d * p.p_max * p.gain();
        assert!((full - 587.5).abs() < 1.0, "{full}");
        let tenth = 0.1 * full;
        assert!((tenth - 58.75).abs() < 0.1, "{tenth}");
    }

    /// Engine idling free at 1500 r/min (flywheel only), input shaft at
    /// 1000 r/min in neutral; the clutch closes: it must lock once, stay
    /// locked without chatter at a fixed 1 ms step, and the lock must
    /// conserve the angular momentum of both sides.
    #[test]
    fn locks_without_chatter_and_conserves_momentum() {
        // the ideal clutch, and the realistic one (fill, mu rising with slip)
        let ideal = DhtPlant::ideal();
        let mut real_clutch = DhtPlant::ideal();
        real_clutch.p.clutch = DhtPlant::default().p.clutch;
        for pl in [ideal, real_clutch] {
            lock_without_chatter(pl);
        }
    }

    fn lock_without_chatter(mut pl: DhtPlant) {
        // no engine friction or compression: nothing but the clutch acts
        pl.p.engine.t_fric0 = 0.0;
        pl.p.engine.c_fric = 0.0;
        pl.p.engine.t_breakaway = 0.0;
        pl.p.engine.t_comp = 0.0;
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.sync_cmd = 0;
        pl.do_step(0.0, 0.01, &mut NoLog).unwrap();
        pl.set_speeds_for_test(1500.0 * RPM, 1000.0 * RPM);
        pl.u.p_clutch_cmd = 0.3 * pl.p.clutch.p_max;
        let (i1, i2) = (pl.seg.i1, pl.seg.i2);
        let l0 = i1 * pl.y.w_eng + i2 * pl.y.w_in;
        let mut t = 0.01;
        let mut transitions = 0;
        let mut last = pl.y.clutch_state;
        let mut t_lock = None;
        while t < 1.5 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
            if pl.y.clutch_state != last {
                transitions += 1;
                last = pl.y.clutch_state;
                if last == 2 && t_lock.is_none() {
                    t_lock = Some(t);
                }
            }
        }
        assert!(t_lock.is_some(), "never locked");
        // open -> slip -> locked: two transitions, no chatter afterwards
        assert_eq!(transitions, 2, "clutch chattered");
        assert_eq!(pl.y.w_eng, pl.y.w_in);
        // no external torque on segments 1 and 2: momentum is conserved
        let l1 = (i1 + i2) * pl.y.w_in;
        assert!((l1 - l0).abs() < 1e-9 * l0, "momentum {l0} -> {l1}");
        assert!(pl.y.energy.e_merge >= 0.0);
        assert!(pl.y.e_residual.abs() < 1e-6 * pl.y.energy.e_slip.max(1.0));
    }

    /// A slip already below W_LOCK_EPS at the start of a substep locks at
    /// once, in gear with a turning engine: the speeds merge at constant
    /// momentum and the merge is booked, so the audit closes (it lost about
    /// I1*w*dw before).
    #[test]
    fn lock_below_the_threshold_is_booked() {
        let mut pl = DhtPlant::default();
        pl.p.v_start = 20.0 / 3.6;
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.do_step(0.0, 0.001, &mut NoLog).unwrap();
        let w_in = pl.y.w_in;
        pl.set_speeds_for_test(w_in + 0.5 * W_LOCK_EPS, w_in);
        pl.force_clutch_for_test(ClutchMode::Slip(1), pl.p.clutch.p_max);
        pl.u.p_clutch_cmd = pl.p.clutch.p_max;
        let e_merge = pl.y.energy.e_merge;
        pl.do_step(0.001, 0.001, &mut NoLog).unwrap();
        assert_eq!(pl.y.clutch_state, 2);
        assert_eq!(pl.y.w_eng, pl.y.w_in);
        assert!(pl.y.energy.e_merge > e_merge, "the merge is booked");
        let scale = pl.seg.i1 * w_in * W_LOCK_EPS;
        assert!(
            pl.y.e_residual.abs() < 1e-6 * scale,
            "residual {} J (the unbooked slip: about {scale} J)",
            pl.y.e_residual
        );
    }

    /// A momentum merge at lock: from a slip substep the speeds cross and
    /// the clutch locks at the momentum-weighted mean speed.
    #[test]
    fn merge_at_lock_is_momentum_weighted() {
        let mut pl = DhtPlant::ideal();
        pl.p.h_int = 1e-3;
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.sync_cmd = 0;
        pl.do_step(0.0, 0.001, &mut NoLog).unwrap();
        // tiny relative speed, full pressure: crossing within one substep
        pl.set_speeds_for_test(100.0 + 1e-2, 100.0);
        pl.force_clutch_for_test(ClutchMode::Slip(1), pl.p.clutch.p_max);
        pl.p.engine.t_fric0 = 0.0;
        pl.p.engine.c_fric = 0.0;
        pl.p.engine.t_breakaway = 0.0;
        pl.p.engine.t_comp = 0.0;
        pl.u.p_clutch_cmd = pl.p.clutch.p_max;
        let l0 = pl.seg.i1 * pl.y.w_eng + pl.seg.i2 * pl.y.w_in;
        pl.do_step(0.001, 0.001, &mut NoLog).unwrap();
        assert_eq!(pl.y.clutch_state, 2);
        let l1 = (pl.seg.i1 + pl.seg.i2) * pl.y.w_in;
        assert!((l1 - l0).abs() < 1e-12 * l0, "{l0} {l1}");
        assert!(pl.y.energy.e_merge > 0.0);
    }

    /// Clutch drag with the synchronizer in gear 1: the vehicle coasting at
    /// 40 km/h decelerates harder once the clutch drags the stopped engine
    /// (ignition off), and the extra deceleration matches the clutch torque
    /// reflected to the wheels.
    #[test]
    fn clutch_drag_decelerates_the_vehicle() {
        let mut pl = DhtPlant::default();
        pl.p.v_start = 40.0 / 3.6;
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.sync_cmd = 1;
        let h = 0.01;
        let mut t = 0.0;
        while t < 0.5 {
            pl.do_step(t, h, &mut NoLog).unwrap();
            t += h;
        }
        let a_free = pl.y.a_veh;
        pl.u.p_clutch_cmd = 0.04 * pl.p.clutch.p_max;
        while t < 0.65 {
            pl.do_step(t, h, &mut NoLog).unwrap();
            t += h;
        }
        // average over 0.2 s to wash out the shuffle oscillation
        let v0 = pl.y.v_veh;
        let mut tc_sum = 0.0;
        let n = 20;
        for _ in 0..n {
            pl.do_step(t, h, &mut NoLog).unwrap();
            t += h;
            tc_sum += pl.y.t_clutch;
        }
        let a_drag = (pl.y.v_veh - v0) / (n as f64 * h);
        assert_eq!(pl.y.clutch_state, 1, "clutch should slip (engine far slower)");
        let tc = tc_sum / n as f64;
        assert!(tc < -20.0, "clutch torque {tc}");
        let ig = pl.p.sync.ratio_gear1;
        let i0 = pl.p.driveline.i0;
        // equivalent inertia at the wheel with S0 in gear, clutch slipping
        let j_eq = pl.seg.i4 + (pl.seg.i3 + ig * ig * pl.seg.i2) * i0 * i0;
        let a_expected = a_free + tc * ig * i0 / j_eq * pl.p.vehicle.r;
        eprintln!(
            "a_free {a_free:.4} m/s2, a_drag {a_drag:.4} m/s2, expected {a_expected:.4} m/s2, T_clutch {tc:.2} N.m"
        );
        assert!(a_drag < a_free - 0.05);
        assert!(
            (a_drag - a_expected).abs() < 0.1 * (a_expected - a_free).abs(),
            "drag deceleration {a_drag} vs {a_expected}"
        );
    }
}
