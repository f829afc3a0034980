//! The packaging tool's library: the list of FMUs the workspace builds, the
//! FMI 2.0 platform of a target triple, deterministic `.fmu` archives, the
//! comparison of generated modelDescription.xml with the copies committed
//! under `modelDescription/`, and the plant's parameter presets as SSP
//! parameter-value files ([`presets`]).
//!
//! The binary (`cargo run --release -p packaging -- --help`) drives it.

use fmi_layer::presets::Preset;
use fmi_layer::FmuModel;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

pub mod presets;

/// One FMU of the workspace: which model it exports and which cargo package
/// builds its cdylib.
#[derive(Clone, Copy)]
pub struct FmuSpec {
    /// modelIdentifier: the `.fmu` file name and the binary name inside it.
    pub model_identifier: &'static str,
    /// Cargo package whose cdylib exports the model (the library file name
    /// is read from `cargo metadata`).
    pub package: &'static str,
    /// A test FMU (packaged only with `--include-test-fmus`, no committed
    /// modelDescription copy).
    pub test_only: bool,
    /// modelDescription.xml of the model (FMI 2.0).
    pub model_description: fn() -> String,
    /// modelDescription.xml of the model's FMI 3.0 archive.
    pub model_description3: fn() -> String,
    /// documentation/index.html of the model.
    pub documentation: fn() -> String,
    /// Files under resources/ in the archive (name below resources/, bytes).
    pub resources: fn() -> Vec<(String, Vec<u8>)>,
    /// The model's named parameter sets (presets, profiles), shipped as
    /// SSP parameter-value files.
    pub presets: fn() -> Vec<Preset>,
    /// The model's section of docs/parameters.md, with the columns of the given presets.
    pub parameters_doc: fn(&[Preset]) -> String,
}

impl FmuSpec {
    /// The spec of model `M`, exported by the cdylib of `package`.
    pub const fn of<M: FmuModel>(package: &'static str, test_only: bool) -> FmuSpec {
        FmuSpec {
            model_identifier: M::MODEL_IDENTIFIER,
            package,
            test_only,
            model_description: fmi_layer::xml::model_description::<M>,
            model_description3: fmi_layer::xml3::model_description3::<M>,
            documentation: fmi_layer::docs::documentation_html::<M>,
            resources: no_resources,
            presets: no_presets,
            parameters_doc: fmi_layer::docs::parameters_markdown::<M>,
        }
    }

    /// The spec with the named parameter sets that `presets` gives.
    pub const fn with_presets(mut self, presets: fn() -> Vec<Preset>) -> FmuSpec {
        self.presets = presets;
        self
    }

    /// The spec with the files under resources/ that `resources` gives.
    pub const fn with_resources(mut self, resources: fn() -> Vec<(String, Vec<u8>)>) -> FmuSpec {
        self.resources = resources;
        self
    }
}

fn no_resources() -> Vec<(String, Vec<u8>)> {
    Vec::new()
}

fn no_presets() -> Vec<Preset> {
    Vec::new()
}

/// The resources of DhtDriveCycle.fmu: the project's WLTC class 3b trace
/// (data/wltc_class3b.csv, the file the harness and dht-master read), which
/// the FMU checks against the WLTC checksum when it reads it.
pub fn drive_cycle_resources() -> Vec<(String, Vec<u8>)> {
    vec![(eval::cycle::WLTC_FILENAME.to_string(), include_bytes!("../../data/wltc_class3b.csv").to_vec())]
}

/// Every FMU the workspace builds, in packaging order: the four shipped
/// FMUs, then the test FMUs. This is the only list of models in the
/// packaging tool.
pub const FMUS: &[FmuSpec] = &[
    FmuSpec::of::<fmu_plant::DhtPlant>("fmu-plant-fmu", false).with_presets(fmu_plant::presets::presets),
    FmuSpec::of::<fmu_controller::CoordinatedController>("fmu-controller-coordinated", false)
        .with_presets(fmu_controller::strategy::coordinated::profiles::profiles),
    FmuSpec::of::<fmu_controller::BaselineController>("fmu-controller-baseline", false),
    FmuSpec::of::<fmu_cycle::DhtDriveCycle>("fmu-cycle-fmu", false).with_resources(drive_cycle_resources),
    FmuSpec::of::<passthrough::Passthrough>("tests-passthrough-fmu", true),
];

