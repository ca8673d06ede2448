//! The controller states over a communication step: the initial state, the right-hand side
//! and the Lie-split sub-steps ([`initial_state`], [`derivatives`], [`advance`]).

use super::*;

/// Initial controller state at `t0`: `q_d = q_d0 / ||q_d0||`, `S^ = S(t0)`,
/// `G^ = 0`, `w = 0`, `sf` the switch of `||G^|| = 0` (0 unless `G_M <= 0`). (`q_d0` is the desired attitude AT `t0`; `nu_d` uses the
/// absolute time.)
pub fn initial_state(p: &Params, t0: f64, m: &Measured) -> State {
    let q_d = quat_normalize_or(&p.q_d0, [0.0, 0.0, 0.0, 1.0]);
    let s = sliding_variable(p, t0, &q_d, m);
    let mut x = [0.0; NS];
    x[IX_QD..IX_QD + 4].copy_from_slice(&q_d);
    x[IX_SHAT..IX_SHAT + 3].copy_from_slice(&s);
    x[IX_SF] = switch_function(p, 0.0, 0.0);
    x
}

/// Time derivative of the controller state (the ODE of (16), (22), (24)-with-fix).
/// [`advance`] integrates the first ten components with RK4 and `w` with
/// [`compensator_step`], not this `w'` directly.
pub fn derivatives(p: &Params, t: f64, x: &State, m: &Measured) -> State {
    let (mut dx, c) = derivatives_held(p, x, m, &held(p, m, &GimbalTrig::new(p.beta, &m.delta)), &reference_rate(p, t));
    let dw = compensator_rate(p, &block3(x, IX_W), &c.delta_tau, &c.s);
    dx[IX_W..IX_W + 3].copy_from_slice(&dw);
    dx
}

/// [`derivatives`] without `w'` (0 there: [`advance`] steps `w` with [`compensator_step`],
/// so the RK4 stages would discard it), with the measurement-only part and the reference
/// precomputed; also returns the evaluated law (the first RK4 stage's is the one the
/// compensator step needs).
fn derivatives_held(p: &Params, x: &State, m: &Measured, hm: &Held, reference: &Reference) -> (State, Core) {
    let c = evaluate(p, x, m, hm, reference);
    let mut dx = [0.0; NS];
    let qd_raw = [x[0], x[1], x[2], x[3]];
    dx[IX_QD..IX_QD + 4].copy_from_slice(&quat_rate(&qd_raw, &c.nu_d));
    let (ds, dg) = observer_rates(p, &c.s, &block3(x, IX_SHAT), &block3(x, IX_GHAT), &c.drive);
    dx[IX_SHAT..IX_SHAT + 3].copy_from_slice(&ds);
    dx[IX_GHAT..IX_GHAT + 3].copy_from_slice(&dg);
    (dx, c)
}

/// Number of sub-steps for a communication step `big_h` of at most `h_int` each: the rule
/// both models share, [`fmu_runtime::substeps::substep_count`] (0 for a non-positive or
/// non-finite `big_h`: nothing to integrate; the FMI layer refuses more than
/// [`fmu_runtime::substeps::MAX_SUBSTEPS`]).
pub use fmu_runtime::substeps::substep_count;

/// One sub-step `[t, t + h]` (measurement held). `r0` is the reference at `t` (the
/// previous sub-step's end); returns the reference at `t + h`.
fn substep(p: &Params, t: f64, h: f64, x: &mut State, m: &Measured, hm: &Held, r0: &Reference) -> Reference {
    const N: usize = IX_W; // RK4 on q_d, S^, G^
    let w0 = block3(x, IX_W);
    let stage = |base: &State, k: &State, a: f64| -> State {
        let mut y = *base;
        for i in 0..N {
            y[i] = base[i] + a * k[i];
        }
        y
    };
    // Stages 2 and 3 share the time t + h/2, so the reference is evaluated 3 times, not 4.
    let r_half = reference_rate(p, t + 0.5 * h);
    let r1 = reference_rate(p, t + h);
    let (k1, c0) = derivatives_held(p, x, m, hm, r0);
    let (k2, _) = derivatives_held(p, &stage(x, &k1, 0.5 * h), m, hm, &r_half);
    let (k3, _) = derivatives_held(p, &stage(x, &k2, 0.5 * h), m, hm, &r_half);
    let (k4, _) = derivatives_held(p, &stage(x, &k3, h), m, hm, &r1);
    for i in 0..N {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    let w1 = compensator_step(p, &w0, &c0.delta_tau, &c0.s, h);
    x[IX_W..IX_W + 3].copy_from_slice(&w1);
    x[IX_SF] = switch_function(p, v3(&block3(x, IX_GHAT)).norm(), x[IX_SF]);
    let qd = quat_normalize_or(&[x[0], x[1], x[2], x[3]], [0.0, 0.0, 0.0, 1.0]);
    x[IX_QD..IX_QD + 4].copy_from_slice(&qd);
    r1
}

/// Integrate the controller state over the communication step `[t, t + big_h]`
/// with the measurement held (zero-order hold). The step is cut into
/// `n = substep_count(big_h, h_int)` sub-steps; sub-step `k` starts at
/// `t + k H / n` (the last ends exactly at `t + H`). `q_d` is renormalised after
/// every sub-step. Returns `n` (0, state untouched, for `big_h <= 0` or NaN).
pub fn advance(p: &Params, t: f64, x: &mut State, m: &Measured, big_h: f64) -> usize {
    let n = substep_count(big_h, p.h_int);
    if n == 0 {
        return 0;
    }
    let nf = n as f64;
    let hm = held(p, m, &GimbalTrig::new(p.beta, &m.delta));
    let mut t_k = t;
    let mut r_k = reference_rate(p, t);
    for k in 0..n {
        let t_next = if k + 1 == n { t + big_h } else { t + ((k + 1) as f64) * big_h / nf };
        let h_k = t_next - t_k;
        let r_end = substep(p, t_k, h_k, x, m, &hm, &r_k);
        if k + 1 < n {
            // the last stage ran at t_k + h_k, which can differ from t_next by rounding
            r_k = if (t_k + h_k).to_bits() == t_next.to_bits() { r_end } else { reference_rate(p, t_next) };
        }
        t_k = t_next;
    }
    n
}
