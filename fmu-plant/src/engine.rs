//! Engine (paper Section 2: I1*dw_e/dt = T_e - T_c; Table 1: 210 N.m).
//!
//! Mean-value model with a cranking model below ignition:
//! - drag: Coulomb-type friction T_fric(w) = T_fric0 + c_fric*|w| +
//!   (T_breakaway - T_fric0)*exp(-|w|/w_breakaway) [N.m] (breakaway near
//!   standstill, about 13-14 N.m at 750 r/min, pumping loss rising with
//!   speed), always acting, also on a running engine, so a fuel-cut engine
//!   runs down; it holds the crankshaft at standstill up to T_breakaway;
//! - compression pulses twice a revolution while not firing:
//!   T_comp = -T_comp_amp*sin(2*phi), phi the crank angle [rad];
//! - fires when turning faster than n_ign with ignition enabled; the
//!   combustion torque then follows the request through a dead time and a
//!   first-order lag, limited to 0..T_max, plus an ignition surge
//!   T_surge*exp(-(t - t_fire)/tau_surge) over the first firings;
//! - fuel cut (ignition disabled) or a rev limiter above n_max: no
//!   combustion torque;
//! - stall: a running engine falling below n_stall stops firing.

use crate::actuator::{lag_step, DeadTime, RPM};
use crate::presets::IDEAL;
use fmi_layer::{interface, EventLog};
use serde::{Deserialize, Serialize};

/// Crankshaft speed [rad/s] above which the engine counts as turning: its
/// friction acts and an unfired engine reports `Turning`.
const W_TURNING: f64 = 1e-6;

/// Engine parameters (inertia J_e lives in the driveline parameters).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EngineParams {
    /// Maximum combustion torque [N.m].
    pub t_max: f64,
    /// Ignition speed [r/min].
    pub n_ign: f64,
    /// Stall speed: a running engine below it stops firing [r/min].
    pub n_stall: f64,
    /// Rev limiter: no combustion torque above it [r/min].
    pub n_max: f64,
    /// Friction torque at low speed [N.m].
    pub t_fric0: f64,
    /// Speed-proportional friction / pumping loss [N.m.s/rad].
    pub c_fric: f64,
    /// Breakaway (static) friction at standstill [N.m], >= t_fric0.
    pub t_breakaway: f64,
    /// Speed over which the breakaway excess decays [rad/s].
    pub w_breakaway: f64,
    /// Amplitude of the compression torque pulses while not firing [N.m].
    pub t_comp: f64,
    /// Torque response dead time [s].
    pub dead_time: f64,
    /// Torque response first-order lag [s].
    pub tau: f64,
    /// Ignition torque surge at the first firing [N.m].
    pub t_surge: f64,
    /// Decay time of the ignition surge [s].
    pub tau_surge: f64,
    /// `T_eng_meas` is the ECU's model-based estimate (true) or the true
    /// crankshaft torque (false, the ideal report).
    pub report_estimated: bool,
    /// Relative error of the ECU's combustion torque estimate [-].
    pub report_err: f64,
    /// Fault: the engine turns but never fires.
    pub fault_no_fire: bool,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the engine: name, value reference, unit, bounds,
    /// default, preset values and the source of the default.
    pub EngineTable: EngineParams + Default {
        t_max = 210.0, real("T_eng_max", 1000, "N.m", 0.0, 1000.0).above_min(),
            "engine maximum torque; paper Table 1";
        n_ign = 751.0, real("n_ign", 1001, "rpm", 0.0, 3000.0).above_min(),
            "ignition speed; paper Section 3.4 (751 rpm)";
        n_stall = 400.0, real("n_stall_limit", 1002, "rpm", 0.0, 2000.0),
            "a running engine below this speed stalls; assumption: typical stall speed of a passenger-car gasoline \
            engine";
        n_max = 6500.0, real("n_eng_max", 1003, "rpm", 0.0, 12000.0).above_min(),
            "rev limiter: no combustion torque above; assumption: usual gasoline engine limit";
        t_fric0 = 12.0, real("T_eng_fric0", 1004, "N.m", 0.0, 200.0),
            "engine friction at low speed; design suggestion (docs/design.md section 3): 12-14 N.m below 750 rpm";
        c_fric = 0.02, real("c_eng_fric", 1005, "N.m.s/rad", 0.0, 10.0),
            "speed-proportional engine friction/pumping loss; assumption: gives 13.6 N.m at 750 rpm and about 25 N.m \
                at \
            6000 rpm";
        t_breakaway = 30.0, real("T_eng_breakaway", 1006, "N.m", 0.0, 500.0),
            "engine breakaway friction at standstill (total); design suggestion (docs/design.md section 3): 20-40 N.m, \
            middle chosen";
        w_breakaway = 3.0, real("w_eng_breakaway", 1007, "rad/s", 0.0, 100.0).above_min(),
            "speed over which the breakaway excess decays; assumption: about 30 rpm";
        t_comp = 20.0, real("T_eng_comp", 1008, "N.m", 0.0, 200.0),
            "amplitude of the compression pulses (twice a revolution) while not firing; assumption: four-cylinder \
            engine, mean-zero pulses of about 20 N.m";
        dead_time = 0.05, real("t_eng_dead", 1009, "s", 0.0, 1.0),
            "engine torque dead time; design suggestion (docs/design.md section 3): 50-100 ms, lower end \
            (intake-to-power delay at idle speeds)";
        tau = 0.1, real("tau_eng", 1010, "s", 0.0, 2.0),
            "engine torque first-order lag; design suggestion (docs/design.md section 3): 0.1 s";
        t_surge = 30.0, real("T_eng_surge", 1011, "N.m", 0.0, 500.0),
            "ignition torque surge at the first firing, decaying exponentially; assumption: start enrichment of the \
            first firings (the paper's test shows a surge at ignition)";
        report_err = 0.03, real("T_eng_report_err", 1013, "1", -0.5, 0.5).preset(IDEAL, 0.0),
            "relative error of the ECU's combustion torque estimate in T_eng_meas; assumption: an ECU torque model is \
            accurate to a few percent, a 3 % overestimate";
        report_estimated = true, boolean("T_eng_report_estimated", 1014).preset(IDEAL, false),
            "T_eng_meas is the ECU's model-based estimate (true) or the true crankshaft torque (false: the ideal \
            preset)";
        fault_no_fire = false, boolean("fault_engine_no_fire", 1015).in_presets(),
            "fault: the engine turns but never fires (logged when it would have fired); off by default";
        tau_surge = 0.08, real("tau_eng_surge", 1012, "s", 0.0, 2.0),
            "decay time of the ignition surge; assumption: the first few firings at 750-1000 rpm";
    }
}

