//! The linearization of the packaged plant through its FMI 2.0 Model Exchange interface
//! (`cargo run --release -p fmu-host --bin linearize`, docs/LINEARIZATION.md).
//!
//! At a trim point `(t, x, u)` the plant is a Model Exchange component ([`crate::raw`]) with
//! the state set by `fmi2SetContinuousStates`, the inputs by `fmi2SetReal`; each column of
//!
//! ```text
//! [A B]   A = d der(x)/dx (17 x 17)   B = d der(x)/du (17 x 8)
//! [C D]   C = d y/dx      (37 x 17)   D = d y/du      (37 x 8)
//! ```
//!
//! is one `fmi2GetDirectionalDerivative` call with the unit seed of one state or input and
//! all 17 derivatives and all Real outputs as unknowns (the FMU's forward-mode derivatives,
//! exact up to rounding). `u = [delta_dot_cmd[1..4], tau_u, d_ext[1..3]]`.
//!
//! Then the eigenvalues of `A` (nalgebra's real Schur form), grouped into the zero
//! eigenvalues (integrators, with the kernel and the Jordan chains of `A`), real ones and
//! complex pairs; for each non-zero one the eigenvector (the right singular vector of the
//! smallest singular value of `A - lambda I`), the states it moves, and the physical mode
//! read from them; and the closed forms the matrices are checked against ([`Check`]).

use std::fmt::Write as _;

use nalgebra::{Complex, DMatrix};

use crate::closed_loop::Side;
use crate::md::Type;
use crate::raw::{OK, RawInstance, status_name};
use crate::sim::fmt_g17;

/// The continuous states, in the order of the state vector.
pub const STATES: [&str; 17] = [
    "eta1[1]", "eta1[2]", "eta1[3]", "q[1]", "q[2]", "q[3]", "q[4]", "nu1[1]", "nu1[2]", "nu1[3]", "nu2[1]", "nu2[2]",
    "nu2[3]", "delta[1]", "delta[2]", "delta[3]", "delta[4]",
];
/// The inputs, the columns of `B` and `D`.
pub const INPUTS: [&str; 8] = [
    "delta_dot_cmd[1]",
    "delta_dot_cmd[2]",
    "delta_dot_cmd[3]",
    "delta_dot_cmd[4]",
    "tau_u",
    "d_ext[1]",
    "d_ext[2]",
    "d_ext[3]",
];
/// The quaternion-norm stabilisation gain of the Model Exchange right-hand side, 1/s
/// (docs/MODEL.md §1.11: `q' = 1/2 Omega(nu2) q + K_Q (1 - |q|^2) q`); a constant of the
/// model, not a parameter of the FMU.
pub const K_Q: f64 = 1.0;
/// `|lambda|` below this (1/s) counts as a zero eigenvalue (an integrator). The smallest
/// non-zero eigenvalue of the two trims is above 1e-2; rounding moves the zero eigenvalues
/// of A's Jordan chains of length 2 by `sqrt(eps |A|)`, below 1e-6.
pub const ZERO_EIGENVALUE: f64 = 1e-6;

/// The index of a state in [`STATES`].
pub fn state(name: &str) -> usize {
    STATES.iter().position(|s| *s == name).unwrap_or_else(|| panic!("no state {name}"))
}

/// A trim point.
#[derive(Clone, Debug, PartialEq)]
pub struct Trim {
    /// Short name (the JSON key).
    pub name: String,
    pub title: String,
    pub t: f64,
    pub x: [f64; 17],
    pub u: [f64; 8],
}

/// The parameters the closed forms need, as the FMU reports them (`fmi2GetReal`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    pub m: f64,
    pub g: f64,
    pub h_meta: f64,
    pub ix: f64,
    pub iy: f64,
    pub iz: f64,
    pub x_ud: f64,
    pub y_vd: f64,
    pub y_rd: f64,
    pub z_wd: f64,
    pub z_qd: f64,
    pub k_pd: f64,
    pub m_wd: f64,
    pub m_qd: f64,
    pub n_vd: f64,
    pub n_rd: f64,
    pub x_uu: f64,
    pub j0: f64,
    pub beta: f64,
}

impl Params {
    /// Reads the parameters from an instance of the plant.
    pub fn read(side: &Side, inst: &RawInstance<'_>) -> Result<Params, String> {
        let names = [
            "m", "g", "h_meta", "Ix", "Iy", "Iz", "X_ud", "Y_vd", "Y_rd", "Z_wd", "Z_qd", "K_pd", "M_wd", "M_qd",
            "N_vd", "N_rd", "X_uu", "J0", "beta",
        ];
        let vrs: Vec<u32> = names.iter().map(|n| side.md.vr(n)).collect();
        let (s, v) = inst.get_real(&vrs);
        check(s, "fmi2GetReal (parameters)", inst)?;
        Ok(Params {
            m: v[0],
            g: v[1],
            h_meta: v[2],
            ix: v[3],
            iy: v[4],
            iz: v[5],
            x_ud: v[6],
            y_vd: v[7],
            y_rd: v[8],
            z_wd: v[9],
            z_qd: v[10],
            k_pd: v[11],
            m_wd: v[12],
            m_qd: v[13],
            n_vd: v[14],
            n_rd: v[15],
            x_uu: v[16],
            j0: v[17],
            beta: v[18],
        })
    }

