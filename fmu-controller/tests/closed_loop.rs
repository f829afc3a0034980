//! Closed-loop co-simulation of both controllers with dht-plant at 10 ms.
mod common;
use common::*;
use dht_controller::{BaselineController, CoordinatedController};

const T_PAPER: f64 = 606.85;

fn event_near(evs: &[Event], t: f64) -> Event {
    *evs.iter().min_by(|a, b| (a.t_start - t).abs().partial_cmp(&(b.t_start - t).abs()).unwrap()).expect("no E-to-H event")
}

fn dump(log: &[Rec], t0: f64, t1: f64) {
    let j = jerk(log);
    for (k, r) in log.iter().enumerate() {
        if r.t >= t0 && r.t <= t1 {
            println!(
                "{:.2} m{} v{:.3} vt{:.3} a{:.2} j{:.1} ne{:.0} ni{:.0} ngo{:.0} Tc{:.1} Te{:.1}/{:.1} Ti{:.1}/{:.1} Tt{:.1}/{:.1} p{:.0} cs{} ss{} es{} Td{:.0}",
                r.t, r.mode, r.v, r.v_target, r.a, j[k], r.w_eng * 9.5493, r.w_in * 9.5493, r.w_out * 9.5493 * 1.553, r.t_clutch, r.t_eng_req, r.t_eng, r.t_isg_req, r.t_isg, r.t_tm_req, r.t_tm, r.p_clutch / 1e3, r.clutch_state, r.sync_state, r.engine_state, r.t_dem
            );
        }
    }
}

#[test]
#[ignore]
fn dump_event_coordinated() {
    let log = cosim(CoordinatedController::default(), 612.0);
    dump(&log, 606.0, 611.0);
    for e in events(&log) {
        print_event("coordinated", &e);
    }
}

#[test]
#[ignore]
fn dump_event_baseline() {
    let log = cosim(BaselineController::default(), 612.0);
    dump(&log, 606.0, 611.0);
    for e in events(&log) {
        print_event("baseline", &e);
    }
}

/// Coordinated controller over WLTC 0..620 s: the switch at the paper's
/// event passes modes 1..7 in order, starts within 0.5 s of 606.85 s,
/// completes, the engine never stalls, speed stays in the band.
#[test]
fn coordinated_window_to_620s() {
    let log = cosim(CoordinatedController::default(), 620.0);
    let evs = events(&log);
    let e = event_near(&evs, T_PAPER);
    print_event("coordinated 606.85 s", &e);
    assert!((e.t_start - T_PAPER).abs() <= 0.5, "switch starts at {:.2} s", e.t_start);
    assert!(e.complete, "switch did not complete");
    // modes 1..7 in order inside the event
    let s = log.iter().position(|r| (r.t - e.t_start).abs() < 1e-9).unwrap();
    let mut seq = vec![log[s - 1].mode];
    for r in &log[s..] {
        if *seq.last().unwrap() != r.mode {
            seq.push(r.mode);
        }
        if r.mode == 7 {
            break;
        }
    }
    assert_eq!(seq, vec![1, 2, 3, 4, 5, 6, 7], "mode sequence");
    assert_eq!(log.last().unwrap().n_stall, 0, "engine stalled");
    let (viol, tv) = band_violation(&log);
    assert!(viol <= 0.0, "speed band violated by {viol:.2} km/h at {tv:.2} s");
    let (err, te) = max_plain_error(&log);
    println!("max plain speed error {err:.2} km/h at {te:.2} s");
    for ev in &evs {
        assert!(ev.complete, "event at {:.2} s incomplete", ev.t_start);
    }
}

fn whole_cycle<C: FnOnce() -> Vec<Rec>>(name: &str, run: C) -> Vec<Event> {
    let log = run();
    let evs = events(&log);
    println!("{name}: {} E-to-H events", evs.len());
    for e in &evs {
        print_event(name, e);
    }
    let (viol, tv) = band_violation(&log);
    let (err, te) = max_plain_error(&log);
    println!("{name}: band violation {viol:.2} km/h at {tv:.2} s; max plain error {err:.2} km/h at {te:.2} s");
    assert!(viol <= 0.0, "{name}: speed band violated by {viol:.2} km/h at {tv:.2} s");
    assert!(evs.len() >= 3, "{name}: too few E-to-H events");
    for e in &evs {
        assert!(e.complete, "{name}: event at {:.2} s incomplete", e.t_start);
    }
    assert_eq!(log.last().unwrap().n_stall, 0, "{name}: engine stalled");
    let rpm = 30.0 / std::f64::consts::PI;
    for r in &log {
        assert!(r.w_eng * rpm < 6500.0, "{name}: engine overspeed at {:.2}", r.t);
        assert!(r.w_in * 1.644 * rpm <= 12000.0 && r.w_out * 2.024 * rpm <= 12000.0, "{name}: motor overspeed at {:.2}", r.t);
        assert!(r.t_isg.abs() <= 150.0 + 1e-6 && r.t_tm.abs() <= 225.0 + 1e-6 && r.t_eng_req <= 210.0, "{name}: torque limit at {:.2}", r.t);
    }
    evs
}

#[test]
fn whole_cycle_coordinated() {
    let evs = whole_cycle("coordinated", || cosim(CoordinatedController::default(), 1800.0));
    for e in &evs {
        assert!(e.jerk_abs() < 10.0, "coordinated: jerk {:.2} at event {:.2} s", e.jerk_abs(), e.t_start);
    }
    let e = event_near(&evs, T_PAPER);
    print_event("coordinated 606.85 s", &e);
}

#[test]
fn whole_cycle_baseline() {
    let evs = whole_cycle("baseline", || cosim(BaselineController::default(), 1800.0));
    let e = event_near(&evs, T_PAPER);
    print_event("baseline 606.85 s", &e);
}

#[test]
#[ignore]
fn dump_500() {
    let log = cosim(CoordinatedController::default(), 515.0);
    dump(&log, 495.0, 513.0);
}
