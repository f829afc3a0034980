//! Shared pieces of the conformance tests (random_calls, rollback,
//! many_instances, determinism, comm_step): loading the five FMUs with
//! their variable tables (including min/max, from the archive's
//! modelDescription.xml as host reads it), a seeded PRNG, the plant's open-loop excitation
//! and a plant + controller co-simulation wired by name (docs/interface.md).

#![allow(dead_code)]

use eval::cycle::{load_wltc, Cycle};
use host::{packaged_fmu_of, workspace_cdylib, BaseType, FmiVersion, Fmu, Instance, ScalarVariable};
use std::sync::{Arc, Mutex, OnceLock};

pub const PASSTHROUGH: &str = "DhtPassthrough";
pub const PLANT: &str = "DhtPlant";
pub const COORDINATED: &str = "DhtCoordinatedController";
pub const BASELINE: &str = "DhtBaselineController";
pub const CYCLE: &str = "DhtDriveCycle";
pub const CONTROLLERS: [&str; 2] = [COORDINATED, BASELINE];
pub const ALL: [&str; 5] = [PASSTHROUGH, PLANT, COORDINATED, BASELINE, CYCLE];

/// GUID of DhtPassthrough (tests/passthrough-fmu/src/lib.rs).
pub const PASSTHROUGH_GUID: &str = "{5d3c7f0e-2a61-4b8e-9f14-0c6e8a2b7d51}";

// Type and causality as the tests read them from modelDescription.xml:
// declared here on purpose, not taken from fmi_layer, so that the conformance
// tests judge the exporter from the outside (a deliberate oracle copy).

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
    Other,
}

/// One ScalarVariable with what the shadow model of the tests needs.
#[derive(Debug, Clone)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: Ty,
    pub causality: Causality,
    /// variability="fixed" (settable only before initialization ends).
    pub fixed: bool,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub start: Option<f64>,
}

/// The variables of a model description (as host reads it) with the
/// numbers the shadow model of the tests needs: type, causality,
/// variability, min, max and numeric start.
pub fn vars_of(vars: &[ScalarVariable]) -> Vec<Var> {
    let num = |s: &Option<String>| {
        s.as_deref().and_then(|v| match v {
            "true" => Some(1.0),
            "false" => Some(0.0),
            _ => v.parse::<f64>().ok(),
        })
    };
    vars.iter()
        .map(|v| Var {
            name: v.name.clone(),
            vr: v.vr,
            ty: match v.base_type {
                BaseType::Real => Ty::Real,
                BaseType::Integer | BaseType::Enumeration => Ty::Integer,
                BaseType::Boolean => Ty::Boolean,
                BaseType::String => Ty::String,
            },
            causality: match v.causality.as_str() {
                "parameter" => Causality::Parameter,
                "input" => Causality::Input,
                "output" => Causality::Output,
                "local" => Causality::Local,
                _ => Causality::Other,
            },
            fixed: v.variability == "fixed",
            min: num(&v.min),
            max: num(&v.max),
            start: num(&v.start),
        })
        .collect()
}

