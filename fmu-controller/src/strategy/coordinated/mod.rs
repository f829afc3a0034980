//! The coordinated E-to-H strategy (paper Sections 3.1-3.4, docs/design.md
//! section 4). Stages:
//!
//! 2. trigger: the ISG is unloaded (the TM fills), S0 goes to neutral, the TM
//!    carries the whole demand by feedforward (Section 3.3), C0 is set to
//!    `p_crank_frac` (10 %) of p_max to crank the engine (raised by the
//!    shared crank-pressure adaptation of `clutch_pressure.rs` if the engine
//!    has not started turning `t_crank_wait` after the command, for example
//!    with a clutch friction coefficient below nominal; the crank times out
//!    to mode 11 after `t_crank_max`); the ISG under ADRC
//!    lowers the input shaft to `n_in_crank` (the paper's "ISG speed dropped
//!    rapidly"; TD speed factor `r_crank`, faster than in stage 4 because
//!    the shaft alone is light), which cuts slip speed and slip work, and
//!    holds it against
//!    the clutch drag (Section 3.2; feedforward of the clutch torque
//!    estimated from the measured pressure, the paper's "feedforward
//!    compensation" of T0);
//! 3. the engine fires at 751 r/min; the adaptive fuzzy PI (Section 3.1)
//!    drives w_eng toward w_in;
//! 4. abs(dn across C0) < 20 r/min: C0 locks (pressure ramp); the ADRC
//!    brings dw2 = w_in - ig*w_out to zero (TD h0 = 3 Ts, r = 5000); once
//!    C0 is locked the fuzzy PI drives the engine toward ig*w_out, the speed
//!    the gear needs (`eng_sync_assist`), so engine and ISG accelerate the
//!    shaft together (the ADRC's ESO takes the engine torque as part of the
//!    total disturbance) and the engine enters stage 6 already loaded;
//! 5. abs(dn across S0) < 20 r/min: S0 engages, the ISG command is held;
//! 6. torques redistributed to engine + ISG + TM (`controller::
//!    redistribute_at`): the engine request rises at `t_eng_redist_rate`
//!    (800 N.m/s), the TM fills the demand minus the engine's torque
//!    report and the ISG command, so the wheel torque stays on the demand
//!    however the engine responds; the stage ends when the requests are at
//!    their split targets and the engine report is within `t_eng_done_tol`
//!    (10 %) of its target share minus the friction estimate
//!    `t_eng_loss_est` (the ECU reports crankshaft torque). From S0
//!    engagement on, and for `t_ad_hold` (1.5 s) of hybrid drive after the
//!    switch, the TM adds active driveline damping
//!    `-k_ad*(w_out/i0 - v_veh/r_wheel)/(i2*i0)` (k_ad = 500 N.m.s/rad at
//!    the wheels, signal led by `t_ad_lead` = 2 Ts): the S0 engagement and
//!    the engine-to-TM handover excite the 5 Hz shuffle mode, which the
//!    half shaft alone damps lightly and which the loop delay (one more
//!    communication step with a Jacobi master or a CAN bus) damps less.
//!
//! Gear shifts in hybrid use the same ADRC for the ISG speed
//! synchronization (with C0 locked: `b0_locked`).

pub mod adrc;
pub mod fuzzy_pi;
pub mod profiles;

use crate::clutch_pressure::Level;
use crate::controller::{
    isg_engage_hold, redistribute_at, CommonParams, ControllerInputs, Core, Redistribution, ShaftSync, Strategy,
};
use crate::driveline::{rate_limit, RPM};
use crate::mode::Mode;
use crate::split::{self, InputSide};
use fmi_layer::interface::{ClutchState, SyncState};
use profiles::PAPER;
use serde::{Deserialize, Serialize};

