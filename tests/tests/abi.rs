//! The C ABI of both models against the FMI 2.0 and FMI 3.0 headers.
//!
//! 1. At compile time: every function exported by `fmu_runtime::export_fmi2!` (module
//!    `auv_cmg_plant::fmi2_exports`) coerces to `fmi-sys`'s bindgen `fmi2…TYPE` alias, and
//!    every function of `fmu_runtime::export_fmi3!` (`fmi3_exports` of the plant and of the
//!    controller) to the `fmi3…TYPE` alias of `fmi3Functions.h`, so a wrong argument type,
//!    count or return type fails the build of this test.
//! 2. At run time: the library inside the packaged FMU defines exactly these 44 `fmi2*`
//!    and 75 `fmi3*` dynamic symbols and nothing else.

#![allow(non_snake_case)]

use std::collections::BTreeSet;

use auv_cmg_plant::fmi2_exports as e;
use fmi_sys::fmi2 as s;
use fmi_sys::fmi3 as s3;
use fmu_runtime::ffi as rt;

/// `const _: fmi2XxxTYPE = Some(fmi2_exports::fmi2Xxx);` for each pair, and the list of
/// names checked that way.
macro_rules! same_signature {
    ($($name:ident : $ty:ident),* $(,)?) => {
        $( const _: s::$ty = Some(e::$name); )*
        const CHECKED_BY_ALIAS: &[&str] = &[$(stringify!($name)),*];
    };
}

same_signature! {
    // Common functions.
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    // Co-Simulation.
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    // Model Exchange (exported so that loaders resolving every symbol accept the library).
    fmi2EnterEventMode: fmi2EnterEventModeTYPE,
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE,
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
    fmi2SetTime: fmi2SetTimeTYPE,
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
    fmi2GetDerivatives: fmi2GetDerivativesTYPE,
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE,
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE,
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE,
}

// ---- the two functions whose parameters point to a struct --------------------------------
//
// `fmu_runtime::ffi` declares its own `fmi2CallbackFunctions` and `fmi2EventInfo` (the
// runtime does not depend on fmi-sys), so `fmi2Instantiate` and `fmi2NewDiscreteStates`
// are nominally different types from the bindgen aliases. They are checked in two steps:
// (a) the signature is the bindgen one with only the struct type swapped, and (b) the
// runtime's struct has exactly bindgen's fields, with the same names, types, offsets,
// size and alignment.

/// `fmi2InstantiateTYPE` written out with bindgen's types.
type SysInstantiate = unsafe extern "C" fn(
    s::fmi2String,
    s::fmi2Type,
    s::fmi2String,
    s::fmi2String,
    *const s::fmi2CallbackFunctions,
    s::fmi2Boolean,
    s::fmi2Boolean,
) -> s::fmi2Component;
/// The same with the runtime's callbacks struct.
type RtInstantiate = unsafe extern "C" fn(
    s::fmi2String,
    s::fmi2Type,
    s::fmi2String,
    s::fmi2String,
    *const rt::fmi2CallbackFunctions,
    s::fmi2Boolean,
    s::fmi2Boolean,
) -> s::fmi2Component;
/// `SysInstantiate` is exactly bindgen's alias.
const _: fn(SysInstantiate) -> s::fmi2InstantiateTYPE = Some;
const _: RtInstantiate = e::fmi2Instantiate;

type SysNewDiscreteStates = unsafe extern "C" fn(s::fmi2Component, *mut s::fmi2EventInfo) -> s::fmi2Status;
type RtNewDiscreteStates = unsafe extern "C" fn(s::fmi2Component, *mut rt::fmi2EventInfo) -> s::fmi2Status;
const _: fn(SysNewDiscreteStates) -> s::fmi2NewDiscreteStatesTYPE = Some;
const _: RtNewDiscreteStates = e::fmi2NewDiscreteStates;

/// Same field names and types, and no extra field on either side (exhaustive struct
/// literal and exhaustive destructuring).
const _: fn(&rt::fmi2CallbackFunctions) -> s::fmi2CallbackFunctions = |r| {
    let rt::fmi2CallbackFunctions { logger, allocateMemory, freeMemory, stepFinished, componentEnvironment } = *r;
    s::fmi2CallbackFunctions { logger, allocateMemory, freeMemory, stepFinished, componentEnvironment }
};
const _: fn(&rt::fmi2EventInfo) -> s::fmi2EventInfo = |r| {
    let rt::fmi2EventInfo {
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime,
    } = *r;
    s::fmi2EventInfo {
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime,
    }
};

