//! Criterion benchmarks of the packaged FMUs through the C ABI against the same model code
//! called natively. Run by `scripts/bench.sh` (which packages first and prints one table
//! with `scripts/bench_table.py`); by hand:
//!
//! ```text
//! cargo run --release -p packaging
//! cargo bench -p fmu-bench --bench fmi -- --warm-up-time 1 --measurement-time 3
//! ```
//!
//! Groups (each `c_abi` against `native`; throughput = communication steps per iteration):
//! - `plant_step`: one plant `fmi2DoStep` at h = 1 ms (open loop, a fixed gimbal-rate
//!   command) against `physics::advance`;
//! - `controller_step`: one controller `fmi2DoStep` and the read of its 4 commands with the
//!   measurement held (the Case 1 closed loop's at t = 1 s) against `law::advance` +
//!   `law::outputs`;
//! - `case1_closed_loop_60s`: the Case 1 closed loop, 60 s at h = 1 ms (60 000 steps,
//!   instantiation and initialization included), exchanging what `python/auvcmg/loop.py`
//!   exchanges, against the same loop in plain Rust;
//! - `breakdown`: pieces of the FMI overhead (the value exchange of one closed-loop step,
//!   the plant's output computation, reading the parameters from the value table, the
//!   controller's parameter validation).

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};

use auv_cmg_plant::model as pm;
use auv_cmg_plant::physics;
use fmu_bench::PLANT_BENCH_CMD;
use fmu_host::closed_loop::{ClosedLoop as CLoop, Side};
use fmu_host::native::{self, ClosedLoop as NLoop};
use fmu_host::raw::{OK, RawInstance};
use fmu_host::wiring::{CASE1_STOP, CTRL_TO_PLANT, H, PLANT_TO_CTRL};
use fmu_runtime::Model;
use ftceso_smc_controller::law;
use ftceso_smc_controller::model as cm;

type Pair = (Side, Side);

fn pair() -> Pair {
    Side::pair_in(&fmu_host::paths::fmu_dir()).unwrap_or_else(|e| panic!("{e}"))
}

/// An instance of `side` without callbacks, set up (start 0, no stop) and in
/// Initialization Mode.
fn entered<'a>(side: &'a Side, name: &str) -> RawInstance<'a> {
    let slave = side.fmu.instantiate_quiet(name);
    assert_eq!(slave.setup(None, 0.0, None), OK);
    assert_eq!(slave.enter_init(), OK);
    slave
}

/// The value references of `names` in `side`.
fn vrs(side: &Side, names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| side.md.vr(n)).collect()
}

/// The measurement of the Case 1 closed loop at t = 1 s (native run).
fn case1_measurement_at_1s() -> [f64; 14] {
    NLoop::new().run(1000, H)
}

fn plant_step(c: &mut Criterion, pair: &Pair) {
    let mut g = c.benchmark_group("plant_step");
    g.throughput(Throughput::Elements(1));

    let slave = entered(&pair.0, "plant");
    assert_eq!(slave.exit_init(), OK);
    assert_eq!(slave.set_real(&vrs(&pair.0, &CTRL_TO_PLANT), &PLANT_BENCH_CMD), OK);
    let mut i = 0usize;
    g.bench_function("c_abi", |b| {
        b.iter(|| {
            let s = slave.do_step(i as f64 * H, H);
            i += 1;
            black_box(s)
        })
    });
    let mut out = [0.0f64; 14];
    assert_eq!(slave.get_real_into(&vrs(&pair.0, &PLANT_TO_CTRL), &mut out), OK);
    assert!(out.iter().all(|v| v.is_finite()), "plant state after {i} steps: {out:?}");
    drop(slave);

    let (p, mut u, h_max, mut x) = native::plant_setup();
    u.delta_dot_cmd = PLANT_BENCH_CMD;
    let mut i = 0usize;
    g.bench_function("native", |b| {
        b.iter(|| {
            physics::advance(&p, i as f64 * H, &mut x, &u, H, h_max);
            i += 1;
            black_box(&x);
        })
    });
    g.finish();
}

fn controller_step(c: &mut Criterion, pair: &Pair) {
    let meas = case1_measurement_at_1s();
    let mut g = c.benchmark_group("controller_step");
    g.throughput(Throughput::Elements(1));

    let slave = entered(&pair.1, "controller");
    assert_eq!(slave.set_real(&vrs(&pair.1, &PLANT_TO_CTRL), &meas), OK);
    assert_eq!(slave.exit_init(), OK);
    let mut i = 0usize;
    let cmd_vrs = vrs(&pair.1, &CTRL_TO_PLANT);
    let mut cmd = [0.0f64; 4];
    // The step and the read of the command: the FMU computes its outputs at the first read
    // after a step, the native side calls law::outputs.
    g.bench_function("c_abi", |b| {
        b.iter(|| {
            let s = slave.do_step(i as f64 * H, H) | slave.get_real_into(&cmd_vrs, &mut cmd);
            i += 1;
            black_box((s, cmd))
        })
    });
    assert_eq!(slave.get_real_into(&cmd_vrs, &mut cmd), OK);
    assert!(cmd.iter().all(|v| v.is_finite()));
    drop(slave);

    let p = native::ctrl_params();
    let mut x17 = [0.0; physics::NX];
    x17[physics::I_QUAT..physics::I_QUAT + 14].copy_from_slice(&meas);
    let m = native::measured(&x17);
    let mut z = law::initial_state(&p, 0.0, &m);
    let mut i = 0usize;
    g.bench_function("native", |b| {
        b.iter(|| {
            let t = i as f64 * H;
            law::advance(&p, t, &mut z, &m, H);
            i += 1;
            black_box(law::outputs(&p, t + H, &z, &m).delta_dot_cmd)
        })
    });
    g.finish();
}

