//! modelDescription.xml of FMI 3.0 Co-Simulation, generated from the same
//! variable table as the FMI 2.0 one ([`crate::xml`]): the same units and
//! display units, declared types (`Float64Type` with quantity, unit,
//! display unit and nominal; the code types with item names, the modes
//! and states, as `EnumerationType` with one `Item` per code, the others as
//! `Int32Type` with their range and the meaning of every code), log
//! categories, default experiment, variables (`Float64`, `Int32`,
//! `Enumeration` (FMI 3.0 reads and writes them with fmi3GetInt64 /
//! fmi3SetInt64), `Boolean`, `String` with the
//! same value references, causalities, variabilities, bounds and start
//! values) and ModelStructure (the same dependencies, by value reference as
//! FMI 3.0 writes them), plus the independent variable `time` FMI 3.0
//! requires, at value reference [`TIME_VR`].

use crate::model::FmuModel;
use crate::variables::{summary, Causality, VarType, Variable};
use crate::xml::{
    causality_name, check_table, display_factor, escape, format_real, has_start, initial_dependencies, initial_for,
    real_type, start_text, used_int_types, used_real_types, variability_name, write_bounds, write_default_experiment,
    write_log_categories, write_unit_definitions, GENERATION_TOOL,
};
use std::fmt::Write;

/// Value reference of the independent variable `time` [s] (no table uses 0).
pub const TIME_VR: u32 = 0;

fn type_name3<M>(v: &Variable<M>) -> &'static str {
    match v.var_type() {
        VarType::Real => "Float64",
        VarType::Integer if is_enumeration3(v) => "Enumeration",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// Whether `v` is an Enumeration variable in FMI 3.0 (an Integer of a code
/// type with item names).
pub fn is_enumeration3<M>(v: &Variable<M>) -> bool {
    v.var_type() == VarType::Integer && v.int_type.is_some_and(|t| t.is_enumeration())
}

/// The complete FMI 3.0 modelDescription.xml of `M`. Panics when the table
/// breaks a rule (as [`crate::xml::model_description`]) or uses the value
/// reference of `time`.
pub fn model_description3<M: FmuModel>() -> String {
    let vars = M::variables();
    check_table::<M>(vars);
    assert!(
        vars.iter().all(|v| v.vr != TIME_VR),
        "{}: value reference {TIME_VR} is the FMI 3.0 independent variable time",
        M::MODEL_IDENTIFIER
    );
    let model = M::default();
    let mut x = String::with_capacity(256 * vars.len() + 4096);
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription\n  fmiVersion=\"3.0\"\n  modelName=\"{}\"\n  instantiationToken=\"{}\"\
            \n  description=\"{}\"\n  version=\"{}\"\n  generationTool=\"{}\"\n  variableNamingConvention=\"flat\">",
        escape(M::MODEL_NAME),
        escape(M::GUID),
        escape(M::DESCRIPTION),
        env!("CARGO_PKG_VERSION"),
        escape(GENERATION_TOOL),
    );
    let _ = writeln!(
        x,
        "\n  <CoSimulation\n    modelIdentifier=\"{}\"\n    canHandleVariableCommunicationStepSize=\"true\"\
            \n    canGetAndSetFMUState=\"true\"\n    canSerializeFMUState=\"true\"\
            \n    providesDirectionalDerivatives=\"false\"\n    providesAdjointDerivatives=\"false\"\
            \n    canBeInstantiatedOnlyOncePerProcess=\"false\"\n    maxOutputDerivativeOrder=\"0\"\
            \n    providesIntermediateUpdate=\"false\"\n    hasEventMode=\"false\"\
            \n    canReturnEarlyAfterIntermediateUpdate=\"false\"/>",
        escape(M::MODEL_IDENTIFIER)
    );
    write_unit_definitions(&mut x, vars);
    write_type_definitions3(&mut x, vars);
    write_log_categories(&mut x);
    write_default_experiment::<M>(&mut x);
    x.push_str("\n  <ModelVariables>\n");
    let _ = writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{TIME_VR}\" description=\"simulation time\" \
        causality=\"independent\" variability=\"continuous\" declaredType=\"Time\" unit=\"s\"/>"
    );
    for v in vars {
        let ty = v.var_type();
        let _ = write!(x, "    <{} name=\"{}\" valueReference=\"{}\"", type_name3(v), escape(v.name), v.vr);
        if !v.description.is_empty() {
            let _ = write!(x, " description=\"{}\"", escape(&summary(v.description)));
        }
        let _ = write!(
            x,
            " causality=\"{}\" variability=\"{}\"",
            causality_name(v.causality),
            variability_name(v.variability)
        );
        if let Ok(Some(initial)) = initial_for(v.causality, v.variability) {
            let _ = write!(x, " initial=\"{initial}\"");
        }
        let declared = match ty {
            VarType::Real => real_type(v.unit).map(|t| t.name),
            VarType::Integer => v.int_type.map(|t| t.name),
            VarType::Boolean | VarType::String => None,
        };
        if let Some(name) = declared {
            let _ = write!(x, " declaredType=\"{}\"", escape(name));
        }
        if !v.unit.is_empty() {
            let _ = write!(x, " unit=\"{}\"", escape(v.unit));
        }
        write_bounds(&mut x, v);
        if ty == VarType::String {
            // FMI 3.0: the start value of a String is a child element
            x.push('>');
            if has_start(v.causality) {
                let _ = write!(x, "<Start value=\"{}\"/>", start_text(v, &model));
            }
            x.push_str("</String>\n");
        } else {
            if has_start(v.causality) {
                let _ = write!(x, " start=\"{}\"", start_text(v, &model));
            }
            x.push_str("/>\n");
        }
    }
    x.push_str("  </ModelVariables>\n");
    write_model_structure3(&mut x, vars);
    x.push_str("\n</fmiModelDescription>\n");
    x
}

