//! Co-simulation of DhtPlant.fmu and a controller FMU through the FMI 2.0
//! C ABI (the importer `host`), mirroring `dht_harness.master`:
//!
//! - connections by name (docs/interface.md): every controller input whose
//!   name equals a plant output is fed from it, every plant input whose name
//!   equals a controller output is fed from it; the master supplies only
//!   `v_target`;
//! - step order at t_k: read plant outputs -> set controller inputs (and
//!   v_target(t_k)) -> controller doStep(t_k, h) -> read controller outputs
//!   -> set plant inputs -> plant doStep(t_k, h);
//! - value references batched: one fmi2Get/fmi2Set call per FMU, per type
//!   and per step, into buffers allocated once (the stepping loop does not
//!   allocate);
//! - communication points accumulated as t_k = t_(k-1) + h, as the FMUs
//!   advance their own time; the recorded time axis and v_target use the
//!   nominal times round(k h, 9 decimals);
//! - row k of the record holds the plant outputs at t_k, v_target(t_k) and
//!   the controller outputs computed from them (all outputs of both FMUs).

use crate::cycle::Cycle;
use host::{BaseType, FmiError, FmiVersion, Fmu, Instance, ScalarVariable};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

pub const STEP_S: f64 = 0.01;
pub const V_TARGET: &str = "v_target";

/// Candidate names of the plant's road-load parameters (first match wins),
/// the table of the Python harness.
pub const ROAD_LOAD_NAMES: [(&str, &[&str]); 6] = [
    ("m", &["m", "m_veh", "m_vehicle", "mass", "vehicle_mass"]),
    ("Cd", &["Cd", "C_d", "cd", "c_d", "c_w", "Cd_air"]),
    ("A", &["A", "A_f", "A_front", "A_frontal", "A_veh", "area_front"]),
    ("f", &["f", "f_roll", "f_r", "fr", "f_rr", "c_roll", "mu_roll"]),
    ("rho", &["rho", "rho_air", "air_density"]),
    ("g", &["g", "g_grav", "gravity"]),
];

pub use eval::metrics::{RoadLoad, DEFAULT_ROAD_LOAD};

/// A start value given on the command line (`NAME=VALUE`) or by a
/// parameter file ([`crate::ssv`]); in JSON the bare value.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum ParamValue {
    Bool(bool),
    Int(i64),
    Real(f64),
}

impl ParamValue {
    /// `true`/`false`, an integer, or a float (the harness's `parse_params`).
    pub fn parse(v: &str) -> Result<ParamValue, String> {
        let v = v.trim();
        if v.eq_ignore_ascii_case("true") || v.eq_ignore_ascii_case("false") {
            return Ok(ParamValue::Bool(v.eq_ignore_ascii_case("true")));
        }
        let digits = v.trim_start_matches(['+', '-']);
        if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
            if let Ok(i) = v.parse::<i64>() {
                return Ok(ParamValue::Int(i));
            }
        }
        v.parse::<f64>().map(ParamValue::Real).map_err(|_| format!("{v:?} is not a number or true/false"))
    }

    fn as_f64(&self) -> f64 {
        match *self {
            ParamValue::Bool(b) => f64::from(u8::from(b)),
            ParamValue::Int(i) => i as f64,
            ParamValue::Real(x) => x,
        }
    }

    /// The value for a Real variable: a number (`true`/`false` is refused).
    fn as_real(&self) -> Result<f64, String> {
        match self {
            ParamValue::Bool(b) => Err(format!("{b} is not a number (the variable is a Real)")),
            other => Ok(other.as_f64()),
        }
    }

    /// The value for an Integer variable: a whole number that fits 32 bits
    /// (1.5 is refused, not truncated; 2.0 is 2).
    fn as_integer(&self) -> Result<i32, String> {
        if let ParamValue::Bool(b) = self {
            return Err(format!("{b} is not an integer (the variable is an Integer)"));
        }
        let x = self.as_f64();
        if x.fract() != 0.0 || !x.is_finite() {
            return Err(format!("{x} is not an integer (the variable is an Integer)"));
        }
        if !(i32::MIN as f64..=i32::MAX as f64).contains(&x) {
            return Err(format!("{x} does not fit a 32-bit Integer"));
        }
        Ok(x as i32)
    }

    /// The value for a Boolean variable: `true`/`false`, 1 or 0.
    fn as_boolean(&self) -> Result<bool, String> {
        match *self {
            ParamValue::Bool(b) => Ok(b),
            ParamValue::Int(0) => Ok(false),
            ParamValue::Int(1) => Ok(true),
            ParamValue::Int(i) => Err(format!("{i} is not a Boolean (true, false, 1 or 0)")),
            ParamValue::Real(x) => Err(format!("{x} is not a Boolean (true, false, 1 or 0)")),
        }
    }
}

/// Options of a run.
#[derive(Debug, Clone)]
pub struct Options {
    pub h: f64,
    pub plant_params: Vec<(String, ParamValue)>,
    pub controller_params: Vec<(String, ParamValue)>,
    /// Instantiate with loggingOn.
    pub debug_logging: bool,
    /// Time every controller doStep (nanoseconds into `SimResult::ctrl_step_ns`).
    pub time_controller_steps: bool,
    /// Exchange values Jacobi-style, as the harness's `jacobi=True` (and
    /// `fmpy.ssp.simulate_ssp`): both FMUs step from the values of the last
    /// communication point, so the plant receives the controller outputs one
    /// step later; v_target is sampled at t_k in both orders (a source known
    /// at every instant, what DhtDriveCycle.fmu outputs at t_k;
    /// docs/design.md section 2).
    pub jacobi: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            h: STEP_S,
            plant_params: Vec::new(),
            controller_params: Vec::new(),
            debug_logging: false,
            time_controller_steps: false,
            jacobi: false,
        }
    }
}

