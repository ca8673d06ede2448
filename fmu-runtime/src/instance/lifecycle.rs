//! Instantiation, logging, the guard of every call against the state machine, the
//! accessors, and the life-cycle functions (setup, initialization, terminate, reset).

use super::*;
use crate::logging::{LogFilter, Logger};
use crate::vars::Category;

impl<M: Model> Instance<M> {
    /// `fmi2Instantiate` after the C layer has turned its arguments into Rust values.
    /// Logs the reason and returns `None` on failure.
    pub fn instantiate(
        name: &str,
        interface: Interface,
        guid: &str,
        resource_location: Option<&str>,
        logger: Box<dyn Logger>,
        logging_on: bool,
    ) -> Option<Self> {
        Self::instantiate_as(Standard::Fmi2, name, interface, guid, resource_location, logger, logging_on)
    }

    /// [`Instance::instantiate`] through the functions of `standard`: for FMI 3.0 the
    /// token is the `instantiationToken` of the FMI 3.0 model description and
    /// `resource_location` the `resourcePath` (a path, not a URI).
    pub fn instantiate_as(
        standard: Standard,
        name: &str,
        interface: Interface,
        guid: &str,
        resource_location: Option<&str>,
        logger: Box<dyn Logger>,
        logging_on: bool,
    ) -> Option<Self> {
        let mut inst = Instance {
            name: name.to_string(),
            standard,
            fmi3: match standard {
                Standard::Fmi2 => None,
                Standard::Fmi3 => Some(Box::new(values3::Layout3::of::<M>())),
            },
            interface,
            layout: model_exchange::Layout::of::<M>(interface),
            logger,
            filter: LogFilter::new(logging_on),
            mode: Mode::Instantiated,
            values: crate::start_values::<M>(),
            scratch: crate::start_values::<M>(),
            model: None,
            outputs_stale: true,
            state_outputs_stale: true,
            params_checked: false,
            params_synced: false,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            resource_dir: None,
            guid: match standard {
                Standard::Fmi2 => crate::xml::guid::<M>(),
                Standard::Fmi3 => crate::xml3::instantiation_token::<M>(),
            },
        };
        let (f, token_arg, res_arg) = match (standard, interface) {
            (Standard::Fmi2, _) => ("fmi2Instantiate", "fmuGUID", "fmuResourceLocation"),
            (Standard::Fmi3, Interface::ModelExchange) => {
                ("fmi3InstantiateModelExchange", "instantiationToken", "resourcePath")
            }
            (Standard::Fmi3, Interface::CoSimulation) => {
                ("fmi3InstantiateCoSimulation", "instantiationToken", "resourcePath")
            }
        };
        if interface == Interface::ModelExchange && M::INFO.model_exchange.is_none() {
            let msg = match standard {
                Standard::Fmi2 => format!(
                    "{f}: fmuType = fmi2ModelExchange is not supported; {} is a Co-Simulation FMU (expected fmuType = fmi2CoSimulation)",
                    M::INFO.model_identifier
                ),
                Standard::Fmi3 => format!(
                    "{f}: {} is a Co-Simulation FMU, its model description declares no ModelExchange (use fmi3InstantiateCoSimulation)",
                    M::INFO.model_identifier
                ),
            };
            inst.log_error(&msg);
            return None;
        }
        let expected = &inst.guid;
        if guid != expected {
            let what = match standard {
                Standard::Fmi2 => "GUID",
                Standard::Fmi3 => "instantiationToken",
            };
            inst.log_error(&format!(
                "{f}: {token_arg} = \"{guid}\" does not match the {what} of this binary \"{expected}\" (was the FMU rebuilt and an old unpacked copy used?)"
            ));
            return None;
        }
        let resource = match (standard, resource_location) {
            (Standard::Fmi3, Some(path)) => Some(Ok(std::path::PathBuf::from(path))),
            (_, Some(loc)) => Some(crate::uri::resource_path(loc)),
            (_, None) => None,
        };
        match resource {
            None => inst.log(
                Status::Ok,
                Category::Events,
                &format!("{f}: no {res_arg} given (this FMU reads no resources)"),
            ),
            Some(Ok(p)) => inst.resource_dir = Some(p),
            Some(Err(e)) => inst.log(
                Status::Warning,
                Category::Warning,
                &format!("{f}: {e}; ignored, because this FMU reads no resources"),
            ),
        }
        inst.log(
            Status::Ok,
            Category::Events,
            &format!(
                "{f}: instance \"{name}\" of {} created for {}",
                M::INFO.model_identifier,
                interface.name_in(standard)
            ),
        );
        Some(inst)
    }

    // ---- logging -------------------------------------------------------------------

