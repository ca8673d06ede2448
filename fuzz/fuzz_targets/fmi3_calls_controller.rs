//! Target 3 for the controller: random FMI 3.0 call sequences (Co-Simulation; its Model
//! Exchange instantiation must be refused), see `fuzz_support::fmi3::fmi3_calls`.
#![no_main]

use std::sync::LazyLock;

static API: LazyLock<fuzz_support::fmi3::Api3> =
    LazyLock::new(|| fuzz_support::api3!(ftceso_smc_controller, ftceso_smc_controller::Controller, "h_int"));

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_support::fmi3::fmi3_calls(&API, data));
