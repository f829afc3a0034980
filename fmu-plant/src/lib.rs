//! DhtPlant: the P2+P3 two-speed dedicated hybrid transmission vehicle of
//! Zhang et al. (Actuators 2026, 15(4), 217), Section 2, with the
//! corrections of docs/design.md section 3.
//!
//! Engine -- wet clutch C0 -- AMT input shaft (ISG through i1) --
//! synchronizer S0 (neutral / 1.553 / 0.873) -- output shaft (TM through
//! i2) -- final drive i0 -- compliant half shafts -- wheels and vehicle.
//!
//! One module per component (`bus`, `engine`, `clutch`, `motor`,
//! `synchronizer`, `driveline`, `vehicle`, `brake`, `energy`), each with its
//! parameters (declared once, in its `parameter_table!`: FMI name, value
//! reference, unit, bounds, default, preset values, source), state and
//! update; `presets` names the `ideal`, `realistic` and `hcu` parameter
//! sets that those rows define; this file holds the model struct, the
//! substep loop and the mode logic. Direct Rust use:
//!
//! ```
//! use fmi_layer::FmuModel;
//! let mut p = fmu_plant::DhtPlant::default();
//! p.initialize(0.0, &mut fmi_layer::NoLog).unwrap();
//! p.u.t_tm_req = 50.0;
//! for k in 0..100 {
//!     p.do_step(k as f64 * 0.01, 0.01, &mut fmi_layer::NoLog).unwrap();
//! }
//! assert!(p.y.v_veh > 0.1);
//! ```
#![forbid(unsafe_code)]

pub mod actuator;
pub mod brake;
pub mod bus;
pub mod clutch;
mod docs;
pub mod driveline;
pub mod energy;
pub mod engine;
pub mod motor;
pub mod presets;
pub mod synchronizer;
mod variables;
pub mod vehicle;

use actuator::{sanitize, RPM};
use brake::{BrakeParams, BrakeState, BrakeTable};
use bus::{BusParams, BusSignals, BusTable, ChangeLine, DelayLine, Frames, Measured, Sent, N_ECU};
use clutch::{ClutchMode, ClutchParams, ClutchState, ClutchTable};
use driveline::{DrivelineParams, DrivelineState, DrivelineTable, Link, Loads, Segments, Solution, Substep};
use energy::EnergyState;
use engine::{EcuView, EngineParams, EngineState, EngineTable};
use fmi_layer::params::ParamTable;
use fmi_layer::{interface, DefaultExperiment, EventLog, FmuModel, Variable};
use motor::{IsgTable, MotorParams, MotorState, TmTable};
use serde::{Deserialize, Serialize};
use synchronizer::{SyncAction, SyncInputs, SyncParams, SyncState, SyncTable};
use vehicle::{VehicleParams, VehicleState, VehicleTable};

/// All parameters of the plant (each one is an FMI parameter; sources in
/// the variable table).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    pub engine: EngineParams,
    pub clutch: ClutchParams,
    pub isg: MotorParams,
    pub tm: MotorParams,
    pub sync: SyncParams,
    pub driveline: DrivelineParams,
    pub vehicle: VehicleParams,
    pub brake: BrakeParams,
    pub bus: BusParams,
    /// Fault: ISG torque capability factor [-] (1 healthy).
    pub fault_isg_derate: f64,
    /// Internal fixed step [s], 1e-5 <= h_int <= 1e-3.
    pub h_int: f64,
    /// Vehicle speed at the start time [m/s] (driveline turning with it).
    pub v_start: f64,
    /// Synchronizer state at the start time: 0 neutral, 1 or 2.
    pub sync_start: i32,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the plant as a whole (simulation, start state, the ISG derating fault): name, value
    /// reference, unit, bounds, default, preset values and the source of the default.
    pub PlantTable: PlantParams {
        fault_isg_derate = 1.0, real("fault_isg_derate", 1050, "1", 0.0, 1.0).in_presets(),
            "fault: ISG torque capability factor (1 healthy; logged when it first limits a request)";
        h_int = 1e-3, real("h_int", 1120, "s", 1e-5, 1e-3),
            "internal fixed step (a communication step that is not a multiple gets a shorter last substep); \
            docs/design.md: 1 ms or less; at least 10 us so a step cannot turn into an endless loop";
        v_start = 0.0, real("v_start", 1121, "m/s", 0.0, 70.0),
            "vehicle speed at the start time (driveline turning with it, half shaft untwisted); assumption: at rest";
        sync_start = 1, integer("sync_start", 1122).int_type(&interface::SYNC_STATE),
            "synchronizer state at the start time (0 neutral, 1, 2); assumption: gear 1 as in electric drive";
    }
}

