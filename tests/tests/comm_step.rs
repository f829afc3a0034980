//! Communication step.
//!
//! Plant: the same open-loop input (common::plant_excitation, piecewise
//! constant on a 20 ms grid, so that runs at 5, 10 and 20 ms see the same
//! input at the same instants) at h = 5, 10 and 20 ms, compared on the
//! 20 ms grid over 10 s (engine start, clutch slip and lock, fuel cut,
//! braking).
//!
//! What may differ and why: the plant integrates at h_int = 1 ms whatever
//! the communication step, on the same internal grid (every step here is a
//! whole number of h_int), and its inputs only change on the 20 ms grid.
//! The three runs therefore perform the same substeps on the same inputs;
//! what differs is (a) the substep times, computed as t + k*h_int from a
//! different communication point t (rounding of the last bits), which the
//! dead-time buffers look up with a 1e-9 s margin, (b) the number of
//! entries pushed into the dead-time buffers (one per communication step),
//! and (c) `a_veh`, defined as the mean wheel acceleration over the last
//! communication step, which is a different quantity for each h and is
//! not compared; `E_residual` (sources - stored - losses, a cancellation
//! of energies of about 1e5 J) is scaled by the stored energy. With (a) and (b) not changing which command is in effect
//! at a substep, the states agree to rounding: the tolerance is
//! 1e-9 * (1 + max|x|) per Real output over the window (about 1e4 substeps
//! of accumulated rounding at 1e-16 relative, with a wide margin), and the
//! discrete states (clutch, synchronizer, engine, stalls) must be equal.
//! The measured deviations are printed.
//!
//! Controllers: sampled-data systems that accept any communication step.
//! Sample k of the control law is due at k*Ts (Ts = 10 ms); a doStep from
//! t to t + h runs every sample due in [t, t + h) with the inputs set
//! before it, an instant within round-off of t + h belonging to the next
//! step; the outputs hold the last sample. Checked against the 10 ms run:
//!
//! - the controller inputs of a closed-loop run over the whole WLTC (plant
//!   and controller at 10 ms) are replayed, held constant over blocks of
//!   G = lcm(h, 10 ms) (so that both runs give every sample the same
//!   inputs), at h = 4, 10, 15 and 50 ms with the time accumulated as
//!   t += h (as OMSimulator and fmusim do; the 10 ms run's communication
//!   points are k*0.01), over 1800 s, and a last step to 1800 s when the
//!   accumulated time falls short (1.5e-8 s at 4 ms): at every multiple of
//!   G every output equals the 10 ms run's bit for bit (same samples, same
//!   inputs);
//! - a step of 3.4e-12 s (the last step of a 60 s run at t += 0.01, which
//!   ends at 59.99999999999663 s) runs no sample and changes no output, in
//!   the replay and closed loop with the plant; split off inside a 10 ms
//!   step it changes nothing either;
//! - steps of 3.4e-12 s, 4 ms, 15 ms, 50 ms, 1 s (100 Ts), 1.37 s and
//!   2.5 s are accepted with no log line, with Ts = 20 ms too; a step size
//!   <= 0, NaN or infinite stays fmi2Error with a message naming
//!   fmi2DoStep (a refused argument: the instance continues), and a step
//!   whose end lies beyond the 2^53 samples the clock counts (h = f64::MAX)
//!   is a model error with a message.

mod common;

use common::*;

fn plant_run(l: &Loaded, h: f64) -> Vec<Vec<f64>> {
    let mut p = OpenLoopPlant::new(l, &format!("h{h}"));
    let per = (0.02 / h).round() as usize;
    let n = (10.0 / h).round() as usize;
    let mut out = Vec::new();
    for k in 0..n {
        p.step(k as f64 * h, h);
        if (k + 1) % per == 0 {
            out.push(p.outputs().iter().map(|&b| f64::from_bits(b)).collect());
        }
    }
    out
}

