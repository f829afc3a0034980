//! The packaged plant and coordinated controller through an importer that
//! is not ours: the `fmi` crate (rust-fmi project, crates.io) unzips the
//! archives, parses modelDescription.xml with its own schema reader, loads
//! the binaries and calls them through its own bindings, once through its
//! FMI 2.0 import (`dist/*.fmu`) and once through its FMI 3.0 import
//! (`dist/fmi3/*.fmu`: fmi3InstantiateCoSimulation, fmi3GetFloat64,
//! fmi3DoStep...), one test body over both. The two FMUs are connected by
//! name from that crate's variable list (docs/interface.md), run over the
//! first 60 s of WLTC class 3b at 10 ms in both exchange orders
//! (Gauss-Seidel: controller, then plant with the fresh commands; Jacobi:
//! both on the values of the last step), with the communication points
//! accumulated as t += h, and every output is compared with the same run
//! of `dht-master` (the project's own host, `host`, through the same
//! FMI version, under the same schedule): every value identical bit for
//! bit.
//!
//! The FMI 3.0 run reads a copy of each archive whose `<Float64>` variables
//! carry no `unit`, `displayUnit`, `quantity`, `nominal`, `unbounded` or
//! `relativeQuantity` attribute and whose `<Enumeration>` variables are
//! written `<Int64>`: fmi-schema 0.7.0 (the `fmi` crate's schema reader)
//! declares none of these attributes of the FMI 3.0 standard's Float64
//! variable and has no Enumeration variable, and parses strictly, so it
//! refuses the shipped modelDescription ("UnknownField { name:
//! \"FmiFloat64\", field: \"unit\" }"). An Enumeration is read and written
//! with fmi3GetInt64 / fmi3SetInt64, as the Int64 of the copy is, so the
//! crate's calls are those the standard prescribes for the archive. The
//! binary, the instantiation token, the value references and the
//! ModelStructure of the copy are those of the archive.
//!
//! Building the `fmi` crate needs libclang (Debian: libclang-dev), for the
//! bindings of its `fmi-sys` dependency.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::schema::{AbstractVariableTrait, Causality as Causality3, Variable};
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model, GetSet as _};
use fmi::traits::FmiImport;
use host::{packaged_fmu_of, FmiVersion};
use master::cosim::{communication_points, nominal_times, simulate, step_count, Options, STEP_S, V_TARGET};
use master::cycle::load_wltc;

const T_STOP: f64 = 60.0;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Ty {
    Real,
    Integer,
    Boolean,
    /// FMI 3.0: an Enumeration (fmi3GetInt64), exchanged as the Integer of FMI 2.0.
    Int64,
}

/// What the test calls on an instance of the fmi crate, FMI 2.0 or 3.0
/// (the crate's own functions of each version).
trait Io {
    fn get(&mut self, vr: u32, t: Ty) -> Result<f64, String>;
    fn set(&mut self, vr: u32, t: Ty, x: f64) -> Result<(), String>;
    fn step(&mut self, t: f64, h: f64) -> Result<(), String>;
    fn terminate(&mut self) -> Result<(), String>;
}

impl Io for fmi::fmi2::instance::InstanceCS {
    fn get(&mut self, vr: u32, t: Ty) -> Result<f64, String> {
        let e = |e: fmi::fmi2::Fmi2Error| e.to_string();
        Ok(match t {
            Ty::Real => {
                let mut v = [0.0];
                self.get_real(&[vr], &mut v).map_err(e)?;
                v[0]
            }
            Ty::Integer => {
                let mut v = [0];
                self.get_integer(&[vr], &mut v).map_err(e)?;
                v[0] as f64
            }
            Ty::Boolean => {
                let mut v = [0];
                self.get_boolean(&[vr], &mut v).map_err(e)?;
                (v[0] != 0) as i32 as f64
            }
            Ty::Int64 => return Err("FMI 2.0 has no Int64".into()),
        })
    }

