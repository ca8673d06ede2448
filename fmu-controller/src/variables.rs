//! The controller's variable table: the one source of truth for its model description,
//! its start values and its value references (index constants looked up by name at
//! compile time).

use fmu_runtime::vars::{
    MemberKind, Terminal, TerminalMember, VarType, Variability::Fixed, Variability::Tunable, Variable, index_of,
    numbered,
};

use crate::law::defaults::{self as d, NOMINAL_SCALE as S, preset_a as a};

const RAD: Option<&str> = Some("rad");
const RADS: Option<&str> = Some("rad/s");
const NM: Option<&str> = Some("N.m");
const NMS: Option<&str> = Some("N.m.s");
const MS: Option<&str> = Some("m/s");
const KGM2: Option<&str> = Some("kg.m2");
const POS: Option<f64> = Some(0.0);

/// Outputs computed from every measured input (through F, the steering law, ...).
const ALL_IN: &[&str] = &[
    "q[1]", "q[2]", "q[3]", "q[4]", "nu1[1]", "nu1[2]", "nu1[3]", "nu2[1]", "nu2[2]", "nu2[3]", "delta[1]", "delta[2]",
    "delta[3]", "delta[4]",
];
/// Outputs of one axis `k` computed from the attitude and the angular velocity about that
/// axis (`S_k = nu_e,k + K1_k xi_e,k`, `nu_e,k = nu2_k - nu_d,k`, or with the exact error
/// kinematics `nu2_k - (R(q_e)^T nu_d)_k`): `Q_NU2[k]`. At initialization the observer state
/// `S_hat` starts at `S` of the measurement, so `s_hat[k]` depends on the same inputs there.
const Q_NU2: [&[&str]; 3] = [
    &["q[1]", "q[2]", "q[3]", "q[4]", "nu2[1]"],
    &["q[1]", "q[2]", "q[3]", "q[4]", "nu2[2]"],
    &["q[1]", "q[2]", "q[3]", "q[4]", "nu2[3]"],
];
/// The roll torques: the nominal roll moment `K_pp p|p| - m g h E32` and the roll row of
/// `nu2 x (I0 nu2 + H)` have no translational velocity in them, so neither has anything
/// computed from the roll row of `F` alone (MODEL.md section 2).
const ROLL_IN: &[&str] =
    &["q[1]", "q[2]", "q[3]", "q[4]", "nu2[1]", "nu2[2]", "nu2[3]", "delta[1]", "delta[2]", "delta[3]", "delta[4]"];
const Q: &[&str] = &["q[1]", "q[2]", "q[3]", "q[4]"];
const DELTA_IN: &[&str] = &["delta[1]", "delta[2]", "delta[3]", "delta[4]"];

const fn gain(name: &'static str, start: f64, description: &'static str) -> Variable {
    Variable::parameter(name, Tunable, start, None, description)
}

const fn nominal(name: &'static str, start: f64, description: &'static str) -> Variable {
    Variable::parameter(name, Tunable, start, None, description)
}

