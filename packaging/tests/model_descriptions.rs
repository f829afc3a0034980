//! The committed modelDescription/<modelIdentifier>.xml files are what the
//! code generates: a change of a variable table without regenerating them
//! (`cargo run --release -p packaging -- --write-model-descriptions`) fails
//! here.

use packaging::{check_model_descriptions, committed_model_description, selected_fmus, workspace_root_from_manifest};

#[test]
fn committed_model_descriptions_match_the_code() {
    let root = workspace_root_from_manifest();
    let problems = check_model_descriptions(&root);
    assert!(
        problems.is_empty(),
        "{}\nrun `cargo run --release -p packaging -- --write-model-descriptions` and commit modelDescription/",
        problems.join("\n")
    );
}

#[test]
fn every_shipped_fmu_has_a_committed_copy_and_no_stray_copies_exist() {
    let root = workspace_root_from_manifest();
    let expected: Vec<_> =
        selected_fmus(false).iter().map(|f| committed_model_description(&root, f.model_identifier)).collect();
    for path in &expected {
        assert!(path.is_file(), "{} is missing", path.display());
    }
    if let Ok(dir) = std::fs::read_dir(root.join("modelDescription")) {
        for entry in dir.flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "xml") {
                assert!(expected.contains(&path), "{} belongs to no FMU of packaging::FMUS", path.display());
            }
        }
    }
}

#[test]
fn generated_xml_is_well_formed_enough() {
    for f in selected_fmus(true) {
        let xml = (f.model_description)();
        assert!(xml.contains(&format!("modelIdentifier=\"{}\"", f.model_identifier)));
        assert!(xml.trim_end().ends_with("</fmiModelDescription>"));
        let html = (f.documentation)();
        assert!(html.contains("</html>"));
    }
}
