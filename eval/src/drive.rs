//! Whole-drive driveability (docs/design.md section 5b): the jerk of the
//! paper's filter (section 5) over the whole record, cut into episodes
//! where |jerk| exceeds a comfort threshold, each classified by its cause
//! from the controller's mode and the plant's signals, with per-class and
//! whole-drive figures, the roll-back after stops, the brake chatter at
//! rest and the entries into the abort and degraded modes.
//!
//! - **episode**: a maximal run of samples with |j| > `comfort_mps3`; runs
//!   separated by at most `merge_gap_s` are one episode (a jerk oscillation
//!   dips below the threshold at each zero crossing);
//! - **class** of an episode, the first that applies: `abort` (it overlaps
//!   a span of mode 11, the span extended by [`CONTEXT_BEFORE_S`] before and
//!   [`CONTEXT_AFTER_S`] after, as the paper's event window), `lost` (mode
//!   12 likewise), `e2h` (modes 2..6 likewise), `h2e` (mode 8), `shift`
//!   (modes 9, 10), `stop` (the car comes to rest, |v| falling to
//!   `v_rest_kmh`, within the episode widened by [`CONTEXT_BEFORE_S`] on
//!   both sides), `launch` (the car is at rest in the episode or the
//!   [`CONTEXT_BEFORE_S`] before it and leaves rest within
//!   [`CONTEXT_AFTER_S`] of it), `stop` again for an episode wholly at rest
//!   (standstill), `tip` (the driver's demand `T_dem` moves
//!   by more than `tip_delta_nm` over the episode and the
//!   [`CONTEXT_BEFORE_S`] before it), `cruise` (anything else);
//! - per class: count, worst |j| and where, median and 95th percentile of
//!   the episodes' worst |j| (NumPy's linear percentile), seconds above the
//!   threshold (samples above it times the step);
//! - whole drive: worst |j| and where, seconds above 2.5, 5.39 and
//!   10 m/s^3, roll-back (the lowest speed, km/h, when it is below zero),
//!   brake chatter (reversals of the brake command `T_brake_req`, changes
//!   below [`BRAKE_DEADBAND_NM`] ignored, per second at rest), entries into
//!   modes 11 and 12.

use crate::numeric;
use fmi_layer::interface::Mode;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Default comfort threshold of an episode [m/s^3] (a common comfort bound).
pub const COMFORT_MPS3: f64 = 2.5;
/// The thresholds of the whole drive's seconds-above figures [m/s^3]: the
/// comfort bound, the paper's coordinated worst jerk (5.39) and a common
/// upper bound of shift quality (10).
pub const SECONDS_ABOVE_MPS3: [f64; 3] = [2.5, 5.39, 10.0];
/// Runs of samples above the threshold this close [s] are one episode.
pub const MERGE_GAP_S: f64 = 0.3;
/// Below this speed magnitude [km/h] the car is at rest.
pub const V_REST_KMH: f64 = 0.5;
/// A change of the driver's wheel-torque demand [N.m] that makes an
/// episode a tip-in or tip-out.
pub const TIP_DELTA_NM: f64 = 400.0;
/// Context of a cause before an episode [s] (the paper's event window
/// starts this long before the event).
pub const CONTEXT_BEFORE_S: f64 = 0.5;
/// Context of a cause after it ends [s] (the paper's event window ends this
/// long after the event).
pub const CONTEXT_AFTER_S: f64 = 1.0;
/// Brake command changes below this [N.m] are not counted as reversals.
pub const BRAKE_DEADBAND_NM: f64 = 1.0;

/// The causes of an episode, in the order they are tested.
pub const CLASSES: [&str; 9] = ["abort", "lost", "e2h", "h2e", "shift", "stop", "launch", "tip", "cruise"];

/// Settings of the evaluation (defaults: the constants above).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DriveOptions {
    pub comfort_mps3: f64,
    pub merge_gap_s: f64,
    pub v_rest_kmh: f64,
    pub tip_delta_nm: f64,
}

