//! State-machine tests with a toy model: x' = -k x + u, y = x + u (direct feedthrough),
//! integrated exactly, so every expected value is a closed form.

use std::sync::{Arc, Mutex};

use super::*;
use crate::vars::{Category, Causality, DefaultExperiment, ModelInfo, Variability, Variable, numbered};

#[derive(Clone, Debug)]
struct Toy {
    x: [f64; 1],
    /// k as last told by `parameters_changed` (so the tests see whether the runtime tells).
    k: f64,
}

const RAW: &[Variable] = &[
    Variable::input("u", 0.0, None, "input"),
    Variable::output("y", None, "x + u").depends_on(&["u"]),
    Variable::output("x", None, "state"),
    Variable::parameter("k", Variability::Tunable, 1.0, Some("1/s"), "decay rate").range(Some(0.0), Some(1e6)),
    Variable::parameter("x0", Variability::Fixed, 2.0, None, "initial state"),
];
static VARS: [Variable; 5] = numbered::<5>(RAW);
const U: u32 = 0;
const Y: u32 = 1;
const X: u32 = 2;
const K: u32 = 3;
const X0: u32 = 4;

impl Model for Toy {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Toy",
        description: "toy",
        author: "",
        version: "0",
        copyright: "",
        license: "",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 0.1 },
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
        model_exchange: None,
    };
    const STATE_OUTPUTS: &'static [(usize, usize, usize)] = &[(X as usize, 0, 1)];
    fn variables() -> &'static [Variable] {
        &VARS
    }
    fn state_names() -> &'static [&'static str] {
        &["x"]
    }
    fn new(values: &[f64], _t: f64) -> Result<Self, String> {
        Ok(Toy { x: [values[X0 as usize]], k: values[K as usize] })
    }
    fn do_step(&mut self, values: &[f64], _t: f64, h: f64) -> Result<(), String> {
        let (k, u) = (self.k, values[U as usize]);
        // Exact solution of x' = -k x + u over h (k > 0), or x + u h for k = 0.
        self.x[0] = if k > 0.0 { u / k + (self.x[0] - u / k) * libm::exp(-k * h) } else { self.x[0] + u * h };
        Ok(())
    }
    fn parameters_changed(&mut self, values: &[f64]) {
        self.k = values[K as usize];
    }
    fn outputs(&self, values: &mut [f64], _t: f64) {
        values[X as usize] = self.x[0];
        values[Y as usize] = self.x[0] + values[U as usize];
    }
    fn states(&self) -> &[f64] {
        &self.x
    }
    fn set_states(&mut self, s: &[f64]) {
        self.x.copy_from_slice(s);
    }
}

type Log = Arc<Mutex<Vec<(Status, Category, String)>>>;

struct Recorder(Log);
impl Logger for Recorder {
    fn log(&self, status: Status, category: Category, message: &str) {
        self.0.lock().unwrap().push((status, category, message.to_string()));
    }
}

fn new_toy() -> (Instance<Toy>, Log) {
    let log: Log = Arc::default();
    let guid = crate::xml::guid::<Toy>();
    let inst = Instance::<Toy>::instantiate(
        "toy",
        Interface::CoSimulation,
        &guid,
        None,
        Box::new(Recorder(log.clone())),
        false,
    )
    .expect("instantiate");
    (inst, log)
}

fn last_error(log: &Log) -> String {
    log.lock().unwrap().iter().rev().find(|e| e.0 == Status::Error).map(|e| e.2.clone()).unwrap_or_default()
}

fn in_mode(mode: Mode) -> (Instance<Toy>, Log) {
    let (mut i, log) = new_toy();
    match mode {
        Mode::Instantiated => {}
        Mode::InitializationMode => assert_eq!(i.enter_initialization_mode(), Status::Ok),
        Mode::StepComplete | Mode::Terminated | Mode::Error => {
            assert_eq!(i.enter_initialization_mode(), Status::Ok);
            assert_eq!(i.exit_initialization_mode(), Status::Ok);
            if mode == Mode::Terminated {
                assert_eq!(i.terminate(), Status::Ok);
            }
            if mode == Mode::Error {
                assert_eq!(i.do_step(0.0, -1.0), Status::Error);
            }
        }
        Mode::Fatal => i.poison(Func::DoStep, "test"),
        Mode::EventMode | Mode::ContinuousTimeMode => unreachable!("a Co-Simulation instance (see me_tests.rs)"),
    }
    assert_eq!(i.mode(), mode);
    (i, log)
}

