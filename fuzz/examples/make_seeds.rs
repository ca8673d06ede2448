//! Writes the seed inputs of the fuzz targets:
//!
//! - `deserialize_<fmu>/state-<mode>.bin`: real serialized FMU states of this build of each
//!   FMU, saved in Instantiated, InitializationMode, StepComplete (after a few steps with
//!   inputs and changed parameters) and Terminated;
//! - `deserialize_<fmu>/regress-*.bin`: the non-canonical bytes the fuzzer found accepted
//!   before the fix in `fmu-runtime/src/state.rs` (see
//!   `deserialize_refuses_non_canonical_bytes_found_by_fuzzing`), rebuilt for this build:
//!   a non-zero stop time without the stop-time flag, a non-zero model state without the
//!   model flag, StepComplete without a model;
//! - `fmi_calls_<fmu>/<name>.bin`: call sequences in the encoding of
//!   `fuzz_support::fmi_calls` (a full life cycle with FMU states, misuse, two instances);
//! - `fmi3_calls_<fmu>/<name>.bin`: FMI 3.0 call sequences in the encoding of
//!   `fuzz_support::fmi3::fmi3_calls` (a Co-Simulation life cycle on arrays with FMU
//!   states, the Model Exchange life cycle with an integration, misuse, two instances and
//!   their states crossed).
//!
//! ```text
//! cargo run --manifest-path fuzz/Cargo.toml --example make_seeds -- fuzz/seeds
//! ```
//!
//! It uses the safe Rust API of the runtime (`fmu_runtime::Instance`), not the exported C
//! symbols: both model crates are linked here, and their `fmi2*` symbols collide.

use std::path::Path;

use fmu_runtime::logging::NullLogger;
use fmu_runtime::{Instance, Interface, Model};

fn states<M: Model>(tweak: &[(&str, f64)], inputs: &[(&str, f64)]) -> Vec<(&'static str, Vec<u8>)> {
    let guid = fmu_runtime::xml::guid::<M>();
    let vr = |name: &str| M::variables().iter().position(|v| v.name == name).expect(name) as u32;
    let mut out = Vec::new();
    for (stage, label) in ["instantiated", "initialization", "stepcomplete", "terminated"].into_iter().enumerate() {
        let mut inst =
            Instance::<M>::instantiate("seed", Interface::CoSimulation, &guid, None, Box::new(NullLogger), false)
                .unwrap();
        let ok = |s: fmu_runtime::Status| assert_eq!(s, fmu_runtime::Status::Ok);
        for &(n, v) in tweak {
            ok(inst.set_real(&[vr(n)], &[v]));
        }
        if stage >= 1 {
            ok(inst.setup_experiment(None, 0.0, if stage == 3 { Some(10.0) } else { None }));
            ok(inst.enter_initialization_mode());
            for &(n, v) in inputs {
                ok(inst.set_real(&[vr(n)], &[v]));
            }
        }
        if stage >= 2 {
            ok(inst.exit_initialization_mode());
            for k in 0..5 {
                ok(inst.do_step(f64::from(k) * 1e-3, 1e-3));
            }
        }
        if stage == 3 {
            ok(inst.terminate());
        }
        let s = inst.get_fmu_state().unwrap();
        let mut buf = vec![0u8; inst.serialized_fmu_state_size(&s).unwrap()];
        ok(inst.serialize_fmu_state(&s, &mut buf));
        out.push((label, buf));
    }
    out
}

