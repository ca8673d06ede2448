//! `FtcesoSmcController`: the finite-time extended-state-observer (FTCESO) sliding-mode
//! attitude controller with anti-windup and the constrained steering law for a pyramid
//! cluster of four single-gimbal CMGs, as an FMI 2.0 Co-Simulation FMU.
//!
//! - [`law`]: the control law of docs/MODEL.md §2, free of FMI.
//! - [`variables`]: the variable table, the one source of truth of the model description.
//! - [`Controller`]: the glue that makes it an [`fmu_runtime::Model`]; the C ABI is
//!   defined by [`fmu_runtime::export_fmi2!`] in [`fmi2_exports`], exported (unmangled) only
//!   with the feature `export-symbols`.
//!
//! # No `unsafe` of its own
//!
//! The crate denies `unsafe_code`. The only `unsafe` in it is the expansion of
//! [`fmu_runtime::export_fmi2!`]: the `extern "C"` functions of [`fmi2_exports`], each a
//! single call into `fmu_runtime::ffi` (the runtime's FFI module, where every pointer of
//! the host is checked), in a module that allows `unsafe_code` for itself. `forbid` is not
//! used because it cannot be lifted for that module, and a C ABI needs `unsafe` in the
//! crate that exports the symbols.

#![deny(unsafe_code)]

pub mod law;
pub mod model;
pub mod variables;

pub use model::Controller;

// Unmangled `fmi2*` symbols only in the packaged cdylib (feature `export-symbols`, see
// Cargo.toml); as an rlib the functions keep Rust names: `fmi2_exports::fmi2DoStep`.
fmu_runtime::export_fmi2!(Controller, unmangled_if = feature = "export-symbols");
fmu_runtime::export_fmi3!(Controller, unmangled_if = feature = "export-symbols");

/// HTML fragment for `documentation/index.html`: equations, conventions, known limits.
pub const DOC_HTML: &str = include_str!("../doc.html");
