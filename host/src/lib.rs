//! `host`: a small FMI 2.0 and FMI 3.0 Co-Simulation importer over
//! `libloading`.
//!
//! Its C declarations ([`raw`], [`raw3`]) are its own, written from the FMI
//! 2.0 and 3.0 standard headers, not taken from the exporter (`fmi-layer`): the
//! tests that load the project's FMUs through this host check the
//! exporter's C types against an independent reading of the standard.
//!
//! [`Fmu::load`] opens a `.fmu` (unzipped into a temporary directory; the
//! version is the modelDescription's `fmiVersion`) or a shared library
//! directly (FMI 2.0; [`Fmu::load_library`] names the version) and resolves
//! the `fmi2*` or `fmi3*` functions; [`Instance`] is a thin,
//! allocation-free wrapper for the usual calls, the same methods for both
//! versions (an FMI 3.0 instance: `get_real` is fmi3GetFloat64,
//! `get_integer` fmi3GetInt32, `setup_experiment` keeps the times for
//! fmi3EnterInitializationMode), and [`Instance::api`] / [`Instance::api3`] /
//! [`Instance::component`] give the raw function pointers for tests that
//! must pass invalid arguments.
//!
//! The logger given to every instance records its messages into a
//! thread-safe list owned by that instance (reached through the
//! `componentEnvironment` / `instanceEnvironment` pointer), together with
//! the environment pointer it was called with, so tests can check both.
//!
//! Limitation: Rust cannot define a C variadic function, so the FMI 2.0
//! logger reads only the `message` argument and treats it as printf format
//! without arguments ("%%" becomes "%"). The project's FMUs always log that
//! way. (FMI 3.0's logger has no format.)

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

pub mod connect;
pub mod model_description;
pub mod workspace;
pub use connect::{connect_by_name, Input};
pub use model_description::{BaseType, FmiVersion, ScalarVariable};
pub use workspace::{packaged_fmu, packaged_fmu3, packaged_fmu_of, workspace_cdylib};

/// The C types and the table of function pointers of fmi2Functions.h,
/// declared here independently of fmi-layer on purpose (the importer must
/// not take the exporter's word for the ABI).
#[allow(non_snake_case, non_camel_case_types)]
pub mod raw {
    use std::ffi::{c_char, c_int, c_uint, c_void};

    pub type fmi2Component = *mut c_void;
    pub type fmi2ComponentEnvironment = *mut c_void;
    pub type fmi2FMUstate = *mut c_void;
    pub type fmi2ValueReference = c_uint;
    pub type fmi2Real = f64;
    pub type fmi2Integer = c_int;
    pub type fmi2Boolean = c_int;
    pub type fmi2String = *const c_char;
    pub type fmi2Byte = c_char;
    pub type fmi2Status = c_int;
    pub type fmi2Type = c_int;
    pub type fmi2StatusKind = c_int;

    pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
    pub const FMI2_CO_SIMULATION: fmi2Type = 1;
    pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
    pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
    pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
    pub const FMI2_TERMINATED: fmi2StatusKind = 3;

    /// The logger as this host defines it (see the crate note on varargs).
    pub type Logger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

    #[repr(C)]
    pub struct CallbackFunctions {
        pub logger: Option<Logger>,
        pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
        pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
        pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
        pub componentEnvironment: fmi2ComponentEnvironment,
    }

    type C = fmi2Component;
    type Vr = *const fmi2ValueReference;
    type St = fmi2Status;

    /// The 34 functions of FMI 2.0 Co-Simulation.
    #[derive(Clone, Copy)]
    pub struct Api {
        pub fmi2GetTypesPlatform: unsafe extern "C" fn() -> fmi2String,
        pub fmi2GetVersion: unsafe extern "C" fn() -> fmi2String,
        pub fmi2SetDebugLogging: unsafe extern "C" fn(C, fmi2Boolean, usize, *const fmi2String) -> St,
        pub fmi2Instantiate: unsafe extern "C" fn(
            fmi2String,
            fmi2Type,
            fmi2String,
            fmi2String,
            *const CallbackFunctions,
            fmi2Boolean,
            fmi2Boolean,
        ) -> C,
        pub fmi2FreeInstance: unsafe extern "C" fn(C),
        pub fmi2SetupExperiment: unsafe extern "C" fn(C, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> St,
        pub fmi2EnterInitializationMode: unsafe extern "C" fn(C) -> St,
        pub fmi2ExitInitializationMode: unsafe extern "C" fn(C) -> St,
        pub fmi2Terminate: unsafe extern "C" fn(C) -> St,
        pub fmi2Reset: unsafe extern "C" fn(C) -> St,
        pub fmi2GetReal: unsafe extern "C" fn(C, Vr, usize, *mut fmi2Real) -> St,
        pub fmi2GetInteger: unsafe extern "C" fn(C, Vr, usize, *mut fmi2Integer) -> St,
        pub fmi2GetBoolean: unsafe extern "C" fn(C, Vr, usize, *mut fmi2Boolean) -> St,
        pub fmi2GetString: unsafe extern "C" fn(C, Vr, usize, *mut fmi2String) -> St,
        pub fmi2SetReal: unsafe extern "C" fn(C, Vr, usize, *const fmi2Real) -> St,
        pub fmi2SetInteger: unsafe extern "C" fn(C, Vr, usize, *const fmi2Integer) -> St,
        pub fmi2SetBoolean: unsafe extern "C" fn(C, Vr, usize, *const fmi2Boolean) -> St,
        pub fmi2SetString: unsafe extern "C" fn(C, Vr, usize, *const fmi2String) -> St,
        pub fmi2GetFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> St,
        pub fmi2SetFMUstate: unsafe extern "C" fn(C, fmi2FMUstate) -> St,
        pub fmi2FreeFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> St,
        pub fmi2SerializedFMUstateSize: unsafe extern "C" fn(C, fmi2FMUstate, *mut usize) -> St,
        pub fmi2SerializeFMUstate: unsafe extern "C" fn(C, fmi2FMUstate, *mut fmi2Byte, usize) -> St,
        pub fmi2DeSerializeFMUstate: unsafe extern "C" fn(C, *const fmi2Byte, usize, *mut fmi2FMUstate) -> St,
        pub fmi2GetDirectionalDerivative:
            unsafe extern "C" fn(C, Vr, usize, Vr, usize, *const fmi2Real, *mut fmi2Real) -> St,
        pub fmi2SetRealInputDerivatives: unsafe extern "C" fn(C, Vr, usize, *const fmi2Integer, *const fmi2Real) -> St,
        pub fmi2GetRealOutputDerivatives: unsafe extern "C" fn(C, Vr, usize, *const fmi2Integer, *mut fmi2Real) -> St,
        pub fmi2DoStep: unsafe extern "C" fn(C, fmi2Real, fmi2Real, fmi2Boolean) -> St,
        pub fmi2CancelStep: unsafe extern "C" fn(C) -> St,
        pub fmi2GetStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2Status) -> St,
        pub fmi2GetRealStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2Real) -> St,
        pub fmi2GetIntegerStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2Integer) -> St,
        pub fmi2GetBooleanStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2Boolean) -> St,
        pub fmi2GetStringStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2String) -> St,
    }

    impl Api {
        /// Resolve every function from `lib`.
        ///
        /// # Safety
        /// `lib` must be an FMI 2.0 binary whose symbols have the standard
        /// signatures; the pointers are valid while `lib` stays loaded.
        pub unsafe fn load(lib: &libloading::Library) -> Result<Api, libloading::Error> {
            macro_rules! sym {
                ($name:ident) => {
                    *lib.get(concat!(stringify!($name), "\0").as_bytes())?
                };
            }
            Ok(Api {
                fmi2GetTypesPlatform: sym!(fmi2GetTypesPlatform),
                fmi2GetVersion: sym!(fmi2GetVersion),
                fmi2SetDebugLogging: sym!(fmi2SetDebugLogging),
                fmi2Instantiate: sym!(fmi2Instantiate),
                fmi2FreeInstance: sym!(fmi2FreeInstance),
                fmi2SetupExperiment: sym!(fmi2SetupExperiment),
                fmi2EnterInitializationMode: sym!(fmi2EnterInitializationMode),
                fmi2ExitInitializationMode: sym!(fmi2ExitInitializationMode),
                fmi2Terminate: sym!(fmi2Terminate),
                fmi2Reset: sym!(fmi2Reset),
                fmi2GetReal: sym!(fmi2GetReal),
                fmi2GetInteger: sym!(fmi2GetInteger),
                fmi2GetBoolean: sym!(fmi2GetBoolean),
                fmi2GetString: sym!(fmi2GetString),
                fmi2SetReal: sym!(fmi2SetReal),
                fmi2SetInteger: sym!(fmi2SetInteger),
                fmi2SetBoolean: sym!(fmi2SetBoolean),
                fmi2SetString: sym!(fmi2SetString),
                fmi2GetFMUstate: sym!(fmi2GetFMUstate),
                fmi2SetFMUstate: sym!(fmi2SetFMUstate),
                fmi2FreeFMUstate: sym!(fmi2FreeFMUstate),
                fmi2SerializedFMUstateSize: sym!(fmi2SerializedFMUstateSize),
                fmi2SerializeFMUstate: sym!(fmi2SerializeFMUstate),
                fmi2DeSerializeFMUstate: sym!(fmi2DeSerializeFMUstate),
                fmi2GetDirectionalDerivative: sym!(fmi2GetDirectionalDerivative),
                fmi2SetRealInputDerivatives: sym!(fmi2SetRealInputDerivatives),
                fmi2GetRealOutputDerivatives: sym!(fmi2GetRealOutputDerivatives),
                fmi2DoStep: sym!(fmi2DoStep),
                fmi2CancelStep: sym!(fmi2CancelStep),
                fmi2GetStatus: sym!(fmi2GetStatus),
                fmi2GetRealStatus: sym!(fmi2GetRealStatus),
                fmi2GetIntegerStatus: sym!(fmi2GetIntegerStatus),
                fmi2GetBooleanStatus: sym!(fmi2GetBooleanStatus),
                fmi2GetStringStatus: sym!(fmi2GetStringStatus),
            })
        }
    }
}