/// Call sequences, in the encoding of `fuzz_support::fmi_calls` (one opcode byte, then
/// its arguments; see `Session::op`).
fn sequences() -> Vec<(&'static str, Vec<u8>)> {
    // Opcodes.
    const INST: u8 = 0;
    const FREE: u8 = 1;
    const SETUP: u8 = 2;
    const ENTER: u8 = 3;
    const EXIT: u8 = 4;
    const TERM: u8 = 5;
    const RESET: u8 = 6;
    const SET_REAL: u8 = 8;
    const GET_REAL: u8 = 9;
    const STEP: u8 = 13;
    const GET_STATE: u8 = 14;
    const SET_STATE: u8 = 15;
    const FREE_STATE: u8 = 16;
    const SERIALIZE: u8 = 17;
    const DESERIALIZE: u8 = 18;
    const STATUS: u8 = 19;
    const LOGGING: u8 = 20;
    const ME: u8 = 21;
    const CROSS: u8 = 24;
    const STEPS: u8 = 25;
    // Instance 0 (the component chooser byte), values and pointers.
    let c0 = 0u8;
    let lifecycle = vec![
        INST,
        0x00,
        0x22, // valid arguments, logging on
        SETUP,
        c0,
        0,
        0,
        0,
        0,
        0, // no tolerance, start 0, no stop
        ENTER,
        c0, //
        SET_REAL,
        c0,
        1,
        0,
        0,
        0,
        16,
        1,
        1, // vr 0 = 0.1
        EXIT,
        c0, //
        STEPS,
        c0,
        10, //
        GET_STATE,
        c0,
        1, //
        SERIALIZE,
        c0,
        1,
        0,
        1,
        3, //
        DESERIALIZE,
        c0,
        0,
        0,
        0,
        1, //
        SET_STATE,
        c0,
        1,
        0, //
        STEPS,
        c0,
        5, //
        GET_REAL,
        c0,
        3,
        0,
        5,
        0,
        0,
        9,
        0,
        0,
        12,
        0,
        1,
        1, //
        STATUS,
        c0,
        1,
        2,
        1, //
        TERM,
        c0, //
        RESET,
        c0, //
        FREE_STATE,
        c0,
        2,
        0, //
        FREE,
        0,
    ];
    let misuse = vec![
        INST, 0x00, 0x02, //
        STEP, c0, 0, 0, // doStep in Instantiated
        SET_REAL, c0, 2, 0, 3, 0, 224, 11, 12, 1, 1, // vr 3 = NaN, unknown vr = +Inf
        RESET, c0, //
        SETUP, c0, 0, 0, 5, 1, 4, // startTime NaN
        RESET, c0, //
        SETUP, c0, 0, 0, 0, 0, 0, ENTER, c0, EXIT, c0, //
        STEP, c0, 0, 9, // h < 0
        GET_STATE, c0, 1, // a state in Error
        SERIALIZE, c0, 1, 0, 1, 3, // refused
        SET_STATE, c0, 1, 0, // back to Error, with a warning
        LOGGING, c0, 1, 2, 4, 7, // unknown category and NULL
        ME, c0, 0, 17, 1, 5, //
        RESET, c0, FREE, 0,
    ];
    let two = vec![
        INST, 0x00, 0x02, INST, 0x00, 0x03, // two instances
        SETUP, 0, 0, 0, 0, 0, 0, ENTER, 0, EXIT, 0, STEPS, 0, 8, //
        CROSS, 0, 1, // save in one, restore into the other
        STEPS, 1, 4, //
        GET_REAL, 1, 2, 0, 8, 0, 0, 9, 0, 1, 1, //
        FREE, 1, FREE, 0,
    ];
    vec![("lifecycle", lifecycle), ("misuse", misuse), ("two-instances", two)]
}

