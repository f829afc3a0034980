//! One FMU instance: the model plus everything the layer keeps around it
//! (call-sequence state, time, logger, value-reference lookup). The C entry
//! points in [`crate::abi`] convert pointers to slices and call the safe
//! methods here.

use crate::ffi::*;
use crate::model::{EventLog, FmuModel};
use crate::state::{FmiFn, State};
use crate::variables::{Accessor, Causality, VarType, Variability, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};
use std::fmt;

/// Marks a live `Instance` (checked on every call to catch foreign or freed
/// component pointers early). An instance made through either interface
/// (fmi2Instantiate, fmi3InstantiateCoSimulation) is the same `Instance`;
/// its `abi` names the functions in its messages.
pub(crate) const INSTANCE_MAGIC: u64 = 0x4448_5446_4d49_3249;

/// The C interface an instance was made through: the function names its
/// messages use and how its logger is called.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Abi {
    Fmi2,
    Fmi3,
}

/// The host's logger of either interface.
#[derive(Clone, Copy)]
pub(crate) enum LogFn {
    /// fmi2CallbackLogger (printf-like, with the instance name).
    Fmi2(fmi2CallbackLogger),
    /// fmi3LogMessageCallback (a plain message, no instance name).
    Fmi3(crate::ffi3::fmi3LogMessageCallback),
}
/// Marks a live `Snapshot` (an fmi2FMUstate).
pub(crate) const SNAPSHOT_MAGIC: u64 = 0x4448_5446_4d49_3253;

/// Format name and version written at the start of a serialized FMU state.
pub const STATE_FORMAT: &str = "dht-fmi-fmustate";
pub const STATE_FORMAT_VERSION: u32 = 1;

/// The log categories of every FMU of the project, for modelDescription.xml:
/// (name, description).
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "Model events (state changes of the model during a step)"),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusError", "Messages with status fmi2Error or fmi2Fatal (always passed to the logger)"),
    ("logAll", "Every category, plus a trace of the FMI function calls"),
];

pub(crate) const CAT_EVENTS: u8 = 1;
pub(crate) const CAT_WARNING: u8 = 2;
pub(crate) const CAT_ERROR: u8 = 4;
pub(crate) const CAT_ALL: u8 = 8;
pub(crate) const CAT_EVERY: u8 = CAT_EVENTS | CAT_WARNING | CAT_ERROR | CAT_ALL;

/// Bit of a category name, `None` when unknown.
pub(crate) fn category_bit(name: &[u8]) -> Option<u8> {
    match name {
        b"logEvents" => Some(CAT_EVENTS),
        b"logStatusWarning" => Some(CAT_WARNING),
        b"logStatusError" => Some(CAT_ERROR),
        b"logAll" => Some(CAT_ALL),
        _ => None,
    }
}

/// Tolerance for comparing times near `t` [s]: `1e-9 * max(1, |t|)`.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Whether two communication points are the same (within
/// [`time_tolerance`] of the larger).
pub(crate) fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= time_tolerance(a.abs().max(b.abs()))
}

/// The host's logger with its environment and our copy of the instance
/// name.
pub(crate) struct Logger {
    func: LogFn,
    env: fmi2ComponentEnvironment,
    name: CString,
    /// Enabled categories (`CAT_*` bits); 0 = debug logging off.
    pub(crate) categories: u8,
}

impl Logger {
    pub(crate) fn new(func: LogFn, env: fmi2ComponentEnvironment, name: &CStr, logging_on: bool) -> Logger {
        Logger { func, env, name: name.to_owned(), categories: if logging_on { CAT_EVERY } else { 0 } }
    }

    /// Debug logging enabled for `cat` (`logAll` enables everything).
    #[inline]
    pub(crate) fn enabled(&self, cat: u8) -> bool {
        self.categories & (cat | CAT_ALL) != 0
    }

    /// Pass one message to the host. '%' is doubled because the logger is
    /// printf-like and the message is passed as its format; NUL bytes are
    /// replaced.
    pub(crate) fn emit(&self, status: fmi2Status, category: &CStr, msg: &str) {
        emit_raw(self.func, self.env, &self.name, status, category, msg);
    }

    /// Errors are always passed to the logger, whatever the debug settings.
    pub(crate) fn error(&self, msg: &str) {
        self.emit(FMI2_ERROR, c"logStatusError", msg);
    }

    pub(crate) fn fatal(&self, msg: &str) {
        self.emit(FMI2_FATAL, c"logStatusError", msg);
    }
}

