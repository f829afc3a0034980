//! The realistic DhtPlant.fmu through the C ABI: bus latency, motor
//! response, brake hydraulics and standstill hold, synchronizer phases and
//! release threshold, the fault parameters and their log lines, and the
//! parameter checks.
//!
//! Every run uses 1 ms communication steps (the internal step), so the
//! delays can be read off sample by sample.

use fmu_plant::presets::{presets, ParamValue};
use host::{packaged_fmu, Fmu, Instance};
use std::sync::Arc;

const RPM: f64 = std::f64::consts::PI / 30.0;
const H: f64 = 1e-3;

fn fmu() -> Arc<Fmu> {
    Fmu::load(packaged_fmu("DhtPlant")).expect("load DhtPlant.fmu")
}

fn start(fmu: &Arc<Fmu>, name: &str) -> Instance {
    let mut p = fmu.instantiate(name).expect("instantiate");
    p.set_debug_logging(true, &[]).unwrap();
    p
}

fn real(fmu: &Fmu, p: &mut Instance, name: &str) -> f64 {
    let mut v = [0.0];
    p.get_real(&[fmu.vr(name)], &mut v).unwrap();
    v[0]
}

fn int(fmu: &Fmu, p: &mut Instance, name: &str) -> i32 {
    let mut v = [0];
    p.get_integer(&[fmu.vr(name)], &mut v).unwrap();
    v[0]
}

fn set_real(fmu: &Fmu, p: &mut Instance, name: &str, v: f64) {
    p.set_real(&[fmu.vr(name)], &[v]).unwrap_or_else(|e| panic!("set {name}: {e:?}"));
}

/// Set every parameter of the preset `name` by its FMI name.
fn apply_preset(fmu: &Fmu, p: &mut Instance, name: &str) {
    let preset = presets().into_iter().find(|s| s.name == name).expect("preset");
    for (n, v, _) in preset.values {
        match v {
            ParamValue::Real(x) => set_real(fmu, p, n, x),
            ParamValue::Integer(i) => p.set_integer(&[fmu.vr(n)], &[i]).unwrap(),
            ParamValue::Boolean(b) => p.set_boolean(&[fmu.vr(n)], &[b]).unwrap(),
        }
    }
}

/// Start in gear 1 at `v` [m/s], realistic defaults plus `setup`.
fn rolling(fmu: &Arc<Fmu>, name: &str, v: f64, setup: impl FnOnce(&mut Instance)) -> Instance {
    let mut p = start(fmu, name);
    set_real(fmu, &mut p, "v_start", v);
    setup(&mut p);
    p.initialize(0.0, None).unwrap();
    p
}

/// Communication time [s] of a run, advanced by one fmi2DoStep of `h` [s]
/// at a time.
struct Clock {
    t: f64,
    h: f64,
}

impl Clock {
    fn new(h: f64) -> Clock {
        Clock { t: 0.0, h }
    }

    /// One step from the current time; returns the time after it [s].
    fn step(&mut self, p: &mut Instance) -> f64 {
        p.do_step(self.t, self.h).unwrap();
        self.t += self.h;
        self.t
    }

    /// Steps until the time reaches `t_end` [s], calling `each` with the
    /// instance and the time after every step.
    fn until(&mut self, p: &mut Instance, t_end: f64, mut each: impl FnMut(&mut Instance, f64)) {
        while self.t < t_end {
            let t = self.step(p);
            each(p, t);
        }
    }
}

/// A TM torque step at 0.1 s: no motor torque and no wheel-torque change
/// before t_cmd_delay + t_tm_dead after the step, motor torque right after.
#[test]
fn tm_step_waits_for_bus_and_mcu_dead_time() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "tm", 10.0, |_| {});
    let delay = real(&fmu, &mut p, "t_cmd_delay") + real(&fmu, &mut p, "t_tm_dead");
    assert!((delay - 0.015).abs() < 1e-12, "defaults: 10 ms bus + 5 ms MCU, got {delay}");
    let mut clock = Clock::new(H);
    let (mut shaft0, mut first_torque): (Option<f64>, Option<f64>) = (None, None);
    while clock.t < 0.3 - 1e-9 {
        if (clock.t - 0.1).abs() < 1e-9 {
            set_real(&fmu, &mut p, "T_tm_req", 100.0);
        }
        let t = clock.step(&mut p);
        let (t_tm, t_sh) = (real(&fmu, &mut p, "T_tm"), real(&fmu, &mut p, "T_shaft"));
        if (t - 0.1).abs() < 1e-9 {
            shaft0 = Some(t_sh);
        }
        if t <= 0.1 + delay + 1e-9 {
            assert_eq!(t_tm, 0.0, "TM torque {t_tm} at t = {t:.3} s, before bus + MCU dead time");
            if let Some(s0) = shaft0 {
                assert!((t_sh - s0).abs() < 1e-6, "wheel torque moved at {t:.3} s");
            }
        } else if first_torque.is_none() && t_tm > 0.0 {
            first_torque = Some(t);
        }
    }
    let t1 = first_torque.expect("the TM never delivered torque");
    assert!(t1 <= 0.1 + delay + 2.0 * H + 1e-9, "first TM torque at {t1:.3} s");
    // rate limit: 100 N.m needs at least 100/8000 = 12.5 ms of ramp
    assert!(real(&fmu, &mut p, "T_tm") > 90.0);
}