/// The variable table of DhtPassthrough (tests/passthrough-fmu/src/lib.rs),
/// which is loaded as a bare library without modelDescription.xml.
fn passthrough_vars() -> Vec<Var> {
    let v = |name: &str, vr, ty, causality, fixed, min, max, start| Var {
        name: name.into(),
        vr,
        ty,
        causality,
        fixed,
        min,
        max,
        start,
    };
    use Causality::*;
    vec![
        v("k", 1, Ty::Real, Parameter, true, Some(-10.0), Some(10.0), Some(1.0)),
        v("debug_panic_at_step", 2, Ty::Integer, Parameter, true, Some(0.0), None, Some(0.0)),
        v("debug_fail_at_step", 3, Ty::Integer, Parameter, true, Some(0.0), None, Some(0.0)),
        v("u1", 10, Ty::Real, Input, false, None, None, Some(0.0)),
        v("u2", 11, Ty::Real, Input, false, None, None, Some(0.0)),
        v("u3", 12, Ty::Real, Input, false, None, None, Some(0.0)),
        v("i_in", 13, Ty::Integer, Input, false, Some(-1000.0), Some(1000.0), Some(0.0)),
        v("b_in", 14, Ty::Boolean, Input, false, None, None, Some(0.0)),
        v("y1", 20, Ty::Real, Output, false, None, None, None),
        v("y2", 21, Ty::Real, Output, false, None, None, None),
        v("y3", 22, Ty::Real, Output, false, None, None, None),
        v("y_k", 23, Ty::Real, Output, false, None, None, None),
        v("i_out", 24, Ty::Integer, Output, false, None, None, None),
        v("b_out", 25, Ty::Boolean, Output, false, None, None, None),
        v("x_int", 26, Ty::Real, Output, false, None, None, None),
        v("t_end", 27, Ty::Real, Output, false, None, None, None),
        v("n_steps", 28, Ty::Integer, Output, false, None, None, None),
        v("u_sum", 30, Ty::Real, Local, false, None, None, None),
    ]
}

/// Both interfaces the conformance tests run over (each test body once per
/// version: the same calls through host's FMI 2.0 or FMI 3.0 functions).
pub const VERSIONS: [FmiVersion; 2] = [FmiVersion::V2, FmiVersion::V3];

/// A loaded FMU with its GUID and variables.
pub struct Loaded {
    pub id: &'static str,
    /// The interface it was loaded through.
    pub version: FmiVersion,
    pub fmu: Arc<Fmu>,
    pub guid: String,
    pub vars: Vec<Var>,
}

impl Loaded {
    pub fn instantiate(&self, name: &str) -> Instance {
        self.fmu.instantiate_with(name, &self.guid, false).expect("instantiate")
    }

    pub fn var(&self, name: &str) -> &Var {
        self.vars.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{} has no variable {name}", self.id))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

    pub fn outputs(&self, ty: Ty) -> Vec<u32> {
        self.vars.iter().filter(|v| v.ty == ty && v.causality == Causality::Output).map(|v| v.vr).collect()
    }

    pub fn is_controller(&self) -> bool {
        CONTROLLERS.contains(&self.id)
    }
}

/// Load one of the five FMUs through FMI 2.0 (see [`load_as`]).
pub fn load(id: &'static str) -> Arc<Loaded> {
    load_as(id, FmiVersion::V2)
}

/// Load one of the five FMUs through the FMI `version` interface (once per
/// process and version): the pass-through FMU as the workspace cdylib
/// (through its FMI 2.0 or 3.0 functions), the others as dist/<id>.fmu or dist/fmi3/<id>.fmu
/// (packaged on demand).
pub fn load_as(id: &'static str, version: FmiVersion) -> Arc<Loaded> {
    static CACHE: Mutex<Vec<Arc<Loaded>>> = Mutex::new(Vec::new());
    // Serialize the loading: packaging runs at most once.
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(l) = cache.iter().find(|l| l.id == id && l.version == version) {
        return Arc::clone(l);
    }
    let loaded = if id == PASSTHROUGH {
        let so = workspace_cdylib("tests-passthrough-fmu", "tests_passthrough_fmu");
        let fmu = Fmu::load_library(so, version).expect("load the pass-through FMU");
        let mut vars = passthrough_vars();
        if version == FmiVersion::V3 {
            // FMI 3.0's independent variable, at the layer's value reference 0
            vars.insert(
                0,
                Var {
                    name: "time".into(),
                    vr: 0,
                    ty: Ty::Real,
                    causality: Causality::Other,
                    fixed: false,
                    min: None,
                    max: None,
                    start: None,
                },
            );
        }
        Loaded { id, version, fmu, guid: PASSTHROUGH_GUID.into(), vars }
    } else {
        let path = packaged_fmu_of(id, version);
        let fmu = Fmu::load(&path).unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
        assert_eq!(fmu.fmi_version(), version, "{}", path.display());
        let guid = fmu.guid().expect("GUID").to_string();
        let vars = vars_of(fmu.variables());
        Loaded { id, version, fmu, guid, vars }
    };
    let l = Arc::new(loaded);
    cache.push(Arc::clone(&l));
    l
}

/// splitmix64: small, seeded, reproducible.
#[derive(Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x6a09_e667_f3bc_c909)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (((self.next_u64() >> 11) as u128 * n as u128) >> 53) as usize
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

/// Environment variable as a number, or `default`.
pub fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok()).unwrap_or(default)
}

