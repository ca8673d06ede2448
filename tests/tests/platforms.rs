//! The other platforms' libraries of the packaged FMUs, run: the Case 1 closed loop (start
//! values, 5 s at 1 ms) by a small C master (`tests/c/fmi2_master.c`) must end in the
//! same bits as the same loop run here on the `linux64` library through the C ABI
//! ([`closed_loop::run`]), at every recorded point:
//!
//! - `binaries/win64/*.dll` and `binaries/win32/*.dll`, the master built with Debian's
//!   mingw-w64 and run under Wine;
//! - `binaries/linux64/*.so` in an older userland, Debian 11 "bullseye" (glibc 2.31; the
//!   libraries needed GLIBC_2.34 before the 2.17 baseline), debootstrapped by
//!   `scripts/old-userland.sh` into `<target>/old-userland/bullseye`; the master built
//!   with zig cc for glibc 2.17, run there with chroot (as root).
//!
//! The cross compilers, Wine and debootstrap are installed by `scripts/setup.sh`, the
//! userland is made by `scripts/old-userland.sh` (both called by `scripts/test.sh`); a
//! missing one fails these tests (no skip). The Wine prefix lives in `<target>/wine/prefix`
//! (made once, kept with the target directory).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

use fmu_host::closed_loop::{self, LoopResult, LoopSpec, Side};
use fmu_host::paths;

const STEPS: usize = 5000;
const H: f64 = 0.001;
const RECORD_EVERY: usize = 50;

fn spec() -> LoopSpec {
    LoopSpec { steps: STEPS, h: H, plant_params: vec![], controller_params: vec![], record_every: RECORD_EVERY }
}

struct Loaded {
    plant: Side,
    controller: Side,
    linux: LoopResult,
}

/// Both FMUs unzipped and loaded (linux64), and the linux64 run of the loop.
fn loaded() -> &'static Mutex<Loaded> {
    static L: OnceLock<Mutex<Loaded>> = OnceLock::new();
    L.get_or_init(|| {
        let plant = Side::plant();
        let controller = Side::controller();
        let linux = closed_loop::run(&plant, &controller, &spec(), "linux64").expect("the linux64 closed loop");
        assert_eq!(linux.rows.len(), STEPS / RECORD_EVERY + 1);
        Mutex::new(Loaded { plant, controller, linux })
    })
}

fn join(v: &[u32]) -> String {
    v.iter().map(u32::to_string).collect::<Vec<_>>().join(",")
}

/// `/a/b` as Wine sees it: `Z:\a\b`.
fn wine_path(p: &Path) -> String {
    format!("Z:{}", p.display()).replace('/', "\\")
}