/// The pass-through test model. `tests-passthrough-fmu` builds only a cdylib,
/// which cargo cannot link as a dependency, so its source is compiled here
/// as a module to read the variable table (the `fmi2*` symbols its
/// `export_fmu!` emits are unused in this binary). Replace by a dependency
/// if that crate ever builds an rlib too.
#[allow(dead_code)]
#[path = "../../tests/passthrough-fmu/src/lib.rs"]
mod passthrough;

/// The FMUs to package: the shipped ones, plus the test FMUs on request.
pub fn selected_fmus(include_test_fmus: bool) -> Vec<FmuSpec> {
    FMUS.iter().copied().filter(|f| include_test_fmus || !f.test_only).collect()
}

/// An FMI 2.0 binary platform: the `binaries/<folder>` name and how the
/// toolchain names a cdylib there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    pub folder: &'static str,
    /// File name prefix of a cdylib built by cargo ("lib" or "").
    pub lib_prefix: &'static str,
    /// Shared library extension without the dot.
    pub extension: &'static str,
}

impl Platform {
    /// The platform of a Rust target triple. FMI 2.0 defines only win32,
    /// win64, linux32, linux64, darwin32 and darwin64 (x86 and x86_64);
    /// every other architecture is refused.
    pub fn from_target_triple(triple: &str) -> Result<Platform, String> {
        let arch = triple.split('-').next().unwrap_or("");
        let bits = match arch {
            "x86_64" => 64,
            "i386" | "i586" | "i686" => 32,
            _ => {
                return Err(format!(
                    "target {triple}: architecture {arch:?} has no FMI 2.0 platform name; FMI 2.0 defines binaries/ \
                     folders only for x86 and x86_64 (win32, win64, linux32, linux64, darwin32, darwin64). \
                     Build on or for an x86_64 target."
                ))
            }
        };
        let (os, lib_prefix, extension) = if triple.contains("-linux") {
            ("linux", "lib", "so")
        } else if triple.contains("-apple-darwin") {
            ("darwin", "lib", "dylib")
        } else if triple.contains("-windows") {
            ("win", "", "dll")
        } else {
            return Err(format!(
                "target {triple}: operating system has no FMI 2.0 platform name (only Windows, Linux \
                and macOS are defined)"
            ));
        };
        let folder = match (os, bits) {
            ("linux", 64) => "linux64",
            ("linux", _) => "linux32",
            ("darwin", 64) => "darwin64",
            ("darwin", _) => "darwin32",
            ("win", 64) => "win64",
            _ => "win32",
        };
        Ok(Platform { folder, lib_prefix, extension })
    }

    /// File name cargo gives the cdylib of crate `lib_name`.
    pub fn built_library_name(&self, lib_name: &str) -> String {
        format!("{}{}.{}", self.lib_prefix, lib_name, self.extension)
    }

    /// Path of the binary inside the `.fmu`.
    pub fn archive_binary_path(&self, model_identifier: &str) -> String {
        format!("binaries/{}/{}.{}", self.folder, model_identifier, self.extension)
    }

    /// The FMI 3.0 platform tuple of the FMI 2.0 folder (`x86_64-linux` for
    /// linux64, ...).
    pub fn fmi3_tuple(&self) -> &'static str {
        match self.folder {
            "linux64" => "x86_64-linux",
            "linux32" => "x86-linux",
            "darwin64" => "x86_64-darwin",
            "darwin32" => "x86-darwin",
            "win64" => "x86_64-windows",
            _ => "x86-windows",
        }
    }

    /// Path of the binary inside the FMI 3.0 `.fmu`.
    pub fn archive_binary_path3(&self, model_identifier: &str) -> String {
        format!("binaries/{}/{}.{}", self.fmi3_tuple(), model_identifier, self.extension)
    }
}

