//! FMI variable tables and the [`FmuModel`] implementations of both
//! controllers. Inputs/outputs keep the names of docs/interface.md; every
//! gain, threshold, fuzzy scaling factor and ADRC coefficient is a
//! parameter with its default from `Default`.

use crate::controller::Controller;
use crate::strategy::baseline::Baseline;
use crate::strategy::coordinated::Coordinated;
use dht_fmi::*;

/// The fastest cycle target speed the controllers take [m/s]
/// (`interface::V_TARGET_MAX_KMH`, the drive-cycle readers' limit).
const V_TARGET_MAX: f64 = interface::V_TARGET_MAX_KMH / 3.6;

pub type CoordinatedController = Controller<Coordinated>;
pub type BaselineController = Controller<Baseline>;

/// A tunable Real parameter with its bounds (every parameter of the
/// controllers has both; the initialization, and fmi2SetReal in step mode,
/// refuse a value outside them): the gains, thresholds, durations and
/// rates and the vehicle figures of the feedforward, which the control law
/// reads at every sample, so a value set between two steps acts from the
/// next sample (checked by [`Controller::retune_check`]).
macro_rules! rp {
    ($name:literal, $vr:literal, $unit:literal, $min:literal, $max:literal, $desc:literal, $($f:ident).+) => {
        tunable(real_param($name, $vr, $unit, Some($min), Some($max), $desc, |m| m.$($f).+, |m, v| m.$($f).+ = v))
    };
}

/// A fixed Real parameter with its bounds: the hardware the controller is
/// built for (gear ratios, inertias, torque and power limits, the clutch's
/// geometry, the wheel radius), set before the initialization only.
macro_rules! rf {
    ($name:literal, $vr:literal, $unit:literal, $min:literal, $max:literal, $desc:literal, $($f:ident).+) => {
        real_param($name, $vr, $unit, Some($min), Some($max), $desc, |m| m.$($f).+, |m, v| m.$($f).+ = v)
    };
}

