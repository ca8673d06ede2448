//! A Model Exchange master for the packaged plant on the `fmi` crate: the plant is loaded
//! as a Model Exchange FMU (`fmi2ModelExchange`) and integrated by this master's own classic
//! fourth-order Runge-Kutta method at a fixed step; the controller, when there is one, is
//! the packaged Co-Simulation FMU. Used by the `me_master` binary and by
//! `host/tests/me_agreement.rs`.
//!
//! Independent of [`crate::raw`] and [`crate::closed_loop`] on purpose (like
//! `cross_master`): every FMU call goes through the `fmi` crate (rust-fmi), and the loop,
//! the integrator and the event handling are written here, so that the agreement tests
//! compare two masters that share no code.
//!
//! # One communication step `[t_i, t_i + h]`, `t_i = i h`
//!
//! 1. The inputs are held: in the closed loop the controller's `delta_dot_cmd` as exchanged
//!    at `t_i`; open loop [`gimbal_profile`]`(t_i)`.
//! 2. `m` classic RK4 steps of `h / m` (default `m = 1`), each with four evaluations
//!    `fmi2SetTime`, `fmi2SetContinuousStates`, `fmi2GetDerivatives` at the stage times
//!    `s`, `s + h/2m`, `s + h/2m`, `s + h/m` (the same formula and operation order as the
//!    Co-Simulation plant's RK4, docs/MODEL.md §1.10, without its quaternion projection:
//!    in Model Exchange the right-hand side itself keeps `|q|` near 1, §1.11).
//! 3. The state at `t_{i+1}` is set, the event indicators are read; a change of sign of
//!    one of them since the last communication point (or an `enterEventMode` of
//!    `fmi2CompletedIntegratorStep`, when the FMU needs that call, or a due time event)
//!    starts the event iteration at `t_{i+1}`: `fmi2EnterEventMode`,
//!    `fmi2NewDiscreteStates` until no new discrete states are needed,
//!    `fmi2EnterContinuousTimeMode`; the event is not located inside the step (the
//!    indicators of the plant's Case 1 are constant; Case 2's sign switches are taken at
//!    the communication point after them).
//! 4. Closed loop: the controller steps `fmi2DoStep(t_i, h)`, then the Gauss-Seidel
//!    exchange of `crate::wiring`: the plant's `q`, `nu1`, `nu2`, `delta` at `t_{i+1}`
//!    to the controller, then its `delta_dot_cmd` to the plant.
//!
//! Initialization: parameters, `fmi2EnterInitializationMode` of both, the exchange,
//! `fmi2ExitInitializationMode` (the plant is then in Event Mode), the exchange again, the
//! event iteration, Continuous-Time Mode.

use std::collections::BTreeMap;

use crate::sim::{Fmu, time_at};
use fmi::EventFlags;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS, InstanceME, ModelExchange};
use fmi::fmi2::{Fmi2Error, Fmi2Res};

/// Plant outputs wired to the controller inputs of the same names (`crate::wiring`).
pub const PLANT_TO_CONTROLLER: [&str; 14] = [
    "q[1]", "q[2]", "q[3]", "q[4]", "nu1[1]", "nu1[2]", "nu1[3]", "nu2[1]", "nu2[2]", "nu2[3]", "delta[1]", "delta[2]",
    "delta[3]", "delta[4]",
];
/// Controller outputs wired to the plant inputs of the same names.
pub const CONTROLLER_TO_PLANT: [&str; 4] =
    ["delta_dot_cmd[1]", "delta_dot_cmd[2]", "delta_dot_cmd[3]", "delta_dot_cmd[4]"];

/// The continuous states of the plant's Model Exchange interface, in state-vector order.
pub const STATES: [&str; 17] = [
    "eta1[1]", "eta1[2]", "eta1[3]", "q[1]", "q[2]", "q[3]", "q[4]", "nu1[1]", "nu1[2]", "nu1[3]", "nu2[1]", "nu2[2]",
    "nu2[3]", "delta[1]", "delta[2]", "delta[3]", "delta[4]",
];
/// Index of `q[1]` in [`STATES`].
pub const I_QUAT: usize = 3;

/// The columns of the closed loop (those of `cross_master` and of the reference CSV's
/// superset): `plant.<name>` and `controller.<name>`.
pub fn closed_loop_columns() -> Vec<String> {
    let mut c: Vec<String> = Vec::new();
    for (g, n) in [("q", 4), ("nu1", 3), ("nu2", 3), ("delta", 4), ("euler", 3), ("tau_cmg", 3)] {
        c.extend((1..=n).map(|k| format!("plant.{g}[{k}]")));
    }
    for (g, n) in [("delta_dot_cmd", 4), ("tau_d", 3)] {
        c.extend((1..=n).map(|k| format!("controller.{g}[{k}]")));
    }
    c
}

