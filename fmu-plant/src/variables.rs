//! The plant's variable table: the one source of truth for its model description, its
//! start values and its value references. The index constants below are looked up by
//! name at compile time, so the model code cannot drift from the table.

use fmu_runtime::vars::{
    MemberKind, Terminal, TerminalMember, Variability::Fixed, Variability::Tunable, Variable, index_of, numbered,
};

use crate::physics::{DEFAULT_DEAD_ZONE, DEFAULT_EFFECTIVENESS, DEFAULT_J0, DEFAULT_RATE_MAX, DEFAULT_STUCK};

const RAD: Option<&str> = Some("rad");
const RADS: Option<&str> = Some("rad/s");
const NM: Option<&str> = Some("N.m");
const NMS: Option<&str> = Some("N.m.s");
const M: Option<&str> = Some("m");
const MS: Option<&str> = Some("m/s");
const KGM2: Option<&str> = Some("kg.m2");
const PER_S: Option<&str> = Some("1/s");
const MS2: Option<&str> = Some("m/s2");
const RADS2: Option<&str> = Some("rad/s2");

/// `acos(1/sqrt(3))`, the skew angle of the pyramid, to the last bit of the `libm` value
/// (checked by a test against `physics::default_beta`).
pub const BETA: f64 = 0.955_316_618_124_509_2;

// ---- dependencies (ModelStructure: Knowns are the inputs and the 17 continuous states) ----
// Each list is what the equations of docs/MODEL.md §1 make the variable depend on, for
// generic values of the parameters (a coefficient that is 0 in a preset removes nothing
// from the lists). The Model Exchange derivatives use the unit quaternion q/|q| (§1.11),
// so whatever reads the attitude depends on all four components. `tests/tests/
// dependencies.rs` checks every list against the exact directional derivatives: zero
// exactly where no dependency is declared, and non-zero somewhere where one is.

const QUAT: &[&str] = &["q[1]", "q[2]", "q[3]", "q[4]"];
const GIMBALS: &[&str] = &["delta[1]", "delta[2]", "delta[3]", "delta[4]"];
/// `-J0 C(delta) delta_dot`: all four gimbal angles and commands (direct feedthrough; the
/// applied rate `delta_dot[k]` depends on its own gimbal's command only).
const TAU_CMG_DEPS: &[&str] = &[
    "delta[1]",
    "delta[2]",
    "delta[3]",
    "delta[4]",
    "delta_dot_cmd[1]",
    "delta_dot_cmd[2]",
    "delta_dot_cmd[3]",
    "delta_dot_cmd[4]",
];
/// `E(q) (I(t) nu2 + H(delta))`.
const L_EARTH_DEPS: &[&str] =
    &["q[1]", "q[2]", "q[3]", "q[4]", "nu2[1]", "nu2[2]", "nu2[3]", "delta[1]", "delta[2]", "delta[3]", "delta[4]"];
/// `E(q/|q|) nu1`.
const DER_ETA1: &[&str] = &["q[1]", "q[2]", "q[3]", "q[4]", "nu1[1]", "nu1[2]", "nu1[3]"];
/// `1/2 Omega(nu2) q + K_Q (1 - |q|^2) q`.
const DER_Q: &[&str] = &["q[1]", "q[2]", "q[3]", "q[4]", "nu2[1]", "nu2[2]", "nu2[3]"];
/// Surge: the mass matrix couples `u` with nothing; `X` and `-m (nu2 x nu1)_x` read
/// `u, v, w, q, r` and the thrust.
const DER_U: &[&str] = &["nu1[1]", "nu1[2]", "nu1[3]", "nu2[2]", "nu2[3]", "tau_u"];
/// Roll: `p` alone in the mass matrix; `K` (drag, restoring through `E32`), the
/// gyroscopic term `-(nu2 x (I nu2 + H))_x`, the CMG torque and `I'(t) p`.
const DER_P: &[&str] = &[
    "q[1]",
    "q[2]",
    "q[3]",
    "q[4]",
    "nu2[1]",
    "nu2[2]",
    "nu2[3]",
    "delta[1]",
    "delta[2]",
    "delta[3]",
    "delta[4]",
    "delta_dot_cmd[1]",
    "delta_dot_cmd[2]",
    "delta_dot_cmd[3]",
    "delta_dot_cmd[4]",
    "d_ext[1]",
];
/// Sway and yaw, coupled in the mass matrix (`Y_rd`, `N_vd`): `Y` and `N` (no restoring
/// term), gyroscopic and CMG torques about z.
const DER_VR: &[&str] = &[
    "nu1[1]",
    "nu1[2]",
    "nu1[3]",
    "nu2[1]",
    "nu2[2]",
    "nu2[3]",
    "delta[1]",
    "delta[2]",
    "delta[3]",
    "delta[4]",
    "delta_dot_cmd[1]",
    "delta_dot_cmd[2]",
    "delta_dot_cmd[3]",
    "delta_dot_cmd[4]",
    "d_ext[3]",
];
/// Heave and pitch, coupled in the mass matrix (`Z_qd`, `M_wd`): `Z` and `M` (restoring
/// through `E31`), gyroscopic and CMG torques about y.
const DER_WQ: &[&str] = &[
    "q[1]",
    "q[2]",
    "q[3]",
    "q[4]",
    "nu1[1]",
    "nu1[2]",
    "nu1[3]",
    "nu2[1]",
    "nu2[2]",
    "nu2[3]",
    "delta[1]",
    "delta[2]",
    "delta[3]",
    "delta[4]",
    "delta_dot_cmd[1]",
    "delta_dot_cmd[2]",
    "delta_dot_cmd[3]",
    "delta_dot_cmd[4]",
    "d_ext[2]",
];

