//! The exported FMI 3.0 functions, with the standard's names and signatures, over the same
//! instance core as FMI 2.0: a second thin layer. Every body is one call into [`crate::abi`],
//! which runs it inside `catch_unwind` under the state machine; null pointers and impossible
//! sizes are errors.
//!
//! Co-Simulation has no Event Mode (`hasEventMode = false`: `eventModeUsed` must be false) and
//! never returns early; switches are located inside `fmi3DoStep`. Model Exchange is the FMI 2.0
//! one's with FMI 3.0's calls. The variables of the other widths (Float32, Int8, …, Binary,
//! Clock) do not exist: their getters and setters refuse every value reference.

#![allow(non_snake_case)] // the standard's parameter names

use crate::abi::{self, family, out, with};
use crate::fmi2::Status;
use crate::fmi3::*;
use crate::instance::Instance;
use crate::log::Callback;
use crate::state_machine::{Call, Interface, MachineState};
use crate::variables::N_INDICATORS;
use avalanche_simsol::continuous::STATES;
use std::ffi::c_char;

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `categories` must hold `nCategories`
/// strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set_debug_logging(instance, loggingOn, nCategories, categories) }
}

/// # Safety
/// The strings must be null or NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = (resourcePath, visible);
    let (call, logger) = ("fmi3InstantiateModelExchange", (Callback::Fmi3(logMessage), instanceEnvironment));
    // SAFETY: per the function's contract.
    unsafe { abi::instantiate(call, logger, instanceName, instantiationToken, loggingOn, Ok(Interface::Fmi3Me)) }
}

/// # Safety
/// The strings must be null or NUL-terminated; `requiredIntermediateVariables` must hold
/// `nRequiredIntermediateVariables` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // The FMU never returns early, so an importer that allows it loses nothing.
    let _ = (resourcePath, visible, earlyReturnAllowed, requiredIntermediateVariables, intermediateUpdate);
    let interface = if eventModeUsed {
        Err("eventModeUsed = fmi3True, but this FMU has no Event Mode in Co-Simulation (hasEventMode = false): it locates every switch inside fmi3DoStep; instantiate with eventModeUsed = fmi3False".to_string())
    } else if nRequiredIntermediateVariables > 0 {
        Err(format!(
            "nRequiredIntermediateVariables = {nRequiredIntermediateVariables}, but this FMU provides no intermediate update (providesIntermediateUpdate = false)"
        ))
    } else {
        Ok(Interface::Fmi3Cs)
    };
    let (call, logger) = ("fmi3InstantiateCoSimulation", (Callback::Fmi3(logMessage), instanceEnvironment));
    // SAFETY: per the function's contract.
    unsafe { abi::instantiate(call, logger, instanceName, instantiationToken, loggingOn, interface) }
}