/// Measured speeds arrive in one frame per t_can_frame (10 ms): between
/// frames (1 ms steps here) the HCU keeps the last one, and each frame
/// carries exactly the true speed t_meas_delay before it was sent; the
/// TCU's alive counter advances with each frame (the sensor's noise and
/// resolution off).
#[test]
fn measured_speed_lags_by_t_meas_delay() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "meas", 5.0, |p| {
        set_real(&fmu, p, "res_w_out", 0.0);
        set_real(&fmu, p, "sigma_w_out", 0.0);
    });
    let n = (real(&fmu, &mut p, "t_meas_delay") / H).round() as usize;
    let cycle = (real(&fmu, &mut p, "t_can_frame") / H).round() as usize;
    assert_eq!((n, cycle), (10, 10));
    let (mut w_true, mut w_meas) = (vec![real(&fmu, &mut p, "w_out")], vec![real(&fmu, &mut p, "w_out_meas")]);
    let mut alive = vec![int(&fmu, &mut p, "alive_tcu")];
    set_real(&fmu, &mut p, "T_tm_req", 150.0);
    let mut clock = Clock::new(H);
    for _ in 0..300 {
        clock.step(&mut p);
        w_true.push(real(&fmu, &mut p, "w_out"));
        w_meas.push(real(&fmu, &mut p, "w_out_meas"));
        alive.push(int(&fmu, &mut p, "alive_tcu"));
    }
    let moved = w_true.iter().map(|w| (w - w_true[0]).abs()).fold(0.0, f64::max);
    assert!(moved > 1.0, "the output shaft speed did not move");
    for k in 0..w_true.len() {
        // the last frame was sent at step f (ms), carrying the speed of f - n
        let f = k / cycle * cycle;
        let expected = if f >= n { w_true[f - n] } else { w_true[0] };
        assert_eq!(w_meas[k].to_bits(), expected.to_bits(), "w_out_meas at step {k}");
        assert_eq!(alive[k], ((k / cycle) % 16) as i32, "alive_tcu at step {k}");
    }
}

/// From neutral at 15 r/min across S0 a gear-1 command engages in 0.1-0.3 s
/// (fork travel, cone, dog); the cone's loss is in the audit.
#[test]
fn synchronizer_engages_from_neutral_in_0_1_to_0_3_s() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "sync", 20.0 / 3.6, |_| {});
    let ig = real(&fmu, &mut p, "i_g1");
    p.set_integer(&[fmu.vr("sync_cmd")], &[0]).unwrap();
    let mut clock = Clock::new(H);
    // coast in neutral until the input shaft runs 15 r/min above the gear
    loop {
        let t = clock.step(&mut p);
        let dn = (real(&fmu, &mut p, "w_in") - ig * real(&fmu, &mut p, "w_out")) / RPM;
        if int(&fmu, &mut p, "sync_state") == 0 && dn >= 15.0 {
            break;
        }
        assert!(t < 5.0, "never reached 15 r/min in neutral");
    }
    let t_cmd = clock.t;
    p.set_integer(&[fmu.vr("sync_cmd")], &[1]).unwrap();
    while int(&fmu, &mut p, "sync_state") != 1 {
        let t = clock.step(&mut p);
        assert!(t < t_cmd + 1.0, "not engaged 1 s after the command");
    }
    let dt = clock.t - t_cmd;
    eprintln!("engagement from 15 r/min: {dt:.3} s");
    assert!((0.1..=0.3).contains(&dt), "engagement took {dt:.3} s");
    assert!(real(&fmu, &mut p, "E_residual").abs() < 1e-6 * real(&fmu, &mut p, "E_stored"));
    assert!(p.log_contains("dog engaging"), "{:?}", p.log());
}

/// A large speed difference: the cone closes it with its limited torque,
/// then the gear engages; the cone's slip work is booked in E_sync.
#[test]
fn cone_synchronizes_a_large_speed_difference() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "cone", 30.0 / 3.6, |p| p.set_integer(&[fmu.vr("sync_start")], &[0]).unwrap());
    // the input shaft is at rest: about 1300 r/min below the gear
    p.set_integer(&[fmu.vr("sync_cmd")], &[1]).unwrap();
    let mut clock = Clock::new(H);
    while int(&fmu, &mut p, "sync_state") != 1 {
        let t = clock.step(&mut p);
        assert!(t < 3.0, "not engaged after 3 s");
    }
    let e_sync = real(&fmu, &mut p, "E_sync");
    eprintln!("engagement from standstill of the input shaft: {:.3} s, cone loss {e_sync:.1} J", clock.t);
    assert!(e_sync > 10.0);
    assert!(real(&fmu, &mut p, "E_residual").abs() < 1e-6 * (e_sync + real(&fmu, &mut p, "E_stored")));
}

