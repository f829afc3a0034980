//! `dht-master serve`: a persistent evaluation server for studies.
//!
//! It reads one JSON request per line on stdin and writes one JSON reply per
//! line on stdout (flushed after each). The FMUs of a (plant, controller)
//! pair are loaded and instantiated once; later requests for the same pair
//! reuse the instances after fmi2Reset. A request that fails (a broken line,
//! a start value the FMU refuses, an FMU error) gets a reply with status
//! `failed` and the message, and its instances are freed, so that the next
//! request starts from fresh ones; the server keeps reading.
//!
//! Request (keys other than `plant` and `controller` optional):
//!
//! ```json
//! {"id": 7, "plant": "/abs/DhtPlant.fmu", "controller": "/abs/DhtCoordinatedController.fmu",
//!  "cycle": null, "window": [590.0, 620.0], "jacobi": false, "h": 0.01,
//!  "plant_values": {"m": 1800.0}, "controller_values": {"m_veh": 1800.0},
//!  "paper_event": true, "fresh": false}
//! ```
//!
//! `cycle` null is WLTC class 3b (checksum checked), else a trace CSV;
//! `window` [T0, T1] simulates from 0 to T1 + h and evaluates T0..T1 (as
//! `dht-master run --window`); `paper_event` false leaves the paper's event
//! out (a cycle that is not WLTC class 3b); `fresh` true frees the cached
//! instances first (tests compare a reset instance with a fresh one).
//!
//! Event replay from FMU-state checkpoints: a request with `checkpoint_s`
//! (and a `window`) runs the prefix 0..checkpoint_s once per group of
//! requests that share the FMU files, the cycle, the step, the exchange
//! order, the start values `plant_values` / `controller_values` and the
//! checkpoint time; both FMUs' states at the checkpoint are serialized
//! (fmi2GetFMUstate, fmi2SerializeFMUstate) and kept in the server (and,
//! with `state_dir`, in a file `<state_dir>/<key>.fmustate`, the key the
//! SHA-256 of what made the states: the FMUs' SHA-256s, the start values,
//! the cycle's samples, the exchange order, the step and the checkpoint's
//! step). Each such request restores them (fmi2DeSerializeFMUstate,
//! fmi2SetFMUstate), sets `tune_plant_values` / `tune_controller_values`
//! (tunable parameters only: fmi2Set* in step mode, checked by the FMU like
//! at its initialization) and runs to the window's end:
//!
//! ```json
//! {"id": 8, "plant": "...", "controller": "...", "window": [590.0, 620.0],
//!  "checkpoint_s": 585.0, "state_dir": "/abs/cache/states",
//!  "plant_values": {...}, "controller_values": {...},
//!  "tune_controller_values": {"v_up": 14.0}}
//! ```
//!
//! The checkpoint is taken at the communication point nearest
//! `checkpoint_s`, which must lie in 0..T0 of the window (and in the
//! cycle). A state file that does not match (another key, another FMU, a
//! SHA-256 of its content that differs, a state the FMU refuses) is
//! recomputed and rewritten with a warning: a run never starts from a state
//! its FMUs did not write. The replayed record covers checkpoint..T1 + h;
//! its rows are those of the run from 0 bit for bit when nothing is tuned
//! (`tests/serve.rs`).
//!
//! Reply: `{"id": 7, "status": "ok", "metrics": {...}, "engine_stalls": 0,
//! "cosim_s": .., "setup_s": .., "reused": true, "start": "t0"}` where
//! `metrics` is the metrics document of `dht-master run` (events,
//! paper_event, summary, ...), `start` "t0" or "checkpoint" (then also
//! `checkpoint`: `{"t_s", "key", "source"}`, source "memory", "disk" or
//! "computed"), or `{"id": 7, "status": "failed", "message": "..."}`.

use crate::cosim::{self, Cosim, Options, ParamValue, SimResult};
use crate::cycle::{load_cycle, Cycle};
use crate::metrics::{evaluate, PAPER_EVENT_TIME_S};
use serde_json::{json, Map, Value};
use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::time::Instant;

