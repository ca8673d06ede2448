//! The SHA-256 of the archives: every packaging run prints the SHA-256 of each archive it
//! writes and writes them beside the archives as `SHA256SUMS` (the format of `sha256sum`,
//! names relative to that folder: `AuvCmgPlant.fmu`, `fmi3/AuvCmgPlant.fmu`, ...), so that
//! `cd target/fmu && sha256sum -c SHA256SUMS` checks them.
//!
//! The sums of the release archives (the full build, every platform) are recorded in the
//! checked-in [`FILE_NAME`] at the workspace root, which the docs cite; the packaging run
//! warns when its archives are not those, and `packaging/tests/reproducible.rs` fails. The
//! libraries are byte-identical wherever and by whomever they are built (see
//! [`crate::platforms`] and [`crate::inspect::check_reproducible`]), so a fresh machine
//! with the same toolchains gives these sums; a change of the FMU code, of a packaged file
//! or of a toolchain (rustc, zig, Debian's mingw-w64) changes them, and [`UPDATE_COMMAND`]
//! refreshes the record.

use crate::cargo::Workspace;
use crate::write_atomically;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The name of the file of sums: beside the archives, and the checked-in record at the
/// workspace root.
pub const FILE_NAME: &str = "SHA256SUMS";

/// The command that refreshes the checked-in record (a full build, then the copy).
pub const UPDATE_COMMAND: &str = "cargo run --release -p packaging -- --update-sha256sums";

/// The SHA-256 of `bytes` in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// The `sha256sum` line of one file: `<hex>  <name>`.
pub fn line(hex: &str, name: &str) -> String {
    format!("{hex}  {name}\n")
}

/// `path` relative to `dir`, `/`-separated (the names of [`FILE_NAME`]).
pub fn name_in(dir: &Path, path: &Path) -> Result<String, String> {
    let rel = path.strip_prefix(dir).map_err(|_| format!("{} is not in {}", path.display(), dir.display()))?;
    Ok(rel.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/"))
}

/// The text of [`FILE_NAME`] for `archives` (read from disk), in their order, names
/// relative to `dir`.
pub fn sums_of(dir: &Path, archives: &[PathBuf]) -> Result<String, String> {
    let mut text = String::new();
    for path in archives {
        let bytes = std::fs::read(path).map_err(|e| format!("read {}: {e}", path.display()))?;
        text.push_str(&line(&sha256_hex(&bytes), &name_in(dir, path)?));
    }
    Ok(text)
}

/// Parses the text of a [`FILE_NAME`]: `(hex, name)` per line.
pub fn parse(text: &str) -> Result<Vec<(String, String)>, String> {
    text.lines()
        .filter(|l| !l.is_empty())
        .map(|l| {
            let (hex, name) = l.split_once("  ").ok_or_else(|| format!("not a sha256sum line: {l:?}"))?;
            if hex.len() != 64 || !hex.bytes().all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b)) {
                return Err(format!("not a SHA-256 in hex: {l:?}"));
            }
            Ok((hex.to_owned(), name.to_owned()))
        })
        .collect()
}

/// Writes `<dir>/SHA256SUMS` for `archives` and returns its path and text.
pub fn write_beside(dir: &Path, archives: &[PathBuf]) -> Result<(PathBuf, String), String> {
    let text = sums_of(dir, archives)?;
    let path = dir.join(FILE_NAME);
    write_atomically(&path, text.as_bytes())?;
    Ok((path, text))
}

/// Writes `SHA256SUMS` beside `archives` (in the folder of the first, the FMI 2.0 ones;
/// the FMI 3.0 ones are in its `fmi3/`), prints each archive's SHA-256 with its path, and
/// returns the path of the file written.
pub fn write_and_print(ws: &Workspace, archives: &[PathBuf]) -> Result<PathBuf, String> {
    let dir = archives.first().and_then(|p| p.parent()).ok_or("no archive to sum")?;
    let (path, text) = write_beside(dir, archives)?;
    for (hex, name) in parse(&text)? {
        let file = dir.join(&name);
        eprintln!("packaging: SHA-256 {hex}  {}", file.strip_prefix(&ws.root).unwrap_or(&file).display());
    }
    Ok(path)
}

/// The checked-in record: `<root>/SHA256SUMS`.
pub fn checked_in(ws: &Workspace) -> PathBuf {
    ws.root.join(FILE_NAME)
}

/// Whether the release archives' sums `text` are the checked-in record.
pub fn compare_checked_in(ws: &Workspace, text: &str) -> crate::CheckedIn {
    let path = checked_in(ws);
    match std::fs::read(&path) {
        Ok(bytes) if bytes == text.as_bytes() => crate::CheckedIn::Matches,
        Ok(_) => crate::CheckedIn::Differs(path),
        Err(_) => crate::CheckedIn::Missing(path),
    }
}

/// The sums of the release archives in `<target>/fmu` as they are on disk, after checking
/// that `<target>/fmu/SHA256SUMS` lists them with these sums and that each archive carries
/// every platform of [`crate::platforms::ALL`] (not the archives of a `--host-only` run).
pub fn release_sums(ws: &Workspace) -> Result<String, String> {
    let dir = ws.fmu_dir();
    let listed = dir.join(FILE_NAME);
    let text = std::fs::read_to_string(&listed).map_err(|e| {
        format!("read {}: {e}; package first with `cargo run --release -p packaging`", listed.display())
    })?;
    let mut fresh = String::new();
    for (hex, name) in parse(&text)? {
        let path = dir.join(&name);
        let bytes = std::fs::read(&path).map_err(|e| format!("read {}: {e}", path.display()))?;
        let got = sha256_hex(&bytes);
        if got != hex {
            return Err(format!("{}: {name} has SHA-256 {got}, the file lists {hex}", listed.display()));
        }
        let files = crate::zipfile::read_entries(&bytes)?;
        for platform in crate::platforms::ALL {
            let folders = if name.starts_with(&format!("{}/", crate::FMI3_DIR)) {
                platform.fmi3_folders
            } else {
                platform.folders
            };
            for folder in folders {
                let prefix = format!("binaries/{folder}/");
                if !files.iter().any(|(n, _)| n.starts_with(&prefix)) {
                    return Err(format!("{name} has no {prefix}: not a release archive (every platform)"));
                }
            }
        }
        fresh.push_str(&line(&got, &name));
    }
    Ok(fresh)
}

/// Rewrites the checked-in record with the sums of the release archives in
/// `<target>/fmu` ([`release_sums`]); returns its path when it changed.
pub fn update_checked_in(ws: &Workspace) -> Result<Option<PathBuf>, String> {
    let text = release_sums(ws)?;
    if compare_checked_in(ws, &text) == crate::CheckedIn::Matches {
        return Ok(None);
    }
    let path = checked_in(ws);
    write_atomically(&path, text.as_bytes())?;
    Ok(Some(path))
}
