//! DhtPassthrough: the smallest model of the project, for testing the FMI
//! layer and for measuring what a host pays per call.
//!
//! Three Real inputs are copied to three Real outputs, `y_k = k * u1` uses
//! the one Real parameter, an Integer and a Boolean input are copied to
//! outputs, and `x_int` integrates `u1` over time (so that restoring an FMU
//! state is visible in the results).
//!
//! Two debug parameters make the model misbehave on purpose, for the tests
//! of the layer: `debug_panic_at_step = n` panics inside the n-th
//! `fmi2DoStep`, `debug_fail_at_step = n` makes the n-th step return an
//! error. Both are 0 (off) by default.
//!
//! The library exports the FMI 2.0 and the FMI 3.0 functions (as the
//! shipped FMUs do), so that tests/fmi_misuse.rs runs its checks through
//! both; it is loaded as a bare library and never packaged.

#![deny(unsafe_code)]

use fmi_layer::{
    as_local, bool_input, bool_output, int_input, int_output, int_param, real_input, real_output, real_param,
    with_initial_deps, DefaultExperiment, EventLog, FmuModel, InitialDeps, Variable,
};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Passthrough {
    /// Gain of `y_k` [1].
    k: f64,
    debug_panic_at_step: i32,
    debug_fail_at_step: i32,
    u1: f64,
    u2: f64,
    u3: f64,
    i_in: i32,
    b_in: bool,
    y1: f64,
    y2: f64,
    y3: f64,
    y_k: f64,
    i_out: i32,
    b_out: bool,
    /// Integral of u1 over time [s].
    x_int: f64,
    /// Time at the end of the last step [s].
    t_end: f64,
    /// Number of steps taken.
    n_steps: i32,
}

impl Default for Passthrough {
    fn default() -> Self {
        Passthrough {
            k: 1.0,
            debug_panic_at_step: 0,
            debug_fail_at_step: 0,
            u1: 0.0,
            u2: 0.0,
            u3: 0.0,
            i_in: 0,
            b_in: false,
            y1: 0.0,
            y2: 0.0,
            y3: 0.0,
            y_k: 0.0,
            i_out: 0,
            b_out: false,
            x_int: 0.0,
            t_end: 0.0,
            n_steps: 0,
        }
    }
}

impl Passthrough {
    fn copy_through(&mut self) {
        self.y1 = self.u1;
        self.y2 = self.u2;
        self.y3 = self.u3;
        self.y_k = self.k * self.u1;
        self.i_out = self.i_in;
        self.b_out = self.b_in;
    }
}

/// Value references: parameters 1.., inputs 10.., outputs 20...
pub mod vr {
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

static VARIABLES: &[Variable<Passthrough>] = &[
    real_param("k", vr::K, "1", Some(-10.0), Some(10.0), "gain of y_k = k*u1 (default 1)", |m| m.k, |m, v| m.k = v),
    int_param(
        "debug_panic_at_step",
        vr::DEBUG_PANIC_AT_STEP,
        Some(0.0),
        None,
        "test aid: the n-th fmi2DoStep panics inside the model (0 = never)",
        |m| m.debug_panic_at_step,
        |m, v| m.debug_panic_at_step = v,
    ),
    int_param(
        "debug_fail_at_step",
        vr::DEBUG_FAIL_AT_STEP,
        Some(0.0),
        None,
        "test aid: the n-th fmi2DoStep reports a model error (0 = never)",
        |m| m.debug_fail_at_step,
        |m, v| m.debug_fail_at_step = v,
    ),
    real_input("u1", vr::U1, "1", "Real input 1", |m| m.u1, |m, v| m.u1 = v),
    real_input("u2", vr::U2, "1", "Real input 2", |m| m.u2, |m, v| m.u2 = v),
    real_input("u3", vr::U3, "1", "Real input 3", |m| m.u3, |m, v| m.u3 = v),
    int_input("i_in", vr::I_IN, Some(-1000.0), Some(1000.0), "Integer input", |m| m.i_in, |m, v| m.i_in = v),
    bool_input("b_in", vr::B_IN, "Boolean input", |m| m.b_in, |m, v| m.b_in = v),
    with_initial_deps(InitialDeps::on(&["u1"]), real_output("y1", vr::Y1, "1", "u1", |m| m.y1)),
    with_initial_deps(InitialDeps::on(&["u2"]), real_output("y2", vr::Y2, "1", "u2", |m| m.y2)),
    with_initial_deps(InitialDeps::on(&["u3"]), real_output("y3", vr::Y3, "1", "u3", |m| m.y3)),
    with_initial_deps(InitialDeps::on(&["k", "u1"]), real_output("y_k", vr::Y_K, "1", "k*u1", |m| m.y_k)),
    with_initial_deps(InitialDeps::on(&["i_in"]), int_output("i_out", vr::I_OUT, "i_in", |m| m.i_out)),
    with_initial_deps(InitialDeps::on(&["b_in"]), bool_output("b_out", vr::B_OUT, "b_in", |m| m.b_out)),
    with_initial_deps(InitialDeps::NONE, real_output("x_int", vr::X_INT, "s", "integral of u1 over time", |m| m.x_int)),
    with_initial_deps(
        InitialDeps::NONE,
        real_output("t_end", vr::T_END, "s", "time at the end of the last step", |m| m.t_end),
    ),
    with_initial_deps(InitialDeps::NONE, int_output("n_steps", vr::N_STEPS, "number of steps taken", |m| m.n_steps)),
    as_local(real_output("u_sum", vr::U_SUM, "1", "u1 + u2 + u3 (a local variable, readable, never settable)", |m| {
        m.u1 + m.u2 + m.u3
    })),
];

impl FmuModel for Passthrough {
    const MODEL_NAME: &'static str = "DhtPassthrough";
    const MODEL_IDENTIFIER: &'static str = "DhtPassthrough";
    const GUID: &'static str = "{5d3c7f0e-2a61-4b8e-9f14-0c6e8a2b7d51}";
    const DESCRIPTION: &'static str =
        "Pass-through test model: inputs copied to outputs (FMI layer tests and call-overhead floor)";

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.01 }
    }

    fn documentation_html() -> &'static str {
        "<p>Outputs equal inputs at the end of each step: <code>y1=u1</code>, \
         <code>y2=u2</code>, <code>y3=u3</code>, <code>y_k=k*u1</code>, \
         <code>i_out=i_in</code>, <code>b_out=b_in</code>; <code>x_int</code> \
         integrates <code>u1</code> with the explicit Euler rule.</p>"
    }

    fn initialize(&mut self, start_time: f64, _log: &mut dyn EventLog) -> Result<(), String> {
        self.t_end = start_time;
        self.copy_through();
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventLog) -> Result<(), String> {
        let step = self.n_steps + 1;
        if self.debug_panic_at_step == step {
            panic!("debug_panic_at_step = {step} reached at t = {t}");
        }
        if self.debug_fail_at_step == step {
            return Err(format!("debug_fail_at_step = {step} reached at t = {t}"));
        }
        if self.b_in != self.b_out {
            log.event(format_args!("b_in changed to {} at t = {t}", self.b_in));
        }
        self.x_int += self.u1 * h;
        self.n_steps = step;
        self.t_end = t + h;
        self.copy_through();
        Ok(())
    }
}

fmi_layer::export_fmu!(Passthrough);
fmi_layer::export_fmu3!(Passthrough);
