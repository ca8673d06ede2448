//! Misuse of the C ABI of BOTH packaged FMUs, table-driven.
//!
//! [`cases`] and [`functions`] are the one source of the misuse table in
//! `docs/RELIABILITY.md`: [`doc_table_is_generated_from_the_test_table`] renders them and
//! fails if the document differs (`UPDATE_RELIABILITY_DOC=1` rewrites the section).
//!
//! Every case runs against both FMUs, through `libloading` and the recording C logger, on
//! a fresh instance brought to the case's state (the prefix of a reference run). It
//! checks the status, that a record of that status contains the expected text, and that
//! every record keeps the logging rules ([`record_problem`]). Then, whatever happened, the
//! instance must recover: `fmi2SetFMUstate` with a state saved at `t_K` of the reference
//! run must give the rest of that run to the bit, and `fmi2Reset` must give the whole
//! reference run to the bit.
//!
//! The rows marked "each ..." loop over the model description (`modelDescription.xml` in
//! the archive): every input, parameter, output, fixed and constant variable, so that a
//! variable added later is covered without touching this file.

#![allow(clippy::type_complexity)]

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::ffi::{CStr, CString, c_char, c_void};
use std::fmt::Write as _;

use fmu_host::closed_loop::Side;
use fmu_host::md::{Type, Var};
use fmu_host::raw::{self, DISCARD, ERROR, FATAL, Functions, InstantiateArgs, OK, RawInstance, WARNING, status_name};
use fmu_host::recording::{self, LogRecord, LogSink, record_problem};
use fmu_host::sim::time_at;
use fmu_runtime::ffi as sys;

type Comp = sys::fmi2Component;
type FmuState = sys::fmi2FMUstate;
type Row = Vec<u64>;

/// Steps of the reference run.
const N: usize = 24;
/// The step after which cases in StepComplete run, and the recovery state is saved.
const K: usize = 4;

// ---- the FMUs and their reference runs -----------------------------------------------------

/// One FMU under test: its library, model description, step and reference inputs.
struct Fut {
    side: Side,
    id: &'static str,
    h: f64,
    /// Inputs set before step `i` (step 0: in Initialization Mode).
    inputs: Vec<Vec<(u32, f64)>>,
    out_real: Vec<u32>,
    out_bool: Vec<u32>,
}

impl Fut {
    fn plant() -> Fut {
        let side = Side::plant();
        let cmd = side.md.vrs("delta_dot_cmd", 4);
        let h = 0.01;
        let inputs = (0..N)
            .map(|i| {
                let t = time_at(0.0, h, i);
                cmd.iter().copied().zip([0.2 * libm::sin(1.3 * t), -0.1, 0.05 * (i % 5) as f64, 0.01]).collect()
            })
            .collect();
        Fut::new(side, "plant", h, inputs)
    }

    fn controller() -> Fut {
        let side = Side::controller();
        let md = &side.md;
        let (q, nu1, nu2, delta) = (md.vrs("q", 4), md.vrs("nu1", 3), md.vrs("nu2", 3), md.vrs("delta", 4));
        let h = 0.001;
        let inputs = (0..N)
            .map(|i| {
                let t = time_at(0.0, h, i);
                let raw = [0.1 * libm::sin(3.0 * t), 0.05, 0.02 * libm::cos(2.0 * t), 1.0];
                let n = raw.iter().map(|x| x * x).sum::<f64>().sqrt();
                let mut v: Vec<(u32, f64)> = q.iter().copied().zip(raw.map(|x| x / n)).collect();
                v.extend(nu1.iter().copied().zip([0.5, 0.0, 0.01]));
                v.extend(nu2.iter().copied().zip([0.01 * libm::sin(5.0 * t), -0.02, 0.005]));
                v.extend(delta.iter().copied().zip([10.0 * t, -10.0 * t, 0.05, 0.0]));
                v
            })
            .collect();
        Fut::new(side, "controller", h, inputs)
    }

    fn new(side: Side, id: &'static str, h: f64, inputs: Vec<Vec<(u32, f64)>>) -> Fut {
        let out_real = side.md.real_outputs();
        let out_bool = side.md.boolean_outputs();
        Fut { side, id, h, inputs, out_real, out_bool }
    }

    fn t(&self, i: usize) -> f64 {
        time_at(0.0, self.h, i)
    }
}

/// The states a case starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    /// Straight after `fmi2Instantiate`.
    I,
    /// After `fmi2SetupExperiment`, `fmi2EnterInitializationMode` and the first inputs.
    N,
    /// StepComplete at `t_K` of the reference run.
    S,
    /// S, then `fmi2Terminate`.
    T,
    /// S, then `fmi2DoStep(t_K, -1)` (refused: the Error state).
    E,
    /// No instance (fmi2Instantiate cases) or the case makes its own.
    None,
}

const STATES: [Reach; 5] = [Reach::I, Reach::N, Reach::S, Reach::T, Reach::E];

impl Reach {
    fn name(self) -> &'static str {
        match self {
            Reach::I => "Instantiated",
            Reach::N => "InitializationMode",
            Reach::S => "StepComplete",
            Reach::T => "Terminated",
            Reach::E => "Error",
            Reach::None => "-",
        }
    }
    fn letter(self) -> char {
        match self {
            Reach::I => 'I',
            Reach::N => 'N',
            Reach::S => 'S',
            Reach::T => 'T',
            Reach::E => 'E',
            Reach::None => '-',
        }
    }
}

/// Figures of one run of the table, for the report.
#[derive(Default)]
struct Tally {
    cases: Cell<usize>,
    calls: Cell<usize>,
    errors: Cell<usize>,
    warnings: Cell<usize>,
    restores: Cell<usize>,
    resets: Cell<usize>,
    instances: Cell<usize>,
    records: Cell<usize>,
}

fn bump(c: &Cell<usize>) {
    c.set(c.get() + 1);
}

/// One FMU with its reference run and the FMU states every case recovers with.
struct Harness<'a> {
    fut: &'a Fut,
    /// Outputs at every communication point of the reference run (`N + 1` rows).
    reference: Vec<Row>,
    /// StepComplete at `t_K`; saves and frees the harness's states.
    keeper: RawInstance<'a>,
    /// Saved at `t_K` of the reference run.
    saved: FmuState,
    /// Saved in the Error state.
    error_state: FmuState,
    /// `saved`, serialized.
    bytes: Vec<c_char>,
    tally: Tally,
    /// Outcome of each accepted absurd value, by kind (for the report).
    outcomes: RefCell<BTreeMap<String, Vec<String>>>,
}

impl<'a> Harness<'a> {
    fn new(fut: &'a Fut) -> Harness<'a> {
        let fresh = fut.side.fmu.instantiate(&format!("{}.reference", fut.id), false);
        let reference = run_from(fut, &fresh, 0, "reference");
        let again = fut.side.fmu.instantiate(&format!("{}.reference2", fut.id), false);
        assert!(run_from(fut, &again, 0, "reference2") == reference, "{}: two clean runs differ", fut.id);
        let keeper = fut.side.fmu.instantiate(&format!("{}.keeper", fut.id), false);
        reach(fut, &keeper, Reach::S);
        let api = &fut.side.fmu.api;
        let mut saved: FmuState = std::ptr::null_mut();
        let mut error_state: FmuState = std::ptr::null_mut();
        // SAFETY: `keeper` and `broken` are live components; the out pointers are valid.
        unsafe {
            assert_eq!((api.get_fmu_state)(keeper.c, &mut saved), OK);
            let broken = fut.side.fmu.instantiate(&format!("{}.broken", fut.id), false);
            reach(fut, &broken, Reach::E);
            assert_eq!((api.get_fmu_state)(broken.c, &mut error_state), OK);
            drop(broken); // the state outlives the instance that saved it
        }
        let mut size = 0usize;
        // SAFETY: as above; the buffer has `size` bytes.
        let bytes = unsafe {
            assert_eq!((api.serialized_fmu_state_size)(keeper.c, saved, &mut size), OK);
            let mut b = vec![0 as c_char; size];
            assert_eq!((api.serialize_fmu_state)(keeper.c, saved, b.as_mut_ptr(), size), OK);
            b
        };
        assert!(keeper.take_log().iter().all(|r| r.status == OK));
        Harness {
            fut,
            reference,
            keeper,
            saved,
            error_state,
            bytes,
            tally: Tally::default(),
            outcomes: Default::default(),
        }
    }

    fn api(&self) -> &Functions {
        &self.fut.side.fmu.api
    }

    /// A new state saved by the keeper (StepComplete at `t_K`).
    fn temp_state(&self) -> FmuState {
        let mut s: FmuState = std::ptr::null_mut();
        // SAFETY: the keeper is live; `s` is a valid out pointer.
        assert_eq!(unsafe { (self.api().get_fmu_state)(self.keeper.c, &mut s) }, OK);
        s
    }

    /// Frees a state of this FMU through the keeper (no-op for NULL).
    fn drop_state(&self, mut s: FmuState) {
        if !s.is_null() {
            // SAFETY: `s` is a live state of this FMU.
            assert_eq!(unsafe { (self.api().free_fmu_state)(self.keeper.c, &mut s) }, OK);
        }
    }

    /// After any case: `fmi2SetFMUstate(saved)` gives the rest of the reference run, and
    /// `fmi2Reset` gives all of it, both to the bit.
    fn recover(&self, inst: &RawInstance<'_>, name: &str) {
        let fut = self.fut;
        // SAFETY: `inst` is live and `saved` is a live state of this FMU.
        let st = unsafe { (self.api().set_fmu_state)(inst.c, self.saved) };
        let log = checked_log(inst, name);
        assert_eq!(st, OK, "{name}: fmi2SetFMUstate(saved) for recovery returned {}: {log:#?}", status_name(st));
        assert!(read_row(fut, inst, name) == self.reference[K], "{name}: outputs right after fmi2SetFMUstate");
        let rest = run_from(fut, inst, K, name);
        assert!(rest == self.reference[K + 1..], "{name}: the run from the restored state differs from the reference");
        bump(&self.tally.restores);
        let st = inst.reset();
        let log = checked_log(inst, name);
        assert_eq!(st, OK, "{name}: fmi2Reset for recovery returned {}: {log:#?}", status_name(st));
        let all = run_from(fut, inst, 0, name);
        assert!(all == self.reference, "{name}: the run after fmi2Reset differs from the reference");
        bump(&self.tally.resets);
    }
}

impl Drop for Harness<'_> {
    fn drop(&mut self) {
        self.drop_state(self.saved);
        self.drop_state(self.error_state);
    }
}

/// The outputs now (Real, then Boolean as 0/1), as bits.
fn read_row(fut: &Fut, inst: &RawInstance<'_>, name: &str) -> Row {
    let (st, real) = inst.get_real(&fut.out_real);
    assert_eq!(st, OK, "{name}: fmi2GetReal of the outputs: {:#?}", inst.take_log());
    let (st, bools) = inst.get_boolean(&fut.out_bool);
    assert_eq!(st, OK, "{name}: fmi2GetBoolean of the outputs: {:#?}", inst.take_log());
    real.iter().map(|x| x.to_bits()).chain(bools.iter().map(|&b| u64::from(b != 0))).collect()
}

#[track_caller]
fn expect_ok(st: u32, inst: &RawInstance<'_>, what: &str) {
    assert_eq!(st, OK, "{what} returned {}: {:#?}", status_name(st), inst.take_log());
}

/// The reference run on a fresh or reset instance (`from == 0`: rows `0..=N`), or its rest
/// from StepComplete at `t_from` (rows `from+1..=N`).
fn run_from(fut: &Fut, inst: &RawInstance<'_>, from: usize, name: &str) -> Vec<Row> {
    let mut rows = Vec::with_capacity(N + 1);
    if from == 0 {
        expect_ok(inst.setup(None, 0.0, None), inst, &format!("{name}: fmi2SetupExperiment"));
        expect_ok(inst.enter_init(), inst, &format!("{name}: fmi2EnterInitializationMode"));
        set_inputs(fut, inst, 0, name);
        expect_ok(inst.exit_init(), inst, &format!("{name}: fmi2ExitInitializationMode"));
        rows.push(read_row(fut, inst, name));
    }
    for i in from..N {
        if i > 0 {
            set_inputs(fut, inst, i, name);
        }
        expect_ok(inst.do_step(fut.t(i), fut.h), inst, &format!("{name}: fmi2DoStep({})", fut.t(i)));
        rows.push(read_row(fut, inst, name));
    }
    rows
}

fn set_inputs(fut: &Fut, inst: &RawInstance<'_>, i: usize, name: &str) {
    let (vrs, vals): (Vec<u32>, Vec<f64>) = fut.inputs[i].iter().copied().unzip();
    expect_ok(inst.set_real(&vrs, &vals), inst, &format!("{name}: inputs of step {i}"));
}

/// Brings a fresh instance to a state along the reference run.
fn reach(fut: &Fut, inst: &RawInstance<'_>, state: Reach) {
    let name = "reach";
    match state {
        Reach::I | Reach::None => {}
        Reach::N => {
            expect_ok(inst.setup(None, 0.0, None), inst, "setup");
            expect_ok(inst.enter_init(), inst, "enter");
            set_inputs(fut, inst, 0, name);
        }
        Reach::S | Reach::T | Reach::E => {
            expect_ok(inst.setup(None, 0.0, None), inst, "setup");
            expect_ok(inst.enter_init(), inst, "enter");
            set_inputs(fut, inst, 0, name);
            expect_ok(inst.exit_init(), inst, "exit");
            for i in 0..K {
                if i > 0 {
                    set_inputs(fut, inst, i, name);
                }
                expect_ok(inst.do_step(fut.t(i), fut.h), inst, "step");
            }
            if state == Reach::T {
                expect_ok(inst.terminate(), inst, "terminate");
            }
            if state == Reach::E {
                assert_eq!(inst.do_step(fut.t(K), -1.0), ERROR);
            }
        }
    }
    let _ = inst.take_log();
}

/// The records since the last call, each checked against the logging rules.
#[track_caller]
fn checked_log(inst: &RawInstance<'_>, name: &str) -> Vec<LogRecord> {
    let log = inst.take_log();
    for r in &log {
        if let Some(p) = record_problem(r, name) {
            panic!("{name}: {p}");
        }
    }
    log
}

// ---- expectations ------------------------------------------------------------------------

