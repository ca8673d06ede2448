//! FMU state save/restore and serialization of the real controller through its exported C
//! functions (the shared body is `fmu-runtime/tests/common/fmu_state_body.rs`).

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmu_runtime::ffi::{fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2False, fmi2True};
use fmu_runtime::vars::Causality;
use ftceso_smc_controller::Controller as M;
use ftceso_smc_controller::fmi2_exports::{
    fmi2DeSerializeFMUstate, fmi2DoStep, fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2FreeFMUstate,
    fmi2FreeInstance, fmi2GetFMUstate, fmi2GetReal, fmi2Instantiate, fmi2Reset, fmi2SerializeFMUstate,
    fmi2SerializedFMUstateSize, fmi2SetFMUstate, fmi2SetReal, fmi2SetupExperiment,
};
use ftceso_smc_controller::variables::{self as v, VARIABLES};

const INSTANCE_NAME: &str = "controller";
const MODEL_IDENTIFIER: &str = "FtcesoSmcController";
const N_STATES: usize = ftceso_smc_controller::law::NS;

fn output_vrs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|x| x.causality == Causality::Output && x.ty == fmu_runtime::VarType::Real)
        .map(|x| x.vr)
        .collect()
}

/// The 14 measurements (q, nu1, nu2, delta).
fn input_vrs() -> Vec<u32> {
    (v::IN_Q..v::IN_DELTA + 4).map(|i| i as u32).collect()
}

/// A slowly turning measured attitude, rates, velocities and gimbal angles at step `s`.
fn input_at(s: f64) -> Vec<f64> {
    let a = 0.01 * s;
    let (co, sn) = (libm::cos(0.5 * a), libm::sin(0.5 * a));
    vec![
        0.6 * sn,
        0.3 * sn,
        0.74 * sn,
        co,
        1.0,
        0.01,
        -0.02,
        0.01,
        -0.02,
        0.03,
        0.2 * libm::sin(0.1 * s),
        -0.1,
        0.15,
        0.05,
    ]
}

include!("../../fmu-runtime/tests/common/fmu_state_body.rs");
