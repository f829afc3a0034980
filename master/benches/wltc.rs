//! Benchmarks of the whole WLTC class 3b (180,000 steps of 10 ms), plant +
//! coordinated controller, reported side by side in one run
//! (`cargo bench -p master`; method in master/BENCHMARKS.md):
//!
//! a. native master through the C ABI (the packaged .fmu files, dlopen'ed)
//!    against the same models stepped by direct Rust calls (fmu-plant and
//!    fmu-controller as rlibs, same wiring, same recording), interleaved,
//!    median of N;
//! b. the Python harness (FMPy) against FMPy's floor for the same call
//!    pattern (python-harness/benchmarks/fmpy_floor.py, run as a child
//!    process);
//! c. the distribution of the controller's doStep time through the C ABI
//!    (every call timed with `Instant`), and of the same model called
//!    directly;
//! d. heap allocations per step after initialization, counted by the
//!    counting global allocator of this binary: in the direct rlib models,
//!    in the FMI layer + models run in-process through the generic ABI
//!    functions of fmi-layer (the code the .so files export), and in the
//!    native master's own loop.
//!
//! Options (after `--`): `--reps N` (default 7), `--python-reps N`
//! (default 5), `--no-python`, `--dist DIR` (default: $DHT_DIST or
//! <repo>/dist), `--python PATH` (default: $DHT_PYTHON or <repo>/.venv/bin/python);
//! `--no-breakdown` (skip python-harness/benchmarks/harness_breakdown.py);
//! `--only native|direct|abi --steps N` runs one loop once (for callgrind).

use fmi_layer::ffi::*;
use fmi_layer::{abi, FmuModel, NoLog};
use fmu_controller::CoordinatedController;
use fmu_plant::DhtPlant;
use host::connect::exchange_type;
use host::{connect_by_name, BaseType, Input, ScalarVariable};
use master::cosim::{communication_points, nominal_times, simulate, Options, STEP_S, V_TARGET};
use master::cycle::{load_wltc, Cycle};
use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::{c_char, c_int, c_void, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Instant;

// ----------------------------------------------------------------------------- allocation counter

struct Counting;
static ALLOCS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Relaxed);
        System.alloc(l)
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Relaxed);
        System.alloc_zeroed(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Relaxed);
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocs() -> u64 {
    ALLOCS.load(Relaxed)
}

// ----------------------------------------------------------------------------- clocks

/// CPU time of the calling thread [s] (CLOCK_THREAD_CPUTIME_ID): unlike the
/// wall clock it does not count the time the thread waits for a core, which
/// on a shared, loaded machine is most of the noise.
fn thread_cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes the timespec it is given.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Wall and thread-CPU seconds of one loop.
#[derive(Clone, Copy, Default)]
struct Timing {
    wall: f64,
    cpu: f64,
}

struct Clock(Instant, f64);

impl Clock {
    fn start() -> Clock {
        Clock(Instant::now(), thread_cpu())
    }
    fn stop(&self) -> Timing {
        Timing { wall: self.0.elapsed().as_secs_f64(), cpu: thread_cpu() - self.1 }
    }
}

// ----------------------------------------------------------------------------- direct Rust models

/// Values per row of the direct record (27 + 7 Reals, 7 Integers/Booleans).
const ROW_REALS: usize = 34;
const ROW_INTS: usize = 7;

#[inline]
fn record_row(p: &DhtPlant, c: &CoordinatedController, reals: &mut Vec<f64>, ints: &mut Vec<i32>) {
    let y = &p.y;
    reals.extend_from_slice(&[
        y.v_veh,
        y.a_veh,
        y.x_veh,
        y.w_eng,
        y.w_in,
        y.w_out,
        y.w_wheel,
        y.w_isg,
        y.w_tm,
        y.t_clutch,
        y.t_eng,
        y.t_isg,
        y.t_tm,
        y.t_brake,
        y.t_shaft,
        y.p_clutch,
        y.energy.e_eng,
        y.energy.e_isg,
        y.energy.e_tm,
        y.e_stored,
        y.energy.e_road,
        y.energy.e_brake,
        y.energy.e_slip,
        y.energy.e_damp,
        y.energy.e_merge,
        y.e_residual,
        y.energy.e_sync,
    ]);
    let (o, u) = (&c.y, &c.y.cmd);
    reals.extend_from_slice(&[u.t_eng_req, u.t_isg_req, u.t_tm_req, u.p_clutch_cmd, u.t_brake_req, o.t_dem, o.v_ref]);
    ints.extend_from_slice(&[
        y.clutch_state,
        y.sync_state,
        y.engine_state,
        y.n_stall,
        u.sync_cmd,
        o.mode,
        i32::from(u.ign_enable),
    ]);
}