// ---------------------------------------------------------------------------
// Plant excitation

/// Plant inputs of the open-loop excitation at time `t` [s], piecewise
/// constant on a 20 ms grid: rolling off at 20 km/h in gear 1, the TM
/// ramps its torque up and down, the clutch gets a pressure pulse (slip,
/// the engine cranks), ignition is enabled (the engine fires), then full
/// pressure locks the clutch and the engine delivers torque, then a fuel
/// cut and a brake pulse.
pub struct PlantInputs {
    pub t_eng_req: f64,
    pub ign: bool,
    pub t_isg_req: f64,
    pub t_tm_req: f64,
    pub p_clutch_cmd: f64,
    pub sync_cmd: i32,
    pub t_brake_req: f64,
}

pub fn plant_excitation(t: f64, p_max: f64) -> PlantInputs {
    let tg = (t / 0.02 + 1e-9).floor() * 0.02;
    let ramp = |a: f64, b: f64| ((tg - a) / (b - a)).clamp(0.0, 1.0);
    let t_tm = 150.0 * ramp(0.0, 2.0) - 120.0 * ramp(7.0, 9.0);
    let p = if (2.0..2.6).contains(&tg) {
        0.25 * p_max
    } else if (2.6..4.0).contains(&tg) {
        0.12 * p_max
    } else if (4.0..7.5).contains(&tg) {
        p_max
    } else {
        0.0
    };
    PlantInputs {
        t_eng_req: if (3.0..7.5).contains(&tg) { 60.0 } else { 0.0 },
        ign: (2.0..7.5).contains(&tg),
        t_isg_req: if (2.0..2.4).contains(&tg) { 40.0 } else { 0.0 },
        t_tm_req: t_tm,
        p_clutch_cmd: p,
        sync_cmd: 1,
        t_brake_req: if (8.5..9.5).contains(&tg) { 600.0 } else { 0.0 },
    }
}

/// A plant instance driven by [`plant_excitation`].
pub struct OpenLoopPlant {
    pub inst: Instance,
    u_real: [u32; 5],
    ign: u32,
    sync: u32,
    p_max: f64,
    y_real: Vec<u32>,
    y_int: Vec<u32>,
}

impl OpenLoopPlant {
    pub fn new(l: &Loaded, name: &str) -> OpenLoopPlant {
        let mut inst = l.instantiate(name);
        inst.set_real(&[l.vr("v_start")], &[20.0 / 3.6]).unwrap();
        inst.initialize(0.0, None).unwrap();
        OpenLoopPlant {
            inst,
            u_real: ["T_eng_req", "T_isg_req", "T_tm_req", "p_clutch_cmd", "T_brake_req"].map(|n| l.vr(n)),
            ign: l.vr("ign_enable"),
            sync: l.vr("sync_cmd"),
            p_max: l.var("p_clutch_max").start.unwrap(),
            y_real: l.outputs(Ty::Real),
            y_int: l.outputs(Ty::Integer),
        }
    }

    /// Set the inputs for time `t` and step by `h`.
    pub fn step(&mut self, t: f64, h: f64) {
        let u = plant_excitation(t, self.p_max);
        self.inst
            .set_real(&self.u_real, &[u.t_eng_req, u.t_isg_req, u.t_tm_req, u.p_clutch_cmd, u.t_brake_req])
            .unwrap();
        self.inst.set_boolean(&[self.ign], &[u.ign]).unwrap();
        self.inst.set_integer(&[self.sync], &[u.sync_cmd]).unwrap();
        self.inst.do_step(t, h).unwrap();
    }