/// A neutral command while 50 N.m pass S0: the dog stays in gear until the
/// torque falls below T_sync_release, then S0 goes to neutral.
#[test]
fn loaded_synchronizer_stays_in_gear() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "held", 30.0 / 3.6, |_| {});
    let i1 = real(&fmu, &mut p, "i1");
    let mut clock = Clock::new(H);
    // ramp to 50 N.m at the input shaft over 1 s (no shuffle excitation)
    while clock.t < 2.0 {
        set_real(&fmu, &mut p, "T_isg_req", 50.0 / i1 * clock.t.min(1.0));
        clock.step(&mut p);
    }
    let t_s = real(&fmu, &mut p, "T_sync");
    assert!((t_s - 50.0).abs() < 5.0, "torque through S0 {t_s}");
    p.set_integer(&[fmu.vr("sync_cmd")], &[0]).unwrap();
    while clock.t < 2.5 {
        let t = clock.step(&mut p);
        assert_eq!(
            int(&fmu, &mut p, "sync_state"),
            1,
            "left gear under {:.1} N.m at {t:.3} s",
            real(&fmu, &mut p, "T_sync")
        );
    }
    assert!(p.log_contains("held in gear 1"), "{:?}", p.log());
    set_real(&fmu, &mut p, "T_isg_req", 0.0);
    let t_unload = clock.t;
    while int(&fmu, &mut p, "sync_state") != 0 {
        let t = clock.step(&mut p);
        assert!(t < t_unload + 0.3, "still in gear 0.3 s after unloading");
    }
    eprintln!("neutral {:.3} s after the ISG request went to zero", clock.t - t_unload);
    assert!(real(&fmu, &mut p, "T_sync").abs() <= 10.0);
}

/// In gear at 40 km/h, the clutch closed on the stopped engine with the
/// ignition on: returns (engine_state, w_eng, max |T_clutch|) after 1.5 s.
fn drag_start(fmu: &Arc<Fmu>, name: &str, fault: Option<&str>) -> (i32, f64, f64, Instance) {
    let mut p = rolling(fmu, name, 40.0 / 3.6, |p| {
        if let Some(f) = fault {
            p.set_boolean(&[fmu.vr(f)], &[true]).unwrap();
        }
    });
    p.set_boolean(&[fmu.vr("ign_enable")], &[true]).unwrap();
    set_real(fmu, &mut p, "p_clutch_cmd", 0.3e6);
    let mut tc_max = 0.0f64;
    Clock::new(0.01).until(&mut p, 1.5, |p, _| tc_max = tc_max.max(real(fmu, p, "T_clutch").abs()));
    (int(fmu, &mut p, "engine_state"), real(fmu, &mut p, "w_eng"), tc_max, p)
}

/// The TCU's clutch state on a drag start: open below the kiss point of
/// the measured pressure, locked once the measured slip stayed below
/// dn_clutch_lock for t_clutch_lock_debounce (the rule replayed on the
/// measured values, step by step), after the true lock; with
/// clutch_state_inferred off, the true state one frame (t_meas_delay) old.
#[test]
fn tcu_infers_the_clutch_state() {
    let fmu = fmu();
    let record = |name: &str, inferred: bool| {
        let mut p = rolling(&fmu, name, 40.0 / 3.6, |p| {
            p.set_boolean(&[fmu.vr("clutch_state_inferred")], &[inferred]).unwrap()
        });
        p.set_boolean(&[fmu.vr("ign_enable")], &[true]).unwrap();
        set_real(&fmu, &mut p, "p_clutch_cmd", 0.3e6);
        let params = ["dn_clutch_lock", "t_clutch_lock_debounce", "p_clutch_kiss"].map(|n| real(&fmu, &mut p, n));
        let mut rows = Vec::new();
        Clock::new(0.01).until(&mut p, 1.5, |p, _| {
            let dn = (real(&fmu, p, "w_eng_meas") - real(&fmu, p, "w_in_meas")).abs() / RPM;
            rows.push((
                int(&fmu, p, "clutch_state"),
                int(&fmu, p, "clutch_state_meas"),
                dn,
                real(&fmu, p, "p_clutch_meas"),
            ));
        });
        (params, rows)
    };
    let ([dn_lock, t_deb, p_kiss], rows) = record("tcu", true);
    assert!(dn_lock > 0.0 && t_deb > 0.0 && p_kiss > 0.0);
    let mut t_below = 0.0;
    for (k, &(_, meas, dn, p)) in rows.iter().enumerate() {
        t_below = if p >= p_kiss && dn < dn_lock { t_below + 0.01 } else { 0.0 };
        let expected = if p < p_kiss {
            0
        } else if t_below >= t_deb - 1e-9 {
            2
        } else {
            1
        };
        assert_eq!(meas, expected, "step {k}: slip {dn:.2} r/min, {p:.0} Pa");
    }
    let true_lock = rows.iter().position(|r| r.0 == 2).expect("never locked");
    let meas_lock = rows.iter().position(|r| r.1 == 2).expect("the TCU never reported the lock");
    let meas_slip = rows.iter().position(|r| r.1 == 1).expect("the TCU never reported a slip");
    eprintln!("drag start: true lock at step {true_lock}, the TCU's at step {meas_lock}");
    assert!(meas_lock > true_lock, "the TCU reported the lock before it happened");
    assert!(rows[..meas_slip].iter().all(|r| r.1 == 0), "open before the kiss point");
    let (_, rows) = record("tcu-true", false);
    for k in 1..rows.len() {
        assert_eq!(rows[k].1, rows[k - 1].0, "step {k}: not the true state of the step before");
    }
}

