//! The Model Exchange right-hand side (docs/MODEL.md §1.11): the quaternion-stabilised
//! derivatives [`me_derivatives`], their exact directional derivatives and those of the
//! outputs ([`me_jvp`], forward-mode AD with [`Dual`] numbers through the same code as the
//! `f64` evaluation), and the event indicators of the disturbance's sign and its latch at events
//! ([`me_event_indicators`], [`event_sign`]).
//!
//! In Model Exchange the master's integrator owns the state: the quaternion is never
//! re-normalised here (Co-Simulation's [`rk4_step`] does that after every step), and the sign
//! in `d(t) = c_sig .* sign(nu2) + ...` is a discrete state latched at events, so the
//! right-hand side is smooth between events (no switching inside an integrator step).

use super::*;

/// The quaternion norm stabilisation gain `K_Q`, 1/s, of [`me_derivatives`]: the quaternion
/// rows get `K_Q (1 - |q|^2) q`, so `d|q|^2/dt = 2 K_Q (1 - |q|^2) |q|^2` and a drifted norm
/// returns to 1 at the rate `2 K_Q` (time constant 0.5 s). The term vanishes on the unit
/// sphere, so it does not change the solution; it only removes the drift of the master's
/// integrator. 1/s is slow next to the vehicle's dynamics, so it adds no stiffness an
/// integrator would notice (its eigenvalue is `-2 K_Q`).
pub const K_Q: f64 = 1.0;

/// The threshold, rad/s, of the "leaving rest" indicator of [`me_event_indicators`] for an axis
/// whose latched sign is 0: `|nu2[k]| - EPS_LEAVE`.
pub const EPS_LEAVE: f64 = 1e-12;

/// The Model Exchange right-hand side at time `t`, with the disturbance's latched sign `sgn`
/// (from [`latch_sign`] at the last event; its derivative is 0).
///
/// With `n = |q|` and `x_n` the state with `q` replaced by `q / n`, the core right-hand side
/// (that of [`derivatives`], with the sign `sgn`) is evaluated at `x_n`, so the rotation
/// `E(q)`, the kinematics and the restoring moments see a unit quaternion; then the quaternion
/// rows are replaced by
///
/// ```text
/// q' = n dq_core + K_Q (1 - |q|^2) q  =  1/2 Omega(nu2) q + K_Q (1 - |q|^2) q
/// ```
///
/// (`dq_core = 1/2 Omega(nu2) q / n` is linear in the quaternion). The first term is the exact
/// attitude kinematics, which keep `|q|` (`Omega` is skew); the second pulls a drifted norm
/// back to 1 ([`K_Q`]). At unit `|q|` and `sgn = sign0(nu2)` this equals [`derivatives`] to
/// rounding (`q / n` rounds). The state is never re-normalised.
pub fn me_derivatives(p: &Params, t: f64, x: &[f64; NX], u: &Inputs, sgn: &[f64; 3]) -> [f64; NX] {
    me_rhs(p, &StepConst::new(p, u), &TimeTerms::new(p, t), x, sgn)
}

/// [`me_derivatives`] for the held inputs in `sc` and the time terms `tt`, generic over the
/// scalar of the state and the inputs.
fn me_rhs<S: Scalar>(p: &Params, sc: &StepConst<S>, tt: &TimeTerms, x: &[S; NX], sgn: &[f64; 3]) -> [S; NX] {
    let q: [S; 4] = core::array::from_fn(|k| x[I_QUAT + k]);
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let n = n2.sqrt();
    let mut x_n = *x;
    for k in 0..4 {
        x_n[I_QUAT + k] = q[k] / n;
    }
    let mut dx = derivatives_with(p, sc, tt, &ClusterTerms::new(p, sc, &x_n), &x_n, sgn);
    let pull = S::c(K_Q) * (S::c(1.0) - n2);
    for k in 0..4 {
        dx[I_QUAT + k] = n * dx[I_QUAT + k] + pull * q[k];
    }
    dx
}

/// The Model Exchange quantities at one point: the derivatives of the continuous states and
/// the outputs (as values in [`MeJvp::value`], as derivatives along a direction in
/// [`MeJvp::tangent`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeEval {
    /// [`me_derivatives`] (or its tangent).
    pub derivatives: [f64; NX],
    /// [`outputs_with_sign`] (or its tangent).
    pub outputs: Outputs,
}

/// The result of [`me_jvp`]: the values and their derivatives along one direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeJvp {
    /// The values: [`me_derivatives`] and [`outputs_with_sign`], bit for bit.
    pub value: MeEval,
    /// Their directional derivatives.
    pub tangent: MeEval,
}

