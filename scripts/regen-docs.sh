#!/usr/bin/env bash
# Regenerates every measured document from the current build, in one command:
#
#   document              generator (each can be run alone)                          wall time*
#   docs/CLAIMS.md,       .venv/bin/python scripts/claims.py
#     docs/claims.json                                                               (5-20 s)
#   docs/MOMENTUM.md      .venv/bin/python scripts/momentum_doc.py                     ~1.5 min
#   docs/CROSS-TOOL.md,   .venv/bin/python scripts/cross_check.py --rebaseline          ~3-5 min
#     reference/          (all masters, both cases; re-baselines reference/, then --doc)
#   docs/PERFORMANCE.md   bash scripts/bench.sh, then scripts/bench_table.py table --doc ~7 min
#     ("First result")    bash scripts/bench-first-result.sh --doc (a fresh clone's main    ~2-3 min
#                         job, crates and wheels downloaded)
#   docs/RELIABILITY.md   bash scripts/reliability_doc.sh (misuse table, valgrind, fuzz) ~10 min
#   docs/CAMPAIGN.md      bash scripts/campaign-study.sh (574 runs, compiled master)      ~5 min
#   docs/LINEARIZATION.md, cargo run --release -p fmu-host --bin linearize              (~1 s)
#     docs/linearization.json
#                                        * on the 2-core machine, idle, with the build done
#
#   bash scripts/regen-docs.sh [--only claims,momentum,cross,perf,first-result,reliability,campaign,linearization]
#   bash scripts/regen-docs.sh --tiny     # every generator on a tiny configuration, into
#                                         # copies of the documents (target/regen-tiny/);
#                                         # tests the machinery, changes no document
#
# The order matters: cross_check.py --rebaseline packages the FMUs again with the new
# references inside, so the campaign (which records the FMUs' SHA-256) runs after it.
# The hand-written prose around the generated blocks is not rewritten: read the diff
# (`git diff docs/ reference/`) for prose that the new figures contradict.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/cargo-env.sh"
cd "$root"
only="claims,momentum,cross,perf,first-result,reliability,campaign,linearization"
tiny=0
while [ $# -gt 0 ]; do
    case "$1" in
    --only) only="$2"; shift ;;
    --tiny) tiny=1 ;;
    *) echo "regen-docs.sh: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
done
want() { case ",$only," in *",$1,"*) return 0 ;; esac; return 1; }

if [ -z "${PYTHON:-}" ]; then
    bash scripts/setup.sh
    PYTHON="$root/.venv/bin/python"
fi
export PYTHON
py="$PYTHON"
target="${CARGO_TARGET_DIR:-target}"
times=()
step() {  # step NAME COMMAND...: runs it and records its wall time
    local name="$1" t0=$SECONDS
    shift
    echo "== $name: $*"
    "$@"
    times+=("$name: $((SECONDS - t0)) s")
}

echo "== packaging"
cargo run --release -q -p packaging

if [ "$tiny" = 1 ]; then
    tmp="$target/regen-tiny"
    rm -rf "$tmp"
    mkdir -p "$tmp"
    cp docs/CLAIMS.md docs/claims.json docs/MOMENTUM.md docs/CROSS-TOOL.md docs/PERFORMANCE.md \
        docs/RELIABILITY.md docs/CAMPAIGN.md docs/LINEARIZATION.md docs/linearization.json "$tmp/"
    want claims && step claims "$py" scripts/claims.py --stop 2 --out "$tmp/CLAIMS.md" --json "$tmp/claims.json"
    want momentum && step momentum "$py" scripts/momentum_doc.py --quick --doc "$tmp/MOMENTUM.md"
    # Renders the committed references only (a re-baseline takes minutes and rewrites reference/).
    want cross && step cross "$py" scripts/cross_check.py --doc "$tmp/CROSS-TOOL.md"
    if want perf; then
        if [ -d "$target/criterion/case1_closed_loop_60s" ]; then
            step perf "$py" scripts/bench_table.py table --doc "$tmp/PERFORMANCE.md"
        else
            echo "== perf: NOT TESTED: no criterion results in $target/criterion (bash scripts/bench.sh makes them)"
        fi
    fi
    if want reliability; then
        if [ -f "$target/reliability/misuse.out" ]; then
            step reliability bash scripts/reliability_doc.sh --from-logs --doc "$tmp/RELIABILITY.md"
        else
            echo "== reliability: NOT TESTED: no kept outputs in $target/reliability (bash scripts/reliability_doc.sh makes them)"
        fi
    fi
    want first-result && step first-result bash scripts/bench-first-result.sh --doc "$tmp/PERFORMANCE.md"
    want campaign && step campaign bash scripts/campaign-study.sh --tiny --out-dir "$tmp/campaign" --doc "$tmp/CAMPAIGN.md"
    want linearization && step linearization cargo run --release -q -p fmu-host --bin linearize -- \
        --doc "$tmp/LINEARIZATION.md" --json "$tmp/linearization.json" >/dev/null
    echo "== changed in the copies ($tmp):"
    for f in "$tmp"/*.md "$tmp"/claims.json "$tmp"/linearization.json; do
        base="$(basename "$f")"
        src="docs/$base"
        n="$(diff "$src" "$f" | grep -c '^[<>]' || true)"
        echo "   $base: $n lines differ from $src"
    done
else
    want claims && step claims "$py" scripts/claims.py
    want momentum && step momentum "$py" scripts/momentum_doc.py
    want cross && step cross "$py" scripts/cross_check.py --rebaseline
    if want perf; then
        step perf-bench bash scripts/bench.sh
        step perf-doc "$py" scripts/bench_table.py table --doc
    fi
    want first-result && step first-result bash scripts/bench-first-result.sh --doc
    want reliability && step reliability bash scripts/reliability_doc.sh
    want campaign && step campaign bash scripts/campaign-study.sh
    want linearization && step linearization cargo run --release -q -p fmu-host --bin linearize -- >/dev/null
fi
echo "== wall times"
printf '   %s\n' "${times[@]}"
