//! What the exported functions of both versions share, so that each exported function is a
//! signature and one call of a function here: every body inside `catch_unwind` (a panic becomes
//! a fatal status with a log message and puts the instance into `fatal`), the state machine
//! around the instance core, C arrays and strings turned into checked slices, the checks of an
//! instantiation, the typed get and set functions over one [`Family`] per C type, the Model
//! Exchange arrays, and the registry of the FMU states alive.

use crate::fmi2::{Status, fmi2Error, fmi2Fatal, fmi2Status};
use crate::instance::{FmuState, Instance};
use crate::log::{Callback, Category, Flags, Logger};
use crate::model_description::{token, token_bytes};
use crate::serialize;
use crate::state_machine::{Access, Call, Interface, MachineState, Version};
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;
use std::sync::{Mutex, MutexGuard};

/// Why the FMU refuses fmi2GetRealOutputDerivatives and fmi3GetOutputDerivatives.
pub const NO_OUTPUT_DERIVATIVES: &str = "this FMU provides no output derivatives (maxOutputDerivativeOrder = 0)";

/// Runs `f`; a panic becomes the fatal status, logged, and the instance `c` (if any) goes to
/// `fatal`.
///
/// # Safety
/// `c` must be null or an instance this FMU instantiated and has not freed, not in use by another
/// call at the same time (the standard's contract for every function that takes an instance).
pub unsafe fn guard(c: *mut c_void, call: Call, f: impl FnOnce() -> fmi2Status) -> fmi2Status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(s) => s,
        Err(p) => {
            let text = avalanche_simsol::panic_message(p.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: `c` is null or a live instance (the function's contract); the closure
                // that panicked no longer borrows it.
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
///
/// # Safety
/// As for [`guard`].
pub unsafe fn with(
    c: *mut c_void,
    call: Call,
    body: impl FnOnce(&mut Instance) -> Result<Status, String>,
) -> fmi2Status {
    let run = || {
        // SAFETY: `c` is null or a live instance, not in use elsewhere (the function's contract).
        match unsafe { (c as *mut Instance).as_mut() } {
            None => fmi2Error,
            Some(inst) => inst.call(call, body).code(),
        }
    };
    // SAFETY: per the function's contract.
    unsafe { guard(c, call, run) }
}

/// A call the FMU does not provide, refused with `reason` wherever it is legal.
///
/// # Safety
/// As for [`guard`].
pub unsafe fn refused(c: *mut c_void, call: Call, reason: &'static str) -> fmi2Status {
    // SAFETY: per the function's contract.
    unsafe { with(c, call, |_| Err(reason.into())) }
}

// ---------------------------------------------------------------------------------------------
// Instantiation
// ---------------------------------------------------------------------------------------------

/// fmi2Instantiate and the fmi3Instantiate functions: a new instance of `interface`, or NULL
/// with the reason logged through `callback` (which also tells the version). The instance name
/// must be given, the token be this binary's (FMI 2.0's GUID, FMI 3.0's instantiation token),
/// and `interface` one the FMU provides (`Err`: why not).
///
/// # Safety
/// `instance_name` and `token_arg` must be null or NUL-terminated.
pub unsafe fn instantiate(
    call: &str,
    (callback, env): (Callback, *mut c_void),
    instance_name: *const c_char,
    token_arg: *const c_char,
    logging_on: bool,
    interface: Result<Interface, String>,
) -> *mut c_void {
    let version = match callback {
        Callback::Fmi2(_) => Version::Fmi2,
        Callback::Fmi3(_) => Version::Fmi3,
    };
    // The token's argument, the word a refusal names it by, and the one it shows the right token with.
    let (arg, wrong, right) = match version {
        Version::Fmi2 => ("fmuGUID", "GUID", "GUID "),
        Version::Fmi3 => ("instantiationToken", "instantiationToken", ""),
    };
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per the function's contract.
        let name = unsafe { c_str(instance_name, "instanceName") };
        // The instance name as every later message gives it (a plain string, not a format).
        let shown = CString::new(name.as_ref().map_or("?", |n| n)).unwrap_or_default();
        let fail = |msg: &str| {
            Logger::send(callback, env, &shown, Status::Error, Category::StatusError, &format!("{call}: {msg}"));
            ptr::null_mut()
        };
        match name {
            Ok(n) if n.trim().is_empty() => return fail("instanceName is empty"),
            Ok(_) => {}
            Err(e) => return fail(&e),
        }
        let expected = token(version);
        // SAFETY: per the function's contract.
        match unsafe { c_str(token_arg, arg) } {
            Ok(t) if t == expected => {}
            Ok(t) => {
                return fail(&format!(
                    "wrong {wrong} {t}: this binary has {right}{expected} (modelDescription.xml and binary differ)"
                ));
            }
            Err(e) => return fail(&e),
        }
        let interface = match interface {
            Ok(i) => i,
            Err(e) => return fail(&e),
        };
        let logger = Logger { callback, env, instance_name: shown, flags: Flags::at_instantiation(logging_on) };
        Box::into_raw(Box::new(Instance::new(logger, logging_on, interface))) as *mut c_void
    }));
    made.unwrap_or(ptr::null_mut())
}