/// One connection of the by-name rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub name: String,
    pub typ: BaseType,
    /// "plant", "controller" or "master".
    pub source: &'static str,
    pub target: &'static str,
}

/// The recording: one row per communication step.
#[derive(Debug, Clone, Default)]
pub struct Record {
    pub time: Vec<f64>,
    pub v_target: Vec<f64>,
    /// Names of the Real columns after `time` and `v_target`: plant outputs
    /// then controller outputs (a name already taken gets the prefix
    /// `controller.`).
    pub real_names: Vec<String>,
    /// Names of the Integer/Boolean columns: plant Integer, plant Boolean,
    /// controller Integer, controller Boolean outputs.
    pub int_names: Vec<String>,
    /// Row-major, `real_names.len()` values per row.
    pub reals: Vec<f64>,
    /// Row-major, `int_names.len()` values per row.
    pub ints: Vec<i32>,
}

impl Record {
    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The Real column `name` (also `time` and `v_target`).
    pub fn real(&self, name: &str) -> Option<Vec<f64>> {
        match name {
            "time" => return Some(self.time.clone()),
            V_TARGET => return Some(self.v_target.clone()),
            _ => {}
        }
        let j = self.real_names.iter().position(|n| n == name)?;
        let m = self.real_names.len();
        Some(self.reals.iter().skip(j).step_by(m).copied().collect())
    }

    /// The Integer/Boolean column `name`.
    pub fn int(&self, name: &str) -> Option<Vec<i32>> {
        let j = self.int_names.iter().position(|n| n == name)?;
        let m = self.int_names.len();
        Some(self.ints.iter().skip(j).step_by(m).copied().collect())
    }

    /// The value of the Integer column `name` in row `k`.
    pub fn int_at(&self, name: &str, k: usize) -> Option<i32> {
        let j = self.int_names.iter().position(|n| n == name)?;
        self.ints.get(k * self.int_names.len() + j).copied()
    }

    /// Whether row `k` lies in the window `t0 .. t1` of [`Record::crop`].
    #[inline]
    pub fn in_window(&self, k: usize, t0: f64, t1: f64) -> bool {
        self.time[k] >= t0 - 1e-9 && self.time[k] <= t1 + 1e-9
    }

    /// The first and the last row in the window `t0 .. t1` (None when no row is).
    pub fn window_rows(&self, t0: f64, t1: f64) -> Option<(usize, usize)> {
        let first = (0..self.len()).find(|&k| self.in_window(k, t0, t1))?;
        let last = (0..self.len()).rev().find(|&k| self.in_window(k, t0, t1))?;
        Some((first, last))
    }

    /// Rows with `t0 - 1e-9 <= time <= t1 + 1e-9`.
    pub fn crop(&self, t0: f64, t1: f64) -> Record {
        let sel: Vec<usize> = (0..self.len()).filter(|&k| self.in_window(k, t0, t1)).collect();
        let (mr, mi) = (self.real_names.len(), self.int_names.len());
        Record {
            time: sel.iter().map(|&k| self.time[k]).collect(),
            v_target: sel.iter().map(|&k| self.v_target[k]).collect(),
            real_names: self.real_names.clone(),
            int_names: self.int_names.clone(),
            reals: sel.iter().flat_map(|&k| self.reals[k * mr..(k + 1) * mr].iter().copied()).collect(),
            ints: sel.iter().flat_map(|&k| self.ints[k * mi..(k + 1) * mi].iter().copied()).collect(),
        }
    }
}

/// What connecting a plant and a controller found: the connections by
/// name, the warnings about unconnected variables, and the road load the
/// metrics use with where each of its values came from.
#[derive(Debug, Clone)]
pub struct Wiring {
    pub connections: Vec<Connection>,
    pub warnings: Vec<String>,
    pub road_load: RoadLoad,
    /// (key, where the value came from), in the order m, Cd, A, f, rho, g.
    pub road_load_source: Vec<(String, String)>,
}

/// The outcome of [`simulate`].
#[derive(Debug, Clone)]
pub struct SimResult {
    pub record: Record,
    pub h: f64,
    pub plant_path: String,
    pub controller_path: String,
    pub controller_name: String,
    pub wiring: Wiring,
    /// Wall time of the stepping loop [s].
    pub elapsed_s: f64,
    /// Wall time to load, instantiate and initialize [s].
    pub setup_s: f64,
    /// Controller doStep durations [ns] when `Options::time_controller_steps`.
    pub ctrl_step_ns: Vec<u32>,
}

use host::connect::exchange_type as base_type;

fn names(fmu: &Fmu, causality: &str) -> Vec<String> {
    fmu.variables().iter().filter(|v| v.causality == causality).map(|v| v.name.clone()).collect()
}

