//! Synchronizer S0 of the two-speed AMT (paper Table 1: 1.553 / 0.873),
//! with the phases of a real cone synchronizer (DESIGN section 3a):
//!
//! 1. travel: the fork moves the sleeve from neutral to the blocker ring
//!    (`t_sync_travel`); nothing is transmitted;
//! 2. cone: the cone's friction torque, at most `T_sync_cone` at the input
//!    shaft and opposing the speed difference, closes the speed difference
//!    while the blocker ring keeps the dog out; once |dn| < `dn_sync` (or
//!    the difference changes sign in a substep) the blocker releases and the
//!    two sides are merged with angular momentum conserved (the kinetic
//!    energy lost is booked as merge loss, the cone's slip work as E_sync);
//! 3. dog: the sleeve slides through the dog teeth (`t_sync_dog`), the two
//!    sides turning together; then `sync_state` reports the gear engaged.
//!
//! Leaving a gear needs the torque through S0 near zero: while more than
//! `T_sync_release` passes at the input shaft the dog teeth stay locked
//! and `sync_state` keeps the gear; once below it for `t_sync_out` the
//! sleeve is out and S0 is in neutral.
//!
//! With `T_sync_cone` = 0 there is no cone: the gear engages when the
//! speed difference is below `dn_sync` (the idealised synchronizer, with
//! `t_sync_travel` = `t_sync_dog` = `t_sync_out` = 0 and a release torque
//! that no drive reaches).

use crate::actuator::RPM;
use crate::presets::{ANY_TORQUE, IDEAL};
use serde::{Deserialize, Serialize};

/// Synchronizer parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SyncParams {
    /// Gear 1 ratio w_in/w_out [-].
    pub ratio_gear1: f64,
    /// Gear 2 ratio w_in/w_out [-].
    pub ratio_gear2: f64,
    /// Speed difference across S0 below which the blocker releases [r/min].
    pub dn_sync: f64,
    /// Fork travel from neutral to the cone [s].
    pub t_travel: f64,
    /// Cone friction torque capacity at the input shaft [N.m].
    pub t_cone: f64,
    /// Dog engagement time after synchronism [s].
    pub t_dog: f64,
    /// Largest torque through S0 (input shaft) at which the dog can leave
    /// gear [N.m].
    pub t_release: f64,
    /// Sleeve travel out of gear once unloaded [s].
    pub t_out: f64,
    /// Fault: the sleeve never passes the blocker (no gear engages).
    pub fault_blocked: bool,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the synchronizer S0 and the AMT gears: name, value reference, unit, bounds,
    /// default, preset values and the source of the default.
    pub SyncTable: SyncParams + Default {
        ratio_gear1 = 1.553, real("i_g1", 1060, "1", 0.0, 20.0).above_min(),
            "AMT gear 1 ratio; paper Table 1";
        ratio_gear2 = 0.873, real("i_g2", 1061, "1", 0.0, 20.0).above_min(),
            "AMT gear 2 ratio; paper Table 1";
        dn_sync = 20.0, real("dn_sync", 1062, "rpm", 0.0, 1000.0).above_min(),
            "largest speed difference across S0 at which a gear engages; paper Section 3.4 (20 rpm)";
        t_travel = 0.08, real("t_sync_travel", 1066, "s", 0.0, 1.0).preset(IDEAL, 0.0),
            "fork travel of S0 from neutral to the cone; assumption: a synchronizer shift takes 0.1-0.3 s in all, 80 \
                ms \
            of it fork travel";
        t_cone = 30.0, real("T_sync_cone", 1067, "N.m", 0.0, 1000.0).preset(IDEAL, 0.0),
            "cone friction torque capacity of S0 at the input shaft (0: no cone, the gear engages below dn_sync); \
            assumption: single cone, 800 N axial force, mu 0.1, 40 mm radius, 6.5 deg cone angle: about 30 N.m";
        t_dog = 0.04, real("t_sync_dog", 1068, "s", 0.0, 1.0).preset(IDEAL, 0.0),
            "dog engagement time of S0 after synchronism; assumption: 40 ms";
        t_release = 10.0, real("T_sync_release", 1069, "N.m", 0.0, 1e6).preset(IDEAL, ANY_TORQUE),
            "largest torque through S0 (at the input shaft) at which the dog can leave gear; assumption: 10 N.m (ideal \
            preset: 1e6, any torque)";
        t_out = 0.02, real("t_sync_out", 1070, "s", 0.0, 1.0).preset(IDEAL, 0.0),
            "sleeve travel out of gear once unloaded; assumption: 20 ms";
        fault_blocked = false, boolean("fault_sync_blocked", 1071).in_presets(),
            "fault: the S0 sleeve never passes the blocker, no gear engages (logged); off by default";
    }
}

