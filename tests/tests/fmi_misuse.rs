//! Misuse of the FMI 2.0 Co-Simulation interface, run against the
//! pass-through FMU (tests/passthrough-fmu) through the host of this crate:
//! every illegal call or bad argument returns the documented status with a
//! log line naming the function, the process lives on, and legal calls
//! still work afterwards.
//!
//! The tests of call sequences, value references, causality, bounds,
//! steps, model errors, panics and FMU states run through the FMI 2.0 and
//! the FMI 3.0 interface of the same library (one body per test; the
//! messages name the fmi2 or fmi3 function); the FMI 2.0-only functions
//! (fmi2SetupExperiment, the status queries, fmi2GetString) and the raw
//! null-pointer checks stay FMI 2.0 (tests/fmi3_abi.rs has the FMI 3.0 ones).

mod common;

use host::raw::{self, CallbackFunctions};
use host::{workspace_cdylib, FmiError, FmiVersion, Fmu, Instance, LogSink, Status};
use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};
use std::sync::{Arc, OnceLock};

/// GUID of DhtPassthrough (tests/passthrough-fmu/src/lib.rs). This GUID and
/// the value references below are written again here on purpose: the
/// tests reach the FMU only through its C ABI (a cdylib), with what they
/// expect declared independently of the FMU's code.
const GUID: &str = "{5d3c7f0e-2a61-4b8e-9f14-0c6e8a2b7d51}";

const OK: i32 = 0;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;

/// Value references of DhtPassthrough (deliberately independent of
/// `tests_passthrough_fmu::vr`, see [`GUID`]).
mod vr {
    pub const K: u32 = 1;
    pub const DEBUG_PANIC_AT_STEP: u32 = 2;
    pub const DEBUG_FAIL_AT_STEP: u32 = 3;
    pub const U1: u32 = 10;
    pub const U2: u32 = 11;
    pub const U3: u32 = 12;
    pub const I_IN: u32 = 13;
    pub const B_IN: u32 = 14;
    pub const Y1: u32 = 20;
    pub const Y2: u32 = 21;
    pub const Y3: u32 = 22;
    pub const Y_K: u32 = 23;
    pub const I_OUT: u32 = 24;
    pub const B_OUT: u32 = 25;
    pub const X_INT: u32 = 26;
    pub const T_END: u32 = 27;
    pub const N_STEPS: u32 = 28;
    pub const U_SUM: u32 = 30;
}

const OUTPUTS: [u32; 6] = [vr::Y1, vr::Y2, vr::Y3, vr::Y_K, vr::X_INT, vr::T_END];

fn fmu() -> Arc<Fmu> {
    fmu_as(FmiVersion::V2)
}

/// The pass-through library loaded through its FMI `version` functions.
fn fmu_as(version: FmiVersion) -> Arc<Fmu> {
    static FMU: [OnceLock<Arc<Fmu>>; 2] = [OnceLock::new(), OnceLock::new()];
    FMU[(version == FmiVersion::V3) as usize]
        .get_or_init(|| {
            let so = workspace_cdylib("tests-passthrough-fmu", "tests_passthrough_fmu");
            Fmu::load_library(so, version).expect("load the pass-through FMU")
        })
        .clone()
}

fn instance(name: &str) -> Instance {
    instance_as(name, FmiVersion::V2)
}

fn instance_as(name: &str, version: FmiVersion) -> Instance {
    fmu_as(version).instantiate_with(name, GUID, false).expect("instantiate")
}

fn initialized(name: &str) -> Instance {
    initialized_as(name, FmiVersion::V2)
}

fn initialized_as(name: &str, version: FmiVersion) -> Instance {
    let mut inst = instance_as(name, version);
    inst.initialize(0.0, None).expect("initialize");
    inst
}

/// The name of the FMI 2.0 function `f2` in the version of `inst`
/// (fmi2GetReal is fmi3GetFloat64, fmi2GetFMUstate fmi3GetFMUState, ...).
fn fname(inst: &Instance, f2: &'static str) -> String {
    if inst.fmi_version() == FmiVersion::V2 {
        return f2.to_string();
    }
    common::fmi3_name(f2)
}

/// The call was refused (fmi2Error / fmi3Error) and the last message names
/// the function the host called (by version) and contains `text`.
#[track_caller]
fn assert_err<T: std::fmt::Debug>(r: Result<T, FmiError>, inst: &Instance, text: &str) {
    let e = r.expect_err(text);
    assert_eq!(e.status, Status::Error, "{} must return an error ({text})", e.function);
    assert_logged(inst, e.function, text);
    let last = inst.log().pop().unwrap();
    assert_eq!((last.status, last.category.as_str()), (Status::Error, "logStatusError"));
}

/// The last log message, which must name `function` and contain `text`.
#[track_caller]
fn assert_logged(inst: &Instance, function: &str, text: &str) {
    let log = inst.log();
    let last = log.last().unwrap_or_else(|| panic!("nothing logged, expected {function}: {text}"));
    assert!(
        last.message.starts_with(&format!("{function}: ")) && last.message.contains(text),
        "expected a message '{function}: ...{text}...', got {:?}",
        last.message
    );
}

/// `status` is fmi2Error and the last message names `function` and `text`.
#[track_caller]
fn assert_refused(inst: &Instance, status: i32, function: &str, text: &str) {
    assert_eq!(status, ERROR, "{function} must return fmi2Error ({text})");
    assert_logged(inst, function, text);
    let last = inst.log().pop().unwrap();
    assert_eq!(last.status, Status::Error);
    assert_eq!(last.category, "logStatusError");
}

fn set_inputs(inst: &mut Instance, k: usize) {
    let x = k as f64;
    inst.set_real(&[vr::U1, vr::U2, vr::U3], &[0.5 + 0.01 * x, (0.1 * x).sin(), -x]).unwrap();
    inst.set_integer(&[vr::I_IN], &[(k % 7) as i32]).unwrap();
    inst.set_boolean(&[vr::B_IN], &[k % 3 < 1]).unwrap();
}

