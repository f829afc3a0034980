//! A digest of every output of both models at every step of the whole
//! WLTC, for a change that must not change a result (a speed-up of the
//! plant): `cargo run --release -p master --example output_digest` prints
//! one line per plant setting (ideal, realistic, hcu, realistic with 30 ms
//! of bus latency each way) with the digest of the coordinated and of the
//! baseline run. Run it before and after the change and compare the lines.
//! With `--steps N` only the first N steps; with `--loop SETTING` no
//! digest, only the stepping of the coordinated run (for `valgrind
//! --tool=callgrind --toggle-collect='output_digest::run_*'`).
use fmi_layer::{FmuModel, NoLog};
use fmu_controller::{BaselineController, CoordinatedController};
use fmu_plant::{DhtPlant, PlantParams};
use std::fmt::Write;
use std::hash::{DefaultHasher, Hash, Hasher};

/// Step size of the runs [s].
const H: f64 = 0.01;

macro_rules! run_fn {
    ($name:ident, $ctrl:ty) => {
        /// Co-simulate (Gauss-Seidel, as dht-master) at the cycle's target
        /// speeds `vt`; the digest of the Debug form of both models' outputs
        /// at every step (every f64 in its shortest round-trip form), or 0.
        #[inline(never)]
        fn $name(p: &mut DhtPlant, c: &mut $ctrl, vt: &[f64], digest: bool) -> u64 {
            let mut hs = DefaultHasher::new();
            let mut buf = String::new();
            for (k, v) in vt.iter().enumerate() {
                let t = k as f64 * H;
                c.u.v_target = *v;
                c.u.bus = p.y.meas.bus;
                c.do_step(t, H, &mut NoLog).expect("controller step");
                p.u = c.y.cmd;
                p.do_step(t, H, &mut NoLog).expect("plant step");
                if digest {
                    buf.clear();
                    write!(buf, "{:?}{:?}", p.y, c.y).expect("format");
                    buf.hash(&mut hs);
                }
            }
            if digest {
                hs.finish()
            } else {
                0
            }
        }
    };
}
run_fn!(run_coordinated, CoordinatedController);
run_fn!(run_baseline, BaselineController);

/// The plant of a setting, initialized.
fn plant(setting: &str) -> DhtPlant {
    let mut p = DhtPlant::default();
    p.p = match setting {
        "ideal" => PlantParams::preset("ideal"),
        "hcu" => PlantParams::preset("hcu"),
        "latency30" => {
            let mut q = PlantParams::default();
            q.bus.t_cmd_delay = 0.03;
            q.bus.t_meas_delay = 0.03;
            q
        }
        "realistic" => PlantParams::default(),
        other => panic!("unknown setting {other} (ideal, realistic, hcu, latency30)"),
    };
    p.initialize(0.0, &mut NoLog).expect("plant initialize");
    p
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cycle = master::cycle::load_wltc(None).expect("WLTC class 3b");
    let mut steps = master::cosim::step_count(cycle.t_end(), H);
    let mut only = None;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--steps" => steps = args.get(i + 1).and_then(|s| s.parse().ok()).expect("--steps N"),
            "--loop" => only = Some(args.get(i + 1).expect("--loop SETTING").clone()),
            other => panic!("unknown argument {other} (--steps N, --loop SETTING)"),
        }
        i += 2;
    }
    let vt: Vec<f64> = (0..steps).map(|k| cycle.v_target(k as f64 * H)).collect();
    if let Some(setting) = only {
        let mut c = CoordinatedController::default();
        c.initialize(0.0, &mut NoLog).expect("controller initialize");
        run_coordinated(&mut plant(&setting), &mut c, &vt, false);
        return;
    }
    for setting in ["ideal", "realistic", "hcu", "latency30"] {
        let mut c = CoordinatedController::default();
        c.initialize(0.0, &mut NoLog).expect("controller initialize");
        let dc = run_coordinated(&mut plant(setting), &mut c, &vt, true);
        let mut b = BaselineController::default();
        b.initialize(0.0, &mut NoLog).expect("controller initialize");
        let db = run_baseline(&mut plant(setting), &mut b, &vt, true);
        println!("{setting}: coordinated {dc:016x}, baseline {db:016x} ({steps} steps)");
    }
}
