//! The coordinated E-to-H strategy (paper Sections 3.1-3.4, DESIGN.md
//! section 4). Stages:
//!
//! 2. trigger: the ISG is unloaded (the TM fills), S0 goes to neutral, the TM
//!    carries the whole demand by feedforward (Section 3.3), C0 is set to
//!    `p_crank_frac` (10 %) of p_max to crank the engine; the ISG under ADRC
//!    lowers the input shaft to `n_in_crank` (the paper's "ISG speed dropped
//!    rapidly"), which cuts slip speed and slip work, and holds it against
//!    the clutch drag (Section 3.2; feedforward of the clutch torque
//!    estimated from the measured pressure, the paper's "feedforward
//!    compensation" of T0);
//! 3. the engine fires at 751 r/min; the adaptive fuzzy PI (Section 3.1)
//!    drives w_eng toward w_in;
//! 4. abs(dn across C0) < 20 r/min: C0 locks (pressure ramp); the ADRC
//!    brings dw2 = w_in - ig*w_out to zero;
//! 5. abs(dn across S0) < 20 r/min: S0 engages, the ISG command is held;
//! 6. torques redistributed to engine + ISG + TM at limited rates
//!    (`controller::redistribute`).
//!
//! Gear shifts in hybrid use the same ADRC for the ISG speed
//! synchronization (with C0 locked: `b0_locked`).

use crate::adrc;
use crate::controller::{redistribute, CommonParams, ControllerInputs, Core, Strategy};
use crate::driveline::{rate_limit, RPM};
use crate::fuzzy_pi;
use crate::mode::Mode;
use crate::split;
use serde::{Deserialize, Serialize};

/// Parameters of the coordinated strategy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Engine speed fuzzy PI (input rad/s, output N.m).
    pub fuzzy: fuzzy_pi::Params,
    /// ISG ADRC with C0 open (b0 = i1/I2 = 14.6 rad/s^2 per N.m).
    pub adrc: adrc::Params,
    /// ADRC plant gain with C0 locked, i1/(I1 + I2) [rad/s^2 per N.m].
    pub b0_locked: f64,
    /// Limit of the ADRC output, the ISG torque rate [N.m/s].
    pub t_isg_rate_max: f64,
    /// Clutch pressure while cranking, fraction of p_max (paper: 10 %).
    pub p_crank_frac: f64,
    /// Input-shaft speed held while cranking [r/min] (at most ig*w_out).
    pub n_in_crank: f64,
    /// Weight of the clutch-torque feedforward on the ISG [-].
    pub k_ff_clutch: f64,
    /// Engine request preset at ignition [N.m].
    pub t_eng_start: f64,
}

impl Default for Params {
    fn default() -> Self {
        let dl = crate::driveline::Params::default();
        Params {
            fuzzy: fuzzy_pi::Params { kp0: 1.0, ki0: 6.0, beta_p: 0.1, beta_i: 0.5, k_e: 0.2, k_ec: 0.02, u_min: 0.0, u_max: 120.0 },
            adrc: adrc::Params { b0: dl.i1 / dl.inertia_2, ..Default::default() },
            b0_locked: dl.i1 / (dl.inertia_1 + dl.inertia_2),
            t_isg_rate_max: 5000.0,
            p_crank_frac: 0.10,
            n_in_crank: 800.0,
            k_ff_clutch: 1.0,
            t_eng_start: 20.0,
        }
    }
}

/// State of the coordinated strategy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub adrc: adrc::State,
    pub fuzzy: fuzzy_pi::State,
    /// Integrated ADRC output: ISG torque without feedforward [N.m].
    pub t_int: f64,
    /// Clutch-torque feedforward on the ISG [N.m].
    pub t_ff: f64,
    /// ADRC running.
    pub adrc_on: bool,
}

/// Coordinated strategy: parameters and state.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Coordinated {
    pub p: Params,
    pub st: State,
}

impl Coordinated {
    /// ISG torque from the ADRC tracking `setpoint` for dw2 [rad/s].
    fn adrc_isg(&mut self, p: &CommonParams, u: &ControllerInputs, dw2: f64, setpoint: f64, h: f64) -> f64 {
        let dl = &p.driveline;
        let mut ap = self.p.adrc;
        if u.clutch_state == 2 {
            ap.b0 = self.p.b0_locked;
        }
        let lim = dl.isg_limit(u.w_in);
        // clutch torque on the input shaft ~ capacity*sign(w_eng - w_in)
        let ff = if u.clutch_state == 1 {
            let t_c = p.clutch.capacity(u.p_clutch) * (u.w_eng - u.w_in).signum();
            -self.p.k_ff_clutch * t_c / dl.i1
        } else {
            0.0
        };
        if u.clutch_state == 2 && self.st.t_ff != 0.0 {
            // bumpless at lock: the feedforward moves into the integrator
            self.st.t_int += self.st.t_ff;
        }
        self.st.t_ff = ff;
        let u_raw = self.st.adrc.control(&ap, setpoint, h).clamp(-self.p.t_isg_rate_max, self.p.t_isg_rate_max);
        let t_int_old = self.st.t_int;
        self.st.t_int = (self.st.t_int + h * u_raw).clamp(-lim - ff, lim - ff);
        let u_applied = (self.st.t_int - t_int_old) / h;
        self.st.adrc.observe(&ap, dw2, u_applied, h);
        (self.st.t_int + ff).clamp(-lim, lim)
    }

