//! Mode-switch quality metrics, the definitions of `dht_harness.metrics`
//! (docs/design.md section 5; paper Section 3.4):
//!
//! - jerk: v_veh sampled at h (10 ms), 2nd-order Butterworth 10 Hz
//!   low-pass applied forward and backward (scipy.signal.filtfilt with its
//!   defaults), then `(v[k+1] - 2 v[k] + v[k-1]) / h^2`; NaN at both ends;
//! - E-to-H event: first step with mode 2 to the first step with mode 7;
//!   leaving 2..6 for another mode, or the end of the record, makes it
//!   incomplete;
//! - per event: min, max, max |j| over [start - 0.5 s, end + 1.0 s]; slip
//!   work W = trapezoidal integral of |T_clutch (w_eng - w_in)| over
//!   [start, end] (and the plant's E_slip difference); switch time; max
//!   acceleration (a_veh) over [start, end];
//! - summary, speed band (UN GTR 15 tolerance against the 1 Hz trace),
//!   positive tractive energy at the wheels.

use crate::numeric;
use fmi_layer::interface::Mode;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub const JERK_CUTOFF_HZ: f64 = 10.0;
pub const WINDOW_BEFORE_S: f64 = 0.5;
pub const WINDOW_AFTER_S: f64 = 1.0;
pub const PAPER_EVENT_TIME_S: f64 = 606.85;
pub const SPEED_BAND_KMH: f64 = 2.0;

/// Zero-phase Butterworth low-pass of a signal sampled every h seconds.
pub fn lowpass(v: &[f64], h: f64, cutoff_hz: f64) -> Vec<f64> {
    let nyquist = 0.5 / h;
    if cutoff_hz >= nyquist || v.len() <= 9 {
        return v.to_vec();
    }
    let (b, a) = numeric::butter_lowpass2(cutoff_hz / nyquist);
    numeric::filtfilt(&b, &a, v)
}

/// Central second difference / h^2; NaN at the first and last sample.
pub fn second_difference(x: &[f64], h: f64) -> Vec<f64> {
    let mut out = vec![f64::NAN; x.len()];
    if x.len() >= 3 {
        let hh = h * h;
        for k in 1..x.len() - 1 {
            out[k] = (x[k + 1] - 2.0 * x[k] + x[k - 1]) / hh;
        }
    }
    out
}

/// Jerk [m/s^3] from the vehicle speed [m/s] sampled every h [s].
pub fn jerk(v: &[f64], h: f64) -> Vec<f64> {
    second_difference(&lowpass(v, h, JERK_CUTOFF_HZ), h)
}

/// One E-to-H switch in a mode trace (indices into the record).
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub index: usize,
    pub k_start: usize,
    pub k_end: usize,
    pub complete: bool,
    pub t_start: f64,
    pub t_end: f64,
    /// First time of each mode 2..7 reached.
    pub stage_times: BTreeMap<i32, f64>,
    pub end_reason: String,
}

/// Python's `f"{x:.2f}"`.
fn f2(x: f64) -> String {
    format!("{x:.2}")
}

/// E-to-H events of a mode trace.
pub fn find_events(mode: &[i32], t: &[f64]) -> Vec<Event> {
    let n = mode.len();
    let mut events = Vec::new();
    let mut k = 0;
    let stage = Mode::is_e2h_code;
    while k < n {
        if mode[k] != Mode::Trigger {
            k += 1;
            continue;
        }
        let start = k;
        let mut st = BTreeMap::new();
        st.insert(Mode::Trigger.code(), t[k]);
        let mut j = k + 1;
        while j < n && stage(mode[j]) {
            st.entry(mode[j]).or_insert(t[j]);
            j += 1;
        }
        let index = events.len();
        if j < n && mode[j] == Mode::Hybrid {
            st.insert(Mode::Hybrid.code(), t[j]);
            events.push(Event {
                index,
                k_start: start,
                k_end: j,
                complete: true,
                t_start: t[start],
                t_end: t[j],
                stage_times: st,
                end_reason: "mode 7".into(),
            });
            k = j + 1;
        } else if j < n {
            events.push(Event {
                index,
                k_start: start,
                k_end: j,
                complete: false,
                t_start: t[start],
                t_end: t[j],
                stage_times: st,
                end_reason: format!("aborted: mode {} at t = {} s", mode[j], f2(t[j])),
            });
            k = j;
        } else {
            events.push(Event {
                index,
                k_start: start,
                k_end: n - 1,
                complete: false,
                t_start: t[start],
                t_end: t[n - 1],
                stage_times: st,
                end_reason: "record ended before mode 7".into(),
            });
            k = n;
        }
    }
    events
}