/// fmi2FreeInstance, fmi3FreeInstance: always allowed, also in `fatal`, so that no instance
/// leaks.
///
/// # Safety
/// `c` must be null or an instance of this FMU, not used after this call.
pub unsafe fn free_instance(c: *mut c_void) {
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: an instance from the instantiation, given back once.
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }));
    }
}

/// fmi2SetDebugLogging, fmi3SetDebugLogging.
///
/// # Safety
/// `categories` must hold `n` C strings.
pub unsafe fn set_debug_logging(c: *mut c_void, on: bool, n: usize, categories: *const *const c_char) -> fmi2Status {
    let body = |inst: &mut Instance| {
        // SAFETY: per the function's contract.
        let cats = unsafe { slice(categories, n, "categories[]") }?;
        let mut names = Vec::with_capacity(cats.len());
        for (k, p) in cats.iter().enumerate() {
            // SAFETY: each entry is a C string per the contract.
            names.push(unsafe { c_str(*p, &format!("categories[{k}]")) }?);
        }
        inst.set_debug_logging(on, &names)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::SetDebugLogging, body) }
}

// ---------------------------------------------------------------------------------------------
// Getting and setting variables
// ---------------------------------------------------------------------------------------------

/// A type family of the get and set functions: its C type, the [`Access`] by which the state
/// machine and the instance core know it, and how the core's numbers become C values and back.
pub trait Family {
    type C: Copy;
    const ACCESS: Access;
    fn to_c(v: f64) -> Self::C;
    fn to_number(v: Self::C) -> f64;
}

/// The families, one type each.
pub mod family {
    use super::Family;
    use crate::fmi2::{fmi2Boolean, fmi2False, fmi2True};
    use crate::state_machine::Access;
    use std::ffi::c_char;
    use std::ptr;

    /// The number families with C's conversions (to the integer types saturating). `Int32` is
    /// also FMI 2.0's Integer (both an `int`), `Float64` FMI 2.0's Real.
    macro_rules! numbers {
        ($($family:ident: $c:ty),* $(,)?) => {$(
            pub struct $family;
            impl Family for $family {
                type C = $c;
                const ACCESS: Access = Access::$family;
                fn to_c(v: f64) -> $c {
                    v as $c
                }
                fn to_number(v: $c) -> f64 {
                    v as f64
                }
            }
        )*};
    }

    numbers!(
        Float64: f64,
        Float32: f32,
        Int8: i8,
        UInt8: u8,
        Int16: i16,
        UInt16: u16,
        Int32: i32,
        UInt32: u32,
        Int64: i64,
        UInt64: u64,
    );