/// The expected outcome of a call.
#[derive(Clone, Copy, Debug)]
enum Want {
    Ok,
    Warning,
    /// fmi2Discard, and the instance stays in its state (status queries it cannot answer).
    Discard,
    Error,
    /// `fmi2Instantiate` returns NULL.
    Null,
    /// `fmi2Instantiate` returns a component.
    Component,
    /// A rule over the model description, stated in the text (loop rows).
    Rule(&'static str),
}

impl Want {
    fn doc(self) -> String {
        match self {
            Want::Ok => "fmi2OK".into(),
            Want::Warning => "fmi2Warning".into(),
            Want::Discard => "fmi2Discard".into(),
            Want::Error => "fmi2Error".into(),
            Want::Null => "NULL".into(),
            Want::Component => "a component".into(),
            Want::Rule(r) => r.into(),
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Expect {
    want: Want,
    /// A record of the expected status must contain this text (`{name}` and the like are
    /// filled in by the loop rows). Empty: no record of status Warning or worse at all.
    log: &'static str,
}

const fn ok() -> Expect {
    Expect { want: Want::Ok, log: "" }
}
const fn err(log: &'static str) -> Expect {
    Expect { want: Want::Error, log }
}
const fn discard(log: &'static str) -> Expect {
    Expect { want: Want::Discard, log }
}
const fn warn(log: &'static str) -> Expect {
    Expect { want: Want::Warning, log }
}
const fn rule(want: &'static str, log: &'static str) -> Expect {
    Expect { want: Want::Rule(want), log }
}

/// Checks a status and the records of the call that returned it.
#[track_caller]
fn verify(what: &str, st: u32, log: &[LogRecord], want: Want, text: &str) {
    assert!(st != FATAL, "{what}: returned {} (never expected): {log:#?}", status_name(st));
    assert!(
        st != DISCARD || matches!(want, Want::Discard),
        "{what}: returned fmi2Discard, expected {}: {log:#?}",
        want.doc()
    );
    let worst = |s: u32| log.iter().filter(move |r| r.status == s);
    match want {
        Want::Ok => {
            assert_eq!(st, OK, "{what}: expected fmi2OK, got {}: {log:#?}", status_name(st));
            assert!(log.iter().all(|r| r.status == OK), "{what}: fmi2OK but logged {log:#?}");
        }
        Want::Warning | Want::Discard | Want::Error => {
            let s = match want {
                Want::Warning => WARNING,
                Want::Discard => DISCARD,
                _ => ERROR,
            };
            assert_eq!(st, s, "{what}: expected {}, got {}: {log:#?}", status_name(s), status_name(st));
            if text.is_empty() {
                assert!(log.is_empty(), "{what}: expected no log: {log:#?}");
            } else {
                assert!(
                    worst(s).any(|r| r.text().contains(text)),
                    "{what}: no {} record containing {text:?}: {log:#?}",
                    status_name(s)
                );
            }
        }
        Want::Null | Want::Component | Want::Rule(_) => unreachable!("checked by the case"),
    }
}

/// Fills `{key}` placeholders.
fn fill(template: &str, pairs: &[(&str, String)]) -> String {
    let mut s = template.to_string();
    for (k, v) in pairs {
        s = s.replace(&format!("{{{k}}}"), v);
    }
    s
}

// ---- the table ---------------------------------------------------------------------------

/// What a call sees: the harness of its FMU, that of the other FMU, and the instance.
struct Ctx<'h, 'a> {
    h: &'h Harness<'a>,
    other: &'h Harness<'a>,
    inst: &'h RawInstance<'a>,
    /// The instance name.
    name: &'h str,
}

impl Ctx<'_, '_> {
    fn api(&self) -> &Functions {
        self.h.api()
    }
    fn c(&self) -> Comp {
        self.inst.c
    }
    /// The FMU's time in StepComplete: `t_K`.
    fn t(&self) -> f64 {
        self.h.fut.t(K)
    }
    fn step(&self) -> f64 {
        self.h.fut.h
    }
    fn input(&self) -> u32 {
        self.h.fut.inputs[0][0].0
    }
    fn output(&self) -> u32 {
        self.h.fut.out_real[0]
    }
    fn unknown(&self) -> u32 {
        self.h.fut.side.md.unknown_vr()
    }
    fn n_bytes(&self) -> usize {
        self.h.bytes.len()
    }
}

/// The arguments of a `fmi2Instantiate` case.
struct InstArgs {
    name: Option<CString>,
    fmu_type: u32,
    guid: Option<CString>,
    uri: Option<CString>,
    callbacks: Callbacks,
    visible: i32,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Callbacks {
    Recording,
    Null,
    NoLogger,
    NoMemory,
}

fn good_args(h: &Harness<'_>, name: &str) -> InstArgs {
    let fmu = &h.fut.side.fmu;
    InstArgs {
        name: Some(CString::new(name).unwrap()),
        fmu_type: raw::CO_SIMULATION,
        guid: Some(CString::new(fmu.guid.clone()).unwrap()),
        uri: Some(CString::new(fmu.resource_uri.clone()).unwrap()),
        callbacks: Callbacks::Recording,
        visible: 0,
    }
}

fn with_uri(h: &Harness<'_>, uri: &CStr) -> InstArgs {
    InstArgs { uri: Some(uri.to_owned()), ..good_args(h, "uri") }
}

enum Run {
    /// One call on an instance in the case's state.
    Call(fn(&Ctx<'_, '_>) -> u32),
    /// `fmi2Instantiate` with these arguments (instance name `inst`, unless changed); the
    /// second harness is the other FMU's.
    Instantiate(fn(&Harness<'_>, &Harness<'_>) -> InstArgs),
    /// A loop or a sequence that checks itself against the row's expectation.
    Custom(fn(&Harness<'_>, &Harness<'_>, &Case)),
}

struct Case {
    id: &'static str,
    family: &'static str,
    state: Reach,
    /// The call and its arguments, as the document shows them.
    call: &'static str,
    expect: Expect,
    run: Run,
}

const F_INST: &str = "fmi2Instantiate arguments";
const F_LIFE: &str = "Life cycle";
const F_NULL: &str = "NULL pointer arguments";
const F_COUNT: &str = "Value counts and buffer sizes";
const F_VR: &str = "Value references, types, causality and variability";
const F_VAL: &str = "NaN, Inf and absurd magnitudes on every input and parameter";
const F_STEP: &str = "Step size, communication point, stop time";
const F_SETUP: &str = "fmi2SetupExperiment arguments";
const F_STATUS: &str = "Status queries and debug logging";
const F_STATE: &str = "FMU state arguments";
const F_ME: &str = "Model Exchange";

fn c(id: &'static str, family: &'static str, state: Reach, call: &'static str, expect: Expect, f: Run) -> Case {
    Case { id, family, state, call, expect, run: f }
}

/// The misuse cases, each run against both FMUs. IDs are stable: the document refers to
/// them.
fn cases() -> Vec<Case> {
    use Reach::*;
    // SAFETY (every `unsafe` block of the table): `c` is a live component of the FMU under
    // test; every pointer is NULL or valid for the number of elements passed with it.
    vec![
        // ---- fmi2Instantiate ----
        c(
            "inst-name-null",
            F_INST,
            None,
            "instanceName = NULL",
            Expect { want: Want::Null, log: "fmi2Instantiate: argument instanceName is NULL" },
            Run::Instantiate(|h, _| InstArgs { name: Option::None, ..good_args(h, "") }),
        ),
        c(
            "inst-name-empty",
            F_INST,
            None,
            "instanceName = \"\"",
            Expect { want: Want::Null, log: "fmi2Instantiate: argument instanceName is empty" },
            Run::Instantiate(|h, _| good_args(h, "")),
        ),
        c(
            "inst-name-utf8",
            F_INST,
            None,
            "instanceName not UTF-8 (`\\xff\\xfe`)",
            Expect { want: Want::Null, log: "fmi2Instantiate: argument instanceName is not valid UTF-8" },
            Run::Instantiate(|h, _| InstArgs { name: Some(c"\xff\xfe".to_owned()), ..good_args(h, "") }),
        ),
        c(
            "inst-guid-wrong",
            F_INST,
            None,
            "fmuGUID with every hex digit replaced by 0",
            Expect { want: Want::Null, log: "does not match the GUID of this binary" },
            Run::Instantiate(|h, _| {
                let g = h.fut.side.fmu.guid.replace(|c: char| c.is_ascii_hexdigit(), "0");
                InstArgs { guid: Some(CString::new(g).unwrap()), ..good_args(h, "inst") }
            }),
        ),
        c(
            "inst-guid-other",
            F_INST,
            None,
            "fmuGUID of the other FMU",
            Expect { want: Want::Null, log: "does not match the GUID of this binary" },
            Run::Instantiate(|h, other| InstArgs {
                guid: Some(CString::new(other.fut.side.fmu.guid.clone()).unwrap()),
                ..good_args(h, "inst")
            }),
        ),
        c(
            "inst-guid-empty",
            F_INST,
            None,
            "fmuGUID = \"\"",
            Expect { want: Want::Null, log: "fmuGUID = \"\" does not match" },
            Run::Instantiate(|h, _| InstArgs { guid: Some(CString::default()), ..good_args(h, "inst") }),
        ),
        c(
            "inst-guid-null",
            F_INST,
            None,
            "fmuGUID = NULL",
            Expect { want: Want::Null, log: "fmi2Instantiate: argument fmuGUID is NULL" },
            Run::Instantiate(|h, _| InstArgs { guid: Option::None, ..good_args(h, "inst") }),
        ),
        c(
            "inst-guid-percent",
            F_INST,
            None,
            "fmuGUID = `{%s%n%x}`",
            Expect { want: Want::Null, log: "fmuGUID = \"{%s%n%x}\" does not match" },
            Run::Instantiate(|h, _| InstArgs { guid: Some(c"{%s%n%x}".to_owned()), ..good_args(h, "inst") }),
        ),
        c(
            "inst-type-me",
            F_INST,
            None,
            "fmuType = fmi2ModelExchange",
            rule(
                "NULL for the controller (Co-Simulation only); for the plant a Model Exchange component whose first derivatives equal a second instance's",
                "fmuType = fmi2ModelExchange is not supported",
            ),
            Run::Custom(instantiate_model_exchange),
        ),
        c(
            "inst-type-42",
            F_INST,
            None,
            "fmuType = 42",
            Expect {
                want: Want::Null,
                log: "fmi2Instantiate: argument fmuType = 42 is not an fmi2Type: expected fmi2ModelExchange = 0 or fmi2CoSimulation = 1",
            },
            Run::Instantiate(|h, _| InstArgs { fmu_type: 42, ..good_args(h, "inst") }),
        ),
        c(
            "inst-type-2",
            F_INST,
            None,
            "fmuType = 2 (one past fmi2CoSimulation)",
            Expect {
                want: Want::Null,
                log: "fmi2Instantiate: argument fmuType = 2 is not an fmi2Type: expected fmi2ModelExchange = 0 or fmi2CoSimulation = 1",
            },
            Run::Instantiate(|h, _| InstArgs { fmu_type: 2, ..good_args(h, "inst") }),
        ),
        c(
            "inst-type-minus-1",
            F_INST,
            None,
            "fmuType = -1 (as the C enum travels: 4294967295)",
            Expect {
                want: Want::Null,
                log: "fmi2Instantiate: argument fmuType = 4294967295 (-1 as a signed C int) is not an fmi2Type: expected fmi2ModelExchange = 0 or fmi2CoSimulation = 1",
            },
            Run::Instantiate(|h, _| InstArgs { fmu_type: -1i32 as u32, ..good_args(h, "inst") }),
        ),
        c(
            "inst-functions-null",
            F_INST,
            None,
            "functions = NULL",
            Expect { want: Want::Null, log: "" },
            Run::Instantiate(|h, _| InstArgs { callbacks: Callbacks::Null, ..good_args(h, "inst") }),
        ),
        c(
            "inst-logger-null",
            F_INST,
            None,
            "functions->logger = NULL (then a refused fmi2DoStep)",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| InstArgs { callbacks: Callbacks::NoLogger, ..good_args(h, "inst") }),
        ),
        c(
            "inst-memory-null",
            F_INST,
            None,
            "allocateMemory = freeMemory = NULL",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| InstArgs { callbacks: Callbacks::NoMemory, ..good_args(h, "inst") }),
        ),
        c(
            "inst-visible",
            F_INST,
            None,
            "visible = fmi2True",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| InstArgs { visible: 1, ..good_args(h, "inst") }),
        ),
        c(
            "inst-name-percent",
            F_INST,
            None,
            "instanceName = `50%% %s%n%x %`",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| good_args(h, "50%% %s%n%x %")),
        ),
        c(
            "inst-name-long",
            F_INST,
            None,
            "instanceName of 5000 characters",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| good_args(h, &"n".repeat(5000))),
        ),
        c(
            "inst-uri-null",
            F_INST,
            None,
            "fmuResourceLocation = NULL",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| InstArgs { uri: Option::None, ..good_args(h, "uri") }),
        ),
        c(
            "inst-uri-forms",
            F_INST,
            None,
            "fmuResourceLocation = `file://localhost/unpacked/a%20b/resources`",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| with_uri(h, c"file://localhost/unpacked/a%20b/resources")),
        ),
        c(
            "inst-uri-percent",
            F_INST,
            None,
            "fmuResourceLocation = `file:///%s%n%x/100%`",
            Expect { want: Want::Component, log: "" },
            Run::Instantiate(|h, _| with_uri(h, c"file:///%s%n%x/100%")),
        ),
        c(
            "inst-uri-empty",
            F_INST,
            None,
            "fmuResourceLocation = \"\"",
            Expect { want: Want::Component, log: "fmuResourceLocation \"\" is not a URI" },
            Run::Instantiate(|h, _| with_uri(h, c"")),
        ),
        c(
            "inst-uri-garbage",
            F_INST,
            None,
            "fmuResourceLocation = `not a uri`",
            Expect { want: Want::Component, log: "is not a URI" },
            Run::Instantiate(|h, _| with_uri(h, c"not a uri")),
        ),
        c(
            "inst-uri-path",
            F_INST,
            None,
            "fmuResourceLocation = `/plain/path/resources` (a path, not a URI)",
            Expect { want: Want::Component, log: "is not a URI" },
            Run::Instantiate(|h, _| with_uri(h, c"/plain/path/resources")),
        ),
        c(
            "inst-uri-http",
            F_INST,
            None,
            "fmuResourceLocation = `http://example.invalid/resources`",
            Expect { want: Want::Component, log: "has scheme \"http\", expected \"file\"" },
            Run::Instantiate(|h, _| with_uri(h, c"http://example.invalid/resources")),
        ),
        c(
            "inst-uri-host",
            F_INST,
            None,
            "fmuResourceLocation = `file://otherhost/resources`",
            Expect { want: Want::Component, log: "does not name a local path" },
            Run::Instantiate(|h, _| with_uri(h, c"file://otherhost/resources")),
        ),
        c(
            "inst-uri-utf8",
            F_INST,
            None,
            "fmuResourceLocation not UTF-8",
            Expect { want: Want::Component, log: "fmuResourceLocation is not valid UTF-8" },
            Run::Instantiate(|h, _| with_uri(h, c"\xff\xfe")),
        ),
        // ---- life cycle ----
        c(
            "life-free-every-state",
            F_LIFE,
            None,
            "fmi2FreeInstance in each state (straight after instantiate included)",
            Expect {
                want: Want::Rule("returns; no record of status Warning or worse"),
                log: "fmi2FreeInstance: freed",
            },
            Run::Custom(free_in_every_state),
        ),
        c(
            "life-terminate-free",
            F_LIFE,
            None,
            "fmi2Terminate then fmi2FreeInstance straight after fmi2Instantiate",
            Expect { want: Want::Rule("fmi2OK, then returns"), log: "fmi2Terminate: terminated at t = 0" },
            Run::Custom(terminate_and_free_after_instantiate),
        ),
        c(
            "life-version",
            F_LIFE,
            None,
            "fmi2GetVersion, fmi2GetTypesPlatform",
            Expect { want: Want::Rule("`2.0`, `default`"), log: "" },
            Run::Custom(version_and_platform),
        ),
        c(
            "life-terminate-twice",
            F_LIFE,
            S,
            "fmi2Terminate twice",
            ok(),
            Run::Call(|x| {
                let a = x.inst.terminate();
                let b = x.inst.terminate();
                a.max(b)
            }),
        ),
        c(
            "life-reset-twice",
            F_LIFE,
            E,
            "fmi2Reset twice from Error",
            ok(),
            Run::Call(|x| {
                let a = x.inst.reset();
                let b = x.inst.reset();
                a.max(b)
            }),
        ),
        c(
            "life-no-step",
            F_LIFE,
            N,
            "fmi2ExitInitializationMode, then fmi2Terminate without a step",
            ok(),
            Run::Call(|x| {
                let a = x.inst.exit_init();
                let b = x.inst.terminate();
                a.max(b)
            }),
        ),
        // ---- NULL pointers ----
        c(
            "null-component",
            F_NULL,
            None,
            "every instance function with c = NULL",
            Expect { want: Want::Rule("fmi2Error (fmi2FreeInstance: returns)"), log: "" },
            Run::Custom(null_component),
        ),
        c(
            "null-sdl-categories",
            F_NULL,
            S,
            "fmi2SetDebugLogging(c, 1, 1, NULL)",
            err("fmi2SetDebugLogging: argument categories is NULL although its length is 1"),
            Run::Call(|x| unsafe { (x.api().set_debug_logging)(x.c(), 1, 1, std::ptr::null()) }),
        ),
        c(
            "null-sdl-category",
            F_NULL,
            S,
            "fmi2SetDebugLogging(c, 1, 1, {NULL})",
            err("fmi2SetDebugLogging: categories[0] is NULL"),
            Run::Call(|x| {
                let p = [std::ptr::null::<c_char>()];
                unsafe { (x.api().set_debug_logging)(x.c(), 1, 1, p.as_ptr()) }
            }),
        ),
        c(
            "null-getreal-vr",
            F_NULL,
            S,
            "fmi2GetReal(c, NULL, 1, v)",
            err("fmi2GetReal: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let mut v = [0.0];
                unsafe { (x.api().get_real)(x.c(), std::ptr::null(), 1, v.as_mut_ptr()) }
            }),
        ),
        c(
            "null-getreal-value",
            F_NULL,
            S,
            "fmi2GetReal(c, vr, 1, NULL)",
            err("fmi2GetReal: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.output()];
                unsafe { (x.api().get_real)(x.c(), vr.as_ptr(), 1, std::ptr::null_mut()) }
            }),
        ),
        c(
            "null-getinteger-vr",
            F_NULL,
            S,
            "fmi2GetInteger(c, NULL, 1, v)",
            err("fmi2GetInteger: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let mut v = [0];
                unsafe { (x.api().get_integer)(x.c(), std::ptr::null(), 1, v.as_mut_ptr()) }
            }),
        ),
        c(
            "null-getinteger-value",
            F_NULL,
            S,
            "fmi2GetInteger(c, vr, 1, NULL)",
            err("fmi2GetInteger: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.output()];
                unsafe { (x.api().get_integer)(x.c(), vr.as_ptr(), 1, std::ptr::null_mut()) }
            }),
        ),
        c(
            "null-getboolean-vr",
            F_NULL,
            S,
            "fmi2GetBoolean(c, NULL, 1, v)",
            err("fmi2GetBoolean: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let mut v = [0];
                unsafe { (x.api().get_boolean)(x.c(), std::ptr::null(), 1, v.as_mut_ptr()) }
            }),
        ),
        c(
            "null-getboolean-value",
            F_NULL,
            S,
            "fmi2GetBoolean(c, vr, 1, NULL)",
            err("fmi2GetBoolean: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.output()];
                unsafe { (x.api().get_boolean)(x.c(), vr.as_ptr(), 1, std::ptr::null_mut()) }
            }),
        ),
        c(
            "null-getstring-vr",
            F_NULL,
            S,
            "fmi2GetString(c, NULL, 1, v)",
            err("fmi2GetString: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let mut v = [std::ptr::null()];
                unsafe { (x.api().get_string)(x.c(), std::ptr::null(), 1, v.as_mut_ptr()) }
            }),
        ),
        c(
            "null-getstring-value",
            F_NULL,
            S,
            "fmi2GetString(c, vr, 1, NULL)",
            err("fmi2GetString: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.output()];
                unsafe { (x.api().get_string)(x.c(), vr.as_ptr(), 1, std::ptr::null_mut()) }
            }),
        ),
        c(
            "null-setreal-vr",
            F_NULL,
            S,
            "fmi2SetReal(c, NULL, 1, v)",
            err("fmi2SetReal: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let v = [0.0];
                unsafe { (x.api().set_real)(x.c(), std::ptr::null(), 1, v.as_ptr()) }
            }),
        ),
        c(
            "null-setreal-value",
            F_NULL,
            S,
            "fmi2SetReal(c, vr, 1, NULL)",
            err("fmi2SetReal: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.input()];
                unsafe { (x.api().set_real)(x.c(), vr.as_ptr(), 1, std::ptr::null()) }
            }),
        ),
        c(
            "null-setinteger-vr",
            F_NULL,
            S,
            "fmi2SetInteger(c, NULL, 1, v)",
            err("fmi2SetInteger: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let v = [0];
                unsafe { (x.api().set_integer)(x.c(), std::ptr::null(), 1, v.as_ptr()) }
            }),
        ),
        c(
            "null-setinteger-value",
            F_NULL,
            S,
            "fmi2SetInteger(c, vr, 1, NULL)",
            err("fmi2SetInteger: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.input()];
                unsafe { (x.api().set_integer)(x.c(), vr.as_ptr(), 1, std::ptr::null()) }
            }),
        ),
        c(
            "null-setboolean-vr",
            F_NULL,
            S,
            "fmi2SetBoolean(c, NULL, 1, v)",
            err("fmi2SetBoolean: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let v = [0];
                unsafe { (x.api().set_boolean)(x.c(), std::ptr::null(), 1, v.as_ptr()) }
            }),
        ),
        c(
            "null-setboolean-value",
            F_NULL,
            S,
            "fmi2SetBoolean(c, vr, 1, NULL)",
            err("fmi2SetBoolean: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.input()];
                unsafe { (x.api().set_boolean)(x.c(), vr.as_ptr(), 1, std::ptr::null()) }
            }),
        ),
        c(
            "null-setstring-vr",
            F_NULL,
            S,
            "fmi2SetString(c, NULL, 1, v)",
            err("fmi2SetString: argument vr is NULL although its length is 1"),
            Run::Call(|x| {
                let v = [c"x".as_ptr()];
                unsafe { (x.api().set_string)(x.c(), std::ptr::null(), 1, v.as_ptr()) }
            }),
        ),
        c(
            "null-setstring-value",
            F_NULL,
            S,
            "fmi2SetString(c, vr, 1, NULL)",
            err("fmi2SetString: argument value is NULL although its length is 1"),
            Run::Call(|x| {
                let vr = [x.input()];
                unsafe { (x.api().set_string)(x.c(), vr.as_ptr(), 1, std::ptr::null()) }
            }),
        ),
        c(
            "null-getstate",
            F_NULL,
            S,
            "fmi2GetFMUstate(c, NULL)",
            err("fmi2GetFMUstate: argument FMUstate (an fmi2FMUstate*) is NULL"),
            Run::Call(|x| unsafe { (x.api().get_fmu_state)(x.c(), std::ptr::null_mut()) }),
        ),
        c(
            "null-setstate",
            F_NULL,
            S,
            "fmi2SetFMUstate(c, NULL)",
            err("fmi2SetFMUstate: argument FMUstate is NULL"),
            Run::Call(|x| unsafe { (x.api().set_fmu_state)(x.c(), std::ptr::null_mut()) }),
        ),
        c(
            "null-freestate",
            F_NULL,
            S,
            "fmi2FreeFMUstate(c, NULL)",
            err("fmi2FreeFMUstate: argument FMUstate (an fmi2FMUstate*) is NULL"),
            Run::Call(|x| unsafe { (x.api().free_fmu_state)(x.c(), std::ptr::null_mut()) }),
        ),
        c(
            "null-freestate-inner",
            F_NULL,
            S,
            "fmi2FreeFMUstate(c, &s) with s = NULL",
            ok(),
            Run::Call(|x| {
                let mut s: FmuState = std::ptr::null_mut();
                unsafe { (x.api().free_fmu_state)(x.c(), &mut s) }
            }),
        ),
        c(
            "null-size-state",
            F_NULL,
            S,
            "fmi2SerializedFMUstateSize(c, NULL, &n)",
            err("fmi2SerializedFMUstateSize: argument FMUstate is NULL"),
            Run::Call(|x| {
                let mut n = 0;
                unsafe { (x.api().serialized_fmu_state_size)(x.c(), std::ptr::null_mut(), &mut n) }
            }),
        ),
        c(
            "null-size-size",
            F_NULL,
            S,
            "fmi2SerializedFMUstateSize(c, s, NULL)",
            err("fmi2SerializedFMUstateSize: argument size is NULL"),
            Run::Call(|x| unsafe { (x.api().serialized_fmu_state_size)(x.c(), x.h.saved, std::ptr::null_mut()) }),
        ),
        c(
            "null-serialize-state",
            F_NULL,
            S,
            "fmi2SerializeFMUstate(c, NULL, buf, n)",
            err("fmi2SerializeFMUstate: argument FMUstate is NULL"),
            Run::Call(|x| {
                let mut b = vec![0 as c_char; x.n_bytes()];
                unsafe { (x.api().serialize_fmu_state)(x.c(), std::ptr::null_mut(), b.as_mut_ptr(), b.len()) }
            }),
        ),
        c(
            "null-serialize-buffer",
            F_NULL,
            S,
            "fmi2SerializeFMUstate(c, s, NULL, n)",
            err("fmi2SerializeFMUstate: argument serializedState is NULL although its length is"),
            Run::Call(|x| unsafe {
                (x.api().serialize_fmu_state)(x.c(), x.h.saved, std::ptr::null_mut(), x.n_bytes())
            }),
        ),
        c(
            "null-deserialize-buffer",
            F_NULL,
            S,
            "fmi2DeSerializeFMUstate(c, NULL, n, &s)",
            err("fmi2DeSerializeFMUstate: argument serializedState is NULL although its length is"),
            Run::Call(|x| {
                let mut s: FmuState = std::ptr::null_mut();
                let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), std::ptr::null(), x.n_bytes(), &mut s) };
                x.h.drop_state(s);
                st
            }),
        ),
        c(
            "null-deserialize-out",
            F_NULL,
            S,
            "fmi2DeSerializeFMUstate(c, bytes, n, NULL)",
            err("fmi2DeSerializeFMUstate: argument FMUstate (an fmi2FMUstate*) is NULL"),
            Run::Call(|x| unsafe {
                (x.api().deserialize_fmu_state)(x.c(), x.h.bytes.as_ptr(), x.n_bytes(), std::ptr::null_mut())
            }),
        ),
        c(
            "null-directional",
            F_NULL,
            S,
            "fmi2GetDirectionalDerivative(c, NULL, 1, NULL, 1, NULL, NULL)",
            rule(
                "fmi2Error: the controller says its capability is missing, the plant names the NULL argument",
                "fmi2GetDirectionalDerivative: providesDirectionalDerivative is false (controller), argument vUnknown_ref is NULL (plant)",
            ),
            Run::Custom(null_directional),
        ),
        c(
            "null-input-derivatives",
            F_NULL,
            S,
            "fmi2SetRealInputDerivatives(c, NULL, 1, NULL, NULL)",
            err("fmi2SetRealInputDerivatives: canInterpolateInputs is false"),
            Run::Call(|x| unsafe {
                (x.api().set_real_input_derivatives)(x.c(), std::ptr::null(), 1, std::ptr::null(), std::ptr::null())
            }),
        ),
        c(
            "null-output-derivatives",
            F_NULL,
            S,
            "fmi2GetRealOutputDerivatives(c, NULL, 1, NULL, NULL)",
            err("fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0"),
            Run::Call(|x| unsafe {
                (x.api().get_real_output_derivatives)(
                    x.c(),
                    std::ptr::null(),
                    1,
                    std::ptr::null(),
                    std::ptr::null_mut(),
                )
            }),
        ),
        c(
            "null-getstatus",
            F_NULL,
            S,
            "fmi2GetStatus(c, fmi2DoStepStatus, NULL)",
            err("fmi2GetStatus: argument value is NULL although its length is 1"),
            Run::Call(|x| unsafe { (x.api().get_status)(x.c(), 0, std::ptr::null_mut()) }),
        ),
        c(
            "null-getrealstatus",
            F_NULL,
            S,
            "fmi2GetRealStatus(c, fmi2LastSuccessfulTime, NULL)",
            err("fmi2GetRealStatus: argument value is NULL although its length is 1"),
            Run::Call(|x| unsafe { (x.api().get_real_status)(x.c(), 2, std::ptr::null_mut()) }),
        ),
        c(
            "null-getintegerstatus",
            F_NULL,
            S,
            "fmi2GetIntegerStatus(c, fmi2PendingStatus, NULL)",
            err("fmi2GetIntegerStatus: argument value is NULL although its length is 1"),
            Run::Call(|x| unsafe { (x.api().get_integer_status)(x.c(), 1, std::ptr::null_mut()) }),
        ),
        c(
            "null-getbooleanstatus",
            F_NULL,
            S,
            "fmi2GetBooleanStatus(c, fmi2Terminated, NULL)",
            err("fmi2GetBooleanStatus: argument value is NULL although its length is 1"),
            Run::Call(|x| unsafe { (x.api().get_boolean_status)(x.c(), 3, std::ptr::null_mut()) }),
        ),
        c(
            "null-getstringstatus",
            F_NULL,
            S,
            "fmi2GetStringStatus(c, fmi2PendingStatus, NULL)",
            err("fmi2GetStringStatus: argument value is NULL although its length is 1"),
            Run::Call(|x| unsafe { (x.api().get_string_status)(x.c(), 1, std::ptr::null_mut()) }),
        ),
        c(
            "null-me-pointers",
            F_NULL,
            S,
            "each Model Exchange function with NULL pointers and n = 17 (a Co-Simulation instance)",
            Expect { want: Want::Rule("fmi2Error"), log: "{function}: a function of fmi2ModelExchange only" },
            Run::Custom(model_exchange_with_null_pointers),
        ),
        c(
            "me-misuse",
            F_ME,
            None,
            "a Model Exchange instance of the plant in Continuous-Time Mode: each vector function with a wrong count and with NULL, non-finite states and time, Co-Simulation functions, a tunable parameter, Knowns and Unknowns of the wrong kind, an event iteration out of Event Mode",
            rule(
                "fmi2Error with the reason, then fmi2Reset and a new initialization give the derivatives of a fresh instance to the bit (the controller has no Model Exchange: row inst-type-me)",
                "the argument, the expected and the actual value",
            ),
            Run::Custom(model_exchange_misuse),
        ),
        // ---- value counts ----
        c(
            "count-zero-get",
            F_COUNT,
            S,
            "fmi2GetReal/Integer/Boolean/String(c, NULL, 0, NULL)",
            ok(),
            Run::Call(|x| unsafe {
                let api = x.api();
                [
                    (api.get_real)(x.c(), std::ptr::null(), 0, std::ptr::null_mut()),
                    (api.get_integer)(x.c(), std::ptr::null(), 0, std::ptr::null_mut()),
                    (api.get_boolean)(x.c(), std::ptr::null(), 0, std::ptr::null_mut()),
                    (api.get_string)(x.c(), std::ptr::null(), 0, std::ptr::null_mut()),
                ]
                .into_iter()
                .max()
                .unwrap()
            }),
        ),
        c(
            "count-zero-set",
            F_COUNT,
            S,
            "fmi2SetReal/Integer/Boolean/String(c, NULL, 0, NULL)",
            ok(),
            Run::Call(|x| unsafe {
                let api = x.api();
                [
                    (api.set_real)(x.c(), std::ptr::null(), 0, std::ptr::null()),
                    (api.set_integer)(x.c(), std::ptr::null(), 0, std::ptr::null()),
                    (api.set_boolean)(x.c(), std::ptr::null(), 0, std::ptr::null()),
                    (api.set_string)(x.c(), std::ptr::null(), 0, std::ptr::null()),
                ]
                .into_iter()
                .max()
                .unwrap()
            }),
        ),
        c(
            "count-zero-sdl",
            F_COUNT,
            S,
            "fmi2SetDebugLogging(c, 1, 0, NULL) (all categories)",
            ok(),
            Run::Call(|x| unsafe { (x.api().set_debug_logging)(x.c(), 1, 0, std::ptr::null()) }),
        ),
        c(
            "count-huge-vr",
            F_COUNT,
            S,
            "fmi2GetReal(c, NULL, SIZE_MAX, NULL)",
            err("fmi2GetReal: argument vr is NULL although its length is 18446744073709551615"),
            Run::Call(|x| unsafe { (x.api().get_real)(x.c(), std::ptr::null(), usize::MAX, std::ptr::null_mut()) }),
        ),
        c(
            "count-huge-value",
            F_COUNT,
            S,
            "fmi2SetReal(c, NULL, SIZE_MAX, NULL)",
            err("fmi2SetReal: argument vr is NULL although its length is 18446744073709551615"),
            Run::Call(|x| unsafe { (x.api().set_real)(x.c(), std::ptr::null(), usize::MAX, std::ptr::null()) }),
        ),
        c(
            "count-huge-sdl",
            F_COUNT,
            S,
            "fmi2SetDebugLogging(c, 1, SIZE_MAX, NULL)",
            err("fmi2SetDebugLogging: argument categories is NULL although its length is 18446744073709551615"),
            Run::Call(|x| unsafe { (x.api().set_debug_logging)(x.c(), 1, usize::MAX, std::ptr::null()) }),
        ),
        c(
            "count-partial",
            F_COUNT,
            S,
            "fmi2SetReal(c, {input, unknown}, 2, {0.5, 0.5}): nothing written",
            err("fmi2SetReal: vr[1] = "),
            Run::Call(|x| {
                let before = x.inst.get_real(&[x.input()]).1;
                let st = x.inst.set_real(&[x.input(), x.unknown()], &[0.5, 0.5]);
                let after = x.inst.get_real(&[x.input()]).1;
                assert_eq!(before[0].to_bits(), after[0].to_bits(), "partial write");
                st
            }),
        ),
        c(
            "count-serialize-small",
            F_COUNT,
            S,
            "fmi2SerializeFMUstate(c, s, buf, size - 1)",
            err("is too small: the serialized state needs"),
            Run::Call(|x| {
                let mut b = vec![0 as c_char; x.n_bytes()];
                unsafe { (x.api().serialize_fmu_state)(x.c(), x.h.saved, b.as_mut_ptr(), x.n_bytes() - 1) }
            }),
        ),
        c(
            "count-serialize-large",
            F_COUNT,
            S,
            "fmi2SerializeFMUstate(c, s, buf, size + 64): the same bytes, the rest untouched",
            ok(),
            Run::Call(|x| {
                let n = x.n_bytes();
                let mut b = vec![0x55 as c_char; n + 64];
                let st = unsafe { (x.api().serialize_fmu_state)(x.c(), x.h.saved, b.as_mut_ptr(), n + 64) };
                assert!(
                    b[..n] == x.h.bytes[..] && b[n..].iter().all(|&y| y == 0x55),
                    "serialization into a larger buffer"
                );
                st
            }),
        ),
        c(
            "count-deserialize-short",
            F_COUNT,
            S,
            "fmi2DeSerializeFMUstate(c, bytes, size - 1, &s)",
            err("fmi2DeSerializeFMUstate: argument serializedState (size = "),
            Run::Call(|x| deserialize(x, &x.h.bytes[..x.n_bytes() - 1])),
        ),
        c(
            "count-deserialize-long",
            F_COUNT,
            S,
            "fmi2DeSerializeFMUstate(c, bytes + 1 byte, size + 1, &s)",
            err("fmi2DeSerializeFMUstate: argument serializedState (size = "),
            Run::Call(|x| {
                let mut b = x.h.bytes.clone();
                b.push(0);
                deserialize(x, &b)
            }),
        ),
        c(
            "count-deserialize-empty",
            F_COUNT,
            S,
            "fmi2DeSerializeFMUstate(c, NULL, 0, &s)",
            err("fmi2DeSerializeFMUstate: argument serializedState (size = 0) refused"),
            Run::Call(|x| {
                let mut s: FmuState = std::ptr::null_mut();
                let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), std::ptr::null(), 0, &mut s) };
                x.h.drop_state(s);
                st
            }),
        ),
        // Counts whose arrays could not exist: `n * size_of::<T>() > isize::MAX` with a
        // valid pointer (an array of one element). `slice::from_raw_parts` would be
        // undefined behaviour; the FMU refuses before building a slice.
        c(
            "count-isize-getreal",
            F_COUNT,
            S,
            "fmi2GetReal(c, vr, SIZE_MAX / 2, v) (vr and v: one element each): v untouched",
            err(
                "fmi2GetReal: argument vr has length 9223372036854775807, but 9223372036854775807 elements of fmi2ValueReference (4 bytes each) would span more than isize::MAX = 9223372036854775807 bytes",
            ),
            Run::Call(|x| {
                let vr = [x.output()];
                let mut v = [f64::from_bits(0x5555_5555_5555_5555)];
                let st = unsafe { (x.api().get_real)(x.c(), vr.as_ptr(), usize::MAX / 2, v.as_mut_ptr()) };
                assert_eq!(v[0].to_bits(), 0x5555_5555_5555_5555, "value written");
                st
            }),
        ),
        c(
            "count-isize-setreal",
            F_COUNT,
            S,
            "fmi2SetReal(c, vr, SIZE_MAX / 2, v) (one element each): nothing written",
            err(
                "fmi2SetReal: argument vr has length 9223372036854775807, but 9223372036854775807 elements of fmi2ValueReference (4 bytes each) would span more than isize::MAX",
            ),
            Run::Call(|x| {
                let before = x.inst.get_real(&[x.input()]).1;
                let (vr, v) = ([x.input()], [0.5]);
                let st = unsafe { (x.api().set_real)(x.c(), vr.as_ptr(), usize::MAX / 2, v.as_ptr()) };
                assert_eq!(before[0].to_bits(), x.inst.get_real(&[x.input()]).1[0].to_bits(), "value written");
                st
            }),
        ),
        c(
            "count-isize-others",
            F_COUNT,
            S,
            "fmi2Get/SetInteger, Boolean, String and fmi2SetDebugLogging with n = SIZE_MAX / 2 (one element each)",
            err("elements of fmi2ValueReference (4 bytes each) would span more than isize::MAX"),
            Run::Call(|x| unsafe {
                let api = x.api();
                let (c, n, vr) = (x.c(), usize::MAX / 2, [x.output()]);
                let (mut i, mut s, cat) = ([0], [std::ptr::null::<c_char>()], [c"logEvents".as_ptr()]);
                let st = [
                    (api.get_integer)(c, vr.as_ptr(), n, i.as_mut_ptr()),
                    (api.get_boolean)(c, vr.as_ptr(), n, i.as_mut_ptr()),
                    (api.get_string)(c, vr.as_ptr(), n, s.as_mut_ptr()),
                    (api.set_integer)(c, vr.as_ptr(), n, i.as_ptr()),
                    (api.set_boolean)(c, vr.as_ptr(), n, i.as_ptr()),
                    (api.set_string)(c, vr.as_ptr(), n, s.as_ptr()),
                ];
                assert!(st.iter().all(|&s| s == ERROR), "{st:?}");
                let sdl = (api.set_debug_logging)(c, 1, n, cat.as_ptr());
                assert_eq!(sdl, ERROR, "fmi2SetDebugLogging");
                ERROR
            }),
        ),
        c(
            "count-isize-sdl",
            F_COUNT,
            S,
            "fmi2SetDebugLogging(c, 1, SIZE_MAX / 16 + 1, {\"logEvents\"}) (the smallest count refused for 8-byte elements)",
            err(
                "fmi2SetDebugLogging: argument categories has length 1152921504606846976, but 1152921504606846976 elements of fmi2String (8 bytes each) would span more than isize::MAX = 9223372036854775807 bytes, which no array can (at most 1152921504606846975 elements)",
            ),
            Run::Call(|x| {
                let cat = [c"logEvents".as_ptr()];
                unsafe { (x.api().set_debug_logging)(x.c(), 1, usize::MAX / 16 + 1, cat.as_ptr()) }
            }),
        ),
        c(
            "count-isize-deserialize",
            F_COUNT,
            S,
            "fmi2DeSerializeFMUstate(c, bytes, SIZE_MAX / 2, &s) (a real state's bytes; fits isize::MAX, so refused as longer than any state, reading only a state's length)",
            err(
                "fmi2DeSerializeFMUstate: argument serializedState (size = 9223372036854775807) refused: too long: 9223372036854775807 bytes",
            ),
            Run::Call(|x| {
                let mut s: FmuState = std::ptr::null_mut();
                let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), x.h.bytes.as_ptr(), usize::MAX / 2, &mut s) };
                assert!(s.is_null(), "a state was returned");
                st
            }),
        ),
        c(
            "count-isize-deserialize-over",
            F_COUNT,
            S,
            "fmi2DeSerializeFMUstate(c, bytes, SIZE_MAX / 2 + 1, &s)",
            err(
                "fmi2DeSerializeFMUstate: argument serializedState has length 9223372036854775808, but 9223372036854775808 elements of fmi2Byte (1 byte each) would span more than isize::MAX",
            ),
            Run::Call(|x| {
                let mut s: FmuState = std::ptr::null_mut();
                let n = usize::MAX / 2 + 1;
                let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), x.h.bytes.as_ptr(), n, &mut s) };
                assert!(s.is_null(), "a state was returned");
                st
            }),
        ),
        c(
            "count-isize-serialize",
            F_COUNT,
            S,
            "fmi2SerializeFMUstate(c, s, buf, SIZE_MAX / 2) (buf: exactly the state's size): the state's bytes, nothing beyond",
            ok(),
            Run::Call(|x| {
                let mut b = vec![0 as c_char; x.n_bytes()];
                let st = unsafe { (x.api().serialize_fmu_state)(x.c(), x.h.saved, b.as_mut_ptr(), usize::MAX / 2) };
                assert!(b == x.h.bytes, "serialization into a buffer declared SIZE_MAX / 2 bytes long");
                st
            }),
        ),
        c(
            "count-isize-serialize-over",
            F_COUNT,
            S,
            "fmi2SerializeFMUstate(c, s, buf, SIZE_MAX): buf untouched",
            err(
                "fmi2SerializeFMUstate: argument serializedState has length 18446744073709551615, but 18446744073709551615 elements of fmi2Byte (1 byte each) would span more than isize::MAX",
            ),
            Run::Call(|x| {
                let mut b = vec![0x55 as c_char; x.n_bytes()];
                let st = unsafe { (x.api().serialize_fmu_state)(x.c(), x.h.saved, b.as_mut_ptr(), usize::MAX) };
                assert!(b.iter().all(|&y| y == 0x55), "buffer written");
                st
            }),
        ),
        c(
            "count-isize-unsupported",
            F_COUNT,
            S,
            "fmi2GetDirectionalDerivative(c, vr, SIZE_MAX / 2, vr, SIZE_MAX / 2, dv, dz) (one element each; the arrays are never read)",
            rule(
                "fmi2Error: the controller says its capability is missing, the plant refuses the length",
                "fmi2GetDirectionalDerivative: providesDirectionalDerivative is false (controller), argument vUnknown_ref has length 9223372036854775807, but (plant)",
            ),
            Run::Custom(count_isize_directional),
        ),
        c(
            "count-misaligned",
            F_COUNT,
            S,
            "fmi2GetReal(c, vr, 1, v) with v one byte past an fmi2Real",
            err("is not aligned for fmi2Real (alignment 8 bytes): not an array of fmi2Real"),
            Run::Call(|x| {
                let vr = [x.output()];
                let mut v = [0.0f64; 2];
                let p = v.as_mut_ptr().cast::<u8>().wrapping_add(1).cast::<f64>();
                let st = unsafe { (x.api().get_real)(x.c(), vr.as_ptr(), 1, p) };
                assert!(v.iter().all(|y| *y == 0.0), "value written");
                st
            }),
        ),
        // ---- value references ----
        c(
            "vr-unknown",
            F_VR,
            S,
            "fmi2Get/SetReal, Integer, Boolean with vr = max+1, max+1000, UINT_MAX",
            err("{function}: vr[0] = {vr}: unknown value reference"),
            Run::Custom(unknown_vrs),
        ),
        c(
            "vr-unknown-string",
            F_VR,
            S,
            "fmi2Get/SetString with vr = max+1, max+1000, UINT_MAX",
            err("{function}: vr[0] = {vr}: this FMU has no String variables"),
            Run::Custom(unknown_vrs),
        ),
        c(
            "vr-type-integer",
            F_VR,
            S,
            "fmi2GetInteger of a Real output",
            err("not of type Integer"),
            Run::Call(|x| x.inst.get_integer(&[x.output()]).0),
        ),
        c(
            "vr-type-boolean",
            F_VR,
            S,
            "fmi2SetBoolean of a Real input",
            err("not of type Boolean"),
            Run::Call(|x| x.inst.set_boolean(&[x.input()], &[1])),
        ),
        c(
            "vr-type-each",
            F_VR,
            S,
            "each non-Real variable through fmi2GetReal and fmi2SetReal",
            err("is the {type} variable {name}, not of type Real"),
            Run::Custom(each_non_real_through_real),
        ),
        c(
            "vr-computed-each",
            F_VR,
            None,
            "each output (and local) set in Instantiated, InitializationMode and StepComplete",
            err("{name} is a {variability} {causality} variable and cannot be set"),
            Run::Custom(each_computed_set),
        ),
        c(
            "vr-constant-each",
            F_VR,
            None,
            "each constant set in Instantiated and StepComplete (neither FMU has one yet)",
            err("{name} is a constant {causality} variable and cannot be set"),
            Run::Custom(each_constant_set),
        ),
        c(
            "vr-fixed-each-step",
            F_VR,
            S,
            "each fixed parameter set (to its start value) in StepComplete",
            err(
                "{name} (fixed parameter) cannot be set in state StepComplete (only before fmi2ExitInitializationMode)",
            ),
            Run::Custom(each_fixed_after_init),
        ),
        c(
            "vr-fixed-each-terminated",
            F_VR,
            T,
            "each fixed parameter set in Terminated",
            err("{function}: not allowed in state Terminated"),
            Run::Custom(each_fixed_after_init),
        ),
        c(
            "vr-fixed-each-init",
            F_VR,
            N,
            "each fixed parameter set (to its start value) in InitializationMode",
            ok(),
            Run::Custom(each_fixed_after_init),
        ),
        c(
            "vr-tunable-each-step",
            F_VR,
            S,
            "each tunable parameter and input set (to its start value) in StepComplete",
            ok(),
            Run::Custom(each_tunable_in_step),
        ),
        // ---- values ----
        c(
            "val-nonfinite-each-inst",
            F_VAL,
            I,
            "each Real parameter and input = NaN, +Inf, -Inf in Instantiated",
            err("{name} = {value} is not finite"),
            Run::Custom(each_nonfinite),
        ),
        c(
            "val-nonfinite-each-step",
            F_VAL,
            S,
            "each Real input and tunable parameter = NaN, +Inf, -Inf in StepComplete",
            err("{name} = {value} is not finite"),
            Run::Custom(each_nonfinite),
        ),
        c(
            "val-huge-each-inst",
            F_VAL,
            I,
            "each Real parameter and input = +1e300, -1e300 in Instantiated, then initialization and K steps",
            rule(
                "outside [min, max]: fmi2Error at fmi2SetReal; else fmi2OK, then each later call fmi2OK with finite outputs or fmi2Error with a reason",
                "`{name} = {value} is above its max = {max}` or `... below its min = {min}`; else a record starting `fmi2ExitInitializationMode: `, `fmi2DoStep: ` or `fmi2GetReal: ` (an output with direct feedthrough)",
            ),
            Run::Custom(each_huge),
        ),
        c(
            "val-huge-each-step",
            F_VAL,
            S,
            "each Real input and tunable parameter = +1e300, -1e300 in StepComplete, then fmi2DoStep",
            rule("as above", "as above; a refused call leaves the outputs of the last successful call unchanged"),
            Run::Custom(each_huge),
        ),
        c(
            "val-bool-each",
            F_VAL,
            I,
            "each Boolean parameter = 2 and -1 (C truth: any nonzero is true)",
            ok(),
            Run::Custom(each_boolean),
        ),
        // ---- stepping ----
        c(
            "step-h-bad",
            F_STEP,
            S,
            "fmi2DoStep(c, t_K, h) for h = 0, -0, -H, -5e-324, NaN, +Inf, -Inf",
            err("fmi2DoStep: communicationStepSize = {h} must be finite and > 0"),
            Run::Custom(bad_step_sizes),
        ),
        c(
            "step-h-huge",
            F_STEP,
            S,
            "fmi2DoStep(c, t_K, 1e300)",
            err("internal steps of h_"),
            Run::Call(|x| x.inst.do_step(x.t(), 1e300)),
        ),
        c(
            "step-t-bad",
            F_STEP,
            S,
            "fmi2DoStep(c, t, H) for t = t_K - H, t_K + H, 0, t_K (1 + 1e-6), NaN, +Inf, 1e300",
            err("fmi2DoStep: currentCommunicationPoint = {t} does not match the FMU's time"),
            Run::Custom(bad_communication_points),
        ),
        c(
            "step-t-rounding",
            F_STEP,
            S,
            "fmi2DoStep(c, t_K (1 + 1e-12), H)",
            ok(),
            Run::Call(|x| x.inst.do_step(x.t() * (1.0 + 1e-12), x.step())),
        ),
        c(
            "step-stop-time",
            F_STEP,
            None,
            "stopTime = 2H: steps to 2H, then fmi2DoStep(2H, H)",
            err("fmi2DoStep: currentCommunicationPoint + communicationStepSize = {t} exceeds stopTime = {stop}"),
            Run::Custom(past_stop_time),
        ),
        // ---- setup ----
        c(
            "setup-start-nan",
            F_SETUP,
            I,
            "fmi2SetupExperiment(startTime = NaN)",
            err("fmi2SetupExperiment: startTime = NaN is not finite"),
            Run::Call(|x| x.inst.setup(Option::None, f64::NAN, Option::None)),
        ),
        c(
            "setup-start-inf",
            F_SETUP,
            I,
            "fmi2SetupExperiment(startTime = +Inf)",
            err("fmi2SetupExperiment: startTime = inf is not finite"),
            Run::Call(|x| x.inst.setup(Option::None, f64::INFINITY, Option::None)),
        ),
        c(
            "setup-stop-before",
            F_SETUP,
            I,
            "fmi2SetupExperiment(startTime = 1, stopTime = 0.5)",
            err("fmi2SetupExperiment: stopTime = 0.5 must be finite and >= startTime = 1"),
            Run::Call(|x| x.inst.setup(Option::None, 1.0, Some(0.5))),
        ),
        c(
            "setup-stop-nan",
            F_SETUP,
            I,
            "fmi2SetupExperiment(stopTime = NaN)",
            err("fmi2SetupExperiment: stopTime = NaN must be finite"),
            Run::Call(|x| x.inst.setup(Option::None, 0.0, Some(f64::NAN))),
        ),
        c(
            "setup-tol-zero",
            F_SETUP,
            I,
            "fmi2SetupExperiment(tolerance = 0)",
            err("fmi2SetupExperiment: tolerance = 0 must be finite and > 0"),
            Run::Call(|x| x.inst.setup(Some(0.0), 0.0, Option::None)),
        ),
        c(
            "setup-tol-negative",
            F_SETUP,
            I,
            "fmi2SetupExperiment(tolerance = -1e-6)",
            err("fmi2SetupExperiment: tolerance = -0.000001 must be finite and > 0"),
            Run::Call(|x| x.inst.setup(Some(-1e-6), 0.0, Option::None)),
        ),
        c(
            "setup-tol-nan",
            F_SETUP,
            I,
            "fmi2SetupExperiment(tolerance = NaN)",
            err("fmi2SetupExperiment: tolerance = NaN must be finite and > 0"),
            Run::Call(|x| x.inst.setup(Some(f64::NAN), 0.0, Option::None)),
        ),
        c(
            "setup-start-huge",
            F_SETUP,
            I,
            "fmi2SetupExperiment(startTime = 1e300) (finite: accepted)",
            ok(),
            Run::Call(|x| x.inst.setup(Option::None, 1e300, Option::None)),
        ),
        // ---- status and logging ----
        c(
            "status-real-kinds",
            F_STATUS,
            S,
            "fmi2GetRealStatus(c, kind, &v) for kind = 0, 1, 3, 4, UINT_MAX, in StepComplete, Terminated and Error: v untouched, the state kept",
            discard("fmi2GetRealStatus: status kind {kind} is not available: "),
            Run::Custom(status_kinds),
        ),
        c(
            "status-boolean-kinds",
            F_STATUS,
            S,
            "fmi2GetBooleanStatus(c, kind, &v) for kind = 0, 1, 2, 4, UINT_MAX, as above",
            discard("fmi2GetBooleanStatus: status kind {kind} is not available: "),
            Run::Custom(status_kinds),
        ),
        c(
            "status-other-kinds",
            F_STATUS,
            S,
            "fmi2GetStatus, fmi2GetIntegerStatus, fmi2GetStringStatus(c, kind, &v) for kind = 0, 1, 2, 3, 4, UINT_MAX, as above",
            discard("{function}: status kind {kind} is not available: "),
            Run::Custom(status_kinds),
        ),
        c(
            "status-discard-steps-on",
            F_STATUS,
            S,
            "each of the five fmi2Get*Status with each kind it cannot give, then the rest of the reference run without a restore",
            rule(
                "fmi2Discard, then every fmi2DoStep fmi2OK and the outputs bit-identical to the reference run",
                "{function}: status kind {kind} is not available: ",
            ),
            Run::Custom(status_query_of_unavailable_kind_is_discard_and_instance_steps_on),
        ),
        c(
            "sdl-unknown",
            F_STATUS,
            S,
            "fmi2SetDebugLogging(c, 1, 1, {\"%s%n nope\"})",
            err("fmi2SetDebugLogging: unknown log category \"%s%n nope\""),
            Run::Call(|x| x.inst.set_debug_logging(true, &["%s%n nope"])),
        ),
        c(
            "sdl-utf8",
            F_STATUS,
            S,
            "fmi2SetDebugLogging(c, 1, 1, {not UTF-8})",
            err("fmi2SetDebugLogging: categories[0] is not valid UTF-8"),
            Run::Call(|x| {
                let p = [c"\xff".as_ptr()];
                unsafe { (x.api().set_debug_logging)(x.c(), 1, 1, p.as_ptr()) }
            }),
        ),
        c(
            "sdl-every-category",
            F_STATUS,
            S,
            "fmi2SetDebugLogging(c, 1, 4, every declared category), then a step",
            ok(),
            Run::Call(|x| {
                let st = x.inst.set_debug_logging(true, &recording::DECLARED_CATEGORIES);
                let _ = x.inst.take_log();
                st.max(x.inst.do_step(x.t(), x.step()))
            }),
        ),
        // ---- FMU state ----
        c(
            "state-other-fmu",
            F_STATE,
            S,
            "fmi2SetFMUstate(c, a state of the other FMU)",
            err("is a state of another FMU (GUID"),
            Run::Call(|x| unsafe { (x.api().set_fmu_state)(x.c(), x.other.saved) }),
        ),
        c(
            "state-other-fmu-free",
            F_STATE,
            S,
            "fmi2FreeFMUstate(c, &s) with a state of the other FMU (s is kept)",
            err("fmi2FreeFMUstate: argument *FMUstate = "),
            Run::Call(|x| {
                let mut s = x.other.saved;
                let st = unsafe { (x.api().free_fmu_state)(x.c(), &mut s) };
                assert_eq!(s, x.other.saved, "the foreign state was touched");
                st
            }),
        ),
        c(
            "state-other-fmu-overwrite",
            F_STATE,
            S,
            "fmi2GetFMUstate(c, &s) with s a state of the other FMU",
            err("is a state of another FMU (GUID"),
            Run::Call(|x| {
                let mut s = x.other.saved;
                unsafe { (x.api().get_fmu_state)(x.c(), &mut s) }
            }),
        ),
        c(
            "state-component",
            F_STATE,
            S,
            "fmi2SetFMUstate(c, c) (a component as a state)",
            err("is an fmi2Component, not an fmi2FMUstate"),
            Run::Call(|x| unsafe { (x.api().set_fmu_state)(x.c(), x.c()) }),
        ),
        c(
            "state-zeros",
            F_STATE,
            S,
            "fmi2SetFMUstate(c, p) with p an aligned buffer of zeros",
            err("is not an FMU state of this FMU (magic 0x0000000000000000"),
            Run::Call(|x| {
                let mut z = vec![0u64; 64];
                unsafe { (x.api().set_fmu_state)(x.c(), z.as_mut_ptr().cast::<c_void>()) }
            }),
        ),
        c(
            "state-misaligned",
            F_STATE,
            S,
            "fmi2SetFMUstate(c, p + 1)",
            err("is not aligned like an FMU state of this FMU"),
            Run::Call(|x| {
                let mut z = vec![0u64; 64];
                unsafe { (x.api().set_fmu_state)(x.c(), z.as_mut_ptr().cast::<u8>().add(1).cast::<c_void>()) }
            }),
        ),
        c(
            "state-error-restore",
            F_STATE,
            S,
            "fmi2SetFMUstate(c, a state saved in Error)",
            warn("fmi2SetFMUstate: restored a state that was saved in the Error state"),
            Run::Call(|x| unsafe { (x.api().set_fmu_state)(x.c(), x.h.error_state) }),
        ),
        c(
            "state-error-size",
            F_STATE,
            S,
            "fmi2SerializedFMUstateSize(c, a state saved in Error, &n)",
            err("fmi2SerializedFMUstateSize: argument FMUstate was saved in the Error state"),
            Run::Call(|x| {
                let mut n = 0;
                unsafe { (x.api().serialized_fmu_state_size)(x.c(), x.h.error_state, &mut n) }
            }),
        ),
        c(
            "state-error-serialize",
            F_STATE,
            S,
            "fmi2SerializeFMUstate(c, a state saved in Error, buf, n)",
            err("fmi2SerializeFMUstate: argument FMUstate was saved in the Error state"),
            Run::Call(|x| {
                let mut b = vec![0 as c_char; x.n_bytes()];
                unsafe { (x.api().serialize_fmu_state)(x.c(), x.h.error_state, b.as_mut_ptr(), b.len()) }
            }),
        ),
        c(
            "state-deserialize-other-fmu",
            F_STATE,
            S,
            "fmi2DeSerializeFMUstate(c, bytes of the other FMU)",
            err("fmi2DeSerializeFMUstate: argument serializedState (size = "),
            Run::Call(|x| deserialize(x, &x.other.bytes)),
        ),
        c(
            "state-deserialize-bitflip",
            F_STATE,
            S,
            "fmi2DeSerializeFMUstate(c, bytes with one bit flipped in the middle)",
            err("checksum mismatch"),
            Run::Call(|x| {
                let mut b = x.h.bytes.clone();
                let m = b.len() / 2;
                b[m] ^= 0x10;
                deserialize(x, &b)
            }),
        ),
        c(
            "state-deserialize-zeros",
            F_STATE,
            S,
            "fmi2DeSerializeFMUstate(c, size zero bytes)",
            err("checksum mismatch"),
            Run::Call(|x| deserialize(x, &vec![0; x.n_bytes()])),
        ),
        c(
            "state-deserialize-into",
            F_STATE,
            S,
            "fmi2DeSerializeFMUstate(c, bytes, n, &s) with s an existing state (overwritten)",
            ok(),
            Run::Call(|x| {
                let mut s = x.h.temp_state();
                let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), x.h.bytes.as_ptr(), x.n_bytes(), &mut s) };
                x.h.drop_state(s);
                st
            }),
        ),
        c(
            "state-get-into",
            F_STATE,
            E,
            "fmi2GetFMUstate(c, &s) with s an existing state, in Error",
            ok(),
            Run::Call(|x| {
                let mut s = x.h.temp_state();
                let st = unsafe { (x.api().get_fmu_state)(x.c(), &mut s) };
                x.h.drop_state(s);
                st
            }),
        ),
        c(
            "state-restore-fresh",
            F_STATE,
            I,
            "fmi2SetFMUstate(c, s) into a fresh instance (never initialized)",
            ok(),
            Run::Call(|x| unsafe { (x.api().set_fmu_state)(x.c(), x.h.saved) }),
        ),
    ]
}

