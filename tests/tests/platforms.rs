//! The other platforms' libraries of the packaged FMUs, run: the Case 1 closed loop (start
//! values, 5 s at 1 ms) by a small C master (`tests/c/fmi2_master.c`) must end in the
//! same bits as the same loop run here on the `linux64` library through the C ABI
//! ([`closed_loop::run`]), at every recorded point:
//!
//! - `binaries/win64/*.dll` and `binaries/win32/*.dll`, the master built with Debian's
//!   mingw-w64 and run under Wine;
//! - `binaries/aarch64-linux/*.so`, the master built with Debian's `aarch64-linux-gnu-gcc`
//!   and run under qemu-user (`qemu-aarch64 -L <the cross gcc's sysroot>`);
//! - `binaries/linux64/*.so` in an older userland, Debian 11 "bullseye" (glibc 2.31; the
//!   libraries needed GLIBC_2.34 before the 2.17 baseline), debootstrapped by
//!   `scripts/old-userland.sh` into `<target>/old-userland/bullseye`; the master built
//!   with zig cc for glibc 2.17, run there with chroot (as root).
//!
//! The FMI 3.0 edition (`<target>/fmu/fmi3/*.fmu`, the same libraries) runs the same loop
//! through the FMI 3.0 functions and arrays (`tests/c/fmi3_master.c`: one value reference
//! per array, `fmi3GetFloat64`/`fmi3SetFloat64`/`fmi3DoStep`), and must give the bits of the
//! FMI 2.0 loop on `linux64` too: natively (`x86_64-linux`), under qemu-user
//! (`aarch64-linux`) and under Wine (`x86_64-windows`, `x86-windows`).
//!
//! The cross compilers, Wine, qemu-user and debootstrap are installed by
//! `scripts/setup.sh`, the userland is made by `scripts/old-userland.sh` (both called by
//! `scripts/test.sh`); a missing one fails these tests (no skip), and so does a missing FMI
//! 3.0 archive or function. The Wine prefix lives in `<target>/wine/prefix` (made once, kept
//! with the target directory).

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

/// The FMI 2.0 master's source name.
const FMI2_MASTER: &str = "fmi2_master";
/// The FMI 3.0 master's source name.
const FMI3_MASTER: &str = "fmi3_master";

/// Compiles the FMI 2.0 master for one platform with its mingw-w64 gcc.
fn build_master(platform: &str, gcc: &str, flags: &[&str]) -> PathBuf {
    build_windows_master(FMI2_MASTER, platform, gcc, flags)
}

/// Compiles `tests/c/<master>.c` for one platform with its mingw-w64 gcc (static: the .exe
/// needs no mingw DLL under Wine; SSE2 arithmetic on i686 as in the Rust code, not x87).
fn build_windows_master(master: &str, platform: &str, gcc: &str, flags: &[&str]) -> PathBuf {
    let src = paths::workspace_root().join(format!("tests/c/{master}.c"));
    let dir = paths::target_dir().join("platforms").join(platform);
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join(format!("{master}.exe"));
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
    build_linux_master_of(FMI2_MASTER)
}