/// The connection rule of docs/interface.md (host's rule in both
/// directions; the master feeds `v_target`): (connections, warnings).
pub fn connect_by_name(plant: &Fmu, ctrl: &Fmu) -> Result<(Vec<Connection>, Vec<String>), String> {
    let (c_in, p_in) = (
        host::connect_by_name(plant.variables(), ctrl.variables()),
        host::connect_by_name(ctrl.variables(), plant.variables()),
    );
    let (c_in, p_in) = (
        c_in.map_err(|e| format!("plant -> controller: {e}"))?,
        p_in.map_err(|e| format!("controller -> plant: {e}"))?,
    );
    let (mut conns, mut warnings) = (Vec::new(), Vec::new());
    if !c_in.iter().any(|i| i.name == V_TARGET) {
        return Err(format!("the controller has no input {V_TARGET:?}; it cannot follow a cycle"));
    }
    for i in &c_in {
        if i.name == V_TARGET {
            conns.push(Connection { name: i.name.clone(), typ: i.base_type, source: "master", target: "controller" });
        } else if i.source_vr.is_some() {
            conns.push(Connection { name: i.name.clone(), typ: i.base_type, source: "plant", target: "controller" });
            if i.name == "T_clutch" {
                warnings.push("the controller reads T_clutch, which the contract reserves for evaluation".into());
            }
        } else {
            warnings.push(format!(
                "controller input {} has no plant output of that name; it keeps its start value",
                i.name
            ));
        }
    }
    for i in &p_in {
        if i.source_vr.is_some() {
            conns.push(Connection { name: i.name.clone(), typ: i.base_type, source: "controller", target: "plant" });
        } else {
            warnings.push(format!(
                "plant input {} has no controller output of that name; it keeps its start value",
                i.name
            ));
        }
    }
    Ok((conns, warnings))
}

/// The roles of the two FMUs from their variables, checked before a run: a
/// plant outputs `v_veh` and does not read `v_target`; a controller reads
/// `v_target`. An FMU in the other one's place is named as such.
pub fn check_roles(
    plant: &[ScalarVariable],
    ctrl: &[ScalarVariable],
    plant_file: &str,
    ctrl_file: &str,
) -> Result<(), String> {
    let reads_target = |vars: &[ScalarVariable]| vars.iter().any(|v| v.name == V_TARGET && v.causality == "input");
    let outputs_speed = |vars: &[ScalarVariable]| vars.iter().any(|v| v.name == "v_veh" && v.causality == "output");
    let swapped = reads_target(plant) && outputs_speed(ctrl);
    if reads_target(plant) {
        return Err(format!(
            "--plant {plant_file}: reads {V_TARGET:?} as a controller does; a plant outputs v_veh{}",
            if swapped {
                format!(" (plant and controller swapped? --controller {ctrl_file} is a plant)")
            } else {
                String::new()
            }
        ));
    }
    if !outputs_speed(plant) {
        return Err(format!(
            "--plant {plant_file}: has no output v_veh; not a plant of this interface (docs/interface.md)"
        ));
    }
    if !reads_target(ctrl) {
        let what = if outputs_speed(ctrl) {
            "; it outputs v_veh: a plant given as the controller?"
        } else {
            "; it cannot follow a cycle"
        };
        return Err(format!("--controller {ctrl_file}: has no input {V_TARGET:?}{what}"));
    }
    Ok(())
}

/// Road-load parameters from the plant's start values (and overrides).
pub fn resolve_road_load(plant: &Fmu, overrides: &[(String, ParamValue)]) -> (RoadLoad, Vec<(String, String)>) {
    let mut rl = DEFAULT_ROAD_LOAD;
    let mut src = Vec::new();
    for (key, cands) in ROAD_LOAD_NAMES {
        let mut found = None;
        for cand in cands {
            let Some(v) = plant.variable(cand) else { continue };
            if v.causality != "parameter" || v.base_type != BaseType::Real {
                continue;
            }
            if let Some((_, o)) = overrides.iter().find(|(n, _)| n == cand) {
                found = Some((o.as_f64(), format!("plant parameter {cand} (override)")));
                break;
            }
            if let Some(x) = v.start.as_deref().and_then(|s| s.trim().parse::<f64>().ok()) {
                found = Some((x, format!("plant parameter {cand}")));
                break;
            }
        }
        match found {
            Some((x, s)) => {
                *rl.slot(key) = x;
                src.push((key.to_string(), s));
            }
            None => src.push((key.to_string(), "default (not a plant parameter)".to_string())),
        }
    }
    (rl, src)
}

/// Value references of one batch and where its values sit in the row
/// buffer of their type (`off..off + vr.len()`).
#[derive(Default)]
struct Batch {
    vr: Vec<u32>,
    off: usize,
}

impl Batch {
    fn new(fmu: &Fmu, names: &[String], off: usize) -> Batch {
        Batch { vr: names.iter().map(|n| fmu.vr(n)).collect(), off }
    }

    #[inline(always)]
    fn range(&self) -> std::ops::Range<usize> {
        self.off..self.off + self.vr.len()
    }
}

/// Names of one direction split by type (Real, Integer, Boolean), in the
/// given order.
fn split_by_type(fmu: &Fmu, names: &[String]) -> Result<[Vec<String>; 3], String> {
    let mut out: [Vec<String>; 3] = Default::default();
    for n in names {
        let v = fmu.variable(n).ok_or_else(|| format!("{} has no variable {n}", fmu.model_identifier()))?;
        let k = match base_type(v)? {
            BaseType::Real => 0,
            BaseType::Integer => 1,
            _ => 2,
        };
        out[k].push(n.clone());
    }
    Ok(out)
}

