//! The mode machine: a plain enum and a pure transition function
//! (paper Section 3.4 list of stages; docs/design.md sections 2 and 4).
//!
//! - 1, electric drive: C0 open, S0 in gear 1, TM (+ISG). Leaves when: v >= v_e2h, a_ref >= a_e2h,
//!   T_dem >= T_dem_e2h, after t_min_electric (t_crank_retry after an abort) -> 2.
//! - 2, trigger / cranking: C0 at low pressure drags the engine. Leaves when: engine fired -> 3;
//!   not fired within t_crank_max -> 11 (crank timeout).
//! - 3, engine speed regulation toward w_in. Leaves when: abs(dn across C0) < dn_c0 -> 4.
//! - 4, C0 locking, input shaft brought to ig*w_out. Leaves when: C0 locked and abs(dn across S0) <
//!   dn_s0 -> 5.
//! - 5, S0 engaging. Leaves when: S0 engaged in the target gear for t_sync_settle -> 6.
//! - 6, torque redistribution to engine + ISG + TM. Leaves when: redistribution done or
//!   t_redist_max -> 7.
//! - 7, hybrid drive: C0 locked, S0 in gear. Leaves when: v < v_h2e (gear 1) -> 8; gear 1 and v >
//!   v_up -> 9; gear 2 and v < v_down -> 10.
//! - 8, hybrid to electric: engine torque ramped out, fuel cut, C0 open, S0 in gear 1. Leaves when:
//!   done -> 1.
//! - 9, upshift 1 -> 2 in hybrid (C0 stays locked). Leaves when: shift done -> 7.
//! - 10, downshift 2 -> 1 in hybrid (C0 stays locked). Leaves when: shift done -> 7.
//! - 11, switch or shift aborted: with the engine off the wheels (S0 in neutral, crank timeout)
//!   fuel cut and C0 opened at once; with the engine driving through C0 and S0 its torque ramped out
//!   first (as mode 8), then fuel cut and C0 open; S0 back to gear 1 (given up after t_sync_max: the
//!   TM drives alone). Leaves when: engine off, C0 open, S0 in gear 1 or given up -> 1.
//! - 12, measurements lost (the measured speeds frozen, as after a lost CAN frame): engine off, C0
//!   open, the TM drives on the driver's feedforward alone. Leaves when: measurements moving again ->
//!   1.
//!
//! Modes 2..6 go to 8 when the vehicle slows below v_abort. The others
//! abort to 11, so that a fault never leaves the car without drive: mode 2
//! when the engine has not fired `t_crank_max` after the trigger (crank
//! timeout: the clutch pressure adaptation of `clutch_pressure.rs` could
//! not turn it, so the clutch opens and the engine stays off instead of the
//! clutch slipping until it burns); modes 3..5 when the switch has not
//! reached stage 6 `t_switch_max` after the trigger (for example a
//! synchronizer that does not engage); modes 9 and 10 when the shift has not
//! finished within `t_switch_max`. Once S0 has engaged the target gear the
//! switch or shift completes (its torques are being reloaded; the reload is
//! bounded by `t_redist_max` instead). One whose sleeve is on its way into
//! the target gear when `t_switch_max` runs out (mode 5, or a shift
//! engaging, with the slip across S0 inside the engagement window), for
//! less than `t_engage_max` so far, waits for it until then: aborting
//! would pull the sleeve back out of a gear it is about to engage, while a
//! sleeve on its way longer than that is blocked. Any mode goes to 12 when an ECU's frames
//! stay missing longer than `t_frame_lost` (`meas_lost`, from the alive
//! counters: `frames.rs`).

use fmi_layer::interface::{ClutchState, EngineState, SyncState};
use serde::{Deserialize, Serialize};

/// Operating mode: the interface's vocabulary (`code()` gives the FMI
/// `mode` value).
pub use fmi_layer::interface::Mode;

/// S0 goes back from engaging to synchronizing when the slip exceeds this
/// multiple of `dn_s0` before it is in (the engagement window's hysteresis).
pub const DN_S0_RESYNC: f64 = 3.0;

