//! Energy audit of the plant.
//!
//! Sources: E_eng (engine crankshaft work, combustion minus friction,
//! compression included), E_isg, E_tm (motor shaft work). Stored: kinetic
//! energy of the four segments (vehicle translation in I4) plus half-shaft
//! spring energy. Losses: road load (aerodynamic drag and rolling
//! resistance), friction brake, clutch slip, half-shaft damping (with the
//! spring energy a backlash contact absorbs as it opens), synchronizer cone
//! slip, speed merges (clutch lock, synchronizer engagement).
//! E_residual = sources - (E_stored - E_stored(t0)) - losses.
//! Every work term is booked with the midpoint speeds of the integrator, so
//! the residual is round-off for any step (see `driveline`).

use crate::driveline::{Loads, Solution};
use serde::{Deserialize, Serialize};

/// Cumulative energies [J].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyState {
    pub e_eng: f64,
    pub e_isg: f64,
    pub e_tm: f64,
    pub e_road: f64,
    pub e_brake: f64,
    pub e_slip: f64,
    pub e_damp: f64,
    pub e_merge: f64,
    /// Synchronizer cone slip work [J].
    pub e_sync: f64,
    /// Stored energy at the start time [J].
    pub e_stored0: f64,
}

impl EnergyState {
    /// Book the work of one substep of length `h` [s] with the midpoint
    /// speeds of `sol` (exact for the integrator): the sources, the wheel
    /// friction split between the brake (the applied brake torque
    /// `t_brake` [N.m] of the wheel friction capacity) and the road, the
    /// clutch slip when `slipping`, damping and cone work. Returns the
    /// brake's share of the wheel friction.
    pub fn book(&mut self, loads: &Loads, sol: &Solution, t_brake: f64, slipping: bool, h: f64) -> f64 {
        let [w1m, w2m, w3m, w4m] = sol.wm;
        self.e_eng += (loads.t1 + sol.tf1) * w1m * h;
        self.e_isg += loads.t2 * w2m * h;
        self.e_tm += loads.t3 * w3m * h;
        let wheel_fric_loss = -sol.tf4 * w4m * h;
        let brake_share = if loads.c4 > 0.0 { t_brake / loads.c4 } else { 0.0 };
        self.e_brake += brake_share * wheel_fric_loss;
        self.e_road += (1.0 - brake_share) * wheel_fric_loss - loads.t4 * w4m * h;
        if slipping {
            self.e_slip += sol.t_c * (w1m - w2m) * h;
        }
        self.e_damp += sol.e_damp;
        self.e_sync += sol.e_cone;
        brake_share
    }

    /// Sum of the sources [J].
    #[inline]
    pub fn sources(&self) -> f64 {
        self.e_eng + self.e_isg + self.e_tm
    }

    /// Sum of the losses [J].
    #[inline]
    pub fn losses(&self) -> f64 {
        self.e_road + self.e_brake + self.e_slip + self.e_damp + self.e_merge + self.e_sync
    }

    /// Audit residual [J] given the current stored energy.
    #[inline]
    pub fn residual(&self, e_stored: f64) -> f64 {
        self.sources() - (e_stored - self.e_stored0) - self.losses()
    }
}

#[cfg(test)]
mod tests {
    use crate::actuator::RPM;
    use crate::DhtPlant;
    use fmi_layer::{FmuModel, NoLog};