    fn start_adrc(&mut self, dw2: f64, t_isg_now: f64) {
        self.st.adrc.reset(dw2, 0.0);
        self.st.t_int = t_isg_now;
        self.st.t_ff = 0.0;
        self.st.adrc_on = true;
    }
}

impl Strategy for Coordinated {
    fn validate(&self) -> Result<(), String> {
        self.p.fuzzy.validate("fuzzy PI")?;
        self.p.adrc.validate()?;
        if !(self.p.b0_locked > 0.0 && self.p.t_isg_rate_max > 0.0) {
            return Err("b0_locked and T_isg_rate_max must be > 0".into());
        }
        if !(self.p.p_crank_frac > 0.0 && self.p.p_crank_frac <= 1.0) {
            return Err("p_crank_frac must be in (0, 1]".into());
        }
        Ok(())
    }

    fn e2h_step(&mut self, core: &mut Core, p: &CommonParams, u: &ControllerInputs, h: f64) {
        let dl = &p.driveline;
        let g = core.gear_target;
        let ig = dl.ig(g);
        let dw2 = u.w_in - ig * u.w_out;
        let dw2_crank = (self.p.n_in_crank * RPM - ig * u.w_out).min(0.0);
        core.cmd.ign = true;
        match core.mode {
            Mode::Trigger => {
                if core.entered {
                    self.st = State::default();
                    self.st.fuzzy.reset(self.p.t_eng_start);
                }
                core.cmd.t_eng = self.p.t_eng_start;
                if u.sync_state != 0 {
                    // unload the ISG in gear, the TM takes over, then neutral
                    core.cmd.t_isg = rate_limit(core.cmd.t_isg, 0.0, p.ramp.t_isg_unload_rate, h);
                    let f = split::fill_motors_and_brake(dl, core.t_dem, dl.ig(u.sync_state), 0.0, core.cmd.t_isg, false, u.w_in, u.w_out);
                    core.cmd.t_tm = f.t_tm;
                    core.cmd.t_brake = f.t_brake;
                    core.cmd.sync = if core.cmd.t_isg.abs() < 1.0 { 0 } else { u.sync_state };
                    core.clutch.update(&p.clutch, 0.0, f64::INFINITY, h);
                    return;
                }
                if !self.st.adrc_on {
                    self.start_adrc(dw2, core.cmd.t_isg);
                }
                core.clutch.update(&p.clutch, self.p.p_crank_frac, f64::INFINITY, h);
                core.cmd.t_isg = self.adrc_isg(p, u, dw2, dw2_crank, h);
            }
            Mode::SpeedRegulation => {
                if !self.st.adrc_on {
                    self.start_adrc(dw2, core.cmd.t_isg);
                }
                core.cmd.t_eng = self.st.fuzzy.update(&self.p.fuzzy, u.w_in - u.w_eng, 0.0, h);
                core.clutch.update(&p.clutch, self.p.p_crank_frac, f64::INFINITY, h);
                core.cmd.t_isg = self.adrc_isg(p, u, dw2, dw2_crank, h);
            }
            Mode::ClutchLock => {
                core.cmd.t_eng = self.st.fuzzy.update(&self.p.fuzzy, u.w_in - u.w_eng, 0.0, h);
                core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                let sp = if u.clutch_state == 2 { 0.0 } else { dw2_crank };
                core.cmd.t_isg = self.adrc_isg(p, u, dw2, sp, h);
            }
            Mode::SyncEngage => {
                core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                if u.sync_state != g {
                    core.cmd.t_isg = self.adrc_isg(p, u, dw2, 0.0, h);
                }
                core.cmd.sync = g;
            }
            Mode::TorqueRedistribution => {
                core.clutch.update(&p.clutch, p.ramp.p_lock_frac, p.ramp.p_lock_rate, h);
                core.redistributed = redistribute(core, p, u, h);
                return;
            }
            _ => {}
        }
        if core.mode != Mode::SyncEngage {
            core.cmd.sync = 0;
        }
        // TM feedforward: whole demand in neutral, fill once S0 is engaged
        let (ig_e, t_e) = if u.sync_state == g { (ig, if u.clutch_state == 2 { u.t_eng } else { 0.0 }) } else { (0.0, 0.0) };
        let f = split::fill_motors_and_brake(dl, core.t_dem, ig_e, t_e, core.cmd.t_isg, false, u.w_in, u.w_out);
        core.cmd.t_tm = f.t_tm;
        core.cmd.t_brake = f.t_brake;
    }

    fn isg_sync(&mut self, core: &Core, p: &CommonParams, u: &ControllerInputs, dw2: f64, start: bool, h: f64) -> f64 {
        if start {
            self.start_adrc(dw2, core.cmd.t_isg);
        }
        self.adrc_isg(p, u, dw2, 0.0, h)
    }
}
