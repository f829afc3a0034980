//! Long random sequences of FMI 2.0 calls against each FMU through the C
//! ABI (DhtPassthrough, DhtPlant, DhtCoordinatedController,
//! DhtBaselineController, DhtDriveCycle), legal and illegal, with random arguments: every
//! fmi2 function, null component / array / value / state pointers, NaN,
//! +-inf and huge values, unknown and mistyped value references, zero,
//! negative and NaN steps, steps that are not multiples of the controllers'
//! sample period (accepted), wrong communication points, FMU
//! state get/set/free/serialize/deserialize of valid and garbage blobs,
//! reset, terminate, free and re-instantiate.
//!
//! Every call is checked against a shadow model kept here: the state of the
//! FMI state machine (fmi-layer/src/state.rs and the layer's README: a
//! refused call returns fmi2Error with a log line "<fmi2X>: ..." and
//! changes nothing; a model failure moves to Error; a panic to Fatal), the
//! time, start and stop time, the FMU states alive and, per model, what
//! makes a step fail (the pass-through FMU's debug parameters; the
//! controllers accept any step size). The expected status of each call is
//! derived from the shadow state and the arguments; refused calls must log
//! a message naming the function with the reason. The process must not
//! crash or abort.
//!
//! The same campaign runs through the FMI 3.0 interface of each FMU
//! (`fmi3_random_calls_*`): every call goes through [`Fns`], which calls
//! the fmi3 function of the same meaning (fmi3GetFloat64 for fmi2GetReal,
//! fmi3GetInt32 or, at random, fmi3GetInt64 for fmi2GetInteger, C `bool`
//! for fmi2Boolean, fmi3DoStep with its output flags, fmi3EnterInitializationMode
//! with the shadow's start time...), and the shadow expects the messages to
//! name the fmi3 function. FMI 3.0 has no fmi2SetupExperiment, status
//! queries, input or output derivatives, fmi2CancelStep or fmi2Instantiate:
//! those draws become the nominal next call there (tests/fmi3_abi.rs covers
//! the FMI 3.0 instantiation refusals and null pointers); the time after a
//! step is checked against fmi3DoStep's lastSuccessfulTime; an Int32 read of
//! an Enumeration (or an Int64 read of an Int32) must be refused; the
//! independent variable `time` is read with fmi3GetFloat64 only and never
//! set. Its seed is drawn from the FMU's name and "fmi3" (a stream of its
//! own).
//!
//! A finding of a long campaign (`DHT_RANDOM_CALLS=300000
//! DHT_RANDOM_SEED=12345`, random_calls_coordinated_controller): a finite
//! extreme target speed (v_target = -1.8e308) overflowed the controllers'
//! driver model into NaN and panicked inside the step (fmi2Fatal); v_target
//! is now declared 0 .. 250 km/h and refused outside it
//! (tests/controller_inputs.rs), and that campaign passes.
//!
//! CI runs 10,000 calls per FMU with a fixed seed. A long campaign:
//!
//! ```text
//! DHT_RANDOM_CALLS=10000000 DHT_RANDOM_SEED=12345 \
//!     cargo test --release -p tests --test random_calls -- --nocapture
//! ```
//!
//! `DHT_RANDOM_CALLS` is the number of calls per FMU, `DHT_RANDOM_SEED` the
//! seed (the failure message names seed and call index; the same seed
//! replays the same sequence). `DHT_RANDOM_TRACE=1` prints every call.
//!
//! Two parameters are drawn from a set of their own: the plant's `h_int`
//! (allowed 1e-5 ..= 1e-3 s) and the controllers' `Ts` (1e-3 ..= 0.1 s),
//! including tiny positive values that the bounds must refuse, since a
//! model runs `h / h_int` (or `h / Ts`) substeps per communication step.
//! Legal step sizes are at most 2 s so that a run stays bounded in time;
//! huge steps are sent only when a stop time makes them illegal.

mod common;

use common::*;
use host::raw::{self, CallbackFunctions};
use host::{raw3, FmiVersion, Instance, LogRecord, LogSink, Status};
use std::ffi::{c_char, c_int, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Arc;

const OK: i32 = 0;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;
const FATAL: i32 = 4;

/// The state machine of fmi-layer/src/state.rs, declared again here on
/// purpose: the shadow model is an independent oracle of the exporter's
/// call-sequence rules, not a copy of its code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    Fatal,
}

impl St {
    fn name(self) -> &'static str {
        match self {
            St::Instantiated => "Instantiated",
            St::InitializationMode => "InitializationMode",
            St::StepComplete => "StepComplete",
            St::Terminated => "Terminated",
            St::Error => "Error",
            St::Fatal => "Fatal",
        }
    }
}

use St::*;

/// States in which each function is accepted (fmi-layer/src/state.rs,
/// which follows the standard's table with the documented deviations).
fn allowed(f: &str, s: St) -> bool {
    let not_fatal = s != Fatal;
    match f {
        "fmi2SetDebugLogging"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => not_fatal,
        "fmi2FreeInstance" | "fmi2FreeFMUstate" => true,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => s == Instantiated,
        "fmi2ExitInitializationMode" => s == InitializationMode,
        "fmi2Terminate" | "fmi2DoStep" => s == StepComplete,
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => {
            matches!(s, InitializationMode | StepComplete | Terminated | Error)
        }
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => {
            matches!(s, Instantiated | InitializationMode | StepComplete)
        }
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => {
            matches!(s, StepComplete | Terminated)
        }
        _ => panic!("no mask for {f}"),
    }
}

/// Same communication point (the layer's rule).
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// What the test knows about one instance (or one FMU state).
#[derive(Debug, Clone)]
struct Shadow {
    st: St,
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// Controllers: the sample period.
    ts: f64,
    /// Pass-through: steps taken and the debug parameters.
    n_steps: i32,
    panic_at: i32,
    fail_at: i32,
    /// A parameter was set to something else than its start value since
    /// instantiate/reset: initialization may fail (model validation).
    params_changed: bool,
}

impl Shadow {
    fn fresh(ts: f64) -> Shadow {
        Shadow {
            st: Instantiated,
            time: 0.0,
            start: 0.0,
            stop: None,
            ts,
            n_steps: 0,
            panic_at: 0,
            fail_at: 0,
            params_changed: false,
        }
    }
}

/// Expected outcome of one call.
#[derive(Debug, Clone)]
enum Exp {
    Ok,
    Discard,
    /// Refused: fmi2Error, a logStatusError message "<f>: ...<text>...",
    /// no state change.
    Refused(String),
    /// The model fails: fmi2Error with a message, the instance goes to Error.
    ModelError(String),
    /// Either fmi2OK or a model failure (initialization with changed
    /// parameters).
    OkOrModelError,
    /// Either fmi2OK or refused with a logStatusError message "<f>:
    /// ...<text>..." and no state change (tunable parameters set in step
    /// mode within their bounds: the model's cross-checks may refuse them).
    OkOrRefused(String),
    /// A panic inside the model: fmi2Fatal, "internal error in <f>".
    Fatal,
}

fn refused(s: impl Into<String>) -> Exp {
    Exp::Refused(s.into())
}

/// fmi2Get* or fmi2Set*.
#[derive(Debug, Clone, Copy)]
enum Access {
    Get,
    Set,
}

/// The C name of the fmi2Get* or fmi2Set* function of `ty`.
fn access_fn(access: Access, ty: Ty) -> &'static str {
    match (access, ty) {
        (Access::Get, Ty::Real) => "fmi2GetReal",
        (Access::Get, Ty::Integer) => "fmi2GetInteger",
        (Access::Get, Ty::Boolean) => "fmi2GetBoolean",
        (Access::Get, Ty::String) => "fmi2GetString",
        (Access::Set, Ty::Real) => "fmi2SetReal",
        (Access::Set, Ty::Integer) => "fmi2SetInteger",
        (Access::Set, Ty::Boolean) => "fmi2SetBoolean",
        (Access::Set, Ty::String) => "fmi2SetString",
    }
}

/// The expected result of a legal fmi2Get*/fmi2Set* call of `n` value
/// references (`vars`, None: unknown) of type `ty` where the values do not
/// matter: fmi2OK for none, the refusal of a null `vr` or value array.
/// `None` where the variables (and values) decide.
fn access_exp(n: usize, null_vr: bool, null_val: bool, v3: bool) -> Option<Exp> {
    if n == 0 {
        Some(Exp::Ok)
    } else if null_vr {
        Some(refused(if v3 {
            "argument 'valueReferences' is a null pointer"
        } else {
            "argument 'vr' is a null pointer"
        }))
    } else if null_val {
        Some(refused(if v3 { "argument 'values' is a null pointer" } else { "argument 'value' is a null pointer" }))
    } else {
        None
    }
}

/// Expected result of a Get of `vars` (None: unknown vr) of type `ty`.
fn expect_get(ty: Ty, vars: &[Option<Var>]) -> Exp {
    for v in vars {
        match v {
            None => return refused("unknown value reference"),
            Some(v) if v.ty != ty => return refused(format!("'{}', not a", v.name)),
            _ => {}
        }
    }
    Exp::Ok
}

/// A live FMU state of the current instance and the shadow it holds.
struct LiveState {
    ptr: raw::fmi2FMUstate,
    shadow: Shadow,
}

/// A serialized FMU state and the shadow it holds.
struct Blob {
    bytes: Vec<u8>,
    shadow: Shadow,
}

