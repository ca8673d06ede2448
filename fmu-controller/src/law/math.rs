//! Scalar and quaternion helpers of the control law.
//!
//! Every transcendental function comes from `libm` (bit-identical across
//! platforms); only `sqrt`/`abs` come from `std`, which IEEE 754 already makes
//! exact.

use nalgebra::{Matrix3, Vector3};

/// Standard sign function with `sgn(0) = 0` (unlike `f64::signum`, which gives
/// `signum(0.0) = 1.0`). NaN maps to 0.
#[inline]
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Largest `|a ln x|` for which [`abs_pow_from_ln`] uses `exp(a ln x)`: `exp` of it is a normal
/// number (`e^-700 ~ 1e-304`), so neither path overflows nor goes subnormal where the
/// other does not, and the error bound of [`abs_pow_from_ln`] (proportional to `|a ln x|`) stays
/// the one tested.
const EXP_LN_MAX: f64 = 700.0;

/// `ln x` for [`abs_pow_from_ln`], or `None` where the powers fall back to `libm::pow`: `x`
/// not a positive, normal, finite number (0, subnormal, Inf, NaN keep exactly `pow`'s
/// results).
#[inline]
fn ln_for_pow(x: f64) -> Option<f64> {
    if (f64::MIN_POSITIVE..f64::INFINITY).contains(&x) { Some(libm::log(x)) } else { None }
}

/// `x^a` (`x > 0`) from `ln_x = ln x` ([`ln_for_pow`]): `exp(a ln x)` for the exponents of
/// the law's powers, `0 < a < 2`, `a != 1` (the observer's `alpha_1` in (0.5, 1) and
/// `beta_1 = 1/alpha_1`, the reaching law's and compensator's `c`, in (0, 1) for the
/// proof), while `|a ln x| <= EXP_LN_MAX`; `libm::pow` otherwise (`a = 1` gives `x`
/// exactly, as `pow` does). `libm::log` + `libm::exp` cost about half of `libm::pow` (40 %
/// of the closed loop's instructions went to `pow`), and one `ln` serves several exponents
/// of the same `x`.
///
/// Not `pow`'s bits: `pow` carries `ln x` in extra precision, here `ln x` is rounded
/// (`log`: < 1 ulp) and so is `a ln x`, an absolute error of up to `1.5 |a ln x| 2^-52`
/// in the exponent, i.e. a relative error of that size in the result, plus `exp`'s
/// (< 1 ulp): within `2 + 3 |a ln x|` ulp of `pow` (test `sig_and_double_matches_pow`). For
/// `1e-12 <= x <= 1` (`|a ln x| < 56`) the bound is 170 ulp, measured at most 50 (relative
/// 1e-14); the closed loop moves by rounding level (docs/PERFORMANCE.md).
#[inline]
fn abs_pow_from_ln(x: f64, ln_x: f64, a: f64) -> f64 {
    let y = a * ln_x;
    if a > 0.0 && a < 2.0 && a != 1.0 && y.abs() <= EXP_LN_MAX { libm::exp(y) } else { libm::pow(x, a) }
}

/// `x^a` for `x >= 0` (or non-finite): [`abs_pow_from_ln`] where it applies, `libm::pow`
/// elsewhere.
#[inline]
fn abs_pow(x: f64, a: f64) -> f64 {
    match ln_for_pow(x) {
        Some(l) => abs_pow_from_ln(x, l, a),
        None => libm::pow(x, a),
    }
}

/// `sig^a(x) = sign(x) |x|^a` ([`abs_pow`]). Defined as 0 at `x = 0` for every exponent,
/// so `0^a` with `a <= 0` never yields Inf/NaN.
#[inline]
pub fn sig(x: f64, a: f64) -> f64 {
    if x == 0.0 { 0.0 } else { sgn(x) * abs_pow(x.abs(), a) }
}