const RAW: &[Variable] = &[
    // ---- inputs: the plant's measured states (docs/MODEL.md §3) ----
    Variable::input("q[1]", 0.0, None, "Measured attitude quaternion xi1, body to earth, scalar last"),
    Variable::input("q[2]", 0.0, None, "Measured attitude quaternion xi2, body to earth, scalar last"),
    Variable::input("q[3]", 0.0, None, "Measured attitude quaternion xi3, body to earth, scalar last"),
    Variable::input("q[4]", 1.0, None, "Measured attitude quaternion eta (scalar), body to earth, scalar last"),
    Variable::input("nu1[1]", 0.0, MS, "Measured surge u (body frame)"),
    Variable::input("nu1[2]", 0.0, MS, "Measured sway v (body frame)"),
    Variable::input("nu1[3]", 0.0, MS, "Measured heave w (body frame)"),
    Variable::input("nu2[1]", 0.0, RADS, "Measured roll rate p (body frame)").display("deg/s"),
    Variable::input("nu2[2]", 0.0, RADS, "Measured pitch rate q (body frame)").display("deg/s"),
    Variable::input("nu2[3]", 0.0, RADS, "Measured yaw rate r (body frame)").display("deg/s"),
    Variable::input("delta[1]", 0.0, RAD, "Measured gimbal angle 1").display("deg"),
    Variable::input("delta[2]", 0.0, RAD, "Measured gimbal angle 2").display("deg"),
    Variable::input("delta[3]", 0.0, RAD, "Measured gimbal angle 3").display("deg"),
    Variable::input("delta[4]", 0.0, RAD, "Measured gimbal angle 4").display("deg"),
    // ---- outputs ----
    Variable::output("delta_dot_cmd[1]", RADS, "Gimbal rate command 1: Theta theta' + k_n delta_n")
        .display("deg/s")
        .depends_on(ALL_IN),
    Variable::output("delta_dot_cmd[2]", RADS, "Gimbal rate command 2: Theta theta' + k_n delta_n")
        .display("deg/s")
        .depends_on(ALL_IN),
    Variable::output("delta_dot_cmd[3]", RADS, "Gimbal rate command 3: Theta theta' + k_n delta_n")
        .display("deg/s")
        .depends_on(ALL_IN),
    Variable::output("delta_dot_cmd[4]", RADS, "Gimbal rate command 4: Theta theta' + k_n delta_n")
        .display("deg/s")
        .depends_on(ALL_IN),
    Variable::output("tau_d[1]", NM, "Desired torque (25), body x").depends_on(ROLL_IN),
    Variable::output("tau_d[2]", NM, "Desired torque (25), body y").depends_on(ALL_IN),
    Variable::output("tau_d[3]", NM, "Desired torque (25), body z").depends_on(ALL_IN),
    Variable::output("tau_sat[1]", NM, "Saturated desired torque (15), body x").depends_on(ROLL_IN),
    Variable::output("tau_sat[2]", NM, "Saturated desired torque (15), body y").depends_on(ALL_IN),
    Variable::output("tau_sat[3]", NM, "Saturated desired torque (15), body z").depends_on(ALL_IN),
    Variable::output("s[1]", RADS, "Sliding variable S = nu_e + K1 xi_e (19), component 1").depends_on(Q_NU2[0]),
    Variable::output("s[2]", RADS, "Sliding variable S = nu_e + K1 xi_e (19), component 2").depends_on(Q_NU2[1]),
    Variable::output("s[3]", RADS, "Sliding variable S = nu_e + K1 xi_e (19), component 3").depends_on(Q_NU2[2]),
    Variable::output("s_hat[1]", RADS, "Observer estimate of S, component 1").initially_depends_on(Q_NU2[0]),
    Variable::output("s_hat[2]", RADS, "Observer estimate of S, component 2").initially_depends_on(Q_NU2[1]),
    Variable::output("s_hat[3]", RADS, "Observer estimate of S, component 3").initially_depends_on(Q_NU2[2]),
    // S_hat starts at S, so S - S_hat is 0 at initialization whatever the measurement.
    Variable::output("s_tilde[1]", RADS, "Observer error S - S_hat, component 1")
        .depends_on(Q_NU2[0])
        .initially_depends_on(&[]),
    Variable::output("s_tilde[2]", RADS, "Observer error S - S_hat, component 2")
        .depends_on(Q_NU2[1])
        .initially_depends_on(&[]),
    Variable::output("s_tilde[3]", RADS, "Observer error S - S_hat, component 3")
        .depends_on(Q_NU2[2])
        .initially_depends_on(&[]),
    Variable::output("g_hat[1]", Some("rad/s2"), "Observer estimate of the lumped uncertainty G, component 1"),
    Variable::output("g_hat[2]", Some("rad/s2"), "Observer estimate of the lumped uncertainty G, component 2"),
    Variable::output("g_hat[3]", Some("rad/s2"), "Observer estimate of the lumped uncertainty G, component 3"),
    Variable::output("varpi[1]", Some("rad/s2"), "Anti-windup compensator state (24), component 1"),
    Variable::output("varpi[2]", Some("rad/s2"), "Anti-windup compensator state (24), component 2"),
    Variable::output("varpi[3]", Some("rad/s2"), "Anti-windup compensator state (24), component 3"),
    Variable::output("sf", None, "Switch function (28): 1 when ||G_hat|| >= G_M, else 0"),
    Variable::output("q_d[1]", None, "Desired attitude quaternion xi_d1"),
    Variable::output("q_d[2]", None, "Desired attitude quaternion xi_d2"),
    Variable::output("q_d[3]", None, "Desired attitude quaternion xi_d3"),
    Variable::output("q_d[4]", None, "Desired attitude quaternion eta_d (scalar)"),
    Variable::output("nu_d[1]", RADS, "Desired angular velocity, component 1").display("deg/s"),
    Variable::output("nu_d[2]", RADS, "Desired angular velocity, component 2").display("deg/s"),
    Variable::output("nu_d[3]", RADS, "Desired angular velocity, component 3").display("deg/s"),
    Variable::output("q_e[1]", None, "Error quaternion q_d* (x) q, xi_e1").depends_on(Q),
    Variable::output("q_e[2]", None, "Error quaternion q_d* (x) q, xi_e2").depends_on(Q),
    Variable::output("q_e[3]", None, "Error quaternion q_d* (x) q, xi_e3").depends_on(Q),
    Variable::output("q_e[4]", None, "Error quaternion q_d* (x) q, eta_e (scalar)").depends_on(Q),
    Variable::output("nu_e[1]", RADS, "Angular-velocity error, component 1").display("deg/s").depends_on(Q_NU2[0]),
    Variable::output("nu_e[2]", RADS, "Angular-velocity error, component 2").display("deg/s").depends_on(Q_NU2[1]),
    Variable::output("nu_e[3]", RADS, "Angular-velocity error, component 3").display("deg/s").depends_on(Q_NU2[2]),
    Variable::output("delta_tau[1]", NM, "Saturation error tau_sat - tau_d, body x").depends_on(ROLL_IN),
    Variable::output("delta_tau[2]", NM, "Saturation error tau_sat - tau_d, body y").depends_on(ALL_IN),
    Variable::output("delta_tau[3]", NM, "Saturation error tau_sat - tau_d, body z").depends_on(ALL_IN),
    Variable::output(
        "sing_measure",
        None,
        "Steering singular measure det(C Theta) (4.35 at delta = 0, 0 on the workspace boundary)",
    )
    .depends_on(DELTA_IN),
    Variable::output("constraint_err", RAD, "Gimbal constraint error d1 - d2 + d3 - d4 (driven to 0 by null motion)")
        .display("deg")
        .depends_on(DELTA_IN),
    Variable::output(
        "singular",
        None,
        "True while the singularity-robust (damped) inverse is in use (|det(C Theta)| < sing_eps)",
    )
    .discrete(VarType::Boolean)
    .depends_on(DELTA_IN),
    // ---- gains (the paper's Table 1 is lost: see docs/GAINS.md) ----
    gain("K1[1]", d::K1_MAT[0], "Sliding-surface gain K1 = diag(K1), x"),
    gain("K1[2]", d::K1_MAT[1], "Sliding-surface gain K1 = diag(K1), y"),
    gain("K1[3]", d::K1_MAT[2], "Sliding-surface gain K1 = diag(K1), z"),
    gain("k1", d::K1, "Reaching-law gain on S (26); the proof needs k1 > 1/2"),
    gain("k2", d::K2, "Reaching-law gain on sign(S) while sf = 0 (26); the proof needs k2 >= G_M"),
    gain("k3", d::K3, "Reaching-law gain on sig^c(S) (26)"),
    gain("k4", d::K4, "Anti-windup feedback gain in the desired torque (25)"),
    gain("g1", d::G1, "FTCESO gain gamma1 (22), > 1"),
    gain("g2", d::G2, "FTCESO gain gamma2 (22), > 1"),
    gain("g3", d::G3, "FTCESO gain gamma3 (22), > 1"),
    gain("g4", d::G4, "FTCESO gain gamma4 (22), > 1"),
    gain("a1", d::A1, "FTCESO exponent alpha1 in (0.5, 1); alpha2 = 2 a1 - 1, beta1 = 1/a1, beta2 = 2 beta1 - 1")
        .range(Some(0.5), Some(1.0)),
    gain("l1", d::L1, "sgmf slope lambda1 > 0 (23)").range(POS, None),
    gain("l2", d::L2, "sgmf band lambda2 > 0 (23)").range(POS, None),
    gain("c", d::C, "Power c in (0, 1) of (24) and (26)").range(POS, Some(1.0)),
    gain("c1", d::C1, "Anti-windup gain c1 (24); the proof needs c1 > 1/2 + k4^2/2"),
    gain("c2", d::C2, "Anti-windup gain c2 (24)"),
    gain("w_bar", d::W_BAR, "Anti-windup dead-zone radius (24)").range(POS, None),
    gain("sigma", d::SIGMA, "Robust-term amplitude sigma (27)"),
    gain("rho", d::RHO, "Robust-term smoothing rho > 0 (27)").range(Some(1e-12), None),
    gain("G_M", d::G_M, "Switch threshold G_M on ||G_hat|| (28)"),
    Variable::parameter(
        "phi",
        Tunable,
        d::PHI,
        RADS,
        "Boundary layer of the reaching law's switching term: k2 sat(S/phi) instead of k2 sign(S); 0 is the paper's sign(S)",
    )
    .range(POS, None),
    Variable::parameter(
        "G_M_hyst",
        Tunable,
        d::G_M_HYST,
        Some("rad/s2"),
        "Hysteresis of the switch (28): sf turns on at ||G_hat|| >= G_M, off below G_M - G_M_hyst; 0 is the paper's switch",
    )
    .range(POS, None),
    gain("lambda", d::LAMBDA, "Null-motion gain lambda (31)"),
    Variable::parameter("tau_max", Tunable, d::TAU_MAX, NM, "Torque bound per axis (15)").range(POS, None),
    Variable::parameter("J0", Tunable, d::J0, NMS, "Angular momentum of each gyro, must equal the plant's J0")
        .range(Some(1e-9), None),
    Variable::parameter("beta", Fixed, d::BETA, RAD, "Pyramid skew angle, acos(1/sqrt 3)").display("deg"),
    gain("sing_eps", d::SING_EPS, "Singularity threshold on |det(C Theta)| below which the damped inverse is used")
        .range(POS, None),
    gain("sing_mu0", d::SING_MU0, "Damping of the singularity-robust inverse at det(C Theta) = 0").range(POS, None),
    // ---- nominal model: the plant's preset A x 0.8 (the paper's "nominal parameters decrease 20%") ----
    Variable::parameter("nom.m", Tunable, S * a::M, Some("kg"), "Nominal mass (restoring moment m g h)")
        .range(POS, None),
    Variable::parameter("nom.Ix", Tunable, S * a::IX, KGM2, "Nominal rigid-body roll inertia"),
    Variable::parameter("nom.Iy", Tunable, S * a::IY, KGM2, "Nominal rigid-body pitch inertia"),
    Variable::parameter("nom.Iz", Tunable, S * a::IZ, KGM2, "Nominal rigid-body yaw inertia"),
    Variable::parameter(
        "nom.h_meta",
        Tunable,
        a::H_META,
        Some("m"),
        "Nominal metacentric height (the 0.8 sits in nom.m)",
    ),
    Variable::parameter("nom.g", Tunable, a::G, Some("m/s2"), "Gravitational acceleration"),
    nominal("nom.K_pd", S * a::K_PD, "Nominal roll added inertia K_p-dot, folded into I0 (kg.m2)"),
    nominal("nom.M_qd", S * a::M_QD, "Nominal pitch added inertia M_q-dot, folded into I0 (kg.m2)"),
    nominal("nom.N_rd", S * a::N_RD, "Nominal yaw added inertia N_r-dot, folded into I0 (kg.m2)"),
    nominal("nom.K_pp", S * a::K_PP, "Nominal K_p|p| (kg.m2)"),
    nominal("nom.M_ww", S * a::M_WW, "Nominal M_w|w| (kg)"),
    nominal("nom.M_qq", S * a::M_QQ, "Nominal M_q|q| (kg.m2)"),
    nominal("nom.M_uq", S * a::M_UQ, "Nominal M_uq (kg.m)"),
    nominal("nom.M_vp", S * a::M_VP, "Nominal M_vp (kg.m)"),
    nominal("nom.M_rp", S * a::M_RP, "Nominal M_rp (kg.m2)"),
    nominal("nom.N_uv", S * a::N_UV, "Nominal N_uv (kg)"),
    nominal("nom.N_vv", S * a::N_VV, "Nominal N_v|v| (kg)"),
    nominal("nom.N_rr", S * a::N_RR, "Nominal N_r|r| (kg.m2)"),
    nominal("nom.N_wp", S * a::N_WP, "Nominal N_wp (kg.m)"),
    nominal("nom.N_ur", S * a::N_UR, "Nominal N_ur (kg.m)"),
    // ---- reference (16): q_d from q_d0 with nu_d = a_r .* sin(w_r t); Case 1 defaults ----
    Variable::parameter("q_d0[1]", Fixed, 0.3, None, "Desired attitude at t0, xi_d1 (normalised at initialization)"),
    Variable::parameter("q_d0[2]", Fixed, 0.2, None, "Desired attitude at t0, xi_d2"),
    Variable::parameter("q_d0[3]", Fixed, 0.5, None, "Desired attitude at t0, xi_d3"),
    Variable::parameter("q_d0[4]", Fixed, -0.7874, None, "Desired attitude at t0, eta_d (scalar)"),
    Variable::parameter("a_r[1]", Fixed, 0.1, RADS, "Reference rate amplitude, x"),
    Variable::parameter("a_r[2]", Fixed, 0.2, RADS, "Reference rate amplitude, y"),
    Variable::parameter("a_r[3]", Fixed, 0.3, RADS, "Reference rate amplitude, z"),
    Variable::parameter("w_r[1]", Fixed, 0.2, RADS, "Reference rate frequency, x (Case 2: pi/20)"),
    Variable::parameter("w_r[2]", Fixed, 0.3, RADS, "Reference rate frequency, y (Case 2: pi/20)"),
    Variable::parameter("w_r[3]", Fixed, 0.4, RADS, "Reference rate frequency, z (Case 2: pi/20)"),
    // ---- alternative readings, docs/MODEL.md §2.3, §2.5 (defaults: the paper's) ----
    Variable::bool_parameter(
        "observer_uses_tau_sat",
        Fixed,
        false,
        "Feed the observer tau_sat instead of the paper's tau_d",
    ),
    Variable::bool_parameter(
        "exact_error_kinematics",
        Fixed,
        false,
        "Use the exact body-frame error nu_e = nu2 - R(q_e)^T nu_d instead of the paper's nu2 - nu_d",
    ),
    // ---- integrator ----
    Variable::parameter("h_int", Tunable, d::H_INT, Some("s"), "Longest internal RK4 step of the controller's states")
        .range(Some(1e-7), Some(1.0)),
];

