//! `fmi2Get*Status` and the refusal of functions for capabilities declared false.

use super::*;
use crate::vars::Category;

/// `fmi2StatusKind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusKind {
    DoStepStatus,
    PendingStatus,
    LastSuccessfulTime,
    Terminated,
    Unknown(i32),
}

impl StatusKind {
    pub fn from_raw(k: i32) -> Self {
        match k {
            0 => StatusKind::DoStepStatus,
            1 => StatusKind::PendingStatus,
            2 => StatusKind::LastSuccessfulTime,
            3 => StatusKind::Terminated,
            other => StatusKind::Unknown(other),
        }
    }
}

impl<M: Model> Instance<M> {
    // ---- status ----------------------------------------------------------------------

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is given; every other kind is
    /// answered with `fmi2Discard` (see [`Instance::status_unavailable`]).
    pub fn get_real_status(&mut self, kind: StatusKind) -> Result<f64, Status> {
        const F: Func = Func::GetRealStatus;
        self.guard(F)?;
        match kind {
            StatusKind::LastSuccessfulTime => Ok(self.last_successful_time),
            other => Err(self.status_unavailable(F, other)),
        }
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is given (always false: the FMU never asks
    /// the master to end the run); every other kind is answered with `fmi2Discard`.
    pub fn get_boolean_status(&mut self, kind: StatusKind) -> Result<bool, Status> {
        const F: Func = Func::GetBooleanStatus;
        self.guard(F)?;
        match kind {
            StatusKind::Terminated => Ok(false),
            other => Err(self.status_unavailable(F, other)),
        }
    }

    /// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetStringStatus`: no status kind is
    /// defined for them outside asynchronous steps, which this FMU does not do, so every
    /// kind is answered with `fmi2Discard`.
    pub fn get_other_status(&mut self, f: Func, kind: StatusKind) -> Status {
        if let Err(s) = self.guard(f) {
            return s;
        }
        self.status_unavailable(f, kind)
    }

    /// A status query this FMU cannot answer: FMI 2.0.4 §2.1.3 ("For co-simulation:
    /// fmi2Discard is returned also if the slave is not able to return the required status
    /// information. The master has to decide if the simulation run can be continued") and
    /// §4.2.3. Logs the function, the kind and why, writes nothing, returns `fmi2Discard`
    /// and leaves the instance in its state (unlike a refusal, which moves it to Error).
    pub(super) fn status_unavailable(&mut self, f: Func, kind: StatusKind) -> Status {
        let (name, why) = match kind {
            StatusKind::DoStepStatus => (
                "fmi2DoStepStatus".to_string(),
                "it is defined only while an asynchronous fmi2DoStep is pending, and fmi2DoStep never returns fmi2Pending here (canRunAsynchronuously = false)",
            ),
            StatusKind::PendingStatus => (
                "fmi2PendingStatus".to_string(),
                "it is defined only while an asynchronous fmi2DoStep is pending, and fmi2DoStep never returns fmi2Pending here (canRunAsynchronuously = false)",
            ),
            StatusKind::LastSuccessfulTime => {
                ("fmi2LastSuccessfulTime".to_string(), "it is an fmi2Real status: ask fmi2GetRealStatus")
            }
            StatusKind::Terminated => {
                ("fmi2Terminated".to_string(), "it is an fmi2Boolean status: ask fmi2GetBooleanStatus")
            }
            StatusKind::Unknown(k) => (
                if k < 0 { format!("{} ({k} as a signed C int)", k as u32) } else { format!("{k}") },
                "it is not an fmi2StatusKind (fmi2DoStepStatus = 0, fmi2PendingStatus = 1, fmi2LastSuccessfulTime = 2, fmi2Terminated = 3)",
            ),
        };
        let msg = format!(
            "{}: status kind {name} is not available: {why}; fmi2Discard, nothing written, the instance stays in state {}",
            self.fname(f),
            self.mode.name_in(self.standard)
        );
        self.log(Status::Discard, Category::Warning, &msg);
        Status::Discard
    }

    /// Refuses a function for a capability the model description declares false.
    pub fn unsupported(&mut self, f: Func, why: &str) -> Status {
        // An FMI 3.0 function allowed in no state here (one of a capability this FMU does not
        // declare) is refused with that reason rather than with the empty list of states.
        let nowhere = self.standard == Standard::Fmi3 && f.allowed() == 0 && self.mode != Mode::Fatal;
        if !nowhere && let Err(s) = self.guard(f) {
            return s;
        }
        self.fail(f, why)
    }
}