fn output_bits(inst: &mut Instance) -> Vec<u64> {
    let mut y = [0.0; OUTPUTS.len()];
    inst.get_real(&OUTPUTS, &mut y).unwrap();
    let mut bits: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
    bits.push(inst.integer(vr::I_OUT).unwrap() as u64);
    bits.push(inst.integer(vr::N_STEPS).unwrap() as u64);
    bits.push(inst.boolean(vr::B_OUT).unwrap() as u64);
    bits
}

/// Steps `from..to` of h = 0.01 with inputs depending on the step.
fn run(inst: &mut Instance, from: usize, to: usize) -> Vec<Vec<u64>> {
    let h = 0.01;
    (from..to)
        .map(|k| {
            set_inputs(inst, k);
            inst.do_step(k as f64 * h, h).unwrap();
            output_bits(inst)
        })
        .collect()
}

/// The current state of `inst`, serialized (the FMU state taken for it is
/// freed again).
fn serialized_state(inst: &mut Instance) -> Vec<u8> {
    let s = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&s).unwrap();
    inst.free_fmu_state(s).unwrap();
    bytes
}

#[test]
fn platform_and_version() {
    let fmu = fmu();
    assert_eq!(fmu.types_platform(), "default");
    assert_eq!(fmu.version(), "2.0");
}

#[test]
fn legal_sequence_copies_inputs_to_outputs() {
    let mut inst = instance("legal");
    inst.set_real(&[vr::K], &[2.5]).unwrap();
    inst.setup_experiment(0.0, Some(1.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[vr::U1], &[4.0]).unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.real(vr::Y_K).unwrap(), 10.0);
    inst.set_real(&[vr::U1, vr::U2, vr::U3], &[1.0, 2.0, 3.0]).unwrap();
    inst.set_integer(&[vr::I_IN], &[-7]).unwrap();
    inst.set_boolean(&[vr::B_IN], &[true]).unwrap();
    inst.do_step(0.0, 0.5).unwrap();
    inst.do_step(0.5, 0.5).unwrap();
    let mut y = [0.0; 4];
    inst.get_real(&[vr::Y1, vr::Y2, vr::Y3, vr::Y_K], &mut y).unwrap();
    assert_eq!(y, [1.0, 2.0, 3.0, 2.5]);
    assert_eq!(inst.real(vr::X_INT).unwrap(), 1.0);
    assert_eq!(inst.real(vr::U_SUM).unwrap(), 6.0);
    assert_eq!(inst.integer(vr::I_OUT).unwrap(), -7);
    assert!(inst.boolean(vr::B_OUT).unwrap());
    assert_eq!(inst.last_successful_time().unwrap(), 1.0);
    inst.terminate().unwrap();
    assert_eq!(inst.real(vr::Y1).unwrap(), 1.0, "outputs stay readable after terminate");
    inst.reset().unwrap();
    inst.initialize(0.0, None).unwrap();
    assert_eq!(inst.real(vr::Y_K).unwrap(), 0.0, "reset restores the start values");
    assert_eq!(inst.real(vr::K).unwrap(), 1.0);
    assert!(inst.log().is_empty(), "a legal run logs nothing: {:?}", inst.log());
}

fn illegal_call_sequences(version: FmiVersion) {
    let mut inst = instance_as("sequence", version);
    let mut y = [0.0];
    assert_err(inst.do_step(0.0, 0.1), &inst, "illegal call sequence in state Instantiated");
    assert_err(inst.get_real(&[vr::Y1], &mut y), &inst, "in state Instantiated");
    assert_err(inst.exit_initialization_mode(), &inst, "in state Instantiated");
    assert_err(inst.terminate(), &inst, "in state Instantiated");
    inst.enter_initialization_mode().unwrap();
    assert_err(inst.do_step(0.0, 0.1), &inst, "in state InitializationMode");
    assert_err(inst.enter_initialization_mode(), &inst, "in state InitializationMode");
    inst.exit_initialization_mode().unwrap();
    assert_err(inst.enter_initialization_mode(), &inst, "in state StepComplete");
    assert_err(inst.exit_initialization_mode(), &inst, "in state StepComplete");
    inst.do_step(0.0, 0.1).unwrap();
    inst.terminate().unwrap();
    assert_err(inst.do_step(0.1, 0.1), &inst, "illegal call sequence in state Terminated");
    assert_err(inst.set_real(&[vr::U1], &[1.0]), &inst, "in state Terminated");
    assert_err(inst.terminate(), &inst, "in state Terminated");
    // Refused calls changed nothing: the legal sequence still works.
    inst.reset().unwrap();
    inst.initialize(0.0, None).unwrap();
    inst.set_real(&[vr::U1], &[3.0]).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    assert_eq!(inst.real(vr::Y1).unwrap(), 3.0);
}

crate::abi_tests! {
    illegal_call_sequences_are_refused_naming_function_and_state,
        fmi3_illegal_call_sequences_are_refused_naming_function_and_state
        => illegal_call_sequences();
    refused_calls_leave_the_instance_usable,
        fmi3_refused_calls_leave_the_instance_usable => refused_calls_leave_it_usable();
    unknown_and_mistyped_value_references_are_refused,
        fmi3_unknown_and_mistyped_value_references_are_refused => unknown_and_mistyped_vrs();
    setting_follows_causality_variability_and_state,
        fmi3_setting_follows_causality_variability_and_state => setting_rules();
    bounds_and_non_finite_values_are_refused_atomically,
        fmi3_bounds_and_non_finite_values_are_refused_atomically => bounds_and_non_finite();
    step_size_communication_point_and_stop_time_are_checked,
        fmi3_step_size_communication_point_and_stop_time_are_checked => step_checks();
    model_error_moves_to_the_error_state_until_reset,
        fmi3_model_error_moves_to_the_error_state_until_reset => model_error();
    panic_inside_the_model_is_fatal_and_the_process_lives,
        fmi3_panic_inside_the_model_is_fatal_and_the_process_lives => model_panic();
    fmu_state_rollback_is_bit_identical, fmi3_fmu_state_rollback_is_bit_identical => state_rollback();
    serialized_state_continues_bit_identically_in_a_fresh_instance,
        fmi3_serialized_state_continues_bit_identically_in_a_fresh_instance
        => serialized_state_continues();
    corrupt_truncated_or_foreign_state_blobs_are_refused,
        fmi3_corrupt_truncated_or_foreign_state_blobs_are_refused => corrupt_blobs();
}

