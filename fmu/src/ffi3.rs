//! The exported FMI 3.0 functions, with the standard's names and signatures, over the same
//! instance core as FMI 2.0: a second thin layer. Every body runs inside `catch_unwind`
//! ([`crate::abi::with`]); null pointers and impossible sizes are errors.
//!
//! Co-Simulation has no Event Mode (`hasEventMode = false`: `eventModeUsed` must be false) and
//! never returns early; switches are located inside `fmi3DoStep`. Model Exchange is the FMI 2.0
//! one's with FMI 3.0's calls. The variables of the other widths (Float32, Int8, …, Binary,
//! Clock) do not exist: their getters and setters refuse every value reference.

#![allow(non_snake_case)] // the standard's parameter names

use crate::abi::{self, c_str, out, slice, slice_mut, with};
use crate::fmi2::Status;
use crate::fmi3::*;
use crate::instance::Instance;
use crate::log::{Callback, Category, Flags, Logger};
use crate::model_description::token;
use crate::state_machine::{Access, Call, Interface, Version};
use avalanche_simsol::continuous::{INDICATORS, STATES};
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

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
    with(instance, Call::SetDebugLogging, |inst| {
        // SAFETY: per the function's contract.
        let cats = unsafe { slice(categories, nCategories, "categories[]") }?;
        let mut names = Vec::with_capacity(cats.len());
        for (k, p) in cats.iter().enumerate() {
            // SAFETY: each entry is a C string per the contract.
            names.push(unsafe { c_str(*p, &format!("categories[{k}]")) }?);
        }
        inst.set_debug_logging(loggingOn, &names)
    })
}

/// A new instance of `interface`, or NULL with the reason logged.
///
/// # Safety
/// The strings must be null or NUL-terminated.
#[allow(clippy::too_many_arguments)] // the instantiation functions' arguments, passed on
unsafe fn instantiate(
    interface: Option<Interface>,
    call: &str,
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    loggingOn: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    refusal: Option<String>,
) -> fmi3Instance {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per the function's contract.
        let name = unsafe { c_str(instanceName, "instanceName") };
        let shown = CString::new(name.as_ref().map_or("?", |n| n)).unwrap_or_default();
        let fail = |msg: &str| {
            Logger::send(
                Callback::Fmi3(logMessage),
                env,
                &shown,
                Status::Error,
                Category::StatusError,
                &format!("{call}: {msg}"),
            );
            ptr::null_mut()
        };
        let name = match name {
            Ok(n) if n.trim().is_empty() => return fail("instanceName is empty"),
            Ok(n) => n,
            Err(e) => return fail(&e),
        };
        // SAFETY: per the function's contract.
        match unsafe { c_str(instantiationToken, "instantiationToken") } {
            Ok(t) if t == token(Version::Fmi3) => {}
            Ok(t) => {
                return fail(&format!(
                    "wrong instantiationToken {t}: this binary has {} (modelDescription.xml and binary differ)",
                    token(Version::Fmi3)
                ));
            }
            Err(e) => return fail(&e),
        }
        let (Some(interface), None) = (interface, &refusal) else {
            return fail(refusal.as_deref().unwrap_or("this interface is not provided"));
        };
        let logger = Logger {
            callback: Callback::Fmi3(logMessage),
            env,
            instance_name: CString::new(name).unwrap_or_default(),
            flags: Flags::at_instantiation(loggingOn),
        };
        Box::into_raw(Box::new(Instance::new(logger, loggingOn, interface))) as fmi3Instance
    }));
    made.unwrap_or(ptr::null_mut())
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
    // SAFETY: per the function's contract.
    unsafe {
        instantiate(
            Some(Interface::Fmi3Me),
            "fmi3InstantiateModelExchange",
            instanceName,
            instantiationToken,
            loggingOn,
            instanceEnvironment,
            logMessage,
            None,
        )
    }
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
    let refusal = if eventModeUsed {
        Some("eventModeUsed = fmi3True, but this FMU has no Event Mode in Co-Simulation (hasEventMode = false): it locates every switch inside fmi3DoStep; instantiate with eventModeUsed = fmi3False".to_string())
    } else if nRequiredIntermediateVariables > 0 {
        Some(format!(
            "nRequiredIntermediateVariables = {nRequiredIntermediateVariables}, but this FMU provides no intermediate update (providesIntermediateUpdate = false)"
        ))
    } else {
        None
    };
    // SAFETY: per the function's contract.
    unsafe {
        instantiate(
            Some(Interface::Fmi3Cs),
            "fmi3InstantiateCoSimulation",
            instanceName,
            instantiationToken,
            loggingOn,
            instanceEnvironment,
            logMessage,
            refusal,
        )
    }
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
    // SAFETY: per the function's contract.
    unsafe {
        instantiate(
            None,
            "fmi3InstantiateScheduledExecution",
            instanceName,
            instantiationToken,
            loggingOn,
            instanceEnvironment,
            logMessage,
            Some("this FMU has no Scheduled Execution interface (no <ScheduledExecution> element)".into()),
        )
    }
}