    /// The families of which the FMU has no variable: the instance core refuses each of their
    /// value references before a value is converted, so these conversions only stand in.
    macro_rules! absent {
        ($($family:ident: $c:ty = $none:expr),* $(,)?) => {$(
            pub struct $family;
            impl Family for $family {
                type C = $c;
                const ACCESS: Access = Access::$family;
                fn to_c(_: f64) -> $c {
                    $none
                }
                fn to_number(_: $c) -> f64 {
                    f64::NAN
                }
            }
        )*};
    }

    absent!(String: *const c_char = ptr::null(), Binary: *const u8 = ptr::null(), Clock: bool = false);

    /// FMI 3.0 Boolean: C's `bool`.
    pub struct Boolean;

    impl Family for Boolean {
        type C = bool;
        const ACCESS: Access = Access::Boolean;
        fn to_c(v: f64) -> bool {
            v != 0.0
        }
        fn to_number(v: bool) -> f64 {
            if v { 1.0 } else { 0.0 }
        }
    }

    /// FMI 2.0 Boolean: an `int`, fmi2True or fmi2False.
    pub struct Fmi2Boolean;

    impl Family for Fmi2Boolean {
        type C = fmi2Boolean;
        const ACCESS: Access = Access::Boolean;
        fn to_c(v: f64) -> fmi2Boolean {
            if v != 0.0 { fmi2True } else { fmi2False }
        }
        fn to_number(v: fmi2Boolean) -> f64 {
            v as f64
        }
    }
}

/// The value references of a get or set call of `nvalue` values, one per reference.
///
/// # Safety
/// `vr` must hold `nvr` elements.
unsafe fn value_references<'a>(vr: *const u32, nvr: usize, nvalue: usize) -> Result<&'a [u32], String> {
    if nvalue != nvr {
        return Err(format!("nValues = {nvalue}, but {nvr} value references of scalar variables were given"));
    }
    // SAFETY: per the function's contract.
    unsafe { slice(vr, nvr, "vr[]") }
}

/// fmi2Get{Real, Integer, Boolean, String}, fmi3Get{Float64, …, Clock}: the values of family
/// `F`, one per value reference, into `value`.
///
/// # Safety
/// As for [`guard`]; `vr` must hold `nvr` and `value` `nvalue` elements.
pub unsafe fn get<F: Family>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut F::C,
    nvalue: usize,
) -> fmi2Status {
    let body = |inst: &mut Instance| {
        // SAFETY: per the function's contract.
        let (vrs, out) = unsafe { (value_references(vr, nvr, nvalue)?, slice_mut(value, nvalue, "value[]")?) };
        inst.get(F::ACCESS, vrs, &mut |k, v| out[k] = F::to_c(v))
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::Get(F::ACCESS), body) }
}

/// fmi2Set{Real, Integer, Boolean, String}, fmi3Set{Float64, …, Clock}: the values of family `F`,
/// one per value reference.
///
/// # Safety
/// As for [`guard`]; `vr` must hold `nvr` and `value` `nvalue` elements.
pub unsafe fn set<F: Family>(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const F::C,
    nvalue: usize,
) -> fmi2Status {
    let body = |inst: &mut Instance| {
        // SAFETY: per the function's contract.
        let (vrs, vals) = unsafe { (value_references(vr, nvr, nvalue)?, slice(value, nvalue, "value[]")?) };
        inst.set(F::ACCESS, vrs, &|k| F::to_number(vals[k]))
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::Set(F::ACCESS), body) }
}

// ---------------------------------------------------------------------------------------------
// Model Exchange
// ---------------------------------------------------------------------------------------------

/// fmi2SetContinuousStates, fmi3SetContinuousStates; `what` names the array.
///
/// # Safety
/// As for [`guard`]; `x` must hold `nx` values.
pub unsafe fn set_continuous_states(c: *mut c_void, x: *const f64, nx: usize, what: &str) -> fmi2Status {
    // SAFETY: per the function's contract.
    let body = |inst: &mut Instance| inst.set_continuous_states(unsafe { slice(x, nx, what) }?);
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::SetContinuousStates, body) }
}

