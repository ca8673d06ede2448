//! Packaging of this workspace's FMUs.
//!
//! `cargo run --release -p packaging` builds the models' shared libraries in release mode,
//! checks that they export only the FMI 2.0 functions, and writes one deterministic
//! archive per [`FmuSpec`] to `target/fmu/<ModelIdentifier>.fmu` holding
//! `modelDescription.xml`, `binaries/<platform>/<ModelIdentifier>.<ext>` and
//! `documentation/index.html` (plus, when `reference/` holds them, the FMI-LS-REF reference
//! result in `extra/org.fmi-standard.fmi-ls-ref/` and its plot, see [`reference`]). It then writes the system files of the paper's two cases
//! ([`cases::CASES`]) beside them: `cases/<Case>.json`, `parameters/*.ssv|json`,
//! `<Case>.ssp`, `<Case>/OspSystemStructure.xml` and the OSP-IS
//! `<modelName>_OspModelDescription.xml` (see [`systems`], [`osp`], `docs/SYSTEMS.md` and
//! `docs/CROSS-TOOL.md`). Last, it writes the fmi-cross-check layout of the FMUs with
//! their reference files to `target/cross-check/fmus/...` (see [`crosscheck`]).
//!
//! Beside each FMI 2.0 archive it writes the FMI 3.0 edition of the same FMU,
//! `target/fmu/fmi3/<ModelIdentifier>.fmu` (same file name, in the folder `fmi3/`): the FMI
//! 3.0 model description generated from the same table (`fmu_runtime::xml3`), the same
//! library bytes under the FMI 3.0 platform folders ([`platforms::Platform::fmi3_folders`]),
//! its documentation page, `terminalsAndIcons/terminalsAndIcons.xml` and the same reference
//! files.
//!
//! `cargo run --release -p packaging -- --update-model-descriptions` also rewrites the
//! checked-in copies `modelDescription/<ModelIdentifier>.xml` and
//! `modelDescription/fmi3/<ModelIdentifier>.xml`, which a test compares with the generated
//! descriptions byte for byte.

// The leaves: no module of this crate below them.
pub mod atomic;
pub mod xmlw;
pub mod zipfile;
// The build: the workspace, the FMU specs, the platform builds and their checks.
pub mod cargo;
pub mod inspect;
pub mod platforms;
pub mod spec;
pub mod sums;
pub mod symbols;
pub mod tools;
// The two wings.
pub mod fmu;
pub mod systems;

pub use atomic::write_atomically;
pub use fmu::{archive, crosscheck, docs, reference};
pub use systems::{cases, osp, params};

pub use cargo::Workspace;
pub use cases::{CASES, CaseSpec};
pub use spec::{Fmi3Spec, FmuSpec, fmu_specs};
pub use systems::{write_systems, write_systems_in};

use std::fs;
use std::path::PathBuf;

/// The command to refresh the checked-in model descriptions.
pub const UPDATE_COMMAND: &str = "cargo run --release -p packaging -- --update-model-descriptions";

/// The folder of the FMI 3.0 editions: `target/fmu/fmi3/` and `modelDescription/fmi3/`.
pub const FMI3_DIR: &str = "fmi3";

/// `<target>/fmu/fmi3/<ModelIdentifier>.fmu`: the FMI 3.0 archive of a model.
pub fn fmu3_path(ws: &Workspace, model_identifier: &str) -> PathBuf {
    ws.fmu_dir().join(FMI3_DIR).join(format!("{model_identifier}.fmu"))
}

/// The folder a packaging run writes its archives and system files to: the release
/// folder `<target>/fmu` ([`Workspace::fmu_dir`]), or with `host_only` the folder of the
/// host-only archives `<target>/fmu-host` ([`Workspace::fmu_host_dir`]).
pub fn out_dir(ws: &Workspace, host_only: bool) -> PathBuf {
    if host_only { ws.fmu_host_dir() } else { ws.fmu_dir() }
}

/// The name of the note that a host-only packaging run writes beside its archives.
pub const HOST_ONLY_NOTE: &str = "NOT-THE-RELEASE-ARCHIVES.txt";

