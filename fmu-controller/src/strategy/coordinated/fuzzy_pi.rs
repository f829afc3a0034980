//! Adaptive fuzzy PI (paper Section 3.1, Figures 4-6; docs/design.md section 4).
//!
//! Inputs: error `e` and its change `ec = de/dt`, quantized by `k_e`, `k_ec`
//! onto the universe [-6, 6]. Seven sets NB NM NS ZO PS PM PB: triangles with
//! centres -6, -4, ..., 6 and half-width 2, with shoulder sets at the ends
//! (NB = 1 below -6, PB = 1 above 6). Mamdani inference (min for AND and for
//! implication, max for aggregation), centroid defuzzification (paper eq. for
//! d0) on a 0.1 grid of the output universe. Outputs dKp, dKi:
//! `Kp = Kp0 + beta_p*dKp`, `Ki = Ki0 + beta_i*dKi` (paper Section 3.1),
//! both kept >= 0. Output `u = clamp(ff + Kp*e + I)`, integral
//! `I += Ki*e*h` stored as a sum (retuning does not jump), integration
//! stopped while the output saturates in the direction of `e` (anti-windup).

use serde::{Deserialize, Serialize};

/// Linguistic sets, index 0..7.
pub const NB: usize = 0;
pub const NM: usize = 1;
pub const NS: usize = 2;
pub const ZO: usize = 3;
pub const PS: usize = 4;
pub const PM: usize = 5;
pub const PB: usize = 6;

/// dKp rules, rows e NB..PB, columns ec NB..PB (docs/design.md section 4).
pub const RULES_KP: [[usize; 7]; 7] = [
    [PB, PB, PM, PM, PS, ZO, ZO],
    [PB, PB, PM, PS, PS, ZO, NS],
    [PM, PM, PM, PS, ZO, NS, NS],
    [PM, PM, PS, ZO, NS, NM, NM],
    [PS, PS, ZO, NS, NS, NM, NM],
    [PS, ZO, NS, NM, NM, NM, NB],
    [ZO, ZO, NM, NM, NM, NB, NB],
];

/// dKi rules, rows e NB..PB, columns ec NB..PB (docs/design.md section 4).
pub const RULES_KI: [[usize; 7]; 7] = [
    [NB, NB, NM, NM, NS, ZO, ZO],
    [NB, NB, NM, NS, NS, ZO, ZO],
    [NB, NM, NS, NS, ZO, PS, PS],
    [NM, NM, NS, ZO, PS, PM, PM],
    [NM, NS, ZO, PS, PS, PM, PB],
    [ZO, ZO, PS, PS, PM, PB, PB],
    [ZO, ZO, PS, PM, PM, PB, PB],
];

/// Half width of the universe of discourse [-6, 6] of e, ec and the
/// outputs (paper section 3.2).
pub const UNIVERSE: f64 = 6.0;

/// Grid step of the centroid over the universe.
const CENTROID_STEP: f64 = 0.1;

/// Membership of `x` in set `k` (0..7) of the universe [-6, 6].
#[inline]
pub fn membership(k: usize, x: f64) -> f64 {
    let c = -UNIVERSE + 2.0 * k as f64;
    if (k == NB && x <= c) || (k == PB && x >= c) {
        return 1.0;
    }
    (1.0 - (x - c).abs() / 2.0).max(0.0)
}

