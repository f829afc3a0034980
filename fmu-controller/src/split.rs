//! Torque split between engine, ISG and TM (the paper's "torque distribution
//! control unit", Figure 11 block 3). A simple documented rule:
//!
//! - Electric (clutch open, S0 in gear; paper Section 3.4 stage 1: "ISG and
//!   TM drive"): the ISG carries `isg_share_e` of the positive demand
//!   through S0 (within its limit), the TM the rest up to its
//!   torque/power limit, the ISG again what the TM cannot.
//! - Hybrid (clutch locked, S0 in gear): engine target
//!   `T_eng* = clamp(eng_share*T_dem/(ig*i0), 0, T_eng_cap)` (an efficient
//!   part-load share, capped below full load); the TM fills what the engine
//!   actually delivers (its torque report) short of the demand
//!   (`tm_feedforward::tm_fill`), the ISG adds what the TM cannot.
//! - Braking (T_dem < 0): regenerative on the TM first within its limits,
//!   the friction brake for the rest; the engine request is zero. Near
//!   standstill regeneration fades out and the brake takes over
//!   (`blend.rs`, applied after the split in every mode).

use crate::driveline::Params as Driveline;
use crate::tm_feedforward::{input_side_wheel_torque, tm_fill};
use fmi_layer::interface::BusSignals;
use serde::{Deserialize, Serialize};

/// Split parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Share of the positive demand assigned to the engine in hybrid [-].
    pub eng_share: f64,
    /// Engine torque cap in the split [N.m] (efficient region).
    pub t_eng_cap: f64,
    /// Share of the positive demand the ISG carries in electric drive [-].
    #[serde(default)]
    pub isg_share_e: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the torque split: default, name, value reference, unit, bounds, variability
    /// and description; the struct's `Default`.
    pub SplitTable: Params + Default {
        // ISG share 0.2: both machines drive in electric as the paper's
        // stage 1 has it, the TM (shortest path, larger machine) most
        eng_share = 0.8, real("eng_share", 140, "", 0.0, 1.0).tunable(),
            "hybrid split: engine share of the positive demand";
        t_eng_cap = 180.0, real("T_eng_cap", 141, "N.m", 0.0, 2000.0).tunable(),
            "hybrid split: engine torque cap";
        isg_share_e = 0.2, real("isg_share_e", 142, "", 0.0, 1.0).tunable(),
            "electric split: share of the positive demand the ISG carries through S0 (paper stage 1: ISG and TM \
                drive); \
            the TM the rest, the ISG what the TM cannot";
    }
}

impl Params {
    pub fn validate(&self) -> Result<(), String> {
        if !(0.0..=1.0).contains(&self.eng_share) || self.t_eng_cap < 0.0 {
            return Err("split: 0 <= eng_share <= 1 and T_eng_cap >= 0 required".into());
        }
        if !(0.0..=1.0).contains(&self.isg_share_e) {
            return Err(format!("parameter isg_share_e must be within 0..1 (got {})", self.isg_share_e));
        }
        Ok(())
    }
}

/// What the input side (engine and ISG through S0) delivers toward the
/// wheels: `ig*i0*(t_eng + i1*t_isg)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputSide {
    /// Ratio of the engaged gear [-], 0 while S0 passes no torque.
    pub ig: f64,
    /// Engine torque at the input shaft [N.m] (its report, or the fill's
    /// estimate).
    pub t_eng: f64,
    /// ISG torque at its shaft [N.m].
    pub t_isg: f64,
}

impl InputSide {
    /// Nothing through S0 (neutral or unloaded): the TM and the brake alone.
    pub const NONE: InputSide = InputSide { ig: 0.0, t_eng: 0.0, t_isg: 0.0 };
}

/// Actuator torque targets of one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Targets {
    /// Engine request [N.m].
    pub t_eng: f64,
    /// ISG request [N.m].
    pub t_isg: f64,
    /// TM request [N.m].
    pub t_tm: f64,
    /// Friction brake [N.m] at the wheels (>= 0).
    pub t_brake: f64,
}

/// The TM torque [N.m] that fills the wheel demand `t_dem` [N.m] left
/// after the input side `side`, within its limits at `w_out` [rad/s], and
/// the wheel torque [N.m] still missing after it (negative: to brake).
fn tm_and_rest(dl: &Driveline, t_dem: f64, side: InputSide, w_out: f64) -> (f64, f64) {
    let InputSide { ig, t_eng, t_isg } = side;
    let lim_tm = dl.tm_limit(w_out);
    let t_tm_raw = tm_fill(dl, t_dem, ig, t_eng, t_isg);
    // regeneration's fade near standstill is the controller's last step
    // (blend.rs, on the filtered vehicle speed), for every mode alike
    let t_tm = t_tm_raw.clamp(-lim_tm, lim_tm);
    (t_tm, t_dem - t_tm * dl.i2 * dl.i0 - input_side_wheel_torque(dl, ig, t_eng, t_isg))
}

/// The friction brake torque [N.m] for the wheel torque `rest` [N.m] still
/// missing (what is left to take when it is negative).
fn brake_for(rest: f64) -> f64 {
    if rest < 0.0 {
        -rest
    } else {
        0.0
    }
}

/// Distribute the wheel demand `t_dem` [N.m] left after the input side
/// `side` to the TM, then the brake (the TM's limits at `w_out` [rad/s]);
/// the ISG stays at `side.t_isg`.
pub fn fill_tm_and_brake(dl: &Driveline, t_dem: f64, side: InputSide, w_out: f64) -> Targets {
    let (t_tm, rest) = tm_and_rest(dl, t_dem, side, w_out);
    Targets { t_eng: 0.0, t_isg: side.t_isg, t_tm, t_brake: brake_for(rest) }
}