fn trapz(y: &[f64], x: &[f64]) -> f64 {
    if y.len() < 2 {
        return 0.0;
    }
    let terms: Vec<f64> = (0..y.len() - 1).map(|i| 0.5 * (y[i + 1] + y[i]) * (x[i + 1] - x[i])).collect();
    numeric::sum(&terms)
}

/// W = integral of |T_clutch (w_eng - w_in)| dt [J] (trapezoidal).
pub fn slip_work(t_clutch: &[f64], w_eng: &[f64], w_in: &[f64], t: &[f64]) -> f64 {
    let p: Vec<f64> = (0..t.len()).map(|i| (t_clutch[i] * (w_eng[i] - w_in[i])).abs()).collect();
    trapz(&p, t)
}

/// Metrics of one event (the layout of the metrics documents' events).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventMetrics {
    pub index: usize,
    pub complete: bool,
    pub t_start: f64,
    pub t_end: f64,
    pub switch_time_s: f64,
    pub jerk_min: f64,
    pub jerk_max: f64,
    pub max_abs_jerk: f64,
    pub t_max_abs_jerk: f64,
    #[serde(rename = "slip_work_J")]
    pub slip_work_j: f64,
    #[serde(rename = "slip_work_plant_J")]
    pub slip_work_plant_j: Option<f64>,
    pub max_accel: f64,
    pub max_abs_accel: f64,
    pub v_start_kmh: f64,
    pub stage_times: BTreeMap<String, f64>,
    pub end_reason: String,
}

/// The signals the metrics read, whole record.
pub struct Signals<'a> {
    pub t: &'a [f64],
    pub v: &'a [f64],
    pub j: &'a [f64],
    pub t_clutch: &'a [f64],
    pub w_eng: &'a [f64],
    pub w_in: &'a [f64],
    pub a: &'a [f64],
    pub e_slip: Option<&'a [f64]>,
}

fn max(v: impl Iterator<Item = f64>) -> f64 {
    // numpy.max: NaN propagates
    let mut m = f64::NEG_INFINITY;
    for x in v {
        if x.is_nan() {
            return f64::NAN;
        }
        if x > m {
            m = x;
        }
    }
    m
}

