//! Small helpers: the rotation `E(q)` of (7) and the Euler angles of (11) (docs/MODEL.md
//! §1.4), `sign0`, a panic-free clamp, and 3-vector / 3x3 / 3x4 products, generic over the
//! [`Scalar`] (the `f64` instantiation is the former `f64` code, operation for operation).

use super::*;

/// Sign function with `sign0(0) = 0` (for both `+0.0` and `-0.0`), `+1` for positive and
/// `-1` for negative values, NaN for NaN.
///
/// Used for the `c_sig .* sign(nu2)` part of `d(t)`: `f64::signum` returns `1` for `+0.0`,
/// which would make a vehicle at rest feel a disturbance torque from nothing.
pub fn sign0(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else if x == 0.0 {
        0.0
    } else {
        x // NaN propagates
    }
}

/// Clamp `v` to `[lo, hi]` without ever panicking (unlike `f64::clamp`, which panics when
/// `lo > hi` or either bound is NaN). NaN in `v` propagates; a NaN bound is ignored.
///
/// Generic over the scalar (the bounds are constants): the comparisons use the real part, and
/// at `v = lo` or `v = hi` the value passes through, so a [`Dual`] tangent there is `v`'s
/// (slope 1); beyond a bound it is 0.
pub(super) fn clamp_nopanic<S: Scalar>(v: S, lo: f64, hi: f64) -> S {
    if v.re() > hi {
        S::c(hi)
    } else if v.re() < lo {
        S::c(lo)
    } else {
        v
    }
}

/// The rotation matrix `E(q)` of (7), body to earth, for `q = [xi1, xi2, xi3, eta]`.
///
/// The unit-norm form of (7) is used as written; `q` is not normalised here (the state is
/// re-normalised after every internal step, and intermediate RK4 stages stay within the
/// step's truncation error of unit norm; [`me_derivatives`] passes `q / |q|`).
pub fn rotation<S: Scalar>(q: &[S; 4]) -> [[S; 3]; 3] {
    let [x1, x2, x3, eta] = *q;
    let (one, two) = (S::c(1.0), S::c(2.0));
    [
        [one - two * (x2 * x2 + x3 * x3), two * (x1 * x2 - x3 * eta), two * (x1 * x3 + x2 * eta)],
        [two * (x1 * x2 + x3 * eta), one - two * (x1 * x1 + x3 * x3), two * (x2 * x3 - x1 * eta)],
        [two * (x1 * x3 - x2 * eta), two * (x2 * x3 + x1 * eta), one - two * (x1 * x1 + x2 * x2)],
    ]
}

/// Euler angles `[phi, theta, psi]` of (11) from a rotation matrix: `phi = atan2(E32, E33)`,
/// `theta = -asin(clamp(E31, -1, 1))` (the clamp guards against `|E31|` exceeding 1 by
/// rounding), `psi = atan2(E21, E11)`.
pub fn euler_from_rotation<S: Scalar>(e: &[[S; 3]; 3]) -> [S; 3] {
    [e[2][1].atan2(e[2][2]), -clamp_nopanic(e[2][0], -1.0, 1.0).asin(), e[1][0].atan2(e[0][0])]
}

pub(super) fn cross<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> [S; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

pub(super) fn dot<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn mat3_vec<S: Scalar>(m: &[[S; 3]; 3], v: &[S; 3]) -> [S; 3] {
    core::array::from_fn(|i| dot(&m[i], v))
}

pub(super) fn mat34_vec<S: Scalar>(m: &[[S; 4]; 3], v: &[S; 4]) -> [S; 3] {
    core::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] + m[i][3] * v[3])
}

pub(super) fn det3<S: Scalar>(g: &[[S; 3]; 3]) -> S {
    g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1]) - g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0])
        + g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0])
}
