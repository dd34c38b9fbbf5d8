//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4): which call is legal in
//! which state, as one table, in the way of the Reference FMUs.
//!
//! `StepInProgress` and `StepCanceled` exist in the table but are never entered: `fmi2DoStep`
//! always completes synchronously (`canRunAsynchronuously = false`), so it never returns
//! `fmi2Pending`. `StepFailed` is entered only through `fmi2Discard`, which this FMU does not
//! return from `fmi2DoStep` either; the columns are kept so the table reads like the standard's.

use serde::{Deserialize, Serialize};

/// The states of an instance (after `fmi2Instantiate`, before `fmi2FreeInstance`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl MachineState {
    pub const ALL: [MachineState; 9] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::StepInProgress,
        MachineState::StepFailed,
        MachineState::StepCanceled,
        MachineState::Terminated,
        MachineState::Error,
        MachineState::Fatal,
    ];

    fn bit(self) -> u16 {
        1 << (self as u16)
    }

    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "instantiated",
            MachineState::InitializationMode => "initializationMode",
            MachineState::StepComplete => "stepComplete",
            MachineState::StepInProgress => "stepInProgress",
            MachineState::StepFailed => "stepFailed",
            MachineState::StepCanceled => "stepCanceled",
            MachineState::Terminated => "terminated",
            MachineState::Error => "error",
            MachineState::Fatal => "fatal",
        }
    }
}

/// Every function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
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

use MachineState::*;

const fn mask(states: &[MachineState]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= 1 << (states[i] as u16);
        i += 1;
    }
    m
}

/// All states but `fatal` (and the implicit start/end state, which has no instance).
const LIVE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where an instance can be reset and its FMU state handled (and, in the standard's table,
/// freed: `fmi2FreeInstance` frees in every state, `fatal` included, so nothing leaks).
const SETTLED: u16 =
    mask(&[Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
/// Where values can be read.
const READABLE: u16 = mask(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
/// Where a status can be inquired.
const STATUS: u16 = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);

impl Call {
    /// The standard's name of the function.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the call is legal: the table.
    fn allowed(self) -> u16 {
        match self {
            Call::SetDebugLogging => LIVE,
            Call::Reset => SETTLED,
            Call::SetupExperiment | Call::EnterInitializationMode => mask(&[Instantiated]),
            Call::ExitInitializationMode => mask(&[InitializationMode]),
            Call::Terminate => mask(&[StepComplete, StepFailed]),
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => READABLE,
            // Which variable may be set in which of these states is checked per variable.
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            Call::GetFMUstate
            | Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => SETTLED,
            Call::GetDirectionalDerivative => READABLE,
            Call::SetRealInputDerivatives => mask(&[Instantiated, InitializationMode, StepComplete]),
            Call::GetRealOutputDerivatives => mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]),
            Call::DoStep => mask(&[StepComplete]),
            Call::CancelStep => mask(&[StepInProgress]),
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STATUS,
        }
    }

    /// Whether the call is legal in `state`.
    pub fn legal_in(self, state: MachineState) -> bool {
        self.allowed() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_is_legal_in_fatal() {
        for call in [Call::DoStep, Call::GetReal, Call::Reset, Call::SetFMUstate, Call::SetDebugLogging] {
            assert!(!call.legal_in(Fatal), "{} legal in fatal", call.name());
        }
    }

    #[test]
    fn table_rows_match_the_standard() {
        let legal =
            |c: Call| -> Vec<&str> { MachineState::ALL.iter().filter(|s| c.legal_in(**s)).map(|s| s.name()).collect() };
        assert_eq!(legal(Call::DoStep), ["stepComplete"]);
        assert_eq!(legal(Call::ExitInitializationMode), ["initializationMode"]);
        assert_eq!(legal(Call::SetupExperiment), ["instantiated"]);
        assert_eq!(legal(Call::Terminate), ["stepComplete", "stepFailed"]);
        assert_eq!(legal(Call::SetReal), ["instantiated", "initializationMode", "stepComplete"]);
        assert_eq!(
            legal(Call::GetReal),
            ["initializationMode", "stepComplete", "stepFailed", "stepCanceled", "terminated", "error"]
        );
        assert_eq!(
            legal(Call::SetFMUstate),
            ["instantiated", "initializationMode", "stepComplete", "stepFailed", "stepCanceled", "terminated", "error"]
        );
        assert_eq!(legal(Call::GetStatus), ["stepComplete", "stepInProgress", "stepFailed", "terminated"]);
        assert_eq!(legal(Call::CancelStep), ["stepInProgress"]);
    }
}