/// `tests/c/<master>.c` for x86_64 Linux, built as [`build_linux_master`] builds the FMI 2.0 one.
fn build_linux_master_of(master: &str) -> PathBuf {
    let src = paths::workspace_root().join(format!("tests/c/{master}.c"));
    let dir = paths::target_dir().join("platforms").join("linux64");
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join(master);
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

// --- aarch64-linux under qemu-user ------------------------------------------------------

/// The cross gcc of `aarch64-linux` (Debian's gcc-aarch64-linux-gnu).
const AARCH64_GCC: &str = "aarch64-linux-gnu-gcc";

/// Compiles `tests/c/<master>.c` for aarch64 Linux with Debian's cross gcc, linked
/// dynamically against the cross glibc (`dlopen` needs the dynamic loader). Contraction of
/// `a * b + c` into fused multiply-adds, which GCC does on aarch64 outside the ISO modes, is
/// off, as in the Rust code.
fn build_aarch64_master(master: &str) -> PathBuf {
    let src = paths::workspace_root().join(format!("tests/c/{master}.c"));
    let dir = paths::target_dir().join("platforms").join("aarch64-linux");
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join(master);
    let out = Command::new(AARCH64_GCC)
        .args(["-O2", "-std=c11", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-o"])
        .arg(&exe)
        .arg(&src)
        .arg("-ldl")
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run {AARCH64_GCC} (bash scripts/setup.sh installs gcc-aarch64-linux-gnu): {e}")
        });
    assert!(out.status.success(), "{AARCH64_GCC} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    // The precondition that makes the run mean something: an AArch64 executable.
    let bytes = std::fs::read(&exe).unwrap();
    assert_eq!(u16::from_le_bytes([bytes[18], bytes[19]]), 183, "{} is not EM_AARCH64", exe.display());
    exe
}

/// qemu-user's aarch64 emulator on `PATH`: `qemu-aarch64` (Debian's qemu-user) or
/// `qemu-aarch64-static` (qemu-user-static), the two names `scripts/setup.sh` looks for.
fn qemu_aarch64() -> PathBuf {
    let path = std::env::var_os("PATH").unwrap_or_default();
    ["qemu-aarch64", "qemu-aarch64-static"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
        .find(|p| p.is_file())
        .expect("neither qemu-aarch64 nor qemu-aarch64-static on PATH (bash scripts/setup.sh installs qemu-user)")
}

/// The root of the aarch64 C library the cross gcc links against (Debian's
/// `/usr/aarch64-linux-gnu`), from the gcc itself: the folder above the `lib/` of its
/// `libc.so.6`. qemu-user runs the master with it as `-L` (the loader, libc, libgcc_s).
fn aarch64_sysroot() -> PathBuf {
    let out = Command::new(AARCH64_GCC)
        .arg("-print-file-name=libc.so.6")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {AARCH64_GCC}: {e}"));
    let libc = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    assert!(
        libc.is_absolute() && libc.is_file(),
        "{AARCH64_GCC} finds no libc.so.6 ({}): bash scripts/setup.sh installs libc6-dev-arm64-cross",
        libc.display()
    );
    let libc = libc.canonicalize().unwrap();
    let root = libc.parent().and_then(Path::parent).unwrap().to_path_buf();
    assert!(root.join("lib/ld-linux-aarch64.so.1").exists(), "no lib/ld-linux-aarch64.so.1 in {}", root.display());
    root
}

fn qemu(exe: &Path, args: &[String]) -> std::process::Output {
    let qemu = qemu_aarch64();
    Command::new(&qemu)
        .arg("-L")
        .arg(aarch64_sysroot())
        .arg(exe)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", qemu.display()))
}

#[test]
fn aarch64_linux_closed_loop_under_qemu_is_bit_identical_to_linux64() {
    let guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let Loaded { plant, controller, linux } = &*guard;
    let exe = build_aarch64_master(FMI2_MASTER);
    let args = loop_args(plant, controller, |s| {
        let dir = unzipped(s);
        let so = dir.join("binaries").join("aarch64-linux").join(format!("{}.so", s.fmu.model_identifier));
        assert!(so.is_file(), "the FMU has no {}", so.display());
        vec![so.display().to_string(), s.fmu.guid.clone(), s.fmu.resource_uri.clone()]
    });
    assert_bit_identical("aarch64-linux master under qemu-user", &qemu(&exe, &args), linux);
}

// --- FMI 3.0 ----------------------------------------------------------------------------

/// One variable of an FMI 3.0 model description: its type element (`Float64`, `Boolean`,
/// ...), value reference, causality and number of elements (the product of its
/// `<Dimension start>`s; 1 for a scalar).
struct Var3 {
    name: String,
    ty: String,
    vr: u32,
    causality: String,
    len: usize,
}

/// An FMI 3.0 archive unzipped into `<target>/platforms/fmi3/<ModelIdentifier>`.
struct Fmu3 {
    dir: PathBuf,
    model_identifier: String,
    token: String,
    vars: Vec<Var3>,
}

impl Fmu3 {
    fn var(&self, name: &str) -> &Var3 {
        self.vars.iter().find(|v| v.name == name).unwrap_or_else(|| {
            panic!("{}: no FMI 3.0 variable {name} in its modelDescription.xml", self.model_identifier)
        })
    }

    /// The library of one FMI 3.0 platform folder.
    fn library(&self, folder: &str, ext: &str) -> PathBuf {
        let lib = self.dir.join("binaries").join(folder).join(format!("{}.{ext}", self.model_identifier));
        assert!(lib.is_file(), "the FMI 3.0 FMU has no {}", lib.display());
        lib
    }
}

/// Unzips `<target>/fmu/fmi3/<model_identifier>.fmu` and reads its model description.
fn unzip_fmi3(model_identifier: &str) -> Fmu3 {
    let path = paths::fmu3_path(model_identifier);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| {
        panic!("{}: {e}; `cargo run --release -p packaging` writes the FMI 3.0 archives there", path.display())
    });
    let dir = paths::target_dir().join("platforms").join("fmi3").join(model_identifier);
    let _ = std::fs::remove_dir_all(&dir);
    zip::ZipArchive::new(file)
        .and_then(|mut z| z.extract(&dir))
        .unwrap_or_else(|e| panic!("unzip {}: {e}", path.display()));
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let root = doc.root_element();
    let version = root.attribute("fmiVersion").unwrap_or("");
    assert!(version.starts_with("3."), "{}: fmiVersion {version:?}", path.display());
    let token = root.attribute("instantiationToken").expect("instantiationToken").to_string();
    let cs = root.children().find(|n| n.has_tag_name("CoSimulation")).expect("a <CoSimulation> element");
    assert_eq!(cs.attribute("modelIdentifier"), Some(model_identifier));
    let list = root.children().find(|n| n.has_tag_name("ModelVariables")).expect("<ModelVariables>");
    let vars = list
        .children()
        .filter(|n| n.is_element())
        .map(|v| {
            let name = v.attribute("name").expect("name").to_string();
            let len = v.children().filter(|d| d.has_tag_name("Dimension")).fold(1, |n, d| {
                let start = d.attribute("start").unwrap_or_else(|| {
                    panic!("{name}: a <Dimension> without start (a structural parameter): not handled here")
                });
                n * start.parse::<usize>().unwrap()
            });
            Var3 {
                ty: v.tag_name().name().to_string(),
                vr: v.attribute("valueReference").expect("valueReference").parse().unwrap(),
                causality: v.attribute("causality").unwrap_or("local").to_string(),
                len,
                name,
            }
        })
        .collect();
    Fmu3 { dir, model_identifier: model_identifier.to_string(), token, vars }
}

/// Both FMI 3.0 archives unzipped once per test process.
fn fmi3_pair() -> &'static (Fmu3, Fmu3) {
    static P: OnceLock<(Fmu3, Fmu3)> = OnceLock::new();
    P.get_or_init(|| (unzip_fmi3(paths::PLANT_ID), unzip_fmi3(paths::CONTROLLER_ID)))
}

/// The FMI 3.0 variables of FMI 2.0 scalars `names` (`q[1]`..`q[4]` are the array `q`), in
/// their order, as the master's `VR:N,...` list: the elements of each array in order and
/// complete, of type `ty`, the array's value reference that of its first element in FMI
/// 2.0 (the rule of `fmu_runtime::vars::variables3`).
fn vars3(fmu: &Fmu3, side: &Side, names: &[String], ty: &str) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < names.len() {
        let element = fmu_runtime::vars::array_element(&names[i]);
        let base = element.as_ref().map_or_else(|| names[i].clone(), |(b, _)| b.clone());
        let v = fmu.var(&base);
        assert_eq!(v.ty, ty, "{}: {base}", fmu.model_identifier);
        let elements: Vec<String> = match element {
            Some((_, 1)) => (1..=v.len).map(|k| format!("{base}[{k}]")).collect(),
            Some(_) => panic!("{}: {} starts within the array {base}", fmu.model_identifier, names[i]),
            None => vec![base.clone()],
        };
        assert_eq!(
            names.get(i..i + v.len),
            Some(&elements[..]),
            "{}: the FMI 2.0 list does not hold the whole FMI 3.0 array {base}",
            fmu.model_identifier
        );
        assert_eq!(v.vr, side.md.vr(&names[i]), "{}: the value reference of {base}", fmu.model_identifier);
        out.push(format!("{}:{}", v.vr, v.len));
        i += v.len;
    }
    out.join(",")
}