/// `fmi2DeSerializeFMUstate(c, bytes, len, &s)` with `s = NULL`; a returned state is freed.
fn deserialize(x: &Ctx<'_, '_>, bytes: &[c_char]) -> u32 {
    let mut s: FmuState = std::ptr::null_mut();
    // SAFETY: `c` is live; `bytes` has `len` bytes; `s` is a valid out pointer.
    let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), bytes.as_ptr(), bytes.len(), &mut s) };
    x.h.drop_state(s);
    st
}

// ---- the function x state matrix ---------------------------------------------------------

/// One instance function, called with valid arguments in every state.
struct Function {
    name: &'static str,
    /// `in_allowed` for the plant where it differs (it provides directional derivatives).
    plant: Option<Expect>,
    /// Where the call succeeds (or fails for its own reason, `in_allowed`): letters of
    /// [`Reach::letter`]. Elsewhere: fmi2Error, "`<name>`: not allowed in state `<state>`".
    allowed: &'static str,
    in_allowed: Expect,
    call: &'static str,
    run: fn(&Ctx<'_, '_>) -> u32,
}

const ALL: &str = "INSTE";

/// FMI 2.0.4 §4.2.4 (Co-Simulation), with the documented deviations of
/// `fmu-runtime/src/instance.rs` (`Func::allowed`): fmi2Terminate also in Instantiated and
/// InitializationMode; the FMU state functions also in Instantiated.
fn functions() -> Vec<Function> {
    fn f(
        name: &'static str,
        allowed: &'static str,
        in_allowed: Expect,
        call: &'static str,
        run: fn(&Ctx<'_, '_>) -> u32,
    ) -> Function {
        Function { name, plant: None, in_allowed, allowed, call, run }
    }
    let me = err("a function of fmi2ModelExchange only");
    vec![
        f("fmi2SetDebugLogging", ALL, ok(), "(c, 1, 1, {\"logEvents\"})", |x| {
            x.inst.set_debug_logging(true, &["logEvents"])
        }),
        f("fmi2SetupExperiment", "I", ok(), "(c, 0, 0, 0, 0, 0)", |x| x.inst.setup(None, 0.0, None)),
        f("fmi2EnterInitializationMode", "I", ok(), "(c)", |x| x.inst.enter_init()),
        f("fmi2ExitInitializationMode", "N", ok(), "(c)", |x| x.inst.exit_init()),
        f("fmi2Terminate", "INST", ok(), "(c)", |x| x.inst.terminate()),
        f("fmi2Reset", ALL, ok(), "(c)", |x| x.inst.reset()),
        f("fmi2GetReal", "NSTE", ok(), "(c, {output}, 1, v)", |x| x.inst.get_real(&[x.output()]).0),
        f("fmi2GetInteger", "NSTE", ok(), "(c, NULL, 0, NULL)", |x| x.inst.get_integer(&[]).0),
        f("fmi2GetBoolean", "NSTE", ok(), "(c, Boolean outputs, n, v)", |x| x.inst.get_boolean(&x.h.fut.out_bool).0),
        f("fmi2GetString", "NSTE", ok(), "(c, NULL, 0, NULL)", |x| x.inst.get_string(&[])),
        f("fmi2SetReal", "INS", ok(), "(c, {input}, 1, {0.01})", |x| x.inst.set_real(&[x.input()], &[0.01])),
        f("fmi2SetInteger", "INS", ok(), "(c, NULL, 0, NULL)", |x| x.inst.set_integer(&[], &[])),
        f("fmi2SetBoolean", "INS", ok(), "(c, NULL, 0, NULL)", |x| x.inst.set_boolean(&[], &[])),
        f("fmi2SetString", "INS", ok(), "(c, NULL, 0, NULL)", |x| x.inst.set_string(&[], &[])),
        f("fmi2GetFMUstate", ALL, ok(), "(c, &s), s = NULL", |x| {
            let mut s: FmuState = std::ptr::null_mut();
            // SAFETY: `c` is live; `s` is a valid out pointer.
            let st = unsafe { (x.api().get_fmu_state)(x.c(), &mut s) };
            x.h.drop_state(s);
            st
        }),
        f("fmi2SetFMUstate", ALL, ok(), "(c, s saved at t_K)", |x| unsafe {
            (x.api().set_fmu_state)(x.c(), x.h.saved)
        }),
        f("fmi2FreeFMUstate", ALL, ok(), "(c, &s), s a state", |x| {
            let mut s = x.h.temp_state();
            // SAFETY: `c` is live; `s` is a live state of this FMU.
            let st = unsafe { (x.api().free_fmu_state)(x.c(), &mut s) };
            x.h.drop_state(s);
            st
        }),
        f("fmi2SerializedFMUstateSize", ALL, ok(), "(c, s, &n)", |x| {
            let mut n = 0;
            // SAFETY: `c` is live; `saved` is a live state; `n` is writable.
            let st = unsafe { (x.api().serialized_fmu_state_size)(x.c(), x.h.saved, &mut n) };
            assert!(st != OK || n == x.n_bytes(), "size {n}");
            st
        }),
        f("fmi2SerializeFMUstate", ALL, ok(), "(c, s, buf, n)", |x| {
            let mut b = vec![0 as c_char; x.n_bytes()];
            // SAFETY: `c` is live; `saved` is a live state; `b` has `n` bytes.
            let st = unsafe { (x.api().serialize_fmu_state)(x.c(), x.h.saved, b.as_mut_ptr(), b.len()) };
            assert!(st != OK || b == x.h.bytes, "serialization differs");
            st
        }),
        f("fmi2DeSerializeFMUstate", ALL, ok(), "(c, bytes, n, &s), s = NULL", |x| deserialize(x, &x.h.bytes)),
        Function {
            plant: Some(ok()),
            ..f(
                "fmi2GetDirectionalDerivative",
                "NSTE",
                err("providesDirectionalDerivative is false"),
                "(c, {input}, 1, {output}, 1, dv, dz)",
                |x| {
                    let (u, z, dv, mut dz) = ([x.input()], [x.output()], [1.0], [0.0]);
                    // SAFETY: `c` is live; every array has one element.
                    unsafe {
                        (x.api().get_directional_derivative)(
                            x.c(),
                            z.as_ptr(),
                            1,
                            u.as_ptr(),
                            1,
                            dv.as_ptr(),
                            dz.as_mut_ptr(),
                        )
                    }
                },
            )
        },
        f(
            "fmi2SetRealInputDerivatives",
            "INS",
            err("canInterpolateInputs is false"),
            "(c, {input}, 1, {1}, {0})",
            |x| {
                let (vr, order, v) = ([x.input()], [1], [0.0]);
                // SAFETY: `c` is live; every array has one element.
                unsafe { (x.api().set_real_input_derivatives)(x.c(), vr.as_ptr(), 1, order.as_ptr(), v.as_ptr()) }
            },
        ),
        f(
            "fmi2GetRealOutputDerivatives",
            "STE",
            err("maxOutputDerivativeOrder is 0"),
            "(c, {output}, 1, {1}, v)",
            |x| {
                let (vr, order, mut v) = ([x.output()], [1], [0.0]);
                // SAFETY: `c` is live; every array has one element.
                unsafe { (x.api().get_real_output_derivatives)(x.c(), vr.as_ptr(), 1, order.as_ptr(), v.as_mut_ptr()) }
            },
        ),
        f("fmi2DoStep", "S", ok(), "(c, t_K, H, 1)", |x| x.inst.do_step(x.t(), x.step())),
        f("fmi2CancelStep", "", ok(), "(c)", |x| unsafe { (x.api().cancel_step)(x.c()) }),
        f(
            "fmi2GetStatus",
            "STE",
            discard("status kind fmi2DoStepStatus is not available"),
            "(c, fmi2DoStepStatus, &s)",
            |x| {
                let mut s = 0;
                // SAFETY: `c` is live; `s` is writable.
                unsafe { (x.api().get_status)(x.c(), 0, &mut s) }
            },
        ),
        f("fmi2GetRealStatus", "STE", ok(), "(c, fmi2LastSuccessfulTime, &t)", |x| x.inst.last_successful_time().0),
        f(
            "fmi2GetIntegerStatus",
            "STE",
            discard("status kind fmi2PendingStatus is not available"),
            "(c, fmi2PendingStatus, &i)",
            |x| {
                let mut i = 0;
                // SAFETY: `c` is live; `i` is writable.
                unsafe { (x.api().get_integer_status)(x.c(), 1, &mut i) }
            },
        ),
        f("fmi2GetBooleanStatus", "STE", ok(), "(c, fmi2Terminated, &b)", |x| {
            let mut b = 7;
            // SAFETY: `c` is live; `b` is writable.
            let st = unsafe { (x.api().get_boolean_status)(x.c(), 3, &mut b) };
            assert!(st != OK || b == 0, "fmi2Terminated = {b}");
            st
        }),
        f(
            "fmi2GetStringStatus",
            "STE",
            discard("status kind fmi2PendingStatus is not available"),
            "(c, fmi2PendingStatus, &s)",
            |x| {
                let mut s: *const c_char = std::ptr::null();
                // SAFETY: `c` is live; `s` is writable.
                unsafe { (x.api().get_string_status)(x.c(), 1, &mut s) }
            },
        ),
        f("fmi2EnterEventMode", ALL, me, "(c)", |x| unsafe { (x.api().enter_event_mode)(x.c()) }),
        f("fmi2NewDiscreteStates", ALL, me, "(c, &info)", |x| {
            let mut e = sys::fmi2EventInfo::default();
            // SAFETY: `c` is live; `e` is writable.
            unsafe { (x.api().new_discrete_states)(x.c(), &mut e) }
        }),
        f("fmi2EnterContinuousTimeMode", ALL, me, "(c)", |x| unsafe { (x.api().enter_continuous_time_mode)(x.c()) }),
        f("fmi2CompletedIntegratorStep", ALL, me, "(c, 1, &a, &b)", |x| {
            let (mut a, mut b) = (0, 0);
            // SAFETY: `c` is live; the out pointers are writable.
            unsafe { (x.api().completed_integrator_step)(x.c(), 1, &mut a, &mut b) }
        }),
        f("fmi2SetTime", ALL, me, "(c, 0.5)", |x| unsafe { (x.api().set_time)(x.c(), 0.5) }),
        f("fmi2SetContinuousStates", ALL, me, "(c, x, 17)", |x| {
            let v = [0.0; 17];
            // SAFETY: `c` is live; `v` has 17 elements.
            unsafe { (x.api().set_continuous_states)(x.c(), v.as_ptr(), 17) }
        }),
        f("fmi2GetDerivatives", ALL, me, "(c, dx, 17)", |x| {
            let mut v = [0.0; 17];
            // SAFETY: `c` is live; `v` has 17 elements.
            unsafe { (x.api().get_derivatives)(x.c(), v.as_mut_ptr(), 17) }
        }),
        f("fmi2GetEventIndicators", ALL, me, "(c, z, 0)", |x| {
            let mut v = [0.0; 1];
            // SAFETY: `c` is live.
            unsafe { (x.api().get_event_indicators)(x.c(), v.as_mut_ptr(), 0) }
        }),
        f("fmi2GetContinuousStates", ALL, me, "(c, x, 17)", |x| {
            let mut v = [0.0; 17];
            // SAFETY: `c` is live; `v` has 17 elements.
            unsafe { (x.api().get_continuous_states)(x.c(), v.as_mut_ptr(), 17) }
        }),
        f("fmi2GetNominalsOfContinuousStates", ALL, me, "(c, x, 17)", |x| {
            let mut v = [0.0; 17];
            // SAFETY: `c` is live; `v` has 17 elements.
            unsafe { (x.api().get_nominals_of_continuous_states)(x.c(), v.as_mut_ptr(), 17) }
        }),
    ]
}

