//! Vehicle body and wheels: road load and friction brake (paper Table 2).
//!
//! Road load at the wheels F = m*g*(f*cos(a) + sin(a)) + 0.5*rho*Cd*A*v^2
//! on a road of grade tan(a):
//! - aerodynamic drag 0.5*rho*Cd*A*v*|v| is a smooth torque r*F_aero
//!   opposing the motion;
//! - gravity along the road m*g*sin(a)*r is a smooth torque against the
//!   forward direction (uphill; with it downhill);
//! - rolling resistance m*g*f*cos(a)*r and the friction brake T_brake (the torque
//!   the brake hydraulics apply, `brake`) act as one Coulomb-type wheel
//!   friction of capacity T_brake + m*g*f*r, solved
//!   implicitly by the driveline (the torque that would stop the wheel
//!   within the substep, clamped to the capacity). So neither pushes a
//!   standing car backwards, the brake holds it at standstill, and the
//!   speed never creeps through zero. This replaces a regularized
//!   sign(v) at v = 0.

use serde::{Deserialize, Serialize};

/// Vehicle parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleParams {
    /// Total mass [kg].
    pub m: f64,
    /// Wheel rolling radius [m].
    pub r: f64,
    /// Aerodynamic drag coefficient [-].
    pub cd: f64,
    /// Frontal area [m^2].
    pub a_front: f64,
    /// Rolling resistance coefficient [-].
    pub f_roll: f64,
    /// Air density [kg/m^3].
    pub rho: f64,
    /// Gravitational acceleration [m/s^2].
    pub g: f64,
    /// Road grade [-]: rise over run, positive uphill.
    pub grade: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the vehicle and its road load: name, value reference, unit, bounds,
    /// default, preset values and the source of the default.
    pub VehicleTable: VehicleParams + Default {
        m = 1889.0, real("m", 1100, "kg", 0.0, 1e5).above_min().tunable(),
            "total vehicle mass; paper Table 2";
        r = 0.371, real("r", 1101, "m", 0.0, 2.0).above_min(),
            "wheel rolling radius; paper Table 2";
        cd = 0.395, real("Cd", 1102, "1", 0.0, 2.0).tunable(),
            "aerodynamic drag coefficient; paper Table 2";
        a_front = 2.705, real("A_front", 1103, "m2", 0.0, 20.0),
            "frontal area; paper Table 2";
        f_roll = 0.014, real("f_roll", 1104, "1", 0.0, 0.5).tunable(),
            "rolling resistance coefficient; paper Table 2";
        rho = 1.2, real("rho_air", 1105, "kg/m3", 0.0, 2.0).tunable(),
            "air density; design suggestion (docs/design.md section 3)";
        g = 9.81, real("g", 1106, "m/s2", 0.0, 20.0),
            "gravitational acceleration; standard value";
        grade = 0.0, real("grade", 1107, "1", -0.3, 0.3).tunable(),
            "road grade, rise over run, positive uphill: gravity along the road and the rolling resistance's normal \
            force follow its angle; assumption: a flat road, as the WLTC is driven";
    }
}

impl VehicleParams {
    /// Aerodynamic drag torque at the wheels [N.m], signed like v (an
    /// opposing load: the wheel sees minus this).
    #[inline]
    pub fn aero_torque(&self, w_wheel: f64) -> f64 {
        let v = self.r * w_wheel;
        0.5 * self.rho * self.cd * self.a_front * v * v.abs() * self.r
    }

    /// Rolling resistance torque magnitude at the wheels [N.m], on the
    /// normal force of the grade.
    #[inline]
    pub fn rolling_torque(&self) -> f64 {
        self.m * self.g * self.f_roll * self.cos_grade() * self.r
    }

    /// Torque of gravity along the road at the wheels [N.m], against the
    /// forward direction uphill (a smooth load: the wheel sees minus this).
    #[inline]
    pub fn grade_torque(&self) -> f64 {
        if self.grade == 0.0 {
            0.0
        } else {
            self.m * self.g * self.grade.atan().sin() * self.r
        }
    }

    /// Cosine of the road's angle (1 on a flat road).
    #[inline]
    fn cos_grade(&self) -> f64 {
        if self.grade == 0.0 {
            1.0
        } else {
            self.grade.atan().cos()
        }
    }
}

/// Vehicle state beyond the wheel speed (kept by the driveline).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleState {
    /// Distance travelled [m].
    pub x: f64,
}

impl VehicleState {
    /// Advance the distance with the midpoint wheel speed [rad/s].
    #[inline]
    pub fn advance(&mut self, p: &VehicleParams, w_mid: f64, h: f64) {
        self.x += p.r * w_mid * h;
    }
}

#[cfg(test)]
mod tests {
    use crate::DhtPlant;
    use fmi_layer::{FmuModel, NoLog};

