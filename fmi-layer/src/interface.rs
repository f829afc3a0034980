//! The Integer codes of the interface between the plant and the
//! controllers (docs/interface.md), declared once here: as typed Integers
//! ([`IntegerType`]) so that both FMUs write the same TypeDefinitions and
//! a master sees one meaning per code, and as Rust enums ([`ClutchState`],
//! [`SyncState`], [`EngineState`], [`Mode`]) that plant, controllers,
//! evaluation and master compare and produce instead of the raw values.
//!
//! Each enum converts to its FMI value with `code()` (or `i32::from`) and
//! from it with `TryFrom<i32>` (an unknown value is an error carrying it);
//! `value == Enum::Variant` compares an FMI value with a variant directly,
//! so a bus field keeps the value as received and an unknown value matches
//! no variant.

use crate::variables::IntegerType;

/// An FMI Integer value that is no code of the type `type_name`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownCode {
    pub type_name: &'static str,
    pub value: i32,
}

impl std::fmt::Display for UnknownCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} is no {} code", self.value, self.type_name)
    }
}

impl std::error::Error for UnknownCode {}

/// A fieldless enum with explicit FMI Integer codes: `code()`,
/// `From<Enum> for i32`, `TryFrom<i32>`, `i32 == Enum`.
macro_rules! coded_enum {
    ($(#[$meta:meta])* $name:ident { $($(#[$vmeta:meta])* $variant:ident = $code:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        #[repr(i32)]
        pub enum $name {
            $($(#[$vmeta])* $variant = $code),+
        }

        impl $name {
            /// Every variant, in the order of the codes.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            /// The FMI Integer value.
            #[inline]
            pub const fn code(self) -> i32 {
                self as i32
            }
        }

        impl From<$name> for i32 {
            #[inline]
            fn from(x: $name) -> i32 {
                x.code()
            }
        }

        impl TryFrom<i32> for $name {
            type Error = UnknownCode;
            #[inline]
            fn try_from(value: i32) -> Result<$name, UnknownCode> {
                match value {
                    $($code => Ok($name::$variant),)+
                    _ => Err(UnknownCode { type_name: stringify!($name), value }),
                }
            }
        }

        impl PartialEq<$name> for i32 {
            #[inline]
            fn eq(&self, other: &$name) -> bool {
                *self == other.code()
            }
        }
    };
}

coded_enum! {
    /// Clutch C0 state (type [`CLUTCH_STATE`]).
    ClutchState { Open = 0, Slipping = 1, Locked = 2 }
}

coded_enum! {
    /// Synchronizer S0 position or command (type [`SYNC_STATE`]); the codes
    /// of the gears are their numbers.
    SyncState { Neutral = 0, Gear1 = 1, Gear2 = 2 }
}

coded_enum! {
    /// Engine state (type [`ENGINE_STATE`]).
    EngineState { Stopped = 0, Turning = 1, Running = 2 }
}

coded_enum! {
    /// The controllers' operating mode (type [`CONTROLLER_MODE`]; the
    /// transitions are the controller's `mode` module).
    Mode {
        Electric = 1,
        Trigger = 2,
        SpeedRegulation = 3,
        ClutchLock = 4,
        SyncEngage = 5,
        TorqueRedistribution = 6,
        Hybrid = 7,
        HybridToElectric = 8,
        Upshift = 9,
        Downshift = 10,
        Abort = 11,
        MeasurementLost = 12,
    }
}

impl Mode {
    /// True in the E-to-H stages 2..6.
    pub fn is_e2h(self) -> bool {
        matches!(
            self,
            Mode::Trigger | Mode::SpeedRegulation | Mode::ClutchLock | Mode::SyncEngage | Mode::TorqueRedistribution
        )
    }

    /// True for the FMI value of an E-to-H stage (2..6).
    pub fn is_e2h_code(code: i32) -> bool {
        Mode::try_from(code).is_ok_and(Mode::is_e2h)
    }
}

/// Highest speed of a drive cycle [km/h]: the drive-cycle readers refuse a
/// trace above it (eval) and the controllers' input `v_target` is
/// declared up to it.
pub const V_TARGET_MAX_KMH: f64 = 250.0;

/// The controller's operating mode (`mode` output).
pub static CONTROLLER_MODE: IntegerType = IntegerType {
    name: "ControllerMode",
    description:
        "operating mode: 1 electric drive; 2 E-to-H trigger and engine cranking; 3 engine speed regulation; 4 \
        clutch C0 locking and input-shaft synchronization; 5 synchronizer S0 engaging; 6 torque redistribution; 7 \
            hybrid drive; 8 hybrid to electric; 9 upshift 1-2 in hybrid; 10 downshift 2-1 in hybrid; 11 switch or \
                shift aborted (fuel cut, C0 open, S0 back to gear 1); 12 measurements lost (the TM drives on the \
                    driver's feedforward)",
    min: 1,
    max: 12,
    items: &[
        "electric",
        "trigger",
        "speedRegulation",
        "clutchLock",
        "syncEngage",
        "torqueRedistribution",
        "hybrid",
        "hybridToElectric",
        "upshift",
        "downshift",
        "abort",
        "measurementLost",
    ],
};

/// Clutch C0 state (plant `clutch_state`, controller `clutch_state_meas`).
pub static CLUTCH_STATE: IntegerType = IntegerType {
    name: "ClutchState",
    description: "clutch C0 state: 0 open, 1 slipping, 2 locked",
    min: 0,
    max: 2,
    items: &["open", "slipping", "locked"],
};

/// Synchronizer S0 state or command (`sync_state`, `sync_cmd`,
/// `sync_start`).
pub static SYNC_STATE: IntegerType = IntegerType {
    name: "SyncState",
    description: "synchronizer S0 position: 0 neutral, 1 gear 1, 2 gear 2",
    min: 0,
    max: 2,
    items: &["neutral", "gear1", "gear2"],
};

/// Engine state (plant `engine_state`, controller `engine_state_meas`).
pub static ENGINE_STATE: IntegerType = IntegerType {
    name: "EngineState",
    description: "engine state: 0 stopped, 1 turning without combustion, 2 running",
    min: 0,
    max: 2,
    items: &["stopped", "turning", "running"],
};

/// The signals the hybrid control unit receives over the bus: the plant's
/// `*_meas` outputs and the controllers' inputs of the same names (SI
/// units; the codes as above).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BusSignals {
    /// Vehicle speed from the wheel speed [m/s].
    pub v_veh: f64,
    /// Vehicle acceleration [m/s^2].
    pub a_veh: f64,
    /// Engine / clutch driving side speed [rad/s].
    pub w_eng: f64,
    /// AMT input shaft / clutch driven side speed [rad/s].
    pub w_in: f64,
    /// AMT output shaft speed [rad/s].
    pub w_out: f64,
    /// Clutch pressure [Pa].
    pub p_clutch: f64,
    /// Engine torque report of the ECU [N.m].
    pub t_eng: f64,
    /// ISG torque report of its MCU [N.m].
    pub t_isg: f64,
    /// TM torque report of its MCU [N.m].
    pub t_tm: f64,
    /// Clutch 0 open, 1 slipping, 2 locked.
    pub clutch_state: i32,
    /// Synchronizer 0 neutral, 1 gear 1, 2 gear 2.
    pub sync_state: i32,
    /// Engine 0 stopped, 1 turning without combustion, 2 running.
    pub engine_state: i32,
}

/// The FMI names of [`BusSignals`] (plant outputs, controller inputs), in
/// the order of the struct's fields.
pub const BUS_SIGNAL_NAMES: [&str; 12] = [
    "v_veh_meas",
    "a_veh_meas",
    "w_eng_meas",
    "w_in_meas",
    "w_out_meas",
    "p_clutch_meas",
    "T_eng_meas",
    "T_isg_meas",
    "T_tm_meas",
    "clutch_state_meas",
    "sync_state_meas",
    "engine_state_meas",
];

/// The commands the hybrid control unit sends to the actuators: the
/// controllers' outputs and the plant's inputs of the same names (SI units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Commands {
    /// Engine combustion torque request [N.m].
    pub t_eng_req: f64,
    /// Ignition / fuel enabled.
    pub ign_enable: bool,
    /// ISG torque request at its shaft [N.m].
    pub t_isg_req: f64,
    /// TM torque request at its shaft [N.m].
    pub t_tm_req: f64,
    /// Clutch C0 pressure command [Pa].
    pub p_clutch_cmd: f64,
    /// Synchronizer S0 command (a [`SyncState`] code).
    pub sync_cmd: i32,
    /// Friction brake torque request at the wheels [N.m], >= 0.
    pub t_brake_req: f64,
}

impl Default for Commands {
    /// Everything off, S0 in gear 1 (the state an FMU starts in).
    fn default() -> Self {
        Commands {
            t_eng_req: 0.0,
            ign_enable: false,
            t_isg_req: 0.0,
            t_tm_req: 0.0,
            p_clutch_cmd: 0.0,
            sync_cmd: SyncState::Gear1.code(),
            t_brake_req: 0.0,
        }
    }
}

/// The FMI names of [`Commands`] (controller outputs, plant inputs), in the
/// order of the struct's fields.
pub const COMMAND_NAMES: [&str; 7] =
    ["T_eng_req", "ign_enable", "T_isg_req", "T_tm_req", "p_clutch_cmd", "sync_cmd", "T_brake_req"];

#[cfg(test)]
mod tests {
    use super::*;

    /// Each enum's codes are the range of its IntegerType, and the type's
    /// description names every code.
    #[test]
    fn codes_match_the_integer_types() {
        fn check<E: Copy + Into<i32>>(all: &[E], t: &IntegerType) {
            let codes: Vec<i32> = all.iter().map(|&e| e.into()).collect();
            assert_eq!(codes, (t.min..=t.max).collect::<Vec<_>>(), "{}", t.name);
            for k in t.min..=t.max {
                assert!(t.description.contains(&format!(" {k} ")), "{}: code {k} is not described", t.name);
            }
        }
        check(ClutchState::ALL, &CLUTCH_STATE);
        check(SyncState::ALL, &SYNC_STATE);
        check(EngineState::ALL, &ENGINE_STATE);
        check(Mode::ALL, &CONTROLLER_MODE);
    }

    #[test]
    fn conversions_round_trip_and_reject_unknown_values() {
        for &m in Mode::ALL {
            assert_eq!(Mode::try_from(m.code()), Ok(m));
            assert!(m.code() == m);
        }
        assert_eq!(ClutchState::try_from(3), Err(UnknownCode { type_name: "ClutchState", value: 3 }));
        assert!(3 != ClutchState::Locked && 2 == ClutchState::Locked);
        assert!(Mode::is_e2h_code(2) && Mode::is_e2h_code(6) && !Mode::is_e2h_code(7) && !Mode::is_e2h_code(0));
    }
}
