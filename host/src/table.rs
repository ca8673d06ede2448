//! The `fmi2*` function table every C-ABI master of this crate calls through: the
//! runtime's [`Functions`] (all 44 functions, under the standard's `fmi2…TYPE` types),
//! resolved from a loaded shared library by [`resolve`], or taken from a model crate's
//! `fmi2_exports::FUNCTIONS` when the model is linked into the same process.

#![allow(unsafe_code)]

pub use fmu_runtime::ffi::Functions;
use fmu_runtime::ffi::fmi2CallbackFunctions;

/// Resolves every function of the table in `library`.
pub fn resolve(library: &libloading::Library) -> Result<Functions, String> {
    // SAFETY: each symbol is resolved with the type of its field, the FMI 2.0 signature of
    // that name; the pointers are only called while `library` is loaded (its owner keeps
    // it as long as the table).
    unsafe {
        macro_rules! sym {
            ($name:literal) => {
                *library.get(concat!($name, "\0").as_bytes()).map_err(|e| format!("{}: {e}", $name))?
            };
        }
        Ok(Functions {
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            get_version: sym!("fmi2GetVersion"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            get_integer: sym!("fmi2GetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_real: sym!("fmi2SetReal"),
            set_integer: sym!("fmi2SetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            set_string: sym!("fmi2SetString"),
            get_fmu_state: sym!("fmi2GetFMUstate"),
            set_fmu_state: sym!("fmi2SetFMUstate"),
            free_fmu_state: sym!("fmi2FreeFMUstate"),
            serialized_fmu_state_size: sym!("fmi2SerializedFMUstateSize"),
            serialize_fmu_state: sym!("fmi2SerializeFMUstate"),
            deserialize_fmu_state: sym!("fmi2DeSerializeFMUstate"),
            get_directional_derivative: sym!("fmi2GetDirectionalDerivative"),
            enter_event_mode: sym!("fmi2EnterEventMode"),
            new_discrete_states: sym!("fmi2NewDiscreteStates"),
            enter_continuous_time_mode: sym!("fmi2EnterContinuousTimeMode"),
            completed_integrator_step: sym!("fmi2CompletedIntegratorStep"),
            set_time: sym!("fmi2SetTime"),
            set_continuous_states: sym!("fmi2SetContinuousStates"),
            get_derivatives: sym!("fmi2GetDerivatives"),
            get_event_indicators: sym!("fmi2GetEventIndicators"),
            get_continuous_states: sym!("fmi2GetContinuousStates"),
            get_nominals_of_continuous_states: sym!("fmi2GetNominalsOfContinuousStates"),
            set_real_input_derivatives: sym!("fmi2SetRealInputDerivatives"),
            get_real_output_derivatives: sym!("fmi2GetRealOutputDerivatives"),
            do_step: sym!("fmi2DoStep"),
            cancel_step: sym!("fmi2CancelStep"),
            get_status: sym!("fmi2GetStatus"),
            get_real_status: sym!("fmi2GetRealStatus"),
            get_integer_status: sym!("fmi2GetIntegerStatus"),
            get_boolean_status: sym!("fmi2GetBooleanStatus"),
            get_string_status: sym!("fmi2GetStringStatus"),
        })
    }
}

/// Callbacks without logger, allocator or step-finished function: the `NullLogger` path of
/// the runtime (`fmi2Instantiate` with these logs nothing).
pub fn no_callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}