/// `first` (those of them in `names`) followed by the rest of `names`.
fn lead(names: &[String], first: &[String]) -> Vec<String> {
    first.iter().filter(|x| names.contains(x)).chain(names.iter().filter(|x| !first.contains(x))).cloned().collect()
}

/// The three batches (Real, Integer, Boolean) of one direction; Reals are
/// read from / written to the Real row buffer, Integers and Booleans to the
/// C int row buffer.
struct Batches {
    real: Batch,
    int: Batch,
    boolean: Batch,
}

impl Batches {
    fn new(fmu: &Fmu, names: &[Vec<String>; 3], offs: [usize; 3]) -> Batches {
        Batches {
            real: Batch::new(fmu, &names[0], offs[0]),
            int: Batch::new(fmu, &names[1], offs[1]),
            boolean: Batch::new(fmu, &names[2], offs[2]),
        }
    }

    #[inline]
    fn get(&self, inst: &mut Instance, row_r: &mut [f64], row_i: &mut [i32]) -> Result<(), FmiError> {
        if !self.real.vr.is_empty() {
            inst.get_real(&self.real.vr, &mut row_r[self.real.range()])?;
        }
        if !self.int.vr.is_empty() {
            inst.get_integer(&self.int.vr, &mut row_i[self.int.range()])?;
        }
        if !self.boolean.vr.is_empty() {
            inst.get_boolean_raw(&self.boolean.vr, &mut row_i[self.boolean.range()])?;
        }
        Ok(())
    }

    #[inline]
    fn set(&self, inst: &mut Instance, row_r: &[f64], row_i: &[i32]) -> Result<(), FmiError> {
        if !self.real.vr.is_empty() {
            inst.set_real(&self.real.vr, &row_r[self.real.range()])?;
        }
        if !self.int.vr.is_empty() {
            inst.set_integer(&self.int.vr, &row_i[self.int.range()])?;
        }
        if !self.boolean.vr.is_empty() {
            inst.set_boolean_raw(&self.boolean.vr, &row_i[self.boolean.range()])?;
        }
        Ok(())
    }
}

fn fmi_failure(inst: &Instance, what: &str, e: FmiError) -> String {
    let what = in_version(inst.fmi_version(), what);
    let mut msg = format!("{} ({}): {what}: {e}", inst.fmu().model_identifier(), inst.fmu().binary_path().display());
    let log = inst.log();
    if !log.is_empty() {
        msg.push_str("\n  last log messages:");
        for r in log.iter().rev().take(15).rev() {
            msg.push_str(&format!("\n    [{:?}] {}: {}", r.status, r.category, r.message));
        }
    }
    msg
}

/// The FMI 2.0 function name `what` begins with, as the function of the
/// FMI version `v` that host calls for it (FMI 3.0 has no
/// SetupExperiment: its times go to fmi3EnterInitializationMode).
fn in_version(v: FmiVersion, what: &str) -> String {
    match (v, what.strip_prefix("fmi2")) {
        (FmiVersion::V3, Some(rest)) if rest.starts_with("SetupExperiment") => {
            format!("fmi3EnterInitializationMode (start and stop time){}", &rest["SetupExperiment".len()..])
        }
        (FmiVersion::V3, Some(rest)) => format!("fmi3{rest}"),
        _ => what.to_string(),
    }
}

/// A start value converted to the type of its variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// The start value `value` gives the variable `v`: `v` must take start
/// values (a parameter or an input) and `value` must fit its type (an
/// Integer refuses 1.5 instead of truncating it); the message names the
/// variable.
pub fn start_value(v: &ScalarVariable, value: &ParamValue) -> Result<StartValue, String> {
    if v.causality != "parameter" && v.causality != "input" && v.variability != "tunable" {
        return Err(format!(
            "{} has causality {}; only parameters and inputs can be given start values",
            v.name, v.causality
        ));
    }
    let bad = |e: String| format!("{} {}: {e}", v.causality, v.name);
    Ok(match base_type(v)? {
        BaseType::Real => StartValue::Real(value.as_real().map_err(bad)?),
        BaseType::Integer => StartValue::Integer(value.as_integer().map_err(bad)?),
        _ => StartValue::Boolean(value.as_boolean().map_err(bad)?),
    })
}

/// Check start values against the variables of an FMU before a run: every
/// name a variable that takes start values, the value of its type and
/// inside its min/max. `model` names the FMU in the message.
pub fn check_start_values(vars: &[ScalarVariable], values: &[(String, ParamValue)], model: &str) -> Result<(), String> {
    for (name, value) in values {
        let v =
            vars.iter().find(|v| v.name == *name).ok_or_else(|| format!("no variable named {name:?} in {model}"))?;
        let x = match start_value(v, value)? {
            StartValue::Real(x) => x,
            StartValue::Integer(i) => i as f64,
            StartValue::Boolean(_) => continue,
        };
        let bound = |b: &Option<String>| b.as_deref().and_then(|s| s.trim().parse::<f64>().ok());
        if let Some(lo) = bound(&v.min).filter(|lo| x < *lo) {
            return Err(format!("{} {name} = {x} is below its min {lo} in {model}", v.causality));
        }
        if let Some(hi) = bound(&v.max).filter(|hi| x > *hi) {
            return Err(format!("{} {name} = {x} is above its max {hi} in {model}", v.causality));
        }
    }
    Ok(())
}

