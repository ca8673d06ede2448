//! The body of every exported FMI 2.0 function, generic over the model: checks the
//! host's arguments ([`super::checks`]), resolves the instance or state
//! ([`super::handle`]) and delegates to [`Instance`].

use std::ffi::{CString, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::checks::*;
use super::handle::*;
use super::logger::CLogger;
use super::types::*;
use crate::Model;
use crate::instance::{Func, Instance, Interface, Standard, Status, StatusKind, state};
use crate::logging::{Logger, NullLogger};
use crate::vars::Category;

/// Why `fmi2Instantiate` refuses an `fmuType` that is neither value of `fmi2Type`. The C
/// enum travels as an `int`; a negative one arrives here as its two's complement.
pub(super) fn fmu_type_message(fmu_type: fmi2Type, model_exchange: bool) -> String {
    let signed = fmu_type as c_int;
    let value = if signed < 0 { format!("{fmu_type} ({signed} as a signed C int)") } else { format!("{fmu_type}") };
    let supports = if model_exchange { "this FMU supports both" } else { "this FMU supports fmi2CoSimulation only" };
    format!(
        "argument fmuType = {value} is not an fmi2Type: expected fmi2ModelExchange = {FMI2_MODEL_EXCHANGE} or fmi2CoSimulation = {FMI2_CO_SIMULATION} ({supports})"
    )
}

// ---- instantiation: the arguments both standards share -----------------------------------

/// `instanceName`, which both standards require to be a non-empty string.
///
/// # Safety
/// `p` is NULL or NUL-terminated.
pub(super) unsafe fn instance_name_arg<'a>(p: fmi2String) -> Result<&'a str, String> {
    // SAFETY: the caller's contract.
    match unsafe { opt_str(p) } {
        Ok(Some(n)) if !n.is_empty() => Ok(n),
        Ok(Some(_)) => Err("argument instanceName is empty".into()),
        Ok(None) => Err("argument instanceName is NULL".into()),
        Err(e) => Err(format!("argument instanceName is {e}")),
    }
}

/// The token that names the build (`fmuGUID` in FMI 2.0, `instantiationToken` in FMI 3.0:
/// `arg`); [`Instance::instantiate_as`] compares it with the model's.
///
/// # Safety
/// `p` is NULL or NUL-terminated.
pub(super) unsafe fn token_arg<'a>(p: fmi2String, arg: &str) -> Result<&'a str, String> {
    // SAFETY: the caller's contract.
    match unsafe { opt_str(p) } {
        Ok(Some(t)) => Ok(t),
        Ok(None) => Err(format!("argument {arg} is NULL")),
        Err(e) => Err(format!("argument {arg} is {e}")),
    }
}

/// The resource location (`fmuResourceLocation` in FMI 2.0, `resourcePath` in FMI 3.0:
/// `arg`), which no model reads: one that is not UTF-8 is ignored with a warning of
/// `function`.
///
/// # Safety
/// `p` is NULL or NUL-terminated.
pub(super) unsafe fn resource_arg<'a>(
    p: fmi2String,
    arg: &str,
    function: &str,
    logger: &dyn Logger,
) -> Option<&'a str> {
    // SAFETY: the caller's contract.
    match unsafe { opt_str(p) } {
        Ok(r) => r,
        Err(e) => {
            logger.log(
                Status::Warning,
                Category::Warning,
                &format!("{function}: {arg} is {e}; ignored, because this FMU reads no resources"),
            );
            None
        }
    }
}

/// The pointer the host holds for a new instance (NULL when the instance refused to be
/// created: it has logged why).
pub(super) fn new_handle<M: Model>(inst: Option<Instance<M>>) -> *mut c_void {
    match inst {
        Some(inst) => Box::into_raw(Box::new(Handle { magic: magic::<M>(), inst })).cast::<c_void>(),
        None => std::ptr::null_mut(),
    }
}

