//! The FMI 3.0 interface of the four shipped FMUs through raw C calls (the
//! library of each packaged FMU, which exports both interfaces; the
//! fmi3 signatures declared here from the standard's header), against the
//! FMI 2.0 interface through `host`:
//!
//! - the same call sequence (initialize, every input set to the same seeded
//!   values, step, every output read) through both interfaces gives the same
//!   outputs bit for bit, for 2000 steps of 10 ms;
//! - an FMU state serialized through FMI 3.0 deserializes through FMI 2.0
//!   (and the other way) and the run continues bit for bit;
//! - instances in threads equal the lone run;
//! - bad calls (no logger, a wrong instantiation token, event mode, a step
//!   before initialization, nValues not nValueReferences, an unknown value
//!   reference, null output pointers of fmi3DoStep, unsupported functions,
//!   Model Exchange instantiation): fmi3Error or NULL with a message naming
//!   the fmi3 function, and the instance goes on.

mod common;

use common::*;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::{Arc, Mutex};

type Inst = *mut c_void;
type Vr = u32;
type Status = c_int;
type LogCb = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);
type Instantiate = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const Vr,
    usize,
    *mut c_void,
    Option<LogCb>,
    Option<unsafe extern "C" fn()>,
) -> Inst;
type InstantiateMe =
    unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, bool, bool, *mut c_void, Option<LogCb>) -> Inst;
type EnterInit = unsafe extern "C" fn(Inst, bool, f64, f64, bool, f64) -> Status;
type Simple = unsafe extern "C" fn(Inst) -> Status;
type GetF64 = unsafe extern "C" fn(Inst, *const Vr, usize, *mut f64, usize) -> Status;
type SetF64 = unsafe extern "C" fn(Inst, *const Vr, usize, *const f64, usize) -> Status;
type GetI32 = unsafe extern "C" fn(Inst, *const Vr, usize, *mut i32, usize) -> Status;
type SetI32 = unsafe extern "C" fn(Inst, *const Vr, usize, *const i32, usize) -> Status;
type GetI64 = unsafe extern "C" fn(Inst, *const Vr, usize, *mut i64, usize) -> Status;
type SetI64 = unsafe extern "C" fn(Inst, *const Vr, usize, *const i64, usize) -> Status;
type GetBool = unsafe extern "C" fn(Inst, *const Vr, usize, *mut bool, usize) -> Status;
type SetBool = unsafe extern "C" fn(Inst, *const Vr, usize, *const bool, usize) -> Status;
type DoStep = unsafe extern "C" fn(Inst, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
type GetState = unsafe extern "C" fn(Inst, *mut *mut c_void) -> Status;
type StateSize = unsafe extern "C" fn(Inst, *mut c_void, *mut usize) -> Status;
type Serialize = unsafe extern "C" fn(Inst, *mut c_void, *mut u8, usize) -> Status;
type Deserialize = unsafe extern "C" fn(Inst, *const u8, usize, *mut *mut c_void) -> Status;
type SetState = unsafe extern "C" fn(Inst, *mut c_void) -> Status;
type Free = unsafe extern "C" fn(Inst);

const OK: Status = 0;
const ERROR: Status = 3;

/// The fmi3 functions of one library.
struct Api3 {
    _lib: libloading::Library,
    instantiate: Instantiate,
    instantiate_me: InstantiateMe,
    enter_init: EnterInit,
    exit_init: Simple,
    enter_event_mode: Simple,
    terminate: Simple,
    get_f64: GetF64,
    set_f64: SetF64,
    get_i32: GetI32,
    set_i32: SetI32,
    get_i64: GetI64,
    set_i64: SetI64,
    get_bool: GetBool,
    set_bool: SetBool,
    do_step: DoStep,
    get_state: GetState,
    state_size: StateSize,
    serialize: Serialize,
    deserialize: Deserialize,
    set_state: SetState,
    free: Free,
}

impl Api3 {
    fn load(l: &Loaded) -> Api3 {
        // SAFETY: the FMU's own library (already loaded by host); the
        // symbols have the signatures of the FMI 3.0 header.
        unsafe {
            let lib = libloading::Library::new(l.fmu.binary_path()).expect("load the library");
            macro_rules! sym {
                ($n:literal) => {
                    *lib.get($n).expect(std::str::from_utf8($n).unwrap())
                };
            }
            Api3 {
                instantiate: sym!(b"fmi3InstantiateCoSimulation"),
                instantiate_me: sym!(b"fmi3InstantiateModelExchange"),
                enter_init: sym!(b"fmi3EnterInitializationMode"),
                exit_init: sym!(b"fmi3ExitInitializationMode"),
                enter_event_mode: sym!(b"fmi3EnterEventMode"),
                terminate: sym!(b"fmi3Terminate"),
                get_f64: sym!(b"fmi3GetFloat64"),
                set_f64: sym!(b"fmi3SetFloat64"),
                get_i32: sym!(b"fmi3GetInt32"),
                set_i32: sym!(b"fmi3SetInt32"),
                get_i64: sym!(b"fmi3GetInt64"),
                set_i64: sym!(b"fmi3SetInt64"),
                get_bool: sym!(b"fmi3GetBoolean"),
                set_bool: sym!(b"fmi3SetBoolean"),
                do_step: sym!(b"fmi3DoStep"),
                get_state: sym!(b"fmi3GetFMUState"),
                state_size: sym!(b"fmi3SerializedFMUStateSize"),
                serialize: sym!(b"fmi3SerializeFMUState"),
                deserialize: sym!(b"fmi3DeserializeFMUState"),
                set_state: sym!(b"fmi3SetFMUState"),
                free: sym!(b"fmi3FreeInstance"),
                _lib: lib,
            }
        }
    }
}

/// Messages of one instance (its instanceEnvironment).
type Log = Mutex<Vec<String>>;

unsafe extern "C" fn logger(env: *mut c_void, _status: Status, _category: *const c_char, message: *const c_char) {
    let log = &*(env as *const Log);
    log.lock().unwrap().push(CStr::from_ptr(message).to_string_lossy().into_owned());
}

/// An FMI 3.0 instance with its log.
struct I3<'a> {
    api: &'a Api3,
    c: Inst,
    log: Box<Log>,
}

