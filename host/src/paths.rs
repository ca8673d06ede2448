//! Where the packaged FMUs are.
//!
//! `cargo run --release -p packaging` writes `<target>/fmu/<ModelIdentifier>.fmu`, where
//! `<target>` is `$CARGO_TARGET_DIR` if set, else `target/` of the workspace root (the parent
//! of this crate's directory). The tests never build or package anything themselves: they
//! test the archive a user gets.
//!
//! `AUVCMG_FMU_DIR` names another folder of archives (relative to the workspace root, or
//! absolute): `AUVCMG_FMU_DIR=target/fmu-host` runs a tool or a quick test on the archives
//! of `cargo run --release -p packaging -- --host-only`, which carry this machine's
//! platform alone and are kept apart from the release archives.

use std::path::{Path, PathBuf};

/// `modelIdentifier` of the plant FMU.
pub const PLANT_ID: &str = "AuvCmgPlant";

/// `modelIdentifier` of the controller FMU.
pub const CONTROLLER_ID: &str = "FtcesoSmcController";

/// The workspace root: the parent of this crate's manifest directory.
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(Path::to_path_buf).unwrap_or_else(|| manifest.to_path_buf())
}

/// Cargo's target directory: `$CARGO_TARGET_DIR` at run time, else as it was when this
/// crate was built, else `<workspace>/target`. A relative value is taken relative to the
/// workspace root.
pub fn target_dir() -> PathBuf {
    let configured = std::env::var_os("CARGO_TARGET_DIR")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .or_else(|| option_env!("CARGO_TARGET_DIR").filter(|s| !s.is_empty()).map(PathBuf::from));
    match configured {
        Some(dir) if dir.is_absolute() => dir,
        Some(dir) => workspace_root().join(dir),
        None => workspace_root().join("target"),
    }
}

/// Where `cargo run --release -p packaging` writes the real FMUs, or `$AUVCMG_FMU_DIR`.
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os(FMU_DIR_VAR).filter(|s| !s.is_empty()).map(PathBuf::from) {
        Some(dir) if dir.is_absolute() => dir,
        Some(dir) => workspace_root().join(dir),
        None => target_dir().join("fmu"),
    }
}

/// The environment variable that overrides [`fmu_dir`].
pub const FMU_DIR_VAR: &str = "AUVCMG_FMU_DIR";

/// The path where packaging writes `<model_identifier>.fmu` (whether or not it exists).
pub fn fmu_path(model_identifier: &str) -> PathBuf {
    fmu_dir().join(format!("{model_identifier}.fmu"))
}

/// The path where packaging writes the FMI 3.0 edition, `fmi3/<model_identifier>.fmu`.
pub fn fmu3_path(model_identifier: &str) -> PathBuf {
    fmu_dir().join("fmi3").join(format!("{model_identifier}.fmu"))
}

/// The packaged FMU, or a panic that says how to make it.
pub fn require_fmu(model_identifier: &str) -> PathBuf {
    require(fmu_path(model_identifier))
}

/// The packaged FMI 3.0 edition, or a panic that says how to make it.
pub fn require_fmu3(model_identifier: &str) -> PathBuf {
    require(fmu3_path(model_identifier))
}

fn require(path: PathBuf) -> PathBuf {
    assert!(
        path.is_file(),
        "\n\n{} not found.\nThe integration tests load the packaged FMU; build it first with\n\n    cargo run --release -p packaging\n\n(CI packages before it tests; with CARGO_TARGET_DIR set, packaging and the tests must see the same value.)\n",
        path.display()
    );
    path
}

/// The packaged plant FMU (see [`require_fmu`]).
pub fn plant_fmu() -> PathBuf {
    require_fmu(PLANT_ID)
}

/// The packaged controller FMU (see [`require_fmu`]).
pub fn controller_fmu() -> PathBuf {
    require_fmu(CONTROLLER_ID)
}
