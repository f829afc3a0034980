//! Plant parameter files: SSP 1.0 parameter-value files (SSV), the format
//! of the presets the packaging tool writes (`dist/presets/ideal.ssv`,
//! `realistic.ssv`), applied as start values of the plant before
//! initialization (`dht-master run --plant-params FILE_OR_NAME`).
//!
//! The checks are those of the Python harness (`dht_harness.ssv`), with the
//! same messages: the root is `ssv:ParameterSet` (namespace [`SSV_NS`])
//! with `version` 1.x and one `ssv:Parameters`; no name twice; every name a
//! parameter of the plant's modelDescription.xml (causality `parameter`,
//! not constant); the value element the variable's type (`ssv:Real` for a
//! Real, a finite xs:double; `ssv:Integer` for an Integer or Enumeration, an
//! xs:int; `ssv:Boolean` for a Boolean: `true`, `false`, `1`, `0`); the
//! value inside the variable's `min`/`max`. The file's SHA-256 is recorded
//! with the run.

use crate::cosim::ParamValue;
use crate::sha256::sha256_hex;
use dht_host::{BaseType, ScalarVariable};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Namespace of SSV files.
pub const SSV_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// Where the packaging tool writes the presets (relative to the checkout).
pub const DIST_PRESETS: &str = "dist/presets";
/// The copies the Python harness ships (relative to the checkout).
pub const HARNESS_PRESETS: &str = "python-harness/src/dht_harness/presets";

const VALUE_TYPES: [&str; 6] = ["Real", "Integer", "Boolean", "String", "Enumeration", "Binary"];

/// One `ssv:Parameter` as written.
#[derive(Debug, Clone, PartialEq)]
pub struct SsvParameter {
    pub name: String,
    /// The value element: Real, Integer, Boolean, String, Enumeration or Binary.
    pub kind: &'static str,
    /// The value attribute as written.
    pub text: String,
    pub unit: Option<String>,
}

/// An SSV file as read (not yet checked against a plant).
#[derive(Debug, Clone, PartialEq)]
pub struct SsvFile {
    pub path: PathBuf,
    /// The ParameterSet's name attribute.
    pub name: String,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
    pub parameters: Vec<SsvParameter>,
}

/// A parameter file checked against the plant: the start values to set.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Preset {
    /// Absolute path of the file.
    pub file: String,
    pub name: String,
    pub sha256: String,
    /// (name, value) in file order.
    #[serde(serialize_with = "ordered")]
    pub values: Vec<(String, ParamValue)>,
}

fn ordered<S: serde::Serializer>(v: &[(String, ParamValue)], s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&crate::report::Ordered(v), s)
}

fn bad(path: &Path, msg: impl std::fmt::Display) -> String {
    format!("{}: {msg}", path.display())
}

/// Read an SSV file.
pub fn read_ssv(path: &Path) -> Result<SsvFile, String> {
    let raw = std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {e}")))?;
    let sha256 = sha256_hex(&raw);
    let text = std::str::from_utf8(&raw).map_err(|e| bad(path, format!("not well-formed XML: not UTF-8 ({e})")))?;
    let doc = roxmltree::Document::parse(text).map_err(|e| bad(path, format!("not well-formed XML: {e}")))?;
    let root = doc.root_element();
    if root.tag_name().namespace() != Some(SSV_NS) || root.tag_name().name() != "ParameterSet" {
        return Err(bad(path, format!("the root element is {}, not an SSP 1.0 ssv:ParameterSet (namespace {SSV_NS})", pretty(root))));
    }
    let version = root.attribute("version").unwrap_or("").trim();
    if !is_version_1(version) {
        return Err(bad(path, format!("ssv:ParameterSet version {:?}; this reader takes SSP 1.x", root.attribute("version").unwrap_or(""))));
    }
    let name = root.attribute("name").ok_or_else(|| bad(path, "ssv:ParameterSet has no name attribute"))?.to_string();
    let is_ssv = |n: &roxmltree::Node, local: &str| n.is_element() && n.tag_name().namespace() == Some(SSV_NS) && n.tag_name().name() == local;
    let blocks: Vec<_> = root.children().filter(|n| is_ssv(n, "Parameters")).collect();
    if blocks.len() != 1 {
        return Err(bad(path, format!("ssv:ParameterSet needs exactly one ssv:Parameters element, has {}", blocks.len())));
    }
    let mut parameters: Vec<SsvParameter> = Vec::new();
    for (i, el) in blocks[0].children().filter(|n| n.is_element()).enumerate() {
        if !is_ssv(&el, "Parameter") {
            return Err(bad(path, format!("unexpected element {} in ssv:Parameters", pretty(el))));
        }
        let pname = el.attribute("name").filter(|n| !n.is_empty()).ok_or_else(|| bad(path, format!("ssv:Parameter number {} has no name", i + 1)))?;
        if parameters.iter().any(|p| p.name == pname) {
            return Err(bad(path, format!("parameter {pname:?} is listed twice")));
        }
        let values: Vec<_> = el.children().filter(|n| n.is_element() && !is_ssv(n, "Annotations")).collect();
        let kind = match values.as_slice() {
            [v] if v.tag_name().namespace() == Some(SSV_NS) => VALUE_TYPES.iter().copied().find(|t| *t == v.tag_name().name()),
            _ => None,
        };
        let Some(kind) = kind else {
            let got: Vec<String> = values.iter().map(|v| pretty(*v)).collect();
            return Err(bad(
                path,
                format!(
                    "parameter {pname:?}: expected one value element (ssv:Real, ssv:Integer, ssv:Boolean, ...), found {}",
                    if got.is_empty() { "nothing".to_string() } else { got.join(", ") }
                ),
            ));
        };
        let v = values[0];
        let text = v.attribute("value").ok_or_else(|| bad(path, format!("parameter {pname:?}: ssv:{kind} has no value attribute")))?;
        parameters.push(SsvParameter { name: pname.to_string(), kind, text: text.to_string(), unit: v.attribute("unit").map(str::to_string) });
    }
    Ok(SsvFile { path: path.to_path_buf(), name, sha256, parameters })
}

