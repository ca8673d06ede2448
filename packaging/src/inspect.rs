//! What a built library is, read from its bytes with the `object` crate (no tool of the
//! target platform needed), and the rules each platform's library must follow:
//!
//! - the file format and architecture of the platform (ELF x86-64, ELF AArch64, PE32+
//!   x86-64, PE32 i386, a universal Mach-O with exactly an x86_64 and an arm64 slice);
//! - the exports: every `fmi2*` and every `fmi3*` function and nothing else
//!   ([`crate::symbols`]), on 32-bit Windows with their plain cdecl names (`fmi2DoStep`,
//!   not `_fmi2DoStep@24`);
//! - the imports: system libraries only ([`allowed_import`], [`linux_allowed_needed`]);
//! - linux64 and aarch64-linux: no `GLIBC_` symbol version above 2.17;
//! - darwin64: the install name `@rpath/<ModelIdentifier>.dylib`, and a valid ad-hoc code
//!   signature on the arm64 slice (arm64 macOS loads nothing else), checked by hashing
//!   every page up to the CodeDirectory's `codeLimit` ([`verify_code_signature`]);
//! - reproducibility ([`check_reproducible`]): no field that differs between two builds of
//!   the same commit (PE: no link time, no debug directory, the import directory in the
//!   order that does not depend on the build path; Mach-O: an `LC_UUID` that is the hash of
//!   the slice's own bytes).

use crate::spec::FmuSpec;
use crate::symbols;
use object::read::elf::ElfFile64;
use object::read::macho::{FatArch, MachOFatFile32, MachOFile64};
use object::{Endianness, Object};
use sha2::{Digest, Sha256};

/// The glibc baseline of `linux64` and `aarch64-linux`: no symbol version above it.
pub const GLIBC_BASELINE: (u32, u32) = (2, 17);

/// What a library imports: the one system library of macOS.
pub const MACOS_LIBSYSTEM: &str = "/usr/lib/libSystem.B.dylib";

/// The shared libraries a Linux library may need, whatever its architecture: glibc's and
/// the GCC runtime every Linux has (Rust's std links libgcc_s for unwinding).
pub const LINUX_ALLOWED_NEEDED: &[&str] =
    &["libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0", "librt.so.1", "libgcc_s.so.1"];

/// glibc's dynamic loader of an ELF architecture (as [`Slice::arch`] names it), which a
/// library may also need: `ld-linux-x86-64.so.2`, `ld-linux-aarch64.so.1`.
pub fn linux_loader(arch: &str) -> Option<&'static str> {
    match arch {
        "x86_64" => Some("ld-linux-x86-64.so.2"),
        "arm64" => Some("ld-linux-aarch64.so.1"),
        _ => None,
    }
}

/// Whether a Linux library of `arch` may need `needed`: [`LINUX_ALLOWED_NEEDED`] or the
/// loader of its own architecture ([`linux_loader`]; not another architecture's).
pub fn linux_allowed_needed(arch: &str, needed: &str) -> bool {
    LINUX_ALLOWED_NEEDED.contains(&needed) || linux_loader(arch) == Some(needed)
}

/// The DLLs a Windows library may import (compared case-insensitively): exactly those the
/// rustc 1.95 windows-gnu builds import, on x86_64 and i686 alike (mingw-w64's libgcc_eh
/// and winpthread are linked statically: no `libgcc_s_*.dll`, no `libwinpthread-1.dll`).
///
/// - `kernel32.dll`: the Win32 base API (Rust's std: threads, TLS, heap, `GetProcAddress`);
/// - `msvcrt.dll`: the C runtime of the windows-gnu targets (memcpy, malloc, ...), part of
///   every Windows;
/// - `ntdll.dll`: `NtWriteFile`/`RtlNtStatusToDosError`, used by Rust's std for its
///   standard streams and error codes;
/// - `api-ms-win-core-synch-l1-2-0.dll`: the API set (Windows 8 and later) of
///   `WaitOnAddress`/`WakeByAddress*`, behind Rust's `Mutex`, `Once` and thread parking.
///
/// Anything else (e.g. `ws2_32`, `userenv`, `bcrypt`, which std imports only when its
/// networking, home-directory or random-seed code is linked) fails the check until it is
/// looked at and added here with its reason.
pub const WINDOWS_ALLOWED_DLLS: &[&str] =
    &["kernel32.dll", "msvcrt.dll", "ntdll.dll", "api-ms-win-core-synch-l1-2-0.dll"];

