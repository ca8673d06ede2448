//! The FMI 2.0 platforms every `.fmu` carries, and how each library is built.
//!
//! | folder | target(s) | built with |
//! |---|---|---|
//! | `linux64` | `x86_64-unknown-linux-gnu.2.17` | `cargo-zigbuild` (glibc 2.17 baseline) |
//! | `aarch64-linux` | `aarch64-unknown-linux-gnu.2.17` | `cargo-zigbuild` (glibc 2.17 baseline) |
//! | `win64` | `x86_64-pc-windows-gnu` | `cargo` with Debian's mingw-w64 (`x86_64-w64-mingw32-gcc`) |
//! | `win32` | `i686-pc-windows-gnu` | `cargo` with Debian's mingw-w64 (`i686-w64-mingw32-gcc`) |
//! | `darwin64`, `aarch64-darwin` | `x86_64-apple-darwin` + `aarch64-apple-darwin` | `cargo-zigbuild`, merged by `llvm-lipo` into one universal dylib |
//!
//! FMI 2.0 names no folder for 64-bit ARM Linux; `aarch64-linux` (the FMI 3.0 name) is
//! where FMI 2.0 importers such as rust-fmi look for one (FMPy 0.3.32 looks in `linux64`
//! on aarch64 too), while `linux64` stays x86_64. Its glibc baseline is that of
//! `linux64`, 2.17, which is also glibc's first release for aarch64.
//!
//! `darwin64` is x86_64 in the FMI 2.0 standard, yet FMPy, the FMI Library and fmi4c open
//! it on arm64 Macs too, so it holds the universal dylib; `aarch64-darwin` (the FMI 3 name,
//! looked for by some importers) holds the same bytes.
//!
//! Windows is built with Debian's mingw-w64 and not with `cargo-zigbuild`, whose
//! windows-gnu DLLs have been reported to lose their exports (cargo-zigbuild#251).
//!
//! Every build gets `--remap-path-prefix` for Cargo's home and the workspace root, so that
//! no path of the building machine ends up in a library (panic locations of dependencies
//! would otherwise name `<cargo home>/registry/src/...`), and the Mach-O install name is
//! set at link time to `@rpath/<ModelIdentifier>.dylib` (not the build path; editing it
//! after linking would void the linker's ad-hoc signature, which arm64 macOS requires).
//!
//! The libraries are the same bytes wherever and by whomever they are built: the Windows
//! builds link through a wrapper that names the files of the target directory relatively
//! ([`WINDOWS_LINKER_WRAPPER`]: GNU ld orders the import directory by archive path), and
//! the macOS builds get no debug map from zig (`-Wl,-S`, whose paths and file times went
//! into `LC_UUID`); [`crate::inspect::check_reproducible`] checks both on every build.

use crate::cargo::{self, Build, Workspace};
use crate::spec::FmuSpec;
use std::collections::BTreeMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// One platform of the archives (its FMI 2.0 and its FMI 3.0 folders).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/` (the first of [`Platform::folders`]).
    pub name: &'static str,
    /// Every folder under `binaries/` that gets this library (`darwin64` also goes to
    /// `aarch64-darwin`).
    pub folders: &'static [&'static str],
    /// The folders under `binaries/` of the FMI 3.0 archives (platform tuples of FMI 3.0
    /// §2.5.1.1): the same library under the FMI 3.0 names.
    pub fmi3_folders: &'static [&'static str],
    /// The library file extension inside the archive.
    pub ext: &'static str,
    /// The Rust targets built; more than one are merged into one universal Mach-O.
    pub targets: &'static [Target],
}

/// One Rust target of a [`Platform`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Target {
    /// The `--target` argument (with cargo-zigbuild's glibc suffix where there is one).
    pub cargo_target: &'static str,
    /// The front end that builds it.
    pub tool: Tool,
    /// The extension of the library Cargo writes.
    pub ext: &'static str,
}

/// The cargo front end of a [`Target`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    /// Plain `cargo` with the target's default linker (mingw-w64 gcc for windows-gnu).
    Cargo,
    /// `cargo-zigbuild` (zig as linker: glibc versions, macOS without an SDK).
    ZigBuild,
}