const fn coef(name: &'static str, start: f64, description: &'static str) -> Variable {
    Variable::parameter(name, Tunable, start, None, description)
}

const RAW: &[Variable] = &[
    // ---- inputs ----
    Variable::input(
        "delta_dot_cmd[1]",
        0.0,
        RADS,
        "Gimbal rate command, gimbal 1 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)",
    )
    .display("deg/s"),
    Variable::input(
        "delta_dot_cmd[2]",
        0.0,
        RADS,
        "Gimbal rate command, gimbal 2 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)",
    )
    .display("deg/s"),
    Variable::input(
        "delta_dot_cmd[3]",
        0.0,
        RADS,
        "Gimbal rate command, gimbal 3 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)",
    )
    .display("deg/s"),
    Variable::input(
        "delta_dot_cmd[4]",
        0.0,
        RADS,
        "Gimbal rate command, gimbal 4 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)",
    )
    .display("deg/s"),
    Variable::input("tau_u", 2.0, Some("N"), "Propeller thrust along body x"),
    Variable::input("d_ext[1]", 0.0, NM, "Extra external torque about body x, added to d(t)"),
    Variable::input("d_ext[2]", 0.0, NM, "Extra external torque about body y, added to d(t)"),
    Variable::input("d_ext[3]", 0.0, NM, "Extra external torque about body z, added to d(t)"),
    // ---- outputs: states ----
    Variable::output("eta1[1]", M, "Position north (earth frame, NED)").nominal(10.0),
    Variable::output("eta1[2]", M, "Position east (earth frame, NED)").nominal(10.0),
    Variable::output("eta1[3]", M, "Position down (earth frame, NED)").nominal(10.0),
    Variable::output("q[1]", None, "Attitude quaternion xi1 (body to earth, scalar last)"),
    Variable::output("q[2]", None, "Attitude quaternion xi2 (body to earth, scalar last)"),
    Variable::output("q[3]", None, "Attitude quaternion xi3 (body to earth, scalar last)"),
    Variable::output("q[4]", None, "Attitude quaternion eta, the scalar part"),
    Variable::output("nu1[1]", MS, "Surge velocity u (body frame)"),
    Variable::output("nu1[2]", MS, "Sway velocity v (body frame)"),
    Variable::output("nu1[3]", MS, "Heave velocity w (body frame)"),
    Variable::output("nu2[1]", RADS, "Roll rate p (body frame)").nominal(0.1).display("deg/s"),
    Variable::output("nu2[2]", RADS, "Pitch rate q (body frame)").nominal(0.1).display("deg/s"),
    Variable::output("nu2[3]", RADS, "Yaw rate r (body frame)").nominal(0.1).display("deg/s"),
    Variable::output("delta[1]", RAD, "Gimbal angle 1").display("deg"),
    Variable::output("delta[2]", RAD, "Gimbal angle 2").display("deg"),
    Variable::output("delta[3]", RAD, "Gimbal angle 3").display("deg"),
    Variable::output("delta[4]", RAD, "Gimbal angle 4").display("deg"),
    // ---- outputs: derived ----
    Variable::output("euler[1]", RAD, "Roll angle phi = atan2(E32, E33)").display("deg").depends_on(QUAT),
    Variable::output("euler[2]", RAD, "Pitch angle theta = -asin(E31)").display("deg").depends_on(QUAT),
    Variable::output("euler[3]", RAD, "Yaw angle psi = atan2(E21, E11)").display("deg").depends_on(QUAT),
    Variable::output("h_cmg[1]", NMS, "CMG cluster angular momentum H, body x").depends_on(GIMBALS),
    Variable::output("h_cmg[2]", NMS, "CMG cluster angular momentum H, body y").depends_on(GIMBALS),
    Variable::output("h_cmg[3]", NMS, "CMG cluster angular momentum H, body z").depends_on(GIMBALS),
    Variable::output("tau_cmg[1]", NM, "CMG torque on the vehicle -J0 C(delta) delta_dot, body x")
        .depends_on(TAU_CMG_DEPS),
    Variable::output("tau_cmg[2]", NM, "CMG torque on the vehicle -J0 C(delta) delta_dot, body y")
        .depends_on(TAU_CMG_DEPS),
    Variable::output("tau_cmg[3]", NM, "CMG torque on the vehicle -J0 C(delta) delta_dot, body z")
        .depends_on(TAU_CMG_DEPS),
    Variable::output("delta_dot[1]", RADS, "Applied gimbal rate 1 (after dead zone, clamp, effectiveness, stuck)")
        .display("deg/s")
        .depends_on(&["delta_dot_cmd[1]"]),
    Variable::output("delta_dot[2]", RADS, "Applied gimbal rate 2 (after dead zone, clamp, effectiveness, stuck)")
        .display("deg/s")
        .depends_on(&["delta_dot_cmd[2]"]),
    Variable::output("delta_dot[3]", RADS, "Applied gimbal rate 3 (after dead zone, clamp, effectiveness, stuck)")
        .display("deg/s")
        .depends_on(&["delta_dot_cmd[3]"]),
    Variable::output("delta_dot[4]", RADS, "Applied gimbal rate 4 (after dead zone, clamp, effectiveness, stuck)")
        .display("deg/s")
        .depends_on(&["delta_dot_cmd[4]"]),
    Variable::output("d[1]", NM, "Disturbance d(t) about body x (without d_ext)"),
    Variable::output("d[2]", NM, "Disturbance d(t) about body y (without d_ext)"),
    Variable::output("d[3]", NM, "Disturbance d(t) about body z (without d_ext)"),
    Variable::output("sing_measure", None, "Singular measure det(C C^T) of the CMG Jacobian (0 at a singularity)")
        .depends_on(GIMBALS),
    Variable::output("l_earth[1]", NMS, "Total angular momentum R(q)(I nu2 + H), earth x (rigid-body inertia only)")
        .depends_on(L_EARTH_DEPS),
    Variable::output("l_earth[2]", NMS, "Total angular momentum R(q)(I nu2 + H), earth y (rigid-body inertia only)")
        .depends_on(L_EARTH_DEPS),
    Variable::output("l_earth[3]", NMS, "Total angular momentum R(q)(I nu2 + H), earth z (rigid-body inertia only)")
        .depends_on(L_EARTH_DEPS),
    // ---- rigid body ----
    Variable::parameter("m", Tunable, 30.48, Some("kg"), "Vehicle mass").range(Some(1e-6), None),
    Variable::parameter("Ix", Tunable, 0.177, KGM2, "Rigid-body roll inertia (constant part)").range(Some(1e-9), None),
    Variable::parameter("Iy", Tunable, 3.45, KGM2, "Rigid-body pitch inertia (constant part)").range(Some(1e-9), None),
    Variable::parameter("Iz", Tunable, 3.45, KGM2, "Rigid-body yaw inertia (constant part)").range(Some(1e-9), None),
    Variable::parameter("h_meta", Tunable, 0.02, M, "Metacentric height h (= zG), restoring moment m g h"),
    Variable::parameter("g", Tunable, 9.8, Some("m/s2"), "Gravitational acceleration"),
    // ---- hydrodynamics (Prestero 2001, preset A) ----
    coef("X_ud", -0.930, "Surge added mass X_u-dot (kg)"),
    coef("X_uu", -1.62, "Surge drag X_u|u| (kg/m)"),
    coef("X_qq", -1.93, "X_qq, multiplies q^2 (kg.m)"),
    coef("X_rr", -1.93, "X_rr, multiplies r^2 (kg.m)"),
    coef("X_vr", 35.5, "X_vr (kg)"),
    coef("X_wq", -35.5, "X_wq (kg)"),
    coef("Y_vd", -35.5, "Sway added mass Y_v-dot (kg)"),
    coef("Y_rd", 1.93, "Y_r-dot (kg.m)"),
    coef("Y_vv", -1310.0, "Sway drag Y_v|v| (kg/m); preset B: -131"),
    coef("Y_rr", 0.632, "Y_r|r| (kg.m)"),
    coef("Y_uv", -28.6, "Y_uv (kg/m)"),
    coef("Y_ur", 5.22, "Y_ur (kg)"),
    coef("Y_wp", 35.5, "Y_wp (kg)"),
    coef("Y_pq", 1.93, "Y_pq (kg.m)"),
    coef("Z_wd", -35.5, "Heave added mass Z_w-dot (kg)"),
    coef("Z_qd", -1.93, "Z_q-dot (kg.m)"),
    coef("Z_uw", -28.6, "Z_uw (kg/m)"),
    coef("Z_ww", -131.0, "Heave drag Z_w|w| (kg/m)"),
    coef("Z_qq", -0.632, "Z_q|q| (kg.m)"),
    coef("Z_uq", -5.22, "Z_uq (kg)"),
    coef("Z_vp", -35.5, "Z_vp (kg)"),
    coef("Z_rp", 1.93, "Z_rp (kg.m)"),
    coef("K_pd", -0.0704, "Roll added inertia K_p-dot (kg.m2); preset B: -0.0141"),
    coef("K_pp", -0.130, "Roll drag K_p|p| (kg.m2); preset B: -0.0013"),
    coef("M_wd", -1.93, "M_w-dot (kg.m)"),
    coef("M_qd", -4.88, "Pitch added inertia M_q-dot (kg.m2)"),
    coef("M_ww", 3.18, "M_w|w| (kg)"),
    coef("M_qq", -188.0, "Pitch drag M_q|q| (kg.m2); preset B: -9.40"),
    coef("M_uq", -2.00, "M_uq (kg.m)"),
    coef("M_vp", -1.93, "M_vp (kg.m)"),
    coef("M_rp", 4.86, "M_rp (kg.m2)"),
    coef("N_vd", 1.93, "N_v-dot (kg.m)"),
    coef("N_rd", -4.88, "Yaw added inertia N_r-dot (kg.m2)"),
    coef("N_uv", -24.0, "N_uv (kg)"),
    coef("N_vv", -3.18, "N_v|v| (kg)"),
    coef("N_rr", -94.0, "Yaw drag N_r|r| (kg.m2); preset B: -9.40"),
    coef("N_wp", -1.93, "N_wp (kg.m)"),
    coef("N_ur", -2.00, "N_ur (kg.m)"),
    // ---- CMG cluster ----
    Variable::parameter(
        "J0",
        Fixed,
        DEFAULT_J0,
        NMS,
        "Angular momentum of each gyro (see docs/MOMENTUM.md for the sizing)",
    )
    .range(Some(0.0), None),
    Variable::parameter("beta", Fixed, BETA, RAD, "Pyramid skew angle, acos(1/sqrt 3)").display("deg"),
    Variable::parameter(
        "rate_max",
        Tunable,
        DEFAULT_RATE_MAX,
        RADS,
        "Gimbal rate limit; commands are clamped to +-rate_max",
    )
    .display("deg/s")
    .range(Some(0.0), None),
    // ---- disturbance d(t) = c_sig .* sign(nu2) + a_d .* sin(w_d t) (Case 1 defaults) ----
    Variable::parameter("c_sig[1]", Tunable, 0.0, NM, "Sign-disturbance amplitude, x (Case 2: 0.1)"),
    Variable::parameter("c_sig[2]", Tunable, 0.0, NM, "Sign-disturbance amplitude, y (Case 2: 0.1)"),
    Variable::parameter("c_sig[3]", Tunable, 0.0, NM, "Sign-disturbance amplitude, z (Case 2: 0.1)"),
    Variable::parameter("a_d[1]", Tunable, 1.0, NM, "Sinusoidal disturbance amplitude, x"),
    Variable::parameter("a_d[2]", Tunable, 1.0, NM, "Sinusoidal disturbance amplitude, y (Case 2: 2)"),
    Variable::parameter("a_d[3]", Tunable, 1.0, NM, "Sinusoidal disturbance amplitude, z (Case 2: 3)"),
    Variable::parameter("w_d[1]", Tunable, 0.1, RADS, "Sinusoidal disturbance frequency, x"),
    Variable::parameter("w_d[2]", Tunable, 0.2, RADS, "Sinusoidal disturbance frequency, y"),
    Variable::parameter("w_d[3]", Tunable, 0.3, RADS, "Sinusoidal disturbance frequency, z"),
    // ---- time-varying inertia I(t) = diag(I) + diag(a_I .* sin(w_I t)) ----
    Variable::parameter("a_I[1]", Fixed, 0.0, KGM2, "Inertia variation amplitude, x (Case 2: 0.1)"),
    Variable::parameter("a_I[2]", Fixed, 0.0, KGM2, "Inertia variation amplitude, y (Case 2: 0.2)"),
    Variable::parameter("a_I[3]", Fixed, 0.0, KGM2, "Inertia variation amplitude, z (Case 2: 0.3)"),
    Variable::parameter("w_I[1]", Fixed, 0.1, RADS, "Inertia variation frequency, x"),
    Variable::parameter("w_I[2]", Fixed, 0.2, RADS, "Inertia variation frequency, y"),
    Variable::parameter("w_I[3]", Fixed, 0.3, RADS, "Inertia variation frequency, z"),
    // ---- initial state ----
    Variable::parameter("eta1_0[1]", Fixed, 0.0, M, "Initial position north"),
    Variable::parameter("eta1_0[2]", Fixed, 0.0, M, "Initial position east"),
    Variable::parameter("eta1_0[3]", Fixed, 0.0, M, "Initial position down"),
    Variable::parameter("q_0[1]", Fixed, 0.0, None, "Initial attitude quaternion xi1 (normalised at initialization)"),
    Variable::parameter("q_0[2]", Fixed, 0.0, None, "Initial attitude quaternion xi2"),
    Variable::parameter("q_0[3]", Fixed, 0.0, None, "Initial attitude quaternion xi3"),
    Variable::parameter("q_0[4]", Fixed, 1.0, None, "Initial attitude quaternion eta (scalar)"),
    Variable::parameter("nu1_0[1]", Fixed, 0.0, MS, "Initial surge velocity"),
    Variable::parameter("nu1_0[2]", Fixed, 0.0, MS, "Initial sway velocity"),
    Variable::parameter("nu1_0[3]", Fixed, 0.0, MS, "Initial heave velocity"),
    Variable::parameter("nu2_0[1]", Fixed, 0.0, RADS, "Initial roll rate").display("deg/s"),
    Variable::parameter("nu2_0[2]", Fixed, 0.0, RADS, "Initial pitch rate").display("deg/s"),
    Variable::parameter("nu2_0[3]", Fixed, 0.0, RADS, "Initial yaw rate").display("deg/s"),
    Variable::parameter("delta_0[1]", Fixed, 0.0, RAD, "Initial gimbal angle 1").display("deg"),
    Variable::parameter("delta_0[2]", Fixed, 0.0, RAD, "Initial gimbal angle 2").display("deg"),
    Variable::parameter("delta_0[3]", Fixed, 0.0, RAD, "Initial gimbal angle 3").display("deg"),
    Variable::parameter("delta_0[4]", Fixed, 0.0, RAD, "Initial gimbal angle 4").display("deg"),
    // ---- integrator ----
    Variable::parameter(
        "h_max",
        Tunable,
        0.001,
        Some("s"),
        "Longest internal RK4 step; each communication step is split into ceil(H/h_max) equal steps",
    )
    .range(Some(1e-7), Some(1.0)),
    // ---- actuator faults (tunable, so a master can inject them mid-run; defaults: none).
    // Applied in this order: dead zone, clamp to +-rate_max, effectiveness, stuck. Placed
    // last so that the value references of the older variables do not move. ----
    Variable::parameter(
        "dead_zone",
        Tunable,
        DEFAULT_DEAD_ZONE,
        RADS,
        "Gimbal dead zone: |cmd| <= dead_zone gives no rate, larger commands give cmd - sign(cmd)*dead_zone",
    )
    .display("deg/s")
    .range(Some(0.0), None),
    Variable::parameter(
        "effectiveness[1]",
        Tunable,
        DEFAULT_EFFECTIVENESS[0],
        None,
        "Gimbal-rate effectiveness, gimbal 1: applied rate = effectiveness * clamp(dead-zoned cmd)",
    )
    .range(Some(0.0), Some(1.0)),
    Variable::parameter(
        "effectiveness[2]",
        Tunable,
        DEFAULT_EFFECTIVENESS[1],
        None,
        "Gimbal-rate effectiveness, gimbal 2: applied rate = effectiveness * clamp(dead-zoned cmd)",
    )
    .range(Some(0.0), Some(1.0)),
    Variable::parameter(
        "effectiveness[3]",
        Tunable,
        DEFAULT_EFFECTIVENESS[2],
        None,
        "Gimbal-rate effectiveness, gimbal 3: applied rate = effectiveness * clamp(dead-zoned cmd)",
    )
    .range(Some(0.0), Some(1.0)),
    Variable::parameter(
        "effectiveness[4]",
        Tunable,
        DEFAULT_EFFECTIVENESS[3],
        None,
        "Gimbal-rate effectiveness, gimbal 4: applied rate = effectiveness * clamp(dead-zoned cmd)",
    )
    .range(Some(0.0), Some(1.0)),
    Variable::bool_parameter(
        "stuck[1]",
        Tunable,
        DEFAULT_STUCK[0],
        "Gimbal 1 stuck: its applied rate is 0 whatever the command",
    ),
    Variable::bool_parameter(
        "stuck[2]",
        Tunable,
        DEFAULT_STUCK[1],
        "Gimbal 2 stuck: its applied rate is 0 whatever the command",
    ),
    Variable::bool_parameter(
        "stuck[3]",
        Tunable,
        DEFAULT_STUCK[2],
        "Gimbal 3 stuck: its applied rate is 0 whatever the command",
    ),
    Variable::bool_parameter(
        "stuck[4]",
        Tunable,
        DEFAULT_STUCK[3],
        "Gimbal 4 stuck: its applied rate is 0 whatever the command",
    ),
    // ---- state derivatives (Model Exchange; in Co-Simulation the same right-hand side at
    // the communication point). Appended last, so that no older value reference moves; their
    // order is the order of the continuous-state vector. ----
    Variable::derivative("der(eta1[1])", "eta1[1]", MS, "d/dt of eta1[1]").depends_on(DER_ETA1),
    Variable::derivative("der(eta1[2])", "eta1[2]", MS, "d/dt of eta1[2]").depends_on(DER_ETA1),
    Variable::derivative("der(eta1[3])", "eta1[3]", MS, "d/dt of eta1[3]").depends_on(DER_ETA1),
    Variable::derivative("der(q[1])", "q[1]", PER_S, "d/dt of q[1]").depends_on(DER_Q),
    Variable::derivative("der(q[2])", "q[2]", PER_S, "d/dt of q[2]").depends_on(DER_Q),
    Variable::derivative("der(q[3])", "q[3]", PER_S, "d/dt of q[3]").depends_on(DER_Q),
    Variable::derivative("der(q[4])", "q[4]", PER_S, "d/dt of q[4]").depends_on(DER_Q),
    Variable::derivative("der(nu1[1])", "nu1[1]", MS2, "d/dt of nu1[1]").depends_on(DER_U),
    Variable::derivative("der(nu1[2])", "nu1[2]", MS2, "d/dt of nu1[2]").depends_on(DER_VR),
    Variable::derivative("der(nu1[3])", "nu1[3]", MS2, "d/dt of nu1[3]").depends_on(DER_WQ),
    Variable::derivative("der(nu2[1])", "nu2[1]", RADS2, "d/dt of nu2[1]").depends_on(DER_P),
    Variable::derivative("der(nu2[2])", "nu2[2]", RADS2, "d/dt of nu2[2]").depends_on(DER_WQ),
    Variable::derivative("der(nu2[3])", "nu2[3]", RADS2, "d/dt of nu2[3]").depends_on(DER_VR),
    Variable::derivative("der(delta[1])", "delta[1]", RADS, "d/dt of delta[1], the applied gimbal rate 1")
        .depends_on(&["delta_dot_cmd[1]"]),
    Variable::derivative("der(delta[2])", "delta[2]", RADS, "d/dt of delta[2], the applied gimbal rate 2")
        .depends_on(&["delta_dot_cmd[2]"]),
    Variable::derivative("der(delta[3])", "delta[3]", RADS, "d/dt of delta[3], the applied gimbal rate 3")
        .depends_on(&["delta_dot_cmd[3]"]),
    Variable::derivative("der(delta[4])", "delta[4]", RADS, "d/dt of delta[4], the applied gimbal rate 4")
        .depends_on(&["delta_dot_cmd[4]"]),
];

