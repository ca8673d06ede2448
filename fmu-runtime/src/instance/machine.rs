//! The FMI 2.0 state machines of Co-Simulation and Model Exchange: the states ([`Mode`]),
//! the interfaces ([`Interface`]), the functions ([`Func`]) and the table of the states in
//! which each function may be called.

/// The interface an instance was created for (`fmuType` of `fmi2Instantiate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// The `fmi2Type` name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "fmi2ModelExchange",
            Interface::CoSimulation => "fmi2CoSimulation",
        }
    }
}

/// The states of the FMI 2.0 state machines this implementation can be in. `StepComplete`
/// belongs to Co-Simulation only (`stepInProgress`, `stepFailed` and `stepCanceled` never
/// occur: steps are synchronous and either succeed or return `fmi2Error`); `EventMode` and
/// `ContinuousTimeMode` to Model Exchange only; the others to both.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    Fatal,
    EventMode,
    ContinuousTimeMode,
}

impl Mode {
    pub(super) const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// The name used in log messages.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::InitializationMode => "InitializationMode",
            Mode::StepComplete => "StepComplete",
            Mode::Terminated => "Terminated",
            Mode::Error => "Error",
            Mode::Fatal => "Fatal",
            Mode::EventMode => "EventMode",
            Mode::ContinuousTimeMode => "ContinuousTimeMode",
        }
    }

    pub(super) const ALL: [Mode; 8] = [
        Mode::Instantiated,
        Mode::InitializationMode,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
        Mode::StepComplete,
        Mode::Terminated,
        Mode::Error,
        Mode::Fatal,
    ];
}

pub(super) const INST: u8 = Mode::Instantiated.bit();
pub(super) const INIT: u8 = Mode::InitializationMode.bit();
pub(super) const STEP: u8 = Mode::StepComplete.bit();
pub(super) const TERM: u8 = Mode::Terminated.bit();
pub(super) const ERR: u8 = Mode::Error.bit();
pub(super) const FATAL: u8 = Mode::Fatal.bit();
pub(super) const EVENT: u8 = Mode::EventMode.bit();
pub(super) const CT: u8 = Mode::ContinuousTimeMode.bit();
pub(super) const ANY_BUT_FATAL: u8 = INST | INIT | EVENT | CT | STEP | TERM | ERR;