impl<'a> I3<'a> {
    fn new(api: &'a Api3, l: &Loaded, name: &str) -> I3<'a> {
        let log: Box<Log> = Box::default();
        let name = CString::new(name).unwrap();
        let token = CString::new(l.guid.as_str()).unwrap();
        let res = l.fmu.binary_path().parent().unwrap().parent().unwrap().parent().unwrap().join("resources");
        let res = CString::new(format!("{}/", res.display())).unwrap();
        let env = &*log as *const Log as *mut c_void;
        // SAFETY: valid strings, logger and environment that outlive the instance.
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                res.as_ptr(),
                false,
                false,
                false,
                false,
                null(),
                0,
                env,
                Some(logger),
                None,
            )
        };
        assert!(!c.is_null(), "fmi3InstantiateCoSimulation failed: {:?}", log.lock().unwrap());
        I3 { api, c, log }
    }

    fn init(&mut self) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!((self.api.enter_init)(self.c, false, 0.0, 0.0, false, 0.0), OK, "{:?}", self.log());
            assert_eq!((self.api.exit_init)(self.c), OK, "{:?}", self.log());
        }
    }

    fn log(&self) -> Vec<String> {
        self.log.lock().unwrap().clone()
    }

    fn logged(&self, text: &str) -> bool {
        self.log().iter().any(|m| m.contains(text))
    }
}

impl Drop for I3<'_> {
    fn drop(&mut self) {
        // SAFETY: the live instance, freed once.
        unsafe { (self.api.free)(self.c) }
    }
}