impl Default for PlantParams {
    /// Every parameter at the default its component declares.
    fn default() -> Self {
        let mut p = PlantParams {
            engine: EngineTable::defaults(),
            clutch: ClutchTable::defaults(),
            isg: IsgTable::defaults(),
            tm: TmTable::defaults(),
            sync: SyncTable::defaults(),
            driveline: DrivelineTable::defaults(),
            vehicle: VehicleTable::defaults(),
            brake: BrakeTable::defaults(),
            bus: BusTable::defaults(),
            // set by PlantTable below
            fault_isg_derate: 0.0,
            h_int: 0.0,
            v_start: 0.0,
            sync_start: 0,
        };
        PlantTable::set_defaults(&mut p);
        p
    }
}

/// Bound of a motor torque request as received [N.m]: far beyond any
/// machine (each motor then limits it to its own torque and power curve).
const MOTOR_REQ_BOUND_NM: f64 = 1e6;

/// Inputs set by the controller: the interface's [`interface::Commands`]
/// (SI units; see docs/interface.md).
pub type PlantInputs = interface::Commands;

/// Outputs (SI units; see docs/interface.md).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    pub v_veh: f64,
    pub a_veh: f64,
    pub x_veh: f64,
    pub w_eng: f64,
    pub w_in: f64,
    pub w_out: f64,
    pub w_wheel: f64,
    pub w_isg: f64,
    pub w_tm: f64,
    pub t_clutch: f64,
    pub t_eng: f64,
    pub t_isg: f64,
    pub t_tm: f64,
    pub t_brake: f64,
    pub t_shaft: f64,
    pub p_clutch: f64,
    pub clutch_state: i32,
    pub sync_state: i32,
    pub engine_state: i32,
    pub n_stall: i32,
    /// Cumulative works of the energy audit [J] (the `E_*` outputs).
    pub energy: EnergyState,
    /// Stored energy [J].
    pub e_stored: f64,
    /// Audit residual [J].
    pub e_residual: f64,
    /// What the controller reads over the bus (`*_meas` outputs).
    pub meas: Measured,
    /// Alive counters of the last frames received, indexed by
    /// [`bus::Ecu`] (`alive_*` outputs).
    pub alive: [i32; N_ECU],
}

/// Private state of the plant.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct PlantState {
    initialized: bool,
    engine: EngineState,
    clutch: ClutchState,
    isg: MotorState,
    tm: MotorState,
    sync: SyncState,
    drive: DrivelineState,
    vehicle: VehicleState,
    brake: BrakeState,
    energy: EnergyState,
    /// Sanitized inputs as set at the last communication point.
    u: PlantInputs,
    /// Command latency line (inputs as they reach the ECU/MCUs/TCU).
    cmd_line: ChangeLine<PlantInputs>,
    /// Measurement latency line (the state the HCU's values are taken
    /// from, as it reaches the HCU); its output is the measurement leaving
    /// it at the last substep (without a latency: the one taken for the
    /// last frames sent).
    meas_line: DelayLine<Sensed>,
    /// The measurement frames and what the HCU received of them.
    frames: Frames,
    /// Faults logged once: ISG derate, clutch stuck open.
    isg_derate_logged: bool,
    clutch_fault_logged: bool,
    /// Synchronizer torque at the input shaft of the last substep [N.m].
    t_sync: f64,
    /// Brake torque applied in the last substep (magnitude) [N.m].
    t_brake: f64,
}

/// What the sensors and ECUs measure at a substep's end, before any
/// estimate: [`DhtPlant::measured`] makes the HCU's values of it when a frame
/// goes out (the latency line carries this, so that the estimates are made
/// only for the substeps whose values reach the HCU).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Sensed {
    /// Speeds of engine, input shaft, output shaft and wheels [rad/s].
    w: [f64; 4],
    /// Clutch pressure [Pa].
    p_clutch: f64,
    /// Engine torque at the crankshaft [N.m].
    t_eng: f64,
    /// What the engine's ECU reports from.
    ecu: EcuView,
    /// Delivered ISG and TM torques [N.m].
    t_isg: f64,
    t_tm: f64,
    clutch_state: i32,
    sync_state: i32,
}

/// Switches of the parameters that every substep of a communication step
/// asks, decided once per step (parameters change only between steps).
#[derive(Debug, Clone, Copy)]
struct StepPlan {
    /// The brake acts at once (no dead time, lag or rate limit).
    brake_instant: bool,
    /// A fault of the ISG or the clutch is set (it may have to be logged).
    faults: bool,
    /// The frames follow their own bus cycle (`t_can_frame` > 0).
    frames_timed: bool,
    /// Rolling resistance torque at the wheels [N.m] (`VehicleParams::rolling_torque`).
    t_roll: f64,
    /// Gravity along the road at the wheels [N.m] (`VehicleParams::grade_torque`).
    t_grade: f64,
}

impl StepPlan {
    fn of(p: &PlantParams) -> Self {
        StepPlan {
            brake_instant: p.brake.is_instant(),
            faults: p.fault_isg_derate < 1.0 || p.clutch.fault_stuck_open,
            frames_timed: p.bus.t_frame > 0.0,
            t_roll: p.vehicle.rolling_torque(),
            t_grade: p.vehicle.grade_torque(),
        }
    }
}

