//! What `fmi2Component` and `fmi2FMUstate` point to: the boxed instance and the boxed
//! state behind their magic numbers, resolving and checking them ([`with_instance`],
//! [`state_mut`]), and the panic catching around every call.

use std::ffi::c_void;
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::types::*;
use crate::Model;
use crate::instance::{FmuState, Func, Instance, Standard, Status, panic_message};

/// The magic number of a live [`Handle`] of model `M`: [`Model::INSTANCE_MAGIC`] as a
/// big-endian `u64`.
pub(super) fn magic<M: Model>() -> u64 {
    u64::from_be_bytes(M::INSTANCE_MAGIC)
}
pub(super) const FREED: u64 = 0xDEAD_0000_DEAD_0000;

/// What `fmi2Component` points to.
#[repr(C)]
pub(super) struct Handle<M: Model> {
    pub(super) magic: u64,
    pub(super) inst: Instance<M>,
}

/// The magic number of a live [`StateBox`] of model `M`: [`Model::STATE_MAGIC`] as a
/// big-endian `u64` (the serialized form starts with the same bytes).
pub(super) fn state_magic<M: Model>() -> u64 {
    u64::from_be_bytes(M::STATE_MAGIC)
}
pub(super) const STATE_FREED: u64 = 0xDEAD_5354_DEAD_5354;
/// Length of this project's GUIDs, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
pub(super) const GUID_LEN: usize = 38;

/// The model-independent start of every boxed state: readable whatever the model type of
/// the state, so that it can be checked before the rest is trusted.
#[repr(C)]
pub(super) struct StateHeader {
    pub(super) magic: u64,
    pub(super) guid: [u8; GUID_LEN],
}

/// What `fmi2FMUstate` points to.
#[repr(C)]
pub(super) struct StateBox<M: Model> {
    pub(super) header: StateHeader,
    pub(super) state: FmuState<M>,
}

// The instance and the boxed state may move between threads (non-concurrent use is what
// the standard allows), so both must be Send; this fails to compile otherwise.
const _: () = {
    const fn assert_send<T: Send>() {}
    #[allow(dead_code)]
    const fn check<M: Model>() {
        assert_send::<Instance<M>>();
        assert_send::<StateBox<M>>();
        assert_send::<Handle<M>>();
    }
};

/// The GUID as the fixed-size field of [`StateHeader`] (NUL-padded if ever shorter).
pub(super) fn guid_field(guid: &str) -> [u8; GUID_LEN] {
    let mut a = [0u8; GUID_LEN];
    let b = guid.as_bytes();
    let n = b.len().min(GUID_LEN);
    a[..n].copy_from_slice(&b[..n]);
    a
}

pub(super) fn st(s: Status) -> fmi2Status {
    s as fmi2Status
}

/// Resolves a component pointer, catches panics, and runs `body` on the instance.
///
/// # Safety
/// `c` is NULL or a pointer returned by this library's `fmi2Instantiate` and not yet freed.
pub(super) unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { with_instance_of(Standard::Fmi2, c, f, body) }
}

/// [`with_instance`] for a function of `standard`: an instance created through the other
/// standard's functions is refused (with a log record naming both).
///
/// # Safety
/// As [`with_instance`].
pub(super) unsafe fn with_instance_of<M: Model>(
    standard: Standard,
    c: fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        // No instance, so no logger to report through.
        return st(Status::Error);
    }
    let handle = c.cast::<Handle<M>>();
    // SAFETY: non-NULL and, by the caller's contract, a live Handle<M> allocated by
    // fmi2Instantiate; the magic check catches some contract violations.
    let handle = unsafe { &mut *handle };
    if handle.magic != magic::<M>() {
        return st(Status::Error);
    }
    let inst = &mut handle.inst;
    if inst.standard() != standard {
        let name = f.name_in(standard);
        let msg = match standard {
            Standard::Fmi2 => "this instance was created by an fmi3Instantiate function: call the fmi3 functions on it",
            Standard::Fmi3 => "this instance was created by fmi2Instantiate: call the fmi2 functions on it",
        };
        let _ = catch_unwind(AssertUnwindSafe(|| inst.refuse_foreign(name, msg)));
        return st(Status::Error);
    }
    match catch_unwind(AssertUnwindSafe(|| body(inst))) {
        Ok(s) => st(s),
        Err(payload) => {
            let mut msg = panic_message(payload.as_ref());
            if let Some(at) = PANIC_LOCATION.take() {
                msg.push_str(&format!(" at {at}"));
            }
            let _ = catch_unwind(AssertUnwindSafe(|| inst.poison(f, &msg)));
            st(Status::Fatal)
        }
    }
}

std::thread_local! {
    /// Where the last panic on this thread happened, put there by the hook of
    /// [`quiet_panics`] and taken by the `catch_unwind` of [`with_instance`] for the log
    /// message. Per thread and emptied at once: no instance sees another's panic.
    static PANIC_LOCATION: std::cell::Cell<Option<String>> = const { std::cell::Cell::new(None) };
}