/// Value references and values of the inputs of one step: Reals, Integers, Booleans.
type Inputs = (Vec<u32>, Vec<f64>, Vec<u32>, Vec<i32>, Vec<u32>, Vec<bool>);

/// The seeded inputs of step `k` (Reals in a band around their start, Integers and Booleans in their ranges).
fn inputs_at(l: &Loaded, k: usize) -> Inputs {
    let mut rng = Rng::new(k as u64 ^ 0x5eed);
    let ins: Vec<&Var> = l.vars.iter().filter(|v| v.causality == Causality::Input).collect();
    let (mut rv, mut rx, mut iv, mut ix, mut bv, mut bx) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    for v in ins {
        match v.ty {
            Ty::Real => {
                rv.push(v.vr);
                rx.push(v.start.unwrap_or(0.0) + rng.range(0.0, 5.0));
            }
            Ty::Integer => {
                let (a, b) = (v.min.unwrap_or(0.0) as i32, v.max.unwrap_or(2.0) as i32);
                iv.push(v.vr);
                ix.push(a + rng.below((b - a + 1) as usize) as i32);
            }
            Ty::Boolean => {
                bv.push(v.vr);
                bx.push(rng.below(2) == 1);
            }
            Ty::String => {}
        }
    }
    (rv, rx, iv, ix, bv, bx)
}

/// The value references of the Enumeration variables of the FMI 3.0
/// archive of `l` (read and written with fmi3Get/SetInt64).
fn enumerations(l: &Loaded) -> Vec<u32> {
    let l3 = load_as(l.id, host::FmiVersion::V3);
    l3.fmu.variables().iter().filter(|v| v.base_type == host::BaseType::Enumeration).map(|v| v.vr).collect()
}

/// `vrs` split into (Int32 positions, their vrs, Enumeration positions, their vrs).
fn split(vrs: &[u32], enums: &[u32]) -> (Vec<usize>, Vec<u32>, Vec<usize>, Vec<u32>) {
    let (mut p32, mut v32, mut p64, mut v64) = (vec![], vec![], vec![], vec![]);
    for (k, &vr) in vrs.iter().enumerate() {
        if enums.contains(&vr) {
            p64.push(k);
            v64.push(vr);
        } else {
            p32.push(k);
            v32.push(vr);
        }
    }
    (p32, v32, p64, v64)
}