pub const LINUX64: Platform = Platform {
    name: "linux64",
    folders: &["linux64"],
    fmi3_folders: &["x86_64-linux"],
    ext: "so",
    targets: &[Target { cargo_target: "x86_64-unknown-linux-gnu.2.17", tool: Tool::ZigBuild, ext: "so" }],
};
pub const AARCH64_LINUX: Platform = Platform {
    name: "aarch64-linux",
    folders: &["aarch64-linux"],
    fmi3_folders: &["aarch64-linux"],
    ext: "so",
    targets: &[Target { cargo_target: "aarch64-unknown-linux-gnu.2.17", tool: Tool::ZigBuild, ext: "so" }],
};
pub const WIN64: Platform = Platform {
    name: "win64",
    folders: &["win64"],
    fmi3_folders: &["x86_64-windows"],
    ext: "dll",
    targets: &[Target { cargo_target: "x86_64-pc-windows-gnu", tool: Tool::Cargo, ext: "dll" }],
};
pub const WIN32: Platform = Platform {
    name: "win32",
    folders: &["win32"],
    fmi3_folders: &["x86-windows"],
    ext: "dll",
    targets: &[Target { cargo_target: "i686-pc-windows-gnu", tool: Tool::Cargo, ext: "dll" }],
};
pub const DARWIN64: Platform = Platform {
    name: "darwin64",
    folders: &["darwin64", "aarch64-darwin"],
    fmi3_folders: &["x86_64-darwin", "aarch64-darwin"],
    ext: "dylib",
    targets: &[
        Target { cargo_target: "x86_64-apple-darwin", tool: Tool::ZigBuild, ext: "dylib" },
        Target { cargo_target: "aarch64-apple-darwin", tool: Tool::ZigBuild, ext: "dylib" },
    ],
};

/// Every platform of a full packaging run, in archive order.
pub const ALL: &[Platform] = &[LINUX64, AARCH64_LINUX, WIN64, WIN32, DARWIN64];

/// The Rust targets (without cargo-zigbuild's glibc suffix) that `rustup target add` must
/// have installed for [`ALL`]; `scripts/setup.sh` installs the same list.
pub fn rust_targets() -> Vec<&'static str> {
    ALL.iter().flat_map(|p| p.targets).map(|t| t.cargo_target.split('.').next().unwrap_or(t.cargo_target)).collect()
}

/// The install name of a Mach-O library: `@rpath/<ModelIdentifier>.dylib`.
pub fn install_name(spec: &FmuSpec) -> String {
    format!("@rpath/{}.dylib", spec.model_identifier)
}

/// One built library of one platform, ready for the archive.
#[derive(Clone, Debug)]
pub struct Library {
    /// The platform's name (`linux64`, ...).
    pub platform: &'static str,
    /// The folders under `binaries/` that get the library.
    pub folders: Vec<&'static str>,
    /// The file extension inside the archive.
    pub ext: &'static str,
    pub bytes: Vec<u8>,
}

impl Library {
    /// `(folder, ext, bytes)` per folder: what [`crate::fmu::archive::fmu_entries_for`] takes.
    pub fn binaries(libs: &[Library]) -> Vec<(&'static str, &'static str, Vec<u8>)> {
        libs.iter().flat_map(|l| l.folders.iter().map(|f| (*f, l.ext, l.bytes.clone()))).collect()
    }
}

/// The venv's `bin/` (`<root>/.venv/bin`), where `scripts/setup.sh` installs
/// `cargo-zigbuild` and `ziglang` from `requirements.txt`.
fn venv_bin(ws: &Workspace) -> PathBuf {
    ws.root.join(".venv").join("bin")
}

/// `cargo-zigbuild`: `$CARGO_ZIGBUILD`, else the venv's, else from `PATH`.
pub(crate) fn zigbuild_program(ws: &Workspace) -> PathBuf {
    if let Some(p) = std::env::var_os("CARGO_ZIGBUILD").filter(|p| !p.is_empty()) {
        return PathBuf::from(p);
    }
    let venv = venv_bin(ws).join("cargo-zigbuild");
    if venv.is_file() { venv } else { PathBuf::from("cargo-zigbuild") }
}