/// The plant model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DhtPlant {
    pub p: PlantParams,
    pub u: PlantInputs,
    pub y: PlantOutputs,
    s: PlantState,
    /// Segment inertias derived from `p` at initialization.
    pub(crate) seg: Segments,
}

impl Default for DhtPlant {
    fn default() -> Self {
        let p = PlantParams::default();
        let mut m = DhtPlant {
            p,
            u: PlantInputs::default(),
            y: PlantOutputs::default(),
            s: PlantState::default(),
            seg: Segments::new(&p.driveline, &p.vehicle),
        };
        m.s.sync = SyncState::at_start(p.sync_start);
        m.s.u = m.u;
        m.update_outputs(0.0, 1.0);
        m.y.a_veh = 0.0;
        m
    }
}

impl DhtPlant {
    /// The plant with the `ideal` preset (see [`presets`]).
    pub fn ideal() -> Self {
        DhtPlant { p: PlantParams::ideal(), ..DhtPlant::default() }
    }

    /// Check every parameter: the bounds of the variable table
    /// (`variables.rs`), then the relations between parameters;
    /// the message names the FMI parameter.
    pub fn validate(&self) -> Result<(), String> {
        fmi_layer::check_parameter_bounds(self)?;
        let p = &self.p;
        if p.clutch.mu_s < p.clutch.mu_d {
            return Err(format!("parameter mu_s = {} must be >= mu_d = {}", p.clutch.mu_s, p.clutch.mu_d));
        }
        if p.engine.t_breakaway < p.engine.t_fric0 || !p.engine.t_breakaway.is_finite() {
            return Err(format!(
                "parameter T_eng_breakaway = {} must be >= T_eng_fric0 = {}",
                p.engine.t_breakaway, p.engine.t_fric0
            ));
        }
        if p.engine.n_stall >= p.engine.n_ign {
            return Err(format!(
                "parameter n_stall_limit = {} must be below n_ign = {}",
                p.engine.n_stall, p.engine.n_ign
            ));
        }
        if p.bus.t_frame > 0.0 && p.bus.t_frame < p.h_int {
            return Err(format!(
                "parameter t_can_frame = {} s must be 0 or at least h_int = {} s",
                p.bus.t_frame, p.h_int
            ));
        }
        Ok(())
    }

    /// Read the inputs, replacing non-finite values by the last good ones
    /// and clamping to the physical ranges.
    fn take_inputs(&mut self, t: f64, log: &mut dyn EventLog) {
        let p = &self.p;
        let old = self.s.u;
        let u = self.u;
        let mut c = PlantInputs {
            t_eng_req: sanitize(u.t_eng_req, old.t_eng_req, 0.0, p.engine.t_max),
            ign_enable: u.ign_enable,
            t_isg_req: sanitize(u.t_isg_req, old.t_isg_req, -MOTOR_REQ_BOUND_NM, MOTOR_REQ_BOUND_NM),
            t_tm_req: sanitize(u.t_tm_req, old.t_tm_req, -MOTOR_REQ_BOUND_NM, MOTOR_REQ_BOUND_NM),
            p_clutch_cmd: sanitize(u.p_clutch_cmd, old.p_clutch_cmd, 0.0, p.clutch.p_max),
            sync_cmd: u.sync_cmd,
            t_brake_req: sanitize(u.t_brake_req, old.t_brake_req, 0.0, f64::MAX),
        };
        if interface::SyncState::try_from(c.sync_cmd).is_err() {
            log.event(format_args!("t={t:.4} s: invalid sync_cmd {} ignored", c.sync_cmd));
            c.sync_cmd = old.sync_cmd;
        }
        if !(u.t_eng_req.is_finite()
            && u.t_isg_req.is_finite()
            && u.t_tm_req.is_finite()
            && u.p_clutch_cmd.is_finite()
            && u.t_brake_req.is_finite())
        {
            log.event(format_args!("t={t:.4} s: non-finite input replaced by its last value"));
        }
        self.s.u = c;
    }

