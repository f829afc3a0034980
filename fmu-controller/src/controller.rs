//! The shared core of both controllers: inputs, outputs, common parameters,
//! the sample loop, the driver, the mode machine and the modes that do not
//! depend on the strategy (1 electric, 7 hybrid, 8 hybrid-to-electric,
//! 9/10 gear shifts). The strategy ([`Strategy`], `strategy/coordinated/`
//! and `strategy/baseline.rs`) provides the E-to-H stages 2..6 and the ISG speed
//! synchronization used by the shifts.

use crate::blend;
use crate::clutch_pressure;
use crate::damping;
use crate::driveline::{self, rate_limit, RPM};
use crate::driver;
use crate::engine_model;
use crate::frames;
use crate::lash;
use crate::loop_delay;
use crate::mode::{self, Mode, Observations};
use crate::split::{self, InputSide};
use crate::sync_hold;
use crate::torque_path;
use fmi_layer::interface::{self, BusSignals, ClutchState, SyncState};
use fmi_layer::{EventLog, SampleClock};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// Controller inputs (FMI names in docs/interface.md): the master's target
/// speed and what the plant sends over the bus.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerInputs {
    /// Cycle target speed [m/s] (from the master).
    pub v_target: f64,
    /// The plant's `*_meas` outputs.
    pub bus: BusSignals,
    /// The alive counters of the frames received (`frames::ECUS`).
    #[serde(default)]
    pub alive: [i32; 5],
}

/// Controller outputs (FMI names in docs/interface.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControllerOutputs {
    /// The actuator commands (the plant's inputs).
    pub cmd: interface::Commands,
    /// Mode value (see `mode.rs`).
    pub mode: i32,
    /// Driver's wheel-torque demand [N.m].
    pub t_dem: f64,
    /// Smoothed target speed [m/s].
    pub v_ref: f64,
}

impl Default for ControllerOutputs {
    fn default() -> Self {
        ControllerOutputs { cmd: interface::Commands::default(), mode: Mode::Electric.code(), t_dem: 0.0, v_ref: 0.0 }
    }
}

/// Rates and tolerances of torque hand-overs shared by both strategies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RampParams {
    /// Engine request rate in redistribution and hybrid [N.m/s].
    pub t_eng_rate: f64,
    /// ISG request rate in redistribution and hybrid [N.m/s].
    pub t_isg_rate: f64,
    /// Engine request rate when ramping out (H-to-E, shift unload) [N.m/s].
    pub t_eng_out_rate: f64,
    /// Engine torque settled when its report changes slower than this [N.m/s].
    pub t_eng_settle_rate: f64,
    /// Torque through S0 below which it may go to neutral [N.m] (input side).
    pub t_unload_tol: f64,
    /// ISG unloading rate before S0 goes to neutral [N.m/s].
    pub t_isg_unload_rate: f64,
    /// Clutch pressure once locked (fraction of p_max).
    pub p_lock_frac: f64,
    /// Rate of the pressure rise to lock (fraction of p_max per s).
    pub p_lock_rate: f64,
    /// Mode 8 after the fuel cut: the clutch capacity drops at once to
    /// `release_margin` times the engine's reported drag plus
    /// [`RELEASE_OFFSET_NM`], then falls at this rate [N.m/s], so the TM
    /// takes the drag over as the clutch lets go.
    #[serde(default = "default_release_rate")]
    pub t_release_rate: f64,
    /// Multiple of the engine's drag the clutch still carries when the
    /// release ramp starts [-].
    #[serde(default = "default_release_margin")]
    pub release_margin: f64,
}

/// Capacity [N.m] the release ramp starts above the engine's drag, so a
/// drag report near zero still starts it from a locked clutch.
pub const RELEASE_OFFSET_NM: f64 = 10.0;

fn default_release_rate() -> f64 {
    200.0
}

fn default_release_margin() -> f64 {
    3.0
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the torque and pressure ramps of the switches: default, name, value reference,
    /// unit, bounds, variability and description; the struct's `Default`.
    pub RampTable: RampParams + Default {
        t_eng_rate = 600.0, real("T_eng_rate", 170, "N.m/s", 1.0, 1000000.0).tunable(),
            "engine request rate in redistribution and hybrid";
        t_isg_rate = 300.0, real("T_isg_rate", 171, "N.m/s", 1.0, 1000000.0).tunable(),
            "ISG request rate in redistribution and hybrid";
        t_eng_out_rate = 400.0, real("T_eng_out_rate", 172, "N.m/s", 1.0, 1000000.0).tunable(),
            "engine request rate when ramping out";
        t_eng_settle_rate = 80.0, real("T_eng_settle_rate", 173, "N.m/s", 0.0, 100000.0).tunable(),
            "engine torque settled below this rate of its report";
        t_unload_tol = 5.0, real("T_unload_tol", 174, "N.m", 0.0, 500.0).tunable(),
            "S0 to neutral when the input-side torque is below this";
        t_isg_unload_rate = 3000.0, real("T_isg_unload_rate", 175, "N.m/s", 1.0, 1000000.0).tunable(),
            "ISG unloading rate before neutral";
        p_lock_frac = 1.0, real("p_lock_frac", 176, "", 0.0, 1.0).tunable(),
            "clutch pressure when locked, fraction of p_max";
        p_lock_rate = 4.0, real("p_lock_rate", 177, "1/s", 0.01, 1000.0).tunable(),
            "pressure rise rate to lock, fraction of p_max per s";
        t_release_rate = default_release_rate(), real("T_release_rate", 165, "N.m/s", 1.0, 1000000.0).tunable(),
            "mode 8 after the fuel cut: rate at which the clutch capacity falls once it has dropped to release_margin \
            times the engine's reported drag (plus 10 N.m), so the TM takes the drag over as the clutch lets go";
        release_margin = default_release_margin(), real("release_margin", 166, "", 0.0, 100.0).tunable(),
            "mode 8 after the fuel cut: multiple of the engine's reported drag the clutch still carries when the \
            release ramp starts";
    }
}

