//! `cargo run --release -p fmu-bench --bin package-null`: builds the do-nothing FMUs of
//! `bench/nullfmu/` (crates `null-plant`, `null-controller`) with `packaging`'s library and
//! writes them to `<target>/bench/fmu-null/AuvCmgPlant.fmu` and
//! `.../FtcesoSmcController.fmu`: the real FMUs' file and variable names (so that
//! `python/auvcmg/loop.py` runs them unchanged), model identifiers `NullAuvCmgPlant` and
//! `NullFtcesoSmcController`. Not in `target/fmu/`, whose every `.fmu` the test suite
//! validates.

use std::process::ExitCode;

use fmu_runtime::vars::{ModelInfo, Variable};
use fmu_runtime::xml;
use packaging::{FmuSpec, Workspace};

fn plant_md() -> String {
    xml::model_description_of(&null_fmu_core::PLANT_INFO, null_fmu_core::plant_table())
}
fn plant_guid() -> String {
    xml::guid_of(&null_fmu_core::PLANT_INFO, null_fmu_core::plant_table())
}
fn ctrl_md() -> String {
    xml::model_description_of(&null_fmu_core::CONTROLLER_INFO, null_fmu_core::controller_table())
}
fn ctrl_guid() -> String {
    xml::guid_of(&null_fmu_core::CONTROLLER_INFO, null_fmu_core::controller_table())
}

fn spec(
    info: ModelInfo,
    package: &'static str,
    lib_name: &'static str,
    variables: fn() -> &'static [Variable],
    model_description: fn() -> String,
    guid: fn() -> String,
) -> FmuSpec {
    FmuSpec {
        model_identifier: info.model_identifier,
        package,
        lib_name,
        info,
        variables,
        // xml::model_description_of writes the runtime's default unit catalogue
        units: fmu_runtime::vars::UNITS,
        model_description,
        guid,
        // FMI 2.0 only: the benchmarks load the FMI 2.0 archives.
        fmi3: None,
        doc_html: "<p>A do-nothing FMU for benchmarks only: the variables of the real FMU, no model.</p>",
    }
}

fn run() -> Result<(), String> {
    let ws = Workspace::locate()?;
    let specs = [
        spec(null_fmu_core::PLANT_INFO, "null-plant", "null_plant", null_fmu_core::plant_table, plant_md, plant_guid),
        spec(
            null_fmu_core::CONTROLLER_INFO,
            "null-controller",
            "null_controller",
            null_fmu_core::controller_table,
            ctrl_md,
            ctrl_guid,
        ),
    ];
    for s in &specs {
        if (s.variables)().is_empty() {
            return Err(format!("{}: no variables parsed", s.model_identifier));
        }
    }
    // `packaging::package` writes `<target_dir>/fmu/<id>.fmu`; point it at a scratch
    // target dir (Cargo still builds in the real one) and rename into place.
    let staging = Workspace { root: ws.root.clone(), target_dir: ws.target_dir.join("bench").join("null-staging") };
    let out = ws.target_dir.join("bench").join("fmu-null");
    std::fs::create_dir_all(&out).map_err(|e| format!("create {}: {e}", out.display()))?;
    let written = packaging::package(&staging, &specs)?;
    for (path, name) in written.iter().zip(["AuvCmgPlant.fmu", "FtcesoSmcController.fmu"]) {
        let dest = out.join(name);
        std::fs::rename(path, &dest).map_err(|e| format!("rename to {}: {e}", dest.display()))?;
        let shown = dest.strip_prefix(&ws.root).unwrap_or(&dest).display().to_string();
        eprintln!("package-null: wrote {shown}");
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-null: error: {e}");
            ExitCode::FAILURE
        }
    }
}