/// A state saved in StepComplete by another instance, and its serialized bytes.
fn saved() -> (FmuState<Toy>, Vec<u8>) {
    let (mut i, _) = in_mode(Mode::StepComplete);
    let s = i.get_fmu_state().unwrap();
    let mut bytes = vec![0; i.serialized_fmu_state_size(&s).unwrap()];
    assert_eq!(i.serialize_fmu_state(&s, &mut bytes), Status::Ok);
    (s, bytes)
}

fn ok_of<T>(r: Result<T, Status>) -> Status {
    r.map_or_else(|s| s, |_| Status::Ok)
}

/// Every function with a direct method, called in every state: refused exactly where the
/// table says so, with a message naming the function and the state.
#[test]
fn allowed_states_table_is_enforced() {
    type Call = fn(&mut Instance<Toy>) -> Status;
    let calls: &[(Func, Call)] = &[
        (Func::SetupExperiment, |i| i.setup_experiment(None, 0.0, None)),
        (Func::EnterInitializationMode, |i| i.enter_initialization_mode()),
        (Func::ExitInitializationMode, |i| i.exit_initialization_mode()),
        (Func::Terminate, |i| i.terminate()),
        (Func::Reset, |i| i.reset()),
        (Func::GetFloat64, |i| i.get_real(&[X], &mut [0.0])),
        (Func::SetFloat64, |i| i.set_real(&[U], &[0.5])),
        (Func::DoStep, |i| {
            let t = i.time();
            i.do_step(t, 0.1)
        }),
        (Func::SetDebugLogging, |i| i.set_debug_logging(false, &[])),
        (Func::GetFmuState, |i| ok_of(i.get_fmu_state())),
        (Func::SetFmuState, |i| i.set_fmu_state(&saved().0)),
        (Func::FreeFmuState, |i| i.free_fmu_state()),
        (Func::SerializedFmuStateSize, |i| ok_of(i.serialized_fmu_state_size(&saved().0))),
        (Func::SerializeFmuState, |i| i.serialize_fmu_state(&saved().0, &mut [0; 1024])),
        (Func::DeserializeFmuState, |i| ok_of(i.deserialize_fmu_state(&saved().1))),
    ];
    // The Model Exchange states cannot be reached by a Co-Simulation instance; me_tests.rs
    // checks the table there.
    for &mode in Mode::ALL.iter().filter(|m| !matches!(m, Mode::EventMode | Mode::ContinuousTimeMode)) {
        for (f, call) in calls {
            let (mut inst, log) = in_mode(mode);
            let status = call(&mut inst);
            let allowed = f.allowed() & mode.bit() != 0;
            assert_eq!(status == Status::Ok, allowed, "{} in {}: {status:?}", f.name(), mode.name());
            if !allowed {
                let msg = last_error(&log);
                assert!(msg.starts_with(f.name()) && msg.contains(mode.name()), "{msg}");
            }
        }
    }
}

#[test]
fn an_error_is_a_state_that_only_reset_leaves() {
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.do_step(0.5, 0.1), Status::Error);
    assert!(last_error(&log).contains("currentCommunicationPoint = 0.5 does not match the FMU's time 0"));
    assert_eq!(i.mode(), Mode::Error);
    assert_eq!(i.do_step(0.0, 0.1), Status::Error);
    assert_eq!(i.set_real(&[U], &[1.0]), Status::Error);
    let mut y = [0.0];
    assert_eq!(i.get_real(&[X], &mut y), Status::Ok, "getters work in Error, for diagnosis");
    assert_eq!(y[0], 2.0);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.mode(), Mode::Instantiated);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1), Status::Ok);
}

#[test]
fn fatal_only_frees() {
    let (mut i, log) = in_mode(Mode::Fatal);
    assert_eq!(i.reset(), Status::Error);
    assert_eq!(i.mode(), Mode::Fatal);
    assert!(
        log.lock().unwrap().iter().any(|e| e.0 == Status::Fatal && e.2.contains("fmi2DoStep: internal error (test)"))
    );
}

