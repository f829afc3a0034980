//! DhtDriveCycle: a speed trace played as the controllers' target speed
//! `v_target` [m/s], so that a system of FMUs (dist/DhtSystem.ssp) drives
//! itself without a master-side input.
//!
//! The trace is read at fmi2ExitInitializationMode by the eval crate's cycle
//! reader (the one reader of the project: CSV form, drivability, and the
//! WLTC class 3b checksum for the shipped trace) from the file the String
//! parameter `cycle_file` names:
//!
//! - `""` (the default): `resources/cycle.csv` when the archive holds one
//!   (a trace baked in by `dht-harness ssp --cycle CSV`), otherwise
//!   `resources/wltc_class3b.csv`, which must pass the WLTC class 3b
//!   checksum;
//! - a relative path: a file under the FMU's `resources/` folder;
//! - an absolute path: that file.
//!
//! The output at the FMU's time t is what the project's masters feed the
//! controllers at the communication point t: the trace's linear
//! interpolation in m/s, held before the first and after the last sample
//! (`eval::cycle::Cycle::v_target`), evaluated at t rounded to the
//! microsecond grid. The masters evaluate it at the nominal time
//! `round(k h, 9 decimals)` while the FMUs advance their time as
//! `t_(k-1) + h` (which drifts by up to 1.5e-9 s from `k h` over the WLTC
//! at 10 ms); for a step that is a whole number of microseconds both
//! roundings give the same double, so the output equals the masters'
//! input bit for bit. `v_target_accel` [m/s2] is the slope of the trace
//! segment that holds t (0 outside the trace): the feedforward a
//! controller could use (the project's controllers do not read it).
//!
//! ```
//! use fmi_layer::FmuModel;
//! let mut c = fmu_cycle::DhtDriveCycle::default();
//! c.set_trace(vec![0.0, 10.0], vec![0.0, 36.0]).unwrap();
//! c.initialize(0.0, &mut fmi_layer::NoLog).unwrap();
//! c.do_step(0.0, 5.0, &mut fmi_layer::NoLog).unwrap();
//! assert_eq!(c.v_target(), 5.0);
//! ```
#![forbid(unsafe_code)]

use eval::cycle::{self, Cycle, WLTC_FILENAME};
use eval::numeric;
use fmi_layer::{as_local, real_output, string_param, DefaultExperiment, EventLog, FmuModel, Variable};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// File name of a trace baked into the FMU's resources by
/// `dht-harness ssp --cycle`; played instead of the WLTC when present and
/// `cycle_file` is empty.
pub const BAKED_FILENAME: &str = "cycle.csv";

/// The drive-cycle source model.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DhtDriveCycle {
    /// Parameter `cycle_file`: the trace to play ("" = the archive's own).
    pub cycle_file: String,
    /// Sample times of the loaded trace [s].
    time_s: Vec<f64>,
    /// Speeds of the loaded trace [m/s].
    speed_ms: Vec<f64>,
    /// Output: target speed at the FMU's time [m/s].
    v_target: f64,
    /// Output: slope of the trace at the FMU's time [m/s2].
    v_target_accel: f64,
    /// Local: time of the trace's last sample [s].
    t_end: f64,
}

/// `t` [s] rounded to the microsecond grid (the time the trace is read at).
#[inline]
pub fn trace_time(t: f64) -> f64 {
    (t * 1e6).round_ties_even() / 1e6
}

impl DhtDriveCycle {
    /// Target speed [m/s] at the model's time.
    pub fn v_target(&self) -> f64 {
        self.v_target
    }

    /// Slope of the trace [m/s2] at the model's time.
    pub fn v_target_accel(&self) -> f64 {
        self.v_target_accel
    }

