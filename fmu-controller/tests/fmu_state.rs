//! FMU state save/restore and serialization of the real controller through its exported C
//! functions (the suite is `fmu_host::fmu_state`).

use fmu_host::fmu_state::{StateSuite, fmu_state_suite};
use fmu_runtime::vars::Causality;
use ftceso_smc_controller::Controller as M;
use ftceso_smc_controller::variables::{self as v, VARIABLES};

fn suite() -> StateSuite<M> {
    StateSuite {
        functions: ftceso_smc_controller::fmi2_exports::FUNCTIONS,
        instance_name: "controller",
        model_identifier: "FtcesoSmcController",
        n_variables: VARIABLES.len(),
        n_states: ftceso_smc_controller::law::NS,
        output_vrs: output_vrs(),
        input_vrs: input_vrs(),
        input_at,
        model: std::marker::PhantomData,
    }
}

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

#[test]
fn fmu_state_save_restore_and_serialization_hold() {
    fmu_state_suite(&suite());
}