#[test]
fn steps_follow_the_closed_form_and_outputs_describe_t_plus_h() {
    let (mut i, _) = new_toy();
    assert_eq!(i.setup_experiment(None, 1.0, Some(2.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[U, K], &[0.5, 2.0]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let n = 10;
    let h = 0.1;
    for s in 0..n {
        assert_eq!(i.do_step(1.0 + s as f64 * h, h), Status::Ok);
    }
    let mut out = [0.0; 2];
    assert_eq!(i.get_real(&[X, Y], &mut out), Status::Ok);
    // x(t) = u/k + (x0 - u/k) e^{-k t} with t = 1 s; the exact step composes to it up to
    // rounding (10 products of exponentials: a few ulp).
    let exact = 0.25 + (2.0 - 0.25) * libm::exp(-2.0);
    assert!((out[0] - exact).abs() < 1e-14, "{} vs {exact}", out[0]);
    assert_eq!(out[1], out[0] + 0.5);
    assert_eq!(i.get_real_status(StatusKind::LastSuccessfulTime), Ok(2.0));
    assert_eq!(i.get_boolean_status(StatusKind::Terminated), Ok(false));
}

#[test]
fn outputs_in_initialization_mode_reflect_what_was_just_set() {
    let (mut i, _) = in_mode(Mode::InitializationMode);
    let mut y = [0.0];
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    assert_eq!(y[0], 2.0);
    assert_eq!(i.set_real(&[X0, U], &[3.0, 1.0]), Status::Ok);
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    assert_eq!(y[0], 4.0);
}

#[test]
fn direct_feedthrough_outputs_follow_inputs_between_steps() {
    let (mut i, _) = in_mode(Mode::StepComplete);
    let mut y = [0.0];
    assert_eq!(i.set_real(&[U], &[1.5]), Status::Ok);
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    assert_eq!(y[0], 3.5);
}

#[test]
fn fixed_parameters_are_refused_after_initialization_tunable_ones_take_effect() {
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.set_real(&[K], &[0.0]), Status::Ok);
    assert_eq!(i.set_real(&[U], &[1.0]), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
    let mut x = [0.0];
    i.get_real(&[X], &mut x);
    assert_eq!(x[0], 2.5, "k = 0 took effect at the next step: x = x0 + u h");
    assert_eq!(i.set_real(&[X0], &[1.0]), Status::Error);
    assert!(
        last_error(&log).contains("x0 (fixed parameter) cannot be set in state StepComplete"),
        "{}",
        last_error(&log)
    );
}

#[test]
fn refused_array_writes_change_nothing() {
    for bad in [f64::NAN, f64::INFINITY, -1.0, 2e6] {
        let (mut i, log) = in_mode(Mode::StepComplete);
        assert_eq!(i.set_real(&[U, K], &[7.0, bad]), Status::Error);
        let msg = last_error(&log);
        assert!(msg.contains("vr[1] = 3: k = "), "{msg}");
        assert!(msg.contains("t = 0"), "{msg}");
        assert_eq!(i.values()[U as usize], 0.0, "the valid element before the bad one was not written");
        assert_eq!(i.values()[K as usize], 1.0);
    }
}

#[test]
fn unknown_and_mistyped_value_references_are_refused() {
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.get_real(&[99], &mut [0.0]), Status::Error);
    assert!(last_error(&log).contains("vr[0] = 99: unknown value reference (this FMU has value references 0..4)"));
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.get_integer(&[X], &mut [0]), Status::Error);
    assert!(last_error(&log).contains("is the Real variable x, not of type Integer"), "{}", last_error(&log));
    let (mut i, _) = in_mode(Mode::StepComplete);
    assert_eq!(i.set_real(&[Y], &[1.0]), Status::Error, "outputs cannot be set");
    let (mut i, _) = in_mode(Mode::StepComplete);
    assert_eq!(i.get_string_count(&[]), Status::Ok);
    assert_eq!(i.get_string_count(&[0]), Status::Error);
}

#[test]
fn a_step_that_produces_non_finite_states_is_rolled_back() {
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.set_real(&[K, U], &[0.0, 1e308]), Status::Ok);
    assert_eq!(i.do_step(0.0, 10.0), Status::Error);
    let msg = last_error(&log);
    assert!(msg.contains("state x became inf during the step from t = 0 to 10"), "{msg}");
    let mut x = [0.0];
    assert_eq!(i.get_real(&[X], &mut x), Status::Ok);
    assert_eq!(x[0], 2.0);
    assert_eq!(i.time(), 0.0);
}