/// Parameters of the coordinated strategy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Engine speed fuzzy PI (input rad/s, output N.m).
    pub fuzzy: fuzzy_pi::Params,
    /// ISG ADRC with C0 open (b0 = i1/I2 = 14.6 rad/s^2 per N.m).
    pub adrc: adrc::Params,
    /// ADRC plant gain with C0 locked, i1/(I1 + I2) [rad/s^2 per N.m].
    pub b0_locked: f64,
    /// Limit of the ADRC output, the ISG torque rate [N.m/s].
    pub t_isg_rate_max: f64,
    /// Clutch pressure while cranking, fraction of p_max (paper: 10 %).
    pub p_crank_frac: f64,
    /// Input-shaft speed held while cranking [r/min] (at most ig*w_out).
    pub n_in_crank: f64,
    /// ADRC TD speed factor r in stages 2-3 [rad/s^3], while the ISG lowers
    /// and holds the input shaft with S0 in neutral and C0 slipping: the
    /// shaft alone (I2) is light, so the ISG can bring it down to
    /// `n_in_crank` much faster than it can raise the locked shaft in
    /// stage 4 (`adrc.r`); the sooner the slip speed falls, the less slip
    /// work the cranking makes. Default 30000: the TD's peak rate for the
    /// usual drop of about 29 rad/s, sqrt(r*29) = 930 rad/s^2, needs about
    /// 64 N.m of ISG torque on I2 on top of the about 36 N.m that hold the
    /// shaft against the 10 % clutch drag (limit 150 N.m); half of the slip
    /// work of a crank with r = 5000 was made while the shaft was still
    /// coming down.
    pub r_crank: f64,
    /// Weight of the clutch-torque feedforward on the ISG [-].
    pub k_ff_clutch: f64,
    /// Engine request preset at ignition [N.m].
    pub t_eng_start: f64,
    /// Stage 2: S0 goes to neutral once the ISG's torque report is below
    /// this [N.m] (its share handed over to the TM).
    pub t_isg_neutral_tol: f64,
    /// Stage 2: S0 is commanded to neutral after this long in any case [s]
    /// (the plant keeps the dog in while it carries torque).
    pub t_unload_max: f64,
    /// Engine assists the stage-4 synchronization: once C0 is locked the
    /// fuzzy PI regulates w_eng toward the speed the gear needs, ig*w_out
    /// (true), instead of w_in (false). Default true: the engine's torque adds to the
    /// ISG's in accelerating the locked input shaft, and the engine enters
    /// stage 6 already loaded (paper 3.4: "due to the existence of automatic
    /// speed regulation control, the speed of the three-stage engine was
    /// accelerated").
    pub eng_sync_assist: bool,
    /// Engine request rate in stage 6 [N.m/s]. Default 800 (the shared
    /// hybrid rate is 600): the TM fills demand minus the engine torque the
    /// engine model expects when the TM command acts and the ISG command, so
    /// the wheel torque does not follow the engine's ramp; what the model
    /// misses grows with the rate (the whole-cycle median of max |jerk| is
    /// lower at 800 than at 1200 on the realistic plant).
    pub t_eng_redist_rate: f64,
    /// Stage 6 ends when the requests have reached their split targets and
    /// the engine's torque report is within this fraction of its target
    /// share (minus `t_eng_loss_est`), i.e. when the engine has "increased
    /// gradually to meet the demand torque" (paper 3.4). Default 0.1; 0
    /// selects the shared criterion (report changing slower than
    /// T_eng_settle_rate).
    pub t_eng_done_tol: f64,
    /// Engine friction and pumping loss estimate [N.m]: the ECU's torque
    /// report is crankshaft torque, this much below the combustion request.
    pub t_eng_loss_est: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the coordinated strategy: default, name, value reference, unit, bounds,
    /// variability and description; the struct's `Default`.
    pub CoordinatedTable: Params + Default {
        fuzzy = fuzzy_pi::Params::default();
        adrc = adrc::Params::default();
        b0_locked = {
            let dl = crate::driveline::Params::default();
            dl.i1 / (dl.inertia_1 + dl.inertia_2)
        },
            real("adrc_b0_locked", 222, "rad/s2/N.m", 0.001, 10000.0).tunable(),
            "ADRC b0 with C0 locked: i1/(I1+I2)";
        t_isg_rate_max = 5000.0, real("T_isg_rate_max", 223, "N.m/s", 1.0, 10000000.0).tunable(),
            "limit of the ADRC output (ISG torque rate)";
        p_crank_frac = 0.10, real("p_crank_frac", 224, "", 0.0, 1.0).tunable(),
            "clutch pressure while cranking, fraction of p_max (paper: 10 %)";
        n_in_crank = 800.0, real("n_in_crank", 225, "rpm", 0.0, 6000.0).tunable().preset(PAPER, 1034.0),
            "input-shaft speed held by the ISG while cranking";
        r_crank = 30000.0, real("adrc_r_crank", 240, "rad/s3", 1.0, 10000000.0).tunable(),
            "ADRC TD speed factor r in stages 2-3 (S0 neutral, C0 slipping: the light input shaft is brought down to \
            n_in_crank fast to cut slip work)";
        k_ff_clutch = 1.0, real("k_ff_clutch", 226, "", 0.0, 2.0).tunable(),
            "weight of the clutch-torque feedforward on the ISG";
        t_eng_start = 20.0, real("T_eng_start", 227, "N.m", 0.0, 500.0).tunable(),
            "engine request preset at ignition";
        t_isg_neutral_tol = 2.0, real("T_isg_neutral_tol", 246, "N.m", 0.0, 500.0).tunable(),
            "stage 2: S0 is commanded to neutral once the ISG's own torque report is below this (the TM has taken its \
            share over)";
        t_unload_max = 0.3, real("t_unload_max", 247, "s", 0.0, 10.0).tunable(),
            "stage 2: S0 is commanded to neutral after this long even if the ISG report is not yet low (fallback: the \
            dog stays in until the torque through S0 is small)";
        eng_sync_assist = true, boolean("eng_sync_assist", 236).preset(PAPER, false),
            "true: once C0 is locked the fuzzy PI drives the engine toward ig*w_out (helps the ISG synchronize); \
                false: \
            toward w_in";
        t_eng_redist_rate = 800.0, real("T_eng_redist_rate", 237, "N.m/s", 1.0, 1000000.0).tunable(),
            "engine request rate in stage 6 (the TM fills from the engine torque report)";
        t_eng_done_tol = 0.1, real("T_eng_done_tol", 238, "", 0.0, 1.0).tunable(),
            "stage 6 ends when the engine report is within this fraction of its target share minus T_eng_loss_est (0: \
            report settled below T_eng_settle_rate)";
        t_eng_loss_est = 15.0, real("T_eng_loss_est", 239, "N.m", 0.0, 200.0).tunable(),
            "engine friction estimate: the ECU report (crankshaft torque) lies this much below the combustion request";
    }
}

