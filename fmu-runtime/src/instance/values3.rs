//! The FMI 3.0 side of an instance: value references of arrays (`fmi3Get*`/`fmi3Set*` with
//! `nValues`), the independent variable `time`, the event indicator variable `z`, the
//! variable dependencies, and the FMI 3.0 forms of the life-cycle calls. Everything else
//! (state machine, checks, stepping, FMU states) is the instance's FMI 2.0 code, called
//! with the expanded table indices.
//!
//! An FMI 3.0 value reference names a whole variable ([`crate::vars::variables3`]): a scalar
//! of the table, or an array of consecutive table entries, whose value reference is the
//! table index of its first element. A request is expanded into table indices once per
//! call, into a buffer of the instance (no allocation after the first calls of a size).

use super::*;
use crate::vars::{Category, Causality, VarType, variables3};

/// A table index of the expansion that stands for the independent variable `time`.
const TIME: u32 = u32::MAX;
/// Table indices `Z0 - k` stand for element `k` of the event indicator variable `z`.
const Z0: u32 = u32::MAX - 1;

/// The FMI 3.0 value references of a model and the buffers of the expansion.
#[derive(Clone, Debug)]
pub(crate) struct Layout3 {
    /// For each table index: the number of elements of the FMI 3.0 variable whose value
    /// reference it is (0 for a table index that is no FMI 3.0 value reference).
    len_at: Vec<u32>,
    /// The FMI 3.0 value reference of the table index's variable, per table index.
    owner: Vec<u32>,
    /// The value reference of `time` (the table's length).
    time_vr: u32,
    /// The value reference of `z` (Model Exchange models) and its number of elements.
    z: Option<(u32, usize)>,
    /// The expansion of the current request.
    idx: Vec<u32>,
    /// The values of `z` while a request that reads it is answered.
    zbuf: Vec<f64>,
}

impl Layout3 {
    pub(crate) fn of<M: Model>() -> Self {
        let vars = M::variables();
        let vars3 = variables3(vars);
        let mut len_at = vec![0; vars.len()];
        let mut owner = vec![0; vars.len()];
        for v in &vars3 {
            len_at[v.vr as usize] = v.len as u32;
            for i in v.elements() {
                owner[i] = v.vr;
            }
        }
        Layout3 {
            len_at,
            owner,
            time_vr: crate::xml3::time_vr::<M>(),
            z: crate::xml3::event_indicator_vr::<M>()
                .map(|vr| (vr, M::INFO.model_exchange.map_or(0, |me| me.number_of_event_indicators))),
            idx: Vec::new(),
            zbuf: Vec::new(),
        }
    }
}

/// The FMI 3.0 name of a table type.
pub(super) fn type3(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

/// The out arguments of `fmi3DoStep` besides the status.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepResult {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One row of `fmi3GetVariableDependencies`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dependency3 {
    /// 1-based element of the dependent (0 for a scalar).
    pub element_of_dependent: usize,
    /// The FMI 3.0 value reference of the independent.
    pub independent: u32,
    /// 1-based element of the independent (0 for a scalar).
    pub element_of_independent: usize,
}

impl<M: Model> Instance<M> {
    fn layout3(&self) -> &Layout3 {
        self.fmi3.as_deref().expect("an FMI 3.0 instance has its layout")
    }

    fn layout3_mut(&mut self) -> &mut Layout3 {
        self.fmi3.as_deref_mut().expect("an FMI 3.0 instance has its layout")
    }

    /// The name of the FMI 3.0 variable with value reference `vr` (for messages).
    fn name3(&self, vr: u32) -> String {
        let l = self.layout3();
        if vr == l.time_vr {
            return "time".into();
        }
        if l.z.is_some_and(|(z, _)| z == vr) {
            return "z".into();
        }
        match M::variables().get(vr as usize) {
            Some(v) => crate::vars::array_element(v.name).map_or_else(|| v.name.to_string(), |(b, _)| b),
            None => format!("#{vr}"),
        }
    }