    /// The inputs of the scripted run at `t` [s]; marks in `phases` the
    /// phases reached (C0 locked, S0 in gear 1, hybrid drive, stopped).
    fn script(pl: &mut DhtPlant, t: f64, phases: &mut [bool; 4]) {
        let u = &mut pl.u;
        if t < 8.0 {
            // E drive
            u.sync_cmd = 1;
            u.t_tm_req = 120.0;
            u.t_isg_req = 40.0;
        } else if t < 12.0 {
            // S0 to neutral, TM alone, crank with the clutch, ISG holds
            u.sync_cmd = 0;
            u.t_tm_req = 150.0;
            u.p_clutch_cmd = 0.1 * pl.p.clutch.p_max;
            u.ign_enable = true;
            let w_in_target = 1100.0 * RPM;
            u.t_isg_req = (5.0 * (w_in_target - pl.y.w_in)).clamp(-150.0, 150.0);
            u.t_eng_req = if pl.y.engine_state == fmi_layer::interface::EngineState::Running { 20.0 } else { 0.0 };
            if pl.y.clutch_state == fmi_layer::interface::ClutchState::Locked {
                phases[0] = true;
                u.p_clutch_cmd = pl.p.clutch.p_max;
            }
        } else if t < 16.0 {
            // ISG synchronizes the input shaft with gear 1, then engage
            let w_sync = pl.p.sync.ratio_gear1 * pl.y.w_out;
            u.t_isg_req = (10.0 * (w_sync - pl.y.w_in) + 15.0).clamp(-150.0, 150.0);
            u.t_eng_req = 14.0;
            u.sync_cmd = 1;
            if pl.y.sync_state == fmi_layer::interface::SyncState::Gear1 {
                phases[1] = true;
            }
        } else if t < 24.0 {
            // hybrid drive
            u.t_eng_req = 120.0;
            u.t_isg_req = 20.0;
            u.t_tm_req = 60.0;
            phases[2] = true;
        } else {
            // brake to a stop, regen on the TM, fuel cut, clutch open
            u.t_eng_req = 0.0;
            u.ign_enable = false;
            u.p_clutch_cmd = 0.0;
            u.t_isg_req = 0.0;
            u.t_tm_req = if pl.y.v_veh > 1.0 { -80.0 } else { 0.0 };
            u.t_brake_req = 3000.0;
            if pl.y.v_veh == 0.0 {
                phases[3] = true;
            }
        }
    }

    /// One line of the scripted run's trace (with PLANT_TRACE set).
    fn trace(t: f64, pl: &DhtPlant) {
        let y = &pl.y;
        eprintln!(
            "{t:6.2} v {:6.2} we {:7.1} wi {:7.1} wo*ig {:7.1} c{} s{} e{} Tc {:6.1} Te {:6.1} Tisg {:6.1} p {:.0}",
            y.v_veh,
            y.w_eng / RPM,
            y.w_in / RPM,
            y.w_out * 1.553 / RPM,
            y.clutch_state,
            y.sync_state,
            y.engine_state,
            y.t_clutch,
            y.t_eng,
            y.t_isg,
            y.p_clutch
        );
    }

    /// Scripted run: electric drive with TM and ISG, crank the engine with
    /// S0 in neutral, fire, lock, engage, drive hybrid, brake to a stop.
    /// The audit must close to better than 0.1 % of the energy moved.
    #[test]
    fn energy_balance_closes_on_scripted_run() {
        let mut pl = DhtPlant::default();
        pl.initialize(0.0, &mut NoLog).unwrap();
        let h = 0.01;
        let mut t = 0.0;
        let mut phases = [false; 4];
        while t < 45.0 {
            script(&mut pl, t, &mut phases);
            pl.do_step(t, h, &mut NoLog).unwrap();
            t += h;
            if std::env::var("PLANT_TRACE").is_ok() && ((t * 100.0).round() as i64) % 25 == 0 {
                trace(t, &pl);
            }
        }
        let y = &pl.y;
        let moved = y.energy.e_eng.abs()
            + y.energy.e_isg.abs()
            + y.energy.e_tm.abs()
            + y.energy.e_road
            + y.energy.e_brake
            + y.energy.e_slip
            + y.energy.e_damp
            + y.energy.e_merge;
        eprintln!(
            "energy audit: E_eng {:.1} E_isg {:.1} E_tm {:.1} stored {:.1} road {:.1} brake {:.1} slip {:.1} damp \
                {:.3} merge {:.3} residual {:.3e} J (moved {:.1} J, {:.2e} %)",
            y.energy.e_eng,
            y.energy.e_isg,
            y.energy.e_tm,
            y.e_stored,
            y.energy.e_road,
            y.energy.e_brake,
            y.energy.e_slip,
            y.energy.e_damp,
            y.energy.e_merge,
            y.e_residual,
            moved,
            100.0 * y.e_residual.abs() / moved
        );
        assert_eq!(phases, [true; 4], "scripted phases not all reached: {phases:?}");
        assert!(y.n_stall == 0);
        assert!(y.energy.e_slip > 0.0 && y.energy.e_merge > 0.0 && y.energy.e_brake > 0.0);
        assert!(y.e_residual.abs() < 1e-3 * moved, "residual {} of {moved}", y.e_residual);
    }
}