#[test]
fn plant_results_agree_across_communication_steps() {
    let l = load(PLANT);
    let reals: Vec<String> = l
        .vars
        .iter()
        .filter(|v| v.ty == Ty::Real && v.causality == Causality::Output)
        .map(|v| v.name.clone())
        .collect();
    let ints: Vec<String> = l
        .vars
        .iter()
        .filter(|v| v.ty == Ty::Integer && v.causality == Causality::Output)
        .map(|v| v.name.clone())
        .collect();
    let base = plant_run(&l, 0.02);
    for h in [0.005, 0.01] {
        let other = plant_run(&l, h);
        assert_eq!(other.len(), base.len());
        let mut worst = (0.0f64, String::new(), 0usize);
        for (i, name) in reals.iter().enumerate() {
            if name == "a_veh" || name == "a_veh_meas" {
                continue;
            }
            // E_residual is a cancellation of the energies (about 1e5 J),
            // so its rounding scales with them, not with itself.
            let col = if name == "E_residual" { reals.iter().position(|n| n == "E_stored").unwrap() } else { i };
            let scale = 1.0 + base.iter().map(|r| r[col].abs().max(r[i].abs())).fold(0.0, f64::max);
            for (k, (a, b)) in base.iter().zip(&other).enumerate() {
                let d = (a[i] - b[i]).abs() / scale;
                if d > worst.0 {
                    worst = (d, name.clone(), k);
                }
                assert!(
                    d <= 1e-9,
                    "h = {h}: {name} at t = {:.2} s: {} vs {} (20 ms), relative deviation {d:e}",
                    (k + 1) as f64 * 0.02,
                    b[i],
                    a[i]
                );
            }
        }
        for (j, name) in ints.iter().enumerate() {
            let i = reals.len() + j;
            for (k, (a, b)) in base.iter().zip(&other).enumerate() {
                // Integers were stored as bit patterns of u64.
                assert_eq!(
                    a[i].to_bits() as u32 as i32,
                    b[i].to_bits() as u32 as i32,
                    "h = {h}: {name} at t = {:.2} s",
                    (k + 1) as f64 * 0.02
                );
            }
        }
        eprintln!(
            "h = {} ms vs 20 ms: largest relative deviation {:e} ({} at t = {:.2} s)",
            h * 1e3,
            worst.0,
            worst.1,
            (worst.2 + 1) as f64 * 0.02
        );
    }
}

/// The controller inputs of a closed-loop run of plant and controller at
/// 10 ms over `t_end` [s]: record k holds what the controller was given
/// before its doStep at k*10 ms.
struct Trace {
    real_vrs: Vec<u32>,
    int_vrs: Vec<u32>,
    reals: Vec<Vec<f64>>,
    ints: Vec<Vec<i32>>,
}

fn closed_loop_inputs(ctrl: &Loaded, t_end: f64) -> Trace {
    let inputs = |ty| {
        ctrl.vars.iter().filter(|v| v.ty == ty && v.causality == Causality::Input).map(|v| v.vr).collect::<Vec<_>>()
    };
    let (real_vrs, int_vrs) = (inputs(Ty::Real), inputs(Ty::Integer));
    assert!(inputs(Ty::Boolean).is_empty(), "{}: Boolean inputs are not recorded", ctrl.id);
    let mut cs = CoSim::new(&load(PLANT), ctrl, "trace");
    let n = (t_end / 0.01).round() as usize;
    let (mut reals, mut ints) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        cs.step();
        let mut r = vec![0.0; real_vrs.len()];
        let mut i = vec![0; int_vrs.len()];
        cs.ctrl.get_real(&real_vrs, &mut r).unwrap();
        cs.ctrl.get_integer(&int_vrs, &mut i).unwrap();
        reals.push(r);
        ints.push(i);
    }
    Trace { real_vrs, int_vrs, reals, ints }
}

/// A controller instance fed from a [`Trace`].
struct Replay {
    inst: host::Instance,
    outs: (Vec<u32>, Vec<u32>, Vec<u32>),
}

impl Replay {
    fn new(l: &Loaded, name: &str, ts: f64) -> Replay {
        let mut inst = l.instantiate(name);
        inst.set_real(&[l.vr("Ts")], &[ts]).unwrap();
        inst.initialize(0.0, None).unwrap();
        Replay { inst, outs: (l.outputs(Ty::Real), l.outputs(Ty::Integer), l.outputs(Ty::Boolean)) }
    }

    /// Inputs of record `k`, then a doStep from `t` by `h`.
    fn step(&mut self, trace: &Trace, k: usize, t: f64, h: f64) {
        self.inst.set_real(&trace.real_vrs, &trace.reals[k]).unwrap();
        self.inst.set_integer(&trace.int_vrs, &trace.ints[k]).unwrap();
        if let Err(e) = self.inst.do_step(t, h) {
            panic!("doStep({t}, {h}): {e}: {:?}", self.inst.log());
        }
    }

