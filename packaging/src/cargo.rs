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

    /// `<target>/fmu`: where the release archives go (every platform).
    pub fn fmu_dir(&self) -> PathBuf {
        self.target_dir.join("fmu")
    }

    /// `<target>/fmu-host`: where `--host-only` writes its archives, which carry the host's
    /// platform alone; kept apart from [`Workspace::fmu_dir`] so that they cannot be taken
    /// for the release archives.
    pub fn fmu_host_dir(&self) -> PathBuf {
        self.target_dir.join("fmu-host")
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
/// libraries, e.g. `("linux64", "so")` (`aarch64-linux` on 64-bit ARM Linux, see
/// [`crate::platforms`]).
pub fn host_platform() -> Result<(&'static str, &'static str), String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok(("linux64", "so")),
        ("linux", "x86") => Ok(("linux32", "so")),
        // Not an FMI 2.0 name: the FMI 3.0 one, as packaging's `aarch64-linux` platform.
        ("linux", "aarch64") => Ok(("aarch64-linux", "so")),
        ("windows", "x86_64") => Ok(("win64", "dll")),
        ("windows", "x86") => Ok(("win32", "dll")),
        // FMI 2 says darwin64 is x86_64; FMPy and FMI.jl also load it on arm64.
        ("macos", "x86_64" | "aarch64") => Ok(("darwin64", "dylib")),
        (os, arch) => Err(format!("no FMI 2.0 platform name for {arch}-{os}")),
    }
}

/// The Cargo feature of a model crate that gives its `fmi2*` functions their unmangled C
/// names (`fmu_runtime::export_fmi2!(Model, unmangled_if = feature = "export-symbols")`).
///
/// Enabled only on the command line of the one-package builds of [`build_libraries`],
/// never in a manifest: Cargo unifies the features of a package within one build, so a
/// dependency that enabled it would put unmangled `fmi2*` symbols into the rlib of every
/// build of the workspace, and every binary linking two model crates (tests, benches, this
/// packager) would get two definitions of each symbol, one of them chosen by the linker.
pub const EXPORT_FEATURE: &str = "export-symbols";

/// The features each package of the workspace declares, from `cargo metadata`.
fn declared_features(ws: &Workspace) -> Result<BTreeMap<String, Vec<String>>, String> {
    let out = Command::new(cargo())
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(&ws.root)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run {}: {e}", cargo().display()))?;
    if !out.status.success() {
        return Err(format!("cargo metadata failed ({})", out.status));
    }
    let meta: Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("cargo metadata printed no JSON: {e}"))?;
    let packages = meta.get("packages").and_then(Value::as_array).ok_or("cargo metadata lists no packages")?;
    Ok(packages
        .iter()
        .filter_map(|p| {
            let name = p.get("name")?.as_str()?.to_owned();
            let features = p.get("features")?.as_object()?.keys().cloned().collect();
            Some((name, features))
        })
        .collect())
}

/// One `cargo rustc` build of the FMU libraries: which cargo front end runs it, for which
/// target, with which environment and which extra arguments to the final `rustc`.
#[derive(Clone, Debug)]
pub struct Build {
    /// `cargo` ([`cargo()`]) or a wrapper with the same command line (`cargo-zigbuild`).
    pub program: PathBuf,
    /// `--target <triple>`; `None` builds for the host into `<target>/release`.
    pub target: Option<String>,
    /// The extension of the shared library that Cargo writes (`so`, `dll`, `dylib`).
    pub ext: &'static str,
    /// Environment variables set for the build.
    pub env: Vec<(String, std::ffi::OsString)>,
}

impl Build {
    /// The host build: `cargo`, no `--target`, the host's library extension.
    pub fn host() -> Result<Self, String> {
        let (_, ext) = host_platform()?;
        Ok(Build { program: cargo(), target: None, ext, env: Vec::new() })
    }
}

/// Builds the shared library of each of `specs` for the host ([`Build::host`]), see
/// [`build_libraries_with`].
pub fn build_libraries(ws: &Workspace, specs: &[FmuSpec]) -> Result<BTreeMap<&'static str, PathBuf>, String> {
    build_libraries_with(ws, specs, &Build::host()?, &|_| Vec::new())
}

/// Builds the shared library of each of `specs` with
/// `cargo rustc --release --lib -p <package> --crate-type cdylib [--features export-symbols]
/// [--target <triple>] -- <rustc_args(spec)>`
/// (one build per package, so that the feature [`EXPORT_FEATURE`], when the package
/// declares it, is enabled for that package alone and only for the `cdylib`: the rlib that
/// the rest of the workspace links keeps mangled names), and returns the path of each
/// library by lib name, as Cargo reports it (so the target directory and its layout are
/// Cargo's own). `rustc_args` go to the final `rustc` only (e.g. link arguments).
///
/// A cdylib has no hash in its file name, so the package must not list `cdylib` in its
/// `crate-type` unless the library is only ever built this way (a normal build would write
/// a library without the feature to the same path).
pub fn build_libraries_with(
    ws: &Workspace,
    specs: &[FmuSpec],
    build: &Build,
    rustc_args: &dyn Fn(&FmuSpec) -> Vec<String>,
) -> Result<BTreeMap<&'static str, PathBuf>, String> {
    let ext = build.ext;
    let features = declared_features(ws)?;
    let mut libs = BTreeMap::new();
    let what = build.target.as_deref().unwrap_or("the host");
    for s in specs {
        let mut cmd = Command::new(&build.program);
        cmd.args(["rustc", "--release", "--lib", "--crate-type", "cdylib", "--message-format=json-render-diagnostics"]);
        cmd.args(["-p", s.package]);
        if features.get(s.package).is_some_and(|f| f.iter().any(|f| f == EXPORT_FEATURE)) {
            cmd.args(["--features", EXPORT_FEATURE]);
        }
        if let Some(t) = &build.target {
            cmd.args(["--target", t]);
        }
        let extra = rustc_args(s);
        if !extra.is_empty() {
            cmd.arg("--").args(extra);
        }
        cmd.envs(build.env.iter().map(|(k, v)| (k, v)));
        let out = cmd.current_dir(&ws.root).stderr(Stdio::inherit()).output().map_err(|e| {
            format!(
                "cannot run {}: {e}; `bash scripts/setup.sh` installs the cross tools of every platform, \
                     `cargo run --release -p packaging -- --host-only` needs Rust alone",
                build.program.display()
            )
        })?;
        if !out.status.success() {
            return Err(format!(
                "{} rustc of the FMU library {} (package {}) for {what} failed ({})",
                build.program.display(),
                s.lib_name,
                s.package,
                out.status
            ));
        }
        for line in out.stdout.split(|b| *b == b'\n').filter(|l| !l.is_empty()) {
            let Ok(msg) = serde_json::from_slice::<Value>(line) else { continue };
            if msg.get("reason").and_then(Value::as_str) != Some("compiler-artifact") {
                continue;
            }
            if msg.pointer("/target/name").and_then(Value::as_str) != Some(s.lib_name) {
                continue;
            }
            let files = msg.get("filenames").and_then(Value::as_array).into_iter().flatten();
            for f in files.filter_map(Value::as_str).map(PathBuf::from) {
                if f.extension().is_some_and(|e| e == ext) {
                    libs.insert(s.lib_name, f);
                }
            }
        }
        if !libs.contains_key(s.lib_name) {
            return Err(format!("cargo built no .{ext} for {} (package {}) for {what}", s.lib_name, s.package));
        }
    }
    Ok(libs)
}
