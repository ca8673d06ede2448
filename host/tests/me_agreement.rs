//! The plant through Model Exchange (`me_master`: the `fmi` crate, the master's own RK4)
//! against the plant through Co-Simulation (`fmu_host::raw`, `fmu_host::closed_loop`, the
//! FMU's RK4), on the packaged FMUs:
//!
//! - (a) open loop, 5 s of the gimbal-rate profile `master::gimbal_profile` (held over each
//!   1 ms step) with the default thrust: every state and the Euler angles;
//! - (b) the Case 1 closed loop, the full 60 s, Gauss-Seidel: every recorded column, against
//!   the Co-Simulation loop and against `reference/closed_loop/Case1_ref.csv`.
//!
//! # The tolerance
//!
//! Both sides integrate the same equations (docs/MODEL.md §1.4-§1.8) with classic RK4 at
//! the same step h = 1 ms, stages at `t, t + h/2, t + h/2, t + h`, the same inputs held over
//! the step. They differ only in the quaternion: Co-Simulation evaluates `E(q)` and the
//! kinematics at the stage's unnormalised `q` and projects `q` back to unit norm after each
//! step; Model Exchange evaluates them at `q / |q|` and adds `K_Q (1 - |q|^2) q` to `q'`,
//! without projection (§1.11). On the unit sphere the two right-hand sides are the same
//! field, so both are fourth-order approximations of one exact solution `x*`, and
//!
//! ```text
//! |x_ME(h) - x_CS(h)| <= |x_ME(h) - x*| + |x_CS(h) - x*|.
//! ```
//!
//! Each global error is estimated by Richardson from a run with the plant's step halved
//! (everything else unchanged: the same communication step, the same held inputs, so the
//! exact solution is the same): `|x(h) - x*| ~ 16/15 |x(h) - x(h/2)|` (fourth order). For
//! Co-Simulation the half step is the FMU's `h_max = 0.5 ms` (two RK4 sub-steps per
//! communication step); for Model Exchange two master RK4 steps per communication step. The
//! same estimate also picks up the rounding of the runs (the h/2 run rounds differently),
//! which is what dominates at 1 ms in the closed loop. The bound per column is then
//!
//! ```text
//! SAFETY * (E_ME + E_CS) + N eps (1 + max |x|),
//! ```
//!
//! with the estimates' maxima over the run, `SAFETY = 2` for the estimates' own uncertainty
//! (the error at one point may exceed the estimate's maximum elsewhere; a factor the
//! estimate cannot be off by while it is in its asymptotic range), and a floor of one
//! rounding per step over the `N` steps. The bound is computed before the difference is
//! looked at; the measured differences and bounds are printed.

use fmu_host::me_master as master;

use std::path::PathBuf;

use fmu_host::closed_loop::{self, LoopSpec, Side};
use fmu_host::paths;
use fmu_host::raw::OK;
use fmu_host::sim::Fmu;
use fmu_host::wiring::{CASE1_STOP, H};

const SAFETY: f64 = 2.0;
/// Richardson's factor for a fourth-order method: `e(h) = 16/15 (x(h) - x(h/2))`.
const RICHARDSON: f64 = 16.0 / 15.0;
const OPEN_STOP: f64 = 5.0;
/// Rows every 20 ms (the reference CSV's grid).
const EVERY: usize = 20;

/// Column-wise `max_t |a - b|`.
fn max_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<f64> {
    assert_eq!(a.len(), b.len(), "rows");
    let mut m = vec![0.0f64; a[0].len()];
    for (ra, rb) in a.iter().zip(b) {
        for (k, (x, y)) in ra.iter().zip(rb).enumerate() {
            m[k] = m[k].max((x - y).abs());
        }
    }
    m
}

fn max_abs(a: &[Vec<f64>]) -> Vec<f64> {
    let mut m = vec![0.0f64; a[0].len()];
    for r in a {
        for (k, x) in r.iter().enumerate() {
            m[k] = m[k].max(x.abs());
        }
    }
    m
}

/// The per-column bound of the module documentation and the check, with a printed table.
fn check(what: &str, cols: &[String], diff: &[f64], e_me: &[f64], e_cs: &[f64], scale: &[f64], steps: usize) {
    eprintln!("{what}: column, max |ME - CS|, estimate E_ME, estimate E_CS, bound, difference / bound");
    let mut worst = (0.0f64, String::new());
    for k in 0..cols.len() {
        let floor = steps as f64 * f64::EPSILON * (1.0 + scale[k]);
        let bound = SAFETY * RICHARDSON * (e_me[k] + e_cs[k]) + floor;
        let r = diff[k] / bound;
        eprintln!("  {:<28} {:9.2e} {:9.2e} {:9.2e} {:9.2e} {:6.3}", cols[k], diff[k], e_me[k], e_cs[k], bound, r);
        if r > worst.0 {
            worst = (r, cols[k].clone());
        }
        assert!(
            diff[k] <= bound,
            "{what}: {}: max |ME - CS| = {:e} exceeds the bound {bound:e} (E_ME {:e}, E_CS {:e})",
            cols[k],
            diff[k],
            e_me[k],
            e_cs[k]
        );
    }
    eprintln!("{what}: largest difference / bound {:.3} ({})", worst.0, worst.1);
}

