//! ModelStructure against the behaviour of the packaged FMUs, through the
//! C ABI.
//!
//! Outputs: every `<Unknown>` carries `dependencies`; an output declared
//! with `dependencies=""` (computed in fmi2DoStep, all of ours) must not
//! change when an input is set: after initialization and a few steps, each
//! input is set to another value in turn and every output is read again
//! without a doStep, bit for bit equal. The following steps must then
//! change some output (the inputs do reach the model).
//!
//! InitialUnknowns: every `<Unknown>` carries `dependencies`; each known
//! (input or parameter) that some initial unknown does not list is set to
//! another value before fmi2ExitInitializationMode, and every initial
//! unknown whose value then differs from the default initialization must
//! list it. A parameter value the model's initialization refuses (a
//! cross-check between parameters) is skipped and counted.
//!
//! Both checks run over the FMI 2.0 and the FMI 3.0 archive (the FMI 3.0
//! ModelStructure names value references; host reads it as indices of
//! the FMI 3.0 variable list).

mod common;

use common::*;
use host::model_description::Unknown;
use host::{BaseType, FmiVersion, Instance, ScalarVariable};

/// Every output (by ModelStructure index) as bits.
fn read(inst: &mut Instance, vars: &[ScalarVariable], unknowns: &[Unknown]) -> Vec<u64> {
    unknowns
        .iter()
        .map(|u| {
            let v = &vars[u.index - 1];
            match v.base_type {
                BaseType::Real => inst.real(v.vr).unwrap().to_bits(),
                BaseType::Integer | BaseType::Enumeration => inst.integer(v.vr).unwrap() as u32 as u64,
                BaseType::Boolean => inst.boolean(v.vr).unwrap() as u64,
                t => panic!("{}: unexpected type {t:?}", v.name),
            }
        })
        .collect()
}

fn num(s: &Option<String>) -> Option<f64> {
    s.as_deref().map(|x| match x {
        "true" => 1.0,
        "false" => 0.0,
        _ => x.parse().unwrap(),
    })
}

/// Another value for `v` than `x`, inside its bounds (None if there is none).
fn other_value(v: &ScalarVariable, x: f64) -> Option<f64> {
    let (lo, hi) = (num(&v.min).unwrap_or(f64::NEG_INFINITY), num(&v.max).unwrap_or(f64::INFINITY));
    let candidates: Vec<f64> = match v.base_type {
        BaseType::Boolean => vec![1.0 - x],
        BaseType::Integer | BaseType::Enumeration => vec![x + 1.0, x - 1.0],
        _ => vec![x * 1.1, x * 0.9, x + 0.5, x - 0.5, x + 0.5 * (hi - x), x - 0.5 * (x - lo)],
    };
    candidates.into_iter().find(|c| c.is_finite() && *c != x && *c >= lo && *c <= hi)
}

fn set(inst: &mut Instance, v: &ScalarVariable, x: f64) -> Result<(), String> {
    match v.base_type {
        BaseType::Real => inst.set_real(&[v.vr], &[x]),
        BaseType::Integer | BaseType::Enumeration => inst.set_integer(&[v.vr], &[x as i32]),
        BaseType::Boolean => inst.set_boolean(&[v.vr], &[x != 0.0]),
        t => panic!("{}: unexpected type {t:?}", v.name),
    }
    .map_err(|e| format!("{e}: {:?}", inst.log()))
}

fn get(inst: &mut Instance, v: &ScalarVariable) -> f64 {
    match v.base_type {
        BaseType::Real => inst.real(v.vr).unwrap(),
        BaseType::Integer | BaseType::Enumeration => inst.integer(v.vr).unwrap() as f64,
        BaseType::Boolean => inst.boolean(v.vr).unwrap() as u8 as f64,
        t => panic!("{}: unexpected type {t:?}", v.name),
    }
}

/// `n` steps of 10 ms from `t`; returns the time reached.
fn steps(inst: &mut Instance, mut t: f64, n: usize) -> f64 {
    for _ in 0..n {
        inst.do_step(t, 0.01).unwrap();
        t += 0.01;
    }
    t
}

