//! `dht-master run --plant-params FILE_OR_NAME` with the packaged plant:
//! the values of an SSP parameter-value file reach the FMU as start values
//! before initialization, explicit `--plant-param` values win, the run's
//! metrics JSON records the file and its SHA-256, the packaging tool's
//! presets load by name, and a file that does not fit the plant's
//! modelDescription stops the command with status 2 before any run.

use host::packaged_fmu;
use master::cosim::{Cosim, ParamValue};
use master::ssv;
use master::Options;
use std::path::{Path, PathBuf};
use std::process::Command;

const HEAD: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet \
    xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" \
        name=\"handmade\">\n  <ssv:Parameters>\n";
const TAIL: &str = "  </ssv:Parameters>\n</ssv:ParameterSet>\n";

fn doc(params: &[(&str, &str, &str)]) -> String {
    let mut s = HEAD.to_string();
    for (n, t, v) in params {
        s.push_str(&format!("    <ssv:Parameter name=\"{n}\"><ssv:{t} value=\"{v}\"/></ssv:Parameter>\n"));
    }
    s + TAIL
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dht-plant-params-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dht_master(args: &[&str], plant: &Path, out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dht-master"))
        .arg("run")
        .arg("--plant")
        .arg(plant)
        .arg("--controller")
        .arg(packaged_fmu("DhtCoordinatedController"))
        .args(["--window", "0:1", "--no-csv", "--quiet", "--name", "r", "--out"])
        .arg(out)
        .args(args)
        .output()
        .expect("start dht-master")
}

#[test]
fn file_values_reach_the_fmu_and_overrides_win() {
    let plant = packaged_fmu("DhtPlant");
    let dir = temp_dir("apply");
    let file = dir.join("handmade.ssv");
    std::fs::write(&file, doc(&[("m", "Real", "2100.0"), ("tau_tm", "Real", "0.025"), ("sync_start", "Integer", "2")]))
        .unwrap();
    let preset = ssv::load(file.to_str().unwrap(), &plant).unwrap();
    assert_eq!(preset.name, "handmade");
    assert_eq!(preset.sha256, master::sha256::sha256_hex(&std::fs::read(&file).unwrap()));
    let expect = |n: &str, v: ParamValue| (n.to_string(), v);
    assert_eq!(
        preset.values,
        [
            expect("m", ParamValue::Real(2100.0)),
            expect("tau_tm", ParamValue::Real(0.025)),
            expect("sync_start", ParamValue::Int(2))
        ]
    );
    // the merged start values as `run` sets them, read back from the initialized plant
    let overrides = vec![expect("tau_tm", ParamValue::Real(0.03))];
    let opts = Options { plant_params: ssv::merge(&preset.values, &overrides), ..Options::default() };
    let mut cs = Cosim::new(&plant, &packaged_fmu("DhtCoordinatedController"), false).unwrap();
    cs.initialize(1.0, &opts).unwrap();
    let vr = |n: &str| cs.plant.fmu().vr(n);
    let (vm, vt, vs) = (vr("m"), vr("tau_tm"), vr("sync_start"));
    assert_eq!(cs.plant.real(vm).unwrap(), 2100.0);
    assert_eq!(cs.plant.real(vt).unwrap(), 0.03, "the override wins over the file");
    assert_eq!(cs.plant.integer(vs).unwrap(), 2);
    assert_eq!(cs.wiring.road_load.m, 2100.0);
    cs.terminate();
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn run_records_the_file_and_its_checksum() {
    let plant = packaged_fmu("DhtPlant");
    let dir = temp_dir("record");
    let file = dir.join("handmade.ssv");
    let text = doc(&[("m", "Real", "2100.0"), ("tau_tm", "Real", "0.025")]);
    std::fs::write(&file, &text).unwrap();
    let out = dir.join("out");
    let o = dht_master(&["--plant-params", file.to_str().unwrap(), "--plant-param", "m=2200"], &plant, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("r.metrics.json")).unwrap()).unwrap();
    let p = &m["plant_preset"];
    assert_eq!(p["file"], std::path::absolute(&file).unwrap().display().to_string());
    assert_eq!(p["name"], "handmade");
    assert_eq!(p["sha256"], master::sha256::sha256_hex(text.as_bytes()));
    assert_eq!(p["values"], serde_json::json!({"m": 2100.0, "tau_tm": 0.025}));
    assert_eq!(m["plant_param_overrides"], serde_json::json!({"m": 2200}));
    assert_eq!(m["controller_param_overrides"], serde_json::json!({}));
    assert_eq!(m["road_load_source"]["m"], "plant parameter m (override)");
    // without a file: null
    let o = dht_master(&[], &plant, &out);
    assert!(o.status.success());
    let m: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("r.metrics.json")).unwrap()).unwrap();
    assert!(m["plant_preset"].is_null() && m.get("plant_preset").is_some());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn packaged_presets_load_by_name_and_fit_the_plant() {
    let plant = packaged_fmu("DhtPlant");
    for name in ["ideal", "realistic"] {
        let path = ssv::resolve(name).unwrap();
        assert!(path.ends_with(format!("{name}.ssv")), "{}", path.display());
        let preset = ssv::load(name, &plant).unwrap();
        assert_eq!(preset.name, name);
        assert!(!preset.values.is_empty());
        // the FMU takes every value
        let opts = Options { plant_params: preset.values.clone(), ..Options::default() };
        let mut cs = Cosim::new(&plant, &packaged_fmu("DhtCoordinatedController"), false).unwrap();
        cs.initialize(1.0, &opts).unwrap();
        cs.terminate();
    }
    let dir = temp_dir("names");
    let o = dht_master(&["--plant-params", "ideal"], &plant, &dir.join("out"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_files_stop_the_command_before_the_run() {
    let plant = packaged_fmu("DhtPlant");
    let dir = temp_dir("bad");
    let cases: &[(&str, Option<String>, &str)] = &[
        ("missing", None, "no such file, and not the name of a shipped preset"),
        ("broken", Some("<ssv:ParameterSet".into()), "not well-formed XML"),
        ("unknown", Some(doc(&[("no_such", "Real", "1")])), "'no_such' is not a variable of the plant"),
        ("output", Some(doc(&[("v_veh", "Real", "1")])), "'v_veh' is not a parameter of the plant"),
        ("input", Some(doc(&[("ign_enable", "Boolean", "true")])), "'ign_enable' is not a parameter"),
        ("type", Some(doc(&[("sync_start", "Real", "1.0")])), "the plant declares it Integer, the file gives ssv:Real"),
        ("boolean", Some(doc(&[("m", "Boolean", "true")])), "the plant declares it Real, the file gives ssv:Boolean"),
        ("nonint", Some(doc(&[("sync_start", "Integer", "1.5")])), "is not an integer"),
        ("nonfinite", Some(doc(&[("m", "Real", "INF")])), "is not finite"),
        ("below", Some(doc(&[("tau_tm", "Real", "-0.01")])), "below the variable's min 0.0"),
        ("above", Some(doc(&[("sync_start", "Integer", "3")])), "above the variable's max 2"),
    ];
    for (tag, text, msg) in cases {
        let file = dir.join(format!("{tag}.ssv"));
        if let Some(t) = text {
            std::fs::write(&file, t).unwrap();
        }
        let out = dir.join(format!("out-{tag}"));
        let o = dht_master(&["--plant-params", file.to_str().unwrap()], &plant, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{tag}: {err}");
        assert!(err.contains(msg) && err.starts_with("dht-master: error: "), "{tag}: {err}");
        assert!(!out.exists(), "{tag}: the run started");
    }
    let o = dht_master(&["--plant-params", "unreal"], &plant, &dir.join("out"));
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("not the name of a shipped preset (") && err.contains("ideal"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn overrides_of_the_wrong_type_stop_the_command() {
    let plant = packaged_fmu("DhtPlant");
    let dir = temp_dir("override-types");
    for (arg, msg) in [
        ("sync_start=1.5", "parameter sync_start: 1.5 is not an integer (the variable is an Integer)"),
        ("sync_start=true", "parameter sync_start: true is not an integer"),
        ("sync_start=1e10", "does not fit a 32-bit Integer"),
        ("T_eng_report_estimated=2", "parameter T_eng_report_estimated: 2 is not a Boolean"),
        ("m=true", "parameter m: true is not a number (the variable is a Real)"),
        ("m=-5", "parameter m = -5 is below its min 0"),
        ("no_such=1", "no variable named \"no_such\" in DhtPlant"),
        ("v_veh=1", "v_veh has causality output"),
    ] {
        let out = dir.join("out");
        let o = dht_master(&["--plant-param", arg], &plant, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{arg}: {err}");
        assert!(err.contains(msg) && err.starts_with("dht-master: error: "), "{arg}: {err}");
        assert!(!out.exists(), "{arg}: the run started");
    }
    // a whole number written as a float is that integer
    let o = dht_master(&["--plant-param", "sync_start=2.0"], &plant, &dir.join("out"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&dir).ok();
}
