//! Variable access: `fmi2Get*` and `fmi2Set*` by value reference, with the lazy
//! computation of outputs (and the shortcut for outputs that are copies of states).

use super::machine::{CT, EVENT, INIT, INST, STEP};
use super::*;
use crate::vars::{Category, Causality, VarType, Variability, Variable};

impl<M: Model> Instance<M> {
    // ---- outputs ---------------------------------------------------------------------

    /// Recomputes the outputs if inputs or parameters changed since they were computed. In
    /// Initialization Mode the model is rebuilt from the current values first, so outputs
    /// read there reflect what was just set (libcosim iterates get/set in that mode).
    pub(super) fn refresh_outputs(&mut self, f: Func) -> Result<(), Status> {
        if !self.outputs_stale {
            return Ok(());
        }
        match self.mode {
            Mode::InitializationMode => self.build_model(f)?,
            Mode::Instantiated => return Ok(()),
            _ => {}
        }
        if self.model.is_some() {
            self.accept_outputs(f, self.time)?;
            self.outputs_stale = false;
            self.state_outputs_stale = false;
        }
        Ok(())
    }

    /// Whether every value reference of a read is one of the model's state outputs.
    pub(super) fn only_state_outputs(vrs: &[u32]) -> bool {
        !M::STATE_OUTPUTS.is_empty()
            && vrs.iter().all(|&vr| M::STATE_OUTPUTS.iter().any(|&(v0, _, n)| (v0..v0 + n).contains(&(vr as usize))))
    }

    /// Copies the states into the state outputs (finite: `do_step` refuses non-finite states).
    pub(super) fn refresh_state_outputs(&mut self) {
        if let Some(model) = &self.model {
            let x = model.states();
            for &(v0, i0, n) in M::STATE_OUTPUTS {
                self.values[v0..v0 + n].copy_from_slice(&x[i0..i0 + n]);
            }
            self.state_outputs_stale = false;
        }
    }

    /// Computes the outputs at `t` from the current model into the scratch buffer and, if
    /// they are all finite, makes them the values (a swap, no allocation). Otherwise the
    /// values keep their last good outputs and the call is refused.
    pub(super) fn accept_outputs(&mut self, f: Func, t: f64) -> Result<(), Status> {
        let Some(model) = &mut self.model else { return Ok(()) };
        if !self.params_synced {
            model.parameters_changed(&self.values);
            self.params_synced = true;
        }
        model.outputs(&mut self.scratch, t);
        // Inputs and parameters are finite (set_values refuses anything else), so when every
        // value is finite, so are the outputs: one pass over the values instead of over the
        // variable table.
        if self.scratch.iter().fold(true, |ok, x| ok & x.is_finite()) {
            std::mem::swap(&mut self.values, &mut self.scratch);
            return Ok(());
        }
        let bad = M::variables().iter().find(|v| {
            matches!(v.causality, Causality::Output | Causality::Local) && !self.scratch[v.vr as usize].is_finite()
        });
        if let Some(bad) = bad {
            let value = self.scratch[bad.vr as usize];
            let what = if bad.causality == Causality::Output { "output" } else { "variable" };
            let msg = format!("{what} {} = {value} is not finite at t = {t}", bad.name);
            return Err(self.discard_or_fail(f, &msg));
        }
        std::mem::swap(&mut self.values, &mut self.scratch);
        Ok(())
    }

    // ---- get -------------------------------------------------------------------------

    pub(super) fn get_values(&mut self, f: Func, ty: VarType, vrs: &[u32], mut put: impl FnMut(usize, f64)) -> Status {
        if let Err(s) = self.guard(f) {
            return s;
        }
        for (i, &vr) in vrs.iter().enumerate() {
            if let Err(msg) = Self::check_vr(vr, ty) {
                return self.fail(f, &format!("vr[{i}] = {vr}: {msg}"));
            }
        }
        // In the Error state the values are returned as they are, for diagnosis only. A read
        // of state outputs only (outside Initialization Mode, where parameters still move the
        // initial states) copies the states and leaves the other outputs stale.
        if self.mode != Mode::Error && self.outputs_stale {
            if self.mode != Mode::InitializationMode && Self::only_state_outputs(vrs) {
                if self.state_outputs_stale {
                    self.refresh_state_outputs();
                }
            } else if let Err(s) = self.refresh_outputs(f) {
                return s;
            }
        }
        for (i, &vr) in vrs.iter().enumerate() {
            put(i, self.values[vr as usize]);
        }
        Status::Ok
    }