/// Number of variables.
pub const N: usize = RAW.len();

/// The table, value references numbered by position.
pub static VARIABLES: [Variable; N] = numbered::<N>(RAW);

const fn at(name: &str) -> usize {
    index_of(RAW, name)
}

// First index of each group (the groups are contiguous in the table).
pub const DELTA_DOT_CMD: usize = at("delta_dot_cmd[1]");
pub const TAU_U: usize = at("tau_u");
pub const D_EXT: usize = at("d_ext[1]");
pub const ETA1: usize = at("eta1[1]");
pub const Q: usize = at("q[1]");
pub const NU1: usize = at("nu1[1]");
pub const NU2: usize = at("nu2[1]");
pub const DELTA: usize = at("delta[1]");
pub const EULER: usize = at("euler[1]");
pub const H_CMG: usize = at("h_cmg[1]");
pub const TAU_CMG: usize = at("tau_cmg[1]");
pub const DELTA_DOT: usize = at("delta_dot[1]");
pub const D: usize = at("d[1]");
pub const SING_MEASURE: usize = at("sing_measure");
pub const L_EARTH: usize = at("l_earth[1]");
pub const MASS: usize = at("m");
pub const X_UD: usize = at("X_ud");
pub const J0: usize = at("J0");
pub const BETA_P: usize = at("beta");
pub const RATE_MAX: usize = at("rate_max");
pub const C_SIG: usize = at("c_sig[1]");
pub const A_D: usize = at("a_d[1]");
pub const W_D: usize = at("w_d[1]");
pub const A_I: usize = at("a_I[1]");
pub const W_I: usize = at("w_I[1]");
pub const ETA1_0: usize = at("eta1_0[1]");
pub const Q_0: usize = at("q_0[1]");
pub const NU1_0: usize = at("nu1_0[1]");
pub const NU2_0: usize = at("nu2_0[1]");
pub const DELTA_0: usize = at("delta_0[1]");
pub const H_MAX: usize = at("h_max");
/// The first state derivative, `der(eta1[1])`; the 17 follow in state order.
pub const DER: usize = at("der(eta1[1])");
pub const DEAD_ZONE: usize = at("dead_zone");
pub const EFFECTIVENESS: usize = at("effectiveness[1]");
pub const STUCK: usize = at("stuck[1]");

