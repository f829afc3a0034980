//! Speed traces: the WLTC class 3b file of the project and user traces, read
//! and checked like `dht_harness.cycle` does (header with `time_s` and
//! `speed_kmh`, blank and `#` lines skipped, finite non-negative speeds,
//! strictly increasing times, at least two samples, a drivable trace: no
//! speed above [`MAX_SPEED_KMH`], no acceleration or deceleration between
//! two samples above [`MAX_ACCEL_MS2`]; the WLTC checksum: 1801 samples at
//! 1 Hz from 0, sum of speeds 83758.6 km/h).

use crate::numeric;
use std::path::{Path, PathBuf};

pub const WLTC_SAMPLES: usize = 1801;
pub const WLTC_SPEED_SUM_KMH: f64 = 83758.6;
pub const WLTC_FILENAME: &str = "wltc_class3b.csv";
/// km/h -> m/s, as a factor (the harness multiplies by 1/3.6).
pub const KMH: f64 = 1.0 / 3.6;
/// Highest speed of a drivable trace [km/h] (the harness's `MAX_SPEED_KMH`).
pub const MAX_SPEED_KMH: f64 = 250.0;
/// Largest acceleration or deceleration between two samples of a drivable
/// trace [m/s^2] (about 1 g, more than any tyre transmits; the harness's
/// `MAX_ACCEL_MS2`).
pub const MAX_ACCEL_MS2: f64 = 10.0;

/// A speed trace: sample times [s] and speeds [km/h].
#[derive(Debug, Clone)]
pub struct Cycle {
    pub name: String,
    pub time_s: Vec<f64>,
    pub speed_kmh: Vec<f64>,
    /// Absolute path of the file.
    pub source: String,
    /// Speeds in m/s (`speed_kmh * KMH`).
    pub speed_ms: Vec<f64>,
}

impl Cycle {
    fn new(name: String, time_s: Vec<f64>, speed_kmh: Vec<f64>, source: String) -> Cycle {
        let speed_ms = speed_kmh.iter().map(|v| v * KMH).collect();
        Cycle { name, time_s, speed_kmh, source, speed_ms }
    }

    /// Target speed [m/s] at `t`: linear interpolation, held outside.
    #[inline]
    pub fn v_target(&self, t: f64) -> f64 {
        numeric::interp(t, &self.time_s, &self.speed_ms)
    }

    pub fn t_end(&self) -> f64 {
        *self.time_s.last().expect("at least two samples")
    }

    /// Sum of the speeds in km/h (numpy.sum).
    pub fn speed_sum_kmh(&self) -> f64 {
        numeric::sum(&self.speed_kmh)
    }
}

fn parse_num(text: &str, line: usize, col: &str, path: &str) -> Result<f64, String> {
    let v: f64 = text.trim().parse().map_err(|_| format!("{path}, line {line}: column '{col}' is not a number: {:?}", text.trim()))?;
    if v.is_nan() {
        return Err(format!("{path}, line {line}: column '{col}' is NaN"));
    }
    if v.is_infinite() {
        return Err(format!("{path}, line {line}: column '{col}' is infinite"));
    }
    Ok(v)
}

/// Refuse a negative speed [km/h] or one above [`MAX_SPEED_KMH`].
fn check_speed(v: f64, line: usize, path: &str) -> Result<(), String> {
    if v < 0.0 {
        return Err(format!("{path}, line {line}: negative speed {v} km/h"));
    }
    if v > MAX_SPEED_KMH {
        return Err(format!("{path}, line {line}: speed {v} km/h is above {MAX_SPEED_KMH} km/h (not a drivable trace)"));
    }
    Ok(())
}

