//! The FMI 2.0 Co-Simulation call sequence (standard section 4.2.4) as a
//! table of state masks, one per function.
//!
//! The state "start and end" of the standard (no instance) is implicit: the
//! functions that need no component (`fmi2GetTypesPlatform`,
//! `fmi2GetVersion`, `fmi2Instantiate`) are not checked. `stepInProgress`,
//! `stepFailed` and `stepCanceled` never occur: `fmi2DoStep` is
//! synchronous and never returns `fmi2Pending` or `fmi2Discard`.

use serde::{Deserialize, Serialize};
use std::fmt;

/// State of an instance in the Co-Simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// Reached after the model reported an error; only inspection, FMU
    /// state handling, Reset and FreeInstance are allowed.
    Error,
    /// Reached after an internal error (a caught panic); only
    /// FreeInstance is allowed.
    Fatal,
}

impl State {
    #[inline]
    pub const fn bit(self) -> u8 {
        match self {
            State::Instantiated => 1 << 0,
            State::InitializationMode => 1 << 1,
            State::StepComplete => 1 << 2,
            State::Terminated => 1 << 3,
            State::Error => 1 << 4,
            State::Fatal => 1 << 5,
        }
    }

    pub const ALL: [State; 6] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

const INST: u8 = State::Instantiated.bit();
const INIT: u8 = State::InitializationMode.bit();
const STEP: u8 = State::StepComplete.bit();
const TERM: u8 = State::Terminated.bit();
const ERR: u8 = State::Error.bit();
const FATAL: u8 = State::Fatal.bit();
const NOT_FATAL: u8 = INST | INIT | STEP | TERM | ERR;

/// Every function of the FMI 2.0 Co-Simulation interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiFn {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl FmiFn {
    /// All 34 functions, in the order of the standard's header.
    pub const ALL: [FmiFn; 34] = [
        FmiFn::GetTypesPlatform,
        FmiFn::GetVersion,
        FmiFn::SetDebugLogging,
        FmiFn::Instantiate,
        FmiFn::FreeInstance,
        FmiFn::SetupExperiment,
        FmiFn::EnterInitializationMode,
        FmiFn::ExitInitializationMode,
        FmiFn::Terminate,
        FmiFn::Reset,
        FmiFn::GetReal,
        FmiFn::GetInteger,
        FmiFn::GetBoolean,
        FmiFn::GetString,
        FmiFn::SetReal,
        FmiFn::SetInteger,
        FmiFn::SetBoolean,
        FmiFn::SetString,
        FmiFn::GetFMUstate,
        FmiFn::SetFMUstate,
        FmiFn::FreeFMUstate,
        FmiFn::SerializedFMUstateSize,
        FmiFn::SerializeFMUstate,
        FmiFn::DeSerializeFMUstate,
        FmiFn::GetDirectionalDerivative,
        FmiFn::SetRealInputDerivatives,
        FmiFn::GetRealOutputDerivatives,
        FmiFn::DoStep,
        FmiFn::CancelStep,
        FmiFn::GetStatus,
        FmiFn::GetRealStatus,
        FmiFn::GetIntegerStatus,
        FmiFn::GetBooleanStatus,
        FmiFn::GetStringStatus,
    ];

