//! Friction brake hydraulics (DESIGN section 3a): the torque the brakes
//! apply at the wheels follows the request `T_brake_req` (as it reaches
//! the brake/ESC unit over the bus) through
//!
//! request -> dead time -> first-order lag -> torque-rate limit,
//!
//! the rate limit acting on the applied torque itself (the lag's slope is
//! clamped to `rate_max`): the pressure build-up and release rate of the
//! hydraulic unit. Defaults and their sources are in the variable table:
//! - dead time `t_brake_dead` = 25 ms: valve switching and the pad
//!   clearance before the pressure acts, within the 20-30 ms of a
//!   brake-by-wire or ESC hydraulic unit;
//! - lag `tau_brake` = 70 ms: the caliper and line volume filling; a
//!   vacuum active booster builds its initial pressure "within 100 ms"
//!   (Volvo DSTC service information, active power brake booster);
//! - rate limit `dTdt_brake_max` = 30000 N.m/s: about 430 bar/s at about
//!   70 N.m/bar for the four brakes, a full 1 g braking torque (about
//!   6900 N.m for this car) in about 0.25 s: an electric brake booster's
//!   build-up (Reif (ed.), Brakes, Brake Control and Driver Assistance
//!   Systems, Bosch Professional Automotive Information, Springer Vieweg
//!   2014, describes the booster and ESC units).
//!
//! All three at their `ideal` values (dead time 0, lag 0, rate limit 0 =
//! none) skip this module: the request acts at once, as the brake of the
//! idealised plant.
//!
//! At standstill the brake holds by static friction: the applied torque is
//! the capacity of the wheel's Coulomb friction, which the driveline solves
//! implicitly (`driveline::solve`: the torque that would stop the wheel in
//! the substep, clamped to the capacity). While the wheels are at rest and
//! the applied brake torque plus the rolling resistance exceeds the torque
//! the half shafts drive them with, they stay at rest: no creep, no
//! roll-back.

use crate::actuator::{lag_step, DeadTime};
use crate::presets::IDEAL;
use serde::{Deserialize, Serialize};

/// Brake hydraulics parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BrakeParams {
    /// Dead time between the request reaching the brake unit and the
    /// first pressure rise [s].
    pub dead_time: f64,
    /// First-order lag of the applied torque [s].
    pub tau: f64,
    /// Largest rate of change of the applied torque [N.m/s]; 0: no limit.
    pub rate_max: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the friction brake hydraulics: name, value reference, unit, bounds,
    /// default, preset values and the source of the default.
    pub BrakeTable: BrakeParams + Default {
        dead_time = 0.025, real("t_brake_dead", 1130, "s", 0.0, 0.2).preset(IDEAL, 0.0),
            "friction brake dead time from the request reaching the brake unit to the first pressure rise (valve \
            switching, pad clearance); assumption: 25 ms, within the 20-30 ms of an ESC hydraulic unit or electric \
            brake booster (Reif (ed.), Brakes, Brake Control and Driver Assistance Systems, Springer Vieweg 2014) \
            (ideal preset: 0)";
        tau = 0.07, real("tau_brake", 1131, "s", 0.0, 1.0).preset(IDEAL, 0.0),
            "first-order lag of the applied brake torque (caliper and line volume filling); assumption: 70 ms, within \
            50-100 ms: an active brake booster builds its initial pressure within 100 ms (Volvo DSTC service \
            information) (ideal preset: 0)";
        rate_max = 30000.0, real("dTdt_brake_max", 1132, "N.m/s", 0.0, 1e9).preset(IDEAL, 0.0),
            "largest rate of change of the applied brake torque, rising and falling (0: no limit); assumption: 30000 \
            N.m/s, about 430 bar/s at about 70 N.m/bar for the four brakes, a 1 g braking torque in about 0.25 s as an \
            electric brake booster builds it (Reif (ed.), Brakes, Brake Control and Driver Assistance Systems, \
            Springer Vieweg 2014) (ideal preset: 0)";
    }
}