/// Set values on an instance by name (start values before the
/// initialization, tunable parameters in step mode).
pub fn set_start_values(inst: &mut Instance, values: &[(String, ParamValue)]) -> Result<(), String> {
    let fmu = Arc::clone(inst.fmu());
    for (name, value) in values {
        let v =
            fmu.variable(name).ok_or_else(|| format!("no variable named {name:?} in {}", fmu.model_identifier()))?;
        let r = match start_value(v, value)? {
            StartValue::Real(x) => inst.set_real(&[v.vr], &[x]),
            StartValue::Integer(i) => inst.set_integer(&[v.vr], &[i]),
            StartValue::Boolean(b) => inst.set_boolean_raw(&[v.vr], &[i32::from(b)]),
        };
        r.map_err(|e| fmi_failure(inst, &format!("setting {name}"), e))?;
    }
    Ok(())
}

fn initialize(inst: &mut Instance, stop: f64, params: &[(String, ParamValue)]) -> Result<(), String> {
    inst.setup_experiment(0.0, Some(stop)).map_err(|e| fmi_failure(inst, "fmi2SetupExperiment", e))?;
    set_start_values(inst, params)?;
    inst.enter_initialization_mode().map_err(|e| fmi_failure(inst, "fmi2EnterInitializationMode", e))?;
    inst.exit_initialization_mode().map_err(|e| fmi_failure(inst, "fmi2ExitInitializationMode", e))
}

/// Number of steps of h from 0 to t_stop (Python's `int(round(t_stop / h))`).
pub fn step_count(t_stop: f64, h: f64) -> usize {
    let n = (t_stop / h).round_ties_even();
    if n > 0.0 {
        n as usize
    } else {
        0
    }
}

/// The recorded time axis: `numpy.round(numpy.arange(n) * h, 9)` (equal to
/// the communication points to 1e-9 s; v_target is sampled on it).
pub fn nominal_times(n: usize, h: f64) -> Vec<f64> {
    (0..n).map(|k| ((k as f64 * h) * 1e9).round_ties_even() / 1e9).collect()
}

/// Communication points t_k accumulated as t_(k-1) + h.
pub fn communication_points(n: usize, h: f64) -> Vec<f64> {
    let mut acc = 0.0;
    (0..n)
        .map(|_| {
            let t = acc;
            acc += h;
            t
        })
        .collect()
}

fn absolute(p: &Path) -> String {
    std::path::absolute(p).unwrap_or_else(|_| PathBuf::from(p)).display().to_string()
}

/// One FMU's outputs as [`record_columns`] needs them: by type (Real,
/// Integer, Boolean) in the model description's order (the record's), the
/// same in fetch order, and the offsets of the three batches in the row
/// buffers (the Real row with v_target at 0).
struct FetchedOutputs<'a> {
    by_type: &'a [Vec<String>; 3],
    fetched: &'a [Vec<String>; 3],
    offs: [usize; 3],
}

/// The record's columns, plant outputs then controller outputs, and where
/// each sits in an appended row: (Real names, Integer/Boolean names, Real
/// positions, Integer/Boolean positions).
fn record_columns(p: FetchedOutputs, c: FetchedOutputs) -> (Vec<String>, Vec<String>, Vec<usize>, Vec<usize>) {
    let (p_out, c_out, po, co) = (p.by_type, c.by_type, p.fetched, c.fetched);
    let ([pr, pi, pb], [cr, ci, cb]) = (p.offs, c.offs);
    let mut seen: Vec<String> = vec!["time".into(), V_TARGET.into()];
    let mut unique = |n: &String| {
        let key = if seen.contains(n) { format!("controller.{n}") } else { n.clone() };
        seen.push(key.clone());
        key
    };
    let real_names: Vec<String> = p_out[0].iter().chain(&c_out[0]).map(&mut unique).collect();
    let int_names: Vec<String> =
        p_out[1].iter().chain(&p_out[2]).chain(&c_out[1]).chain(&c_out[2]).map(&mut unique).collect();
    // positions in an appended row (the Real row without v_target)
    let pos = |fetch: &[String], n: &String, off: usize| off + fetch.iter().position(|x| x == n).expect("fetched");
    let perm_r: Vec<usize> = p_out[0]
        .iter()
        .map(|n| pos(&po[0], n, pr - 1))
        .chain(c_out[0].iter().map(|n| pos(&co[0], n, cr - 1)))
        .collect();
    let perm_i: Vec<usize> = p_out[1]
        .iter()
        .map(|n| pos(&po[1], n, pi))
        .chain(p_out[2].iter().map(|n| pos(&po[2], n, pb)))
        .chain(c_out[1].iter().map(|n| pos(&co[1], n, ci)))
        .chain(c_out[2].iter().map(|n| pos(&co[2], n, cb)))
        .collect();
    (real_names, int_names, perm_r, perm_i)
}

