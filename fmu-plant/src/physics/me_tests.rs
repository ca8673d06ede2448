//! Tests of the scalar abstraction ([`Dual`]), the Model Exchange right-hand side
//! ([`me_derivatives`]), its exact directional derivatives ([`me_jvp`]) and the event
//! indicators of the latched sign. The measured values quoted in the comments are from
//! `cargo test -p fmu-plant --release` on x86_64.

use super::tests::{Rng, canon, outputs_vec};
use super::*;

/// The presets the derivative tests run on, and a faulty actuator (dead zone, low rate
/// limit, partial effectiveness, a stuck gimbal) so that every branch of `applied_rates` is
/// differentiated.
fn parameter_sets() -> [Params; 4] {
    let faulty = Params {
        dead_zone: 0.05,
        rate_max: 0.8,
        effectiveness: [1.0, 0.6, 0.3, 1.0],
        stuck: [false, false, false, true],
        ..Params::preset_b().case2()
    };
    [Params::preset_a(), Params::preset_b(), Params::preset_a().case2(), faulty]
}

/// A value uniform in `[lo, hi)` at least `gap` away from every point of `kinks`.
fn away(rng: &mut Rng, lo: f64, hi: f64, kinks: &[f64], gap: f64) -> f64 {
    loop {
        let v = rng.uniform(lo, hi);
        if kinks.iter().all(|k| (v - k).abs() > gap) {
            return v;
        }
    }
}

/// A random point `(t, x, u, sgn)` at least `gap` away from every kink of the model: rates not
/// within `gap` of 0 (`v |v|`), commands not within `gap` of the dead zone's edges `±d` nor of
/// the rate limit's `±(rate_max + d)`, `|E31| < 0.95` (away from the Euler angles'
/// singularity and clamp). `|q|` is within 1e-2 of 1. The sign is `sign0(nu2)` or a random
/// value of `{-1, 0, 1}`: it is a constant, so it does not matter for the derivatives.
fn point(rng: &mut Rng, p: &Params, gap: f64) -> (f64, [f64; NX], Inputs, [f64; 3]) {
    let mut x = [0.0; NX];
    loop {
        let q: [f64; 4] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n < 0.1 {
            continue;
        }
        let scale = rng.uniform(0.99, 1.01) / n;
        for k in 0..4 {
            x[I_QUAT + k] = q[k] * scale;
        }
        if rotation(&[x[I_QUAT], x[I_QUAT + 1], x[I_QUAT + 2], x[I_QUAT + 3]])[2][0].abs() < 0.95 {
            break;
        }
    }
    for k in 0..3 {
        x[I_POS + k] = rng.uniform(-20.0, 20.0);
        x[I_NU1 + k] = away(rng, -2.0, 2.0, &[0.0], gap);
        x[I_NU2 + k] = away(rng, -1.0, 1.0, &[0.0], gap);
    }
    for k in 0..4 {
        x[I_DELTA + k] = rng.uniform(-4.0, 4.0);
    }
    let (d, r) = (p.dead_zone.abs(), p.rate_max.abs());
    let kinks = [-d, d, -(r + d), r + d];
    let u = Inputs {
        delta_dot_cmd: core::array::from_fn(|_| away(rng, -2.0, 2.0, &kinks, gap)),
        tau_u: rng.uniform(-10.0, 10.0),
        d_ext: core::array::from_fn(|_| rng.uniform(-2.0, 2.0)),
    };
    let sgn = if rng.uniform(0.0, 1.0) < 0.5 {
        latch_sign(&x)
    } else {
        core::array::from_fn(|_| rng.uniform(-1.5, 1.5).round())
    };
    (rng.uniform(0.0, 60.0), x, u, sgn)
}

/// The 25 independent variables: the 17 states, then the inputs `delta_dot_cmd[1..4]`,
/// `tau_u`, `d_ext[1..3]`.
const NZ: usize = NX + 8;

fn get(x: &[f64; NX], u: &Inputs, j: usize) -> f64 {
    match j {
        _ if j < NX => x[j],
        _ if j < NX + 4 => u.delta_dot_cmd[j - NX],
        _ if j == NX + 4 => u.tau_u,
        _ => u.d_ext[j - NX - 5],
    }
}

