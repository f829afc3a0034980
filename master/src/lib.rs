//! dht-master: a native co-simulation master for the project's FMUs.
//!
//! It loads `DhtPlant.fmu` and a controller FMU through the FMI 2.0 C ABI
//! (the importer [`host`]), connects them by name, runs WLTC class 3b
//! (or a window of it) at 10 ms and writes the same result CSV and metrics
//! JSON as the Python harness (`dht-harness run`), with the same
//! definitions computed to the same floating-point results.
//!
//! - [`cosim`]: the by-name wiring and the batched, allocation-free step loop;
//! - [`metrics`]: [`evaluate`], which lends the columns of a run's
//!   [`cosim::Record`] to `eval::evaluate` (jerk, E-to-H events, slip
//!   work, summary, speed band, positive tractive energy: [`Metrics`]; the
//!   definitions of `eval::metrics` re-exported here);
//! - [`cycle`], [`numeric`], [`sha256`]: `eval::cycle` (trace loading
//!   and checks, v_target by linear interpolation), `eval::numeric` (the
//!   NumPy/SciPy routines the metrics need) and `eval::sha256`,
//!   re-exported; the master owns none of them;
//! - [`report`]: CSV and JSON writers;
//! - [`provenance`]: how a result was made (FMU hashes, start values and
//!   their sources, command line, version, cycle, experiment), in the
//!   format of the harness's provenance block and CSV header;
//! - [`ssv`]: plant and controller parameter files (SSP 1.0 SSV, the
//!   packaging tool's presets and profiles): found by name, read and
//!   checked by `eval::ssv` against the FMU's modelDescription, merged
//!   with the explicit overrides;
//! - [`run`]: one run from options to files (the `run` subcommand);
//! - [`serve`]: JSON-lines evaluation server for studies (the `serve`
//!   subcommand), instances kept between requests and reset.

pub mod cosim;
pub mod json;
pub use eval::{cycle, numeric, sha256};
pub mod metrics;
pub mod provenance;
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
    /// A parameter file checked against the controller
    /// ([`ssv::load_controller`]): its values are set as controller start
    /// values before `options.controller_params`.
    pub controller_preset: Option<ssv::Preset>,
    /// The command line, recorded in the provenance block.
    pub argv: Vec<String>,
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
    let plant_values =
        provenance::sourced(cfg.plant_preset.as_ref(), "--plant-params", &cfg.options.plant_params, "--plant-param");
    let ctrl_values = provenance::sourced(
        cfg.controller_preset.as_ref(),
        "--controller-params",
        &cfg.options.controller_params,
        "--controller-param",
    );
    let values = |v: &[(String, cosim::ParamValue, String)]| v.iter().map(|(n, x, _)| (n.clone(), x.clone())).collect();
    let opts =
        Options { plant_params: values(&plant_values), controller_params: values(&ctrl_values), ..cfg.options.clone() };
    let fmus = provenance::Fmus {
        plant: provenance::fmu_record(&cfg.plant, &plant_values)?,
        controller: provenance::fmu_record(&cfg.controller, &ctrl_values)?,
    };
    let res = simulate(&cfg.plant, &cfg.controller, cycle, t_stop, &opts)?;
    for w in &res.wiring.warnings {
        eprintln!("dht-master: warning: {w}");
    }
    let m = evaluate(
        &res.record,
        res.h,
        &res.wiring.road_load,
        Some((&cycle.time_s, &cycle.speed_kmh)),
        cfg.window,
        Some(metrics::PAPER_EVENT_TIME_S),
    )?;
    let name = cfg.name.clone().unwrap_or_else(|| res.controller_name.clone());
    let experiment = provenance::Experiment {
        start_time_s: 0.0,
        stop_time_s: t_stop,
        step_size_s: res.h,
        window_s: cfg.window.map(|(a, b)| [a, b]),
        output_interval_s: res.h,
        exchange: if cfg.options.jacobi { provenance::JACOBI } else { provenance::GAUSS_SEIDEL },
        log_categories: (!cfg.options.debug_logging).then_some("default"),
    };
    let prov = provenance::Provenance::new(&cfg.argv, fmus, cycle.record(), experiment, res.wiring.warnings.clone());
    let csv = if cfg.write_csv {
        let p = cfg.out.join(format!("{name}.csv"));
        let rec = match cfg.window {
            Some((a, b)) => res.record.crop(a, b),
            None => res.record.clone(),
        };
        let file = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let mut head = vec![format!(
            "dht-master result: {} ({}) with {} on {}; one row every {} s of a co-simulation at {} s",
            res.controller_name,
            file(&cfg.controller),
            file(&cfg.plant),
            cycle.name,
            eval::pyfmt::general(res.h, 6),
            eval::pyfmt::general(res.h, 6)
        )];
        head.extend(prov.header_lines());
        let units = csv_units(&rec, &cfg.plant, &cfg.controller)?;
        report::write_csv(&rec, &p, &head, Some(&units)).map_err(|e| format!("{}: {e}", p.display()))?;
        Some(p)
    } else {
        None
    };
    let json = cfg.out.join(format!("{name}.metrics.json"));
    let doc = report::RunDocument::new(&m, &res, &cycle.name, &cycle.source)
        .with_parameters(
            cfg.plant_preset.as_ref(),
            cfg.controller_preset.as_ref(),
            &cfg.options.plant_params,
            &cfg.options.controller_params,
        )
        .with_provenance(&prov);
    report::write_json(&doc, &json).map_err(|e| format!("{}: {e}", json.display()))?;
    let mut summary = report::format_run_summary(&name, &m, Some(res.elapsed_s));
    if let Some(pe) = &m.paper_event {
        summary.push_str(&format!(
            "\n  event nearest 606.85 s: start {:.2} s, switch {:.2} s, jerk [{:.2}, {:.2}] m/s^3, slip work {:.1} J, \
                max accel {:.2} m/s^2",
            pe.t_start, pe.switch_time_s, pe.jerk_min, pe.jerk_max, pe.slip_work_j, pe.max_accel
        ));
    }
    Ok(RunOutput { result: res, metrics: m, name, csv, json, summary })
}

/// The unit of each column of the CSV of `rec` ("" where the variable has
/// none): `time` in s, `v_target` and the others as the FMUs declare them
/// (a `controller.` column the controller's variable).
fn csv_units(rec: &cosim::Record, plant: &Path, controller: &Path) -> Result<Vec<String>, String> {
    let (pv, cv) = (ssv::fmu_variables(plant)?, ssv::fmu_variables(controller)?);
    let unit = |vars: &[host::ScalarVariable], n: &str| {
        vars.iter().find(|v| v.name == n).map(|v| v.unit.clone().unwrap_or_default())
    };
    Ok(report::csv_columns(rec)
        .iter()
        .map(|c| match c.as_str() {
            "time" => "s".to_string(),
            "v_target" => unit(&cv, c).unwrap_or_default(),
            _ => match c.strip_prefix("controller.") {
                Some(n) => unit(&cv, n),
                None => unit(&pv, c).or_else(|| unit(&cv, c)),
            }
            .unwrap_or_default(),
        })
        .collect())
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