struct DirectRun {
    time: Timing,
    allocs: u64,
    /// v_veh after the last step.
    v_end: f64,
    /// v_veh and x_veh of the last recorded row.
    v_last_row: f64,
    x_last_row: f64,
    ctrl_ns: Vec<u32>,
}

/// The co-simulation by direct calls: the same wiring, order and recording
/// as the native master, without FMI.
#[inline(never)]
fn direct_run(times: &[f64], vt: &[f64], time_ctrl: bool) -> DirectRun {
    let h = STEP_S;
    let mut p = DhtPlant::default();
    let mut c = CoordinatedController::default();
    p.initialize(0.0, &mut NoLog).expect("plant initialize");
    c.initialize(0.0, &mut NoLog).expect("controller initialize");
    let n = times.len();
    let mut reals = Vec::with_capacity(n * ROW_REALS);
    let mut ints = Vec::with_capacity(n * ROW_INTS);
    let mut ctrl_ns = Vec::with_capacity(if time_ctrl { n } else { 0 });
    let a0 = allocs();
    let clock = Clock::start();
    for k in 0..n {
        let t = times[k];
        let u = &mut c.u;
        u.v_target = vt[k];
        u.bus = p.y.meas.bus;
        if time_ctrl {
            let s = Instant::now();
            c.do_step(t, h, &mut NoLog).expect("controller step");
            ctrl_ns.push(s.elapsed().as_nanos() as u32);
        } else {
            c.do_step(t, h, &mut NoLog).expect("controller step");
        }
        // row k: plant outputs at t_k, controller outputs from them
        record_row(&p, &c, &mut reals, &mut ints);
        p.u = c.y.cmd;
        p.do_step(t, h, &mut NoLog).expect("plant step");
    }
    let time = clock.stop();
    let allocs = allocs() - a0;
    std::hint::black_box((&reals, &ints));
    let last = (n - 1) * ROW_REALS;
    DirectRun { time, allocs, v_end: p.y.v_veh, v_last_row: reals[last], x_last_row: reals[last + 2], ctrl_ns }
}

// ----------------------------------------------------------------------------- in-process ABI

type Plain = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

unsafe extern "C" fn quiet_logger(
    _: *mut c_void,
    _: *const c_char,
    status: c_int,
    _: *const c_char,
    msg: *const c_char,
) {
    if status >= FMI2_ERROR {
        eprintln!("FMU error: {}", std::ffi::CStr::from_ptr(msg).to_string_lossy());
    }
}

fn callbacks() -> fmi2CallbackFunctions {
    // The layer never passes variadic arguments, so a non-variadic logger is
    // called correctly (as by every ctypes host).
    let l: fmi2CallbackLogger = unsafe { std::mem::transmute::<Plain, fmi2CallbackLogger>(quiet_logger) };
    fmi2CallbackFunctions {
        logger: Some(l),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

unsafe fn instantiate<M: FmuModel>(cb: &fmi2CallbackFunctions, name: &str) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(M::GUID).unwrap();
    let c = abi::instantiate::<M>(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), std::ptr::null(), cb, 0, 0);
    assert!(!c.is_null());
    assert_eq!(abi::setup_experiment::<M>(c, 0, 0.0, 0.0, 1, 1800.0), FMI2_OK);
    assert_eq!(abi::enter_initialization_mode::<M>(c), FMI2_OK);
    assert_eq!(abi::exit_initialization_mode::<M>(c), FMI2_OK);
    c
}

/// Value references of the in-process ABI run, from the models' own
/// modelDescription.xml (fmi_layer's generator) and host's connection
/// rule: what the plant sends the controller, what the controller sends
/// back, and the plant's other outputs (recorded).
struct AbiWiring {
    /// Plant outputs the controller does not read (recorded), Real / Integer.
    p_out_r: Vec<u32>,
    p_out_i: Vec<u32>,
    /// Plant outputs the controller reads, in the order of `c_in_r[1..]` / `c_in_i`.
    p_meas_r: Vec<u32>,
    p_meas_i: Vec<u32>,
    /// Controller inputs: Real (v_target first, then those fed by the plant), Integer.
    c_in_r: Vec<u32>,
    c_in_i: Vec<u32>,
    /// Controller outputs (recorded), those feeding the plant first, in the
    /// order of `p_in_*`.
    c_out_r: Vec<u32>,
    c_out_i: Vec<u32>,
    c_out_b: Vec<u32>,
    /// Plant inputs, every one fed by the controller.
    p_in_r: Vec<u32>,
    p_in_i: Vec<u32>,
    p_in_b: Vec<u32>,
}

