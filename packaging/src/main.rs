//! `cargo run --release -p packaging [-- --update-model-descriptions]`: see the library
//! documentation of the `packaging` crate.

use packaging::{CheckedIn, UPDATE_COMMAND, Workspace, fmu_specs};
use std::process::ExitCode;

const USAGE: &str = "\
usage: cargo run --release -p packaging [-- OPTION]

Builds the FMU libraries in release mode for linux64 and aarch64-linux (glibc 2.17),
win64, win32 and darwin64 (universal x86_64 + arm64, also in aarch64-darwin), checks each, writes
target/fmu/<ModelIdentifier>.fmu and its FMI 3.0 edition target/fmu/fmi3/<ModelIdentifier>.fmu,
then the system files of the cases beside them:
cases/<Case>.json, parameters/*.ssv|json, <Case>.ssp and <Case>/OspSystemStructure.xml,
and the fmi-cross-check layout
target/cross-check/fmus/2.0/cs/<platform>/auv-cmg-fmu/<version>/<ModelIdentifier>/.

options:
  --host-only                  build the host platform only (plain cargo, no cross tools,
                               the host's glibc; also PACKAGING_HOST_ONLY=1), for fast loops
                               and the main job: writes target/fmu-host/ (archives with one
                               platform, not the release archives) and no cross-check layout
  --update-model-descriptions  also rewrite the checked-in modelDescription/<ModelIdentifier>.xml
                               and modelDescription/fmi3/<ModelIdentifier>.xml
  --update-sha256sums          also rewrite the checked-in SHA256SUMS with the SHA-256 of the
                               release archives just built (not with --host-only)
  -h, --help                   print this help
";

fn main() -> ExitCode {
    let mut update = false;
    let mut update_sums = false;
    let mut host_only = std::env::var_os("PACKAGING_HOST_ONLY").is_some_and(|v| v == "1");
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--update-model-descriptions" => update = true,
            "--update-sha256sums" => update_sums = true,
            "--host-only" => host_only = true,
            "-h" | "--help" => {
                print!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("packaging: unknown argument {other:?}\n\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    match run(update, host_only).and_then(|()| sha256sums(update_sums, host_only)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(update: bool, host_only: bool) -> Result<(), String> {
    let ws = Workspace::locate()?;
    let specs = fmu_specs();
    if specs.is_empty() {
        eprintln!("packaging: fmu_specs() lists no FMU; nothing to do");
        return Ok(());
    }
    if update {
        for path in packaging::update_model_descriptions(&ws, &specs)? {
            eprintln!("packaging: wrote {}", relative(&ws, &path));
        }
    } else {
        for spec in &specs {
            for c in packaging::compare_all_checked_in(&ws, spec) {
                match c {
                    CheckedIn::Matches => {}
                    CheckedIn::Missing(p) | CheckedIn::Differs(p) => eprintln!(
                        "packaging: warning: {} is not the generated model description; refresh \
                         it with `{UPDATE_COMMAND}`",
                        relative(&ws, &p)
                    ),
                }
            }
        }
    }
    if host_only {
        let (platform, _) = packaging::cargo::host_platform()?;
        eprintln!(
            "packaging: --host-only: building for {platform} alone into {}/; these archives are \
             not the release archives (every platform: cargo run --release -p packaging, into {}/)",
            relative(&ws, &ws.fmu_host_dir()),
            relative(&ws, &ws.fmu_dir())
        );
    }
    for path in packaging::package_with(&ws, &specs, host_only)? {
        eprintln!("packaging: wrote {}", relative(&ws, &path));
    }
    for path in packaging::write_systems_in(&packaging::out_dir(&ws, host_only), &specs)? {
        eprintln!("packaging: wrote {}", relative(&ws, &path));
    }
    // The fmi-cross-check layout is made of release archives only.
    if !host_only {
        for dir in packaging::crosscheck::write_layout(&ws, &specs)? {
            eprintln!("packaging: wrote {}/", relative(&ws, &dir));
        }
    }
    Ok(())
}

/// After the build: with `update`, rewrites the checked-in `SHA256SUMS` with the sums of
/// the release archives; else warns when they are not the ones it records.
fn sha256sums(update: bool, host_only: bool) -> Result<(), String> {
    if host_only {
        return if update {
            Err("--update-sha256sums records the release archives: run it without --host-only".into())
        } else {
            Ok(())
        };
    }
    let ws = Workspace::locate()?;
    if update {
        if let Some(path) = packaging::sums::update_checked_in(&ws)? {
            eprintln!("packaging: wrote {}", relative(&ws, &path));
        }
        return Ok(());
    }
    match packaging::sums::compare_checked_in(&ws, &packaging::sums::release_sums(&ws)?) {
        CheckedIn::Matches => {}
        CheckedIn::Missing(p) | CheckedIn::Differs(p) => eprintln!(
            "packaging: warning: {} does not record these archives; refresh it with `{}`",
            relative(&ws, &p),
            packaging::sums::UPDATE_COMMAND
        ),
    }
    Ok(())
}

fn relative(ws: &Workspace, path: &std::path::Path) -> String {
    path.strip_prefix(&ws.root).unwrap_or(path).display().to_string()
}
