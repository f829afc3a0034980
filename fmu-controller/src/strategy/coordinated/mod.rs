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
//!    lowers the input shaft (the paper's "ISG speed dropped rapidly"; TD
//!    speed factor `r_crank`, faster than in stage 4 because the shaft
//!    alone is light), which cuts slip speed and slip work, and holds it
//!    against the clutch drag (Section 3.2; feedforward of the clutch torque
//!    estimated from the measured pressure, the paper's "feedforward
//!    compensation" of T0): led crank (`dn_crank_lead` = 300 r/min, not in
//!    the paper) at the measured engine speed plus the lead, between
//!    `n_crank_min` (650 r/min) and `n_in_crank` (800 r/min), so the shaft
//!    rises with the engine and the slip speed across C0
//!    stays near the lead instead of falling from `n_in_crank` to zero (the
//!    slip work of the WLTC switches falls from a median of about 990 J to
//!    about 660 J); with a demand beyond what the TM alone delivers (S0 in
//!    neutral, a full-pedal tip-in) the shaft is held at `n_in_crank` (the
//!    led crank moved the switch's end into the hybrid drive's catch-up of
//!    the torque deficit there: 6.1 m/s^3 at the 80 km/h tip-in against 5.0,
//!    and aborted the 100 km/h one in stage 4);
//! 3. the engine fires at 751 r/min; the adaptive fuzzy PI (Section 3.1)
//!    drives w_eng toward w_in;
//! 4. abs(dn across C0) < 20 r/min: C0 locks (pressure ramp); the ADRC
//!    brings dw2 = w_in - ig*w_out to zero (TD h0 = 3 Ts, r = 5000); once
//!    C0 is locked the fuzzy PI drives the engine toward ig*w_out, the speed
//!    the gear needs (`eng_sync_assist`), so engine and ISG accelerate the
//!    shaft together (the ADRC's ESO takes the engine torque as part of the
//!    total disturbance) and the engine enters stage 6 already loaded;
//! 5. abs(dn across S0) < 20 r/min: S0 engages; while the sleeve travels
//!    the ISG holds the torque that passes nothing across S0 and the engine
//!    request already rises toward its hybrid share at `t_eng_redist_rate`
//!    (`eng_engage_preload`, within 70 % of what the ISG can hold against
//!    it; the hold counts on the engine torque of the TM fill's engine
//!    model, which leads the lagging report), so the engine's dead time and
//!    lag overlap the 0.15 s of sleeve travel, cone and dog instead of
//!    following them (stage 6 of the WLTC switches: median 0.27 s -> 0.13 s);
//! 6. torques redistributed to engine + ISG + TM (`controller::
//!    redistribute_at`): the engine request rises on at `t_eng_redist_rate`
//!    (600 N.m/s), the ISG request moves to its share at the shared
//!    `T_isg_rate` (300 N.m/s; a faster handover of the torque it held
//!    against the preloaded engine, 2000 N.m/s, left the WLTC figures as
//!    they were and made 16-27 m/s^3 at a full-pedal tip-in), the TM
//!    fills the demand minus the
//!    engine's torque model and the ISG command, so the wheel torque stays
//!    on the demand however the engine responds; the stage ends when the
//!    requests are at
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

