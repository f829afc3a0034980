//! `dht_eval`: the Python module of eval (built by setuptools-rust from
//! python-harness/setup.py into the harness's package). It gives the
//! Python harness the one implementation of the drive cycle reader and of
//! the metrics: `dht_harness.cycle` and `dht_harness.metrics` are thin
//! wrappers over it.
//!
//! Arrays cross as NumPy arrays, never element by element: a contiguous
//! float64 (int32) array is read in place, any other is converted once by
//! NumPy (`astype`, `copy`: a field of a structured record);
//! results come back as NumPy arrays that own the Rust vectors. The
//! computations run without the GIL.
//!
//! Refusals: a bad trace raises `CycleError` (a `ValueError`), a bad
//! record or argument `ValueError`, both with the eval crate's message.
#![forbid(unsafe_code)]

use eval::cycle as cyc;
use eval::drive::{Drive, DriveOptions};
use eval::evaluate::{self as ev, INT_COLUMNS, REAL_COLUMNS};
use eval::metrics::{self as m, RoadLoad, DEFAULT_ROAD_LOAD};
use eval::record::Columns;
use numpy::{
    IntoPyArray, PyArray1, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray1, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyTuple};
use pythonize::{depythonize, pythonize};
use std::path::PathBuf;

mod ssv;

create_exception!(dht_eval, CycleError, PyValueError, "A trace file is missing or malformed, or fails its checksum.");

fn cycle_err(e: String) -> PyErr {
    CycleError::new_err(e)
}

fn value_err(e: String) -> PyErr {
    PyValueError::new_err(e)
}

// ----------------------------------------------------------------- arrays in

/// `obj` as a NumPy array (`numpy.asarray` for anything else).
fn as_ndarray<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyUntypedArray>> {
    if let Ok(a) = obj.cast::<PyUntypedArray>() {
        return Ok(a.clone());
    }
    let a = obj.py().import("numpy")?.call_method1("asarray", (obj,))?;
    Ok(a.cast_into::<PyUntypedArray>()?)
}

/// A one-dimensional array of `T` (converted with `astype` from another
/// numeric dtype); `what` names it in the refusal.
fn typed<'py, T: numpy::Element>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    dtype: &str,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let a = as_ndarray(obj)?;
    if a.ndim() != 1 {
        return Err(value_err(format!("{what} must be one-dimensional, not of shape {:?}", a.shape())));
    }
    if let Ok(t) = a.cast::<PyArray1<T>>() {
        return Ok(t.clone());
    }
    let kind = a.dtype().kind();
    if !matches!(kind, b'f' | b'i' | b'u' | b'b') {
        return Err(PyTypeError::new_err(format!("{what} must hold numbers, not {}", a.dtype())));
    }
    Ok(a.call_method1("astype", (dtype,))?.cast_into::<PyArray1<T>>()?)
}

/// A column: read in place from a contiguous, aligned NumPy array (any
/// other, such as a field of a structured array, whose strides need not be
/// a multiple of the element size, copied by NumPy first), or gathered from
/// a structured record's rows ([`record_columns`]).
enum Col<'py, T: numpy::Element> {
    Borrowed(PyReadonlyArray1<'py, T>),
    Owned(Vec<T>),
}

impl<T: numpy::Element + Copy> Col<'_, T> {
    fn slice(&self) -> &[T] {
        match self {
            Col::Borrowed(a) => a.as_slice().expect("contiguous"),
            Col::Owned(v) => v,
        }
    }
}

