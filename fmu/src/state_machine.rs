//! Which call is legal in which state, per interface and version, as one table of bitmasks:
//! FMI 2.0.4 Co-Simulation (section 4.2.4) and Model Exchange (section 3.2.3), FMI 3.0.2
//! Co-Simulation and Model Exchange (the "Allowed Function Calls" of each state, sections 2.3,
//! 3.2 and 4.2).
//!
//! The states are those of all four machines together. FMI 3.0 has no `error` state: a call that
//! returns fmi3Error puts the instance into Terminated ([`Interface::on_error`]). Some states exist
//! in a table but are never entered: `stepInProgress` and `stepCanceled` (fmi2DoStep completes
//! synchronously), `stepFailed` (entered through fmi2Discard, never returned from fmi2DoStep).

use serde::{Deserialize, Serialize};

/// The standard's version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Version {
    Fmi2,
    Fmi3,
}

/// What an instance was instantiated as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interface {
    Fmi2Cs,
    Fmi2Me,
    Fmi3Cs,
    Fmi3Me,
}

impl Interface {
    pub const ALL: [Interface; 4] = [Interface::Fmi2Cs, Interface::Fmi2Me, Interface::Fmi3Cs, Interface::Fmi3Me];

    pub fn version(self) -> Version {
        match self {
            Interface::Fmi2Cs | Interface::Fmi2Me => Version::Fmi2,
            Interface::Fmi3Cs | Interface::Fmi3Me => Version::Fmi3,
        }
    }

    pub fn model_exchange(self) -> bool {
        matches!(self, Interface::Fmi2Me | Interface::Fmi3Me)
    }

    pub fn name(self) -> &'static str {
        match self {
            Interface::Fmi2Cs => "FMI 2.0 Co-Simulation",
            Interface::Fmi2Me => "FMI 2.0 Model Exchange",
            Interface::Fmi3Cs => "FMI 3.0 Co-Simulation",
            Interface::Fmi3Me => "FMI 3.0 Model Exchange",
        }
    }

    /// The state after fmi2ExitInitializationMode / fmi3ExitInitializationMode.
    pub fn initialized(self) -> MachineState {
        if self.model_exchange() { MachineState::EventMode } else { MachineState::StepComplete }
    }

    /// The state a call that fails with an error leaves the instance in.
    pub fn on_error(self) -> MachineState {
        match self.version() {
            Version::Fmi2 => MachineState::Error,
            Version::Fmi3 => MachineState::Terminated,
        }
    }
}

/// The states of an instance (after instantiation, before it is freed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    /// FMI 2.0 `stepComplete`, FMI 3.0 Step Mode.
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl MachineState {
    pub const ALL: [MachineState; 11] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::EventMode,
        MachineState::ContinuousTimeMode,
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

    /// The standard's name of the state.
    pub fn name(self, v: Version) -> &'static str {
        use MachineState::*;
        match (self, v) {
            (Instantiated, Version::Fmi2) => "instantiated",
            (InitializationMode, Version::Fmi2) => "initializationMode",
            (EventMode, Version::Fmi2) => "eventMode",
            (ContinuousTimeMode, Version::Fmi2) => "continuousTimeMode",
            (StepComplete, Version::Fmi2) => "stepComplete",
            (Terminated, Version::Fmi2) => "terminated",
            (Instantiated, Version::Fmi3) => "Instantiated",
            (InitializationMode, Version::Fmi3) => "Initialization Mode",
            (EventMode, Version::Fmi3) => "Event Mode",
            (ContinuousTimeMode, Version::Fmi3) => "Continuous-Time Mode",
            (StepComplete, Version::Fmi3) => "Step Mode",
            (Terminated, Version::Fmi3) => "Terminated",
            (StepInProgress, _) => "stepInProgress",
            (StepFailed, _) => "stepFailed",
            (StepCanceled, _) => "stepCanceled",
            (Error, _) => "error",
            (Fatal, _) => "fatal",
        }
    }
}