/// State of the coordinated strategy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub adrc: adrc::State,
    pub fuzzy: fuzzy_pi::State,
    /// Integrated ADRC output: ISG torque without feedforward [N.m].
    pub t_int: f64,
    /// Clutch-torque feedforward on the ISG [N.m].
    pub t_ff: f64,
    /// ADRC running.
    pub adrc_on: bool,
    /// S0 was engaging (stage 5) in the last sample: the ADRC, idle then,
    /// restarts if the slip sends the switch back to stage 4.
    #[serde(default)]
    pub engaging: bool,
    /// Loop delay beyond the ADRC's `t_delay` this sample [s].
    #[serde(default)]
    pub delay_offset: f64,
}

/// Coordinated strategy: parameters and state.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Coordinated {
    pub p: Params,
    pub st: State,
}

/// Where the ADRC's tracking differentiator leads the slip: the setpoint
/// [rad/s] and the TD speed factor r [rad/s^3] it gets there with.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TdTarget {
    setpoint: f64,
    r: f64,
}

impl Coordinated {
    /// ISG torque from the ADRC bringing dw2 [rad/s] to the target.
    fn adrc_isg(&mut self, p: &CommonParams, u: &ControllerInputs, dw2: f64, target: TdTarget, h: f64) -> f64 {
        let TdTarget { setpoint, r } = target;
        let dl = &p.driveline;
        let mut ap = self.p.adrc;
        ap.r = r;
        ap.t_delay = (ap.t_delay + self.st.delay_offset).max(0.0);
        if u.bus.clutch_state == ClutchState::Locked {
            ap.b0 = self.p.b0_locked;
        }
        let lim = dl.isg_limit(u.bus.w_in);
        // clutch torque on the input shaft ~ capacity*sign(w_eng - w_in)
        let ff = if u.bus.clutch_state == ClutchState::Slipping {
            let t_c = p.clutch.capacity(u.bus.p_clutch) * (u.bus.w_eng - u.bus.w_in).signum();
            -self.p.k_ff_clutch * t_c / dl.i1
        } else {
            0.0
        };
        if u.bus.clutch_state == ClutchState::Locked && self.st.t_ff != 0.0 {
            // bumpless at lock: the feedforward moves into the integrator
            self.st.t_int += self.st.t_ff;
        }
        self.st.t_ff = ff;
        let u_raw = self.st.adrc.control(&ap, setpoint, h).clamp(-self.p.t_isg_rate_max, self.p.t_isg_rate_max);
        let t_int_old = self.st.t_int;
        self.st.t_int = (self.st.t_int + h * u_raw).clamp(-lim - ff, lim - ff);
        let u_applied = (self.st.t_int - t_int_old) / h;
        self.st.adrc.observe(&ap, dw2, u_applied, h);
        (self.st.t_int + ff).clamp(-lim, lim)
    }