fn scalar_variables<M: FmuModel>() -> Vec<ScalarVariable> {
    host::model_description::scalar_variables(&fmi_layer::xml::model_description::<M>())
        .unwrap_or_else(|e| panic!("{}: {e}", M::MODEL_IDENTIFIER))
}

fn is_output_of(v: &ScalarVariable, t: BaseType) -> bool {
    v.causality == "output" && exchange_type(v) == Ok(t)
}

impl AbiWiring {
    fn new<P: FmuModel, C: FmuModel>() -> AbiWiring {
        let (p, c) = (scalar_variables::<P>(), scalar_variables::<C>());
        let to_c = connect_by_name(&p, &c).expect("plant -> controller");
        let to_p = connect_by_name(&c, &p).expect("controller -> plant");
        let of = |inputs: &[Input], t: BaseType| -> Vec<Input> {
            inputs.iter().filter(|i| i.base_type == t).cloned().collect()
        };
        let fed = |inputs: &[Input]| -> Vec<u32> {
            inputs.iter().map(|i| i.source_vr.unwrap_or_else(|| panic!("input {} has no source", i.name))).collect()
        };
        let (c_in_r, c_in_i) = (of(&to_c, BaseType::Real), of(&to_c, BaseType::Integer));
        assert!(of(&to_c, BaseType::Boolean).is_empty(), "the loop feeds the controller no Boolean");
        let (master, from_plant): (Vec<Input>, Vec<Input>) = c_in_r.into_iter().partition(|i| i.source_vr.is_none());
        assert!(master.len() == 1 && master[0].name == V_TARGET, "the master feeds the controller {V_TARGET} only");
        let p_in: [Vec<Input>; 3] = [BaseType::Real, BaseType::Integer, BaseType::Boolean].map(|t| of(&to_p, t));
        let read: Vec<u32> = to_c.iter().filter_map(|i| i.source_vr).collect();
        let p_out = |t: BaseType| -> Vec<u32> {
            p.iter().filter(|v| is_output_of(v, t) && !read.contains(&v.vr)).map(|v| v.vr).collect()
        };
        let c_out = |inputs: &[Input], t: BaseType| -> Vec<u32> {
            let first = fed(inputs);
            first
                .iter()
                .copied()
                .chain(c.iter().filter(|v| is_output_of(v, t) && !first.contains(&v.vr)).map(|v| v.vr))
                .collect()
        };
        let p_out_r = p_out(BaseType::Real);
        assert_eq!(
            p.iter().find(|v| v.vr == p_out_r[0]).map(|v| v.name.as_str()),
            Some("v_veh"),
            "v_end reads the first recorded Real"
        );
        AbiWiring {
            p_out_i: p_out(BaseType::Integer),
            p_out_r,
            p_meas_r: fed(&from_plant),
            p_meas_i: fed(&c_in_i),
            c_in_r: master.iter().chain(&from_plant).map(|i| i.vr).collect(),
            c_in_i: c_in_i.iter().map(|i| i.vr).collect(),
            c_out_r: c_out(&p_in[0], BaseType::Real),
            c_out_i: c_out(&p_in[1], BaseType::Integer),
            c_out_b: c_out(&p_in[2], BaseType::Boolean),
            p_in_r: p_in[0].iter().map(|i| i.vr).collect(),
            p_in_i: p_in[1].iter().map(|i| i.vr).collect(),
            p_in_b: p_in[2].iter().map(|i| i.vr).collect(),
        }
    }
}

struct AbiRun {
    time: Timing,
    allocs: u64,
    v_end: f64,
}