/// Whether a Windows library may import `dll` (case-insensitive).
pub fn allowed_import(dll: &str) -> bool {
    WINDOWS_ALLOWED_DLLS.contains(&dll.to_ascii_lowercase().as_str())
}

/// Names a darwin64 slice exports beyond the `fmi2*` functions, tolerated: zig 0.17's
/// Mach-O linker (cargo-zigbuild) ignores rustc's `-exported_symbols_list`, and fat LTO
/// internalizes everything else, but these stay global: `__mh_dylib_header` and
/// `___dso_handle` (made by the linker), `_rust_eh_personality` (named by the unwind
/// tables) and std's `panicking::EMPTY_PANIC` static (a mangled `_RNv...` name; matched by
/// its path). None is ours, and macOS binds symbols per library (two-level namespace), so
/// two FMUs exporting them do not collide. The leading `_` is removed as in
/// [`symbols::exported_symbols`].
pub fn macho_tolerated_export(name: &str) -> bool {
    matches!(name, "_mh_dylib_header" | "__dso_handle" | "rust_eh_personality")
        || (name.starts_with("_RNv") && name.ends_with("3std9panicking11EMPTY_PANIC"))
}

/// What [`inspect`] read from one file (one slice of a universal Mach-O).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Slice {
    /// `elf64`, `pe32+`, `pe32`, `macho64`.
    pub format: String,
    /// `x86_64`, `i386`, `arm64`.
    pub arch: String,
    /// Exported names (Mach-O's leading `_` removed), sorted.
    pub exports: Vec<String>,
    /// Imported libraries: ELF `DT_NEEDED`, PE DLL names, Mach-O `LC_LOAD_DYLIB`s.
    pub imports: Vec<String>,
    /// ELF: the highest `GLIBC_x.y` version needed.
    pub max_glibc: Option<(u32, u32)>,
    /// Mach-O: `LC_ID_DYLIB`.
    pub install_name: Option<String>,
    /// Mach-O: the verified code signature, if the slice has one.
    pub signature: Option<Signature>,
    /// Mach-O: the oldest macOS that loads the slice (`LC_BUILD_VERSION` `minos`, or
    /// `LC_VERSION_MIN_MACOSX` `version`), as (major, minor).
    pub macos_min: Option<(u32, u32)>,
}

/// A verified ad-hoc code signature of one Mach-O slice.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Signature {
    /// CodeDirectory flags (`0x2` ad hoc, `0x20000` linker-signed).
    pub flags: u32,
    /// The CodeDirectory's identifier.
    pub identifier: String,
    /// Number of code pages hashed (all verified).
    pub pages: usize,
    /// Page size.
    pub page_size: usize,
    /// Bytes covered (`codeLimit`: the offset of the signature).
    pub code_limit: usize,
}

/// CodeDirectory flag: ad-hoc signed (no certificate).
pub const CS_ADHOC: u32 = 0x2;

/// A library file: one slice, or the slices of a universal Mach-O.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Binary {
    /// `true` for a universal (fat) Mach-O.
    pub universal: bool,
    pub slices: Vec<Slice>,
}

fn be32(b: &[u8], at: usize) -> Result<u32, String> {
    b.get(at..at + 4)
        .map(|s| u32::from_be_bytes([s[0], s[1], s[2], s[3]]))
        .ok_or_else(|| format!("code signature truncated at {at}"))
}

