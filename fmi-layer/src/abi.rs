//! The generic bodies of the 34 `fmi2*` functions. [`crate::export_fmu!`]
//! emits thin `extern "C"` wrappers that call these with the model type.
//!
//! Every function checks the component pointer, the call sequence (see
//! [`crate::state`]) and its pointer arguments, runs under
//! `catch_unwind` (a panic logs "internal error in fmi2X: ..." and makes
//! the instance `Fatal`), and logs a message naming itself before it
//! returns fmi2Error.
//!
//! # Safety
//! All functions take the raw pointers of the C interface. The caller (the
//! FMI host) must pass pointers that satisfy the FMI 2.0 standard: a
//! component returned by `fmi2Instantiate` and not yet freed, arrays of at
//! least `nvr` elements, NUL-terminated strings. Null pointers and unknown
//! component pointers are detected and refused, anything else invalid is
//! undefined behaviour as in every C FMU.

#![allow(clippy::missing_safety_doc)]

use crate::ffi::*;
use crate::instance::{
    category_bit, emit_raw, Instance, LogFn, Logger, Scalar, Snapshot, CAT_EVERY, CAT_WARNING, INSTANCE_MAGIC,
    SNAPSHOT_MAGIC,
};
use crate::model::FmuModel;
use crate::resources::resource_dir;
use crate::state::{FmiFn, State};
use std::any::Any;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// The instance behind `c`, if `c` is non-null and carries the instance
/// marker.
#[inline]
pub(crate) unsafe fn instance_ptr<M: FmuModel>(c: fmi2Component) -> Option<*mut Instance<M>> {
    let p = c as *mut Instance<M>;
    if p.is_null() || (*p).magic != INSTANCE_MAGIC {
        None
    } else {
        Some(p)
    }
}

fn panic_message(payload: &(dyn Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&'static str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.as_str()
    } else {
        "panic with a non-string payload"
    }
}

#[cold]
unsafe fn on_panic<M: FmuModel>(p: *mut Instance<M>, f: FmiFn, payload: Box<dyn Any + Send>) -> fmi2Status {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let inst = &mut *p;
        inst.layer.state = State::Fatal;
        inst.log.fatal(&format!("internal error in {}: {}", inst.fn_name(f), panic_message(&*payload)));
        drop(payload);
    }));
    FMI2_FATAL
}

/// Run `body` on the live instance `p` under `catch_unwind`: a panic logs
/// "internal error in fmi2X: ..." and makes the instance `Fatal`.
#[inline]
pub(crate) unsafe fn guarded<M: FmuModel>(
    p: *mut Instance<M>,
    f: FmiFn,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    match catch_unwind(AssertUnwindSafe(|| body(&mut *p))) {
        Ok(s) => s,
        Err(payload) => on_panic(p, f, payload),
    }
}

/// Check the component and the call sequence, then run `body` under
/// `catch_unwind`.
#[inline]
pub(crate) unsafe fn with_instance<M: FmuModel>(
    c: fmi2Component,
    f: FmiFn,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    let Some(p) = instance_ptr::<M>(c) else { return FMI2_ERROR };
    guarded(p, f, |inst| {
        if !f.allowed_in(inst.layer.state) {
            return inst.illegal_call(f);
        }
        inst.trace(f);
        body(inst)
    })
}

#[inline]
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 {
        &[]
    } else {
        std::slice::from_raw_parts(p, n)
    }
}

#[inline]
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 {
        &mut []
    } else {
        std::slice::from_raw_parts_mut(p, n)
    }
}

#[cold]
pub(crate) fn null_arg<M: FmuModel>(inst: &Instance<M>, f: FmiFn, arg: &str) -> fmi2Status {
    inst.fail(f, format_args!("argument '{arg}' is a null pointer"))
}

/// The serialized form of the live FMU state `s` of `inst`; a refusal is
/// logged and its status returned.
unsafe fn serialized<M: FmuModel>(inst: &Instance<M>, f: FmiFn, s: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
    let p = snapshot_ptr(inst, f, s)?;
    Instance::<M>::serialize(&*p).map_err(|e| inst.fail(f, format_args!("{e}")))
}