macro_rules! controller_vars {
    ($($extra:expr),* $(,)?) => {
        &[
            // a target the driver model can follow: 0 to the drive-cycle readers' limit
            with_range(0.0, V_TARGET_MAX, real_input("v_target", 1, "m/s", "cycle target speed (from the master)", |m| m.u.v_target, |m, v| m.u.v_target = v)),
            real_input("v_veh_meas", 2, "m/s", "measured vehicle speed (plant v_veh_meas)", |m| m.u.bus.v_veh, |m, v| m.u.bus.v_veh = v),
            real_input("a_veh_meas", 3, "m/s2", "measured vehicle acceleration (plant a_veh_meas)", |m| m.u.bus.a_veh, |m, v| m.u.bus.a_veh = v),
            real_input("w_eng_meas", 4, "rad/s", "measured engine / clutch driving side speed", |m| m.u.bus.w_eng, |m, v| m.u.bus.w_eng = v),
            real_input("w_in_meas", 5, "rad/s", "measured AMT input shaft / clutch driven side speed", |m| m.u.bus.w_in, |m, v| m.u.bus.w_in = v),
            real_input("w_out_meas", 6, "rad/s", "measured AMT output shaft speed", |m| m.u.bus.w_out, |m, v| m.u.bus.w_out = v),
            real_input("p_clutch_meas", 7, "Pa", "measured clutch C0 pressure", |m| m.u.bus.p_clutch, |m, v| m.u.bus.p_clutch = v),
            real_input("T_eng_meas", 8, "N.m", "engine torque report of the ECU", |m| m.u.bus.t_eng, |m, v| m.u.bus.t_eng = v),
            with_int_type(&interface::CLUTCH_STATE, int_input("clutch_state_meas", 9, None, None, "measured C0 state: 0 open, 1 slipping, 2 locked", |m| m.u.bus.clutch_state, |m, v| m.u.bus.clutch_state = v)),
            with_int_type(&interface::SYNC_STATE, int_input("sync_state_meas", 10, None, None, "measured S0 state: 0 neutral, 1 gear 1, 2 gear 2", |m| m.u.bus.sync_state, |m, v| m.u.bus.sync_state = v)),
            with_int_type(&interface::ENGINE_STATE, int_input("engine_state_meas", 11, None, None, "measured engine state: 0 stopped, 1 turning unfired, 2 running", |m| m.u.bus.engine_state, |m, v| m.u.bus.engine_state = v)),
            real_input("T_isg_meas", 12, "N.m", "ISG torque report of its MCU", |m| m.u.bus.t_isg, |m, v| m.u.bus.t_isg = v),
            real_input("T_tm_meas", 13, "N.m", "TM torque report of its MCU", |m| m.u.bus.t_tm, |m, v| m.u.bus.t_tm = v),
            int_input("alive_ecu", 14, Some(0.0), Some(15.0), "alive counter of the engine ECU's frame (plant alive_ecu): not advancing = frame lost", |m| m.u.alive[0], |m, v| m.u.alive[0] = v),
            int_input("alive_mcu_isg", 15, Some(0.0), Some(15.0), "alive counter of the ISG MCU's frame (plant alive_mcu_isg)", |m| m.u.alive[1], |m, v| m.u.alive[1] = v),
            int_input("alive_mcu_tm", 16, Some(0.0), Some(15.0), "alive counter of the TM MCU's frame (plant alive_mcu_tm)", |m| m.u.alive[2], |m, v| m.u.alive[2] = v),
            int_input("alive_tcu", 17, Some(0.0), Some(15.0), "alive counter of the TCU's frame (plant alive_tcu)", |m| m.u.alive[3], |m, v| m.u.alive[3] = v),
            int_input("alive_esc", 18, Some(0.0), Some(15.0), "alive counter of the brake/ESC unit's frame (plant alive_esc)", |m| m.u.alive[4], |m, v| m.u.alive[4] = v),
            // Initial outputs (fmi2ExitInitializationMode): the commands of
            // electric drive at rest, constants; v_ref starts at the measured
            // speed (ModelStructure/InitialUnknowns).
            with_initial_deps(InitialDeps::NONE, real_output("T_eng_req", 20, "N.m", "engine torque request", |m| m.y.cmd.t_eng_req)),
            with_initial_deps(InitialDeps::NONE, bool_output("ign_enable", 21, "ignition / fuel enable", |m| m.y.cmd.ign_enable)),
            with_initial_deps(InitialDeps::NONE, real_output("T_isg_req", 22, "N.m", "ISG torque request at its shaft", |m| m.y.cmd.t_isg_req)),
            with_initial_deps(InitialDeps::NONE, real_output("T_tm_req", 23, "N.m", "TM torque request at its shaft", |m| m.y.cmd.t_tm_req)),
            with_initial_deps(InitialDeps::NONE, real_output("p_clutch_cmd", 24, "Pa", "clutch C0 pressure command", |m| m.y.cmd.p_clutch_cmd)),
            with_initial_deps(InitialDeps::NONE, with_int_type(&interface::SYNC_STATE, int_output("sync_cmd", 25, "S0 command: 0 neutral, 1 gear 1, 2 gear 2", |m| m.y.cmd.sync_cmd))),
            with_initial_deps(InitialDeps::NONE, real_output("T_brake_req", 26, "N.m", "friction brake torque request at the wheels", |m| m.y.cmd.t_brake_req)),
            with_initial_deps(InitialDeps::NONE, with_int_type(&interface::CONTROLLER_MODE, int_output("mode", 27, "operating mode (codes of the type ControllerMode)", |m| m.y.mode))),
            with_initial_deps(InitialDeps::NONE, real_output("T_dem", 28, "N.m", "driver's wheel-torque demand", |m| m.y.t_dem)),
            with_initial_deps(InitialDeps::on(&["v_veh_meas"]), real_output("v_ref", 29, "m/s", "smoothed target speed the driver follows", |m| m.y.v_ref)),
            real_param("Ts", 100, "s", Some(1e-3), Some(0.1), "sample period of the control law (the gains are designed for 10 ms); any communication step is accepted: a doStep runs every sample due in [t, t+h) at start time + k*Ts with the inputs held (several in a long step, none in a short one), the outputs hold the last sample", |m| m.p.ts, |m, v| m.p.ts = v),
            rf!("i1", 101, "", 0.1, 20.0, "ISG reduction (paper Table 1)", p.driveline.i1),
            rf!("i2", 102, "", 0.1, 20.0, "TM reduction (paper Table 1)", p.driveline.i2),
            rf!("ig1", 103, "", 0.1, 20.0, "AMT gear 1 (paper Table 1)", p.driveline.ig1),
            rf!("ig2", 104, "", 0.1, 20.0, "AMT gear 2 (paper Table 1)", p.driveline.ig2),
            rf!("i0", 105, "", 0.1, 20.0, "final drive (paper Table 2)", p.driveline.i0),
            rf!("I1", 106, "kg.m2", 0.0001, 10.0, "engine side inertia J_e + J_cl (plant default)", p.driveline.inertia_1),
            rf!("I2", 107, "kg.m2", 0.0001, 10.0, "input side inertia J_cr + J_m1*i1^2 + J_si + J_ti (plant default)", p.driveline.inertia_2),
            rf!("T_eng_max", 108, "N.m", 1.0, 2000.0, "engine torque limit (paper Table 1)", p.driveline.t_eng_max),
            rf!("T_isg_max", 109, "N.m", 1.0, 2000.0, "ISG torque limit (paper Table 1)", p.driveline.t_isg_max),
            rf!("P_isg_max", 110, "W", 1000.0, 1000000.0, "ISG power limit (plant assumption)", p.driveline.p_isg_max),
            rf!("T_tm_max", 111, "N.m", 1.0, 2000.0, "TM torque limit (paper Table 1)", p.driveline.t_tm_max),
            rf!("P_tm_max", 112, "W", 1000.0, 1000000.0, "TM power limit (plant assumption)", p.driveline.p_tm_max),
            rf!("p_clutch_max", 113, "Pa", 10000.0, 10000000.0, "clutch maximum pressure", p.clutch.p_max),
            rf!("mu_clutch", 114, "", 0.01, 1.0, "clutch friction coefficient for the capacity estimate", p.clutch.mu),
            rf!("A_clutch", 115, "m2", 0.0001, 0.1, "clutch piston area", p.clutch.area),
            rf!("R_clutch", 116, "m", 0.01, 0.5, "clutch mean friction radius", p.clutch.radius),
            rf!("N_clutch", 117, "", 1.0, 20.0, "number of clutch friction surfaces", p.clutch.n_surf),
            rp!("tau_ref", 120, "s", 0.01, 10.0, "driver reference filter time constant (critically damped)", p.driver.tau_ref_s),
            rp!("tau_slope", 121, "s", 0.001, 10.0, "low-pass of the target slope estimate", p.driver.tau_slope_s),
            rp!("t_lead", 122, "s", 0.0, 10.0, "lead on the target slope (2*tau_ref: no ramp lag)", p.driver.t_lead_s),
            rp!("kp_drv", 123, "N.m.s/m", 0.0, 100000.0, "driver speed PI proportional gain (wheel torque)", p.driver.kp),
            rp!("ki_drv", 124, "N.m/m", 0.0, 100000.0, "driver speed PI integral gain (wheel torque)", p.driver.ki),
            rp!("T_int_max_drv", 125, "N.m", 0.0, 10000.0, "driver integral clamp", p.driver.t_int_max),
            rp!("m_eq", 126, "kg", 100.0, 100000.0, "equivalent mass of the inertia feedforward", p.driver.m_eq_kg),
            rp!("m_veh", 127, "kg", 100.0, 100000.0, "vehicle mass for the road-load feedforward (paper Table 2)", p.driver.m_kg),
            rf!("r_wheel", 128, "m", 0.1, 2.0, "wheel radius (paper Table 2)", p.driver.r_wheel_m),
            rp!("f_roll", 129, "", 0.0, 0.5, "rolling resistance coefficient (paper Table 2)", p.driver.f_roll),
            rp!("CdA", 130, "m2", 0.0, 20.0, "drag coefficient times frontal area (paper Table 2)", p.driver.cda_m2),
            rp!("rho_air", 131, "kg/m3", 0.5, 2.0, "air density", p.driver.rho_air),
            rp!("T_hold", 132, "N.m", 0.0, 10000.0, "holding brake torque at standstill", p.driver.t_hold),
            rp!("j_stop", 133, "m/s3", 0.0, 100.0, "soft-stop jerk: the deceleration of a stop fades to zero at rest at this rate, on the reference and at the measured speed (0: off)", p.driver.j_stop),
            rp!("j_dem", 248, "m/s3", 0.0, 1000.0, "tip-in / tip-out jerk: the driver's demand moves by at most j_dem*m_eq*r_wheel N.m/s (pedal filter; 0: off)", p.driver.j_dem),
            rp!("eng_share", 140, "", 0.0, 1.0, "hybrid split: engine share of the positive demand", p.split.eng_share),
            rp!("T_eng_cap", 141, "N.m", 0.0, 2000.0, "hybrid split: engine torque cap", p.split.t_eng_cap),
            rp!("isg_share_e", 142, "", 0.0, 1.0, "electric split: share of the positive demand the ISG carries through S0 (paper stage 1: ISG and TM drive); the TM the rest, the ISG what the TM cannot", p.split.isg_share_e),
            rp!("v_e2h", 150, "m/s", 0.0, 25.0, "E-to-H speed threshold (24.6 km/h: WLTC crossing at 606.85 s)", p.mode.v_e2h),
            rp!("a_e2h", 151, "m/s2", -5.0, 5.0, "E-to-H minimum reference acceleration", p.mode.a_e2h),
            rp!("T_dem_e2h", 152, "N.m", 0.0, 10000.0, "E-to-H minimum wheel-torque demand", p.mode.t_dem_e2h),
            rp!("t_min_electric", 153, "s", 0.0, 600.0, "minimum dwell in electric before E-to-H", p.mode.t_min_electric),
            rp!("v_h2e", 154, "m/s", 0.0, 25.0, "H-to-E below this speed in gear 1 (22 km/h, engine 960 rpm)", p.mode.v_h2e),
            rp!("v_abort", 155, "m/s", 0.0, 25.0, "abort an unfinished E-to-H below this speed", p.mode.v_abort),
            rp!("v_up", 156, "m/s", 0.0, 35.0, "upshift 1-2 above this speed (50 km/h)", p.mode.v_up),
            rp!("v_down", 157, "m/s", 0.0, 35.0, "downshift 2-1 below this speed (40 km/h)", p.mode.v_down),
            rp!("t_min_hybrid", 158, "s", 0.0, 600.0, "minimum dwell in hybrid before a shift or H-to-E", p.mode.t_min_hybrid),
            rp!("dn_c0", 159, "rpm", 1.0, 500.0, "clutch lock threshold (paper: 20 rpm)", p.mode.dn_c0),
            rp!("dn_s0", 160, "rpm", 1.0, 500.0, "synchronizer engage threshold (paper: 20 rpm)", p.mode.dn_s0),
            rp!("t_sync_settle", 161, "s", 0.0, 5.0, "S0 engaged this long before redistribution", p.mode.t_sync_settle),
            rp!("t_redist_max", 162, "s", 0.01, 30.0, "maximum duration of the redistribution", p.mode.t_redist_max),
            rp!("t_crank_max", 163, "s", 0.1, 30.0, "crank timeout: mode 2 aborts to mode 11 (clutch open, engine off, back to electric) when the engine has not fired this long after the trigger (nominal stage 2 about 0.45 s; bounds a failed crank to about 10 kJ of slip work)", p.mode.t_crank_max),
            rp!("t_frame_lost", 167, "s", 0.02, 10.0, "an ECU's frames missing (alive counter not advancing) this long: measurements lost, mode 12", p.mode.t_frame_lost),
            rp!("t_crank_retry", 164, "s", 0.0, 600.0, "minimum dwell in electric after a crank timeout before the next E-to-H attempt (instead of t_min_electric): a stuck engine costs up to 15-20 kJ of slip work per attempt", p.mode.t_crank_retry),
            rp!("T_eng_rate", 170, "N.m/s", 1.0, 1000000.0, "engine request rate in redistribution and hybrid", p.ramp.t_eng_rate),
            rp!("T_isg_rate", 171, "N.m/s", 1.0, 1000000.0, "ISG request rate in redistribution and hybrid", p.ramp.t_isg_rate),
            rp!("T_eng_out_rate", 172, "N.m/s", 1.0, 1000000.0, "engine request rate when ramping out", p.ramp.t_eng_out_rate),
            rp!("T_eng_settle_rate", 173, "N.m/s", 0.0, 100000.0, "engine torque settled below this rate of its report", p.ramp.t_eng_settle_rate),
            rp!("T_unload_tol", 174, "N.m", 0.0, 500.0, "S0 to neutral when the input-side torque is below this", p.ramp.t_unload_tol),
            rp!("T_isg_unload_rate", 175, "N.m/s", 1.0, 1000000.0, "ISG unloading rate before neutral", p.ramp.t_isg_unload_rate),
            rp!("p_lock_frac", 176, "", 0.0, 1.0, "clutch pressure when locked, fraction of p_max", p.ramp.p_lock_frac),
            rp!("T_release_rate", 165, "N.m/s", 1.0, 1000000.0, "mode 8 after the fuel cut: rate at which the clutch capacity falls once it has dropped to release_margin times the engine's reported drag (plus 10 N.m), so the TM takes the drag over as the clutch lets go", p.ramp.t_release_rate),
            rp!("release_margin", 166, "", 0.0, 100.0, "mode 8 after the fuel cut: multiple of the engine's reported drag the clutch still carries when the release ramp starts", p.ramp.release_margin),
            rp!("p_lock_rate", 177, "1/s", 0.01, 1000.0, "pressure rise rate to lock, fraction of p_max per s", p.ramp.p_lock_rate),
            rp!("t_crank_wait", 178, "s", 0.0, 5.0, "crank-pressure adaptation: time after the command reached p_crank_frac before the pressure rises if the engine is not turning (nominal engine turns within 0.05-0.14 s; hydraulics 20 ms dead time + 30 ms lag)", p.crank.t_wait),
            rp!("n_crank_turn", 179, "rpm", 0.0, 1000.0, "crank-pressure adaptation: engine counts as turning from this measured speed (far below the 751 rpm ignition speed)", p.crank.n_turn),
            rp!("p_crank_rise_rate", 180, "1/s", 0.0, 100.0, "crank-pressure adaptation: rise rate of the crank pressure while the engine does not turn, fraction of p_max per s (1.5 % per 50 ms hydraulic delay: small overshoot of the breakaway level; 10 % to 25 % in 0.5 s)", p.crank.rate),
            rp!("p_crank_max_frac", 181, "", 0.0, 1.0, "crank-pressure adaptation: ceiling of the adapted crank pressure, fraction of p_max (25 %: 147 N.m nominal, about 3 x the 50 N.m breakaway + compression torque)", p.crank.frac_max),
            rp!("k_ad", 182, "N.m.s/rad", 0.0, 10000.0, "active driveline damping on the TM, both strategies alike (wheel side): T_tm += -k_ad*(w_out/i0 - v_veh/r_wheel)/(i2*i0) from S0 engagement in stage 6 until t_ad_hold into hybrid; 0 off (default: designed for no loop delay it sustains the shuffle beyond about 20 ms of extra command delay)", p.damping.k),
            rp!("t_ad_lead", 183, "s", 0.0, 1.0, "phase lead of the active damping signal (extrapolation of the twist rate by its backward difference)", p.damping.t_lead),
            rp!("t_ad_hold", 184, "s", 0.0, 10.0, "active damping stays on this long in hybrid after an E-to-H switch (linear fade over the last half)", p.damping.t_hold),
            rp!("T_ad_max", 185, "N.m", 0.0, 500.0, "limit of the active damping torque at the TM shaft", p.damping.t_max),
            rp!("t_eng_model_dead", 186, "s", 0.0, 1.0, "engine model of the TM fill: request-to-torque dead time (10 ms CAN + the engine's 50 ms)", p.engine_model.t_dead),
            rp!("tau_eng_model", 187, "s", 0.0, 2.0, "engine model of the TM fill: first-order lag of the engine torque", p.engine_model.tau),
            rp!("t_fill_ahead", 188, "s", 0.0, 1.0, "TM fill horizon: the fill counts on the model's engine torque this long after the sample, when the TM command acts (10 ms CAN + 5 ms MCU dead time + half its lag)", p.engine_model.t_ahead),
            rp!("t_report_age", 189, "s", 0.0, 1.0, "age of the ECU's torque report when the HCU reads it (the fill corrects the model by the report at that age)", p.engine_model.t_report_age),
            rp!("t_loop_nominal", 190, "s", 0.0, 1.0, "loop round trip (TM command to its torque report) the delay-compensation parameters (adrc_t_delay, t_fill_ahead) are set for; the online estimate's offset from it (either sign) is added to them", p.loop_delay.t_nominal),
            rp!("t_loop_forget", 191, "s", 0.01, 1000.0, "forgetting time of the online loop-delay estimate (matches the TM's torque report against the commands sent); 0 turns the adaptation off", p.loop_delay.t_forget),
            rp!("T_lash_zone", 192, "N.m", 0.0, 1000.0, "backlash crossing: half width of the band around zero wheel torque in which the demand's rate is limited", p.lash.t_zone),
            rp!("dTdt_lash", 193, "N.m/s", 0.0, 1000000.0, "backlash crossing: largest rate of the wheel-torque demand inside the band (1000 N.m/s: the 1 deg free angle is crossed in about 70 ms); 0 off", p.lash.rate),
            rp!("dTdt_lash_exit", 198, "N.m/s", 1.0, 1000000.0, "backlash crossing: largest rate at which the limited demand catches up with the driver's after leaving the band (instead of a step onto the flanks that have just met)", p.lash.rate_exit),
            rp!("T_lash_inner", 199, "N.m", 0.0, 1000.0, "backlash crossing: depth below zero of the inner stage of a falling crossing (tip-out, braking), crossed at dTdt_lash_inner: the delivered torque lags the demand, so the flanks separate after it has passed zero and travel while it goes on below (150: the band's lower half); 0 off", p.lash.t_inner),
            rp!("dTdt_lash_inner", 241, "N.m/s", 1.0, 1000000.0, "backlash crossing: largest rate of the demand in the inner stage of a falling crossing, at most dTdt_lash (350: less torque builds up over the free angle, the flanks meet more slowly; only on falling crossings, where holding the demand back costs no speed band)", p.lash.rate_inner),
            rp!("t_lash_ramp", 242, "s", 0.0, 10.0, "backlash crossing: a higher rate limit (band to exit rate) is reached at no more than (dTdt_lash_exit - dTdt_lash)/t_lash_ramp, not in a step, and the catch-up after the band slows down at that rate as it reaches the driver's demand: a step in the rate is a step in the jerk, which excites the shuffle just after the flanks have met (0.3 s: longer than one shuffle period, about 0.2 s); 0 steps", p.lash.t_ramp),
            rp!("t_switch_max", 194, "s", 0.1, 60.0, "a switch still in stages 3-5, or a shift not done, this long after its start aborts to mode 11", p.mode.t_switch_max),
            rp!("t_sync_max", 195, "s", 0.0, 10.0, "mode 11 gives up re-engaging S0 after this long and returns to electric drive on the TM alone", p.mode.t_sync_max),
            rp!("t_sync_hold_loop", 196, "s", 0.001, 1.0, "S0 engagement: delay of the ISG speed hold's loop from the speed sample to the ISG torque (10 ms CAN in + 10 ms CAN out + 5 ms MCU dead time + 10 ms MCU lag + half a sample); with pm_sync_hold it sets the gain of the slip feedback", p.sync_hold.t_loop),
            rp!("pm_sync_hold", 197, "deg", 0.0, 90.0, "S0 engagement: phase margin of the ISG speed hold (slip feedback on top of the torque that passes nothing across S0, gain (90 deg - pm)/t_sync_hold_loop * J_in/i1); 90 turns the feedback off", p.sync_hold.pm_deg),
            $($extra),*
        ]
    };
}

