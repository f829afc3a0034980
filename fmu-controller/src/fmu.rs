//! FMI variable tables and the [`FmuModel`] implementations of both
//! controllers. Inputs/outputs keep the names of docs/interface.md; every
//! gain, threshold, fuzzy scaling factor and ADRC coefficient is a
//! parameter with its default from `Default`.

use crate::clutch_pressure::{ClutchTable, CrankTable};
use crate::controller::{CommonTable, Controller, RampTable, Strategy};
use crate::damping::DampingTable;
use crate::driveline::DrivelineTable;
use crate::driver::DriverTable;
use crate::engine_model::EngineModelTable;
use crate::lash::LashTable;
use crate::loop_delay::LoopDelayTable;
use crate::mode::ModeTable;
use crate::split::SplitTable;
use crate::strategy::baseline::{Baseline, BaselineTable};
use crate::strategy::coordinated::adrc::AdrcTable;
use crate::strategy::coordinated::fuzzy_pi::FuzzyTable;
use crate::strategy::coordinated::{Coordinated, CoordinatedTable};
use crate::sync_hold::SyncHoldTable;
use crate::torque_path::TorquePathTable;
use fmi_layer::params::{Declared, ParamTable};
use fmi_layer::*;
use std::sync::OnceLock;

/// The fastest cycle target speed the controllers take [m/s]
/// (`interface::V_TARGET_MAX_KMH`, the drive-cycle readers' limit).
const V_TARGET_MAX: f64 = interface::V_TARGET_MAX_KMH / 3.6;

pub type CoordinatedController = Controller<Coordinated>;
pub type BaselineController = Controller<Baseline>;