/// Speeds beyond this many `w_breakaway` leave the breakaway term out of
/// the friction (it has decayed to e^-30 of its size) [-].
const BREAKAWAY_DECAY_LENGTHS: f64 = 30.0;

/// Times after ignition beyond this many `tau_surge` leave the start surge
/// out of the torque (it has decayed to e^-20 of its size) [-].
const SURGE_DECAY_LENGTHS: f64 = 20.0;

impl EngineParams {
    /// Magnitude of the friction torque [N.m] at speed `w` [rad/s].
    #[inline]
    pub fn friction(&self, w: f64) -> f64 {
        let wa = w.abs();
        let mut c = self.t_fric0 + self.c_fric * wa;
        let excess = self.t_breakaway - self.t_fric0;
        if excess > 0.0 && wa < BREAKAWAY_DECAY_LENGTHS * self.w_breakaway {
            // at standstill exp(-0) = 1 exactly: the whole excess
            c += if wa == 0.0 { excess } else { excess * (-wa / self.w_breakaway).exp() };
        }
        c
    }
}

/// Engine state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EngineState {
    /// Firing (true) or not.
    pub running: bool,
    /// Crank angle [rad], wrapped to [0, 2*pi).
    pub phi: f64,
    /// Lagged combustion torque [N.m].
    pub t_lag: f64,
    /// Time of the last firing [s].
    pub t_fire: f64,
    /// Number of stalls since start.
    pub n_stall: i32,
    /// Combustion torque of the last substep [N.m].
    pub t_comb: f64,
    /// Dead time of the torque request.
    pub req: DeadTime,
    /// The no-fire fault has been logged.
    #[serde(default)]
    pub fault_logged: bool,
    /// sin(2*phi) for the crank angle with the bits `.0`, reused while the
    /// crank does not turn (not part of the state: a cache of a pure
    /// function of `phi`; NaN bits, never a valid key after a restore).
    #[serde(skip, default = "no_sin_cache")]
    sin2phi: (u64, f64),
}