/// The columns of the open loop: every continuous state and the Euler angles.
pub fn open_loop_columns() -> Vec<String> {
    let mut c: Vec<String> = STATES.iter().map(|s| format!("plant.{s}")).collect();
    c.extend((1..=3).map(|k| format!("plant.euler[{k}]")));
    c
}

/// The open-loop gimbal-rate command, rad/s, sampled at the communication points and held
/// over each step: four sines of different amplitudes, frequencies and phases, so that the
/// cluster torque `-J0 C(delta) delta_dot` (J0 = 300 N m s) excites roll, pitch and yaw
/// together (a few N m), the gimbal angles reach a few degrees (the gyroscopic coupling
/// `nu2 x H(delta)` is then non-zero) and the attitude moves (yaw by about 28 degrees, roll
/// and pitch by a few, in 5 s).
pub fn gimbal_profile(t: f64) -> [f64; 4] {
    const A: [f64; 4] = [0.012, -0.009, 0.0075, 0.0105];
    const W: [f64; 4] = [0.9, 1.3, 0.7, 1.7];
    const PHI: [f64; 4] = [0.0, 0.5, 1.0, 1.5];
    core::array::from_fn(|k| A[k] * libm::sin(W[k] * t + PHI[k]))
}

/// What drives the plant's `delta_dot_cmd`.
pub enum Drive<'a> {
    /// The packaged controller (Co-Simulation), Gauss-Seidel.
    ClosedLoop(&'a Fmu),
    /// A command profile of time, sampled at `t_i` and held over the step.
    OpenLoop(&'a dyn Fn(f64) -> [f64; 4]),
}

/// One run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Communication step (the controller's) and plant RK4 steps per communication step.
    pub h: f64,
    pub substeps: usize,
    pub steps: usize,
    /// A row every this many steps (and at t = 0 and at the end).
    pub every: usize,
    /// Parameters (or input start values) set before Initialization Mode.
    pub plant_params: Vec<(String, f64)>,
    pub controller_params: Vec<(String, f64)>,
    /// `plant.<name>` / `controller.<name>` (Real variables).
    pub columns: Vec<String>,
    /// Suffix of the instance names, so that concurrent runs differ.
    pub instance_suffix: String,
}

/// The recorded rows and what the run counted.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The rows, as `cross_master` records them (`Deref` gives their fields and methods).
    pub table: crate::sim::Recording,
    /// Event iterations after Initialization Mode (always 1).
    pub initial_event_iterations: usize,
    /// Events handled at communication points after t = 0 (indicator sign changes,
    /// `enterEventMode` requests, time events).
    pub events: usize,
    /// `fmi2NewDiscreteStates` calls in all event iterations.
    pub new_discrete_states_calls: usize,
    /// `fmi2GetDerivatives` calls.
    pub derivative_calls: usize,
    /// `max | |q| - 1 |` over the communication points (the state the master integrates;
    /// nothing re-normalises it).
    pub max_norm_drift: f64,
}

impl std::ops::Deref for Recording {
    type Target = crate::sim::Recording;
    fn deref(&self) -> &Self::Target {
        &self.table
    }
}

impl std::ops::DerefMut for Recording {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.table
    }
}

fn ok(what: &str, r: Result<Fmi2Res, Fmi2Error>) -> Result<(), String> {
    match r {
        Ok(Fmi2Res::OK) => Ok(()),
        other => Err(format!("{what} returned {other:?}")),
    }
}

fn vr_map(fmu: &Fmu) -> BTreeMap<String, u32> {
    fmu.model_description().get_model_variables().map(|v| (v.name.clone(), v.value_reference)).collect()
}

fn vrs(map: &BTreeMap<String, u32>, names: &[&str], what: &str) -> Result<Vec<u32>, String> {
    names.iter().map(|n| map.get(*n).copied().ok_or_else(|| format!("{what} has no variable {n}"))).collect()
}

/// `fmi2SetReal` of one instance.
type SetReal<'a> = dyn FnMut(&[u32], &[f64]) -> Result<Fmi2Res, Fmi2Error> + 'a;

fn set_params(
    inst: &mut SetReal<'_>,
    map: &BTreeMap<String, u32>,
    params: &[(String, f64)],
    what: &str,
) -> Result<(), String> {
    for (name, v) in params {
        let vr = *map.get(name).ok_or_else(|| format!("{what} has no variable {name}"))?;
        ok(&format!("{what} fmi2SetReal({name} = {v})"), inst(&[vr], &[*v]))?;
    }
    Ok(())
}

