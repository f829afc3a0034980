//! FMU state rollback and serialization, bit for bit, through the C ABI of
//! the packaged FMUs (the pass-through FMU is covered by fmi_misuse.rs).
//!
//! Plant (open loop, common::plant_excitation): states saved while the
//! clutch slips and the engine cranks (first step after 2.05 s in that
//! state), slipping with the engine just fired (likewise), locked with the
//! engine running (5.50 s or later) and open with the engine coasting after
//! the fuel cut (7.80 s or later); simulate on, restore, simulate again: identical
//! outputs; serialize, deserialize into a fresh instance, continue:
//! identical outputs.
//!
//! Controllers: plant + controller co-simulated on the WLTC; both states
//! saved in the middle of an E-to-H mode switch (mode 2..6), same checks
//! for the pair.
//!
//! Every check runs through the FMI 2.0 and the FMI 3.0 interface (the
//! same body; host calls fmi2GetFMUstate or fmi3GetFMUState...).

mod common;

use common::*;
use host::{FmiVersion, Instance};

const H: f64 = 0.01;

/// Steps `from..to` of the open-loop plant, outputs after each.
fn run_plant(p: &mut OpenLoopPlant, from: usize, to: usize) -> Vec<Vec<u64>> {
    (from..to)
        .map(|k| {
            p.step(k as f64 * H, H);
            p.outputs()
        })
        .collect()
}

fn assert_same(what: &str, a: &[Vec<u64>], b: &[Vec<u64>]) {
    if let Some(k) = first_difference(a, b) {
        let i = first_difference(&a[k], &b[k]).unwrap_or(0);
        panic!(
            "{what}: records differ first at step {k}, value {i}: {:?} vs {:?}",
            a[k].get(i).map(|x| f64::from_bits(*x)),
            b[k].get(i).map(|x| f64::from_bits(*x))
        );
    }
    assert_eq!(a.len(), b.len());
}

/// Serialize the current state of `inst` and load it into a fresh instance
/// of the same FMU.
fn transplant(l: &Loaded, inst: &mut Instance, name: &str) -> Instance {
    let s = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&s).unwrap();
    inst.free_fmu_state(s).unwrap();
    let mut fresh = l.instantiate(name);
    let s = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&s).unwrap();
    fresh.free_fmu_state(s).unwrap();
    fresh
}

fn plant_rollback(version: FmiVersion) {
    let l = load_as(PLANT, version);
    let (clutch, engine) = (l.vr("clutch_state"), l.vr("engine_state"));
    // (first step at or after which to save, wanted clutch state, wanted
    // engine state); the save step is the first one from there in that
    // state (the fill, dead times and bus latency set when it comes)
    let mut probe = OpenLoopPlant::new(&l, "probe");
    let states: Vec<(i32, i32)> = (0..800)
        .map(|k| {
            probe.step(k as f64 * H, H);
            (probe.inst.integer(clutch).unwrap(), probe.inst.integer(engine).unwrap())
        })
        .collect();
    for (k_from, want_clutch, want_engine) in [(205usize, 1, 1), (205, 1, 2), (550, 2, 2), (780, 0, 1)] {
        let k_save = k_from
            + 1
            + states[k_from..]
                .iter()
                .position(|&s| s == (want_clutch, want_engine))
                .unwrap_or_else(|| panic!("never in state ({want_clutch}, {want_engine}) after step {k_from}"));
        let mut p = OpenLoopPlant::new(&l, "rollback");
        run_plant(&mut p, 0, k_save);
        let (c, e) = (p.inst.integer(clutch).unwrap(), p.inst.integer(engine).unwrap());
        assert_eq!((c, e), (want_clutch, want_engine), "clutch/engine state at t = {} s", k_save as f64 * H);
        let state = p.inst.get_fmu_state().unwrap();
        let first = run_plant(&mut p, k_save, k_save + 300);
        p.inst.set_fmu_state(&state).unwrap();
        if version == FmiVersion::V2 {
            // fmi2GetRealStatus (FMI 3.0 has no status functions: its lastSuccessfulTime is fmi3DoStep's)
            assert_eq!(p.inst.last_successful_time().unwrap(), (k_save - 1) as f64 * H + H);
        }
        let again = run_plant(&mut p, k_save, k_save + 300);
        assert_same(&format!("plant rollback at step {k_save}"), &first, &again);

        // Serialized into a fresh instance.
        p.inst.set_fmu_state(&state).unwrap();
        p.inst.free_fmu_state(state).unwrap();
        let fresh = transplant(&l, &mut p.inst, "rollback-fresh");
        let mut q = OpenLoopPlant::new(&l, "unused");
        q.inst = fresh;
        let third = run_plant(&mut q, k_save, k_save + 300);
        assert_same(&format!("plant deserialized at step {k_save}"), &first, &third);
        // The window must move something: the state is not trivial.
        assert_ne!(first[0], first[first.len() - 1]);
    }
}

