//! The libraries of every platform in the packaged `.fmu`s (`target/fmu/`, written by
//! `cargo run --release -p packaging` before the tests run): each folder is there, each
//! library is of its platform's format and architecture, exports the `fmi2*` and the FMI
//! 3.0 functions and nothing else, imports only system libraries, needs no glibc above
//! 2.17 (linux64, aarch64-linux), has the relative install name and a valid ad-hoc
//! signature on the arm64 slice (darwin64), and holds no path of the building machine;
//! the FMI 3.0 archives (`target/fmu/fmi3/`) hold the same libraries under the FMI 3.0
//! folder names. The checks themselves are tested on broken inputs below.

use packaging::inspect::{self, CS_ADHOC};
use packaging::{Workspace, fmu_specs, platforms};

fn unzip(bytes: &[u8]) -> Files {
    packaging::zipfile::read_entries(bytes).unwrap()
}

/// The files of one archive: `(name, bytes)`.
type Files = Vec<(String, Vec<u8>)>;

/// `(spec, files of its .fmu)` for every packaged FMU.
fn packaged() -> Vec<(packaging::FmuSpec, Files)> {
    packaged_in(&Workspace::locate().unwrap().fmu_dir())
}

/// `(spec, files of its FMI 3.0 .fmu)` for every packaged FMU, from `<target>/fmu/fmi3/`.
fn packaged3() -> Vec<(packaging::FmuSpec, Files)> {
    packaged_in(&Workspace::locate().unwrap().fmu_dir().join("fmi3"))
}

fn packaged_in(dir: &std::path::Path) -> Vec<(packaging::FmuSpec, Files)> {
    fmu_specs()
        .into_iter()
        .map(|s| {
            let path = dir.join(format!("{}.fmu", s.model_identifier));
            let bytes = std::fs::read(&path).unwrap_or_else(|e| {
                panic!("{}: {e}; package first with `cargo run --release -p packaging`", path.display())
            });
            (s, unzip(&bytes))
        })
        .collect()
}

fn library<'a>(files: &'a [(String, Vec<u8>)], spec: &packaging::FmuSpec, folder: &str, ext: &str) -> &'a [u8] {
    let name = format!("binaries/{folder}/{}.{ext}", spec.model_identifier);
    &files.iter().find(|f| f.0 == name).unwrap_or_else(|| panic!("no {name} in {}.fmu", spec.model_identifier)).1
}

#[test]
fn every_platform_is_in_every_fmu_and_passes_its_checks() {
    let ws = Workspace::locate().unwrap();
    let needles = packaging::build_machine_paths(&ws);
    let needles: Vec<&str> = needles.iter().map(String::as_str).collect();
    for (spec, files) in packaged() {
        let folders: Vec<&str> = files.iter().filter_map(|f| f.0.strip_prefix("binaries/")).collect();
        assert_eq!(
            folders.len(),
            platforms::ALL.iter().map(|p| p.folders.len()).sum::<usize>(),
            "{}: {folders:?}",
            spec.model_identifier
        );
        for p in platforms::ALL {
            for folder in p.folders {
                let lib = library(&files, &spec, folder, p.ext);
                let bin = inspect::check(p.name, lib, &spec).unwrap_or_else(|e| panic!("{folder}: {e}"));
                assert!(
                    inspect::build_paths_in(lib, &needles).is_empty(),
                    "{folder}: holds {:?}",
                    inspect::build_paths_in(lib, &needles)
                );
                for s in &bin.slices {
                    let fmi2 = s.exports.iter().filter(|e| e.starts_with("fmi2")).count();
                    assert_eq!(fmi2, 44, "{folder} {}: the 44 fmi2 functions", s.arch);
                    let fmi3 = s.exports.iter().filter(|e| e.starts_with("fmi3")).count();
                    assert_eq!(fmi3, 75, "{folder} {}: the 75 functions of fmi3Functions.h", s.arch);
                    let others: Vec<&String> =
                        s.exports.iter().filter(|e| !e.starts_with("fmi2") && !e.starts_with("fmi3")).collect();
                    assert!(
                        others.iter().all(|e| p.name == "darwin64" && inspect::macho_tolerated_export(e)),
                        "{folder} {}: {others:?}",
                        s.arch
                    );
                    eprintln!("{}: {folder} {} {}: imports {:?}", spec.model_identifier, s.format, s.arch, s.imports);
                }
            }
        }
        // aarch64-darwin holds the same universal library as darwin64.
        assert_eq!(library(&files, &spec, "darwin64", "dylib"), library(&files, &spec, "aarch64-darwin", "dylib"));
    }
}