    /// Use the samples (times [s], speeds [km/h]) instead of a file (direct
    /// Rust use); the trace must pass the reader's checks of a trace's form
    /// only insofar as it has two samples and increasing times.
    pub fn set_trace(&mut self, time_s: Vec<f64>, speed_kmh: Vec<f64>) -> Result<(), String> {
        if time_s.len() != speed_kmh.len()
            || time_s.len() < 2
            || time_s.windows(2).any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err("a trace needs at least two samples with increasing times".into());
        }
        let c = Cycle::new(String::new(), time_s, speed_kmh, String::new(), Vec::new(), String::new());
        self.use_cycle(&c);
        Ok(())
    }

    fn use_cycle(&mut self, c: &Cycle) {
        self.time_s = c.time_s.clone();
        self.speed_ms = c.speed_ms.clone();
        self.t_end = c.t_end();
    }

    /// The file to read and whether it is the shipped WLTC (checked by its
    /// checksum), for the parameter's value and the resources folder.
    fn trace_path(&self, resources: Option<&Path>) -> Result<(PathBuf, bool), String> {
        let name = self.cycle_file.as_str();
        let p = Path::new(name);
        if !name.is_empty() && p.is_absolute() {
            return Ok((p.to_path_buf(), false));
        }
        let Some(dir) = resources else {
            return Err(format!(
                "no resources folder (fmuResourceLocation was not given or is not a file: URI), so the trace {} cannot \
                    be found; \
                 give an absolute path in cycle_file",
                if name.is_empty() { format!("resources/{WLTC_FILENAME}") } else { format!("resources/{name}") }
            ));
        };
        if !name.is_empty() {
            return Ok((dir.join(p), false));
        }
        let baked = dir.join(BAKED_FILENAME);
        if baked.is_file() {
            return Ok((baked, false));
        }
        Ok((dir.join(WLTC_FILENAME), true))
    }

    /// Outputs at time `t` [s].
    fn update(&mut self, t: f64) {
        let x = trace_time(t);
        self.v_target = numeric::interp(x, &self.time_s, &self.speed_ms);
        let j = self.time_s.partition_point(|&s| s <= x);
        self.v_target_accel = if j == 0 || j >= self.time_s.len() {
            0.0
        } else {
            (self.speed_ms[j] - self.speed_ms[j - 1]) / (self.time_s[j] - self.time_s[j - 1])
        };
    }
}

static VARIABLES: &[Variable<DhtDriveCycle>] = &[
    real_output(
        "v_target",
        1,
        "m/s",
        "target speed of the trace at the FMU's time (linear interpolation, held outside \
        the trace)",
        |m| m.v_target,
    ),
    real_output(
        "v_target_accel",
        2,
        "m/s2",
        "slope of the trace at the FMU's time (0 outside the \
        trace)",
        |m| m.v_target_accel,
    ),
    string_param(
        "cycle_file",
        10,
        "speed trace (CSV with columns time_s [s] and speed_kmh [km/h]): empty for the archive's own \
            (resources/cycle.csv if present, \
         else resources/wltc_class3b.csv, checked against the WLTC class 3b checksum), a path relative to resources/, \
             or an absolute path",
        |m| m.cycle_file.as_str(),
        |m, v| m.cycle_file = v.to_string(),
    ),
    as_local(real_output(
        "cycle_t_end",
        20,
        "s",
        "time of the trace's last sample (the output is held after \
        it)",
        |m| m.t_end,
    )),
];

const HTML: &str = "<h2>Model</h2>\n<p>Plays a speed trace as the target speed <code>v_target</code> [m/s] of the DHT \
    controllers. \
The trace is a CSV file with the columns <code>time_s</code> [s] and <code>speed_kmh</code> [km/h], read at \
fmi2ExitInitializationMode by the project's cycle reader (eval) with its checks (form, speeds within 0..250 km/h, \
    increasing \
times, accelerations below 10 m/s<sup>2</sup>, at least two samples); the shipped WLTC class 3b must also pass its \
    checksum. \
<code>cycle_file</code> empty plays <code>resources/cycle.csv</code> when the archive holds one, else \
<code>resources/wltc_class3b.csv</code>; a relative path names a file under <code>resources/</code>, an absolute path \
    any file. \
A trace that is missing or refused makes fmi2ExitInitializationMode return fmi2Error with the reader's message.</p>\n\
<p>v_target(t) is the linear interpolation of the trace in m/s at t rounded to the microsecond grid, held before the \
    first and \
after the last sample: exactly the value the project's masters (dht-harness, dht-master) feed the controllers at the \
communication point t. <code>v_target_accel</code> is the slope of the segment holding t (0 outside the trace).</p>\n";

