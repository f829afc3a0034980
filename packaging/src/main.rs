//! `cargo run --release -p packaging -- [options]`: build the release
//! cdylibs and write the `.fmu` archives into `dist/`, and the plant's
//! parameter presets into `dist/presets/`.

use packaging::presets::{self, check_presets, shipped_preset_files};
use packaging::{
    check_model_descriptions, fmu_entries, fmu_entries3, selected_fmus, workspace_root_from_manifest, write_fmu,
    write_model_descriptions, FmuSpec, Platform, FMI3_SUBDIR,
};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

const HELP: &str = "\
packaging: build the release cdylibs and write the FMI 2.0 Co-Simulation FMUs

USAGE:
    cargo run --release -p packaging -- [OPTIONS]

Writes DhtPlant.fmu, DhtCoordinatedController.fmu, DhtBaselineController.fmu
and DhtDriveCycle.fmu (modelDescription.xml,
binaries/<platform>/<modelIdentifier>.<ext>, documentation/index.html, and the
drive cycle's resources/wltc_class3b.csv) into dist/ at the workspace root,
the FMI 3.0 archives of the same libraries under the same names into
dist/fmi3/ (binaries/<arch>-<os>/, the FMI 3.0 modelDescription.xml), and the plant's
parameter presets as SSP 1.0 parameter-value files (the plant's ideal.ssv and
realistic.ssv, the coordinated controller's DhtCoordinatedController-paper.ssv and
-default.ssv) into dist/presets/.

OPTIONS:
    --out-dir <DIR>               write the .fmu files into DIR instead of dist/
    --skip-build                  package the libraries already built in the
                                  target directory (no cargo build)
    --target <TRIPLE>             build and package for TRIPLE (default: host)
    --include-test-fmus           also package the test FMUs (DhtPassthrough)
    --check                       compare the generated modelDescription.xml of
                                  every FMU with modelDescription/<id>.xml (and
                                  the FMI 3.0 one with modelDescription/fmi3/<id>.xml) and
                                  the generated presets with the copies in
                                  python-harness/src/dht_harness/presets/ and the
                                  parameter tables with docs/parameters.md, and
                                  exit with status 1 if any differs (no build)
    --write-model-descriptions    rewrite modelDescription/<id>.xml, fmi3/<id>.xml,
                                  docs/parameters.md and the committed preset
                                  copies from the code (no build)
    -h, --help                    print this help

The target directory is taken from `cargo metadata` (CARGO_TARGET_DIR and
.cargo/config are honoured).";

#[derive(Default)]
struct Options {
    out_dir: Option<PathBuf>,
    skip_build: bool,
    target: Option<String>,
    include_test_fmus: bool,
    check: bool,
    write_model_descriptions: bool,
}

fn parse_args(args: impl Iterator<Item = String>) -> Result<Option<Options>, String> {
    let mut o = Options::default();
    let mut args = args.peekable();
    while let Some(arg) = args.next() {
        let (key, inline) = match arg.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        let mut value = |name: &str| -> Result<String, String> {
            inline.clone().or_else(|| args.next()).ok_or_else(|| format!("{name} needs a value"))
        };
        match key.as_str() {
            "-h" | "--help" => return Ok(None),
            "--out-dir" => o.out_dir = Some(PathBuf::from(value("--out-dir")?)),
            "--target" => o.target = Some(value("--target")?),
            "--skip-build" => o.skip_build = true,
            "--include-test-fmus" => o.include_test_fmus = true,
            "--check" => o.check = true,
            "--write-model-descriptions" => o.write_model_descriptions = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    if o.check && o.write_model_descriptions {
        return Err("--check and --write-model-descriptions exclude each other".into());
    }
    Ok(Some(o))
}

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

/// What the packaging needs from `cargo metadata`.
struct Metadata {
    target_directory: PathBuf,
    /// (package name, cdylib target name)
    cdylibs: Vec<(String, String)>,
}

fn cargo_metadata(root: &Path) -> Result<Metadata, String> {
    let out = cargo()
        .args(["metadata", "--format-version", "1", "--no-deps", "--manifest-path"])
        .arg(root.join("Cargo.toml"))
        .output()
        .map_err(|e| format!("cannot run cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err(format!("cargo metadata failed:\n{}", String::from_utf8_lossy(&out.stderr)));
    }
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("cannot parse cargo metadata: {e}"))?;
    let target_directory = v["target_directory"].as_str().ok_or("cargo metadata has no target_directory")?.into();
    let mut cdylibs = Vec::new();
    for p in v["packages"].as_array().into_iter().flatten() {
        for t in p["targets"].as_array().into_iter().flatten() {
            let is_cdylib = t["kind"].as_array().into_iter().flatten().any(|k| k == "cdylib");
            if let (true, Some(pkg), Some(name)) = (is_cdylib, p["name"].as_str(), t["name"].as_str()) {
                cdylibs.push((pkg.to_string(), name.replace('-', "_")));
            }
        }
    }
    Ok(Metadata { target_directory, cdylibs })
}

fn host_triple() -> Result<String, String> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let out = Command::new(rustc).arg("-vV").output().map_err(|e| format!("cannot run rustc -vV: {e}"))?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_string))
        .ok_or_else(|| "rustc -vV printed no host triple".to_string())
}