fn set(x: &mut [f64; NX], u: &mut Inputs, j: usize, v: f64) {
    match j {
        _ if j < NX => x[j] = v,
        _ if j < NX + 4 => u.delta_dot_cmd[j - NX] = v,
        _ if j == NX + 4 => u.tau_u = v,
        _ => u.d_ext[j - NX - 5] = v,
    }
}

/// The unit direction of variable `j`, as `(dx, du)`.
fn unit(j: usize) -> ([f64; NX], Inputs) {
    let (mut dx, mut du) = ([0.0; NX], Inputs::default());
    set(&mut dx, &mut du, j, 1.0);
    (dx, du)
}

fn inf_norm(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, v| if v.is_nan() { f64::NAN } else { m.max(v.abs()) })
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    inf_norm(&d)
}

// ---------------------------------------------------------------------------------------
// Dual numbers
// ---------------------------------------------------------------------------------------

/// Every elementary rule of `Dual` against the closed-form derivative, and its real part
/// against the `f64` operation bitwise (the real part of a `Dual` evaluation is the `f64`
/// path's). Tolerance 4 ulp of the derivative: each rule is a couple of roundings.
#[test]
fn dual_rules_are_exact() {
    let mut rng = Rng(0xd0a1);
    let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-300);
    for _ in 0..10_000 {
        let (a, b) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        let (da, db) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let (x, y) = (Dual::new(a, da), Dual::new(b, db));
        assert_eq!((x * y).re.to_bits(), (a * b).to_bits());
        assert!(close((x * y).eps, a * db + da * b));
        assert_eq!((x / y).re.to_bits(), (a / b).to_bits());
        // the numerator may cancel: a few ulps of its terms
        let div_err = ((x / y).eps - (da * b - a * db) / (b * b)).abs();
        assert!(div_err <= 8.0 * f64::EPSILON * (da.abs() + (a / b * db).abs()) / b.abs());
        assert_eq!((x + y).eps, da + db);
        assert_eq!((x - y).eps, da - db);
        assert_eq!((-x).eps, -da);
        let (s, c) = x.sincos();
        assert_eq!((s.re.to_bits(), c.re.to_bits()), (libm::sin(a).to_bits(), libm::cos(a).to_bits()));
        assert_eq!(s, x.sin());
        assert_eq!(c, x.cos());
        assert!(close(s.eps, da * libm::cos(a)) && close(c.eps, -da * libm::sin(a)));
        let r = Dual::new(a.abs(), da).sqrt();
        assert_eq!(r.re.to_bits(), a.abs().sqrt().to_bits());
        assert!(close(r.eps, da / (2.0 * a.abs().sqrt())));
        let t = x.atan2(y);
        assert_eq!(t.re.to_bits(), libm::atan2(a, b).to_bits());
        assert!(
            (t.eps - (b * da - a * db) / (a * a + b * b)).abs()
                <= 8.0 * f64::EPSILON * (da.abs() + db.abs()) / (a.abs() + b.abs())
        );
        let z = Dual::new(a / 3.0, da).asin();
        assert_eq!(z.re.to_bits(), libm::asin(a / 3.0).to_bits());
        assert!(close(z.eps, da / (1.0 - (a / 3.0) * (a / 3.0)).sqrt()));
        assert_eq!(x.abs().eps, if a < 0.0 { -da } else { da });
        let sum: Dual = [x, y, x].into_iter().sum();
        assert_eq!(sum.re.to_bits(), [a, b, a].into_iter().sum::<f64>().to_bits());
    }
}

