//! The generic bodies of the FMI 3.0 Co-Simulation functions that
//! [`crate::export_fmu3!`] emits. They share everything with the FMI 2.0
//! bodies of [`crate::abi`]: the same `Instance` (call-sequence masks of
//! [`crate::state`], logging, `catch_unwind`, value access, FMU state and
//! its serialization); an instance made by fmi3InstantiateCoSimulation
//! names the FMI 3.0 functions in its messages and calls the FMI 3.0
//! logger. The FMU state functions are the FMI 2.0 bodies themselves.
//!
//! Supported: fmi3GetVersion, fmi3SetDebugLogging,
//! fmi3InstantiateCoSimulation (without event mode), fmi3FreeInstance,
//! fmi3EnterInitializationMode (with the experiment's times),
//! fmi3ExitInitializationMode, fmi3Terminate, fmi3Reset,
//! fmi3Get/SetFloat64, Int32 (the Int32 variables), Int64 (the Enumeration
//! variables: the mode and state codes), Boolean, String, the FMU state
//! functions and
//! fmi3DoStep (never returning early). Every other function logs why it is
//! not supported and returns fmi3Error; Model Exchange and Scheduled
//! Execution instantiation return NULL with a message.
//!
//! # Safety
//! As for [`crate::abi`]: the host passes pointers that satisfy the FMI 3.0
//! standard; null pointers and unknown instance pointers are refused.

#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]

use crate::abi::{guarded, instance_ptr, null_arg, slice, slice_mut, texts, with_instance};
use crate::ffi::{fmi2Boolean, FMI2_FALSE, FMI2_TRUE};
use crate::ffi3::*;
use crate::instance::{emit_raw, Abi, Instance, LogFn, Logger};
use crate::model::FmuModel;
use crate::state::FmiFn;
use crate::xml3::TIME_VR;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::ptr;

pub fn get_version() -> *const std::ffi::c_char {
    c"3.0".as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    crate::abi::set_debug_logging::<M>(c, if logging_on { FMI2_TRUE } else { FMI2_FALSE }, n, categories)
}

/// fmuResourceLocation of FMI 3.0: a native path of the resources folder
/// (with a trailing separator); a `file:` URI, which some importers still
/// pass, is read as FMI 2.0's.
fn resources_of(path: &str) -> Option<PathBuf> {
    if path.is_empty() {
        None
    } else if path.starts_with("file:") {
        crate::resources::resource_dir(path)
    } else {
        Some(PathBuf::from(path))
    }
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    env: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    let r = catch_unwind(AssertUnwindSafe(|| {
        // without a logger nobody can be told why: plain NULL
        let Some(cb) = log_message else { return ptr::null_mut() };
        let logger = LogFn::Fmi3(cb);
        let refuse = |name: &CStr, msg: String| {
            emit_raw(logger, env, name, FMI3_ERROR, c"logStatusError", &msg);
            ptr::null_mut()
        };
        if instance_name.is_null() {
            return refuse(c"", "fmi3InstantiateCoSimulation: argument 'instanceName' is a null pointer".into());
        }
        let name = CStr::from_ptr(instance_name);
        if name.to_bytes().iter().all(|b| b.is_ascii_whitespace()) {
            return refuse(name, "fmi3InstantiateCoSimulation: argument 'instanceName' is empty".into());
        }
        if token.is_null() {
            return refuse(name, "fmi3InstantiateCoSimulation: argument 'instantiationToken' is a null pointer".into());
        }
        let token = CStr::from_ptr(token);
        if token.to_bytes() != M::GUID.as_bytes() {
            return refuse(
                name,
                format!(
                    "fmi3InstantiateCoSimulation: instantiationToken '{}' does not match the token '{}' of {}",
                    token.to_string_lossy(),
                    M::GUID,
                    M::MODEL_IDENTIFIER
                ),
            );
        }
        if event_mode_used {
            return refuse(
                name,
                format!(
                    "fmi3InstantiateCoSimulation: eventModeUsed is true; {} has no event mode (hasEventMode=\"false\")",
                    M::MODEL_IDENTIFIER
                ),
            );
        }
        let resources = if resource_path.is_null() {
            None
        } else {
            CStr::from_ptr(resource_path).to_str().ok().and_then(resources_of)
        };
        let log = Logger::new(logger, env, name, logging_on);
        match Instance::<M>::new(log) {
            Ok(mut b) => {
                b.abi = Abi::Fmi3;
                b.resources = resources;
                Box::into_raw(b) as fmi3Instance
            }
            Err((log, e)) => {
                log.error(&format!("fmi3InstantiateCoSimulation: invalid variable table: {e}"));
                ptr::null_mut()
            }
        }
    }));
    r.unwrap_or(ptr::null_mut())
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution:
/// refused (NULL) with a message to the logger, when there is one.
pub unsafe fn instantiate_other<M: FmuModel>(
    what: &str,
    instance_name: fmi3String,
    env: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(cb) = log_message {
            let name = if instance_name.is_null() { c"" } else { CStr::from_ptr(instance_name) };
            let msg = format!("fmi3Instantiate{what}: {} supports Co-Simulation only", M::MODEL_IDENTIFIER);
            emit_raw(LogFn::Fmi3(cb), env, name, FMI3_ERROR, c"logStatusError", &msg);
        }
    }));
    ptr::null_mut()
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    with_instance::<M>(c, FmiFn::EnterInitializationMode, |inst| {
        match inst.setup_experiment(start_time, stop_time_defined, stop_time) {
            FMI3_OK => inst.enter_initialization_mode(),
            s => s,
        }
    })
}

