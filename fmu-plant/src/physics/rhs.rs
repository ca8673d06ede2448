//! The right-hand side of the 17-state ODE ([`derivatives`], docs/MODEL.md §1.4-§1.5): the
//! mass matrix, its block LU ([`MassLu`]), and the terms shared between the stages of a step.

use nalgebra::{Matrix6, Vector6};

use super::*;

/// The generalised mass matrix `M(t) = diag(m, m, m, Ix(t), Iy(t), Iz(t)) - A`, with the
/// added-mass matrix `A` of docs/MODEL.md §1.5 (1-based there): `A(1,1) = X_ud`, `A(2,2) = Y_vd`,
/// `A(2,6) = Y_rd`, `A(3,3) = Z_wd`, `A(3,5) = Z_qd`, `A(4,4) = K_pd`, `A(5,3) = M_wd`,
/// `A(5,5) = M_qd`, `A(6,2) = N_vd`, `A(6,6) = N_rd`. Not symmetric in general.
pub fn mass_matrix(p: &Params, t: f64) -> Matrix6<f64> {
    MassEntries::new(p, &inertia(p, t)).matrix()
}

/// The ten structural non-zeros of the mass matrix ([`mass_matrix`]) for the rigid-body
/// inertia diagonal `i = I(t)`; `mRC` is the entry in row R, column C (0-based, state order
/// `u, v, w, p, q, r`). Every other entry is exactly 0 for any parameters.
#[derive(Clone, Copy, Debug)]
pub(super) struct MassEntries {
    pub(super) m00: f64,
    pub(super) m11: f64,
    pub(super) m15: f64,
    pub(super) m51: f64,
    pub(super) m55: f64,
    pub(super) m22: f64,
    pub(super) m24: f64,
    pub(super) m42: f64,
    pub(super) m44: f64,
    pub(super) m33: f64,
}

impl MassEntries {
    pub(super) fn new(p: &Params, i: &[f64; 3]) -> Self {
        MassEntries {
            m00: p.m - p.x_ud,
            m11: p.m - p.y_vd,
            m15: -p.y_rd,
            m51: -p.n_vd,
            m55: i[2] - p.n_rd,
            m22: p.m - p.z_wd,
            m24: -p.z_qd,
            m42: -p.m_wd,
            m44: i[1] - p.m_qd,
            m33: i[0] - p.k_pd,
        }
    }

    pub(super) fn matrix(&self) -> Matrix6<f64> {
        let mut mm = Matrix6::<f64>::zeros();
        mm[(0, 0)] = self.m00;
        mm[(1, 1)] = self.m11;
        mm[(1, 5)] = self.m15;
        mm[(2, 2)] = self.m22;
        mm[(2, 4)] = self.m24;
        mm[(3, 3)] = self.m33;
        mm[(4, 2)] = self.m42;
        mm[(4, 4)] = self.m44;
        mm[(5, 1)] = self.m51;
        mm[(5, 5)] = self.m55;
        mm
    }
}

