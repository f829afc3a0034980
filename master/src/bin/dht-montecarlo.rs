//! `dht-montecarlo`: parameter-spread Monte-Carlo of the paper's E-to-H
//! event (606.85 s of WLTC class 3b) through the packaged FMUs; see
//! `dht-montecarlo --help` and master/MONTECARLO.md.

use dht_host::Fmu;
use dht_master::cosim::{ParamValue, SimResult};
use dht_master::cycle::{load_wltc, Cycle};
use dht_master::metrics::{Metrics, PAPER_EVENT_TIME_S};
use dht_master::report::{format_run_summary, write_csv, write_json};
use dht_master::{default_path, evaluate, plant_preset, simulate, Options, STEP_S};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

const HELP: &str = "\
dht-montecarlo: parameter-spread Monte-Carlo of the E-to-H switch at 606.85 s (WLTC class 3b)

Legacy engine with a fixed list of factors (master/MONTECARLO.md). The user tool is
`dht-harness study SPEC.toml` (studies/montecarlo-wltc.toml draws the same nine factors),
with any parameters, cycles, windows, a cluster and one result format.

Every run draws independent uniform factors and scales the plant's nominal
start values (read from the plant FMU's modelDescription) with them:

    clutch friction         [0.8, 1.2]   mu_d and mu_s (same factor)
    engine inertia          [0.8, 1.2]   J_e
    engine torque lag       [0.8, 1.2]   tau_eng (the first-order time constant;
                                         the dead time t_eng_dead stays nominal)
    clutch hydraulic delay  [0.8, 1.2]   t_clutch_dead and tau_clutch (same factor)
    vehicle mass            [0.9, 1.1]   m
    bus latency             [0.0, 3.0]   t_cmd_delay and t_meas_delay (same factor: 0-30 ms)
    motor lag               [0.5, 1.5]   tau_isg and tau_tm (same factor)
    cone capacity           [0.7, 1.3]   T_sync_cone
    clutch fill time        [0.7, 1.3]   t_clutch_fill

The controllers keep their nominal defaults (they do not know the true
plant). Each run co-simulates 0..620 s through the FMI 2.0 C ABI (the plant
starts at rest at t = 0) and evaluates the E-to-H event nearest 606.85 s
among those starting in 590..620 s with dht-master's metrics: completed,
max |jerk|, slip work, switch time, engine stalls (plant output n_stall).
Every controller gets the same draws (paired comparison).

Random numbers: splitmix64 (Steele, Lea, Flood 2014). Output k (k = 0, 1, ...)
of the stream of seed S is mix(S + (k + 1) * 0x9E3779B97F4A7C15); run i uses
outputs 9i .. 9i+8 in the order of the table above, as u = (x >> 11) * 2^-53
in [0, 1), factor = lo + (hi - lo) * u. The draws depend only on the seed and
the run number (never on the thread schedule); --runs N is a prefix of any
larger --runs with the same seed.

USAGE:
    dht-montecarlo [OPTIONS]

OPTIONS:
    --runs <N>            number of draws (default 200)
    --seed <S>            seed, a 64-bit unsigned integer (default 2026)
    --controller <FMU>    controller FMU (repeatable; default: dist/DhtCoordinatedController.fmu
                          and dist/DhtBaselineController.fmu)
    --plant <FMU>         plant FMU (default: dist/DhtPlant.fmu)
    --plant-preset <NAME> plant preset the draws spread around: realistic (default, the
                          plant's defaults: bus latency, motor and ECU dynamics,
                          synchronizer phases, clutch fill, backlash) or ideal (the
                          idealised plant of the paper's simulation)
    --out <JSON>          result document (default: results/montecarlo.json)
    --jobs <N>            worker threads (default 2)
    --only <I>            simulate only draw I (same factors as in the full run), print its
                          factors and metrics in detail; writes no JSON
    --csv <DIR>           with --only: write the recordings (0..620 s) as <DIR>/<controller>_run<I>.csv
    -q, --quiet           no progress on stderr
    -h, --help            this text

OUTPUT:
    stdout: a Markdown table per controller (count, completed, stalls, fraction with
    max |jerk| < 7.54 m/s^3 (the paper's vehicle test), median / 95th percentile / worst of max |jerk|, slip work and
    switch time over the completed runs) and, for two controllers, the paired comparison;
    the JSON document holds the same summary and every run's factors and metrics.
    Percentiles interpolate linearly between order statistics (numpy's default).
    Exit status 0 when every run simulated (whatever its metrics), 1 on errors.
";

const T_STOP: f64 = 620.0;
const WINDOW: (f64, f64) = (590.0, 620.0);
/// Max |jerk| the summary counts draws under [m/s^3]: the paper's vehicle
/// test (Zhang et al. 2026, Table 3).
const JERK_LIMIT: f64 = 7.54;
const DEFAULT_RUNS: usize = 200;
const DEFAULT_SEED: u64 = 2026;

// ---------------------------------------------------------------- random numbers

const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The splitmix64 output function.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Output `k` of the splitmix64 stream of `seed`.
fn splitmix64_at(seed: u64, k: u64) -> u64 {
    mix(seed.wrapping_add(k.wrapping_add(1).wrapping_mul(GAMMA)))
}

/// A uniform number in [0, 1) from the upper 53 bits.
fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

// ---------------------------------------------------------------- factors

/// One varied quantity: its range and the plant parameters it scales.
struct Factor {
    key: &'static str,
    label: &'static str,
    lo: f64,
    hi: f64,
    params: &'static [&'static str],
}

const FACTORS: [Factor; 9] = [
    Factor { key: "clutch_friction", label: "clutch friction", lo: 0.8, hi: 1.2, params: &["mu_d", "mu_s"] },
    Factor { key: "engine_inertia", label: "engine inertia", lo: 0.8, hi: 1.2, params: &["J_e"] },
    Factor { key: "engine_torque_lag", label: "engine torque lag", lo: 0.8, hi: 1.2, params: &["tau_eng"] },
    Factor { key: "clutch_hydraulic_delay", label: "clutch hydraulic delay", lo: 0.8, hi: 1.2, params: &["t_clutch_dead", "tau_clutch"] },
    Factor { key: "vehicle_mass", label: "vehicle mass", lo: 0.9, hi: 1.1, params: &["m"] },
    // the realistic plant's timing and hardware: bus latency 0-30 ms (both
    // ways, from the 10 ms nominal), motor lag +-50 %, cone capacity and
    // clutch fill time +-30 %
    Factor { key: "bus_latency", label: "bus latency", lo: 0.0, hi: 3.0, params: &["t_cmd_delay", "t_meas_delay"] },
    Factor { key: "motor_lag", label: "motor lag", lo: 0.5, hi: 1.5, params: &["tau_isg", "tau_tm"] },
    Factor { key: "cone_capacity", label: "synchronizer cone capacity", lo: 0.7, hi: 1.3, params: &["T_sync_cone"] },
    Factor { key: "clutch_fill", label: "clutch fill time", lo: 0.7, hi: 1.3, params: &["t_clutch_fill"] },
];

/// Number of factors of a draw.
const N_FACTORS: usize = FACTORS.len();

/// The factors of draw `run` (in the order of [`FACTORS`]).
fn draw(seed: u64, run: usize) -> [f64; N_FACTORS] {
    let mut f = [0.0; N_FACTORS];
    for (j, fac) in FACTORS.iter().enumerate() {
        let k = run as u64 * FACTORS.len() as u64 + j as u64;
        f[j] = fac.lo + (fac.hi - fac.lo) * unit(splitmix64_at(seed, k));
    }
    f
}

/// Nominal values of the scaled plant parameters: the preset's value where
/// the preset sets the parameter, else the FMU's start value.
fn nominal_values(plant: &Path, preset: &[(String, ParamValue)]) -> Result<Vec<(String, f64)>, String> {
    let fmu = Fmu::load(plant).map_err(|e| format!("{}: {e}", plant.display()))?;
    let mut out = Vec::new();
    for fac in &FACTORS {
        for &p in fac.params {
            if let Some((_, ParamValue::Real(x))) = preset.iter().find(|(n, _)| n == p) {
                out.push((p.to_string(), *x));
                continue;
            }
            let v = fmu.variable(p).ok_or_else(|| format!("{}: no parameter {p}", plant.display()))?;
            let x: f64 = v
                .start
                .as_deref()
                .and_then(|s| s.trim().parse().ok())
                .ok_or_else(|| format!("{}: parameter {p} has no numeric start value", plant.display()))?;
            out.push((p.to_string(), x));
        }
    }
    Ok(out)
}

/// The plant start values of a draw.
fn overrides(nominal: &[(String, f64)], f: &[f64; N_FACTORS]) -> Vec<(String, ParamValue)> {
    let mut out = Vec::new();
    for (j, fac) in FACTORS.iter().enumerate() {
        for &p in fac.params {
            let x = nominal.iter().find(|(n, _)| n == p).expect("nominal value").1;
            out.push((p.to_string(), ParamValue::Real(x * f[j])));
        }
    }
    out
}

#[derive(Debug, Clone, Serialize)]
struct Factors {
    clutch_friction: f64,
    engine_inertia: f64,
    engine_torque_lag: f64,
    clutch_hydraulic_delay: f64,
    vehicle_mass: f64,
    bus_latency: f64,
    motor_lag: f64,
    cone_capacity: f64,
    clutch_fill: f64,
}

impl Factors {
    fn new(f: &[f64; N_FACTORS]) -> Factors {
        Factors {
            clutch_friction: f[0],
            engine_inertia: f[1],
            engine_torque_lag: f[2],
            clutch_hydraulic_delay: f[3],
            vehicle_mass: f[4],
            bus_latency: f[5],
            motor_lag: f[6],
            cone_capacity: f[7],
            clutch_fill: f[8],
        }
    }

    fn describe(&self) -> String {
        format!(
            "friction x{:.3}, J_e x{:.3}, tau_eng x{:.3}, clutch delay x{:.3}, mass x{:.3}, bus latency x{:.3}, motor lag x{:.3}, cone x{:.3}, fill x{:.3}",
            self.clutch_friction,
            self.engine_inertia,
            self.engine_torque_lag,
            self.clutch_hydraulic_delay,
            self.vehicle_mass,
            self.bus_latency,
            self.motor_lag,
            self.cone_capacity,
            self.clutch_fill
        )
    }
}

// ---------------------------------------------------------------- one run

/// Outcome of one draw with one controller.
#[derive(Debug, Clone, Serialize)]
struct RunResult {
    run: usize,
    factors: Factors,
    /// An E-to-H event started in 590..620 s.
    event_found: bool,
    complete: bool,
    t_start: Option<f64>,
    switch_time_s: Option<f64>,
    max_abs_jerk: Option<f64>,
    jerk_min: Option<f64>,
    jerk_max: Option<f64>,
    #[serde(rename = "slip_work_J")]
    slip_work_j: Option<f64>,
    max_accel: Option<f64>,
    end_reason: String,
    /// E-to-H events starting in the window.
    events_in_window: usize,
    /// Plant output n_stall at the end of the run.
    n_stall: i32,
    /// Inside the regulation's speed band (+-2 km/h, +-1 s) over 590..620 s.
    speed_band_inside: bool,
    max_speed_excess_kmh: Option<f64>,
    /// Simulation or evaluation failure.
    error: Option<String>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

impl RunResult {
    fn failed(run: usize, f: &[f64; N_FACTORS], err: String) -> RunResult {
        RunResult {
            run,
            factors: Factors::new(f),
            event_found: false,
            complete: false,
            t_start: None,
            switch_time_s: None,
            max_abs_jerk: None,
            jerk_min: None,
            jerk_max: None,
            slip_work_j: None,
            max_accel: None,
            end_reason: "simulation failed".into(),
            events_in_window: 0,
            n_stall: 0,
            speed_band_inside: false,
            max_speed_excess_kmh: None,
            error: Some(err),
        }
    }

    fn from_metrics(run: usize, f: &[f64; N_FACTORS], res: &SimResult, m: &Metrics) -> RunResult {
        let n_stall = res.record.int("n_stall").and_then(|v| v.into_iter().max()).unwrap_or(0);
        let b = &m.speed_band;
        let mut r = RunResult {
            n_stall,
            events_in_window: m.events.len(),
            speed_band_inside: b.inside_regulation_band.unwrap_or(b.inside),
            max_speed_excess_kmh: b.max_excess_kmh,
            end_reason: "no E-to-H event in 590..620 s".into(),
            error: None,
            ..RunResult::failed(run, f, String::new())
        };
        if let Some(e) = &m.paper_event {
            r.event_found = true;
            r.complete = e.complete;
            r.t_start = Some(e.t_start);
            r.switch_time_s = finite(e.switch_time_s);
            r.max_abs_jerk = finite(e.max_abs_jerk);
            r.jerk_min = finite(e.jerk_min);
            r.jerk_max = finite(e.jerk_max);
            r.slip_work_j = finite(e.slip_work_j);
            r.max_accel = finite(e.max_accel);
            r.end_reason = e.end_reason.clone();
        }
        r
    }

    fn jerk_ok(&self) -> bool {
        self.complete && self.max_abs_jerk.is_some_and(|j| j < JERK_LIMIT)
    }

    /// Incomplete, stalled or failed.
    fn problem(&self) -> bool {
        !self.complete || self.n_stall != 0 || self.error.is_some()
    }

    fn describe(&self) -> String {
        let o = |x: Option<f64>, p: usize| x.map_or("-".to_string(), |v| format!("{v:.p$}"));
        let mut s = format!(
            "{} ({}), start {} s, switch {} s, max |jerk| {} m/s^3 [{}, {}], slip work {} J, n_stall {}",
            if self.complete { "complete" } else { "INCOMPLETE" },
            self.end_reason,
            o(self.t_start, 2),
            o(self.switch_time_s, 2),
            o(self.max_abs_jerk, 2),
            o(self.jerk_min, 2),
            o(self.jerk_max, 2),
            o(self.slip_work_j, 1),
            self.n_stall
        );
        if let Some(e) = &self.error {
            s.push_str(&format!(", error: {e}"));
        }
        s
    }
}

/// Everything a run needs.
struct Setup {
    plant: PathBuf,
    cycle: Cycle,
    nominal: Vec<(String, f64)>,
    /// Start values of the plant preset, set before the draw's factors.
    preset: Vec<(String, ParamValue)>,
    seed: u64,
}

fn simulate_draw(s: &Setup, ctrl: &Path, run: usize) -> (RunResult, Option<(SimResult, Metrics)>) {
    let f = draw(s.seed, run);
    let mut params = s.preset.clone();
    params.extend(overrides(&s.nominal, &f));
    let opts = Options { plant_params: params, ..Options::default() };
    // one step beyond the window's end, so that the record holds t = 620 s
    let res = match simulate(&s.plant, ctrl, &s.cycle, T_STOP + STEP_S, &opts) {
        Ok(r) => r,
        Err(e) => return (RunResult::failed(run, &f, e), None),
    };
    match evaluate(&res.record, res.h, &res.wiring.road_load, Some((&s.cycle.time_s, &s.cycle.speed_kmh)), Some(WINDOW), Some(PAPER_EVENT_TIME_S)) {
        Ok(m) => (RunResult::from_metrics(run, &f, &res, &m), Some((res, m))),
        Err(e) => (RunResult::failed(run, &f, e), None),
    }
}

// ---------------------------------------------------------------- statistics

/// Linear interpolation between order statistics (numpy.percentile's default).
fn percentile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 1 {
        return sorted[0];
    }
    let pos = q / 100.0 * (n - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (pos - lo as f64) * (sorted[hi] - sorted[lo])
}

#[derive(Debug, Clone, Serialize)]
struct Dist {
    n: usize,
    median: Option<f64>,
    p95: Option<f64>,
    worst: Option<f64>,
    worst_run: Option<usize>,
}

fn dist(runs: &[RunResult], get: impl Fn(&RunResult) -> Option<f64>) -> Dist {
    let vals: Vec<(usize, f64)> = runs.iter().filter(|r| r.complete).filter_map(|r| get(r).map(|v| (r.run, v))).collect();
    if vals.is_empty() {
        return Dist { n: 0, median: None, p95: None, worst: None, worst_run: None };
    }
    let mut sorted: Vec<f64> = vals.iter().map(|v| v.1).collect();
    sorted.sort_by(f64::total_cmp);
    // first run with the largest value
    let (wr, wv) = vals.iter().fold(vals[0], |b, &v| if v.1 > b.1 { v } else { b });
    Dist { n: vals.len(), median: Some(percentile(&sorted, 50.0)), p95: Some(percentile(&sorted, 95.0)), worst: Some(wv), worst_run: Some(wr) }
}

#[derive(Debug, Clone, Serialize)]
struct Summary {
    runs: usize,
    completed: usize,
    /// Runs in which the engine stalled at least once (n_stall > 0).
    stalls: usize,
    jerk_below_limit: usize,
    /// Fraction of all runs that completed with max |jerk| < JERK_LIMIT.
    fraction_jerk_below_limit: f64,
    outside_speed_band: usize,
    errors: usize,
    max_abs_jerk: Dist,
    #[serde(rename = "slip_work_J")]
    slip_work_j: Dist,
    switch_time_s: Dist,
    /// Runs that did not complete, stalled or failed.
    problem_runs: Vec<usize>,
    /// Completed runs with max |jerk| >= JERK_LIMIT.
    jerk_over_limit_runs: Vec<usize>,
}

fn summarize(runs: &[RunResult]) -> Summary {
    let n = runs.len();
    let ok = runs.iter().filter(|r| r.jerk_ok()).count();
    Summary {
        runs: n,
        completed: runs.iter().filter(|r| r.complete).count(),
        stalls: runs.iter().filter(|r| r.n_stall != 0).count(),
        jerk_below_limit: ok,
        fraction_jerk_below_limit: if n == 0 { 0.0 } else { ok as f64 / n as f64 },
        outside_speed_band: runs.iter().filter(|r| r.error.is_none() && !r.speed_band_inside).count(),
        errors: runs.iter().filter(|r| r.error.is_some()).count(),
        max_abs_jerk: dist(runs, |r| r.max_abs_jerk),
        slip_work_j: dist(runs, |r| r.slip_work_j),
        switch_time_s: dist(runs, |r| r.switch_time_s),
        problem_runs: runs.iter().filter(|r| r.problem()).map(|r| r.run).collect(),
        jerk_over_limit_runs: runs.iter().filter(|r| r.complete && !r.jerk_ok()).map(|r| r.run).collect(),
    }
}

/// Per-run comparison of two controllers on the same draws.
#[derive(Debug, Clone, Serialize)]
struct PairedMetric {
    /// Runs in which both completed.
    n: usize,
    /// Runs in which the first controller has the smaller value.
    first_smaller: usize,
    /// Median over runs of 1 - first / second.
    median_reduction: Option<f64>,
    /// Smallest reduction over runs.
    min_reduction: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
struct Paired {
    first: String,
    second: String,
    max_abs_jerk: PairedMetric,
    #[serde(rename = "slip_work_J")]
    slip_work_j: PairedMetric,
    switch_time_s: PairedMetric,
}

fn paired_metric(a: &[RunResult], b: &[RunResult], get: impl Fn(&RunResult) -> Option<f64>) -> PairedMetric {
    let mut red = Vec::new();
    let mut smaller = 0;
    for (x, y) in a.iter().zip(b) {
        debug_assert_eq!(x.run, y.run);
        if let (true, true, Some(u), Some(v)) = (x.complete, y.complete, get(x), get(y)) {
            if u < v {
                smaller += 1;
            }
            if v != 0.0 {
                red.push(1.0 - u / v);
            }
        }
    }
    red.sort_by(f64::total_cmp);
    PairedMetric {
        n: red.len(),
        first_smaller: smaller,
        median_reduction: (!red.is_empty()).then(|| percentile(&red, 50.0)),
        min_reduction: red.first().copied(),
    }
}

// ---------------------------------------------------------------- document

#[derive(Serialize)]
struct FactorInfo {
    key: &'static str,
    range: [f64; 2],
    parameters: Vec<(String, f64)>,
}

#[derive(Serialize)]
struct ControllerDoc {
    name: String,
    path: String,
    summary: Summary,
    runs: Vec<RunResult>,
}

#[derive(Serialize)]
struct Document {
    tool: &'static str,
    seed: u64,
    runs: usize,
    prng: &'static str,
    t_stop_s: f64,
    window_s: [f64; 2],
    event_reference_s: f64,
    jerk_limit: f64,
    plant: String,
    cycle: String,
    /// Factor ranges and the nominal values [name, value] they scale.
    factors: Vec<FactorInfo>,
    controllers: Vec<ControllerDoc>,
    paired: Option<Paired>,
    wall_time_s: f64,
}

fn opt(x: Option<f64>, p: usize) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.p$}"))
}

fn markdown(doc: &Document) -> String {
    let mut s = String::new();
    s.push_str(&format!("Monte-Carlo of the E-to-H switch nearest 606.85 s: {} runs per controller, seed {}\n\n", doc.runs, doc.seed));
    let fl: Vec<String> = FACTORS.iter().map(|f| format!("{} x[{}, {}] ({})", f.label, f.lo, f.hi, f.params.join(", "))).collect();
    s.push_str(&format!("Factors (uniform): {}\n\n", fl.join("; ")));
    s.push_str(&format!("| controller | runs | completed | stalls | max abs jerk < {JERK_LIMIT} m/s3 | max abs jerk [m/s3] median / p95 / worst | slip work [J] median / p95 / worst | switch time [s] median / p95 / worst |\n"));
    s.push_str("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for c in &doc.controllers {
        let m = &c.summary;
        let d = |x: &Dist, p: usize| format!("{} / {} / {}", opt(x.median, p), opt(x.p95, p), opt(x.worst, p));
        s.push_str(&format!(
            "| {} | {} | {} | {} | {:.1} % | {} | {} | {} |\n",
            c.name,
            m.runs,
            m.completed,
            m.stalls,
            100.0 * m.fraction_jerk_below_limit,
            d(&m.max_abs_jerk, 2),
            d(&m.slip_work_j, 0),
            d(&m.switch_time_s, 2)
        ));
    }
    for c in &doc.controllers {
        let m = &c.summary;
        let w = |x: &Dist| x.worst_run.map_or("-".into(), |r| r.to_string());
        s.push_str(&format!(
            "\n{}: worst runs: jerk #{}, slip work #{}, switch time #{}; outside the speed band: {}; errors: {}",
            c.name,
            w(&m.max_abs_jerk),
            w(&m.slip_work_j),
            w(&m.switch_time_s),
            m.outside_speed_band,
            m.errors
        ));
        if !m.problem_runs.is_empty() {
            s.push_str(&format!("; incomplete, stalled or failed: runs {:?}", m.problem_runs));
        }
        let over = &m.jerk_over_limit_runs;
        if !over.is_empty() && over.len() <= 20 {
            s.push_str(&format!("; max |jerk| >= {JERK_LIMIT} m/s3 in runs {over:?}"));
        } else if !over.is_empty() {
            s.push_str(&format!("; max |jerk| >= {JERK_LIMIT} m/s3 in {} runs", over.len()));
        }
    }
    s.push('\n');
    if let Some(p) = &doc.paired {
        s.push_str(&format!("\nPaired ({} against {}, same draws):\n\n", p.first, p.second));
        s.push_str("| metric | runs | first smaller | median reduction | smallest reduction |\n| --- | --- | --- | --- | --- |\n");
        for (name, m) in [("max abs jerk", &p.max_abs_jerk), ("slip work", &p.slip_work_j), ("switch time", &p.switch_time_s)] {
            let pc = |x: Option<f64>| x.map_or("-".into(), |v| format!("{:.1} %", 100.0 * v));
            s.push_str(&format!("| {name} | {} | {} | {} | {} |\n", m.n, m.first_smaller, pc(m.median_reduction), pc(m.min_reduction)));
        }
    }
    s
}

// ---------------------------------------------------------------- command line

struct Args {
    runs: usize,
    seed: u64,
    controllers: Vec<PathBuf>,
    plant: PathBuf,
    out: PathBuf,
    jobs: usize,
    only: Option<usize>,
    csv: Option<PathBuf>,
    quiet: bool,
    plant_preset: String,
}

fn parse_args(argv: &[String]) -> Result<Option<Args>, String> {
    let mut a = Args {
        runs: DEFAULT_RUNS,
        seed: DEFAULT_SEED,
        controllers: Vec::new(),
        plant: default_path("dist/DhtPlant.fmu"),
        out: PathBuf::from("results/montecarlo.json"),
        jobs: 2,
        only: None,
        csv: None,
        quiet: false,
        plant_preset: "realistic".to_string(),
    };
    let mut it = argv.iter();
    while let Some(arg) = it.next() {
        let (key, inline) = match arg.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k, Some(v.to_string())),
            _ => (arg.as_str(), None),
        };
        let mut value = |name: &str| -> Result<String, String> { inline.clone().or_else(|| it.next().cloned()).ok_or_else(|| format!("{name} needs a value")) };
        let num =
            |name: &str, v: String| -> Result<u64, String> { v.trim().parse::<u64>().map_err(|_| format!("{name} {v:?}: expected a non-negative integer")) };
        match key {
            "-h" | "--help" => return Ok(None),
            "--runs" => a.runs = num(key, value(key)?)? as usize,
            "--seed" => a.seed = num(key, value(key)?)?,
            "--jobs" => a.jobs = num(key, value(key)?)? as usize,
            "--only" => a.only = Some(num(key, value(key)?)? as usize),
            "--controller" => a.controllers.push(PathBuf::from(value(key)?)),
            "--plant" => a.plant = PathBuf::from(value(key)?),
            "--plant-preset" => a.plant_preset = value(key)?,
            "--out" => a.out = PathBuf::from(value(key)?),
            "--csv" => a.csv = Some(PathBuf::from(value(key)?)),
            "-q" | "--quiet" => a.quiet = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    if a.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    if a.jobs == 0 {
        return Err("--jobs must be at least 1".into());
    }
    if a.csv.is_some() && a.only.is_none() {
        return Err("--csv needs --only".into());
    }
    if a.controllers.is_empty() {
        a.controllers = vec![default_path("dist/DhtCoordinatedController.fmu"), default_path("dist/DhtBaselineController.fmu")];
    }
    for p in a.controllers.iter().chain([&a.plant]) {
        if !p.exists() {
            return Err(format!("{} not found (package the FMUs: cargo run --release -p packaging)", p.display()));
        }
    }
    Ok(Some(a))
}

fn stem(p: &Path) -> String {
    p.file_stem().and_then(|s| s.to_str()).unwrap_or("controller").to_string()
}

/// `--only I`: one draw in detail.
fn only(a: &Args, s: &Setup, run: usize) -> Result<(), String> {
    let f = Factors::new(&draw(s.seed, run));
    println!("draw {run} of seed {}: {}", s.seed, f.describe());
    for (name, value) in overrides(&s.nominal, &draw(s.seed, run)) {
        let nom = s.nominal.iter().find(|(n, _)| *n == name).map_or(f64::NAN, |x| x.1);
        if let ParamValue::Real(x) = value {
            println!("  {name} = {x:.6} (nominal {nom})");
        }
    }
    for c in &a.controllers {
        let name = stem(c);
        let (r, detail) = simulate_draw(s, c, run);
        println!("{name}: {}", r.describe());
        if let Some((res, m)) = detail {
            println!("{}", format_run_summary(&name, &m, Some(res.elapsed_s)));
            if let Some(e) = &m.paper_event {
                let st: Vec<String> = e.stage_times.iter().map(|(k, v)| format!("mode {k} at {v:.2} s")).collect();
                println!("  stages: {}; max |jerk| at {:.2} s", st.join(", "), e.t_max_abs_jerk);
            }
            if let Some(dir) = &a.csv {
                let p = dir.join(format!("{name}_run{run}.csv"));
                write_csv(&res.record, &p, &[], None).map_err(|e| format!("{}: {e}", p.display()))?;
                println!("  recording in {}", p.display());
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let a = match parse_args(&argv) {
        Ok(Some(a)) => a,
        Ok(None) => {
            print!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("dht-montecarlo: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&a) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("dht-montecarlo: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(a: &Args) -> Result<bool, String> {
    let preset = plant_preset(&a.plant_preset)?;
    let setup = Setup { plant: a.plant.clone(), cycle: load_wltc(None)?, nominal: nominal_values(&a.plant, &preset)?, preset, seed: a.seed };
    if let Some(i) = a.only {
        only(a, &setup, i)?;
        return Ok(true);
    }
    let t0 = std::time::Instant::now();
    let results = simulate_all(a, &setup, t0);
    let doc = document(a, &setup, &results, t0);
    write_json(&doc, &a.out).map_err(|e| format!("{}: {e}", a.out.display()))?;
    print!("{}", markdown(&doc));
    if !a.quiet {
        eprintln!("dht-montecarlo: {} simulations in {:.1} s; results in {}", results.len(), doc.wall_time_s, a.out.display());
    }
    let errors: usize = doc.controllers.iter().map(|c| c.summary.errors).sum();
    Ok(errors == 0)
}

/// Every draw with every controller on `a.jobs` threads, progress on
/// stderr: the results by job (job j is draw j / nc with controller j % nc).
fn simulate_all(a: &Args, setup: &Setup, t0: std::time::Instant) -> Vec<RunResult> {
    let nc = a.controllers.len();
    let total = a.runs * nc;
    // job j: draw j / nc with controller j % nc; results indexed by job
    let results: Mutex<Vec<Option<RunResult>>> = Mutex::new(vec![None; total]);
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let names: Vec<String> = a.controllers.iter().map(|c| stem(c)).collect();
    let warned: Vec<AtomicBool> = (0..nc).map(|_| AtomicBool::new(false)).collect();
    std::thread::scope(|sc| {
        for _ in 0..a.jobs.min(total) {
            sc.spawn(|| loop {
                let j = next.fetch_add(1, Ordering::Relaxed);
                if j >= total {
                    break;
                }
                let (run, c) = (j / nc, j % nc);
                let (r, _) = simulate_draw(setup, &a.controllers[c], run);
                let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                // every problem run, and the first jerk excess of each controller
                let first_excess = r.complete && !r.jerk_ok() && !warned[c].swap(true, Ordering::Relaxed);
                let notable = r.problem() || first_excess;
                if !a.quiet && (notable || k.is_multiple_of(20) || k == total) {
                    eprintln!(
                        "[{k:>4}/{total}] {:.0} s  {} run {run}: {}{}",
                        t0.elapsed().as_secs_f64(),
                        names[c],
                        r.describe(),
                        if notable { format!("; factors: {}", r.factors.describe()) } else { String::new() }
                    );
                }
                results.lock().unwrap_or_else(|e| e.into_inner())[j] = Some(r);
            });
        }
    });
    results.into_inner().unwrap_or_else(|e| e.into_inner()).into_iter().map(|r| r.expect("every job ran")).collect()
}

/// The results document: the set-up, each controller's runs and summary,
/// and the paired comparison of two controllers.
fn document(a: &Args, setup: &Setup, results: &[RunResult], t0: std::time::Instant) -> Document {
    let nc = a.controllers.len();
    let names: Vec<String> = a.controllers.iter().map(|c| stem(c)).collect();
    let per: Vec<Vec<RunResult>> = (0..nc).map(|c| results.iter().skip(c).step_by(nc).cloned().collect()).collect();
    let controllers: Vec<ControllerDoc> = per
        .iter()
        .zip(&a.controllers)
        .map(|(runs, p)| ControllerDoc {
            name: stem(p),
            path: std::path::absolute(p).unwrap_or_else(|_| p.clone()).display().to_string(),
            summary: summarize(runs),
            runs: runs.clone(),
        })
        .collect();
    let paired = (nc == 2).then(|| Paired {
        first: names[0].clone(),
        second: names[1].clone(),
        max_abs_jerk: paired_metric(&per[0], &per[1], |r| r.max_abs_jerk),
        slip_work_j: paired_metric(&per[0], &per[1], |r| r.slip_work_j),
        switch_time_s: paired_metric(&per[0], &per[1], |r| r.switch_time_s),
    });
    Document {
        tool: concat!("dht-montecarlo ", env!("CARGO_PKG_VERSION")),
        seed: a.seed,
        runs: a.runs,
        prng: "splitmix64; run i uses outputs 9i..9i+8 of the stream of the seed, in the order of `factors`",
        t_stop_s: T_STOP,
        window_s: [WINDOW.0, WINDOW.1],
        event_reference_s: PAPER_EVENT_TIME_S,
        jerk_limit: JERK_LIMIT,
        plant: std::path::absolute(&a.plant).unwrap_or_else(|_| a.plant.clone()).display().to_string(),
        cycle: setup.cycle.source.clone(),
        factors: FACTORS
            .iter()
            .map(|f| FactorInfo {
                key: f.key,
                range: [f.lo, f.hi],
                parameters: f.params.iter().map(|p| (p.to_string(), setup.nominal.iter().find(|(n, _)| n == p).expect("nominal").1)).collect(),
            })
            .collect(),
        controllers,
        paired,
        wall_time_s: t0.elapsed().as_secs_f64(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_reference_values() {
        // the first outputs of splitmix64 seeded with 1234567 (the reference
        // implementation's next(): state += gamma; return mix(state))
        let mut state: u64 = 1234567;
        for k in 0..5 {
            state = state.wrapping_add(GAMMA);
            assert_eq!(splitmix64_at(1234567, k), mix(state));
        }
        assert_eq!(splitmix64_at(1234567, 0), 6457827717110365317);
        assert_eq!(splitmix64_at(1234567, 1), 3203168211198807973);
    }

    #[test]
    fn draws_are_in_range_and_indexed_by_run() {
        for run in 0..1000 {
            let f = draw(7, run);
            for (x, fac) in f.iter().zip(&FACTORS) {
                assert!(*x >= fac.lo && *x < fac.hi);
            }
            assert_eq!(f, draw(7, run));
        }
        assert_ne!(draw(7, 0), draw(7, 1));
        assert_ne!(draw(7, 0), draw(8, 0));
    }

    #[test]
    fn percentile_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile(&v, 50.0), 2.5);
        assert!((percentile(&v, 95.0) - 3.85).abs() < 1e-12);
        assert_eq!(percentile(&v, 100.0), 4.0);
        assert_eq!(percentile(&[5.0], 95.0), 5.0);
    }
}
