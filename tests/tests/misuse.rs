//! Illegal call sequences and arguments: each must return an error status (never crash),
//! explain itself through the logger, and leave the instance's values unchanged.
//!
//! The sequences the `fmi` crate can express run twice, through the `fmi` crate and
//! through the raw C ABI (`libloading` + a recording C logger); the raw run also checks
//! every log record: non-NULL declared category, the instance name handed back, and no
//! `%` other than `%%` in the format string. The rest (NULL pointers, wrong GUID, Model
//! Exchange calls, ...) only exist on the raw ABI.

// Test inputs only: the FMUs' own code uses libm (clippy.toml).
#![allow(clippy::disallowed_methods)]

use std::ffi::{CStr, CString, c_char};

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmu_host::raw::{self, ERROR, InstantiateArgs, OK, RawFmu, RawInstance, WARNING, status_name};
use fmu_host::recording::{self, DECLARED_CATEGORIES, FmiLogCapture, LogRecord, LogSink};
use fmu_host::sim::{Fmu, code, time_at};
use fmu_runtime::ffi as sys;

const H: f64 = 0.01;

// ---- a common interface over both ways of calling the FMU ---------------------------------

/// One log line, as far as the backend can tell.
#[derive(Clone, Debug)]
struct Line {
    /// fmi2Status for the raw logger; for the fmi crate, Error/Warning mapped from the log level.
    status: u32,
    /// Only known on the raw backend.
    category: Option<String>,
    text: String,
}