/// The LU factorisation with partial pivoting of the mass matrix, exploiting its block
/// structure: `u` and `p` alone, `(v, r)` coupled through `Y_rd` / `N_vd`, `(w, q)` coupled
/// through `Z_qd` / `M_wd`.
///
/// [`MassLu::solve_blocks`] performs exactly the floating-point operations that nalgebra's
/// dense `Matrix6::lu()` followed by `solve` performs on the structural non-zeros, in the
/// same order: the same pivot choices (`|m51| > |m11|` swaps rows 1 and 5, `|m42| > |m22|`
/// rows 2 and 4), the multipliers as `entry * (1 / pivot)`, the updates as `y - a * x`, the
/// back substitution by division. It skips the dense algorithm's remaining operations, each
/// of which adds a product with a structural zero. Those are exact no-ops, except that (a)
/// `0 * inf` and `0 * NaN` are NaN and (b) adding a signed zero to a zero can flip its sign.
/// (a) cannot happen when the entries, the multipliers, the right-hand side and the solution
/// are finite and the pivots are normal (so their reciprocals are finite; a non-finite
/// intermediate would make the solution non-finite). Under (b) alone, a value computed both
/// ways agrees or differs only in the sign of a zero, and so does every result of an
/// operation on such values (no divisor is zero): a non-zero solution component agrees.
///
/// So `solve_blocks` checks exactly those conditions and returns `None` otherwise (a zero,
/// singular, non-finite or extreme case), and [`MassLu::solve`] then runs the dense LU: it is
/// bit for bit [`solve6`] of [`MassEntries::matrix`] for every input (NaN results are NaN in
/// both; Rust leaves the sign and payload of a NaN unspecified). The test
/// `block_solve_is_the_dense_lu_bitwise` compares the two.
#[derive(Clone, Copy, Debug)]
pub(super) struct MassLu {
    pub(super) m: MassEntries,
    /// All structural values finite and all pivots normal: the block solve may be tried.
    pub(super) fast: bool,
    /// Rows 1 and 5 swapped (pivot `m51`).
    pub(super) swap_vr: bool,
    pub(super) u11: f64,
    pub(super) u15: f64,
    pub(super) l51: f64,
    pub(super) u55: f64,
    /// Rows 2 and 4 swapped (pivot `m42`).
    pub(super) swap_wq: bool,
    pub(super) u22: f64,
    pub(super) u24: f64,
    pub(super) l42: f64,
    pub(super) u44: f64,
}

impl MassLu {
    pub(super) fn new(m: MassEntries) -> Self {
        // Column 1: nalgebra's `icamax` keeps the first of equal magnitudes, so only a strictly
        // larger |m51| moves the pivot to row 5.
        let swap_vr = m.m51.abs() > m.m11.abs();
        let (u11, u15, below, other) =
            if swap_vr { (m.m51, m.m55, m.m11, m.m15) } else { (m.m11, m.m15, m.m51, m.m55) };
        let l51 = below * (1.0 / u11);
        let u55 = other - u15 * l51;
        let swap_wq = m.m42.abs() > m.m22.abs();
        let (u22, u24, below, other) =
            if swap_wq { (m.m42, m.m44, m.m22, m.m24) } else { (m.m22, m.m24, m.m42, m.m44) };
        let l42 = below * (1.0 / u22);
        let u44 = other - u24 * l42;
        let entries = [m.m00, m.m11, m.m15, m.m51, m.m55, m.m22, m.m24, m.m42, m.m44, m.m33];
        // A normal pivot has a finite reciprocal; a finite multiplier and finite entries make
        // every skipped product with a structural zero an exact zero.
        let fast = entries.iter().all(|v| v.is_finite())
            && [m.m00, u11, u22, m.m33, u44, u55].iter().all(|v| v.is_normal())
            && l51.is_finite()
            && l42.is_finite();
        MassLu { m, fast, swap_vr, u11, u15, l51, u55, swap_wq, u22, u24, l42, u44 }
    }

    /// Solve `M a = f`: bit for bit [`solve6`] (see [`MassLu`]), NaN if `M` is singular.
    pub(super) fn solve(&self, f: &[f64; 6]) -> [f64; 6] {
        match self.solve_blocks(f) {
            Some(a) => a,
            None => solve6(self.m.matrix(), Vector6::from_column_slice(f)),
        }
    }

    /// The block solve, or `None` where it might differ from the dense LU in any bit.
    pub(super) fn solve_blocks(&self, f: &[f64; 6]) -> Option<[f64; 6]> {
        if self.fast && f.iter().all(|v| v.is_finite()) {
            let a = self.substitute(f);
            if a.iter().all(|v| v.is_finite() && *v != 0.0) {
                return Some(a);
            }
        }
        None
    }