/// Scheduled Execution is not provided: always NULL, with the reason logged.
///
/// # Safety
/// The strings must be null or NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    clockUpdate: fmi3ClockUpdateCallback,
    lockPreemption: fmi3LockPreemptionCallback,
    unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = (resourcePath, visible, clockUpdate, lockPreemption, unlockPreemption);
    let (call, logger) = ("fmi3InstantiateScheduledExecution", (Callback::Fmi3(logMessage), instanceEnvironment));
    let interface = Err(format!("{NO_SCHEDULED_EXECUTION} (no <ScheduledExecution> element)"));
    // SAFETY: per the function's contract.
    unsafe { abi::instantiate(call, logger, instanceName, instantiationToken, loggingOn, interface) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU, not used after this call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: per the function's contract.
    unsafe { abi::free_instance(instance) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    let (tolerance, stop) = (toleranceDefined.then_some(tolerance), stopTimeDefined.then_some(stopTime));
    // SAFETY: per the function's contract.
    unsafe {
        with(instance, Call::EnterInitializationMode, |inst| {
            inst.setup_experiment(tolerance, startTime, stop)?;
            inst.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { with(instance, Call::ExitInitializationMode, Instance::exit_initialization_mode) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe {
        with(instance, Call::EnterEventMode, |inst| {
            if !inst.model.interface.model_exchange() {
                return Err("eventModeUsed is fmi3False: this FMU has no Event Mode in Co-Simulation".into());
            }
            inst.enter_event_mode()
        })
    }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { with(instance, Call::Terminate, Instance::terminate) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { with(instance, Call::Reset, Instance::reset) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Float64>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Float32>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int8,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Int8>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt8,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::UInt8>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int16,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Int16>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt16,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::UInt16>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Int32>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::UInt32>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Int64>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::UInt64>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Boolean>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::String>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Float64>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Float32>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int8,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Int8>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt8,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::UInt8>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int16,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Int16>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt16,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::UInt16>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Int32>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt32,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::UInt32>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Int64>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt64,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::UInt64>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Boolean>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `valueReferences` must hold
/// `nValueReferences` and `values` `nValues` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3String,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::String>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// The FMU has no Binary variable: every value reference is an error.
///
/// # Safety
/// `instance` must be null or an instance of this FMU; the arrays must hold their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    let _ = valueSizes;
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Binary>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// The FMU has no Binary variable: every value reference is an error.
///
/// # Safety
/// `instance` must be null or an instance of this FMU; the arrays must hold their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    let _ = valueSizes;
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Binary>(instance, valueReferences, nValueReferences, values, nValues) }
}

/// The FMU has no clocks: every value reference is an error.
///
/// # Safety
/// `instance` must be null or an instance of this FMU; the arrays must hold `nValueReferences`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Clock,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Clock>(instance, valueReferences, nValueReferences, values, nValueReferences) }
}

/// The FMU has no clocks: every value reference is an error.
///
/// # Safety
/// `instance` must be null or an instance of this FMU; the arrays must hold `nValueReferences`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Clock,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Clock>(instance, valueReferences, nValueReferences, values, nValueReferences) }
}

/// Why the FMU refuses the calls of Scheduled Execution.
const NO_SCHEDULED_EXECUTION: &str = "this FMU has no Scheduled Execution interface";

/// Why the FMU refuses the calls for the dependencies of one variable.
const NO_PER_ELEMENT_DEPENDENCIES: &str =
    "not provided (providesPerElementDependencies = false): the dependencies are in <ModelStructure>";

/// A clock function `name`, refused: the FMU has no clocks.
///
/// # Safety
/// `instance` must be null or a live instance of this FMU, as for [`abi::guard`].
unsafe fn no_clocks(instance: fmi3Instance, name: &'static str) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::refused(instance, Call::ClockFunction(name), "this FMU has no clocks") }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    let _ = (valueReference, nDependencies);
    // SAFETY: per the function's contract.
    unsafe { abi::refused(instance, Call::GetNumberOfVariableDependencies, NO_PER_ELEMENT_DEPENDENCIES) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut usize,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut usize,
    dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: usize,
) -> fmi3Status {
    let _ = (
        dependent,
        elementIndicesOfDependent,
        independents,
        elementIndicesOfIndependents,
        dependencyKinds,
        nDependencies,
    );
    // SAFETY: per the function's contract.
    unsafe { abi::refused(instance, Call::GetVariableDependencies, NO_PER_ELEMENT_DEPENDENCIES) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` must be null or point to a
/// state pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get_state(instance, FMUState) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` null or a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set_state(instance, FMUState) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` must be null or point to a
/// state pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::free_state(instance, FMUState) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` a state of this FMU; `size`
/// null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::serialized_size(instance, FMUState, size) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` a state of this FMU;
/// `serializedState` must hold `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::serialize_state(instance, FMUState, serializedState, size) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `serializedState` must hold `size`
/// bytes; `FMUState` must be null or point to a state pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::deserialize_state(instance, serializedState, size, FMUState) }
}

/// Model Exchange: the partial derivatives of the unknowns by the knowns times `seed` (fmu/src/partials.rs).
///
/// # Safety
/// `instance` must be null or an instance of this FMU; each array must hold the number of
/// elements its length argument says (`sensitivity` writable).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe {
        abi::partial_derivatives(
            instance,
            Call::GetDirectionalDerivative,
            (unknowns, nUnknowns),
            (knowns, nKnowns),
            (seed, nSeed),
            (sensitivity, nSensitivity),
            false,
        )
    }
}

/// Model Exchange: `seed` times the partial derivatives of the unknowns by the knowns (fmu/src/partials.rs).
///
/// # Safety
/// `instance` must be null or an instance of this FMU; each array must hold the number of
/// elements its length argument says (`sensitivity` writable).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe {
        abi::partial_derivatives(
            instance,
            Call::GetAdjointDerivative,
            (unknowns, nUnknowns),
            (knowns, nKnowns),
            (seed, nSeed),
            (sensitivity, nSensitivity),
            true,
        )
    }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe {
        abi::refused(
            instance,
            Call::EnterConfigurationMode,
            "this FMU has no structural parameters, so no Configuration Mode",
        )
    }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::refused(instance, Call::ExitConfigurationMode, "this FMU has no Configuration Mode") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    let _ = (vr, n, intervals, qualifiers);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3GetIntervalDecimal") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    let _ = (vr, n, counters, resolutions, qualifiers);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3GetIntervalFraction") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    shifts: *mut fmi3Float64,
) -> fmi3Status {
    let _ = (vr, n, shifts);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3GetShiftDecimal") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    let _ = (vr, n, counters, resolutions);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3GetShiftFraction") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    intervals: *const fmi3Float64,
) -> fmi3Status {
    let _ = (vr, n, intervals);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3SetIntervalDecimal") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    let _ = (vr, n, counters, resolutions);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3SetIntervalFraction") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    shifts: *const fmi3Float64,
) -> fmi3Status {
    let _ = (vr, n, shifts);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3SetShiftDecimal") }
}