// ---- running the table -------------------------------------------------------------------

/// Runs one call on a fresh instance in `state` with a custom check, then recovers.
fn sub_case(
    h: &Harness<'_>,
    other: &Harness<'_>,
    label: &str,
    state: Reach,
    call: impl FnOnce(&Ctx<'_, '_>) -> u32,
    check: impl FnOnce(u32, &[LogRecord], &Ctx<'_, '_>),
) {
    let name = format!("{}.{label}", h.fut.id);
    let inst = h.fut.side.fmu.instantiate(&name, false);
    bump(&h.tally.instances);
    reach(h.fut, &inst, state);
    let ctx = Ctx { h, other, inst: &inst, name: &name };
    let st = call(&ctx);
    let log = checked_log(&inst, &name);
    h.tally.records.set(h.tally.records.get() + log.len());
    bump(&h.tally.calls);
    if st == ERROR {
        bump(&h.tally.errors);
    }
    if st == WARNING {
        bump(&h.tally.warnings);
    }
    check(st, &log, &ctx);
    h.recover(&inst, &name);
}

fn run_case(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    bump(&h.tally.cases);
    match &case.run {
        Run::Call(f) => sub_case(h, other, case.id, case.state, *f, |st, log, _| {
            verify(&format!("{} [{}]", case.id, h.fut.id), st, log, case.expect.want, case.expect.log)
        }),
        Run::Instantiate(args) => run_instantiate(h, case, args(h, other)),
        Run::Custom(f) => f(h, other, case),
    }
}