fn no_sin_cache() -> (u64, f64) {
    (f64::NAN.to_bits(), f64::NAN)
}

impl Default for EngineState {
    fn default() -> Self {
        EngineState {
            running: false,
            phi: 0.0,
            t_lag: 0.0,
            t_fire: -1.0e300,
            n_stall: 0,
            t_comb: 0.0,
            req: DeadTime::new(0.0),
            fault_logged: false,
            sin2phi: no_sin_cache(),
        }
    }
}

/// Engine loads on segment 1 for one substep (frozen inside the substep).
#[derive(Debug, Clone, Copy)]
pub struct EngineLoad {
    /// Combustion plus compression torque [N.m] (a source, any sign).
    pub t_src: f64,
    /// Friction capacity [N.m] (opposes motion, holds at standstill).
    pub c_fric: f64,
}

/// `x.rem_euclid(2*pi)`, bit for bit, without the software `fmod` for the
/// angles a substep produces (`x` in (-2*pi, 4*pi)):
/// - `0 <= x < 2*pi`: fmod(x, 2*pi) is x, and so is rem_euclid;
/// - `2*pi <= x < 4*pi`: fmod is exact and gives x - 2*pi, and x - 2*pi is
///   exact too (Sterbenz: y <= x <= 2y), so both are the same number;
/// - `-2*pi < x < 0`: fmod gives x (|x| < 2*pi), and rem_euclid then
///   returns the rounded x + 2*pi, the same operation as here;
/// - anything else (|x| larger, x = -2*pi, NaN, infinities) takes
///   rem_euclid itself.
#[inline]
fn wrap_two_pi(x: f64) -> f64 {
    const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
    if (0.0..TWO_PI).contains(&x) {
        x
    } else if (TWO_PI..2.0 * TWO_PI).contains(&x) {
        x - TWO_PI
    } else if x < 0.0 && x > -TWO_PI {
        x + TWO_PI
    } else {
        x.rem_euclid(TWO_PI)
    }
}

impl EngineState {
    /// Torques for the substep starting at `t` [s] of length `h` [s] at crank
    /// speed `w` [rad/s]; advances the torque lag.
    #[inline]
    pub fn load(&mut self, p: &EngineParams, t: f64, h: f64, w: f64) -> EngineLoad {
        let req = self.req.value_at(t, p.dead_time).clamp(0.0, p.t_max);
        let mut t_src = 0.0;
        if self.running {
            self.t_lag = lag_step(self.t_lag, req, p.tau, h);
            let mut tc = self.t_lag;
            let age = t - self.t_fire;
            if p.tau_surge > 0.0 && age < SURGE_DECAY_LENGTHS * p.tau_surge {
                tc += p.t_surge * (-age / p.tau_surge).exp();
            }
            if w > p.n_max * RPM {
                tc = 0.0;
            }
            self.t_comb = tc.clamp(0.0, p.t_max);
            t_src = self.t_comb;
        } else {
            self.t_lag = 0.0;
            self.t_comb = 0.0;
            if p.t_comp != 0.0 {
                t_src = -p.t_comp * self.sin_2phi();
            }
        }
        EngineLoad { t_src, c_fric: p.friction(w) }
    }

    /// sin(2*phi), computed again only when `phi` changed (a stopped
    /// engine keeps its angle, bit for bit, over many substeps).
    #[inline]
    fn sin_2phi(&mut self) -> f64 {
        let key = self.phi.to_bits();
        if self.sin2phi.0 != key {
            self.sin2phi = (key, (2.0 * self.phi).sin());
        }
        self.sin2phi.1
    }

    /// Advance the crank angle by `dphi` [rad].
    #[inline]
    pub fn rotate(&mut self, dphi: f64) {
        self.phi = wrap_two_pi(self.phi + dphi);
    }

