#!/usr/bin/env bash
# Runs each cargo-fuzz target of fuzz/ for a bounded time and reports the number of
# executions and any crash.
#
#   scripts/fuzz.sh [seconds per target, default 60] [target ...]
#
# Targets (default: all): fmi_calls_plant, fmi_calls_controller (random FMI 2.0 call
# sequences), fmi3_calls_plant, fmi3_calls_controller (random FMI 3.0 call sequences, with
# a shadow of the state machine: Co-Simulation and, for the plant, Model Exchange),
# deserialize_plant, deserialize_controller (random bytes to fmi2DeSerializeFMUstate; the
# FMI 3.0 deserialization is the same code with the FMI 3.0 token, and the fmi3 targets
# round-trip, corrupt and cross states). Inputs are read from fuzz/seeds/<target>/ (named seeds: real
# serialized states, regression inputs and call sequences written by
# `cargo run --manifest-path fuzz/Cargo.toml --example make_seeds`) and from the minimised
# corpus fuzz/corpus/<target>/; neither is written: new inputs go to
# fuzz/target/scratch-corpus/<target>/. With FUZZ_UPDATE_CORPUS=1 the new inputs are
# merged into fuzz/corpus/<target>/, which is then minimised with `cargo fuzz cmin`
# (greedy set cover over edges, so it stays at about a hundred small files). A crash leaves its input in
# fuzz/artifacts/<target>/ and makes the script exit 1 (after running every target).
# Without FUZZ_UPDATE_CORPUS=1 the run must leave every file git sees as it was (`git
# status` before and after; new inputs and crashes go to ignored directories only): the
# script exits 1 otherwise.
#
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz --locked`;
# scripts/test.sh installs it when missing).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root/fuzz"

# What git sees (tracked changes and untracked, not ignored files), to compare after the run.
git_state() {
    git -C "$root" status --porcelain=v1 --untracked-files=all 2>/dev/null || echo "(not a git checkout)"
}
git_before="$(git_state)"

seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(fmi_calls_plant fmi_calls_controller fmi3_calls_plant fmi3_calls_controller deserialize_plant deserialize_controller)
fi

if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz.sh: cargo-fuzz with the nightly toolchain is needed: rustup toolchain install nightly && cargo install cargo-fuzz" >&2
    exit 2
fi

echo "== building the fuzz targets (release, debug assertions, AddressSanitizer)"
for t in "${targets[@]}"; do
    cargo +nightly fuzz build "$t" 2>&1 | grep -vE "^\s+(Compiling|Finished)" || true
done

status=0
summary=()
for t in "${targets[@]}"; do
    scratch="target/scratch-corpus/$t"
    rm -rf "$scratch"
    mkdir -p "$scratch" "corpus/$t" "seeds/$t" "artifacts/$t"
    log="target/scratch-corpus/$t.log"
    echo "== fuzzing $t for $seconds s"
    rc=0
    cargo +nightly fuzz run "$t" "$scratch" "corpus/$t" "seeds/$t" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 >"$log" 2>&1 || rc=$?
    runs="$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' | tail -1)"
    secs="$(grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$log" | grep -oE 'in [0-9]+' | grep -oE '[0-9]+' | tail -1)"
    cov="$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)"
    rss="$(grep -oE 'stat::peak_rss_mb: *[0-9]+' "$log" | grep -oE '[0-9]+$' | tail -1)"
    seeds="$(find "corpus/$t" "seeds/$t" -type f | wc -l)"
    new="$(find "$scratch" -type f | wc -l)"
    if [ "$rc" -eq 0 ]; then
        line="$t: ${runs:-?} executions in ${secs:-$seconds} s, ${cov:-cov ?}, peak RSS ${rss:-?} MB, seeds+corpus $seeds files (+$new new), no crash"
    else
        status=1
        artifact="$(grep -oE 'Test unit written to [^ ]+' "$log" | tail -1 | sed 's/Test unit written to //')"
        reason="$(grep -E 'invariant broken|panicked at|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)' "$log" | head -2 | tr '\n' ' ')"
        line="$t: CRASH after ${runs:-?} executions: $reason; input: ${artifact#"$root/"}; log: fuzz/$log"
    fi
    echo "   $line"
    summary+=("$line")
    if [ "${FUZZ_UPDATE_CORPUS:-0}" = "1" ] && [ "$rc" -eq 0 ]; then
        echo "== merging and minimising corpus/$t"
        cp -n "$scratch"/* "corpus/$t"/ 2>/dev/null || true
        cargo +nightly fuzz cmin "$t" "corpus/$t" -- -set_cover_merge=1 -use_counters=0 \
            >"target/scratch-corpus/$t.cmin.log" 2>&1
        echo "   corpus/$t: $(find "corpus/$t" -type f | wc -l) files, $(du -sk "corpus/$t" | cut -f1) KiB"
    fi
done

echo "== summary"
printf '   %s\n' "${summary[@]}"
if [ "${FUZZ_UPDATE_CORPUS:-0}" != "1" ]; then
    git_after="$(git_state)"
    if [ "$git_after" != "$git_before" ]; then
        echo "fuzz.sh: the run changed files git sees (the corpus and seeds must only be read):" >&2
        diff <(echo "$git_before") <(echo "$git_after") >&2 || true
        status=1
    else
        echo "   git status unchanged by the run (corpus and seeds only read)"
    fi
fi
exit "$status"