static COORDINATED_VARS: &[Variable<CoordinatedController>] = controller_vars![
    rp!("kp0", 200, "N.m.s/rad", 0.0, 100.0, "fuzzy PI base proportional gain Kp0", s.p.fuzzy.kp0),
    rp!("ki0", 201, "N.m/rad", 0.0, 1000.0, "fuzzy PI base integral gain Ki0", s.p.fuzzy.ki0),
    rp!("beta_p", 202, "N.m.s/rad", 0.0, 100.0, "fuzzy PI: Kp = Kp0 + beta_p*dKp", s.p.fuzzy.beta_p),
    rp!("beta_i", 203, "N.m/rad", 0.0, 1000.0, "fuzzy PI: Ki = Ki0 + beta_i*dKi", s.p.fuzzy.beta_i),
    rp!("k_e", 204, "s/rad", 0.0, 100.0, "fuzzy quantization factor of e onto [-6, 6]", s.p.fuzzy.k_e),
    rp!("k_ec", 205, "s2/rad", 0.0, 10.0, "fuzzy quantization factor of ec onto [-6, 6]", s.p.fuzzy.k_ec),
    rp!("T_eng_fpi_min", 206, "N.m", -1000.0, 1000.0, "fuzzy PI output lower limit", s.p.fuzzy.u_min),
    rp!("T_eng_fpi_max", 207, "N.m", 0.0, 1000.0, "fuzzy PI output upper limit", s.p.fuzzy.u_max),
    rp!("adrc_r", 210, "rad/s3", 1.0, 10000000.0, "ADRC TD speed factor r", s.p.adrc.r),
    rp!("adrc_h0", 211, "s", 0.0001, 1.0, "ADRC TD filter factor h0 (3 Ts: halves the stage-4 synchronization tail of the paper's 6 Ts)", s.p.adrc.h0),
    rp!("adrc_beta01", 212, "1/s", 0.0, 10000.0, "ESO gain beta01 (3 w_o, w_o = 40 rad/s)", s.p.adrc.beta01),
    rp!("adrc_beta02", 213, "", 0.0, 10000000.0, "ESO gain beta02 (3 w_o^2)", s.p.adrc.beta02),
    rp!("adrc_beta03", 214, "", 0.0, 1000000000.0, "ESO gain beta03 (w_o^3)", s.p.adrc.beta03),
    rp!("adrc_delta_eso", 215, "rad/s", 1e-06, 100.0, "ESO fal linear segment", s.p.adrc.delta_eso),
    rp!("adrc_beta1", 216, "", 0.0, 100000.0, "NLSEF gain on e1", s.p.adrc.beta1),
    rp!("adrc_beta2", 217, "", 0.0, 100000.0, "NLSEF gain on e2", s.p.adrc.beta2),
    rp!("adrc_a1", 218, "", 0.0, 1.0, "NLSEF exponent a1 (0 < a1 < 1)", s.p.adrc.a1),
    rp!("adrc_a2", 219, "", 1.0, 10.0, "NLSEF exponent a2 (> 1)", s.p.adrc.a2),
    rp!("adrc_delta", 220, "rad/s", 1e-06, 100.0, "NLSEF fal linear segment", s.p.adrc.delta),
    rp!("adrc_b0", 221, "rad/s2/N.m", 0.001, 10000.0, "ADRC b0 with C0 open: i1/I2", s.p.adrc.b0),
    rp!("adrc_b0_locked", 222, "rad/s2/N.m", 0.001, 10000.0, "ADRC b0 with C0 locked: i1/(I1+I2)", s.p.b0_locked),
    rp!("T_isg_rate_max", 223, "N.m/s", 1.0, 10000000.0, "limit of the ADRC output (ISG torque rate)", s.p.t_isg_rate_max),
    rp!("p_crank_frac", 224, "", 0.0, 1.0, "clutch pressure while cranking, fraction of p_max (paper: 10 %)", s.p.p_crank_frac),
    rp!("n_in_crank", 225, "rpm", 0.0, 6000.0, "input-shaft speed held by the ISG while cranking", s.p.n_in_crank),
    rp!("k_ff_clutch", 226, "", 0.0, 2.0, "weight of the clutch-torque feedforward on the ISG", s.p.k_ff_clutch),
    rp!("T_eng_start", 227, "N.m", 0.0, 500.0, "engine request preset at ignition", s.p.t_eng_start),
    rp!("T_isg_neutral_tol", 246, "N.m", 0.0, 500.0, "stage 2: S0 is commanded to neutral once the ISG's own torque report is below this (the TM has taken its share over)", s.p.t_isg_neutral_tol),
    rp!("t_unload_max", 247, "s", 0.0, 10.0, "stage 2: S0 is commanded to neutral after this long even if the ISG report is not yet low (fallback: the dog stays in until the torque through S0 is small)", s.p.t_unload_max),
    rp!("adrc_r_crank", 240, "rad/s3", 1.0, 10000000.0, "ADRC TD speed factor r in stages 2-3 (S0 neutral, C0 slipping: the light input shaft is brought down to n_in_crank fast to cut slip work)", s.p.r_crank),
    bool_param("eng_sync_assist", 236, "true: once C0 is locked the fuzzy PI drives the engine toward ig*w_out (helps the ISG synchronize); false: toward w_in", |m| m.s.p.eng_sync_assist, |m, v| m.s.p.eng_sync_assist = v),
    rp!("T_eng_redist_rate", 237, "N.m/s", 1.0, 1000000.0, "engine request rate in stage 6 (the TM fills from the engine torque report)", s.p.t_eng_redist_rate),
    rp!("T_eng_done_tol", 238, "", 0.0, 1.0, "stage 6 ends when the engine report is within this fraction of its target share minus T_eng_loss_est (0: report settled below T_eng_settle_rate)", s.p.t_eng_done_tol),
    rp!("adrc_t_delay", 245, "s", 0.0, 1.0, "loop delay the ADRC's observer compensates (whole samples, at most 16): the ESO is fed the control of that long ago and the feedback acts on the state predicted through the controls since; 0: the classical ADRC", s.p.adrc.t_delay),
    rp!("T_eng_loss_est", 239, "N.m", 0.0, 200.0, "engine friction estimate: the ECU report (crankshaft torque) lies this much below the combustion request", s.p.t_eng_loss_est),
];