    fn set(&mut self, vr: u32, t: Ty, x: f64) -> Result<(), String> {
        match t {
            Ty::Real => self.set_real(&[vr], &[x]),
            Ty::Integer => self.set_integer(&[vr], &[x as i32]),
            Ty::Boolean => self.set_boolean(&[vr], &[x as i32]),
            Ty::Int64 => return Err("FMI 2.0 has no Int64".into()),
        }
        .map(|_| ())
        .map_err(|e| e.to_string())
    }

    fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.do_step(t, h, true).map(|_| ()).map_err(|e| e.to_string())
    }

    fn terminate(&mut self) -> Result<(), String> {
        fmi::fmi2::instance::Common::terminate(self).map(|_| ()).map_err(|e| e.to_string())
    }
}

impl Io for fmi::fmi3::instance::InstanceCS {
    fn get(&mut self, vr: u32, t: Ty) -> Result<f64, String> {
        let e = |e: fmi::fmi3::Fmi3Error| e.to_string();
        Ok(match t {
            Ty::Real => {
                let mut v = [0.0];
                self.get_float64(&[vr], &mut v).map_err(e)?;
                v[0]
            }
            Ty::Integer => {
                let mut v = [0];
                self.get_int32(&[vr], &mut v).map_err(e)?;
                v[0] as f64
            }
            Ty::Boolean => {
                let mut v = [false];
                self.get_boolean(&[vr], &mut v).map_err(e)?;
                v[0] as i32 as f64
            }
            Ty::Int64 => {
                let mut v = [0];
                self.get_int64(&[vr], &mut v).map_err(e)?;
                v[0] as f64
            }
        })
    }

    fn set(&mut self, vr: u32, t: Ty, x: f64) -> Result<(), String> {
        match t {
            Ty::Real => self.set_float64(&[vr], &[x]),
            Ty::Integer => self.set_int32(&[vr], &[x as i32]),
            Ty::Boolean => self.set_boolean(&[vr], &[x != 0.0]),
            Ty::Int64 => self.set_int64(&[vr], &[x as i64]),
        }
        .map(|_| ())
        .map_err(|e| e.to_string())
    }

    fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        self.do_step(t, h, true, &mut event, &mut terminate, &mut early, &mut last).map_err(|e| e.to_string())?;
        if early || last != t + h {
            return Err(format!("fmi3DoStep returned early (lastSuccessfulTime {last})"));
        }
        Ok(())
    }

    fn terminate(&mut self) -> Result<(), String> {
        fmi::fmi3::Common::terminate(self).map(|_| ()).map_err(|e| e.to_string())
    }
}

/// One FMU as the fmi crate sees it.
struct Side<I: Io> {
    inst: I,
    /// (name, value reference, type) of every output, in document order.
    outputs: Vec<(String, u32, Ty)>,
    /// (name, value reference, type) of every input.
    inputs: Vec<(String, u32, Ty)>,
}

type Vars = Vec<(String, u32, Ty)>;

/// An FMI 2.0 instance through the crate's FMI 2.0 import, initialized.
fn side2(import: &Fmi2Import, name: &str) -> Side<fmi::fmi2::instance::InstanceCS> {
    let md = import.model_description();
    let ty = |elem: &ScalarVariableElement| match elem {
        ScalarVariableElement::Real(_) => Some(Ty::Real),
        ScalarVariableElement::Integer(_) => Some(Ty::Integer),
        ScalarVariableElement::Boolean(_) => Some(Ty::Boolean),
        _ => None,
    };
    let of = |c: Causality| -> Vars {
        md.get_model_variables()
            .filter(|v| v.causality == c)
            .map(|v| {
                (
                    v.name.clone(),
                    v.value_reference,
                    ty(&v.elem).unwrap_or_else(|| panic!("{}: unexpected type", v.name)),
                )
            })
            .collect()
    };
    let (outputs, inputs) = (of(Causality::Output), of(Causality::Input));
    let mut inst = import.instantiate_cs(name, false, false).unwrap_or_else(|e| panic!("{name}: instantiate: {e}"));
    inst.setup_experiment(None, 0.0, Some(T_STOP)).expect("fmi2SetupExperiment");
    inst.enter_initialization_mode().expect("fmi2EnterInitializationMode");
    inst.exit_initialization_mode().expect("fmi2ExitInitializationMode");
    Side { inst, outputs, inputs }
}