/// Compiles the master for one platform with its mingw-w64 gcc (static: the .exe needs no
/// mingw DLL under Wine; SSE2 arithmetic on i686 as in the Rust code, not x87).
fn build_master(platform: &str, gcc: &str, flags: &[&str]) -> PathBuf {
    let src = paths::workspace_root().join("tests/c/fmi2_master.c");
    let dir = paths::target_dir().join("platforms").join(platform);
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("fmi2_master.exe");
    let out = Command::new(gcc)
        .args(["-O2", "-std=c11", "-Wall", "-Wextra", "-Werror", "-static"])
        .args(flags)
        .arg("-o")
        .arg(&exe)
        .arg(&src)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {gcc} (bash scripts/setup.sh installs mingw-w64): {e}"));
    assert!(out.status.success(), "{gcc} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    exe
}

fn wine(exe: &Path, args: &[String]) -> std::process::Output {
    let prefix = paths::target_dir().join("wine").join("prefix");
    std::fs::create_dir_all(prefix.parent().unwrap()).unwrap();
    Command::new("wine")
        .arg(exe)
        .args(args)
        .env("WINEPREFIX", &prefix)
        .env("WINEDEBUG", "-all")
        .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
        .output()
        .unwrap_or_else(|e| panic!("cannot run wine (bash scripts/setup.sh installs it): {e}"))
}

fn parse(stdout: &str) -> LoopResult {
    let mut r = LoopResult { times: Vec::new(), rows: Vec::new() };
    for line in stdout.lines().filter(|l| l.starts_with("R ")) {
        let mut v = line[2..].split_whitespace().map(|w| u64::from_str_radix(w, 16).expect("hex bits"));
        r.times.push(v.next().expect("a time"));
        r.rows.push(v.collect());
    }
    r
}

/// The master's arguments after the three of each FMU (library, GUID, resource URI):
/// steps, h, the recording period and the value references of the exchange.
fn loop_args(plant: &Side, controller: &Side, side_args: impl Fn(&Side) -> Vec<String>) -> Vec<String> {
    let names_pc = closed_loop::plant_to_controller();
    let names_cp = closed_loop::controller_to_plant();
    let vrs = |s: &Side, names: &[String]| join(&names.iter().map(|n| s.md.vr(n)).collect::<Vec<_>>());
    let mut args = side_args(plant);
    args.extend(side_args(controller));
    args.extend([STEPS.to_string(), format!("{:016x}", H.to_bits()), RECORD_EVERY.to_string()]);
    args.extend([
        vrs(plant, &names_pc),
        vrs(controller, &names_pc),
        vrs(controller, &names_cp),
        vrs(plant, &names_cp),
        join(&plant.md.real_outputs()),
        join(&controller.md.real_outputs()),
        join(&controller.md.boolean_outputs()),
    ]);
    args
}

/// The unzipped FMU's folder.
fn unzipped(s: &Side) -> PathBuf {
    s.fmu.dir.clone()
}

/// The master's run (`what` names it in messages) must succeed and print, row for row,
/// the bits of the linux64 run.
fn assert_bit_identical(what: &str, out: &std::process::Output, linux: &LoopResult) {
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{what}: {:?}\n{}\n{stdout}", out.status, String::from_utf8_lossy(&out.stderr));
    let other = parse(&stdout);
    assert_eq!(other.rows.len(), linux.rows.len(), "{what}: recorded rows");
    for (k, (a, b)) in other.rows.iter().zip(&linux.rows).enumerate() {
        assert_eq!(other.times[k], linux.times[k], "{what}: time of row {k}");
        if a != b {
            let col = a.iter().zip(b).position(|(x, y)| x != y).unwrap_or(a.len().min(b.len()));
            panic!(
                "{what}: row {k} (t = {}) differs from linux64 first in column {col}: {:?} vs {:?}",
                f64::from_bits(linux.times[k]),
                a.get(col).map(|x| f64::from_bits(*x)),
                b.get(col).map(|x| f64::from_bits(*x))
            );
        }
    }
    eprintln!(
        "{what}: {STEPS} steps, {} rows bit-identical to linux64 (fingerprint {:016x})",
        other.rows.len(),
        other.fingerprint()
    );
}

fn run_windows(platform: &str, gcc: &str, flags: &[&str]) {
    let guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let Loaded { plant, controller, linux } = &*guard;
    let exe = build_master(platform, gcc, flags);
    let args = loop_args(plant, controller, |s| {
        let dir = unzipped(s);
        let dll = dir.join("binaries").join(platform).join(format!("{}.dll", s.fmu.model_identifier));
        assert!(dll.is_file(), "the FMU has no {}", dll.display());
        let uri = format!("file:///Z:{}/resources", dir.display());
        vec![wine_path(&dll), s.fmu.guid.clone(), uri]
    });
    assert_bit_identical(&format!("{platform} master under Wine"), &wine(&exe, &args), linux);
}

/// The userland of `scripts/old-userland.sh`.
fn old_userland() -> PathBuf {
    let root = paths::target_dir().join("old-userland").join("bullseye");
    assert!(
        std::fs::read_to_string(root.join(".complete")).is_ok_and(|s| s.trim() == "bullseye"),
        "no finished older userland in {} (bash scripts/old-userland.sh makes it)",
        root.display()
    );
    root
}

/// The C library version of a userland, as its libc.so.6 prints it when run ("... release
/// version 2.31."), run inside it.
fn glibc_version(root: &Path) -> (u32, u32) {
    let out = chroot(root, &["/lib/x86_64-linux-gnu/libc.so.6".to_string()]);
    let text = String::from_utf8_lossy(&out.stdout);
    let v = text
        .split("release version ")
        .nth(1)
        .and_then(|r| r.split(|c: char| !(c.is_ascii_digit() || c == '.')).next())
        .unwrap_or_else(|| panic!("no glibc version in: {text}"));
    let mut it = v.split('.').map(|x| x.parse::<u32>().unwrap());
    (it.next().unwrap(), it.next().unwrap())
}

fn chroot(root: &Path, args: &[String]) -> std::process::Output {
    Command::new("chroot")
        .arg(root)
        .args(args)
        .env_clear()
        .env("PATH", "/usr/sbin:/usr/bin:/sbin:/bin")
        .output()
        .unwrap_or_else(|e| panic!("cannot run chroot (as root): {e}"))
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dest = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), &dest).unwrap();
        }
    }
}