// ---- terminals of the FMI 3.0 edition (terminalsAndIcons.xml), by FMI 3.0 variable name ----

/// A member of a terminal under its variable's own name: the plant's and the controller's
/// terminals connect member by member through these names (matching rule `bus`).
const fn signal(name: &'static str) -> TerminalMember {
    TerminalMember { variable: name, member: name, kind: MemberKind::Signal }
}

/// `terminalKind` of the measurement bus: plant outputs to controller inputs.
pub const MEASUREMENT_KIND: &str = "org.auvcmg.measurement";
/// `terminalKind` of the command bus: controller outputs to plant inputs.
pub const COMMAND_KIND: &str = "org.auvcmg.command";

/// The plant's terminals: the measured states it gives the controller, the gimbal-rate
/// command it takes (the wiring of the closed loop, ARCHITECTURE.md).
pub const TERMINALS: &[Terminal] = &[
    Terminal {
        name: "measurement",
        kind: MEASUREMENT_KIND,
        description: "The measured states for the attitude controller: attitude quaternion q, body velocities \
                      nu1 and nu2, gimbal angles delta (outputs)",
        members: &[signal("q"), signal("nu1"), signal("nu2"), signal("delta")],
    },
    Terminal {
        name: "command",
        kind: COMMAND_KIND,
        description: "The gimbal-rate command delta_dot_cmd from the attitude controller (input)",
        members: &[signal("delta_dot_cmd")],
    },
];

