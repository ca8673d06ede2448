//! Pyramid cluster of four single-gimbal CMGs: momentum (12), Jacobian (14),
//! the constrained-steering reduction (29)-(33) and the null-motion vector (31).

use nalgebra::{Matrix3, Vector3};

/// `delta = THETA theta` parametrises the constraint surface
/// `d1 - d2 + d3 - d4 = 0` (33); each column is orthogonal to `[1,-1,1,-1]`.
pub const THETA: [[f64; 3]; 4] = [[1.0, 1.0, 0.0], [1.0, 0.0, 1.0], [1.0, -1.0, 0.0], [1.0, 0.0, -1.0]];

/// `det(C THETA)` at `delta = 0`: `16 cos^2(beta) sin(beta) = 16 sqrt(6) / 9`
/// for the standard skew angle.
pub const DET_AT_ZERO: f64 = 4.354_648_431_614_54;

/// `cos(beta)`, `sin(beta)` and the sines and cosines of the four gimbal angles: what
/// [`cmg_momentum`] and [`cmg_jacobian`] both need, computed once (`libm::sincos` gives the
/// same bits as `libm::sin` and `libm::cos`).
#[derive(Clone, Copy, Debug)]
pub struct GimbalTrig {
    cb: f64,
    sb: f64,
    s: [f64; 4],
    c: [f64; 4],
}

impl GimbalTrig {
    pub fn new(beta: f64, delta: &[f64; 4]) -> Self {
        let (sb, cb) = libm::sincos(beta);
        let sc: [(f64, f64); 4] = core::array::from_fn(|i| libm::sincos(delta[i]));
        GimbalTrig { cb, sb, s: sc.map(|v| v.0), c: sc.map(|v| v.1) }
    }

    /// H(delta) of (12), N m s.
    pub fn momentum(&self, j0: f64) -> [f64; 3] {
        let GimbalTrig { cb, sb, s, c } = *self;
        [
            j0 * (-cb * s[0] - c[1] + cb * s[2] + c[3]),
            j0 * (c[0] - cb * s[1] - c[2] + cb * s[3]),
            j0 * (sb * (s[0] + s[1] + s[2] + s[3])),
        ]
    }

    /// C(delta) of (14).
    pub fn jacobian(&self) -> [[f64; 4]; 3] {
        let GimbalTrig { cb, sb, s, c } = *self;
        [
            [-cb * c[0], s[1], cb * c[2], -s[3]],
            [-s[0], -cb * c[1], s[2], cb * c[3]],
            [sb * c[0], sb * c[1], sb * c[2], sb * c[3]],
        ]
    }
}

/// Total angular momentum H(delta) of (12), N m s.
pub fn cmg_momentum(beta: f64, j0: f64, delta: &[f64; 4]) -> [f64; 3] {
    GimbalTrig::new(beta, delta).momentum(j0)
}

/// Jacobian C(delta) of (14), `C = dH/ddelta / J0` (3 x 4, row-major:
/// `c[row][gimbal]`). Every column is a unit vector (the torque direction of
/// one gyro).
pub fn cmg_jacobian(beta: f64, delta: &[f64; 4]) -> [[f64; 4]; 3] {
    GimbalTrig::new(beta, delta).jacobian()
}

/// Column `i` of C as a vector.
#[inline]
pub(crate) fn column(c: &[[f64; 4]; 3], i: usize) -> Vector3<f64> {
    Vector3::new(c[0][i], c[1][i], c[2][i])
}

/// The reduced 3 x 3 Jacobian `C(delta) THETA`, computed numerically (the
/// paper's closed form (30) is half the true value and has a typo).
pub fn reduced_jacobian(c: &[[f64; 4]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|r, k| (0..4).map(|i| c[r][i] * THETA[i][k]).sum())
}

/// `C delta_dot` for a gimbal-rate vector (3-vector, 1/s).
pub fn jacobian_times(c: &[[f64; 4]; 3], d: &[f64; 4]) -> [f64; 3] {
    core::array::from_fn(|r| (0..4).map(|i| c[r][i] * d[i]).sum())
}

/// Null-motion vector (31): the box products of C's columns,
/// `[(c2,c3,c4), -(c3,c4,c1), (c4,c1,c2), -(c1,c2,c3)]`, with
/// `(a,b,c) = a . (b x c)`. These are the signed 3 x 3 minors of C, so
/// `C delta_n = 0` identically (Cramer), and `delta_n = 0` iff rank C < 3.
pub fn null_motion_vector(c: &[[f64; 4]; 3]) -> [f64; 4] {
    let col: [Vector3<f64>; 4] = core::array::from_fn(|i| column(c, i));
    let bx = |a: usize, b: usize, d: usize| col[a].dot(&col[b].cross(&col[d]));
    [bx(1, 2, 3), -bx(2, 3, 0), bx(3, 0, 1), -bx(0, 1, 2)]
}

/// Constraint error `d1 - d2 + d3 - d4` of the constrained steering law.
#[inline]
pub fn constraint_error(delta: &[f64; 4]) -> f64 {
    delta[0] - delta[1] + delta[2] - delta[3]
}
