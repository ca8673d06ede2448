//! The integrator (docs/MODEL.md §1.10): a classic RK4 step with quaternion
//! re-normalisation ([`rk4_step`]) and the fixed-substep driver for one communication step
//! ([`advance`]).

use super::*;

/// One classic fourth-order Runge-Kutta step of size `h` from time `t`, in place, with the
/// inputs `u` held over the step; afterwards the quaternion is re-normalised to unit norm
/// (a projection that does not change the order of the method).
///
/// Stages are evaluated at `t`, `t + h/2`, `t + h/2`, `t + h` (time enters through `d(t)`
/// and `I(t)`). The normalisation divides by the norm unconditionally: a zero or non-finite
/// quaternion becomes NaN, which the FMI layer's finiteness check catches.
pub fn rk4_step(p: &Params, t: f64, x: &mut [f64; NX], u: &Inputs, h: f64) {
    rk4_step_with(p, &StepConst::new(p, u), t, &TimeTerms::new(p, t), x, h);
}

/// [`rk4_step`] with the step constants (which hold the inputs) and the time terms at `t`
/// given; returns the time terms at `t + h`. Bit for bit four [`derivatives`] calls (each
/// stage's disturbance sign is `sign0` of its own `nu2`): the time terms are evaluated once
/// per distinct stage time (stages 2 and 3 share `t + h/2`), and stages 2 and 3 share
/// the cluster terms, because their gimbal angles are bit for bit equal: both are
/// `delta + (h/2) * delta'` with the same held `delta'` (every stage's gimbal-angle
/// derivative is `sc.ddelta`).
pub(super) fn rk4_step_with(
    p: &Params,
    sc: &StepConst,
    t: f64,
    tt1: &TimeTerms,
    x: &mut [f64; NX],
    h: f64,
) -> TimeTerms {
    let half = 0.5 * h;
    let tt23 = TimeTerms::new(p, t + half);
    let tt4 = TimeTerms::new(p, t + h);
    let k1 = derivatives_with(p, sc, tt1, &ClusterTerms::new(p, sc, x), x, &rate_signs(x));
    let x2: [f64; NX] = core::array::from_fn(|i| x[i] + half * k1[i]);
    let cl23 = ClusterTerms::new(p, sc, &x2);
    let k2 = derivatives_with(p, sc, &tt23, &cl23, &x2, &rate_signs(&x2));
    let x3: [f64; NX] = core::array::from_fn(|i| x[i] + half * k2[i]);
    debug_assert_eq!(delta_of(&x3).map(f64::to_bits), delta_of(&x2).map(f64::to_bits));
    let k3 = derivatives_with(p, sc, &tt23, &cl23, &x3, &rate_signs(&x3));
    let x4: [f64; NX] = core::array::from_fn(|i| x[i] + h * k3[i]);
    let k4 = derivatives_with(p, sc, &tt4, &ClusterTerms::new(p, sc, &x4), &x4, &rate_signs(&x4));
    let h6 = h / 6.0;
    for i in 0..NX {
        x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    normalise_quaternion(x);
    tt4
}

/// Re-normalise the quaternion part of the state to unit norm (see [`rk4_step`]).
pub fn normalise_quaternion(x: &mut [f64; NX]) {
    let q = &mut x[I_QUAT..I_QUAT + 4];
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    for v in q.iter_mut() {
        *v /= n;
    }
}

/// The number of equal internal substeps for a communication step `big_h` with the largest
/// allowed internal step `h_max`, computed once per communication step: the rule both
/// models share, [`fmu_runtime::substeps::substep_count`] (0 for a non-positive or
/// non-finite `big_h`, then `advance` takes no substep).
pub use fmu_runtime::substeps::substep_count;

/// Advance the state over one communication step `[t, t + big_h]` with the inputs held:
/// `n = substep_count(big_h, h_max)` equal RK4 substeps of `big_h / n`, substep `k`
/// starting at `t + k * (big_h / n)` (computed from `t` each time, so no time drift
/// accumulates). Returns `n`.
pub fn advance(p: &Params, t: f64, x: &mut [f64; NX], u: &Inputs, big_h: f64, h_max: f64) -> usize {
    let n = substep_count(big_h, h_max);
    let hs = big_h / n as f64;
    let sc = StepConst::new(p, u);
    // The time terms at the end of a substep are reused for the next one when its start time
    // has the same bits (it is computed from `t`, so it need not).
    let mut prev: Option<(f64, TimeTerms)> = None;
    for k in 0..n {
        let tk = t + k as f64 * hs;
        let tt1 = match prev {
            Some((te, tt)) if te.to_bits() == tk.to_bits() => tt,
            _ => TimeTerms::new(p, tk),
        };
        let tt_end = rk4_step_with(p, &sc, tk, &tt1, x, hs);
        prev = Some((tk + hs, tt_end));
    }
    n
}
