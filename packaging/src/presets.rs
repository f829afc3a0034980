//! The plant's presets ([`fmu_plant::presets::presets`]) and the
//! coordinated controller's profiles as SSP 1.0 parameter-value files (SSV,
//! `SystemStructureParameterValues`): one `<name>.ssv` per preset, written
//! into `dist/presets/` by every packaging run and committed under
//! [`COMMITTED_DIR`] (the copies the Python harness ships), where `--check`
//! compares them with the code like the modelDescription copies.
//!
//! The document is [`eval::ssv::document`]'s, the writer of the format's
//! owner: Reals in Rust's shortest round-trip form (read back bit for bit),
//! every unit a Real names declared in `ssv:Units` with its SI base-unit
//! exponents (the definitions of `fmi_layer::xml::UNITS`, the same as in
//! modelDescription.xml).

use fmu_plant::presets::Preset;
use std::path::{Path, PathBuf};

/// The committed copies, relative to the workspace root (package data of
/// the Python harness).
pub const COMMITTED_DIR: &str = "python-harness/src/dht_harness/presets";
/// Sub-folder of the output directory the packaging run writes them to.
pub const DIST_SUBDIR: &str = "presets";
/// The `generationTool` of the files.
pub const GENERATION_TOOL: &str = concat!("dht packaging ", env!("CARGO_PKG_VERSION"));

/// The SSV document of one preset.
pub fn preset_ssv(preset: &Preset) -> Result<String, String> {
    eval::ssv::document(preset.name, preset.description, GENERATION_TOOL, &preset.values)
        .map_err(|e| format!("preset {}: {e}", preset.name))
}

/// (file name, SSV text) of every preset, in the order of `presets`.
pub fn preset_files(presets: &[Preset]) -> Result<Vec<(String, String)>, String> {
    let mut out: Vec<(String, String)> = Vec::new();
    for p in presets {
        if p.name.is_empty() || !p.name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-') {
            return Err(format!("preset name {:?} is not a plain file stem", p.name));
        }
        let file = format!("{}.ssv", p.name);
        if out.iter().any(|(f, _)| *f == file) {
            return Err(format!("two presets named {}", p.name));
        }
        out.push((file, preset_ssv(p)?));
    }
    Ok(out)
}

/// The plant's presets as files.
pub fn plant_preset_files() -> Result<Vec<(String, String)>, String> {
    preset_files(&fmu_plant::presets::presets())
}

/// Every parameter file the project ships: the named parameter sets of
/// every shipped FMU (the plant's presets, the coordinated controller's
/// profiles), in packaging order.
pub fn shipped_preset_files() -> Result<Vec<(String, String)>, String> {
    let mut all = Vec::new();
    for spec in crate::selected_fmus(false) {
        all.extend(preset_files(&(spec.presets)())?);
    }
    Ok(all)
}

/// The `.ssv` files in `dir` (empty when it does not exist).
fn ssv_files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|n| n.ends_with(".ssv"))
        .collect();
    names.sort();
    names
}

/// Compare the files with the copies in `dir`: one message per file that
/// is missing or differs, and per `.ssv` file there that no preset
/// generates any more.
pub fn check_files(dir: &Path, files: &[(String, String)]) -> Vec<String> {
    let mut problems = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        match std::fs::read_to_string(&path) {
            Err(e) => problems.push(format!("{}: cannot read the committed copy: {e}", path.display())),
            Ok(committed) => {
                if let Some(d) = crate::diff_summary(&committed, text, 20) {
                    problems.push(format!("{} differs from the preset generated from the code:\n{d}", path.display()));
                }
            }
        }
    }
    for stray in ssv_files_in(dir) {
        if !files.iter().any(|(n, _)| *n == stray) {
            problems.push(format!("{}: no preset of the code has this name", dir.join(stray).display()));
        }
    }
    problems
}

/// Write the files into `dir` (created if needed) and remove the `.ssv`
/// files there that no preset generates; returns the paths written or
/// removed (files already up to date are left alone).
pub fn write_files(dir: &Path, files: &[(String, String)]) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut changed = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            std::fs::write(&path, text)?;
            changed.push(path);
        }
    }
    for stray in ssv_files_in(dir) {
        if !files.iter().any(|(n, _)| *n == stray) {
            let path = dir.join(stray);
            std::fs::remove_file(&path)?;
            changed.push(path);
        }
    }
    Ok(changed)
}

/// The committed copies' folder.
pub fn committed_dir(workspace_root: &Path) -> PathBuf {
    workspace_root.join(COMMITTED_DIR)
}

