//! Driveline: the four inertia segments of paper Section 2 (corrected as in
//! docs/design.md section 3), the compliant half shafts and the substep solver.
//!
//! Segments and their speeds:
//! - I1 = J_e + J_cl, w1 = w_eng
//! - I2 = J_cr + J_m1*i1^2 + J_si + J_ti, w2 = w_in (ISG speed i1*w2)
//! - I3 = J_to + J_so + J_m2*i2^2, w3 = w_out (TM speed i2*w3)
//! - I4 = J_ra + J_w + m*r^2, w4 = w_wheel (v = r*w4)
//!
//! Equations (torques T_k on segment k, T_c clutch, T_s synchronizer at the
//! input shaft, T_sh half-shaft torque at the wheels):
//! - I1*dw1/dt = T_eng - T_c
//! - I2*dw2/dt = i1*T_isg + T_c - T_s
//! - I3*dw3/dt = i2*T_tm + i_g*T_s - T_sh/i0
//! - I4*dw4/dt = T_sh - T_road - T_brake
//! - dtheta0/dt = w3/i0 - w4, T_sh = k0*theta0 + c0*(w3/i0 - w4)
//!
//! Backlash (DESIGN section 3a) between the output shaft and the wheels:
//! theta0 is the relative angle, with a free zone of `backlash` [rad] at
//! the wheel side. Free: T_sh = 0. In contact on one flank the shaft acts
//! as spring and damper on the deflection from the contact angle; a
//! contact is entered when the free angle reaches an edge while closing
//! (the spring starts undeflected at that substep's angle) and left when
//! the deflection changes sign or the spring-damper would pull (a flank
//! can only push); the spring energy left at that moment is booked as
//! damping loss. Contact modes are frozen inside a substep and switched
//! between substeps, like the clutch modes. `backlash` = 0: always in
//! contact, the linear shaft.
//!
//! A locked clutch (w1 = w2) and an engaged synchronizer (w2 = i_g*w3) merge
//! segments into rigid bodies; T_c and T_s are then constraint torques
//! computed from the segment equations after the solve.
//!
//! Integration: implicit midpoint rule over the substep with the external
//! torques frozen at the substep start. For this linear system it is
//! A-stable (the stiff half-shaft mode needs no step restriction) and its
//! discrete energy balance is exact: the change of kinetic plus spring
//! energy equals h * sum(T_k * w_k,mid) - h*c0*(dtheta_mid)^2, so booking
//! every work term with the midpoint speeds closes the audit to round-off.
//! Coulomb-type elements (engine friction, wheel brake + rolling resistance)
//! are solved implicitly (the torque that stops the body within the step,
//! clamped to the capacity): they hold at standstill and never reverse the
//! motion.

use crate::presets::IDEAL;
use crate::vehicle::VehicleParams;
use serde::{Deserialize, Serialize};

