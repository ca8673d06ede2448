//! Model Exchange tests with a toy model: x' = -k x + u, y = x + u, one event indicator
//! z = x - 1 with a latched sign s (a discrete state), exact directional derivatives. Every
//! expected value is a closed form.

use std::sync::{Arc, Mutex};

use super::*;
use crate::vars::{Category, DefaultExperiment, ModelExchangeInfo, ModelInfo, Variability, Variable, numbered};

#[derive(Clone, Debug)]
struct MeToy {
    /// [x, s]: the continuous state and the latched sign of x - 1.
    s: [f64; 2],
}

const RAW: &[Variable] = &[
    Variable::input("u", 0.0, None, "input"),
    Variable::output("y", None, "x + u").depends_on(&["u", "x"]),
    Variable::output("x", None, "state").nominal(4.0),
    Variable::parameter("k", Variability::Tunable, 1.0, Some("1/s"), "decay rate").range(Some(0.0), Some(1e6)),
    Variable::parameter("x0", Variability::Fixed, 2.0, None, "initial state"),
    Variable::derivative("der(x)", "x", None, "-k x + u").depends_on(&["x", "u"]),
    Variable::output("s", None, "latched sign of x - 1"),
];
static VARS: [Variable; 7] = numbered::<7>(RAW);
const U: u32 = 0;
const Y: u32 = 1;
const X: u32 = 2;
const K: u32 = 3;
const DX: u32 = 5;
const S: u32 = 6;

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Model for MeToy {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "MeToy",
        description: "toy",
        author: "",
        version: "0",
        copyright: "",
        license: "",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 0.1 },
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: true,
        model_exchange: Some(ModelExchangeInfo { number_of_event_indicators: 1 }),
    };
    fn variables() -> &'static [Variable] {
        &VARS
    }
    fn state_names() -> &'static [&'static str] {
        &["x", "s"]
    }
    fn new(values: &[f64], _t: f64) -> Result<Self, String> {
        let x = values[4];
        Ok(MeToy { s: [x, sign(x - 1.0)] })
    }
    fn do_step(&mut self, values: &[f64], _t: f64, h: f64) -> Result<(), String> {
        let (k, u) = (values[K as usize], values[U as usize]);
        self.s[0] = u / k + (self.s[0] - u / k) * libm::exp(-k * h);
        self.s[1] = sign(self.s[0] - 1.0);
        Ok(())
    }
    fn outputs(&self, values: &mut [f64], _t: f64) {
        let (x, u, k) = (self.s[0], values[U as usize], values[K as usize]);
        values[X as usize] = x;
        values[Y as usize] = x + u;
        values[DX as usize] = -k * x + u;
        values[S as usize] = self.s[1];
    }
    fn states(&self) -> &[f64] {
        &self.s
    }
    fn set_states(&mut self, s: &[f64]) {
        self.s.copy_from_slice(s);
    }
    fn continuous_states(&self) -> &[f64] {
        &self.s[..1]
    }
    fn set_continuous_states(&mut self, x: &[f64]) {
        self.s[0] = x[0];
    }
    fn event_indicators(&self, _values: &[f64], _t: f64, z: &mut [f64]) {
        z[0] = self.s[0] - 1.0;
    }
    fn update_discrete_states(&mut self, _values: &[f64], _t: f64) -> bool {
        let new = sign(self.s[0] - 1.0);
        let changed = new != self.s[1];
        self.s[1] = new;
        changed
    }
    fn directional_derivative(&self, values: &[f64], _t: f64, seed: &[f64], tangent: &mut [f64]) {
        let (dx, du, k) = (seed[X as usize], seed[U as usize], values[K as usize]);
        tangent[X as usize] = dx;
        tangent[Y as usize] = dx + du;
        tangent[DX as usize] = -k * dx + du;
        tangent[S as usize] = 0.0;
    }
}

type Log = Arc<Mutex<Vec<(Status, Category, String)>>>;

struct Recorder(Log);
impl Logger for Recorder {
    fn log(&self, status: Status, category: Category, message: &str) {
        self.0.lock().unwrap().push((status, category, message.to_string()));
    }
}