impl BrakeParams {
    /// No dead time, no lag, no rate limit: the request acts at once.
    #[inline]
    pub fn is_instant(&self) -> bool {
        self.dead_time == 0.0 && self.tau == 0.0 && self.rate_max == 0.0
    }
}

/// Brake hydraulics state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BrakeState {
    /// Torque applied at the wheels (total of the four brakes) [N.m], >= 0.
    pub t: f64,
    /// Dead time of the request.
    pub req: DeadTime,
}

impl Default for BrakeState {
    fn default() -> Self {
        BrakeState { t: 0.0, req: DeadTime::new(0.0) }
    }
}

impl BrakeState {
    /// Advance the applied torque over the substep from `t_now` [s] of
    /// length `h` [s]; the request enters the dead time through `req.push`.
    /// Returns the applied torque [N.m] (the wheel friction capacity of the
    /// substep, without the rolling resistance).
    #[inline]
    pub fn update(&mut self, p: &BrakeParams, t_now: f64, h: f64) -> f64 {
        let target = self.req.value_at(t_now, p.dead_time);
        let mut next = lag_step(self.t, target, p.tau, h);
        if p.rate_max > 0.0 {
            let dt_max = p.rate_max * h;
            next = next.clamp(self.t - dt_max, self.t + dt_max);
        }
        self.t = next.max(0.0);
        self.t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(p: &BrakeParams, s: &mut BrakeState, req: f64, t0: f64, n: usize) -> Vec<f64> {
        s.req.push(t0, req);
        (0..n).map(|k| s.update(p, t0 + k as f64 * 1e-3, 1e-3)).collect()
    }

    /// Nothing before the dead time; 63 % of a small step (the rate limit
    /// not reached) one time constant after it, within one substep.
    #[test]
    fn dead_time_then_lag() {
        let p = BrakeParams { dead_time: 0.025, tau: 0.07, rate_max: 30000.0 };
        let mut s = BrakeState::default();
        let y = run(&p, &mut s, 500.0, 0.0, 200);
        assert!(y[..25].iter().all(|&t| t == 0.0), "{:?}", &y[..26]);
        assert!(y[25] > 0.0);
        // y[k] is the torque at (k + 1) ms
        let k63 = y.iter().position(|&t| t >= 500.0 * (1.0 - (-1.0f64).exp())).unwrap();
        let t63 = (k63 + 1) as f64 * 1e-3;
        assert!((t63 - 0.095).abs() <= 1.5e-3, "63 % at {t63} s");
    }

    /// A large step rises no faster than the rate limit, and the release
    /// too; the torque never goes negative.
    #[test]
    fn rate_limit_both_ways() {
        let p = BrakeParams { dead_time: 0.0, tau: 0.01, rate_max: 30000.0 };
        let mut s = BrakeState::default();
        let y = run(&p, &mut s, 6000.0, 0.0, 400);
        for w in y.windows(2) {
            assert!(w[1] - w[0] <= 30.0 + 1e-9);
        }
        assert!((y[399] - 6000.0).abs() < 1e-6);
        let mut prev = s.t;
        let y = run(&p, &mut s, 0.0, 0.4, 400);
        for &t in &y {
            assert!(prev - t <= 30.0 + 1e-9 && t >= 0.0, "{prev} {t}");
            prev = t;
        }
        assert!(y[399] < 1e-3, "{}", y[399]);
    }

    #[test]
    fn instant_only_with_everything_off() {
        assert!(BrakeParams { dead_time: 0.0, tau: 0.0, rate_max: 0.0 }.is_instant());
        assert!(!BrakeParams { dead_time: 0.0, tau: 0.0, rate_max: 1e9 }.is_instant());
        assert!(!BrakeParams { dead_time: 0.01, tau: 0.0, rate_max: 0.0 }.is_instant());
    }
}