/// The FMI 2.0 names of `s`'s outputs of type `ty`, in document order (the order of
/// [`closed_loop`]'s recording).
fn output_names(s: &Side, ty: fmu_host::md::Type) -> Vec<String> {
    s.md.vars.iter().filter(|v| v.causality == "output" && v.ty == ty).map(|v| v.name.clone()).collect()
}

/// The FMI 3.0 master's arguments after the three of each FMU (library, token, resource
/// folder), for the same loop as [`loop_args`], and the check that the FMI 3.0 edition has
/// the outputs of the FMI 2.0 one.
fn fmi3_loop_args(plant: &Side, controller: &Side, side_args: impl Fn(&Fmu3) -> Vec<String>) -> Vec<String> {
    use fmu_host::md::Type;
    let (p3, c3) = fmi3_pair();
    let names_pc = closed_loop::plant_to_controller();
    let names_cp = closed_loop::controller_to_plant();
    for (fmu, side) in [(p3, plant), (c3, controller)] {
        for (ty, ty3) in [(Type::Real, "Float64"), (Type::Boolean, "Boolean")] {
            let n2 = output_names(side, ty).len();
            let n3: usize = fmu.vars.iter().filter(|v| v.causality == "output" && v.ty == ty3).map(|v| v.len).sum();
            assert_eq!(n3, n2, "{}: {ty3} output values in FMI 3.0 vs {ty:?} outputs in FMI 2.0", fmu.model_identifier);
        }
    }
    let mut args = side_args(p3);
    args.extend(side_args(c3));
    args.extend([STEPS.to_string(), format!("{:016x}", H.to_bits()), RECORD_EVERY.to_string()]);
    args.extend([
        vars3(p3, plant, &names_pc, "Float64"),
        vars3(c3, controller, &names_pc, "Float64"),
        vars3(c3, controller, &names_cp, "Float64"),
        vars3(p3, plant, &names_cp, "Float64"),
        vars3(p3, plant, &output_names(plant, Type::Real), "Float64"),
        vars3(c3, controller, &output_names(controller, Type::Real), "Float64"),
        vars3(c3, controller, &output_names(controller, Type::Boolean), "Boolean"),
    ]);
    args
}

