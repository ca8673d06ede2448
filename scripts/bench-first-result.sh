#!/usr/bin/env bash
# Benchmark of the main job as a newcomer meets it: a fresh clone of this checkout's HEAD in
# a temporary folder, with an empty Cargo home (every crate downloaded from crates.io) and
# an empty pip cache (every wheel downloaded from PyPI), runs `bash scripts/run-case.sh`
# (Case 1, 60 s) and reports the seconds from the start to each step and to the first
# figure (fig03_attitude_position.png written). It measures; it asserts no time.
#
#   bash scripts/bench-first-result.sh [--doc [FILE]]
#       --doc: also rewrite the generated block of docs/PERFORMANCE.md "First result" (or of
#       FILE, a copy of it: scripts/regen-docs.sh --tiny)
#
# The rustup toolchain is the machine's (RUSTUP_HOME): a fresh machine has Rust already.
# What the clone cannot undo: Debian packages that are installed stay installed, and the
# main job uses none of them (it runs no apt-get).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
doc=
if [ "${1:-}" = --doc ]; then
    doc="${2:-$root/docs/PERFORMANCE.md}"
fi
work="$(mktemp -d "${TMPDIR:-/tmp}/first-result.XXXXXX")"
trap 'rm -rf "$work"' EXIT
rustup_home="$(rustup show home)"
git clone -q "$root" "$work/clone"
commit="$(git -C "$work/clone" rev-parse --short HEAD)"
log="$work/log"
sub() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", a - b }'; }
start=$(date +%s.%N)
(
    cd "$work/clone"
    env -u CARGO_TARGET_DIR -u PYTHON -u FMUS_PACKAGED -u VIRTUAL_ENV \
        CARGO_HOME="$work/cargo-home" RUSTUP_HOME="$rustup_home" PIP_CACHE_DIR="$work/pip-cache" \
        bash scripts/run-case.sh 2>&1
) | while IFS= read -r line; do
    printf '%7s %s\n' "$(sub "$(date +%s.%N)" "$start")" "$line"
done | tee "$log"
end=$(date +%s.%N)
fig="$work/clone/results/case1/fig03_attitude_position.png"
[ -f "$fig" ] || { echo "bench-first-result: no $fig" >&2; exit 1; }
first_fig=$(sub "$(stat -c %.9Y "$fig")" "$start")
total=$(sub "$end" "$start")
at() { grep -m1 -F "$1" "$log" | awk '{print $1}'; }
built=$(at "== running the closed loop in fmpy")
cores=$(nproc)
{
    echo "| step | seconds from the start |"
    echo "|---|---:|"
    echo "| FMUs built for this machine and the venv made (\`== running the closed loop\`) | ${built:-?} |"
    echo "| first figure written (fig03_attitude_position.png) | $first_fig |"
    echo "| all ten figures and the CSV written, command done | $total |"
    echo
    echo "Commit $commit, a fresh clone with an empty Cargo home and pip cache, $cores cores; load average at the end $(cut -d' ' -f1-3 /proc/loadavg)."
} > "$work/table.md"
echo
cat "$work/table.md"
if [ -n "$doc" ]; then
    "${PYTHON:-$root/.venv/bin/python}" "$root/scripts/docblock.py" "$doc" "scripts/bench-first-result.sh" <"$work/table.md"
fi