impl Default for DriveOptions {
    fn default() -> Self {
        DriveOptions {
            comfort_mps3: COMFORT_MPS3,
            merge_gap_s: MERGE_GAP_S,
            v_rest_kmh: V_REST_KMH,
            tip_delta_nm: TIP_DELTA_NM,
        }
    }
}

impl DriveOptions {
    /// Refuse a setting that is not finite and positive, naming it.
    pub fn check(&self) -> Result<(), String> {
        for (name, v) in [
            ("comfort_mps3", self.comfort_mps3),
            ("merge_gap_s", self.merge_gap_s),
            ("v_rest_kmh", self.v_rest_kmh),
            ("tip_delta_nm", self.tip_delta_nm),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("whole-drive evaluation: {name} = {v} is not a finite positive number"));
            }
        }
        Ok(())
    }
}

/// The signals the classification reads, whole record, one sample per step.
pub struct DriveSignals<'a> {
    /// Time [s].
    pub t: &'a [f64],
    /// Vehicle speed [m/s].
    pub v: &'a [f64],
    /// Jerk [m/s^3] of [`crate::metrics::jerk`] (NaN at both ends).
    pub j: &'a [f64],
    /// The controller's mode code.
    pub mode: &'a [i32],
    /// The driver's wheel-torque demand [N.m].
    pub t_dem: &'a [f64],
    /// The friction brake request [N.m].
    pub t_brake_req: &'a [f64],
}

/// One stretch of the drive with |jerk| above the threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    pub t_start: f64,
    pub t_end: f64,
    pub max_abs_jerk: f64,
    pub t_max_abs_jerk: f64,
    /// Vehicle speed at the worst sample [km/h].
    pub v_kmh: f64,
    pub seconds_above: f64,
    pub class: String,
}

/// Figures of the episodes of one class.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassStats {
    pub count: usize,
    pub worst: Option<f64>,
    pub worst_at_s: Option<f64>,
    pub median: Option<f64>,
    pub p95: Option<f64>,
    pub seconds_above: f64,
}

/// The whole-drive figures of one record (read back from a metrics
/// document to print [`Drive::summary`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    pub options: DriveOptions,
    pub max_abs_jerk: f64,
    pub t_max_abs_jerk: f64,
    /// The cause of the episode holding the worst sample ("-" when it lies
    /// in none: below the threshold).
    pub class_max_abs_jerk: String,
    /// Seconds with |j| above each of [`SECONDS_ABOVE_MPS3`] (keys as
    /// written: "2.5", "5.39", "10").
    pub seconds_above: BTreeMap<String, f64>,
    /// Lowest vehicle speed [km/h] when it is below zero, else 0.
    pub rollback_kmh: f64,
    pub t_rollback_s: Option<f64>,
    /// Time at rest [s].
    pub rest_s: f64,
    /// Reversals of the brake command per second at rest.
    pub brake_chatter_per_s: f64,
    pub brake_reversals_at_rest: usize,
    /// Entries into mode 11 (abort) and mode 12 (measurements lost).
    pub entries_abort: usize,
    pub entries_lost: usize,
    /// Per class of [`CLASSES`], in that order.
    pub classes: BTreeMap<String, ClassStats>,
    pub episodes: Vec<Episode>,
}

/// One-line definitions of the figures, by their names in [`Drive`].
pub const DEFINITIONS: [(&str, &str); 10] = [
    (
        "max_abs_jerk",
        "largest |jerk| of the whole record [m/s^3] (10 Hz Butterworth filtfilt, second difference); \
        class_max_abs_jerk: its episode's cause",
    ),
    ("seconds_above", "seconds with |jerk| above 2.5, 5.39 and 10 m/s^3"),
    ("rollback_kmh", "lowest vehicle speed [km/h] when below zero (0 when the car never rolls back)"),
    ("rest_s", "seconds with |v_veh| at or below v_rest_kmh"),
    ("brake_chatter_per_s", "reversals of T_brake_req (changes below 1 N.m ignored) per second at rest"),
    ("entries_abort", "entries into mode 11 (switch or shift aborted)"),
    ("entries_lost", "entries into mode 12 (measurements lost)"),
    ("episodes", "maximal runs with |jerk| > comfort_mps3, runs merge_gap_s apart joined, classified by cause"),
    ("classes", "per cause: count, worst, median, p95 of the episodes' worst |jerk|, seconds above the threshold"),
    (
        "class order",
        "abort, lost, e2h, h2e, shift (mode spans widened by 0.5 s before, 1 s after), stop, launch, tip, \
        cruise",
    ),
];

