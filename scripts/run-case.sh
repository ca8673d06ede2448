#!/usr/bin/env bash
# The main job: build both FMUs for this machine, run a paper case (default Case 1) in
# closed loop in fmpy, write CSV results and PNG plots into results/caseN/ (or --out DIR).
# Usage: bash scripts/run-case.sh [--case 1|2] [--stop T] [--step H] [--out DIR] [--no-plots]
#
# It installs and builds only what that needs: the Python venv's run level
# (scripts/setup-run.sh: fmpy, numpy, matplotlib; made while Cargo builds) and the libraries
# of this machine's platform alone (`cargo run --release -p packaging -- --host-only`), into
# target/fmu-host/. Those archives are NOT the release archives, which carry every platform:
# `cargo run --release -p packaging` writes them to target/fmu/ (after `bash
# scripts/setup.sh`, which installs the cross tools).
#
# Environment:
#   PYTHON=...        the Python to run scripts/run_case.py with, with the auvcmg package
#                     installed (pip install -e python); when set, no venv is made
#                     (default: .venv/bin/python, made by scripts/setup-run.sh)
#   FMUS_PACKAGED=1   run the release archives that the caller has packaged for this checkout
#                     (target/fmu, or $CARGO_TARGET_DIR/fmu) instead of building: the test
#                     suite sets it (scripts/test.sh packages every platform with
#                     RUSTFLAGS="-D warnings", and a cargo call with other RUSTFLAGS would
#                     recompile the whole workspace).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/cargo-env.sh"
cd "$root"
target="${CARGO_TARGET_DIR:-target}"
venv_pid=
if [ -z "${PYTHON:-}" ]; then
    # The venv is made while Cargo builds (pip waits on the network, Cargo on the cores).
    bash scripts/setup-run.sh &
    venv_pid=$!
    PYTHON="$root/.venv/bin/python"
fi
if [ "${FMUS_PACKAGED:-0}" = 1 ]; then
    fmu_dir="$target/fmu"
    for f in AuvCmgPlant.fmu FtcesoSmcController.fmu cases/Case1.json cases/Case2.json; do
        if [ ! -f "$fmu_dir/$f" ]; then
            echo "run-case.sh: FMUS_PACKAGED=1 but $fmu_dir/$f is missing (cargo run --release -p packaging)" >&2
            exit 2
        fi
    done
    echo "== FMUs already packaged (FMUS_PACKAGED=1): the release archives in $fmu_dir"
else
    fmu_dir="$target/fmu-host"
    echo "== building both FMUs for this machine only (cargo run --release -p packaging -- --host-only)"
    echo "   into $fmu_dir/: not the release archives (every platform: cargo run --release -p packaging, into $target/fmu/)"
    cargo run --release -q -p packaging -- --host-only 2> >(grep -v '^packaging: wrote ' >&2)
fi
if [ -n "$venv_pid" ]; then
    if ! wait "$venv_pid"; then
        echo "run-case.sh: making the Python venv failed (bash scripts/setup-run.sh)" >&2
        exit 1
    fi
fi
echo "== running the closed loop in fmpy"
"$PYTHON" scripts/run_case.py --fmu-dir "$fmu_dir" "$@"
