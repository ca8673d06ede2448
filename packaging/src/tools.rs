//! The tools a full packaging run needs beyond Rust, checked before the first build so that
//! a machine that lacks some gets one message that lists all of them, each with the
//! command that installs it (instead of `cannot run cargo-zigbuild: No such file or
//! directory` several minutes in).

use crate::cargo::Workspace;
use crate::platforms;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// What installs every cross tool of [`platforms::ALL`].
pub const SETUP: &str = "bash scripts/setup.sh";

/// What builds without any of them.
pub const HOST_ONLY: &str = "cargo run --release -p packaging -- --host-only";

/// One tool that is missing, and how to get it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Missing {
    /// What is missing (a command, a Python module, a rustup target).
    pub what: String,
    /// Which platforms need it.
    pub for_platforms: &'static str,
    /// The command that installs it alone.
    pub install: String,
}

/// `program` as a file: itself when it names a path, else the first match on `PATH`.
fn resolve(program: &Path) -> Option<PathBuf> {
    if program.components().count() > 1 {
        return program.is_file().then(|| program.to_path_buf());
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path).map(|d| d.join(program)).find(|p| p.is_file())
}

/// The Rust targets that `rustup target list --installed` lists; `None` without rustup (a
/// toolchain not managed by rustup: then cargo's own error names the missing target).
fn installed_rust_targets() -> Option<Vec<String>> {
    let out = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .stderr(Stdio::null())
        .output()
        .ok()
        .filter(|o| o.status.success())?;
    Some(String::from_utf8_lossy(&out.stdout).lines().map(str::to_owned).collect())
}

/// Every tool of a full packaging run that this machine lacks.
pub fn missing(ws: &Workspace) -> Vec<Missing> {
    let mut out = Vec::new();
    let zigbuild = platforms::zigbuild_program(ws);
    match resolve(&zigbuild) {
        None => out.push(Missing {
            what: format!("cargo-zigbuild, with ziglang (looked for {})", zigbuild.display()),
            for_platforms: "linux64, aarch64-linux, darwin64",
            install: SETUP.into(),
        }),
        Some(program) => {
            // cargo-zigbuild runs zig as `<python> -m ziglang` with the venv's python.
            let python = program.parent().map(|d| d.join("python")).filter(|p| p.is_file());
            if let Some(python) = python {
                let ok = Command::new(&python)
                    .args(["-c", "import ziglang"])
                    .stdout(Stdio::null())
                    .stderr(Stdio::null())
                    .status()
                    .is_ok_and(|s| s.success());
                if !ok {
                    out.push(Missing {
                        what: format!("the Python module ziglang (for {})", python.display()),
                        for_platforms: "linux64, aarch64-linux, darwin64",
                        install: SETUP.into(),
                    });
                }
            }
        }
    }
    for (gcc, deb, platform) in [
        ("x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64", "win64"),
        ("i686-w64-mingw32-gcc", "gcc-mingw-w64-i686", "win32"),
    ] {
        if resolve(Path::new(gcc)).is_none() {
            out.push(Missing { what: gcc.into(), for_platforms: platform, install: format!("apt-get install {deb}") });
        }
    }
    if platforms::find_lipo().is_err() {
        out.push(Missing {
            what: "llvm-lipo (or llvm-lipo-<N>)".into(),
            for_platforms: "darwin64",
            install: "apt-get install llvm".into(),
        });
    }
    if let Some(installed) = installed_rust_targets() {
        let absent: Vec<&str> =
            platforms::rust_targets().into_iter().filter(|t| !installed.iter().any(|i| i == t)).collect();
        if !absent.is_empty() {
            out.push(Missing {
                what: format!("the rustup target(s) {}", absent.join(", ")),
                for_platforms: "the cross builds",
                install: format!("rustup target add {}", absent.join(" ")),
            });
        }
    }
    out
}

/// `Ok` when nothing is missing, else the message that lists every missing tool with the
/// command that installs it.
pub fn check(ws: &Workspace) -> Result<(), String> {
    let missing = missing(ws);
    if missing.is_empty() {
        return Ok(());
    }
    Err(message(&missing))
}

/// The message of [`check`] for `missing` (not empty).
pub fn message(missing: &[Missing]) -> String {
    let mut msg = String::from("the build of every platform needs tools this machine lacks:\n");
    for m in missing {
        msg.push_str(&format!("  - {} (for {}): `{}`\n", m.what, m.for_platforms, m.install));
    }
    msg.push_str(&format!(
        "`{SETUP}` installs all of them; `{HOST_ONLY}` builds archives for this machine alone with Rust only"
    ));
    msg
}