    /// Every output as bits.
    fn outputs(&mut self) -> Vec<u64> {
        let mut r = vec![0.0; self.outs.0.len()];
        let mut i = vec![0; self.outs.1.len()];
        let mut b = vec![false; self.outs.2.len()];
        self.inst.get_real(&self.outs.0, &mut r).unwrap();
        self.inst.get_integer(&self.outs.1, &mut i).unwrap();
        self.inst.get_boolean(&self.outs.2, &mut b).unwrap();
        r.iter()
            .map(|x| x.to_bits())
            .chain(i.iter().map(|&x| x as u32 as u64))
            .chain(b.iter().map(|&x| x as u64))
            .collect()
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Replay the trace at a step of `h_ms` [ms] with t += h and compare with
/// the 10 ms run at every multiple of G = lcm(h, 10 ms). Returns the
/// number of common instants compared.
fn replay_against_10ms(l: &Loaded, trace: &Trace, h_ms: usize) -> usize {
    let g_ms = h_ms * 10 / gcd(h_ms, 10);
    let (per_block_ref, per_block) = (g_ms / 10, g_ms / h_ms);
    let n_ref = trace.reals.len();
    let t_end = n_ref as f64 * 0.01;
    // 10 ms run, communication points k*0.01, inputs held over each block
    let mut r = Replay::new(l, "ref", 0.01);
    let mut blocks = Vec::new();
    for k in 0..n_ref {
        r.step(trace, k / per_block_ref * per_block_ref, k as f64 * 0.01, 0.01);
        if (k + 1) % per_block_ref == 0 {
            blocks.push(r.outputs());
        }
    }
    // h run, t += h
    let h = h_ms as f64 * 1e-3;
    let n = n_ref * 10 / h_ms;
    let mut c = Replay::new(l, "h", 0.01);
    let mut t = 0.0;
    for j in 0..n {
        let block = j / per_block;
        c.step(trace, block * per_block_ref, t, h);
        t += h;
        if (j + 1) % per_block == 0 {
            let y = c.outputs();
            if y != blocks[block] {
                panic!(
                    "{}: h = {h_ms} ms: outputs at t = {t} differ from the 10 ms run at {} s",
                    l.id,
                    (block + 1) as f64 * g_ms as f64 * 1e-3
                );
            }
        }
    }
    if t < t_end {
        // the last step to the end: crosses no sample instant
        let rest = t_end - t;
        c.step(trace, (n / per_block).saturating_sub(1) * per_block_ref, t, rest);
        assert_eq!(
            c.outputs(),
            *blocks.last().unwrap(),
            "{}: h = {h_ms} ms: the last step of {rest:e} s changed the outputs",
            l.id
        );
        eprintln!("{}: h = {h_ms} ms: t += h ended at {t:?}, last step {rest:e} s", l.id);
    }
    assert!(c.inst.log().is_empty(), "{:?}", c.inst.log());
    blocks.len()
}

fn controller_matches_10ms_run(id: &'static str) {
    let l = load(id);
    let t_end = wltc().t_end();
    let trace = closed_loop_inputs(&l, t_end);
    let modes: std::collections::BTreeSet<i32> = {
        let mut r = Replay::new(&l, "modes", 0.01);
        (0..trace.reals.len())
            .map(|k| {
                r.step(&trace, k, k as f64 * 0.01, 0.01);
                r.inst.integer(l.vr("mode")).unwrap()
            })
            .collect()
    };
    assert!(modes.contains(&7) && modes.contains(&4), "{id}: the replay should pass E-to-H switches: modes {modes:?}");
    for h_ms in [10, 4, 15, 50] {
        let compared = replay_against_10ms(&l, &trace, h_ms);
        eprintln!(
            "{id}: h = {h_ms} ms with t += h over {t_end} s: {compared} common instants, all outputs \
            bit-identical to the 10 ms run"
        );
    }
}

#[test]
fn controllers_any_step_matches_the_10ms_run() {
    CONTROLLERS.into_iter().for_each(controller_matches_10ms_run);
}

/// The last step of a 60 s run at t += 0.01 (from 59.99999999999663 s, of
/// 3.4e-12 s), and the same step split off inside a 10 ms step.
fn round_off_steps(id: &'static str) {
    let l = load(id);
    let trace = closed_loop_inputs(&l, 60.0);
    let mut reference = Replay::new(&l, "ref", 0.01);
    let mut c = Replay::new(&l, "split", 0.01);
    let mut t = 0.0;
    for k in 0..6000 {
        reference.step(&trace, k, k as f64 * 0.01, 0.01);
        if k == 3000 {
            // a 3.4e-12 s step, then the rest of the 10 ms
            c.step(&trace, k, t, 3.4e-12);
            c.step(&trace, k, t + 3.4e-12, 0.01 - 3.4e-12);
        } else {
            c.step(&trace, k, t, 0.01);
        }
        t += 0.01;
        assert_eq!(c.outputs(), reference.outputs(), "{id}: at step {k}");
    }
    assert_eq!(t, 59.99999999999663);
    let rest = 60.0 - t;
    c.step(&trace, 5999, t, rest);
    assert_eq!(c.outputs(), reference.outputs(), "{id}: the last step of {rest:e} s changed the outputs");
    assert!(c.inst.log().is_empty(), "{:?}", c.inst.log());

    // closed loop with the plant, as OMSimulator steps it
    let mut cs = CoSim::new(&load(PLANT), &l, "omsim");
    for _ in 0..6000 {
        cs.step();
    }
    assert_eq!(cs.t, 59.99999999999663);
    cs.h = 60.0 - cs.t;
    cs.step();
    assert!(cs.ctrl.log().is_empty() && cs.plant.log().is_empty(), "{:?} {:?}", cs.ctrl.log(), cs.plant.log());
}

#[test]
fn controllers_round_off_steps() {
    CONTROLLERS.into_iter().for_each(round_off_steps);
}

fn controller_steps(id: &'static str) {
    let l = load(id);
    let ts = l.var("Ts").start.unwrap();
    assert_eq!(ts, 0.01, "{id}: Ts");
    for ts in [0.01, 0.02] {
        let mut c = l.instantiate("any");
        c.set_real(&[l.vr("Ts")], &[ts]).unwrap();
        c.initialize(0.0, None).unwrap();
        let mut t = 0.0;
        for h in [0.01, 3.4e-12, 0.004, 0.015, 0.05, 1.0, 1.37, 2.5, 0.0137] {
            c.set_real(&[l.vr("v_target")], &[5.0]).unwrap();
            c.do_step(t, h).unwrap_or_else(|e| panic!("{id}: Ts = {ts}, h = {h}: {e}: {:?}", c.log()));
            t += h;
        }
        assert!(c.log().is_empty(), "{:?}", c.log());
    }
    for h in [0.0, -0.01, -0.0, f64::NAN, f64::INFINITY] {
        let mut c = l.instantiate("refused");
        c.initialize(0.0, None).unwrap();
        c.do_step(0.0, 0.01).unwrap();
        let e = c.do_step(0.01, h).unwrap_err();
        assert_eq!(e.status, host::Status::Error, "{id}: h = {h}");
        let last = c.log().pop().expect("a log line");
        assert!(
            last.message.starts_with("fmi2DoStep: ") && last.message.contains("communicationStepSize"),
            "{id}: h = {h}: {}",
            last.message
        );
        assert_eq!(last.category, "logStatusError");
        // a refused argument: the instance continues
        c.do_step(0.01, 0.01).unwrap();
    }
    // A step ending beyond the samples the clock counts: a model error.
    let mut c = l.instantiate("overflow");
    c.initialize(0.0, None).unwrap();
    c.do_step(0.0, 0.01).unwrap();
    let e = c.do_step(0.01, f64::MAX).unwrap_err();
    assert_eq!(e.status, host::Status::Error);
    let last = c.log().pop().expect("a log line");
    assert!(last.message.starts_with("fmi2DoStep: ") && last.message.contains("samples"), "{id}: {}", last.message);
    c.do_step(0.01, 0.01).unwrap_err();
    assert!(c.log().pop().unwrap().message.contains("illegal call sequence in state Error"));
    c.reset().unwrap();
    c.initialize(0.0, None).unwrap();
    c.do_step(0.0, 0.01).unwrap();
}

#[test]
fn controllers_accepts_any_step() {
    CONTROLLERS.into_iter().for_each(controller_steps);
}
