//! The geometry of the pyramid CMG cluster (docs/MODEL.md §1.6): its momentum `H(delta)`
//! (12), the Jacobian `C(delta)` (14) and the singular measure.

use super::*;

/// Total angular momentum of the pyramid cluster (12), body frame:
///
/// ```text
/// H = J0 [ -cb s1 - c2 + cb s3 + c4 ;
///           c1 - cb s2 - c3 + cb s4 ;
///           sb (s1 + s2 + s3 + s4) ]
/// ```
///
/// with `cb = cos beta`, `sb = sin beta`, `si = sin delta_i`, `ci = cos delta_i`.
/// `H(0) = 0` (the four rotors cancel pairwise).
pub fn cmg_momentum<S: Scalar>(beta: f64, j0: f64, delta: &[S; 4]) -> [S; 3] {
    let (sb, cb) = libm::sincos(beta);
    let (s, c) = sincos4(delta);
    momentum_from(cb, sb, j0, &s, &c)
}

/// `libm::sincos` of each gimbal angle, as `(sines, cosines)`. `libm::sincos(x)` is bit for
/// bit `(libm::sin(x), libm::cos(x))` (the same argument reduction and kernels, checked by the
/// test `sincos_is_sin_and_cos_bitwise`) at little more than the cost of one of them.
pub(super) fn sincos4<S: Scalar>(delta: &[S; 4]) -> ([S; 4], [S; 4]) {
    let sc = delta.map(S::sincos);
    (sc.map(|v| v.0), sc.map(|v| v.1))
}

/// (12) from `cb = cos beta`, `sb = sin beta` and the sines `s` and cosines `c` of the gimbal
/// angles: the one place the formula lives ([`cmg_momentum`], the RK4 stages, [`outputs()`]).
///
/// `cb`, `sb` and `j0` are parameters (constants for a [`Dual`] evaluation).
pub(super) fn momentum_from<S: Scalar>(cb: f64, sb: f64, j0: f64, s: &[S; 4], c: &[S; 4]) -> [S; 3] {
    let (cb, sb, j0) = (S::c(cb), S::c(sb), S::c(j0));
    [
        j0 * (-cb * s[0] - c[1] + cb * s[2] + c[3]),
        j0 * (c[0] - cb * s[1] - c[2] + cb * s[3]),
        j0 * (sb * (s[0] + s[1] + s[2] + s[3])),
    ]
}

/// The cluster Jacobian (14), `C(delta) = (dH/ddelta) / J0` (3 x 4, dimensionless):
///
/// ```text
/// C = [ -cb c1    s2      cb c3  -s4    ;
///       -s1     -cb c2    s3      cb c4 ;
///        sb c1   sb c2    sb c3   sb c4 ]
/// ```
///
/// Its columns are the column derivatives of (12), so the paper's (12) and (14) agree.
pub fn cmg_jacobian<S: Scalar>(beta: f64, delta: &[S; 4]) -> [[S; 4]; 3] {
    let (sb, cb) = libm::sincos(beta);
    let (s, c) = sincos4(delta);
    jacobian_from(cb, sb, &s, &c)
}

/// (14) from `cb`, `sb` and the sines and cosines of the gimbal angles (see
/// [`momentum_from`]).
pub(super) fn jacobian_from<S: Scalar>(cb: f64, sb: f64, s: &[S; 4], c: &[S; 4]) -> [[S; 4]; 3] {
    let (cb, sb) = (S::c(cb), S::c(sb));
    [
        [-cb * c[0], s[1], cb * c[2], -s[3]],
        [-s[0], -cb * c[1], s[2], cb * c[3]],
        [sb * c[0], sb * c[1], sb * c[2], sb * c[3]],
    ]
}

/// The singular measure `det(C C^T)` of a 3 x 4 Jacobian (the paper's `det(C^T C)` is
/// identically zero for a 3 x 4 `C`). By Cauchy-Binet it is the sum of the squares of the
/// four 3 x 3 minors of `C`, hence `>= 0`; it is computed here as the determinant of the
/// symmetric 3 x 3 Gram matrix.
pub fn singular_measure<S: Scalar>(c: &[[S; 4]; 3]) -> S {
    let mut g = [[S::c(0.0); 3]; 3];
    for (i, gi) in g.iter_mut().enumerate() {
        for (j, gij) in gi.iter_mut().enumerate() {
            *gij = (0..4).map(|k| c[i][k] * c[j][k]).sum();
        }
    }
    det3(&g)
}