/// Write a deterministic `.fmu` (zip, deflate): entries sorted by name, all
/// timestamps 1980-01-01 00:00, fixed permissions. The archive is written
/// to a temporary file next to `path` and renamed into place.
pub fn write_fmu(path: &Path, mut entries: Vec<(String, Vec<u8>)>) -> std::io::Result<()> {
    use zip::write::SimpleFileOptions;
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    for pair in entries.windows(2) {
        if pair[0].0 == pair[1].0 {
            return Err(std::io::Error::other(format!("duplicate archive entry {}", pair[0].0)));
        }
    }
    let tmp = path.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp)?;
    let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(file));
    for (name, data) in &entries {
        let mode = if name.starts_with("binaries/") { 0o755 } else { 0o644 };
        let options = SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .compression_level(Some(9))
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(mode);
        zip.start_file(name.as_str(), options).map_err(std::io::Error::other)?;
        zip.write_all(data)?;
    }
    let mut inner = zip.finish().map_err(std::io::Error::other)?;
    inner.flush()?;
    drop(inner);
    std::fs::rename(&tmp, path)
}

/// The entries of the `.fmu` of `spec` with the given library bytes.
pub fn fmu_entries(spec: &FmuSpec, platform: &Platform, library: Vec<u8>) -> Vec<(String, Vec<u8>)> {
    let mut entries = vec![
        ("modelDescription.xml".to_string(), (spec.model_description)().into_bytes()),
        (platform.archive_binary_path(spec.model_identifier), library),
        ("documentation/index.html".to_string(), (spec.documentation)().into_bytes()),
    ];
    entries.extend((spec.resources)().into_iter().map(|(name, bytes)| (format!("resources/{name}"), bytes)));
    entries
}

/// Folder of the FMI 3.0 archives under the output directory
/// (`dist/fmi3/<modelIdentifier>.fmu`: the same names as the FMI 2.0 ones).
pub const FMI3_SUBDIR: &str = "fmi3";

/// The entries of the FMI 3.0 `.fmu` of `spec`: its FMI 3.0
/// modelDescription.xml and the same library (it exports both interfaces),
/// documentation and resources.
pub fn fmu_entries3(spec: &FmuSpec, platform: &Platform, library: Vec<u8>) -> Vec<(String, Vec<u8>)> {
    let mut entries = vec![
        ("modelDescription.xml".to_string(), (spec.model_description3)().into_bytes()),
        (platform.archive_binary_path3(spec.model_identifier), library),
        ("documentation/index.html".to_string(), (spec.documentation)().into_bytes()),
    ];
    entries.extend((spec.resources)().into_iter().map(|(name, bytes)| (format!("resources/{name}"), bytes)));
    entries
}

/// Path of the committed copy of a model's XML.
pub fn committed_model_description(workspace_root: &Path, model_identifier: &str) -> PathBuf {
    workspace_root.join("modelDescription").join(format!("{model_identifier}.xml"))
}

/// Path of the committed copy of a model's FMI 3.0 XML.
pub fn committed_model_description3(workspace_root: &Path, model_identifier: &str) -> PathBuf {
    workspace_root.join("modelDescription").join(FMI3_SUBDIR).join(format!("{model_identifier}.xml"))
}

/// Path of the generated parameter tables below the workspace root.
pub const PARAMETERS_DOC: &str = "docs/parameters.md";

/// docs/parameters.md: the parameters of every shipped model, read from
/// the variable tables, with the columns of each model's presets.
pub fn parameters_doc() -> String {
    let mut s = String::from(
        "# Parameters of the FMUs\n\n\
         Generated from the models' variable tables (every parameter is declared beside the struct of its \
         component or controller part, in the `parameter_table!` of its module in fmu-plant/src/ or \
         fmu-controller/src/) by \
         `cargo run --release -p packaging -- --write-model-descriptions`; the test command's \
         `packaging --check` fails when this file is out of date. Do not edit it by hand. Every value is in the \
         parameter's unit; the default is the start value of modelDescription.xml; `> min` is an exclusive \
         lower bound. A parameter's description names the source of its default; the FMU's \
         documentation/index.html lists the same table with every other variable.\n",
    );
    for spec in selected_fmus(false) {
        s.push('\n');
        s.push_str(&(spec.parameters_doc)(&(spec.presets)()));
    }
    s
}

