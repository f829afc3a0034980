//! Parameter presets of the plant: `realistic` (the defaults: the timing
//! and hardware of a production DHT) and `ideal` (no bus latency, exact
//! torque report, instant synchronizer and clutch fill, no backlash: the
//! idealised plant under which the paper's simulation was run).
//!
//! The presets are owned here, as Rust values. The packaging tool writes
//! them out as SSP 1.0 parameter-value files (`ideal.ssv`,
//! `realistic.ssv`); both files list the same parameters ([`PRESET_NAMES`]),
//! so loading one after the other switches cleanly between them.

use crate::{DhtPlant, PlantParams};
use dht_fmi::{Accessor, FmuModel};

/// A parameter value of a preset, typed as in modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One named preset.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// File stem of the SSV file (`ideal`, `realistic`).
    pub name: &'static str,
    /// One-line meaning (written into the SSV file).
    pub description: &'static str,
    /// (FMI parameter name, value, unit) in [`PRESET_NAMES`] order.
    pub values: Vec<(&'static str, ParamValue, &'static str)>,
}

/// The parameters that tell the two presets apart (every timing and
/// hardware parameter of DESIGN section 3a and the fault switches).
pub const PRESET_NAMES: &[&str] = &["tau_isg", "tau_tm"];

impl PlantParams {
    /// The idealised plant: the defaults with every realism parameter of
    /// [`PRESET_NAMES`] at its ideal value.
    pub fn ideal() -> Self {
        PlantParams::default()
    }
}

/// Read the preset parameters of `params` through the variable table.
fn values_of(params: PlantParams) -> Vec<(&'static str, ParamValue, &'static str)> {
    let m = DhtPlant { p: params, ..DhtPlant::default() };
    PRESET_NAMES
        .iter()
        .map(|name| {
            let v = DhtPlant::variables().iter().find(|v| v.name == *name).unwrap_or_else(|| panic!("preset parameter {name} not in the variable table"));
            let val = match v.access {
                Accessor::Real { get, .. } => ParamValue::Real(get(&m)),
                Accessor::Integer { get, .. } => ParamValue::Integer(get(&m)),
                Accessor::Boolean { get, .. } => ParamValue::Boolean(get(&m)),
            };
            (v.name, val, v.unit)
        })
        .collect()
}

/// Both presets, `ideal` first.
pub fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "ideal",
            description: "idealised DhtPlant: no bus latency, exact engine torque report, instant synchronizer, no clutch fill, no backlash, no faults",
            values: values_of(PlantParams::ideal()),
        },
        Preset {
            name: "realistic",
            description: "DhtPlant defaults: CAN latency, motor and ECU dynamics, synchronizer phases, clutch fill, backlash, no faults",
            values: values_of(PlantParams::default()),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use dht_fmi::Causality;

    #[test]
    fn preset_names_are_parameters_and_unique() {
        let mut seen = std::collections::HashSet::new();
        for n in PRESET_NAMES {
            assert!(seen.insert(*n), "{n} twice");
            let v = DhtPlant::variables().iter().find(|v| v.name == *n).expect(n);
            assert_eq!(v.causality, Causality::Parameter, "{n}");
        }
        let p = presets();
        assert_eq!(p.len(), 2);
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