/// Mamdani inference with centroid defuzzification for one rule table;
/// `xe`, `xec` are already on the universe. Returns the crisp output in
/// [-6, 6] (0 when no rule fires).
pub fn infer(rules: &[[usize; 7]; 7], xe: f64, xec: f64) -> f64 {
    let xe = xe.clamp(-UNIVERSE, UNIVERSE);
    let xec = xec.clamp(-UNIVERSE, UNIVERSE);
    // clip level of each output set: max over rules of min(mu_e, mu_ec)
    let mut clip = [0.0f64; 7];
    for (i, row) in rules.iter().enumerate() {
        let me = membership(i, xe);
        if me <= 0.0 {
            continue;
        }
        for (j, &out) in row.iter().enumerate() {
            let mec = membership(j, xec);
            if mec <= 0.0 {
                continue;
            }
            let w = me.min(mec);
            if w > clip[out] {
                clip[out] = w;
            }
        }
    }
    // centroid of the aggregated set on a 0.1 grid of [-6, 6]
    let mut num = 0.0;
    let mut den = 0.0;
    let steps = (2.0 * UNIVERSE / CENTROID_STEP).round() as usize;
    for n in 0..=steps {
        let d = -UNIVERSE + CENTROID_STEP * n as f64;
        let mut mu = 0.0f64;
        for (k, &c) in clip.iter().enumerate() {
            if c > 0.0 {
                mu = mu.max(c.min(membership(k, d)));
            }
        }
        num += d * mu;
        den += mu;
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Fuzzy PI parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Base proportional gain Kp0 [output unit per input unit].
    pub kp0: f64,
    /// Base integral gain Ki0 [output unit per input unit per s].
    pub ki0: f64,
    /// Scaling of dKp: Kp = Kp0 + beta_p*dKp.
    pub beta_p: f64,
    /// Scaling of dKi: Ki = Ki0 + beta_i*dKi.
    pub beta_i: f64,
    /// Quantization factor of e onto [-6, 6] [per input unit].
    pub k_e: f64,
    /// Quantization factor of ec onto [-6, 6] [per input unit per s].
    pub k_ec: f64,
    /// Output lower limit.
    pub u_min: f64,
    /// Output upper limit.
    pub u_max: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the engine speed fuzzy PI of the coordinated strategy: default, name, value
    /// reference, unit, bounds, variability and description; the struct's `Default`.
    pub FuzzyTable: Params + Default {
        kp0 = 1.0, real("kp0", 200, "N.m.s/rad", 0.0, 100.0).tunable(),
            "fuzzy PI base proportional gain Kp0";
        ki0 = 6.0, real("ki0", 201, "N.m/rad", 0.0, 1000.0).tunable(),
            "fuzzy PI base integral gain Ki0";
        beta_p = 0.1, real("beta_p", 202, "N.m.s/rad", 0.0, 100.0).tunable(),
            "fuzzy PI: Kp = Kp0 + beta_p*dKp";
        beta_i = 0.5, real("beta_i", 203, "N.m/rad", 0.0, 1000.0).tunable(),
            "fuzzy PI: Ki = Ki0 + beta_i*dKi";
        k_e = 0.2, real("k_e", 204, "s/rad", 0.0, 100.0).tunable(),
            "fuzzy quantization factor of e onto [-6, 6]";
        k_ec = 0.02, real("k_ec", 205, "s2/rad", 0.0, 10.0).tunable(),
            "fuzzy quantization factor of ec onto [-6, 6]";
        u_min = 0.0, real("T_eng_fpi_min", 206, "N.m", -1000.0, 1000.0).tunable(),
            "fuzzy PI output lower limit";
        u_max = 120.0, real("T_eng_fpi_max", 207, "N.m", 0.0, 1000.0).tunable(),
            "fuzzy PI output upper limit";
    }
}

impl Params {
    pub fn validate(&self, name: &str) -> Result<(), String> {
        if self.u_max.partial_cmp(&self.u_min) != Some(std::cmp::Ordering::Greater) {
            return Err(format!("{name}: u_max must exceed u_min"));
        }
        if self.kp0 < 0.0 || self.ki0 < 0.0 || self.k_e <= 0.0 || self.k_ec <= 0.0 {
            return Err(format!("{name}: Kp0, Ki0 >= 0 and quantization factors > 0 required"));
        }
        Ok(())
    }
}

/// Fuzzy PI state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Integral term [output unit].
    pub integral: f64,
    /// Previous error (for ec) [input unit].
    pub e_prev: f64,
    /// False until the first update after a reset (ec = 0 then).
    pub primed: bool,
    /// Gains of the last update (for logging).
    pub kp: f64,
    pub ki: f64,
}

impl State {
    /// Reset with the integral preset to `i0` (bumpless start).
    pub fn reset(&mut self, i0: f64) {
        *self = State { integral: i0, ..Default::default() };
    }