pub(crate) fn emit_raw(
    func: LogFn,
    env: fmi2ComponentEnvironment,
    name: &CStr,
    status: fmi2Status,
    category: &CStr,
    msg: &str,
) {
    let mut buf = Vec::with_capacity(msg.len() + 8);
    for &b in msg.as_bytes() {
        match b {
            // the FMI 2.0 logger is printf-like; the FMI 3.0 one takes the text as it is
            b'%' if matches!(func, LogFn::Fmi2(_)) => buf.extend_from_slice(b"%%"),
            0 => buf.push(b'?'),
            _ => buf.push(b),
        }
    }
    buf.push(0);
    // SAFETY: `func` is the non-null logger given at instantiate; every
    // string is NUL-terminated and outlives the call; the FMI 2.0 message
    // contains no conversion specification, so no variadic argument is read.
    // fmi3Status has the values of fmi2Status for OK..Fatal.
    unsafe {
        match func {
            LogFn::Fmi2(f) => f(env, name.as_ptr(), status, category.as_ptr(), buf.as_ptr().cast()),
            LogFn::Fmi3(f) => f(env, status, category.as_ptr(), buf.as_ptr().cast()),
        }
    }
}

/// Model events forwarded to the logger under `logEvents`.
struct Events<'a> {
    log: &'a Logger,
    on: bool,
}

impl EventLog for Events<'_> {
    fn event(&mut self, msg: fmt::Arguments<'_>) {
        if self.on {
            let text = msg.to_string();
            self.log.emit(FMI2_OK, c"logEvents", &text);
        }
    }
}

/// Value reference -> index into `M::variables()`.
enum Lookup {
    /// `table[vr]`, `u32::MAX` for no variable (value references are small).
    Dense(Box<[u32]>),
    /// Sorted by value reference.
    Sorted(Box<[(u32, u32)]>),
}

impl Lookup {
    fn build<M>(vars: &[Variable<M>]) -> Result<Lookup, String> {
        let mut pairs: Vec<(u32, u32)> = vars.iter().enumerate().map(|(i, v)| (v.vr, i as u32)).collect();
        pairs.sort_unstable();
        for w in pairs.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(format!(
                    "value reference {} used by '{}' and '{}'",
                    w[0].0, vars[w[0].1 as usize].name, vars[w[1].1 as usize].name
                ));
            }
        }
        let max_vr = pairs.last().map_or(0, |p| p.0 as usize);
        if max_vr <= 4 * pairs.len() + 1024 {
            let mut table = vec![u32::MAX; max_vr + 1];
            for &(vr, i) in &pairs {
                table[vr as usize] = i;
            }
            Ok(Lookup::Dense(table.into_boxed_slice()))
        } else {
            Ok(Lookup::Sorted(pairs.into_boxed_slice()))
        }
    }

    #[inline]
    fn find(&self, vr: u32) -> Option<usize> {
        match self {
            Lookup::Dense(t) => match t.get(vr as usize) {
                Some(&i) if i != u32::MAX => Some(i as usize),
                _ => None,
            },
            Lookup::Sorted(p) => p.binary_search_by_key(&vr, |e| e.0).ok().map(|k| p[k].1 as usize),
        }
    }
}

/// A setter with what the fast path of fmi2Set* checks, precomputed: the
/// states in which the variable may be set (`State::bit` mask: every state
/// for inputs, Instantiated and InitializationMode for parameters (a
/// tunable one set in step mode takes the checked path, which checks it
/// with [`FmuModel::retune`]), none for outputs, locals and variables
/// without a setter), and the bounds clamped to the finite range, so that one pair of
/// comparisons tests "finite and inside the bounds" (NaN and the
/// infinities fail it, exactly the values the checked path refuses as not
/// finite or out of bounds; the checked path produces the message).
pub(crate) struct SetSlot<F> {
    set: Option<F>,
    states: u8,
    lo: f64,
    hi: f64,
}

impl<F: Copy> Clone for SetSlot<F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F: Copy> Copy for SetSlot<F> {}

impl<F> SetSlot<F> {
    const NONE: SetSlot<F> = SetSlot { set: None, states: 0, lo: -f64::MAX, hi: f64::MAX };

    fn new(set: Option<F>, states: u8, min: Option<f64>, max: Option<f64>) -> SetSlot<F> {
        let states = if set.is_some() { states } else { 0 };
        // f64::max/min return the other operand for NaN: a NaN bound (which
        // the checked path's `x < min` / `x > max` never trips) is no bound.
        let lo = min.unwrap_or(f64::NEG_INFINITY).max(-f64::MAX);
        let hi = max.unwrap_or(f64::INFINITY).min(f64::MAX);
        SetSlot { set, states, lo, hi }
    }

    /// May the value x be set in the state with bit `state`, and is it
    /// finite and inside the bounds? Everything the checked path tests.
    #[inline(always)]
    fn accepts(&self, state: u8, x: f64) -> bool {
        (self.states & state != 0) & (x >= self.lo) & (x <= self.hi)
    }

    /// The setter of a slot that [`SetSlot::accepts`] a value.
    #[inline(always)]
    fn setter(&self) -> &F {
        // SAFETY: `states` is non-zero only when `set` is Some (`new`), and
        // `accepts` (called before) requires a non-zero `states`.
        unsafe { self.set.as_ref().unwrap_unchecked() }
    }
}

