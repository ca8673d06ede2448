//! The quantities the paper plots ([`outputs()`], docs/MODEL.md §1.9).

use super::*;

/// The quantities the paper plots, see [`outputs()`]. Generic over the scalar for the
/// derivatives of the outputs ([`me_jvp`]); `Outputs` is `Outputs<f64>`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs<S = f64> {
    /// Euler angles `[phi, theta, psi]` from (11): `phi = atan2(E32, E33)`,
    /// `theta = -asin(clamp(E31, -1, 1))`, `psi = atan2(E21, E11)`.
    pub euler: [S; 3],
    /// CMG cluster angular momentum `H(delta)` (12), body frame, N m s.
    pub h_cmg: [S; 3],
    /// Torque the cluster exerts on the vehicle, `-J0 C(delta) delta_dot`, body frame, N m
    /// (the gyroscopic part `-nu2 x H` is not included).
    pub tau_cmg: [S; 3],
    /// The gimbal rates actually applied, rad/s: [`applied_rates`] of the command.
    pub delta_dot: [S; 4],
    /// The disturbance `d(t)` (without `d_ext`), N m.
    pub d: [S; 3],
    /// The singular measure `det(C C^T)` (dimensionless; 0 at a singular configuration).
    pub sing_measure: S,
    /// Total angular momentum of vehicle plus cluster in the earth frame,
    /// `E(q) (I(t) nu2 + H(delta))`, N m s (rigid-body inertia only, no added mass).
    pub l_earth: [S; 3],
}

impl<S: Copy> Outputs<S> {
    /// `f` applied to every value.
    pub(super) fn map<T>(&self, f: impl Fn(S) -> T) -> Outputs<T> {
        Outputs {
            euler: self.euler.map(&f),
            h_cmg: self.h_cmg.map(&f),
            tau_cmg: self.tau_cmg.map(&f),
            delta_dot: self.delta_dot.map(&f),
            d: self.d.map(&f),
            sing_measure: f(self.sing_measure),
            l_earth: self.l_earth.map(&f),
        }
    }
}

/// The plotted quantities at time `t` for state `x` and inputs `u` (see [`Outputs`]), with
/// the disturbance's sign `sign0(nu2)` at `x`.
pub fn outputs(p: &Params, t: f64, x: &[f64; NX], u: &Inputs) -> Outputs {
    outputs_with_sign(p, t, x, u, &rate_signs(x))
}

/// [`outputs()`] with the disturbance's sign given (`d = c_sig .* sgn + a_d .* sin(w_d t)`):
/// the Model Exchange outputs with the latched sign ([`latch_sign`]). Bit for bit [`outputs()`]
/// when `sgn` is `sign0(nu2)`.
pub fn outputs_with_sign(p: &Params, t: f64, x: &[f64; NX], u: &Inputs, sgn: &[f64; 3]) -> Outputs {
    outputs_with(p, t, &StepConst::new(p, u), x, sgn)
}

/// [`outputs_with_sign`] for the held inputs in `sc`, generic over the scalar of the state and
/// the inputs (parameters, time and `sgn` are constants).
pub(super) fn outputs_with<S: Scalar>(
    p: &Params,
    t: f64,
    sc: &StepConst<S>,
    x: &[S; NX],
    sgn: &[f64; 3],
) -> Outputs<S> {
    let q = [x[I_QUAT], x[I_QUAT + 1], x[I_QUAT + 2], x[I_QUAT + 3]];
    let nu2 = [x[I_NU2], x[I_NU2 + 1], x[I_NU2 + 2]];
    let delta = delta_of(x);
    let e = rotation(&q);
    let euler = euler_from_rotation(&e);
    // cmg_momentum and cmg_jacobian, sharing their sines and cosines.
    let (sb, cb) = (sc.sb, sc.cb);
    let (s, c) = sincos4(&delta);
    let h_cmg = momentum_from(cb, sb, p.j0, &s, &c);
    let c = jacobian_from(cb, sb, &s, &c);
    let delta_dot = sc.ddelta;
    let c_dd = mat34_vec(&c, &delta_dot);
    let tau_cmg = c_dd.map(|v| S::c(-p.j0) * v);
    // disturbance and inertia, sharing equal sines.
    let (s_i, s_d, _) = time_trig(p, t, false);
    let d: [f64; 3] = core::array::from_fn(|k| p.c_sig[k] * sgn[k] + p.a_d[k] * s_d[k]);
    let i_0 = [p.ix, p.iy, p.iz];
    let i_t: [f64; 3] = core::array::from_fn(|k| i_0[k] + p.a_i[k] * s_i[k]);
    let l_body: [S; 3] = core::array::from_fn(|k| S::c(i_t[k]) * nu2[k] + h_cmg[k]);
    Outputs {
        euler,
        h_cmg,
        tau_cmg,
        delta_dot,
        d: d.map(S::c),
        sing_measure: singular_measure(&c),
        l_earth: mat3_vec(&e, &l_body),
    }
}