    fn start_adrc(&mut self, dw2: f64, t_isg_now: f64) {
        self.st.adrc.reset(dw2, 0.0);
        self.st.t_int = t_isg_now;
        self.st.t_ff = 0.0;
        self.st.adrc_on = true;
    }
}

impl Coordinated {
    /// Stage 2 with S0 still in gear: the ISG unloads, the TM takes over
    /// the demand, then S0 goes to neutral on the torque the ISG reports
    /// (not on its command), or after `t_unload_max`. The ISG keeps the
    /// part of the torque path above the TM's limit at the measured speed
    /// (the path falls to that limit along its jerk bound, `torque_path.rs`),
    /// so the wheel torque does not drop in one step when the demand is
    /// beyond the TM's reserve; S0 goes to neutral only once the TM carries
    /// the whole path.
    fn unload_to_neutral(&self, core: &mut Core, p: &CommonParams, u: &ControllerInputs, h: f64) {
        let dl = &p.driveline;
        let ig_now = dl.ig(u.bus.sync_state);
        let over_tm = (core.t_dem - dl.tm_limit(u.bus.w_out) * dl.i2 * dl.i0).max(0.0);
        let keep = if ig_now > 0.0 { (over_tm / (ig_now * dl.i0 * dl.i1)).min(dl.isg_limit(u.bus.w_in)) } else { 0.0 };
        core.cmd.t_isg = rate_limit(core.cmd.t_isg, keep, p.ramp.t_isg_unload_rate, h);
        let f = split::fill_tm_and_brake(
            dl,
            core.t_dem,
            InputSide { ig: dl.ig(u.bus.sync_state), t_eng: 0.0, t_isg: core.cmd.t_isg },
            u.bus.w_out,
        );
        core.cmd.t_tm = f.t_tm;
        core.cmd.t_brake = f.t_brake;
        let unloaded = core.cmd.t_isg == 0.0 && u.bus.t_isg.abs() < self.p.t_isg_neutral_tol;
        core.cmd.sync = if unloaded || (core.t_in_mode >= self.p.t_unload_max && keep == 0.0) {
            SyncState::Neutral.code()
        } else {
            u.bus.sync_state
        };
        core.clutch.update(&p.clutch, 0.0, f64::INFINITY, h);
    }
}

impl Strategy for Coordinated {
    const NEUTRAL_IN_SWITCH: bool = true;

    fn validate(&self) -> Result<(), String> {
        self.p.fuzzy.validate("fuzzy PI")?;
        self.p.adrc.validate()?;
        if !(self.p.b0_locked > 0.0 && self.p.t_isg_rate_max > 0.0) {
            return Err("b0_locked and T_isg_rate_max must be > 0".into());
        }
        if !(self.p.p_crank_frac > 0.0 && self.p.p_crank_frac <= 1.0) {
            return Err("p_crank_frac must be in (0, 1]".into());
        }
        if !(self.p.t_eng_done_tol >= 0.0 && self.p.t_eng_loss_est >= 0.0) {
            return Err("T_eng_done_tol and T_eng_loss_est must be >= 0".into());
        }
        Ok(())
    }

