//! Synchronizer S0 of the two-speed AMT (paper Table 1: 1.553 / 0.873).
//!
//! Neutral transmits nothing. A commanded gear engages only when the speed
//! difference across S0, |w_in - i_g*w_out|, is below `dn_sync`; the two
//! sides are then merged with angular momentum conserved (an impulsive
//! engagement; the kinetic energy lost is booked as merge loss). Going to
//! neutral, or away from an engaged gear, is immediate.

use crate::actuator::RPM;
use serde::{Deserialize, Serialize};

/// Synchronizer parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SyncParams {
    /// Gear 1 ratio w_in/w_out [-].
    pub ratio_gear1: f64,
    /// Gear 2 ratio w_in/w_out [-].
    pub ratio_gear2: f64,
    /// Largest speed difference across S0 at which a gear engages [r/min].
    pub dn_sync: f64,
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

/// Synchronizer state: 0 neutral, 1 or 2 the engaged gear.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SyncState {
    pub gear: i32,
}

/// What the synchronizer does at the start of a substep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SyncAction {
    /// Nothing changes.
    Stay,
    /// Go to neutral now.
    Disengage,
    /// Engage gear `gear` with ratio `ratio` (merge the speeds).
    Engage { gear: i32, ratio: f64 },
}

impl SyncState {
    /// Decide the action for the command `cmd` with the current input and
    /// output shaft speeds [rad/s]. Pure: the caller applies it.
    #[inline]
    pub fn action(&self, p: &SyncParams, cmd: i32, w_in: f64, w_out: f64) -> SyncAction {
        if self.gear != 0 {
            if cmd != self.gear {
                SyncAction::Disengage
            } else {
                SyncAction::Stay
            }
        } else if let Some(r) = p.ratio(cmd) {
            if (w_in - r * w_out).abs() < p.dn_sync * RPM {
                SyncAction::Engage { gear: cmd, ratio: r }
            } else {
                SyncAction::Stay
            }
        } else {
            SyncAction::Stay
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
    use crate::DhtPlant;
    use dht_fmi::{FmuModel, NoLog};

    #[test]
    fn refuses_above_20_rpm_and_engages_below() {
        let p = DhtPlant::default().p.sync;
        let s = SyncState { gear: 0 };
        let w_out = 100.0;
        let r = p.ratio_gear1;
        assert_eq!(s.action(&p, 1, r * w_out + 21.0 * RPM, w_out), SyncAction::Stay);
        assert_eq!(s.action(&p, 1, r * w_out - 21.0 * RPM, w_out), SyncAction::Stay);
        assert_eq!(s.action(&p, 1, r * w_out + 19.0 * RPM, w_out), SyncAction::Engage { gear: 1, ratio: r });
        assert_eq!(s.action(&p, 0, r * w_out, w_out), SyncAction::Stay);
        let g1 = SyncState { gear: 1 };
        assert_eq!(g1.action(&p, 0, 0.0, w_out), SyncAction::Disengage);
        assert_eq!(g1.action(&p, 2, 0.0, w_out), SyncAction::Disengage);
        assert_eq!(g1.action(&p, 1, 0.0, w_out), SyncAction::Stay);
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

    /// In the plant: with 30 r/min across S0 the gear stays out; the ISG
    /// brings the input shaft within 20 r/min and the gear engages, with
    /// the merge loss booked.
    #[test]
    fn plant_engages_only_when_synchronous() {
        let mut pl = DhtPlant::default();
        pl.p.v_start = 5.0;
        pl.p.sync_start = 0;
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
            if pl.y.sync_state == 1 {
                engaged_at = Some(t);
                break;
            }
        }
        assert!(engaged_at.is_some(), "never engaged");
        assert!((pl.y.w_in - r * pl.y.w_out).abs() < 1e-9);
        assert!(pl.y.e_merge > 0.0);
        assert!(pl.y.e_residual.abs() < 1e-6);
    }
}