/// FMI 3.0 call sequences, in the encoding of `fuzz_support::fmi3::fmi3_calls` (one opcode
/// byte, then its arguments; see `Session3::op`). `boolean` names a Boolean variable of the
/// model (an FMI 3.0 name).
fn sequences3<M: Model>(boolean: &str) -> Vec<(&'static str, Vec<u8>)> {
    const INST: u8 = 0;
    const FREE: u8 = 1;
    const ENTER: u8 = 2;
    const EXIT: u8 = 3;
    const TERM: u8 = 4;
    const RESET: u8 = 5;
    const SET_F64: u8 = 6;
    const GET_F64: u8 = 7;
    const BOOL: u8 = 8;
    const OTHER: u8 = 9;
    const STEP: u8 = 10;
    const GET_STATE: u8 = 11;
    const SET_STATE: u8 = 12;
    const FREE_STATE: u8 = 13;
    const SERIALIZE: u8 = 14;
    const DESERIALIZE: u8 = 15;
    const LOGGING: u8 = 16;
    const ME: u8 = 17;
    const CAPS: u8 = 20;
    const FMI2: u8 = 21;
    const CROSS: u8 = 22;
    const STEPS: u8 = 23;
    const EULER: u8 = 24;
    const VERSION: u8 = 25;
    let vars3 = fmu_runtime::vars::variables3(M::variables());
    // A value reference by position in the FMI 3.0 variables: selector 0, then the index.
    let var = |name: &str| {
        let i = vars3.iter().position(|v| v.name == name).unwrap_or_else(|| panic!("no FMI 3 variable {name}"));
        [0u8, (i & 0xff) as u8, (i >> 8) as u8]
    };
    let blen = vars3.iter().find(|v| v.name == boolean).map_or(1, |v| v.len);
    let first = vars3[0].len as u8;
    let cat = |parts: &[&[u8]]| parts.concat();
    let c0: &[u8] = &[0, 0];
    let c1: &[u8] = &[0, 1];
    let steps = |n: u8| -> Vec<u8> { [&[STEPS, 0, 0, n][..], &vec![1; n as usize]].concat() };
    let set_first: Vec<u8> = [&[SET_F64, 0, 0, 1, 0, 0, 0, 0][..], &vec![16; first as usize], &[1, 1]].concat();
    let lifecycle = cat(&[
        &[INST, 0x00, 0x24],
        &[ENTER],
        c0,
        &[0, 0, 0, 1, 9],
        &set_first,
        &[EXIT],
        c0,
        &steps(10),
        &[GET_STATE],
        c0,
        &[1],
        &[SERIALIZE],
        c0,
        &[1, 0, 1, 3],
        &[DESERIALIZE],
        c0,
        &[0, 0, 0, 1],
        &steps(5),
        &[SET_STATE],
        c0,
        &[1, 1],
        &[STEP],
        c0,
        &[0, 0, 1, 1, 1, 1, 1],
        &[GET_F64],
        c0,
        &[2],
        &var(&vars3[1].name),
        &[208, 0, 1, 1],
        &[BOOL],
        c0,
        &[1],
        &var(boolean),
        &[0, 1, 0, 1],
        &[BOOL],
        c0,
        &[1],
        &var(boolean),
        &[&[0u8, 1, 1][..], &vec![4; blen], &[1]].concat(),
        &[TERM],
        c0,
        &[RESET],
        c0,
        &[FREE_STATE],
        c0,
        &[2, 0],
        &[FREE, 0],
    ]);
    let model_exchange = cat(&[
        &[INST, 0x40, 0x04],
        &[ENTER],
        c0,
        &[0, 0, 0, 0, 0],
        &[EXIT],
        c0,
        &[ME],
        c0,
        &[1, 1, 1, 1, 1, 1, 1],
        &[ME],
        c0,
        &[2],
        &[EULER],
        c0,
        &[0, 1, 5],
        &[1; 25],
        &[ME],
        c0,
        &[6, 4, 1],
        &[ME],
        c0,
        &[7, 4, 1],
        &[GET_F64],
        c0,
        &[1, 216, 0, 1, 1],
        &[ME],
        c0,
        &[0],
        &[GET_STATE],
        c0,
        &[1],
        &[SERIALIZE],
        c0,
        &[1, 0, 1, 3],
        &[ME],
        c0,
        &[2],
        &[SET_STATE],
        c0,
        &[1, 0],
        &[ME],
        c0,
        &[10, 1],
        &[FREE_STATE],
        c0,
        &[2, 0],
        &[FREE, 0],
    ]);
    let misuse = cat(&[
        &[INST, 0x00, 0x04],
        &[STEP],
        c0,
        &[0, 0, 1, 1, 1, 1, 1],
        &[RESET],
        c0,
        &[SET_F64, 0, 0, 1, 0, 0, 0, 0],
        &vec![11; first as usize],
        &[1, 1],
        &[RESET],
        c0,
        &[SET_F64],
        c0,
        &[1, 192, 0, 0, 0, 16, 1, 1],
        &[RESET],
        c0,
        &[FMI2],
        c0,
        &[7],
        &[RESET],
        c0,
        &[CAPS],
        c0,
        &[208, 1],
        &[RESET],
        c0,
        &[OTHER],
        c0,
        &[2, 1, 0, 0, 0, 2, 0, 1, 1, 1],
        &[RESET],
        c0,
        &[ENTER],
        c0,
        &[0, 0, 0, 0, 0],
        &[EXIT],
        c0,
        &[STEP],
        c0,
        &[0, 9, 1, 1, 1, 1, 1],
        &[GET_STATE],
        c0,
        &[1],
        &[SET_STATE],
        c0,
        &[1, 0],
        &[SERIALIZE],
        c0,
        &[1, 0, 1],
        &[RESET],
        c0,
        &[CROSS],
        c0,
        &[LOGGING],
        c0,
        &[1, 2, 4, 7, 1],
        &[INST, 0x40, 0x04],
        &[VERSION],
        &[FREE_STATE],
        c0,
        &[2, 0],
        &[FREE, 0, FREE, 0],
    ]);
    let two = cat(&[
        &[INST, 0x00, 0x04, INST, 0x00, 0x05],
        &[ENTER],
        c0,
        &[0, 0, 0, 0, 0],
        &[EXIT],
        c0,
        &steps(8),
        &[CROSS, 1],
        c0,
        c1,
        &[STEPS],
        c1,
        &[4, 1, 1, 1, 1],
        &[GET_F64],
        c1,
        &[1],
        &var(&vars3[1].name),
        &[0, 1, 1],
        &[INST, 0x40, 0x04],
        &[CROSS, 1],
        c0,
        &[0, 2],
        &[FREE, 0, FREE, 0, FREE, 0],
    ]);
    // Found by the oracle of `Session3::other_types` (fmi3GetFloat32 with no value reference
    // and nValues = 1 returned fmi3OK; fixed in `Instance::other_type3`): Initialization
    // Mode, then fmi3GetFloat32(c, vr, 0, values, 1).
    let other_type_nvalues =
        cat(&[&[INST, 0x00, 0x04], &[ENTER], c0, &[0, 0, 0, 0, 0], &[OTHER], c0, &[0, 2, 200, 0, 1, 1]]);
    vec![
        ("lifecycle", lifecycle),
        ("model-exchange", model_exchange),
        ("misuse", misuse),
        ("two-instances", two),
        ("regress-other-type-nvalues-without-vrs", other_type_nvalues),
    ]
}