/// First step at which the controller's mode is in 3..=6 (inside an
/// E-to-H switch), from a co-simulation from 0.
fn e2h_step(plant: &Loaded, ctrl: &Loaded, limit: usize) -> usize {
    let mode = ctrl.vr("mode");
    let mut cs = CoSim::new(plant, ctrl, "probe");
    for k in 0..limit {
        cs.step();
        let m = cs.ctrl.integer(mode).unwrap();
        if (3..=6).contains(&m) {
            return k + 1;
        }
    }
    panic!("{}: no E-to-H switch within {} s of the WLTC", ctrl.id, limit as f64 * H);
}

fn run_cosim(cs: &mut CoSim, n: usize) -> Vec<Vec<u64>> {
    (0..n)
        .map(|_| {
            cs.step();
            cs.record()
        })
        .collect()
}

fn controller_rollback(id: &'static str, version: FmiVersion) {
    let plant = load_as(PLANT, version);
    let ctrl = load_as(id, version);
    let k_save = e2h_step(&plant, &ctrl, 60_000);
    let mut cs = CoSim::new(&plant, &ctrl, "rb");
    for _ in 0..k_save {
        cs.step();
    }
    let t_save = cs.t;
    let mode = cs.ctrl.integer(ctrl.vr("mode")).unwrap();
    eprintln!("{id} (FMI {version}): states saved at t = {t_save:.2} s in mode {mode}");
    let sp = cs.plant.get_fmu_state().unwrap();
    let sc = cs.ctrl.get_fmu_state().unwrap();
    let first = run_cosim(&mut cs, 500);
    cs.plant.set_fmu_state(&sp).unwrap();
    cs.ctrl.set_fmu_state(&sc).unwrap();
    cs.t = t_save;
    let again = run_cosim(&mut cs, 500);
    assert_same(&format!("{id}: co-simulation rollback"), &first, &again);

    // Serialized into fresh instances of both.
    cs.plant.set_fmu_state(&sp).unwrap();
    cs.ctrl.set_fmu_state(&sc).unwrap();
    cs.plant.free_fmu_state(sp).unwrap();
    cs.ctrl.free_fmu_state(sc).unwrap();
    let fp = transplant(&plant, &mut cs.plant, "rb-plant-fresh");
    let fc = transplant(&ctrl, &mut cs.ctrl, "rb-ctrl-fresh");
    cs.plant = fp;
    cs.ctrl = fc;
    cs.t = t_save;
    let third = run_cosim(&mut cs, 500);
    assert_same(&format!("{id}: co-simulation deserialized"), &first, &third);
}

crate::abi_tests! {
    plant_rollback_and_serialization_are_bit_identical,
        fmi3_plant_rollback_and_serialization_are_bit_identical => plant_rollback();
    coordinated_controller_rollback_and_serialization_are_bit_identical,
        fmi3_coordinated_controller_rollback_and_serialization_are_bit_identical
        => controller_rollback(COORDINATED);
    baseline_controller_rollback_and_serialization_are_bit_identical,
        fmi3_baseline_controller_rollback_and_serialization_are_bit_identical
        => controller_rollback(BASELINE);
}