/// The FMU has no clocks: refused.
///
/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    let _ = (vr, n, counters, resolutions);
    // SAFETY: per the function's contract.
    unsafe { no_clocks(instance, "fmi3SetShiftFraction") }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe {
        abi::refused(instance, Call::EvaluateDiscreteStates, "not provided (providesEvaluateDiscreteStates = false)")
    }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; the flags null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    let body = |inst: &mut Instance| {
        // SAFETY: per the function's contract.
        let (flags, next) = unsafe {
            (
                [
                    out(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?,
                    out(terminateSimulation, "terminateSimulation")?,
                    out(nominalsOfContinuousStatesChanged, "nominalsOfContinuousStatesChanged")?,
                    out(valuesOfContinuousStatesChanged, "valuesOfContinuousStatesChanged")?,
                    out(nextEventTimeDefined, "nextEventTimeDefined")?,
                ],
                out(nextEventTime, "nextEventTime")?,
            )
        };
        let u = abi::update_discrete_states(inst)?;
        for (flag, answer) in flags.into_iter().zip(u.flags) {
            *flag = answer;
        }
        *next = u.next_event_time;
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(instance, Call::NewDiscreteStates, body) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { with(instance, Call::EnterContinuousTimeMode, Instance::enter_continuous_time_mode) }
}

/// No step events (`needsCompletedIntegratorStep = false`): answers `false` for both flags.
///
/// # Safety
/// `instance` must be null or an instance of this FMU; the flags null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    // SAFETY: per the function's contract.
    unsafe { abi::completed_integrator_step::<family::Boolean>(instance, enterEventMode, terminateSimulation) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { with(instance, Call::SetTime, |inst| inst.set_time(time)) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `continuousStates` must hold
/// `nContinuousStates` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set_continuous_states(instance, continuousStates, nContinuousStates, "continuousStates[]") }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `derivatives` must hold
/// `nContinuousStates` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    let (n, what) = (nContinuousStates, "derivatives[]");
    // SAFETY: per the function's contract.
    unsafe { abi::fill(instance, Call::GetDerivatives, derivatives, n, what, Instance::get_derivatives) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `eventIndicators` must hold
/// `nEventIndicators` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    let (n, what) = (nEventIndicators, "eventIndicators[]");
    // SAFETY: per the function's contract.
    unsafe { abi::fill(instance, Call::GetEventIndicators, eventIndicators, n, what, Instance::get_event_indicators) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `continuousStates` must hold
/// `nContinuousStates` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    let (x, n, what) = (continuousStates, nContinuousStates, "continuousStates[]");
    // SAFETY: per the function's contract.
    unsafe { abi::fill(instance, Call::GetContinuousStates, x, n, what, Instance::get_continuous_states) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `nominals` must hold `nContinuousStates`
/// writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    let (n, what) = (nContinuousStates, "nominals[]");
    // SAFETY: per the function's contract.
    unsafe { abi::fill(instance, Call::GetNominalsOfContinuousStates, nominals, n, what, Instance::get_nominals) }
}

/// fmi3GetNumberOfEventIndicators, fmi3GetNumberOfContinuousStates: `n` into `p`, named `what`.
///
/// # Safety
/// `instance` must be null or a live instance of this FMU; `p` must be null or writable.
unsafe fn count(instance: fmi3Instance, call: Call, p: *mut usize, what: &str, n: usize) -> fmi3Status {
    let body = |_: &mut Instance| {
        // SAFETY: per the function's contract.
        *unsafe { out(p, what) }? = n;
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(instance, call, body) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `nEventIndicators` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { count(instance, Call::GetNumberOfEventIndicators, nEventIndicators, "nEventIndicators", N_INDICATORS) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `nContinuousStates` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe { count(instance, Call::GetNumberOfContinuousStates, nContinuousStates, "nContinuousStates", STATES.len()) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: per the function's contract.
    unsafe {
        with(instance, Call::EnterStepMode, |inst| {
            inst.model.state = MachineState::StepComplete;
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, orders, values, nValues);
    // SAFETY: per the function's contract.
    unsafe { abi::refused(instance, Call::GetOutputDerivatives, abi::NO_OUTPUT_DERIVATIVES) }
}

/// Steps to `currentCommunicationPoint + communicationStepSize`, locating every switch inside
/// the step: never an event to handle, never an early return.
///
/// # Safety
/// `instance` must be null or an instance of this FMU; the out-parameters null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    let body = |inst: &mut Instance| {
        // SAFETY: per the function's contract.
        let outs = unsafe {
            (
                out(eventHandlingNeeded, "eventHandlingNeeded")?,
                out(terminateSimulation, "terminateSimulation")?,
                out(earlyReturn, "earlyReturn")?,
                out(lastSuccessfulTime, "lastSuccessfulTime")?,
            )
        };
        let result = inst.do_step(currentCommunicationPoint, communicationStepSize);
        *outs.0 = false;
        *outs.1 = false;
        *outs.2 = false;
        *outs.3 = inst.model.time;
        result
    };
    // SAFETY: per the function's contract.
    unsafe { with(instance, Call::DoStep, body) }
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    clockReference: fmi3ValueReference,
    activationTime: fmi3Float64,
) -> fmi3Status {
    let _ = (clockReference, activationTime);
    // SAFETY: per the function's contract.
    unsafe { abi::refused(instance, Call::ActivateModelPartition, NO_SCHEDULED_EXECUTION) }
}