fn col<T: numpy::Element + Copy>(arr: Bound<'_, PyArray1<T>>) -> PyResult<Col<'_, T>> {
    let r = arr.readonly();
    if r.as_slice().is_ok() {
        return Ok(Col::Borrowed(r));
    }
    // strided or unaligned (an array unpickled from a buffer): NumPy's copy is contiguous and aligned
    drop(r);
    let c = arr.call_method0("copy")?.cast_into::<PyArray1<T>>()?;
    Ok(Col::Borrowed(c.readonly()))
}

/// The columns evaluate reads, of a C-contiguous structured record whose
/// fields are native float64 / int32 (the harness's recordings), gathered
/// in one pass over its rows (copying field by field would walk the whole
/// record once per column); None for any other array.
#[allow(clippy::type_complexity)]
fn record_columns<'py>(
    data: &Bound<'py, PyAny>,
) -> PyResult<Option<(Vec<(String, Col<'py, f64>)>, Vec<(String, Col<'py, i32>)>)>> {
    let Ok(arr) = data.cast::<PyUntypedArray>() else { return Ok(None) };
    let dtype = data.getattr("dtype")?;
    let fields = dtype.getattr("fields")?;
    if fields.is_none() || arr.ndim() != 1 || !arr.is_c_contiguous() {
        return Ok(None);
    }
    let itemsize: usize = dtype.getattr("itemsize")?.extract()?;
    // (name, byte offset, Integer?) of each column read
    let mut want: Vec<(String, usize, bool)> = Vec::new();
    for name in std::iter::once("time").chain(REAL_COLUMNS.iter().copied()).chain(INT_COLUMNS.iter().copied()) {
        let Ok(f) = fields.get_item(name) else { continue };
        let (fd, offset): (Bound<'py, PyAny>, usize) = (f.get_item(0)?, f.get_item(1)?.extract()?);
        let (kind, size, native): (String, usize, bool) =
            (fd.getattr("kind")?.extract()?, fd.getattr("itemsize")?.extract()?, fd.getattr("isnative")?.extract()?);
        let integer = INT_COLUMNS.contains(&name);
        let ok = native
            && offset + size <= itemsize
            && if integer { matches!(kind.as_str(), "i") && size == 4 } else { kind == "f" && size == 8 };
        if !ok {
            return Ok(None);
        }
        want.push((name.to_string(), offset, integer));
    }
    let bytes =
        data.call_method1("view", (data.py().import("numpy")?.getattr("uint8")?,))?.cast_into::<PyArray1<u8>>()?;
    let ro = bytes.readonly();
    let b = ro.as_slice().map_err(|e| value_err(format!("the record's bytes: {e}")))?;
    let n = arr.len();
    let mut reals: Vec<(String, usize, Vec<f64>)> =
        want.iter().filter(|w| !w.2).map(|(nm, o, _)| (nm.clone(), *o, Vec::with_capacity(n))).collect();
    let mut ints: Vec<(String, usize, Vec<i32>)> =
        want.iter().filter(|w| w.2).map(|(nm, o, _)| (nm.clone(), *o, Vec::with_capacity(n))).collect();
    data.py().detach(|| {
        for row in b.chunks_exact(itemsize) {
            for (_, o, v) in reals.iter_mut() {
                v.push(f64::from_ne_bytes(row[*o..*o + 8].try_into().expect("8 bytes")));
            }
            for (_, o, v) in ints.iter_mut() {
                v.push(i32::from_ne_bytes(row[*o..*o + 4].try_into().expect("4 bytes")));
            }
        }
    });
    Ok(Some((
        reals.into_iter().map(|(nm, _, v)| (nm, Col::Owned(v))).collect(),
        ints.into_iter().map(|(nm, _, v)| (nm, Col::Owned(v))).collect(),
    )))
}

fn reals<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Col<'py, f64>> {
    col(typed::<f64>(obj, what, "float64")?)
}

fn optional_reals<'py>(obj: Option<&Bound<'py, PyAny>>, what: &str) -> PyResult<Option<Col<'py, f64>>> {
    obj.filter(|o| !o.is_none()).map(|o| reals(o, what)).transpose()
}

/// Refuse arrays of different lengths.
fn same_len(named: &[(&str, &[f64])]) -> PyResult<()> {
    let n = named[0].1.len();
    for (what, v) in named {
        if v.len() != n {
            return Err(value_err(format!("{what} has {} samples, {} has {n}", v.len(), named[0].0)));
        }
    }
    Ok(())
}

/// A road load from a mapping with the keys m, Cd, A, f, rho and g.
fn road_load(obj: Option<&Bound<'_, PyAny>>) -> PyResult<RoadLoad> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else { return Ok(DEFAULT_ROAD_LOAD) };
    let mut p = DEFAULT_ROAD_LOAD;
    for key in RoadLoad::KEYS {
        let v = obj
            .get_item(key)
            .map_err(|_| value_err(format!("the road load has no {key:?} (it needs {})", RoadLoad::KEYS.join(", "))))?;
        *p.slot(key) = v.extract::<f64>().map_err(|_| value_err(format!("road load {key:?} is not a number: {v}")))?;
    }
    Ok(p)
}