/// The inputs and outputs of both controllers.
fn signals<S: Strategy>() -> Vec<Variable<Controller<S>>> {
    vec![
        // a target the driver model can follow: 0 to the drive-cycle readers' limit
        with_range(
            0.0,
            V_TARGET_MAX,
            real_input(
                "v_target",
                1,
                "m/s",
                "cycle target speed (from the master)",
                |m| m.u.v_target,
                |m, v| m.u.v_target = v,
            ),
        ),
        real_input(
            "v_veh_meas",
            2,
            "m/s",
            "measured vehicle speed (plant v_veh_meas)",
            |m| m.u.bus.v_veh,
            |m, v| m.u.bus.v_veh = v,
        ),
        real_input(
            "a_veh_meas",
            3,
            "m/s2",
            "measured vehicle acceleration (plant a_veh_meas)",
            |m| m.u.bus.a_veh,
            |m, v| m.u.bus.a_veh = v,
        ),
        real_input(
            "w_eng_meas",
            4,
            "rad/s",
            "measured engine / clutch driving side speed",
            |m| m.u.bus.w_eng,
            |m, v| m.u.bus.w_eng = v,
        ),
        real_input(
            "w_in_meas",
            5,
            "rad/s",
            "measured AMT input shaft / clutch driven side speed",
            |m| m.u.bus.w_in,
            |m, v| m.u.bus.w_in = v,
        ),
        real_input(
            "w_out_meas",
            6,
            "rad/s",
            "measured AMT output shaft speed",
            |m| m.u.bus.w_out,
            |m, v| m.u.bus.w_out = v,
        ),
        real_input(
            "p_clutch_meas",
            7,
            "Pa",
            "measured clutch C0 pressure",
            |m| m.u.bus.p_clutch,
            |m, v| m.u.bus.p_clutch = v,
        ),
        real_input(
            "T_eng_meas",
            8,
            "N.m",
            "engine torque report of the ECU",
            |m| m.u.bus.t_eng,
            |m, v| m.u.bus.t_eng = v,
        ),
        with_int_type(
            &interface::CLUTCH_STATE,
            int_input(
                "clutch_state_meas",
                9,
                None,
                None,
                "measured C0 state: 0 open, 1 slipping, 2 locked",
                |m| m.u.bus.clutch_state,
                |m, v| m.u.bus.clutch_state = v,
            ),
        ),
        with_int_type(
            &interface::SYNC_STATE,
            int_input(
                "sync_state_meas",
                10,
                None,
                None,
                "measured S0 state: 0 neutral, 1 gear 1, 2 gear 2",
                |m| m.u.bus.sync_state,
                |m, v| m.u.bus.sync_state = v,
            ),
        ),
        with_int_type(
            &interface::ENGINE_STATE,
            int_input(
                "engine_state_meas",
                11,
                None,
                None,
                "measured engine state: 0 stopped, 1 turning unfired, 2 running",
                |m| m.u.bus.engine_state,
                |m, v| m.u.bus.engine_state = v,
            ),
        ),
        real_input(
            "T_isg_meas",
            12,
            "N.m",
            "ISG torque report of its MCU",
            |m| m.u.bus.t_isg,
            |m, v| m.u.bus.t_isg = v,
        ),
        real_input("T_tm_meas", 13, "N.m", "TM torque report of its MCU", |m| m.u.bus.t_tm, |m, v| m.u.bus.t_tm = v),
        int_input(
            "alive_ecu",
            14,
            Some(0.0),
            Some(15.0),
            "alive counter of the engine ECU's frame (plant alive_ecu): not advancing = frame lost",
            |m| m.u.alive[0],
            |m, v| m.u.alive[0] = v,
        ),
        int_input(
            "alive_mcu_isg",
            15,
            Some(0.0),
            Some(15.0),
            "alive counter of the ISG MCU's frame (plant alive_mcu_isg)",
            |m| m.u.alive[1],
            |m, v| m.u.alive[1] = v,
        ),
        int_input(
            "alive_mcu_tm",
            16,
            Some(0.0),
            Some(15.0),
            "alive counter of the TM MCU's frame (plant alive_mcu_tm)",
            |m| m.u.alive[2],
            |m, v| m.u.alive[2] = v,
        ),
        int_input(
            "alive_tcu",
            17,
            Some(0.0),
            Some(15.0),
            "alive counter of the TCU's frame (plant alive_tcu)",
            |m| m.u.alive[3],
            |m, v| m.u.alive[3] = v,
        ),
        int_input(
            "alive_esc",
            18,
            Some(0.0),
            Some(15.0),
            "alive counter of the brake/ESC unit's frame (plant alive_esc)",
            |m| m.u.alive[4],
            |m, v| m.u.alive[4] = v,
        ),
        // Initial outputs (fmi2ExitInitializationMode): the commands of
        // electric drive at rest, constants; v_ref starts at the measured
        // speed (ModelStructure/InitialUnknowns).
        with_initial_deps(
            InitialDeps::NONE,
            real_output("T_eng_req", 20, "N.m", "engine torque request", |m| m.y.cmd.t_eng_req),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            bool_output("ign_enable", 21, "ignition / fuel enable", |m| m.y.cmd.ign_enable),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            real_output("T_isg_req", 22, "N.m", "ISG torque request at its shaft", |m| m.y.cmd.t_isg_req),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            real_output("T_tm_req", 23, "N.m", "TM torque request at its shaft", |m| m.y.cmd.t_tm_req),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            real_output("p_clutch_cmd", 24, "Pa", "clutch C0 pressure command", |m| m.y.cmd.p_clutch_cmd),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            with_int_type(
                &interface::SYNC_STATE,
                int_output("sync_cmd", 25, "S0 command: 0 neutral, 1 gear 1, 2 gear 2", |m| m.y.cmd.sync_cmd),
            ),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            real_output("T_brake_req", 26, "N.m", "friction brake torque request at the wheels", |m| {
                m.y.cmd.t_brake_req
            }),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            with_int_type(
                &interface::CONTROLLER_MODE,
                int_output("mode", 27, "operating mode (codes of the type ControllerMode)", |m| m.y.mode),
            ),
        ),
        with_initial_deps(
            InitialDeps::NONE,
            real_output("T_dem", 28, "N.m", "driver's wheel-torque demand", |m| m.y.t_dem),
        ),
        with_initial_deps(
            InitialDeps::on(&["v_veh_meas"]),
            real_output("v_ref", 29, "m/s", "smoothed target speed the driver follows", |m| m.y.v_ref),
        ),
    ]
}

