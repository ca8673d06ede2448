#!/usr/bin/env bash
# The measured figures of docs/RELIABILITY.md, regenerated from the current build:
#   misuse    UPDATE_RELIABILITY_DOC=1 cargo test -p integration-tests --release --test misuse_table
#             -- --nocapture: rewrites the misuse table (the test's own generated section) and
#             records the tallies it prints (rows, calls, instances, recoveries, the outcomes
#             of the absurd values);
#   valgrind  bash scripts/valgrind.sh: memcheck's summary (about 75 s under valgrind);
#   fuzz      bash scripts/fuzz.sh $FUZZ_SECONDS (default 45; 6 targets): the per-target summary.
# Each part's output is kept in $CARGO_TARGET_DIR/reliability/<part>.out (default
# target/reliability/) and written into the part's generated block of the document.
#
#   bash scripts/reliability_doc.sh [--doc MD] [--from-logs] [part ...]
#
#   --doc MD      where the blocks go (default docs/RELIABILITY.md; the misuse test itself always
#                 rewrites its table in docs/RELIABILITY.md)
#   --from-logs   do not run anything: render the blocks from the kept outputs (e.g. after a
#                 scripts/test.sh run that was tee'd there, or to rewrite the page again)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/cargo-env.sh"
cd "$root"
py="${PYTHON:-$root/.venv/bin/python}"
target="${CARGO_TARGET_DIR:-target}"
case "$target" in /*) ;; *) target="$root/$target" ;; esac
logs="$target/reliability"
doc=docs/RELIABILITY.md
run=1
parts=()
while [ $# -gt 0 ]; do
    case "$1" in
    --doc) doc="$2"; shift ;;
    --from-logs) run=0 ;;
    misuse | valgrind | fuzz) parts+=("$1") ;;
    *) echo "reliability_doc.sh: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
done
[ ${#parts[@]} -gt 0 ] || parts=(misuse valgrind fuzz)
mkdir -p "$logs"

# block PART TITLE < lines: the lines as a text block, with when and on what they were measured.
block() {
    local part="$1" title="$2" body
    body="$(cat)"
    if [ -z "$body" ]; then
        echo "reliability_doc.sh: no figures in $logs/$part.out" >&2
        exit 1
    fi
    {
        if [ "$run" = 1 ]; then
            echo "$title, measured $(date -u -r "$logs/$part.out" +%Y-%m-%d) on $(nproc) CPUs (load average at the end $(cut -d' ' -f1-3 /proc/loadavg)):"
        else
            echo "$title, measured $(date -u -r "$logs/$part.out" +%Y-%m-%d):"
        fi
        echo
        echo '```text'
        echo "$body"
        echo '```'
    } | "$py" scripts/docblock.py "$doc" "scripts/reliability_doc.sh $part"
}

for part in "${parts[@]}"; do
    out="$logs/$part.out"
    case "$part" in
    misuse)
        if [ "$run" = 1 ]; then
            echo "== misuse table (rewrites its section of $doc)"
            UPDATE_RELIABILITY_DOC=1 cargo test -q -p integration-tests --release --test misuse_table -- --nocapture --test-threads=1 2>&1 | tee "$out"
        fi
        # Without cargo's progress dots and the lists of variables behind each count.
        sed -E 's/^\.+//' "$out" | grep -E "(misuse table|function x state matrix): [0-9]+ table rows|absurd values, |function x state cells" \
            | sed -E 's/: ([0-9]+) \(.*\)$/: \1/' | sort | block misuse "\`cargo test -p integration-tests --release --test misuse_table -- --nocapture\`"
        ;;
    valgrind)
        if [ "$run" = 1 ]; then
            echo "== valgrind"
            bash scripts/valgrind.sh 2>&1 | tee "$out"
        fi
        grep -E "^== valgrind memcheck:|ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|total heap usage|^valgrind.sh:" "$out" \
            | sed "s|$target/|target/|g; s|$root/||g" | block valgrind "\`bash scripts/valgrind.sh\`"
        ;;
    fuzz)
        secs="${FUZZ_SECONDS:-45}"
        if [ "$run" = 1 ]; then
            echo "== fuzzing, $secs s per target"
            bash scripts/fuzz.sh "$secs" 2>&1 | tee "$out"
        fi
        sed -n '/^== summary/,$p' "$out" | sed '1d; s/^   //' | sed "s|$root/||g" \
            | block fuzz "\`bash scripts/fuzz.sh $secs\`"
        ;;
    esac
done
