//! CAN bus between the hybrid control unit (HCU) and the ECU, the MCUs and
//! the TCU (DESIGN section 3a: 10 ms cycle).
//!
//! Two delay lines, both counted in whole internal substeps:
//! - commands: each plant input takes effect `t_cmd_delay` after the
//!   controller set it (the frame goes out on the next bus cycle and the
//!   receiving ECU applies it on its own cycle);
//! - measurements: every signal the controller reads (`*_meas` outputs:
//!   speeds, acceleration, pressure, torque reports, states) is
//!   `t_meas_delay` old.
//!
//! The physical outputs (`v_veh`, `w_eng`, `T_clutch`, energies, ...) are
//! never delayed: evaluation uses them.
//!
//! Frames: the measurements reach the HCU in one CAN frame per sending ECU
//! ([`Ecu`]) and bus cycle `t_can_frame` (10 ms), sent at the start time
//! plus whole cycles (at the first substep end past each instant less half
//! a substep):
//! - engine ECU: `w_eng_meas`, `T_eng_meas`, `engine_state_meas`;
//! - the ISG's MCU: `T_isg_meas`; the TM's MCU: `T_tm_meas`;
//! - TCU: `w_in_meas`, `w_out_meas`, `p_clutch_meas`, `clutch_state_meas`,
//!   `sync_state_meas`;
//! - brake/ESC: `v_veh_meas`, `a_veh_meas` (the wheel speed's difference
//!   quotient over its own cycle).
//!
//! Each frame carries a rolling alive counter: frame k of an ECU carries
//! k mod 16 (0..15, a 4-bit counter as in AUTOSAR E2E profile 2), the
//! sender counting every frame it sends. A frame is lost with probability
//! `frame_loss_p`, drawn per frame and ECU from a seeded [`SplitMix64`]
//! (`noise_seed`; five draws per cycle whatever the probability, so a
//! larger probability loses the same frames and more), and every frame
//! from `fault_meas_dropout_t` on. The HCU keeps the signals and the
//! counter of the last frame it received (`alive_*` outputs): a lost frame
//! shows as a counter that does not advance, the next one received as a
//! jump of more than one. `t_can_frame` = 0 (ideal preset): one frame at
//! every communication point, the measurement the latency line delivers
//! then.
//!
//! Sensors ([`SensorParams`]): each ECU samples its sensors when it sends
//! its frame; the engine, input- and output-shaft speeds, the vehicle
//! speed and the clutch pressure get seeded Gaussian noise (one draw per
//! frame and signal, Box-Muller on a SplitMix64 stream of their own) and
//! the resolution of their signal, x_meas = res * round((x + sigma z) /
//! res). A resolution or a sigma of 0 is off. The ESC's acceleration is
//! its estimate from the raw wheel speed (no noise, no resolution).
//!
//! The TCU's clutch state ([`TcuParams`], `clutch_state_inferred`): the
//! TCU does not know the true stick/slip state, it infers it from what it
//! measures: open while the measured pressure is below the kiss point
//! `p_clutch_kiss`, locked once the measured slip |w_eng_meas -
//! w_in_meas| has stayed below `dn_clutch_lock` for `t_clutch_lock_debounce`
//! (the time counted at its frames), slipping otherwise. The true state
//! stays the evaluation output `clutch_state`.

use crate::presets::{HCU, IDEAL};
pub use fmi_layer::interface::BusSignals;
use fmi_layer::interface::ClutchState;
use serde::{Deserialize, Serialize};