/// Stage 5: the engine preload stays within this share of the torque the
/// ISG can hold against it at the input shaft (the rest is the slip
/// control's reserve).
const PRELOAD_ISG_SHARE: f64 = 0.7;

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
    /// Led crank (stage 2, module docs): the ISG holds the input shaft this
    /// much above the measured engine speed [r/min], within `n_crank_min`
    /// and `n_in_crank`; 0: the shaft held at `n_in_crank`
    /// throughout (the paper's profile). The clutch's slip power is its
    /// torque times the slip speed, so the slip work of the engine's run-up
    /// shrinks with the lead. Default 300, chosen on the WLTC with the
    /// 30 ms latency runs and the full-pedal tip-ins as checks: 250 / 300 /
    /// 350 (with `n_crank_min` 650 r/min) gave a median slip work of
    /// 665 / 663 / 716 J and a median switch time of 1.000 / 0.975 /
    /// 0.985 s; 350 (and 400 with `n_crank_min` 700) aborted the 100 km/h
    /// tip-in in stage 4 (the engine's speed assist overshooting against
    /// the ISG's small torque at that speed).
    pub dn_crank_lead: f64,
    /// Lowest input-shaft speed of the led crank [r/min]. Default 650: the
    /// ISG brings the shaft down before the clutch bites (the TD's drop, not
    /// the lead, sets the slip speed of the first samples); 600 gave a
    /// lower slip work (587 J median at a lead of 300) but the 80 km/h
    /// tip-in's max |jerk| 6.4 m/s^3, 700 gave 757 J.
    pub n_crank_min: f64,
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
    /// Engine request rate in stages 5 (`eng_engage_preload`) and 6 [N.m/s].
    /// Default 600 (the shared hybrid rate): the TM fills demand minus the
    /// engine torque the engine model expects when the TM command acts and
    /// the ISG command, so the wheel torque does not follow the engine's
    /// ramp; what the model misses grows with the rate. With the stage-5
    /// preload, 600 / 800 / 1200 gave a WLTC median of max |jerk| of
    /// 1.34 / 1.70 / 1.85 m/s^3 (30 ms latency: 3.86 / 4.87 / 5.85) and a
    /// median switch time of 0.980 / 0.970 / 0.960 s (the led crank off).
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
    /// Stage 5: the engine request already moves toward its hybrid share
    /// at `t_eng_redist_rate` while S0 engages (true), the ISG holding the
    /// torque that passes nothing across S0 against the engine torque the
    /// TM fill's engine model expects; false: the engine request holds
    /// until S0 is in. Default true: the sleeve's travel, cone and dog
    /// phases (about 0.15 s) cover the engine's dead time and most of its
    /// lag, so the engine torque has largely arrived when stage 6 begins.
    pub eng_engage_preload: bool,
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
        dn_crank_lead = 300.0, real("dn_crank_lead", 252, "rpm", 0.0, 6000.0).tunable().preset(PAPER, 0.0),
            "stage 2: the ISG leads the input shaft this much above the measured engine speed, at most n_in_crank (0: \
            shaft held at n_in_crank)";
        n_crank_min = 650.0, real("n_crank_min", 253, "rpm", 0.0, 6000.0).tunable(),
            "stage 2: lowest input-shaft speed of the led crank (dn_crank_lead > 0)";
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
        t_eng_redist_rate = 600.0, real("T_eng_redist_rate", 237, "N.m/s", 1.0, 1000000.0).tunable(),
            "engine request rate in stage 6 (the TM fills from the engine torque report)";
        t_eng_done_tol = 0.1, real("T_eng_done_tol", 238, "", 0.0, 1.0).tunable(),
            "stage 6 ends when the engine report is within this fraction of its target share minus T_eng_loss_est (0: \
            report settled below T_eng_settle_rate)";
        t_eng_loss_est = 15.0, real("T_eng_loss_est", 239, "N.m", 0.0, 200.0).tunable(),
            "engine friction estimate: the ECU report (crankshaft torque) lies this much below the combustion request";
        eng_engage_preload = true, boolean("eng_engage_preload", 250).preset(PAPER, false),
            "stage 5: the engine request moves toward its hybrid share while S0 engages, the ISG holding S0 free of \
            torque against the engine model's torque (false: the engine request holds until S0 is in)";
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
        for (n, v) in [("dn_crank_lead", self.p.dn_crank_lead), ("n_crank_min", self.p.n_crank_min)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("{n} must be finite and >= 0 (got {v})"));
            }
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
        // crank speed of the input shaft: n_in_crank, or, with a lead, the
        // engine's measured speed plus the lead (the shaft rises with the
        // engine, so the slip speed across C0 stays near the lead)
        let tm_carries = core.t_dem <= dl.tm_limit(u.bus.w_out) * dl.i2 * dl.i0;
        let n_crank = if self.p.dn_crank_lead > 0.0 && tm_carries {
            (u.bus.w_eng / RPM + self.p.dn_crank_lead)
                .clamp(self.p.n_crank_min.min(self.p.n_in_crank), self.p.n_in_crank)
        } else {
            self.p.n_in_crank
        };
        let dw2_crank = (n_crank * RPM - ig * u.bus.w_out).min(0.0);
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
                let preload = self.p.eng_engage_preload && u.bus.clutch_state == ClutchState::Locked;
                if preload {
                    // the engine's torque rises toward its share while the
                    // sleeve travels (its dead time and lag overlap the
                    // engagement instead of following it), at most what the
                    // ISG can hold off S0 with a reserve for the slip control
                    let t_hold = PRELOAD_ISG_SHARE * dl.isg_limit(u.bus.w_in) * dl.i1;
                    let t_eng = split::engine_target(&p.split, dl, core.t_dem, g).min(t_hold);
                    core.cmd.t_eng = rate_limit(core.cmd.t_eng, t_eng, self.p.t_eng_redist_rate, h);
                }
                if u.bus.sync_state != g {
                    // the ADRC has brought dn within the window; while the
                    // sleeve travels and the dog engages the ISG holds the
                    // torque that passes nothing across S0 (the cone closes
                    // what remains), so the engagement puts no torque step
                    // on the wheels however late the bus delivers it; with
                    // the engine ramping it counts on the engine torque the
                    // TM fill expects when the commands act (the report
                    // lags the ramp), so the fill and the hold agree when
                    // S0 engages
                    let t_eng_in = if preload { core.eng_fill(p, u) } else { u.bus.t_eng };
                    core.cmd.t_isg = isg_engage_hold(core, p, u, g, t_eng_in, h);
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
