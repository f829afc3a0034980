//! Closed-loop checks through the packaged FMUs and the FMI 2.0 C ABI:
//! `dist/DhtPlant.fmu` co-simulated by dht-master with each packaged
//! controller over WLTC class 3b, evaluated with dht-master's metrics (the
//! definitions of the Python harness). `fmu-controller/tests/closed_loop.rs`
//! makes the corresponding checks on the Rust types without FMI.
//!
//! - 0..620 s, evaluated on 590..620 s: the switch near 606.85 s passes the
//!   modes 1, 2, 3, 4, 5, 6, 7 in this order (both strategies: the baseline
//!   keeps S0 in gear, so its mode 5 lasts only the synchronizer settle time,
//!   but it is passed), starts within 0.5 s of 606.85 s and completes; no
//!   engine stall; speed inside the regulation's band (+-2 km/h with +-1 s).
//! - the whole cycle: every E-to-H event completes, speed inside the band,
//!   engine, ISG and TM speeds and torques inside their limits, no stall;
//!   the per-event metrics are printed.
//!
//! The plant runs on its realistic default (bus latency, motor and ECU
//! dynamics, synchronizer phases, clutch fill, backlash).
//!
//! The FMUs are release builds either way, so the tests run in a few
//! seconds in debug too.

use host::{packaged_fmu, Fmu};
use master::cosim::SimResult;
use master::cycle::{load_wltc, Cycle};
use master::metrics::{Metrics, PAPER_EVENT_TIME_S};
use master::report::format_run_summary;
use master::{evaluate, simulate, Options, STEP_S};

const PLANT: &str = "DhtPlant";
const COORDINATED: &str = "DhtCoordinatedController";
const BASELINE: &str = "DhtBaselineController";
const WINDOW: (f64, f64) = (590.0, 620.0);
const RPM: f64 = 30.0 / std::f64::consts::PI;

/// Limits from docs/design.md section 3 (paper Tables 1 and 2).
const T_ENG_MAX: f64 = 210.0;
const T_ISG_MAX: f64 = 150.0;
const T_TM_MAX: f64 = 225.0;
const N_MOTOR_MAX: f64 = 12000.0;
const TORQUE_TOL: f64 = 1e-6;

struct Run {
    res: SimResult,
    m: Metrics,
}

fn wltc() -> Cycle {
    load_wltc(None).expect("WLTC class 3b")
}

/// Co-simulate the packaged plant with the packaged controller `ctrl` from
/// t = 0 and evaluate on `window` (None: the whole record).
fn cosim(ctrl: &str, t_stop: f64, window: Option<(f64, f64)>) -> Run {
    let cycle = wltc();
    let (plant, ctrl_path) = (packaged_fmu(PLANT), packaged_fmu(ctrl));
    let res = simulate(&plant, &ctrl_path, &cycle, t_stop, &Options::default()).expect("co-simulation");
    assert!(res.wiring.warnings.is_empty(), "{ctrl}: wiring warnings {:?}", res.wiring.warnings);
    let m = evaluate(
        &res.record,
        res.h,
        &res.wiring.road_load,
        Some((&cycle.time_s, &cycle.speed_kmh)),
        window,
        Some(PAPER_EVENT_TIME_S),
    )
    .expect("metrics");
    println!("{}", format_run_summary(ctrl, &m, Some(res.elapsed_s)));
    Run { res, m }
}

fn column(r: &Run, name: &str) -> Vec<f64> {
    r.res.record.real(name).unwrap_or_else(|| panic!("no Real column {name}"))
}

fn int_column(r: &Run, name: &str) -> Vec<i32> {
    r.res.record.int(name).unwrap_or_else(|| panic!("no Integer column {name}"))
}

fn assert_no_stall(name: &str, r: &Run) {
    let n = int_column(r, "n_stall");
    if let Some(k) = n.iter().position(|&x| x != 0) {
        panic!("{name}: engine stall (n_stall = {}) at t = {:.2} s", n[k], r.res.record.time[k]);
    }
}