/// Parameters shared by both strategies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CommonParams {
    /// Sample period Ts [s] (the 10 ms communication step).
    pub ts: f64,
    pub driveline: driveline::Params,
    pub clutch: clutch_pressure::Params,
    /// Crank-pressure adaptation (both strategies).
    pub crank: clutch_pressure::CrankParams,
    pub driver: driver::Params,
    pub split: split::Params,
    pub mode: mode::Params,
    pub ramp: RampParams,
    /// Engine response model of the TM fill (`engine_model.rs`).
    #[serde(default)]
    pub engine_model: engine_model::Params,
    /// Active driveline damping on the TM (`damping.rs`).
    #[serde(default)]
    pub damping: damping::Params,
    /// Backlash crossing of the demand (`lash.rs`).
    #[serde(default)]
    pub lash: lash::Params,
    /// Online loop-delay estimate (`loop_delay.rs`).
    #[serde(default)]
    pub loop_delay: loop_delay::Params,
    /// Input-shaft speed hold while S0 engages (`sync_hold.rs`).
    #[serde(default)]
    pub sync_hold: sync_hold::Params,
    /// Jerk-limited wheel-torque path (`torque_path.rs`).
    #[serde(default)]
    pub path: torque_path::Params,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of both strategies that belong to no part: default, name, value reference, unit,
    /// bounds, variability and description; the struct's `Default`.
    pub CommonTable: CommonParams + Default {
        ts = 0.01, real("Ts", 100, "s", 1e-3, 0.1),
            "sample period of the control law (the gains are designed for 10 ms); any communication step is accepted: \
                a \
            doStep runs every sample due in [t, t+h) at start time + k*Ts with the inputs held (several in a long \
            step, none in a short one), the outputs hold the last sample";
        driveline = Default::default();
        clutch = Default::default();
        crank = Default::default();
        driver = Default::default();
        split = Default::default();
        mode = Default::default();
        ramp = Default::default();
        engine_model = Default::default();
        damping = Default::default();
        lash = Default::default();
        loop_delay = Default::default();
        sync_hold = Default::default();
        path = Default::default();
    }
}

impl CommonParams {
    /// The relations between parameters (the bounds of each are in the
    /// variable table, `fmu.rs`, checked by `fmi_layer::check_parameter_bounds`).
    pub fn validate(&self) -> Result<(), String> {
        self.clutch.validate()?;
        self.crank.validate()?;
        self.driver.validate()?;
        self.split.validate()?;
        self.mode.validate()?;
        self.path.validate()?;
        Ok(())
    }
}

/// Actuator commands of one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Commands {
    pub t_eng: f64,
    pub ign: bool,
    pub t_isg: f64,
    pub t_tm: f64,
    pub sync: i32,
    pub t_brake: f64,
}

/// Phases of a gear shift in hybrid (modes 9, 10) and of re-engaging S0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ShiftPhase {
    /// Torque through S0 brought to zero (ISG absorbs the engine torque).
    #[default]
    Unload,
    /// S0 in neutral, the ISG synchronizes the input shaft.
    Synchronize,
    /// S0 commanded into the new gear.
    Engage,
    /// Torque redistribution back to the hybrid split.
    Reload,
}

/// State shared by both strategies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Core {
    pub driver: driver::State,
    pub mode: Mode,
    /// Time in the current mode [s].
    pub t_in_mode: f64,
    /// True on the first sample of a mode.
    pub entered: bool,
    /// Gear the switch or shift aims at.
    pub gear_target: i32,
    /// Wheel torque the split distributes this sample [N.m]: the
    /// jerk-limited path (`torque_path.rs`) of the driver's demand
    /// `t_drv` within what the drive delivers in its mode, through the
    /// backlash crossing (`lash.rs`).
    pub t_dem: f64,
    /// The driver's wheel-torque demand [N.m] (the `T_dem` output).
    #[serde(default)]
    pub t_drv: f64,
    /// The wheel-torque path.
    #[serde(default)]
    pub path: torque_path::State,
    /// Backlash crossing of the demand (`lash.rs`).
    #[serde(default)]
    pub lash: lash::State,
    pub cmd: Commands,
    pub clutch: clutch_pressure::State,
    /// Redistribution / shift completion flags (from the last sample).
    pub redistributed: bool,
    pub shift_done: bool,
    pub shift_phase: ShiftPhase,
    /// Engine report of the previous sample [N.m].
    pub t_eng_prev: f64,
    /// Sample clock: sample k at start time + k*Ts.
    #[serde(default)]
    pub clock: SampleClock,
    /// Mode 8 was entered from mode 2 (crank timeout or v_abort): the engine
    /// never ran, so C0 opens and the fuel stays cut at once.
    #[serde(default)]
    pub crank_aborted: bool,
    /// The last E-to-H attempt ended in a crank timeout (the next one waits
    /// `t_crank_retry` in electric drive).
    #[serde(default)]
    pub crank_timed_out: bool,
    /// Model of the engine's torque response (TM fill).
    #[serde(default)]
    pub eng_model: engine_model::State,
    /// Active driveline damping.
    #[serde(default)]
    pub damper: damping::State,
    /// Mode 8: the fuel is cut for the rest of the mode (latched).
    #[serde(default)]
    pub fuel_cut: bool,
    /// Time since the running switch or shift started [s].
    #[serde(default)]
    pub t_switch: f64,
    /// Time S0 has been moving into the target gear with the slip inside
    /// the engagement window [s] (`mode::Observations::t_engaging`).
    #[serde(default)]
    pub t_engaging: f64,
    /// Watch on the frames' alive counters (lost CAN frames).
    #[serde(default)]
    pub frames: frames::Watch,
    /// Online loop-delay estimate.
    #[serde(default)]
    pub loop_delay: loop_delay::State,
    /// Brake blending near standstill (the filtered speed of the regenerative fade).
    #[serde(default)]
    pub blend: blend::State,
    /// Time in the reload phase of the running shift [s] (bounded by
    /// `t_redist_max` like stage 6).
    #[serde(default)]
    pub t_reload: f64,
    /// Cranks since initialization, and how many of them the crank-pressure
    /// adaptation raised (`clutch_pressure.rs`; counted in the log).
    #[serde(default)]
    pub cranks: u32,
    #[serde(default)]
    pub cranks_adapted: u32,
}

impl Default for Core {
    fn default() -> Self {
        Core {
            driver: Default::default(),
            mode: Mode::Electric,
            t_in_mode: 0.0,
            entered: true,
            gear_target: 1,
            t_dem: 0.0,
            t_drv: 0.0,
            path: Default::default(),
            lash: Default::default(),
            cmd: Commands { sync: 1, ..Default::default() },
            clutch: Default::default(),
            redistributed: false,
            shift_done: false,
            shift_phase: ShiftPhase::Unload,
            t_eng_prev: 0.0,
            clock: SampleClock::default(),
            crank_aborted: false,
            crank_timed_out: false,
            eng_model: Default::default(),
            damper: Default::default(),
            fuel_cut: false,
            t_switch: 0.0,
            t_engaging: 0.0,
            frames: Default::default(),
            loop_delay: Default::default(),
            blend: blend::State::default(),
            t_reload: 0.0,
            cranks: 0,
            cranks_adapted: 0,
        }
    }
}