/// The C types and the functions of FMI 3.0 Co-Simulation that this host
/// calls (fmi3FunctionTypes.h), declared independently of fmi-layer.
#[allow(non_snake_case, non_camel_case_types)]
pub mod raw3 {
    use std::ffi::{c_char, c_int, c_void};

    pub type fmi3Instance = *mut c_void;
    pub type fmi3InstanceEnvironment = *mut c_void;
    pub type fmi3FMUState = *mut c_void;
    pub type fmi3ValueReference = u32;
    pub type fmi3Float64 = f64;
    pub type fmi3Int32 = i32;
    pub type fmi3Int64 = i64;
    /// C99 `bool`.
    pub type fmi3Boolean = bool;
    pub type fmi3String = *const c_char;
    pub type fmi3Byte = u8;
    pub type fmi3Status = c_int;

    pub type LogMessage = unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
    pub type IntermediateUpdate =
        unsafe extern "C" fn(fmi3InstanceEnvironment, f64, bool, bool, bool, bool, *mut bool, *mut f64);

    type I = fmi3Instance;
    type Vr = *const fmi3ValueReference;
    type St = fmi3Status;

    /// The FMI 3.0 functions this host uses.
    #[derive(Clone, Copy)]
    pub struct Api {
        pub fmi3GetVersion: unsafe extern "C" fn() -> fmi3String,
        pub fmi3SetDebugLogging: unsafe extern "C" fn(I, fmi3Boolean, usize, *const fmi3String) -> St,
        pub fmi3InstantiateCoSimulation: unsafe extern "C" fn(
            fmi3String,
            fmi3String,
            fmi3String,
            fmi3Boolean,
            fmi3Boolean,
            fmi3Boolean,
            fmi3Boolean,
            Vr,
            usize,
            fmi3InstanceEnvironment,
            Option<LogMessage>,
            Option<IntermediateUpdate>,
        ) -> I,
        pub fmi3FreeInstance: unsafe extern "C" fn(I),
        pub fmi3EnterInitializationMode: unsafe extern "C" fn(I, fmi3Boolean, f64, f64, fmi3Boolean, f64) -> St,
        pub fmi3ExitInitializationMode: unsafe extern "C" fn(I) -> St,
        pub fmi3Terminate: unsafe extern "C" fn(I) -> St,
        pub fmi3Reset: unsafe extern "C" fn(I) -> St,
        pub fmi3GetFloat64: unsafe extern "C" fn(I, Vr, usize, *mut f64, usize) -> St,
        pub fmi3GetInt32: unsafe extern "C" fn(I, Vr, usize, *mut fmi3Int32, usize) -> St,
        pub fmi3GetInt64: unsafe extern "C" fn(I, Vr, usize, *mut fmi3Int64, usize) -> St,
        pub fmi3GetBoolean: unsafe extern "C" fn(I, Vr, usize, *mut fmi3Boolean, usize) -> St,
        pub fmi3GetString: unsafe extern "C" fn(I, Vr, usize, *mut fmi3String, usize) -> St,
        pub fmi3SetFloat64: unsafe extern "C" fn(I, Vr, usize, *const f64, usize) -> St,
        pub fmi3SetInt32: unsafe extern "C" fn(I, Vr, usize, *const fmi3Int32, usize) -> St,
        pub fmi3SetInt64: unsafe extern "C" fn(I, Vr, usize, *const fmi3Int64, usize) -> St,
        pub fmi3SetBoolean: unsafe extern "C" fn(I, Vr, usize, *const fmi3Boolean, usize) -> St,
        pub fmi3SetString: unsafe extern "C" fn(I, Vr, usize, *const fmi3String, usize) -> St,
        pub fmi3GetFMUState: unsafe extern "C" fn(I, *mut fmi3FMUState) -> St,
        pub fmi3SetFMUState: unsafe extern "C" fn(I, fmi3FMUState) -> St,
        pub fmi3FreeFMUState: unsafe extern "C" fn(I, *mut fmi3FMUState) -> St,
        pub fmi3SerializedFMUStateSize: unsafe extern "C" fn(I, fmi3FMUState, *mut usize) -> St,
        pub fmi3SerializeFMUState: unsafe extern "C" fn(I, fmi3FMUState, *mut fmi3Byte, usize) -> St,
        pub fmi3DeserializeFMUState: unsafe extern "C" fn(I, *const fmi3Byte, usize, *mut fmi3FMUState) -> St,
        pub fmi3DoStep: unsafe extern "C" fn(I, f64, f64, fmi3Boolean, *mut bool, *mut bool, *mut bool, *mut f64) -> St,
    }

