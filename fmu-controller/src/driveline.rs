//! What the control unit knows about the driveline (paper Tables 1 and 2,
//! docs/design.md section 3): ratios, inertias and actuator limits, used for
//! torque conversion, feedforward and limits. The defaults equal the plant's
//! defaults; a user who loads another vehicle into the plant sets these too.

use serde::{Deserialize, Serialize};

/// r/min to rad/s.
pub const RPM: f64 = std::f64::consts::PI / 30.0;

/// Driveline knowledge of the controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// ISG reduction i1 [-] (ISG speed = i1*w_in).
    pub i1: f64,
    /// TM reduction i2 [-] (TM speed = i2*w_out).
    pub i2: f64,
    /// AMT gear 1 ratio [-].
    pub ig1: f64,
    /// AMT gear 2 ratio [-].
    pub ig2: f64,
    /// Final drive i0 [-].
    pub i0: f64,
    /// Engine side inertia I1 = J_e + J_cl [kg.m^2].
    pub inertia_1: f64,
    /// Input shaft side inertia I2 = J_cr + J_m1*i1^2 + J_si + J_ti [kg.m^2].
    pub inertia_2: f64,
    /// Engine torque limit [N.m].
    pub t_eng_max: f64,
    /// ISG torque limit [N.m] and power limit [W].
    pub t_isg_max: f64,
    pub p_isg_max: f64,
    /// TM torque limit [N.m] and power limit [W].
    pub t_tm_max: f64,
    pub p_tm_max: f64,
    /// Motor speed limit [rad/s] (12000 r/min).
    pub w_motor_max: f64,
}

fmi_layer::parameter_table! {
    /// The FMI parameters of the hardware the controller is built for: default, name, value reference,
    /// unit, bounds, variability and description; the struct's `Default`.
    pub DrivelineTable: Params + Default {
        i1 = 1.644, real("i1", 101, "", 0.1, 20.0),
            "ISG reduction (paper Table 1)";
        i2 = 2.024, real("i2", 102, "", 0.1, 20.0),
            "TM reduction (paper Table 1)";
        ig1 = 1.553, real("ig1", 103, "", 0.1, 20.0),
            "AMT gear 1 (paper Table 1)";
        ig2 = 0.873, real("ig2", 104, "", 0.1, 20.0),
            "AMT gear 2 (paper Table 1)";
        i0 = 3.941, real("i0", 105, "", 0.1, 20.0),
            "final drive (paper Table 2)";
        inertia_1 = 0.15 + 0.015, real("I1", 106, "kg.m2", 0.0001, 10.0),
            "engine side inertia J_e + J_cl (plant default)";
        inertia_2 = 0.008 + 0.035 * 1.644 * 1.644 + 0.01, real("I2", 107, "kg.m2", 0.0001, 10.0),
            "input side inertia J_cr + J_m1*i1^2 + J_si + J_ti (plant default)";
        t_eng_max = 210.0, real("T_eng_max", 108, "N.m", 1.0, 2000.0),
            "engine torque limit (paper Table 1)";
        t_isg_max = 150.0, real("T_isg_max", 109, "N.m", 1.0, 2000.0),
            "ISG torque limit (paper Table 1)";
        p_isg_max = 55e3, real("P_isg_max", 110, "W", 1000.0, 1000000.0),
            "ISG power limit (plant assumption)";
        t_tm_max = 225.0, real("T_tm_max", 111, "N.m", 1.0, 2000.0),
            "TM torque limit (paper Table 1)";
        p_tm_max = 130e3, real("P_tm_max", 112, "W", 1000.0, 1000000.0),
            "TM power limit (plant assumption)";
        w_motor_max = 12000.0 * RPM;
    }
}

impl Params {
    /// ISG torque [N.m] that lets the input side follow the output shaft
    /// through gear ratio `ig` with no torque across S0: the input side
    /// (inertia I2, plus I1 with C0 locked) then accelerates at
    /// ig*dw_out/dt [rad/s^2] on the ISG torque plus `t_eng_in` [N.m], the
    /// engine torque that reaches the input shaft through a locked C0 (the
    /// ECU's report). With this torque held while the dog engages, the
    /// engagement passes no torque step to the wheels (DESIGN 3a: unload the
    /// ISG before the dog can engage).
    #[inline]
    pub fn isg_hold_torque(&self, ig: f64, dw_out_dt: f64, clutch_locked: bool, t_eng_in: f64) -> f64 {
        let t_eng = if clutch_locked { t_eng_in } else { 0.0 };
        (self.input_inertia(clutch_locked) * ig * dw_out_dt - t_eng) / self.i1
    }

    /// Inertia of the input side [kg.m2]: I2, plus I1 with C0 locked.
    #[inline]
    pub fn input_inertia(&self, clutch_locked: bool) -> f64 {
        self.inertia_2 + if clutch_locked { self.inertia_1 } else { 0.0 }
    }

    /// Gear ratio of synchronizer position `gear` (1 or 2), 0 in neutral.
    #[inline]
    pub fn ig(&self, gear: i32) -> f64 {
        match gear {
            1 => self.ig1,
            2 => self.ig2,
            _ => 0.0,
        }
    }

    /// ISG torque limit [N.m] at input-shaft speed `w_in` [rad/s].
    #[inline]
    pub fn isg_limit(&self, w_in: f64) -> f64 {
        motor_limit(self.t_isg_max, self.p_isg_max, (self.i1 * w_in).abs())
    }

    /// TM torque limit [N.m] at output-shaft speed `w_out` [rad/s].
    #[inline]
    pub fn tm_limit(&self, w_out: f64) -> f64 {
        motor_limit(self.t_tm_max, self.p_tm_max, (self.i2 * w_out).abs())
    }
}

/// min(t_max, p_max/|w|) [N.m].
#[inline]
pub fn motor_limit(t_max: f64, p_max: f64, w: f64) -> f64 {
    if w * t_max > p_max {
        p_max / w
    } else {
        t_max
    }
}

/// Move `x` toward `target` by at most `rate*h`.
#[inline]
pub fn rate_limit(x: f64, target: f64, rate: f64, h: f64) -> f64 {
    let dx = rate * h;
    x + (target - x).clamp(-dx, dx)
}