/// Metrics of one event from the whole-record signals.
pub fn event_metrics(ev: &Event, s: &Signals) -> EventMetrics {
    let lo = ev.t_start - WINDOW_BEFORE_S - 1e-9;
    let hi = ev.t_end + WINDOW_AFTER_S + 1e-9;
    // the samples with lo <= t <= hi: a range, the time axis increasing
    let k0 = s.t.partition_point(|&x| x < lo);
    let win: Vec<usize> = (k0..s.t.partition_point(|&x| x <= hi).max(k0)).collect();
    let fin: Vec<usize> = win.iter().copied().filter(|&k| s.j[k].is_finite()).collect();
    let (jmin, jmax, jabs, tj) = if fin.is_empty() {
        (f64::NAN, f64::NAN, f64::NAN, f64::NAN)
    } else {
        let jmin = fin.iter().map(|&k| s.j[k]).fold(f64::INFINITY, f64::min);
        let jmax = fin.iter().map(|&k| s.j[k]).fold(f64::NEG_INFINITY, f64::max);
        // argmax of where(finite, |j|, -1): first maximum
        let mut best = win[0];
        let mut bv = f64::NEG_INFINITY;
        for &k in &win {
            let v = if s.j[k].is_finite() { s.j[k].abs() } else { -1.0 };
            if v > bv {
                bv = v;
                best = k;
            }
        }
        (jmin, jmax, s.j[best].abs(), s.t[best])
    };
    let sl = ev.k_start..ev.k_end + 1;
    let w = slip_work(&s.t_clutch[sl.clone()], &s.w_eng[sl.clone()], &s.w_in[sl.clone()], &s.t[sl.clone()]);
    let w_plant = s.e_slip.map(|e| e[ev.k_end] - e[ev.k_start]);
    let a_ev = &s.a[sl];
    EventMetrics {
        index: ev.index,
        complete: ev.complete,
        t_start: ev.t_start,
        t_end: ev.t_end,
        switch_time_s: ev.t_end - ev.t_start,
        jerk_min: jmin,
        jerk_max: jmax,
        max_abs_jerk: jabs,
        t_max_abs_jerk: tj,
        slip_work_j: w,
        slip_work_plant_j: w_plant,
        max_accel: max(a_ev.iter().copied()),
        max_abs_accel: max(a_ev.iter().map(|x| x.abs())),
        v_start_kmh: s.v[ev.k_start] * 3.6,
        stage_times: ev.stage_times.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        end_reason: ev.end_reason.clone(),
    }
}

/// The event whose start is nearest `t_ref` (first on ties).
pub fn nearest_event(events: &[EventMetrics], t_ref: f64) -> Option<&EventMetrics> {
    let mut best: Option<&EventMetrics> = None;
    for e in events {
        let nearer = match best {
            None => true,
            Some(b) => (e.t_start - t_ref).abs() < (b.t_start - t_ref).abs(),
        };
        if nearer {
            best = Some(e);
        }
    }
    best
}