/// An FMI 3.0 instance through the crate's FMI 3.0 import, initialized.
fn side3(import: &Fmi3Import, name: &str) -> Side<fmi::fmi3::instance::InstanceCS> {
    let md = import.model_description();
    let of = |c: Causality3| -> Vars {
        let typed = |v: &Variable| -> (Option<Ty>, String, u32, Causality3) {
            let (a, t): (&dyn AbstractVariableTrait, _) = match v {
                Variable::Float64(x) => (x, Some(Ty::Real)),
                Variable::Int32(x) => (x, Some(Ty::Integer)),
                Variable::Int64(x) => (x, Some(Ty::Int64)),
                Variable::Boolean(x) => (x, Some(Ty::Boolean)),
                Variable::String(x) => (x, None),
                other => panic!("unexpected type: {other:?}"),
            };
            (t, a.name().to_string(), a.value_reference(), a.causality())
        };
        md.model_variables
            .variables
            .iter()
            .map(typed)
            .filter(|v| v.3 == c)
            .map(|(t, name, vr, _)| {
                (name.clone(), vr, t.unwrap_or_else(|| panic!("{name}: a String is not exchanged")))
            })
            .collect()
    };
    let (outputs, inputs) = (of(Causality3::Output), of(Causality3::Input));
    let mut inst = import
        .instantiate_cs(name, false, false, false, false, &[])
        .unwrap_or_else(|e| panic!("{name}: instantiate: {e}"));
    inst.enter_initialization_mode(None, 0.0, Some(T_STOP)).expect("fmi3EnterInitializationMode");
    inst.exit_initialization_mode().expect("fmi3ExitInitializationMode");
    Side { inst, outputs, inputs }
}

impl<I: Io> Side<I> {
    /// Every output as f64 (Integer and Boolean converted).
    fn read(&mut self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.outputs.len());
        for (name, vr, t) in &self.outputs {
            out.push(self.inst.get(*vr, *t).unwrap_or_else(|e| panic!("get {name}: {e}")));
        }
        out
    }

    /// Set every input that `value` gives a value for (by name).
    fn write(&mut self, value: impl Fn(&str) -> Option<f64>) {
        for (name, vr, t) in &self.inputs {
            let Some(x) = value(name) else { continue };
            self.inst.set(*vr, *t, x).unwrap_or_else(|e| panic!("set {name}: {e}"));
        }
    }

    fn step(&mut self, t: f64, h: f64) {
        self.inst.step(t, h).unwrap_or_else(|e| panic!("doStep({t}, {h}): {e}"));
    }
}

fn value_of<'a, I: Io>(side: &'a Side<I>, row: &'a [f64]) -> impl Fn(&str) -> Option<f64> + 'a {
    move |name| side.outputs.iter().position(|o| o.0 == name).map(|i| row[i])
}

/// What the run through the fmi crate recorded.
struct Recording {
    /// Output names of the plant, in the order of its rows.
    plant_names: Vec<String>,
    /// Output names of the controller, in the order of its rows.
    ctrl_names: Vec<String>,
    /// The plant's outputs at every communication point.
    plant_rows: Vec<Vec<f64>>,
    /// The controller's outputs at every communication point.
    ctrl_rows: Vec<Vec<f64>>,
}

/// The run through the fmi crate: per step, the plant's outputs at the
/// communication point and the controller's after its step (Gauss-Seidel)
/// or before it (Jacobi), as dht-master records them.
/// The attributes of an FMI 3.0 Float64 variable that fmi-schema 0.7.0 does not know.
const UNKNOWN_TO_FMI_SCHEMA_07: [&str; 6] =
    ["unit", "displayUnit", "quantity", "nominal", "unbounded", "relativeQuantity"];

