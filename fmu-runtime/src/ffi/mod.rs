//! The FMI 2.0 and FMI 3.0 C ABIs: the only module of the project with `unsafe`.
//!
//! [`export_fmi2!`](crate::export_fmi2) expands, in a model crate, to every FMI 2.0
//! function (Co-Simulation, common and Model Exchange symbols) as a thin
//! `extern "C"` wrapper around a generic function here. Each generic function:
//! - catches panics (a panic crossing `extern "C"` would abort the host); a panic poisons
//!   the instance (state Fatal), is logged, and returns `fmi2Fatal`;
//! - checks the component pointer (NULL, and a magic number against foreign pointers and
//!   most double frees) and every array/string pointer before touching it: an array
//!   `(pointer, n)` with `n > 0` must be non-NULL, aligned, and no longer than an
//!   allocation can be (`n * size_of::<T>() <= isize::MAX`), else the call is refused
//!   before a slice is built (`checks::check_array`); byte buffers of FMU states are never
//!   sliced beyond the length of a serialized state;
//! - converts C values to Rust values and delegates to [`Instance`](crate::Instance).
//!
//! An `fmi2FMUstate` points to a boxed [`FmuState`](crate::instance::FmuState) behind a `#[repr(C)]` header with its
//! own magic number and the GUID of the model that saved it; both are checked (without
//! reading anything that depends on the model type) before the state is used, so a NULL,
//! freed, foreign or other-model state is refused with a message instead of being
//! dereferenced. A state is independent of the instance that saved it: it stays valid
//! after `fmi2Reset`, may be restored into any instance of the same FMU, and is released
//! only by `fmi2FreeFMUstate` (not by `fmi2FreeInstance`: free the states first).
//!
//! Types are declared to match the standard headers as `bindgen` renders them (the
//! `fmi-sys` crate). `export_fmi2!` assigns every export to its field of [`Functions`]
//! (`fmi2_exports::FUNCTIONS`), so the compiler checks each export against the runtime's
//! `fmi2…TYPE`; `tests/tests/abi.rs` checks each export against `fmi-sys`'s aliases.
//!
//! Files:
//! - `types.rs`: the fmi2 C types, the 44 `fmi2…TYPE` function types and [`Functions`],
//!   the table of them every master calls through (re-exported here);
//! - `logger.rs`: the adapter from [`crate::Logger`] to the host's `fmi2CallbackLogger`;
//! - `handle.rs`: the boxed instance and state behind `fmi2Component` / `fmi2FMUstate`,
//!   their magic numbers, `with_instance` with its panic catching, [`quiet_panics`];
//! - `checks.rs`: the checks of C strings and `(pointer, length)` arrays and their messages;
//! - `wrappers.rs`: the generic body of every exported function (re-exported here);
//! - `export.rs`: the [`export_fmi2!`](crate::export_fmi2) macro;
//! - `types3.rs`, `wrappers3.rs`, `export3.rs`: the same for FMI 3.0 (its C types, the
//!   generic bodies of its functions, the [`export_fmi3!`](crate::export_fmi3) macro). The
//!   FMI 3.0 functions share the handle, the checks, the logger categories, the checks of
//!   the instantiation arguments both standards have, and the bodies of the functions both
//!   standards have (one body, with the [`crate::instance::Standard`] as a parameter); an
//!   instance remembers the standard it was created through ([`crate::instance::Standard`])
//!   and refuses the other standard's functions.

#![allow(unsafe_code)]
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

mod checks;
mod export;
mod export3;
mod handle;
mod logger;
mod table3;
mod types;
mod types3;
mod wrappers;
mod wrappers3;

pub use handle::quiet_panics;
#[cfg(test)]
pub(crate) use handle::{component_of, instance_of};
pub use table3::*;
pub use types::*;
pub use types3::*;
pub use wrappers::*;
pub use wrappers3::*;
