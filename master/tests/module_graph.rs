//! The master's modules with arrows one way: no two modules of `src/`
//! reach each other through `crate::` paths (read from the source, its
//! comments left out).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module -> the modules of the crate its source names as `crate::NAME`.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut mods = BTreeMap::new();
    for e in std::fs::read_dir(&src).expect("src/") {
        let p = e.expect("entry").path();
        if p.extension().is_some_and(|x| x == "rs") {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            // the code without its comments (a doc link is not a dependency)
            let code: String = std::fs::read_to_string(&p)
                .expect("read")
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            mods.insert(name, code);
        }
    }
    let names: BTreeSet<String> = mods.keys().cloned().collect();
    mods.iter()
        .map(|(m, text)| {
            let used = text
                .match_indices("crate::")
                .filter_map(|(i, _)| {
                    let rest = &text[i + 7..];
                    let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
                    let n = &rest[..end];
                    (names.contains(n) && n != m).then(|| n.to_string())
                })
                .collect();
            (m.clone(), used)
        })
        .collect()
}

/// A circle of the graph, if any.
fn circle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        open: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        open.push(m.to_string());
        for n in g.get(m).into_iter().flatten() {
            if let Some(i) = open.iter().position(|x| x == n) {
                let mut c = open[i..].to_vec();
                c.push(n.clone());
                return Some(c);
            }
            if !done.contains(n) {
                if let Some(c) = visit(n, g, open, done) {
                    return Some(c);
                }
            }
        }
        open.pop();
        done.insert(m.to_string());
        None
    }
    let mut done = BTreeSet::new();
    for m in g.keys() {
        if !done.contains(m) {
            if let Some(c) = visit(m, g, &mut Vec::new(), &mut done) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn no_module_circle() {
    let g = graph();
    // lib.rs and main.rs name every module (the crate's root and binary)
    let g: BTreeMap<_, _> = g.into_iter().filter(|(m, _)| m != "lib" && m != "main").collect();
    assert!(g.contains_key("report") && g.contains_key("ssv"), "modules read: {:?}", g.keys());
    assert_eq!(circle(&g), None);
}

#[test]
fn the_check_finds_a_circle() {
    let g: BTreeMap<String, BTreeSet<String>> = [("a", &["b"][..]), ("b", &["a"][..])]
        .into_iter()
        .map(|(m, e)| (m.to_string(), e.iter().map(|s| s.to_string()).collect()))
        .collect();
    assert_eq!(circle(&g), Some(vec!["a".to_string(), "b".to_string(), "a".to_string()]));
}
