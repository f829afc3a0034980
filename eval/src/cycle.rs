//! Speed traces: the WLTC class 3b file of the project and user traces, the
//! one reader of the project (`dht-master` and, through the `dht_eval`
//! extension, `dht_harness.cycle`).
//!
//! A trace is a CSV file (read as Python's `csv` module reads it: commas,
//! fields quoted with `"`, `""` inside quotes, any of `\n`, `\r\n`, `\r`
//! ending a row) with a header holding the columns `time_s` and
//! `speed_kmh` (other columns ignored), one sample a row; rows that are
//! blank or whose first field starts with `#` are skipped. A malformed file
//! is refused with a message that names the problem and the row (row 1 is
//! the first): missing file, a folder, not UTF-8, no header, a header
//! lacking a column, too few fields, a value that is not a finite number,
//! a negative speed or one above [`MAX_SPEED_KMH`], a time that does not
//! increase, a change of speed between two samples above
//! [`MAX_ACCEL_MS2`], fewer than two samples.
//!
//! WLTC class 3b is recognised by its samples (their SHA-256, not the file
//! name): such a trace gets the cycle's name and phases. [`check_wltc`]
//! holds the checksum facts: 1801 samples at 1 Hz from 0, sum of speeds
//! 83758.6 km/h. The target speed between samples is the linear
//! interpolation of the trace in m/s, held outside ([`Cycle::v_target`]).

use crate::pyfmt::{float_repr, general, lstrip, parse_float, str_repr, strip};
use crate::{numeric, sha256};
use serde::Serialize;
use std::path::{Component, Path, PathBuf};

pub const WLTC_SAMPLES: usize = 1801;
pub const WLTC_SPEED_SUM_KMH: f64 = 83758.6;
pub const WLTC_DT_S: f64 = 1.0;
pub const WLTC_FILENAME: &str = "wltc_class3b.csv";
pub const WLTC_NAME: &str = "WLTC class 3b";
/// SHA-256 of the samples ([`Cycle::values_sha256`]) of data/wltc_class3b.csv.
pub const WLTC_VALUES_SHA256: &str = "17e58f0639f3ae03d597a25317cce21bfbbd70dc82450c29f961db716970d118";
/// Phases of WLTC class 3b as inclusive sample-index (= second) ranges.
pub const WLTC_PHASES: [(&str, (usize, usize)); 4] =
    [("low", (0, 589)), ("medium", (590, 1022)), ("high", (1023, 1477)), ("extra-high", (1478, 1800))];
/// km/h -> m/s, as a factor (speeds are multiplied by 1/3.6).
pub const KMH: f64 = 1.0 / 3.6;
/// Highest speed of a drivable trace [km/h] (the interface's, which the
/// controllers' `v_target` input declares).
pub const MAX_SPEED_KMH: f64 = fmi_layer::interface::V_TARGET_MAX_KMH;
/// Largest acceleration or deceleration between two samples of a drivable
/// trace [m/s^2] (about 1 g, more than any tyre transmits).
pub const MAX_ACCEL_MS2: f64 = 10.0;
/// Longest field Python's csv module reads (`csv.field_size_limit()`).
const FIELD_LIMIT: usize = 131072;

/// A speed trace: sample times [s] and speeds [km/h].
#[derive(Debug, Clone)]
pub struct Cycle {
    pub name: String,
    pub time_s: Vec<f64>,
    pub speed_kmh: Vec<f64>,
    /// Absolute path of the file ("" when not read from a file).
    pub source: String,
    /// Speeds in m/s (`speed_kmh * KMH`).
    pub speed_ms: Vec<f64>,
    /// Named phases as inclusive sample-index ranges (WLTC class 3b's; none
    /// for other traces).
    pub phases: Vec<(String, (usize, usize))>,
    /// SHA-256 of the file's bytes ("" when not read from a file).
    pub file_sha256: String,
}