    /// Solve `M a = f` for a tangent (a [`Dual`] right-hand side's `eps` parts, see
    /// `derivatives_with`): the same factorisation, by the block substitution whenever the
    /// factors allow it (`fast`), else by the dense LU. A tangent need not have the dense LU's
    /// bits, so a zero or non-finite right-hand side or solution does not fall back.
    pub(super) fn solve_tangent(&self, f: &[f64; 6]) -> [f64; 6] {
        if self.fast { self.substitute(f) } else { solve6(self.m.matrix(), Vector6::from_column_slice(f)) }
    }

    /// The block substitution: the row permutation, then L (unit lower: one multiplier per
    /// block), then U.
    #[inline(always)]
    fn substitute(&self, f: &[f64; 6]) -> [f64; 6] {
        let (b1, b5) = if self.swap_vr { (f[5], f[1]) } else { (f[1], f[5]) };
        let (b2, b4) = if self.swap_wq { (f[4], f[2]) } else { (f[2], f[4]) };
        let b5 = b5 - b1 * self.l51;
        let b4 = b4 - b2 * self.l42;
        let a5 = b5 / self.u55;
        let a4 = b4 / self.u44;
        let a3 = f[3] / self.m.m33;
        let a2 = (b2 - a4 * self.u24) / self.u22;
        let a1 = (b1 - a5 * self.u15) / self.u11;
        let a0 = f[0] / self.m.m00;
        [a0, a1, a2, a3, a4, a5]
    }
}

/// The time derivative of the 17-state vector at time `t` (layout at [`NX`]).
///
/// * `eta1' = E(q) nu1`;
/// * `xi' = 1/2 (eta I + xi^x) nu2`, `eta' = -1/2 xi^T nu2` (4);
/// * `M(t) [nu1'; nu2'] = [f1; f2]` (see [`mass_matrix`]) with
///   `f1 = -m (nu2 x nu1) + [X; Y; Z]` and
///   `f2 = [K; M; N] + d(t) + d_ext - J0 C(delta) delta' - nu2 x (I(t) nu2 + H(delta)) - I'(t) nu2`,
///   solved by LU with partial pivoting on the static 6 x 6 system (a singular `M` gives
///   NaN accelerations instead of a panic; see `MassLu` for the block-structured path,
///   which gives the same bits);
/// * `delta' = applied_rates(delta_dot_cmd)`: dead zone, clamp to `[-rate_max, rate_max]`,
///   effectiveness, stuck gimbals (see [`applied_rates`]).
///
/// Time enters only through `d(t)`, `I(t)` and `I'(t)`; the inputs are held. The sign in
/// `d(t)` is `sign0(nu2)` at `x` (`rate_signs`).
pub fn derivatives(p: &Params, t: f64, x: &[f64; NX], u: &Inputs) -> [f64; NX] {
    let sc = StepConst::new(p, u);
    derivatives_with(p, &sc, &TimeTerms::new(p, t), &ClusterTerms::new(p, &sc, x), x, &rate_signs(x))
}

/// `sign0` of each body rate `nu2[k]` of `x`: the sign the Co-Simulation path multiplies
/// `c_sig` with (in [`derivatives`], every RK4 stage and [`outputs()`]).
pub(super) fn rate_signs(x: &[f64; NX]) -> [f64; 3] {
    core::array::from_fn(|k| sign0(x[I_NU2 + k]))
}

/// What stays constant over a communication step: the sine and cosine of the skew angle,
/// the applied gimbal rates (the inputs are held, see [`applied_rates`]) and the other held
/// inputs, as scalars `S` (a [`Dual`] carries the inputs' tangent).
#[derive(Clone, Copy, Debug)]
pub(super) struct StepConst<S = f64> {
    pub(super) cb: f64,
    pub(super) sb: f64,
    pub(super) ddelta: [S; 4],
    pub(super) tau_u: S,
    pub(super) d_ext: [S; 3],
}

impl StepConst {
    pub(super) fn new(p: &Params, u: &Inputs) -> Self {
        StepConst::with(p, &u.delta_dot_cmd, u.tau_u, u.d_ext)
    }
}