    /// All outputs as bit patterns (Reals, then Integers).
    pub fn outputs(&mut self) -> Vec<u64> {
        let mut r = vec![0.0; self.y_real.len()];
        let mut i = vec![0; self.y_int.len()];
        self.inst.get_real(&self.y_real, &mut r).unwrap();
        self.inst.get_integer(&self.y_int, &mut i).unwrap();
        r.iter().map(|x| x.to_bits()).chain(i.iter().map(|&x| x as u64)).collect()
    }

    pub fn real(&mut self, l: &Loaded, name: &str) -> f64 {
        self.inst.real(l.vr(name)).unwrap()
    }
}

// ---------------------------------------------------------------------------
// Cycle and co-simulation

/// WLTC class 3b (data/wltc_class3b.csv, checked), read once.
pub fn wltc() -> &'static Cycle {
    static CYCLE: OnceLock<Cycle> = OnceLock::new();
    CYCLE.get_or_init(|| load_wltc(None).expect("WLTC class 3b"))
}

/// Target speed [m/s] of the cycle at `t` [s], linearly interpolated.
pub fn v_target(t: f64) -> f64 {
    wltc().v_target(t)
}

/// Connections of one type: (from VR, to VR).
#[derive(Clone, Default)]
struct Links {
    real: (Vec<u32>, Vec<u32>),
    int: (Vec<u32>, Vec<u32>),
    boolean: (Vec<u32>, Vec<u32>),
}

/// The connections by name (host's rule) from `from` to `to`.
fn link(from: &Loaded, to: &Loaded) -> Links {
    let mut l = Links::default();
    let inputs = host::connect_by_name(from.fmu.variables(), to.fmu.variables())
        .unwrap_or_else(|e| panic!("{} -> {}: {e}", from.id, to.id));
    for i in inputs {
        let Some(src) = i.source_vr else { continue };
        let pair = match i.base_type {
            BaseType::Real => &mut l.real,
            BaseType::Integer => &mut l.int,
            _ => &mut l.boolean,
        };
        pair.0.push(src);
        pair.1.push(i.vr);
    }
    l
}

fn transfer(a: &mut Instance, b: &mut Instance, l: &Links, buf: &mut (Vec<f64>, Vec<i32>, Vec<bool>)) {
    buf.0.resize(l.real.0.len(), 0.0);
    buf.1.resize(l.int.0.len(), 0);
    buf.2.resize(l.boolean.0.len(), false);
    a.get_real(&l.real.0, &mut buf.0).unwrap();
    a.get_integer(&l.int.0, &mut buf.1).unwrap();
    a.get_boolean(&l.boolean.0, &mut buf.2).unwrap();
    b.set_real(&l.real.1, &buf.0).unwrap();
    b.set_integer(&l.int.1, &buf.1).unwrap();
    b.set_boolean(&l.boolean.1, &buf.2).unwrap();
}

/// Plant + controller at a 10 ms communication step, in the order of
/// docs/interface.md; the master feeds `v_target` from the WLTC.
pub struct CoSim {
    pub plant: Instance,
    pub ctrl: Instance,
    p2c: Links,
    c2p: Links,
    v_target: u32,
    rec_plant: (Vec<u32>, Vec<u32>, Vec<u32>),
    rec_ctrl: (Vec<u32>, Vec<u32>, Vec<u32>),
    buf: (Vec<f64>, Vec<i32>, Vec<bool>),
    pub t: f64,
    pub h: f64,
}

fn outputs_of(l: &Loaded) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    (l.outputs(Ty::Real), l.outputs(Ty::Integer), l.outputs(Ty::Boolean))
}

impl CoSim {
    /// Both instances initialized at `t0` = 0 with the vehicle at rest.
    pub fn new(plant: &Loaded, ctrl: &Loaded, name: &str) -> CoSim {
        let mut p = plant.instantiate(&format!("{name}-plant"));
        let mut c = ctrl.instantiate(&format!("{name}-ctrl"));
        p.initialize(0.0, None).unwrap();
        c.initialize(0.0, None).unwrap();
        let p2c = link(plant, ctrl);
        let c2p = link(ctrl, plant);
        assert!(p2c.real.0.len() >= 7 && c2p.real.0.len() >= 5, "too few connections by name");
        CoSim {
            plant: p,
            ctrl: c,
            p2c,
            c2p,
            v_target: ctrl.vr("v_target"),
            rec_plant: outputs_of(plant),
            rec_ctrl: outputs_of(ctrl),
            buf: Default::default(),
            t: 0.0,
            h: 0.01,
        }
    }