#[test]
fn fault_engine_no_fire() {
    let fmu = fmu();
    let (state, w, _, _) = drag_start(&fmu, "healthy", None);
    assert_eq!(state, 2, "the healthy engine fires");
    assert!(w > 751.0 * RPM);
    let (state, w, _, p) = drag_start(&fmu, "no_fire", Some("fault_engine_no_fire"));
    assert_eq!(state, 1, "turning, never firing");
    assert!(w > 751.0 * RPM, "dragged above the ignition speed: {:.0} r/min", w / RPM);
    assert!(p.log_contains("fault_engine_no_fire"), "{:?}", p.log());
}

#[test]
fn fault_clutch_stuck_open() {
    let fmu = fmu();
    let (_, w, tc, p) = drag_start(&fmu, "stuck", Some("fault_clutch_stuck_open"));
    assert_eq!(w, 0.0, "the engine must not turn");
    assert_eq!(tc, 0.0, "no clutch torque");
    assert!(real(&fmu, &mut { p }, "p_clutch") > 0.2e6, "pressure still builds");
    let (_, _, _, p) = drag_start(&fmu, "stuck2", Some("fault_clutch_stuck_open"));
    assert!(p.log_contains("fault_clutch_stuck_open"), "{:?}", p.log());
}

#[test]
fn fault_sync_blocked() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "blocked", 20.0 / 3.6, |p| {
        p.set_integer(&[fmu.vr("sync_start")], &[0]).unwrap();
        p.set_boolean(&[fmu.vr("fault_sync_blocked")], &[true]).unwrap();
    });
    p.set_integer(&[fmu.vr("sync_cmd")], &[1]).unwrap();
    Clock::new(0.01).until(&mut p, 2.0, |p, t| assert_eq!(int(&fmu, p, "sync_state"), 0, "engaged at {t:.2} s"));
    assert!(p.log_contains("fault_sync_blocked"), "{:?}", p.log());
}

/// Every output of the HCU's frames: the `*_meas` signals and the alive
/// counters.
fn frame_outputs(fmu: &Fmu) -> (Vec<u32>, Vec<u32>) {
    let reals = [
        "v_veh_meas",
        "a_veh_meas",
        "w_eng_meas",
        "w_in_meas",
        "w_out_meas",
        "p_clutch_meas",
        "T_eng_meas",
        "T_isg_meas",
        "T_tm_meas",
    ];
    let ints = [
        "clutch_state_meas",
        "sync_state_meas",
        "engine_state_meas",
        "alive_ecu",
        "alive_mcu_isg",
        "alive_mcu_tm",
        "alive_tcu",
        "alive_esc",
    ];
    (reals.iter().map(|n| fmu.vr(n)).collect(), ints.iter().map(|n| fmu.vr(n)).collect())
}

/// The values of [`frame_outputs`], Reals as bit patterns.
fn frame_values(p: &mut Instance, vrs: &(Vec<u32>, Vec<u32>)) -> Vec<u64> {
    let (mut r, mut i) = (vec![0.0; vrs.0.len()], vec![0; vrs.1.len()]);
    p.get_real(&vrs.0, &mut r).unwrap();
    p.get_integer(&vrs.1, &mut i).unwrap();
    r.iter().map(|x| x.to_bits()).chain(i.iter().map(|&k| k as u32 as u64)).collect()
}