/// Verifies the code signature of one Mach-O slice: the SuperBlob at `dataoff`, its
/// CodeDirectory (SHA-256), and the hash of every page of `slice[..codeLimit]` against the
/// CodeDirectory's code slots. `codeLimit` must be the signature's offset (the whole file
/// before it is covered).
pub fn verify_code_signature(slice: &[u8], dataoff: usize, datasize: usize) -> Result<Signature, String> {
    let sig = slice.get(dataoff..dataoff + datasize).ok_or("LC_CODE_SIGNATURE points outside the file")?;
    if be32(sig, 0)? != 0xfade_0cc0 {
        return Err("code signature is not an embedded-signature SuperBlob (magic 0xfade0cc0)".into());
    }
    let count = be32(sig, 8)? as usize;
    let mut cd_off = None;
    for i in 0..count {
        let (ty, off) = (be32(sig, 12 + 8 * i)?, be32(sig, 16 + 8 * i)? as usize);
        if ty == 0 {
            cd_off = Some(off);
        }
    }
    let cd_off = cd_off.ok_or("code signature has no CodeDirectory")?;
    let cd = sig.get(cd_off..).ok_or("CodeDirectory outside the signature")?;
    if be32(cd, 0)? != 0xfade_0c02 {
        return Err("CodeDirectory magic is not 0xfade0c02".into());
    }
    let cd_len = be32(cd, 4)? as usize;
    let cd = cd.get(..cd_len).ok_or("CodeDirectory longer than the signature")?;
    let flags = be32(cd, 12)?;
    let hash_offset = be32(cd, 16)? as usize;
    let ident_offset = be32(cd, 20)? as usize;
    let n_code_slots = be32(cd, 28)? as usize;
    let code_limit = be32(cd, 32)? as usize;
    let (hash_size, hash_type, page_shift) =
        (*cd.get(36).ok_or("short CD")? as usize, *cd.get(37).ok_or("short CD")?, *cd.get(39).ok_or("short CD")?);
    if hash_type != 2 || hash_size != 32 {
        return Err(format!("CodeDirectory hash type {hash_type} size {hash_size}, expected SHA-256 (2, 32)"));
    }
    if code_limit != dataoff {
        return Err(format!("codeLimit {code_limit} is not the signature offset {dataoff}: not all code is covered"));
    }
    if page_shift == 0 || page_shift > 16 {
        return Err(format!("CodeDirectory page size 2^{page_shift}"));
    }
    let page = 1usize << page_shift;
    if n_code_slots != code_limit.div_ceil(page) {
        return Err(format!("{n_code_slots} code slots for {code_limit} bytes in pages of {page}"));
    }
    for i in 0..n_code_slots {
        let start = i * page;
        let end = (start + page).min(code_limit);
        let want = cd.get(hash_offset + i * 32..hash_offset + (i + 1) * 32).ok_or("code slots outside the CD")?;
        let got = Sha256::digest(&slice[start..end]);
        if got.as_slice() != want {
            return Err(format!("page {i} (bytes {start}..{end}) does not match its hash: the signature is void"));
        }
    }
    let ident = cd.get(ident_offset..).ok_or("identifier outside the CD")?;
    let ident = String::from_utf8_lossy(&ident[..ident.iter().position(|&b| b == 0).unwrap_or(ident.len())]).into();
    Ok(Signature { flags, identifier: ident, pages: n_code_slots, page_size: page, code_limit })
}

/// A Mach-O version (`xxxx.yy.zz` in nibbles) as (major, minor).
pub fn macos_version(v: object::macho::Version) -> (u32, u32) {
    (u32::from(v.major()), u32::from(v.minor()))
}

/// The newest macOS a slice may require: Rust's minimum for its architecture (see
/// [`crate::platforms::macos_deployment_target`]).
pub fn macos_min_allowed(arch: &str) -> (u32, u32) {
    if arch == "arm64" { (11, 0) } else { (10, 12) }
}

fn inspect_macho(slice: &[u8]) -> Result<Slice, String> {
    let file = MachOFile64::<Endianness>::parse(slice).map_err(|e| format!("not a 64-bit Mach-O: {e}"))?;
    let arch = match file.architecture() {
        object::Architecture::X86_64 => "x86_64",
        object::Architecture::Aarch64 => "arm64",
        other => return Err(format!("Mach-O architecture {other:?}")),
    };
    let endian = file.endian();
    let mut out = Slice {
        format: "macho64".into(),
        arch: arch.into(),
        exports: symbols::exported_symbols(slice)?,
        ..Slice::default()
    };
    let mut cmds = file.macho_load_commands().map_err(|e| format!("load commands: {e}"))?;
    while let Some(cmd) = cmds.next().map_err(|e| format!("load commands: {e}"))? {
        match cmd.variant().map_err(|e| format!("load command: {e}"))? {
            object::read::macho::LoadCommandVariant::IdDylib(d) => {
                let name = cmd.string(endian, d.dylib.name).map_err(|e| format!("LC_ID_DYLIB: {e}"))?;
                out.install_name = Some(String::from_utf8_lossy(name).into_owned());
            }
            object::read::macho::LoadCommandVariant::Dylib(d) => {
                let name = cmd.string(endian, d.dylib.name).map_err(|e| format!("LC_LOAD_DYLIB: {e}"))?;
                out.imports.push(String::from_utf8_lossy(name).into_owned());
            }
            object::read::macho::LoadCommandVariant::BuildVersion(b, _) => {
                out.macos_min = Some(macos_version(b.minos.get(endian)));
            }
            object::read::macho::LoadCommandVariant::VersionMin(v)
                if cmd.cmd() == object::macho::LC_VERSION_MIN_MACOSX =>
            {
                out.macos_min = Some(macos_version(v.version.get(endian)));
            }
            object::read::macho::LoadCommandVariant::LinkeditData(l)
                if cmd.cmd() == object::macho::LC_CODE_SIGNATURE =>
            {
                let sig = verify_code_signature(slice, l.dataoff.get(endian) as usize, l.datasize.get(endian) as usize)
                    .map_err(|e| format!("{arch} slice: {e}"))?;
                out.signature = Some(sig);
            }
            _ => {}
        }
    }
    Ok(out)
}