fn build(fmus: &[FmuSpec], target: Option<&str>) -> Result<(), String> {
    let mut cmd = cargo();
    cmd.args(["build", "--release"]);
    for f in fmus {
        cmd.args(["-p", f.package]);
    }
    if let Some(t) = target {
        cmd.args(["--target", t]);
    }
    eprintln!("packaging: running {cmd:?}");
    let status = cmd.status().map_err(|e| format!("cannot run cargo build: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build failed ({status})"))
    }
}

fn package(o: &Options, root: &Path) -> Result<(), String> {
    let fmus = selected_fmus(o.include_test_fmus);
    if fmus.is_empty() {
        return Err("no FMU is registered in packaging::FMUS yet".into());
    }
    let triple = match &o.target {
        Some(t) => t.clone(),
        None => host_triple()?,
    };
    let platform = Platform::from_target_triple(&triple)?;
    let meta = cargo_metadata(root)?;
    if !o.skip_build {
        build(&fmus, o.target.as_deref())?;
    }
    let mut release = meta.target_directory.clone();
    if let Some(t) = &o.target {
        release.push(t);
    }
    release.push("release");

    let out_dir = o.out_dir.clone().unwrap_or_else(|| root.join("dist"));
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    for spec in &fmus {
        let lib_name = meta
            .cdylibs
            .iter()
            .find(|(pkg, _)| pkg == spec.package)
            .map(|(_, name)| name.clone())
            .ok_or_else(|| format!("package {} has no cdylib target", spec.package))?;
        let lib_path = release.join(platform.built_library_name(&lib_name));
        let library = std::fs::read(&lib_path).map_err(|e| {
            format!(
                "cannot read {} ({e}){}",
                lib_path.display(),
                if o.skip_build { "; build it first or drop --skip-build" } else { "" }
            )
        })?;
        // A cdylib without `export_fmu!` builds fine but is no FMU.
        if !library.windows(b"fmi2DoStep\0".len()).any(|w| w == b"fmi2DoStep\0") {
            return Err(format!(
                "{} exports no fmi2DoStep: does package {} invoke fmi_layer::export_fmu!?",
                lib_path.display(),
                spec.package
            ));
        }
        let fmu_path = out_dir.join(format!("{}.fmu", spec.model_identifier));
        let has_fmi3 = library.windows(b"fmi3DoStep\0".len()).any(|w| w == b"fmi3DoStep\0");
        write_fmu(&fmu_path, fmu_entries(spec, &platform, library.clone()))
            .map_err(|e| format!("cannot write {}: {e}", fmu_path.display()))?;
        let size = std::fs::metadata(&fmu_path).map(|m| m.len()).unwrap_or(0);
        println!("{} ({} kB, {})", fmu_path.display(), size.div_ceil(1024), platform.folder);
        // the FMI 3.0 archive of the same library, when it exports the FMI 3.0 functions (fmi_layer::export_fmu3!)
        if has_fmi3 && !spec.test_only {
            let dir3 = out_dir.join(FMI3_SUBDIR);
            std::fs::create_dir_all(&dir3).map_err(|e| format!("cannot create {}: {e}", dir3.display()))?;
            let path3 = dir3.join(format!("{}.fmu", spec.model_identifier));
            write_fmu(&path3, fmu_entries3(spec, &platform, library))
                .map_err(|e| format!("cannot write {}: {e}", path3.display()))?;
            let size = std::fs::metadata(&path3).map(|m| m.len()).unwrap_or(0);
            println!("{} ({} kB, FMI 3.0, {})", path3.display(), size.div_ceil(1024), platform.fmi3_tuple());
        }
    }
    let preset_dir = out_dir.join(presets::DIST_SUBDIR);
    let preset_files = shipped_preset_files()?;
    presets::write_files(&preset_dir, &preset_files)
        .map_err(|e| format!("cannot write {}: {e}", preset_dir.display()))?;
    for (name, _) in &preset_files {
        println!("{}", preset_dir.join(name).display());
    }
    for problem in check_model_descriptions(root).into_iter().chain(check_presets(root)) {
        eprintln!(
            "packaging: warning: {problem}  (run `cargo run --release -p packaging -- \
            --write-model-descriptions` and commit)"
        );
    }
    Ok(())
}