/// (committed path, generated text) of every file generated from the code:
/// every shipped FMU's XML, FMI 2.0 then FMI 3.0, and docs/parameters.md.
fn model_description_files(workspace_root: &Path) -> Vec<(PathBuf, String)> {
    let specs = selected_fmus(false);
    let two = specs
        .iter()
        .map(|s| (committed_model_description(workspace_root, s.model_identifier), (s.model_description)()));
    let three = specs
        .iter()
        .map(|s| (committed_model_description3(workspace_root, s.model_identifier), (s.model_description3)()));
    two.chain(three).chain([(workspace_root.join(PARAMETERS_DOC), parameters_doc())]).collect()
}

/// The workspace root (compile-time location of this crate's parent).
pub fn workspace_root_from_manifest() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("packaging lives in the workspace").to_path_buf()
}

/// A short diff of two texts, or `None` when they are equal: the first and
/// last differing lines with up to `max_lines` lines of each side between
/// the common prefix and suffix.
pub fn diff_summary(committed: &str, generated: &str, max_lines: usize) -> Option<String> {
    if committed == generated {
        return None;
    }
    let a: Vec<&str> = committed.lines().collect();
    let b: Vec<&str> = generated.lines().collect();
    let prefix = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let suffix = a[prefix..].iter().rev().zip(b[prefix..].iter().rev()).take_while(|(x, y)| x == y).count();
    let removed = &a[prefix..a.len() - suffix];
    let added = &b[prefix..b.len() - suffix];
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  committed {} lines, generated {} lines; differing block at line {}: {} committed line(s) replaced by {} \
            generated line(s)",
        a.len(),
        b.len(),
        prefix + 1,
        removed.len(),
        added.len()
    );
    if removed.is_empty() && added.is_empty() {
        let _ = writeln!(s, "  (the texts differ only in line endings or a trailing newline)");
    }
    for (sign, lines) in [('-', removed), ('+', added)] {
        for line in lines.iter().take(max_lines) {
            let _ = writeln!(s, "  {sign} {line}");
        }
        if lines.len() > max_lines {
            let _ = writeln!(s, "  {sign} ... {} more", lines.len() - max_lines);
        }
    }
    Some(s)
}

/// Compare the generated XML of every shipped FMU with its committed copy.
/// Returns one message per FMU whose copy is missing or differs.
pub fn check_model_descriptions(workspace_root: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for (path, generated) in model_description_files(workspace_root) {
        match std::fs::read_to_string(&path) {
            Err(e) => problems.push(format!("{}: cannot read the committed copy: {e}", path.display())),
            Ok(committed) => {
                if let Some(d) = diff_summary(&committed, &generated, 20) {
                    problems.push(format!("{} differs from the XML generated from the code:\n{d}", path.display()));
                }
            }
        }
    }
    problems
}