/// The type family of a get or set call: FMI 2.0's four, FMI 3.0's by width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    Float64,
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    /// FMI 2.0 Integer (and Enumeration), FMI 3.0 Int32.
    Int32,
    UInt32,
    /// FMI 3.0 Int64 (and Enumeration).
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Access {
    /// The suffix of the function name: `Real` or `Float64`, `Integer` or `Int32`, ….
    pub fn name(self, v: Version) -> &'static str {
        match (self, v) {
            (Access::Float64, Version::Fmi2) => "Real",
            (Access::Int32, Version::Fmi2) => "Integer",
            (Access::Float64, _) => "Float64",
            (Access::Float32, _) => "Float32",
            (Access::Int8, _) => "Int8",
            (Access::UInt8, _) => "UInt8",
            (Access::Int16, _) => "Int16",
            (Access::UInt16, _) => "UInt16",
            (Access::Int32, _) => "Int32",
            (Access::UInt32, _) => "UInt32",
            (Access::Int64, _) => "Int64",
            (Access::UInt64, _) => "UInt64",
            (Access::Boolean, _) => "Boolean",
            (Access::String, _) => "String",
            (Access::Binary, _) => "Binary",
            (Access::Clock, _) => "Clock",
        }
    }
}

/// Every function that takes an instance, in both versions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    Get(Access),
    Set(Access),
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    EnterConfigurationMode,
    ExitConfigurationMode,
    /// The clock functions of FMI 3.0 (the FMU has no clocks), by name.
    ClockFunction(&'static str),
    EvaluateDiscreteStates,
    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates.
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    /// fmi2GetDerivatives, fmi3GetContinuousStateDerivatives.
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives, fmi3GetOutputDerivatives.
    GetOutputDerivatives,
    EnterStepMode,
    DoStep,
    CancelStep,
    /// fmi2GetStatus and its typed variants, by name.
    GetStatus(&'static str),
    ActivateModelPartition,
}

use MachineState::*;

const fn mask(states: &[MachineState]) -> u16 {
    let (mut m, mut i) = (0, 0);
    while i < states.len() {
        m |= 1 << (states[i] as u16);
        i += 1;
    }
    m
}

/// FMI 2.0 Co-Simulation (FMI 2.0.4 section 4.2.4).
mod cs2 {
    use super::*;
    pub const SETTLED: u16 =
        mask(&[Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
    pub const LIVE: u16 = SETTLED | mask(&[StepInProgress]);
    pub const READABLE: u16 = mask(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
    pub const SETTABLE: u16 = mask(&[Instantiated, InitializationMode, StepComplete]);
    pub const STATUS: u16 = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);
}

/// FMI 2.0 Model Exchange (FMI 2.0.4 section 3.2.3).
mod me2 {
    use super::*;
    pub const LIVE: u16 = mask(&[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]);
    pub const READABLE: u16 = mask(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]);
    pub const RUNNING: u16 = mask(&[EventMode, ContinuousTimeMode]);
}

/// FMI 3.0: the states an initialized instance runs in (Event Mode and Continuous-Time Mode for
/// Model Exchange, Event Mode and Step Mode for Co-Simulation), the super state FMU State
/// Settable (every state but fatal) and the states' own lists.
mod v3 {
    use super::*;
    pub const fn running(me: bool) -> u16 {
        if me { mask(&[EventMode, ContinuousTimeMode]) } else { mask(&[EventMode, StepComplete]) }
    }
    pub const fn settable_state(me: bool) -> u16 {
        mask(&[Instantiated, InitializationMode, Terminated]) | running(me)
    }
    pub const fn get(me: bool) -> u16 {
        settable_state(me)
    }
    pub const fn set(me: bool) -> u16 {
        mask(&[Instantiated, InitializationMode]) | running(me)
    }
    pub const fn partials(me: bool) -> u16 {
        mask(&[InitializationMode, Terminated]) | running(me)
    }
    pub const ME_EVALUATE: u16 = mask(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated]);
}

impl Call {
    /// The standard's name of the function in version `v`.
    pub fn name(self, v: Version) -> String {
        let two = v == Version::Fmi2;
        let p = if two { "fmi2" } else { "fmi3" };
        // The FMU state functions: FMI 2.0 writes `FMUstate` (and `DeSerialize`).
        let state = |verb: &str, tail: &str| format!("{p}{verb}{}{tail}", if two { "FMUstate" } else { "FMUState" });
        let s = match self {
            Call::Get(a) => return format!("{p}Get{}", a.name(v)),
            Call::Set(a) => return format!("{p}Set{}", a.name(v)),
            Call::ClockFunction(n) | Call::GetStatus(n) => return n.to_string(),
            Call::GetFMUState => return state("Get", ""),
            Call::SetFMUState => return state("Set", ""),
            Call::FreeFMUState => return state("Free", ""),
            Call::SerializedFMUStateSize => return state("Serialized", "Size"),
            Call::SerializeFMUState => return state("Serialize", ""),
            Call::DeserializeFMUState => return state(if two { "DeSerialize" } else { "Deserialize" }, ""),
            Call::SetDebugLogging => "SetDebugLogging",
            Call::SetupExperiment => "SetupExperiment",
            Call::EnterInitializationMode => "EnterInitializationMode",
            Call::ExitInitializationMode => "ExitInitializationMode",
            Call::EnterEventMode => "EnterEventMode",
            Call::Terminate => "Terminate",
            Call::Reset => "Reset",
            Call::GetDirectionalDerivative => "GetDirectionalDerivative",
            Call::GetAdjointDerivative => "GetAdjointDerivative",
            Call::GetNumberOfVariableDependencies => "GetNumberOfVariableDependencies",
            Call::GetVariableDependencies => "GetVariableDependencies",
            Call::EnterConfigurationMode => "EnterConfigurationMode",
            Call::ExitConfigurationMode => "ExitConfigurationMode",
            Call::EvaluateDiscreteStates => "EvaluateDiscreteStates",
            Call::NewDiscreteStates if two => "NewDiscreteStates",
            Call::NewDiscreteStates => "UpdateDiscreteStates",
            Call::EnterContinuousTimeMode => "EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "CompletedIntegratorStep",
            Call::SetTime => "SetTime",
            Call::SetContinuousStates => "SetContinuousStates",
            Call::GetDerivatives if two => "GetDerivatives",
            Call::GetDerivatives => "GetContinuousStateDerivatives",
            Call::GetEventIndicators => "GetEventIndicators",
            Call::GetContinuousStates => "GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "GetNominalsOfContinuousStates",
            Call::GetNumberOfEventIndicators => "GetNumberOfEventIndicators",
            Call::GetNumberOfContinuousStates => "GetNumberOfContinuousStates",
            Call::SetRealInputDerivatives => "SetRealInputDerivatives",
            Call::GetOutputDerivatives if two => "GetRealOutputDerivatives",
            Call::GetOutputDerivatives => "GetOutputDerivatives",
            Call::EnterStepMode => "EnterStepMode",
            Call::DoStep => "DoStep",
            Call::CancelStep => "CancelStep",
            Call::ActivateModelPartition => "ActivateModelPartition",
        };
        format!("{p}{s}")
    }

    /// The states in which the call is legal for interface `i`: the table.
    #[inline(always)]
    fn allowed(self, i: Interface) -> u16 {
        match i {
            Interface::Fmi2Cs => self.allowed_cs2(),
            Interface::Fmi2Me => self.allowed_me2(),
            Interface::Fmi3Cs | Interface::Fmi3Me => self.allowed_3(i.model_exchange()),
        }
    }

    #[inline(always)]
    fn allowed_cs2(self) -> u16 {
        use cs2::*;
        match self {
            Call::SetDebugLogging => LIVE,
            Call::Reset => SETTLED,
            Call::SetupExperiment | Call::EnterInitializationMode => mask(&[Instantiated]),
            Call::ExitInitializationMode => mask(&[InitializationMode]),
            Call::Terminate => mask(&[StepComplete, StepFailed]),
            Call::Get(Access::Float64 | Access::Int32 | Access::Boolean | Access::String) => READABLE,
            // Which variable may be set in which of these states is checked per variable.
            Call::Set(Access::Float64 | Access::Int32 | Access::Boolean | Access::String) => SETTABLE,
            Call::GetFMUState
            | Call::SetFMUState
            | Call::FreeFMUState
            | Call::SerializedFMUStateSize
            | Call::SerializeFMUState
            | Call::DeserializeFMUState => SETTLED,
            Call::GetDirectionalDerivative => READABLE,
            Call::SetRealInputDerivatives => SETTABLE,
            Call::GetOutputDerivatives => mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]),
            Call::DoStep => mask(&[StepComplete]),
            Call::CancelStep => mask(&[StepInProgress]),
            Call::GetStatus(_) => STATUS,
            _ => 0,
        }
    }

    #[inline(always)]
    fn allowed_me2(self) -> u16 {
        use me2::*;
        match self {
            Call::SetDebugLogging | Call::Reset => LIVE,
            Call::SetupExperiment | Call::EnterInitializationMode => mask(&[Instantiated]),
            Call::ExitInitializationMode => mask(&[InitializationMode]),
            Call::Terminate => RUNNING,
            Call::Get(Access::Float64 | Access::Int32 | Access::Boolean | Access::String) => READABLE,
            // Real: also continuous inputs (and states) in continuousTimeMode.
            Call::Set(Access::Float64) => mask(&[Instantiated, InitializationMode, EventMode, ContinuousTimeMode]),
            Call::Set(Access::Int32 | Access::Boolean | Access::String) => {
                mask(&[Instantiated, InitializationMode, EventMode])
            }
            Call::GetFMUState
            | Call::SetFMUState
            | Call::FreeFMUState
            | Call::SerializedFMUStateSize
            | Call::SerializeFMUState
            | Call::DeserializeFMUState => LIVE,
            Call::GetDirectionalDerivative => READABLE,
            Call::EnterEventMode => RUNNING,
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => mask(&[EventMode]),
            Call::CompletedIntegratorStep | Call::SetContinuousStates => mask(&[ContinuousTimeMode]),
            // In eventMode only for a pure discrete-time FMU (note 8): this one has states.
            Call::SetTime => mask(&[ContinuousTimeMode]),
            Call::GetEventIndicators | Call::GetContinuousStates | Call::GetDerivatives => READABLE,
            Call::GetNominalsOfContinuousStates => LIVE,
            _ => 0,
        }
    }

    #[inline(always)]
    fn allowed_3(self, me: bool) -> u16 {
        use v3::*;
        let cs = !me;
        let only = |ok: bool, m: u16| if ok { m } else { 0 };
        match self {
            Call::SetDebugLogging
            | Call::Reset
            | Call::GetFMUState
            | Call::SetFMUState
            | Call::FreeFMUState
            | Call::SerializedFMUStateSize
            | Call::SerializeFMUState
            | Call::DeserializeFMUState => settable_state(me),
            Call::EnterInitializationMode => mask(&[Instantiated]),
            Call::ExitInitializationMode => mask(&[InitializationMode]),
            Call::Terminate => running(me),
            Call::Get(Access::Clock) | Call::Set(Access::Clock) => mask(&[EventMode]),
            Call::Get(_) => get(me),
            Call::Set(_) => set(me),
            Call::GetDirectionalDerivative | Call::GetAdjointDerivative => partials(me),
            Call::GetNumberOfVariableDependencies | Call::GetVariableDependencies => settable_state(me),
            Call::EnterConfigurationMode => mask(&[Instantiated, EventMode, StepComplete]),
            Call::ExitConfigurationMode => 0,
            Call::ClockFunction(_) => mask(&[InitializationMode, EventMode]),
            Call::EvaluateDiscreteStates | Call::NewDiscreteStates => mask(&[EventMode]),
            Call::EnterEventMode => only(me, mask(&[ContinuousTimeMode])) | only(cs, mask(&[StepComplete])),
            Call::EnterContinuousTimeMode => only(me, mask(&[EventMode])),
            Call::CompletedIntegratorStep | Call::SetContinuousStates | Call::SetTime => {
                only(me, mask(&[ContinuousTimeMode]))
            }
            Call::GetDerivatives | Call::GetEventIndicators | Call::GetContinuousStates => only(me, ME_EVALUATE),
            Call::GetNominalsOfContinuousStates => {
                only(me, mask(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated]))
            }
            Call::GetNumberOfEventIndicators | Call::GetNumberOfContinuousStates => {
                only(me, mask(&[Instantiated, EventMode]))
            }
            Call::EnterStepMode => only(cs, mask(&[EventMode])),
            Call::GetOutputDerivatives => only(cs, mask(&[StepComplete, Terminated])),
            Call::DoStep => only(cs, mask(&[StepComplete])),
            Call::SetupExperiment
            | Call::SetRealInputDerivatives
            | Call::CancelStep
            | Call::GetStatus(_)
            | Call::ActivateModelPartition => 0,
        }
    }

    /// Whether the call is legal in `state` for interface `i`. Inlined, so that a call site's
    /// constant call folds the table to its row.
    #[inline(always)]
    pub fn legal_in(self, i: Interface, state: MachineState) -> bool {
        self.allowed(i) & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn legal(i: Interface, c: Call) -> Vec<&'static str> {
        MachineState::ALL.iter().filter(|s| c.legal_in(i, **s)).map(|s| s.name(i.version())).collect()
    }

    #[test]
    fn nothing_is_legal_in_fatal() {
        for i in Interface::ALL {
            for call in
                [Call::DoStep, Call::Get(Access::Float64), Call::Reset, Call::SetFMUState, Call::SetDebugLogging]
            {
                assert!(!call.legal_in(i, Fatal), "{} legal in fatal", call.name(i.version()));
            }
        }
    }

    #[test]
    fn fmu_state_functions_are_spelled_as_each_version_spells_them() {
        let calls = [
            Call::GetFMUState,
            Call::SetFMUState,
            Call::FreeFMUState,
            Call::SerializedFMUStateSize,
            Call::SerializeFMUState,
            Call::DeserializeFMUState,
        ];
        let names = |v| calls.map(|c| c.name(v));
        assert_eq!(
            names(Version::Fmi2),
            [
                "fmi2GetFMUstate",
                "fmi2SetFMUstate",
                "fmi2FreeFMUstate",
                "fmi2SerializedFMUstateSize",
                "fmi2SerializeFMUstate",
                "fmi2DeSerializeFMUstate"
            ]
        );
        assert_eq!(
            names(Version::Fmi3),
            [
                "fmi3GetFMUState",
                "fmi3SetFMUState",
                "fmi3FreeFMUState",
                "fmi3SerializedFMUStateSize",
                "fmi3SerializeFMUState",
                "fmi3DeserializeFMUState"
            ]
        );
    }

    #[test]
    fn co_simulation_rows_match_fmi_2() {
        let i = Interface::Fmi2Cs;
        assert_eq!(legal(i, Call::DoStep), ["stepComplete"]);
        assert_eq!(legal(i, Call::ExitInitializationMode), ["initializationMode"]);
        assert_eq!(legal(i, Call::SetupExperiment), ["instantiated"]);
        assert_eq!(legal(i, Call::Terminate), ["stepComplete", "stepFailed"]);
        assert_eq!(legal(i, Call::Set(Access::Float64)), ["instantiated", "initializationMode", "stepComplete"]);
        assert_eq!(
            legal(i, Call::Get(Access::Float64)),
            ["initializationMode", "stepComplete", "stepFailed", "stepCanceled", "terminated", "error"]
        );
        assert_eq!(
            legal(i, Call::SetFMUState),
            ["instantiated", "initializationMode", "stepComplete", "stepFailed", "stepCanceled", "terminated", "error"]
        );
        assert_eq!(
            legal(i, Call::GetStatus("fmi2GetStatus")),
            ["stepComplete", "stepInProgress", "stepFailed", "terminated"]
        );
        assert_eq!(legal(i, Call::CancelStep), ["stepInProgress"]);
        assert!(legal(i, Call::GetDerivatives).is_empty() && legal(i, Call::NewDiscreteStates).is_empty());
    }

    #[test]
    fn model_exchange_rows_match_fmi_2() {
        let i = Interface::Fmi2Me;
        let all = ["instantiated", "initializationMode", "eventMode", "continuousTimeMode", "terminated", "error"];
        assert_eq!(legal(i, Call::SetDebugLogging), all);
        assert_eq!(legal(i, Call::Reset), all);
        assert_eq!(legal(i, Call::GetFMUState), all);
        assert_eq!(legal(i, Call::GetNominalsOfContinuousStates), all);
        assert_eq!(legal(i, Call::Terminate), ["eventMode", "continuousTimeMode"]);
        assert_eq!(legal(i, Call::EnterEventMode), ["eventMode", "continuousTimeMode"]);
        assert_eq!(legal(i, Call::NewDiscreteStates), ["eventMode"]);
        assert_eq!(legal(i, Call::EnterContinuousTimeMode), ["eventMode"]);
        assert_eq!(legal(i, Call::CompletedIntegratorStep), ["continuousTimeMode"]);
        assert_eq!(legal(i, Call::SetContinuousStates), ["continuousTimeMode"]);
        assert_eq!(legal(i, Call::SetTime), ["continuousTimeMode"]);
        let readable = ["initializationMode", "eventMode", "continuousTimeMode", "terminated", "error"];
        assert_eq!(legal(i, Call::GetDerivatives), readable);
        assert_eq!(legal(i, Call::GetEventIndicators), readable);
        assert_eq!(legal(i, Call::Get(Access::Int32)), readable);
        assert_eq!(
            legal(i, Call::Set(Access::Float64)),
            ["instantiated", "initializationMode", "eventMode", "continuousTimeMode"]
        );
        assert_eq!(legal(i, Call::Set(Access::Boolean)), ["instantiated", "initializationMode", "eventMode"]);
        assert!(legal(i, Call::DoStep).is_empty() && legal(i, Call::GetStatus("fmi2GetStatus")).is_empty());
    }

    #[test]
    fn fmi_3_rows_follow_the_allowed_calls_of_each_state() {
        let (cs, me) = (Interface::Fmi3Cs, Interface::Fmi3Me);
        assert_eq!(legal(cs, Call::DoStep), ["Step Mode"]);
        assert_eq!(legal(cs, Call::Terminate), ["Event Mode", "Step Mode"]);
        assert_eq!(legal(me, Call::Terminate), ["Event Mode", "Continuous-Time Mode"]);
        assert_eq!(legal(me, Call::NewDiscreteStates), ["Event Mode"]);
        assert_eq!(legal(me, Call::EnterEventMode), ["Continuous-Time Mode"]);
        assert_eq!(legal(cs, Call::EnterEventMode), ["Step Mode"]);
        assert_eq!(legal(me, Call::SetTime), ["Continuous-Time Mode"]);
        assert_eq!(
            legal(me, Call::GetDerivatives),
            ["Initialization Mode", "Event Mode", "Continuous-Time Mode", "Terminated"]
        );
        assert!(legal(cs, Call::GetDerivatives).is_empty());
        assert!(legal(me, Call::DoStep).is_empty());
        assert_eq!(
            legal(cs, Call::Get(Access::Float64)),
            ["Instantiated", "Initialization Mode", "Event Mode", "Step Mode", "Terminated"]
        );
        assert_eq!(
            legal(cs, Call::Set(Access::Float64)),
            ["Instantiated", "Initialization Mode", "Event Mode", "Step Mode"]
        );
        assert_eq!(
            legal(me, Call::Reset),
            ["Instantiated", "Initialization Mode", "Event Mode", "Continuous-Time Mode", "Terminated"]
        );
        assert_eq!(Interface::Fmi3Cs.on_error(), Terminated);
        assert_eq!(Interface::Fmi2Me.on_error(), Error);
        assert_eq!(Call::NewDiscreteStates.name(Version::Fmi3), "fmi3UpdateDiscreteStates");
        assert_eq!(Call::Get(Access::Int32).name(Version::Fmi2), "fmi2GetInteger");
        assert_eq!(Call::DeserializeFMUState.name(Version::Fmi2), "fmi2DeSerializeFMUstate");
    }
}