/// Every output after each of `n` steps from step `k0`, through FMI 3.0
/// (the Integers through fmi3GetInt32, the Enumerations through fmi3GetInt64).
fn run3(i: &mut I3, l: &Loaded, k0: usize, n: usize) -> Vec<u64> {
    let (ro, io, bo) = (l.outputs(Ty::Real), l.outputs(Ty::Integer), l.outputs(Ty::Boolean));
    let enums = enumerations(l);
    let (op32, ov32, op64, ov64) = split(&io, &enums);
    let mut out = Vec::new();
    let mut t = (0..k0).fold(0.0, |t, _| t + 0.01);
    for k in k0..k0 + n {
        let (rv, rx, iv, ix, bv, bx) = inputs_at(l, k);
        let (ip32, iv32, ip64, iv64) = split(&iv, &enums);
        let ix32: Vec<i32> = ip32.iter().map(|&p| ix[p]).collect();
        let ix64: Vec<i64> = ip64.iter().map(|&p| i64::from(ix[p])).collect();
        let (mut r, mut n_, mut b) = (vec![0.0; ro.len()], vec![0; io.len()], vec![false; bo.len()]);
        let (mut o32, mut o64) = (vec![0i32; ov32.len()], vec![0i64; ov64.len()]);
        let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: a live instance; arrays of the given lengths.
        unsafe {
            assert_eq!((i.api.set_f64)(i.c, rv.as_ptr(), rv.len(), rx.as_ptr(), rx.len()), OK, "{:?}", i.log());
            assert_eq!((i.api.set_i32)(i.c, iv32.as_ptr(), iv32.len(), ix32.as_ptr(), ix32.len()), OK, "{:?}", i.log());
            assert_eq!((i.api.set_i64)(i.c, iv64.as_ptr(), iv64.len(), ix64.as_ptr(), ix64.len()), OK, "{:?}", i.log());
            assert_eq!((i.api.set_bool)(i.c, bv.as_ptr(), bv.len(), bx.as_ptr(), bx.len()), OK, "{:?}", i.log());
            assert_eq!(
                (i.api.do_step)(i.c, t, 0.01, true, &mut ev, &mut term, &mut early, &mut last),
                OK,
                "{:?}",
                i.log()
            );
            assert_eq!((i.api.get_f64)(i.c, ro.as_ptr(), ro.len(), r.as_mut_ptr(), r.len()), OK);
            assert_eq!(
                (i.api.get_i32)(i.c, ov32.as_ptr(), ov32.len(), o32.as_mut_ptr(), o32.len()),
                OK,
                "{:?}",
                i.log()
            );
            assert_eq!(
                (i.api.get_i64)(i.c, ov64.as_ptr(), ov64.len(), o64.as_mut_ptr(), o64.len()),
                OK,
                "{:?}",
                i.log()
            );
            assert_eq!((i.api.get_bool)(i.c, bo.as_ptr(), bo.len(), b.as_mut_ptr(), b.len()), OK);
        }
        for (&p, &x) in op32.iter().zip(&o32) {
            n_[p] = x;
        }
        for (&p, &x) in op64.iter().zip(&o64) {
            n_[p] = i32::try_from(x).expect("a code in the 32-bit range");
        }
        t += 0.01;
        assert!(!ev && !term && !early && last == t, "step {k}: {ev} {term} {early} {last}");
        out.extend(r.iter().map(|x| x.to_bits()));
        out.extend(n_.iter().map(|&x| x as u32 as u64));
        out.extend(b.iter().map(|&x| x as u64));
    }
    out
}

/// The same through FMI 2.0 (host).
fn run2(i: &mut host::Instance, l: &Loaded, k0: usize, n: usize) -> Vec<u64> {
    let (ro, io, bo) = (l.outputs(Ty::Real), l.outputs(Ty::Integer), l.outputs(Ty::Boolean));
    let mut out = Vec::new();
    let mut t = (0..k0).fold(0.0, |t, _| t + 0.01);
    for k in k0..k0 + n {
        let (rv, rx, iv, ix, bv, bx) = inputs_at(l, k);
        i.set_real(&rv, &rx).unwrap();
        i.set_integer(&iv, &ix).unwrap();
        i.set_boolean(&bv, &bx).unwrap();
        i.do_step(t, 0.01).unwrap();
        t += 0.01;
        let (mut r, mut n_, mut b) = (vec![0.0; ro.len()], vec![0; io.len()], vec![false; bo.len()]);
        i.get_real(&ro, &mut r).unwrap();
        i.get_integer(&io, &mut n_).unwrap();
        i.get_boolean(&bo, &mut b).unwrap();
        out.extend(r.iter().map(|x| x.to_bits()));
        out.extend(n_.iter().map(|&x| x as u32 as u64));
        out.extend(b.iter().map(|&x| x as u64));
    }
    out
}

const SHIPPED: [&str; 4] = [PLANT, COORDINATED, BASELINE, CYCLE];