fn run_instantiate(h: &Harness<'_>, case: &Case, args: InstArgs) {
    let fmu = &h.fut.side.fmu;
    let what = format!("{} [{}]", case.id, h.fut.id);
    let sink = LogSink::new();
    let mut callbacks = recording::callbacks(&sink);
    match args.callbacks {
        Callbacks::NoLogger => callbacks.logger = None,
        Callbacks::NoMemory => {
            callbacks.allocateMemory = None;
            callbacks.freeMemory = None;
        }
        Callbacks::Recording | Callbacks::Null => {}
    }
    let shown = match args.name.as_deref().map(CStr::to_str) {
        Some(Ok(n)) if !n.is_empty() => n.to_string(),
        _ => "?".to_string(),
    };
    let ia = InstantiateArgs {
        name: args.name.as_deref(),
        fmu_type: args.fmu_type,
        guid: args.guid.as_deref(),
        resource_location: args.uri.as_deref(),
        callbacks,
        null_callbacks: args.callbacks == Callbacks::Null,
        visible: args.visible,
        logging_on: 0,
    };
    let c = fmu.instantiate_with(&ia);
    bump(&h.tally.calls);
    bump(&h.tally.instances);
    let log = sink.take();
    h.tally.records.set(h.tally.records.get() + log.len());
    for r in &log {
        if let Some(p) = record_problem(r, &shown) {
            panic!("{what}: {p}");
        }
    }
    let text = case.expect.log;
    match case.expect.want {
        Want::Null => {
            assert!(c.is_null(), "{what}: fmi2Instantiate returned a component");
            bump(&h.tally.errors);
            if text.is_empty() {
                assert!(log.is_empty(), "{what}: {log:#?}");
            } else {
                assert!(
                    log.iter().any(|r| r.status == ERROR && r.text().contains(text)),
                    "{what}: no error {text:?}: {log:#?}"
                );
            }
        }
        Want::Component => {
            assert!(!c.is_null(), "{what}: fmi2Instantiate returned NULL: {log:#?}");
            if text.is_empty() {
                assert!(log.iter().all(|r| r.status == OK), "{what}: {log:#?}");
            } else {
                bump(&h.tally.warnings);
                let warnings: Vec<_> = log.iter().filter(|r| r.status >= WARNING).collect();
                assert!(
                    warnings.len() == 1 && warnings[0].status == WARNING && warnings[0].text().contains(text),
                    "{what}: expected one warning {text:?}: {log:#?}"
                );
            }
            let inst = RawInstance::adopt(fmu, c, sink);
            if args.callbacks == Callbacks::NoLogger {
                // Refused calls have nowhere to log: they must not crash.
                assert_eq!(inst.do_step(0.0, h.fut.h), ERROR, "{what}");
                assert_eq!(inst.reset(), OK, "{what}");
            }
            // The instance works: the reference run, to the bit.
            let rows = run_from(h.fut, &inst, 0, &what);
            assert!(rows == h.reference, "{what}: the run differs from the reference");
            bump(&h.tally.resets);
            let log = inst.free();
            for r in &log {
                if let Some(p) = record_problem(r, &shown) {
                    panic!("{what}: {p}");
                }
            }
        }
        other => unreachable!("{other:?}"),
    }
}

