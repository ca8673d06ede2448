//! Helpers for the integration tests in `tests/tests/` and for the `run_plant_csv` binary.
//!
//! Everything here works on the *packaged* FMU (`target/fmu/<ModelIdentifier>.fmu`, see
//! [`paths`]), as a user or a master gets it:
//! - [`sim`]: import through the `fmi` crate, value references by name, and a fixed-step
//!   co-simulation loop;
//! - [`raw`]: the C ABI through `libloading`, for the calls the `fmi` crate cannot make;
//! - [`recording`]: a recording `fmi2CallbackLogger` (C, see `src/c/`) and a capture of the
//!   `fmi` crate's own logger;
//! - [`md`]: the variables of a model description with every attribute (min, max, ...),
//!   for tests that loop over them;
//! - [`closed_loop`]: the closed loop of both FMUs through the raw C ABI (the master of
//!   `scripts/closed_loop.py`), for the memory and concurrency checks.

pub mod closed_loop;
pub mod md;
pub mod paths;
pub mod raw;
pub mod recording;
pub mod sim;