fn inspect_elf(bytes: &[u8]) -> Result<Slice, String> {
    let file = ElfFile64::<Endianness>::parse(bytes).map_err(|e| format!("not a 64-bit ELF: {e}"))?;
    // `e_machine` (EM_X86_64, EM_AARCH64); the Linux platforms are little-endian (a
    // big-endian aarch64_be library has EM_AARCH64 too).
    if !file.is_little_endian() {
        return Err(format!("big-endian ELF ({:?})", file.architecture()));
    }
    let arch = match file.architecture() {
        object::Architecture::X86_64 => "x86_64",
        object::Architecture::Aarch64 => "arm64",
        other => return Err(format!("ELF architecture {other:?}")),
    };
    let endian = file.endian();
    let sections = file.elf_section_table();
    let mut out = Slice {
        format: "elf64".into(),
        arch: arch.into(),
        exports: symbols::exported_symbols(bytes)?,
        ..Slice::default()
    };
    let dynamic = sections.dynamic_table(endian, bytes).map_err(|e| format!("dynamic table: {e}"))?;
    for d in &dynamic {
        if d.tag == object::elf::DT_NEEDED {
            let name = dynamic.string(d).map_err(|e| format!("DT_NEEDED: {e}"))?;
            out.imports.push(String::from_utf8_lossy(name).into_owned());
        }
    }
    if let Some((needs, link)) = sections.gnu_verneed(endian, bytes).map_err(|e| format!("verneed: {e}"))? {
        let strings = sections.strings(endian, bytes, link).map_err(|e| format!("verneed strings: {e}"))?;
        for need in needs {
            let (_, aux) = need.map_err(|e| format!("verneed: {e}"))?;
            for a in aux {
                let a = a.map_err(|e| format!("vernaux: {e}"))?;
                let name = a.name(endian, strings).map_err(|e| format!("vernaux name: {e}"))?;
                if let Some(v) = parse_glibc_version(&String::from_utf8_lossy(name)) {
                    out.max_glibc = out.max_glibc.max(Some(v));
                }
            }
        }
    }
    Ok(out)
}

/// `GLIBC_2.17` → `(2, 17)`; `GLIBC_2.2.5` → `(2, 2)`; anything else → `None`.
pub fn parse_glibc_version(name: &str) -> Option<(u32, u32)> {
    let v = name.strip_prefix("GLIBC_")?;
    let mut parts = v.split('.');
    let major = parts.next()?.parse().ok()?;
    let minor = parts.next().map_or(Some(0), |m| m.parse().ok())?;
    Some((major, minor))
}

fn inspect_pe(bytes: &[u8]) -> Result<Slice, String> {
    let file = object::File::parse(bytes).map_err(|e| format!("not a PE file: {e}"))?;
    let (format, arch) = match (file.format(), file.is_64(), file.architecture()) {
        (object::BinaryFormat::Pe, true, object::Architecture::X86_64) => ("pe32+", "x86_64"),
        (object::BinaryFormat::Pe, false, object::Architecture::I386) => ("pe32", "i386"),
        (f, is64, a) => return Err(format!("unexpected PE kind: {f:?} 64-bit {is64} {a:?}")),
    };
    let mut imports: Vec<String> = Vec::new();
    for i in file.imports().map_err(|e| format!("import table: {e}"))? {
        let i = i.map_err(|e| format!("import table: {e}"))?;
        imports.push(String::from_utf8_lossy(i.library()).into_owned());
    }
    imports.sort();
    imports.dedup();
    Ok(Slice {
        format: format.into(),
        arch: arch.into(),
        exports: symbols::exported_symbols(bytes)?,
        imports,
        ..Slice::default()
    })
}

