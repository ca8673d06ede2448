//! The panic path of the runtime's C ABI, which the real models never take (they do not
//! panic): a test-only model, `Bomb`, exported through the same `export_fmi2!` wrappers as
//! the FMUs, panics inside `do_step` or `outputs` on demand. Called through the C ABI
//! function pointers with the recording C logger of `src/c/recording_logger.c`, it shows:
//!
//! - the call that panics returns fmi2Fatal, and the panic message reaches the logger (a
//!   record of status fmi2Fatal naming the function and the message, `%` escaped once);
//! - every later call of every instance function with valid arguments is refused with
//!   fmi2Error and a logged reason, without a crash; only `fmi2FreeFMUstate` (of a state
//!   saved before the panic) and `fmi2FreeInstance` still work;
//! - another instance of the same model in the same process steps on, bit-identical to a
//!   run in which no panic happened.

#![allow(clippy::type_complexity)]

use std::ffi::{CString, c_char};

use fmu_host::raw::{ERROR, FATAL, OK, status_name};
use fmu_host::recording::{self, LogRecord, LogSink, record_problem};
use fmu_runtime::ffi::*;
use fmu_runtime::vars::{DefaultExperiment, ModelInfo, Variability, Variable, numbered};
use fmu_runtime::{Model, xml};

/// x' = -x + u, y = x + u; `bomb` = 1 makes the next step panic, 2 the next output
/// computation.
#[derive(Clone, Debug)]
struct Bomb {
    x: [f64; 1],
}

const RAW: &[Variable] = &[
    Variable::input("u", 0.0, None, "input"),
    Variable::input("bomb", 0.0, None, "1: the next fmi2DoStep panics; 2: the next output computation panics"),
    Variable::output("y", None, "x + u").depends_on(&["u", "bomb"]),
    Variable::output("x", None, "state"),
    Variable::parameter("x0", Variability::Fixed, 1.0, None, "initial state"),
];
static VARS: [Variable; 5] = numbered::<5>(RAW);
const U: u32 = 0;
const BOMB: u32 = 1;
const Y: u32 = 2;
const X: u32 = 3;
const X0: u32 = 4;

/// The panic message: a `%` shows whether the text is escaped exactly once on its way to
/// the host's printf-style logger.
const BOOM: &str = "Bomb went off (100% on purpose)";