/// Value reference -> getter / setter tables for the fast paths of
/// fmi2Get* and fmi2Set*: one indexed load and one call per value. A value
/// reference the tables do not cover (other type, not settable now, out of
/// bounds, or a model whose value references are too sparse for dense
/// tables) sends the whole call to the checked path, which reports the
/// error exactly as before.
pub(crate) struct FastPath<M> {
    real: Tables<M, f64>,
    int: Tables<M, i32>,
    boolean: Tables<M, bool>,
}

/// The fast-path getters and setters of one value type, indexed by value
/// reference (`None` / [`SetSlot::NONE`] where no variable of the type is).
pub(crate) struct Tables<M, T> {
    get: Box<[Getter<M, T>]>,
    set: Box<[Setter<M, T>]>,
}

impl<M, T> Tables<M, T> {
    fn new(n: usize) -> Tables<M, T> {
        Tables { get: vec![None; n].into_boxed_slice(), set: vec![SetSlot::NONE; n].into_boxed_slice() }
    }

    fn insert(&mut self, vr: usize, get: GetFn<M, T>, set: Setter<M, T>) {
        self.get[vr] = Some(get);
        self.set[vr] = set;
    }
}

/// The getter of a variable of type `T` in the variable table.
pub(crate) type GetFn<M, T> = fn(&M) -> T;
/// The setter of a variable of type `T` in the variable table.
pub(crate) type SetFn<M, T> = fn(&mut M, T);
/// A variable's getter and, when it has one, its setter.
pub(crate) type Access<M, T> = (GetFn<M, T>, Option<SetFn<M, T>>);
/// A fast-path getter entry (`None`: no variable of the type).
pub(crate) type Getter<M, T> = Option<GetFn<M, T>>;
/// A fast-path setter entry.
pub(crate) type Setter<M, T> = SetSlot<SetFn<M, T>>;

impl<M> FastPath<M> {
    fn build(vars: &[Variable<M>], lookup: &Lookup) -> FastPath<M> {
        let n = match lookup {
            Lookup::Dense(t) => t.len(),
            Lookup::Sorted(_) => 0,
        };
        let mut f = FastPath { real: Tables::new(n), int: Tables::new(n), boolean: Tables::new(n) };
        if n == 0 {
            return f;
        }
        for v in vars {
            let i = v.vr as usize;
            let before_init = State::Instantiated.bit() | State::InitializationMode.bit();
            let every = State::ALL.iter().fold(0, |m, s| m | s.bit());
            let states = match v.causality {
                Causality::Input => every,
                // tunable ones in step mode: the checked path (retune)
                Causality::Parameter => before_init,
                Causality::Output | Causality::Local => 0,
            };
            let (min, max) = (v.min, v.max);
            match v.access {
                Accessor::Real { get, set } => f.real.insert(i, get, SetSlot::new(set, states, min, max)),
                Accessor::Integer { get, set } => f.int.insert(i, get, SetSlot::new(set, states, min, max)),
                // the checked path tests no bounds for Booleans
                Accessor::Boolean { get, set } => f.boolean.insert(i, get, SetSlot::new(set, states, None, None)),
                // Strings always take the checked path
                Accessor::String { .. } => {}
            }
        }
        f
    }
}

/// A value type of fmi2Get*/fmi2Set* (Real, Integer, Boolean): its C type,
/// the FMI functions and the type name its messages name, its accessor in
/// the variable table and its tables in [`FastPath`]. [`Instance::get`] and
/// [`Instance::set`] are written once over it and monomorphized per type.
pub(crate) trait Scalar: Copy + 'static {
    /// The C type of the value arrays (fmi2Real, fmi2Integer, fmi2Boolean).
    type C: Copy;
    /// The FMI functions that get and set values of the type
    /// (fmi2GetReal, fmi2SetReal, ...), named in the messages.
    const GET: FmiFn;
    const SET: FmiFn;
    /// The FMI type name ("... is the Integer variable 'x', not a Real").
    const NAME: &'static str;
    /// Getter and setter of a variable of this type, `None` for a variable
    /// of another type.
    fn access<M>(a: &Accessor<M>) -> Option<Access<M, Self>>;
    /// The fast-path tables of the type.
    fn tables<M>(f: &FastPath<M>) -> &Tables<M, Self>;
    /// A model value as the host receives it.
    fn to_c(self) -> Self::C;
    /// A value from the host as the model's setter takes it.
    fn from_c(x: Self::C) -> Self;
    /// The value the checked path of fmi2Set* tests for finiteness and
    /// against the bounds; `None` for Booleans, which have neither.
    fn bound_value(x: Self::C) -> Option<f64>;

    /// May the fast path set `x` through slot `s` in the state with bit
    /// `state`? [`SetSlot::accepts`] for a value with bounds; for a
    /// Boolean only the states are tested.
    #[inline(always)]
    fn fast_accepts<F>(s: &SetSlot<F>, state: u8, x: Self::C) -> bool {
        match Self::bound_value(x) {
            Some(v) => s.accepts(state, v),
            None => s.states & state != 0,
        }
    }
}

