//! The exported FMI 2.0 functions: all 25 common and 9 Co-Simulation functions, with the
//! standard's names and signatures. Every body runs inside `catch_unwind`: a panic becomes
//! fmi2Fatal with a log message and puts the instance into `fatal`. Null pointers and
//! impossible sizes are errors. The logic lives in [`crate::instance::Instance`].

#![allow(non_snake_case)] // the standard's parameter names

use crate::fmi2::*;
use crate::instance::{Access, Instance, Model};
use crate::log::{Category, Flags, Logger};
use crate::model_description::{guid, guid_bytes};
use crate::serialize;
use crate::state_machine::{Call, MachineState};
use std::any::Any;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

/// The allocation behind an `fmi2FMUstate`.
struct FmuState {
    magic: u64,
    model: Model,
}

const STATE_MAGIC: u64 = 0x4156_5349_4d53_5431; // "AVSIMST1"

fn panic_text(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Runs `f`; a panic becomes fmi2Fatal, logged, and the instance `c` (if any) goes to `fatal`.
fn guard(c: fmi2Component, call: &str, f: impl FnOnce() -> fmi2Status) -> fmi2Status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(s) => s,
        Err(p) => {
            let text = panic_text(p.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: `c` is null or an instance from fmi2Instantiate (the standard's contract);
                // the closure that panicked no longer borrows it.
                if let Some(inst) = unsafe { (c as *mut Instance).as_mut() } {
                    inst.model.state = MachineState::Fatal;
                    inst.logger.log(
                        Status::Fatal,
                        Category::StatusError,
                        &format!("{call}: internal error (panic): {text}"),
                    );
                }
            }));
            fmi2Fatal
        }
    }
}

/// Runs `body` on the instance `c` under the state machine.
fn with(c: fmi2Component, call: Call, body: impl FnOnce(&mut Instance) -> Result<Status, String>) -> fmi2Status {
    guard(c, call.name(), || {
        // SAFETY: as in `guard`.
        match unsafe { (c as *mut Instance).as_mut() } {
            None => fmi2Error,
            Some(inst) => inst.call(call, body).code(),
        }
    })
}