    /// Expands an FMI 3.0 request of type `ty` into table indices (and the stand-ins of
    /// `time` and `z`, readable as Float64 only) in the layout's buffer, checking every
    /// value reference, its type and `nValues`.
    fn expand(&mut self, f: Func, ty: VarType, vrs: &[u32], n_values: usize, reading: bool) -> Result<(), Status> {
        let vars = M::variables();
        let mut idx = std::mem::take(&mut self.layout3_mut().idx);
        idx.clear();
        let l = self.layout3();
        let mut problem = None;
        for (i, &vr) in vrs.iter().enumerate() {
            if vr == l.time_vr {
                if ty != VarType::Real {
                    problem = Some(format!(
                        "valueReferences[{i}] = {vr} is the Float64 variable time, not of type {}",
                        type3(ty)
                    ));
                    break;
                }
                if !reading {
                    problem = Some(format!(
                        "valueReferences[{i}] = {vr} is the independent variable time, which is set by {} (Co-Simulation: by fmi3DoStep)",
                        if self.interface == Interface::ModelExchange {
                            "fmi3SetTime"
                        } else {
                            "fmi3EnterInitializationMode"
                        }
                    ));
                    break;
                }
                idx.push(TIME);
                continue;
            }
            if let Some((z, nz)) = l.z
                && vr == z
            {
                if ty != VarType::Real || !reading {
                    problem = Some(format!(
                        "valueReferences[{i}] = {vr} is the calculated Float64 variable z (the event indicators){}",
                        if reading { format!(", not of type {}", type3(ty)) } else { ", which cannot be set".into() }
                    ));
                    break;
                }
                idx.extend((0..nz as u32).map(|k| Z0 - k));
                continue;
            }
            let n = l.len_at.get(vr as usize).copied().unwrap_or(0);
            if n == 0 {
                problem = Some(match vars.get(vr as usize) {
                    Some(_) => format!(
                        "valueReferences[{i}] = {vr} is no value reference of this FMU's FMI 3.0 model description (it is an element of the array {}, whose value reference is {})",
                        self.name3(l.owner[vr as usize]),
                        l.owner[vr as usize]
                    ),
                    None => format!(
                        "valueReferences[{i}] = {vr} is no value reference of this FMU (see its FMI 3.0 model description: 0..{} and time = {})",
                        vars.len().saturating_sub(1),
                        l.time_vr
                    ),
                });
                break;
            }
            let v = &vars[vr as usize];
            if v.ty != ty {
                problem = Some(format!(
                    "valueReferences[{i}] = {vr} is the {} variable {}, not of type {}",
                    type3(v.ty),
                    self.name3(vr),
                    type3(ty)
                ));
                break;
            }
            idx.extend(vr..vr + n);
        }
        if problem.is_none() && idx.len() != n_values {
            problem = Some(format!(
                "nValues = {n_values}, but the {} value references name {} values (an array counts its elements)",
                vrs.len(),
                idx.len()
            ));
        }
        self.layout3_mut().idx = idx;
        match problem {
            Some(msg) => Err(self.fail(f, &msg)),
            None => Ok(()),
        }
    }

    /// The event indicators into the layout's buffer (for a read of `z`).
    fn fill_z(&mut self, f: Func) -> Result<(), Status> {
        let nz = self.layout3().z.map_or(0, |(_, n)| n);
        let mut z = std::mem::take(&mut self.layout3_mut().zbuf);
        z.resize(nz, 0.0);
        let result = match &mut self.model {
            // Before initialization there is no model: z is not defined yet.
            None => Err(self.fail(f, "z (the event indicators) is defined only after fmi3EnterInitializationMode")),
            Some(model) => {
                if !self.params_synced {
                    model.parameters_changed(&self.values);
                    self.params_synced = true;
                }
                model.event_indicators(&self.values, self.time, &mut z);
                Ok(())
            }
        };
        self.layout3_mut().zbuf = z;
        result
    }