/// The FMI 2.0-only parts of the call-sequence rules: fmi2SetupExperiment
/// and fmi2GetStatus, through the raw functions.
#[test]
fn fmi2_only_call_sequences_are_refused_naming_function_and_state() {
    let inst = instance("sequence-fmi2");
    let (api, c) = (*inst.api(), inst.component());
    unsafe {
        let mut st = 0;
        assert_refused(
            &inst,
            (api.fmi2GetStatus)(c, raw::FMI2_DO_STEP_STATUS, &mut st),
            "fmi2GetStatus",
            "in state Instantiated",
        );
        assert_eq!((api.fmi2EnterInitializationMode)(c), OK);
        assert_refused(
            &inst,
            (api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2SetupExperiment",
            "in state InitializationMode",
        );
        assert_eq!((api.fmi2ExitInitializationMode)(c), OK);
        assert_refused(
            &inst,
            (api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2SetupExperiment",
            "in state StepComplete",
        );
    }
}

fn refused_calls_leave_it_usable(version: FmiVersion) {
    let mut inst = initialized_as("refused", version);
    let e = inst.do_step(0.0, -1.0).unwrap_err();
    assert_eq!(e.status, Status::Error);
    let e = inst.set_real(&[vr::Y1], &[1.0]).unwrap_err();
    assert_eq!(e.status, Status::Error);
    inst.set_real(&[vr::U1], &[2.0]).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    assert_eq!(inst.real(vr::Y1).unwrap(), 2.0);
}

#[test]
fn null_component_is_refused_for_every_function() {
    let fmu = fmu();
    let api = *fmu.api();
    let c = null_mut();
    let mut r = [0.0];
    let mut i = [0];
    let mut s: *const c_char = null();
    let mut st: raw::fmi2FMUstate = null_mut();
    let mut size = 0usize;
    let mut byte = [0 as c_char; 4];
    let v = vr::U1;
    unsafe {
        let statuses = [
            (api.fmi2SetDebugLogging)(c, 1, 0, null()),
            (api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            (api.fmi2EnterInitializationMode)(c),
            (api.fmi2ExitInitializationMode)(c),
            (api.fmi2Terminate)(c),
            (api.fmi2Reset)(c),
            (api.fmi2GetReal)(c, &v, 1, r.as_mut_ptr()),
            (api.fmi2GetInteger)(c, &v, 1, i.as_mut_ptr()),
            (api.fmi2GetBoolean)(c, &v, 1, i.as_mut_ptr()),
            (api.fmi2GetString)(c, &v, 1, &mut s),
            (api.fmi2SetReal)(c, &v, 1, r.as_ptr()),
            (api.fmi2SetInteger)(c, &v, 1, i.as_ptr()),
            (api.fmi2SetBoolean)(c, &v, 1, i.as_ptr()),
            (api.fmi2SetString)(c, &v, 1, &s),
            (api.fmi2GetFMUstate)(c, &mut st),
            (api.fmi2SetFMUstate)(c, st),
            (api.fmi2FreeFMUstate)(c, &mut st),
            (api.fmi2SerializedFMUstateSize)(c, st, &mut size),
            (api.fmi2SerializeFMUstate)(c, st, byte.as_mut_ptr(), 4),
            (api.fmi2DeSerializeFMUstate)(c, byte.as_ptr(), 4, &mut st),
            (api.fmi2GetDirectionalDerivative)(c, &v, 1, &v, 1, r.as_ptr(), r.as_mut_ptr()),
            (api.fmi2SetRealInputDerivatives)(c, &v, 1, i.as_ptr(), r.as_ptr()),
            (api.fmi2GetRealOutputDerivatives)(c, &v, 1, i.as_ptr(), r.as_mut_ptr()),
            (api.fmi2DoStep)(c, 0.0, 0.1, 0),
            (api.fmi2CancelStep)(c),
            (api.fmi2GetStatus)(c, 0, &mut i[0]),
            (api.fmi2GetRealStatus)(c, 2, &mut r[0]),
            (api.fmi2GetIntegerStatus)(c, 0, &mut i[0]),
            (api.fmi2GetBooleanStatus)(c, 3, &mut i[0]),
            (api.fmi2GetStringStatus)(c, 1, &mut s),
        ];
        assert!(statuses.iter().all(|&x| x == ERROR), "{statuses:?}");
        (api.fmi2FreeInstance)(c); // a no-op
    }
    assert!(st.is_null());
}

#[test]
fn null_arguments_are_refused_with_a_message() {
    let mut inst = initialized("nulls");
    let (api, c) = (*inst.api(), inst.component());
    let v = [vr::U1, vr::U2];
    let mut r = [0.0; 2];
    let mut i = [0; 2];
    unsafe {
        assert_refused(
            &inst,
            (api.fmi2GetReal)(c, null(), 2, r.as_mut_ptr()),
            "fmi2GetReal",
            "argument 'vr' is a null pointer",
        );
        assert_refused(
            &inst,
            (api.fmi2GetReal)(c, v.as_ptr(), 2, null_mut()),
            "fmi2GetReal",
            "argument 'value' is a null pointer",
        );
        assert_refused(&inst, (api.fmi2SetReal)(c, null(), 2, r.as_ptr()), "fmi2SetReal", "argument 'vr'");
        assert_refused(&inst, (api.fmi2SetReal)(c, v.as_ptr(), 2, null()), "fmi2SetReal", "argument 'value'");
        assert_refused(&inst, (api.fmi2GetInteger)(c, null(), 1, i.as_mut_ptr()), "fmi2GetInteger", "argument 'vr'");
        assert_refused(&inst, (api.fmi2SetInteger)(c, &vr::I_IN, 1, null()), "fmi2SetInteger", "argument 'value'");
        assert_refused(&inst, (api.fmi2GetBoolean)(c, &vr::B_OUT, 1, null_mut()), "fmi2GetBoolean", "argument 'value'");
        assert_refused(&inst, (api.fmi2SetBoolean)(c, null(), 1, i.as_ptr()), "fmi2SetBoolean", "argument 'vr'");
        assert_refused(&inst, (api.fmi2GetString)(c, null(), 1, null_mut()), "fmi2GetString", "argument 'vr'");
        // nvr = 0 needs no arrays.
        assert_eq!((api.fmi2GetReal)(c, null(), 0, null_mut()), OK);
        assert_eq!((api.fmi2SetReal)(c, null(), 0, null()), OK);
        assert_eq!((api.fmi2GetString)(c, null(), 0, null_mut()), OK);
        assert_eq!((api.fmi2SetString)(c, null(), 0, null()), OK);
        assert_refused(
            &inst,
            (api.fmi2SetDebugLogging)(c, 1, 2, null()),
            "fmi2SetDebugLogging",
            "argument 'categories'",
        );
        let cats = [null::<c_char>()];
        assert_refused(
            &inst,
            (api.fmi2SetDebugLogging)(c, 1, 1, cats.as_ptr()),
            "fmi2SetDebugLogging",
            "categories[0] is a null pointer",
        );
        assert_refused(&inst, (api.fmi2GetFMUstate)(c, null_mut()), "fmi2GetFMUstate", "argument 'FMUstate'");
        assert_refused(&inst, (api.fmi2SetFMUstate)(c, null_mut()), "fmi2SetFMUstate", "argument 'FMUstate'");
        assert_refused(&inst, (api.fmi2FreeFMUstate)(c, null_mut()), "fmi2FreeFMUstate", "argument 'FMUstate'");
        let mut none: raw::fmi2FMUstate = null_mut();
        assert_eq!((api.fmi2FreeFMUstate)(c, &mut none), OK, "freeing a null state is a no-op");
        let mut st: raw::fmi2FMUstate = null_mut();
        assert_eq!((api.fmi2GetFMUstate)(c, &mut st), OK);
        assert_refused(
            &inst,
            (api.fmi2SerializedFMUstateSize)(c, st, null_mut()),
            "fmi2SerializedFMUstateSize",
            "argument 'size'",
        );
        assert_refused(
            &inst,
            (api.fmi2SerializeFMUstate)(c, st, null_mut(), 10),
            "fmi2SerializeFMUstate",
            "argument 'serializedState'",
        );
        assert_refused(
            &inst,
            (api.fmi2DeSerializeFMUstate)(c, null(), 10, &mut none),
            "fmi2DeSerializeFMUstate",
            "argument 'serializedState'",
        );
        let b = [b' ' as c_char; 4];
        assert_refused(
            &inst,
            (api.fmi2DeSerializeFMUstate)(c, b.as_ptr(), 4, null_mut()),
            "fmi2DeSerializeFMUstate",
            "argument 'FMUstate'",
        );
        assert_refused(
            &inst,
            (api.fmi2GetRealStatus)(c, raw::FMI2_LAST_SUCCESSFUL_TIME, null_mut()),
            "fmi2GetRealStatus",
            "argument 'value'",
        );
        assert_eq!((api.fmi2FreeFMUstate)(c, &mut st), OK);
        assert!(st.is_null(), "fmi2FreeFMUstate clears the pointer");
    }
    inst.do_step(0.0, 0.1).unwrap();
}

fn raw_instantiate(
    sink: &LogSink,
    name: *const c_char,
    fmu_type: i32,
    guid: *const c_char,
    callbacks: *const CallbackFunctions,
) -> raw::fmi2Component {
    let fmu = fmu();
    let _ = sink;
    unsafe { (fmu.api().fmi2Instantiate)(name, fmu_type, guid, null(), callbacks, 0, 0) }
}

#[test]
fn instantiate_refuses_bad_arguments_and_logs_why() {
    let sink = LogSink::new();
    let cb = sink.callbacks();
    let name = CString::new("bad").unwrap();
    let guid = CString::new(GUID).unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();

    let c = raw_instantiate(&sink, name.as_ptr(), raw::FMI2_CO_SIMULATION, wrong.as_ptr(), &cb);
    assert!(c.is_null());
    let r = sink.take().pop().expect("wrong GUID is logged");
    assert!(r.message.starts_with("fmi2Instantiate: GUID '{00000000"), "{}", r.message);
    assert!(r.message.contains(GUID));
    assert_eq!(r.env, &sink as *const LogSink as usize, "logged with the given componentEnvironment");
    assert_eq!(r.instance_name, "bad");
    assert_eq!(r.status, Status::Error);

    let c = raw_instantiate(&sink, name.as_ptr(), raw::FMI2_MODEL_EXCHANGE, guid.as_ptr(), &cb);
    assert!(c.is_null());
    assert!(sink.take().pop().unwrap().message.contains("fmi2ModelExchange"));
    let c = raw_instantiate(&sink, name.as_ptr(), 7, guid.as_ptr(), &cb);
    assert!(c.is_null());
    assert!(sink.take().pop().unwrap().message.contains("invalid value 7"));

    let c = raw_instantiate(&sink, null(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), &cb);
    assert!(c.is_null());
    assert!(sink.take().pop().unwrap().message.contains("'instanceName' is a null pointer"));
    let empty = CString::new("").unwrap();
    let c = raw_instantiate(&sink, empty.as_ptr(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), &cb);
    assert!(c.is_null());
    assert!(sink.take().pop().unwrap().message.contains("'instanceName' is empty"));
    let c = raw_instantiate(&sink, name.as_ptr(), raw::FMI2_CO_SIMULATION, null(), &cb);
    assert!(c.is_null());
    assert!(sink.take().pop().unwrap().message.contains("'fmuGUID' is a null pointer"));

    // No callbacks or no logger: nobody to tell, just NULL.
    assert!(raw_instantiate(&sink, name.as_ptr(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), null()).is_null());
    let no_logger = CallbackFunctions { logger: None, ..sink.callbacks() };
    assert!(raw_instantiate(&sink, name.as_ptr(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), &no_logger).is_null());
    assert!(sink.take().is_empty());

    // And a good call still works.
    let c = raw_instantiate(&sink, name.as_ptr(), raw::FMI2_CO_SIMULATION, guid.as_ptr(), &cb);
    assert!(!c.is_null());
    unsafe { (fmu().api().fmi2FreeInstance)(c) };
}

fn unknown_and_mistyped_vrs(version: FmiVersion) {
    let mut inst = initialized_as("types", version);
    let (mut r, mut i, mut b) = ([0.0], [0], [false]);
    assert_err(inst.get_real(&[99], &mut r), &inst, "unknown value reference 99");
    assert_err(inst.set_real(&[1_000_000], &r), &inst, "unknown value reference 1000000");
    assert_err(
        inst.get_real(&[vr::I_OUT], &mut r),
        &inst,
        "value reference 24 is the Integer variable 'i_out', not a Real",
    );
    assert_err(inst.get_integer(&[vr::Y1], &mut i), &inst, "the Real variable 'y1', not a Integer");
    assert_err(inst.get_boolean(&[vr::I_OUT], &mut b), &inst, "'i_out', not a Boolean");
    assert_err(inst.set_real(&[vr::I_IN], &[1.0]), &inst, "Integer variable 'i_in'");
    assert_err(inst.set_integer(&[vr::B_IN], &[1]), &inst, "Boolean variable 'b_in'");
    assert_err(inst.set_boolean(&[vr::U1], &[true]), &inst, "Real variable 'u1'");
    if version == FmiVersion::V2 {
        let (api, c) = (*inst.api(), inst.component());
        let mut s: *const c_char = null();
        unsafe {
            assert_refused(&inst, (api.fmi2GetString)(c, &vr::U1, 1, &mut s), "fmi2GetString", "'u1', not a String");
            assert_refused(
                &inst,
                (api.fmi2GetString)(c, &77, 1, &mut s),
                "fmi2GetString",
                "unknown value reference 77",
            );
            assert_refused(&inst, (api.fmi2SetString)(c, &77, 1, &s), "fmi2SetString", "unknown value reference 77");
        }
    }
}

fn setting_rules(version: FmiVersion) {
    let mut inst = instance_as("causality", version);
    // Parameters and inputs before and during initialization.
    inst.set_real(&[vr::K, vr::U1], &[3.0, 1.0]).unwrap();
    inst.set_integer(&[vr::DEBUG_FAIL_AT_STEP], &[0]).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[vr::K], &[4.0]).unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_err(
        inst.set_real(&[vr::K], &[5.0]),
        &inst,
        "variable 'k' (value reference 1) is a fixed parameter and cannot be set in state StepComplete",
    );
    assert_err(inst.set_real(&[vr::Y1], &[5.0]), &inst, "variable 'y1' (value reference 20) is an output");
    assert_err(inst.set_real(&[vr::U_SUM], &[5.0]), &inst, "variable 'u_sum' (value reference 30) is a local variable");
    assert_err(inst.set_integer(&[vr::I_OUT], &[5]), &inst, "'i_out' (value reference 24) is an output");
    assert_err(inst.set_boolean(&[vr::B_OUT], &[true]), &inst, "'b_out' (value reference 25) is an output");
    assert_err(
        inst.set_integer(&[vr::DEBUG_PANIC_AT_STEP], &[1]),
        &inst,
        "'debug_panic_at_step' (value reference 2) is a fixed parameter",
    );
    inst.set_real(&[vr::U1], &[2.0]).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    assert_eq!(inst.real(vr::K).unwrap(), 4.0);
    assert_eq!(inst.real(vr::Y_K).unwrap(), 8.0);
}

fn bounds_and_non_finite(version: FmiVersion) {
    let mut inst = instance_as("bounds", version);
    assert_err(
        inst.set_real(&[vr::K], &[10.5]),
        &inst,
        "value 10.5 for 'k' (value reference 1) is above its maximum 10",
    );
    assert_err(inst.set_real(&[vr::K], &[-11.0]), &inst, "is below its minimum -10");
    assert_err(
        inst.set_integer(&[vr::I_IN], &[1001]),
        &inst,
        "value 1001 for 'i_in' (value reference 13) is above its maximum 1000",
    );
    assert_err(inst.set_integer(&[vr::DEBUG_FAIL_AT_STEP], &[-1]), &inst, "below its minimum 0");
    assert_err(inst.set_real(&[vr::U1], &[f64::NAN]), &inst, "value NaN for 'u1' (value reference 10) is not finite");
    assert_err(inst.set_real(&[vr::U2], &[f64::INFINITY]), &inst, "value inf for 'u2'");
    assert_err(inst.set_real(&[vr::K], &[f64::NEG_INFINITY]), &inst, "for 'k' (value reference 1) is not finite");
    // One bad value refuses the whole call: u1 keeps its value.
    assert_err(inst.set_real(&[vr::U1, vr::K], &[7.0, 99.0]), &inst, "'k'");
    inst.set_real(&[vr::K], &[10.0]).unwrap();
    inst.set_real(&[vr::K], &[-10.0]).unwrap();
    inst.initialize(0.0, None).unwrap();
    assert_eq!(inst.real(vr::U1).unwrap(), 0.0);
    assert_eq!(inst.real(vr::K).unwrap(), -10.0);
}

fn step_checks(version: FmiVersion) {
    let mut inst = instance_as("steps", version);
    inst.initialize(0.0, Some(0.25)).unwrap();
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_err(inst.do_step(0.0, h), &inst, "communicationStepSize");
        assert_logged(&inst, &fname(&inst, "fmi2DoStep"), "must be finite and greater than 0");
    }
    assert_err(inst.do_step(f64::NAN, 0.1), &inst, "currentCommunicationPoint NaN is not finite");
    inst.do_step(0.0, 0.1).unwrap();
    assert_err(
        inst.do_step(0.2, 0.1),
        &inst,
        "currentCommunicationPoint 0.2 differs from the end of the last step 0.1",
    );
    assert_err(inst.do_step(0.0, 0.1), &inst, "currentCommunicationPoint 0 differs from the end of the last step 0.1");
    // Within the relative tolerance.
    inst.do_step(0.1 + 1e-13, 0.1).unwrap();
    let t = inst.last_successful_time().unwrap();
    assert!((t - 0.2).abs() < 1e-12);
    assert_err(inst.do_step(t, 0.1), &inst, "ends after the stop time 0.25");
    inst.do_step(t, 0.05).unwrap();
    let mut inst = instance_as("setup", version);
    if version == FmiVersion::V2 {
        let e = inst.setup_experiment(1.0, Some(0.5)).unwrap_err();
        assert_eq!(e.status, Status::Error);
        assert_logged(&inst, "fmi2SetupExperiment", "stopTime 0.5 must be finite and not before startTime 1");
        assert!(inst.setup_experiment(f64::NAN, None).is_err());
        assert_logged(&inst, "fmi2SetupExperiment", "startTime NaN is not finite");
    } else {
        // the experiment's times come with fmi3EnterInitializationMode
        inst.setup_experiment(1.0, Some(0.5)).unwrap();
        assert_err(inst.enter_initialization_mode(), &inst, "stopTime 0.5 must be finite and not before startTime 1");
        inst.setup_experiment(f64::NAN, None).unwrap();
        assert_err(inst.enter_initialization_mode(), &inst, "startTime NaN is not finite");
    }
    inst.initialize(2.0, None).unwrap();
    if version == FmiVersion::V2 {
        assert_eq!(inst.last_successful_time().unwrap(), 2.0);
    }
    assert!(inst.do_step(0.0, 0.1).is_err(), "the first step starts at the start time");
    inst.do_step(2.0, 0.1).unwrap();
    assert_eq!(inst.real(vr::T_END).unwrap(), 2.1);
}

fn model_error(version: FmiVersion) {
    let mut inst = instance_as("model-error", version);
    inst.set_integer(&[vr::DEBUG_FAIL_AT_STEP], &[2]).unwrap();
    inst.initialize(0.0, None).unwrap();
    inst.set_real(&[vr::U1], &[1.5]).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    let e = inst.do_step(0.1, 0.1).unwrap_err();
    assert_eq!(e.status, Status::Error);
    assert_logged(&inst, &fname(&inst, "fmi2DoStep"), "failed: debug_fail_at_step = 2 reached");
    // Only inspection and recovery now.
    assert_eq!(inst.real(vr::Y1).unwrap(), 1.5);
    inst.do_step(0.1, 0.1).unwrap_err();
    assert_logged(&inst, &fname(&inst, "fmi2DoStep"), "illegal call sequence in state Error");
    assert_err(inst.set_real(&[vr::U1], &[1.0]), &inst, "in state Error");
    assert_err(inst.terminate(), &inst, "in state Error");
    let s = inst.get_fmu_state().unwrap();
    inst.free_fmu_state(s).unwrap();
    inst.reset().unwrap();
    inst.initialize(0.0, None).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    inst.do_step(0.1, 0.1).unwrap();
    assert_eq!(inst.integer(vr::N_STEPS).unwrap(), 2);
}

fn model_panic(version: FmiVersion) {
    let mut inst = instance_as("panics", version);
    inst.set_integer(&[vr::DEBUG_PANIC_AT_STEP], &[3]).unwrap();
    inst.initialize(0.0, None).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    inst.do_step(0.1, 0.1).unwrap();
    let e = inst.do_step(0.2, 0.1).unwrap_err();
    assert_eq!(e.status, Status::Fatal);
    let last = inst.log().pop().unwrap();
    assert_eq!(last.status, Status::Fatal);
    let want = format!("internal error in {}: debug_panic_at_step = 3 reached", fname(&inst, "fmi2DoStep"));
    assert!(last.message.starts_with(&want), "{}", last.message);
    // Nothing but freeing is allowed any more.
    assert_err(inst.real(vr::Y1), &inst, "illegal call sequence in state Fatal");
    assert_err(inst.reset(), &inst, "in state Fatal");
    drop(inst);
    // Other instances are unaffected.
    let mut other = initialized_as("after-panic", version);
    other.do_step(0.0, 0.1).unwrap();
    other.do_step(0.1, 0.1).unwrap();
    other.do_step(0.2, 0.1).unwrap();
}

#[test]
fn logger_gets_the_exact_environment_and_a_copied_name() {
    // The host scribbles over and frees the name buffer right after
    // fmi2Instantiate, and the name contains printf conversions.
    let name = "alpha %s %d 100%";
    let mut inst = fmu().instantiate_with(name, GUID, true).unwrap();
    inst.set_debug_logging(true, &["logEvents"]).unwrap();
    inst.set_debug_logging(true, &["no-such-category 5%"]).unwrap_err();
    inst.initialize(0.0, None).unwrap();
    inst.set_boolean(&[vr::B_IN], &[true]).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    inst.do_step(1.0, 0.1).unwrap_err();
    let log = inst.log();
    assert!(log.len() >= 3, "{log:?}");
    for r in &log {
        assert_eq!(r.env, inst.environment() as usize, "componentEnvironment of {r:?}");
        assert_eq!(r.instance_name, name);
    }
    assert!(
        log.iter().any(|r| r.message == "fmi2SetDebugLogging: unknown log category 'no-such-category 5%'"),
        "{log:?}"
    );
    assert!(log.iter().any(|r| r.category == "logEvents" && r.message.contains("b_in changed to true")), "{log:?}");
    assert!(host::stray_log_records().is_empty());
}

#[test]
fn debug_logging_switches_categories_but_errors_always_pass() {
    let mut inst = instance("quiet");
    inst.initialize(0.0, None).unwrap();
    inst.set_boolean(&[vr::B_IN], &[true]).unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    assert!(inst.log().is_empty(), "events are off by default");
    inst.set_debug_logging(true, &["logEvents"]).unwrap();
    inst.set_boolean(&[vr::B_IN], &[false]).unwrap();
    inst.do_step(0.1, 0.1).unwrap();
    let r = inst.take_log().pop().expect("event logged");
    assert_eq!((r.category.as_str(), r.status), ("logEvents", Status::Ok));
    inst.set_debug_logging(false, &[]).unwrap();
    inst.set_boolean(&[vr::B_IN], &[true]).unwrap();
    inst.do_step(0.2, 0.1).unwrap();
    assert!(inst.log().is_empty(), "all categories off");
    inst.do_step(0.2, -1.0).unwrap_err();
    assert_logged(&inst, "fmi2DoStep", "communicationStepSize -1");
    // logAll traces the calls.
    inst.take_log();
    inst.set_debug_logging(true, &["logAll"]).unwrap();
    inst.do_step(0.3, 0.1).unwrap();
    assert!(inst.log().iter().any(|r| r.category == "logAll" && r.message == "fmi2DoStep"));
}

#[test]
fn two_instances_in_two_threads_are_independent() {
    let fmu = fmu();
    let handles: Vec<_> = (0..2)
        .map(|n| {
            let fmu = Arc::clone(&fmu);
            std::thread::spawn(move || {
                let mut inst = fmu.instantiate_with(&format!("thread-{n}"), GUID, false).unwrap();
                let k = 1.0 + n as f64;
                inst.set_real(&[vr::K], &[k]).unwrap();
                inst.initialize(0.0, None).unwrap();
                for s in 0..2000 {
                    let u = (s * (n + 1)) as f64;
                    inst.set_real(&[vr::U1], &[u]).unwrap();
                    inst.do_step(s as f64 * 1e-3, 1e-3).unwrap();
                    assert_eq!(inst.real(vr::Y_K).unwrap(), k * u);
                }
                if n == 1 {
                    inst.do_step(0.0, 1e-3).unwrap_err();
                }
                (inst.integer(vr::N_STEPS).unwrap(), inst.log().len(), inst.real(vr::X_INT).unwrap())
            })
        })
        .collect();
    let results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(results[0].0, 2000);
    assert_eq!(results[1].0, 2000);
    assert_eq!(results[0].1, 0, "no message of thread 1 reached thread 0");
    assert_eq!(results[1].1, 1);
    assert!((results[1].2 - 2.0 * results[0].2).abs() < 1e-9 * results[1].2);
}

fn state_rollback(version: FmiVersion) {
    let mut inst = initialized_as("rollback", version);
    run(&mut inst, 0, 10);
    let t10 = inst.last_successful_time().unwrap();
    let mut state = inst.get_fmu_state().unwrap();
    let first = run(&mut inst, 10, 30);
    inst.set_fmu_state(&state).unwrap();
    if version == FmiVersion::V2 {
        // fmi2GetRealStatus (FMI 3.0 has no status functions)
        assert_eq!(inst.last_successful_time().unwrap().to_bits(), t10.to_bits());
    }
    let again = run(&mut inst, 10, 30);
    assert_eq!(first, again);
    // Overwrite the state in place and roll back to step 30.
    inst.update_fmu_state(&mut state).unwrap();
    let tail = run(&mut inst, 30, 40);
    inst.set_fmu_state(&state).unwrap();
    assert_eq!(run(&mut inst, 30, 40), tail);
    inst.free_fmu_state(state).unwrap();
    // Restoring a state taken in Instantiated returns there.
    let mut fresh = instance_as("rollback-2", version);
    let s0 = fresh.get_fmu_state().unwrap();
    fresh.initialize(0.0, None).unwrap();
    fresh.do_step(0.0, 0.1).unwrap();
    fresh.set_fmu_state(&s0).unwrap();
    assert_err(fresh.do_step(0.1, 0.1), &fresh, "in state Instantiated");
    fresh.free_fmu_state(s0).unwrap();
}

fn serialized_state_continues(version: FmiVersion) {
    let mut a = initialized_as("serialize-a", version);
    run(&mut a, 0, 25);
    let bytes = serialized_state(&mut a);
    let expected = run(&mut a, 25, 60);

    let mut b = instance_as("serialize-b", version);
    let s = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&s).unwrap();
    b.free_fmu_state(s).unwrap();
    assert_eq!(run(&mut b, 25, 60), expected);

    if version == FmiVersion::V3 {
        return; // the raw buffer checks below: FMI 2.0 (tests/fmi3_abi.rs serializes through FMI 3.0)
    }
    // A larger buffer than needed is padded and still reads back.
    let s = b.get_fmu_state().unwrap();
    let (api, c) = (*b.api(), b.component());
    let mut size = 0;
    let mut buf = vec![0 as c_char; 0];
    unsafe {
        assert_eq!((api.fmi2SerializedFMUstateSize)(c, s.as_ptr(), &mut size), OK);
        buf.resize(size + 16, 0);
        assert_eq!((api.fmi2SerializeFMUstate)(c, s.as_ptr(), buf.as_mut_ptr(), size + 16), OK);
        let mut s2: raw::fmi2FMUstate = null_mut();
        assert_eq!((api.fmi2DeSerializeFMUstate)(c, buf.as_ptr(), size + 16, &mut s2), OK);
        assert_eq!((api.fmi2FreeFMUstate)(c, &mut s2), OK);
        assert_refused(
            &b,
            (api.fmi2SerializeFMUstate)(c, s.as_ptr(), buf.as_mut_ptr(), size - 1),
            "fmi2SerializeFMUstate",
            "is smaller than the serialized state",
        );
    }
    b.free_fmu_state(s).unwrap();
}