/// The text of [`HOST_ONLY_NOTE`]: which platform the archives carry and which command
/// writes the release archives.
pub fn host_only_note(platform: &str) -> String {
    format!(
        "The .fmu archives in this folder carry the libraries of one platform only ({platform}, the\n\
         machine they were built on), built by `cargo run --release -p packaging -- --host-only`\n\
         (what `bash scripts/run-case.sh` runs). They are not the release archives: those carry\n\
         every platform and are written to target/fmu/ by `cargo run --release -p packaging`.\n"
    )
}

/// `<root>/modelDescription/fmi3/<ModelIdentifier>.xml`: the checked-in copy of a model's
/// FMI 3.0 model description.
pub fn checked_in_model_description3(ws: &Workspace, model_identifier: &str) -> PathBuf {
    ws.model_description_dir().join(FMI3_DIR).join(format!("{model_identifier}.xml"))
}

/// Whether the checked-in copy of a model description matches the generated one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CheckedIn {
    Matches,
    Missing(PathBuf),
    Differs(PathBuf),
}

fn compare_file(path: PathBuf, generated: &str) -> CheckedIn {
    match fs::read(&path) {
        Ok(bytes) if bytes == generated.as_bytes() => CheckedIn::Matches,
        Ok(_) => CheckedIn::Differs(path),
        Err(_) => CheckedIn::Missing(path),
    }
}

/// Compares the checked-in copy of `spec`'s (FMI 2.0) model description with the generated
/// one.
pub fn compare_checked_in(ws: &Workspace, spec: &FmuSpec) -> CheckedIn {
    compare_file(ws.checked_in_model_description(spec.model_identifier), &(spec.model_description)())
}

/// Compares the checked-in copy of `spec`'s FMI 3.0 model description with the generated
/// one; `None` for a spec without an FMI 3.0 edition.
pub fn compare_checked_in3(ws: &Workspace, spec: &FmuSpec) -> Option<CheckedIn> {
    let fmi3 = spec.fmi3?;
    Some(compare_file(checked_in_model_description3(ws, spec.model_identifier), &(fmi3.model_description)()))
}

/// Every comparison of `spec`'s checked-in model descriptions: FMI 2.0, then FMI 3.0.
pub fn compare_all_checked_in(ws: &Workspace, spec: &FmuSpec) -> Vec<CheckedIn> {
    std::iter::once(compare_checked_in(ws, spec)).chain(compare_checked_in3(ws, spec)).collect()
}

/// Rewrites the checked-in copies of the model descriptions (FMI 2.0 and 3.0) of `specs`
/// that differ; returns the paths written.
pub fn update_model_descriptions(ws: &Workspace, specs: &[FmuSpec]) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    for spec in specs {
        if compare_checked_in(ws, spec) != CheckedIn::Matches {
            let path = ws.checked_in_model_description(spec.model_identifier);
            write_atomically(&path, (spec.model_description)().as_bytes())?;
            written.push(path);
        }
        if let (Some(fmi3), Some(c)) = (spec.fmi3, compare_checked_in3(ws, spec))
            && c != CheckedIn::Matches
        {
            let path = checked_in_model_description3(ws, spec.model_identifier);
            write_atomically(&path, (fmi3.model_description)().as_bytes())?;
            written.push(path);
        }
    }
    Ok(written)
}

/// The FMI 3.0 platform folders of the FMI 2.0 platform `name` ([`platforms::ALL`]).
pub fn fmi3_folders_of(name: &str) -> Result<&'static [&'static str], String> {
    platforms::ALL
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.fmi3_folders)
        .ok_or_else(|| format!("platform {name} has no FMI 3.0 folder in platforms::ALL"))
}

/// Paths of the building machine that must not occur in a packaged library: the workspace
/// root, Cargo's home and the home directory.
pub fn build_machine_paths(ws: &Workspace) -> Vec<String> {
    let mut v = vec![ws.root.display().to_string()];
    for var in ["CARGO_HOME", "HOME"] {
        if let Some(p) = std::env::var_os(var).filter(|p| p.len() > 1) {
            v.push(PathBuf::from(p).display().to_string());
        }
    }
    v
}