/// One parsed request.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    pub id: Value,
    pub plant: PathBuf,
    pub controller: PathBuf,
    pub cycle: Option<PathBuf>,
    pub window: Option<(f64, f64)>,
    pub jacobi: bool,
    pub h: f64,
    pub plant_values: Vec<(String, ParamValue)>,
    pub controller_values: Vec<(String, ParamValue)>,
    pub paper_event: bool,
    pub fresh: bool,
    /// Replay from the FMU states at this time (a window is required).
    pub checkpoint_s: Option<f64>,
    /// Tunable parameters set after the states are restored.
    pub tune_plant_values: Vec<(String, ParamValue)>,
    pub tune_controller_values: Vec<(String, ParamValue)>,
    /// Where the checkpoint states are kept on disk (none: in memory only).
    pub state_dir: Option<PathBuf>,
}

const KEYS: [&str; 15] = [
    "id",
    "plant",
    "controller",
    "cycle",
    "window",
    "jacobi",
    "h",
    "plant_values",
    "controller_values",
    "paper_event",
    "fresh",
    "checkpoint_s",
    "tune_plant_values",
    "tune_controller_values",
    "state_dir",
];

fn values(doc: &Map<String, Value>, key: &str) -> Result<Vec<(String, ParamValue)>, String> {
    let Some(v) = doc.get(key) else { return Ok(Vec::new()) };
    let obj = v.as_object().ok_or_else(|| format!("{key} must be an object NAME: VALUE"))?;
    obj.iter()
        .map(|(k, v)| {
            let pv = match v {
                Value::Bool(b) => ParamValue::Bool(*b),
                Value::Number(n) => match n.as_i64() {
                    Some(i) if !n.is_f64() => ParamValue::Int(i),
                    _ => ParamValue::Real(n.as_f64().ok_or_else(|| format!("{key}.{k}: {n} is not a number"))?),
                },
                other => return Err(format!("{key}.{k}: {other} is not a number or true/false")),
            };
            Ok((k.clone(), pv))
        })
        .collect()
}

