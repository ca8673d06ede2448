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

    /// The interface's name in the messages of an instance of `standard`.
    pub fn name_in(self, standard: Standard) -> &'static str {
        match (standard, self) {
            (Standard::Fmi2, i) => i.name(),
            (Standard::Fmi3, Interface::ModelExchange) => "Model Exchange (fmi3InstantiateModelExchange)",
            (Standard::Fmi3, Interface::CoSimulation) => "Co-Simulation (fmi3InstantiateCoSimulation)",
        }
    }
}

/// The version of the standard an instance was created through (`fmi2Instantiate` or an
/// `fmi3Instantiate…`): the same state machine and the same model, with the function names
/// of that version in every message and the value references of that version
/// ([`crate::vars::variables3`] for FMI 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// The FMI 3.0 types this project's FMUs have no variable of (their getters and setters
/// exist, as FMI 3.0 requires, and accept only empty requests).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OtherType {
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    UInt32,
    Int64,
    UInt64,
    String,
    Binary,
    Clock,
}

impl OtherType {
    /// The type's name in FMI 3.0.
    pub fn name(self) -> &'static str {
        match self {
            OtherType::Float32 => "Float32",
            OtherType::Int8 => "Int8",
            OtherType::UInt8 => "UInt8",
            OtherType::Int16 => "Int16",
            OtherType::UInt16 => "UInt16",
            OtherType::UInt32 => "UInt32",
            OtherType::Int64 => "Int64",
            OtherType::UInt64 => "UInt64",
            OtherType::String => "String",
            OtherType::Binary => "Binary",
            OtherType::Clock => "Clock",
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

    /// The name in the messages of an instance of `standard` (FMI 3.0 calls the state after
    /// initialization of Co-Simulation Step Mode).
    pub fn name_in(self, standard: Standard) -> &'static str {
        match (standard, self) {
            (Standard::Fmi3, Mode::StepComplete) => "StepMode",
            _ => self.name(),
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
/// refused, with that reason, in an instance of the other. A function both standards have
/// is named as FMI 3.0 names it (`GetFloat64` is `fmi2GetReal` and `fmi3GetFloat64`);
/// [`Func::name_in`] gives each standard's C name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetFloat64,
    GetInt32,
    GetBoolean,
    GetString,
    SetFloat64,
    SetInt32,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeserializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    // ---- FMI 3.0 only ----
    /// `fmi3Get<type>` of a type without variables here.
    GetOther(OtherType),
    /// `fmi3Set<type>` of a type without variables here.
    SetOther(OtherType),
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    /// The clock functions (`fmi3GetIntervalDecimal` and the rest): no clocks here.
    Clocks(&'static str),
    EvaluateDiscreteStates,
    EnterStepMode,
    ActivateModelPartition,
    GetNumberOfContinuousStates,
    GetNumberOfEventIndicators,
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
            Func::GetFloat64 => "fmi2GetReal",
            Func::GetInt32 => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetFloat64 => "fmi2SetReal",
            Func::SetInt32 => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetFmuState => "fmi2GetFMUstate",
            Func::SetFmuState => "fmi2SetFMUstate",
            Func::FreeFmuState => "fmi2FreeFMUstate",
            Func::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Func::SerializeFmuState => "fmi2SerializeFMUstate",
            Func::DeserializeFmuState => "fmi2DeSerializeFMUstate",
            Func::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Func::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
            Func::EnterEventMode => "fmi2EnterEventMode",
            Func::UpdateDiscreteStates => "fmi2NewDiscreteStates",
            Func::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Func::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Func::SetTime => "fmi2SetTime",
            Func::SetContinuousStates => "fmi2SetContinuousStates",
            Func::GetDerivatives => "fmi2GetDerivatives",
            Func::GetEventIndicators => "fmi2GetEventIndicators",
            Func::GetContinuousStates => "fmi2GetContinuousStates",
            Func::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
            _ => self.name3(),
        }
    }

    /// The C name in FMI 3.0 (the function of FMI 3.0 that does what this one does; for the
    /// FMI 2.0-only functions their FMI 2.0 name).
    pub fn name3(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi3SetDebugLogging",
            Func::FreeInstance => "fmi3FreeInstance",
            Func::SetupExperiment | Func::EnterInitializationMode => "fmi3EnterInitializationMode",
            Func::ExitInitializationMode => "fmi3ExitInitializationMode",
            Func::Terminate => "fmi3Terminate",
            Func::Reset => "fmi3Reset",
            Func::GetFloat64 => "fmi3GetFloat64",
            Func::GetInt32 => "fmi3GetInt32",
            Func::GetBoolean => "fmi3GetBoolean",
            Func::GetString => "fmi3GetString",
            Func::SetFloat64 => "fmi3SetFloat64",
            Func::SetInt32 => "fmi3SetInt32",
            Func::SetBoolean => "fmi3SetBoolean",
            Func::SetString => "fmi3SetString",
            Func::GetFmuState => "fmi3GetFMUState",
            Func::SetFmuState => "fmi3SetFMUState",
            Func::FreeFmuState => "fmi3FreeFMUState",
            Func::SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            Func::SerializeFmuState => "fmi3SerializeFMUState",
            Func::DeserializeFmuState => "fmi3DeserializeFMUState",
            Func::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Func::GetOutputDerivatives => "fmi3GetOutputDerivatives",
            Func::DoStep => "fmi3DoStep",
            Func::EnterEventMode => "fmi3EnterEventMode",
            Func::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            Func::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Func::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Func::SetTime => "fmi3SetTime",
            Func::SetContinuousStates => "fmi3SetContinuousStates",
            Func::GetDerivatives => "fmi3GetContinuousStateDerivatives",
            Func::GetEventIndicators => "fmi3GetEventIndicators",
            Func::GetContinuousStates => "fmi3GetContinuousStates",
            Func::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            Func::GetOther(t) => match t {
                OtherType::Float32 => "fmi3GetFloat32",
                OtherType::Int8 => "fmi3GetInt8",
                OtherType::UInt8 => "fmi3GetUInt8",
                OtherType::Int16 => "fmi3GetInt16",
                OtherType::UInt16 => "fmi3GetUInt16",
                OtherType::UInt32 => "fmi3GetUInt32",
                OtherType::Int64 => "fmi3GetInt64",
                OtherType::UInt64 => "fmi3GetUInt64",
                OtherType::String => "fmi3GetString",
                OtherType::Binary => "fmi3GetBinary",
                OtherType::Clock => "fmi3GetClock",
            },
            Func::SetOther(t) => match t {
                OtherType::Float32 => "fmi3SetFloat32",
                OtherType::Int8 => "fmi3SetInt8",
                OtherType::UInt8 => "fmi3SetUInt8",
                OtherType::Int16 => "fmi3SetInt16",
                OtherType::UInt16 => "fmi3SetUInt16",
                OtherType::UInt32 => "fmi3SetUInt32",
                OtherType::Int64 => "fmi3SetInt64",
                OtherType::UInt64 => "fmi3SetUInt64",
                OtherType::String => "fmi3SetString",
                OtherType::Binary => "fmi3SetBinary",
                OtherType::Clock => "fmi3SetClock",
            },
            Func::GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            Func::GetVariableDependencies => "fmi3GetVariableDependencies",
            Func::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            Func::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            Func::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Func::Clocks(name) => name,
            Func::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            Func::EnterStepMode => "fmi3EnterStepMode",
            Func::ActivateModelPartition => "fmi3ActivateModelPartition",
            Func::GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            Func::GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            Func::SetRealInputDerivatives
            | Func::CancelStep
            | Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => self.name(),
        }
    }