/// Prints the ME/CS difference at h and at h/2: its own order (a ratio near 16 is the
/// difference of two fourth-order errors, near 1 rounding). Information, not checked.
fn report_half_step(what: &str, cols: &[String], d_h: &[f64], d_h2: &[f64]) {
    let k = (0..cols.len()).max_by(|&i, &j| d_h[i].total_cmp(&d_h[j])).unwrap_or(0);
    eprintln!(
        "{what}: the largest |ME - CS| ({}) is {:.2e} at h and {:.2e} at h/2 (ratio {:.1})",
        cols[k],
        d_h[k],
        d_h2[k],
        d_h[k] / d_h2[k].max(f64::MIN_POSITIVE)
    );
}

fn me_options(stop: f64, substeps: usize, every: usize, columns: Vec<String>, suffix: &str) -> master::Options {
    master::Options {
        h: H,
        substeps,
        steps: fmu_host::sim::steps(stop, H).unwrap(),
        every,
        plant_params: Vec::new(),
        controller_params: Vec::new(),
        columns,
        instance_suffix: suffix.into(),
    }
}

/// The plant alone through Co-Simulation (`fmu_host::raw`), driven by the profile sampled
/// at each communication point, with the internal step `h_max`; the open-loop columns at
/// every `every`-th point.
fn cs_open_loop(side: &Side, h_max: f64, steps: usize, every: usize, columns: &[String]) -> Vec<Vec<f64>> {
    let inst = side.fmu.instantiate("cs-open-loop", false);
    let cmd: Vec<u32> = master::CONTROLLER_TO_PLANT.iter().map(|n| side.md.vr(n)).collect();
    let out: Vec<u32> = columns.iter().map(|c| side.md.vr(c.strip_prefix("plant.").unwrap())).collect();
    let okk = |s: u32, what: &str| assert_eq!(s, OK, "{what}: {:#?}", inst.take_log());
    okk(inst.setup(None, 0.0, Some(steps as f64 * H)), "setup");
    okk(inst.set_real(&[side.md.vr("h_max")], &[h_max]), "h_max");
    okk(inst.enter_init(), "enter init");
    okk(inst.set_real(&cmd, &master::gimbal_profile(0.0)), "cmd");
    okk(inst.exit_init(), "exit init");
    let mut rows = Vec::new();
    let row = |rows: &mut Vec<Vec<f64>>| {
        let (s, v) = inst.get_real(&out);
        okk(s, "get outputs");
        rows.push(v);
    };
    row(&mut rows);
    for i in 0..steps {
        let t = i as f64 * H;
        okk(inst.set_real(&cmd, &master::gimbal_profile(t)), "cmd");
        okk(inst.do_step(t, H), "do_step");
        if (i + 1) % every == 0 || i + 1 == steps {
            row(&mut rows);
        }
    }
    rows
}

#[test]
fn open_loop_model_exchange_rk4_agrees_with_co_simulation() {
    let fmu = Fmu::plant();
    let side = Side::plant();
    let cols = master::open_loop_columns();
    let steps = fmu_host::sim::steps(OPEN_STOP, H).unwrap();
    let profile = master::gimbal_profile;
    let me = |m: usize| {
        let r = master::run(
            &fmu,
            master::Drive::OpenLoop(&profile),
            &me_options(OPEN_STOP, m, 1, cols.clone(), &m.to_string()),
        )
        .unwrap_or_else(|e| panic!("ME open loop: {e}"));
        assert_eq!(r.events, 0, "the indicators of Case 1 are constant");
        r
    };
    let (me_h, me_h2) = (me(1), me(2));
    let (cs_h, cs_h2) = (cs_open_loop(&side, H, steps, 1, &cols), cs_open_loop(&side, H / 2.0, steps, 1, &cols));
    assert_eq!(me_h.rows.len(), cs_h.len());
    let diff = max_diff(&me_h.rows, &cs_h);
    let e_me = max_diff(&me_h.rows, &me_h2.rows);
    let e_cs = max_diff(&cs_h, &cs_h2);
    eprintln!(
        "open loop {OPEN_STOP} s: ME max | |q| - 1 | = {:.2e} (h), {:.2e} (h/2); final euler = {:?} rad",
        me_h.max_norm_drift,
        me_h2.max_norm_drift,
        &me_h.rows.last().unwrap()[17..20]
    );
    check("open loop", &cols, &diff, &e_me, &e_cs, &max_abs(&cs_h), steps);
    report_half_step("open loop", &cols, &diff, &max_diff(&me_h2.rows, &cs_h2));
    // The run must move the vehicle (a trivially quiet run would make the check empty).
    let euler_max = max_abs(&cs_h)[17..20].iter().copied().fold(0.0, f64::max);
    assert!(euler_max > 0.1, "the profile moves the attitude by more than 0.1 rad ({euler_max})");
}