/// Thresholds of the transitions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// E-to-H speed threshold [m/s] (24.6 km/h: the WLTC class 3b crossing
    /// at t = 606.85 s, paper Section 3.4).
    pub v_e2h: f64,
    /// Minimum reference acceleration for E-to-H [m/s^2].
    pub a_e2h: f64,
    /// Minimum wheel-torque demand for E-to-H [N.m].
    pub t_dem_e2h: f64,
    /// Minimum time in electric drive before a new E-to-H [s].
    pub t_min_electric: f64,
    /// H-to-E speed threshold in gear 1 [m/s] (22 km/h: engine at 960 r/min).
    pub v_h2e: f64,
    /// Abort an unfinished E-to-H below this speed [m/s].
    pub v_abort: f64,
    /// Upshift 1 -> 2 above this speed [m/s] (50 km/h: 2187 -> 1229 r/min).
    pub v_up: f64,
    /// Downshift 2 -> 1 below this speed [m/s] (40 km/h: 983 -> 1749 r/min).
    pub v_down: f64,
    /// Minimum time in hybrid before a shift or H-to-E [s].
    pub t_min_hybrid: f64,
    /// Clutch lock threshold on abs(w_eng - w_in) [r/min] (paper: 20).
    pub dn_c0: f64,
    /// Synchronizer threshold on abs(w_in - ig*w_out) [r/min] (paper: 20).
    pub dn_s0: f64,
    /// Time S0 must be reported engaged before redistribution [s].
    pub t_sync_settle: f64,
    /// Maximum duration of the redistribution stage [s].
    pub t_redist_max: f64,
    /// Crank timeout [s]: mode 2 aborts to 8 (hybrid to electric: clutch
    /// open, engine off) when the engine has not fired this long after the
    /// trigger. Default 1.5: a nominal stage 2 takes about 0.45 s (S0 to
    /// neutral, then ignition speed about 0.35-0.4 s after the crank
    /// command), a crank that needs the whole pressure adaptation (0.2 s
    /// wait, then 10 % -> 25 % of p_max in 0.5 s) about 1.2 s; a clutch
    /// slipping at the input-shaft speed of 800 r/min with the adapted
    /// pressure dissipates 5-12 kW, so the timeout bounds a failed attempt
    /// to about 10 kJ instead of the 50 kJ of a 13 s crank.
    pub t_crank_max: f64,
    /// Minimum time in electric drive after a crank timeout before the next
    /// E-to-H attempt [s] (instead of `t_min_electric`). Default 20: an
    /// engine that does not turn costs up to about 15-20 kJ of slip work per
    /// attempt (the adapted pressure at the ceiling for the rest of
    /// `t_crank_max`); with the usual 2 s the clutch would see an attempt
    /// every 3.5 s, with 20 s at most about 1 kW on average, which the
    /// clutch's cooling carries.
    pub t_crank_retry: f64,
    /// A switch still in stages 3..5, or a shift not done, this long after
    /// its start aborts to mode 11 [s]. Default 1.6: a nominal switch reaches
    /// stage 6 within about 1 s; with mode 11's at most 0.4 s back to
    /// electric drive a fault costs at most 2 s.
    #[serde(default = "default_t_switch_max")]
    pub t_switch_max: f64,
    /// A switch or shift past `t_switch_max` whose sleeve has been moving
    /// into the target gear (slip across S0 inside the engagement window)
    /// for less than this waits for it until then [s]. Default 0.3: on the
    /// realistic plant the sleeve travel, the cone, the dog and the report
    /// coming back take about 0.15 s (mode 5 of the WLTC switches, 0.15 to
    /// 0.17 s), doubled.
    #[serde(default = "default_t_engage_max")]
    pub t_engage_max: f64,
    /// Mode 11 gives up re-engaging S0 after this long and returns to
    /// electric drive on the TM alone [s].
    #[serde(default = "default_t_sync_max")]
    pub t_sync_max: f64,
    /// An ECU's frames missing (its alive counter not moving) this long
    /// count as lost measurements: mode 12 [s] (`frames.rs`). Default 0.1:
    /// ten frames of 10 ms, well above sporadic single losses.
    #[serde(default = "default_t_frame_lost")]
    pub t_frame_lost: f64,
}

fn default_t_frame_lost() -> f64 {
    0.1
}

fn default_t_switch_max() -> f64 {
    1.6
}

fn default_t_engage_max() -> f64 {
    0.3
}

