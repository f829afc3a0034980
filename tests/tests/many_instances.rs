//! Several instances of each FMU stepping at once in several threads give
//! results identical to the bit to one instance run alone: 4 threads, each
//! co-simulating two plant + controller pairs (one per controller FMU,
//! stepped alternately) and one open-loop plant, i.e. 20 instances alive at
//! once, over the first 300 s of the WLTC (open-loop plant: its 10 s
//! excitation). Every per-step record hash is compared with the reference
//! run alone before the threads start, and every message an instance logs
//! carries that instance's environment pointer. The same body runs through
//! the FMI 2.0 and the FMI 3.0 interface.

mod common;

use common::*;
use host::FmiVersion;
use std::sync::{Arc, Barrier};

const STEPS: usize = 30_000;
const THREADS: usize = 4;

fn open_loop_reference(l: &Loaded, name: &str) -> Vec<u64> {
    let mut p = OpenLoopPlant::new(l, name);
    (0..1000)
        .map(|k| {
            p.step(k as f64 * 0.01, 0.01);
            hash(&p.outputs())
        })
        .collect()
}

fn instances_in_threads(version: FmiVersion) {
    let plant = load_as(PLANT, version);
    let ctrls = [load_as(COORDINATED, version), load_as(BASELINE, version)];
    let reference: Vec<Vec<u64>> = ctrls.iter().map(|c| CoSim::new(&plant, c, "alone").run_hashed(STEPS)).collect();
    let open_ref = open_loop_reference(&plant, "alone-open");
    let reference = Arc::new(reference);
    let open_ref = Arc::new(open_ref);
    let barrier = Arc::new(Barrier::new(THREADS));
    let t0 = std::time::Instant::now();
    let handles: Vec<_> = (0..THREADS)
        .map(|n| {
            let (plant, ctrls) = (Arc::clone(&plant), ctrls.clone());
            let (reference, open_ref, barrier) = (Arc::clone(&reference), Arc::clone(&open_ref), Arc::clone(&barrier));
            std::thread::spawn(move || {
                let mut sims: Vec<CoSim> =
                    ctrls.iter().map(|c| CoSim::new(&plant, c, &format!("t{n}-{}", c.id))).collect();
                let mut open = OpenLoopPlant::new(&plant, &format!("t{n}-open"));
                barrier.wait();
                for k in 0..STEPS {
                    // Alternate the order between threads.
                    for j in 0..sims.len() {
                        let i = (j + n) % sims.len();
                        sims[i].step();
                        let h = hash(&sims[i].record());
                        assert_eq!(
                            h, reference[i][k],
                            "thread {n}, {}: step {k} differs from the lone run",
                            ctrls[i].id
                        );
                    }
                    if k < open_ref.len() {
                        open.step(k as f64 * 0.01, 0.01);
                        assert_eq!(hash(&open.outputs()), open_ref[k], "thread {n}, open-loop plant: step {k} differs");
                    }
                }
                for s in &sims {
                    for inst in [&s.plant, &s.ctrl] {
                        let env = inst.environment() as usize;
                        assert!(inst
                            .log()
                            .iter()
                            .all(|r| r.instance_name.starts_with(&format!("t{n}-")) && r.env == env));
                    }
                }
            })
        })
        .collect();
    for h in handles {
        h.join().expect("a thread failed");
    }
    eprintln!(
        "FMI {version}: {THREADS} threads x (2 plant+controller pairs + 1 open-loop plant), {STEPS} steps each: \
        {:.2} s",
        t0.elapsed().as_secs_f64()
    );
}

crate::abi_tests! {
    instances_in_threads_match_a_lone_instance_bit_for_bit,
        fmi3_instances_in_threads_match_a_lone_instance_bit_for_bit => instances_in_threads();
}

/// The pass-through FMU: 8 instances in 4 threads with inputs depending on
/// the instance give the values a lone instance gives.
#[test]
fn passthrough_instances_in_threads_are_independent() {
    let l = load(PASSTHROUGH);
    let run = |l: &Loaded, n: usize, name: &str| -> Vec<u64> {
        let mut inst = l.instantiate(name);
        inst.set_real(&[l.vr("k")], &[1.0 + n as f64 * 0.5]).unwrap();
        inst.initialize(0.0, None).unwrap();
        let ys = [l.vr("y1"), l.vr("y_k"), l.vr("x_int"), l.vr("t_end")];
        let mut y = [0.0; 4];
        (0..20_000)
            .map(|k| {
                let u = ((k * (n + 3)) as f64 * 0.001).sin() * 100.0;
                inst.set_real(&[l.vr("u1")], &[u]).unwrap();
                inst.do_step(k as f64 * 1e-3, 1e-3).unwrap();
                inst.get_real(&ys, &mut y).unwrap();
                hash(&y.map(f64::to_bits))
            })
            .collect()
    };
    let alone: Vec<Vec<u64>> = (0..8).map(|n| run(&l, n, "alone")).collect();
    let handles: Vec<_> = (0..4)
        .map(|t| {
            let l = Arc::clone(&l);
            std::thread::spawn(move || (0..2).map(|j| run(&l, 2 * t + j, &format!("thread-{t}"))).collect::<Vec<_>>())
        })
        .collect();
    for (t, h) in handles.into_iter().enumerate() {
        for (j, r) in h.join().unwrap().into_iter().enumerate() {
            assert_eq!(first_difference(&r, &alone[2 * t + j]), None, "pass-through instance {}", 2 * t + j);
        }
    }
}