/// What a result's provenance records of the cycle (`Cycle.record()`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleRecord {
    pub name: String,
    pub source: String,
    pub file_sha256: Option<String>,
    pub values_sha256: String,
    pub is_wltc_class3b: bool,
    pub samples: usize,
    pub t_start_s: f64,
    pub t_end_s: f64,
}

impl Cycle {
    /// A trace of at least one sample, its speeds in m/s derived.
    pub fn new(
        name: String,
        time_s: Vec<f64>,
        speed_kmh: Vec<f64>,
        source: String,
        phases: Vec<(String, (usize, usize))>,
        file_sha256: String,
    ) -> Cycle {
        let speed_ms = speed_kmh.iter().map(|v| v * KMH).collect();
        Cycle { name, time_s, speed_kmh, source, speed_ms, phases, file_sha256 }
    }

    /// Target speed [m/s] at `t`: linear interpolation, held outside.
    #[inline]
    pub fn v_target(&self, t: f64) -> f64 {
        numeric::interp(t, &self.time_s, &self.speed_ms)
    }

    pub fn t_end(&self) -> f64 {
        *self.time_s.last().expect("at least two samples")
    }

    pub fn duration(&self) -> f64 {
        self.t_end() - self.time_s[0]
    }

    /// Sum of the speeds in km/h (numpy.sum).
    pub fn speed_sum_kmh(&self) -> f64 {
        numeric::sum(&self.speed_kmh)
    }

    /// Distance [km]: the trapezoidal integral of the speed.
    pub fn distance_km(&self) -> f64 {
        let (t, v) = (&self.time_s, &self.speed_ms);
        let terms: Vec<f64> = (1..t.len()).map(|k| 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1])).collect();
        numeric::sum(&terms) / 1000.0
    }

    /// SHA-256 of the samples: the times, then the speeds [km/h], as
    /// little-endian float64 (64 hex digits).
    pub fn values_sha256(&self) -> String {
        let mut bytes = Vec::with_capacity(16 * self.time_s.len());
        for x in self.time_s.iter().chain(&self.speed_kmh) {
            bytes.extend_from_slice(&x.to_le_bytes());
        }
        sha256::sha256_hex(&bytes)
    }

    /// The samples are those of WLTC class 3b (by checksum, not by name).
    pub fn is_wltc_class3b(&self) -> bool {
        self.time_s.len() == WLTC_SAMPLES && self.values_sha256() == WLTC_VALUES_SHA256
    }

    /// The cycle as WLTC class 3b: its name and phases.
    fn into_wltc(self) -> Cycle {
        let phases = WLTC_PHASES.iter().map(|(n, r)| (n.to_string(), *r)).collect();
        Cycle { name: WLTC_NAME.to_string(), phases, ..self }
    }

    /// Phase boundaries in seconds (time of the first and of the last sample).
    pub fn phase_times(&self) -> Vec<(String, (f64, f64))> {
        self.phases.iter().map(|(n, (a, b))| (n.clone(), (self.time_s[*a], self.time_s[*b]))).collect()
    }

    /// Name of the phase holding time `t` (the interval between two phases
    /// belongs to the later one); None outside the trace or without phases.
    pub fn phase_of(&self, t: f64) -> Option<&str> {
        // written as the negation of "inside": NaN is in no phase
        if self.phases.is_empty() || !(t >= self.time_s[0] && t <= self.t_end()) {
            return None;
        }
        self.phases.iter().find(|(_, (_, b))| t <= self.time_s[*b]).map(|(n, _)| n.as_str())
    }

    /// What a result's provenance records of the cycle.
    pub fn record(&self) -> CycleRecord {
        let values_sha256 = self.values_sha256();
        CycleRecord {
            name: self.name.clone(),
            source: self.source.clone(),
            file_sha256: (!self.file_sha256.is_empty()).then(|| self.file_sha256.clone()),
            is_wltc_class3b: self.time_s.len() == WLTC_SAMPLES && values_sha256 == WLTC_VALUES_SHA256,
            values_sha256,
            samples: self.time_s.len(),
            t_start_s: self.time_s[0],
            t_end_s: self.t_end(),
        }
    }
}

