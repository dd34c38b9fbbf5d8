//! The exported FMI 2.0 functions: the 27 common, 9 Co-Simulation and 10 Model Exchange functions,
//! with the standard's names and signatures, over the one instance core. Every body runs inside
//! `catch_unwind` ([`crate::abi::with`]); null pointers and impossible sizes are errors. One
//! shared library serves both interfaces: `fmi2Instantiate` takes either `fmuType`.

#![allow(non_snake_case, non_upper_case_globals)] // the standard's names

use crate::abi::{self, c_str, out, slice, slice_mut, with};
use crate::fmi2::*;
use crate::instance::Instance;
use crate::log::{Callback, Category, Flags, Logger};
use crate::model_description::guid;
use crate::state_machine::{Access, Call, Interface};
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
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
    with(c, Call::SetDebugLogging, |inst| {
        // SAFETY: per the function's contract.
        let cats = unsafe { slice(categories, nCategories, "categories[]") }?;
        let mut names = Vec::with_capacity(cats.len());
        for (k, p) in cats.iter().enumerate() {
            // SAFETY: each entry is a C string per the contract.
            names.push(unsafe { c_str(*p, &format!("categories[{k}]")) }?);
        }
        inst.set_debug_logging(loggingOn != fmi2False, &names)
    })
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
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per the function's contract.
        let Some(cb) = (unsafe { functions.as_ref() }).copied() else { return ptr::null_mut() };
        // SAFETY: per the function's contract.
        let name = unsafe { c_str(instanceName, "instanceName") };
        let shown = crate::log::c_message(name.as_ref().map_or("?", |n| n));
        let fail = |msg: &str| {
            Logger::send(
                Callback::Fmi2(cb.logger),
                cb.componentEnvironment,
                &shown,
                Status::Error,
                Category::StatusError,
                &format!("fmi2Instantiate: {msg}"),
            );
            ptr::null_mut()
        };
        let name = match name {
            Ok(n) if n.trim().is_empty() => return fail("instanceName is empty"),
            Ok(n) => n,
            Err(e) => return fail(&e),
        };
        let interface = match fmuType {
            fmi2CoSimulation => Interface::Fmi2Cs,
            fmi2ModelExchange => Interface::Fmi2Me,
            other => {
                return fail(&format!("fmuType = {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"));
            }
        };
        // SAFETY: per the function's contract.
        match unsafe { c_str(fmuGUID, "fmuGUID") } {
            Ok(g) if g == guid() => {}
            Ok(g) => {
                return fail(&format!(
                    "wrong GUID {g}: this binary has GUID {} (modelDescription.xml and binary differ)",
                    guid()
                ));
            }
            Err(e) => return fail(&e),
        }
        let logger = Logger {
            callback: Callback::Fmi2(cb.logger),
            env: cb.componentEnvironment,
            instance_name: CString::new(name).unwrap_or_default(),
            flags: Flags::at_instantiation(loggingOn != fmi2False),
        };
        Box::into_raw(Box::new(Instance::new(logger, loggingOn != fmi2False, interface))) as fmi2Component
    }));
    made.unwrap_or(ptr::null_mut())
}

