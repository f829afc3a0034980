//! SSP 1.0 parameter-value files (SSV, `SystemStructureParameterValues`):
//! read, checked against a model's variables, and written. The one owner
//! of the format for the native master (`--plant-params`), the packaging
//! tool (the presets and profiles it writes) and, through the `dht_eval`
//! Python module, the harness (`dht_harness.ssv`).
//!
//! [`read_ssv`] takes a file apart: the root is `ssv:ParameterSet`
//! (namespace [`SSV_NS`]) with `version` 1.x and a `name`, holding exactly
//! one `ssv:Parameters`; every child of it an `ssv:Parameter` with a name
//! not listed before and one value element (`ssv:Real`, `ssv:Integer`,
//! `ssv:Boolean`, ...) with a `value` attribute. The file's SHA-256 is
//! returned with it.
//!
//! [`check`] holds the parameters against the variables of a model,
//! described plainly ([`Variable`]: name, causality, variability, type,
//! min, max, unit, as a modelDescription.xml writes them), so this crate
//! knows nothing of FMUs or of an importer: every name a parameter
//! (causality `parameter`, not constant); the value element the variable's
//! type (`ssv:Real` for a Real, a finite xs:double; `ssv:Integer` for an
//! Integer or Enumeration, an xs:int; `ssv:Boolean` for a Boolean: `true`,
//! `false`, `1`, `0`); the value inside the variable's `min`/`max`.
//!
//! [`document`] writes a file: Reals in Rust's shortest round-trip form
//! (a reader that parses the text as an IEEE double gets the value bit for
//! bit), every unit a Real names declared in `ssv:Units` with its SI
//! base-unit exponents (the definitions of [`fmi_layer::xml::UNITS`], as in
//! modelDescription.xml). [`checked_values`] first holds values meant for
//! a model against its variables, as [`check`] reads them back.
//!
//! Every refusal names the file and, where there is one, the parameter;
//! names and texts are quoted as Python's `repr` quotes them
//! ([`crate::pyfmt::str_repr`]), so the harness and the master print the
//! same message.

use crate::pyfmt::{str_repr, strip};
pub use fmi_layer::presets::ParamValue;
use fmi_layer::xml::{base_unit_element, escape, unit_def, UNITS};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Namespace of SSV files.
pub const SSV_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// Namespace of the SSP common elements (units).
pub const SSC_NS: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";

/// The value elements of an `ssv:Parameter`.
pub const VALUE_TYPES: [&str; 6] = ["Real", "Integer", "Boolean", "String", "Enumeration", "Binary"];

/// One `ssv:Parameter` as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    /// The value element: one of [`VALUE_TYPES`].
    pub kind: &'static str,
    /// The value attribute as written.
    pub text: String,
    pub unit: Option<String>,
}

/// An SSV file as read (not yet checked against a model).
#[derive(Debug, Clone, PartialEq)]
pub struct SsvFile {
    pub path: PathBuf,
    /// The ParameterSet's name attribute.
    pub name: String,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
    /// In file order.
    pub parameters: Vec<Parameter>,
}

/// A variable of the model a file is checked against, as its
/// modelDescription.xml declares it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Variable {
    pub name: String,
    pub causality: String,
    pub variability: String,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub type_name: String,
    /// The bounds as written (the declared type's when the variable has
    /// none of its own).
    pub min: Option<String>,
    pub max: Option<String>,
    /// The unit (the declared type's when the variable has none).
    pub unit: Option<String>,
}

fn bad(path: &Path, msg: impl std::fmt::Display) -> String {
    format!("{}: {msg}", path.display())
}

/// An I/O error's description without Rust's ` (os error N)` (the text of
/// Python's `strerror`).
fn io_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.rfind(" (os error ") {
        Some(i) if s.ends_with(')') => s[..i].to_string(),
        _ => s,
    }
}

/// Read the SSV file at `path`.
pub fn read_ssv(path: &Path) -> Result<SsvFile, String> {
    let raw = std::fs::read(path).map_err(|e| bad(path, format!("cannot read: {}", io_reason(&e))))?;
    parse_ssv(path, &raw)
}