// ---- custom rows -------------------------------------------------------------------------

fn free_in_every_state(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    for state in STATES {
        let name = format!("{}.free-{}", h.fut.id, state.name());
        let inst = h.fut.side.fmu.instantiate(&name, true);
        bump(&h.tally.instances);
        reach(h.fut, &inst, state);
        let log = inst.free();
        bump(&h.tally.calls);
        for r in &log {
            if let Some(p) = record_problem(r, &name) {
                panic!("{name}: {p}");
            }
        }
        assert!(log.iter().all(|r| r.status == OK), "{name}: {log:#?}");
        assert!(log.iter().any(|r| r.text().contains(case.expect.log)), "{name}: {log:#?}");
    }
}

fn terminate_and_free_after_instantiate(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    let name = format!("{}.terminate-early", h.fut.id);
    let inst = h.fut.side.fmu.instantiate(&name, true);
    bump(&h.tally.instances);
    let _ = inst.take_log();
    let st = inst.terminate();
    let log = checked_log(&inst, &name);
    assert_eq!(st, OK, "{name}: {log:#?}");
    assert!(log.iter().any(|r| r.text().contains(case.expect.log)), "{name}: {log:#?}");
    let log = inst.free();
    bump(&h.tally.calls);
    bump(&h.tally.calls);
    assert!(log.iter().all(|r| r.status == OK && record_problem(r, &name).is_none()), "{name}: {log:#?}");
}

fn version_and_platform(h: &Harness<'_>, _other: &Harness<'_>, _case: &Case) {
    // SAFETY: both return static strings.
    unsafe {
        assert!(CStr::from_ptr((h.api().get_version)()) == c"2.0");
        assert!(CStr::from_ptr((h.api().get_types_platform)()) == c"default");
    }
    h.tally.calls.set(h.tally.calls.get() + 2);
}

fn null_component(h: &Harness<'_>, _other: &Harness<'_>, _case: &Case) {
    let api = h.api();
    let n: Comp = std::ptr::null_mut();
    let vr = [0u32];
    let mut v = [0.0f64; 17];
    let mut i = [0i32; 2];
    let mut s: [*const c_char; 1] = [std::ptr::null()];
    let mut state: FmuState = std::ptr::null_mut();
    let mut size = 0usize;
    let mut bytes = [0 as c_char; 8];
    let mut status = 0u32;
    let mut ev = sys::fmi2EventInfo::default();
    let (vp, ip) = (v.as_mut_ptr(), i.as_mut_ptr());
    // SAFETY: a NULL component must be refused before anything is dereferenced; the
    // other pointers are valid anyway.
    let statuses = unsafe {
        [
            ("fmi2SetDebugLogging", (api.set_debug_logging)(n, 1, 0, std::ptr::null())),
            ("fmi2SetupExperiment", (api.setup_experiment)(n, 0, 0.0, 0.0, 0, 0.0)),
            ("fmi2EnterInitializationMode", (api.enter_initialization_mode)(n)),
            ("fmi2ExitInitializationMode", (api.exit_initialization_mode)(n)),
            ("fmi2Terminate", (api.terminate)(n)),
            ("fmi2Reset", (api.reset)(n)),
            ("fmi2GetReal", (api.get_real)(n, vr.as_ptr(), 1, vp)),
            ("fmi2GetInteger", (api.get_integer)(n, vr.as_ptr(), 1, ip)),
            ("fmi2GetBoolean", (api.get_boolean)(n, vr.as_ptr(), 1, ip)),
            ("fmi2GetString", (api.get_string)(n, vr.as_ptr(), 1, s.as_mut_ptr())),
            ("fmi2SetReal", (api.set_real)(n, vr.as_ptr(), 1, vp)),
            ("fmi2SetInteger", (api.set_integer)(n, vr.as_ptr(), 1, ip)),
            ("fmi2SetBoolean", (api.set_boolean)(n, vr.as_ptr(), 1, ip)),
            ("fmi2SetString", (api.set_string)(n, vr.as_ptr(), 1, s.as_ptr())),
            ("fmi2GetFMUstate", (api.get_fmu_state)(n, &mut state)),
            ("fmi2SetFMUstate", (api.set_fmu_state)(n, h.saved)),
            ("fmi2FreeFMUstate", (api.free_fmu_state)(n, &mut state)),
            ("fmi2SerializedFMUstateSize", (api.serialized_fmu_state_size)(n, h.saved, &mut size)),
            ("fmi2SerializeFMUstate", (api.serialize_fmu_state)(n, h.saved, bytes.as_mut_ptr(), 8)),
            ("fmi2DeSerializeFMUstate", (api.deserialize_fmu_state)(n, h.bytes.as_ptr(), h.bytes.len(), &mut state)),
            (
                "fmi2GetDirectionalDerivative",
                (api.get_directional_derivative)(n, vr.as_ptr(), 1, vr.as_ptr(), 1, vp, vp),
            ),
            ("fmi2SetRealInputDerivatives", (api.set_real_input_derivatives)(n, vr.as_ptr(), 1, ip, vp)),
            ("fmi2GetRealOutputDerivatives", (api.get_real_output_derivatives)(n, vr.as_ptr(), 1, ip, vp)),
            ("fmi2DoStep", (api.do_step)(n, 0.0, 0.01, 1)),
            ("fmi2CancelStep", (api.cancel_step)(n)),
            ("fmi2GetStatus", (api.get_status)(n, 0, &mut status)),
            ("fmi2GetRealStatus", (api.get_real_status)(n, 2, vp)),
            ("fmi2GetIntegerStatus", (api.get_integer_status)(n, 1, ip)),
            ("fmi2GetBooleanStatus", (api.get_boolean_status)(n, 3, ip)),
            ("fmi2GetStringStatus", (api.get_string_status)(n, 1, s.as_mut_ptr())),
            ("fmi2EnterEventMode", (api.enter_event_mode)(n)),
            ("fmi2NewDiscreteStates", (api.new_discrete_states)(n, &mut ev)),
            ("fmi2EnterContinuousTimeMode", (api.enter_continuous_time_mode)(n)),
            ("fmi2CompletedIntegratorStep", (api.completed_integrator_step)(n, 1, ip, ip.add(1))),
            ("fmi2SetTime", (api.set_time)(n, 0.0)),
            ("fmi2SetContinuousStates", (api.set_continuous_states)(n, vp, 17)),
            ("fmi2GetDerivatives", (api.get_derivatives)(n, vp, 17)),
            ("fmi2GetEventIndicators", (api.get_event_indicators)(n, vp, 0)),
            ("fmi2GetContinuousStates", (api.get_continuous_states)(n, vp, 17)),
            ("fmi2GetNominalsOfContinuousStates", (api.get_nominals_of_continuous_states)(n, vp, 17)),
        ]
    };
    for (function, st) in statuses {
        assert_eq!(st, ERROR, "{} {function}(NULL, ...) returned {}", h.fut.id, status_name(st));
        bump(&h.tally.calls);
        bump(&h.tally.errors);
    }
    assert!(state.is_null(), "a state came back from a NULL component");
    // SAFETY: defined to do nothing.
    unsafe { (api.free_instance)(n) };
    bump(&h.tally.calls);
}

fn model_exchange_with_null_pointers(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    type MeCall = (&'static str, fn(&Ctx<'_, '_>) -> u32);
    // SAFETY (all): `c` is live; the FMU must refuse before it looks at any pointer.
    let calls: [MeCall; 7] = [
        ("fmi2NewDiscreteStates", |x| unsafe { (x.api().new_discrete_states)(x.c(), std::ptr::null_mut()) }),
        ("fmi2CompletedIntegratorStep", |x| unsafe {
            (x.api().completed_integrator_step)(x.c(), 1, std::ptr::null_mut(), std::ptr::null_mut())
        }),
        ("fmi2SetContinuousStates", |x| unsafe { (x.api().set_continuous_states)(x.c(), std::ptr::null(), 17) }),
        ("fmi2GetDerivatives", |x| unsafe { (x.api().get_derivatives)(x.c(), std::ptr::null_mut(), 17) }),
        ("fmi2GetEventIndicators", |x| unsafe { (x.api().get_event_indicators)(x.c(), std::ptr::null_mut(), 17) }),
        ("fmi2GetContinuousStates", |x| unsafe { (x.api().get_continuous_states)(x.c(), std::ptr::null_mut(), 17) }),
        ("fmi2GetNominalsOfContinuousStates", |x| unsafe {
            (x.api().get_nominals_of_continuous_states)(x.c(), std::ptr::null_mut(), 17)
        }),
    ];
    for (function, call) in calls {
        let text = fill(case.expect.log, &[("function", function.to_string())]);
        sub_case(h, other, &format!("{}-{function}", case.id), case.state, call, |st, log, _| {
            verify(&format!("{function} [{}]", h.fut.id), st, log, Want::Error, &text)
        });
    }
}

/// A row whose refusal text differs between the FMUs: the controller declares no
/// directional derivatives, the plant does and checks the arguments.
fn directional_row(h: &Harness<'_>, other: &Harness<'_>, case: &Case, plant_text: &str, call: fn(&Ctx<'_, '_>) -> u32) {
    let text = if h.fut.id == "plant" {
        plant_text
    } else {
        "fmi2GetDirectionalDerivative: providesDirectionalDerivative is false"
    };
    sub_case(h, other, case.id, case.state, call, |st, log, _| {
        verify(&format!("{} [{}]", case.id, h.fut.id), st, log, Want::Error, text)
    });
}

fn count_isize_directional(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let text = "fmi2GetDirectionalDerivative: argument vUnknown_ref has length 9223372036854775807, but";
    directional_row(h, other, case, text, |x| {
        let (vr, dv, mut dz) = ([x.input()], [1.0], [0.0]);
        let n = usize::MAX / 2;
        // SAFETY: `c` is live; the FMU refuses the lengths before it reads any array.
        unsafe {
            (x.api().get_directional_derivative)(x.c(), vr.as_ptr(), n, vr.as_ptr(), n, dv.as_ptr(), dz.as_mut_ptr())
        }
    });
}

fn null_directional(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let text = "fmi2GetDirectionalDerivative: argument vUnknown_ref is NULL";
    directional_row(h, other, case, text, |x| {
        // SAFETY: `c` is live; the FMU refuses the NULL arrays before it reads them.
        unsafe {
            (x.api().get_directional_derivative)(
                x.c(),
                std::ptr::null(),
                1,
                std::ptr::null(),
                1,
                std::ptr::null(),
                std::ptr::null_mut(),
            )
        }
    });
}

/// `fmuType = fmi2ModelExchange`: the controller refuses (NULL, with the reason); the
/// plant returns a component that initializes through the event iteration and computes the
/// same derivatives as a second instance, to the bit. The Model Exchange misuse itself is
/// the row `me-misuse`.
fn instantiate_model_exchange(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    if h.fut.id != "plant" {
        let refused = Expect { want: Want::Null, log: case.expect.log };
        let row = c(case.id, case.family, case.state, case.call, refused, Run::Custom(instantiate_model_exchange));
        run_instantiate(h, &row, InstArgs { fmu_type: raw::MODEL_EXCHANGE, ..good_args(h, "inst") });
        return;
    }
    let fmu = &h.fut.side.fmu;
    let what = format!("{} [{}]", case.id, h.fut.id);
    bump(&h.tally.calls);
    bump(&h.tally.instances);
    let derivatives = |name: &str| {
        let inst = fmu.instantiate_me(name, false);
        inst.initialize_me(None);
        let mut dx = vec![f64::NAN; h.fut.side.md.derivatives.len()];
        assert_eq!(inst.get_derivatives(&mut dx), OK, "{what}: {:#?}", inst.take_log());
        assert!(inst.take_log().iter().all(|r| r.status == OK), "{what}");
        dx.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(derivatives("me1"), derivatives("me2"), "{what}");
}

/// The row `me-misuse`: each misuse on a fresh Model Exchange instance of the plant in
/// Continuous-Time Mode at a moving state, checked for fmi2Error and its reason; then
/// fmi2Reset and a new initialization must give the first derivatives of a fresh instance,
/// to the bit.
fn model_exchange_misuse(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    if h.fut.id != "plant" {
        return;
    }
    let fmu = &h.fut.side.fmu;
    let md = &h.fut.side.md;
    let nx = md.derivatives.len();
    let nz = md.number_of_event_indicators;
    let first = |inst: &RawInstance<'_>| {
        let mut dx = vec![f64::NAN; nx];
        assert_eq!(inst.get_derivatives(&mut dx), OK, "{:#?}", inst.take_log());
        dx.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    };
    let fresh = fmu.instantiate_me("plant.me-reference", false);
    fresh.initialize_me(None);
    let reference = first(&fresh);
    let (tunable, input) = (md.vr("c_sig[1]"), md.vr("delta_dot_cmd[1]"));
    let (state, der) = (md.at(md.states()[3]).vr, md.at(md.derivatives[3].index).vr);
    type MeMisuse = (&'static str, &'static str, Box<dyn Fn(&RawInstance<'_>) -> u32>);
    let mut rows: Vec<MeMisuse> = Vec::new();
    for n in [0, nx - 1, nx + 1] {
        rows.push((
            "fmi2GetDerivatives, wrong nx",
            "is not the number of continuous states (17",
            Box::new(move |i| i.get_derivatives(&mut vec![0.0; n])),
        ));
        rows.push((
            "fmi2GetContinuousStates, wrong nx",
            "is not the number of continuous states (17",
            Box::new(move |i| i.get_continuous_states(&mut vec![0.0; n])),
        ));
        rows.push((
            "fmi2GetNominalsOfContinuousStates, wrong nx",
            "is not the number of continuous states (17",
            Box::new(move |i| i.get_nominals_of_continuous_states(&mut vec![0.0; n])),
        ));
        rows.push((
            "fmi2SetContinuousStates, wrong nx",
            "is not the number of continuous states (17",
            Box::new(move |i| i.set_continuous_states(&vec![0.0; n])),
        ));
    }
    for n in [0, nz - 1, nz + 1] {
        rows.push((
            "fmi2GetEventIndicators, wrong ni",
            "is not the number of event indicators (3",
            Box::new(move |i| i.get_event_indicators(&mut vec![0.0; n])),
        ));
    }
    // SAFETY (all NULL rows): `c` is live; the FMU refuses NULL before it reads or writes.
    rows.push((
        "fmi2GetDerivatives(c, NULL, 17)",
        "argument derivatives is NULL although its length is 17",
        Box::new(move |i| unsafe { (i.fmu.api.get_derivatives)(i.c, std::ptr::null_mut(), nx) }),
    ));
    rows.push((
        "fmi2GetEventIndicators(c, NULL, 3)",
        "argument eventIndicators is NULL although its length is 3",
        Box::new(move |i| unsafe { (i.fmu.api.get_event_indicators)(i.c, std::ptr::null_mut(), nz) }),
    ));
    rows.push((
        "fmi2GetContinuousStates(c, NULL, 17)",
        "argument x is NULL although its length is 17",
        Box::new(move |i| unsafe { (i.fmu.api.get_continuous_states)(i.c, std::ptr::null_mut(), nx) }),
    ));
    rows.push((
        "fmi2GetNominalsOfContinuousStates(c, NULL, 17)",
        "argument x_nominal is NULL although its length is 17",
        Box::new(move |i| unsafe { (i.fmu.api.get_nominals_of_continuous_states)(i.c, std::ptr::null_mut(), nx) }),
    ));
    rows.push((
        "fmi2SetContinuousStates(c, NULL, 17)",
        "argument x is NULL although its length is 17",
        Box::new(move |i| unsafe { (i.fmu.api.set_continuous_states)(i.c, std::ptr::null(), nx) }),
    ));
    rows.push((
        "fmi2CompletedIntegratorStep(c, 1, NULL, NULL)",
        "argument enterEventMode is NULL",
        Box::new(|i| unsafe {
            (i.fmu.api.completed_integrator_step)(i.c, 1, std::ptr::null_mut(), std::ptr::null_mut())
        }),
    ));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        rows.push((
            "fmi2SetContinuousStates, a non-finite state",
            "is not finite",
            Box::new(move |i| {
                let mut x = vec![0.0; nx];
                assert_eq!(i.get_continuous_states(&mut x), OK);
                x[10] = bad;
                i.set_continuous_states(&x)
            }),
        ));
        rows.push(("fmi2SetTime, a non-finite time", "is not finite", Box::new(move |i| i.set_time(bad))));
        rows.push((
            "fmi2SetReal, a non-finite input",
            "is not finite",
            Box::new(move |i| i.set_real(&[input], &[bad])),
        ));
    }
    rows.push((
        "fmi2SetReal of a tunable parameter",
        "cannot be set in state ContinuousTimeMode",
        Box::new(move |i| i.set_real(&[tunable], &[0.1])),
    ));
    rows.push((
        "fmi2NewDiscreteStates",
        "not allowed in state ContinuousTimeMode",
        Box::new(|i| i.new_discrete_states().0),
    ));
    rows.push((
        "fmi2EnterContinuousTimeMode",
        "not allowed in state ContinuousTimeMode",
        Box::new(|i| i.enter_continuous_time_mode()),
    ));
    rows.push(("fmi2DoStep", "a function of fmi2CoSimulation only", Box::new(|i| i.do_step(0.0, 0.01))));
    rows.push(("fmi2GetRealStatus", "a function of fmi2CoSimulation only", Box::new(|i| i.last_successful_time().0)));
    rows.push((
        "fmi2CancelStep",
        "a function of fmi2CoSimulation only",
        Box::new(|i| unsafe { (i.fmu.api.cancel_step)(i.c) }),
    ));
    rows.push((
        "fmi2GetDirectionalDerivative, a parameter as Known",
        "the Knowns are inputs and continuous states",
        Box::new(move |i| i.get_directional_derivative(&[der], &[tunable], &[1.0], &mut [0.0])),
    ));
    rows.push((
        "fmi2GetDirectionalDerivative, an input as Unknown",
        "not an output or a state derivative",
        Box::new(move |i| i.get_directional_derivative(&[input], &[state], &[1.0], &mut [0.0])),
    ));
    rows.push((
        "fmi2GetDirectionalDerivative, a non-finite seed",
        "dvKnown[0] = NaN is not finite",
        Box::new(move |i| i.get_directional_derivative(&[der], &[state], &[f64::NAN], &mut [0.0])),
    ));
    for (k, (what, text, call)) in rows.iter().enumerate() {
        let inst = fmu.instantiate_me(&format!("plant.me-misuse-{k}"), false);
        inst.initialize_me(None);
        // Move off the initial state first, so that a refused call must keep a moving one.
        assert_eq!(inst.set_real(&[input], &[0.1]), OK);
        assert_eq!(inst.set_time(0.25), OK);
        inst.take_log();
        let st = call(&inst);
        bump(&h.tally.calls);
        let log = inst.take_log();
        h.tally.records.set(h.tally.records.get() + log.len());
        for r in &log {
            if let Some(p) = record_problem(r, &format!("plant.me-misuse-{k}")) {
                panic!("{} {what}: {p}", case.id);
            }
        }
        verify(&format!("{} {what} [plant]", case.id), st, &log, Want::Error, text);
        bump(&h.tally.errors);
        assert_eq!(inst.reset(), OK, "{what}");
        inst.initialize_me(None);
        assert_eq!(first(&inst), reference, "{} {what}: after fmi2Reset the derivatives differ", case.id);
        bump(&h.tally.resets);
        bump(&h.tally.instances);
    }
}

fn unknown_vrs(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    type VrCall = (&'static str, fn(&RawInstance<'_>, u32) -> u32);
    let numeric: [VrCall; 6] = [
        ("fmi2GetReal", |i, vr| i.get_real(&[vr]).0),
        ("fmi2SetReal", |i, vr| i.set_real(&[vr], &[0.0])),
        ("fmi2GetInteger", |i, vr| i.get_integer(&[vr]).0),
        ("fmi2SetInteger", |i, vr| i.set_integer(&[vr], &[0])),
        ("fmi2GetBoolean", |i, vr| i.get_boolean(&[vr]).0),
        ("fmi2SetBoolean", |i, vr| i.set_boolean(&[vr], &[1])),
    ];
    let string: [VrCall; 2] =
        [("fmi2GetString", |i, vr| i.get_string(&[vr])), ("fmi2SetString", |i, vr| i.set_string(&[vr], &[c"x"]))];
    let calls: &[VrCall] = if case.id == "vr-unknown-string" { &string } else { &numeric };
    let u = h.fut.side.md.unknown_vr();
    for vr in [u, u + 1000, u32::MAX] {
        for &(function, call) in calls {
            let text = fill(case.expect.log, &[("function", function.into()), ("vr", vr.to_string())]);
            sub_case(
                h,
                other,
                &format!("{}-{function}-{vr}", case.id),
                case.state,
                |x| call(x.inst, vr),
                |st, log, _| verify(&format!("{function}(vr {vr}) [{}]", h.fut.id), st, log, Want::Error, &text),
            );
        }
    }
}

fn type_name(t: Type) -> &'static str {
    match t {
        Type::Real => "Real",
        Type::Integer => "Integer",
        Type::Boolean => "Boolean",
        Type::String => "String",
        Type::Enumeration => "Enumeration",
    }
}