/// Finds `llvm-lipo` (`$LLVM_LIPO`, else `llvm-lipo` or `llvm-lipo-<N>` on `PATH`, the
/// newest N first).
pub fn find_lipo() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os("LLVM_LIPO").filter(|p| !p.is_empty()) {
        return Ok(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    let dirs: Vec<PathBuf> = std::env::split_paths(&path).collect();
    let names = std::iter::once("llvm-lipo".to_owned()).chain((10..=30).rev().map(|n| format!("llvm-lipo-{n}")));
    for name in names {
        for d in &dirs {
            let p = d.join(&name);
            if p.is_file() {
                return Ok(p);
            }
        }
    }
    Err("no llvm-lipo (nor llvm-lipo-<N>) on PATH: install Debian's llvm (bash scripts/setup.sh does)".into())
}

/// The rustflags of every cross build: those of the environment (`RUSTFLAGS`, e.g. the
/// `-D warnings` of CI) plus the path remapping, as `CARGO_ENCODED_RUSTFLAGS`.
fn encoded_rustflags(ws: &Workspace) -> OsString {
    let mut flags: Vec<String> = match std::env::var("CARGO_ENCODED_RUSTFLAGS") {
        Ok(s) if !s.is_empty() => s.split('\x1f').map(str::to_owned).collect(),
        _ => std::env::var("RUSTFLAGS").unwrap_or_default().split_whitespace().map(str::to_owned).collect(),
    };
    let cargo_home = std::env::var_os("CARGO_HOME")
        .filter(|p| !p.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cargo")));
    if let Some(home) = cargo_home {
        flags.push(format!("--remap-path-prefix={}=/cargo", home.display()));
    }
    flags.push(format!("--remap-path-prefix={}=.", ws.root.display()));
    OsString::from(flags.join("\x1f"))
}

/// The [`Build`] of one target.
fn build_of(ws: &Workspace, target: &Target) -> Build {
    let mut env = vec![("CARGO_ENCODED_RUSTFLAGS".to_owned(), encoded_rustflags(ws))];
    if target.cargo_target.contains("apple-darwin") {
        // zig's Mach-O linker ignores rustc's `-exported_symbols_list` and exports every
        // global symbol; fat LTO internalizes all but the `#[no_mangle]` functions before
        // the link (thin LTO leaves the std and dependency symbols global).
        env.push(("CARGO_PROFILE_RELEASE_LTO".into(), "fat".into()));
        // The oldest macOS that loads the library: Rust's own minimum for the target.
        // Without it zig links for its newest macOS (minos 15.0 with zig 0.17), and macOS
        // 14 or older would refuse the library.
        if let Some(v) = macos_deployment_target(target.cargo_target) {
            env.push(("MACOSX_DEPLOYMENT_TARGET".into(), v.into()));
        }
        // rustc asks `xcrun` (macOS only) for the SDK on every link and warns when it cannot
        // run it, unless `SDKROOT` names one. zig brings its own libSystem stubs and the
        // libraries link nothing else (`inspect` checks it), so an empty folder named like
        // an SDK serves; it lives in the target directory.
        let sdk = ws.target_dir.join("zig-cache").join("sdk").join("MacOSX.sdk");
        let _ = std::fs::create_dir_all(&sdk);
        env.push(("SDKROOT".into(), sdk.into_os_string()));
    }
    let program = match target.tool {
        Tool::Cargo => cargo::cargo(),
        Tool::ZigBuild => {
            let program = zigbuild_program(ws);
            // ziglang is a Python package: cargo-zigbuild runs `<python> -m ziglang`, with
            // the python of the venv that holds cargo-zigbuild.
            let python = program.parent().map(|d| d.join("python")).unwrap_or_default();
            if python.is_file() {
                env.push(("CARGO_ZIGBUILD_PYTHON_PATH".into(), python.into_os_string()));
            }
            // zig's and cargo-zigbuild's caches live in the target directory (cached with it).
            let cache = ws.target_dir.join("zig-cache");
            env.push(("CARGO_ZIGBUILD_CACHE_DIR".into(), cache.join("cargo-zigbuild").into_os_string()));
            env.push(("ZIG_GLOBAL_CACHE_DIR".into(), cache.join("global").into_os_string()));
            env.push(("ZIG_LOCAL_CACHE_DIR".into(), cache.join("local").into_os_string()));
            program
        }
    };
    Build { program, target: Some(target.cargo_target.to_owned()), ext: target.ext, env }
}

/// `MACOSX_DEPLOYMENT_TARGET` of a macOS target: Rust's minimum for it (10.12 on x86_64,
/// 11.0 on arm64, the first macOS on Apple silicon); `None` for other targets.
pub fn macos_deployment_target(cargo_target: &str) -> Option<&'static str> {
    match cargo_target {
        "x86_64-apple-darwin" => Some("10.12"),
        "aarch64-apple-darwin" => Some("11.0"),
        _ => None,
    }
}

/// The final-rustc arguments of one library for one target.
fn rustc_args(ws: &Workspace, target: &Target, spec: &FmuSpec) -> Result<Vec<String>, String> {
    if target.cargo_target.contains("apple-darwin") {
        Ok(vec![
            "-C".into(),
            format!("link-arg=-Wl,-install_name,{}", install_name(spec)),
            // zig writes a debug map (N_SO/N_OSO stabs) naming the object file rustc links,
            // by its absolute path in the target directory and its modification time, and
            // hashes the whole file into LC_UUID; rustc's strip (`rust-objcopy
            // --strip-debug`) then removes the stabs but keeps that UUID, which so differed
            // between builds. `-S`: no debug map, so the UUID is the hash of the library's
            // own bytes; `strip=none`: nothing left to strip, the library is zig's output
            // with the UUID and the ad-hoc signature zig wrote (inspect checks both).
            "-C".into(),
            "link-arg=-Wl,-S".into(),
            "-C".into(),
            "strip=none".into(),
        ])
    } else if target.cargo_target.contains("windows-gnu") {
        Ok(vec![
            // GNU ld writes the link time into the COFF header and the export directory
            // unless told not to: the same sources would give other bytes on every link.
            "-C".into(),
            "link-arg=-Wl,--no-insert-timestamp".into(),
            "-C".into(),
            format!("linker={}", windows_linker(ws, target)?.display()),
        ])
    } else {
        Ok(Vec::new())
    }
}

/// The mingw-w64 gcc of a windows-gnu target (`x86_64-w64-mingw32-gcc`,
/// `i686-w64-mingw32-gcc`).
pub fn mingw_gcc(cargo_target: &str) -> String {
    let arch = cargo_target.split('-').next().unwrap_or(cargo_target);
    format!("{arch}-w64-mingw32-gcc")
}

/// The linker wrapper of the windows-gnu builds: runs mingw-w64's gcc in the folder of
/// the output (`-o`), with the arguments that name files in that folder made relative.
///
/// GNU ld's PE linker script sorts the `.idata$N` sections (the import directory and the
/// import address table) by the path of the archive they come from, as the command line
/// names it (`KEEP (SORT(*)(.idata$2))`, for dlltool's import libraries). The imports of
/// `api-ms-win-core-synch-l1-2-0.dll` come from std's rlib, which rustc passes as a copy
/// in `<target>/<triple>/release/deps/rustcXXXXXX/`, the others from mingw-w64's import
/// libraries under `/usr`: the DLL listed api-ms-win-core-synch first when the target
/// directory's path sorted before `/usr` (`/tmp/...`, `/home/...`) and last when it sorted
/// after (`/var/...`), and every call through the import address table moved with it.
/// Named relatively, the rlib's path sorts after every absolute path wherever the
/// checkout is. (rustc passes no response file on Linux unless the command line is too
/// long for the kernel; the wrapper refuses one rather than link another order.)
pub const WINDOWS_LINKER_WRAPPER: &str = r#"#!/bin/sh
# Written by packaging (packaging/src/platforms.rs, windows_linker): runs GCC in the folder
# of the output with the paths inside it made relative, so that GNU ld's sort of the
# .idata sections by archive path does not depend on where the target directory is.
set -eu
out=
prev=
for a in "$@"; do
    case $a in @*) echo "packaging linker wrapper: response file $a not supported" >&2; exit 1 ;; esac
    if [ "$prev" = "-o" ]; then out=$a; fi
    prev=$a