impl SyncParams {
    /// Ratio of gear `g` (1 or 2); `None` for neutral or an invalid code.
    #[inline]
    pub fn ratio(&self, g: i32) -> Option<f64> {
        match g {
            1 => Some(self.ratio_gear1),
            2 => Some(self.ratio_gear2),
            _ => None,
        }
    }
}

/// Phase of the synchronizer.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SyncPhase {
    /// Sleeve in neutral.
    #[default]
    Neutral,
    /// Fork travelling toward the target gear's cone.
    Travel,
    /// Cone slipping, blocker holding the dog out.
    Cone,
    /// Synchronous, dog teeth engaging (the two sides turn together).
    Dog,
    /// Gear engaged.
    Engaged,
}

impl SyncPhase {
    /// Output code of `sync_phase`.
    pub fn code(self) -> i32 {
        match self {
            SyncPhase::Neutral => 0,
            SyncPhase::Travel => 1,
            SyncPhase::Cone => 2,
            SyncPhase::Dog => 3,
            SyncPhase::Engaged => 4,
        }
    }
}

/// Synchronizer state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SyncState {
    pub phase: SyncPhase,
    /// Gear the sleeve moves to or sits in (0 in neutral).
    pub target: i32,
    /// Time spent in the current phase, or unloaded while leaving gear [s].
    pub timer: f64,
    /// Sign of the speed difference when the cone phase began.
    pub cone_dir: f64,
    /// A refusal to leave gear or a blocked engagement has been logged.
    pub logged: bool,
}

/// Time tolerance of the phase timers [s].
const T_EPS: f64 = 1e-9;

/// What the synchronizer sees at the start of a substep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyncInputs {
    /// The command as it reaches the TCU (a gear, 0 neutral).
    pub cmd: i32,
    /// Input shaft speed [rad/s].
    pub w_in: f64,
    /// Output shaft speed [rad/s].
    pub w_out: f64,
    /// Torque S0 carried in the last substep [N.m].
    pub t_through: f64,
}

/// What the synchronizer does at the start of a substep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SyncAction {
    /// Nothing changes.
    Stay,
    /// The sleeve is out of gear: neutral from now on.
    Disengage,
    /// Leaving gear is refused: this much torque [N.m] passes (logged once).
    Held { torque: f64 },
    /// Synchronous: merge the speeds through `ratio`; `engaged` when the
    /// gear is engaged at once (no dog phase).
    Merge { gear: i32, ratio: f64, engaged: bool },
    /// The dog phase ended: gear engaged.
    Engaged { gear: i32 },
    /// The sleeve cannot pass the blocker (fault), logged once.
    Blocked { gear: i32 },
}

impl SyncState {
    /// Synchronizer in `gear` (0 neutral) at the start time.
    pub fn at_start(gear: i32) -> Self {
        let phase = if gear == 0 { SyncPhase::Neutral } else { SyncPhase::Engaged };
        SyncState { phase, target: gear, ..Default::default() }
    }

    /// Engaged gear as `sync_state` reports it: 1 or 2 once the dog is in,
    /// 0 in neutral and while engaging.
    #[inline]
    pub fn gear(&self) -> i32 {
        if self.phase == SyncPhase::Engaged {
            self.target
        } else {
            0
        }
    }

    /// Ratio through which the two sides turn together (dog engaging or
    /// gear engaged), `None` otherwise.
    #[inline]
    pub fn coupled_ratio(&self, p: &SyncParams) -> Option<f64> {
        match self.phase {
            SyncPhase::Dog | SyncPhase::Engaged => p.ratio(self.target),
            _ => None,
        }
    }

    /// Cone torque at the input shaft for this substep [N.m] and the ratio
    /// it acts through (positive: the input shaft is braked), in the cone
    /// phase only.
    #[inline]
    pub fn cone_torque(&self, p: &SyncParams) -> Option<(f64, f64)> {
        match (self.phase, p.ratio(self.target)) {
            (SyncPhase::Cone, Some(r)) if p.t_cone > 0.0 => Some((r, p.t_cone * self.cone_dir)),
            _ => None,
        }
    }