/// What a strategy provides. Everything else is shared.
pub trait Strategy: Default + Clone + Send + Serialize + DeserializeOwned + 'static {
    /// S0 goes to neutral in the E-to-H stages 2..5 (until it engages the
    /// target gear): the TM alone drives the wheels then.
    const NEUTRAL_IN_SWITCH: bool;
    /// The gear an E-to-H switch at speed `v` [m/s] aims at, with S0 in
    /// `sync_state`.
    fn e2h_gear(&self, p: &mode::Params, v: f64, sync_state: i32) -> i32 {
        let _ = sync_state;
        gear_for_speed(p, v)
    }
    /// Validate the strategy's parameters.
    fn validate(&self) -> Result<(), String>;
    /// Commands of the E-to-H stages 2..6 (`core.mode`), written into
    /// `core.cmd` and `core.clutch`; set `core.redistributed` in stage 6.
    fn e2h_step(&mut self, core: &mut Core, p: &CommonParams, u: &ControllerInputs, h: f64);
    /// ISG torque [N.m] that brings the slip `sync.dw2` to zero with S0 in
    /// neutral and C0 locked (gear shifts).
    fn isg_sync(&mut self, core: &Core, p: &CommonParams, u: &ControllerInputs, sync: ShaftSync, h: f64) -> f64;
}

/// A synchronization of the input shaft to a gear (shifts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftSync {
    /// Slip across S0, `w_in - ig*w_out` [rad/s].
    pub dw2: f64,
    /// The first sample of the synchronization.
    pub start: bool,
}

impl Core {
    /// The estimated loop delay's offset from the one the parameters are
    /// set for [s], negative when the loop is faster (`loop_delay.rs`).
    #[inline]
    pub fn delay_offset(&self, p: &CommonParams) -> f64 {
        self.loop_delay.offset(&p.loop_delay, p.ts)
    }

    /// Active damping torque [N.m] at the TM shaft with weight `w`.
    fn damping(&mut self, p: &CommonParams, u: &ControllerInputs, w: f64, h: f64) -> f64 {
        let dl = &p.driveline;
        let tw = u.bus.w_out / dl.i0 - u.bus.v_veh / p.driver.r_wheel_m;
        self.damper.torque(&p.damping, tw, dl.i2 * dl.i0, w, h)
    }

    /// Engine torque the TM fill counts on at the input shaft [N.m]: the
    /// model's torque when the TM command acts, corrected by the ECU report
    /// (`engine_model.rs`), within the clutch's capacity at the measured
    /// pressure while C0 is locked or slipping (so the fill hands over as a
    /// releasing clutch's pressure falls, not in one step when it starts
    /// to slip); 0 with C0 open.
    #[inline]
    pub fn eng_fill(&self, p: &CommonParams, u: &ControllerInputs) -> f64 {
        if u.bus.clutch_state == ClutchState::Open {
            return 0.0;
        }
        let cap = p.clutch.capacity(u.bus.p_clutch);
        let mut em = p.engine_model;
        em.t_ahead = (em.t_ahead + self.delay_offset(p)).max(0.0);
        self.eng_model.fill_torque(&em, u.bus.t_eng, p.ts).clamp(-cap, cap)
    }
}

/// Output-shaft acceleration [rad/s^2] from the measured vehicle
/// acceleration.
#[inline]
pub fn output_shaft_accel(p: &CommonParams, u: &ControllerInputs) -> f64 {
    u.bus.a_veh * p.driveline.i0 / p.driver.r_wheel_m
}

/// ISG command while S0 engages gear `g`: ramped at `T_isg_unload_rate`
/// toward the torque that passes nothing across S0
/// (`driveline::Params::isg_hold_torque`, with `t_eng_in` [N.m] the engine
/// torque at the input shaft it counts on: the report, or the TM fill's
/// estimate while the engine request ramps) with the slip held near zero
/// until S0 is in (`sync_hold.rs`), within the ISG's limit.
pub fn isg_engage_hold(core: &Core, p: &CommonParams, u: &ControllerInputs, g: i32, t_eng_in: f64, h: f64) -> f64 {
    let dl = &p.driveline;
    let lim = dl.isg_limit(u.bus.w_in);
    let locked = u.bus.clutch_state == ClutchState::Locked;
    let hold = dl.isg_hold_torque(dl.ig(g), output_shaft_accel(p, u), locked, t_eng_in);
    let slip = u.bus.w_in - dl.ig(g) * u.bus.w_out;
    let k = p.sync_hold.gain(dl.input_inertia(locked), dl.i1, core.delay_offset(p));
    rate_limit(core.cmd.t_isg, (hold - k * slip).clamp(-lim, lim), p.ramp.t_isg_unload_rate, h)
}

/// Gear for hybrid drive at speed `v` [m/s] (shift points of `mode.rs`).
#[inline]
pub fn gear_for_speed(p: &mode::Params, v: f64) -> i32 {
    if v > p.v_up {
        2
    } else {
        1
    }
}

/// Margin of the engine torque's arrival test [N.m]: the spread of the
/// engine's friction between idle and about 2300 r/min around a constant
/// estimate (see [`redistribute_at`]).
const ENG_ARRIVED_MARGIN_NM: f64 = 3.0;

/// Mode 8: the engine counts as out when the model's torque is below this
/// [N.m] with the request ramped out ...
const ENG_OUT_TORQUE_NM: f64 = 5.0;
/// ... or this long [s] after the mode began.
const ENG_OUT_MAX_S: f64 = 1.0;

/// Torque redistribution toward the hybrid split (stage 6 and shift
/// reload) at the shared rates of [`RampParams`]: see [`redistribute_at`]
/// with `eng_tol = 0`.
pub fn redistribute(core: &mut Core, p: &CommonParams, u: &ControllerInputs, h: f64) -> bool {
    let how = Redistribution { eng_rate: p.ramp.t_eng_rate, isg_rate: p.ramp.t_isg_rate, eng_tol: 0.0, eng_loss: 0.0 };
    redistribute_at(core, p, u, h, &how)
}

