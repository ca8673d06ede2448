//! The instance's side of the six FMU state functions: save into and restore from an
//! [`FmuState`], free, and (de)serialize (the format is in [`super::state`]).

use super::*;
use crate::vars::Category;

impl<M: Model> Instance<M> {
    // ---- FMU state -------------------------------------------------------------------

    /// Checks the capability flags of the model description and the state machine for one
    /// of the six FMU state functions. The C layer calls it before it looks at any state
    /// pointer, so that a model without the capability refuses with that reason.
    pub fn state_guard(&mut self, f: Func) -> Result<(), Status> {
        self.guard(f)?;
        let serializing =
            matches!(f, Func::SerializedFmuStateSize | Func::SerializeFmuState | Func::DeserializeFmuState);
        let missing = if !M::INFO.can_get_and_set_fmu_state {
            Some("canGetAndSetFMUstate")
        } else if serializing && !M::INFO.can_serialize_fmu_state {
            Some("canSerializeFMUstate")
        } else {
            None
        };
        match missing {
            None => Ok(()),
            Some(flag) => Err(self.fail(
                f,
                &format!("{flag} is false in the model description of {}: not supported", M::INFO.model_identifier),
            )),
        }
    }

    pub(super) fn logs_events(&self) -> bool {
        self.filter.passes(Status::Ok, Category::Events)
    }

    /// Copies everything that determines the future into `s`, reusing its allocations.
    pub(super) fn save_into(&self, s: &mut FmuState<M>) {
        s.mode = self.mode;
        s.start_time = self.start_time;
        s.stop_time = self.stop_time;
        s.time = self.time;
        s.last_successful_time = self.last_successful_time;
        s.values.clone_from(&self.values);
        s.model.clone_from(&self.model);
        s.outputs_stale = self.outputs_stale;
    }

    pub(super) fn log_saved(&self, f: Func) {
        if self.logs_events() {
            let msg = format!(
                "{}: saved the state at t = {} in state {}",
                self.fname(f),
                self.time,
                self.mode.name_in(self.standard)
            );
            self.log(Status::Ok, Category::Events, &msg);
        }
    }

    /// `fmi2GetFMUstate` with `*FMUstate == NULL`: a new saved state (a deep copy).
    pub fn get_fmu_state(&mut self) -> Result<FmuState<M>, Status> {
        const F: Func = Func::GetFmuState;
        self.state_guard(F)?;
        let mut s = FmuState {
            mode: self.mode,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            values: Vec::new(),
            model: None,
            outputs_stale: true,
        };
        self.save_into(&mut s);
        self.log_saved(F);
        Ok(s)
    }

    /// `fmi2GetFMUstate` with a state previously returned: overwrites it in place (no
    /// allocation once its buffers have the right size, so a master may save every step).
    pub fn get_fmu_state_into(&mut self, s: &mut FmuState<M>) -> Status {
        const F: Func = Func::GetFmuState;
        if let Err(st) = self.state_guard(F) {
            return st;
        }
        self.save_into(s);
        self.log_saved(F);
        Status::Ok
    }

    /// `fmi2SetFMUstate`: restores everything saved in `s` (not the logger, the log filter,
    /// the name or the resource location) and leaves the instance in the saved mode. Legal
    /// in every state but Fatal, in particular in Error. A state saved in the Error state
    /// restores to the Error state, with `fmi2Warning` and a message saying so.
    pub fn set_fmu_state(&mut self, s: &FmuState<M>) -> Status {
        const F: Func = Func::SetFmuState;
        if let Err(st) = self.state_guard(F) {
            return st;
        }
        // One FMU, two interfaces: a state of one cannot continue in an instance of the other.
        let of_interface = match s.mode {
            Mode::StepComplete => Some(Interface::CoSimulation),
            Mode::EventMode | Mode::ContinuousTimeMode => Some(Interface::ModelExchange),
            _ => None,
        };
        if let Some(i) = of_interface
            && i != self.interface
        {
            return self.fail(
                F,
                &format!(
                    "the state was saved in state {} by an instance of {}; this instance is {}",
                    s.mode.name_in(self.standard),
                    i.name_in(self.standard),
                    self.interface.name_in(self.standard)
                ),
            );
        }
        self.mode = s.mode;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.time = s.time;
        self.last_successful_time = s.last_successful_time;
        self.values.clone_from(&s.values);
        self.scratch.clone_from(&s.values);
        self.model.clone_from(&s.model);
        self.outputs_stale = s.outputs_stale;
        self.state_outputs_stale = true;
        self.params_checked = false;
        self.params_synced = false;
        if s.mode == Mode::Error {
            self.log(
                Status::Warning,
                Category::Warning,
                &format!(
                    "{}: restored a state that was saved in the Error state (t = {}); the instance is in the Error state again. Restore a state saved in a non-erroneous state to continue the run, or call fmi2Reset",
                    self.fname(F),
                    s.time
                ),
            );
            return Status::Warning;
        }
        if self.logs_events() {
            let msg = format!(
                "{}: restored the state saved at t = {} in state {}",
                self.fname(F),
                s.time,
                s.mode.name_in(self.standard)
            );
            self.log(Status::Ok, Category::Events, &msg);
        }
        Status::Ok
    }