/// Bus parameters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BusParams {
    /// Command latency HCU -> ECU/MCU/TCU [s].
    pub t_cmd_delay: f64,
    /// Age of the measurements the HCU reads [s].
    pub t_meas_delay: f64,
    /// From this time on every frame to the HCU is lost: the measurements
    /// and their alive counters freeze at their last values [s]; negative:
    /// never.
    pub fault_meas_dropout_t: f64,
    /// Cycle of the measurement frames [s]; 0: a frame at every
    /// communication point.
    pub t_frame: f64,
    /// Probability that a frame is lost [-], per frame and ECU.
    pub frame_loss_p: f64,
    /// Seed of the plant's random draws (frame losses, sensor noise).
    pub noise_seed: i32,
    /// Sensor resolution and noise.
    pub sensors: SensorParams,
    /// The TCU's clutch state.
    pub tcu: TcuParams,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the CAN bus, the measurement frames, the sensors and the TCU's clutch state: name,
    /// value reference, unit, bounds, default, preset values and the source of the default.
    pub BusTable: BusParams {
        t_cmd_delay = 0.01, real("t_cmd_delay", 1110, "s", 0.0, 0.2).preset(IDEAL, 0.0),
            "latency of every command from the HCU to the ECU/MCUs/TCU over CAN, in whole internal substeps; \
            assumption: one 10 ms bus cycle";
        t_meas_delay = 0.01, real("t_meas_delay", 1111, "s", 0.0, 0.2).preset(IDEAL, 0.0),
            "age of every *_meas output the HCU reads over CAN, in whole internal substeps; assumption: one 10 ms bus \
            cycle";
        fault_meas_dropout_t = -1.0, real("fault_meas_dropout_t", 1112, "s", -1.0, 1e6).in_presets(),
            "fault: from this time on every frame to the HCU is lost: all *_meas outputs and the alive_* counters \
            freeze at their last values (logged); negative: off (default -1)";
        t_frame = 0.01, real("t_can_frame", 1140, "s", 0.0, 0.1).preset(IDEAL, 0.0),
            "cycle of the measurement frames each ECU sends to the HCU, one frame per ECU and cycle at the start time \
            plus whole cycles (0: a frame at every communication point; else at least h_int); assumption: 10 ms, the \
            cycle of powertrain CAN frames of speeds and torques (SAE J1939-71 sends the engine speed frame EEC1 every \
            10-20 ms) (ideal preset: 0)";
        frame_loss_p = 0.0, real("frame_loss_p", 1141, "1", 0.0, 1.0).in_presets(),
            "fault: probability that a measurement frame is lost, drawn per frame and ECU (seeded by noise_seed): the \
            HCU keeps that frame's signals and alive counter; off (0) by default";
        noise_seed = 1, integer("noise_seed", 1142).range(0.0, 2147483647.0),
            "seed of the plant's random draws (SplitMix64; frame losses and sensor noise, one stream each): the same \
            seed gives the same run bit for bit; assumption: 1";
        sensors.res[Sensor::WEng as usize] = 0.0, real("res_w_eng", 1160, "rpm", 0.0, 100.0).preset(HCU, 1.0),
            "resolution of the engine speed w_eng_meas (crank sensor of the engine ECU): x_meas = res*round((x + \
            noise)/res), 0: off; assumption: 1 r/min, a passenger-car ECU's engine-speed signal (SAE J1939-71 scales \
            the engine speed of EEC1 at 0.125 r/min per bit) (default and ideal preset: 0; the hcu preset sets the \
            assumption)";
        sensors.res[Sensor::WIn as usize] = 0.0, real("res_w_in", 1161, "rpm", 0.0, 100.0).preset(HCU, 0.5),
            "resolution of the input-shaft speed w_in_meas (from the ISG's resolver): x_meas = res*round((x + \
            noise)/res), 0: off; assumption: 0.5 r/min, the speed from a resolver-to-digital converter (default and \
            ideal preset: 0; the hcu preset sets the assumption)";
        sensors.res[Sensor::WOut as usize] = 0.0, real("res_w_out", 1162, "rpm", 0.0, 100.0).preset(HCU, 0.5),
            "resolution of the output-shaft speed w_out_meas (from the TM's resolver): x_meas = res*round((x + \
            noise)/res), 0: off; assumption: 0.5 r/min, as res_w_in (default and ideal preset: 0; the hcu preset sets \
            the assumption)";
        sensors.res[Sensor::VVeh as usize] = 0.0, real("res_v_veh", 1163, "km/h", 0.0, 10.0).preset(HCU, 0.01),
            "resolution of the vehicle speed v_veh_meas (wheel speed sensors of the ESC): x_meas = res*round((x + \
            noise)/res), 0: off; assumption: 0.01 km/h, the usual scaling of the wheel and vehicle speed signals of an \
            ESC frame (default and ideal preset: 0; the hcu preset sets the assumption)";
        sensors.res[Sensor::PClutch as usize] = 0.0, real("res_p_clutch", 1164, "Pa", 0.0, 1e5).preset(HCU, 1000.0),
            "resolution of the clutch pressure p_clutch_meas (pressure sensor of the TCU): x_meas = res*round((x + \
            noise)/res), 0: off; assumption: 1 kPa, a 12-bit sample of a 0-4 MPa pressure transducer (default and \
            ideal preset: 0; the hcu preset sets the assumption)";
        sensors.sigma[Sensor::WEng as usize] = 0.0, real("sigma_w_eng", 1165, "rpm", 0.0, 100.0).preset(HCU, 0.5),
            "standard deviation of the Gaussian noise on the engine speed w_eng_meas (crank sensor of the engine ECU), \
            one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.5 r/min, crank-tooth \
            timing jitter, small beside the resolution (default and ideal preset: 0; the hcu preset sets the \
            assumption)";
        sensors.sigma[Sensor::WIn as usize] = 0.0, real("sigma_w_in", 1166, "rpm", 0.0, 100.0).preset(HCU, 0.25),
            "standard deviation of the Gaussian noise on the input-shaft speed w_in_meas (from the ISG's resolver), \
                one \
            draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.25 r/min, small beside the \
            resolution (default and ideal preset: 0; the hcu preset sets the assumption)";
        sensors.sigma[Sensor::WOut as usize] = 0.0, real("sigma_w_out", 1167, "rpm", 0.0, 100.0).preset(HCU, 0.25),
            "standard deviation of the Gaussian noise on the output-shaft speed w_out_meas (from the TM's resolver), \
            one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.25 r/min, small beside \
            the resolution (default and ideal preset: 0; the hcu preset sets the assumption)";
        sensors.sigma[Sensor::VVeh as usize] = 0.0, real("sigma_v_veh", 1168, "km/h", 0.0, 10.0).preset(HCU, 0.005),
            "standard deviation of the Gaussian noise on the vehicle speed v_veh_meas (wheel speed sensors of the \
                ESC), \
            one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.005 km/h, small beside \
            the resolution (default and ideal preset: 0; the hcu preset sets the assumption)";
        sensors.sigma[Sensor::PClutch as usize] = 0.0, real("sigma_p_clutch", 1169, "Pa", 0.0, 1e5)
            .preset(HCU, 500.0),
            "standard deviation of the Gaussian noise on the clutch pressure p_clutch_meas (pressure sensor of the \
            TCU), one draw per frame from the seeded generator (noise_seed), 0: off; assumption: 0.5 kPa, small beside \
            the resolution (default and ideal preset: 0; the hcu preset sets the assumption)";
        tcu.inferred = false, boolean("clutch_state_inferred", 1170).preset(IDEAL, false).preset(HCU, true),
            "clutch_state_meas is the TCU's inference from its measurements (true: open below p_clutch_kiss, locked \
            after |w_eng_meas - w_in_meas| stayed below dn_clutch_lock for t_clutch_lock_debounce, slipping else) or \
            the true state (false: the default and the ideal preset; true: the hcu preset); the true state stays the \
            output clutch_state";
        tcu.dn_lock = 10.0, real("dn_clutch_lock", 1171, "rpm", 0.0, 500.0).in_presets(),
            "measured slip below which the TCU counts the clutch C0 as locked; assumption: 10 r/min, a few times the \
            speed signals' resolution and noise";
        tcu.t_debounce = 0.04, real("t_clutch_lock_debounce", 1172, "s", 0.0, 1.0).in_presets(),
            "time the measured slip must stay below dn_clutch_lock before the TCU reports the clutch locked; \
            assumption: 40 ms, four frames";
        tcu.p_kiss = 5e3, real("p_clutch_kiss", 1173, "Pa", 0.0, 1e6).in_presets(),
            "kiss-point pressure: below it (measured) the TCU reports the clutch open; assumption: 5 kPa, about 2.5 \
                N.m \
            of capacity, ten times the pressure sensor's noise";
    }
}