/// Same size, alignment and offset of every field.
macro_rules! same_layout {
    ($a:ty, $b:ty, $($field:ident),+) => {
        const _: () = {
            assert!(size_of::<$a>() == size_of::<$b>());
            assert!(align_of::<$a>() == align_of::<$b>());
            $( assert!(std::mem::offset_of!($a, $field) == std::mem::offset_of!($b, $field)); )+
        };
    };
}
same_layout!(
    rt::fmi2CallbackFunctions,
    s::fmi2CallbackFunctions,
    logger,
    allocateMemory,
    freeMemory,
    stepFinished,
    componentEnvironment
);
same_layout!(
    rt::fmi2EventInfo,
    s::fmi2EventInfo,
    newDiscreteStatesNeeded,
    terminateSimulation,
    nominalsOfContinuousStatesChanged,
    valuesOfContinuousStatesChanged,
    nextEventTimeDefined,
    nextEventTime
);

const CHECKED_STRUCTURALLY: &[&str] = &["fmi2Instantiate", "fmi2NewDiscreteStates"];

/// The FMI 3.0 functions of `auv_cmg_plant` against `fmi3Functions.h`.
#[allow(dead_code)]
mod fmi3_plant {
    use super::s3;
    use auv_cmg_plant::fmi3_exports as e3;
    const _: s3::fmi3GetVersionTYPE = Some(e3::fmi3GetVersion);
    const _: s3::fmi3SetDebugLoggingTYPE = Some(e3::fmi3SetDebugLogging);
    const _: s3::fmi3InstantiateModelExchangeTYPE = Some(e3::fmi3InstantiateModelExchange);
    const _: s3::fmi3InstantiateCoSimulationTYPE = Some(e3::fmi3InstantiateCoSimulation);
    const _: s3::fmi3InstantiateScheduledExecutionTYPE = Some(e3::fmi3InstantiateScheduledExecution);
    const _: s3::fmi3FreeInstanceTYPE = Some(e3::fmi3FreeInstance);
    const _: s3::fmi3EnterInitializationModeTYPE = Some(e3::fmi3EnterInitializationMode);
    const _: s3::fmi3ExitInitializationModeTYPE = Some(e3::fmi3ExitInitializationMode);
    const _: s3::fmi3EnterEventModeTYPE = Some(e3::fmi3EnterEventMode);
    const _: s3::fmi3TerminateTYPE = Some(e3::fmi3Terminate);
    const _: s3::fmi3ResetTYPE = Some(e3::fmi3Reset);
    const _: s3::fmi3EnterContinuousTimeModeTYPE = Some(e3::fmi3EnterContinuousTimeMode);
    const _: s3::fmi3GetFloat64TYPE = Some(e3::fmi3GetFloat64);
    const _: s3::fmi3SetFloat64TYPE = Some(e3::fmi3SetFloat64);
    const _: s3::fmi3GetInt32TYPE = Some(e3::fmi3GetInt32);
    const _: s3::fmi3SetInt32TYPE = Some(e3::fmi3SetInt32);
    const _: s3::fmi3GetBooleanTYPE = Some(e3::fmi3GetBoolean);
    const _: s3::fmi3SetBooleanTYPE = Some(e3::fmi3SetBoolean);
    const _: s3::fmi3GetFloat32TYPE = Some(e3::fmi3GetFloat32);
    const _: s3::fmi3SetFloat32TYPE = Some(e3::fmi3SetFloat32);
    const _: s3::fmi3GetInt8TYPE = Some(e3::fmi3GetInt8);
    const _: s3::fmi3SetInt8TYPE = Some(e3::fmi3SetInt8);
    const _: s3::fmi3GetUInt8TYPE = Some(e3::fmi3GetUInt8);
    const _: s3::fmi3SetUInt8TYPE = Some(e3::fmi3SetUInt8);
    const _: s3::fmi3GetInt16TYPE = Some(e3::fmi3GetInt16);
    const _: s3::fmi3SetInt16TYPE = Some(e3::fmi3SetInt16);
    const _: s3::fmi3GetUInt16TYPE = Some(e3::fmi3GetUInt16);
    const _: s3::fmi3SetUInt16TYPE = Some(e3::fmi3SetUInt16);
    const _: s3::fmi3GetUInt32TYPE = Some(e3::fmi3GetUInt32);
    const _: s3::fmi3SetUInt32TYPE = Some(e3::fmi3SetUInt32);
    const _: s3::fmi3GetInt64TYPE = Some(e3::fmi3GetInt64);
    const _: s3::fmi3SetInt64TYPE = Some(e3::fmi3SetInt64);
    const _: s3::fmi3GetUInt64TYPE = Some(e3::fmi3GetUInt64);
    const _: s3::fmi3SetUInt64TYPE = Some(e3::fmi3SetUInt64);
    const _: s3::fmi3GetStringTYPE = Some(e3::fmi3GetString);
    const _: s3::fmi3SetStringTYPE = Some(e3::fmi3SetString);
    const _: s3::fmi3GetBinaryTYPE = Some(e3::fmi3GetBinary);
    const _: s3::fmi3SetBinaryTYPE = Some(e3::fmi3SetBinary);
    const _: s3::fmi3GetClockTYPE = Some(e3::fmi3GetClock);
    const _: s3::fmi3SetClockTYPE = Some(e3::fmi3SetClock);
    const _: s3::fmi3GetNumberOfVariableDependenciesTYPE = Some(e3::fmi3GetNumberOfVariableDependencies);
    const _: s3::fmi3GetVariableDependenciesTYPE = Some(e3::fmi3GetVariableDependencies);
    const _: s3::fmi3GetFMUStateTYPE = Some(e3::fmi3GetFMUState);
    const _: s3::fmi3SetFMUStateTYPE = Some(e3::fmi3SetFMUState);
    const _: s3::fmi3FreeFMUStateTYPE = Some(e3::fmi3FreeFMUState);
    const _: s3::fmi3SerializedFMUStateSizeTYPE = Some(e3::fmi3SerializedFMUStateSize);
    const _: s3::fmi3SerializeFMUStateTYPE = Some(e3::fmi3SerializeFMUState);
    const _: s3::fmi3DeserializeFMUStateTYPE = Some(e3::fmi3DeserializeFMUState);
    const _: s3::fmi3GetDirectionalDerivativeTYPE = Some(e3::fmi3GetDirectionalDerivative);
    const _: s3::fmi3GetAdjointDerivativeTYPE = Some(e3::fmi3GetAdjointDerivative);
    const _: s3::fmi3EnterConfigurationModeTYPE = Some(e3::fmi3EnterConfigurationMode);
    const _: s3::fmi3ExitConfigurationModeTYPE = Some(e3::fmi3ExitConfigurationMode);
    const _: s3::fmi3GetIntervalDecimalTYPE = Some(e3::fmi3GetIntervalDecimal);
    const _: s3::fmi3GetIntervalFractionTYPE = Some(e3::fmi3GetIntervalFraction);
    const _: s3::fmi3GetShiftDecimalTYPE = Some(e3::fmi3GetShiftDecimal);
    const _: s3::fmi3GetShiftFractionTYPE = Some(e3::fmi3GetShiftFraction);
    const _: s3::fmi3SetIntervalDecimalTYPE = Some(e3::fmi3SetIntervalDecimal);
    const _: s3::fmi3SetIntervalFractionTYPE = Some(e3::fmi3SetIntervalFraction);
    const _: s3::fmi3SetShiftDecimalTYPE = Some(e3::fmi3SetShiftDecimal);
    const _: s3::fmi3SetShiftFractionTYPE = Some(e3::fmi3SetShiftFraction);
    const _: s3::fmi3EvaluateDiscreteStatesTYPE = Some(e3::fmi3EvaluateDiscreteStates);
    const _: s3::fmi3UpdateDiscreteStatesTYPE = Some(e3::fmi3UpdateDiscreteStates);
    const _: s3::fmi3CompletedIntegratorStepTYPE = Some(e3::fmi3CompletedIntegratorStep);
    const _: s3::fmi3SetTimeTYPE = Some(e3::fmi3SetTime);
    const _: s3::fmi3SetContinuousStatesTYPE = Some(e3::fmi3SetContinuousStates);
    const _: s3::fmi3GetContinuousStateDerivativesTYPE = Some(e3::fmi3GetContinuousStateDerivatives);
    const _: s3::fmi3GetEventIndicatorsTYPE = Some(e3::fmi3GetEventIndicators);
    const _: s3::fmi3GetContinuousStatesTYPE = Some(e3::fmi3GetContinuousStates);
    const _: s3::fmi3GetNominalsOfContinuousStatesTYPE = Some(e3::fmi3GetNominalsOfContinuousStates);
    const _: s3::fmi3GetNumberOfEventIndicatorsTYPE = Some(e3::fmi3GetNumberOfEventIndicators);
    const _: s3::fmi3GetNumberOfContinuousStatesTYPE = Some(e3::fmi3GetNumberOfContinuousStates);
    const _: s3::fmi3EnterStepModeTYPE = Some(e3::fmi3EnterStepMode);
    const _: s3::fmi3GetOutputDerivativesTYPE = Some(e3::fmi3GetOutputDerivatives);
    const _: s3::fmi3DoStepTYPE = Some(e3::fmi3DoStep);
    const _: s3::fmi3ActivateModelPartitionTYPE = Some(e3::fmi3ActivateModelPartition);
}