/// Driveline parameters (inertias [kg.m^2], ratios [-], shaft stiffness
/// [N.m/rad] and damping [N.m.s/rad]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DrivelineParams {
    /// Engine and flywheel (with accessories).
    pub j_e: f64,
    /// Clutch driving disc.
    pub j_cl: f64,
    /// Clutch driven disc.
    pub j_cr: f64,
    /// ISG rotor with its gear.
    pub j_m1: f64,
    /// Input shaft plus transmission input (J_si + J_ti).
    pub j_si_ti: f64,
    /// Transmission output plus output shaft (J_to + J_so).
    pub j_to_so: f64,
    /// TM rotor with its gear.
    pub j_m2: f64,
    /// Rear axle / differential.
    pub j_ra: f64,
    /// Wheels (all four).
    pub j_w: f64,
    /// ISG reduction ratio (ISG speed / input shaft speed).
    pub i1: f64,
    /// TM reduction ratio (TM speed / output shaft speed).
    pub i2: f64,
    /// Final drive ratio (output shaft speed / wheel speed).
    pub i0: f64,
    /// Half-shaft stiffness (both shafts) at the wheel side.
    pub k0: f64,
    /// Half-shaft damping (both shafts) at the wheel side.
    pub c0: f64,
    /// Backlash between output shaft and wheels, total free angle at the
    /// wheel side [rad].
    pub backlash: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the driveline (inertias, ratios, half shafts, backlash): name, value reference, unit,
    /// bounds, default, preset values and the source of the default.
    pub DrivelineTable: DrivelineParams + Default {
        i1 = 1.644, real("i1", 1063, "1", 0.0, 20.0).above_min(),
            "ISG reduction ratio; paper Table 1";
        i2 = 2.024, real("i2", 1064, "1", 0.0, 20.0).above_min(),
            "TM reduction ratio; paper Table 1";
        i0 = 3.941, real("i0", 1065, "1", 0.0, 20.0).above_min(),
            "final drive ratio; paper Table 2";
        j_e = 0.15, real("J_e", 1080, "kg.m2", 0.0, 100.0).above_min(),
            "engine and flywheel inertia; design suggestion (docs/design.md section 3): cranks 0-751 rpm in about 0.3 \
                s \
            at 58 N.m";
        j_cl = 0.015, real("J_cl", 1081, "kg.m2", 0.0, 100.0).above_min(),
            "clutch driving disc inertia; design suggestion (docs/design.md section 3)";
        j_cr = 0.008, real("J_cr", 1082, "kg.m2", 0.0, 100.0).above_min(),
            "clutch driven disc inertia; design suggestion (docs/design.md section 3)";
        j_m1 = 0.035, real("J_isg", 1083, "kg.m2", 0.0, 100.0).above_min(),
            "ISG rotor inertia (J_m1, reflected with i1^2); design suggestion (docs/design.md section 3)";
        j_si_ti = 0.01, real("J_si_ti", 1084, "kg.m2", 0.0, 100.0).above_min(),
            "input shaft plus transmission input inertia J_si + J_ti; design suggestion (docs/design.md section 3)";
        j_to_so = 0.018, real("J_to_so", 1085, "kg.m2", 0.0, 100.0).above_min(),
            "transmission output plus output shaft inertia J_to + J_so; design suggestion (docs/design.md section 3)";
        j_m2 = 0.05, real("J_tm", 1086, "kg.m2", 0.0, 100.0).above_min(),
            "TM rotor inertia (J_m2, reflected with i2^2); design suggestion (docs/design.md section 3)";
        j_ra = 0.08, real("J_ra", 1087, "kg.m2", 0.0, 100.0).above_min(),
            "rear axle / differential inertia; design suggestion (docs/design.md section 3)";
        j_w = 4.4, real("J_w", 1088, "kg.m2", 0.0, 100.0).above_min(),
            "inertia of the four wheels; design suggestion (docs/design.md section 3): 4 x 1.1";
        k0 = 12000.0, real("k0", 1089, "N.m/rad", 0.0, 1e7).above_min(),
            "half-shaft stiffness (both shafts); design suggestion (docs/design.md section 3): shuffle mode 5-9 Hz";
        c0 = 60.0, real("c0", 1090, "N.m.s/rad", 0.0, 1e5),
            "half-shaft damping (both shafts); design suggestion (docs/design.md section 3): damping ratio about 0.1";
        backlash = 1.0f64.to_radians(), real("backlash", 1091, "rad", 0.0, 0.2).preset(IDEAL, 0.0),
            "driveline backlash between output shaft and wheels, total free angle at the wheel side; assumption: about \
            1 deg for gears, differential and joints of a passenger-car driveline";
    }
}

/// Segment inertias [kg.m^2] derived from the parameters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Segments {
    pub i1: f64,
    pub i2: f64,
    pub i3: f64,
    pub i4: f64,
}

impl Segments {
    pub fn new(d: &DrivelineParams, v: &VehicleParams) -> Self {
        Segments {
            i1: d.j_e + d.j_cl,
            i2: d.j_cr + d.j_m1 * d.i1 * d.i1 + d.j_si_ti,
            i3: d.j_to_so + d.j_m2 * d.i2 * d.i2,
            i4: d.j_ra + d.j_w + v.m * v.r * v.r,
        }
    }
}

/// Continuous state of the driveline.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DrivelineState {
    /// Engine speed [rad/s].
    pub w1: f64,
    /// Input shaft speed [rad/s].
    pub w2: f64,
    /// Output shaft speed [rad/s].
    pub w3: f64,
    /// Wheel speed [rad/s].
    pub w4: f64,
    /// Half-shaft relative angle at the wheel side [rad] (twist plus the
    /// angle in the backlash).
    pub theta: f64,
    /// Backlash contact: +1 drive flank, -1 coast flank, 0 free.
    pub contact: i8,
    /// Angle at which the current contact began (spring undeflected) [rad].
    pub offset: f64,
}

impl DrivelineState {
    /// Spring deflection of the half shaft [rad] (0 when free).
    #[inline]
    pub fn deflection(&self) -> f64 {
        if self.contact != 0 {
            self.theta - self.offset
        } else {
            0.0
        }
    }