static BASELINE_VARS: &[Variable<BaselineController>] = controller_vars![
    rp!("p_crank_frac", 224, "", 0.0, 1.0, "clutch crank pressure, fraction of p_max", s.p.p_crank_frac),
    rp!("p_crank_rate", 230, "1/s", 0.0, 100.0, "crank pressure ramp rate, fraction of p_max per s", s.p.p_crank_rate),
    rp!("kp_eng", 231, "N.m.s/rad", 0.0, 100.0, "engine speed PI proportional gain", s.p.kp_eng),
    rp!("ki_eng", 232, "N.m/rad", 0.0, 1000.0, "engine speed PI integral gain", s.p.ki_eng),
    rp!("T_eng_start", 227, "N.m", 0.0, 500.0, "engine request preset at ignition", s.p.t_eng_start),
    rp!("T_eng_pi_max", 233, "N.m", 0.0, 1000.0, "engine speed PI output limit", s.p.t_eng_pi_max),
    rp!("kp_isg", 234, "N.m.s/rad", 0.0, 1000.0, "ISG speed-sync PI proportional gain (shifts)", s.p.kp_isg),
    rp!("ki_isg", 235, "N.m/rad", 0.0, 10000.0, "ISG speed-sync PI integral gain (shifts)", s.p.ki_isg),
];

const EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 1800.0, step_size: 0.01 };

/// What tells the two controller FMUs apart: their identity, variable
/// table and documentation; the rest of [`FmuModel`] is the common
/// [`Controller`]'s.
impl<S: crate::controller::Strategy> Controller<S> {
    /// The checks of the initialization for parameters set in step mode:
    /// the bounds and the cross-checks of both parameter sets. Nothing is
    /// derived from the parameters at the initialization, so nothing else
    /// changes.
    pub fn retune_check(&self) -> Result<(), String>
    where
        Self: FmuModel,
    {
        check_parameter_bounds(self)?;
        self.p.validate()?;
        self.s.validate()
    }
}

pub trait StrategyFmu: crate::controller::Strategy {
    /// modelName and modelIdentifier.
    const MODEL_NAME: &'static str;
    /// GUID checked by fmi2Instantiate.
    const GUID: &'static str;
    /// One-line description for modelDescription.xml.
    const DESCRIPTION: &'static str;
    /// The variable table.
    fn variables() -> &'static [Variable<Controller<Self>>];
    /// documentation/index.html fragment.
    fn documentation_html() -> &'static str;
}

impl StrategyFmu for Coordinated {
    const MODEL_NAME: &'static str = "DhtCoordinatedController";
    const GUID: &'static str = "{9d2e7c14-6b3a-4f58-8c07-1e5a3b9d2c02}";
    const DESCRIPTION: &'static str = "DHT hybrid control unit: driver model, torque split and the coordinated E-to-H mode switch (adaptive fuzzy PI engine speed control, ADRC on the ISG, TM torque feedforward)";
    fn variables() -> &'static [Variable<CoordinatedController>] {
        COORDINATED_VARS
    }
    fn documentation_html() -> &'static str {
        crate::DOC_COORDINATED_HTML
    }
}

