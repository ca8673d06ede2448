//! The function tables every C-ABI master of this crate calls through: the runtime's
//! [`Functions`] (all 44 `fmi2*` functions, under the standard's `fmi2…TYPE` types) and
//! [`Functions3`] (all 75 `fmi3*` functions), resolved from a loaded shared library by
//! [`resolve`] and [`resolve3`], or taken from a model crate's `fmi2_exports::FUNCTIONS`
//! and `fmi3_exports::FUNCTIONS` when the model is linked into the same process.

#![allow(unsafe_code)]

use fmu_runtime::ffi::fmi2CallbackFunctions;
pub use fmu_runtime::ffi::{Functions, Functions3};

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

/// Resolves every function of [`Functions3`] in `library`.
pub fn resolve3(library: &libloading::Library) -> Result<Functions3, String> {
    // SAFETY: each symbol is resolved with the type of its field, the FMI 3.0 signature of
    // that name (the exports of `fmu_runtime::export_fmi3!`); the pointers are only called
    // while `library` is loaded (its owner keeps it as long as the table).
    unsafe {
        macro_rules! sym {
            ($name:literal) => {
                *library.get(concat!($name, "\0").as_bytes()).map_err(|e| format!("{}: {e}", $name))?
            };
        }
        Ok(Functions3 {
            get_version: sym!("fmi3GetVersion"),
            set_debug_logging: sym!("fmi3SetDebugLogging"),
            instantiate_model_exchange: sym!("fmi3InstantiateModelExchange"),
            instantiate_co_simulation: sym!("fmi3InstantiateCoSimulation"),
            instantiate_scheduled_execution: sym!("fmi3InstantiateScheduledExecution"),
            free_instance: sym!("fmi3FreeInstance"),
            enter_initialization_mode: sym!("fmi3EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi3ExitInitializationMode"),
            enter_event_mode: sym!("fmi3EnterEventMode"),
            terminate: sym!("fmi3Terminate"),
            reset: sym!("fmi3Reset"),
            get_float32: sym!("fmi3GetFloat32"),
            get_float64: sym!("fmi3GetFloat64"),
            get_int8: sym!("fmi3GetInt8"),
            get_uint8: sym!("fmi3GetUInt8"),
            get_int16: sym!("fmi3GetInt16"),
            get_uint16: sym!("fmi3GetUInt16"),
            get_int32: sym!("fmi3GetInt32"),
            get_uint32: sym!("fmi3GetUInt32"),
            get_int64: sym!("fmi3GetInt64"),
            get_uint64: sym!("fmi3GetUInt64"),
            get_boolean: sym!("fmi3GetBoolean"),
            get_string: sym!("fmi3GetString"),
            get_binary: sym!("fmi3GetBinary"),
            get_clock: sym!("fmi3GetClock"),
            set_float32: sym!("fmi3SetFloat32"),
            set_float64: sym!("fmi3SetFloat64"),
            set_int8: sym!("fmi3SetInt8"),
            set_uint8: sym!("fmi3SetUInt8"),
            set_int16: sym!("fmi3SetInt16"),
            set_uint16: sym!("fmi3SetUInt16"),
            set_int32: sym!("fmi3SetInt32"),
            set_uint32: sym!("fmi3SetUInt32"),
            set_int64: sym!("fmi3SetInt64"),
            set_uint64: sym!("fmi3SetUInt64"),
            set_boolean: sym!("fmi3SetBoolean"),
            set_string: sym!("fmi3SetString"),
            set_binary: sym!("fmi3SetBinary"),
            set_clock: sym!("fmi3SetClock"),
            get_number_of_variable_dependencies: sym!("fmi3GetNumberOfVariableDependencies"),
            get_variable_dependencies: sym!("fmi3GetVariableDependencies"),
            get_fmu_state: sym!("fmi3GetFMUState"),
            set_fmu_state: sym!("fmi3SetFMUState"),
            free_fmu_state: sym!("fmi3FreeFMUState"),
            serialized_fmu_state_size: sym!("fmi3SerializedFMUStateSize"),
            serialize_fmu_state: sym!("fmi3SerializeFMUState"),
            deserialize_fmu_state: sym!("fmi3DeserializeFMUState"),
            get_directional_derivative: sym!("fmi3GetDirectionalDerivative"),
            get_adjoint_derivative: sym!("fmi3GetAdjointDerivative"),
            enter_configuration_mode: sym!("fmi3EnterConfigurationMode"),
            exit_configuration_mode: sym!("fmi3ExitConfigurationMode"),
            get_interval_decimal: sym!("fmi3GetIntervalDecimal"),
            get_interval_fraction: sym!("fmi3GetIntervalFraction"),
            get_shift_decimal: sym!("fmi3GetShiftDecimal"),
            get_shift_fraction: sym!("fmi3GetShiftFraction"),
            set_interval_decimal: sym!("fmi3SetIntervalDecimal"),
            set_interval_fraction: sym!("fmi3SetIntervalFraction"),
            set_shift_decimal: sym!("fmi3SetShiftDecimal"),
            set_shift_fraction: sym!("fmi3SetShiftFraction"),
            evaluate_discrete_states: sym!("fmi3EvaluateDiscreteStates"),
            update_discrete_states: sym!("fmi3UpdateDiscreteStates"),
            enter_continuous_time_mode: sym!("fmi3EnterContinuousTimeMode"),
            completed_integrator_step: sym!("fmi3CompletedIntegratorStep"),
            set_time: sym!("fmi3SetTime"),
            set_continuous_states: sym!("fmi3SetContinuousStates"),
            get_continuous_state_derivatives: sym!("fmi3GetContinuousStateDerivatives"),
            get_event_indicators: sym!("fmi3GetEventIndicators"),
            get_continuous_states: sym!("fmi3GetContinuousStates"),
            get_nominals_of_continuous_states: sym!("fmi3GetNominalsOfContinuousStates"),
            get_number_of_event_indicators: sym!("fmi3GetNumberOfEventIndicators"),
            get_number_of_continuous_states: sym!("fmi3GetNumberOfContinuousStates"),
            enter_step_mode: sym!("fmi3EnterStepMode"),
            get_output_derivatives: sym!("fmi3GetOutputDerivatives"),
            do_step: sym!("fmi3DoStep"),
            activate_model_partition: sym!("fmi3ActivateModelPartition"),
        })
    }
}