    /// The C name, e.g. "fmi2DoStep".
    pub const fn name(self) -> &'static str {
        match self {
            FmiFn::GetTypesPlatform => "fmi2GetTypesPlatform",
            FmiFn::GetVersion => "fmi2GetVersion",
            FmiFn::SetDebugLogging => "fmi2SetDebugLogging",
            FmiFn::Instantiate => "fmi2Instantiate",
            FmiFn::FreeInstance => "fmi2FreeInstance",
            FmiFn::SetupExperiment => "fmi2SetupExperiment",
            FmiFn::EnterInitializationMode => "fmi2EnterInitializationMode",
            FmiFn::ExitInitializationMode => "fmi2ExitInitializationMode",
            FmiFn::Terminate => "fmi2Terminate",
            FmiFn::Reset => "fmi2Reset",
            FmiFn::GetReal => "fmi2GetReal",
            FmiFn::GetInteger => "fmi2GetInteger",
            FmiFn::GetBoolean => "fmi2GetBoolean",
            FmiFn::GetString => "fmi2GetString",
            FmiFn::SetReal => "fmi2SetReal",
            FmiFn::SetInteger => "fmi2SetInteger",
            FmiFn::SetBoolean => "fmi2SetBoolean",
            FmiFn::SetString => "fmi2SetString",
            FmiFn::GetFMUstate => "fmi2GetFMUstate",
            FmiFn::SetFMUstate => "fmi2SetFMUstate",
            FmiFn::FreeFMUstate => "fmi2FreeFMUstate",
            FmiFn::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            FmiFn::SerializeFMUstate => "fmi2SerializeFMUstate",
            FmiFn::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            FmiFn::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            FmiFn::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            FmiFn::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            FmiFn::DoStep => "fmi2DoStep",
            FmiFn::CancelStep => "fmi2CancelStep",
            FmiFn::GetStatus => "fmi2GetStatus",
            FmiFn::GetRealStatus => "fmi2GetRealStatus",
            FmiFn::GetIntegerStatus => "fmi2GetIntegerStatus",
            FmiFn::GetBooleanStatus => "fmi2GetBooleanStatus",
            FmiFn::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The name of the FMI 3.0 Co-Simulation function that does what `self`
    /// does (the layer's FMI 3.0 interface shares the call-sequence masks):
    /// "fmi3GetFloat64" for GetReal, "fmi3GetFMUState" for GetFMUstate, ...;
    /// the functions FMI 3.0 does not have keep a name saying so.
    pub const fn name3(self) -> &'static str {
        match self {
            FmiFn::GetTypesPlatform => "fmi3GetVersion",
            FmiFn::GetVersion => "fmi3GetVersion",
            FmiFn::SetDebugLogging => "fmi3SetDebugLogging",
            FmiFn::Instantiate => "fmi3InstantiateCoSimulation",
            FmiFn::FreeInstance => "fmi3FreeInstance",
            FmiFn::SetupExperiment | FmiFn::EnterInitializationMode => "fmi3EnterInitializationMode",
            FmiFn::ExitInitializationMode => "fmi3ExitInitializationMode",
            FmiFn::Terminate => "fmi3Terminate",
            FmiFn::Reset => "fmi3Reset",
            FmiFn::GetReal => "fmi3GetFloat64",
            FmiFn::GetInteger => "fmi3GetInt32",
            FmiFn::GetBoolean => "fmi3GetBoolean",
            FmiFn::GetString => "fmi3GetString",
            FmiFn::SetReal => "fmi3SetFloat64",
            FmiFn::SetInteger => "fmi3SetInt32",
            FmiFn::SetBoolean => "fmi3SetBoolean",
            FmiFn::SetString => "fmi3SetString",
            FmiFn::GetFMUstate => "fmi3GetFMUState",
            FmiFn::SetFMUstate => "fmi3SetFMUState",
            FmiFn::FreeFMUstate => "fmi3FreeFMUState",
            FmiFn::SerializedFMUstateSize => "fmi3SerializedFMUStateSize",
            FmiFn::SerializeFMUstate => "fmi3SerializeFMUState",
            FmiFn::DeSerializeFMUstate => "fmi3DeserializeFMUState",
            FmiFn::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            FmiFn::SetRealInputDerivatives => "(no FMI 3.0 function: SetRealInputDerivatives)",
            FmiFn::GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
            FmiFn::DoStep => "fmi3DoStep",
            FmiFn::CancelStep => "(no FMI 3.0 function: CancelStep)",
            FmiFn::GetStatus
            | FmiFn::GetRealStatus
            | FmiFn::GetIntegerStatus
            | FmiFn::GetBooleanStatus
            | FmiFn::GetStringStatus => "(no FMI 3.0 function: Get*Status)",
        }
    }

    /// States in which the function may be called (bit set of
    /// [`State::bit`]).
    ///
    /// Deviations from the standard's table, both on the side of not
    /// leaking memory: `fmi2FreeInstance` and `fmi2FreeFMUstate` are also
    /// accepted in `Fatal`.
    #[inline]
    pub const fn mask(self) -> u8 {
        match self {
            // No component: always callable.
            FmiFn::GetTypesPlatform | FmiFn::GetVersion | FmiFn::Instantiate => NOT_FATAL | FATAL,
            FmiFn::SetDebugLogging => NOT_FATAL,
            FmiFn::FreeInstance => NOT_FATAL | FATAL,
            FmiFn::SetupExperiment => INST,
            FmiFn::EnterInitializationMode => INST,
            FmiFn::ExitInitializationMode => INIT,
            FmiFn::Terminate => STEP,
            FmiFn::Reset => NOT_FATAL,
            FmiFn::GetReal | FmiFn::GetInteger | FmiFn::GetBoolean | FmiFn::GetString => INIT | STEP | TERM | ERR,
            FmiFn::SetReal | FmiFn::SetInteger | FmiFn::SetBoolean | FmiFn::SetString => INST | INIT | STEP,
            FmiFn::GetFMUstate
            | FmiFn::SetFMUstate
            | FmiFn::SerializedFMUstateSize
            | FmiFn::SerializeFMUstate
            | FmiFn::DeSerializeFMUstate => NOT_FATAL,
            FmiFn::FreeFMUstate => NOT_FATAL | FATAL,
            FmiFn::GetDirectionalDerivative => INIT | STEP | TERM | ERR,
            FmiFn::SetRealInputDerivatives => INST | INIT | STEP,
            FmiFn::GetRealOutputDerivatives => STEP | TERM | ERR,
            FmiFn::DoStep => STEP,
            // Only in stepInProgress, which never occurs.
            FmiFn::CancelStep => 0,
            FmiFn::GetStatus
            | FmiFn::GetRealStatus
            | FmiFn::GetIntegerStatus
            | FmiFn::GetBooleanStatus
            | FmiFn::GetStringStatus => STEP | TERM,
        }
    }

