//! `dht-host`: a small FMI 2.0 Co-Simulation importer over `libloading`.
//!
//! Its C declarations ([`raw`]) are its own, written from the FMI 2.0
//! standard headers, not taken from the exporter (`dht-fmi`): the tests
//! that load the project's FMUs through this host check the exporter's C
//! types against an independent reading of the standard.
//!
//! [`Fmu::load`] opens a `.fmu` (unzipped into a temporary directory) or a
//! shared library directly and resolves the 34 `fmi2*` functions;
//! [`Instance`] is a thin, allocation-free wrapper for the usual calls, and
//! [`Instance::api`] / [`Instance::component`] give the raw function
//! pointers for tests that must pass invalid arguments.
//!
//! The logger given to every instance records its messages into a
//! thread-safe list owned by that instance (reached through the
//! `componentEnvironment` pointer), together with the environment pointer
//! it was called with, so tests can check both.
//!
//! Limitation: Rust cannot define a C variadic function, so the logger
//! reads only the `message` argument and treats it as printf format without
//! arguments ("%%" becomes "%"). The project's FMUs always log that way.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

pub mod connect;
pub mod model_description;
pub mod workspace;
pub use connect::{connect_by_name, Input};
pub use model_description::{BaseType, ScalarVariable};
pub use workspace::{packaged_fmu, workspace_cdylib};

/// The C types and the table of function pointers of fmi2Functions.h,
/// declared here independently of dht-fmi on purpose (the importer must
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
        pub fmi2Instantiate: unsafe extern "C" fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const CallbackFunctions, fmi2Boolean, fmi2Boolean) -> C,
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
        pub fmi2GetDirectionalDerivative: unsafe extern "C" fn(C, Vr, usize, Vr, usize, *const fmi2Real, *mut fmi2Real) -> St,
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