/// The master for Linux, built with zig cc against glibc 2.17 (the libraries' baseline), so
/// that it runs in any userland the libraries are meant for.
fn build_linux_master() -> PathBuf {
    let src = paths::workspace_root().join("tests/c/fmi2_master.c");
    let dir = paths::target_dir().join("platforms").join("linux64");
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("fmi2_master");
    let python = paths::workspace_root().join(".venv/bin/python");
    let out = Command::new(&python)
        .args(["-m", "ziglang", "cc", "-target", "x86_64-linux-gnu.2.17"])
        .args(["-O2", "-std=c11", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(&exe)
        .arg(&src)
        .arg("-ldl")
        .env("ZIG_GLOBAL_CACHE_DIR", paths::target_dir().join("zig-cache"))
        .env("ZIG_LOCAL_CACHE_DIR", paths::target_dir().join("zig-cache"))
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run {} -m ziglang (bash scripts/setup.sh installs it): {e}", python.display())
        });
    assert!(out.status.success(), "zig cc failed:\n{}", String::from_utf8_lossy(&out.stderr));
    exe
}

#[test]
fn win64_closed_loop_under_wine_is_bit_identical_to_linux64() {
    run_windows("win64", "x86_64-w64-mingw32-gcc", &[]);
}

#[test]
fn win32_closed_loop_under_wine_is_bit_identical_to_linux64() {
    run_windows("win32", "i686-w64-mingw32-gcc", &["-msse2", "-mfpmath=sse"]);
}

#[test]
fn the_master_refuses_bad_arguments() {
    let _guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let exe = build_master("win64", "x86_64-w64-mingw32-gcc", &[]);
    assert_eq!(wine(&exe, &[]).status.code(), Some(2));
}

#[test]
fn linux64_closed_loop_in_an_older_userland_is_bit_identical() {
    let guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let Loaded { plant, controller, linux } = &*guard;
    let root = old_userland();
    // The precondition that makes the run mean something: the userland's C library is older
    // than the host's and than the GLIBC_2.34 the libraries needed before the baseline.
    let (major, minor) = glibc_version(&root);
    assert!((major, minor) < (2, 34), "the older userland has glibc {major}.{minor}");
    let work = root.join("work");
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).unwrap();
    std::fs::copy(build_linux_master(), work.join("fmi2_master")).unwrap();
    let args = loop_args(plant, controller, |s| {
        let id = &s.fmu.model_identifier;
        copy_dir(&unzipped(s), &work.join(id));
        let so = format!("/work/{id}/binaries/linux64/{id}.so");
        assert!(root.join(&so[1..]).is_file(), "the FMU has no {so}");
        vec![so, s.fmu.guid.clone(), format!("file:///work/{id}/resources")]
    });
    let mut argv = vec!["/work/fmi2_master".to_string()];
    argv.extend(args);
    assert_bit_identical(&format!("linux64 in Debian bullseye (glibc {major}.{minor})"), &chroot(&root, &argv), linux);
}
