//! The baseline ("traditional") E-to-H strategy of the paper's Section 3.4:
//! the same driver, split and trigger; S0 stays in gear; the clutch alone
//! drags the engine from standstill up to the input-shaft speed and then
//! locks; a fixed-gain PI regulates the engine speed after firing; no ADRC
//! on the ISG and no TM torque fill (the ISG and TM keep the electric split
//! of the demand, so the clutch drag reaches the wheels and the driver's
//! speed loop corrects it); torque redistribution afterwards.
//!
//! Tuned as a careful traditional calibration: the crank pressure is
//! ramped (not stepped) to `p_crank_frac` to soften the drag onset, at a
//! level that still cranks to 751 r/min in about 0.3 s; the engine PI is
//! fast but stable with the engine's dead time; lock by a pressure ramp.
//! The crank pressure is adapted like the coordinated one (shared
//! `clutch_pressure::State::crank`: raised while the engine does not turn
//! `t_crank_wait` after the ramp reached `p_crank_frac`), and the crank
//! times out to mode 11 after `t_crank_max`.
//!
//! Gear shifts in hybrid synchronize the input shaft with a fixed-gain PI on
//! the ISG (S0 in neutral, C0 locked) while the TM carries the demand.

use crate::clutch_pressure::Level;
use crate::controller::{redistribute, CommonParams, ControllerInputs, Core, ShaftSync, Strategy};
use crate::mode::Mode;
use crate::split;
use serde::{Deserialize, Serialize};

/// Parameters of the baseline strategy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Crank pressure, fraction of p_max.
    pub p_crank_frac: f64,
    /// Crank pressure ramp rate [fraction of p_max per s].
    pub p_crank_rate: f64,
    /// Engine speed PI: proportional [N.m per rad/s], integral [N.m per rad].
    pub kp_eng: f64,
    pub ki_eng: f64,
    /// Engine request preset at ignition [N.m].
    pub t_eng_start: f64,
    /// Engine request limit of the speed PI [N.m].
    pub t_eng_pi_max: f64,
    /// ISG speed-synchronization PI for shifts [N.m per rad/s], [N.m per rad].
    pub kp_isg: f64,
    pub ki_isg: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the baseline strategy: default, name, value reference, unit, bounds,
    /// variability and description; the struct's `Default`.
    pub BaselineTable: Params + Default {
        p_crank_frac = 0.12, real("p_crank_frac", 224, "", 0.0, 1.0).tunable(),
            "clutch crank pressure, fraction of p_max";
        p_crank_rate = 1.0, real("p_crank_rate", 230, "1/s", 0.0, 100.0).tunable(),
            "crank pressure ramp rate, fraction of p_max per s";
        kp_eng = 1.0, real("kp_eng", 231, "N.m.s/rad", 0.0, 100.0).tunable(),
            "engine speed PI proportional gain";
        ki_eng = 6.0, real("ki_eng", 232, "N.m/rad", 0.0, 1000.0).tunable(),
            "engine speed PI integral gain";
        t_eng_start = 20.0, real("T_eng_start", 227, "N.m", 0.0, 500.0).tunable(),
            "engine request preset at ignition";
        t_eng_pi_max = 120.0, real("T_eng_pi_max", 233, "N.m", 0.0, 1000.0).tunable(),
            "engine speed PI output limit";
        kp_isg = 3.0, real("kp_isg", 234, "N.m.s/rad", 0.0, 1000.0).tunable(),
            "ISG speed-sync PI proportional gain (shifts)";
        ki_isg = 20.0, real("ki_isg", 235, "N.m/rad", 0.0, 10000.0).tunable(),
            "ISG speed-sync PI integral gain (shifts)";
    }
}

/// State of the baseline strategy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Engine PI integral [N.m].
    pub i_eng: f64,
    /// ISG PI integral [N.m].
    pub i_isg: f64,
}