    /// `m g h`, the restoring moment per unit of `sin`, N m.
    pub fn mgh(&self) -> f64 {
        self.m * self.g * self.h_meta
    }

    /// The 6 x 6 mass matrix `diag(m, m, m, Ix, Iy, Iz) - A_added` (docs/MODEL.md §1.5),
    /// constant inertia (Case 1).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        let mut mm = DMatrix::<f64>::zeros(6, 6);
        let d = [self.m - self.x_ud, self.m - self.y_vd, self.m - self.z_wd, self.ix - self.k_pd, self.iy - self.m_qd];
        for (k, v) in d.iter().enumerate() {
            mm[(k, k)] = *v;
        }
        mm[(5, 5)] = self.iz - self.n_rd;
        mm[(1, 5)] = -self.y_rd;
        mm[(5, 1)] = -self.n_vd;
        mm[(2, 4)] = -self.z_qd;
        mm[(4, 2)] = -self.m_wd;
        mm
    }

    /// The cluster Jacobian `C(0)` of (14): columns `(-cb, 0, sb)`, `(0, -cb, sb)`,
    /// `(cb, 0, sb)`, `(0, cb, sb)`.
    pub fn cmg_jacobian_at_zero(&self) -> DMatrix<f64> {
        let (sb, cb) = (libm::sin(self.beta), libm::cos(self.beta));
        DMatrix::from_row_slice(3, 4, &[-cb, 0.0, cb, 0.0, 0.0, -cb, 0.0, cb, sb, sb, sb, sb])
    }

    /// The surge speed with `X_uu u0 |u0| + tau_u = 0`.
    pub fn cruise_speed(&self, tau_u: f64) -> f64 {
        libm::sqrt(tau_u / -self.x_uu)
    }
}

fn check(s: u32, what: &str, inst: &RawInstance<'_>) -> Result<(), String> {
    if s == OK { Ok(()) } else { Err(format!("{what} returned {}; log: {:#?}", status_name(s), inst.take_log())) }
}

/// The two trim points of docs/LINEARIZATION.md; the cruise speed from the FMU's `X_uu`.
pub fn trims(p: &Params) -> [Trim; 2] {
    let mut rest = [0.0; 17];
    rest[state("q[4]")] = 1.0;
    let tau_u = 2.0;
    let u0 = p.cruise_speed(tau_u);
    let mut cruise = rest;
    cruise[state("nu1[1]")] = u0;
    let mut u_cruise = [0.0; 8];
    u_cruise[4] = tau_u;
    [
        Trim {
            name: "rest".into(),
            title: "(i) at rest: all velocities 0, q = (0, 0, 0, 1), gimbals 0, tau_u = 0, t = 0".into(),
            t: 0.0,
            x: rest,
            u: [0.0; 8],
        },
        Trim {
            name: "cruise".into(),
            title: format!(
                "(ii) cruising: u0 = sqrt(tau_u / -X_uu) = {} m/s with tau_u = 2 N, everything else as (i)",
                g(u0, 6)
            ),
            t: 0.0,
            x: cruise,
            u: u_cruise,
        },
    ]
}

/// One eigenvalue (a real one, or a complex pair `re ± i im` listed once), or the cluster
/// of zero eigenvalues.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// For a pair, the one with `im > 0`.
    pub lambda: Complex<f64>,
    /// 1 (real), 2 (pair) or the number of zero eigenvalues.
    pub count: usize,
    /// `|lambda|`, rad/s.
    pub omega_n: f64,
    /// `-re / |lambda|` (NaN for the zero cluster).
    pub zeta: f64,
    /// `2 pi / im` for a pair, else `None`.
    pub period: Option<f64>,
    /// `|v_k| / max |v|` of the eigenvector per state (for the zero cluster: the norm of
    /// the state's projection on the generalised eigenspace).
    pub participation: Vec<f64>,
    /// The physical mode read from the participation.
    pub label: String,
}

/// A value from the FMU's matrices against its closed form.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    pub what: String,
    pub formula: String,
    pub fmu: f64,
    pub closed_form: f64,
}

impl Check {
    /// `|fmu - closed| / max(|closed|, 1e-300)`.
    pub fn rel(&self) -> f64 {
        (self.fmu - self.closed_form).abs() / self.closed_form.abs().max(1e-300)
    }
}

