#!/usr/bin/env bash
# The whole test suite: formatting and lints, packaging, the Rust tests (unit, physics,
# through the zipped FMUs with the fmi crate), fmpy validate, and the Python tests.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
py="$root/.venv/bin/python"

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
RUSTFLAGS="${RUSTFLAGS:-} -D warnings" cargo clippy --workspace --all-targets --release -- -D warnings
echo "== packaging"
RUSTFLAGS="${RUSTFLAGS:-} -D warnings" cargo run --release -q -p packaging
echo "== fmpy validate"
for fmu in target/fmu/*.fmu; do
    "$root/.venv/bin/fmpy" validate "$fmu"
done
echo "== cargo test"
RUSTFLAGS="${RUSTFLAGS:-} -D warnings" cargo test --workspace --release
echo "== pytest"
REQUIRE_FMUS=1 "$py" -m pytest tests/python -q
echo "== valgrind memcheck (closed loop, instantiate/free and FMU state cycles through the C ABI)"
bash scripts/valgrind.sh