impl Request {
    /// Parse one request line (an error names what is wrong).
    pub fn parse(line: &str) -> Result<Request, (Value, String)> {
        let doc: Value =
            serde_json::from_str(line).map_err(|e| (Value::Null, format!("bad request: not JSON ({e})")))?;
        let Value::Object(doc) = doc else { return Err((Value::Null, "bad request: not a JSON object".into())) };
        let id = doc.get("id").cloned().unwrap_or(Value::Null);
        let fail = |m: String| (id.clone(), format!("bad request: {m}"));
        if let Some(k) = doc.keys().find(|k| !KEYS.contains(&k.as_str())) {
            return Err(fail(format!("unknown key {k:?} (allowed: {})", KEYS.join(", "))));
        }
        let path = |k: &str| -> Result<Option<PathBuf>, (Value, String)> {
            match doc.get(k) {
                None | Some(Value::Null) => Ok(None),
                Some(Value::String(s)) if !s.is_empty() => Ok(Some(PathBuf::from(s))),
                Some(other) => Err(fail(format!("{k} must be a file path, not {other}"))),
            }
        };
        let plant = path("plant")?.ok_or_else(|| fail("no plant FMU".into()))?;
        let controller = path("controller")?.ok_or_else(|| fail("no controller FMU".into()))?;
        let cycle = path("cycle")?;
        let flag = |k: &str, default: bool| match doc.get(k) {
            None | Some(Value::Null) => Ok(default),
            Some(Value::Bool(b)) => Ok(*b),
            Some(other) => Err(fail(format!("{k} must be true or false, not {other}"))),
        };
        let window = match doc.get("window") {
            None | Some(Value::Null) => None,
            Some(Value::Array(a)) if a.len() == 2 => match (a[0].as_f64(), a[1].as_f64()) {
                (Some(t0), Some(t1)) if 0.0 <= t0 && t0 < t1 => Some((t0, t1)),
                _ => return Err(fail(format!("window {a:?}: need [T0, T1] with 0 <= T0 < T1"))),
            },
            Some(other) => return Err(fail(format!("window must be [T0, T1], not {other}"))),
        };
        let h = match doc.get("h") {
            None | Some(Value::Null) => cosim::STEP_S,
            Some(v) => match v.as_f64() {
                Some(h) if h > 0.0 && h.is_finite() => h,
                _ => return Err(fail(format!("h = {v}: need a step size > 0 s"))),
            },
        };
        let checkpoint_s = match doc.get("checkpoint_s") {
            None | Some(Value::Null) => None,
            Some(v) => match v.as_f64() {
                Some(t) if t.is_finite() => Some(t),
                _ => return Err(fail(format!("checkpoint_s = {v}: need a time in seconds"))),
            },
        };
        if let Some(t) = checkpoint_s {
            match window {
                None => return Err(fail(format!("checkpoint_s = {t}: a checkpoint needs a window"))),
                Some((t0, _)) if !(0.0..=t0).contains(&t) => {
                    return Err(fail(format!(
                        "checkpoint_s = {t} s: the checkpoint must lie in 0..{t0} s, before the window's start"
                    )))
                }
                _ => {}
            }
        }
        let tune_plant_values = values(&doc, "tune_plant_values").map_err(fail)?;
        let tune_controller_values = values(&doc, "tune_controller_values").map_err(fail)?;
        if checkpoint_s.is_none() && !(tune_plant_values.is_empty() && tune_controller_values.is_empty()) {
            return Err(fail("tune_plant_values / tune_controller_values need checkpoint_s".into()));
        }
        Ok(Request {
            checkpoint_s,
            tune_plant_values,
            tune_controller_values,
            state_dir: path("state_dir")?,
            id: id.clone(),
            plant,
            controller,
            cycle,
            window,
            jacobi: flag("jacobi", false)?,
            h,
            plant_values: values(&doc, "plant_values").map_err(fail)?,
            controller_values: values(&doc, "controller_values").map_err(fail)?,
            paper_event: flag("paper_event", true)?,
            fresh: flag("fresh", false)?,
        })
    }
}

/// The serialized states of both FMUs at a checkpoint.
#[derive(Clone)]
pub struct Checkpoint {
    /// The communication point's index (time `k h`).
    pub k: usize,
    pub plant: Vec<u8>,
    pub controller: Vec<u8>,
}

/// The instances, cycles, FMU hashes and checkpoints kept between requests.
#[derive(Default)]
pub struct Server {
    pairs: HashMap<(PathBuf, PathBuf), Cosim>,
    /// Cycle file (None: WLTC class 3b) -> the cycle and the SHA-256 of its samples.
    cycles: HashMap<Option<PathBuf>, (Cycle, String)>,
    /// FMU file -> (length, modification time, SHA-256).
    fmu_sha: HashMap<PathBuf, (u64, Option<std::time::SystemTime>, String)>,
    checkpoints: HashMap<String, Checkpoint>,
}

/// How a replayed request started.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    pub t_s: f64,
    pub key: String,
    /// "memory", "disk" or "computed".
    pub source: &'static str,
    pub warnings: Vec<String>,
}

/// What one request produced.
pub struct Outcome {
    pub result: SimResult,
    /// The instances were reused (fmi2Reset) rather than instantiated.
    pub reused: bool,
    /// Replayed from a checkpoint (None: run from t = 0).
    pub replay: Option<Replay>,
}

/// At most this many checkpoints are kept in memory (the oldest dropped).
const MAX_CHECKPOINTS: usize = 64;
/// Format of a checkpoint file's header line.
const STATE_FILE_FORMAT: &str = "dht-master-checkpoint-1";

