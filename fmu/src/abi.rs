//! What the exported functions of both versions share: every body inside `catch_unwind` (a
//! panic becomes a fatal status with a log message and puts the instance into `fatal`), the
//! state machine around the instance core, C arrays and strings turned into checked slices, and
//! the allocation behind an FMU state pointer.

use crate::fmi2::{Status, fmi2Error, fmi2Fatal, fmi2Status};
use crate::instance::{Instance, Snapshot};
use crate::log::Category;
use crate::model_description::token_bytes;
use crate::serialize;
use crate::state_machine::{Access, Call, MachineState};
use std::any::Any;
use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

/// The allocation behind an FMU state pointer.
pub struct FmuState {
    magic: u64,
    pub model: Snapshot,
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

/// Runs `f`; a panic becomes the fatal status, logged, and the instance `c` (if any) goes to
/// `fatal`.
pub fn guard(c: *mut c_void, call: Call, f: impl FnOnce() -> fmi2Status) -> fmi2Status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(s) => s,
        Err(p) => {
            let text = panic_text(p.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: `c` is null or an instance from the instantiation (the standard's
                // contract); the closure that panicked no longer borrows it.
                if let Some(inst) = unsafe { (c as *mut Instance).as_mut() } {
                    inst.model.state = MachineState::Fatal;
                    let name = call.name(inst.version());
                    inst.logger.log(
                        Status::Fatal,
                        Category::StatusError,
                        &format!("{name}: internal error (panic): {text}"),
                    );
                }
            }));
            fmi2Fatal
        }
    }
}

/// Runs `body` on the instance `c` under the state machine.
pub fn with(c: *mut c_void, call: Call, body: impl FnOnce(&mut Instance) -> Result<Status, String>) -> fmi2Status {
    guard(c, call, || {
        // SAFETY: as in `guard`.
        match unsafe { (c as *mut Instance).as_mut() } {
            None => fmi2Error,
            Some(inst) => inst.call(call, body).code(),
        }
    })
}

/// Reads values of one type family into a C array of `nvalue` elements (one per value reference).
///
/// # Safety
/// `vr` must hold `nvr` and `value` `nvalue` elements.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_into<T>(
    c: *mut c_void,
    call: Call,
    access: Access,
    vr: *const u32,
    nvr: usize,
    value: *mut T,
    nvalue: usize,
    conv: fn(f64) -> T,
) -> fmi2Status {
    with(c, call, |inst| {
        if nvalue != nvr {
            return Err(format!("nValues = {nvalue}, but {nvr} value references of scalar variables were given"));
        }
        // SAFETY: per the caller's contract.
        let vrs = unsafe { slice(vr, nvr, "vr[]") }?;
        // SAFETY: per the caller's contract.
        let out = unsafe { slice_mut(value, nvalue, "value[]") }?;
        inst.get(access, vrs, &mut |k, v| out[k] = conv(v))
    })
}

/// Sets values of one type family from a C array of `nvalue` elements.
///
/// # Safety
/// `vr` must hold `nvr` and `value` `nvalue` elements.
#[allow(clippy::too_many_arguments)]
pub unsafe fn set_from<T: Copy>(
    c: *mut c_void,
    call: Call,
    access: Access,
    vr: *const u32,
    nvr: usize,
    value: *const T,
    nvalue: usize,
    conv: fn(T) -> f64,
) -> fmi2Status {
    with(c, call, |inst| {
        if nvalue != nvr {
            return Err(format!("nValues = {nvalue}, but {nvr} value references of scalar variables were given"));
        }
        // SAFETY: per the caller's contract.
        let vrs = unsafe { slice(vr, nvr, "vr[]") }?;
        // SAFETY: per the caller's contract.
        let vals = unsafe { slice(value, nvalue, "value[]") }?;
        inst.set(access, vrs, &|k| conv(vals[k]))
    })
}