/// `xml` without the attributes [`UNKNOWN_TO_FMI_SCHEMA_07`] in its
/// `<Float64 ...>` tags (every other byte kept).
fn without_float64_units(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find("<Float64 ") {
        out.push_str(&rest[..i]);
        let end = i + rest[i..].find('>').expect("unterminated Float64 tag");
        let mut tag = rest[i..end].to_string();
        for a in UNKNOWN_TO_FMI_SCHEMA_07 {
            let pat = format!(" {a}=\"");
            if let Some(j) = tag.find(&pat) {
                let k = j + pat.len() + tag[j + pat.len()..].find('"').expect("unterminated attribute");
                tag.replace_range(j..=k, "");
            }
        }
        out.push_str(&tag);
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// A copy of the FMI 3.0 archive `fmu` whose modelDescription.xml
/// fmi-schema 0.7.0 reads (see the module note), in the temporary folder.
fn readable_by_fmi_schema_07(fmu: &std::path::Path) -> std::path::PathBuf {
    use std::io::{Read, Write};
    let mut zin = zip::ZipArchive::new(std::fs::File::open(fmu).expect("open the FMU")).expect("an FMU archive");
    static COPIES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COPIES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let out = std::env::temp_dir().join(format!(
        "dht-interop-{}-{n}-{}",
        std::process::id(),
        fmu.file_name().unwrap().to_string_lossy()
    ));
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out).expect("create the copy"));
    let mut changed = false;
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).expect("archive entry");
        let name = f.name().to_string();
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).expect("read an entry");
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).expect("UTF-8 modelDescription.xml");
            let fixed = without_float64_units(&xml).replace("<Enumeration ", "<Int64 ");
            changed = fixed != xml;
            bytes = fixed.into_bytes();
        }
        let opts = zip::write::SimpleFileOptions::default().unix_permissions(f.unix_mode().unwrap_or(0o644));
        zout.start_file(name, opts).expect("write an entry");
        zout.write_all(&bytes).expect("write an entry");
    }
    zout.finish().expect("finish the copy");
    assert!(changed, "{}: no Float64 attribute to remove (fmi-schema may read the archive itself now)", fmu.display());
    out
}

fn run_fmi_crate(version: FmiVersion, jacobi: bool) -> Recording {
    let (plant, ctrl) = (packaged_fmu_of("DhtPlant", version), packaged_fmu_of("DhtCoordinatedController", version));
    match version {
        FmiVersion::V2 => {
            let plant_import: Fmi2Import = fmi::import::from_path(plant).expect("fmi crate: import the plant");
            let ctrl_import: Fmi2Import = fmi::import::from_path(ctrl).expect("fmi crate: import the controller");
            run_sides(side2(&plant_import, "plant"), side2(&ctrl_import, "controller"), jacobi)
        }
        FmiVersion::V3 => {
            let (plant, ctrl) = (readable_by_fmi_schema_07(&plant), readable_by_fmi_schema_07(&ctrl));
            let plant_import: Fmi3Import = fmi::import::from_path(&plant).expect("fmi crate: import the plant");
            let ctrl_import: Fmi3Import = fmi::import::from_path(&ctrl).expect("fmi crate: import the controller");
            let _ = (std::fs::remove_file(&plant), std::fs::remove_file(&ctrl));
            run_sides(side3(&plant_import, "plant"), side3(&ctrl_import, "controller"), jacobi)
        }
    }
}

