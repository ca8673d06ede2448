//! The plant's C ABI against the FMI 2.0 headers.
//!
//! 1. At compile time: every function exported by `fmu_runtime::export_fmi2!` (module
//!    `auv_cmg_plant::fmi2_exports`) coerces to `fmi-sys`'s bindgen `fmi2…TYPE` alias, so a
//!    wrong argument type, count or return type fails the build of this test.
//! 2. At run time: the library inside the packaged FMU defines exactly these 44 `fmi2*`
//!    dynamic symbols and nothing else.

#![allow(non_snake_case)]

use std::collections::BTreeSet;

use auv_cmg_plant::fmi2_exports as e;
use fmi_sys::fmi2 as s;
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
fn the_packaged_library_exports_exactly_the_44_fmi2_symbols() {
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
    let expected: BTreeSet<String> = checked().into_iter().map(String::from).collect();
    let extra: Vec<_> = defined.difference(&expected).collect();
    let missing: Vec<_> = expected.difference(&defined).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{}: defined dynamic symbols other than the 44 fmi2* functions: {extra:?}; missing: {missing:?}",
        fmu.library_path.display()
    );
    // Every one of them resolves through the loader too: `RawFmu::load` above resolved
    // all 44 into its function table (`fmu_host::table::resolve` fails on a missing one).
    assert_eq!(fmu.model_identifier, "AuvCmgPlant");
}
