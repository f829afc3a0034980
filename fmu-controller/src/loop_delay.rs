//! Online estimate of the control loop's delay, from the TM's own torque
//! report: the HCU knows every TM command it sent and reads the MCU's
//! report of the torque delivered; the report follows the commands by the
//! round trip (command latency, MCU dead time and lag, measurement
//! latency). For each candidate delay L (in samples) a forgetting average
//! of (report - command L samples ago)^2 is kept; the estimate is the L
//! with the least. The delay-compensating parts (the ADRC's observer, the
//! TM fill's horizon) add the estimate's offset from the round trip their
//! parameters are set for, so a slower bus than calibrated does not make
//! them unstable (no gain table: the physics of a longer dead time).

use serde::{Deserialize, Serialize};

/// Longest round trip estimated, in samples.
pub const MAX_SAMPLES: usize = 16;

/// Estimator parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Round trip the delay-compensation parameters are set for [s].
    pub t_nominal: f64,
    /// Forgetting time of the match averages [s]; 0 disables the
    /// adaptation (the parameters are used as they are).
    pub t_forget: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the online loop-delay estimate: default, name, value reference, unit, bounds,
    /// variability and description; the struct's `Default`.
    pub LoopDelayTable: Params + Default {
        // the realistic plant's round trip as the estimator sees it
        // (10 ms CAN out, 5 ms MCU dead time, 10 ms lag, 10 ms CAN back)
        t_nominal = 0.04, real("t_loop_nominal", 190, "s", 0.0, 1.0).tunable(),
            "loop round trip (TM command to its torque report) the delay-compensation parameters (adrc_t_delay, \
            t_fill_ahead) are set for; the online estimate's offset from it (either sign) is added to them";
        t_forget = 2.0, real("t_loop_forget", 191, "s", 0.01, 1000.0).tunable(),
            "forgetting time of the online loop-delay estimate (matches the TM's torque report against the commands \
            sent); 0 turns the adaptation off";
    }
}

/// Estimator state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Commands sent, newest first [N.m].
    cmd: [f64; MAX_SAMPLES],
    /// Forgetting averages of the squared mismatch per delay [N.m^2].
    cost: [f64; MAX_SAMPLES],
    /// Samples seen.
    n: usize,
    /// Current estimate [samples].
    pub samples: usize,
}

impl Default for State {
    fn default() -> Self {
        State { cmd: [0.0; MAX_SAMPLES], cost: [0.0; MAX_SAMPLES], n: 0, samples: 0 }
    }
}

/// Minimum spread of the averages for the estimate to move [N.m^2]
/// (without excitation every delay fits equally well).
const MIN_SPREAD: f64 = 0.05;

impl State {
    /// One sample: `report` the MCU's torque report read now, `sent` the
    /// command sent at the end of this sample [N.m].
    pub fn update(&mut self, p: &Params, report: f64, sent: f64, h: f64) {
        if p.t_forget > 0.0 && self.n >= MAX_SAMPLES {
            let a = h / (p.t_forget + h);
            for (l, c) in self.cost.iter_mut().enumerate() {
                let e = report - self.cmd[l];
                *c += a * (e * e - *c);
            }
            let (lmin, cmin) =
                self.cost.iter().enumerate().fold((0, f64::INFINITY), |b, (l, &c)| if c < b.1 { (l, c) } else { b });
            let cmax = self.cost.iter().cloned().fold(0.0, f64::max);
            if cmax - cmin > MIN_SPREAD {
                // cmd[0] is the command sent one sample ago
                self.samples = lmin + 1;
            }
        }
        self.cmd.copy_within(0..MAX_SAMPLES - 1, 1);
        self.cmd[0] = sent;
        self.n = (self.n + 1).min(MAX_SAMPLES);
    }

    /// The estimate's offset from the nominal round trip [s], negative when
    /// the loop is faster than nominal (0 until an estimate exists or with
    /// the adaptation off).
    pub fn offset(&self, p: &Params, h: f64) -> f64 {
        if p.t_forget <= 0.0 || self.samples == 0 {
            0.0
        } else {
            self.samples as f64 * h - p.t_nominal
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A report that is the command 6 samples late is estimated as 6.
    #[test]
    fn finds_a_pure_delay() {
        let p = Params::default();
        let h = 0.01;
        let mut s = State::default();
        let cmds: Vec<f64> =
            (0..600).map(|k| 50.0 * (k as f64 * 0.07).sin() + if k % 97 < 40 { 30.0 } else { 0.0 }).collect();
        for k in 0..cmds.len() {
            let report = if k >= 6 { cmds[k - 6] } else { 0.0 };
            s.update(&p, report, cmds[k], h);
        }
        assert_eq!(s.samples, 6);
        assert!((s.offset(&p, h) - 0.02).abs() < 1e-12);
        // a faster loop than nominal gives a negative offset
        let mut f = State::default();
        for k in 0..cmds.len() {
            let report = if k >= 2 { cmds[k - 2] } else { 0.0 };
            f.update(&p, report, cmds[k], h);
        }
        assert_eq!(f.samples, 2);
        assert!((f.offset(&p, h) + 0.02).abs() < 1e-12);
        let off = Params { t_forget: 0.0, ..p };
        assert_eq!(s.offset(&off, h), 0.0);
    }
}
