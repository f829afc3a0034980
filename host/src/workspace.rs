//! Where the FMUs of this workspace are: the packaged `dist/*.fmu` and the
//! cdylibs of its packages, built on demand. For the tests and benchmarks
//! of this workspace (the paths are relative to its root); an importer of
//! other FMUs needs nothing of it.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::FmiVersion;

/// Path of the cdylib of workspace package `package` (library name
/// `lib_name`), built with `cargo build -p <package>` into the target
/// directory of the running test executable (once per process). Override
/// with the environment variable `DHT_<LIB_NAME>_SO` (upper case).
///
/// Meant for tests and benchmarks of this workspace.
pub fn workspace_cdylib(package: &str, lib_name: &str) -> PathBuf {
    let key = format!("DHT_{}_SO", lib_name.to_uppercase());
    if let Some(p) = std::env::var_os(&key) {
        return PathBuf::from(p);
    }
    static BUILT: Mutex<Vec<(String, PathBuf)>> = Mutex::new(Vec::new());
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, p)) = built.iter().find(|(k, _)| k == package) {
        return p.clone();
    }
    // <target>/<profile>/deps/<test executable>
    let exe = std::env::current_exe().expect("path of the test executable");
    let profile_dir = exe
        .parent()
        .and_then(|d| if d.ends_with("deps") { d.parent() } else { Some(d) })
        .expect("target directory")
        .to_path_buf();
    let target_dir = profile_dir.parent().expect("target directory").to_path_buf();
    let release = profile_dir.file_name().is_some_and(|n| n == "release");
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("Cargo.toml");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = std::process::Command::new(cargo);
    cmd.arg("build")
        .arg("--quiet")
        .arg("-p")
        .arg(package)
        .arg("--manifest-path")
        .arg(&manifest)
        .arg("--target-dir")
        .arg(&target_dir);
    if release {
        cmd.arg("--release");
    }
    let status = cmd.status().expect("run cargo build");
    assert!(status.success(), "cargo build -p {package} failed");
    let so = profile_dir.join(format!("lib{lib_name}.so"));
    assert!(so.exists(), "{} not found after cargo build", so.display());
    built.push((package.to_string(), so.clone()));
    so
}

/// Path of the packaged `dist/<model_identifier>.fmu` of this workspace
/// (or of `$DHT_DIST/<model_identifier>.fmu`). When the archive is missing,
/// the packaging tool is run once (`cargo run --release -p packaging`) so
/// that `cargo test --workspace` works from a fresh clone.
pub fn packaged_fmu(model_identifier: &str) -> PathBuf {
    packaged_fmu_of(model_identifier, FmiVersion::V2)
}

/// Path of the packaged FMI 3.0 `dist/fmi3/<model_identifier>.fmu` (made
/// by the same packaging run as [`packaged_fmu`]).
pub fn packaged_fmu3(model_identifier: &str) -> PathBuf {
    packaged_fmu_of(model_identifier, FmiVersion::V3)
}

/// [`packaged_fmu`] or [`packaged_fmu3`] by `version`.
pub fn packaged_fmu_of(model_identifier: &str, version: FmiVersion) -> PathBuf {
    static PACKAGED: Mutex<bool> = Mutex::new(false);
    let dist = std::env::var_os("DHT_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("dist"));
    let folder = match version {
        FmiVersion::V2 => dist.clone(),
        FmiVersion::V3 => dist.join("fmi3"),
    };
    let fmu = folder.join(format!("{model_identifier}.fmu"));
    let mut packaged = PACKAGED.lock().unwrap_or_else(|e| e.into_inner());
    if !fmu.exists() && !*packaged {
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("Cargo.toml");
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let status = std::process::Command::new(cargo)
            .args(["run", "--quiet", "--release", "-p", "packaging", "--manifest-path"])
            .arg(&manifest)
            .arg("--")
            .arg("--out-dir")
            .arg(&dist)
            .status()
            .expect("run the packaging tool");
        assert!(status.success(), "the packaging tool failed");
        *packaged = true;
    }
    assert!(fmu.exists(), "{} not found (run `cargo run --release -p packaging`)", fmu.display());
    fmu
}