/// The raw functions the campaign calls, FMI 2.0 shaped (fmi2Component,
/// fmi2Boolean as C int): for an FMI 3.0 instance each call goes to the
/// fmi3 function of the same meaning, the arguments converted (nValues =
/// nValueReferences, C `bool` buffers, Int64 buffers for Enumerations).
#[derive(Clone, Copy)]
enum Fns {
    V2(raw::Api),
    V3(raw3::Api),
}

type C = raw::fmi2Component;
type Vrp = *const u32;

/// `out` (n values, or null) through a temporary buffer of `T`, converted
/// back with `back` after `call`.
unsafe fn through<T: Copy + Default, U>(
    n: usize,
    out: *mut U,
    call: impl FnOnce(*mut T) -> i32,
    back: impl Fn(T) -> U,
) -> i32 {
    if out.is_null() {
        return call(null_mut());
    }
    let mut tmp = vec![T::default(); n.max(1)];
    let s = call(tmp.as_mut_ptr());
    for (k, &x) in tmp.iter().take(n).enumerate() {
        *out.add(k) = back(x);
    }
    s
}

/// `vals` (n values, or null) converted to a temporary buffer for `call`.
unsafe fn converted<T, U: Copy>(
    n: usize,
    vals: *const U,
    conv: impl Fn(U) -> T,
    call: impl FnOnce(*const T) -> i32,
) -> i32 {
    if vals.is_null() {
        return call(null());
    }
    let tmp: Vec<T> = (0..n).map(|k| conv(*vals.add(k))).collect();
    call(tmp.as_ptr())
}

impl Fns {
    fn v3(&self) -> bool {
        matches!(self, Fns::V3(_))
    }

    unsafe fn version(&self) -> String {
        let p = match self {
            Fns::V2(a) => (a.fmi2GetVersion)(),
            Fns::V3(a) => (a.fmi3GetVersion)(),
        };
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }

    unsafe fn set_debug_logging(&self, c: C, on: c_int, n: usize, arr: *const *const c_char) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SetDebugLogging)(c, on, n, arr),
            Fns::V3(a) => (a.fmi3SetDebugLogging)(c, on != 0, n, arr),
        }
    }

    /// fmi2EnterInitializationMode, or fmi3EnterInitializationMode with the
    /// experiment's times (FMI 3.0 has no fmi2SetupExperiment).
    unsafe fn enter_initialization_mode(&self, c: C, start: f64, stop: Option<f64>) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2EnterInitializationMode)(c),
            Fns::V3(a) => (a.fmi3EnterInitializationMode)(c, false, 0.0, start, stop.is_some(), stop.unwrap_or(0.0)),
        }
    }

    unsafe fn simple(&self, f: &str, c: C) -> i32 {
        match (self, f) {
            (Fns::V2(a), "fmi2ExitInitializationMode") => (a.fmi2ExitInitializationMode)(c),
            (Fns::V2(a), "fmi2Terminate") => (a.fmi2Terminate)(c),
            (Fns::V2(a), "fmi2Reset") => (a.fmi2Reset)(c),
            (Fns::V3(a), "fmi2ExitInitializationMode") => (a.fmi3ExitInitializationMode)(c),
            (Fns::V3(a), "fmi2Terminate") => (a.fmi3Terminate)(c),
            (Fns::V3(a), "fmi2Reset") => (a.fmi3Reset)(c),
            _ => unreachable!("{f}"),
        }
    }

    unsafe fn get_real(&self, c: C, vr: Vrp, n: usize, out: *mut f64) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2GetReal)(c, vr, n, out),
            Fns::V3(a) => (a.fmi3GetFloat64)(c, vr, n, out, n),
        }
    }

    /// fmi2GetInteger; FMI 3.0: fmi3GetInt64 with `int64`, else fmi3GetInt32.
    unsafe fn get_integer(&self, c: C, vr: Vrp, n: usize, out: *mut i32, int64: bool) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2GetInteger)(c, vr, n, out),
            Fns::V3(a) if int64 => through(n, out, |p: *mut i64| (a.fmi3GetInt64)(c, vr, n, p, n), |x| x as i32),
            Fns::V3(a) => (a.fmi3GetInt32)(c, vr, n, out, n),
        }
    }

    unsafe fn get_boolean(&self, c: C, vr: Vrp, n: usize, out: *mut c_int) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2GetBoolean)(c, vr, n, out),
            Fns::V3(a) => through(n, out, |p: *mut bool| (a.fmi3GetBoolean)(c, vr, n, p, n), c_int::from),
        }
    }

    unsafe fn get_string(&self, c: C, vr: Vrp, n: usize, out: *mut *const c_char) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2GetString)(c, vr, n, out),
            Fns::V3(a) => (a.fmi3GetString)(c, vr, n, out, n),
        }
    }

    unsafe fn set_real(&self, c: C, vr: Vrp, n: usize, vals: *const f64) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SetReal)(c, vr, n, vals),
            Fns::V3(a) => (a.fmi3SetFloat64)(c, vr, n, vals, n),
        }
    }

    unsafe fn set_integer(&self, c: C, vr: Vrp, n: usize, vals: *const i32, int64: bool) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SetInteger)(c, vr, n, vals),
            Fns::V3(a) if int64 => converted(n, vals, i64::from, |p| (a.fmi3SetInt64)(c, vr, n, p, n)),
            Fns::V3(a) => (a.fmi3SetInt32)(c, vr, n, vals, n),
        }
    }

    unsafe fn set_boolean(&self, c: C, vr: Vrp, n: usize, vals: *const c_int) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SetBoolean)(c, vr, n, vals),
            Fns::V3(a) => converted(n, vals, |b: c_int| b != 0, |p| (a.fmi3SetBoolean)(c, vr, n, p, n)),
        }
    }

    unsafe fn set_string(&self, c: C, vr: Vrp, n: usize, vals: *const *const c_char) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SetString)(c, vr, n, vals),
            Fns::V3(a) => (a.fmi3SetString)(c, vr, n, vals, n),
        }
    }

    /// fmi2DoStep; FMI 3.0: fmi3DoStep, `last` its lastSuccessfulTime (and
    /// NaN when it reported an event, a stop or an early return: never expected).
    unsafe fn do_step(&self, c: C, t: f64, h: f64, nsp: c_int, last: &mut f64) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2DoStep)(c, t, h, nsp),
            Fns::V3(a) => {
                let (mut ev, mut term, mut early) = (true, true, true);
                let s = (a.fmi3DoStep)(c, t, h, nsp != 0, &mut ev, &mut term, &mut early, last);
                if ev || term || early {
                    *last = f64::NAN;
                }
                s
            }
        }
    }

    unsafe fn get_fmu_state(&self, c: C, pp: *mut raw::fmi2FMUstate) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2GetFMUstate)(c, pp),
            Fns::V3(a) => (a.fmi3GetFMUState)(c, pp),
        }
    }

    unsafe fn set_fmu_state(&self, c: C, p: raw::fmi2FMUstate) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SetFMUstate)(c, p),
            Fns::V3(a) => (a.fmi3SetFMUState)(c, p),
        }
    }

    unsafe fn free_fmu_state(&self, c: C, pp: *mut raw::fmi2FMUstate) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2FreeFMUstate)(c, pp),
            Fns::V3(a) => (a.fmi3FreeFMUState)(c, pp),
        }
    }

    unsafe fn serialized_size(&self, c: C, p: raw::fmi2FMUstate, sp: *mut usize) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SerializedFMUstateSize)(c, p, sp),
            Fns::V3(a) => (a.fmi3SerializedFMUStateSize)(c, p, sp),
        }
    }

    unsafe fn serialize(&self, c: C, p: raw::fmi2FMUstate, bp: *mut c_char, len: usize) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2SerializeFMUstate)(c, p, bp, len),
            Fns::V3(a) => (a.fmi3SerializeFMUState)(c, p, bp.cast(), len),
        }
    }

    unsafe fn deserialize(&self, c: C, bp: *const c_char, n: usize, pp: *mut raw::fmi2FMUstate) -> i32 {
        match self {
            Fns::V2(a) => (a.fmi2DeSerializeFMUstate)(c, bp, n, pp),
            Fns::V3(a) => (a.fmi3DeserializeFMUState)(c, bp.cast(), n, pp),
        }
    }
}

struct Campaign {
    l: Arc<Loaded>,
    /// A second FMU whose blobs are foreign here.
    foreign_blob: Vec<u8>,
    rng: Rng,
    seed: u64,
    inst: Option<Instance>,
    sh: Shadow,
    states: Vec<LiveState>,
    blobs: Vec<Blob>,
    ts_default: f64,
    ts_vr: Option<u32>,
    calls: u64,
    history: Vec<String>,
    trace: bool,
    n_instances: u64,
    counts: std::collections::BTreeMap<String, [u64; 5]>,
    junk: Box<[u64; 32]>,
    /// Freed FMU states (their addresses, never dereferenced by the layer).
    dead: Vec<raw::fmi2FMUstate>,
    /// A second instance of the same FMU (kept alive) and a live state of it.
    _other: Instance,
    other_state: raw::fmi2FMUstate,
    findings: Vec<String>,
    /// The interface's functions.
    fns: Fns,
    /// FMI 3.0: the value references of the Enumeration variables.
    enums: Vec<u32>,
    /// FMI 3.0: the current Integer call is fmi3GetInt64 / fmi3SetInt64.
    int64_call: bool,
}

