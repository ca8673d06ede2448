//! The content of an `.fmu`: its entries, zipped by [`crate::zipfile`].

use super::docs;
use super::reference::{self, Extras};
use crate::spec::{Fmi3Spec, FmuSpec};
pub use crate::zipfile::{Entry, check_entry_name, timestamp, zip_deterministic};

/// The files of an `.fmu` for `spec` with the shared library `library` built for
/// `platform` (e.g. `"linux64"`) with extension `ext` (e.g. `"so"`).
pub fn fmu_entries(spec: &FmuSpec, platform: &str, ext: &str, library: Vec<u8>) -> Vec<Entry> {
    let id = spec.model_identifier;
    vec![
        Entry::file("modelDescription.xml", (spec.model_description)()),
        Entry::executable(format!("binaries/{platform}/{id}.{ext}"), library),
        Entry::file("documentation/index.html", docs::index_html(spec, &[platform])),
    ]
}

/// [`fmu_entries`] plus what `extras` (from `reference/`, see [`crate::fmu::reference`]) adds:
/// the FMI-LS-REF files, the plot and the richer documentation page.
pub fn fmu_entries_with(
    spec: &FmuSpec,
    platform: &str,
    ext: &str,
    library: Vec<u8>,
    extras: &Extras,
) -> Result<Vec<Entry>, String> {
    let mut entries = fmu_entries(spec, platform, ext, library);
    for e in entries.iter_mut().filter(|e| e.name == "documentation/index.html") {
        e.data = docs::index_html_with(spec, &[platform], extras).into_bytes();
    }
    entries.extend(reference::entries(spec, extras)?);
    Ok(entries)
}

/// The files of an `.fmu` for `spec` with one library per `(folder, ext, bytes)` of
/// `binaries` (`binaries/<folder>/<ModelIdentifier>.<ext>`), the documentation listing
/// `platforms`, plus what `extras` adds (see [`fmu_entries_with`]).
pub fn fmu_entries_for(
    spec: &FmuSpec,
    binaries: &[(&str, &str, Vec<u8>)],
    platforms: &[&str],
    extras: &Extras,
) -> Result<Vec<Entry>, String> {
    let id = spec.model_identifier;
    let mut entries = vec![
        Entry::file("modelDescription.xml", (spec.model_description)()),
        Entry::file("documentation/index.html", docs::index_html_with(spec, platforms, extras)),
    ];
    for (folder, ext, bytes) in binaries {
        entries.push(Entry::executable(format!("binaries/{folder}/{id}.{ext}"), bytes.clone()));
    }
    entries.extend(reference::entries(spec, extras)?);
    Ok(entries)
}

/// Where `terminalsAndIcons.xml` goes in an FMI 3.0 archive (FMI 3.0 §2.7).
pub const TERMINALS_AND_ICONS: &str = "terminalsAndIcons/terminalsAndIcons.xml";

/// The files of the FMI 3.0 edition of `spec` (`fmi3`): its model description, one library
/// per `(folder, ext, bytes)` of `binaries` (the FMI 3.0 platform folders, the same bytes as
/// the FMI 2.0 archive), the documentation listing `platforms`, `terminalsAndIcons.xml` when
/// the model declares terminals, plus what `extras` adds (the same reference files as the
/// FMI 2.0 archive).
pub fn fmu3_entries_for(
    spec: &FmuSpec,
    fmi3: &Fmi3Spec,
    binaries: &[(&str, &str, Vec<u8>)],
    platforms: &[&str],
    extras: &Extras,
) -> Result<Vec<Entry>, String> {
    let id = spec.model_identifier;
    let mut entries = vec![
        Entry::file("modelDescription.xml", (fmi3.model_description)()),
        Entry::file("documentation/index.html", docs::index_html3_with(spec, fmi3, platforms, extras)),
    ];
    for (folder, ext, bytes) in binaries {
        entries.push(Entry::executable(format!("binaries/{folder}/{id}.{ext}"), bytes.clone()));
    }
    if let Some(xml) = (fmi3.terminals_and_icons)() {
        entries.push(Entry::file(TERMINALS_AND_ICONS, xml));
    }
    entries.extend(reference::entries(spec, extras)?);
    Ok(entries)
}

/// The bytes of the `.fmu` for `spec` (see [`fmu_entries`]).
pub fn fmu_archive(spec: &FmuSpec, platform: &str, ext: &str, library: Vec<u8>) -> Result<Vec<u8>, String> {
    zip_deterministic(fmu_entries(spec, platform, ext, library))
}

/// The bytes of the `.fmu` for `spec` with `extras` (see [`fmu_entries_with`]).
pub fn fmu_archive_with(
    spec: &FmuSpec,
    platform: &str,
    ext: &str,
    library: Vec<u8>,
    extras: &Extras,
) -> Result<Vec<u8>, String> {
    zip_deterministic(fmu_entries_with(spec, platform, ext, library, extras)?)
}
