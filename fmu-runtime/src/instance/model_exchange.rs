//! The Model Exchange functions (FMI 2.0.4 §3.2) and `fmi2GetDirectionalDerivative` (§2.1.9,
//! both interfaces).
//!
//! Setters only store and mark the calculated values stale; every getter computes from the
//! current time, continuous states, discrete states and inputs (`Model::outputs` writes the
//! outputs and the state derivatives together). So the order of the calls between two
//! integrator steps does not matter, and no getter changes a state.
//!
//! A computation whose result is not finite (the integrator tried a state outside the
//! model's domain) returns `fmi2Discard` in Event and Continuous-Time Mode, as §2.1.3 says
//! for Model Exchange ("it is recommended to perform a smaller step size and evaluate the
//! model equations again"): the instance stays in its state and keeps its last good values.
//! A wrong argument (a count that is not the number of states, a non-finite state or time)
//! returns `fmi2Error`.

use super::*;
use crate::vars::{Category, Causality};

/// Where the continuous states and their derivatives live in the variable table.
#[derive(Clone, Debug, Default)]
pub(super) struct Layout {
    /// Value references of the continuous states, in state-vector order.
    pub(super) states: Vec<u32>,
    /// Value references of their derivatives, in the same order.
    pub(super) derivatives: Vec<u32>,
    /// The states' `nominal` (1 where the table gives none).
    pub(super) nominals: Vec<f64>,
    /// `numberOfEventIndicators`.
    pub(super) indicators: usize,
}

impl Layout {
    /// The layout of model `M` for an instance of `interface` (empty for Co-Simulation).
    pub(super) fn of<M: Model>(interface: Interface) -> Self {
        let Some(me) = M::INFO.model_exchange else { return Layout::default() };
        if interface != Interface::ModelExchange {
            return Layout::default();
        }
        let vars = M::variables();
        let mut layout = Layout { indicators: me.number_of_event_indicators, ..Layout::default() };
        for v in vars {
            if let Some(state) = v.derivative_of
                && let Some(x) = vars.iter().find(|w| w.name == state)
            {
                layout.states.push(x.vr);
                layout.derivatives.push(v.vr);
                layout.nominals.push(x.nominal.unwrap_or(1.0));
            }
        }
        layout
    }
}

/// The out arguments of `fmi2NewDiscreteStates` (`fmi2EventInfo`), every field written.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time_defined: bool,
    pub next_event_time: f64,
}

impl<M: Model> Instance<M> {
    /// In Event or Continuous-Time Mode a non-finite result is `fmi2Discard` (logged as a
    /// warning, the state unchanged); elsewhere `fmi2Error` ([`Instance::fail`]).
    pub(super) fn discard_or_fail(&mut self, f: Func, message: &str) -> Status {
        if matches!(self.mode, Mode::EventMode | Mode::ContinuousTimeMode) {
            self.log(
                Status::Discard,
                Category::Warning,
                &format!(
                    "{}: {message}; {}: retry with a smaller step",
                    self.fname(f),
                    if self.standard == Standard::Fmi2 { "fmi2Discard" } else { "fmi3Discard" }
                ),
            );
            return Status::Discard;
        }
        self.fail(f, message)
    }

    /// The state machine (and, for `fmi2GetDirectionalDerivative`, the capability) for a
    /// Model Exchange function or the directional derivative, checked by the C layer before
    /// it looks at any pointer argument: a call that is not allowed now is refused with that
    /// reason, whatever its pointers.
    pub fn call_guard(&mut self, f: Func) -> Result<(), Status> {
        self.guard(f)?;
        if f == Func::GetDirectionalDerivative && !M::INFO.provides_directional_derivative {
            return Err(self.fail(f, "providesDirectionalDerivative is false"));
        }
        Ok(())
    }

    /// The number of event indicators (0 for a Co-Simulation instance).
    pub fn number_of_event_indicators(&self) -> usize {
        self.layout.indicators
    }

    /// The number of continuous states (0 for a Co-Simulation instance).
    pub fn number_of_states(&self) -> usize {
        self.layout.states.len()
    }

    fn check_count(&mut self, f: Func, what: &str, n: usize, expected: usize) -> Result<(), Status> {
        if n == expected {
            return Ok(());
        }
        Err(self.fail(f, &format!("argument {what} = {n} is not the number of {}", self.count_name(f, expected))))
    }

