//! Actuator helpers shared by the components: a pure dead time on a
//! piecewise-constant command and a first-order lag.

use serde::{Deserialize, Serialize};

/// Number of pending command changes a [`DeadTime`] holds.
pub const DEAD_TIME_SLOTS: usize = 32;

/// Pure dead time on a command that changes only at communication points.
///
/// The line stores the times at which the command changed (not samples), so
/// its cost does not depend on the internal step. It holds
/// [`DEAD_TIME_SLOTS`] pending changes; when full (communication steps much
/// shorter than the dead time and a command changing every step) the newest
/// pending value is overwritten, i.e. the last change is coalesced with the
/// one before: a timing error of at most one communication step.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DeadTime {
    /// Time of each stored change [s] (ring buffer).
    t: [f64; DEAD_TIME_SLOTS],
    /// Value after each change.
    v: [f64; DEAD_TIME_SLOTS],
    head: usize,
    len: usize,
}

/// A time long before any simulation start (finite, so it serializes).
const T_PAST: f64 = -1.0e300;

impl DeadTime {
    pub fn new(v0: f64) -> Self {
        let mut d = DeadTime { t: [T_PAST; DEAD_TIME_SLOTS], v: [v0; DEAD_TIME_SLOTS], head: 0, len: 1 };
        d.reset(v0);
        d
    }

    /// Forget the history: the output is `v0` from now on.
    pub fn reset(&mut self, v0: f64) {
        self.head = 0;
        self.len = 1;
        self.t[0] = T_PAST;
        self.v[0] = v0;
    }

    /// Record that the command is `v` from time `t_now` [s] on.
    pub fn push(&mut self, t_now: f64, v: f64) {
        let last = (self.head + self.len - 1) % DEAD_TIME_SLOTS;
        if self.v[last] == v {
            return;
        }
        if self.len == DEAD_TIME_SLOTS {
            self.v[last] = v;
            return;
        }
        let idx = (self.head + self.len) % DEAD_TIME_SLOTS;
        self.t[idx] = t_now;
        self.v[idx] = v;
        self.len += 1;
    }

    /// The command as it was at `t_now - dead_time` [s]. Entries older than
    /// the one in effect are dropped, so queries must come in time order.
    pub fn value_at(&mut self, t_now: f64, dead_time: f64) -> f64 {
        let tq = t_now - dead_time + 1e-9;
        while self.len > 1 {
            let next = (self.head + 1) % DEAD_TIME_SLOTS;
            if self.t[next] <= tq {
                self.head = next;
                self.len -= 1;
            } else {
                break;
            }
        }
        self.v[self.head]
    }
}

/// One backward-Euler step of the first-order lag tau*dx/dt = u - x
/// (stable for any step; tau = 0 gives x = u).
#[inline]
pub fn lag_step(x: f64, u: f64, tau: f64, h: f64) -> f64 {
    x + (u - x) * h / (tau + h)
}

/// Replace a non-finite value by `fallback`, then clamp to [lo, hi].
#[inline]
pub fn sanitize(x: f64, fallback: f64, lo: f64, hi: f64) -> f64 {
    let v = if x.is_finite() { x } else { fallback };
    v.clamp(lo, hi)
}

/// r/min to rad/s.
pub const RPM: f64 = std::f64::consts::PI / 30.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_time_delays_changes() {
        let mut d = DeadTime::new(0.0);
        d.push(0.10, 5.0);
        assert_eq!(d.value_at(0.11, 0.02), 0.0);
        assert_eq!(d.value_at(0.12, 0.02), 5.0);
        d.push(0.13, 7.0);
        assert_eq!(d.value_at(0.14, 0.02), 5.0);
        assert_eq!(d.value_at(0.151, 0.02), 7.0);
    }

    #[test]
    fn dead_time_coalesces_when_full() {
        let mut d = DeadTime::new(0.0);
        for k in 0..100 {
            d.push(k as f64 * 1e-3, k as f64);
        }
        assert_eq!(d.value_at(10.0, 0.02), 99.0);
    }

    #[test]
    fn lag_converges() {
        let mut x = 0.0;
        for _ in 0..1000 {
            x = lag_step(x, 1.0, 0.03, 1e-3);
        }
        assert!((x - 1.0).abs() < 1e-9);
        assert_eq!(lag_step(0.0, 2.0, 0.0, 1e-3), 2.0);
    }
}
