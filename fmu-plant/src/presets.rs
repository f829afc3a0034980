//! Parameter presets of the plant: `realistic` (the defaults: the timing
//! and hardware of a production DHT), `ideal` (no bus latency, exact
//! torque report, instant synchronizer, clutch fill and brake, no
//! backlash: the idealised plant under which the paper's simulation was
//! run) and `hcu` (realistic, and the HCU's measurements as a production
//! HCU receives them: the MCUs' torque estimates with their error, the
//! sensors' resolution and noise, the clutch state the TCU infers; not the
//! default while the coordinated controller's synchronization does not
//! complete every switch on it: docs/design.md section 3a).
//!
//! The presets are owned here, as Rust values. The packaging tool writes
//! them out as SSP 1.0 parameter-value files (`ideal.ssv`,
//! `realistic.ssv`); both files list the same parameters ([`PRESET_NAMES`]),
//! so loading one after the other switches cleanly between them.

use crate::bus::SensorParams;
use crate::{DhtPlant, PlantParams};
pub use dht_fmi::presets::{ParamValue, Preset};

/// The parameters that tell the two presets apart (every timing and
/// hardware parameter of DESIGN section 3a and the fault switches).
pub const PRESET_NAMES: &[&str] = &[
    "t_cmd_delay",
    "t_meas_delay",
    "t_can_frame",
    "res_w_eng",
    "res_w_in",
    "res_w_out",
    "res_v_veh",
    "res_p_clutch",
    "sigma_w_eng",
    "sigma_w_in",
    "sigma_w_out",
    "sigma_v_veh",
    "sigma_p_clutch",
    "t_isg_dead",
    "dTdt_isg_max",
    "tau_isg",
    "t_tm_dead",
    "dTdt_tm_max",
    "tau_tm",
    "T_isg_report_err",
    "T_isg_report_offset",
    "T_tm_report_err",
    "T_tm_report_offset",
    "T_eng_report_estimated",
    "T_eng_report_err",
    "t_sync_travel",
    "T_sync_cone",
    "t_sync_dog",
    "T_sync_release",
    "t_sync_out",
    "t_clutch_fill",
    "mu_s",
    "k_mu_clutch",
    "backlash",
    "t_brake_dead",
    "tau_brake",
    "dTdt_brake_max",
    "fault_engine_no_fire",
    "fault_sync_blocked",
    "fault_clutch_stuck_open",
    "clutch_state_inferred",
    "dn_clutch_lock",
    "t_clutch_lock_debounce",
    "p_clutch_kiss",
    "fault_meas_dropout_t",
    "frame_loss_p",
    "fault_isg_derate",
];

/// Torque-rate limit that no request reaches: no limit [N.m/s].
const NO_RATE_LIMIT: f64 = 1e9;
/// Release torque that no drive reaches: leaves gear under any torque [N.m].
const ANY_TORQUE: f64 = 1e6;

impl PlantParams {
    /// The idealised plant: the defaults with every realism parameter of
    /// [`PRESET_NAMES`] at its ideal value (the faults stay off).
    pub fn ideal() -> Self {
        let mut p = PlantParams::default();
        p.bus.t_cmd_delay = 0.0;
        p.bus.t_meas_delay = 0.0;
        for m in [&mut p.isg, &mut p.tm] {
            m.dead_time = 0.0;
            m.rate_max = NO_RATE_LIMIT;
            m.report_err = 0.0;
            m.report_offset = 0.0;
        }
        p.engine.report_estimated = false;
        p.engine.report_err = 0.0;
        p.sync.t_travel = 0.0;
        p.sync.t_cone = 0.0;
        p.sync.t_dog = 0.0;
        p.sync.t_release = ANY_TORQUE;
        p.sync.t_out = 0.0;
        p.clutch.t_fill = 0.0;
        p.clutch.mu_s = 0.138; // 1.15*mu_d, the idealised dry-clutch-like hysteresis
        p.clutch.k_mu = 0.0;
        p.driveline.backlash = 0.0;
        p.brake.dead_time = 0.0;
        p.brake.tau = 0.0;
        p.brake.rate_max = 0.0;
        p.bus.t_frame = 0.0;
        p.bus.sensors = SensorParams::default();
        p.bus.tcu.inferred = false;
        p
    }
}

/// Read the preset parameters of `params` through the variable table.
fn values_of(params: PlantParams) -> Vec<(&'static str, ParamValue, &'static str)> {
    dht_fmi::presets::values_of(&DhtPlant { p: params, ..DhtPlant::default() }, PRESET_NAMES)
}

impl PlantParams {
    /// The realistic plant with the HCU's measurements as a production HCU
    /// receives them (preset `hcu`).
    pub fn hcu() -> Self {
        let mut p = PlantParams::default();
        p.isg.report_err = HCU_ISG_REPORT.0;
        p.isg.report_offset = HCU_ISG_REPORT.1;
        p.tm.report_err = HCU_TM_REPORT.0;
        p.tm.report_offset = HCU_TM_REPORT.1;
        p.bus.sensors = HCU_SENSORS;
        p.bus.tcu.inferred = true;
        p
    }
}

/// The MCUs' torque estimates of the `hcu` preset (relative error,
/// offset [N.m]): a few percent, as an MCU's torque estimate from its
/// current model (docs/design.md section 3a).
const HCU_ISG_REPORT: (f64, f64) = (0.02, 0.5);
const HCU_TM_REPORT: (f64, f64) = (-0.02, -0.5);
/// The sensors of the `hcu` preset: resolution (1 r/min crank sensor,
/// 0.5 r/min resolvers, 0.01 km/h wheel speed, 1 kPa) and noise of half of
/// it (the order of `SensorParams`).
const HCU_SENSORS: SensorParams =
    SensorParams { res: [1.0, 0.5, 0.5, 0.01, 1000.0], sigma: [0.5, 0.25, 0.25, 0.005, 500.0] };

/// The presets, `ideal` first, then the default `realistic`, then `hcu`.
pub fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "ideal",
            description:
                "idealised DhtPlant: no bus latency, exact engine torque report, instant synchronizer and brake, no clutch fill, no backlash, no faults",
            values: values_of(PlantParams::ideal()),
        },
        Preset {
            name: "realistic",
            description: "DhtPlant defaults: CAN latency and frames with alive counters, motor and ECU dynamics, synchronizer phases, clutch fill, backlash, brake hydraulics, no faults",
            values: values_of(PlantParams::default()),
        },
        Preset {
            name: "hcu",
            description: "realistic DhtPlant with the HCU's measurements as a production HCU receives them: MCU torque estimates with their error, sensor resolution and noise, the clutch state the TCU infers",
            values: values_of(PlantParams::hcu()),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use dht_fmi::{Causality, FmuModel};

    #[test]
    fn preset_names_are_parameters_and_unique() {
        let mut seen = std::collections::HashSet::new();
        for n in PRESET_NAMES {
            assert!(seen.insert(*n), "{n} twice");
            let v = DhtPlant::variables().iter().find(|v| v.name == *n).expect(n);
            assert_eq!(v.causality, Causality::Parameter, "{n}");
        }
        let p = presets();
        assert_eq!(p.len(), 3);
        assert_eq!(p[0].values.len(), PRESET_NAMES.len());
    }

    #[test]
    fn realistic_preset_is_the_default() {
        let mut m = DhtPlant::default();
        let real = &presets()[1];
        assert_eq!(values_of(m.p), real.values);
        m.p = PlantParams::ideal();
        assert!(m.validate().is_ok());
    }
}