    /// Logs one message if the filter lets it through.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if self.filter.passes(status, category) {
            self.logger.log(status, category, message);
        }
    }

    /// The C name of `f` in the standard this instance was created through.
    pub fn fname(&self, f: Func) -> &'static str {
        f.name_in(self.standard)
    }

    /// The standard this instance was created through.
    pub fn standard(&self) -> Standard {
        self.standard
    }

    pub(super) fn log_error(&self, message: &str) {
        self.log(Status::Error, Category::Error, message);
    }

    /// Whether `logCalls` messages would be delivered (to skip formatting them).
    pub fn logs_calls(&self) -> bool {
        self.filter.passes(Status::Ok, Category::Calls)
    }

    /// Logs a refusal, moves to the Error state (unless Fatal) and returns `fmi2Error`.
    pub(super) fn fail(&mut self, f: Func, message: &str) -> Status {
        self.log_error(&format!("{}: {message}", self.fname(f)));
        if self.mode != Mode::Fatal {
            self.mode = Mode::Error;
        }
        Status::Error
    }

    /// Refuses a call for a reason found outside the instance (e.g. a NULL argument in the
    /// C layer): logs, moves to the Error state, returns `fmi2Error`.
    pub fn refuse(&mut self, f: Func, message: &str) -> Status {
        self.fail(f, message)
    }

    /// Checks the state machine for `f`: the function's interface, then the state.
    pub(super) fn guard(&mut self, f: Func) -> Result<(), Status> {
        let other_interface = f.interface().is_some_and(|i| i != self.interface);
        if !other_interface && f.allowed() & self.mode.bit() != 0 {
            return Ok(());
        }
        let msg = match f.interface() {
            Some(i) if other_interface && self.mode != Mode::Fatal => format!(
                "a function of {} only; this instance of {} was instantiated as {}",
                i.name_in(self.standard),
                M::INFO.model_identifier,
                self.interface.name_in(self.standard)
            ),
            _ => format!(
                "not allowed in state {} (allowed in: {})",
                self.mode.name_in(self.standard),
                f.allowed_names(self.standard)
            ),
        };
        if self.mode == Mode::Fatal {
            self.log_error(&format!("{}: {msg}; the instance can only be freed", self.fname(f)));
            return Err(Status::Error);
        }
        Err(self.fail(f, &msg))
    }

    /// Marks the instance unusable after a panic inside the FMU and logs why.
    pub fn poison(&mut self, f: Func, what: &str) {
        self.mode = Mode::Fatal;
        self.log(
            Status::Fatal,
            Category::Error,
            &format!("{}: internal error ({what}); the instance is unusable and can only be freed", self.fname(f)),
        );
    }

    // ---- accessors -------------------------------------------------------------------

    pub fn mode(&self) -> Mode {
        self.mode
    }
    pub fn interface(&self) -> Interface {
        self.interface
    }
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }
    /// The GUID of this binary (that of its `modelDescription.xml`).
    pub fn guid(&self) -> &str {
        &self.guid
    }
    /// All values by value reference (outputs as last computed).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    // ---- life cycle ------------------------------------------------------------------

    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.guard(Func::SetDebugLogging) {
            return s;
        }
        match self.filter.set(logging_on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(Func::SetDebugLogging, &e),
        }
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status {
        const F: Func = Func::SetupExperiment;
        if let Err(s) = self.guard(F) {
            return s;
        }
        self.apply_experiment(F, tolerance, start_time, stop_time)
    }

    /// The checks and the effect of `fmi2SetupExperiment` (in FMI 3.0 part of
    /// `fmi3EnterInitializationMode`), after the guard.
    pub(super) fn apply_experiment(
        &mut self,
        f: Func,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if !start_time.is_finite() {
            return self.fail(f, &format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return self.fail(f, &format!("stopTime = {stop} must be finite and >= startTime = {start_time}"));
        }
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return self.fail(f, &format!("tolerance = {tol} must be finite and > 0"));
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        self.last_successful_time = start_time;
        self.outputs_stale = true;
        self.state_outputs_stale = true;
        if self.logs_calls() {
            self.log(
                Status::Ok,
                Category::Calls,
                &format!(
                    "{}: startTime = {start_time}, stopTime = {stop_time:?}, tolerance = {tolerance:?} (fixed-step integrators: the tolerance is not used)",
                    self.fname(f)
                ),
            );
        }
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.guard(Func::EnterInitializationMode) {
            return s;
        }
        self.mode = Mode::InitializationMode;
        self.outputs_stale = true;
        self.state_outputs_stale = true;
        self.log(
            Status::Ok,
            Category::Events,
            &format!("{}: entered Initialization Mode", self.fname(Func::EnterInitializationMode)),
        );
        Status::Ok
    }

    /// Builds the model from the current values at the start time.
    pub(super) fn build_model(&mut self, f: Func) -> Result<(), Status> {
        if let Err(e) = M::check_values(&self.values) {
            return Err(self.fail(f, &e));
        }
        match M::new(&self.values, self.start_time) {
            Ok(m) => {
                self.model = Some(m);
                self.params_synced = true;
                Ok(())
            }
            Err(e) => Err(self.fail(f, &format!("cannot initialize at t = {}: {e}", self.start_time))),
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: Func = Func::ExitInitializationMode;
        if let Err(s) = self.guard(F) {
            return s;
        }
        if let Err(s) = self.build_model(F) {
            return s;
        }
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        if let Err(s) = self.refresh_outputs(F) {
            return s;
        }
        // Model Exchange continues in Event Mode, where the master calls
        // fmi2NewDiscreteStates before it integrates (FMI 2.0.4 §3.2.3).
        self.mode = match self.interface {
            Interface::CoSimulation => Mode::StepComplete,
            Interface::ModelExchange => Mode::EventMode,
        };
        self.log(Status::Ok, Category::Events, &format!("{}: initialized at t = {}", self.fname(F), self.time));
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.guard(Func::Terminate) {
            return s;
        }
        self.mode = Mode::Terminated;
        self.log(
            Status::Ok,
            Category::Events,
            &format!("{}: terminated at t = {}", self.fname(Func::Terminate), self.time),
        );
        Status::Ok
    }

    /// `fmi2Reset`: everything as after `fmi2Instantiate` (values back to the start
    /// values, no model, time 0); the logger, the log filter and the resource location
    /// are kept.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.guard(Func::Reset) {
            return s;
        }
        self.values = crate::start_values::<M>();
        self.scratch.copy_from_slice(&self.values);
        self.model = None;
        self.outputs_stale = true;
        self.state_outputs_stale = true;
        self.params_checked = false;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        self.last_successful_time = 0.0;
        self.mode = Mode::Instantiated;
        self.log(
            Status::Ok,
            Category::Events,
            &format!("{}: back to Instantiated with the start values", self.fname(Func::Reset)),
        );
        Status::Ok
    }
}