/// The FMI 3.0 functions of `ftceso_smc_controller` against `fmi3Functions.h`.
#[allow(dead_code)]
mod fmi3_controller {
    use super::s3;
    use ftceso_smc_controller::fmi3_exports as e3;
    const _: s3::fmi3GetVersionTYPE = Some(e3::fmi3GetVersion);
    const _: s3::fmi3SetDebugLoggingTYPE = Some(e3::fmi3SetDebugLogging);
    const _: s3::fmi3InstantiateModelExchangeTYPE = Some(e3::fmi3InstantiateModelExchange);
    const _: s3::fmi3InstantiateCoSimulationTYPE = Some(e3::fmi3InstantiateCoSimulation);
    const _: s3::fmi3InstantiateScheduledExecutionTYPE = Some(e3::fmi3InstantiateScheduledExecution);
    const _: s3::fmi3FreeInstanceTYPE = Some(e3::fmi3FreeInstance);
    const _: s3::fmi3EnterInitializationModeTYPE = Some(e3::fmi3EnterInitializationMode);
    const _: s3::fmi3ExitInitializationModeTYPE = Some(e3::fmi3ExitInitializationMode);
    const _: s3::fmi3EnterEventModeTYPE = Some(e3::fmi3EnterEventMode);
    const _: s3::fmi3TerminateTYPE = Some(e3::fmi3Terminate);
    const _: s3::fmi3ResetTYPE = Some(e3::fmi3Reset);
    const _: s3::fmi3EnterContinuousTimeModeTYPE = Some(e3::fmi3EnterContinuousTimeMode);
    const _: s3::fmi3GetFloat64TYPE = Some(e3::fmi3GetFloat64);
    const _: s3::fmi3SetFloat64TYPE = Some(e3::fmi3SetFloat64);
    const _: s3::fmi3GetInt32TYPE = Some(e3::fmi3GetInt32);
    const _: s3::fmi3SetInt32TYPE = Some(e3::fmi3SetInt32);
    const _: s3::fmi3GetBooleanTYPE = Some(e3::fmi3GetBoolean);
    const _: s3::fmi3SetBooleanTYPE = Some(e3::fmi3SetBoolean);
    const _: s3::fmi3GetFloat32TYPE = Some(e3::fmi3GetFloat32);
    const _: s3::fmi3SetFloat32TYPE = Some(e3::fmi3SetFloat32);
    const _: s3::fmi3GetInt8TYPE = Some(e3::fmi3GetInt8);
    const _: s3::fmi3SetInt8TYPE = Some(e3::fmi3SetInt8);
    const _: s3::fmi3GetUInt8TYPE = Some(e3::fmi3GetUInt8);
    const _: s3::fmi3SetUInt8TYPE = Some(e3::fmi3SetUInt8);
    const _: s3::fmi3GetInt16TYPE = Some(e3::fmi3GetInt16);
    const _: s3::fmi3SetInt16TYPE = Some(e3::fmi3SetInt16);
    const _: s3::fmi3GetUInt16TYPE = Some(e3::fmi3GetUInt16);
    const _: s3::fmi3SetUInt16TYPE = Some(e3::fmi3SetUInt16);
    const _: s3::fmi3GetUInt32TYPE = Some(e3::fmi3GetUInt32);
    const _: s3::fmi3SetUInt32TYPE = Some(e3::fmi3SetUInt32);
    const _: s3::fmi3GetInt64TYPE = Some(e3::fmi3GetInt64);
    const _: s3::fmi3SetInt64TYPE = Some(e3::fmi3SetInt64);
    const _: s3::fmi3GetUInt64TYPE = Some(e3::fmi3GetUInt64);
    const _: s3::fmi3SetUInt64TYPE = Some(e3::fmi3SetUInt64);
    const _: s3::fmi3GetStringTYPE = Some(e3::fmi3GetString);
    const _: s3::fmi3SetStringTYPE = Some(e3::fmi3SetString);
    const _: s3::fmi3GetBinaryTYPE = Some(e3::fmi3GetBinary);
    const _: s3::fmi3SetBinaryTYPE = Some(e3::fmi3SetBinary);
    const _: s3::fmi3GetClockTYPE = Some(e3::fmi3GetClock);
    const _: s3::fmi3SetClockTYPE = Some(e3::fmi3SetClock);
    const _: s3::fmi3GetNumberOfVariableDependenciesTYPE = Some(e3::fmi3GetNumberOfVariableDependencies);
    const _: s3::fmi3GetVariableDependenciesTYPE = Some(e3::fmi3GetVariableDependencies);
    const _: s3::fmi3GetFMUStateTYPE = Some(e3::fmi3GetFMUState);
    const _: s3::fmi3SetFMUStateTYPE = Some(e3::fmi3SetFMUState);
    const _: s3::fmi3FreeFMUStateTYPE = Some(e3::fmi3FreeFMUState);
    const _: s3::fmi3SerializedFMUStateSizeTYPE = Some(e3::fmi3SerializedFMUStateSize);
    const _: s3::fmi3SerializeFMUStateTYPE = Some(e3::fmi3SerializeFMUState);
    const _: s3::fmi3DeserializeFMUStateTYPE = Some(e3::fmi3DeserializeFMUState);
    const _: s3::fmi3GetDirectionalDerivativeTYPE = Some(e3::fmi3GetDirectionalDerivative);
    const _: s3::fmi3GetAdjointDerivativeTYPE = Some(e3::fmi3GetAdjointDerivative);
    const _: s3::fmi3EnterConfigurationModeTYPE = Some(e3::fmi3EnterConfigurationMode);
    const _: s3::fmi3ExitConfigurationModeTYPE = Some(e3::fmi3ExitConfigurationMode);
    const _: s3::fmi3GetIntervalDecimalTYPE = Some(e3::fmi3GetIntervalDecimal);
    const _: s3::fmi3GetIntervalFractionTYPE = Some(e3::fmi3GetIntervalFraction);
    const _: s3::fmi3GetShiftDecimalTYPE = Some(e3::fmi3GetShiftDecimal);
    const _: s3::fmi3GetShiftFractionTYPE = Some(e3::fmi3GetShiftFraction);
    const _: s3::fmi3SetIntervalDecimalTYPE = Some(e3::fmi3SetIntervalDecimal);
    const _: s3::fmi3SetIntervalFractionTYPE = Some(e3::fmi3SetIntervalFraction);
    const _: s3::fmi3SetShiftDecimalTYPE = Some(e3::fmi3SetShiftDecimal);
    const _: s3::fmi3SetShiftFractionTYPE = Some(e3::fmi3SetShiftFraction);
    const _: s3::fmi3EvaluateDiscreteStatesTYPE = Some(e3::fmi3EvaluateDiscreteStates);
    const _: s3::fmi3UpdateDiscreteStatesTYPE = Some(e3::fmi3UpdateDiscreteStates);
    const _: s3::fmi3CompletedIntegratorStepTYPE = Some(e3::fmi3CompletedIntegratorStep);
    const _: s3::fmi3SetTimeTYPE = Some(e3::fmi3SetTime);
    const _: s3::fmi3SetContinuousStatesTYPE = Some(e3::fmi3SetContinuousStates);
    const _: s3::fmi3GetContinuousStateDerivativesTYPE = Some(e3::fmi3GetContinuousStateDerivatives);
    const _: s3::fmi3GetEventIndicatorsTYPE = Some(e3::fmi3GetEventIndicators);
    const _: s3::fmi3GetContinuousStatesTYPE = Some(e3::fmi3GetContinuousStates);
    const _: s3::fmi3GetNominalsOfContinuousStatesTYPE = Some(e3::fmi3GetNominalsOfContinuousStates);
    const _: s3::fmi3GetNumberOfEventIndicatorsTYPE = Some(e3::fmi3GetNumberOfEventIndicators);
    const _: s3::fmi3GetNumberOfContinuousStatesTYPE = Some(e3::fmi3GetNumberOfContinuousStates);
    const _: s3::fmi3EnterStepModeTYPE = Some(e3::fmi3EnterStepMode);
    const _: s3::fmi3GetOutputDerivativesTYPE = Some(e3::fmi3GetOutputDerivatives);
    const _: s3::fmi3DoStepTYPE = Some(e3::fmi3DoStep);
    const _: s3::fmi3ActivateModelPartitionTYPE = Some(e3::fmi3ActivateModelPartition);
}