    /// Firing, fuel cut and stall decisions at the end of a substep (time
    /// `t` [s], crank speed `w` [rad/s]).
    pub fn after_substep(&mut self, p: &EngineParams, t: f64, w: f64, ign: bool, log: &mut dyn EventLog) {
        if self.running {
            if !ign {
                self.running = false;
                log.event(format_args!("t={t:.4} s: engine fuel cut at {:.0} rpm", w / RPM));
            } else if w < p.n_stall * RPM {
                self.running = false;
                self.n_stall += 1;
                log.event(format_args!("t={t:.4} s: engine stalled at {:.0} rpm (stall #{})", w / RPM, self.n_stall));
            }
        } else if ign && w >= p.n_ign * RPM && p.fault_no_fire {
            if !self.fault_logged {
                self.fault_logged = true;
                log.event(format_args!(
                    "t={t:.4} s: fault_engine_no_fire: engine at {:.0} rpm with ignition on does not fire",
                    w / RPM
                ));
            }
        } else if ign && w >= p.n_ign * RPM {
            self.running = true;
            self.t_fire = t;
            self.t_lag = 0.0;
            log.event(format_args!("t={t:.4} s: engine fired at {:.0} rpm", w / RPM));
        }
    }

    /// What the ECU's reports are made from (see [`EcuView`]).
    #[inline]
    pub fn ecu(&self) -> EcuView {
        EcuView { running: self.running, t_lag: self.t_lag }
    }
}

/// The part of the engine's state its ECU reports from: whether it fires
/// and its combustion torque model's value (the lagged request) [N.m].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EcuView {
    pub running: bool,
    pub t_lag: f64,
}

impl EcuView {
    /// The ECU's torque report [N.m] at crank speed `w` [rad/s] (DESIGN
    /// section 3a): its combustion torque model (the lagged request, without
    /// the ignition surge, zero above the rev limiter) scaled by
    /// (1 + report_err), minus its friction model; drag only while not
    /// firing, 0 at standstill. No compression pulses.
    #[inline]
    pub fn torque_estimate(&self, p: &EngineParams, w: f64) -> f64 {
        let fric = if w.abs() > W_TURNING { p.friction(w).copysign(w) } else { 0.0 };
        let comb = if self.running && w <= p.n_max * RPM { self.t_lag * (1.0 + p.report_err) } else { 0.0 };
        comb - fric
    }