/// Take apart the bytes of an SSV file (`path` names it in messages).
pub fn parse_ssv(path: &Path, raw: &[u8]) -> Result<SsvFile, String> {
    let sha256 = crate::sha256::sha256_hex(raw);
    let text = std::str::from_utf8(raw).map_err(|e| bad(path, format!("not well-formed XML: not UTF-8 ({e})")))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let doc = roxmltree::Document::parse(text).map_err(|e| bad(path, format!("not well-formed XML: {e}")))?;
    let root = doc.root_element();
    if root.tag_name().namespace() != Some(SSV_NS) || root.tag_name().name() != "ParameterSet" {
        return Err(bad(
            path,
            format!("the root element is {}, not an SSP 1.0 ssv:ParameterSet (namespace {SSV_NS})", pretty(root)),
        ));
    }
    let version = root
        .attribute("version")
        .ok_or_else(|| bad(path, "ssv:ParameterSet has no version attribute; this reader takes SSP 1.x"))?;
    if !is_version_1(strip(version)) {
        return Err(bad(path, format!("ssv:ParameterSet version {}; this reader takes SSP 1.x", str_repr(version))));
    }
    let name = root.attribute("name").ok_or_else(|| bad(path, "ssv:ParameterSet has no name attribute"))?.to_string();
    let is_ssv = |n: &roxmltree::Node, local: &str| {
        n.is_element() && n.tag_name().namespace() == Some(SSV_NS) && n.tag_name().name() == local
    };
    let blocks: Vec<_> = root.children().filter(|n| is_ssv(n, "Parameters")).collect();
    if blocks.len() != 1 {
        return Err(bad(
            path,
            format!("ssv:ParameterSet needs exactly one ssv:Parameters element, has {}", blocks.len()),
        ));
    }
    let mut parameters: Vec<Parameter> = Vec::new();
    for (i, el) in blocks[0].children().filter(|n| n.is_element()).enumerate() {
        if !is_ssv(&el, "Parameter") {
            return Err(bad(path, format!("unexpected element {} in ssv:Parameters", pretty(el))));
        }
        let pname = el
            .attribute("name")
            .filter(|n| !n.is_empty())
            .ok_or_else(|| bad(path, format!("ssv:Parameter number {} has no name", i + 1)))?;
        if parameters.iter().any(|p| p.name == pname) {
            return Err(bad(path, format!("parameter {} is listed twice", str_repr(pname))));
        }
        let values: Vec<_> = el.children().filter(|n| n.is_element() && !is_ssv(n, "Annotations")).collect();
        let kind = match values.as_slice() {
            [v] if v.tag_name().namespace() == Some(SSV_NS) => {
                VALUE_TYPES.iter().copied().find(|t| *t == v.tag_name().name())
            }
            _ => None,
        };
        let Some(kind) = kind else {
            let got: Vec<String> = values.iter().map(|v| pretty(*v)).collect();
            return Err(bad(
                path,
                format!(
                    "parameter {}: expected one value element (ssv:Real, ssv:Integer, ssv:Boolean, ...), found {}",
                    str_repr(pname),
                    if got.is_empty() { "nothing".to_string() } else { got.join(", ") }
                ),
            ));
        };
        let v = values[0];
        let text = v
            .attribute("value")
            .ok_or_else(|| bad(path, format!("parameter {}: ssv:{kind} has no value attribute", str_repr(pname))))?;
        parameters.push(Parameter {
            name: pname.to_string(),
            kind,
            text: text.to_string(),
            unit: v.attribute("unit").map(str::to_string),
        });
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

/// The value element a variable of type `type_name` takes (an Enumeration
/// is written as an Integer).
fn element_of(type_name: &str) -> &str {
    if type_name == "Enumeration" {
        "Integer"
    } else {
        type_name
    }
}

/// The variable `name` of the model, which must be a parameter (causality
/// `parameter`, not constant); `role` (plant, controller) and `model` (its
/// name) name the model in the message.
pub fn parameter<'a>(
    path: &Path,
    name: &str,
    variables: &'a [Variable],
    role: &str,
    model: &str,
) -> Result<&'a Variable, String> {
    let v = variables
        .iter()
        .find(|v| v.name == name)
        .ok_or_else(|| bad(path, format!("{} is not a variable of the {role} {model}", str_repr(name))))?;
    if v.causality != "parameter" || v.variability == "constant" {
        return Err(bad(
            path,
            format!(
                "{} is not a parameter of the {role} {model} (causality {}, variability {})",
                str_repr(name),
                v.causality,
                v.variability
            ),
        ));
    }
    Ok(v)
}

