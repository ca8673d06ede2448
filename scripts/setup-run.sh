#!/usr/bin/env bash
# Installs what the main job (scripts/run-case.sh) needs beyond Rust and Python, and nothing
# else: a Python venv in .venv at the run level (requirements-run.txt: fmpy, numpy,
# matplotlib; and the auvcmg package, python/, editable). A venv that scripts/setup.sh made
# (the full level) serves as it is. No apt-get, no cross tools, no test tools: those are the
# test suite's (scripts/setup.sh). Safe to run again; decisions in scripts/venv.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/venv.sh
source "$root/scripts/venv.sh"
venv_make "$root/.venv" "$root" run