// ---- functions without an instance ------------------------------------------------------

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// String arguments are NULL or NUL-terminated; `functions` is NULL or points to an
/// `fmi2CallbackFunctions` valid for the duration of the call.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or a valid struct for this call, by the caller's contract.
        let callbacks = unsafe { functions.as_ref() };
        let (host_logger, env) = match callbacks {
            Some(cb) => (cb.logger, cb.componentEnvironment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: NULL or NUL-terminated, by the caller's contract.
        let name = unsafe { instance_name_arg(instance_name) };
        let shown_name = name.as_deref().unwrap_or("?").to_string();
        let logger: Box<dyn Logger> = match host_logger {
            Some(l) => Box::new(CLogger { logger: l, env, name: CString::new(shown_name.clone()).unwrap_or_default() }),
            None => Box::new(NullLogger),
        };
        let refuse = |logger: &dyn Logger, why: String| {
            logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        if callbacks.is_none() {
            return refuse(logger.as_ref(), "argument functions is NULL".into());
        }
        let name = match name {
            Ok(n) => n,
            Err(why) => return refuse(logger.as_ref(), why),
        };
        // fmi2Type has two values; anything else is refused here, with the value.
        if fmu_type != FMI2_MODEL_EXCHANGE && fmu_type != FMI2_CO_SIMULATION {
            return refuse(logger.as_ref(), fmu_type_message(fmu_type, M::INFO.model_exchange.is_some()));
        }
        // SAFETY: NULL or NUL-terminated, by the caller's contract.
        let guid = match unsafe { token_arg(guid, "fmuGUID") } {
            Ok(g) => g,
            Err(why) => return refuse(logger.as_ref(), why),
        };
        // SAFETY: NULL or NUL-terminated, by the caller's contract.
        let resource =
            unsafe { resource_arg(resource_location, "fmuResourceLocation", "fmi2Instantiate", logger.as_ref()) };
        let interface = if fmu_type == FMI2_CO_SIMULATION { Interface::CoSimulation } else { Interface::ModelExchange };
        new_handle(Instance::<M>::instantiate(name, interface, guid, resource, logger, logging_on != fmi2False))
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is NULL or a live component of this library; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let handle = c.cast::<Handle<M>>();
    // SAFETY: a live Handle<M> by the caller's contract (checked by the magic number).
    if unsafe { (*handle).magic } != magic::<M>() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as above; the magic is overwritten first so that a second free of the
        // same pointer is refused as long as the allocator has not reused the memory.
        unsafe {
            (*handle).magic = FREED;
            let inst = &(*handle).inst;
            inst.log(Status::Ok, Category::Events, &format!("{}: freed", inst.fname(Func::FreeInstance)));
            drop(Box::from_raw(handle));
        }
    }));
}

// ---- instance functions -----------------------------------------------------------------

/// The C type of an FMU state in `standard`, for messages.
fn state_type(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => "fmi2FMUstate",
        Standard::Fmi3 => "fmi3FMUState",
    }
}

/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `categories` is NULL or points to `n` NUL-terminated strings.
pub unsafe fn set_debug_logging<M: Model>(
    standard: Standard,
    c: fmi2Component,
    logging_on: bool,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: Func = Func::SetDebugLogging;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            let list = array_arg!(inst, F, slice(categories, n), "categories", "fmi2String");
            let mut names: Vec<&str> = Vec::with_capacity(n);
            for (i, &p) in list.iter().enumerate() {
                match opt_str(p) {
                    Ok(Some(s)) => names.push(s),
                    Ok(None) => return inst.refuse(F, &format!("categories[{i}] is NULL")),
                    Err(e) => return inst.refuse(F, &format!("categories[{i}] is {e}")),
                }
            }
            inst.set_debug_logging(logging_on, &names)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, Func::SetupExperiment, |inst| {
            inst.setup_experiment(
                (tolerance_defined != fmi2False).then_some(tolerance),
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

/// Runs an argument-less instance function.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn simple<M: Model>(standard: Standard, c: fmi2Component, f: Func) -> fmi2Status {
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, f, |inst| match f {
            Func::EnterInitializationMode => inst.enter_initialization_mode(),
            Func::ExitInitializationMode => inst.exit_initialization_mode(),
            Func::Terminate => inst.terminate(),
            Func::Reset => inst.reset(),
            Func::EnterEventMode => inst.enter_event_mode(),
            Func::EnterContinuousTimeMode => inst.enter_continuous_time_mode(),
            Func::CancelStep => inst.unsupported(f, "no asynchronous step is in progress"),
            _ => inst.refuse(f, "internal: not an argument-less function"),
        })
    }
}