/// How the TCU infers the clutch state it reports (`clutch_state_meas`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TcuParams {
    /// Infer the state from the measurements (false: the true state).
    pub inferred: bool,
    /// Slip below which the clutch counts as locked [r/min].
    pub dn_lock: f64,
    /// Time the slip must stay below `dn_lock` [s].
    pub t_debounce: f64,
    /// Kiss-point pressure: open below it [Pa].
    pub p_kiss: f64,
}

/// A measured signal with sensor noise and resolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sensor {
    /// Engine speed (crank sensor of the engine ECU).
    WEng = 0,
    /// Input-shaft speed (TCU, from the ISG's resolver).
    WIn = 1,
    /// Output-shaft speed (TCU, from the TM's resolver).
    WOut = 2,
    /// Vehicle speed (wheel speed sensors of the ESC).
    VVeh = 3,
    /// Clutch pressure (TCU's pressure sensor).
    PClutch = 4,
}

/// Number of [`Sensor`]s.
pub const N_SENSOR: usize = 5;

/// Resolution and noise of each [`Sensor`], in the unit of its parameter:
/// r/min for the shaft speeds, km/h for the vehicle speed, Pa for the
/// pressure. 0: off.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorParams {
    /// Resolution of the signal, indexed by [`Sensor`].
    pub res: [f64; N_SENSOR],
    /// Standard deviation of the Gaussian noise, indexed by [`Sensor`].
    pub sigma: [f64; N_SENSOR],
}