/// Python's `round(x, 2)`.
pub fn round2(x: f64) -> f64 {
    format!("{x:.2}").parse().unwrap_or(x)
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stat {
    pub worst: Option<f64>,
    pub worst_at_s: Option<f64>,
    pub median: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub count: usize,
    pub complete: usize,
    pub incomplete_at_s: Vec<f64>,
    pub max_abs_jerk: Stat,
    #[serde(rename = "slip_work_J")]
    pub slip_work_j: Stat,
    pub switch_time_s: Stat,
    pub max_accel: Stat,
}

fn stat(comp: &[&EventMetrics], get: impl Fn(&EventMetrics) -> f64) -> Stat {
    let vals: Vec<f64> = comp.iter().map(|e| get(e)).collect();
    if vals.iter().all(|v| !v.is_finite()) {
        return Stat { worst: None, worst_at_s: None, median: None };
    }
    // nanargmax: first maximum ignoring NaN
    let mut kw = 0;
    let mut bv = f64::NEG_INFINITY;
    let mut first = true;
    for (i, &v) in vals.iter().enumerate() {
        if v.is_nan() {
            continue;
        }
        if first || v > bv {
            bv = v;
            kw = i;
            first = false;
        }
    }
    let finite: Vec<f64> = vals.iter().copied().filter(|v| !v.is_nan()).collect();
    let fin = |x: f64| if x.is_finite() { Some(x) } else { None };
    Stat { worst: fin(vals[kw]), worst_at_s: Some(round2(comp[kw].t_start)), median: fin(numeric::median(&finite)) }
}

pub fn summarize(ems: &[EventMetrics]) -> Summary {
    let comp: Vec<&EventMetrics> = ems.iter().filter(|e| e.complete).collect();
    Summary {
        count: ems.len(),
        complete: comp.len(),
        incomplete_at_s: ems.iter().filter(|e| !e.complete).map(|e| round2(e.t_start)).collect(),
        max_abs_jerk: stat(&comp, |e| e.max_abs_jerk),
        slip_work_j: stat(&comp, |e| e.slip_work_j),
        switch_time_s: stat(&comp, |e| e.switch_time_s),
        max_accel: stat(&comp, |e| e.max_accel),
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedBand {
    pub max_dev_kmh: f64,
    pub t_max_dev_s: f64,
    pub band_kmh: f64,
    pub fraction_outside: f64,
    pub inside: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_excess_kmh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_max_excess_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inside_regulation_band: Option<bool>,
}

fn argmax(v: &[f64]) -> usize {
    let mut k = 0;
    for i in 1..v.len() {
        if v[i] > v[k] || (v[i].is_nan() && !v[k].is_nan()) {
            k = i;
            if v[i].is_nan() {
                break;
            }
        }
    }
    k
}

/// Deviation of the achieved speed from the target, and the regulation's
/// tolerance (+-2 km/h combined with +-1 s) against the 1 Hz trace.
pub fn speed_band(t: &[f64], v: &[f64], v_target: &[f64], trace: Option<(&[f64], &[f64])>) -> SpeedBand {
    let band = SPEED_BAND_KMH;
    let dev: Vec<f64> = (0..t.len()).map(|i| (v[i] - v_target[i]) * 3.6).collect();
    let absdev: Vec<f64> = dev.iter().map(|d| d.abs()).collect();
    let k = argmax(&absdev);
    let outside = absdev.iter().filter(|d| **d > band).count();
    let mut out = SpeedBand {
        max_dev_kmh: absdev[k],
        t_max_dev_s: t[k],
        band_kmh: band,
        fraction_outside: outside as f64 / t.len() as f64,
        inside: absdev[k] <= band,
        max_excess_kmh: None,
        t_max_excess_s: None,
        inside_regulation_band: None,
    };
    if let Some((tt, tv)) = trace {
        let tol = 1.0;
        let n = tt.len();
        let diffs: Vec<f64> = tt.windows(2).map(|w| w[1] - w[0]).collect();
        let dt = numeric::median(&diffs);
        let nwin = (tol / dt).ceil() as i64;
        let mut excess = Vec::with_capacity(t.len());
        // the table searches walk along the trace when the times increase (a record), else bisect
        let walking = t.windows(2).all(|w| w[0] <= w[1]) && tt.windows(2).all(|w| w[0] <= w[1]);
        let (mut w_lo, mut w_hi, mut w_at) = (numeric::Walk::new(tt), numeric::Walk::new(tt), numeric::Walk::new(tt));
        for i in 0..t.len() {
            let ti = t[i];
            let (a, b, idx) = if walking {
                (w_lo.upto(ti - tol), w_hi.upto(ti + tol), w_at.before(ti))
            } else {
                (
                    tt.partition_point(|&x| x <= ti - tol),
                    tt.partition_point(|&x| x <= ti + tol),
                    tt.partition_point(|&x| x < ti),
                )
            };
            let (l, r) = (numeric::interp_at(ti - tol, tt, tv, a), numeric::interp_at(ti + tol, tt, tv, b));
            let (mut lo, mut hi) = (l.min(r), l.max(r));
            let idx = idx as i64;
            for off in (-nwin - 1)..(nwin + 1) {
                let ii = (idx + off).clamp(0, n as i64 - 1) as usize;
                if (tt[ii] - ti).abs() <= tol {
                    lo = lo.min(tv[ii]);
                    hi = hi.max(tv[ii]);
                }
            }
            let vk = v[i] * 3.6;
            excess.push((vk - (hi + band)).max((lo - band) - vk).max(0.0));
        }
        let ke = argmax(&excess);
        out.max_excess_kmh = Some(excess[ke]);
        out.t_max_excess_s = Some(t[ke]);
        out.inside_regulation_band = Some(excess[ke] <= 1e-9);
    }
    out
}

/// Road-load parameters of the paper's vehicle, used where the plant has none.
pub const DEFAULT_ROAD_LOAD: RoadLoad = RoadLoad { m: 1889.0, cd: 0.395, a: 2.705, f: 0.014, rho: 1.2, g: 9.81 };

/// Road-load parameters (metrics.road_force).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoadLoad {
    pub m: f64,
    #[serde(rename = "Cd")]
    pub cd: f64,
    #[serde(rename = "A")]
    pub a: f64,
    pub f: f64,
    pub rho: f64,
    pub g: f64,
}

impl RoadLoad {
    /// The keys of the metrics documents, in their order.
    pub const KEYS: [&'static str; 6] = ["m", "Cd", "A", "f", "rho", "g"];

    /// (key, value) in the order of [`RoadLoad::KEYS`].
    pub fn entries(&self) -> [(&'static str, f64); 6] {
        [("m", self.m), ("Cd", self.cd), ("A", self.a), ("f", self.f), ("rho", self.rho), ("g", self.g)]
    }

    /// The parameter of key `key` ("m", "Cd", "A", "f", "rho", anything
    /// else "g").
    pub fn slot(&mut self, key: &str) -> &mut f64 {
        match key {
            "m" => &mut self.m,
            "Cd" => &mut self.cd,
            "A" => &mut self.a,
            "f" => &mut self.f,
            "rho" => &mut self.rho,
            _ => &mut self.g,
        }
    }
}

/// Road load F = m g f + 0.5 rho Cd A v^2 [N] (rolling resistance only while moving).
pub fn road_force(v: f64, p: &RoadLoad) -> f64 {
    let moving = if v > 1e-6 { 1.0 } else { 0.0 };
    (p.m * p.g * p.f * moving) + (0.5 * p.rho * p.cd * p.a * v * v)
}

/// Sum over steps of max(0, (m a + F_road) v) dt [kWh] (step acceleration,
/// mean speed of the step, no rotating-mass factor).
pub fn positive_tractive_energy(t: &[f64], v: &[f64], p: &RoadLoad) -> f64 {
    let terms: Vec<f64> = (0..t.len().saturating_sub(1))
        .map(|i| {
            let dt = t[i + 1] - t[i];
            let a = (v[i + 1] - v[i]) / dt;
            let vm = 0.5 * (v[i + 1] + v[i]);
            let pw = (p.m * a + road_force(vm, p)) * vm;
            pw.max(0.0) * dt
        })
        .collect();
    numeric::sum(&terms) / 3.6e6
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_complete_aborted_and_unfinished() {
        let mode = [1, 2, 3, 4, 7, 7, 1, 2, 3, 8, 1, 2, 5];
        let t: Vec<f64> = (0..mode.len()).map(|k| k as f64 * 0.01).collect();
        let ev = find_events(&mode, &t);
        assert_eq!(ev.len(), 3);
        assert!(ev[0].complete && ev[0].k_start == 1 && ev[0].k_end == 4);
        assert_eq!(ev[0].stage_times.len(), 4);
        assert!(!ev[1].complete && ev[1].end_reason == "aborted: mode 8 at t = 0.09 s");
        assert!(!ev[2].complete && ev[2].end_reason == "record ended before mode 7");
    }

    #[test]
    fn jerk_of_a_parabola_is_zero_inside() {
        // v = t^2: filtered (unity DC gain) second difference is 2 (acceleration rate), jerk of
        // a quadratic speed is constant: check the interior
        let h = 0.01;
        let v: Vec<f64> = (0..1000).map(|k| 3.0 * (k as f64 * h)).collect();
        let j = jerk(&v, h);
        assert!(j[0].is_nan() && j[999].is_nan());
        for x in &j[50..950] {
            assert!(x.abs() < 1e-6, "{x}");
        }
    }

    #[test]
    fn tractive_energy_of_a_constant_speed_is_road_load_times_distance() {
        let p = DEFAULT_ROAD_LOAD;
        let t: Vec<f64> = (0..101).map(|k| k as f64).collect();
        let v = vec![10.0; 101];
        let e = positive_tractive_energy(&t, &v, &p);
        let f = road_force(10.0, &p);
        assert!((e - f * 1000.0 / 3.6e6).abs() < 1e-12);
    }
}