/// # Safety
/// `c` must be null or an instance of this FMU, not used after this call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // Freeing is always allowed, also in `fatal`, so that no instance leaks.
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: an instance from fmi2Instantiate, given back once.
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }));
    }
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
    with(c, Call::SetupExperiment, |inst| {
        inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        )
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with(c, Call::EnterInitializationMode, Instance::enter_initialization_mode)
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with(c, Call::ExitInitializationMode, Instance::exit_initialization_mode)
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with(c, Call::Terminate, Instance::terminate)
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with(c, Call::Reset, Instance::reset)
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
    unsafe { abi::get_into(c, Call::Get(Access::Float64), Access::Float64, vr, nvr, value, nvr, |v| v) }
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
    unsafe { abi::get_into(c, Call::Get(Access::Int32), Access::Int32, vr, nvr, value, nvr, |v| v as fmi2Integer) }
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
    unsafe {
        abi::get_into(c, Call::Get(Access::Boolean), Access::Boolean, vr, nvr, value, nvr, |v| {
            if v != 0.0 { fmi2True } else { fmi2False }
        })
    }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // The FMU has no String variable: every value reference is an error.
    // SAFETY: per the function's contract.
    unsafe { abi::get_into(c, Call::Get(Access::String), Access::String, vr, nvr, value, nvr, |_| ptr::null()) }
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
    unsafe { abi::set_from(c, Call::Set(Access::Float64), Access::Float64, vr, nvr, value, nvr, |v| v) }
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
    unsafe { abi::set_from(c, Call::Set(Access::Int32), Access::Int32, vr, nvr, value, nvr, |v| v as f64) }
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
    unsafe { abi::set_from(c, Call::Set(Access::Boolean), Access::Boolean, vr, nvr, value, nvr, |v| v as f64) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `vr` and `value` must hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // The FMU has no String variable: every value reference is an error.
    // SAFETY: per the function's contract.
    unsafe { abi::set_from(c, Call::Set(Access::String), Access::String, vr, nvr, value, nvr, |_| f64::NAN) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or point to a state
/// pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the function's contract.
    with(c, Call::GetFMUState, |inst| unsafe { abi::get_state(inst, FMUstate) })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the function's contract.
    with(c, Call::SetFMUState, |inst| unsafe { abi::set_state(inst, FMUstate) })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or point to a state
/// pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per the function's contract.
    with(c, Call::FreeFMUState, |_| unsafe { abi::free_state(FMUstate) })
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
    with(c, Call::SerializedFMUStateSize, |inst| {
        // SAFETY: per the function's contract.
        let n = unsafe { abi::state_bytes(inst, FMUstate) }?.len();
        // SAFETY: per the function's contract.
        *unsafe { out(size, "size") }? = n;
        Ok(Status::Ok)
    })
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
    with(c, Call::SerializeFMUState, |inst| unsafe {
        abi::serialize_state(inst, FMUstate, serializedState as *mut u8, size)
    })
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
    with(c, Call::DeserializeFMUState, |inst| unsafe {
        abi::deserialize_state(inst, serializedState as *const u8, size, FMUstate)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU.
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
    let _ = (vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown);
    with(c, Call::GetDirectionalDerivative, |_| {
        Err("not provided by this FMU (providesDirectionalDerivative = false)".into())
    })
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
    with(c, Call::SetRealInputDerivatives, |_| {
        Err("this FMU cannot interpolate inputs (canInterpolateInputs = false)".into())
    })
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
    with(c, Call::GetOutputDerivatives, |_| {
        Err("this FMU provides no output derivatives (maxOutputDerivativeOrder = 0)".into())
    })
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
    with(c, Call::DoStep, |inst| inst.do_step(currentCommunicationPoint, communicationStepSize))
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Legal only in stepInProgress, which this FMU never enters: the state machine refuses it.
    with(c, Call::CancelStep, |_| Err("no step is in progress: fmi2DoStep completes synchronously".into()))
}

/// One status inquiry.
///
/// # Safety
/// `value` must be null or writable.
unsafe fn status_into<T>(
    c: fmi2Component,
    call: Call,
    s: fmi2StatusKind,
    asked: Access,
    value: *mut T,
    conv: fn(f64) -> T,
) -> fmi2Status {
    with(c, call, |inst| {
        let kind = StatusKind::from_c(s).ok_or_else(|| format!("unknown fmi2StatusKind {s}"))?;
        // SAFETY: per the caller's contract.
        let out = unsafe { out(value, "value") }?;
        let (status, v) = inst.status(kind, asked)?;
        if status == Status::Ok {
            *out = conv(v);
        }
        Ok(status)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { status_into(c, Call::GetStatus("fmi2GetStatus"), s, Access::Int32, value, |_| fmi2OK) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { status_into(c, Call::GetStatus("fmi2GetRealStatus"), s, Access::Float64, value, |v| v) }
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
    unsafe { status_into(c, Call::GetStatus("fmi2GetIntegerStatus"), s, Access::Int32, value, |v| v as fmi2Integer) }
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
    unsafe {
        status_into(c, Call::GetStatus("fmi2GetBooleanStatus"), s, Access::Boolean, value, |v| {
            if v != 0.0 { fmi2True } else { fmi2False }
        })
    }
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
    unsafe { status_into(c, Call::GetStatus("fmi2GetStringStatus"), s, Access::String, value, |_| ptr::null()) }
}

// ---------------------------------------------------------------------------------------------
// Model Exchange functions
// ---------------------------------------------------------------------------------------------

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    with(c, Call::EnterEventMode, Instance::enter_event_mode)
}

/// # Safety
/// `c` must be null or an instance of this FMU; `fmi2eventInfo` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status {
    with(c, Call::NewDiscreteStates, |inst| {
        // SAFETY: per the function's contract.
        let info = unsafe { out(fmi2eventInfo, "fmi2eventInfo") }?;
        let u = inst.update_discrete_states()?;
        let b = |x: bool| if x { fmi2True } else { fmi2False };
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: fmi2False,
            terminateSimulation: fmi2False,
            nominalsOfContinuousStatesChanged: fmi2False,
            valuesOfContinuousStatesChanged: b(u.values_changed),
            nextEventTimeDefined: b(u.next_event_time.is_some()),
            nextEventTime: u.next_event_time.unwrap_or(0.0),
        };
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    with(c, Call::EnterContinuousTimeMode, Instance::enter_continuous_time_mode)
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
    with(c, Call::CompletedIntegratorStep, |_| {
        // SAFETY: per the function's contract.
        *unsafe { out(enterEventMode, "enterEventMode") }? = fmi2False;
        // SAFETY: per the function's contract.
        *unsafe { out(terminateSimulation, "terminateSimulation") }? = fmi2False;
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    with(c, Call::SetTime, |inst| inst.set_time(time))
}

/// # Safety
/// `c` must be null or an instance of this FMU; `x` must hold `nx` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    with(c, Call::SetContinuousStates, |inst| {
        // SAFETY: per the function's contract.
        inst.set_continuous_states(unsafe { slice(x, nx, "x[]") }?)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `derivatives` must hold `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
    with(c, Call::GetDerivatives, |inst| {
        // SAFETY: per the function's contract.
        inst.get_derivatives(unsafe { slice_mut(derivatives, nx, "derivatives[]") }?)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `eventIndicators` must hold `ni` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    with(c, Call::GetEventIndicators, |inst| {
        // SAFETY: per the function's contract.
        inst.get_event_indicators(unsafe { slice_mut(eventIndicators, ni, "eventIndicators[]") }?)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `x` must hold `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    with(c, Call::GetContinuousStates, |inst| {
        // SAFETY: per the function's contract.
        inst.get_continuous_states(unsafe { slice_mut(x, nx, "x[]") }?)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `x_nominal` must hold `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    with(c, Call::GetNominalsOfContinuousStates, |inst| {
        // SAFETY: per the function's contract.
        inst.get_nominals(unsafe { slice_mut(x_nominal, nx, "x_nominal[]") }?)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state_machine::MachineState;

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
        let s = with(c, Call::SetupExperiment, |_| panic!("boom"));
        assert_eq!(s, fmi2Fatal);
        // SAFETY: the instance made above.
        assert_eq!(unsafe { (*inst).model.state }, MachineState::Fatal);
        // SAFETY: as above.
        assert_eq!(unsafe { fmi2EnterInitializationMode(c) }, fmi2Fatal);
        // SAFETY: as above, freed once.
        unsafe { fmi2FreeInstance(c) };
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