/// A native path with the trailing separator FMI 3.0's `resourcePath` has.
fn resource_path(fmu: &Fmu3) -> String {
    format!("{}/", fmu.dir.join("resources").display())
}

#[test]
fn x86_64_linux_fmi3_closed_loop_is_bit_identical_to_fmi2_linux64() {
    let guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let Loaded { plant, controller, linux } = &*guard;
    let exe = build_linux_master_of(FMI3_MASTER);
    let args = fmi3_loop_args(plant, controller, |f| {
        vec![f.library("x86_64-linux", "so").display().to_string(), f.token.clone(), resource_path(f)]
    });
    let out = Command::new(&exe).args(&args).output().unwrap();
    assert_bit_identical("FMI 3.0 x86_64-linux (native)", &out, linux);
}

#[test]
fn aarch64_linux_fmi3_closed_loop_under_qemu_is_bit_identical_to_fmi2_linux64() {
    let guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let Loaded { plant, controller, linux } = &*guard;
    let exe = build_aarch64_master(FMI3_MASTER);
    let args = fmi3_loop_args(plant, controller, |f| {
        vec![f.library("aarch64-linux", "so").display().to_string(), f.token.clone(), resource_path(f)]
    });
    assert_bit_identical("FMI 3.0 aarch64-linux under qemu-user", &qemu(&exe, &args), linux);
}

fn run_windows_fmi3(platform: &str, folder: &str, gcc: &str, flags: &[&str]) {
    let guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let Loaded { plant, controller, linux } = &*guard;
    let exe = build_windows_master(FMI3_MASTER, platform, gcc, flags);
    let args = fmi3_loop_args(plant, controller, |f| {
        let res = format!("{}\\", wine_path(&f.dir.join("resources")));
        vec![wine_path(&f.library(folder, "dll")), f.token.clone(), res]
    });
    assert_bit_identical(&format!("FMI 3.0 {folder} under Wine"), &wine(&exe, &args), linux);
}

#[test]
fn x86_64_windows_fmi3_closed_loop_under_wine_is_bit_identical_to_fmi2_linux64() {
    run_windows_fmi3("win64", "x86_64-windows", "x86_64-w64-mingw32-gcc", &[]);
}

#[test]
fn x86_windows_fmi3_closed_loop_under_wine_is_bit_identical_to_fmi2_linux64() {
    run_windows_fmi3("win32", "x86-windows", "i686-w64-mingw32-gcc", &["-msse2", "-mfpmath=sse"]);
}

/// The FMI 3.0 master (built for x86_64 Linux, for aarch64 under qemu) refuses a wrong
/// number of arguments and a malformed variable list before it loads anything.
#[test]
fn the_fmi3_master_refuses_bad_arguments() {
    // The lock: the FMI 3.0 loops build the same executables.
    let _guard = loaded().lock().unwrap_or_else(|e| e.into_inner());
    let exe = build_linux_master_of(FMI3_MASTER);
    assert_eq!(Command::new(&exe).output().unwrap().status.code(), Some(2));
    let mut args: Vec<String> =
        ["lib", "token", "res", "lib", "token", "res", "1", "3f50624dd2f1a9fc", "1"].map(String::from).to_vec();
    args.extend(["1:4", "1:x", "2", "2", "1", "1", "1"].map(String::from));
    let out = Command::new(&exe).args(&args).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad element count"), "{out:?}");
    let arm = build_aarch64_master(FMI3_MASTER);
    assert_eq!(qemu(&arm, &[]).status.code(), Some(2));
}