/// The linearization at one trim point.
#[derive(Clone, Debug)]
pub struct Linearization {
    pub trim: Trim,
    /// The Real outputs, the rows of `C` and `D`, in model-description order.
    pub outputs: Vec<String>,
    /// `der(x)` at the trim (`fmi2GetDerivatives`).
    pub f0: Vec<f64>,
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    /// All 17 eigenvalues as computed, in nalgebra's order.
    pub eigenvalues: Vec<Complex<f64>>,
    pub modes: Vec<Mode>,
    /// The zero-eigenvalue structure: the states spanning the kernel of `A`, and those that
    /// only `A^2` annihilates (the Jordan chains: they feed a kernel state).
    pub kernel: Vec<usize>,
    pub chains: Vec<usize>,
    pub checks: Vec<Check>,
}

/// A Model Exchange instance of the plant in Continuous-Time Mode at `(t, x, u)`.
pub fn at_trim<'a>(side: &'a Side, trim: &Trim, name: &str) -> Result<RawInstance<'a>, String> {
    let inst = side.fmu.instantiate_me(name, false);
    inst.initialize_me(None);
    set_trim(side, &inst, trim)?;
    Ok(inst)
}

/// Sets time, state and inputs of a Model Exchange instance in Continuous-Time Mode.
pub fn set_trim(side: &Side, inst: &RawInstance<'_>, trim: &Trim) -> Result<(), String> {
    check(inst.set_time(trim.t), "fmi2SetTime", inst)?;
    check(inst.set_continuous_states(&trim.x), "fmi2SetContinuousStates", inst)?;
    let in_vrs: Vec<u32> = INPUTS.iter().map(|n| side.md.vr(n)).collect();
    check(inst.set_real(&in_vrs, &trim.u), "fmi2SetReal (inputs)", inst)
}

/// The Real outputs of the plant (name, vr), in model-description order.
pub fn real_outputs(side: &Side) -> Vec<(String, u32)> {
    side.md
        .vars
        .iter()
        .filter(|v| v.causality == "output" && v.ty == Type::Real)
        .map(|v| (v.name.clone(), v.vr))
        .collect()
}

/// Linearizes the plant at `trim` through `fmi2GetDirectionalDerivative`.
pub fn linearize(side: &Side, trim: &Trim, p: &Params) -> Result<Linearization, String> {
    let inst = at_trim(side, trim, &format!("linearize-{}", trim.name))?;
    let der_vrs: Vec<u32> = STATES.iter().map(|s| side.md.vr(&format!("der({s})"))).collect();
    let outs = real_outputs(side);
    let mut unknowns = der_vrs.clone();
    unknowns.extend(outs.iter().map(|o| o.1));
    let (nx, nu, ny) = (STATES.len(), INPUTS.len(), outs.len());
    let mut f0 = vec![0.0; nx];
    check(inst.get_derivatives(&mut f0), "fmi2GetDerivatives", &inst)?;
    let mut ab = DMatrix::<f64>::zeros(nx + ny, nx + nu);
    let knowns: Vec<u32> = STATES.iter().chain(INPUTS.iter()).map(|n| side.md.vr(n)).collect();
    let mut col = vec![0.0; nx + ny];
    for (j, &vr) in knowns.iter().enumerate() {
        let s = inst.get_directional_derivative(&unknowns, &[vr], &[1.0], &mut col);
        check(s, &format!("fmi2GetDirectionalDerivative (seed {})", knowns_name(j)), &inst)?;
        for (i, v) in col.iter().enumerate() {
            ab[(i, j)] = *v;
        }
    }
    let a = ab.view((0, 0), (nx, nx)).into_owned();
    let b = ab.view((0, nx), (nx, nu)).into_owned();
    let c = ab.view((nx, 0), (ny, nx)).into_owned();
    let d = ab.view((nx, nx), (ny, nu)).into_owned();
    let eigenvalues: Vec<Complex<f64>> = a.clone().complex_eigenvalues().iter().copied().collect();
    let (modes, kernel, chains) = modes_of(&a, &eigenvalues);
    let mut lin = Linearization {
        trim: trim.clone(),
        outputs: outs.into_iter().map(|o| o.0).collect(),
        f0,
        a,
        b,
        c,
        d,
        eigenvalues,
        modes,
        kernel,
        chains,
        checks: Vec::new(),
    };
    lin.checks = checks(&lin, p);
    Ok(lin)
}

fn knowns_name(j: usize) -> &'static str {
    if j < STATES.len() { STATES[j] } else { INPUTS[j - STATES.len()] }
}