fn closed_loop(c: &mut Criterion, pair: &Pair) {
    let n = (CASE1_STOP / H).round() as usize;
    // The two loops compute the same thing (checked to the last bit over 1 s first).
    let a = CLoop::case1(&pair.0, &pair.1, CASE1_STOP).run(1000, H);
    let b = NLoop::new().run(1000, H);
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "C ABI and native loops differ: {a:?} vs {b:?}");

    let mut g = c.benchmark_group("case1_closed_loop_60s");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    g.bench_function("c_abi", |b| b.iter(|| black_box(CLoop::case1(&pair.0, &pair.1, CASE1_STOP).run(n, H))));
    g.bench_function("native", |b| b.iter(|| black_box(NLoop::new().run(n, H))));
    g.finish();
}

fn breakdown(c: &mut Criterion, pair: &Pair) {
    let mut g = c.benchmark_group("breakdown");
    g.throughput(Throughput::Elements(1));
    // The value exchange of one closed-loop step: 4 calls, 36 values.
    let mut cl = CLoop::case1(&pair.0, &pair.1, CASE1_STOP);
    cl.run(1000, H);
    g.bench_function("exchange_36_values", |b| b.iter(|| cl.exchange().unwrap_or_else(|e| panic!("{e}"))));
    drop(cl);

    let plant_values = fmu_runtime::start_values::<auv_cmg_plant::Plant>();
    let (p, mut u, _, x) = native::plant_setup();
    u.delta_dot_cmd = PLANT_BENCH_CMD;
    g.bench_function("plant_outputs", |b| b.iter(|| black_box(physics::outputs(&p, 1.0, black_box(&x), &u))));
    g.bench_function("plant_params_from", |b| b.iter(|| black_box(pm::params_from(black_box(&plant_values)))));
    let ctrl_values = fmu_runtime::start_values::<ftceso_smc_controller::Controller>();
    g.bench_function("controller_params_from", |b| b.iter(|| black_box(cm::params_from(black_box(&ctrl_values)))));
    g.bench_function("controller_check_values", |b| {
        b.iter(|| black_box(ftceso_smc_controller::Controller::check_values(black_box(&ctrl_values))))
    });
    // What `params_from` does per parameter: `index_of` called at run time (not in a
    // `const` block), a linear search by name through the table.
    let names: Vec<&str> = PLANT_PARAM_NAMES.to_vec();
    g.bench_function("plant_index_of_runtime_x44", |b| {
        b.iter(|| {
            let mut sum = 0usize;
            for n in &names {
                sum += fmu_runtime::vars::index_of(&auv_cmg_plant::variables::VARIABLES, black_box(n));
            }
            black_box(sum)
        })
    });
    let model = auv_cmg_plant::Plant::new(&plant_values, 0.0).expect("plant");
    g.bench_function("plant_model_clone", |b| {
        b.iter_batched_ref(|| (), |_| black_box(model.clone()), BatchSize::SmallInput)
    });
    g.finish();

    // The runtime alone: the do-nothing FMUs (same variables, same runtime, no model).
    let Ok(null) = Side::pair_in(&fmu_bench::null_fmu_dir()) else {
        eprintln!("breakdown: no do-nothing FMUs (cargo run --release -p fmu-bench --bin package-null); skipped");
        return;
    };
    let mut g = c.benchmark_group("runtime");
    g.throughput(Throughput::Elements(1));
    let slave = entered(&null.0, "null plant");
    assert_eq!(slave.exit_init(), OK);
    let mut i = 0usize;
    g.bench_function("null_plant_do_step", |b| {
        b.iter(|| {
            let s = slave.do_step(i as f64 * H, H);
            i += 1;
            black_box(s)
        })
    });
    drop(slave);
    let slave = entered(&null.1, "null controller");
    assert_eq!(slave.exit_init(), OK);
    let mut i = 0usize;
    g.bench_function("null_controller_do_step", |b| {
        b.iter(|| {
            let s = slave.do_step(i as f64 * H, H);
            i += 1;
            black_box(s)
        })
    });
    drop(slave);
    g.finish();
}

/// The 44 scalar parameters `auv_cmg_plant::model::params_from` looks up by name.
const PLANT_PARAM_NAMES: [&str; 44] = [
    "Ix", "Iy", "Iz", "h_meta", "g", "X_ud", "X_uu", "X_qq", "X_rr", "X_vr", "X_wq", "Y_vd", "Y_rd", "Y_vv", "Y_rr",
    "Y_uv", "Y_ur", "Y_wp", "Y_pq", "Z_wd", "Z_qd", "Z_uw", "Z_ww", "Z_qq", "Z_uq", "Z_vp", "Z_rp", "K_pd", "K_pp",
    "M_wd", "M_qd", "M_ww", "M_qq", "M_uq", "M_vp", "M_rp", "N_vd", "N_rd", "N_uv", "N_vv", "N_rr", "N_wp", "N_ur",
    "J0",
];

fn benches(c: &mut Criterion) {
    let pair = pair();
    plant_step(c, &pair);
    controller_step(c, &pair);
    closed_loop(c, &pair);
    breakdown(c, &pair);
}

criterion_group!(fmi, benches);
criterion_main!(fmi);