fn pretty(n: roxmltree::Node) -> String {
    match n.tag_name().namespace() {
        Some(SSV_NS) => format!("ssv:{}", n.tag_name().name()),
        Some(ns) => format!("{{{ns}}}{}", n.tag_name().name()),
        None => n.tag_name().name().to_string(),
    }
}

/// `1[.][0-9]+(-.*)?`, the schema's pattern.
fn is_version_1(v: &str) -> bool {
    let Some(rest) = v.strip_prefix("1.") else { return false };
    let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
    digits > 0 && (rest.len() == digits || rest.as_bytes()[digits] == b'-')
}

/// xs:double without INF/NaN: `[+-]?(d+(.d*)?|.d+)([eE][+-]?d+)?`.
fn is_decimal_double(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let int = b[i..].iter().take_while(|c| c.is_ascii_digit()).count();
    i += int;
    let mut frac = 0;
    if b.get(i) == Some(&b'.') {
        i += 1;
        frac = b[i..].iter().take_while(|c| c.is_ascii_digit()).count();
        i += frac;
    }
    if int == 0 && frac == 0 {
        return false;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        i += usize::from(matches!(b.get(i), Some(b'+' | b'-')));
        let exp = b[i..].iter().take_while(|c| c.is_ascii_digit()).count();
        if exp == 0 {
            return false;
        }
        i += exp;
    }
    i == b.len()
}