/// Refuse `value` (written `text`) outside the variable's `min`/`max`;
/// `where_` begins the message (`<file>: parameter 'm'`).
pub fn check_bounds(where_: &str, text: &str, value: f64, v: &Variable) -> Result<(), String> {
    fn bound(b: &Option<String>) -> Option<(f64, &str)> {
        b.as_deref().and_then(|s| s.trim().parse::<f64>().ok().map(|x| (x, s)))
    }
    if let Some((lo, lo_text)) = bound(&v.min) {
        if value < lo {
            return Err(format!("{where_}: value {text} is below the variable's min {lo_text}"));
        }
    }
    if let Some((hi, hi_text)) = bound(&v.max) {
        if value > hi {
            return Err(format!("{where_}: value {text} is above the variable's max {hi_text}"));
        }
    }
    Ok(())
}

/// The value of `p` for the variable `v`, after the type and bound checks.
fn convert(path: &Path, p: &Parameter, v: &Variable, role: &str) -> Result<ParamValue, String> {
    let declared = v.type_name.as_str();
    let typ = element_of(declared);
    let where_ = bad(path, format!("parameter {}", str_repr(&p.name)));
    if p.kind != typ {
        return Err(format!(
            "{where_}: the {role} declares it {declared}, the file gives ssv:{} (value {}); write it as ssv:{typ}",
            p.kind,
            str_repr(&p.text)
        ));
    }
    let text = strip(&p.text);
    let (value, x) = match typ {
        "Real" => {
            if matches!(text, "INF" | "+INF" | "-INF" | "NaN") {
                return Err(format!("{where_}: value {} is not finite", str_repr(&p.text)));
            }
            if !is_decimal_double(text) {
                return Err(format!("{where_}: value {} is not a number (xs:double)", str_repr(&p.text)));
            }
            let x: f64 = text
                .parse()
                .map_err(|_| format!("{where_}: value {} is not a number (xs:double)", str_repr(&p.text)))?;
            if !x.is_finite() {
                return Err(format!(
                    "{where_}: value {} is not finite (outside the range of a double)",
                    str_repr(&p.text)
                ));
            }
            (ParamValue::Real(x), x)
        }
        "Integer" => {
            if !is_integer(text) {
                return Err(format!("{where_}: value {} is not an integer", str_repr(&p.text)));
            }
            let i: i32 = text
                .parse()
                .map_err(|_| format!("{where_}: value {} does not fit a 32-bit Integer", str_repr(&p.text)))?;
            (ParamValue::Integer(i), f64::from(i))
        }
        "Boolean" => {
            return match text {
                "true" | "1" => Ok(ParamValue::Boolean(true)),
                "false" | "0" => Ok(ParamValue::Boolean(false)),
                _ => Err(format!("{where_}: value {} is not a Boolean (true, false, 1 or 0)", str_repr(&p.text))),
            }
        }
        _ => return Err(format!("{where_}: the {role}'s variable has type {declared}, which presets cannot set")),
    };
    check_bounds(&where_, &p.text, x, v)?;
    Ok(value)
}

/// (name, value) of every parameter read from the file at `path`, in
/// file order, checked against the variables of the model (`role`: plant,
/// controller; `model`: its name, for messages).
pub fn check(
    path: &Path,
    parameters: &[Parameter],
    variables: &[Variable],
    role: &str,
    model: &str,
) -> Result<Vec<(String, ParamValue)>, String> {
    parameters
        .iter()
        .map(|p| Ok((p.name.clone(), convert(path, p, parameter(path, &p.name, variables, role, model)?, role)?)))
        .collect()
}

/// Text of a Real that parses back to exactly `x` (an xs:double lexical
/// form: "0.01", "1e-7", "1889.0", "-0.0"); non-finite values are refused.
pub fn format_real(x: f64) -> Result<String, String> {
    if !x.is_finite() {
        return Err(format!("non-finite value {x}"));
    }
    Ok(format!("{x:?}"))
}

fn value_text(v: ParamValue) -> Result<String, String> {
    Ok(match v {
        ParamValue::Real(x) => format_real(x)?,
        ParamValue::Integer(i) => i.to_string(),
        ParamValue::Boolean(b) => b.to_string(),
    })
}

