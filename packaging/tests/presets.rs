//! The committed preset files python-harness/src/dht_harness/presets/*.ssv
//! are what the code generates from `fmu_plant::presets::presets()`: a
//! change of a preset or of the preset parameter list without regenerating
//! them (`cargo run --release -p packaging -- --write-model-descriptions`)
//! fails here.

use packaging::presets::{check_presets, committed_dir, plant_preset_files};
use packaging::workspace_root_from_manifest;

#[test]
fn committed_presets_match_the_code() {
    let root = workspace_root_from_manifest();
    let problems = check_presets(&root);
    assert!(
        problems.is_empty(),
        "{}\nrun `cargo run --release -p packaging -- --write-model-descriptions` and commit {}",
        problems.join("\n"),
        committed_dir(&root).display()
    );
}

#[test]
fn ideal_and_realistic_are_generated() {
    let names: Vec<String> = plant_preset_files().unwrap().into_iter().map(|(n, _)| n).collect();
    assert!(names.iter().any(|n| n == "ideal.ssv") && names.iter().any(|n| n == "realistic.ssv"), "{names:?}");
}
