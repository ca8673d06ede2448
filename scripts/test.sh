#!/usr/bin/env bash
# The whole test suite: formatting and lints (the workspace and the fuzz workspace),
# packaging for every platform (linux64, win64, win32, darwin64: the cross tools come from
# setup.sh; every library is checked as it is packaged), the Rust tests (unit, physics,
# through the zipped FMUs with the fmi crate; the win64 and win32 closed loops under Wine,
# bit for bit against linux64; the linux64 closed loop in a debootstrapped Debian bullseye
# userland (glibc 2.31), bit for bit; the checks of every platform's library in the archives),
# fmpy validate, the Python tests, valgrind memcheck, and the fuzz targets for a bounded
# time. (fmi-sim is not in the suite: building it takes about 20 minutes; docs/FMI3.md
# gives its command, tests/python/fmi_sim_check.py.)
#
#   FUZZ_SECONDS=45   seconds per fuzz target (6 targets); 0 skips the fuzz run (not the
#                     fuzz workspace's fmt and clippy)
#
# The fuzz run needs the nightly toolchain (rustup) and cargo-fuzz; cargo-fuzz is
# installed from crates.io (pinned, --locked) when missing. It fails on any crash and on
# any change to the files git tracks (the corpus and seeds are only read).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
source scripts/cargo-env.sh
# Each step says when it starts, in seconds since the suite began (CI's time budget).
step() { echo "== $* (at $SECONDS s)"; }
py="$root/.venv/bin/python"
fuzz_seconds="${FUZZ_SECONDS:-45}"
# The cargo-fuzz release known to build with the toolchains of CI (stable 1.95, nightly).
cargo_fuzz_version="0.13.2"

if ! cargo +nightly --version >/dev/null 2>&1; then
    step "installing the nightly toolchain (fuzz workspace: clippy, cargo-fuzz)"
    rustup toolchain install nightly --profile minimal --component clippy
fi

step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo fmt --check (fuzz workspace)"
cargo fmt --manifest-path fuzz/Cargo.toml -- --check
step "cargo clippy"
cargo clippy --workspace --all-targets --release -- -D warnings
step "cargo clippy (fuzz workspace, nightly)"
(cd fuzz && cargo +nightly clippy --all-targets -- -D warnings)
step "packaging (FMI 2.0 and FMI 3.0 archives: linux64, aarch64-linux, win64, win32, darwin64)"
cargo run --release -q -p packaging
step "fmpy validate"
for fmu in target/fmu/*.fmu target/fmu/fmi3/*.fmu; do
    "$root/.venv/bin/fmpy" validate "$fmu"
done
step "older userland (debootstrap of Debian bullseye, once per target directory)"
bash scripts/old-userland.sh
step "cargo test"
cargo test --workspace --release
step "pytest"
REQUIRE_FMUS=1 "$py" -m pytest tests/python -q
step "valgrind memcheck (closed loop, instantiate/free and FMU state cycles through the C ABI)"
bash scripts/valgrind.sh
if [ "$fuzz_seconds" != 0 ]; then
    if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
        step "installing cargo-fuzz $cargo_fuzz_version"
        cargo install cargo-fuzz --version "$cargo_fuzz_version" --locked
    fi
    step "fuzzing: 6 targets x $fuzz_seconds s (fails on a crash or a changed tracked file)"
    bash scripts/fuzz.sh "$fuzz_seconds"
fi