/// How [`redistribute_at`] moves the requests and when the engine torque
/// counts as arrived.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Redistribution {
    /// Rate of the engine request toward its split target [N.m/s].
    pub eng_rate: f64,
    /// Rate of the ISG request toward its split target [N.m/s].
    pub isg_rate: f64,
    /// Arrival tolerance of the engine's report as a fraction of its target
    /// [-]; 0: arrived when the report settles.
    pub eng_tol: f64,
    /// The engine's own friction below the combustion request [N.m].
    pub eng_loss: f64,
}

/// Torque redistribution toward the hybrid split: engine and ISG requests
/// move to their split targets at `how.eng_rate`, `how.isg_rate`, the TM
/// fills from the engine's torque report and the ISG command (so the wheel
/// torque follows the demand however fast the engine ramps). Returns true
/// when the requests have reached the targets and the engine torque has
/// arrived: with `eng_tol > 0` when its report (crankshaft torque,
/// `eng_loss` below the combustion request) is within
/// `eng_tol*T_eng* + 3 N.m` of `T_eng* - eng_loss`, `T_eng*` its target
/// share (the 3 N.m cover the spread of the engine's friction between idle
/// and about 2300 r/min around a constant estimate, which matters when the
/// target share is small or zero); with `eng_tol = 0` when its report
/// changes slower than `T_eng_settle_rate`.
pub fn redistribute_at(core: &mut Core, p: &CommonParams, u: &ControllerInputs, h: f64, how: &Redistribution) -> bool {
    let &Redistribution { eng_rate, isg_rate, eng_tol, eng_loss } = how;
    let dl = &p.driveline;
    let gear = core.gear_target;
    let ig = dl.ig(gear);
    let tgt = split::hybrid(&p.split, dl, core.t_dem, gear, &u.bus);
    core.cmd.t_eng = rate_limit(core.cmd.t_eng, tgt.t_eng, eng_rate, h);
    core.cmd.t_isg = rate_limit(core.cmd.t_isg, tgt.t_isg, isg_rate, h);
    let engaged_ig = if u.bus.sync_state == gear { ig } else { 0.0 };
    let t_eng_in = core.eng_fill(p, u);
    let f = split::fill_tm_and_brake(
        dl,
        core.t_dem,
        InputSide { ig: engaged_ig, t_eng: t_eng_in, t_isg: core.cmd.t_isg },
        u.bus.w_out,
    );
    core.cmd.t_tm = f.t_tm;
    core.cmd.t_brake = f.t_brake;
    core.cmd.ign = true;
    core.cmd.sync = gear;
    let arrived = if eng_tol > 0.0 {
        (u.bus.t_eng - (tgt.t_eng - eng_loss)).abs() <= eng_tol * tgt.t_eng.abs() + ENG_ARRIVED_MARGIN_NM
    } else {
        ((u.bus.t_eng - core.t_eng_prev) / h).abs() < p.ramp.t_eng_settle_rate
    };
    (core.cmd.t_eng - tgt.t_eng).abs() < 1e-6
        && (core.cmd.t_isg - tgt.t_isg).abs() < 1e-6
        && arrived
        && core.t_in_mode > 0.0
}

/// The controller: shared core plus a strategy.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(bound = "S: Strategy")]
pub struct Controller<S: Strategy> {
    /// Parameters shared by both strategies.
    pub p: CommonParams,
    /// The strategy with its parameters and state.
    pub s: S,
    pub u: ControllerInputs,
    pub y: ControllerOutputs,
    pub core: Core,
}

impl<S: Strategy> Controller<S> {
    /// Validate parameters and set the initial outputs; sample 0 is due at
    /// time 0.
    pub fn init(&mut self, log: &mut dyn EventLog) -> Result<(), String> {
        self.init_at(0.0, log)
    }

    /// [`Controller::init`] with sample 0 due at `start_time` [s].
    pub fn init_at(&mut self, start_time: f64, log: &mut dyn EventLog) -> Result<(), String> {
        self.p.validate()?;
        self.s.validate()?;
        self.core = Core::default();
        self.core.clock = SampleClock::new(start_time);
        self.core.driver.reset(self.u.v_target, self.u.bus.v_veh);
        self.write_outputs();
        log.event(format_args!("controller initialized, Ts = {} s", self.p.ts));
        Ok(())
    }

    /// Advance from `t` by any `h` > 0 [s] as a sampled-data system: every
    /// sample due in `[t, t + h)` runs, in order, with the inputs held (none
    /// for a step that crosses no sample instant, several for a long one);
    /// the outputs hold the last sample's values. A sample instant within
    /// round-off of `t + h` belongs to the next step
    /// ([`fmi_layer::sample::sample_tolerance`]).
    pub fn step(&mut self, t: f64, h: f64, log: &mut dyn EventLog) -> Result<(), String> {
        let ts = self.p.ts;
        for k in self.core.clock.advance(t + h, ts)? {
            let tk = self.core.clock.time(k, ts);
            self.sample(tk, log);
        }
        Ok(())
    }