fn assert_in_band(name: &str, m: &Metrics) {
    let b = &m.speed_band;
    println!(
        "{name}: max |v - v_target| {:.2} km/h at {:.2} s; regulation-band excess {:.3} km/h at {:.2} s",
        b.max_dev_kmh,
        b.t_max_dev_s,
        b.max_excess_kmh.unwrap_or(f64::NAN),
        b.t_max_excess_s.unwrap_or(f64::NAN)
    );
    assert_eq!(
        b.inside_regulation_band,
        Some(true),
        "{name}: speed outside the +-2 km/h band by {:.2} km/h at {:.2} s",
        b.max_excess_kmh.unwrap_or(f64::NAN),
        b.t_max_excess_s.unwrap_or(f64::NAN)
    );
}

/// Modes in the window, consecutive repeats removed, with their first times.
fn mode_sequence(r: &Run, (t0, t1): (f64, f64)) -> Vec<(i32, f64)> {
    let mode = int_column(r, "mode");
    let t = &r.res.record.time;
    let mut seq: Vec<(i32, f64)> = Vec::new();
    for k in (0..t.len()).filter(|&k| t[k] >= t0 - 1e-9 && t[k] <= t1 + 1e-9) {
        if seq.last().is_none_or(|&(m, _)| m != mode[k]) {
            seq.push((mode[k], t[k]));
        }
    }
    seq
}

fn window_check(ctrl: &str) {
    // one step beyond the window's end, so that the record holds t = 620 s
    let r = cosim(ctrl, WINDOW.1 + STEP_S, Some(WINDOW));
    let seq = mode_sequence(&r, WINDOW);
    let shown: Vec<String> = seq.iter().map(|(m, t)| format!("{m} at {t:.2} s")).collect();
    println!("{ctrl}: modes in {:?} s: {}", WINDOW, shown.join(", "));
    let modes: Vec<i32> = seq.iter().map(|&(m, _)| m).collect();
    assert_eq!(modes, vec![1, 2, 3, 4, 5, 6, 7], "{ctrl}: mode sequence in the window");
    let e = r.m.paper_event.as_ref().expect("an E-to-H event in the window");
    println!(
        "{ctrl}: event at {:.2} s: switch {:.2} s, jerk [{:.2}, {:.2}] m/s^3, slip work {:.1} J, max accel {:.2} \
            m/s^2, {}",
        e.t_start, e.switch_time_s, e.jerk_min, e.jerk_max, e.slip_work_j, e.max_accel, e.end_reason
    );
    assert_eq!(r.m.events.len(), 1, "{ctrl}: events starting in the window");
    assert!((e.t_start - PAPER_EVENT_TIME_S).abs() <= 0.5, "{ctrl}: the switch starts at {:.2} s", e.t_start);
    assert!(e.complete, "{ctrl}: the switch did not complete ({})", e.end_reason);
    // the stage times agree with the mode sequence
    let st: Vec<f64> = (2..=7).map(|m| e.stage_times[&m.to_string()]).collect();
    let sq: Vec<f64> = seq[1..].iter().map(|&(_, t)| t).collect();
    assert_eq!(st, sq, "{ctrl}: stage times");
    assert_no_stall(ctrl, &r);
    assert_in_band(ctrl, &r.m);
}