/// The snapshot behind an fmi2FMUstate, if it is a live state made by
/// this instance. Membership is checked before the pointer is read, so a
/// freed, foreign or garbage pointer is refused without being dereferenced.
unsafe fn snapshot_ptr<M: FmuModel>(
    inst: &Instance<M>,
    f: FmiFn,
    s: fmi2FMUstate,
) -> Result<*mut Snapshot<M>, fmi2Status> {
    let p = s as *mut Snapshot<M>;
    if p.is_null() {
        return Err(null_arg(inst, f, "FMUstate"));
    }
    if !inst.owns(p) || (*p).magic != SNAPSHOT_MAGIC {
        return Err(inst.fail(
            f,
            format_args!(
                "FMUstate is not a live FMU state of this FMU instance (freed, made by another \
                 instance, or not an FMU state)"
            ),
        ));
    }
    if (*p).guid != M::GUID {
        return Err(inst.fail(f, format_args!("FMUstate was made by another model (GUID {})", (*p).guid)));
    }
    Ok(p)
}

// ---------------------------------------------------------------------------
// Inquire platform and version, logging

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let f = FmiFn::SetDebugLogging;
    with_instance::<M>(c, f, |inst| {
        let bits = if n_categories == 0 {
            CAT_EVERY
        } else {
            if categories.is_null() {
                return null_arg(inst, f, "categories");
            }
            let mut bits = 0;
            for (i, &name) in slice(categories, n_categories).iter().enumerate() {
                if name.is_null() {
                    return inst.fail(f, format_args!("categories[{i}] is a null pointer"));
                }
                let name = CStr::from_ptr(name);
                match category_bit(name.to_bytes()) {
                    Some(b) => bits |= b,
                    None => return inst.fail(f, format_args!("unknown log category '{}'", name.to_string_lossy())),
                }
            }
            bits
        };
        inst.set_debug_logging(logging_on != FMI2_FALSE, bits);
        FMI2_OK
    })
}

// ---------------------------------------------------------------------------
// Creation and destruction

#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        // Without callbacks or logger nobody can be told why: plain NULL.
        if functions.is_null() {
            return ptr::null_mut();
        }
        let cb = &*functions;
        let Some(logger) = cb.logger else { return ptr::null_mut() };
        let env = cb.componentEnvironment;
        let refuse = |name: &CStr, msg: String| {
            emit_raw(LogFn::Fmi2(logger), env, name, FMI2_ERROR, c"logStatusError", &msg);
            ptr::null_mut()
        };
        if instance_name.is_null() {
            return refuse(c"", "fmi2Instantiate: argument 'instanceName' is a null pointer".into());
        }
        let name = CStr::from_ptr(instance_name);
        if name.to_bytes().iter().all(|b| b.is_ascii_whitespace()) {
            return refuse(name, "fmi2Instantiate: argument 'instanceName' is empty".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            let what = if fmu_type == FMI2_MODEL_EXCHANGE {
                "fmi2ModelExchange".to_string()
            } else {
                format!("the invalid value {fmu_type}")
            };
            return refuse(
                name,
                format!("fmi2Instantiate: fmuType is {what}; {} supports Co-Simulation only", M::MODEL_IDENTIFIER),
            );
        }
        if guid.is_null() {
            return refuse(name, "fmi2Instantiate: argument 'fmuGUID' is a null pointer".into());
        }
        let guid = CStr::from_ptr(guid);
        if guid.to_bytes() != M::GUID.as_bytes() {
            return refuse(
                name,
                format!(
                    "fmi2Instantiate: GUID '{}' does not match the GUID '{}' of {}",
                    guid.to_string_lossy(),
                    M::GUID,
                    M::MODEL_IDENTIFIER
                ),
            );
        }
        let log = Logger::new(LogFn::Fmi2(logger), env, name, logging_on != FMI2_FALSE);
        let resources = if resource_location.is_null() {
            None
        } else {
            CStr::from_ptr(resource_location).to_str().ok().and_then(resource_dir)
        };
        match Instance::<M>::new(log) {
            Ok(mut b) => {
                b.resources = resources;
                Box::into_raw(b) as fmi2Component
            }
            Err((log, e)) => {
                log.error(&format!("fmi2Instantiate: invalid variable table: {e}"));
                ptr::null_mut()
            }
        }
    }));
    r.unwrap_or(ptr::null_mut())
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    let Some(p) = instance_ptr::<M>(c) else { return };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        (*p).magic = 0;
        drop(Box::from_raw(p));
    }));
}

