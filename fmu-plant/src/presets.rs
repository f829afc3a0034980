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
//! `realistic.ssv`); the files list the same parameters ([`preset_names`]),
//! so loading one after the other switches cleanly between them.

use crate::{variables, DhtPlant, PlantParams};
pub use fmi_layer::presets::{ParamValue, Preset};

/// Name of the idealised preset (the conditions of the paper's simulation).
pub const IDEAL: &str = "ideal";
/// Name of the default preset: the plant's defaults.
pub const REALISTIC: &str = "realistic";
/// Name of the preset with the HCU's measurements as a production HCU receives them.
pub const HCU: &str = "hcu";

/// Torque-rate limit that no request reaches: no limit [N.m/s].
pub const NO_RATE_LIMIT: f64 = 1e9;
/// Release torque that no drive reaches: leaves gear under any torque [N.m].
pub const ANY_TORQUE: f64 = 1e6;

/// The parameters every preset file lists (those the presets tell apart:
/// every timing and hardware parameter of docs/design.md section 3a and the
/// fault switches), in the order of the variable table: the parameters
/// their components declare `in_presets` or with a preset value.
pub fn preset_names() -> Vec<&'static str> {
    variables::parameters().into_iter().filter(|d| d.in_presets).map(|d| d.variable.name).collect()
}

impl PlantParams {
    /// The parameters of the preset `preset`: the defaults, with the values
    /// the components declare for it set through the variable table.
    pub fn preset(preset: &str) -> Self {
        let mut m = DhtPlant::default();
        for d in variables::parameters() {
            d.apply(&mut m, preset);
        }
        m.p
    }

    /// The idealised plant: every realism parameter at its ideal value
    /// (the faults stay off).
    pub fn ideal() -> Self {
        Self::preset(IDEAL)
    }

    /// The realistic plant with the HCU's measurements as a production HCU
    /// receives them: the MCUs' torque estimates with their error, the
    /// sensors' resolution and noise, the clutch state the TCU infers.
    pub fn hcu() -> Self {
        Self::preset(HCU)
    }
}

/// Read the preset parameters of `params` through the variable table.
fn values_of(params: PlantParams) -> Vec<(&'static str, ParamValue, &'static str)> {
    fmi_layer::presets::values_of(&DhtPlant { p: params, ..DhtPlant::default() }, &preset_names())
}

/// The presets, `ideal` first, then the default `realistic`, then `hcu`.
pub fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: IDEAL,
            description:
                "idealised DhtPlant: no bus latency, exact engine torque report, instant synchronizer and brake, no \
                    clutch fill, no backlash, no faults",
            values: values_of(PlantParams::ideal()),
        },
        Preset {
            name: REALISTIC,
            description: "DhtPlant defaults: CAN latency and frames with alive counters, motor and ECU dynamics, \
                synchronizer phases, clutch fill, backlash, brake hydraulics, no faults",
            values: values_of(PlantParams::default()),
        },
        Preset {
            name: HCU,
            description:
                "realistic DhtPlant with the HCU's measurements as a production HCU receives them: MCU torque \
                estimates with their error, sensor resolution and noise, the clutch state the TCU infers",
            values: values_of(PlantParams::hcu()),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_layer::{Causality, FmuModel};

    #[test]
    fn preset_names_are_parameters_and_unique() {
        let mut seen = std::collections::HashSet::new();
        let names = preset_names();
        for n in &names {
            assert!(seen.insert(*n), "{n} twice");
            let v = DhtPlant::variables().iter().find(|v| v.name == *n).expect(n);
            assert_eq!(v.causality, Causality::Parameter, "{n}");
        }
        let p = presets();
        assert_eq!(p.len(), 3);
        assert_eq!(p[0].values.len(), names.len());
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
