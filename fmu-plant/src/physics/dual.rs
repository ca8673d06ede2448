//! The scalar type the model's equations are written in ([`Scalar`]): plain `f64` for the
//! simulation, and [`Dual`] numbers for exact directional derivatives by forward-mode
//! automatic differentiation through the same code (docs/MODEL.md §1.11).
//!
//! # Bit identity of the `f64` instantiation
//!
//! Every method of `impl Scalar for f64` is exactly the operation the model performed before
//! it was made generic: `+ - * /` and negation are the IEEE operations, [`Scalar::c`] and
//! [`Scalar::re`] are the identity, `sin`, `cos`, `sincos`, `atan2` and `asin` are the `libm`
//! functions, `sqrt` and `abs` the exact `f64` ones, `sum` is `Iterator::sum` of `f64`. The
//! generic functions keep the order of every operation of the former `f64` code (constants
//! are lifted with [`Scalar::c`] in place, `S::c(a) * x` where the code had `a * x`), so their
//! `f64` monomorphisation performs the same floating-point operations in the same order and
//! gives the same bits, at the same cost (all methods are `#[inline]` identities or direct
//! calls; no allocation, no dynamic dispatch).
//!
//! # Derivative conventions of [`Dual`]
//!
//! `Dual { re, eps }` is `re + eps ε` with `ε² = 0`: one tangent direction. The real part of
//! every operation is computed exactly as its `f64` counterpart (so it has the `f64` path's
//! bits), the tangent by the exact derivative rule. Where the model branches on a value
//! (comparisons use the real part, [`Scalar::re`]), the tangent is the derivative of the branch
//! the value computation takes; at a kink that is a one-sided derivative:
//!
//! * `abs` at 0: slope `+1` for `+0.0`, `-1` for `-0.0` (the branch on the sign bit); the
//!   model only uses `v |v|`, whose derivative `2 |v|` is 0 there either way;
//! * the dead zone's edge `|c| = d`: inside the band (slope 0), `apply_dead_zone`;
//! * the rate clamp's edges `c = ±rate_max`: passed through (slope 1), `clamp_nopanic`;
//! * the Euler angles' clamp of `E31` to `[-1, 1]`: passed through at `±1` (where `asin`'s slope
//!   is infinite), constant beyond;
//! * `sign0`: never differentiated; the disturbance's sign is an argument with zero tangent
//!   (see `derivatives_with`).
//!
//! A zero tangent stays zero even where the derivative is infinite (`sqrt` at 0, `asin` at
//! `±1`, `atan2` at the origin): along such a direction the function is constant. Otherwise
//! an infinite slope gives an infinite or NaN tangent.

use core::fmt::Debug;
use core::iter::Sum;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real scalar the model's equations are generic over: `f64` (the simulation, bit for bit the
/// pre-generic code) or [`Dual`] (value and one directional derivative). See the module
/// documentation for the bit-identity argument and the derivative conventions at kinks.
pub trait Scalar:
    Copy
    + Debug
    + Default
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Sum
{
    /// The constant `v` (zero tangent).
    fn c(v: f64) -> Self;
    /// The real part (the value; `self` for `f64`). Branches compare it.
    fn re(self) -> f64;
    /// `libm::sin`.
    fn sin(self) -> Self;
    /// `libm::cos`.
    fn cos(self) -> Self;
    /// `libm::sincos`: `(sin, cos)`, bit for bit `(libm::sin, libm::cos)`.
    fn sincos(self) -> (Self, Self);
    /// `f64::sqrt` (IEEE exact).
    fn sqrt(self) -> Self;
    /// `f64::abs`.
    fn abs(self) -> Self;
    /// `libm::atan2(self, x)`, the angle of the point `(x, self)`.
    fn atan2(self, x: Self) -> Self;
    /// `libm::asin`.
    fn asin(self) -> Self;
    /// A linear map `A` applied to `v`, given by its `f64` evaluation: `value` maps the real
    /// parts (for `f64`: `value(v)`, nothing else) and `tangent` maps the tangents (`A` is
    /// linear, so the tangent of `A v` is `A` of the tangent). `value` and `tangent` must be
    /// the same linear map; they may differ in how they round (the mass-matrix solve keeps
    /// the bit-exact dense-LU fallback for values only).
    fn linear<const N: usize>(
        v: &[Self; N],
        value: impl FnOnce(&[f64; N]) -> [f64; N],
        tangent: impl FnOnce(&[f64; N]) -> [f64; N],
    ) -> [Self; N];
}

impl Scalar for f64 {
    #[inline(always)]
    fn c(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sin(self) -> Self {
        libm::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        libm::cos(self)
    }
    #[inline(always)]
    fn sincos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        libm::atan2(self, x)
    }
    #[inline(always)]
    fn asin(self) -> Self {
        libm::asin(self)
    }
    #[inline(always)]
    fn linear<const N: usize>(
        v: &[Self; N],
        value: impl FnOnce(&[f64; N]) -> [f64; N],
        _tangent: impl FnOnce(&[f64; N]) -> [f64; N],
    ) -> [Self; N] {
        value(v)
    }
}

