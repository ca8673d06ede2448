//! The do-nothing FMUs mirror the real ones: the same variables (name, value reference,
//! type, causality, variability, start, min/max) and the same number of states.

use fmu_runtime::Model;
use fmu_runtime::vars::Variable;

fn same(null: &[Variable], real: &[Variable], what: &str) {
    assert_eq!(null.len(), real.len(), "{what}: number of variables");
    for (n, r) in null.iter().zip(real) {
        let key = |v: &Variable| (v.name, v.vr, v.ty, v.causality, v.variability, v.initial, v.min, v.max);
        assert_eq!(key(n), key(r), "{what}");
        if r.has_start() {
            assert_eq!(n.start.to_bits(), r.start.to_bits(), "{what}: start of {}", r.name);
        }
    }
}

#[test]
fn null_models_mirror_the_real_ones() {
    same(null_fmu_core::plant_table(), auv_cmg_plant::Plant::variables(), "plant");
    same(null_fmu_core::controller_table(), ftceso_smc_controller::Controller::variables(), "controller");
    assert_eq!(null_fmu_core::PLANT_STATES, auv_cmg_plant::Plant::state_names().len());
    assert_eq!(null_fmu_core::CONTROLLER_STATES, ftceso_smc_controller::Controller::state_names().len());
}