impl Scalar for f64 {
    type C = fmi2Real;
    const GET: FmiFn = FmiFn::GetReal;
    const SET: FmiFn = FmiFn::SetReal;
    const NAME: &'static str = "Real";
    #[inline(always)]
    fn access<M>(a: &Accessor<M>) -> Option<Access<M, f64>> {
        match *a {
            Accessor::Real { get, set } => Some((get, set)),
            _ => None,
        }
    }
    #[inline(always)]
    fn tables<M>(f: &FastPath<M>) -> &Tables<M, f64> {
        &f.real
    }
    #[inline(always)]
    fn to_c(self) -> fmi2Real {
        self
    }
    #[inline(always)]
    fn from_c(x: fmi2Real) -> f64 {
        x
    }
    #[inline(always)]
    fn bound_value(x: fmi2Real) -> Option<f64> {
        Some(x)
    }
}

impl Scalar for i32 {
    type C = fmi2Integer;
    const GET: FmiFn = FmiFn::GetInteger;
    const SET: FmiFn = FmiFn::SetInteger;
    const NAME: &'static str = "Integer";
    #[inline(always)]
    fn access<M>(a: &Accessor<M>) -> Option<Access<M, i32>> {
        match *a {
            Accessor::Integer { get, set } => Some((get, set)),
            _ => None,
        }
    }
    #[inline(always)]
    fn tables<M>(f: &FastPath<M>) -> &Tables<M, i32> {
        &f.int
    }
    #[inline(always)]
    fn to_c(self) -> fmi2Integer {
        self
    }
    #[inline(always)]
    fn from_c(x: fmi2Integer) -> i32 {
        x
    }
    /// Always finite: only the bounds can refuse an Integer.
    #[inline(always)]
    fn bound_value(x: fmi2Integer) -> Option<f64> {
        Some(x as f64)
    }
}

impl Scalar for bool {
    type C = fmi2Boolean;
    const GET: FmiFn = FmiFn::GetBoolean;
    const SET: FmiFn = FmiFn::SetBoolean;
    const NAME: &'static str = "Boolean";
    #[inline(always)]
    fn access<M>(a: &Accessor<M>) -> Option<Access<M, bool>> {
        match *a {
            Accessor::Boolean { get, set } => Some((get, set)),
            _ => None,
        }
    }
    #[inline(always)]
    fn tables<M>(f: &FastPath<M>) -> &Tables<M, bool> {
        &f.boolean
    }
    #[inline(always)]
    fn to_c(self) -> fmi2Boolean {
        if self {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        }
    }
    /// Any value other than fmi2False is true.
    #[inline(always)]
    fn from_c(x: fmi2Boolean) -> bool {
        x != FMI2_FALSE
    }
    #[inline(always)]
    fn bound_value(_: fmi2Boolean) -> Option<f64> {
        None
    }
}

/// The layer's own part of the instance state (saved with FMU states).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub(crate) struct Layer {
    pub(crate) state: State,
    /// Where the last step ended (or the start time) [s].
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
}

impl Layer {
    fn new() -> Layer {
        Layer { state: State::Instantiated, time: 0.0, start_time: 0.0, stop_time: None }
    }
}

/// An fmi2FMUstate: a copy of the model and of the layer state.
#[repr(C)]
pub(crate) struct Snapshot<M> {
    pub(crate) magic: u64,
    /// GUID of the model that made it (checked before use).
    pub(crate) guid: &'static str,
    pub(crate) layer: Layer,
    pub(crate) model: M,
}

#[derive(Serialize)]
struct BlobOut<'a, M> {
    format: &'static str,
    version: u32,
    model_identifier: &'static str,
    guid: &'static str,
    layer: Layer,
    model: &'a M,
}

#[derive(Deserialize)]
struct BlobHeader {
    format: String,
    version: u32,
    model_identifier: String,
    guid: String,
}

#[derive(Deserialize)]
struct BlobBody<M> {
    layer: Layer,
    model: M,
}

/// The `fmi2Component` behind the C API.
#[repr(C)]
pub struct Instance<M: FmuModel> {
    pub(crate) magic: u64,
    /// The interface the instance was made through (its messages name its functions).
    pub(crate) abi: Abi,
    /// FMI 3.0: the current Get/SetInteger call is fmi3GetInt64 /
    /// fmi3SetInt64 (the Enumeration variables), which its messages name.
    pub(crate) int64: bool,
    pub(crate) layer: Layer,
    pub(crate) log: Logger,
    lookup: Lookup,
    fast: FastPath<M>,
    pub(crate) model: M,
    /// Addresses of the live FMU states this instance made
    /// (fmi2GetFMUstate, fmi2DeSerializeFMUstate). An fmi2FMUstate is
    /// accepted only when it is in this list, so a freed, foreign or
    /// garbage pointer is refused without being dereferenced; the states
    /// still alive at fmi2FreeInstance are freed with the instance.
    snapshots: Vec<usize>,
    /// The FMU's resources folder, from fmuResourceLocation (`None` when
    /// the master gave none or not a `file:` URI); passed to
    /// [`FmuModel::load_resources`].
    pub(crate) resources: Option<std::path::PathBuf>,
    /// The texts the last fmi2GetString returned (valid until the next
    /// fmi2GetString or fmi2FreeInstance, as FMI 2.0 allows).
    strings: Vec<CString>,
}

