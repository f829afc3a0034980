//! Time 180,000 communication steps of 10 ms (30 simulated minutes, 10
//! substeps each) with varying inputs: `cargo run --release --example
//! throughput -p fmu-plant`.
use fmi_layer::{FmuModel, NoLog};
use fmu_plant::DhtPlant;

fn main() {
    let mut p = DhtPlant::default();
    p.initialize(0.0, &mut NoLog).unwrap();
    let h = 0.01;
    let n = 180_000;
    let t0 = std::time::Instant::now();
    for k in 0..n {
        let t = k as f64 * h;
        let phase = (t / 60.0).fract();
        p.u.t_tm_req = if phase < 0.5 { 80.0 * (t * 0.3).sin().abs() } else { -40.0 };
        p.u.t_brake_req = if phase > 0.8 { 800.0 } else { 0.0 };
        p.u.t_isg_req = 10.0 * (t * 0.7).sin();
        p.do_step(t, h, &mut NoLog).unwrap();
    }
    let dt = t0.elapsed().as_secs_f64();
    println!(
        "{n} steps in {dt:.3} s ({:.2} us/step); v = {:.2} m/s, E_residual = {:.3e} J of E_tm = {:.3e} J",
        dt / n as f64 * 1e6,
        p.y.v_veh,
        p.y.e_residual,
        p.y.energy.e_tm
    );
}