trait Slave {
    fn backend(&self) -> &'static str;
    fn setup(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> u32;
    fn enter_init(&mut self) -> u32;
    fn exit_init(&mut self) -> u32;
    fn do_step(&mut self, t: f64, h: f64) -> u32;
    fn terminate(&mut self) -> u32;
    fn reset(&mut self) -> u32;
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> u32;
    fn get_real(&mut self, vrs: &[u32]) -> (u32, Vec<f64>);
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> u32;
    fn get_integer(&mut self, vrs: &[u32]) -> (u32, Vec<i32>);
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> u32;
    fn get_boolean(&mut self, vrs: &[u32]) -> (u32, Vec<i32>);
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> u32;
    fn get_string(&mut self, vrs: &[u32]) -> u32;
    fn set_string(&mut self, vrs: &[u32]) -> u32;
    fn last_successful_time(&mut self) -> (u32, f64);
    /// Log lines since the last call. The raw backend asserts its per-record checks here.
    fn take_log(&mut self) -> Vec<Line>;
}

struct FmiSlave {
    inst: InstanceCS,
    name: String,
}

impl Slave for FmiSlave {
    fn backend(&self) -> &'static str {
        "fmi crate"
    }
    fn setup(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> u32 {
        code(&Common::setup_experiment(&mut self.inst, tol, start, stop))
    }
    fn enter_init(&mut self) -> u32 {
        code(&Common::enter_initialization_mode(&mut self.inst))
    }
    fn exit_init(&mut self) -> u32 {
        code(&Common::exit_initialization_mode(&mut self.inst))
    }
    fn do_step(&mut self, t: f64, h: f64) -> u32 {
        code(&self.inst.do_step(t, h, true))
    }
    fn terminate(&mut self) -> u32 {
        code(&Common::terminate(&mut self.inst))
    }
    fn reset(&mut self) -> u32 {
        code(&Common::reset(&mut self.inst))
    }
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> u32 {
        code(&Common::set_debug_logging(&mut self.inst, on, categories))
    }
    fn get_real(&mut self, vrs: &[u32]) -> (u32, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        (code(&self.inst.get_real(vrs, &mut v)), v)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> u32 {
        code(&self.inst.set_real(vrs, values))
    }
    fn get_integer(&mut self, vrs: &[u32]) -> (u32, Vec<i32>) {
        let mut v = vec![i32::MIN; vrs.len()];
        (code(&self.inst.get_integer(vrs, &mut v)), v)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> u32 {
        code(&self.inst.set_integer(vrs, values))
    }
    fn get_boolean(&mut self, vrs: &[u32]) -> (u32, Vec<i32>) {
        let mut v = vec![-7; vrs.len()];
        (code(&self.inst.get_boolean(vrs, &mut v)), v)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> u32 {
        code(&self.inst.set_boolean(vrs, values))
    }
    fn get_string(&mut self, vrs: &[u32]) -> u32 {
        let mut v = vec![CString::default(); vrs.len()];
        match self.inst.get_string(vrs, &mut v) {
            Ok(()) => OK,
            Err(e) => code(&Err(e)),
        }
    }
    fn set_string(&mut self, vrs: &[u32]) -> u32 {
        let v = vec![CString::new("x").unwrap(); vrs.len()];
        match self.inst.set_string(vrs, &v) {
            Ok(()) => OK,
            Err(e) => code(&Err(e)),
        }
    }
    fn last_successful_time(&mut self) -> (u32, f64) {
        match self.inst.last_successful_time() {
            Ok(t) => (OK, t),
            Err(e) => (code(&Err(e)), f64::NAN),
        }
    }
    fn take_log(&mut self) -> Vec<Line> {
        FmiLogCapture::take(&self.name)
            .into_iter()
            .map(|r| Line {
                status: match r.level {
                    log::Level::Error => ERROR,
                    log::Level::Warn => WARNING,
                    _ => OK,
                },
                category: None,
                text: r.message,
            })
            .collect()
    }
}

struct RawSlave<'a> {
    inst: RawInstance<'a>,
    name: String,
}

/// The checks every record of the recording logger must pass.
fn check_record(r: &LogRecord, instance_name: &str) {
    assert!(r.category.is_some(), "log record with a NULL category: {r:?}");
    assert!(r.category_declared(), "log record with an undeclared category (declared: {DECLARED_CATEGORIES:?}): {r:?}");
    assert!(!r.message_is_null, "log record with a NULL message: {r:?}");
    assert!(r.format_safe, "unescaped % in a log message (the host formats it with vsnprintf): {r:?}");
    assert!(r.message.len() < 2048, "log message of {} bytes (FMPy's buffer is 2048)", r.message.len());
    assert_eq!(r.instance_name.as_deref(), Some(instance_name), "instanceName not handed back: {r:?}");
    let expected_category = match r.status {
        ERROR | raw::FATAL => Some("logStatusError"),
        WARNING | raw::DISCARD => Some("logStatusWarning"),
        _ => None,
    };
    if let Some(c) = expected_category {
        assert_eq!(r.category.as_deref(), Some(c), "category of a {} record: {r:?}", status_name(r.status));
    }
}

impl Slave for RawSlave<'_> {
    fn backend(&self) -> &'static str {
        "raw ABI"
    }
    fn setup(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> u32 {
        self.inst.setup(tol, start, stop)
    }
    fn enter_init(&mut self) -> u32 {
        self.inst.enter_init()
    }
    fn exit_init(&mut self) -> u32 {
        self.inst.exit_init()
    }
    fn do_step(&mut self, t: f64, h: f64) -> u32 {
        self.inst.do_step(t, h)
    }
    fn terminate(&mut self) -> u32 {
        self.inst.terminate()
    }
    fn reset(&mut self) -> u32 {
        self.inst.reset()
    }
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> u32 {
        self.inst.set_debug_logging(on, categories)
    }
    fn get_real(&mut self, vrs: &[u32]) -> (u32, Vec<f64>) {
        self.inst.get_real(vrs)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> u32 {
        self.inst.set_real(vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32]) -> (u32, Vec<i32>) {
        self.inst.get_integer(vrs)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> u32 {
        self.inst.set_integer(vrs, values)
    }
    fn get_boolean(&mut self, vrs: &[u32]) -> (u32, Vec<i32>) {
        self.inst.get_boolean(vrs)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> u32 {
        self.inst.set_boolean(vrs, values)
    }
    fn get_string(&mut self, vrs: &[u32]) -> u32 {
        self.inst.get_string(vrs)
    }
    fn set_string(&mut self, vrs: &[u32]) -> u32 {
        let v = vec![c"x"; vrs.len()];
        self.inst.set_string(vrs, &v)
    }
    fn last_successful_time(&mut self) -> (u32, f64) {
        self.inst.last_successful_time()
    }
    fn take_log(&mut self) -> Vec<Line> {
        self.inst
            .take_log()
            .into_iter()
            .map(|r| {
                check_record(&r, &self.name);
                Line { status: r.status, category: r.category.clone(), text: r.text().to_string() }
            })
            .collect()
    }
}

// ---- the variables and the assertions -----------------------------------------------------

struct Vars {
    cmd: Vec<u32>,
    tau_u: u32,
    eta1_1: u32,
    j0: u32,
    m: u32,
    h_max: u32,
    rate_max: u32,
    unknown: u32,
    outputs: Vec<u32>,
}

impl Vars {
    fn of(fmu: &Fmu) -> Vars {
        Vars {
            cmd: fmu.vrs("delta_dot_cmd", 4),
            tau_u: fmu.vr("tau_u"),
            eta1_1: fmu.vr("eta1[1]"),
            j0: fmu.vr("J0"),
            m: fmu.vr("m"),
            h_max: fmu.vr("h_max"),
            rate_max: fmu.vr("rate_max"),
            unknown: fmu.unknown_vr(),
            outputs: fmu.outputs().iter().map(|o| o.1).collect(),
        }
    }

    /// Inputs and outputs: what must not change when a call is refused.
    fn observed(&self) -> Vec<u32> {
        let mut v = self.cmd.clone();
        v.push(self.tau_u);
        v.extend(&self.outputs);
        v
    }
}

/// The packaged plant, unzipped twice (fmi crate and raw), and its variables.
struct Env {
    fmu: Fmu,
    raw: RawFmu,
    vars: Vars,
}

impl Env {
    fn new() -> Env {
        FmiLogCapture::install();
        let fmu = Fmu::plant();
        let raw = RawFmu::load(&fmu_host::paths::plant_fmu());
        let vars = Vars::of(&fmu);
        Env { fmu, raw, vars }
    }

    /// Runs `case` on a fresh instance through the fmi crate, then through the raw ABI.
    fn for_both(&self, test: &str, case: impl Fn(&mut dyn Slave, &Vars)) {
        let name = format!("{test}-fmi");
        let mut fmi_slave = FmiSlave { inst: self.fmu.instantiate(&name), name };
        let _ = fmi_slave.take_log();
        case(&mut fmi_slave, &self.vars);
        let name = format!("{test}-raw");
        let mut raw_slave = RawSlave { inst: self.raw.instantiate(&name, false), name };
        case(&mut raw_slave, &self.vars);
        let _ = raw_slave.take_log(); // checks the records of the last calls too
        assert_no_stray_records();
    }
}

fn assert_no_stray_records() {
    let stray = recording::stray_records();
    assert!(stray.is_empty(), "log records with a componentEnvironment that was never handed out: {stray:#?}");
}

/// The call returned fmi2Error and logged an error naming `function`.
#[track_caller]
fn refused(s: &mut dyn Slave, status: u32, function: &str, what: &str) {
    let backend = s.backend();
    let log = s.take_log();
    assert_eq!(status, ERROR, "[{backend}] {what}: expected fmi2Error, got {}; log: {log:#?}", status_name(status));
    let named = log.iter().any(|l| l.status == ERROR && l.text.contains(function));
    assert!(named, "[{backend}] {what}: no error message naming {function}; log: {log:#?}");
    if backend == "raw ABI" {
        assert!(
            log.iter().all(|l| l.status != ERROR || l.category.as_deref() == Some("logStatusError")),
            "[{backend}] {what}: {log:#?}"
        );
    }
}

/// The call returned fmi2OK and logged no error or warning.
#[track_caller]
fn accepted(s: &mut dyn Slave, status: u32, what: &str) {
    let backend = s.backend();
    let log = s.take_log();
    assert_eq!(status, OK, "[{backend}] {what}: expected fmi2OK, got {}; log: {log:#?}", status_name(status));
    assert!(log.iter().all(|l| l.status == OK), "[{backend}] {what}: returned fmi2OK but logged {log:#?}");
}

#[track_caller]
fn init(s: &mut dyn Slave, stop: Option<f64>) {
    let st = s.setup(None, 0.0, stop);
    accepted(s, st, "fmi2SetupExperiment");
    let st = s.enter_init();
    accepted(s, st, "fmi2EnterInitializationMode");
    let st = s.exit_init();
    accepted(s, st, "fmi2ExitInitializationMode");
}

#[track_caller]
fn reset_ok(s: &mut dyn Slave) {
    let st = s.reset();
    accepted(s, st, "fmi2Reset");
}

#[track_caller]
fn read(s: &mut dyn Slave, vrs: &[u32], what: &str) -> Vec<u64> {
    let (st, v) = s.get_real(vrs);
    accepted(s, st, what);
    v.iter().map(|x| x.to_bits()).collect()
}

/// A short deterministic run from a freshly instantiated or reset instance: the outputs
/// at every communication point.
fn reference_run(s: &mut dyn Slave, v: &Vars, steps: usize) -> Vec<Vec<u64>> {
    let cmd = |i: usize| -> Vec<f64> {
        let t = time_at(0.0, H, i);
        vec![0.2 * (1.3 * t).sin(), -0.1, 0.05 * (i % 5) as f64, 0.0]
    };
    init_with(s, v, &cmd(0));
    let mut rows = vec![read(s, &v.outputs, "outputs at t0")];
    for i in 0..steps {
        if i > 0 {
            let st = s.set_real(&v.cmd, &cmd(i));
            accepted(s, st, "inputs");
        }
        let st = s.do_step(time_at(0.0, H, i), H);
        accepted(s, st, "fmi2DoStep");
        rows.push(read(s, &v.outputs, "outputs"));
    }
    rows
}

fn init_with(s: &mut dyn Slave, v: &Vars, cmd0: &[f64]) {
    let st = s.setup(None, 0.0, None);
    accepted(s, st, "fmi2SetupExperiment");
    let st = s.enter_init();
    accepted(s, st, "fmi2EnterInitializationMode");
    let st = s.set_real(&v.cmd, cmd0);
    accepted(s, st, "inputs in Initialization Mode");
    let st = s.exit_init();
    accepted(s, st, "fmi2ExitInitializationMode");
}

/// Takes the instance to StepComplete at t = `steps` h.
fn stepped(s: &mut dyn Slave, steps: usize) {
    init(s, None);
    for i in 0..steps {
        let st = s.do_step(time_at(0.0, H, i), H);
        accepted(s, st, "fmi2DoStep");
    }
}

// ---- state machine ------------------------------------------------------------------------

#[test]
fn do_step_outside_step_complete_is_refused() {
    Env::new().for_both("dostep-state", |s, _v| {
        // Instantiated.
        let st = s.do_step(0.0, H);
        refused(s, st, "fmi2DoStep", "doStep straight after instantiate");
        reset_ok(s);
        // After setupExperiment only.
        let st = s.setup(None, 0.0, None);
        accepted(s, st, "setup");
        let st = s.do_step(0.0, H);
        refused(s, st, "fmi2DoStep", "doStep before enterInitializationMode");
        reset_ok(s);
        // Initialization Mode.
        let st = s.setup(None, 0.0, None);
        accepted(s, st, "setup");
        let st = s.enter_init();
        accepted(s, st, "enter");
        let st = s.do_step(0.0, H);
        refused(s, st, "fmi2DoStep", "doStep in Initialization Mode");
        reset_ok(s);
        // Terminated.
        stepped(s, 2);
        let st = s.terminate();
        accepted(s, st, "terminate");
        let st = s.do_step(time_at(0.0, H, 2), H);
        refused(s, st, "fmi2DoStep", "doStep after terminate");
        reset_ok(s);
        stepped(s, 1);
    });
}

#[test]
fn exit_initialization_without_enter_is_refused() {
    Env::new().for_both("exit-without-enter", |s, _v| {
        let st = s.exit_init();
        refused(s, st, "fmi2ExitInitializationMode", "exitInit straight after instantiate");
        reset_ok(s);
        let st = s.setup(None, 0.0, None);
        accepted(s, st, "setup");
        let st = s.exit_init();
        refused(s, st, "fmi2ExitInitializationMode", "exitInit after setupExperiment only");
        reset_ok(s);
        init(s, None);
        let st = s.exit_init();
        refused(s, st, "fmi2ExitInitializationMode", "exitInit twice");
        reset_ok(s);
        init(s, None);
        let st = s.enter_init();
        refused(s, st, "fmi2EnterInitializationMode", "enterInit after exitInit");
        reset_ok(s);
        let st = s.setup(None, 0.0, None);
        accepted(s, st, "setup");
        let st = s.enter_init();
        accepted(s, st, "enter");
        let st = s.enter_init();
        refused(s, st, "fmi2EnterInitializationMode", "enterInit twice");
        reset_ok(s);
        stepped(s, 1);
    });
}

#[test]
fn setup_experiment_twice_and_after_initialization() {
    Env::new().for_both("setup-twice", |s, _v| {
        // Twice before enterInitializationMode: legal in FMI 2.0 (the call stays in
        // Instantiated); the second call's values are the ones used.
        let st = s.setup(None, 0.0, Some(1.0));
        accepted(s, st, "first setupExperiment");
        let st = s.setup(None, 5.0, None);
        accepted(s, st, "second setupExperiment in Instantiated");
        let st = s.enter_init();
        accepted(s, st, "enter");
        let st = s.exit_init();
        accepted(s, st, "exit");
        let (st, t) = s.last_successful_time();
        accepted(s, st, "LastSuccessfulTime");
        assert_eq!(t, 5.0, "[{}] the second startTime was not used", s.backend());
        let st = s.do_step(5.0, 2.0);
        accepted(s, st, "doStep past the first call's stopTime");
        reset_ok(s);

        // In Initialization Mode, in StepComplete and in Terminated: refused.
        let st = s.setup(None, 0.0, None);
        accepted(s, st, "setup");
        let st = s.enter_init();
        accepted(s, st, "enter");
        let st = s.setup(None, 0.0, None);
        refused(s, st, "fmi2SetupExperiment", "setupExperiment in Initialization Mode");
        reset_ok(s);
        init(s, None);
        let st = s.setup(None, 0.0, None);
        refused(s, st, "fmi2SetupExperiment", "setupExperiment in StepComplete");
        reset_ok(s);
        init(s, None);
        let st = s.terminate();
        accepted(s, st, "terminate");
        let st = s.setup(None, 0.0, None);
        refused(s, st, "fmi2SetupExperiment", "setupExperiment after terminate");
        reset_ok(s);

        // Arguments that cannot describe an experiment.
        for (tol, start, stop, what) in [
            (None, f64::NAN, None, "startTime NaN"),
            (None, f64::INFINITY, None, "startTime inf"),
            (None, 1.0, Some(0.5), "stopTime < startTime"),
            (None, 0.0, Some(f64::NAN), "stopTime NaN"),
            (Some(0.0), 0.0, None, "tolerance 0"),
            (Some(-1e-6), 0.0, None, "tolerance < 0"),
            (Some(f64::NAN), 0.0, None, "tolerance NaN"),
        ] {
            let st = s.setup(tol, start, stop);
            refused(s, st, "fmi2SetupExperiment", what);
            reset_ok(s);
        }
        stepped(s, 1);
    });
}

// ---- setting what may not be set ----------------------------------------------------------

#[test]
fn fixed_parameter_after_initialization_is_refused() {
    Env::new().for_both("fixed-param", |s, v| {
        // Allowed before and during Initialization Mode.
        let st = s.set_real(&[v.j0], &[80.0]);
        accepted(s, st, "J0 in Instantiated");
        let st = s.setup(None, 0.0, None);
        accepted(s, st, "setup");
        let st = s.enter_init();
        accepted(s, st, "enter");
        let st = s.set_real(&[v.j0], &[70.0]);
        accepted(s, st, "J0 in Initialization Mode");
        let st = s.exit_init();
        accepted(s, st, "exit");
        assert_eq!(read(s, &[v.j0], "J0"), vec![70f64.to_bits()]);
        // A tunable parameter may change between steps.
        let st = s.set_real(&[v.rate_max], &[1.5]);
        accepted(s, st, "tunable rate_max in StepComplete");
        assert_eq!(read(s, &[v.rate_max], "rate_max"), vec![1.5f64.to_bits()]);
        // The fixed one may not.
        let before = read(s, &v.observed(), "before");
        let st = s.set_real(&[v.j0], &[60.0]);
        refused(s, st, "fmi2SetReal", "J0 in StepComplete");
        let (st, j0) = s.get_real(&[v.j0]);
        accepted(s, st, "J0 in the Error state");
        assert_eq!(j0, vec![70.0], "[{}] refused set changed J0", s.backend());
        assert_eq!(read(s, &v.observed(), "after"), before);
        reset_ok(s);
        // After terminate no parameter or input may be set.
        init(s, None);
        let st = s.terminate();
        accepted(s, st, "terminate");
        let st = s.set_real(&[v.j0], &[60.0]);
        refused(s, st, "fmi2SetReal", "J0 in Terminated");
        reset_ok(s);
        init(s, None);
        let st = s.terminate();
        accepted(s, st, "terminate");
        let st = s.set_real(&[v.cmd[0]], &[0.1]);
        refused(s, st, "fmi2SetReal", "input in Terminated");
        reset_ok(s);
        stepped(s, 1);
    });
}

#[test]
fn setting_an_output_is_refused_in_every_state() {
    Env::new().for_both("set-output", |s, v| {
        let st = s.set_real(&[v.eta1_1], &[1.0]);
        refused(s, st, "fmi2SetReal", "output in Instantiated");
        reset_ok(s);
        let st = s.setup(None, 0.0, None);
        accepted(s, st, "setup");
        let st = s.enter_init();
        accepted(s, st, "enter");
        let st = s.set_real(&[v.eta1_1], &[1.0]);
        refused(s, st, "fmi2SetReal", "output in Initialization Mode");
        reset_ok(s);
        stepped(s, 3);
        let before = read(s, &v.observed(), "before");
        let st = s.set_real(&[v.eta1_1], &[1.0]);
        refused(s, st, "fmi2SetReal", "output in StepComplete");
        assert_eq!(read(s, &v.observed(), "after"), before, "[{}] refused set changed values", s.backend());
        reset_ok(s);
        stepped(s, 1);
    });
}

#[test]
fn unknown_value_references_are_refused_for_every_type() {
    Env::new().for_both("unknown-vr", |s, v| {
        let u = v.unknown;
        for vr in [u, u + 1000, u32::MAX] {
            type Call = fn(&mut dyn Slave, u32) -> u32;
            let calls: [(&str, Call); 8] = [
                ("fmi2GetReal", |s, vr| s.get_real(&[vr]).0),
                ("fmi2SetReal", |s, vr| s.set_real(&[vr], &[0.0])),
                ("fmi2GetInteger", |s, vr| s.get_integer(&[vr]).0),
                ("fmi2SetInteger", |s, vr| s.set_integer(&[vr], &[0])),
                ("fmi2GetBoolean", |s, vr| s.get_boolean(&[vr]).0),
                ("fmi2SetBoolean", |s, vr| s.set_boolean(&[vr], &[1])),
                ("fmi2GetString", |s, vr| s.get_string(&[vr])),
                ("fmi2SetString", |s, vr| s.set_string(&[vr])),
            ];
            for (function, call) in calls {
                stepped(s, 1);
                let before = read(s, &v.observed(), "before");
                let st = call(s, vr);
                refused(s, st, function, &format!("{function} with unknown vr {vr}"));
                assert_eq!(read(s, &v.observed(), "after"), before, "[{}] {function} changed values", s.backend());
                reset_ok(s);
            }
        }
        // A valid vr before an unknown one: nothing of the array is written.
        stepped(s, 1);
        let before = read(s, &v.observed(), "before");
        let st = s.set_real(&[v.cmd[0], u], &[0.5, 0.5]);
        refused(s, st, "fmi2SetReal", "[valid, unknown]");
        assert_eq!(read(s, &v.observed(), "after"), before, "[{}] partial write", s.backend());
        reset_ok(s);
        stepped(s, 1);
    });
}

#[test]
fn wrong_types_are_refused() {
    Env::new().for_both("wrong-type", |s, v| {
        let real_input = v.cmd[0];
        let real_output = v.eta1_1;
        type Call = fn(&mut dyn Slave, u32) -> u32;
        let calls: [(&str, Call); 6] = [
            ("fmi2GetInteger", |s, vr| s.get_integer(&[vr]).0),
            ("fmi2GetBoolean", |s, vr| s.get_boolean(&[vr]).0),
            ("fmi2GetString", |s, vr| s.get_string(&[vr])),
            ("fmi2SetInteger", |s, vr| s.set_integer(&[vr], &[1])),
            ("fmi2SetBoolean", |s, vr| s.set_boolean(&[vr], &[1])),
            ("fmi2SetString", |s, vr| s.set_string(&[vr])),
        ];
        for vr in [real_input, real_output] {
            for (function, call) in calls {
                stepped(s, 1);
                let before = read(s, &v.observed(), "before");
                let st = call(s, vr);
                refused(s, st, function, &format!("{function} on the Real vr {vr}"));
                assert_eq!(read(s, &v.observed(), "after"), before);
                reset_ok(s);
            }
        }
        // Empty requests of other types are fine (nothing is asked).
        stepped(s, 1);
        let (st, _) = s.get_integer(&[]);
        accepted(s, st, "GetInteger of nothing");
        let st = s.set_boolean(&[], &[]);
        accepted(s, st, "SetBoolean of nothing");
    });
}

#[test]
fn non_finite_and_out_of_range_values_are_refused_and_change_nothing() {
    Env::new().for_both("non-finite", |s, v| {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
            // An input in StepComplete.
            stepped(s, 2);
            let st = s.set_real(&[v.cmd[0]], &[0.25]);
            accepted(s, st, "a good value first");
            let before = read(s, &v.observed(), "before");
            let st = s.set_real(&[v.cmd[1]], &[bad]);
            refused(s, st, "fmi2SetReal", &format!("delta_dot_cmd[2] = {bad}"));
            assert_eq!(read(s, &v.observed(), "in the Error state"), before, "[{}] {bad} changed values", s.backend());
            let st = s.do_step(time_at(0.0, H, 2), H);
            refused(s, st, "fmi2DoStep", "doStep in the Error state");
            assert_eq!(read(s, &v.observed(), "still"), before);
            reset_ok(s);
            init(s, None);
            let st = s.set_real(&[v.cmd[0], v.cmd[1]], &[0.5, bad]);
            refused(s, st, "fmi2SetReal", &format!("[0.5, {bad}]"));
            assert_eq!(
                read(s, &v.cmd, "inputs")[..2],
                [0f64.to_bits(), 0f64.to_bits()],
                "[{}] partial write",
                s.backend()
            );
            reset_ok(s);
            // A tunable parameter, and a fixed one before initialization.
            stepped(s, 1);
            let st = s.set_real(&[v.rate_max], &[bad]);
            refused(s, st, "fmi2SetReal", &format!("rate_max = {bad}"));
            reset_ok(s);
            let st = s.set_real(&[v.j0], &[bad]);
            refused(s, st, "fmi2SetReal", &format!("J0 = {bad} in Instantiated"));
            reset_ok(s);
            // After the reset the start values are back.
            init(s, None);
            let got = read(s, &[v.j0, v.rate_max, v.cmd[0], v.cmd[1]], "after reset");
            assert_eq!(
                got,
                [auv_cmg_plant::physics::DEFAULT_J0, auv_cmg_plant::physics::DEFAULT_RATE_MAX, 0.0, 0.0]
                    .map(f64::to_bits),
                "[{}] start values after reset",
                s.backend()
            );
            reset_ok(s);
        }
        // Below min / above max.
        for (vr, value, what) in
            [(v.j0, -1.0, "J0 below min 0"), (v.m, 0.0, "m below min 1e-6"), (v.h_max, 2.0, "h_max above max 1")]
        {
            let st = s.set_real(&[vr], &[value]);
            refused(s, st, "fmi2SetReal", what);
            reset_ok(s);
        }
        stepped(s, 1);
    });
}

// ---- stepping -----------------------------------------------------------------------------

#[test]
fn step_size_must_be_positive_and_finite() {
    Env::new().for_both("bad-h", |s, v| {
        for h in [0.0, -0.0, -H, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::MIN_POSITIVE] {
            stepped(s, 2);
            let before = read(s, &v.observed(), "before");
            let st = s.do_step(time_at(0.0, H, 2), h);
            refused(s, st, "fmi2DoStep", &format!("h = {h}"));
            assert_eq!(read(s, &v.observed(), "after"), before);
            let (st, t) = s.last_successful_time();
            accepted(s, st, "LastSuccessfulTime in Error");
            assert_eq!(t, time_at(0.0, H, 1) + H, "[{}] LastSuccessfulTime moved", s.backend());
            reset_ok(s);
        }
        stepped(s, 1);
    });
}

#[test]
fn communication_point_must_match_the_fmu_time() {
    Env::new().for_both("bad-t", |s, v| {
        let t3 = time_at(0.0, H, 2) + H; // the FMU's time after three steps
        for t in [time_at(0.0, H, 2), t3 + H, 0.0, t3 * (1.0 + 1e-6), f64::NAN, f64::INFINITY] {
            stepped(s, 3);
            let before = read(s, &v.observed(), "before");
            let st = s.do_step(t, H);
            refused(s, st, "fmi2DoStep", &format!("currentCommunicationPoint {t} at FMU time {t3}"));
            assert_eq!(read(s, &v.observed(), "after"), before);
            reset_ok(s);
        }
        // Rounding differences are not mismatches: i * h instead of the accumulated sum,
        // and a point off by 1e-12 relative.
        stepped(s, 3);
        let st = s.do_step(3.0 * H, H);
        accepted(s, st, "3 * h instead of ((h + h) + h)");
        let st = s.do_step((4.0 * H) * (1.0 + 1e-12), H);
        accepted(s, st, "off by 1e-12 relative");
    });
}

#[test]
fn stop_time_overshoot() {
    Env::new().for_both("stop-time", |s, v| {
        let stop = 1.0;
        let run_to_last_step = |s: &mut dyn Slave| -> f64 {
            init(s, Some(stop));
            for i in 0..99 {
                let st = s.do_step(time_at(0.0, H, i), H);
                accepted(s, st, "step before stopTime");
            }
            time_at(0.0, H, 99)
        };
        // Exactly to stopTime, and beyond it afterwards.
        let t = run_to_last_step(s);
        let st = s.do_step(t, stop - t);
        accepted(s, st, "last step ending exactly at stopTime");
        let st = s.do_step(stop, H);
        refused(s, st, "fmi2DoStep", "a step after stopTime");
        reset_ok(s);
        // A slight overshoot by rounding (1e-12 relative) is accepted.
        let t = run_to_last_step(s);
        let st = s.do_step(t, stop * (1.0 + 1e-12) - t);
        accepted(s, st, "overshoot of 1e-12 relative");
        let (st, lst) = s.last_successful_time();
        accepted(s, st, "LastSuccessfulTime");
        assert!(lst > stop && lst - stop < 2e-12, "[{}] LastSuccessfulTime {lst}", s.backend());
        reset_ok(s);
        // Beyond the tolerance it is refused and nothing moves.
        for overshoot in [1e-6, H, 1.0] {
            let t = run_to_last_step(s);
            let before = read(s, &v.observed(), "before");
            let st = s.do_step(t, stop - t + overshoot);
            refused(s, st, "fmi2DoStep", &format!("overshoot by {overshoot}"));
            assert_eq!(read(s, &v.observed(), "after"), before);
            let (st, lst) = s.last_successful_time();
            accepted(s, st, "LastSuccessfulTime");
            assert_eq!(lst, t, "[{}] LastSuccessfulTime after a refused step", s.backend());
            reset_ok(s);
        }
        stepped(s, 1);
    });
}

#[test]
fn a_step_that_becomes_non_finite_is_refused_and_rolled_back() {
    Env::new().for_both("non-finite-step", |s, v| {
        // A CMG momentum of 1e300 N m s makes the gyroscopic torque overflow in the
        // first internal step: the state becomes NaN and must be rolled back.
        let st = s.set_real(&[v.j0], &[1e300]);
        accepted(s, st, "J0 = 1e300 (finite, no max)");
        init_with(s, v, &[0.1, -0.1, 0.1, 0.0]);
        let before = read(s, &v.observed(), "before");
        let st = s.do_step(0.0, H);
        refused(s, st, "fmi2DoStep", "a step whose state overflows");
        assert_eq!(read(s, &v.observed(), "after"), before, "[{}] values after a rolled-back step", s.backend());
        let (st, lst) = s.last_successful_time();
        accepted(s, st, "LastSuccessfulTime");
        assert_eq!(lst, 0.0);
        reset_ok(s);
        stepped(s, 2);
    });
}

// ---- the Error state ----------------------------------------------------------------------

#[test]
fn after_an_error_only_getters_reset_and_free_work() {
    Env::new().for_both("after-error", |s, v| {
        stepped(s, 4);
        let t = time_at(0.0, H, 3) + H;
        let before = read(s, &v.observed(), "before");
        let st = s.do_step(t, 0.0);
        refused(s, st, "fmi2DoStep", "h = 0 (to enter the Error state)");

        let st = s.setup(None, 0.0, None);
        refused(s, st, "fmi2SetupExperiment", "in Error");
        let st = s.enter_init();
        refused(s, st, "fmi2EnterInitializationMode", "in Error");
        let st = s.exit_init();
        refused(s, st, "fmi2ExitInitializationMode", "in Error");
        let st = s.do_step(t, H);
        refused(s, st, "fmi2DoStep", "a good step in Error");
        let st = s.set_real(&[v.cmd[0]], &[0.1]);
        refused(s, st, "fmi2SetReal", "a good input in Error");
        let st = s.set_real(&[v.rate_max], &[1.0]);
        refused(s, st, "fmi2SetReal", "a tunable parameter in Error");
        let st = s.set_integer(&[], &[]);
        refused(s, st, "fmi2SetInteger", "SetInteger in Error");
        let st = s.set_boolean(&[], &[]);
        refused(s, st, "fmi2SetBoolean", "SetBoolean in Error");
        let st = s.set_string(&[]);
        refused(s, st, "fmi2SetString", "SetString in Error");
        let st = s.terminate();
        refused(s, st, "fmi2Terminate", "in Error");

        // Getters still work, and show the values from before the error.
        assert_eq!(read(s, &v.observed(), "GetReal in Error"), before);
        let (st, _) = s.get_integer(&[]);
        accepted(s, st, "GetInteger in Error");
        let (st, _) = s.get_boolean(&[]);
        accepted(s, st, "GetBoolean in Error");
        let st = s.get_string(&[]);
        accepted(s, st, "GetString in Error");
        let (st, lst) = s.last_successful_time();
        accepted(s, st, "GetRealStatus in Error");
        assert_eq!(lst, t);
        let st = s.set_debug_logging(false, &[]);
        accepted(s, st, "SetDebugLogging in Error");
        // Reset leaves the Error state.
        reset_ok(s);
        stepped(s, 2);
    });
}

#[test]
fn reset_after_an_error_gives_the_reference_results() {
    let env = Env::new();
    let reference = {
        let name = "reference-fmi";
        let mut s = FmiSlave { inst: env.fmu.instantiate(name), name: name.into() };
        reference_run(&mut s, &env.vars, 60)
    };
    let raw_reference = {
        let name = "reference-raw";
        let mut s = RawSlave { inst: env.raw.instantiate(name, false), name: name.into() };
        reference_run(&mut s, &env.vars, 60)
    };
    assert_eq!(reference, raw_reference, "the fmi crate and the raw ABI disagree");

    type Provoke = fn(&mut dyn Slave, &Vars) -> (u32, &'static str);
    let errors: [(&str, Provoke); 6] = [
        ("NaN input", |s, v| (s.set_real(&[v.cmd[2]], &[f64::NAN]), "fmi2SetReal")),
        ("h < 0", |s, _| (s.do_step(time_at(0.0, H, 20), -H), "fmi2DoStep")),
        ("unknown vr", |s, v| (s.get_real(&[v.unknown]).0, "fmi2GetReal")),
        ("fixed parameter", |s, v| (s.set_real(&[v.j0], &[1.0]), "fmi2SetReal")),
        ("going back in time", |s, _| (s.do_step(0.0, H), "fmi2DoStep")),
        ("output", |s, v| (s.set_real(&[v.eta1_1], &[0.0]), "fmi2SetReal")),
    ];
    env.for_both("reset-after-error", |s, v| {
        for (what, provoke) in errors {
            // A run with other inputs, interrupted by an error at t = 0.2.
            init(s, None);
            let st = s.set_real(&[v.rate_max], &[0.5]);
            accepted(s, st, "tunable change");
            for i in 0..20 {
                let st = s.set_real(&v.cmd, &[1.0, 1.0, -1.0, 0.3]);
                accepted(s, st, "inputs");
                let st = s.do_step(time_at(0.0, H, i), H);
                accepted(s, st, "step");
            }
            let (st, function) = provoke(s, v);
            refused(s, st, function, what);
            reset_ok(s);
            let again = reference_run(s, v, 60);
            assert!(again == reference, "[{}] after {what} + reset the run differs from the reference", s.backend());
            reset_ok(s);
        }
    });
}

// ---- raw ABI only -------------------------------------------------------------------------

/// Logs of a raw call on an instance, all checked.
fn raw_log(inst: &RawInstance<'_>, name: &str) -> Vec<LogRecord> {
    let log = inst.take_log();
    for r in &log {
        check_record(r, name);
    }
    log
}

#[track_caller]
fn raw_refused(inst: &RawInstance<'_>, name: &str, status: u32, function: &str, what: &str) {
    let log = raw_log(inst, name);
    assert_eq!(status, ERROR, "{what}: expected fmi2Error, got {}; log: {log:#?}", status_name(status));
    assert!(
        log.iter().any(|r| r.status == ERROR
            && r.category.as_deref() == Some("logStatusError")
            && r.text().contains(function)),
        "{what}: no logStatusError record naming {function}: {log:#?}"
    );
}

#[test]
fn null_pointer_arguments_are_refused() {
    let env = Env::new();
    let name = "null-args";
    let inst = env.raw.instantiate(name, false);
    let api = &env.raw.api;
    let c = inst.c;
    let vr = [env.vars.cmd[0]];
    let mut real = [0.0f64];
    let mut int = [0i32];
    let mut string: [*const c_char; 1] = [std::ptr::null()];
    let null_vr: *const u32 = std::ptr::null();
    let (realp, intp, strp) = (real.as_mut_ptr(), int.as_mut_ptr(), string.as_mut_ptr());
    type Call<'a> = Box<dyn Fn() -> u32 + 'a>;
    // SAFETY (all closures): `c` is live; every non-NULL pointer is valid for n elements.
    let cases: Vec<(&str, &str, Call<'_>)> = vec![
        ("fmi2GetReal", "vr NULL", Box::new(|| unsafe { (api.get_real)(c, null_vr, 1, realp) })),
        ("fmi2GetReal", "value NULL", Box::new(|| unsafe { (api.get_real)(c, vr.as_ptr(), 1, std::ptr::null_mut()) })),
        ("fmi2SetReal", "vr NULL", Box::new(|| unsafe { (api.set_real)(c, null_vr, 1, realp) })),
        ("fmi2SetReal", "value NULL", Box::new(|| unsafe { (api.set_real)(c, vr.as_ptr(), 1, std::ptr::null()) })),
        ("fmi2GetInteger", "vr NULL", Box::new(|| unsafe { (api.get_integer)(c, null_vr, 1, intp) })),
        (
            "fmi2GetInteger",
            "value NULL",
            Box::new(|| unsafe { (api.get_integer)(c, vr.as_ptr(), 1, std::ptr::null_mut()) }),
        ),
        ("fmi2SetInteger", "vr NULL", Box::new(|| unsafe { (api.set_integer)(c, null_vr, 1, intp) })),
        (
            "fmi2SetInteger",
            "value NULL",
            Box::new(|| unsafe { (api.set_integer)(c, vr.as_ptr(), 1, std::ptr::null()) }),
        ),
        ("fmi2GetBoolean", "vr NULL", Box::new(|| unsafe { (api.get_boolean)(c, null_vr, 1, intp) })),
        (
            "fmi2GetBoolean",
            "value NULL",
            Box::new(|| unsafe { (api.get_boolean)(c, vr.as_ptr(), 1, std::ptr::null_mut()) }),
        ),
        ("fmi2SetBoolean", "vr NULL", Box::new(|| unsafe { (api.set_boolean)(c, null_vr, 1, intp) })),
        (
            "fmi2SetBoolean",
            "value NULL",
            Box::new(|| unsafe { (api.set_boolean)(c, vr.as_ptr(), 1, std::ptr::null()) }),
        ),
        ("fmi2GetString", "vr NULL", Box::new(|| unsafe { (api.get_string)(c, null_vr, 1, strp) })),
        (
            "fmi2GetString",
            "value NULL",
            Box::new(|| unsafe { (api.get_string)(c, vr.as_ptr(), 1, std::ptr::null_mut()) }),
        ),
        ("fmi2SetString", "vr NULL", Box::new(|| unsafe { (api.set_string)(c, null_vr, 1, strp) })),
        ("fmi2SetString", "value NULL", Box::new(|| unsafe { (api.set_string)(c, vr.as_ptr(), 1, std::ptr::null()) })),
        (
            "fmi2SetDebugLogging",
            "categories NULL",
            Box::new(|| unsafe { (api.set_debug_logging)(c, 1, 1, std::ptr::null()) }),
        ),
        ("fmi2SetDebugLogging", "categories[0] NULL", Box::new(|| unsafe { (api.set_debug_logging)(c, 1, 1, strp) })),
        ("fmi2GetRealStatus", "value NULL", Box::new(|| unsafe { (api.get_real_status)(c, 2, std::ptr::null_mut()) })),
        (
            "fmi2GetBooleanStatus",
            "value NULL",
            Box::new(|| unsafe { (api.get_boolean_status)(c, 3, std::ptr::null_mut()) }),
        ),
    ];
    for (function, what, call) in &cases {
        inst.initialize(None);
        let st = call();
        raw_refused(&inst, name, st, function, &format!("{function} with {what}"));
        assert_eq!(inst.reset(), OK);
    }
    // NULL arrays of length 0 are a legal empty request.
    inst.initialize(None);
    // SAFETY: `c` is live; zero-length arrays are never read.
    unsafe {
        assert_eq!((api.get_real)(c, null_vr, 0, std::ptr::null_mut()), OK);
        assert_eq!((api.set_real)(c, null_vr, 0, std::ptr::null()), OK);
        assert_eq!((api.get_integer)(c, null_vr, 0, std::ptr::null_mut()), OK);
        assert_eq!((api.set_boolean)(c, null_vr, 0, std::ptr::null()), OK);
        assert_eq!((api.get_string)(c, null_vr, 0, std::ptr::null_mut()), OK);
        assert_eq!((api.set_debug_logging)(c, 0, 0, std::ptr::null()), OK);
    }
    assert!(raw_log(&inst, name).iter().all(|r| r.status == OK));
    assert_eq!(inst.do_step(0.0, H), OK);
    drop(inst);
    assert_no_stray_records();
}

/// Instantiates with `args` and returns (component, records), freeing the component.
fn try_instantiate(fmu: &RawFmu, sink: &LogSink, args: &InstantiateArgs<'_>) -> (bool, Vec<LogRecord>) {
    let c = fmu.instantiate_with(args);
    let created = !c.is_null();
    if created {
        // SAFETY: `c` was just returned by fmi2Instantiate.
        unsafe {
            assert_eq!((fmu.api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((fmu.api.enter_initialization_mode)(c), OK);
            assert_eq!((fmu.api.exit_initialization_mode)(c), OK);
            assert_eq!((fmu.api.do_step)(c, 0.0, H, 1), OK);
            (fmu.api.free_instance)(c);
        }
    }
    (created, sink.take())
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_reason() {
    let env = Env::new();
    let fmu = &env.raw;
    let guid = CString::new(fmu.guid.clone()).unwrap();
    let uri = CString::new(fmu.resource_uri.clone()).unwrap();
    let name = c"inst-args";
    let sink = LogSink::new();
    let good = InstantiateArgs {
        name: Some(name),
        guid: Some(&guid),
        resource_location: Some(&uri),
        ..InstantiateArgs::new(recording::callbacks(&sink))
    };
    let (created, log) = try_instantiate(fmu, &sink, &good);
    assert!(created && log.is_empty(), "{log:#?}");

    let wrong_guid = CString::new(fmu.guid.replace(|c: char| c.is_ascii_hexdigit(), "0")).unwrap();
    let evil_guid = c"{%s%n%x-not-a-guid}";
    let not_utf8: &CStr = c"\xff\xfe name";
    let cases: Vec<(&str, InstantiateArgs<'_>, &str, &str)> = vec![
        ("wrong GUID", InstantiateArgs { guid: Some(&wrong_guid), ..good }, "inst-args", "fmuGUID"),
        ("GUID with % sequences", InstantiateArgs { guid: Some(evil_guid), ..good }, "inst-args", "%s%n%x"),
        ("empty GUID", InstantiateArgs { guid: Some(c""), ..good }, "inst-args", "fmuGUID"),
        ("NULL GUID", InstantiateArgs { guid: None, ..good }, "inst-args", "fmuGUID"),
        ("NULL instanceName", InstantiateArgs { name: None, ..good }, "?", "instanceName"),
        ("empty instanceName", InstantiateArgs { name: Some(c""), ..good }, "?", "instanceName"),
        ("instanceName not UTF-8", InstantiateArgs { name: Some(not_utf8), ..good }, "?", "instanceName"),
        ("fmuType 42", InstantiateArgs { fmu_type: 42, ..good }, "inst-args", "fmuType"),
    ];
    for (what, args, shown_name, mentions) in cases {
        let (created, log) = try_instantiate(fmu, &sink, &args);
        assert!(!created, "{what}: fmi2Instantiate returned a component");
        assert!(!log.is_empty(), "{what}: refused without a log message");
        for r in &log {
            check_record(r, shown_name);
        }
        let reason =
            log.iter().find(|r| r.status == ERROR).unwrap_or_else(|| panic!("{what}: no error record: {log:#?}"));
        assert!(reason.text().contains("fmi2Instantiate"), "{what}: {reason:?}");
        assert!(reason.text().contains(mentions), "{what}: the reason does not mention {mentions}: {reason:?}");
    }

    // fmuType ModelExchange: the plant has that interface too (a Co-Simulation-only FMU
    // refuses it: the misuse table's row inst-type-me, on the controller).
    let c = fmu.instantiate_with(&InstantiateArgs { fmu_type: raw::MODEL_EXCHANGE, ..good });
    assert!(!c.is_null(), "fmuType ModelExchange: {:#?}", sink.take());
    // SAFETY: `c` is a live component and is not used after the free.
    unsafe { (fmu.api.free_instance)(c) };
    assert!(sink.take().iter().all(|r| r.status == OK));

    // No callbacks at all: nothing to log through, but no crash either.
    let (created, log) = try_instantiate(fmu, &sink, &InstantiateArgs { null_callbacks: true, ..good });
    assert!(!created, "functions = NULL must be refused");
    assert!(log.is_empty());
    // A callbacks struct without a logger: accepted, and errors later are silent.
    let mut no_logger = recording::callbacks(&sink);
    no_logger.logger = None;
    let c = fmu.instantiate_with(&InstantiateArgs { callbacks: no_logger, ..good });
    assert!(!c.is_null(), "a NULL logger is legal");
    // SAFETY: `c` is a live component; refused calls must not try to log through NULL.
    unsafe {
        assert_eq!((fmu.api.do_step)(c, 0.0, H, 1), ERROR);
        assert_eq!((fmu.api.reset)(c), OK);
        (fmu.api.free_instance)(c);
    }
    // Without memory callbacks (canNotUseMemoryManagementFunctions = true): accepted.
    let mut no_memory = recording::callbacks(&sink);
    no_memory.allocateMemory = None;
    no_memory.freeMemory = None;
    let (created, log) = try_instantiate(fmu, &sink, &InstantiateArgs { callbacks: no_memory, ..good });
    assert!(created, "NULL allocateMemory/freeMemory refused: {log:#?}");
    assert!(sink.take().is_empty());
    assert_no_stray_records();
}

#[test]
fn malformed_resource_locations_are_tolerated() {
    let env = Env::new();
    let fmu = &env.raw;
    let guid = CString::new(fmu.guid.clone()).unwrap();
    let sink = LogSink::new();
    let name = c"resources";
    let base =
        InstantiateArgs { name: Some(name), guid: Some(&guid), ..InstantiateArgs::new(recording::callbacks(&sink)) };
    // (location, expect a warning)
    let cases: [(Option<&CStr>, bool); 11] = [
        (None, false),
        (Some(c"file:///unpacked/a%20b/resources"), false),
        (Some(c"file:/unpacked/resources"), false),
        (Some(c"file://localhost/unpacked/resources"), false),
        (Some(c""), true),
        (Some(c"not a uri"), true),
        (Some(c"/plain/path/resources"), true),
        (Some(c"http://example.invalid/resources"), true),
        (Some(c"file://otherhost/resources"), true),
        (Some(c"file:///%s%n%x/100%"), false),
        (Some(c"\xff\xfe"), true),
    ];
    for (location, warns) in cases {
        let args = InstantiateArgs { resource_location: location, ..base };
        let (created, log) = try_instantiate(fmu, &sink, &args);
        assert!(created, "{location:?}: refused: {log:#?}");
        for r in &log {
            check_record(r, "resources");
        }
        let warnings: Vec<_> = log.iter().filter(|r| r.status == WARNING).collect();
        if warns {
            assert_eq!(warnings.len(), 1, "{location:?}: {log:#?}");
            assert!(
                warnings[0].text().contains("fmi2Instantiate") && warnings[0].text().contains("fmuResourceLocation")
            );
        } else {
            assert!(warnings.is_empty(), "{location:?}: {log:#?}");
        }
        assert!(log.iter().all(|r| r.status != ERROR), "{location:?}: {log:#?}");
    }
    assert_no_stray_records();
}

#[test]
fn model_exchange_and_unsupported_calls_are_refused() {
    let env = Env::new();
    let name = "me-functions";
    let inst = env.raw.instantiate(name, false);
    let api = &env.raw.api;
    let c = inst.c;
    let mut x = [0.0f64; 17];
    let mut b = [0i32; 2];
    let mut ev = sys::fmi2EventInfo::default();
    let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut byte = [0 as c_char; 8];
    let vr = [0u32];
    let order = [1i32];
    let mut status = 0u32;
    let mut str_out: *const c_char = std::ptr::null();
    let xp = x.as_mut_ptr();
    let bp = b.as_mut_ptr();
    let evp: *mut sys::fmi2EventInfo = &mut ev;
    let statep: *mut sys::fmi2FMUstate = &mut state;
    let sizep: *mut usize = &mut size;
    let bytep = byte.as_mut_ptr();
    let statusp: *mut u32 = &mut status;
    let strp: *mut *const c_char = &mut str_out;
    type Call<'a> = Box<dyn Fn(sys::fmi2Component) -> u32 + 'a>;
    // SAFETY (all closures): `c` is live or NULL; every pointer is valid for what it says.
    let calls: Vec<(&str, Call<'_>)> = vec![
        ("fmi2EnterEventMode", Box::new(|c| unsafe { (api.enter_event_mode)(c) })),
        ("fmi2NewDiscreteStates", Box::new(|c| unsafe { (api.new_discrete_states)(c, evp) })),
        ("fmi2EnterContinuousTimeMode", Box::new(|c| unsafe { (api.enter_continuous_time_mode)(c) })),
        ("fmi2CompletedIntegratorStep", Box::new(|c| unsafe { (api.completed_integrator_step)(c, 1, bp, bp.add(1)) })),
        ("fmi2SetTime", Box::new(|c| unsafe { (api.set_time)(c, 0.5) })),
        ("fmi2SetContinuousStates", Box::new(|c| unsafe { (api.set_continuous_states)(c, xp, 17) })),
        ("fmi2GetDerivatives", Box::new(|c| unsafe { (api.get_derivatives)(c, xp, 17) })),
        ("fmi2GetEventIndicators", Box::new(|c| unsafe { (api.get_event_indicators)(c, xp, 0) })),
        ("fmi2GetContinuousStates", Box::new(|c| unsafe { (api.get_continuous_states)(c, xp, 17) })),
        (
            "fmi2GetNominalsOfContinuousStates",
            Box::new(|c| unsafe { (api.get_nominals_of_continuous_states)(c, xp, 17) }),
        ),
        ("fmi2GetFMUstate", Box::new(|c| unsafe { (api.get_fmu_state)(c, statep) })),
        ("fmi2SetFMUstate", Box::new(|c| unsafe { (api.set_fmu_state)(c, std::ptr::null_mut()) })),
        ("fmi2FreeFMUstate", Box::new(|c| unsafe { (api.free_fmu_state)(c, statep) })),
        (
            "fmi2SerializedFMUstateSize",
            Box::new(|c| unsafe { (api.serialized_fmu_state_size)(c, std::ptr::null_mut(), sizep) }),
        ),
        (
            "fmi2SerializeFMUstate",
            Box::new(|c| unsafe { (api.serialize_fmu_state)(c, std::ptr::null_mut(), bytep, 8) }),
        ),
        ("fmi2DeSerializeFMUstate", Box::new(|c| unsafe { (api.deserialize_fmu_state)(c, bytep, 8, statep) })),
        (
            "fmi2GetDirectionalDerivative",
            Box::new(|c| unsafe { (api.get_directional_derivative)(c, vr.as_ptr(), 1, vr.as_ptr(), 1, xp, xp.add(1)) }),
        ),
        (
            "fmi2SetRealInputDerivatives",
            Box::new(|c| unsafe { (api.set_real_input_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), xp) }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            Box::new(|c| unsafe { (api.get_real_output_derivatives)(c, vr.as_ptr(), 1, order.as_ptr(), xp) }),
        ),
        ("fmi2CancelStep", Box::new(|c| unsafe { (api.cancel_step)(c) })),
    ];
    // Status kinds the FMU cannot give: fmi2Discard (FMI 2.0.4 §2.1.3), the instance stays
    // in StepComplete; on a NULL component still fmi2Error.
    let discarded: Vec<(&str, Call<'_>)> = vec![
        ("fmi2GetStatus", Box::new(|c| unsafe { (api.get_status)(c, 0, statusp) })),
        ("fmi2GetRealStatus", Box::new(|c| unsafe { (api.get_real_status)(c, 0, xp) })),
        ("fmi2GetIntegerStatus", Box::new(|c| unsafe { (api.get_integer_status)(c, 1, bp) })),
        ("fmi2GetBooleanStatus", Box::new(|c| unsafe { (api.get_boolean_status)(c, 2, bp) })),
        ("fmi2GetStringStatus", Box::new(|c| unsafe { (api.get_string_status)(c, 1, strp) })),
    ];
    // With canGetAndSetFMUstate, fmi2GetFMUstate(&NULL) is legal (a new state) and so is
    // fmi2FreeFMUstate(&NULL) (ignored); the other FMU state calls above pass a NULL state
    // or garbage bytes and must be refused either way.
    let with_states = env.fmu.can_get_and_set_fmu_state();
    let legal_with_states = ["fmi2GetFMUstate", "fmi2FreeFMUstate"];
    for (function, call) in calls.iter().filter(|(f, _)| !(with_states && legal_with_states.contains(f))) {
        inst.initialize(None);
        assert_eq!(inst.do_step(0.0, H), OK);
        let st = call(c);
        raw_refused(&inst, name, st, function, &format!("{function} in StepComplete"));
        assert_eq!(inst.reset(), OK);
        // On a NULL component: an error, no crash, nothing to log through.
        let st = call(std::ptr::null_mut());
        assert_eq!(st, ERROR, "{function}(NULL)");
    }
    for (function, call) in &discarded {
        inst.initialize(None);
        assert_eq!(inst.do_step(0.0, H), OK);
        let st = call(c);
        let log = raw_log(&inst, name);
        assert_eq!(st, raw::DISCARD, "{function} of a kind it cannot give: {log:#?}");
        assert!(
            log.iter().any(|r| r.status == raw::DISCARD && r.text().starts_with(&format!("{function}: status kind "))),
            "{function}: no fmi2Discard record naming it: {log:#?}"
        );
        assert_eq!(inst.do_step(H, H), OK, "{function}: the instance must still step");
        assert_eq!(inst.reset(), OK);
        assert_eq!(call(std::ptr::null_mut()), ERROR, "{function}(NULL)");
    }
    // The status queries that are defined.
    inst.initialize(None);
    assert_eq!(inst.do_step(0.0, H), OK);
    let mut terminated = 7;
    // SAFETY: `c` is live; the out pointer is valid.
    assert_eq!(unsafe { (api.get_boolean_status)(c, 3, &mut terminated) }, OK);
    assert_eq!(terminated, 0, "fmi2Terminated");
    assert_eq!(inst.last_successful_time(), (OK, H));
    assert!(raw_log(&inst, name).iter().all(|r| r.status == OK));
    drop(inst);
    assert_no_stray_records();
}

#[test]
fn terminate_and_free_straight_after_instantiate() {
    let env = Env::new();
    // Free straight after instantiate.
    let inst = env.raw.instantiate("free-early", true);
    let log = inst.free();
    assert!(log.iter().any(|r| r.text().contains("fmi2FreeInstance")), "{log:#?}");
    // Terminate straight after instantiate (libcosim#597): accepted, then free.
    let inst = env.raw.instantiate("terminate-early", false);
    let st = inst.terminate();
    let log = inst.take_log();
    assert_eq!(st, OK, "fmi2Terminate in Instantiated: {log:#?}");
    // And everything is still usable after a reset.
    assert_eq!(inst.reset(), OK);
    inst.initialize(None);
    assert_eq!(inst.do_step(0.0, H), OK);
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.terminate(), OK, "fmi2Terminate twice");
    inst.free();
    assert_no_stray_records();
}

#[test]
fn free_in_every_state() {
    let env = Env::new();
    type Reach = fn(&RawInstance<'_>);
    let states: [(&str, Reach); 6] = [
        ("Instantiated", |_| {}),
        ("Instantiated after setupExperiment", |i| assert_eq!(i.setup(None, 0.0, None), OK)),
        ("InitializationMode", |i| {
            assert_eq!(i.setup(None, 0.0, None), OK);
            assert_eq!(i.enter_init(), OK);
        }),
        ("StepComplete", |i| {
            i.initialize(None);
            assert_eq!(i.do_step(0.0, H), OK);
        }),
        ("Terminated", |i| {
            i.initialize(None);
            assert_eq!(i.terminate(), OK);
        }),
        ("Error", |i| {
            i.initialize(None);
            assert_eq!(i.do_step(0.0, -1.0), ERROR);
        }),
    ];
    for (state, reach) in states {
        let name = format!("free-{}", state.split(' ').next().unwrap_or(state));
        let inst = env.raw.instantiate(&name, true);
        reach(&inst);
        let _ = inst.take_log();
        let log = inst.free();
        for r in &log {
            check_record(r, &name);
        }
        assert!(
            log.iter().any(|r| r.text().contains("fmi2FreeInstance") && r.category.as_deref() == Some("logEvents")),
            "free in {state}: no logEvents record from fmi2FreeInstance: {log:#?}"
        );
    }
    assert_no_stray_records();
}

#[test]
fn log_messages_are_safe_format_strings() {
    let env = Env::new();
    // Instance names and arguments with printf sequences end up in messages.
    let name = "50%% %s%n%x %";
    let inst = env.raw.instantiate(name, true);
    let created = raw_log(&inst, name);
    assert!(created.iter().any(|r| r.text().contains(name)), "{created:#?}");
    let st = inst.set_debug_logging(true, &["%s%n%p"]);
    raw_refused(&inst, name, st, "fmi2SetDebugLogging", "unknown category with % sequences");
    assert_eq!(inst.reset(), OK);
    // Every category, with logCalls on: messages with values in them.
    assert_eq!(inst.set_debug_logging(true, &[]), OK);
    inst.initialize(None);
    assert_eq!(inst.set_real(&env.vars.cmd, &[0.1, 0.2, 0.3, 0.4]), OK);
    assert_eq!(inst.do_step(0.0, H), OK);
    let log = raw_log(&inst, name);
    let categories: std::collections::BTreeSet<_> = log.iter().filter_map(|r| r.category.clone()).collect();
    assert!(categories.contains("logEvents") && categories.contains("logCalls"), "{categories:?}");
    // Only the declared categories can be selected; selecting one filters the others.
    assert_eq!(inst.set_debug_logging(true, &["logEvents"]), OK);
    assert_eq!(inst.set_real(&env.vars.cmd, &[0.0; 4]), OK);
    assert_eq!(inst.terminate(), OK);
    let log = raw_log(&inst, name);
    assert!(log.iter().all(|r| r.category.as_deref() == Some("logEvents")), "{log:#?}");
    inst.free();

    // A very long instance name: messages stay below FMPy's 2048-byte buffer.
    let long = "n".repeat(5000);
    let inst = env.raw.instantiate(&long, true);
    let log = raw_log(&inst, &long);
    assert!(!log.is_empty());
    inst.free();

    // Two instances, two environments: each record comes back with its own pointer.
    let a = env.raw.instantiate("env-a", true);
    let b = env.raw.instantiate("env-b", true);
    assert_eq!(a.do_step(0.0, H), ERROR);
    assert_eq!(b.terminate(), OK);
    assert!(raw_log(&a, "env-a").iter().any(|r| r.text().contains("fmi2DoStep")));
    assert!(raw_log(&b, "env-b").iter().any(|r| r.text().contains("fmi2Terminate")));
    drop((a, b));
    assert_no_stray_records();
}

#[test]
fn fmu_state_calls_with_bad_arguments_are_refused() {
    let env = Env::new();
    if !env.fmu.can_get_and_set_fmu_state() {
        return; // covered by model_exchange_and_unsupported_calls_are_refused
    }
    let name = "state-args";
    let inst = env.raw.instantiate(name, false);
    let api = &env.raw.api;
    let c = inst.c;
    inst.initialize(None);
    assert_eq!(inst.do_step(0.0, H), OK);
    let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: `c` is live, `state` is a valid out pointer.
    assert_eq!(unsafe { (api.get_fmu_state)(c, &mut state) }, OK);
    assert!(!state.is_null());
    let mut bytes = Vec::new();
    if env.fmu.can_serialize_fmu_state() {
        let mut size = 0usize;
        // SAFETY: `state` came from fmi2GetFMUstate of `c`; the buffer has `size` bytes.
        unsafe {
            assert_eq!((api.serialized_fmu_state_size)(c, state, &mut size), OK);
            bytes = vec![0 as c_char; size];
            assert_eq!((api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), size), OK);
        }
        assert!(size > 100, "serialized state of {size} bytes");
    }
    let _ = raw_log(&inst, name);

    let mut out: sys::fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut small = vec![0 as c_char; 16];
    type Call<'a> = Box<dyn FnMut() -> u32 + 'a>;
    let mut cases: Vec<(&str, &str, Call<'_>)> = vec![
        // SAFETY (all): `c` is live; pointers are NULL or valid as stated.
        ("fmi2SetFMUstate", "a NULL state", Box::new(|| unsafe { (api.set_fmu_state)(c, std::ptr::null_mut()) })),
        ("fmi2GetFMUstate", "a NULL out pointer", Box::new(|| unsafe { (api.get_fmu_state)(c, std::ptr::null_mut()) })),
        ("fmi2FreeFMUstate", "a NULL pointer", Box::new(|| unsafe { (api.free_fmu_state)(c, std::ptr::null_mut()) })),
    ];
    if env.fmu.can_serialize_fmu_state() {
        let n = bytes.len();
        let mut flipped = bytes.clone();
        flipped[n / 2] ^= 0x10;
        let mut truncated = bytes.clone();
        truncated.truncate(n - 1);
        let (flipped, truncated) = (flipped, truncated);
        let outp: *mut sys::fmi2FMUstate = &mut out;
        let sizep: *mut usize = &mut size;
        let smallp = small.as_mut_ptr();
        cases.extend::<Vec<(&str, &str, Call<'_>)>>(vec![
            (
                "fmi2SerializedFMUstateSize",
                "a NULL state",
                Box::new(move || unsafe { (api.serialized_fmu_state_size)(c, std::ptr::null_mut(), sizep) }),
            ),
            (
                "fmi2SerializedFMUstateSize",
                "a NULL size pointer",
                Box::new(move || unsafe { (api.serialized_fmu_state_size)(c, state, std::ptr::null_mut()) }),
            ),
            (
                "fmi2SerializeFMUstate",
                "a buffer that is too small",
                Box::new(move || unsafe { (api.serialize_fmu_state)(c, state, smallp, 16) }),
            ),
            (
                "fmi2SerializeFMUstate",
                "a NULL buffer",
                Box::new(move || unsafe { (api.serialize_fmu_state)(c, state, std::ptr::null_mut(), 64) }),
            ),
            (
                "fmi2DeSerializeFMUstate",
                "one flipped bit",
                Box::new(move || unsafe { (api.deserialize_fmu_state)(c, flipped.as_ptr(), n, outp) }),
            ),
            (
                "fmi2DeSerializeFMUstate",
                "one byte missing",
                Box::new(move || unsafe { (api.deserialize_fmu_state)(c, truncated.as_ptr(), n - 1, outp) }),
            ),
            (
                "fmi2DeSerializeFMUstate",
                "a NULL buffer",
                Box::new(move || unsafe { (api.deserialize_fmu_state)(c, std::ptr::null(), n, outp) }),
            ),
            (
                "fmi2DeSerializeFMUstate",
                "an empty buffer",
                Box::new(move || unsafe { (api.deserialize_fmu_state)(c, std::ptr::null(), 0, outp) }),
            ),
        ]);
    }
    for (function, what, call) in &mut cases {
        let before = inst.get_real(&env.vars.observed()).1;
        let st = call();
        raw_refused(&inst, name, st, function, &format!("{function} with {what}"));
        assert!(out.is_null(), "{function} with {what} returned a state");
        let after = inst.get_real(&env.vars.observed()).1;
        assert!(
            before.iter().zip(&after).all(|(a, b)| a.to_bits() == b.to_bits()),
            "{function} with {what} changed values"
        );
        assert_eq!(inst.reset(), OK);
        inst.initialize(None);
        assert_eq!(inst.do_step(0.0, H), OK);
    }
    drop(cases);
    // A valid state still restores (into StepComplete at t = h) and is freed: *FMUstate = NULL.
    // SAFETY: `state` is a live state of this instance.
    unsafe {
        assert_eq!((api.set_fmu_state)(c, state), OK);
        assert_eq!(inst.last_successful_time(), (OK, H));
        assert_eq!((api.free_fmu_state)(c, &mut state), OK);
    }
    assert!(state.is_null(), "fmi2FreeFMUstate must set *FMUstate to NULL");
    let mut none: sys::fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: freeing a NULL state is defined as doing nothing.
    assert_eq!(unsafe { (api.free_fmu_state)(c, &mut none) }, OK);
    assert!(raw_log(&inst, name).iter().all(|r| r.status == OK));
    drop(inst);
    assert_no_stray_records();
}