/// TypeDefinitions: the Float64 types of the units used (and Time, for the
/// independent variable), then the Integer code types as Int32Type.
fn write_type_definitions3<M>(x: &mut String, vars: &[Variable<M>]) {
    x.push_str("\n  <TypeDefinitions>\n");
    let mut reals = used_real_types(vars);
    if !reals.iter().any(|t| t.unit == "s") {
        reals.insert(0, real_type("s").expect("the Time type"));
    }
    for t in reals {
        let _ = write!(
            x,
            "    <Float64Type name=\"{}\" quantity=\"{}\" unit=\"{}\"",
            escape(t.name),
            escape(t.quantity),
            escape(t.unit)
        );
        if display_factor(t).is_some() {
            let _ = write!(x, " displayUnit=\"{}\"", escape(t.display_unit));
        }
        if let Some(n) = t.nominal {
            let _ = write!(x, " nominal=\"{}\"", format_real(n));
        }
        x.push_str("/>\n");
    }
    for t in used_int_types(vars) {
        if t.is_enumeration() {
            let _ = writeln!(
                x,
                "    <EnumerationType name=\"{}\" description=\"{}\">",
                escape(t.name),
                escape(t.description)
            );
            for (value, item) in (t.min..).zip(t.items) {
                let _ = writeln!(x, "      <Item name=\"{}\" value=\"{value}\"/>", escape(item));
            }
            x.push_str("    </EnumerationType>\n");
        } else {
            let _ = writeln!(
                x,
                "    <Int32Type name=\"{}\" description=\"{}\" min=\"{}\" max=\"{}\"/>",
                escape(t.name),
                escape(t.description),
                t.min,
                t.max
            );
        }
    }
    x.push_str("  </TypeDefinitions>\n");
}

/// ModelStructure: every output (`dependencies=""`: computed in the step,
/// none depends directly on an input) and every initial unknown with the
/// value references of its knowns.
fn write_model_structure3<M>(x: &mut String, vars: &[Variable<M>]) {
    let outputs: Vec<&Variable<M>> = vars.iter().filter(|v| v.causality == Causality::Output).collect();
    if outputs.is_empty() {
        x.push_str("\n  <ModelStructure/>\n");
        return;
    }
    x.push_str("\n  <ModelStructure>\n");
    for v in &outputs {
        let _ = writeln!(x, "    <Output valueReference=\"{}\" dependencies=\"\"/>", v.vr);
    }
    for v in &outputs {
        let deps: Vec<String> = initial_dependencies(vars, v).iter().map(|&i| vars[i - 1].vr.to_string()).collect();
        let _ = writeln!(x, "    <InitialUnknown valueReference=\"{}\" dependencies=\"{}\"/>", v.vr, deps.join(" "));
    }
    x.push_str("  </ModelStructure>\n");
}