#[test]
fn communication_points_and_stop_time_tolerances() {
    let (mut i, _) = new_toy();
    i.setup_experiment(None, 0.0, Some(1.0));
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    // A master accumulating t += 0.1 drifts by a few ulp; that is accepted.
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(i.do_step(t, 0.1), Status::Ok, "t = {t}");
        t += 0.1;
    }
    assert_ne!(t, 1.0, "the accumulated time is not exactly 1: {t}");
    // A slight overshoot of the stop time (rounding in the master) is accepted.
    let (mut i, _) = new_toy();
    i.setup_experiment(None, 0.0, Some(1.0));
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(i.do_step(0.0, 1.0 + 1e-12), Status::Ok);
    let (mut i, log) = new_toy();
    i.setup_experiment(None, 0.0, Some(1.0));
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(i.do_step(0.0, 1.001), Status::Error);
    assert!(last_error(&log).contains("exceeds stopTime = 1"));
}

#[test]
fn zero_and_negative_steps_are_refused() {
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let (mut i, log) = in_mode(Mode::StepComplete);
        assert_eq!(i.do_step(0.0, h), Status::Error);
        assert!(last_error(&log).contains("communicationStepSize"), "{h}");
    }
}

#[test]
fn wrong_guid_and_model_exchange_are_refused_with_both_values_logged() {
    let log: Log = Arc::default();
    assert!(
        Instance::<Toy>::instantiate(
            "a",
            Interface::CoSimulation,
            "{nope}",
            None,
            Box::new(Recorder(log.clone())),
            false
        )
        .is_none()
    );
    let msg = last_error(&log);
    assert!(msg.contains("fmuGUID = \"{nope}\"") && msg.contains(&crate::xml::guid::<Toy>()), "{msg}");
    let guid = crate::xml::guid::<Toy>();
    assert!(
        Instance::<Toy>::instantiate(
            "a",
            Interface::ModelExchange,
            &guid,
            None,
            Box::new(Recorder(log.clone())),
            false
        )
        .is_none()
    );
    assert!(last_error(&log).contains("fmi2ModelExchange is not supported"));
}

#[test]
fn malformed_resource_location_is_a_warning_only() {
    let log: Log = Arc::default();
    let guid = crate::xml::guid::<Toy>();
    let i = Instance::<Toy>::instantiate(
        "a",
        Interface::CoSimulation,
        &guid,
        Some("::bad"),
        Box::new(Recorder(log.clone())),
        false,
    );
    assert!(i.is_some());
    assert!(log.lock().unwrap().iter().any(|e| e.0 == Status::Warning && e.1 == Category::Warning));
    let i = Instance::<Toy>::instantiate(
        "a",
        Interface::CoSimulation,
        &guid,
        Some("file:///tmp/x%20y"),
        Box::new(Recorder(log)),
        false,
    );
    assert_eq!(i.unwrap().resource_dir(), Some(std::path::Path::new("/tmp/x y")));
}

#[test]
fn debug_logging_filters_by_category_and_quiet_by_default() {
    let (mut i, log) = in_mode(Mode::StepComplete);
    let before = log.lock().unwrap().len();
    i.set_real(&[U], &[1.0]);
    assert_eq!(log.lock().unwrap().len(), before, "logging off: no call log");
    assert_eq!(i.set_debug_logging(true, &["logCalls"]), Status::Ok);
    i.set_real(&[U], &[2.0]);
    let last = log.lock().unwrap().last().cloned().unwrap();
    assert_eq!((last.0, last.1), (Status::Ok, Category::Calls));
    assert!(last.2.contains("u = 2"), "{}", last.2);
    i.terminate();
    assert!(
        log.lock().unwrap().iter().all(|e| e.1 != Category::Events || e.0 != Status::Ok || !e.2.contains("terminated"))
    );
    assert_eq!(i.set_debug_logging(true, &["bogus"]), Status::Error);
}