/// Baseline strategy: parameters and state.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Baseline {
    pub p: Params,
    pub st: State,
}

impl Strategy for Baseline {
    const NEUTRAL_IN_SWITCH: bool = false;

    /// S0 stays in the gear it is in (the traditional switch never takes it
    /// out); above the upshift speed the hybrid mode shifts afterwards.
    fn e2h_gear(&self, p: &crate::mode::Params, v: f64, sync_state: i32) -> i32 {
        if sync_state == 1 || sync_state == 2 {
            sync_state
        } else {
            crate::controller::gear_for_speed(p, v)
        }
    }

    fn validate(&self) -> Result<(), String> {
        let q = &self.p;
        if !(q.p_crank_frac > 0.0 && q.p_crank_frac <= 1.0 && q.p_crank_rate > 0.0) {
            return Err("baseline: p_crank_frac in (0, 1] and p_crank_rate > 0 required".into());
        }
        if q.kp_eng < 0.0 || q.ki_eng < 0.0 || q.kp_isg < 0.0 || q.ki_isg < 0.0 {
            return Err("baseline: PI gains must be >= 0".into());
        }
        Ok(())
    }

    fn e2h_step(&mut self, core: &mut Core, p: &CommonParams, u: &ControllerInputs, h: f64) {
        let dl = &p.driveline;
        let g = core.gear_target;
        core.cmd.ign = true;
        core.cmd.sync = g;
        match core.mode {
            Mode::Trigger => {
                if core.entered {
                    self.st.i_eng = self.p.t_eng_start;
                }
                core.cmd.t_eng = self.p.t_eng_start;
                core.clutch.crank(
                    &p.clutch,
                    &p.crank,
                    Level { frac: self.p.p_crank_frac, rate_frac: self.p.p_crank_rate },
                    u.bus.w_eng,
                    h,
                );
            }
            Mode::SpeedRegulation | Mode::ClutchLock | Mode::SyncEngage => {
                // fixed-gain PI on the engine speed toward w_in
                let e = u.bus.w_in - u.bus.w_eng;
                let un = self.p.kp_eng * e + self.st.i_eng;
                if !((un >= self.p.t_eng_pi_max && e > 0.0) || (un <= 0.0 && e < 0.0)) {
                    self.st.i_eng += self.p.ki_eng * e * h;
                }
                core.cmd.t_eng = (self.p.kp_eng * e + self.st.i_eng).clamp(0.0, self.p.t_eng_pi_max);
                if core.mode == Mode::SpeedRegulation {
                    core.clutch.crank(
                        &p.clutch,
                        &p.crank,
                        Level { frac: self.p.p_crank_frac, rate_frac: self.p.p_crank_rate },
                        u.bus.w_eng,
                        h,
                    );
                } else {
                    core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                }
            }
            Mode::TorqueRedistribution => {
                core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                core.redistributed = redistribute(core, p, u, h);
                return;
            }
            _ => {}
        }
        // no TM fill: ISG and TM keep the electric split of the demand
        let t = split::electric(&p.split, dl, core.t_dem, g, &u.bus);
        core.cmd.t_isg = t.t_isg;
        core.cmd.t_tm = t.t_tm;
        core.cmd.t_brake = t.t_brake;
    }

    fn isg_sync(&mut self, core: &Core, p: &CommonParams, u: &ControllerInputs, sync: ShaftSync, h: f64) -> f64 {
        let ShaftSync { dw2, start } = sync;
        if start {
            self.st.i_isg = core.cmd.t_isg;
        }
        let lim = p.driveline.isg_limit(u.bus.w_in);
        let un = -self.p.kp_isg * dw2 + self.st.i_isg;
        if un.abs() < lim {
            self.st.i_isg -= self.p.ki_isg * dw2 * h;
        }
        (-self.p.kp_isg * dw2 + self.st.i_isg).clamp(-lim, lim)
    }
}
