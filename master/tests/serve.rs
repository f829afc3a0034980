//! `dht-master serve` with the packaged FMUs: instances reused after
//! fmi2Reset give bit-identical records to fresh ones (also after a run with
//! other start values in between, and after a failed request), and a bad
//! request line is answered with an error reply, the server going on.
//! FMI 3.0 archives (dist/fmi3/) are served the same way, with the FMI
//! 2.0 archives' replies.

use host::{packaged_fmu, packaged_fmu_of, FmiVersion};
use master::serve::{serve, Request, Server};
use serde_json::Value;
use std::io::Cursor;
use std::process::{Command, Stdio};

fn request(ctrl: &str, window: &str, extra: &str) -> String {
    let (p, c) = (packaged_fmu("DhtPlant"), packaged_fmu(ctrl));
    format!(
        r#"{{"id": 1, "plant": {:?}, "controller": {:?}, "window": {window}{extra}}}"#,
        p.display().to_string(),
        c.display().to_string()
    )
}

#[test]
fn reset_instances_give_the_records_of_fresh_ones() {
    let mut server = Server::new();
    // a window short enough for a test, long enough to hold the first E-to-H switch of the WLTC
    let base = Request::parse(&request("DhtCoordinatedController", "[0.0, 40.0]", "")).unwrap();
    let fresh = server.simulate(&base).unwrap();
    assert!(!fresh.reused);
    let again = server.simulate(&base).unwrap();
    assert!(again.reused, "the second request reuses the instances");
    // other start values in between: the reset must undo them
    let heavy = Request::parse(&request(
        "DhtCoordinatedController",
        "[0.0, 40.0]",
        r#", "plant_values": {"m": 2100.0}, "controller_values": {"m_veh": 2100.0}"#,
    ))
    .unwrap();
    let other = server.simulate(&heavy).unwrap();
    assert!(other.reused);
    assert_ne!(other.result.record.reals, fresh.result.record.reals, "the heavier car must run differently");
    let after = server.simulate(&base).unwrap();
    assert!(after.reused);
    for r in [&again, &after] {
        assert_eq!(r.result.record.real_names, fresh.result.record.real_names);
        // bit for bit (NaN-free records: == on f64 is bit equality here)
        assert!(r.result.record.reals.iter().zip(&fresh.result.record.reals).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(r.result.record.ints, fresh.result.record.ints);
        assert_eq!(r.result.record.reals.len(), fresh.result.record.reals.len());
    }
    let modes = fresh.result.record.int("mode").unwrap();
    assert!(modes.contains(&7), "the window holds a switch to hybrid");
}

#[test]
fn a_failed_request_frees_the_instances_and_the_next_one_runs() {
    let mut server = Server::new();
    let ok = request("DhtBaselineController", "[0.0, 5.0]", "");
    let first = server.handle(&ok);
    assert_eq!(first["status"], "ok", "{first}");
    // mu_d above mu_s: the plant refuses it at initialization
    let bad = server.handle(&request("DhtBaselineController", "[0.0, 5.0]", r#", "plant_values": {"mu_d": 0.5}"#));
    assert_eq!(bad["status"], "failed");
    let msg = bad["message"].as_str().unwrap();
    assert!(msg.contains("fmi2ExitInitializationMode") && msg.contains("mu_s"), "{msg}");
    let next = server.handle(&ok);
    assert_eq!(next["status"], "ok", "{next}");
    assert_eq!(next["reused"], false, "instances after a failure are not reused");
    assert_eq!(next["metrics"], first["metrics"]);
}

#[test]
fn bad_lines_get_error_replies() {
    let good = request("DhtCoordinatedController", "[0.0, 1.0]", "");
    let input = [
        "{not json",
        "[1, 2]",
        r#"{"id": 5, "plant": "x.fmu"}"#,
        r#"{"id": 6, "plant": "x.fmu", "controller": "y.fmu", "colour": 1}"#,
        r#"{"id": 7, "plant": "x.fmu", "controller": "y.fmu", "window": [5, 1]}"#,
        r#"{"id": 8, "plant": "/nonexistent/DhtPlant.fmu", "controller": "/nonexistent/c.fmu"}"#,
        "",
        good.as_str(),
    ]
    .join("\n");
    let mut out = Vec::new();
    serve(Cursor::new(input), &mut out).unwrap();
    let replies: Vec<Value> =
        String::from_utf8(out).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(replies.len(), 7, "one reply per non-empty line");
    let expect =
        ["not JSON", "not a JSON object", "no controller FMU", "unknown key \"colour\"", "window", "nonexistent"];
    for (r, e) in replies.iter().zip(expect) {
        assert_eq!(r["status"], "failed", "{r}");
        assert!(r["message"].as_str().unwrap().contains(e), "{r} should say {e}");
    }
    assert_eq!(replies[2]["id"], 5);
    assert_eq!(replies[6]["status"], "ok", "{}", replies[6]);
    assert!(replies[6]["metrics"]["summary"].is_object());
}

#[test]
fn the_binary_serves_until_end_of_input() {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_dht-master"))
        .arg("serve")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let lines = format!("garbage\n{}\n", request("DhtCoordinatedController", "[0.0, 1.0]", ""));
    child.stdin.take().unwrap().write_all(lines.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let replies: Vec<Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(replies.len(), 2);
    assert_eq!((replies[0]["status"].as_str(), replies[1]["status"].as_str()), (Some("failed"), Some("ok")));
    let status = Command::new(env!("CARGO_BIN_EXE_dht-master")).args(["serve", "--extra"]).status().unwrap();
    assert_eq!(status.code(), Some(2));
}

/// The rows of `r`'s record in `t0..=t1`, as bits.
fn window_bits(r: &master::SimResult, t0: f64, t1: f64) -> (Vec<u64>, Vec<i32>, Vec<u64>) {
    let w = r.record.crop(t0, t1);
    (w.reals.iter().map(|x| x.to_bits()).collect(), w.ints, w.time.iter().map(|x| x.to_bits()).collect())
}

#[test]
fn a_replay_from_a_checkpoint_gives_the_window_of_the_run_from_zero_bit_for_bit() {
    let mut server = Server::new();
    let dir = std::env::temp_dir().join(format!("dht-serve-states-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let state_dir = format!(r#", "state_dir": {:?}"#, dir.display().to_string());
    // the first E-to-H switch of the WLTC starts in 10..40 s
    let full = Request::parse(&request(
        "DhtCoordinatedController",
        "[10.0, 40.0]",
        r#", "plant_values": {"t_cmd_delay": 0.02}"#,
    ))
    .unwrap();
    let replay_line = request(
        "DhtCoordinatedController",
        "[10.0, 40.0]",
        &format!(r#", "plant_values": {{"t_cmd_delay": 0.02}}, "checkpoint_s": 8.0{state_dir}"#),
    );
    let replay = Request::parse(&replay_line).unwrap();
    let a = server.simulate(&full).unwrap();
    let b = server.simulate(&replay).unwrap();
    let rb = b.replay.as_ref().expect("replayed");
    assert_eq!((rb.source, rb.t_s), ("computed", 8.0));
    assert_eq!(b.result.record.time[0], 8.0, "the replayed record starts at the checkpoint");
    assert_eq!(window_bits(&a.result, 10.0, 40.0), window_bits(&b.result, 10.0, 40.0), "window rows bit for bit");
    assert!(a.result.record.crop(10.0, 40.0).int("mode").unwrap().contains(&7), "the window holds a switch");
    // from memory, then from the state file in a new server: the same rows and metrics
    let c = server.simulate(&replay).unwrap();
    assert_eq!(c.replay.as_ref().unwrap().source, "memory");
    assert_eq!(window_bits(&a.result, 10.0, 40.0), window_bits(&c.result, 10.0, 40.0));
    let mut other = Server::new();
    let d = other.handle(&replay_line);
    assert_eq!(d["checkpoint"]["source"], "disk", "{d}");
    let full_reply = server.handle(&request(
        "DhtCoordinatedController",
        "[10.0, 40.0]",
        r#", "plant_values": {"t_cmd_delay": 0.02}"#,
    ));
    assert_eq!(full_reply["start"], "t0");
    assert!(!full_reply["metrics"]["events"].as_array().unwrap().is_empty(), "{full_reply}");
    assert_eq!(d["start"], "checkpoint");
    assert_eq!(d["metrics"], full_reply["metrics"], "the window's metrics of the replay are those of the run from 0");
    // a tuned parameter: checked by the FMU in step mode
    let tuned = server.handle(&request(
        "DhtCoordinatedController",
        "[10.0, 40.0]",
        &format!(
            concat!(
                r#", "plant_values": {{"t_cmd_delay": 0.02}}, "checkpoint_s": 8.0{state_dir}, "#,
                r#""tune_controller_values": {{"adrc_beta1": 150.0}}"#
            ),
            state_dir = state_dir
        ),
    ));
    assert_eq!(tuned["status"], "ok", "{tuned}");
    assert_eq!(tuned["checkpoint"]["source"], "memory");
    assert_ne!(tuned["metrics"]["events"], d["metrics"]["events"], "another NLSEF gain changes the switch");
    // a corrupt state file is recomputed with a warning
    let file = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "fmustate"))
        .unwrap();
    let mut bytes = std::fs::read(&file).unwrap();
    let last = bytes.len() - 10;
    bytes[last] ^= 0x55;
    std::fs::write(&file, &bytes).unwrap();
    let e = Server::new().handle(&replay_line);
    assert_eq!(e["checkpoint"]["source"], "computed", "{e}");
    assert!(e["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("corrupt")), "{e}");
    assert_eq!(e["metrics"], full_reply["metrics"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_checkpoints_and_untunable_values_are_refused() {
    let mut server = Server::new();
    let after = server.handle(&request("DhtCoordinatedController", "[10.0, 40.0]", r#", "checkpoint_s": 25.0"#));
    assert!(after["message"].as_str().unwrap().contains("before the window's start"), "{after}");
    let neg = server.handle(&request("DhtCoordinatedController", "[10.0, 40.0]", r#", "checkpoint_s": -1.0"#));
    assert_eq!(neg["status"], "failed");
    let no_window = server.handle(&request("DhtCoordinatedController", "null", r#", "checkpoint_s": 5.0"#));
    assert!(no_window["message"].as_str().unwrap().contains("needs a window"), "{no_window}");
    let fixed = server.handle(&request(
        "DhtCoordinatedController",
        "[10.0, 40.0]",
        r#", "checkpoint_s": 8.0, "tune_controller_values": {"i1": 3.0}"#,
    ));
    assert!(fixed["message"].as_str().unwrap().contains("i1 not tunable"), "{fixed}");
    let bad = server.handle(&request(
        "DhtCoordinatedController",
        "[10.0, 40.0]",
        r#", "checkpoint_s": 8.0, "tune_controller_values": {"v_e2h": 30.0}"#,
    ));
    assert_eq!(bad["status"], "failed", "{bad}");
}

/// A request for the FMI 3.0 archives gets the reply of the same request
/// for the FMI 2.0 ones (the metrics of the window, exactly), and so do a
/// request on reset instances and a replay from a checkpoint (FMU states
/// serialized through fmi3SerializeFMUState).
#[test]
fn fmi3_archives_are_served_with_the_replies_of_fmi2() {
    let line = |v: FmiVersion, extra: &str| {
        let (p, c) = (packaged_fmu_of("DhtPlant", v), packaged_fmu_of("DhtCoordinatedController", v));
        format!(
            r#"{{"id": 1, "plant": {:?}, "controller": {:?}, "window": [10.0, 40.0]{extra}}}"#,
            p.display().to_string(),
            c.display().to_string()
        )
    };
    let mut server = Server::new();
    let two = server.handle(&line(FmiVersion::V2, ""));
    assert_eq!(two["status"], "ok", "{two}");
    assert!(!two["metrics"]["events"].as_array().unwrap().is_empty(), "{two}");
    for extra in ["", r#", "checkpoint_s": 8.0"#] {
        let first = server.handle(&line(FmiVersion::V3, extra));
        let again = server.handle(&line(FmiVersion::V3, extra));
        for r in [&first, &again] {
            assert_eq!(r["status"], "ok", "{r}");
            assert_eq!(r["metrics"], two["metrics"], "FMI 3.0 {extra}");
        }
        assert_eq!(again["reused"], true, "{again}");
    }
}
