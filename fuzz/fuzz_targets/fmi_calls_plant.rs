//! Target 1 for the plant: random FMI call sequences (see `fuzz_support::fmi_calls`).
#![no_main]

use std::sync::LazyLock;

static API: LazyLock<fuzz_support::Api> =
    LazyLock::new(|| fuzz_support::api!(auv_cmg_plant, auv_cmg_plant::Plant, "h_max"));

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_support::fmi_calls(&API, data));