/// A slice from a C array; `n = 0` needs no pointer.
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` readable values.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL but its length is {n}"));
    }
    if n > isize::MAX as usize / size_of::<T>().max(1) {
        return Err(format!("length {n} of {what} is impossible"));
    }
    // SAFETY: non-null, length checked, validity per the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice`], writable.
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` writable values.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what} is NULL but its length is {n}"));
    }
    if n > isize::MAX as usize / size_of::<T>().max(1) {
        return Err(format!("length {n} of {what} is impossible"));
    }
    // SAFETY: non-null, length checked, validity per the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string argument, or an error naming it.
///
/// # Safety
/// `p` must be null or a NUL-terminated string.
unsafe fn c_str<'a>(p: *const c_char, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| format!("{what} is not UTF-8"))
}

/// The FMU state behind `s`, checked to be one of ours.
///
/// # Safety
/// `s` must be null or a pointer this FMU returned as an `fmi2FMUstate`.
unsafe fn fmu_state<'a>(s: fmi2FMUstate) -> Result<&'a mut FmuState, String> {
    // SAFETY: per the caller's contract.
    match unsafe { (s as *mut FmuState).as_mut() } {
        None => Err("the FMU state is NULL".into()),
        Some(st) if st.magic == STATE_MAGIC => Ok(st),
        Some(_) => Err("the pointer is not an FMU state of this FMU (or was freed)".into()),
    }
}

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
                cb.logger,
                cb.componentEnvironment,
                &shown,
                Status::Error,
                Category::StatusError,
                &format!("fmi2Instantiate: {msg}"),
            );
            ptr::null_mut()
        };
        let name = match name {
            Ok("") => return fail("instanceName is empty"),
            Ok(n) => n,
            Err(e) => return fail(&e),
        };
        if fmuType != fmi2CoSimulation {
            return fail(&format!("fmuType = {fmuType}: this FMU supports Co-Simulation (fmi2CoSimulation = 1) only"));
        }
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
            callback: cb.logger,
            env: cb.componentEnvironment,
            instance_name: CString::new(name).unwrap_or_default(),
            flags: Flags::at_instantiation(loggingOn != fmi2False),
        };
        Box::into_raw(Box::new(Instance::new(logger, loggingOn != fmi2False))) as fmi2Component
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

/// Reads values of one access type into a C array.
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements.
unsafe fn get_into<T>(
    c: fmi2Component,
    call: Call,
    access: Access,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    conv: fn(f64) -> T,
) -> fmi2Status {
    with(c, call, |inst| {
        // SAFETY: per the caller's contract.
        let vrs = unsafe { slice(vr, nvr, "vr[]") }?;
        // SAFETY: per the caller's contract.
        let out = unsafe { slice_mut(value, nvr, "value[]") }?;
        inst.get(access, vrs, &mut |k, v| out[k] = conv(v))
    })
}

/// Sets values of one access type from a C array.
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements.
unsafe fn set_from<T: Copy>(
    c: fmi2Component,
    call: Call,
    access: Access,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    conv: fn(T) -> f64,
) -> fmi2Status {
    with(c, call, |inst| {
        // SAFETY: per the caller's contract.
        let vrs = unsafe { slice(vr, nvr, "vr[]") }?;
        // SAFETY: per the caller's contract.
        let vals = unsafe { slice(value, nvr, "value[]") }?;
        inst.set(access, vrs, &|k| conv(vals[k]))
    })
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
    unsafe { get_into(c, Call::GetReal, Access::Real, vr, nvr, value, |v| v) }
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
    unsafe { get_into(c, Call::GetInteger, Access::Integer, vr, nvr, value, |v| v as fmi2Integer) }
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
        get_into(c, Call::GetBoolean, Access::Boolean, vr, nvr, value, |v| if v != 0.0 { fmi2True } else { fmi2False })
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
    unsafe { get_into(c, Call::GetString, Access::String, vr, nvr, value, |_| ptr::null()) }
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
    unsafe { set_from(c, Call::SetReal, Access::Real, vr, nvr, value, |v| v) }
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
    unsafe { set_from(c, Call::SetInteger, Access::Integer, vr, nvr, value, |v| v as f64) }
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
    unsafe { set_from(c, Call::SetBoolean, Access::Boolean, vr, nvr, value, |v| v as f64) }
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
    unsafe { set_from(c, Call::SetString, Access::String, vr, nvr, value, |_| f64::NAN) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or point to a state
/// pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    with(c, Call::GetFMUstate, |inst| {
        // SAFETY: per the function's contract.
        let slot = unsafe { FMUstate.as_mut() }.ok_or("FMUstate is NULL")?;
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(FmuState { magic: STATE_MAGIC, model: inst.model })) as fmi2FMUstate;
        } else {
            // SAFETY: a non-null state pointer must be one this FMU returned.
            unsafe { fmu_state(*slot) }?.model = inst.model;
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with(c, Call::SetFMUstate, |inst| {
        // SAFETY: per the function's contract.
        inst.model = unsafe { fmu_state(FMUstate) }?.model;
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be null or an instance of this FMU; `FMUstate` must be null or point to a state
/// pointer (NULL, or a state of this FMU).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    with(c, Call::FreeFMUstate, |_| {
        // SAFETY: per the function's contract.
        let slot = unsafe { FMUstate.as_mut() }.ok_or("FMUstate is NULL")?;
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        // SAFETY: a non-null state pointer must be one this FMU returned.
        let st = unsafe { fmu_state(*slot) }?;
        st.magic = 0;
        // SAFETY: allocated by Box in fmi2GetFMUstate or fmi2DeSerializeFMUstate.
        drop(unsafe { Box::from_raw(*slot as *mut FmuState) });
        *slot = ptr::null_mut();
        Ok(Status::Ok)
    })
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
    with(c, Call::SerializedFMUstateSize, |_| {
        // SAFETY: per the function's contract.
        let st = unsafe { fmu_state(FMUstate) }?;
        // SAFETY: per the function's contract.
        let out = unsafe { size.as_mut() }.ok_or("size is NULL")?;
        *out = serialize::to_bytes(&st.model, guid_bytes())?.len();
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
    with(c, Call::SerializeFMUstate, |_| {
        // SAFETY: per the function's contract.
        let st = unsafe { fmu_state(FMUstate) }?;
        let bytes = serialize::to_bytes(&st.model, guid_bytes())?;
        if size != bytes.len() {
            return Err(format!(
                "size = {size}, but the state serializes to {} bytes (ask fmi2SerializedFMUstateSize)",
                bytes.len()
            ));
        }
        // SAFETY: per the function's contract.
        let out = unsafe { slice_mut(serializedState as *mut u8, size, "serializedState[]") }?;
        out.copy_from_slice(&bytes);
        Ok(Status::Ok)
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
    with(c, Call::DeSerializeFMUstate, |_| {
        // SAFETY: per the function's contract.
        let slot = unsafe { FMUstate.as_mut() }.ok_or("FMUstate is NULL")?;
        // SAFETY: per the function's contract.
        let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState[]") }?;
        let model = serialize::from_bytes(bytes, guid_bytes())?;
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(FmuState { magic: STATE_MAGIC, model })) as fmi2FMUstate;
        } else {
            // SAFETY: a non-null state pointer must be one this FMU returned.
            unsafe { fmu_state(*slot) }?.model = model;
        }
        Ok(Status::Ok)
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
    with(c, Call::GetRealOutputDerivatives, |_| {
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
        let out = unsafe { value.as_mut() }.ok_or("value is NULL")?;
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
    unsafe { status_into(c, Call::GetStatus, s, Access::Integer, value, |_| fmi2OK) }
}

/// # Safety
/// `c` must be null or an instance of this FMU; `value` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { status_into(c, Call::GetRealStatus, s, Access::Real, value, |v| v) }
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
    unsafe { status_into(c, Call::GetIntegerStatus, s, Access::Integer, value, |v| v as fmi2Integer) }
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
        status_into(
            c,
            Call::GetBooleanStatus,
            s,
            Access::Boolean,
            value,
            |v| if v != 0.0 { fmi2True } else { fmi2False },
        )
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
    unsafe { status_into(c, Call::GetStringStatus, s, Access::String, value, |_| ptr::null()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_is_fatal_and_leaves_the_instance_fatal() {
        let logger = Logger {
            callback: None,
            env: ptr::null_mut(),
            instance_name: CString::new("p").unwrap(),
            flags: Flags::all(true),
        };
        let inst = Box::into_raw(Box::new(Instance::new(logger, true)));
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
            fmi2FreeInstance(ptr::null_mut());
        }
    }
}