fn default_t_sync_max() -> f64 {
    0.4
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the mode logic: default, name, value reference, unit, bounds, variability and
    /// description; the struct's `Default`.
    pub ModeTable: Params + Default {
        v_e2h = 24.6 / 3.6, real("v_e2h", 150, "m/s", 0.0, 25.0).tunable(),
            "E-to-H speed threshold (24.6 km/h: WLTC crossing at 606.85 s)";
        a_e2h = 0.1, real("a_e2h", 151, "m/s2", -5.0, 5.0).tunable(),
            "E-to-H minimum reference acceleration";
        t_dem_e2h = 300.0, real("T_dem_e2h", 152, "N.m", 0.0, 10000.0).tunable(),
            "E-to-H minimum wheel-torque demand";
        t_min_electric = 2.0, real("t_min_electric", 153, "s", 0.0, 600.0).tunable(),
            "minimum dwell in electric before E-to-H";
        v_h2e = 22.0 / 3.6, real("v_h2e", 154, "m/s", 0.0, 25.0).tunable(),
            "H-to-E below this speed in gear 1 (22 km/h, engine 960 rpm)";
        v_abort = 15.0 / 3.6, real("v_abort", 155, "m/s", 0.0, 25.0).tunable(),
            "abort an unfinished E-to-H below this speed";
        v_up = 50.0 / 3.6, real("v_up", 156, "m/s", 0.0, 35.0).tunable(),
            "upshift 1-2 above this speed (50 km/h)";
        v_down = 40.0 / 3.6, real("v_down", 157, "m/s", 0.0, 35.0).tunable(),
            "downshift 2-1 below this speed (40 km/h)";
        t_min_hybrid = 1.0, real("t_min_hybrid", 158, "s", 0.0, 600.0).tunable(),
            "minimum dwell in hybrid before a shift or H-to-E";
        dn_c0 = 20.0, real("dn_c0", 159, "rpm", 1.0, 500.0).tunable(),
            "clutch lock threshold (paper: 20 rpm)";
        dn_s0 = 20.0, real("dn_s0", 160, "rpm", 1.0, 500.0).tunable(),
            "synchronizer engage threshold (paper: 20 rpm)";
        t_sync_settle = 0.02, real("t_sync_settle", 161, "s", 0.0, 5.0).tunable(),
            "S0 engaged this long before redistribution";
        t_redist_max = 1.5, real("t_redist_max", 162, "s", 0.01, 30.0).tunable(),
            "maximum duration of the redistribution";
        t_crank_max = 1.5, real("t_crank_max", 163, "s", 0.1, 30.0).tunable(),
            "crank timeout: mode 2 aborts to mode 11 (clutch open, engine off, back to electric) when the engine has \
            not fired this long after the trigger (nominal stage 2 about 0.45 s; bounds a failed crank to about 10 kJ \
            of slip work)";
        t_crank_retry = 20.0, real("t_crank_retry", 164, "s", 0.0, 600.0).tunable(),
            "minimum dwell in electric after a crank timeout before the next E-to-H attempt (instead of \
            t_min_electric): a stuck engine costs up to 15-20 kJ of slip work per attempt";
        t_switch_max = default_t_switch_max(), real("t_switch_max", 194, "s", 0.1, 60.0).tunable(),
            "a switch still in stages 3-5, or a shift not done, this long after its start aborts to mode 11";
        t_engage_max = default_t_engage_max(), real("t_engage_max", 251, "s", 0.0, 10.0).tunable(),
            "a switch or shift past t_switch_max whose sleeve has been moving into the target gear (slip across S0 \
            inside the engagement window) for less than this waits for it until then (realistic plant: sleeve, cone, \
            dog and report about 0.15 s)";
        t_sync_max = default_t_sync_max(), real("t_sync_max", 195, "s", 0.0, 10.0).tunable(),
            "mode 11 gives up re-engaging S0 after this long and returns to electric drive on the TM alone";
        t_frame_lost = default_t_frame_lost(), real("t_frame_lost", 167, "s", 0.02, 10.0).tunable(),
            "an ECU's frames missing (alive counter not advancing) this long: measurements lost, mode 12";
    }
}