    /// Coast-down from 100 km/h, clutch open, S0 neutral, no torques: the
    /// plant must match an independent fine RK4 integration of
    /// m_eff*dv/dt = -(m*g*f + 0.5*rho*Cd*A*v^2), m_eff including the
    /// rotating inertia of what stays coupled to the wheels (wheels, axle,
    /// output shaft and TM through i0).
    #[test]
    fn coast_down_matches_road_load_ode() {
        let mut pl = DhtPlant::default();
        pl.p.v_start = 100.0 / 3.6;
        pl.p.sync_start = 0;
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.sync_cmd = 0;
        let vp = pl.p.vehicle;
        let s = pl.seg;
        let i0 = pl.p.driveline.i0;
        let m_eff = (s.i4 + s.i3 * i0 * i0) / (vp.r * vp.r);
        let f = |v: f64| -(vp.m * vp.g * vp.f_roll + 0.5 * vp.rho * vp.cd * vp.a_front * v * v) / m_eff;
        let mut v_ref = 100.0 / 3.6;
        let h_ref = 1e-4;
        let h = 0.01;
        let mut t = 0.0;
        let mut max_err: f64 = 0.0;
        let mut x_ref = 0.0;
        for k in 0..6000 {
            pl.do_step(t, h, &mut NoLog).unwrap();
            t += h;
            for _ in 0..100 {
                let k1 = f(v_ref);
                let k2 = f(v_ref + 0.5 * h_ref * k1);
                let k3 = f(v_ref + 0.5 * h_ref * k2);
                let k4 = f(v_ref + h_ref * k3);
                let dv = h_ref / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                x_ref += h_ref * (v_ref + 0.5 * dv);
                v_ref += dv;
            }
            if k > 100 {
                max_err = max_err.max((pl.y.v_veh - v_ref).abs());
            }
        }
        eprintln!(
            "coast-down 60 s: v {:.4} m/s (ref {:.4}), max |dv| {:.2e} m/s, x {:.2} m (ref {:.2})",
            pl.y.v_veh, v_ref, max_err, pl.y.x_veh, x_ref
        );
        assert!(max_err < 2e-3, "max speed error {max_err}");
        assert!((pl.y.x_veh - x_ref).abs() < 0.05, "distance {} vs {x_ref}", pl.y.x_veh);
        assert!(pl.y.e_residual.abs() < 1e-6 * pl.y.energy.e_road);
    }

    /// On a 10 % grade the brake holds the car once its torque has built;
    /// released, the car
    /// rolls back with the acceleration gravity minus rolling resistance
    /// gives the coupled inertia (an independent formula), and the energy
    /// audit stays closed with the grade's work booked in E_road.
    #[test]
    fn grade_holds_on_the_brake_and_rolls_back_without_it() {
        let mut pl = DhtPlant::default();
        pl.p.vehicle.grade = 0.1;
        pl.p.sync_start = 0;
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.sync_cmd = 0;
        pl.u.t_brake_req = 3000.0;
        let mut t = 0.0;
        // the car rolls back while the brake pressure builds (dead time
        // and lag), then stands
        for k in 0..200 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
            assert!(k < 50 || pl.y.v_veh.abs() < 1e-12, "moves on the brake at {t} s: {}", pl.y.v_veh);
        }
        pl.u.t_brake_req = 0.0;
        for _ in 0..200 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
        }
        let vp = pl.p.vehicle;
        let s = pl.seg;
        let i0 = pl.p.driveline.i0;
        let m_eff = (s.i4 + s.i3 * i0 * i0) / (vp.r * vp.r);
        let a = vp.grade.atan();
        let drive = vp.m * vp.g * (a.sin() - vp.f_roll * a.cos());
        // from rest after the brake's release (its lag and dead time end well within the first 0.5 s)
        let v = pl.y.v_veh;
        assert!(v < -0.5, "does not roll back: {v}");
        let a_meas = pl.y.a_veh;
        let a_ref = -(drive - 0.5 * vp.rho * vp.cd * vp.a_front * v * v) / m_eff;
        assert!((a_meas - a_ref).abs() < 0.02 * a_ref.abs(), "a {a_meas} against {a_ref}");
        let moved = pl.y.energy.e_road.abs() + pl.y.energy.e_brake;
        assert!(pl.y.e_residual.abs() < 1e-6 * moved, "residual {} of {moved}", pl.y.e_residual);
        assert!(pl.y.energy.e_road < 0.0, "rolling downhill the grade gives energy: {}", pl.y.energy.e_road);
    }

    /// The brake stops the car and holds it; no backward creep afterwards,
    /// even with a small drive torque below the holding capacity.
    #[test]
    fn brake_stops_and_holds_without_creep() {
        let mut pl = DhtPlant::default();
        pl.p.v_start = 5.0;
        pl.initialize(0.0, &mut NoLog).unwrap();
        pl.u.t_brake_req = 2000.0;
        let mut t = 0.0;
        for _ in 0..300 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
        }
        assert_eq!(pl.y.v_veh, 0.0);
        let x_stop = pl.y.x_veh;
        // a small reverse TM torque while braked: still no motion
        pl.u.t_tm_req = -20.0;
        for _ in 0..300 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
            assert!(pl.y.v_veh.abs() < 1e-12, "creep {}", pl.y.v_veh);
        }
        assert!((pl.y.x_veh - x_stop).abs() < 1e-9);
        // TM torque off, then brake released: rolling resistance alone does
        // not push the car back
        pl.u.t_tm_req = 0.0;
        for _ in 0..100 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
        }
        pl.u.t_brake_req = 0.0;
        for _ in 0..100 {
            pl.do_step(t, 0.01, &mut NoLog).unwrap();
            t += 0.01;
        }
        assert_eq!(pl.y.v_veh, 0.0);
        assert!(pl.y.e_residual.abs() < 1e-6 * pl.y.energy.e_brake);
    }
}
