//! The SSV functions of the module (`eval::ssv`): SSP 1.0
//! parameter-value files read, checked against a model's variables and
//! written, for `dht_harness.ssv` (which finds the shipped presets, turns
//! FMPy's model description into the plain variables and raises its
//! PresetError with the message).
//!
//! A variable crosses as the tuple (name, causality, variability, type,
//! min, max, unit), min, max and unit as written or None; a parameter of a
//! file as (name, value element, value text, unit or None); a value as a
//! float (Real), an int (Integer) or a bool (Boolean). Refusals raise
//! `SsvError` (a `ValueError`) with the eval crate's message.

use eval::ssv::{self, ParamValue, Parameter, Variable, VALUE_TYPES};
use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyInt};
use pyo3::IntoPyObjectExt;
use std::path::PathBuf;

create_exception!(
    dht_eval,
    SsvError,
    PyValueError,
    "An SSV parameter file (or values meant for one) that a model cannot take."
);

fn ssv_err(e: String) -> PyErr {
    SsvError::new_err(e)
}

/// (name, causality, variability, type, min, max, unit).
type VariableTuple = (String, String, String, String, Option<String>, Option<String>, Option<String>);
/// (name, value element, value text, unit).
type ParameterTuple = (String, String, String, Option<String>);

fn variable((name, causality, variability, type_name, min, max, unit): VariableTuple) -> Variable {
    Variable { name, causality, variability, type_name, min, max, unit }
}

fn variables(v: Vec<VariableTuple>) -> Vec<Variable> {
    v.into_iter().map(variable).collect()
}

fn parameter((name, kind, text, unit): ParameterTuple) -> PyResult<Parameter> {
    let kind = VALUE_TYPES.iter().copied().find(|t| *t == kind).ok_or_else(|| {
        PyValueError::new_err(format!("{kind:?} is not an SSV value element ({})", VALUE_TYPES.join(", ")))
    })?;
    Ok(Parameter { name, kind, text, unit })
}

fn to_python(py: Python<'_>, v: ParamValue) -> PyResult<Py<PyAny>> {
    match v {
        ParamValue::Real(x) => x.into_py_any(py),
        ParamValue::Integer(i) => i.into_py_any(py),
        ParamValue::Boolean(b) => b.into_py_any(py),
    }
}

/// A bool as a Boolean, an int as an Integer (a Real beyond 32 bits), any
/// other number as a Real.
fn from_python(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(ParamValue::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj.extract()?;
        return Ok(i32::try_from(i).map(ParamValue::Integer).unwrap_or(ParamValue::Real(i as f64)));
    }
    obj.extract::<f64>().map(ParamValue::Real).map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: {} is not a number or a bool",
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })
}

/// (ParameterSet name, parameters in file order, SHA-256 of the bytes) of
/// the SSV file at `path`.
#[pyfunction]
fn ssv_read(path: PathBuf) -> PyResult<(String, Vec<ParameterTuple>, String)> {
    let f = ssv::read_ssv(&path).map_err(ssv_err)?;
    let params = f.parameters.into_iter().map(|p| (p.name, p.kind.to_string(), p.text, p.unit)).collect();
    Ok((f.name, params, f.sha256))
}

/// [(name, value)] of the parameters read from the file at `path`, in
/// file order, checked against the variables of the model (`role`: plant,
/// controller; `model`: its name).
#[pyfunction]
fn ssv_check(
    py: Python<'_>,
    path: PathBuf,
    parameters: Vec<ParameterTuple>,
    variables: Vec<VariableTuple>,
    role: &str,
    model: &str,
) -> PyResult<Vec<(String, Py<PyAny>)>> {
    let params = parameters.into_iter().map(parameter).collect::<PyResult<Vec<_>>>()?;
    let values = ssv::check(&path, &params, &self::variables(variables), role, model).map_err(ssv_err)?;
    values.into_iter().map(|(n, v)| Ok((n, to_python(py, v)?))).collect()
}

/// Refuse (naming the file `path`) a `name` that is not a parameter of the
/// model.
#[pyfunction]
fn ssv_parameter(path: PathBuf, name: &str, variables: Vec<VariableTuple>, role: &str, model: &str) -> PyResult<()> {
    ssv::parameter(&path, name, &self::variables(variables), role, model).map(|_| ()).map_err(ssv_err)
}

/// Refuse `value` (written `text`) outside the variable's min/max; the
/// message begins with `where`.
#[pyfunction]
#[pyo3(name = "ssv_check_bounds")]
fn check_bounds(r#where: &str, text: &str, value: f64, variable: VariableTuple) -> PyResult<()> {
    ssv::check_bounds(r#where, text, value, &self::variable(variable)).map_err(ssv_err)
}

/// Write `values` ([(name, value)]) as the SSV file `path` (atomically)
/// for the model of `variables`, each checked as `ssv_check` reads it back
/// (a parameter, of its type, inside its min/max; a Real with the
/// variable's unit).
#[pyfunction]
#[pyo3(signature = (path, name, values, variables, role, model, description="", generation_tool=""))]
#[allow(clippy::too_many_arguments)]
fn ssv_write(
    path: PathBuf,
    name: &str,
    values: Vec<(String, Bound<'_, PyAny>)>,
    variables: Vec<VariableTuple>,
    role: &str,
    model: &str,
    description: &str,
    generation_tool: &str,
) -> PyResult<()> {
    let given = values.iter().map(|(n, v)| Ok((n.clone(), from_python(n, v)?))).collect::<PyResult<Vec<_>>>()?;
    let checked = ssv::checked_values(&path, &given, &self::variables(variables), role, model).map_err(ssv_err)?;
    let refs: Vec<(&str, ParamValue, &str)> = checked.iter().map(|(n, v, u)| (n.as_str(), *v, u.as_str())).collect();
    let text = ssv::document(name, description, generation_tool, &refs)
        .map_err(|e| ssv_err(format!("{}: {e}", path.display())))?;
    ssv::write_atomic(&path, &text).map_err(ssv_err)
}

/// Add the SSV functions, `SsvError` and `SSV_NS` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SsvError", m.py().get_type::<SsvError>())?;
    m.add("SSV_NS", ssv::SSV_NS)?;
    for f in [
        wrap_pyfunction!(ssv_read, m)?,
        wrap_pyfunction!(ssv_check, m)?,
        wrap_pyfunction!(ssv_parameter, m)?,
        wrap_pyfunction!(check_bounds, m)?,
        wrap_pyfunction!(ssv_write, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