/// Reads a library: ELF, PE or (universal) Mach-O.
pub fn inspect(bytes: &[u8]) -> Result<Binary, String> {
    match object::FileKind::parse(bytes).map_err(|e| format!("not an object file: {e}"))? {
        object::FileKind::Elf64 => Ok(Binary { universal: false, slices: vec![inspect_elf(bytes)?] }),
        object::FileKind::Pe32 | object::FileKind::Pe64 => {
            Ok(Binary { universal: false, slices: vec![inspect_pe(bytes)?] })
        }
        object::FileKind::MachO64 => Ok(Binary { universal: false, slices: vec![inspect_macho(bytes)?] }),
        object::FileKind::MachOFat32 => {
            let fat = MachOFatFile32::parse(bytes).map_err(|e| format!("universal Mach-O: {e}"))?;
            let mut slices = Vec::new();
            for arch in fat.arches() {
                let data = arch.data(bytes).map_err(|e| format!("universal Mach-O slice: {e}"))?;
                slices.push(inspect_macho(data)?);
            }
            Ok(Binary { universal: true, slices })
        }
        other => Err(format!("unsupported file kind {other:?}")),
    }
}

/// The expected format of each platform's library: `(universal, [(format, arch)])`.
pub fn expected_kind(platform: &str) -> Option<(bool, &'static [(&'static str, &'static str)])> {
    match platform {
        "linux64" => Some((false, &[("elf64", "x86_64")])),
        "aarch64-linux" => Some((false, &[("elf64", "arm64")])),
        "win64" => Some((false, &[("pe32+", "x86_64")])),
        "win32" => Some((false, &[("pe32", "i386")])),
        "darwin64" | "aarch64-darwin" => Some((true, &[("macho64", "x86_64"), ("macho64", "arm64")])),
        _ => None,
    }
}

/// Checks the library of `spec` for `platform` against every rule of the module
/// documentation; the error lists every problem found.
pub fn check(platform: &str, bytes: &[u8], spec: &FmuSpec) -> Result<Binary, String> {
    check_with(platform, bytes, spec, true)
}

/// [`check`]; without `glibc_baseline` a Linux library may need any glibc (the
/// `--host-only` build links against the host's glibc).
pub fn check_with(platform: &str, bytes: &[u8], spec: &FmuSpec, glibc_baseline: bool) -> Result<Binary, String> {
    let bin = inspect(bytes)?;
    let mut problems = Vec::new();
    let (universal, kinds) = expected_kind(platform).ok_or_else(|| format!("no rules for platform {platform}"))?;
    let got: Vec<(&str, &str)> = bin.slices.iter().map(|s| (s.format.as_str(), s.arch.as_str())).collect();
    if bin.universal != universal || got != kinds {
        problems.push(format!("is {got:?} (universal {}), expected {kinds:?} (universal {universal})", bin.universal));
    }
    if let Err(e) = check_reproducible(bytes) {
        problems.push(e);
    }
    for s in &bin.slices {
        let tag = format!("{} {}", s.format, s.arch);
        let ours: Vec<String> =
            s.exports.iter().filter(|n| s.format != "macho64" || !macho_tolerated_export(n)).cloned().collect();
        if let Err(e) = symbols::check_exports(&ours) {
            problems.push(format!("{tag}: {e}"));
        }
        match s.format.as_str() {
            "elf64" => {
                let bad: Vec<&String> = s.imports.iter().filter(|i| !linux_allowed_needed(&s.arch, i)).collect();
                if !bad.is_empty() {
                    problems.push(format!("{tag}: needs non-system libraries {bad:?}"));
                }
                match s.max_glibc {
                    Some(v) if glibc_baseline && v > GLIBC_BASELINE => problems.push(format!(
                        "{tag}: needs GLIBC_{}.{}, above the baseline {}.{}",
                        v.0, v.1, GLIBC_BASELINE.0, GLIBC_BASELINE.1
                    )),
                    Some(_) => {}
                    None => problems.push(format!("{tag}: no GLIBC_ symbol version at all (not a glibc library?)")),
                }
            }
            "pe32+" | "pe32" => {
                let bad: Vec<&String> = s.imports.iter().filter(|i| !allowed_import(i)).collect();
                if !bad.is_empty() {
                    problems.push(format!("{tag}: imports non-system DLLs {bad:?}"));
                }
            }
            "macho64" => {
                if s.imports != [MACOS_LIBSYSTEM] {
                    problems.push(format!("{tag}: loads {:?}, expected only {MACOS_LIBSYSTEM}", s.imports));
                }
                match s.macos_min {
                    Some(v) if v <= macos_min_allowed(&s.arch) => {}
                    other => problems.push(format!(
                        "{tag}: needs macOS {other:?}, expected at most {:?} (MACOSX_DEPLOYMENT_TARGET)",
                        macos_min_allowed(&s.arch)
                    )),
                }
                let want = crate::platforms::install_name(spec);
                if s.install_name.as_deref() != Some(want.as_str()) {
                    problems.push(format!("{tag}: install name {:?}, expected {want:?}", s.install_name));
                }
                match (&s.signature, s.arch.as_str()) {
                    (Some(sig), _) if sig.flags & CS_ADHOC == 0 => {
                        problems.push(format!("{tag}: signature flags {:#x} lack ad hoc (0x2)", sig.flags));
                    }
                    (None, "arm64") => problems.push(format!("{tag}: no code signature (arm64 macOS loads none)")),
                    _ => {}
                }
            }
            _ => problems.push(format!("{tag}: unknown format")),
        }
    }
    if problems.is_empty() { Ok(bin) } else { Err(problems.join("; ")) }
}