/// The rows of a CSV text as Python's `csv.reader` (excel dialect, not
/// strict) gives them: fields split at commas, `"` quoting with `""` for a
/// quote, a quote inside an unquoted field kept, the characters after a
/// closing quote appended, `\n`, `\r\n` and `\r` ending a row outside
/// quotes and kept inside them; a blank line is a row without fields.
fn csv_rows(text: &str) -> Result<Vec<Vec<String>>, String> {
    #[derive(PartialEq)]
    enum S {
        StartRecord,
        StartField,
        InField,
        InQuoted,
        QuoteInQuoted,
        EatCrnl,
    }
    // the file's lines as Python's universal newlines split them, ends kept
    let mut lines = Vec::new();
    let (b, mut start) = (text.as_bytes(), 0);
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'\n' || b[i] == b'\r' {
            let end = if b[i] == b'\r' && b.get(i + 1) == Some(&b'\n') { i + 2 } else { i + 1 };
            lines.push(&text[start..end]);
            start = end;
            i = end;
        } else {
            i += 1;
        }
    }
    if start < b.len() {
        lines.push(&text[start..]);
    }
    let mut rows = Vec::new();
    let mut lines = lines.into_iter();
    loop {
        let (mut fields, mut field, mut state) = (Vec::new(), String::new(), S::StartRecord);
        // characters in `field` (Python's limit counts characters)
        let mut field_len = 0usize;
        let mut any = false;
        loop {
            let Some(line) = lines.next() else {
                // end of input inside a row: Python's non-strict reader returns what it has
                if any && (!field.is_empty() || state == S::InQuoted) {
                    fields.push(std::mem::take(&mut field));
                    rows.push(fields);
                }
                return Ok(rows);
            };
            any = true;
            // None: the end of the line
            for c in line.chars().map(Some).chain([None]) {
                let eol = matches!(c, None | Some('\n') | Some('\r'));
                let before = field.len();
                if state == S::StartRecord {
                    if c.is_none() {
                        break;
                    }
                    if eol {
                        state = S::EatCrnl;
                        continue;
                    }
                    state = S::StartField;
                }
                match state {
                    S::StartField | S::InField if eol => {
                        fields.push(std::mem::take(&mut field));
                        state = if c.is_none() { S::StartRecord } else { S::EatCrnl };
                    }
                    S::StartField if c == Some('"') => state = S::InQuoted,
                    S::StartField | S::InField if c == Some(',') => {
                        fields.push(std::mem::take(&mut field));
                        state = S::StartField;
                    }
                    S::StartField | S::InField => {
                        field.push(c.expect("not the end of the line"));
                        state = S::InField;
                    }
                    S::InQuoted => match c {
                        None => {}
                        Some('"') => state = S::QuoteInQuoted,
                        Some(ch) => field.push(ch),
                    },
                    S::QuoteInQuoted => match c {
                        Some('"') => {
                            field.push('"');
                            state = S::InQuoted;
                        }
                        Some(',') => {
                            fields.push(std::mem::take(&mut field));
                            state = S::StartField;
                        }
                        _ if eol => {
                            fields.push(std::mem::take(&mut field));
                            state = if c.is_none() { S::StartRecord } else { S::EatCrnl };
                        }
                        Some(ch) => {
                            field.push(ch);
                            state = S::InField;
                        }
                        None => unreachable!("the end of the line is an end of line"),
                    },
                    S::EatCrnl => match c {
                        None => state = S::StartRecord,
                        Some('\n') | Some('\r') => {}
                        Some(_) => return Err(
                            "new-line character seen in unquoted field - do you need to open the file with newline=''?"
                                .into(),
                        ),
                    },
                    S::StartRecord => unreachable!("left above"),
                }
                // a step adds at most one character
                field_len = if field.is_empty() { 0 } else { field_len + usize::from(field.len() > before) };
                if field_len > FIELD_LIMIT {
                    return Err(format!("field larger than field limit ({FIELD_LIMIT})"));
                }
            }
            if state == S::StartRecord {
                break;
            }
        }
        rows.push(fields);
    }
}

