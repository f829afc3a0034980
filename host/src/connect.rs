//! Connection by name: every input of the target FMU whose name equals an
//! output of the source FMU is fed from that output; the two must have the
//! same base type (Integer and Enumeration are one exchange type). What an
//! input without a source gets (a master's own signal, its start value) is
//! the master's business.

use crate::model_description::{BaseType, ScalarVariable};

/// One input of the target FMU and where the rule connects it from.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    pub name: String,
    /// Exchange type: Real, Integer (also for Enumeration) or Boolean.
    pub base_type: BaseType,
    /// Value reference of the input in the target FMU.
    pub vr: u32,
    /// Value reference of the output of the same name in the source FMU,
    /// `None` when the source has no such output.
    pub source_vr: Option<u32>,
}

/// The exchange type of `v`: Integer for Enumeration, an error for String
/// (not exchanged between FMUs).
pub fn exchange_type(v: &ScalarVariable) -> Result<BaseType, String> {
    match v.base_type {
        BaseType::Enumeration | BaseType::Integer => Ok(BaseType::Integer),
        BaseType::Real => Ok(BaseType::Real),
        BaseType::Boolean => Ok(BaseType::Boolean),
        BaseType::String => Err(format!("variable {} has unsupported type String", v.name)),
    }
}

/// Every input of `to` (the target's variables, in their order), each with
/// the output of the same name of `from` (the source's variables) if there
/// is one. An error when a connected pair differs in exchange type (the
/// message names the signal and the two types) or an input is a String.
pub fn connect_by_name(from: &[ScalarVariable], to: &[ScalarVariable]) -> Result<Vec<Input>, String> {
    let mut inputs = Vec::new();
    for v in to.iter().filter(|v| v.causality == "input") {
        let base_type = exchange_type(v)?;
        let source = from.iter().find(|s| s.causality == "output" && s.name == v.name);
        if let Some(s) = source {
            let source_type = exchange_type(s)?;
            if source_type != base_type {
                return Err(format!("type mismatch on {}: output {source_type:?} -> input {base_type:?}", v.name));
            }
        }
        inputs.push(Input { name: v.name.clone(), base_type, vr: v.vr, source_vr: source.map(|s| s.vr) });
    }
    Ok(inputs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(name: &str, vr: u32, causality: &str, base_type: BaseType) -> ScalarVariable {
        ScalarVariable {
            name: name.into(),
            vr,
            causality: causality.into(),
            variability: "discrete".into(),
            base_type,
            start: None,
            unit: None,
            min: None,
            max: None,
        }
    }

    #[test]
    fn inputs_in_order_with_their_sources() {
        let from = [
            var("a", 1, "output", BaseType::Real),
            var("m", 2, "output", BaseType::Enumeration),
            var("p", 3, "parameter", BaseType::Real),
        ];
        let to = [
            var("m", 10, "input", BaseType::Integer),
            var("p", 11, "input", BaseType::Real),
            var("a", 12, "input", BaseType::Real),
        ];
        let inputs = connect_by_name(&from, &to).unwrap();
        let got: Vec<_> = inputs.iter().map(|i| (i.name.as_str(), i.base_type, i.vr, i.source_vr)).collect();
        assert_eq!(
            got,
            [
                ("m", BaseType::Integer, 10, Some(2)),
                ("p", BaseType::Real, 11, None),
                ("a", BaseType::Real, 12, Some(1))
            ]
        );
    }

    #[test]
    fn refuses_a_type_mismatch_and_strings() {
        let e = connect_by_name(&[var("a", 1, "output", BaseType::Boolean)], &[var("a", 2, "input", BaseType::Real)])
            .unwrap_err();
        assert!(e.contains("type mismatch on a"), "{e}");
        assert!(connect_by_name(&[], &[var("s", 2, "input", BaseType::String)]).is_err());
    }
}