/// (times [s], speeds [km/h]) of a trace, both given or neither.
fn trace<'py>(
    t: Option<&Bound<'py, PyAny>>,
    v: Option<&Bound<'py, PyAny>>,
) -> PyResult<Option<(Col<'py, f64>, Col<'py, f64>)>> {
    match (optional_reals(t, "trace_t")?, optional_reals(v, "trace_v_kmh")?) {
        (Some(a), Some(b)) => Ok(Some((a, b))),
        _ => Ok(None),
    }
}

// ----------------------------------------------------------------- metrics

/// All metrics of one record: columns by name (`time`, `v_veh`, `a_veh`,
/// `v_target`, `T_clutch`, `w_eng`, `w_in`, `mode`, optionally `E_slip`;
/// a dict of NumPy arrays, integer dtypes for Integer columns, or a
/// structured array with those fields), the step `h` [s],
/// the road load (m, Cd, A, f, rho, g), the 1 Hz trace (times [s], speeds
/// [km/h]) for the regulation band and the trace's tractive energy, the
/// paper's event time (None: no paper event), a window [T0, T1] and the
/// settings of the whole-drive evaluation (`drive`: a dict with any of
/// comfort_mps3, merge_gap_s, v_rest_kmh, tip_delta_nm; the whole-drive
/// block also reads the columns `T_dem` and `T_brake_req`).
/// Returns the metrics document (dict) of `dht_harness.metrics.evaluate`.
#[pyfunction]
#[pyo3(signature = (
    columns, h, road_load=None, trace_t=None, trace_v_kmh=None,
    t_paper=Some(m::PAPER_EVENT_TIME_S), window=None, drive=None
))]
#[allow(clippy::too_many_arguments)]
fn evaluate<'py>(
    py: Python<'py>,
    columns: &Bound<'py, PyAny>,
    h: f64,
    road_load: Option<&Bound<'py, PyAny>>,
    trace_t: Option<&Bound<'py, PyAny>>,
    trace_v_kmh: Option<&Bound<'py, PyAny>>,
    t_paper: Option<f64>,
    window: Option<Vec<f64>>,
    drive: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = self::road_load(road_load)?;
    let drive_options = drive_options(drive)?;
    let window = match window.as_deref() {
        None => None,
        Some([a, b]) => Some((*a, *b)),
        Some(w) => return Err(value_err(format!("window must be (T_START, T_STOP), not {w:?}"))),
    };
    let (mut time, mut real_cols, mut int_cols) = (None, Vec::new(), Vec::new());
    let by_name = match columns.cast::<PyDict>() {
        Ok(d) => d.clone(),
        Err(_) => match record_columns(columns)? {
            Some((reals, ints)) => {
                for (name, c) in reals {
                    if name == "time" {
                        time = Some(c);
                    } else {
                        real_cols.push((name, c));
                    }
                }
                int_cols = ints;
                PyDict::new(py)
            }
            None => {
                // a structured array of other field types: the fields read, as NumPy arrays
                let names = columns.getattr("dtype").and_then(|d| d.getattr("names")).ok().filter(|n| !n.is_none());
                let Some(names) = names else {
                    return Err(PyTypeError::new_err("columns must be a dict of NumPy arrays or a structured array"));
                };
                let d = PyDict::new(py);
                for n in names.try_iter()? {
                    let n: String = n?.extract()?;
                    if n == "time" || REAL_COLUMNS.contains(&n.as_str()) || INT_COLUMNS.contains(&n.as_str()) {
                        d.set_item(&n, columns.get_item(&n)?)?;
                    }
                }
                d
            }
        },
    };
    for (k, v) in by_name.iter() {
        let name: String =
            k.extract().map_err(|_| PyTypeError::new_err(format!("column names must be strings, not {k}")))?;
        // an Integer column by its name (mode), else by its dtype unless evaluate reads it as Real
        let arr = as_ndarray(&v)?;
        let integer = INT_COLUMNS.contains(&name.as_str())
            || (matches!(arr.dtype().kind(), b'i' | b'u' | b'b') && !REAL_COLUMNS.contains(&name.as_str()));
        if name == "time" {
            time = Some(reals(&v, "column time")?);
        } else if integer {
            int_cols.push((name.clone(), col(typed::<i32>(&v, &format!("column {name}"), "int32")?)?));
        } else {
            real_cols.push((name.clone(), reals(&v, &format!("column {name}"))?));
        }
    }
    let time = time.ok_or_else(|| value_err("the record has no column time".into()))?;
    let tr = trace(trace_t, trace_v_kmh)?;
    let reals_v: Vec<(&str, &[f64])> = real_cols.iter().map(|(n, c)| (n.as_str(), c.slice())).collect();
    let ints_v: Vec<(&str, &[i32])> = int_cols.iter().map(|(n, c)| (n.as_str(), c.slice())).collect();
    let t = time.slice();
    let trace_v = tr.as_ref().map(|(a, b)| (a.slice(), b.slice()));
    let out = py.detach(|| {
        let cols = Columns::new(t, &reals_v, &ints_v)?;
        ev::evaluate_with(&cols, h, &p, trace_v, window, t_paper, &drive_options)
    });
    Ok(pythonize(py, &out.map_err(value_err)?)?)
}