fn sorted(values: &[(String, ParamValue)]) -> Vec<(String, ParamValue)> {
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

/// The variables of `values` that are not tunable parameters of `fmu`.
fn untunable(fmu: &host::Fmu, values: &[(String, ParamValue)]) -> Vec<String> {
    values
        .iter()
        .filter(|(n, _)| !fmu.variable(n).is_some_and(|v| v.causality == "parameter" && v.variability == "tunable"))
        .map(|(n, _)| n.clone())
        .collect()
}

impl Server {
    pub fn new() -> Server {
        Server::default()
    }

    fn cycle(&mut self, path: &Option<PathBuf>) -> Result<&Cycle, String> {
        Ok(&self.cycle_and_sha256(path)?.0)
    }

    /// The cycle and the SHA-256 of its samples (hashed once per file).
    fn cycle_and_sha256(&mut self, path: &Option<PathBuf>) -> Result<&(Cycle, String), String> {
        if !self.cycles.contains_key(path) {
            let c = load_cycle(path.as_deref())?;
            let sha = c.values_sha256();
            self.cycles.insert(path.clone(), (c, sha));
        }
        Ok(&self.cycles[path])
    }

    /// SHA-256 of an FMU file (computed again when its length or
    /// modification time changes).
    fn fmu_sha256(&mut self, path: &PathBuf) -> Result<String, String> {
        let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let stamp = (meta.len(), meta.modified().ok());
        if let Some((len, mtime, sha)) = self.fmu_sha.get(path) {
            if (*len, *mtime) == stamp {
                return Ok(sha.clone());
            }
        }
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let sha = crate::sha256::sha256_hex(&bytes);
        self.fmu_sha.insert(path.clone(), (stamp.0, stamp.1, sha.clone()));
        Ok(sha)
    }

    /// The key of a request's checkpoint and the FMUs' SHA-256s.
    fn checkpoint_key(&mut self, req: &Request, k: usize) -> Result<(String, String, String), String> {
        let (ps, cs) = (self.fmu_sha256(&req.plant)?, self.fmu_sha256(&req.controller)?);
        let cycle_sha = self.cycle_and_sha256(&req.cycle)?.1.clone();
        let doc = json!({
            "format": STATE_FILE_FORMAT,
            "plant_sha256": ps,
            "controller_sha256": cs,
            "plant_values": sorted(&req.plant_values),
            "controller_values": sorted(&req.controller_values),
            "cycle_values_sha256": cycle_sha,
            "jacobi": req.jacobi,
            "h_bits": req.h.to_bits(),
            "checkpoint_step": k,
        });
        Ok((crate::sha256::sha256_hex(doc.to_string().as_bytes()), ps, cs))
    }

    /// Co-simulate one request on cached instances (reset) or new ones;
    /// on an error the pair's instances are freed.
    pub fn simulate(&mut self, req: &Request) -> Result<Outcome, String> {
        let key = (req.plant.clone(), req.controller.clone());
        if req.fresh {
            self.pairs.remove(&key);
        }
        if req.checkpoint_s.is_some() {
            return self.replay(req);
        }
        let cycle = self.cycle(&req.cycle)?.clone();
        let t_stop = match req.window {
            Some((_, t1)) => t1 + req.h,
            None => cycle.t_end(),
        };
        let t_setup = Instant::now();
        let reused = self.pairs.contains_key(&key);
        let mut cs = match self.pairs.remove(&key) {
            Some(mut cs) => {
                cs.plant.reset().map_err(|e| format!("{}: fmi2Reset: {e}", req.plant.display()))?;
                cs.ctrl.reset().map_err(|e| format!("{}: fmi2Reset: {e}", req.controller.display()))?;
                cs
            }
            None => Cosim::new(&req.plant, &req.controller, false)?,
        };
        for (inst, vals) in [(&cs.plant, &req.plant_values), (&cs.ctrl, &req.controller_values)] {
            let fmu = inst.fmu();
            cosim::check_start_values(fmu.variables(), vals, fmu.model_identifier())?;
        }
        let opts = Options {
            h: req.h,
            plant_params: req.plant_values.clone(),
            controller_params: req.controller_values.clone(),
            jacobi: req.jacobi,
            ..Options::default()
        };
        let result = cosim::run_instances(&mut cs, &cycle, t_stop, &opts, t_setup)?;
        // kept only after a run that ended well (an instance after fmi2Error is freed)
        self.pairs.insert(key, cs);
        Ok(Outcome { result, reused, replay: None })
    }

    /// The pair's instances (taken out of the cache) and whether they were
    /// reused.
    fn instances(&mut self, req: &Request) -> Result<(Cosim, bool), String> {
        match self.pairs.remove(&(req.plant.clone(), req.controller.clone())) {
            Some(cs) => Ok((cs, true)),
            None => Ok((Cosim::new(&req.plant, &req.controller, false)?, false)),
        }
    }

    /// A request with `checkpoint_s`: restore the checkpoint's states (from
    /// memory, disk, or a prefix run now), set the tuned values, run to the
    /// window's end.
    fn replay(&mut self, req: &Request) -> Result<Outcome, String> {
        let (Some(t_cp), Some((t0, t1))) = (req.checkpoint_s, req.window) else {
            return Err("internal error: replay without a checkpoint".into());
        };
        let cycle = self.cycle(&req.cycle)?.clone();
        if t_cp > cycle.t_end() {
            return Err(format!("checkpoint_s = {t_cp} s lies after the end of the cycle ({} s)", cycle.t_end()));
        }
        let h = req.h;
        let k = cosim::step_count(t_cp, h);
        let n = cosim::step_count(t1 + h, h);
        if k as f64 * h > t0 + 1e-9 {
            return Err(format!(
                "checkpoint_s = {t_cp} s: its communication point {} s lies after the window's start {t0} s",
                k as f64 * h
            ));
        }
        let t_setup = Instant::now();
        let (mut cs, reused) = self.instances(req)?;
        for (inst, vals, tune) in [
            (&cs.plant, &req.plant_values, &req.tune_plant_values),
            (&cs.ctrl, &req.controller_values, &req.tune_controller_values),
        ] {
            let fmu = inst.fmu();
            cosim::check_start_values(fmu.variables(), vals, fmu.model_identifier())?;
            cosim::check_start_values(fmu.variables(), tune, fmu.model_identifier())?;
            let bad = untunable(fmu, tune);
            if !bad.is_empty() {
                return Err(format!(
                    "{}: {} not tunable: such a task runs from t = 0 (without checkpoint_s)",
                    fmu.model_identifier(),
                    bad.join(", ")
                ));
            }
        }
        let (ckey, plant_sha, ctrl_sha) = self.checkpoint_key(req, k)?;
        let mut warnings = Vec::new();
        // the stop time of the prefix's initialization, kept in the states
        let t_stop_states = cycle.t_end() + h;
        let opts = Options {
            h,
            plant_params: req.plant_values.clone(),
            controller_params: req.controller_values.clone(),
            jacobi: req.jacobi,
            ..Options::default()
        };
        let mut source = "memory";
        let mut cp = self.checkpoints.get(&ckey).cloned();
        if cp.is_none() {
            if let Some(dir) = &req.state_dir {
                match read_state_file(dir, &ckey, &plant_sha, &ctrl_sha, k) {
                    Ok(Some(c)) => {
                        cp = Some(c);
                        source = "disk";
                    }
                    Ok(None) => {}
                    Err(w) => warnings.push(w),
                }
            }
        }
        let mut restored = false;
        if let Some(c) = &cp {
            match restore(&mut cs, c) {
                Ok(()) => restored = true,
                Err(e) => {
                    warnings.push(format!("checkpoint {ckey}: the FMUs refused its state ({e}); recomputed"));
                    self.checkpoints.remove(&ckey);
                }
            }
        }
        if !restored {
            source = "computed";
            // on an error the instances are dropped (freed)
            let c = prefix(&mut cs, &cycle, k, t_stop_states, &opts)?;
            if let Some(dir) = &req.state_dir {
                if let Err(e) = write_state_file(dir, &ckey, &plant_sha, &ctrl_sha, &c) {
                    warnings.push(format!("checkpoint {ckey}: not written to {}: {e}", dir.display()));
                }
            }
            restore(&mut cs, &c)?;
            if self.checkpoints.len() >= MAX_CHECKPOINTS {
                self.checkpoints.clear();
            }
            self.checkpoints.insert(ckey.clone(), c);
        } else if source == "disk" {
            if self.checkpoints.len() >= MAX_CHECKPOINTS {
                self.checkpoints.clear();
            }
            self.checkpoints.insert(ckey.clone(), cp.expect("restored"));
        }
        cosim::set_start_values(&mut cs.plant, &req.tune_plant_values)?;
        cosim::set_start_values(&mut cs.ctrl, &req.tune_controller_values)?;
        let mut all_plant = req.plant_values.clone();
        all_plant.extend(req.tune_plant_values.iter().cloned());
        let (rl, src) = cosim::resolve_road_load(cs.plant.fmu(), &all_plant);
        cs.wiring.road_load = rl;
        cs.wiring.road_load_source = src;
        let setup_s = t_setup.elapsed().as_secs_f64();
        let result = run_from(&mut cs, &cycle, k, n, &opts, setup_s)?;
        self.pairs.insert((req.plant.clone(), req.controller.clone()), cs);
        Ok(Outcome { result, reused, replay: Some(Replay { t_s: k as f64 * h, key: ckey, source, warnings }) })
    }

    /// The reply to one request line.
    pub fn handle(&mut self, line: &str) -> Value {
        let req = match Request::parse(line) {
            Ok(r) => r,
            Err((id, message)) => return json!({"id": id, "status": "failed", "message": message}),
        };
        let id = req.id.clone();
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.reply(&req)));
        match run {
            Ok(Ok(v)) => v,
            Ok(Err(message)) => json!({"id": id, "status": "failed", "message": message}),
            Err(_) => {
                self.pairs.clear();
                json!({"id": id, "status": "failed", "message": "internal error in dht-master serve (panic); instances \
                    freed"})
            }
        }
    }

    fn reply(&mut self, req: &Request) -> Result<Value, String> {
        let out = self.simulate(req)?;
        let res = &out.result;
        let cycle = self.cycle(&req.cycle)?;
        let mut m = evaluate(
            &res.record,
            res.h,
            &res.wiring.road_load,
            Some((&cycle.time_s, &cycle.speed_kmh)),
            req.window,
            Some(PAPER_EVENT_TIME_S),
        )?;
        if !req.paper_event {
            m.paper_event = None;
        }
        let mut warnings = res.wiring.warnings.clone();
        let mut doc = json!({
            "id": req.id,
            "status": "ok",
            "metrics": serde_json::to_value(&m).map_err(|e| e.to_string())?,
            "engine_stalls": engine_stalls(res, req.window),
            "cosim_s": res.elapsed_s,
            "setup_s": res.setup_s,
            "reused": out.reused,
            "start": if out.replay.is_some() { "checkpoint" } else { "t0" },
        });
        if let Some(r) = &out.replay {
            warnings.extend(r.warnings.iter().cloned());
            doc["checkpoint"] = json!({"t_s": r.t_s, "key": r.key, "source": r.source});
        }
        doc["warnings"] = json!(warnings);
        Ok(doc)
    }
}