/// # Safety
/// `instance` must be null or an instance of this FMU, not used after this call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: per the function's contract.
    unsafe { crate::ffi::fmi2FreeInstance(instance) }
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
    with(instance, Call::EnterInitializationMode, |inst| {
        inst.setup_experiment(toleranceDefined.then_some(tolerance), startTime, stopTimeDefined.then_some(stopTime))?;
        inst.enter_initialization_mode()
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    with(instance, Call::ExitInitializationMode, Instance::exit_initialization_mode)
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    with(instance, Call::EnterEventMode, |inst| {
        if !inst.model.interface.model_exchange() {
            return Err("eventModeUsed is fmi3False: this FMU has no Event Mode in Co-Simulation".into());
        }
        inst.enter_event_mode()
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    with(instance, Call::Terminate, Instance::terminate)
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    with(instance, Call::Reset, Instance::reset)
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::get_into(instance, Call::Get(Access::Float64), Access::Float64, vr, nvr, values, nValues, |v| v) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::get_into(instance, Call::Get(Access::Float32), Access::Float32, vr, nvr, values, nValues, |v| v as f32)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::get_into(instance, Call::Get(Access::Int8), Access::Int8, vr, nvr, values, nValues, |v| v as i8) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::get_into(instance, Call::Get(Access::UInt8), Access::UInt8, vr, nvr, values, nValues, |v| v as u8) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::get_into(instance, Call::Get(Access::Int16), Access::Int16, vr, nvr, values, nValues, |v| v as i16) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::get_into(instance, Call::Get(Access::UInt16), Access::UInt16, vr, nvr, values, nValues, |v| v as u16)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::get_into(instance, Call::Get(Access::Int32), Access::Int32, vr, nvr, values, nValues, |v| v as i32) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::get_into(instance, Call::Get(Access::UInt32), Access::UInt32, vr, nvr, values, nValues, |v| v as u32)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::get_into(instance, Call::Get(Access::Int64), Access::Int64, vr, nvr, values, nValues, |v| v as i64) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::get_into(instance, Call::Get(Access::UInt64), Access::UInt64, vr, nvr, values, nValues, |v| v as u64)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::get_into(instance, Call::Get(Access::Boolean), Access::Boolean, vr, nvr, values, nValues, |v| v != 0.0)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::get_into(instance, Call::Get(Access::String), Access::String, vr, nvr, values, nValues, |_| ptr::null())
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::set_from(instance, Call::Set(Access::Float64), Access::Float64, vr, nvr, values, nValues, |v| v) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::set_from(instance, Call::Set(Access::Float32), Access::Float32, vr, nvr, values, nValues, |v| v as f64)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::set_from(instance, Call::Set(Access::Int8), Access::Int8, vr, nvr, values, nValues, |v| v as f64) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::set_from(instance, Call::Set(Access::UInt8), Access::UInt8, vr, nvr, values, nValues, |v| v as f64) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::set_from(instance, Call::Set(Access::Int16), Access::Int16, vr, nvr, values, nValues, |v| v as f64) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::set_from(instance, Call::Set(Access::UInt16), Access::UInt16, vr, nvr, values, nValues, |v| v as f64)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::set_from(instance, Call::Set(Access::Int32), Access::Int32, vr, nvr, values, nValues, |v| v as f64) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::set_from(instance, Call::Set(Access::UInt32), Access::UInt32, vr, nvr, values, nValues, |v| v as f64)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe { abi::set_from(instance, Call::Set(Access::Int64), Access::Int64, vr, nvr, values, nValues, |v| v as f64) }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::set_from(instance, Call::Set(Access::UInt64), Access::UInt64, vr, nvr, values, nValues, |v| v as f64)
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::set_from(instance, Call::Set(Access::Boolean), Access::Boolean, vr, nvr, values, nValues, |v| {
            if v { 1.0 } else { 0.0 }
        })
    }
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
    let (vr, nvr) = (valueReferences, nValueReferences);
    // SAFETY: per the function's contract.
    unsafe {
        abi::set_from(instance, Call::Set(Access::String), Access::String, vr, nvr, values, nValues, |_| f64::NAN)
    }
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
    unsafe {
        abi::get_into(
            instance,
            Call::Get(Access::Binary),
            Access::Binary,
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |_| ptr::null(),
        )
    }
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
    unsafe {
        abi::set_from(
            instance,
            Call::Set(Access::Binary),
            Access::Binary,
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |_| f64::NAN,
        )
    }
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
    unsafe {
        abi::get_into(
            instance,
            Call::Get(Access::Clock),
            Access::Clock,
            valueReferences,
            nValueReferences,
            values,
            nValueReferences,
            |_| false,
        )
    }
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
    unsafe {
        abi::set_from(
            instance,
            Call::Set(Access::Clock),
            Access::Clock,
            valueReferences,
            nValueReferences,
            values,
            nValueReferences,
            |_| f64::NAN,
        )
    }
}

/// A call the FMU does not provide, refused with the reason wherever it is legal.
fn refused(instance: fmi3Instance, call: Call, reason: &'static str) -> fmi3Status {
    with(instance, call, |_| Err(reason.into()))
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
    refused(
        instance,
        Call::GetNumberOfVariableDependencies,
        "not provided (providesPerElementDependencies = false): the dependencies are in <ModelStructure>",
    )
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
    refused(
        instance,
        Call::GetVariableDependencies,
        "not provided (providesPerElementDependencies = false): the dependencies are in <ModelStructure>",
    )
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` must be null or point to a
/// state pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: per the function's contract.
    with(instance, Call::GetFMUState, |inst| unsafe { abi::get_state(inst, FMUState) })
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` null or a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    // SAFETY: per the function's contract.
    with(instance, Call::SetFMUState, |inst| unsafe { abi::set_state(inst, FMUState) })
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `FMUState` must be null or point to a
/// state pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: per the function's contract.
    with(instance, Call::FreeFMUState, |_| unsafe { abi::free_state(FMUState) })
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
    with(instance, Call::SerializedFMUStateSize, |inst| {
        // SAFETY: per the function's contract.
        let n = unsafe { abi::state_bytes(inst, FMUState) }?.len();
        // SAFETY: per the function's contract.
        *unsafe { out(size, "size") }? = n;
        Ok(Status::Ok)
    })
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
    with(instance, Call::SerializeFMUState, |inst| unsafe {
        abi::serialize_state(inst, FMUState, serializedState, size)
    })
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
    with(instance, Call::DeserializeFMUState, |inst| unsafe {
        abi::deserialize_state(inst, serializedState, size, FMUState)
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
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
    let _ = (unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity);
    refused(
        instance,
        Call::GetDirectionalDerivative,
        "not provided by this FMU (providesDirectionalDerivatives = false)",
    )
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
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
    let _ = (unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity);
    refused(instance, Call::GetAdjointDerivative, "not provided by this FMU (providesAdjointDerivatives = false)")
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    refused(instance, Call::EnterConfigurationMode, "this FMU has no structural parameters, so no Configuration Mode")
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    refused(instance, Call::ExitConfigurationMode, "this FMU has no Configuration Mode")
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
    refused(instance, Call::ClockFunction("fmi3GetIntervalDecimal"), "this FMU has no clocks")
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
    refused(instance, Call::ClockFunction("fmi3GetIntervalFraction"), "this FMU has no clocks")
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
    refused(instance, Call::ClockFunction("fmi3GetShiftDecimal"), "this FMU has no clocks")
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
    refused(instance, Call::ClockFunction("fmi3GetShiftFraction"), "this FMU has no clocks")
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
    refused(instance, Call::ClockFunction("fmi3SetIntervalDecimal"), "this FMU has no clocks")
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
    refused(instance, Call::ClockFunction("fmi3SetIntervalFraction"), "this FMU has no clocks")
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
    refused(instance, Call::ClockFunction("fmi3SetShiftDecimal"), "this FMU has no clocks")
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
    refused(instance, Call::ClockFunction("fmi3SetShiftFraction"), "this FMU has no clocks")
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    refused(instance, Call::EvaluateDiscreteStates, "not provided (providesEvaluateDiscreteStates = false)")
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
    with(instance, Call::NewDiscreteStates, |inst| {
        // SAFETY: per the function's contract.
        let outs = unsafe {
            (
                out(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?,
                out(terminateSimulation, "terminateSimulation")?,
                out(nominalsOfContinuousStatesChanged, "nominalsOfContinuousStatesChanged")?,
                out(valuesOfContinuousStatesChanged, "valuesOfContinuousStatesChanged")?,
                out(nextEventTimeDefined, "nextEventTimeDefined")?,
                out(nextEventTime, "nextEventTime")?,
            )
        };
        let u = inst.update_discrete_states()?;
        *outs.0 = false;
        *outs.1 = false;
        *outs.2 = false;
        *outs.3 = u.values_changed;
        *outs.4 = u.next_event_time.is_some();
        *outs.5 = u.next_event_time.unwrap_or(0.0);
        Ok(Status::Ok)
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    with(instance, Call::EnterContinuousTimeMode, Instance::enter_continuous_time_mode)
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
    with(instance, Call::CompletedIntegratorStep, |_| {
        // SAFETY: per the function's contract.
        *unsafe { out(enterEventMode, "enterEventMode") }? = false;
        // SAFETY: per the function's contract.
        *unsafe { out(terminateSimulation, "terminateSimulation") }? = false;
        Ok(Status::Ok)
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    with(instance, Call::SetTime, |inst| inst.set_time(time))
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
    with(instance, Call::SetContinuousStates, |inst| {
        // SAFETY: per the function's contract.
        inst.set_continuous_states(unsafe { slice(continuousStates, nContinuousStates, "continuousStates[]") }?)
    })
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
    with(instance, Call::GetDerivatives, |inst| {
        // SAFETY: per the function's contract.
        inst.get_derivatives(unsafe { slice_mut(derivatives, nContinuousStates, "derivatives[]") }?)
    })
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
    with(instance, Call::GetEventIndicators, |inst| {
        // SAFETY: per the function's contract.
        inst.get_event_indicators(unsafe { slice_mut(eventIndicators, nEventIndicators, "eventIndicators[]") }?)
    })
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
    with(instance, Call::GetContinuousStates, |inst| {
        // SAFETY: per the function's contract.
        inst.get_continuous_states(unsafe { slice_mut(continuousStates, nContinuousStates, "continuousStates[]") }?)
    })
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
    with(instance, Call::GetNominalsOfContinuousStates, |inst| {
        // SAFETY: per the function's contract.
        inst.get_nominals(unsafe { slice_mut(nominals, nContinuousStates, "nominals[]") }?)
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `nEventIndicators` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    with(instance, Call::GetNumberOfEventIndicators, |_| {
        // SAFETY: per the function's contract.
        *unsafe { out(nEventIndicators, "nEventIndicators") }? = INDICATORS.len();
        Ok(Status::Ok)
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU; `nContinuousStates` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    with(instance, Call::GetNumberOfContinuousStates, |_| {
        // SAFETY: per the function's contract.
        *unsafe { out(nContinuousStates, "nContinuousStates") }? = STATES.len();
        Ok(Status::Ok)
    })
}

/// # Safety
/// `instance` must be null or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    with(instance, Call::EnterStepMode, |inst| {
        inst.model.state = crate::state_machine::MachineState::StepComplete;
        Ok(Status::Ok)
    })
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
    refused(
        instance,
        Call::GetOutputDerivatives,
        "this FMU provides no output derivatives (maxOutputDerivativeOrder = 0)",
    )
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
    with(instance, Call::DoStep, |inst| {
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
    })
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
    refused(instance, Call::ActivateModelPartition, "this FMU has no Scheduled Execution interface")
}