#[test]
fn both_interfaces_give_the_same_outputs_and_share_fmu_states() {
    for id in SHIPPED {
        let l = load(id);
        let api = Api3::load(&l);
        let mut a = I3::new(&api, &l, "three");
        a.init();
        let mut b = l.instantiate("two");
        b.initialize(0.0, None).unwrap();
        let first3 = run3(&mut a, &l, 0, 1000);
        assert_eq!(first3, run2(&mut b, &l, 0, 1000), "{id}: FMI 3.0 and FMI 2.0 differ");

        // an FMI 3.0 state, serialized, into a fresh FMI 2.0 instance, and the other way
        let mut s: *mut c_void = null_mut();
        let mut size = 0usize;
        // SAFETY: a live instance; the buffer has the size the FMU gave.
        let bytes = unsafe {
            assert_eq!((api.get_state)(a.c, &mut s), OK);
            assert_eq!((api.state_size)(a.c, s, &mut size), OK);
            let mut buf = vec![0u8; size];
            assert_eq!((api.serialize)(a.c, s, buf.as_mut_ptr(), size), OK);
            buf
        };
        let rest3 = run3(&mut a, &l, 1000, 1000);
        let mut c = l.instantiate("two-from-three");
        let st = c.deserialize_fmu_state(&bytes).unwrap();
        c.set_fmu_state(&st).unwrap();
        assert_eq!(run2(&mut c, &l, 1000, 1000), rest3, "{id}: FMI 2.0 from an FMI 3.0 state");
        let st2 = b.get_fmu_state().unwrap();
        let bytes2 = b.serialize_fmu_state(&st2).unwrap();
        let mut d = I3::new(&api, &l, "three-from-two");
        let mut s2: *mut c_void = null_mut();
        // SAFETY: a live instance and a serialized state of its model.
        unsafe {
            assert_eq!((api.deserialize)(d.c, bytes2.as_ptr(), bytes2.len(), &mut s2), OK, "{:?}", d.log());
            assert_eq!((api.set_state)(d.c, s2), OK);
            // restore a's state and rerun: bit for bit
            assert_eq!((api.set_state)(a.c, s), OK);
        }
        assert_eq!(run3(&mut d, &l, 1000, 1000), rest3, "{id}: FMI 3.0 from an FMI 2.0 state");
        assert_eq!(run3(&mut a, &l, 1000, 1000), rest3, "{id}: FMI 3.0 state restored");
        // SAFETY: live instances.
        unsafe {
            assert_eq!((api.terminate)(a.c), OK);
        }
    }
}

