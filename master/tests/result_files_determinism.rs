//! Two runs of the whole WLTC class 3b through the `dht-master` command
//! write identical result files: the CSV byte for byte, the metrics JSON
//! equal except for the wall-clock timings it reports.

use std::path::{Path, PathBuf};
use std::process::Command;

fn run(out: &Path, controller: &Path, plant: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_dht-master"))
        .args(["run", "--quiet", "--name", "run", "--out"])
        .arg(out)
        .arg("--plant")
        .arg(plant)
        .arg("--controller")
        .arg(controller)
        .status()
        .expect("start dht-master");
    assert!(status.success(), "dht-master run failed");
}

/// The metrics JSON without the keys that hold wall-clock timings.
fn without_timings(v: serde_json::Value) -> serde_json::Value {
    match v {
        serde_json::Value::Object(m) => serde_json::Value::Object(
            m.into_iter()
                .filter(|(k, _)| !(k.contains("wall") || k.contains("elapsed") || k.contains("setup_s")))
                .map(|(k, v)| (k, without_timings(v)))
                .collect(),
        ),
        serde_json::Value::Array(a) => serde_json::Value::Array(a.into_iter().map(without_timings).collect()),
        other => other,
    }
}

#[test]
fn two_whole_cycle_runs_write_identical_result_files() {
    let plant = dht_host::packaged_fmu("DhtPlant");
    for id in ["DhtCoordinatedController", "DhtBaselineController"] {
        let controller = dht_host::packaged_fmu(id);
        let base: PathBuf = std::env::temp_dir().join(format!("dht-determinism-{}-{id}", std::process::id()));
        let (a, b) = (base.join("a"), base.join("b"));
        run(&a, &controller, &plant);
        run(&b, &controller, &plant);
        let csv_a = std::fs::read(a.join("run.csv")).unwrap();
        let csv_b = std::fs::read(b.join("run.csv")).unwrap();
        assert!(csv_a.len() > 1_000_000, "{id}: CSV of {} bytes is too short for the whole cycle", csv_a.len());
        assert!(csv_a == csv_b, "{id}: the two result CSVs differ");
        let json = |p: &Path| -> serde_json::Value { without_timings(serde_json::from_slice(&std::fs::read(p.join("run.metrics.json")).unwrap()).unwrap()) };
        let (ja, jb) = (json(&a), json(&b));
        assert!(ja.get("events").is_some() || ja.get("summary").is_some(), "{id}: metrics JSON has no events");
        assert_eq!(ja, jb, "{id}: the two metrics files differ beyond their timings");
        std::fs::remove_dir_all(&base).ok();
    }
}