    /// Log what a transition from the current mode to `next` at `t` [s]
    /// means: an abort (crank timeout or late switch), lost measurements
    /// and their return.
    fn log_mode_events(&self, t: f64, next: Mode, obs: &Observations, log: &mut dyn EventLog) {
        if next == Mode::Abort && self.core.mode != Mode::Abort {
            if self.core.mode == Mode::Trigger {
                log.event(format_args!(
                    "t={t:.2} s: crank timeout: the engine did not fire within t_crank_max = {} s (w_eng {:.0} r/min, \
                        clutch pressure command {:.0} kPa); E-to-H aborted (mode 11), clutch open, engine off, back to \
                            electric drive; next attempt after t_crank_retry = {} s",
                    self.p.mode.t_crank_max,
                    self.u.bus.w_eng / RPM,
                    self.core.clutch.p_cmd / 1e3,
                    self.p.mode.t_crank_retry
                ));
            } else {
                let waited = if obs.t_engaging > 0.0 { " (S0 engaging for t_engage_max)" } else { "" };
                log.event(format_args!(
                    "t={t:.2} s: mode {} not done t_switch_max = {} s after its start{waited} (S0 {} for gear {}, dn \
                        across S0 {:.0} r/min); aborted (mode 11): fuel cut (where the engine drives the wheels, once \
                            its torque is ramped out), clutch open, back to electric drive; next attempt after \
                                t_crank_retry = {} s",
                    self.core.mode.code(),
                    self.p.mode.t_switch_max,
                    self.u.bus.sync_state,
                    self.core.gear_target,
                    obs.dn_s0,
                    self.p.mode.t_crank_retry
                ));
            }
        }
        let (m, h) = (&self.p.mode, self.p.ts);
        if m.waits_for_engagement(obs.t_engaging)
            && !obs.engaged
            && obs.t_switch >= m.t_switch_max
            && obs.t_switch - h < m.t_switch_max
        {
            log.event(format_args!(
                "t={t:.2} s: mode {} at t_switch_max = {} s with S0 engaging gear {} for {:.2} s (dn across S0 {:.0} \
                    r/min): waited for up to t_engage_max = {} s of engagement",
                self.core.mode.code(),
                m.t_switch_max,
                self.core.gear_target,
                obs.t_engaging,
                obs.dn_s0,
                m.t_engage_max
            ));
        }
        if next == Mode::MeasurementLost && self.core.mode != Mode::MeasurementLost {
            let t_lost = self.p.mode.t_frame_lost;
            log.event(format_args!(
                "t={t:.2} s: frames lost: {} not advancing for more than t_frame_lost = {t_lost} s: mode 12, engine \
                    off, clutch open, the TM drives on the driver's feedforward alone",
                self.core.frames.lost_ecu(t_lost).unwrap_or("an alive counter")
            ));
        }
        if self.core.mode == Mode::MeasurementLost && next != Mode::MeasurementLost {
            log.event(format_args!(
                "t={t:.2} s: frames received again (every alive counter advancing): back to electric drive"
            ));
        }
    }

    /// One controller sample at time `t` [s].
    pub fn sample(&mut self, t: f64, log: &mut dyn EventLog) {
        let h = self.p.ts;
        let (p, u) = (&self.p, &self.u);
        let dl = &p.driveline;
        let d = self.core.driver.update(&p.driver, h, u.v_target, u.bus.v_veh);

        // mode machine (pure transition)
        let meas_lost = self.core.frames.update(&u.alive, p.mode.t_frame_lost, h);
        let ig_t = dl.ig(self.core.gear_target);
        let dn_s0 = (u.bus.w_in - ig_t * u.bus.w_out).abs() / RPM;
        let engaging = match self.core.mode {
            Mode::SyncEngage => u.bus.sync_state != self.core.gear_target,
            Mode::Upshift | Mode::Downshift => self.core.shift_phase == ShiftPhase::Engage,
            _ => false,
        } && dn_s0 <= mode::DN_S0_RESYNC * p.mode.dn_s0;
        self.core.t_engaging = if engaging { self.core.t_engaging + h } else { 0.0 };
        let obs = Observations {
            v: u.bus.v_veh,
            a_ref: self.core.driver.a_ref,
            t_dem: d.t_dem,
            t_in_mode: self.core.t_in_mode,
            engine_state: u.bus.engine_state,
            clutch_state: u.bus.clutch_state,
            sync_state: u.bus.sync_state,
            gear_target: self.core.gear_target,
            dn_c0: (u.bus.w_eng - u.bus.w_in).abs() / RPM,
            dn_s0,
            redistributed: self.core.redistributed,
            shift_done: self.core.shift_done,
            crank_timed_out: self.core.crank_timed_out,
            t_switch: self.core.t_switch,
            meas_lost,
            engaged: match self.core.mode {
                Mode::SyncEngage => u.bus.sync_state == self.core.gear_target,
                Mode::Upshift | Mode::Downshift => self.core.shift_phase == ShiftPhase::Reload,
                _ => false,
            },
            t_engaging: self.core.t_engaging,
        };
        let next = mode::next(self.core.mode, &obs, &p.mode);
        self.log_mode_events(t, next, &obs, log);
        if next != self.core.mode {
            log.event(format_args!(
                "t={t:.2} s: mode {} -> {} at {:.2} km/h",
                self.core.mode.code(),
                next.code(),
                u.bus.v_veh * 3.6
            ));
            self.enter(next);
        } else {
            self.core.entered = false;
        }

        // the wheel torque the split distributes: the jerk-limited path of the
        // demand within what the drive delivers in this mode (torque_path.rs),
        // then the backlash crossing (lash.rs, last: the crossing's rates are
        // what reaches the flanks)
        let (p, u) = (&self.p, &self.u);
        self.core.t_drv = d.t_dem;
        let cap = self.deliverable();
        let rate_max = p.driver.j_dem * p.driver.m_eq_kg * p.driver.r_wheel_m;
        let path = self.core.path.update(&p.path, d.t_dem.min(cap), d.t_dem, rate_max, h);
        self.core.t_dem = p.lash.limit(&mut self.core.lash, self.core.t_dem, path, h);

        let adapted_before = self.core.clutch.adapted;
        match self.core.mode {
            Mode::Electric => self.electric(h),
            Mode::Hybrid => self.hybrid(h),
            Mode::HybridToElectric | Mode::Abort => self.hybrid_to_electric(h),
            Mode::MeasurementLost => self.measurement_lost(d.t_ff, h),
            Mode::Upshift | Mode::Downshift => self.shift(h),
            _ => {
                self.s.e2h_step(&mut self.core, p, u, h);
                // active damping from S0 engagement on (both strategies)
                if self.core.mode == Mode::TorqueRedistribution
                    && u.bus.sync_state == self.core.gear_target
                    && p.damping.k > 0.0
                {
                    self.core.cmd.t_tm += self.core.damping(p, u, 1.0, h);
                }
            }
        }
        // brake blending near standstill (every mode; blend.rs)
        let (p, u) = (&self.p, &self.u);
        let dl = &p.driveline;
        self.core.blend.update(u.bus.v_veh, h);
        let (t_tm, t_brake) = (&mut self.core.cmd.t_tm, &mut self.core.cmd.t_brake);
        self.core.blend.apply(dl, u.bus.w_out, t_tm, t_brake);
        if self.core.clutch.adapted && !adapted_before {
            self.core.cranks_adapted += 1;
            log.event(format_args!(
                "t={t:.2} s: engine not turning (w_eng {:.0} r/min < n_crank_turn = {} r/min) {} s after the crank \
                    pressure command; crank pressure rising at {} p_max/s up to {} p_max (the adaptation in {} of {} \
                        cranks so far)",
                u.bus.w_eng / RPM,
                p.crank.n_turn,
                p.crank.t_wait,
                p.crank.rate,
                p.crank.frac_max,
                self.core.cranks_adapted,
                self.core.cranks
            ));
        }
        self.core.t_in_mode += h;
        self.core.t_switch += h;
        self.core.t_eng_prev = u.bus.t_eng;
        self.write_outputs();
        let sent = if self.y.cmd.ign_enable { self.y.cmd.t_eng_req } else { 0.0 };
        self.core.eng_model.update(&self.p.engine_model, sent, h);
        self.core.loop_delay.update(&self.p.loop_delay, self.u.bus.t_tm, self.y.cmd.t_tm_req, h);
    }

