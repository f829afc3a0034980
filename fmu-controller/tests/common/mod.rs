//! Co-simulation of a controller with fmu-plant in Rust, evaluated with
//! eval (the drive cycle and the metrics of docs/design.md section 5).
#![allow(dead_code)]

pub use eval::metrics::{EventMetrics as Event, PAPER_EVENT_TIME_S as T_PAPER};
use eval::{
    cycle::{self, Cycle},
    metrics,
};
use fmi_layer::{FmuModel, NoLog};
use fmu_controller::{Controller, Strategy};
use fmu_plant::DhtPlant;

pub const H: f64 = 0.01;

/// WLTC class 3b (the project's copy, checksum checked).
pub fn wltc() -> Cycle {
    cycle::load_wltc(None).expect("WLTC class 3b")
}

/// One logged communication step (values at its start).
#[derive(Debug, Clone, Copy, Default)]
pub struct Rec {
    pub t: f64,
    pub mode: i32,
    pub v: f64,
    pub v_target: f64,
    pub a: f64,
    pub w_eng: f64,
    pub w_in: f64,
    pub w_out: f64,
    pub t_clutch: f64,
    pub t_eng: f64,
    pub t_isg: f64,
    pub t_tm: f64,
    pub p_clutch: f64,
    pub clutch_state: i32,
    pub sync_state: i32,
    pub engine_state: i32,
    pub n_stall: i32,
    pub e_slip: f64,
    pub t_dem: f64,
    pub t_isg_req: f64,
    pub t_tm_req: f64,
    pub t_eng_req: f64,
    /// Half-shaft torque [N.m] and wheel speed [rad/s] (plant outputs).
    pub t_shaft: f64,
    pub w_wheel: f64,
    /// Energy audit residual and the sum of all losses [J] (plant outputs).
    pub e_residual: f64,
    pub e_losses: f64,
    /// Ignition / fuel enable commanded (controller output).
    pub ign: bool,
}

/// How the master exchanges values between the two FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Master {
    /// Gauss-Seidel (docs/interface.md): the controller steps on the plant
    /// outputs at t, then the plant steps on the controller outputs of that
    /// step.
    GaussSeidel,
    /// Jacobi, as `fmpy.ssp.simulate_ssp`: at each step both FMUs are set
    /// from the outputs read after the previous step, then both step, so the
    /// plant receives the controller outputs one communication step later
    /// (one extra step of loop delay, like a CAN bus).
    Jacobi,
}

/// Co-simulate from 0 to `t_end` [s]: plant outputs -> controller inputs ->
/// controller doStep -> plant inputs -> plant doStep (docs/interface.md).
pub fn cosim<S: Strategy>(ctrl: Controller<S>, t_end: f64) -> Vec<Rec>
where
    Controller<S>: FmuModel,
{
    cosim_with(ctrl, t_end, Master::GaussSeidel)
}

/// Co-simulate from 0 to `t_end` [s] with the exchange of `master`, on the
/// plant's default (realistic) preset; other plants are run with
/// `cosim_plant`.
pub fn cosim_with<S: Strategy>(ctrl: Controller<S>, t_end: f64, master: Master) -> Vec<Rec>
where
    Controller<S>: FmuModel,
{
    cosim_plant(ctrl, DhtPlant::default(), t_end, master)
}

/// Co-simulate from 0 to `t_end` [s] with a given (uninitialized) plant,
/// for example with parameters off nominal.
pub fn cosim_plant<S: Strategy>(ctrl: Controller<S>, plant: DhtPlant, t_end: f64, master: Master) -> Vec<Rec>
where
    Controller<S>: FmuModel,
{
    cosim_trace(ctrl, plant, &wltc(), t_end, master)
}