impl Params {
    /// A switch or shift past `t_switch_max` whose sleeve has been on its
    /// way into the target gear for `t_engaging` [s] waits for it.
    #[inline]
    pub fn waits_for_engagement(&self, t_engaging: f64) -> bool {
        t_engaging > 0.0 && t_engaging < self.t_engage_max
    }

    pub fn validate(&self) -> Result<(), String> {
        if !(self.v_e2h > self.v_h2e && self.v_h2e > self.v_abort && self.v_abort >= 0.0) {
            return Err("mode thresholds need v_e2h > v_h2e > v_abort >= 0".into());
        }
        if !(self.v_up > self.v_down && self.v_down > self.v_h2e) {
            return Err("shift points need v_up > v_down > v_h2e".into());
        }
        if self.dn_c0 <= 0.0 || self.dn_s0 <= 0.0 || self.t_redist_max <= 0.0 {
            return Err("dn_c0, dn_s0 and t_redist_max must be > 0".into());
        }
        if !(self.t_frame_lost > 0.0 && self.t_frame_lost.is_finite()) {
            return Err(format!("parameter t_frame_lost must be > 0 (got {})", self.t_frame_lost));
        }
        if !(self.t_switch_max > 0.0 && self.t_sync_max >= 0.0 && self.t_engage_max >= 0.0) {
            return Err(format!(
                "parameters t_switch_max must be > 0, t_sync_max and t_engage_max >= 0 (got {}, {}, {})",
                self.t_switch_max, self.t_sync_max, self.t_engage_max
            ));
        }
        Ok(())
    }
}

/// What the transition function looks at.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Observations {
    /// Vehicle speed [m/s].
    pub v: f64,
    /// Reference acceleration [m/s^2].
    pub a_ref: f64,
    /// Wheel-torque demand [N.m].
    pub t_dem: f64,
    /// Time spent in the current mode [s].
    pub t_in_mode: f64,
    /// Plant states: engine 0/1/2, clutch 0/1/2, synchronizer 0/1/2.
    pub engine_state: i32,
    pub clutch_state: i32,
    pub sync_state: i32,
    /// Gear the running E-to-H switch or shift aims at (1 or 2).
    pub gear_target: i32,
    /// abs(w_eng - w_in) [r/min].
    pub dn_c0: f64,
    /// abs(w_in - ig_target*w_out) [r/min].
    pub dn_s0: f64,
    /// The strategy reports the torque redistribution complete.
    pub redistributed: bool,
    /// The strategy reports the gear shift complete.
    pub shift_done: bool,
    /// The last E-to-H attempt was aborted (crank timeout or mode 11).
    pub crank_timed_out: bool,
    /// Time since the running switch or shift started [s].
    pub t_switch: f64,
    /// The measured speeds are frozen (lost CAN frames).
    pub meas_lost: bool,
    /// S0 has engaged the running switch's or shift's target gear: the
    /// torques are being reloaded, so the switch completes instead of
    /// aborting on `t_switch_max`.
    pub engaged: bool,
    /// How long S0 has been moving into that gear with the slip across it
    /// inside the engagement window (mode 5 before the engagement is
    /// reported, a shift's engage phase) [s]; 0 when it is not.
    pub t_engaging: f64,
}

/// The transition function (pure).
pub fn next(mode: Mode, o: &Observations, p: &Params) -> Mode {
    use Mode::*;
    if o.meas_lost {
        return MeasurementLost;
    }
    if mode.is_e2h() && o.v < p.v_abort {
        return HybridToElectric;
    }
    // a switch or shift whose synchronizer has engaged completes: an abort
    // then would cut the torque that is being reloaded
    let switch_late = o.t_switch >= p.t_switch_max && !o.engaged && !p.waits_for_engagement(o.t_engaging);
    if switch_late && matches!(mode, SpeedRegulation | ClutchLock | SyncEngage | Upshift | Downshift) {
        return Abort;
    }
    match mode {
        Electric => {
            let t_min = if o.crank_timed_out { p.t_crank_retry } else { p.t_min_electric };
            if o.t_in_mode >= t_min && o.v >= p.v_e2h && o.a_ref >= p.a_e2h && o.t_dem >= p.t_dem_e2h {
                Trigger
            } else {
                Electric
            }
        }
        Trigger | SpeedRegulation | ClutchLock | SyncEngage | TorqueRedistribution => next_e2h(mode, o, p),
        Hybrid => {
            if o.t_in_mode < p.t_min_hybrid {
                Hybrid
            } else if o.sync_state == SyncState::Gear1 && o.v < p.v_h2e {
                HybridToElectric
            } else if o.sync_state == SyncState::Gear1 && o.v > p.v_up {
                Upshift
            } else if o.sync_state == SyncState::Gear2 && o.v < p.v_down {
                Downshift
            } else {
                Hybrid
            }
        }
        HybridToElectric => {
            if o.engine_state != EngineState::Running
                && o.clutch_state == ClutchState::Open
                && o.sync_state == SyncState::Gear1
            {
                Electric
            } else {
                HybridToElectric
            }
        }
        Upshift | Downshift => {
            if o.shift_done {
                Hybrid
            } else {
                mode
            }
        }
        Abort => {
            if o.engine_state != EngineState::Running
                && o.clutch_state == ClutchState::Open
                && (o.sync_state == SyncState::Gear1 || o.t_in_mode >= p.t_sync_max)
            {
                Electric
            } else {
                Abort
            }
        }
        MeasurementLost => Electric,
    }
}

