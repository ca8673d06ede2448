//! Hydrodynamics and restoring moments (docs/MODEL.md §1.5), the time-varying inertia and
//! the disturbance (§1.7).

use super::*;

/// The diagonal of the rigid-body inertia `I(t) = diag(ix, iy, iz) + diag(a_i .* sin(w_i t))`.
pub fn inertia(p: &Params, t: f64) -> [f64; 3] {
    let i0 = [p.ix, p.iy, p.iz];
    core::array::from_fn(|k| i0[k] + p.a_i[k] * libm::sin(p.w_i[k] * t))
}

/// The diagonal of `I'(t) = diag(a_i .* w_i .* cos(w_i t))`.
pub fn inertia_rate(p: &Params, t: f64) -> [f64; 3] {
    core::array::from_fn(|k| p.a_i[k] * p.w_i[k] * libm::cos(p.w_i[k] * t))
}

/// The disturbance `d(t) = c_sig .* sign0(nu2) + a_d .* sin(w_d t)` (elementwise), N m.
///
/// `sign0(0) = 0`, so a component of `nu2` that is exactly zero contributes no sign term.
pub fn disturbance(p: &Params, t: f64, nu2: &[f64; 3]) -> [f64; 3] {
    core::array::from_fn(|k| p.c_sig[k] * sign0(nu2[k]) + p.a_d[k] * libm::sin(p.w_d[k] * t))
}

/// The velocity-dependent hydrodynamic and restoring loads `([X, Y, Z], [K, M, N])` of
/// (9)-(10) without their acceleration (added-mass) terms, which live in [`mass_matrix`].
///
/// The restoring moments use the rotation matrix instead of Euler angles:
/// `cos(theta) sin(phi) = E32` and `sin(theta) = -E31`, so
/// `K += -m g h E32` and `M += m g h E31`. `X` includes the thrust `tau_u`.
///
/// Generic over the scalar; the coefficients are constants (`c(p.x_uu) * u` is the former
/// `p.x_uu * u`, operation for operation). The `v |v|` terms have the slope `2 |v|`, which is
/// 0 at `v = 0` whichever slope `abs` takes there.
pub fn hydrodynamics<S: Scalar>(p: &Params, e: &[[S; 3]; 3], nu1: &[S; 3], nu2: &[S; 3], tau_u: S) -> ([S; 3], [S; 3]) {
    let c = S::c;
    let [u, v, w] = *nu1;
    let [pp, q, r] = *nu2;
    let mgh = c(p.m * p.g * p.h_meta);
    let x =
        c(p.x_uu) * u * u.abs() + c(p.x_qq) * q * q + c(p.x_rr) * r * r + c(p.x_vr) * v * r + c(p.x_wq) * w * q + tau_u;
    let y = c(p.y_vv) * v * v.abs()
        + c(p.y_rr) * r * r.abs()
        + c(p.y_uv) * u * v
        + c(p.y_ur) * u * r
        + c(p.y_wp) * w * pp
        + c(p.y_pq) * pp * q;
    let z = c(p.z_uw) * u * w
        + c(p.z_ww) * w * w.abs()
        + c(p.z_qq) * q * q.abs()
        + c(p.z_uq) * u * q
        + c(p.z_vp) * v * pp
        + c(p.z_rp) * r * pp;
    // cos(theta) sin(phi) = E32.
    let k = c(p.k_pp) * pp * pp.abs() - mgh * e[2][1];
    // sin(theta) = -E31, so -m g h sin(theta) = +m g h E31.
    let mm = c(p.m_ww) * w * w.abs()
        + c(p.m_qq) * q * q.abs()
        + c(p.m_uq) * u * q
        + c(p.m_vp) * v * pp
        + c(p.m_rp) * r * pp
        + mgh * e[2][0];
    let n =
        c(p.n_uv) * u * v + c(p.n_vv) * v * v.abs() + c(p.n_rr) * r * r.abs() + c(p.n_wp) * w * pp + c(p.n_ur) * u * r;
    ([x, y, z], [k, mm, n])
}