/// The whole-drive settings: the defaults, with the keys of `d` (named
/// like [`DriveOptions`]'s fields) set; an unknown key is refused.
fn drive_options(d: Option<&Bound<'_, PyDict>>) -> PyResult<DriveOptions> {
    let mut o = DriveOptions::default();
    for (k, v) in d.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        let slot = match key.as_str() {
            "comfort_mps3" => &mut o.comfort_mps3,
            "merge_gap_s" => &mut o.merge_gap_s,
            "v_rest_kmh" => &mut o.v_rest_kmh,
            "tip_delta_nm" => &mut o.tip_delta_nm,
            _ => {
                return Err(value_err(format!(
                "whole-drive evaluation: unknown setting {key:?} (comfort_mps3, merge_gap_s, v_rest_kmh, tip_delta_nm)"
            )))
            }
        };
        *slot =
            v.extract().map_err(|_| value_err(format!("whole-drive evaluation: {key} must be a number, not {v}")))?;
    }
    o.check().map_err(value_err)?;
    Ok(o)
}

/// The lines a master prints of a metrics document's `drive` block
/// (the eval crate's `Drive::summary`, as `dht-master run` prints them).
#[pyfunction]
fn drive_summary(drive: &Bound<'_, PyAny>) -> PyResult<String> {
    let d: Drive =
        depythonize(drive).map_err(|e| value_err(format!("not a whole-drive block of a metrics document: {e}")))?;
    Ok(d.summary())
}

/// Jerk [m/s^3] of a speed [m/s] sampled every `h` [s]: 10 Hz Butterworth
/// filtfilt, then the central second difference; NaN at both ends.
#[pyfunction]
fn jerk<'py>(py: Python<'py>, v: &Bound<'py, PyAny>, h: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = reals(v, "v")?;
    let s = v.slice();
    Ok(py.detach(|| m::jerk(s, h)).into_pyarray(py))
}

/// The zero-phase Butterworth low-pass of the jerk (2nd order, filtfilt).
#[pyfunction]
#[pyo3(signature = (v, h, cutoff_hz=m::JERK_CUTOFF_HZ))]
fn lowpass<'py>(py: Python<'py>, v: &Bound<'py, PyAny>, h: f64, cutoff_hz: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = reals(v, "v")?;
    let s = v.slice();
    Ok(py.detach(|| m::lowpass(s, h, cutoff_hz)).into_pyarray(py))
}

/// Central second difference / h^2; NaN at the first and last sample.
#[pyfunction]
fn second_difference<'py>(py: Python<'py>, x: &Bound<'py, PyAny>, h: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = reals(x, "x")?;
    Ok(m::second_difference(x.slice(), h).into_pyarray(py))
}

/// One E-to-H switch of a mode trace (indices into the record).
#[pyclass(frozen, get_all, module = "dht_eval")]
struct Event {
    index: usize,
    k_start: usize,
    k_end: usize,
    complete: bool,
    t_start: f64,
    t_end: f64,
    /// First time of each mode 2..7 reached {mode: t}.
    stage_times: std::collections::BTreeMap<i32, f64>,
    end_reason: String,
}

#[pymethods]
impl Event {
    /// t_end - t_start [s].
    #[getter]
    fn switch_time(&self) -> f64 {
        self.t_end - self.t_start
    }

    fn __repr__(&self) -> String {
        format!(
            "Event(index={}, k_start={}, k_end={}, complete={}, t_start={}, t_end={}, end_reason={:?})",
            self.index,
            self.k_start,
            self.k_end,
            if self.complete { "True" } else { "False" },
            self.t_start,
            self.t_end,
            self.end_reason
        )
    }
}

