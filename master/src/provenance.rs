//! How a result of `dht-master run` was made: the `provenance` block of its
//! metrics JSON and the `#` comment lines at the top of its CSV, in the
//! format of the Python harness's (`dht_harness.provenance`: the same keys,
//! the same header lines), so that one reader takes the results of both
//! masters:
//!
//! - `created_utc` (ISO 8601, seconds), `host` (name, platform), `command`
//!   (the command line, shell-quoted), `argv` and `working_directory`;
//! - `versions`: `dht-master`'s;
//! - `fmus`: for the plant and the controller the file, the SHA-256 of the
//!   file, GUID, modelName, generationTool and the start values set that
//!   differ from the FMU's own defaults (`start_values`, name -> {value,
//!   default, unit, source});
//! - `cycle` (`eval::cycle::CycleRecord`: name, source, checksums of the
//!   file and of the samples, samples, first and last time), the
//!   `experiment` (start and stop time, step size, window, output interval,
//!   exchange order) and the `warnings` of the wiring.

use crate::cosim::ParamValue;
use crate::json::ordered;
use eval::cycle::CycleRecord;
use eval::pyfmt::{float_repr, general};
use host::{BaseType, ScalarVariable};
use serde::Serialize;
use std::path::Path;

/// A start value set on an FMU, with the FMU's default and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StartValue {
    pub value: ParamValue,
    /// The variable's `start` attribute (null without one).
    pub default: Option<ParamValue>,
    /// "" when the variable has none.
    pub unit: String,
    /// The option that set it (`--plant-params realistic`, `--controller-param`, ...).
    pub source: String,
}

