//! Target 1 for the controller: random FMI call sequences (see `fuzz_support::fmi_calls`).
#![no_main]

use std::sync::LazyLock;

static API: LazyLock<fuzz_support::Api> =
    LazyLock::new(|| fuzz_support::api!(ftceso_smc_controller, ftceso_smc_controller::Controller, "h_int"));

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_support::fmi_calls(&API, data));
