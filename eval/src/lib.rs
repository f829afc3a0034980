//! `eval`: the one implementation of what a run is measured against and
//! how, for `dht-master` and (through the `dht_eval` Python extension of
//! eval/python/) the Python harness:
//!
//! - [`cycle`]: the drive cycle (the WLTC class 3b file of the project with
//!   its checksum and phases, recognised by the SHA-256 of its samples; user
//!   traces read as Python's csv module reads them, and refused naming the
//!   row and the reason) and its interpolation to the communication points;
//! - [`record`]: [`record::Columns`], the view of a run's record by column
//!   name that the metrics read;
//! - [`metrics`]: the mode-switch metrics of docs/design.md section 5 (jerk
//!   by the 10 Hz Butterworth filtfilt and second difference, E-to-H events,
//!   slip work, switch time, summary, speed band, positive tractive energy);
//! - [`evaluate`]: all of them over one record ([`evaluate::Metrics`]);
//! - [`numeric`]: the numerical kernels they need, written to give NumPy's
//!   and SciPy's results (interp, sum, median, butter, lfilter_zi,
//!   filtfilt);
//! - [`sha256`]: the fingerprints of files and samples;
//! - [`ssv`]: SSP 1.0 parameter-value files (SSV): read, checked against a
//!   model's variables (described plainly, no FMU needed), written;
//! - [`pyfmt`]: Python's number and string formats, for messages that read
//!   as the harness's always did.
#![forbid(unsafe_code)]

pub mod cycle;
pub mod drive;
pub mod evaluate;
pub mod metrics;
pub mod numeric;
pub mod pyfmt;
pub mod record;
pub mod sha256;
pub mod ssv;