    /// Advance the phases at the start of a substep of length `h` [s] for
    /// what S0 sees then (`at`).
    #[inline]
    pub fn begin_substep(&mut self, p: &SyncParams, at: &SyncInputs, h: f64) -> SyncAction {
        let SyncInputs { cmd, w_in, w_out, t_through } = *at;
        let cmd = if p.ratio(cmd).is_some() { cmd } else { 0 };
        match self.phase {
            SyncPhase::Engaged => {
                if cmd == self.target {
                    self.timer = 0.0;
                    self.logged = false;
                    return SyncAction::Stay;
                }
                if t_through.abs() > p.t_release {
                    if self.logged {
                        return SyncAction::Stay;
                    }
                    self.logged = true;
                    return SyncAction::Held { torque: t_through };
                }
                self.timer += h;
                if self.timer + T_EPS < p.t_out {
                    return SyncAction::Stay;
                }
                *self = SyncState::at_start(0);
                SyncAction::Disengage
            }
            SyncPhase::Dog => {
                self.timer += h;
                if self.timer + T_EPS < p.t_dog {
                    return SyncAction::Stay;
                }
                self.phase = SyncPhase::Engaged;
                self.timer = 0.0;
                SyncAction::Engaged { gear: self.target }
            }
            SyncPhase::Neutral | SyncPhase::Travel | SyncPhase::Cone => {
                if cmd != self.target {
                    // new command: back to neutral, then toward the new gear
                    *self = SyncState::at_start(0);
                    if cmd == 0 {
                        return SyncAction::Stay;
                    }
                    self.phase = SyncPhase::Travel;
                    self.target = cmd;
                }
                if self.phase == SyncPhase::Neutral {
                    return SyncAction::Stay;
                }
                let r = p.ratio(self.target).unwrap_or(1.0);
                if self.phase == SyncPhase::Travel {
                    if p.fault_blocked {
                        if self.logged {
                            return SyncAction::Stay;
                        }
                        self.logged = true;
                        return SyncAction::Blocked { gear: self.target };
                    }
                    if self.timer + T_EPS < p.t_travel {
                        self.timer += h;
                        return SyncAction::Stay;
                    }
                    self.phase = SyncPhase::Cone;
                    self.timer = 0.0;
                    self.cone_dir = (w_in - r * w_out).signum();
                }
                let dw = w_in - r * w_out;
                let crossed = p.t_cone > 0.0 && dw * self.cone_dir <= 0.0;
                if dw.abs() < p.dn_sync * RPM || crossed {
                    let engaged = p.t_dog <= 0.0;
                    self.phase = if engaged { SyncPhase::Engaged } else { SyncPhase::Dog };
                    self.timer = 0.0;
                    return SyncAction::Merge { gear: self.target, ratio: r, engaged };
                }
                self.timer += h;
                SyncAction::Stay
            }
        }
    }
}