/// The transitions out of the E-to-H stages 2..6 once the checks common to
/// every mode (lost measurements, abort below `v_abort`, late switch) have
/// passed.
fn next_e2h(mode: Mode, o: &Observations, p: &Params) -> Mode {
    use Mode::*;
    match mode {
        Trigger => {
            if o.engine_state == EngineState::Running {
                SpeedRegulation
            } else if o.t_in_mode >= p.t_crank_max {
                Abort
            } else {
                Trigger
            }
        }
        SpeedRegulation => {
            if o.engine_state == EngineState::Running && o.dn_c0 < p.dn_c0 {
                ClutchLock
            } else {
                SpeedRegulation
            }
        }
        ClutchLock => {
            if o.clutch_state == ClutchState::Locked && o.dn_s0 < p.dn_s0 {
                SyncEngage
            } else {
                ClutchLock
            }
        }
        SyncEngage => {
            if o.sync_state == o.gear_target && o.t_in_mode >= p.t_sync_settle {
                TorqueRedistribution
            } else if o.sync_state != o.gear_target && o.dn_s0 > DN_S0_RESYNC * p.dn_s0 {
                // the slip has left the window before S0 is in: back to
                // synchronizing (the sleeve returns to neutral)
                ClutchLock
            } else {
                SyncEngage
            }
        }
        TorqueRedistribution => {
            if o.redistributed || o.t_in_mode >= p.t_redist_max {
                Hybrid
            } else {
                TorqueRedistribution
            }
        }
        _ => mode,
    }
}

#[cfg(test)]
mod tests {
    use super::Mode::*;
    use super::*;

    fn obs() -> Observations {
        Observations {
            v: 7.0,
            a_ref: 1.0,
            t_dem: 1000.0,
            t_in_mode: 5.0,
            engine_state: 0,
            clutch_state: 0,
            sync_state: 1,
            gear_target: 1,
            dn_c0: 1000.0,
            dn_s0: 1000.0,
            ..Default::default()
        }
    }

    #[test]
    fn electric_to_trigger_needs_speed_demand_acceleration_and_dwell() {
        let p = Params::default();
        assert_eq!(next(Electric, &obs(), &p), Trigger);
        assert_eq!(next(Electric, &Observations { v: 6.0, ..obs() }, &p), Electric);
        assert_eq!(next(Electric, &Observations { t_dem: 100.0, ..obs() }, &p), Electric);
        assert_eq!(next(Electric, &Observations { a_ref: -0.5, ..obs() }, &p), Electric);
        assert_eq!(next(Electric, &Observations { t_in_mode: 1.0, ..obs() }, &p), Electric);
    }