#[test]
fn instances_in_threads_match_a_lone_instance() {
    let l = load(PLANT);
    let api = Arc::new(Api3::load(&l));
    let reference = {
        let mut a = I3::new(&api, &l, "alone");
        a.init();
        Arc::new(run3(&mut a, &l, 0, 500))
    };
    let handles: Vec<_> = (0..4)
        .map(|n| {
            let (l, api, reference) = (Arc::clone(&l), Arc::clone(&api), Arc::clone(&reference));
            std::thread::spawn(move || {
                let mut insts: Vec<I3> = (0..2).map(|k| I3::new(&api, &l, &format!("t{n}-{k}"))).collect();
                for i in &mut insts {
                    i.init();
                }
                for i in &mut insts {
                    assert_eq!(run3(i, &l, 0, 500), *reference, "thread {n}");
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

#[test]
fn bad_calls_are_fmi3_error_with_a_message() {
    let l = load(CYCLE);
    let api = Api3::load(&l);
    let log: Box<Log> = Box::default();
    let env = &*log as *const Log as *mut c_void;
    // SAFETY: valid or deliberately wrong arguments of the declared types; no instance is made.
    unsafe {
        assert!((api.instantiate)(
            c"x".as_ptr(),
            c"{wrong}".as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            env,
            None,
            None
        )
        .is_null());
        let token = CString::new(l.guid.as_str()).unwrap();
        assert!((api.instantiate)(
            c"x".as_ptr(),
            c"{wrong}".as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            env,
            Some(logger),
            None
        )
        .is_null());
        assert!((api.instantiate)(
            c"x".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            true,
            false,
            null(),
            0,
            env,
            Some(logger),
            None
        )
        .is_null());
        assert!((api.instantiate_me)(c"x".as_ptr(), token.as_ptr(), null(), false, false, env, Some(logger)).is_null());
        assert_eq!((api.do_step)(null_mut(), 0.0, 0.01, true, null_mut(), null_mut(), null_mut(), null_mut()), ERROR);
    }
    let msgs = log.lock().unwrap().clone();
    for text in [
        "fmi3InstantiateCoSimulation: instantiationToken '{wrong}' does not match",
        "eventModeUsed is true",
        "fmi3InstantiateModelExchange: ",
    ] {
        assert!(msgs.iter().any(|m| m.contains(text)), "{text:?} not in {msgs:?}");
    }

    let mut i = I3::new(&api, &l, "calls");
    let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
    let mut y = [0.0f64; 2];
    // SAFETY: a live instance; arrays at least as long as the counts passed.
    unsafe {
        assert_eq!((api.do_step)(i.c, 0.0, 0.01, true, &mut ev, &mut term, &mut early, &mut last), ERROR);
        assert!(i.logged("fmi3DoStep: illegal call sequence in state Instantiated"), "{:?}", i.log());
        i.init();
        assert_eq!((api.get_f64)(i.c, [1u32, 2].as_ptr(), 2, y.as_mut_ptr(), 1), ERROR);
        assert!(i.logged("fmi3GetFloat64: nValues = 1 differs from nValueReferences = 2"), "{:?}", i.log());
        assert_eq!((api.get_f64)(i.c, [999u32].as_ptr(), 1, y.as_mut_ptr(), 1), ERROR);
        assert!(i.logged("fmi3GetFloat64: unknown value reference 999"), "{:?}", i.log());
        assert_eq!((api.get_f64)(i.c, [10u32].as_ptr(), 1, y.as_mut_ptr(), 1), ERROR);
        assert!(i.logged("'cycle_file', not a Real"), "{:?}", i.log());
        assert_eq!((api.do_step)(i.c, 0.0, 0.01, true, &mut ev, &mut term, null_mut(), &mut last), ERROR);
        assert!(i.logged("fmi3DoStep: argument 'earlyReturn' is a null pointer"), "{:?}", i.log());
        assert_eq!((api.enter_event_mode)(i.c), ERROR);
        assert!(i.logged("fmi3EnterEventMode: not supported"), "{:?}", i.log());
        // the instance goes on after the refusals
        assert_eq!((api.do_step)(i.c, 0.0, 0.01, true, &mut ev, &mut term, &mut early, &mut last), OK);
        assert_eq!(last, 0.01);
        assert_eq!((api.get_f64)(i.c, [1u32, 2].as_ptr(), 2, y.as_mut_ptr(), 2), OK);
    }
}

/// The controller's `mode` is an Enumeration in FMI 3.0: fmi3GetInt64
/// reads it (the FMI 2.0 Integer's code), fmi3GetInt32 refuses it naming
/// fmi3GetInt64; fmi3GetInt64 refuses the Int32 alive counter of the
/// plant's frames on the controller's side, fmi3SetInt64 a value outside
/// the 32-bit range, and an unknown value reference: fmi3Error with a
/// message naming fmi3GetInt64 / fmi3SetInt64, and the instance goes on.
#[test]
fn enumerations_are_int64_and_int32_is_refused_for_them() {
    let l = load(COORDINATED);
    let l3 = load_as(COORDINATED, host::FmiVersion::V3);
    let api = Api3::load(&l);
    let var3 = |name: &str| l3.fmu.variable(name).unwrap_or_else(|| panic!("no {name}")).clone();
    let mode = var3("mode");
    assert_eq!(mode.base_type, host::BaseType::Enumeration);
    let sync_cmd = var3("sync_cmd");
    assert_eq!(sync_cmd.base_type, host::BaseType::Enumeration);
    let alive =
        l3.fmu.variables().iter().find(|v| v.base_type == host::BaseType::Integer).expect("an Int32 variable").clone();
    let mut i = I3::new(&api, &l, "enum");
    i.init();
    let mut two = host::Fmu::load(host::packaged_fmu(COORDINATED)).unwrap().instantiate("enum-fmi2").unwrap();
    two.initialize(0.0, None).unwrap();
    let (mut x64, mut x32) = ([0i64], [0i32]);
    // SAFETY: a live instance; arrays of the given lengths.
    unsafe {
        assert_eq!((api.get_i64)(i.c, &mode.vr, 1, x64.as_mut_ptr(), 1), OK, "{:?}", i.log());
        assert_eq!(x64[0], i64::from(two.integer(mode.vr).unwrap()));
        assert_eq!((api.get_i32)(i.c, &mode.vr, 1, x32.as_mut_ptr(), 1), ERROR);
        assert!(
            i.logged(&format!(
                "fmi3GetInt32: value reference {} is the Enumeration variable 'mode', not an Int32 (use fmi3GetInt64",
                mode.vr
            )),
            "{:?}",
            i.log()
        );
        assert_eq!((api.get_i64)(i.c, &alive.vr, 1, x64.as_mut_ptr(), 1), ERROR);
        assert!(
            i.logged(&format!(
                "fmi3GetInt64: value reference {} is the Int32 variable '{}', not an Enumeration",
                alive.vr, alive.name
            )),
            "{:?}",
            i.log()
        );
        assert_eq!((api.get_i64)(i.c, &999, 1, x64.as_mut_ptr(), 1), ERROR);
        assert!(i.logged("fmi3GetInt64: unknown value reference 999"), "{:?}", i.log());
        assert_eq!((api.set_i64)(i.c, &mode.vr, 1, &(1i64 << 40), 1), ERROR);
        assert!(i.logged("fmi3SetInt64: value 1099511627776 for value reference"), "{:?}", i.log());
        assert_eq!((api.set_i32)(i.c, &mode.vr, 1, &1, 1), ERROR);
        assert!(i.logged("fmi3SetInt32: value reference"), "{:?}", i.log());
        // the instance goes on: reading the mode again works
        assert_eq!((api.get_i64)(i.c, &mode.vr, 1, x64.as_mut_ptr(), 1), OK);
    }
}

/// FMI 3.0's independent variable `time` (value reference 0): fmi3GetFloat64
/// reads the start time after initialization and the end of each step
/// (fmusim reads it so), alone or among other value references;
/// fmi3SetFloat64 refuses it with a message and changes nothing.
#[test]
fn the_independent_variable_time_is_readable_and_not_settable() {
    let l = load(CYCLE);
    let api = Api3::load(&l);
    let mut i = I3::new(&api, &l, "time");
    i.init();
    let v_target = l.vr("v_target");
    let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
    let mut y = [f64::NAN; 3];
    // SAFETY: a live instance; arrays of the given lengths.
    unsafe {
        assert_eq!((api.get_f64)(i.c, [0u32].as_ptr(), 1, y.as_mut_ptr(), 1), OK, "{:?}", i.log());
        assert_eq!(y[0], 0.0);
        for k in 0..3 {
            assert_eq!((api.do_step)(i.c, k as f64 * 0.5, 0.5, true, &mut ev, &mut term, &mut early, &mut last), OK);
        }
        assert_eq!((api.get_f64)(i.c, [v_target, 0, v_target].as_ptr(), 3, y.as_mut_ptr(), 3), OK, "{:?}", i.log());
        assert_eq!((y[1], y[0].to_bits()), (1.5, y[2].to_bits()));
        assert_eq!((api.set_f64)(i.c, [0u32].as_ptr(), 1, [7.0].as_ptr(), 1), ERROR);
        assert!(
            i.logged(
                "fmi3SetFloat64: variable 'time' (value reference 0) is the independent variable and cannot be set"
            ),
            "{:?}",
            i.log()
        );
        assert_eq!((api.get_f64)(i.c, [0u32].as_ptr(), 1, y.as_mut_ptr(), 1), OK);
        assert_eq!(y[0], 1.5);
    }
}
