//! Finding the workspace and building the shared libraries through Cargo.

use crate::spec::FmuSpec;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The cargo binary to use: `$CARGO` (set by Cargo for `cargo run` and `cargo test`),
/// else `cargo` from `PATH`.
pub fn cargo() -> PathBuf {
    std::env::var_os("CARGO").map_or_else(|| PathBuf::from("cargo"), PathBuf::from)
}

/// Where the workspace and its target directory are.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Workspace {
    /// The directory of the workspace's root `Cargo.toml`.
    pub root: PathBuf,
    /// The target directory as Cargo resolves it (`CARGO_TARGET_DIR`, `build.target-dir`,
    /// or `<root>/target`).
    pub target_dir: PathBuf,
}

impl Workspace {
    /// Asks `cargo metadata` about the workspace that contains `$CARGO_MANIFEST_DIR` (set
    /// by `cargo run`/`cargo test`) or, without it, the current directory.
    pub fn locate() -> Result<Self, String> {
        let start = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("."));
        Self::locate_from(&start)
    }

    /// Asks `cargo metadata` about the workspace that contains `dir`.
    pub fn locate_from(dir: &Path) -> Result<Self, String> {
        let out = Command::new(cargo())
            .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
            .current_dir(dir)
            .stderr(Stdio::inherit())
            .output()
            .map_err(|e| format!("cannot run {}: {e}", cargo().display()))?;
        if !out.status.success() {
            return Err(format!("cargo metadata failed ({})", out.status));
        }
        let meta: Value =
            serde_json::from_slice(&out.stdout).map_err(|e| format!("cargo metadata printed no JSON: {e}"))?;
        let path = |key: &str| {
            meta.get(key)
                .and_then(Value::as_str)
                .map(PathBuf::from)
                .ok_or_else(|| format!("cargo metadata has no {key}"))
        };
        Ok(Workspace { root: path("workspace_root")?, target_dir: path("target_directory")? })
    }

    /// `<target>/fmu`: where the archives go.
    pub fn fmu_dir(&self) -> PathBuf {
        self.target_dir.join("fmu")
    }

    /// `<root>/modelDescription`: the checked-in copies of the model descriptions.
    pub fn model_description_dir(&self) -> PathBuf {
        self.root.join("modelDescription")
    }

    /// The checked-in copy of one model description.
    pub fn checked_in_model_description(&self, model_identifier: &str) -> PathBuf {
        self.model_description_dir().join(format!("{model_identifier}.xml"))
    }
}

/// The FMI 2.0 platform folder of the host and the file extension of its shared
/// libraries, e.g. `("linux64", "so")`.
pub fn host_platform() -> Result<(&'static str, &'static str), String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok(("linux64", "so")),
        ("linux", "x86") => Ok(("linux32", "so")),
        ("windows", "x86_64") => Ok(("win64", "dll")),
        ("windows", "x86") => Ok(("win32", "dll")),
        // FMI 2 says darwin64 is x86_64; FMPy and FMI.jl also load it on arm64.
        ("macos", "x86_64" | "aarch64") => Ok(("darwin64", "dylib")),
        (os, arch) => Err(format!("no FMI 2.0 platform name for {arch}-{os}")),
    }
}

/// Builds the shared libraries of `specs` with
/// `cargo build --release --lib -p <package>...` in the workspace, and returns the path of
/// each library by lib name, as Cargo reports it (so the target directory and its layout
/// are Cargo's own).
pub fn build_libraries(ws: &Workspace, specs: &[FmuSpec]) -> Result<BTreeMap<&'static str, PathBuf>, String> {
    let (_, ext) = host_platform()?;
    let mut cmd = Command::new(cargo());
    cmd.args(["build", "--release", "--lib", "--message-format=json-render-diagnostics"]);
    for s in specs {
        cmd.args(["-p", s.package]);
    }
    let out = cmd
        .current_dir(&ws.root)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run {}: {e}", cargo().display()))?;
    if !out.status.success() {
        return Err(format!("cargo build of the FMU libraries failed ({})", out.status));
    }
    let mut libs = BTreeMap::new();
    for line in out.stdout.split(|b| *b == b'\n').filter(|l| !l.is_empty()) {
        let Ok(msg) = serde_json::from_slice::<Value>(line) else { continue };
        if msg.get("reason").and_then(Value::as_str) != Some("compiler-artifact") {
            continue;
        }
        let Some(name) = msg.pointer("/target/name").and_then(Value::as_str) else { continue };
        let Some(spec) = specs.iter().find(|s| s.lib_name == name) else { continue };
        let files = msg.get("filenames").and_then(Value::as_array).into_iter().flatten();
        for f in files.filter_map(Value::as_str).map(PathBuf::from) {
            if f.extension().is_some_and(|e| e == ext) {
                libs.insert(spec.lib_name, f);
            }
        }
    }
    for s in specs {
        if !libs.contains_key(s.lib_name) {
            return Err(format!(
                "cargo built no .{ext} for {} (package {}): is its crate-type cdylib?",
                s.lib_name, s.package
            ));
        }
    }
    Ok(libs)
}
