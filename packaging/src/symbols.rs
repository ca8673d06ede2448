//! The exported symbols of a shared library: only the FMI 2.0 functions may be exported.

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

/// Exported names that are not `fmi2*` but tolerated because the linker adds them.
///
/// Empty: with rustc 1.95 and GNU ld on linux64 a cdylib's dynamic symbol table defines
/// only the `#[no_mangle]` functions (no `_init`, `_fini`, `_edata`, `_end`,
/// `__bss_start`, `rust_eh_personality`). Add a name here only when it truly appears and
/// cannot be avoided, with the toolchain that adds it.
pub const TOLERATED_NON_FMI2_EXPORTS: &[&str] = &[];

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

/// Checks a list of exported names: every one is `fmi2*` (or tolerated) and every
/// [`REQUIRED_FMI2_CS_FUNCTIONS`] is there.
pub fn check_exports(names: &[String]) -> Result<(), String> {
    let foreign: Vec<&str> = names
        .iter()
        .map(String::as_str)
        .filter(|n| !n.starts_with("fmi2") && !TOLERATED_NON_FMI2_EXPORTS.contains(n))
        .collect();
    let missing: Vec<&str> =
        REQUIRED_FMI2_CS_FUNCTIONS.iter().copied().filter(|f| !names.iter().any(|n| n == f)).collect();
    let mut problems = Vec::new();
    if !foreign.is_empty() {
        problems.push(format!("exports symbols other than fmi2*: {}", foreign.join(", ")));
    }
    if !missing.is_empty() {
        problems.push(format!("lacks FMI 2.0 functions: {}", missing.join(", ")));
    }
    if problems.is_empty() { Ok(()) } else { Err(problems.join("; ")) }
}

/// [`exported_symbols`] then [`check_exports`].
pub fn check_library(library: &[u8]) -> Result<(), String> {
    check_exports(&exported_symbols(library)?)
}