impl Drive {
    /// The lines a master prints of the whole drive (units in the text).
    pub fn summary(&self) -> String {
        let sa = |k: f64| self.seconds_above.get(&key(k)).copied().unwrap_or(f64::NAN);
        let mut out = format!(
            "  whole drive: worst |jerk| {:.2} m/s^3 at {:.2} s ({}); seconds above 2.5 / 5.39 / 10 m/s^3: {:.2} / \
                {:.2} / {:.2}; {} episodes above {} m/s^3",
            self.max_abs_jerk,
            self.t_max_abs_jerk,
            self.class_max_abs_jerk,
            sa(2.5),
            sa(5.39),
            sa(10.0),
            self.episodes.len(),
            self.options.comfort_mps3
        );
        let by: Vec<String> = CLASSES
            .iter()
            .filter_map(|c| {
                self.classes
                    .get(*c)
                    .filter(|s| s.count > 0)
                    .map(|s| format!("{c} {} ({:.2})", s.count, s.worst.unwrap_or(f64::NAN)))
            })
            .collect();
        if !by.is_empty() {
            out.push_str(&format!("\n  episodes by cause, count (worst |jerk| m/s^3): {}", by.join(", ")));
        }
        out.push_str(&format!(
            "\n  roll-back {:.2} km/h; brake chatter at rest {:.1} reversals/s ({:.1} s at rest); entries into mode \
                11: {}, mode 12: {}",
            self.rollback_kmh, self.brake_chatter_per_s, self.rest_s, self.entries_abort, self.entries_lost
        ));
        out
    }
}

/// Spans [t_first, t_last] of consecutive samples whose mode satisfies `pred`.
fn mode_spans(t: &[f64], mode: &[i32], pred: impl Fn(i32) -> bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < mode.len() {
        if pred(mode[k]) {
            let k0 = k;
            while k + 1 < mode.len() && pred(mode[k + 1]) {
                k += 1;
            }
            out.push((t[k0], t[k]));
        }
        k += 1;
    }
    out
}

/// Entries into a mode (a sample in it whose predecessor is not).
fn entries(mode: &[i32], code: i32) -> usize {
    (0..mode.len()).filter(|&k| mode[k] == code && (k == 0 || mode[k - 1] != code)).count()
}

/// Times where the car comes to rest (`onset`) or leaves it (`!onset`).
fn rest_changes(t: &[f64], v: &[f64], v_rest: f64, onset: bool) -> Vec<f64> {
    (1..v.len())
        .filter(|&k| {
            let (was, is) = (v[k - 1].abs() <= v_rest, v[k].abs() <= v_rest);
            if onset {
                is && !was
            } else {
                was && !is
            }
        })
        .map(|k| t[k])
        .collect()
}

fn any_in(times: &[f64], lo: f64, hi: f64) -> bool {
    times.iter().any(|&x| x >= lo - 1e-9 && x <= hi + 1e-9)
}

fn overlaps(spans: &[(f64, f64)], lo: f64, hi: f64) -> bool {
    spans.iter().any(|&(a, b)| lo <= b + CONTEXT_AFTER_S + 1e-9 && hi >= a - CONTEXT_BEFORE_S - 1e-9)
}

/// Sample index ranges [k0, k1] of the episodes.
fn episode_ranges(t: &[f64], j: &[f64], thr: f64, gap: f64) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut k = 0;
    while k < j.len() {
        if j[k].abs() > thr {
            let k0 = k;
            while k + 1 < j.len() && j[k + 1].abs() > thr {
                k += 1;
            }
            match runs.last_mut() {
                Some(last) if t[k0] - t[last.1] <= gap + 1e-9 => last.1 = k,
                _ => runs.push((k0, k)),
            }
        }
        k += 1;
    }
    runs
}