fn last(log: &Log, status: Status) -> String {
    log.lock().unwrap().iter().rev().find(|e| e.0 == status).map(|e| e.2.clone()).unwrap_or_default()
}

fn new_toy(interface: Interface) -> (Instance<MeToy>, Log) {
    let log: Log = Arc::default();
    let guid = crate::xml::guid::<MeToy>();
    let inst = Instance::<MeToy>::instantiate("me", interface, &guid, None, Box::new(Recorder(log.clone())), false)
        .expect("instantiate");
    (inst, log)
}

/// An ME instance in `mode` (or a CS one for StepComplete), reached by legal calls only.
fn in_mode(mode: Mode) -> (Instance<MeToy>, Log) {
    let interface = if mode == Mode::StepComplete { Interface::CoSimulation } else { Interface::ModelExchange };
    let (mut i, log) = new_toy(interface);
    if mode != Mode::Instantiated {
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
    }
    match mode {
        Mode::Instantiated | Mode::InitializationMode => {}
        Mode::Fatal => i.poison(Func::GetFloat64, "test"),
        _ => {
            assert_eq!(i.exit_initialization_mode(), Status::Ok);
            match mode {
                Mode::ContinuousTimeMode => {
                    i.update_discrete_states().unwrap();
                    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
                }
                Mode::Terminated => assert_eq!(i.terminate(), Status::Ok),
                Mode::Error => assert_eq!(i.set_time(f64::NAN), Status::Error),
                _ => {}
            }
        }
    }
    assert_eq!(i.mode(), mode);
    (i, log)
}

fn ok_of<T>(r: Result<T, Status>) -> Status {
    r.map_or_else(|s| s, |_| Status::Ok)
}

/// Every Model Exchange function and the directional derivative, called in every state of
/// both interfaces: accepted exactly where the table says so (and only in a Model Exchange
/// instance for the Model Exchange functions), refused with a message naming the function
/// and the state or the interface.
#[test]
fn model_exchange_functions_follow_the_table_in_every_state() {
    type Call = fn(&mut Instance<MeToy>) -> Status;
    let calls: &[(Func, Call)] = &[
        (Func::EnterEventMode, |i| i.enter_event_mode()),
        (Func::UpdateDiscreteStates, |i| ok_of(i.update_discrete_states())),
        (Func::EnterContinuousTimeMode, |i| i.enter_continuous_time_mode()),
        (Func::CompletedIntegratorStep, |i| ok_of(i.completed_integrator_step())),
        (Func::SetTime, |i| i.set_time(0.5)),
        (Func::SetContinuousStates, |i| i.set_continuous_states(&[1.5])),
        (Func::GetDerivatives, |i| i.get_derivatives(&mut [0.0])),
        (Func::GetEventIndicators, |i| i.get_event_indicators(&mut [0.0])),
        (Func::GetContinuousStates, |i| i.get_continuous_states(&mut [0.0])),
        (Func::GetNominalsOfContinuousStates, |i| i.get_nominals_of_continuous_states(&mut [0.0])),
        (Func::GetDirectionalDerivative, |i| i.get_directional_derivative(&[Y], &[U], &[1.0], &mut [0.0])),
        (Func::GetFloat64, |i| i.get_real(&[Y], &mut [0.0])),
        (Func::SetFloat64, |i| i.set_real(&[U], &[0.5])),
        (Func::Terminate, |i| i.terminate()),
        (Func::DoStep, |i| {
            let t = i.time();
            i.do_step(t, 0.1)
        }),
    ];
    for &mode in &Mode::ALL {
        for (f, call) in calls {
            let (mut inst, log) = in_mode(mode);
            let status = call(&mut inst);
            let right_interface = f.interface().is_none_or(|i| i == inst.interface());
            let allowed = right_interface && f.allowed() & mode.bit() != 0;
            assert_eq!(status == Status::Ok, allowed, "{} in {}: {status:?}", f.name(), mode.name());
            if !allowed {
                let msg = last(&log, Status::Error);
                assert!(msg.starts_with(f.name()), "{msg}");
                // In Fatal the state is the reason, whatever the function.
                if right_interface || mode == Mode::Fatal {
                    assert!(msg.contains(mode.name()), "{msg}");
                } else {
                    assert!(msg.contains("was instantiated as"), "{msg}");
                }
            }
        }
    }
}