/// Values meant for the model as [`document`] writes them: (name, value,
/// unit) each checked as [`check`] reads it back (a parameter of the model,
/// of its type, inside its min/max; a Real with the variable's unit). An
/// Integer is taken for a Real; a whole Real for an Integer.
pub fn checked_values(
    path: &Path,
    values: &[(String, ParamValue)],
    variables: &[Variable],
    role: &str,
    model: &str,
) -> Result<Vec<(String, ParamValue, String)>, String> {
    let mut out: Vec<(String, ParamValue, String)> = Vec::with_capacity(values.len());
    for (name, value) in values {
        let v = parameter(path, name, variables, role, model)?;
        let where_ = bad(path, format!("parameter {}", str_repr(name)));
        let given = value_text(*value).map_err(|e| format!("{where_}: {e}"))?;
        let typ = element_of(&v.type_name);
        let wrong = || format!("{where_}: the {role} declares it {}, the value given is {given}", v.type_name);
        let value = match (typ, *value) {
            ("Real", ParamValue::Real(_))
            | ("Integer", ParamValue::Integer(_))
            | ("Boolean", ParamValue::Boolean(_)) => *value,
            ("Real", ParamValue::Integer(i)) => ParamValue::Real(f64::from(i)),
            ("Integer", ParamValue::Real(x))
                if x.fract() == 0.0 && x >= f64::from(i32::MIN) && x <= f64::from(i32::MAX) =>
            {
                ParamValue::Integer(x as i32)
            }
            ("Real" | "Integer" | "Boolean", _) => return Err(wrong()),
            _ => {
                return Err(format!(
                    "{where_}: the {role}'s variable has type {}, which presets cannot set",
                    v.type_name
                ))
            }
        };
        let text = value_text(value)?;
        match value {
            ParamValue::Real(x) => check_bounds(&where_, &text, x, v)?,
            ParamValue::Integer(i) => check_bounds(&where_, &text, f64::from(i), v)?,
            ParamValue::Boolean(_) => {}
        }
        let unit = if typ == "Real" { v.unit.clone().unwrap_or_default() } else { String::new() };
        out.push((name.clone(), value, unit));
    }
    Ok(out)
}

/// The SSV document of a parameter set: `name`, `description` and
/// `generation_tool` (attributes left out when empty) and (name, value,
/// unit) in the order given (unit "" for none; Integers and Booleans carry
/// none). Refused: a name twice, a non-finite Real, a unit that
/// [`fmi_layer::xml::UNITS`] does not define.
pub fn document(
    name: &str,
    description: &str,
    generation_tool: &str,
    values: &[(&str, ParamValue, &str)],
) -> Result<String, String> {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = write!(
        x,
        "<ssv:ParameterSet xmlns:ssv=\"{SSV_NS}\" xmlns:ssc=\"{SSC_NS}\" version=\"1.0\" name=\"{}\"",
        escape(name)
    );
    for (attr, text) in [("description", description), ("generationTool", generation_tool)] {
        if !text.is_empty() {
            let _ = write!(x, " {attr}=\"{}\"", escape(text));
        }
    }
    x.push_str(">\n  <ssv:Parameters>\n");
    let mut units = Vec::new();
    for (i, (pname, value, unit)) in values.iter().enumerate() {
        if values[..i].iter().any(|(n, _, _)| n == pname) {
            return Err(format!("parameter {} is listed twice", str_repr(pname)));
        }
        let _ = writeln!(x, "    <ssv:Parameter name=\"{}\">", escape(pname));
        let text = value_text(*value).map_err(|e| format!("parameter {}: {e}", str_repr(pname)))?;
        match value {
            ParamValue::Real(_) if !unit.is_empty() => {
                if unit_def(unit).is_none() {
                    return Err(format!(
                        "parameter {}: unit {} is not in fmi_layer::xml::UNITS",
                        str_repr(pname),
                        str_repr(unit)
                    ));
                }
                units.push(*unit);
                let _ = writeln!(x, "      <ssv:Real value=\"{text}\" unit=\"{}\"/>", escape(unit));
            }
            ParamValue::Real(_) => {
                let _ = writeln!(x, "      <ssv:Real value=\"{text}\"/>");
            }
            ParamValue::Integer(_) => {
                let _ = writeln!(x, "      <ssv:Integer value=\"{text}\"/>");
            }
            ParamValue::Boolean(_) => {
                let _ = writeln!(x, "      <ssv:Boolean value=\"{text}\"/>");
            }
        }
        x.push_str("    </ssv:Parameter>\n");
    }
    x.push_str("  </ssv:Parameters>\n");
    // the units the Reals name, in the order of UNITS (as in modelDescription.xml)
    let used: Vec<_> = UNITS.iter().filter(|u| units.contains(&u.name)).collect();
    if !used.is_empty() {
        x.push_str("  <ssv:Units>\n");
        for u in used {
            let _ = writeln!(
                x,
                "    <ssc:Unit name=\"{}\">\n      {}\n    </ssc:Unit>",
                escape(u.name),
                base_unit_element("ssc:BaseUnit", u)
            );
        }
        x.push_str("  </ssv:Units>\n");
    }
    x.push_str("</ssv:ParameterSet>\n");
    Ok(x)
}

