//! DHT hybrid control unit: driver model, torque split and the E-to-H mode
//! switch of a P2+P3 two-speed DHT, after Zhang et al., Actuators 2026,
//! 15(4), 217, in two strategies that share everything but the strategy:
//!
//! - [`CoordinatedController`] (`DhtCoordinatedController`): the paper's
//!   coordinated switch (adaptive fuzzy PI on the engine, ADRC on the ISG,
//!   TM torque feedforward; a loop-delay compensating ADRC observer,
//!   engine-assisted input-shaft synchronization and a stage-6 end on the
//!   engine's reported torque), `strategy/coordinated/` (its ADRC and fuzzy
//!   PI there too), with the profiles `paper` and `default` (`profiles.rs`);
//! - [`BaselineController`] (`DhtBaselineController`): the paper's
//!   "traditional" switch (clutch-only engine start, fixed-gain PI, S0 in
//!   gear, no ADRC, no TM fill), `strategy/baseline.rs`.
//!
//! # Modes (`mode` output)
//! 1 electric drive; 2 trigger / cranking (aborts to 11 if the engine has
//! not fired after `t_crank_max`); 3 engine speed regulation;
//! 4 clutch locking and input-shaft synchronization; 5 synchronizer
//! engaging (back to 4 if the slip across S0 exceeds three times `dn_s0`
//! before S0 is in); 6 torque redistribution; 7 hybrid drive; 8 hybrid to electric
//! (engine torque ramped out, fuel cut, clutch open); 9 upshift 1-2 in
//! hybrid; 10 downshift 2-1 in hybrid; 11 switch or shift aborted (crank
//! timeout, or not done within `t_switch_max`); 12 measurements lost. An
//! E-to-H event runs from the first sample with mode 2 to the first with
//! mode 7 (`mode.rs` has the transitions).
//!
//! # Shift points and thresholds (defaults)
//! E-to-H at v >= 24.6 km/h with demand >= 300 N.m and reference
//! acceleration >= 0.1 m/s^2 (the WLTC class 3b crossing at 606.85 s);
//! H-to-E below 22 km/h in gear 1 (engine 960 r/min); upshift 1-2 above
//! 50 km/h (2187 -> 1229 r/min), downshift 2-1 below 40 km/h
//! (983 -> 1749 r/min); at least 1 s in hybrid between shifts, 2 s in
//! electric between events.
//!
//! # Crank-pressure adaptation and crank timeout (both strategies)
//! The engine needs up to about 50 N.m (30 N.m breakaway friction plus the
//! compression torque at its resting angle) before it turns; the crank
//! pressure transmits `mu*p*A*R*N` with the true friction coefficient,
//! which the controller does not know (58.75 N.m at 10 % of p_max with the
//! nominal mu, 47 N.m at 80 % of it). So the crank pressure
//! (`clutch_pressure.rs`) starts at the strategy's level (coordinated
//! `p_crank_frac` = 10 %, the paper's value; baseline 12 %) and, if the
//! measured engine speed is still below `n_crank_turn` = 30 r/min
//! `t_crank_wait` = 0.15 s after the command reached that level, rises at
//! `p_crank_rise_rate` = 0.3 p_max/s up to `p_crank_max_frac` = 25 % while
//! the engine does not turn, and is held once it turns (until C0 locks).
//! With the nominal plant the engine turns within 0.14 s and the
//! adaptation does not act. If the engine has not fired `t_crank_max` =
//! 1.5 s after the trigger, mode 2 aborts to mode 11 (C0 opened and fuel
//! cut at once, S0 back in gear 1) and the vehicle returns to electric
//! drive; both events are logged, and the next attempt waits
//! `t_crank_retry` = 20 s (instead of 2 s) in electric drive.
//!
//! # Parameters
//! Every parameter has a min and a max in the variable table (`fmu.rs`,
//! physically sensible ranges: speed thresholds at most 25 m/s or 35 m/s,
//! so a value meant in km/h is refused); fmi2ExitInitializationMode refuses
//! a value outside them (`fmi_layer::check_parameter_bounds`) before the
//! strategy's own cross-checks. `mode` is the typed Integer
//! `ControllerMode` (1..12, every code described).
//!
//! # Sampling
//! A sampled-data system with its own sample clock
//! ([`fmi_layer::SampleClock`]): sample k of the control law is due at
//! start time + k*`Ts` (10 ms by default, 1 ms to 100 ms allowed), and any
//! communication step is accepted (`canHandleVariableCommunicationStepSize`
//! holds in fact): a doStep from t to t + h runs every sample due in
//! [t, t + h), in order, with the inputs set before the step held over it;
//! a step that crosses no sample instant runs none, a long one (100 Ts and
//! more) several; the outputs hold the last sample's values. A sample
//! instant within round-off of t + h (`1e-9 * max(1, |t|)`, at most Ts/100)
//! belongs to the next step, so a master that accumulates t += h, and its
//! last step of a few 1e-12 s to the stop time, meet the same samples as
//! the 10 ms run. Step sizes <= 0, NaN or infinite are refused by the FMI
//! layer (fmi2Error); a step ending beyond 2^53 samples is a model error.
//! The controller reads only what a hybrid control unit measures (never
//! the plant's clutch torque).
#![forbid(unsafe_code)]

