//! Determinism: two runs of the same co-simulation (plant + each
//! controller over the whole WLTC class 3b, 1800 s at 10 ms = 180,000
//! steps) give identical records. Every output of both FMUs is recorded
//! after each step and hashed (FNV-1a of the bit patterns); the per-step
//! hashes of the two runs must be equal, the first differing step is
//! reported otherwise. The second run uses fresh instances of a second
//! load of the same archives (another unzip and dlopen).

mod common;

use common::*;
use host::Fmu;
use std::sync::Arc;

fn whole_cycle(plant: &Loaded, ctrl: &Loaded, name: &str) -> Vec<u64> {
    let t_end = wltc().t_end();
    let n = (t_end / 0.01).round() as usize;
    let mut cs = CoSim::new(plant, ctrl, name);
    cs.run_hashed(n)
}

/// A second, independent load of an FMU archive.
fn reload(l: &Loaded) -> Loaded {
    let fmu = Fmu::load(host::packaged_fmu_of(l.id, l.version)).unwrap();
    Loaded { id: l.id, version: l.version, fmu: Arc::clone(&fmu), guid: l.guid.clone(), vars: l.vars.clone() }
}

fn deterministic(id: &'static str) {
    let plant = load(PLANT);
    let ctrl = load(id);
    let t0 = std::time::Instant::now();
    let a = whole_cycle(&plant, &ctrl, "run-a");
    let t_run = t0.elapsed().as_secs_f64();
    let (plant2, ctrl2) = (reload(&plant), reload(&ctrl));
    let b = whole_cycle(&plant2, &ctrl2, "run-b");
    if let Some(k) = first_difference(&a, &b) {
        panic!("{id}: the two WLTC runs differ first at step {k} (t = {:.2} s)", (k + 1) as f64 * 0.01);
    }
    eprintln!("{id}: {} steps, record digest {:016x}, one run {t_run:.2} s", a.len(), hash(&a));
}

#[test]
fn coordinated_cosimulation_over_the_wltc_is_deterministic() {
    deterministic(COORDINATED);
}

#[test]
fn baseline_cosimulation_over_the_wltc_is_deterministic() {
    deterministic(BASELINE);
}
