//! The exported symbols of a shared library: the FMI 2.0 and the FMI 3.0 functions, and
//! nothing else.

use object::{Object, ObjectSymbol};

/// The FMI 2.0 functions a Co-Simulation FMU must export: the common functions (§2.1)
/// and the Co-Simulation functions (§4.2). Model Exchange functions may be exported too.
pub const REQUIRED_FMI2_CS_FUNCTIONS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every function of FMI 3.0's `fmi3Functions.h` (FMI 3.0, `fmi3Version "3.0"`), in the
/// header's order: the common functions, Model Exchange, Co-Simulation and Scheduled
/// Execution. The one library of each FMU serves both editions, so it exports all of them
/// (a function an interface of the FMU does not have returns `fmi3Error`). Not the names
/// of the pre-release headers: `fmi3DeserializeFMUState`, not 3.0-alpha's
/// `fmi3DeSerializeFMUState`.
pub const REQUIRED_FMI3_FUNCTIONS: &[&str] = &[
    // Inquire version numbers and set debug logging
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    // Creation and destruction of FMU instances
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    // Enter and exit initialization mode, enter event mode, terminate and reset
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    // Getting and setting variable values
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    // Getting variable dependency information
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    // Getting and setting the internal FMU state
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    // Getting partial derivatives
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    // Entering and exiting the Configuration or Reconfiguration Mode
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    // Clock related functions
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
    // Model Exchange
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    // Co-Simulation
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    // Scheduled Execution
    "fmi3ActivateModelPartition",
];

/// Exported names that are neither `fmi2*` nor FMI 3.0 functions but tolerated because the
/// linker adds them.
///
/// Empty: with rustc 1.95 and GNU ld on linux64 a cdylib's dynamic symbol table defines
/// only the `#[no_mangle]` functions (no `_init`, `_fini`, `_edata`, `_end`,
/// `__bss_start`, `rust_eh_personality`). Add a name here only when it truly appears and
/// cannot be avoided, with the toolchain that adds it.
pub const TOLERATED_NON_FMI2_EXPORTS: &[&str] = &[];

/// Whether `name` may be exported: an `fmi2*` name (the FMI 2.0 Co-Simulation functions,
/// and the Model Exchange ones), one of [`REQUIRED_FMI3_FUNCTIONS`] (no other `fmi3*`
/// name: the list is the whole of `fmi3Functions.h`), or [`TOLERATED_NON_FMI2_EXPORTS`].
pub fn allowed_export(name: &str) -> bool {
    if name.starts_with("fmi3") {
        return REQUIRED_FMI3_FUNCTIONS.contains(&name);
    }
    name.starts_with("fmi2") || TOLERATED_NON_FMI2_EXPORTS.contains(&name)
}

/// The names of the symbols a shared library (ELF, Mach-O or PE) exports: for ELF the
/// defined, non-local entries of the dynamic symbol table; for Mach-O and PE the export
/// table (Mach-O's leading `_` removed).
pub fn exported_symbols(library: &[u8]) -> Result<Vec<String>, String> {
    let file = object::File::parse(library).map_err(|e| format!("not a shared library: {e}"))?;
    let mut names: Vec<String> = match file.format() {
        object::BinaryFormat::Elf => file
            .dynamic_symbols()
            .filter(|s| !s.is_undefined() && !s.is_local())
            .filter_map(|s| s.name().ok().map(str::to_owned))
            .filter(|n| !n.is_empty())
            .collect(),
        format => {
            let mut names = Vec::new();
            for export in file.exports().map_err(|e| format!("export table: {e}"))? {
                let export = export.map_err(|e| format!("export table: {e}"))?;
                let name = match export.name() {
                    object::read::NameOrOrdinal::Name(n) => String::from_utf8_lossy(n).into_owned(),
                    object::read::NameOrOrdinal::Ordinal(o) => format!("#{o}"),
                };
                names.push(match (format, name.strip_prefix('_')) {
                    (object::BinaryFormat::MachO, Some(stripped)) => stripped.to_owned(),
                    _ => name,
                });
            }
            names
        }
    };
    names.sort();
    names.dedup();
    Ok(names)
}