macro_rules! getter {
    ($fname:ident, $func:expr, $t:ty, $method:ident) => {
        /// # Safety
        /// `c` as in [`with_instance`]; `vr` and `value` are NULL or point to `nvr` elements
        /// (counts and pointers that [`check_array`] refuses are refused before any use).
        pub unsafe fn $fname<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> fmi2Status {
            const F: Func = $func;
            // SAFETY: see the function's contract.
            unsafe {
                with_instance::<M>(c, F, |inst| {
                    let vrs = array_arg!(inst, F, slice(vr, nvr), "vr", "fmi2ValueReference");
                    let out = array_arg!(inst, F, slice_mut(value, nvr), "value", stringify!($t));
                    inst.$method(vrs, out)
                })
            }
        }
    };
}

macro_rules! setter {
    ($fname:ident, $func:expr, $t:ty, $method:ident) => {
        /// # Safety
        /// `c` as in [`with_instance`]; `vr` and `value` are NULL or point to `nvr` elements
        /// (counts and pointers that [`check_array`] refuses are refused before any use).
        pub unsafe fn $fname<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> fmi2Status {
            const F: Func = $func;
            // SAFETY: see the function's contract.
            unsafe {
                with_instance::<M>(c, F, |inst| {
                    let vrs = array_arg!(inst, F, slice(vr, nvr), "vr", "fmi2ValueReference");
                    let vals = array_arg!(inst, F, slice(value, nvr), "value", stringify!($t));
                    inst.$method(vrs, vals)
                })
            }
        }
    };
}

getter!(get_real, Func::GetFloat64, fmi2Real, get_real);
getter!(get_integer, Func::GetInt32, fmi2Integer, get_integer);
getter!(get_boolean, Func::GetBoolean, fmi2Boolean, get_boolean);
setter!(set_real, Func::SetFloat64, fmi2Real, set_real);
setter!(set_integer, Func::SetInt32, fmi2Integer, set_integer);
setter!(set_boolean, Func::SetBoolean, fmi2Boolean, set_boolean);

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` are NULL or point to `nvr` elements.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: Func = Func::GetString;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            let vrs = array_arg!(inst, F, slice(vr, nvr), "vr", "fmi2ValueReference");
            // Checked like every array, but never written: this FMU has no String variables.
            let _ = array_arg!(inst, F, slice_mut(value, nvr), "value", "fmi2String");
            inst.get_string_count(vrs)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `vr` and `value` are NULL or point to `nvr` elements.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: Func = Func::SetString;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            let vrs = array_arg!(inst, F, slice(vr, nvr), "vr", "fmi2ValueReference");
            // Checked like every array, but never read: this FMU has no String variables.
            let _ = array_arg!(inst, F, slice(value, nvr), "value", "fmi2String");
            inst.set_string_count(vrs)
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
    // SAFETY: see the function's contract.
    unsafe { with_instance::<M>(c, Func::DoStep, |inst| inst.do_step(t, h)) }
}

/// # Safety
/// `c` as in [`with_instance`]; `value` NULL or writable.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    const F: Func = Func::GetRealStatus;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            let out = array_arg!(inst, F, slice_mut(value, 1), "value", "fmi2Real");
            match inst.get_real_status(StatusKind::from_raw(kind as i32)) {
                Ok(v) => {
                    out[0] = v;
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// # Safety
/// `c` as in [`with_instance`]; `value` NULL or writable.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: Func = Func::GetBooleanStatus;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            let out = array_arg!(inst, F, slice_mut(value, 1), "value", "fmi2Boolean");
            match inst.get_boolean_status(StatusKind::from_raw(kind as i32)) {
                Ok(v) => {
                    out[0] = if v { fmi2True } else { fmi2False };
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetStringStatus`: the value pointer is
/// checked like every out argument (NULL is refused with fmi2Error), then every kind is
/// answered with fmi2Discard and nothing is written.
///
/// # Safety
/// `c` as in [`with_instance`]; `value` NULL or writable.
pub unsafe fn get_other_status<M: Model, T>(
    c: fmi2Component,
    f: Func,
    kind: fmi2StatusKind,
    value: *mut T,
    ty: &str,
) -> fmi2Status {
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let _ = array_arg!(inst, f, slice_mut(value, 1), "value", ty);
            inst.get_other_status(f, StatusKind::from_raw(kind as i32))
        })
    }
}

// ---- FMU state ---------------------------------------------------------------------------

