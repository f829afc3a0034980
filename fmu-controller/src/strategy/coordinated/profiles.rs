//! Profiles of the coordinated strategy, as SSP parameter-value files the
//! packaging tool writes beside the FMU (`DhtCoordinatedController-paper.ssv`,
//! `DhtCoordinatedController-default.ssv`):
//!
//! - `paper`: the paper's sequence and settings as its Section 3.4 and
//!   Figure 14 give them: classical ADRC (no loop-delay compensation), TD
//!   filter factor h0 = 6 Ts, no engine assist in the synchronization, the
//!   input shaft held at the speed the paper regulates the engine to
//!   (about 1034 r/min) while cranking, the engine's torque raised only
//!   once S0 is in (stage 6);
//! - `default` (the shipped defaults): our extensions, each a parameter:
//!   the observer compensates a 30 ms loop delay (`adrc_t_delay`), h0 = 3 Ts
//!   (a shorter synchronization tail), the engine assists the ISG once C0 is
//!   locked (`eng_sync_assist`), the input shaft led 300 r/min above the
//!   engine's speed while cranking, at most 800 r/min (`dn_crank_lead`,
//!   less slip work), the engine's torque rising while S0 engages
//!   (`eng_engage_preload`, a shorter stage 6).
//!
//! Both profiles share everything else (the driver, the split, the engine
//! model of the TM fill, the backlash crossing, the damping switch, which
//! the baseline has too).

use crate::fmu::coordinated_parameters;
use crate::CoordinatedController;
pub use fmi_layer::presets::{ParamValue, Preset};

/// Name of the paper's profile; its values are the `.preset(PAPER, ..)` of
/// the parameter rows (adrc.rs, mod.rs).
pub const PAPER: &str = "DhtCoordinatedController-paper";
/// Name of the shipped defaults as a profile.
pub const DEFAULT: &str = "DhtCoordinatedController-default";

/// The parameters that tell the two profiles apart: those with a value in
/// the paper's profile, in the order of the variable table.
pub fn profile_names() -> Vec<&'static str> {
    coordinated_parameters().into_iter().filter(|d| d.in_presets).map(|d| d.variable.name).collect()
}

/// The coordinated controller with the `paper` profile.
pub fn paper() -> CoordinatedController {
    let mut c = CoordinatedController::default();
    for d in coordinated_parameters() {
        d.apply(&mut c, PAPER);
    }
    c
}

/// Both profiles, `paper` first.
pub fn profiles() -> Vec<Preset> {
    let names = &profile_names();
    vec![
        Preset {
            name: PAPER,
            description: "the paper's coordinated switch as written: classical ADRC, h0 = 6 Ts, no engine assist, \
                input shaft held at about 1034 r/min while cranking, engine torque raised once S0 is in",
            values: fmi_layer::presets::values_of(&paper(), names),
        },
        Preset {
            name: DEFAULT,
            description: "the shipped defaults: ADRC observer compensating a 30 ms loop delay, h0 = 3 Ts, \
                engine-assisted synchronization, input shaft led 300 r/min above the engine (at most 800 r/min) \
                while cranking, engine torque rising while S0 engages",
            values: fmi_layer::presets::values_of(&CoordinatedController::default(), names),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_layer::FmuModel;

    #[test]
    fn profiles_differ_and_validate() {
        let p = profiles();
        assert_eq!(p.len(), 2);
        assert_ne!(p[0].values, p[1].values);
        let mut c = paper();
        assert!(c.init(&mut fmi_layer::NoLog).is_ok());
        assert!(CoordinatedController::variables().iter().any(|v| v.name == "adrc_t_delay"));
    }
}