    /// `fmi2FreeFMUstate` (the C layer releases the memory after this returns OK).
    pub fn free_fmu_state(&mut self) -> Status {
        const F: Func = Func::FreeFmuState;
        if let Err(st) = self.state_guard(F) {
            return st;
        }
        if self.logs_events() {
            self.log(Status::Ok, Category::Events, &format!("{}: freed a state", self.fname(Func::FreeFmuState)));
        }
        Status::Ok
    }

    /// Refuses a state saved in the Error state for serialization.
    pub(super) fn check_serializable(&mut self, f: Func, s: &FmuState<M>) -> Result<(), Status> {
        if s.mode == Mode::Error {
            return Err(self.fail(
                f,
                &format!(
                    "argument FMUstate was saved in the Error state (t = {}); only a state saved in a non-erroneous state can be serialized, because only such a state can be continued from",
                    s.time
                ),
            ));
        }
        Ok(())
    }

    /// `fmi2SerializedFMUstateSize`: the exact size, the same for every state of this model.
    pub fn serialized_fmu_state_size(&mut self, s: &FmuState<M>) -> Result<usize, Status> {
        const F: Func = Func::SerializedFmuStateSize;
        self.state_guard(F)?;
        self.check_serializable(F, s)?;
        Ok(state::serialized_size::<M>(&self.guid))
    }

    /// `fmi2SerializeFMUstate` into `out` (its length is the `size` argument). Refuses a
    /// buffer smaller than [`Instance::serialized_fmu_state_size`]; writes exactly that
    /// many bytes at its start.
    pub fn serialize_fmu_state(&mut self, s: &FmuState<M>, out: &mut [u8]) -> Status {
        const F: Func = Func::SerializeFmuState;
        if let Err(st) = self.state_guard(F).and_then(|()| self.check_serializable(F, s)) {
            return st;
        }
        let need = state::serialized_size::<M>(&self.guid);
        if out.len() < need {
            return self.fail(
                F,
                &format!(
                    "argument size = {} is too small: the serialized state needs {need} bytes (as returned by {})",
                    out.len(),
                    self.fname(Func::SerializedFmuStateSize)
                ),
            );
        }
        match state::serialize(s, &self.guid, out) {
            Ok(n) => {
                if self.logs_events() {
                    let msg = format!("{}: serialized the state at t = {} into {n} bytes", self.fname(F), s.time);
                    self.log(Status::Ok, Category::Events, &msg);
                }
                Status::Ok
            }
            Err(e) => self.fail(F, &format!("argument FMUstate: {e}")),
        }
    }

    /// `fmi2DeSerializeFMUstate`: validates `bytes` (see [`state`]) and rebuilds the
    /// state. The instance itself is unchanged until `fmi2SetFMUstate`; any mode but Fatal
    /// will do, in particular a fresh, not initialized instance.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState<M>, Status> {
        const F: Func = Func::DeserializeFmuState;
        self.state_guard(F)?;
        match state::deserialize::<M>(bytes, &self.guid) {
            Ok(s) => {
                if self.logs_events() {
                    let msg = format!(
                        "{}: read a state at t = {} in state {} from {} bytes",
                        self.fname(F),
                        s.time,
                        s.mode.name_in(self.standard),
                        bytes.len()
                    );
                    self.log(Status::Ok, Category::Events, &msg);
                }
                Ok(s)
            }
            Err(e) => Err(self.fail(F, &format!("argument serializedState (size = {}) refused: {e}", bytes.len()))),
        }
    }
}
