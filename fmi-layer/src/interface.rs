//! The Integer codes of the interface between the plant and the
//! controllers (docs/interface.md), declared once here as typed Integers
//! ([`IntegerType`]) so that both FMUs write the same TypeDefinitions and
//! a master sees one meaning per code.

use crate::variables::IntegerType;

/// Clutch C0 state (plant `clutch_state`, controller `clutch_state_meas`).
pub static CLUTCH_STATE: IntegerType =
    IntegerType { name: "ClutchState", description: "clutch C0 state: 0 open, 1 slipping, 2 locked", min: 0, max: 2 };

/// Synchronizer S0 state or command (`sync_state`, `sync_cmd`,
/// `sync_start`).
pub static SYNC_STATE: IntegerType =
    IntegerType { name: "SyncState", description: "synchronizer S0 position: 0 neutral, 1 gear 1, 2 gear 2", min: 0, max: 2 };

/// Engine state (plant `engine_state`, controller `engine_state_meas`).
pub static ENGINE_STATE: IntegerType = IntegerType {
    name: "EngineState",
    description: "engine state: 0 stopped, 1 turning without combustion, 2 running",
    min: 0,
    max: 2,
};