/// `[sig^a(x), sig^(2a-1)(x)]` for each exponent `a` of `exps`, with one `ln|x|` for all of
/// them ([`abs_pow_from_ln`]) and no power for `2a - 1`: the pairs of exponents the
/// observer (22) uses (`alpha_2 = 2 alpha_1 - 1`, `beta_2 = 2 beta_1 - 1`, both from one
/// `ln|e|`): `|x|^(2a-1) = |x|^a (|x|^a / |x|)`, two more roundings than the power
/// `|x|^a` itself (a division and a product), and twice its relative error.
/// For `a` in (0.5, 2) (the observer's `alpha_1` in (0.5, 1) and `beta_1 = 1/alpha_1`) no
/// intermediate overflows or underflows where the result does not: `|x|^a / |x| =
/// |x|^(a-1)` with `|a - 1| < 1` stays within the range of `x` and `1`, and `|x|^a` only
/// overflows (underflows) where `|x|^(2a-1)` does too for `a > 1` (for `a < 1` it lies
/// between `|x|` and `1`). `x = 0` gives `[0, 0]` like [`sig`]; non-finite or subnormal `x`,
/// a subnormal `|x|^a` and other exponents fall back to `pow` for both powers.
#[inline]
pub fn sig_and_double<const N: usize>(x: f64, exps: [f64; N]) -> [[f64; 2]; N] {
    if x == 0.0 {
        return [[0.0, 0.0]; N];
    }
    let ax = x.abs();
    let s = sgn(x);
    let ln_x = ln_for_pow(ax);
    exps.map(|a| {
        let Some(l) = ln_x.filter(|_| a > 0.5 && a < 2.0) else {
            return [sig(x, a), sig(x, 2.0 * a - 1.0)];
        };
        let pa = abs_pow_from_ln(ax, l, a);
        if pa < f64::MIN_POSITIVE {
            // a subnormal x^a: too few bits for the identity
            return [s * pa, sig(x, 2.0 * a - 1.0)];
        }
        [s * pa, s * (pa * (pa / ax))]
    })
}

/// The observer's bounded switching function (23) with the signs docs/MODEL.md §2.5 fixes
/// (`l1, l2 > 0`):
/// `sgmf(x) = 2 (1/(1 + exp(-l1 x)) - 1/2)` for `|x| <= l2`, `sign(x)` otherwise.
///
/// Uses the identity `2 (1/(1 + e^{-z}) - 1/2) = tanh(z/2)`, which is the same
/// function without the cancellation of `1/(1+e^{-z}) - 1/2` near 0.
#[inline]
pub fn sgmf(x: f64, l1: f64, l2: f64) -> f64 {
    if x.abs() <= l2 { libm::tanh(0.5 * l1 * x) } else { sgn(x) }
}

#[inline]
pub(crate) fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

#[inline]
pub(crate) fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// Elementwise map of a 3-vector.
#[inline]
pub(crate) fn map3(v: &Vector3<f64>, f: impl Fn(f64) -> f64) -> Vector3<f64> {
    Vector3::new(f(v[0]), f(v[1]), f(v[2]))
}

#[inline]
pub(crate) fn all_finite<const N: usize>(a: &[f64; N]) -> bool {
    a.iter().all(|x| x.is_finite())
}

/// Hamilton product `p (x) q`, quaternions scalar LAST: `[x, y, z, w]`.
pub fn quat_mul(p: &[f64; 4], q: &[f64; 4]) -> [f64; 4] {
    let (pv, ps) = (Vector3::new(p[0], p[1], p[2]), p[3]);
    let (qv, qs) = (Vector3::new(q[0], q[1], q[2]), q[3]);
    let v = qv * ps + pv * qs + pv.cross(&qv);
    [v[0], v[1], v[2], ps * qs - pv.dot(&qv)]
}

/// Conjugate `q* = [-xi, eta]`.
#[inline]
pub fn quat_conj(q: &[f64; 4]) -> [f64; 4] {
    [-q[0], -q[1], -q[2], q[3]]
}

/// `q / ||q||`, or `fallback` when `||q||` is not a positive finite number
/// larger than 1e-12 (a zero or garbage quaternion carries no attitude).
pub fn quat_normalize_or(q: &[f64; 4], fallback: [f64; 4]) -> [f64; 4] {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if n.is_finite() && n > 1e-12 { [q[0] / n, q[1] / n, q[2] / n, q[3] / n] } else { fallback }
}

/// Rotation matrix E(q) of (7) (body -> earth for the vehicle attitude; for
/// `q_e = q_d* (x) q` it maps body to desired frame).
pub fn rotation_matrix(q: &[f64; 4]) -> Matrix3<f64> {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// Quaternion kinematics (4)/(16)/(17): `q' = 1/2 q (x) [w, 0]`, i.e.
/// `xi' = 1/2 (eta I + xi^x) w`, `eta' = -1/2 xi^T w` (body-frame rate `w`).
pub fn quat_rate(q: &[f64; 4], w: &[f64; 3]) -> [f64; 4] {
    let d = quat_mul(q, &[w[0], w[1], w[2], 0.0]);
    [0.5 * d[0], 0.5 * d[1], 0.5 * d[2], 0.5 * d[3]]
}
