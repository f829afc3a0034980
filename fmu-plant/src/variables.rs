//! The variable table of DhtPlant.fmu: value references, names, units,
//! descriptions (with the source of every parameter default).
//! VR ranges: inputs 1-99, outputs 100-199, locals 200-299, parameters 1000+.

use crate::brake::BrakeTable;
use crate::bus::{BusTable, Ecu};
use crate::clutch::ClutchTable;
use crate::driveline::DrivelineTable;
use crate::engine::EngineTable;
use crate::motor::{IsgTable, TmTable};
use crate::synchronizer::SyncTable;
use crate::vehicle::VehicleTable;
use crate::{DhtPlant, PlantTable};
use fmi_layer::params::{Declared, ParamTable};
use fmi_layer::*;

type M = DhtPlant;

/// Alive counter of a CAN frame (`alive_*` outputs).
pub static ALIVE: IntegerType = IntegerType {
    name: "AliveCounter",
    description: "rolling alive counter of a CAN frame, 0 .. 15: frame k since the start carries k mod 16 (the start \
        frame 0); the HCU keeps the counter of the last frame received",
    min: 0,
    max: 15,
    items: &[],
};

/// Phase of the synchronizer S0 (local `sync_phase`).
pub static SYNC_PHASE: IntegerType = IntegerType {
    name: "SyncPhase",
    description: "synchronizer S0 phase: 0 neutral, 1 fork travel, 2 cone synchronizing, 3 dog engaging, 4 engaged",
    min: 0,
    max: 4,
    items: &["neutral", "forkTravel", "coneSynchronizing", "dogEngaging", "engaged"],
};

