//! The variable table of DhtPlant.fmu: value references, names, units,
//! descriptions (with the source of every parameter default).
//! VR ranges: inputs 1-99, outputs 100-199, locals 200-299, parameters 1000+.

use crate::bus::{Ecu, Sensor};
use crate::DhtPlant;
use dht_fmi::*;

type M = DhtPlant;

/// Alive counter of a CAN frame (`alive_*` outputs).
pub static ALIVE: IntegerType = IntegerType {
    name: "AliveCounter",
    description: "rolling alive counter of a CAN frame, 0 .. 15: frame k since the start carries k mod 16 (the start frame 0); the HCU keeps the counter of the last frame received",
    min: 0,
    max: 15,
    items: &[],
};

/// Phase of the synchronizer S0 (local `sync_phase`).
pub static SYNC_PHASE: IntegerType = IntegerType {
    name: "SyncPhase",
    description: "synchronizer S0 phase: 0 neutral, 1 fork travel, 2 cone synchronizing, 3 dog engaging, 4 engaged",
    min: 0,
    max: 4,
    items: &["neutral", "forkTravel", "coneSynchronizing", "dogEngaging", "engaged"],
};

pub static VARIABLES: &[Variable<M>] = &[
    // ---- inputs ----
    real_input("T_eng_req", 1, "N.m", "engine combustion torque request (effective after firing, dead time + lag, limited to 0..T_eng_max; the engine's own friction is subtracted)", |m| m.u.t_eng_req, |m, v| m.u.t_eng_req = v),
    bool_input("ign_enable", 2, "ignition/fuel enabled: the engine fires once faster than n_ign; false = fuel cut", |m| m.u.ign_enable, |m, v| m.u.ign_enable = v),
    real_input("T_isg_req", 3, "N.m", "ISG torque request at the ISG shaft", |m| m.u.t_isg_req, |m, v| m.u.t_isg_req = v),
    real_input("T_tm_req", 4, "N.m", "TM torque request at the TM shaft", |m| m.u.t_tm_req, |m, v| m.u.t_tm_req = v),
    real_input("p_clutch_cmd", 5, "Pa", "clutch C0 pressure command (0 .. p_clutch_max)", |m| m.u.p_clutch_cmd, |m, v| m.u.p_clutch_cmd = v),
    with_int_type(&interface::SYNC_STATE, int_input("sync_cmd", 6, None, None, "synchronizer S0 command: 0 neutral, 1 gear 1, 2 gear 2", |m| m.u.sync_cmd, |m, v| m.u.sync_cmd = v)),
    real_input("T_brake_req", 7, "N.m", "friction brake torque request at the wheels (total, >= 0)", |m| m.u.t_brake_req, |m, v| m.u.t_brake_req = v),
    // ---- outputs ----
    real_output("v_veh", 100, "m/s", "vehicle speed r*w_wheel", |m| m.y.v_veh),
    real_output("a_veh", 101, "m/s2", "vehicle acceleration: mean wheel acceleration over the last communication step, r*(w_wheel(t+h) - w_wheel(t))/h", |m| m.y.a_veh),
    real_output("x_veh", 102, "m", "distance travelled", |m| m.y.x_veh),
    real_output("w_eng", 103, "rad/s", "engine / clutch driving side speed", |m| m.y.w_eng),
    real_output("w_in", 104, "rad/s", "AMT input shaft / clutch driven side speed", |m| m.y.w_in),
    real_output("w_out", 105, "rad/s", "AMT output shaft speed", |m| m.y.w_out),
    real_output("w_wheel", 106, "rad/s", "wheel speed", |m| m.y.w_wheel),
    real_output("w_isg", 107, "rad/s", "ISG rotor speed i1*w_in", |m| m.y.w_isg),
    real_output("w_tm", 108, "rad/s", "TM rotor speed i2*w_out", |m| m.y.w_tm),
    real_output("T_clutch", 109, "N.m", "torque transmitted by C0, positive from engine to input shaft (evaluation only)", |m| m.y.t_clutch),
    real_output("T_eng", 110, "N.m", "true engine crankshaft torque delivered (combustion minus friction and compression; negative while cranking; evaluation only: the controller reads the ECU's report T_eng_meas)", |m| m.y.t_eng),
    real_output("T_isg", 111, "N.m", "ISG torque delivered at its shaft", |m| m.y.t_isg),
    real_output("T_tm", 112, "N.m", "TM torque delivered at its shaft", |m| m.y.t_tm),
    real_output("T_brake", 113, "N.m", "friction brake torque applied at the wheels (magnitude)", |m| m.y.t_brake),
    real_output("T_shaft", 114, "N.m", "half-shaft torque (both shafts) k0*theta0 + c0*dtheta0/dt", |m| m.y.t_shaft),
    real_output("p_clutch", 115, "Pa", "actual clutch pressure after dead time and lag", |m| m.y.p_clutch),
    with_int_type(&interface::CLUTCH_STATE, int_output("clutch_state", 116, "clutch C0: 0 open, 1 slipping, 2 locked", |m| m.y.clutch_state)),
    with_int_type(&interface::SYNC_STATE, int_output("sync_state", 117, "synchronizer S0: 0 neutral, 1 gear 1, 2 gear 2", |m| m.y.sync_state)),
    with_int_type(&interface::ENGINE_STATE, int_output("engine_state", 118, "engine: 0 stopped, 1 turning without combustion, 2 running", |m| m.y.engine_state)),
    int_output("n_stall", 119, "number of engine stalls since start", |m| m.y.n_stall),
    real_output("E_eng", 120, "J", "cumulative engine crankshaft work", |m| m.y.energy.e_eng),
    real_output("E_isg", 121, "J", "cumulative ISG shaft work", |m| m.y.energy.e_isg),
    real_output("E_tm", 122, "J", "cumulative TM shaft work", |m| m.y.energy.e_tm),
    real_output("E_stored", 123, "J", "kinetic energy of all inertias and the vehicle plus half-shaft spring energy", |m| m.y.e_stored),
    real_output("E_road", 124, "J", "cumulative road-load loss (aerodynamic drag and rolling resistance)", |m| m.y.energy.e_road),
    real_output("E_brake", 125, "J", "cumulative friction brake loss", |m| m.y.energy.e_brake),
    real_output("E_slip", 126, "J", "cumulative clutch slip loss", |m| m.y.energy.e_slip),
    real_output("E_damp", 127, "J", "cumulative half-shaft damping loss", |m| m.y.energy.e_damp),
    real_output("E_merge", 128, "J", "cumulative loss of the speed merges at clutch lock and synchronizer engagement", |m| m.y.energy.e_merge),
    real_output("E_residual", 129, "J", "energy audit residual: sources - (E_stored - E_stored(start)) - losses", |m| m.y.e_residual),
    real_output("E_sync", 130, "J", "cumulative synchronizer cone slip loss", |m| m.y.energy.e_sync),
    // ---- outputs: what the HCU reads over the bus (t_meas_delay old) ----
    real_output("v_veh_meas", 140, "m/s", "measured vehicle speed (wheel speed sensors), t_meas_delay old", |m| m.y.meas.bus.v_veh),
    real_output("a_veh_meas", 141, "m/s2", "measured vehicle acceleration (ESC): r times the difference quotient of the measured wheel speed over the frame cycle t_can_frame (over the communication step when t_can_frame = 0)", |m| m.y.meas.bus.a_veh),
    real_output("w_eng_meas", 142, "rad/s", "measured engine speed (ECU), t_meas_delay old", |m| m.y.meas.bus.w_eng),
    real_output("w_in_meas", 143, "rad/s", "measured AMT input shaft speed (TCU), t_meas_delay old", |m| m.y.meas.bus.w_in),
    real_output("w_out_meas", 144, "rad/s", "measured AMT output shaft speed (TCU), t_meas_delay old", |m| m.y.meas.bus.w_out),
    real_output("p_clutch_meas", 145, "Pa", "measured clutch pressure (TCU), t_meas_delay old", |m| m.y.meas.bus.p_clutch),
    real_output("T_eng_meas", 146, "N.m", "ECU engine torque report, t_meas_delay old: model-based estimate (combustion torque model times 1 + T_eng_report_err, minus friction model, no compression pulses) or, with T_eng_report_estimated = false, the true crankshaft torque", |m| m.y.meas.bus.t_eng),
    real_output("T_isg_meas", 147, "N.m", "ISG torque report of its MCU, t_meas_delay old: its estimate T_isg*(1 + T_isg_report_err) + T_isg_report_offset, not the true torque", |m| m.y.meas.bus.t_isg),
    real_output("T_tm_meas", 148, "N.m", "TM torque report of its MCU, t_meas_delay old: its estimate T_tm*(1 + T_tm_report_err) + T_tm_report_offset, not the true torque", |m| m.y.meas.bus.t_tm),
    with_int_type(&interface::CLUTCH_STATE, int_output("clutch_state_meas", 149, "the TCU's clutch state (codes of clutch_state), t_meas_delay old: inferred from its measured slip and pressure (clutch_state_inferred), or the true state", |m| m.y.meas.bus.clutch_state)),
    with_int_type(&interface::SYNC_STATE, int_output("sync_state_meas", 150, "measured synchronizer state (codes of sync_state), t_meas_delay old", |m| m.y.meas.bus.sync_state)),
    with_int_type(&interface::ENGINE_STATE, int_output("engine_state_meas", 151, "measured engine state (codes of engine_state), t_meas_delay old", |m| m.y.meas.bus.engine_state)),
    // ---- outputs: alive counters of the frames the HCU received ----
    with_int_type(&ALIVE, int_output("alive_ecu", 152, "alive counter of the engine ECU's last frame received (w_eng_meas, T_eng_meas, engine_state_meas): frame k carries k mod 16; not advancing = frame lost", |m| m.y.alive[Ecu::Engine as usize])),
    with_int_type(&ALIVE, int_output("alive_mcu_isg", 153, "alive counter of the ISG MCU's last frame received (T_isg_meas): frame k carries k mod 16; not advancing = frame lost", |m| m.y.alive[Ecu::McuIsg as usize])),
    with_int_type(&ALIVE, int_output("alive_mcu_tm", 154, "alive counter of the TM MCU's last frame received (T_tm_meas): frame k carries k mod 16; not advancing = frame lost", |m| m.y.alive[Ecu::McuTm as usize])),
    with_int_type(&ALIVE, int_output("alive_tcu", 155, "alive counter of the TCU's last frame received (w_in_meas, w_out_meas, p_clutch_meas, clutch_state_meas, sync_state_meas): frame k carries k mod 16; not advancing = frame lost", |m| m.y.alive[Ecu::Tcu as usize])),
    with_int_type(&ALIVE, int_output("alive_esc", 156, "alive counter of the brake/ESC unit's last frame received (v_veh_meas, a_veh_meas): frame k carries k mod 16; not advancing = frame lost", |m| m.y.alive[Ecu::Esc as usize])),
    // ---- locals ----
    as_local(real_output("T_sync", 200, "N.m", "synchronizer S0 torque at the input shaft (0 in neutral)", |m| m.t_sync())),
    with_int_type(&SYNC_PHASE, as_local(int_output("sync_phase", 201, "synchronizer S0 phase: 0 neutral, 1 fork travel, 2 cone synchronizing, 3 dog engaging, 4 engaged", |m| m.sync_phase()))),
    as_local(real_output("clutch_fill", 202, "1", "fill fraction of the clutch C0 piston chamber (1: plates touching, pressure acts)", |m| m.clutch_fill())),
    // ---- parameters: engine ----
    above_min(real_param("T_eng_max", 1000, "N.m", Some(0.0), Some(1000.0), "engine maximum torque; paper Table 1", |m| m.p.engine.t_max, |m, v| m.p.engine.t_max = v)),
    above_min(real_param("n_ign", 1001, "rpm", Some(0.0), Some(3000.0), "ignition speed; paper Section 3.4 (751 rpm)", |m| m.p.engine.n_ign, |m, v| m.p.engine.n_ign = v)),
    real_param("n_stall_limit", 1002, "rpm", Some(0.0), Some(2000.0), "a running engine below this speed stalls; assumption: typical stall speed of a passenger-car gasoline engine", |m| m.p.engine.n_stall, |m, v| m.p.engine.n_stall = v),
    above_min(real_param("n_eng_max", 1003, "rpm", Some(0.0), Some(12000.0), "rev limiter: no combustion torque above; assumption: usual gasoline engine limit", |m| m.p.engine.n_max, |m, v| m.p.engine.n_max = v)),
    real_param("T_eng_fric0", 1004, "N.m", Some(0.0), Some(200.0), "engine friction at low speed; design suggestion (docs/design.md section 3): 12-14 N.m below 750 rpm", |m| m.p.engine.t_fric0, |m, v| m.p.engine.t_fric0 = v),
    real_param("c_eng_fric", 1005, "N.m.s/rad", Some(0.0), Some(10.0), "speed-proportional engine friction/pumping loss; assumption: gives 13.6 N.m at 750 rpm and about 25 N.m at 6000 rpm", |m| m.p.engine.c_fric, |m, v| m.p.engine.c_fric = v),
    real_param("T_eng_breakaway", 1006, "N.m", Some(0.0), Some(500.0), "engine breakaway friction at standstill (total); design suggestion (docs/design.md section 3): 20-40 N.m, middle chosen", |m| m.p.engine.t_breakaway, |m, v| m.p.engine.t_breakaway = v),
    above_min(real_param("w_eng_breakaway", 1007, "rad/s", Some(0.0), Some(100.0), "speed over which the breakaway excess decays; assumption: about 30 rpm", |m| m.p.engine.w_breakaway, |m, v| m.p.engine.w_breakaway = v)),
    real_param("T_eng_comp", 1008, "N.m", Some(0.0), Some(200.0), "amplitude of the compression pulses (twice a revolution) while not firing; assumption: four-cylinder engine, mean-zero pulses of about 20 N.m", |m| m.p.engine.t_comp, |m, v| m.p.engine.t_comp = v),
    real_param("t_eng_dead", 1009, "s", Some(0.0), Some(1.0), "engine torque dead time; design suggestion (docs/design.md section 3): 50-100 ms, lower end (intake-to-power delay at idle speeds)", |m| m.p.engine.dead_time, |m, v| m.p.engine.dead_time = v),
    real_param("tau_eng", 1010, "s", Some(0.0), Some(2.0), "engine torque first-order lag; design suggestion (docs/design.md section 3): 0.1 s", |m| m.p.engine.tau, |m, v| m.p.engine.tau = v),
    real_param("T_eng_surge", 1011, "N.m", Some(0.0), Some(500.0), "ignition torque surge at the first firing, decaying exponentially; assumption: start enrichment of the first firings (the paper's test shows a surge at ignition)", |m| m.p.engine.t_surge, |m, v| m.p.engine.t_surge = v),
    real_param("T_eng_report_err", 1013, "1", Some(-0.5), Some(0.5), "relative error of the ECU's combustion torque estimate in T_eng_meas; assumption: an ECU torque model is accurate to a few percent, a 3 % overestimate", |m| m.p.engine.report_err, |m, v| m.p.engine.report_err = v),
    bool_param("T_eng_report_estimated", 1014, "T_eng_meas is the ECU's model-based estimate (true) or the true crankshaft torque (false: the ideal preset)", |m| m.p.engine.report_estimated, |m, v| m.p.engine.report_estimated = v),
    bool_param("fault_engine_no_fire", 1015, "fault: the engine turns but never fires (logged when it would have fired); off by default", |m| m.p.engine.fault_no_fire, |m, v| m.p.engine.fault_no_fire = v),
    real_param("tau_eng_surge", 1012, "s", Some(0.0), Some(2.0), "decay time of the ignition surge; assumption: the first few firings at 750-1000 rpm", |m| m.p.engine.tau_surge, |m, v| m.p.engine.tau_surge = v),
    // ---- parameters: clutch ----
    tunable(above_min(real_param("mu_d", 1020, "1", Some(0.0), Some(1.0), "clutch dynamic friction coefficient; design suggestion (docs/design.md section 3): wet clutch", |m| m.p.clutch.mu_d, |m, v| m.p.clutch.mu_d = v))),
    tunable(above_min(real_param("mu_s", 1021, "1", Some(0.0), Some(1.0), "clutch static friction coefficient (>= mu_d); assumption: a wet clutch's static coefficient is close to its low-slip dynamic one, 1.05*mu_d (ideal preset: 1.15*mu_d)", |m| m.p.clutch.mu_s, |m, v| m.p.clutch.mu_s = v))),
    above_min(real_param("R_c", 1022, "m", Some(0.0), Some(0.5), "clutch equivalent friction radius; design suggestion (docs/design.md section 3)", |m| m.p.clutch.r_c, |m, v| m.p.clutch.r_c = v)),
    above_min(real_param("N_c", 1023, "1", Some(0.0), Some(20.0), "number of clutch friction pairs; design suggestion (docs/design.md section 3)", |m| m.p.clutch.n_f, |m, v| m.p.clutch.n_f = v)),
    above_min(real_param("A_c", 1024, "m2", Some(0.0), Some(0.1), "clutch piston area; design suggestion (docs/design.md section 3) (capacity about 580 N.m at p_max)", |m| m.p.clutch.a_p, |m, v| m.p.clutch.a_p = v)),
    above_min(real_param("p_clutch_max", 1025, "Pa", Some(0.0), Some(1e7), "maximum clutch pressure; design suggestion (docs/design.md section 3)", |m| m.p.clutch.p_max, |m, v| m.p.clutch.p_max = v)),
    real_param("t_clutch_dead", 1026, "s", Some(0.0), Some(1.0), "clutch hydraulic dead time; design suggestion (docs/design.md section 3): 20 ms", |m| m.p.clutch.dead_time, |m, v| m.p.clutch.dead_time = v),
    real_param("tau_clutch", 1027, "s", Some(0.0), Some(1.0), "clutch hydraulic first-order lag; design suggestion (docs/design.md section 3): 30 ms", |m| m.p.clutch.tau, |m, v| m.p.clutch.tau = v),
    real_param("t_clutch_fill", 1029, "s", Some(0.0), Some(1.0), "fill time of the empty clutch piston chamber: no torque until filled, drains at the same rate below p_clutch_open; assumption: 50-150 ms for a wet clutch without a fast-fill pulse, 80 ms", |m| m.p.clutch.t_fill, |m, v| m.p.clutch.t_fill = v),
    real_param("k_mu_clutch", 1030, "1", Some(0.0), Some(2.0), "relative rise of the slipping friction coefficient from zero to high slip, mu(dw) = mu_d*(1 + k_mu_clutch*(1 - exp(-|dw|/w_mu_clutch))); assumption: wet paper friction material in ATF has a positive mu-slip gradient, +15 %", |m| m.p.clutch.k_mu, |m, v| m.p.clutch.k_mu = v),
    real_param("w_mu_clutch", 1031, "rad/s", Some(1e-3), Some(1e4), "slip speed over which the friction coefficient rises; assumption: about 500 rpm", |m| m.p.clutch.w_mu, |m, v| m.p.clutch.w_mu = v),
    bool_param("fault_clutch_stuck_open", 1032, "fault: the clutch carries no torque whatever the pressure (logged when pressure first acts); off by default", |m| m.p.clutch.fault_stuck_open, |m, v| m.p.clutch.fault_stuck_open = v),
    above_min(real_param("p_clutch_open", 1028, "Pa", Some(0.0), Some(1e5), "pressure below which the clutch is open; assumption: pressure taken as effective above the return spring, 1 kPa is about 0.05 N.m", |m| m.p.clutch.p_open, |m, v| m.p.clutch.p_open = v)),
    // ---- parameters: motors ----
    above_min(real_param("T_isg_max", 1040, "N.m", Some(0.0), Some(2000.0), "ISG maximum torque; paper Table 1", |m| m.p.isg.t_max, |m, v| m.p.isg.t_max = v)),
    above_min(real_param("P_isg_max", 1041, "W", Some(0.0), Some(1e6), "ISG maximum power; assumption: 55 kW, base speed 3500 rpm, typical P2 ISG of this torque class", |m| m.p.isg.p_max, |m, v| m.p.isg.p_max = v)),
    above_min(real_param("n_isg_max", 1042, "rpm", Some(0.0), Some(30000.0), "ISG maximum speed (zero torque above); paper Table 1", |m| m.p.isg.n_max, |m, v| m.p.isg.n_max = v)),
    real_param("tau_isg", 1043, "s", Some(0.0), Some(1.0), "ISG torque lag; design suggestion (docs/design.md section 3): 10 ms", |m| m.p.isg.tau, |m, v| m.p.isg.tau = v),
    real_param("t_isg_dead", 1048, "s", Some(0.0), Some(0.1), "ISG torque dead time in its MCU; assumption: half a 10 ms MCU/CAN task period (vehicle-level torque commands run at 5-10 ms periods, Walters et al., SAE 2014-01-0305)", |m| m.p.isg.dead_time, |m, v| m.p.isg.dead_time = v),
    real_param("dTdt_isg_max", 1049, "N.m/s", Some(1.0), Some(1e9), "ISG torque-rate limit of its MCU; assumption: 8000 N.m/s, within the 5000-10000 N.m/s of PMSM drives (ideal preset: 1e9, no limit)", |m| m.p.isg.rate_max, |m, v| m.p.isg.rate_max = v),
    real_param("fault_isg_derate", 1050, "1", Some(0.0), Some(1.0), "fault: ISG torque capability factor (1 healthy; logged when it first limits a request)", |m| m.p.fault_isg_derate, |m, v| m.p.fault_isg_derate = v),
    above_min(real_param("T_tm_max", 1044, "N.m", Some(0.0), Some(2000.0), "TM maximum torque; paper Table 1", |m| m.p.tm.t_max, |m, v| m.p.tm.t_max = v)),
    above_min(real_param("P_tm_max", 1045, "W", Some(0.0), Some(1e6), "TM maximum power; assumption: 130 kW, base speed about 5500 rpm, typical P3 traction motor of this torque class", |m| m.p.tm.p_max, |m, v| m.p.tm.p_max = v)),
    above_min(real_param("n_tm_max", 1046, "rpm", Some(0.0), Some(30000.0), "TM maximum speed (zero torque above); paper Table 1", |m| m.p.tm.n_max, |m, v| m.p.tm.n_max = v)),
    real_param("tau_tm", 1047, "s", Some(0.0), Some(1.0), "TM torque lag; design suggestion (docs/design.md section 3): 10 ms", |m| m.p.tm.tau, |m, v| m.p.tm.tau = v),
    real_param("t_tm_dead", 1051, "s", Some(0.0), Some(0.1), "TM torque dead time in its MCU; assumption as t_isg_dead", |m| m.p.tm.dead_time, |m, v| m.p.tm.dead_time = v),
    real_param("dTdt_tm_max", 1052, "N.m/s", Some(1.0), Some(1e9), "TM torque-rate limit of its MCU; assumption as dTdt_isg_max", |m| m.p.tm.rate_max, |m, v| m.p.tm.rate_max = v),
    // ---- parameters: transmission ----
    above_min(real_param("i_g1", 1060, "1", Some(0.0), Some(20.0), "AMT gear 1 ratio; paper Table 1", |m| m.p.sync.ratio_gear1, |m, v| m.p.sync.ratio_gear1 = v)),
    above_min(real_param("i_g2", 1061, "1", Some(0.0), Some(20.0), "AMT gear 2 ratio; paper Table 1", |m| m.p.sync.ratio_gear2, |m, v| m.p.sync.ratio_gear2 = v)),
    above_min(real_param("dn_sync", 1062, "rpm", Some(0.0), Some(1000.0), "largest speed difference across S0 at which a gear engages; paper Section 3.4 (20 rpm)", |m| m.p.sync.dn_sync, |m, v| m.p.sync.dn_sync = v)),
    real_param("t_sync_travel", 1066, "s", Some(0.0), Some(1.0), "fork travel of S0 from neutral to the cone; assumption: a synchronizer shift takes 0.1-0.3 s in all, 80 ms of it fork travel", |m| m.p.sync.t_travel, |m, v| m.p.sync.t_travel = v),
    real_param("T_sync_cone", 1067, "N.m", Some(0.0), Some(1000.0), "cone friction torque capacity of S0 at the input shaft (0: no cone, the gear engages below dn_sync); assumption: single cone, 800 N axial force, mu 0.1, 40 mm radius, 6.5 deg cone angle: about 30 N.m", |m| m.p.sync.t_cone, |m, v| m.p.sync.t_cone = v),
    real_param("t_sync_dog", 1068, "s", Some(0.0), Some(1.0), "dog engagement time of S0 after synchronism; assumption: 40 ms", |m| m.p.sync.t_dog, |m, v| m.p.sync.t_dog = v),
    real_param("T_sync_release", 1069, "N.m", Some(0.0), Some(1e6), "largest torque through S0 (at the input shaft) at which the dog can leave gear; assumption: 10 N.m (ideal preset: 1e6, any torque)", |m| m.p.sync.t_release, |m, v| m.p.sync.t_release = v),
    real_param("t_sync_out", 1070, "s", Some(0.0), Some(1.0), "sleeve travel out of gear once unloaded; assumption: 20 ms", |m| m.p.sync.t_out, |m, v| m.p.sync.t_out = v),
    bool_param("fault_sync_blocked", 1071, "fault: the S0 sleeve never passes the blocker, no gear engages (logged); off by default", |m| m.p.sync.fault_blocked, |m, v| m.p.sync.fault_blocked = v),
    above_min(real_param("i1", 1063, "1", Some(0.0), Some(20.0), "ISG reduction ratio; paper Table 1", |m| m.p.driveline.i1, |m, v| m.p.driveline.i1 = v)),
    above_min(real_param("i2", 1064, "1", Some(0.0), Some(20.0), "TM reduction ratio; paper Table 1", |m| m.p.driveline.i2, |m, v| m.p.driveline.i2 = v)),
    above_min(real_param("i0", 1065, "1", Some(0.0), Some(20.0), "final drive ratio; paper Table 2", |m| m.p.driveline.i0, |m, v| m.p.driveline.i0 = v)),
    // ---- parameters: inertias and shafts ----
    above_min(real_param("J_e", 1080, "kg.m2", Some(0.0), Some(100.0), "engine and flywheel inertia; design suggestion (docs/design.md section 3): cranks 0-751 rpm in about 0.3 s at 58 N.m", |m| m.p.driveline.j_e, |m, v| m.p.driveline.j_e = v)),
    above_min(real_param("J_cl", 1081, "kg.m2", Some(0.0), Some(100.0), "clutch driving disc inertia; design suggestion (docs/design.md section 3)", |m| m.p.driveline.j_cl, |m, v| m.p.driveline.j_cl = v)),
    above_min(real_param("J_cr", 1082, "kg.m2", Some(0.0), Some(100.0), "clutch driven disc inertia; design suggestion (docs/design.md section 3)", |m| m.p.driveline.j_cr, |m, v| m.p.driveline.j_cr = v)),
    above_min(real_param("J_isg", 1083, "kg.m2", Some(0.0), Some(100.0), "ISG rotor inertia (J_m1, reflected with i1^2); design suggestion (docs/design.md section 3)", |m| m.p.driveline.j_m1, |m, v| m.p.driveline.j_m1 = v)),
    above_min(real_param("J_si_ti", 1084, "kg.m2", Some(0.0), Some(100.0), "input shaft plus transmission input inertia J_si + J_ti; design suggestion (docs/design.md section 3)", |m| m.p.driveline.j_si_ti, |m, v| m.p.driveline.j_si_ti = v)),
    above_min(real_param("J_to_so", 1085, "kg.m2", Some(0.0), Some(100.0), "transmission output plus output shaft inertia J_to + J_so; design suggestion (docs/design.md section 3)", |m| m.p.driveline.j_to_so, |m, v| m.p.driveline.j_to_so = v)),
    above_min(real_param("J_tm", 1086, "kg.m2", Some(0.0), Some(100.0), "TM rotor inertia (J_m2, reflected with i2^2); design suggestion (docs/design.md section 3)", |m| m.p.driveline.j_m2, |m, v| m.p.driveline.j_m2 = v)),
    above_min(real_param("J_ra", 1087, "kg.m2", Some(0.0), Some(100.0), "rear axle / differential inertia; design suggestion (docs/design.md section 3)", |m| m.p.driveline.j_ra, |m, v| m.p.driveline.j_ra = v)),
    above_min(real_param("J_w", 1088, "kg.m2", Some(0.0), Some(100.0), "inertia of the four wheels; design suggestion (docs/design.md section 3): 4 x 1.1", |m| m.p.driveline.j_w, |m, v| m.p.driveline.j_w = v)),
    above_min(real_param("k0", 1089, "N.m/rad", Some(0.0), Some(1e7), "half-shaft stiffness (both shafts); design suggestion (docs/design.md section 3): shuffle mode 5-9 Hz", |m| m.p.driveline.k0, |m, v| m.p.driveline.k0 = v)),
    real_param("c0", 1090, "N.m.s/rad", Some(0.0), Some(1e5), "half-shaft damping (both shafts); design suggestion (docs/design.md section 3): damping ratio about 0.1", |m| m.p.driveline.c0, |m, v| m.p.driveline.c0 = v),
    real_param("backlash", 1091, "rad", Some(0.0), Some(0.2), "driveline backlash between output shaft and wheels, total free angle at the wheel side; assumption: about 1 deg for gears, differential and joints of a passenger-car driveline", |m| m.p.driveline.backlash, |m, v| m.p.driveline.backlash = v),
    // ---- parameters: vehicle ----
    tunable(above_min(real_param("m", 1100, "kg", Some(0.0), Some(1e5), "total vehicle mass; paper Table 2", |m| m.p.vehicle.m, |m, v| m.p.vehicle.m = v))),
    above_min(real_param("r", 1101, "m", Some(0.0), Some(2.0), "wheel rolling radius; paper Table 2", |m| m.p.vehicle.r, |m, v| m.p.vehicle.r = v)),
    tunable(real_param("Cd", 1102, "1", Some(0.0), Some(2.0), "aerodynamic drag coefficient; paper Table 2", |m| m.p.vehicle.cd, |m, v| m.p.vehicle.cd = v)),
    real_param("A_front", 1103, "m2", Some(0.0), Some(20.0), "frontal area; paper Table 2", |m| m.p.vehicle.a_front, |m, v| m.p.vehicle.a_front = v),
    tunable(real_param("f_roll", 1104, "1", Some(0.0), Some(0.5), "rolling resistance coefficient; paper Table 2", |m| m.p.vehicle.f_roll, |m, v| m.p.vehicle.f_roll = v)),
    tunable(real_param("rho_air", 1105, "kg/m3", Some(0.0), Some(2.0), "air density; design suggestion (docs/design.md section 3)", |m| m.p.vehicle.rho, |m, v| m.p.vehicle.rho = v)),
    real_param("g", 1106, "m/s2", Some(0.0), Some(20.0), "gravitational acceleration; standard value", |m| m.p.vehicle.g, |m, v| m.p.vehicle.g = v),
    // ---- parameters: bus ----
    real_param("t_cmd_delay", 1110, "s", Some(0.0), Some(0.2), "latency of every command from the HCU to the ECU/MCUs/TCU over CAN, in whole internal substeps; assumption: one 10 ms bus cycle", |m| m.p.bus.t_cmd_delay, |m, v| m.p.bus.t_cmd_delay = v),
    real_param("t_meas_delay", 1111, "s", Some(0.0), Some(0.2), "age of every *_meas output the HCU reads over CAN, in whole internal substeps; assumption: one 10 ms bus cycle", |m| m.p.bus.t_meas_delay, |m, v| m.p.bus.t_meas_delay = v),
    real_param("fault_meas_dropout_t", 1112, "s", Some(-1.0), Some(1e6), "fault: from this time on every frame to the HCU is lost: all *_meas outputs and the alive_* counters freeze at their last values (logged); negative: off (default -1)", |m| m.p.bus.fault_meas_dropout_t, |m, v| m.p.bus.fault_meas_dropout_t = v),
    // ---- parameters: simulation ----
    real_param("h_int", 1120, "s", Some(1e-5), Some(1e-3), "internal fixed step (a communication step that is not a multiple gets a shorter last substep); docs/design.md: 1 ms or less; at least 10 us so a step cannot turn into an endless loop", |m| m.p.h_int, |m, v| m.p.h_int = v),
    real_param("v_start", 1121, "m/s", Some(0.0), Some(70.0), "vehicle speed at the start time (driveline turning with it, half shaft untwisted); assumption: at rest", |m| m.p.v_start, |m, v| m.p.v_start = v),
    with_int_type(&interface::SYNC_STATE, int_param("sync_start", 1122, None, None, "synchronizer state at the start time (0 neutral, 1, 2); assumption: gear 1 as in electric drive", |m| m.p.sync_start, |m, v| m.p.sync_start = v)),
    // ---- parameters: friction brake hydraulics ----
    real_param("t_brake_dead", 1130, "s", Some(0.0), Some(0.2), "friction brake dead time from the request reaching the brake unit to the first pressure rise (valve switching, pad clearance); assumption: 25 ms, within the 20-30 ms of an ESC hydraulic unit or electric brake booster (Reif (ed.), Brakes, Brake Control and Driver Assistance Systems, Springer Vieweg 2014) (ideal preset: 0)", |m| m.p.brake.dead_time, |m, v| m.p.brake.dead_time = v),
    real_param("tau_brake", 1131, "s", Some(0.0), Some(1.0), "first-order lag of the applied brake torque (caliper and line volume filling); assumption: 70 ms, within 50-100 ms: an active brake booster builds its initial pressure within 100 ms (Volvo DSTC service information) (ideal preset: 0)", |m| m.p.brake.tau, |m, v| m.p.brake.tau = v),
    real_param("dTdt_brake_max", 1132, "N.m/s", Some(0.0), Some(1e9), "largest rate of change of the applied brake torque, rising and falling (0: no limit); assumption: 30000 N.m/s, about 430 bar/s at about 70 N.m/bar for the four brakes, a 1 g braking torque in about 0.25 s as an electric brake booster builds it (Reif (ed.), Brakes, Brake Control and Driver Assistance Systems, Springer Vieweg 2014) (ideal preset: 0)", |m| m.p.brake.rate_max, |m, v| m.p.brake.rate_max = v),
    // ---- parameters: measurement frames ----
    real_param("t_can_frame", 1140, "s", Some(0.0), Some(0.1), "cycle of the measurement frames each ECU sends to the HCU, one frame per ECU and cycle at the start time plus whole cycles (0: a frame at every communication point; else at least h_int); assumption: 10 ms, the cycle of powertrain CAN frames of speeds and torques (SAE J1939-71 sends the engine speed frame EEC1 every 10-20 ms) (ideal preset: 0)", |m| m.p.bus.t_frame, |m, v| m.p.bus.t_frame = v),
    real_param("frame_loss_p", 1141, "1", Some(0.0), Some(1.0), "fault: probability that a measurement frame is lost, drawn per frame and ECU (seeded by noise_seed): the HCU keeps that frame's signals and alive counter; off (0) by default", |m| m.p.bus.frame_loss_p, |m, v| m.p.bus.frame_loss_p = v),
    int_param("noise_seed", 1142, Some(0.0), Some(2147483647.0), "seed of the plant's random draws (SplitMix64; frame losses and sensor noise, one stream each): the same seed gives the same run bit for bit; assumption: 1", |m| m.p.bus.noise_seed, |m, v| m.p.bus.noise_seed = v),
    // ---- parameters: MCU torque reports ----
    real_param("T_isg_report_err", 1150, "1", Some(-0.5), Some(0.5), "relative error of the ISG MCU's torque estimate in T_isg_meas = T_isg*(1 + T_isg_report_err) + T_isg_report_offset; assumption: an inverter estimates its torque from the phase currents and a flux-linkage map to within a few percent (magnet temperature, saturation), +2 % (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.isg.report_err, |m, v| m.p.isg.report_err = v),
    real_param("T_isg_report_offset", 1151, "N.m", Some(-50.0), Some(50.0), "offset of the ISG MCU's torque estimate in T_isg_meas; assumption: a current-sensor offset, +0.5 N.m (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.isg.report_offset, |m, v| m.p.isg.report_offset = v),
    real_param("T_tm_report_err", 1152, "1", Some(-0.5), Some(0.5), "relative error of the TM MCU's torque estimate in T_tm_meas = T_tm*(1 + T_tm_report_err) + T_tm_report_offset; assumption as T_isg_report_err, -2 % (the two MCUs err independently) (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.tm.report_err, |m, v| m.p.tm.report_err = v),
    real_param("T_tm_report_offset", 1153, "N.m", Some(-50.0), Some(50.0), "offset of the TM MCU's torque estimate in T_tm_meas; assumption as T_isg_report_offset, -0.5 N.m (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.tm.report_offset, |m, v| m.p.tm.report_offset = v),
    // ---- parameters: sensor resolution and noise ----
    real_param("res_w_eng", 1160, "rpm", Some(0.0), Some(100.0), "resolution of the engine speed w_eng_meas (crank sensor of the engine ECU): x_meas = res*round((x + noise)/res), 0: off; assumption: 1 r/min, a passenger-car ECU's engine-speed signal (SAE J1939-71 scales the engine speed of EEC1 at 0.125 r/min per bit) (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.res[Sensor::WEng as usize], |m, v| m.p.bus.sensors.res[Sensor::WEng as usize] = v),
    real_param("res_w_in", 1161, "rpm", Some(0.0), Some(100.0), "resolution of the input-shaft speed w_in_meas (from the ISG's resolver): x_meas = res*round((x + noise)/res), 0: off; assumption: 0.5 r/min, the speed from a resolver-to-digital converter (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.res[Sensor::WIn as usize], |m, v| m.p.bus.sensors.res[Sensor::WIn as usize] = v),
    real_param("res_w_out", 1162, "rpm", Some(0.0), Some(100.0), "resolution of the output-shaft speed w_out_meas (from the TM's resolver): x_meas = res*round((x + noise)/res), 0: off; assumption: 0.5 r/min, as res_w_in (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.res[Sensor::WOut as usize], |m, v| m.p.bus.sensors.res[Sensor::WOut as usize] = v),
    real_param("res_v_veh", 1163, "km/h", Some(0.0), Some(10.0), "resolution of the vehicle speed v_veh_meas (wheel speed sensors of the ESC): x_meas = res*round((x + noise)/res), 0: off; assumption: 0.01 km/h, the usual scaling of the wheel and vehicle speed signals of an ESC frame (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.res[Sensor::VVeh as usize], |m, v| m.p.bus.sensors.res[Sensor::VVeh as usize] = v),
    real_param("res_p_clutch", 1164, "Pa", Some(0.0), Some(1e5), "resolution of the clutch pressure p_clutch_meas (pressure sensor of the TCU): x_meas = res*round((x + noise)/res), 0: off; assumption: 1 kPa, a 12-bit sample of a 0-4 MPa pressure transducer (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.res[Sensor::PClutch as usize], |m, v| m.p.bus.sensors.res[Sensor::PClutch as usize] = v),
    real_param("sigma_w_eng", 1165, "rpm", Some(0.0), Some(100.0), "standard deviation of the Gaussian noise on the engine speed w_eng_meas (crank sensor of the engine ECU), one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.5 r/min, crank-tooth timing jitter, small beside the resolution (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.sigma[Sensor::WEng as usize], |m, v| m.p.bus.sensors.sigma[Sensor::WEng as usize] = v),
    real_param("sigma_w_in", 1166, "rpm", Some(0.0), Some(100.0), "standard deviation of the Gaussian noise on the input-shaft speed w_in_meas (from the ISG's resolver), one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.25 r/min, small beside the resolution (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.sigma[Sensor::WIn as usize], |m, v| m.p.bus.sensors.sigma[Sensor::WIn as usize] = v),
    real_param("sigma_w_out", 1167, "rpm", Some(0.0), Some(100.0), "standard deviation of the Gaussian noise on the output-shaft speed w_out_meas (from the TM's resolver), one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.25 r/min, small beside the resolution (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.sigma[Sensor::WOut as usize], |m, v| m.p.bus.sensors.sigma[Sensor::WOut as usize] = v),
    real_param("sigma_v_veh", 1168, "km/h", Some(0.0), Some(10.0), "standard deviation of the Gaussian noise on the vehicle speed v_veh_meas (wheel speed sensors of the ESC), one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.005 km/h, small beside the resolution (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.sigma[Sensor::VVeh as usize], |m, v| m.p.bus.sensors.sigma[Sensor::VVeh as usize] = v),
    real_param("sigma_p_clutch", 1169, "Pa", Some(0.0), Some(1e5), "standard deviation of the Gaussian noise on the clutch pressure p_clutch_meas (pressure sensor of the TCU), one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.5 kPa, small beside the resolution (default and ideal preset: 0; the hcu preset sets the assumption)", |m| m.p.bus.sensors.sigma[Sensor::PClutch as usize], |m, v| m.p.bus.sensors.sigma[Sensor::PClutch as usize] = v),
    // ---- parameters: the TCU's clutch state ----
    bool_param("clutch_state_inferred", 1170, "clutch_state_meas is the TCU's inference from its measurements (true: open below p_clutch_kiss, locked after |w_eng_meas - w_in_meas| stayed below dn_clutch_lock for t_clutch_lock_debounce, slipping else) or the true state (false: the default and the ideal preset; true: the hcu preset); the true state stays the output clutch_state", |m| m.p.bus.tcu.inferred, |m, v| m.p.bus.tcu.inferred = v),
    real_param("dn_clutch_lock", 1171, "rpm", Some(0.0), Some(500.0), "measured slip below which the TCU counts the clutch C0 as locked; assumption: 10 r/min, a few times the speed signals' resolution and noise", |m| m.p.bus.tcu.dn_lock, |m, v| m.p.bus.tcu.dn_lock = v),
    real_param("t_clutch_lock_debounce", 1172, "s", Some(0.0), Some(1.0), "time the measured slip must stay below dn_clutch_lock before the TCU reports the clutch locked; assumption: 40 ms, four frames", |m| m.p.bus.tcu.t_debounce, |m, v| m.p.bus.tcu.t_debounce = v),
    real_param("p_clutch_kiss", 1173, "Pa", Some(0.0), Some(1e6), "kiss-point pressure: below it (measured) the TCU reports the clutch open; assumption: 5 kPa, about 2.5 N.m of capacity, ten times the pressure sensor's noise", |m| m.p.bus.tcu.p_kiss, |m, v| m.p.bus.tcu.p_kiss = v),
];

#[cfg(test)]
mod tests {
    use super::*;
    use dht_fmi::FmuModel;

    #[test]
    fn value_references_unique_and_grouped() {
        let vars = DhtPlant::variables();
        let mut vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
        vrs.sort();
        let n = vrs.len();
        vrs.dedup();
        assert_eq!(vrs.len(), n, "duplicate value reference");
        let mut names: Vec<&str> = vars.iter().map(|v| v.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "duplicate name");
        for v in vars {
            let ok = match v.causality {
                Causality::Input => (1..100).contains(&v.vr),
                Causality::Output => (100..200).contains(&v.vr),
                Causality::Local => (200..300).contains(&v.vr),
                Causality::Parameter => v.vr >= 1000,
            };
            assert!(ok, "{} has VR {} outside its group", v.name, v.vr);
        }
    }

    /// The generator knows every unit and accepts every
    /// causality/variability pair of the table.
    #[test]
    fn model_description_generates() {
        let xml = dht_fmi::xml::model_description::<DhtPlant>();
        assert!(xml.contains("modelName=\"DhtPlant\""));
        assert!(xml.contains("name=\"T_clutch\""));
        assert!(xml.contains("rpm"));
    }

    #[test]
    fn interface_names_present() {
        let names: Vec<&str> = DhtPlant::variables().iter().map(|v| v.name).collect();
        let causality = |n: &str| DhtPlant::variables().iter().find(|v| v.name == n).map(|v| v.causality);
        for n in interface::COMMAND_NAMES {
            assert_eq!(causality(n), Some(Causality::Input), "{n}");
        }
        for n in interface::BUS_SIGNAL_NAMES {
            assert_eq!(causality(n), Some(Causality::Output), "{n}");
        }
        for n in [
            "v_veh",
            "a_veh",
            "x_veh",
            "w_eng",
            "w_in",
            "w_out",
            "w_wheel",
            "w_isg",
            "w_tm",
            "T_clutch",
            "T_eng",
            "T_isg",
            "T_tm",
            "T_brake",
            "T_shaft",
            "p_clutch",
            "clutch_state",
            "sync_state",
            "engine_state",
            "n_stall",
            "E_eng",
            "E_isg",
            "E_tm",
            "E_stored",
            "E_road",
            "E_brake",
            "E_slip",
            "E_damp",
            "E_merge",
            "E_residual",
        ] {
            assert!(names.contains(&n), "missing {n}");
        }
    }

    /// Every parameter setter writes what the getter reads, and the
    /// validation names the parameter it refuses.
    #[test]
    fn parameters_round_trip_and_validate() {
        for v in DhtPlant::variables().iter().filter(|v| v.causality == Causality::Parameter) {
            let mut m = DhtPlant::default();
            if let Accessor::Real { get, set: Some(set) } = v.access {
                let x = get(&m);
                set(&mut m, x * 0.5 + 1e-4);
                assert_eq!(get(&m), x * 0.5 + 1e-4, "{}", v.name);
                if v.min == Some(0.0) && v.name != "v_start" {
                    set(&mut m, -1.0);
                    let e = m.initialize(0.0, &mut NoLog).expect_err(v.name);
                    assert!(e.contains(v.name), "{e} does not name {}", v.name);
                }
                if let (true, Some(lo)) = (v.min_exclusive, v.min) {
                    let mut m = DhtPlant::default();
                    set(&mut m, lo);
                    let e = m.initialize(0.0, &mut NoLog).expect_err(v.name);
                    assert!(e.contains(v.name) && e.contains("within ("), "{e}");
                }
            }
        }
        let mut m = DhtPlant::default();
        m.p.h_int = 2e-3;
        assert!(m.initialize(0.0, &mut NoLog).unwrap_err().contains("h_int"));
        m.p.h_int = 1e-12;
        assert!(m.initialize(0.0, &mut NoLog).unwrap_err().contains("h_int"));
    }
}
