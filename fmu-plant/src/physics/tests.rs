//! Tests of the plant physics, each against an invariant or an independent computation.
//! Every tolerance is justified where it is used; the measured values quoted in the
//! comments are from `cargo test -p fmu-plant --release` on x86_64 (libm makes them
//! platform-independent up to the order of floating-point reductions, which is fixed here).

use nalgebra::{Matrix6, Vector6};

use super::*;

/// Deterministic SplitMix64 generator (no `rand` dependency), uniform in `[lo, hi)`.
pub(super) struct Rng(pub(super) u64);

impl Rng {
    pub(super) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn norm3(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn sub3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// A state with zero position; the quaternion is normalised.
fn state(q: [f64; 4], nu1: [f64; 3], nu2: [f64; 3], delta: [f64; 4]) -> [f64; NX] {
    let mut x = [0.0; NX];
    x[I_QUAT..I_QUAT + 4].copy_from_slice(&q);
    x[I_NU1..I_NU1 + 3].copy_from_slice(&nu1);
    x[I_NU2..I_NU2 + 3].copy_from_slice(&nu2);
    x[I_DELTA..I_DELTA + 4].copy_from_slice(&delta);
    normalise_quaternion(&mut x);
    x
}

fn quat(x: &[f64; NX]) -> [f64; 4] {
    [x[I_QUAT], x[I_QUAT + 1], x[I_QUAT + 2], x[I_QUAT + 3]]
}

fn qnorm(x: &[f64; NX]) -> f64 {
    x[I_QUAT..I_QUAT + 4].iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Max-norm of the difference, NaN-propagating (`f64::max` would silently drop a NaN).
fn max_abs_diff(a: &[f64; NX], b: &[f64; NX]) -> f64 {
    let mut m = 0.0_f64;
    for (x, y) in a.iter().zip(b) {
        let d = (x - y).abs();
        if d.is_nan() {
            return f64::NAN;
        }
        m = m.max(d);
    }
    m
}

/// Inputs with only the gimbal-rate command set.
fn gimbal_inputs(cmd: [f64; 4]) -> Inputs {
    Inputs { delta_dot_cmd: cmd, ..Inputs::default() }
}

// ---------------------------------------------------------------------------------------
// 1. Quaternion norm
// ---------------------------------------------------------------------------------------

/// Over 10 s of vigorous manoeuvring (Case 2 parameters, commands partly beyond the rate
/// limit so the clamp is exercised) the re-normalised quaternion stays unit to ~1e-15.
///
/// Tolerance: after `q / |q|` the computed norm differs from 1 by a few rounding errors
/// (each of the 4 divisions, squares and the sum and sqrt contributes <= 1/2 ulp of a
/// number <= 1, 1 ulp = 2.2e-16), so 1e-15 (~4.5 ulp) is the right scale. Measured max:
/// 2.2e-16 (1 ulp). Without re-normalisation the drift would grow with the RK4 error.
#[test]
fn quaternion_norm_preserved() {
    let p = Params::preset_a().case2();
    let mut x = state([0.3, 0.2, 0.5, -0.7874], [0.5, 0.0, 0.0], [0.1, -0.2, 0.05], [0.0; 4]);
    let big_h = 0.01;
    let mut worst = 0.0_f64;
    let mut max_rate = 0.0_f64;
    for k in 0..1000 {
        let t = k as f64 * big_h;
        let cmd =
            [2.5 * libm::sin(0.9 * t), -0.4 * libm::cos(0.3 * t), 0.6 * libm::sin(2.1 * t), -3.0 * libm::cos(0.05 * t)];
        let u = Inputs { delta_dot_cmd: cmd, tau_u: 2.0, d_ext: [0.0; 3] };
        advance(&p, t, &mut x, &u, big_h, 1e-3);
        let dev = (qnorm(&x) - 1.0).abs();
        assert!(dev.is_finite(), "state blew up at t = {t}");
        worst = worst.max(dev);
        let applied = outputs(&p, t, &x, &u).delta_dot;
        for r in applied {
            max_rate = max_rate.max(r.abs());
        }
    }
    assert!(worst <= 1e-15, "quaternion norm deviation {worst:e}");
    // The clamp was active: |cmd| reached 3 > rate_max = 2, but no applied rate exceeds 2.
    assert_eq!(max_rate, p.rate_max);
}

// ---------------------------------------------------------------------------------------
// 2. Conservation of angular (and linear) momentum in vacuum
// ---------------------------------------------------------------------------------------

/// Without environment (no hydrodynamics, no added mass, no restoring moment, no
/// disturbance), no thrust and no external torque, the model reduces to
/// `d/dt (I nu2 + H) + nu2 x (I nu2 + H) = 0`, i.e. `d/dt [E(q)(I(t) nu2 + H)] = 0`, for
/// ANY gimbal motion and ANY inertia law (the `-I' nu2` term of f2 exactly cancels the
/// `I' nu2` part of `d/dt (I nu2)`). Likewise `m nu1' = -m nu2 x nu1` conserves the
/// earth-frame linear momentum `m E(q) nu1`. This checks the signs and the frames of the
/// gyroscopic, CMG-reaction and `I'` terms, the quaternion kinematics and E(q) together.
///
/// The gimbals are driven hard (|H| changes by order J0 = 100 N m s), which spins the
/// vehicle at up to 48 rad/s; time-varying inertia (Case 2's a_i) is on.
///
/// Measured (max over 10 s of |L(t) - L(0)| / |L(0)|, |L(0)| = 61.7 N m s):
/// h = 4e-4: 3.2e-11, 2e-4: 2.4e-12, 1e-4: 1.6e-12 (round-off floor), 5e-5: 4.1e-12.
/// Linear momentum (relative): 4e-4: 1.8e-7, 2e-4: 1.1e-8, 1e-4: 7.1e-10, 5e-5: 4.5e-11
/// (clean 4th order: the body-frame nu1 is rotated at up to 48 rad/s, so RK4's phase
/// error is larger there than on L, which stays almost aligned with the spin axis).
/// With h = 1e-4 the angular drift is ~600x below the required 1e-9; the linear one is
/// checked against 1e-8 (14x margin over the measured 7.1e-10, which is RK4 truncation).
/// Mutation check done while writing this test: flipping the sign of the `I' nu2`, the
/// gyroscopic, or the `J0 C delta'` term of f2 gives angular drifts of 0.12, 0.38 and
/// 5.6, flipping `xi^x` in (4) gives 1.7.
#[test]
fn momentum_conserved_without_environment() {
    // J0 pinned at the 100 N m s the tolerances and measured drifts below were taken with.
    let mut p = Params { j0: 100.0, ..Params::preset_a().without_environment() };
    p.a_i = [0.1, 0.2, 0.3];
    let mut x = state([0.1, -0.2, 0.3, 0.9], [0.5, 0.1, -0.2], [0.1, -0.2, 0.3], [0.1, -0.2, 0.3, 0.4]);
    let big_h = 0.01;
    let h_max = 1e-4;
    let l0 = outputs(&p, 0.0, &x, &Inputs::default()).l_earth;
    let lin = |x: &[f64; NX]| mat3_vec(&rotation(&quat(x)), &[x[I_NU1], x[I_NU1 + 1], x[I_NU1 + 2]]);
    let pl0 = lin(&x);
    let mut drift = 0.0_f64;
    let mut drift_lin = 0.0_f64;
    let mut max_rate = 0.0_f64;
    for k in 0..1000 {
        let t = k as f64 * big_h;
        let u = gimbal_inputs([0.3 * libm::sin(t), -0.2 * libm::cos(0.7 * t), 0.25, -0.1 * libm::sin(1.3 * t)]);
        advance(&p, t, &mut x, &u, big_h, h_max);
        let l = outputs(&p, t + big_h, &x, &u).l_earth;
        let d = norm3(&sub3(&l, &l0)) / norm3(&l0);
        let dl = norm3(&sub3(&lin(&x), &pl0)) / norm3(&pl0);
        assert!(d.is_finite() && dl.is_finite(), "blew up at t = {t}");
        drift = drift.max(d);
        drift_lin = drift_lin.max(dl);
        max_rate = max_rate.max(norm3(&[x[I_NU2], x[I_NU2 + 1], x[I_NU2 + 2]]));
    }
    assert!(drift < 1e-9, "angular momentum drift {drift:e}");
    assert!(drift_lin < 1e-8, "linear momentum drift {drift_lin:e}");
    // The test is not trivial: the vehicle really was spun up by the cluster.
    assert!(max_rate > 10.0, "max |nu2| = {max_rate}");
}

// ---------------------------------------------------------------------------------------
// 3. CMG Jacobian against finite differences
// ---------------------------------------------------------------------------------------

/// `cmg_jacobian` equals the central-difference Jacobian of `cmg_momentum / J0`.
///
/// Tolerance: the central difference with step h has truncation error h^2/6 |H'''|/J0 and
/// round-off ~ eps |H|/J0 / h. Each entry of H/J0 is a sum of at most 4 sines/cosines
/// with coefficients <= 1, so |H'''|/J0 <= 1 per column entry and |H|/J0 <= 4: with
/// h = 1e-5 that is <= 1.7e-11 + 2.2e-16 * 4 / 1e-5 = 1.0e-10. 1e-9 leaves a 10x margin
/// and is still 8 orders of magnitude below the entries (order 1), so any wrong entry or
/// sign fails. Measured max error over 200 random (beta, delta): 4.1e-11.
#[test]
fn cmg_jacobian_matches_finite_differences() {
    let mut rng = Rng(0x5eed_cafe);
    let j0 = 73.0; // any J0: C must not depend on it
    let hstep = 1e-5;
    let mut worst = 0.0_f64;
    for trial in 0..200 {
        let beta = if trial % 2 == 0 { default_beta() } else { rng.uniform(0.1, 1.5) };
        let delta: [f64; 4] = core::array::from_fn(|_| rng.uniform(-4.0, 4.0));
        let c = cmg_jacobian(beta, &delta);
        for j in 0..4 {
            let mut dp = delta;
            let mut dm = delta;
            dp[j] += hstep;
            dm[j] -= hstep;
            let hp = cmg_momentum(beta, j0, &dp);
            let hm = cmg_momentum(beta, j0, &dm);
            for i in 0..3 {
                let fd = (hp[i] - hm[i]) / (2.0 * hstep) / j0;
                worst = worst.max((fd - c[i][j]).abs());
            }
        }
    }
    assert!(worst < 1e-9, "max |C - C_fd| = {worst:e}");
}

// ---------------------------------------------------------------------------------------
// 4. Steady surge speed
// ---------------------------------------------------------------------------------------

/// Under thrust alone (gimbals still at 0, no disturbance, level attitude) the model is
/// the 1-DOF ODE `(m - X_ud) u' = X_uu u|u| + tau_u` with `u(0) = 0`, whose exact
/// solution is `u(t) = U tanh(k U t)`, `x(t) = ln(cosh(k U t)) / k`,
/// `U = sqrt(tau_u / -X_uu)`, `k = -X_uu / (m - X_ud)`. Checked along the whole run and,
/// at t = 300 s (k U t = 17.2, so `U - u < 2 U e^{-34} ~ 4e-15`), u equals the steady speed.
///
/// Tolerances: RK4 with h = 0.05 on a time scale 1/(2kU) = 8.7 s has a global relative
/// error of order (h/8.7)^4 ~ 1e-9 at worst, so 1e-9 m/s bounds |u - u_exact| (measured
/// max 1.1e-12 m/s) and 1e-8 m bounds |x - x_exact| on x up to 320 m (measured 2.2e-11 m).
/// The final value is checked to 1e-12 relative (measured 1.7e-14): the exact solution
/// is within 2 e^{-34} ~ 2e-15 of U at 300 s, and an RK4 fixed point is an exact root of
/// X_uu u^2 + tau_u = 0 up to round-off. All other states must stay exactly at rest
/// (bitwise zero / identity quaternion).
#[test]
fn steady_surge_speed() {
    let p = Params { a_d: [0.0; 3], ..Params::preset_a() };
    let tau_u = 2.0;
    let u_ss = libm::sqrt(tau_u / -p.x_uu);
    let k = -p.x_uu / (p.m - p.x_ud);
    let inp = Inputs { tau_u, ..Inputs::default() };
    let mut x = state([0.0, 0.0, 0.0, 1.0], [0.0; 3], [0.0; 3], [0.0; 4]);
    let big_h = 0.1;
    let mut worst_u = 0.0_f64;
    let mut worst_x = 0.0_f64;
    for n in 0..3000 {
        let t = n as f64 * big_h;
        advance(&p, t, &mut x, &inp, big_h, 0.05);
        let te = t + big_h;
        let a = k * u_ss * te;
        let u_exact = u_ss * libm::tanh(a);
        // ln cosh a = a + ln((1 + e^{-2a}) / 2), overflow-free.
        let x_exact = (a + libm::log(0.5 * (1.0 + libm::exp(-2.0 * a)))) / k;
        worst_u = worst_u.max((x[I_NU1] - u_exact).abs());
        worst_x = worst_x.max((x[I_POS] - x_exact).abs());
    }
    assert!(worst_u < 1e-9, "max |u - u_exact| = {worst_u:e}");
    assert!(worst_x < 1e-8, "max |x - x_exact| = {worst_x:e}");
    let rel = (x[I_NU1] - u_ss).abs() / u_ss;
    assert!(rel < 1e-12, "u(300) = {}, U = {u_ss}, rel {rel:e}", x[I_NU1]);
    for (i, &v) in x.iter().enumerate() {
        if i != I_POS && i != I_NU1 && i != I_QUAT + 3 {
            assert_eq!(v, 0.0, "state {i} left rest");
        }
    }
    assert_eq!(x[I_QUAT + 3], 1.0);
}

// ---------------------------------------------------------------------------------------
// 5. Righting moment
// ---------------------------------------------------------------------------------------

/// Environment without disturbance; no inputs.
fn calm() -> Params {
    Params { a_d: [0.0; 3], ..Params::preset_a() }
}

/// Run `t_end` seconds at H = 0.01 (h_max = 0.01) from `x`, returning the extrema of the
/// Euler angle `axis` (values at the communication points where the corresponding rate
/// changes sign) and the final state.
fn extrema(p: &Params, x: &mut [f64; NX], axis: usize, t_end: f64) -> Vec<f64> {
    let big_h = 0.01;
    let inp = Inputs::default();
    let mut out = Vec::new();
    let mut prev_rate = x[I_NU2 + axis];
    let mut prev_angle = outputs(p, 0.0, x, &inp).euler[axis];
    let n = (t_end / big_h).round() as usize;
    for k in 0..n {
        let t = k as f64 * big_h;
        advance(p, t, x, &inp, big_h, 0.01);
        let rate = x[I_NU2 + axis];
        let angle = outputs(p, t + big_h, x, &inp).euler[axis];
        if prev_rate != 0.0 && rate != 0.0 && (rate > 0.0) != (prev_rate > 0.0) {
            // the extremum lies in this step: take the larger-magnitude sample
            out.push(if angle.abs() > prev_angle.abs() { angle } else { prev_angle });
        }
        prev_rate = rate;
        prev_angle = angle;
    }
    out
}

/// Check the extremum sequence of a damped oscillation about zero: it starts on the side
/// of the initial tilt `a0` with smaller magnitude, then alternates in sign with strictly
/// decreasing magnitude.
fn assert_damped_oscillation(a0: f64, ext: &[f64], min_count: usize, what: &str) {
    assert!(ext.len() >= min_count, "{what}: only {} extrema: {ext:?}", ext.len());
    let mut prev = a0;
    for &e in ext {
        assert!(e * prev < 0.0, "{what}: no sign change {prev} -> {e} in {ext:?}");
        assert!(e.abs() < prev.abs(), "{what}: amplitude grew {prev} -> {e}");
        prev = e;
    }
}

/// A vehicle rolled by phi0 (and nothing else) feels K = -m g h sin(phi0): the initial roll
/// acceleration is exactly `-m g h sin(phi0) / (Ix - K_pd)` (roll has no added-mass
/// coupling), opposite to the tilt; it then oscillates about zero with decaying amplitude
/// (K_pp damping). Tolerance on the initial acceleration: 1e-12 relative, a few ulp of
/// the ~10 floating-point operations on each side (both sides evaluate the same formula
/// differently: via E32 and via the 6x6 LU). Period ~1.3 s, so 20 s show 31 extrema;
/// measured: from 0.3 rad the extrema are -0.247, 0.211, -0.184, ... decaying to ~0.055
/// rad at 20 s (quadratic damping: slow decay at small amplitude).
#[test]
fn roll_restoring_moment() {
    let p = calm();
    for phi0 in [0.3_f64, -0.2] {
        let mut x = state([libm::sin(phi0 / 2.0), 0.0, 0.0, libm::cos(phi0 / 2.0)], [0.0; 3], [0.0; 3], [0.0; 4]);
        let inp = Inputs::default();
        assert!((outputs(&p, 0.0, &x, &inp).euler[0] - phi0).abs() < 1e-15);
        let dx = derivatives(&p, 0.0, &x, &inp);
        let expected = -p.m * p.g * p.h_meta * libm::sin(phi0) / (p.ix - p.k_pd);
        assert!(dx[I_NU2] * phi0 < 0.0, "roll acceleration does not oppose the tilt");
        assert!(((dx[I_NU2] - expected) / expected).abs() < 1e-12);
        for i in [I_NU1, I_NU1 + 1, I_NU1 + 2, I_NU2 + 1, I_NU2 + 2] {
            assert_eq!(dx[i], 0.0, "pure roll must not excite state {i}");
        }
        let ext = extrema(&p, &mut x, 0, 20.0);
        assert_damped_oscillation(phi0, &ext, 20, "roll");
        assert!(ext.last().unwrap().abs() < 0.6 * phi0.abs());
    }
}

/// A vehicle pitched by theta0 feels M = -m g h sin(theta0). Pitch is coupled to heave by
/// the added-mass entries Z_qd, M_wd, so the expected initial accelerations come from the
/// 2x2 block [[m - Z_wd, -Z_qd], [-M_wd, Iy - M_qd]] [w', q'] = [0, -m g h sin theta0],
/// solved here by Cramer's rule (independent of the LU). Tolerance 1e-12 relative as for
/// roll. The pitch rate must oppose the tilt, and the pitch angle oscillates about zero
/// with decaying amplitude (strong M_qq = -188 damping, period ~8 s; run 80 s). Measured:
/// from 0.3 rad the extrema are -0.0220, 0.0131, -0.0093, ... (20 in 80 s, down to
/// 0.0016 rad): the heavy quadratic damping kills most of the tilt in the first swing.
#[test]
fn pitch_restoring_moment() {
    let p = calm();
    for th0 in [0.3_f64, -0.25] {
        let mut x = state([0.0, libm::sin(th0 / 2.0), 0.0, libm::cos(th0 / 2.0)], [0.0; 3], [0.0; 3], [0.0; 4]);
        let inp = Inputs::default();
        assert!((outputs(&p, 0.0, &x, &inp).euler[1] - th0).abs() < 1e-15);
        let dx = derivatives(&p, 0.0, &x, &inp);
        let (a, b, c, d) = (p.m - p.z_wd, -p.z_qd, -p.m_wd, p.iy - p.m_qd);
        let rhs = -p.m * p.g * p.h_meta * libm::sin(th0);
        let det = a * d - b * c;
        let q_dot = a * rhs / det;
        let w_dot = -b * rhs / det;
        assert!(dx[I_NU2 + 1] * th0 < 0.0, "pitch acceleration does not oppose the tilt");
        assert!(((dx[I_NU2 + 1] - q_dot) / q_dot).abs() < 1e-12);
        assert!(((dx[I_NU1 + 2] - w_dot) / w_dot).abs() < 1e-12);
        for i in [I_NU1, I_NU1 + 1, I_NU2, I_NU2 + 2] {
            assert_eq!(dx[i], 0.0, "pure pitch must not excite state {i}");
        }
        let ext = extrema(&p, &mut x, 1, 80.0);
        assert_damped_oscillation(th0, &ext, 4, "pitch");
        assert!(ext.last().unwrap().abs() < 0.5 * th0.abs());
    }
}

// ---------------------------------------------------------------------------------------
// 6. Convergence order
// ---------------------------------------------------------------------------------------

fn run_convergence(p: &Params, h_max: f64, t_end: f64) -> [f64; NX] {
    let mut x = state([0.05, -0.1, 0.2, 0.97], [1.0, 0.1, -0.05], [0.2, -0.1, 0.15], [0.2, -0.3, 0.1, 0.4]);
    let big_h = 0.1;
    let n = (t_end / big_h).round() as usize;
    for k in 0..n {
        let t = k as f64 * big_h;
        // held per communication step, so every run sees the same piecewise-constant input
        let u = Inputs {
            delta_dot_cmd: [
                0.1 * libm::sin(2.0 * t),
                -0.08 * libm::cos(1.5 * t),
                0.05,
                0.12 * libm::sin(3.0 * t + 0.4),
            ],
            tau_u: 2.0,
            d_ext: [0.0; 3],
        };
        advance(p, t, &mut x, &u, big_h, h_max);
    }
    x
}

/// RK4 is 4th order: halving h divides the global error by ~16. Preset A hydrodynamics,
/// Case 1 disturbance, time-varying inertia, gimbals moving, thrust on, 3 s. Error = max
/// over the 17 states against a run at h = 0.1/1024 (whose own error is ~32^4 = 1e6 times
/// smaller than the finest tested one, i.e. ~3e-13). Measured errors at h = 0.0125,
/// 0.00625, 0.003125: 9.9e-5, 5.7e-6, 3.3e-7, ratios 17.4 and 17.0 (and 16.4 from 0.025;
/// from 0.05 down it is pre-asymptotic, and h = 0.1 diverges). Accepted: 12..20.
#[test]
fn rk4_convergence_order() {
    // J0 pinned at the 100 N m s the measured errors and ratios below were taken with.
    let mut p = Params { j0: 100.0, ..Params::preset_a() };
    p.a_i = [0.1, 0.2, 0.3];
    let t_end = 3.0;
    let reference = run_convergence(&p, 0.1 / 1024.0, t_end);
    let errs: Vec<f64> =
        [0.0125, 0.00625, 0.003125].iter().map(|&h| max_abs_diff(&run_convergence(&p, h, t_end), &reference)).collect();
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!((12.0..=20.0).contains(&ratio), "errors {errs:?}, ratio {ratio}");
    }
}

// ---------------------------------------------------------------------------------------
// 7. Cluster at delta = 0
// ---------------------------------------------------------------------------------------

/// At delta = 0, C = [[-cb, 0, cb, 0], [0, -cb, 0, cb], [sb, sb, sb, sb]], whose rows are
/// mutually orthogonal, so C C^T = diag(2 cb^2, 2 cb^2, 4 sb^2) and
/// det(C C^T) = 16 cos^4(beta) sin^2(beta); for beta = acos(1/sqrt 3) (cb^2 = 1/3,
/// sb^2 = 2/3) that is 32/27. Tolerance 1e-14 absolute on values of order 1: the Gram
/// determinant involves ~30 operations on entries <= 4, each within 1/2 ulp.
/// H(0) = 0 exactly: the terms cancel pairwise (-c2 + c4 = 0, c1 - c3 = 0, sines are 0).
#[test]
fn cluster_at_zero_gimbal_angles() {
    let beta = default_beta();
    let c = cmg_jacobian(beta, &[0.0; 4]);
    assert!((singular_measure(&c) - 32.0 / 27.0).abs() < 1e-14);
    for beta in [0.3_f64, 0.7, 1.2, default_beta()] {
        let (cb, sb) = (libm::cos(beta), libm::sin(beta));
        let closed = 16.0 * (cb * cb) * (cb * cb) * (sb * sb);
        let c = cmg_jacobian(beta, &[0.0; 4]);
        assert!((singular_measure(&c) - closed).abs() < 1e-14, "beta {beta}");
    }
    assert_eq!(cmg_momentum(beta, DEFAULT_J0, &[0.0; 4]), [0.0; 3]);
    let o = outputs(
        &Params::preset_a(),
        0.0,
        &state([0.0, 0.0, 0.0, 1.0], [0.0; 3], [0.0; 3], [0.0; 4]),
        &Inputs::default(),
    );
    assert_eq!(o.h_cmg, [0.0; 3]);
    assert!((o.sing_measure - 32.0 / 27.0).abs() < 1e-14);
}

// ---------------------------------------------------------------------------------------
// 8. substep_count
// ---------------------------------------------------------------------------------------

// The rule itself is tested where it lives, fmu_runtime::substeps (shared with the
// controller); here only that the plant uses it.
#[test]
fn the_plant_counts_substeps_by_the_shared_rule() {
    assert_eq!(substep_count(0.3, 0.1), fmu_runtime::substeps::substep_count(0.3, 0.1));
    assert_eq!(substep_count(0.3, 0.1), 3);
}

/// `advance` takes n equal substeps starting at t + k H/n: it must be bitwise identical to
/// calling `rk4_step` by hand that way (time-dependent parameters on, so the stage times
/// matter).
#[test]
fn advance_matches_manual_substeps() {
    // J0 pinned at 100 N m s: with 300 the clamped 5 rad/s command on gimbal 4 spins the
    // light roll axis up so fast that RK4 at 0.025 s diverges to NaN (and NaN != NaN).
    let p = Params { j0: 100.0, ..Params::preset_a().case2() };
    let x0 = state([0.1, 0.2, -0.1, 0.95], [1.0, 0.05, 0.0], [0.1, 0.0, -0.1], [0.1, 0.2, 0.3, 0.4]);
    let u = gimbal_inputs([0.1, -0.2, 0.3, 5.0]);
    let (t, big_h, h_max) = (12.3, 0.1, 0.03);
    let mut xa = x0;
    let n = advance(&p, t, &mut xa, &u, big_h, h_max);
    assert_eq!(n, 4);
    let mut xm = x0;
    for k in 0..4 {
        rk4_step(&p, t + k as f64 * (big_h / 4.0), &mut xm, &u, big_h / 4.0);
    }
    assert_eq!(xa, xm);
    // the clamped rate is what the gimbal integrated: delta4 grew by exactly rate_max * H
    assert!((xa[I_DELTA + 3] - (0.4 + p.rate_max * big_h)).abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------
// Further checks of the building blocks
// ---------------------------------------------------------------------------------------

#[test]
fn sign0_and_clamp() {
    assert_eq!(sign0(0.0), 0.0);
    assert_eq!(sign0(-0.0), 0.0);
    assert_eq!(sign0(1e-300), 1.0);
    assert_eq!(sign0(-3.0), -1.0);
    assert!(sign0(f64::NAN).is_nan());
    assert_eq!(clamp_rates(2.0, &[3.0, -3.0, 1.5, -0.0]), [2.0, -2.0, 1.5, -0.0]);
    assert_eq!(clamp_rates(-2.0, &[3.0, -3.0, 1.5, 0.0]), [2.0, -2.0, 1.5, 0.0]);
    assert!(clamp_rates(f64::NAN, &[0.0; 4]).iter().all(|v| v.is_nan()));
    assert!(clamp_rates(2.0, &[f64::NAN, 0.0, 0.0, 0.0])[0].is_nan());
    // Case 2's sign disturbance is silent for a vehicle at rest
    let p = Params::preset_a().case2();
    assert_eq!(disturbance(&p, 0.0, &[0.0; 3]), [0.0; 3]);
    assert_eq!(disturbance(&p, 0.0, &[1.0, -1.0, 0.0]), [0.1, -0.1, 0.0]);
}

/// E(q) is orthonormal with det +1, maps body x of a yaw-by-psi quaternion to
/// (cos psi, sin psi, 0), and (11) recovers known Euler angles from the ZYX composition.
/// Tolerance 1e-14: a handful of roundings on order-1 numbers.
#[test]
fn rotation_and_euler_angles() {
    let mut rng = Rng(42);
    for _ in 0..100 {
        let (phi, th, psi) = (rng.uniform(-3.0, 3.0), rng.uniform(-1.5, 1.5), rng.uniform(-3.0, 3.0));
        // q = q_z(psi) * q_y(theta) * q_x(phi) (Hamilton, scalar last)
        let (cr, sr) = (libm::cos(phi / 2.0), libm::sin(phi / 2.0));
        let (cp, sp) = (libm::cos(th / 2.0), libm::sin(th / 2.0));
        let (cy, sy) = (libm::cos(psi / 2.0), libm::sin(psi / 2.0));
        let q = [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ];
        let e = rotation(&q);
        for i in 0..3 {
            for j in 0..3 {
                let g: f64 = (0..3).map(|k| e[k][i] * e[k][j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((g - want).abs() < 1e-14);
            }
        }
        assert!((det3(&e) - 1.0).abs() < 1e-14);
        let eul = euler_from_rotation(&e);
        assert!((eul[0] - phi).abs() < 1e-12, "{eul:?} vs {phi} {th} {psi}");
        assert!((eul[1] - th).abs() < 1e-12);
        assert!((eul[2] - psi).abs() < 1e-12);
    }
    let psi = 0.7_f64;
    let e = rotation(&[0.0, 0.0, libm::sin(psi / 2.0), libm::cos(psi / 2.0)]);
    assert!((e[0][0] - libm::cos(psi)).abs() < 1e-15);
    assert!((e[1][0] - libm::sin(psi)).abs() < 1e-15);
}

/// The quaternion kinematics (4) are q' = 1/2 q (x) [nu2; 0] (body rates): a constant body
/// rate about z integrates to a yaw of r t.
#[test]
fn quaternion_kinematics_constant_rate() {
    let p = Params::preset_a().without_environment();
    let r = 0.4;
    let mut x = state([0.0, 0.0, 0.0, 1.0], [0.0; 3], [0.0, 0.0, r], [0.0; 4]);
    let dt = 0.01;
    for k in 0..100 {
        rk4_step(&p, k as f64 * dt, &mut x, &Inputs::default(), dt);
    }
    let eul = outputs(&p, 1.0, &x, &Inputs::default()).euler;
    // RK4 on a pure rotation with omega h = 4e-3: global phase error of order
    // (omega h)^4 omega t / 120 ~ 1e-12 (measured 5.3e-14, partly round-off); bound 1e-11.
    assert!((eul[2] - r * 1.0).abs() < 1e-11, "{eul:?}");
    assert!(eul[0].abs() < 1e-15 && eul[1].abs() < 1e-15);
}

/// Without the environment, gimbal torque on a vehicle at rest with a still cluster:
/// tau_cmg = -J0 C delta' enters f2 with the documented sign (Newton's third law: the
/// body accelerates against the rate of change of the cluster momentum).
#[test]
fn cmg_torque_sign() {
    let p = Params::preset_a().without_environment();
    let x = state([0.0, 0.0, 0.0, 1.0], [0.0; 3], [0.0; 3], [0.0; 4]);
    let u = gimbal_inputs([0.0, 0.0, 0.0, 0.5]);
    let dx = derivatives(&p, 0.0, &x, &u);
    let o = outputs(&p, 0.0, &x, &u);
    // gimbal 4 at delta = 0: dH/dt = J0 [0, cb, sb] 0.5
    let (cb, sb) = (libm::cos(p.beta), libm::sin(p.beta));
    let want = [0.0, -p.j0 * cb * 0.5, -p.j0 * sb * 0.5];
    for k in 0..3 {
        assert!((o.tau_cmg[k] - want[k]).abs() < 1e-12);
        let i_k = [p.ix, p.iy, p.iz][k];
        assert!((dx[I_NU2 + k] * i_k - want[k]).abs() < 1e-12);
    }
}

/// Non-finite input never panics; it propagates as NaN. A singular mass matrix gives NaN
/// accelerations.
#[test]
fn non_finite_input_does_not_panic() {
    let p = Params::preset_a();
    let mut x = state([0.0, 0.0, 0.0, 1.0], [1.0; 3], [0.1; 3], [0.0; 4]);
    x[I_NU2] = f64::NAN;
    let dx = derivatives(&p, 0.0, &x, &Inputs::default());
    assert!(dx.iter().any(|v| v.is_nan()));
    let mut y = x;
    advance(&p, 0.0, &mut y, &Inputs::default(), 0.1, 0.01);
    assert!(y.iter().any(|v| v.is_nan()));
    let _ = outputs(&p, 0.0, &y, &Inputs::default());

    let bad = Params { m: 0.0, x_ud: 0.0, ..Params::preset_a() };
    let x = state([0.0, 0.0, 0.0, 1.0], [1.0; 3], [0.1; 3], [0.0; 4]);
    let dx = derivatives(&bad, 0.0, &x, &Inputs::default());
    assert!(dx[I_NU1].is_nan());

    let inf_in = Inputs {
        delta_dot_cmd: [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 0.0],
        tau_u: f64::INFINITY,
        d_ext: [f64::NAN; 3],
    };
    let mut z = state([0.0, 0.0, 0.0, 1.0], [0.0; 3], [0.0; 3], [0.0; 4]);
    let _ = derivatives(&p, f64::INFINITY, &z, &inf_in);
    rk4_step(&p, f64::NAN, &mut z, &inf_in, f64::INFINITY);
    let _ = outputs(&p, f64::NAN, &z, &inf_in);
    let mut zero_q = [0.0; NX];
    normalise_quaternion(&mut zero_q);
    assert!(zero_q[I_QUAT].is_nan());
}

/// Preset B differs from A in exactly the five documented entries; Case 2 and
/// without_environment change only what they say.
#[test]
fn presets() {
    let a = Params::preset_a();
    let b = Params::preset_b();
    let back = Params { y_vv: a.y_vv, k_pd: a.k_pd, k_pp: a.k_pp, m_qq: a.m_qq, n_rr: a.n_rr, ..b };
    assert_eq!(back, a);
    assert_eq!((b.y_vv, b.k_pd, b.k_pp, b.m_qq, b.n_rr), (-131.0, -0.0141, -0.0013, -9.40, -9.40));
    assert_eq!(a.j0, DEFAULT_J0);
    assert_eq!(a.rate_max, DEFAULT_RATE_MAX);
    assert!((libm::cos(a.beta) - 1.0 / libm::sqrt(3.0)).abs() < 1e-15);
    let c2 = a.case2();
    assert_eq!(c2.c_sig, [0.1; 3]);
    assert_eq!(c2.a_d, [1.0, 2.0, 3.0]);
    assert_eq!(c2.a_i, [0.1, 0.2, 0.3]);
    assert_eq!(Params { c_sig: a.c_sig, a_d: a.a_d, a_i: a.a_i, ..c2 }, a);
    let v = b.case2().without_environment();
    assert_eq!(mass_matrix(&v, 0.0), Matrix6::from_diagonal(&Vector6::new(v.m, v.m, v.m, v.ix, v.iy, v.iz)));
    let (f1, f2) = hydrodynamics(&v, &rotation(&[0.3, 0.1, 0.2, 0.9]), &[1.0, 2.0, 3.0], &[0.4, 0.5, 0.6], 0.0);
    assert_eq!((f1, f2), ([0.0; 3], [0.0; 3]));
    assert_eq!(disturbance(&v, 3.0, &[1.0; 3]), [0.0; 3]);
    assert_eq!(v.a_i, [0.1, 0.2, 0.3]);
}

// ---------------------------------------------------------------------------------------
// 9. Actuator faults: dead zone, rate limit, effectiveness, stuck gimbal
// ---------------------------------------------------------------------------------------

/// Bit patterns of an array (so that `-0.0` and `+0.0` differ, and NaN equals NaN).
fn bits4(a: &[f64; 4]) -> [u64; 4] {
    a.map(f64::to_bits)
}

/// Commands that exercise every branch of the actuator model: signed zeros, tiny values,
/// values on both sides of a 0.05 dead zone and of the 2 rad/s limit, infinities.
const EDGE_CMDS: [f64; 16] =
    [0.0, -0.0, 1e-300, -1e-300, 0.01, -0.049, 0.05, -0.05, 0.0501, -0.3, 1.0, 1.99, 2.0, -2.05, 3.0, f64::INFINITY];

/// With the no-fault values every preset's applied rates are `clamp_rates` bit for bit,
/// over the edge commands, NaN, -inf and 10^4 random commands in [-5, 5].
#[test]
fn no_fault_applied_rates_are_the_clamp_bitwise() {
    let mut rng = Rng(7);
    for p in [Params::preset_a(), Params::preset_b(), Params::preset_a().case2(), Params::default()] {
        assert_eq!((p.dead_zone, p.effectiveness, p.stuck), (0.0, [1.0; 4], [false; 4]));
        let mut cmds: Vec<[f64; 4]> = EDGE_CMDS.chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect();
        cmds.push([f64::NAN, f64::NEG_INFINITY, -0.0, 0.0]);
        cmds.extend((0..10_000).map(|_| core::array::from_fn(|_| rng.uniform(-5.0, 5.0))));
        for cmd in cmds {
            assert_eq!(bits4(&applied_rates(&p, &cmd)), bits4(&clamp_rates(p.rate_max, &cmd)), "{cmd:?}");
        }
    }
}

/// FNV-1a hash of the bits of every state and plotted output after every communication
/// step of a 10 s run: Case 2 (time-varying inertia, sign disturbance), thrust, external
/// torque, and gimbal commands with signed zeros, tiny values and peaks beyond rate_max.
fn trajectory_hash(p: &Params) -> u64 {
    let mut x = state([0.1, -0.2, 0.3, 0.9], [0.5, 0.1, -0.2], [0.1, -0.2, 0.3], [0.1, -0.2, 0.3, 0.4]);
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    let mut eat = |v: f64| {
        for b in v.to_bits().to_le_bytes() {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    let big_h = 0.01;
    for k in 0..1000 {
        let t = k as f64 * big_h;
        let cmd = match k % 5 {
            0 => [0.0, -0.0, 1e-3, -1e-3],
            _ => [
                2.5 * libm::sin(0.9 * t),
                -0.04 * libm::cos(0.3 * t),
                0.6 * libm::sin(2.1 * t),
                -3.0 * libm::cos(0.05 * t),
            ],
        };
        let u = Inputs { delta_dot_cmd: cmd, tau_u: 2.0, d_ext: [0.1, -0.2, 0.05] };
        advance(p, t, &mut x, &u, big_h, 1e-3);
        let o = outputs(p, t + big_h, &x, &u);
        let plotted =
            o.euler.iter().chain(&o.h_cmg).chain(&o.tau_cmg).chain(&o.delta_dot).chain(&o.d).chain(&o.l_earth);
        for v in x.iter().chain(plotted) {
            eat(*v);
        }
        eat(o.sing_measure);
    }
    hash
}

/// The defaults give the same trajectory as the code before the fault model existed, to
/// the bit: the golden hash was recorded with the physics of commit dc3f5ce (where
/// `delta' = clamp_rates(rate_max, cmd)`), in release and debug builds alike (`libm` and
/// exact IEEE arithmetic only, no FMA contraction in Rust), for preset A + Case 2 with the
/// CMG constants of that time pinned here (J0 = 100 N m s, rate_max = 2 rad/s), so that
/// re-sizing the defaults does not touch this test. A deliberate change of the physics
/// changes the hash; re-record it then (print `trajectory_hash`), after checking that the
/// change was meant. A fault that is set must change it.
#[test]
fn no_fault_trajectory_is_bit_identical_to_before_the_fault_model() {
    const GOLDEN: u64 = 0xe3fd_4b02_1861_88ad;
    let p = Params { j0: 100.0, rate_max: 2.0, ..Params::preset_a().case2() };
    assert_eq!((p.dead_zone, p.effectiveness, p.stuck), (DEFAULT_DEAD_ZONE, DEFAULT_EFFECTIVENESS, DEFAULT_STUCK));
    assert_eq!(trajectory_hash(&p), GOLDEN);
    // Explicit no-fault values are the defaults; an active fault is seen by the hash.
    let explicit = Params { dead_zone: 0.0, effectiveness: [1.0; 4], stuck: [false; 4], ..p };
    assert_eq!(trajectory_hash(&explicit), GOLDEN);
    assert_ne!(trajectory_hash(&Params { dead_zone: 1e-3, ..p }), GOLDEN);
    assert_ne!(trajectory_hash(&Params { effectiveness: [1.0, 1.0, 0.999, 1.0], ..p }), GOLDEN);
    assert_ne!(trajectory_hash(&Params { stuck: [false, false, false, true], ..p }), GOLDEN);
}

/// The dead zone against its closed form: `|cmd| <= dz` gives a (signed) zero, beyond it
/// exactly `cmd - sign(cmd) dz` (the same single subtraction, so bitwise), continuous at
/// the band's edge; a negative `dead_zone` acts as its magnitude; NaN propagates.
#[test]
fn dead_zone_closed_form() {
    let dz = 0.05;
    let out = apply_dead_zone(dz, &[0.03, -0.049_999, 0.05, -0.05]);
    assert_eq!(bits4(&out), bits4(&[0.0, -0.0, 0.0, -0.0]));
    let cmd = [0.3, -0.3, 0.050_000_1, -1.7];
    assert_eq!(bits4(&apply_dead_zone(dz, &cmd)), bits4(&[0.3 - dz, -0.3 + dz, 0.050_000_1 - dz, -1.7 + dz]));
    assert_eq!(apply_dead_zone(-dz, &cmd), apply_dead_zone(dz, &cmd));
    // continuity at the edge: just outside the band the output is just above 0
    let edge = apply_dead_zone(dz, &[dz * (1.0 + 1e-12), 0.0, 0.0, 0.0])[0];
    assert!(edge > 0.0 && edge < 1e-13, "{edge:e}");
    // infinite commands stay infinite (the clamp limits them), NaN propagates
    let odd = apply_dead_zone(dz, &[f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 0.0]);
    assert_eq!(&odd[..2], &[f64::INFINITY, f64::NEG_INFINITY]);
    assert!(odd[2].is_nan());
    assert!(apply_dead_zone(f64::NAN, &[1.0; 4]).iter().all(|v| v.is_nan()));

    // Through the whole actuator model and the integrator: gimbals 1 and 2 are commanded
    // inside the band and do not move at all; gimbals 3 and 4 move at cmd -+ dz.
    let p = Params { dead_zone: dz, ..Params::preset_a() };
    let u = gimbal_inputs([0.04, -0.05, 0.8, -0.25]);
    let want = [0.0, -0.0, 0.8 - dz, -0.25 + dz];
    assert_eq!(bits4(&applied_rates(&p, &u.delta_dot_cmd)), bits4(&want));
    let x0 = state([0.0, 0.0, 0.0, 1.0], [0.0; 3], [0.0; 3], [0.1, -0.2, 0.0, 0.0]);
    let mut x = x0;
    let big_h = 0.01;
    for k in 0..100 {
        advance(&p, k as f64 * big_h, &mut x, &u, big_h, 1e-3);
    }
    assert_eq!(x[I_DELTA].to_bits(), x0[I_DELTA].to_bits());
    assert_eq!(x[I_DELTA + 1].to_bits(), x0[I_DELTA + 1].to_bits());
    // 1000 RK4 increments of (h/6)(6 r): relative rounding <= ~1000 ulp; bound 1e-12.
    for j in 2..4 {
        let got = x[I_DELTA + j];
        assert!((got - want[j] * 1.0).abs() < 1e-12, "delta[{j}] = {got}, expected {}", want[j]);
    }
    let o = outputs(&p, 1.0, &x, &u);
    assert_eq!(bits4(&o.delta_dot), bits4(&want));
}

/// Order of operations: dead zone, then clamp, then effectiveness, then stuck. With
/// dz = 0.5, rate_max = 2, effectiveness 0.5 and cmd = 3: dz -> 2.5, clamp -> 2,
/// effectiveness -> 1 (clamp first would give 0.75; effectiveness before the clamp would
/// give min(1.25, 2) = 1.25). Every value is exact in binary, so the check is bitwise.
#[test]
fn fault_order_of_operations() {
    let p =
        Params { dead_zone: 0.5, effectiveness: [0.5; 4], stuck: [false, false, false, true], ..Params::preset_a() };
    assert_eq!(p.rate_max, 2.0);
    assert_eq!(applied_rates(&p, &[3.0, -3.0, 1.5, 3.0]), [1.0, -1.0, 0.5, 0.0]);
    // a stuck gimbal gives 0 whatever the command, even a non-finite one
    let s = Params { stuck: [true; 4], ..Params::preset_a() };
    assert_eq!(bits4(&applied_rates(&s, &[f64::NAN, f64::INFINITY, -3.0, -0.0])), [0; 4]);
    // effectiveness bounds the applied rate by e * rate_max
    let e = Params { effectiveness: [0.25, 0.0, 1.0, 0.75], ..Params::preset_a() };
    assert_eq!(applied_rates(&e, &[100.0, -100.0, -100.0, -0.4]), [0.5, -0.0, -2.0, -0.75 * 0.4]);
}

/// A stuck gimbal's angle stays constant to the bit while the others move at their
/// (clamped) commanded rates, the outputs report the applied rates, and tau_cmg is built
/// from them. The fault is injected mid-run (tunable parameter): before it the gimbal
/// moves, after it it freezes at the angle it had reached.
#[test]
fn stuck_gimbal_freezes_its_angle() {
    let p0 = Params::preset_a().case2();
    let p1 = Params { stuck: [false, true, false, false], ..p0 };
    let mut x = state([0.1, 0.0, 0.2, 0.97], [0.5, 0.0, 0.0], [0.05, -0.02, 0.1], [0.1, 0.2, -0.3, 0.4]);
    let big_h = 0.01;
    let cmd_at = |t: f64| [0.3 * libm::sin(t), 0.7 + 0.2 * libm::cos(3.0 * t), 5.0, -0.2];
    let mut frozen = None;
    for k in 0..300 {
        let t = k as f64 * big_h;
        let p = if k < 100 { p0 } else { p1 };
        let u = Inputs { delta_dot_cmd: cmd_at(t), tau_u: 2.0, d_ext: [0.0; 3] };
        let before = x;
        advance(&p, t, &mut x, &u, big_h, 1e-3);
        assert!(x.iter().all(|v| v.is_finite()));
        if k < 100 {
            assert!(x[I_DELTA + 1] > before[I_DELTA + 1], "gimbal 2 moves before the fault");
        } else {
            let f = *frozen.get_or_insert(before[I_DELTA + 1]);
            assert_eq!(x[I_DELTA + 1].to_bits(), f.to_bits(), "gimbal 2 moved while stuck (step {k})");
            assert!(x[I_DELTA + 2] > before[I_DELTA + 2] && x[I_DELTA + 3] < before[I_DELTA + 3]);
            let o = outputs(&p, t + big_h, &x, &u);
            let applied = clamp_rates(p.rate_max, &u.delta_dot_cmd);
            assert_eq!(o.delta_dot, [applied[0], 0.0, 2.0, -0.2]);
            let delta = [x[I_DELTA], x[I_DELTA + 1], x[I_DELTA + 2], x[I_DELTA + 3]];
            let c = cmg_jacobian(p.beta, &delta);
            let cd = mat34_vec(&c, &o.delta_dot);
            assert_eq!(o.tau_cmg, cd.map(|v| -p.j0 * v));
            // the stuck gimbal contributes nothing: same torque as with its command zeroed
            let mut zeroed = u;
            zeroed.delta_dot_cmd[1] = 0.0;
            assert_eq!(o.tau_cmg, outputs(&p0, t + big_h, &x, &zeroed).tau_cmg);
        }
    }
    // gimbal 3 ran at the clamp, 5 -> rate_max, for the whole 3 s: 3 rad (to rounding)
    assert!((x[I_DELTA + 2] - (-0.3 + 2.0 * 3.0)).abs() < 1e-12);
}

/// Effectiveness 0.5 halves the gimbal angle increment exactly. The gimbal angles are
/// pure integrators of the held applied rate (delta' does not depend on the state), and
/// round-to-nearest commutes with scaling by a power of two (no overflow or underflow
/// here), so from delta(0) = 0 every RK4 stage, sum and update of the half-rate run is
/// exactly half of the full-rate one: bitwise, over any number of steps, for a constant
/// and also for a piecewise-constant command (rate-limited entries included).
#[test]
fn half_effectiveness_halves_the_gimbal_angle_exactly() {
    let full = Params::preset_a();
    let half = Params { effectiveness: [0.5; 4], ..full };
    let x0 = state([0.0, 0.0, 0.0, 1.0], [0.0; 3], [0.0; 3], [0.0; 4]);
    let big_h = 0.01;
    let (mut xf, mut xh) = (x0, x0);
    let constant = [0.3, -0.7, 1.3, -4.0]; // the last beyond rate_max
    for k in 0..500 {
        let t = k as f64 * big_h;
        let mut cmd = constant;
        if k >= 250 {
            cmd[2] = 1.9 * libm::sin(2.0 * t); // piecewise constant from here on
        }
        let u = gimbal_inputs(cmd);
        advance(&full, t, &mut xf, &u, big_h, 1e-3);
        advance(&half, t, &mut xh, &u, big_h, 1e-3);
        for j in 0..4 {
            assert_eq!(xh[I_DELTA + j].to_bits(), (0.5 * xf[I_DELTA + j]).to_bits(), "gimbal {j} at step {k}");
        }
        if k == 249 {
            // constant command for 2.5 s: delta = rate * 2.5 (to rounding), halved
            for (j, r) in clamp_rates(2.0, &constant).iter().enumerate() {
                assert!((xh[I_DELTA + j] - 0.5 * r * 2.5).abs() < 1e-12, "gimbal {j}: {}", xh[I_DELTA + j]);
            }
        }
    }
    // effectiveness 0 on one gimbal: it never moves; the others are as in the full run
    let dead = Params { effectiveness: [1.0, 0.0, 1.0, 1.0], ..full };
    let u = gimbal_inputs(constant);
    let mut xd = x0;
    let mut xf = x0;
    for k in 0..100 {
        advance(&dead, k as f64 * big_h, &mut xd, &u, big_h, 1e-3);
        advance(&full, k as f64 * big_h, &mut xf, &u, big_h, 1e-3);
    }
    assert_eq!(xd[I_DELTA + 1], 0.0);
    assert_eq!(xd[I_DELTA], xf[I_DELTA]);
    assert_eq!(xd[I_DELTA + 2..I_DELTA + 4], xf[I_DELTA + 2..I_DELTA + 4]);
}

// ---------------------------------------------------------------------------------------
// 10. The shared evaluation and the block solve against the straightforward ones, bitwise
// ---------------------------------------------------------------------------------------

/// Bits of the values with every NaN mapped to one pattern: Rust leaves the sign and payload
/// of a NaN result unspecified (LLVM may commute the operands of `+` and `*`), so of a NaN
/// only its NaN-ness is compared. Everything else, signed zeros included, must match.
pub(super) fn canon(a: &[f64]) -> Vec<u64> {
    a.iter().map(|v| if v.is_nan() { f64::NAN.to_bits() } else { v.to_bits() }).collect()
}

/// `libm::sincos(x)` is `(libm::sin(x), libm::cos(x))` bit for bit: the physics relies on it
/// to share the argument reduction. Checked at the special values, on both sides of every
/// branch threshold of the two implementations (|x| ~ 2^-27 sqrt 2, 2^-26, pi/4, 3 pi/4,
/// 2^20 pi/2 where the medium-size reduction ends, the Inf/NaN exponent) and at 10^5 random
/// arguments of every magnitude.
#[test]
fn sincos_is_sin_and_cos_bitwise() {
    let mut rng = Rng(0x51c0);
    let mut xs = vec![0.0, 5e-324, f64::MIN_POSITIVE, 1e-300, 1.0, core::f64::consts::PI, 1e22, f64::MAX];
    xs.extend([f64::INFINITY, f64::NAN]);
    for high in [0x3e46_a09e_u64, 0x3e50_0000, 0x3fe9_21fb, 0x4002_d97c, 0x4009_21fb, 0x4139_21fb, 0x7fef_ffff] {
        for h in [high - 1, high, high + 1] {
            for low in [0, 1, 0x5444_2d18, 0xffff_ffff] {
                xs.push(f64::from_bits((h << 32) | low));
            }
            for _ in 0..20 {
                xs.push(f64::from_bits((h << 32) | (rng.uniform(0.0, 4_294_967_295.0) as u64)));
            }
        }
    }
    for _ in 0..100_000 {
        xs.push(libm::pow(10.0, rng.uniform(-320.0, 308.0)));
        xs.push(rng.uniform(-10.0, 10.0));
    }
    for x in xs.iter().flat_map(|&x| [x, -x]) {
        let (s, c) = libm::sincos(x);
        assert_eq!(canon(&[s, c]), canon(&[libm::sin(x), libm::cos(x)]), "x = {x:e} ({:#x})", x.to_bits());
    }
}

/// The dense solve of the mass matrix: nalgebra's LU with partial pivoting, as `solve6`.
fn dense_solve(m: &MassEntries, f: &[f64; 6]) -> [f64; 6] {
    solve6(m.matrix(), Vector6::from_column_slice(f))
}

/// `max_i |(M a - f)_i| / (||M||_inf ||a||_inf + ||f||_inf)`, in units of eps.
fn residual_ulps(m: &MassEntries, a: &[f64; 6], f: &[f64; 6]) -> f64 {
    let mm = m.matrix();
    let (mut r, mut m_norm) = (0.0_f64, 0.0_f64);
    for i in 0..6 {
        let row: f64 = (0..6).map(|j| mm[(i, j)] * a[j]).sum();
        r = r.max((row - f[i]).abs());
        m_norm = m_norm.max((0..6).map(|j| mm[(i, j)].abs()).sum());
    }
    let inf = |v: &[f64; 6]| v.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
    r / (m_norm * inf(a) + inf(f)) / f64::EPSILON
}

/// The block solve (`MassLu`) against nalgebra's dense LU of the same 6 x 6 matrix.
///
/// Tolerance: none. The block solve performs the dense LU's operations on the non-zeros in
/// the same order and falls back to the dense LU wherever a skipped operation on a
/// structural zero could matter (see `MassLu`), so the two must agree bit for bit (NaN only
/// up to its unspecified sign and payload); a forward-error tolerance of a few ulp times the
/// condition number would be the bound for a reordered solve, and is not needed here.
///
/// Checked: (1) the mass matrices of the presets (A, B, Case 2's inertia law over 60 s,
/// vacuum), where the block path must be taken (no fallback); (2) 20 000 random
/// well-conditioned matrices with couplings up to 1.5 times the diagonal, so that both
/// blocks pivot either way (each combination is counted), plus exact ties `|m51| = |m11|`
/// (nalgebra keeps the first row); (3) singular, subnormal, huge, infinite and NaN entries
/// and right-hand sides with (signed) zeros, infinities and NaN, where the fallback decides.
///
/// Independently of nalgebra, the residual of the block path is checked against the
/// backward error of LU with partial pivoting: for a 2 x 2 block the computed solution
/// solves `(M + dM) a = f` with `|dM| <= gamma_6 |L||U|` (Higham, Thm 9.4, gamma_6 ~ 6 eps),
/// and partial pivoting gives `|| |L||U| ||_inf <= 3 ||M||_inf`; evaluating the residual in
/// floating point adds `gamma_2 (|M||a| + |f|)`. So `||M a - f|| <= 20 eps (||M|| ||a|| +
/// ||f||)`; the bound checked is 32 eps. Measured max: 0.65 eps.
#[test]
fn block_solve_is_the_dense_lu_bitwise() {
    let mut rng = Rng(0xb10c);
    let mut worst_res = 0.0_f64;
    // (1) The presets along 60 s: the block path, bitwise.
    let presets = [
        Params::preset_a(),
        Params::preset_b(),
        Params::preset_a().case2(),
        Params::preset_b().case2(),
        Params::preset_a().case2().without_environment(),
    ];
    for p in presets {
        for k in 0..600 {
            let t = k as f64 * 0.1;
            let m = MassEntries::new(&p, &inertia(&p, t));
            assert_eq!(m.matrix(), mass_matrix(&p, t));
            let lu = MassLu::new(m);
            assert!(lu.fast && !lu.swap_vr && !lu.swap_wq, "preset mass matrix at t = {t}: {lu:?}");
            let f: [f64; 6] = core::array::from_fn(|_| rng.uniform(-100.0, 100.0));
            let a = lu.solve_blocks(&f).expect("the block path");
            assert_eq!(canon(&a), canon(&dense_solve(&m, &f)), "preset, t = {t}, f = {f:?}");
            worst_res = worst_res.max(residual_ulps(&m, &a, &f));
        }
    }
    // (2) Random well-conditioned matrices, both pivot choices in both blocks.
    let mut swaps = [[0usize; 2]; 2];
    let sgn = |rng: &mut Rng| if rng.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
    for trial in 0..20_000 {
        let mut diag = || sgn(&mut rng) * rng.uniform(1.0, 100.0);
        let d: [f64; 6] = core::array::from_fn(|_| diag());
        let mut coupling = |k: f64| sgn(&mut rng) * rng.uniform(0.0, 1.5) * k;
        let (m15, m51) = (coupling(d[1].abs()), coupling(d[1].abs()));
        let (m24, m42) = (coupling(d[2].abs()), coupling(d[2].abs()));
        let mut m =
            MassEntries { m00: d[0], m11: d[1], m15, m51, m55: d[5], m22: d[2], m24, m42, m44: d[4], m33: d[3] };
        if trial % 100 == 0 {
            m.m51 = -m.m11; // a tie: no swap
            m.m42 = m.m22;
        }
        // Well-conditioned: each 2 x 2 block's determinant is not small against its entries.
        let det_ok =
            |a: f64, b: f64, c: f64, d: f64| (a * d - b * c).abs() > 0.05 * (a.abs() + b.abs()) * (c.abs() + d.abs());
        if !det_ok(m.m11, m.m15, m.m51, m.m55) || !det_ok(m.m22, m.m24, m.m42, m.m44) {
            continue;
        }
        let lu = MassLu::new(m);
        assert!(lu.fast, "{m:?}");
        if trial % 100 == 0 {
            assert!(!lu.swap_vr && !lu.swap_wq, "a tie keeps the first row");
        }
        swaps[usize::from(lu.swap_vr)][usize::from(lu.swap_wq)] += 1;
        let f: [f64; 6] = core::array::from_fn(|_| rng.uniform(-1e3, 1e3));
        let a = lu.solve_blocks(&f).expect("the block path");
        assert_eq!(canon(&a), canon(&dense_solve(&m, &f)), "{m:?}, f = {f:?}");
        worst_res = worst_res.max(residual_ulps(&m, &a, &f));
    }
    assert!(swaps.iter().flatten().all(|&n| n > 1000), "pivot combinations {swaps:?}");
    assert!(worst_res <= 32.0, "residual {worst_res} eps");
    // (3) Degenerate entries and right-hand sides: whatever path is taken, the dense bits.
    let specials = [0.0, -0.0, 5e-324, 1e-310, 1e-300, 1.0, -3.0, 65.98, 1e300, -1e300, f64::INFINITY, f64::NAN];
    let pick = |rng: &mut Rng| specials[(rng.uniform(0.0, specials.len() as f64) as usize).min(specials.len() - 1)];
    let mut fallbacks = 0;
    for trial in 0..50_000 {
        let base = MassEntries::new(&Params::preset_a(), &[0.177, 3.45, 3.45]);
        let mut e =
            [base.m00, base.m11, base.m15, base.m51, base.m55, base.m22, base.m24, base.m42, base.m44, base.m33];
        for _ in 0..(trial % 4) {
            let i = (rng.uniform(0.0, 10.0) as usize).min(9);
            e[i] = pick(&mut rng);
        }
        let m = MassEntries {
            m00: e[0],
            m11: e[1],
            m15: e[2],
            m51: e[3],
            m55: e[4],
            m22: e[5],
            m24: e[6],
            m42: e[7],
            m44: e[8],
            m33: e[9],
        };
        let mut f: [f64; 6] = core::array::from_fn(|_| rng.uniform(-10.0, 10.0));
        for _ in 0..(trial % 3) {
            f[(rng.uniform(0.0, 6.0) as usize).min(5)] = pick(&mut rng);
        }
        let lu = MassLu::new(m);
        if lu.solve_blocks(&f).is_none() {
            fallbacks += 1;
        }
        assert_eq!(canon(&lu.solve(&f)), canon(&dense_solve(&m, &f)), "{m:?}, f = {f:?}");
    }
    assert!(fallbacks > 10_000, "only {fallbacks} fallbacks: the edge cases were not exercised");
    // Singular matrices give NaN (no panic): a zero diagonal, a singular 2 x 2 block.
    let base = MassEntries::new(&Params::preset_a(), &[0.177, 3.45, 3.45]);
    let f = [1.0; 6];
    for m in [
        MassEntries { m00: 0.0, ..base },
        MassEntries { m33: 0.0, ..base },
        MassEntries { m11: 2.0, m15: 3.0, m51: 4.0, m55: 6.0, ..base },
        MassEntries { m22: 1.0, m24: 1.0, m42: 1.0, m44: 1.0, ..base },
    ] {
        assert!(MassLu::new(m).solve(&f).iter().all(|v| v.is_nan()), "{m:?}");
    }
}

/// `cmg_momentum` and `cmg_jacobian` as they were written with separate `libm::sin` and
/// `libm::cos` calls: the reference for the shared-trig evaluation.
fn reference_cluster(beta: f64, j0: f64, delta: &[f64; 4]) -> ([f64; 3], [[f64; 4]; 3]) {
    let (cb, sb) = (libm::cos(beta), libm::sin(beta));
    let s = delta.map(libm::sin);
    let c = delta.map(libm::cos);
    let h = [
        j0 * (-cb * s[0] - c[1] + cb * s[2] + c[3]),
        j0 * (c[0] - cb * s[1] - c[2] + cb * s[3]),
        j0 * (sb * (s[0] + s[1] + s[2] + s[3])),
    ];
    let cm = [
        [-cb * c[0], s[1], cb * c[2], -s[3]],
        [-s[0], -cb * c[1], s[2], cb * c[3]],
        [sb * c[0], sb * c[1], sb * c[2], sb * c[3]],
    ];
    (h, cm)
}

/// [`derivatives`] evaluated the straightforward way: every term from scratch at every call
/// (separate sin and cos, the public time-dependent functions, the dense mass matrix solved
/// by nalgebra's LU), as the function read before its terms were shared.
fn reference_derivatives(p: &Params, t: f64, x: &[f64; NX], u: &Inputs) -> [f64; NX] {
    let q = quat(x);
    let nu1 = [x[I_NU1], x[I_NU1 + 1], x[I_NU1 + 2]];
    let nu2 = [x[I_NU2], x[I_NU2 + 1], x[I_NU2 + 2]];
    let delta = [x[I_DELTA], x[I_DELTA + 1], x[I_DELTA + 2], x[I_DELTA + 3]];
    let e = rotation(&q);
    let deta1 = mat3_vec(&e, &nu1);
    let xi = [q[0], q[1], q[2]];
    let xi_x_nu2 = cross(&xi, &nu2);
    let dxi: [f64; 3] = core::array::from_fn(|k| 0.5 * (q[3] * nu2[k] + xi_x_nu2[k]));
    let deta = -0.5 * dot(&xi, &nu2);
    let ddelta = applied_rates(p, &u.delta_dot_cmd);
    let (fx, fk) = hydrodynamics(p, &e, &nu1, &nu2, u.tau_u);
    let i_t = inertia(p, t);
    let di_t = inertia_rate(p, t);
    let d = disturbance(p, t, &nu2);
    let (h, c) = reference_cluster(p.beta, p.j0, &delta);
    let c_dd = mat34_vec(&c, &ddelta);
    let nu2_x_nu1 = cross(&nu2, &nu1);
    let l_body: [f64; 3] = core::array::from_fn(|k| i_t[k] * nu2[k] + h[k]);
    let gyro = cross(&nu2, &l_body);
    let mut f = Vector6::<f64>::zeros();
    for k in 0..3 {
        f[k] = -p.m * nu2_x_nu1[k] + fx[k];
        f[3 + k] = fk[k] + d[k] + u.d_ext[k] - p.j0 * c_dd[k] - gyro[k] - di_t[k] * nu2[k];
    }
    let acc = solve6(mass_matrix(p, t), f);
    let mut dx = [0.0; NX];
    dx[I_POS..I_POS + 3].copy_from_slice(&deta1);
    dx[I_QUAT..I_QUAT + 3].copy_from_slice(&dxi);
    dx[I_QUAT + 3] = deta;
    dx[I_NU1..I_NU1 + 3].copy_from_slice(&acc[0..3]);
    dx[I_NU2..I_NU2 + 3].copy_from_slice(&acc[3..6]);
    dx[I_DELTA..I_DELTA + 4].copy_from_slice(&ddelta);
    dx
}

/// Classic RK4 on [`reference_derivatives`], four independent evaluations.
fn reference_rk4_step(p: &Params, t: f64, x: &mut [f64; NX], u: &Inputs, h: f64) {
    let half = 0.5 * h;
    let k1 = reference_derivatives(p, t, x, u);
    let x2: [f64; NX] = core::array::from_fn(|i| x[i] + half * k1[i]);
    let k2 = reference_derivatives(p, t + half, &x2, u);
    let x3: [f64; NX] = core::array::from_fn(|i| x[i] + half * k2[i]);
    let k3 = reference_derivatives(p, t + half, &x3, u);
    let x4: [f64; NX] = core::array::from_fn(|i| x[i] + h * k3[i]);
    let k4 = reference_derivatives(p, t + h, &x4, u);
    let h6 = h / 6.0;
    for i in 0..NX {
        x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    normalise_quaternion(x);
}

/// [`outputs`] evaluated the straightforward way.
fn reference_outputs(p: &Params, t: f64, x: &[f64; NX], u: &Inputs) -> Vec<f64> {
    let nu2 = [x[I_NU2], x[I_NU2 + 1], x[I_NU2 + 2]];
    let e = rotation(&quat(x));
    let (h_cmg, c) = reference_cluster(p.beta, p.j0, &[x[I_DELTA], x[I_DELTA + 1], x[I_DELTA + 2], x[I_DELTA + 3]]);
    let delta_dot = applied_rates(p, &u.delta_dot_cmd);
    let tau_cmg = mat34_vec(&c, &delta_dot).map(|v| -p.j0 * v);
    let i_t = inertia(p, t);
    let l_body: [f64; 3] = core::array::from_fn(|k| i_t[k] * nu2[k] + h_cmg[k]);
    let o = Outputs {
        euler: euler_from_rotation(&e),
        h_cmg,
        tau_cmg,
        delta_dot,
        d: disturbance(p, t, &nu2),
        sing_measure: singular_measure(&c),
        l_earth: mat3_vec(&e, &l_body),
    };
    outputs_vec(&o)
}

pub(super) fn outputs_vec(o: &Outputs) -> Vec<f64> {
    let v = o.euler.iter().chain(&o.h_cmg).chain(&o.tau_cmg).chain(&o.delta_dot).chain(&o.d).chain(&o.l_earth);
    v.copied().chain([o.sing_measure]).collect()
}

/// The shared evaluation (time terms once per distinct stage time, gimbal trig once per
/// distinct set of angles, `sincos`, the block solve) is bit for bit the straightforward one:
/// `derivatives`, `outputs` and `rk4_step` at random states, times and inputs, and `advance`
/// with several substeps per communication step against `reference_rk4_step` at the
/// documented substep times, for parameter sets that exercise every branch: the presets,
/// vacuum (zero couplings), swapped pivots in both blocks, `w_d != w_i` (no shared sine),
/// time-varying inertia and actuator faults; states include exact zeros (a vehicle at rest).
#[test]
fn shared_evaluation_is_bit_identical_to_the_straightforward_one() {
    let mut rng = Rng(0x5a5e);
    let case2 = Params::preset_a().case2();
    let sets = [
        Params::preset_a(),
        Params::preset_b(),
        case2,
        case2.without_environment(),
        Params { n_vd: -80.0, m_wd: -90.0, ..case2 },
        Params { w_d: [0.13, 0.2, 0.31], ..case2 },
        Params { dead_zone: 0.05, effectiveness: [1.0, 0.5, 0.0, 1.0], stuck: [false, false, false, true], ..case2 },
    ];
    for p in sets {
        for trial in 0..2000 {
            let mut x: [f64; NX] = core::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            if trial % 10 == 0 {
                x[I_NU1..I_NU2 + 3].copy_from_slice(&[0.0, -0.0, 0.0, 0.0, -0.0, 0.0]);
            }
            normalise_quaternion(&mut x);
            let cmd = core::array::from_fn(|_| if trial % 7 == 0 { 0.0 } else { rng.uniform(-3.0, 3.0) });
            let u = Inputs {
                delta_dot_cmd: cmd,
                tau_u: rng.uniform(-5.0, 5.0),
                d_ext: [0.0, rng.uniform(-1.0, 1.0), -0.0],
            };
            let t = if trial % 13 == 0 { 0.0 } else { rng.uniform(-10.0, 1e4) };
            assert_eq!(canon(&derivatives(&p, t, &x, &u)), canon(&reference_derivatives(&p, t, &x, &u)), "{x:?}");
            assert_eq!(canon(&outputs_vec(&outputs(&p, t, &x, &u))), canon(&reference_outputs(&p, t, &x, &u)));
            let (mut a, mut b) = (x, x);
            rk4_step(&p, t, &mut a, &u, 1e-3);
            reference_rk4_step(&p, t, &mut b, &u, 1e-3);
            assert_eq!(canon(&a), canon(&b), "rk4_step from {x:?} at t = {t}");
        }
        // advance, 1 s in communication steps of 0.01 with 10 and 4 substeps (the time terms
        // of a substep's end are reused where the next start time has the same bits).
        for h_max in [1e-3, 3e-3] {
            let x0 = state([0.1, -0.2, 0.3, 0.9], [0.5, 0.1, -0.2], [0.1, -0.2, 0.3], [0.1, -0.2, 0.3, 0.4]);
            let (mut a, mut b) = (x0, x0);
            let big_h = 0.01;
            for k in 0..100 {
                let t = 0.37 + k as f64 * big_h;
                let u = gimbal_inputs([0.3 * libm::sin(t), -0.2, 0.25, -0.1 * libm::cos(1.3 * t)]);
                let n = advance(&p, t, &mut a, &u, big_h, h_max);
                for j in 0..n {
                    reference_rk4_step(&p, t + j as f64 * (big_h / n as f64), &mut b, &u, big_h / n as f64);
                }
                assert_eq!(canon(&a), canon(&b), "advance, step {k}, h_max {h_max}");
            }
        }
    }
}