/// The inputs, outputs and locals.
fn signals() -> Vec<Variable<M>> {
    vec![
        // ---- inputs ----
        real_input(
            "T_eng_req",
            1,
            "N.m",
            "engine combustion torque request (effective after firing, dead time + lag, \
            limited to 0..T_eng_max; the engine's own friction is subtracted)",
            |m| m.u.t_eng_req,
            |m, v| m.u.t_eng_req = v,
        ),
        bool_input(
            "ign_enable",
            2,
            "ignition/fuel enabled: the engine fires once faster than n_ign; false = fuel cut",
            |m| m.u.ign_enable,
            |m, v| m.u.ign_enable = v,
        ),
        real_input(
            "T_isg_req",
            3,
            "N.m",
            "ISG torque request at the ISG shaft",
            |m| m.u.t_isg_req,
            |m, v| m.u.t_isg_req = v,
        ),
        real_input(
            "T_tm_req",
            4,
            "N.m",
            "TM torque request at the TM shaft",
            |m| m.u.t_tm_req,
            |m, v| m.u.t_tm_req = v,
        ),
        real_input(
            "p_clutch_cmd",
            5,
            "Pa",
            "clutch C0 pressure command (0 .. p_clutch_max)",
            |m| m.u.p_clutch_cmd,
            |m, v| m.u.p_clutch_cmd = v,
        ),
        with_int_type(
            &interface::SYNC_STATE,
            int_input(
                "sync_cmd",
                6,
                None,
                None,
                "synchronizer S0 command: 0 \
            neutral, 1 gear 1, 2 gear 2",
                |m| m.u.sync_cmd,
                |m, v| m.u.sync_cmd = v,
            ),
        ),
        real_input(
            "T_brake_req",
            7,
            "N.m",
            "friction brake torque request at the wheels (total, >= 0)",
            |m| m.u.t_brake_req,
            |m, v| m.u.t_brake_req = v,
        ),
        // ---- outputs ----
        real_output("v_veh", 100, "m/s", "vehicle speed r*w_wheel", |m| m.y.v_veh),
        real_output(
            "a_veh",
            101,
            "m/s2",
            "vehicle acceleration: mean wheel acceleration over the last communication \
            step, r*(w_wheel(t+h) - w_wheel(t))/h",
            |m| m.y.a_veh,
        ),
        real_output("x_veh", 102, "m", "distance travelled", |m| m.y.x_veh),
        real_output("w_eng", 103, "rad/s", "engine / clutch driving side speed", |m| m.y.w_eng),
        real_output("w_in", 104, "rad/s", "AMT input shaft / clutch driven side speed", |m| m.y.w_in),
        real_output("w_out", 105, "rad/s", "AMT output shaft speed", |m| m.y.w_out),
        real_output("w_wheel", 106, "rad/s", "wheel speed", |m| m.y.w_wheel),
        real_output("w_isg", 107, "rad/s", "ISG rotor speed i1*w_in", |m| m.y.w_isg),
        real_output("w_tm", 108, "rad/s", "TM rotor speed i2*w_out", |m| m.y.w_tm),
        real_output(
            "T_clutch",
            109,
            "N.m",
            "torque transmitted by C0, positive from engine to input shaft (evaluation \
            only)",
            |m| m.y.t_clutch,
        ),
        real_output(
            "T_eng",
            110,
            "N.m",
            "true engine crankshaft torque delivered (combustion minus friction and \
            compression; negative while cranking; evaluation only: the controller reads the ECU's report T_eng_meas)",
            |m| m.y.t_eng,
        ),
        real_output("T_isg", 111, "N.m", "ISG torque delivered at its shaft", |m| m.y.t_isg),
        real_output("T_tm", 112, "N.m", "TM torque delivered at its shaft", |m| m.y.t_tm),
        real_output("T_brake", 113, "N.m", "friction brake torque applied at the wheels (magnitude)", |m| m.y.t_brake),
        real_output("T_shaft", 114, "N.m", "half-shaft torque (both shafts) k0*theta0 + c0*dtheta0/dt", |m| {
            m.y.t_shaft
        }),
        real_output("p_clutch", 115, "Pa", "actual clutch pressure after dead time and lag", |m| m.y.p_clutch),
        with_int_type(
            &interface::CLUTCH_STATE,
            int_output("clutch_state", 116, "clutch C0: 0 open, 1 slipping, 2 locked", |m| m.y.clutch_state),
        ),
        with_int_type(
            &interface::SYNC_STATE,
            int_output(
                "sync_state",
                117,
                "synchronizer S0: 0 neutral, 1 gear 1, 2 \
            gear 2",
                |m| m.y.sync_state,
            ),
        ),
        with_int_type(
            &interface::ENGINE_STATE,
            int_output(
                "engine_state",
                118,
                "engine: 0 stopped, 1 turning without \
            combustion, 2 running",
                |m| m.y.engine_state,
            ),
        ),
        int_output("n_stall", 119, "number of engine stalls since start", |m| m.y.n_stall),
        real_output("E_eng", 120, "J", "cumulative engine crankshaft work", |m| m.y.energy.e_eng),
        real_output("E_isg", 121, "J", "cumulative ISG shaft work", |m| m.y.energy.e_isg),
        real_output("E_tm", 122, "J", "cumulative TM shaft work", |m| m.y.energy.e_tm),
        real_output(
            "E_stored",
            123,
            "J",
            "kinetic energy of all inertias and the vehicle plus half-shaft spring \
            energy",
            |m| m.y.e_stored,
        ),
        real_output(
            "E_road",
            124,
            "J",
            "cumulative road-load work: aerodynamic drag, rolling resistance and the grade \
            (negative while rolling downhill)",
            |m| m.y.energy.e_road,
        ),
        real_output("E_brake", 125, "J", "cumulative friction brake loss", |m| m.y.energy.e_brake),
        real_output("E_slip", 126, "J", "cumulative clutch slip loss", |m| m.y.energy.e_slip),
        real_output("E_damp", 127, "J", "cumulative half-shaft damping loss", |m| m.y.energy.e_damp),
        real_output(
            "E_merge",
            128,
            "J",
            "cumulative loss of the speed merges at clutch lock and synchronizer \
            engagement",
            |m| m.y.energy.e_merge,
        ),
        real_output(
            "E_residual",
            129,
            "J",
            "energy audit residual: sources - (E_stored - E_stored(start)) - losses",
            |m| m.y.e_residual,
        ),
        real_output("E_sync", 130, "J", "cumulative synchronizer cone slip loss", |m| m.y.energy.e_sync),
        // ---- outputs: what the HCU reads over the bus (t_meas_delay old) ----
        real_output("v_veh_meas", 140, "m/s", "measured vehicle speed (wheel speed sensors), t_meas_delay old", |m| {
            m.y.meas.bus.v_veh
        }),
        real_output(
            "a_veh_meas",
            141,
            "m/s2",
            "measured vehicle acceleration (ESC): r times the difference quotient \
            of the measured wheel speed over the frame cycle t_can_frame (over the communication step when \
            t_can_frame = 0)",
            |m| m.y.meas.bus.a_veh,
        ),
        real_output("w_eng_meas", 142, "rad/s", "measured engine speed (ECU), t_meas_delay old", |m| {
            m.y.meas.bus.w_eng
        }),
        real_output("w_in_meas", 143, "rad/s", "measured AMT input shaft speed (TCU), t_meas_delay old", |m| {
            m.y.meas.bus.w_in
        }),
        real_output("w_out_meas", 144, "rad/s", "measured AMT output shaft speed (TCU), t_meas_delay old", |m| {
            m.y.meas.bus.w_out
        }),
        real_output("p_clutch_meas", 145, "Pa", "measured clutch pressure (TCU), t_meas_delay old", |m| {
            m.y.meas.bus.p_clutch
        }),
        real_output(
            "T_eng_meas",
            146,
            "N.m",
            "ECU engine torque report, t_meas_delay old: model-based estimate \
            (combustion torque model times 1 + T_eng_report_err, minus friction model, no compression pulses) or, \
            with T_eng_report_estimated = false, the true crankshaft torque",
            |m| m.y.meas.bus.t_eng,
        ),
        real_output(
            "T_isg_meas",
            147,
            "N.m",
            "ISG torque report of its MCU, t_meas_delay old: its estimate T_isg*(1 + \
            T_isg_report_err) + T_isg_report_offset, not the true torque",
            |m| m.y.meas.bus.t_isg,
        ),
        real_output(
            "T_tm_meas",
            148,
            "N.m",
            "TM torque report of its MCU, t_meas_delay old: its estimate T_tm*(1 + \
            T_tm_report_err) + T_tm_report_offset, not the true torque",
            |m| m.y.meas.bus.t_tm,
        ),
        with_int_type(
            &interface::CLUTCH_STATE,
            int_output(
                "clutch_state_meas",
                149,
                "the TCU's clutch state (codes of \
            clutch_state), t_meas_delay old: inferred from its measured slip and pressure (clutch_state_inferred), or \
            the true state",
                |m| m.y.meas.bus.clutch_state,
            ),
        ),
        with_int_type(
            &interface::SYNC_STATE,
            int_output(
                "sync_state_meas",
                150,
                "measured synchronizer state (codes \
            of sync_state), t_meas_delay old",
                |m| m.y.meas.bus.sync_state,
            ),
        ),
        with_int_type(
            &interface::ENGINE_STATE,
            int_output(
                "engine_state_meas",
                151,
                "measured engine state (codes of \
            engine_state), t_meas_delay old",
                |m| m.y.meas.bus.engine_state,
            ),
        ),
        // ---- outputs: alive counters of the frames the HCU received ----
        with_int_type(
            &ALIVE,
            int_output(
                "alive_ecu",
                152,
                "alive counter of the engine ECU's last frame received \
            (w_eng_meas, T_eng_meas, engine_state_meas): frame k carries k mod 16; not advancing = frame lost",
                |m| m.y.alive[Ecu::Engine as usize],
            ),
        ),
        with_int_type(
            &ALIVE,
            int_output(
                "alive_mcu_isg",
                153,
                "alive counter of the ISG MCU's last frame received \
            (T_isg_meas): frame k carries k mod 16; not advancing = frame lost",
                |m| m.y.alive[Ecu::McuIsg as usize],
            ),
        ),
        with_int_type(
            &ALIVE,
            int_output(
                "alive_mcu_tm",
                154,
                "alive counter of the TM MCU's last frame received \
            (T_tm_meas): frame k carries k mod 16; not advancing = frame lost",
                |m| m.y.alive[Ecu::McuTm as usize],
            ),
        ),
        with_int_type(
            &ALIVE,
            int_output(
                "alive_tcu",
                155,
                "alive counter of the TCU's last frame received (w_in_meas, \
            w_out_meas, p_clutch_meas, clutch_state_meas, sync_state_meas): frame k carries k mod 16; not advancing = \
            frame lost",
                |m| m.y.alive[Ecu::Tcu as usize],
            ),
        ),
        with_int_type(
            &ALIVE,
            int_output(
                "alive_esc",
                156,
                "alive counter of the brake/ESC unit's last frame received \
            (v_veh_meas, a_veh_meas): frame k carries k mod 16; not advancing = frame lost",
                |m| m.y.alive[Ecu::Esc as usize],
            ),
        ),
        // ---- locals ----
        as_local(real_output("T_sync", 200, "N.m", "synchronizer S0 torque at the input shaft (0 in neutral)", |m| {
            m.t_sync()
        })),
        with_int_type(
            &SYNC_PHASE,
            as_local(int_output(
                "sync_phase",
                201,
                "synchronizer S0 phase: 0 neutral, 1 fork \
            travel, 2 cone synchronizing, 3 dog engaging, 4 engaged",
                |m| m.sync_phase(),
            )),
        ),
        as_local(real_output(
            "clutch_fill",
            202,
            "1",
            "fill fraction of the clutch C0 piston chamber (1: plates \
            touching, pressure acts)",
            |m| m.clutch_fill(),
        )),
    ]
}

