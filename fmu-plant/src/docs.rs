//! HTML documentation fragment of DhtPlant.fmu.

pub const HTML: &str = r#"<h2>DhtPlant: P2+P3 two-speed DHT vehicle</h2>
<p>Plant of Zhang et al., Actuators 2026, 15(4), 217, Section 2, with the corrections of the project's DESIGN.md: the ISG and TM inertias reflect with the ratio squared, the vehicle's translational inertia m*r^2 is part of the wheel segment, the clutch force is read as pressure times piston area.</p>
<h3>Equations</h3>
<ul>
<li>Segments: I1 = J_e + J_cl (w_eng); I2 = J_cr + J_isg*i1^2 + J_si_ti (w_in); I3 = J_to_so + J_tm*i2^2 (w_out); I4 = J_ra + J_w + m*r^2 (w_wheel, v = r*w_wheel).</li>
<li>I1*dw_eng/dt = T_eng - T_clutch</li>
<li>I2*dw_in/dt = i1*T_isg + T_clutch - T_sync</li>
<li>I3*dw_out/dt = i2*T_tm + i_g*T_sync - T_shaft/i0</li>
<li>I4*dw_wheel/dt = T_shaft - r*(0.5*rho_air*Cd*A_front*v*|v|) - T_roll - T_brake</li>
<li>dtheta0/dt = w_out/i0 - w_wheel; T_shaft = k0*theta0 + c0*(w_out/i0 - w_wheel)</li>
<li>Clutch C0: p follows p_clutch_cmd through a dead time t_clutch_dead and a first-order lag tau_clutch; capacity T = mu*p*A_c*R_c*N_c. Stick/slip state machine: locked (w_eng = w_in) while the constraint torque stays within mu_s*p*A_c*R_c*N_c, else slipping with mu_d against the relative speed; a slip whose relative speed reaches zero inside a substep locks with the speeds merged at constant angular momentum; open below p_clutch_open.</li>
<li>Synchronizer S0: neutral transmits nothing (T_sync = 0); gear g engages when |w_in - i_g*w_out| &lt; dn_sync, the speeds merged at constant angular momentum; to neutral immediately. Engaged, w_in = i_g*w_out and T_sync is the constraint torque.</li>
<li>Engine: friction T_fric = T_eng_fric0 + c_eng_fric*|w| + (T_eng_breakaway - T_eng_fric0)*exp(-|w|/w_eng_breakaway), opposing motion and holding at standstill; compression pulses -T_eng_comp*sin(2*phi) while not firing; fires at n_ign with ign_enable; combustion torque = lag(dead time(T_eng_req)) + T_eng_surge*exp(-(t - t_fire)/tau_eng_surge), limited to 0..T_eng_max, zero above n_eng_max or with ign_enable false; a running engine below n_stall_limit stalls (n_stall counts).</li>
<li>ISG / TM: torque follows the request with a first-order lag, limited by min(T_max, P_max/|w|) and zero above n_max.</li>
<li>Rolling resistance m*g*f_roll*r and the brake form one Coulomb-type wheel friction of capacity T_brake_req + m*g*f_roll*r.</li>
</ul>
<h3>Numerics</h3>
<p>Fixed internal step h_int (default 1 ms; a communication step that is not a multiple ends with a shorter substep). Clutch and synchronizer modes are frozen inside a substep and switched between substeps. Implicit midpoint rule with the external torques frozen at the substep start: A-stable for the stiff half shaft and energy-exact, so the audit E_residual = E_eng + E_isg + E_tm - (E_stored - E_stored(start)) - (E_road + E_brake + E_slip + E_damp + E_merge) is round-off. Coulomb elements (engine friction, wheel friction) are solved implicitly: the torque that would stop the body within the substep, clamped to the capacity, so no creep through zero speed.</p>
<h3>Assumptions</h3>
<ul>
<li>Mean-value engine after firing (no firing pulsation); compression pulses only while not firing; T_eng_req is the combustion torque, the engine's own friction is subtracted from it.</li>
<li>Ignition surge of T_eng_surge decaying with tau_eng_surge over the first firings (the paper's test shows a torque surge at ignition).</li>
<li>Motor power limits 55 kW (ISG) and 130 kW (TM); no battery limits; no efficiency losses (E_isg, E_tm are shaft work).</li>
<li>Synchronizer engagement is impulsive (no cone friction phase); its merge loss is booked in E_merge.</li>
<li>No brake hydraulics; no road grade; no tyre slip; half shafts lumped at the wheel side.</li>
<li>a_veh is the mean wheel acceleration over the last communication step.</li>
<li>The dead-time lines hold 32 pending command changes; with communication steps much shorter than the dead time the newest changes are coalesced.</li>
<li>Non-finite inputs are replaced by their last value; inputs are clamped to their physical ranges (T_eng_req to 0..T_eng_max, p_clutch_cmd to 0..p_clutch_max, T_brake_req to &gt;= 0; invalid sync_cmd ignored).</li>
</ul>
"#;
