//! Value references stay what they were: masters, SSP files and saved
//! start values address variables by them. modelDescription/value-references.txt
//! pins the value reference of every variable of the shipped FMUs (a
//! deliberate second copy, kept by hand): a variable whose value reference
//! changed, a pinned variable that disappeared, a value reference used twice
//! or a new variable not yet pinned fails here, with the line to fix.

use packaging::{selected_fmus, workspace_root_from_manifest};
use std::collections::{BTreeMap, BTreeSet};

const PINS: &str = "modelDescription/value-references.txt";

/// (model, name) -> value reference of the generated FMI 2.0 model descriptions.
fn generated() -> BTreeMap<(String, String), u32> {
    let mut out = BTreeMap::new();
    for spec in selected_fmus(false) {
        let xml = (spec.model_description)();
        let doc = roxmltree::Document::parse(&xml).expect("generated modelDescription.xml parses");
        for v in doc.descendants().filter(|n| n.has_tag_name("ScalarVariable")) {
            let name = v.attribute("name").expect("name").to_string();
            let vr = v.attribute("valueReference").expect("valueReference").parse().expect("integer");
            out.insert((spec.model_identifier.to_string(), name), vr);
        }
    }
    out
}

fn pinned() -> BTreeMap<(String, String), u32> {
    let path = workspace_root_from_manifest().join(PINS);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut out = BTreeMap::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty()) {
        let f: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(f.len(), 3, "{PINS}:{}: want `model name valueReference`, got {line:?}", i + 1);
        let vr = f[2].parse().unwrap_or_else(|_| panic!("{PINS}:{}: value reference {:?}", i + 1, f[2]));
        assert!(out.insert((f[0].to_string(), f[1].to_string()), vr).is_none(), "{PINS}:{}: {line} twice", i + 1);
    }
    out
}

#[test]
fn value_references_are_pinned_and_unchanged() {
    let (gen, pins) = (generated(), pinned());
    let mut problems = Vec::new();
    for ((model, name), vr) in &pins {
        match gen.get(&(model.clone(), name.clone())) {
            None => problems.push(format!("{model} {name}: pinned at {vr}, no longer in the model")),
            Some(v) if v != vr => problems.push(format!("{model} {name}: value reference {v}, pinned at {vr}")),
            _ => {}
        }
    }
    for ((model, name), vr) in &gen {
        if !pins.contains_key(&(model.clone(), name.clone())) {
            let taken = pins.iter().any(|((m, _), v)| m == model && v == vr);
            let why = if taken { " (that value reference is pinned to another variable)" } else { "" };
            problems.push(format!("new variable, append to {PINS}: `{model} {name} {vr}`{why}"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn pinned_value_references_are_unique_per_model() {
    let mut seen = BTreeSet::new();
    for ((model, name), vr) in pinned() {
        assert!(seen.insert((model.clone(), vr)), "{PINS}: {model} {name} reuses value reference {vr}");
    }
}
