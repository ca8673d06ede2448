//! The plant as an FMI model: the glue between the variable table and [`crate::physics`].

use fmu_runtime::Model;
use fmu_runtime::vars::{DefaultExperiment, ModelExchangeInfo, ModelInfo, Terminal, Variable};

use crate::physics::{self, Inputs, NX, Params};
use crate::variables::{self as v, VARIABLES};

/// Number of model states: the 17 continuous states and the 3 latched signs of `nu2`.
pub const NS: usize = NX + 3;

/// The AUV + CMG plant: its 17 continuous states and its 3 discrete ones, the signs of
/// `nu2` that multiply `c_sig` in the disturbance (docs/MODEL.md §1.11). Everything else
/// lives in the runtime's values.
///
/// The latched signs: in Co-Simulation they are `sign0(nu2)` of the state at the
/// communication point (set after every step), so the outputs equal those computed from
/// `sign0(nu2)` directly, and the steps, which evaluate `sign0` at every RK4 stage, do not
/// read them; in Model Exchange they change only in Event Mode (`fmi2NewDiscreteStates`),
/// where the event indicators put the master.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    /// `[x (17 continuous states, layout at physics::NX), sgn (3 latched signs)]`.
    s: [f64; NS],
    /// The parameters, read from the values when built and on `parameters_changed`.
    p: Params,
}

/// Names of the 20 model states, for error messages.
pub const STATE_NAMES: [&str; NS] = [
    "eta1[1]",
    "eta1[2]",
    "eta1[3]",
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
    "sign(nu2[1])",
    "sign(nu2[2])",
    "sign(nu2[3])",
];

impl Plant {
    /// The continuous states.
    pub fn x(&self) -> &[f64; NX] {
        self.s.first_chunk::<NX>().expect("NX < NS")
    }
    fn x_mut(&mut self) -> &mut [f64; NX] {
        self.s.first_chunk_mut::<NX>().expect("NX < NS")
    }
    /// The latched signs of `nu2`.
    pub fn sgn(&self) -> &[f64; 3] {
        self.s.last_chunk::<3>().expect("3 < NS")
    }
    fn from_state(x: [f64; NX], p: Params) -> Self {
        let mut s = [0.0; NS];
        s[..NX].copy_from_slice(&x);
        s[NX..].copy_from_slice(&physics::latch_sign(&x));
        Plant { s, p }
    }
}

use fmu_runtime::vars::array_at as arr;

/// Reads the physical parameters from the values (by name, resolved at compile time).
pub fn params_from(values: &[f64]) -> Params {
    const fn at(name: &str) -> usize {
        fmu_runtime::vars::index_of(&VARIABLES, name)
    }
    let g = |i: usize| values[i];
    Params {
        m: g(v::MASS),
        ix: g(const { at("Ix") }),
        iy: g(const { at("Iy") }),
        iz: g(const { at("Iz") }),
        h_meta: g(const { at("h_meta") }),
        g: g(const { at("g") }),
        x_ud: g(const { at("X_ud") }),
        x_uu: g(const { at("X_uu") }),
        x_qq: g(const { at("X_qq") }),
        x_rr: g(const { at("X_rr") }),
        x_vr: g(const { at("X_vr") }),
        x_wq: g(const { at("X_wq") }),
        y_vd: g(const { at("Y_vd") }),
        y_rd: g(const { at("Y_rd") }),
        y_vv: g(const { at("Y_vv") }),
        y_rr: g(const { at("Y_rr") }),
        y_uv: g(const { at("Y_uv") }),
        y_ur: g(const { at("Y_ur") }),
        y_wp: g(const { at("Y_wp") }),
        y_pq: g(const { at("Y_pq") }),
        z_wd: g(const { at("Z_wd") }),
        z_qd: g(const { at("Z_qd") }),
        z_uw: g(const { at("Z_uw") }),
        z_ww: g(const { at("Z_ww") }),
        z_qq: g(const { at("Z_qq") }),
        z_uq: g(const { at("Z_uq") }),
        z_vp: g(const { at("Z_vp") }),
        z_rp: g(const { at("Z_rp") }),
        k_pd: g(const { at("K_pd") }),
        k_pp: g(const { at("K_pp") }),
        m_wd: g(const { at("M_wd") }),
        m_qd: g(const { at("M_qd") }),
        m_ww: g(const { at("M_ww") }),
        m_qq: g(const { at("M_qq") }),
        m_uq: g(const { at("M_uq") }),
        m_vp: g(const { at("M_vp") }),
        m_rp: g(const { at("M_rp") }),
        n_vd: g(const { at("N_vd") }),
        n_rd: g(const { at("N_rd") }),
        n_uv: g(const { at("N_uv") }),
        n_vv: g(const { at("N_vv") }),
        n_rr: g(const { at("N_rr") }),
        n_wp: g(const { at("N_wp") }),
        n_ur: g(const { at("N_ur") }),
        j0: g(v::J0),
        beta: g(v::BETA_P),
        rate_max: g(v::RATE_MAX),
        dead_zone: g(v::DEAD_ZONE),
        effectiveness: arr(values, v::EFFECTIVENESS),
        // Booleans are stored as 0.0 / 1.0.
        stuck: arr::<4>(values, v::STUCK).map(|b| b != 0.0),
        c_sig: arr(values, v::C_SIG),
        a_d: arr(values, v::A_D),
        w_d: arr(values, v::W_D),
        a_i: arr(values, v::A_I),
        w_i: arr(values, v::W_I),
    }
}

