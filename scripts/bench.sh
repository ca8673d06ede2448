#!/usr/bin/env bash
# The performance figures of docs/PERFORMANCE.md, printed as one table:
# 1. packages the FMUs (target/fmu) and the do-nothing FMUs (target/bench/fmu-null);
# 2. criterion benchmarks (bench/benches/fmi.rs): plant and controller fmi2DoStep and the
#    Case 1 closed loop (60 s at 1 ms) through the C ABI of the packaged FMUs against the
#    same model code called natively;
# 3. the Case 1 closed loop in fmpy on the real and on the do-nothing FMUs;
# 4. the numpy implementation of the closed loop (tests/python/oracle) at the same step;
# 5. one campaign (8 runs of 60 s) with FMPy's and the compiled master, serially and on dask
#    (LocalCluster of 1 and 2 workers, `dask scheduler` + 2 `dask worker` on loopback;
#    about 3 minutes, both cores);
# 6. scripts/bench_table.py table.
# Modest CPU use (one core but step 5; warm-up 1 s, measurement 3 s). Extra arguments go to criterion,
# e.g. `bash scripts/bench.sh plant_step` runs one group only.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/cargo-env.sh"
cd "$root"
if [ -z "${PYTHON:-}" ]; then
    bash scripts/setup.sh
    PYTHON="$root/.venv/bin/python"
fi

echo "== packaging (target/fmu, target/bench/fmu-null)"
cargo run --release -q -p packaging
cargo run --release -q -p fmu-bench --bin package-null
echo "== criterion"
cargo bench -q -p fmu-bench --bench fmi -- --warm-up-time 1 --measurement-time 3 "$@"
echo "== fmpy: real vs do-nothing FMUs"
"$PYTHON" scripts/bench_table.py fmpy
echo "== numpy closed loop"
"$PYTHON" scripts/bench_table.py numpy
echo "== campaign: FMPy's and the compiled master, serial and on dask"
cargo build --release -q -p fmu-host --bin campaign-master
"$PYTHON" scripts/bench_table.py campaign
echo "== table"
"$PYTHON" scripts/bench_table.py table