/// Engine, ISG and TM inside their speed and torque limits at every step.
fn assert_limits(name: &str, r: &Run) {
    let plant = Fmu::load(packaged_fmu(PLANT)).expect("load the plant");
    let start = |n: &str| -> f64 {
        plant
            .variable(n)
            .and_then(|v| v.start.as_deref())
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or_else(|| panic!("plant parameter {n}"))
    };
    let n_eng_max = start("n_eng_max");
    assert_eq!(start("T_eng_max"), T_ENG_MAX, "plant T_eng_max");
    let t = &r.res.record.time;
    let (w_eng, w_isg, w_tm) = (column(r, "w_eng"), column(r, "w_isg"), column(r, "w_tm"));
    let (t_eng, t_isg, t_tm) = (column(r, "T_eng"), column(r, "T_isg"), column(r, "T_tm"));
    let peak = |v: &[f64], f: fn(f64) -> f64| {
        let k = (0..v.len()).max_by(|&a, &b| f(v[a]).total_cmp(&f(v[b]))).expect("samples");
        (f(v[k]), t[k])
    };
    let id = |x: f64| x;
    let (ne, tne) = peak(&w_eng, |x| x * RPM);
    let (te, tte) = peak(&t_eng, id);
    let (ni, tni) = peak(&w_isg, |x| (x * RPM).abs());
    let (ti, tti) = peak(&t_isg, f64::abs);
    let (nt, tnt) = peak(&w_tm, |x| (x * RPM).abs());
    let (tt, ttt) = peak(&t_tm, f64::abs);
    println!(
        "{name}: peaks: engine {ne:.0} r/min ({tne:.2} s), {te:.1} N.m ({tte:.2} s); ISG {ni:.0} r/min ({tni:.2} s), \
            {ti:.1} N.m ({tti:.2} s); TM {nt:.0} r/min ({tnt:.2} s), {tt:.1} N.m ({ttt:.2} s)"
    );
    assert!(ne <= n_eng_max, "{name}: engine speed {ne:.0} r/min > {n_eng_max} at {tne:.2} s");
    assert!(te <= T_ENG_MAX + TORQUE_TOL, "{name}: engine torque {te:.2} N.m > {T_ENG_MAX} at {tte:.2} s");
    assert!(ni <= N_MOTOR_MAX, "{name}: ISG speed {ni:.0} r/min > {N_MOTOR_MAX} at {tni:.2} s");
    assert!(ti <= T_ISG_MAX + TORQUE_TOL, "{name}: ISG torque {ti:.2} N.m > {T_ISG_MAX} at {tti:.2} s");
    assert!(nt <= N_MOTOR_MAX, "{name}: TM speed {nt:.0} r/min > {N_MOTOR_MAX} at {tnt:.2} s");
    assert!(tt <= T_TM_MAX + TORQUE_TOL, "{name}: TM torque {tt:.2} N.m > {T_TM_MAX} at {ttt:.2} s");
}

fn print_events(name: &str, m: &Metrics) {
    println!(
        "| {name} event | start [s] | complete | switch [s] | jerk min | jerk max | max abs jerk [m/s3] | slip work \
            [J] | max accel [m/s2] | v start [km/h] |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for e in &m.events {
        println!(
            "| {} | {:.2} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.2} | {:.1} |",
            e.index,
            e.t_start,
            e.complete,
            e.switch_time_s,
            e.jerk_min,
            e.jerk_max,
            e.max_abs_jerk,
            e.slip_work_j,
            e.max_accel,
            e.v_start_kmh
        );
    }
}

fn whole_cycle_check(ctrl: &str) {
    let cycle = wltc();
    let r = cosim(ctrl, cycle.t_end(), None);
    print_events(ctrl, &r.m);
    let s = &r.m.summary;
    assert!(s.count >= 3, "{ctrl}: only {} E-to-H events on the WLTC", s.count);
    assert_eq!(s.complete, s.count, "{ctrl}: incomplete E-to-H events at {:?} s", s.incomplete_at_s);
    let pe = r.m.paper_event.as_ref().expect("paper event");
    assert!(
        (pe.t_start - PAPER_EVENT_TIME_S).abs() <= 0.5,
        "{ctrl}: event nearest 606.85 s starts at {:.2} s",
        pe.t_start
    );
    assert_in_band(ctrl, &r.m);
    assert_no_stall(ctrl, &r);
    assert_limits(ctrl, &r);
}

#[test]
fn coordinated_fmu_window_590_620() {
    window_check(COORDINATED);
}

#[test]
fn baseline_fmu_window_590_620() {
    window_check(BASELINE);
}

#[test]
fn coordinated_fmu_whole_wltc() {
    whole_cycle_check(COORDINATED);
}

#[test]
fn baseline_fmu_whole_wltc() {
    whole_cycle_check(BASELINE);
}