/// Restore both FMUs' states from a checkpoint (fmi2DeSerializeFMUstate,
/// fmi2SetFMUstate, fmi2FreeFMUstate).
fn restore(cs: &mut Cosim, c: &Checkpoint) -> Result<(), String> {
    for (inst, bytes) in [(&mut cs.plant, &c.plant), (&mut cs.ctrl, &c.controller)] {
        let name = inst.fmu().model_identifier().to_string();
        let st = inst.deserialize_fmu_state(bytes).map_err(|e| format!("{name}: {e}"))?;
        let r = inst.set_fmu_state(&st).map_err(|e| format!("{name}: {e}"));
        let _ = inst.free_fmu_state(st);
        r?;
    }
    Ok(())
}

/// Run the prefix 0..k of a checkpoint on reset instances and serialize
/// both FMUs' states at the communication point k.
fn prefix(cs: &mut Cosim, cycle: &Cycle, k: usize, t_stop: f64, opts: &Options) -> Result<Checkpoint, String> {
    cs.plant.reset().map_err(|e| format!("fmi2Reset: {e}"))?;
    cs.ctrl.reset().map_err(|e| format!("fmi2Reset: {e}"))?;
    cs.initialize(t_stop, opts)?;
    let h = opts.h;
    let times = cosim::communication_points(k, h);
    let record_times = cosim::nominal_times(k, h);
    let (mr, mi) = cs.row_widths();
    const CHUNK: usize = 1024;
    let (mut reals, mut ints) = (Vec::with_capacity(CHUNK * mr), Vec::with_capacity(CHUNK * mi));
    for j in 0..k {
        if j % CHUNK == 0 {
            reals.clear();
            ints.clear();
        }
        let t = record_times[j];
        if opts.jacobi {
            cs.step_jacobi(times[j], h, cycle.v_target(t), &mut reals, &mut ints)?;
        } else {
            cs.step(times[j], h, cycle.v_target(t), &mut reals, &mut ints)?;
        }
    }
    let mut out = Checkpoint { k, plant: Vec::new(), controller: Vec::new() };
    for (inst, slot) in [(&mut cs.plant, &mut out.plant), (&mut cs.ctrl, &mut out.controller)] {
        let name = inst.fmu().model_identifier().to_string();
        let st = inst.get_fmu_state().map_err(|e| format!("{name}: {e}"))?;
        let r = inst.serialize_fmu_state(&st).map_err(|e| format!("{name}: {e}"));
        let _ = inst.free_fmu_state(st);
        *slot = r?;
    }
    Ok(out)
}

