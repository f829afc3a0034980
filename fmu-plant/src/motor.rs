//! ISG (P2, on the AMT input shaft through i1) and TM (P3, on the output
//! shaft through i2): the torque follows the request through the MCU's
//! response (DESIGN section 3a): dead time, torque-rate limit, first-order
//! lag, inside the torque / power / speed envelope (paper Table 1 for the
//! torque and speed limits; power limits are assumptions, see the params).
//!
//! request -> dead time -> envelope clamp -> rate limit -> lag -> envelope.
//!
//! The MCU's torque report (`T_isg_meas`, `T_tm_meas`) is its estimate of
//! the delivered torque, not the torque itself: T (1 + report_err) +
//! report_offset (an inverter estimates its torque from the phase currents
//! and a flux-linkage map; magnet temperature and saturation move it by a
//! few percent, a current-sensor offset adds a constant).

use crate::actuator::{lag_step, DeadTime, RPM};
use crate::presets::{HCU, IDEAL, NO_RATE_LIMIT};
use serde::{Deserialize, Serialize};

/// Electric machine parameters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MotorParams {
    /// Maximum torque at the motor shaft [N.m].
    pub t_max: f64,
    /// Maximum mechanical power [W] (motoring and generating).
    pub p_max: f64,
    /// Maximum speed [r/min]; above it the torque is zero.
    pub n_max: f64,
    /// Torque response time constant [s].
    pub tau: f64,
    /// Dead time between the request and the start of the response [s].
    pub dead_time: f64,
    /// Largest rate of change of the torque setpoint [N.m/s].
    pub rate_max: f64,
    /// Relative error of the MCU's torque report [-].
    pub report_err: f64,
    /// Offset of the MCU's torque report [N.m].
    pub report_offset: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the ISG (P2 motor): name, value reference, unit, bounds,
    /// default, preset values and the source of the default.
    pub IsgTable: MotorParams {
        t_max = 150.0, real("T_isg_max", 1040, "N.m", 0.0, 2000.0).above_min(),
            "ISG maximum torque; paper Table 1";
        p_max = 55e3, real("P_isg_max", 1041, "W", 0.0, 1e6).above_min(),
            "ISG maximum power; assumption: 55 kW, base speed 3500 rpm, typical P2 ISG of this torque class";
        n_max = 12000.0, real("n_isg_max", 1042, "rpm", 0.0, 30000.0).above_min(),
            "ISG maximum speed (zero torque above); paper Table 1";
        tau = 0.01, real("tau_isg", 1043, "s", 0.0, 1.0).in_presets(),
            "ISG torque lag; design suggestion (docs/design.md section 3): 10 ms";
        dead_time = 0.005, real("t_isg_dead", 1048, "s", 0.0, 0.1).preset(IDEAL, 0.0),
            "ISG torque dead time in its MCU; assumption: half a 10 ms MCU/CAN task period (vehicle-level torque \
            commands run at 5-10 ms periods, Walters et al., SAE 2014-01-0305)";
        rate_max = 8000.0, real("dTdt_isg_max", 1049, "N.m/s", 1.0, 1e9).preset(IDEAL, NO_RATE_LIMIT),
            "ISG torque-rate limit of its MCU; assumption: 8000 N.m/s, within the 5000-10000 N.m/s of PMSM drives \
            (ideal preset: 1e9, no limit)";
        report_err = 0.0, real("T_isg_report_err", 1150, "1", -0.5, 0.5).preset(IDEAL, 0.0).preset(HCU, 0.02),
            "relative error of the ISG MCU's torque estimate in T_isg_meas = T_isg*(1 + T_isg_report_err) + \
            T_isg_report_offset; assumption: an inverter estimates its torque from the phase currents and a \
            flux-linkage map to within a few percent (magnet temperature, saturation), +2 % (default and ideal preset: \
            0; the hcu preset sets the assumption)";
        report_offset = 0.0, real("T_isg_report_offset", 1151, "N.m", -50.0, 50.0)
            .preset(IDEAL, 0.0).preset(HCU, 0.5),
            "offset of the ISG MCU's torque estimate in T_isg_meas; assumption: a current-sensor offset, +0.5 N.m \
            (default and ideal preset: 0; the hcu preset sets the assumption)";
    }
}
fmi_layer::parameter_table! {
    /// The FMI parameters of the TM (P3 traction motor): name, value reference, unit, bounds,
    /// default, preset values and the source of the default.
    pub TmTable: MotorParams {
        t_max = 225.0, real("T_tm_max", 1044, "N.m", 0.0, 2000.0).above_min(),
            "TM maximum torque; paper Table 1";
        p_max = 130e3, real("P_tm_max", 1045, "W", 0.0, 1e6).above_min(),
            "TM maximum power; assumption: 130 kW, base speed about 5500 rpm, typical P3 traction motor of this torque \
            class";
        n_max = 12000.0, real("n_tm_max", 1046, "rpm", 0.0, 30000.0).above_min(),
            "TM maximum speed (zero torque above); paper Table 1";
        tau = 0.01, real("tau_tm", 1047, "s", 0.0, 1.0).in_presets(),
            "TM torque lag; design suggestion (docs/design.md section 3): 10 ms";
        dead_time = 0.005, real("t_tm_dead", 1051, "s", 0.0, 0.1).preset(IDEAL, 0.0),
            "TM torque dead time in its MCU; assumption as t_isg_dead";
        rate_max = 8000.0, real("dTdt_tm_max", 1052, "N.m/s", 1.0, 1e9).preset(IDEAL, NO_RATE_LIMIT),
            "TM torque-rate limit of its MCU; assumption as dTdt_isg_max";
        report_err = 0.0, real("T_tm_report_err", 1152, "1", -0.5, 0.5).preset(IDEAL, 0.0).preset(HCU, -0.02),
            "relative error of the TM MCU's torque estimate in T_tm_meas = T_tm*(1 + T_tm_report_err) + \
            T_tm_report_offset; assumption as T_isg_report_err, -2 % (the two MCUs err independently) (default and \
            ideal preset: 0; the hcu preset sets the assumption)";
        report_offset = 0.0, real("T_tm_report_offset", 1153, "N.m", -50.0, 50.0)
            .preset(IDEAL, 0.0).preset(HCU, -0.5),
            "offset of the TM MCU's torque estimate in T_tm_meas; assumption as T_isg_report_offset, -0.5 N.m (default \
            and ideal preset: 0; the hcu preset sets the assumption)";
    }
}

