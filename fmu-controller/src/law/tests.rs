//! Unit tests of the control law: each checks an invariant or compares with an
//! independent computation; every tolerance is justified where it is set.

use super::*;
use core::f64::consts::PI;

/// SplitMix64: a tiny deterministic generator (no dependency, reproducible).
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn vec3(&mut self, a: f64) -> [f64; 3] {
        core::array::from_fn(|_| self.range(-a, a))
    }
    fn quat(&mut self) -> [f64; 4] {
        loop {
            let q: [f64; 4] = core::array::from_fn(|_| self.range(-1.0, 1.0));
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n > 0.1 && n <= 1.0 {
                return q.map(|x| x / n);
            }
        }
    }
}

fn norm<const N: usize>(a: &[f64; N]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn sub<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|i| a[i] - b[i])
}

fn theta_to_delta(th: &[f64; 3]) -> [f64; 4] {
    core::array::from_fn(|i| (0..3).map(|k| THETA[i][k] * th[k]).sum())
}

fn at_rest() -> Measured {
    Measured { q: [0.0, 0.0, 0.0, 1.0], nu1: [0.0; 3], nu2: [0.0; 3], delta: [0.0; 4] }
}

fn outputs_finite(o: &Outputs) -> bool {
    let arrays: [&[f64]; 23] = [
        &o.delta_dot_cmd,
        &o.tau_d,
        &o.tau_sat,
        &o.s,
        &o.s_hat,
        &o.g_hat,
        &o.varpi,
        &o.q_d,
        &o.nu_d,
        &o.q_e,
        &o.nu_e,
        &o.s_tilde,
        &o.f,
        &o.delta_tau,
        &o.tau_delta,
        &o.tau_r,
        &o.nu_d_dot,
        &o.h_cmg,
        &o.theta_dot,
        &o.delta_n,
        &o.tau_steer_err,
        &[o.sf, o.sing_measure, o.k_n],
        &[o.constraint_err, o.sing_mu],
    ];
    arrays.iter().all(|a| a.iter().all(|x| x.is_finite()))
}

// ---------------------------------------------------------------- geometry

#[test]
fn beta_and_det_constants() {
    // 1 ulp of 0.955 is 1.1e-16; libm's acos is correctly rounded to <1 ulp.
    let beta = libm::acos(1.0 / 3f64.sqrt());
    assert!((beta - defaults::BETA).abs() <= 2.3e-16, "{beta}");
    // 16 sqrt(6)/9 evaluated directly: a few ulps of rounding.
    assert!((DET_AT_ZERO - 16.0 * 6f64.sqrt() / 9.0).abs() <= 1e-15);
}

#[test]
fn jacobian_is_momentum_gradient() {
    // Central differences with step 1e-6: truncation h^2/6 |H'''| <= 2e-13 (the
    // entries are sines/cosines, |H'''| <= 1), rounding eps/h ~ 2e-10. 1e-8 covers both.
    let mut rng = Rng(7);
    let beta = defaults::BETA;
    for _ in 0..200 {
        let d: [f64; 4] = core::array::from_fn(|_| rng.range(-PI, PI));
        let c = cmg_jacobian(beta, &d);
        for i in 0..4 {
            let h = 1e-6;
            let (mut dp, mut dm) = (d, d);
            dp[i] += h;
            dm[i] -= h;
            let (hp, hm) = (cmg_momentum(beta, 1.0, &dp), cmg_momentum(beta, 1.0, &dm));
            for r in 0..3 {
                let fd = (hp[r] - hm[r]) / (2.0 * h);
                assert!((fd - c[r][i]).abs() < 1e-8, "C[{r}][{i}]");
            }
            // columns are unit vectors (rounding only)
            let col = [c[0][i], c[1][i], c[2][i]];
            assert!((norm(&col) - 1.0).abs() < 1e-15);
        }
    }
}

// ---------------------------------------------------------------- test 1: steering

#[test]
fn steering_produces_tau_sat_exactly() {
    // Away from singularity (|det| >= 2 sing_eps = 0.87) the condition number of
    // C Theta is < ~40 (sigma_max <= ||C||_F ||Theta||_2 = 2 * 2, sigma_min >=
    // det / sigma_max^2), so the solve loses at most ~40 eps ~ 1e-14 relative;
    // the required 1e-9 has a margin of 1e4+.
    let mut rng = Rng(1);
    let mut worst = [0.0f64; 3];
    let mut counted = [0usize; 3];
    for trial in 0..30_000 {
        let variant = trial % 3; // 0: lambda = 0; 1: lambda = 2; 2: lambda = 2 off-constraint
        let mut p = Params::case1();
        p.lambda = if variant == 0 { 0.0 } else { 2.0 };
        let th = rng.vec3(1.5);
        let mut d = theta_to_delta(&th);
        if variant == 2 {
            d[rng.next_u64() as usize % 4] += rng.range(-0.5, 0.5);
        }
        let det = reduced_jacobian(&cmg_jacobian(p.beta, &d)).determinant();
        if det.abs() < 2.0 * p.sing_eps {
            continue;
        }
        let tau = rng.vec3(100.0);
        let st = steering(&p, &d, &tau);
        assert!(!st.singular);
        let c = cmg_jacobian(p.beta, &d);
        let cd = jacobian_times(&c, &st.delta_dot_cmd);
        let produced: [f64; 3] = core::array::from_fn(|r| -p.j0 * cd[r]);
        let rel = norm(&sub(&produced, &tau)) / norm(&tau);
        assert!(rel <= 1e-9, "variant {variant}: rel err {rel}");
        if variant == 2 {
            assert!(st.k_n != 0.0 || st.constraint_err == 0.0);
        }
        worst[variant] = worst[variant].max(rel);
        counted[variant] += 1;
    }
    assert!(counted.iter().all(|&n| n > 3000), "{counted:?}");
    // measured worst 3.8e-15 (all three variants)
    assert!(worst.iter().all(|&w| w < 1e-13), "{worst:?}");
}

// ---------------------------------------------------------------- test 2: null motion

#[test]
fn null_motion_is_in_the_kernel() {
    // C delta_n = sum_i c_i n_i cancels exactly in exact arithmetic (Cramer). All
    // entries of C and of delta_n (box products of unit vectors) are <= 1 in
    // magnitude and each n_i takes ~8 roundings, so |C delta_n| <= 4 * 10 eps
    // ~ 1e-14 absolutely; measured worst 4.5e-16 over 20000 random angles.
    let mut rng = Rng(2);
    let mut worst = 0.0f64;
    for _ in 0..20_000 {
        let d: [f64; 4] = core::array::from_fn(|_| rng.range(-2.0 * PI, 2.0 * PI));
        let c = cmg_jacobian(defaults::BETA, &d);
        let dn = null_motion_vector(&c);
        assert!(dn.iter().all(|v| v.abs() <= 1.0 + 1e-15));
        worst = worst.max(norm(&jacobian_times(&c, &dn)));
    }
    assert!(worst < 1e-14, "{worst}");
}