fn run_sides<I: Io>(mut plant: Side<I>, mut ctrl: Side<I>, jacobi: bool) -> Recording {
    // connected by name, of the same type
    let linked = ctrl.inputs.iter().filter(|i| plant.outputs.iter().any(|o| o.0 == i.0 && o.2 == i.2)).count();
    let linked_back = plant.inputs.iter().filter(|i| ctrl.outputs.iter().any(|o| o.0 == i.0 && o.2 == i.2)).count();
    assert_eq!(linked, ctrl.inputs.len() - 1, "every controller input but v_target comes from the plant");
    assert_eq!(linked_back, plant.inputs.len(), "every plant input comes from the controller");

    let cycle = load_wltc(None).expect("WLTC class 3b");
    let h = STEP_S;
    let n = step_count(T_STOP, h);
    let times = communication_points(n, h);
    let nominal = nominal_times(n, h);
    let (mut p_rows, mut c_rows) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let (t, tn) = (times[k], nominal[k]);
        let vt = cycle.v_target(tn);
        let p = plant.read();
        ctrl.write(|name| if name == V_TARGET { Some(vt) } else { value_of(&plant, &p)(name) });
        let c = if jacobi {
            let c = ctrl.read();
            plant.write(value_of(&ctrl, &c));
            ctrl.step(t, h);
            plant.step(t, h);
            c
        } else {
            ctrl.step(t, h);
            let c = ctrl.read();
            plant.write(value_of(&ctrl, &c));
            plant.step(t, h);
            c
        };
        p_rows.push(p);
        c_rows.push(c);
    }
    plant.inst.terminate().expect("terminate the plant");
    ctrl.inst.terminate().expect("terminate the controller");
    let names = |s: &Side<I>| s.outputs.iter().map(|o| o.0.clone()).collect::<Vec<_>>();
    Recording { plant_names: names(&plant), ctrl_names: names(&ctrl), plant_rows: p_rows, ctrl_rows: c_rows }
}

fn agrees_with_dht_master(version: FmiVersion, jacobi: bool) {
    let Recording { plant_names: p_names, ctrl_names: c_names, plant_rows: p_rows, ctrl_rows: c_rows } =
        run_fmi_crate(version, jacobi);
    let cycle = load_wltc(None).unwrap();
    let opts = Options { jacobi, ..Options::default() };
    let (plant, ctrl) = (packaged_fmu_of("DhtPlant", version), packaged_fmu_of("DhtCoordinatedController", version));
    let ours = simulate(&plant, &ctrl, &cycle, T_STOP, &opts).expect("dht-master run");
    let rec = &ours.record;
    assert_eq!(rec.len(), p_rows.len());
    let order = format!("FMI {version}, {}", if jacobi { "Jacobi" } else { "Gauss-Seidel" });
    let (mut worst, mut compared, mut identical) = ((0.0f64, String::new(), 0usize), 0usize, 0usize);
    for (names, rows, prefix) in [(&p_names, &p_rows, ""), (&c_names, &c_rows, "controller.")] {
        for (j, name) in names.iter().enumerate() {
            let col = rec
                .real(name)
                .or_else(|| rec.real(&format!("{prefix}{name}")))
                .or_else(|| rec.int(name).map(|v| v.into_iter().map(f64::from).collect()))
                .unwrap_or_else(|| panic!("dht-master records no column {name}"));
            for (k, (row, &b)) in rows.iter().zip(&col).enumerate() {
                let a = row[j];
                let d = (a - b).abs() / b.abs().max(1.0);
                compared += 1;
                identical += (a.to_bits() == b.to_bits()) as usize;
                if d > worst.0 {
                    worst = (d, name.clone(), k);
                }
                assert_eq!(
                    a.to_bits(),
                    b.to_bits(),
                    "{order}: {name} at step {k} (t = {:.2} s): fmi crate {a}, dht-master {b}",
                    rec.time[k]
                );
            }
        }
    }
    assert!(compared > 50 * p_rows.len(), "{order}: too few columns compared ({compared} values)");
    eprintln!(
        "{order}: {compared} values over {} steps, {identical} bit-identical, largest relative deviation {:e}{}",
        p_rows.len(),
        worst.0,
        if worst.0 > 0.0 { format!(" ({} at step {})", worst.1, worst.2) } else { String::new() }
    );
}

#[test]
fn gauss_seidel_through_the_fmi_crate_agrees_with_dht_master() {
    agrees_with_dht_master(FmiVersion::V2, false);
}

#[test]
fn jacobi_through_the_fmi_crate_agrees_with_dht_master() {
    agrees_with_dht_master(FmiVersion::V2, true);
}

#[test]
fn gauss_seidel_through_the_fmi_crates_fmi3_import_agrees_with_dht_master() {
    agrees_with_dht_master(FmiVersion::V3, false);
}

#[test]
fn jacobi_through_the_fmi_crates_fmi3_import_agrees_with_dht_master() {
    agrees_with_dht_master(FmiVersion::V3, true);
}