/// Makes a panic inside this library print nothing: Rust's default panic hook writes
/// `thread '...' panicked at ...` to the process's stderr before `catch_unwind` stops the
/// unwinding, and an FMU must print nothing (its reason goes to the logger callback as the
/// fmi2Fatal record, where this hook's recorded location is added).
///
/// Called by `fmi2Instantiate` of the packaged cdylibs only (the unmangled build of
/// [`export_fmi2!`](crate::export_fmi2)): a cdylib links its own copy of std, so the hook it installs is that
/// copy's and never the host's, and it is installed once (a write-once `Once`; the hook
/// itself keeps nothing but the thread-local location). Where a model crate is linked as
/// an rlib (tests, fuzz targets, the benches' native loops) the host's std is shared, and
/// the host's hook is left alone.
pub fn quiet_panics() {
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let at = info.location().map(|l| format!("{}:{}:{}", l.file(), l.line(), l.column()));
            PANIC_LOCATION.set(at);
        }));
    });
}

/// Checks an `fmi2FMUstate` and returns the state it points to.
///
/// # Safety
/// `s` is NULL or a pointer returned by `fmi2GetFMUstate` / `fmi2DeSerializeFMUstate` of
/// a library built with this runtime and not yet freed; the checks catch NULL and most
/// violations (freed states while the memory is not reused, component handles, states of
/// another model) but cannot make an arbitrary pointer safe to read.
pub(super) unsafe fn state_mut<'a, M: Model>(
    inst: &mut Instance<M>,
    f: Func,
    arg: &str,
    s: fmi2FMUstate,
) -> Result<&'a mut FmuState<M>, Status> {
    if s.is_null() {
        return Err(inst.refuse(
            f,
            &format!(
                "argument {arg} is NULL (expected a state returned by {} or {})",
                inst.fname(Func::GetFmuState),
                inst.fname(Func::DeserializeFmuState)
            ),
        ));
    }
    if (s as usize) % align_of::<StateBox<M>>() != 0 {
        return Err(inst.refuse(
            f,
            &format!("argument {arg} = {s:p} is not aligned like an FMU state of this FMU: not a state it returned"),
        ));
    }
    // SAFETY: non-NULL and aligned; by the caller's contract it points to a boxed state of
    // some model of this runtime, whose first field is a StateHeader (repr(C)).
    let header = unsafe { &*s.cast::<StateHeader>() };
    match header.magic {
        m if m == state_magic::<M>() => {}
        STATE_FREED => {
            return Err(inst.refuse(
                f,
                &format!("argument {arg} = {s:p} was already freed by {}", inst.fname(Func::FreeFmuState)),
            ));
        }
        m if m == magic::<M>() => {
            return Err(inst.refuse(f, &format!("argument {arg} = {s:p} is an fmi2Component, not an fmi2FMUstate")));
        }
        other => {
            return Err(inst.refuse(
                f,
                &format!(
                    "argument {arg} = {s:p} is not an FMU state of this FMU (magic 0x{other:016x}, expected 0x{:016x})",
                    state_magic::<M>()
                ),
            ));
        }
    }
    if header.guid != guid_field(inst.guid()) {
        let theirs = String::from_utf8_lossy(&header.guid).into_owned();
        let msg = format!(
            "argument {arg} = {s:p} is a state of another FMU (GUID {theirs}); this is {} with {}{}",
            M::INFO.model_identifier,
            match inst.standard() {
                Standard::Fmi2 => "GUID ",
                Standard::Fmi3 => "instantiationToken ",
            },
            inst.guid()
        );
        let msg = match inst.standard() {
            Standard::Fmi2 => msg,
            Standard::Fmi3 => msg + " (the states of the FMI 2.0 and FMI 3.0 editions are not interchangeable)",
        };
        return Err(inst.refuse(f, &msg));
    }
    // SAFETY: the header says this is a live StateBox of the model with this GUID, i.e. of
    // `M` (the GUID is a hash of the model description, and the type is one per library).
    Ok(unsafe { &mut (*s.cast::<StateBox<M>>()).state })
}

pub(super) fn boxed_state<M: Model>(inst: &Instance<M>, state: FmuState<M>) -> fmi2FMUstate {
    let header = StateHeader { magic: state_magic::<M>(), guid: guid_field(inst.guid()) };
    Box::into_raw(Box::new(StateBox { header, state })).cast::<c_void>()
}
/// An `fmi2Component` around an instance built in Rust, for tests that drive the C layer
/// with a recording logger.
#[cfg(test)]
pub(crate) fn component_of<M: Model>(inst: Instance<M>) -> fmi2Component {
    Box::into_raw(Box::new(Handle { magic: magic::<M>(), inst })).cast::<c_void>()
}

/// The instance behind a component made by [`component_of`], for tests.
///
/// # Safety
/// `c` is a live component of model `M`.
#[cfg(test)]
pub(crate) unsafe fn instance_of<'a, M: Model>(c: fmi2Component) -> &'a mut Instance<M> {
    // SAFETY: by the contract.
    unsafe { &mut (*c.cast::<Handle<M>>()).inst }
}
