//! Robustness of the E-to-H switch at 606.85 s against plant parameter
//! spread: `dht-montecarlo` (the binary of this package) with 100 seeded
//! draws per controller through the packaged FMUs (method in
//! master/MONTECARLO.md; the realistic plant, with its bus latency, motor
//! lag, cone capacity and fill time in the spread). Requirement for the
//! coordinated controller, which keeps its nominal calibration: the engine
//! never stalls, at least 97 % of the switches complete (the others abort
//! to electric drive), and in at least 97 % of the paired draws it
//! completes with a smaller max |jerk| than the baseline's; the share
//! below the paper's vehicle-test 7.54 m/s^3 is reported. The baseline
//! must complete without stalls; its jerk distribution is only reported.

use dht_host::packaged_fmu;
use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

const RUNS: usize = 100;
const SEED: u64 = 2026;
/// Shares of the draws in which the coordinated switch completes, and in
/// which it completes with a smaller max |jerk| than the baseline's.
const MIN_FRACTION_COMPLETE: f64 = 0.97;
const MIN_FRACTION_BELOW_BASELINE: f64 = 0.97;
/// The paper's vehicle test (Table 3) [m/s^3], reported.
const VEHICLE_TEST_JERK: f64 = 7.54;

fn f(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |x| format!("{x:.3}"))
}

/// One run of the document, for failure messages.
fn describe(run: &Value) -> String {
    format!(
        "run {}: factors {}; complete {}, {}, start {} s, switch {} s, max |jerk| {} m/s^3, slip work {} J, n_stall {}{}",
        run["run"],
        run["factors"],
        run["complete"],
        run["end_reason"].as_str().unwrap_or("-"),
        f(&run["t_start"]),
        f(&run["switch_time_s"]),
        f(&run["max_abs_jerk"]),
        f(&run["slip_work_J"]),
        run["n_stall"],
        run["error"].as_str().map_or(String::new(), |e| format!(", error: {e}"))
    )
}

fn runs_where(c: &Value, pred: impl Fn(&Value) -> bool) -> Vec<&Value> {
    c["runs"].as_array().expect("runs").iter().filter(|r| pred(r)).collect()
}

fn listing(runs: &[&Value]) -> String {
    runs.iter().map(|r| format!("\n  {}", describe(r))).collect()
}

fn count(c: &Value, key: &str) -> usize {
    c["summary"][key].as_u64().unwrap_or_else(|| panic!("summary.{key}")) as usize
}

/// The document of one Monte-Carlo run of both controllers (run once,
/// shared by the tests of this file).
fn document() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| {
        let out: PathBuf = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("montecarlo-test.json");
        let o = Command::new(env!("CARGO_BIN_EXE_dht-montecarlo"))
            .args(["--runs", &RUNS.to_string(), "--seed", &SEED.to_string(), "--jobs", "2", "--plant"])
            .arg(packaged_fmu("DhtPlant"))
            .arg("--controller")
            .arg(packaged_fmu("DhtCoordinatedController"))
            .arg("--controller")
            .arg(packaged_fmu("DhtBaselineController"))
            .arg("--out")
            .arg(&out)
            .output()
            .expect("run dht-montecarlo");
        println!("{}", String::from_utf8_lossy(&o.stdout));
        eprintln!("{}", String::from_utf8_lossy(&o.stderr));
        assert!(o.status.success(), "dht-montecarlo failed: {}", o.status);
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).expect("read the document")).expect("JSON");
        assert_eq!(doc["runs"].as_u64(), Some(RUNS as u64));
        let ctrls = doc["controllers"].as_array().expect("controllers");
        assert_eq!(ctrls.len(), 2);
        assert_eq!(ctrls[0]["name"], "DhtCoordinatedController");
        assert_eq!(ctrls[1]["name"], "DhtBaselineController");
        for ctrl in ctrls {
            assert_eq!(count(ctrl, "runs"), RUNS);
            let errs = runs_where(ctrl, |r| !r["error"].is_null());
            assert!(errs.is_empty(), "{}: simulation errors:{}", ctrl["name"], listing(&errs));
        }
        // the same draws for both controllers
        for (x, y) in ctrls[0]["runs"].as_array().unwrap().iter().zip(ctrls[1]["runs"].as_array().unwrap()) {
            assert_eq!(x["run"], y["run"]);
            assert_eq!(x["factors"], y["factors"]);
        }
        doc
    })
}