impl<M: FmuModel> Drop for Instance<M> {
    fn drop(&mut self) {
        for addr in std::mem::take(&mut self.snapshots) {
            let p = addr as *mut Snapshot<M>;
            // SAFETY: every address in the list came from Box::into_raw of
            // a Snapshot<M> and was removed from the list when freed.
            unsafe {
                (*p).magic = 0;
                drop(Box::from_raw(p));
            }
        }
    }
}

impl<M: FmuModel> Instance<M> {
    pub(crate) fn new(log: Logger) -> Result<Box<Instance<M>>, (Logger, String)> {
        let lookup = match Lookup::build(M::variables()) {
            Ok(l) => l,
            Err(e) => return Err((log, e)),
        };
        let fast = FastPath::build(M::variables(), &lookup);
        Ok(Box::new(Instance {
            magic: INSTANCE_MAGIC,
            abi: Abi::Fmi2,
            int64: false,
            layer: Layer::new(),
            log,
            lookup,
            fast,
            model: M::default(),
            snapshots: Vec::new(),
            resources: None,
            strings: Vec::new(),
        }))
    }

    /// Take ownership of a new FMU state; returns the fmi2FMUstate.
    pub(crate) fn adopt(&mut self, s: Snapshot<M>) -> *mut Snapshot<M> {
        let p = Box::into_raw(Box::new(s));
        self.snapshots.push(p as usize);
        p
    }

    /// Whether `p` is a live FMU state of this instance.
    pub(crate) fn owns(&self, p: *const Snapshot<M>) -> bool {
        self.snapshots.contains(&(p as usize))
    }

    /// Free a live FMU state of this instance (`owns(p)` must hold).
    pub(crate) fn release(&mut self, p: *mut Snapshot<M>) {
        if let Some(k) = self.snapshots.iter().position(|&a| a == p as usize) {
            self.snapshots.swap_remove(k);
            // SAFETY: the address was in the list, so it is a live box.
            unsafe {
                (*p).magic = 0;
                drop(Box::from_raw(p));
            }
        }
    }

    pub fn state(&self) -> State {
        self.layer.state
    }

