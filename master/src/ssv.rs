//! Parameter files: SSP 1.0 parameter-value files (SSV), the format of the
//! presets the packaging tool writes (`dist/presets/ideal.ssv`,
//! `realistic.ssv`, the controller profiles
//! `DhtCoordinatedController-paper.ssv`, ...), applied as start values of
//! the plant or of the controller before initialization (`dht-master run
//! --plant-params FILE_OR_NAME`, `--controller-params FILE_OR_NAME`).
//!
//! The file is read and checked by [`eval::ssv`] (the reader the
//! Python harness uses too, with the same messages) against the plant's
//! variables as the importer reads them from its modelDescription.xml
//! ([`fmu_variables`], handed over as [`eval::ssv::Variable`]s). What
//! stays here is the master's part: where a preset name is looked for, the
//! values as start values of a run, and the record of the file (its
//! SHA-256 among them) with the run.

use crate::cosim::ParamValue;
use eval::ssv::{self as format, Variable};
use host::{BaseType, ScalarVariable};
use std::io::Read;
use std::path::{Path, PathBuf};

pub use eval::ssv::{read_ssv, SsvFile, SSV_NS};

/// Where the packaging tool writes the presets (relative to the checkout).
pub const DIST_PRESETS: &str = "dist/presets";
/// The copies the Python harness ships (relative to the checkout).
pub const HARNESS_PRESETS: &str = "python-harness/src/dht_harness/presets";

/// A parameter file checked against the plant: the start values to set.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Preset {
    /// Absolute path of the file.
    pub file: String,
    pub name: String,
    pub sha256: String,
    /// (name, value) in file order.
    #[serde(serialize_with = "crate::json::ordered")]
    pub values: Vec<(String, ParamValue)>,
    /// The option's value as given (a path or a preset name): the source
    /// of the values in the provenance block.
    #[serde(skip)]
    pub given: String,
}

fn type_name(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "Real",
        BaseType::Integer => "Integer",
        BaseType::Boolean => "Boolean",
        BaseType::String => "String",
        BaseType::Enumeration => "Enumeration",
    }
}

/// The importer's variables as the SSV checker takes them.
pub fn variables(vars: &[ScalarVariable]) -> Vec<Variable> {
    vars.iter()
        .map(|v| Variable {
            name: v.name.clone(),
            causality: v.causality.clone(),
            variability: v.variability.clone(),
            type_name: type_name(v.base_type).to_string(),
            min: v.min.clone(),
            max: v.max.clone(),
            unit: v.unit.clone(),
        })
        .collect()
}

/// A checked value as a start value of the run.
fn start_value(v: format::ParamValue) -> ParamValue {
    match v {
        format::ParamValue::Real(x) => ParamValue::Real(x),
        format::ParamValue::Integer(i) => ParamValue::Int(i64::from(i)),
        format::ParamValue::Boolean(b) => ParamValue::Bool(b),
    }
}

/// (name, value) of every parameter of `file`, checked against the plant's
/// variables (`model`: its name, for messages).
pub fn check(file: &SsvFile, vars: &[ScalarVariable], model: &str) -> Result<Vec<(String, ParamValue)>, String> {
    check_as(file, vars, "plant", model)
}

/// [`check`] against the variables of the FMU of `role` ("plant" or
/// "controller", for messages).
pub fn check_as(
    file: &SsvFile,
    vars: &[ScalarVariable],
    role: &str,
    model: &str,
) -> Result<Vec<(String, ParamValue)>, String> {
    let values = format::check(&file.path, &file.parameters, &variables(vars), role, model)?;
    Ok(values.into_iter().map(|(n, v)| (n, start_value(v))).collect())
}

/// The preset folders searched for a name: the packaging run's output, then
/// the copies the harness ships.
pub fn preset_dirs() -> Vec<PathBuf> {
    vec![crate::default_path(DIST_PRESETS), crate::repo_root().join(HARNESS_PRESETS)]
}

/// The file `file_or_name` names: an existing path, else `<name>.ssv` in
/// [`preset_dirs`].
pub fn resolve(file_or_name: &str) -> Result<PathBuf, String> {
    resolve_for("--plant-params", file_or_name)
}

/// [`resolve`] for the command-line option `option` (named in messages).
pub fn resolve_for(option: &str, file_or_name: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(file_or_name);
    if p.is_file() {
        return Ok(p);
    }
    if p.exists() {
        return Err(format!("{option} {}: not a file", eval::pyfmt::str_repr(file_or_name)));
    }
    let plain = !file_or_name.is_empty() && !file_or_name.contains(['/', '\\']) && !file_or_name.ends_with(".ssv");
    let mut known: Vec<String> = Vec::new();
    for dir in preset_dirs() {
        if plain {
            let f = dir.join(format!("{file_or_name}.ssv"));
            if f.is_file() {
                return Ok(f);
            }
        }
        for e in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            if let Some(stem) = e.file_name().to_str().and_then(|n| n.strip_suffix(".ssv")) {
                if !known.iter().any(|k| k == stem) {
                    known.push(stem.to_string());
                }
            }
        }
    }
    known.sort();
    Err(format!(
        "{option} {}: no such file, and not the name of a shipped preset ({})",
        eval::pyfmt::str_repr(file_or_name),
        if known.is_empty() {
            "none found; run `cargo run --release -p packaging`".to_string()
        } else {
            known.join(", ")
        }
    ))
}