    /// Advance the synchronizer phases at the start of a substep for the
    /// command `cmd` as it reaches the TCU.
    fn sync_update(&mut self, t: f64, h: f64, cmd: i32, log: &mut dyn EventLog) {
        let st = &mut self.s;
        let seg = &self.seg;
        let p = &self.p.sync;
        let from = st.sync.target;
        let at = SyncInputs { cmd, w_in: st.drive.w2, w_out: st.drive.w3, t_through: st.t_sync };
        match st.sync.begin_substep(p, &at, h) {
            SyncAction::Stay => {}
            SyncAction::Disengage => log.event(format_args!("t={t:.4} s: synchronizer to neutral (from gear {from})")),
            SyncAction::Held { torque } => log.event(format_args!(
                "t={t:.4} s: synchronizer held in gear {from}: {torque:.1} N.m through S0 above \
                    T_sync_release = {} N.m",
                p.t_release
            )),
            SyncAction::Blocked { gear } => log.event(format_args!(
                "t={t:.4} s: fault_sync_blocked: gear {gear} does \
                not engage"
            )),
            SyncAction::Engaged { gear } => log.event(format_args!("t={t:.4} s: synchronizer engaged gear {gear}")),
            SyncAction::Merge { gear, ratio, engaged } => {
                let locked = st.clutch.mode == ClutchMode::Locked;
                let j_in = seg.i2 + if locked { seg.i1 } else { 0.0 };
                let dn = (st.drive.w2 - ratio * st.drive.w3) / RPM;
                let (w3, de) = synchronizer::merge(j_in, st.drive.w2, seg.i3, st.drive.w3, ratio);
                st.drive.w3 = w3;
                st.drive.w2 = ratio * w3;
                if locked {
                    st.drive.w1 = st.drive.w2;
                }
                st.energy.e_merge += de;
                if engaged {
                    log.event(format_args!("t={t:.4} s: synchronizer engaged gear {gear} at dn = {dn:.1} rpm"));
                } else {
                    log.event(format_args!(
                        "t={t:.4} s: synchronizer synchronous with gear {gear} at dn = {dn:.1} rpm, \
                        dog engaging"
                    ));
                }
            }
        }
    }

    /// The inputs as they reach the ECU/MCUs/TCU in the substep from `t`:
    /// through the bus latency line, into the actuators' dead times (when
    /// they change).
    fn delayed_inputs(&mut self, t: f64, plan: &StepPlan) -> PlantInputs {
        let (ud, changed) = self.s.cmd_line.advance();
        if changed {
            self.s.engine.req.push(t, ud.t_eng_req);
            self.s.clutch.cmd.push(t, ud.p_clutch_cmd);
            self.s.isg.req.push(t, ud.t_isg_req);
            self.s.tm.req.push(t, ud.t_tm_req);
            if !plan.brake_instant {
                self.s.brake.req.push(t, ud.t_brake_req);
            }
        }
        ud
    }

    /// Log the faults of ISG and clutch the first time they act.
    fn log_faults(p: &PlantParams, s: &mut PlantState, t: f64, ud: &PlantInputs, w_isg: f64, log: &mut dyn EventLog) {
        if p.fault_isg_derate < 1.0 && !s.isg_derate_logged {
            let lim = p.isg.torque_limit(w_isg) * p.fault_isg_derate;
            if ud.t_isg_req.abs() > lim {
                s.isg_derate_logged = true;
                log.event(format_args!(
                    "t={t:.4} s: fault_isg_derate = {}: ISG torque limited to {lim:.1} N.m (request {:.1} N.m)",
                    p.fault_isg_derate, ud.t_isg_req
                ));
            }
        }
        if p.clutch.fault_stuck_open && !s.clutch_fault_logged && s.clutch.p >= p.clutch.p_open {
            s.clutch_fault_logged = true;
            log.event(format_args!(
                "t={t:.4} s: fault_clutch_stuck_open: clutch carries no torque at {:.0} kPa",
                s.clutch.p / 1e3
            ));
        }
    }

    /// What is measured now, with the engine torque `t_eng_true` [N.m].
    #[inline]
    fn sense(&self, t_eng_true: f64) -> Sensed {
        let s = &self.s;
        Sensed {
            w: [s.drive.w1, s.drive.w2, s.drive.w3, s.drive.w4],
            p_clutch: s.clutch.p,
            t_eng: t_eng_true,
            ecu: s.engine.ecu(),
            t_isg: s.isg.t,
            t_tm: s.tm.t,
            clutch_state: s.clutch.mode.state().code(),
            sync_state: s.sync.gear(),
        }
    }

    /// Put what is measured now into the measurement latency line.
    #[inline]
    fn take_measurement(&mut self) {
        let m = self.sense(self.y.t_eng);
        self.s.meas_line.push(m);
    }

    /// The measurement the HCU reads of `m` (before the bus latency).
    fn measured(&self, m: &Sensed) -> Measured {
        let [w_eng, w_in, w_out, w_wheel] = m.w;
        let p = &self.p;
        Measured {
            w_wheel,
            bus: BusSignals {
                v_veh: p.vehicle.r * w_wheel,
                a_veh: 0.0,
                w_eng,
                w_in,
                w_out,
                p_clutch: m.p_clutch,
                t_eng: if p.engine.report_estimated { m.ecu.torque_estimate(&p.engine, w_eng) } else { m.t_eng },
                t_isg: p.isg.report(m.t_isg),
                t_tm: p.tm.report(m.t_tm),
                clutch_state: m.clutch_state,
                sync_state: m.sync_state,
                engine_state: m.ecu.report(w_eng).code(),
            },
        }
    }