macro_rules! fail {
    ($c:expr, $($arg:tt)*) => {{
        let msg = format!($($arg)*);
        panic!(
            "{}: seed {} call {}: {}\nshadow: {:?}\nlast calls:\n  {}",
            $c.l.id, $c.seed, $c.calls, msg, $c.sh, $c.history.join("\n  ")
        )
    }};
}

impl Campaign {
    fn new(l: Arc<Loaded>, foreign_blob: Vec<u8>, seed: u64) -> Campaign {
        let fns = match l.version {
            FmiVersion::V2 => Fns::V2(*l.fmu.api()),
            FmiVersion::V3 => Fns::V3(*l.fmu.api3()),
        };
        let enums: Vec<u32> =
            l.fmu.variables().iter().filter(|v| v.base_type == host::BaseType::Enumeration).map(|v| v.vr).collect();
        let ts_vr = l.vars.iter().find(|v| v.name == "Ts" && l.is_controller()).map(|v| v.vr);
        let ts_default = ts_vr.map_or(0.0, |_| l.var("Ts").start.unwrap());
        let mut other = l.instantiate("other");
        let other_state = other.get_fmu_state().unwrap().as_ptr();
        let mut c = Campaign {
            l,
            foreign_blob,
            rng: Rng::new(seed),
            seed,
            inst: None,
            sh: Shadow::fresh(ts_default),
            states: Vec::new(),
            blobs: Vec::new(),
            ts_default,
            ts_vr,
            calls: 0,
            history: Vec::new(),
            trace: std::env::var_os("DHT_RANDOM_TRACE").is_some(),
            n_instances: 0,
            counts: Default::default(),
            junk: Box::new([0u64; 32]),
            dead: Vec::new(),
            _other: other,
            other_state,
            findings: Vec::new(),
            fns,
            enums,
            int64_call: false,
        };
        c.instantiate_good();
        c
    }

    fn inst(&self) -> &Instance {
        self.inst.as_ref().expect("live instance")
    }

    fn c(&self) -> raw::fmi2Component {
        self.inst().component()
    }

    /// The FMI 2.0 functions (the FMI 2.0-only draws).
    fn api(&self) -> raw::Api {
        *self.l.fmu.api()
    }

    fn v3(&self) -> bool {
        self.fns.v3()
    }

    /// The C name of the FMI 2.0 function `f` in this campaign's interface.
    fn name(&self, f: &str) -> String {
        if self.v3() && self.int64_call && f == "fmi2GetInteger" {
            "fmi3GetInt64".into()
        } else if self.v3() && self.int64_call && f == "fmi2SetInteger" {
            "fmi3SetInt64".into()
        } else if self.v3() {
            fmi3_name(f)
        } else {
            f.to_string()
        }
    }

    /// FMI 3.0's independent variable `time` (value reference 0) is served
    /// by fmi3GetFloat64 only: an access of another type sees an unknown
    /// value reference.
    fn time_as_seen(&self, ty: Ty, vars: &mut [Option<Var>]) {
        if self.v3() && ty != Ty::Real {
            for v in vars.iter_mut().filter(|v| v.as_ref().is_some_and(|v| v.vr == 0)) {
                *v = None;
            }
        }
    }

    /// FMI 3.0: the refusal of an Integer access of the wrong kind
    /// (fmi3GetInt32 of an Enumeration, fmi3GetInt64 of an Int32), which
    /// the layer checks before the other value checks.
    fn kind_refusal(&self, ty: Ty, int64: bool, vars: &[Option<Var>]) -> Option<Exp> {
        if !self.v3() || ty != Ty::Integer {
            return None;
        }
        vars.iter().flatten().find(|v| v.ty == Ty::Integer && self.enums.contains(&v.vr) != int64).map(|_| {
            if int64 {
                refused("not an Enumeration")
            } else {
                refused("not an Int32")
            }
        })
    }

    fn note(&mut self, what: String) {
        if self.trace {
            eprintln!("{} #{} {what}", self.l.id, self.calls);
        }
        self.history.push(what);
        if self.history.len() > 25 {
            self.history.remove(0);
        }
    }

    fn instantiate_good(&mut self) {
        self.n_instances += 1;
        let name = format!("{}-rnd-{}", self.l.id, self.n_instances);
        let logging = self.rng.chance(0.2);
        let inst = self.l.fmu.instantiate_with(&name, &self.l.guid, logging).expect("instantiate");
        self.inst = Some(inst);
        self.sh = Shadow::fresh(self.ts_default);
        // States not freed went with the old instance (fmi2FreeInstance
        // frees them): from now on they are foreign pointers.
        let gone: Vec<raw::fmi2FMUstate> = self.states.drain(..).map(|s| s.ptr).collect();
        self.dead.extend(gone);
        let n = self.dead.len();
        self.dead.drain(..n.saturating_sub(8));
    }

    /// Check status and log of the call `f` against `exp`; returns the
    /// status (after applying the error transitions to the shadow).
    fn check(&mut self, f: &str, got: i32, exp: Exp, log: &[LogRecord]) -> i32 {
        let f = &self.name(f);
        let errors: Vec<&LogRecord> = log.iter().filter(|r| r.category == "logStatusError").collect();
        let cnt = self.counts.entry(f.to_string()).or_default();
        cnt[(got.clamp(0, 4)) as usize] += 1;
        match exp {
            Exp::Ok => {
                if got != OK {
                    fail!(self, "{f} returned {got}, expected fmi2OK; log {log:?}");
                }
                if !errors.is_empty() {
                    fail!(self, "{f} returned fmi2OK but logged an error: {errors:?}");
                }
            }
            Exp::Discard => {
                if got != DISCARD {
                    fail!(self, "{f} returned {got}, expected fmi2Discard; log {log:?}");
                }
            }
            Exp::Refused(text) | Exp::ModelError(text) if matches!(got, ERROR) => {
                let prefix = format!("{f}: ");
                let hit = errors
                    .iter()
                    .any(|r| r.status == Status::Error && r.message.starts_with(&prefix) && r.message.contains(&text));
                if !hit {
                    fail!(self, "{f} returned fmi2Error but no logStatusError message '{prefix}...{text}...': {log:?}");
                }
            }
            Exp::Refused(text) | Exp::ModelError(text) => {
                fail!(self, "{f} returned {got}, expected fmi2Error ({text}); log {log:?}");
            }
            Exp::OkOrRefused(text) => match got {
                OK if errors.is_empty() => {}
                ERROR => {
                    let prefix = format!("{f}: ");
                    if !errors.iter().any(|r| r.message.starts_with(&prefix) && r.message.contains(&text)) {
                        fail!(self, "{f} returned fmi2Error without a message '{prefix}...{text}...': {log:?}");
                    }
                }
                _ => fail!(self, "{f} returned {got}, expected fmi2OK or a refusal ({text}); log {log:?}"),
            },
            Exp::OkOrModelError => match got {
                OK if errors.is_empty() => {}
                ERROR => {
                    let prefix = format!("{f}: ");
                    if !errors.iter().any(|r| r.message.starts_with(&prefix) && !r.message.contains("illegal call")) {
                        fail!(self, "{f} failed without a model message: {log:?}");
                    }
                    self.sh.st = Error;
                }
                _ => fail!(self, "{f} returned {got}, expected fmi2OK or a model error; log {log:?}"),
            },
            Exp::Fatal => {
                if got != FATAL {
                    fail!(self, "{f} returned {got}, expected fmi2Fatal; log {log:?}");
                }
                let text = format!("internal error in {f}");
                if !errors.iter().any(|r| r.status == Status::Fatal && r.message.starts_with(&text)) {
                    fail!(self, "{f}: no fatal message '{text}': {log:?}");
                }
                self.sh.st = Fatal;
            }
        }
        got
    }

    /// Run one raw call, collect the log lines it produced, check.
    fn call(&mut self, f: &str, desc: String, exp: Exp, body: impl FnOnce(&Self) -> i32) -> i32 {
        self.calls += 1;
        self.note(format!("{}({desc}) expecting {exp:?} in {}", self.name(f), self.sh.st.name()));
        let _ = self.inst().take_log();
        let got = body(self);
        let log = self.inst().take_log();
        let is_model_error = matches!(exp, Exp::ModelError(_));
        let got = self.check(f, got, exp, &log);
        if is_model_error && got == ERROR {
            self.sh.st = Error;
        }
        got
    }

    fn illegal(&self, f: &str) -> Option<Exp> {
        if allowed(f, self.sh.st) {
            None
        } else {
            Some(refused(format!("illegal call sequence in state {}", self.sh.st.name())))
        }
    }

    // ---------------------------------------------------------------- values

    fn var_pick(&mut self) -> Option<Var> {
        if self.rng.chance(0.08) {
            return None; // unknown value reference
        }
        let n = self.l.vars.len();
        Some(self.l.vars[self.rng.below(n)].clone())
    }

    fn unknown_vr(&mut self) -> u32 {
        loop {
            let vr = match self.rng.below(4) {
                0 => u32::MAX,
                1 => self.rng.below(5000) as u32,
                2 => 1_000_000 + self.rng.below(1000) as u32,
                _ => self.rng.next_u64() as u32,
            };
            if !self.l.vars.iter().any(|v| v.vr == vr) {
                return vr;
            }
        }
    }