/// Steps k..n of a run on restored instances (the communication points
/// accumulated from 0 as in a run from t = 0), recorded and terminated.
fn run_from(
    cs: &mut Cosim,
    cycle: &Cycle,
    k: usize,
    n: usize,
    opts: &Options,
    setup_s: f64,
) -> Result<SimResult, String> {
    let h = opts.h;
    let times = cosim::communication_points(n, h);
    let record_times: Vec<f64> = cosim::nominal_times(n, h).split_off(k);
    let vt: Vec<f64> = record_times.iter().map(|&t| cycle.v_target(t)).collect();
    let (mr, mi) = cs.row_widths();
    let m = n - k;
    let (mut reals, mut ints) = (Vec::with_capacity(m * mr), Vec::with_capacity(m * mi));
    let t0 = Instant::now();
    for j in 0..m {
        if opts.jacobi {
            cs.step_jacobi(times[k + j], h, vt[j], &mut reals, &mut ints)?;
        } else {
            cs.step(times[k + j], h, vt[j], &mut reals, &mut ints)?;
        }
    }
    let elapsed_s = t0.elapsed().as_secs_f64();
    cs.reorder(&mut reals, &mut ints);
    for e in cs.terminate() {
        eprintln!("dht-master: warning: fmi2Terminate failed: {e}");
    }
    let (real_names, int_names) = cs.record_names();
    Ok(SimResult {
        record: cosim::Record { time: record_times, v_target: vt, real_names, int_names, reals, ints },
        h,
        plant_path: cs.plant_path.display().to_string(),
        controller_path: cs.controller_path.display().to_string(),
        controller_name: cs.controller_path.file_stem().and_then(|s| s.to_str()).unwrap_or("controller").to_string(),
        wiring: cs.wiring.clone(),
        elapsed_s,
        setup_s,
        ctrl_step_ns: Vec::new(),
    })
}