impl Event {
    fn to_rust(&self) -> m::Event {
        m::Event {
            index: self.index,
            k_start: self.k_start,
            k_end: self.k_end,
            complete: self.complete,
            t_start: self.t_start,
            t_end: self.t_end,
            stage_times: self.stage_times.clone(),
            end_reason: self.end_reason.clone(),
        }
    }
}

/// The E-to-H events of a mode trace at times `t`.
#[pyfunction]
fn find_events(mode: &Bound<'_, PyAny>, t: &Bound<'_, PyAny>) -> PyResult<Vec<Event>> {
    let mode = col(typed::<i32>(mode, "mode", "int32")?)?;
    let t = reals(t, "t")?;
    if mode.slice().len() != t.slice().len() {
        return Err(value_err(format!("mode has {} samples, t has {}", mode.slice().len(), t.slice().len())));
    }
    Ok(m::find_events(mode.slice(), t.slice())
        .into_iter()
        .map(|e| Event {
            index: e.index,
            k_start: e.k_start,
            k_end: e.k_end,
            complete: e.complete,
            t_start: e.t_start,
            t_end: e.t_end,
            stage_times: e.stage_times,
            end_reason: e.end_reason,
        })
        .collect())
}

/// The metrics of one event (dict) from the whole-record arrays (`j`: the
/// jerk over the whole record).
#[pyfunction]
#[pyo3(signature = (event, t, v, j, T_clutch, w_eng, w_in, a, E_slip=None))]
#[allow(non_snake_case, clippy::too_many_arguments)]
fn event_metrics<'py>(
    py: Python<'py>,
    event: &Bound<'py, Event>,
    t: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    j: &Bound<'py, PyAny>,
    T_clutch: &Bound<'py, PyAny>,
    w_eng: &Bound<'py, PyAny>,
    w_in: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    E_slip: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (t, v, j) = (reals(t, "t")?, reals(v, "v")?, reals(j, "j")?);
    let (tc, we, wi, a) = (reals(T_clutch, "T_clutch")?, reals(w_eng, "w_eng")?, reals(w_in, "w_in")?, reals(a, "a")?);
    let es = optional_reals(E_slip, "E_slip")?;
    let mut named = vec![
        ("t", t.slice()),
        ("v", v.slice()),
        ("j", j.slice()),
        ("T_clutch", tc.slice()),
        ("w_eng", we.slice()),
        ("w_in", wi.slice()),
        ("a", a.slice()),
    ];
    if let Some(e) = &es {
        named.push(("E_slip", e.slice()));
    }
    same_len(&named)?;
    let e = event.get().to_rust();
    if e.k_end >= t.slice().len() || e.k_start > e.k_end {
        return Err(value_err(format!(
            "the event's samples {}..{} are not in the record of {} samples",
            e.k_start,
            e.k_end,
            t.slice().len()
        )));
    }
    let sig = m::Signals {
        t: t.slice(),
        v: v.slice(),
        j: j.slice(),
        t_clutch: tc.slice(),
        w_eng: we.slice(),
        w_in: wi.slice(),
        a: a.slice(),
        e_slip: es.as_ref().map(|c| c.slice()),
    };
    Ok(pythonize(py, &m::event_metrics(&e, &sig))?)
}

/// Count, complete count, worst and median of max |jerk|, slip work,
/// switch time and max acceleration over the complete events (the dicts
/// of `event_metrics`).
#[pyfunction]
fn summarize<'py>(py: Python<'py>, events: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let ems: Vec<m::EventMetrics> = depythonize(events)?;
    Ok(pythonize(py, &m::summarize(&ems))?)
}

/// W = integral of |T_clutch (w_eng - w_in)| dt [J] (trapezoidal).
#[pyfunction]
#[allow(non_snake_case)]
fn slip_work(
    T_clutch: &Bound<'_, PyAny>,
    w_eng: &Bound<'_, PyAny>,
    w_in: &Bound<'_, PyAny>,
    t: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let (tc, we, wi, t) = (reals(T_clutch, "T_clutch")?, reals(w_eng, "w_eng")?, reals(w_in, "w_in")?, reals(t, "t")?);
    same_len(&[("t", t.slice()), ("T_clutch", tc.slice()), ("w_eng", we.slice()), ("w_in", wi.slice())])?;
    Ok(m::slip_work(tc.slice(), we.slice(), wi.slice(), t.slice()))
}