/// An orthonormal basis (columns) of the null space of `m`: the right singular vectors of
/// the singular values below `tol * max(1, sigma_max)`.
fn null_space(m: &DMatrix<f64>, tol: f64) -> DMatrix<f64> {
    let svd = m.clone().svd(false, true);
    let v_t = svd.v_t.expect("v_t");
    let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let cols: Vec<_> = (0..svd.singular_values.len())
        .filter(|&k| svd.singular_values[k] <= tol * smax.max(1.0))
        .map(|k| v_t.row(k).transpose())
        .collect();
    if cols.is_empty() { DMatrix::zeros(m.ncols(), 0) } else { DMatrix::from_columns(&cols) }
}

/// The eigenvector of `lambda`: the right singular vector of the smallest singular value of
/// `A - lambda I`, as `|v_k| / max |v|`.
fn eigenvector_participation(a: &DMatrix<f64>, lambda: Complex<f64>) -> Vec<f64> {
    let n = a.nrows();
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0) - if i == j { lambda } else { Complex::new(0.0, 0.0) }
    });
    let svd = m.svd(false, true);
    let v_t = svd.v_t.expect("v_t");
    let k =
        (0..n).min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j])).expect("a non-empty matrix");
    let v: Vec<f64> = (0..n).map(|i| v_t[(k, i)].norm()).collect();
    let max = v.iter().copied().fold(0.0, f64::max);
    v.iter().map(|x| x / max).collect()
}

/// Groups the eigenvalues into modes and reads the zero-eigenvalue structure.
fn modes_of(a: &DMatrix<f64>, eig: &[Complex<f64>]) -> (Vec<Mode>, Vec<usize>, Vec<usize>) {
    let n = a.nrows();
    let zeros = eig.iter().filter(|l| l.norm() < ZERO_EIGENVALUE).count();
    let mut modes = Vec::new();
    // The zero cluster: the kernel of A (geometric multiplicity) and of A^2 (the chains).
    let (mut kernel, mut chains) = (Vec::new(), Vec::new());
    if zeros > 0 {
        let n1 = null_space(a, 1e-10);
        let n2 = null_space(&(a * a), 1e-10);
        let proj = |basis: &DMatrix<f64>, k: usize| {
            (0..basis.ncols()).map(|c| basis[(k, c)] * basis[(k, c)]).sum::<f64>().sqrt()
        };
        for k in 0..n {
            if proj(&n1, k) > 0.5 {
                kernel.push(k);
            } else if proj(&n2, k) > 0.5 {
                chains.push(k);
            }
        }
        let participation = (0..n).map(|k| proj(&n2, k)).collect();
        let label = format!(
            "integrators: kernel of A (geometric multiplicity {}) {}; Jordan chains of length 2 (A^2 v = 0, A v != 0) {}",
            n1.ncols(),
            names(&kernel),
            if chains.is_empty() { "none".to_string() } else { names(&chains) }
        );
        modes.push(Mode {
            lambda: Complex::new(0.0, 0.0),
            count: zeros,
            omega_n: 0.0,
            zeta: f64::NAN,
            period: None,
            participation,
            label,
        });
    }
    for l in eig {
        if l.norm() < ZERO_EIGENVALUE || l.im < 0.0 {
            continue;
        }
        let is_pair = l.im > 0.0;
        let participation = eigenvector_participation(a, *l);
        let omega_n = l.norm();
        modes.push(Mode {
            lambda: *l,
            count: if is_pair { 2 } else { 1 },
            omega_n,
            zeta: -l.re / omega_n,
            period: is_pair.then(|| 2.0 * std::f64::consts::PI / l.im),
            label: label(*l, &participation),
            participation,
        });
    }
    // Zero cluster first, then by decreasing |lambda|.
    modes[usize::from(zeros > 0)..].sort_by(|x, y| y.omega_n.total_cmp(&x.omega_n));
    (modes, kernel, chains)
}

fn names(ks: &[usize]) -> String {
    ks.iter().map(|&k| format!("`{}`", STATES[k])).collect::<Vec<_>>().join(", ")
}