// ---------------------------------------------------------------------------
// Initialization, termination, reset

pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, FmiFn::SetupExperiment, |inst| {
        inst.setup_experiment(start_time, stop_time_defined != FMI2_FALSE, stop_time)
    })
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, FmiFn::EnterInitializationMode, |inst| inst.enter_initialization_mode())
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, FmiFn::ExitInitializationMode, |inst| inst.exit_initialization_mode())
}

pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, FmiFn::Terminate, |inst| inst.terminate())
}

pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, FmiFn::Reset, |inst| inst.reset())
}

// ---------------------------------------------------------------------------
// Getting and setting values

/// The checks every fmi2Get*/fmi2Set* shares: nvr = 0 is fine whatever the
/// pointers, otherwise `vr` and the value array must be non-null; then
/// `body` runs with the value references.
#[inline]
pub(crate) unsafe fn with_values<M: FmuModel>(
    c: fmi2Component,
    f: FmiFn,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value_is_null: bool,
    body: impl FnOnce(&mut Instance<M>, &[fmi2ValueReference]) -> fmi2Status,
) -> fmi2Status {
    with_instance::<M>(c, f, |inst| {
        if nvr == 0 {
            return FMI2_OK;
        }
        if vr.is_null() {
            return null_arg(inst, f, "vr");
        }
        if value_is_null {
            return null_arg(inst, f, "value");
        }
        body(inst, slice(vr, nvr))
    })
}

/// fmi2GetReal/Integer/Boolean for the value type `T`.
#[inline]
unsafe fn get_values<M: FmuModel, T: Scalar>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T::C,
) -> fmi2Status {
    with_values::<M>(c, T::GET, vr, nvr, value.is_null(), |inst, vrs| inst.get::<T>(vrs, slice_mut(value, nvr)))
}

/// fmi2SetReal/Integer/Boolean for the value type `T`.
#[inline]
unsafe fn set_values<M: FmuModel, T: Scalar>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T::C,
) -> fmi2Status {
    with_values::<M>(c, T::SET, vr, nvr, value.is_null(), |inst, vrs| inst.set::<T>(vrs, slice(value, nvr)))
}

pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_values::<M, f64>(c, vr, nvr, value)
}

pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_values::<M, i32>(c, vr, nvr, value)
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_values::<M, bool>(c, vr, nvr, value)
}

pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_values::<M, f64>(c, vr, nvr, value)
}

pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_values::<M, i32>(c, vr, nvr, value)
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_values::<M, bool>(c, vr, nvr, value)
}

/// fmi2GetString: pointers to texts the instance keeps until the next
/// fmi2GetString (FMI 2.0: the master copies them before its next call).
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = FmiFn::GetString;
    with_values::<M>(c, f, vr, nvr, value.is_null(), |inst, vrs| match inst.get_strings(vrs) {
        Ok(texts) => {
            for (o, t) in slice_mut(value, nvr).iter_mut().zip(texts) {
                *o = t.as_ptr();
            }
            FMI2_OK
        }
        Err(s) => s,
    })
}

/// fmi2SetString: a null or non-UTF-8 text is refused (naming the
/// variable), like an unknown or mistyped value reference.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let f = FmiFn::SetString;
    with_values::<M>(c, f, vr, nvr, value.is_null(), |inst, vrs| inst.set_strings(vrs, &texts(slice(value, nvr))))
}

