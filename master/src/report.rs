//! Outputs of a run, in the formats of `dht_harness.report.outputs`: the CSV of the
//! recording (`#` comment lines: what it is, the provenance block and the
//! units of the columns; then the header of FMI names; `time` as `%.3f`,
//! Reals as `%.7g`, Integers and Booleans as `%d`, like `numpy.savetxt`)
//! and the metrics JSON (the document of `dht-harness run`). Both are
//! written to a temporary file in the folder and renamed into place once
//! complete: an interrupted run leaves no half-written result file.

use crate::cosim::{ParamValue, Record, SimResult};
use crate::json::Ordered;
use crate::metrics::Metrics;
use crate::provenance::Provenance;
use crate::ssv::Preset;
use eval::pyfmt::write_general;
use serde::ser::Serialize;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// Create `path` through a temporary file in its folder, renamed to `path`
/// once `write` has written all of it (removed on an error).
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let base = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{base}.{}.partial", std::process::id()));
    let result = std::fs::File::create(&tmp).and_then(|f| {
        let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
        write(&mut w)?;
        w.flush()
    });
    match result.and_then(|()| std::fs::rename(&tmp, path)) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// The column names of the CSV of `rec`: time, v_target, the Reals, the
/// Integers and Booleans.
pub fn csv_columns(rec: &Record) -> Vec<String> {
    let mut head = vec!["time".to_string(), "v_target".to_string()];
    head.extend(rec.real_names.iter().cloned());
    head.extend(rec.int_names.iter().cloned());
    head
}

/// Write the record as CSV: `comments` first, each as a `# ` line, then,
/// with `units` (one per column of [`csv_columns`]), the line
/// `# units: ...`, then the header.
pub fn write_csv(rec: &Record, path: &Path, comments: &[String], units: Option<&[String]>) -> std::io::Result<()> {
    write_atomically(path, |w| write_csv_to(rec, w, comments, units))
}

fn write_csv_to(
    rec: &Record,
    w: &mut impl Write,
    comments: &[String],
    units: Option<&[String]>,
) -> std::io::Result<()> {
    for c in comments {
        writeln!(w, "# {c}")?;
    }
    if let Some(u) = units {
        writeln!(w, "# units: {}", u.join(","))?;
    }
    writeln!(w, "{}", csv_columns(rec).join(","))?;
    let (mr, mi) = (rec.real_names.len(), rec.int_names.len());
    let mut line = String::with_capacity(1024);
    for k in 0..rec.len() {
        line.clear();
        let _ = write!(line, "{:.3}", rec.time[k]);
        line.push(',');
        write_general(&mut line, rec.v_target[k], 7);
        for &x in &rec.reals[k * mr..(k + 1) * mr] {
            line.push(',');
            write_general(&mut line, x, 7);
        }
        for &i in &rec.ints[k * mi..(k + 1) * mi] {
            let _ = write!(line, ",{i}");
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    Ok(())
}

#[derive(serde::Serialize)]
struct WallTime {
    setup: f64,
    stepping: f64,
    steps: usize,
}

#[derive(serde::Serialize)]
struct CycleInfo<'a> {
    name: &'a str,
    source: &'a str,
}

/// The document `dht-harness run` writes to `<name>.metrics.json`.
#[derive(serde::Serialize)]
pub struct RunDocument<'a> {
    #[serde(flatten)]
    metrics: &'a Metrics,
    controller: &'a str,
    plant: &'a str,
    road_load_source: Ordered<'a, String>,
    /// The parameter file of `--plant-params` (null without one).
    plant_preset: Option<&'a Preset>,
    /// The parameter file of `--controller-params` (null without one).
    controller_preset: Option<&'a Preset>,
    plant_param_overrides: Ordered<'a, ParamValue>,
    controller_param_overrides: Ordered<'a, ParamValue>,
    wall_time_s: WallTime,
    cycle: CycleInfo<'a>,
    /// How the result was made (null when not given).
    provenance: Option<&'a Provenance>,
}

