//! TM direct torque feedforward (paper Section 3.3, Figure 9a): the TM, the
//! source closest to the wheels, fills the torque the engine and ISG side do
//! not deliver, from the controller's own knowledge of its commanded
//! torques, the engine's torque report and the ratios:
//!
//! `T_tm = (T_dem - ig*i0*(T_eng + i1*T_isg)) / (i2*i0)` with S0 engaged
//! (ig the engaged ratio), `T_tm = T_dem/(i2*i0)` in neutral.

use crate::driveline::Params as Driveline;

/// Wheel torque [N.m] delivered through S0 by engine torque `t_eng` and ISG
/// torque `t_isg` [N.m] in gear ratio `ig` (0 in neutral).
#[inline]
pub fn input_side_wheel_torque(dl: &Driveline, ig: f64, t_eng: f64, t_isg: f64) -> f64 {
    ig * dl.i0 * (t_eng + dl.i1 * t_isg)
}

/// TM torque [N.m] that makes the wheel torque equal `t_dem` [N.m], before
/// limits.
#[inline]
pub fn tm_fill(dl: &Driveline, t_dem: f64, ig: f64, t_eng: f64, t_isg: f64) -> f64 {
    (t_dem - input_side_wheel_torque(dl, ig, t_eng, t_isg)) / (dl.i2 * dl.i0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fill_closes_the_wheel_torque_balance() {
        let dl = Driveline::default();
        // neutral: TM carries everything
        let t = tm_fill(&dl, 1200.0, 0.0, 80.0, 20.0);
        assert!((t * dl.i2 * dl.i0 - 1200.0).abs() < 1e-9);
        // gear 1: sum of contributions equals the demand
        let (te, ti) = (60.0, -15.0);
        let t = tm_fill(&dl, 1200.0, dl.ig1, te, ti);
        let total = t * dl.i2 * dl.i0 + input_side_wheel_torque(&dl, dl.ig1, te, ti);
        assert!((total - 1200.0).abs() < 1e-9);
    }
}