    impl Api {
        /// Resolve every function from `lib`.
        ///
        /// # Safety
        /// `lib` must be an FMI 3.0 binary whose symbols have the standard
        /// signatures; the pointers are valid while `lib` stays loaded.
        pub unsafe fn load(lib: &libloading::Library) -> Result<Api, libloading::Error> {
            macro_rules! sym {
                ($name:ident) => {
                    *lib.get(concat!(stringify!($name), "\0").as_bytes())?
                };
            }
            Ok(Api {
                fmi3GetVersion: sym!(fmi3GetVersion),
                fmi3SetDebugLogging: sym!(fmi3SetDebugLogging),
                fmi3InstantiateCoSimulation: sym!(fmi3InstantiateCoSimulation),
                fmi3FreeInstance: sym!(fmi3FreeInstance),
                fmi3EnterInitializationMode: sym!(fmi3EnterInitializationMode),
                fmi3ExitInitializationMode: sym!(fmi3ExitInitializationMode),
                fmi3Terminate: sym!(fmi3Terminate),
                fmi3Reset: sym!(fmi3Reset),
                fmi3GetFloat64: sym!(fmi3GetFloat64),
                fmi3GetInt32: sym!(fmi3GetInt32),
                fmi3GetInt64: sym!(fmi3GetInt64),
                fmi3GetBoolean: sym!(fmi3GetBoolean),
                fmi3GetString: sym!(fmi3GetString),
                fmi3SetFloat64: sym!(fmi3SetFloat64),
                fmi3SetInt32: sym!(fmi3SetInt32),
                fmi3SetInt64: sym!(fmi3SetInt64),
                fmi3SetBoolean: sym!(fmi3SetBoolean),
                fmi3SetString: sym!(fmi3SetString),
                fmi3GetFMUState: sym!(fmi3GetFMUState),
                fmi3SetFMUState: sym!(fmi3SetFMUState),
                fmi3FreeFMUState: sym!(fmi3FreeFMUState),
                fmi3SerializedFMUStateSize: sym!(fmi3SerializedFMUStateSize),
                fmi3SerializeFMUState: sym!(fmi3SerializeFMUState),
                fmi3DeserializeFMUState: sym!(fmi3DeserializeFMUState),
                fmi3DoStep: sym!(fmi3DoStep),
            })
        }
    }
}

/// The function table of a loaded FMU, by version.
#[derive(Clone, Copy)]
enum Functions {
    V2(Api),
    V3(raw3::Api),
}

use raw::*;

/// fmi2Status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    /// A value outside the enum (a broken FMU).
    Invalid(i32),
}

impl Status {
    pub fn from_raw(s: fmi2Status) -> Status {
        match s {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            x => Status::Invalid(x),
        }
    }
}

/// A call that returned something worse than fmi2Warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmiError {
    pub function: &'static str,
    pub status: Status,
}

impl fmt::Display for FmiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} returned {:?}", self.function, self.status)
    }
}

impl std::error::Error for FmiError {}

pub type FmiResult<T = ()> = Result<T, FmiError>;

#[inline]
fn check(function: &'static str, s: fmi2Status) -> FmiResult {
    match s {
        0 | 1 => Ok(()),
        x => Err(FmiError { function, status: Status::from_raw(x) }),
    }
}

/// Loading errors.
#[derive(Debug)]
pub enum LoadError {
    Io(std::io::Error),
    Zip(zip::result::ZipError),
    Library(libloading::Error),
    ModelDescription(String),
    Instantiate(String),
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::Io(e) => write!(f, "I/O error: {e}"),
            LoadError::Zip(e) => write!(f, "cannot unzip the FMU: {e}"),
            LoadError::Library(e) => write!(f, "cannot load the FMU binary: {e}"),
            LoadError::ModelDescription(e) => write!(f, "modelDescription.xml: {e}"),
            LoadError::Instantiate(e) => write!(f, "fmi2Instantiate failed: {e}"),
        }
    }
}

impl std::error::Error for LoadError {}

impl From<std::io::Error> for LoadError {
    fn from(e: std::io::Error) -> Self {
        LoadError::Io(e)
    }
}

/// Prefix of the folders an archive is unpacked into, in the temporary
/// directory: `dht-fmu-<model>-<pid>-<n>-<nanos>`.
const TEMP_PREFIX: &str = "dht-fmu-";