/// A Co-Simulation closed-loop run (`fmu_host::closed_loop`), as rows of the named columns.
fn cs_closed_loop(plant: &Side, ctrl: &Side, h_max: f64, columns: &[String]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let spec = LoopSpec {
        steps: fmu_host::sim::steps(CASE1_STOP, H).unwrap(),
        h: H,
        plant_params: vec![(plant.md.vr("h_max"), h_max)],
        controller_params: Vec::new(),
        record_every: EVERY,
    };
    let res = closed_loop::run(plant, ctrl, &spec, &format!("cs-{h_max}")).unwrap_or_else(|e| panic!("CS loop: {e}"));
    let names = |side: &Side, prefix: &str| -> Vec<String> {
        side.md
            .vars
            .iter()
            .filter(|v| v.causality == "output" && v.ty == fmu_host::md::Type::Real)
            .map(|v| format!("{prefix}.{}", v.name))
            .collect()
    };
    let mut all = names(plant, "plant");
    all.extend(names(ctrl, "controller"));
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| all.iter().position(|n| n == c).unwrap_or_else(|| panic!("no recorded column {c}")))
        .collect();
    let rows = res.rows.iter().map(|r| idx.iter().map(|&k| f64::from_bits(r[k])).collect()).collect();
    (res.times.iter().map(|t| f64::from_bits(*t)).collect(), rows)
}

/// `reference/closed_loop/Case1_ref.csv`: its columns, times and rows.
fn reference() -> (Vec<String>, Vec<f64>, Vec<Vec<f64>>) {
    let path: PathBuf = paths::workspace_root().join("reference").join("closed_loop").join("Case1_ref.csv");
    let r = fmu_host::sim::read_csv(&path).unwrap_or_else(|e| panic!("{e}"));
    (r.columns, r.times, r.rows)
}

#[test]
fn case1_closed_loop_through_model_exchange_agrees_with_co_simulation_and_the_reference() {
    let (plant_fmu, ctrl_fmu) = (Fmu::plant(), Fmu::from_path(&paths::controller_fmu()));
    let (plant, ctrl) = (Side::plant(), Side::controller());
    let cols = master::closed_loop_columns();
    let steps = fmu_host::sim::steps(CASE1_STOP, H).unwrap();
    let t0 = std::time::Instant::now();
    let me = |m: usize| {
        master::run(
            &plant_fmu,
            master::Drive::ClosedLoop(&ctrl_fmu),
            &me_options(CASE1_STOP, m, EVERY, cols.clone(), &m.to_string()),
        )
        .unwrap_or_else(|e| panic!("ME closed loop: {e}"))
    };
    let (me_h, me_h2) = (me(1), me(2));
    let ((times, cs_h), (_, cs_h2)) =
        (cs_closed_loop(&plant, &ctrl, H, &cols), cs_closed_loop(&plant, &ctrl, H / 2.0, &cols));
    eprintln!(
        "Case 1, {CASE1_STOP} s, four closed loops in {:.1} s; ME: {} event iteration at initialization, {} events after it \
         (the indicators of Case 1 are constant), {} derivative evaluations, max | |q| - 1 | = {:.2e}",
        t0.elapsed().as_secs_f64(),
        me_h.initial_event_iterations,
        me_h.events,
        me_h.derivative_calls,
        me_h.max_norm_drift
    );
    assert_eq!(me_h.events, 0);
    assert_eq!(me_h.times.len(), times.len());
    for (a, b) in me_h.times.iter().zip(&times) {
        assert!((a - b).abs() < 1e-12, "row times {a} vs {b}");
    }
    let e_me = max_diff(&me_h.rows, &me_h2.rows);
    let e_cs = max_diff(&cs_h, &cs_h2);
    let scale = max_abs(&cs_h);
    check("Case 1 vs Co-Simulation", &cols, &max_diff(&me_h.rows, &cs_h), &e_me, &e_cs, &scale, steps);
    report_half_step("Case 1", &cols, &max_diff(&me_h.rows, &cs_h), &max_diff(&me_h2.rows, &cs_h2));

    // Against the checked-in reference (python/auvcmg/loop.py through fmpy, which the
    // Co-Simulation loop reproduces to 1e-12 (1 + |ref|), host/tests/cross_master.rs): the
    // same bound, plus that slack.
    let (rcols, rtimes, rrows) = reference();
    assert_eq!(rtimes.len(), me_h.times.len(), "the reference's rows");
    eprintln!("Case 1 vs reference/closed_loop/Case1_ref.csv: column, max |ME - ref|, bound");
    for (j, c) in rcols.iter().enumerate() {
        let k = cols.iter().position(|x| x == c).unwrap_or_else(|| panic!("the ME master records no {c}"));
        let d = me_h.rows.iter().zip(&rrows).map(|(a, r)| (a[k] - r[j]).abs()).fold(0.0, f64::max);
        let refmax = rrows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        let bound = SAFETY * RICHARDSON * (e_me[k] + e_cs[k])
            + steps as f64 * f64::EPSILON * (1.0 + scale[k])
            + 1e-12 * (1.0 + refmax);
        eprintln!("  {c:<28} {d:9.2e} {bound:9.2e}");
        assert!(d <= bound, "{c}: max |ME - reference| = {d:e} exceeds {bound:e}");
    }
}