/// The physical mode of an eigenvector, from the degrees of freedom it moves (positions
/// left out: they integrate the velocities and are large in every slow mode).
fn label(l: Complex<f64>, part: &[f64]) -> String {
    let s = |n: &str| part[state(n)];
    let roll = s("q[1]").max(s("nu2[1]"));
    let pitch = s("q[2]").max(s("nu2[2]"));
    let yaw = s("q[3]").max(s("nu2[3]"));
    let norm = s("q[4]");
    let (surge, sway, heave) = (s("nu1[1]"), s("nu1[2]"), s("nu1[3]"));
    let gimbals = (0..4).map(|k| part[state("delta[1]") + k]).fold(0.0, f64::max);
    let dofs = [
        ("roll", roll),
        ("pitch", pitch),
        ("yaw", yaw),
        ("quaternion norm", norm),
        ("surge", surge),
        ("sway", sway),
        ("heave", heave),
        ("gimbals", gimbals),
    ];
    let top = dofs.iter().copied().fold(0.0, |m, d| f64::max(m, d.1));
    let moving: Vec<&str> = dofs.iter().filter(|d| d.1 >= 0.05 * top).map(|d| d.0).collect();
    // A real part within rounding of 0 (1e-9 of |lambda|) is an undamped oscillation: the
    // linear parts of the quadratic drag vanish at these trims.
    let tiny = 1e-9 * l.norm();
    let stability = if l.re > tiny {
        "unstable"
    } else if l.re < -tiny {
        "damped"
    } else {
        "undamped"
    };
    let oscill = l.im > 0.0;
    match moving.as_slice() {
        ["quaternion norm"] => "quaternion norm (non-physical: the stabilisation K_Q (1 - |q|^2) q of the Model Exchange right-hand side, -2 K_Q)".to_string(),
        ["roll"] if oscill => format!("roll restoring oscillation ({stability}: m g h against Ix - K_pd)"),
        ["pitch"] if oscill => format!("pitch restoring oscillation ({stability})"),
        ["pitch", "heave"] if oscill => format!("pitch restoring oscillation with heave coupling ({stability})"),
        ["surge"] => format!("surge ({stability}: the drag slope 2 X_uu |u0|)"),
        _ => {
            let kind = if oscill { "oscillation" } else { "real mode" };
            format!("{}: {kind} ({stability})", moving.join("-"))
        }
    }
}

/// The closed forms (docs/LINEARIZATION.md).
fn checks(lin: &Linearization, p: &Params) -> Vec<Check> {
    let mut out = Vec::new();
    let find = |pred: &dyn Fn(&Mode) -> bool| lin.modes.iter().find(|m| pred(m));
    let mgh = p.mgh();
    if let Some(m) = find(&|m| m.label.starts_with("roll restoring")) {
        out.push(Check {
            what: "roll: natural frequency (rad/s)".into(),
            formula: "sqrt(m g h / (Ix - K_pd))".into(),
            fmu: m.lambda.im,
            closed_form: libm::sqrt(mgh / (p.ix - p.k_pd)),
        });
    }
    let at_rest = lin.trim.x[state("nu1[1]")] == 0.0;
    if let Some(m) = find(&|m| at_rest && m.label.starts_with("pitch restoring")) {
        let mm = p.m - p.z_wd;
        let i_eff = (p.iy - p.m_qd) - p.z_qd * p.m_wd / mm;
        out.push(Check {
            what: "pitch: natural frequency (rad/s), with the (w, q) added-mass coupling".into(),
            formula: "sqrt(m g h / (Iy - M_qd - Z_qd M_wd / (m - Z_wd)))".into(),
            fmu: m.lambda.im,
            closed_form: libm::sqrt(mgh / i_eff),
        });
        out.push(Check {
            what: "pitch: natural frequency without the coupling (rad/s), for comparison".into(),
            formula: "sqrt(m g h / (Iy - M_qd))".into(),
            fmu: m.lambda.im,
            closed_form: libm::sqrt(mgh / (p.iy - p.m_qd)),
        });
    }
    if let Some(m) = find(&|m| m.label.starts_with("quaternion norm")) {
        out.push(Check {
            what: "quaternion-norm mode (1/s)".into(),
            formula: "-2 K_Q".into(),
            fmu: m.lambda.re,
            closed_form: -2.0 * K_Q,
        });
    }
    let u0 = lin.trim.x[state("nu1[1]")];
    if let Some(m) = find(&|m| !at_rest && m.label.starts_with("surge")) {
        out.push(Check {
            what: "surge: eigenvalue (1/s)".into(),
            formula: "2 X_uu |u0| / (m - X_ud)".into(),
            fmu: m.lambda.re,
            closed_form: 2.0 * p.x_uu * u0.abs() / (p.m - p.x_ud),
        });
    }
    // B: the gimbal-rate columns M^-1 [0; -J0 C(0)] and d(der delta)/d(cmd) = I; the thrust
    // and the external torque through M^-1.
    let minv = p.mass_matrix().try_inverse().expect("the mass matrix is invertible");
    let c0 = p.cmg_jacobian_at_zero();
    let mut f = DMatrix::<f64>::zeros(6, 8);
    for i in 0..4 {
        for r in 0..3 {
            f[(3 + r, i)] = -p.j0 * c0[(r, i)];
        }
    }
    f[(0, 4)] = 1.0;
    for r in 0..3 {
        f[(3 + r, 5 + r)] = 1.0;
    }
    let b_nu = &minv * f;
    let nu0 = state("nu1[1]");
    let max_abs = |m: &DMatrix<f64>| m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let fmu_cmg = lin.b.view((nu0, 0), (6, 4)).into_owned();
    let cf_cmg = b_nu.view((0, 0), (6, 4)).into_owned();
    out.push(Check {
        what: "B: max |d der(nu)/d delta_dot_cmd| (the CMG torque columns)".into(),
        formula: "M^-1 [0; -J0 C(0)]".into(),
        fmu: max_abs(&fmu_cmg),
        closed_form: max_abs(&cf_cmg),
    });
    out.push(Check {
        what: "B: max |difference| of those columns, entry by entry".into(),
        formula: "0".into(),
        fmu: max_abs(&(fmu_cmg - cf_cmg)),
        closed_form: 0.0,
    });
    let dl0 = state("delta[1]");
    for i in 0..4 {
        out.push(Check {
            what: format!("B: d der(delta[{}]) / d delta_dot_cmd[{}]", i + 1, i + 1),
            formula: "1 (dead zone 0, inside the rate limit)".into(),
            fmu: lin.b[(dl0 + i, i)],
            closed_form: 1.0,
        });
    }
    out.push(Check {
        what: "B: d der(nu1[1]) / d tau_u".into(),
        formula: "1 / (m - X_ud)".into(),
        fmu: lin.b[(nu0, 4)],
        closed_form: 1.0 / (p.m - p.x_ud),
    });
    let fmu_ext = lin.b.view((nu0, 5), (6, 3)).into_owned();
    let cf_ext = b_nu.view((0, 5), (6, 3)).into_owned();
    out.push(Check {
        what: "B: max |difference| of the d_ext columns, entry by entry".into(),
        formula: "M^-1 [0; I]".into(),
        fmu: max_abs(&(fmu_ext - cf_ext)),
        closed_form: 0.0,
    });
    out
}