impl<S: Scalar> StepConst<S> {
    /// From the inputs' parts: the gimbal-rate command, the thrust and the external torque.
    pub(super) fn with(p: &Params, delta_dot_cmd: &[S; 4], tau_u: S, d_ext: [S; 3]) -> Self {
        let (sb, cb) = libm::sincos(p.beta);
        StepConst { cb, sb, ddelta: applied_rates(p, delta_dot_cmd), tau_u, d_ext }
    }
}

/// Everything in [`derivatives`] that depends on time alone, evaluated once per distinct
/// stage time: `I(t)`, `I'(t)`, the sinusoidal part `a_d .* sin(w_d t)` of `d(t)` and the
/// factorised mass matrix. The values are bit for bit those of [`inertia`],
/// [`inertia_rate`], [`disturbance`] and [`mass_matrix`].
#[derive(Clone, Copy, Debug)]
pub(super) struct TimeTerms {
    pub(super) i_t: [f64; 3],
    pub(super) di_t: [f64; 3],
    pub(super) d_sin: [f64; 3],
    pub(super) mass: MassLu,
}

impl TimeTerms {
    pub(super) fn new(p: &Params, t: f64) -> Self {
        let (s_i, s_d, c_i) = time_trig(p, t, true);
        let i_0 = [p.ix, p.iy, p.iz];
        let i_t = core::array::from_fn(|k| i_0[k] + p.a_i[k] * s_i[k]);
        let di_t = core::array::from_fn(|k| p.a_i[k] * p.w_i[k] * c_i[k]);
        let d_sin = core::array::from_fn(|k| p.a_d[k] * s_d[k]);
        TimeTerms { i_t, di_t, d_sin, mass: MassLu::new(MassEntries::new(p, &i_t)) }
    }
}

/// `(sin(w_i t), sin(w_d t), cos(w_i t))` elementwise (the cosines only `if with_cos`, else
/// 0). A sine of `w_d t` whose argument has the bits of the corresponding `w_i t` (as in the
/// presets, where `w_d = w_i`) is taken from the inertia's instead of being recomputed.
pub(super) fn time_trig(p: &Params, t: f64, with_cos: bool) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (mut s_i, mut s_d, mut c_i) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for k in 0..3 {
        let arg_i = p.w_i[k] * t;
        (s_i[k], c_i[k]) = if with_cos { libm::sincos(arg_i) } else { (libm::sin(arg_i), 0.0) };
        let arg_d = p.w_d[k] * t;
        s_d[k] = if arg_d.to_bits() == arg_i.to_bits() { s_i[k] } else { libm::sin(arg_d) };
    }
    (s_i, s_d, c_i)
}

/// The cluster terms of [`derivatives`], which depend on the gimbal angles alone: `H(delta)`
/// (12) and `C(delta) delta'` (14), from one `sincos` per gimbal angle.
#[derive(Clone, Copy, Debug)]
pub(super) struct ClusterTerms<S = f64> {
    h: [S; 3],
    c_dd: [S; 3],
}

impl<S: Scalar> ClusterTerms<S> {
    pub(super) fn new(p: &Params, sc: &StepConst<S>, x: &[S; NX]) -> Self {
        let (s, c) = sincos4(&delta_of(x));
        let h = momentum_from(sc.cb, sc.sb, p.j0, &s, &c);
        let c_dd = mat34_vec(&jacobian_from(sc.cb, sc.sb, &s, &c), &sc.ddelta);
        ClusterTerms { h, c_dd }
    }
}

pub(super) fn delta_of<S: Scalar>(x: &[S; NX]) -> [S; 4] {
    [x[I_DELTA], x[I_DELTA + 1], x[I_DELTA + 2], x[I_DELTA + 3]]
}