    /// The state the plant reports (`engine_state`) at crankshaft speed
    /// `w` [rad/s].
    pub fn report(&self, w: f64) -> interface::EngineState {
        if self.running {
            interface::EngineState::Running
        } else if w.abs() > W_TURNING {
            interface::EngineState::Turning
        } else {
            interface::EngineState::Stopped
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DhtPlant;
    use fmi_layer::{FmuModel, NoLog};

    fn params() -> EngineParams {
        DhtPlant::default().p.engine
    }

    #[test]
    fn fires_at_751_only_with_ignition() {
        let p = params();
        let mut s = EngineState::default();
        s.after_substep(&p, 0.0, 750.0 * RPM, true, &mut NoLog);
        assert!(!s.running, "fired below n_ign");
        s.after_substep(&p, 0.0, 800.0 * RPM, false, &mut NoLog);
        assert!(!s.running, "fired without ignition");
        s.after_substep(&p, 0.1, 751.0 * RPM, true, &mut NoLog);
        assert!(s.running, "did not fire at 751 r/min");
        assert_eq!(s.t_fire, 0.1);
        s.after_substep(&p, 0.2, 300.0 * RPM, true, &mut NoLog);
        assert!(!s.running);
        assert_eq!(s.n_stall, 1);
    }

    #[test]
    fn friction_has_breakaway_and_low_speed_level() {
        let p = params();
        assert!((p.friction(0.0) - p.t_breakaway).abs() < 1e-12);
        let f750 = p.friction(750.0 * RPM);
        assert!(f750 > 12.0 && f750 < 14.0, "{f750}");
    }

    /// Ignition torque follows the request after the dead time.
    #[test]
    fn torque_dead_time_and_lag() {
        let p = params();
        let mut s = EngineState { running: true, t_fire: -100.0, ..Default::default() };
        s.req.push(0.0, 100.0);
        let h = 1e-3;
        let mut t = 0.0;
        let mut first = None;
        while t < 1.0 {
            let l = s.load(&p, t, h, 150.0);
            if first.is_none() && l.t_src > 1.0 {
                first = Some(t);
            }
            t += h;
        }
        let t0 = first.unwrap();
        assert!((t0 - p.dead_time).abs() < 2e-3, "torque started at {t0}");
        assert!((s.t_comb - 100.0).abs() < 0.5);
    }

    /// Open-loop engine start in the plant: synchronizer in neutral, 10 % of
    /// p_max on the clutch, the ISG holds the input shaft near 1076 r/min with
    /// a P controller, ignition enabled. The crank 0 -> 751 r/min takes
    /// 0.2-0.5 s; afterwards the clutch locks.
    #[test]
    fn open_loop_engine_start_cranks_and_locks() {
        // ideal plant: the P controller on the ISG assumes no loop delay
        let mut pl = DhtPlant::ideal();
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.sync_cmd = 0;
        // spin the input shaft up to 1076 r/min first
        let w_target = 1076.0 * RPM;
        let mut t = 0.0;
        let h = 0.01;
        let step = |pl: &mut DhtPlant, t: &mut f64| {
            let e = w_target - pl.y.w_in;
            pl.u.t_isg_req = (8.0 * e).clamp(-150.0, 150.0);
            pl.do_step(*t, h, &mut NoLog).unwrap();
            *t += h;
        };
        while t < 2.0 {
            step(&mut pl, &mut t);
        }
        assert!((pl.y.w_in - w_target).abs() < 3.0, "input shaft at {}", pl.y.w_in / RPM);
        assert_eq!(pl.y.w_eng, 0.0);
        let t_start = t;
        pl.u.p_clutch_cmd = 0.1 * pl.p.clutch.p_max;
        pl.u.ign_enable = true;
        let mut t_fire = None;
        let mut t_lock = None;
        while t < t_start + 3.0 {
            step(&mut pl, &mut t);
            if t_fire.is_none() && pl.y.engine_state == fmi_layer::interface::EngineState::Running {
                t_fire = Some(t - t_start);
            }
            if t_fire.is_some() && t_lock.is_none() && pl.y.clutch_state == fmi_layer::interface::ClutchState::Locked {
                t_lock = Some(t - t_start);
            }
        }
        let tf = t_fire.expect("engine never fired");
        eprintln!("crank time 0 -> 751 r/min: {tf:.3} s, clutch locked after {:?} s", t_lock);
        assert!(tf > 0.2 && tf < 0.5, "crank time {tf}");
        assert!(t_lock.is_some(), "clutch never locked");
        assert_eq!(pl.y.n_stall, 0);
        assert!((pl.y.w_eng - pl.y.w_in).abs() < 1e-9);
    }

    #[test]
    fn wrap_two_pi_is_rem_euclid_bit_for_bit() {
        let two_pi = 2.0 * std::f64::consts::PI;
        let same = |x: f64| {
            let (a, b) = (wrap_two_pi(x), x.rem_euclid(two_pi));
            assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()), "x = {x:e}: {a:e} vs {b:e}");
        };
        let edges = [
            0.0,
            -0.0,
            two_pi,
            -two_pi,
            2.0 * two_pi,
            -2.0 * two_pi,
            3.0 * two_pi,
            1e-300,
            -1e-300,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e300,
            -1e300,
        ];
        for &e in &edges {
            for d in [-2.0, -1.0, 0.0, 1.0, 2.0] {
                let mut x = e;
                for _ in 0..4 {
                    same(x);
                    x = if d > 0.0 {
                        f64::from_bits(x.to_bits() + 1)
                    } else if d < 0.0 && x.to_bits() > 0 {
                        f64::from_bits(x.to_bits() - 1)
                    } else {
                        x
                    };
                }
            }
        }
        // crank angles in [0, 2 pi) plus substep increments of either sign, as in rotate()
        let mut r: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            (r >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..2_000_000 {
            let phi = next() * two_pi;
            let scale = [two_pi, 1.0, 1e-3, 1e-9][i % 4];
            let dphi = (2.0 * next() - 1.0) * scale;
            same(phi + dphi);
        }
    }
}