    /// The C name of `f` in the instance's interface ("fmi2GetReal" or
    /// "fmi3GetFloat64").
    pub(crate) fn fn_name(&self, f: FmiFn) -> &'static str {
        match (self.abi, f) {
            (Abi::Fmi2, _) => f.name(),
            (Abi::Fmi3, FmiFn::GetInteger) if self.int64 => "fmi3GetInt64",
            (Abi::Fmi3, FmiFn::SetInteger) if self.int64 => "fmi3SetInt64",
            (Abi::Fmi3, _) => f.name3(),
        }
    }

    /// FMI 3.0 access of Integer variables by kind: fmi3Get/SetInt32 reads
    /// and writes the Int32 ones, fmi3Get/SetInt64 the Enumeration ones
    /// ([`crate::xml3::is_enumeration3`]). The refusal of the first
    /// Integer variable of the other kind in `vrs`, if any (unknown value
    /// references and other types are left to [`Instance::get`] and
    /// [`Instance::set`]).
    pub(crate) fn integer_kind_refusal(&self, f: FmiFn, vrs: &[u32], enumeration: bool) -> Option<fmi2Status> {
        let v = vrs
            .iter()
            .filter_map(|&vr| self.var(vr))
            .find(|v| v.var_type() == VarType::Integer && crate::xml3::is_enumeration3(v) != enumeration)?;
        Some(if enumeration {
            self.fail(
                f,
                format_args!(
                    "value reference {} is the Int32 variable '{}', not an Enumeration (use \
                fmi3GetInt32 / fmi3SetInt32)",
                    v.vr, v.name
                ),
            )
        } else {
            self.fail(
                f,
                format_args!(
                    "value reference {} is the Enumeration variable '{}', not an Int32 (use \
                fmi3GetInt64 / fmi3SetInt64)",
                    v.vr, v.name
                ),
            )
        })
    }

    /// Log `"<function>: <message>"` as an error and return fmi2Error.
    #[cold]
    pub(crate) fn fail(&self, f: FmiFn, msg: fmt::Arguments<'_>) -> fmi2Status {
        self.log.error(&format!("{}: {}", self.fn_name(f), msg));
        FMI2_ERROR
    }

    /// Like [`Instance::fail`], and the instance goes to the error state.
    #[cold]
    fn fail_to_error(&mut self, f: FmiFn, msg: fmt::Arguments<'_>) -> fmi2Status {
        self.layer.state = State::Error;
        self.fail(f, msg)
    }

    #[cold]
    pub(crate) fn illegal_call(&self, f: FmiFn) -> fmi2Status {
        self.fail(f, format_args!("illegal call sequence in state {}", self.layer.state))
    }

    #[inline]
    pub(crate) fn trace(&self, f: FmiFn) {
        if self.log.categories & CAT_ALL != 0 {
            self.log.emit(FMI2_OK, c"logAll", self.fn_name(f));
        }
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, bits: u8) {
        if on {
            self.log.categories |= bits;
        } else {
            self.log.categories &= !bits;
        }
    }

    pub(crate) fn setup_experiment(&mut self, start: f64, stop_defined: bool, stop: f64) -> fmi2Status {
        let f = FmiFn::SetupExperiment;
        if !start.is_finite() {
            return self.fail(f, format_args!("startTime {start} is not finite"));
        }
        if stop_defined && !(stop.is_finite() && stop >= start) {
            return self.fail(f, format_args!("stopTime {stop} must be finite and not before startTime {start}"));
        }
        self.layer.start_time = start;
        self.layer.time = start;
        self.layer.stop_time = if stop_defined { Some(stop) } else { None };
        FMI2_OK
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> fmi2Status {
        self.layer.state = State::InitializationMode;
        FMI2_OK
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> fmi2Status {
        let start = self.layer.start_time;
        let mut ev = Events { log: &self.log, on: self.log.enabled(CAT_EVENTS) };
        let resources = self.resources.as_deref();
        match self.model.load_resources(resources, &mut ev).and_then(|()| self.model.initialize(start, &mut ev)) {
            Ok(()) => {
                self.layer.time = start;
                self.layer.state = State::StepComplete;
                FMI2_OK
            }
            Err(msg) => self.fail_to_error(FmiFn::ExitInitializationMode, format_args!("{msg}")),
        }
    }

    pub(crate) fn terminate(&mut self) -> fmi2Status {
        self.layer.state = State::Terminated;
        FMI2_OK
    }

    pub(crate) fn reset(&mut self) -> fmi2Status {
        self.model = M::default();
        self.layer = Layer::new();
        FMI2_OK
    }

    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        let f = FmiFn::DoStep;
        if !t.is_finite() {
            return self.fail(f, format_args!("currentCommunicationPoint {t} is not finite"));
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(f, format_args!("communicationStepSize {h} must be finite and greater than 0"));
        }
        if !same_time(t, self.layer.time) {
            return self.fail(
                f,
                format_args!("currentCommunicationPoint {t} differs from the end of the last step {}", self.layer.time),
            );
        }
        let end = t + h;
        if !(end > t && end.is_finite()) {
            // At a large time a small step is absorbed by rounding (the
            // model would integrate while the time stands still); a huge
            // one overflows to infinity (which compares "equal" to any stop
            // time within the relative tolerance).
            return self.fail(
                f,
                format_args!(
                    "communicationStepSize {h} does not advance the time from {t} to a finite \
                     later time (t + h = {end})"
                ),
            );
        }
        if let Some(stop) = self.layer.stop_time {
            if end > stop && !same_time(end, stop) {
                return self.fail(f, format_args!("step from {t} to {end} ends after the stop time {stop}"));
            }
        }
        let mut ev = Events { log: &self.log, on: self.log.enabled(CAT_EVENTS) };
        match self.model.do_step(t, h, &mut ev) {
            Ok(()) => {
                self.layer.time = end;
                FMI2_OK
            }
            Err(msg) => self.fail_to_error(f, format_args!("step from {t} with size {h} failed: {msg}")),
        }
    }

    #[inline]
    fn var(&self, vr: u32) -> Option<&'static Variable<M>> {
        self.lookup.find(vr).map(|i| &M::variables()[i])
    }

    #[cold]
    fn unknown_vr(&self, f: FmiFn, vr: u32) -> fmi2Status {
        self.fail(f, format_args!("unknown value reference {vr}"))
    }

    #[cold]
    fn wrong_type(&self, f: FmiFn, v: &Variable<M>, wanted: &str) -> fmi2Status {
        self.fail(
            f,
            format_args!("value reference {} is the {:?} variable '{}', not a {wanted}", v.vr, v.var_type(), v.name),
        )
    }

    /// fmi2GetReal/Integer/Boolean. Fast path: one table lookup and one
    /// getter call per value; a value reference the table does not cover
    /// sends the whole call to the checked path, which reports the error.
    #[inline]
    pub(crate) fn get<T: Scalar>(&self, vrs: &[u32], out: &mut [T::C]) -> fmi2Status {
        let t = &T::tables(&self.fast).get;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            match t.get(vr as usize) {
                Some(&Some(g)) => *o = T::to_c(g(&self.model)),
                _ => return self.get_checked::<T>(vrs, out),
            }
        }
        FMI2_OK
    }

    #[cold]
    #[inline(never)]
    fn get_checked<T: Scalar>(&self, vrs: &[u32], out: &mut [T::C]) -> fmi2Status {
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            match self.var(vr) {
                Some(v) => match T::access(&v.access) {
                    Some((get, _)) => *o = T::to_c(get(&self.model)),
                    None => return self.wrong_type(T::GET, v, T::NAME),
                },
                None => return self.unknown_vr(T::GET, vr),
            }
        }
        FMI2_OK
    }

    /// fmi2GetString: the texts stay owned by the instance until the next
    /// fmi2GetString (a text holding a NUL byte is cut there).
    pub(crate) fn get_strings(&mut self, vrs: &[u32]) -> Result<&[CString], fmi2Status> {
        let f = FmiFn::GetString;
        let mut out = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let Some(v) = self.var(vr) else { return Err(self.unknown_vr(f, vr)) };
            let Accessor::String { get, .. } = v.access else { return Err(self.wrong_type(f, v, "String")) };
            let text = get(&self.model);
            let text = text.split('\0').next().unwrap_or("");
            out.push(CString::new(text).expect("no NUL byte left"));
        }
        self.strings = out;
        Ok(&self.strings)
    }

    /// fmi2SetString with the texts already read from the C strings
    /// (`Err(message)` for one that could not be read): every value is
    /// checked before any is set.
    pub(crate) fn set_strings(&mut self, vrs: &[u32], vals: &[Result<&str, String>]) -> fmi2Status {
        let f = FmiFn::SetString;
        for (&vr, x) in vrs.iter().zip(vals) {
            let Some(v) = self.var(vr) else { return self.unknown_vr(f, vr) };
            if !matches!(v.access, Accessor::String { .. }) {
                return self.wrong_type(f, v, "String");
            }
            if let Err(s) = self.check_settable(f, v) {
                return s;
            }
            if let Err(e) = x {
                return self.fail(f, format_args!("value for '{}' (value reference {}): {e}", v.name, v.vr));
            }
        }
        for (&vr, x) in vrs.iter().zip(vals) {
            if let (Some(v), Ok(text)) = (self.var(vr), x) {
                if let Accessor::String { set: Some(set), .. } = v.access {
                    set(&mut self.model, text);
                }
            }
        }
        FMI2_OK
    }

    /// May variable `v` be set now? Checks causality and variability against
    /// the state (the function mask has already been checked).
    fn check_settable(&self, f: FmiFn, v: &Variable<M>) -> Result<(), fmi2Status> {
        let state = self.layer.state;
        let ok = match v.causality {
            Causality::Input => true,
            Causality::Parameter => {
                v.variability == Variability::Tunable
                    || matches!(state, State::Instantiated | State::InitializationMode)
            }
            Causality::Output | Causality::Local => false,
        };
        if ok && v.is_settable() {
            return Ok(());
        }
        let what = match (v.causality, v.variability) {
            (Causality::Parameter, Variability::Fixed) => "a fixed parameter",
            (Causality::Parameter, _) => "a parameter",
            (Causality::Input, _) => "an input",
            (Causality::Output, _) => "an output",
            (Causality::Local, _) => "a local variable",
        };
        Err(self.fail(
            f,
            format_args!(
                "variable '{}' (value reference {}) is {what} and cannot be set in state {state}",
                v.name, v.vr
            ),
        ))
    }

    fn check_bounds(&self, f: FmiFn, v: &Variable<M>, x: f64) -> Result<(), fmi2Status> {
        if let Some(min) = v.min {
            if x < min {
                return Err(self.fail(
                    f,
                    format_args!("value {x} for '{}' (value reference {}) is below its minimum {min}", v.name, v.vr),
                ));
            }
        }
        if let Some(max) = v.max {
            if x > max {
                return Err(self.fail(
                    f,
                    format_args!("value {x} for '{}' (value reference {}) is above its maximum {max}", v.name, v.vr),
                ));
            }
        }
        Ok(())
    }

    /// fmi2SetReal/Integer/Boolean. Fast path: every value reference known,
    /// of this type, settable now, the value finite and inside its bounds;
    /// otherwise the checked path.
    #[inline]
    pub(crate) fn set<T: Scalar>(&mut self, vrs: &[u32], vals: &[T::C]) -> fmi2Status {
        let state = self.layer.state.bit();
        let t = &T::tables(&self.fast).set;
        for (&vr, &x) in vrs.iter().zip(vals) {
            match t.get(vr as usize) {
                Some(s) if T::fast_accepts(s, state, x) => {}
                _ => return self.set_checked::<T>(vrs, vals),
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            // SAFETY: the loop above found every value reference in the table
            // with a non-zero `states`, so with a setter.
            let s = unsafe { t.get_unchecked(vr as usize) };
            (s.setter())(&mut self.model, T::from_c(x));
        }
        FMI2_OK
    }

    /// Validate every value first, then apply all: a refused call changes
    /// nothing.
    #[cold]
    #[inline(never)]
    fn set_checked<T: Scalar>(&mut self, vrs: &[u32], vals: &[T::C]) -> fmi2Status {
        let f = T::SET;
        for (&vr, &x) in vrs.iter().zip(vals) {
            let Some(v) = self.var(vr) else { return self.unknown_vr(f, vr) };
            if T::access(&v.access).is_none() {
                return self.wrong_type(f, v, T::NAME);
            }
            if let Err(s) = self.check_settable(f, v) {
                return s;
            }
            if let Some(x) = T::bound_value(x) {
                if !x.is_finite() {
                    return self
                        .fail(f, format_args!("value {x} for '{}' (value reference {}) is not finite", v.name, v.vr));
                }
                if let Err(s) = self.check_bounds(f, v, x) {
                    return s;
                }
            }
        }
        let retune = self.layer.state == State::StepComplete
            && vrs.iter().any(|&vr| {
                self.var(vr)
                    .is_some_and(|v| v.causality == Causality::Parameter && v.variability == Variability::Tunable)
            });
        if retune {
            // checked on a copy: a refused value changes nothing
            let mut m = self.model.clone();
            for (&vr, &x) in vrs.iter().zip(vals) {
                if let Some((_, Some(set))) = self.var(vr).and_then(|v| T::access(&v.access)) {
                    set(&mut m, T::from_c(x));
                }
            }
            let mut ev = Events { log: &self.log, on: self.log.enabled(CAT_EVENTS) };
            if let Err(msg) = m.retune(&mut ev) {
                return self.fail(f, format_args!("tunable parameter refused at t = {}: {msg}", self.layer.time));
            }
            self.model = m;
            return FMI2_OK;
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            if let Some((_, Some(set))) = self.var(vr).and_then(|v| T::access(&v.access)) {
                set(&mut self.model, T::from_c(x));
            }
        }
        FMI2_OK
    }

    pub(crate) fn snapshot(&self) -> Snapshot<M> {
        Snapshot { magic: SNAPSHOT_MAGIC, guid: M::GUID, layer: self.layer, model: self.model.clone() }
    }

    pub(crate) fn restore(&mut self, s: &Snapshot<M>) {
        self.layer = s.layer;
        self.model.clone_from(&s.model);
    }

    pub(crate) fn serialize(s: &Snapshot<M>) -> Result<Vec<u8>, String> {
        let blob = BlobOut {
            format: STATE_FORMAT,
            version: STATE_FORMAT_VERSION,
            model_identifier: M::MODEL_IDENTIFIER,
            guid: M::GUID,
            layer: s.layer,
            model: &s.model,
        };
        let bytes = serde_json::to_vec(&blob).map_err(|e| format!("cannot serialize the model state: {e}"))?;
        // serde_json writes NaN and infinities as `null`, which does not read
        // back: refuse such a state instead of handing out a blob that
        // fmi2DeSerializeFMUstate would reject.
        if let Err(e) = Self::deserialize(&bytes) {
            return Err(format!(
                "the model state holds a non-finite Real (NaN or infinity), which the serialized \
                 format cannot carry ({e})"
            ));
        }
        Ok(bytes)
    }

    pub(crate) fn deserialize(bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let header: BlobHeader = serde_json::from_slice(bytes)
            .map_err(|e| format!("not a serialized FMU state of this layer (truncated or corrupt: {e})"))?;
        if header.format != STATE_FORMAT || header.version != STATE_FORMAT_VERSION {
            return Err(format!(
                "state format '{}' version {} is not '{STATE_FORMAT}' version {STATE_FORMAT_VERSION}",
                header.format, header.version
            ));
        }
        if header.guid != M::GUID || header.model_identifier != M::MODEL_IDENTIFIER {
            return Err(format!(
                "state belongs to model '{}' (GUID {}), this is '{}' (GUID {})",
                header.model_identifier,
                header.guid,
                M::MODEL_IDENTIFIER,
                M::GUID
            ));
        }
        let body: BlobBody<M> =
            serde_json::from_slice(bytes).map_err(|e| format!("corrupt serialized FMU state: {e}"))?;
        // Only states an instance can be in when fmi2GetFMUstate is allowed.
        if body.layer.state == State::Fatal {
            return Err("corrupt serialized FMU state: it claims the state Fatal, which no FMU state \
                        can be taken in"
                .into());
        }
        if let Some(stop) = body.layer.stop_time {
            if stop < body.layer.start_time {
                return Err(format!(
                    "corrupt serialized FMU state: stop time {stop} is before the start time {}",
                    body.layer.start_time
                ));
            }
        }
        Ok(Snapshot { magic: SNAPSHOT_MAGIC, guid: M::GUID, layer: body.layer, model: body.model })
    }
}