/// `x` with `sig` significant digits (C's `%.{sig}g`).
pub fn g(x: f64, sig: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let e = libm::log10(x.abs()).floor() as i32;
    if e < -4 || e >= sig as i32 {
        let s = format!("{:.*e}", sig - 1, x);
        let (m, ex) = s.split_once('e').expect("exponent");
        let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
        format!("{m}e{ex}")
    } else {
        let s = format!("{:.*}", (sig as i32 - 1 - e).max(0) as usize, x);
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    }
}

/// A Markdown table cell: `|` escaped.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn complex(l: Complex<f64>, pair: bool) -> String {
    if pair { format!("{} ± {}i", g(l.re, 5), g(l.im, 6)) } else { g(l.re, 6) }
}

/// The non-zero entries of `m` (`|m_ij| > 1e-12 max|m|`), row by row, as Markdown rows
/// `| row | col: value, ... |`; rows without any are left out (`skip` rows too).
fn entries(m: &DMatrix<f64>, rows: &[String], cols: &[&str], skip: &dyn Fn(usize) -> bool) -> String {
    let max = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut out = String::new();
    for i in 0..m.nrows() {
        if skip(i) {
            continue;
        }
        let cells: Vec<String> = (0..m.ncols())
            .filter(|&j| m[(i, j)].abs() > 1e-12 * max)
            .map(|j| format!("`{}` {}", cols[j], g(m[(i, j)], 5)))
            .collect();
        if !cells.is_empty() {
            let _ = writeln!(out, "| `{}` | {} |", rows[i], cells.join(", "));
        }
    }
    out
}