impl MotorParams {
    /// The MCU's report [N.m] of the delivered torque `t` [N.m]:
    /// t (1 + report_err) + report_offset; exactly `t` when both are 0.
    #[inline]
    pub fn report(&self, t: f64) -> f64 {
        if self.report_err == 0.0 && self.report_offset == 0.0 {
            t
        } else {
            t * (1.0 + self.report_err) + self.report_offset
        }
    }

    /// Torque limit [N.m] at motor speed `w` [rad/s]:
    /// min(t_max, p_max/|w|), zero above n_max.
    #[inline]
    pub fn torque_limit(&self, w: f64) -> f64 {
        let wa = w.abs();
        if wa > self.n_max * RPM {
            0.0
        } else if wa * self.t_max > self.p_max {
            self.p_max / wa
        } else {
            self.t_max
        }
    }
}

/// Electric machine state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MotorState {
    /// Torque delivered at the motor shaft [N.m].
    pub t: f64,
    /// Rate-limited torque setpoint [N.m].
    pub t_set: f64,
    /// Dead time of the request.
    pub req: DeadTime,
}

impl Default for MotorState {
    fn default() -> Self {
        MotorState { t: 0.0, t_set: 0.0, req: DeadTime::new(0.0) }
    }
}

impl MotorState {
    /// Advance the response over the substep from `t_now` [s] of length
    /// `h` [s] at motor speed `w` [rad/s], with the torque capability scaled
    /// by `derate` (1 = healthy); the request enters the dead time through
    /// `req.push`. Returns the delivered torque [N.m].
    #[inline(always)]
    pub fn update(&mut self, p: &MotorParams, t_now: f64, w: f64, h: f64, derate: f64) -> f64 {
        let lim = p.torque_limit(w) * derate;
        let target = self.req.value_at(t_now, p.dead_time).clamp(-lim, lim);
        let dt_max = p.rate_max * h;
        self.t_set = target.clamp(self.t_set - dt_max, self.t_set + dt_max);
        self.t = lag_step(self.t, self.t_set, p.tau, h).clamp(-lim, lim);
        self.t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tm() -> MotorParams {
        MotorParams {
            t_max: 225.0,
            p_max: 130e3,
            n_max: 12000.0,
            tau: 0.01,
            dead_time: 0.0,
            rate_max: 1e9,
            report_err: 0.0,
            report_offset: 0.0,
        }
    }

    fn run(p: &MotorParams, s: &mut MotorState, req: f64, t0: f64, n: usize) -> f64 {
        s.req.push(t0, req);
        let mut t = 0.0;
        for k in 0..n {
            t = s.update(p, t0 + k as f64 * 1e-3, 50.0, 1e-3, 1.0);
        }
        t
    }

    #[test]
    fn report_is_the_estimate() {
        let p = MotorParams { report_err: 0.02, report_offset: 0.5, ..tm() };
        assert_eq!(p.report(100.0), 102.5);
        assert_eq!(p.report(-100.0), -101.5);
        assert_eq!(tm().report(-0.0).to_bits(), (-0.0f64).to_bits(), "off: the torque itself, bit for bit");
    }

    #[test]
    fn envelope_torque_power_speed() {
        let p = tm();
        assert_eq!(p.torque_limit(100.0), 225.0);
        let w = 8000.0 * RPM;
        assert!((p.torque_limit(w) - 130e3 / w).abs() < 1e-9);
        assert_eq!(p.torque_limit(12001.0 * RPM), 0.0);
    }

    #[test]
    fn lag_reaches_request_in_a_few_time_constants() {
        let p = tm();
        let mut s = MotorState::default();
        let t = run(&p, &mut s, 100.0, 0.0, 10);
        // after one time constant about 63 % (backward Euler: a bit less)
        assert!(t > 55.0 && t < 66.0, "{t}");
        let t = run(&p, &mut s, 400.0, 0.01, 300);
        assert!((t - 225.0).abs() < 1e-6);
    }

    /// Dead time: nothing moves before it; rate limit: the setpoint rises
    /// no faster than rate_max.
    #[test]
    fn dead_time_and_rate_limit() {
        let p = MotorParams { dead_time: 0.005, rate_max: 8000.0, ..tm() };
        let mut s = MotorState::default();
        assert_eq!(run(&p, &mut s, 100.0, 0.0, 5), 0.0);
        let mut s = MotorState::default();
        run(&p, &mut s, 100.0, 0.0, 10);
        assert!((s.t_set - 5.0 * 8.0).abs() < 1e-9, "{}", s.t_set);
        let mut s = MotorState::default();
        s.req.push(0.0, 100.0);
        assert_eq!(s.update(&p, 0.006, 50.0, 1e-3, 0.5), 8.0 * 1e-3 / 0.011);
    }
}
