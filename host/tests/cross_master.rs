//! The Rust master of the cross-tool regression (`docs/CROSS-TOOL.md`) on the packaged FMUs:
//!
//! - its Gauss-Seidel loop reproduces the checked-in closed-loop references
//!   (`reference/closed_loop/<Case>_ref.csv`, written by `python/auvcmg/loop.py` through
//!   `python scripts/cross_check.py --rebaseline`) to the tolerance stated below;
//! - Jacobi and Gauss-Seidel differ by O(h): halving h about halves the difference;
//! - determinism: repeated runs, and runs in several threads at once, each with its own
//!   instances, are bit-identical.

use fmu_host::cross_master as master;

use std::path::PathBuf;
use std::sync::Barrier;

use fmu_host::paths;
use fmu_host::sim::Fmu;
use master::{Case, Recording, Run, Scheme, TimeGrid};

/// Relative tolerance of a closed-loop reference value: `|x - ref| <= REL_TOL * (1 + |ref|)`.
///
/// The same master (Gauss-Seidel, `python/auvcmg/loop.py` or this one, which agree to the
/// bit) on the same FMU binary gives bit-identical results: the FMUs use no platform math
/// library (pure-Rust `libm`, enforced by `clippy.toml`), no threads and no
/// fused-multiply-add contraction, and the CSV holds shortest round-trip decimals. So the
/// expected difference is 0; 1e-12 only leaves room for a reordering of floating-point
/// sums by a compiler upgrade in the first steps. The closed loop amplifies any change of
/// the numerics over the run (docs/CROSS-TOOL.md, "Sensitivity"), so a looser tolerance would
/// not make the test robust, only blind: any change of the model shows here, and an intended
/// one is re-baselined with `python scripts/cross_check.py --rebaseline`.
const REL_TOL: f64 = 1e-12;

/// The h study of the test: horizon and communication steps (docs/CROSS-TOOL.md).
const STUDY_STOP: f64 = 2.0;
const STUDY_H: [f64; 3] = [0.002, 0.001, 0.0005];
/// Halving h must divide the Jacobi/Gauss-Seidel difference by about 2 (first order): the
/// measured ratios at h = 2, 1, 0.5 ms are 2.02..2.69 (docs/CROSS-TOOL.md); the bounds leave
/// room for the non-smooth loop (saturation, sliding mode, Case 2's sign(nu2) disturbance, which
/// puts a floor under the difference below 0.5 ms) without accepting order 0 (ratio 1) or
/// order 2 (ratio 4).
const RATIO_RANGE: (f64, f64) = (1.4, 3.0);

fn case(name: &str) -> Case {
    let path = paths::target_dir().join("fmu").join("cases").join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; package first: cargo run --release -p packaging", path.display()));
    master::parse_case(&text).unwrap()
}

fn fmus() -> (Fmu, Fmu) {
    (Fmu::plant(), Fmu::from_path(&paths::require_fmu("FtcesoSmcController")))
}

fn reference_path(name: &str) -> PathBuf {
    paths::workspace_root().join("reference").join("closed_loop").join(format!("{name}_ref.csv"))
}

/// A reference CSV: quoted names, first column time.
fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<f64>, Vec<Vec<f64>>) {
    let r = fmu_host::sim::read_csv(path)
        .unwrap_or_else(|e| panic!("{e}\nwrite the references with: python scripts/cross_check.py --rebaseline"));
    (r.columns, r.times, r.rows)
}

#[allow(clippy::too_many_arguments)]
fn run(plant: &Fmu, ctrl: &Fmu, c: &Case, scheme: Scheme, stop: f64, h: f64, every: usize, suffix: &str) -> Recording {
    let columns = master::default_columns();
    let steps = fmu_host::sim::steps(stop, h).unwrap();
    let r = Run { case: c, scheme, grid: TimeGrid::Float, h, steps, every, columns: &columns, instance_suffix: suffix };
    master::run(plant, ctrl, &r).unwrap_or_else(|e| panic!("{} {scheme:?}: {e}", c.name))
}

#[test]
fn gauss_seidel_reproduces_the_closed_loop_references() {
    let (plant, ctrl) = fmus();
    for name in ["Case1", "Case2"] {
        let c = case(name);
        let (cols, times, rows) = read_csv(&reference_path(name));
        assert!(times.len() >= 2 && times[0] == 0.0);
        assert!(
            (times[times.len() - 1] - c.stop_time).abs() < 1e-9,
            "{name}: the reference ends at {} s, the case at {} s: re-baseline (python scripts/cross_check.py --rebaseline)",
            times[times.len() - 1],
            c.stop_time
        );
        let every = ((times[1] - times[0]) / c.step_size).round() as usize;
        let rec = run(&plant, &ctrl, &c, Scheme::GaussSeidel, c.stop_time, c.step_size, every, "");
        assert_eq!(rec.times.len(), times.len(), "{name}: rows");
        let mut worst = (0.0f64, String::new());
        for (k, col) in cols.iter().enumerate() {
            let got = rec.column(col).unwrap_or_else(|| panic!("{name}: no column {col}"));
            for (i, (g, row)) in got.iter().zip(&rows).enumerate() {
                assert!((rec.times[i] - times[i]).abs() < 1e-9);
                let d = (g - row[k]).abs();
                let allowed = REL_TOL * (1.0 + row[k].abs());
                if d / allowed > worst.0 {
                    worst = (d / allowed, format!("{col} at t = {}: {g:e} vs reference {:e}", times[i], row[k]));
                }
            }
        }
        assert!(
            worst.0 <= 1.0,
            "{name}: the closed loop moved beyond the tolerance ({REL_TOL:e} relative): {}\n\
             If the change is intended, re-baseline: python scripts/cross_check.py --rebaseline",
            worst.1
        );
    }
}