    /// Kinetic energy of all segments plus spring energy [J].
    #[inline]
    pub fn energy(&self, s: &Segments, k0: f64) -> f64 {
        let d = self.deflection();
        0.5 * (s.i1 * self.w1 * self.w1
            + s.i2 * self.w2 * self.w2
            + s.i3 * self.w3 * self.w3
            + s.i4 * self.w4 * self.w4
            + k0 * d * d)
    }

    /// Half-shaft torque [N.m].
    #[inline]
    pub fn shaft_torque(&self, d: &DrivelineParams) -> f64 {
        if self.contact != 0 {
            d.k0 * self.deflection() + d.c0 * (self.w3 / d.i0 - self.w4)
        } else {
            0.0
        }
    }
}

/// External loads of one substep, frozen at its start.
#[derive(Debug, Clone, Copy, Default)]
pub struct Loads {
    /// Source torque on segment 1 (combustion, compression) [N.m].
    pub t1: f64,
    /// Engine friction capacity [N.m].
    pub c1: f64,
    /// ISG torque reflected to the input shaft, i1*T_isg [N.m].
    pub t2: f64,
    /// TM torque reflected to the output shaft, i2*T_tm [N.m].
    pub t3: f64,
    /// Smooth wheel load (minus the aerodynamic drag and grade torques) [N.m].
    pub t4: f64,
    /// Wheel friction capacity (brake + rolling resistance) [N.m].
    pub c4: f64,
}

/// One substep to solve: the state at its start, the loads frozen at its
/// start and its length `h` [s].
#[derive(Debug, Clone, Copy)]
pub struct Substep {
    pub start: DrivelineState,
    pub loads: Loads,
    pub h: f64,
}

/// Clutch and synchronizer configuration of one substep.
#[derive(Debug, Clone, Copy)]
pub struct Link {
    /// Clutch locked (w1 = w2).
    pub locked: bool,
    /// Clutch torque when not locked (slip torque, 0 when open) [N.m].
    pub t_c: f64,
    /// Engaged gear ratio, `None` in neutral.
    pub ratio: Option<f64>,
    /// Synchronizer cone in neutral: (ratio of the target gear, cone torque
    /// at the input shaft [N.m], positive braking the input shaft).
    pub cone: Option<(f64, f64)>,
}

/// Result of one substep.
#[derive(Debug, Clone, Copy, Default)]
pub struct Solution {
    pub next: DrivelineState,
    /// Midpoint speeds of the segments [rad/s].
    pub wm: [f64; 4],
    /// Engine friction torque applied (signed) [N.m].
    pub tf1: f64,
    /// Wheel friction torque applied (signed) [N.m].
    pub tf4: f64,
    /// Clutch torque, engine to input shaft [N.m].
    pub t_c: f64,
    /// Synchronizer torque at the input shaft [N.m] (0 in neutral).
    pub t_s: f64,
    /// Midpoint half-shaft relative speed w3/i0 - w4 [rad/s].
    pub d_mid: f64,
    /// Midpoint half-shaft torque [N.m].
    pub t_sh: f64,
    /// Half-shaft damping loss of the substep [J] (with the spring energy
    /// absorbed when a backlash contact opens).
    pub e_damp: f64,
    /// Cone slip work of the substep [J].
    pub e_cone: f64,
}

/// Spring and damper of the half shaft in one substep: stiffness [N.m/rad],
/// damping [N.m.s/rad] and the deflection at the substep start [rad].
#[derive(Debug, Clone, Copy)]
struct Shaft {
    k: f64,
    c: f64,
    th: f64,
}

/// Engine friction regularization speed used only when the engine is part
/// of the body coupled to the half shaft (clutch locked and gear engaged)
/// [rad/s].
const W_REG_ENGINE: f64 = 0.5;

/// Implicit Coulomb friction on a free body: inertia `j`, speed `w`, other
/// torque `f`, capacity `c`. Returns (new speed, friction torque).
#[inline]
fn free_body(j: f64, w: f64, f: f64, c: f64, h: f64) -> (f64, f64) {
    let w_free = w + h * f / j;
    let t_stop = -j * w_free / h;
    if t_stop.abs() <= c {
        (0.0, t_stop)
    } else {
        let tf = c.copysign(t_stop);
        (w + h * (f + tf) / j, tf)
    }
}

/// A body of one substep: its inertia [kg.m^2] and the torque on it [N.m]
/// (without the half-shaft torque).
#[derive(Debug, Clone, Copy)]
struct Body {
    j: f64,
    t: f64,
}