/// The conventions at the kinks (module documentation of `dual.rs`): `abs` by the sign bit,
/// the dead zone's edge inside the band, the rate limit's edge passed through, a zero tangent
/// stays zero where the slope is infinite.
#[test]
fn dual_kink_conventions() {
    let one = |v: f64| Dual::new(v, 1.0);
    assert_eq!(one(0.0).abs().eps, 1.0);
    assert_eq!(one(-0.0).abs().eps, -1.0);
    // v |v| has slope 0 at 0 from either side of the sign bit
    for v in [0.0, -0.0] {
        let w = one(v) * one(v).abs();
        assert_eq!(w.eps, 0.0);
    }
    let dz = |c: f64| apply_dead_zone(0.1, &[one(c); 4])[0];
    assert_eq!((dz(0.1).re, dz(0.1).eps), (0.0, 0.0));
    assert_eq!((dz(-0.1).re, dz(-0.1).eps), (-0.0, 0.0));
    assert_eq!(dz(0.1000001).eps, 1.0);
    assert_eq!(dz(-0.3).eps, 1.0);
    let cl = |c: f64| clamp_rates(2.0, &[one(c); 4])[0];
    assert_eq!((cl(2.0).re, cl(2.0).eps), (2.0, 1.0));
    assert_eq!((cl(-2.0).re, cl(-2.0).eps), (-2.0, 1.0));
    assert_eq!((cl(2.5).re, cl(2.5).eps), (2.0, 0.0));
    assert!(clamp_rates(f64::NAN, &[one(0.5); 4])[0].re.is_nan());
    let p = Params { effectiveness: [0.5; 4], stuck: [false, true, false, false], ..Params::preset_a() };
    let r = applied_rates(&p, &[one(0.3); 4]);
    assert_eq!(r.map(|d| d.eps), [0.5, 0.0, 0.5, 0.5]);
    // zero tangents at infinite slopes
    let zero = |v: f64| Dual::new(v, 0.0);
    assert_eq!(zero(0.0).sqrt(), Dual::new(0.0, 0.0));
    assert_eq!(zero(1.0).asin().eps, 0.0);
    assert_eq!(zero(0.0).atan2(zero(0.0)).eps, 0.0);
    assert!(one(1.0).asin().eps.is_infinite());
}

// ---------------------------------------------------------------------------------------
// The f64 path is unchanged; the Dual evaluation's values are the f64 path's
// ---------------------------------------------------------------------------------------

/// The values of a `Dual` evaluation are the `f64` evaluation's bit for bit (the real part
/// performs the same operations), and `outputs_with_sign` with `sign0(nu2)` is `outputs`; the
/// `Dual` core at the Co-Simulation sign is `derivatives` bitwise. At random points, with
/// random directions, including exact zeros in the state (the mass solve's dense fallback).
#[test]
fn dual_values_are_the_f64_values_bitwise() {
    let mut rng = Rng(0xb175);
    for p in parameter_sets().into_iter().chain([Params::preset_a().without_environment()]) {
        for trial in 0..500 {
            let (t, mut x, u, sgn) = point(&mut rng, &p, 0.0);
            if trial % 10 == 0 {
                x[I_NU1..I_NU2 + 3].copy_from_slice(&[0.0, -0.0, 0.0, 0.0, -0.0, 0.0]);
            }
            let dx: [f64; NX] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let du = Inputs { delta_dot_cmd: [0.3, -0.1, 0.0, 1.0], tau_u: 0.5, d_ext: [1.0, 0.0, -2.0] };
            let jvp = me_jvp(&p, t, &x, &u, &sgn, &dx, &du);
            assert_eq!(canon(&jvp.value.derivatives), canon(&me_derivatives(&p, t, &x, &u, &sgn)));
            let o = outputs_with_sign(&p, t, &x, &u, &sgn);
            assert_eq!(canon(&outputs_vec(&jvp.value.outputs)), canon(&outputs_vec(&o)));
            let cs = rate_signs(&x);
            assert_eq!(
                canon(&outputs_vec(&outputs_with_sign(&p, t, &x, &u, &cs))),
                canon(&outputs_vec(&outputs(&p, t, &x, &u)))
            );
            // the Dual core (no quaternion stabilisation) at the Co-Simulation sign
            let sc = StepConst::with(
                &p,
                &Dual::array(&u.delta_dot_cmd, &du.delta_dot_cmd),
                Dual::new(u.tau_u, du.tau_u),
                Dual::array(&u.d_ext, &du.d_ext),
            );
            let xd = Dual::array(&x, &dx);
            let core = derivatives_with(&p, &sc, &TimeTerms::new(&p, t), &ClusterTerms::new(&p, &sc, &xd), &xd, &cs);
            assert_eq!(canon(&core.map(|d| d.re)), canon(&derivatives(&p, t, &x, &u)));
        }
    }
}

// ---------------------------------------------------------------------------------------
// The Model Exchange right-hand side
// ---------------------------------------------------------------------------------------