    fn count_name(&self, f: Func, expected: usize) -> String {
        match f {
            Func::GetEventIndicators => format!("event indicators ({expected}, numberOfEventIndicators)"),
            _ => format!("continuous states ({expected}, the Derivatives of the model description)"),
        }
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Status {
        if let Err(s) = self.guard(Func::EnterEventMode) {
            return s;
        }
        self.mode = Mode::EventMode;
        if self.logs_calls() {
            self.log(
                Status::Ok,
                Category::Events,
                &format!("{}: at t = {}", self.fname(Func::EnterEventMode), self.time),
            );
        }
        Status::Ok
    }

    /// `fmi3UpdateDiscreteStates` (`fmi2NewDiscreteStates`): updates the discrete states
    /// once; the model's update is idempotent, so one call settles them and
    /// `newDiscreteStatesNeeded` is always false. No continuous state jumps, no time
    /// events, the nominals are fixed.
    pub fn update_discrete_states(&mut self) -> Result<EventInfo, Status> {
        const F: Func = Func::UpdateDiscreteStates;
        self.guard(F)?;
        let Some(model) = self.model.as_mut() else {
            return Err(self.fail(F, "internal: no model in Event Mode"));
        };
        if !self.params_synced {
            model.parameters_changed(&self.values);
            self.params_synced = true;
        }
        if model.update_discrete_states(&self.values, self.time) {
            self.outputs_stale = true;
            self.state_outputs_stale = true;
            if self.logs_calls() {
                self.log(
                    Status::Ok,
                    Category::Events,
                    &format!("{}: discrete states changed at t = {}", self.fname(F), self.time),
                );
            }
        }
        Ok(EventInfo::default())
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        if let Err(s) = self.guard(Func::EnterContinuousTimeMode) {
            return s;
        }
        self.mode = Mode::ContinuousTimeMode;
        Status::Ok
    }

    /// `fmi2CompletedIntegratorStep`: the model has no step events and never terminates by
    /// itself, so both answers are false (the model description declares
    /// `completedIntegratorStepNotNeeded="true"`; calling it anyway is allowed).
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool), Status> {
        self.guard(Func::CompletedIntegratorStep)?;
        self.last_successful_time = self.time;
        Ok((false, false))
    }

    /// `fmi2SetTime`: any finite time (an integrator may go back after a rejected step).
    pub fn set_time(&mut self, t: f64) -> Status {
        const F: Func = Func::SetTime;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if !t.is_finite() {
            return self.fail(F, &format!("argument time = {t} is not finite (t = {})", self.time));
        }
        if t.to_bits() != self.time.to_bits() {
            self.time = t;
            self.outputs_stale = true;
        }
        Status::Ok
    }