/// From fault_meas_dropout_t on every frame is lost: all measurements and
/// alive counters freeze (the true speed keeps moving).
#[test]
fn fault_meas_dropout_freezes_every_frame() {
    let fmu = fmu();
    let vrs = frame_outputs(&fmu);
    let mut p = rolling(&fmu, "dropout", 5.0, |p| set_real(&fmu, p, "fault_meas_dropout_t", 0.5));
    set_real(&fmu, &mut p, "T_tm_req", 150.0);
    let (mut frozen, mut moved, mut before) = (None, 0.0f64, Vec::new());
    Clock::new(0.01).until(&mut p, 1.0 - 1e-9, |p, t| {
        let v = frame_values(p, &vrs);
        if t >= 0.5 - 1e-9 {
            let f = frozen.get_or_insert_with(|| before.clone());
            assert_eq!(&v, f, "a measurement or counter moved after the dropout at {t:.2} s");
            moved = moved.max((real(&fmu, p, "w_out") - f64::from_bits(v[4])).abs());
        }
        before = v;
    });
    assert!(moved > 1.0, "the true speed must keep moving: {moved}");
    assert!(p.log_contains("fault_meas_dropout_t"), "{:?}", p.log());
}

/// Alive counters of the five ECUs (engine, MCU ISG, MCU TM, TCU, ESC).
const ALIVE: [&str; 5] = ["alive_ecu", "alive_mcu_isg", "alive_mcu_tm", "alive_tcu", "alive_esc"];

/// The signals of each ECU's frame, by FMI name, in the order of [`ALIVE`].
const FRAME_SIGNALS: [&[&str]; 5] = [
    &["w_eng_meas", "T_eng_meas", "engine_state_meas"],
    &["T_isg_meas"],
    &["T_tm_meas"],
    &["w_in_meas", "w_out_meas", "p_clutch_meas", "clutch_state_meas", "sync_state_meas"],
    &["v_veh_meas", "a_veh_meas"],
];

/// A cruise at 60 km/h in gear 1 on a TM torque ramp (the measured values
/// change at every frame) over `steps` communication steps of 10 ms (one
/// frame each), with `setup` before initialization: per step, per ECU,
/// (alive counter, the frame's signals as bit patterns).
fn cruise_frames(
    fmu: &Arc<Fmu>,
    name: &str,
    steps: usize,
    setup: impl FnOnce(&mut Instance),
) -> Vec<Vec<(i32, Vec<u64>)>> {
    let mut p = rolling(fmu, name, 60.0 / 3.6, setup);
    let value = |p: &mut Instance, n: &str| -> u64 {
        let v = fmu.vr(n);
        if n.ends_with("state_meas") {
            let mut i = [0];
            p.get_integer(&[v], &mut i).unwrap();
            i[0] as u32 as u64
        } else {
            let mut r = [0.0];
            p.get_real(&[v], &mut r).unwrap();
            r[0].to_bits()
        }
    };
    let mut out = Vec::with_capacity(steps);
    let mut clock = Clock::new(0.01);
    for k in 0..steps {
        // road load at 60 km/h plus a slow ripple: every signal keeps moving
        set_real(fmu, &mut p, "T_tm_req", 45.0 + 20.0 * (k as f64 * 0.013).sin());
        set_real(fmu, &mut p, "T_isg_req", 5.0 * (k as f64 * 0.017).sin());
        clock.step(&mut p);
        out.push(
            (0..5)
                .map(|e| (int(fmu, &mut p, ALIVE[e]), FRAME_SIGNALS[e].iter().map(|n| value(&mut p, n)).collect()))
                .collect(),
        );
    }
    out
}

/// Without losses every counter advances by one each 10 ms frame, also
/// while the values do not change (the engine's frame on a cruise with the
/// engine stopped: w_eng_meas, T_eng_meas and engine_state_meas constant,
/// the crank sensor's noise off).
#[test]
fn alive_counters_advance_every_frame() {
    let fmu = fmu();
    let run = cruise_frames(&fmu, "alive", 500, |p| set_real(&fmu, p, "sigma_w_eng", 0.0));
    for w in run.windows(2) {
        for e in 0..5 {
            assert_eq!(w[1][e].0, (w[0][e].0 + 1) % 16, "{} did not advance", ALIVE[e]);
        }
        assert_eq!(w[1][0].1, w[0][0].1, "the stopped engine's frame values are constant");
    }
    assert_eq!(run[0][3].0, 1, "frame 1 at 10 ms");
}

