//! Tunable parameters in step mode through the ABI bodies: a tunable one
//! set between two steps acts from the next step, is checked against its
//! bounds and the model's cross-checks (`FmuModel::retune`) and, when
//! refused, leaves the model as it was; a fixed one stays refused.

use fmi_layer::abi;
use fmi_layer::ffi::*;
use fmi_layer::{real_output, real_param, tunable, DefaultExperiment, EventLog, FmuModel, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr::null;

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Gain {
    k: f64,
    k_max: f64,
    fixed: f64,
    /// derived from k at initialization and at retune
    k2: f64,
    y: f64,
}

impl Default for Gain {
    fn default() -> Self {
        Gain { k: 1.0, k_max: 5.0, fixed: 2.0, k2: 0.0, y: 0.0 }
    }
}

static VARS: &[Variable<Gain>] = &[
    tunable(real_param("k", 1, "1", Some(0.0), Some(10.0), "gain", |m| m.k, |m, v| m.k = v)),
    tunable(real_param(
        "k_max",
        2,
        "1",
        Some(0.0),
        Some(10.0),
        "cross-check: k <= k_max",
        |m| m.k_max,
        |m, v| m.k_max = v,
    )),
    real_param("fixed", 3, "1", Some(0.0), Some(10.0), "fixed", |m| m.fixed, |m, v| m.fixed = v),
    real_output("y", 4, "1", "sum of 2 k per step", |m| m.y),
];

impl Gain {
    fn check(&mut self) -> Result<(), String> {
        fmi_layer::check_parameter_bounds(self)?;
        if self.k > self.k_max {
            return Err(format!("parameter k = {} must be <= k_max = {}", self.k, self.k_max));
        }
        self.k2 = 2.0 * self.k;
        Ok(())
    }
}

impl FmuModel for Gain {
    const MODEL_NAME: &'static str = "Gain";
    const MODEL_IDENTIFIER: &'static str = "Gain";
    const GUID: &'static str = "{gain}";
    const DESCRIPTION: &'static str = "gain";
    fn variables() -> &'static [Variable<Self>] {
        VARS
    }
    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 }
    }
    fn documentation_html() -> &'static str {
        ""
    }
    fn initialize(&mut self, _t: f64, _log: &mut dyn EventLog) -> Result<(), String> {
        self.check()
    }
    fn retune(&mut self, _log: &mut dyn EventLog) -> Result<(), String> {
        self.check()
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn EventLog) -> Result<(), String> {
        self.y += self.k2;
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
    let l: fmi2CallbackLogger = unsafe { std::mem::transmute::<Plain, fmi2CallbackLogger>(logger) };
    fmi2CallbackFunctions {
        logger: Some(l),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

fn logged(text: &str) -> bool {
    MESSAGES.lock().unwrap().iter().any(|m| m.contains(text))
}

#[test]
fn tunable_parameters_are_checked_in_step_mode_and_act_at_the_next_step() {
    let cb = callbacks();
    unsafe {
        let c = abi::instantiate::<Gain>(c"gain".as_ptr(), FMI2_CO_SIMULATION, c"{gain}".as_ptr(), null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(abi::setup_experiment::<Gain>(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(abi::enter_initialization_mode::<Gain>(c), FMI2_OK);
        assert_eq!(abi::exit_initialization_mode::<Gain>(c), FMI2_OK);
        let y = |c| {
            let mut y = [0.0];
            assert_eq!(abi::get_real::<Gain>(c, [4u32].as_ptr(), 1, y.as_mut_ptr()), FMI2_OK);
            y[0]
        };
        assert_eq!(abi::do_step::<Gain>(c, 0.0, 0.1, 1), FMI2_OK);
        assert_eq!(y(c), 2.0);
        // a tunable value acts from the next step, derived quantities updated
        assert_eq!(abi::set_real::<Gain>(c, [1u32].as_ptr(), 1, &3.0), FMI2_OK);
        assert_eq!(abi::do_step::<Gain>(c, 0.1, 0.1, 1), FMI2_OK);
        assert_eq!(y(c), 8.0);
        // out of bounds: refused, nothing changed
        assert_eq!(abi::set_real::<Gain>(c, [1u32].as_ptr(), 1, &11.0), FMI2_ERROR);
        assert!(logged("value 11 for 'k' (value reference 1) is above its maximum 10"));
        // the cross-check of the initialization: refused with the model's message, nothing changed
        assert_eq!(abi::set_real::<Gain>(c, [1u32, 2].as_ptr(), 2, [6.0, 9.0].as_ptr()), FMI2_OK);
        assert_eq!(abi::set_real::<Gain>(c, [2u32].as_ptr(), 1, &4.0), FMI2_ERROR);
        assert!(
            logged("fmi2SetReal: tunable parameter refused at t = 0.2: parameter k = 6 must be <= k_max = 4"),
            "{:?}",
            MESSAGES.lock().unwrap()
        );
        let mut k = [0.0; 2];
        assert_eq!(abi::get_real::<Gain>(c, [1u32, 2].as_ptr(), 2, k.as_mut_ptr()), FMI2_OK);
        assert_eq!(k, [6.0, 9.0]);
        // the instance is still usable
        assert_eq!(abi::do_step::<Gain>(c, 0.2, 0.1, 1), FMI2_OK);
        assert_eq!(y(c), 20.0);
        // a fixed parameter stays refused in step mode
        assert_eq!(abi::set_real::<Gain>(c, [3u32].as_ptr(), 1, &1.0), FMI2_ERROR);
        assert!(logged(
            "variable 'fixed' (value reference 3) is a fixed parameter and cannot be set in state StepComplete"
        ));
        abi::free_instance::<Gain>(c);
    }
}
