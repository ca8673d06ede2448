#!/usr/bin/env bash
# The main job: build and package both FMUs, run a paper case (default Case 1) in closed
# loop in fmpy, write CSV results and PNG plots into results/caseN/.
# Usage: bash scripts/run-case.sh [--case 1|2] [--stop T] [--step H] [--out DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
echo "== building and packaging the FMUs"
cargo run --release -q -p packaging
echo "== running the closed loop in fmpy"
"$root/.venv/bin/python" scripts/run_case.py "$@"