/// Coordinated controller: no stall, the switch completes in at least
/// MIN_FRACTION_COMPLETE of the draws and has a smaller max |jerk| than the
/// baseline's on the same draw in at least MIN_FRACTION_BELOW_BASELINE; the
/// share under the paper's vehicle test is reported.
#[test]
fn coordinated_robust_to_parameter_spread() {
    let doc = document();
    let (c, b) = (&doc["controllers"][0], &doc["controllers"][1]);
    let name = "DhtCoordinatedController";
    let mut failures = Vec::new();
    let stalled = runs_where(c, |r| r["n_stall"].as_i64() != Some(0));
    if !stalled.is_empty() {
        failures.push(format!("{name}: the engine stalled in {} runs:{}", stalled.len(), listing(&stalled)));
    }
    let incomplete = runs_where(c, |r| r["complete"] != true);
    let frac_complete = 1.0 - incomplete.len() as f64 / RUNS as f64;
    println!("{name}: {} of {RUNS} switches complete (the others aborted to electric drive):{}", RUNS - incomplete.len(), listing(&incomplete));
    if frac_complete < MIN_FRACTION_COMPLETE {
        failures.push(format!("{name}: only {:.0} % of the switches complete (required {:.0} %)", 100.0 * frac_complete, 100.0 * MIN_FRACTION_COMPLETE));
    }
    // paired: a draw counts when the coordinated switch completed with a
    // smaller max |jerk| than the baseline's on the same draw
    let (cr, br) = (c["runs"].as_array().unwrap(), b["runs"].as_array().unwrap());
    let jerk = |r: &Value| if r["complete"] == true { r["max_abs_jerk"].as_f64() } else { None };
    let below = cr.iter().zip(br).filter(|(x, y)| matches!((jerk(x), jerk(y)), (Some(a), Some(b)) if a < b)).count();
    let under_test = cr.iter().filter(|x| jerk(x).is_some_and(|j| j < VEHICLE_TEST_JERK)).count();
    let frac_below = below as f64 / RUNS as f64;
    println!(
        "{name}: max |jerk| below the baseline's in {below} of {RUNS} paired draws ({:.0} %), below the paper's vehicle-test 7.54 m/s^3 in {under_test} ({:.0} %)",
        100.0 * frac_below,
        100.0 * under_test as f64 / RUNS as f64
    );
    if frac_below < MIN_FRACTION_BELOW_BASELINE {
        failures.push(format!(
            "{name}: below the baseline in only {:.0} % of the paired draws (required {:.0} %)",
            100.0 * frac_below,
            100.0 * MIN_FRACTION_BELOW_BASELINE
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Baseline: completes without stalls over the same draws; its jerk
/// distribution is only reported.
#[test]
fn baseline_completes_under_parameter_spread() {
    let b = &document()["controllers"][1];
    let name = "DhtBaselineController";
    let incomplete = runs_where(b, |r| r["complete"] != true);
    assert!(incomplete.is_empty(), "{name}: {} of {RUNS} switches incomplete:{}", incomplete.len(), listing(&incomplete));
    let stalled = runs_where(b, |r| r["n_stall"].as_i64() != Some(0));
    assert!(stalled.is_empty(), "{name}: the engine stalled in {} runs:{}", stalled.len(), listing(&stalled));
    println!(
        "{name}: max |jerk| median {} / p95 {} / worst {} m/s^3",
        f(&b["summary"]["max_abs_jerk"]["median"]),
        f(&b["summary"]["max_abs_jerk"]["p95"]),
        f(&b["summary"]["max_abs_jerk"]["worst"])
    );
}

/// The draws are a function of seed and run number: a shorter run with the
/// same seed reproduces the first draws (and their metrics) exactly.
#[test]
fn draws_do_not_depend_on_run_count_or_threads() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let ctrl = packaged_fmu("DhtCoordinatedController");
    let plant = packaged_fmu("DhtPlant");
    let mut docs = Vec::new();
    for (runs, jobs) in [(3, "1"), (4, "2")] {
        let out = dir.join(format!("montecarlo-prefix-{runs}.json"));
        let o = Command::new(env!("CARGO_BIN_EXE_dht-montecarlo"))
            .args(["--quiet", "--runs", &runs.to_string(), "--seed", "99", "--jobs", jobs, "--plant"])
            .arg(&plant)
            .arg("--controller")
            .arg(&ctrl)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("run dht-montecarlo");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        docs.push(doc["controllers"][0]["runs"].as_array().unwrap().clone());
    }
    assert_eq!(docs[0].len(), 3);
    assert_eq!(docs[0][..], docs[1][..3]);
}