    /// `fmi3Get{Float64,Int32,Boolean}`: the values of the named variables, arrays element
    /// by element in row-major order.
    pub fn get3(
        &mut self,
        f: Func,
        ty: VarType,
        vrs: &[u32],
        n_values: usize,
        mut put: impl FnMut(usize, f64),
    ) -> Status {
        if let Err(s) = self.guard(f) {
            return s;
        }
        if let Err(s) = self.expand(f, ty, vrs, n_values, true) {
            return s;
        }
        let idx = std::mem::take(&mut self.layout3_mut().idx);
        let nz = self.layout3().z.map_or(0, |(_, n)| n as u32);
        let is_z = |i: u32| i != TIME && i <= Z0 && Z0 - i < nz;
        let status = if !idx.iter().any(|&i| i == TIME || is_z(i)) {
            self.get_values(f, ty, &idx, &mut put)
        } else {
            // time or z: the table's part first (with the refresh of the outputs), then the
            // stand-ins (a rare request: the buffers here are allocated per call).
            let table: Vec<u32> = idx.iter().copied().filter(|&i| i != TIME && !is_z(i)).collect();
            let mut got = vec![0.0; table.len()];
            let mut s = self.get_values(f, ty, &table, |k, v| got[k] = v);
            if s == Status::Ok && idx.iter().any(|&i| is_z(i)) {
                if self.mode == Mode::InitializationMode
                    && let Err(e) = self.refresh_outputs(f)
                {
                    s = e;
                } else if let Err(e) = self.fill_z(f) {
                    s = e;
                }
            }
            if s == Status::Ok {
                let mut k = 0;
                for (pos, &i) in idx.iter().enumerate() {
                    if i == TIME {
                        put(pos, self.time);
                    } else if is_z(i) {
                        put(pos, self.layout3().zbuf[(Z0 - i) as usize]);
                    } else {
                        put(pos, got[k]);
                        k += 1;
                    }
                }
            }
            s
        };
        self.layout3_mut().idx = idx;
        status
    }

    /// `fmi3Set{Float64,Int32,Boolean}`.
    pub fn set3(&mut self, f: Func, ty: VarType, vrs: &[u32], n_values: usize, get: impl Fn(usize) -> f64) -> Status {
        if let Err(s) = self.guard(f) {
            return s;
        }
        if let Err(s) = self.expand(f, ty, vrs, n_values, false) {
            return s;
        }
        // A refusal names the FMI 3.0 value reference and the position in `values` (the
        // table index of an element is no FMI 3.0 value reference).
        // Both are taken out of the layout for the call (no allocation) and put back.
        let idx = std::mem::take(&mut self.layout3_mut().idx);
        let len_at = std::mem::take(&mut self.layout3_mut().len_at);
        let name = |at: usize| {
            let (mut j, mut first) = (0, 0);
            while first + len_at[vrs[j] as usize] as usize <= at {
                first += len_at[vrs[j] as usize] as usize;
                j += 1;
            }
            format!("valueReferences[{j}] = {}, values[{at}]", vrs[j])
        };
        let status = self.write_values(f, ty, &idx, get, name);
        self.layout3_mut().idx = idx;
        self.layout3_mut().len_at = len_at;
        status
    }

    /// The getters and setters of the types without variables here: an empty request with
    /// `nValues` = 0 succeeds, any other is refused with the variable's actual type.
    pub fn other_type3(&mut self, f: Func, ty: OtherType, vrs: &[u32], n_values: usize) -> Status {
        if let Err(s) = self.guard(f) {
            return s;
        }
        match vrs.first() {
            None if n_values == 0 => Status::Ok,
            None => self.fail(f, &format!("nValues = {n_values}, but the 0 value references name 0 values")),
            Some(&vr) => {
                let l = self.layout3();
                let what = match M::variables().get(vr as usize) {
                    _ if vr == l.time_vr => "the Float64 variable time".to_string(),
                    _ if l.z.is_some_and(|(z, _)| z == vr) => "the Float64 variable z".to_string(),
                    Some(_) if l.len_at[vr as usize] == 0 => format!(
                        "no value reference of this FMU's FMI 3.0 model description (it is an element of the array {}, whose value reference is {})",
                        self.name3(l.owner[vr as usize]),
                        l.owner[vr as usize]
                    ),
                    Some(v) => {
                        format!("the {} variable {}", type3(v.ty), self.name3(self.layout3().owner[vr as usize]))
                    }
                    None => "no value reference of this FMU".to_string(),
                };
                self.fail(f, &format!("valueReferences[0] = {vr} is {what}; this FMU has no {} variables", ty.name()))
            }
        }
    }

