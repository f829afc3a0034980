//! What `dht-master run` writes besides the metrics, with the packaged
//! FMUs: the provenance block of the metrics JSON (FMU files and SHA-256,
//! the start values set with their sources, command line, version, cycle
//! and its checksums, exchange order, step size) in the keys of the
//! harness's, the CSV's comment header (provenance, units of the columns),
//! and `--controller-params NAME|FILE`: the shipped profiles load by name
//! and change the run, `--controller-param` wins over the file, and a file
//! or name that does not fit stops the command with status 2 before
//! anything is written.

use host::packaged_fmu;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dht-run-outputs-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `dht-master run` over 590..620 s (the paper's event) into `out`, stem `r`.
fn dht_master(args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dht-master"))
        .arg("run")
        .arg("--plant")
        .arg(packaged_fmu("DhtPlant"))
        .arg("--controller")
        .arg(packaged_fmu("DhtCoordinatedController"))
        .args(["--window", "590:620", "--quiet", "--name", "r", "--out"])
        .arg(out)
        .args(args)
        .output()
        .expect("start dht-master")
}

fn metrics(out: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(out.join("r.metrics.json")).unwrap()).unwrap()
}

fn sha256_of(p: &Path) -> String {
    master::sha256::sha256_hex(&std::fs::read(p).unwrap())
}