/// [`check_files`] of the shipped presets against the committed copies.
pub fn check_presets(workspace_root: &Path) -> Vec<String> {
    match shipped_preset_files() {
        Ok(files) => check_files(&committed_dir(workspace_root), &files),
        Err(e) => vec![format!("cannot generate the presets: {e}")],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_layer::{Causality, FmuModel, VarType};
    use fmu_plant::presets::ParamValue;
    use fmu_plant::DhtPlant;

    fn preset(values: Vec<(&'static str, ParamValue, &'static str)>) -> Preset {
        Preset { name: "test", description: "a <test> & \"quotes\"", values }
    }

    /// (name, type, value text, unit) of every ssv:Parameter, read back
    /// with the format's reader.
    fn read_back(text: &str) -> Vec<(String, String, String, Option<String>)> {
        let f = eval::ssv::parse_ssv(Path::new("preset.ssv"), text.as_bytes()).expect("an SSV file");
        f.parameters.into_iter().map(|p| (p.name, p.kind.to_string(), p.text, p.unit)).collect()
    }

    #[test]
    fn refuses_what_cannot_be_written() {
        let e = preset_ssv(&preset(vec![("x", ParamValue::Real(f64::NAN), "s")])).unwrap_err();
        assert!(e.starts_with("preset test: ") && e.contains("'x'") && e.contains("non-finite"), "{e}");
        let e = preset_ssv(&preset(vec![("x", ParamValue::Real(1.0), "furlong")])).unwrap_err();
        assert!(e.contains("furlong"), "{e}");
        let twice = vec![("x", ParamValue::Real(1.0), "s"), ("x", ParamValue::Real(2.0), "s")];
        assert!(preset_ssv(&preset(twice)).unwrap_err().contains("twice"));
        let mut bad = preset(vec![]);
        bad.name = "../x";
        assert!(preset_files(&[bad]).is_err());
        assert!(preset_files(&[preset(vec![]), preset(vec![])]).unwrap_err().contains("two presets"));
        let text = preset_ssv(&preset(vec![])).unwrap();
        assert!(
            text.contains(&format!(
                "description=\"a &lt;test&gt; &amp; &quot;quotes&quot;\" generationTool=\"{GENERATION_TOOL}\">"
            )),
            "{text}"
        );
    }

    /// The files generated from the plant: one per preset, every value a
    /// parameter of DhtPlant with the table's type, unit and bounds, read
    /// back to the preset's value; both presets list the same names.
    #[test]
    fn plant_presets_are_valid_for_the_plant() {
        let presets = fmu_plant::presets::presets();
        let files = plant_preset_files().unwrap();
        let stems: Vec<&str> = files.iter().map(|(f, _)| f.strip_suffix(".ssv").unwrap()).collect();
        assert!(stems.contains(&"ideal") && stems.contains(&"realistic"), "{stems:?}");
        for (p, (_, text)) in presets.iter().zip(&files) {
            let params = read_back(text);
            assert_eq!(params.len(), p.values.len(), "{}", p.name);
            assert!(!params.is_empty(), "{}: empty preset", p.name);
            for ((name, typ, value, unit), (pname, pvalue, punit)) in params.iter().zip(&p.values) {
                assert_eq!(name, pname);
                let v = DhtPlant::variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{name}"));
                assert_eq!(v.causality, Causality::Parameter, "{name}");
                assert!(v.is_settable(), "{name}");
                assert_eq!(unit.as_deref().unwrap_or(""), if v.var_type() == VarType::Real { v.unit } else { "" });
                assert_eq!(*punit, v.unit, "{name}");
                let x = match (v.var_type(), pvalue) {
                    (VarType::Real, ParamValue::Real(x)) => {
                        assert_eq!(typ, "Real");
                        assert_eq!(value.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{name}");
                        *x
                    }
                    (VarType::Integer, ParamValue::Integer(i)) => {
                        assert_eq!((typ.as_str(), value.parse::<i32>().unwrap()), ("Integer", *i), "{name}");
                        *i as f64
                    }
                    (VarType::Boolean, ParamValue::Boolean(b)) => {
                        assert_eq!((typ.as_str(), value.as_str()), ("Boolean", if *b { "true" } else { "false" }));
                        continue;
                    }
                    other => panic!("{name}: table type and preset value differ: {other:?}"),
                };
                assert!(!v.min.is_some_and(|m| x < m) && !v.max.is_some_and(|m| x > m), "{name} = {x} out of bounds");
            }
        }
        let names = |i: usize| presets[i].values.iter().map(|v| v.0).collect::<Vec<_>>();
        assert_eq!(names(0), names(1), "ideal and realistic list the same parameters");
    }

    #[test]
    fn check_and_write_committed_copies() {
        let dir = std::env::temp_dir().join(format!("dht-packaging-presets-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let files = plant_preset_files().unwrap();
        let missing = check_files(&dir, &files);
        assert_eq!(missing.len(), files.len(), "{missing:?}");
        let written = write_files(&dir, &files).unwrap();
        assert_eq!(written.len(), files.len());
        assert!(check_files(&dir, &files).is_empty());
        assert!(write_files(&dir, &files).unwrap().is_empty(), "up-to-date files are not rewritten");
        // an edited copy and a stray file are reported, and rewriting fixes both
        let first = dir.join(&files[0].0);
        std::fs::write(&first, files[0].1.replace("<ssv:Parameters>", "<ssv:Parameters><!-- x -->")).unwrap();
        std::fs::write(dir.join("old.ssv"), "<x/>").unwrap();
        std::fs::write(dir.join("README.txt"), "kept").unwrap();
        let problems = check_files(&dir, &files);
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert!(problems[0].contains("differs") && problems[1].contains("old.ssv"), "{problems:?}");
        let changed = write_files(&dir, &files).unwrap();
        assert_eq!(changed.len(), 2, "{changed:?}");
        assert!(check_files(&dir, &files).is_empty());
        assert!(dir.join("README.txt").is_file() && !dir.join("old.ssv").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