impl SensorParams {
    /// Factor from each sensor's parameter unit to SI (r/min, km/h, Pa).
    const TO_SI: [f64; N_SENSOR] = [RPM, RPM, RPM, 1.0 / 3.6, 1.0];

    /// Every resolution and noise off.
    #[inline]
    pub fn is_off(&self) -> bool {
        self.res.iter().chain(self.sigma.iter()).all(|&x| x == 0.0)
    }
}

/// r/min to rad/s.
const RPM: f64 = std::f64::consts::PI / 30.0;

/// `x` [SI] of `sensor` with the noise `sigma * z` and the resolution.
#[inline]
fn sample(p: &SensorParams, sensor: Sensor, x: f64, z: f64) -> f64 {
    let k = sensor as usize;
    let si = SensorParams::TO_SI[k];
    let noisy = if p.sigma[k] > 0.0 { x + p.sigma[k] * si * z } else { x };
    let res = p.res[k] * si;
    if res > 0.0 {
        res * (noisy / res).round()
    } else {
        noisy
    }
}

impl BusParams {
    /// A delay [s] as a whole number of substeps of `h_int` [s].
    #[inline]
    pub fn substeps(delay: f64, h_int: f64) -> usize {
        (delay / h_int).round() as usize
    }
}

/// Margin of the dropout instant against round-off of the frame times [s]
/// (as the dead times').
const T_EPS: f64 = 1e-9;

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014; the constants of Vigna's reference
/// implementation): a 64-bit state advanced by the golden-ratio increment
/// and a bijective mix. Small, fast, allocation-free and the same on every
/// platform, so a seed gives the same run bit for bit.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The generator of stream `stream` for `seed` (streams of one seed
    /// start far apart in the generator's sequence).
    pub fn new(seed: i32, stream: u32) -> Self {
        SplitMix64 { state: (seed as u32 as u64) ^ ((stream as u64) << 32) }
    }

    /// Golden-ratio increment of the state per draw.
    const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(Self::GAMMA);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Advance the stream past `n` draws without computing them (the
    /// state after `n` calls of [`next_u64`](Self::next_u64)).
    #[inline]
    pub fn skip(&mut self, n: u64) {
        self.state = self.state.wrapping_add(n.wrapping_mul(Self::GAMMA));
    }

    /// Uniform in [0, 1), 53 random bits.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box-Muller, the cosine branch; two uniforms).
    #[inline]
    pub fn gaussian(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// Stream of the frame losses.
const STREAM_FRAME_LOSS: u32 = 1;
/// Stream of the sensor noise.
const STREAM_NOISE: u32 = 2;

/// The ECUs that send measurement frames to the HCU (index of the alive
/// counters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ecu {
    /// Engine ECU.
    Engine = 0,
    /// MCU of the ISG.
    McuIsg = 1,
    /// MCU of the TM.
    McuTm = 2,
    /// Transmission control unit.
    Tcu = 3,
    /// Brake / ESC unit.
    Esc = 4,
}

/// Number of sending ECUs.
pub const N_ECU: usize = 5;

impl Ecu {
    /// Every ECU, in the order of the counters.
    pub const ALL: [Ecu; N_ECU] = [Ecu::Engine, Ecu::McuIsg, Ecu::McuTm, Ecu::Tcu, Ecu::Esc];
}

/// Range of the alive counters: 0..ALIVE_MOD-1.
pub const ALIVE_MOD: u64 = 16;

/// A fixed delay of `n` pushes: after a push, `out` is the value pushed
/// `n` calls earlier (the initial value until then); `n = 0` passes values
/// through. The line keeps `n + 1` values and writes in place, so that
/// neither a push nor a look at the output copies more than one value.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DelayLine<T> {
    buf: Vec<T>,
    /// Index of the oldest value, the next one overwritten.
    head: usize,
}