#[test]
fn metrics_hold_the_provenance_block() {
    let dir = temp_dir("prov");
    let out = dir.join("out");
    let o = dht_master(
        &["--plant-params", "ideal", "--plant-param", "m=2000", "--controller-param", "n_in_crank=900", "--jacobi"],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = metrics(&out);
    let p = &m["provenance"];
    // the harness's keys (dht_harness.provenance.collect)
    for k in [
        "created_utc",
        "host",
        "command",
        "argv",
        "working_directory",
        "versions",
        "fmus",
        "cycle",
        "experiment",
        "warnings",
    ] {
        assert!(p.get(k).is_some(), "provenance has no {k}: {p}");
    }
    let created = p["created_utc"].as_str().unwrap();
    assert!(created.len() == 20 && created.ends_with('Z') && created.as_bytes()[10] == b'T', "{created}");
    assert_eq!(p["versions"]["dht-master"], env!("CARGO_PKG_VERSION"));
    let cmd = p["command"].as_str().unwrap();
    assert!(
        cmd.starts_with("dht-master run --plant ") && cmd.contains("--plant-params ideal") && cmd.ends_with("--jacobi"),
        "{cmd}"
    );
    assert_eq!(p["argv"].as_array().unwrap().last().unwrap(), "--jacobi");
    for (role, id) in [("plant", "DhtPlant"), ("controller", "DhtCoordinatedController")] {
        let f = &p["fmus"][role];
        let fmu = packaged_fmu(id);
        assert_eq!(f["file"], std::path::absolute(&fmu).unwrap().display().to_string());
        assert_eq!(f["sha256"], sha256_of(&fmu), "{role}");
        assert_eq!(f["model_name"], id);
        assert!(f["guid"].as_str().unwrap().starts_with('{'), "{role}: {f}");
        assert!(f["generation_tool"].as_str().unwrap().starts_with("dht fmi-layer"), "{role}: {f}");
    }
    let sv = &p["fmus"]["plant"]["start_values"];
    assert_eq!(sv["m"]["value"], 2000);
    assert_eq!(sv["m"]["unit"], "kg");
    assert_eq!(sv["m"]["source"], "--plant-param");
    assert!(sv["m"]["default"].as_f64().unwrap() != 2000.0);
    // the ideal preset's values that differ from the FMU's defaults, from the file
    let from_file: Vec<_> =
        sv.as_object().unwrap().iter().filter(|(_, v)| v["source"] == "--plant-params ideal").collect();
    assert!(!from_file.is_empty(), "{sv}");
    for (n, v) in &from_file {
        let same = match (v["value"].as_f64(), v["default"].as_f64()) {
            (Some(a), Some(b)) => a == b,
            _ => v["value"] == v["default"],
        };
        assert!(!same, "{n}: a value equal to the default is listed: {v}");
    }
    let c = &p["fmus"]["controller"]["start_values"]["n_in_crank"];
    assert_eq!(
        (c["value"].as_i64(), c["unit"].as_str(), c["source"].as_str()),
        (Some(900), Some("rpm"), Some("--controller-param"))
    );
    let cy = &p["cycle"];
    assert_eq!(cy["name"], "WLTC class 3b");
    assert_eq!(cy["is_wltc_class3b"], true);
    assert_eq!(cy["samples"], 1801);
    let source = Path::new(cy["source"].as_str().unwrap());
    assert_eq!(cy["file_sha256"], sha256_of(source));
    assert_eq!(cy["values_sha256"].as_str().unwrap().len(), 64);
    let e = &p["experiment"];
    assert_eq!(e["step_size_s"], 0.01);
    assert_eq!(e["window_s"], serde_json::json!([590.0, 620.0]));
    assert_eq!(e["exchange"], "Jacobi (both FMUs on the previous step's values)");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn csv_header_holds_provenance_and_units() {
    let dir = temp_dir("csv");
    let out = dir.join("out");
    let o = dht_master(&["--plant-param", "m=2000"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("r.csv")).unwrap();
    let comments: Vec<&str> = text.lines().take_while(|l| l.starts_with('#')).collect();
    let header = text.lines().nth(comments.len()).unwrap();
    assert!(
        comments[0].starts_with(
            "# dht-master result: DhtCoordinatedController (DhtCoordinatedController.fmu) with \
            DhtPlant.fmu on WLTC class 3b"
        ),
        "{}",
        comments[0]
    );
    let has = |prefix: &str| comments.iter().any(|l| l.starts_with(prefix));
    for prefix in [
        "# created: ",
        "# command: dht-master run ",
        "# versions: dht-master ",
        "# plant: DhtPlant.fmu (DhtPlant, guid ",
        "# controller: ",
        "# cycle: WLTC class 3b (1801 samples, 0..1800 s, sha256 of the samples ",
        "# experiment: start_time_s 0.0, ",
    ] {
        assert!(has(prefix), "no line {prefix:?} in\n{}", comments.join("\n"));
    }
    assert!(
        comments
            .iter()
            .any(|l| l.starts_with("#   plant.m = 2000 kg (FMU default ") && l.ends_with(", from --plant-param)")),
        "{}",
        comments.join("\n")
    );
    let sha = sha256_of(&packaged_fmu("DhtPlant"));
    assert!(comments.iter().any(|l| l.contains(&format!("sha256 {sha}"))));
    // the units line, last before the header: one field per column
    let units = comments.last().unwrap().strip_prefix("# units: ").expect("the last comment line is the units");
    let (u, h): (Vec<&str>, Vec<&str>) = (units.split(',').collect(), header.split(',').collect());
    assert_eq!(u.len(), h.len());
    let unit = |c: &str| u[h.iter().position(|x| *x == c).unwrap_or_else(|| panic!("no column {c}"))];
    assert_eq!(
        (h[0], unit("time"), unit("v_target"), unit("v_veh"), unit("T_eng"), unit("E_slip")),
        ("time", "s", "m/s", "m/s", "N.m", "J")
    );
    // the rows follow: the first at the window's start
    assert!(text.lines().nth(comments.len() + 1).unwrap().starts_with("590.000,"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn controller_profiles_load_by_name_and_change_the_run() {
    let dir = temp_dir("profiles");
    let base = dht_master(&[], &dir.join("default"));
    assert!(base.status.success(), "{}", String::from_utf8_lossy(&base.stderr));
    let o = dht_master(&["--controller-params", "DhtCoordinatedController-paper"], &dir.join("paper"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (m0, m) = (metrics(&dir.join("default")), metrics(&dir.join("paper")));
    let p = &m["controller_preset"];
    assert_eq!(p["name"], "DhtCoordinatedController-paper");
    let file = Path::new(p["file"].as_str().unwrap());
    assert!(file.ends_with("DhtCoordinatedController-paper.ssv"), "{}", file.display());
    assert_eq!(p["sha256"], sha256_of(file));
    let values = p["values"].as_object().unwrap();
    assert!(!values.is_empty());
    assert!(m0["controller_preset"].is_null() && m0.get("controller_preset").is_some());
    let sv = &m["provenance"]["fmus"]["controller"]["start_values"];
    assert!(
        sv.as_object().unwrap().values().all(|v| v["source"] == "--controller-params DhtCoordinatedController-paper"),
        "{sv}"
    );
    // the values reach the controller: the paper's event runs differently
    assert_ne!(m0["paper_event"]["max_abs_jerk"], m["paper_event"]["max_abs_jerk"]);
    // an explicit value wins over the file's
    let (name, v) = values.iter().find(|(_, v)| v.is_f64()).expect("a Real in the profile");
    let other = v.as_f64().unwrap() * 1.1;
    let arg = format!("{name}={other}");
    let o = dht_master(
        &["--controller-params", "DhtCoordinatedController-paper", "--controller-param", &arg],
        &dir.join("both"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = &metrics(&dir.join("both"))["provenance"]["fmus"]["controller"]["start_values"][name.as_str()];
    assert_eq!((s["value"].as_f64(), s["source"].as_str()), (Some(other), Some("--controller-param")));
    // by path, the same file
    let o = dht_master(&["--controller-params", file.to_str().unwrap()], &dir.join("path"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(metrics(&dir.join("path"))["controller_preset"]["sha256"], p["sha256"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_controller_parameter_files_stop_the_command_before_the_run() {
    let dir = temp_dir("bad");
    std::fs::write(dir.join("broken.ssv"), "<ssv:ParameterSet").unwrap();
    let wrong = "<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
        version=\"1.0\" name=\"w\"><ssv:Parameters><ssv:Parameter name=\"m\"><ssv:Real \
            value=\"1500\"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>";
    std::fs::write(dir.join("plant.ssv"), wrong).unwrap();
    let broken = dir.join("broken.ssv").display().to_string();
    let plant_file = dir.join("plant.ssv").display().to_string();
    for (arg, msg) in [
        (
            "DhtCoordinatedController-nope",
            "--controller-params 'DhtCoordinatedController-nope': no such file, and not the name of a shipped preset (",
        ),
        (broken.as_str(), "not well-formed XML"),
        (plant_file.as_str(), "'m' is not a variable of the controller"),
        ("realistic", "is not a variable of the controller"),
    ] {
        let out = dir.join("out");
        let o = dht_master(&["--controller-params", arg], &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{arg}: {err}");
        assert!(err.starts_with("dht-master: error: ") && err.contains(msg), "{arg}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{arg}: not one line: {err}");
        assert!(!out.exists(), "{arg}: something was written");
    }
    let o = dht_master(&["--controller-params"], &dir.join("out"));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--controller-params needs a value"));
    std::fs::remove_dir_all(&dir).ok();
}