done
if [ -z "$out" ]; then exec GCC "$@"; fi
dir=$(dirname "$out")
for a in "$@"; do
    shift
    case $a in
        "$dir"/*) a=${a#"$dir"/} ;;
        -Wl,"$dir"/*) a=-Wl,${a#-Wl,"$dir"/} ;;
        -Wl,--out-implib="$dir"/*) a=-Wl,--out-implib=${a#-Wl,--out-implib="$dir"/} ;;
    esac
    set -- "$@" "$a"
done
cd "$dir"
exec GCC "$@"
"#;

/// Writes the [`WINDOWS_LINKER_WRAPPER`] of `target` to
/// `<target>/packaging-linkers/<gcc>` (named like the gcc, so that rustc infers the GNU
/// linker flavour) and returns its path.
fn windows_linker(ws: &Workspace, target: &Target) -> Result<PathBuf, String> {
    let gcc = mingw_gcc(target.cargo_target);
    let path = ws.target_dir.join("packaging-linkers").join(&gcc);
    let text = WINDOWS_LINKER_WRAPPER.replace("GCC", &gcc);
    if std::fs::read(&path).ok().as_deref() != Some(text.as_bytes()) {
        crate::write_atomically(&path, text.as_bytes())?;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))
            .map_err(|e| format!("chmod {}: {e}", path.display()))?;
    }
    Ok(path)
}

/// Merges Mach-O slices into one universal file with `llvm-lipo -create`.
fn lipo_create(slices: &[PathBuf], out: &Path) -> Result<Vec<u8>, String> {
    let lipo = find_lipo()?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("create {}: {e}", dir.display()))?;
    }
    let status = Command::new(&lipo)
        .arg("-create")
        .args(slices)
        .arg("-output")
        .arg(out)
        .stderr(Stdio::inherit())
        .status()
        .map_err(|e| format!("cannot run {}: {e}", lipo.display()))?;
    if !status.success() {
        return Err(format!("{} -create failed ({status})", lipo.display()));
    }
    std::fs::read(out).map_err(|e| format!("read {}: {e}", out.display()))
}

/// Builds the libraries of `specs` for every platform of `platforms`; returns, per lib
/// name, one [`Library`] per platform in the order of `platforms`.
pub fn build(
    ws: &Workspace,
    specs: &[FmuSpec],
    platforms: &[Platform],
) -> Result<BTreeMap<&'static str, Vec<Library>>, String> {
    let mut out: BTreeMap<&'static str, Vec<Library>> = BTreeMap::new();
    for platform in platforms {
        let mut per_target = Vec::new();
        for target in platform.targets {
            eprintln!("packaging: building for {} ({})", platform.name, target.cargo_target);
            let args: BTreeMap<&str, Vec<String>> =
                specs.iter().map(|s| Ok((s.lib_name, rustc_args(ws, target, s)?))).collect::<Result<_, String>>()?;
            let libs = cargo::build_libraries_with(ws, specs, &build_of(ws, target), &|s| args[s.lib_name].clone())?;
            per_target.push(libs);
        }
        for spec in specs {
            let paths: Vec<PathBuf> = per_target.iter().map(|libs| libs[spec.lib_name].clone()).collect();
            let bytes = if let [one] = paths.as_slice() {
                std::fs::read(one).map_err(|e| format!("read {}: {e}", one.display()))?
            } else {
                let fat = ws.target_dir.join("universal").join(format!("{}.{}", spec.model_identifier, platform.ext));
                lipo_create(&paths, &fat)?
            };
            let lib = Library { platform: platform.name, folders: platform.folders.to_vec(), ext: platform.ext, bytes };
            out.entry(spec.lib_name).or_default().push(lib);
        }
    }
    Ok(out)
}

/// The host's platform only, built with plain `cargo` into `<target>/release` (no cross
/// tools needed): what `--host-only` packages.
pub fn build_host(ws: &Workspace, specs: &[FmuSpec]) -> Result<BTreeMap<&'static str, Vec<Library>>, String> {
    let (name, ext) = cargo::host_platform()?;
    let folders = ALL.iter().find(|p| p.name == name).map_or_else(|| vec![name], |p| p.folders.to_vec());
    let libs = cargo::build_libraries(ws, specs)?;
    let mut out = BTreeMap::new();
    for spec in specs {
        let path = &libs[spec.lib_name];
        let bytes = std::fs::read(path).map_err(|e| format!("read {}: {e}", path.display()))?;
        out.insert(spec.lib_name, vec![Library { platform: name, folders: folders.clone(), ext, bytes }]);
    }
    Ok(out)
}