// Where a controller keeps the parameters of each table.
fmi_layer::parameter_parts! {
    [S: Strategy] Controller<S> {
        CommonTable => p;
        DrivelineTable => p.driveline;
        ClutchTable => p.clutch;
        DriverTable => p.driver;
        SplitTable => p.split;
        ModeTable => p.mode;
        RampTable => p.ramp;
        CrankTable => p.crank;
        DampingTable => p.damping;
        EngineModelTable => p.engine_model;
        LoopDelayTable => p.loop_delay;
        LashTable => p.lash;
        SyncHoldTable => p.sync_hold;
        TorquePathTable => p.path;
    }
}
fmi_layer::parameter_parts! {
    [] CoordinatedController {
        FuzzyTable => s.p.fuzzy;
        AdrcTable => s.p.adrc;
        CoordinatedTable => s.p;
    }
}
fmi_layer::parameter_parts! {
    [] BaselineController {
        BaselineTable => s.p;
    }
}

/// The parameters both controllers share, as their parts declare them.
fn common_parameters<S: Strategy>() -> Vec<Declared<Controller<S>>> {
    let mut rows = CommonTable::declare();
    rows.extend(DrivelineTable::declare());
    rows.extend(ClutchTable::declare());
    rows.extend(DriverTable::declare());
    rows.extend(SplitTable::declare());
    rows.extend(ModeTable::declare());
    rows.extend(RampTable::declare());
    rows.extend(CrankTable::declare());
    rows.extend(DampingTable::declare());
    rows.extend(EngineModelTable::declare());
    rows.extend(LoopDelayTable::declare());
    rows.extend(LashTable::declare());
    rows.extend(SyncHoldTable::declare());
    rows.extend(TorquePathTable::declare());
    rows
}

/// Every parameter of the coordinated controller: the shared ones, then the strategy's.
pub fn coordinated_parameters() -> Vec<Declared<CoordinatedController>> {
    let mut rows = common_parameters();
    rows.extend(FuzzyTable::declare());
    rows.extend(AdrcTable::declare());
    rows.extend(CoordinatedTable::declare());
    rows
}

/// Every parameter of the baseline controller: the shared ones, then the strategy's.
pub fn baseline_parameters() -> Vec<Declared<BaselineController>> {
    let mut rows = common_parameters();
    rows.extend(BaselineTable::declare());
    rows
}

/// A controller's variable table: the signals, then its parameters.
fn table<S: Strategy>(parameters: Vec<Declared<Controller<S>>>) -> Vec<Variable<Controller<S>>> {
    signals().into_iter().chain(parameters.into_iter().map(|d| d.variable)).collect()
}

const EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 1800.0, step_size: 0.01 };

/// What tells the two controller FMUs apart: their identity, variable
/// table and documentation; the rest of [`FmuModel`] is the common
/// [`Controller`]'s.
impl<S: crate::controller::Strategy> Controller<S> {
    /// The checks of the initialization for parameters set in step mode:
    /// the bounds and the cross-checks of both parameter sets. Nothing is
    /// derived from the parameters at the initialization, so nothing else
    /// changes.
    pub fn retune_check(&self) -> Result<(), String>
    where
        Self: FmuModel,
    {
        check_parameter_bounds(self)?;
        self.p.validate()?;
        self.s.validate()
    }
}

pub trait StrategyFmu: crate::controller::Strategy {
    /// modelName and modelIdentifier.
    const MODEL_NAME: &'static str;
    /// GUID checked by fmi2Instantiate.
    const GUID: &'static str;
    /// One-line description for modelDescription.xml.
    const DESCRIPTION: &'static str;
    /// The variable table.
    fn variables() -> &'static [Variable<Controller<Self>>];
    /// documentation/index.html fragment.
    fn documentation_html() -> &'static str;
}

impl StrategyFmu for Coordinated {
    const MODEL_NAME: &'static str = "DhtCoordinatedController";
    const GUID: &'static str = "{9d2e7c14-6b3a-4f58-8c07-1e5a3b9d2c02}";
    const DESCRIPTION: &'static str = "DHT hybrid control unit: driver model, torque split and the coordinated E-to-H \
        mode switch (adaptive fuzzy PI engine speed control, ADRC on the ISG, TM torque feedforward)";
    fn variables() -> &'static [Variable<CoordinatedController>] {
        static TABLE: OnceLock<Vec<Variable<CoordinatedController>>> = OnceLock::new();
        TABLE.get_or_init(|| table(coordinated_parameters()))
    }
    fn documentation_html() -> &'static str {
        crate::DOC_COORDINATED_HTML
    }
}