/// A temporary directory removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(stem: &str) -> std::io::Result<TempDir> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
        let dir = std::env::temp_dir().join(format!("dht-fmu-{stem}-{}-{}-{nanos}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
        std::fs::create_dir_all(&dir)?;
        Ok(TempDir(dir))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The value of attribute `name` in the first `<element ...>` tag of `xml`.
pub fn xml_attr(xml: &str, element: &str, name: &str) -> Option<String> {
    let start = xml.find(&format!("<{element}"))?;
    let tag = &xml[start..start + xml[start..].find('>')?];
    let pat = format!(" {name}=\"");
    let i = tag.find(&pat).or_else(|| tag.find(&format!("\n{name}=\"")).or_else(|| tag.find(&format!("\t{name}=\""))))?;
    let rest = &tag[i + pat.len()..];
    Some(rest[..rest.find('"')?].to_string())
}

/// A loaded FMU binary.
pub struct Fmu {
    api: Api,
    // Field order matters: the library is unloaded before its directory is
    // removed.
    _lib: libloading::Library,
    _dir: Option<TempDir>,
    model_identifier: String,
    guid: Option<String>,
    resource_uri: Option<CString>,
    binary: PathBuf,
    variables: Vec<ScalarVariable>,
    model_structure: model_description::ModelStructure,
}

impl Fmu {
    /// Load a `.fmu` archive (unzipped into a temporary directory, binary
    /// `binaries/linux64/<modelIdentifier>.so`) or a shared library. For a
    /// bare library the GUID is unknown and must be given to
    /// [`Fmu::instantiate_with`].
    pub fn load(path: impl AsRef<Path>) -> Result<Arc<Fmu>, LoadError> {
        let path = path.as_ref();
        if path.extension().is_some_and(|e| e == "fmu") {
            Self::load_archive(path)
        } else {
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
            let id = stem.strip_prefix("lib").unwrap_or(stem).to_string();
            Self::open(path.to_path_buf(), None, id, None, None)
        }
    }

    fn load_archive(path: &Path) -> Result<Arc<Fmu>, LoadError> {
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        let dir = TempDir::new(stem)?;
        let file = std::fs::File::open(path)?;
        let mut zip = zip::ZipArchive::new(file).map_err(LoadError::Zip)?;
        zip.extract(&dir.0).map_err(LoadError::Zip)?;
        let xml = std::fs::read_to_string(dir.0.join("modelDescription.xml"))?;
        let id = xml_attr(&xml, "CoSimulation", "modelIdentifier")
            .ok_or_else(|| LoadError::ModelDescription("no CoSimulation element with a modelIdentifier".into()))?;
        let guid = xml_attr(&xml, "fmiModelDescription", "guid").ok_or_else(|| LoadError::ModelDescription("no guid attribute".into()))?;
        let variables = model_description::scalar_variables(&xml).map_err(LoadError::ModelDescription)?;
        let model_structure = model_description::model_structure(&xml).map_err(LoadError::ModelDescription)?;
        let so = dir.0.join("binaries").join("linux64").join(format!("{id}.so"));
        let res = dir.0.join("resources");
        let uri = CString::new(format!("file://{}/", res.display())).ok();
        let mut fmu = Self::open(so, Some(guid), id, uri, Some(dir))?;
        let f = Arc::get_mut(&mut fmu).expect("fresh Arc");
        f.variables = variables;
        f.model_structure = model_structure;
        Ok(fmu)
    }

    fn open(so: PathBuf, guid: Option<String>, model_identifier: String, resource_uri: Option<CString>, dir: Option<TempDir>) -> Result<Arc<Fmu>, LoadError> {
        // SAFETY: loading an FMU binary runs its initialisers; FMUs are
        // trusted code here. The symbols are checked against the standard
        // names, their signatures are the standard's.
        let lib = unsafe { libloading::Library::new(&so) }.map_err(LoadError::Library)?;
        let api = unsafe { Api::load(&lib) }.map_err(LoadError::Library)?;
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
        }))
    }

    pub fn api(&self) -> &Api {
        &self.api
    }

    pub fn model_identifier(&self) -> &str {
        &self.model_identifier
    }

    /// The GUID from modelDescription.xml (`None` for a bare library).
    pub fn guid(&self) -> Option<&str> {
        self.guid.as_deref()
    }

    /// The ScalarVariables of the modelDescription (empty for a bare library).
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

    pub fn types_platform(&self) -> String {
        unsafe { CStr::from_ptr((self.api.fmi2GetTypesPlatform)()) }.to_string_lossy().into_owned()
    }

    pub fn version(&self) -> String {
        unsafe { CStr::from_ptr((self.api.fmi2GetVersion)()) }.to_string_lossy().into_owned()
    }

    /// Instantiate for Co-Simulation with the GUID of the modelDescription,
    /// debug logging off.
    pub fn instantiate(self: &Arc<Self>, name: &str) -> Result<Instance, LoadError> {
        let guid = self.guid.clone().ok_or_else(|| LoadError::Instantiate("GUID unknown for a bare library".into()))?;
        self.instantiate_with(name, &guid, false)
    }

    /// Instantiate for Co-Simulation with an explicit GUID.
    pub fn instantiate_with(self: &Arc<Self>, name: &str, guid: &str, logging_on: bool) -> Result<Instance, LoadError> {
        let sink = Box::new(LogSink::new());
        let callbacks = Box::new(sink.callbacks());
        let guid_c = CString::new(guid).map_err(|e| LoadError::Instantiate(e.to_string()))?;
        // The FMU must copy the name: the buffer is scribbled over and freed
        // right after the call.
        let mut name_buf = CString::new(name).map_err(|e| LoadError::Instantiate(e.to_string()))?.into_bytes_with_nul();
        let res = self.resource_uri.as_ref().map_or(std::ptr::null(), |u| u.as_ptr());
        let c =
            unsafe { (self.api.fmi2Instantiate)(name_buf.as_ptr().cast(), FMI2_CO_SIMULATION, guid_c.as_ptr(), res, &*callbacks, 0, c_int::from(logging_on)) };
        let n = name_buf.len();
        name_buf[..n - 1].fill(b'#');
        drop(name_buf);
        if c.is_null() {
            let msgs: Vec<String> = sink.records().into_iter().map(|r| r.message).collect();
            return Err(LoadError::Instantiate(msgs.join("; ")));
        }
        Ok(Instance { fmu: Arc::clone(self), c, sink, _callbacks: callbacks })
    }
}

