//! The trait every FMU model of the project implements. The model is plain
//! safe Rust: the C ABI (see `abi`) owns pointers, call sequence, argument
//! checks, logging and FMU state.

use crate::variables::Variable;
use serde::{de::DeserializeOwned, Serialize};

/// Where a model reports events (engine fired, clutch locked, ...) during a
/// step. The ABI forwards them to the host's logger under the category
/// `logEvents` when that category is enabled; formatting costs nothing when
/// it is not.
pub trait EventLog {
    fn event(&mut self, msg: std::fmt::Arguments<'_>);
}

/// An [`EventLog`] that drops everything (direct Rust use of a model).
pub struct NoLog;
impl EventLog for NoLog {
    fn event(&mut self, _msg: std::fmt::Arguments<'_>) {}
}

/// Default experiment written into modelDescription.xml.
#[derive(Debug, Clone, Copy)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// An FMI 2.0 Co-Simulation model.
///
/// `Default` gives the start values of every variable (the XML start values
/// are read from it). `Clone` backs fmi2GetFMUstate, serde backs
/// fmi2SerializeFMUstate.
pub trait FmuModel: Default + Clone + Send + Serialize + DeserializeOwned + 'static {
    /// modelName attribute.
    const MODEL_NAME: &'static str;
    /// modelIdentifier: the binary's file name without extension.
    const MODEL_IDENTIFIER: &'static str;
    /// GUID checked by fmi2Instantiate.
    const GUID: &'static str;
    /// One-line description for modelDescription.xml.
    const DESCRIPTION: &'static str;

    /// The variable table (value references unique across all types).
    fn variables() -> &'static [Variable<Self>];

    /// Default experiment of the modelDescription.
    fn default_experiment() -> DefaultExperiment;

    /// Model equations and notes as an HTML fragment for
    /// documentation/index.html (the variable list is added by the
    /// packaging tool from the table).
    fn documentation_html() -> &'static str;

    /// Called by fmi2ExitInitializationMode before [`FmuModel::initialize`],
    /// with the FMU's resources folder (the directory behind
    /// fmuResourceLocation; `None` when the master gave none or not a
    /// `file:` URI): read the files the model needs (return a message
    /// naming the file and the problem on error). The default reads
    /// nothing.
    fn load_resources(&mut self, _resources: Option<&std::path::Path>, _log: &mut dyn EventLog) -> Result<(), String> {
        Ok(())
    }

    /// Called by fmi2ExitInitializationMode: validate parameters (return a
    /// message naming the parameter on error) and compute derived
    /// quantities and initial outputs.
    fn initialize(&mut self, start_time: f64, log: &mut dyn EventLog) -> Result<(), String>;

    /// Called when the master has set tunable parameters in step mode
    /// (fmi2Set* after fmi2ExitInitializationMode), on a copy of the model
    /// that holds the new values: check them as [`FmuModel::initialize`]
    /// does (bounds, cross-checks; return a message naming the parameter)
    /// and update what is derived from them, without touching the state of
    /// the model. On an error the layer refuses the call with fmi2Error and
    /// the model keeps its old values; on success the copy replaces it, and
    /// the next fmi2DoStep uses the new values. The default checks the
    /// bounds of the variable table.
    fn retune(&mut self, _log: &mut dyn EventLog) -> Result<(), String> {
        crate::variables::check_parameter_bounds(self)
    }

    /// Advance the model from `t` to `t + h` [s]. The ABI has already checked
    /// that `h > 0`, finite, and that `t` is where the last step ended.
    /// Return `Err(message)` for a step the model cannot honour.
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventLog) -> Result<(), String>;
}
