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

/// `const _: fmi3XxxTYPE = Some(<model>::fmi3_exports::fmi3Xxx);` for each pair and both
/// models, and the list of the names: every function of FMI 3.0's `fmi3Functions.h`.
macro_rules! same_signature3 {
    ($($name:ident : $ty:ident),* $(,)?) => {
        #[allow(dead_code)]
        mod fmi3_plant {
            use super::s3;
            use auv_cmg_plant::fmi3_exports as e3;
            $( const _: s3::$ty = Some(e3::$name); )*
        }
        #[allow(dead_code)]
        mod fmi3_controller {
            use super::s3;
            use ftceso_smc_controller::fmi3_exports as e3;
            $( const _: s3::$ty = Some(e3::$name); )*
        }
        const CHECKED3: &[&str] = &[$(stringify!($name)),*];
    };
}

same_signature3! {
    fmi3GetVersion: fmi3GetVersionTYPE,
    fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE,
    fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE,
    fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE,
    fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE,
    fmi3FreeInstance: fmi3FreeInstanceTYPE,
    fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE,
    fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE,
    fmi3EnterEventMode: fmi3EnterEventModeTYPE,
    fmi3Terminate: fmi3TerminateTYPE,
    fmi3Reset: fmi3ResetTYPE,
    fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE,
    fmi3GetFloat64: fmi3GetFloat64TYPE,
    fmi3SetFloat64: fmi3SetFloat64TYPE,
    fmi3GetInt32: fmi3GetInt32TYPE,
    fmi3SetInt32: fmi3SetInt32TYPE,
    fmi3GetBoolean: fmi3GetBooleanTYPE,
    fmi3SetBoolean: fmi3SetBooleanTYPE,
    fmi3GetFloat32: fmi3GetFloat32TYPE,
    fmi3SetFloat32: fmi3SetFloat32TYPE,
    fmi3GetInt8: fmi3GetInt8TYPE,
    fmi3SetInt8: fmi3SetInt8TYPE,
    fmi3GetUInt8: fmi3GetUInt8TYPE,
    fmi3SetUInt8: fmi3SetUInt8TYPE,
    fmi3GetInt16: fmi3GetInt16TYPE,
    fmi3SetInt16: fmi3SetInt16TYPE,
    fmi3GetUInt16: fmi3GetUInt16TYPE,
    fmi3SetUInt16: fmi3SetUInt16TYPE,
    fmi3GetUInt32: fmi3GetUInt32TYPE,
    fmi3SetUInt32: fmi3SetUInt32TYPE,
    fmi3GetInt64: fmi3GetInt64TYPE,
    fmi3SetInt64: fmi3SetInt64TYPE,
    fmi3GetUInt64: fmi3GetUInt64TYPE,
    fmi3SetUInt64: fmi3SetUInt64TYPE,
    fmi3GetString: fmi3GetStringTYPE,
    fmi3SetString: fmi3SetStringTYPE,
    fmi3GetBinary: fmi3GetBinaryTYPE,
    fmi3SetBinary: fmi3SetBinaryTYPE,
    fmi3GetClock: fmi3GetClockTYPE,
    fmi3SetClock: fmi3SetClockTYPE,
    fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE,
    fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE,
    fmi3GetFMUState: fmi3GetFMUStateTYPE,
    fmi3SetFMUState: fmi3SetFMUStateTYPE,
    fmi3FreeFMUState: fmi3FreeFMUStateTYPE,
    fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE,
    fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE,
    fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE,
    fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE,
    fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE,
    fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE,
    fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE,
    fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE,
    fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE,
    fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE,
    fmi3GetShiftFraction: fmi3GetShiftFractionTYPE,
    fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE,
    fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE,
    fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE,
    fmi3SetShiftFraction: fmi3SetShiftFractionTYPE,
    fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE,
    fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE,
    fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE,
    fmi3SetTime: fmi3SetTimeTYPE,
    fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE,
    fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE,
    fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE,
    fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE,
    fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE,
    fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE,
    fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE,
    fmi3EnterStepMode: fmi3EnterStepModeTYPE,
    fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE,
    fmi3DoStep: fmi3DoStepTYPE,
    fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE,
}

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