/// A slice from a C array; `n = 0` needs no pointer.
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` readable values.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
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
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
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
pub unsafe fn c_str<'a>(p: *const c_char, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| format!("{what} is not UTF-8"))
}

/// An out-parameter, or an error naming it.
///
/// # Safety
/// `p` must be null or writable.
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, String> {
    // SAFETY: per the caller's contract.
    unsafe { p.as_mut() }.ok_or_else(|| format!("{what} is NULL"))
}

/// The FMU state behind `s`, checked to be one of ours.
///
/// # Safety
/// `s` must be null or a pointer this FMU returned as an FMU state.
pub unsafe fn fmu_state<'a>(s: *mut c_void) -> Result<&'a mut FmuState, String> {
    // SAFETY: per the caller's contract.
    match unsafe { (s as *mut FmuState).as_mut() } {
        None => Err("the FMU state is NULL".into()),
        Some(st) if st.magic == STATE_MAGIC => Ok(st),
        Some(_) => Err("the pointer is not an FMU state of this FMU (or was freed)".into()),
    }
}

/// The FMU state of an instance of the same interface.
fn same_interface<'a>(inst: &Instance, st: &'a mut FmuState) -> Result<&'a mut FmuState, String> {
    if st.model.interface != inst.model.interface {
        return Err(format!(
            "the FMU state was taken from an {} instance, this one is {}",
            st.model.interface.name(),
            inst.model.interface.name()
        ));
    }
    Ok(st)
}

/// fmi2GetFMUstate / fmi3GetFMUState: a new state into a null slot, or an existing one updated.
///
/// # Safety
/// `slot` must be null or point to a state pointer (null, or a state of this FMU).
pub unsafe fn get_state(inst: &mut Instance, slot: *mut *mut c_void) -> Result<Status, String> {
    // SAFETY: per the function's contract.
    let slot = unsafe { out(slot, "FMUstate") }?;
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(FmuState { magic: STATE_MAGIC, model: inst.model })) as *mut c_void;
    } else {
        // SAFETY: a non-null state pointer must be one this FMU returned.
        same_interface(inst, unsafe { fmu_state(*slot) }?)?.model = inst.model;
    }
    Ok(Status::Ok)
}

/// fmi2SetFMUstate / fmi3SetFMUState.
///
/// # Safety
/// `s` must be null or a state of this FMU.
pub unsafe fn set_state(inst: &mut Instance, s: *mut c_void) -> Result<Status, String> {
    // SAFETY: per the function's contract.
    inst.model = same_interface(inst, unsafe { fmu_state(s) }?)?.model;
    Ok(Status::Ok)
}

/// fmi2FreeFMUstate / fmi3FreeFMUState.
///
/// # Safety
/// `slot` must be null or point to a state pointer (null, or a state of this FMU).
pub unsafe fn free_state(slot: *mut *mut c_void) -> Result<Status, String> {
    // SAFETY: per the function's contract.
    let slot = unsafe { out(slot, "FMUstate") }?;
    if slot.is_null() {
        return Ok(Status::Ok);
    }
    // SAFETY: a non-null state pointer must be one this FMU returned.
    let st = unsafe { fmu_state(*slot) }?;
    st.magic = 0;
    // SAFETY: allocated by Box in get_state or deserialize_state.
    drop(unsafe { Box::from_raw(*slot as *mut FmuState) });
    *slot = ptr::null_mut();
    Ok(Status::Ok)
}

/// The serialized bytes of a state.
///
/// # Safety
/// `s` must be null or a state of this FMU.
pub unsafe fn state_bytes(inst: &Instance, s: *mut c_void) -> Result<Vec<u8>, String> {
    // SAFETY: per the function's contract.
    let st = unsafe { fmu_state(s) }?;
    serialize::to_bytes(&st.model, token_bytes(inst.version()))
}

/// fmi2SerializeFMUstate / fmi3SerializeFMUState.
///
/// # Safety
/// `s` must be null or a state of this FMU; `buf` must hold `size` writable bytes.
pub unsafe fn serialize_state(inst: &Instance, s: *mut c_void, buf: *mut u8, size: usize) -> Result<Status, String> {
    // SAFETY: per the function's contract.
    let bytes = unsafe { state_bytes(inst, s) }?;
    if size != bytes.len() {
        return Err(format!(
            "size = {size}, but the state serializes to {} bytes (ask for the serialized state's size first)",
            bytes.len()
        ));
    }
    // SAFETY: per the function's contract.
    unsafe { slice_mut(buf, size, "serializedState[]") }?.copy_from_slice(&bytes);
    Ok(Status::Ok)
}

/// fmi2DeSerializeFMUstate / fmi3DeserializeFMUState.
///
/// # Safety
/// `bytes` must hold `size` bytes; `slot` must be null or point to a state pointer (null, or a
/// state of this FMU).
pub unsafe fn deserialize_state(
    inst: &mut Instance,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> Result<Status, String> {
    // SAFETY: per the function's contract.
    let slot = unsafe { out(slot, "FMUstate") }?;
    // SAFETY: per the function's contract.
    let bytes = unsafe { slice(bytes, size, "serializedState[]") }?;
    let model = serialize::from_bytes(bytes, token_bytes(inst.version()))?;
    if model.interface != inst.model.interface {
        return Err(format!(
            "the serialized state is of an {} instance, this one is {}",
            model.interface.name(),
            inst.model.interface.name()
        ));
    }
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(FmuState { magic: STATE_MAGIC, model })) as *mut c_void;
    } else {
        // SAFETY: a non-null state pointer must be one this FMU returned.
        unsafe { fmu_state(*slot) }?.model = model;
    }
    Ok(Status::Ok)
}
