#!/usr/bin/env bash
# Valgrind memcheck over both packaged FMUs driven through their C ABI only
# (host/src/bin/closed_loop_c_abi.rs), first through the fmi2* symbols, then through the
# fmi3* symbols of the same libraries (the library of target/fmu/<Model>.fmu is the one of
# the FMI 3.0 archive): the Case 1 closed loop (in FMI 3.0 on arrays, bit-identical to FMI
# 2.0 at every step), 1000 instantiate/free cycles of each FMU (FMI 3.0: 100, Co-Simulation
# for both, Model Exchange too for the plant) and 1000 FMU state
# save/serialize/deserialize/restore/free cycles of each, per standard. Fails on any
# memcheck error and on any definitely lost byte.
#
#   scripts/valgrind.sh [closed_loop_c_abi arguments, e.g. --seconds 5 --cycles 1000]
#
# The valgrind log is written to $CARGO_TARGET_DIR/valgrind/closed_loop_c_abi.log (default
# target/valgrind/...).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/cargo-env.sh"
cd "$root"
target="${CARGO_TARGET_DIR:-target}"
case "$target" in /*) ;; *) target="$root/$target" ;; esac

command -v valgrind >/dev/null || { echo "valgrind.sh: valgrind is not installed" >&2; exit 2; }

echo "== packaging (the workload loads the .so files from the packaged FMUs)"
cargo run --release -q -p packaging >/dev/null
echo "== building closed_loop_c_abi"
cargo build --release -q -p fmu-host --bin closed_loop_c_abi
bin="$target/release/closed_loop_c_abi"

mkdir -p "$target/valgrind"
log="$target/valgrind/closed_loop_c_abi.log"
args=("$@")
if [ ${#args[@]} -eq 0 ]; then
    # FMI 3.0 instantiations render the FMI 3.0 model description for the token, which is
    # slow under valgrind: 100 cycles each (about 25 s) instead of 1000 (about 4 min).
    args=(--seconds 5 --step 0.001 --cycles 1000 --cycles3 100 --state-cycles 1000)
fi
echo "== valgrind memcheck: closed_loop_c_abi ${args[*]}"
status=0
valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite \
    --show-leak-kinds=definite,indirect --error-exitcode=1 --track-origins=yes \
    --log-file="$log" "$bin" "${args[@]}" || status=$?
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|total heap usage" "$log" | sed 's/^==[0-9]*== */   /'
if [ "$status" -ne 0 ]; then
    echo "valgrind.sh: FAILED (exit $status); full log: $log" >&2
    exit "$status"
fi
echo "valgrind.sh: no memcheck error, no definitely lost byte (log: $log)"