    /// `fmi3EnterInitializationMode`: `fmi2SetupExperiment` and
    /// `fmi2EnterInitializationMode` in one call.
    pub fn enter_initialization_mode3(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        const F: Func = Func::EnterInitializationMode;
        if let Err(s) = self.guard(F) {
            return s;
        }
        match self.apply_experiment(F, tolerance, start_time, stop_time) {
            Status::Ok => self.enter_initialization_mode(),
            s => s,
        }
    }

    /// `fmi3DoStep`: `fmi2DoStep` and the out arguments. Events stay inside the step
    /// (`hasEventMode = false`), no early return, the simulation is never terminated by the
    /// FMU; `lastSuccessfulTime` is the FMU's time after the call (the start of a refused
    /// step, its end after a successful one).
    pub fn do_step3(&mut self, t: f64, h: f64) -> (Status, StepResult) {
        let s = self.do_step(t, h);
        (s, StepResult { last_successful_time: self.time, ..StepResult::default() })
    }

    /// The FMI 3.0 value reference of every Known an output (or, in Model Exchange, a state
    /// derivative) depends on, element by element: `fmi3GetVariableDependencies`.
    pub fn variable_dependencies3(&mut self, f: Func, dependent: u32) -> Result<Vec<Dependency3>, Status> {
        self.guard(f)?;
        let vars = M::variables();
        let l = self.layout3();
        let n = l.len_at.get(dependent as usize).copied().unwrap_or(0) as usize;
        let me = self.interface == Interface::ModelExchange;
        let is_unknown = n > 0 && {
            let v = &vars[dependent as usize];
            v.causality == Causality::Output || (me && v.derivative_of.is_some())
        };
        if !is_unknown {
            let what = if dependent == l.time_vr {
                "the independent variable time".to_string()
            } else if n == 0 {
                "no value reference of a variable of this FMU's FMI 3.0 model description".to_string()
            } else {
                format!("{}, a {} variable", self.name3(dependent), vars[dependent as usize].causality.as_str())
            };
            let msg = format!(
                "dependent = {dependent} is {what}; dependencies are defined for outputs{} (the Unknowns of ModelStructure)",
                if me { " and state derivatives" } else { "" }
            );
            return Err(self.fail(f, &msg));
        }
        let mut rows = Vec::new();
        let is_array = n > 1 || crate::vars::array_element(vars[dependent as usize].name).is_some();
        for (k, v) in vars[dependent as usize..dependent as usize + n].iter().enumerate() {
            // 1-based indices of the table; `None` ("all Knowns") does not occur in a table
            // that `check_table` accepts.
            let Some(deps) = crate::xml::output_dependencies(vars, v) else { continue };
            for d in deps.into_iter().map(|i| i - 1) {
                // In Co-Simulation only inputs are Knowns (states are no Knowns there).
                if !me && vars[d].causality != Causality::Input {
                    continue;
                }
                let owner = l.owner[d];
                let owner_is_array = l.len_at[owner as usize] > 1 || crate::vars::array_element(vars[d].name).is_some();
                rows.push(Dependency3 {
                    element_of_dependent: if is_array { k + 1 } else { 0 },
                    independent: owner,
                    element_of_independent: if owner_is_array { d - owner as usize + 1 } else { 0 },
                });
            }
        }
        Ok(rows)
    }

