//! Two runs of the whole WLTC class 3b through the `dht-master` command
//! write identical result files: the CSV byte for byte but for its one
//! `# created: <time> on <host>` line, the metrics JSON equal except for
//! the wall-clock timings it reports and the provenance's `created_utc`.
//! Both runs write into the same folder (the first set moved aside), so
//! that their command lines, recorded in the provenance, are the same.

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

/// The CSV without its `# created: ` line (which must be there, once, among
/// the comment lines at the top).
fn without_created_line(csv: &[u8]) -> Vec<u8> {
    let text = std::str::from_utf8(csv).expect("UTF-8 CSV");
    let head: Vec<&str> = text.lines().take_while(|l| l.starts_with('#')).collect();
    assert_eq!(
        head.iter().filter(|l| l.starts_with("# created: ")).count(),
        1,
        "one created line in the header: {head:?}"
    );
    let mut out = Vec::with_capacity(csv.len());
    for line in text.split_inclusive('\n') {
        if !line.starts_with("# created: ") {
            out.extend_from_slice(line.as_bytes());
        }
    }
    assert_eq!(out.len() + text.split_inclusive('\n').find(|l| l.starts_with("# created: ")).unwrap().len(), csv.len());
    out
}

/// The metrics JSON without the keys that hold wall-clock timings and the
/// provenance's creation time (which must be there).
fn without_clock(mut v: serde_json::Value) -> serde_json::Value {
    let prov = v.get_mut("provenance").and_then(|p| p.as_object_mut()).expect("a provenance block");
    assert!(prov.remove("created_utc").is_some_and(|c| c.is_string()), "provenance.created_utc");
    without_timings(v)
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
    let plant = host::packaged_fmu("DhtPlant");
    for id in ["DhtCoordinatedController", "DhtBaselineController"] {
        let controller = host::packaged_fmu(id);
        let base: PathBuf = std::env::temp_dir().join(format!("dht-determinism-{}-{id}", std::process::id()));
        let (out, a, b) = (base.join("out"), base.join("a"), base.join("b"));
        let _ = std::fs::remove_dir_all(&base);
        run(&out, &controller, &plant);
        std::fs::create_dir_all(&base).unwrap();
        std::fs::rename(&out, &a).unwrap();
        run(&out, &controller, &plant);
        std::fs::rename(&out, &b).unwrap();
        let csv_a = without_created_line(&std::fs::read(a.join("run.csv")).unwrap());
        let csv_b = without_created_line(&std::fs::read(b.join("run.csv")).unwrap());
        assert!(csv_a.len() > 1_000_000, "{id}: CSV of {} bytes is too short for the whole cycle", csv_a.len());
        assert!(csv_a == csv_b, "{id}: the two result CSVs differ");
        let json = |p: &Path| -> serde_json::Value {
            without_clock(serde_json::from_slice(&std::fs::read(p.join("run.metrics.json")).unwrap()).unwrap())
        };
        let (ja, jb) = (json(&a), json(&b));
        assert!(ja.get("events").is_some() || ja.get("summary").is_some(), "{id}: metrics JSON has no events");
        assert_eq!(ja, jb, "{id}: the two metrics files differ beyond their timings");
        std::fs::remove_dir_all(&base).ok();
    }
}