    /// `fmi2SetContinuousStates`: `x` must have one finite value per state; a refused call
    /// changes nothing.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        const F: Func = Func::SetContinuousStates;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if let Err(s) = self.check_count(F, "nx", x.len(), self.number_of_states()) {
            return s;
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let name = M::variables()[self.layout.states[i] as usize].name;
            return self.fail(F, &format!("x[{i}] ({name}) = {} is not finite (t = {})", x[i], self.time));
        }
        let Some(model) = self.model.as_mut() else {
            return self.fail(F, "internal: no model in Continuous-Time Mode");
        };
        model.set_continuous_states(x);
        self.outputs_stale = true;
        self.state_outputs_stale = true;
        Status::Ok
    }

    /// `fmi2GetContinuousStates`.
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        const F: Func = Func::GetContinuousStates;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if let Err(s) = self.check_count(F, "nx", out.len(), self.number_of_states()) {
            return s;
        }
        // In Initialization Mode the model is built from the values set so far.
        if self.mode == Mode::InitializationMode
            && self.outputs_stale
            && let Err(s) = self.refresh_outputs(F)
        {
            return s;
        }
        match &self.model {
            Some(model) => {
                out.copy_from_slice(model.continuous_states());
                Status::Ok
            }
            None => self.fail(F, "internal: no model"),
        }
    }

    /// `fmi2GetNominalsOfContinuousStates`: the `nominal` of each state variable.
    pub fn get_nominals_of_continuous_states(&mut self, out: &mut [f64]) -> Status {
        const F: Func = Func::GetNominalsOfContinuousStates;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if let Err(s) = self.check_count(F, "nx", out.len(), self.number_of_states()) {
            return s;
        }
        out.copy_from_slice(&self.layout.nominals);
        Status::Ok
    }

    /// `fmi2GetDerivatives`: the derivative variables, computed with the outputs.
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        const F: Func = Func::GetDerivatives;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if let Err(s) = self.check_count(F, "nx", out.len(), self.number_of_states()) {
            return s;
        }
        if self.mode != Mode::Error
            && let Err(s) = self.refresh_outputs(F)
        {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(&self.layout.derivatives) {
            *o = self.values[vr as usize];
        }
        Status::Ok
    }

    /// `fmi2GetEventIndicators`.
    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        const F: Func = Func::GetEventIndicators;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if let Err(s) = self.check_count(F, "ni", out.len(), self.layout.indicators) {
            return s;
        }
        if self.mode == Mode::InitializationMode
            && self.outputs_stale
            && let Err(s) = self.refresh_outputs(F)
        {
            return s;
        }
        let Some(model) = &mut self.model else { return self.fail(F, "internal: no model") };
        if !self.params_synced {
            model.parameters_changed(&self.values);
            self.params_synced = true;
        }
        model.event_indicators(&self.values, self.time, out);
        if let Some(i) = out.iter().position(|z| !z.is_finite()) {
            let msg = format!("event indicator {i} = {} is not finite at t = {}", out[i], self.time);
            return self.discard_or_fail(F, &msg);
        }
        Status::Ok
    }

    // ---- directional derivatives -------------------------------------------------------

    /// Why `vr` cannot be an Unknown of `fmi2GetDirectionalDerivative` here, if it cannot:
    /// Unknowns are outputs and (Model Exchange) state derivatives.
    fn unknown_refusal(&self, vr: u32) -> Option<String> {
        let Some(v) = var_of::<M>(vr) else {
            return Some(format!(
                "unknown value reference (this FMU has value references 0..{})",
                M::variables().len().saturating_sub(1)
            ));
        };
        let derivative = v.derivative_of.is_some() && self.interface == Interface::ModelExchange;
        if v.causality == Causality::Output || derivative {
            return None;
        }
        Some(format!(
            "{} is a {} variable, not an output{} (the Unknowns of a directional derivative)",
            v.name,
            v.causality.as_str(),
            if self.interface == Interface::ModelExchange { " or a state derivative" } else { "" }
        ))
    }

    /// Why `vr` cannot be a Known here, if it cannot: inputs always; continuous states in
    /// Model Exchange after initialization (in Initialization Mode the states are initial
    /// unknowns themselves, and derivatives with respect to parameters are not provided).
    fn known_refusal(&self, vr: u32) -> Option<String> {
        let Some(v) = var_of::<M>(vr) else {
            return Some(format!(
                "unknown value reference (this FMU has value references 0..{})",
                M::variables().len().saturating_sub(1)
            ));
        };
        if v.causality == Causality::Input {
            return None;
        }
        let state = self.layout.states.contains(&vr);
        if state && self.mode != Mode::InitializationMode {
            return None;
        }
        let allowed = match (self.interface, self.mode) {
            (_, Mode::InitializationMode) => {
                "inputs in Initialization Mode (derivatives with respect to parameters are not provided)"
            }
            (Interface::ModelExchange, _) => "inputs and continuous states",
            (Interface::CoSimulation, _) => "inputs (in Co-Simulation)",
        };
        Some(format!("{} is a {} variable; the Knowns are {allowed}", v.name, v.causality.as_str()))
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown[i] = sum_j d unknown[i] / d known[j] *
    /// dv_known[j]`, exact (the model's [`Model::directional_derivative`]). Any subset of
    /// Unknowns and Knowns, any seed, no Knowns at all (a zero result).
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Status {
        const F: Func = Func::GetDirectionalDerivative;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if !M::INFO.provides_directional_derivative {
            return self.fail(F, "providesDirectionalDerivative is false");
        }
        for (i, &vr) in unknowns.iter().enumerate() {
            if let Some(why) = self.unknown_refusal(vr) {
                return self.fail(F, &format!("vUnknown_ref[{i}] = {vr}: {why}"));
            }
        }
        for (j, &vr) in knowns.iter().enumerate() {
            if let Some(why) = self.known_refusal(vr) {
                return self.fail(F, &format!("vKnown_ref[{j}] = {vr}: {why}"));
            }
            if !dv_known[j].is_finite() {
                return self.fail(F, &format!("dvKnown[{j}] = {} is not finite", dv_known[j]));
            }
        }
        if self.mode != Mode::Error
            && let Err(s) = self.refresh_outputs(F)
        {
            return s;
        }
        let Some(model) = &self.model else { return self.fail(F, "internal: no model") };
        let n = M::variables().len();
        let mut seed = vec![0.0; n];
        for (&vr, &d) in knowns.iter().zip(dv_known) {
            // A Known named twice: the derivative is linear in the seed.
            seed[vr as usize] += d;
        }
        let mut tangent = vec![0.0; n];
        model.directional_derivative(&self.values, self.time, &seed, &mut tangent);
        for (i, &vr) in unknowns.iter().enumerate() {
            dv_unknown[i] = tangent[vr as usize];
        }
        if let Some(i) = dv_unknown.iter().position(|v| !v.is_finite()) {
            let name = M::variables()[unknowns[i] as usize].name;
            let msg = format!("the directional derivative of {name} is {} at t = {}", dv_unknown[i], self.time);
            return self.discard_or_fail(F, &msg);
        }
        Status::Ok
    }
}