/// Number of variables.
pub const N: usize = RAW.len();

/// The table, value references numbered by position.
pub static VARIABLES: [Variable; N] = numbered::<N>(RAW);

/// Index of a variable by name, at compile time.
pub const fn at(name: &str) -> usize {
    index_of(RAW, name)
}

// ---- terminals of the FMI 3.0 edition (terminalsAndIcons.xml), by FMI 3.0 variable name ----

/// A member of a terminal under its variable's own name (matching rule `bus`).
const fn signal(name: &'static str) -> TerminalMember {
    TerminalMember { variable: name, member: name, kind: MemberKind::Signal }
}

/// The controller's terminals: the measured plant states it reads, the gimbal-rate command
/// it writes.
pub const TERMINALS: &[Terminal] = &[
    Terminal {
        name: "measurement",
        kind: "org.auvcmg.measurement",
        description: "The measured plant states: attitude quaternion q, body velocities nu1 and nu2, gimbal \
                      angles delta (inputs)",
        members: &[signal("q"), signal("nu1"), signal("nu2"), signal("delta")],
    },
    Terminal {
        name: "command",
        kind: "org.auvcmg.command",
        description: "The gimbal-rate command delta_dot_cmd for the CMG cluster (output)",
        members: &[signal("delta_dot_cmd")],
    },
];