fn corrupt_blobs(version: FmiVersion) {
    let mut inst = initialized_as("blobs", version);
    run(&mut inst, 0, 5);
    let bytes = serialized_state(&mut inst);
    let text = String::from_utf8(bytes.clone()).unwrap();
    assert!(text.starts_with("{\"format\":\"dht-fmi-fmustate\",\"version\":1"), "{text}");

    let cases: Vec<(Vec<u8>, &str)> = vec![
        (bytes[..bytes.len() / 2].to_vec(), "truncated or corrupt"),
        (b"\x00\x01garbage".to_vec(), "truncated or corrupt"),
        (Vec::new(), "truncated or corrupt"),
        (
            text.replace(GUID, "{11111111-2222-3333-4444-555555555555}").into_bytes(),
            "state belongs to model 'DhtPassthrough' (GUID {11111111",
        ),
        (
            text.replace("\"model_identifier\":\"DhtPassthrough\"", "\"model_identifier\":\"DhtPlant\"").into_bytes(),
            "state belongs to model 'DhtPlant'",
        ),
        (text.replace("\"version\":1", "\"version\":2").into_bytes(), "version 2 is not"),
        (text.replace("\"n_steps\":5", "\"n_steps\":\"five\"").into_bytes(), "corrupt serialized FMU state"),
    ];
    for (blob, msg) in cases {
        assert_err(inst.deserialize_fmu_state(&blob), &inst, msg);
    }
    // The instance is untouched and goes on.
    run(&mut inst, 5, 8);
}