    /// The C name in the standard `standard`.
    pub fn name_in(self, standard: Standard) -> &'static str {
        match standard {
            Standard::Fmi2 => self.name(),
            Standard::Fmi3 => self.name3(),
        }
    }

    /// The one interface the function belongs to, or `None` for a function of both.
    pub const fn interface(self) -> Option<Interface> {
        match self {
            Func::SetRealInputDerivatives
            | Func::GetOutputDerivatives
            | Func::DoStep
            | Func::CancelStep
            | Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => Some(Interface::CoSimulation),
            Func::EnterEventMode
            | Func::UpdateDiscreteStates
            | Func::EnterContinuousTimeMode
            | Func::CompletedIntegratorStep
            | Func::SetTime
            | Func::SetContinuousStates
            | Func::GetDerivatives
            | Func::GetEventIndicators
            | Func::GetContinuousStates
            | Func::GetNominalsOfContinuousStates
            | Func::GetNumberOfContinuousStates
            | Func::GetNumberOfEventIndicators => Some(Interface::ModelExchange),
            Func::EnterStepMode => Some(Interface::CoSimulation),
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
            Func::GetFloat64 | Func::GetInt32 | Func::GetBoolean | Func::GetString => {
                INIT | EVENT | CT | STEP | TERM | ERR
            }
            // Which variable may be set in which state is checked per variable
            // (`Instance::check_set`): in ContinuousTimeMode continuous inputs only.
            Func::SetFloat64 | Func::SetInt32 | Func::SetBoolean | Func::SetString => INST | INIT | EVENT | CT | STEP,
            Func::GetFmuState | Func::SerializedFmuStateSize | Func::SerializeFmuState => ANY_BUT_FATAL,
            Func::SetFmuState | Func::DeserializeFmuState => ANY_BUT_FATAL,
            Func::FreeFmuState => ANY_BUT_FATAL | FATAL,
            Func::GetDirectionalDerivative => INIT | EVENT | CT | STEP | TERM | ERR,
            Func::SetRealInputDerivatives => INST | INIT | STEP,
            Func::GetOutputDerivatives => STEP | TERM | ERR,
            Func::DoStep => STEP,
            Func::CancelStep => 0,
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => STEP | TERM | ERR,
            Func::EnterEventMode => EVENT | CT,
            Func::UpdateDiscreteStates | Func::EnterContinuousTimeMode => EVENT,
            Func::CompletedIntegratorStep | Func::SetContinuousStates => CT,
            Func::SetTime => EVENT | CT,
            Func::GetEventIndicators | Func::GetContinuousStates => INIT | EVENT | CT | TERM | ERR,
            Func::GetDerivatives => EVENT | CT | TERM | ERR,
            Func::GetNominalsOfContinuousStates => INST | EVENT | CT | TERM | ERR,
            // FMI 3.0: the getters and setters of the types without variables are allowed
            // where those of Float64 are (and refuse any non-empty request).
            Func::GetOther(_) => Func::GetFloat64.allowed(),
            Func::SetOther(_) => Func::SetFloat64.allowed(),
            Func::GetNumberOfVariableDependencies | Func::GetVariableDependencies => ANY_BUT_FATAL,
            // No structural parameters, no clocks, no event mode in Co-Simulation, no
            // Scheduled Execution, no adjoint derivatives: allowed nowhere (FMI 3.0 ties each
            // to a capability this FMU does not declare).
            Func::GetAdjointDerivative
            | Func::EnterConfigurationMode
            | Func::ExitConfigurationMode
            | Func::Clocks(_)
            | Func::EvaluateDiscreteStates
            | Func::EnterStepMode
            | Func::ActivateModelPartition => 0,
            Func::GetNumberOfContinuousStates | Func::GetNumberOfEventIndicators => ANY_BUT_FATAL,
        }
    }

    pub(super) fn allowed_names(self, standard: Standard) -> String {
        let names: Vec<&str> =
            Mode::ALL.iter().filter(|m| self.allowed() & m.bit() != 0).map(|m| m.name_in(standard)).collect();
        if names.is_empty() { "no state".to_string() } else { names.join(", ") }
    }
}
