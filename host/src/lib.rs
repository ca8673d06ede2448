//! Everything that loads and drives the packaged FMUs (`target/fmu/<ModelIdentifier>.fmu`,
//! see [`paths`]) from Rust, as a user or a master gets them. The integration tests
//! (`tests/`), the benchmarks (`bench/`) and the tools in `src/bin/` are built on it.
//!
//! - [`paths`]: where the packaged FMUs are;
//! - [`wiring`]: which outputs of one FMU feed which inputs of the other, the step and
//!   length of the paper's Case 1;
//! - [`table`]: the runtime's `fmi2*` function table ([`fmu_runtime::ffi::Functions`], all
//!   44 functions under the standard's types) resolved from a loaded library;
//! - [`raw`]: the C ABI of one FMU: a packaged `.fmu` unzipped and its library opened
//!   ([`raw::RawFmu::load`]) or a model crate linked into the process
//!   ([`raw::RawFmu::linked`]), one component per [`raw::RawInstance`], every call
//!   returning its plain `fmi2Status`, NULL pointers and Model Exchange calls included;
//! - [`raw3`]: the FMI 3.0 C ABI of the same library (all 75 `fmi3*` functions,
//!   [`raw3::Functions3`]), a recording `fmi3LogMessageCallback`, one instance per
//!   [`raw3::Instance3`], and the Case 1 loop on arrays ([`raw3::ClosedLoop3`]);
//! - [`closed_loop`]: the one C-ABI closed loop of both FMUs ([`closed_loop::ClosedLoop`],
//!   the master of `python/auvcmg/loop.py`, timed by the benches) and [`closed_loop::run_with`]
//!   with parameters, hooks and recording, for the memory, concurrency, platform and fault
//!   checks;
//! - [`campaign`]: the compiled campaign master, one run of `auvcmg.campaign` call for
//!   call as its FMPy master (the `campaign-master` binary);
//! - [`native`]: the same model code called directly (`physics::advance`, `law::advance`,
//!   `law::outputs`), without FMI, and the same closed loop ([`native::ClosedLoop`]; a run
//!   of given parameters sample by sample, [`native::run_recorded`]);
//! - [`linearize`]: the plant linearized through its Model Exchange interface and
//!   `fmi2GetDirectionalDerivative` at two trim points (A, B, C, D, eigenvalues, modes;
//!   the `linearize` binary, docs/LINEARIZATION.md);
//! - [`metrics`]: the metrics of a native closed-loop run ([`metrics::Metrics`],
//!   [`metrics::run_metrics`]; definitions in docs/GAINS.md), the one Rust metrics module,
//!   used by `study`;
//! - [`sim`]: import through the `fmi` crate, value references by name, and a fixed-step
//!   co-simulation loop (a second, independent import for the lifecycle tests);
//! - [`sim3`]: the FMI 3.0 editions through the `fmi` crate's FMI 3.0 import (variables,
//!   elements of arrays by the FMI 2.0 names, start values, Co-Simulation instances), for
//!   `cross_master`;
//! - [`cross_master`]: an independent fixed-step master of the closed loop on the `fmi`
//!   crate, both editions (the `cross_master` binary, `scripts/cross_check.py`);
//! - [`me_master`]: the plant through Model Exchange with the master's own RK4 on the `fmi`
//!   crate (the `me_master` binary, `host/tests/me_agreement.rs`);
//! - [`recording`]: a recording `fmi2CallbackLogger` (C, see `src/c/`) and a capture of the
//!   `fmi` crate's own logger;
//! - [`doc_section`]: a generated section of a document, checked or rewritten by the test
//!   that generates it;
//! - [`md`]: the variables of a model description with every attribute (min, max, ...),
//!   for tests that loop over them;
//! - [`fmu_state`]: the FMU-state suite of a model (save/restore, serialization, refused
//!   arguments), one generic function the model crates' tests call.
//!
//! `unsafe` is in [`table`], [`raw`], [`raw3`] and [`recording`] only: everything else calls the FMUs
//! through [`raw::RawInstance`]'s safe methods.
//!
//! Binaries: `campaign-master` (one campaign run: a request on stdin, the records on
//! stdout, [`campaign`]), `closed_loop_c_abi` (the C-ABI loop under valgrind, `scripts/valgrind.sh`),
//! `cross_master` (an independent master on the `fmi` crate, `scripts/cross_check.py`),
//! `me_master` (the plant through Model Exchange with the master's own RK4, on the `fmi`
//! crate; open loop or the Case 1 loop), `linearize` (docs/LINEARIZATION.md),
//! `run_plant_csv` (the plant driven from a CSV file), `profile-loop` (the Case 1 loop for
//! a profiler, docs/PERFORMANCE.md), `study` (the native research tool of docs/MOMENTUM.md
//! and docs/GAINS.md: closed-loop runs, metrics, momentum budget, workspace, J0 and
//! chattering scans).

pub mod campaign;
pub mod closed_loop;
pub mod cross_master;
pub mod doc_section;
pub mod fmu_state;
pub mod linearize;
pub mod md;
pub mod me_master;
pub mod metrics;
pub mod native;
pub mod paths;
pub mod raw;
pub mod raw3;
pub mod recording;
pub mod sim;
pub mod sim3;
pub mod table;
pub mod wiring;
