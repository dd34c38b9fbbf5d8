//! The exported FMI 2.0 functions: the 27 common, 9 Co-Simulation and 10 Model Exchange functions,
//! with the standard's names and signatures, over the one instance core. Every body is one call
//! into [`crate::abi`], which runs it inside `catch_unwind` under the state machine; null
//! pointers and impossible sizes are errors. One shared library serves both interfaces:
//! `fmi2Instantiate` takes either `fmuType`.

#![allow(non_snake_case, non_upper_case_globals)] // the standard's names

use crate::abi::{self, Family, family, out, with};
use crate::fmi2::*;
use crate::instance::Instance;
use crate::log::Callback;
use crate::state_machine::{Call, Interface};
use std::ffi::c_char;
use std::ptr;

// ---------------------------------------------------------------------------------------------
// Common functions
// ---------------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// # Safety
/// `c` must be null or an instance of this FMU; `categories` must hold `nCategories` strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set_debug_logging(c, loggingOn != fmi2False, nCategories, categories) }
}

/// # Safety
/// The strings must be null or NUL-terminated; `functions` must be null or point to callbacks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = (fmuResourceLocation, visible);
    // Without callbacks there is no logger to give the reason to.
    // SAFETY: per the function's contract.
    let Some(cb) = (unsafe { functions.as_ref() }).copied() else { return ptr::null_mut() };
    let interface = match fmuType {
        fmi2CoSimulation => Ok(Interface::Fmi2Cs),
        fmi2ModelExchange => Ok(Interface::Fmi2Me),
        other => Err(format!("fmuType = {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)")),
    };
    let logger = (Callback::Fmi2(cb.logger), cb.componentEnvironment);
    // SAFETY: per the function's contract.
    unsafe { abi::instantiate("fmi2Instantiate", logger, instanceName, fmuGUID, loggingOn != fmi2False, interface) }
}

/// # Safety
/// `c` must be null or an instance of this FMU, not used after this call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: per the function's contract.
    unsafe { abi::free_instance(c) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let tolerance = (toleranceDefined != fmi2False).then_some(tolerance);
    let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::SetupExperiment, |inst| inst.setup_experiment(tolerance, startTime, stop)) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::EnterInitializationMode, Instance::enter_initialization_mode) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::ExitInitializationMode, Instance::exit_initialization_mode) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::Terminate, Instance::terminate) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::Reset, Instance::reset) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Float64>(c, vr, nvr, value, nvr) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Int32>(c, vr, nvr, value, nvr) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::Fmi2Boolean>(c, vr, nvr, value, nvr) }
}

/// The FMU has no String variable: every value reference is an error.
///
/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get::<family::String>(c, vr, nvr, value, nvr) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Float64>(c, vr, nvr, value, nvr) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Int32>(c, vr, nvr, value, nvr) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::Fmi2Boolean>(c, vr, nvr, value, nvr) }
}

/// The FMU has no String variable: every value reference is an error.
///
/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set::<family::String>(c, vr, nvr, value, nvr) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or point to a state
/// pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::get_state(c, FMUstate) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set_state(c, FMUstate) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or point to a state
/// pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::free_state(c, FMUstate) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` a state of this FMU; `size` null or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::serialized_size(c, FMUstate, size) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` a state of this FMU;
/// `serializedState` must hold `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::serialize_state(c, FMUstate, serializedState as *mut u8, size) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `serializedState` must hold `size` bytes;
/// `FMUstate` must be null or point to a state pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::deserialize_state(c, serializedState as *const u8, size, FMUstate) }
}