fn each_non_real_through_real(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    for v in h.fut.side.md.vars.iter().filter(|v| v.ty != Type::Real) {
        let text = fill(case.expect.log, &[("type", type_name(v.ty).into()), ("name", v.name.clone())]);
        let vr = v.vr;
        for (function, set) in [("fmi2GetReal", false), ("fmi2SetReal", true)] {
            sub_case(
                h,
                other,
                &format!("{}-{}-{function}", case.id, v.name),
                case.state,
                |x| if set { x.inst.set_real(&[vr], &[1.0]) } else { x.inst.get_real(&[vr]).0 },
                |st, log, _| verify(&format!("{function}({}) [{}]", v.name, h.fut.id), st, log, Want::Error, &text),
            );
        }
    }
}

/// Sets `v` to `x` with the setter of its type.
fn set_var(inst: &RawInstance<'_>, v: &Var, x: f64) -> (u32, &'static str) {
    match v.ty {
        Type::Boolean => (inst.set_boolean(&[v.vr], &[i32::from(x != 0.0)]), "fmi2SetBoolean"),
        Type::Integer => (inst.set_integer(&[v.vr], &[x as i32]), "fmi2SetInteger"),
        _ => (inst.set_real(&[v.vr], &[x]), "fmi2SetReal"),
    }
}

fn var_pairs(v: &Var) -> Vec<(&'static str, String)> {
    vec![
        ("name", v.name.clone()),
        ("variability", v.variability.clone()),
        ("causality", v.causality.clone()),
        ("min", v.min.map_or("-".into(), |m| m.to_string())),
        ("max", v.max.map_or("-".into(), |m| m.to_string())),
    ]
}

fn each_computed_set(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    for v in h.fut.side.md.vars.iter().filter(|v| v.is_computed()) {
        let text = fill(case.expect.log, &var_pairs(v));
        for state in [Reach::I, Reach::N, Reach::S] {
            sub_case(
                h,
                other,
                &format!("{}-{}-{}", case.id, v.name, state.letter()),
                state,
                |x| set_var(x.inst, v, 1.0).0,
                |st, log, _| {
                    verify(&format!("set {} in {state:?} [{}]", v.name, h.fut.id), st, log, Want::Error, &text)
                },
            );
        }
    }
}

fn each_constant_set(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    for v in h.fut.side.md.vars.iter().filter(|v| v.is_constant()) {
        let text = fill(case.expect.log, &var_pairs(v));
        for state in [Reach::I, Reach::S] {
            sub_case(
                h,
                other,
                &format!("{}-{}-{}", case.id, v.name, state.letter()),
                state,
                |x| set_var(x.inst, v, v.start.unwrap_or(0.0)).0,
                |st, log, _| verify(&format!("set constant {} [{}]", v.name, h.fut.id), st, log, Want::Error, &text),
            );
        }
    }
}

fn each_fixed_after_init(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let fixed: Vec<&Var> = h.fut.side.md.vars.iter().filter(|v| v.is_parameter() && v.is_fixed()).collect();
    assert!(!fixed.is_empty(), "{}: no fixed parameter", h.fut.id);
    for v in fixed {
        let start = v.start.expect("a parameter has a start value");
        let function = Cell::new("");
        sub_case(
            h,
            other,
            &format!("{}-{}", case.id, v.name),
            case.state,
            |x| {
                let (st, f) = set_var(x.inst, v, start);
                function.set(f);
                st
            },
            |st, log, _| {
                let mut pairs = var_pairs(v);
                pairs.push(("function", function.get().to_string()));
                let text = fill(case.expect.log, &pairs);
                verify(&format!("set {} [{}]", v.name, h.fut.id), st, log, case.expect.want, &text)
            },
        );
    }
}

fn each_tunable_in_step(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    for v in h.fut.side.md.vars.iter().filter(|v| v.is_input() || (v.is_parameter() && v.is_tunable())) {
        let start = v.start.unwrap_or(0.0);
        sub_case(
            h,
            other,
            &format!("{}-{}", case.id, v.name),
            case.state,
            |x| set_var(x.inst, v, start).0,
            |st, log, _| verify(&format!("set {} [{}]", v.name, h.fut.id), st, log, Want::Ok, ""),
        );
    }
}

/// The Real parameters and inputs a value row applies to in its state.
fn settable_reals<'m>(h: &'m Harness<'_>, state: Reach) -> Vec<&'m Var> {
    h.fut
        .side
        .md
        .vars
        .iter()
        .filter(|v| v.ty == Type::Real)
        .filter(|v| match state {
            Reach::I => v.is_input() || v.is_parameter(),
            _ => v.is_input() || (v.is_parameter() && v.is_tunable()),
        })
        .collect()
}

fn each_nonfinite(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let vars = settable_reals(h, case.state);
    assert!(vars.len() > 10, "{}: only {} variables", h.fut.id, vars.len());
    for v in vars {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut pairs = var_pairs(v);
            pairs.push(("value", x.to_string()));
            let text = fill(case.expect.log, &pairs);
            sub_case(
                h,
                other,
                &format!("{}-{}-{x:e}", case.id, v.name),
                case.state,
                |c| {
                    // (Getters are refused in Instantiated: only compare where they work.)
                    let before = if case.state == Reach::I { Vec::new() } else { c.inst.get_real(&c.h.fut.out_real).1 };
                    let st = c.inst.set_real(&[v.vr], &[x]);
                    if case.state != Reach::I {
                        // A refused value changes nothing.
                        let after = c.inst.get_real(&c.h.fut.out_real).1;
                        let same = before.iter().zip(&after).all(|(a, b)| a.to_bits() == b.to_bits());
                        assert!(same, "{} = {x} changed the outputs", v.name);
                    }
                    st
                },
                |st, log, _| verify(&format!("{} = {x} [{}]", v.name, h.fut.id), st, log, Want::Error, &text),
            );
        }
    }
}

/// Accepted absurd values: runs on and classifies what happens. Every call must return
/// fmi2OK (outputs finite) or fmi2Error with an error record naming the function.
fn each_huge(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    for v in settable_reals(h, case.state) {
        for x in [1e300, -1e300] {
            let out_of_range = v.max.is_some_and(|m| x > m) || v.min.is_some_and(|m| x < m);
            let outcome = RefCell::new(String::new());
            sub_case(
                h,
                other,
                &format!("{}-{}-{x:e}", case.id, v.name),
                case.state,
                |c| {
                    // The outputs before the value is set (in Instantiated there are none).
                    let before = if case.state == Reach::I { Vec::new() } else { c.inst.get_real(&c.h.fut.out_real).1 };
                    let st = c.inst.set_real(&[v.vr], &[x]);
                    if st != OK || out_of_range {
                        return st;
                    }
                    let log = checked_log(c.inst, c.name);
                    assert!(log.iter().all(|r| r.status == OK), "{log:#?}");
                    *outcome.borrow_mut() = continue_after(c, case.state, &before);
                    OK
                },
                |st, log, _| {
                    let what = format!("{} = {x} [{}]", v.name, h.fut.id);
                    if out_of_range {
                        let bound = if x > 0.0 {
                            format!("{} = {x} is above its max = {}", v.name, v.max.unwrap())
                        } else {
                            format!("{} = {x} is below its min = {}", v.name, v.min.unwrap())
                        };
                        verify(&what, st, log, Want::Error, &bound);
                        *outcome.borrow_mut() = "refused by fmi2SetReal (outside [min, max])".into();
                    } else {
                        assert_eq!(st, OK, "{what}: {log:#?}");
                    }
                },
            );
            h.outcomes.borrow_mut().entry(outcome.into_inner()).or_default().push(format!("{}={x:e}", v.name));
        }
    }
}

/// After an accepted absurd value: initialization (from Instantiated) and steps to
/// `t_K`, or reading the outputs and one step (from StepComplete, where `before` are the
/// outputs before the value was set). Returns the outcome. A refused call must leave the
/// outputs as they were.
fn continue_after(c: &Ctx<'_, '_>, state: Reach, before: &[f64]) -> String {
    let (fut, inst, name) = (c.h.fut, c.inst, c.name);
    let refused = |st: u32, function: &str| -> Option<String> {
        let log = checked_log(inst, name);
        if st == OK {
            assert!(log.iter().all(|r| r.status == OK), "{name}: {function} fmi2OK but {log:#?}");
            return None;
        }
        assert_eq!(st, ERROR, "{name}: {function} returned {}: {log:#?}", status_name(st));
        let reason = log
            .iter()
            .find(|r| r.status == ERROR && r.text().starts_with(function))
            .unwrap_or_else(|| panic!("{name}: {function} refused without naming itself: {log:#?}"));
        bump(&c.h.tally.errors);
        Some(format!("refused by {function}: {}", classify(&reason.text()[function.len() + 2..])))
    };
    // Outputs are computed at the first read after a step or a set: that read is the call
    // that refuses a non-finite output, and the values keep the last good outputs (`last_good`).
    let read_outputs = |last_good: Option<&[f64]>| -> Option<String> {
        let (st, y) = inst.get_real(&fut.out_real);
        if let Some(o) = refused(st, "fmi2GetReal") {
            if let Some(last_good) = last_good {
                let (_, after) = inst.get_real(&fut.out_real);
                let same = last_good.iter().zip(&after).all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(same, "{name}: a refused read changed the outputs of the last successful read");
            }
            return Some(o);
        }
        assert!(y.iter().all(|v| v.is_finite()), "{name}: fmi2OK with non-finite outputs");
        None
    };
    if state == Reach::I {
        expect_ok(inst.setup(None, 0.0, None), inst, "setup");
        expect_ok(inst.enter_init(), inst, "enter");
        let (vrs, vals): (Vec<u32>, Vec<f64>) = fut.inputs[0].iter().copied().unzip();
        let st = inst.set_real(&vrs, &vals);
        if let Some(o) = refused(st, "fmi2SetReal") {
            return o;
        }
        let st = inst.exit_init();
        if let Some(o) = refused(st, "fmi2ExitInitializationMode") {
            return o;
        }
        if let Some(o) = read_outputs(None) {
            return o;
        }
        for i in 0..K {
            let before = inst.get_real(&fut.out_real).1;
            let st = inst.do_step(fut.t(i), fut.h);
            if let Some(o) = refused(st, "fmi2DoStep") {
                let after = inst.get_real(&fut.out_real).1;
                assert!(
                    before.iter().zip(&after).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{name}: refused step moved"
                );
                return o;
            }
            if let Some(o) = read_outputs(Some(&before)) {
                return o;
            }
        }
    } else {
        let unchanged = |last_good: &[f64]| {
            let (st, after) = inst.get_real(&fut.out_real);
            assert_eq!(st, OK, "{name}: fmi2GetReal in the Error state");
            let same = last_good.iter().zip(&after).all(|(a, b)| a.to_bits() == b.to_bits());
            assert!(same, "{name}: a refused call changed the outputs of the last successful call");
        };
        // Outputs are recomputed on demand after a parameter or input changed: reading
        // them may be the call that finds them non-finite.
        let (st, now) = inst.get_real(&fut.out_real);
        if let Some(o) = refused(st, "fmi2GetReal") {
            unchanged(before);
            return o;
        }
        let st = inst.do_step(fut.t(K), fut.h);
        if let Some(o) = refused(st, "fmi2DoStep") {
            unchanged(&now);
            return o;
        }
        if let Some(o) = read_outputs(Some(&now)) {
            return o;
        }
    }
    "accepted; every later call fmi2OK with finite outputs".into()
}