    /// One communication step (plant outputs -> controller -> plant).
    pub fn step(&mut self) {
        let (t, h) = (self.t, self.h);
        transfer(&mut self.plant, &mut self.ctrl, &self.p2c, &mut self.buf);
        self.ctrl.set_real(&[self.v_target], &[v_target(t)]).unwrap();
        self.ctrl.do_step(t, h).unwrap();
        transfer(&mut self.ctrl, &mut self.plant, &self.c2p, &mut self.buf);
        self.plant.do_step(t, h).unwrap();
        self.t = t + h;
    }

    /// Every output of both instances as bits.
    pub fn record(&mut self) -> Vec<u64> {
        let mut out = Vec::new();
        for (inst, rec) in [(&mut self.plant, &self.rec_plant), (&mut self.ctrl, &self.rec_ctrl)] {
            let mut r = vec![0.0; rec.0.len()];
            let mut i = vec![0; rec.1.len()];
            let mut b = vec![false; rec.2.len()];
            inst.get_real(&rec.0, &mut r).unwrap();
            inst.get_integer(&rec.1, &mut i).unwrap();
            inst.get_boolean(&rec.2, &mut b).unwrap();
            out.extend(r.iter().map(|x| x.to_bits()));
            out.extend(i.iter().map(|&x| x as u32 as u64));
            out.extend(b.iter().map(|&x| x as u64));
        }
        out
    }

    /// Step `n` times and return one hash of the record per step.
    pub fn run_hashed(&mut self, n: usize) -> Vec<u64> {
        (0..n)
            .map(|_| {
                self.step();
                hash(&self.record())
            })
            .collect()
    }
}

/// FNV-1a over the words (a digest of a record, for comparing long runs).
pub fn hash(words: &[u64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for w in words {
        for b in w.to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// Index of the first element where two traces differ.
pub fn first_difference<T: PartialEq>(a: &[T], b: &[T]) -> Option<usize> {
    a.iter().zip(b).position(|(x, y)| x != y).or(if a.len() == b.len() { None } else { Some(a.len().min(b.len())) })
}

/// Two `#[test]`s running one body over both interfaces: `abi_tests! {
/// name_fmi2, name_fmi3 => body(args); }` calls `body(args,
/// FmiVersion::V2)` and `body(args, FmiVersion::V3)`.
#[macro_export]
macro_rules! abi_tests {
    ($($fmi2:ident, $fmi3:ident => $body:ident($($arg:expr),* $(,)?);)*) => {
        $(
            #[test]
            fn $fmi2() {
                $body($($arg,)* host::FmiVersion::V2)
            }

            #[test]
            fn $fmi3() {
                $body($($arg,)* host::FmiVersion::V3)
            }
        )*
    };
}

/// The name of the FMI 2.0 function `f2` in FMI 3.0 (fmi2GetReal is
/// fmi3GetFloat64, fmi2GetInteger fmi3GetInt32, fmi2GetFMUstate
/// fmi3GetFMUState, fmi2DeSerializeFMUstate fmi3DeserializeFMUState, ...).
pub fn fmi3_name(f2: &str) -> String {
    match f2 {
        "fmi2GetReal" => "fmi3GetFloat64".into(),
        "fmi2SetReal" => "fmi3SetFloat64".into(),
        "fmi2GetInteger" => "fmi3GetInt32".into(),
        "fmi2SetInteger" => "fmi3SetInt32".into(),
        "fmi2DeSerializeFMUstate" => "fmi3DeserializeFMUState".into(),
        _ => f2.replacen("fmi2", "fmi3", 1).replace("FMUstate", "FMUState"),
    }
}