#[test]
fn foreign_fmu_state_pointer_is_refused() {
    let mut inst = initialized("foreign");
    let mut junk = [0u64; 16];
    let (api, c) = (*inst.api(), inst.component());
    unsafe {
        assert_refused(
            &inst,
            (api.fmi2SetFMUstate)(c, junk.as_mut_ptr().cast()),
            "fmi2SetFMUstate",
            "FMUstate is not a live FMU state of this FMU",
        );
        let mut p: raw::fmi2FMUstate = junk.as_mut_ptr().cast();
        assert_refused(&inst, (api.fmi2FreeFMUstate)(c, &mut p), "fmi2FreeFMUstate", "not a live FMU state");
    }
    inst.do_step(0.0, 0.1).unwrap();
}

#[test]
fn unsupported_functions_log_why_and_return_error() {
    let mut inst = initialized("unsupported");
    let (api, c) = (*inst.api(), inst.component());
    let v = [vr::Y1];
    let mut r = [0.0];
    let order = [1];
    unsafe {
        assert_refused(
            &inst,
            (api.fmi2GetDirectionalDerivative)(c, v.as_ptr(), 1, v.as_ptr(), 1, r.as_ptr(), r.as_mut_ptr()),
            "fmi2GetDirectionalDerivative",
            "not supported",
        );
        assert_refused(
            &inst,
            (api.fmi2SetRealInputDerivatives)(c, v.as_ptr(), 1, order.as_ptr(), r.as_ptr()),
            "fmi2SetRealInputDerivatives",
            "not supported",
        );
        assert_refused(
            &inst,
            (api.fmi2GetRealOutputDerivatives)(c, v.as_ptr(), 1, order.as_ptr(), r.as_mut_ptr()),
            "fmi2GetRealOutputDerivatives",
            "not supported",
        );
        assert_refused(&inst, (api.fmi2CancelStep)(c), "fmi2CancelStep", "not supported: fmi2DoStep is synchronous");
    }
    inst.do_step(0.0, 0.1).unwrap();
}