/// A test cycle of data/cycles (`name` without the extension).
pub fn test_cycle(name: &str) -> Cycle {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/cycles").join(format!("{name}.csv"));
    cycle::read_trace_csv(&path, Some(name)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Co-simulate the speed trace `trace` from 0 to `t_end` [s] with a given
/// (uninitialized) plant and the exchange of `master`.
pub fn cosim_trace<S: Strategy>(
    mut ctrl: Controller<S>,
    mut plant: DhtPlant,
    trace: &Cycle,
    t_end: f64,
    master: Master,
) -> Vec<Rec>
where
    Controller<S>: FmuModel,
{
    plant.initialize(0.0, &mut NoLog).unwrap();
    let n = (t_end / H).round() as usize;
    let mut log = Vec::with_capacity(n + 1);
    // the communication points as the masters step (dht-master, FMPy:
    // t_k = t_(k-1) + h); v_target and the record on the nominal times
    // (k h rounded to 1 ns, as the masters sample the trace)
    let mut t = 0.0;
    for k in 0..n {
        let t_nominal = ((k as f64 * H) * 1e9).round_ties_even() / 1e9;
        let y = plant.y;
        ctrl.u.v_target = trace.v_target(t_nominal);
        ctrl.u.bus = y.meas.bus;
        ctrl.u.alive = y.alive;
        if k == 0 {
            ctrl.initialize(0.0, &mut NoLog).unwrap();
        }
        // Jacobi: the plant is set from the controller outputs read after the
        // previous step (the initial outputs at k = 0), before either steps
        let c_prev = ctrl.y;
        ctrl.do_step(t, H, &mut NoLog).unwrap();
        let c = ctrl.y;
        let cp = if master == Master::Jacobi { c_prev } else { c };
        plant.u = cp.cmd;
        log.push(Rec {
            t: t_nominal,
            mode: c.mode,
            v: y.v_veh,
            v_target: ctrl.u.v_target,
            a: y.a_veh,
            w_eng: y.w_eng,
            w_in: y.w_in,
            w_out: y.w_out,
            t_clutch: y.t_clutch,
            t_eng: y.t_eng,
            t_isg: y.t_isg,
            t_tm: y.t_tm,
            p_clutch: y.p_clutch,
            clutch_state: y.clutch_state,
            sync_state: y.sync_state,
            engine_state: y.engine_state,
            n_stall: y.n_stall,
            e_slip: y.energy.e_slip,
            t_dem: c.t_dem,
            t_isg_req: c.cmd.t_isg_req,
            t_tm_req: c.cmd.t_tm_req,
            t_eng_req: c.cmd.t_eng_req,
            t_shaft: y.t_shaft,
            w_wheel: y.w_wheel,
            e_residual: y.e_residual,
            ign: c.cmd.ign_enable,
            e_losses: y.energy.losses(),
        });
        plant.do_step(t, H, &mut NoLog).unwrap();
        t += H;
    }
    log
}

/// The E-to-H events of a record with their metrics (dht_eval's
/// definitions, docs/design.md section 5).
pub fn events(log: &[Rec]) -> Vec<Event> {
    let col = |f: fn(&Rec) -> f64| -> Vec<f64> { log.iter().map(f).collect() };
    let (t, v) = (col(|r| r.t), col(|r| r.v));
    let (t_clutch, w_eng, w_in, a, e_slip) =
        (col(|r| r.t_clutch), col(|r| r.w_eng), col(|r| r.w_in), col(|r| r.a), col(|r| r.e_slip));
    let mode: Vec<i32> = log.iter().map(|r| r.mode).collect();
    let j = metrics::jerk(&v, H);
    let s = metrics::Signals {
        t: &t,
        v: &v,
        j: &j,
        t_clutch: &t_clutch,
        w_eng: &w_eng,
        w_in: &w_in,
        a: &a,
        e_slip: Some(&e_slip),
    };
    metrics::find_events(&mode, &t).iter().map(|e| metrics::event_metrics(e, &s)).collect()
}

/// Jerk [m/s^3] at every sample (NaN at both ends).
pub fn jerk(log: &[Rec]) -> Vec<f64> {
    metrics::jerk(&log.iter().map(|r| r.v).collect::<Vec<_>>(), H)
}

/// Speed against the target and against the regulation's band (+-2 km/h,
/// +-1 s of the 1 Hz trace).
pub fn speed_band(log: &[Rec]) -> metrics::SpeedBand {
    let trace = wltc();
    let col = |f: fn(&Rec) -> f64| -> Vec<f64> { log.iter().map(f).collect() };
    metrics::speed_band(&col(|r| r.t), &col(|r| r.v), &col(|r| r.v_target), Some((&trace.time_s, &trace.speed_kmh)))
}

/// Largest excess [km/h] over the regulation's band and its time [s]
/// (0 inside).
pub fn band_violation(log: &[Rec]) -> (f64, f64) {
    let b = speed_band(log);
    (b.max_excess_kmh.unwrap_or(f64::NAN), b.t_max_excess_s.unwrap_or(f64::NAN))
}

/// Largest plain speed error abs(v - v_target) [km/h] and its time [s].
pub fn max_plain_error(log: &[Rec]) -> (f64, f64) {
    let b = speed_band(log);
    (b.max_dev_kmh, b.t_max_dev_s)
}

pub fn print_event(name: &str, e: &Event) {
    println!(
        "{name}: start {:.2} s end {:.2} s switch {:.2} s complete {} jerk [{:.2}, {:.2}] max|j| {:.2} m/s3 slip {:.1} \
            J a_max {:.2} m/s2",
        e.t_start,
        e.t_end,
        e.switch_time_s,
        e.complete,
        e.jerk_min,
        e.jerk_max,
        e.max_abs_jerk,
        e.slip_work_j,
        e.max_accel
    );
}

/// The event starting nearest `t` [s].
pub fn event_near(evs: &[Event], t: f64) -> Event {
    metrics::nearest_event(evs, t).expect("no E-to-H event").clone()
}

/// Print the record between `t0` and `t1` [s], one line per step.
#[allow(dead_code)]
pub fn dump(log: &[Rec], t0: f64, t1: f64) {
    let j = jerk(log);
    for (k, r) in log.iter().enumerate() {
        if r.t >= t0 && r.t <= t1 {
            println!(
                "{:.2} m{} v{:.3} a{:.2} j{:.1} ne{:.0} ni{:.0} ngo{:.0} tw{:.2} Tsh{:.0} Tc{:.1} Te{:.1}/{:.1} \
                    Ti{:.1}/{:.1} Tt{:.1}/{:.1} cs{} ss{} Td{:.0}",
                r.t,
                r.mode,
                r.v,
                r.a,
                j[k],
                r.w_eng * 9.5493,
                r.w_in * 9.5493,
                r.w_out * 9.5493 * 1.553,
                r.w_out / 3.941 - r.w_wheel,
                r.t_shaft,
                r.t_clutch,
                r.t_eng_req,
                r.t_eng,
                r.t_isg_req,
                r.t_isg,
                r.t_tm_req,
                r.t_tm,
                r.clutch_state,
                r.sync_state,
                r.t_dem
            );
        }
    }
}