    fn enter(&mut self, m: Mode) {
        let c = &mut self.core;
        // an abort with the engine driving the wheels (C0 locked, S0 in a
        // gear) ramps the engine out like mode 8 before the fuel cut; one
        // with the engine off the wheels cuts the fuel and opens C0 at once
        let engine_on_wheels = self.u.bus.sync_state != SyncState::Neutral
            && self.u.bus.clutch_state == ClutchState::Locked
            && c.mode != Mode::Trigger;
        c.crank_aborted = m == Mode::MeasurementLost
            || (m == Mode::Abort && !engine_on_wheels)
            || (m == Mode::HybridToElectric && c.mode == Mode::Trigger);
        if matches!(m, Mode::Trigger | Mode::Upshift | Mode::Downshift) {
            c.t_switch = 0.0;
        }
        if m == Mode::Abort {
            c.crank_timed_out = true;
        }
        c.mode = m;
        c.t_in_mode = 0.0;
        c.entered = true;
        c.redistributed = false;
        c.shift_done = false;
        match m {
            Mode::Trigger => {
                c.gear_target = self.s.e2h_gear(&self.p.mode, self.u.bus.v_veh, self.u.bus.sync_state);
                c.crank_timed_out = false;
                c.cranks += 1;
            }
            Mode::Upshift => {
                c.gear_target = 2;
                c.shift_phase = ShiftPhase::Unload;
            }
            Mode::Downshift => {
                c.gear_target = 1;
                c.shift_phase = ShiftPhase::Unload;
            }
            Mode::HybridToElectric | Mode::Abort => {
                c.gear_target = 1;
                c.shift_phase = ShiftPhase::Unload;
                c.fuel_cut = false;
            }
            _ => {}
        }
    }

    /// Wheel torque [N.m] the drive delivers in the current mode, the
    /// limit of the torque path (`torque_path.rs`): in electric drive the
    /// TM and, with S0 in gear, the ISG at their limits; in the E-to-H
    /// stages 2..5 the TM alone where the strategy puts S0 in neutral
    /// (until S0 engages the target gear), else the TM and the ISG; in
    /// stage 6 the TM, the ISG and the engine torque the fill counts on;
    /// unbounded in the other modes.
    fn deliverable(&self) -> f64 {
        let (p, u, c) = (&self.p, &self.u, &self.core);
        let dl = &p.driveline;
        let tm = dl.tm_limit(u.bus.w_out) * dl.i2 * dl.i0;
        let isg = |gear: i32| dl.isg_limit(u.bus.w_in) * dl.i1 * dl.ig(gear) * dl.i0;
        let g = c.gear_target;
        let engaged = u.bus.sync_state == g;
        let eng = if engaged { c.eng_fill(p, u).max(0.0) * dl.ig(g) * dl.i0 } else { 0.0 };
        match c.mode {
            Mode::Electric => tm + isg(u.bus.sync_state),
            Mode::Trigger | Mode::SpeedRegulation | Mode::ClutchLock | Mode::SyncEngage => {
                if !S::NEUTRAL_IN_SWITCH {
                    tm + isg(u.bus.sync_state)
                } else if c.mode == Mode::SyncEngage && engaged {
                    tm + isg(g) + eng
                } else {
                    tm
                }
            }
            Mode::TorqueRedistribution => tm + isg(u.bus.sync_state) + eng,
            _ => f64::INFINITY,
        }
    }

    fn electric(&mut self, h: f64) {
        let (p, u) = (&self.p, &self.u);
        // the ISG drives only through an engaged S0 (after an abort S0 may
        // be in neutral: the TM drives alone)
        let gear = if u.bus.sync_state == SyncState::Gear1 { 1 } else { 0 };
        let dl = &p.driveline;
        let t = split::electric(&p.split, dl, self.core.t_dem, gear, &u.bus);
        let c = &mut self.core;
        // the ISG's share moves at t_isg_rate (S0 engaging after an abort at
        // full load, or mode 8 handing over, would otherwise step it), the
        // TM and the brake fill around it; out of gear it drives nothing
        let t_isg = if gear == 1 { rate_limit(c.cmd.t_isg, t.t_isg, p.ramp.t_isg_rate, h) } else { 0.0 };
        let f = split::fill_tm_and_brake(dl, c.t_dem, InputSide { ig: dl.ig(gear), t_eng: 0.0, t_isg }, u.bus.w_out);
        c.gear_target = 1;
        c.cmd = Commands { t_eng: 0.0, ign: false, t_isg, t_tm: f.t_tm, sync: 1, t_brake: f.t_brake };
        c.clutch.update(&p.clutch, 0.0, f64::INFINITY, h);
    }

    fn hybrid(&mut self, h: f64) {
        let (p, u) = (&self.p, &self.u);
        let c = &mut self.core;
        let gear = u.bus.sync_state.max(1);
        c.gear_target = gear;
        let tgt = split::hybrid(&p.split, &p.driveline, c.t_dem, gear, &u.bus);
        c.cmd.t_eng = rate_limit(c.cmd.t_eng, tgt.t_eng, p.ramp.t_eng_rate, h);
        c.cmd.t_isg = rate_limit(c.cmd.t_isg, tgt.t_isg, p.ramp.t_isg_rate, h);
        let t_eng_in = c.eng_fill(p, u);
        let f = split::fill_tm_and_brake(
            &p.driveline,
            c.t_dem,
            InputSide { ig: p.driveline.ig(gear), t_eng: t_eng_in, t_isg: c.cmd.t_isg },
            u.bus.w_out,
        );
        c.cmd.t_tm = f.t_tm;
        c.cmd.t_brake = f.t_brake;
        c.cmd.ign = true;
        c.cmd.sync = gear;
        c.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
        let c = &mut self.core;
        match c.damper.hold_weight(&p.damping, c.t_in_mode) {
            Some(w) if u.bus.sync_state == c.gear_target => c.cmd.t_tm += c.damping(p, u, w, h),
            _ => c.damper.on = false,
        }
    }