/// Two instances wired by name, ready to step.
///
/// Nothing is copied between the FMUs: every batch reads or writes a slice
/// of one row buffer per type, and the outputs are fetched in an order that
/// puts each connected signal where the receiving FMU's batch reads it (the
/// plant outputs that feed the controller first, in the controller's order,
/// right behind v_target; the controller outputs that feed the plant first,
/// in the plant's order), as in the Python harness. Reals
/// `[v_target | plant outputs | controller outputs]`, C ints
/// `[plant Integers | plant Booleans | controller Integers | controller
/// Booleans]`, each in fetch order. A step appends the row (without
/// v_target) to the record with one copy per type; [`Cosim::reorder`] puts
/// the columns of the recorded rows in the record's order afterwards.
pub struct Cosim {
    pub plant: Instance,
    pub ctrl: Instance,
    /// The FMU files the instances come from.
    pub plant_path: PathBuf,
    pub controller_path: PathBuf,
    pub wiring: Wiring,
    p_out: Batches,
    c_in: Batches,
    c_out: Batches,
    p_in: Batches,
    row_r: Vec<f64>,
    row_i: Vec<i32>,
    /// Record column j (in `real_names` / `int_names` order) -> position in
    /// an appended row.
    perm_r: Vec<usize>,
    perm_i: Vec<usize>,
    real_names: Vec<String>,
    int_names: Vec<String>,
}

impl Cosim {
    /// Load both FMUs, instantiate ("plant", "controller") and connect them.
    pub fn new(plant_path: &Path, controller_path: &Path, debug_logging: bool) -> Result<Cosim, String> {
        let load = |p: &Path| Fmu::load(p).map_err(|e| format!("{}: {e}", p.display()));
        let pf = load(plant_path)?;
        let cf = load(controller_path)?;
        let inst = |f: &Arc<Fmu>, name: &str, p: &Path| {
            let guid = f.guid().ok_or_else(|| format!("{}: no GUID", p.display()))?.to_string();
            f.instantiate_with(name, &guid, debug_logging).map_err(|e| format!("{}: {e}", p.display()))
        };
        let plant = inst(&pf, "plant", plant_path)?;
        let ctrl = inst(&cf, "controller", controller_path)?;
        let (connections, warnings) = connect_by_name(&pf, &cf)?;
        let (road_load, road_load_source) = resolve_road_load(&pf, &[]);
        let into =
            |t: &str| -> Vec<String> { connections.iter().filter(|c| c.target == t).map(|c| c.name.clone()).collect() };
        // by type, in the model descriptions' order
        let p_out_m = split_by_type(&pf, &names(&pf, "output"))?;
        let c_out_m = split_by_type(&cf, &names(&cf, "output"))?;
        let c_in_m = split_by_type(&cf, &into("controller"))?;
        let p_in_m = split_by_type(&pf, &into("plant"))?;
        if !c_in_m[0].iter().any(|n| n == V_TARGET) {
            return Err(format!("{}: input {V_TARGET:?} is not a Real", controller_path.display()));
        }
        let to_c: [Vec<String>; 3] =
            std::array::from_fn(|t| c_in_m[t].iter().filter(|n| *n != V_TARGET).cloned().collect());
        // fetch orders
        let po: [Vec<String>; 3] = std::array::from_fn(|t| lead(&p_out_m[t], &to_c[t]));
        let co: [Vec<String>; 3] = std::array::from_fn(|t| lead(&c_out_m[t], &p_in_m[t]));
        for t in 0..3 {
            // guaranteed by connect_by_name (same names, same types)
            if po[t][..to_c[t].len().min(po[t].len())] != to_c[t][..]
                || co[t][..p_in_m[t].len().min(co[t].len())] != p_in_m[t][..]
            {
                return Err("internal error: a connected signal is not an output of its source".into());
            }
        }
        // offsets: Reals [v_target | plant | controller]; ints [p Int | p Bool | c Int | c Bool]
        let (pr, cr) = (1, 1 + po[0].len());
        let nr = cr + co[0].len();
        let (pi, pb) = (0, po[1].len());
        let (ci, cb) = (pb + po[2].len(), pb + po[2].len() + co[1].len());
        let ni = cb + co[2].len();
        let p_out = Batches::new(&pf, &po, [pr, pi, pb]);
        let c_out = Batches::new(&cf, &co, [cr, ci, cb]);
        let c_in_r: Vec<String> = std::iter::once(V_TARGET.to_string()).chain(to_c[0].iter().cloned()).collect();
        let c_in = Batches::new(&cf, &[c_in_r, to_c[1].clone(), to_c[2].clone()], [0, pi, pb]);
        let p_in = Batches::new(&pf, &p_in_m, [cr, ci, cb]);

        let (real_names, int_names, perm_r, perm_i) = record_columns(
            FetchedOutputs { by_type: &p_out_m, fetched: &po, offs: [pr, pi, pb] },
            FetchedOutputs { by_type: &c_out_m, fetched: &co, offs: [cr, ci, cb] },
        );
        debug_assert_eq!((perm_r.len(), perm_i.len()), (nr - 1, ni));
        Ok(Cosim {
            plant,
            ctrl,
            plant_path: plant_path.to_path_buf(),
            controller_path: controller_path.to_path_buf(),
            wiring: Wiring { connections, warnings, road_load, road_load_source },
            p_out,
            c_in,
            c_out,
            p_in,
            row_r: vec![0.0; nr],
            row_i: vec![0; ni],
            perm_r,
            perm_i,
            real_names,
            int_names,
        })
    }

    /// Set start values and initialize both instances for a run to `t_stop`.
    pub fn initialize(&mut self, t_stop: f64, opts: &Options) -> Result<(), String> {
        let (rl, src) = resolve_road_load(self.plant.fmu(), &opts.plant_params);
        self.wiring.road_load = rl;
        self.wiring.road_load_source = src;
        initialize(&mut self.plant, t_stop, &opts.plant_params)?;
        initialize(&mut self.ctrl, t_stop, &opts.controller_params)
    }