/// Distribute the wheel demand `t_dem` [N.m] left after the input side
/// `side` to the TM, then the ISG on top of `side.t_isg` (within its limit
/// at the bus's `w_in` [rad/s]), then the brake (the TM's limits at the
/// bus's `w_out` [rad/s]).
pub fn fill_motors_and_brake(dl: &Driveline, t_dem: f64, side: InputSide, bus: &BusSignals) -> Targets {
    let (t_tm, mut rest) = tm_and_rest(dl, t_dem, side, bus.w_out);
    let InputSide { ig, mut t_isg, .. } = side;
    if ig > 0.0 && rest > 0.0 {
        let add = (rest / (ig * dl.i0 * dl.i1)).min(dl.isg_limit(bus.w_in) - t_isg).max(0.0);
        t_isg += add;
        rest -= add * ig * dl.i0 * dl.i1;
    }
    Targets { t_eng: 0.0, t_isg, t_tm, t_brake: brake_for(rest) }
}

/// Electric drive: the ISG's share of a positive demand through S0, the TM
/// the rest, the ISG what the TM cannot; regen on the TM, brake.
pub fn electric(p: &Params, dl: &Driveline, t_dem: f64, gear: i32, bus: &BusSignals) -> Targets {
    let ig = dl.ig(gear);
    let t_isg = if t_dem > 0.0 && ig > 0.0 {
        (p.isg_share_e * t_dem / (ig * dl.i0 * dl.i1)).min(dl.isg_limit(bus.w_in))
    } else {
        0.0
    };
    fill_motors_and_brake(dl, t_dem, InputSide { ig, t_eng: 0.0, t_isg }, bus)
}

/// Engine torque target [N.m] in hybrid for demand `t_dem` in gear `gear`.
#[inline]
pub fn engine_target(p: &Params, dl: &Driveline, t_dem: f64, gear: i32) -> f64 {
    let ig = dl.ig(gear);
    if t_dem <= 0.0 || ig <= 0.0 {
        return 0.0;
    }
    (p.eng_share * t_dem / (ig * dl.i0)).clamp(0.0, p.t_eng_cap.min(dl.t_eng_max))
}

/// Hybrid drive: engine target from the share rule, TM fills the rest of
/// what the engine actually delivers (the bus's `t_eng`, its torque
/// report), ISG assists, brake for what regen cannot take.
pub fn hybrid(p: &Params, dl: &Driveline, t_dem: f64, gear: i32, bus: &BusSignals) -> Targets {
    let mut t = fill_motors_and_brake(dl, t_dem, InputSide { ig: dl.ig(gear), t_eng: bus.t_eng, t_isg: 0.0 }, bus);
    t.t_eng = engine_target(p, dl, t_dem, gear);
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bus signals with the shaft speeds `w_in`, `w_out` [rad/s].
    fn at(w_in: f64, w_out: f64) -> BusSignals {
        BusSignals { w_in, w_out, ..BusSignals::default() }
    }

    #[test]
    fn electric_tm_first_then_isg() {
        let dl = Driveline::default();
        let t = electric(&Params { isg_share_e: 0.0, ..Params::default() }, &dl, 1000.0, 1, &at(100.0, 60.0));
        assert!((t.t_tm * dl.i2 * dl.i0 - 1000.0).abs() < 1e-9);
        assert_eq!(t.t_isg, 0.0);
        // beyond the TM limit the ISG helps
        let t = electric(&Params { isg_share_e: 0.0, ..Params::default() }, &dl, 2500.0, 1, &at(100.0, 60.0));
        assert_eq!(t.t_tm, 225.0);
        let total = t.t_tm * dl.i2 * dl.i0 + t.t_isg * dl.i1 * dl.ig1 * dl.i0;
        assert!((total - 2500.0).abs() < 1e-6 && t.t_isg > 0.0);
    }

    #[test]
    fn electric_isg_share() {
        let (p, dl) = (Params::default(), Driveline::default());
        let t = electric(&p, &dl, 1000.0, 1, &at(100.0, 60.0));
        let isg_wheel = t.t_isg * dl.i1 * dl.ig1 * dl.i0;
        assert!((isg_wheel - 200.0).abs() < 1e-9, "{isg_wheel}");
        assert!((t.t_tm * dl.i2 * dl.i0 + isg_wheel - 1000.0).abs() < 1e-9);
    }

    #[test]
    fn braking_regen_first_then_friction() {
        let dl = Driveline::default();
        let t = electric(&Params { isg_share_e: 0.0, ..Params::default() }, &dl, -500.0, 1, &at(100.0, 60.0));
        assert!(t.t_tm < 0.0 && t.t_brake == 0.0);
        // the fade of regeneration near standstill is blend.rs's (its tests)
        let t = electric(&Params { isg_share_e: 0.0, ..Params::default() }, &dl, -3000.0, 1, &at(100.0, 60.0));
        assert_eq!(t.t_tm, -225.0);
        assert!((t.t_brake - (3000.0 - 225.0 * dl.i2 * dl.i0)).abs() < 1e-6);
    }

    #[test]
    fn hybrid_engine_share_and_fill() {
        let (p, dl) = (Params::default(), Driveline::default());
        let t = hybrid(&p, &dl, 1200.0, 1, &BusSignals { t_eng: 100.0, ..at(120.0, 75.0) });
        assert!((t.t_eng - 0.8 * 1200.0 / (dl.ig1 * dl.i0)).abs() < 1e-9);
        let total = t.t_tm * dl.i2 * dl.i0 + 100.0 * dl.ig1 * dl.i0;
        assert!((total - 1200.0).abs() < 1e-6);
    }
}