/// The plant as Model Exchange component with what the loop needs of it.
struct Plant {
    me: InstanceME,
    out_vrs: Vec<u32>,
    in_vrs: Vec<u32>,
    nz: usize,
    needs_completed_step: bool,
    next_event_time: Option<f64>,
    new_discrete_states_calls: usize,
    derivative_calls: usize,
}

impl Plant {
    /// `fmi2EnterEventMode` (unless `in_event_mode`), `fmi2NewDiscreteStates` until the FMU
    /// needs no more, `fmi2EnterContinuousTimeMode`; returns the continuous states if the
    /// FMU changed them.
    fn event_iteration(&mut self, in_event_mode: bool, x: &mut [f64]) -> Result<(), String> {
        if !in_event_mode {
            ok("plant fmi2EnterEventMode", ModelExchange::enter_event_mode(&mut self.me))?;
        }
        let mut flags = EventFlags::default();
        let mut changed = false;
        for k in 0.. {
            if k == 100 {
                return Err("plant: the event iteration did not converge in 100 fmi2NewDiscreteStates".into());
            }
            flags.reset();
            ok("plant fmi2NewDiscreteStates", ModelExchange::new_discrete_states(&mut self.me, &mut flags))?;
            self.new_discrete_states_calls += 1;
            if flags.terminate_simulation {
                return Err("plant: fmi2NewDiscreteStates asked to terminate the simulation".into());
            }
            changed |= flags.values_of_continuous_states_changed;
            if !flags.discrete_states_need_update {
                break;
            }
        }
        self.next_event_time = flags.next_event_time;
        ok("plant fmi2EnterContinuousTimeMode", ModelExchange::enter_continuous_time_mode(&mut self.me))?;
        if changed {
            ok("plant fmi2GetContinuousStates", ModelExchange::get_continuous_states(&mut self.me, x))?;
        }
        Ok(())
    }

    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), String> {
        ok("plant fmi2SetTime", ModelExchange::set_time(&mut self.me, t))?;
        ok("plant fmi2SetContinuousStates", ModelExchange::set_continuous_states(&mut self.me, x))?;
        self.derivative_calls += 1;
        ok("plant fmi2GetDerivatives", ModelExchange::get_derivatives(&mut self.me, dx))
    }

    fn event_indicators(&mut self, z: &mut [f64]) -> Result<(), String> {
        if z.is_empty() {
            return Ok(());
        }
        match ModelExchange::get_event_indicators(&mut self.me, z) {
            Ok(true) => Ok(()),
            Ok(false) => Err("plant fmi2GetEventIndicators returned fmi2Discard".into()),
            Err(e) => Err(format!("plant fmi2GetEventIndicators returned {e:?}")),
        }
    }
}