/// Reads the inputs from the values.
pub fn inputs_from(values: &[f64]) -> Inputs {
    Inputs { delta_dot_cmd: arr(values, v::DELTA_DOT_CMD), tau_u: values[v::TAU_U], d_ext: arr(values, v::D_EXT) }
}

/// The initial state from the `*_0` parameters; the quaternion is normalised.
pub fn initial_state(values: &[f64]) -> Result<[f64; NX], String> {
    let mut x = [0.0; NX];
    x[physics::I_POS..physics::I_POS + 3].copy_from_slice(&values[v::ETA1_0..v::ETA1_0 + 3]);
    let q: [f64; 4] = arr(values, v::Q_0);
    let norm = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if norm.is_nan() || norm <= 1e-6 {
        return Err(format!("initial quaternion q_0 = {q:?} has norm {norm}, cannot be normalised"));
    }
    for k in 0..4 {
        x[physics::I_QUAT + k] = q[k] / norm;
    }
    x[physics::I_NU1..physics::I_NU1 + 3].copy_from_slice(&values[v::NU1_0..v::NU1_0 + 3]);
    x[physics::I_NU2..physics::I_NU2 + 3].copy_from_slice(&values[v::NU2_0..v::NU2_0 + 3]);
    x[physics::I_DELTA..physics::I_DELTA + 4].copy_from_slice(&values[v::DELTA_0..v::DELTA_0 + 4]);
    Ok(x)
}

impl Model for Plant {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "AuvCmgPlant",
        description: "REMUS-class AUV in 6 DOF (Prestero hydrodynamics, metacentric restoring moment, disturbances, time-varying inertia) with an internal pyramid cluster of four single-gimbal control moment gyros",
        author: "auv-cmg-fmu developers",
        version: env!("CARGO_PKG_VERSION"),
        copyright: "auv-cmg-fmu developers",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 60.0, tolerance: 1e-6, step_size: 0.001 },
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: true,
        // One event indicator per axis of the sign disturbance (docs/MODEL.md §1.11).
        model_exchange: Some(ModelExchangeInfo { number_of_event_indicators: 3 }),
    };
    // This project's magic numbers, the same for both of its FMUs (the GUID tells their
    // states apart): "AUVCMGFM" marks a live instance, "AUVCMGST" an FMU state.
    const INSTANCE_MAGIC: [u8; 8] = *b"AUVCMGFM";
    const STATE_MAGIC: [u8; 8] = *b"AUVCMGST";

    const TERMINALS: &'static [Terminal] = v::TERMINALS;

    const STATE_OUTPUTS: &'static [(usize, usize, usize)] = &[
        (v::ETA1, physics::I_POS, 3),
        (v::Q, physics::I_QUAT, 4),
        (v::NU1, physics::I_NU1, 3),
        (v::NU2, physics::I_NU2, 3),
        (v::DELTA, physics::I_DELTA, 4),
    ];

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn state_names() -> &'static [&'static str] {
        &STATE_NAMES
    }

    fn new(values: &[f64], _start_time: f64) -> Result<Self, String> {
        Ok(Plant::from_state(initial_state(values)?, params_from(values)))
    }

    fn do_step(&mut self, values: &[f64], t: f64, h: f64) -> Result<(), String> {
        let h_max = values[v::H_MAX];
        // At most MAX_SUBSTEPS internal steps (about 5 s of CPU time), so that an absurd
        // communication step fails at once instead of hanging the host.
        fmu_runtime::substeps::check_substeps(h, h_max, "h_max")?;
        let u = inputs_from(values);
        let p = self.p;
        physics::advance(&p, t, self.x_mut(), &u, h, h_max);
        let sgn = physics::latch_sign(self.x());
        self.s[NX..].copy_from_slice(&sgn);
        Ok(())
    }

    fn outputs(&self, values: &mut [f64], t: f64) {
        let u = inputs_from(values);
        let o = physics::outputs_with_sign(&self.p, t, self.x(), &u, self.sgn());
        let dx = physics::me_derivatives(&self.p, t, self.x(), &u, self.sgn());
        values[v::DER..v::DER + NX].copy_from_slice(&dx);
        write_outputs(values, self.x(), &o);
    }

    fn parameters_changed(&mut self, values: &[f64]) {
        self.p = params_from(values);
    }

    fn states(&self) -> &[f64] {
        &self.s
    }

    fn set_states(&mut self, states: &[f64]) {
        self.s.copy_from_slice(states);
    }

    fn continuous_states(&self) -> &[f64] {
        self.x()
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.s[..NX].copy_from_slice(x);
    }

    fn event_indicators(&self, _values: &[f64], _t: f64, z: &mut [f64]) {
        z.copy_from_slice(&physics::me_event_indicators(&self.p, self.x(), self.sgn()));
    }

    fn update_discrete_states(&mut self, values: &[f64], t: f64) -> bool {
        let new = physics::event_sign(&self.p, t, self.x(), &inputs_from(values), self.sgn());
        let changed = new.iter().zip(self.sgn()).any(|(a, b)| a.to_bits() != b.to_bits());
        self.s[NX..].copy_from_slice(&new);
        changed
    }

    fn directional_derivative(&self, values: &[f64], t: f64, seed: &[f64], tangent: &mut [f64]) {
        let u = inputs_from(values);
        let du = inputs_from(seed);
        let mut dx = [0.0; NX];
        for &(v0, i0, n) in Self::STATE_OUTPUTS {
            dx[i0..i0 + n].copy_from_slice(&seed[v0..v0 + n]);
        }
        let jvp = physics::me_jvp(&self.p, t, self.x(), &u, self.sgn(), &dx, &du);
        tangent[v::DER..v::DER + NX].copy_from_slice(&jvp.tangent.derivatives);
        write_outputs(tangent, &dx, &jvp.tangent.outputs);
    }
}

