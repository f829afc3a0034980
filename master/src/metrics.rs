//! The metrics of a recording of the master: `dht_eval` owns them (the
//! definitions of `eval::metrics`, re-exported here, and
//! `eval::evaluate`); [`evaluate`] lends the columns of a [`Record`]
//! to `eval::evaluate::evaluate` as a `eval::record::Columns`.

pub use eval::evaluate::Metrics;
pub use eval::metrics::*;

use crate::cosim::Record;
use eval::evaluate::{INT_COLUMNS, REAL_COLUMNS};
use eval::record::Columns;

/// Evaluate a record (`eval::evaluate::evaluate` over the columns it
/// reads, the paper's event nearest `t_paper`).
pub fn evaluate(
    rec: &Record,
    h: f64,
    road_load: &RoadLoad,
    trace: Option<(&[f64], &[f64])>,
    window: Option<(f64, f64)>,
    t_paper: Option<f64>,
) -> Result<Metrics, String> {
    // the row-major record's columns that the metrics read, one copy each
    let reals: Vec<(&str, Vec<f64>)> = REAL_COLUMNS.iter().filter_map(|&n| rec.real(n).map(|c| (n, c))).collect();
    let ints: Vec<(&str, Vec<i32>)> = INT_COLUMNS.iter().filter_map(|&n| rec.int(n).map(|c| (n, c))).collect();
    let reals: Vec<(&str, &[f64])> = reals.iter().map(|(n, c)| (*n, &c[..])).collect();
    let ints: Vec<(&str, &[i32])> = ints.iter().map(|(n, c)| (*n, &c[..])).collect();
    let cols = Columns::new(&rec.time, &reals, &ints)?;
    eval::evaluate::evaluate(&cols, h, road_load, trace, window, t_paper)
}