    /// One internal substep from `t` of length `h`.
    fn substep(&mut self, t: f64, h: f64, plan: &StepPlan, log: &mut dyn EventLog) {
        let u = self.delayed_inputs(t, plan);
        self.sync_update(t, h, u.sync_cmd, log);
        let p = &self.p;
        let seg = self.seg;
        let d = &p.driveline;
        let st0 = self.s.drive;

        // Actuators (values frozen over the substep).
        let el = self.s.engine.load(&p.engine, t, h, st0.w1);
        let t_isg = self.s.isg.update(&p.isg, t, d.i1 * st0.w2, h, p.fault_isg_derate);
        let t_tm = self.s.tm.update(&p.tm, t, d.i2 * st0.w3, h, 1.0);
        self.s.clutch.update_pressure(&p.clutch, t, h);
        let t_brake = if plan.brake_instant { u.t_brake_req } else { self.s.brake.update(&p.brake, t, h) };
        if plan.faults {
            Self::log_faults(p, &mut self.s, t, &u, d.i1 * st0.w2, log);
        }
        let loads = Loads {
            t1: el.t_src,
            c1: el.c_fric,
            t2: d.i1 * t_isg,
            t3: d.i2 * t_tm,
            t4: -p.vehicle.aero_torque(st0.w4) - plan.t_grade,
            c4: t_brake + plan.t_roll,
        };
        let ratio = self.s.sync.coupled_ratio(&p.sync);
        let cone = self.s.sync.cone_torque(&p.sync);

        // Clutch stick/slip: try, check, fall back.
        let cl = &self.s.clutch;
        let cap_s = cl.cap_static(&p.clutch);
        let mut mode = cl.trial_mode(&p.clutch, st0.w1 - st0.w2);
        let locking = !matches!(cl.mode, ClutchMode::Locked) && st0.w1 != st0.w2;
        // the dynamic capacity (mu with the slip speed) only for a slipping substep
        let slip_link =
            |dir: i8| Link { locked: false, t_c: dir as f64 * cl.cap_dynamic(&p.clutch, st0.w1 - st0.w2), ratio, cone };
        let step = Substep { start: st0, loads, h };
        let mut sol: Solution = match mode {
            ClutchMode::Open => driveline::solve(&seg, d, &step, &Link { locked: false, t_c: 0.0, ratio, cone }),
            ClutchMode::Slip(dir) => driveline::solve(&seg, d, &step, &slip_link(dir)),
            ClutchMode::Locked => driveline::solve(&seg, d, &step, &Link { locked: true, t_c: 0.0, ratio, cone }),
        };
        if matches!(mode, ClutchMode::Locked) {
            if sol.t_c.abs() > cap_s {
                let dir = if sol.t_c > 0.0 { 1 } else { -1 };
                mode = ClutchMode::Slip(dir);
                sol = driveline::solve(&seg, d, &step, &slip_link(dir));
            } else if locking {
                // the slip was below the lock threshold at the start:
                // merged at constant momentum (booked), then the locked
                // substep solved from the merged speeds
                let mut merged = st0;
                self.s.energy.e_merge += clutch::merge_speeds(&seg, ratio, &mut merged);
                sol = driveline::solve(
                    &seg,
                    d,
                    &Substep { start: merged, ..step },
                    &Link { locked: true, t_c: 0.0, ratio, cone },
                );
            }
        }

        let brake_share = self.s.energy.book(&loads, &sol, t_brake, !matches!(mode, ClutchMode::Locked), h);
        let [w1m, _, _, w4m] = sol.wm;
        self.s.engine.rotate(w1m * h);
        self.s.vehicle.advance(&p.vehicle, w4m, h);

        if let Some(de) = clutch::lock_on_zero_slip(mode, &seg, ratio, &mut sol.next) {
            self.s.energy.e_merge += de;
            mode = ClutchMode::Locked;
        }
        clutch::log_transition(self.s.clutch.mode, mode, t + h, sol.next.w1, log);
        self.s.clutch.mode = mode;
        self.s.drive = sol.next;
        self.s.t_sync = sol.t_s;
        self.s.t_brake = (brake_share * sol.tf4).abs();
        self.s.engine.after_substep(&p.engine, t + h, sol.next.w1, u.ign_enable, log);

        // Instantaneous outputs of the last substep.
        self.y.t_clutch = sol.t_c;
        self.y.t_eng = loads.t1 + sol.tf1;
        self.y.t_isg = t_isg;
        self.y.t_tm = t_tm;
        // With a measurement latency every substep's measurement enters the
        // line; without one it is taken only when frames go out.
        let latency = !self.s.meas_line.is_passthrough();
        if latency {
            self.take_measurement();
        }
        if plan.frames_timed {
            if let Some(t_f) = self.s.frames.due(&self.p.bus, t + h, self.p.h_int) {
                if !latency {
                    self.take_measurement();
                }
                self.send_frames(t_f, self.p.bus.t_frame, log);
            }
        }
    }

