//! The Integer codes of the interface between the plant and the
//! controllers (docs/interface.md), declared once here as typed Integers
//! ([`IntegerType`]) so that both FMUs write the same TypeDefinitions and
//! a master sees one meaning per code.

use crate::variables::IntegerType;

/// Clutch C0 state (plant `clutch_state`, controller `clutch_state_meas`).
pub static CLUTCH_STATE: IntegerType = IntegerType { name: "ClutchState", description: "clutch C0 state: 0 open, 1 slipping, 2 locked", min: 0, max: 2 };

/// Synchronizer S0 state or command (`sync_state`, `sync_cmd`,
/// `sync_start`).
pub static SYNC_STATE: IntegerType = IntegerType { name: "SyncState", description: "synchronizer S0 position: 0 neutral, 1 gear 1, 2 gear 2", min: 0, max: 2 };

/// Engine state (plant `engine_state`, controller `engine_state_meas`).
pub static ENGINE_STATE: IntegerType =
    IntegerType { name: "EngineState", description: "engine state: 0 stopped, 1 turning without combustion, 2 running", min: 0, max: 2 };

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