/// The speed band (dict): max |v - v_target| [km/h] and, with the 1 Hz
/// trace, the regulation's +-2 km/h, +-1 s tolerance.
#[pyfunction]
#[pyo3(signature = (t, v, v_target, trace_t=None, trace_v_kmh=None))]
fn speed_band<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    v_target: &Bound<'py, PyAny>,
    trace_t: Option<&Bound<'py, PyAny>>,
    trace_v_kmh: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (t, v, vt) = (reals(t, "t")?, reals(v, "v")?, reals(v_target, "v_target")?);
    same_len(&[("t", t.slice()), ("v", v.slice()), ("v_target", vt.slice())])?;
    if t.slice().is_empty() {
        return Err(value_err("the speed band needs at least one sample".into()));
    }
    let tr = trace(trace_t, trace_v_kmh)?;
    if let Some((a, b)) = &tr {
        if a.slice().len() != b.slice().len() || a.slice().len() < 2 {
            return Err(value_err(format!(
                "the trace has {} times and {} speeds (at least two each)",
                a.slice().len(),
                b.slice().len()
            )));
        }
    }
    let band = m::speed_band(t.slice(), v.slice(), vt.slice(), tr.as_ref().map(|(a, b)| (a.slice(), b.slice())));
    Ok(pythonize(py, &band)?)
}

/// Road load F = m g f + 0.5 rho Cd A v^2 [N] at each speed [m/s].
#[pyfunction]
#[pyo3(signature = (v, road_load=None))]
fn road_force<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    road_load: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = self::road_load(road_load)?;
    if let (Err(_), Ok(x)) = (v.cast::<PyUntypedArray>(), v.extract::<f64>()) {
        return Ok(PyFloat::new(py, m::road_force(x, &p)).into_any());
    }
    let v = reals(v, "v")?;
    Ok(v.slice().iter().map(|x| m::road_force(*x, &p)).collect::<Vec<f64>>().into_pyarray(py).into_any())
}

/// Sum over steps of max(0, (m a + F_road) v) dt [kWh].
#[pyfunction]
#[pyo3(signature = (t, v, road_load=None))]
fn positive_tractive_energy(
    t: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    road_load: Option<&Bound<'_, PyAny>>,
) -> PyResult<f64> {
    let p = self::road_load(road_load)?;
    let (t, v) = (reals(t, "t")?, reals(v, "v")?);
    same_len(&[("t", t.slice()), ("v", v.slice())])?;
    Ok(m::positive_tractive_energy(t.slice(), v.slice(), &p))
}

// ----------------------------------------------------------------- cycle

/// A speed trace: sample times [s] and speeds [km/h] (a NumPy array, a
/// copy, on each access), its source file, phases and checksums.
#[pyclass(frozen, module = "dht_eval")]
struct Cycle {
    inner: cyc::Cycle,
}

fn phases_from(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, (usize, usize))>> {
    let Some(d) = obj.filter(|o| !o.is_none()) else { return Ok(Vec::new()) };
    let d = d.cast::<PyDict>().map_err(|_| PyTypeError::new_err("phases must be a dict {name: (first, last)}"))?;
    d.iter().map(|(k, v)| Ok((k.extract::<String>()?, v.extract::<(usize, usize)>()?))).collect()
}

fn array<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    v.to_vec().into_pyarray(py)
}

#[pymethods]
impl Cycle {
    #[new]
    #[pyo3(signature = (name, time_s, speed_kmh, source="".to_string(), phases=None, file_sha256="".to_string()))]
    fn new(
        name: String,
        time_s: &Bound<'_, PyAny>,
        speed_kmh: &Bound<'_, PyAny>,
        source: String,
        phases: Option<&Bound<'_, PyAny>>,
        file_sha256: String,
    ) -> PyResult<Cycle> {
        let (t, v) = (reals(time_s, "time_s")?, reals(speed_kmh, "speed_kmh")?);
        same_len(&[("time_s", t.slice()), ("speed_kmh", v.slice())])?;
        if t.slice().is_empty() {
            return Err(cycle_err("a cycle needs at least one sample".into()));
        }
        let phases = phases_from(phases)?;
        if let Some((n, _)) = phases.iter().find(|(_, (a, b))| a > b || *b >= t.slice().len()) {
            return Err(cycle_err(format!("phase {n:?} is not a range of the cycle's {} samples", t.slice().len())));
        }
        Ok(Cycle { inner: cyc::Cycle::new(name, t.slice().to_vec(), v.slice().to_vec(), source, phases, file_sha256) })
    }

    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    #[getter]
    fn source(&self) -> &str {
        &self.inner.source
    }