fn state_file(dir: &std::path::Path, key: &str) -> PathBuf {
    dir.join(format!("{key}.fmustate"))
}

/// A checkpoint file: one JSON header line (format, key, the FMUs'
/// SHA-256s, the step, each state's length and SHA-256), then the plant's
/// and the controller's serialized states. Written to a temporary file and
/// renamed (workers may write the same key at once).
fn write_state_file(
    dir: &std::path::Path,
    key: &str,
    plant_sha: &str,
    ctrl_sha: &str,
    c: &Checkpoint,
) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let header = json!({
        "format": STATE_FILE_FORMAT,
        "key": key,
        "plant_sha256": plant_sha,
        "controller_sha256": ctrl_sha,
        "checkpoint_step": c.k,
        "plant_len": c.plant.len(),
        "controller_len": c.controller.len(),
        "plant_state_sha256": crate::sha256::sha256_hex(&c.plant),
        "controller_state_sha256": crate::sha256::sha256_hex(&c.controller),
    });
    let mut bytes = header.to_string().into_bytes();
    bytes.push(b'\n');
    bytes.extend_from_slice(&c.plant);
    bytes.extend_from_slice(&c.controller);
    let tmp = dir.join(format!(".{key}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, &bytes)?;
    std::fs::rename(&tmp, state_file(dir, key))
}

/// The checkpoint of a file written by [`write_state_file`]; Ok(None) when
/// there is none, Err(warning) when it does not match (it is recomputed).
fn read_state_file(
    dir: &std::path::Path,
    key: &str,
    plant_sha: &str,
    ctrl_sha: &str,
    k: usize,
) -> Result<Option<Checkpoint>, String> {
    let path = state_file(dir, key);
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("checkpoint file {}: {e}; recomputed", path.display())),
    };
    let bad = |why: &str| format!("checkpoint file {}: {why}; recomputed", path.display());
    let nl = bytes.iter().position(|&b| b == b'\n').ok_or_else(|| bad("no header line"))?;
    let h: Value = serde_json::from_slice(&bytes[..nl]).map_err(|_| bad("the header is not JSON"))?;
    let s = |k: &str| h.get(k).and_then(Value::as_str).unwrap_or("");
    let u = |k: &str| h.get(k).and_then(Value::as_u64).map(|x| x as usize);
    if s("format") != STATE_FILE_FORMAT || s("key") != key || u("checkpoint_step") != Some(k) {
        return Err(bad("written for another checkpoint"));
    }
    if s("plant_sha256") != plant_sha || s("controller_sha256") != ctrl_sha {
        return Err(bad("written by other FMU files (SHA-256 differs)"));
    }
    let (lp, lc) = (u("plant_len").unwrap_or(usize::MAX), u("controller_len").unwrap_or(usize::MAX));
    let body = &bytes[nl + 1..];
    if lp.checked_add(lc) != Some(body.len()) {
        return Err(bad("truncated or too long"));
    }
    let (p, c) = body.split_at(lp);
    if crate::sha256::sha256_hex(p) != s("plant_state_sha256")
        || crate::sha256::sha256_hex(c) != s("controller_state_sha256")
    {
        return Err(bad("its content does not match its SHA-256 (corrupt)"));
    }
    Ok(Some(Checkpoint { k, plant: p.to_vec(), controller: c.to_vec() }))
}

/// Stalls counted by the plant's `n_stall` over the window (the whole run
/// without one); None when the plant has no such output.
pub fn engine_stalls(res: &SimResult, window: Option<(f64, f64)>) -> Option<i64> {
    let r = &res.record;
    let (first, last) = match window {
        Some((a, b)) => r.window_rows(a, b)?,
        None if r.is_empty() => return None,
        None => (0, r.len() - 1),
    };
    Some(i64::from(r.int_at("n_stall", last)?) - i64::from(r.int_at("n_stall", first)?))
}

/// Serve requests from `input` until its end, replies to `output`.
pub fn serve(input: impl BufRead, mut output: impl Write) -> std::io::Result<()> {
    let mut server = Server::new();
    for line in input.lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let reply = server.handle(&line);
        serde_json::to_writer(&mut output, &reply).map_err(std::io::Error::other)?;
        output.write_all(b"\n")?;
        output.flush()?;
    }
    Ok(())
}

/// `dht-master serve` on stdin/stdout.
pub fn serve_stdio() -> std::io::Result<()> {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    serve(stdin.lock(), stdout.lock())
}