/// The co-simulation through the generic ABI functions of fmi-layer in this
/// process (the code behind the exported fmi2* symbols, without dlopen).
#[inline(never)]
fn abi_run(times: &[f64], vt: &[f64]) -> AbiRun {
    type P = DhtPlant;
    type C = CoordinatedController;
    let h = STEP_S;
    let cb = callbacks();
    let w = AbiWiring::new::<P, C>();
    let (mut por, mut poi) = (vec![0.0f64; w.p_out_r.len()], vec![0i32; w.p_out_i.len()]);
    let (mut cir, mut cii) = (vec![0.0f64; w.c_in_r.len()], vec![0i32; w.c_in_i.len()]);
    let (mut cor, mut coi, mut cob) =
        (vec![0.0f64; w.c_out_r.len()], vec![0i32; w.c_out_i.len()], vec![0i32; w.c_out_b.len()]);
    let (mut pir, mut pii, mut pib) =
        (vec![0.0f64; w.p_in_r.len()], vec![0i32; w.p_in_i.len()], vec![0i32; w.p_in_b.len()]);
    let n = times.len();
    let mut reals = Vec::with_capacity(n * (por.len() + cor.len()));
    let mut ints = Vec::with_capacity(n * (poi.len() + coi.len() + cob.len()));
    unsafe {
        let pc = instantiate::<P>(&cb, "plant");
        let cc = instantiate::<C>(&cb, "controller");
        let a0 = allocs();
        let clock = Clock::start();
        for k in 0..n {
            let t = times[k];
            assert_eq!(abi::get_real::<P>(pc, w.p_out_r.as_ptr(), por.len(), por.as_mut_ptr()), FMI2_OK);
            assert_eq!(abi::get_integer::<P>(pc, w.p_out_i.as_ptr(), poi.len(), poi.as_mut_ptr()), FMI2_OK);
            cir[0] = vt[k];
            assert_eq!(abi::get_real::<P>(pc, w.p_meas_r.as_ptr(), w.p_meas_r.len(), cir[1..].as_mut_ptr()), FMI2_OK);
            assert_eq!(abi::get_integer::<P>(pc, w.p_meas_i.as_ptr(), cii.len(), cii.as_mut_ptr()), FMI2_OK);
            assert_eq!(abi::set_real::<C>(cc, w.c_in_r.as_ptr(), cir.len(), cir.as_ptr()), FMI2_OK);
            assert_eq!(abi::set_integer::<C>(cc, w.c_in_i.as_ptr(), cii.len(), cii.as_ptr()), FMI2_OK);
            assert_eq!(abi::do_step::<C>(cc, t, h, 1), FMI2_OK);
            assert_eq!(abi::get_real::<C>(cc, w.c_out_r.as_ptr(), cor.len(), cor.as_mut_ptr()), FMI2_OK);
            assert_eq!(abi::get_integer::<C>(cc, w.c_out_i.as_ptr(), coi.len(), coi.as_mut_ptr()), FMI2_OK);
            assert_eq!(abi::get_boolean::<C>(cc, w.c_out_b.as_ptr(), cob.len(), cob.as_mut_ptr()), FMI2_OK);
            pir.copy_from_slice(&cor[..w.p_in_r.len()]);
            pii.copy_from_slice(&coi[..w.p_in_i.len()]);
            pib.copy_from_slice(&cob[..w.p_in_b.len()]);
            assert_eq!(abi::set_real::<P>(pc, w.p_in_r.as_ptr(), pir.len(), pir.as_ptr()), FMI2_OK);
            assert_eq!(abi::set_integer::<P>(pc, w.p_in_i.as_ptr(), pii.len(), pii.as_ptr()), FMI2_OK);
            assert_eq!(abi::set_boolean::<P>(pc, w.p_in_b.as_ptr(), pib.len(), pib.as_ptr()), FMI2_OK);
            assert_eq!(abi::do_step::<P>(pc, t, h, 1), FMI2_OK);
            reals.extend_from_slice(&por);
            reals.extend_from_slice(&cor);
            ints.extend_from_slice(&poi);
            ints.extend_from_slice(&coi);
            ints.extend_from_slice(&cob);
        }
        let time = clock.stop();
        let allocs = allocs() - a0;
        let mut v = [0.0];
        assert_eq!(abi::get_real::<P>(pc, w.p_out_r.as_ptr(), 1, v.as_mut_ptr()), FMI2_OK);
        abi::free_instance::<C>(cc);
        abi::free_instance::<P>(pc);
        std::hint::black_box((&reals, &ints));
        AbiRun { time, allocs, v_end: v[0] }
    }
}

