//! Target 2 for the plant: random bytes to fmi2DeSerializeFMUstate (see
//! `fuzz_support::deserialize`).
#![no_main]

use std::sync::LazyLock;

struct Shared {
    api: fuzz_support::Api,
    d: fuzz_support::Deserializer,
}

static SHARED: LazyLock<Shared> = LazyLock::new(|| {
    let api = fuzz_support::api!(auv_cmg_plant, auv_cmg_plant::Plant, "h_max");
    let d = fuzz_support::Deserializer::new(&api);
    Shared { api, d }
});

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_support::deserialize(&SHARED.api, &SHARED.d, data));