impl StrategyFmu for Baseline {
    const MODEL_NAME: &'static str = "DhtBaselineController";
    const GUID: &'static str = "{3f8a1b6d-0c4e-4a27-b5d9-6e2f7a8c4d03}";
    const DESCRIPTION: &'static str =
        "DHT hybrid control unit: driver model, torque split and the traditional (baseline) E-to-H mode switch (clutch-only engine start, fixed-gain PI)";
    fn variables() -> &'static [Variable<BaselineController>] {
        BASELINE_VARS
    }
    fn documentation_html() -> &'static str {
        crate::DOC_BASELINE_HTML
    }
}

impl<S: StrategyFmu> FmuModel for Controller<S> {
    const MODEL_NAME: &'static str = S::MODEL_NAME;
    const MODEL_IDENTIFIER: &'static str = S::MODEL_NAME;
    const GUID: &'static str = S::GUID;
    const DESCRIPTION: &'static str = S::DESCRIPTION;
    fn variables() -> &'static [Variable<Self>] {
        S::variables()
    }
    fn default_experiment() -> DefaultExperiment {
        EXPERIMENT
    }
    fn documentation_html() -> &'static str {
        S::documentation_html()
    }
    fn initialize(&mut self, start_time: f64, log: &mut dyn EventLog) -> Result<(), String> {
        check_parameter_bounds(self)?;
        self.init_at(start_time, log)
    }
    fn retune(&mut self, _log: &mut dyn EventLog) -> Result<(), String> {
        self.retune_check()
    }
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventLog) -> Result<(), String> {
        self.step(t, h, log)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    fn check<M: FmuModel>() {
        let vars = M::variables();
        let mut vrs = HashSet::new();
        let mut names = HashSet::new();
        for v in vars {
            assert!(vrs.insert(v.vr), "duplicate value reference {}", v.vr);
            assert!(names.insert(v.name), "duplicate name {}", v.name);
        }
        // the interface of docs/interface.md with the causality a master connects
        let causality = |n: &str| vars.iter().find(|v| v.name == n).map(|v| v.causality);
        for n in interface::BUS_SIGNAL_NAMES.iter().chain(&["v_target"]) {
            assert_eq!(causality(n), Some(Causality::Input), "{n}");
        }
        for n in interface::COMMAND_NAMES.iter().chain(&["mode", "T_dem", "v_ref"]) {
            assert_eq!(causality(n), Some(Causality::Output), "{n}");
        }
        assert!(!names.contains("T_clutch"), "the controller must not read T_clutch");
        // every Real and Integer parameter has both bounds, the default
        // inside them (dht_fmi::check_parameter_bounds at initialization)
        for v in vars.iter().filter(|v| v.causality == Causality::Parameter && v.var_type() != VarType::Boolean) {
            assert!(v.min.is_some() && v.max.is_some(), "parameter {} needs min and max", v.name);
        }
        assert_eq!(check_parameter_bounds(&M::default()), Ok(()));
    }

    #[test]
    fn out_of_bounds_parameters_are_refused_at_initialization() {
        // v_e2h = 30 meant as km/h is 30 m/s, above the 25 m/s bound
        let mut c = CoordinatedController::default();
        c.p.mode.v_e2h = 30.0;
        let e = c.initialize(0.0, &mut NoLog).unwrap_err();
        assert!(e.contains("v_e2h") && e.contains("[0, 25]"), "{e}");
        let mut b = BaselineController::default();
        b.s.p.kp_eng = -1.0;
        assert!(b.initialize(0.0, &mut NoLog).unwrap_err().contains("kp_eng"));
    }

    #[test]
    fn tunable_parameters_are_the_control_law_s_and_checked_like_at_initialization() {
        let tun = |vars: &[Variable<CoordinatedController>], n: &str| {
            vars.iter().find(|v| v.name == n).map(|v| v.variability)
        };
        let vars = CoordinatedController::variables();
        for n in [
            "adrc_beta1",
            "adrc_beta2",
            "beta_p",
            "k_e",
            "p_crank_frac",
            "p_lock_rate",
            "v_up",
            "t_min_hybrid",
            "m_veh",
        ] {
            assert_eq!(tun(vars, n), Some(Variability::Tunable), "{n}");
        }
        for n in ["Ts", "i1", "ig1", "I2", "T_tm_max", "p_clutch_max", "r_wheel", "eng_sync_assist"] {
            assert_eq!(tun(vars, n), Some(Variability::Fixed), "{n}");
        }
        let mut c = CoordinatedController::default();
        c.initialize(0.0, &mut NoLog).unwrap();
        assert_eq!(c.retune(&mut NoLog), Ok(()));
        c.p.mode.v_e2h = 30.0;
        assert!(c.retune(&mut NoLog).unwrap_err().contains("v_e2h"));
    }

    #[test]
    fn tables_are_consistent() {
        check::<CoordinatedController>();
        check::<BaselineController>();
    }

    #[test]
    fn any_step_runs_the_samples_it_crosses() {
        // 10 ms steps against 4 ms, 15 ms and 50 ms steps and a 3.4e-12 s
        // one: with the inputs unchanged the same samples run, so the
        // outputs agree wherever both runs have a communication point.
        let run = |steps: &[f64]| {
            let mut c = CoordinatedController::default();
            c.u.v_target = 8.0;
            c.initialize(0.0, &mut NoLog).unwrap();
            let mut t = 0.0;
            for &h in steps {
                c.do_step(t, h, &mut NoLog).unwrap();
                t += h;
            }
            (c.y, c.core.clock.next)
        };
        let reference = run(&[0.01; 6]);
        assert_eq!(reference.1, 6);
        for steps in [&[0.004; 15][..], &[0.015; 4][..], &[0.05, 0.01][..], &[0.02, 3.4e-12, 0.04 - 3.4e-12][..]] {
            assert_eq!(run(steps), reference, "{steps:?}");
        }
        // a short step crossing no instant leaves the outputs as they were
        let mut c = BaselineController::default();
        c.u.v_target = 8.0;
        c.initialize(0.0, &mut NoLog).unwrap();
        c.do_step(0.0, 0.004, &mut NoLog).unwrap(); // sample 0 at 0
        c.u.v_target = 20.0;
        let y = c.y;
        c.do_step(0.004, 0.004, &mut NoLog).unwrap(); // none
        assert_eq!((c.y, c.core.clock.next), (y, 1));
        c.do_step(0.008, 0.004, &mut NoLog).unwrap(); // sample 1 at 0.01
        assert_ne!(c.y, y);
        assert_eq!(c.core.clock.next, 2);
    }

    #[test]
    fn serde_round_trip() {
        let mut c = CoordinatedController::default();
        c.s.p.n_in_crank = 777.0;
        c.core.t_in_mode = 1.25;
        let json = serde_json::to_string(&c).unwrap();
        let back: CoordinatedController = serde_json::from_str(&json).unwrap();
        assert_eq!(back.s.p.n_in_crank, 777.0);
        assert_eq!(back.core.t_in_mode, 1.25);
        let b = BaselineController::default();
        let back: BaselineController = serde_json::from_str(&serde_json::to_string(&b).unwrap()).unwrap();
        assert_eq!(back.s.p, b.s.p);
    }

    #[test]
    fn documentation_lists_modes() {
        assert!(CoordinatedController::documentation_html().contains("upshift"));
        assert!(BaselineController::documentation_html().contains("v_h2e"));
        for d in [CoordinatedController::documentation_html(), BaselineController::documentation_html()] {
            for n in [
                "t_crank_wait",
                "n_crank_turn",
                "p_crank_rise_rate",
                "p_crank_max_frac",
                "t_crank_max",
                "t_crank_retry",
            ] {
                assert!(d.contains(n), "documentation misses {n}");
            }
        }
    }
}
