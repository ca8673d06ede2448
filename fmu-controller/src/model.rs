//! The controller as an FMI model: the glue between the variable table and [`crate::law`].

use fmu_runtime::Model;
use fmu_runtime::vars::{DefaultExperiment, ModelInfo, Terminal, Variable};

use crate::law::{self, Measured, NS, Params};
use crate::variables::{self as v, VARIABLES, at};

/// The controller: its 14 states (q_d, S_hat, G_hat, varpi, the latched switch sf). Everything else lives in the
/// runtime's values.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    x: law::State,
    /// The law's parameters, read from the values when built and on `parameters_changed`.
    p: Params,
}

/// Names of the states, for error messages.
pub const STATE_NAMES: [&str; NS] = [
    "q_d[1]", "q_d[2]", "q_d[3]", "q_d[4]", "s_hat[1]", "s_hat[2]", "s_hat[3]", "g_hat[1]", "g_hat[2]", "g_hat[3]",
    "varpi[1]", "varpi[2]", "varpi[3]", "sf",
];

use fmu_runtime::vars::array_at as arr;

/// Reads the law's parameters from the values (names resolved at compile time).
pub fn params_from(values: &[f64]) -> Params {
    let g = |name_index: usize| values[name_index];
    Params {
        k1_mat: arr(values, v::K1_MAT),
        k1: g(const { at("k1") }),
        k2: g(const { at("k2") }),
        k3: g(const { at("k3") }),
        k4: g(const { at("k4") }),
        g1: g(const { at("g1") }),
        g2: g(const { at("g2") }),
        g3: g(const { at("g3") }),
        g4: g(const { at("g4") }),
        a1: g(const { at("a1") }),
        l1: g(const { at("l1") }),
        l2: g(const { at("l2") }),
        c: g(const { at("c") }),
        c1: g(const { at("c1") }),
        c2: g(const { at("c2") }),
        w_bar: g(const { at("w_bar") }),
        sigma: g(const { at("sigma") }),
        rho: g(const { at("rho") }),
        g_m: g(const { at("G_M") }),
        phi: g(const { at("phi") }),
        g_m_hyst: g(const { at("G_M_hyst") }),
        lambda: g(const { at("lambda") }),
        tau_max: g(const { at("tau_max") }),
        j0: g(const { at("J0") }),
        beta: g(const { at("beta") }),
        sing_eps: g(const { at("sing_eps") }),
        sing_mu0: g(const { at("sing_mu0") }),
        m: g(const { at("nom.m") }),
        ix: g(const { at("nom.Ix") }),
        iy: g(const { at("nom.Iy") }),
        iz: g(const { at("nom.Iz") }),
        h_meta: g(const { at("nom.h_meta") }),
        g: g(const { at("nom.g") }),
        k_pd: g(const { at("nom.K_pd") }),
        m_qd: g(const { at("nom.M_qd") }),
        n_rd: g(const { at("nom.N_rd") }),
        k_pp: g(const { at("nom.K_pp") }),
        m_ww: g(const { at("nom.M_ww") }),
        m_qq: g(const { at("nom.M_qq") }),
        m_uq: g(const { at("nom.M_uq") }),
        m_vp: g(const { at("nom.M_vp") }),
        m_rp: g(const { at("nom.M_rp") }),
        n_uv: g(const { at("nom.N_uv") }),
        n_vv: g(const { at("nom.N_vv") }),
        n_rr: g(const { at("nom.N_rr") }),
        n_wp: g(const { at("nom.N_wp") }),
        n_ur: g(const { at("nom.N_ur") }),
        q_d0: arr(values, v::Q_D0),
        a_r: arr(values, v::A_R),
        w_r: arr(values, v::W_R),
        observer_uses_tau_sat: g(const { at("observer_uses_tau_sat") }) != 0.0,
        exact_error_kinematics: g(const { at("exact_error_kinematics") }) != 0.0,
        h_int: g(v::H_INT),
    }
}