/// The checks of every fmi3Get*/fmi3Set*: the call sequence (the mask of
/// the FMI 2.0 function `f` does the same), nValues equal to
/// nValueReferences (every variable is a scalar), nothing to do for none,
/// non-null arrays; then `body` with the value references.
#[inline]
unsafe fn with_values3<M: FmuModel>(
    c: fmi3Instance,
    f: FmiFn,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value_is_null: bool,
    n_values: usize,
    body: impl FnOnce(&mut Instance<M>, &[fmi3ValueReference]) -> fmi3Status,
) -> fmi3Status {
    with_instance::<M>(c, f, |inst| {
        if n_values != nvr {
            return inst.fail(
                f,
                format_args!("nValues = {n_values} differs from nValueReferences = {nvr} (every variable is a scalar)"),
            );
        }
        if nvr == 0 {
            return FMI3_OK;
        }
        if vr.is_null() {
            return null_arg(inst, f, "valueReferences");
        }
        if value_is_null {
            return null_arg(inst, f, "values");
        }
        body(inst, slice(vr, nvr))
    })
}

/// fmi3GetFloat64; the independent variable `time` (value reference
/// [`TIME_VR`]) reads the instance's time (the start time before the first
/// step, then the end of the last one).
pub unsafe fn get_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n: usize,
) -> fmi3Status {
    with_values3::<M>(c, FmiFn::GetReal, vr, nvr, values.is_null(), n, |inst, vrs| {
        let out = slice_mut(values, nvr);
        if !vrs.contains(&TIME_VR) {
            return inst.get::<f64>(vrs, out);
        }
        for (k, &r) in vrs.iter().enumerate() {
            if r == TIME_VR {
                out[k] = inst.layer.time;
            } else {
                let s = inst.get::<f64>(&vrs[k..=k], &mut out[k..=k]);
                if s != FMI3_OK {
                    return s;
                }
            }
        }
        FMI3_OK
    })
}

/// fmi3SetFloat64; the independent variable `time` is refused (the time
/// advances with fmi3DoStep only).
pub unsafe fn set_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n: usize,
) -> fmi3Status {
    let f = FmiFn::SetReal;
    with_values3::<M>(c, f, vr, nvr, values.is_null(), n, |inst, vrs| {
        if vrs.contains(&TIME_VR) {
            return inst.fail(
                f,
                format_args!(
                    "variable 'time' (value reference {TIME_VR}) is the independent variable and cannot be set"
                ),
            );
        }
        inst.set::<f64>(vrs, slice(values, nvr))
    })
}

pub unsafe fn get_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n: usize,
) -> fmi3Status {
    let f = FmiFn::GetInteger;
    with_values3::<M>(c, f, vr, nvr, values.is_null(), n, |inst, vrs| match inst.integer_kind_refusal(f, vrs, false) {
        Some(s) => s,
        None => inst.get::<i32>(vrs, slice_mut(values, nvr)),
    })
}

pub unsafe fn set_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n: usize,
) -> fmi3Status {
    let f = FmiFn::SetInteger;
    with_values3::<M>(c, f, vr, nvr, values.is_null(), n, |inst, vrs| match inst.integer_kind_refusal(f, vrs, false) {
        Some(s) => s,
        None => inst.set::<i32>(vrs, slice(values, nvr)),
    })
}

/// `body` with the instance's messages naming fmi3GetInt64 / fmi3SetInt64
/// for its Get/SetInteger masks.
unsafe fn as_int64<M: FmuModel>(c: fmi3Instance, body: impl FnOnce() -> fmi3Status) -> fmi3Status {
    let Some(p) = instance_ptr::<M>(c) else { return FMI3_ERROR };
    (*p).int64 = true;
    let s = body();
    (*p).int64 = false;
    s
}

/// fmi3GetInt64: the Enumeration variables (their codes, widened).
pub unsafe fn get_int64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int64,
    n: usize,
) -> fmi3Status {
    let f = FmiFn::GetInteger;
    as_int64::<M>(c, || {
        with_values3::<M>(c, f, vr, nvr, values.is_null(), n, |inst, vrs| {
            if let Some(s) = inst.integer_kind_refusal(f, vrs, true) {
                return s;
            }
            let mut tmp = vec![0i32; nvr];
            let s = inst.get::<i32>(vrs, &mut tmp);
            if s == FMI3_OK {
                for (o, x) in slice_mut(values, nvr).iter_mut().zip(tmp) {
                    *o = i64::from(x);
                }
            }
            s
        })
    })
}