/// Midpoint solve over `step` of the output-side body `out` coupled
/// through the half shaft (final drive `i0`) to the wheel body `wheel`. Returns midpoint
/// speeds (a, b), the midpoint relative speed and the half-shaft torque.
#[inline]
fn shaft_mid(i0: f64, sh: &Shaft, out: Body, wheel: Body, step: &Substep) -> (f64, f64, f64, f64) {
    let (st, h) = (&step.start, step.h);
    let Body { j: j3, t: f3 } = out;
    let Body { j: i4, t: f4 } = wheel;
    let hh = 0.5 * h;
    let d0 = st.w3 / i0 - st.w4 + hh / (j3 * i0) * f3 - hh / i4 * f4;
    let beta = hh * (1.0 / (j3 * i0 * i0) + 1.0 / i4);
    let g = sh.k * hh + sh.c;
    let tm = (sh.k * sh.th + g * d0) / (1.0 + g * beta);
    let a = st.w3 + hh / j3 * (f3 - tm / i0);
    let b = st.w4 + hh / i4 * (f4 + tm);
    (a, b, a / i0 - b, tm)
}

/// Solve one substep with the clutch and synchronizer `link`, with the
/// backlash contact modes.
#[inline(always)]
pub fn solve(seg: &Segments, d: &DrivelineParams, step: &Substep, link: &Link) -> Solution {
    let (st, h) = (&step.start, step.h);
    if d.backlash <= 0.0 {
        let sh = Shaft { k: d.k0, c: d.c0, th: st.theta };
        let mut sol = solve_mode(seg, d, &sh, step, link);
        sol.e_damp = d.c0 * sol.d_mid * sol.d_mid * h;
        return sol;
    }
    let s = st.contact as f64;
    if st.contact != 0 {
        let sh = Shaft { k: d.k0, c: d.c0, th: st.theta - st.offset };
        let mut sol = solve_mode(seg, d, &sh, step, link);
        if sol.t_sh * s >= 0.0 {
            sol.e_damp = d.c0 * sol.d_mid * sol.d_mid * h;
            let defl = sol.next.theta - st.offset;
            if defl * s < 0.0 {
                // the flank opens inside the substep: its spring energy is lost
                sol.next.contact = 0;
                sol.e_damp += 0.5 * d.k0 * defl * defl;
            }
            return sol;
        }
    }
    // free flight through the backlash (or a contact that would pull)
    let sh = Shaft { k: 0.0, c: 0.0, th: 0.0 };
    let mut sol = solve_mode(seg, d, &sh, step, link);
    sol.next.contact = 0;
    sol.next.offset = 0.0;
    if st.contact != 0 {
        let d0 = st.theta - st.offset;
        sol.e_damp = 0.5 * d.k0 * d0 * d0;
    }
    let half = 0.5 * d.backlash;
    let closing = sol.d_mid;
    if (sol.next.theta >= half && closing > 0.0) || (sol.next.theta <= -half && closing < 0.0) {
        sol.next.contact = if closing > 0.0 { 1 } else { -1 };
        sol.next.offset = sol.next.theta;
    }
    sol
}