/// `fmi2GetFMUstate`: `*FMUstate == NULL` allocates a new state; otherwise `*FMUstate`
/// must be a state of this FMU, which is overwritten in place.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `s` is NULL or points to a writable `fmi2FMUstate` that is
/// NULL or a live state (see [`state_mut`]).
pub unsafe fn get_fmu_state<M: Model>(standard: Standard, c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    const F: Func = Func::GetFmuState;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(st) = inst.state_guard(F) {
                return st;
            }
            let Some(slot) = s.as_mut() else {
                return inst.refuse(
                    F,
                    &format!("argument FMUstate (an {}*) is NULL (expected the address of a variable holding NULL, for a new state, or a state to overwrite)", state_type(standard)),
                );
            };
            if slot.is_null() {
                match inst.get_fmu_state() {
                    Ok(state) => {
                        *slot = boxed_state(inst, state);
                        Status::Ok
                    }
                    Err(st) => st,
                }
            } else {
                match state_mut::<M>(inst, F, "*FMUstate", *slot) {
                    Ok(state) => inst.get_fmu_state_into(state),
                    Err(st) => st,
                }
            }
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `s` as in [`state_mut`].
pub unsafe fn set_fmu_state<M: Model>(standard: Standard, c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
    const F: Func = Func::SetFmuState;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(st) = inst.state_guard(F) {
                return st;
            }
            match state_mut::<M>(inst, F, "FMUstate", s) {
                Ok(state) => inst.set_fmu_state(state),
                Err(st) => st,
            }
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; `*FMUstate == NULL` is a
/// no-op.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `s` is NULL or points to a writable `fmi2FMUstate` that is
/// NULL or a live state (see [`state_mut`]), invalid afterwards.
pub unsafe fn free_fmu_state<M: Model>(standard: Standard, c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    const F: Func = Func::FreeFmuState;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(st) = inst.state_guard(F) {
                return st;
            }
            let Some(slot) = s.as_mut() else {
                return inst.refuse(
                    F,
                    &format!("argument FMUstate (an {}*) is NULL (expected the address of the variable holding the state to free)", state_type(standard)),
                );
            };
            if slot.is_null() {
                return Status::Ok;
            }
            if let Err(st) = state_mut::<M>(inst, F, "*FMUstate", *slot) {
                return st;
            }
            let st = inst.free_fmu_state();
            if st == Status::Ok {
                let b = slot.cast::<StateBox<M>>();
                // The magic is overwritten first so that a second free of the same pointer
                // is refused as long as the allocator has not reused the memory.
                (*b).header.magic = STATE_FREED;
                drop(Box::from_raw(b));
                *slot = std::ptr::null_mut();
            }
            st
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `s` as in [`state_mut`]; `size` NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    standard: Standard,
    c: fmi2Component,
    s: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: Func = Func::SerializedFmuStateSize;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(st) = inst.state_guard(F) {
                return st;
            }
            let Some(out) = size.as_mut() else { return null_arg(inst, F, "size", 1) };
            let state = match state_mut::<M>(inst, F, "FMUstate", s) {
                Ok(state) => state,
                Err(st) => return st,
            };
            match inst.serialized_fmu_state_size(state) {
                Ok(n) => {
                    *out = n;
                    Status::Ok
                }
                Err(st) => st,
            }
        })
    }
}