    /// SHA-256 of the file's bytes ("" when not read from a file).
    #[getter]
    fn file_sha256(&self) -> &str {
        &self.inner.file_sha256
    }

    #[getter]
    fn time_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array(py, &self.inner.time_s))
    }

    #[getter]
    fn speed_kmh<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array(py, &self.inner.speed_kmh))
    }

    /// Speeds [m/s].
    #[getter]
    fn speed_ms<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array(py, &self.inner.speed_ms))
    }

    /// Phases {name: (first sample, last sample)} (WLTC class 3b's; empty for other traces).
    #[getter]
    fn phases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, r) in &self.inner.phases {
            d.set_item(n, *r)?;
        }
        Ok(d)
    }

    /// SHA-256 of the samples (times, then speeds, as little-endian float64).
    #[getter]
    fn values_sha256(&self) -> String {
        self.inner.values_sha256()
    }

    /// The samples are those of WLTC class 3b (by checksum, not by name).
    #[getter]
    fn is_wltc_class3b(&self) -> bool {
        self.inner.is_wltc_class3b()
    }

    #[getter]
    fn t_end(&self) -> f64 {
        self.inner.t_end()
    }

    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// What a result's provenance records of the cycle (dict).
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(pythonize(py, &self.inner.record())?)
    }

    /// Target speed [m/s] at time(s) `t` by linear interpolation (held
    /// outside the trace): a float for a number, an array for an array.
    fn v_target<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        // a number (not an array of one: NumPy converts those to a float too)
        if let (Err(_), Ok(x)) = (t.cast::<PyUntypedArray>(), t.extract::<f64>()) {
            return Ok(PyFloat::new(py, self.inner.v_target(x)).into_any());
        }
        let a = as_ndarray(t)?;
        if a.ndim() == 0 {
            let x: f64 = a.call_method0("item")?.extract()?;
            return Ok(PyFloat::new(py, self.inner.v_target(x)).into_any());
        }
        let ts = reals(a.as_any(), "t")?;
        let s = ts.slice();
        let c = &self.inner;
        let out: Vec<f64> = py.detach(|| s.iter().map(|&x| c.v_target(x)).collect());
        Ok(out.into_pyarray(py).into_any())
    }

    /// Phase boundaries in seconds {name: (time of the first sample, of the last)}.
    fn phase_times<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, r) in self.inner.phase_times() {
            d.set_item(n, r)?;
        }
        Ok(d)
    }

    /// Name of the phase holding time `t` (the interval between two phases belongs to the later one).
    fn phase_of(&self, t: f64) -> Option<String> {
        self.inner.phase_of(t).map(str::to_string)
    }

    /// Sum of the speeds [km/h].
    fn speed_sum_kmh(&self) -> f64 {
        self.inner.speed_sum_kmh()
    }

    /// Distance [km] (trapezoidal integral of the speed).
    fn distance_km(&self) -> f64 {
        self.inner.distance_km()
    }

    fn __repr__(&self) -> String {
        format!(
            "Cycle(name={:?}, samples={}, t_end={}, source={:?})",
            self.inner.name,
            self.inner.time_s.len(),
            self.inner.t_end(),
            self.inner.source
        )
    }

    /// Pickled as its constructor's arguments (the studies send cycles to their workers).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let c = &slf.get().inner;
        let args = (
            c.name.clone(),
            c.time_s.clone().into_pyarray(py),
            c.speed_kmh.clone().into_pyarray(py),
            c.source.clone(),
            slf.get().phases(py)?,
            c.file_sha256.clone(),
        );
        PyTuple::new(py, [slf.get_type().into_any(), args.into_pyobject(py)?.into_any()])
    }
}

fn path_of(obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    // a str or an os.PathLike, as os.fspath takes it
    obj.extract::<PathBuf>()
}

/// Read and check a speed trace CSV (columns time_s, speed_kmh); CycleError naming the problem and the line.
#[pyfunction]
#[pyo3(signature = (path, name=None))]
fn read_trace_csv(path: &Bound<'_, PyAny>, name: Option<String>) -> PyResult<Cycle> {
    let p = path_of(path)?;
    Ok(Cycle { inner: cyc::read_trace_csv(&p, name.as_deref()).map_err(cycle_err)? })
}

