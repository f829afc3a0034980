//! The two E-to-H strategies, each the part of the control unit that the
//! paper defines for it (everything else, in the crate's other modules, is
//! shared by both: the fairness rule of docs/design.md):
//!
//! - [`coordinated`]: the paper's coordinated switch, with its own parts
//!   (the ADRC on the ISG, the adaptive fuzzy PI on the engine) and its
//!   parameter profiles;
//! - [`baseline`]: the paper's "traditional" switch.

pub mod baseline;
pub mod coordinated;