/// A temporary directory removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(stem: &str) -> std::io::Result<TempDir> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        static SWEPT: std::sync::Once = std::sync::Once::new();
        SWEPT.call_once(|| remove_stale_unpacked(&std::env::temp_dir()));
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
        let dir = std::env::temp_dir().join(format!(
            "{TEMP_PREFIX}{stem}-{}-{}-{nanos}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir)?;
        Ok(TempDir(dir))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The process id in an unpacked folder's name `dht-fmu-<model>-<pid>-<n>-<nanos>`
/// (model identifiers may hold dashes: the pid is the third field from the end).
fn unpacked_owner(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(TEMP_PREFIX)?;
    let mut fields = rest.rsplitn(4, '-');
    let (_nanos, _n, pid, _model) = (fields.next()?, fields.next()?, fields.next()?, fields.next()?);
    pid.parse().ok()
}

/// Remove the unpacked folders in `dir` left by processes that ended without
/// dropping their FMUs (killed, or an FMU kept in a static until exit).
/// Linux only: a process is known to be gone when /proc has no entry for it;
/// elsewhere nothing is removed. Folders of live processes are never touched.
fn remove_stale_unpacked(dir: &Path) {
    let proc_dir = Path::new("/proc");
    if !cfg!(target_os = "linux") || !proc_dir.join("self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(unpacked_owner) else { continue };
        if pid != std::process::id() && !proc_dir.join(pid.to_string()).exists() {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// The value of attribute `name` in the first `<element ...>` tag of `xml`.
pub fn xml_attr(xml: &str, element: &str, name: &str) -> Option<String> {
    let start = xml.find(&format!("<{element}"))?;
    let tag = &xml[start..start + xml[start..].find('>')?];
    let pat = format!(" {name}=\"");
    let i =
        tag.find(&pat).or_else(|| tag.find(&format!("\n{name}=\"")).or_else(|| tag.find(&format!("\t{name}=\""))))?;
    let rest = &tag[i + pat.len()..];
    Some(rest[..rest.find('"')?].to_string())
}

/// A loaded FMU binary.
pub struct Fmu {
    api: Functions,
    // Field order matters: the library is unloaded before its directory is
    // removed.
    _lib: libloading::Library,
    _dir: Option<TempDir>,
    model_identifier: String,
    guid: Option<String>,
    /// fmuResourceLocation: a `file:` URI (FMI 2.0) or a native path with a
    /// trailing separator (FMI 3.0).
    resource_uri: Option<CString>,
    binary: PathBuf,
    variables: Vec<ScalarVariable>,
    model_structure: model_description::ModelStructure,
    /// FMI 3.0: the value references of the Enumeration variables (sorted),
    /// which `get_integer` / `set_integer` reach through fmi3Get/SetInt64.
    enumerations: Vec<u32>,
}

impl Fmu {
    /// Load a `.fmu` archive (unzipped into a temporary directory; FMI 2.0
    /// or 3.0 by the modelDescription's `fmiVersion`, binary
    /// `binaries/linux64/<modelIdentifier>.so` or
    /// `binaries/x86_64-linux/<modelIdentifier>.so`) or an FMI 2.0 shared
    /// library. For a bare library the GUID is unknown and must be given to
    /// [`Fmu::instantiate_with`].
    pub fn load(path: impl AsRef<Path>) -> Result<Arc<Fmu>, LoadError> {
        let path = path.as_ref();
        if path.extension().is_some_and(|e| e == "fmu") {
            Self::load_archive(path)
        } else {
            Self::load_library(path, FmiVersion::V2)
        }
    }

    /// Load a bare shared library through its FMI `version` functions (the
    /// project's libraries export both).
    pub fn load_library(path: impl AsRef<Path>, version: FmiVersion) -> Result<Arc<Fmu>, LoadError> {
        let path = path.as_ref();
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        let id = stem.strip_prefix("lib").unwrap_or(stem).to_string();
        Self::open(path.to_path_buf(), version, None, id, None, None)
    }

    fn load_archive(path: &Path) -> Result<Arc<Fmu>, LoadError> {
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        let dir = TempDir::new(stem)?;
        let file = std::fs::File::open(path)?;
        let mut zip = zip::ZipArchive::new(file).map_err(LoadError::Zip)?;
        zip.extract(&dir.0).map_err(LoadError::Zip)?;
        let xml = std::fs::read_to_string(dir.0.join("modelDescription.xml"))?;
        let version = FmiVersion::of(&xml).map_err(LoadError::ModelDescription)?;
        let id = xml_attr(&xml, "CoSimulation", "modelIdentifier")
            .ok_or_else(|| LoadError::ModelDescription("no CoSimulation element with a modelIdentifier".into()))?;
        let (token, platform) = match version {
            FmiVersion::V2 => ("guid", "linux64"),
            FmiVersion::V3 => ("instantiationToken", "x86_64-linux"),
        };
        let guid = xml_attr(&xml, "fmiModelDescription", token)
            .ok_or_else(|| LoadError::ModelDescription(format!("no {token} attribute")))?;
        let variables = model_description::variables(&xml).map_err(LoadError::ModelDescription)?;
        let model_structure = match version {
            FmiVersion::V2 => model_description::model_structure(&xml),
            FmiVersion::V3 => model_description::model_structure3(&xml, &variables),
        }
        .map_err(LoadError::ModelDescription)?;
        let so = dir.0.join("binaries").join(platform).join(format!("{id}.so"));
        let res = dir.0.join("resources");
        let uri = match version {
            FmiVersion::V2 => CString::new(format!("file://{}/", res.display())).ok(),
            FmiVersion::V3 => CString::new(format!("{}/", res.display())).ok(),
        };
        let mut fmu = Self::open(so, version, Some(guid), id, uri, Some(dir))?;
        let f = Arc::get_mut(&mut fmu).expect("fresh Arc");
        if version == FmiVersion::V3 {
            f.enumerations = variables.iter().filter(|v| v.base_type == BaseType::Enumeration).map(|v| v.vr).collect();
            f.enumerations.sort_unstable();
        }
        f.variables = variables;
        f.model_structure = model_structure;
        Ok(fmu)
    }

    fn open(
        so: PathBuf,
        version: FmiVersion,
        guid: Option<String>,
        model_identifier: String,
        resource_uri: Option<CString>,
        dir: Option<TempDir>,
    ) -> Result<Arc<Fmu>, LoadError> {
        // SAFETY: loading an FMU binary runs its initialisers; FMUs are
        // trusted code here. The symbols are checked against the standard
        // names, their signatures are the standard's.
        let lib = unsafe { libloading::Library::new(&so) }.map_err(LoadError::Library)?;
        let api = match version {
            FmiVersion::V2 => Functions::V2(unsafe { Api::load(&lib) }.map_err(LoadError::Library)?),
            FmiVersion::V3 => Functions::V3(unsafe { raw3::Api::load(&lib) }.map_err(LoadError::Library)?),
        };
        Ok(Arc::new(Fmu {
            api,
            _lib: lib,
            _dir: dir,
            model_identifier,
            guid,
            resource_uri,
            binary: so,
            variables: Vec::new(),
            model_structure: Default::default(),
            enumerations: Vec::new(),
        }))
    }

    /// The FMI version whose functions this FMU was loaded with.
    pub fn fmi_version(&self) -> FmiVersion {
        match self.api {
            Functions::V2(_) => FmiVersion::V2,
            Functions::V3(_) => FmiVersion::V3,
        }
    }

    /// The FMI 2.0 functions.
    ///
    /// # Panics
    /// For an FMU loaded as FMI 3.0 (see [`Fmu::api3`]).
    pub fn api(&self) -> &Api {
        match &self.api {
            Functions::V2(a) => a,
            Functions::V3(_) => {
                panic!("{} is loaded as FMI 3.0: it has no FMI 2.0 function table", self.model_identifier)
            }
        }
    }

    /// The FMI 3.0 functions.
    ///
    /// # Panics
    /// For an FMU loaded as FMI 2.0 (see [`Fmu::api`]).
    pub fn api3(&self) -> &raw3::Api {
        match &self.api {
            Functions::V3(a) => a,
            Functions::V2(_) => {
                panic!("{} is loaded as FMI 2.0: it has no FMI 3.0 function table", self.model_identifier)
            }
        }
    }

    pub fn model_identifier(&self) -> &str {
        &self.model_identifier
    }

    /// The GUID (FMI 2.0) or instantiationToken (FMI 3.0) from
    /// modelDescription.xml (`None` for a bare library).
    pub fn guid(&self) -> Option<&str> {
        self.guid.as_deref()
    }

    /// The variables of the modelDescription (empty for a bare library).
    pub fn variables(&self) -> &[ScalarVariable] {
        &self.variables
    }

    /// The ModelStructure of the modelDescription (empty for a bare library).
    pub fn model_structure(&self) -> &model_description::ModelStructure {
        &self.model_structure
    }

    /// The variable called `name`, if the modelDescription has one.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Value reference of `name`; panics with the FMU's identifier when the
    /// name is unknown (for tests and masters wiring by name).
    pub fn vr(&self, name: &str) -> u32 {
        self.variable(name).unwrap_or_else(|| panic!("{} has no variable {name}", self.model_identifier)).vr
    }

    pub fn binary_path(&self) -> &Path {
        &self.binary
    }

    /// fmi2GetTypesPlatform; FMI 3.0 has none ("default" is its only one).
    pub fn types_platform(&self) -> String {
        match &self.api {
            Functions::V2(a) => unsafe { CStr::from_ptr((a.fmi2GetTypesPlatform)()) }.to_string_lossy().into_owned(),
            Functions::V3(_) => "default".into(),
        }
    }

    /// fmi2GetVersion or fmi3GetVersion.
    pub fn version(&self) -> String {
        let p = match &self.api {
            Functions::V2(a) => unsafe { (a.fmi2GetVersion)() },
            Functions::V3(a) => unsafe { (a.fmi3GetVersion)() },
        };
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }

    /// Instantiate for Co-Simulation with the GUID of the modelDescription,
    /// debug logging off.
    pub fn instantiate(self: &Arc<Self>, name: &str) -> Result<Instance, LoadError> {
        let guid = self.guid.clone().ok_or_else(|| LoadError::Instantiate("GUID unknown for a bare library".into()))?;
        self.instantiate_with(name, &guid, false)
    }

    /// Instantiate for Co-Simulation with an explicit GUID (FMI 3.0: the
    /// instantiationToken; no event mode, no early return).
    pub fn instantiate_with(self: &Arc<Self>, name: &str, guid: &str, logging_on: bool) -> Result<Instance, LoadError> {
        let sink = Box::new(LogSink::named(name));
        let callbacks = Box::new(sink.callbacks());
        let guid_c = CString::new(guid).map_err(|e| LoadError::Instantiate(e.to_string()))?;
        // The FMU must copy the name: the buffer is scribbled over and freed
        // right after the call.
        let mut name_buf = CString::new(name).map_err(|e| LoadError::Instantiate(e.to_string()))?.into_bytes_with_nul();
        let res = self.resource_uri.as_ref().map_or(std::ptr::null(), |u| u.as_ptr());
        let c = match &self.api {
            Functions::V2(a) => unsafe {
                (a.fmi2Instantiate)(
                    name_buf.as_ptr().cast(),
                    FMI2_CO_SIMULATION,
                    guid_c.as_ptr(),
                    res,
                    &*callbacks,
                    0,
                    c_int::from(logging_on),
                )
            },
            Functions::V3(a) => unsafe {
                let env = &*sink as *const LogSink as *mut c_void;
                (a.fmi3InstantiateCoSimulation)(
                    name_buf.as_ptr().cast(),
                    guid_c.as_ptr(),
                    res,
                    false,
                    logging_on,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    Some(log_callback3),
                    None,
                )
            },
        };
        let n = name_buf.len();
        name_buf[..n - 1].fill(b'#');
        drop(name_buf);
        if c.is_null() {
            let msgs: Vec<String> = sink.records().into_iter().map(|r| r.message).collect();
            return Err(LoadError::Instantiate(msgs.join("; ")));
        }
        Ok(Instance { fmu: Arc::clone(self), c, sink, _callbacks: callbacks, experiment: (0.0, None), last_time: 0.0 })
    }
}

/// One message received by the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// The componentEnvironment pointer the FMU passed.
    pub env: usize,
    /// The instance name the FMU passed (FMI 2.0), or the one it was
    /// instantiated with (FMI 3.0, whose logger has no name argument).
    pub instance_name: String,
    pub status: Status,
    pub category: String,
    pub message: String,
}

const SINK_MAGIC: u64 = 0x4c4f_4753_494e_4b31;

/// The per-instance message list behind componentEnvironment.
pub struct LogSink {
    magic: u64,
    name: String,
    records: Mutex<Vec<LogRecord>>,
}

impl LogSink {
    pub fn new() -> LogSink {
        LogSink::named("")
    }

    /// A sink for the instance `name` (the name of its FMI 3.0 records).
    pub fn named(name: &str) -> LogSink {
        LogSink { magic: SINK_MAGIC, name: name.to_string(), records: Mutex::new(Vec::new()) }
    }

    pub fn records(&self) -> Vec<LogRecord> {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    pub fn take(&self) -> Vec<LogRecord> {
        std::mem::take(&mut *self.records.lock().unwrap_or_else(|e| e.into_inner()))
    }

    /// Callback functions whose logger records into this sink (for raw
    /// calls of fmi2Instantiate).
    pub fn callbacks(&self) -> CallbackFunctions {
        CallbackFunctions {
            logger: Some(log_callback),
            allocateMemory: Some(calloc_callback),
            freeMemory: Some(free_callback),
            stepFinished: None,
            componentEnvironment: self as *const LogSink as *mut c_void,
        }
    }

    /// The FMI 3.0 logger recording into the sink given as
    /// instanceEnvironment (for raw calls of fmi3InstantiateCoSimulation).
    pub fn log_message3() -> raw3::LogMessage {
        log_callback3
    }

    fn push(&self, r: LogRecord) {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).push(r);
    }
}

impl Default for LogSink {
    fn default() -> Self {
        LogSink::new()
    }
}

/// Messages whose componentEnvironment was null or not one of our sinks.
static STRAY: Mutex<Vec<LogRecord>> = Mutex::new(Vec::new());

/// Messages that reached the logger with a wrong componentEnvironment.
pub fn stray_log_records() -> Vec<LogRecord> {
    STRAY.lock().unwrap_or_else(|e| e.into_inner()).clone()
}

fn lossy(p: *const c_char) -> String {
    if p.is_null() {
        "<null>".to_string()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Record `r` (its instance name from the sink when `name` is None) into
/// the sink behind `env`, or the stray list.
unsafe fn record(env: *mut c_void, name: Option<String>, status: Status, category: String, message: String) {
    let sink = env as *const LogSink;
    let ours = !sink.is_null() && (*sink).magic == SINK_MAGIC;
    let instance_name = name.unwrap_or_else(|| if ours { (*sink).name.clone() } else { String::new() });
    let r = LogRecord { env: env as usize, instance_name, status, category, message };
    if std::env::var_os("DHT_FMU_LOG").is_some() {
        eprintln!("[{}] {:?} {}: {}", r.instance_name, r.status, r.category, r.message);
    }
    if ours {
        (*sink).push(r);
    } else {
        STRAY.lock().unwrap_or_else(|e| e.into_inner()).push(r);
    }
}

unsafe extern "C" fn log_callback(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    record(
        env,
        Some(lossy(instance_name)),
        Status::from_raw(status),
        lossy(category),
        lossy(message).replace("%%", "%"),
    );
}

unsafe extern "C" fn log_callback3(
    env: raw3::fmi3InstanceEnvironment,
    status: raw3::fmi3Status,
    category: raw3::fmi3String,
    message: raw3::fmi3String,
) {
    record(env, None, Status::from_raw(status), lossy(category), lossy(message));
}

unsafe extern "C" fn calloc_callback(n: usize, size: usize) -> *mut c_void {
    libc::calloc(n, size)
}

unsafe extern "C" fn free_callback(p: *mut c_void) {
    libc::free(p)
}

/// An FMU state owned by the instance that made it; give it back with
/// [`Instance::free_fmu_state`] (it leaks otherwise).
#[derive(Debug)]
pub struct FmuState(fmi2FMUstate);

impl FmuState {
    pub fn as_ptr(&self) -> fmi2FMUstate {
        self.0
    }
}

/// A Co-Simulation instance; freed on drop.
pub struct Instance {
    fmu: Arc<Fmu>,
    c: fmi2Component,
    sink: Box<LogSink>,
    _callbacks: Box<CallbackFunctions>,
    /// FMI 3.0: start and stop time of `setup_experiment`, passed to
    /// fmi3EnterInitializationMode.
    experiment: (f64, Option<f64>),
    /// FMI 3.0: lastSuccessfulTime of the last fmi3DoStep.
    last_time: f64,
}

// SAFETY: an FMI instance may be used from any thread as long as calls are
// not concurrent; `&mut self` on every call guarantees that.
unsafe impl Send for Instance {}

const BOOL_CHUNK: usize = 64;

/// `get_*` and `set_*` of an FMI type whose values cross the C ABI as
/// they are (fmi2Real / fmi3Float64, fmi2Integer / fmi3Int32): the slices'
/// lengths checked, the status turned into an [`FmiResult`] named after
/// the C function.
macro_rules! direct_values {
    ($get:ident, $set:ident, $t:ty, $c_get:ident, $c_set:ident, $c3_get:ident, $c3_set:ident) => {
        #[inline]
        pub fn $get(&mut self, vr: &[u32], out: &mut [$t]) -> FmiResult {
            assert_eq!(vr.len(), out.len(), "value references and values differ in length");
            match &self.fmu.api {
                Functions::V2(a) => {
                    check(stringify!($c_get), unsafe { (a.$c_get)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) })
                }
                Functions::V3(a) => check(stringify!($c3_get), unsafe {
                    (a.$c3_get)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }),
            }
        }

        #[inline]
        pub fn $set(&mut self, vr: &[u32], vals: &[$t]) -> FmiResult {
            assert_eq!(vr.len(), vals.len(), "value references and values differ in length");
            match &self.fmu.api {
                Functions::V2(a) => {
                    check(stringify!($c_set), unsafe { (a.$c_set)(self.c, vr.as_ptr(), vr.len(), vals.as_ptr()) })
                }
                Functions::V3(a) => check(stringify!($c3_set), unsafe {
                    (a.$c3_set)(self.c, vr.as_ptr(), vr.len(), vals.as_ptr(), vals.len())
                }),
            }
        }
    };
}

/// Call the FMI 2.0 or 3.0 function of the instance: `v2!(self, a => expr)`.
macro_rules! by_version {
    ($self:ident, $f2:literal, $a2:ident => $e2:expr, $f3:literal, $a3:ident => $e3:expr) => {
        match &$self.fmu.api {
            Functions::V2($a2) => check($f2, unsafe { $e2 }),
            Functions::V3($a3) => check($f3, unsafe { $e3 }),
        }
    };
}

impl Instance {
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    /// The raw FMI 2.0 function pointers (panics for an FMI 3.0 instance).
    pub fn api(&self) -> &Api {
        self.fmu.api()
    }

    /// The raw FMI 3.0 function pointers (panics for an FMI 2.0 instance).
    pub fn api3(&self) -> &raw3::Api {
        self.fmu.api3()
    }

    /// The FMI version of the instance's functions.
    pub fn fmi_version(&self) -> FmiVersion {
        self.fmu.fmi_version()
    }

    /// The raw fmi2Component / fmi3Instance.
    pub fn component(&self) -> fmi2Component {
        self.c
    }

    /// The componentEnvironment given at instantiate.
    pub fn environment(&self) -> fmi2ComponentEnvironment {
        &*self.sink as *const LogSink as *mut c_void
    }

    /// Messages logged so far.
    pub fn log(&self) -> Vec<LogRecord> {
        self.sink.records()
    }

    /// Messages logged so far, clearing the list.
    pub fn take_log(&self) -> Vec<LogRecord> {
        self.sink.take()
    }

    /// Whether some message contains `text`.
    pub fn log_contains(&self, text: &str) -> bool {
        self.sink.records.lock().unwrap_or_else(|e| e.into_inner()).iter().any(|r| r.message.contains(text))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).expect("category without NUL")).collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let p = if ptrs.is_empty() { std::ptr::null() } else { ptrs.as_ptr() };
        by_version!(self, "fmi2SetDebugLogging", a => (a.fmi2SetDebugLogging)(self.c, c_int::from(on), ptrs.len(), p),
            "fmi3SetDebugLogging", a => (a.fmi3SetDebugLogging)(self.c, on, ptrs.len(), p))
    }

    /// fmi2SetupExperiment; FMI 3.0 has none: the times are kept for
    /// fmi3EnterInitializationMode.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> FmiResult {
        match &self.fmu.api {
            Functions::V2(a) => check("fmi2SetupExperiment", unsafe {
                (a.fmi2SetupExperiment)(self.c, 0, 0.0, start, c_int::from(stop.is_some()), stop.unwrap_or(0.0))
            }),
            Functions::V3(_) => {
                self.experiment = (start, stop);
                Ok(())
            }
        }
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        let (start, stop) = self.experiment;
        by_version!(
            self,
            "fmi2EnterInitializationMode", a => (a.fmi2EnterInitializationMode)(self.c),
            "fmi3EnterInitializationMode", a => (a.fmi3EnterInitializationMode)(
                self.c, false, 0.0, start, stop.is_some(), stop.unwrap_or(0.0))
        )
    }

    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        by_version!(self, "fmi2ExitInitializationMode", a => (a.fmi2ExitInitializationMode)(self.c),
            "fmi3ExitInitializationMode", a => (a.fmi3ExitInitializationMode)(self.c))
    }

    /// SetupExperiment, EnterInitializationMode, ExitInitializationMode.
    pub fn initialize(&mut self, start: f64, stop: Option<f64>) -> FmiResult {
        self.setup_experiment(start, stop)?;
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()
    }

    pub fn terminate(&mut self) -> FmiResult {
        by_version!(
            self,
            "fmi2Terminate", a => (a.fmi2Terminate)(self.c),
            "fmi3Terminate", a => (a.fmi3Terminate)(self.c)
        )
    }

    pub fn reset(&mut self) -> FmiResult {
        by_version!(self, "fmi2Reset", a => (a.fmi2Reset)(self.c), "fmi3Reset", a => (a.fmi3Reset)(self.c))
    }

    /// One communication step (FMI 3.0: noSetFMUStatePriorToCurrentPoint
    /// false, the lastSuccessfulTime kept for [`Instance::last_successful_time`];
    /// an early return is an error, as this host never allows one).
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
        match &self.fmu.api {
            Functions::V2(a) => check("fmi2DoStep", unsafe { (a.fmi2DoStep)(self.c, t, h, 1) }),
            Functions::V3(a) => {
                let (mut event, mut terminate, mut early) = (false, false, false);
                let s = unsafe {
                    (a.fmi3DoStep)(self.c, t, h, false, &mut event, &mut terminate, &mut early, &mut self.last_time)
                };
                check("fmi3DoStep", s)?;
                if early {
                    return Err(FmiError { function: "fmi3DoStep", status: Status::Discard });
                }
                Ok(())
            }
        }
    }

    direct_values!(get_real, set_real, f64, fmi2GetReal, fmi2SetReal, fmi3GetFloat64, fmi3SetFloat64);
    /// Integer values: fmi2GetInteger; FMI 3.0: fmi3GetInt32, and for the
    /// Enumeration variables of the modelDescription fmi3GetInt64 (a batch
    /// mixing both kinds is split into runs of one kind, through a stack
    /// buffer: no allocation).
    pub fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> FmiResult {
        if !self.has_enumeration(vr) {
            return self.get_int32(vr, out);
        }
        assert_eq!(vr.len(), out.len(), "value references and values differ in length");
        let mut buf = [0i64; BOOL_CHUNK];
        let mut i = 0;
        while i < vr.len() {
            let kind = self.is_enumeration(vr[i]);
            let n = vr[i..].iter().take(BOOL_CHUNK).take_while(|&&r| self.is_enumeration(r) == kind).count();
            let (vrs, outs) = (&vr[i..i + n], &mut out[i..i + n]);
            if kind {
                self.get_int64(vrs, &mut buf[..n])?;
                for (o, &x) in outs.iter_mut().zip(&buf) {
                    *o = i32::try_from(x).map_err(|_| FmiError { function: "fmi3GetInt64", status: Status::Error })?;
                }
            } else {
                self.get_int32(vrs, outs)?;
            }
            i += n;
        }
        Ok(())
    }

    /// Integer values: fmi2SetInteger; FMI 3.0 as [`Instance::get_integer`].
    pub fn set_integer(&mut self, vr: &[u32], vals: &[i32]) -> FmiResult {
        if !self.has_enumeration(vr) {
            return self.set_int32(vr, vals);
        }
        assert_eq!(vr.len(), vals.len(), "value references and values differ in length");
        let mut buf = [0i64; BOOL_CHUNK];
        let mut i = 0;
        while i < vr.len() {
            let kind = self.is_enumeration(vr[i]);
            let n = vr[i..].iter().take(BOOL_CHUNK).take_while(|&&r| self.is_enumeration(r) == kind).count();
            if kind {
                for (b, &x) in buf.iter_mut().zip(&vals[i..i + n]) {
                    *b = i64::from(x);
                }
                self.set_int64(&vr[i..i + n], &buf[..n])?;
            } else {
                self.set_int32(&vr[i..i + n], &vals[i..i + n])?;
            }
            i += n;
        }
        Ok(())
    }

    #[inline]
    fn is_enumeration(&self, vr: u32) -> bool {
        self.fmu.enumerations.binary_search(&vr).is_ok()
    }

    #[inline]
    fn has_enumeration(&self, vr: &[u32]) -> bool {
        !self.fmu.enumerations.is_empty() && vr.iter().any(|&r| self.is_enumeration(r))
    }

    // fmi2GetInteger / fmi3GetInt32 as they are
    direct_values!(get_int32, set_int32, i32, fmi2GetInteger, fmi2SetInteger, fmi3GetInt32, fmi3SetInt32);

    /// Int64 values (FMI 3.0 only: Int64 and Enumeration variables).
    pub fn get_int64(&mut self, vr: &[u32], out: &mut [i64]) -> FmiResult {
        assert_eq!(vr.len(), out.len(), "value references and values differ in length");
        check("fmi3GetInt64", unsafe {
            (self.fmu.api3().fmi3GetInt64)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
        })
    }

    /// Int64 values (FMI 3.0 only: Int64 and Enumeration variables).
    pub fn set_int64(&mut self, vr: &[u32], vals: &[i64]) -> FmiResult {
        assert_eq!(vr.len(), vals.len(), "value references and values differ in length");
        check("fmi3SetInt64", unsafe {
            (self.fmu.api3().fmi3SetInt64)(self.c, vr.as_ptr(), vr.len(), vals.as_ptr(), vals.len())
        })
    }

    /// Booleans as any type convertible from and to `bool`, through a
    /// stack buffer of the version's C type (no allocation).
    fn get_booleans<T: Copy>(&mut self, vr: &[u32], out: &mut [T], from: impl Fn(bool) -> T) -> FmiResult {
        assert_eq!(vr.len(), out.len(), "value references and values differ in length");
        match &self.fmu.api {
            Functions::V2(a) => {
                let mut buf = [0 as fmi2Boolean; BOOL_CHUNK];
                for (vrs, outs) in vr.chunks(BOOL_CHUNK).zip(out.chunks_mut(BOOL_CHUNK)) {
                    check("fmi2GetBoolean", unsafe {
                        (a.fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), buf.as_mut_ptr())
                    })?;
                    for (o, &b) in outs.iter_mut().zip(&buf) {
                        *o = from(b != 0);
                    }
                }
            }
            Functions::V3(a) => {
                let mut buf = [false; BOOL_CHUNK];
                for (vrs, outs) in vr.chunks(BOOL_CHUNK).zip(out.chunks_mut(BOOL_CHUNK)) {
                    check("fmi3GetBoolean", unsafe {
                        (a.fmi3GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), buf.as_mut_ptr(), vrs.len())
                    })?;
                    for (o, &b) in outs.iter_mut().zip(&buf) {
                        *o = from(b);
                    }
                }
            }
        }
        Ok(())
    }

    fn set_booleans<T: Copy>(&mut self, vr: &[u32], vals: &[T], to: impl Fn(T) -> bool) -> FmiResult {
        assert_eq!(vr.len(), vals.len(), "value references and values differ in length");
        match &self.fmu.api {
            Functions::V2(a) => {
                let mut buf = [0 as fmi2Boolean; BOOL_CHUNK];
                for (vrs, ins) in vr.chunks(BOOL_CHUNK).zip(vals.chunks(BOOL_CHUNK)) {
                    for (b, &v) in buf.iter_mut().zip(ins) {
                        *b = c_int::from(to(v));
                    }
                    check("fmi2SetBoolean", unsafe {
                        (a.fmi2SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), buf.as_ptr())
                    })?;
                }
            }
            Functions::V3(a) => {
                let mut buf = [false; BOOL_CHUNK];
                for (vrs, ins) in vr.chunks(BOOL_CHUNK).zip(vals.chunks(BOOL_CHUNK)) {
                    for (b, &v) in buf.iter_mut().zip(ins) {
                        *b = to(v);
                    }
                    check("fmi3SetBoolean", unsafe {
                        (a.fmi3SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), buf.as_ptr(), vrs.len())
                    })?;
                }
            }
        }
        Ok(())
    }

    /// Booleans, converted through a stack buffer (no allocation).
    pub fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> FmiResult {
        self.get_booleans(vr, out, |b| b)
    }

    pub fn set_boolean(&mut self, vr: &[u32], vals: &[bool]) -> FmiResult {
        self.set_booleans(vr, vals, |b| b)
    }

    /// Booleans as fmi2Boolean (C int) values: passed as they are to FMI
    /// 2.0 (any int, as a test of the FMU's reading may need), converted
    /// from and to `bool` for FMI 3.0 (non-zero is true).
    pub fn get_boolean_raw(&mut self, vr: &[u32], out: &mut [fmi2Boolean]) -> FmiResult {
        if let Functions::V2(a) = &self.fmu.api {
            assert_eq!(vr.len(), out.len(), "value references and values differ in length");
            return check("fmi2GetBoolean", unsafe {
                (a.fmi2GetBoolean)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
            });
        }
        self.get_booleans(vr, out, c_int::from)
    }

    pub fn set_boolean_raw(&mut self, vr: &[u32], vals: &[fmi2Boolean]) -> FmiResult {
        if let Functions::V2(a) = &self.fmu.api {
            assert_eq!(vr.len(), vals.len(), "value references and values differ in length");
            return check("fmi2SetBoolean", unsafe {
                (a.fmi2SetBoolean)(self.c, vr.as_ptr(), vr.len(), vals.as_ptr())
            });
        }
        self.set_booleans(vr, vals, |b| b != 0)
    }

    pub fn real(&mut self, vr: u32) -> FmiResult<f64> {
        let mut v = [0.0];
        self.get_real(&[vr], &mut v)?;
        Ok(v[0])
    }

    pub fn integer(&mut self, vr: u32) -> FmiResult<i32> {
        let mut v = [0];
        self.get_integer(&[vr], &mut v)?;
        Ok(v[0])
    }

    pub fn boolean(&mut self, vr: u32) -> FmiResult<bool> {
        let mut v = [false];
        self.get_boolean(&[vr], &mut v)?;
        Ok(v[0])
    }

    pub fn get_fmu_state(&mut self) -> FmiResult<FmuState> {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        by_version!(
            self,
            "fmi2GetFMUstate", a => (a.fmi2GetFMUstate)(self.c, &mut s),
            "fmi3GetFMUState", a => (a.fmi3GetFMUState)(self.c, &mut s)
        )?;
        Ok(FmuState(s))
    }

    /// Overwrite a state obtained earlier with the current state.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> FmiResult {
        by_version!(self, "fmi2GetFMUstate", a => (a.fmi2GetFMUstate)(self.c, &mut state.0),
            "fmi3GetFMUState", a => (a.fmi3GetFMUState)(self.c, &mut state.0))
    }

    pub fn set_fmu_state(&mut self, state: &FmuState) -> FmiResult {
        by_version!(
            self,
            "fmi2SetFMUstate", a => (a.fmi2SetFMUstate)(self.c, state.0),
            "fmi3SetFMUState", a => (a.fmi3SetFMUState)(self.c, state.0)
        )
    }

    pub fn free_fmu_state(&mut self, mut state: FmuState) -> FmiResult {
        by_version!(self, "fmi2FreeFMUstate", a => (a.fmi2FreeFMUstate)(self.c, &mut state.0),
            "fmi3FreeFMUState", a => (a.fmi3FreeFMUState)(self.c, &mut state.0))
    }

    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> FmiResult<Vec<u8>> {
        let mut size = 0usize;
        by_version!(self, "fmi2SerializedFMUstateSize", a => (a.fmi2SerializedFMUstateSize)(self.c, state.0, &mut size),
            "fmi3SerializedFMUStateSize", a => (a.fmi3SerializedFMUStateSize)(self.c, state.0, &mut size))?;
        let mut buf = vec![0u8; size];
        by_version!(
            self,
            "fmi2SerializeFMUstate", a => (a.fmi2SerializeFMUstate)(self.c, state.0, buf.as_mut_ptr().cast(), size),
            "fmi3SerializeFMUState", a => (a.fmi3SerializeFMUState)(self.c, state.0, buf.as_mut_ptr(), size)
        )?;
        Ok(buf)
    }

    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> FmiResult<FmuState> {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        by_version!(
            self,
            "fmi2DeSerializeFMUstate", a => (a.fmi2DeSerializeFMUstate)(
                self.c, bytes.as_ptr().cast(), bytes.len(), &mut s),
            "fmi3DeserializeFMUState", a => (a.fmi3DeserializeFMUState)(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        )?;
        Ok(FmuState(s))
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime); FMI 3.0 (no status
    /// functions): the lastSuccessfulTime of this instance's last
    /// fmi3DoStep (0 before any; a restored FMU state does not change it).
    pub fn last_successful_time(&mut self) -> FmiResult<f64> {
        match &self.fmu.api {
            Functions::V2(a) => {
                let mut t = 0.0;
                check("fmi2GetRealStatus", unsafe {
                    (a.fmi2GetRealStatus)(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t)
                })?;
                Ok(t)
            }
            Functions::V3(_) => Ok(self.last_time),
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        match &self.fmu.api {
            Functions::V2(a) => unsafe { (a.fmi2FreeInstance)(self.c) },
            Functions::V3(a) => unsafe { (a.fmi3FreeInstance)(self.c) },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unpacked_folders_of_ended_processes_are_removed() {
        assert_eq!(unpacked_owner("dht-fmu-DhtPlant-4242-0-123"), Some(4242));
        assert_eq!(unpacked_owner("dht-fmu-My-Model-17-3-9"), Some(17));
        assert_eq!(unpacked_owner("dht-fmu-x"), None);
        assert_eq!(unpacked_owner("other-DhtPlant-4242-0-123"), None);
        let dir = std::env::temp_dir().join(format!("host-sweep-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // a pid above the kernel's limit (2^22) belongs to no process
        let gone = dir.join("dht-fmu-DhtPlant-4999999-0-1");
        let mine = dir.join(format!("dht-fmu-DhtPlant-{}-0-1", std::process::id()));
        let live = dir.join("dht-fmu-DhtPlant-1-0-1");
        let foreign = dir.join("unrelated-4999999-0-1");
        for d in [&gone, &mine, &live, &foreign] {
            std::fs::create_dir_all(d.join("binaries")).unwrap();
        }
        remove_stale_unpacked(&dir);
        let exists = |d: &Path| d.exists();
        if cfg!(target_os = "linux") {
            assert!(!exists(&gone), "the folder of an ended process stays");
        }
        assert!(exists(&mine) && exists(&live) && exists(&foreign));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn reads_attributes_of_the_first_matching_tag() {
        let xml = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="X" guid="{abc}">
  <CoSimulation modelIdentifier="DhtPlant" canGetAndSetFMUstate="true"/>"#;
        assert_eq!(xml_attr(xml, "fmiModelDescription", "guid").as_deref(), Some("{abc}"));
        assert_eq!(xml_attr(xml, "CoSimulation", "modelIdentifier").as_deref(), Some("DhtPlant"));
        assert_eq!(xml_attr(xml, "CoSimulation", "guid"), None);
    }

    #[test]
    fn status_maps_every_value() {
        assert_eq!(Status::from_raw(0), Status::Ok);
        assert_eq!(Status::from_raw(3), Status::Error);
        assert_eq!(Status::from_raw(4), Status::Fatal);
        assert_eq!(Status::from_raw(9), Status::Invalid(9));
        assert!(check("f", 1).is_ok());
        assert_eq!(check("f", 2).unwrap_err().status, Status::Discard);
    }
}
