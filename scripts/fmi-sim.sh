#!/usr/bin/env bash
# Installs fmi-sim, the command-line simulator of the rust-fmi project (crates.io, the same
# author as the `fmi` crate this workspace uses), into <target>/tools/fmi-sim, once, and
# prints the path of its binary. 0.7.0 is the release built on fmi 0.8 (the workspace's);
# --locked builds it with its own Cargo.lock. The first build takes about 20 minutes on the
# 2-core machine (arrow); later calls only check the installed version (no network).
# tests/python/test_fmi_sim.py runs the binary and fails when it is missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
version="0.7.0"
target="${CARGO_TARGET_DIR:-$root/target}"
case "$target" in /*) ;; *) target="$root/$target" ;; esac
dir="$target/tools/fmi-sim"
if ! cargo install --list --root "$dir" 2>/dev/null | grep -qx "fmi-sim v$version:"; then
    echo "installing fmi-sim $version into $dir" >&2
    cargo install fmi-sim --locked --version "$version" --root "$dir" >&2
fi
echo "$dir/bin/fmi-sim"
