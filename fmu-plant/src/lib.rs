//! `AuvCmgPlant`: a REMUS-class AUV in 6 DOF with hydrodynamics, restoring moments,
//! disturbances and an internal pyramid cluster of four single-gimbal control moment
//! gyros, as an FMI 2.0 Co-Simulation FMU.
//!
//! - [`physics`]: the equations of docs/MODEL.md §1, free of FMI.
//! - [`variables`]: the variable table, the one source of truth of the model description.
//! - [`Plant`]: the glue that makes it an [`fmu_runtime::Model`]; the C ABI is defined by
//!   [`fmu_runtime::export_fmi2!`] in [`fmi2_exports`], exported (unmangled) only with the
//!   feature `export-symbols`.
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

pub mod model;
pub mod physics;
pub mod variables;

pub use model::Plant;

// Unmangled `fmi2*` symbols only in the packaged cdylib (feature `export-symbols`, see
// Cargo.toml); as an rlib the functions keep Rust names: `fmi2_exports::fmi2DoStep`.
fmu_runtime::export_fmi2!(Plant, unmangled_if = feature = "export-symbols");
fmu_runtime::export_fmi3!(Plant, unmangled_if = feature = "export-symbols");

/// HTML fragment for `documentation/index.html`: equations, conventions, known limits.
pub const DOC_HTML: &str = include_str!("../doc.html");
