//! The control unit's model of the engine's torque response, for the TM
//! torque fill (paper Section 3.3: the TM fills what the engine side does
//! not deliver, from the controller's own knowledge of its commands).
//!
//! The ECU's torque report reaches the HCU late (bus latency) and the TM's
//! command acts late (bus latency, MCU dead time and lag): a fill computed
//! from the report alone lags the engine twice, and every engine ramp then
//! leaves a torque gap at the wheels that excites the driveline's shuffle.
//! The model runs the requests the HCU has sent through the engine's dead
//! time and first-order lag; the fill uses the model's torque at the time
//! the TM command will act, corrected by the difference between the report
//! and the model at the time the report was measured (which also carries
//! the engine's friction and the model's error):
//!
//! T_fill = T_model(t + t_ahead) + (T_report(t) - T_model(t - t_report_age)).
//!
//! The engine's dead time exceeds the TM's path, so T_model(t + t_ahead)
//! depends only on requests already sent. With t_ahead = t_report_age = 0
//! the fill is the report itself.

use serde::{Deserialize, Serialize};

/// Longest dead time or horizon the model holds, in samples.
pub const MAX_SAMPLES: usize = 32;

/// Engine response model and fill horizon.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Request to torque dead time [s]: command latency plus the engine's
    /// own dead time (intake to power stroke).
    pub t_dead: f64,
    /// First-order lag of the engine torque [s].
    pub tau: f64,
    /// Horizon of the fill [s]: how long after the HCU's sample a TM
    /// command acts (command latency, MCU dead time, part of its lag).
    pub t_ahead: f64,
    /// Age of the ECU's torque report when the HCU reads it [s].
    pub t_report_age: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the engine response model of the TM fill: default, name, value reference,
    /// unit, bounds, variability and description; the struct's `Default`.
    pub EngineModelTable: Params + Default {
        // 10 ms CAN + 50 ms engine dead time; 0.1 s lag (the plant's
        // defaults); the TM acts about 20 ms after the sample (10 ms CAN,
        // 5 ms MCU dead time, half its 10 ms lag); the report is one bus
        // cycle old
        t_dead = 0.06, real("t_eng_model_dead", 186, "s", 0.0, 1.0).tunable(),
            "engine model of the TM fill: request-to-torque dead time (10 ms CAN + the engine's 50 ms)";
        tau = 0.1, real("tau_eng_model", 187, "s", 0.0, 2.0).tunable(),
            "engine model of the TM fill: first-order lag of the engine torque";
        t_ahead = 0.02, real("t_fill_ahead", 188, "s", 0.0, 1.0).tunable(),
            "TM fill horizon: the fill counts on the model's engine torque this long after the sample, when the TM \
            command acts (10 ms CAN + 5 ms MCU dead time + half its lag)";
        t_report_age = 0.01, real("t_report_age", 189, "s", 0.0, 1.0).tunable(),
            "age of the ECU's torque report when the HCU reads it (the fill corrects the model by the report at that \
            age)";
    }
}

impl Params {
    /// A time [s] in whole samples of `h` [s], within the model's length.
    #[inline]
    fn samples(t: f64, h: f64) -> usize {
        ((t / h).round() as usize).min(MAX_SAMPLES)
    }
}

/// Model state: requests on their way through the dead time (oldest
/// first), the lagged torque, and its recent history (newest first).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    queue: [f64; MAX_SAMPLES],
    /// Lagged model torque at the current sample [N.m].
    pub torque: f64,
    history: [f64; MAX_SAMPLES],
}

impl Default for State {
    fn default() -> Self {
        State { queue: [0.0; MAX_SAMPLES], torque: 0.0, history: [0.0; MAX_SAMPLES] }
    }
}

impl State {
    /// The model's torque `k` samples ahead [N.m] (from the queued
    /// requests; the request of this sample acts only after the dead time).
    pub fn ahead(&self, p: &Params, k: usize, h: f64) -> f64 {
        let n_dead = Params::samples(p.t_dead, h);
        let mut x = self.torque;
        for &r in self.queue.iter().take(k.min(n_dead)) {
            x += (r - x) * h / (p.tau + h);
        }
        x
    }

    /// The torque the TM fill should count on [N.m] given the ECU's report
    /// `t_report` [N.m] (see the module documentation).
    pub fn fill_torque(&self, p: &Params, t_report: f64, h: f64) -> f64 {
        let k_ahead = Params::samples(p.t_ahead, h);
        let k_age = Params::samples(p.t_report_age, h);
        let then = if k_age == 0 { self.torque } else { self.history[k_age - 1] };
        self.ahead(p, k_ahead, h) + (t_report - then)
    }

    /// Advance one sample of `h` [s] with the request `t_req` [N.m] sent in
    /// it (0 with the fuel cut).
    pub fn update(&mut self, p: &Params, t_req: f64, h: f64) {
        let n_dead = Params::samples(p.t_dead, h);
        let acting = if n_dead == 0 { t_req } else { self.queue[0] };
        self.history.copy_within(0..MAX_SAMPLES - 1, 1);
        self.history[0] = self.torque;
        self.torque += (acting - self.torque) * h / (p.tau + h);
        if n_dead > 0 {
            self.queue.copy_within(1..n_dead, 0);
            self.queue[n_dead - 1] = t_req;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A request step reaches the model torque after the dead time, then
    /// follows the lag; the fill looks t_ahead into that future.
    #[test]
    fn dead_time_lag_and_horizon() {
        let p = Params::default();
        let h = 0.01;
        let mut s = State::default();
        s.update(&p, 100.0, h);
        for _ in 0..5 {
            assert_eq!(s.torque, 0.0);
            s.update(&p, 100.0, h);
        }
        assert_eq!(s.torque, 0.0, "6 samples of dead time");
        s.update(&p, 100.0, h);
        assert!(s.torque > 0.0);
        // the fill with a report equal to the model sees 2 samples ahead
        let mut q = State::default();
        for _ in 0..5 {
            q.update(&p, 100.0, h);
        }
        let then = q.history[0];
        let fill = q.fill_torque(&p, then, h);
        assert!(fill > 0.0 && fill < 100.0 * 2.0 * h / p.tau, "{fill}");
        // zero horizon and age: the report itself
        let p0 = Params { t_ahead: 0.0, t_report_age: 0.0, ..p };
        assert_eq!(q.fill_torque(&p0, 42.0, h), 42.0);
    }

    /// Bias in the report (engine friction) passes through to the fill.
    #[test]
    fn report_offset_is_kept() {
        let p = Params::default();
        let h = 0.01;
        let mut s = State::default();
        for _ in 0..200 {
            s.update(&p, 80.0, h);
        }
        assert!((s.torque - 80.0).abs() < 1e-6);
        assert!((s.fill_torque(&p, 65.0, h) - 65.0).abs() < 1e-6);
    }
}