    /// A Real for `v`: mostly plausible, sometimes extreme or non-finite.
    fn real_for(&mut self, v: &Var) -> f64 {
        if v.name == "h_int" && self.l.id == PLANT {
            return *self.rng.pick(&[
                1e-3,
                5e-4,
                2.5e-4,
                1e-4,
                2e-3,
                1e-12,
                1e-300,
                0.0,
                -1e-3,
                f64::NAN,
                f64::INFINITY,
                1e300,
            ]);
        }
        if v.name == "Ts" && self.l.is_controller() {
            return *self.rng.pick(&[
                0.01,
                0.01,
                0.005,
                0.02,
                0.03,
                1e-12,
                1e-300,
                0.0,
                -0.01,
                f64::NAN,
                f64::NEG_INFINITY,
                1e300,
            ]);
        }
        let start = v.start.unwrap_or(0.0);
        match self.rng.below(20) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => *self.rng.pick(&[1e300, -1e300, f64::MAX, f64::MIN, 1e-300, -0.0, f64::MIN_POSITIVE]),
            4 => v.min.map_or(-1.0, |m| m - 1.0),
            5 => v.max.map_or(1e6, |m| m + 1.0),
            6 | 7 => start,
            8..=11 if v.causality == Causality::Parameter => start * self.rng.range(0.5, 2.0),
            _ => match (v.min, v.max) {
                (Some(a), Some(b)) => self.rng.range(a, b),
                (Some(a), None) => a + self.rng.range(0.0, 2.0) * (1.0 + start.abs()),
                _ => self.rng.range(-500.0, 500.0) * if self.rng.chance(0.3) { 1.0 } else { 0.1 },
            },
        }
    }

    fn int_for(&mut self, v: &Var) -> i32 {
        if (v.name == "debug_panic_at_step" || v.name == "debug_fail_at_step") && self.l.id == PASSTHROUGH {
            // Rarely close enough to trigger: a panic ends the instance.
            return if self.rng.chance(0.15) { self.sh.n_steps + 1 + self.rng.below(3) as i32 } else { 0 };
        }
        let (a, b) = (v.min.unwrap_or(-5.0) as i32, v.max.unwrap_or(5.0) as i32);
        match self.rng.below(10) {
            0 => *self.rng.pick(&[i32::MIN, i32::MAX, -1, 0, 1, 3, 1000, 1001, -1001]),
            1 => a.saturating_sub(1),
            2 => b.saturating_add(1),
            _ => a + self.rng.below((b - a + 1).max(1) as usize) as i32,
        }
    }

    /// Expected result of a Set of `vals` to `vars` (None: unknown vr).
    fn expect_set(
        &self,
        f: &str,
        ty: Ty,
        vars: &[Option<Var>],
        reals: &[f64],
        ints: &[i32],
        strs: &[Option<CString>],
    ) -> Exp {
        let st = self.sh.st;
        for (k, v) in vars.iter().enumerate() {
            let Some(v) = v else { return refused("unknown value reference") };
            if v.ty != ty {
                return refused(format!("is the {:?} variable '{}', not a", v.ty, v.name));
            }
            let settable = match v.causality {
                Causality::Input => true,
                Causality::Parameter => !v.fixed || matches!(st, Instantiated | InitializationMode),
                _ => false,
            };
            if !settable {
                return refused(format!("variable '{}' (value reference {}) is", v.name, v.vr));
            }
            if ty == Ty::String && strs[k].is_none() {
                return refused("the string is a null pointer");
            }
            let x = match ty {
                Ty::Real => reals[k],
                Ty::Integer => ints[k] as f64,
                _ => continue,
            };
            if ty == Ty::Real && !x.is_finite() {
                return refused("is not finite");
            }
            if v.min.is_some_and(|m| x < m) {
                return refused("is below its minimum");
            }
            if v.max.is_some_and(|m| x > m) {
                return refused("is above its maximum");
            }
        }
        let _ = f;
        // a tunable parameter set in step mode goes through the model's
        // checks, which may refuse values within the bounds
        let tuned = vars.iter().flatten().any(|v| v.causality == Causality::Parameter && !v.fixed);
        if st == StepComplete && tuned && self.l.id != PASSTHROUGH {
            return Exp::OkOrRefused("tunable parameter refused".into());
        }
        Exp::Ok
    }

    fn apply_set(&mut self, vars: &[Option<Var>], reals: &[f64], ints: &[i32]) {
        for (k, v) in vars.iter().enumerate() {
            let v = v.as_ref().unwrap();
            if v.causality == Causality::Parameter {
                let x = if v.ty == Ty::Real {
                    reals[k]
                } else if v.ty == Ty::Integer {
                    ints[k] as f64
                } else {
                    f64::NAN
                };
                if v.start.is_none_or(|s| s.to_bits() != x.to_bits()) {
                    self.sh.params_changed = true;
                }
            }
            if Some(v.vr) == self.ts_vr {
                self.sh.ts = reals[k];
            }
            if self.l.id == PASSTHROUGH && v.name == "debug_panic_at_step" {
                self.sh.panic_at = ints[k];
            }
            if self.l.id == PASSTHROUGH && v.name == "debug_fail_at_step" {
                self.sh.fail_at = ints[k];
            }
        }
    }

    // ---------------------------------------------------------------- calls

    fn one(&mut self) {
        let r = self.rng.below(1000);
        // FMI 3.0 has no fmi2SetupExperiment, status queries, derivatives,
        // fmi2CancelStep or fmi2Instantiate: the nominal next call instead
        if self.v3() && matches!(r, 30..=69 | 800..=914 | 930..=944) {
            return self.nominal();
        }
        // Steer toward deep states: a legal nominal call when the shadow is
        // not yet stepping.
        match r {
            0..=29 => self.set_debug_logging(),
            30..=69 => self.setup_experiment(),
            70..=99 => self.simple("fmi2EnterInitializationMode"),
            100..=139 => self.simple("fmi2ExitInitializationMode"),
            140..=154 => self.simple("fmi2Terminate"),
            155..=169 => self.simple("fmi2Reset"),
            170..=269 => self.get(),
            270..=399 => self.set(),
            400..=629 => self.do_step(),
            630..=669 => self.get_fmu_state(),
            670..=699 => self.set_fmu_state(),
            700..=724 => self.free_fmu_state(),
            725..=759 => self.serialize(),
            760..=799 => self.deserialize(),
            800..=829 => self.unsupported(),
            830..=899 => self.status(),
            900..=914 => self.null_component(),
            915..=929 => self.free_and_reinstantiate(),
            930..=944 => self.bad_instantiate(),
            945..=949 => self.platform(),
            _ => self.nominal(),
        }
    }

    /// The next call of a nominal co-simulation from the shadow state.
    fn nominal(&mut self) {
        match self.sh.st {
            Instantiated => self.simple("fmi2EnterInitializationMode"),
            InitializationMode => self.simple("fmi2ExitInitializationMode"),
            StepComplete => self.legal_step(),
            Terminated | Error => self.simple("fmi2Reset"),
            Fatal => self.free_and_reinstantiate(),
        }
    }

    /// After a refused call, the standard's legal continuation must work.
    fn recovery_probe(&mut self) {
        if self.rng.chance(0.3) {
            self.nominal();
        }
    }

    fn platform(&mut self) {
        self.calls += 1;
        if self.v3() {
            let v = unsafe { self.fns.version() };
            if v != "3.0" {
                fail!(self, "fmi3GetVersion {v:?}");
            }
            return;
        }
        let api = self.api();
        let p = unsafe { CStr::from_ptr((api.fmi2GetTypesPlatform)()) }.to_str().unwrap().to_string();
        let v = unsafe { CStr::from_ptr((api.fmi2GetVersion)()) }.to_str().unwrap().to_string();
        if p != "default" || v != "2.0" {
            fail!(self, "platform {p:?} version {v:?}");
        }
    }

    fn set_debug_logging(&mut self) {
        let f = "fmi2SetDebugLogging";
        let on = self.rng.chance(0.5) as c_int;
        let names = ["logEvents", "logStatusWarning", "logStatusError", "logAll", "logNothing", ""];
        let n = self.rng.below(4);
        let owned: Vec<CString> = (0..n).map(|_| CString::new(*self.rng.pick(&names)).unwrap()).collect();
        let mut ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let variant = self.rng.below(10);
        let null_array = n > 0 && variant == 0;
        if n > 0 && variant == 1 {
            let k = self.rng.below(n);
            ptrs[k] = null();
        }
        let exp = self.illegal(f).unwrap_or_else(|| {
            if n == 0 {
                Exp::Ok
            } else if null_array {
                refused("argument 'categories' is a null pointer")
            } else if let Some(i) = ptrs.iter().position(|p| p.is_null()) {
                let first_bad = ptrs[..i]
                    .iter()
                    .position(|&p| !names[..4].contains(&unsafe { CStr::from_ptr(p) }.to_str().unwrap()));
                match first_bad {
                    Some(_) => refused("unknown log category"),
                    None => refused(format!("categories[{i}] is a null pointer")),
                }
            } else if ptrs.iter().any(|&p| !names[..4].contains(&unsafe { CStr::from_ptr(p) }.to_str().unwrap())) {
                refused("unknown log category")
            } else {
                Exp::Ok
            }
        });
        let arr = if null_array { null() } else { ptrs.as_ptr() };
        let arr = if n == 0 && self.rng.chance(0.5) { null() } else { arr };
        self.call(f, format!("on={on} n={n} null_array={null_array} {owned:?}"), exp, |s| unsafe {
            s.fns.set_debug_logging(s.c(), on, n, arr)
        });
    }

    fn setup_experiment(&mut self) {
        let f = "fmi2SetupExperiment";
        let start = match self.rng.below(12) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => 1e300,
            3 => -5.0,
            4 => self.rng.range(0.0, 1e6),
            _ => 0.0,
        };
        let stop_def = self.rng.chance(0.5);
        let stop = match self.rng.below(8) {
            0 => f64::NAN,
            1 => start - 1.0,
            2 => f64::INFINITY,
            3 => start,
            _ => start + self.rng.range(0.05, 20.0),
        };
        let exp = self.illegal(f).unwrap_or_else(|| {
            if !start.is_finite() {
                refused("startTime")
            } else if stop_def && !(stop.is_finite() && stop >= start) {
                refused("stopTime")
            } else {
                Exp::Ok
            }
        });
        let ok = matches!(exp, Exp::Ok);
        let tol = *self.rng.pick(&[1e-4, f64::NAN, -1.0]);
        let got = self.call(f, format!("start={start} stop_def={stop_def} stop={stop}"), exp, |s| unsafe {
            (s.api().fmi2SetupExperiment)(s.c(), 1, tol, start, stop_def as c_int, stop)
        });
        if ok && got == OK {
            self.sh.start = start;
            self.sh.time = start;
            self.sh.stop = if stop_def { Some(stop) } else { None };
        } else {
            self.recovery_probe();
        }
    }

    fn simple(&mut self, f: &'static str) {
        let exp = self.illegal(f).unwrap_or_else(|| match f {
            // The pass-through model has nothing to validate.
            "fmi2ExitInitializationMode" if self.sh.params_changed && self.l.id != PASSTHROUGH => Exp::OkOrModelError,
            _ => Exp::Ok,
        });
        let legal = self.illegal(f).is_none();
        let got = self.call(f, String::new(), exp, |s| unsafe {
            match f {
                "fmi2EnterInitializationMode" => s.fns.enter_initialization_mode(s.c(), s.sh.start, s.sh.stop),
                _ => s.fns.simple(f, s.c()),
            }
        });
        if !legal {
            self.recovery_probe();
            return;
        }
        if got == OK {
            match f {
                "fmi2EnterInitializationMode" => self.sh.st = InitializationMode,
                "fmi2ExitInitializationMode" => {
                    self.sh.st = StepComplete;
                    self.sh.time = self.sh.start;
                }
                "fmi2Terminate" => self.sh.st = Terminated,
                "fmi2Reset" => self.sh = Shadow::fresh(self.ts_default),
                _ => {}
            }
        }
    }

    /// Value references for a Get/Set: 0..5 entries, some unknown.
    fn pick_vrs(&mut self, ty: Ty) -> (Vec<u32>, Vec<Option<Var>>) {
        let n = *self.rng.pick(&[0usize, 1, 1, 1, 2, 3, 5]);
        let l = Arc::clone(&self.l);
        let mut vrs = Vec::new();
        let mut vars = Vec::new();
        for _ in 0..n {
            // Mostly of the right type so that calls get through.
            let v = if self.rng.chance(0.8) {
                let of_ty: Vec<&Var> = l.vars.iter().filter(|v| v.ty == ty).collect();
                if of_ty.is_empty() {
                    self.var_pick()
                } else {
                    Some((*self.rng.pick(&of_ty)).clone())
                }
            } else {
                self.var_pick()
            };
            match v {
                Some(v) => {
                    vrs.push(v.vr);
                    vars.push(Some(v));
                }
                None => {
                    vrs.push(self.unknown_vr());
                    vars.push(None);
                }
            }
        }
        (vrs, vars)
    }

    fn get(&mut self) {
        let ty = *self.rng.pick(&[Ty::Real, Ty::Real, Ty::Integer, Ty::Boolean, Ty::String]);
        let f = access_fn(Access::Get, ty);
        let (vrs, mut vars) = self.pick_vrs(ty);
        self.time_as_seen(ty, &mut vars);
        let n = vrs.len();
        let null_vr = self.rng.chance(0.05);
        let null_val = self.rng.chance(0.05);
        let int64 = self.v3() && self.rng.chance(0.5);
        let exp = self
            .illegal(f)
            .or_else(|| access_exp(n, null_vr, null_val, self.v3()))
            .or_else(|| self.kind_refusal(ty, int64, &vars))
            .unwrap_or_else(|| expect_get(ty, &vars));
        let ok = matches!(exp, Exp::Ok) && n > 0;
        let mut reals = vec![f64::from_bits(0x7ff4_dead_beef_0000); n];
        let mut ints = vec![0x5a5a_5a5a_i32; n];
        let mut strs: Vec<*const c_char> = vec![null(); n];
        let vrp = if null_vr { null() } else { vrs.as_ptr() };
        let legal = self.illegal(f).is_none();
        self.int64_call = int64 && ty == Ty::Integer;
        let got =
            self.call(f, format!("{vrs:?} null_vr={null_vr} null_val={null_val} int64={int64}"), exp, |s| unsafe {
                let (fns, c) = (s.fns, s.c());
                match ty {
                    Ty::Real => fns.get_real(c, vrp, n, if null_val { null_mut() } else { reals.as_mut_ptr() }),
                    Ty::Integer => {
                        fns.get_integer(c, vrp, n, if null_val { null_mut() } else { ints.as_mut_ptr() }, int64)
                    }
                    Ty::Boolean => fns.get_boolean(c, vrp, n, if null_val { null_mut() } else { ints.as_mut_ptr() }),
                    Ty::String => fns.get_string(c, vrp, n, if null_val { null_mut() } else { strs.as_mut_ptr() }),
                }
            });
        self.int64_call = false;
        if ok && got == OK {
            if ty == Ty::Boolean && ints.iter().any(|&b| b != 0 && b != 1) {
                fail!(self, "fmi2GetBoolean returned {ints:?} (not fmi2True/fmi2False)");
            }
            if ty == Ty::Integer && ints.contains(&0x5a5a_5a5a) {
                fail!(self, "fmi2GetInteger left a value unwritten: {ints:?}");
            }
            if ty == Ty::Real && reals.iter().any(|r| r.to_bits() == 0x7ff4_dead_beef_0000) {
                fail!(self, "fmi2GetReal left a value unwritten");
            }
            if ty == Ty::String && strs.iter().any(|p| p.is_null()) {
                fail!(self, "fmi2GetString left a value unwritten");
            }
        }
        if !legal || !self.last_exp_ok(got) {
            self.recovery_probe();
        }
    }

    fn last_exp_ok(&self, got: i32) -> bool {
        got == OK
    }

    fn set(&mut self) {
        let ty = *self.rng.pick(&[Ty::Real, Ty::Real, Ty::Real, Ty::Integer, Ty::Boolean, Ty::String]);
        let f = access_fn(Access::Set, ty);
        let (vrs, mut vars) = self.pick_vrs(ty);
        self.time_as_seen(ty, &mut vars);
        let n = vrs.len();
        let reals: Vec<f64> = vars
            .iter()
            .map(|v| match v {
                Some(v) => {
                    let v = v.clone();
                    self.real_for(&v)
                }
                None => self.rng.range(-1.0, 1.0),
            })
            .collect();
        let ints: Vec<i32> = vars
            .iter()
            .map(|v| match (v, ty) {
                (Some(v), Ty::Integer) => {
                    let v = v.clone();
                    self.int_for(&v)
                }
                (_, Ty::Boolean) => *self.rng.pick(&[0, 1, 1, 2, -1]),
                _ => 0,
            })
            .collect();
        // the drive cycle's cycle_file: its default, the shipped trace by name, a missing file; now and then a
        // null string
        let strs: Vec<Option<CString>> = (0..n)
            .map(|_| {
                if self.rng.chance(0.05) {
                    None
                } else {
                    Some(CString::new(*self.rng.pick(&["", "wltc_class3b.csv", "missing.csv", "text"])).unwrap())
                }
            })
            .collect();
        let sptr: Vec<*const c_char> = strs.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
        let null_vr = self.rng.chance(0.05);
        let null_val = self.rng.chance(0.05);
        let int64 = self.v3() && self.rng.chance(0.5);
        let exp = self
            .illegal(f)
            .or_else(|| access_exp(n, null_vr, null_val, self.v3()))
            .or_else(|| {
                (self.v3() && ty == Ty::Real && vrs.contains(&0))
                    .then(|| refused("is the independent variable and cannot be set"))
            })
            .or_else(|| self.kind_refusal(ty, int64, &vars))
            .unwrap_or_else(|| self.expect_set(f, ty, &vars, &reals, &ints, &strs));
        let ok = matches!(exp, Exp::Ok);
        let vrp = if null_vr { null() } else { vrs.as_ptr() };
        let legal = self.illegal(f).is_none();
        self.int64_call = int64 && ty == Ty::Integer;
        let got = self.call(
            f,
            format!("{vrs:?} reals={reals:?} ints={ints:?} nulls={null_vr}/{null_val} int64={int64}"),
            exp,
            |s| unsafe {
                let (fns, c) = (s.fns, s.c());
                match ty {
                    Ty::Real => fns.set_real(c, vrp, n, if null_val { null() } else { reals.as_ptr() }),
                    Ty::Integer => fns.set_integer(c, vrp, n, if null_val { null() } else { ints.as_ptr() }, int64),
                    Ty::Boolean => fns.set_boolean(c, vrp, n, if null_val { null() } else { ints.as_ptr() }),
                    Ty::String => fns.set_string(c, vrp, n, if null_val { null() } else { sptr.as_ptr() }),
                }
            },
        );
        self.int64_call = false;
        if ok && got == OK && n > 0 {
            self.apply_set(&vars, &reals, &ints);
        }
        if !legal || got != OK {
            self.recovery_probe();
        }
    }

    /// Expected model outcome of a legal step from the shadow.
    fn model_step(&self) -> Exp {
        if self.l.id == PASSTHROUGH {
            let step = self.sh.n_steps + 1;
            if self.sh.panic_at == step {
                return Exp::Fatal;
            }
            if self.sh.fail_at == step {
                return Exp::ModelError(format!("failed: debug_fail_at_step = {step}"));
            }
        }
        // The controllers accept any step (sampled-data: the samples due in
        // the step run), so a legal step is a model error only for the
        // pass-through FMU's debug parameters.
        Exp::Ok
    }

    fn legal_h(&mut self) -> f64 {
        if self.l.is_controller() && self.rng.chance(0.9) {
            let ts = if self.sh.ts.is_finite() && self.sh.ts > 0.0 && self.sh.ts < 1.0 { self.sh.ts } else { 0.01 };
            let m = if self.rng.chance(0.9) { 2 } else { 50 };
            return ts * (1 + self.rng.below(m)) as f64;
        }
        match self.rng.below(8) {
            0 => 1e-3,
            1 => 0.005,
            2 | 3 => 0.01,
            4 => 0.02,
            5 => 0.0137,
            6 => self.rng.range(1e-6, 0.05),
            _ => {
                let hi = if self.rng.chance(0.9) { 0.3 } else { 2.0 };
                self.rng.range(0.05, hi)
            }
        }
    }

    fn legal_step(&mut self) {
        let h = self.legal_h();
        self.step_with(self.sh.time, h);
    }

    fn do_step(&mut self) {
        let time = self.sh.time;
        let t = match self.rng.below(12) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => time + 1.0,
            3 => time - 0.5,
            4 => time * (1.0 + 1e-6) + 1e-6,
            5 => time + 1e-12 * time.abs().max(1.0),
            _ => time,
        };
        let h = match self.rng.below(14) {
            0 => 0.0,
            1 => -0.01,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => -0.0,
            5 if self.sh.stop.is_some() => *self.rng.pick(&[1e300, 1e9, f64::MAX]),
            6 if self.l.is_controller() => self.sh.ts * 1.5,
            7 if self.l.is_controller() => 0.0137,
            _ => self.legal_h(),
        };
        self.step_with(t, h);
    }

    fn step_with(&mut self, t: f64, h: f64) {
        let f = "fmi2DoStep";
        let exp = self.illegal(f).unwrap_or_else(|| {
            if !t.is_finite() {
                refused("currentCommunicationPoint")
            } else if !(h.is_finite() && h > 0.0) {
                refused("communicationStepSize")
            } else if !same_time(t, self.sh.time) {
                refused("differs from the end of the last step")
            } else if !(t + h > t && (t + h).is_finite()) {
                refused("does not advance the time")
            } else if let Some(stop) = self.sh.stop.filter(|&s| t + h > s && !same_time(t + h, s)) {
                let _ = stop;
                refused("ends after the stop time")
            } else {
                self.model_step()
            }
        });
        let ok = matches!(exp, Exp::Ok);
        let nsp = self.rng.chance(0.5) as c_int;
        let mut last = f64::NAN;
        let got = self.call(f, format!("t={t:e} h={h:e} (time {:e})", self.sh.time), exp, |s| unsafe {
            s.fns.do_step(s.c(), t, h, nsp, &mut last)
        });
        if ok && got == OK {
            self.sh.time = t + h;
            self.sh.n_steps += 1;
            if self.v3() {
                // fmi3DoStep's lastSuccessfulTime (no event, stop or early return)
                if last.to_bits() != self.sh.time.to_bits() {
                    fail!(self, "fmi3DoStep: lastSuccessfulTime {last:e} != shadow {:e}", self.sh.time);
                }
            } else if self.rng.chance(0.2) {
                self.check_time();
            }
        } else if got != FATAL {
            self.recovery_probe();
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime) equals the shadow time.
    fn check_time(&mut self) {
        if self.v3() {
            return; // no status queries in FMI 3.0: fmi3DoStep's lastSuccessfulTime is checked at every step
        }
        let mut t = f64::NAN;
        let exp = self.illegal("fmi2GetRealStatus").unwrap_or(Exp::Ok);
        let ok = matches!(exp, Exp::Ok);
        self.call("fmi2GetRealStatus", "fmi2LastSuccessfulTime".into(), exp, |s| unsafe {
            (s.api().fmi2GetRealStatus)(s.c(), raw::FMI2_LAST_SUCCESSFUL_TIME, &mut t)
        });
        if ok && t.to_bits() != self.sh.time.to_bits() {
            fail!(self, "last successful time {t:e} != shadow {:e}", self.sh.time);
        }
    }

    /// A state pointer: live, null, the junk buffer, a freed state or a
    /// state of another instance.
    fn pick_state(&mut self) -> (raw::fmi2FMUstate, Option<usize>) {
        match self.rng.below(12) {
            0 => (null_mut(), None),
            1 => (self.junk.as_mut_ptr().cast(), None),
            2 if !self.dead.is_empty() => {
                let p = *self.rng.pick(&self.dead);
                // The allocator may have handed the address to a new state.
                match self.states.iter().position(|s| s.ptr == p) {
                    Some(k) => (p, Some(k)),
                    None => (p, None),
                }
            }
            3 => (self.other_state, None),
            _ if !self.states.is_empty() => {
                let k = self.rng.below(self.states.len());
                (self.states[k].ptr, Some(k))
            }
            _ => (null_mut(), None),
        }
    }

    fn state_exp(p: raw::fmi2FMUstate, live: Option<usize>) -> Option<Exp> {
        if p.is_null() {
            Some(refused("argument 'FMUstate' is a null pointer"))
        } else if live.is_none() {
            Some(refused("not a live FMU state"))
        } else {
            None
        }
    }

    /// Expected result of a legal fmi2GetFMUstate or fmi2FreeFMUstate whose
    /// `FMUstate` argument points to `p` (a null pointer itself with
    /// `null_ptr`): a NULL `p` (a new state, nothing to free) and a live
    /// state are fine, any other `p` is refused.
    fn state_in_out_exp(null_ptr: bool, p: raw::fmi2FMUstate, live: Option<usize>) -> Exp {
        if null_ptr {
            refused("argument 'FMUstate' is a null pointer")
        } else if !p.is_null() && live.is_none() {
            refused("not a live FMU state")
        } else {
            Exp::Ok
        }
    }

    fn get_fmu_state(&mut self) {
        let f = "fmi2GetFMUstate";
        // new (null *state), overwrite a live one, null pointer, junk
        let variant = self.rng.below(10);
        let (mut p, live) = match variant {
            0 => (null_mut(), None),
            1 => (self.junk.as_mut_ptr().cast::<std::ffi::c_void>(), None),
            2..=4 if !self.states.is_empty() => {
                let k = self.rng.below(self.states.len());
                (self.states[k].ptr, Some(k))
            }
            _ => (null_mut(), None),
        };
        let null_ptr = variant == 0;
        let exp = self.illegal(f).unwrap_or_else(|| Self::state_in_out_exp(null_ptr, p, live));
        let ok = matches!(exp, Exp::Ok);
        let pp: *mut raw::fmi2FMUstate = if null_ptr { null_mut() } else { &mut p };
        let got = self
            .call(f, format!("null_ptr={null_ptr} live={live:?}"), exp, |s| unsafe { s.fns.get_fmu_state(s.c(), pp) });
        if ok && got == OK {
            match live {
                Some(k) => {
                    if p != self.states[k].ptr {
                        fail!(self, "fmi2GetFMUstate moved an overwritten state");
                    }
                    self.states[k].shadow = self.sh.clone();
                }
                None => {
                    if p.is_null() {
                        fail!(self, "fmi2GetFMUstate returned fmi2OK and a null state");
                    }
                    self.states.push(LiveState { ptr: p, shadow: self.sh.clone() });
                }
            }
        }
    }

    fn set_fmu_state(&mut self) {
        let f = "fmi2SetFMUstate";
        let (p, live) = self.pick_state();
        let exp = self.illegal(f).or_else(|| Self::state_exp(p, live)).unwrap_or(Exp::Ok);
        let ok = matches!(exp, Exp::Ok);
        let got = self.call(f, format!("live={live:?}"), exp, |s| unsafe { s.fns.set_fmu_state(s.c(), p) });
        if ok && got == OK {
            self.sh = self.states[live.unwrap()].shadow.clone();
            if self.rng.chance(0.5) {
                self.check_time_if_possible();
            }
        } else {
            self.recovery_probe();
        }
    }

    fn check_time_if_possible(&mut self) {
        if allowed("fmi2GetRealStatus", self.sh.st) {
            self.check_time();
        }
    }

    fn free_fmu_state(&mut self) {
        let f = "fmi2FreeFMUstate";
        let variant = self.rng.below(10);
        let (mut p, live) = self.pick_state();
        let null_ptr = variant == 0;
        let exp = self.illegal(f).unwrap_or_else(|| Self::state_in_out_exp(null_ptr, p, live));
        let ok = matches!(exp, Exp::Ok);
        let pp: *mut raw::fmi2FMUstate = if null_ptr { null_mut() } else { &mut p };
        let got = self
            .call(f, format!("null_ptr={null_ptr} live={live:?}"), exp, |s| unsafe { s.fns.free_fmu_state(s.c(), pp) });
        if ok && got == OK {
            if !p.is_null() {
                fail!(self, "fmi2FreeFMUstate did not set *FMUstate to NULL");
            }
            if let Some(k) = live {
                let s = self.states.swap_remove(k);
                self.dead.push(s.ptr);
                if self.dead.len() > 8 {
                    self.dead.remove(0);
                }
            }
        }
    }

    fn serialize(&mut self) {
        let (p, live) = self.pick_state();
        // Size first.
        let f = "fmi2SerializedFMUstateSize";
        let null_size = self.rng.chance(0.05);
        let exp = self.illegal(f).unwrap_or_else(|| {
            if null_size {
                refused("argument 'size' is a null pointer")
            } else {
                Self::state_exp(p, live).unwrap_or(Exp::Ok)
            }
        });
        let ok = matches!(exp, Exp::Ok);
        let mut size = usize::MAX;
        let sp: *mut usize = if null_size { null_mut() } else { &mut size };
        let got = self.call_serialize(f, format!("live={live:?} null_size={null_size}"), exp, |s| unsafe {
            s.fns.serialized_size(s.c(), p, sp)
        });
        if !(ok && got == OK) {
            return;
        }
        let f = "fmi2SerializeFMUstate";
        let variant = self.rng.below(10);
        let len = match variant {
            0 => size.saturating_sub(1 + self.rng.below(size.max(1))),
            1 => size + 1 + self.rng.below(64),
            _ => size,
        };
        let null_buf = variant == 2;
        let mut buf = vec![0u8; len];
        let exp = self.illegal(f).unwrap_or_else(|| {
            if null_buf {
                refused("argument 'serializedState' is a null pointer")
            } else if len < size {
                refused("is smaller than the serialized state")
            } else {
                Exp::Ok
            }
        });
        let ok = matches!(exp, Exp::Ok);
        let bp: *mut c_char = if null_buf { null_mut() } else { buf.as_mut_ptr().cast() };
        let got = self.call_serialize(f, format!("size={size} len={len} null_buf={null_buf}"), exp, |s| unsafe {
            s.fns.serialize(s.c(), p, bp, len)
        });
        if ok && got == OK {
            let shadow = self.states[live.unwrap()].shadow.clone();
            self.blobs.push(Blob { bytes: buf, shadow });
            if self.blobs.len() > 8 {
                self.blobs.remove(0);
            }
        }
    }

    /// Like [`Campaign::call`], but a state holding NaN or infinities
    /// (which the JSON state format cannot carry) may be refused with a
    /// message saying so.
    fn call_serialize(&mut self, f: &str, desc: String, exp: Exp, body: impl FnOnce(&Self) -> i32) -> i32 {
        if !matches!(exp, Exp::Ok) {
            return self.call(f, desc, exp, body);
        }
        self.calls += 1;
        self.note(format!("{f}({desc}) expecting Ok or a non-finite refusal"));
        let _ = self.inst().take_log();
        let got = body(self);
        let log = self.inst().take_log();
        if got == ERROR
            && log.iter().any(|r| r.message.starts_with(&format!("{f}: ")) && r.message.contains("non-finite"))
        {
            let msg = log.last().unwrap().message.clone();
            if self.findings.len() < 3 {
                self.findings.push(msg);
            }
            self.counts.entry(f.to_string()).or_default()[3] += 1;
            return got;
        }
        self.check(f, got, Exp::Ok, &log)
    }

    fn deserialize(&mut self) {
        let f = "fmi2DeSerializeFMUstate";
        let own = (!self.blobs.is_empty()).then(|| self.rng.below(self.blobs.len()));
        let variant = self.rng.below(12);
        let (bytes, exp_parse, shadow): (Vec<u8>, Option<&str>, Option<Shadow>) = match (variant, own) {
            (0, Some(k)) => {
                let b = &self.blobs[k].bytes;
                // Cut inside the JSON, not in the padding of a larger buffer.
                let json_len = b.len() - b.iter().rev().take_while(|&&c| c == b' ').count();
                let cut = self.rng.below(json_len.max(1));
                (b[..cut].to_vec(), Some("truncated or corrupt"), None)
            }
            (1, _) => {
                let n = self.rng.below(64);
                ((0..n).map(|_| self.rng.next_u64() as u8).collect(), Some("truncated or corrupt"), None)
            }
            (2, _) => (self.foreign_blob.clone(), Some("state belongs to model"), None),
            (3, Some(k)) => {
                let t = String::from_utf8(self.blobs[k].bytes.clone()).unwrap();
                (t.replacen("\"version\":1", "\"version\":7", 1).into_bytes(), Some("version 7 is not"), None)
            }
            (4, Some(k)) => {
                let t = String::from_utf8(self.blobs[k].bytes.clone()).unwrap();
                (t.replacen("\"layer\":{", "\"layer\":{\"x\":[},", 1).into_bytes(), Some("truncated or corrupt"), None)
            }
            (5, Some(k)) => {
                // A well-formed blob claiming a state no FMU state can be in.
                let t = String::from_utf8(self.blobs[k].bytes.clone()).unwrap();
                let st = format!("\"state\":\"{}\"", self.blobs[k].shadow.st.name());
                (t.replacen(&st, "\"state\":\"Fatal\"", 1).into_bytes(), Some("Fatal"), None)
            }
            (6, _) => (b"{\"format\":\"dht-fmi-fmustate\",\"version\":1}".to_vec(), Some("truncated or corrupt"), None),
            (_, Some(k)) => (self.blobs[k].bytes.clone(), None, Some(self.blobs[k].shadow.clone())),
            (_, None) => (Vec::new(), Some("truncated or corrupt"), None),
        };
        let null_buf = self.rng.chance(0.04);
        let null_ptr = self.rng.chance(0.04);
        let (mut p, live) = match self.rng.below(6) {
            0 if !self.states.is_empty() => {
                let k = self.rng.below(self.states.len());
                (self.states[k].ptr, Some(k))
            }
            1 => (self.junk.as_mut_ptr().cast::<std::ffi::c_void>(), None),
            _ => (null_mut(), None),
        };
        let exp = self.illegal(f).unwrap_or_else(|| {
            if null_buf {
                refused("argument 'serializedState' is a null pointer")
            } else if null_ptr {
                refused("argument 'FMUstate' is a null pointer")
            } else if let Some(text) = exp_parse {
                refused(text)
            } else if !p.is_null() && live.is_none() {
                refused("not a live FMU state")
            } else {
                Exp::Ok
            }
        });
        let ok = matches!(exp, Exp::Ok);
        let bp: *const c_char = if null_buf { null() } else { bytes.as_ptr().cast() };
        let pp: *mut raw::fmi2FMUstate = if null_ptr { null_mut() } else { &mut p };
        let n = bytes.len();
        let got = self.call(
            f,
            format!("variant={variant} len={n} live={live:?} nulls={null_buf}/{null_ptr}"),
            exp,
            |s| unsafe { s.fns.deserialize(s.c(), bp, n, pp) },
        );
        if ok && got == OK {
            let shadow = shadow.unwrap();
            match live {
                Some(k) => self.states[k].shadow = shadow,
                None => self.states.push(LiveState { ptr: p, shadow }),
            }
        }
    }

    fn unsupported(&mut self) {
        let k = self.rng.below(4);
        let v = [self.l.vars[0].vr];
        let mut r = [0.0];
        let order = [1];
        let null_args = self.rng.chance(0.5);
        let f = [
            "fmi2GetDirectionalDerivative",
            "fmi2SetRealInputDerivatives",
            "fmi2GetRealOutputDerivatives",
            "fmi2CancelStep",
        ][k];
        // Not supported in any state: no call-sequence check, always the reason.
        self.call(f, format!("null_args={null_args}"), refused("not supported"), |s| unsafe {
            let (api, c) = (s.api(), s.c());
            let vp = if null_args { null() } else { v.as_ptr() };
            let rp = if null_args { null_mut() } else { r.as_mut_ptr() };
            match k {
                0 => (api.fmi2GetDirectionalDerivative)(c, vp, 1, vp, 1, rp, rp),
                1 => (api.fmi2SetRealInputDerivatives)(c, vp, 1, order.as_ptr(), rp),
                2 => (api.fmi2GetRealOutputDerivatives)(c, vp, 1, order.as_ptr(), rp),
                _ => (api.fmi2CancelStep)(c),
            }
        });
    }

    fn status(&mut self) {
        let k = self.rng.below(5);
        let kind = *self.rng.pick(&[0, 1, 2, 3, 2, -1, 99]);
        let null_val = self.rng.chance(0.1);
        let f = [
            "fmi2GetStatus",
            "fmi2GetRealStatus",
            "fmi2GetIntegerStatus",
            "fmi2GetBooleanStatus",
            "fmi2GetStringStatus",
        ][k];
        let exp = self.illegal(f).unwrap_or_else(|| {
            if null_val {
                return refused("argument 'value' is a null pointer");
            }
            match (k, kind) {
                (0, 0) | (4, 1) => Exp::Discard,
                (1, 2) | (3, 3) => Exp::Ok,
                _ => refused("is not defined for this function"),
            }
        });
        let ok = matches!(exp, Exp::Ok);
        let mut st = -7;
        let mut r = f64::NAN;
        let mut i = -7;
        let mut b = -7;
        let mut s_: *const c_char = null();
        let time = self.sh.time;
        self.call(f, format!("kind={kind} null_val={null_val}"), exp, |s| unsafe {
            let (api, c) = (s.api(), s.c());
            match k {
                0 => (api.fmi2GetStatus)(c, kind, if null_val { null_mut() } else { &mut st }),
                1 => (api.fmi2GetRealStatus)(c, kind, if null_val { null_mut() } else { &mut r }),
                2 => (api.fmi2GetIntegerStatus)(c, kind, if null_val { null_mut() } else { &mut i }),
                3 => (api.fmi2GetBooleanStatus)(c, kind, if null_val { null_mut() } else { &mut b }),
                _ => (api.fmi2GetStringStatus)(c, kind, if null_val { null_mut() } else { &mut s_ }),
            }
        });
        if ok && k == 1 && r.to_bits() != time.to_bits() {
            fail!(self, "fmi2LastSuccessfulTime {r:e} != shadow {time:e}");
        }
        if ok && k == 3 && b != 0 {
            fail!(self, "fmi2Terminated = {b}");
        }
    }

    /// Every function with a null component: fmi2Error (nothing to log to),
    /// and FreeInstance(NULL) is a no-op.
    fn null_component(&mut self) {
        self.calls += 1;
        let api = self.api();
        let c: raw::fmi2Component = null_mut();
        let mut p: raw::fmi2FMUstate = null_mut();
        let mut x = 0.0;
        let mut i = 0;
        let mut sz = 0usize;
        let vr = [self.l.vars[0].vr];
        let k = self.rng.below(16);
        self.note(format!("null component, function #{k}"));
        let got = unsafe {
            match k {
                0 => (api.fmi2SetDebugLogging)(c, 1, 0, null()),
                1 => (api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
                2 => (api.fmi2EnterInitializationMode)(c),
                3 => (api.fmi2ExitInitializationMode)(c),
                4 => (api.fmi2Terminate)(c),
                5 => (api.fmi2Reset)(c),
                6 => (api.fmi2GetReal)(c, vr.as_ptr(), 1, &mut x),
                7 => (api.fmi2SetInteger)(c, vr.as_ptr(), 1, &i),
                8 => (api.fmi2GetFMUstate)(c, &mut p),
                9 => (api.fmi2FreeFMUstate)(c, &mut p),
                10 => (api.fmi2SerializedFMUstateSize)(c, p, &mut sz),
                11 => (api.fmi2DoStep)(c, 0.0, 0.01, 0),
                12 => (api.fmi2GetStatus)(c, 0, &mut i),
                13 => (api.fmi2CancelStep)(c),
                14 => (api.fmi2GetRealStatus)(c, 2, &mut x),
                _ => {
                    (api.fmi2FreeInstance)(c);
                    ERROR
                }
            }
        };
        if got != ERROR {
            fail!(self, "call #{k} with a null component returned {got}");
        }
        if !self.inst().log().is_empty() {
            // The live instance must not have heard of it.
            let log = self.inst().take_log();
            fail!(self, "a null-component call logged into another instance: {log:?}");
        }
    }

    fn free_and_reinstantiate(&mut self) {
        self.calls += 1;
        // Sometimes give the states back first (FreeFMUstate is allowed even
        // in Fatal); the others go with the instance.
        if self.rng.chance(0.5) {
            while let Some(s) = self.states.pop() {
                let mut p = s.ptr;
                let got = unsafe { self.fns.free_fmu_state(self.c(), &mut p) };
                if got != OK || !p.is_null() {
                    fail!(self, "fmi2FreeFMUstate before fmi2FreeInstance returned {got}");
                }
            }
        }
        self.note(format!(
            "fmi2FreeInstance in {} with {} live states; fmi2Instantiate",
            self.sh.st.name(),
            self.states.len()
        ));
        self.inst = None;
        self.instantiate_good();
    }

    fn bad_instantiate(&mut self) {
        self.calls += 1;
        let api = self.api();
        let sink = Box::new(LogSink::new());
        let mut cb: CallbackFunctions = sink.callbacks();
        let guid = CString::new(self.l.guid.clone()).unwrap();
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let name = CString::new("bad").unwrap();
        let blank = CString::new("  ").unwrap();
        let k = self.rng.below(8);
        self.note(format!("bad fmi2Instantiate #{k}"));
        let (n, ty, g, cbp, text): (*const c_char, c_int, *const c_char, *const CallbackFunctions, Option<&str>) =
            match k {
                0 => (null(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), &cb, Some("'instanceName' is a null pointer")),
                1 => (blank.as_ptr(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), &cb, Some("'instanceName' is empty")),
                2 => (name.as_ptr(), raw::FMI2_MODEL_EXCHANGE, guid.as_ptr(), &cb, Some("supports Co-Simulation only")),
                3 => (name.as_ptr(), 7, guid.as_ptr(), &cb, Some("invalid value 7")),
                4 => (name.as_ptr(), raw::FMI2_CO_SIMULATION, null(), &cb, Some("'fmuGUID' is a null pointer")),
                5 => (name.as_ptr(), raw::FMI2_CO_SIMULATION, wrong.as_ptr(), &cb, Some("does not match the GUID")),
                6 => (name.as_ptr(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), null(), None),
                _ => {
                    cb.logger = None;
                    (name.as_ptr(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), &cb, None)
                }
            };
        let c = unsafe { (api.fmi2Instantiate)(n, ty, g, null(), cbp, 0, 0) };
        if !c.is_null() {
            unsafe { (api.fmi2FreeInstance)(c) };
            fail!(self, "bad fmi2Instantiate #{k} returned an instance");
        }
        let log = sink.take();
        match text {
            Some(t) => {
                if !log.iter().any(|r| {
                    r.status == Status::Error && r.message.starts_with("fmi2Instantiate: ") && r.message.contains(t)
                }) {
                    fail!(self, "bad fmi2Instantiate #{k}: expected a message with {t:?}, got {log:?}");
                }
            }
            None => {
                if !log.is_empty() {
                    fail!(self, "fmi2Instantiate without a logger logged {log:?}");
                }
            }
        }
    }
}

/// A serialized state of another FMU (foreign here).
fn foreign_blob(id: &str) -> Vec<u8> {
    let other = load(if id == PASSTHROUGH { PLANT } else { PASSTHROUGH });
    let mut inst = other.instantiate("foreign");
    inst.initialize(0.0, None).unwrap();
    let s = inst.get_fmu_state().unwrap();
    let b = inst.serialize_fmu_state(&s).unwrap();
    inst.free_fmu_state(s).unwrap();
    b
}

fn campaign(id: &'static str, version: FmiVersion) {
    let calls = env_u64("DHT_RANDOM_CALLS", 10_000);
    let base = env_u64("DHT_RANDOM_SEED", 0x00c0_ffee);
    // FMI 2.0: the seed of the FMU's name; FMI 3.0: of its name and "fmi3" (a stream of its own)
    let tag = if version == FmiVersion::V3 { format!("{id}fmi3") } else { id.to_string() };
    let seed = base ^ hash(&tag.bytes().map(u64::from).collect::<Vec<_>>());
    let l = load_as(id, version);
    let blob = foreign_blob(id);
    let mut c = Campaign::new(l, blob, seed);
    let t0 = std::time::Instant::now();
    while c.calls < calls {
        c.one();
    }
    // Leave nothing behind: states, then the instance.
    while let Some(s) = c.states.pop() {
        let mut p = s.ptr;
        assert_eq!(unsafe { c.fns.free_fmu_state(c.c(), &mut p) }, OK);
    }
    c.inst = None;
    assert!(host::stray_log_records().is_empty(), "log records with a wrong componentEnvironment");
    let per: Vec<String> = c
        .counts
        .iter()
        .map(|(f, n)| {
            format!(
                "{}: {}",
                f.trim_start_matches("fmi2"),
                n.iter().map(|x| x.to_string()).collect::<Vec<_>>().join("/")
            )
        })
        .collect();
    eprintln!(
        "{id} (FMI {version}): {} calls (seed {seed:#x}) in {:.2} s, {} instances; per function \
            ok/warning/discard/error/fatal: {}",
        c.calls,
        t0.elapsed().as_secs_f64(),
        c.n_instances,
        per.join(", ")
    );
    for f in &c.findings {
        eprintln!("{id}: state not serializable: {f}");
    }
}

crate::abi_tests! {
    random_calls_passthrough, fmi3_random_calls_passthrough => campaign(PASSTHROUGH);
    random_calls_plant, fmi3_random_calls_plant => campaign(PLANT);
    random_calls_coordinated_controller, fmi3_random_calls_coordinated_controller => campaign(COORDINATED);
    random_calls_baseline_controller, fmi3_random_calls_baseline_controller => campaign(BASELINE);
    random_calls_drive_cycle, fmi3_random_calls_drive_cycle => campaign(CYCLE);
}
