//! Named sets of parameter values (presets, profiles) of a model, read
//! through its variable table; the packaging tool writes them as SSP 1.0
//! parameter-value files.

use crate::{Accessor, FmuModel};

/// A parameter value of a preset, typed as in modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One named set of parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// File stem of the SSV file.
    pub name: &'static str,
    /// One-line meaning (written into the SSV file).
    pub description: &'static str,
    /// (FMI parameter name, value, unit) in the order of the names given.
    pub values: Vec<(&'static str, ParamValue, &'static str)>,
}

/// The values of the parameters `names` in the model `m`, read through its
/// variable table. Panics on a name that is not in the table (a preset
/// definition error, caught by the owner's tests).
pub fn values_of<M: FmuModel>(m: &M, names: &[&str]) -> Vec<(&'static str, ParamValue, &'static str)> {
    names
        .iter()
        .map(|name| {
            let v = M::variables()
                .iter()
                .find(|v| v.name == *name)
                .unwrap_or_else(|| panic!("preset parameter {name} not in the variable table of {}", M::MODEL_NAME));
            let val = match v.access {
                Accessor::Real { get, .. } => ParamValue::Real(get(m)),
                Accessor::Integer { get, .. } => ParamValue::Integer(get(m)),
                Accessor::Boolean { get, .. } => ParamValue::Boolean(get(m)),
                Accessor::String { .. } => panic!(
                    "preset parameter {name} of {} is a String; presets hold numbers and Booleans only",
                    M::MODEL_NAME
                ),
            };
            (v.name, val, v.unit)
        })
        .collect()
}
