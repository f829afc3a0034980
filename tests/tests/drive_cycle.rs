//! DhtDriveCycle.fmu through the C ABI: it plays the WLTC exactly as the
//! project's masters feed the controllers (v_target at the nominal times
//! round(k h, 9), bit for bit, with the FMU's time advanced as t += h);
//! FMU state round trip (get/set and serialize into a fresh instance);
//! several instances in threads; bad input (a missing or undrivable trace,
//! no resource location, a null String, a wrong GUID, an unknown value
//! reference, a call out of sequence): fmi2Error with a log message.

mod common;

use common::*;
use eval::cycle::load_wltc;
use host::{raw, Instance, LogSink, Status};
use std::ffi::{c_char, CString};
use std::sync::Arc;

const H: f64 = 0.01;
const STEPS: usize = 180_000;

fn set_string(inst: &mut Instance, vr: u32, text: Option<&str>) -> i32 {
    let owned = text.map(|t| CString::new(t).unwrap());
    let p: *const c_char = owned.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
    // SAFETY: a live instance, one value reference and one string pointer.
    unsafe { (inst.api().fmi2SetString)(inst.component(), &vr, 1, &p) }
}

fn get_string(inst: &mut Instance, vr: u32) -> Option<String> {
    let mut p: *const c_char = std::ptr::null();
    // SAFETY: as above; the FMU owns the returned text until its next call.
    let st = unsafe { (inst.api().fmi2GetString)(inst.component(), &vr, 1, &mut p) };
    (st == 0 && !p.is_null()).then(|| unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// v_target of `n` steps from an initialized instance.
fn play(inst: &mut Instance, vr: u32, n: usize) -> Vec<u64> {
    let mut out = Vec::with_capacity(n);
    let mut t = 0.0;
    for _ in 0..n {
        out.push(inst.real(vr).unwrap().to_bits());
        inst.do_step(t, H).unwrap();
        t += H;
    }
    out
}

#[test]
fn plays_the_wltc_as_the_masters_feed_it() {
    let l = load(CYCLE);
    let vr = l.fmu.vr("v_target");
    let mut inst = l.instantiate("wltc");
    inst.initialize(0.0, Some(1800.0)).unwrap();
    assert_eq!(get_string(&mut inst, l.fmu.vr("cycle_file")).as_deref(), Some(""));
    let got = play(&mut inst, vr, STEPS);
    let c = load_wltc(None).unwrap();
    for (k, g) in got.iter().enumerate() {
        let nominal = ((k as f64 * H) * 1e9).round_ties_even() / 1e9;
        assert_eq!(*g, c.v_target(nominal).to_bits(), "step {k}");
    }
    assert_eq!(inst.real(l.fmu.vr("cycle_t_end")).unwrap(), 1800.0);
}

#[test]
fn state_round_trip_and_instances_in_threads() {
    let l = load(CYCLE);
    let vr = l.fmu.vr("v_target");
    let mut a = l.instantiate("a");
    a.initialize(0.0, None).unwrap();
    let reference = play(&mut a, vr, 60_000);
    // restore a state taken at 300 s and rerun; serialize it into a fresh instance and continue
    let mut b = l.instantiate("b");
    b.initialize(0.0, None).unwrap();
    assert_eq!(play(&mut b, vr, 30_000), reference[..30_000]);
    let s = b.get_fmu_state().unwrap();
    let bytes = b.serialize_fmu_state(&s).unwrap();
    let mut t = (0..30_000).fold(0.0, |t, _| t + H);
    let mut rest = Vec::new();
    for _ in 0..30_000 {
        rest.push(b.real(vr).unwrap().to_bits());
        b.do_step(t, H).unwrap();
        t += H;
    }
    assert_eq!(rest, reference[30_000..]);
    b.set_fmu_state(&s).unwrap();
    assert_eq!(b.real(vr).unwrap().to_bits(), reference[30_000]);
    b.free_fmu_state(s).unwrap();
    let mut fresh = l.instantiate("fresh");
    let s2 = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&s2).unwrap();
    let mut t = (0..30_000).fold(0.0, |t, _| t + H);
    let mut cont = Vec::new();
    for _ in 0..30_000 {
        cont.push(fresh.real(vr).unwrap().to_bits());
        fresh.do_step(t, H).unwrap();
        t += H;
    }
    assert_eq!(cont, reference[30_000..]);
    fresh.free_fmu_state(s2).unwrap();

    let reference = Arc::new(reference);
    let handles: Vec<_> = (0..4)
        .map(|n| {
            let (l, reference) = (Arc::clone(&l), Arc::clone(&reference));
            std::thread::spawn(move || {
                let mut insts: Vec<Instance> = (0..2).map(|k| l.instantiate(&format!("thread{n}-{k}"))).collect();
                for i in &mut insts {
                    i.initialize(0.0, None).unwrap();
                }
                let mut t = 0.0;
                for k in 0..reference.len() {
                    for i in &mut insts {
                        assert_eq!(i.real(vr).unwrap().to_bits(), reference[k], "thread {n}, step {k}");
                        i.do_step(t, H).unwrap();
                    }
                    t += H;
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

#[test]
fn bad_input_is_an_error_with_a_message() {
    let l = load(CYCLE);
    let file = l.fmu.vr("cycle_file");
    // a trace that is not in the resources
    let mut inst = l.instantiate("missing");
    assert_eq!(set_string(&mut inst, file, Some("missing.csv")), 0);
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    assert!(inst.exit_initialization_mode().is_err());
    assert!(
        inst.log_contains("fmi2ExitInitializationMode: ") && inst.log_contains("missing.csv: file not found"),
        "{:?}",
        inst.log()
    );
    // an undrivable trace given by its path
    let dir = std::env::temp_dir().join(format!("dht-tests-cycle-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("jump.csv");
    std::fs::write(&bad, "time_s,speed_kmh\n0,0\n1,200\n").unwrap();
    let mut inst = l.instantiate("undrivable");
    assert_eq!(set_string(&mut inst, file, Some(bad.to_str().unwrap())), 0);
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    assert!(inst.exit_initialization_mode().is_err());
    assert!(inst.log_contains("m/s^2"), "{:?}", inst.log());
    // an absolute path to a good trace plays it
    let good = dir.join("ramp.csv");
    std::fs::write(&good, "time_s,speed_kmh\n0,0\n10,36\n").unwrap();
    let mut inst = l.instantiate("ramp");
    assert_eq!(set_string(&mut inst, file, Some(good.to_str().unwrap())), 0);
    inst.initialize(0.0, None).unwrap();
    inst.do_step(0.0, 2.5).unwrap();
    assert_eq!(inst.real(l.fmu.vr("v_target")).unwrap(), 2.5);
    assert_eq!(inst.real(l.fmu.vr("v_target_accel")).unwrap(), 1.0);
    std::fs::remove_dir_all(&dir).unwrap();
    // a null string, a String set after initialization, an unknown value reference, a step before initialization
    let mut inst = l.instantiate("calls");
    assert_eq!(set_string(&mut inst, file, None), 3);
    assert!(
        inst.log_contains("fmi2SetString: value for 'cycle_file' (value reference 10): the string is a null pointer"),
        "{:?}",
        inst.log()
    );
    assert!(inst.do_step(0.0, H).is_err());
    assert!(inst.log_contains("fmi2DoStep: illegal call sequence"), "{:?}", inst.log());
    assert!(inst.set_real(&[999], &[1.0]).is_err());
    assert!(inst.log_contains("fmi2SetReal: unknown value reference 999"), "{:?}", inst.log());
    inst.initialize(0.0, None).unwrap();
    assert_eq!(set_string(&mut inst, file, Some("x.csv")), 3);
    assert!(inst.log_contains("is a fixed parameter and cannot be set"), "{:?}", inst.log());
    assert_eq!(get_string(&mut inst, file).as_deref(), Some(""));
    // a wrong GUID
    let e = l.fmu.instantiate_with("guid", "{00000000-0000-0000-0000-000000000000}", false).err().expect("refused");
    assert!(e.to_string().contains("does not match the GUID"), "{e}");
}

/// Without a resource location (a null fmuResourceLocation) the default
/// trace cannot be found: fmi2ExitInitializationMode refuses with a message.
#[test]
fn no_resource_location_is_an_error() {
    let l = load(CYCLE);
    let api = l.fmu.api();
    let sink = Box::new(LogSink::new());
    let cb: Box<raw::CallbackFunctions> = Box::new(sink.callbacks());
    let guid = CString::new(l.guid.as_str()).unwrap();
    // SAFETY: valid name, GUID and callbacks; a null resource location is allowed by FMI 2.0.
    unsafe {
        let c = (api.fmi2Instantiate)(c"nores".as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &*cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!((api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!((api.fmi2EnterInitializationMode)(c), 0);
        assert_eq!((api.fmi2ExitInitializationMode)(c), 3);
        (api.fmi2FreeInstance)(c);
    }
    let log = sink.records();
    assert!(
        log.iter()
            .any(|r| r.status == Status::Error
                && r.message.starts_with("fmi2ExitInitializationMode: no resources folder")),
        "{log:?}"
    );
}
