//! One FMU instance: the state machines of Co-Simulation and Model Exchange (one for FMI
//! 2.0 and FMI 3.0: the same states, FMI 3.0's Step Mode being FMI 2.0's stepComplete; the
//! function names in messages are those of the standard the instance was created through),
//! variable access, stepping and the model equations, in safe Rust. The C ABI in [`crate::ffi`] converts pointers and delegates
//! here.
//!
//! Error semantics follow the standard (FMI 2.0.4 §2.1.3): a call that returns
//! `fmi2Error` leaves the instance in the `Error` state, from which only getters (for
//! diagnosis), `fmi2SetDebugLogging`, `fmi2Reset`, `fmi2FreeInstance` and the FMU state
//! functions are accepted.
//! Every refusal is logged first with the function, the argument and the expected and
//! actual values. A refused call changes no value: array setters validate every element
//! before writing any, and a step whose result is not finite is rolled back.
//!
//! FMU state save/restore ([`Instance::get_fmu_state`], [`Instance::set_fmu_state`] and the
//! serialization functions) works for every model whose [`crate::vars::ModelInfo`] declares
//! the capability; [`state`] documents what a state holds and its serialized form.
//! `fmi2SetFMUstate` is legal in the Error state: it is the standard's way back from an
//! error to a state saved earlier.
//!
//! Files:
//! - `machine.rs`: [`Mode`], [`Func`] and the allowed-states table;
//! - `lifecycle.rs`: instantiation, logging, the guard, accessors, setup/init/terminate/reset;
//! - `values.rs`: get/set by value reference and the lazy outputs;
//! - `step.rs`: `fmi2DoStep`;
//! - `model_exchange.rs`: the Model Exchange functions and `fmi2GetDirectionalDerivative`;
//! - `values3.rs`: the FMI 3.0 side: value references of arrays, `time` and `z`, the
//!   variable dependencies, `fmi3EnterInitializationMode` and `fmi3DoStep`;
//! - `save_restore.rs`: the instance's side of the FMU state functions;
//! - `fmu_state.rs`: [`FmuState`] and its serialized form (public as [`state`]);
//! - `status.rs`: [`StatusKind`] and the status functions;
//! - `tests.rs` (and `fmu_state/tests.rs`): the tests.

use std::path::PathBuf;

use crate::Model;
use crate::logging::{LogFilter, Logger};
use crate::vars::Variable;

pub use crate::logging::Status;
pub use fmu_state::FmuState;
pub use machine::{Func, Interface, Mode, OtherType, Standard};
pub use model_exchange::EventInfo;
pub use status::StatusKind;

// A child of this module: the instance is the only user of a state's internals.
pub mod fmu_state;
/// The FMU state and its serialized form, under its earlier name.
pub use fmu_state as state;

mod lifecycle;
mod machine;
mod model_exchange;
mod save_restore;
mod status;
mod step;
mod values;
mod values3;

/// One instance of model `M`.
pub struct Instance<M: Model> {
    name: String,
    /// The standard of the functions that created the instance (their names in messages,
    /// their value references).
    standard: Standard,
    /// FMI 3.0: the value references of the arrays and scalars (`None` for FMI 2.0).
    fmi3: Option<Box<values3::Layout3>>,
    /// The interface `fmi2Instantiate` asked for.
    interface: Interface,
    /// Model Exchange: the value references of the continuous states and of their
    /// derivatives, in the order of the state vector, and the states' nominals (from the
    /// variable table, once at instantiation; empty for Co-Simulation).
    layout: model_exchange::Layout,
    logger: Box<dyn Logger>,
    filter: LogFilter,
    mode: Mode,
    /// Every variable's value, indexed by value reference.
    values: Vec<f64>,
    /// Where outputs are computed before they are accepted (same length as `values`), so
    /// that non-finite outputs never overwrite the last good ones; allocated once. Every
    /// writer of inputs and parameters writes both buffers, so they differ only in outputs
    /// and locals, which `Model::outputs` overwrites: no copy before each computation.
    scratch: Vec<f64>,
    /// The model; `None` until first needed in Initialization Mode.
    model: Option<M>,
    /// Outputs in `values` are out of date (an input or parameter changed).
    outputs_stale: bool,
    /// The outputs of `M::STATE_OUTPUTS` are out of date (the states changed). Inputs and
    /// parameters do not change them outside Initialization Mode.
    state_outputs_stale: bool,
    /// `M::check_values` accepted the values and no parameter changed since: fmi2DoStep
    /// skips the check (inputs, which change every step, are not parameters).
    params_checked: bool,
    /// The model has been told of the last parameter change (`Model::parameters_changed`).
    params_synced: bool,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
    resource_dir: Option<PathBuf>,
    /// The GUID of this binary (computed once, at instantiation), for FMU states.
    guid: String,
}

/// Returns the variable of a value reference, if any.
fn var_of<M: Model>(vr: u32) -> Option<&'static Variable> {
    M::variables().get(vr as usize)
}

/// The message of a panic payload, for the log: plain text, like every message handed to
/// [`Logger::log`] (the C logger escapes `%` itself; escaping here as well made a host
/// show `%%` for every `%` of a panic message).
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let text = if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-string payload".to_string()
    };
    format!("panic: {text}")
}

#[cfg(test)]
mod me_tests;
#[cfg(test)]
mod tests;