    /// S0 into gear `g` with C0 locked or open: neutral, ISG speed
    /// synchronization by the strategy, engage at abs(dn) < dn_s0. Sets the
    /// ISG and S0 commands; returns true once S0 reports gear `g`.
    fn sync_to_gear(&mut self, g: i32, h: f64) -> bool {
        let (p, u) = (self.p, self.u);
        let dw2 = u.bus.w_in - p.driveline.ig(g) * u.bus.w_out;
        if u.bus.sync_state == g && self.core.shift_phase == ShiftPhase::Engage {
            return true;
        }
        if u.bus.sync_state == SyncState::Neutral {
            let start = self.core.shift_phase == ShiftPhase::Unload;
            if start {
                self.core.shift_phase = ShiftPhase::Synchronize;
            }
            self.core.cmd.t_isg = if self.core.shift_phase == ShiftPhase::Engage {
                isg_engage_hold(&self.core, &p, &u, g, u.bus.t_eng, h)
            } else {
                self.s.isg_sync(&self.core, &p, &u, ShaftSync { dw2, start }, h)
            };
            let near = dw2.abs() < p.mode.dn_s0 * RPM;
            if near {
                self.core.shift_phase = ShiftPhase::Engage;
            } else if dw2.abs() > mode::DN_S0_RESYNC * p.mode.dn_s0 * RPM {
                self.core.shift_phase = ShiftPhase::Synchronize;
            }
        }
        self.core.cmd.sync = if self.core.shift_phase == ShiftPhase::Engage { g } else { SyncState::Neutral.code() };
        false
    }

    /// Mode 12: the measured speeds are lost; engine off, C0 open, the TM
    /// alone drives the car on the driver's feedforward `t_ff` [N.m] (road
    /// load and inertia of the reference speed), S0 left as it is.
    fn measurement_lost(&mut self, t_ff: f64, h: f64) {
        let p = self.p;
        let c = &mut self.core;
        c.t_dem = t_ff;
        c.path.reset(t_ff);
        let f = split::fill_tm_and_brake(&p.driveline, t_ff, InputSide::NONE, self.u.bus.w_out);
        c.cmd = Commands {
            t_eng: 0.0,
            ign: false,
            t_isg: 0.0,
            t_tm: f.t_tm,
            sync: self.u.bus.sync_state.max(1),
            t_brake: f.t_brake,
        };
        c.clutch.update(&p.clutch, 0.0, f64::INFINITY, h);
    }

    /// Mode 8: engine torque ramped out (TM fills from the torque report),
    /// then fuel cut and C0 released along a capacity ramp
    /// (`clutch_pressure::State::release`); S0 re-engaged in gear 1 first if
    /// an aborted switch left it in neutral.
    fn hybrid_to_electric(&mut self, h: f64) {
        let (p, u) = (self.p, self.u);
        let dl = &p.driveline;
        // S0 out of gear 1 with the engine off the wheels (in neutral, a
        // crank abort, or C0 open after the engine was ramped out)
        let off_wheels = u.bus.sync_state == SyncState::Neutral
            || self.core.crank_aborted
            || (self.core.fuel_cut && u.bus.clutch_state == ClutchState::Open);
        if u.bus.sync_state != SyncState::Gear1 && off_wheels {
            // aborted switch: C0 open, fuel cut, the ISG synchronizes gear 1
            if self.core.shift_phase == ShiftPhase::Reload {
                self.core.shift_phase = ShiftPhase::Unload;
            }
            let c = &mut self.core;
            c.cmd.t_eng = 0.0;
            c.cmd.ign = false;
            c.clutch.update(&p.clutch, 0.0, f64::INFINITY, h);
            self.sync_to_gear(1, h);
            let c = &mut self.core;
            let f = split::fill_tm_and_brake(dl, c.t_dem, InputSide::NONE, u.bus.w_out);
            c.cmd.t_tm = f.t_tm;
            c.cmd.t_brake = f.t_brake;
            return;
        }
        let c = &mut self.core;
        c.shift_phase = ShiftPhase::Reload;
        c.cmd.t_eng = rate_limit(c.cmd.t_eng, 0.0, p.ramp.t_eng_out_rate, h);
        c.cmd.t_isg = rate_limit(c.cmd.t_isg, 0.0, p.ramp.t_isg_rate, h);
        // a switch aborted in mode 2 (crank timeout, v_abort) has no engine
        // torque to ramp out: fuel cut and C0 open at once, the lock
        // pressure would only drag the stopped engine
        if c.crank_aborted {
            c.cmd.t_eng = 0.0;
        }
        // the engine is out once its request is ramped out and the engine
        // model says its torque has decayed (not from the report, which may
        // carry compression pulses); the fuel cut is latched for the rest of
        // the mode, so the engine never fires again on the way out
        let out = (c.cmd.t_eng <= 0.0 && c.eng_model.torque < ENG_OUT_TORQUE_NM)
            || c.crank_aborted
            || c.t_in_mode > ENG_OUT_MAX_S;
        c.fuel_cut |= out;
        if c.fuel_cut {
            c.cmd.ign = false;
            c.cmd.t_eng = 0.0;
            if c.crank_aborted {
                c.clutch.update(&p.clutch, 0.0, f64::INFINITY, h);
            } else {
                c.clutch.release(
                    &p.clutch,
                    p.ramp.release_margin * u.bus.t_eng.abs() + RELEASE_OFFSET_NM,
                    p.ramp.t_release_rate,
                    h,
                );
            }
        } else {
            c.cmd.ign = true;
            c.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
        }
        let t_eng_in = c.eng_fill(&p, &u);
        let ig = dl.ig(u.bus.sync_state);
        let f =
            split::fill_tm_and_brake(dl, c.t_dem, InputSide { ig, t_eng: t_eng_in, t_isg: c.cmd.t_isg }, u.bus.w_out);
        c.cmd.t_tm = f.t_tm;
        c.cmd.t_brake = f.t_brake;
        // S0 stays in the gear the engine drives through until C0 is open
        c.cmd.sync = u.bus.sync_state.max(1);
    }

