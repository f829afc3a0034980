//! All metrics of one record ([`Metrics`], [`evaluate`]): the definitions
//! of [`crate::metrics`] applied to a [`Columns`] view, the one
//! implementation behind `dht-master` and the Python harness
//! (`dht_harness.metrics.evaluate`, through the `dht_eval` extension).
//!
//! The jerk filter and the event search run over the whole record; with a
//! window only the events starting inside it are reported and the speed
//! band and the tractive energies are computed over the window.

use crate::drive::{evaluate_drive, Drive, DriveOptions, DriveSignals};
use crate::metrics::{
    event_metrics, find_events, jerk, nearest_event, positive_tractive_energy, speed_band, summarize, EventMetrics,
    RoadLoad, Signals, SpeedBand, Summary,
};
use crate::record::Columns;
use serde::Serialize;

/// The Real columns [`evaluate`] reads (`E_slip` only when present); a
/// record's owner lends at least these.
pub const REAL_COLUMNS: &[&str] =
    &["v_veh", "a_veh", "v_target", "T_clutch", "w_eng", "w_in", "E_slip", "T_dem", "T_brake_req"];
/// The Integer columns [`evaluate`] reads.
pub const INT_COLUMNS: &[&str] = &["mode"];

/// Tolerance of a window's bounds and of the trace samples inside it [s].
const WINDOW_TOL_S: f64 = 1e-9;

/// All metrics of one record, in the order of the metrics documents
/// (`<name>.metrics.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub step_s: f64,
    pub window_s: Option<Vec<f64>>,
    pub t_first_s: f64,
    pub t_last_s: f64,
    pub events: Vec<EventMetrics>,
    /// The event nearest the paper's time (None without one, or no event).
    pub paper_event: Option<EventMetrics>,
    pub summary: Summary,
    pub road_load: RoadLoad,
    #[serde(rename = "positive_tractive_energy_kWh")]
    pub positive_tractive_energy_kwh: f64,
    pub speed_band: SpeedBand,
    /// Of the trace itself over the record's span (None without a trace, or
    /// fewer than two trace samples in the span).
    #[serde(rename = "positive_tractive_energy_trace_kWh", skip_serializing_if = "Option::is_none")]
    pub positive_tractive_energy_trace_kwh: Option<f64>,
    /// Whole-drive driveability of the record (or the window) with the
    /// definitions and the settings used (docs/design.md section 5b).
    pub drive: Drive,
    /// One-line definitions of the whole-drive figures, by name.
    pub drive_definitions: std::collections::BTreeMap<&'static str, &'static str>,
}

/// The range of indices of the increasing `t` with `t0 - tol <= t <= t1 + tol`.
fn span(t: &[f64], t0: f64, t1: f64) -> std::ops::Range<usize> {
    let a = t.partition_point(|&x| x < t0 - WINDOW_TOL_S);
    let b = t.partition_point(|&x| x <= t1 + WINDOW_TOL_S);
    a..b.max(a)
}

/// Refuse a step, a road load, a trace or a window that cannot be
/// evaluated.
fn check_inputs(
    h: f64,
    road_load: &RoadLoad,
    trace: Option<(&[f64], &[f64])>,
    window: Option<(f64, f64)>,
) -> Result<(), String> {
    if !(h.is_finite() && h > 0.0) {
        return Err(format!("the step h must be a positive number of seconds, not {h}"));
    }
    for (key, v) in road_load.entries() {
        if !v.is_finite() {
            return Err(format!("road load {key} is not a finite number: {v}"));
        }
    }
    if let Some((tt, tv)) = trace {
        if tt.len() != tv.len() {
            return Err(format!("the trace has {} times and {} speeds", tt.len(), tv.len()));
        }
        if tt.len() < 2 {
            return Err(format!("the trace has {} sample(s); it needs at least two", tt.len()));
        }
        if tt.iter().chain(tv).any(|x| !x.is_finite()) {
            return Err("the trace holds a value that is not a finite number".into());
        }
        if let Some(k) = tt.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "the trace's times do not increase strictly: sample {} is {} s, sample {k} {} s",
                k + 1,
                tt[k + 1],
                tt[k]
            ));
        }
    }
    if let Some((w0, w1)) = window {
        if !(w0.is_finite() && w1.is_finite() && w0 <= w1) {
            return Err(format!("the window ({w0}, {w1}) is not T_START <= T_STOP in seconds"));
        }
    }
    Ok(())
}