impl FmuModel for DhtDriveCycle {
    const MODEL_NAME: &'static str = "DhtDriveCycle";
    const MODEL_IDENTIFIER: &'static str = "DhtDriveCycle";
    const GUID: &'static str = "{8c2e5d17-4b9a-4f06-a3d1-6e0b7c92f845}";
    const DESCRIPTION: &'static str =
        "Drive cycle: a speed trace (WLTC class 3b by default) played as the target speed v_target";

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment { start_time: 0.0, stop_time: 1800.0, step_size: 0.01 }
    }

    fn documentation_html() -> &'static str {
        HTML
    }

    fn load_resources(&mut self, resources: Option<&Path>, log: &mut dyn EventLog) -> Result<(), String> {
        let (path, wltc) = self.trace_path(resources)?;
        let c = if wltc { cycle::load_wltc_file(&path)? } else { cycle::load_cycle_file(&path)? };
        log.event(format_args!(
            "trace {} ({}): {} samples, {} s to {} s",
            c.name,
            c.source,
            c.time_s.len(),
            c.time_s[0],
            c.t_end()
        ));
        self.use_cycle(&c);
        Ok(())
    }

    fn initialize(&mut self, start_time: f64, _log: &mut dyn EventLog) -> Result<(), String> {
        if self.time_s.len() < 2 {
            return Err("no trace loaded".into());
        }
        self.update(start_time);
        Ok(())
    }

    /// The cycle file is fixed: nothing can be retuned.
    fn do_step(&mut self, t: f64, h: f64, _log: &mut dyn EventLog) -> Result<(), String> {
        self.update(t + h);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_layer::NoLog;

    fn wltc_dir() -> PathBuf {
        cycle::locate_wltc_csv().unwrap().parent().unwrap().to_path_buf()
    }

    /// The shipped trace: the masters' input at the nominal times
    /// round(k h, 9) bit for bit, with the time advanced as t += h.
    #[test]
    fn plays_the_wltc_as_the_masters_feed_it() {
        let mut m = DhtDriveCycle::default();
        m.load_resources(Some(&wltc_dir()), &mut NoLog).unwrap();
        let c = cycle::load_wltc(None).unwrap();
        for h in [0.01, 0.001, 0.005, 0.02] {
            m.initialize(0.0, &mut NoLog).unwrap();
            let n = (1800.0 / h) as usize;
            let mut t = 0.0;
            for k in 0..n {
                let nominal = ((k as f64 * h) * 1e9).round_ties_even() / 1e9;
                assert_eq!(m.v_target().to_bits(), c.v_target(nominal).to_bits(), "h = {h}, k = {k}");
                m.do_step(t, h, &mut NoLog).unwrap();
                t += h;
            }
        }
        assert_eq!(m.t_end, 1800.0);
    }

    #[test]
    fn slope_and_hold() {
        let mut m = DhtDriveCycle::default();
        m.set_trace(vec![1.0, 3.0, 4.0], vec![0.0, 36.0, 0.0]).unwrap();
        m.initialize(0.0, &mut NoLog).unwrap();
        assert_eq!((m.v_target(), m.v_target_accel()), (0.0, 0.0));
        m.do_step(0.0, 2.0, &mut NoLog).unwrap();
        assert_eq!((m.v_target(), m.v_target_accel()), (5.0, 5.0));
        m.do_step(2.0, 1.5, &mut NoLog).unwrap();
        assert_eq!((m.v_target(), m.v_target_accel()), (5.0, -10.0));
        m.do_step(3.5, 10.0, &mut NoLog).unwrap();
        assert_eq!((m.v_target(), m.v_target_accel()), (0.0, 0.0));
        assert!(m.set_trace(vec![0.0], vec![0.0]).is_err());
    }

    /// Missing resources, missing and undrivable files are refused with
    /// the reader's message.
    #[test]
    fn bad_traces_are_refused() {
        let mut m = DhtDriveCycle::default();
        let e = m.load_resources(None, &mut NoLog).unwrap_err();
        assert!(e.contains("no resources folder"), "{e}");
        let e = m.load_resources(Some(Path::new("/nonexistent-dir")), &mut NoLog).unwrap_err();
        assert!(e.contains("/nonexistent-dir/wltc_class3b.csv") && e.contains("not found"), "{e}");
        let dir = std::env::temp_dir().join(format!("dht-cycle-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("fast.csv"), "time_s,speed_kmh\n0,0\n1,500\n").unwrap();
        m.cycle_file = "fast.csv".into();
        let e = m.load_resources(Some(&dir), &mut NoLog).unwrap_err();
        assert!(e.contains("above 250 km/h"), "{e}");
        // a WLTC copy that fails its checksum
        std::fs::write(dir.join(WLTC_FILENAME), "time_s,speed_kmh\n0,0\n1,5\n").unwrap();
        m.cycle_file.clear();
        let e = m.load_resources(Some(&dir), &mut NoLog).unwrap_err();
        assert!(e.contains("1801 samples"), "{e}");
        // a baked trace is played instead
        std::fs::write(dir.join(BAKED_FILENAME), "time_s,speed_kmh\n0,0\n10,36\n").unwrap();
        m.load_resources(Some(&dir), &mut NoLog).unwrap();
        assert_eq!(m.t_end, 10.0);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(DhtDriveCycle::default().initialize(0.0, &mut NoLog).is_err());
    }
}