/// The FMI 3.0 archive of each FMU holds, in every FMI 3.0 folder of every platform
/// (`x86_64-linux`, `aarch64-linux`, `x86_64-windows`, `x86-windows`, `x86_64-darwin`,
/// `aarch64-darwin`), the very library of the FMI 2.0 archive (one library serves both
/// editions), and no other folder.
#[test]
fn every_platform_is_in_every_fmi3_fmu_with_the_fmi2_library() {
    let fmi2 = packaged();
    for (spec, files) in packaged3() {
        let (_, files2) = fmi2.iter().find(|(s, _)| s.model_identifier == spec.model_identifier).unwrap();
        let mut folders: Vec<&str> = files.iter().filter_map(|f| f.0.strip_prefix("binaries/")).collect();
        folders.sort_unstable();
        let mut want: Vec<String> = platforms::ALL
            .iter()
            .flat_map(|p| p.fmi3_folders.iter().map(|f| format!("{f}/{}.{}", spec.model_identifier, p.ext)))
            .collect();
        want.sort_unstable();
        assert_eq!(folders, want, "{}: the binaries of the FMI 3.0 archive", spec.model_identifier);
        for p in platforms::ALL {
            for folder in p.fmi3_folders {
                let lib = library(&files, &spec, folder, p.ext);
                assert!(lib == library(files2, &spec, p.folders[0], p.ext), "{folder}: not the {} library", p.name);
            }
        }
        eprintln!("{}: FMI 3.0 archive, {} platform folders", spec.model_identifier, want.len());
    }
}

#[test]
fn the_platform_details_are_as_documented() {
    for (spec, files) in packaged() {
        for (folder, arch, loader) in
            [("linux64", "x86_64", "ld-linux-x86-64.so.2"), ("aarch64-linux", "arm64", "ld-linux-aarch64.so.1")]
        {
            let linux = inspect::inspect(library(&files, &spec, folder, "so")).unwrap();
            let s = &linux.slices[0];
            assert_eq!((s.format.as_str(), s.arch.as_str()), ("elf64", arch), "{folder}");
            let v = s.max_glibc.unwrap();
            assert!(v <= inspect::GLIBC_BASELINE, "{folder}: {v:?}");
            assert!(s.imports.iter().any(|i| i == "libc.so.6"), "{folder}: {:?}", s.imports);
            assert!(
                s.imports.iter().all(|i| !i.starts_with("ld-linux") || i == loader),
                "{folder}: another architecture's loader in {:?}",
                s.imports
            );
            eprintln!("{}: {folder} needs at most GLIBC_{}.{}, needs {:?}", spec.model_identifier, v.0, v.1, s.imports);
        }
        // The ELF machine field itself: EM_X86_64 (62) and EM_AARCH64 (183), little-endian.
        for (folder, machine) in [("linux64", 62u16), ("aarch64-linux", 183)] {
            let lib = library(&files, &spec, folder, "so");
            assert_eq!(&lib[..4], b"\x7fELF");
            assert_eq!((lib[4], lib[5]), (2, 1), "{folder}: ELFCLASS64, ELFDATA2LSB");
            assert_eq!(u16::from_le_bytes([lib[18], lib[19]]), machine, "{folder}: e_machine");
        }
        for folder in ["win64", "win32"] {
            let win = inspect::inspect(library(&files, &spec, folder, "dll")).unwrap();
            assert!(win.slices[0].exports.iter().any(|e| e == "fmi2DoStep"), "plain cdecl names");
            assert!(win.slices[0].imports.iter().any(|i| i.eq_ignore_ascii_case("kernel32.dll")));
        }
        let mac = inspect::inspect(library(&files, &spec, "darwin64", "dylib")).unwrap();
        assert!(mac.universal);
        let arm = mac.slices.iter().find(|s| s.arch == "arm64").unwrap();
        let sig = arm.signature.as_ref().expect("arm64 signature");
        assert!(sig.flags & CS_ADHOC != 0 && sig.pages > 0, "{sig:?}");
        for s in &mac.slices {
            assert_eq!(s.install_name.as_deref(), Some(format!("@rpath/{}.dylib", spec.model_identifier).as_str()));
            // Regression: zig linked for its newest macOS (minos 15.0) until the
            // deployment target was set; Rust's minimum of each architecture is required.
            let want = if s.arch == "arm64" { (11, 0) } else { (10, 12) };
            assert_eq!(s.macos_min, Some(want), "{} slice", s.arch);
        }
        eprintln!("{}: arm64 signature {sig:?}", spec.model_identifier);
    }
}