/// The integrator's view: set time and state, read derivatives, outputs and indicators in
/// any order, all from the current (t, x, u); nothing changes a state but the setters.
#[test]
fn getters_compute_from_the_current_time_states_and_inputs() {
    let (mut i, _) = in_mode(Mode::ContinuousTimeMode);
    let mut x = [0.0];
    assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
    assert_eq!(x, [2.0]);
    let mut n = [0.0];
    assert_eq!(i.get_nominals_of_continuous_states(&mut n), Status::Ok);
    assert_eq!(n, [4.0]);
    assert_eq!(i.set_real(&[U], &[0.5]), Status::Ok);
    assert_eq!(i.set_continuous_states(&[3.0]), Status::Ok);
    let mut y = [0.0];
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok, "outputs first, without GetDerivatives");
    assert_eq!(y, [3.5]);
    let mut dx = [0.0];
    assert_eq!(i.get_derivatives(&mut dx), Status::Ok);
    assert_eq!(dx, [-3.0 + 0.5]);
    let mut z = [0.0];
    assert_eq!(i.get_event_indicators(&mut z), Status::Ok);
    assert_eq!(z, [2.0]);
    assert_eq!(i.set_time(0.25), Status::Ok);
    assert_eq!(i.time(), 0.25);
    assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
    assert_eq!(x, [3.0], "no getter changed the state");
    // In Continuous-Time Mode a tunable parameter waits for Event Mode.
    assert_eq!(i.set_real(&[K], &[2.0]), Status::Error);
}

/// A state event: the indicator changes sign, the latch follows in fmi2NewDiscreteStates
/// only, every field of the event info is written (false: no iteration, no time event).
#[test]
fn the_latch_changes_in_new_discrete_states_only() {
    let (mut i, _) = in_mode(Mode::ContinuousTimeMode);
    let s = |i: &mut Instance<MeToy>| {
        let mut v = [0.0];
        assert_eq!(i.get_real(&[S], &mut v), Status::Ok);
        v[0]
    };
    assert_eq!(s(&mut i), 1.0);
    assert_eq!(i.set_continuous_states(&[0.5]), Status::Ok);
    assert_eq!(s(&mut i), 1.0, "still the latched sign in Continuous-Time Mode");
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.update_discrete_states(), Ok(EventInfo::default()));
    assert_eq!(s(&mut i), -1.0);
    assert_eq!(i.update_discrete_states(), Ok(EventInfo::default()), "converged");
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    assert_eq!(i.completed_integrator_step(), Ok((false, false)));
}

#[test]
fn wrong_counts_and_non_finite_arguments_are_errors_with_the_reason() {
    let (mut i, log) = in_mode(Mode::ContinuousTimeMode);
    assert_eq!(i.get_derivatives(&mut [0.0, 0.0]), Status::Error);
    assert!(
        last(&log, Status::Error).contains("nx = 2 is not the number of continuous states (1"),
        "{:?}",
        last(&log, Status::Error)
    );
    let (mut i, log) = in_mode(Mode::ContinuousTimeMode);
    assert_eq!(i.get_event_indicators(&mut []), Status::Error);
    assert!(last(&log, Status::Error).contains("ni = 0 is not the number of event indicators (1"));
    let (mut i, log) = in_mode(Mode::ContinuousTimeMode);
    assert_eq!(i.set_continuous_states(&[f64::INFINITY]), Status::Error);
    assert!(last(&log, Status::Error).contains("x[0] (x) = inf is not finite"));
    let (mut i, log) = in_mode(Mode::ContinuousTimeMode);
    assert_eq!(i.set_time(f64::NAN), Status::Error);
    assert!(last(&log, Status::Error).contains("time = NaN is not finite"));
}