fn outputs_independent_of_inputs(id: &'static str, version: FmiVersion) {
    let l = load_as(id, version);
    let vars = l.fmu.variables();
    let ms = l.fmu.model_structure();
    assert!(!ms.outputs.is_empty(), "{id}: no ModelStructure/Outputs");
    for u in &ms.outputs {
        let v = &vars[u.index - 1];
        assert_eq!(v.causality, "output", "{id}: Outputs lists {} ({})", v.name, v.causality);
        assert_eq!(
            u.dependencies.as_deref(),
            Some(&[][..]),
            "{id}: output {} must be declared dependencies=\"\"",
            v.name
        );
    }
    let inputs: Vec<&ScalarVariable> = vars.iter().filter(|v| v.causality == "input").collect();
    assert!(!inputs.is_empty(), "{id}: no inputs");

    // Initialized and 5 steps of 10 ms taken (controllers: v_target 5 m/s).
    let start = |name: &str| {
        let mut inst = l.instantiate(name);
        inst.initialize(0.0, None).unwrap();
        if l.is_controller() {
            inst.set_real(&[l.vr("v_target")], &[5.0]).unwrap();
        }
        let t = steps(&mut inst, 0.0, 5);
        (inst, t)
    };
    let (mut inst, t) = start("outputs");
    let before = read(&mut inst, vars, &ms.outputs);
    let (mut twin, tt) = start("twin");
    steps(&mut twin, tt, 10);
    let unperturbed = read(&mut twin, vars, &ms.outputs);
    for v in &inputs {
        let x = get(&mut inst, v);
        let y = other_value(v, x).unwrap_or_else(|| panic!("{id}: no other value for input {}", v.name));
        set(&mut inst, v, y).unwrap();
        let now = read(&mut inst, vars, &ms.outputs);
        for (k, u) in ms.outputs.iter().enumerate() {
            assert_eq!(
                now[k],
                before[k],
                "{id}: output {} changed when input {} was set to {y} without a doStep, but is declared \
                    dependencies=\"\"",
                vars[u.index - 1].name,
                v.name
            );
        }
    }
    // The inputs reach the model in the following steps (the plant's
    // command bus delays them by t_cmd_delay).
    steps(&mut inst, t, 10);
    let after = read(&mut inst, vars, &ms.outputs);
    assert_ne!(
        after, unperturbed,
        "{id}: the perturbed inputs changed no output even after a doStep (the probe is vacuous)"
    );
    eprintln!("{id}: {} outputs unchanged by setting each of {} inputs", ms.outputs.len(), inputs.len());
}

fn initial_unknowns_list_their_knowns(id: &'static str, version: FmiVersion) {
    let l = load_as(id, version);
    let vars = l.fmu.variables();
    let ms = l.fmu.model_structure();
    assert!(!ms.initial_unknowns.is_empty(), "{id}: no ModelStructure/InitialUnknowns");
    let deps: Vec<&[usize]> = ms
        .initial_unknowns
        .iter()
        .map(|u| {
            u.dependencies.as_deref().unwrap_or_else(|| {
                panic!("{id}: initial unknown {} has no dependencies attribute", vars[u.index - 1].name)
            })
        })
        .collect();
    for d in &deps {
        for &k in d.iter() {
            let c = vars[k - 1].causality.as_str();
            assert!(c == "input" || c == "parameter", "{id}: dependency {} is {c}, not a known", vars[k - 1].name);
        }
    }
    let mut base = l.instantiate("base");
    base.initialize(0.0, None).unwrap();
    let base = read(&mut base, vars, &ms.initial_unknowns);
    let (mut probed, mut refused) = (0, Vec::new());
    for (i, known) in vars.iter().enumerate().filter(|(_, v)| v.causality == "input" || v.causality == "parameter") {
        let index = i + 1;
        if deps.iter().all(|d| d.contains(&index)) {
            continue;
        }
        let Some(y) = other_value(known, num(&known.start).unwrap()) else { continue };
        let mut inst = l.instantiate("probe");
        set(&mut inst, known, y).unwrap();
        if inst.initialize(0.0, None).is_err() {
            refused.push(known.name.clone());
            continue;
        }
        probed += 1;
        let now = read(&mut inst, vars, &ms.initial_unknowns);
        for (k, u) in ms.initial_unknowns.iter().enumerate() {
            if now[k] != base[k] {
                assert!(
                    deps[k].contains(&index),
                    "{id}: the initial value of {} changes with {} {} = {y}, but its InitialUnknowns dependencies do \
                        not list it (declare it in the variable table with with_initial_deps)",
                    vars[u.index - 1].name,
                    known.causality,
                    known.name
                );
            }
        }
    }
    assert!(probed > 0, "{id}: nothing probed");
    eprintln!(
        "{id}: {probed} knowns probed at initialization, {} values refused by the model: {refused:?}",
        refused.len()
    );
}

crate::abi_tests! {
    plant_outputs_do_not_depend_directly_on_inputs,
        fmi3_plant_outputs_do_not_depend_directly_on_inputs => outputs_independent_of_inputs(PLANT);
    coordinated_outputs_do_not_depend_directly_on_inputs, fmi3_coordinated_outputs_do_not_depend_directly_on_inputs
        => outputs_independent_of_inputs(COORDINATED);
    baseline_outputs_do_not_depend_directly_on_inputs,
        fmi3_baseline_outputs_do_not_depend_directly_on_inputs => outputs_independent_of_inputs(BASELINE);
    plant_initial_unknowns_list_their_knowns,
        fmi3_plant_initial_unknowns_list_their_knowns => initial_unknowns_list_their_knowns(PLANT);
    coordinated_initial_unknowns_list_their_knowns,
        fmi3_coordinated_initial_unknowns_list_their_knowns => initial_unknowns_list_their_knowns(COORDINATED);
    baseline_initial_unknowns_list_their_knowns,
        fmi3_baseline_initial_unknowns_list_their_knowns => initial_unknowns_list_their_knowns(BASELINE);
}