/// The instance-level FMI functions, with the states each is allowed in: one table for
/// both interfaces (FMI 2.0.4 §3.2.3, Model Exchange, and §4.2.4, Co-Simulation), whose
/// interface-specific states (`StepComplete`; `EventMode`, `ContinuousTimeMode`) never
/// meet in one instance. A function of one interface only ([`Func::interface`]) is also
/// refused, with that reason, in an instance of the other.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Func {
    /// The C name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi2SetDebugLogging",
            Func::FreeInstance => "fmi2FreeInstance",
            Func::SetupExperiment => "fmi2SetupExperiment",
            Func::EnterInitializationMode => "fmi2EnterInitializationMode",
            Func::ExitInitializationMode => "fmi2ExitInitializationMode",
            Func::Terminate => "fmi2Terminate",
            Func::Reset => "fmi2Reset",
            Func::GetReal => "fmi2GetReal",
            Func::GetInteger => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetReal => "fmi2SetReal",
            Func::SetInteger => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetFmuState => "fmi2GetFMUstate",
            Func::SetFmuState => "fmi2SetFMUstate",
            Func::FreeFmuState => "fmi2FreeFMUstate",
            Func::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Func::SerializeFmuState => "fmi2SerializeFMUstate",
            Func::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Func::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Func::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
            Func::EnterEventMode => "fmi2EnterEventMode",
            Func::NewDiscreteStates => "fmi2NewDiscreteStates",
            Func::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Func::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Func::SetTime => "fmi2SetTime",
            Func::SetContinuousStates => "fmi2SetContinuousStates",
            Func::GetDerivatives => "fmi2GetDerivatives",
            Func::GetEventIndicators => "fmi2GetEventIndicators",
            Func::GetContinuousStates => "fmi2GetContinuousStates",
            Func::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The one interface the function belongs to, or `None` for a function of both.
    pub const fn interface(self) -> Option<Interface> {
        match self {
            Func::SetRealInputDerivatives
            | Func::GetRealOutputDerivatives
            | Func::DoStep
            | Func::CancelStep
            | Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => Some(Interface::CoSimulation),
            Func::EnterEventMode
            | Func::NewDiscreteStates
            | Func::EnterContinuousTimeMode
            | Func::CompletedIntegratorStep
            | Func::SetTime
            | Func::SetContinuousStates
            | Func::GetDerivatives
            | Func::GetEventIndicators
            | Func::GetContinuousStates
            | Func::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    /// The states in which the function may be called.
    ///
    /// Deliberate deviations from the standard's table, each more permissive and each
    /// harmless: `fmi2Terminate` is also accepted in Instantiated, InitializationMode and
    /// Terminated (libcosim#597: masters terminate after a failed set-up; in Model Exchange
    /// the standard allows it in EventMode and ContinuousTimeMode);
    /// `fmi2FreeInstance` is accepted in every state including Fatal.
    ///
    /// For the FMU state functions: `fmi2GetFMUstate`, `fmi2SerializedFMUstateSize` and
    /// `fmi2SerializeFMUstate` are also accepted in Instantiated (as in the FMU SDK's
    /// `fmuTemplate.c`, whose masks allow every FMU state function wherever
    /// `fmi2FreeInstance` is; a state saved there is well defined);
    /// `fmi2FreeFMUstate` is also accepted in Fatal, so that a master can still release its
    /// saved states (they are independent of the instance and freeing one reads nothing of
    /// the poisoned instance).
    pub const fn allowed(self) -> u8 {
        match self {
            Func::SetDebugLogging => ANY_BUT_FATAL,
            Func::FreeInstance => ANY_BUT_FATAL | FATAL,
            Func::SetupExperiment | Func::EnterInitializationMode => INST,
            Func::ExitInitializationMode => INIT,
            Func::Terminate => INST | INIT | EVENT | CT | STEP | TERM,
            Func::Reset => ANY_BUT_FATAL,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => {
                INIT | EVENT | CT | STEP | TERM | ERR
            }
            // Which variable may be set in which state is checked per variable
            // (`Instance::check_set`): in ContinuousTimeMode continuous inputs only.
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => INST | INIT | EVENT | CT | STEP,
            Func::GetFmuState | Func::SerializedFmuStateSize | Func::SerializeFmuState => ANY_BUT_FATAL,
            Func::SetFmuState | Func::DeSerializeFmuState => ANY_BUT_FATAL,
            Func::FreeFmuState => ANY_BUT_FATAL | FATAL,
            Func::GetDirectionalDerivative => INIT | EVENT | CT | STEP | TERM | ERR,
            Func::SetRealInputDerivatives => INST | INIT | STEP,
            Func::GetRealOutputDerivatives => STEP | TERM | ERR,
            Func::DoStep => STEP,
            Func::CancelStep => 0,
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => STEP | TERM | ERR,
            Func::EnterEventMode => EVENT | CT,
            Func::NewDiscreteStates | Func::EnterContinuousTimeMode => EVENT,
            Func::CompletedIntegratorStep | Func::SetContinuousStates => CT,
            Func::SetTime => EVENT | CT,
            Func::GetEventIndicators | Func::GetContinuousStates => INIT | EVENT | CT | TERM | ERR,
            Func::GetDerivatives => EVENT | CT | TERM | ERR,
            Func::GetNominalsOfContinuousStates => INST | EVENT | CT | TERM | ERR,
        }
    }

    pub(super) fn allowed_names(self) -> String {
        let names: Vec<&str> = Mode::ALL.iter().filter(|m| self.allowed() & m.bit() != 0).map(|m| m.name()).collect();
        if names.is_empty() { "no state".to_string() } else { names.join(", ") }
    }
}