/// The C strings of an fmi2SetString / fmi3SetString call as text, each a
/// refusal message where it is a null pointer or not UTF-8.
pub(crate) unsafe fn texts<'a>(ptrs: &[*const std::ffi::c_char]) -> Vec<Result<&'a str, String>> {
    ptrs.iter()
        .map(|&p| {
            if p.is_null() {
                Err("the string is a null pointer".to_string())
            } else {
                CStr::from_ptr(p).to_str().map_err(|_| "the string is not UTF-8".to_string())
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------
// FMU state

pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let f = FmiFn::GetFMUstate;
    with_instance::<M>(c, f, |inst| {
        if state.is_null() {
            return null_arg(inst, f, "FMUstate");
        }
        if (*state).is_null() {
            let snap = inst.snapshot();
            *state = inst.adopt(snap) as fmi2FMUstate;
        } else {
            // A state returned earlier: overwrite it in place.
            match snapshot_ptr(inst, f, *state) {
                Ok(p) => {
                    (*p).layer = inst.layer;
                    (*p).model.clone_from(&inst.model);
                }
                Err(s) => return s,
            }
        }
        FMI2_OK
    })
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let f = FmiFn::SetFMUstate;
    with_instance::<M>(c, f, |inst| match snapshot_ptr(inst, f, state) {
        Ok(p) => {
            inst.restore(&*p);
            FMI2_OK
        }
        Err(s) => s,
    })
}

pub unsafe fn free_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let f = FmiFn::FreeFMUstate;
    with_instance::<M>(c, f, |inst| {
        if state.is_null() {
            return null_arg(inst, f, "FMUstate");
        }
        if (*state).is_null() {
            return FMI2_OK;
        }
        match snapshot_ptr(inst, f, *state) {
            Ok(p) => {
                inst.release(p);
                *state = ptr::null_mut();
                FMI2_OK
            }
            Err(s) => s,
        }
    })
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = FmiFn::SerializedFMUstateSize;
    with_instance::<M>(c, f, |inst| {
        if size.is_null() {
            return null_arg(inst, f, "size");
        }
        match serialized(inst, f, state) {
            Ok(bytes) => {
                *size = bytes.len();
                FMI2_OK
            }
            Err(s) => s,
        }
    })
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = FmiFn::SerializeFMUstate;
    with_instance::<M>(c, f, |inst| {
        if serialized_state.is_null() {
            return null_arg(inst, f, "serializedState");
        }
        let bytes = match serialized(inst, f, state) {
            Ok(b) => b,
            Err(s) => return s,
        };
        if size < bytes.len() {
            return inst.fail(
                f,
                format_args!(
                    "buffer of {size} bytes is smaller than the serialized state ({} bytes, see \
                     fmi2SerializedFMUstateSize)",
                    bytes.len()
                ),
            );
        }
        let out = slice_mut(serialized_state as *mut u8, size);
        out[..bytes.len()].copy_from_slice(&bytes);
        // Pad a larger buffer with JSON whitespace so that it still reads back.
        out[bytes.len()..].fill(b' ');
        FMI2_OK
    })
}

pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = FmiFn::DeSerializeFMUstate;
    with_instance::<M>(c, f, |inst| {
        if serialized_state.is_null() {
            return null_arg(inst, f, "serializedState");
        }
        if state.is_null() {
            return null_arg(inst, f, "FMUstate");
        }
        let snap = match Instance::<M>::deserialize(slice(serialized_state as *const u8, size)) {
            Ok(s) => s,
            Err(e) => return inst.fail(f, format_args!("{e}")),
        };
        if (*state).is_null() {
            *state = inst.adopt(snap) as fmi2FMUstate;
        } else {
            match snapshot_ptr(inst, f, *state) {
                Ok(p) => *p = snap,
                Err(s) => return s,
            }
        }
        FMI2_OK
    })
}

// ---------------------------------------------------------------------------
// Unsupported functions

/// Log why `f` is not supported and return fmi2Error (no state change).
unsafe fn unsupported<M: FmuModel>(c: fmi2Component, f: FmiFn, why: &str) -> fmi2Status {
    let Some(p) = instance_ptr::<M>(c) else { return FMI2_ERROR };
    guarded(p, f, |inst| inst.fail(f, format_args!("not supported: {why}")))
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsupported::<M>(
        c,
        FmiFn::GetDirectionalDerivative,
        "the FMU does not provide directional derivatives (providesDirectionalDerivative=false)",
    )
}

pub unsafe fn set_real_input_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsupported::<M>(
        c,
        FmiFn::SetRealInputDerivatives,
        "inputs are held constant over a step (canInterpolateInputs=false)",
    )
}