/// The variables of the modelDescription.xml (FMI 2.0 or 3.0) inside a
/// `.fmu` (the reader `host` loads FMUs with), without loading its
/// binary.
pub fn fmu_variables(fmu: &Path) -> Result<Vec<ScalarVariable>, String> {
    host::model_description::variables(&fmu_model_description(fmu)?)
        .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))
}

/// The FMI version of a `.fmu` (its modelDescription's `fmiVersion`).
pub fn fmu_version(fmu: &Path) -> Result<host::FmiVersion, String> {
    host::FmiVersion::of(&fmu_model_description(fmu)?)
        .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))
}

/// The text of the modelDescription.xml inside a `.fmu`, without loading its binary.
pub fn fmu_model_description(fmu: &Path) -> Result<String, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("FMU not found: {} ({e})", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: not an FMU archive: {e}", fmu.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: no modelDescription.xml: {e}", fmu.display()))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("{}: cannot read modelDescription.xml: {e}", fmu.display()))?;
    Ok(xml)
}

/// Resolve, read and check a parameter file for the plant FMU at `plant`.
pub fn load(file_or_name: &str, plant: &Path) -> Result<Preset, String> {
    load_for("plant", "--plant-params", file_or_name, plant)
}

/// Resolve, read and check a controller parameter file (a profile such as
/// `DhtCoordinatedController-paper`) for the controller FMU at `controller`.
pub fn load_controller(file_or_name: &str, controller: &Path) -> Result<Preset, String> {
    load_for("controller", "--controller-params", file_or_name, controller)
}

fn load_for(role: &str, option: &str, file_or_name: &str, fmu: &Path) -> Result<Preset, String> {
    let path = resolve_for(option, file_or_name)?;
    let file = read_ssv(&path)?;
    let vars = fmu_variables(fmu)?;
    let model = fmu.file_stem().and_then(|s| s.to_str()).unwrap_or(role);
    let values = check_as(&file, &vars, role, model)?;
    let abs = std::path::absolute(&path).unwrap_or(path);
    Ok(Preset {
        file: abs.display().to_string(),
        name: file.name,
        sha256: file.sha256,
        values,
        given: file_or_name.to_string(),
    })
}

/// The start values of a run: the preset's, each replaced by an override of
/// the same name, then the other overrides (explicit values win).
pub fn merge(preset: &[(String, ParamValue)], overrides: &[(String, ParamValue)]) -> Vec<(String, ParamValue)> {
    let mut out: Vec<(String, ParamValue)> =
        preset.iter().filter(|(n, _)| !overrides.iter().any(|(o, _)| o == n)).cloned().collect();
    out.extend(overrides.iter().cloned());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(name: &str, t: BaseType, min: Option<&str>, max: Option<&str>) -> ScalarVariable {
        ScalarVariable {
            name: name.into(),
            vr: 0,
            causality: "parameter".into(),
            variability: "fixed".into(),
            base_type: t,
            start: None,
            unit: None,
            min: min.map(str::to_string),
            max: max.map(str::to_string),
        }
    }

    /// The importer's variables reach the checker with their types and
    /// bounds, and the values come back as start values.
    #[test]
    fn checks_against_the_importers_variables() {
        let vars = [
            var("m", BaseType::Real, Some("0.0"), None),
            var("gear", BaseType::Integer, Some("0"), Some("2")),
            var("mode", BaseType::Enumeration, None, None),
            var("fault", BaseType::Boolean, None, None),
        ];
        let text = |body: &str| {
            format!(
                "<ssv:ParameterSet xmlns:ssv=\"{SSV_NS}\" version=\"1.0\" \
                name=\"t\"><ssv:Parameters>{body}</ssv:Parameters></ssv:ParameterSet>"
            )
        };
        let p =
            |n: &str, t: &str, v: &str| format!("<ssv:Parameter name=\"{n}\"><ssv:{t} value=\"{v}\"/></ssv:Parameter>");
        let body =
            [p("m", "Real", "1500"), p("gear", "Integer", "2"), p("mode", "Integer", "3"), p("fault", "Boolean", "0")]
                .concat();
        let f = eval::ssv::parse_ssv(Path::new("t.ssv"), text(&body).as_bytes()).unwrap();
        assert_eq!(
            check(&f, &vars, "P").unwrap(),
            [
                ("m".to_string(), ParamValue::Real(1500.0)),
                ("gear".to_string(), ParamValue::Int(2)),
                ("mode".to_string(), ParamValue::Int(3)),
                ("fault".to_string(), ParamValue::Bool(false)),
            ]
        );
        let f = eval::ssv::parse_ssv(Path::new("t.ssv"), text(&p("gear", "Integer", "3")).as_bytes()).unwrap();
        assert_eq!(
            check(&f, &vars, "P").unwrap_err(),
            "t.ssv: parameter 'gear': value 3 is above the variable's max 2"
        );
        let f = eval::ssv::parse_ssv(Path::new("t.ssv"), text(&p("x", "Real", "1")).as_bytes()).unwrap();
        assert_eq!(check(&f, &vars, "P").unwrap_err(), "t.ssv: 'x' is not a variable of the plant P");
    }

    #[test]
    fn merge_lets_overrides_win() {
        let p = |n: &str, x: f64| (n.to_string(), ParamValue::Real(x));
        let m = merge(&[p("a", 1.0), p("b", 2.0), p("c", 3.0)], &[p("b", 20.0), p("d", 4.0)]);
        assert_eq!(m, [p("a", 1.0), p("c", 3.0), p("b", 20.0), p("d", 4.0)]);
    }
}