/// Measured minus true speed (the true one t_meas_delay = one 10 ms step
/// earlier) on a cruise, for the output shaft [r/min] and the vehicle
/// [km/h]: (mean, standard deviation, largest |difference|, largest
/// distance of a measurement from a multiple of the resolution).
fn sensor_errors(fmu: &Arc<Fmu>, name: &str, setup: impl FnOnce(&mut Instance)) -> [(f64, f64, f64, f64); 2] {
    let mut p = rolling(fmu, name, 60.0 / 3.6, setup);
    let signals = [("w_out", 1.0 / RPM, "res_w_out"), ("v_veh", 3.6, "res_v_veh")];
    let res: Vec<f64> = signals.iter().map(|s| real(fmu, &mut p, s.2)).collect();
    let mut d: [Vec<f64>; 2] = Default::default();
    let mut off_grid = [0.0f64; 2];
    let mut last = [real(fmu, &mut p, "w_out"), real(fmu, &mut p, "v_veh")];
    set_real(fmu, &mut p, "T_tm_req", 45.0);
    let mut clock = Clock::new(0.01);
    for _ in 0..3000 {
        clock.step(&mut p);
        for (i, (n, scale, _)) in signals.iter().enumerate() {
            let meas = real(fmu, &mut p, &format!("{n}_meas")) * scale;
            d[i].push(meas - last[i] * scale);
            if res[i] > 0.0 {
                off_grid[i] = off_grid[i].max((meas / res[i] - (meas / res[i]).round()).abs());
            }
            last[i] = real(fmu, &mut p, n);
        }
    }
    [0, 1].map(|i| {
        let n = d[i].len() as f64;
        let mean = d[i].iter().sum::<f64>() / n;
        let sd = (d[i].iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        (mean, sd, d[i].iter().fold(0.0f64, |a, x| a.max(x.abs())), off_grid[i])
    })
}

/// The speed signals carry their resolution and seeded Gaussian noise: on
/// the grid of the resolution, the error's spread that of noise plus
/// rounding (the hcu preset: 0.5 r/min and 0.25 r/min for the output shaft,
/// 0.01 km/h and 0.005 km/h for the vehicle), within half a resolution
/// without noise, exact with both off.
#[test]
fn sensor_resolution_and_noise() {
    let fmu = fmu();
    let [w, v] = sensor_errors(&fmu, "noise", |p| apply_preset(&fmu, p, "hcu"));
    eprintln!(
        "w_out_meas - w_out: mean {:.3} sd {:.3} max {:.3} r/min; v_veh_meas - v_veh: mean {:.4} sd {:.4} max \
        {:.4} km/h",
        w.0, w.1, w.2, v.0, v.1, v.2
    );
    for ((mean, sd, _, off_grid), (res, sigma)) in [w, v].into_iter().zip([(0.5, 0.25), (0.01, 0.005)]) {
        let expected = (sigma * sigma + res * res / 12.0f64).sqrt();
        assert!(off_grid < 1e-6, "a measurement {off_grid} resolutions off the grid");
        assert!(
            mean.abs() < 0.1 * expected && (sd - expected).abs() < 0.1 * expected,
            "mean {mean}, sd {sd}, expected {expected}"
        );
    }
    let [w, v] = sensor_errors(&fmu, "rounding", |p| {
        apply_preset(&fmu, p, "hcu");
        set_real(&fmu, p, "sigma_w_out", 0.0);
        set_real(&fmu, p, "sigma_v_veh", 0.0);
    });
    assert!(w.2 <= 0.25 + 1e-9 && v.2 <= 0.005 + 1e-9, "rounding alone: {} r/min, {} km/h", w.2, v.2);
    let [w, v] = sensor_errors(&fmu, "exact", |p| {
        for n in ["res_w_out", "sigma_w_out", "res_v_veh", "sigma_v_veh"] {
            set_real(&fmu, p, n, 0.0);
        }
    });
    assert!(w.2 == 0.0 && v.2 == 0.0, "both off: the delayed true speed ({} r/min, {} km/h)", w.2, v.2);
}

/// frame_loss_p = 0.1 over 10,000 frames per ECU: the counter keeps its
/// value for about one frame in ten (within 3 sigma of the binomial), and
/// exactly then the frame's signals keep theirs; a frame received after
/// losses carries the sender's counter (a jump of 1 + the frames lost).
#[test]
fn frame_loss_keeps_counter_and_values() {
    let fmu = fmu();
    let n = 10_000;
    let run = cruise_frames(&fmu, "loss", n + 1, |p| set_real(&fmu, p, "frame_loss_p", 0.1));
    let sigma = (n as f64 * 0.1 * 0.9).sqrt();
    for e in 0..5 {
        let mut lost = 0;
        let mut run_len = 0;
        for w in run.windows(2) {
            let (a, b) = (&w[0][e], &w[1][e]);
            if b.0 == a.0 {
                lost += 1;
                run_len += 1;
                assert_eq!(b.1, a.1, "{}: counter kept, values changed", ALIVE[e]);
            } else {
                assert_eq!(b.0, (a.0 + 1 + run_len) % 16, "{}: received after {run_len} lost frames", ALIVE[e]);
                run_len = 0;
            }
        }
        eprintln!("{}: {lost} of {n} frames lost (expected {:.0} +- {:.0})", ALIVE[e], 0.1 * n as f64, 3.0 * sigma);
        assert!((lost as f64 - 0.1 * n as f64).abs() <= 3.0 * sigma, "{}: {lost} frames lost", ALIVE[e]);
    }
}

/// Frame losses are drawn from noise_seed: the same seed gives the same
/// frames bit for bit, another seed other losses.
#[test]
fn frame_losses_follow_the_seed() {
    let fmu = fmu();
    let seeded = |seed: i32| {
        cruise_frames(&fmu, &format!("seed{seed}"), 1000, |p| {
            set_real(&fmu, p, "frame_loss_p", 0.2);
            p.set_integer(&[fmu.vr("noise_seed")], &[seed]).unwrap();
        })
    };
    let (a, b, c) = (seeded(7), seeded(7), seeded(8));
    assert!(a == b, "same seed, different runs");
    assert!(a != c, "seeds 7 and 8 gave the same frames");
}

#[test]
fn fault_isg_derate_limits_the_isg() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "derate", 5.0, |p| set_real(&fmu, p, "fault_isg_derate", 0.5));
    set_real(&fmu, &mut p, "T_isg_req", 150.0);
    Clock::new(0.01).until(&mut p, 0.3, |_, _| {});
    let t_isg = real(&fmu, &mut p, "T_isg");
    assert!((t_isg - 75.0).abs() < 1e-6, "derated ISG torque {t_isg}");
    assert!(p.log_contains("fault_isg_derate"), "{:?}", p.log());
}