    /// The names of the record's Real and Integer/Boolean columns.
    pub fn record_names(&self) -> (Vec<String>, Vec<String>) {
        (self.real_names.clone(), self.int_names.clone())
    }

    /// Number of Real and Integer/Boolean columns of a record row.
    pub fn row_widths(&self) -> (usize, usize) {
        (self.real_names.len(), self.int_names.len())
    }

    /// Position, in a row appended by the step functions, of the Real
    /// record column `j` (the order of the record's `real_names`).
    pub fn appended_real_index(&self, j: usize) -> usize {
        self.perm_r[j]
    }

    /// Put the columns of rows appended by the step functions in the order
    /// of the record (`real_names`, `int_names`), in place.
    pub fn reorder(&self, reals: &mut [f64], ints: &mut [i32]) {
        fn permute<T: Copy + Default>(rows: &mut [T], perm: &[usize]) {
            if perm.is_empty() || perm.iter().enumerate().all(|(j, &p)| j == p) {
                return;
            }
            let mut tmp = vec![T::default(); perm.len()];
            for row in rows.chunks_exact_mut(perm.len()) {
                tmp.copy_from_slice(row);
                for (o, &p) in row.iter_mut().zip(perm) {
                    *o = tmp[p];
                }
            }
        }
        permute(reals, &self.perm_r);
        permute(ints, &self.perm_i);
    }

    /// One communication step at `t` with target speed `vt`; appends the
    /// row to `reals`/`ints` (which must have the capacity: no allocation)
    /// in the fetch order ([`Cosim::reorder`]).
    #[inline]
    pub fn step(&mut self, t: f64, h: f64, vt: f64, reals: &mut Vec<f64>, ints: &mut Vec<i32>) -> Result<(), String> {
        self.exchange_and_step_controller(t, h, vt, |c, t, h| c.do_step(t, h))?;
        self.finish_step(t, h, reals, ints)
    }

    /// First half of a step: read the plant, feed and step the controller
    /// (through `ctrl_step`, so that callers can time it), read it.
    #[inline]
    pub fn exchange_and_step_controller(
        &mut self,
        t: f64,
        h: f64,
        vt: f64,
        ctrl_step: impl FnOnce(&mut Instance, f64, f64) -> Result<(), FmiError>,
    ) -> Result<(), String> {
        if let Err(e) = self.p_out.get(&mut self.plant, &mut self.row_r, &mut self.row_i) {
            return Err(fmi_failure(&self.plant, &format!("fmi2Get at t = {t:.2} s"), e));
        }
        self.row_r[0] = vt;
        if let Err(e) = self.c_in.set(&mut self.ctrl, &self.row_r, &self.row_i) {
            return Err(fmi_failure(&self.ctrl, &format!("fmi2Set at t = {t:.2} s"), e));
        }
        if let Err(e) = ctrl_step(&mut self.ctrl, t, h) {
            return Err(fmi_failure(&self.ctrl, &format!("fmi2DoStep(t = {t:.2} s, h = {h} s)"), e));
        }
        if let Err(e) = self.c_out.get(&mut self.ctrl, &mut self.row_r, &mut self.row_i) {
            return Err(fmi_failure(&self.ctrl, &format!("fmi2Get at t = {t:.2} s"), e));
        }
        Ok(())
    }

    /// One Jacobi-style step at `t`: read the plant, feed the controller, read
    /// its outputs of the last step, feed the plant, then step the controller
    /// and the plant; appends the row (fetch order).
    #[inline]
    pub fn step_jacobi(
        &mut self,
        t: f64,
        h: f64,
        vt: f64,
        reals: &mut Vec<f64>,
        ints: &mut Vec<i32>,
    ) -> Result<(), String> {
        if let Err(e) = self.p_out.get(&mut self.plant, &mut self.row_r, &mut self.row_i) {
            return Err(fmi_failure(&self.plant, &format!("fmi2Get at t = {t:.2} s"), e));
        }
        self.row_r[0] = vt;
        if let Err(e) = self.c_in.set(&mut self.ctrl, &self.row_r, &self.row_i) {
            return Err(fmi_failure(&self.ctrl, &format!("fmi2Set at t = {t:.2} s"), e));
        }
        if let Err(e) = self.c_out.get(&mut self.ctrl, &mut self.row_r, &mut self.row_i) {
            return Err(fmi_failure(&self.ctrl, &format!("fmi2Get at t = {t:.2} s"), e));
        }
        if let Err(e) = self.p_in.set(&mut self.plant, &self.row_r, &self.row_i) {
            return Err(fmi_failure(&self.plant, &format!("fmi2Set at t = {t:.2} s"), e));
        }
        if let Err(e) = self.ctrl.do_step(t, h) {
            return Err(fmi_failure(&self.ctrl, &format!("fmi2DoStep(t = {t:.2} s, h = {h} s)"), e));
        }
        if let Err(e) = self.plant.do_step(t, h) {
            return Err(fmi_failure(&self.plant, &format!("fmi2DoStep(t = {t:.2} s, h = {h} s)"), e));
        }
        self.record(reals, ints);
        Ok(())
    }

    #[inline]
    fn record(&self, reals: &mut Vec<f64>, ints: &mut Vec<i32>) {
        reals.extend_from_slice(&self.row_r[1..]);
        ints.extend_from_slice(&self.row_i);
    }