pub use fmu_runtime::vars::ParameterSet;

/// docs/MODEL.md §1.1 preset B: the physically consistent reading of Prestero's table (hull
/// symmetry Y_vv = Z_ww; K_pd that reproduces Prestero's M_rp).
pub const PRESET_B: ParameterSet =
    &[("Y_vv", -131.0), ("K_pd", -0.0141), ("K_pp", -0.0013), ("M_qq", -9.40), ("N_rr", -9.40)];

/// The plant settings of the paper's Case 2 (docs/MODEL.md §1.2): sign disturbance 0.1, larger
/// sinusoidal amplitudes, time-varying inertia.
pub const CASE2: ParameterSet = &[
    ("c_sig[1]", 0.1),
    ("c_sig[2]", 0.1),
    ("c_sig[3]", 0.1),
    ("a_d[1]", 1.0),
    ("a_d[2]", 2.0),
    ("a_d[3]", 3.0),
    ("w_d[1]", 0.1),
    ("w_d[2]", 0.2),
    ("w_d[3]", 0.3),
    ("a_I[1]", 0.1),
    ("a_I[2]", 0.2),
    ("a_I[3]", 0.3),
    ("w_I[1]", 0.1),
    ("w_I[2]", 0.2),
    ("w_I[3]", 0.3),
];