/// The build-machine paths (`needles`, e.g. the workspace root and Cargo's home) that occur
/// in `bytes`.
pub fn build_paths_in<'a>(bytes: &[u8], needles: &[&'a str]) -> Vec<&'a str> {
    needles.iter().copied().filter(|n| n.len() > 1 && bytes.windows(n.len()).any(|w| w == n.as_bytes())).collect()
}

/// The fields of a library that would differ between two builds of the same commit (in
/// another checkout directory, by another user, at another time) if the build let them:
///
/// - PE: the COFF header's and the export directory's `TimeDateStamp` must be 0 (GNU ld
///   writes the link time unless `--no-insert-timestamp`); no debug directory (its entries
///   carry a time stamp and a PDB path); the import directory lists each DLL once, in the
///   order of [`WINDOWS_ALLOWED_DLLS`]: the order GNU ld gives when mingw-w64's import
///   libraries (one folder, sorted by archive name) sort before the imports of std's rlib,
///   which the linker wrapper of [`crate::platforms::WINDOWS_LINKER_WRAPPER`] names by a
///   relative path. A DLL linked with the rlib's absolute path lists
///   `api-ms-win-core-synch-l1-2-0.dll` first whenever the target directory's path sorts
///   before `/usr`, and every call through the import address table moves with it.
/// - Mach-O (every slice): an `LC_UUID` equal to zig's hash of the slice's own bytes
///   ([`macho_content_uuid`]), so that it carries nothing that is not in the library (a
///   UUID hashed over a debug map with build paths and file times, stripped afterwards,
///   differed from build to build while every other byte was equal).
/// - ELF: nothing beyond the bytes (the linux64 library was byte-identical already).
pub fn check_reproducible(bytes: &[u8]) -> Result<(), String> {
    let problems = match object::FileKind::parse(bytes).map_err(|e| format!("not an object file: {e}"))? {
        object::FileKind::Pe32 => pe_reproducibility::<object::pe::ImageNtHeaders32>(bytes)?,
        object::FileKind::Pe64 => pe_reproducibility::<object::pe::ImageNtHeaders64>(bytes)?,
        object::FileKind::MachO64 => macho_reproducibility(bytes)?,
        object::FileKind::MachOFat32 => {
            let fat = MachOFatFile32::parse(bytes).map_err(|e| format!("universal Mach-O: {e}"))?;
            let mut problems = Vec::new();
            for arch in fat.arches() {
                let data = arch.data(bytes).map_err(|e| format!("universal Mach-O slice: {e}"))?;
                problems.extend(macho_reproducibility(data)?);
            }
            problems
        }
        _ => Vec::new(),
    };
    if problems.is_empty() { Ok(()) } else { Err(format!("not reproducible: {}", problems.join("; "))) }
}