impl<T: Copy> DelayLine<T> {
    pub fn new(n: usize, v0: T) -> Self {
        DelayLine { buf: vec![v0; n + 1], head: 0 }
    }

    /// `n = 0`: `out` is the value just pushed.
    #[inline]
    pub fn is_passthrough(&self) -> bool {
        self.buf.len() == 1
    }

    /// Push `v` (the oldest value is dropped).
    #[inline]
    pub fn push(&mut self, v: T) {
        self.buf[self.head] = v;
        self.head += 1;
        if self.head == self.buf.len() {
            self.head = 0;
        }
    }

    /// The value pushed `n` pushes before the last one.
    #[inline]
    pub fn out(&self) -> &T {
        &self.buf[self.head]
    }
}

/// A fixed delay of `n` substeps on a value that changes only now and
/// then (the plant's inputs, set at communication points): it keeps the
/// changes with the substep they come out at, not a value per substep.
/// `send` gives the value of the substeps from now on, `advance` moves one
/// substep and returns the value coming out then: what `send` was given
/// `n` substeps earlier. At most `n + 1` changes are pending, so the line
/// never allocates after `new`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChangeLine<T> {
    n: u64,
    /// Pending changes: the substep count each comes out at, and its value
    /// (ring buffer of `n + 1` slots).
    pending: Vec<(u64, T)>,
    head: usize,
    len: usize,
    /// Substeps done.
    k: u64,
    /// The value sent last.
    sent: T,
    /// The value coming out at the last substep.
    out: T,
    /// `advance` has not run yet (its first value counts as a change).
    fresh: bool,
}

impl<T: Copy + PartialEq> ChangeLine<T> {
    pub fn new(n: usize, v0: T) -> Self {
        ChangeLine { n: n as u64, pending: vec![(0, v0); n + 1], head: 0, len: 0, k: 0, sent: v0, out: v0, fresh: true }
    }

    /// The value is `v` from the next substep on.
    #[inline]
    pub fn send(&mut self, v: T) {
        if v == self.sent {
            return;
        }
        self.sent = v;
        let cap = self.pending.len();
        let due = self.k + self.n;
        if self.len > 0 {
            // a change coming out at the same substep as the last one replaces it
            let last = (self.head + self.len - 1) % cap;
            if self.pending[last].0 == due {
                self.pending[last].1 = v;
                return;
            }
        }
        self.pending[(self.head + self.len) % cap] = (due, v);
        self.len += 1;
    }

    /// Advance one substep: the value coming out now, and whether it
    /// differs from the last substep's (true at the first substep).
    #[inline]
    pub fn advance(&mut self) -> (T, bool) {
        let mut changed = std::mem::take(&mut self.fresh);
        while self.len > 0 && self.pending[self.head].0 <= self.k {
            let v = self.pending[self.head].1;
            changed |= v != self.out;
            self.out = v;
            self.head = (self.head + 1) % self.pending.len();
            self.len -= 1;
        }
        self.k += 1;
        (self.out, changed)
    }
}

impl<T: Copy + Default + PartialEq> Default for ChangeLine<T> {
    fn default() -> Self {
        ChangeLine::new(0, T::default())
    }
}

impl<T: Copy + Default> Default for DelayLine<T> {
    fn default() -> Self {
        DelayLine::new(0, T::default())
    }
}

/// What the HCU reads over the bus ([`BusSignals`], the controllers'
/// inputs), with the wheel speed the measured vehicle speed and
/// acceleration come from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    /// Wheel speed sensors [rad/s].
    pub w_wheel: f64,
    pub bus: BusSignals,
}

impl Measured {
    /// Take the signals the frame of `ecu` carries from `src`.
    #[inline]
    pub fn take_frame(&mut self, ecu: Ecu, src: &Measured) {
        let (b, s) = (&mut self.bus, &src.bus);
        match ecu {
            Ecu::Engine => {
                b.w_eng = s.w_eng;
                b.t_eng = s.t_eng;
                b.engine_state = s.engine_state;
            }
            Ecu::McuIsg => b.t_isg = s.t_isg,
            Ecu::McuTm => b.t_tm = s.t_tm,
            Ecu::Tcu => {
                b.w_in = s.w_in;
                b.w_out = s.w_out;
                b.p_clutch = s.p_clutch;
                b.clutch_state = s.clutch_state;
                b.sync_state = s.sync_state;
            }
            Ecu::Esc => {
                self.w_wheel = src.w_wheel;
                b.v_veh = s.v_veh;
                b.a_veh = s.a_veh;
            }
        }
    }
}