/// Regression: a refused read used to leave the non-finite outputs in the values.
#[test]
fn non_finite_outputs_never_replace_the_last_good_ones() {
    let (mut i, log) = in_mode(Mode::StepComplete);
    let mut y = [0.0];
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    assert_eq!(i.set_real(&[U], &[f64::MAX]), Status::Ok, "x + u = 2 + MAX is still finite");
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    let (mut i, log2) = in_mode(Mode::StepComplete);
    assert_eq!(i.set_real(&[K, U], &[0.0, f64::MAX]), Status::Ok);
    // The step keeps x = 2 + MAX/2 finite, so it is accepted; the outputs are computed at the
    // first read, where y = x + u overflows: that read is refused and the values keep the
    // outputs of t = 0.
    assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
    assert_eq!(i.time(), 0.5);
    assert_eq!(i.values()[Y as usize], 2.0, "outputs are not computed by the step");
    assert_eq!(i.get_real(&[Y], &mut y), Status::Error);
    assert!(last_error(&log2).contains("output y = inf is not finite at t = 0.5"), "{}", last_error(&log2));
    assert_eq!(i.values()[Y as usize], 2.0, "the outputs of t = 0 are kept");
    assert_eq!(i.mode(), Mode::Error);
    drop(log);
}

/// A read of state outputs only copies the states: after a step and a new input, `x` is
/// read without computing `y` (which stays as it was until it is read), and the values are
/// the ones a full computation gives.
#[test]
fn reads_of_state_outputs_only_copy_the_states() {
    let (mut i, _log) = in_mode(Mode::StepComplete);
    let mut v = [0.0];
    assert_eq!(i.get_real(&[Y], &mut v), Status::Ok);
    let y0 = v[0];
    assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
    assert_eq!(i.set_real(&[U], &[3.0]), Status::Ok);
    assert_eq!(i.get_real(&[X], &mut v), Status::Ok);
    let x = 2.0 * libm::exp(-0.5);
    assert_eq!(v[0], x);
    assert_eq!(i.values()[Y as usize], y0, "y is not computed by a read of x");
    assert_eq!(i.get_real(&[Y, X], &mut [0.0; 2][..]), Status::Ok);
    assert_eq!(i.values()[Y as usize], x + 3.0);
    // the same after a restored state, and in Initialization Mode (where x0 moves x) the
    // full computation runs
    let (mut j, _log) = in_mode(Mode::InitializationMode);
    assert_eq!(j.set_real(&[X0], &[5.0]), Status::Ok);
    assert_eq!(j.get_real(&[X], &mut v), Status::Ok);
    assert_eq!(v[0], 5.0);
}

/// Regression: with `STATE_OUTPUTS`, a read of the states must not hide a non-finite
/// output from the next read of it.
#[test]
fn a_state_read_does_not_mark_the_other_outputs_fresh() {
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.set_real(&[K, U], &[0.0, f64::MAX]), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
    let mut v = [0.0];
    assert_eq!(i.get_real(&[X], &mut v), Status::Ok, "x = 2 + MAX/2 is finite");
    assert_eq!(i.get_real(&[Y], &mut v), Status::Error);
    assert!(last_error(&log).contains("output y = inf is not finite at t = 0.5"), "{}", last_error(&log));
}

/// The scratch buffer is not copied before each output computation: every writer of inputs
/// and parameters must keep it equal to the values outside outputs and locals.
#[test]
fn scratch_matches_values_outside_outputs() {
    let same = |i: &Instance<Toy>| {
        VARS.iter()
            .filter(|v| !matches!(v.causality, Causality::Output | Causality::Local))
            .all(|v| i.scratch[v.vr as usize].to_bits() == i.values[v.vr as usize].to_bits())
    };
    let (mut i, _log) = in_mode(Mode::StepComplete);
    assert!(same(&i));
    let saved = i.get_fmu_state().unwrap();
    let mut y = [0.0];
    for k in 0..4 {
        assert_eq!(i.set_real(&[U, K], &[k as f64, 0.5 + k as f64]), Status::Ok);
        assert!(same(&i));
        assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
        assert_eq!(y[0], i.values()[X as usize] + k as f64, "y = x + u with the u just set");
        assert_eq!(i.do_step(k as f64 * 0.1, 0.1), Status::Ok);
        assert!(same(&i));
    }
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert!(same(&i));
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    assert_eq!(y[0], 2.0, "the restored u = 0 is used, not the last one set");
    assert_eq!(i.reset(), Status::Ok);
    assert!(same(&i));
}