    fn e2h_step(&mut self, core: &mut Core, p: &CommonParams, u: &ControllerInputs, h: f64) {
        self.st.delay_offset = core.delay_offset(p);
        let dl = &p.driveline;
        let g = core.gear_target;
        let ig = dl.ig(g);
        let dw2 = u.bus.w_in - ig * u.bus.w_out;
        let dw2_crank = (self.p.n_in_crank * RPM - ig * u.bus.w_out).min(0.0);
        core.cmd.ign = true;
        match core.mode {
            Mode::Trigger => {
                if core.entered {
                    self.st = State { delay_offset: self.st.delay_offset, ..State::default() };
                    self.st.fuzzy.reset(self.p.t_eng_start);
                }
                core.cmd.t_eng = self.p.t_eng_start;
                if u.bus.sync_state != SyncState::Neutral {
                    self.unload_to_neutral(core, p, u, h);
                    return;
                }
                if !self.st.adrc_on {
                    self.start_adrc(dw2, core.cmd.t_isg);
                }
                core.clutch.crank(
                    &p.clutch,
                    &p.crank,
                    Level { frac: self.p.p_crank_frac, rate_frac: f64::INFINITY },
                    u.bus.w_eng,
                    h,
                );
                core.cmd.t_isg = self.adrc_isg(p, u, dw2, TdTarget { setpoint: dw2_crank, r: self.p.r_crank }, h);
            }
            Mode::SpeedRegulation => {
                if !self.st.adrc_on {
                    self.start_adrc(dw2, core.cmd.t_isg);
                }
                core.cmd.t_eng = self.st.fuzzy.update(&self.p.fuzzy, u.bus.w_in - u.bus.w_eng, 0.0, h);
                // the crank level (adapted in stage 2 if the engine was slow
                // to turn) is held until C0 locks
                core.clutch.crank(
                    &p.clutch,
                    &p.crank,
                    Level { frac: self.p.p_crank_frac, rate_frac: f64::INFINITY },
                    u.bus.w_eng,
                    h,
                );
                core.cmd.t_isg = self.adrc_isg(p, u, dw2, TdTarget { setpoint: dw2_crank, r: self.p.r_crank }, h);
            }
            Mode::ClutchLock => {
                if std::mem::take(&mut self.st.engaging) {
                    self.start_adrc(dw2, core.cmd.t_isg);
                }
                let w_ref = if u.bus.clutch_state == ClutchState::Locked && self.p.eng_sync_assist {
                    ig * u.bus.w_out
                } else {
                    u.bus.w_in
                };
                core.cmd.t_eng = self.st.fuzzy.update(&self.p.fuzzy, w_ref - u.bus.w_eng, 0.0, h);
                core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                let sp = if u.bus.clutch_state == ClutchState::Locked { 0.0 } else { dw2_crank };
                core.cmd.t_isg = self.adrc_isg(p, u, dw2, TdTarget { setpoint: sp, r: self.p.adrc.r }, h);
            }
            Mode::SyncEngage => {
                self.st.engaging = true;
                core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                if u.bus.sync_state != g {
                    // the ADRC has brought dn within the window; while the
                    // sleeve travels and the dog engages the ISG holds the
                    // torque that passes nothing across S0 (the cone closes
                    // what remains), so the engagement puts no torque step
                    // on the wheels however late the bus delivers it
                    core.cmd.t_isg = isg_engage_hold(core, p, u, g, u.bus.t_eng, h);
                }
                core.cmd.sync = g;
            }
            Mode::TorqueRedistribution => {
                core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                let how = Redistribution {
                    eng_rate: self.p.t_eng_redist_rate,
                    isg_rate: p.ramp.t_isg_rate,
                    eng_tol: self.p.t_eng_done_tol,
                    eng_loss: self.p.t_eng_loss_est,
                };
                core.redistributed = redistribute_at(core, p, u, h, &how);
                return;
            }
            _ => {}
        }
        if core.mode != Mode::SyncEngage {
            core.cmd.sync = SyncState::Neutral.code();
        }
        // TM feedforward: whole demand in neutral, fill once S0 is engaged
        let (ig_e, t_e) = if u.bus.sync_state == g { (ig, core.eng_fill(p, u)) } else { (0.0, 0.0) };
        let f = split::fill_tm_and_brake(
            dl,
            core.t_dem,
            InputSide { ig: ig_e, t_eng: t_e, t_isg: core.cmd.t_isg },
            u.bus.w_out,
        );
        core.cmd.t_tm = f.t_tm;
        core.cmd.t_brake = f.t_brake;
    }

    fn isg_sync(&mut self, core: &Core, p: &CommonParams, u: &ControllerInputs, sync: ShaftSync, h: f64) -> f64 {
        let ShaftSync { dw2, start } = sync;
        self.st.delay_offset = core.delay_offset(p);
        if start {
            self.start_adrc(dw2, core.cmd.t_isg);
        }
        self.adrc_isg(p, u, dw2, TdTarget { setpoint: 0.0, r: self.p.adrc.r }, h)
    }
}