/// What a call of [`Frames::send`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sent {
    /// Frames sent (some possibly lost at random).
    Frames,
    /// The dropout fault acted for the first time: every frame lost from
    /// now on.
    DropoutBegins,
}

/// The frames of the ECUs and what the HCU has received of them.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Frames {
    /// Signals of the last frame received from each ECU (the `*_meas`
    /// outputs).
    pub view: Measured,
    /// Alive counter of the last frame received from each ECU, indexed by
    /// [`Ecu`] (the `alive_*` outputs).
    pub alive: [i32; N_ECU],
    /// Frames each ECU has sent since the start (the frame at the start
    /// time is number 0).
    sent: u64,
    /// Start time [s].
    t0: f64,
    /// Wheel speed the ESC sampled at its previous frame [rad/s].
    w_prev: f64,
    /// Frame losses.
    rng: SplitMix64,
    /// Sensor noise.
    noise: SplitMix64,
    /// Time the TCU has seen the measured slip below its lock threshold
    /// [s].
    t_lock: f64,
    /// The dropout fault has acted.
    dropped: bool,
}

impl Frames {
    /// The frames at the start time `t0` [s]: every ECU's frame 0 with
    /// the measurement `m0`, received.
    pub fn new(t0: f64, m0: Measured, seed: i32) -> Self {
        Frames {
            view: m0,
            alive: [0; N_ECU],
            sent: 0,
            t0,
            w_prev: m0.w_wheel,
            rng: SplitMix64::new(seed, STREAM_FRAME_LOSS),
            noise: SplitMix64::new(seed, STREAM_NOISE),
            t_lock: 0.0,
            dropped: false,
        }
    }

    /// Whether the next cycle's frames are due at the end `t_end` [s] of a
    /// substep of the internal step `h_int` [s] (`p.t_frame` > 0), and
    /// their time [s]: at the first substep end past the instant less half
    /// a substep (the margin takes up the drift of a master's time
    /// accumulated as t += h, 1e-8 s after 10^5 steps).
    #[inline]
    pub fn due(&self, p: &BusParams, t_end: f64, h_int: f64) -> Option<f64> {
        let t_next = self.t0 + (self.sent + 1) as f64 * p.t_frame;
        (t_end >= t_next - 0.5 * h_int).then_some(t_next)
    }

    /// Every ECU sends its next frame at `t_f` [s] with the sensor values
    /// `m`, `dt` [s] after its previous frame (the ESC's acceleration is
    /// the difference quotient of its wheel speed over `dt`; `r` is the
    /// wheel radius [m]) from the raw wheel speed; the sensors add their
    /// noise and resolution. Each frame is lost with probability
    /// `p.frame_loss_p`, and all of them from `p.fault_meas_dropout_t` on.
    pub fn send(&mut self, p: &BusParams, t_f: f64, dt: f64, r: f64, m: &Measured) -> Sent {
        let mut m = *m;
        m.bus.a_veh = r * (m.w_wheel - self.w_prev) / dt;
        self.w_prev = m.w_wheel;
        let sp = &p.sensors;
        if !sp.is_off() {
            let b = &mut m.bus;
            for (sensor, x) in [
                (Sensor::WEng, &mut b.w_eng),
                (Sensor::WIn, &mut b.w_in),
                (Sensor::WOut, &mut b.w_out),
                (Sensor::VVeh, &mut b.v_veh),
                (Sensor::PClutch, &mut b.p_clutch),
            ] {
                *x = sample(sp, sensor, *x, self.noise.gaussian());
            }
        }
        if p.tcu.inferred {
            m.bus.clutch_state = self.tcu_clutch_state(&p.tcu, &m.bus, dt).code();
        }
        self.sent += 1;
        let counter = (self.sent % ALIVE_MOD) as i32;
        let dropout = p.fault_meas_dropout_t >= 0.0 && t_f + T_EPS >= p.fault_meas_dropout_t;
        // no random loss: the stream moves past the draws uncomputed (a
        // uniform in [0, 1) is never below 0)
        let random_loss = p.frame_loss_p > 0.0;
        if !random_loss {
            self.rng.skip(N_ECU as u64);
        }
        for ecu in Ecu::ALL {
            let lost = random_loss && self.rng.uniform() < p.frame_loss_p;
            if !(lost || dropout) {
                self.view.take_frame(ecu, &m);
                self.alive[ecu as usize] = counter;
            }
        }
        if dropout && !self.dropped {
            self.dropped = true;
            return Sent::DropoutBegins;
        }
        Sent::Frames
    }