    pub(super) fn check_vr(vr: u32, ty: VarType) -> Result<&'static Variable, String> {
        match var_of::<M>(vr) {
            None => Err(format!(
                "unknown value reference (this FMU has value references 0..{})",
                M::variables().len().saturating_sub(1)
            )),
            Some(v) if v.ty != ty => {
                Err(format!("is the {} variable {}, not of type {}", v.ty.element(), v.name, ty.element()))
            }
            Some(v) => Ok(v),
        }
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get_values(Func::GetFloat64, VarType::Real, vrs, |i, v| out[i] = v)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_values(Func::GetInt32, VarType::Integer, vrs, |i, v| out[i] = v as i32)
    }

    /// Booleans as `fmi2Boolean` (1 or 0).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_values(Func::GetBoolean, VarType::Boolean, vrs, |i, v| out[i] = i32::from(v != 0.0))
    }

    /// `fmi2GetString`: this project's FMUs have no String variables, so only an empty
    /// request succeeds.
    pub fn get_string_count(&mut self, vrs: &[u32]) -> Status {
        const F: Func = Func::GetString;
        if let Err(s) = self.guard(F) {
            return s;
        }
        match vrs.first() {
            None => Status::Ok,
            Some(vr) => self.fail(F, &format!("vr[0] = {vr}: this FMU has no String variables")),
        }
    }

    // ---- set -------------------------------------------------------------------------

    /// Checks that `v` may be set now, and that `value` is acceptable for it.
    pub(super) fn check_set(&self, v: &Variable, value: f64) -> Result<(), String> {
        // Model Exchange: continuous inputs also in Continuous-Time Mode, tunable parameters
        // (and discrete inputs) in Event Mode only (FMI 2.0.4 §3.2.3).
        let when = match (v.causality, v.variability) {
            (Causality::Input, Variability::Continuous) => INST | INIT | EVENT | CT | STEP,
            (Causality::Input, _) => INST | INIT | EVENT | STEP,
            (Causality::Parameter, Variability::Tunable) => INST | INIT | EVENT | STEP,
            (Causality::Parameter, Variability::Fixed) => INST | INIT,
            _ => 0,
        };
        if when == 0 {
            return Err(format!(
                "{} is a {} {} variable and cannot be set",
                v.name,
                v.variability.as_str(),
                v.causality.as_str()
            ));
        }
        if when & self.mode.bit() == 0 {
            let exit = self.fname(Func::ExitInitializationMode);
            let only = if when & (EVENT | STEP) == 0 {
                format!("only before {exit}")
            } else {
                format!("in Model Exchange only in Event Mode or before {exit}")
            };
            return Err(format!(
                "{} ({} {}) cannot be set in state {} ({only})",
                v.name,
                v.variability.as_str(),
                v.causality.as_str(),
                self.mode.name_in(self.standard)
            ));
        }
        if !value.is_finite() {
            return Err(format!("{} = {value} is not finite (t = {})", v.name, self.time));
        }
        if let Some(lo) = v.min
            && value < lo
        {
            return Err(format!("{} = {value} is below its min = {lo} (t = {})", v.name, self.time));
        }
        if let Some(hi) = v.max
            && value > hi
        {
            return Err(format!("{} = {value} is above its max = {hi} (t = {})", v.name, self.time));
        }
        Ok(())
    }

    pub(super) fn set_values(&mut self, f: Func, ty: VarType, vrs: &[u32], get: impl Fn(usize) -> f64) -> Status {
        if let Err(s) = self.guard(f) {
            return s;
        }
        self.write_values(f, ty, vrs, get, |i| format!("vr[{i}] = {}", vrs[i]))
    }

    /// The one value path of every setter of both standards, after the state check: the
    /// table indices `vrs` (FMI 3.0 arrays already expanded to their elements) are checked
    /// first, all of them, so that a refused call writes nothing; a refusal names the value
    /// at position `i` as `name(i)` does (the arguments of the standard called).
    pub(super) fn write_values(
        &mut self,
        f: Func,
        ty: VarType,
        vrs: &[u32],
        get: impl Fn(usize) -> f64,
        name: impl Fn(usize) -> String,
    ) -> Status {
        for (i, &vr) in vrs.iter().enumerate() {
            let checked = Self::check_vr(vr, ty).and_then(|v| self.check_set(v, get(i)));
            if let Err(msg) = checked {
                return self.fail(f, &format!("{}: {msg}", name(i)));
            }
        }
        let mut changed = false;
        for (i, &vr) in vrs.iter().enumerate() {
            let slot = &mut self.values[vr as usize];
            let new = get(i);
            if slot.to_bits() != new.to_bits() {
                *slot = new;
                self.scratch[vr as usize] = new;
                changed = true;
                if M::variables()[vr as usize].causality != Causality::Input {
                    self.params_checked = false;
                    self.params_synced = false;
                }
            }
        }
        if changed {
            self.outputs_stale = true;
        }
        if self.logs_calls() {
            let list: Vec<String> = vrs
                .iter()
                .enumerate()
                .map(|(i, &vr)| format!("{} = {}", M::variables()[vr as usize].name, get(i)))
                .collect();
            self.log(Status::Ok, Category::Calls, &format!("{}: {}", self.fname(f), list.join(", ")));
        }
        Status::Ok
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_values(Func::SetFloat64, VarType::Real, vrs, |i| values[i])
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_values(Func::SetInt32, VarType::Integer, vrs, |i| f64::from(values[i]))
    }

    /// Booleans: any nonzero `fmi2Boolean` is true (C convention).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_values(Func::SetBoolean, VarType::Boolean, vrs, |i| if values[i] != 0 { 1.0 } else { 0.0 })
    }

    pub fn set_string_count(&mut self, vrs: &[u32]) -> Status {
        const F: Func = Func::SetString;
        if let Err(s) = self.guard(F) {
            return s;
        }
        match vrs.first() {
            None => Status::Ok,
            Some(vr) => self.fail(F, &format!("vr[0] = {vr}: this FMU has no String variables")),
        }
    }
}
