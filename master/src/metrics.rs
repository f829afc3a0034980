//! The metrics of a recording of the master: the definitions are
//! `dht_eval::metrics` (re-exported here); [`evaluate`] applies them to a
//! [`Record`] in the order of `dht_harness.metrics.evaluate`.

pub use dht_eval::metrics::*;

use crate::cosim::Record;
use serde::Serialize;

/// All metrics of one recording, in the order of `dht_harness.metrics.evaluate`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub step_s: f64,
    pub window_s: Option<[f64; 2]>,
    pub t_first_s: f64,
    pub t_last_s: f64,
    pub events: Vec<EventMetrics>,
    pub paper_event: Option<EventMetrics>,
    pub summary: Summary,
    pub road_load: RoadLoad,
    #[serde(rename = "positive_tractive_energy_kWh")]
    pub positive_tractive_energy_kwh: f64,
    pub speed_band: SpeedBand,
    #[serde(rename = "positive_tractive_energy_trace_kWh", skip_serializing_if = "Option::is_none")]
    pub positive_tractive_energy_trace_kwh: Option<f64>,
}

/// Evaluate a record: jerk filter and event search over the whole record;
/// with a window only events starting inside it are reported and the speed
/// band and tractive energy use the window.
pub fn evaluate(rec: &Record, h: f64, road_load: &RoadLoad, trace: Option<(&[f64], &[f64])>, window: Option<(f64, f64)>) -> Result<Metrics, String> {
    let col = |n: &str| rec.real(n).ok_or_else(|| format!("the record has no column {n}"));
    let t = &rec.time;
    let v = col("v_veh")?;
    let j = jerk(&v, h);
    let a = col("a_veh")?;
    let e_slip = rec.real("E_slip");
    let (tc, we, wi) = (col("T_clutch")?, col("w_eng")?, col("w_in")?);
    let mode = rec.int("mode").ok_or("the record has no column mode")?;
    let sig = Signals { t, v: &v, j: &j, t_clutch: &tc, w_eng: &we, w_in: &wi, a: &a, e_slip: e_slip.as_deref() };
    let mut ems: Vec<EventMetrics> = find_events(&mode, t).iter().map(|e| event_metrics(e, &sig)).collect();
    let sel: Vec<usize> = match window {
        Some((w0, w1)) => {
            ems.retain(|e| w0 - 1e-9 <= e.t_start && e.t_start <= w1 + 1e-9);
            (0..t.len()).filter(|&k| t[k] >= w0 - 1e-9 && t[k] <= w1 + 1e-9).collect()
        }
        None => (0..t.len()).collect(),
    };
    if sel.is_empty() {
        return Err("the window holds no sample of the record".into());
    }
    let ts: Vec<f64> = sel.iter().map(|&k| t[k]).collect();
    let vs: Vec<f64> = sel.iter().map(|&k| v[k]).collect();
    let vts: Vec<f64> = sel.iter().map(|&k| rec.v_target[k]).collect();
    let paper = nearest_event(&ems, PAPER_EVENT_TIME_S).cloned();
    let pte_trace = trace.and_then(|(tt, tv)| {
        let (t0, t1) = (ts[0], ts[ts.len() - 1]);
        let idx: Vec<usize> = (0..tt.len()).filter(|&i| tt[i] >= t0 - 1e-9 && tt[i] <= t1 + 1e-9).collect();
        if idx.len() < 2 {
            return None;
        }
        let a: Vec<f64> = idx.iter().map(|&i| tt[i]).collect();
        let b: Vec<f64> = idx.iter().map(|&i| tv[i] / 3.6).collect();
        Some(positive_tractive_energy(&a, &b, road_load))
    });
    Ok(Metrics {
        step_s: h,
        window_s: window.map(|(a, b)| [a, b]),
        t_first_s: ts[0],
        t_last_s: ts[ts.len() - 1],
        summary: summarize(&ems),
        events: ems,
        paper_event: paper,
        road_load: *road_load,
        positive_tractive_energy_kwh: positive_tractive_energy(&ts, &vs, road_load),
        speed_band: speed_band(&ts, &vs, &vts, trace),
        positive_tractive_energy_trace_kwh: pte_trace,
    })
}
