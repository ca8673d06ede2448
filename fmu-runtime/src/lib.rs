//! The FMI 2.0 and FMI 3.0 layer (Co-Simulation and Model Exchange) shared by this
//! project's FMUs.
//!
//! A model crate implements [`Model`] (its equations and its variable table) and calls
//! [`export_fmi2!`] and [`export_fmi3!`] once each (one library serves both standards); this
//! crate supplies everything else: the C ABI with panic
//! catching and pointer checks ([`ffi`], the only module with `unsafe`), the state machine
//! with its table of allowed states per function ([`instance`]), logging through the
//! host's callback ([`logging`]), variable access by value reference, the resource URI
//! parser ([`uri`]), the rule that cuts a communication step into internal steps
//! ([`substeps`]) and the `modelDescription.xml` emitters with the GUID and the
//! instantiation token derived from them ([`xml`] for FMI 2.0, [`xml3`] for FMI 3.0, whose
//! arrays are derived from the same table: [`vars::variables3`]).
//!
//! There is no process-global mutable state: everything lives in the boxed instance that
//! `fmi2Instantiate` returns.

#![deny(unsafe_code)]

pub mod ffi;
pub mod instance;
pub mod logging;
pub mod substeps;
pub mod uri;
pub mod vars;
pub mod xml;
pub mod xml3;

pub use instance::{EventInfo, Instance, Interface, Mode, Status, state};
pub use logging::Logger;
pub use vars::*;

/// What a model crate provides. The runtime owns the values of all variables (one `f64`
/// slot per table entry, indexed by value reference) and the model owns its states.
///
/// Contract:
/// - `new` builds the model (its initial states) from the current values of the
///   parameters and inputs at `start_time`. It is called during Initialization Mode
///   whenever outputs are read after a change, and at `fmi2ExitInitializationMode`; it must
///   be cheap and must not keep references.
/// - `do_step` advances the states from `t` to `t + h` with the inputs in `values` held
///   constant. It must not allocate. It reads parameters from `values` on every call, so a
///   tunable parameter set between steps takes effect at the next step.
/// - `outputs` writes every output (and calculated local) into `values` for time `t` from
///   the states and the current inputs and parameters.
/// - `states` / `set_states` expose the continuous and discrete states as plain numbers,
///   for the finiteness check after each step and for FMU state save/restore.
pub trait Model: Sized + Send + Clone + 'static {
    /// Static facts of the model description.
    const INFO: ModelInfo;
    /// The variable table (vr = index).
    fn variables() -> &'static [Variable];
    /// Names of the entries of [`Model::states`], for error messages.
    fn state_names() -> &'static [&'static str];
    /// Builds the model at `start_time` from the values of parameters and inputs.
    fn new(values: &[f64], start_time: f64) -> Result<Self, String>;
    /// Advances the states from `t` to `t + h`, inputs held.
    fn do_step(&mut self, values: &[f64], t: f64, h: f64) -> Result<(), String>;
    /// Writes the outputs for time `t` into `values`.
    fn outputs(&self, values: &mut [f64], t: f64);
    /// The states as numbers. They must hold everything about the model that changes over
    /// time: a restored or deserialized FMU state rebuilds the model with `new` and then
    /// `set_states`.
    fn states(&self) -> &[f64];
    /// Replaces the states (same length as [`Model::states`]).
    fn set_states(&mut self, states: &[f64]);
    /// Outputs that are plain copies of states, as blocks `(first value reference, first
    /// state index, length)`: `values[vr + k] = states()[i + k]`. A read that asks only for
    /// these (a closed loop reading the plant's states) copies them instead of computing
    /// every output. The model's `outputs` must write the same numbers (tested per model).
    /// Default: none.
    const STATE_OUTPUTS: &'static [(usize, usize, usize)] = &[];
    /// Told, before the next `do_step` or `outputs`, that parameters may have changed since
    /// the model was built or last told (never called for a change of inputs only), so a
    /// model can keep what it derives from parameters instead of reading them on every call.
    /// Default: nothing (a model that reads parameters from `values` every time).
    fn parameters_changed(&mut self, _values: &[f64]) {}
    /// Checks the values of parameters before the model is built or stepped, beyond the
    /// per-variable min/max the runtime checks itself. Default: no further check.
    fn check_values(_values: &[f64]) -> Result<(), String> {
        Ok(())
    }
    /// Eight bytes that mark a live instance of this model behind `fmi2Component` (as a
    /// big-endian `u64`), so that NULL-free foreign pointers and most double frees are
    /// refused. Default: `FMURTINS`.
    const INSTANCE_MAGIC: [u8; 8] = *b"FMURTINS";
    /// Eight bytes at the start of every serialized FMU state of this model (see
    /// [`instance::fmu_state`]) and, as a big-endian `u64`, of every boxed state behind
    /// `fmi2FMUstate`. Default: `FMURTSTA`.
    const STATE_MAGIC: [u8; 8] = *b"FMURTSTA";
    /// The units the variables may use, for `UnitDefinitions` (only those used are written,
    /// in this order). Default: the SI catalogue [`vars::UNITS`].
    const UNITS: &'static [UnitDef] = vars::UNITS;
    /// The terminals of the FMI 3.0 editions (`terminalsAndIcons.xml`), by FMI 3.0 variable
    /// names ([`vars::variables3`]). Default: none.
    const TERMINALS: &'static [Terminal] = &[];

    // ---- Model Exchange: called only if `INFO.model_exchange` is `Some` ----------------
    //
    // The runtime owns time, inputs and parameters; the model owns its continuous states
    // (set by the integrator, never changed by the model) and its discrete states (changed
    // only in `update_discrete_states`, in Event Mode). The state derivatives are variables
    // of the table (`Variable::derivative`), written by `outputs` like every calculated
    // variable, so that `fmi2GetDerivatives` and `fmi2GetReal` of a `der(..)` agree, and
    // in both interfaces.

    /// The continuous states, in the order of the table's derivative variables.
    fn continuous_states(&self) -> &[f64] {
        &[]
    }
    /// Replaces the continuous states (same length as [`Model::continuous_states`]; the
    /// runtime has checked that every value is finite).
    fn set_continuous_states(&mut self, _x: &[f64]) {}
    /// The event indicators at time `t` for the current states and `values`
    /// (`numberOfEventIndicators` of them). A state event is a change of sign of one.
    fn event_indicators(&self, _values: &[f64], _t: f64, _z: &mut [f64]) {}
    /// In Event Mode (`fmi2NewDiscreteStates`): updates the discrete states from the
    /// current continuous states and `values`; returns whether any discrete state changed.
    /// A second call without a change in between must return `false` (the master iterates
    /// until nothing changes).
    fn update_discrete_states(&mut self, _values: &[f64], _t: f64) -> bool {
        false
    }
    /// `fmi2GetDirectionalDerivative` (only if `INFO.provides_directional_derivative`):
    /// `seed` holds, by value reference, the tangent of the Knowns (inputs and continuous
    /// states; zero elsewhere); writes into `tangent`, by value reference, the exact
    /// directional derivative of every output and every state derivative at time `t`
    /// (other entries are ignored). Exact: from the model's equations, never by finite
    /// differences. Parameters, time and discrete states have no tangent.
    fn directional_derivative(&self, _values: &[f64], _t: f64, _seed: &[f64], _tangent: &mut [f64]) {}
}

/// The default start values of a model (the `start` of every variable with one, 0
/// otherwise), indexed by value reference.
pub fn start_values<M: Model>() -> Vec<f64> {
    M::variables().iter().map(|v| if v.has_start() { v.start } else { 0.0 }).collect()
}