pub mod blend;
pub mod clutch_pressure;
pub mod controller;
pub mod damping;
pub mod driveline;
pub mod driver;
pub mod engine_model;
pub mod fmu;
pub mod frames;
pub mod lash;
pub mod loop_delay;
pub mod mode;
pub mod split;
pub mod strategy;
pub mod sync_hold;
pub mod tm_feedforward;
pub mod torque_path;

pub use controller::{CommonParams, Controller, ControllerInputs, ControllerOutputs, Strategy};
pub use fmu::{BaselineController, CoordinatedController};
pub use mode::Mode;

macro_rules! doc_common {
    () => {
"<h2>Modes</h2><table><tr><th>mode</th><th>meaning</th></tr>\
<tr><td>1</td><td>electric drive: C0 open, S0 in gear 1, TM first, ISG for the rest</td></tr>\
<tr><td>2</td><td>E-to-H trigger / cranking (engine not fired within t_crank_max: abort to 8)</td></tr>\
<tr><td>3</td><td>engine fired, engine speed regulation toward the input shaft</td></tr>\
<tr><td>4</td><td>C0 locking; input shaft brought to ig*w_out</td></tr>\
<tr><td>5</td><td>S0 engaging</td></tr>\
<tr><td>6</td><td>torque redistribution to engine + ISG + TM</td></tr>\
<tr><td>7</td><td>hybrid drive</td></tr>\
<tr><td>8</td><td>hybrid to electric: engine torque ramped out, fuel cut, C0 open</td></tr>\
<tr><td>9</td><td>upshift 1-2 in hybrid (C0 locked, TM fills, ISG synchronizes)</td></tr>\
<tr><td>10</td><td>downshift 2-1 in hybrid</td></tr>\
<tr><td>11</td><td>switch or shift aborted (crank timeout t_crank_max, or not done within t_switch_max: a fault such \
    as a blocked synchronizer; a switch or shift whose S0 has engaged completes instead): fuel cut and C0 open at once \
        where the engine is off the wheels, after its torque is ramped out (as in mode 8) where it drives them; S0 \
            back to gear 1 or, after t_sync_max, electric drive on the TM alone; logged</td></tr>\
<tr><td>12</td><td>measurements lost (an ECU's frames missing: its alive counter not advancing for longer than \
    t_frame_lost; sporadic single lost frames keep their last values and never trip it; a plant without counters is \
        not watched): engine off, C0 open, the TM drives on the driver's feedforward alone until every watched counter \
            advances again; logged</td></tr></table>\
<h2>Thresholds</h2><p>E-to-H at v &gt;= v_e2h = 24.6 km/h with T_dem &gt;= 300 N.m and a_ref &gt;= 0.1 m/s2; H-to-E \
    below v_h2e = 22 km/h in gear 1 (engine 960 r/min); \
upshift above v_up = 50 km/h (2187 to 1229 r/min), downshift below v_down = 40 km/h (983 to 1749 r/min); abort of an \
    unfinished switch below 15 km/h.</p>\
<h2>Crank-pressure adaptation and crank timeout</h2><p>The crank pressure starts at the strategy's p_crank_frac; if \
    the measured engine speed is still below n_crank_turn = 30 r/min t_crank_wait = 0.15 s after the command reached \
        that level (nominal engine: 0.05-0.14 s; hydraulics 20 ms dead time + 30 ms lag), it rises at \
            p_crank_rise_rate = 0.3 p_max/s up to p_crank_max_frac = 25 % of p_max while the engine does not turn, and \
                is held once it turns (until C0 locks). It covers a clutch friction coefficient below nominal (10 % of \
                    p_max transmits 58.75 N.m nominal, 47 N.m at 80 % of mu, against up to 50 N.m breakaway plus \
                        compression torque). \
If the engine has not fired t_crank_max = 1.5 s after the trigger, mode 2 aborts to mode 11 (C0 open and fuel cut at \
    once) and back to electric drive, with a logged event, so a crank that cannot succeed does not burn the clutch; \
        the next attempt waits t_crank_retry = 20 s in electric drive (instead of t_min_electric).</p>\
<h2>Driver</h2><p>Critically damped second-order reference filter (tau_ref) of the target with a lead on its \
    low-passed slope, PI on the speed error plus road-load and inertia feedforward, giving the wheel-torque demand \
        T_dem, whose rate a pedal filter bounds at <math \
            alttext='j_dem*m_eq*r_wheel'><msub><mi>j</mi><mi>dem</mi></msub><mo>·</mo><msub><mi>m</mi><mi>eq</mi>\
                </msub><mo>·</mo><msub><mi>r</mi><mi>wheel</mi></msub></math> (j_dem = 5 m/s3). Soft stop: while \
                the target falls to rest the reference's deceleration stays within <math alttext='sqrt(2 j_stop \
                v)'><msqrt><mn>2</mn><msub><mi>j</mi><mi>stop</mi></msub><mi>v</mi></msqrt></math>, taken at the \
                step's end speed, and the braking demand within the same bound at the measured speed (less the \
                road load), so that the car comes to rest with no deceleration left; at rest the holding demand \
                T_hold takes over from the stop's braking demand at 1500 N.m/s. Brake blending: the TM's \
                regeneration fades out below 0.9 m/s of the measured vehicle speed (magnitude, low-passed 50 ms; \
                the friction brake takes what it gives up) in every mode, never on the signed output-shaft speed, \
                which swings on the half-shaft at rest.</p>\
<h2>Split</h2><p>Electric (paper stage 1, ISG and TM drive): the ISG carries isg_share_e = 20 % of a positive demand \
    through S0, the TM the rest, the ISG what the TM cannot; with S0 out of gear the TM alone. Hybrid: engine \
        eng_share of the demand (capped at T_eng_cap), TM fills from the engine torque it can count on when its \
            command acts (an engine response model, t_eng_model_dead + tau_eng_model, corrected by the ECU report: see \
                engine_model.rs), ISG assists. Braking: TM regeneration first, friction brake for the rest.</p>\
<h2>Shared by both strategies</h2><p>The ISG is held at the torque that passes nothing across S0, with a slip feedback \
    whose gain follows from the loop delay (t_sync_hold_loop, pm_sync_hold), while the sleeve travels and the dog \
        engages (stage 5 and shifts); the wheel-torque demand crosses a band of +-T_lash_zone around zero at no more \
            than dTdt_lash (dTdt_lash_inner down to T_lash_inner below zero on a falling crossing, where the flanks \
                separate and travel) and catches up with the driver's after the band at dTdt_lash_exit, reached along \
                    a ramp (t_lash_ramp) so as not to excite the shuffle (driveline backlash); the TM fill counts on \
                        the engine torque within the clutch's capacity at the measured pressure (a releasing \
                            clutch hands the engine's drag over gradually); an online estimate of the loop delay \
                            from the TM's torque report (t_loop_nominal, t_loop_forget) extends the delay \
                            compensation when the bus is slower than calibrated; active driveline damping on the \
                            TM (k_ad, off by default); the fuel cut of mode 8 is latched once the engine model \
                            says the engine torque has decayed, and the clutch is then released along a capacity \
                            ramp from release_margin times the engine's reported drag at T_release_rate.</p>\
<h2>Sampling</h2><p>A sampled-data system: sample k of the control law is due at start time + k*Ts (Ts 1 ms to 100 ms, \
    default 10 ms), and any communication step is accepted. A doStep from t to t+h runs every sample due in [t, t+h), \
        in order, with the inputs set before the step held over it: none for a step that crosses no sample instant, \
            several for a long one; between samples the outputs hold the last sample's values. A sample instant within \
                round-off of t+h (1e-9*max(1,|t|), at most Ts/100) belongs to the next step, so a master accumulating \
                    t += h, and a last step of a few 1e-12 s to the stop time, meet the same samples as the 10 ms run. \
                        The controller never reads the plant's clutch torque.</p>"
    };
}