#[test]
fn null_motion_keeps_h_and_restores_constraint() {
    // delta' = k_n delta_n (steering with zero torque: theta' = 0 exactly) from
    // a state that violates the constraint by 0.55 rad, RK4 with h = 1e-3 for 10 s.
    // The exact flow keeps H constant (dH/dt = J0 C delta' = 0); RK4 does not
    // conserve nonlinear invariants, its drift is the global error
    // ~ T h^4 |delta^(5)| ~ 1e-11 (rates are O(lambda |e|) = O(1)); we require
    // 1e-9 J0. The constraint error decays like exp(-4 lambda cos^2 phi t).
    let mut p = Params::case1();
    p.lambda = 2.0;
    let mut d = [0.3, -0.2, 0.1, 0.05];
    let e0 = constraint_error(&d);
    let h0 = cmg_momentum(p.beta, p.j0, &d);
    let f = |d: &[f64; 4]| steering(&p, d, &[0.0; 3]).delta_dot_cmd;
    let h = 1e-3;
    let mut drift = 0.0f64;
    for _ in 0..10_000 {
        let k1 = f(&d);
        let k2 = f(&core::array::from_fn(|i| d[i] + 0.5 * h * k1[i]));
        let k3 = f(&core::array::from_fn(|i| d[i] + 0.5 * h * k2[i]));
        let k4 = f(&core::array::from_fn(|i| d[i] + h * k3[i]));
        for i in 0..4 {
            d[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let hh = cmg_momentum(p.beta, p.j0, &d);
        drift = drift.max(norm(&sub(&hh, &h0)) / p.j0);
    }
    let e_end = constraint_error(&d);
    assert!((e0 - 0.55).abs() < 1e-15);
    assert!(drift < 1e-9, "H drift {drift}");
    assert!(e_end.abs() < 1e-9, "constraint error {e_end}");
}

// ---------------------------------------------------------------- test 3: observer

#[test]
fn observer_tracks_lumped_disturbance() {
    // True plant of S: S' = I0^-1 tau(t) + F(t) + G(t), observer = observer_rates
    // (the function derivatives() uses), fed drive = I0^-1 tau + F. Joint RK4
    // with the controller's h = 1e-3. S^(0) = S(0), G^(0) = 0.
    let p = Params::case1();
    let i0 = p.i0();
    let tau = |t: f64| [20.0 * libm::sin(0.7 * t), -10.0 * libm::cos(0.3 * t), 5.0];
    let fk = |t: f64| [0.3 * libm::cos(t), -0.2 * libm::sin(0.5 * t), 0.1];
    let g = |t: f64| [0.5 * libm::sin(t), 0.3 * libm::cos(0.5 * t), 0.2];
    // y = [S, S^, G^]
    let rhs = |t: f64, y: &[f64; 9]| -> [f64; 9] {
        let (ta, f, gg) = (tau(t), fk(t), g(t));
        let drive: [f64; 3] = core::array::from_fn(|i| ta[i] / i0[i] + f[i]);
        let s = [y[0], y[1], y[2]];
        let (ds, dg) = observer_rates(&p, &s, &[y[3], y[4], y[5]], &[y[6], y[7], y[8]], &drive);
        let mut dy = [0.0; 9];
        for i in 0..3 {
            dy[i] = drive[i] + gg[i];
            dy[3 + i] = ds[i];
            dy[6 + i] = dg[i];
        }
        dy
    };
    let mut y = [0.5, -0.2, 0.1, 0.5, -0.2, 0.1, 0.0, 0.0, 0.0];
    let h = 1e-3;
    let (mut g_err_late, mut s_err_late, mut settle) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..30_000 {
        let t = k as f64 * h;
        let k1 = rhs(t, &y);
        let k2 = rhs(t + 0.5 * h, &core::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
        let k3 = rhs(t + 0.5 * h, &core::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
        let k4 = rhs(t + h, &core::array::from_fn(|i| y[i] + h * k3[i]));
        for i in 0..9 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let t1 = t + h;
        let gt = g(t1);
        let ge = norm(&[y[6] - gt[0], y[7] - gt[1], y[8] - gt[2]]);
        let se = norm(&[y[0] - y[3], y[1] - y[4], y[2] - y[5]]);
        if ge > 0.05 {
            settle = t1;
        }
        if t1 >= 10.0 {
            g_err_late = g_err_late.max(ge);
            s_err_late = s_err_late.max(se);
        }
    }
    // Measured: |G^ - G| < 0.05 from t = 0.31 s on, max 0.046 after 10 s, max
    // |S~| 4.8e-4. The residual is the observer's steady lag behind |G'| <= 0.5:
    // G^' = G' needs |S~| ~ 5e-4 (g3 |S~|^a2 + g4 l1/2 |S~| ~ 0.5), which leaves
    // G~ ~ g1 |S~|^a1 + g2 l1/2 |S~| ~ 0.024 + 0.022. Bounds: that estimate with
    // ~30 % margin (g error), 2x (S~), and a settling time well above 0.31 s.
    assert!(settle < 2.0, "settling time {settle}");
    assert!(g_err_late < 0.06, "max |G^ - G| after 10 s: {g_err_late}");
    assert!(s_err_late < 1e-3, "max |S~| after 10 s: {s_err_late}");
}

#[test]
fn derivatives_use_the_observer_function() {
    // derivatives() must equal observer_rates fed with I0^-1 tau_obs + F, for both
    // settings of observer_uses_tau_sat (identical code path: exact equality).
    let mut rng = Rng(3);
    for k in 0..200 {
        let mut p = Params::case1();
        p.observer_uses_tau_sat = k % 2 == 1;
        let m =
            Measured { q: rng.quat(), nu1: rng.vec3(1.0), nu2: rng.vec3(2.0), delta: theta_to_delta(&rng.vec3(0.5)) };
        let mut x = initial_state(&p, 0.0, &m);
        for v in &mut x[IX_SHAT..] {
            *v = rng.range(-20.0, 20.0);
        }
        let t = rng.range(0.0, 100.0);
        let o = outputs(&p, t, &x, &m);
        let tau_obs = if p.observer_uses_tau_sat { o.tau_sat } else { o.tau_d };
        let i0 = p.i0();
        let drive: [f64; 3] = core::array::from_fn(|i| tau_obs[i] / i0[i] + o.f[i]);
        let (ds, dg) = observer_rates(&p, &o.s, &o.s_hat, &o.g_hat, &drive);
        let dx = derivatives(&p, t, &x, &m);
        assert_eq!(&dx[IX_SHAT..IX_SHAT + 3], &ds);
        assert_eq!(&dx[IX_GHAT..IX_GHAT + 3], &dg);
    }
}

// ---------------------------------------------------------------- test 4: anti-windup

#[test]
fn anti_windup_leaves_the_dead_zone_interior() {
    let p = Params::case1();
    let dtau = [-30.0, 12.0, -5.0];
    let s = [0.4, -0.2, 0.1];
    let dn = norm(&dtau);
    // (a) The paper's literal (24) has w' = 0 in the ball, so w(0) = 0 is an
    // equilibrium for ever; with the fix w'(0) = dtau != 0.
    assert_eq!(compensator_rate(&p, &[0.0; 3], &dtau, &s), dtau);
    // (b) The scheme at h = 1e-3: w reaches the sphere in the first step, then
    // stays on it (projection: relative rounding 1e-15; 1e-12 asserted) and aligns
    // with dtau (Filippov sliding velocity ~ tangential part of dtau).
    let mut w = [0.0; 3];
    let mut max_r = 0.0f64;
    for _ in 0..1000 {
        w = compensator_step(&p, &w, &dtau, &s, 1e-3);
        max_r = max_r.max(norm(&w));
        assert!((norm(&w) - p.w_bar).abs() <= 1e-12 * p.w_bar, "{}", norm(&w));
    }
    let cosang = (0..3).map(|i| w[i] * dtau[i]).sum::<f64>() / (norm(&w) * dn);
    assert!(max_r > 0.0 && cosang > 1.0 - 1e-6, "cos = {cosang}");
    // (c) Independent reference: explicit Euler on the raw ODE (compensator_rate)
    // with h = 1e-9 for 3 ms (10 alignment time constants w_bar/|dtau|).
    // Stiffness at the sphere is kappa = coef / w_bar^2 ~ 6e6 1/s, so
    // h kappa = 6e-3: stable, and the chattering band it produces is
    // h |w'| ~ 1e-9 * 6e4 = 6e-5 = 0.6 % of w_bar; we allow 2 % on the radius
    // (measured 0.9946 w_bar) and compare directions to 1e-3 (measured 2e-6).
    let mut wr = [0.0; 3];
    let h = 1e-9;
    for _ in 0..3_000_000 {
        let d = compensator_rate(&p, &wr, &dtau, &s);
        for i in 0..3 {
            wr[i] += h * d[i];
        }
    }
    let rr = norm(&wr);
    assert!((rr - p.w_bar).abs() < 0.02 * p.w_bar, "reference radius {rr}");
    let dir_err = norm(&core::array::from_fn::<f64, 3, _>(|i| wr[i] / rr - w[i] / norm(&w)));
    assert!(dir_err < 1e-3, "direction error {dir_err}");
}

#[test]
fn anti_windup_from_outside_and_release() {
    let p = Params::case1();
    let dtau = [-30.0, 12.0, -5.0];
    let s = [0.4, -0.2, 0.1];
    // From outside the ball (||w0|| = 0.62) the stiff term pulls w onto the sphere
    // (r r' ~ -coef: ~0.3 ms); the scheme must never overshoot (implicit), and
    // the state must agree with a fine explicit reference after 3 ms.
    let w0 = [0.5, -0.3, 0.2];
    let mut w = w0;
    for _ in 0..10 {
        let r0 = norm(&w);
        w = compensator_step(&p, &w, &dtau, &s, 1e-3);
        assert!(norm(&w) <= r0.max(p.w_bar) * (1.0 + 1e-12));
    }
    // reference: explicit Euler, step min(1e-7, 0.01 / kappa) (h kappa <= 0.01)
    let mut wr = w0;
    let mut t = 0.0;
    while t < 0.003 {
        let r2 = wr.iter().map(|x| x * x).sum::<f64>();
        let dn = norm(&dtau);
        let coef = 0.5 * dn * dn + 70.0; // upper bound of the numerator (|S^T I0^-1 dtau| = 61)
        let h = (1e-7f64).min(0.01 * r2 / coef).min(0.003 - t).max(1e-12);
        let d = compensator_rate(&p, &wr, &dtau, &s);
        for i in 0..3 {
            wr[i] += h * d[i];
        }
        t += h;
    }
    // Same 2 % radius band as above (reference chattering; measured 0.9962 w_bar)
    // and direction check (measured 2.4e-4: the reference is still finishing its
    // alignment, time constant w_bar/|dtau| = 3e-4 s, after reaching the sphere).
    assert!((norm(&wr) - p.w_bar).abs() < 0.02 * p.w_bar, "{}", norm(&wr));
    let dir_err = norm(&core::array::from_fn::<f64, 3, _>(|i| wr[i] / norm(&wr) - w[i] / norm(&w)));
    assert!(dir_err < 1e-3, "{dir_err}");
    // Release: dtau = 0 inside the ball -> exact decay w(t) = w(0) exp(-c1 t).
    let w_start = w;
    let mut wd = w;
    for _ in 0..5000 {
        wd = compensator_step(&p, &wd, &[0.0; 3], &s, 1e-3);
    }
    let expect = libm::exp(-p.c1 * 5.0);
    for i in 0..3 {
        // 5000 products of exp(-2e-3): relative rounding ~5000 eps ~ 1e-12
        assert!((wd[i] - w_start[i] * expect).abs() <= 1e-12 * w_start[i].abs().max(1e-300));
    }
}

// ---------------------------------------------------------------- test 5: singularity

#[test]
fn singularity_monitor_and_robust_inverse() {
    let p = Params::case1();
    // det(C Theta) at delta = 0 (few ulps)
    let det0 = reduced_jacobian(&cmg_jacobian(p.beta, &[0.0; 4])).determinant();
    assert!((det0 - 16.0 * 6f64.sqrt() / 9.0).abs() < 1e-14, "{det0}");
    assert!((det0 - 4.354_648_431_614_54).abs() < 1e-14);

    // (a) all gimbals at pi/2 (theta = [pi/2, 0, 0] satisfies the constraint):
    // every momentum vector has the same z component, H = 4 sin(beta) J0 e_z
    // (z saturation), C has no z row content -> det = 0 to rounding.
    let d_sat = [PI / 2.0; 4];
    let hz = cmg_momentum(p.beta, p.j0, &d_sat);
    assert!((hz[2] / p.j0 - 4.0 * libm::sin(p.beta)).abs() < 1e-14);
    let tau = [10.0, -20.0, 50.0];
    let st = steering(&p, &d_sat, &tau);
    assert!(st.det.abs() < 1e-15, "{}", st.det);
    assert!(st.singular && st.delta_dot_cmd.iter().all(|x| x.is_finite()));
    assert!((st.mu - p.sing_mu0).abs() < 1e-15);
    // the producible x, y components come out (damped: error ~ mu / sigma^2), the
    // z component cannot (C has no z content there)
    assert!(st.tau_err[2].abs() > 49.0);
    assert!(st.tau_err[0].abs() < 0.5 && st.tau_err[1].abs() < 0.5, "{:?}", st.tau_err);

    // (b) a singular point found numerically: march along random theta rays until
    // det changes sign, bisect to |det| < 1e-12, then check the command is finite
    // and flagged, and that H there lies on the workspace boundary
    // (|H| >= 1.15 J0 would be the x/y limit; we only check it is large).
    let mut rng = Rng(5);
    let mut found = 0;
    let ddet = |th: &[f64; 3]| reduced_jacobian(&cmg_jacobian(p.beta, &theta_to_delta(th))).determinant();
    while found < 20 {
        let u = rng.vec3(1.0);
        let un = norm(&u);
        let u = u.map(|x| x / un);
        let at = |s: f64| u.map(|x| x * s);
        let (mut lo, mut hi) = (0.0, 0.0);
        let mut s = 0.0;
        while s < 4.0 {
            if ddet(&at(s + 0.01)) * ddet(&at(s)) <= 0.0 {
                lo = s;
                hi = s + 0.01;
                break;
            }
            s += 0.01;
        }
        if hi == 0.0 {
            continue;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if ddet(&at(lo)) * ddet(&at(mid)) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let d = theta_to_delta(&at(lo));
        let tau = rng.vec3(100.0);
        let st = steering(&p, &d, &tau);
        assert!(st.det.abs() < 1e-12, "{}", st.det);
        assert!(st.singular && st.delta_dot_cmd.iter().all(|x| x.is_finite()));
        // damped gain bound: ||theta'|| <= ||tau|| / (J0 2 sqrt(mu0))
        let bound = norm(&tau) / (p.j0 * 2.0 * p.sing_mu0.sqrt());
        assert!(norm(&st.theta_dot) <= bound * (1.0 + 1e-9));
        let hm = norm(&cmg_momentum(p.beta, 1.0, &d));
        assert!(hm > 1.0, "|H|/J0 at the first singularity: {hm}");
        found += 1;
    }

    // (c) continuity at the threshold: at |det| = sing_eps -/+ a few 1e-12 the
    // damping is mu0 (1e-12/eps)^2 ~ 1e-26, so the exact and damped commands
    // agree to rounding amplified by cond ~ 1e2: 1e-9 relative.
    let u = [0.6, 0.3, -0.2];
    let un = norm(&u);
    let u = u.map(|x| x / un);
    let at = |s: f64| theta_to_delta(&u.map(|x| x * s));
    let g = |s: f64| reduced_jacobian(&cmg_jacobian(p.beta, &at(s))).determinant().abs() - p.sing_eps;
    let (mut lo, mut hi) = (0.0, 0.0);
    let mut s = 0.0;
    while s < 4.0 {
        if g(s) > 0.0 && g(s + 0.01) <= 0.0 {
            lo = s;
            hi = s + 0.01;
            break;
        }
        s += 0.01;
    }
    assert!(hi > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    let tau = [30.0, -40.0, 20.0];
    let a = steering(&p, &at(lo), &tau);
    let b = steering(&p, &at(hi + 1e-12), &tau);
    assert!(!a.singular && b.singular);
    let jump = norm(&sub(&a.theta_dot, &b.theta_dot)) / norm(&a.theta_dot);
    assert!(jump < 1e-9, "{jump}");
}

// ---------------------------------------------------------------- test 6: finiteness, q_e

#[test]
fn outputs_finite_for_random_measurements() {
    let mut rng = Rng(6);
    for k in 0..20_000 {
        let mut p = if k % 2 == 0 { Params::case1() } else { Params::case2() };
        p.exact_error_kinematics = k % 3 == 0;
        p.observer_uses_tau_sat = k % 5 == 0;
        let mut q = rng.quat();
        if k % 7 == 0 {
            q = q.map(|x| x * rng.range(0.0, 10.0)); // non-unit
        }
        if k % 97 == 0 {
            q = [0.0; 4]; // unset input
        }
        if k % 4 == 0 && q[3] > 0.0 {
            q = q.map(|x| -x); // eta < 0 explicitly
        }
        let zero_rates = k % 6 == 0;
        let m = Measured {
            q,
            nu1: if zero_rates { [0.0; 3] } else { rng.vec3(3.0) },
            nu2: if zero_rates { [0.0; 3] } else { rng.vec3(5.0) },
            delta: if k % 11 == 0 {
                [PI / 2.0; 4] // exactly singular
            } else {
                core::array::from_fn(|_| rng.range(-10.0, 10.0))
            },
        };
        let t = rng.range(0.0, 1e4);
        let mut x = initial_state(&p, t, &m);
        x[IX_QD..IX_QD + 4].copy_from_slice(&rng.quat());
        for v in &mut x[IX_SHAT..IX_W] {
            *v = rng.range(-30.0, 30.0);
        }
        match k % 4 {
            0 => {}                 // w = 0 exactly
            1 => x[IX_W] = p.w_bar, // on the sphere
            2 => x[IX_W..IX_W + 3].copy_from_slice(&rng.vec3(0.005)),
            _ => x[IX_W..IX_W + 3].copy_from_slice(&rng.vec3(5.0)),
        }
        let o = outputs(&p, t, &x, &m);
        assert!(outputs_finite(&o), "k = {k}: {o:?}");
        assert!(o.tau_sat.iter().all(|v| v.abs() <= p.tau_max));
        let dx = derivatives(&p, t, &x, &m);
        assert!(dx.iter().all(|v| v.is_finite()), "k = {k}");
        if k % 50 == 0 {
            advance(&p, t, &mut x, &m, 0.01);
            assert!(x.iter().all(|v| v.is_finite()));
        }
    }
}

#[test]
fn error_quaternion_of_the_target_is_identity() {
    // q = q_d: vector part cancels exactly (identical products), scalar part is
    // |q_d|^2 = 1 to rounding, after the renormalisation of q: 4 eps.
    let mut rng = Rng(8);
    for _ in 0..1000 {
        let p = Params::case1();
        let qd = rng.quat();
        let m = Measured { q: qd, nu1: [0.0; 3], nu2: rng.vec3(1.0), delta: [0.0; 4] };
        let mut x = initial_state(&p, 0.0, &m);
        x[IX_QD..IX_QD + 4].copy_from_slice(&qd);
        let o = outputs(&p, 3.0, &x, &m);
        for i in 0..3 {
            assert!(o.q_e[i].abs() <= 1e-15, "{:?}", o.q_e);
        }
        assert!((o.q_e[3] - 1.0).abs() <= 1e-15, "{:?}", o.q_e);
        // and -q_d (same attitude) gives eta_e = -1
        let m2 = Measured { q: qd.map(|v| -v), ..m };
        assert!((outputs(&p, 3.0, &x, &m2).q_e[3] + 1.0).abs() <= 1e-15);
    }
}

// ---------------------------------------------------------------- test 7: advance

// The rule itself is tested where it lives, fmu_runtime::substeps (shared with the plant);
// here that `advance` takes its count and nothing for H <= 0.
#[test]
fn advance_takes_the_shared_substep_count() {
    assert_eq!(substep_count(0.0105, 1e-3), fmu_runtime::substeps::substep_count(0.0105, 1e-3));
    let p = Params::case1();
    let m = at_rest();
    let mut x = initial_state(&p, 0.0, &m);
    let x0 = x;
    assert_eq!(advance(&p, 0.0, &mut x, &m, 0.0), 0);
    assert_eq!(x, x0);
    assert_eq!(advance(&p, 0.0, &mut x, &m, 0.0105), 11);
}

#[test]
fn advance_keeps_q_d_unit_and_is_step_size_consistent() {
    // One call over H = 0.01 (10 sub-steps starting at t + k H / 10) must match
    // ten calls over 1e-3 with the same held measurement: the sub-step start times
    // differ only by rounding (1e-18 s), so states agree to ~1e-14; 1e-12 asserted.
    let p = Params::case1();
    let m = Measured {
        q: [0.1, -0.2, 0.05, 0.97],
        nu1: [0.3, 0.0, 0.01],
        nu2: [0.05, -0.1, 0.2],
        delta: [0.1, -0.05, 0.1, -0.05],
    };
    let mut a = initial_state(&p, 0.0, &m);
    let mut b = a;
    assert_eq!(advance(&p, 0.0, &mut a, &m, 0.01), 10);
    for k in 0..10 {
        assert_eq!(advance(&p, k as f64 * 1e-3, &mut b, &m, 1e-3), 1);
    }
    for i in 0..NS {
        assert!((a[i] - b[i]).abs() <= 1e-12 * (1.0 + a[i].abs()), "state {i}");
    }
    // q_d stays unit over a long run (renormalised every sub-step: |n - 1| <= 2 eps)
    let mut x = initial_state(&p, 0.0, &m);
    let mut t = 0.0;
    for _ in 0..400 {
        advance(&p, t, &mut x, &m, 0.05);
        t += 0.05;
        let n = norm(&[x[0], x[1], x[2], x[3]]);
        assert!((n - 1.0).abs() <= 4.5e-16, "{n}");
    }
    // q_d accuracy: RK4 at 1e-3 vs 2.5e-4 over 20 s: global error ~ T h^4 |q^(5)|
    // ~ 1e-13 with |nu_d| <= 0.3 (measured 5e-14); 1e-11 asserted.
    let mut p_fine = p;
    p_fine.h_int = 2.5e-4;
    let mut xf = initial_state(&p_fine, 0.0, &m);
    let mut t = 0.0;
    for _ in 0..20 {
        advance(&p_fine, t, &mut xf, &m, 1.0);
        t += 1.0;
    }
    for i in 0..4 {
        assert!((xf[i] - x[i]).abs() < 1e-11, "q_d[{i}] {} vs {}", xf[i], x[i]);
    }
}

// ---------------------------------------------------------------- F and the nominal model

/// Nominal plant written out independently from docs/MODEL.md's table (0.8 x preset
/// A): I0 nu2' = tau2_0 - nu2 x (I0 nu2 + H) + tau, q' = 1/2 q (x) nu2.
fn nominal_plant_moment(q: &[f64; 4], nu1: &[f64; 3], nu2: &[f64; 3]) -> [f64; 3] {
    let s = 0.8;
    let [u, v, w] = *nu1;
    let [pp, qq, r] = *nu2;
    let e31 = 2.0 * (q[0] * q[2] - q[1] * q[3]);
    let e32 = 2.0 * (q[1] * q[2] + q[0] * q[3]);
    let mgh = s * 30.48 * 9.8 * 0.02;
    let sin_theta = -e31;
    let cth_sphi = e32;
    [
        s * (-0.130) * pp * pp.abs() - mgh * cth_sphi,
        s * (3.18 * w * w.abs() - 188.0 * qq * qq.abs() - 2.00 * u * qq - 1.93 * v * pp + 4.86 * r * pp)
            - mgh * sin_theta,
        s * (-24.0 * u * v - 3.18 * v * v.abs() - 94.0 * r * r.abs() - 1.93 * w * pp - 2.00 * u * r),
    ]
}

fn check_f_against_nominal_plant(exact: bool) -> (f64, f64) {
    let mut p = Params::case1();
    p.exact_error_kinematics = exact;
    // The test's own J0 (the identity is linear in H): the open-loop test plant nutates
    // at about |H| / sqrt(I0x I0y), 45 rad/s at J0 = 100 with this delta, and the
    // 4th-order stencil's h^4/30 omega^5 truncation stays below 1e-9 only up to
    // about that (at J0 = 300 it is 130 rad/s and 1.4e-8).
    p.j0 = 100.0;
    let i0 = [0.8 * (0.177 + 0.0704), 0.8 * (3.45 + 4.88), 0.8 * (3.45 + 4.88)];
    for (a, b) in p.i0().iter().zip(&i0) {
        assert!((a - b).abs() < 1e-15);
    }
    let delta = [0.1, 0.2, -0.1, 0.3];
    let hv = cmg_momentum(p.beta, p.j0, &delta);
    let nu1 = [0.5, 0.05, -0.03];
    let tau = |t: f64| [2.0 * libm::sin(t), -3.0 * libm::cos(0.5 * t), 1.5];
    // y = [q (4), nu2 (3), q_d (4)]
    let rhs = |t: f64, y: &[f64; 11]| -> [f64; 11] {
        let q = [y[0], y[1], y[2], y[3]];
        let nu2 = [y[4], y[5], y[6]];
        let qd = [y[7], y[8], y[9], y[10]];
        let k = nominal_plant_moment(&q, &nu1, &nu2);
        let l: [f64; 3] = core::array::from_fn(|i| i0[i] * nu2[i] + hv[i]);
        let cr = [nu2[1] * l[2] - nu2[2] * l[1], nu2[2] * l[0] - nu2[0] * l[2], nu2[0] * l[1] - nu2[1] * l[0]];
        let ta = tau(t);
        let (nu_d, _) = reference_rate(&p, t);
        let dq = quat_rate(&q, &nu2);
        let dqd = quat_rate(&qd, &nu_d);
        let mut dy = [0.0; 11];
        dy[..4].copy_from_slice(&dq);
        for i in 0..3 {
            dy[4 + i] = (k[i] - cr[i] + ta[i]) / i0[i];
        }
        dy[7..].copy_from_slice(&dqd);
        dy
    };
    let qd0 = quat_normalize_or(&p.q_d0, [0.0, 0.0, 0.0, 1.0]);
    let mut y = [0.0, 0.0, 0.0, 1.0, 0.1, -0.05, 0.2, qd0[0], qd0[1], qd0[2], qd0[3]];
    let h = 1e-4;
    let meas = |y: &[f64; 11]| Measured { q: [y[0], y[1], y[2], y[3]], nu1, nu2: [y[4], y[5], y[6]], delta };
    let s_of = |t: f64, y: &[f64; 11]| sliding_variable(&p, t, &[y[7], y[8], y[9], y[10]], &meas(y));
    let (mut worst, mut resid_max) = (0.0f64, 0.0f64);
    // ring of the last five (t, y): the centre of a 5-point stencil is hist[2]
    let mut hist = [(0.0, y); 5];
    for k in 0..30_000 {
        let t = k as f64 * h;
        let k1 = rhs(t, &y);
        let k2 = rhs(t + 0.5 * h, &core::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
        let k3 = rhs(t + 0.5 * h, &core::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
        let k4 = rhs(t + h, &core::array::from_fn(|i| y[i] + h * k3[i]));
        for i in 0..11 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        hist.rotate_left(1);
        hist[4] = ((k + 1) as f64 * h, y);
        if k >= 4 && k % 5000 == 0 {
            let (tc, yc) = hist[2];
            // 4th-order central difference of S along the trajectory
            let sv: [[f64; 3]; 5] = core::array::from_fn(|j| s_of(hist[j].0, &hist[j].1));
            let fd: [f64; 3] =
                core::array::from_fn(|i| (sv[0][i] - 8.0 * sv[1][i] + 8.0 * sv[3][i] - sv[4][i]) / (12.0 * h));
            let mut x = [0.0; NS];
            x[..4].copy_from_slice(&yc[7..]);
            let o = outputs(&p, tc, &x, &meas(&yc));
            let ta = tau(tc);
            let model: [f64; 3] = core::array::from_fn(|i| o.f[i] + ta[i] / i0[i]);
            // kinematic residual of the printed nu_e: 1/2 K1 (eta_e I + xi_e^x)(nu_d - R_e^T nu_d)
            let rt = rotation_matrix(&o.q_e).transpose();
            let nd = v3(&o.nu_d);
            let dv = nd - rt * nd;
            let xe = Vector3::new(o.q_e[0], o.q_e[1], o.q_e[2]);
            let r = (dv * o.q_e[3] + xe.cross(&dv)) * 0.5;
            let resid: [f64; 3] = if exact { [0.0; 3] } else { core::array::from_fn(|i| p.k1_mat[i] * r[i]) };
            resid_max = resid_max.max(norm(&resid));
            let err: [f64; 3] = core::array::from_fn(|i| fd[i] - model[i] - resid[i]);
            worst = worst.max(norm(&err));
        }
    }
    (worst, resid_max)
}

#[test]
fn f_matches_a_plant_equal_to_the_nominal_model() {
    // With the plant = nominal model (no disturbance, no cross added mass),
    // G = 0: S' = F + I0^-1 tau exactly for the exact error kinematics, and
    // S' = F + I0^-1 tau + 1/2 K1 (eta_e I + xi_e^x)(nu_d - R_e^T nu_d) for the
    // printed one. S' by central difference with h = 1e-4: truncation
    // h^2/6 |S'''| ~ 2e-9 |S'''|, rounding eps/h ~ 1e-12; 1e-6 asserted.
    let (e_exact, _) = check_f_against_nominal_plant(true);
    let (e_print, resid) = check_f_against_nominal_plant(false);
    assert!(e_exact < 1e-9, "exact kinematics: {e_exact}");
    assert!(e_print < 1e-9, "printed kinematics: {e_print}");
    assert!(resid > 1e-3, "the printed residual must be visible: {resid}");
}

// ---------------------------------------------------------------- misc invariants

#[test]
fn initial_state_and_saturation() {
    let p = Params::case1();
    assert!(p.validate().is_ok() && p.satisfies_proof_conditions());
    assert!(Params::case2().validate().is_ok());
    let m = Measured { nu2: [0.01, 0.0, -0.02], ..at_rest() };
    let x = initial_state(&p, 0.0, &m);
    let o = outputs(&p, 0.0, &x, &m);
    assert!(o.s_tilde.iter().all(|&e| e == 0.0));
    assert_eq!(o.g_hat, [0.0; 3]);
    assert_eq!(o.varpi, [0.0; 3]);
    assert!((norm(&o.q_d) - 1.0).abs() < 1e-15);
    // Case 1 starts with eta_e = -0.7874 (normalised) < 0
    assert!(o.q_e[3] < -0.78);
    for i in 0..3 {
        let expect = o.tau_d[i].max(-p.tau_max).min(p.tau_max);
        assert_eq!(o.tau_sat[i], expect);
        assert_eq!(o.delta_tau[i], o.tau_sat[i] - o.tau_d[i]);
    }
    assert!(!o.singular && (o.sing_measure - DET_AT_ZERO).abs() < 1e-14);
    // sgmf / sig helpers: sign conventions and continuity margin at l2
    assert_eq!(sig(0.0, -1.0), 0.0);
    assert_eq!(sgn(0.0), 0.0);
    assert!((sgmf(0.1, 60.0, 0.1) - libm::tanh(3.0)).abs() < 1e-16);
    assert_eq!(sgmf(0.2, 60.0, 0.1), 1.0);
    assert_eq!(sgmf(-0.2, 60.0, 0.1), -1.0);
    let z = 0.037;
    let paper = 2.0 * (1.0 / (1.0 + libm::exp(-60.0 * z)) - 0.5);
    assert!((sgmf(z, 60.0, 0.1) - paper).abs() < 1e-15);
}

#[test]
fn validate_rejects_bad_parameters() {
    let ok = Params::case1();
    let bad: [Params; 9] = [
        Params { j0: 0.0, ..ok },
        Params { a1: 1.2, ..ok },
        Params { ix: 0.0, k_pd: 0.0, ..ok },
        Params { h_int: -1e-3, ..ok },
        Params { q_d0: [0.0; 4], ..ok },
        Params { l2: f64::NAN, ..ok },
        Params { phi: -1e-3, ..ok },
        Params { g_m_hyst: -0.1, ..ok },
        Params { phi: f64::INFINITY, ..ok },
    ];
    for b in &bad {
        assert!(b.validate().is_err(), "{b:?}");
    }
    assert!(!Params { c1: 0.9, ..ok }.satisfies_proof_conditions()); // c1 <= 1/2 + k4^2/2
    assert!(!Params { k2: 0.9 * ok.g_m, ..ok }.satisfies_proof_conditions()); // k2 < G_M
}

/// Closed-loop smoke test against an independently written rotational plant
/// (true coefficients = nominal / 0.8, diagonal added inertia, nu1 = 0, the
/// paper's Case 2 disturbance), co-simulated like an FMI master would: the
/// command is held over H = 10 ms, the plant runs RK4 at 1 ms.
#[test]
fn closed_loop_case2_smoke() {
    let p = Params::case2();
    let ii = [0.177 + 0.0704, 3.45 + 4.88, 3.45 + 4.88];
    let irb = [0.177, 3.45, 3.45];
    let mgh = 30.48 * 9.8 * 0.02;
    // y = [q (4), nu2 (3), delta (4)]
    let plant = |t: f64, y: &[f64; 11], dd: &[f64; 4]| -> [f64; 11] {
        let q = [y[0], y[1], y[2], y[3]];
        let w = [y[4], y[5], y[6]];
        let d = [y[7], y[8], y[9], y[10]];
        let e31 = 2.0 * (q[0] * q[2] - q[1] * q[3]);
        let e32 = 2.0 * (q[1] * q[2] + q[0] * q[3]);
        let hydro =
            [-0.130 * w[0] * w[0].abs() - mgh * e32, -188.0 * w[1] * w[1].abs() + mgh * e31, -94.0 * w[2] * w[2].abs()];
        let amp = [1.0, 2.0, 3.0];
        let dist: [f64; 3] = core::array::from_fn(|i| 0.1 * sgn(w[i]) + amp[i] * libm::sin(0.1 * (i + 1) as f64 * t));
        let h = cmg_momentum(p.beta, p.j0, &d);
        let cd = jacobian_times(&cmg_jacobian(p.beta, &d), dd);
        let l: [f64; 3] = core::array::from_fn(|i| irb[i] * w[i] + h[i]);
        let gyro = [w[1] * l[2] - w[2] * l[1], w[2] * l[0] - w[0] * l[2], w[0] * l[1] - w[1] * l[0]];
        let mut dy = [0.0; 11];
        dy[..4].copy_from_slice(&quat_rate(&q, &w));
        for i in 0..3 {
            dy[4 + i] = (hydro[i] + dist[i] - p.j0 * cd[i] - gyro[i]) / ii[i];
        }
        dy[7..].copy_from_slice(dd);
        dy
    };
    let meas = |y: &[f64; 11]| Measured {
        q: [y[0], y[1], y[2], y[3]],
        nu1: [0.0; 3],
        nu2: [y[4], y[5], y[6]],
        delta: [y[7], y[8], y[9], y[10]],
    };
    let mut y = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut x = initial_state(&p, 0.0, &meas(&y));
    let (big_h, hp) = (0.01, 0.001);
    let mut t = 0.0;
    let xi0 = norm(&[x[0], x[1], x[2]]);
    let mut worst_late = 0.0f64;
    for k in 0..1500 {
        let m = meas(&y);
        let o = outputs(&p, t, &x, &m);
        assert!(outputs_finite(&o));
        assert!(!o.singular, "singular at t = {t}");
        if k >= 500 {
            worst_late = worst_late.max(norm(&[o.q_e[0], o.q_e[1], o.q_e[2]]));
        }
        for j in 0..10 {
            let tt = t + j as f64 * hp;
            let dd = &o.delta_dot_cmd;
            let k1 = plant(tt, &y, dd);
            let k2 = plant(tt + 0.5 * hp, &core::array::from_fn(|i| y[i] + 0.5 * hp * k1[i]), dd);
            let k3 = plant(tt + 0.5 * hp, &core::array::from_fn(|i| y[i] + 0.5 * hp * k2[i]), dd);
            let k4 = plant(tt + hp, &core::array::from_fn(|i| y[i] + hp * k3[i]), dd);
            for i in 0..11 {
                y[i] += hp / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            let q = quat_normalize_or(&[y[0], y[1], y[2], y[3]], [0.0, 0.0, 0.0, 1.0]);
            y[..4].copy_from_slice(&q);
        }
        advance(&p, t, &mut x, &m, big_h);
        t += big_h;
    }
    // |xi_e| falls from 0.866 within 5 s and stays small to 15 s (measured max
    // 0.095 over [5, 15] s with the default gains and J0 = 300 at this 10 ms step;
    // 0.11 with the starting point of docs/MODEL.md §2.11 and J0 = 100; 0.2 asserted: a smoke test
    // of the wiring, not a performance spec).
    assert!(xi0 > 0.8);
    assert!(worst_late < 0.2, "{worst_late}");
}

/// `sig_and_double(x, [a, b])` against independent `pow` calls, over 600 orders of
/// magnitude of `|x|` (including subnormals and values near overflow) and the exponents the
/// observer can be given (`alpha_1` in (0.5, 1), `beta_1 = 1/alpha_1`).
///
/// The bound: `exp(a ln|x|)` with `ln|x|` and `a ln|x|` rounded is within `2 + 3 |a ln|x||`
/// ulp of `pow` (docs of `abs_pow_from_ln`: the rounding of `ln` (< 1 ulp) and of the
/// product carried into the exponent, `exp`'s and `pow`'s own errors); `|x|^(2a-1) =
/// |x|^a (|x|^a / |x|)` doubles that relative error and adds a division, a product and
/// `pow`'s error: `4 + 6 |a ln|x||`. Results that are subnormal carry fewer bits: compared
/// absolutely at the smallest normal's scale.
#[test]
fn sig_and_double_matches_pow() {
    let ulps = |got: f64, want: f64| -> f64 {
        if got == want {
            return 0.0;
        }
        let scale = want.abs().max(f64::MIN_POSITIVE);
        (got - want).abs() / (scale * f64::EPSILON)
    };
    let mut rng = Rng(0x005E_ED0F_5165);
    // worst ulp over the whole range, and over the observer's working range 1e-12 <= |x| <= 1
    let (mut worst, mut worst_working) = (0.0f64, 0.0f64);
    for _ in 0..20_000 {
        let a1 = rng.range(0.5 + 1e-9, 1.0 - 1e-9);
        let decades = rng.range(-320.0, 300.0);
        let mag = libm::exp10(decades);
        let x = if rng.unit() < 0.5 { mag } else { -mag };
        let got = sig_and_double(x, [a1, 1.0 / a1]);
        for (k, a) in [a1, 1.0 / a1].into_iter().enumerate() {
            let [s1, s2] = got[k];
            let w1 = sgn(x) * libm::pow(x.abs(), a);
            let w2 = sgn(x) * libm::pow(x.abs(), 2.0 * a - 1.0);
            let y = (a * libm::log(x.abs())).abs();
            assert_eq!(s1.is_finite(), w1.is_finite(), "x = {x:e}, a = {a}: {s1:e} vs {w1:e}");
            assert_eq!(s2.is_finite(), w2.is_finite(), "x = {x:e}, a = {a}: {s2:e} vs {w2:e}");
            let (u1, u2) = (ulps(s1, w1), if w2.is_finite() { ulps(s2, w2) } else { 0.0 });
            assert!(u1 <= 2.0 + 3.0 * y, "x = {x:e}, a = {a}: {s1:e} vs pow {w1:e} ({u1} ulp)");
            assert!(u2 <= 4.0 + 6.0 * y, "x = {x:e}, a = {a}: {s2:e} vs pow {w2:e} ({u2} ulp)");
            worst = worst.max(u1).max(u2);
            if (-12.0..=0.0).contains(&decades) {
                worst_working = worst_working.max(u1).max(u2);
            }
        }
    }
    // measured (this seed): 1027 ulp overall (|a ln|x|| up to 700), 50 ulp for
    // 1e-12 <= |x| <= 1 (bound there: 4 + 6 * 55)
    assert!(worst > 0.0, "exp(a ln x) is never pow everywhere: the comparison did not run");
    assert!(worst_working <= 64.0, "{worst_working} ulp over 1e-12 <= |x| <= 1");
    // the exact cases and the fallbacks (pow's results)
    assert_eq!(sig_and_double(0.0, [0.7]), [[0.0, 0.0]]);
    assert_eq!(sig_and_double(-0.0, [0.7]), [[0.0, 0.0]]);
    assert_eq!(sig_and_double(f64::INFINITY, [0.7]), [[f64::INFINITY, f64::INFINITY]]);
    assert_eq!(sig_and_double(f64::NEG_INFINITY, [1.5]), [[f64::NEG_INFINITY, f64::NEG_INFINITY]]);
    assert!(sig_and_double(f64::NAN, [0.7, 1.5]).iter().flatten().all(|v| v.is_nan()));
    let sub = 1e-310;
    let want = |a: f64| [-libm::pow(sub, a), -libm::pow(sub, 2.0 * a - 1.0)];
    assert_eq!(sig_and_double(-sub, [0.7, 1.5]), [want(0.7), want(1.5)], "subnormal x: pow");
    // an exponent outside (0.5, 2): two pow calls, exact here
    assert_eq!(sig_and_double(-2.0, [3.0]), [[-8.0, -32.0]]);
}

/// `sig(x, a)` against an independent `pow`, over 600 orders of magnitude of `|x|` and the
/// exponents it takes `exp(a ln|x|)` for (`0 < a < 2`): within `2 + 3 |a ln|x||` ulp (the
/// bound of `sig_and_double_matches_pow`), and `pow`'s own results where it falls back
/// (`a = 1`, other exponents, `x` = 0, subnormal or non-finite).
#[test]
fn sig_matches_pow() {
    let ulps = |got: f64, want: f64| -> f64 {
        if got == want {
            return 0.0;
        }
        (got - want).abs() / (want.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)
    };
    let mut rng = Rng(0x0051_6C0F_F0E5);
    let mut worst_working = 0.0f64;
    for _ in 0..20_000 {
        let a = rng.range(1e-9, 2.0 - 1e-9);
        let decades = rng.range(-320.0, 300.0);
        let mag = libm::exp10(decades);
        let x = if rng.unit() < 0.5 { mag } else { -mag };
        let (got, want) = (sig(x, a), sgn(x) * libm::pow(x.abs(), a));
        let y = (a * libm::log(x.abs())).abs();
        let u = ulps(got, want);
        assert!(u <= 2.0 + 3.0 * y, "x = {x:e}, a = {a}: {got:e} vs pow {want:e} ({u} ulp)");
        if (-12.0..=0.0).contains(&decades) {
            worst_working = worst_working.max(u);
        }
    }
    // measured (this seed): 26 ulp for 1e-12 <= |x| <= 1 (bound there: 2 + 3 * 55)
    assert!(worst_working > 0.0 && worst_working <= 64.0, "{worst_working} ulp over 1e-12 <= |x| <= 1");
    // the fallbacks: pow's results (a = 1 gives x, 2 and 3 exact integers' powers)
    for x in [0.0, -0.0, 1e-310, -1e-310, f64::INFINITY, f64::NEG_INFINITY, 3.5, -3.5] {
        for a in [1.0, 2.0, 3.0, -0.5, 0.0] {
            let want = if x == 0.0 { 0.0 } else { sgn(x) * libm::pow(x.abs(), a) };
            assert_eq!(sig(x, a).to_bits(), want.to_bits(), "x = {x:e}, a = {a}");
        }
    }
    for a in [0.3, 0.6, 1.5] {
        for x in [1e-310, -1e-310, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(sig(x, a).to_bits(), (sgn(x) * libm::pow(x.abs(), a)).to_bits(), "x = {x:e}, a = {a}");
        }
        assert!(sig(f64::NAN, a).is_nan(), "as pow: 0 * NaN");
    }
}

/// The sub-step reuses the reference at the shared stage time t + h/2 and the law evaluated
/// at the first stage for the compensator; with several sub-steps per call it must equal the
/// same number of single sub-step calls at the same times (the pre-computation of the
/// measurement-only terms changes nothing either).
#[test]
fn advance_with_substeps_equals_single_substep_calls() {
    let p = Params { h_int: 0.25e-3, ..Params::case1() };
    let m = Measured {
        q: [0.1, -0.2, 0.3, 0.9],
        nu1: [1.5, 0.05, -0.02],
        nu2: [0.02, -0.03, 0.01],
        delta: [0.1, -0.2, 0.3, 0.0],
    };
    let mut a = initial_state(&p, 0.0, &m);
    let mut b = a;
    assert_eq!(advance(&p, 0.0, &mut a, &m, 1e-3), 4);
    let q = Params { h_int: 1.0, ..p };
    let mut t = 0.0;
    for k in 0..4 {
        let t_next = if k == 3 { 1e-3 } else { (k + 1) as f64 * 1e-3 / 4.0 };
        assert_eq!(advance(&q, t, &mut b, &m, t_next - t), 1);
        t = t_next;
    }
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
}

/// The boundary layer: `phi = 0` is the paper's `sign` to the bit; for `phi > 0` the term
/// is odd, bounded by 1, equal to `sign` outside the layer, linear with slope `1/phi`
/// inside, and Lipschitz with constant `1/phi` (so continuous).
#[test]
fn switching_term_boundary_layer() {
    let specials = [0.0, -0.0, 1e-300, -1e-300, 1e-9, -1e-9, 0.5, -0.5, 1e300, -1e300, f64::MIN_POSITIVE];
    let mut r = Rng(7);
    let values: Vec<f64> = specials.iter().copied().chain((0..2000).map(|_| r.range(-0.05, 0.05))).collect();
    for &s in &values {
        assert_eq!(switching_term(s, 0.0).to_bits(), sgn(s).to_bits(), "s = {s}");
        assert_eq!(switching_term(s, -1.0).to_bits(), sgn(s).to_bits(), "negative phi reads as 0");
    }
    for phi in [1e-4, 1e-3, 0.02] {
        for &s in &values {
            let v = switching_term(s, phi);
            assert!(v.abs() <= 1.0, "|sat| <= 1: s = {s}, phi = {phi}, {v}");
            assert_eq!(v, -switching_term(-s, phi), "odd");
            if s.abs() >= phi {
                assert_eq!(v, sgn(s), "sign outside the layer");
            } else {
                assert!((v - s / phi).abs() <= 1e-15, "linear inside");
            }
            let e = 1e-7;
            assert!((switching_term(s + e, phi) - v).abs() <= e / phi * (1.0 + 1e-9), "Lipschitz 1/phi");
        }
        // the continuous term closes the jump of sign at 0: from -eps to +eps it moves by ~2 eps/phi
        assert!(switching_term(1e-12, phi) - switching_term(-1e-12, phi) < 1e-7);
    }
}

/// The hysteresis latch on a scripted `||G^||` sequence: on at `G_M`, held through the band
/// `[G_M - w, G_M)`, off below it, and not back on until `G_M` again. With zero width the
/// switch is the paper's `[||G^|| >= G_M]` whatever the latch holds.
#[test]
fn switch_hysteresis_latch() {
    let p = Params { g_m: 0.5, g_m_hyst: 0.1, ..Params::case1() };
    let script = [
        (0.0, 0.0),
        (0.3, 0.0),
        (0.49, 0.0),
        (0.5, 1.0),  // on at G_M
        (0.45, 1.0), // held in the band
        (0.4, 1.0),  // band edge G_M - w included
        (0.399, 0.0),
        (0.45, 0.0), // from below, the band does not switch on
        (0.499, 0.0),
        (0.6, 1.0),
        (0.41, 1.0),
        (0.0, 0.0),
    ];
    let mut latch = switch_function(&p, 0.0, 0.0);
    for (k, &(g, want)) in script.iter().enumerate() {
        latch = switch_function(&p, g, latch);
        assert_eq!(latch, want, "step {k}: ||G^|| = {g}");
        // idempotent: re-evaluating with the new latch changes nothing (outputs vs state)
        assert_eq!(switch_function(&p, g, latch), latch);
    }
    let paper = Params { g_m_hyst: 0.0, ..p };
    for &(g, _) in &script {
        for l in [0.0, 1.0] {
            assert_eq!(switch_function(&paper, g, l), if g >= paper.g_m { 1.0 } else { 0.0 });
        }
    }
    assert_eq!(switch_function(&paper, f64::NAN, 1.0), 0.0);
}

/// Through the law: with both remedies off the reaching law is `k1 S + k2 (1 - sf) sign(S) +
/// k3 sig^c(S)` to the bit (recomputed from the outputs); with a boundary layer its switching
/// part is `k2 (1 - sf) sat(S / phi)`, bounded by `k2`. The latched `sf` decides in the
/// hysteresis band, and after a step the state's latch equals the output `sf`.
#[test]
fn remedies_through_the_law() {
    let mut r = Rng(11);
    for case in 0..200 {
        let phi = [0.0, 1e-3, 0.05][case % 3];
        let p = Params { phi, g_m_hyst: 0.0, ..Params::case1() };
        let m = Measured {
            q: r.quat(),
            nu1: r.vec3(1.0),
            nu2: r.vec3(0.05),
            delta: core::array::from_fn(|_| r.range(-0.3, 0.3)),
        };
        let mut x = initial_state(&p, 0.0, &m);
        x[IX_GHAT..IX_GHAT + 3].copy_from_slice(&r.vec3(0.3));
        x[IX_SF] = if case % 2 == 0 { 1.0 } else { 0.0 };
        let o = outputs(&p, 1.0, &x, &m);
        assert_eq!(o.sf, if norm(&o.g_hat) >= p.g_m { 1.0 } else { 0.0 }, "zero width ignores the latch");
        for i in 0..3 {
            let smooth = o.s[i] * p.k1 + sig(o.s[i], p.c) * p.k3;
            if phi == 0.0 {
                let paper = o.s[i] * p.k1 + sgn(o.s[i]) * (p.k2 * (1.0 - o.sf)) + sig(o.s[i], p.c) * p.k3;
                assert_eq!(o.tau_r[i].to_bits(), paper.to_bits());
            } else {
                let sw = o.tau_r[i] - smooth;
                let want = p.k2 * (1.0 - o.sf) * (o.s[i] / phi).clamp(-1.0, 1.0);
                assert!((sw - want).abs() <= 1e-12 * (1.0 + smooth.abs()), "{sw} vs {want}");
                assert!(sw.abs() <= p.k2 * (1.0 + 1e-12) + 1e-12 * smooth.abs());
            }
        }
    }
    // hysteresis: ||G^|| inside the band, the latch decides
    let p = Params { g_m_hyst: 0.2, ..Params::case1() };
    let m = at_rest();
    let mut x = initial_state(&p, 0.0, &m);
    assert_eq!(x[IX_SF], 0.0);
    x[IX_GHAT] = p.g_m - 0.1;
    assert_eq!(outputs(&p, 0.0, &x, &m).sf, 0.0);
    x[IX_SF] = 1.0;
    assert_eq!(outputs(&p, 0.0, &x, &m).sf, 1.0);
    for _ in 0..50 {
        advance(&p, 0.0, &mut x, &m, 1e-2);
        let o = outputs(&p, 0.0, &x, &m);
        assert_eq!(o.sf, x[IX_SF], "the state's latch is the output's switch");
        assert!(x[IX_SF] == 0.0 || x[IX_SF] == 1.0);
    }
}