/// The Jacobian-vector products of the Model Exchange right-hand side and of the outputs: the
/// values of [`me_derivatives`] and [`outputs_with_sign`] at `(t, x, u)` with the latched sign
/// `sgn`, and their derivatives along the direction `(dx, du)` (`du` is the tangent of the
/// inputs `delta_dot_cmd`, `tau_u`, `d_ext`). Time, parameters and `sgn` have zero tangent.
///
/// One evaluation of the same generic code with [`Dual`] numbers, so the derivatives are exact
/// up to rounding (no finite-difference step), and a quantity that does not depend on a
/// variable has a tangent of exactly zero along it (for finite values; the sign of a zero
/// may be negative). At a kink (the dead zone's or the rate limit's edge, `abs` at 0) the
/// tangent is the one-sided derivative of the branch the value takes (see [`Dual`]'s module).
/// The values are those of the `f64` functions bit for bit.
pub fn me_jvp(p: &Params, t: f64, x: &[f64; NX], u: &Inputs, sgn: &[f64; 3], dx: &[f64; NX], du: &Inputs) -> MeJvp {
    let sc = StepConst::with(
        p,
        &Dual::array(&u.delta_dot_cmd, &du.delta_dot_cmd),
        Dual::new(u.tau_u, du.tau_u),
        Dual::array(&u.d_ext, &du.d_ext),
    );
    let xd = Dual::array(x, dx);
    let f = me_rhs(p, &sc, &TimeTerms::new(p, t), &xd, sgn);
    let y = outputs_with(p, t, &sc, &xd, sgn);
    MeJvp {
        value: MeEval { derivatives: f.map(|d| d.re), outputs: y.map(|d| d.re) },
        tangent: MeEval { derivatives: f.map(|d| d.eps), outputs: y.map(|d| d.eps) },
    }
}

/// The latched disturbance sign at `x`: `sign0(nu2[k])` per axis (`+1` for `nu2[k] > 0`, `-1`
/// for `< 0`, `0` for an exact zero), the sign Co-Simulation uses at every stage. The sign of a
/// state away from any event (instantiation, Co-Simulation steps); at an event the latch is
/// [`event_sign`].
pub fn latch_sign(x: &[f64; NX]) -> [f64; 3] {
    rate_signs(x)
}

/// The look-ahead time, s, of [`event_sign`]: at an event, the new sign of axis `k` is that of
/// `nu2[k] + T_LATCH der(nu2[k])`, the side the rate is on `T_LATCH` later.
///
/// It must be longer than the time between a master's event state and the crossing when that
/// state lies before it (the standard lets a root finder return either side of the crossing
/// within its tolerance: CVODE's bracket is about 1e-13 s here, the bisection masters' of the
/// tests 1e-12 s), and short next to everything else, because it also decides an axis that
/// happens to be within `T_LATCH` of its own crossing at another axis's event (it switches up
/// to `T_LATCH` early; its own crossing then is an event that keeps the sign).
pub const T_LATCH: f64 = 1e-8;

/// The latched signs after an event at `(t, x, u)` with the latch `sgn` the master integrated
/// with up to the event. Per axis `k`, with `w = nu2[k]` and `a = der(nu2[k])` (of
/// [`me_derivatives`] with `sgn`): `sign0(w + T_LATCH a)`, the side `w` is on, or, within
/// `T_LATCH` of a crossing (`|w| < T_LATCH |a|`, `a` towards zero or `w == 0`), the side it is
/// moving to; `sign0(w)` where `c_sig[k] == 0` (the sign is multiplied by 0).
///
/// So the new sign does not depend on the side of the crossing the master's event state lies
/// on: just after the crossing, `w` is on the new side and moves away from zero; just before
/// it, the indicator still on the old side, the look-ahead is on the new side. The same holds
/// for leaving rest: at `w == 0` (the start of a run at rest, or a root finder that landed on
/// the zero) the sign is the side the rate leaves to, and 0 only where the rate does not move
/// (`a == 0`: then the indicator is the "leaving rest" one of [`me_event_indicators`], and its
/// crossing latches the side later).
///
/// No chattering: at an immediate second event (the master's state still before the crossing,
/// or just after it) the rate moves the same way with the new sign, since flipping axis `k`'s
/// sign from `s` to `-s` changes `a` by `-2 s c_sig[k] (M^-1)_kk` with `(M^-1)_kk > 0`: the
/// disturbance pushes along the crossing and never turns it back (there is no sliding mode),
/// so the look-ahead keeps the new sign.
pub fn event_sign(p: &Params, t: f64, x: &[f64; NX], u: &Inputs, sgn: &[f64; 3]) -> [f64; 3] {
    let dx = me_derivatives(p, t, x, u, sgn);
    core::array::from_fn(|k| {
        let w = x[I_NU2 + k];
        if p.c_sig[k] == 0.0 { sign0(w) } else { sign0(w + T_LATCH * dx[I_NU2 + k]) }
    })
}

/// The event indicators of the latched sign `sgn` at state `x`, one per axis `k`:
///
/// * `1.0` (constant, never crosses) where `c_sig[k] == 0.0`: the sign is multiplied by 0 and
///   its switching changes nothing;
/// * `nu2[k]` where `sgn[k] != 0`: it changes sign exactly where `sign(nu2[k])` switches;
/// * `|nu2[k]| - EPS_LEAVE` where `sgn[k] == 0` (the vehicle started exactly at rest on that
///   axis, `sign0(0) = 0`, as in Co-Simulation): it is negative at rest and crosses zero when
///   the rate leaves rest, so the master sees that event too (an indicator that starts at 0,
///   like `nu2[k]` itself would, cannot be located by a root finder). See [`EPS_LEAVE`].
///
/// At an event the new sign is [`event_sign`].
pub fn me_event_indicators(p: &Params, x: &[f64; NX], sgn: &[f64; 3]) -> [f64; 3] {
    core::array::from_fn(|k| {
        let w = x[I_NU2 + k];
        if p.c_sig[k] == 0.0 {
            1.0
        } else if sgn[k] != 0.0 {
            w
        } else {
            w.abs() - EPS_LEAVE
        }
    })
}