fn is_integer(s: &str) -> bool {
    let d = s.strip_prefix(['+', '-']).unwrap_or(s);
    !d.is_empty() && d.bytes().all(|c| c.is_ascii_digit())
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

fn convert(path: &Path, p: &SsvParameter, v: &ScalarVariable) -> Result<ParamValue, String> {
    let declared = type_name(v.base_type);
    let typ = if v.base_type == BaseType::Enumeration { "Integer" } else { declared };
    let where_ = format!("parameter {:?}", p.name);
    if p.kind != typ {
        return Err(bad(
            path,
            format!("{where_}: the plant declares it {declared}, the file gives ssv:{} (value {:?}); write it as ssv:{typ}", p.kind, p.text),
        ));
    }
    let text = p.text.trim_matches([' ', '\t', '\n', '\r']);
    let value = match typ {
        "Real" => {
            if matches!(text, "INF" | "+INF" | "-INF" | "NaN") {
                return Err(bad(path, format!("{where_}: value {:?} is not finite", p.text)));
            }
            if !is_decimal_double(text) {
                return Err(bad(path, format!("{where_}: value {:?} is not a number (xs:double)", p.text)));
            }
            let x: f64 = text.parse().map_err(|_| bad(path, format!("{where_}: value {:?} is not a number", p.text)))?;
            if !x.is_finite() {
                return Err(bad(path, format!("{where_}: value {:?} is not finite (outside the range of a double)", p.text)));
            }
            ParamValue::Real(x)
        }
        "Integer" => {
            if !is_integer(text) {
                return Err(bad(path, format!("{where_}: value {:?} is not an integer", p.text)));
            }
            match text.parse::<i32>() {
                Ok(i) => ParamValue::Int(i64::from(i)),
                Err(_) => return Err(bad(path, format!("{where_}: value {:?} does not fit a 32-bit Integer", p.text))),
            }
        }
        "Boolean" => {
            return match text {
                "true" | "1" => Ok(ParamValue::Bool(true)),
                "false" | "0" => Ok(ParamValue::Bool(false)),
                _ => Err(bad(path, format!("{where_}: value {:?} is not a Boolean (true, false, 1 or 0)", p.text))),
            }
        }
        _ => return Err(bad(path, format!("{where_}: the plant's variable has type {declared}, which presets cannot set"))),
    };
    let x = match value {
        ParamValue::Real(x) => x,
        ParamValue::Int(i) => i as f64,
        ParamValue::Bool(_) => unreachable!("returned above"),
    };
    let bound = |b: &Option<String>| b.as_deref().and_then(|s| s.trim().parse::<f64>().ok());
    if let (Some(lo), Some(text)) = (bound(&v.min), v.min.as_deref()) {
        if x < lo {
            return Err(bad(path, format!("{where_}: value {} is below the variable's min {text}", p.text)));
        }
    }
    if let (Some(hi), Some(text)) = (bound(&v.max), v.max.as_deref()) {
        if x > hi {
            return Err(bad(path, format!("{where_}: value {} is above the variable's max {text}", p.text)));
        }
    }
    Ok(value)
}

/// (name, value) of every parameter of `file`, checked against the plant's
/// variables (`model`: its name, for messages).
pub fn check(file: &SsvFile, variables: &[ScalarVariable], model: &str) -> Result<Vec<(String, ParamValue)>, String> {
    let path = &file.path;
    let mut out = Vec::with_capacity(file.parameters.len());
    for p in &file.parameters {
        let v = variables.iter().find(|v| v.name == p.name).ok_or_else(|| bad(path, format!("{:?} is not a variable of the plant {model}", p.name)))?;
        if v.causality != "parameter" || v.variability == "constant" {
            return Err(bad(path, format!("{:?} is not a parameter of the plant {model} (causality {}, variability {})", p.name, v.causality, v.variability)));
        }
        out.push((p.name.clone(), convert(path, p, v)?));
    }
    Ok(out)
}

/// The preset folders searched for a name: the packaging run's output, then
/// the copies the harness ships.
pub fn preset_dirs() -> Vec<PathBuf> {
    vec![crate::default_path(DIST_PRESETS), crate::repo_root().join(HARNESS_PRESETS)]
}

/// The file `file_or_name` names: an existing path, else `<name>.ssv` in
/// [`preset_dirs`].
pub fn resolve(file_or_name: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(file_or_name);
    if p.is_file() {
        return Ok(p);
    }
    if p.exists() {
        return Err(format!("--plant-params {file_or_name:?}: not a file"));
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
        "--plant-params {file_or_name:?}: no such file, and not the name of a shipped preset ({})",
        if known.is_empty() { "none found; run `cargo run --release -p packaging`".to_string() } else { known.join(", ") }
    ))
}

/// The ScalarVariables of the modelDescription.xml inside a `.fmu` (the
/// reader `dht_host` loads FMUs with), without loading its binary.
pub fn fmu_variables(fmu: &Path) -> Result<Vec<ScalarVariable>, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("FMU not found: {} ({e})", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: not an FMU archive: {e}", fmu.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: no modelDescription.xml: {e}", fmu.display()))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("{}: cannot read modelDescription.xml: {e}", fmu.display()))?;
    dht_host::model_description::scalar_variables(&xml).map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))
}

/// Resolve, read and check a parameter file for the plant FMU at `plant`.
pub fn load(file_or_name: &str, plant: &Path) -> Result<Preset, String> {
    let path = resolve(file_or_name)?;
    let file = read_ssv(&path)?;
    let vars = fmu_variables(plant)?;
    let model = plant.file_stem().and_then(|s| s.to_str()).unwrap_or("plant");
    let values = check(&file, &vars, model)?;
    let abs = std::path::absolute(&path).unwrap_or(path);
    Ok(Preset { file: abs.display().to_string(), name: file.name, sha256: file.sha256, values })
}

