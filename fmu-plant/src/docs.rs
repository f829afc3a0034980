//! HTML documentation fragment of DhtPlant.fmu.

pub const HTML: &str = r#"<h2>DhtPlant: P2+P3 two-speed DHT vehicle</h2>
<p>Plant of Zhang et al., Actuators 2026, 15(4), 217, Section 2, with the project's corrections: the ISG and TM inertias reflect with the ratio squared, the vehicle's translational inertia m*r^2 is part of the wheel segment, the clutch force is read as pressure times piston area.</p>
<h3>Equations</h3>
<ul>
<li>Segments: I1 = J_e + J_cl (w_eng); I2 = J_cr + J_isg*i1^2 + J_si_ti (w_in); I3 = J_to_so + J_tm*i2^2 (w_out); I4 = J_ra + J_w + m*r^2 (w_wheel, v = r*w_wheel).</li>
<li>I1*dw_eng/dt = T_eng - T_clutch</li>
<li>I2*dw_in/dt = i1*T_isg + T_clutch - T_sync</li>
<li>I3*dw_out/dt = i2*T_tm + i_g*T_sync - T_shaft/i0</li>
<li>I4*dw_wheel/dt = T_shaft - r*(0.5*rho_air*Cd*A_front*v*|v|) - T_roll - T_brake</li>
<li>dtheta0/dt = w_out/i0 - w_wheel; with backlash (total free angle `backlash` at the wheel side) T_shaft = 0 while free and k0*(theta0 - theta_contact) + c0*(w_out/i0 - w_wheel) in contact on a flank; a contact begins when the free angle reaches an edge while closing and ends when the deflection changes sign or the spring-damper would pull; the spring energy left at that moment is booked in E_damp. backlash = 0: the linear shaft.</li>
<li>Bus (CAN, HCU to ECU/MCUs/TCU): every input takes effect t_cmd_delay after it was set; every *_meas output is the plant's value t_meas_delay earlier; both in whole internal substeps. The physical outputs (v_veh, w_eng, T_clutch, T_eng, energies, ...) are never delayed: evaluate on them. fault_meas_dropout_t freezes the measured speeds from that time on.</li>
<li>Clutch C0: p follows p_clutch_cmd through a dead time t_clutch_dead, a fill phase and a first-order lag tau_clutch. Fill: the fill fraction rises by h/t_clutch_fill while the command is at or above p_clutch_open and falls at the same rate below it; until filled no pressure acts on the plates. Capacity T = mu*p*A_c*R_c*N_c with mu = mu_s stuck and mu(dw) = mu_d*(1 + k_mu_clutch*(1 - exp(-|dw|/w_mu_clutch))) slipping (not falling with slip: no shudder). Stick/slip state machine: locked (w_eng = w_in) while the constraint torque stays within the static capacity, else slipping against the relative speed; a slip whose relative speed reaches zero inside a substep locks with the speeds merged at constant angular momentum; open below p_clutch_open or with fault_clutch_stuck_open.</li>
<li>Synchronizer S0, phases (sync_phase): fork travel t_sync_travel; cone: a friction torque T_sync_cone at the input shaft against the speed difference (its slip work is E_sync) until |w_in - i_g*w_out| &lt; dn_sync or the difference changes sign, then the speeds are merged at constant angular momentum; dog engagement t_sync_dog with both sides turning together; then sync_state reports the gear. T_sync_cone = 0: no cone, the gear engages once |dn| &lt; dn_sync. Leaving gear: only while |T_sync| &lt;= T_sync_release, for t_sync_out; above it the dog stays in and sync_state keeps the gear (logged). Engaged, w_in = i_g*w_out and T_sync is the constraint torque. fault_sync_blocked: no gear engages.</li>
<li>Engine: friction T_fric = T_eng_fric0 + c_eng_fric*|w| + (T_eng_breakaway - T_eng_fric0)*exp(-|w|/w_eng_breakaway), opposing motion and holding at standstill; compression pulses -T_eng_comp*sin(2*phi) while not firing; fires at n_ign with ign_enable; combustion torque = lag(dead time(T_eng_req)) + T_eng_surge*exp(-(t - t_fire)/tau_eng_surge), limited to 0..T_eng_max, zero above n_eng_max or with ign_enable false; a running engine below n_stall_limit stalls (n_stall counts).</li>
<li>ISG / TM: the request passes the MCU's dead time (t_isg_dead, t_tm_dead), a torque-rate limit (dTdt_isg_max, dTdt_tm_max) and a first-order lag (tau_isg, tau_tm), inside min(T_max, P_max/|w|) and zero above n_max; fault_isg_derate scales the ISG's limit.</li>
<li>Engine torque report T_eng_meas: with T_eng_report_estimated the ECU's model-based estimate, (1 + T_eng_report_err) times the lagged combustion torque (no ignition surge), minus the friction model at the engine speed, drag only while not firing, no compression pulses; otherwise the true crankshaft torque T_eng. fault_engine_no_fire: the engine turns but never fires.</li>
<li>Rolling resistance m*g*f_roll*r and the brake form one Coulomb-type wheel friction of capacity T_brake_req + m*g*f_roll*r.</li>
</ul>
<h3>Numerics</h3>
<p>Fixed internal step h_int (default 1 ms; a communication step that is not a multiple ends with a shorter substep). Clutch and synchronizer modes are frozen inside a substep and switched between substeps. Implicit midpoint rule with the external torques frozen at the substep start: A-stable for the stiff half shaft and energy-exact, so the audit E_residual = E_eng + E_isg + E_tm - (E_stored - E_stored(start)) - (E_road + E_brake + E_slip + E_damp + E_merge + E_sync) is round-off. Coulomb elements (engine friction, wheel friction) are solved implicitly: the torque that would stop the body within the substep, clamped to the capacity, so no creep through zero speed.</p>
<h3>Assumptions</h3>
<ul>
<li>Mean-value engine after firing (no firing pulsation); compression pulses only while not firing; T_eng_req is the combustion torque, the engine's own friction is subtracted from it.</li>
<li>Ignition surge of T_eng_surge decaying with tau_eng_surge over the first firings (the paper's test shows a torque surge at ignition).</li>
<li>Motor power limits 55 kW (ISG) and 130 kW (TM); no battery limits; no efficiency losses (E_isg, E_tm are shaft work).</li>
<li>The synchronizer's blocker releases at |dn| &lt; dn_sync; the small remaining speed difference is merged impulsively (merge loss in E_merge); during the dog phase both sides are taken as turning together whatever the torque.</li>
<li>Presets (SSP parameter-value files shipped with the harness and in dist/presets): realistic = these defaults; ideal = no bus latency, no MCU dead time or rate limit, the true torque as T_eng_meas, no synchronizer travel/cone/dog and release under any torque, no clutch fill, mu_s = 1.15*mu_d and constant mu_d, no backlash.</li>
<li>No brake hydraulics; no road grade; no tyre slip; half shafts lumped at the wheel side.</li>
<li>a_veh is the mean wheel acceleration over the last communication step.</li>
<li>The dead-time lines hold 32 pending command changes; with communication steps much shorter than the dead time the newest changes are coalesced.</li>
<li>Non-finite inputs are replaced by their last value; inputs are clamped to their physical ranges (T_eng_req to 0..T_eng_max, p_clutch_cmd to 0..p_clutch_max, T_brake_req to &gt;= 0; invalid sync_cmd ignored).</li>
</ul>
"#;
