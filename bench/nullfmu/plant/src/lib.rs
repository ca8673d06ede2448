//! `NullAuvCmgPlant`: the variables and state count of `AuvCmgPlant` and a model that does nothing
//! (see `null_fmu_core`). Packaged by `cargo run --release -p fmu-bench --bin package-null`
//! into `target/bench/fmu-null/` for `scripts/bench.sh` only.

/// The null model.
pub type NullPlant = null_fmu_core::Null<null_fmu_core::OfPlant>;

fmu_runtime::export_fmi2!(NullPlant);
