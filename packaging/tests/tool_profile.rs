//! The release-profile overrides of the workspace's `Cargo.toml` (`[profile.release.package.X]`,
//! a short build for the packaging tool's own crates) touch no crate that is linked into an
//! FMU library: every overridden package lies outside the normal-dependency tree of the
//! model crates on every target of the archives, so the libraries are compiled exactly as
//! without the overrides.

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

fn overridden_packages(manifest: &str) -> Vec<String> {
    manifest
        .lines()
        .filter_map(|l| l.trim().strip_prefix("[profile.release.package.")?.strip_suffix(']'))
        .map(|s| s.trim_matches('"').to_owned())
        .collect()
}

/// The package names of `cargo tree -p fmu-plant -p fmu-controller -e normal --target T`:
/// what is linked into the FMU libraries for target `T`.
fn linked_into_the_fmus(root: &Path, target: &str) -> BTreeSet<String> {
    let out = Command::new(env!("CARGO"))
        .args(["tree", "-p", "fmu-plant", "-p", "fmu-controller", "-e", "normal", "--prefix", "none"])
        .args(["--target", target])
        .current_dir(root)
        .output()
        .unwrap();
    assert!(out.status.success(), "cargo tree --target {target}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_owned)
        .collect()
}

#[test]
fn release_overrides_leave_the_fmu_libraries_alone() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let overridden = overridden_packages(&manifest);
    assert!(overridden.contains(&"packaging".to_owned()), "the overrides exist: {overridden:?}");
    for target in packaging::platforms::rust_targets() {
        let linked = linked_into_the_fmus(root, target);
        // The tree is the real one: the runtime, the linear algebra and libm are in it.
        for expected in ["fmu-plant", "fmu-runtime", "nalgebra", "libm"] {
            assert!(linked.contains(expected), "{expected} missing from {linked:?} ({target})");
        }
        let inside: Vec<&String> = overridden.iter().filter(|p| linked.contains(*p)).collect();
        assert!(
            inside.is_empty(),
            "[profile.release.package.X] overrides crates linked into an FMU library for {target}: {inside:?}"
        );
    }
}

#[test]
fn the_override_parser_reads_quoted_and_bare_names() {
    let m = "[profile.release]\nlto = 1\n[profile.release.package.zip]\n[profile.release.package.\"serde_json\"]\n";
    assert_eq!(overridden_packages(m), ["zip", "serde_json"]);
}