/// Builds, checks and writes the `.fmu` of every spec with the libraries of every
/// platform of [`platforms::ALL`], and the FMI 3.0 edition of every spec that has one;
/// returns the archive paths: the FMI 2.0 archives in the order of `specs`, then the FMI
/// 3.0 ones.
pub fn package(ws: &Workspace, specs: &[FmuSpec]) -> Result<Vec<PathBuf>, String> {
    package_with(ws, specs, false)
}

/// [`package`], or with `host_only` the host's platform alone (plain `cargo`, no cross
/// tools: for fast loops and the main job), written to [`out_dir`] (`<target>/fmu-host`
/// with [`HOST_ONLY_NOTE`] beside the archives).
pub fn package_with(ws: &Workspace, specs: &[FmuSpec], host_only: bool) -> Result<Vec<PathBuf>, String> {
    if specs.is_empty() {
        return Ok(Vec::new());
    }
    let dir = out_dir(ws, host_only);
    let libs = if host_only {
        platforms::build_host(ws, specs)?
    } else {
        tools::check(ws)?;
        platforms::build(ws, specs, platforms::ALL)?
    };
    let needles = build_machine_paths(ws);
    let needles: Vec<&str> = needles.iter().map(String::as_str).collect();
    let mut written = Vec::new();
    let mut written3 = Vec::new();
    for spec in specs {
        let libs = &libs[spec.lib_name];
        for lib in libs {
            inspect::check_with(lib.platform, &lib.bytes, spec, !host_only)
                .map_err(|e| format!("{} ({}): {e}", spec.model_identifier, lib.platform))?;
            // The host-only build is plain `cargo` without the path remapping of the
            // platform builds (it shares its dependencies with the tests' builds).
            let leaked = if host_only { Vec::new() } else { inspect::build_paths_in(&lib.bytes, &needles) };
            if !leaked.is_empty() {
                return Err(format!(
                    "{} ({}): the library holds paths of this machine: {leaked:?}",
                    spec.model_identifier, lib.platform
                ));
            }
        }
        let extras = reference::load(&ws.root, spec)?;
        if extras.reference.is_none() {
            eprintln!(
                "packaging: note: no {}/{}_ref.csv; {} is packaged without a reference result \
                 (python scripts/cross_check.py --rebaseline writes it)",
                reference::rel_dir(spec),
                spec.model_identifier,
                spec.model_identifier
            );
        }
        let names: Vec<&str> = libs.iter().flat_map(|l| l.folders.iter().copied()).collect();
        let entries = archive::fmu_entries_for(spec, &platforms::Library::binaries(libs), &names, &extras)?;
        let fmu = archive::zip_deterministic(entries)?;
        let path = dir.join(format!("{}.fmu", spec.model_identifier));
        write_atomically(&path, &fmu)?;
        written.push(path);
        if let Some(fmi3) = &spec.fmi3 {
            let mut binaries = Vec::new();
            for lib in libs {
                for folder in fmi3_folders_of(lib.platform)? {
                    binaries.push((*folder, lib.ext, lib.bytes.clone()));
                }
            }
            let names: Vec<&str> = binaries.iter().map(|b| b.0).collect();
            let entries = archive::fmu3_entries_for(spec, fmi3, &binaries, &names, &extras)?;
            let fmu = archive::zip_deterministic(entries)?;
            let path = dir.join(FMI3_DIR).join(format!("{}.fmu", spec.model_identifier));
            write_atomically(&path, &fmu)?;
            written3.push(path);
        }
    }
    written.extend(written3);
    // Their SHA-256: printed, and written beside them as `SHA256SUMS` ([`sums`]).
    written.push(sums::write_and_print(ws, &written)?);
    if host_only {
        let (platform, _) = cargo::host_platform()?;
        let note = dir.join(HOST_ONLY_NOTE);
        write_atomically(&note, host_only_note(platform).as_bytes())?;
        written.push(note);
    }
    Ok(written)
}
