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
//! Controllers: a step that is an integer multiple of the sample period
//! Ts = 10 ms is accepted (10, 20, 50 ms), any other (5, 15, 12.5, 11 ms)
//! is refused with fmi2Error and a log line naming fmi2DoStep and "integer
//! multiple". The refusal is a model error, so the instance is then in the
//! Error state (fmi2DoStep refused, fmi2Reset allowed), as the layer
//! documents for model errors.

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
    let reals: Vec<String> = l.vars.iter().filter(|v| v.ty == Ty::Real && v.causality == Causality::Output).map(|v| v.name.clone()).collect();
    let ints: Vec<String> = l.vars.iter().filter(|v| v.ty == Ty::Integer && v.causality == Causality::Output).map(|v| v.name.clone()).collect();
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
                assert!(d <= 1e-9, "h = {h}: {name} at t = {:.2} s: {} vs {} (20 ms), relative deviation {d:e}", (k + 1) as f64 * 0.02, b[i], a[i]);
            }
        }
        for (j, name) in ints.iter().enumerate() {
            let i = reals.len() + j;
            for (k, (a, b)) in base.iter().zip(&other).enumerate() {
                // Integers were stored as bit patterns of u64.
                assert_eq!(a[i].to_bits() as u32 as i32, b[i].to_bits() as u32 as i32, "h = {h}: {name} at t = {:.2} s", (k + 1) as f64 * 0.02);
            }
        }
        eprintln!("h = {} ms vs 20 ms: largest relative deviation {:e} ({} at t = {:.2} s)", h * 1e3, worst.0, worst.1, (worst.2 + 1) as f64 * 0.02);
    }
}

fn controller_steps(id: &'static str) {
    let l = load(id);
    let ts = l.var("Ts").start.unwrap();
    assert_eq!(ts, 0.01, "{id}: Ts");
    for h in [0.01, 0.02, 0.05] {
        let mut c = l.instantiate("ok");
        c.initialize(0.0, None).unwrap();
        let mut t = 0.0;
        for _ in 0..20 {
            c.set_real(&[l.vr("v_target")], &[5.0]).unwrap();
            c.do_step(t, h).unwrap_or_else(|e| panic!("{id}: h = {h}: {e}: {:?}", c.log()));
            t += h;
        }
        assert!(c.log().is_empty(), "{:?}", c.log());
    }
    for h in [0.005, 0.015, 0.0125, 0.011] {
        let mut c = l.instantiate("refused");
        c.initialize(0.0, None).unwrap();
        c.do_step(0.0, 0.01).unwrap();
        let e = c.do_step(0.01, h).unwrap_err();
        assert_eq!(e.status, dht_tests::Status::Error, "{id}: h = {h}");
        let last = c.log().pop().expect("a log line");
        assert!(last.message.starts_with("fmi2DoStep: ") && last.message.contains("integer multiple"), "{id}: h = {h}: {}", last.message);
        assert_eq!(last.category, "logStatusError");
        // A model error: the instance is in Error until reset.
        c.do_step(0.01, 0.01).unwrap_err();
        assert!(c.log().pop().unwrap().message.contains("illegal call sequence in state Error"));
        c.reset().unwrap();
        c.initialize(0.0, None).unwrap();
        c.do_step(0.0, 0.01).unwrap();
    }
    // Another sample period: its multiples are accepted, 10 ms is not.
    let mut c = l.instantiate("ts20");
    c.set_real(&[l.vr("Ts")], &[0.02]).unwrap();
    c.initialize(0.0, None).unwrap();
    c.do_step(0.0, 0.04).unwrap();
    c.do_step(0.04, 0.01).unwrap_err();
}

#[test]
fn coordinated_controller_accepts_only_multiples_of_ts() {
    controller_steps(COORDINATED);
}

#[test]
fn baseline_controller_accepts_only_multiples_of_ts() {
    controller_steps(BASELINE);
}
