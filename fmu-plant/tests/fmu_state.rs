//! FMU state save/restore and serialization of the real plant through its exported C
//! functions (the suite is `fmu_host::fmu_state`).

use auv_cmg_plant::Plant as M;
use auv_cmg_plant::variables::{self as v, VARIABLES};
use fmu_host::fmu_state::{StateSuite, fmu_state_suite};
use fmu_host::raw::{ERROR, OK};
use fmu_runtime::vars::Causality;

fn suite() -> StateSuite<M> {
    StateSuite {
        functions: auv_cmg_plant::fmi2_exports::FUNCTIONS,
        instance_name: "plant",
        model_identifier: "AuvCmgPlant",
        n_variables: VARIABLES.len(),
        n_states: auv_cmg_plant::model::NS,
        output_vrs: output_vrs(),
        input_vrs: input_vrs(),
        input_at,
        model: std::marker::PhantomData,
    }
}

fn output_vrs() -> Vec<u32> {
    VARIABLES.iter().filter(|x| x.causality == Causality::Output).map(|x| x.vr).collect()
}

/// The gimbal-rate commands, the thrust and two external torques.
fn input_vrs() -> Vec<u32> {
    (0..4)
        .map(|i| (v::DELTA_DOT_CMD + i) as u32)
        .chain([v::TAU_U as u32, v::D_EXT as u32, v::D_EXT as u32 + 2])
        .collect()
}

/// Varying gimbal-rate commands, thrust and torques at step `s`.
fn input_at(s: f64) -> Vec<f64> {
    vec![0.3 * libm::sin(0.2 * s), -0.2 * libm::cos(0.13 * s), 0.1, -0.25 * libm::sin(0.07 * s), 5.0, 0.5, -0.3]
}

#[test]
fn fmu_state_save_restore_and_serialization_hold() {
    fmu_state_suite(&suite());
}

/// Regression: a huge communication step used to run for minutes inside fmi2DoStep.
#[test]
fn an_absurd_communication_step_is_refused_at_once() {
    let suite = suite();
    let fmu = suite.fmu();
    let inst = suite.initialized(&fmu);
    // 1e6 s at h_max = 1 ms is 1e9 internal steps: refused.
    assert_eq!(inst.do_step(0.0, 1e6), ERROR);
    // The instance is in the Error state with its time unchanged.
    assert_eq!(inst.last_successful_time(), (OK, 0.0));
}