/// A refusal reason without the numbers in it, to group the outcomes of the absurd values.
fn classify(msg: &str) -> String {
    if let Some(rest) = msg.strip_prefix("invalid controller parameters: ") {
        format!("invalid controller parameters ({})", rest.split(" (t =").next().unwrap_or(rest))
    } else if msg.contains("became") {
        "a state became non-finite in the step (rolled back)".into()
    } else if msg.contains("is not finite at t") {
        "an output is not finite (the read is refused, the last good outputs kept)".into()
    } else if msg.contains("internal steps") {
        "too many internal steps".into()
    } else if let Some(rest) = msg.strip_prefix("cannot initialize at t = 0: ") {
        format!("cannot initialize ({})", rest.split([' ', '=']).take(4).collect::<Vec<_>>().join(" "))
    } else {
        msg.chars().take(70).collect()
    }
}

fn each_boolean(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    for v in h.fut.side.md.vars.iter().filter(|v| v.ty == Type::Boolean && v.is_parameter()) {
        for x in [2, -1] {
            sub_case(
                h,
                other,
                &format!("{}-{}-{x}", case.id, v.name),
                case.state,
                |c| {
                    let st = c.inst.set_boolean(&[v.vr], &[x]);
                    // Read back in Initialization Mode (getters are refused in Instantiated).
                    expect_ok(c.inst.setup(None, 0.0, None), c.inst, "setup");
                    expect_ok(c.inst.enter_init(), c.inst, "enter");
                    let (st2, got) = c.inst.get_boolean(&[v.vr]);
                    assert_eq!(got, vec![1], "{} = {x} reads back as {got:?}", v.name);
                    st.max(st2)
                },
                |st, log, _| verify(&format!("{} = {x} [{}]", v.name, h.fut.id), st, log, Want::Ok, ""),
            );
        }
    }
}

fn bad_step_sizes(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let hh = h.fut.h;
    for step in [0.0, -0.0, -hh, -5e-324, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let text = fill(case.expect.log, &[("h", step.to_string())]);
        sub_case(
            h,
            other,
            &format!("{}-{step:e}", case.id),
            case.state,
            |x| {
                let before = x.inst.get_real(&x.h.fut.out_real).1;
                let st = x.inst.do_step(x.t(), step);
                let after = x.inst.get_real(&x.h.fut.out_real).1;
                assert!(before.iter().zip(&after).all(|(a, b)| a.to_bits() == b.to_bits()), "h = {step} moved");
                assert_eq!(x.inst.last_successful_time().1, x.t(), "LastSuccessfulTime moved");
                st
            },
            |st, log, _| verify(&format!("h = {step} [{}]", h.fut.id), st, log, Want::Error, &text),
        );
    }
}

fn bad_communication_points(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let (hh, tk) = (h.fut.h, h.fut.t(K));
    for t in [tk - hh, tk + hh, 0.0, tk * (1.0 + 1e-6), f64::NAN, f64::INFINITY, 1e300] {
        let text = fill(case.expect.log, &[("t", t.to_string())]);
        sub_case(
            h,
            other,
            &format!("{}-{t:e}", case.id),
            case.state,
            |x| x.inst.do_step(t, hh),
            |st, log, _| verify(&format!("t = {t} [{}]", h.fut.id), st, log, Want::Error, &text),
        );
    }
}

fn past_stop_time(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let hh = h.fut.h;
    let stop = 2.0 * hh;
    let text = fill(case.expect.log, &[("t", (stop + hh).to_string()), ("stop", stop.to_string())]);
    sub_case(
        h,
        other,
        case.id,
        Reach::I,
        |x| {
            expect_ok(x.inst.setup(None, 0.0, Some(stop)), x.inst, "setup");
            expect_ok(x.inst.enter_init(), x.inst, "enter");
            expect_ok(x.inst.exit_init(), x.inst, "exit");
            expect_ok(x.inst.do_step(0.0, hh), x.inst, "step 1");
            expect_ok(x.inst.do_step(hh, hh), x.inst, "step 2");
            let _ = x.inst.take_log();
            x.inst.do_step(stop, hh)
        },
        |st, log, _| verify(&format!("past stopTime [{}]", h.fut.id), st, log, Want::Error, &text),
    );
}

/// The five status queries, by C name: `(c, kind)` with a writable out argument that a
/// refused or discarded query must leave untouched (checked: `true` when it was).
type StatusQuery = (&'static str, fn(&Ctx<'_, '_>, u32) -> (u32, bool));

fn status_queries() -> [StatusQuery; 5] {
    // SAFETY (all): `c` is live; the out pointers are writable.
    [
        ("fmi2GetStatus", |x, k| {
            let mut v = 77u32;
            (unsafe { (x.api().get_status)(x.c(), k, &mut v) }, v == 77)
        }),
        ("fmi2GetRealStatus", |x, k| {
            let mut v = -7.5;
            (unsafe { (x.api().get_real_status)(x.c(), k, &mut v) }, v == -7.5)
        }),
        ("fmi2GetIntegerStatus", |x, k| {
            let mut v = 77;
            (unsafe { (x.api().get_integer_status)(x.c(), k, &mut v) }, v == 77)
        }),
        ("fmi2GetBooleanStatus", |x, k| {
            let mut v = 77;
            (unsafe { (x.api().get_boolean_status)(x.c(), k, &mut v) }, v == 77)
        }),
        ("fmi2GetStringStatus", |x, k| {
            let mut v: *const c_char = c"untouched".as_ptr();
            let before = v;
            (unsafe { (x.api().get_string_status)(x.c(), k, &mut v) }, v == before)
        }),
    ]
}

/// The kinds `function` cannot give: all but fmi2LastSuccessfulTime of fmi2GetRealStatus
/// and fmi2Terminated of fmi2GetBooleanStatus, and two values that are no fmi2StatusKind.
fn unavailable_kinds(function: &str) -> Vec<u32> {
    [0, 1, 2, 3, 4, u32::MAX]
        .into_iter()
        .filter(|&k| !(function == "fmi2GetRealStatus" && k == 2 || function == "fmi2GetBooleanStatus" && k == 3))
        .collect()
}

/// How the FMU names a kind in its message.
fn kind_name(k: u32) -> String {
    match k {
        0 => "fmi2DoStepStatus".into(),
        1 => "fmi2PendingStatus".into(),
        2 => "fmi2LastSuccessfulTime".into(),
        3 => "fmi2Terminated".into(),
        k if (k as i32) < 0 => format!("{k} ({} as a signed C int)", k as i32),
        k => k.to_string(),
    }
}

fn status_kinds(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let functions: &[&str] = match case.id {
        "status-real-kinds" => &["fmi2GetRealStatus"],
        "status-boolean-kinds" => &["fmi2GetBooleanStatus"],
        _ => &["fmi2GetStatus", "fmi2GetIntegerStatus", "fmi2GetStringStatus"],
    };
    for (function, query) in status_queries().into_iter().filter(|(f, _)| functions.contains(f)) {
        for k in unavailable_kinds(function) {
            let text = fill(case.expect.log, &[("function", function.into()), ("kind", kind_name(k))]);
            for state in [Reach::S, Reach::T, Reach::E] {
                sub_case(
                    h,
                    other,
                    &format!("{}-{function}-{k}-{}", case.id, state.letter()),
                    state,
                    |x| {
                        let (st, untouched) = query(x, k);
                        assert!(untouched, "{function}({k}) wrote its out argument");
                        st
                    },
                    |st, log, x| {
                        let what = format!("{function}({k}) in {} [{}]", state.name(), h.fut.id);
                        verify(&what, st, log, Want::Discard, &text);
                        assert_stays_in(x, state, &what);
                    },
                );
            }
        }
    }
}

/// After a call that must not change the state: a probe that only `state` answers as it
/// does (StepComplete: fmi2GetRealStatus gives `t_K` and a step is accepted, later undone by
/// the recovery; Terminated: fmi2Terminate is accepted but fmi2DoStep is refused as not
/// allowed in Terminated; Error: fmi2DoStep is refused as not allowed in Error).
fn assert_stays_in(x: &Ctx<'_, '_>, state: Reach, what: &str) {
    let step = x.inst.do_step(x.t(), x.step());
    let log = checked_log(x.inst, x.name);
    match state {
        Reach::S => {
            assert_eq!(step, OK, "{what}: fmi2DoStep afterwards: {log:#?}");
        }
        Reach::T | Reach::E => {
            assert_eq!(step, ERROR, "{what}: fmi2DoStep afterwards");
            let text = format!("fmi2DoStep: not allowed in state {}", state.name());
            assert!(log.iter().any(|r| r.text().contains(&text)), "{what}: left {}: {log:#?}", state.name());
        }
        _ => unreachable!("{state:?}"),
    }
}

/// Regression: a status query the FMU cannot answer used to return fmi2Error and move the
/// instance to the Error state. Now fmi2Discard, and the run goes on as if the query had not
/// been made: from StepComplete at `t_K`, with no restore, the rest of the reference run.
fn status_query_of_unavailable_kind_is_discard_and_instance_steps_on(
    h: &Harness<'_>,
    other: &Harness<'_>,
    case: &Case,
) {
    for (function, query) in status_queries() {
        let kinds = unavailable_kinds(function);
        let text = fill(case.expect.log, &[("function", function.into())]);
        sub_case(
            h,
            other,
            &format!("{}-{function}", case.id),
            case.state,
            |x| {
                for &k in &kinds {
                    let (st, untouched) = query(x, k);
                    let log = checked_log(x.inst, x.name);
                    let want = fill(&text, &[("kind", kind_name(k))]);
                    verify(&format!("{function}({k}) [{}]", h.fut.id), st, &log, Want::Discard, &want);
                    assert!(untouched, "{function}({k}) wrote its out argument");
                    bump(&h.tally.calls);
                }
                let rest = run_from(h.fut, x.inst, K, x.name);
                assert!(
                    rest == h.reference[K + 1..],
                    "{function} [{}]: the run after the discarded queries differs from the reference",
                    h.fut.id
                );
                OK
            },
            |st, log, _| verify(&format!("{function} then the run [{}]", h.fut.id), st, log, Want::Ok, ""),
        );
    }
}

fn run_matrix(h: &Harness<'_>, other: &Harness<'_>) -> usize {
    let mut cells = 0;
    for f in functions() {
        for state in STATES {
            let allowed = f.allowed.contains(state.letter());
            let in_allowed = match f.plant {
                Some(e) if h.fut.id == "plant" => e,
                _ => f.in_allowed,
            };
            let (want, text) = if allowed {
                (in_allowed.want, in_allowed.log.to_string())
            } else {
                (Want::Error, format!("{}: not allowed in state {}", f.name, state.name()))
            };
            sub_case(h, other, &format!("matrix-{}-{}", f.name, state.letter()), state, f.run, |st, log, _| {
                verify(&format!("{} in {} [{}]", f.name, state.name(), h.fut.id), st, log, want, &text)
            });
            cells += 1;
        }
    }
    cells
}

// ---- the tests ---------------------------------------------------------------------------

fn report(h: &Harness<'_>, what: &str) {
    let t = &h.tally;
    eprintln!(
        "{} {what}: {} table rows, {} checked calls ({} fmi2Error, {} fmi2Warning), {} instances, {} log records, {} recoveries by fmi2SetFMUstate and {} by fmi2Reset, all bit-identical to the reference",
        h.fut.id,
        t.cases.get(),
        t.calls.get(),
        t.errors.get(),
        t.warnings.get(),
        t.instances.get(),
        t.records.get(),
        t.restores.get(),
        t.resets.get()
    );
    for (outcome, vars) in h.outcomes.borrow().iter() {
        eprintln!("{} absurd values, {outcome}: {} ({})", h.fut.id, vars.len(), vars.join(", "));
    }
}

fn assert_no_stray_records() {
    let stray = recording::stray_records();
    assert!(stray.is_empty(), "log records with a componentEnvironment that was never handed out: {stray:#?}");
}

fn table_for(which: &str) {
    let plant = Fut::plant();
    let controller = Fut::controller();
    let hp = Harness::new(&plant);
    let hc = Harness::new(&controller);
    let (h, other) = if which == "plant" { (&hp, &hc) } else { (&hc, &hp) };
    for case in cases() {
        run_case(h, other, &case);
    }
    report(h, "misuse table");
    drop((hp, hc));
    assert_no_stray_records();
}

fn matrix_for(which: &str) {
    let plant = Fut::plant();
    let controller = Fut::controller();
    let hp = Harness::new(&plant);
    let hc = Harness::new(&controller);
    let (h, other) = if which == "plant" { (&hp, &hc) } else { (&hc, &hp) };
    let cells = run_matrix(h, other);
    eprintln!("{which}: {cells} function x state cells");
    report(h, "function x state matrix");
    drop((hp, hc));
    assert_no_stray_records();
}

#[test]
fn misuse_table_plant() {
    table_for("plant");
}

#[test]
fn misuse_table_controller() {
    table_for("controller");
}

#[test]
fn every_function_in_every_state_plant() {
    matrix_for("plant");
}

#[test]
fn every_function_in_every_state_controller() {
    matrix_for("controller");
}

#[test]
fn case_ids_are_unique() {
    let mut seen = std::collections::BTreeSet::new();
    for case in cases() {
        assert!(seen.insert(case.id), "duplicate case id {}", case.id);
    }
    let mut names = std::collections::BTreeSet::new();
    for f in functions() {
        assert!(names.insert(f.name), "duplicate function {}", f.name);
        assert!(f.allowed.chars().all(|ch| ALL.contains(ch)), "{}: {}", f.name, f.allowed);
    }
}

// ---- the document ------------------------------------------------------------------------

const BEGIN: &str = "<!-- BEGIN GENERATED misuse-table: do not edit; `UPDATE_RELIABILITY_DOC=1 cargo test -p integration-tests --release --test misuse_table doc_table` rewrites it from tests/tests/misuse_table.rs -->";
const END: &str = "<!-- END GENERATED misuse-table -->";

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn code(s: &str) -> String {
    if s.is_empty() {
        "(none)".into()
    } else if s.contains('`') || s.starts_with("as above") {
        md_cell(s)
    } else {
        format!("`{}`", md_cell(s))
    }
}

/// The generated part of `docs/RELIABILITY.md`.
fn render_doc() -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{BEGIN}");
    let cases = cases();
    let mut families: Vec<&str> = Vec::new();
    for c in &cases {
        if !families.contains(&c.family) {
            families.push(c.family);
        }
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{} rows, each run against both FMUs. *State* is where the instance is when the call is made \
         (`t_K` = {K} steps into the reference run); *Expected log text* must appear in a record of the \
         expected status (placeholders in braces are filled in per variable or argument); \"(none)\" means \
         no record of status Warning or worse.",
        cases.len()
    );
    for family in families {
        let _ = writeln!(out, "\n#### {family}\n");
        let _ = writeln!(out, "| ID | State | Call | Expected status | Expected log text |");
        let _ = writeln!(out, "|---|---|---|---|---|");
        for c in cases.iter().filter(|c| c.family == family) {
            let _ = writeln!(
                out,
                "| `{}` | {} | {} | {} | {} |",
                c.id,
                c.state.name(),
                md_cell(c.call),
                md_cell(&c.expect.want.doc()),
                code(c.expect.log)
            );
        }
    }
    let _ = writeln!(out, "\n#### Every function in every state\n");
    let _ = writeln!(
        out,
        "Each instance function with valid arguments, on a fresh instance in each state. \
         **OK**: fmi2OK with no warning or error logged; **E**: fmi2Error with \
         `<function>: not allowed in state <state>`; **E\\***: allowed there, but fmi2Error for the \
         reason in the last column (a capability the model description declares false); **D\\***: \
         allowed there, but fmi2Discard for the reason in the last column (a status the FMU cannot \
         give, FMI 2.0.4 §2.1.3), the instance staying in its state. \
         The Fatal state is only reachable by a panic inside the FMU (unit tests of fmu-runtime).\n"
    );
    let _ = write!(out, "| Function (arguments) |");
    for s in STATES {
        let _ = write!(out, " {} |", s.name());
    }
    let _ = writeln!(out, " Reason for E\\* and D\\* |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    for f in functions() {
        let _ = write!(out, "| `{}` {} |", f.name, md_cell(f.call));
        for s in STATES {
            let cell = match (f.allowed.contains(s.letter()), f.in_allowed.want) {
                (false, _) => "E",
                (true, Want::Ok) => "OK",
                (true, Want::Discard) => "D\\*",
                (true, _) => "E\\*",
            };
            let _ = write!(out, " {cell} |");
        }
        let reason = if matches!(f.in_allowed.want, Want::Ok) { String::new() } else { code(f.in_allowed.log) };
        let _ = writeln!(out, " {reason} |");
    }
    let _ = writeln!(out, "\n{END}");
    out
}

#[test]
fn doc_table_is_generated_from_the_test_table() {
    fmu_host::doc_section::check_or_update(
        &fmu_host::paths::workspace_root().join("docs").join("RELIABILITY.md"),
        BEGIN,
        END,
        &render_doc(),
        "the misuse table of tests/tests/misuse_table.rs",
        "cargo test -p integration-tests --release --test misuse_table doc_table",
    );
}