/// The calls that fill an array of `n` values with `fill` (the continuous states, their
/// derivatives, the event indicators, the nominals); `what` names the array.
///
/// # Safety
/// As for [`guard`]; `p` must hold `n` writable values.
pub unsafe fn fill(
    c: *mut c_void,
    call: Call,
    p: *mut f64,
    n: usize,
    what: &str,
    fill: impl FnOnce(&Instance, &mut [f64]) -> Result<Status, String>,
) -> fmi2Status {
    // SAFETY: per the function's contract.
    let body = |inst: &mut Instance| fill(inst, unsafe { slice_mut(p, n, what) }?);
    // SAFETY: per the function's contract.
    unsafe { with(c, call, body) }
}

/// fmi2CompletedIntegratorStep, fmi3CompletedIntegratorStep: the FMU has no step events, so
/// both flags are false (in the Boolean family `B` of the version).
///
/// # Safety
/// As for [`guard`]; `enter_event_mode` and `terminate` must be null or writable.
pub unsafe fn completed_integrator_step<B: Family>(
    c: *mut c_void,
    enter_event_mode: *mut B::C,
    terminate: *mut B::C,
) -> fmi2Status {
    let body = |_: &mut Instance| {
        // SAFETY: per the function's contract.
        *unsafe { out(enter_event_mode, "enterEventMode") }? = B::to_c(0.0);
        // SAFETY: per the function's contract.
        *unsafe { out(terminate, "terminateSimulation") }? = B::to_c(0.0);
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::CompletedIntegratorStep, body) }
}

/// fmi2GetDirectionalDerivative and fmi3GetDirectionalDerivative (`adjoint` false:
/// `out = J seed`, with `seed` per known and `out` per unknown) and fmi3GetAdjointDerivative
/// (`adjoint` true: `out = seedᵀ J`, `seed` per unknown, `out` per known), J the partial
/// derivatives of the unknowns by the knowns ([`Instance::partials`]).
///
/// # Safety
/// As for [`guard`]; the arrays must hold as many elements as their lengths say.
pub unsafe fn partial_derivatives(
    c: *mut c_void,
    call: Call,
    (unknowns, n_unknowns): (*const u32, usize),
    (knowns, n_knowns): (*const u32, usize),
    (seed, n_seed): (*const f64, usize),
    (out, n_out): (*mut f64, usize),
    adjoint: bool,
) -> fmi2Status {
    let body = |inst: &mut Instance| {
        let (rows, cols) = (n_unknowns, n_knowns);
        let (n_in, n_res) = if adjoint { (rows, cols) } else { (cols, rows) };
        if n_seed != n_in || n_out != n_res {
            return Err(format!(
                "{n_unknowns} unknowns and {n_knowns} knowns need {n_in} seed values and {n_res} results, not {n_seed} and {n_out}"
            ));
        }
        // SAFETY: per the function's contract.
        let (u, k, seed, out) = unsafe {
            (
                slice(unknowns, n_unknowns, "unknowns[]")?,
                slice(knowns, n_knowns, "knowns[]")?,
                slice(seed, n_seed, "seed[]")?,
                slice_mut(out, n_out, "sensitivity[]")?,
            )
        };
        if let Some(i) = seed.iter().position(|v| !v.is_finite()) {
            return Err(format!("seed[{i}] = {} is not finite", seed[i]));
        }
        let j = inst.partials(u, k)?;
        for (r, o) in out.iter_mut().enumerate() {
            *o = if adjoint {
                (0..rows).map(|i| seed[i] * j[i * cols + r]).sum()
            } else {
                (0..cols).map(|l| j[r * cols + l] * seed[l]).sum()
            };
        }
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, call, body) }
}