/// Regression: a status query of a kind the FMU cannot give used to return fmi2Error and
/// move the instance to the Error state. FMI 2.0.4 §2.1.3: "fmi2Discard is returned also if
/// the slave is not able to return the required status information"; the instance stays
/// where it was, and a step afterwards gives what a run without the query gives.
#[test]
fn status_query_of_unavailable_kind_is_discard_and_instance_steps_on() {
    let unknown = [StatusKind::Unknown(4), StatusKind::Unknown(-1), StatusKind::Unknown(i32::MAX)];
    let all =
        [StatusKind::DoStepStatus, StatusKind::PendingStatus, StatusKind::LastSuccessfulTime, StatusKind::Terminated];
    type Query = fn(&mut Instance<Toy>, StatusKind) -> Status;
    let queries: [(Func, Query, &[StatusKind]); 5] = [
        (Func::GetStatus, |i, k| i.get_other_status(Func::GetStatus, k), &all),
        (Func::GetRealStatus, |i, k| ok_of(i.get_real_status(k)), &all),
        (Func::GetIntegerStatus, |i, k| i.get_other_status(Func::GetIntegerStatus, k), &all),
        (Func::GetBooleanStatus, |i, k| ok_of(i.get_boolean_status(k)), &all),
        (Func::GetStringStatus, |i, k| i.get_other_status(Func::GetStringStatus, k), &all),
    ];
    let clean = {
        let (mut i, _) = in_mode(Mode::StepComplete);
        assert_eq!(i.do_step(0.0, 0.1), Status::Ok);
        let mut x = [0.0];
        assert_eq!(i.get_real(&[X], &mut x), Status::Ok);
        x[0].to_bits()
    };
    let mut checked = 0;
    for (f, query, kinds) in queries {
        let given = |k: StatusKind| {
            matches!((f, k), (Func::GetRealStatus, StatusKind::LastSuccessfulTime))
                || matches!((f, k), (Func::GetBooleanStatus, StatusKind::Terminated))
        };
        for &kind in kinds.iter().chain(&unknown).filter(|&&k| !given(k)) {
            for mode in [Mode::StepComplete, Mode::Terminated, Mode::Error] {
                let (mut i, log) = in_mode(mode);
                log.lock().unwrap().clear();
                assert_eq!(query(&mut i, kind), Status::Discard, "{} {kind:?} in {}", f.name(), mode.name());
                assert_eq!(i.mode(), mode, "{} {kind:?}: the instance must stay in {}", f.name(), mode.name());
                let records = log.lock().unwrap().clone();
                assert!(
                    records.len() == 1
                        && records[0].0 == Status::Discard
                        && records[0].1 == Category::Warning
                        && records[0].2.starts_with(&format!("{}: status kind ", f.name()))
                        && records[0].2.contains("is not available: ")
                        && records[0].2.contains(&format!("stays in state {}", mode.name())),
                    "{} {kind:?}: {records:?}",
                    f.name()
                );
                if mode == Mode::StepComplete {
                    assert_eq!(i.do_step(0.0, 0.1), Status::Ok, "{} {kind:?}: steps on", f.name());
                    let mut x = [0.0];
                    assert_eq!(i.get_real(&[X], &mut x), Status::Ok);
                    assert_eq!(x[0].to_bits(), clean, "{} {kind:?}: the step differs from a clean run", f.name());
                }
                checked += 1;
            }
        }
    }
    // 5 functions x 7 kinds, less the 2 given, in 3 states.
    assert_eq!(checked, (5 * 7 - 2) * 3);
    // The kind names: the C enumerator, or the number that is not one.
    let (mut i, log) = in_mode(Mode::StepComplete);
    assert_eq!(i.get_other_status(Func::GetStatus, StatusKind::DoStepStatus), Status::Discard);
    assert_eq!(ok_of(i.get_real_status(StatusKind::Unknown(-1))), Status::Discard);
    let texts: Vec<String> = log.lock().unwrap().iter().map(|e| e.2.clone()).collect();
    assert!(texts.iter().any(|t| t.starts_with("fmi2GetStatus: status kind fmi2DoStepStatus is not available")));
    assert!(
        texts.iter().any(|t| t.starts_with(
            "fmi2GetRealStatus: status kind 4294967295 (-1 as a signed C int) is not available: it is not an fmi2StatusKind"
        )),
        "{texts:?}"
    );
}