/// One message received by the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// The componentEnvironment pointer the FMU passed.
    pub env: usize,
    pub instance_name: String,
    pub status: Status,
    pub category: String,
    pub message: String,
}

const SINK_MAGIC: u64 = 0x4c4f_4753_494e_4b31;

/// The per-instance message list behind componentEnvironment.
pub struct LogSink {
    magic: u64,
    records: Mutex<Vec<LogRecord>>,
}

impl LogSink {
    pub fn new() -> LogSink {
        LogSink { magic: SINK_MAGIC, records: Mutex::new(Vec::new()) }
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

unsafe extern "C" fn log_callback(env: fmi2ComponentEnvironment, instance_name: fmi2String, status: fmi2Status, category: fmi2String, message: fmi2String) {
    let r = LogRecord {
        env: env as usize,
        instance_name: lossy(instance_name),
        status: Status::from_raw(status),
        category: lossy(category),
        message: lossy(message).replace("%%", "%"),
    };
    if std::env::var_os("DHT_FMU_LOG").is_some() {
        eprintln!("[{}] {:?} {}: {}", r.instance_name, r.status, r.category, r.message);
    }
    let sink = env as *const LogSink;
    if !sink.is_null() && (*sink).magic == SINK_MAGIC {
        (*sink).push(r);
    } else {
        STRAY.lock().unwrap_or_else(|e| e.into_inner()).push(r);
    }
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
}

// SAFETY: an FMI instance may be used from any thread as long as calls are
// not concurrent; `&mut self` on every call guarantees that.
unsafe impl Send for Instance {}

const BOOL_CHUNK: usize = 64;

/// `get_*` and `set_*` of an FMI type whose values cross the C ABI as
/// they are (fmi2Real, fmi2Integer, fmi2Boolean): the slices' lengths
/// checked, the status turned into an [`FmiResult`] named after the C
/// function.
macro_rules! direct_values {
    ($get:ident, $set:ident, $t:ty, $c_get:ident, $c_set:ident) => {
        #[inline]
        pub fn $get(&mut self, vr: &[u32], out: &mut [$t]) -> FmiResult {
            assert_eq!(vr.len(), out.len(), "value references and values differ in length");
            check(stringify!($c_get), unsafe { (self.fmu.api.$c_get)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) })
        }

        #[inline]
        pub fn $set(&mut self, vr: &[u32], vals: &[$t]) -> FmiResult {
            assert_eq!(vr.len(), vals.len(), "value references and values differ in length");
            check(stringify!($c_set), unsafe { (self.fmu.api.$c_set)(self.c, vr.as_ptr(), vr.len(), vals.as_ptr()) })
        }
    };
}

impl Instance {
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    /// The raw function pointers.
    pub fn api(&self) -> &Api {
        &self.fmu.api
    }

    /// The raw fmi2Component.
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
        check("fmi2SetDebugLogging", unsafe { (self.fmu.api.fmi2SetDebugLogging)(self.c, c_int::from(on), ptrs.len(), p) })
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> FmiResult {
        check("fmi2SetupExperiment", unsafe { (self.fmu.api.fmi2SetupExperiment)(self.c, 0, 0.0, start, c_int::from(stop.is_some()), stop.unwrap_or(0.0)) })
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        check("fmi2EnterInitializationMode", unsafe { (self.fmu.api.fmi2EnterInitializationMode)(self.c) })
    }

    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        check("fmi2ExitInitializationMode", unsafe { (self.fmu.api.fmi2ExitInitializationMode)(self.c) })
    }

    /// SetupExperiment, EnterInitializationMode, ExitInitializationMode.
    pub fn initialize(&mut self, start: f64, stop: Option<f64>) -> FmiResult {
        self.setup_experiment(start, stop)?;
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()
    }