/// Writes the outputs (the states and the derived quantities `o`) into `values`; used for
/// the values and, with the tangents, for the directional derivatives.
fn write_outputs(values: &mut [f64], x: &[f64; NX], o: &physics::Outputs) {
    values[v::ETA1..v::ETA1 + 3].copy_from_slice(&x[physics::I_POS..physics::I_POS + 3]);
    values[v::Q..v::Q + 4].copy_from_slice(&x[physics::I_QUAT..physics::I_QUAT + 4]);
    values[v::NU1..v::NU1 + 3].copy_from_slice(&x[physics::I_NU1..physics::I_NU1 + 3]);
    values[v::NU2..v::NU2 + 3].copy_from_slice(&x[physics::I_NU2..physics::I_NU2 + 3]);
    values[v::DELTA..v::DELTA + 4].copy_from_slice(&x[physics::I_DELTA..physics::I_DELTA + 4]);
    values[v::EULER..v::EULER + 3].copy_from_slice(&o.euler);
    values[v::H_CMG..v::H_CMG + 3].copy_from_slice(&o.h_cmg);
    values[v::TAU_CMG..v::TAU_CMG + 3].copy_from_slice(&o.tau_cmg);
    values[v::DELTA_DOT..v::DELTA_DOT + 4].copy_from_slice(&o.delta_dot);
    values[v::D..v::D + 3].copy_from_slice(&o.d);
    values[v::SING_MEASURE] = o.sing_measure;
    values[v::L_EARTH..v::L_EARTH + 3].copy_from_slice(&o.l_earth);
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_runtime::vars::{ParameterSet, check_table};

    /// The runtime copies `STATE_OUTPUTS` from the states for reads of those outputs only;
    /// `outputs` must write the same numbers, and the blocks must name output variables.
    #[test]
    fn state_outputs_are_what_outputs_writes() {
        let cmd: ParameterSet = &[("delta_dot_cmd[1]", 0.3), ("delta_dot_cmd[3]", -0.2)];
        let values = v::with_set(fmu_runtime::start_values::<Plant>(), cmd);
        let mut plant = Plant::new(&values, 0.0).unwrap();
        for k in 0..5 {
            plant.do_step(&values, k as f64 * 0.01, 0.01).unwrap();
        }
        let mut full = values.clone();
        plant.outputs(&mut full, 0.05);
        let mut covered = 0;
        for &(v0, i0, n) in Plant::STATE_OUTPUTS {
            for k in 0..n {
                assert_eq!(full[v0 + k].to_bits(), plant.states()[i0 + k].to_bits(), "{}", VARIABLES[v0 + k].name);
                assert_eq!(VARIABLES[v0 + k].causality, fmu_runtime::vars::Causality::Output);
                covered += 1;
            }
        }
        assert_eq!(covered, physics::NX, "every continuous state is an output");
    }

    #[test]
    fn table_is_sound() {
        assert_eq!(check_table(&VARIABLES), Vec::<String>::new());
    }

    #[test]
    fn fmi3_arrays_and_terminals_are_sound() {
        assert_eq!(fmu_runtime::xml3::check_table3(&VARIABLES), Vec::<String>::new());
        assert_eq!(fmu_runtime::xml3::check_terminals(&VARIABLES, v::TERMINALS), Vec::<String>::new());
    }

    #[test]
    fn start_values_are_preset_a_case_1() {
        let values = fmu_runtime::start_values::<Plant>();
        assert_eq!(params_from(&values), Params::preset_a());
        assert_eq!(inputs_from(&values), Inputs { tau_u: 2.0, ..Inputs::default() });
        assert_eq!(crate::variables::BETA.to_bits(), physics::default_beta().to_bits());
    }

    #[test]
    fn parameter_sets_equal_the_physics_presets() {
        let start = fmu_runtime::start_values::<Plant>();
        assert_eq!(params_from(&v::with_set(start.clone(), v::PRESET_B)), Params::preset_b());
        assert_eq!(params_from(&v::with_set(start.clone(), v::CASE2)), Params::preset_a().case2());
        for (name, _) in v::PRESET_B.iter().chain(v::CASE2) {
            let var = VARIABLES.iter().find(|w| w.name == *name).unwrap();
            assert_eq!(var.causality, fmu_runtime::Causality::Parameter, "{name}");
        }
    }

    /// The fault parameters: tunable (so a master can inject a fault in StepComplete),
    /// Boolean `stuck`, ranges as documented, read into `Params`, and acting through the
    /// model: a gimbal stuck mid-run keeps its angle to the bit, `delta_dot` reports the
    /// applied rate (0), and `tau_cmg` is built from the applied rates.
    #[test]
    fn fault_parameters_reach_the_physics() {
        use fmu_runtime::{Causality, VarType, vars::Variability};
        for (i, var) in VARIABLES[v::DEAD_ZONE..v::STUCK + 4].iter().enumerate() {
            assert_eq!((var.causality, var.variability), (Causality::Parameter, Variability::Tunable), "{}", var.name);
            let want_ty = if i >= 5 { VarType::Boolean } else { VarType::Real };
            assert_eq!(var.ty, want_ty, "{}", var.name);
        }
        let dz = &VARIABLES[v::DEAD_ZONE];
        assert_eq!((dz.unit, dz.display_unit, dz.min, dz.max), (Some("rad/s"), Some("deg/s"), Some(0.0), None));
        for var in &VARIABLES[v::EFFECTIVENESS..v::EFFECTIVENESS + 4] {
            assert_eq!((var.start, var.min, var.max), (1.0, Some(0.0), Some(1.0)), "{}", var.name);
        }
        for var in &VARIABLES[v::STUCK..v::STUCK + 4] {
            assert_eq!(var.start, 0.0, "{}", var.name);
        }

        let mut values = fmu_runtime::start_values::<Plant>();
        values[v::DEAD_ZONE] = 0.05;
        values[v::EFFECTIVENESS..v::EFFECTIVENESS + 4].copy_from_slice(&[0.5, 1.0, 0.0, 0.25]);
        values[v::STUCK + 2] = 1.0;
        let p = params_from(&values);
        assert_eq!((p.dead_zone, p.effectiveness, p.stuck), (0.05, [0.5, 1.0, 0.0, 0.25], [false, false, true, false]));

        let mut values = fmu_runtime::start_values::<Plant>();
        values[v::DELTA_DOT_CMD..v::DELTA_DOT_CMD + 4].copy_from_slice(&[0.2, -0.3, 0.4, -0.5]);
        let mut plant = Plant::new(&values, 0.0).unwrap();
        let h = 0.01;
        for k in 0..10 {
            plant.do_step(&values, k as f64 * h, h).unwrap();
        }
        let before = *plant.x();
        values[v::STUCK] = 1.0; // fault injected at t = 0.1 s
        plant.parameters_changed(&values); // what the runtime does after a parameter is set
        for k in 10..20 {
            plant.do_step(&values, k as f64 * h, h).unwrap();
        }
        assert_eq!(plant.x()[physics::I_DELTA].to_bits(), before[physics::I_DELTA].to_bits());
        assert!(plant.x()[physics::I_DELTA + 1] < before[physics::I_DELTA + 1]);
        plant.outputs(&mut values, 0.2);
        assert_eq!(values[v::DELTA_DOT..v::DELTA_DOT + 4], [0.0, -0.3, 0.4, -0.5]);
        let p = params_from(&values);
        let delta: [f64; 4] = arr(&values, v::DELTA);
        let cd = physics::cmg_jacobian(p.beta, &delta);
        let rates = [0.0, -0.3, 0.4, -0.5];
        for r in 0..3 {
            let want = -p.j0 * (0..4).map(|j| cd[r][j] * rates[j]).sum::<f64>();
            assert!((values[v::TAU_CMG + r] - want).abs() < 1e-12, "tau_cmg[{}]", r + 1);
        }
    }

    #[test]
    fn group_offsets_name_contiguous_arrays() {
        let groups: &[(usize, &str, usize)] = &[
            (v::DELTA_DOT_CMD, "delta_dot_cmd", 4),
            (v::D_EXT, "d_ext", 3),
            (v::ETA1, "eta1", 3),
            (v::Q, "q", 4),
            (v::NU1, "nu1", 3),
            (v::NU2, "nu2", 3),
            (v::DELTA, "delta", 4),
            (v::EULER, "euler", 3),
            (v::H_CMG, "h_cmg", 3),
            (v::TAU_CMG, "tau_cmg", 3),
            (v::DELTA_DOT, "delta_dot", 4),
            (v::D, "d", 3),
            (v::L_EARTH, "l_earth", 3),
            (v::C_SIG, "c_sig", 3),
            (v::A_D, "a_d", 3),
            (v::W_D, "w_d", 3),
            (v::A_I, "a_I", 3),
            (v::W_I, "w_I", 3),
            (v::ETA1_0, "eta1_0", 3),
            (v::Q_0, "q_0", 4),
            (v::NU1_0, "nu1_0", 3),
            (v::NU2_0, "nu2_0", 3),
            (v::DELTA_0, "delta_0", 4),
            (v::EFFECTIVENESS, "effectiveness", 4),
            (v::STUCK, "stuck", 4),
        ];
        for &(start, base, len) in groups {
            for k in 0..len {
                assert_eq!(VARIABLES[start + k].name, format!("{base}[{}]", k + 1));
            }
        }
        // The continuous states are variables, in the order of their derivatives; the
        // latched signs are not variables (the output d shows them, times c_sig).
        for (i, name) in STATE_NAMES[..NX].iter().enumerate() {
            let der = &VARIABLES[v::DER + i];
            assert_eq!((der.name, der.derivative_of), (format!("der({name})").as_str(), Some(*name)));
        }
        for name in &STATE_NAMES[NX..] {
            assert!(!VARIABLES.iter().any(|w| w.name == *name), "{name}");
        }
    }

    /// The model's Model Exchange view of the state: the continuous states are the first 17
    /// model states; a step in Co-Simulation leaves the latch at `sign0(nu2)`, which the
    /// outputs use, so the disturbance output is `c_sig sign0(nu2) + a_d sin(w_d t)` as before.
    #[test]
    fn co_simulation_keeps_the_latch_at_the_sign_of_the_rates() {
        let values = v::with_set(fmu_runtime::start_values::<Plant>(), v::CASE2);
        let mut values = values;
        values[v::DELTA_DOT_CMD..v::DELTA_DOT_CMD + 4].copy_from_slice(&[0.3, -0.2, 0.1, 0.4]);
        let mut plant = Plant::new(&values, 0.0).unwrap();
        assert_eq!(plant.sgn(), &[0.0; 3], "at rest");
        for k in 0..50 {
            plant.do_step(&values, k as f64 * 0.01, 0.01).unwrap();
            let nu2 = &plant.x()[physics::I_NU2..physics::I_NU2 + 3];
            assert_eq!(plant.sgn().map(f64::to_bits), [0, 1, 2].map(|i| physics::sign0(nu2[i]).to_bits()));
        }
        assert_eq!(plant.continuous_states(), &plant.states()[..NX]);
        let mut with = values.clone();
        plant.outputs(&mut with, 0.5);
        let o = physics::outputs(&plant.p, 0.5, plant.x(), &inputs_from(&values));
        assert_eq!(with[v::D..v::D + 3].iter().map(|x| x.to_bits()).collect::<Vec<_>>(), o.d.map(f64::to_bits));
    }
}