/// The signature check fails when one byte of the signed code changes (the check hashes
/// the pages itself), and when the CodeDirectory does not cover the whole code.
#[test]
fn a_changed_byte_voids_the_arm64_signature() {
    let (spec, files) = packaged().remove(0);
    let fat = library(&files, &spec, "darwin64", "dylib").to_vec();
    let parsed = object::read::macho::MachOFatFile32::parse(&*fat).unwrap();
    use object::read::macho::FatArch;
    let arm = parsed.arches().iter().find(|a| a.architecture() == object::Architecture::Aarch64).unwrap();
    let (off, size) = (arm.offset() as usize, arm.size() as usize);
    let slice = fat[off..off + size].to_vec();
    // Find LC_CODE_SIGNATURE (0x1d) by walking the load commands.
    let ncmds = u32::from_le_bytes(slice[16..20].try_into().unwrap()) as usize;
    let mut at = 32;
    let mut sig = None;
    for _ in 0..ncmds {
        let cmd = u32::from_le_bytes(slice[at..at + 4].try_into().unwrap());
        let size = u32::from_le_bytes(slice[at + 4..at + 8].try_into().unwrap()) as usize;
        if cmd == 0x1d {
            let dataoff = u32::from_le_bytes(slice[at + 8..at + 12].try_into().unwrap()) as usize;
            let datasize = u32::from_le_bytes(slice[at + 12..at + 16].try_into().unwrap()) as usize;
            sig = Some((dataoff, datasize));
        }
        at += size;
    }
    let (dataoff, datasize) = sig.expect("LC_CODE_SIGNATURE");
    assert!(inspect::verify_code_signature(&slice, dataoff, datasize).is_ok());
    let mut broken = slice.clone();
    broken[dataoff / 2] ^= 1;
    let err = inspect::verify_code_signature(&broken, dataoff, datasize).unwrap_err();
    assert!(err.contains("does not match its hash"), "{err}");
    // A signature that claims to start later than it does leaves code unhashed.
    assert!(inspect::verify_code_signature(&slice, dataoff + 16, datasize - 16).is_err());
    // The same edit in the universal file fails the whole check.
    let mut fat_broken = fat.clone();
    fat_broken[off + dataoff / 2] ^= 1;
    assert!(inspect::check("darwin64", &fat_broken, &spec).is_err());
}