    /// The TCU's clutch state from its measurements `b` at a frame `dt`
    /// [s] after the previous one.
    fn tcu_clutch_state(&mut self, p: &TcuParams, b: &BusSignals, dt: f64) -> ClutchState {
        if b.p_clutch < p.p_kiss {
            self.t_lock = 0.0;
            return ClutchState::Open;
        }
        if (b.w_eng - b.w_in).abs() < p.dn_lock * RPM {
            self.t_lock += dt;
        } else {
            self.t_lock = 0.0;
        }
        if self.t_lock >= p.t_debounce - T_EPS {
            ClutchState::Locked
        } else {
            ClutchState::Slipping
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_line_delays_by_n_pushes() {
        let mut d = DelayLine::new(3, 0);
        let out: Vec<i32> = (1..=6)
            .map(|k| {
                d.push(k);
                *d.out()
            })
            .collect();
        assert_eq!(out, vec![0, 0, 0, 1, 2, 3]);
        let mut z = DelayLine::new(0, 0);
        assert!(z.is_passthrough());
        z.push(7);
        assert_eq!(*z.out(), 7);
    }

    /// The change line gives what a delay line of every substep's value
    /// gives, for values held over steps of 1 to 4 substeps.
    #[test]
    fn change_line_is_a_delay_line_of_held_values() {
        for n in [0usize, 1, 3, 10] {
            let mut d = DelayLine::new(n, 0);
            let mut c = ChangeLine::new(n, 0);
            let mut prev = 0;
            let mut k = 0;
            for (step, len) in [1usize, 4, 2, 1, 1, 3, 4, 1, 2, 2, 4, 1].iter().cycle().take(60).enumerate() {
                let v = [5, 5, 7, 0, 7, 7, 9][step % 7];
                c.send(v);
                for _ in 0..*len {
                    d.push(v);
                    let (out, changed) = c.advance();
                    assert_eq!(out, *d.out(), "n {n} substep {k}");
                    assert_eq!(changed, k == 0 || out != prev, "n {n} substep {k}");
                    prev = out;
                    k += 1;
                }
            }
        }
    }

    /// The reference output of SplitMix64 for seed 1234567 (Vigna's
    /// splitmix64.c), and a uniform mean near 1/2.
    #[test]
    fn splitmix64_reference_values() {
        let mut g = SplitMix64 { state: 1234567 };
        let first: Vec<u64> = (0..3).map(|_| g.next_u64()).collect();
        assert_eq!(first, vec![6457827717110365317, 3203168211198807973, 9817491932198370423]);
        let mut g = SplitMix64::new(7, STREAM_FRAME_LOSS);
        let n = 100_000;
        let mean = (0..n).map(|_| g.uniform()).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 3.0 * (1.0 / 12.0f64 / n as f64).sqrt() * 1.5, "{mean}");
        assert_ne!(SplitMix64::new(7, 1).next_u64(), SplitMix64::new(8, 1).next_u64());
        let (mut drawn, mut skipped) = (SplitMix64::new(7, 1), SplitMix64::new(7, 1));
        for _ in 0..5 {
            drawn.next_u64();
        }
        skipped.skip(5);
        assert_eq!(drawn, skipped);
        assert_ne!(SplitMix64::new(7, 1).next_u64(), SplitMix64::new(7, 2).next_u64());
    }

    /// Counters count the frames sent; a lost frame keeps its ECU's
    /// signals and counter; the dropout freezes everything.
    #[test]
    fn frames_count_lose_and_freeze() {
        let p = BusParams {
            t_cmd_delay: 0.0,
            t_meas_delay: 0.0,
            fault_meas_dropout_t: -1.0,
            t_frame: 0.01,
            frame_loss_p: 0.0,
            noise_seed: 1,
            sensors: SensorParams::default(),
            tcu: TcuParams { inferred: false, dn_lock: 10.0, t_debounce: 0.04, p_kiss: 5e3 },
        };
        let mut f = Frames::new(0.0, Measured::default(), p.noise_seed);
        assert_eq!(f.due(&p, 0.009, 1e-3), None);
        assert_eq!(f.due(&p, 0.01 - 1e-8, 1e-3), Some(0.01));
        let mut m = Measured::default();
        for k in 1..=20 {
            m.bus.w_eng = k as f64;
            assert_eq!(f.send(&p, k as f64 * 0.01, 0.01, 0.3, &m), Sent::Frames);
            assert_eq!(f.alive, [k % 16; N_ECU]);
            assert_eq!(f.view.bus.w_eng, k as f64);
        }
        let all_lost = BusParams { frame_loss_p: 1.0, ..p };
        m.bus.w_eng = 99.0;
        f.send(&all_lost, 0.21, 0.01, 0.3, &m);
        assert_eq!((f.alive[0], f.view.bus.w_eng), (4, 20.0));
        let drop = BusParams { fault_meas_dropout_t: 0.22, ..p };
        assert_eq!(f.send(&drop, 0.22, 0.01, 0.3, &m), Sent::DropoutBegins);
        assert_eq!(f.send(&drop, 0.23, 0.01, 0.3, &m), Sent::Frames);
        assert_eq!((f.alive, f.view.bus.w_eng), ([4; N_ECU], 20.0));
    }

    /// Resolution: multiples of it; noise: zero mean and the standard
    /// deviation asked for (a fine resolution).
    #[test]
    fn sensor_noise_and_resolution() {
        let mut sp = SensorParams::default();
        assert!(sp.is_off());
        assert_eq!(sample(&sp, Sensor::WEng, 123.456, 0.7), 123.456);
        sp.res[Sensor::WEng as usize] = 1.0;
        let q = sample(&sp, Sensor::WEng, 123.456, 0.7);
        assert!((q / RPM - (q / RPM).round()).abs() < 1e-9 && (q - 123.456).abs() <= 0.5 * RPM + 1e-12, "{q}");
        sp.sigma[Sensor::PClutch as usize] = 500.0;
        sp.res[Sensor::PClutch as usize] = 1.0;
        let mut g = SplitMix64::new(3, STREAM_NOISE);
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|_| sample(&sp, Sensor::PClutch, 2e5, g.gaussian()) - 2e5).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        assert!(mean.abs() < 5.0 && (sd - 500.0).abs() < 5.0, "mean {mean} sd {sd}");
    }

