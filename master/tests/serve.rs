//! `dht-master serve` with the packaged FMUs: instances reused after
//! fmi2Reset give bit-identical records to fresh ones (also after a run with
//! other start values in between, and after a failed request), and a bad
//! request line is answered with an error reply, the server going on.

use dht_host::packaged_fmu;
use dht_master::serve::{serve, Request, Server};
use serde_json::Value;
use std::io::Cursor;
use std::process::{Command, Stdio};

fn request(ctrl: &str, window: &str, extra: &str) -> String {
    let (p, c) = (packaged_fmu("DhtPlant"), packaged_fmu(ctrl));
    format!(r#"{{"id": 1, "plant": {:?}, "controller": {:?}, "window": {window}{extra}}}"#, p.display().to_string(), c.display().to_string())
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
    let heavy =
        Request::parse(&request("DhtCoordinatedController", "[0.0, 40.0]", r#", "plant_values": {"m": 2100.0}, "controller_values": {"m_veh": 2100.0}"#))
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
    let replies: Vec<Value> = String::from_utf8(out).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(replies.len(), 7, "one reply per non-empty line");
    let expect = ["not JSON", "not a JSON object", "no controller FMU", "unknown key \"colour\"", "window", "nonexistent"];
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
    let mut child = Command::new(env!("CARGO_BIN_EXE_dht-master")).arg("serve").stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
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