/// fmi3SetInt64: the Enumeration variables; a value outside the 32-bit
/// range of the codes is refused before anything is set.
pub unsafe fn set_int64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int64,
    n: usize,
) -> fmi3Status {
    let f = FmiFn::SetInteger;
    as_int64::<M>(c, || {
        with_values3::<M>(c, f, vr, nvr, values.is_null(), n, |inst, vrs| {
            if let Some(s) = inst.integer_kind_refusal(f, vrs, true) {
                return s;
            }
            let vals = slice(values, nvr);
            let mut tmp = Vec::with_capacity(nvr);
            for (&r, &x) in vrs.iter().zip(vals) {
                match i32::try_from(x) {
                    Ok(v) => tmp.push(v),
                    Err(_) => {
                        return inst.fail(
                            f,
                            format_args!("value {x} for value reference {r} is outside the codes' 32-bit range"),
                        )
                    }
                }
            }
            inst.set::<i32>(vrs, &tmp)
        })
    })
}

/// fmi3Boolean is C99 `bool`: converted from and to the layer's fmi2Boolean.
pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n: usize,
) -> fmi3Status {
    with_values3::<M>(c, FmiFn::GetBoolean, vr, nvr, values.is_null(), n, |inst, vrs| {
        let mut tmp: Vec<fmi2Boolean> = vec![FMI2_FALSE; nvr];
        let s = inst.get::<bool>(vrs, &mut tmp);
        if s == FMI3_OK {
            for (o, b) in slice_mut(values, nvr).iter_mut().zip(tmp) {
                *o = b != FMI2_FALSE;
            }
        }
        s
    })
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n: usize,
) -> fmi3Status {
    with_values3::<M>(c, FmiFn::SetBoolean, vr, nvr, values.is_null(), n, |inst, vrs| {
        let tmp: Vec<fmi2Boolean> =
            slice(values, nvr).iter().map(|&b| if b { FMI2_TRUE } else { FMI2_FALSE }).collect();
        inst.set::<bool>(vrs, &tmp)
    })
}

pub unsafe fn get_string<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n: usize,
) -> fmi3Status {
    with_values3::<M>(c, FmiFn::GetString, vr, nvr, values.is_null(), n, |inst, vrs| match inst.get_strings(vrs) {
        Ok(texts) => {
            for (o, t) in slice_mut(values, nvr).iter_mut().zip(texts) {
                *o = t.as_ptr();
            }
            FMI3_OK
        }
        Err(s) => s,
    })
}

pub unsafe fn set_string<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    n: usize,
) -> fmi3Status {
    with_values3::<M>(c, FmiFn::SetString, vr, nvr, values.is_null(), n, |inst, vrs| {
        inst.set_strings(vrs, &texts(slice(values, nvr)))
    })
}

/// fmi3Get*/fmi3Set* of a type the FMU has no variable of (Float32, the
/// 8- and 16-bit and the unsigned integers, Binary, Clock): fmi3OK for none, else
/// fmi3Error naming the first value reference. `f` gives the call-sequence
/// mask (a Get or a Set).
pub unsafe fn no_such_type<M: FmuModel>(
    c: fmi3Instance,
    f: FmiFn,
    name: &'static str,
    ty: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    with_instance::<M>(c, f, |inst| {
        if nvr == 0 {
            return FMI3_OK;
        }
        if vr.is_null() {
            return null_arg(inst, f, "valueReferences");
        }
        inst.log.error(&format!("{name}: value reference {}: {} has no {ty} variables", *vr, M::MODEL_IDENTIFIER));
        FMI3_ERROR
    })
}

pub unsafe fn do_step<M: FmuModel>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    let f = FmiFn::DoStep;
    with_instance::<M>(c, f, |inst| {
        for (p, name) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            if p.is_null() {
                return null_arg(inst, f, name);
            }
        }
        if last_successful_time.is_null() {
            return null_arg(inst, f, "lastSuccessfulTime");
        }
        let s = inst.do_step(t, h);
        // never an event, never a request to stop, never back early: the step ends where asked or fails
        *event_handling_needed = false;
        *terminate_simulation = false;
        *early_return = false;
        *last_successful_time = inst.layer.time;
        s
    })
}

/// Log why `name` is not supported and return fmi3Error (no state change).
pub unsafe fn unsupported<M: FmuModel>(c: fmi3Instance, name: &'static str, why: &str) -> fmi3Status {
    let Some(p) = instance_ptr::<M>(c) else { return FMI3_ERROR };
    guarded(p, FmiFn::GetDirectionalDerivative, |inst| {
        inst.log.error(&format!("{name}: not supported: {why}"));
        FMI3_ERROR
    })
}