    /// Every ECU sends its frame at `t_f` [s], `dt` [s] after the previous
    /// one, with the measurement leaving the latency line now.
    fn send_frames(&mut self, t_f: f64, dt: f64, log: &mut dyn EventLog) {
        let m = self.measured(self.s.meas_line.out());
        if self.s.frames.send(&self.p.bus, t_f, dt, self.p.vehicle.r, &m) == Sent::DropoutBegins {
            let v = &self.s.frames.view.bus;
            log.event(format_args!(
                "t={t_f:.4} s: fault_meas_dropout_t: every frame to the HCU lost from now on, measurements and alive \
                    counters frozen (v_veh_meas {:.3} m/s, w_eng_meas {:.1} rad/s)",
                v.v_veh, v.w_eng
            ));
        }
    }

    /// Compute the outputs from the state; `w4_prev` and `h` give a_veh.
    fn update_outputs(&mut self, w4_prev: f64, h: f64) {
        let p = &self.p;
        let s = &self.s;
        let dr = &s.drive;
        let y = &mut self.y;
        y.v_veh = p.vehicle.r * dr.w4;
        y.a_veh = p.vehicle.r * (dr.w4 - w4_prev) / h;
        y.x_veh = s.vehicle.x;
        y.w_eng = dr.w1;
        y.w_in = dr.w2;
        y.w_out = dr.w3;
        y.w_wheel = dr.w4;
        y.w_isg = p.driveline.i1 * dr.w2;
        y.w_tm = p.driveline.i2 * dr.w3;
        y.t_brake = s.t_brake;
        y.t_shaft = dr.shaft_torque(&p.driveline);
        y.p_clutch = s.clutch.p;
        y.clutch_state = s.clutch.mode.state().code();
        y.sync_state = s.sync.gear();
        y.engine_state = s.engine.ecu().report(dr.w1).code();
        y.n_stall = s.engine.n_stall;
        y.energy = s.energy;
        y.e_stored = dr.energy(&self.seg, p.driveline.k0);
        y.e_residual = s.energy.residual(y.e_stored);
    }

    /// The `*_meas` and `alive_*` outputs at the end of a communication
    /// step of length `h` [s] ending at `t_end` [s]: the last frames the
    /// HCU received; with `t_can_frame` = 0 the frames are sent now, with
    /// the measurement leaving the latency line.
    fn update_measurements(&mut self, t_end: f64, h: f64, log: &mut dyn EventLog) {
        if self.p.bus.t_frame == 0.0 {
            if self.s.meas_line.is_passthrough() {
                // the state is still that of the last substep's end
                self.take_measurement();
            }
            self.send_frames(t_end, h, log);
        }
        self.y.meas = self.s.frames.view;
        self.y.alive = self.s.frames.alive;
    }

    /// Synchronizer phase code (see `synchronizer::SyncPhase::code`).
    pub fn sync_phase(&self) -> i32 {
        self.s.sync.phase.code()
    }

    /// Fill fraction of the clutch piston chamber [-].
    pub fn clutch_fill(&self) -> f64 {
        self.s.clutch.fill
    }

    /// Synchronizer torque at the input shaft in the last substep [N.m]
    /// (the cone torque in the cone phase, 0 in neutral).
    pub fn t_sync(&self) -> f64 {
        self.s.t_sync
    }

    #[cfg(test)]
    pub(crate) fn set_speeds_for_test(&mut self, w_eng: f64, w_in: f64) {
        self.s.drive.w1 = w_eng;
        self.s.drive.w2 = w_in;
        self.s.energy.e_stored0 =
            self.s.drive.energy(&self.seg, self.p.driveline.k0) - (self.s.energy.sources() - self.s.energy.losses());
        self.update_outputs(self.s.drive.w4, 1.0);
    }

    #[cfg(test)]
    pub(crate) fn force_clutch_for_test(&mut self, mode: ClutchMode, p: f64) {
        self.s.clutch.mode = mode;
        self.s.clutch.p = p;
        self.s.clutch.cmd.reset(p);
        self.u.p_clutch_cmd = p;
        self.s.u.p_clutch_cmd = p;
        self.update_outputs(self.s.drive.w4, 1.0);
    }
}

impl FmuModel for DhtPlant {
    const MODEL_NAME: &'static str = "DhtPlant";
    const MODEL_IDENTIFIER: &'static str = "DhtPlant";
    const GUID: &'static str = "{5b0f4a8e-2c71-4d3a-9e61-7a2d8c4f1b01}";
    const DESCRIPTION: &'static str =
        "P2+P3 two-speed DHT hybrid vehicle: engine, wet clutch C0, ISG, synchronizer S0, TM, final drive, compliant \
            half shafts, road load, friction brake";