fn pe_reproducibility<Pe: object::read::pe::ImageNtHeaders>(bytes: &[u8]) -> Result<Vec<String>, String> {
    use object::LittleEndian as LE;
    use object::read::pe::PeFile;
    let file = PeFile::<Pe>::parse(bytes).map_err(|e| format!("not a PE file: {e}"))?;
    let mut problems = Vec::new();
    let stamp = file.nt_headers().file_header().time_date_stamp.get(LE);
    if stamp != 0 {
        problems.push(format!("COFF header TimeDateStamp {stamp:#x} (the link time), expected 0"));
    }
    if let Some(exports) = file.export_table().map_err(|e| format!("export table: {e}"))? {
        let stamp = exports.directory().time_date_stamp.get(LE);
        if stamp != 0 {
            problems.push(format!("export directory TimeDateStamp {stamp:#x}, expected 0"));
        }
    }
    if file.data_directory(object::pe::IMAGE_DIRECTORY_ENTRY_DEBUG).is_some_and(|d| d.size.get(LE) != 0) {
        problems.push("a debug directory (time stamps, PDB path)".into());
    }
    let mut dlls = Vec::new();
    if let Some(imports) = file.import_table().map_err(|e| format!("import table: {e}"))? {
        let mut descriptors = imports.descriptors().map_err(|e| format!("import table: {e}"))?;
        while let Some(d) = descriptors.next().map_err(|e| format!("import table: {e}"))? {
            let name = imports.name(d.name.get(LE)).map_err(|e| format!("import table: {e}"))?;
            dlls.push(String::from_utf8_lossy(name).to_ascii_lowercase());
        }
    }
    let rank = |dll: &String| WINDOWS_ALLOWED_DLLS.iter().position(|a| a == dll);
    let ranks: Vec<Option<usize>> = dlls.iter().map(rank).collect();
    if !ranks.windows(2).all(|w| matches!(w, [Some(a), Some(b)] if a < b)) && ranks.iter().all(Option::is_some) {
        problems.push(format!(
            "imports the DLLs in the order {dlls:?}, expected each once in the order {WINDOWS_ALLOWED_DLLS:?} (the \
             order that does not depend on the path of the build)"
        ));
    }
    Ok(problems)
}

/// zig's `LC_UUID` of a Mach-O file: the MD5 of each MiB of the file up to the code
/// signature (or the end of `__LINKEDIT`), with the UUID's own 16 bytes zero, then the MD5
/// of those digests, as an RFC 4122 version 3 UUID (zig's `calcUuid`, the scheme of LLVM's
/// lld). `None` when the file has no `LC_UUID`.
pub fn macho_content_uuid(slice: &[u8]) -> Result<Option<[u8; 16]>, String> {
    let Some(lc) = macho_uuid_and_end(slice)? else { return Ok(None) };
    let (uuid_at, end) = lc;
    let mut data = slice.get(..end).ok_or("Mach-O shorter than its __LINKEDIT")?.to_vec();
    data[uuid_at..uuid_at + 16].fill(0);
    let digests: Vec<u8> = data.chunks(1 << 20).flat_map(md5).collect();
    let mut uuid = md5(&digests);
    uuid[6] = (uuid[6] & 0x0f) | 0x30;
    uuid[8] = (uuid[8] & 0x3f) | 0x80;
    Ok(Some(uuid))
}

/// The offset of the UUID in `LC_UUID` and the end of the bytes zig hashes into it (the
/// code signature's `dataoff`, else the end of `__LINKEDIT`).
fn macho_uuid_and_end(slice: &[u8]) -> Result<Option<(usize, usize)>, String> {
    let le32 = |at: usize| {
        slice
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
            .ok_or_else(|| format!("Mach-O truncated at {at}"))
    };
    let le64 = |at: usize| {
        slice
            .get(at..at + 8)
            .map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])) as usize)
            .ok_or_else(|| format!("Mach-O truncated at {at}"))
    };
    if le32(0)? != 0xfeed_facf {
        return Err("not a little-endian 64-bit Mach-O".into());
    }
    let (mut at, mut uuid, mut codesig, mut linkedit_end) = (32usize, None, None, None);
    for _ in 0..le32(16)? {
        // LC_SEGMENT_64, LC_UUID, LC_CODE_SIGNATURE (<mach-o/loader.h>).
        let (cmd, size) = (le32(at)?, le32(at + 4)?);
        match cmd {
            0x1b => uuid = Some(at + 8),
            0x1d => codesig = Some(le32(at + 8)?),
            0x19 if slice.get(at + 8..at + 19) == Some(b"__LINKEDIT\0") => {
                linkedit_end = Some(le64(at + 40)? + le64(at + 48)?);
            }
            _ => {}
        }
        if size == 0 {
            return Err("Mach-O load command of size 0".into());
        }
        at += size;
    }
    let end = codesig.or(linkedit_end).ok_or("Mach-O without __LINKEDIT")?;
    Ok(uuid.map(|u| (u, end)))
}

fn macho_reproducibility(slice: &[u8]) -> Result<Vec<String>, String> {
    let arch = match MachOFile64::<Endianness>::parse(slice).map(|f| f.architecture()) {
        Ok(object::Architecture::Aarch64) => "arm64",
        Ok(object::Architecture::X86_64) => "x86_64",
        _ => "?",
    };
    let Some((at, _)) = macho_uuid_and_end(slice)? else {
        return Ok(vec![format!("macho64 {arch}: no LC_UUID (newer macOS refuses a library without one)")]);
    };
    let stored = &slice[at..at + 16];
    let want = macho_content_uuid(slice)?.unwrap_or_default();
    if stored == want {
        return Ok(Vec::new());
    }
    let hex = |b: &[u8]| b.iter().map(|b| format!("{b:02x}")).collect::<String>();
    Ok(vec![format!(
        "macho64 {arch}: LC_UUID {} is not the hash of the slice's bytes ({}): it was hashed over other bytes \
         (a debug map with build paths and file times, stripped after the link)",
        hex(stored),
        hex(&want)
    )])
}