/// Python's `os.path.abspath`: joined to the current directory, `.` and
/// `..` resolved by name (no symbolic link followed).
fn abspath(path: &Path) -> PathBuf {
    let joined = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map(|d| d.join(path)).unwrap_or_else(|_| path.to_path_buf())
    };
    let mut out = PathBuf::new();
    for c in joined.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// An I/O error's text without Rust's " (os error N)" (Python's `strerror`).
fn strerror(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.rfind(" (os error ") {
        Some(k) => s[..k].to_string(),
        None => s,
    }
}

fn parse_num(text: &str, line: usize, col: &str, path: &str) -> Result<f64, String> {
    let v = parse_float(text)
        .ok_or_else(|| format!("{path}, line {line}: column '{col}' is not a number: {}", str_repr(strip(text))))?;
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
        return Err(format!("{path}, line {line}: negative speed {} km/h", float_repr(v)));
    }
    if v > MAX_SPEED_KMH {
        return Err(format!(
            "{path}, line {line}: speed {} km/h is above {} km/h (not a drivable trace)",
            float_repr(v),
            general(MAX_SPEED_KMH, 6)
        ));
    }
    Ok(())
}

/// Refuse a sample (time [s], speed [km/h], line) whose time does not
/// increase after the previous one, or whose change of speed from it is
/// above [`MAX_ACCEL_MS2`].
fn check_step((t, v, line): (f64, f64, usize), (t0, v0, line0): (f64, f64, usize), path: &str) -> Result<(), String> {
    let r = float_repr;
    if t <= t0 {
        return Err(format!(
            "{path}, line {line}: time {} s does not increase (previous sample {} s on line {line0})",
            r(t),
            r(t0)
        ));
    }
    let a = (v - v0) / 3.6 / (t - t0);
    if a.abs() > MAX_ACCEL_MS2 {
        let what = if a > 0.0 { "acceleration" } else { "deceleration" };
        return Err(format!(
            "{path}, line {line}: {what} of {} m/s^2 from line {line0} ({} km/h at {} s to {} km/h at {} s) is above \
                {} m/s^2 (not a drivable trace)",
            general(a.abs(), 3),
            r(v0),
            r(t0),
            r(v),
            r(t),
            general(MAX_ACCEL_MS2, 6)
        ));
    }
    Ok(())
}

/// A row without content, or whose first field starts with `#`.
fn is_blank_or_comment(row: &[String]) -> bool {
    row.is_empty() || row.iter().all(|c| strip(c).is_empty()) || lstrip(&row[0]).starts_with('#')
}

/// The positions of `time_s` and `speed_kmh` in a header row, and its
/// number of columns; an error naming the missing columns.
fn header_columns(row: &[String], line: usize, path: &str) -> Result<(usize, usize, usize), String> {
    let header: Vec<&str> = row.iter().map(|c| strip(c)).collect();
    let find = |n: &str| header.iter().position(|c| *c == n);
    let missing: Vec<&str> = ["time_s", "speed_kmh"].into_iter().filter(|c| find(c).is_none()).collect();
    match (find("time_s"), find("speed_kmh")) {
        (Some(it), Some(iv)) => Ok((it, iv, header.len())),
        _ => Err(format!(
            "{path}, line {line}: header {} lacks column(s) {} (expected time_s,speed_kmh)",
            str_repr(&header.join(",")),
            missing.join(", ")
        )),
    }
}