/// The cause of the episode [t0, t1], the first class of [`CLASSES`] that applies.
struct Causes {
    abort: Vec<(f64, f64)>,
    lost: Vec<(f64, f64)>,
    e2h: Vec<(f64, f64)>,
    h2e: Vec<(f64, f64)>,
    shift: Vec<(f64, f64)>,
    stops: Vec<f64>,
    launches: Vec<f64>,
    at_rest: Vec<bool>,
}

impl Causes {
    fn new(s: &DriveSignals, v_rest: f64) -> Causes {
        let spans = |p: fn(i32) -> bool| mode_spans(s.t, s.mode, p);
        Causes {
            abort: spans(|m| m == Mode::Abort),
            lost: spans(|m| m == Mode::MeasurementLost),
            e2h: spans(Mode::is_e2h_code),
            h2e: spans(|m| m == Mode::HybridToElectric),
            shift: spans(|m| m == Mode::Upshift || m == Mode::Downshift),
            stops: rest_changes(s.t, s.v, v_rest, true),
            launches: rest_changes(s.t, s.v, v_rest, false),
            at_rest: s.v.iter().map(|v| v.abs() <= v_rest).collect(),
        }
    }

    fn classify(&self, s: &DriveSignals, (k0, k1): (usize, usize), tip_delta: f64) -> &'static str {
        let (t0, t1) = (s.t[k0], s.t[k1]);
        for (class, spans) in [
            ("abort", &self.abort),
            ("lost", &self.lost),
            ("e2h", &self.e2h),
            ("h2e", &self.h2e),
            ("shift", &self.shift),
        ] {
            if overlaps(spans, t0, t1) {
                return class;
            }
        }
        if any_in(&self.stops, t0 - CONTEXT_BEFORE_S, t1 + CONTEXT_BEFORE_S) {
            return "stop";
        }
        // the first sample of the context before the episode (t is increasing)
        let kc = s.t[..=k1].partition_point(|&x| x < t0 - CONTEXT_BEFORE_S - 1e-9);
        let rests_before = self.at_rest[kc..=k1].iter().any(|&r| r);
        if rests_before && any_in(&self.launches, t0 - CONTEXT_AFTER_S, t1 + CONTEXT_AFTER_S) {
            return "launch";
        }
        if (k0..=k1).all(|k| self.at_rest[k]) {
            return "stop";
        }
        let (lo, hi) =
            s.t_dem[kc..=k1].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        if hi - lo > tip_delta {
            return "tip";
        }
        "cruise"
    }
}

/// Check the signals: same length, finite, at least three samples.
fn check(s: &DriveSignals) -> Result<(), String> {
    let n = s.t.len();
    if n < 3 {
        return Err(format!("whole-drive evaluation: the record has {n} sample(s); it needs at least three"));
    }
    for (name, col) in [("v_veh", s.v), ("T_dem", s.t_dem), ("T_brake_req", s.t_brake_req)] {
        if col.len() != n {
            return Err(format!("whole-drive evaluation: column {name} has {} samples, time has {n}", col.len()));
        }
        if let Some(k) = col.iter().position(|x| !x.is_finite()) {
            return Err(format!("whole-drive evaluation: column {name} is not finite at t = {} s: {}", s.t[k], col[k]));
        }
    }
    if s.mode.len() != n || s.j.len() != n {
        return Err(format!("whole-drive evaluation: column mode or the jerk has another length than time ({n})"));
    }
    Ok(())
}

fn class_stats(eps: &[&Episode]) -> ClassStats {
    let worst: Vec<f64> = eps.iter().map(|e| e.max_abs_jerk).collect();
    let kw = (0..worst.len()).fold(None, |b: Option<usize>, i| match b {
        Some(k) if worst[k] >= worst[i] => Some(k),
        _ => Some(i),
    });
    ClassStats {
        count: eps.len(),
        worst: kw.map(|k| worst[k]),
        worst_at_s: kw.map(|k| eps[k].t_max_abs_jerk),
        median: (!worst.is_empty()).then(|| numeric::median(&worst)),
        p95: (!worst.is_empty()).then(|| numeric::percentile(&worst, 95.0)),
        seconds_above: eps.iter().map(|e| e.seconds_above).sum(),
    }
}