/// The answers of fmi2NewDiscreteStates and fmi3UpdateDiscreteStates.
pub struct DiscreteStates {
    /// In the standard's order: the discrete states need another update, terminate the
    /// simulation, the nominals of the continuous states changed, their values changed, the
    /// next event time is defined.
    pub flags: [bool; 5],
    /// The next event time (0 when none is defined).
    pub next_event_time: f64,
}

/// The discrete-state update of `inst`: one update is always enough, the FMU never terminates
/// the simulation, and the nominals of its states never change.
pub fn update_discrete_states(inst: &mut Instance) -> Result<DiscreteStates, String> {
    let u = inst.update_discrete_states()?;
    Ok(DiscreteStates {
        flags: [false, false, false, u.values_changed, u.next_event_time.is_some()],
        next_event_time: u.next_event_time.unwrap_or(0.0),
    })
}

// ---------------------------------------------------------------------------------------------
// C arrays, strings and out-parameters
// ---------------------------------------------------------------------------------------------

/// That a C array of `n > 0` values at `p` can be a slice.
fn check_array<T>(p: *const T, n: usize, what: &str) -> Result<(), String> {
    if p.is_null() {
        return Err(format!("{what} is NULL but its length is {n}"));
    }
    if n > isize::MAX as usize / size_of::<T>().max(1) {
        return Err(format!("length {n} of {what} is impossible"));
    }
    Ok(())
}

