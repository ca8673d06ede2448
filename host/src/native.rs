//! The same model code as the FMUs, called directly: `physics::advance` for the plant,
//! `law::advance` and `law::outputs` for the controller, with the parameters the FMUs
//! read from their start values (the paper's Case 1). No FMI, no value table.
//!
//! [`run_recorded`] runs the closed loop of given parameter sets and hands every
//! communication point ([`Sample`]) to a recorder: the runs of the `study` tool and of
//! [`crate::metrics`].

use auv_cmg_plant::model as pm;
use auv_cmg_plant::physics::{self, Inputs, NX, Params as PlantParams};
use auv_cmg_plant::variables as pv;
use ftceso_smc_controller::law::{self, Measured, Params as CtrlParams, State};
use ftceso_smc_controller::model as cm;

/// The plant's parameters, inputs, internal step and initial state from its start values.
pub fn plant_setup() -> (PlantParams, Inputs, f64, [f64; NX]) {
    let values = fmu_runtime::start_values::<auv_cmg_plant::Plant>();
    let x0 = pm::initial_state(&values).expect("initial state");
    (pm::params_from(&values), pm::inputs_from(&values), values[pv::H_MAX], x0)
}

/// The controller's parameters from its start values.
pub fn ctrl_params() -> CtrlParams {
    cm::params_from(&fmu_runtime::start_values::<ftceso_smc_controller::Controller>())
}

/// The controller's measurement from the plant's state.
#[inline]
pub fn measured(x: &[f64; NX]) -> Measured {
    let a = |i: usize, n: usize| -> [f64; 4] {
        let mut o = [0.0; 4];
        o[..n].copy_from_slice(&x[i..i + n]);
        o
    };
    let nu1 = a(physics::I_NU1, 3);
    let nu2 = a(physics::I_NU2, 3);
    Measured {
        q: a(physics::I_QUAT, 4),
        nu1: [nu1[0], nu1[1], nu1[2]],
        nu2: [nu2[0], nu2[1], nu2[2]],
        delta: a(physics::I_DELTA, 4),
    }
}

/// The measurement as the 14 numbers the FMUs exchange (q, nu1, nu2, delta).
pub fn measurement_vec(x: &[f64; NX]) -> [f64; 14] {
    let mut m = [0.0; 14];
    m.copy_from_slice(&x[physics::I_QUAT..physics::I_QUAT + 14]);
    m
}

/// The closed loop of plant and controller without FMI, in the order of the FMI loop:
/// step both from the same measurement and command, then measure and command again.
pub struct ClosedLoop {
    pub pp: PlantParams,
    pub u: Inputs,
    pub h_max: f64,
    pub x: [f64; NX],
    pub cp: CtrlParams,
    pub z: State,
    pub m: Measured,
}

impl ClosedLoop {
    /// The loop of both FMUs' start values (the paper's Case 1).
    pub fn new() -> Self {
        let (pp, u, h_max, x) = plant_setup();
        Self::from_parts(pp, u, h_max, x, ctrl_params())
    }

    /// The loop of the given plant parameters, inputs (`delta_dot_cmd` is overwritten),
    /// internal step bound and initial state, and controller parameters: the controller
    /// initialized from the measurement of `x` at t = 0 and its first command applied, as
    /// the FMI master's exchange after initialization does.
    pub fn from_parts(pp: PlantParams, mut u: Inputs, h_max: f64, x: [f64; NX], cp: CtrlParams) -> Self {
        let m = measured(&x);
        let z = law::initial_state(&cp, 0.0, &m);
        u.delta_dot_cmd = law::outputs(&cp, 0.0, &z, &m).delta_dot_cmd;
        ClosedLoop { pp, u, h_max, x, cp, z, m }
    }

    /// Communication step `i` (from `i h` to `(i + 1) h`).
    #[inline]
    pub fn step(&mut self, i: usize, h: f64) {
        self.step_outputs(i, h);
    }

    /// [`ClosedLoop::step`], returning all of the controller's outputs at `(i + 1) h` (the
    /// command among them), for tools that record more than the command.
    #[inline]
    pub fn step_outputs(&mut self, i: usize, h: f64) -> law::Outputs {
        let t = i as f64 * h;
        physics::advance(&self.pp, t, &mut self.x, &self.u, h, self.h_max);
        law::advance(&self.cp, t, &mut self.z, &self.m, h);
        self.m = measured(&self.x);
        let o = law::outputs(&self.cp, t + h, &self.z, &self.m);
        self.u.delta_dot_cmd = o.delta_dot_cmd;
        o
    }

    /// Runs `n` steps from t = 0 and returns the last measurement.
    pub fn run(&mut self, n: usize, h: f64) -> [f64; 14] {
        for i in 0..n {
            self.step(i, h);
        }
        measurement_vec(&self.x)
    }
}

impl Default for ClosedLoop {
    fn default() -> Self {
        Self::new()
    }
}

/// One communication point of the closed loop, as the master sees it after the exchange.
pub struct Sample<'a> {
    /// time, s (the FMUs' time after the step: `t_i + h`)
    pub t: f64,
    /// the plant's state
    pub x: &'a [f64; NX],
    /// the controller's outputs
    pub o: &'a law::Outputs,
    /// the plant's outputs
    pub po: &'a physics::Outputs,
}

/// The plant's initial state as its FMU builds it from the `*_0` start values
/// (eta1 = 0, q = [0, 0, 0, 1], nu1 = nu2 = 0, delta = 0).
fn plant_initial() -> [f64; NX] {
    let mut x = [0.0; NX];
    x[physics::I_QUAT + 3] = 1.0;
    x
}

/// Runs the closed loop of `pp` and `pc` (plant input `tau_u` = 2 N, the plant's initial
/// state from its `*_0` start values) from 0 to `n = round(stop / step)` steps, calling
/// `rec` at every communication point (including t = 0 and the end). Returns false if a
/// state went non-finite (the run stops there, as the FMU would report an error). The loop
/// is [`ClosedLoop`], the one native closed loop of the host crate; the controller's
/// outputs at t = 0 are those `ClosedLoop::from_parts` applied.
pub fn run_recorded(
    pp: &PlantParams,
    pc: &CtrlParams,
    stop: f64,
    step: f64,
    h_max: f64,
    mut rec: impl FnMut(&Sample),
) -> bool {
    let n = (stop / step).round() as usize;
    let u = Inputs { tau_u: 2.0, ..Inputs::default() };
    let mut cl = ClosedLoop::from_parts(*pp, u, h_max, plant_initial(), *pc);
    let mut o = law::outputs(pc, 0.0, &cl.z, &cl.m);
    let mut t_out = 0.0;
    for i in 0..=n {
        let po = physics::outputs(pp, t_out, &cl.x, &cl.u);
        rec(&Sample { t: t_out, x: &cl.x, o: &o, po: &po });
        if i == n {
            break;
        }
        let t = i as f64 * step; // the master's currentCommunicationPoint
        o = cl.step_outputs(i, step);
        if !cl.x.iter().chain(cl.z.iter()).all(|v| v.is_finite()) {
            return false;
        }
        t_out = t + step; // the FMUs' time after the step
    }
    true
}