/// Read and check a trace CSV (columns `time_s`, `speed_kmh`); its name is
/// `name`, else the file's stem.
pub fn read_trace_csv(path: &Path, name: Option<&str>) -> Result<Cycle, String> {
    let p = path.display().to_string();
    if !path.exists() {
        return Err(format!("{p}: file not found"));
    }
    if path.is_dir() {
        return Err(format!("{p}: is a directory, not a CSV file"));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("{p}: cannot open: {}", strerror(&e)))?;
    let text = std::str::from_utf8(&bytes).map_err(|_| format!("{p}: not a text (UTF-8) file"))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let rows = csv_rows(text).map_err(|e| format!("{p}: CSV syntax error: {e}"))?;
    let mut header: Option<(usize, usize, usize)> = None;
    let mut samples: Vec<(f64, f64, usize)> = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let line = i + 1;
        if is_blank_or_comment(row) {
            continue;
        }
        let Some((it, iv, ncols)) = header else {
            header = Some(header_columns(row, line, &p)?);
            continue;
        };
        if row.len() <= it.max(iv) {
            return Err(format!("{p}, line {line}: expected {ncols} fields, found {}", row.len()));
        }
        let t = parse_num(&row[it], line, "time_s", &p)?;
        let v = parse_num(&row[iv], line, "speed_kmh", &p)?;
        check_speed(v, line, &p)?;
        if let Some(&prev) = samples.last() {
            check_step((t, v, line), prev, &p)?;
        }
        samples.push((t, v, line));
    }
    if header.is_none() {
        return Err(format!("{p}: empty file (expected a header time_s,speed_kmh and samples)"));
    }
    if samples.len() < 2 {
        return Err(format!("{p}: {} sample(s); a trace needs at least two", samples.len()));
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("cycle");
    let name = name.filter(|n| !n.is_empty()).unwrap_or(stem).to_string();
    let source = abspath(path).display().to_string();
    let (times, speeds) = samples.iter().map(|(t, v, _)| (*t, *v)).unzip();
    Ok(Cycle::new(name, times, speeds, source, Vec::new(), sha256::sha256_hex(&bytes)))
}

/// Check a trace against the WLTC class 3b checksum facts: 1801 samples,
/// 1 Hz from 0, sum of speeds 83758.6 km/h.
pub fn check_wltc(c: &Cycle) -> Result<(), String> {
    let where_ = if c.source.is_empty() { &c.name } else { &c.source };
    let n = c.time_s.len();
    if n != WLTC_SAMPLES {
        return Err(format!("{where_}: WLTC class 3b has {WLTC_SAMPLES} samples, found {n}"));
    }
    let off = |w: &[f64]| ((w[1] - w[0]) - WLTC_DT_S).abs() > 1e-9;
    if c.time_s.windows(2).any(off) || c.time_s[0] != 0.0 {
        // the first step off 1 s (the first step when the steps are fine but the start is not 0)
        let k = c.time_s.windows(2).position(off).unwrap_or(0);
        return Err(format!(
            "{where_}: WLTC class 3b is sampled at 1 Hz from t = 0; sample {} is at {} s",
            k + 1,
            float_repr(c.time_s[k + 1])
        ));
    }
    let s = c.speed_sum_kmh();
    if (s - WLTC_SPEED_SUM_KMH).abs() > 0.05 {
        return Err(format!(
            "{where_}: checksum mismatch: sum of speeds {s:.1} km/h, expected {} km/h",
            float_repr(WLTC_SPEED_SUM_KMH)
        ));
    }
    Ok(())
}

/// The project's copy of the trace: `data/wltc_class3b.csv` of this
/// checkout (found from the crate's manifest directory, then from the
/// current directory upwards). The Python harness finds its own copy (the
/// one installed with the package) and passes its path.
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

/// Load the WLTC class 3b trace (the project's copy when `path` is None),
/// check its checksum and give it the cycle's name and phases.
pub fn load_wltc(path: Option<&Path>) -> Result<Cycle, String> {
    match path {
        Some(p) => load_wltc_file(p),
        None => load_wltc_file(&locate_wltc_csv()?),
    }
}

/// [`load_wltc`] of the file `path` (the Python harness passes the copy
/// installed with it; nothing of the build checkout is consulted).
pub fn load_wltc_file(path: &Path) -> Result<Cycle, String> {
    let c = read_trace_csv(path, Some(WLTC_NAME))?;
    check_wltc(&c)?;
    Ok(c.into_wltc())
}