/// Write `text` to `path` through a temporary file next to it, renamed
/// over `path` once complete (the folder is created if needed).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let err = |e: std::io::Error| bad(path, format!("cannot write: {}", io_reason(&e)));
    let abs = std::path::absolute(path).map_err(err)?;
    let dir = abs.parent().unwrap_or(Path::new("/"));
    std::fs::create_dir_all(dir).map_err(err)?;
    let file = abs.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{file}.{}.partial", std::process::id()));
    std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, &abs)).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })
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

    fn var(name: &str, causality: &str, t: &str, min: Option<&str>, max: Option<&str>) -> Variable {
        Variable {
            name: name.into(),
            causality: causality.into(),
            variability: if causality == "parameter" { "fixed" } else { "continuous" }.into(),
            type_name: t.into(),
            min: min.map(str::to_string),
            max: max.map(str::to_string),
            unit: (t == "Real").then(|| "s".to_string()),
        }
    }

    fn plant() -> Vec<Variable> {
        vec![
            var("m", "parameter", "Real", Some("0.0"), None),
            var("tau", "parameter", "Real", Some("0.0"), Some("1.0")),
            var("gear", "parameter", "Integer", Some("0"), Some("2")),
            var("mode", "parameter", "Enumeration", None, None),
            var("fault", "parameter", "Boolean", None, None),
            var("label", "parameter", "String", None, None),
            var("v_veh", "output", "Real", None, None),
        ]
    }

    const HEAD: &str = "<?xml version=\"1.0\"?>\n<ssv:ParameterSet \
        xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" \
            name=\"t\">\n<ssv:Parameters>\n";
    const TAIL: &str = "</ssv:Parameters>\n</ssv:ParameterSet>\n";

    fn doc(params: &[(&str, &str, &str)]) -> String {
        let mut s = HEAD.to_string();
        for (n, t, v) in params {
            s.push_str(&format!("<ssv:Parameter name=\"{n}\"><ssv:{t} value=\"{v}\"/></ssv:Parameter>\n"));
        }
        s + TAIL
    }

    /// Take `text` apart as the file `f.ssv` and check it against [`plant`].
    fn load_text(text: &str) -> Result<(SsvFile, Vec<(String, ParamValue)>), String> {
        let f = parse_ssv(Path::new("f.ssv"), text.as_bytes())?;
        let v = check(&f.path, &f.parameters, &plant(), "plant", "P")?;
        Ok((f, v))
    }

    #[test]
    fn good_file_gives_typed_values_in_file_order() {
        let text = doc(&[
            ("tau", "Real", "0.025"),
            ("m", "Real", " 1.5E3 "),
            ("gear", "Integer", "+1"),
            ("mode", "Integer", "2"),
            ("fault", "Boolean", "true"),
        ])
        .replace("<ssv:Parameters>\n", "<ssv:Parameters>\n<!-- a comment -->\n");
        let (f, v) = load_text(&text).unwrap();
        assert_eq!(f.name, "t");
        assert_eq!(f.sha256, crate::sha256::sha256_hex(text.as_bytes()));
        assert_eq!(f.parameters[1], Parameter { name: "m".into(), kind: "Real", text: " 1.5E3 ".into(), unit: None });
        assert_eq!(
            v,
            [
                ("tau".to_string(), ParamValue::Real(0.025)),
                ("m".to_string(), ParamValue::Real(1500.0)),
                ("gear".to_string(), ParamValue::Integer(1)),
                ("mode".to_string(), ParamValue::Integer(2)),
                ("fault".to_string(), ParamValue::Boolean(true)),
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
            (&[("no_such", "Real", "1")], "f.ssv: 'no_such' is not a variable of the plant P"),
            (
                &[("v_veh", "Real", "1")],
                "'v_veh' is not a parameter of the plant P (causality output, variability \
                continuous)",
            ),
            (
                &[("fault", "Real", "1.0")],
                "parameter 'fault': the plant declares it Boolean, the file gives ssv:Real \
                (value '1.0'); write it as ssv:Boolean",
            ),
            (&[("m", "Boolean", "true")], "the plant declares it Real, the file gives ssv:Boolean"),
            (&[("gear", "Real", "2.0")], "the plant declares it Integer, the file gives ssv:Real"),
            (&[("m", "Integer", "1500")], "the plant declares it Real, the file gives ssv:Integer"),
            (
                &[("mode", "Real", "1")],
                "the plant declares it Enumeration, the file gives ssv:Real (value '1'); write \
                it as ssv:Integer",
            ),
            (&[("label", "String", "x")], "the plant's variable has type String, which presets cannot set"),
            (&[("gear", "Integer", "1.5")], "value '1.5' is not an integer"),
            (&[("gear", "Integer", "4294967297")], "value '4294967297' does not fit a 32-bit Integer"),
            (&[("fault", "Boolean", "yes")], "value 'yes' is not a Boolean (true, false, 1 or 0)"),
            (&[("m", "Real", "INF")], "value 'INF' is not finite"),
            (&[("m", "Real", "NaN")], "value 'NaN' is not finite"),
            (&[("m", "Real", "1e999")], "value '1e999' is not finite (outside the range of a double)"),
            (&[("m", "Real", "inf")], "value 'inf' is not a number (xs:double)"),
            (&[("m", "Real", "1,5")], "value '1,5' is not a number"),
            (&[("m", "Real", "1_000")], "value '1_000' is not a number"),
            (&[("m", "Real", "-1.0")], "parameter 'm': value -1.0 is below the variable's min 0.0"),
            (&[("tau", "Real", "1.5")], "value 1.5 is above the variable's max 1.0"),
            (&[("gear", "Integer", "-1")], "below the variable's min 0"),
            (&[("gear", "Integer", "3")], "above the variable's max 2"),
            (&[("m", "Real", "1"), ("m", "Real", "2")], "f.ssv: parameter 'm' is listed twice"),
        ];
        for (params, msg) in cases {
            let e = load_text(&doc(params)).unwrap_err();
            assert!(e.contains(msg) && e.starts_with("f.ssv: "), "{params:?}: {e}");
        }
        // the role names the model
        let f = parse_ssv(Path::new("f.ssv"), doc(&[("m", "Integer", "1")]).as_bytes()).unwrap();
        let e = check(&f.path, &f.parameters, &plant(), "controller", "C").unwrap_err();
        assert!(e.contains("the controller declares it Real"), "{e}");
    }

    #[test]
    fn broken_files_are_refused() {
        let p = |body: &str| format!("{HEAD}{body}{TAIL}");
        let cases = [
            (String::new(), "not well-formed XML"),
            (p("<ssv:Parameter name=\"m\"><ssv:Real value=\"1\"/>\n"), "not well-formed XML"),
            (
                "<ParameterSet version=\"1.0\" name=\"x\"><Parameters/></ParameterSet>".to_string(),
                "the root element is ParameterSet, not an SSP 1.0 ssv:ParameterSet (namespace \
                    http://ssp-standard.org/SSP1/SystemStructureParameterValues)",
            ),
            (
                HEAD.replace("version=\"1.0\"", "version=\"2.0\"") + TAIL,
                "ssv:ParameterSet version '2.0'; this reader \
                takes SSP 1.x",
            ),
            (HEAD.replace(" version=\"1.0\" name", " name") + TAIL, "ssv:ParameterSet has no version attribute"),
            (HEAD.replace(" name=\"t\"", "") + TAIL, "ssv:ParameterSet has no name attribute"),
            (
                HEAD.replace("<ssv:Parameters>\n", "") + "</ssv:ParameterSet>",
                "exactly one ssv:Parameters element, has \
                0",
            ),
            (p("<ssv:Parameter><ssv:Real value=\"1\"/></ssv:Parameter>"), "ssv:Parameter number 1 has no name"),
            (
                p("<ssv:Parameter name=\"m\"/>"),
                "parameter 'm': expected one value element (ssv:Real, ssv:Integer, \
                ssv:Boolean, ...), found nothing",
            ),
            (
                p("<ssv:Parameter name=\"m\"><ssv:Real/></ssv:Parameter>"),
                "parameter 'm': ssv:Real has no value \
                attribute",
            ),
            (p("<ssv:Parameter name=\"m\"><Real value=\"1\"/></ssv:Parameter>"), "found Real"),
            (
                p("<ssv:Parameter name=\"m\"><x:Real xmlns:x=\"urn:x\" value=\"1\"/></ssv:Parameter>"),
                "found \
                {urn:x}Real",
            ),
            (p("<ssv:Parameter name=\"m\"><ssv:String value=\"a\"/></ssv:Parameter>"), "the file gives ssv:String"),
            (p("<ssv:Thing name=\"m\"/>"), "unexpected element ssv:Thing in ssv:Parameters"),
        ];
        for (text, msg) in cases {
            let e = load_text(&text).unwrap_err();
            assert!(e.contains(msg) && e.starts_with("f.ssv: "), "{text}: {e}");
        }
        let e = read_ssv(Path::new("/nonexistent/x.ssv")).unwrap_err();
        assert_eq!(e, "/nonexistent/x.ssv: cannot read: No such file or directory");
        // annotations beside the value and a byte-order mark are fine
        let text = format!(
            "\u{feff}{}",
            p("<ssv:Parameter name=\"m\"><ssv:Real value=\"2\"/><ssv:Annotations/></ssv:Parameter>")
        );
        assert_eq!(load_text(&text).unwrap().1, [("m".to_string(), ParamValue::Real(2.0))]);
    }

    fn preset(values: &[(&'static str, ParamValue, &'static str)]) -> String {
        document("test", "a <test> & \"quotes\"", "dht test", values).unwrap()
    }

    #[test]
    fn reals_are_written_to_read_back_bit_for_bit() {
        let xs = [
            0.01,
            0.1,
            1.0 / 3.0,
            1889.0,
            -0.0,
            0.0,
            1e-7,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            2.0 * std::f64::consts::PI / 60.0,
            123456789.12345679,
        ];
        let names = ["a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k", "l", "n"];
        let values: Vec<_> = names.iter().zip(xs).map(|(n, x)| (*n, ParamValue::Real(x), "s")).collect();
        let text = preset(&values);
        let f = parse_ssv(Path::new("w.ssv"), text.as_bytes()).unwrap();
        assert_eq!(f.parameters.len(), xs.len());
        for (p, x) in f.parameters.iter().zip(xs) {
            assert_eq!((p.kind, p.unit.as_deref()), ("Real", Some("s")));
            assert_eq!(p.text.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{} is not {x:e}", p.text);
        }
    }

    /// The declared unit names (with the namespace checked).
    fn units_of(text: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(text).unwrap();
        let units = doc.root_element().children().find(|n| n.is_element() && n.tag_name().name() == "Units");
        units
            .into_iter()
            .flat_map(|u| u.children().filter(|n| n.is_element()))
            .map(|u| {
                assert_eq!((u.tag_name().namespace(), u.tag_name().name()), (Some(SSC_NS), "Unit"));
                u.attribute("name").unwrap().to_string()
            })
            .collect()
    }

    #[test]
    fn writes_every_type_and_declares_the_units_used() {
        let text = preset(&[
            ("tau", ParamValue::Real(0.05), "s"),
            ("w", ParamValue::Real(800.0), "rpm"),
            ("count", ParamValue::Integer(-3), ""),
            ("on", ParamValue::Boolean(true), ""),
            ("off", ParamValue::Boolean(false), ""),
            ("k", ParamValue::Real(2.0), ""),
            ("t2", ParamValue::Real(0.1), "s"),
        ]);
        let f = parse_ssv(Path::new("w.ssv"), text.as_bytes()).unwrap();
        let short: Vec<(&str, &str, &str)> =
            f.parameters.iter().map(|p| (p.name.as_str(), p.kind, p.text.as_str())).collect();
        assert_eq!(
            short,
            [
                ("tau", "Real", "0.05"),
                ("w", "Real", "800.0"),
                ("count", "Integer", "-3"),
                ("on", "Boolean", "true"),
                ("off", "Boolean", "false"),
                ("k", "Real", "2.0"),
                ("t2", "Real", "0.1"),
            ]
        );
        assert_eq!(f.parameters[5].unit, None, "a Real without unit has no unit attribute");
        // in the order of UNITS, each once
        assert_eq!(units_of(&text), ["rpm", "s"]);
        assert!(text.contains(
            "<ssc:Unit name=\"rpm\">\n      <ssc:BaseUnit s=\"-1\" rad=\"1\" factor=\"0.10471975511965977\"/>"
        ));
        assert!(
            text.contains(" description=\"a &lt;test&gt; &amp; &quot;quotes&quot;\" generationTool=\"dht test\">"),
            "{text}"
        );
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert_eq!(doc.root_element().attribute("description"), Some("a <test> & \"quotes\""));
        // no units: no Units element (the schema wants at least one Unit inside)
        let text = preset(&[("on", ParamValue::Boolean(true), "")]);
        assert!(!text.contains("Units"), "{text}");
        // no description, no tool: no attributes
        let text = document("bare", "", "", &[]).unwrap();
        assert!(text.contains("version=\"1.0\" name=\"bare\">\n"), "{text}");
    }

    #[test]
    fn refuses_what_cannot_be_written() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = document("t", "", "", &[("x", ParamValue::Real(x), "s")]).unwrap_err();
            assert!(e.contains("parameter 'x': non-finite"), "{e}");
        }
        let e = document("t", "", "", &[("x", ParamValue::Real(1.0), "furlong")]).unwrap_err();
        assert!(e.contains("unit 'furlong' is not in fmi_layer::xml::UNITS"), "{e}");
        let twice = [("x", ParamValue::Real(1.0), "s"), ("x", ParamValue::Real(2.0), "s")];
        assert_eq!(document("t", "", "", &twice).unwrap_err(), "parameter 'x' is listed twice");
    }

    #[test]
    fn checked_values_are_what_check_reads_back() {
        let given = |v: &[(&str, ParamValue)]| v.iter().map(|(n, x)| (n.to_string(), *x)).collect::<Vec<_>>();
        let path = Path::new("chosen.ssv");
        let values = given(&[
            ("tau", ParamValue::Integer(1)),
            ("gear", ParamValue::Real(2.0)),
            ("fault", ParamValue::Boolean(false)),
        ]);
        let out = checked_values(path, &values, &plant(), "plant", "P").unwrap();
        assert_eq!(
            out,
            [
                ("tau".to_string(), ParamValue::Real(1.0), "s".to_string()),
                ("gear".to_string(), ParamValue::Integer(2), String::new()),
                ("fault".to_string(), ParamValue::Boolean(false), String::new()),
            ]
        );
        let refs: Vec<(&str, ParamValue, &str)> = out.iter().map(|(n, v, u)| (n.as_str(), *v, u.as_str())).collect();
        let f = parse_ssv(path, document("c", "", "", &refs).unwrap().as_bytes()).unwrap();
        let back = check(path, &f.parameters, &plant(), "plant", "P").unwrap();
        assert_eq!(back, out.iter().map(|(n, v, _)| (n.clone(), *v)).collect::<Vec<_>>());
        for (values, msg) in [
            (given(&[("no_such", ParamValue::Real(1.0))]), "chosen.ssv: 'no_such' is not a variable of the plant P"),
            (given(&[("v_veh", ParamValue::Real(1.0))]), "'v_veh' is not a parameter of the plant P"),
            (
                given(&[("tau", ParamValue::Real(1.5))]),
                "chosen.ssv: parameter 'tau': value 1.5 is above the variable's max 1.0",
            ),
            (given(&[("gear", ParamValue::Integer(-1))]), "parameter 'gear': value -1 is below the variable's min 0"),
            (
                given(&[("gear", ParamValue::Real(1.5))]),
                "parameter 'gear': the plant declares it Integer, the value given is 1.5",
            ),
            (given(&[("fault", ParamValue::Real(1.0))]), "the plant declares it Boolean, the value given is 1.0"),
            (given(&[("m", ParamValue::Boolean(true))]), "the plant declares it Real, the value given is true"),
            (given(&[("m", ParamValue::Real(f64::NAN))]), "parameter 'm': non-finite value NaN"),
            (given(&[("label", ParamValue::Integer(1))]), "has type String, which presets cannot set"),
        ] {
            let e = checked_values(path, &values, &plant(), "plant", "P").unwrap_err();
            assert!(e.contains(msg), "{values:?}: {e}");
        }
    }

    #[test]
    fn written_atomically() {
        let dir = std::env::temp_dir().join(format!("dht-eval-ssv-{}", std::process::id()));
        let path = dir.join("sub").join("x.ssv");
        write_atomic(&path, "one").unwrap();
        write_atomic(&path, "two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        assert_eq!(std::fs::read_dir(path.parent().unwrap()).unwrap().count(), 1, "no temporary file left");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
