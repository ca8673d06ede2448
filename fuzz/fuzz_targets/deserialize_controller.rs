//! Target 2 for the controller: random bytes to fmi2DeSerializeFMUstate (see
//! `fuzz_support::deserialize`).
#![no_main]

use std::sync::LazyLock;

struct Shared {
    api: fuzz_support::Api,
    d: fuzz_support::Deserializer,
}

static SHARED: LazyLock<Shared> = LazyLock::new(|| {
    let api = fuzz_support::api!(ftceso_smc_controller, ftceso_smc_controller::Controller, "h_int");
    let d = fuzz_support::Deserializer::new(&api);
    Shared { api, d }
});

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_support::deserialize(&SHARED.api, &SHARED.d, data));