    #[inline]
    pub const fn allowed_in(self, s: State) -> bool {
        self.mask() & s.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_prefixed() {
        let mut names: Vec<&str> = FmiFn::ALL.iter().map(|f| f.name()).collect();
        assert!(names.iter().all(|n| n.starts_with("fmi2")));
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 34);
    }

    #[test]
    fn nominal_cosimulation_sequence_is_allowed() {
        use FmiFn::*;
        use State::*;
        let seq = [
            (SetDebugLogging, Instantiated),
            (SetReal, Instantiated),
            (SetupExperiment, Instantiated),
            (EnterInitializationMode, Instantiated),
            (SetReal, InitializationMode),
            (GetReal, InitializationMode),
            (ExitInitializationMode, InitializationMode),
            (SetReal, StepComplete),
            (DoStep, StepComplete),
            (GetReal, StepComplete),
            (GetFMUstate, StepComplete),
            (SetFMUstate, StepComplete),
            (GetRealStatus, StepComplete),
            (Terminate, StepComplete),
            (GetReal, Terminated),
            (Reset, Terminated),
            (FreeInstance, Terminated),
        ];
        for (f, s) in seq {
            assert!(f.allowed_in(s), "{} must be allowed in {s}", f.name());
        }
    }

    #[test]
    fn illegal_calls_are_refused() {
        use FmiFn::*;
        use State::*;
        let refused = [
            (DoStep, Instantiated),
            (DoStep, InitializationMode),
            (DoStep, Terminated),
            (DoStep, Error),
            (GetReal, Instantiated),
            (SetReal, Terminated),
            (SetReal, Error),
            (SetInteger, Error),
            (SetupExperiment, InitializationMode),
            (SetupExperiment, StepComplete),
            (EnterInitializationMode, StepComplete),
            (ExitInitializationMode, Instantiated),
            (ExitInitializationMode, StepComplete),
            (Terminate, Instantiated),
            (Terminate, Terminated),
            (Terminate, Error),
            (GetStatus, Instantiated),
            (GetRealStatus, Error),
            (CancelStep, StepComplete),
        ];
        for (f, s) in refused {
            assert!(!f.allowed_in(s), "{} must be refused in {s}", f.name());
        }
    }

    #[test]
    fn error_state_allows_only_inspection_and_recovery() {
        let allowed: Vec<&str> = FmiFn::ALL.iter().filter(|f| f.allowed_in(State::Error)).map(|f| f.name()).collect();
        let expected = [
            "fmi2GetTypesPlatform",
            "fmi2GetVersion",
            "fmi2SetDebugLogging",
            "fmi2Instantiate",
            "fmi2FreeInstance",
            "fmi2Reset",
            "fmi2GetReal",
            "fmi2GetInteger",
            "fmi2GetBoolean",
            "fmi2GetString",
            "fmi2GetFMUstate",
            "fmi2SetFMUstate",
            "fmi2FreeFMUstate",
            "fmi2SerializedFMUstateSize",
            "fmi2SerializeFMUstate",
            "fmi2DeSerializeFMUstate",
            "fmi2GetDirectionalDerivative",
            "fmi2GetRealOutputDerivatives",
        ];
        assert_eq!(allowed, expected);
    }

    #[test]
    fn fatal_state_allows_only_freeing() {
        let allowed: Vec<FmiFn> = FmiFn::ALL
            .iter()
            .copied()
            .filter(|f| f.allowed_in(State::Fatal))
            .filter(|f| !matches!(f, FmiFn::GetTypesPlatform | FmiFn::GetVersion | FmiFn::Instantiate))
            .collect();
        assert_eq!(allowed, [FmiFn::FreeInstance, FmiFn::FreeFMUstate]);
    }

    #[test]
    fn every_state_has_a_way_out() {
        for s in State::ALL {
            assert!(FmiFn::FreeInstance.allowed_in(s), "FreeInstance in {s}");
            if s != State::Fatal {
                assert!(FmiFn::Reset.allowed_in(s), "Reset in {s}");
            }
        }
    }

    #[test]
    fn setting_is_never_allowed_where_getting_is_not_meaningful() {
        for s in [State::Terminated, State::Error, State::Fatal] {
            for f in [FmiFn::SetReal, FmiFn::SetInteger, FmiFn::SetBoolean, FmiFn::SetString] {
                assert!(!f.allowed_in(s));
            }
        }
    }
}