/// One classic RK4 step of `h` from `(t, x)` in place, the FMU's derivatives at the four
/// stages, in the operation order of the Co-Simulation plant's `rk4_step`.
fn rk4(plant: &mut Plant, t: f64, h: f64, x: &mut [f64], k: &mut [Vec<f64>; 4], xs: &mut [f64]) -> Result<(), String> {
    let half = 0.5 * h;
    let [k1, k2, k3, k4] = k;
    plant.derivatives(t, x, k1)?;
    for i in 0..x.len() {
        xs[i] = x[i] + half * k1[i];
    }
    plant.derivatives(t + half, xs, k2)?;
    for i in 0..x.len() {
        xs[i] = x[i] + half * k2[i];
    }
    plant.derivatives(t + half, xs, k3)?;
    for i in 0..x.len() {
        xs[i] = x[i] + h * k3[i];
    }
    plant.derivatives(t + h, xs, k4)?;
    let h6 = h / 6.0;
    for i in 0..x.len() {
        x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(())
}

/// Runs the plant (Model Exchange, this master's RK4) driven as `drive` says.
pub fn run(plant_fmu: &Fmu, drive: Drive<'_>, opts: &Options) -> Result<Recording, String> {
    let (h, n, m) = (opts.h, opts.steps, opts.substeps.max(1));
    if !(h > 0.0 && h.is_finite()) {
        return Err(format!("step {h}: must be finite and > 0"));
    }
    let stop = time_at(0.0, h, n);
    let md = plant_fmu.model_description();
    let me_info = md.model_exchange.as_ref().ok_or("the plant FMU has no ModelExchange interface")?;
    let nx = md.num_states();
    if nx != STATES.len() {
        return Err(format!("the plant declares {nx} continuous states (ModelStructure/Derivatives), expected 17"));
    }
    let pmap = vr_map(plant_fmu);
    let me = plant_fmu
        .import
        .instantiate_me(&format!("plant-me{}", opts.instance_suffix), false, false)
        .map_err(|e| format!("instantiate the plant as Model Exchange: {e}"))?;
    let mut plant = Plant {
        me,
        out_vrs: vrs(&pmap, &PLANT_TO_CONTROLLER, "the plant")?,
        in_vrs: vrs(&pmap, &CONTROLLER_TO_PLANT, "the plant")?,
        nz: md.num_event_indicators(),
        needs_completed_step: !me_info.completed_integrator_step_not_needed.unwrap_or(false),
        next_event_time: None,
        new_discrete_states_calls: 0,
        derivative_calls: 0,
    };
    ok("plant fmi2SetupExperiment", Common::setup_experiment(&mut plant.me, None, 0.0, Some(stop)))?;
    {
        let me = &mut plant.me;
        set_params(&mut |v, x| Common::set_real(me, v, x), &pmap, &opts.plant_params, "plant")?;
    }
    ok("plant fmi2EnterInitializationMode", Common::enter_initialization_mode(&mut plant.me))?;

    struct Ctrl {
        inst: InstanceCS,
        in_vrs: Vec<u32>,
        out_vrs: Vec<u32>,
        map: BTreeMap<String, u32>,
    }
    let mut ctrl = match drive {
        Drive::ClosedLoop(c) => {
            let map = vr_map(c);
            let mut inst = c
                .import
                .instantiate_cs(&format!("controller-me{}", opts.instance_suffix), false, false)
                .map_err(|e| format!("instantiate the controller: {e}"))?;
            ok("controller fmi2SetupExperiment", Common::setup_experiment(&mut inst, None, 0.0, Some(stop)))?;
            set_params(&mut |v, x| Common::set_real(&mut inst, v, x), &map, &opts.controller_params, "controller")?;
            ok("controller fmi2EnterInitializationMode", Common::enter_initialization_mode(&mut inst))?;
            Some(Ctrl {
                in_vrs: vrs(&map, &PLANT_TO_CONTROLLER, "the controller")?,
                out_vrs: vrs(&map, &CONTROLLER_TO_PLANT, "the controller")?,
                inst,
                map,
            })
        }
        Drive::OpenLoop(_) => None,
    };
    let profile = match drive {
        Drive::OpenLoop(f) => Some(f),
        Drive::ClosedLoop(_) => None,
    };
    let mut y = vec![0.0; PLANT_TO_CONTROLLER.len()];
    let mut u = [0.0; 4];
    // Gauss-Seidel: the controller gets the plant's outputs, then the plant the command the
    // controller computes from them (direct feedthrough); open loop: the profile at t.
    let mut exchange = |plant: &mut Plant, ctrl: &mut Option<Ctrl>, t: f64| -> Result<(), String> {
        match (ctrl.as_mut(), profile) {
            (Some(c), _) => {
                ok("plant fmi2GetReal", Common::get_real(&mut plant.me, &plant.out_vrs, &mut y))?;
                ok("controller fmi2SetReal", Common::set_real(&mut c.inst, &c.in_vrs, &y))?;
                ok("controller fmi2GetReal", Common::get_real(&mut c.inst, &c.out_vrs, &mut u))?;
            }
            (None, Some(f)) => u = f(t),
            (None, None) => unreachable!("a drive is either"),
        }
        ok("plant fmi2SetReal (delta_dot_cmd)", Common::set_real(&mut plant.me, &plant.in_vrs, &u))
    };

    exchange(&mut plant, &mut ctrl, 0.0)?;
    ok("plant fmi2ExitInitializationMode", Common::exit_initialization_mode(&mut plant.me))?;
    if let Some(c) = ctrl.as_mut() {
        ok("controller fmi2ExitInitializationMode", Common::exit_initialization_mode(&mut c.inst))?;
    }
    // The plant is in Event Mode now.
    exchange(&mut plant, &mut ctrl, 0.0)?;
    let mut x = vec![0.0; nx];
    ok("plant fmi2GetContinuousStates", ModelExchange::get_continuous_states(&mut plant.me, &mut x))?;
    plant.event_iteration(true, &mut x)?;
    let mut z = vec![0.0; plant.nz];
    plant.event_indicators(&mut z)?;
    let mut z_new = z.clone();

    // Recording.
    let (mut rec_p, mut rec_c) = (Vec::new(), Vec::new());
    for (k, col) in opts.columns.iter().enumerate() {
        match col.split_once('.') {
            Some(("plant", name)) => rec_p.push((k, *vrs(&pmap, &[name], "the plant")?.first().unwrap_or(&0))),
            Some(("controller", name)) => {
                let c = ctrl.as_ref().ok_or_else(|| format!("column {col}: no controller in an open loop"))?;
                rec_c.push((k, *vrs(&c.map, &[name], "the controller")?.first().unwrap_or(&0)));
            }
            _ => return Err(format!("column {col:?}: expected plant.<name> or controller.<name>")),
        }
    }
    let pv: Vec<u32> = rec_p.iter().map(|r| r.1).collect();
    let cv: Vec<u32> = rec_c.iter().map(|r| r.1).collect();
    let (mut pb, mut cb) = (vec![0.0; pv.len()], vec![0.0; cv.len()]);
    let mut rec = Recording {
        table: crate::sim::Recording { columns: opts.columns.clone(), times: Vec::new(), rows: Vec::new() },
        initial_event_iterations: 1,
        events: 0,
        new_discrete_states_calls: 0,
        derivative_calls: 0,
        max_norm_drift: 0.0,
    };
    let mut record = |t: f64, plant: &mut Plant, ctrl: &mut Option<Ctrl>, rec: &mut Recording| -> Result<(), String> {
        ok("plant fmi2GetReal (record)", Common::get_real(&mut plant.me, &pv, &mut pb))?;
        if let Some(c) = ctrl.as_mut() {
            ok("controller fmi2GetReal (record)", Common::get_real(&mut c.inst, &cv, &mut cb))?;
        }
        let mut row = vec![0.0; rec.columns.len()];
        for (j, (k, _)) in rec_p.iter().enumerate() {
            row[*k] = pb[j];
        }
        for (j, (k, _)) in rec_c.iter().enumerate() {
            row[*k] = cb[j];
        }
        rec.times.push(t);
        rec.rows.push(row);
        Ok(())
    };
    let norm_drift = |x: &[f64]| (x[I_QUAT..I_QUAT + 4].iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs();
    rec.max_norm_drift = norm_drift(&x);
    record(0.0, &mut plant, &mut ctrl, &mut rec)?;

    let mut k: [Vec<f64>; 4] = core::array::from_fn(|_| vec![0.0; nx]);
    let mut xs = vec![0.0; nx];
    let hs = h / m as f64;
    let every = opts.every.max(1);
    for i in 0..n {
        let t = time_at(0.0, h, i);
        for j in 0..m {
            rk4(&mut plant, t + j as f64 * hs, hs, &mut x, &mut k, &mut xs)?;
        }
        let t1 = time_at(0.0, h, i + 1);
        ok("plant fmi2SetTime", ModelExchange::set_time(&mut plant.me, t1))?;
        ok("plant fmi2SetContinuousStates", ModelExchange::set_continuous_states(&mut plant.me, &x))?;
        let mut event = false;
        if plant.needs_completed_step {
            let (mut enter, mut terminate) = (false, false);
            ok(
                "plant fmi2CompletedIntegratorStep",
                ModelExchange::completed_integrator_step(&mut plant.me, true, &mut enter, &mut terminate),
            )?;
            if terminate {
                return Err(format!("plant: fmi2CompletedIntegratorStep asked to terminate at t = {t1}"));
            }
            event |= enter;
        }
        plant.event_indicators(&mut z_new)?;
        event |= z.iter().zip(&z_new).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        event |= plant.next_event_time.is_some_and(|te| t1 >= te);
        if event {
            rec.events += 1;
            plant.event_iteration(false, &mut x)?;
            plant.event_indicators(&mut z_new)?;
        }
        std::mem::swap(&mut z, &mut z_new);
        rec.max_norm_drift = rec.max_norm_drift.max(norm_drift(&x));
        if let Some(c) = ctrl.as_mut() {
            ok(&format!("controller fmi2DoStep({t})"), c.inst.do_step(t, h, true))?;
        }
        exchange(&mut plant, &mut ctrl, t1)?;
        if (i + 1) % every == 0 || i + 1 == n {
            record(t1, &mut plant, &mut ctrl, &mut rec)?;
        }
    }
    ok("plant fmi2Terminate", Common::terminate(&mut plant.me))?;
    if let Some(c) = ctrl.as_mut() {
        ok("controller fmi2Terminate", Common::terminate(&mut c.inst))?;
    }
    rec.new_discrete_states_calls = plant.new_discrete_states_calls;
    rec.derivative_calls = plant.derivative_calls;
    Ok(rec)
}