/// At unit `|q|` and `sgn = sign0(nu2)`, `me_derivatives` is `derivatives` up to rounding:
/// only `q / |q|` rounds (by <= 1/2 ulp per component and `|q|` by a few ulps), which moves
/// every term by a few relative ulps, amplified at most by the cancellations in the sums of
/// the right-hand side and the mass solve. Bound: 1e-12 times `1 + |derivatives|_inf`
/// (relative for the large components, absolute near zero). Measured max: 2.5e-15.
#[test]
fn me_derivatives_at_unit_norm_are_the_co_simulation_ones() {
    let mut rng = Rng(0x0e1);
    let mut worst = 0.0_f64;
    for p in parameter_sets() {
        for _ in 0..500 {
            let (t, mut x, u, _) = point(&mut rng, &p, 0.0);
            normalise_quaternion(&mut x);
            let sgn = latch_sign(&x);
            let (a, b) = (me_derivatives(&p, t, &x, &u, &sgn), derivatives(&p, t, &x, &u));
            let rel = max_diff(&a, &b) / (1.0 + inf_norm(&b));
            assert!(rel <= 1e-12, "{rel:e} at {x:?}");
            worst = worst.max(rel);
        }
    }
    assert!(worst > 0.0, "q / |q| rounds somewhere, the comparison is not vacuous");
    println!("me_derivatives vs derivatives at unit |q|: worst relative difference {worst:.2e}");
}

/// The norm: along `me_derivatives`, `d|q|^2/dt = 2 q . q' = 2 K_Q (1 - |q|^2) |q|^2` (the
/// kinematic part `1/2 Omega(nu2) q` is orthogonal to `q`), for any `|q|`. The quaternion
/// rows are also the closed form `1/2 Omega(nu2) q + K_Q (1 - |q|^2) q`, computed here
/// independently from the unnormalised `q`.
///
/// Tolerance: `2 q . q'` sums four products of order `|nu2| |q|^2`, whose exact kinematic
/// parts cancel; the rounding left is a few ulps of `|q|^2 (|nu2| + K_Q)` (each component of
/// `q'` is correct to a few ulps of its terms), so 1e-14 times that scale. Measured max:
/// 4.8e-16 (scaled).
#[test]
fn me_quaternion_norm_rate() {
    let mut rng = Rng(0x4e0);
    let p = Params::preset_a().case2();
    let mut worst = 0.0_f64;
    for trial in 0..2000 {
        let (t, mut x, u, sgn) = point(&mut rng, &p, 0.0);
        let s = [1.0, 0.5, 1.3, 1.0 + 1e-9][trial % 4];
        for k in 0..4 {
            x[I_QUAT + k] *= s;
        }
        let q = [x[I_QUAT], x[I_QUAT + 1], x[I_QUAT + 2], x[I_QUAT + 3]];
        let nu2 = [x[I_NU2], x[I_NU2 + 1], x[I_NU2 + 2]];
        let n2: f64 = q.iter().map(|v| v * v).sum();
        let f = me_derivatives(&p, t, &x, &u, &sgn);
        let dq = [f[I_QUAT], f[I_QUAT + 1], f[I_QUAT + 2], f[I_QUAT + 3]];
        let rate: f64 = 2.0 * (0..4).map(|k| q[k] * dq[k]).sum::<f64>();
        let scale = n2 * (norm3(&nu2) + K_Q);
        let err = (rate - 2.0 * K_Q * (1.0 - n2) * n2).abs() / scale;
        assert!(err <= 1e-14, "{err:e} at |q|^2 = {n2}");
        worst = worst.max(err);
        // the closed form from the unnormalised q
        let xi = [q[0], q[1], q[2]];
        let c = cross(&xi, &nu2);
        let pull = K_Q * (1.0 - n2);
        let closed = [
            0.5 * (q[3] * nu2[0] + c[0]) + pull * q[0],
            0.5 * (q[3] * nu2[1] + c[1]) + pull * q[1],
            0.5 * (q[3] * nu2[2] + c[2]) + pull * q[2],
            -0.5 * dot(&xi, &nu2) + pull * q[3],
        ];
        assert!(max_diff(&dq, &closed) <= 1e-14 * scale, "{dq:?} vs {closed:?}");
    }
    println!("d|q|^2/dt along me_derivatives: worst scaled error {worst:.2e}");
}