fn run() -> Result<ExitCode, String> {
    let Some(o) = parse_args(std::env::args().skip(1))? else {
        println!("{HELP}");
        return Ok(ExitCode::SUCCESS);
    };
    let root = workspace_root_from_manifest();
    if o.check {
        let problems = check_model_descriptions(&root);
        let preset_problems = check_presets(&root);
        for p in problems.iter().chain(&preset_problems) {
            eprintln!("{p}");
        }
        if problems.is_empty() {
            println!(
                "modelDescription/ and {}: all {} committed copies (FMI 2.0, modelDescription/fmi3/, the parameter \
                    tables) match the code",
                packaging::PARAMETERS_DOC,
                2 * selected_fmus(false).len() + 1
            );
        }
        if preset_problems.is_empty() {
            println!(
                "{}/: all {} committed presets match the code",
                presets::COMMITTED_DIR,
                shipped_preset_files()?.len()
            );
        }
        if problems.is_empty() && preset_problems.is_empty() {
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "{} generated file(s) (modelDescription/, docs/parameters.md) and {} preset file(s) out of date: run \
                `cargo run --release -p packaging -- --write-model-descriptions`",
            problems.len(),
            preset_problems.len()
        );
        return Ok(ExitCode::FAILURE);
    }
    if o.write_model_descriptions {
        let mut changed =
            write_model_descriptions(&root).map_err(|e| format!("cannot write modelDescription/: {e}"))?;
        if changed.is_empty() {
            println!("modelDescription/ already up to date");
        }
        let dir = presets::committed_dir(&root);
        let preset_changed = presets::write_files(&dir, &shipped_preset_files()?)
            .map_err(|e| format!("cannot write {}: {e}", dir.display()))?;
        if preset_changed.is_empty() {
            println!("{}/ already up to date", presets::COMMITTED_DIR);
        }
        changed.extend(preset_changed);
        for p in &changed {
            println!("{} {}", if p.exists() { "wrote" } else { "removed" }, p.display());
        }
        return Ok(ExitCode::SUCCESS);
    }
    package(&o, &root)?;
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("packaging: error: {e}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::parse_args;

    fn parse(args: &[&str]) -> Result<Option<super::Options>, String> {
        parse_args(args.iter().map(|s| s.to_string()))
    }

    #[test]
    fn parses_options() {
        let o =
            parse(&["--out-dir", "/tmp/x", "--skip-build", "--include-test-fmus", "--target=x86_64-pc-windows-gnu"])
                .unwrap()
                .unwrap();
        assert_eq!(o.out_dir.as_deref(), Some(std::path::Path::new("/tmp/x")));
        assert!(o.skip_build && o.include_test_fmus && !o.check);
        assert_eq!(o.target.as_deref(), Some("x86_64-pc-windows-gnu"));
        assert!(parse(&["--help"]).unwrap().is_none());
        assert!(parse(&["--out-dir"]).is_err());
        assert!(parse(&["--bogus"]).is_err());
        assert!(parse(&["--check", "--write-model-descriptions"]).is_err());
    }
}
