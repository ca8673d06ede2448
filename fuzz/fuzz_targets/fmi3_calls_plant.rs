//! Target 3 for the plant: random FMI 3.0 call sequences, Co-Simulation and Model Exchange
//! (see `fuzz_support::fmi3::fmi3_calls`).
#![no_main]

use std::sync::LazyLock;

static API: LazyLock<fuzz_support::fmi3::Api3> =
    LazyLock::new(|| fuzz_support::api3!(auv_cmg_plant, auv_cmg_plant::Plant, "h_max"));

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_support::fmi3::fmi3_calls(&API, data));