/// Reads the measured inputs from the values.
pub fn measured_from(values: &[f64]) -> Measured {
    Measured {
        q: arr(values, v::IN_Q),
        nu1: arr(values, v::IN_NU1),
        nu2: arr(values, v::IN_NU2),
        delta: arr(values, v::IN_DELTA),
    }
}

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "FtcesoSmcController",
        description: "Finite-time extended-state-observer sliding-mode attitude controller with anti-windup and constrained steering for a pyramid cluster of four single-gimbal CMGs",
        author: "auv-cmg-fmu developers",
        version: env!("CARGO_PKG_VERSION"),
        copyright: "auv-cmg-fmu developers",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 60.0, tolerance: 1e-6, step_size: 0.001 },
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
        model_exchange: None,
    };
    // This project's magic numbers, the same for both of its FMUs (the GUID tells their
    // states apart): "AUVCMGFM" marks a live instance, "AUVCMGST" an FMU state.
    const INSTANCE_MAGIC: [u8; 8] = *b"AUVCMGFM";
    const STATE_MAGIC: [u8; 8] = *b"AUVCMGST";

    const TERMINALS: &'static [Terminal] = v::TERMINALS;

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn state_names() -> &'static [&'static str] {
        &STATE_NAMES
    }

    fn check_values(values: &[f64]) -> Result<(), String> {
        params_from(values).validate().map_err(|e| format!("invalid controller parameters: {e}"))
    }

    fn new(values: &[f64], start_time: f64) -> Result<Self, String> {
        let p = params_from(values);
        let q0: [f64; 4] = p.q_d0;
        let norm = (q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]).sqrt();
        if norm.is_nan() || norm <= 1e-6 {
            return Err(format!("desired initial quaternion q_d0 = {q0:?} has norm {norm}, cannot be normalised"));
        }
        Ok(Controller { x: law::initial_state(&p, start_time, &measured_from(values)), p })
    }

    fn do_step(&mut self, values: &[f64], t: f64, h: f64) -> Result<(), String> {
        let p = &self.p;
        fmu_runtime::substeps::check_substeps(h, p.h_int, "h_int")?;
        law::advance(p, t, &mut self.x, &measured_from(values), h);
        Ok(())
    }

    fn outputs(&self, values: &mut [f64], t: f64) {
        let o = law::outputs(&self.p, t, &self.x, &measured_from(values));
        values[v::DELTA_DOT_CMD..v::DELTA_DOT_CMD + 4].copy_from_slice(&o.delta_dot_cmd);
        values[v::TAU_D..v::TAU_D + 3].copy_from_slice(&o.tau_d);
        values[v::TAU_SAT..v::TAU_SAT + 3].copy_from_slice(&o.tau_sat);
        values[v::S_OUT..v::S_OUT + 3].copy_from_slice(&o.s);
        values[v::S_HAT..v::S_HAT + 3].copy_from_slice(&o.s_hat);
        values[v::S_TILDE..v::S_TILDE + 3].copy_from_slice(&o.s_tilde);
        values[v::G_HAT..v::G_HAT + 3].copy_from_slice(&o.g_hat);
        values[v::VARPI..v::VARPI + 3].copy_from_slice(&o.varpi);
        values[v::SF] = o.sf;
        values[v::Q_D..v::Q_D + 4].copy_from_slice(&o.q_d);
        values[v::NU_D..v::NU_D + 3].copy_from_slice(&o.nu_d);
        values[v::Q_E..v::Q_E + 4].copy_from_slice(&o.q_e);
        values[v::NU_E..v::NU_E + 3].copy_from_slice(&o.nu_e);
        values[v::DELTA_TAU..v::DELTA_TAU + 3].copy_from_slice(&o.delta_tau);
        values[v::SING_MEASURE] = o.sing_measure;
        values[v::CONSTRAINT_ERR] = o.constraint_err;
        values[v::SINGULAR] = if o.singular { 1.0 } else { 0.0 };
    }

    fn parameters_changed(&mut self, values: &[f64]) {
        self.p = params_from(values);
    }

    fn states(&self) -> &[f64] {
        &self.x
    }

    fn set_states(&mut self, states: &[f64]) {
        self.x.copy_from_slice(states);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_runtime::vars::check_table;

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
    fn start_values_are_the_law_defaults_and_case2_matches() {
        let start = fmu_runtime::start_values::<Controller>();
        assert_eq!(params_from(&start), Params::case1());
        assert_eq!(params_from(&v::with_set(start, v::CASE2)), Params::case2());
    }

    #[test]
    fn group_offsets_name_contiguous_arrays() {
        let groups: &[(usize, &str, usize)] = &[
            (v::IN_Q, "q", 4),
            (v::IN_NU1, "nu1", 3),
            (v::IN_NU2, "nu2", 3),
            (v::IN_DELTA, "delta", 4),
            (v::DELTA_DOT_CMD, "delta_dot_cmd", 4),
            (v::TAU_D, "tau_d", 3),
            (v::TAU_SAT, "tau_sat", 3),
            (v::S_OUT, "s", 3),
            (v::S_HAT, "s_hat", 3),
            (v::S_TILDE, "s_tilde", 3),
            (v::G_HAT, "g_hat", 3),
            (v::VARPI, "varpi", 3),
            (v::Q_D, "q_d", 4),
            (v::NU_D, "nu_d", 3),
            (v::Q_E, "q_e", 4),
            (v::NU_E, "nu_e", 3),
            (v::DELTA_TAU, "delta_tau", 3),
            (v::K1_MAT, "K1", 3),
            (v::Q_D0, "q_d0", 4),
            (v::A_R, "a_r", 3),
            (v::W_R, "w_r", 3),
        ];
        for &(start, base, len) in groups {
            for k in 0..len {
                assert_eq!(VARIABLES[start + k].name, format!("{base}[{}]", k + 1));
            }
        }
    }
}