/// Every FMI 3.0 function, checked above for both models.
const CHECKED3: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3EnterContinuousTimeMode",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    "fmi3GetInt32",
    "fmi3SetInt32",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    "fmi3GetFloat32",
    "fmi3SetFloat32",
    "fmi3GetInt8",
    "fmi3SetInt8",
    "fmi3GetUInt8",
    "fmi3SetUInt8",
    "fmi3GetInt16",
    "fmi3SetInt16",
    "fmi3GetUInt16",
    "fmi3SetUInt16",
    "fmi3GetUInt32",
    "fmi3SetUInt32",
    "fmi3GetInt64",
    "fmi3SetInt64",
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "fmi3GetString",
    "fmi3SetString",
    "fmi3GetBinary",
    "fmi3SetBinary",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Every function checked above.
fn checked() -> BTreeSet<&'static str> {
    CHECKED_BY_ALIAS.iter().chain(CHECKED_STRUCTURALLY).copied().collect()
}

#[test]
fn all_44_functions_are_checked_against_the_headers() {
    let names = checked();
    assert_eq!(CHECKED_BY_ALIAS.len() + CHECKED_STRUCTURALLY.len(), names.len(), "a function is listed twice");
    assert_eq!(names.len(), 44, "FMI 2.0 has 44 functions (25 common, 9 Co-Simulation, 10 Model Exchange)");
    // The runtime's types are the headers' (spot checks of the scalar aliases).
    let _: s::fmi2Status = rt::fmi2Status::default();
    let _: s::fmi2ValueReference = rt::fmi2ValueReference::default();
    let _: s::fmi2Boolean = rt::fmi2Boolean::default();
    assert_eq!(rt::fmi2True, s::fmi2True as rt::fmi2Boolean);
    assert_eq!(rt::fmi2False, s::fmi2False as rt::fmi2Boolean);
}