/// [`derivatives`] with its time terms `tt` (at the stage time) and cluster terms `cl` (for
/// the gimbal angles of `x`) given, and the disturbance's sign `sgn` as an argument (the
/// value that multiplies `c_sig`: `rate_signs(x)` in Co-Simulation, bit for bit the former
/// `sign0(nu2)` inside; a latched discrete state in Model Exchange); the same operations in
/// the same order.
///
/// Generic over the scalar `S` of the state and the held inputs (in `sc`); parameters, time
/// and `sgn` are `f64` constants. `M(t)` depends on time and parameters alone, so a [`Dual`]
/// evaluation solves the right-hand side's real parts with `MassLu::solve` (the `f64` path,
/// including its dense-LU fallback) and its tangents with the same factorisation
/// (`MassLu::solve_tangent`): the acceleration's tangent is `M(t)^-1` times the tangent of
/// `[f1; f2]`, exactly, since the solve is linear.
pub(super) fn derivatives_with<S: Scalar>(
    p: &Params,
    sc: &StepConst<S>,
    tt: &TimeTerms,
    cl: &ClusterTerms<S>,
    x: &[S; NX],
    sgn: &[f64; 3],
) -> [S; NX] {
    let c = S::c;
    let q = [x[I_QUAT], x[I_QUAT + 1], x[I_QUAT + 2], x[I_QUAT + 3]];
    let nu1 = [x[I_NU1], x[I_NU1 + 1], x[I_NU1 + 2]];
    let nu2 = [x[I_NU2], x[I_NU2 + 1], x[I_NU2 + 2]];

    let e = rotation(&q);
    let deta1 = mat3_vec(&e, &nu1);

    let xi = [q[0], q[1], q[2]];
    let eta = q[3];
    let xi_x_nu2 = cross(&xi, &nu2);
    let dxi: [S; 3] = core::array::from_fn(|k| c(0.5) * (eta * nu2[k] + xi_x_nu2[k]));
    let deta = c(-0.5) * dot(&xi, &nu2);

    let (fx, fk) = hydrodynamics(p, &e, &nu1, &nu2, sc.tau_u);
    let (i_t, di_t) = (&tt.i_t, &tt.di_t);
    let d: [f64; 3] = core::array::from_fn(|k| p.c_sig[k] * sgn[k] + tt.d_sin[k]);
    let (h, c_dd) = (&cl.h, &cl.c_dd);

    let nu2_x_nu1 = cross(&nu2, &nu1);
    let l_body: [S; 3] = core::array::from_fn(|k| c(i_t[k]) * nu2[k] + h[k]);
    let gyro = cross(&nu2, &l_body);

    let mut f = [c(0.0); 6];
    for k in 0..3 {
        f[k] = c(-p.m) * nu2_x_nu1[k] + fx[k];
        f[3 + k] = fk[k] + c(d[k]) + sc.d_ext[k] - c(p.j0) * c_dd[k] - gyro[k] - c(di_t[k]) * nu2[k];
    }
    let acc = S::linear(&f, |f| tt.mass.solve(f), |f| tt.mass.solve_tangent(f));

    let mut dx = [c(0.0); NX];
    dx[I_POS..I_POS + 3].copy_from_slice(&deta1);
    dx[I_QUAT..I_QUAT + 3].copy_from_slice(&dxi);
    dx[I_QUAT + 3] = deta;
    dx[I_NU1..I_NU1 + 3].copy_from_slice(&acc[0..3]);
    dx[I_NU2..I_NU2 + 3].copy_from_slice(&acc[3..6]);
    dx[I_DELTA..I_DELTA + 4].copy_from_slice(&sc.ddelta);
    dx
}

/// Solve `M a = f` by LU with partial pivoting (static sizes, no allocation); NaN if `M`
/// is singular.
pub(super) fn solve6(mm: Matrix6<f64>, f: Vector6<f64>) -> [f64; 6] {
    match mm.lu().solve(&f) {
        Some(a) => core::array::from_fn(|k| a[k]),
        None => [f64::NAN; 6],
    }
}