    pub fn terminate(&mut self) -> FmiResult {
        check("fmi2Terminate", unsafe { (self.fmu.api.fmi2Terminate)(self.c) })
    }

    pub fn reset(&mut self) -> FmiResult {
        check("fmi2Reset", unsafe { (self.fmu.api.fmi2Reset)(self.c) })
    }

    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
        check("fmi2DoStep", unsafe { (self.fmu.api.fmi2DoStep)(self.c, t, h, 1) })
    }

    direct_values!(get_real, set_real, f64, fmi2GetReal, fmi2SetReal);
    direct_values!(get_integer, set_integer, i32, fmi2GetInteger, fmi2SetInteger);

    /// Booleans, converted through a stack buffer (no allocation).
    pub fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> FmiResult {
        assert_eq!(vr.len(), out.len(), "value references and values differ in length");
        let mut buf = [0 as fmi2Boolean; BOOL_CHUNK];
        for (vrs, outs) in vr.chunks(BOOL_CHUNK).zip(out.chunks_mut(BOOL_CHUNK)) {
            check("fmi2GetBoolean", unsafe { (self.fmu.api.fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), buf.as_mut_ptr()) })?;
            for (o, &b) in outs.iter_mut().zip(&buf) {
                *o = b != 0;
            }
        }
        Ok(())
    }

    pub fn set_boolean(&mut self, vr: &[u32], vals: &[bool]) -> FmiResult {
        assert_eq!(vr.len(), vals.len(), "value references and values differ in length");
        let mut buf = [0 as fmi2Boolean; BOOL_CHUNK];
        for (vrs, ins) in vr.chunks(BOOL_CHUNK).zip(vals.chunks(BOOL_CHUNK)) {
            for (b, &v) in buf.iter_mut().zip(ins) {
                *b = c_int::from(v);
            }
            check("fmi2SetBoolean", unsafe { (self.fmu.api.fmi2SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), buf.as_ptr()) })?;
        }
        Ok(())
    }

    // Booleans as fmi2Boolean (C int) values, without conversion.
    direct_values!(get_boolean_raw, set_boolean_raw, fmi2Boolean, fmi2GetBoolean, fmi2SetBoolean);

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
        check("fmi2GetFMUstate", unsafe { (self.fmu.api.fmi2GetFMUstate)(self.c, &mut s) })?;
        Ok(FmuState(s))
    }

    /// Overwrite a state obtained earlier with the current state.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> FmiResult {
        check("fmi2GetFMUstate", unsafe { (self.fmu.api.fmi2GetFMUstate)(self.c, &mut state.0) })
    }

    pub fn set_fmu_state(&mut self, state: &FmuState) -> FmiResult {
        check("fmi2SetFMUstate", unsafe { (self.fmu.api.fmi2SetFMUstate)(self.c, state.0) })
    }

    pub fn free_fmu_state(&mut self, mut state: FmuState) -> FmiResult {
        check("fmi2FreeFMUstate", unsafe { (self.fmu.api.fmi2FreeFMUstate)(self.c, &mut state.0) })
    }

    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> FmiResult<Vec<u8>> {
        let mut size = 0usize;
        check("fmi2SerializedFMUstateSize", unsafe { (self.fmu.api.fmi2SerializedFMUstateSize)(self.c, state.0, &mut size) })?;
        let mut buf = vec![0u8; size];
        check("fmi2SerializeFMUstate", unsafe { (self.fmu.api.fmi2SerializeFMUstate)(self.c, state.0, buf.as_mut_ptr().cast(), size) })?;
        Ok(buf)
    }

    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> FmiResult<FmuState> {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        check("fmi2DeSerializeFMUstate", unsafe { (self.fmu.api.fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s) })?;
        Ok(FmuState(s))
    }

    pub fn last_successful_time(&mut self) -> FmiResult<f64> {
        let mut t = 0.0;
        check("fmi2GetRealStatus", unsafe { (self.fmu.api.fmi2GetRealStatus)(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) })?;
        Ok(t)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        unsafe { (self.fmu.api.fmi2FreeInstance)(self.c) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