/// MD5 (RFC 1321) of `data`: zig's `LC_UUID` is made of MD5 digests ([`macho_content_uuid`]).
pub fn md5(data: &[u8]) -> [u8; 16] {
    const S: [u32; 64] = [
        7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22, 5, 9, 14, 20, 5, 9, 14, 20, 5, 9, 14, 20, 5, 9, 14,
        20, 4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23, 6, 10, 15, 21, 6, 10, 15, 21, 6, 10, 15, 21, 6,
        10, 15, 21,
    ];
    // K[i] = floor(2^32 |sin(i + 1)|)
    const K: [u32; 64] = [
        0xd76a_a478,
        0xe8c7_b756,
        0x2420_70db,
        0xc1bd_ceee,
        0xf57c_0faf,
        0x4787_c62a,
        0xa830_4613,
        0xfd46_9501,
        0x6980_98d8,
        0x8b44_f7af,
        0xffff_5bb1,
        0x895c_d7be,
        0x6b90_1122,
        0xfd98_7193,
        0xa679_438e,
        0x49b4_0821,
        0xf61e_2562,
        0xc040_b340,
        0x265e_5a51,
        0xe9b6_c7aa,
        0xd62f_105d,
        0x0244_1453,
        0xd8a1_e681,
        0xe7d3_fbc8,
        0x21e1_cde6,
        0xc337_07d6,
        0xf4d5_0d87,
        0x455a_14ed,
        0xa9e3_e905,
        0xfcef_a3f8,
        0x676f_02d9,
        0x8d2a_4c8a,
        0xfffa_3942,
        0x8771_f681,
        0x6d9d_6122,
        0xfde5_380c,
        0xa4be_ea44,
        0x4bde_cfa9,
        0xf6bb_4b60,
        0xbebf_bc70,
        0x289b_7ec6,
        0xeaa1_27fa,
        0xd4ef_3085,
        0x0488_1d05,
        0xd9d4_d039,
        0xe6db_99e5,
        0x1fa2_7cf8,
        0xc4ac_5665,
        0xf429_2244,
        0x432a_ff97,
        0xab94_23a7,
        0xfc93_a039,
        0x655b_59c3,
        0x8f0c_cc92,
        0xffef_f47d,
        0x8584_5dd1,
        0x6fa8_7e4f,
        0xfe2c_e6e0,
        0xa301_4314,
        0x4e08_11a1,
        0xf753_7e82,
        0xbd3a_f235,
        0x2ad7_d2bb,
        0xeb86_d391,
    ];
    let mut msg = data.to_vec();
    let bits = (data.len() as u64).wrapping_mul(8);
    msg.push(0x80);
    while msg.len() % 64 != 56 {
        msg.push(0);
    }
    msg.extend_from_slice(&bits.to_le_bytes());
    let mut h: [u32; 4] = [0x6745_2301, 0xefcd_ab89, 0x98ba_dcfe, 0x1032_5476];
    for block in msg.chunks(64) {
        let m: Vec<u32> = block.chunks(4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]])).collect();
        let [mut a, mut b, mut c, mut d] = h;
        for i in 0..64 {
            let (f, g) = match i / 16 {
                0 => ((b & c) | (!b & d), i),
                1 => ((d & b) | (!d & c), (5 * i + 1) % 16),
                2 => (b ^ c ^ d, (3 * i + 5) % 16),
                _ => (c ^ (b | !d), (7 * i) % 16),
            };
            let f = f.wrapping_add(a).wrapping_add(K[i]).wrapping_add(m[g]);
            a = d;
            d = c;
            c = b;
            b = b.wrapping_add(f.rotate_left(S[i]));
        }
        h = [h[0].wrapping_add(a), h[1].wrapping_add(b), h[2].wrapping_add(c), h[3].wrapping_add(d)];
    }
    let mut out = [0u8; 16];
    for (i, w) in h.iter().enumerate() {
        out[4 * i..4 * i + 4].copy_from_slice(&w.to_le_bytes());
    }
    out
}