impl StrategyFmu for Baseline {
    const MODEL_NAME: &'static str = "DhtBaselineController";
    const GUID: &'static str = "{3f8a1b6d-0c4e-4a27-b5d9-6e2f7a8c4d03}";
    const DESCRIPTION: &'static str =
        "DHT hybrid control unit: driver model, torque split and the traditional (baseline) E-to-H mode switch \
            (clutch-only engine start, fixed-gain PI)";
    fn variables() -> &'static [Variable<BaselineController>] {
        static TABLE: OnceLock<Vec<Variable<BaselineController>>> = OnceLock::new();
        TABLE.get_or_init(|| table(baseline_parameters()))
    }
    fn documentation_html() -> &'static str {
        crate::DOC_BASELINE_HTML
    }
}

impl<S: StrategyFmu> FmuModel for Controller<S> {
    const MODEL_NAME: &'static str = S::MODEL_NAME;
    const MODEL_IDENTIFIER: &'static str = S::MODEL_NAME;
    const GUID: &'static str = S::GUID;
    const DESCRIPTION: &'static str = S::DESCRIPTION;
    fn variables() -> &'static [Variable<Self>] {
        S::variables()
    }
    fn default_experiment() -> DefaultExperiment {
        EXPERIMENT
    }
    fn documentation_html() -> &'static str {
        S::documentation_html()
    }
    fn initialize(&mut self, start_time: f64, log: &mut dyn EventLog) -> Result<(), String> {
        check_parameter_bounds(self)?;
        self.init_at(start_time, log)
    }
    fn retune(&mut self, _log: &mut dyn EventLog) -> Result<(), String> {
        self.retune_check()
    }
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventLog) -> Result<(), String> {
        self.step(t, h, log)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    /// Each parameter row of a controller sets exactly one field of its
    /// shared and strategy parameters, no two rows the same one, and every
    /// field has its row but the motors' speed limit (a constant of the
    /// power-limit estimate, not an FMI parameter).
    #[test]
    fn every_parameter_field_is_declared_once() {
        let fixed = ["[0].driveline.w_motor_max"];
        let both = |m: &CoordinatedController| serde_json::json!([m.p, m.s.p]);
        let rows = coordinated_parameters();
        fmi_layer::params::check_declared_once(&rows, CoordinatedController::default, both, &fixed).unwrap();
        let both = |m: &BaselineController| serde_json::json!([m.p, m.s.p]);
        let rows = baseline_parameters();
        fmi_layer::params::check_declared_once(&rows, BaselineController::default, both, &fixed).unwrap();
    }

    fn check<M: FmuModel>() {
        let vars = M::variables();
        let mut vrs = HashSet::new();
        let mut names = HashSet::new();
        for v in vars {
            assert!(vrs.insert(v.vr), "duplicate value reference {}", v.vr);
            assert!(names.insert(v.name), "duplicate name {}", v.name);
        }
        // the interface of docs/interface.md with the causality a master connects
        let causality = |n: &str| vars.iter().find(|v| v.name == n).map(|v| v.causality);
        for n in interface::BUS_SIGNAL_NAMES.iter().chain(&["v_target"]) {
            assert_eq!(causality(n), Some(Causality::Input), "{n}");
        }
        for n in interface::COMMAND_NAMES.iter().chain(&["mode", "T_dem", "v_ref"]) {
            assert_eq!(causality(n), Some(Causality::Output), "{n}");
        }
        assert!(!names.contains("T_clutch"), "the controller must not read T_clutch");
        // every Real and Integer parameter has both bounds, the default
        // inside them (fmi_layer::check_parameter_bounds at initialization)
        for v in vars.iter().filter(|v| v.causality == Causality::Parameter && v.var_type() != VarType::Boolean) {
            assert!(v.min.is_some() && v.max.is_some(), "parameter {} needs min and max", v.name);
        }
        assert_eq!(check_parameter_bounds(&M::default()), Ok(()));
    }

    #[test]
    fn out_of_bounds_parameters_are_refused_at_initialization() {
        // v_e2h = 30 meant as km/h is 30 m/s, above the 25 m/s bound
        let mut c = CoordinatedController::default();
        c.p.mode.v_e2h = 30.0;
        let e = c.initialize(0.0, &mut NoLog).unwrap_err();
        assert!(e.contains("v_e2h") && e.contains("[0, 25]"), "{e}");
        let mut b = BaselineController::default();
        b.s.p.kp_eng = -1.0;
        assert!(b.initialize(0.0, &mut NoLog).unwrap_err().contains("kp_eng"));
    }

    #[test]
    fn tunable_parameters_are_the_control_law_s_and_checked_like_at_initialization() {
        let tun = |vars: &[Variable<CoordinatedController>], n: &str| {
            vars.iter().find(|v| v.name == n).map(|v| v.variability)
        };
        let vars = CoordinatedController::variables();
        for n in [
            "adrc_beta1",
            "adrc_beta2",
            "beta_p",
            "k_e",
            "p_crank_frac",
            "p_lock_rate",
            "v_up",
            "t_min_hybrid",
            "m_veh",
        ] {
            assert_eq!(tun(vars, n), Some(Variability::Tunable), "{n}");
        }
        for n in ["Ts", "i1", "ig1", "I2", "T_tm_max", "p_clutch_max", "r_wheel", "eng_sync_assist"] {
            assert_eq!(tun(vars, n), Some(Variability::Fixed), "{n}");
        }
        let mut c = CoordinatedController::default();
        c.initialize(0.0, &mut NoLog).unwrap();
        assert_eq!(c.retune(&mut NoLog), Ok(()));
        c.p.mode.v_e2h = 30.0;
        assert!(c.retune(&mut NoLog).unwrap_err().contains("v_e2h"));
    }

    #[test]
    fn tables_are_consistent() {
        check::<CoordinatedController>();
        check::<BaselineController>();
    }

    #[test]
    fn any_step_runs_the_samples_it_crosses() {
        // 10 ms steps against 4 ms, 15 ms and 50 ms steps and a 3.4e-12 s
        // one: with the inputs unchanged the same samples run, so the
        // outputs agree wherever both runs have a communication point.
        let run = |steps: &[f64]| {
            let mut c = CoordinatedController::default();
            c.u.v_target = 8.0;
            c.initialize(0.0, &mut NoLog).unwrap();
            let mut t = 0.0;
            for &h in steps {
                c.do_step(t, h, &mut NoLog).unwrap();
                t += h;
            }
            (c.y, c.core.clock.next)
        };
        let reference = run(&[0.01; 6]);
        assert_eq!(reference.1, 6);
        for steps in [&[0.004; 15][..], &[0.015; 4][..], &[0.05, 0.01][..], &[0.02, 3.4e-12, 0.04 - 3.4e-12][..]] {
            assert_eq!(run(steps), reference, "{steps:?}");
        }
        // a short step crossing no instant leaves the outputs as they were
        let mut c = BaselineController::default();
        c.u.v_target = 8.0;
        c.initialize(0.0, &mut NoLog).unwrap();
        c.do_step(0.0, 0.004, &mut NoLog).unwrap(); // sample 0 at 0
        c.u.v_target = 20.0;
        let y = c.y;
        c.do_step(0.004, 0.004, &mut NoLog).unwrap(); // none
        assert_eq!((c.y, c.core.clock.next), (y, 1));
        c.do_step(0.008, 0.004, &mut NoLog).unwrap(); // sample 1 at 0.01
        assert_ne!(c.y, y);
        assert_eq!(c.core.clock.next, 2);
    }

    #[test]
    fn serde_round_trip() {
        let mut c = CoordinatedController::default();
        c.s.p.n_in_crank = 777.0;
        c.core.t_in_mode = 1.25;
        let json = serde_json::to_string(&c).unwrap();
        let back: CoordinatedController = serde_json::from_str(&json).unwrap();
        assert_eq!(back.s.p.n_in_crank, 777.0);
        assert_eq!(back.core.t_in_mode, 1.25);
        let b = BaselineController::default();
        let back: BaselineController = serde_json::from_str(&serde_json::to_string(&b).unwrap()).unwrap();
        assert_eq!(back.s.p, b.s.p);
    }

    #[test]
    fn documentation_lists_modes() {
        assert!(CoordinatedController::documentation_html().contains("upshift"));
        assert!(BaselineController::documentation_html().contains("v_h2e"));
        for d in [CoordinatedController::documentation_html(), BaselineController::documentation_html()] {
            for n in [
                "t_crank_wait",
                "n_crank_turn",
                "p_crank_rise_rate",
                "p_crank_max_frac",
                "t_crank_max",
                "t_crank_retry",
            ] {
                assert!(d.contains(n), "documentation misses {n}");
            }
        }
    }
}