    fn variables() -> &'static [Variable<Self>] {
        static TABLE: std::sync::OnceLock<Vec<Variable<DhtPlant>>> = std::sync::OnceLock::new();
        TABLE.get_or_init(variables::table)
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 1800.0, step_size: 0.01 }
    }

    fn documentation_html() -> &'static str {
        docs::HTML
    }

    fn initialize(&mut self, start_time: f64, _log: &mut dyn EventLog) -> Result<(), String> {
        self.validate()?;
        let p = self.p;
        self.seg = Segments::new(&p.driveline, &p.vehicle);
        let mut s = PlantState::default();
        let w4 = p.v_start / p.vehicle.r;
        // without backlash the shaft is always in contact
        let contact = if p.driveline.backlash > 0.0 { 0 } else { 1 };
        s.drive = DrivelineState { w1: 0.0, w2: 0.0, w3: p.driveline.i0 * w4, w4, theta: 0.0, contact, offset: 0.0 };
        s.sync = SyncState::at_start(p.sync_start);
        if let Some(r) = p.sync.ratio(p.sync_start) {
            s.drive.w2 = r * s.drive.w3;
        }
        s.energy.e_stored0 = s.drive.energy(&self.seg, p.driveline.k0);
        s.u = PlantInputs { sync_cmd: p.sync_start, ..PlantInputs::default() };
        s.cmd_line = ChangeLine::new(BusParams::substeps(p.bus.t_cmd_delay, p.h_int), s.u);
        s.initialized = true;
        self.s = s;
        self.y = PlantOutputs::default();
        self.update_outputs(w4, 1.0);
        self.y.a_veh = 0.0;
        let s0 = self.sense(0.0);
        self.s.meas_line = DelayLine::new(BusParams::substeps(p.bus.t_meas_delay, p.h_int), s0);
        let m0 = self.measured(&s0);
        self.s.frames = Frames::new(start_time, m0, p.bus.noise_seed);
        self.y.meas = m0;
        Ok(())
    }

    /// Tunable parameters set in step mode (the vehicle mass, the road load,
    /// the clutch friction; variables.rs): checked as at initialization; the
    /// segment inertias follow the mass, and the energy audit's reference
    /// moves by the change of the stored energy the new inertia gives the
    /// same speeds (a payload change is not a source of the drive), so the
    /// audit stays closed.
    fn retune(&mut self, _log: &mut dyn EventLog) -> Result<(), String> {
        self.validate()?;
        let k0 = self.p.driveline.k0;
        let before = self.s.drive.energy(&self.seg, k0);
        self.seg = Segments::new(&self.p.driveline, &self.p.vehicle);
        self.s.energy.e_stored0 += self.s.drive.energy(&self.seg, k0) - before;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventLog) -> Result<(), String> {
        if !self.s.initialized {
            self.initialize(t, log)?;
        }
        if !(h.is_finite() && h > 0.0 && t.is_finite()) {
            return Err(format!("invalid step t = {t}, h = {h}"));
        }
        self.take_inputs(t, log);
        let w4_prev = self.s.drive.w4;
        let h_int = self.p.h_int;
        let n_full = (h / h_int * (1.0 + 1e-12)).floor();
        let mut rem = h - n_full * h_int;
        if rem < 1e-9 * h_int {
            rem = 0.0;
        }
        let n = n_full as u64;
        let plan = StepPlan::of(&self.p);
        self.s.cmd_line.send(self.s.u);
        for k in 0..n {
            self.substep(t + k as f64 * h_int, h_int, &plan, log);
        }
        if rem > 0.0 {
            self.substep(t + n as f64 * h_int, rem, &plan, log);
        }
        self.update_outputs(w4_prev, h);
        self.update_measurements(t + h, h, log);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_layer::NoLog;

    /// Collects the event messages.
    #[derive(Default)]
    struct Events(Vec<String>);
    impl EventLog for Events {
        fn event(&mut self, msg: std::fmt::Arguments<'_>) {
            self.0.push(msg.to_string());
        }
    }

    /// A short E-to-H sequence driven open loop on the ideal plant (its
    /// P controllers assume no loop delay); returns the plant.
    fn scripted(h: f64, t_end: f64, log: &mut dyn EventLog) -> DhtPlant {
        let mut pl = DhtPlant::ideal();
        pl.initialize(0.0, log).unwrap();
        let mut t = 0.0;
        while t < t_end - 1e-9 {
            let step = h.min(t_end - t);
            let u = &mut pl.u;
            u.t_tm_req = 100.0;
            if t > 2.0 {
                u.sync_cmd = 0;
                u.p_clutch_cmd = 0.1 * pl.p.clutch.p_max;
                u.ign_enable = true;
                u.t_isg_req = (5.0 * (1100.0 * RPM - pl.y.w_in)).clamp(-150.0, 150.0);
            }
            if t > 3.0 {
                u.p_clutch_cmd = pl.p.clutch.p_max;
                u.t_eng_req = 14.0;
                u.sync_cmd = 1;
                u.t_isg_req = (10.0 * (pl.p.sync.ratio_gear1 * pl.y.w_out - pl.y.w_in) + 15.0).clamp(-150.0, 150.0);
            }
            pl.do_step(t, step, log).unwrap();
            t += step;
        }
        pl
    }

    #[test]
    fn events_are_logged() {
        let mut ev = Events::default();
        let pl = scripted(0.01, 5.0, &mut ev);
        let all = ev.0.join("\n");
        for what in [
            "synchronizer to neutral",
            "clutch slipping",
            "engine fired",
            "clutch locked",
            "synchronizer engaged gear 1",
        ] {
            assert!(all.contains(what), "no '{what}' event in:\n{all}");
        }
        assert_eq!(pl.y.sync_state, 1);
        assert_eq!(pl.y.clutch_state, 2);
        assert_eq!(pl.y.engine_state, 2);
    }

    /// A communication step that is not a multiple of h_int gets a shorter
    /// last substep: the trajectory matches the 10 ms run closely and the
    /// audit still closes.
    #[test]
    fn odd_communication_step() {
        let a = scripted(0.01, 5.0, &mut NoLog);
        let b = scripted(0.0037, 5.0, &mut NoLog);
        assert!((a.y.v_veh - b.y.v_veh).abs() < 0.01 * a.y.v_veh, "{} vs {}", a.y.v_veh, b.y.v_veh);
        assert!((a.y.x_veh - b.y.x_veh).abs() < 0.01 * a.y.x_veh);
        assert!(b.y.e_residual.abs() < 1e-9 * b.y.energy.e_tm);
    }

    /// A payload added while driving (the mass retuned in step mode): the
    /// same TM torque accelerates the car less from the next step on, and
    /// the energy audit stays closed.
    #[test]
    fn retuned_mass_acts_from_the_next_step_and_keeps_the_audit_closed() {
        let run = |m_new: Option<f64>| {
            let mut pl = DhtPlant::default();
            pl.initialize(0.0, &mut NoLog).unwrap();
            pl.u.t_tm_req = 150.0;
            let mut t = 0.0;
            for k in 0..600 {
                if k == 300 {
                    if let Some(m) = m_new {
                        pl.p.vehicle.m = m;
                        pl.retune(&mut NoLog).unwrap();
                    }
                }
                pl.do_step(t, 0.01, &mut NoLog).unwrap();
                t += 0.01;
            }
            (pl.y.v_veh, pl.y.e_residual, pl.y.energy.e_tm)
        };
        let (v_same, _, _) = run(None);
        let m0 = DhtPlant::default().p.vehicle.m;
        let (v_heavy, residual, e_tm) = run(Some(m0 + 400.0));
        assert!(v_heavy < v_same - 0.1, "payload: {v_heavy} m/s vs {v_same} m/s");
        assert!(residual.abs() < 1e-3 * e_tm.abs(), "energy residual {residual} J of {e_tm} J");
        let mut bad = DhtPlant::default();
        bad.initialize(0.0, &mut NoLog).unwrap();
        bad.p.clutch.mu_s = 0.5 * bad.p.clutch.mu_d;
        assert!(bad.retune(&mut NoLog).is_err(), "mu_s < mu_d accepted");
    }

    #[test]
    fn nan_inputs_never_reach_the_state() {
        let mut pl = DhtPlant::default();
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.t_tm_req = 50.0;
        pl.do_step(0.0, 0.01, &mut NoLog).unwrap();
        pl.u.t_tm_req = f64::NAN;
        pl.u.p_clutch_cmd = f64::INFINITY;
        pl.u.t_brake_req = f64::NAN;
        pl.u.sync_cmd = 7;
        let mut ev = Events::default();
        let mut t = 0.01;
        for _ in 0..100 {
            pl.do_step(t, 0.01, &mut ev).unwrap();
            t += 0.01;
        }
        let vals: Vec<f64> = DhtPlant::variables()
            .iter()
            .filter(|v| v.causality != fmi_layer::Causality::Input)
            .map(|v| v.value_f64(&pl))
            .collect();
        assert!(vals.iter().all(|x| x.is_finite()));
        assert!((pl.y.t_tm - 50.0).abs() < 1e-6, "last good request kept");
        assert_eq!(pl.y.sync_state, 1);
        assert!(ev.0.iter().any(|m| m.contains("non-finite")));
    }

    /// FMU state: a serialized and restored plant continues identically.
    #[test]
    fn serde_round_trip_continues_identically() {
        let mut a = scripted(0.01, 2.5, &mut NoLog);
        let json = serde_json::to_string(&a).unwrap();
        let mut b: DhtPlant = serde_json::from_str(&json).unwrap();
        let mut c = a.clone();
        let mut t = 2.5;
        for _ in 0..100 {
            for pl in [&mut a, &mut b, &mut c] {
                pl.do_step(t, 0.01, &mut NoLog).unwrap();
            }
            t += 0.01;
        }
        assert_eq!(a.y, b.y);
        assert_eq!(a.y, c.y);
    }
}
