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

pub use dht_fmi::interface::BusSignals;
use serde::{Deserialize, Serialize};

/// Bus parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BusParams {
    /// Command latency HCU -> ECU/MCU/TCU [s].
    pub t_cmd_delay: f64,
    /// Age of the measurements the HCU reads [s].
    pub t_meas_delay: f64,
    /// From this time on the measured speeds freeze at their last value,
    /// as after a lost CAN frame [s]; negative: never.
    pub fault_meas_dropout_t: f64,
}

impl BusParams {
    /// A delay [s] as a whole number of substeps of `h_int` [s].
    #[inline]
    pub fn substeps(delay: f64, h_int: f64) -> usize {
        (delay / h_int).round() as usize
    }
}

/// A fixed delay of `n` pushes: `push` returns the value pushed `n` calls
/// earlier (the initial value until then). `n = 0` passes values through.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DelayLine<T> {
    buf: Vec<T>,
    head: usize,
}

impl<T: Copy> DelayLine<T> {
    pub fn new(n: usize, v0: T) -> Self {
        DelayLine { buf: vec![v0; n], head: 0 }
    }

    /// Push `v`, return the value `n` pushes old.
    #[inline]
    pub fn push(&mut self, v: T) -> T {
        if self.buf.is_empty() {
            return v;
        }
        let old = std::mem::replace(&mut self.buf[self.head], v);
        self.head += 1;
        if self.head == self.buf.len() {
            self.head = 0;
        }
        old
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
    /// Keep the speeds of `last` (a frozen sensor value after a lost
    /// frame); the other signals stay fresh.
    #[inline]
    pub fn freeze_speeds(&mut self, last: &Measured) {
        self.w_wheel = last.w_wheel;
        let (b, l) = (&mut self.bus, &last.bus);
        b.v_veh = l.v_veh;
        b.w_eng = l.w_eng;
        b.w_in = l.w_in;
        b.w_out = l.w_out;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_line_delays_by_n_pushes() {
        let mut d = DelayLine::new(3, 0);
        let out: Vec<i32> = (1..=6).map(|k| d.push(k)).collect();
        assert_eq!(out, vec![0, 0, 0, 1, 2, 3]);
        let mut z = DelayLine::new(0, 0);
        assert_eq!(z.push(7), 7);
    }

    #[test]
    fn delays_round_to_substeps() {
        assert_eq!(BusParams::substeps(0.01, 1e-3), 10);
        assert_eq!(BusParams::substeps(0.0, 1e-3), 0);
        assert_eq!(BusParams::substeps(0.0104, 1e-3), 10);
    }
}