impl Model for Bomb {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Bomb",
        description: "test-only model that panics on demand",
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
    fn variables() -> &'static [Variable] {
        &VARS
    }
    fn state_names() -> &'static [&'static str] {
        &["x"]
    }
    fn new(values: &[f64], _t: f64) -> Result<Self, String> {
        Ok(Bomb { x: [values[X0 as usize]] })
    }
    fn do_step(&mut self, values: &[f64], t: f64, h: f64) -> Result<(), String> {
        if values[BOMB as usize] == 1.0 {
            panic!("{BOOM} in do_step at t = {t}");
        }
        let u = values[U as usize];
        self.x[0] = u + (self.x[0] - u) * libm::exp(-h);
        Ok(())
    }
    fn outputs(&self, values: &mut [f64], t: f64) {
        if values[BOMB as usize] == 2.0 {
            panic!("{BOOM} in outputs at t = {t}");
        }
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

// Mangled names (`any()` never holds): this test binary also links the real models.
fmu_runtime::export_fmi2!(Bomb, unmangled_if = any());

use fmi2_exports as e;

const H: f64 = 0.1;

/// An instance with its own log sink, freed on drop.
struct Inst {
    c: fmi2Component,
    sink: LogSink,
    name: String,
}

impl Inst {
    fn new(name: &str) -> Inst {
        let sink = LogSink::new();
        let rec = recording::callbacks(&sink);
        let callbacks = fmi2CallbackFunctions {
            logger: rec.logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: rec.componentEnvironment,
        };
        let instantiate: fmi2InstantiateTYPE = e::fmi2Instantiate;
        let cname = CString::new(name).unwrap();
        let guid = CString::new(xml::guid::<Bomb>()).unwrap();
        // SAFETY: valid strings and callbacks for the duration of the call.
        let c = unsafe { instantiate(cname.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0) };
        assert!(!c.is_null(), "{name}: {:#?}", sink.take());
        let inst = Inst { c, sink, name: name.to_string() };
        let _ = inst.log();
        inst
    }

    /// The records since the last call, each checked against the logging rules.
    fn log(&self) -> Vec<LogRecord> {
        let log = self.sink.take();
        for r in &log {
            if let Some(p) = record_problem(r, &self.name) {
                panic!("{}: {p}", self.name);
            }
        }
        log
    }

    fn set(&self, vr: u32, v: f64) -> u32 {
        let set: fmi2SetRealTYPE = e::fmi2SetReal;
        // SAFETY: a live component; one element each.
        unsafe { set(self.c, &vr, 1, &v) }
    }

    fn get(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        let get: fmi2GetRealTYPE = e::fmi2GetReal;
        let mut v = vec![f64::NAN; vrs.len()];
        // SAFETY: a live component; `vrs.len()` elements each.
        let st = unsafe { get(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (st, v)
    }

    fn step(&self, t: f64) -> u32 {
        let step: fmi2DoStepTYPE = e::fmi2DoStep;
        // SAFETY: a live component.
        unsafe { step(self.c, t, H, 1) }
    }

    /// Set-up and initialization, to StepComplete at t = 0.
    fn initialize(&self) {
        let setup: fmi2SetupExperimentTYPE = e::fmi2SetupExperiment;
        let enter: fmi2EnterInitializationModeTYPE = e::fmi2EnterInitializationMode;
        let exit: fmi2EnterInitializationModeTYPE = e::fmi2ExitInitializationMode;
        // SAFETY: a live component.
        unsafe {
            assert_eq!(setup(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(enter(self.c), OK);
            assert_eq!(exit(self.c), OK);
        }
        assert!(self.log().iter().all(|r| r.status == OK));
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        let free: fmi2FreeInstanceTYPE = e::fmi2FreeInstance;
        // SAFETY: a live component, freed once.
        unsafe { free(self.c) };
    }
}

/// Step `k` of a run: its input, then the step, then the outputs (as bits).
fn step_k(inst: &Inst, k: usize) -> Vec<u64> {
    let t = k as f64 * H;
    assert_eq!(inst.set(U, libm::sin(1.7 * t)), OK);
    assert_eq!(inst.step(t), OK, "{} step {k}: {:#?}", inst.name, inst.log());
    let (st, v) = inst.get(&[X, Y]);
    assert_eq!(st, OK, "{} step {k}: {:#?}", inst.name, inst.log());
    v.iter().map(|x| x.to_bits()).collect()
}

const STEPS: usize = 20;
/// The step of the other instance's run during which the panic happens.
const PANIC_AT: usize = 7;

/// The outputs of a run of `STEPS` steps on a fresh instance in which nothing panics.
fn clean_run(name: &str) -> Vec<Vec<u64>> {
    let inst = Inst::new(name);
    inst.initialize();
    (0..STEPS).map(|k| step_k(&inst, k)).collect()
}

/// Every instance function of the API with valid arguments (for this model; none are
/// accepted in the Fatal state), by C name.
fn every_function() -> Vec<(&'static str, Box<dyn Fn(fmi2Component) -> u32>)> {
    let vr = [U];
    let out = [Y];
    // SAFETY (every call): `c` is a live component; every pointer is valid for the number of
    // elements passed with it.
    vec![
        (
            "fmi2SetDebugLogging",
            Box::new(|c| unsafe { e::fmi2SetDebugLogging(c, 1, 1, [c"logEvents".as_ptr()].as_ptr()) }),
        ),
        ("fmi2SetupExperiment", Box::new(|c| unsafe { e::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) })),
        ("fmi2EnterInitializationMode", Box::new(|c| unsafe { e::fmi2EnterInitializationMode(c) })),
        ("fmi2ExitInitializationMode", Box::new(|c| unsafe { e::fmi2ExitInitializationMode(c) })),
        ("fmi2Terminate", Box::new(|c| unsafe { e::fmi2Terminate(c) })),
        ("fmi2Reset", Box::new(|c| unsafe { e::fmi2Reset(c) })),
        ("fmi2GetReal", Box::new(move |c| unsafe { e::fmi2GetReal(c, out.as_ptr(), 1, [0.0].as_mut_ptr()) })),
        ("fmi2GetInteger", Box::new(|c| unsafe { e::fmi2GetInteger(c, std::ptr::null(), 0, std::ptr::null_mut()) })),
        ("fmi2GetBoolean", Box::new(|c| unsafe { e::fmi2GetBoolean(c, std::ptr::null(), 0, std::ptr::null_mut()) })),
        ("fmi2GetString", Box::new(|c| unsafe { e::fmi2GetString(c, std::ptr::null(), 0, std::ptr::null_mut()) })),
        ("fmi2SetReal", Box::new(move |c| unsafe { e::fmi2SetReal(c, vr.as_ptr(), 1, [0.5].as_ptr()) })),
        ("fmi2SetInteger", Box::new(|c| unsafe { e::fmi2SetInteger(c, std::ptr::null(), 0, std::ptr::null()) })),
        ("fmi2SetBoolean", Box::new(|c| unsafe { e::fmi2SetBoolean(c, std::ptr::null(), 0, std::ptr::null()) })),
        ("fmi2SetString", Box::new(|c| unsafe { e::fmi2SetString(c, std::ptr::null(), 0, std::ptr::null()) })),
        (
            "fmi2GetFMUstate",
            Box::new(|c| {
                let mut s: fmi2FMUstate = std::ptr::null_mut();
                let st = unsafe { e::fmi2GetFMUstate(c, &mut s) };
                assert!(s.is_null(), "a state came back from a poisoned instance");
                st
            }),
        ),
        // The state-taking functions get a real state of another instance (see the caller).
        ("fmi2DoStep", Box::new(|c| unsafe { e::fmi2DoStep(c, PANIC_AT as f64 * H, H, 1) })),
        ("fmi2CancelStep", Box::new(|c| unsafe { e::fmi2CancelStep(c) })),
        ("fmi2GetStatus", Box::new(|c| unsafe { e::fmi2GetStatus(c, 0, &mut 0) })),
        ("fmi2GetRealStatus", Box::new(|c| unsafe { e::fmi2GetRealStatus(c, 2, &mut 0.0) })),
        ("fmi2GetIntegerStatus", Box::new(|c| unsafe { e::fmi2GetIntegerStatus(c, 1, &mut 0) })),
        ("fmi2GetBooleanStatus", Box::new(|c| unsafe { e::fmi2GetBooleanStatus(c, 3, &mut 0) })),
        (
            "fmi2GetStringStatus",
            Box::new(|c| {
                let mut s: fmi2String = std::ptr::null();
                unsafe { e::fmi2GetStringStatus(c, 1, &mut s) }
            }),
        ),
        (
            "fmi2GetDirectionalDerivative",
            Box::new(move |c| unsafe {
                e::fmi2GetDirectionalDerivative(c, out.as_ptr(), 1, vr.as_ptr(), 1, [1.0].as_ptr(), [0.0].as_mut_ptr())
            }),
        ),
        (
            "fmi2SetRealInputDerivatives",
            Box::new(move |c| unsafe {
                e::fmi2SetRealInputDerivatives(c, vr.as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
            }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            Box::new(move |c| unsafe {
                e::fmi2GetRealOutputDerivatives(c, out.as_ptr(), 1, [1].as_ptr(), [0.0].as_mut_ptr())
            }),
        ),
        ("fmi2EnterEventMode", Box::new(|c| unsafe { e::fmi2EnterEventMode(c) })),
        (
            "fmi2NewDiscreteStates",
            Box::new(|c| {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: 0,
                    terminateSimulation: 0,
                    nominalsOfContinuousStatesChanged: 0,
                    valuesOfContinuousStatesChanged: 0,
                    nextEventTimeDefined: 0,
                    nextEventTime: 0.0,
                };
                unsafe { e::fmi2NewDiscreteStates(c, &mut info) }
            }),
        ),
        ("fmi2EnterContinuousTimeMode", Box::new(|c| unsafe { e::fmi2EnterContinuousTimeMode(c) })),
        ("fmi2CompletedIntegratorStep", Box::new(|c| unsafe { e::fmi2CompletedIntegratorStep(c, 1, &mut 0, &mut 0) })),
        ("fmi2SetTime", Box::new(|c| unsafe { e::fmi2SetTime(c, 0.5) })),
        ("fmi2SetContinuousStates", Box::new(|c| unsafe { e::fmi2SetContinuousStates(c, [1.0].as_ptr(), 1) })),
        ("fmi2GetDerivatives", Box::new(|c| unsafe { e::fmi2GetDerivatives(c, [0.0].as_mut_ptr(), 1) })),
        ("fmi2GetEventIndicators", Box::new(|c| unsafe { e::fmi2GetEventIndicators(c, [0.0].as_mut_ptr(), 0) })),
        ("fmi2GetContinuousStates", Box::new(|c| unsafe { e::fmi2GetContinuousStates(c, [0.0].as_mut_ptr(), 1) })),
        (
            "fmi2GetNominalsOfContinuousStates",
            Box::new(|c| unsafe { e::fmi2GetNominalsOfContinuousStates(c, [0.0].as_mut_ptr(), 1) }),
        ),
    ]
}

/// The five functions that take an existing FMU state, with `s` (a state saved by another
/// instance before the panic) and its serialized bytes.
fn every_state_function(
    s: fmi2FMUstate,
    bytes: &[c_char],
) -> Vec<(&'static str, Box<dyn Fn(fmi2Component) -> u32 + '_>)> {
    // SAFETY (every call): `c` is a live component, `s` a live state of this model, `bytes`
    // its serialization; the out pointers are writable.
    vec![
        ("fmi2SetFMUstate", Box::new(move |c| unsafe { e::fmi2SetFMUstate(c, s) })),
        (
            "fmi2GetFMUstate",
            Box::new(move |c| {
                let mut into = s;
                unsafe { e::fmi2GetFMUstate(c, &mut into) }
            }),
        ),
        ("fmi2SerializedFMUstateSize", Box::new(move |c| unsafe { e::fmi2SerializedFMUstateSize(c, s, &mut 0) })),
        (
            "fmi2SerializeFMUstate",
            Box::new(move |c| {
                let mut buf = vec![0 as c_char; bytes.len()];
                unsafe { e::fmi2SerializeFMUstate(c, s, buf.as_mut_ptr(), buf.len()) }
            }),
        ),
        (
            "fmi2DeSerializeFMUstate",
            Box::new(move |c| {
                let mut out: fmi2FMUstate = std::ptr::null_mut();
                let st = unsafe { e::fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut out) };
                assert!(out.is_null(), "a state came back from a poisoned instance");
                st
            }),
        ),
    ]
}

/// Regression for the untested panic path: a panic inside the model is fmi2Fatal with the
/// message logged, the instance refuses everything but freeing, and another instance of
/// the same FMU in the same process is unaffected, to the bit.
fn a_panic_is_fatal_for_its_instance_only(bomb: f64, function: &str, what: &str) {
    let clean = clean_run(&format!("clean-{what}"));
    let victim = Inst::new(&format!("victim-{what}"));
    let bystander = Inst::new(&format!("bystander-{what}"));
    victim.initialize();
    bystander.initialize();
    let mut rows = Vec::new();
    for (k, row) in clean.iter().enumerate().take(PANIC_AT) {
        assert_eq!(&step_k(&victim, k), row, "victim before the panic, step {k}");
        rows.push(step_k(&bystander, k));
    }
    // A state and its bytes saved before the panic, by the victim: freeing it must still work.
    let mut saved: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: a live component; valid out pointers; the buffer has `size` bytes.
    let bytes = unsafe {
        assert_eq!(e::fmi2GetFMUstate(victim.c, &mut saved), OK);
        assert_eq!(e::fmi2SerializedFMUstateSize(victim.c, saved, &mut size), OK);
        let mut b = vec![0 as c_char; size];
        assert_eq!(e::fmi2SerializeFMUstate(victim.c, saved, b.as_mut_ptr(), size), OK);
        b
    };
    let _ = victim.log();

    // The panic.
    let t = PANIC_AT as f64 * H;
    assert_eq!(victim.set(BOMB, bomb), OK);
    let st = if function == "fmi2DoStep" {
        victim.step(t)
    } else {
        assert_eq!(victim.step(t), OK, "{:#?}", victim.log());
        victim.get(&[Y]).0
    };
    let log = victim.log();
    assert_eq!(st, FATAL, "{function} that panics returned {}: {log:#?}", status_name(st));
    let text = format!(
        "{function}: internal error (panic: {BOOM} in {what} at t = {}); the instance is unusable and can only be freed",
        if function == "fmi2DoStep" { t } else { t + H }
    );
    assert!(
        log.len() == 1 && log[0].status == FATAL && log[0].category.as_deref() == Some("logStatusError"),
        "{log:#?}"
    );
    assert_eq!(log[0].text(), text, "the panic message as the host's printf shows it");

    // Every later call is refused, and says why.
    let mut refused = 0;
    let calls = every_function().into_iter().chain(every_state_function(saved, &bytes));
    for (name, call) in calls {
        let st = call(victim.c);
        let log = victim.log();
        assert_eq!(st, ERROR, "{name} after the panic returned {}: {log:#?}", status_name(st));
        assert!(
            log.len() == 1 && log[0].status == ERROR && log[0].text().starts_with(&format!("{name}: ")),
            "{name} after the panic: {log:#?}"
        );
        let reason = &log[0].text()[name.len() + 2..];
        assert!(
            reason.starts_with("not allowed in state Fatal") && reason.ends_with("; the instance can only be freed")
                || reason.starts_with("this is a Model Exchange function"),
            "{name} after the panic: {reason}"
        );
        refused += 1;
        // The bystander steps on meanwhile.
        let k = rows.len();
        if k < STEPS {
            rows.push(step_k(&bystander, k));
        }
    }
    // The 39 instance functions other than fmi2FreeFMUstate, fmi2GetFMUstate twice (into a
    // new state and into an existing one).
    assert_eq!(refused, 40);
    // fmi2FreeFMUstate of a state saved before the panic still works, so the master can
    // release it; then fmi2FreeInstance (on drop).
    // SAFETY: a live component and a live state of this model.
    assert_eq!(unsafe { e::fmi2FreeFMUstate(victim.c, &mut saved) }, OK);
    assert!(saved.is_null());
    assert!(victim.log().iter().all(|r| r.status == OK));
    drop(victim);

    for k in rows.len()..STEPS {
        rows.push(step_k(&bystander, k));
    }
    assert!(rows == clean, "the other instance's run differs from the run without a panic");
    assert!(bystander.log().iter().all(|r| r.status == OK));
    assert!(recording::stray_records().is_empty(), "{:#?}", recording::stray_records());
}

#[test]
fn panic_in_do_step_is_fatal_logged_and_other_instances_step_on() {
    a_panic_is_fatal_for_its_instance_only(1.0, "fmi2DoStep", "do_step");
}

#[test]
fn panic_in_outputs_is_fatal_logged_and_other_instances_step_on() {
    a_panic_is_fatal_for_its_instance_only(2.0, "fmi2GetReal", "outputs");
}

/// Set in the child process of [`quiet_panics_print_nothing_and_log_where`].
const QUIET_CHILD: &str = "PANIC_PATH_QUIET_CHILD";

/// Regression: a panic inside an FMU printed `thread '...' panicked at ...` to the host's
/// stderr (Rust's default panic hook runs before `catch_unwind`). The packaged cdylibs call
/// `fmu_runtime::ffi::quiet_panics` in `fmi2Instantiate`; this test calls it as they do, in
/// a child process of its own (the hook is the process's here, where the model is linked
/// as an rlib), and shows that the panic prints nothing and that its location reaches the
/// logger instead.
#[test]
fn quiet_panics_print_nothing_and_log_where() {
    if std::env::var_os(QUIET_CHILD).is_some() {
        quiet_panics();
        let victim = Inst::new("quiet");
        victim.initialize();
        assert_eq!(victim.set(BOMB, 1.0), OK);
        assert_eq!(victim.step(0.0), FATAL);
        let log = victim.log();
        assert!(log.len() == 1 && log[0].status == FATAL, "{log:#?}");
        let text = log[0].text();
        let want = format!("(panic: {BOOM} in do_step at t = 0 at tests/tests/panic_path.rs:");
        assert!(text.contains(&want), "the location is missing from: {text}");
        println!("QUIET-CHILD-DONE");
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "quiet_panics_print_nothing_and_log_where", "--nocapture", "--test-threads=1"])
        .env(QUIET_CHILD, "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && stdout.contains("QUIET-CHILD-DONE"), "child failed:\n{stdout}\n{stderr}");
    assert!(stderr.trim().is_empty(), "the panic printed to stderr:\n{stderr}");

    // And without quiet_panics the default hook does print (what this test guards against).
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "panic_in_do_step_is_fatal_logged_and_other_instances_step_on", "--nocapture"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("panicked at"), "the control run printed no panic");
}