/// The generated block of docs/LINEARIZATION.md for both trims.
pub fn markdown(lins: &[Linearization], fmu_guid: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Plant `{fmu_guid}`, the start values (preset A, Case 1). Matrices: non-zero entries (|entry| > 1e-12 of the \
         matrix's largest), 5 significant digits; all entries in `docs/linearization.json`."
    );
    for lin in lins {
        let _ = writeln!(out, "\n### Trim {}\n", lin.trim.title);
        let fmax = lin.f0.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let nu = state("nu1[1]");
        let dnu = lin.f0[nu..nu + 6].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let _ = writeln!(
            out,
            "`der(x)` at the trim: max |der(nu1), der(nu2)| = {}; `der(eta1)` = ({}, {}, {}); max |der(x)| = {}.\n",
            g(dnu, 3),
            g(lin.f0[0], 6),
            g(lin.f0[1], 3),
            g(lin.f0[2], 3),
            g(fmax, 6)
        );
        let rows: Vec<String> = STATES.iter().map(|s| format!("der({s})")).collect();
        let _ = writeln!(out, "**A** = d der(x) / dx:\n\n| row | entries |\n|---|---|");
        out.push_str(&entries(&lin.a, &rows, &STATES, &|_| false));
        let _ = writeln!(out, "\n**B** = d der(x) / du:\n\n| row | entries |\n|---|---|");
        out.push_str(&entries(&lin.b, &rows, &INPUTS, &|_| false));
        let is_state = |i: usize| STATES.contains(&lin.outputs[i].as_str());
        let identity = (0..lin.outputs.len()).filter(|&i| is_state(i)).all(|i| {
            let k = state(&lin.outputs[i]);
            (0..STATES.len()).all(|j| lin.c[(i, j)] == if j == k { 1.0 } else { 0.0 })
                && (0..INPUTS.len()).all(|j| lin.d[(i, j)] == 0.0)
        });
        let _ = writeln!(
            out,
            "\n**C** = dy / dx and **D** = dy / du: the 17 state outputs {} the other outputs:\n\n| output | C | D |\n|---|---|---|",
            if identity {
                "are the identity (C = I, D = 0 on them, exactly);"
            } else {
                "are NOT exactly the identity (see the JSON);"
            }
        );
        let ce = entries(&lin.c, &lin.outputs, &STATES, &|i| is_state(i));
        let de = entries(&lin.d, &lin.outputs, &INPUTS, &|i| is_state(i));
        let parse = |s: &str| -> Vec<(String, String)> {
            s.lines()
                .filter_map(|l| {
                    let mut it = l.trim_matches('|').split(" | ");
                    Some((it.next()?.trim().to_string(), it.next()?.trim().to_string()))
                })
                .collect()
        };
        let (cl, dl) = (parse(&ce), parse(&de));
        for (i, name) in lin.outputs.iter().enumerate() {
            if is_state(i) {
                continue;
            }
            let key = format!("`{name}`");
            let cv = cl.iter().find(|r| r.0 == key).map_or("0", |r| r.1.as_str());
            let dv = dl.iter().find(|r| r.0 == key).map_or("0", |r| r.1.as_str());
            let _ = writeln!(out, "| {key} | {cv} | {dv} |");
        }
        let _ = writeln!(
            out,
            "\n**Eigenvalues of A** (ζ = -Re λ / \\|λ\\|, so ±1 for a real one; τ = 1 / \\|Re λ\\|)\n\n| λ (1/s) | count | ω_n (rad/s) | ζ | period (s) | τ (s) | mode | eigenvector: largest components (\\|v_k\\| / max) |\n|---|---|---|---|---|---|---|---|"
        );
        for m in &lin.modes {
            let mut part: Vec<(usize, f64)> = m.participation.iter().copied().enumerate().collect();
            part.sort_by(|a, b| b.1.total_cmp(&a.1));
            let shown: Vec<String> = part
                .iter()
                .filter(|p| p.1 >= 0.05)
                .take(6)
                .map(|(k, v)| format!("`{}` {}", STATES[*k], g(*v, 2)))
                .collect();
            let (lam, wn, zeta, period, tau) = if m.count > 2 || m.omega_n == 0.0 {
                (format!("0 (\\|λ\\| < {ZERO_EIGENVALUE:e})"), "0".into(), "".into(), "".into(), "".into())
            } else {
                let undamped = m.zeta.abs() < 1e-9;
                (
                    complex(m.lambda, m.count == 2),
                    g(m.omega_n, 5),
                    g(m.zeta, 4),
                    m.period.map_or(String::new(), |p| g(p, 4)),
                    if undamped { "∞".to_string() } else { g(1.0 / m.lambda.re.abs(), 4) },
                )
            };
            let shown = if m.omega_n == 0.0 { "(the states in the label)".to_string() } else { shown.join(", ") };
            let _ = writeln!(
                out,
                "| {lam} | {} | {wn} | {zeta} | {period} | {tau} | {} | {shown} |",
                m.count,
                cell(&m.label)
            );
        }
        let _ = writeln!(
            out,
            "\n**Checks against closed forms** (parameters read from the FMU)\n\n| quantity | closed form | from the FMU | closed form's value | relative difference |\n|---|---|---|---|---|"
        );
        for c in &lin.checks {
            let rel = if c.closed_form == 0.0 { format!("(absolute {})", g(c.fmu.abs(), 2)) } else { g(c.rel(), 2) };
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {rel} |",
                cell(&c.what),
                cell(&c.formula),
                g(c.fmu, 10),
                g(c.closed_form, 10)
            );
        }
    }
    out
}

fn json_num(x: f64) -> String {
    if x.is_finite() { fmt_g17(x) } else { "null".into() }
}

fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn json_matrix(m: &DMatrix<f64>) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| format!("[{}]", (0..m.ncols()).map(|j| json_num(m[(i, j)])).collect::<Vec<_>>().join(", ")))
        .collect();
    format!("[\n      {}\n    ]", rows.join(",\n      "))
}

fn json_list<T>(xs: &[T], f: impl Fn(&T) -> String) -> String {
    format!("[{}]", xs.iter().map(f).collect::<Vec<_>>().join(", "))
}