/// All metrics of one record: jerk (10 Hz filtfilt, second difference over
/// the whole record at the step `h`), every E-to-H event with its metrics,
/// the event nearest `t_paper` (None: no paper event), the summary, the
/// positive tractive energy at the wheels of `road_load`, the speed band
/// (against the 1 Hz `trace` (times [s], speeds [km/h]) when given) and the
/// trace's own tractive energy. With a `window` (T0, T1) only the events
/// starting inside it are reported and the whole-record figures use the
/// samples inside it.
///
/// Refused with a message naming the problem: a missing column, a time
/// column that is not strictly increasing or holds a NaN, a NaN in `v_veh`,
/// a step that is not positive, a malformed trace, an empty window.
pub fn evaluate(
    cols: &Columns,
    h: f64,
    road_load: &RoadLoad,
    trace: Option<(&[f64], &[f64])>,
    window: Option<(f64, f64)>,
    t_paper: Option<f64>,
) -> Result<Metrics, String> {
    evaluate_with(cols, h, road_load, trace, window, t_paper, &DriveOptions::default())
}

/// [`evaluate`] with the settings of the whole-drive evaluation (the
/// comfort threshold and the rest of [`DriveOptions`]); the whole-drive
/// block also needs the columns `T_dem` and `T_brake_req`.
pub fn evaluate_with(
    cols: &Columns,
    h: f64,
    road_load: &RoadLoad,
    trace: Option<(&[f64], &[f64])>,
    window: Option<(f64, f64)>,
    t_paper: Option<f64>,
    drive: &DriveOptions,
) -> Result<Metrics, String> {
    check_inputs(h, road_load, trace, window)?;
    cols.check_time()?;
    let t = cols.time();
    let v = cols.check_no_nan("v_veh")?;
    let a = cols.real("a_veh")?;
    let v_target = cols.real("v_target")?;
    let (t_clutch, w_eng, w_in) = (cols.real("T_clutch")?, cols.real("w_eng")?, cols.real("w_in")?);
    let mode = cols.int("mode")?;
    let e_slip = cols.get_real("E_slip");
    let (t_dem, t_brake_req) = (cols.real("T_dem")?, cols.real("T_brake_req")?);

    let j = jerk(v, h);
    let sig = Signals { t, v, j: &j, t_clutch, w_eng, w_in, a, e_slip };
    let mut ems: Vec<EventMetrics> = find_events(mode, t).iter().map(|e| event_metrics(e, &sig)).collect();
    let sel = match window {
        Some((w0, w1)) => {
            ems.retain(|e| w0 - WINDOW_TOL_S <= e.t_start && e.t_start <= w1 + WINDOW_TOL_S);
            span(t, w0, w1)
        }
        None => 0..t.len(),
    };
    if sel.is_empty() {
        return Err("the window holds no sample of the record".into());
    }
    let ds = DriveSignals {
        t: &t[sel.clone()],
        v: &v[sel.clone()],
        j: &j[sel.clone()],
        mode: &mode[sel.clone()],
        t_dem: &t_dem[sel.clone()],
        t_brake_req: &t_brake_req[sel.clone()],
    };
    let drive = evaluate_drive(&ds, h, drive)?;
    let (ts, vs, vts) = (&t[sel.clone()], &v[sel.clone()], &v_target[sel]);
    let (t0, t1) = (ts[0], ts[ts.len() - 1]);
    let paper_event = t_paper.and_then(|tp| nearest_event(&ems, tp).cloned());
    let pte_trace = trace.and_then(|(tt, tv)| {
        let r = span(tt, t0, t1);
        if r.len() < 2 {
            return None;
        }
        let speeds: Vec<f64> = tv[r.clone()].iter().map(|x| x / 3.6).collect();
        Some(positive_tractive_energy(&tt[r], &speeds, road_load))
    });
    Ok(Metrics {
        step_s: h,
        window_s: window.map(|(a, b)| vec![a, b]),
        t_first_s: t0,
        t_last_s: t1,
        summary: summarize(&ems),
        events: ems,
        paper_event,
        road_load: *road_load,
        positive_tractive_energy_kwh: positive_tractive_energy(ts, vs, road_load),
        speed_band: speed_band(ts, vs, vts, trace),
        positive_tractive_energy_trace_kwh: pte_trace,
        drive,
        drive_definitions: crate::drive::DEFINITIONS.into_iter().collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{DEFAULT_ROAD_LOAD, PAPER_EVENT_TIME_S};

    struct Rec {
        t: Vec<f64>,
        reals: Vec<(&'static str, Vec<f64>)>,
        mode: Vec<i32>,
    }

    /// 10 s at 10 ms: a constant speed, one complete E-to-H event from
    /// 4 s to 5 s with a constant slip, another from 8 s to 8.5 s.
    fn record() -> Rec {
        let n = 1001;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let mode: Vec<i32> = t
            .iter()
            .map(|&x| {
                if (4.0..5.0).contains(&x) || (8.0..8.5).contains(&x) {
                    2
                } else if x < 4.0 {
                    1
                } else {
                    7
                }
            })
            .collect();
        let v = vec![10.0; n];
        let slip: Vec<f64> = mode.iter().map(|&m| if m == 2 { 20.0 } else { 0.0 }).collect();
        let reals = vec![
            ("v_veh", v.clone()),
            ("a_veh", vec![0.0; n]),
            ("v_target", v),
            ("T_clutch", vec![50.0; n]),
            ("w_eng", slip.iter().map(|s| 100.0 + s).collect()),
            ("w_in", vec![100.0; n]),
            ("T_dem", vec![0.0; n]),
            ("T_brake_req", vec![0.0; n]),
        ];
        Rec { t, reals, mode }
    }

    fn run(r: &Rec, window: Option<(f64, f64)>, t_paper: Option<f64>) -> Result<Metrics, String> {
        let reals: Vec<(&str, &[f64])> = r.reals.iter().map(|(n, v)| (*n, &v[..])).collect();
        let ints = [("mode", &r.mode[..])];
        let cols = Columns::new(&r.t, &reals, &ints)?;
        evaluate(&cols, 0.01, &DEFAULT_ROAD_LOAD, None, window, t_paper)
    }

    #[test]
    fn events_window_and_paper_event() {
        let r = record();
        let m = run(&r, None, Some(PAPER_EVENT_TIME_S)).unwrap();
        assert_eq!(m.events.len(), 2);
        let e = &m.events[0];
        assert!(e.complete && (e.switch_time_s - 1.0).abs() < 1e-9);
        // |T dw| = 50 * 20 = 1000 W over [4 s, 5 s] (the end sample has no slip: a half step less)
        assert!((e.slip_work_j - (1000.0 * 0.99 + 0.5 * 1000.0 * 0.01)).abs() < 1e-9, "{}", e.slip_work_j);
        assert_eq!(m.paper_event.as_ref().map(|p| p.index), Some(1));
        assert!(run(&r, None, None).unwrap().paper_event.is_none());
        let w = run(&r, Some((3.0, 6.0)), Some(PAPER_EVENT_TIME_S)).unwrap();
        assert_eq!(w.events.len(), 1);
        assert_eq!((w.t_first_s, w.t_last_s), (3.0, 6.0));
        assert_eq!(w.window_s, Some(vec![3.0, 6.0]));
        assert_eq!(run(&r, Some((20.0, 30.0)), None).unwrap_err(), "the window holds no sample of the record");
    }

    #[test]
    fn bad_records_are_refused_naming_the_problem() {
        let mut r = record();
        r.reals.retain(|(n, _)| *n != "w_in");
        assert_eq!(run(&r, None, None).unwrap_err(), "the record has no column w_in");

        let mut r = record();
        r.reals[0].1[500] = f64::NAN;
        assert_eq!(run(&r, None, None).unwrap_err(), "the record's column v_veh is NaN at sample 500 (t = 5 s)");

        let mut r = record();
        r.t[10] = r.t[9];
        assert!(run(&r, None, None).unwrap_err().contains("time column does not increase strictly: sample 10"));

        let mut r = record();
        r.t[3] = f64::NAN;
        assert!(run(&r, None, None).unwrap_err().contains("time column is not finite at sample 3"));

        let r = record();
        let reals: Vec<(&str, &[f64])> = r.reals.iter().map(|(n, v)| (*n, &v[..])).collect();
        let cols = Columns::new(&r.t, &reals, &[]).unwrap();
        assert_eq!(
            evaluate(&cols, 0.01, &DEFAULT_ROAD_LOAD, None, None, None).unwrap_err(),
            "the record has no column mode"
        );
        let ints = [("mode", &r.mode[..])];
        let cols = Columns::new(&r.t, &reals, &ints).unwrap();
        assert!(evaluate(&cols, 0.0, &DEFAULT_ROAD_LOAD, None, None, None).unwrap_err().contains("step h"));
        let (tt, tv) = ([0.0, 1.0], [0.0]);
        assert!(evaluate(&cols, 0.01, &DEFAULT_ROAD_LOAD, Some((&tt, &tv)), None, None)
            .unwrap_err()
            .contains("2 times and 1 speeds"));
    }
}