/// Write the committed copies of every shipped FMU's XML; returns the
/// files that changed.
pub fn write_model_descriptions(workspace_root: &Path) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(workspace_root.join("modelDescription").join(FMI3_SUBDIR))?;
    let mut changed = Vec::new();
    for (path, generated) in model_description_files(workspace_root) {
        if std::fs::read_to_string(&path).ok().as_deref() != Some(generated.as_str()) {
            std::fs::write(&path, generated)?;
            changed.push(path);
        }
    }
    Ok(changed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platform_folders_follow_fmi2() {
        let p = Platform::from_target_triple("x86_64-unknown-linux-gnu").unwrap();
        assert_eq!(p.folder, "linux64");
        assert_eq!(p.built_library_name("fmu_plant_fmu"), "libfmu_plant_fmu.so");
        assert_eq!(p.archive_binary_path("DhtPlant"), "binaries/linux64/DhtPlant.so");
        assert_eq!(Platform::from_target_triple("i686-unknown-linux-gnu").unwrap().folder, "linux32");
        let mac = Platform::from_target_triple("x86_64-apple-darwin").unwrap();
        assert_eq!((mac.folder, mac.extension), ("darwin64", "dylib"));
        let win = Platform::from_target_triple("x86_64-pc-windows-msvc").unwrap();
        assert_eq!((win.folder, win.built_library_name("x").as_str()), ("win64", "x.dll"));
        assert_eq!(Platform::from_target_triple("i686-pc-windows-gnu").unwrap().folder, "win32");
        let err = Platform::from_target_triple("aarch64-unknown-linux-gnu").unwrap_err();
        assert!(err.contains("aarch64") && err.contains("FMI 2.0"), "{err}");
        assert!(Platform::from_target_triple("aarch64-apple-darwin").is_err());
        assert!(Platform::from_target_triple("x86_64-unknown-freebsd").is_err());
    }

    #[test]
    fn archives_are_deterministic_and_sorted() {
        let dir = std::env::temp_dir().join(format!("dht-packaging-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let entries = vec![
            ("modelDescription.xml".to_string(), b"<xml/>".to_vec()),
            ("binaries/linux64/X.so".to_string(), vec![0u8; 1000]),
            ("documentation/index.html".to_string(), b"<html/>".to_vec()),
        ];
        let a = dir.join("a.fmu");
        let b = dir.join("b.fmu");
        write_fmu(&a, entries.clone()).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100));
        let mut reversed = entries.clone();
        reversed.reverse();
        write_fmu(&b, reversed).unwrap();
        let bytes_a = std::fs::read(&a).unwrap();
        assert_eq!(bytes_a, std::fs::read(&b).unwrap());
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes_a)).unwrap();
        let names: Vec<String> = zip.file_names().map(str::to_string).collect();
        assert_eq!(names, ["binaries/linux64/X.so", "documentation/index.html", "modelDescription.xml"]);
        let f = zip.by_name("binaries/linux64/X.so").unwrap();
        assert_eq!(f.compression(), zip::CompressionMethod::Deflated);
        assert_eq!(f.size(), 1000);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn diff_summary_shows_the_changed_block() {
        assert_eq!(diff_summary("a\nb\n", "a\nb\n", 5), None);
        let d = diff_summary("a\nb\nc\nd\n", "a\nB\nc\nd\n", 5).unwrap();
        assert!(d.contains("line 2") && d.contains("- b") && d.contains("+ B"), "{d}");
        let d = diff_summary("a\n", "a\nx\ny\nz\n", 2).unwrap();
        assert!(d.contains("+ x") && d.contains("+ y") && d.contains("... 1 more"), "{d}");
    }

    /// The equations of the documentation pages are MathML: every `<math>`
    /// element is well-formed XML of MathML Core elements with its plain
    /// form as `alttext`; the plant's page holds its equations of motion, the
    /// controllers' their formulas.
    #[test]
    fn documentation_equations_are_well_formed_mathml() {
        const MATHML: [&str; 9] = ["math", "mi", "mn", "mo", "mrow", "msub", "msup", "mfrac", "msqrt"];
        for f in FMUS.iter().filter(|f| !f.test_only) {
            let html = (f.documentation)();
            let (mut rest, mut n) = (html.as_str(), 0);
            while let Some(i) = rest.find("<math") {
                let end = i
                    + rest[i..].find("</math>").unwrap_or_else(|| panic!("{}: an unclosed <math>", f.model_identifier))
                    + "</math>".len();
                let doc = roxmltree::Document::parse(&rest[i..end])
                    .unwrap_or_else(|e| panic!("{}: {e}: {}", f.model_identifier, &rest[i..end]));
                let root = doc.root_element();
                assert!(
                    root.attribute("alttext").is_some_and(|t| !t.is_empty()),
                    "{}: no alttext: {}",
                    f.model_identifier,
                    &rest[i..end]
                );
                assert!(matches!(root.attribute("display"), None | Some("block")));
                for el in root.descendants().filter(|d| d.is_element()) {
                    assert!(
                        MATHML.contains(&el.tag_name().name()),
                        "{}: <{}>",
                        f.model_identifier,
                        el.tag_name().name()
                    );
                }
                n += 1;
                rest = &rest[end..];
            }
            let least = match f.model_identifier {
                "DhtPlant" => 15,
                "DhtCoordinatedController" => 3,
                "DhtBaselineController" => 2,
                _ => 0,
            };
            assert!(n >= least, "{}: {n} equations, expected at least {least}", f.model_identifier);
            if f.model_identifier == "DhtPlant" {
                assert!(html.contains("alttext=\"I1*dw_eng/dt = T_eng - T_clutch\""));
            }
        }
    }

    #[test]
    fn model_identifiers_and_packages_are_unique() {
        let mut ids = std::collections::HashSet::new();
        for f in FMUS {
            assert!(ids.insert(f.model_identifier), "{}", f.model_identifier);
            assert!(ids.insert(f.package), "{}", f.package);
        }
    }
}