/// Checks a list of exported names: every one is allowed ([`allowed_export`]), every
/// [`REQUIRED_FMI2_CS_FUNCTIONS`] and every [`REQUIRED_FMI3_FUNCTIONS`] is there.
pub fn check_exports(names: &[String]) -> Result<(), String> {
    let foreign: Vec<&str> = names.iter().map(String::as_str).filter(|n| !allowed_export(n)).collect();
    let lacking = |required: &[&'static str]| -> Vec<&'static str> {
        required.iter().copied().filter(|f| !names.iter().any(|n| n == f)).collect()
    };
    let (missing2, missing3) = (lacking(REQUIRED_FMI2_CS_FUNCTIONS), lacking(REQUIRED_FMI3_FUNCTIONS));
    let mut problems = Vec::new();
    if !foreign.is_empty() {
        problems.push(format!("exports symbols other than fmi2* and the FMI 3.0 functions: {}", foreign.join(", ")));
    }
    if !missing2.is_empty() {
        problems.push(format!("lacks FMI 2.0 functions: {}", missing2.join(", ")));
    }
    if !missing3.is_empty() {
        problems.push(format!(
            "lacks {} of the {} FMI 3.0 functions: {}",
            missing3.len(),
            REQUIRED_FMI3_FUNCTIONS.len(),
            missing3.join(", ")
        ));
    }
    if problems.is_empty() { Ok(()) } else { Err(problems.join("; ")) }
}

/// [`exported_symbols`] then [`check_exports`].
pub fn check_library(library: &[u8]) -> Result<(), String> {
    check_exports(&exported_symbols(library)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(lists: &[&[&str]]) -> Vec<String> {
        lists.iter().flat_map(|l| l.iter()).map(|s| s.to_string()).collect()
    }

    /// The 75 functions of FMI 3.0's `fmi3Functions.h`, each once, none of FMI 2.0.
    #[test]
    fn the_fmi3_list_is_the_header() {
        assert_eq!(REQUIRED_FMI3_FUNCTIONS.len(), 75);
        let mut sorted = REQUIRED_FMI3_FUNCTIONS.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), REQUIRED_FMI3_FUNCTIONS.len(), "a name twice");
        assert!(REQUIRED_FMI3_FUNCTIONS.iter().all(|f| f.starts_with("fmi3")));
        for f in ["fmi3DoStep", "fmi3InstantiateCoSimulation", "fmi3SetClock", "fmi3ActivateModelPartition"] {
            assert!(REQUIRED_FMI3_FUNCTIONS.contains(&f), "{f}");
        }
    }

    #[test]
    fn a_library_with_both_editions_passes() {
        let all = names(&[REQUIRED_FMI2_CS_FUNCTIONS, REQUIRED_FMI3_FUNCTIONS]);
        assert_eq!(check_exports(&all), Ok(()));
        let mut with_me = all.clone();
        with_me.extend(["fmi2SetTime".to_string(), "fmi2GetDerivatives".to_string()]);
        assert_eq!(check_exports(&with_me), Ok(()), "FMI 2.0 Model Exchange functions are fine");
    }

    /// Today's libraries (FMI 2.0 only) fail, naming every FMI 3.0 function.
    #[test]
    fn an_fmi2_only_library_fails() {
        let err = check_exports(&names(&[REQUIRED_FMI2_CS_FUNCTIONS])).unwrap_err();
        assert!(err.starts_with("lacks 75 of the 75 FMI 3.0 functions: fmi3GetVersion, "), "{err}");
        assert!(REQUIRED_FMI3_FUNCTIONS.iter().all(|f| err.contains(f)), "{err}");
        assert!(!err.contains("FMI 2.0"), "{err}");
    }

    #[test]
    fn one_missing_fmi3_function_fails() {
        for gone in ["fmi3DoStep", "fmi3GetClock", "fmi3ActivateModelPartition"] {
            let mut v = names(&[REQUIRED_FMI2_CS_FUNCTIONS, REQUIRED_FMI3_FUNCTIONS]);
            v.retain(|n| n != gone);
            assert_eq!(check_exports(&v), Err(format!("lacks 1 of the 75 FMI 3.0 functions: {gone}")));
        }
    }

    /// An `fmi3*` name the header does not declare (the 3.0-alpha spelling, a typo, a
    /// helper) is a foreign export; an FMI 2.0 function missing is still named.
    #[test]
    fn foreign_and_pre_release_names_fail() {
        let mut v = names(&[REQUIRED_FMI2_CS_FUNCTIONS, REQUIRED_FMI3_FUNCTIONS]);
        v.retain(|n| n != "fmi3DeserializeFMUState" && n != "fmi2DoStep");
        v.extend(["fmi3DeSerializeFMUState", "fmi3Helper", "rust_eh_personality"].map(String::from));
        let err = check_exports(&v).unwrap_err();
        assert_eq!(
            err,
            "exports symbols other than fmi2* and the FMI 3.0 functions: fmi3DeSerializeFMUState, fmi3Helper, \
             rust_eh_personality; lacks FMI 2.0 functions: fmi2DoStep; lacks 1 of the 75 FMI 3.0 functions: \
             fmi3DeserializeFMUState"
        );
        assert!(!allowed_export("fmi3"), "the bare prefix");
        assert!(allowed_export("fmi3GetFloat64") && allowed_export("fmi2GetReal"));
    }
}
