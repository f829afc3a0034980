//! The sample clock of a sampled-data model (a controller running its law
//! every `Ts`), which maps any communication step onto its sample instants.
//!
//! Sample `k` is due at `t0 + k*Ts` (`t0` the start time). A step from `t`
//! to `t + h` fires every sample due in `[t, t + h)`, in order, with the
//! inputs the master set before the step (held over it); between samples the
//! outputs hold the values of the last sample. A long step fires several
//! samples, a short one that crosses no instant none. Round-off in the
//! master's accumulated time (`t += h`) does not move a sample into the
//! wrong step: an instant within [`sample_tolerance`] of the step end belongs
//! to the next step, exactly as a communication point within the layer's
//! tolerance of the end of the last step is that end.

use crate::instance::time_tolerance;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Largest sample index the clock handles: beyond 2^53 the instants
/// `t0 + k*Ts` are no longer distinct in f64.
pub const MAX_SAMPLE_INDEX: u64 = 1 << 53;

/// How close to the end of a step a sample instant may lie and still belong
/// to the next step [s]: the layer's time tolerance
/// (`1e-9 * max(1, |t|)`), at most `Ts / 100`.
pub fn sample_tolerance(end: f64, ts: f64) -> f64 {
    time_tolerance(end).min(0.01 * ts)
}

/// Sample clock: the index of the next sample and the time of sample 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampleClock {
    /// Time of sample 0 [s] (the start time of the experiment).
    pub t0: f64,
    /// Index of the next sample due.
    pub next: u64,
}

impl Default for SampleClock {
    fn default() -> Self {
        SampleClock::new(0.0)
    }
}

impl SampleClock {
    /// A clock whose sample 0 is due at `t0` [s].
    pub fn new(t0: f64) -> SampleClock {
        SampleClock { t0, next: 0 }
    }

    /// Time of sample `k` [s] with the sample period `ts` [s].
    pub fn time(&self, k: u64, ts: f64) -> f64 {
        self.t0 + k as f64 * ts
    }

    /// The samples due before `end` (a step ending at `end` [s], period `ts`
    /// [s] > 0): the indices from the next one up to the last instant before
    /// `end - sample_tolerance(end, ts)`; the clock moves past them. Empty
    /// for a step that crosses no sample instant. An `Err` (the clock
    /// unchanged) when the count is not representable (a step end beyond
    /// [`MAX_SAMPLE_INDEX`] samples).
    pub fn advance(&mut self, end: f64, ts: f64) -> Result<Range<u64>, String> {
        let x = (end - self.t0) / ts - sample_tolerance(end, ts) / ts;
        // first index whose instant is not before end - tolerance
        let upto = x.ceil();
        if upto.is_nan() || upto > MAX_SAMPLE_INDEX as f64 {
            return Err(format!(
                "a step ending at {end} s would reach sample {upto} of Ts = {ts} s from {} s, beyond the \
                    {MAX_SAMPLE_INDEX} samples the clock counts",
                self.t0
            ));
        }
        let upto = (upto.max(0.0) as u64).max(self.next);
        let due = self.next..upto;
        self.next = upto;
        Ok(due)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_of_ts_fire_one_sample_each_also_with_accumulated_time() {
        let ts = 0.01;
        let mut c = SampleClock::new(0.0);
        let mut t = 0.0;
        for k in 0..180_000u64 {
            t += ts;
            assert_eq!(c.advance(t, ts).unwrap(), k..k + 1, "step {k} ending at {t}");
        }
        assert!((t - 1800.0).abs() > 0.0, "the accumulated time carries round-off");
    }

    #[test]
    fn long_short_and_odd_steps() {
        let ts = 0.01;
        let mut c = SampleClock::new(0.0);
        assert_eq!(c.advance(0.004, ts).unwrap(), 0..1); // sample 0 at 0
        assert_eq!(c.advance(0.008, ts).unwrap(), 1..1); // none
        assert_eq!(c.advance(0.012, ts).unwrap(), 1..2); // sample 1 at 0.01
        assert_eq!(c.advance(0.05, ts).unwrap(), 2..5);
        assert_eq!(c.advance(0.05 + 3.4e-12, ts).unwrap(), 5..5); // sample 5 at 0.05 is at the end
        assert_eq!(c.advance(1.2, ts).unwrap(), 5..120); // 115 samples in one step
                                                         // a step that ends a little before an instant by round-off
        assert_eq!(c.advance(1.21 - 1e-12, ts).unwrap(), 120..121);
        assert_eq!(c.advance(1.22, ts).unwrap(), 121..122);
        assert_eq!(c.time(121, ts), 1.21);
    }

    #[test]
    fn start_time_and_refusal() {
        let mut c = SampleClock::new(5.0);
        assert_eq!(c.advance(5.015, 0.01).unwrap(), 0..2);
        assert_eq!(c.time(1, 0.01), 5.01);
        let before = c;
        assert!(c.advance(1e300, 1e-3).unwrap_err().contains("beyond"));
        assert_eq!(c, before);
    }

    #[test]
    fn tolerance_is_relative_and_capped() {
        assert_eq!(sample_tolerance(0.5, 0.01), 1e-9);
        assert_eq!(sample_tolerance(1800.0, 0.01), 1e-9 * 1800.0);
        assert_eq!(sample_tolerance(1e9, 0.01), 1e-4);
    }
}