/// A dual number `re + eps ε` (`ε² = 0`): a value and its derivative along one direction.
/// See the module documentation for the conventions at kinks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual {
    /// The value, bit for bit the `f64` evaluation's.
    pub re: f64,
    /// The directional derivative (tangent).
    pub eps: f64,
}

impl Dual {
    /// `re + eps ε`.
    pub const fn new(re: f64, eps: f64) -> Self {
        Dual { re, eps }
    }

    /// The array of duals with values `re` and tangents `eps`.
    pub fn array<const N: usize>(re: &[f64; N], eps: &[f64; N]) -> [Dual; N] {
        core::array::from_fn(|k| Dual::new(re[k], eps[k]))
    }
}

/// `eps * slope`, except that a zero tangent stays zero where the slope is infinite or NaN
/// (the function is constant along that direction).
#[inline]
fn chain(eps: f64, slope: f64) -> f64 {
    if eps == 0.0 { 0.0 } else { eps * slope }
}

impl Add for Dual {
    type Output = Dual;
    #[inline]
    fn add(self, b: Dual) -> Dual {
        Dual::new(self.re + b.re, self.eps + b.eps)
    }
}

impl Sub for Dual {
    type Output = Dual;
    #[inline]
    fn sub(self, b: Dual) -> Dual {
        Dual::new(self.re - b.re, self.eps - b.eps)
    }
}

impl Mul for Dual {
    type Output = Dual;
    #[inline]
    fn mul(self, b: Dual) -> Dual {
        Dual::new(self.re * b.re, self.re * b.eps + self.eps * b.re)
    }
}

impl Div for Dual {
    type Output = Dual;
    /// `(a / b)' = (a' - (a / b) b') / b`.
    #[inline]
    fn div(self, b: Dual) -> Dual {
        let q = self.re / b.re;
        Dual::new(q, (self.eps - q * b.eps) / b.re)
    }
}

impl Neg for Dual {
    type Output = Dual;
    #[inline]
    fn neg(self) -> Dual {
        Dual::new(-self.re, -self.eps)
    }
}

impl Sum for Dual {
    /// Left to right from `-0.0` (as `f64`'s `Sum`, so the real part has its bits).
    fn sum<I: Iterator<Item = Dual>>(iter: I) -> Dual {
        iter.fold(Dual::new(-0.0, 0.0), |a, b| a + b)
    }
}

impl Scalar for Dual {
    #[inline]
    fn c(v: f64) -> Self {
        Dual::new(v, 0.0)
    }
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = libm::sincos(self.re);
        Dual::new(s, self.eps * c)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = libm::sincos(self.re);
        Dual::new(c, -self.eps * s)
    }
    #[inline]
    fn sincos(self) -> (Self, Self) {
        let (s, c) = libm::sincos(self.re);
        (Dual::new(s, self.eps * c), Dual::new(c, -self.eps * s))
    }
    /// `sqrt(x)' = x' / (2 sqrt(x))`; a zero tangent stays zero at `x = 0`.
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        Dual::new(r, chain(self.eps, 0.5 / r))
    }
    /// Slope `+1` for a clear sign bit (including `+0.0`), `-1` for a set one (including `-0.0`).
    #[inline]
    fn abs(self) -> Self {
        Dual::new(self.re.abs(), if self.re.is_sign_negative() { -self.eps } else { self.eps })
    }
    /// `atan2(y, x)' = (x y' - y x') / (x^2 + y^2)`; zero tangents give zero at the origin.
    #[inline]
    fn atan2(self, x: Self) -> Self {
        let (y, re) = (self, libm::atan2(self.re, x.re));
        let eps = if y.eps == 0.0 && x.eps == 0.0 {
            0.0
        } else {
            (x.re * y.eps - y.re * x.eps) / (x.re * x.re + y.re * y.re)
        };
        Dual::new(re, eps)
    }
    /// `asin(x)' = x' / sqrt(1 - x^2)`; a zero tangent stays zero at `x = ±1`.
    #[inline]
    fn asin(self) -> Self {
        let x = self.re;
        Dual::new(libm::asin(x), chain(self.eps, 1.0 / (1.0 - x * x).sqrt()))
    }
    #[inline]
    fn linear<const N: usize>(
        v: &[Self; N],
        value: impl FnOnce(&[f64; N]) -> [f64; N],
        tangent: impl FnOnce(&[f64; N]) -> [f64; N],
    ) -> [Self; N] {
        let re = value(&v.map(|d| d.re));
        let eps = tangent(&v.map(|d| d.eps));
        Dual::array(&re, &eps)
    }
}