    /// Modes 9/10: unload S0 (the ISG absorbs the engine torque, the TM
    /// fills), neutral, ISG speed synchronization (strategy), engage,
    /// reload (redistribution). C0 stays locked.
    fn shift(&mut self, h: f64) {
        let (p, u) = (self.p, self.u);
        let dl = &p.driveline;
        let g_new = self.core.gear_target;
        if self.core.entered {
            self.core.shift_phase = ShiftPhase::Unload;
        }
        let c = &mut self.core;
        c.cmd.ign = true;
        c.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
        if c.shift_phase == ShiftPhase::Reload || (u.bus.sync_state == g_new && c.shift_phase == ShiftPhase::Engage) {
            if c.shift_phase != ShiftPhase::Reload {
                c.t_reload = 0.0;
            }
            c.shift_phase = ShiftPhase::Reload;
            // the reload ends when the torques have arrived, at the latest
            // after t_redist_max (as stage 6): the hybrid mode carries on
            // from the requests where they are
            c.shift_done = redistribute(c, &p, &u, h) || c.t_reload >= p.mode.t_redist_max;
            c.t_reload += h;
            return;
        }
        c.cmd.t_eng = rate_limit(c.cmd.t_eng, 0.0, p.ramp.t_eng_out_rate, h);
        if u.bus.sync_state != SyncState::Neutral && u.bus.sync_state != g_new {
            // unload: the ISG cancels the engine torque at the input shaft
            let g_old = u.bus.sync_state;
            let lim = dl.isg_limit(u.bus.w_in);
            let t_isg_tgt = (-u.bus.t_eng / dl.i1).clamp(-lim, lim);
            c.cmd.t_isg = rate_limit(c.cmd.t_isg, t_isg_tgt, p.ramp.t_isg_unload_rate, h);
            let f = split::fill_tm_and_brake(
                dl,
                c.t_dem,
                InputSide { ig: dl.ig(g_old), t_eng: c.eng_fill(&p, &u), t_isg: c.cmd.t_isg },
                u.bus.w_out,
            );
            c.cmd.t_tm = f.t_tm;
            c.cmd.t_brake = f.t_brake;
            c.cmd.sync = if (u.bus.t_eng + dl.i1 * c.cmd.t_isg).abs() < p.ramp.t_unload_tol {
                SyncState::Neutral.code()
            } else {
                g_old
            };
            return;
        }
        self.sync_to_gear(g_new, h);
        let c = &mut self.core;
        let ig = if u.bus.sync_state == g_new { dl.ig(g_new) } else { 0.0 };
        let f = split::fill_tm_and_brake(
            dl,
            c.t_dem,
            InputSide { ig, t_eng: c.eng_fill(&p, &u), t_isg: c.cmd.t_isg },
            u.bus.w_out,
        );
        c.cmd.t_tm = f.t_tm;
        c.cmd.t_brake = f.t_brake;
    }

    fn write_outputs(&mut self) {
        let dl = &self.p.driveline;
        let c = &self.core;
        let lim_isg = dl.isg_limit(self.u.bus.w_in);
        let lim_tm = dl.tm_limit(self.u.bus.w_out);
        self.y = ControllerOutputs {
            cmd: interface::Commands {
                t_eng_req: c.cmd.t_eng.clamp(0.0, dl.t_eng_max),
                ign_enable: c.cmd.ign,
                t_isg_req: c.cmd.t_isg.clamp(-lim_isg, lim_isg),
                t_tm_req: c.cmd.t_tm.clamp(-lim_tm, lim_tm),
                p_clutch_cmd: c.clutch.p_cmd.clamp(0.0, self.p.clutch.p_max),
                sync_cmd: c.cmd.sync,
                t_brake_req: c.cmd.t_brake.max(0.0),
            },
            mode: c.mode.code(),
            t_dem: c.t_drv,
            v_ref: c.driver.v_ref,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BaselineController, CoordinatedController};
    use fmi_layer::interface::EngineState;
    use fmi_layer::NoLog;

    /// A shift late on `t_switch_max` with the engine driving the wheels
    /// (C0 locked, S0 still in the old gear) aborts to mode 11 without a
    /// fuel cut in one step: the engine request ramps out at
    /// `t_eng_out_rate` with the ignition on, and only then is the fuel cut;
    /// the same shift once S0 has engaged the new gear completes instead.
    fn late_shift<S: Strategy>(mut c: Controller<S>) {
        c.init(&mut NoLog).unwrap();
        let h = c.p.ts;
        c.u.bus = BusSignals {
            v_veh: 15.0,
            w_eng: 200.0,
            w_in: 200.0,
            w_out: 150.0,
            t_eng: 140.0,
            clutch_state: ClutchState::Locked.code(),
            sync_state: SyncState::Gear1.code(),
            engine_state: EngineState::Running.code(),
            ..Default::default()
        };
        c.u.v_target = 15.0;
        c.core.driver.reset(15.0, 15.0);
        c.core.mode = Mode::Upshift;
        c.core.gear_target = 2;
        c.core.shift_phase = ShiftPhase::Unload;
        c.core.cmd.t_eng = 140.0;
        c.core.cmd.ign = true;
        let engaged = {
            let mut e = c.clone();
            e.core.shift_phase = ShiftPhase::Reload;
            e.core.t_switch = c.p.mode.t_switch_max + 0.1;
            e
        };
        c.core.t_switch = c.p.mode.t_switch_max + 0.1;
        let mut alive = [0; 5];
        let mut t = 0.0;
        let mut t_eng = vec![];
        for _ in 0..20 {
            alive.iter_mut().for_each(|a| *a = (*a + 1) % 16);
            c.u.alive = alive;
            c.sample(t, &mut NoLog);
            assert_eq!(c.core.mode, Mode::Abort);
            t_eng.push((c.core.cmd.t_eng, c.core.cmd.ign));
            t += h;
        }
        let step = c.p.ramp.t_eng_out_rate * h;
        assert!(t_eng[0].1 && (t_eng[0].0 - (140.0 - step)).abs() < 1e-9, "first sample of the abort: {:?}", t_eng[0]);
        for w in t_eng.windows(2) {
            assert!(w[0].0 - w[1].0 <= step + 1e-9, "engine request falls faster than t_eng_out_rate: {t_eng:?}");
        }
        let mut e = engaged;
        e.u.alive = [1; 5];
        e.u.bus.sync_state = SyncState::Gear2.code();
        e.sample(0.0, &mut NoLog);
        assert_ne!(e.core.mode, Mode::Abort, "an engaged shift aborted");
    }

    #[test]
    fn late_shift_with_the_engine_on_the_wheels_ramps_out() {
        late_shift(CoordinatedController::default());
        late_shift(BaselineController::default());
    }
}