#[test]
fn the_checks_refuse_the_wrong_platform_and_foreign_imports() {
    let (spec, files) = packaged().remove(0);
    let win64 = library(&files, &spec, "win64", "dll");
    let linux = library(&files, &spec, "linux64", "so");
    let arm = library(&files, &spec, "aarch64-linux", "so");
    assert!(inspect::check("win32", win64, &spec).is_err(), "PE32+ is not win32");
    assert!(inspect::check("darwin64", linux, &spec).is_err());
    assert!(inspect::check("linux64", win64, &spec).is_err());
    let err = inspect::check("aarch64-linux", linux, &spec).unwrap_err();
    assert!(err.contains(r#"[("elf64", "x86_64")]"#), "{err}");
    let err = inspect::check("linux64", arm, &spec).unwrap_err();
    assert!(err.contains(r#"[("elf64", "arm64")]"#), "{err}");
    // A big-endian ELF (aarch64_be has EM_AARCH64 too) is refused: the data byte flipped.
    let mut be = arm.to_vec();
    be[5] = 2;
    assert!(inspect::check("aarch64-linux", &be, &spec).is_err());
    assert!(inspect::linux_allowed_needed("arm64", "ld-linux-aarch64.so.1"));
    assert!(!inspect::linux_allowed_needed("arm64", "ld-linux-x86-64.so.2"));
    assert!(!inspect::linux_allowed_needed("x86_64", "ld-linux-aarch64.so.1"));
    assert!(inspect::linux_allowed_needed("x86_64", "libgcc_s.so.1"));
    assert!(!inspect::linux_allowed_needed("arm64", "libstdc++.so.6"));
    for bad in ["libgcc_s_dw2-1.dll", "libwinpthread-1.dll", "vcruntime140.dll", "libstdc++-6.dll"] {
        assert!(!inspect::allowed_import(bad), "{bad}");
    }
    for good in ["KERNEL32.dll", "msvcrt.dll", "api-ms-win-core-synch-l1-2-0.dll", "ntdll.dll"] {
        assert!(inspect::allowed_import(good), "{good}");
    }
    assert_eq!(inspect::parse_glibc_version("GLIBC_2.2.5"), Some((2, 2)));
    assert_eq!(inspect::parse_glibc_version("GLIBC_2.34"), Some((2, 34)));
    assert!(Some((2, 18)) > Some(inspect::GLIBC_BASELINE));
    assert_eq!(inspect::parse_glibc_version("GCC_3.0"), None);
    assert!(inspect::macho_tolerated_export("_RNvNtCsfnXDAeJPNdo_3std9panicking11EMPTY_PANIC"));
    assert!(!inspect::macho_tolerated_export("_ZN11fmu_runtime3ffi7opt_str17h44c89964bede0913E"));
    assert!(!inspect::macho_tolerated_export("stray_helper"));
}

#[test]
fn the_rust_targets_are_the_ones_setup_installs() {
    let ws = Workspace::locate().unwrap();
    let setup = std::fs::read_to_string(ws.root.join("scripts/setup.sh")).unwrap();
    let line = setup.lines().find(|l| l.starts_with("rust_targets=")).expect("rust_targets= in setup.sh");
    let mut listed: Vec<&str> = line.trim_start_matches("rust_targets=").trim_matches('"').split_whitespace().collect();
    let mut want: Vec<&str> =
        platforms::rust_targets().into_iter().filter(|t| *t != "x86_64-unknown-linux-gnu").collect();
    listed.sort();
    want.sort();
    assert_eq!(listed, want);
}

/// The multi-platform archive writer gives the same bytes as the single-platform one for
/// one platform, and the same bytes twice.
#[test]
fn one_platform_archive_is_the_single_platform_archive() {
    use packaging::archive;
    use packaging::reference::Extras;
    let spec = fmu_specs()[0];
    let lib = b"\x7fELF not really a library".to_vec();
    let old = archive::fmu_archive_with(&spec, "linux64", "so", lib.clone(), &Extras::default()).unwrap();
    let new = || {
        let e = archive::fmu_entries_for(&spec, &[("linux64", "so", lib.clone())], &["linux64"], &Extras::default());
        archive::zip_deterministic(e.unwrap()).unwrap()
    };
    assert_eq!(old, new());
    assert_eq!(new(), new());
}

/// `llvm-lipo -create` of the two slices of the packaged universal dylib gives the
/// packaged bytes again: the merge is deterministic and leaves the slices (and so the
/// arm64 signature) untouched.
#[test]
fn lipo_of_the_slices_gives_the_same_universal_dylib() {
    use object::read::macho::FatArch;
    let (spec, files) = packaged().remove(0);
    let fat = library(&files, &spec, "darwin64", "dylib").to_vec();
    let parsed = object::read::macho::MachOFatFile32::parse(&*fat).unwrap();
    let dir = std::env::temp_dir().join(format!("packaging-lipo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut slices = Vec::new();
    for (i, a) in parsed.arches().iter().enumerate() {
        let p = dir.join(format!("slice{i}.dylib"));
        std::fs::write(&p, a.data(&*fat).unwrap()).unwrap();
        slices.push(p);
    }
    let out = dir.join("fat.dylib");
    let status = std::process::Command::new(platforms::find_lipo().unwrap())
        .arg("-create")
        .args(&slices)
        .arg("-output")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    assert!(std::fs::read(&out).unwrap() == fat, "lipo gave other bytes");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The shell functions between `# decisions:` and `# end of decisions` of a script.
fn decisions_of(script: &str) -> String {
    let ws = Workspace::locate().unwrap();
    let text = std::fs::read_to_string(ws.root.join(script)).unwrap();
    let start = text.find("# decisions:\n").expect("decisions marker");
    let end = text.find("# end of decisions\n").expect("end marker");
    text[start..end].to_owned()
}

/// The "is it installed?" decisions of `scripts/setup.sh`, run on a fake `PATH` and with a
/// fake `rustup`, against a machine that lacks what they look for.
#[test]
fn setup_decisions_see_what_is_missing() {
    let functions = &decisions_of("scripts/setup.sh");
    let dir = std::env::temp_dir().join(format!("packaging-setup-{}", std::process::id()));
    let (with, without) = (dir.join("with"), dir.join("without"));
    std::fs::create_dir_all(&with).unwrap();
    std::fs::create_dir_all(&without).unwrap();
    let fake = with.join("llvm-lipo-17");
    std::fs::write(&fake, "#!/bin/sh\n").unwrap();
    std::process::Command::new("chmod").arg("+x").arg(&fake).status().unwrap();
    let run = |script: &str| {
        let out = std::process::Command::new("bash")
            .arg("-c")
            .arg(format!("{functions}\n{script}"))
            .env("WITH", &with)
            .env("WITHOUT", &without)
            .output()
            .unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stdout).trim().to_owned())
    };
    assert_eq!(run("PATH=$WITH find_lipo"), (Some(0), fake.display().to_string()));
    assert_eq!(run("PATH=$WITHOUT find_lipo").0, Some(1));
    let (code, out) = run("rustup() { echo x86_64-pc-windows-gnu; }; missing_rust_targets");
    assert_eq!(
        (code, out.as_str()),
        (Some(0), "aarch64-unknown-linux-gnu\ni686-pc-windows-gnu\nx86_64-apple-darwin\naarch64-apple-darwin")
    );
    let (_, out) = run(
        "rustup() { printf '%s\\n' x86_64-unknown-linux-gnu aarch64-unknown-linux-gnu; }; missing_rust_targets | wc -l",
    );
    assert_eq!(out, "4", "aarch64-unknown-linux-gnu installed");
    let (_, out) = run("rustup() { return 1; }; missing_rust_targets | wc -l");
    assert_eq!(out, "5", "no rustup answer: every target is missing");
    let (_, out) = run("missing_debs no-such-package-xyz no-such-package-xyz:i386");
    assert_eq!(out, "no-such-package-xyz\nno-such-package-xyz:i386");
    // The aarch64-linux tools: a machine without any (no command on PATH, dpkg-query knows
    // no package), one with all (fakes on PATH, dpkg-query says installed), one with only
    // qemu-user-static's emulator name.
    let fake_cmd = |dir: &std::path::Path, name: &str, body: &str| {
        let f = dir.join(name);
        std::fs::write(&f, format!("#!/bin/sh\n{body}\n")).unwrap();
        std::process::Command::new("chmod").arg("+x").arg(&f).status().unwrap();
        f
    };
    let with_static = dir.join("with-static");
    std::fs::create_dir_all(&with_static).unwrap();
    // `dpkg-query` answering "installed" for any package, and one that knows none (exit 1,
    // no output, as for a package never installed); with-static has no dpkg-query at all.
    fake_cmd(&with, "dpkg-query", "printf 'install ok installed'");
    fake_cmd(&without, "dpkg-query", "exit 1");
    let qemu = fake_cmd(&with, "qemu-aarch64", "");
    let qemu_static = fake_cmd(&with_static, "qemu-aarch64-static", "");
    fake_cmd(&with, "aarch64-linux-gnu-gcc", "");
    assert_eq!(run("PATH=$WITH find_qemu_aarch64"), (Some(0), qemu.display().to_string()));
    let with_static_run = |script: &str| run(&format!("PATH={}; {script}", with_static.display()));
    assert_eq!(with_static_run("find_qemu_aarch64"), (Some(0), qemu_static.display().to_string()));
    assert_eq!(run("PATH=$WITHOUT find_qemu_aarch64").0, Some(1));
    assert_eq!(
        run("PATH=$WITHOUT; missing_aarch64_debs"),
        (Some(0), "gcc-aarch64-linux-gnu\nqemu-user\nlibc6-dev-arm64-cross".to_owned()),
        "a machine without the aarch64 tools"
    );
    assert_eq!(run("PATH=$WITH; missing_aarch64_debs"), (Some(0), String::new()), "a machine with them");
    assert_eq!(
        with_static_run("missing_aarch64_debs").1,
        "gcc-aarch64-linux-gnu\nlibc6-dev-arm64-cross",
        "qemu-aarch64-static serves as the emulator"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The "is it made?" decision of `scripts/old-userland.sh`, on fake folders: an empty one,
/// one that debootstrap left half done (no stamp), one stamped for another release, and a
/// finished one.
#[test]
fn old_userland_decision_sees_an_unfinished_folder() {
    let functions = &decisions_of("scripts/old-userland.sh");
    let dir = std::env::temp_dir().join(format!("packaging-userland-{}", std::process::id()));
    let make = |name: &str, stamp: Option<&str>, sh: bool| {
        let d = dir.join(name);
        std::fs::create_dir_all(d.join("bin")).unwrap();
        if let Some(s) = stamp {
            std::fs::write(d.join(".complete"), format!("{s}\n")).unwrap();
        }
        if sh {
            let f = d.join("bin/sh");
            std::fs::write(&f, "#!/bin/sh\n").unwrap();
            std::process::Command::new("chmod").arg("+x").arg(&f).status().unwrap();
        }
        d
    };
    let complete = |d: &std::path::Path| {
        std::process::Command::new("bash")
            .arg("-c")
            .arg(format!("{functions}\nuserland_complete \"$D\" bullseye"))
            .env("D", d)
            .status()
            .unwrap()
            .success()
    };
    assert!(!complete(&dir.join("missing")), "no folder");
    assert!(!complete(&make("empty", None, false)), "an empty folder");
    assert!(!complete(&make("half", None, true)), "debootstrap stopped before the stamp");
    assert!(!complete(&make("other", Some("buster"), true)), "another release");
    assert!(!complete(&make("nosh", Some("bullseye"), false)), "a stamp but no shell");
    assert!(complete(&make("done", Some("bullseye"), true)), "a finished userland");
    std::fs::remove_dir_all(&dir).unwrap();
}