/// Model Exchange: the partial derivatives of the unknowns by the knowns times `dvKnown`
/// (fmu/src/partials.rs).
///
/// # Safety
/// `c` must be null or an instance of this FMU; the value references and `dvKnown` must hold
/// `nKnown` and `nUnknown` elements as named, `dvUnknown` `nUnknown` writable ones.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe {
        abi::partial_derivatives(
            c,
            Call::GetDirectionalDerivative,
            (vUnknown_ref, nUnknown),
            (vKnown_ref, nKnown),
            (dvKnown, nKnown),
            (dvUnknown, nUnknown),
            false,
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Co-Simulation functions
// ---------------------------------------------------------------------------------------------

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    // SAFETY: per the function's contract.
    unsafe {
        abi::refused(
            c,
            Call::SetRealInputDerivatives,
            "this FMU cannot interpolate inputs (canInterpolateInputs = false)",
        )
    }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    // SAFETY: per the function's contract.
    unsafe { abi::refused(c, Call::GetOutputDerivatives, abi::NO_OUTPUT_DERIVATIVES) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::DoStep, |inst| inst.do_step(currentCommunicationPoint, communicationStepSize)) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Legal only in stepInProgress, which this FMU never enters: the state machine refuses it.
    // SAFETY: per the function's contract.
    unsafe { abi::refused(c, Call::CancelStep, "no step is in progress: fmi2DoStep completes synchronously") }
}

/// One status inquiry `name`, answered in the C type of family `F`.
///
/// # Safety
/// `value` must be null or writable.
unsafe fn status_into<F: Family>(
    c: fmi2Component,
    name: &'static str,
    s: fmi2StatusKind,
    value: *mut F::C,
) -> fmi2Status {
    let body = |inst: &mut Instance| {
        let kind = StatusKind::from_c(s).ok_or_else(|| format!("unknown fmi2StatusKind {s}"))?;
        // SAFETY: per the caller's contract.
        let out = unsafe { out(value, "value") }?;
        let (status, v) = inst.status(kind, F::ACCESS)?;
        if status == Status::Ok {
            *out = F::to_c(v);
        }
        Ok(status)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::GetStatus(name), body) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // The value is an fmi2Status, an `int` as an Int32 is; no status kind has one (the answer is
    // fmi2Discard).
    // SAFETY: per the function's contract.
    unsafe { status_into::<family::Int32>(c, "fmi2GetStatus", s, value) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { status_into::<family::Float64>(c, "fmi2GetRealStatus", s, value) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { status_into::<family::Int32>(c, "fmi2GetIntegerStatus", s, value) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { status_into::<family::Fmi2Boolean>(c, "fmi2GetBooleanStatus", s, value) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { status_into::<family::String>(c, "fmi2GetStringStatus", s, value) }
}

// ---------------------------------------------------------------------------------------------
// Model Exchange functions
// ---------------------------------------------------------------------------------------------

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::EnterEventMode, Instance::enter_event_mode) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `fmi2eventInfo` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status {
    let body = |inst: &mut Instance| {
        // SAFETY: per the function's contract.
        let info = unsafe { out(fmi2eventInfo, "fmi2eventInfo") }?;
        let u = abi::update_discrete_states(inst)?;
        let [needed, terminate, nominals, values, defined] = u.flags.map(|b| family::Fmi2Boolean::to_c(f64::from(b)));
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: needed,
            terminateSimulation: terminate,
            nominalsOfContinuousStatesChanged: nominals,
            valuesOfContinuousStatesChanged: values,
            nextEventTimeDefined: defined,
            nextEventTime: u.next_event_time,
        };
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::NewDiscreteStates, body) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::EnterContinuousTimeMode, Instance::enter_continuous_time_mode) }
}