/// The MCUs report their estimates: in steady state T_isg_meas and
/// T_tm_meas are the delivered torques times 1 + the relative error plus
/// the offset (the hcu preset: a few percent and below 1 N.m), not the
/// torques.
#[test]
fn mcu_torque_reports_are_estimates() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "mcu", 10.0, |p| apply_preset(&fmu, p, "hcu"));
    set_real(&fmu, &mut p, "T_tm_req", 80.0);
    set_real(&fmu, &mut p, "T_isg_req", 20.0);
    Clock::new(0.01).until(&mut p, 0.5, |_, _| {});
    for m in ["isg", "tm"] {
        let (err, off) =
            (real(&fmu, &mut p, &format!("T_{m}_report_err")), real(&fmu, &mut p, &format!("T_{m}_report_offset")));
        assert!((0.01..=0.05).contains(&err.abs()) && off.abs() <= 1.0 && off != 0.0, "{m}: defaults {err}, {off} N.m");
        let (t, t_meas) = (real(&fmu, &mut p, &format!("T_{m}")), real(&fmu, &mut p, &format!("T_{m}_meas")));
        assert!(t.abs() > 10.0, "{m}: torque {t}");
        assert!((t_meas - (t * (1.0 + err) + off)).abs() < 1e-9, "{m}: report {t_meas} of {t} N.m");
        assert!((t_meas - t).abs() > 0.5, "{m}: the report is the torque itself");
    }
}

/// A brake step at 0.1 s while rolling: no brake torque before t_cmd_delay +
/// t_brake_dead, then the first-order lag: 63 % of the step one tau_brake
/// later, within one step (the step is small enough that the rate limit
/// does not bind); the loss is booked in E_brake.
#[test]
fn brake_step_waits_for_dead_time_and_lag() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "brake", 10.0, |_| {});
    let (bus, dead, tau, rate) = (
        real(&fmu, &mut p, "t_cmd_delay"),
        real(&fmu, &mut p, "t_brake_dead"),
        real(&fmu, &mut p, "tau_brake"),
        real(&fmu, &mut p, "dTdt_brake_max"),
    );
    assert!((0.02..=0.03).contains(&dead) && (0.05..=0.1).contains(&tau), "defaults: dead time {dead} s, lag {tau} s");
    let step = 500.0;
    assert!(step / tau < rate, "the rate limit {rate} N.m/s would bind");
    let t0 = 0.1;
    let mut clock = Clock::new(H);
    let (mut first, mut t63) = (None, None);
    while clock.t < 0.8 - 1e-9 {
        if (clock.t - t0).abs() < 1e-9 {
            set_real(&fmu, &mut p, "T_brake_req", step);
        }
        let t = clock.step(&mut p);
        let tb = real(&fmu, &mut p, "T_brake");
        if t <= t0 + bus + dead + 1e-9 {
            assert_eq!(tb, 0.0, "brake torque {tb} at t = {t:.3} s, before bus + dead time");
        } else if first.is_none() && tb > 0.0 {
            first = Some(t);
        }
        if t63.is_none() && tb >= step * (1.0 - (-1.0f64).exp()) {
            t63 = Some(t);
        }
    }
    let (first, t63) = (first.expect("no brake torque"), t63.expect("63 % never reached"));
    let expected = t0 + bus + dead + tau;
    eprintln!("brake step: first torque at {first:.3} s, 63 % at {t63:.3} s (dead times + tau: {expected:.3} s)");
    assert!(first <= t0 + bus + dead + H + 1e-9, "first brake torque at {first:.3} s");
    assert!((t63 - expected).abs() <= H + 1e-9, "63 % at {t63:.3} s, expected {expected:.3} s");
    assert!((real(&fmu, &mut p, "T_brake") - step).abs() < 1e-3 * step);
    let e_brake = real(&fmu, &mut p, "E_brake");
    assert!(e_brake > 0.0);
    assert!(real(&fmu, &mut p, "E_residual").abs() < 1e-9 * (e_brake + real(&fmu, &mut p, "E_stored")));
}