/// Documentation fragment of the coordinated controller.
pub const DOC_COORDINATED_HTML: &str = concat!(
    "<h1>DhtCoordinatedController</h1><p>Coordinated E-to-H switch after Zhang et al., Actuators 2026, 15(4), 217, \
        Sections 3.1-3.4: ",
    "stage 2 unloads the ISG, puts S0 in neutral, lets the TM carry the demand (feedforward) and cranks the engine \
        with C0 at 10 % of p_max while the ISG (ADRC, TD r = adrc_r_crank = 30000 rad/s3) lowers the input shaft fast \
            to n_in_crank = 800 r/min and holds it; ",
    "stage 3 regulates the engine speed with an adaptive fuzzy PI (7 sets, Mamdani, centroid); stage 4 locks C0 and \
        the ADRC (TD with fhan, h0 = 3 Ts, r = 5000 rad/s3; third-order ESO with fal, gains from a 40 rad/s observer \
            bandwidth; NLSEF; output = ISG torque rate, <math alttext='b0 = \
                i1/I2'><msub><mi>b</mi><mn>0</mn></msub><mo>=</mo><mfrac><mrow><msub><mi>i</mi><mn>1</mn></msub>\
                    </mrow><mrow><msub><mi>I</mi><mn>2</mn></msub></mrow></mfrac></math>) brings w_in - ig*w_out \
                    to zero, ",
    "while the fuzzy PI drives the engine toward ig*w_out once C0 is locked (eng_sync_assist = true), so engine and \
        ISG accelerate the input shaft together; ",
    "stage 5 engages S0 with the ISG held at the torque that passes nothing across it; stage 6 raises the engine \
        request at T_eng_redist_rate = 800 N.m/s while the TM fills the demand minus the engine torque of the engine \
            model and the ISG command, and ends when the requests are at their targets and the engine report is within \
                T_eng_done_tol = 10 % of its target share minus T_eng_loss_est = 15 N.m (engine friction: the report \
                    is crankshaft torque). ",
    "The ADRC runs at the 10 ms sample; its output is the ISG torque rate, integrated into the torque command. ",
    "Its observer compensates the loop delay (adrc_t_delay = 30 ms, plus the online estimate's offset from the nominal \
        loop, either sign): the ESO is fed the control of that long ago and the feedback acts on the state predicted \
            through the controls still in flight. ",
    "Stage 2 hands the ISG's share over to the TM and commands S0 to neutral once the ISG's own torque report is below \
        T_isg_neutral_tol (after t_unload_max at the latest). ",
    "Profiles (SSP parameter files beside the FMU): DhtCoordinatedController-paper.ssv (the paper's settings: \
        classical ADRC, h0 = 6 Ts, no engine assist, input shaft at 1034 r/min while cranking) and \
            DhtCoordinatedController-default.ssv (these defaults).</p>",
    doc_common!()
);

/// Documentation fragment of the baseline controller.
pub const DOC_BASELINE_HTML: &str = concat!(
    "<h1>DhtBaselineController</h1><p>Traditional E-to-H switch (paper Section 3.4): S0 stays in gear, the clutch \
        alone drags the engine up to the input-shaft speed (pressure ramp to p_crank_frac), ",
    "a fixed-gain PI regulates the engine speed after firing, C0 locks at 20 r/min; no ADRC, no TM torque fill; torque \
        redistribution afterwards.</p>",
    doc_common!()
);