/// `fmi2SerializeFMUstate`.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `s` as in [`state_mut`]; `buffer` NULL or `size` writable
/// bytes (only the first `min(size, serialized size)` are ever touched).
pub unsafe fn serialize_fmu_state<M: Model>(
    standard: Standard,
    c: fmi2Component,
    s: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: Func = Func::SerializeFmuState;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(st) = inst.state_guard(F) {
                return st;
            }
            let state = match state_mut::<M>(inst, F, "FMUstate", s) {
                Ok(state) => state,
                Err(st) => return st,
            };
            let buffer = buffer.cast::<u8>();
            if let Err(why) = check_array(buffer.cast_const(), size) {
                return bad_array(inst, F, "serializedState", "fmi2Byte", buffer.cast_const().cast(), size, why);
            }
            // Exactly `need` bytes are written (a smaller `size` is refused inside), so the
            // slice spans at most those: a `size` beyond the real buffer cannot make a
            // slice that reaches past it.
            let need = state::serialized_size::<M>(inst.guid());
            let out = array_arg!(inst, F, slice_mut(buffer, size.min(need)), "serializedState", "fmi2Byte");
            inst.serialize_fmu_state(state, out)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: a new state in `*FMUstate` if it is NULL on entry; otherwise
/// `*FMUstate` must be a state of this FMU, which is overwritten in place (the rule of
/// `fmi2GetFMUstate`), and only once the bytes have been validated.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `buffer` NULL or `size` readable bytes (at most the first
/// serialized-state length of them are read); `s` as in [`get_fmu_state`].
pub unsafe fn deserialize_fmu_state<M: Model>(
    standard: Standard,
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: Func = Func::DeserializeFmuState;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(st) = inst.state_guard(F) {
                return st;
            }
            let buffer = buffer.cast::<u8>();
            if let Err(why) = check_array(buffer, size) {
                return bad_array(inst, F, "serializedState", "fmi2Byte", buffer.cast(), size, why);
            }
            // Every serialized state of this FMU has exactly `expected` bytes. A longer
            // `size` is refused here, reading only the first `expected` bytes (for the
            // diagnosis: whose state they are), so that no slice is built over more bytes
            // than a state has: a `size` up to isize::MAX passes `check_array` but need
            // not be the real length of the buffer.
            let expected = state::serialized_size::<M>(inst.guid());
            if size > expected {
                let head = array_arg!(inst, F, slice(buffer, expected), "serializedState", "fmi2Byte");
                let why = state::length_message::<M>(size, head, expected, inst.guid());
                return inst.refuse(F, &format!("argument serializedState (size = {size}) refused: {why}"));
            }
            let bytes = array_arg!(inst, F, slice(buffer, size), "serializedState", "fmi2Byte");
            let Some(slot) = s.as_mut() else {
                return inst.refuse(
                    F,
                    &format!(
                        "argument FMUstate (an {}*) is NULL (expected the address of a variable to receive the state)",
                        state_type(standard)
                    ),
                );
            };
            let target = if slot.is_null() {
                None
            } else {
                match state_mut::<M>(inst, F, "*FMUstate", *slot) {
                    Ok(state) => Some(state),
                    Err(st) => return st,
                }
            };
            match inst.deserialize_fmu_state(bytes) {
                Ok(state) => {
                    match target {
                        Some(old) => *old = state,
                        None => *slot = boxed_state(inst, state),
                    }
                    Status::Ok
                }
                Err(st) => st,
            }
        })
    }
}

/// A function for a capability this FMU declares false: logs why and returns fmi2Error.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn unsupported<M: Model>(standard: Standard, c: fmi2Component, f: Func, why: &str) -> fmi2Status {
    // SAFETY: see the function's contract.
    unsafe { with_instance_of::<M>(standard, c, f, |inst| inst.unsupported(f, why)) }
}

// ---- Model Exchange ----------------------------------------------------------------------