/// Brake command reversals at rest and the time at rest [s].
fn brake_chatter(s: &DriveSignals, h: f64, v_rest: f64) -> (usize, f64) {
    let mut reversals = 0;
    let mut rest_samples = 0usize;
    let mut last_dir = 0.0f64;
    let mut last_level = s.t_brake_req[0];
    for k in 0..s.t.len() {
        if s.v[k].abs() > v_rest {
            last_dir = 0.0;
            last_level = s.t_brake_req[k];
            continue;
        }
        rest_samples += 1;
        let d = s.t_brake_req[k] - last_level;
        if d.abs() >= BRAKE_DEADBAND_NM {
            let dir = d.signum();
            if last_dir != 0.0 && dir != last_dir {
                reversals += 1;
            }
            last_dir = dir;
            last_level = s.t_brake_req[k];
        }
    }
    (reversals, rest_samples as f64 * h)
}

/// Threshold as written in a key ("2.5", "5.39", "10").
fn key(x: f64) -> String {
    format!("{x}")
}

/// The whole-drive figures of a record sampled every `h` seconds.
pub fn evaluate_drive(s: &DriveSignals, h: f64, o: &DriveOptions) -> Result<Drive, String> {
    o.check()?;
    check(s)?;
    let v_rest = o.v_rest_kmh / 3.6;
    let causes = Causes::new(s, v_rest);
    let episodes: Vec<Episode> = episode_ranges(s.t, s.j, o.comfort_mps3, o.merge_gap_s)
        .into_iter()
        .map(|(k0, k1)| {
            let kw = (k0..=k1).fold(k0, |b, k| if s.j[k].abs() > s.j[b].abs() { k } else { b });
            let above = (k0..=k1).filter(|&k| s.j[k].abs() > o.comfort_mps3).count();
            Episode {
                t_start: s.t[k0],
                t_end: s.t[k1],
                max_abs_jerk: s.j[kw].abs(),
                t_max_abs_jerk: s.t[kw],
                v_kmh: s.v[kw] * 3.6,
                seconds_above: above as f64 * h,
                class: causes.classify(s, (k0, k1), o.tip_delta_nm).to_string(),
            }
        })
        .collect();
    let classes = CLASSES
        .iter()
        .map(|&c| (c.to_string(), class_stats(&episodes.iter().filter(|e| e.class == c).collect::<Vec<_>>())))
        .collect();
    let finite = (0..s.t.len()).filter(|&k| s.j[k].is_finite());
    let kj = finite.clone().fold(None, |b: Option<usize>, k| match b {
        Some(b) if s.j[b].abs() >= s.j[k].abs() => Some(b),
        _ => Some(k),
    });
    let seconds_above = SECONDS_ABOVE_MPS3
        .iter()
        .map(|&thr| (key(thr), finite.clone().filter(|&k| s.j[k].abs() > thr).count() as f64 * h))
        .collect();
    let t_worst = kj.map_or(f64::NAN, |k| s.t[k]);
    let class_max_abs_jerk =
        episodes.iter().find(|e| e.t_max_abs_jerk == t_worst).map_or("-", |e| e.class.as_str()).to_string();
    let kv = (0..s.v.len()).fold(0, |b, k| if s.v[k] < s.v[b] { k } else { b });
    let rolls_back = s.v[kv] < 0.0;
    let (reversals, rest_s) = brake_chatter(s, h, v_rest);
    Ok(Drive {
        options: *o,
        max_abs_jerk: kj.map_or(f64::NAN, |k| s.j[k].abs()),
        t_max_abs_jerk: t_worst,
        class_max_abs_jerk,
        seconds_above,
        rollback_kmh: if rolls_back { s.v[kv] * 3.6 } else { 0.0 },
        t_rollback_s: rolls_back.then(|| s.t[kv]),
        rest_s,
        brake_chatter_per_s: if rest_s > 0.0 { reversals as f64 / rest_s } else { 0.0 },
        brake_reversals_at_rest: reversals,
        entries_abort: entries(s.mode, Mode::Abort.code()),
        entries_lost: entries(s.mode, Mode::MeasurementLost.code()),
        classes,
        episodes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::jerk;

    const H: f64 = 0.01;

    /// A raised-cosine jerk pulse of peak `peak` [m/s^3] over `n` samples from sample `k0`.
    fn pulse(j: &mut [f64], k0: usize, n: usize, peak: f64) {
        for i in 0..n {
            j[k0 + i] += peak * 0.5 * (1.0 - (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos());
        }
    }

    /// The speed whose second difference is exactly `j` (at rest before the first sample).
    fn integrate(j: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; j.len()];
        for k in 1..j.len() - 1 {
            let prev = if k >= 2 { v[k - 1] } else { 0.0 };
            v[k + 1] = 2.0 * v[k] - prev + H * H * j[k];
        }
        v
    }

    /// 40 s: 2 s at rest (brake chattering for 1 s), a launch (jerk pulse of
    /// 4 m/s^3 over 1 s), acceleration faded out below the threshold, a
    /// measurement loss without jerk (mode 12 for 0.5 s), an E-to-H switch
    /// (modes 2..6 from 15 s, 7 from 16 s) with a pulse pair of +-6 m/s^3,
    /// a deceleration faded in below the threshold and a stop (pulse of
    /// 3 m/s^3 over 1 s ending at rest), then rest; a doublet below the
    /// threshold at 20 s sets the cruise speed so that the stop ends at
    /// v = 0 with a = 0.
    fn record() -> (Vec<f64>, Vec<f64>, Vec<i32>, Vec<f64>) {
        let n = 4001;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * H).collect();
        let base = |amp: f64| {
            let mut j = vec![0.0; n];
            pulse(&mut j, 200, 100, 4.0); // launch: a -> 2 m/s^2
            pulse(&mut j, 400, 400, -1.0); // a -> 0 (below the threshold)
            pulse(&mut j, 1520, 40, 6.0); // switch: a -> 1.2 m/s^2 ...
            pulse(&mut j, 1560, 40, -6.0); // ... and back to 0
            pulse(&mut j, 2000, 200, amp); // cruise speed set by a doublet
            pulse(&mut j, 2200, 200, -amp);
            pulse(&mut j, 2500, 400, -0.75); // a -> -1.5 m/s^2 (below the threshold)
            pulse(&mut j, 3400, 100, 3.0); // stop: a -> 0
            integrate(&j)
        };
        // the final speed is affine in the doublet's amplitude: choose it so that it is 0
        let (v0, v1) = (base(0.0)[n - 1], base(1.0)[n - 1]);
        let v: Vec<f64> = base(-v0 / (v1 - v0)).into_iter().map(|x| x.max(0.0)).collect();
        let mode: Vec<i32> = t
            .iter()
            .map(|&x| match x {
                x if (12.0..12.5).contains(&x) => 12,
                x if (15.0..15.2).contains(&x) => 2,
                x if (15.2..15.6).contains(&x) => 3,
                x if (15.6..15.8).contains(&x) => 4,
                x if (15.8..15.9).contains(&x) => 5,
                x if (15.9..16.0).contains(&x) => 6,
                x if x >= 16.0 => 7,
                _ => 1,
            })
            .collect();
        let brake: Vec<f64> = (0..n).map(|k| if k < 100 && (k / 5) % 2 == 1 { 300.0 } else { 0.0 }).collect();
        (t, v, mode, brake)
    }

    #[test]
    fn a_launch_a_switch_and_a_stop_of_known_jerk() {
        let (t, v, mode, brake) = record();
        let j = jerk(&v, H);
        let t_dem = vec![0.0; t.len()];
        let s = DriveSignals { t: &t, v: &v, j: &j, mode: &mode, t_dem: &t_dem, t_brake_req: &brake };
        let d = evaluate_drive(&s, H, &DriveOptions::default()).unwrap();
        let classes: Vec<&str> = d.episodes.iter().map(|e| e.class.as_str()).collect();
        assert_eq!(classes, ["launch", "e2h", "stop"], "{:#?}", d.episodes);
        // the filter passes these slow pulses within 2 %
        for (e, want, t_peak) in [(&d.episodes[0], 4.0, 2.5), (&d.episodes[1], 6.0, 15.6), (&d.episodes[2], 3.0, 34.5)]
        {
            assert!((e.max_abs_jerk - want).abs() < 0.02 * want, "{e:?}");
            assert!((e.t_max_abs_jerk - t_peak).abs() < 0.25, "{e:?}");
        }
        // the e2h pair is one episode: its two parts are closer than merge_gap_s
        assert!(d.episodes[1].t_start < 15.4 && d.episodes[1].t_end > 15.8);
        assert_eq!(d.classes["e2h"].count, 1);
        assert_eq!(d.classes["cruise"].count, 0);
        assert_eq!(d.classes["stop"].worst, Some(d.episodes[2].max_abs_jerk));
        assert!((d.max_abs_jerk - d.episodes[1].max_abs_jerk).abs() < 1e-12);
        // above 2.5: the three episodes; above 5.39: part of the switch only; never above 10
        let above: f64 = d.episodes.iter().map(|e| e.seconds_above).sum();
        assert!((d.seconds_above["2.5"] - above).abs() < 1e-9);
        assert!(d.seconds_above["5.39"] > 0.0 && d.seconds_above["5.39"] < d.classes["e2h"].seconds_above);
        assert_eq!(d.seconds_above["10"], 0.0);
        // 20 brake changes in the first second at rest (up at 0.05 s, the last down at 1.0 s): 19 reversals
        assert_eq!(d.brake_reversals_at_rest, 19);
        assert!(d.rest_s > 2.0 && d.rest_s < 2.0 + 6.5, "{}", d.rest_s);
        assert_eq!(d.rollback_kmh, 0.0);
        assert_eq!((d.entries_lost, d.entries_abort), (1, 0));
        assert_eq!(d.classes["lost"].count, 0);
    }

    #[test]
    fn roll_back_tip_and_percentiles() {
        let (t, mut v, mode, brake) = record();
        let n = v.len();
        v[n - 50] = -0.05; // 0.18 km/h backwards
        let j = jerk(&v, H);
        let t_dem: Vec<f64> = t.iter().map(|&x| if x > 1.0 { 500.0 } else { 0.0 }).collect();
        let s = DriveSignals { t: &t, v: &v, j: &j, mode: &mode, t_dem: &t_dem, t_brake_req: &brake };
        let d = evaluate_drive(&s, H, &DriveOptions::default()).unwrap();
        assert!((d.rollback_kmh + 0.18).abs() < 1e-12 && d.t_rollback_s == Some(t[n - 50]));
        assert!((numeric::percentile(&[1.0, 2.0, 3.0, 4.0], 95.0) - 3.85).abs() < 1e-12);
        assert_eq!(numeric::percentile(&[5.0], 95.0), 5.0);
        // the demand step of 500 N.m at 1 s is within 0.5 s of no episode: the launch stays a launch
        assert_eq!(d.episodes[0].class, "launch");
    }

    #[test]
    fn bad_signals_are_refused_naming_them() {
        let (t, mut v, mode, brake) = record();
        let t_dem = vec![0.0; t.len()];
        v[7] = f64::NAN;
        let j = jerk(&v, H);
        let s = DriveSignals { t: &t, v: &v, j: &j, mode: &mode, t_dem: &t_dem, t_brake_req: &brake };
        let e = evaluate_drive(&s, H, &DriveOptions::default()).unwrap_err();
        assert!(e.contains("column v_veh is not finite at t = 0.07 s"), "{e}");
        let o = DriveOptions { comfort_mps3: -1.0, ..DriveOptions::default() };
        let e = evaluate_drive(&s, H, &o).unwrap_err();
        assert!(e.contains("comfort_mps3 = -1"), "{e}");
    }
}
