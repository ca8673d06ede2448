//! A section of a document that a test generates from its own table (the misuse tables'
//! sections of docs/RELIABILITY.md): the test fails when the document's section is not what
//! it generates, and rewrites the section instead when `UPDATE_RELIABILITY_DOC` is set.

use std::path::Path;

/// The environment variable that makes [`check_or_update`] rewrite the section.
pub const UPDATE_VAR: &str = "UPDATE_RELIABILITY_DOC";

/// Checks that `doc` holds `generated` between the lines `begin` and `end` (both included
/// in `generated`, `end` followed by a newline); with [`UPDATE_VAR`] set, writes it there
/// (or at the end when the section is missing) instead. Panics with `regenerate`, the
/// command that rewrites it, when the section differs.
pub fn check_or_update(doc: &Path, begin: &str, end: &str, generated: &str, what: &str, regenerate: &str) {
    let text = std::fs::read_to_string(doc).unwrap_or_default();
    let current = match (text.find(begin), text.find(end)) {
        (Some(a), Some(b)) if a < b => Some((a, b + end.len() + 1)),
        _ => None,
    };
    if current.is_some_and(|(a, b)| text.get(a..b) == Some(generated)) {
        return;
    }
    if std::env::var_os(UPDATE_VAR).is_some() {
        let new = match current {
            Some((a, b)) => format!("{}{generated}{}", &text[..a], &text[b.min(text.len())..]),
            None => format!("{text}\n{generated}"),
        };
        std::fs::write(doc, new).unwrap_or_else(|e| panic!("write {}: {e}", doc.display()));
        return;
    }
    panic!("{} is out of date with {what}; regenerate it with\n\n    {UPDATE_VAR}=1 {regenerate}\n", doc.display());
}