fn norm3(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The event indicators and the latched sign (docs of `me_event_indicators`).
#[test]
fn event_indicators_and_latch() {
    let p = Params { c_sig: [0.1, 0.0, 0.1], ..Params::preset_a() };
    let mut x = [0.0; NX];
    x[I_QUAT + 3] = 1.0;
    x[I_NU2..I_NU2 + 3].copy_from_slice(&[-0.25, 0.5, 0.0]);
    assert_eq!(latch_sign(&x), [-1.0, 1.0, 0.0]);
    // axis 1: the residual itself; axis 2: c_sig = 0, never crosses; axis 3: at rest
    assert_eq!(me_event_indicators(&p, &x, &latch_sign(&x)), [-0.25, 1.0, -EPS_LEAVE]);
    // leaving rest on axis 3 crosses its indicator, and the new latch is the side it left to
    x[I_NU2 + 2] = -2e-12;
    assert!(me_event_indicators(&p, &x, &[-1.0, 1.0, 0.0])[2] > 0.0);
    assert_eq!(latch_sign(&x)[2], -1.0);
    // a latched sign that no longer matches: the indicator has crossed zero
    assert_eq!(me_event_indicators(&p, &x, &[1.0, 1.0, -1.0]), [-0.25, 1.0, -2e-12]);
    // -0.0 latches to 0 (sign0), exactly as Co-Simulation
    x[I_NU2] = -0.0;
    assert_eq!(latch_sign(&x)[0], 0.0);
    // the latched sign is what multiplies c_sig in the derivatives and the outputs
    let u = Inputs::default();
    let o = outputs_with_sign(&p, 0.0, &x, &u, &[1.0, -1.0, 1.0]);
    assert_eq!(o.d, [0.1, 0.0, 0.1]);
    let a = me_derivatives(&p, 0.0, &x, &u, &[1.0, 1.0, 1.0]);
    let b = me_derivatives(&p, 0.0, &x, &u, &[-1.0, 1.0, 1.0]);
    assert!(a[I_NU2] > b[I_NU2], "a positive sign adds +c_sig to the roll torque");
    assert_eq!(a[..I_NU1], b[..I_NU1]);
}

/// The latch at an event ([`event_sign`]) does not depend on the side of the crossing the
/// master's event state lies on, and an immediate second event keeps it (no chattering); away
/// from a crossing it is `sign0(nu2)`, the latch of before the look-ahead, to the bit.
#[test]
fn event_sign_is_the_side_the_crossing_goes_to() {
    let mut rng = Rng(0x5eed_1a7c);
    for p in parameter_sets() {
        let p = p.case2();
        // away from a crossing (|nu2| >= 1e-3 here): sign0(nu2) whatever the old latch
        for _ in 0..200 {
            let (t, x, u, sgn) = point(&mut rng, &p, 1e-3);
            assert_eq!(event_sign(&p, t, &x, &u, &sgn), latch_sign(&x));
        }
        // at a crossing of each axis: the rate a moment before and after it
        for _ in 0..50 {
            let (t, mut x, u, mut sgn) = point(&mut rng, &p, 1e-3);
            for k in 0..3 {
                x[I_NU2 + k] = 0.0;
                sgn[k] = 1.0;
                let a = me_derivatives(&p, t, &x, &u, &sgn)[I_NU2 + k];
                // the side the crossing goes to with the old sign +1: that of a (there is a
                // crossing only if a < 0; for a > 0 the rate leaves zero on the + side)
                let to = sign0(a);
                assert!(to != 0.0);
                for dt in [1e-12, 1e-10, 0.5 * T_LATCH] {
                    for side in [-1.0, 1.0] {
                        // side -1: the state before the crossing, +1: after it
                        let mut xe = x;
                        xe[I_NU2 + k] = side * dt * a;
                        let new = event_sign(&p, t, &xe, &u, &sgn)[k];
                        assert_eq!(new, to, "axis {k}, {dt} s {}", if side < 0.0 { "before" } else { "after" });
                        // an immediate second event at the same state, with the new latch
                        let mut again = sgn;
                        again[k] = new;
                        assert_eq!(event_sign(&p, t, &xe, &u, &again)[k], new, "chattering on axis {k}");
                    }
                }
                x[I_NU2 + k] = 0.3 * (k as f64 + 1.0);
                sgn[k] = 1.0;
            }
        }
    }
    // at rest (nu2 exactly 0): 0 where the rate does not move (at t = 0 with no command and
    // sin(w_d t) = 0), the side it leaves to where it does
    let p = Params::preset_a().case2();
    let mut x = [0.0; NX];
    x[I_QUAT + 3] = 1.0;
    let u = Inputs::default();
    assert_eq!(me_derivatives(&p, 0.0, &x, &u, &[0.0; 3])[I_NU2..I_NU2 + 3], [0.0; 3]);
    assert_eq!(event_sign(&p, 0.0, &x, &u, &[0.0; 3]), [0.0; 3]);
    let u = Inputs { delta_dot_cmd: [0.05, -0.03, 0.02, -0.01], ..Inputs::default() };
    let a = me_derivatives(&p, 0.0, &x, &u, &[0.0; 3]);
    let leaves = core::array::from_fn(|k| sign0(a[I_NU2 + k]));
    assert!(leaves.iter().all(|s| *s != 0.0));
    assert_eq!(event_sign(&p, 0.0, &x, &u, &[0.0; 3]), leaves);
}

// ---------------------------------------------------------------------------------------
// me_jvp against central finite differences
// ---------------------------------------------------------------------------------------

/// `me_jvp` equals the central difference of `me_derivatives` and of `outputs_with_sign`, per
/// variable (25 columns: 17 states, 8 inputs), at 4 x 80 random points (the three presets
/// and a faulty actuator, see `parameter_sets`), each at least 1e-4 away from every kink
/// (`point`), so no kink lies within the steps of about 1e-6 used here.
///
/// Tolerance. With the step `h = 1e-6 max(1, |z_j|)` (the divisor is the step actually
/// taken, `(z + h) - (z - h)`) the central difference of a row `F_i` errs by the truncation
/// `h^2 / 6 |F_i'''|` plus the rounding of the two evaluations, `~ k eps S / h` with `S` the
/// size of the values (and terms) of `F`, `eps = 2.2e-16` and `k` a few ulps. A row that does
/// not depend on `z_j` has an exactly zero difference (the same operations on the same values)
/// and an exactly zero tangent, so only the dependent rows count. Per column and block (the
/// derivatives, the outputs), with `g` the max-norm of the tangent column and `S` the max-norm
/// of the block's values:
///
/// * truncation: `h^2 / 6 |F'''| <= 1.7e-13 |F'''|`; the model's terms are sines, rotations
///   and polynomials of degree <= 3 in order-1 variables, so `|F'''|` is within a few times
///   `g` or `S`; the bound's `1e-7 g` leaves a factor of > 1e5 on it;
/// * rounding: `2.2e-10 k S` for `h = 1e-6`; `S / g` is large in some columns (`l_earth`,
///   some 600 N m s from `J0`, depends on the roll rate through `Ix = 0.18` only: `S / g`
///   ~ 1e4, so the rounding is ~ 1e-6 `g` there), so the rounding part is bounded absolutely,
///   by `64 eps S / h`, not relative to `g`.
///
/// So `|fd - ad|_inf <= 1e-7 g + 64 eps S / h`. A sign or factor error in any term gives an
/// error of order `g`. Measured over the 8000 columns: the worst `|fd - ad| / g` is 1.9e-7
/// for the derivatives and 1.2e-6 for the outputs (the `l_earth` column of the roll rate
/// above, pure rounding), the worst ratio of the error to the bound 0.056.
#[test]
fn me_jvp_matches_central_differences() {
    let mut rng = Rng(0xfdfd);
    let (mut worst_rel, mut worst_ratio, mut columns) = ([0.0_f64; 2], 0.0_f64, 0);
    let eval = |p: &Params, t, x: &[f64; NX], u: &Inputs, sgn: &[f64; 3]| {
        (me_derivatives(p, t, x, u, sgn).to_vec(), outputs_vec(&outputs_with_sign(p, t, x, u, sgn)))
    };
    for p in parameter_sets() {
        for _ in 0..80 {
            let (t, x, u, sgn) = point(&mut rng, &p, 1e-4);
            let (f0, y0) = eval(&p, t, &x, &u, &sgn);
            for j in 0..NZ {
                let (dx, du) = unit(j);
                let jvp = me_jvp(&p, t, &x, &u, &sgn, &dx, &du);
                let z = get(&x, &u, j);
                let h = 1e-6 * z.abs().max(1.0);
                let (mut xp, mut up, mut xm, mut um) = (x, u, x, u);
                set(&mut xp, &mut up, j, z + h);
                set(&mut xm, &mut um, j, z - h);
                let step = (z + h) - (z - h);
                let (fp, yp) = eval(&p, t, &xp, &up, &sgn);
                let (fm, ym) = eval(&p, t, &xm, &um, &sgn);
                let diff =
                    |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(a, b)| (a - b) / step).collect() };
                let blocks = [
                    (diff(&fp, &fm), jvp.tangent.derivatives.to_vec(), inf_norm(&f0), "derivatives"),
                    (diff(&yp, &ym), outputs_vec(&jvp.tangent.outputs), inf_norm(&y0), "outputs"),
                ];
                for (k, (fd, ad, size, what)) in blocks.iter().enumerate() {
                    let g = inf_norm(ad);
                    let err = max_diff(fd, ad);
                    let bound = 1e-7 * g + 64.0 * f64::EPSILON * size / step;
                    assert!(err <= bound, "{what}, variable {j}: error {err:e} > {bound:e}\n fd {fd:?}\n ad {ad:?}");
                    if g > 0.0 {
                        worst_rel[k] = worst_rel[k].max(err / g);
                    }
                    worst_ratio = worst_ratio.max(err / bound);
                }
                columns += 1;
            }
        }
    }
    assert_eq!(columns, 4 * 80 * NZ);
    println!(
        "me_jvp vs central differences, {columns} columns: worst |fd - ad| / |ad|: derivatives {:.2e}, outputs {:.2e}; \
         worst error / bound {worst_ratio:.2e}",
        worst_rel[0], worst_rel[1]
    );
}

