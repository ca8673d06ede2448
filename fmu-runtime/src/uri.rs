//! `fmuResourceLocation` parsing (FMI 2.0: a URI, RFC 3986).
//!
//! Accepts `file:/p`, `file:///p`, `file://localhost/p`, percent-encoded characters, and
//! decodes exactly once (Reference-FMUs#74, libcosim#533). Parsing is done by the `url`
//! crate; no prefix chopping (chrono#772).

use std::path::PathBuf;

/// Parses a resource location into a local directory path.
pub fn resource_path(location: &str) -> Result<PathBuf, String> {
    let parsed =
        url::Url::parse(location).map_err(|e| format!("fmuResourceLocation \"{location}\" is not a URI: {e}"))?;
    if parsed.scheme() != "file" {
        return Err(format!(
            "fmuResourceLocation \"{location}\" has scheme \"{}\", expected \"file\"",
            parsed.scheme()
        ));
    }
    parsed.to_file_path().map_err(|()| {
        format!("fmuResourceLocation \"{location}\" does not name a local path (host must be empty or localhost)")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_the_three_file_forms() {
        for s in ["file:/tmp/a%20b/resources", "file:///tmp/a%20b/resources", "file://localhost/tmp/a%20b/resources"] {
            assert_eq!(resource_path(s).unwrap(), PathBuf::from("/tmp/a b/resources"), "{s}");
        }
    }

    #[test]
    fn decodes_exactly_once() {
        assert_eq!(resource_path("file:///x/%257B").unwrap(), PathBuf::from("/x/%7B"));
    }

    #[test]
    fn refuses_malformed_and_foreign() {
        for s in ["", "not a uri", "/plain/path", "http://example.com/x", "file://otherhost/x"] {
            assert!(resource_path(s).is_err(), "{s}");
        }
    }
}
