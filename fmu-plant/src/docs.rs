//! HTML documentation fragment of DhtPlant.fmu.

pub const HTML: &str = r#"<h2>DhtPlant: P2+P3 two-speed DHT vehicle</h2>
<p>Plant of Zhang et al., Actuators 2026, 15(4), 217, Section 2, with the project's corrections: the ISG and TM
inertias reflect with the ratio squared, the vehicle's translational inertia m*r^2 is part of the wheel segment,
the clutch force is read as pressure times piston area.</p>
<h3>Equations</h3>
<ul>
<li>Segments, turning at w_eng, w_in, w_out and w_wheel (v = r*w_wheel):<math display="block"
alttext="I1 = J_e + J_cl"><msub><mi>I</mi><mn>1</mn></msub><mo>=</mo><msub><mi>J</mi><mi>e</mi></msub><mo>+</mo>
<msub><mi>J</mi><mi>cl</mi></msub></math><math display="block" alttext="I2 = J_cr + J_isg*i1^2 + J_si_ti"><msub>
<mi>I</mi><mn>2</mn></msub><mo>=</mo><msub><mi>J</mi><mi>cr</mi></msub><mo>+</mo><msub><mi>J</mi><mi>isg</mi>
</msub><mo>·</mo><msup><msub><mi>i</mi><mn>1</mn></msub><mn>2</mn></msup><mo>+</mo><msub><mi>J</mi>
<mi>si_ti</mi></msub></math><math display="block" alttext="I3 = J_to_so + J_tm*i2^2"><msub><mi>I</mi><mn>3</mn>
</msub><mo>=</mo><msub><mi>J</mi><mi>to_so</mi></msub><mo>+</mo><msub><mi>J</mi><mi>tm</mi></msub><mo>·</mo>
<msup><msub><mi>i</mi><mn>2</mn></msub><mn>2</mn></msup></math><math display="block"
alttext="I4 = J_ra + J_w + m*r^2"><msub><mi>I</mi><mn>4</mn></msub><mo>=</mo><msub><mi>J</mi><mi>ra</mi></msub>
<mo>+</mo><msub><mi>J</mi><mi>w</mi></msub><mo>+</mo><mi>m</mi><mo>·</mo><msup><mi>r</mi><mn>2</mn></msup>
</math></li>
<li><math display="block" alttext="I1*dw_eng/dt = T_eng - T_clutch"><msub><mi>I</mi><mn>1</mn></msub><mfrac>
<mrow><mi>d</mi><msub><mi>w</mi><mi>eng</mi></msub></mrow><mrow><mi>d</mi><mi>t</mi></mrow></mfrac><mo>=</mo>
<msub><mi>T</mi><mi>eng</mi></msub><mo>−</mo><msub><mi>T</mi><mi>clutch</mi></msub></math></li>
<li><math display="block" alttext="I2*dw_in/dt = i1*T_isg + T_clutch - T_sync"><msub><mi>I</mi><mn>2</mn></msub>
<mfrac><mrow><mi>d</mi><msub><mi>w</mi><mi>in</mi></msub></mrow><mrow><mi>d</mi><mi>t</mi></mrow></mfrac>
<mo>=</mo><msub><mi>i</mi><mn>1</mn></msub><mo>·</mo><msub><mi>T</mi><mi>isg</mi></msub><mo>+</mo><msub>
<mi>T</mi><mi>clutch</mi></msub><mo>−</mo><msub><mi>T</mi><mi>sync</mi></msub></math></li>
<li><math display="block" alttext="I3*dw_out/dt = i2*T_tm + i_g*T_sync - T_shaft/i0"><msub><mi>I</mi><mn>3</mn>
</msub><mfrac><mrow><mi>d</mi><msub><mi>w</mi><mi>out</mi></msub></mrow><mrow><mi>d</mi><mi>t</mi></mrow>
</mfrac><mo>=</mo><msub><mi>i</mi><mn>2</mn></msub><mo>·</mo><msub><mi>T</mi><mi>tm</mi></msub><mo>+</mo><msub>
<mi>i</mi><mi>g</mi></msub><mo>·</mo><msub><mi>T</mi><mi>sync</mi></msub><mo>−</mo><mfrac><mrow><msub><mi>T</mi>
<mi>shaft</mi></msub></mrow><mrow><msub><mi>i</mi><mn>0</mn></msub></mrow></mfrac></math></li>
<li><math display="block"
alttext="I4*dw_wheel/dt = T_shaft - r*(0.5*rho_air*Cd*A_front*v*|v|) - T_roll - T_brake"><msub><mi>I</mi>
<mn>4</mn></msub><mfrac><mrow><mi>d</mi><msub><mi>w</mi><mi>wheel</mi></msub></mrow><mrow><mi>d</mi><mi>t</mi>
</mrow></mfrac><mo>=</mo><msub><mi>T</mi><mi>shaft</mi></msub><mo>−</mo><mi>r</mi><mo>·</mo><mo>(</mo><mfrac>
<mrow><mn>1</mn></mrow><mrow><mn>2</mn></mrow></mfrac><msub><mi>ρ</mi><mi>air</mi></msub><msub><mi>C</mi>
<mi>d</mi></msub><msub><mi>A</mi><mi>front</mi></msub><mi>v</mi><mo>|</mo><mi>v</mi><mo>|</mo><mo>)</mo>
<mo>−</mo><msub><mi>T</mi><mi>roll</mi></msub><mo>−</mo><msub><mi>T</mi><mi>brake</mi></msub></math></li>
<li>Half shafts: <math display="block" alttext="dtheta0/dt = w_out/i0 - w_wheel"><mfrac><mrow><mi>d</mi><msub>
<mi>θ</mi><mn>0</mn></msub></mrow><mrow><mi>d</mi><mi>t</mi></mrow></mfrac><mo>=</mo><mfrac><mrow><msub>
<mi>w</mi><mi>out</mi></msub></mrow><mrow><msub><mi>i</mi><mn>0</mn></msub></mrow></mfrac><mo>−</mo><msub>
<mi>w</mi><mi>wheel</mi></msub></math>with backlash (total free angle `backlash` at the wheel side) T_shaft = 0
while free and <math alttext="k0*(theta0 - theta_contact) + c0*(w_out/i0 - w_wheel)"><msub><mi>k</mi><mn>0</mn>
</msub><mo>·</mo><mo>(</mo><msub><mi>θ</mi><mn>0</mn></msub><mo>−</mo><msub><mi>θ</mi><mi>contact</mi></msub>
<mo>)</mo><mo>+</mo><msub><mi>c</mi><mn>0</mn></msub><mo>·</mo><mo>(</mo><mfrac><mrow><msub><mi>w</mi>
<mi>out</mi></msub></mrow><mrow><msub><mi>i</mi><mn>0</mn></msub></mrow></mfrac><mo>−</mo><msub><mi>w</mi>
<mi>wheel</mi></msub><mo>)</mo></math> in contact on a flank; a contact begins when the free angle reaches an
edge while closing and ends when the deflection changes sign or the spring-damper would pull; the spring energy
left at that moment is booked in E_damp. backlash = 0: the linear shaft.</li>
<li>Bus (CAN, HCU to ECU/MCUs/TCU): every input takes effect t_cmd_delay after it was set; every *_meas output
is the plant's value t_meas_delay earlier; both in whole internal substeps. The physical outputs (v_veh, w_eng,
T_clutch, T_eng, energies, ...) are never delayed: evaluate on them.</li>
<li>Frames: the *_meas outputs reach the HCU in one frame per sending ECU every t_can_frame, at the start time
plus whole cycles (at the first substep end past each instant less half a substep): engine ECU (w_eng_meas,
T_eng_meas, engine_state_meas; counter alive_ecu), MCU of the ISG (T_isg_meas; alive_mcu_isg), MCU of the TM
(T_tm_meas; alive_mcu_tm), TCU (w_in_meas, w_out_meas, p_clutch_meas, clutch_state_meas, sync_state_meas;
alive_tcu), brake/ESC (v_veh_meas, a_veh_meas = r times the difference quotient of the measured wheel speed over
the frame cycle; alive_esc). Frame k carries the alive counter k mod 16. A frame is lost with probability
frame_loss_p, drawn per frame and ECU from a SplitMix64 generator seeded by noise_seed (five draws per cycle
whatever the probability), and every frame from fault_meas_dropout_t on; the HCU keeps the signals and counter
of the last frame received, so a loss shows as a counter that does not advance. t_can_frame = 0: a frame at
every communication point (a_veh_meas over the communication step).</li>
<li>Sensors: when an ECU sends its frame it samples its sensors: w_eng_meas, w_in_meas, w_out_meas, v_veh_meas
and p_clutch_meas are <math alttext="res*round((x + sigma*z)/res)"><mi>res</mi><mo>·</mo><mi>round</mi>
<mo>(</mo><mfrac><mrow><mi>x</mi><mo>+</mo><mi>σ</mi><mo>·</mo><mi>z</mi></mrow><mrow><mi>res</mi></mrow>
</mfrac><mo>)</mo></math> with z a standard normal draw per frame (Box-Muller on a SplitMix64 stream of
noise_seed) and the resolution res_* and noise sigma_* of the signal (r/min, km/h, Pa; 0: off). a_veh_meas is
computed from the raw wheel speed.</li>
<li>The TCU's clutch state (clutch_state_inferred): clutch_state_meas is open while the measured pressure is
below p_clutch_kiss, locked once |w_eng_meas - w_in_meas| (the measured values) has stayed below dn_clutch_lock
for t_clutch_lock_debounce (time counted at the TCU's frames), slipping otherwise; off: the true state. The
output clutch_state is always the true state.</li>
<li>Clutch C0: p follows p_clutch_cmd through a dead time t_clutch_dead, a fill phase and a first-order lag
tau_clutch. Fill: the fill fraction rises by h/t_clutch_fill while the command is at or above p_clutch_open and
falls at the same rate below it; until filled no pressure acts on the plates. Capacity <math display="block"
alttext="T = mu*p*A_c*R_c*N_c"><mi>T</mi><mo>=</mo><mi>μ</mi><mo>·</mo><mi>p</mi><mo>·</mo><msub><mi>A</mi>
<mi>c</mi></msub><mo>·</mo><msub><mi>R</mi><mi>c</mi></msub><mo>·</mo><msub><mi>N</mi><mi>c</mi></msub>
</math>with mu = mu_s stuck and <math display="block"
alttext="mu(dw) = mu_d*(1 + k_mu_clutch*(1 - exp(-|dw|/w_mu_clutch)))"><mi>μ</mi><mo>(</mo><mi>Δ</mi><mi>w</mi>
<mo>)</mo><mo>=</mo><msub><mi>μ</mi><mi>d</mi></msub><mo>·</mo><mo>(</mo><mn>1</mn><mo>+</mo><msub><mi>k</mi>
<mi>mu_clutch</mi></msub><mo>·</mo><mo>(</mo><mn>1</mn><mo>−</mo><mi>exp</mi><mo>(</mo><mo>−</mo><mfrac><mrow>
<mo>|</mo><mi>Δ</mi><mi>w</mi><mo>|</mo></mrow><mrow><msub><mi>w</mi><mi>mu_clutch</mi></msub></mrow></mfrac>
<mo>)</mo><mo>)</mo><mo>)</mo></math>slipping (not falling with slip: no shudder). Stick/slip state machine:
locked (w_eng = w_in) while the constraint torque stays within the static capacity, else slipping against the
relative speed; a slip whose relative speed reaches zero inside a substep, or is already below 1e-3 rad/s at its
start while the lock holds, locks with the speeds merged at constant angular momentum (the merge loss in
E_merge); open below p_clutch_open or with fault_clutch_stuck_open.</li>
<li>Synchronizer S0, phases (sync_phase): fork travel t_sync_travel; cone: a friction torque T_sync_cone at the
input shaft against the speed difference (its slip work is E_sync) until |w_in - i_g*w_out| &lt; dn_sync or the
difference changes sign, then the speeds are merged at constant angular momentum; dog engagement t_sync_dog with
both sides turning together; then sync_state reports the gear. T_sync_cone = 0: no cone, the gear engages once
|dn| &lt; dn_sync. Leaving gear: only while |T_sync| &lt;= T_sync_release, for t_sync_out; above it the dog
stays in and sync_state keeps the gear (logged). Engaged, w_in = i_g*w_out and T_sync is the constraint torque.
fault_sync_blocked: no gear engages.</li>
<li>Engine: friction <math display="block"
alttext="T_fric = T_eng_fric0 + c_eng_fric*|w| + (T_eng_breakaway -
T_eng_fric0)*exp(-|w|/w_eng_breakaway)"><msub><mi>T</mi><mi>fric</mi></msub><mo>=</mo><msub><mi>T</mi>
<mi>eng_fric0</mi></msub><mo>+</mo><msub><mi>c</mi><mi>eng_fric</mi></msub><mo>·</mo><mo>|</mo><mi>w</mi>
<mo>|</mo><mo>+</mo><mo>(</mo><msub><mi>T</mi><mi>eng_breakaway</mi></msub><mo>−</mo><msub><mi>T</mi>
<mi>eng_fric0</mi></msub><mo>)</mo><mo>·</mo><mi>exp</mi><mo>(</mo><mo>−</mo><mfrac><mrow><mo>|</mo><mi>w</mi>
<mo>|</mo></mrow><mrow><msub><mi>w</mi><mi>eng_breakaway</mi></msub></mrow></mfrac><mo>)</mo></math>opposing
motion and holding at standstill; compression pulses -T_eng_comp*sin(2*phi) while not firing; fires at n_ign
with ign_enable; combustion torque = lag(dead time(T_eng_req)) + T_eng_surge*exp(-(t - t_fire)/tau_eng_surge),
limited to 0..T_eng_max, zero above n_eng_max or with ign_enable false; a running engine below n_stall_limit
stalls (n_stall counts).</li>
<li>ISG / TM: the request passes the MCU's dead time (t_isg_dead, t_tm_dead), a torque-rate limit (dTdt_isg_max,
dTdt_tm_max) and a first-order lag (tau_isg, tau_tm), inside min(T_max, P_max/|w|) and zero above n_max;
fault_isg_derate scales the ISG's limit. The MCUs report their estimate, not the delivered torque: <math
alttext="T_isg_meas = T_isg*(1 + T_isg_report_err) + T_isg_report_offset"><msub><mi>T</mi><mi>isg_meas</mi>
</msub><mo>=</mo><msub><mi>T</mi><mi>isg</mi></msub><mo>·</mo><mo>(</mo><mn>1</mn><mo>+</mo><msub><mi>T</mi>
<mi>isg_report_err</mi></msub><mo>)</mo><mo>+</mo><msub><mi>T</mi><mi>isg_report_offset</mi></msub></math>,
T_tm_meas likewise (delayed like every measurement).</li>
<li>Engine torque report T_eng_meas: with T_eng_report_estimated the ECU's model-based estimate, (1 +
T_eng_report_err) times the lagged combustion torque (no ignition surge), minus the friction model at the engine
speed, drag only while not firing, no compression pulses; otherwise the true crankshaft torque T_eng.
fault_engine_no_fire: the engine turns but never fires.</li>
<li>Friction brake: the applied torque follows T_brake_req (after t_cmd_delay) through a dead time t_brake_dead,
a first-order lag tau_brake and a rate limit dTdt_brake_max on the applied torque (0: none); all three 0 (ideal
preset): the request acts at once. Rolling resistance m*g*f_roll*cos(atan(grade))*r and the applied brake torque
form one Coulomb-type wheel friction of capacity T_brake + m*g*f_roll*cos(atan(grade))*r (gravity along the
road, m*g*sin(atan(grade))*r, is a smooth load), solved implicitly: at standstill it holds the wheels by static
friction as long as it exceeds the torque the half shafts drive them with (no creep, no roll-back).</li>
</ul>
<h3>Numerics</h3>
<p>Fixed internal step h_int (default 1 ms; a communication step that is not a multiple ends with a shorter
substep). Clutch and synchronizer modes are frozen inside a substep and switched between substeps. Implicit
midpoint rule with the external torques frozen at the substep start: A-stable for the stiff half shaft and
energy-exact, so the audit E_residual = E_eng + E_isg + E_tm - (E_stored - E_stored(start)) - (E_road + E_brake
+ E_slip + E_damp + E_merge + E_sync) is round-off. Coulomb elements (engine friction, wheel friction) are
solved implicitly: the torque that would stop the body within the substep, clamped to the capacity, so no creep
through zero speed.</p>
<h3>Assumptions</h3>
<ul>
<li>Mean-value engine after firing (no firing pulsation); compression pulses only while not firing; T_eng_req is
the combustion torque, the engine's own friction is subtracted from it.</li>
<li>Ignition surge of T_eng_surge decaying with tau_eng_surge over the first firings (the paper's test shows a
torque surge at ignition).</li>
<li>Motor power limits 55 kW (ISG) and 130 kW (TM); no battery limits; no efficiency losses (E_isg, E_tm are
shaft work).</li>
<li>The synchronizer's blocker releases at |dn| &lt; dn_sync; the small remaining speed difference is merged
impulsively (merge loss in E_merge); during the dog phase both sides are taken as turning together whatever the
torque.</li>
<li>Presets (SSP parameter-value files shipped with the harness and in dist/presets): realistic = these
defaults; hcu = realistic with the MCUs' torque estimates (report errors), the sensors' resolution and noise and
the clutch state the TCU infers (not the default yet: docs/design.md 3a); ideal = no bus latency, no MCU dead
time or rate limit, the true torque as T_eng_meas, no synchronizer travel/cone/dog and release under any torque,
no clutch fill, mu_s = 1.15*mu_d and constant mu_d, no backlash, brake torque at once (no dead time, lag or rate
limit), a frame at every communication point, exact MCU torque reports, no sensor noise or resolution, the true
clutch state as clutch_state_meas.</li>
<li>Brake hydraulics as dead time, lag and rate limit of the total torque (no per-wheel pressures, no
brake-force distribution, no ABS); static and sliding brake friction equal; no road grade; no tyre slip; half
shafts lumped at the wheel side.</li>
<li>a_veh is the mean wheel acceleration over the last communication step; a_veh_meas the ESC's over its frame
cycle.</li>
<li>The dead-time lines hold 32 pending command changes; with communication steps much shorter than the dead
time the newest changes are coalesced.</li>
<li>Non-finite inputs are replaced by their last value; inputs are clamped to their physical ranges (T_eng_req
to 0..T_eng_max, p_clutch_cmd to 0..p_clutch_max, T_brake_req to &gt;= 0; invalid sync_cmd ignored).</li>
</ul>
"#;