/// Structural zeros are exact: tangents of quantities that do not depend on a variable are
/// exactly 0.0 (not merely small), at random points. `der(eta1) = E(q) nu1` does not depend
/// on `eta1`, `nu2`, `delta` or the inputs; `der(q)` only on `q` and `nu2`; `der(delta)` (the
/// applied rates) on no state; no derivative and no output on the position `eta1`; the
/// outputs `euler` only on `q`, `h_cmg` and `sing_measure` only on `delta`, `delta_dot`
/// only on `delta_dot_cmd`, `d` on nothing (the sign is latched); `der(nu1)` and `der(nu2)`
/// not on `eta1`. A dependence that exists is non-zero in general (checked for a few).
#[test]
fn me_jvp_structural_zeros_are_exact() {
    let mut rng = Rng(0x2e70);
    let pos = I_POS..I_POS + 3;
    let quat = I_QUAT..I_QUAT + 4;
    let nu1 = I_NU1..I_NU1 + 3;
    let nu2 = I_NU2..I_NU2 + 3;
    let delta = I_DELTA..I_DELTA + 4;
    let inputs = NX..NZ;
    let cmd = NX..NX + 4;
    for p in parameter_sets() {
        for _ in 0..50 {
            let (t, x, u, sgn) = point(&mut rng, &p, 1e-4);
            for j in 0..NZ {
                let (dx, du) = unit(j);
                let tg = me_jvp(&p, t, &x, &u, &sgn, &dx, &du).tangent;
                let d = &tg.derivatives;
                let o = &tg.outputs;
                let zero = |v: &[f64]| v.iter().all(|&e| e == 0.0);
                if !(quat.contains(&j) || nu1.contains(&j)) {
                    assert!(zero(&d[pos.clone()]), "der(eta1) on variable {j}: {d:?}");
                }
                if !(quat.contains(&j) || nu2.contains(&j)) {
                    assert!(zero(&d[quat.clone()]), "der(q) on variable {j}");
                }
                if j < NX {
                    assert!(zero(&d[delta.clone()]), "der(delta) on state {j}");
                }
                if pos.contains(&j) {
                    assert!(zero(d) && zero(&outputs_vec(o)), "anything on the position");
                }
                if !quat.contains(&j) {
                    assert!(zero(&o.euler), "euler on variable {j}");
                }
                if !delta.contains(&j) {
                    assert!(zero(&o.h_cmg) && o.sing_measure == 0.0, "h_cmg on variable {j}");
                }
                if !cmd.contains(&j) {
                    assert!(zero(&o.delta_dot), "delta_dot on variable {j}");
                }
                if !(cmd.contains(&j) || delta.contains(&j)) {
                    assert!(zero(&o.tau_cmg), "tau_cmg on variable {j}");
                }
                assert!(zero(&o.d), "d on variable {j}");
                // dependences that exist
                if nu1.contains(&j) {
                    assert!(!zero(&d[pos.clone()]) && !zero(&d[nu1.clone()]));
                }
                if inputs.contains(&j) && j >= NX + 5 {
                    assert!(!zero(&d[nu2.clone()]), "d_ext moves der(nu2)");
                }
            }
        }
    }
}