/// No step events: the FMU needs no call at the end of an integrator step
/// (`completedIntegratorStepNotNeeded`); it answers one with `false` for both flags.
///
/// # Safety
/// `c` must be null or an instance of this FMU; the flags null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    // SAFETY: per the function's contract.
    unsafe { abi::completed_integrator_step::<family::Fmi2Boolean>(c, enterEventMode, terminateSimulation) }
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::SetTime, |inst| inst.set_time(time)) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `x` must hold `nx` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::set_continuous_states(c, x, nx, "x[]") }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `derivatives` must hold `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::fill(c, Call::GetDerivatives, derivatives, nx, "derivatives[]", Instance::get_derivatives) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `eventIndicators` must hold `ni` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe {
        abi::fill(c, Call::GetEventIndicators, eventIndicators, ni, "eventIndicators[]", Instance::get_event_indicators)
    }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `x` must hold `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::fill(c, Call::GetContinuousStates, x, nx, "x[]", Instance::get_continuous_states) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `x_nominal` must hold `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { abi::fill(c, Call::GetNominalsOfContinuousStates, x_nominal, nx, "x_nominal[]", Instance::get_nominals) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::{Flags, Logger};
    use crate::state_machine::MachineState;
    use std::ffi::CString;

    #[test]
    fn a_panic_is_fatal_and_leaves_the_instance_fatal() {
        let logger = Logger {
            callback: Callback::Fmi2(None),
            env: ptr::null_mut(),
            instance_name: CString::new("p").unwrap(),
            flags: Flags::all(true),
        };
        let inst = Box::into_raw(Box::new(Instance::new(logger, true, Interface::Fmi2Cs)));
        let c = inst as fmi2Component;
        // SAFETY: the instance made above.
        let s = unsafe { with(c, Call::SetupExperiment, |_| panic!("boom")) };
        assert_eq!(s, fmi2Fatal);
        // SAFETY: the instance made above.
        assert_eq!(unsafe { (*inst).model.state }, MachineState::Fatal);
        // SAFETY: as above.
        assert_eq!(unsafe { fmi2EnterInitializationMode(c) }, fmi2Fatal);
        // SAFETY: as above, freed once.
        unsafe { fmi2FreeInstance(c) };
    }

    /// An FMU state handle is looked up, never read through: a freed one, one freed twice and a
    /// forged block that looks like a state (the magic number that used to mark one, then
    /// garbage) are errors.
    #[test]
    fn a_freed_or_forged_fmu_state_is_refused_without_reading_through_it() {
        let new = || {
            let logger = Logger {
                callback: Callback::Fmi2(None),
                env: ptr::null_mut(),
                instance_name: CString::new("s").unwrap(),
                flags: Flags::all(true),
            };
            Box::into_raw(Box::new(Instance::new(logger, true, Interface::Fmi2Cs))) as fmi2Component
        };
        let c = new();
        let mut s: fmi2FMUstate = ptr::null_mut();
        let forged = [0x4156_5349_4d53_5431u64; 1024];
        // SAFETY: `c` is a live instance; the state pointers are this FMU's or a forged block
        // the FMU must not read.
        unsafe {
            assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2OK);
            let taken = s;
            assert_eq!(fmi2SetFMUstate(c, taken), fmi2OK);
            assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2OK);
            assert!(s.is_null());
            // The instance is in `error` after each refusal: a fresh one each time.
            for (k, bad) in [taken, forged.as_ptr() as fmi2FMUstate].into_iter().enumerate() {
                let c = new();
                assert_eq!(fmi2SetFMUstate(c, bad), fmi2Error, "{k}");
                let c2 = new();
                let mut slot = bad;
                assert_eq!(fmi2FreeFMUstate(c2, &mut slot), fmi2Error, "{k}");
                let c3 = new();
                let mut size = 0;
                assert_eq!(fmi2SerializedFMUstateSize(c3, bad, &mut size), fmi2Error, "{k}");
                for i in [c, c2, c3] {
                    fmi2FreeInstance(i);
                }
            }
            // A second state gets a handle of its own, never the freed one's.
            let mut s2: fmi2FMUstate = ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut s2), fmi2OK);
            assert_ne!(s2, taken);
            assert_eq!(fmi2FreeFMUstate(c, &mut s2), fmi2OK);
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn null_instance_is_an_error() {
        // SAFETY: null is allowed.
        unsafe {
            assert_eq!(fmi2DoStep(ptr::null_mut(), 0.0, 1.0, fmi2False), fmi2Error);
            assert_eq!(fmi2Reset(ptr::null_mut()), fmi2Error);
            assert_eq!(fmi2GetDerivatives(ptr::null_mut(), ptr::null_mut(), 0), fmi2Error);
            fmi2FreeInstance(ptr::null_mut());
        }
    }
}
