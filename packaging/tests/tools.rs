//! The tools of a full packaging run (`packaging::tools`): a machine that lacks them gets
//! one message, before any build, naming each missing tool with the command that installs
//! it (regression: a clone without `.venv` stopped with `cannot run cargo-zigbuild: No such
//! file or directory` and no hint); a machine that `scripts/setup.sh` set up lacks none.

use packaging::Workspace;
use std::path::Path;
use std::process::Command;

#[test]
fn a_machine_without_the_cross_tools_is_told_what_installs_each() {
    // PATH holds cargo and rustc alone (no rustup, mingw-w64, llvm-lipo or cargo-zigbuild),
    // and the venv's cargo-zigbuild is replaced by a path that does not exist.
    let cargo = Path::new(env!("CARGO"));
    let bin = tempfile_dir();
    for tool in ["cargo", "rustc"] {
        let src = cargo.with_file_name(tool);
        assert!(src.is_file(), "{} next to cargo", src.display());
        std::os::unix::fs::symlink(&src, bin.join(tool)).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_packaging"))
        .env("PATH", &bin)
        .env("CARGO_ZIGBUILD", bin.join("no-such-cargo-zigbuild"))
        .env_remove("LLVM_LIPO")
        .env_remove("PACKAGING_HOST_ONLY")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "packaging succeeded without the cross tools:\n{err}");
    for needle in [
        "cargo-zigbuild",
        "x86_64-w64-mingw32-gcc",
        "apt-get install gcc-mingw-w64-x86-64",
        "i686-w64-mingw32-gcc",
        "apt-get install gcc-mingw-w64-i686",
        "llvm-lipo",
        "apt-get install llvm",
        "bash scripts/setup.sh",
        "cargo run --release -p packaging -- --host-only",
    ] {
        assert!(err.contains(needle), "the message lacks {needle:?}:\n{err}");
    }
    assert!(!err.contains("packaging: building for"), "a build started before the check:\n{err}");
    assert!(!err.contains("No such file or directory"), "a bare OS error instead of the check:\n{err}");
    let _ = std::fs::remove_dir_all(&bin);
}

#[test]
fn a_machine_after_setup_lacks_no_tool() {
    // scripts/test.sh runs scripts/setup.sh before the tests.
    let ws = Workspace::locate().unwrap();
    let missing = packaging::tools::missing(&ws);
    assert!(missing.is_empty(), "{}", packaging::tools::message(&missing));
}

fn tempfile_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("packaging-tools-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