    /// `fmi3GetDirectionalDerivative`: Unknowns and Knowns by FMI 3.0 value reference, seed
    /// and sensitivity element by element.
    pub fn get_directional_derivative3(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Status {
        const F: Func = Func::GetDirectionalDerivative;
        if let Err(s) = self.call_guard(F) {
            return s;
        }
        let Some(u) = self.expand_all(F, unknowns, "unknowns", sensitivity.len(), "nSensitivity") else {
            return Status::Error;
        };
        let Some(k) = self.expand_all(F, knowns, "knowns", seed.len(), "nSeed") else {
            return Status::Error;
        };
        // The FMI 2.0 code below checks the same again, but its messages name table indices
        // (`vUnknown_ref[i]`, `dvKnown[j]`); these name the FMI 3.0 arguments.
        if let Some(msg) = self.derivative_refusal3(unknowns, knowns, seed) {
            return self.fail(F, &msg);
        }
        self.get_directional_derivative(&u, &k, seed, sensitivity)
    }

    /// Why a directional derivative of these FMI 3.0 arguments is refused, if it is: the
    /// Unknowns are outputs (and, in Model Exchange, state derivatives), the Knowns inputs
    /// (and, in Model Exchange after initialization, continuous states), the seed finite.
    fn derivative_refusal3(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Option<String> {
        let vars = M::variables();
        let me = self.interface == Interface::ModelExchange;
        for (j, &vr) in unknowns.iter().enumerate() {
            let v = &vars[vr as usize];
            if !(v.causality == Causality::Output || (me && v.derivative_of.is_some())) {
                return Some(format!(
                    "unknowns[{j}] = {vr} is the {} variable {}, not an output{} (the Unknowns of a directional derivative)",
                    v.causality.as_str(),
                    self.name3(vr),
                    if me { " or a state derivative" } else { "" }
                ));
            }
        }
        for (j, &vr) in knowns.iter().enumerate() {
            let v = &vars[vr as usize];
            let state = self.layout.states.contains(&vr);
            if v.causality == Causality::Input || (state && self.mode != Mode::InitializationMode) {
                continue;
            }
            let allowed = match (self.interface, self.mode) {
                (_, Mode::InitializationMode) => {
                    "inputs in Initialization Mode (derivatives with respect to parameters are not provided)"
                }
                (Interface::ModelExchange, _) => "inputs and continuous states",
                (Interface::CoSimulation, _) => "inputs (in Co-Simulation)",
            };
            return Some(format!(
                "knowns[{j}] = {vr} is the {} variable {}; the Knowns are {allowed}",
                v.causality.as_str(),
                self.name3(vr)
            ));
        }
        seed.iter().position(|x| !x.is_finite()).map(|i| format!("seed[{i}] = {} is not finite", seed[i]))
    }

    /// The table indices of Float64 variables given by FMI 3.0 value reference (for the
    /// directional derivative; `None` after the refusal is logged).
    fn expand_all(&mut self, f: Func, vrs: &[u32], what: &str, n: usize, count: &str) -> Option<Vec<u32>> {
        let l = self.layout3();
        let mut out = Vec::with_capacity(n);
        for (i, &vr) in vrs.iter().enumerate() {
            let len = l.len_at.get(vr as usize).copied().unwrap_or(0);
            if len == 0 || M::variables()[vr as usize].ty != VarType::Real {
                let why = if vr == l.time_vr {
                    "the independent variable time (derivatives with respect to time are not provided)".to_string()
                } else {
                    "no Float64 variable of this FMU's FMI 3.0 model description (or an element of an array)"
                        .to_string()
                };
                self.fail(f, &format!("{what}[{i}] = {vr} is {why}"));
                return None;
            }
            out.extend(vr..vr + len);
        }
        if out.len() != n {
            self.fail(
                f,
                &format!("{count} = {n}, but the {what} name {} values (an array counts its elements)", out.len()),
            );
            return None;
        }
        Some(out)
    }

    /// Logs a refusal of a function of the other standard's C names (an FMI 2.0 function
    /// called on an FMI 3.0 instance, or the reverse) and moves to the Error state.
    pub fn refuse_foreign(&mut self, c_name: &str, message: &str) -> Status {
        self.log(Status::Error, Category::Error, &format!("{c_name}: {message}"));
        if self.mode != Mode::Fatal {
            self.mode = Mode::Error;
        }
        Status::Error
    }
}