    #[test]
    fn e2h_stages_in_order() {
        let p = Params::default();
        // (within the crank timeout t_crank_max; see crank_timeout_...)
        assert_eq!(next(Trigger, &Observations { t_in_mode: 0.5, ..obs() }, &p), Trigger);
        assert_eq!(next(Trigger, &Observations { engine_state: 2, ..obs() }, &p), SpeedRegulation);
        let fired = Observations { engine_state: 2, ..obs() };
        assert_eq!(next(SpeedRegulation, &fired, &p), SpeedRegulation);
        assert_eq!(next(SpeedRegulation, &Observations { dn_c0: 19.0, ..fired }, &p), ClutchLock);
        // not fired: no lock even at small dn
        assert_eq!(next(SpeedRegulation, &Observations { dn_c0: 5.0, ..obs() }, &p), SpeedRegulation);
        let locked = Observations { clutch_state: 2, ..fired };
        assert_eq!(next(ClutchLock, &locked, &p), ClutchLock);
        assert_eq!(next(ClutchLock, &Observations { dn_s0: 19.0, clutch_state: 1, ..fired }, &p), ClutchLock);
        assert_eq!(next(ClutchLock, &Observations { dn_s0: 19.0, ..locked }, &p), SyncEngage);
        let neutral = Observations { sync_state: 0, t_in_mode: 1.0, dn_s0: 10.0, ..locked };
        assert_eq!(next(SyncEngage, &neutral, &p), SyncEngage);
        assert_eq!(next(SyncEngage, &Observations { sync_state: 1, t_in_mode: 0.0, ..locked }, &p), SyncEngage);
        assert_eq!(
            next(SyncEngage, &Observations { sync_state: 1, t_in_mode: 0.02, ..locked }, &p),
            TorqueRedistribution
        );
        // the slip leaves the window (hysteresis DN_S0_RESYNC) before S0 is in: back to synchronizing
        let edge = DN_S0_RESYNC * p.dn_s0;
        assert_eq!(next(SyncEngage, &Observations { sync_state: 0, dn_s0: edge - 1.0, ..locked }, &p), SyncEngage);
        assert_eq!(next(SyncEngage, &Observations { sync_state: 0, dn_s0: edge + 1.0, ..locked }, &p), ClutchLock);
        assert_eq!(next(TorqueRedistribution, &Observations { t_in_mode: 0.1, ..locked }, &p), TorqueRedistribution);
        assert_eq!(
            next(TorqueRedistribution, &Observations { t_in_mode: 0.1, redistributed: true, ..locked }, &p),
            Hybrid
        );
        assert_eq!(next(TorqueRedistribution, &Observations { t_in_mode: 1.5, ..locked }, &p), Hybrid);
    }

    #[test]
    fn crank_timeout_aborts() {
        let p = Params::default();
        let cranking = Observations { t_in_mode: 1.0, t_switch: 1.0, engine_state: 1, sync_state: 0, ..obs() };
        assert_eq!(next(Trigger, &cranking, &p), Trigger);
        assert_eq!(
            next(Trigger, &Observations { t_in_mode: p.t_crank_max - 0.01, engine_state: 0, ..cranking }, &p),
            Trigger
        );
        // engine stopped or turning but not fired at the timeout: abort
        assert_eq!(next(Trigger, &Observations { t_in_mode: p.t_crank_max, engine_state: 0, ..cranking }, &p), Abort);
        assert_eq!(next(Trigger, &Observations { t_in_mode: p.t_crank_max, ..cranking }, &p), Abort);
        // fired at the same sample: the switch goes on
        assert_eq!(
            next(Trigger, &Observations { t_in_mode: p.t_crank_max, engine_state: 2, ..cranking }, &p),
            SpeedRegulation
        );
        // back to electric once the engine is off, C0 open and S0 in gear 1,
        // or without S0 after t_sync_max
        let aborted = Observations { engine_state: 0, clutch_state: 0, sync_state: 1, t_in_mode: 0.1, ..obs() };
        assert_eq!(next(Abort, &Observations { sync_state: 0, ..aborted }, &p), Abort);
        assert_eq!(next(Abort, &Observations { sync_state: 0, t_in_mode: p.t_sync_max, ..aborted }, &p), Electric);
        assert_eq!(next(Abort, &aborted, &p), Electric);
        // the next attempt waits t_crank_retry in electric drive
        assert_eq!(next(Electric, &Observations { t_in_mode: 5.0, crank_timed_out: true, ..obs() }, &p), Electric);
        assert_eq!(
            next(Electric, &Observations { t_in_mode: p.t_crank_retry, crank_timed_out: true, ..obs() }, &p),
            Trigger
        );
        let short = Params { t_crank_max: 0.5, ..p };
        assert_eq!(next(Trigger, &Observations { t_in_mode: 0.5, ..cranking }, &short), Abort);
    }