/// Solve one substep with the half-shaft mode `sh`.
#[inline(always)]
fn solve_mode(seg: &Segments, d: &DrivelineParams, sh: &Shaft, step: &Substep, link: &Link) -> Solution {
    let (st, ld, h) = (&step.start, &step.loads, step.h);
    let mut n = *st;
    let mut wm = [0.0; 4];
    let tf1;
    let (r_cone, t_cone) = match (link.ratio, link.cone) {
        (None, Some(c)) => c,
        _ => (0.0, 0.0),
    };
    // Output-side body: inertia and torque referred to w3.
    let (j3, f3);
    match (link.locked, link.ratio) {
        (false, None) => {
            let (w1n, tf) = free_body(seg.i1, st.w1, ld.t1 - link.t_c, ld.c1, h);
            tf1 = tf;
            n.w1 = w1n;
            n.w2 = st.w2 + h * (ld.t2 + link.t_c - t_cone) / seg.i2;
            j3 = seg.i3;
            f3 = ld.t3 + r_cone * t_cone;
        }
        (false, Some(r)) => {
            let (w1n, tf) = free_body(seg.i1, st.w1, ld.t1 - link.t_c, ld.c1, h);
            tf1 = tf;
            n.w1 = w1n;
            j3 = seg.i3 + r * r * seg.i2;
            f3 = ld.t3 + r * (ld.t2 + link.t_c);
        }
        (true, None) => {
            let (w12n, tf) = free_body(seg.i1 + seg.i2, st.w1, ld.t1 + ld.t2 - t_cone, ld.c1, h);
            tf1 = tf;
            n.w1 = w12n;
            n.w2 = w12n;
            j3 = seg.i3;
            f3 = ld.t3 + r_cone * t_cone;
        }
        (true, Some(r)) => {
            tf1 = -ld.c1 * (st.w1 / W_REG_ENGINE).clamp(-1.0, 1.0);
            j3 = seg.i3 + r * r * (seg.i1 + seg.i2);
            f3 = ld.t3 + r * (ld.t1 + tf1 + ld.t2);
        }
    }
    // Half shaft and wheel with implicit wheel friction: w4_new is affine
    // in the wheel torque; first without friction, then with the clamped
    // torque that would stop the wheel.
    let (_, b_free, _, _) = shaft_mid(d.i0, sh, Body { j: j3, t: f3 }, Body { j: seg.i4, t: ld.t4 }, step);
    let w4_free = 2.0 * b_free - st.w4;
    let hh = 0.5 * h;
    let beta = hh * (1.0 / (j3 * d.i0 * d.i0) + 1.0 / seg.i4);
    let g = sh.k * hh + sh.c;
    let db_df = hh / seg.i4 * (1.0 - g * hh / seg.i4 / (1.0 + g * beta));
    let t_stop = -w4_free / (2.0 * db_df);
    let (tf4, stuck) = if t_stop.abs() <= ld.c4 { (t_stop, true) } else { (ld.c4.copysign(t_stop), false) };
    let (a, b, dm, t_sh) = shaft_mid(d.i0, sh, Body { j: j3, t: f3 }, Body { j: seg.i4, t: ld.t4 + tf4 }, step);
    n.w3 = 2.0 * a - st.w3;
    n.w4 = if stuck { 0.0 } else { 2.0 * b - st.w4 };
    n.theta = st.theta + h * dm;
    wm[2] = a;
    wm[3] = b;
    if let Some(r) = link.ratio {
        n.w2 = r * n.w3;
        if link.locked {
            n.w1 = n.w2;
        }
    }
    wm[0] = 0.5 * (st.w1 + n.w1);
    wm[1] = 0.5 * (st.w2 + n.w2);
    // Constraint torques from the segment equations.
    let t_c = if link.locked { ld.t1 + tf1 - seg.i1 * (n.w1 - st.w1) / h } else { link.t_c };
    let t_s = if link.ratio.is_some() { ld.t2 + t_c - seg.i2 * (n.w2 - st.w2) / h } else { t_cone };
    let e_cone = t_cone * (wm[1] - r_cone * wm[2]) * h;
    Solution { next: n, wm, tf1, tf4, t_c, t_s, d_mid: dm, t_sh, e_damp: 0.0, e_cone }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DhtPlant;

    fn setup() -> (Segments, DrivelineParams) {
        let pl = DhtPlant::default();
        (Segments::new(&pl.p.driveline, &pl.p.vehicle), pl.p.driveline)
    }

    #[test]
    fn segment_inertias_follow_design() {
        let (s, _) = setup();
        assert!((s.i1 - 0.165).abs() < 1e-12);
        assert!((s.i2 - (0.008 + 0.035 * 1.644 * 1.644 + 0.01)).abs() < 1e-12);
        assert!((s.i4 - (0.08 + 4.4 + 1889.0 * 0.371 * 0.371)).abs() < 1e-9);
    }

    /// Free shuffle oscillation, no damping: energy is conserved exactly by
    /// the midpoint rule and the frequency is the analytic one.
    #[test]
    fn shuffle_mode_energy_and_frequency() {
        let (s, mut d) = setup();
        d.c0 = 0.0;
        d.backlash = 0.0;
        let st0 = DrivelineState { w3: 100.0, w4: 100.0 / d.i0 + 0.5, contact: 1, ..Default::default() };
        let link = Link { locked: false, t_c: 0.0, ratio: None, cone: None };
        let ld = Loads::default();
        let mut st = st0;
        let e0 = st.energy(&s, d.k0);
        let h = 1e-3;
        let mut crossings = Vec::new();
        let mut last = st.theta;
        for k in 0..5000 {
            st = solve(&s, &d, &Substep { start: st, loads: ld, h }, &link).next;
            if last < 0.0 && st.theta >= 0.0 {
                crossings.push(k as f64 * h);
            }
            last = st.theta;
        }
        let e1 = st.energy(&s, d.k0);
        assert!((e1 - e0).abs() < 1e-9 * e0, "{e0} {e1}");
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let m_red = 1.0 / (1.0 / (s.i3 * d.i0 * d.i0) + 1.0 / s.i4);
        let f_exact = (d.k0 / m_red).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((1.0 / period - f_exact).abs() < 0.02 * f_exact, "{} vs {f_exact}", 1.0 / period);
    }
}
