//! Co-simulation of a controller with dht-plant in Rust and the metrics of
//! docs/design.md section 5 (jerk by 10 Hz Butterworth filtfilt and second
//! difference, slip work, switch time, max acceleration).
#![allow(dead_code)]

use dht_controller::{Controller, Strategy};
use dht_fmi::{FmuModel, NoLog};
use dht_plant::DhtPlant;

pub const H: f64 = 0.01;

/// WLTC class 3b trace (1 Hz) from data/.
pub fn wltc() -> Vec<f64> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../data/wltc_class3b.csv")).unwrap();
    text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().trim().parse::<f64>().unwrap() / 3.6).collect()
}

/// Linear interpolation of the 1 Hz trace at `t` [s].
pub fn target_at(trace: &[f64], t: f64) -> f64 {
    let i = t.floor().max(0.0) as usize;
    if i + 1 >= trace.len() {
        return *trace.last().unwrap();
    }
    let f = t - i as f64;
    trace[i] * (1.0 - f) + trace[i + 1] * f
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
/// ideal plant preset (the conditions the controllers are tuned for; the
/// realistic plant is run with `cosim_plant`).
pub fn cosim_with<S: Strategy>(ctrl: Controller<S>, t_end: f64, master: Master) -> Vec<Rec>
where
    Controller<S>: FmuModel,
{
    cosim_plant(ctrl, DhtPlant::default(), t_end, master)
}

/// Co-simulate from 0 to `t_end` [s] with a given (uninitialized) plant,
/// for example with parameters off nominal.
pub fn cosim_plant<S: Strategy>(mut ctrl: Controller<S>, mut plant: DhtPlant, t_end: f64, master: Master) -> Vec<Rec>
where
    Controller<S>: FmuModel,
{
    let trace = wltc();
    plant.initialize(0.0, &mut NoLog).unwrap();
    let n = (t_end / H).round() as usize;
    let mut log = Vec::with_capacity(n + 1);
    for k in 0..n {
        let t = k as f64 * H;
        let y = plant.y;
        ctrl.u.v_target = target_at(&trace, t);
        ctrl.u.bus = y.meas.bus;
        if k == 0 {
            ctrl.initialize(0.0, &mut NoLog).unwrap();
        }
        // Jacobi: the plant is set from the controller outputs read after the
        // previous step (the initial outputs at k = 0), before either steps
        let c_prev = ctrl.y;
        ctrl.do_step(t, H, &mut NoLog).unwrap();
        let c = ctrl.y;
        let cp = if master == Master::Jacobi { c_prev } else { c };
        plant.u.t_eng_req = cp.t_eng_req;
        plant.u.ign_enable = cp.ign_enable;
        plant.u.t_isg_req = cp.t_isg_req;
        plant.u.t_tm_req = cp.t_tm_req;
        plant.u.p_clutch_cmd = cp.p_clutch_cmd;
        plant.u.sync_cmd = cp.sync_cmd;
        plant.u.t_brake_req = cp.t_brake_req;
        log.push(Rec {
            t,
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
            e_slip: y.e_slip,
            t_dem: c.t_dem,
            t_isg_req: c.t_isg_req,
            t_tm_req: c.t_tm_req,
            t_eng_req: c.t_eng_req,
            t_shaft: y.t_shaft,
            w_wheel: y.w_wheel,
            e_residual: y.e_residual,
            ign: c.ign_enable,
            e_losses: y.e_road + y.e_brake + y.e_slip + y.e_damp + y.e_merge + y.e_sync,
        });
        plant.do_step(t, H, &mut NoLog).unwrap();
    }
    log
}

/// Second-order Butterworth low-pass by the bilinear transform with
/// prewarping: (b0, b1, b2, a1, a2) for cutoff `fc` [Hz] at rate `fs` [Hz].
pub fn butter2(fc: f64, fs: f64) -> [f64; 5] {
    let k = (std::f64::consts::PI * fc / fs).tan();
    let s2 = std::f64::consts::SQRT_2;
    let norm = 1.0 / (1.0 + s2 * k + k * k);
    let b0 = k * k * norm;
    [b0, 2.0 * b0, b0, 2.0 * (k * k - 1.0) * norm, (1.0 - s2 * k + k * k) * norm]
}

fn lfilter(c: &[f64; 5], x: &[f64]) -> Vec<f64> {
    let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
    x.iter()
        .map(|&x0| {
            let y0 = c[0] * x0 + c[1] * x1 + c[2] * x2 - c[3] * y1 - c[4] * y2;
            x2 = x1;
            x1 = x0;
            y2 = y1;
            y1 = y0;
            y0
        })
        .collect()
}

/// Forward-backward filtering with edge padding (zero initial state).
pub fn filtfilt(c: &[f64; 5], x: &[f64]) -> Vec<f64> {
    let pad = 200.min(x.len());
    let mut ext = Vec::with_capacity(x.len() + 2 * pad);
    ext.extend(std::iter::repeat_n(x[0], pad));
    ext.extend_from_slice(x);
    ext.extend(std::iter::repeat_n(*x.last().unwrap(), pad));
    let mut y = lfilter(c, &ext);
    y.reverse();
    let mut y = lfilter(c, &y);
    y.reverse();
    y[pad..pad + x.len()].to_vec()
}

/// Jerk [m/s^3] at every sample (second difference of the filtered speed).
pub fn jerk(log: &[Rec]) -> Vec<f64> {
    let v: Vec<f64> = log.iter().map(|r| r.v).collect();
    let vf = filtfilt(&butter2(10.0, 1.0 / H), &v);
    let mut j = vec![0.0; v.len()];
    for k in 1..v.len() - 1 {
        j[k] = (vf[k + 1] - 2.0 * vf[k] + vf[k - 1]) / (H * H);
    }
    j
}

/// Metrics of one E-to-H event.
#[derive(Debug, Clone, Copy)]
pub struct Event {
    pub t_start: f64,
    pub t_end: f64,
    pub complete: bool,
    pub jerk_max: f64,
    pub jerk_min: f64,
    pub slip_work: f64,
    pub a_max: f64,
}

impl Event {
    pub fn switch_time(&self) -> f64 {
        self.t_end - self.t_start
    }
    pub fn jerk_abs(&self) -> f64 {
        self.jerk_max.max(-self.jerk_min)
    }
}

/// Every E-to-H event: first step with mode 2 to the first with mode 7.
pub fn events(log: &[Rec]) -> Vec<Event> {
    let j = jerk(log);
    let mut out = Vec::new();
    let mut k = 1;
    while k < log.len() {
        if log[k].mode == 2 && log[k - 1].mode != 2 {
            let s = k;
            let mut e = s;
            // the event ends at the first sample outside stages 2..6: mode 7
            // (complete), 8 or 11 (aborted), 12 (measurements lost)
            while e < log.len() && (2..=6).contains(&log[e].mode) {
                e += 1;
            }
            let complete = e < log.len() && log[e].mode == 7;
            let e_idx = e.min(log.len() - 1);
            let lo = s.saturating_sub((0.5 / H) as usize);
            let hi = (e_idx + (1.0 / H) as usize).min(log.len() - 2);
            let (mut jmax, mut jmin) = (f64::NEG_INFINITY, f64::INFINITY);
            for &x in &j[lo..=hi] {
                jmax = jmax.max(x);
                jmin = jmin.min(x);
            }
            let slip: f64 = log[s..e_idx].iter().map(|r| (r.t_clutch * (r.w_eng - r.w_in)).abs() * H).sum();
            let a_max = log[s..=e_idx].iter().map(|r| r.a).fold(f64::NEG_INFINITY, f64::max);
            out.push(Event { t_start: log[s].t, t_end: log[e_idx].t, complete, jerk_max: jmax, jerk_min: jmin, slip_work: slip, a_max });
            k = e_idx + 1;
        } else {
            k += 1;
        }
    }
    out
}

/// Largest violation [km/h] of the regulation's speed band: 2 km/h beyond
/// the highest / lowest target within +-1 s (<= 0 means inside).
pub fn band_violation(log: &[Rec]) -> (f64, f64) {
    let w = (1.0 / H) as usize;
    let mut worst = f64::NEG_INFINITY;
    let mut t_worst = 0.0;
    for k in 0..log.len() {
        let lo = k.saturating_sub(w);
        let hi = (k + w).min(log.len() - 1);
        let (mut vmin, mut vmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in &log[lo..=hi] {
            vmin = vmin.min(r.v_target);
            vmax = vmax.max(r.v_target);
        }
        let v = log[k].v * 3.6;
        let viol = (v - (vmax * 3.6 + 2.0)).max((vmin * 3.6 - 2.0) - v);
        if viol > worst {
            worst = viol;
            t_worst = log[k].t;
        }
    }
    (worst, t_worst)
}

/// Largest plain speed error abs(v - v_target) [km/h] and its time.
pub fn max_plain_error(log: &[Rec]) -> (f64, f64) {
    log.iter().map(|r| ((r.v - r.v_target).abs() * 3.6, r.t)).fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

pub fn print_event(name: &str, e: &Event) {
    println!(
        "{name}: start {:.2} s end {:.2} s switch {:.2} s complete {} jerk [{:.2}, {:.2}] max|j| {:.2} m/s3 slip {:.1} J a_max {:.2} m/s2",
        e.t_start,
        e.t_end,
        e.switch_time(),
        e.complete,
        e.jerk_min,
        e.jerk_max,
        e.jerk_abs(),
        e.slip_work,
        e.a_max
    );
}

#[test]
fn butterworth_matches_reference_coefficients() {
    // scipy.signal.butter(2, 10, fs=100): b = [0.0675, 0.1349, 0.0675],
    // a = [1, -1.1430, 0.4128]
    let c = butter2(10.0, 100.0);
    assert!((c[0] - 0.067_455_273_889_071_9).abs() < 1e-9);
    assert!((c[3] + 1.142_980_502_539_901).abs() < 1e-9);
    assert!((c[4] - 0.412_801_598_096_188_8).abs() < 1e-9);
}

/// Start of the paper's E-to-H event in WLTC class 3b [s].
pub const T_PAPER: f64 = 606.85;

/// The event starting nearest `t` [s].
pub fn event_near(evs: &[Event], t: f64) -> Event {
    *evs.iter().min_by(|a, b| (a.t_start - t).abs().partial_cmp(&(b.t_start - t).abs()).unwrap()).expect("no E-to-H event")
}

/// Print the record between `t0` and `t1` [s], one line per step.
#[allow(dead_code)]
pub fn dump(log: &[Rec], t0: f64, t1: f64) {
    let j = jerk(log);
    for (k, r) in log.iter().enumerate() {
        if r.t >= t0 && r.t <= t1 {
            println!(
                "{:.2} m{} v{:.3} a{:.2} j{:.1} ne{:.0} ni{:.0} ngo{:.0} tw{:.2} Tsh{:.0} Tc{:.1} Te{:.1}/{:.1} Ti{:.1}/{:.1} Tt{:.1}/{:.1} cs{} ss{} Td{:.0}",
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