    /// One update with error `e`, feedforward `ff`, step `h` [s].
    pub fn update(&mut self, p: &Params, e: f64, ff: f64, h: f64) -> f64 {
        let ec = if self.primed { (e - self.e_prev) / h } else { 0.0 };
        self.primed = true;
        self.e_prev = e;
        let dkp = infer(&RULES_KP, p.k_e * e, p.k_ec * ec);
        let dki = infer(&RULES_KI, p.k_e * e, p.k_ec * ec);
        self.kp = (p.kp0 + p.beta_p * dkp).max(0.0);
        self.ki = (p.ki0 + p.beta_i * dki).max(0.0);
        let u_unsat = ff + self.kp * e + self.integral;
        let sat_hi = u_unsat >= p.u_max && e > 0.0;
        let sat_lo = u_unsat <= p.u_min && e < 0.0;
        if !(sat_hi || sat_lo) {
            self.integral += self.ki * e * h;
        }
        (ff + self.kp * e + self.integral).clamp(p.u_min, p.u_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memberships_and_shoulders() {
        assert_eq!(membership(ZO, 0.0), 1.0);
        assert_eq!(membership(ZO, 1.0), 0.5);
        assert_eq!(membership(PS, 1.0), 0.5);
        assert_eq!(membership(NB, -9.0), 1.0);
        assert_eq!(membership(PB, 7.0), 1.0);
        assert_eq!(membership(PB, 5.0), 0.5);
        assert_eq!(membership(NM, 0.0), 0.0);
    }

    #[test]
    fn rule_table_entries() {
        // spot checks against docs/design.md section 4
        assert_eq!(RULES_KP[NB][NB], PB);
        assert_eq!(RULES_KP[ZO][ZO], ZO);
        assert_eq!(RULES_KP[PB][PB], NB);
        assert_eq!(RULES_KP[NM][PB], NS);
        assert_eq!(RULES_KI[NB][NB], NB);
        assert_eq!(RULES_KI[PS][PB], PB);
        assert_eq!(RULES_KI[NS][PM], PS);
    }

    #[test]
    fn centroid_of_single_rule_is_set_centre() {
        // e = 0, ec = 0: only ZO/ZO fires with weight 1 -> dKp ZO, dKi ZO.
        assert!(infer(&RULES_KP, 0.0, 0.0).abs() < 1e-12);
        // e = -6 (NB), ec = -6 (NB): dKp = PB (shoulder clipped to the
        // universe: right triangle 4..6 rising to 1 at 6, centroid
        // (4 + 6 + 6)/3 = 5.333; the 0.1 grid gives 56.35/10.5 = 5.3667).
        let d = infer(&RULES_KP, -6.0, -6.0);
        assert!((d - 56.35 / 10.5).abs() < 1e-9, "{d}");
        // e = 4 (PM), ec = 0 (ZO): dKp = NM (centre -4), dKi = PS (centre 2)
        assert!((infer(&RULES_KP, 4.0, 0.0) + 4.0).abs() < 1e-9);
        assert!((infer(&RULES_KI, 4.0, 0.0) - 2.0).abs() < 1e-9);
    }

    #[test]
    fn centroid_of_two_rules_hand_checked() {
        // e = 1 (ZO 0.5, PS 0.5), ec = 0 (ZO 1): rules ZO/ZO -> ZO (0.5),
        // PS/ZO -> NS (0.5). Union of two triangles clipped at 0.5 at
        // centres 0 and -2: symmetric about -1 -> centroid -1.
        let d = infer(&RULES_KP, 1.0, 0.0);
        assert!((d + 1.0).abs() < 1e-9, "{d}");
        // dKi: ZO/ZO -> ZO, PS/ZO -> PS: symmetric about +1.
        let d = infer(&RULES_KI, 1.0, 0.0);
        assert!((d - 1.0).abs() < 1e-9, "{d}");
    }

    #[test]
    fn pi_gains_adapt_and_limits_hold() {
        let p =
            Params { kp0: 1.0, ki0: 1.0, beta_p: 0.1, beta_i: 0.1, k_e: 1.0, k_ec: 0.0001, u_min: -10.0, u_max: 10.0 };
        let mut s = State::default();
        // large negative error: dKp PB-ish -> Kp > Kp0, dKi NB-ish -> Ki < Ki0
        s.update(&p, -6.0, 0.0, 0.01);
        assert!(s.kp > 1.3 && s.ki < 0.7, "kp {} ki {}", s.kp, s.ki);
        // saturation: the integral does not wind up
        for _ in 0..1000 {
            let u = s.update(&p, 100.0, 0.0, 0.01);
            assert!(u <= 10.0);
        }
        assert!(s.integral < 10.0 + 1e-9, "integral {}", s.integral);
    }
}