/// A state the model cannot evaluate (here: a derivative that overflows) is fmi2Discard in
/// Continuous-Time Mode: the instance stays usable and a smaller step can follow.
#[test]
fn an_overflowing_evaluation_is_discarded_not_an_error() {
    let (mut i, log) = in_mode(Mode::EventMode);
    assert_eq!(i.set_real(&[K], &[1e6]), Status::Ok);
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    assert_eq!(i.set_continuous_states(&[1e303]), Status::Ok);
    assert_eq!(i.get_derivatives(&mut [0.0]), Status::Discard);
    assert!(last(&log, Status::Discard).contains("der(x) = -inf is not finite"), "{:?}", last(&log, Status::Discard));
    assert_eq!(i.mode(), Mode::ContinuousTimeMode);
    assert_eq!(i.set_continuous_states(&[1.0]), Status::Ok);
    let mut dx = [0.0];
    assert_eq!(i.get_derivatives(&mut dx), Status::Ok);
    assert_eq!(dx, [-1e6]);
}

/// Knowns and Unknowns by interface and mode, seeds summed, the exact values.
#[test]
fn directional_derivatives_take_the_knowns_of_the_interface() {
    let (mut i, log) = in_mode(Mode::ContinuousTimeMode);
    let mut out = [0.0; 3];
    assert_eq!(i.get_directional_derivative(&[DX, Y, X], &[X, U], &[2.0, 3.0], &mut out), Status::Ok);
    assert_eq!(out, [-2.0 + 3.0, 5.0, 2.0]);
    assert_eq!(i.get_directional_derivative(&[DX], &[X, X], &[1.0, 1.0], &mut out[..1]), Status::Ok);
    assert_eq!(out[0], -2.0, "a Known named twice: the seeds add");
    assert_eq!(i.get_directional_derivative(&[DX], &[], &[], &mut out[..1]), Status::Ok);
    assert_eq!(out[0], 0.0, "no Known: zero");
    assert_eq!(i.get_directional_derivative(&[DX], &[K], &[1.0], &mut out[..1]), Status::Error);
    assert!(last(&log, Status::Error).contains("vKnown_ref[0] = 3: k is a parameter variable"));

    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.get_directional_derivative(&[Y], &[U], &[1.0], &mut out[..1]), Status::Ok);
    assert_eq!(out[0], 1.0);
    assert_eq!(i.get_directional_derivative(&[Y], &[X], &[1.0], &mut out[..1]), Status::Error);
    assert!(last(&log, Status::Error).contains("the Knowns are inputs (in Co-Simulation)"));
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.get_directional_derivative(&[DX], &[U], &[1.0], &mut out[..1]), Status::Error);
    assert!(last(&log, Status::Error).contains("not an output (the Unknowns"));
}

/// A state saved in Continuous-Time Mode restores into a Model Exchange instance, to the
/// bit; a Co-Simulation instance refuses it (and a Model Exchange one a StepComplete state).
#[test]
fn fmu_states_stay_with_their_interface() {
    let (mut a, _) = in_mode(Mode::ContinuousTimeMode);
    assert_eq!(a.set_continuous_states(&[1.25]), Status::Ok);
    let saved = a.get_fmu_state().unwrap();
    let bytes = {
        let n = a.serialized_fmu_state_size(&saved).unwrap();
        let mut b = vec![0; n];
        assert_eq!(a.serialize_fmu_state(&saved, &mut b), Status::Ok);
        b
    };
    let (mut b, _) = in_mode(Mode::EventMode);
    let back = b.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(b.set_fmu_state(&back), Status::Ok);
    assert_eq!(b.mode(), Mode::ContinuousTimeMode);
    let mut x = [0.0];
    assert_eq!(b.get_continuous_states(&mut x), Status::Ok);
    assert_eq!(x[0].to_bits(), 1.25f64.to_bits());
    let (mut c, log) = in_mode(Mode::StepComplete);
    assert_eq!(c.set_fmu_state(&saved), Status::Error);
    assert!(
        last(&log, Status::Error).contains("by an instance of fmi2ModelExchange; this instance is fmi2CoSimulation")
    );
    let (mut c, _) = in_mode(Mode::StepComplete);
    let cs_state = c.get_fmu_state().unwrap();
    let (mut d, log) = in_mode(Mode::ContinuousTimeMode);
    assert_eq!(d.set_fmu_state(&cs_state), Status::Error);
    assert!(last(&log, Status::Error).contains("by an instance of fmi2CoSimulation"));
}