// ----------------------------------------------------------------------------- statistics

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// Nearest-rank percentile of sorted values.
fn pct(sorted: &[u32], q: f64) -> u32 {
    let k = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

struct Dist {
    n: usize,
    median: u32,
    p99: u32,
    p999: u32,
    max: u32,
    over_5us: usize,
}

fn dist(ns: &[u32]) -> Dist {
    let mut s = ns.to_vec();
    s.sort_unstable();
    Dist {
        n: s.len(),
        median: pct(&s, 0.5),
        p99: pct(&s, 0.99),
        p999: pct(&s, 0.999),
        max: *s.last().unwrap(),
        over_5us: s.iter().filter(|&&x| x > 5000).count(),
    }
}

fn us(ns: u32) -> String {
    format!("{:.2}", ns as f64 / 1000.0)
}

// ----------------------------------------------------------------------------- main

struct Args {
    reps: usize,
    python_reps: usize,
    python: bool,
    dist: PathBuf,
    python_bin: PathBuf,
    only: Option<String>,
    steps: usize,
    breakdown: bool,
}

fn args() -> Args {
    let root = master::repo_root();
    let mut a = Args {
        reps: 7,
        python_reps: 5,
        python: true,
        dist: std::env::var_os("DHT_DIST").map(PathBuf::from).unwrap_or_else(|| root.join("dist")),
        python_bin: std::env::var_os("DHT_PYTHON").map(PathBuf::from).unwrap_or_else(|| root.join(".venv/bin/python")),
        only: None,
        steps: 180_000,
        breakdown: true,
    };
    let v: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < v.len() {
        let next = |i: usize| v.get(i + 1).cloned().unwrap_or_else(|| panic!("{} needs a value", v[i]));
        match v[i].as_str() {
            "--reps" => {
                a.reps = next(i).parse().expect("--reps N");
                i += 1;
            }
            "--python-reps" => {
                a.python_reps = next(i).parse().expect("--python-reps N");
                i += 1;
            }
            "--no-python" => a.python = false,
            "--no-breakdown" => a.breakdown = false,
            "--only" => {
                a.only = Some(next(i));
                i += 1;
            }
            "--steps" => {
                a.steps = next(i).parse().expect("--steps N");
                i += 1;
            }
            "--dist" => {
                a.dist = PathBuf::from(next(i));
                i += 1;
            }
            "--python" => {
                a.python_bin = PathBuf::from(next(i));
                i += 1;
            }
            "--bench" => {} // passed by `cargo bench`
            other => eprintln!("wltc bench: ignoring argument {other:?}"),
        }
        i += 1;
    }
    a
}

fn load_avg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

fn native(plant: &Path, ctrl: &Path, cycle: &Cycle, time_ctrl: bool) -> master::SimResult {
    let opts = Options { time_controller_steps: time_ctrl, ..Options::default() };
    simulate(plant, ctrl, cycle, cycle.t_end(), &opts).unwrap_or_else(|e| panic!("native master: {e}"))
}

/// The native master's stepping loop (`Cosim::step`, the loop of
/// `master::simulate`) over `times` on an initialized Cosim: (timing,
/// allocations made, last recorded v_veh and x_veh).
#[inline(never)]
fn native_loop(cs: &mut master::cosim::Cosim, times: &[f64], vt: &[f64]) -> (Timing, u64, f64, f64) {
    let (mr, mi) = cs.row_widths();
    let n = times.len();
    let mut reals = Vec::with_capacity(n * mr);
    let mut ints = Vec::with_capacity(n * mi);
    let b = allocs();
    let clock = Clock::start();
    for k in 0..n {
        cs.step(times[k], STEP_S, vt[k], &mut reals, &mut ints).unwrap();
    }
    let time = clock.stop();
    let made = allocs() - b;
    // the rows are in the master's fetch order (`Cosim::reorder` puts them in the record's)
    let last = (n - 1) * mr;
    (time, made, reals[last + cs.appended_real_index(0)], reals[last + cs.appended_real_index(2)])
}

/// A fresh native co-simulation (load, instantiate, initialize) stepped over
/// the whole cycle.
fn native_run(plant: &Path, ctrl: &Path, cycle: &Cycle, times: &[f64], vt: &[f64]) -> (Timing, u64, f64, f64) {
    let mut cs = master::cosim::Cosim::new(plant, ctrl, false).unwrap_or_else(|e| panic!("{e}"));
    cs.initialize(cycle.t_end(), &Options::default()).unwrap_or_else(|e| panic!("{e}"));
    native_loop(&mut cs, times, vt)
}

/// One loop, once, for instruction counting:
/// `valgrind --tool=callgrind --toggle-collect='wltc::*_loop*' ... --only native --steps N`.
fn only(which: &str, steps: usize, dist: &Path) {
    let cycle = load_wltc(None).expect("WLTC class 3b");
    let times = communication_points(steps, STEP_S);
    let vt: Vec<f64> = nominal_times(times.len(), STEP_S).iter().map(|&t| cycle.v_target(t)).collect();
    match which {
        "native" => {
            native_run(&dist.join("DhtPlant.fmu"), &dist.join("DhtCoordinatedController.fmu"), &cycle, &times, &vt);
        }
        "direct" => {
            direct_run(&times, &vt, false);
        }
        "abi" => {
            abi_run(&times, &vt);
        }
        other => panic!("--only native|direct|abi, not {other}"),
    }
}

/// The packaged FMUs and the cycle at the communication points.
struct Setup {
    plant: PathBuf,
    ctrl: PathBuf,
    cycle: Cycle,
    n: usize,
    times: Vec<f64>,
    vt: Vec<f64>,
    cpus: usize,
}

fn setup(dist: &Path) -> Setup {
    let plant = dist.join("DhtPlant.fmu");
    let ctrl = dist.join("DhtCoordinatedController.fmu");
    for f in [&plant, &ctrl] {
        assert!(f.is_file(), "{} not found: cargo run --release -p packaging -- --include-test-fmus", f.display());
    }
    let cycle = load_wltc(None).expect("WLTC class 3b");
    let n = master::cosim::step_count(cycle.t_end(), STEP_S);
    let times = communication_points(n, STEP_S);
    let vt: Vec<f64> = nominal_times(times.len(), STEP_S).iter().map(|&t| cycle.v_target(t)).collect();
    let cpus = std::thread::available_parallelism().map_or(0, |n| n.get());
    Setup { plant, ctrl, cycle, n, times, vt, cpus }
}

/// a. The three loops timed, interleaved (the order rotates per repetition).
struct Interleaved {
    native: Vec<Timing>,
    direct: Vec<Timing>,
    abi: Vec<Timing>,
    /// Last recorded v_veh and x_veh of the first native run.
    check: (f64, f64),
}

fn interleaved(s: &Setup, reps: usize) -> Interleaved {
    let (mut t_native, mut t_direct, mut t_abi) = (Vec::<Timing>::new(), Vec::<Timing>::new(), Vec::<Timing>::new());
    let mut check = None;
    // warm-up (page cache, CPU frequency)
    let _ = direct_run(&s.times[..20_000], &s.vt[..20_000], false);
    for r in 0..reps {
        let mut order = [0, 1, 2];
        order.rotate_left(r % 3);
        for w in order {
            match w {
                0 => {
                    let (t, _, v, x) = native_run(&s.plant, &s.ctrl, &s.cycle, &s.times, &s.vt);
                    check.get_or_insert((v, x));
                    t_native.push(t);
                }
                1 => t_direct.push(direct_run(&s.times, &s.vt, false).time),
                _ => t_abi.push(abi_run(&s.times, &s.vt).time),
            }
        }
        eprintln!(
            "  rep {}/{}: native {:.3} s (cpu {:.3}), direct {:.3} s (cpu {:.3}), in-process ABI {:.3} s (cpu {:.3})",
            r + 1,
            reps,
            t_native[r].wall,
            t_native[r].cpu,
            t_direct[r].wall,
            t_direct[r].cpu,
            t_abi[r].wall,
            t_abi[r].cpu
        );
    }
    Interleaved { native: t_native, direct: t_direct, abi: t_abi, check: check.expect("at least one repetition") }
}

fn median_wall(v: &[Timing]) -> f64 {
    median(&v.iter().map(|t| t.wall).collect::<Vec<_>>())
}

fn median_cpu(v: &[Timing]) -> f64 {
    median(&v.iter().map(|t| t.cpu).collect::<Vec<_>>())
}

/// c. The controller's doStep times through the C ABI and called directly
/// (three whole cycles each).
fn ctrl_step_dists(s: &Setup) -> (Dist, Dist) {
    let mut ns_abi = Vec::new();
    let mut ns_direct = Vec::new();
    for _ in 0..3 {
        ns_abi.extend(native(&s.plant, &s.ctrl, &s.cycle, true).ctrl_step_ns);
        ns_direct.extend(direct_run(&s.times, &s.vt, true).ctrl_ns);
    }
    (dist(&ns_abi), dist(&ns_direct))
}

/// d. Heap allocations of the in-process ABI run and of the native master
/// (the whole `simulate`, and its stepping loop alone).
struct NativeAllocs {
    abi: AbiRun,
    total: u64,
    in_loop: u64,
    /// The result of the counted `simulate`, dropped at the end of the bench.
    res: master::SimResult,
}

fn native_allocs(s: &Setup) -> NativeAllocs {
    let abi = abi_run(&s.times, &s.vt);
    let a0 = allocs();
    let res = native(&s.plant, &s.ctrl, &s.cycle, false);
    let total = allocs() - a0;
    let in_loop = native_run(&s.plant, &s.ctrl, &s.cycle, &s.times, &s.vt).1;
    NativeAllocs { abi, total, in_loop, res }
}

/// b. One script of python-harness/benchmarks run as a child process: the
/// JSON of its last stdout line.
fn run_py(a: &Args, script: &str, reps: usize) -> Option<serde_json::Value> {
    let script = master::repo_root().join("python-harness/benchmarks").join(script);
    eprintln!("wltc bench: {} {} --reps {reps}", a.python_bin.display(), script.display());
    let out = std::process::Command::new(&a.python_bin)
        .arg(&script)
        .arg("--dist")
        .arg(&a.dist)
        .arg("--reps")
        .arg(reps.to_string())
        .stderr(std::process::Stdio::inherit())
        .output();
    match out {
        Ok(o) if o.status.success() => {
            let text = String::from_utf8_lossy(&o.stdout);
            serde_json::from_str::<serde_json::Value>(text.lines().last().unwrap_or("")).ok()
        }
        Ok(o) => {
            eprintln!("wltc bench: {} failed ({})", script.display(), o.status);
            None
        }
        Err(e) => {
            eprintln!("wltc bench: cannot run {}: {e}", a.python_bin.display());
            None
        }
    }
}

fn report_a(n: usize, il: &Interleaved) {
    let (t_native, t_direct, t_abi) = (&il.native, &il.direct, &il.abi);
    let (mn, md, mabi) = (median_wall(t_native), median_wall(t_direct), median_wall(t_abi));
    let (cn, cd, cabi) = (median_cpu(t_native), median_cpu(t_direct), median_cpu(t_abi));
    // ratio per repetition (the three loops of one repetition ran close together)
    let per_rep: Vec<f64> = t_native.iter().zip(t_direct).map(|(a, b)| a.cpu / b.cpu).collect();
    let ratio_rep = median(&per_rep);
    println!(
        "| a. native master, C ABI (.fmu, dlopen): stepping loop, wall / thread CPU | {mn:.3} s / {cn:.3} s ({:.2} \
            us/step CPU) | {} | <= 0.5 s | {} |",
        cn / n as f64 * 1e6,
        t_native.len(),
        if mn <= 0.5 {
            "met (wall)"
        } else if cn <= 0.5 {
            "met in CPU time, not in wall time"
        } else {
            "NOT met"
        }
    );
    println!(
        "| a. direct Rust calls (rlibs, same wiring and recording), wall / CPU | {md:.3} s / {cd:.3} s ({:.2} us/step \
            CPU) | {} | | C ABI / direct = **{:.3}** CPU ({:.3} wall; per-repetition CPU ratio {:.3}) (aim <= 1.1) |",
        cd / n as f64 * 1e6,
        t_direct.len(),
        cn / cd,
        mn / md,
        ratio_rep
    );
    println!(
        "| a. FMI layer in-process (fmi_layer::abi generics, no dlopen), wall / CPU | {mabi:.3} s / \
            {cabi:.3} s | {} | | \
            in-process ABI / direct = {:.3} CPU |",
        t_abi.len(),
        cabi / cd
    );
}

fn report_b(py: Option<&serde_json::Value>, breakdown: Option<&serde_json::Value>) {
    let Some(p) = py else {
        println!("| b. Python harness / FMPy floor | not run | | | |");
        return;
    };
    let hm = p["harness_median_s"].as_f64().unwrap_or(f64::NAN);
    let fm = p["floor_median_s"].as_f64().unwrap_or(f64::NAN);
    let hc = p["harness_cpu_median_s"].as_f64().unwrap_or(f64::NAN);
    let fc = p["floor_cpu_median_s"].as_f64().unwrap_or(f64::NAN);
    println!(
        "| b. Python harness (FMPy), stepping loop, wall / CPU | {hm:.3} s / {hc:.3} s | {} | <= 10 s | {} |",
        p["reps"],
        if hm <= 10.0 { "met" } else { "NOT met" }
    );
    println!(
        "| b. FMPy floor, same {} calls/step on DhtPassthrough, wall / CPU | {fm:.3} s / {fc:.3} s | {} | | harness / \
            floor = **{:.3}** wall, {:.3} CPU (aim <= 1.3) |",
        p["calls_per_step"],
        p["reps"],
        hm / fm,
        hc / fc
    );
    if let Some(b) = breakdown {
        report_breakdown(b);
    }
}

fn report_breakdown(b: &serde_json::Value) {
    let g = |k: &str| b[k].as_f64().unwrap_or(f64::NAN);
    println!(
        "| b'. breakdown run (harness_breakdown.py, one process, interleaved): FMPy floor, wall / CPU | {:.3} s / \
            {:.3} s | {} | | 1 |",
        g("floor_median_s"),
        g("floor_cpu_median_s"),
        b["reps"]
    );
    breakdown_vs_floor(b, "the harness's FMI calls alone on the real FMUs (no copies, no recording)", "calls");
    breakdown_vs_floor(b, "the harness (simulate)", "harness");
}

/// One row of the breakdown: `{key}_median_s` and `{key}_cpu_median_s`
/// against the floor's.
fn breakdown_vs_floor(b: &serde_json::Value, label: &str, key: &str) {
    let g = |k: &str| b[k].as_f64().unwrap_or(f64::NAN);
    let (wall, cpu) = (g(&format!("{key}_median_s")), g(&format!("{key}_cpu_median_s")));
    println!(
        "| b'. {label}, wall / CPU | {wall:.3} s / {cpu:.3} s | {} | | {key} / floor = {:.3} wall, {:.3} CPU |",
        b["reps"],
        wall / g("floor_median_s"),
        cpu / g("floor_cpu_median_s")
    );
}

fn report_c(da: &Dist, dd: &Dist) {
    println!(
        "| c. controller doStep via C ABI (median / 99th / 99.9th / max) | {} / {} / {} / {} us | {} calls | 99.9th <= \
            5 us | {} ({} calls > 5 us) |",
        us(da.median),
        us(da.p99),
        us(da.p999),
        us(da.max),
        da.n,
        if da.p999 <= 5000 { "met" } else { "NOT met" },
        da.over_5us
    );
    println!(
        "| c. controller do_step direct (median / 99th / 99.9th / max) | {} / {} / {} / {} us | {} calls | | {} calls \
            > 5 us |",
        us(dd.median),
        us(dd.p99),
        us(dd.p999),
        us(dd.max),
        dd.n,
        dd.over_5us
    );
}

fn report_d(n: usize, d: &DirectRun, na: &NativeAllocs) {
    println!(
        "| d. heap allocations, direct models (plant + controller do_step) | {} in {n} steps | 1 | 0 | {:.4} per step \
            |",
        d.allocs,
        d.allocs as f64 / n as f64
    );
    println!(
        "| d. heap allocations, FMI layer + models in-process (get/set/doStep) | {} in {n} steps | 1 | 0 | {:.4} per \
            step |",
        na.abi.allocs,
        na.abi.allocs as f64 / n as f64
    );
    println!(
        "| d. heap allocations, native master loop (host side; FMU side in the .so, see d. above) | {} in {n} steps | \
            1 | 0 | whole `simulate` incl. setup and record: {} |",
        na.in_loop, na.total,
    );
}

/// The trajectory check (C ABI, direct and in-process ABI runs end alike)
/// and the single runs.
fn report_runs(il: &Interleaved, d: &DirectRun, abi: &AbiRun, py: Option<&serde_json::Value>) {
    let (v_native, x_native) = il.check;
    let same = v_native.to_bits() == d.v_last_row.to_bits()
        && x_native.to_bits() == d.x_last_row.to_bits()
        && abi.v_end.to_bits() == d.v_end.to_bits();
    println!(
        "trajectory check: last recorded v_veh {v_native} (C ABI) / {} (direct), x_veh {x_native} / {}; final v_veh {} \
            (in-process ABI) / {} (direct): {}",
        d.v_last_row,
        d.x_last_row,
        abi.v_end,
        d.v_end,
        if same { "identical" } else { "DIFFERENT" }
    );
    let list = |v: &[Timing]| v.iter().map(|t| format!("{:.3}/{:.3}", t.wall, t.cpu)).collect::<Vec<_>>().join(" ");
    println!(
        "runs (wall/CPU s): native {}; direct {}; in-process ABI {}",
        list(&il.native),
        list(&il.direct),
        list(&il.abi)
    );
    if let Some(p) = py {
        println!("runs (s): harness {}; floor {}", p["harness_s"], p["floor_s"]);
        println!("runs (CPU s): harness {}; floor {}", p["harness_cpu_s"], p["floor_cpu_s"]);
        println!("FMPy {} on Python {}; call pattern {}", p["fmpy"], p["python"], p["call_pattern"]);
    }
}

fn main() {
    let a = args();
    if let Some(w) = &a.only {
        only(w, a.steps, &a.dist);
        return;
    }
    let s = setup(&a.dist);
    let n = s.n;
    eprintln!("wltc bench: {n} steps, {} reps, load average {} on {} CPUs", a.reps, load_avg(), s.cpus);
    let load_before = load_avg();
    let il = interleaved(&s, a.reps);
    let d = direct_run(&s.times, &s.vt, false);
    let (da, dd) = ctrl_step_dists(&s);
    let na = native_allocs(&s);
    let load_after = load_avg();
    let py = if a.python { run_py(&a, "fmpy_floor.py", a.python_reps) } else { None };
    let breakdown = if a.python && a.breakdown { run_py(&a, "harness_breakdown.py", a.python_reps) } else { None };

    println!("\n## WLTC class 3b, {n} steps of 10 ms, DhtPlant + DhtCoordinatedController\n");
    println!("load average before/after: {load_before} / {load_after} ({} CPUs, shared)\n", s.cpus);
    println!("| measurement | median | runs | target | ratio / result |");
    println!("| --- | ---: | ---: | --- | --- |");
    report_a(n, &il);
    report_b(py.as_ref(), breakdown.as_ref());
    report_c(&da, &dd);
    report_d(n, &d, &na);
    println!();
    report_runs(&il, &d, &na.abi, py.as_ref());
    drop(na.res);
}
