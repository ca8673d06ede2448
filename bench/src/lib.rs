//! Benchmark helpers (see `docs/PERFORMANCE.md`, `scripts/bench.sh`). The closed loops
//! they measure, through the C ABI of the packaged FMUs and natively, are
//! `fmu_host::closed_loop` and `fmu_host::native`; this crate adds what only the benchmarks use.
//!
//! The benchmarks themselves are in `benches/fmi.rs`; `src/bin/package-null.rs` packages
//! the do-nothing FMUs of `nullfmu/` for the fmpy comparison.

use std::path::PathBuf;

/// A gimbal-rate command for the single-step benchmarks of the plant (rad/s): small,
/// so that an open-loop run of any length stays bounded.
pub const PLANT_BENCH_CMD: [f64; 4] = [0.1, -0.05, 0.08, -0.02];

/// Where `cargo run --release -p fmu-bench --bin package-null` writes the do-nothing FMUs
/// (under the real FMUs' file names, so that `python/auvcmg/loop.py` runs them
/// unchanged; their model identifiers are `Null...`). Not `target/fmu`, whose every
/// `.fmu` the test suite validates.
pub fn null_fmu_dir() -> PathBuf {
    fmu_host::paths::target_dir().join("bench").join("fmu-null")
}