/// The JSON file: per trim the point, the names, `der(x)`, the four matrices (row-major
/// lists of rows), the eigenvalues and the modes, and the checks.
pub fn json(lins: &[Linearization], fmu_guid: &str) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "{{\n  \"generated_by\": \"cargo run --release -p fmu-host --bin linearize\",\n  \"fmu_guid\": {},\n  \"states\": {},\n  \"inputs\": {},\n  \"trims\": [",
        json_str(fmu_guid),
        json_list(&STATES, |s| json_str(s)),
        json_list(&INPUTS, |s| json_str(s)),
    );
    for (k, lin) in lins.iter().enumerate() {
        let modes: Vec<String> = lin
            .modes
            .iter()
            .map(|m| {
                format!(
                    "{{\"re\": {}, \"im\": {}, \"count\": {}, \"omega_n\": {}, \"zeta\": {}, \"period\": {}, \"mode\": {}, \"participation\": {}}}",
                    json_num(m.lambda.re),
                    json_num(m.lambda.im),
                    m.count,
                    json_num(m.omega_n),
                    json_num(m.zeta),
                    m.period.map_or("null".into(), json_num),
                    json_str(&m.label),
                    json_list(&m.participation, |v| json_num(*v))
                )
            })
            .collect();
        let checks: Vec<String> = lin
            .checks
            .iter()
            .map(|c| {
                format!(
                    "{{\"what\": {}, \"formula\": {}, \"fmu\": {}, \"closed_form\": {}}}",
                    json_str(&c.what),
                    json_str(&c.formula),
                    json_num(c.fmu),
                    json_num(c.closed_form)
                )
            })
            .collect();
        let _ = write!(
            out,
            "{}\n  {{\n    \"name\": {},\n    \"title\": {},\n    \"t\": {},\n    \"x\": {},\n    \"u\": {},\n    \"outputs\": {},\n    \"der_x\": {},\n    \"A\": {},\n    \"B\": {},\n    \"C\": {},\n    \"D\": {},\n    \"eigenvalues\": {},\n    \"modes\": [\n      {}\n    ],\n    \"checks\": [\n      {}\n    ]\n  }}",
            if k == 0 { "" } else { "," },
            json_str(&lin.trim.name),
            json_str(&lin.trim.title),
            json_num(lin.trim.t),
            json_list(&lin.trim.x, |v| json_num(*v)),
            json_list(&lin.trim.u, |v| json_num(*v)),
            json_list(&lin.outputs, |s| json_str(s)),
            json_list(&lin.f0, |v| json_num(*v)),
            json_matrix(&lin.a),
            json_matrix(&lin.b),
            json_matrix(&lin.c),
            json_matrix(&lin.d),
            json_list(&lin.eigenvalues, |l| format!("[{}, {}]", json_num(l.re), json_num(l.im))),
            modes.join(",\n      "),
            checks.join(",\n      "),
        );
    }
    out.push_str("\n  ]\n}\n");
    out
}

/// The name of the generated block in docs/LINEARIZATION.md.
pub const DOC_BLOCK: &str = "cargo run --release -p fmu-host --bin linearize";

/// `text` with the body of the generated block `name` replaced by `body` (the rules of
/// `python/auvcmg/docblock.py`: exactly one begin marker, an end marker after it).
pub fn replace_block(text: &str, name: &str, body: &str) -> Result<String, String> {
    let (b, e) = (format!("<!-- generated by {name}: begin -->"), format!("<!-- generated by {name}: end -->"));
    let i = text.find(&b).ok_or_else(|| format!("no line {b:?}"))?;
    if text[i + 1..].contains(&b) {
        return Err(format!("{b:?} appears twice"));
    }
    let j = text[i..].find(&e).map(|j| i + j).ok_or_else(|| format!("{b:?} has no {e:?} after it"))?;
    Ok(format!("{}\n{}\n{}", &text[..i + b.len()], body.trim_matches('\n'), &text[j..]))
}

/// The body of the generated block `name` (without the marker lines' newlines).
pub fn read_block(text: &str, name: &str) -> Option<String> {
    let (b, e) = (format!("<!-- generated by {name}: begin -->"), format!("<!-- generated by {name}: end -->"));
    let i = text.find(&b)? + b.len();
    let j = text[i..].find(&e)? + i;
    Some(text[i..j].trim_matches('\n').to_string())
}

/// Both trims of the packaged plant: loads it, reads the parameters, linearizes.
pub fn run(side: &Side) -> Result<(Params, Vec<Linearization>), String> {
    let probe = side.fmu.instantiate_me("linearize-parameters", false);
    probe.initialize_me(None);
    let p = Params::read(side, &probe)?;
    drop(probe);
    let lins = trims(&p).iter().map(|t| linearize(side, t, &p)).collect::<Result<Vec<_>, _>>()?;
    Ok((p, lins))
}