impl<'a> RunDocument<'a> {
    pub fn new(m: &'a Metrics, res: &'a SimResult, cycle_name: &'a str, cycle_source: &'a str) -> RunDocument<'a> {
        RunDocument {
            metrics: m,
            controller: &res.controller_path,
            plant: &res.plant_path,
            road_load_source: Ordered(&res.wiring.road_load_source),
            plant_preset: None,
            controller_preset: None,
            plant_param_overrides: Ordered(&[]),
            controller_param_overrides: Ordered(&[]),
            wall_time_s: WallTime { setup: res.setup_s, stepping: res.elapsed_s, steps: res.record.len() },
            cycle: CycleInfo { name: cycle_name, source: cycle_source },
            provenance: None,
        }
    }

    /// Record the parameter files and the explicit overrides (as the harness
    /// does: `plant_preset`, `plant_param_overrides`,
    /// `controller_param_overrides`; and `controller_preset`).
    pub fn with_parameters(
        mut self,
        preset: Option<&'a Preset>,
        controller_preset: Option<&'a Preset>,
        plant_overrides: &'a [(String, ParamValue)],
        controller_overrides: &'a [(String, ParamValue)],
    ) -> Self {
        self.plant_preset = preset;
        self.controller_preset = controller_preset;
        self.plant_param_overrides = Ordered(plant_overrides);
        self.controller_param_overrides = Ordered(controller_overrides);
        self
    }

    /// Record the provenance block.
    pub fn with_provenance(mut self, provenance: &'a Provenance) -> Self {
        self.provenance = Some(provenance);
        self
    }
}

/// Write a JSON document (2-space indent, NaN as null, newline at the end).
pub fn write_json<T: Serialize>(doc: &T, path: &Path) -> std::io::Result<()> {
    write_atomically(path, |w| {
        serde_json::to_writer_pretty(&mut *w, doc).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })
}

fn opt(x: Option<f64>, prec: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.prec$}"),
        _ => "-".into(),
    }
}

/// The summary `dht-harness run` prints.
pub fn format_run_summary(name: &str, m: &Metrics, elapsed_s: Option<f64>) -> String {
    let s = &m.summary;
    let mut out = format!("{name}: {} E-to-H events, {} complete", s.count, s.complete);
    if !s.incomplete_at_s.is_empty() {
        out.push_str(&format!(" (incomplete at {:?} s)", s.incomplete_at_s));
    }
    for (label, st, p) in [
        ("max |jerk| [m/s^3]", &s.max_abs_jerk, 2),
        ("slip work [J]", &s.slip_work_j, 0),
        ("switch time [s]", &s.switch_time_s, 2),
    ] {
        out.push_str(&format!(
            "\n  {label}: median {}, worst {} (event at {} s)",
            opt(st.median, p),
            opt(st.worst, p),
            opt(st.worst_at_s, 2)
        ));
    }
    let b = &m.speed_band;
    out.push_str(&format!("\n  speed: max |v - v_target| = {:.2} km/h at {:.2} s", b.max_dev_kmh, b.t_max_dev_s));
    if let (Some(ex), Some(te), Some(inside)) = (b.max_excess_kmh, b.t_max_excess_s, b.inside_regulation_band) {
        if inside {
            out.push_str("; regulation band (+-2 km/h, +-1 s): inside");
        } else {
            out.push_str(&format!("; regulation band (+-2 km/h, +-1 s): OUTSIDE by {ex:.2} km/h at {te:.2} s"));
        }
    }
    out.push_str(&format!("\n  positive tractive energy at the wheels: {:.3} kWh", m.positive_tractive_energy_kwh));
    if let Some(r) = m.positive_tractive_energy_trace_kwh {
        out.push_str(&format!(
            " (target trace {r:.3} kWh, {:+.1} %)",
            100.0 * (m.positive_tractive_energy_kwh / r - 1.0)
        ));
    }
    out.push('\n');
    out.push_str(&m.drive.summary());
    if let Some(e) = elapsed_s {
        out.push_str(&format!("\n  co-simulation wall time: {e:.3} s"));
    }
    out
}