/// `fmi2NewDiscreteStates`: every field of `*eventInfo` is written on success.
///
/// # Safety
/// `c` as in [`with_instance`]; `info` NULL or writable.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
    const F: Func = Func::UpdateDiscreteStates;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            if let Err(s) = inst.call_guard(F) {
                return s;
            }
            let out = array_arg!(inst, F, slice_mut(info, 1), "eventInfo", "fmi2EventInfo");
            match inst.update_discrete_states() {
                Ok(e) => {
                    let b = |v: bool| if v { fmi2True } else { fmi2False };
                    out[0] = fmi2EventInfo {
                        newDiscreteStatesNeeded: b(e.new_discrete_states_needed),
                        terminateSimulation: b(e.terminate_simulation),
                        nominalsOfContinuousStatesChanged: b(e.nominals_of_continuous_states_changed),
                        valuesOfContinuousStatesChanged: b(e.values_of_continuous_states_changed),
                        nextEventTimeDefined: b(e.next_event_time_defined),
                        nextEventTime: e.next_event_time,
                    };
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// `fmi2CompletedIntegratorStep` and `fmi3CompletedIntegratorStep` of `standard`, whose
/// boolean is `B` (`fmi2Boolean`, `fmi3Boolean`; `noSetFMUStatePriorToCurrentPoint` is not
/// read): both out arguments are written on success.
///
/// # Safety
/// `c` as in [`with_instance_of`]; `enter_event_mode` and `terminate` NULL or writable.
pub unsafe fn completed_integrator_step<M: Model, B: From<bool>>(
    standard: Standard,
    c: fmi2Component,
    enter_event_mode: *mut B,
    terminate: *mut B,
) -> fmi2Status {
    const F: Func = Func::CompletedIntegratorStep;
    let boolean = match standard {
        Standard::Fmi2 => "fmi2Boolean",
        Standard::Fmi3 => "fmi3Boolean",
    };
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(s) = inst.call_guard(F) {
                return s;
            }
            let enter = array_arg!(inst, F, slice_mut(enter_event_mode, 1), "enterEventMode", boolean);
            let term = array_arg!(inst, F, slice_mut(terminate, 1), "terminateSimulation", boolean);
            match inst.completed_integrator_step() {
                Ok((e, t)) => {
                    enter[0] = B::from(e);
                    term[0] = B::from(t);
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// `fmi2SetTime`.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`].
pub unsafe fn set_time<M: Model>(standard: Standard, c: fmi2Component, t: fmi2Real) -> fmi2Status {
    // SAFETY: see the function's contract.
    unsafe { with_instance_of::<M>(standard, c, Func::SetTime, |inst| inst.set_time(t)) }
}

/// `fmi2SetContinuousStates`.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `x` NULL or `nx` readable values.
pub unsafe fn set_continuous_states<M: Model>(
    standard: Standard,
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    const F: Func = Func::SetContinuousStates;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, F, |inst| {
            if let Err(s) = inst.call_guard(F) {
                return s;
            }
            let x = array_arg!(inst, F, slice(x, nx), "x", "fmi2Real");
            inst.set_continuous_states(x)
        })
    }
}

/// `fmi2GetDerivatives`, `fmi2GetEventIndicators`, `fmi2GetContinuousStates`,
/// `fmi2GetNominalsOfContinuousStates`: one output array of `n` reals.
///
/// `standard` names the standard of the function called (its name in messages).
///
/// # Safety
/// `c` as in [`with_instance`]; `out` NULL or `n` writable values.
pub unsafe fn get_real_vector<M: Model>(
    standard: Standard,
    c: fmi2Component,
    f: Func,
    out: *mut fmi2Real,
    n: usize,
) -> fmi2Status {
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(standard, c, f, |inst| {
            if let Err(s) = inst.call_guard(f) {
                return s;
            }
            let arg = match f {
                Func::GetDerivatives => "derivatives",
                Func::GetEventIndicators => "eventIndicators",
                Func::GetNominalsOfContinuousStates => "x_nominal",
                _ => "x",
            };
            let out = array_arg!(inst, f, slice_mut(out, n), arg, "fmi2Real");
            match f {
                Func::GetDerivatives => inst.get_derivatives(out),
                Func::GetEventIndicators => inst.get_event_indicators(out),
                Func::GetContinuousStates => inst.get_continuous_states(out),
                Func::GetNominalsOfContinuousStates => inst.get_nominals_of_continuous_states(out),
                _ => inst.refuse(f, "internal: not a vector getter"),
            }
        })
    }
}

/// `fmi2GetDirectionalDerivative(c, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown,
/// dvUnknown)`: the Unknowns first, then the Knowns (the order of the header; the example
/// of the FMI 2.0 document had them swapped, fmi-standard#867).
///
/// # Safety
/// `c` as in [`with_instance`]; each array NULL or of its length.
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown_refs: *const fmi2ValueReference,
    n_unknown: usize,
    known_refs: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    const F: Func = Func::GetDirectionalDerivative;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance::<M>(c, F, |inst| {
            if let Err(s) = inst.call_guard(F) {
                return s;
            }
            let unknowns = array_arg!(inst, F, slice(unknown_refs, n_unknown), "vUnknown_ref", "fmi2ValueReference");
            let knowns = array_arg!(inst, F, slice(known_refs, n_known), "vKnown_ref", "fmi2ValueReference");
            let seed = array_arg!(inst, F, slice(dv_known, n_known), "dvKnown", "fmi2Real");
            let out = array_arg!(inst, F, slice_mut(dv_unknown, n_unknown), "dvUnknown", "fmi2Real");
            inst.get_directional_derivative(unknowns, knowns, seed, out)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmu_type_message_names_the_argument_the_expected_and_the_actual_value() {
        let m = fmu_type_message(2, false);
        assert_eq!(
            m,
            "argument fmuType = 2 is not an fmi2Type: expected fmi2ModelExchange = 0 or fmi2CoSimulation = 1 (this FMU supports fmi2CoSimulation only)"
        );
        assert!(fmu_type_message(2, true).ends_with("(this FMU supports both)"));
        assert!(
            fmu_type_message(-1i32 as fmi2Type, false)
                .starts_with("argument fmuType = 4294967295 (-1 as a signed C int) is not")
        );
        assert!(fmu_type_message(42, false).starts_with("argument fmuType = 42 is not an fmi2Type"));
    }
}