    /// Second half of a step: feed and step the plant, record the row.
    #[inline]
    pub fn finish_step(&mut self, t: f64, h: f64, reals: &mut Vec<f64>, ints: &mut Vec<i32>) -> Result<(), String> {
        if let Err(e) = self.p_in.set(&mut self.plant, &self.row_r, &self.row_i) {
            return Err(fmi_failure(&self.plant, &format!("fmi2Set at t = {t:.2} s"), e));
        }
        if let Err(e) = self.plant.do_step(t, h) {
            return Err(fmi_failure(&self.plant, &format!("fmi2DoStep(t = {t:.2} s, h = {h} s)"), e));
        }
        self.record(reals, ints);
        Ok(())
    }

    /// Terminate both instances (errors are reported, not fatal).
    pub fn terminate(&mut self) -> Vec<String> {
        let mut errs = Vec::new();
        if let Err(e) = self.ctrl.terminate() {
            errs.push(format!("controller: {e}"));
        }
        if let Err(e) = self.plant.terminate() {
            errs.push(format!("plant: {e}"));
        }
        errs
    }
}

/// Co-simulate plant and controller from t = 0 to `t_stop` with step
/// `opts.h`, the controller following `cycle`.
pub fn simulate(
    plant_path: &Path,
    controller_path: &Path,
    cycle: &Cycle,
    t_stop: f64,
    opts: &Options,
) -> Result<SimResult, String> {
    let h = opts.h;
    let n = step_count(t_stop, h);
    if n == 0 {
        return Err(format!("stop time {t_stop} s gives no step of {h} s"));
    }
    let t_setup = Instant::now();
    let mut cs = Cosim::new(plant_path, controller_path, opts.debug_logging)?;
    run_instances(&mut cs, cycle, t_stop, opts, t_setup)
}

/// Initialize the instances of `cs` (freshly instantiated, or after
/// fmi2Reset), run them from t = 0 to `t_stop` and terminate them; the body
/// of [`simulate`], for masters that keep their instances between runs
/// (`dht-master serve`). `t_setup` is when the setup began.
pub fn run_instances(
    cs: &mut Cosim,
    cycle: &Cycle,
    t_stop: f64,
    opts: &Options,
    t_setup: Instant,
) -> Result<SimResult, String> {
    let h = opts.h;
    let n = step_count(t_stop, h);
    if n == 0 {
        return Err(format!("stop time {t_stop} s gives no step of {h} s"));
    }
    cs.initialize(t_stop, opts)?;
    let setup_s = t_setup.elapsed().as_secs_f64();

    let times = communication_points(n, h);
    let record_times = nominal_times(n, h);
    let vt: Vec<f64> = record_times.iter().map(|&t| cycle.v_target(t)).collect();
    let (mr, mi) = cs.row_widths();
    let mut reals = Vec::with_capacity(n * mr);
    let mut ints = Vec::with_capacity(n * mi);
    let mut ctrl_ns = if opts.time_controller_steps { Vec::with_capacity(n) } else { Vec::new() };

    let t0 = Instant::now();
    if opts.jacobi {
        for k in 0..n {
            cs.step_jacobi(times[k], h, vt[k], &mut reals, &mut ints)?;
        }
    } else if opts.time_controller_steps {
        for k in 0..n {
            let slot = &mut ctrl_ns;
            cs.exchange_and_step_controller(times[k], h, vt[k], |c, t, h| {
                let s = Instant::now();
                let r = c.do_step(t, h);
                slot.push(s.elapsed().as_nanos().min(u32::MAX as u128) as u32);
                r
            })?;
            cs.finish_step(times[k], h, &mut reals, &mut ints)?;
        }
    } else {
        for k in 0..n {
            cs.step(times[k], h, vt[k], &mut reals, &mut ints)?;
        }
    }
    let elapsed_s = t0.elapsed().as_secs_f64();
    cs.reorder(&mut reals, &mut ints);
    for e in cs.terminate() {
        eprintln!("dht-master: warning: fmi2Terminate failed: {e}");
    }

    let controller_name = cs.controller_path.file_stem().and_then(|s| s.to_str()).unwrap_or("controller").to_string();
    Ok(SimResult {
        record: Record {
            time: record_times,
            v_target: vt,
            real_names: cs.real_names.clone(),
            int_names: cs.int_names.clone(),
            reals,
            ints,
        },
        h,
        plant_path: absolute(&cs.plant_path),
        controller_path: absolute(&cs.controller_path),
        controller_name,
        wiring: cs.wiring.clone(),
        elapsed_s,
        setup_s,
        ctrl_step_ns: ctrl_ns,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_name_the_function_of_the_fmi_version() {
        let at = "fmi2DoStep(t = 1.00 s, h = 0.01 s)";
        assert_eq!(in_version(FmiVersion::V2, at), at);
        assert_eq!(in_version(FmiVersion::V3, at), "fmi3DoStep(t = 1.00 s, h = 0.01 s)");
        assert_eq!(in_version(FmiVersion::V3, "fmi2Get at t = 2.00 s"), "fmi3Get at t = 2.00 s");
        assert_eq!(
            in_version(FmiVersion::V3, "fmi2SetupExperiment"),
            "fmi3EnterInitializationMode (start and stop time)"
        );
        assert_eq!(in_version(FmiVersion::V3, "reading the outputs"), "reading the outputs");
    }
}