/// A car at rest held by the brake does not move under 100 N.m of TM
/// torque (about 800 N.m at the wheels, below the brake torque): the
/// half shafts wind up, the wheels stay at rest; released, it drives off
/// forwards (no roll-back at any time).
#[test]
fn brake_holds_the_car_at_standstill() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "hold", 0.0, |_| {});
    let (i2, i0) = (real(&fmu, &mut p, "i2"), real(&fmu, &mut p, "i0"));
    set_real(&fmu, &mut p, "T_brake_req", 1500.0);
    let mut clock = Clock::new(0.01);
    clock.until(&mut p, 0.5, |_, _| {});
    assert!((real(&fmu, &mut p, "T_brake") - 0.0).abs() < 1e-12, "at rest and undriven the brake carries no torque");
    set_real(&fmu, &mut p, "T_tm_req", 100.0);
    clock.until(&mut p, 3.5, |p, t| {
        for n in ["v_veh", "w_wheel"] {
            assert_eq!(real(&fmu, p, n), 0.0, "{n} moved at {t:.2} s");
        }
        // the distance integrates the midpoint wheel speed, zero to round-off
        assert!(real(&fmu, p, "x_veh").abs() < 1e-12, "x_veh {} m at {t:.2} s", real(&fmu, p, "x_veh"));
    });
    let t_sh = real(&fmu, &mut p, "T_shaft");
    assert!(
        (t_sh - 100.0 * i2 * i0).abs() < 0.05 * 100.0 * i2 * i0,
        "the TM torque reaches the wheels: T_shaft {t_sh:.1} N.m"
    );
    // the wheel friction holding the shaft torque is shared between the
    // brake and the rolling resistance in proportion to their capacities
    let c_roll =
        real(&fmu, &mut p, "m") * real(&fmu, &mut p, "g") * real(&fmu, &mut p, "f_roll") * real(&fmu, &mut p, "r");
    let share = t_sh * 1500.0 / (1500.0 + c_roll);
    assert!(
        (real(&fmu, &mut p, "T_brake") - share).abs() < 0.01 * share,
        "the brake holds its share {share:.1} N.m of the shaft torque"
    );
    set_real(&fmu, &mut p, "T_brake_req", 0.0);
    let mut v_min = 0.0f64;
    clock.until(&mut p, 5.0, |p, _| v_min = v_min.min(real(&fmu, p, "v_veh")));
    assert!(v_min >= 0.0, "roll-back to {v_min} m/s");
    assert!(real(&fmu, &mut p, "v_veh") > 0.5, "released, the car drives off");
}

/// Bad values of the new parameters: refused when set (outside min/max) and
/// the run does not start.
#[test]
fn bad_realism_parameters_are_refused() {
    let fmu = fmu();
    for (name, bad) in [
        ("t_cmd_delay", -0.01),
        ("t_meas_delay", -1e-3),
        ("t_clutch_fill", 1.5),
        ("fault_isg_derate", 1.2),
        ("T_sync_cone", f64::NAN),
        ("t_brake_dead", -0.01),
        ("tau_brake", f64::NAN),
        ("dTdt_brake_max", -1.0),
    ] {
        let mut p = start(&fmu, name);
        assert!(p.set_real(&[fmu.vr(name)], &[bad]).is_err(), "{name} = {bad} accepted");
        p.initialize(0.0, None).expect("the refused value left the default in place");
    }
}

/// The ideal preset set by name through the C ABI is the idealised plant:
/// the measurement is the true value at once, and a gear engages as soon
/// as it is synchronous.
#[test]
fn ideal_preset_through_the_c_abi() {
    let fmu = fmu();
    let mut p = rolling(&fmu, "ideal", 10.0, |p| apply_preset(&fmu, p, "ideal"));
    set_real(&fmu, &mut p, "T_tm_req", 100.0);
    p.do_step(0.0, 0.01).unwrap();
    assert_eq!(real(&fmu, &mut p, "w_out_meas"), real(&fmu, &mut p, "w_out"));
    assert_eq!(real(&fmu, &mut p, "T_eng_meas"), real(&fmu, &mut p, "T_eng"));
    assert_eq!(real(&fmu, &mut p, "T_tm_meas"), real(&fmu, &mut p, "T_tm"));
    assert!(real(&fmu, &mut p, "T_tm") > 50.0, "no dead time: torque within one step");
}