pub unsafe fn get_real_output_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsupported::<M>(
        c,
        FmiFn::GetRealOutputDerivatives,
        "output derivatives are not provided (maxOutputDerivativeOrder=0)",
    )
}

pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsupported::<M>(
        c,
        FmiFn::CancelStep,
        "fmi2DoStep is synchronous and never returns fmi2Pending (canRunAsynchronuously=false)",
    )
}

// ---------------------------------------------------------------------------
// Stepping and status

pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    with_instance::<M>(c, FmiFn::DoStep, |inst| inst.do_step(current_communication_point, communication_step_size))
}

fn status_kind_name(kind: fmi2StatusKind) -> &'static str {
    match kind {
        FMI2_DO_STEP_STATUS => "fmi2DoStepStatus",
        FMI2_PENDING_STATUS => "fmi2PendingStatus",
        FMI2_LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime",
        FMI2_TERMINATED => "fmi2Terminated",
        _ => "an invalid fmi2StatusKind",
    }
}

/// Status kinds that are defined for this function but never available
/// here (nothing is ever pending): fmi2Discard, logged when
/// logStatusWarning is on.
fn not_available<M: FmuModel>(inst: &Instance<M>, f: FmiFn, kind: fmi2StatusKind) -> fmi2Status {
    if inst.log.enabled(CAT_WARNING) {
        inst.log.emit(
            FMI2_DISCARD,
            c"logStatusWarning",
            &format!(
                "{}: {} is not available: fmi2DoStep is synchronous and never returns fmi2Pending",
                f.name(),
                status_kind_name(kind)
            ),
        );
    }
    FMI2_DISCARD
}

#[cold]
fn wrong_kind<M: FmuModel>(inst: &Instance<M>, f: FmiFn, kind: fmi2StatusKind) -> fmi2Status {
    inst.fail(f, format_args!("status kind {kind} ({}) is not defined for this function", status_kind_name(kind)))
}

/// The checks every fmi2Get*Status shares: the value pointer must be
/// non-null; then `answer` answers the status kind, `None` for a kind not
/// defined for the function (refused with fmi2Error).
#[inline]
unsafe fn status_query<M: FmuModel>(
    c: fmi2Component,
    f: FmiFn,
    kind: fmi2StatusKind,
    value_is_null: bool,
    answer: impl FnOnce(&mut Instance<M>) -> Option<fmi2Status>,
) -> fmi2Status {
    with_instance::<M>(c, f, |inst| {
        if value_is_null {
            return null_arg(inst, f, "value");
        }
        match answer(inst) {
            Some(s) => s,
            None => wrong_kind(inst, f, kind),
        }
    })
}

pub unsafe fn get_status<M: FmuModel>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    let f = FmiFn::GetStatus;
    status_query::<M>(c, f, kind, value.is_null(), |inst| match kind {
        FMI2_DO_STEP_STATUS => Some(not_available(inst, f, kind)),
        _ => None,
    })
}

pub unsafe fn get_real_status<M: FmuModel>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    status_query::<M>(c, FmiFn::GetRealStatus, kind, value.is_null(), |inst| match kind {
        FMI2_LAST_SUCCESSFUL_TIME => {
            *value = inst.layer.time;
            Some(FMI2_OK)
        }
        _ => None,
    })
}

pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    status_query::<M>(c, FmiFn::GetIntegerStatus, kind, value.is_null(), |_| None)
}

pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    status_query::<M>(c, FmiFn::GetBooleanStatus, kind, value.is_null(), |_| match kind {
        // The model never asks the master to end the simulation.
        FMI2_TERMINATED => {
            *value = FMI2_FALSE;
            Some(FMI2_OK)
        }
        _ => None,
    })
}

pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = FmiFn::GetStringStatus;
    status_query::<M>(c, f, kind, value.is_null(), |inst| match kind {
        FMI2_PENDING_STATUS => Some(not_available(inst, f, kind)),
        _ => None,
    })
}