#[test]
fn status_queries() {
    let mut inst = fmu().instantiate_with("status", GUID, true).unwrap();
    inst.initialize(0.5, None).unwrap();
    inst.do_step(0.5, 0.25).unwrap();
    assert_eq!(inst.last_successful_time().unwrap(), 0.75);
    let (api, c) = (*inst.api(), inst.component());
    unsafe {
        let mut st = -1;
        assert_eq!((api.fmi2GetStatus)(c, raw::FMI2_DO_STEP_STATUS, &mut st), DISCARD);
        assert_logged(&inst, "fmi2GetStatus", "fmi2DoStepStatus is not available");
        let mut b = -1;
        assert_eq!((api.fmi2GetBooleanStatus)(c, raw::FMI2_TERMINATED, &mut b), OK);
        assert_eq!(b, 0);
        let mut s: *const c_char = null();
        assert_eq!((api.fmi2GetStringStatus)(c, raw::FMI2_PENDING_STATUS, &mut s), DISCARD);
        let mut i = 0;
        assert_refused(
            &inst,
            (api.fmi2GetIntegerStatus)(c, raw::FMI2_DO_STEP_STATUS, &mut i),
            "fmi2GetIntegerStatus",
            "status kind 0 (fmi2DoStepStatus) is not defined",
        );
        let mut r = 0.0;
        assert_refused(
            &inst,
            (api.fmi2GetRealStatus)(c, 42, &mut r),
            "fmi2GetRealStatus",
            "status kind 42 (an invalid fmi2StatusKind)",
        );
        assert_refused(&inst, (api.fmi2GetStatus)(c, raw::FMI2_TERMINATED, &mut st), "fmi2GetStatus", "fmi2Terminated");
    }
    inst.terminate().unwrap();
    assert_eq!(inst.last_successful_time().unwrap(), 0.75);
}