/// The WLTC class 3b trace when `path` is None, else a user trace (checked
/// for form and drivability); a user file whose samples are WLTC class
/// 3b's is that cycle (its name and phases), whatever the file is called.
pub fn load_cycle(path: Option<&Path>) -> Result<Cycle, String> {
    match path {
        None => load_wltc(None),
        Some(p) => load_cycle_file(p),
    }
}

/// [`load_cycle`] of the file `path`: a user trace, WLTC class 3b when its
/// samples are.
pub fn load_cycle_file(path: &Path) -> Result<Cycle, String> {
    let c = read_trace_csv(path, None)?;
    Ok(if c.is_wltc_class3b() { c.into_wltc() } else { c })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `text` written to a fresh file and read.
    fn read(tag: &str, text: &[u8]) -> Result<Cycle, String> {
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
            ("empty", "", "empty file (expected a header time_s,speed_kmh and samples)"),
            ("blank", "\n\n", "empty file"),
            ("zero", "time_s,speed_kmh\n", "0 sample(s); a trace needs at least two"),
            ("negative", "time_s,speed_kmh\n0,0\n1,-4\n", "line 3: negative speed -4.0 km/h"),
            (
                "fast",
                "time_s,speed_kmh\n0,0\n1,500\n",
                "line 3: speed 500.0 km/h is above 250 km/h (not a drivable \
                trace)",
            ),
            ("fast2", "time_s,speed_kmh\n0,0\n10,100\n20,251\n", "line 4: speed 251.0 km/h is above 250 km/h"),
            (
                "accel",
                "time_s,speed_kmh\n0,0\n1,40\n",
                "line 3: acceleration of 11.1 m/s^2 from line 2 (0.0 km/h at 0.0 s to 40.0 km/h at 1.0 s) is above 10 \
                    m/s^2",
            ),
            ("decel", "time_s,speed_kmh\n0,100\n1,40\n", "line 3: deceleration of 16.7 m/s^2"),
            ("fine_step", "# c\ntime_s,speed_kmh\n0,0\n0.01,0.37\n", "line 4: acceleration of 10.3 m/s^2"),
            (
                "time",
                "time_s,speed_kmh\n0,0\n1,1\n1,2\n",
                "line 4: time 1.0 s does not increase (previous sample 1.0 s \
                on line 3)",
            ),
            ("nan", "time_s,speed_kmh\n0,0\n1,nan\n", "line 3: column 'speed_kmh' is NaN"),
            ("inf", "time_s,speed_kmh\n0,0\n1,inf\n", "line 3: column 'speed_kmh' is infinite"),
            ("abc", "time_s,speed_kmh\n0,0\n1, abc \n", "line 3: column 'speed_kmh' is not a number: 'abc'"),
            ("fields", "time_s,speed_kmh\n0,0\n1\n", "line 3: expected 2 fields, found 1"),
            (
                "header",
                "t,v\n0,0\n",
                "line 1: header 't,v' lacks column(s) time_s, speed_kmh (expected \
                time_s,speed_kmh)",
            ),
            ("header2", "time_s,velocity\n0,0\n", "lacks column(s) speed_kmh (expected"),
            ("one", "time_s,speed_kmh\n0,0\n", "1 sample(s); a trace needs at least two"),
        ] {
            let e = read(tag, text.as_bytes()).expect_err(tag);
            assert!(e.contains(want), "{tag}: {e}");
        }
        assert!(read("binary", b"\xff\xfe\x00\x81\x00garbage").unwrap_err().ends_with(": not a text (UTF-8) file"));
        let dir = std::env::temp_dir();
        assert!(read_trace_csv(&dir, None).unwrap_err().ends_with(": is a directory, not a CSV file"));
        assert!(read_trace_csv(&dir.join("dht-eval-no-such-file.csv"), None)
            .unwrap_err()
            .ends_with(": file not found"));
    }

    /// Exactly 10 m/s^2 and exactly 250 km/h are drivable.
    #[test]
    fn the_limits_themselves_are_drivable() {
        let c = read("limits", b"time_s,speed_kmh\n0,0\n1,36\n100,250\n").unwrap();
        assert_eq!(c.speed_kmh, [0.0, 36.0, 250.0]);
    }

    /// Quoted fields, other columns, comments, a byte-order mark, `\r\n` and
    /// lone `\r` row ends are read as Python's csv module reads them.
    #[test]
    fn csv_as_python_reads_it() {
        let c = read(
            "quoted",
            "\u{feff}# mine\r\n\"speed_kmh\",time_s,\"note, with \
                comma\"\r\n\"0\",0,\"a\"\"b\"\r\n\r\n10.5,2,\"two\nlines\"\r20,4.5,x\n"
                .as_bytes(),
        )
        .unwrap();
        assert_eq!(c.time_s, [0.0, 2.0, 4.5]);
        assert_eq!(c.speed_kmh, [0.0, 10.5, 20.0]);
        assert!(c.phases.is_empty() && !c.is_wltc_class3b());
        let rows = csv_rows("a,\"b\"c,d\n\n,\n\"open").unwrap();
        assert_eq!(rows, vec![vec!["a", "bc", "d"], vec![], vec!["", ""], vec!["open"]]);
        let rows = csv_rows(" \"x\",y\n\"a\"  ,b\r\n").unwrap();
        assert_eq!(rows, vec![vec![" \"x\"", "y"], vec!["a  ", "b"]]);
        // the row number counts rows, as Python's enumerate(csv.reader(...)) does
        let e = read("rows", b"time_s,speed_kmh,c\n0,0,\"x\ny\"\n1,-1,z\n").unwrap_err();
        assert!(e.contains("line 3: negative speed"), "{e}");
    }

    #[test]
    fn wltc_recognised_by_its_samples_with_phases() {
        let c = load_wltc(None).unwrap();
        assert_eq!(c.name, WLTC_NAME);
        assert!(c.is_wltc_class3b());
        assert_eq!(c.values_sha256(), WLTC_VALUES_SHA256);
        assert_eq!(c.phase_of(606.85), Some("medium"));
        assert_eq!(c.phase_of(1800.0), Some("extra-high"));
        assert_eq!(c.phase_of(1800.5), None);
        assert!((c.distance_km() - 23.266).abs() < 1e-3);
        let r = c.record();
        assert!(r.is_wltc_class3b && r.samples == 1801 && r.file_sha256.as_deref().is_some_and(|h| h.len() == 64));
        // the same samples, columns swapped, another name: WLTC class 3b
        let text = std::fs::read_to_string(locate_wltc_csv().unwrap()).unwrap();
        let swapped: String =
            text.lines().skip(1).map(|l| l.split(',').rev().collect::<Vec<_>>().join(",") + "\n").collect();
        let path = std::env::temp_dir().join(format!("dht-eval-cycle-{}-swapped.csv", std::process::id()));
        std::fs::write(&path, format!("# my copy\nspeed_kmh,time_s\n{swapped}")).unwrap();
        let u = load_cycle(Some(&path));
        let _ = std::fs::remove_file(&path);
        let u = u.unwrap();
        assert!(u.is_wltc_class3b() && u.name == WLTC_NAME && u.phases.len() == 4);
    }

    #[test]
    fn wltc_checks() {
        let mut c = load_wltc(None).unwrap();
        c.speed_kmh[607] = 25.0;
        assert!(check_wltc(&c).unwrap_err().contains("checksum mismatch: sum of speeds"));
        let mut d = load_wltc(None).unwrap();
        d.time_s[5] = 5.5;
        assert!(check_wltc(&d).unwrap_err().ends_with("sampled at 1 Hz from t = 0; sample 5 is at 5.5 s"));
        let short = Cycle::new("s".into(), vec![0.0, 1.0], vec![0.0, 1.0], String::new(), Vec::new(), String::new());
        assert_eq!(check_wltc(&short).unwrap_err(), "s: WLTC class 3b has 1801 samples, found 2");
    }
}