/// The start values of a run: the preset's, each replaced by an override of
/// the same name, then the other overrides (explicit values win).
pub fn merge(preset: &[(String, ParamValue)], overrides: &[(String, ParamValue)]) -> Vec<(String, ParamValue)> {
    let mut out: Vec<(String, ParamValue)> = preset.iter().filter(|(n, _)| !overrides.iter().any(|(o, _)| o == n)).cloned().collect();
    out.extend(overrides.iter().cloned());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lexical_forms() {
        for ok in ["0", "1.", ".5", "-0.0", "+1e-7", "1889.0", "5e-324", "1E+300", "007"] {
            assert!(is_decimal_double(ok), "{ok}");
        }
        for bad in ["", ".", "e5", "1e", "1,5", "1_000", "0x10", "inf", "NaN", "1.0.0", "--1", "1e+"] {
            assert!(!is_decimal_double(bad), "{bad}");
        }
        assert!(is_integer("-12") && is_integer("+0") && !is_integer("1.5") && !is_integer("") && !is_integer("-"));
        assert!(is_version_1("1.0") && is_version_1("1.12-beta") && !is_version_1("1") && !is_version_1("2.0"));
        assert!(!is_version_1("1.x") && !is_version_1("1.0x"));
    }

    fn var(name: &str, causality: &str, t: BaseType, min: Option<&str>, max: Option<&str>) -> ScalarVariable {
        ScalarVariable {
            name: name.into(),
            vr: 0,
            causality: causality.into(),
            variability: if causality == "parameter" { "fixed" } else { "continuous" }.into(),
            base_type: t,
            start: None,
            unit: None,
            min: min.map(str::to_string),
            max: max.map(str::to_string),
        }
    }

    fn plant() -> Vec<ScalarVariable> {
        vec![
            var("m", "parameter", BaseType::Real, Some("0.0"), None),
            var("tau", "parameter", BaseType::Real, Some("0.0"), Some("1.0")),
            var("gear", "parameter", BaseType::Integer, Some("0"), Some("2")),
            var("mode", "parameter", BaseType::Enumeration, None, None),
            var("fault", "parameter", BaseType::Boolean, None, None),
            var("label", "parameter", BaseType::String, None, None),
            var("v_veh", "output", BaseType::Real, None, None),
        ]
    }

    const HEAD: &str = "<?xml version=\"1.0\"?>\n<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"t\">\n<ssv:Parameters>\n";
    const TAIL: &str = "</ssv:Parameters>\n</ssv:ParameterSet>\n";

    fn doc(params: &[(&str, &str, &str)]) -> String {
        let mut s = HEAD.to_string();
        for (n, t, v) in params {
            s.push_str(&format!("<ssv:Parameter name=\"{n}\"><ssv:{t} value=\"{v}\"/></ssv:Parameter>\n"));
        }
        s + TAIL
    }

    /// Write `text` to a fresh file, read and check it against [`plant`].
    fn load_text(text: &str) -> Result<(SsvFile, Vec<(String, ParamValue)>), String> {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        // one folder per call: tests run in parallel threads
        let dir = std::env::temp_dir().join(format!("dht-master-ssv-{}-{}", std::process::id(), N.fetch_add(1, Ordering::Relaxed)));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("f.ssv");
        std::fs::write(&path, text).unwrap();
        let f = read_ssv(&path);
        std::fs::remove_dir_all(&dir).unwrap();
        let f = f?;
        let v = check(&f, &plant(), "P")?;
        Ok((f, v))
    }

    #[test]
    fn good_file_gives_typed_values_in_file_order() {
        let text =
            doc(&[("tau", "Real", "0.025"), ("m", "Real", " 1.5E3 "), ("gear", "Integer", "+1"), ("mode", "Integer", "2"), ("fault", "Boolean", "true")])
                .replace("<ssv:Parameters>\n", "<ssv:Parameters>\n<!-- a comment -->\n");
        let (f, v) = load_text(&text).unwrap();
        assert_eq!(f.name, "t");
        assert_eq!(f.sha256, sha256_hex(text.as_bytes()));
        assert_eq!(
            v,
            [
                ("tau".to_string(), ParamValue::Real(0.025)),
                ("m".to_string(), ParamValue::Real(1500.0)),
                ("gear".to_string(), ParamValue::Int(1)),
                ("mode".to_string(), ParamValue::Int(2)),
                ("fault".to_string(), ParamValue::Bool(true)),
            ]
        );
        for x in [0.1, 1.0 / 3.0, 5e-324, f64::MAX, 2.0 * std::f64::consts::PI / 60.0] {
            let (_, v) = load_text(&doc(&[("m", "Real", &format!("{x:?}"))])).unwrap();
            assert_eq!(v[0].1, ParamValue::Real(x), "bit for bit");
        }
    }

    #[test]
    fn bad_values_are_refused_with_the_reason() {
        type Params<'a> = &'a [(&'a str, &'a str, &'a str)];
        let cases: &[(Params, &str)] = &[
            (&[("no_such", "Real", "1")], "\"no_such\" is not a variable of the plant P"),
            (&[("v_veh", "Real", "1")], "\"v_veh\" is not a parameter of the plant P (causality output"),
            (&[("fault", "Real", "1.0")], "the plant declares it Boolean, the file gives ssv:Real"),
            (&[("m", "Boolean", "true")], "the plant declares it Real, the file gives ssv:Boolean"),
            (&[("gear", "Real", "2.0")], "the plant declares it Integer, the file gives ssv:Real"),
            (&[("m", "Integer", "1500")], "the plant declares it Real, the file gives ssv:Integer"),
            (&[("mode", "Real", "1")], "the plant declares it Enumeration, the file gives ssv:Real (value \"1\"); write it as ssv:Integer"),
            (&[("label", "String", "x")], "has type String, which presets cannot set"),
            (&[("gear", "Integer", "1.5")], "value \"1.5\" is not an integer"),
            (&[("gear", "Integer", "4294967297")], "does not fit a 32-bit Integer"),
            (&[("fault", "Boolean", "yes")], "value \"yes\" is not a Boolean"),
            (&[("m", "Real", "INF")], "value \"INF\" is not finite"),
            (&[("m", "Real", "NaN")], "value \"NaN\" is not finite"),
            (&[("m", "Real", "1e999")], "is not finite (outside the range of a double)"),
            (&[("m", "Real", "inf")], "value \"inf\" is not a number"),
            (&[("m", "Real", "1,5")], "is not a number"),
            (&[("m", "Real", "-1.0")], "value -1.0 is below the variable's min 0.0"),
            (&[("tau", "Real", "1.5")], "value 1.5 is above the variable's max 1.0"),
            (&[("gear", "Integer", "-1")], "below the variable's min 0"),
            (&[("gear", "Integer", "3")], "above the variable's max 2"),
            (&[("m", "Real", "1"), ("m", "Real", "2")], "parameter \"m\" is listed twice"),
        ];
        for (params, msg) in cases {
            let e = load_text(&doc(params)).unwrap_err();
            assert!(e.contains(msg) && e.contains(".ssv: "), "{params:?}: {e}");
        }
    }

    #[test]
    fn broken_files_are_refused() {
        let p = |body: &str| format!("{HEAD}{body}{TAIL}");
        let cases = [
            (String::new(), "not well-formed XML"),
            (p("<ssv:Parameter name=\"m\"><ssv:Real value=\"1\"/>\n"), "not well-formed XML"),
            (
                "<ParameterSet version=\"1.0\" name=\"x\"><Parameters/></ParameterSet>".to_string(),
                "the root element is ParameterSet, not an SSP 1.0 ssv:ParameterSet",
            ),
            (HEAD.replace("version=\"1.0\"", "version=\"2.0\"") + TAIL, "version \"2.0\""),
            (HEAD.replace(" name=\"t\"", "") + TAIL, "has no name attribute"),
            (HEAD.replace("<ssv:Parameters>\n", "") + "</ssv:ParameterSet>", "exactly one ssv:Parameters element, has 0"),
            (p("<ssv:Parameter><ssv:Real value=\"1\"/></ssv:Parameter>"), "ssv:Parameter number 1 has no name"),
            (p("<ssv:Parameter name=\"m\"/>"), "expected one value element (ssv:Real, ssv:Integer, ssv:Boolean, ...), found nothing"),
            (p("<ssv:Parameter name=\"m\"><ssv:Real/></ssv:Parameter>"), "ssv:Real has no value attribute"),
            (p("<ssv:Parameter name=\"m\"><Real value=\"1\"/></ssv:Parameter>"), "found Real"),
            (p("<ssv:Thing name=\"m\"/>"), "unexpected element ssv:Thing in ssv:Parameters"),
        ];
        for (text, msg) in cases {
            let e = load_text(&text).unwrap_err();
            assert!(e.contains(msg), "{text}: {e}");
        }
        let e = read_ssv(Path::new("/nonexistent/x.ssv")).unwrap_err();
        assert!(e.contains("cannot read"), "{e}");
    }

    #[test]
    fn merge_lets_overrides_win() {
        let p = |n: &str, x: f64| (n.to_string(), ParamValue::Real(x));
        let m = merge(&[p("a", 1.0), p("b", 2.0), p("c", 3.0)], &[p("b", 20.0), p("d", 4.0)]);
        assert_eq!(m, [p("a", 1.0), p("c", 3.0), p("b", 20.0), p("d", 4.0)]);
    }
}