// Where the plant keeps the parameters of each table.
fmi_layer::parameter_parts! {
    [] DhtPlant {
        EngineTable => p.engine;
        ClutchTable => p.clutch;
        IsgTable => p.isg;
        TmTable => p.tm;
        SyncTable => p.sync;
        DrivelineTable => p.driveline;
        VehicleTable => p.vehicle;
        BusTable => p.bus;
        BrakeTable => p.brake;
        PlantTable => p;
    }
}

/// Every parameter of the plant, as its component declares it, in the
/// order of the variable table.
pub fn parameters() -> Vec<Declared<M>> {
    let mut rows = EngineTable::declare::<M>();
    rows.extend(ClutchTable::declare());
    rows.extend(IsgTable::declare());
    rows.extend(TmTable::declare());
    rows.extend(SyncTable::declare());
    rows.extend(DrivelineTable::declare());
    rows.extend(VehicleTable::declare());
    rows.extend(BusTable::declare());
    rows.extend(BrakeTable::declare());
    rows.extend(PlantTable::declare());
    rows
}

/// The variable table: the signals, then the parameters.
pub fn table() -> Vec<Variable<M>> {
    signals().into_iter().chain(parameters().into_iter().map(|d| d.variable)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_layer::FmuModel;

    /// Each parameter row sets exactly one field of `PlantParams`, no two
    /// rows the same one, and every field has its row.
    #[test]
    fn every_parameter_field_is_declared_once() {
        let params = |m: &DhtPlant| serde_json::to_value(m.p).unwrap();
        fmi_layer::params::check_declared_once(&parameters(), DhtPlant::default, params, &[]).unwrap();
    }

    /// The preset values are of the presets the plant ships.
    #[test]
    fn preset_values_name_known_presets() {
        for d in parameters() {
            for (preset, _) in &d.preset_values {
                assert!([crate::presets::IDEAL, crate::presets::HCU].contains(preset), "{}: {preset}", d.variable.name);
            }
        }
    }

    #[test]
    fn value_references_unique_and_grouped() {
        let vars = DhtPlant::variables();
        let mut vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
        vrs.sort();
        let n = vrs.len();
        vrs.dedup();
        assert_eq!(vrs.len(), n, "duplicate value reference");
        let mut names: Vec<&str> = vars.iter().map(|v| v.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "duplicate name");
        for v in vars {
            let ok = match v.causality {
                Causality::Input => (1..100).contains(&v.vr),
                Causality::Output => (100..200).contains(&v.vr),
                Causality::Local => (200..300).contains(&v.vr),
                Causality::Parameter => v.vr >= 1000,
            };
            assert!(ok, "{} has VR {} outside its group", v.name, v.vr);
        }
    }

    /// The generator knows every unit and accepts every
    /// causality/variability pair of the table.
    #[test]
    fn model_description_generates() {
        let xml = fmi_layer::xml::model_description::<DhtPlant>();
        assert!(xml.contains("modelName=\"DhtPlant\""));
        assert!(xml.contains("name=\"T_clutch\""));
        assert!(xml.contains("rpm"));
    }

    #[test]
    fn interface_names_present() {
        let names: Vec<&str> = DhtPlant::variables().iter().map(|v| v.name).collect();
        let causality = |n: &str| DhtPlant::variables().iter().find(|v| v.name == n).map(|v| v.causality);
        for n in interface::COMMAND_NAMES {
            assert_eq!(causality(n), Some(Causality::Input), "{n}");
        }
        for n in interface::BUS_SIGNAL_NAMES {
            assert_eq!(causality(n), Some(Causality::Output), "{n}");
        }
        for n in [
            "v_veh",
            "a_veh",
            "x_veh",
            "w_eng",
            "w_in",
            "w_out",
            "w_wheel",
            "w_isg",
            "w_tm",
            "T_clutch",
            "T_eng",
            "T_isg",
            "T_tm",
            "T_brake",
            "T_shaft",
            "p_clutch",
            "clutch_state",
            "sync_state",
            "engine_state",
            "n_stall",
            "E_eng",
            "E_isg",
            "E_tm",
            "E_stored",
            "E_road",
            "E_brake",
            "E_slip",
            "E_damp",
            "E_merge",
            "E_residual",
        ] {
            assert!(names.contains(&n), "missing {n}");
        }
    }

    /// Every parameter setter writes what the getter reads, and the
    /// validation names the parameter it refuses.
    #[test]
    fn parameters_round_trip_and_validate() {
        for v in DhtPlant::variables().iter().filter(|v| v.causality == Causality::Parameter) {
            let mut m = DhtPlant::default();
            if let Accessor::Real { get, set: Some(set) } = v.access {
                let x = get(&m);
                set(&mut m, x * 0.5 + 1e-4);
                assert_eq!(get(&m), x * 0.5 + 1e-4, "{}", v.name);
                if v.min == Some(0.0) && v.name != "v_start" {
                    set(&mut m, -1.0);
                    let e = m.initialize(0.0, &mut NoLog).expect_err(v.name);
                    assert!(e.contains(v.name), "{e} does not name {}", v.name);
                }
                if let (true, Some(lo)) = (v.min_exclusive, v.min) {
                    let mut m = DhtPlant::default();
                    set(&mut m, lo);
                    let e = m.initialize(0.0, &mut NoLog).expect_err(v.name);
                    assert!(e.contains(v.name) && e.contains("within ("), "{e}");
                }
            }
        }
        let mut m = DhtPlant::default();
        m.p.h_int = 2e-3;
        assert!(m.initialize(0.0, &mut NoLog).unwrap_err().contains("h_int"));
        m.p.h_int = 1e-12;
        assert!(m.initialize(0.0, &mut NoLog).unwrap_err().contains("h_int"));
    }
}
