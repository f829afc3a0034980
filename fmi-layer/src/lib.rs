//! The FMI 2.0 Co-Simulation layer shared by every FMU of the project.
//!
//! Models implement [`FmuModel`] in safe Rust and list their variables once in
//! a [`Variable`] table; `export_fmu!(Model)` emits the 34 `fmi2*` C
//! functions. All `unsafe` code of the project lives in this crate.

pub mod abi;
pub mod abi3;
pub mod docs;
mod export;
mod export3;
pub mod ffi;
pub mod ffi3;
pub mod instance;
pub mod interface;
pub mod model;
pub mod params;
pub mod sample;
pub mod state;
pub mod variables;
pub mod xml;
pub mod xml3;

pub mod presets;
pub mod resources;
pub use instance::{Instance, LOG_CATEGORIES, STATE_FORMAT, STATE_FORMAT_VERSION};
pub use model::{DefaultExperiment, EventLog, FmuModel, NoLog};
pub use sample::SampleClock;
pub use state::{FmiFn, State};
pub use variables::*;