    /// A switch that does not reach stage 6, or a shift that does not
    /// finish, within t_switch_max aborts; lost measurements win over all.
    #[test]
    fn switch_timeout_and_lost_measurements() {
        let p = Params::default();
        let late = Observations { t_switch: p.t_switch_max, engine_state: 2, clutch_state: 2, ..obs() };
        for m in [SpeedRegulation, ClutchLock, SyncEngage, Upshift, Downshift] {
            assert_eq!(next(m, &late, &p), Abort, "{m:?}");
            assert_ne!(next(m, &Observations { t_switch: p.t_switch_max - 0.01, ..late }, &p), Abort, "{m:?}");
        }
        assert_ne!(next(TorqueRedistribution, &late, &p), Abort);
        // engaged: the reload completes, no abort however late
        for m in [SyncEngage, Upshift, Downshift] {
            assert_ne!(next(m, &Observations { engaged: true, ..late }, &p), Abort, "{m:?}");
        }
        // a sleeve on its way for less than t_engage_max: waited for
        for m in [SyncEngage, Upshift, Downshift] {
            let engaging = Observations { t_engaging: 0.05, dn_s0: 5.0, ..late };
            assert_ne!(next(m, &engaging, &p), Abort, "{m:?}");
            assert_eq!(next(m, &Observations { t_engaging: p.t_engage_max, ..engaging }, &p), Abort, "{m:?}");
        }
        for m in [Electric, Trigger, Hybrid, Upshift, HybridToElectric, Abort] {
            assert_eq!(next(m, &Observations { meas_lost: true, ..obs() }, &p), MeasurementLost);
        }
        assert_eq!(next(MeasurementLost, &obs(), &p), Electric);
    }

    #[test]
    fn abort_below_v_abort() {
        let p = Params::default();
        for m in [Trigger, SpeedRegulation, ClutchLock, SyncEngage, TorqueRedistribution] {
            assert_eq!(next(m, &Observations { v: 3.0, ..obs() }, &p), HybridToElectric);
        }
        assert_eq!(next(Electric, &Observations { v: 3.0, ..obs() }, &p), Electric);
    }

    #[test]
    fn hybrid_exits() {
        let p = Params::default();
        let h = Observations { engine_state: 2, clutch_state: 2, sync_state: 1, ..obs() };
        assert_eq!(next(Hybrid, &h, &p), Hybrid);
        assert_eq!(next(Hybrid, &Observations { v: 5.0, ..h }, &p), HybridToElectric);
        assert_eq!(next(Hybrid, &Observations { v: 5.0, t_in_mode: 0.5, ..h }, &p), Hybrid);
        assert_eq!(next(Hybrid, &Observations { v: 14.0, ..h }, &p), Upshift);
        assert_eq!(next(Hybrid, &Observations { v: 12.0, sync_state: 2, ..h }, &p), Hybrid);
        assert_eq!(next(Hybrid, &Observations { v: 11.0, sync_state: 2, ..h }, &p), Downshift);
        // gear 2 never goes straight to electric
        assert_eq!(next(Hybrid, &Observations { v: 5.0, sync_state: 2, ..h }, &p), Downshift);
    }

    #[test]
    fn shifts_and_h2e_complete() {
        let p = Params::default();
        assert_eq!(next(Upshift, &obs(), &p), Upshift);
        assert_eq!(next(Upshift, &Observations { shift_done: true, ..obs() }, &p), Hybrid);
        assert_eq!(next(Downshift, &Observations { shift_done: true, ..obs() }, &p), Hybrid);
        let h2e = Observations { engine_state: 2, clutch_state: 2, ..obs() };
        assert_eq!(next(HybridToElectric, &h2e, &p), HybridToElectric);
        assert_eq!(
            next(HybridToElectric, &Observations { engine_state: 1, clutch_state: 1, ..obs() }, &p),
            HybridToElectric
        );
        assert_eq!(
            next(HybridToElectric, &Observations { engine_state: 1, clutch_state: 0, sync_state: 0, ..obs() }, &p),
            HybridToElectric
        );
        assert_eq!(next(HybridToElectric, &Observations { engine_state: 1, clutch_state: 0, ..obs() }, &p), Electric);
    }
}