/// What the provenance records of one FMU.
#[derive(Debug, Clone, Serialize)]
pub struct FmuRecord {
    /// Absolute path.
    pub file: String,
    pub sha256: String,
    pub guid: String,
    pub model_name: String,
    pub generation_tool: String,
    /// The start values that differ from the FMU's defaults, in the order set.
    #[serde(serialize_with = "ordered")]
    pub start_values: Vec<(String, StartValue)>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Host {
    pub name: String,
    pub platform: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct Fmus {
    pub plant: FmuRecord,
    pub controller: FmuRecord,
}

/// The co-simulation's settings (the harness's `Setup.experiment()`).
#[derive(Debug, Clone, Serialize)]
pub struct Experiment {
    pub start_time_s: f64,
    pub stop_time_s: f64,
    pub step_size_s: f64,
    pub window_s: Option<[f64; 2]>,
    pub output_interval_s: f64,
    pub exchange: &'static str,
    /// "default" (the FMUs' own), null with `--fmu-debug` (every category).
    pub log_categories: Option<&'static str>,
}

/// The exchange orders as the harness words them.
pub const GAUSS_SEIDEL: &str = "Gauss-Seidel (controller, then the plant on the new commands)";
pub const JACOBI: &str = "Jacobi (both FMUs on the previous step's values)";

/// The provenance block (see the module's documentation).
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    pub created_utc: String,
    pub host: Host,
    pub command: String,
    pub argv: Vec<String>,
    pub working_directory: String,
    #[serde(serialize_with = "ordered")]
    pub versions: Vec<(String, String)>,
    pub fmus: Fmus,
    pub cycle: CycleRecord,
    pub experiment: Experiment,
    pub warnings: Vec<String>,
}

/// The start values of an FMU with their sources: the parameter file's
/// values (source `<option> <as given>`), each replaced by an explicit
/// override of the same name (source `override_option`), as
/// [`crate::ssv::merge`] sets them.
pub fn sourced(
    preset: Option<&crate::ssv::Preset>,
    option: &str,
    overrides: &[(String, ParamValue)],
    override_option: &str,
) -> Vec<(String, ParamValue, String)> {
    let file_values = preset.map(|p| p.values.as_slice()).unwrap_or_default();
    let from_file = preset.map(|p| format!("{option} {}", p.given)).unwrap_or_default();
    crate::ssv::merge(file_values, overrides)
        .into_iter()
        .map(|(n, v)| {
            let source =
                if overrides.iter().any(|(o, _)| *o == n) { override_option.to_string() } else { from_file.clone() };
            (n, v, source)
        })
        .collect()
}

/// The `start` attribute of a variable as a typed value (None for a String
/// or an unreadable one).
fn default_of(v: &ScalarVariable) -> Option<ParamValue> {
    let s = v.start.as_deref()?.trim();
    match v.base_type {
        BaseType::Real => s.parse().ok().map(ParamValue::Real),
        BaseType::Integer | BaseType::Enumeration => s.parse().ok().map(ParamValue::Int),
        BaseType::Boolean => Some(ParamValue::Bool(s == "true" || s == "1")),
        BaseType::String => None,
    }
}

fn as_f64(v: &ParamValue) -> f64 {
    match *v {
        ParamValue::Bool(b) => f64::from(u8::from(b)),
        ParamValue::Int(i) => i as f64,
        ParamValue::Real(x) => x,
    }
}

/// File, SHA-256, GUID, model name and the start values of `values` that
/// differ from the FMU's defaults.
pub fn fmu_record(fmu: &Path, values: &[(String, ParamValue, String)]) -> Result<FmuRecord, String> {
    let xml = crate::ssv::fmu_model_description(fmu)?;
    let vars = host::model_description::scalar_variables(&xml)
        .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
    let bytes = std::fs::read(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let attr = |name: &str| host::xml_attr(&xml, "fmiModelDescription", name).unwrap_or_default();
    let mut start_values = Vec::new();
    for (name, value, source) in values {
        let var = vars.iter().find(|v| v.name == *name);
        let default = var.and_then(default_of);
        if default.as_ref().is_some_and(|d| as_f64(d) == as_f64(value)) {
            continue;
        }
        let unit = var.and_then(|v| v.unit.clone()).unwrap_or_default();
        start_values.push((name.clone(), StartValue { value: value.clone(), default, unit, source: source.clone() }));
    }
    Ok(FmuRecord {
        file: std::path::absolute(fmu).unwrap_or(fmu.to_path_buf()).display().to_string(),
        sha256: eval::sha256::sha256_hex(&bytes),
        guid: attr("guid"),
        model_name: attr("modelName"),
        generation_tool: attr("generationTool"),
        start_values,
    })
}

/// `shlex.quote` of one argument.
fn shell_quote(a: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "@%+=:,./_-".contains(c);
    if !a.is_empty() && a.chars().all(safe) {
        a.to_string()
    } else {
        format!("'{}'", a.replace('\'', "'\"'\"'"))
    }
}

/// The command line as a shell would take it back (program by its file name).
pub fn command_line(argv: &[String]) -> String {
    let prog = argv
        .first()
        .and_then(|p| Path::new(p).file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "dht-master".into());
    std::iter::once(prog).chain(argv.iter().skip(1).map(|a| shell_quote(a))).collect::<Vec<_>>().join(" ")
}

/// `secs` after the Unix epoch as ISO 8601 UTC to the second (`2026-12-21T19:30:00Z`).
pub fn iso_utc(secs: u64) -> String {
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // civil date of a day count (H. Hinnant's algorithm)
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

fn read_trimmed(path: &str) -> Option<String> {
    std::fs::read_to_string(path).ok().map(|s| s.trim().to_string()).filter(|s| !s.is_empty())
}

/// The machine's name and platform (`Linux-<release>-x86_64`).
pub fn host() -> Host {
    let name = read_trimmed("/proc/sys/kernel/hostname")
        .or_else(|| read_trimmed("/etc/hostname"))
        .unwrap_or_else(|| "unknown".into());
    let os = read_trimmed("/proc/sys/kernel/ostype").unwrap_or_else(|| std::env::consts::OS.to_string());
    let platform = match read_trimmed("/proc/sys/kernel/osrelease") {
        Some(r) => format!("{os}-{r}-{}", std::env::consts::ARCH),
        None => format!("{os}-{}", std::env::consts::ARCH),
    };
    Host { name, platform }
}

impl Provenance {
    /// The block of a run now, on this machine, from the command line `argv`.
    pub fn new(
        argv: &[String],
        fmus: Fmus,
        cycle: CycleRecord,
        experiment: Experiment,
        warnings: Vec<String>,
    ) -> Provenance {
        let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
        Provenance {
            created_utc: iso_utc(now),
            host: host(),
            command: command_line(argv),
            argv: argv.to_vec(),
            working_directory: std::env::current_dir().map(|d| d.display().to_string()).unwrap_or_default(),
            versions: vec![("dht-master".into(), env!("CARGO_PKG_VERSION").into())],
            fmus,
            cycle,
            experiment,
            warnings,
        }
    }

    /// The block as the CSV's comment lines (without the `# ` prefix), the
    /// harness's `header_lines`.
    pub fn header_lines(&self) -> Vec<String> {
        let mut out = vec![
            format!("created: {} on {} ({})", self.created_utc, self.host.name, self.host.platform),
            format!("command: {}", self.command),
            format!("working directory: {}", self.working_directory),
            format!(
                "versions: {}",
                self.versions.iter().map(|(k, v)| format!("{k} {v}")).collect::<Vec<_>>().join(", ")
            ),
        ];
        for (role, f) in [("plant", &self.fmus.plant), ("controller", &self.fmus.controller)] {
            let base = Path::new(&f.file).file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            out.push(format!("{role}: {base} ({}, guid {}, sha256 {}) {}", f.model_name, f.guid, f.sha256, f.file));
            for (name, sv) in &f.start_values {
                let unit = if sv.unit.is_empty() || sv.unit == "1" { String::new() } else { format!(" {}", sv.unit) };
                let src = if sv.source.is_empty() { String::new() } else { format!(", from {}", sv.source) };
                out.push(format!(
                    "  {role}.{name} = {}{unit} (FMU default {}{src})",
                    value_text(Some(&sv.value)),
                    value_text(sv.default.as_ref())
                ));
            }
        }
        let c = &self.cycle;
        let (t0, t1) = (general(c.t_start_s, 6), general(c.t_end_s, 6));
        out.push(format!(
            "cycle: {} ({} samples, {t0}..{t1} s, sha256 of the samples {}, {}){}",
            c.name,
            c.samples,
            c.values_sha256,
            if c.is_wltc_class3b { "WLTC class 3b" } else { "not WLTC class 3b" },
            if c.source.is_empty() { String::new() } else { format!(" {}", c.source) }
        ));
        let e = &self.experiment;
        let mut items = vec![
            format!("start_time_s {}", float_repr(e.start_time_s)),
            format!("stop_time_s {}", float_repr(e.stop_time_s)),
            format!("step_size_s {}", float_repr(e.step_size_s)),
        ];
        if let Some([a, b]) = e.window_s {
            items.push(format!("window_s [{}, {}]", float_repr(a), float_repr(b)));
        }
        items.push(format!("output_interval_s {}", float_repr(e.output_interval_s)));
        items.push(format!("exchange {}", e.exchange));
        if let Some(l) = e.log_categories {
            items.push(format!("log_categories {l}"));
        }
        out.push(format!("experiment: {}", items.join(", ")));
        out.extend(self.warnings.iter().map(|w| format!("warning: {w}")));
        out
    }
}

/// A value as the harness's header prints it (`true`, `2`, `2100.0`; `None` without one).
fn value_text(v: Option<&ParamValue>) -> String {
    match v {
        None => "None".into(),
        Some(ParamValue::Bool(b)) => b.to_string(),
        Some(ParamValue::Int(i)) => i.to_string(),
        Some(ParamValue::Real(x)) => float_repr(*x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_utc_of_known_instants() {
        assert_eq!(iso_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(iso_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(iso_utc(1_797_881_445), "2026-12-21T19:30:45Z");
    }

    #[test]
    fn command_line_is_quoted_like_shlex() {
        let argv: Vec<String> = ["/x/target/release/dht-master", "run", "--out", "a b", "--name=it's"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(command_line(&argv), "dht-master run --out 'a b' '--name=it'\"'\"'s'");
    }

    #[test]
    fn sources_follow_the_merge() {
        let p = |n: &str, x: f64| (n.to_string(), ParamValue::Real(x));
        let preset = crate::ssv::Preset {
            file: "/f.ssv".into(),
            name: "f".into(),
            sha256: String::new(),
            values: vec![p("a", 1.0), p("b", 2.0)],
            given: "f".into(),
        };
        let s = sourced(Some(&preset), "--plant-params", &[p("b", 3.0)], "--plant-param");
        assert_eq!(
            s,
            [
                ("a".to_string(), ParamValue::Real(1.0), "--plant-params f".to_string()),
                ("b".to_string(), ParamValue::Real(3.0), "--plant-param".to_string())
            ]
        );
        assert_eq!(sourced(None, "--plant-params", &[], "--plant-param"), []);
    }
}
