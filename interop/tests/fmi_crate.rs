//! The packaged plant and coordinated controller through an importer that
//! is not ours: the `fmi` crate (rust-fmi project, crates.io) unzips the
//! archives, parses modelDescription.xml with its own schema reader, loads
//! the binaries and calls them through its own bindings. The two FMUs are
//! connected by name from that crate's variable list (docs/interface.md),
//! run over the first 60 s of WLTC class 3b at 10 ms in both exchange
//! orders (Gauss-Seidel: controller, then plant with the fresh commands;
//! Jacobi: both on the values of the last step), with the communication
//! points accumulated as t += h, and every output is compared with the
//! same run of `dht-master` (the project's own host, `dht_host`, under
//! the same schedule): they must agree to 1e-9 (relative to max(1, |x|)).
//!
//! Building the `fmi` crate needs libclang (Debian: libclang-dev), for the
//! bindings of its `fmi-sys` dependency.

use dht_host::packaged_fmu;
use dht_master::cosim::{communication_points, nominal_times, simulate, step_count, Options, STEP_S, V_TARGET};
use dht_master::cycle::load_wltc;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

const T_STOP: f64 = 60.0;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Ty {
    Real,
    Integer,
    Boolean,
}

/// One FMU as the fmi crate sees it.
struct Side {
    inst: InstanceCS,
    /// (name, value reference, type) of every output, in document order.
    outputs: Vec<(String, u32, Ty)>,
    /// (name, value reference, type) of every input.
    inputs: Vec<(String, u32, Ty)>,
}

fn ty(elem: &ScalarVariableElement) -> Option<Ty> {
    match elem {
        ScalarVariableElement::Real(_) => Some(Ty::Real),
        ScalarVariableElement::Integer(_) => Some(Ty::Integer),
        ScalarVariableElement::Boolean(_) => Some(Ty::Boolean),
        _ => None,
    }
}

impl Side {
    fn load(import: &Fmi2Import, name: &str) -> Side {
        let md = import.model_description();
        let of = |c: Causality| -> Vec<(String, u32, Ty)> {
            md.get_model_variables()
                .filter(|v| v.causality == c)
                .map(|v| (v.name.clone(), v.value_reference, ty(&v.elem).unwrap_or_else(|| panic!("{}: unexpected type", v.name))))
                .collect()
        };
        let (outputs, inputs) = (of(Causality::Output), of(Causality::Input));
        let mut inst = import.instantiate_cs(name, false, false).unwrap_or_else(|e| panic!("{name}: instantiate: {e}"));
        inst.setup_experiment(None, 0.0, Some(T_STOP)).expect("fmi2SetupExperiment");
        inst.enter_initialization_mode().expect("fmi2EnterInitializationMode");
        inst.exit_initialization_mode().expect("fmi2ExitInitializationMode");
        Side { inst, outputs, inputs }
    }

    /// Every output as f64 (Integer and Boolean converted).
    fn read(&mut self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.outputs.len());
        for (name, vr, t) in &self.outputs {
            let x = match t {
                Ty::Real => {
                    let mut v = [0.0];
                    self.inst.get_real(&[*vr], &mut v).unwrap_or_else(|e| panic!("get {name}: {e}"));
                    v[0]
                }
                Ty::Integer => {
                    let mut v = [0];
                    self.inst.get_integer(&[*vr], &mut v).unwrap_or_else(|e| panic!("get {name}: {e}"));
                    v[0] as f64
                }
                Ty::Boolean => {
                    let mut v = [0];
                    self.inst.get_boolean(&[*vr], &mut v).unwrap_or_else(|e| panic!("get {name}: {e}"));
                    (v[0] != 0) as i32 as f64
                }
            };
            out.push(x);
        }
        out
    }

    /// Set every input that `value` gives a value for (by name).
    fn write(&mut self, value: impl Fn(&str) -> Option<f64>) {
        for (name, vr, t) in &self.inputs {
            let Some(x) = value(name) else { continue };
            let r = match t {
                Ty::Real => self.inst.set_real(&[*vr], &[x]),
                Ty::Integer => self.inst.set_integer(&[*vr], &[x as i32]),
                Ty::Boolean => self.inst.set_boolean(&[*vr], &[x as i32]),
            };
            r.unwrap_or_else(|e| panic!("set {name}: {e}"));
        }
    }

    fn step(&mut self, t: f64, h: f64) {
        self.inst.do_step(t, h, true).unwrap_or_else(|e| panic!("doStep({t}, {h}): {e}"));
    }
}

fn value_of<'a>(side: &'a Side, row: &'a [f64]) -> impl Fn(&str) -> Option<f64> + 'a {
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
fn run_fmi_crate(jacobi: bool) -> Recording {
    let plant_import: Fmi2Import = fmi::import::from_path(packaged_fmu("DhtPlant")).expect("fmi crate: import the plant");
    let ctrl_import: Fmi2Import = fmi::import::from_path(packaged_fmu("DhtCoordinatedController")).expect("fmi crate: import the controller");
    let mut plant = Side::load(&plant_import, "plant");
    let mut ctrl = Side::load(&ctrl_import, "controller");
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
    plant.inst.terminate().expect("fmi2Terminate plant");
    ctrl.inst.terminate().expect("fmi2Terminate controller");
    let names = |s: &Side| s.outputs.iter().map(|o| o.0.clone()).collect::<Vec<_>>();
    Recording { plant_names: names(&plant), ctrl_names: names(&ctrl), plant_rows: p_rows, ctrl_rows: c_rows }
}

fn agrees_with_dht_master(jacobi: bool) {
    let Recording { plant_names: p_names, ctrl_names: c_names, plant_rows: p_rows, ctrl_rows: c_rows } = run_fmi_crate(jacobi);
    let cycle = load_wltc(None).unwrap();
    let opts = Options { jacobi, ..Options::default() };
    let ours = simulate(&packaged_fmu("DhtPlant"), &packaged_fmu("DhtCoordinatedController"), &cycle, T_STOP, &opts).expect("dht-master run");
    let rec = &ours.record;
    assert_eq!(rec.len(), p_rows.len());
    let order = if jacobi { "Jacobi" } else { "Gauss-Seidel" };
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
                assert!(d <= 1e-9, "{order}: {name} at step {k} (t = {:.2} s): fmi crate {a}, dht-master {b}", rec.time[k]);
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
    agrees_with_dht_master(false);
}

#[test]
fn jacobi_through_the_fmi_crate_agrees_with_dht_master() {
    agrees_with_dht_master(true);
}