/// Steady cruise (data/cycles/cruise_*kmh.csv: 300 s at 10 .. 130 km/h
/// between a launch and a stop): no entry into mode 12 (the frames'
/// alive counters move whatever the values) and none into mode 11, with
/// either controller; and a sustained frame loss (fault_meas_dropout_t)
/// is still reported in mode 12.
#[test]
fn steady_cruise_never_trips_a_fault_mode() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("data").join("cycles");
    let plant = packaged_fmu(PLANT);
    for v in [10, 30, 50, 80, 100, 130] {
        let cycle = master::cycle::load_cycle_file(&data.join(format!("cruise_{v}kmh.csv"))).expect("cruise cycle");
        for ctrl in [COORDINATED, BASELINE] {
            let res = simulate(&plant, &packaged_fmu(ctrl), &cycle, cycle.t_end(), &Options::default())
                .expect("co-simulation");
            let m = evaluate(&res.record, res.h, &res.wiring.road_load, None, None, None).expect("metrics");
            let d = &m.drive;
            println!("{v} km/h, {ctrl}: mode 11 entries {}, mode 12 entries {}", d.entries_abort, d.entries_lost);
            assert_eq!(
                (d.entries_abort, d.entries_lost),
                (0, 0),
                "{ctrl} on a {v} km/h cruise: entries into modes 11 / 12"
            );
        }
    }
    let cycle = master::cycle::load_cycle_file(&data.join("cruise_50kmh.csv")).expect("cruise cycle");
    let opts = Options {
        plant_params: vec![("fault_meas_dropout_t".into(), master::cosim::ParamValue::Real(100.0))],
        ..Options::default()
    };
    let res = simulate(&plant, &packaged_fmu(COORDINATED), &cycle, cycle.t_end(), &opts).expect("co-simulation");
    let m = evaluate(&res.record, res.h, &res.wiring.road_load, None, None, None).expect("metrics");
    assert_eq!(m.drive.entries_lost, 1, "frames lost from 100 s: mode 12 once");
}

/// Full-pedal tip-in in electric drive at 60, 80 and 100 km/h
/// (data/cycles/tipin_*kmh.csv): the E-to-H switch runs with the TM at its
/// limit. The coordinated controller: the worst |jerk| of the whole drive
/// stays below 15 m/s^3; at 100 km/h its switch aborts, and the return to
/// electric drive with S0 engaging gear 1 at speed hands the ISG its share
/// at `T_isg_rate` instead of in one step (before: up to 38.5 m/s^3). The
/// baseline keeps S0 in gear 1 and completes every switch, without an
/// abort; its jerk is that of its clutch lock with the engine still
/// accelerating (28-34 m/s^3), printed, not bounded. The targets of a
/// switch at full load (<= 5.39 m/s^3, no torque hole) are reached only
/// with the torque path on (`t_jerk_path`, fmu-controller's
/// `high_load_tip_ins`).
#[test]
fn full_load_tip_in_keeps_the_jerk_bounded() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("data").join("cycles");
    let plant = packaged_fmu(PLANT);
    for v in [60, 80, 100] {
        let cycle = master::cycle::load_cycle_file(&data.join(format!("tipin_{v}kmh.csv"))).expect("tip-in cycle");
        for ctrl in [COORDINATED, BASELINE] {
            let res = simulate(&plant, &packaged_fmu(ctrl), &cycle, cycle.t_end(), &Options::default())
                .expect("co-simulation");
            let m = evaluate(&res.record, res.h, &res.wiring.road_load, None, None, None).expect("metrics");
            let d = &m.drive;
            println!(
                "tip-in at {v} km/h, {ctrl}: worst |jerk| {:.2} m/s^3 at {:.2} s ({}), mode 11 entries {}",
                d.max_abs_jerk, d.t_max_abs_jerk, d.class_max_abs_jerk, d.entries_abort
            );
            if ctrl == COORDINATED {
                assert!(
                    d.max_abs_jerk < 15.0,
                    "{ctrl}, tip-in at {v} km/h: |jerk| {:.2} m/s^3 at {:.2} s",
                    d.max_abs_jerk,
                    d.t_max_abs_jerk
                );
            } else {
                assert_eq!(d.entries_abort, 0, "{ctrl}, tip-in at {v} km/h: aborted");
                assert!(m.events.iter().all(|e| e.complete), "{ctrl}, tip-in at {v} km/h: switch incomplete");
            }
        }
    }
}