/// Momentum-conserving merge of the input side (inertia `j_in` [kg.m^2] at
/// speed `w_in`) with the output side (`j_out` at `w_out`) through ratio
/// `r` = w_in/w_out. Returns the common output-shaft speed [rad/s] and the
/// kinetic energy lost [J].
#[inline]
pub fn merge(j_in: f64, w_in: f64, j_out: f64, w_out: f64, r: f64) -> (f64, f64) {
    let w = (j_out * w_out + r * j_in * w_in) / (j_out + r * r * j_in);
    let e0 = 0.5 * (j_in * w_in * w_in + j_out * w_out * w_out);
    let e1 = 0.5 * (j_in * r * r + j_out) * w * w;
    (w, e0 - e1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What S0 sees: command, input and output shaft speeds [rad/s], torque through it [N.m].
    fn at(cmd: i32, w_in: f64, w_out: f64, t_through: f64) -> SyncInputs {
        SyncInputs { cmd, w_in, w_out, t_through }
    }
    use crate::DhtPlant;
    use fmi_layer::{FmuModel, NoLog};

    #[test]
    fn ideal_refuses_above_20_rpm_and_engages_below() {
        let p = crate::PlantParams::ideal().sync;
        let w_out = 100.0;
        let r = p.ratio_gear1;
        let mut s = SyncState::at_start(0);
        assert_eq!(s.begin_substep(&p, &at(1, r * w_out + 21.0 * RPM, w_out, 0.0), 1e-3), SyncAction::Stay);
        assert_eq!(s.begin_substep(&p, &at(1, r * w_out - 21.0 * RPM, w_out, 0.0), 1e-3), SyncAction::Stay);
        assert_eq!(
            s.begin_substep(&p, &at(1, r * w_out + 19.0 * RPM, w_out, 0.0), 1e-3),
            SyncAction::Merge { gear: 1, ratio: r, engaged: true }
        );
        assert_eq!(s.gear(), 1);
        assert_eq!(s.begin_substep(&p, &at(1, 0.0, w_out, 500.0), 1e-3), SyncAction::Stay);
        assert_eq!(s.begin_substep(&p, &at(0, 0.0, w_out, 500.0), 1e-3), SyncAction::Disengage);
        let mut g1 = SyncState::at_start(1);
        assert_eq!(g1.begin_substep(&p, &at(2, 0.0, w_out, 0.0), 1e-3), SyncAction::Disengage);
    }

    /// Realistic default: travel, then the cone, then the dog; leaving gear
    /// waits for the torque to fall below the release threshold.
    #[test]
    fn phases_and_release_threshold() {
        let p = crate::PlantParams::default().sync;
        let mut s = SyncState::at_start(0);
        let (w_in, w_out) = (100.0 * p.ratio_gear1 + 10.0, 100.0);
        let mut n = 0;
        while s.phase != SyncPhase::Cone {
            s.begin_substep(&p, &at(1, w_in, w_out, 0.0), 1e-3);
            n += 1;
        }
        assert_eq!(n, (p.t_travel / 1e-3).round() as usize + 1);
        assert_eq!(s.cone_torque(&p), Some((p.ratio_gear1, p.t_cone)));
        let a = s.begin_substep(&p, &at(1, 100.0 * p.ratio_gear1 + 0.5 * p.dn_sync * RPM, w_out, 0.0), 1e-3);
        assert_eq!(a, SyncAction::Merge { gear: 1, ratio: p.ratio_gear1, engaged: false });
        assert_eq!(s.gear(), 0, "dog engaging: not reported yet");
        let mut m = 0;
        while s.gear() == 0 {
            s.begin_substep(&p, &at(1, 0.0, 0.0, 0.0), 1e-3);
            m += 1;
        }
        assert_eq!(m, (p.t_dog / 1e-3).round() as usize);
        assert_eq!(s.begin_substep(&p, &at(0, 0.0, 0.0, 50.0), 1e-3), SyncAction::Held { torque: 50.0 });
        for _ in 0..100 {
            assert_eq!(s.begin_substep(&p, &at(0, 0.0, 0.0, 50.0), 1e-3), SyncAction::Stay);
        }
        assert_eq!(s.gear(), 1);
        let mut k = 0;
        while s.begin_substep(&p, &at(0, 0.0, 0.0, 0.5 * p.t_release), 1e-3) != SyncAction::Disengage {
            k += 1;
        }
        assert_eq!(k + 1, (p.t_out / 1e-3).round() as usize);
        assert_eq!(s, SyncState::at_start(0));
    }

    #[test]
    fn merge_conserves_momentum_and_loses_energy() {
        let (j_in, j_out, r) = (0.11, 3.0, 1.553);
        let (w_in, w_out) = (160.0, 100.0);
        let (w, de) = merge(j_in, w_in, j_out, w_out, r);
        // momentum referred to the output shaft
        let l0 = j_out * w_out + r * j_in * w_in;
        let l1 = (j_out + r * r * j_in) * w;
        assert!((l0 - l1).abs() < 1e-12 * l0);
        assert!(de > 0.0);
    }

    /// In the ideal plant: with 30 r/min across S0 the gear stays out; the ISG
    /// brings the input shaft within 20 r/min and the gear engages, with
    /// the merge loss booked.
    #[test]
    fn plant_engages_only_when_synchronous() {
        let mut pl = DhtPlant {
            p: crate::PlantParams { v_start: 5.0, sync_start: 0, ..crate::PlantParams::ideal() },
            ..DhtPlant::default()
        };
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.sync_cmd = 0;
        pl.do_step(0.0, 0.01, &mut NoLog).unwrap();
        let r = pl.p.sync.ratio_gear1;
        let w_sync = r * pl.y.w_out;
        pl.set_speeds_for_test(0.0, w_sync + 30.0 * RPM);
        pl.u.sync_cmd = 1;
        let mut t = 0.01;
        for _ in 0..10 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
        }
        assert_eq!(pl.y.sync_state, 0, "engaged at 30 r/min");
        // ISG brakes the input shaft slowly toward synchronism
        pl.u.t_isg_req = -1.0;
        let mut engaged_at = None;
        for _ in 0..200 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
            if pl.y.sync_state == fmi_layer::interface::SyncState::Gear1 {
                engaged_at = Some(t);
                break;
            }
        }
        assert!(engaged_at.is_some(), "never engaged");
        assert!((pl.y.w_in - r * pl.y.w_out).abs() < 1e-9);
        assert!(pl.y.energy.e_merge > 0.0);
        assert!(pl.y.e_residual.abs() < 1e-6);
    }
}