fn max_abs_dq(a: &Recording, b: &Recording) -> f64 {
    let mut m = 0.0f64;
    for i in 1..=4 {
        let name = format!("plant.q[{i}]");
        let (x, y) = (a.column(&name).unwrap(), b.column(&name).unwrap());
        for (p, q) in x.iter().zip(&y) {
            m = m.max((p - q).abs());
        }
    }
    m
}

#[test]
fn jacobi_against_gauss_seidel_is_first_order_in_h() {
    let (plant, ctrl) = fmus();
    for name in ["Case1", "Case2"] {
        let c = case(name);
        let diffs: Vec<f64> = STUDY_H
            .iter()
            .map(|&h| {
                let every = (0.02 / h).round() as usize; // a common 20 ms grid
                let gs = run(&plant, &ctrl, &c, Scheme::GaussSeidel, STUDY_STOP, h, every, "");
                let jac = run(&plant, &ctrl, &c, Scheme::Jacobi, STUDY_STOP, h, every, "");
                max_abs_dq(&gs, &jac)
            })
            .collect();
        let shown: Vec<String> = diffs.iter().map(|d| format!("{d:.3e}")).collect();
        eprintln!("{name}: max |q_GS - q_Jacobi| over {STUDY_STOP} s at h = {STUDY_H:?}: {shown:?}");
        for (k, w) in diffs.windows(2).enumerate() {
            let ratio = w[0] / w[1];
            assert!(
                w[1] > 0.0 && (RATIO_RANGE.0..=RATIO_RANGE.1).contains(&ratio),
                "{name}: halving h from {} to {} s changed the Jacobi/Gauss-Seidel difference by a factor {ratio:.2} \
                 (expected about 2, within {RATIO_RANGE:?}): {shown:?}",
                STUDY_H[k],
                STUDY_H[k + 1]
            );
        }
    }
}

#[test]
fn closed_loop_is_bit_identical_across_runs_instances_and_threads() {
    const STOP: f64 = 2.0;
    let (plant, ctrl) = fmus();
    let cases = [case("Case1"), case("Case2")];
    let schemes = [Scheme::GaussSeidel, Scheme::Jacobi];
    let alone: Vec<Recording> = cases
        .iter()
        .flat_map(|c| schemes.iter().map(move |&s| (c, s)))
        .map(|(c, s)| run(&plant, &ctrl, c, s, STOP, c.step_size, 10, "-alone"))
        .collect();
    assert!(!alone[0].bit_identical(&alone[2]), "the two cases differ");
    assert!(!alone[0].bit_identical(&alone[1]), "the two schemes differ");
    // Repeated in this thread, with another pair of instances alive meanwhile.
    let _idle = (plant.instantiate("idle-plant"), ctrl.instantiate("idle-controller"));
    for (k, (c, s)) in cases.iter().flat_map(|c| schemes.iter().map(move |&s| (c, s))).enumerate() {
        assert!(run(&plant, &ctrl, c, s, STOP, c.step_size, 10, "-again").bit_identical(&alone[k]), "rerun {k}");
    }
    // Four threads at once, each running every case and scheme with its own instances.
    const THREADS: usize = 4;
    let barrier = Barrier::new(THREADS);
    let together: Vec<Vec<Recording>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                let (plant, ctrl, cases, barrier) = (&plant, &ctrl, &cases, &barrier);
                s.spawn(move || {
                    barrier.wait();
                    // Each thread starts at another run, so that different runs overlap.
                    let jobs: Vec<(usize, &Case, Scheme)> =
                        (0..4).map(|j| (j + t) % 4).map(|j| (j, &cases[j / 2], schemes[j % 2])).collect();
                    let mut out: Vec<Option<Recording>> = vec![None; 4];
                    for (j, c, sch) in jobs {
                        out[j] = Some(run(plant, ctrl, c, sch, STOP, c.step_size, 10, &format!("-t{t}-{j}")));
                    }
                    out.into_iter().map(Option::unwrap).collect::<Vec<_>>()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("thread panicked")).collect()
    });
    for (t, runs) in together.iter().enumerate() {
        for (j, r) in runs.iter().enumerate() {
            assert!(r.bit_identical(&alone[j]), "thread {t}, run {j}: differs from the run alone");
        }
    }
}