/// Check a cycle against the WLTC class 3b checksum facts; CycleError when it fails.
#[pyfunction]
fn check_wltc(cycle: &Bound<'_, Cycle>) -> PyResult<()> {
    cyc::check_wltc(&cycle.get().inner).map_err(cycle_err)
}

/// Load the WLTC class 3b trace from `path`, check its checksum, give it the cycle's name and phases.
#[pyfunction]
fn load_wltc(path: &Bound<'_, PyAny>) -> PyResult<Cycle> {
    let p = path_of(path)?;
    Ok(Cycle { inner: cyc::load_wltc_file(&p).map_err(cycle_err)? })
}

/// A user trace (checked for form and drivability); WLTC class 3b when its samples are.
#[pyfunction]
fn load_cycle(path: &Bound<'_, PyAny>) -> PyResult<Cycle> {
    let p = path_of(path)?;
    Ok(Cycle { inner: cyc::load_cycle_file(&p).map_err(cycle_err)? })
}

#[pymodule]
#[pyo3(name = "dht_eval")]
fn dht_eval_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("CycleError", py.get_type::<CycleError>())?;
    m.add_class::<Cycle>()?;
    m.add_class::<Event>()?;
    for f in [
        wrap_pyfunction!(evaluate, m)?,
        wrap_pyfunction!(drive_summary, m)?,
        wrap_pyfunction!(jerk, m)?,
        wrap_pyfunction!(lowpass, m)?,
        wrap_pyfunction!(second_difference, m)?,
        wrap_pyfunction!(find_events, m)?,
        wrap_pyfunction!(event_metrics, m)?,
        wrap_pyfunction!(summarize, m)?,
        wrap_pyfunction!(slip_work, m)?,
        wrap_pyfunction!(speed_band, m)?,
        wrap_pyfunction!(road_force, m)?,
        wrap_pyfunction!(positive_tractive_energy, m)?,
        wrap_pyfunction!(read_trace_csv, m)?,
        wrap_pyfunction!(check_wltc, m)?,
        wrap_pyfunction!(load_wltc, m)?,
        wrap_pyfunction!(load_cycle, m)?,
    ] {
        m.add_function(f)?;
    }
    m.add("EVALUATE_REAL_COLUMNS", PyList::new(py, REAL_COLUMNS)?)?;
    m.add("EVALUATE_INT_COLUMNS", PyList::new(py, INT_COLUMNS)?)?;
    m.add("DEFAULT_ROAD_LOAD", pythonize(py, &DEFAULT_ROAD_LOAD)?)?;
    m.add("PAPER_EVENT_TIME_S", m::PAPER_EVENT_TIME_S)?;
    m.add("DRIVE_COMFORT_MPS3", eval::drive::COMFORT_MPS3)?;
    m.add("JERK_CUTOFF_HZ", m::JERK_CUTOFF_HZ)?;
    m.add("WINDOW_BEFORE_S", m::WINDOW_BEFORE_S)?;
    m.add("WINDOW_AFTER_S", m::WINDOW_AFTER_S)?;
    m.add("SPEED_BAND_KMH", m::SPEED_BAND_KMH)?;
    m.add("KMH", cyc::KMH)?;
    m.add("WLTC_SAMPLES", cyc::WLTC_SAMPLES)?;
    m.add("WLTC_SPEED_SUM_KMH", cyc::WLTC_SPEED_SUM_KMH)?;
    m.add("WLTC_DT_S", cyc::WLTC_DT_S)?;
    m.add("WLTC_FILENAME", cyc::WLTC_FILENAME)?;
    m.add("WLTC_NAME", cyc::WLTC_NAME)?;
    m.add("WLTC_VALUES_SHA256", cyc::WLTC_VALUES_SHA256)?;
    let phases = PyDict::new(py);
    for (n, r) in cyc::WLTC_PHASES {
        phases.set_item(n, r)?;
    }
    m.add("WLTC_PHASES", phases)?;
    m.add("MAX_SPEED_KMH", cyc::MAX_SPEED_KMH)?;
    m.add("MAX_ACCEL_MS2", cyc::MAX_ACCEL_MS2)?;
    ssv::register(m)?;
    Ok(())
}