pub const IN_Q: usize = at("q[1]");
pub const IN_NU1: usize = at("nu1[1]");
pub const IN_NU2: usize = at("nu2[1]");
pub const IN_DELTA: usize = at("delta[1]");
pub const DELTA_DOT_CMD: usize = at("delta_dot_cmd[1]");
pub const TAU_D: usize = at("tau_d[1]");
pub const TAU_SAT: usize = at("tau_sat[1]");
pub const S_OUT: usize = at("s[1]");
pub const S_HAT: usize = at("s_hat[1]");
pub const S_TILDE: usize = at("s_tilde[1]");
pub const G_HAT: usize = at("g_hat[1]");
pub const VARPI: usize = at("varpi[1]");
pub const SF: usize = at("sf");
pub const Q_D: usize = at("q_d[1]");
pub const NU_D: usize = at("nu_d[1]");
pub const Q_E: usize = at("q_e[1]");
pub const NU_E: usize = at("nu_e[1]");
pub const DELTA_TAU: usize = at("delta_tau[1]");
pub const SING_MEASURE: usize = at("sing_measure");
pub const CONSTRAINT_ERR: usize = at("constraint_err");
pub const SINGULAR: usize = at("singular");
pub const K1_MAT: usize = at("K1[1]");
pub const Q_D0: usize = at("q_d0[1]");
pub const A_R: usize = at("a_r[1]");
pub const W_R: usize = at("w_r[1]");
pub const H_INT: usize = at("h_int");

pub use fmu_runtime::vars::ParameterSet;

/// The controller settings of the paper's Case 2 (docs/MODEL.md §1.2): its reference.
pub const CASE2: ParameterSet = &[
    ("q_d0[1]", 0.1),
    ("q_d0[2]", 0.5),
    ("q_d0[3]", 0.7),
    ("q_d0[4]", 0.5),
    ("w_r[1]", core::f64::consts::PI / 20.0),
    ("w_r[2]", core::f64::consts::PI / 20.0),
    ("w_r[3]", core::f64::consts::PI / 20.0),
];

/// Start values with a parameter set applied (see [`fmu_runtime::vars::with_set`]).
pub fn with_set(values: Vec<f64>, set: ParameterSet) -> Vec<f64> {
    fmu_runtime::vars::with_set(&VARIABLES, values, set)
}