/// A slice from a C array; `n = 0` needs no pointer.
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` readable values.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what)?;
    // SAFETY: non-null, length checked, validity per the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice()`], writable.
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` writable values.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, what)?;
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

// ---------------------------------------------------------------------------------------------
// FMU states
// ---------------------------------------------------------------------------------------------

/// The FMU states alive, each under its handle: the number a host holds as its `fmi2FMUstate` /
/// `fmi3FMUState` pointer. The FMU never reads memory through a state pointer a host gives it:
/// it looks the number up here, so a freed state, a pointer that never was one and a state freed
/// twice are errors, never a read of freed memory. Handles are never reused. The registry
/// frees its storage when the last state is freed (no process-wide heap is left behind,
/// [`crate::inline`]).
struct LiveStates {
    /// The handle of the next state (handles count up from 1; 0 is NULL).
    next: usize,
    /// The states alive, sorted by handle (each new one has the largest).
    states: Vec<(usize, FmuState)>,
}

static LIVE_STATES: Mutex<LiveStates> = Mutex::new(LiveStates { next: 1, states: Vec::new() });

fn live_states() -> MutexGuard<'static, LiveStates> {
    // A panic while the lock was held left the registry whole (each change is one push or remove).
    LIVE_STATES.lock().unwrap_or_else(|e| e.into_inner())
}

impl LiveStates {
    fn position(&self, handle: *mut c_void) -> Result<usize, String> {
        if handle.is_null() {
            return Err("the FMU state is NULL".into());
        }
        self.states
            .binary_search_by_key(&(handle as usize), |(h, _)| *h)
            .map_err(|_| "the pointer is not an FMU state of this FMU that is alive (freed, or never one)".into())
    }

    /// A copy of the state `handle`.
    fn get(&self, handle: *mut c_void) -> Result<FmuState, String> {
        Ok(self.states[self.position(handle)?].1)
    }
}

/// The FMU state of an instance of the same interface.
fn same_interface(inst: &Instance, st: FmuState) -> Result<FmuState, String> {
    if st.interface != inst.model.interface {
        return Err(format!(
            "the FMU state was taken from an {} instance, this one is {}",
            st.interface.name(),
            inst.model.interface.name()
        ));
    }
    Ok(st)
}

/// `model` into the state of `slot`: a new state when it is null, else the (live) state it names,
/// which must be of `inst`'s interface.
fn store(inst: &Instance, slot: &mut *mut c_void, model: FmuState) -> Result<Status, String> {
    let mut live = live_states();
    if slot.is_null() {
        let handle = live.next;
        live.next += 1;
        live.states.push((handle, model));
        *slot = handle as *mut c_void;
    } else {
        let k = live.position(*slot)?;
        same_interface(inst, live.states[k].1)?;
        live.states[k].1 = model;
    }
    Ok(Status::Ok)
}

/// fmi2GetFMUstate / fmi3GetFMUState: a new state into a null slot, or an existing one updated.
///
/// # Safety
/// As for [`guard`]; `slot` must be null or point to a writable state pointer.
pub unsafe fn get_state(c: *mut c_void, slot: *mut *mut c_void) -> fmi2Status {
    let body = |inst: &mut Instance| {
        // SAFETY: per the function's contract.
        let slot = unsafe { out(slot, "FMUstate") }?;
        store(inst, slot, inst.model)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::GetFMUState, body) }
}

/// fmi2SetFMUstate / fmi3SetFMUState.
///
/// # Safety
/// As for [`guard`].
pub unsafe fn set_state(c: *mut c_void, s: *mut c_void) -> fmi2Status {
    let body = |inst: &mut Instance| {
        let model = same_interface(inst, live_states().get(s)?)?;
        inst.restore(model);
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::SetFMUState, body) }
}

/// fmi2FreeFMUstate / fmi3FreeFMUState.
///
/// # Safety
/// As for [`guard`]; `slot` must be null or point to a writable state pointer.
pub unsafe fn free_state(c: *mut c_void, slot: *mut *mut c_void) -> fmi2Status {
    let body = |_: &mut Instance| {
        // SAFETY: per the function's contract.
        let slot = unsafe { out(slot, "FMUstate") }?;
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        let mut live = live_states();
        let k = live.position(*slot)?;
        live.states.remove(k);
        if live.states.is_empty() {
            live.states = Vec::new();
        }
        *slot = ptr::null_mut();
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::FreeFMUState, body) }
}

/// The serialized bytes of the state `s`.
fn state_bytes(inst: &Instance, s: *mut c_void) -> Result<Vec<u8>, String> {
    let st = live_states().get(s)?;
    serialize::to_bytes(&st, token_bytes(inst.version()))
}

/// fmi2SerializedFMUstateSize / fmi3SerializedFMUStateSize.
///
/// # Safety
/// `s` must be null or a state of this FMU; `size` null or writable.
pub unsafe fn serialized_size(c: *mut c_void, s: *mut c_void, size: *mut usize) -> fmi2Status {
    let body = |inst: &mut Instance| {
        let n = state_bytes(inst, s)?.len();
        // SAFETY: per the function's contract.
        *unsafe { out(size, "size") }? = n;
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::SerializedFMUStateSize, body) }
}

/// fmi2SerializeFMUstate / fmi3SerializeFMUState.
///
/// # Safety
/// `s` must be null or a state of this FMU; `buf` must hold `size` writable bytes.
pub unsafe fn serialize_state(c: *mut c_void, s: *mut c_void, buf: *mut u8, size: usize) -> fmi2Status {
    let body = |inst: &mut Instance| {
        let bytes = state_bytes(inst, s)?;
        if size != bytes.len() {
            return Err(format!(
                "size = {size}, but the state serializes to {} bytes (ask for the serialized state's size first)",
                bytes.len()
            ));
        }
        // SAFETY: per the function's contract.
        unsafe { slice_mut(buf, size, "serializedState[]") }?.copy_from_slice(&bytes);
        Ok(Status::Ok)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::SerializeFMUState, body) }
}

/// fmi2DeSerializeFMUstate / fmi3DeserializeFMUState.
///
/// # Safety
/// `bytes` must hold `size` bytes; `slot` must be null or point to a state pointer (null, or a
/// state of this FMU).
pub unsafe fn deserialize_state(c: *mut c_void, bytes: *const u8, size: usize, slot: *mut *mut c_void) -> fmi2Status {
    let body = |inst: &mut Instance| {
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
        store(inst, slot, model)
    };
    // SAFETY: per the function's contract.
    unsafe { with(c, Call::DeserializeFMUState, body) }
}