    /// The TCU's state: open below the kiss point, locked after the slip
    /// stayed below the threshold for the debounce time, slipping else.
    #[test]
    fn tcu_infers_the_clutch_state() {
        let p = TcuParams { inferred: true, dn_lock: 10.0, t_debounce: 0.04, p_kiss: 5e3 };
        let mut f = Frames::default();
        let b = |p_clutch: f64, dn_rpm: f64| BusSignals {
            p_clutch,
            w_eng: 100.0 + dn_rpm * RPM,
            w_in: 100.0,
            ..BusSignals::default()
        };
        assert_eq!(f.tcu_clutch_state(&p, &b(4e3, 0.0), 0.01), ClutchState::Open);
        assert_eq!(f.tcu_clutch_state(&p, &b(2e5, 50.0), 0.01), ClutchState::Slipping);
        let states: Vec<ClutchState> = (0..5).map(|_| f.tcu_clutch_state(&p, &b(2e5, 5.0), 0.01)).collect();
        assert_eq!(
            states,
            [
                ClutchState::Slipping,
                ClutchState::Slipping,
                ClutchState::Slipping,
                ClutchState::Locked,
                ClutchState::Locked
            ]
        );
        assert_eq!(
            f.tcu_clutch_state(&p, &b(2e5, -12.0), 0.01),
            ClutchState::Slipping,
            "slip again: the debounce restarts"
        );
        assert_eq!(f.tcu_clutch_state(&p, &b(2e5, 0.0), 0.01), ClutchState::Slipping);
    }

    #[test]
    fn delays_round_to_substeps() {
        assert_eq!(BusParams::substeps(0.01, 1e-3), 10);
        assert_eq!(BusParams::substeps(0.0, 1e-3), 0);
        assert_eq!(BusParams::substeps(0.0104, 1e-3), 10);
    }
}