/// Refuse a sample (time [s], speed [km/h], line) whose time does not
/// increase after the previous one, or whose change of speed from it is
/// above [`MAX_ACCEL_MS2`].
fn check_step((t, v, line): (f64, f64, usize), (t0, v0, line0): (f64, f64, usize), path: &str) -> Result<(), String> {
    if t <= t0 {
        return Err(format!("{path}, line {line}: time {t} s does not increase (previous sample {t0} s on line {line0})"));
    }
    let a = (v - v0) / 3.6 / (t - t0);
    if a.abs() > MAX_ACCEL_MS2 {
        let what = if a > 0.0 { "acceleration" } else { "deceleration" };
        return Err(format!(
            "{path}, line {line}: {what} of {} m/s^2 from line {line0} ({v0} km/h at {t0} s to {v} km/h at {t} s) is above {MAX_ACCEL_MS2} m/s^2 (not a drivable trace)",
            three_digits(a.abs())
        ));
    }
    Ok(())
}

/// `x` >= 1 with three significant digits (as the harness's `{:.3g}`).
fn three_digits(x: f64) -> String {
    let decimals = (2 - x.log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// Read and check a trace CSV (columns `time_s`, `speed_kmh`).
pub fn read_trace_csv(path: &Path, name: Option<&str>) -> Result<Cycle, String> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{p}: cannot read: {e}"))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut header: Option<(usize, usize, usize)> = None;
    let (mut times, mut speeds, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let row: Vec<&str> = raw.split(',').collect();
        if row.iter().all(|c| c.trim().is_empty()) || raw.trim_start().starts_with('#') {
            continue;
        }
        let Some((it, iv, ncols)) = header else {
            let cols: Vec<&str> = row.iter().map(|c| c.trim()).collect();
            let find = |n: &str| cols.iter().position(|c| *c == n);
            match (find("time_s"), find("speed_kmh")) {
                (Some(a), Some(b)) => header = Some((a, b, cols.len())),
                _ => return Err(format!("{p}, line {line_no}: header {:?} lacks column time_s or speed_kmh (expected time_s,speed_kmh)", cols.join(","))),
            }
            continue;
        };
        if row.len() <= it.max(iv) {
            return Err(format!("{p}, line {line_no}: expected {ncols} fields, found {}", row.len()));
        }
        let t = parse_num(row[it], line_no, "time_s", &p)?;
        let v = parse_num(row[iv], line_no, "speed_kmh", &p)?;
        check_speed(v, line_no, &p)?;
        if let (Some(&t0), Some(&v0), Some(&line0)) = (times.last(), speeds.last(), lines.last()) {
            check_step((t, v, line_no), (t0, v0, line0), &p)?;
        }
        times.push(t);
        speeds.push(v);
        lines.push(line_no);
    }
    if header.is_none() {
        return Err(format!("{p}: empty file (expected a header time_s,speed_kmh and samples)"));
    }
    if times.len() < 2 {
        return Err(format!("{p}: {} sample(s); a trace needs at least two", times.len()));
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("cycle");
    let source = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()).display().to_string();
    Ok(Cycle::new(name.unwrap_or(stem).to_string(), times, speeds, source))
}

/// Check the WLTC class 3b checksum facts.
pub fn check_wltc(c: &Cycle) -> Result<(), String> {
    let n = c.time_s.len();
    if n != WLTC_SAMPLES {
        return Err(format!("{}: WLTC class 3b has {WLTC_SAMPLES} samples, found {n}", c.source));
    }
    if c.time_s[0] != 0.0 {
        return Err(format!("{}: WLTC class 3b starts at t = 0", c.source));
    }
    if let Some(k) = c.time_s.windows(2).position(|w| ((w[1] - w[0]) - 1.0).abs() > 1e-9) {
        return Err(format!("{}: WLTC class 3b is sampled at 1 Hz from t = 0; sample {} is at {} s", c.source, k + 1, c.time_s[k + 1]));
    }
    let s = c.speed_sum_kmh();
    if (s - WLTC_SPEED_SUM_KMH).abs() > 0.05 {
        return Err(format!("{}: checksum mismatch: sum of speeds {s:.1} km/h, expected {WLTC_SPEED_SUM_KMH} km/h", c.source));
    }
    Ok(())
}

/// The project's copy of the trace: `data/wltc_class3b.csv` of this
/// checkout (found from the crate's manifest directory, then from the
/// current directory upwards).
pub fn locate_wltc_csv() -> Result<PathBuf, String> {
    let here = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("data").join(WLTC_FILENAME);
    if here.is_file() {
        return Ok(here);
    }
    let cwd = std::env::current_dir().map_err(|e| e.to_string())?;
    for d in cwd.ancestors() {
        let c = d.join("data").join(WLTC_FILENAME);
        if c.is_file() {
            return Ok(c);
        }
    }
    Err(format!("cannot find data/{WLTC_FILENAME} (give the trace with --cycle)"))
}

/// Load the WLTC class 3b trace (the project's copy when `path` is None)
/// and check its checksum.
pub fn load_wltc(path: Option<&Path>) -> Result<Cycle, String> {
    let p = match path {
        Some(p) => p.to_path_buf(),
        None => locate_wltc_csv()?,
    };
    let c = read_trace_csv(&p, Some("WLTC class 3b"))?;
    check_wltc(&c)?;
    Ok(c)
}

/// The WLTC class 3b trace when `path` is None, else a user trace (checked
/// for form only).
pub fn load_cycle(path: Option<&Path>) -> Result<Cycle, String> {
    match path {
        None => load_wltc(None),
        Some(p) => read_trace_csv(p, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `text` written to a fresh file and read.
    fn read(tag: &str, text: &str) -> Result<Cycle, String> {
        let path = std::env::temp_dir().join(format!("dht-eval-cycle-{}-{tag}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap();
        let r = read_trace_csv(&path, None);
        let _ = std::fs::remove_file(&path);
        r
    }

    /// Each malformed or undrivable trace is refused naming the line and
    /// the reason (the cases and messages of the harness's test_cycle).
    #[test]
    fn bad_traces_are_refused_with_the_line() {
        for (tag, text, want) in [
            ("negative", "time_s,speed_kmh\n0,0\n1,-4\n", "line 3: negative speed -4 km/h"),
            ("fast", "time_s,speed_kmh\n0,0\n1,500\n", "line 3: speed 500 km/h is above 250 km/h (not a drivable trace)"),
            ("fast2", "time_s,speed_kmh\n0,0\n10,100\n20,251\n", "line 4: speed 251 km/h is above 250 km/h"),
            ("accel", "time_s,speed_kmh\n0,0\n1,40\n", "line 3: acceleration of 11.1 m/s^2 from line 2 (0 km/h at 0 s to 40 km/h at 1 s) is above 10 m/s^2"),
            ("decel", "time_s,speed_kmh\n0,100\n1,40\n", "line 3: deceleration of 16.7 m/s^2"),
            ("fine_step", "# c\ntime_s,speed_kmh\n0,0\n0.01,0.37\n", "line 4: acceleration of 10.3 m/s^2"),
            ("time", "time_s,speed_kmh\n0,0\n1,1\n1,2\n", "line 4: time 1 s does not increase (previous sample 1 s on line 3)"),
            ("nan", "time_s,speed_kmh\n0,0\n1,nan\n", "line 3: column 'speed_kmh' is NaN"),
            ("header", "t,v\n0,0\n", "line 1: header \"t,v\" lacks column time_s or speed_kmh"),
            ("one", "time_s,speed_kmh\n0,0\n", "1 sample(s); a trace needs at least two"),
        ] {
            let e = read(tag, text).expect_err(tag);
            assert!(e.contains(want), "{tag}: {e}");
        }
    }

    /// Exactly 10 m/s^2 and exactly 250 km/h are drivable.
    #[test]
    fn the_limits_themselves_are_drivable() {
        let c = read("limits", "time_s,speed_kmh\n0,0\n1,36\n100,250\n").unwrap();
        assert_eq!(c.speed_kmh, [0.0, 36.0, 250.0]);
        assert_eq!(three_digits(11.111), "11.1");
        assert_eq!(three_digits(105.6), "106");
    }
}