/// The non-canonical variants of the state saved straight after instantiate (no stop
/// time, no model), with a valid checksum. Offsets from the layout in `state.rs`.
fn regressions<M: Model>(instantiated: &[u8]) -> Vec<(&'static str, Vec<u8>)> {
    use sha2::Digest;
    let guid = fmu_runtime::xml::guid::<M>();
    let a = 20 + guid.len() + M::INFO.model_identifier.len();
    let b = a + 38 + 8 * M::variables().len();
    let edit = |f: &dyn Fn(&mut Vec<u8>)| {
        let mut v = instantiated.to_vec();
        f(&mut v);
        let n = v.len() - 32;
        let digest = sha2::Sha256::digest(&v[..n]);
        v[n..].copy_from_slice(&digest);
        v
    };
    vec![
        ("regress-stop-time-without-flag", edit(&|v| v[a + 10..a + 18].copy_from_slice(&1.0f64.to_le_bytes()))),
        ("regress-state-without-model", edit(&|v| v[b + 4..b + 12].copy_from_slice(&0.5f64.to_le_bytes()))),
        ("regress-stepcomplete-without-model", edit(&|v| v[a] = 2)),
    ]
}

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join(name), bytes).unwrap();
}

fn main() {
    let root = std::env::args().nth(1).unwrap_or_else(|| "fuzz/seeds".into());
    let root = Path::new(&root);
    let plant = states::<auv_cmg_plant::Plant>(&[("J0", 80.0)], &[("delta_dot_cmd[1]", 0.2), ("tau_u", 3.0)]);
    let controller = states::<ftceso_smc_controller::Controller>(
        &[("k1", 2.5)],
        &[("q[1]", 0.1), ("q[4]", 0.99498743710662), ("nu2[2]", 0.05), ("delta[1]", 0.3)],
    );
    let plant_regress = regressions::<auv_cmg_plant::Plant>(&plant[0].1);
    let controller_regress = regressions::<ftceso_smc_controller::Controller>(&controller[0].1);
    for (fmu, states, regress) in [("plant", plant, plant_regress), ("controller", controller, controller_regress)] {
        for (label, bytes) in regress {
            write(&root.join(format!("deserialize_{fmu}")), &format!("{label}.bin"), &bytes);
        }
        for (label, bytes) in states {
            write(&root.join(format!("deserialize_{fmu}")), &format!("state-{label}.bin"), &bytes);
        }
        for (label, bytes) in sequences() {
            write(&root.join(format!("fmi_calls_{fmu}")), &format!("{label}.bin"), &bytes);
        }
    }
    for (fmu, seqs) in [
        ("plant", sequences3::<auv_cmg_plant::Plant>("stuck")),
        ("controller", sequences3::<ftceso_smc_controller::Controller>("singular")),
    ] {
        for (label, bytes) in seqs {
            write(&root.join(format!("fmi3_calls_{fmu}")), &format!("{label}.bin"), &bytes);
        }
    }
    println!("seeds written under {}", root.display());
}
