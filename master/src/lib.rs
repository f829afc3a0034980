//! dht-master: a native co-simulation master for the project's FMUs.
//!
//! It loads `DhtPlant.fmu` and a controller FMU through the FMI 2.0 C ABI
//! (the importer [`dht_host`]), connects them by name, runs WLTC class 3b
//! (or a window of it) at 10 ms and writes the same result CSV and metrics
//! JSON as the Python harness (`dht-harness run`), with the same
//! definitions computed to the same floating-point results.
//!
//! - [`cosim`]: the by-name wiring and the batched, allocation-free step loop;
//! - [`metrics`]: [`evaluate`], which lends the columns of a run's
//!   [`cosim::Record`] to `dht_eval::evaluate` (jerk, E-to-H events, slip
//!   work, summary, speed band, positive tractive energy: [`Metrics`]; the
//!   definitions of `dht_eval::metrics` re-exported here);
//! - [`cycle`], [`numeric`], [`sha256`]: `dht_eval::cycle` (trace loading
//!   and checks, v_target by linear interpolation), `dht_eval::numeric` (the
//!   NumPy/SciPy routines the metrics need) and `dht_eval::sha256`,
//!   re-exported; the master owns none of them;
//! - [`report`]: CSV and JSON writers;
//! - [`ssv`]: plant parameter files (SSP 1.0 SSV, the packaging tool's
//!   presets): found by name, read and checked by `dht_eval::ssv` against
//!   the plant's modelDescription, merged with the explicit overrides;
//! - [`run`]: one run from options to files (the `run` subcommand);
//! - [`serve`]: JSON-lines evaluation server for studies (the `serve`
//!   subcommand), instances kept between requests and reset.

pub mod cosim;
pub use dht_eval::{cycle, numeric, sha256};
pub mod metrics;
pub mod report;
pub mod serve;
pub mod ssv;

use std::path::{Path, PathBuf};

pub use cosim::{simulate, Options, SimResult, STEP_S};
pub use metrics::{evaluate, Metrics};

/// `--window T0:T1` as the harness parses it.
pub fn parse_window(text: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = text.split([':', ',']).collect();
    let bad = || format!("--window {text:?}: expected T_START:T_STOP in seconds, e.g. 590:620");
    if parts.len() != 2 {
        return Err(bad());
    }
    let a: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let b: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    if !(0.0 <= a && a < b) {
        return Err(format!("--window {text:?}: need 0 <= T_START < T_STOP"));
    }
    Ok((a, b))
}

/// What a run needs.
#[derive(Debug, Clone)]
pub struct RunConfig {
    pub plant: PathBuf,
    pub controller: PathBuf,
    /// None: the project's WLTC class 3b (checksum checked).
    pub cycle: Option<PathBuf>,
    pub window: Option<(f64, f64)>,
    pub out: PathBuf,
    /// Output stem (default: the controller file's stem).
    pub name: Option<String>,
    pub write_csv: bool,
    /// Options; `options.plant_params` are the explicit overrides, which
    /// win over the preset.
    pub options: Options,
    /// A parameter file checked against the plant ([`ssv::load`]): its
    /// values are set as plant start values before the overrides.
    pub plant_preset: Option<ssv::Preset>,
}

/// The outcome of [`run`].
pub struct RunOutput {
    pub result: SimResult,
    pub metrics: Metrics,
    pub name: String,
    pub csv: Option<PathBuf>,
    pub json: PathBuf,
    pub summary: String,
}

/// Simulate `cycle` (read from `cfg.cycle` with [`cycle::load_cycle`]),
/// evaluate and write `<out>/<name>.csv` and `<out>/<name>.metrics.json`
/// like `dht-harness run --no-plots`.
pub fn run(cfg: &RunConfig, cycle: &cycle::Cycle) -> Result<RunOutput, String> {
    // a window is simulated from 0 (the plant starts at rest) one step
    // beyond its end, so that the record includes t = T1, and cropped
    let t_stop = match cfg.window {
        Some((_, t1)) => t1 + STEP_S,
        None => cycle.t_end(),
    };
    let mut opts = cfg.options.clone();
    if let Some(p) = &cfg.plant_preset {
        opts.plant_params = ssv::merge(&p.values, &cfg.options.plant_params);
    }
    let res = simulate(&cfg.plant, &cfg.controller, cycle, t_stop, &opts)?;
    for w in &res.wiring.warnings {
        eprintln!("dht-master: warning: {w}");
    }
    let m = evaluate(&res.record, res.h, &res.wiring.road_load, Some((&cycle.time_s, &cycle.speed_kmh)), cfg.window, Some(metrics::PAPER_EVENT_TIME_S))?;
    let name = cfg.name.clone().unwrap_or_else(|| res.controller_name.clone());
    let csv = if cfg.write_csv {
        let p = cfg.out.join(format!("{name}.csv"));
        let rec = match cfg.window {
            Some((a, b)) => res.record.crop(a, b),
            None => res.record.clone(),
        };
        report::write_csv(&rec, &p).map_err(|e| format!("{}: {e}", p.display()))?;
        Some(p)
    } else {
        None
    };
    let json = cfg.out.join(format!("{name}.metrics.json"));
    let doc = report::RunDocument::new(&m, &res, &cycle.name, &cycle.source).with_parameters(
        cfg.plant_preset.as_ref(),
        &cfg.options.plant_params,
        &cfg.options.controller_params,
    );
    report::write_json(&doc, &json).map_err(|e| format!("{}: {e}", json.display()))?;
    let mut summary = report::format_run_summary(&name, &m, Some(res.elapsed_s));
    if let Some(pe) = &m.paper_event {
        summary.push_str(&format!(
            "\n  event nearest 606.85 s: start {:.2} s, switch {:.2} s, jerk [{:.2}, {:.2}] m/s^3, slip work {:.1} J, max accel {:.2} m/s^2",
            pe.t_start, pe.switch_time_s, pe.jerk_min, pe.jerk_max, pe.slip_work_j, pe.max_accel
        ));
    }
    Ok(RunOutput { result: res, metrics: m, name, csv, json, summary })
}

/// The checkout this crate belongs to (for default paths).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default()
}

/// `rel` under the current directory if it exists there, else under the
/// repository root (the harness's `default_path`).
pub fn default_path(rel: &str) -> PathBuf {
    let p = PathBuf::from(rel);
    if p.exists() {
        return p;
    }
    let r = repo_root().join(rel);
    if r.exists() {
        r
    } else {
        p
    }
}