#[test]
fn all_75_fmi3_functions_are_checked_against_the_headers() {
    let names: BTreeSet<&str> = CHECKED3.iter().copied().collect();
    assert_eq!(names.len(), CHECKED3.len(), "a function is listed twice");
    // fmi3Functions.h of FMI 3.0: 75 functions, every interface type.
    assert_eq!(names.len(), 75);
    assert!(names.iter().all(|n| n.starts_with("fmi3")));
}

#[test]
fn the_packaged_library_exports_exactly_the_44_fmi2_and_75_fmi3_symbols() {
    use object::{Object, ObjectSymbol};

    let fmu = fmu_host::raw::RawFmu::load(&fmu_host::paths::plant_fmu());
    let bytes = std::fs::read(&fmu.library_path).expect("read the library");
    let file = object::File::parse(&*bytes).expect("parse the library");
    assert_eq!(file.format(), object::BinaryFormat::Elf);
    assert!(file.is_64());
    let mut defined = BTreeSet::new();
    for sym in file.dynamic_symbols() {
        // What `nm -D --defined-only` lists: every dynamic symbol that is not undefined
        // (the null symbol at index 0 is undefined).
        if !sym.is_undefined() {
            defined.insert(sym.name().expect("symbol name").to_string());
        }
    }
    let expected: BTreeSet<String> = checked().into_iter().chain(CHECKED3.iter().copied()).map(String::from).collect();
    let extra: Vec<_> = defined.difference(&expected).collect();
    let missing: Vec<_> = expected.difference(&defined).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{}: defined dynamic symbols other than the 44 fmi2* and 75 fmi3* functions: {extra:?}; missing: {missing:?}",
        fmu.library_path.display()
    );
    // Every one of them resolves through the loader too: `RawFmu::load` above resolved
    // all 44 into its function table (`fmu_host::table::resolve` fails on a missing one).
    assert_eq!(fmu.model_identifier, "AuvCmgPlant");
}
