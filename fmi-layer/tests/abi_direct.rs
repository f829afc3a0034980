//! The generic ABI bodies called directly with a toy model: the success
//! path of fmi2DoStep and fmi2Get/Set* allocates nothing when logging is
//! off, and the layer's lifecycle works without loading a shared library.

use fmi_layer::abi;
use fmi_layer::ffi::*;
use fmi_layer::{int_output, real_input, real_output, DefaultExperiment, EventLog, FmuModel, Variable};
use serde::{Deserialize, Serialize};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr::null;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

#[derive(Debug, Default, Clone, Serialize, Deserialize)]
struct Toy {
    u: f64,
    y: f64,
    n: i32,
}

static TOY_VARS: &[Variable<Toy>] = &[
    real_input("u", 0, "1", "input", |m| m.u, |m, v| m.u = v),
    real_output("y", 1, "1", "integral of u", |m| m.y),
    int_output("n", 2, "steps", |m| m.n),
];

impl FmuModel for Toy {
    const MODEL_NAME: &'static str = "Toy";
    const MODEL_IDENTIFIER: &'static str = "Toy";
    const GUID: &'static str = "{toy}";
    const DESCRIPTION: &'static str = "toy";
    fn variables() -> &'static [Variable<Self>] {
        TOY_VARS
    }
    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 }
    }
    fn documentation_html() -> &'static str {
        ""
    }
    fn initialize(&mut self, _t: f64, _log: &mut dyn EventLog) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, log: &mut dyn EventLog) -> Result<(), String> {
        self.y += self.u * h;
        self.n += 1;
        if self.n % 100 == 0 {
            log.event(format_args!("step {} done", self.n));
        }
        Ok(())
    }
}

static MESSAGES: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    _status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    MESSAGES.lock().unwrap().push(CStr::from_ptr(message).to_string_lossy().into_owned());
}

fn callbacks() -> fmi2CallbackFunctions {
    type Plain = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);
    // The layer never passes variadic arguments, so a non-variadic logger
    // is called correctly (as by every ctypes host).
    let l: fmi2CallbackLogger = unsafe { std::mem::transmute::<Plain, fmi2CallbackLogger>(logger) };
    fmi2CallbackFunctions {
        logger: Some(l),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

#[test]
fn step_get_and_set_do_not_allocate_with_logging_off() {
    let cb = callbacks();
    unsafe {
        let c = abi::instantiate::<Toy>(c"toy".as_ptr(), FMI2_CO_SIMULATION, c"{toy}".as_ptr(), null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(abi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(abi::enter_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(abi::exit_initialization_mode::<Toy>(c), FMI2_OK);
        let vr_u = [0u32];
        let vr_out = [1u32];
        let vr_n = [2u32];
        let mut y = [0.0];
        let mut n = [0];
        let h = 1e-3;
        let before = allocations();
        for k in 0..1000 {
            assert_eq!(abi::set_real::<Toy>(c, vr_u.as_ptr(), 1, &1.0), FMI2_OK);
            assert_eq!(abi::do_step::<Toy>(c, k as f64 * h, h, 1), FMI2_OK);
            assert_eq!(abi::get_real::<Toy>(c, vr_out.as_ptr(), 1, y.as_mut_ptr()), FMI2_OK);
            assert_eq!(abi::get_integer::<Toy>(c, vr_n.as_ptr(), 1, n.as_mut_ptr()), FMI2_OK);
        }
        let during = allocations() - before;
        assert_eq!(during, 0, "allocations in 1000 steps with logging off");
        assert_eq!(n[0], 1000);
        assert!((y[0] - 1.0).abs() < 1e-12);

        // With logEvents on, the model's events reach the logger.
        let cats = [c"logEvents".as_ptr()];
        assert_eq!(abi::set_debug_logging::<Toy>(c, 1, 1, cats.as_ptr()), FMI2_OK);
        assert_eq!(abi::do_step::<Toy>(c, 1000.0 * h, h, 1), FMI2_OK);
        for k in 1001..1100 {
            assert_eq!(abi::do_step::<Toy>(c, k as f64 * h, h, 1), FMI2_OK);
        }
        assert!(MESSAGES.lock().unwrap().iter().any(|m| m == "step 1100 done"));
        abi::free_instance::<Toy>(c);
    }
}

#[test]
fn error_messages_reach_the_logger_with_percent_escaped() {
    let cb = callbacks();
    unsafe {
        let c = abi::instantiate::<Toy>(c"t%d".as_ptr(), FMI2_CO_SIMULATION, c"{toy}".as_ptr(), null(), &cb, 0, 0);
        let cats = [c"100%".as_ptr()];
        assert_eq!(abi::set_debug_logging::<Toy>(c, 1, 1, cats.as_ptr()), FMI2_ERROR);
        assert!(MESSAGES.lock().unwrap().iter().any(|m| m == "fmi2SetDebugLogging: unknown log category '100%%'"));
        abi::free_instance::<Toy>(c);
    }
}
