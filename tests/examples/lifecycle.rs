//! Lifecycle cycles of each FMU, for leak and invalid-access checks under
//! valgrind (scripts/memcheck.sh):
//!
//! ```text
//! cargo run --release -p tests --example lifecycle -- [CYCLES]
//! ```
//!
//! One cycle per FMU: instantiate, setupExperiment, enter/exit
//! initialization, set inputs and step 20 times, a refused call (logged),
//! getFMUstate, serialize, deserialize into a second state, setFMUstate,
//! step on, free one state and leave the other to fmi2FreeInstance (which
//! frees it), overwrite a state in place, reset and initialize again,
//! terminate, free. Every 10th cycle also refuses a few bad
//! fmi2Instantiate calls and deserializes a garbage blob. Default: 1000
//! cycles per FMU.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use host::raw;

fn cycle(l: &Loaded, k: usize) {
    let mut inst = l.instantiate(&format!("cycle-{k}"));
    inst.setup_experiment(0.0, Some(100.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let inputs: Vec<u32> =
        l.vars.iter().filter(|v| v.ty == Ty::Real && v.causality == Causality::Input).map(|v| v.vr).collect();
    let outs = l.outputs(Ty::Real);
    let mut y = vec![0.0; outs.len()];
    let mut t = 0.0;
    let h = 0.01;
    let mut step = |inst: &mut host::Instance, n: usize, t: &mut f64| {
        for j in 0..n {
            let u: Vec<f64> =
                inputs.iter().enumerate().map(|(i, _)| ((j + i) as f64 * 0.1).sin().abs() * 5.0).collect();
            inst.set_real(&inputs, &u).unwrap();
            inst.do_step(*t, h).unwrap();
            *t += h;
            inst.get_real(&outs, &mut y).unwrap();
        }
    };
    step(&mut inst, 20, &mut t);
    // A refused call: logged, nothing changes.
    inst.do_step(t + 1.0, h).unwrap_err();
    let s1 = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&s1).unwrap();
    let s2 = inst.deserialize_fmu_state(&bytes).unwrap();
    step(&mut inst, 5, &mut t);
    inst.set_fmu_state(&s2).unwrap();
    t = inst.last_successful_time().unwrap();
    step(&mut inst, 5, &mut t);
    let mut s1 = s1;
    inst.update_fmu_state(&mut s1).unwrap();
    inst.free_fmu_state(s2).unwrap();
    if k.is_multiple_of(10) {
        assert!(inst.deserialize_fmu_state(b"{\"format\":\"dht-fmi-fmustate\",\"version\":1,garbage").is_err());
        let sink = host::LogSink::new();
        let cb = sink.callbacks();
        let api = *l.fmu.api();
        let c = unsafe {
            (api.fmi2Instantiate)(
                c"bad".as_ptr(),
                raw::FMI2_CO_SIMULATION,
                c"{wrong}".as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        assert!(c.is_null() && !sink.take().is_empty());
    }
    inst.reset().unwrap();
    inst.initialize(0.0, None).unwrap();
    t = 0.0;
    step(&mut inst, 3, &mut t);
    inst.terminate().unwrap();
    // s1 is left to fmi2FreeInstance (drop of `inst`).
    let _ = s1;
    assert!(!inst.log().is_empty());
}

fn main() {
    let cycles: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let key = "DHT_TESTS_PASSTHROUGH_FMU_SO";
    if std::env::var_os(key).is_none() {
        // target/<profile>/examples/lifecycle -> target/<profile>/
        let exe = std::env::current_exe().unwrap();
        let so = exe.parent().and_then(|d| d.parent()).unwrap().join("libtests_passthrough_fmu.so");
        std::env::set_var(key, so);
    }
    for id in ALL {
        let l = load(id);
        let t0 = std::time::Instant::now();
        for k in 0..cycles {
            cycle(&l, k);
        }
        println!("{id}: {cycles} cycles in {:.2} s", t0.elapsed().as_secs_f64());
    }
}