/// One actuator-fault case of the closed-loop fault tests: the plant parameters `set` from
/// the start (before Initialization Mode), and `later = Some((t, set))` applied by the
/// master at communication point `t` (before the step from `t`) on top of them. Boolean
/// parameters (`stuck[k]`) are written as 0.0 / 1.0, as the runtime stores them.
///
/// The native test (`fmu-controller/tests/faults.rs`) and the one through the packaged
/// FMUs' C ABI (`tests/tests/faults_fmu.rs`) both run exactly these cases.
#[derive(Clone, Copy, Debug)]
pub struct FaultCase {
    pub name: &'static str,
    pub set: ParameterSet,
    pub later: Option<(f64, ParameterSet)>,
}

/// Gimbal 1 stuck (switched on mid-run in two of the cases).
pub const STUCK_1: ParameterSet = &[("stuck[1]", 1.0)];

/// The actuator-fault cases (issue "Reliability", item 6), in the order they are reported.
pub const FAULT_CASES: [FaultCase; 6] = [
    FaultCase { name: "no fault", set: &[], later: None },
    FaultCase { name: "gimbal 1 stuck from t = 5 s", set: &[], later: Some((5.0, STUCK_1)) },
    FaultCase {
        name: "effectiveness 0.5, all gimbals",
        set: &[
            ("effectiveness[1]", 0.5),
            ("effectiveness[2]", 0.5),
            ("effectiveness[3]", 0.5),
            ("effectiveness[4]", 0.5),
        ],
        later: None,
    },
    FaultCase { name: "effectiveness 0 on gimbal 2", set: &[("effectiveness[2]", 0.0)], later: None },
    FaultCase { name: "dead zone 0.05 rad/s", set: &[("dead_zone", 0.05)], later: None },
    FaultCase {
        name: "all combined",
        set: &[
            ("effectiveness[1]", 0.5),
            ("effectiveness[2]", 0.0),
            ("effectiveness[3]", 0.5),
            ("effectiveness[4]", 0.5),
            ("dead_zone", 0.05),
        ],
        later: Some((5.0, STUCK_1)),
    },
];

impl FaultCase {
    /// The start values with this case's parameters applied: `set`, and `later` too when
    /// `switched` (its communication point has been reached).
    pub fn values(&self, start: Vec<f64>, switched: bool) -> Vec<f64> {
        let v = with_set(start, self.set);
        match self.later {
            Some((_, later)) if switched => with_set(v, later),
            _ => v,
        }
    }

    /// The index of the communication point of `later` for a step `h`, if any.
    pub fn later_index(&self, h: f64) -> Option<usize> {
        self.later.map(|(t, _)| (t / h).round() as usize)
    }
}

/// Start values with a parameter set applied (see [`fmu_runtime::vars::with_set`]).
pub fn with_set(values: Vec<f64>, set: ParameterSet) -> Vec<f64> {
    fmu_runtime::vars::with_set(&VARIABLES, values, set)
}
