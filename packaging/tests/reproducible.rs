//! Reproducible archives: the checks of [`inspect::check_reproducible`] (run on every
//! library by every packaging build) on the packaged libraries and on broken copies of
//! them, and the SHA-256 of the release archives (`target/fmu/SHA256SUMS`, written by
//! `cargo run --release -p packaging`) against the checked-in record `SHA256SUMS`.
//!
//! The byte-for-byte comparison of two builds in two checkout directories takes a second
//! full build of every platform, too long for the suite: `scripts/repro-check.sh` runs it.

use packaging::inspect;
use packaging::{Workspace, fmu_specs, sums};

fn hex(b: &[u8]) -> String {
    b.iter().map(|b| format!("{b:02x}")).collect()
}

/// `(file name, bytes)` of every library in the packaged FMI 2.0 archives.
fn libraries() -> Vec<(String, Vec<u8>)> {
    let dir = Workspace::locate().unwrap().fmu_dir();
    let mut out = Vec::new();
    for spec in fmu_specs() {
        let path = dir.join(format!("{}.fmu", spec.model_identifier));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| {
            panic!("{}: {e}; package first with `cargo run --release -p packaging`", path.display())
        });
        for (name, data) in packaging::zipfile::read_entries(&bytes).unwrap() {
            if name.starts_with("binaries/") {
                out.push((name, data));
            }
        }
    }
    out
}

fn library(ext_folder: &str) -> Vec<u8> {
    libraries()
        .into_iter()
        .find(|(n, _)| n.starts_with(&format!("binaries/{ext_folder}/")))
        .unwrap_or_else(|| panic!("no binaries/{ext_folder}/ in the archives"))
        .1
}

#[test]
fn md5_is_rfc_1321() {
    assert_eq!(hex(&inspect::md5(b"")), "d41d8cd98f00b204e9800998ecf8427e");
    assert_eq!(hex(&inspect::md5(b"abc")), "900150983cd24fb0d6963f7d28e17f72");
    assert_eq!(
        hex(&inspect::md5(b"12345678901234567890123456789012345678901234567890123456789012345678901234567890")),
        "57edf4a22be3c955ac49da2e2107b67a"
    );
}

#[test]
fn every_packaged_library_passes_the_reproducibility_checks() {
    let libs = libraries();
    assert!(!libs.is_empty());
    for (name, bytes) in libs {
        inspect::check_reproducible(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// The file offset of the PE's COFF header (after `PE\0\0`).
fn coff_header(dll: &[u8]) -> usize {
    u32::from_le_bytes(dll[0x3c..0x40].try_into().unwrap()) as usize + 4
}

#[test]
fn a_link_time_in_a_dll_is_refused() {
    for folder in ["win64", "win32"] {
        let mut dll = library(folder);
        inspect::check_reproducible(&dll).unwrap();
        let at = coff_header(&dll) + 4; // Machine (2), NumberOfSections (2), TimeDateStamp
        dll[at..at + 4].copy_from_slice(&0x6a00_0000u32.to_le_bytes());
        let e = inspect::check_reproducible(&dll).unwrap_err();
        assert!(e.contains("TimeDateStamp 0x6a000000"), "{folder}: {e}");
    }
}

/// The file offset of the PE's import directory.
fn import_directory(dll: &[u8]) -> usize {
    use object::read::pe::{ImageNtHeaders, PeFile};
    fn at<Pe: ImageNtHeaders>(dll: &[u8]) -> usize {
        let pe = PeFile::<Pe>::parse(dll).unwrap();
        let d = pe.data_directory(object::pe::IMAGE_DIRECTORY_ENTRY_IMPORT).unwrap();
        pe.section_table().pe_file_range_at(d.virtual_address.get(object::LittleEndian)).unwrap().0 as usize
    }
    match object::FileKind::parse(dll).unwrap() {
        object::FileKind::Pe64 => at::<object::pe::ImageNtHeaders64>(dll),
        _ => at::<object::pe::ImageNtHeaders32>(dll),
    }
}

#[test]
fn the_import_directory_in_another_order_is_refused() {
    for folder in ["win64", "win32"] {
        let mut dll = library(folder);
        // The last descriptor (api-ms-win-core-synch) first, as a build in a target
        // directory that sorted before `/usr` gave it: 20 bytes per descriptor.
        let off = import_directory(&dll);
        let n = (0..).take_while(|i| dll[off + 20 * i..off + 20 * i + 20].iter().any(|&b| b != 0)).count();
        assert!(n >= 2, "{folder}: {n} import descriptors");
        dll[off..off + 20 * n].rotate_right(20);
        let e = inspect::check_reproducible(&dll).unwrap_err();
        assert!(e.contains("imports the DLLs in the order"), "{folder}: {e}");
    }
}

#[test]
fn a_uuid_that_is_not_the_hash_of_the_dylib_is_refused() {
    let dylib = library("darwin64");
    inspect::check_reproducible(&dylib).unwrap();
    let fat = object::read::macho::MachOFatFile32::parse(&*dylib).unwrap();
    for arch in fat.arches() {
        use object::read::macho::FatArch;
        let (start, len) = arch.file_range();
        let slice = &dylib[start as usize..(start + len) as usize];
        let uuid = inspect::macho_content_uuid(slice).unwrap().expect("an LC_UUID");
        let at = start as usize + slice.windows(16).position(|w| w == uuid).expect("the UUID in the slice");
        let mut broken = dylib.clone();
        broken[at] ^= 0x01;
        let e = inspect::check_reproducible(&broken).unwrap_err();
        assert!(e.contains("is not the hash of the slice's bytes"), "{e}");
    }
}

#[test]
fn sha256sums_beside_the_archives_list_them() {
    let ws = Workspace::locate().unwrap();
    let text = sums::release_sums(&ws).unwrap();
    let listed = std::fs::read_to_string(ws.fmu_dir().join(sums::FILE_NAME)).unwrap();
    assert_eq!(text, listed);
    let names: Vec<String> = sums::parse(&text).unwrap().into_iter().map(|(_, n)| n).collect();
    let mut want: Vec<String> = fmu_specs().iter().map(|s| format!("{}.fmu", s.model_identifier)).collect();
    want.extend(fmu_specs().iter().map(|s| format!("{}/{}.fmu", packaging::FMI3_DIR, s.model_identifier)));
    assert_eq!(names, want);
}

/// The checked-in record names the release archives of this commit: a change of the FMU
/// code, of a packaged file or of a toolchain changes them, and the record is refreshed
/// with one command after a full build.
#[test]
fn the_checked_in_sha256sums_are_those_of_the_release_archives() {
    let ws = Workspace::locate().unwrap();
    let text = sums::release_sums(&ws).unwrap();
    let path = sums::checked_in(&ws);
    let recorded = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        recorded == text,
        "{} records\n{recorded}but the release archives of this build are\n{text}refresh it with `{}` \
         (the FMU code, a packaged file or a toolchain changed)",
        path.display(),
        sums::UPDATE_COMMAND
    );
}
