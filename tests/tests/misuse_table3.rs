//! Misuse of the FMI 3.0 C ABI of BOTH packaged FMUs, table-driven: the unmangled `fmi3*`
//! symbols of the libraries in `target/fmu/<Model>.fmu` (the library of the FMI 3.0 archive
//! is the same file), through `libloading` and the recording `fmi3LogMessageCallback` of
//! `fmu_host::raw3`.
//!
//! [`cases`] and [`functions`] are the one source of the FMI 3.0 misuse table in
//! `docs/RELIABILITY.md`: [`fmi3_doc_table_is_generated_from_the_test_table`] renders them
//! and fails if the document differs (`UPDATE_RELIABILITY_DOC=1` rewrites the section).
//!
//! Every case runs against both FMUs on a fresh instance brought to the case's state (the
//! prefix of a reference run through FMI 3.0 on arrays). It checks the status, that a
//! record of that status contains the expected text, and that every record keeps the
//! logging rules ([`record_problem3`]). Then, whatever happened, the instance must recover:
//! `fmi3SetFMUState` with a state saved at `t_K` of the reference run must give the rest of
//! that run to the bit, and `fmi3Reset` must give the whole reference run to the bit. The
//! Model Exchange rows (the plant) do the same with a Model Exchange reference run.
//!
//! The rows marked "each ..." loop over the FMI 3.0 variables of the model (arrays whole,
//! `fmu_runtime::vars::variables3`), so that a variable added later is covered without
//! touching this file.

#![allow(clippy::type_complexity)]

use std::cell::Cell;
use std::ffi::{CStr, CString, c_void};
use std::fmt::Write as _;

use fmu_host::raw::{RawFmu, RawInstance};
use fmu_host::raw3::{
    CsArgs, DISCARD, ERROR, FATAL, Fmu3, Instance3, LogRecord3, OK, Sink3, StepOut3, UNWRITTEN, WARNING, fmi3FMUState,
    log_message, record_problem3, status_name3,
};
use fmu_host::recording::record_problem;
use fmu_host::sim::time_at;
use fmu_runtime::vars::{Causality, VarType, Variability, Variable3};

type Row = Vec<u64>;
type State = fmi3FMUState;

/// Steps of the reference run.
const N: usize = 24;
/// The step after which cases in Step Mode run, and the recovery state is saved.
const K: usize = 4;

// ---- the FMUs and their reference runs -----------------------------------------------------

/// One FMU under test: its library, step and reference inputs (FMI 3.0 value references
/// with all their values, one `fmi3SetFloat64` per step).
struct Fut3 {
    fmu: Fmu3,
    id: &'static str,
    h: f64,
    inputs: Vec<(Vec<u32>, Vec<f64>)>,
    out_f64: Vec<u32>,
    out_bool: Vec<u32>,
}

impl Fut3 {
    fn plant() -> Fut3 {
        let fmu = Fmu3::plant();
        let cmd = fmu.vr("delta_dot_cmd");
        let h = 0.01;
        let inputs = (0..N)
            .map(|i| {
                let t = time_at(0.0, h, i);
                (vec![cmd], vec![0.2 * libm::sin(1.3 * t), -0.1, 0.05 * (i % 5) as f64, 0.01])
            })
            .collect();
        Fut3::new(fmu, "plant", h, inputs)
    }

    fn controller() -> Fut3 {
        let fmu = Fmu3::controller();
        let vrs: Vec<u32> = ["q", "nu1", "nu2", "delta"].iter().map(|n| fmu.vr(n)).collect();
        let h = 0.001;
        let inputs = (0..N)
            .map(|i| {
                let t = time_at(0.0, h, i);
                let raw = [0.1 * libm::sin(3.0 * t), 0.05, 0.02 * libm::cos(2.0 * t), 1.0];
                let n = raw.iter().map(|x| x * x).sum::<f64>().sqrt();
                let mut v: Vec<f64> = raw.iter().map(|x| x / n).collect();
                v.extend([0.5, 0.0, 0.01]);
                v.extend([0.01 * libm::sin(5.0 * t), -0.02, 0.005]);
                v.extend([10.0 * t, -10.0 * t, 0.05, 0.0]);
                (vrs.clone(), v)
            })
            .collect();
        Fut3::new(fmu, "controller", h, inputs)
    }

    fn new(fmu: Fmu3, id: &'static str, h: f64, inputs: Vec<(Vec<u32>, Vec<f64>)>) -> Fut3 {
        let outputs = |ty: VarType| -> Vec<u32> {
            fmu.vars
                .iter()
                .filter(|v| fmu.first(v.vr).causality == Causality::Output && fmu.first(v.vr).ty == ty)
                .map(|v| v.vr)
                .collect()
        };
        let (out_f64, out_bool) = (outputs(VarType::Real), outputs(VarType::Boolean));
        Fut3 { fmu, id, h, inputs, out_f64, out_bool }
    }

    fn t(&self, i: usize) -> f64 {
        time_at(0.0, self.h, i)
    }
}

/// The states a case starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    /// Straight after `fmi3InstantiateCoSimulation`.
    I,
    /// After `fmi3EnterInitializationMode` and the first inputs.
    N,
    /// Step Mode at `t_K` of the reference run.
    S,
    /// S, then `fmi3Terminate`.
    T,
    /// S, then `fmi3DoStep(t_K, -1)` (refused: the Error state).
    E,
    /// No instance (instantiation cases) or the case makes its own.
    None,
}

const STATES: [Reach; 5] = [Reach::I, Reach::N, Reach::S, Reach::T, Reach::E];

impl Reach {
    fn name(self) -> &'static str {
        match self {
            Reach::I => "Instantiated",
            Reach::N => "InitializationMode",
            Reach::S => "StepMode",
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

fn add(c: &Cell<usize>, n: usize) {
    c.set(c.get() + n);
}

/// One FMU with its reference run and the FMU states every case recovers with.
struct Harness<'a> {
    fut: &'a Fut3,
    /// Outputs at every communication point of the reference run (`N + 1` rows).
    reference: Vec<Row>,
    /// Step Mode at `t_K`; saves and frees the harness's states.
    keeper: Instance3<'a>,
    /// Saved at `t_K` of the reference run.
    saved: State,
    /// Saved in the Error state.
    error_state: State,
    /// `saved`, serialized.
    bytes: Vec<u8>,
    /// A state and the serialized state of the same model through FMI 2.0 (StepComplete at
    /// `t_K`), which FMI 3.0 instances must refuse.
    fmi2: RawFmu,
    tally: Tally,
}

impl<'a> Harness<'a> {
    fn new(fut: &'a Fut3) -> Harness<'a> {
        let fmu = &fut.fmu;
        let fresh = fmu.instantiate(&format!("{}.reference", fut.id), false);
        let reference = run_from(fut, &fresh, 0, "reference");
        let again = fmu.instantiate(&format!("{}.reference2", fut.id), false);
        assert!(run_from(fut, &again, 0, "reference2") == reference, "{}: two clean runs differ", fut.id);
        let keeper = fmu.instantiate(&format!("{}.keeper", fut.id), false);
        reach(fut, &keeper, Reach::S);
        let mut saved: State = std::ptr::null_mut();
        let mut error_state: State = std::ptr::null_mut();
        assert_eq!(keeper.get_fmu_state(Some(&mut saved)), OK);
        let broken = fmu.instantiate(&format!("{}.broken", fut.id), false);
        reach(fut, &broken, Reach::E);
        assert_eq!(broken.get_fmu_state(Some(&mut error_state)), OK);
        drop(broken); // the state outlives the instance that saved it
        let mut size = 0usize;
        assert_eq!(keeper.serialized_fmu_state_size(saved, Some(&mut size)), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(keeper.serialize_fmu_state(saved, &mut bytes), OK);
        assert!(keeper.take_log().iter().all(|r| r.status == OK));
        let fmi2 = RawFmu::linked(fmu.api2, fmu.guid2.clone(), &fmu.model_identifier);
        Harness { fut, reference, keeper, saved, error_state, bytes, fmi2, tally: Tally::default() }
    }

    fn fmu(&self) -> &'a Fmu3 {
        &self.fut.fmu
    }

    /// A new state saved by the keeper (Step Mode at `t_K`).
    fn temp_state(&self) -> State {
        let mut s: State = std::ptr::null_mut();
        assert_eq!(self.keeper.get_fmu_state(Some(&mut s)), OK);
        s
    }

    /// Frees a state of this FMU through the keeper (no-op for NULL).
    fn drop_state(&self, mut s: State) {
        if !s.is_null() {
            assert_eq!(self.keeper.free_fmu_state(Some(&mut s)), OK);
        }
    }

    /// An FMI 2.0 instance of the same library, in StepComplete at `t_K` of a run with the
    /// same inputs (element by element).
    fn fmi2_instance(&self, name: &str) -> RawInstance<'_> {
        let fut = self.fut;
        let inst = self.fmi2.instantiate(name, false);
        assert_eq!(inst.setup(None, 0.0, None), OK);
        assert_eq!(inst.enter_init(), OK);
        for i in 0..=K {
            let (vrs, vals) = &fut.inputs[i];
            let table: Vec<u32> = vrs.iter().flat_map(|&vr| fut.fmu.var3(vr).elements().map(|e| e as u32)).collect();
            assert_eq!(inst.set_real(&table, vals), OK, "{:#?}", inst.take_log());
            if i == 0 {
                assert_eq!(inst.exit_init(), OK, "{:#?}", inst.take_log());
            }
            if i < K {
                assert_eq!(inst.do_step(fut.t(i), fut.h), OK, "{:#?}", inst.take_log());
            }
        }
        let _ = inst.take_log();
        inst
    }

    /// After any case: `fmi3SetFMUState(saved)` gives the rest of the reference run, and
    /// `fmi3Reset` gives all of it, both to the bit.
    fn recover(&self, inst: &Instance3<'_>, name: &str) {
        let fut = self.fut;
        let st = inst.set_fmu_state(self.saved);
        let log = checked_log(inst, name);
        assert_eq!(st, OK, "{name}: fmi3SetFMUState(saved) for recovery returned {}: {log:#?}", status_name3(st));
        assert!(read_row(fut, inst, name) == self.reference[K], "{name}: outputs right after fmi3SetFMUState");
        let rest = run_from(fut, inst, K, name);
        assert!(rest == self.reference[K + 1..], "{name}: the run from the restored state differs from the reference");
        bump(&self.tally.restores);
        let st = inst.reset();
        let log = checked_log(inst, name);
        assert_eq!(st, OK, "{name}: fmi3Reset for recovery returned {}: {log:#?}", status_name3(st));
        let all = run_from(fut, inst, 0, name);
        assert!(all == self.reference, "{name}: the run after fmi3Reset differs from the reference");
        bump(&self.tally.resets);
    }
}

impl Drop for Harness<'_> {
    fn drop(&mut self) {
        self.drop_state(self.saved);
        self.drop_state(self.error_state);
    }
}

/// The outputs now (Float64, then Boolean as 0/1), as bits.
fn read_row(fut: &Fut3, inst: &Instance3<'_>, name: &str) -> Row {
    let (st, real) = inst.get_f64(&fut.out_f64);
    assert_eq!(st, OK, "{name}: fmi3GetFloat64 of the outputs: {:#?}", inst.take_log());
    let (st, bools) = inst.get_bool(&fut.out_bool);
    assert_eq!(st, OK, "{name}: fmi3GetBoolean of the outputs: {:#?}", inst.take_log());
    assert!(bools.iter().all(|&b| b <= 1), "{name}: fmi3GetBoolean wrote {bools:?}");
    real.iter().map(|x| x.to_bits()).chain(bools.iter().map(|&b| u64::from(b))).collect()
}

#[track_caller]
fn expect_ok(st: u32, inst: &Instance3<'_>, what: &str) {
    assert_eq!(st, OK, "{what} returned {}: {:#?}", status_name3(st), inst.take_log());
}

/// `fmi3DoStep` that must succeed, with its out arguments checked.
#[track_caller]
fn step_ok(inst: &Instance3<'_>, t: f64, h: f64, what: &str) {
    let (st, out) = inst.do_step(t, h);
    expect_ok(st, inst, what);
    let want =
        StepOut3 { event_handling_needed: 0, terminate_simulation: 0, early_return: 0, last_successful_time: t + h };
    assert!(
        out.event_handling_needed == 0
            && out.terminate_simulation == 0
            && out.early_return == 0
            && out.last_successful_time.to_bits() == want.last_successful_time.to_bits(),
        "{what}: out arguments {out:?}, expected {want:?}"
    );
}

/// The reference run on a fresh or reset instance (`from == 0`: rows `0..=N`), or its rest
/// from Step Mode at `t_from` (rows `from+1..=N`).
fn run_from(fut: &Fut3, inst: &Instance3<'_>, from: usize, name: &str) -> Vec<Row> {
    let mut rows = Vec::with_capacity(N + 1);
    if from == 0 {
        expect_ok(inst.enter_init(None, 0.0, None), inst, &format!("{name}: fmi3EnterInitializationMode"));
        set_inputs(fut, inst, 0, name);
        expect_ok(inst.exit_init(), inst, &format!("{name}: fmi3ExitInitializationMode"));
        rows.push(read_row(fut, inst, name));
    }
    for i in from..N {
        if i > 0 {
            set_inputs(fut, inst, i, name);
        }
        step_ok(inst, fut.t(i), fut.h, &format!("{name}: fmi3DoStep({})", fut.t(i)));
        rows.push(read_row(fut, inst, name));
    }
    rows
}

fn set_inputs(fut: &Fut3, inst: &Instance3<'_>, i: usize, name: &str) {
    let (vrs, vals) = &fut.inputs[i];
    expect_ok(inst.set_f64(vrs, vals), inst, &format!("{name}: inputs of step {i}"));
}

/// Brings a fresh instance to a state along the reference run.
fn reach(fut: &Fut3, inst: &Instance3<'_>, state: Reach) {
    let name = "reach";
    match state {
        Reach::I | Reach::None => {}
        Reach::N => {
            expect_ok(inst.enter_init(None, 0.0, None), inst, "enter");
            set_inputs(fut, inst, 0, name);
        }
        Reach::S | Reach::T | Reach::E => {
            expect_ok(inst.enter_init(None, 0.0, None), inst, "enter");
            set_inputs(fut, inst, 0, name);
            expect_ok(inst.exit_init(), inst, "exit");
            for i in 0..K {
                if i > 0 {
                    set_inputs(fut, inst, i, name);
                }
                step_ok(inst, fut.t(i), fut.h, "step");
            }
            if state == Reach::T {
                expect_ok(inst.terminate(), inst, "terminate");
            }
            if state == Reach::E {
                assert_eq!(inst.do_step(fut.t(K), -1.0).0, ERROR);
            }
        }
    }
    let _ = inst.take_log();
}

/// The records since the last call, each checked against the logging rules.
#[track_caller]
fn checked_log(inst: &Instance3<'_>, name: &str) -> Vec<LogRecord3> {
    let log = inst.take_log();
    for r in &log {
        if let Some(p) = record_problem3(r) {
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
    Error,
    /// The instantiation returns NULL.
    Null,
    /// The instantiation returns an instance.
    Instance,
    /// A rule stated in the text (loop rows and per-FMU rows).
    Rule(&'static str),
}

impl Want {
    fn doc(self) -> String {
        match self {
            Want::Ok => "fmi3OK".into(),
            Want::Warning => "fmi3Warning".into(),
            Want::Error => "fmi3Error".into(),
            Want::Null => "NULL".into(),
            Want::Instance => "an instance".into(),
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
const fn warn(log: &'static str) -> Expect {
    Expect { want: Want::Warning, log }
}
const fn rule(want: &'static str, log: &'static str) -> Expect {
    Expect { want: Want::Rule(want), log }
}

/// Checks a status and the records of the call that returned it.
#[track_caller]
fn verify(what: &str, st: u32, log: &[LogRecord3], want: Want, text: &str) {
    assert!(st != FATAL, "{what}: returned {} (never expected): {log:#?}", status_name3(st));
    assert!(st != DISCARD, "{what}: returned fmi3Discard: {log:#?}");
    let of = |s: u32| log.iter().filter(move |r| r.status == s);
    match want {
        Want::Ok => {
            assert_eq!(st, OK, "{what}: expected fmi3OK, got {}: {log:#?}", status_name3(st));
            assert!(log.iter().all(|r| r.status == OK), "{what}: fmi3OK but logged {log:#?}");
        }
        Want::Warning | Want::Error => {
            let s = if matches!(want, Want::Warning) { WARNING } else { ERROR };
            assert_eq!(st, s, "{what}: expected {}, got {}: {log:#?}", status_name3(s), status_name3(st));
            if text.is_empty() {
                assert!(log.is_empty(), "{what}: expected no log: {log:#?}");
            } else {
                assert!(
                    of(s).any(|r| r.text().contains(text)),
                    "{what}: no {} record containing {text:?}: {log:#?}",
                    status_name3(s)
                );
            }
        }
        Want::Null | Want::Instance | Want::Rule(_) => unreachable!("checked by the case"),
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
    inst: &'h Instance3<'a>,
}

impl Ctx<'_, '_> {
    fn api(&self) -> &fmu_host::raw3::Functions3 {
        &self.h.fmu().api
    }
    fn c(&self) -> *mut c_void {
        self.inst.c
    }
    /// The FMU's time in Step Mode: `t_K`.
    fn t(&self) -> f64 {
        self.h.fut.t(K)
    }
    fn step(&self) -> f64 {
        self.h.fut.h
    }
    /// The first input (an array of 4 in both FMUs) and its length.
    fn input(&self) -> (u32, usize) {
        let vr = self.h.fut.inputs[0].0[0];
        (vr, self.h.fmu().var3(vr).len)
    }
    /// The first Float64 output and its length.
    fn output(&self) -> (u32, usize) {
        let vr = self.h.fut.out_f64[0];
        (vr, self.h.fmu().var3(vr).len)
    }
    /// A Boolean variable (the plant has no Boolean output: its `stuck` parameter) and its
    /// length.
    fn boolean(&self) -> (u32, usize) {
        let fmu = self.h.fmu();
        let v = fmu.vars.iter().find(|v| fmu.first(v.vr).ty == VarType::Boolean).expect("a Boolean variable");
        (v.vr, v.len)
    }
    fn time_vr(&self) -> u32 {
        self.h.fmu().time_vr
    }
    fn n_bytes(&self) -> usize {
        self.h.bytes.len()
    }
}

/// `fmi3GetFloat64(c, vrs, len, values, n)` into a buffer of at least `n` elements.
fn get_n(x: &Ctx<'_, '_>, vrs: &[u32], n: usize) -> u32 {
    let mut v = vec![0.0f64; n.max(1)];
    // SAFETY: `c` is live; `vrs` has `len` elements, `v` at least `n`.
    unsafe { (x.api().get_float64)(x.c(), vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n) }
}

/// `fmi3SetFloat64(c, vrs, len, values, values.len())`.
fn set_n(x: &Ctx<'_, '_>, vrs: &[u32], values: &[f64]) -> u32 {
    // SAFETY: `c` is live; both arrays have the lengths passed.
    unsafe { (x.api().set_float64)(x.c(), vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
}

/// `fmi3DeserializeFMUState` of `bytes` into a new state, freed again.
fn deserialize(x: &Ctx<'_, '_>, bytes: &[u8]) -> u32 {
    let mut s: State = std::ptr::null_mut();
    let st = x.inst.deserialize_fmu_state(bytes, Some(&mut s));
    x.h.drop_state(s);
    st
}

/// Which instantiation function.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Cs,
    Me,
    Scheduled,
}

/// The arguments of an instantiation case.
struct InstArgs3 {
    kind: Kind,
    name: Option<CString>,
    token: Option<CString>,
    resource: Option<CString>,
    event_mode_used: bool,
    early_return_allowed: bool,
    visible: bool,
    required: Vec<u32>,
    logger: bool,
}

fn good3(h: &Harness<'_>, name: &str) -> InstArgs3 {
    let fmu = h.fmu();
    InstArgs3 {
        kind: Kind::Cs,
        name: Some(CString::new(name).unwrap()),
        token: Some(CString::new(fmu.token.clone()).unwrap()),
        resource: Some(CString::new(fmu.resource_path.clone()).unwrap()),
        event_mode_used: false,
        early_return_allowed: false,
        visible: false,
        required: Vec::new(),
        logger: true,
    }
}

fn token3(h: &Harness<'_>, token: &str) -> InstArgs3 {
    InstArgs3 { token: Some(CString::new(token).unwrap()), ..good3(h, "inst") }
}

enum Run {
    /// One call on an instance in the case's state.
    Call(fn(&Ctx<'_, '_>) -> u32),
    /// An instantiation with these arguments; the second harness is the other FMU's.
    Instantiate(fn(&Harness<'_>, &Harness<'_>) -> InstArgs3),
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
    /// The plant's expectation where it differs (it has Model Exchange and directional
    /// derivatives).
    plant: Option<Expect>,
    run: Run,
}

impl Case {
    fn expect_for(&self, h: &Harness<'_>) -> Expect {
        match self.plant {
            Some(e) if h.fut.id == "plant" => e,
            _ => self.expect,
        }
    }
}

const F_INST: &str = "fmi3InstantiateCoSimulation, fmi3InstantiateModelExchange, fmi3InstantiateScheduledExecution";
const F_LIFE: &str = "Life cycle";
const F_NULL: &str = "NULL instance, NULL and misaligned arrays and out arguments";
const F_COUNT: &str = "nValues and other counts";
const F_VR: &str = "Value references and types (every FMI 3.0 type)";
const F_VAL: &str = "Non-finite and out-of-range values";
const F_STEP: &str = "fmi3DoStep arguments";
const F_STATE: &str = "FMU states of the other FMU, of FMI 2.0, of the Error state";
const F_STD: &str = "The other standard's functions";
const F_CAP: &str = "Capabilities this FMU does not declare";
const F_ME: &str = "Model Exchange (the plant)";

fn c(id: &'static str, family: &'static str, state: Reach, call: &'static str, expect: Expect, run: Run) -> Case {
    Case { id, family, state, call, expect, plant: None, run }
}

/// A case whose expectation differs for the plant.
fn cp(
    id: &'static str,
    family: &'static str,
    state: Reach,
    call: &'static str,
    controller: Expect,
    plant: Expect,
    run: Run,
) -> Case {
    Case { id, family, state, call, expect: controller, plant: Some(plant), run }
}

const DD_OFF: Expect = err("fmi3GetDirectionalDerivative: providesDirectionalDerivative is false");

/// The misuse cases, each run against both FMUs. IDs are stable: the document refers to
/// them.
fn cases() -> Vec<Case> {
    use Reach::*;
    // SAFETY (every `unsafe` block of the table): `c` is a live instance of the FMU under
    // test; every pointer is NULL or valid for the number of elements passed with it, or the
    // count is one no array can have (refused before any element is read).
    vec![
        // ---- instantiation ----
        c(
            "inst3-name-null",
            F_INST,
            None,
            "fmi3InstantiateCoSimulation: instanceName = NULL",
            Expect { want: Want::Null, log: "fmi3InstantiateCoSimulation: argument instanceName is NULL" },
            Run::Instantiate(|h, _| InstArgs3 { name: Option::None, ..good3(h, "") }),
        ),
        c(
            "inst3-name-empty",
            F_INST,
            None,
            "instanceName = \"\"",
            Expect { want: Want::Null, log: "fmi3InstantiateCoSimulation: argument instanceName is empty" },
            Run::Instantiate(|h, _| good3(h, "")),
        ),
        c(
            "inst3-name-utf8",
            F_INST,
            None,
            "instanceName not UTF-8 (`\\xff\\xfe`)",
            Expect { want: Want::Null, log: "fmi3InstantiateCoSimulation: argument instanceName is not valid UTF-8" },
            Run::Instantiate(|h, _| InstArgs3 { name: Some(c"\xff\xfe".to_owned()), ..good3(h, "") }),
        ),
        c(
            "inst3-token-wrong",
            F_INST,
            None,
            "instantiationToken with every hex digit replaced by 0",
            Expect { want: Want::Null, log: "does not match the instantiationToken of this binary" },
            Run::Instantiate(|h, _| token3(h, &h.fmu().token.replace(|c: char| c.is_ascii_hexdigit(), "0"))),
        ),
        c(
            "inst3-token-other",
            F_INST,
            None,
            "instantiationToken of the other FMU",
            Expect { want: Want::Null, log: "does not match the instantiationToken of this binary" },
            Run::Instantiate(|h, other| token3(h, &other.fmu().token)),
        ),
        c(
            "inst3-token-fmi2-guid",
            F_INST,
            None,
            "instantiationToken = the FMI 2.0 GUID of this FMU",
            Expect { want: Want::Null, log: "does not match the instantiationToken of this binary" },
            Run::Instantiate(|h, _| token3(h, &h.fmu().guid2)),
        ),
        c(
            "inst3-token-empty",
            F_INST,
            None,
            "instantiationToken = \"\"",
            Expect { want: Want::Null, log: "instantiationToken = \"\" does not match" },
            Run::Instantiate(|h, _| token3(h, "")),
        ),
        c(
            "inst3-token-null",
            F_INST,
            None,
            "instantiationToken = NULL",
            Expect { want: Want::Null, log: "fmi3InstantiateCoSimulation: argument instantiationToken is NULL" },
            Run::Instantiate(|h, _| InstArgs3 { token: Option::None, ..good3(h, "inst") }),
        ),
        c(
            "inst3-token-percent",
            F_INST,
            None,
            "instantiationToken = `{%s%n%x}`",
            Expect { want: Want::Null, log: "instantiationToken = \"{%s%n%x}\" does not match" },
            Run::Instantiate(|h, _| token3(h, "{%s%n%x}")),
        ),
        c(
            "inst3-event-mode-used",
            F_INST,
            None,
            "eventModeUsed = true",
            Expect {
                want: Want::Null,
                log: "fmi3InstantiateCoSimulation: argument eventModeUsed = true, but hasEventMode = false",
            },
            Run::Instantiate(|h, _| InstArgs3 { event_mode_used: true, ..good3(h, "inst") }),
        ),
        c(
            "inst3-required",
            F_INST,
            None,
            "requiredIntermediateVariables = {0, 1}, nRequiredIntermediateVariables = 2",
            Expect { want: Want::Instance, log: "nRequiredIntermediateVariables = 2 ignored: providesIntermediateUpdate = false" },
            Run::Instantiate(|h, _| InstArgs3 { required: vec![0, 1], ..good3(h, "inst") }),
        ),
        c(
            "inst3-early-return",
            F_INST,
            None,
            "earlyReturnAllowed = true",
            Expect { want: Want::Instance, log: "" },
            Run::Instantiate(|h, _| InstArgs3 { early_return_allowed: true, ..good3(h, "inst") }),
        ),
        c(
            "inst3-visible",
            F_INST,
            None,
            "visible = true",
            Expect { want: Want::Instance, log: "" },
            Run::Instantiate(|h, _| InstArgs3 { visible: true, ..good3(h, "inst") }),
        ),
        c(
            "inst3-resource-null",
            F_INST,
            None,
            "resourcePath = NULL",
            Expect { want: Want::Instance, log: "" },
            Run::Instantiate(|h, _| InstArgs3 { resource: Option::None, ..good3(h, "inst") }),
        ),
        c(
            "inst3-resource-utf8",
            F_INST,
            None,
            "resourcePath not UTF-8",
            Expect { want: Want::Instance, log: "resourcePath is not valid UTF-8" },
            Run::Instantiate(|h, _| InstArgs3 { resource: Some(c"/x/\xff\xfe/".to_owned()), ..good3(h, "inst") }),
        ),
        c(
            "inst3-no-logger",
            F_INST,
            None,
            "logMessage = NULL",
            Expect { want: Want::Instance, log: "" },
            Run::Instantiate(|h, _| InstArgs3 { logger: false, ..good3(h, "inst") }),
        ),
        cp(
            "inst3-me",
            F_INST,
            None,
            "fmi3InstantiateModelExchange with valid arguments",
            Expect {
                want: Want::Null,
                log: "fmi3InstantiateModelExchange: FtcesoSmcController is a Co-Simulation FMU, its model description declares no ModelExchange",
            },
            Expect { want: Want::Instance, log: "" },
            Run::Instantiate(|h, _| InstArgs3 { kind: Kind::Me, ..good3(h, "me") }),
        ),
        cp(
            "inst3-me-token-wrong",
            F_INST,
            None,
            "fmi3InstantiateModelExchange: instantiationToken of the other FMU",
            Expect { want: Want::Null, log: "declares no ModelExchange" },
            Expect { want: Want::Null, log: "fmi3InstantiateModelExchange: instantiationToken = " },
            Run::Instantiate(|h, other| InstArgs3 { kind: Kind::Me, ..token3(h, &other.fmu().token) }),
        ),
        c(
            "inst3-me-name-null",
            F_INST,
            None,
            "fmi3InstantiateModelExchange: instanceName = NULL",
            Expect { want: Want::Null, log: "fmi3InstantiateModelExchange: argument instanceName is NULL" },
            Run::Instantiate(|h, _| InstArgs3 { kind: Kind::Me, name: Option::None, ..good3(h, "") }),
        ),
        c(
            "inst3-scheduled",
            F_INST,
            None,
            "fmi3InstantiateScheduledExecution with valid arguments",
            Expect { want: Want::Null, log: "declares no ScheduledExecution interface (use fmi3InstantiateCoSimulation" },
            Run::Instantiate(|h, _| InstArgs3 { kind: Kind::Scheduled, ..good3(h, "se") }),
        ),
        c(
            "inst3-scheduled-no-logger",
            F_INST,
            None,
            "fmi3InstantiateScheduledExecution, logMessage = NULL",
            Expect { want: Want::Null, log: "" },
            Run::Instantiate(|h, _| InstArgs3 { kind: Kind::Scheduled, logger: false, ..good3(h, "se") }),
        ),
        // ---- life cycle ----
        c(
            "free3-every-state",
            F_LIFE,
            None,
            "fmi3FreeInstance in each state (loggingOn = true)",
            Expect { want: Want::Rule("no warning or error; the instance is freed"), log: "fmi3FreeInstance: freed" },
            Run::Custom(free_in_every_state),
        ),
        c(
            "term3-instantiated",
            F_LIFE,
            None,
            "fmi3Terminate straight after instantiation (loggingOn = true)",
            Expect { want: Want::Ok, log: "fmi3Terminate: terminated at t = 0" },
            Run::Custom(terminate_after_instantiate),
        ),
        c(
            "version3",
            F_LIFE,
            None,
            "fmi3GetVersion()",
            rule("\"3.0\"", ""),
            Run::Custom(version),
        ),
        // ---- NULL ----
        c(
            "null3-instance",
            F_NULL,
            None,
            "every instance function of FMI 3.0 with instance = NULL; fmi3FreeInstance(NULL)",
            rule("fmi3Error (no logger to report through); fmi3FreeInstance does nothing", ""),
            Run::Custom(null_instance),
        ),
        c(
            "null3-vrs",
            F_NULL,
            S,
            "fmi3GetFloat64(c, NULL, 1, v, n)",
            err("fmi3GetFloat64: argument valueReferences is NULL although its length is 1"),
            Run::Call(|x| {
                let (_, n) = x.output();
                let mut v = vec![0.0; n];
                unsafe { (x.api().get_float64)(x.c(), std::ptr::null(), 1, v.as_mut_ptr(), n) }
            }),
        ),
        c(
            "null3-get-values",
            F_NULL,
            S,
            "fmi3GetFloat64(c, {output}, 1, NULL, n)",
            err("fmi3GetFloat64: argument values is NULL although its length is"),
            Run::Call(|x| {
                let (vr, n) = x.output();
                unsafe { (x.api().get_float64)(x.c(), &vr, 1, std::ptr::null_mut(), n) }
            }),
        ),
        c(
            "null3-set-values",
            F_NULL,
            S,
            "fmi3SetFloat64(c, {input}, 1, NULL, 4)",
            err("fmi3SetFloat64: argument values is NULL although its length is 4"),
            Run::Call(|x| {
                let (vr, n) = x.input();
                unsafe { (x.api().set_float64)(x.c(), &vr, 1, std::ptr::null(), n) }
            }),
        ),
        c(
            "null3-get-boolean",
            F_NULL,
            S,
            "fmi3GetBoolean(c, {Boolean}, 1, NULL, n)",
            err("fmi3GetBoolean: argument values is NULL although its length is"),
            Run::Call(|x| {
                let (vr, n) = x.boolean();
                unsafe { (x.api().get_boolean)(x.c(), &vr, 1, std::ptr::null_mut(), n) }
            }),
        ),
        c(
            "null3-set-boolean",
            F_NULL,
            N,
            "fmi3SetBoolean(c, {Boolean}, 1, NULL, n)",
            err("fmi3SetBoolean: argument values is NULL although its length is"),
            Run::Call(|x| {
                let (vr, n) = x.boolean();
                unsafe { (x.api().set_boolean)(x.c(), &vr, 1, std::ptr::null(), n) }
            }),
        ),
        c(
            "null3-each-type",
            F_NULL,
            S,
            "each fmi3Get/Set of Float32, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, String, Binary (c, NULL, 0, NULL, 1) and Clock (c, {output}, 1, NULL)",
            err("{function}: argument values is NULL although its length is 1"),
            Run::Custom(null_values_each_type),
        ),
        c(
            "misaligned3-vrs",
            F_NULL,
            S,
            "fmi3GetFloat64 with valueReferences 1 byte off its alignment",
            err("is not aligned for fmi3ValueReference (alignment 4 bytes): not an array of fmi3ValueReference"),
            Run::Custom(misaligned_vrs),
        ),
        c(
            "misaligned3-values",
            F_NULL,
            S,
            "fmi3GetFloat64 with values 4 bytes off the alignment of fmi3Float64",
            err("is not aligned for fmi3Float64 (alignment 8 bytes): not an array of fmi3Float64"),
            Run::Call(|x| {
                let (vr, n) = x.output();
                let mut store = vec![0u64; n + 1];
                let p = store.as_mut_ptr().cast::<u8>().wrapping_add(4).cast::<f64>();
                unsafe { (x.api().get_float64)(x.c(), &vr, 1, p, n) }
            }),
        ),
        c(
            "misaligned3-other-type",
            F_NULL,
            S,
            "fmi3GetInt64(c, NULL, 0, values 1 byte off, 1)",
            err("with nValues = 1 is not an array of Int64"),
            Run::Call(|x| {
                let mut store = [0u64; 2];
                let p = store.as_mut_ptr().cast::<u8>().wrapping_add(1).cast::<i64>();
                unsafe { (x.api().get_int64)(x.c(), std::ptr::null(), 0, p, 1) }
            }),
        ),
        c(
            "null3-step-out",
            F_NULL,
            S,
            "fmi3DoStep(c, t_K, h, ...) with each out argument NULL in turn",
            err("fmi3DoStep: argument {argument} is NULL although its length is 1"),
            Run::Custom(null_step_out),
        ),
        c(
            "null3-get-state",
            F_NULL,
            S,
            "fmi3GetFMUState(c, NULL)",
            err("fmi3GetFMUState: argument FMUstate (an fmi3FMUState*) is NULL"),
            Run::Call(|x| x.inst.get_fmu_state(Option::None)),
        ),
        c(
            "null3-set-state",
            F_NULL,
            S,
            "fmi3SetFMUState(c, NULL)",
            err("fmi3SetFMUState: argument FMUstate is NULL (expected a state returned by fmi3GetFMUState or fmi3DeserializeFMUState)"),
            Run::Call(|x| x.inst.set_fmu_state(std::ptr::null_mut())),
        ),
        c(
            "null3-free-state",
            F_NULL,
            S,
            "fmi3FreeFMUState(c, NULL)",
            err("fmi3FreeFMUState: argument FMUstate (an fmi3FMUState*) is NULL"),
            Run::Call(|x| x.inst.free_fmu_state(Option::None)),
        ),
        c(
            "null3-free-null-state",
            F_NULL,
            S,
            "fmi3FreeFMUState(c, &s), s = NULL",
            ok(),
            Run::Call(|x| {
                let mut s: State = std::ptr::null_mut();
                x.inst.free_fmu_state(Some(&mut s))
            }),
        ),
        c(
            "null3-state-size",
            F_NULL,
            S,
            "fmi3SerializedFMUStateSize(c, s, NULL)",
            err("fmi3SerializedFMUStateSize: argument size is NULL although its length is 1"),
            Run::Call(|x| x.inst.serialized_fmu_state_size(x.h.saved, Option::None)),
        ),
        c(
            "null3-serialize-buffer",
            F_NULL,
            S,
            "fmi3SerializeFMUState(c, s, NULL, n)",
            err("fmi3SerializeFMUState: argument serializedState is NULL although its length is"),
            Run::Call(|x| unsafe { (x.api().serialize_fmu_state)(x.c(), x.h.saved, std::ptr::null_mut(), x.n_bytes()) }),
        ),
        c(
            "null3-deserialize-bytes",
            F_NULL,
            S,
            "fmi3DeserializeFMUState(c, NULL, n, &s)",
            err("fmi3DeserializeFMUState: argument serializedState is NULL although its length is"),
            Run::Call(|x| {
                let mut s: State = std::ptr::null_mut();
                let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), std::ptr::null(), x.n_bytes(), &mut s) };
                assert!(s.is_null(), "a state from NULL bytes");
                st
            }),
        ),
        c(
            "null3-deserialize-out",
            F_NULL,
            S,
            "fmi3DeserializeFMUState(c, bytes, n, NULL)",
            err("fmi3DeserializeFMUState: argument FMUstate (an fmi3FMUState*) is NULL"),
            Run::Call(|x| x.inst.deserialize_fmu_state(&x.h.bytes, Option::None)),
        ),
        c(
            "null3-categories",
            F_NULL,
            S,
            "fmi3SetDebugLogging(c, true, 1, NULL)",
            err("fmi3SetDebugLogging: argument categories is NULL although its length is 1"),
            Run::Call(|x| unsafe { (x.api().set_debug_logging)(x.c(), true, 1, std::ptr::null()) }),
        ),
        c(
            "null3-category",
            F_NULL,
            S,
            "fmi3SetDebugLogging(c, true, 1, {NULL})",
            err("fmi3SetDebugLogging: categories[0] is NULL"),
            Run::Call(|x| {
                let cats = [std::ptr::null()];
                unsafe { (x.api().set_debug_logging)(x.c(), true, 1, cats.as_ptr()) }
            }),
        ),
        c(
            "category3-unknown",
            F_NULL,
            S,
            "fmi3SetDebugLogging(c, true, 1, {\"nope\"})",
            err("fmi3SetDebugLogging: unknown log category \"nope\" (declared: logStatusError, logStatusWarning, logEvents, logCalls)"),
            Run::Call(|x| x.inst.set_debug_logging(true, &["nope"])),
        ),
        c(
            "null3-dependencies-n",
            F_NULL,
            S,
            "fmi3GetNumberOfVariableDependencies(c, {output}, NULL)",
            err("fmi3GetNumberOfVariableDependencies: argument nDependencies is NULL although its length is 1"),
            Run::Call(|x| unsafe {
                (x.api().get_number_of_variable_dependencies)(x.c(), x.output().0, std::ptr::null_mut())
            }),
        ),
        c(
            "null3-dependencies-arrays",
            F_NULL,
            S,
            "fmi3GetVariableDependencies(c, {an output with n > 0 dependencies}, NULL, NULL, NULL, NULL, n)",
            err("fmi3GetVariableDependencies: argument elementIndicesOfDependent is NULL although its length is"),
            Run::Call(|x| {
                let (vr, n) = output_with_dependencies(x);
                let p = std::ptr::null_mut();
                unsafe { (x.api().get_variable_dependencies)(x.c(), vr, p, p.cast(), p, p.cast(), n) }
            }),
        ),
        cp(
            "null3-directional",
            F_NULL,
            S,
            "fmi3GetDirectionalDerivative(c, {output}, 1, {input}, 1, seed, 4, NULL, n)",
            DD_OFF,
            err("fmi3GetDirectionalDerivative: argument sensitivity is NULL although its length is"),
            Run::Call(|x| {
                let ((u, nu), (k, nk)) = (x.output(), x.input());
                let seed = vec![1.0; nk];
                unsafe {
                    (x.api().get_directional_derivative)(x.c(), &u, 1, &k, 1, seed.as_ptr(), nk, std::ptr::null_mut(), nu)
                }
            }),
        ),
        // ---- counts ----
        c(
            "count3-short",
            F_COUNT,
            S,
            "fmi3SetFloat64(c, {input}, 1, v, 3) for an array of 4",
            err("fmi3SetFloat64: nValues = 3, but the 1 value references name 4 values (an array counts its elements)"),
            Run::Call(|x| set_n(x, &[x.input().0], &[0.0; 3])),
        ),
        c(
            "count3-long",
            F_COUNT,
            S,
            "fmi3GetFloat64(c, {input}, 1, v, 5)",
            err("fmi3GetFloat64: nValues = 5, but the 1 value references name 4 values"),
            Run::Call(|x| get_n(x, &[x.input().0], 5)),
        ),
        c(
            "count3-zero",
            F_COUNT,
            S,
            "fmi3GetFloat64(c, {input}, 1, NULL, 0)",
            err("fmi3GetFloat64: nValues = 0, but the 1 value references name 4 values"),
            Run::Call(|x| {
                let vr = x.input().0;
                unsafe { (x.api().get_float64)(x.c(), &vr, 1, std::ptr::null_mut(), 0) }
            }),
        ),
        c(
            "count3-two-arrays",
            F_COUNT,
            S,
            "fmi3GetFloat64(c, {input, input}, 2, v, 4)",
            err("fmi3GetFloat64: nValues = 4, but the 2 value references name 8 values"),
            Run::Call(|x| get_n(x, &[x.input().0, x.input().0], 4)),
        ),
        c(
            "count3-no-vrs",
            F_COUNT,
            S,
            "fmi3GetFloat64(c, NULL, 0, v, 2)",
            err("fmi3GetFloat64: nValues = 2, but the 0 value references name 0 values"),
            Run::Call(|x| get_n(x, &[], 2)),
        ),
        c(
            "count3-other-type-no-vrs",
            F_COUNT,
            S,
            "fmi3GetFloat32(c, NULL, 0, v, 2) (fixed: was fmi3OK)",
            err("fmi3GetFloat32: nValues = 2, but the 0 value references name 0 values"),
            Run::Call(|x| {
                let mut v = [0f32; 2];
                unsafe { (x.api().get_float32)(x.c(), std::ptr::null(), 0, v.as_mut_ptr(), 2) }
            }),
        ),
        c(
            "count3-boolean",
            F_COUNT,
            S,
            "fmi3GetBoolean(c, {Boolean}, 1, v, n + 1)",
            err("fmi3GetBoolean: nValues = "),
            Run::Call(|x| {
                let (vr, n) = x.boolean();
                let mut v = vec![false; n + 1];
                unsafe { (x.api().get_boolean)(x.c(), &vr, 1, v.as_mut_ptr(), n + 1) }
            }),
        ),
        c(
            "count3-isize-vrs",
            F_COUNT,
            S,
            "fmi3GetFloat64(c, {output}, SIZE_MAX, v, n)",
            err("fmi3GetFloat64: argument valueReferences has length 18446744073709551615, but 18446744073709551615 elements of fmi3ValueReference (4 bytes each) would span more than isize::MAX"),
            Run::Call(|x| {
                let (vr, n) = x.output();
                let mut v = vec![0.0; n];
                unsafe { (x.api().get_float64)(x.c(), &vr, usize::MAX, v.as_mut_ptr(), n) }
            }),
        ),
        c(
            "count3-isize-values",
            F_COUNT,
            S,
            "fmi3GetFloat64(c, {output}, 1, v, SIZE_MAX)",
            err("fmi3GetFloat64: argument values has length 18446744073709551615, but 18446744073709551615 elements of fmi3Float64 (8 bytes each) would span more than isize::MAX"),
            Run::Call(|x| {
                let vr = x.output().0;
                let mut v = [0.0];
                unsafe { (x.api().get_float64)(x.c(), &vr, 1, v.as_mut_ptr(), usize::MAX) }
            }),
        ),
        c(
            "count3-isize-boolean",
            F_COUNT,
            N,
            "fmi3SetBoolean(c, {Boolean}, 1, v, SIZE_MAX)",
            err("fmi3SetBoolean: argument values has length 18446744073709551615, but 18446744073709551615 elements of fmi3Boolean (1 byte each)"),
            Run::Call(|x| {
                let vr = x.boolean().0;
                let v = [true];
                unsafe { (x.api().set_boolean)(x.c(), &vr, 1, v.as_ptr(), usize::MAX) }
            }),
        ),
        c(
            "count3-isize-other-type",
            F_COUNT,
            S,
            "fmi3GetInt16(c, NULL, 0, v, SIZE_MAX)",
            err("with nValues = 18446744073709551615 is not an array of Int16"),
            Run::Call(|x| {
                let mut v = [0i16];
                unsafe { (x.api().get_int16)(x.c(), std::ptr::null(), 0, v.as_mut_ptr(), usize::MAX) }
            }),
        ),
        c(
            "count3-serialize-small",
            F_COUNT,
            S,
            "fmi3SerializeFMUState(c, s, buffer, size - 1)",
            err("is too small: the serialized state needs"),
            Run::Call(|x| {
                let mut b = vec![0u8; x.n_bytes() - 1];
                x.inst.serialize_fmu_state(x.h.saved, &mut b)
            }),
        ),
        c(
            "count3-deserialize-long",
            F_COUNT,
            S,
            "fmi3DeserializeFMUState of a real state with one byte more",
            err("refused: too long: "),
            Run::Call(|x| {
                let mut b = x.h.bytes.clone();
                b.push(0);
                deserialize(x, &b)
            }),
        ),
        c(
            "count3-deserialize-short",
            F_COUNT,
            S,
            "fmi3DeserializeFMUState of a real state without its last byte",
            err("refused: truncated: "),
            Run::Call(|x| deserialize(x, &x.h.bytes[..x.n_bytes() - 1])),
        ),
        c(
            "count3-deserialize-isize",
            F_COUNT,
            S,
            "fmi3DeserializeFMUState(c, a real state, isize::MAX, &s)",
            err("fmi3DeserializeFMUState: argument serializedState (size = 9223372036854775807) refused"),
            Run::Call(|x| {
                let mut s: State = std::ptr::null_mut();
                let st = unsafe { (x.api().deserialize_fmu_state)(x.c(), x.h.bytes.as_ptr(), isize::MAX as usize, &mut s) };
                x.h.drop_state(s);
                st
            }),
        ),
        cp(
            "count3-directional",
            F_COUNT,
            S,
            "fmi3GetDirectionalDerivative with nSensitivity one more than the unknowns name",
            DD_OFF,
            err("fmi3GetDirectionalDerivative: nSensitivity = "),
            Run::Call(|x| {
                let ((u, nu), (k, nk)) = (x.output(), x.input());
                let seed = vec![1.0; nk];
                let mut out = vec![0.0; nu + 1];
                unsafe {
                    (x.api().get_directional_derivative)(x.c(), &u, 1, &k, 1, seed.as_ptr(), nk, out.as_mut_ptr(), nu + 1)
                }
            }),
        ),
        c(
            "count3-dependencies",
            F_COUNT,
            S,
            "fmi3GetVariableDependencies(c, {an output with n > 0 dependencies}, ..., n + 1)",
            err("is not the number of dependencies of"),
            Run::Call(|x| {
                let (vr, n) = output_with_dependencies(x);
                let n = n + 1;
                let (mut a, mut b, mut cc, mut d) = (vec![0usize; n], vec![0u32; n], vec![0usize; n], vec![0u32; n]);
                unsafe {
                    (x.api().get_variable_dependencies)(
                        x.c(),
                        vr,
                        a.as_mut_ptr(),
                        b.as_mut_ptr(),
                        cc.as_mut_ptr(),
                        d.as_mut_ptr(),
                        n,
                    )
                }
            }),
        ),
    ]
    .into_iter()
    .chain(cases_vr_val())
    .chain(cases_states_standards())
    .collect()
}

/// The first Float64 output that depends on a Known (in Co-Simulation the outputs that are
/// states depend on none), and the number of its dependencies.
fn output_with_dependencies(x: &Ctx<'_, '_>) -> (u32, usize) {
    x.h.fut
        .out_f64
        .iter()
        .map(|&vr| (vr, dependencies_of(x, vr)))
        .find(|&(_, n)| n > 0)
        .expect("an output with dependencies")
}

/// `fmi3GetNumberOfVariableDependencies` of `vr` (which must succeed).
fn dependencies_of(x: &Ctx<'_, '_>, vr: u32) -> usize {
    let mut n = usize::MAX;
    // SAFETY: `c` is live; `n` is writable.
    let st = unsafe { (x.api().get_number_of_variable_dependencies)(x.c(), vr, &mut n) };
    assert_eq!(st, OK, "fmi3GetNumberOfVariableDependencies: {:#?}", x.inst.take_log());
    n
}

fn cases_vr_val() -> Vec<Case> {
    use Reach::*;
    // SAFETY: as in `cases`.
    vec![
        c(
            "vr3-element-set",
            F_VR,
            S,
            "fmi3SetFloat64(c, {input} + 1, 1, v, 1): the second element's table index",
            err("is no value reference of this FMU's FMI 3.0 model description (it is an element of the array"),
            Run::Call(|x| set_n(x, &[x.input().0 + 1], &[0.0])),
        ),
        c(
            "vr3-element-get",
            F_VR,
            S,
            "fmi3GetFloat64(c, {input} + 1, 1, v, 1)",
            err("is no value reference of this FMU's FMI 3.0 model description (it is an element of the array"),
            Run::Call(|x| get_n(x, &[x.input().0 + 1], 1)),
        ),
        c(
            "vr3-element-other-type",
            F_VR,
            S,
            "fmi3GetFloat32(c, {input} + 1, 1, v, 1)",
            err("whose value reference is 0); this FMU has no Float32 variables"),
            Run::Call(|x| {
                let vr = x.input().0 + 1;
                let mut v = [0f32];
                unsafe { (x.api().get_float32)(x.c(), &vr, 1, v.as_mut_ptr(), 1) }
            }),
        ),
        c(
            "vr3-unknown",
            F_VR,
            S,
            "fmi3GetFloat64(c, {time} + 100, 1, v, 1)",
            err("is no value reference of this FMU (see its FMI 3.0 model description"),
            Run::Call(|x| get_n(x, &[x.time_vr() + 100], 1)),
        ),
        c(
            "vr3-max",
            F_VR,
            S,
            "fmi3SetFloat64(c, 4294967295, 1, v, 1)",
            err("valueReferences[0] = 4294967295 is no value reference of this FMU"),
            Run::Call(|x| set_n(x, &[u32::MAX], &[0.0])),
        ),
        c(
            "vr3-time-set",
            F_VR,
            S,
            "fmi3SetFloat64(c, {time}, 1, {1}, 1)",
            err(
                "is the independent variable time, which is set by fmi3EnterInitializationMode (Co-Simulation: by fmi3DoStep)",
            ),
            Run::Call(|x| set_n(x, &[x.time_vr()], &[1.0])),
        ),
        c(
            "vr3-time-get",
            F_VR,
            S,
            "fmi3GetFloat64(c, {time, output}, 2, v, 1 + n)",
            rule("fmi3OK, time = t_K (bit for bit) before the output's values", ""),
            Run::Custom(time_read),
        ),
        c(
            "vr3-time-int32",
            F_VR,
            S,
            "fmi3GetInt32(c, {time}, 1, v, 1)",
            err("fmi3GetInt32: valueReferences[0] = {time} is the Float64 variable time, not of type Int32"),
            Run::Custom(time_as_int32),
        ),
        c(
            "vr3-time-float32",
            F_VR,
            S,
            "fmi3GetFloat32(c, {time}, 1, v, 1)",
            err("is the Float64 variable time; this FMU has no Float32 variables"),
            Run::Call(|x| {
                let vr = x.time_vr();
                let mut v = [0f32];
                unsafe { (x.api().get_float32)(x.c(), &vr, 1, v.as_mut_ptr(), 1) }
            }),
        ),
        cp(
            "vr3-z",
            F_VR,
            S,
            "fmi3GetFloat64 and fmi3SetFloat64 of {z} (the event indicators; Co-Simulation)",
            rule("no such value reference (the controller has no Model Exchange)", "is no value reference of this FMU"),
            rule(
                "read: fmi3OK, finite; set: fmi3Error",
                "is the calculated Float64 variable z (the event indicators), which cannot be set",
            ),
            Run::Custom(z_rows),
        ),
        c(
            "vr3-each-type",
            F_VR,
            S,
            "each fmi3Get/Set of Float32, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Boolean, String, Binary, Clock with a Float64 output; fmi3Get/SetFloat64 with a Boolean",
            err("{function}: valueReferences[0] = {vr} is the {type} variable {name}{why}"),
            Run::Custom(each_type_mismatch),
        ),
        c(
            "vr3-each-computed-set",
            F_VR,
            S,
            "each output and local: fmi3SetFloat64/fmi3SetBoolean of its start or current values",
            err(
                "valueReferences[0] = {vr}, values[0]: {element} is a {variability} {causality} variable and cannot be set",
            ),
            Run::Custom(each_computed_set),
        ),
        c(
            "vr3-each-fixed-after-init",
            F_VR,
            S,
            "each fixed parameter: fmi3Set* of its start values in Step Mode",
            err(
                "valueReferences[0] = {vr}, values[0]: {element} (fixed parameter) cannot be set in state StepMode (only before fmi3ExitInitializationMode)",
            ),
            Run::Custom(each_fixed_after_init),
        ),
        c(
            "vr3-each-tunable-in-step",
            F_VR,
            S,
            "each tunable parameter: fmi3Set* of its current values in Step Mode",
            ok(),
            Run::Custom(each_tunable_in_step),
        ),
        // ---- values ----
        c(
            "val3-each-nonfinite",
            F_VAL,
            S,
            "each input and tunable parameter (Step Mode) and fixed parameter (Instantiated): NaN, +Inf, -Inf in its first and last element",
            err("valueReferences[0] = {vr}, values[{k}]: {element} = {value} is not finite"),
            Run::Custom(each_nonfinite),
        ),
        c(
            "val3-each-out-of-range",
            F_VAL,
            S,
            "each variable with a min or a max: a value below the min, above the max (in its first element)",
            err("valueReferences[0] = {vr}, values[0]: {element} = {value} is {below its min|above its max}"),
            Run::Custom(each_out_of_range),
        ),
        c(
            "val3-each-boolean-byte",
            F_VAL,
            N,
            "each settable Boolean: fmi3SetBoolean with the bytes 2, 0x80, 0xff (C bools that are not 0 or 1), then 0",
            rule("fmi3OK; fmi3GetBoolean returns the bytes 1 (and then 0)", ""),
            Run::Custom(each_boolean_byte),
        ),
        c(
            "val3-init-start-nan",
            F_VAL,
            I,
            "fmi3EnterInitializationMode(c, false, 0, NaN, false, 0)",
            err("fmi3EnterInitializationMode: startTime = NaN is not finite"),
            Run::Call(|x| x.inst.enter_init(Option::None, f64::NAN, Option::None)),
        ),
        c(
            "val3-init-start-inf",
            F_VAL,
            I,
            "fmi3EnterInitializationMode(c, false, 0, -Inf, false, 0)",
            err("fmi3EnterInitializationMode: startTime = -inf is not finite"),
            Run::Call(|x| x.inst.enter_init(Option::None, f64::NEG_INFINITY, Option::None)),
        ),
        c(
            "val3-init-stop-before-start",
            F_VAL,
            I,
            "fmi3EnterInitializationMode(c, false, 0, 1, true, 0)",
            err("fmi3EnterInitializationMode: stopTime = 0 must be finite and >= startTime = 1"),
            Run::Call(|x| x.inst.enter_init(Option::None, 1.0, Some(0.0))),
        ),
        c(
            "val3-init-stop-nan",
            F_VAL,
            I,
            "fmi3EnterInitializationMode(c, false, 0, 0, true, NaN)",
            err("fmi3EnterInitializationMode: stopTime = NaN must be finite and >= startTime = 0"),
            Run::Call(|x| x.inst.enter_init(Option::None, 0.0, Some(f64::NAN))),
        ),
        c(
            "val3-init-tolerance",
            F_VAL,
            I,
            "fmi3EnterInitializationMode(c, true, 0, 0, false, 0)",
            err("fmi3EnterInitializationMode: tolerance = 0 must be finite and > 0"),
            Run::Call(|x| x.inst.enter_init(Some(0.0), 0.0, Option::None)),
        ),
        c(
            "val3-init-tolerance-nan",
            F_VAL,
            I,
            "fmi3EnterInitializationMode(c, true, NaN, 0, false, 0)",
            err("fmi3EnterInitializationMode: tolerance = NaN must be finite and > 0"),
            Run::Call(|x| x.inst.enter_init(Some(f64::NAN), 0.0, Option::None)),
        ),
        cp(
            "val3-directional-seed",
            F_VAL,
            S,
            "fmi3GetDirectionalDerivative(c, {output}, 1, {input}, 1, {NaN, 0, 0, 0}, 4, v, n)",
            DD_OFF,
            err("fmi3GetDirectionalDerivative: seed[0] = NaN is not finite"),
            Run::Call(|x| {
                let ((u, nu), (k, nk)) = (x.output(), x.input());
                let mut seed = vec![0.0; nk];
                seed[0] = f64::NAN;
                let mut out = vec![0.0; nu];
                unsafe {
                    (x.api().get_directional_derivative)(x.c(), &u, 1, &k, 1, seed.as_ptr(), nk, out.as_mut_ptr(), nu)
                }
            }),
        ),
        // ---- stepping ----
        c(
            "step3-bad-h",
            F_STEP,
            S,
            "fmi3DoStep(c, t_K, h, ...) for h = 0, -0, -h, NaN, +Inf, -Inf",
            err("fmi3DoStep: communicationStepSize = {h} must be finite and > 0"),
            Run::Custom(bad_step_sizes),
        ),
        c(
            "step3-bad-t",
            F_STEP,
            S,
            "fmi3DoStep(c, t, h, ...) for t = t_K + h, t_K - h, 0, NaN",
            err("fmi3DoStep: currentCommunicationPoint = {t} does not match the FMU's time"),
            Run::Custom(bad_communication_points),
        ),
        c(
            "step3-past-stop",
            F_STEP,
            None,
            "stopTime = t_K + h/2, then fmi3DoStep(c, t_K, h, ...)",
            err("exceeds stopTime"),
            Run::Custom(past_stop_time),
        ),
    ]
}

fn cases_states_standards() -> Vec<Case> {
    use Reach::*;
    // SAFETY: as in `cases`.
    vec![
        c(
            "state3-other-fmu",
            F_STATE,
            S,
            "fmi3SetFMUState(c, a state of the other FMU)",
            err("is a state of another FMU (GUID"),
            Run::Call(|x| x.inst.set_fmu_state(x.other.saved)),
        ),
        c(
            "state3-other-fmu-bytes",
            F_STATE,
            S,
            "fmi3DeserializeFMUState of the other FMU's serialized state",
            err("; they hold a state of "),
            Run::Call(|x| deserialize(x, &x.other.bytes)),
        ),
        c(
            "state3-fmi2-state",
            F_STATE,
            S,
            "fmi3SetFMUState(c, an fmi2FMUstate of this FMU)",
            err("(the states of the FMI 2.0 and FMI 3.0 editions are not interchangeable)"),
            Run::Custom(fmi2_state_into_fmi3),
        ),
        c(
            "state3-fmi2-bytes",
            F_STATE,
            S,
            "fmi3DeserializeFMUState of this FMU's state serialized by fmi2SerializeFMUstate",
            err("refused: wrong GUID"),
            Run::Custom(fmi2_bytes_into_fmi3),
        ),
        c(
            "state3-into-fmi2",
            F_STATE,
            None,
            "fmi2SetFMUstate and fmi2DeSerializeFMUstate of an FMI 3.0 state on an FMI 2.0 instance",
            rule("fmi2Error, the FMI 2.0 run goes on after fmi2Reset", "is a state of another FMU"),
            Run::Custom(fmi3_state_into_fmi2),
        ),
        c(
            "state3-error-state",
            F_STATE,
            S,
            "fmi3SetFMUState(c, a state saved in the Error state)",
            warn("restored a state that was saved in the Error state"),
            Run::Call(|x| x.inst.set_fmu_state(x.h.error_state)),
        ),
        c(
            "state3-error-serialize",
            F_STATE,
            S,
            "fmi3SerializedFMUStateSize(c, a state saved in the Error state, &n)",
            err("argument FMUstate was saved in the Error state"),
            Run::Call(|x| {
                let mut n = 0;
                x.inst.serialized_fmu_state_size(x.h.error_state, Some(&mut n))
            }),
        ),
        c(
            "state3-instance-as-state",
            F_STATE,
            S,
            "fmi3SetFMUState(c, c): an instance as the state",
            err("fmi3SetFMUState: argument FMUstate = "),
            Run::Call(|x| x.inst.set_fmu_state(x.c())),
        ),
        c(
            "state3-misaligned",
            F_STATE,
            S,
            "fmi3SetFMUState(c, a state pointer + 1)",
            err("is not aligned like an FMU state of this FMU"),
            Run::Call(|x| x.inst.set_fmu_state(x.h.saved.cast::<u8>().wrapping_add(1).cast())),
        ),
        c(
            "state3-corrupt-bytes",
            F_STATE,
            S,
            "fmi3DeserializeFMUState of a real state with one byte flipped",
            err("refused: checksum mismatch"),
            Run::Call(|x| {
                let mut b = x.h.bytes.clone();
                let i = b.len() / 2;
                b[i] ^= 0x40;
                deserialize(x, &b)
            }),
        ),
        // ---- the other standard ----
        c(
            "std3-fmi2-on-fmi3",
            F_STD,
            S,
            "each fmi2 instance function but fmi2FreeInstance on an FMI 3.0 instance",
            err("{function}: this instance was created by an fmi3Instantiate function: call the fmi3 functions on it"),
            Run::Custom(fmi2_functions_on_fmi3),
        ),
        c(
            "std3-fmi3-on-fmi2",
            F_STD,
            None,
            "each fmi3 instance function but fmi3FreeInstance on an FMI 2.0 instance",
            err("{function}: this instance was created by fmi2Instantiate: call the fmi2 functions on it"),
            Run::Custom(fmi3_functions_on_fmi2),
        ),
        c(
            "std3-free-across",
            F_STD,
            None,
            "fmi2FreeInstance of an FMI 3.0 instance, fmi3FreeInstance of an FMI 2.0 instance",
            rule("freed (the one function both standards accept: refusing would leak the instance)", "freed"),
            Run::Custom(free_across_standards),
        ),
        // ---- capabilities ----
        c(
            "cap3-clocks",
            F_CAP,
            S,
            "each of fmi3Get/SetIntervalDecimal, ...Fraction, fmi3Get/SetShiftDecimal, ...Fraction (c, {output}, 1, ...); fmi3GetClock/fmi3SetClock (c, {output}, 1, v)",
            err("{function}: this FMU has no clocks (fmi3GetClock, fmi3SetClock: ... this FMU has no Clock variables)"),
            Run::Custom(clock_functions),
        ),
        c(
            "cap3-config-enter",
            F_CAP,
            I,
            "fmi3EnterConfigurationMode(c)",
            err("fmi3EnterConfigurationMode: this FMU has no structural parameters, so no Configuration Mode"),
            Run::Call(|x| unsafe { (x.api().enter_configuration_mode)(x.c()) }),
        ),
        c(
            "cap3-config-exit",
            F_CAP,
            I,
            "fmi3ExitConfigurationMode(c)",
            err("fmi3ExitConfigurationMode: this FMU has no structural parameters, so no Configuration Mode"),
            Run::Call(|x| unsafe { (x.api().exit_configuration_mode)(x.c()) }),
        ),
        c(
            "cap3-adjoint",
            F_CAP,
            S,
            "fmi3GetAdjointDerivative(c, {output}, 1, {input}, 1, seed, n, v, 4)",
            err("fmi3GetAdjointDerivative: providesAdjointDerivatives is false"),
            Run::Call(|x| {
                let ((u, nu), (k, nk)) = (x.output(), x.input());
                let seed = vec![1.0; nu];
                let mut out = vec![0.0; nk];
                let st = unsafe {
                    (x.api().get_adjoint_derivative)(x.c(), &u, 1, &k, 1, seed.as_ptr(), nu, out.as_mut_ptr(), nk)
                };
                assert!(out.iter().all(|&v| v == 0.0), "fmi3GetAdjointDerivative wrote {out:?}");
                st
            }),
        ),
        c(
            "cap3-enter-step-mode",
            F_CAP,
            S,
            "fmi3EnterStepMode(c)",
            err("fmi3EnterStepMode: hasEventMode is false"),
            Run::Call(|x| unsafe { (x.api().enter_step_mode)(x.c()) }),
        ),
        c(
            "cap3-output-derivatives",
            F_CAP,
            S,
            "fmi3GetOutputDerivatives(c, {output}, 1, {1}, v, n)",
            err("fmi3GetOutputDerivatives: maxOutputDerivativeOrder is 0"),
            Run::Call(|x| {
                let (vr, n) = x.output();
                let orders = vec![1i32; n];
                let mut v = vec![0.0; n];
                unsafe { (x.api().get_output_derivatives)(x.c(), &vr, 1, orders.as_ptr(), v.as_mut_ptr(), n) }
            }),
        ),
        c(
            "cap3-evaluate-discrete-states",
            F_CAP,
            S,
            "fmi3EvaluateDiscreteStates(c)",
            err("fmi3EvaluateDiscreteStates: providesEvaluateDiscreteStates is false"),
            Run::Call(|x| unsafe { (x.api().evaluate_discrete_states)(x.c()) }),
        ),
        c(
            "cap3-activate-model-partition",
            F_CAP,
            S,
            "fmi3ActivateModelPartition(c, {output}, t_K)",
            err("fmi3ActivateModelPartition: this FMU declares no ScheduledExecution interface"),
            Run::Call(|x| unsafe { (x.api().activate_model_partition)(x.c(), x.output().0, x.t()) }),
        ),
        c(
            "cap3-me-on-cs",
            F_CAP,
            S,
            "each Model Exchange function on a Co-Simulation instance",
            err("{function}: a function of Model Exchange (fmi3InstantiateModelExchange) only"),
            Run::Custom(me_functions_on_cs),
        ),
        // ---- Model Exchange ----
        cp(
            "me3-misuse",
            F_ME,
            None,
            "Model Exchange misuse, each on a fresh instance in Event or Continuous-Time Mode at step K of a Model Exchange reference run (the list in `me_misuse`)",
            rule(
                "not applicable: the controller has no Model Exchange (fmi3InstantiateModelExchange returns NULL)",
                "declares no ModelExchange",
            ),
            rule(
                "fmi3Error with the reason for each; then fmi3SetFMUState of a state saved in Continuous-Time Mode gives the rest of the Model Exchange reference run bit for bit, and fmi3Reset the whole run",
                "",
            ),
            Run::Custom(me_misuse),
        ),
        cp(
            "me3-state-into-cs",
            F_ME,
            S,
            "fmi3SetFMUState(c, a state saved in Continuous-Time Mode by a Model Exchange instance)",
            rule("not applicable (no Model Exchange)", ""),
            err(
                "the state was saved in state ContinuousTimeMode by an instance of Model Exchange (fmi3InstantiateModelExchange); this instance is Co-Simulation (fmi3InstantiateCoSimulation)",
            ),
            Run::Custom(me_state_into_cs),
        ),
    ]
}

// ---- running one case ----------------------------------------------------------------------

/// Runs one call on a fresh instance in `state` with a custom check, then recovers.
fn sub_case(
    h: &Harness<'_>,
    other: &Harness<'_>,
    label: &str,
    state: Reach,
    call: impl FnOnce(&Ctx<'_, '_>) -> u32,
    check: impl FnOnce(u32, &[LogRecord3], &Ctx<'_, '_>),
) {
    let name = format!("{}.{label}", h.fut.id);
    let inst = h.fmu().instantiate(&name, false);
    bump(&h.tally.instances);
    reach(h.fut, &inst, state);
    let ctx = Ctx { h, other, inst: &inst };
    let st = call(&ctx);
    let log = checked_log(&inst, &name);
    add(&h.tally.records, log.len());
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

/// A sub-case with the usual check: status and text.
fn checked(
    h: &Harness<'_>,
    other: &Harness<'_>,
    label: &str,
    state: Reach,
    want: Want,
    text: &str,
    call: impl FnOnce(&Ctx<'_, '_>) -> u32,
) {
    let what = format!("{label} [{}]", h.fut.id);
    sub_case(h, other, label, state, call, |st, log, _| verify(&what, st, log, want, text));
}

fn run_case(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    bump(&h.tally.cases);
    let e = case.expect_for(h);
    match &case.run {
        Run::Call(f) => checked(h, other, case.id, case.state, e.want, e.log, *f),
        Run::Instantiate(args) => run_instantiate(h, case, e, args(h, other)),
        Run::Custom(f) => f(h, other, case),
    }
}

fn run_instantiate(h: &Harness<'_>, case: &Case, e: Expect, args: InstArgs3) {
    let fmu = h.fmu();
    let what = format!("{} [{}]", case.id, h.fut.id);
    let sink = Sink3::new();
    let a = CsArgs {
        name: args.name.as_deref(),
        token: args.token.as_deref(),
        resource_path: args.resource.as_deref(),
        visible: args.visible,
        logging_on: false,
        event_mode_used: args.event_mode_used,
        early_return_allowed: args.early_return_allowed,
        required: &args.required,
        env: sink.env(),
        logger: if args.logger { Some(log_message) } else { Option::None },
    };
    let c = match args.kind {
        Kind::Cs => fmu.instantiate_cs_with(&a),
        Kind::Me => fmu.instantiate_me_with(&a),
        // SAFETY: every pointer is NULL or valid for the call; the callbacks are NULL.
        Kind::Scheduled => unsafe {
            let p = |s: Option<&CStr>| s.map_or(std::ptr::null(), CStr::as_ptr);
            (fmu.api.instantiate_scheduled_execution)(
                p(a.name),
                p(a.token),
                p(a.resource_path),
                false,
                false,
                a.env,
                a.logger,
                Option::None,
                Option::None,
                Option::None,
            )
        },
    };
    bump(&h.tally.calls);
    bump(&h.tally.instances);
    let log = sink.take();
    add(&h.tally.records, log.len());
    for r in &log {
        if let Some(p) = record_problem3(r) {
            panic!("{what}: {p}");
        }
    }
    let text = e.log;
    match e.want {
        Want::Null => {
            assert!(c.is_null(), "{what}: the instantiation returned an instance");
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
        Want::Instance => {
            assert!(!c.is_null(), "{what}: the instantiation returned NULL: {log:#?}");
            let warnings: Vec<_> = log.iter().filter(|r| r.status >= WARNING).collect();
            if text.is_empty() {
                assert!(warnings.is_empty(), "{what}: {log:#?}");
            } else {
                bump(&h.tally.warnings);
                assert!(
                    warnings.len() == 1 && warnings[0].status == WARNING && warnings[0].text().contains(text),
                    "{what}: expected one warning {text:?}: {log:#?}"
                );
            }
            let me = args.kind == Kind::Me;
            let inst = Instance3::adopt(fmu, c, sink, me);
            if !args.logger {
                // Refused calls have nowhere to log: they must not crash.
                assert_eq!(inst.do_step(0.0, h.fut.h).0, ERROR, "{what}");
                assert_eq!(inst.reset(), OK, "{what}");
            }
            if me {
                // The Model Exchange reference run, twice: the instance works.
                let a = me_run(h, &inst, 0, &what);
                expect_ok(inst.reset(), &inst, &what);
                assert!(me_run(h, &inst, 0, &what) == a, "{what}: the Model Exchange run differs after fmi3Reset");
            } else {
                let rows = run_from(h.fut, &inst, 0, &what);
                assert!(rows == h.reference, "{what}: the run differs from the reference");
            }
            bump(&h.tally.resets);
            let log = inst.free();
            assert!(log.iter().all(|r| record_problem3(r).is_none()), "{what}: {log:#?}");
        }
        other => unreachable!("{other:?}"),
    }
}

// ---- custom rows -------------------------------------------------------------------------

fn free_in_every_state(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    for state in STATES {
        let name = format!("{}.free-{}", h.fut.id, state.name());
        let inst = h.fmu().instantiate(&name, true);
        bump(&h.tally.instances);
        reach(h.fut, &inst, state);
        let log = inst.free();
        bump(&h.tally.calls);
        assert!(log.iter().all(|r| record_problem3(r).is_none() && r.status == OK), "{name}: {log:#?}");
        assert!(log.iter().any(|r| r.text().contains(case.expect.log)), "{name}: {log:#?}");
    }
}

fn terminate_after_instantiate(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    let name = format!("{}.terminate-early", h.fut.id);
    let inst = h.fmu().instantiate(&name, true);
    bump(&h.tally.instances);
    let _ = inst.take_log();
    let st = inst.terminate();
    let log = checked_log(&inst, &name);
    assert_eq!(st, OK, "{name}: {log:#?}");
    assert!(log.iter().any(|r| r.text().contains(case.expect.log)), "{name}: {log:#?}");
    let log = inst.free();
    add(&h.tally.calls, 2);
    assert!(log.iter().all(|r| r.status == OK && record_problem3(r).is_none()), "{name}: {log:#?}");
}

fn version(h: &Harness<'_>, _other: &Harness<'_>, _case: &Case) {
    // SAFETY: a static string.
    assert!(unsafe { CStr::from_ptr((h.fmu().api.get_version)()) } == c"3.0");
    bump(&h.tally.calls);
}

/// One FMI 3.0 instance function, called on `c` with arguments that are valid apart from the
/// instance (NULL, or one of the other standard): the FMU must refuse before it looks at
/// anything else.
type Call3 = (&'static str, fn(&fmu_host::raw3::Functions3, *mut c_void, &Harness<'_>) -> u32);

/// Every FMI 3.0 function that takes an instance, but fmi3FreeInstance.
fn instance_functions3() -> Vec<Call3> {
    // SAFETY (every call): `c` is NULL or an instance the FMU must refuse before it reads any
    // other argument; the other pointers are valid anyway.
    vec![
        ("fmi3SetDebugLogging", |f, c, _| unsafe { (f.set_debug_logging)(c, true, 0, std::ptr::null()) }),
        ("fmi3EnterInitializationMode", |f, c, _| unsafe {
            (f.enter_initialization_mode)(c, false, 0.0, 0.0, false, 0.0)
        }),
        ("fmi3ExitInitializationMode", |f, c, _| unsafe { (f.exit_initialization_mode)(c) }),
        ("fmi3EnterEventMode", |f, c, _| unsafe { (f.enter_event_mode)(c) }),
        ("fmi3Terminate", |f, c, _| unsafe { (f.terminate)(c) }),
        ("fmi3Reset", |f, c, _| unsafe { (f.reset)(c) }),
        ("fmi3GetFloat32", |f, c, _| unsafe { (f.get_float32)(c, [0].as_ptr(), 1, [0f32].as_mut_ptr(), 1) }),
        ("fmi3GetFloat64", |f, c, _| unsafe { (f.get_float64)(c, [0].as_ptr(), 1, [0f64].as_mut_ptr(), 1) }),
        ("fmi3GetInt8", |f, c, _| unsafe { (f.get_int8)(c, [0].as_ptr(), 1, [0i8].as_mut_ptr(), 1) }),
        ("fmi3GetUInt8", |f, c, _| unsafe { (f.get_uint8)(c, [0].as_ptr(), 1, [0u8].as_mut_ptr(), 1) }),
        ("fmi3GetInt16", |f, c, _| unsafe { (f.get_int16)(c, [0].as_ptr(), 1, [0i16].as_mut_ptr(), 1) }),
        ("fmi3GetUInt16", |f, c, _| unsafe { (f.get_uint16)(c, [0].as_ptr(), 1, [0u16].as_mut_ptr(), 1) }),
        ("fmi3GetInt32", |f, c, _| unsafe { (f.get_int32)(c, [0].as_ptr(), 1, [0i32].as_mut_ptr(), 1) }),
        ("fmi3GetUInt32", |f, c, _| unsafe { (f.get_uint32)(c, [0].as_ptr(), 1, [0u32].as_mut_ptr(), 1) }),
        ("fmi3GetInt64", |f, c, _| unsafe { (f.get_int64)(c, [0].as_ptr(), 1, [0i64].as_mut_ptr(), 1) }),
        ("fmi3GetUInt64", |f, c, _| unsafe { (f.get_uint64)(c, [0].as_ptr(), 1, [0u64].as_mut_ptr(), 1) }),
        ("fmi3GetBoolean", |f, c, _| unsafe { (f.get_boolean)(c, [0].as_ptr(), 1, [false].as_mut_ptr(), 1) }),
        ("fmi3GetString", |f, c, _| unsafe { (f.get_string)(c, [0].as_ptr(), 1, [std::ptr::null()].as_mut_ptr(), 1) }),
        ("fmi3GetBinary", |f, c, _| unsafe {
            (f.get_binary)(c, [0].as_ptr(), 1, [0usize].as_mut_ptr(), [std::ptr::null()].as_mut_ptr(), 1)
        }),
        ("fmi3GetClock", |f, c, _| unsafe { (f.get_clock)(c, [0].as_ptr(), 1, [false].as_mut_ptr()) }),
        ("fmi3SetFloat32", |f, c, _| unsafe { (f.set_float32)(c, [0].as_ptr(), 1, [0f32].as_ptr(), 1) }),
        ("fmi3SetFloat64", |f, c, _| unsafe { (f.set_float64)(c, [0].as_ptr(), 1, [0f64].as_ptr(), 1) }),
        ("fmi3SetInt8", |f, c, _| unsafe { (f.set_int8)(c, [0].as_ptr(), 1, [0i8].as_ptr(), 1) }),
        ("fmi3SetUInt8", |f, c, _| unsafe { (f.set_uint8)(c, [0].as_ptr(), 1, [0u8].as_ptr(), 1) }),
        ("fmi3SetInt16", |f, c, _| unsafe { (f.set_int16)(c, [0].as_ptr(), 1, [0i16].as_ptr(), 1) }),
        ("fmi3SetUInt16", |f, c, _| unsafe { (f.set_uint16)(c, [0].as_ptr(), 1, [0u16].as_ptr(), 1) }),
        ("fmi3SetInt32", |f, c, _| unsafe { (f.set_int32)(c, [0].as_ptr(), 1, [0i32].as_ptr(), 1) }),
        ("fmi3SetUInt32", |f, c, _| unsafe { (f.set_uint32)(c, [0].as_ptr(), 1, [0u32].as_ptr(), 1) }),
        ("fmi3SetInt64", |f, c, _| unsafe { (f.set_int64)(c, [0].as_ptr(), 1, [0i64].as_ptr(), 1) }),
        ("fmi3SetUInt64", |f, c, _| unsafe { (f.set_uint64)(c, [0].as_ptr(), 1, [0u64].as_ptr(), 1) }),
        ("fmi3SetBoolean", |f, c, _| unsafe { (f.set_boolean)(c, [0].as_ptr(), 1, [false].as_ptr(), 1) }),
        ("fmi3SetString", |f, c, _| unsafe { (f.set_string)(c, [0].as_ptr(), 1, [c"".as_ptr()].as_ptr(), 1) }),
        ("fmi3SetBinary", |f, c, _| unsafe {
            (f.set_binary)(c, [0].as_ptr(), 1, [0usize].as_ptr(), [std::ptr::null()].as_ptr(), 1)
        }),
        ("fmi3SetClock", |f, c, _| unsafe { (f.set_clock)(c, [0].as_ptr(), 1, [false].as_ptr()) }),
        ("fmi3GetNumberOfVariableDependencies", |f, c, _| unsafe {
            (f.get_number_of_variable_dependencies)(c, 0, &mut 0)
        }),
        ("fmi3GetVariableDependencies", |f, c, _| unsafe {
            (f.get_variable_dependencies)(
                c,
                0,
                [0].as_mut_ptr(),
                [0].as_mut_ptr(),
                [0].as_mut_ptr(),
                [0].as_mut_ptr(),
                1,
            )
        }),
        ("fmi3GetFMUState", |f, c, _| {
            let mut s: State = std::ptr::null_mut();
            let st = unsafe { (f.get_fmu_state)(c, &mut s) };
            assert!(s.is_null(), "fmi3GetFMUState returned a state for a refused instance");
            st
        }),
        ("fmi3SetFMUState", |f, c, h| unsafe { (f.set_fmu_state)(c, h.saved) }),
        ("fmi3FreeFMUState", |f, c, h| {
            let mut s = h.temp_state();
            let st = unsafe { (f.free_fmu_state)(c, &mut s) };
            h.drop_state(s);
            st
        }),
        ("fmi3SerializedFMUStateSize", |f, c, h| unsafe { (f.serialized_fmu_state_size)(c, h.saved, &mut 0) }),
        ("fmi3SerializeFMUState", |f, c, h| {
            let mut b = vec![0u8; h.bytes.len()];
            unsafe { (f.serialize_fmu_state)(c, h.saved, b.as_mut_ptr(), b.len()) }
        }),
        ("fmi3DeserializeFMUState", |f, c, h| {
            let mut s: State = std::ptr::null_mut();
            let st = unsafe { (f.deserialize_fmu_state)(c, h.bytes.as_ptr(), h.bytes.len(), &mut s) };
            assert!(s.is_null(), "fmi3DeserializeFMUState returned a state for a refused instance");
            st
        }),
        ("fmi3GetDirectionalDerivative", |f, c, _| unsafe {
            (f.get_directional_derivative)(
                c,
                [0].as_ptr(),
                1,
                [0].as_ptr(),
                1,
                [1.0].as_ptr(),
                1,
                [0.0].as_mut_ptr(),
                1,
            )
        }),
        ("fmi3GetAdjointDerivative", |f, c, _| unsafe {
            (f.get_adjoint_derivative)(c, [0].as_ptr(), 1, [0].as_ptr(), 1, [1.0].as_ptr(), 1, [0.0].as_mut_ptr(), 1)
        }),
        ("fmi3EnterConfigurationMode", |f, c, _| unsafe { (f.enter_configuration_mode)(c) }),
        ("fmi3ExitConfigurationMode", |f, c, _| unsafe { (f.exit_configuration_mode)(c) }),
        ("fmi3GetIntervalDecimal", |f, c, _| unsafe {
            (f.get_interval_decimal)(c, [0].as_ptr(), 1, [0.0].as_mut_ptr(), [0].as_mut_ptr())
        }),
        ("fmi3GetIntervalFraction", |f, c, _| unsafe {
            (f.get_interval_fraction)(c, [0].as_ptr(), 1, [0].as_mut_ptr(), [0].as_mut_ptr(), [0].as_mut_ptr())
        }),
        ("fmi3GetShiftDecimal", |f, c, _| unsafe { (f.get_shift_decimal)(c, [0].as_ptr(), 1, [0.0].as_mut_ptr()) }),
        ("fmi3GetShiftFraction", |f, c, _| unsafe {
            (f.get_shift_fraction)(c, [0].as_ptr(), 1, [0].as_mut_ptr(), [0].as_mut_ptr())
        }),
        ("fmi3SetIntervalDecimal", |f, c, _| unsafe { (f.set_interval_decimal)(c, [0].as_ptr(), 1, [0.0].as_ptr()) }),
        ("fmi3SetIntervalFraction", |f, c, _| unsafe {
            (f.set_interval_fraction)(c, [0].as_ptr(), 1, [0].as_ptr(), [1].as_ptr())
        }),
        ("fmi3SetShiftDecimal", |f, c, _| unsafe { (f.set_shift_decimal)(c, [0].as_ptr(), 1, [0.0].as_ptr()) }),
        ("fmi3SetShiftFraction", |f, c, _| unsafe {
            (f.set_shift_fraction)(c, [0].as_ptr(), 1, [0].as_ptr(), [1].as_ptr())
        }),
        ("fmi3EvaluateDiscreteStates", |f, c, _| unsafe { (f.evaluate_discrete_states)(c) }),
        ("fmi3UpdateDiscreteStates", |f, c, _| {
            let (mut a, mut b, mut d, mut e, mut g, mut t) = (false, false, false, false, false, 0.0);
            unsafe { (f.update_discrete_states)(c, &mut a, &mut b, &mut d, &mut e, &mut g, &mut t) }
        }),
        ("fmi3EnterContinuousTimeMode", |f, c, _| unsafe { (f.enter_continuous_time_mode)(c) }),
        ("fmi3CompletedIntegratorStep", |f, c, _| unsafe {
            (f.completed_integrator_step)(c, true, &mut false, &mut false)
        }),
        ("fmi3SetTime", |f, c, _| unsafe { (f.set_time)(c, 0.0) }),
        ("fmi3SetContinuousStates", |f, c, _| unsafe { (f.set_continuous_states)(c, [0.0; 17].as_ptr(), 17) }),
        ("fmi3GetContinuousStateDerivatives", |f, c, _| unsafe {
            (f.get_continuous_state_derivatives)(c, [0.0; 17].as_mut_ptr(), 17)
        }),
        ("fmi3GetEventIndicators", |f, c, _| unsafe { (f.get_event_indicators)(c, [0.0; 3].as_mut_ptr(), 3) }),
        ("fmi3GetContinuousStates", |f, c, _| unsafe { (f.get_continuous_states)(c, [0.0; 17].as_mut_ptr(), 17) }),
        ("fmi3GetNominalsOfContinuousStates", |f, c, _| unsafe {
            (f.get_nominals_of_continuous_states)(c, [0.0; 17].as_mut_ptr(), 17)
        }),
        ("fmi3GetNumberOfEventIndicators", |f, c, _| unsafe { (f.get_number_of_event_indicators)(c, &mut 0) }),
        ("fmi3GetNumberOfContinuousStates", |f, c, _| unsafe { (f.get_number_of_continuous_states)(c, &mut 0) }),
        ("fmi3EnterStepMode", |f, c, _| unsafe { (f.enter_step_mode)(c) }),
        ("fmi3GetOutputDerivatives", |f, c, _| unsafe {
            (f.get_output_derivatives)(c, [0].as_ptr(), 1, [1].as_ptr(), [0.0].as_mut_ptr(), 1)
        }),
        ("fmi3DoStep", |f, c, _| {
            let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
            unsafe { (f.do_step)(c, 0.0, 1e-3, true, &mut a, &mut b, &mut d, &mut t) }
        }),
        ("fmi3ActivateModelPartition", |f, c, _| unsafe { (f.activate_model_partition)(c, 0, 0.0) }),
    ]
}

fn null_instance(h: &Harness<'_>, _other: &Harness<'_>, _case: &Case) {
    let f = &h.fmu().api;
    let calls = instance_functions3();
    assert_eq!(
        calls.len(),
        fmu_host::raw3::FUNCTION_COUNT3 - 5,
        "every FMI 3.0 function but the 4 without an instance and fmi3FreeInstance"
    );
    for (name, call) in calls {
        let st = call(f, std::ptr::null_mut(), h);
        assert_eq!(st, ERROR, "{} {name}(NULL, ...) returned {}", h.fut.id, status_name3(st));
        bump(&h.tally.calls);
        bump(&h.tally.errors);
    }
    // SAFETY: defined to do nothing.
    unsafe { (f.free_instance)(std::ptr::null_mut()) };
    bump(&h.tally.calls);
}

fn null_values_each_type(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    type Typed = (&'static str, fn(&Ctx<'_, '_>) -> u32);
    // SAFETY (all): `c` is live; the values are NULL with nValues = 1, refused before use.
    let calls: [Typed; 24] = [
        ("fmi3GetFloat32", |x| unsafe { (x.api().get_float32)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetInt8", |x| unsafe { (x.api().get_int8)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetUInt8", |x| unsafe { (x.api().get_uint8)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetInt16", |x| unsafe { (x.api().get_int16)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetUInt16", |x| unsafe { (x.api().get_uint16)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetInt32", |x| unsafe { (x.api().get_int32)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetUInt32", |x| unsafe { (x.api().get_uint32)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetInt64", |x| unsafe { (x.api().get_int64)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetUInt64", |x| unsafe { (x.api().get_uint64)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetString", |x| unsafe { (x.api().get_string)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), 1) }),
        ("fmi3GetBinary", |x| unsafe {
            (x.api().get_binary)(x.c(), std::ptr::null(), 0, std::ptr::null_mut(), std::ptr::null_mut(), 1)
        }),
        ("fmi3GetClock", |x| unsafe { (x.api().get_clock)(x.c(), &x.output().0, 1, std::ptr::null_mut()) }),
        ("fmi3SetFloat32", |x| unsafe { (x.api().set_float32)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetInt8", |x| unsafe { (x.api().set_int8)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetUInt8", |x| unsafe { (x.api().set_uint8)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetInt16", |x| unsafe { (x.api().set_int16)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetUInt16", |x| unsafe { (x.api().set_uint16)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetInt32", |x| unsafe { (x.api().set_int32)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetUInt32", |x| unsafe { (x.api().set_uint32)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetInt64", |x| unsafe { (x.api().set_int64)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetUInt64", |x| unsafe { (x.api().set_uint64)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetString", |x| unsafe { (x.api().set_string)(x.c(), std::ptr::null(), 0, std::ptr::null(), 1) }),
        ("fmi3SetBinary", |x| unsafe {
            (x.api().set_binary)(x.c(), std::ptr::null(), 0, std::ptr::null(), std::ptr::null(), 1)
        }),
        ("fmi3SetClock", |x| unsafe { (x.api().set_clock)(x.c(), &x.output().0, 1, std::ptr::null()) }),
    ];
    for (function, call) in calls {
        let text = fill(case.expect.log, &[("function", function.to_string())]);
        checked(h, other, &format!("{}-{function}", case.id), case.state, Want::Error, &text, call);
    }
}

fn misaligned_vrs(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    checked(h, other, case.id, case.state, Want::Error, case.expect.log, |x| {
        let (vr, n) = x.output();
        // The value reference's bytes 1 byte past a 4-byte boundary.
        let mut store = [0u32; 3];
        let p = store.as_mut_ptr().cast::<u8>().wrapping_add(1);
        // SAFETY: `p` and the 4 bytes after it are within `store`.
        unsafe { std::ptr::copy_nonoverlapping(vr.to_ne_bytes().as_ptr(), p, 4) };
        let mut v = vec![0.0; n];
        // SAFETY: `c` is live; the FMU must refuse the misaligned array before reading it.
        unsafe { (x.api().get_float64)(x.c(), p.cast::<u32>(), 1, v.as_mut_ptr(), n) }
    });
}

fn null_step_out(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    for (k, arg) in
        ["eventHandlingNeeded", "terminateSimulation", "earlyReturn", "lastSuccessfulTime"].into_iter().enumerate()
    {
        let text = fill(case.expect.log, &[("argument", arg.to_string())]);
        let what = format!("{} {arg} [{}]", case.id, h.fut.id);
        let unwritten = Cell::new(false);
        sub_case(
            h,
            other,
            &format!("{}-{arg}", case.id),
            case.state,
            |x| {
                let mut b = [UNWRITTEN; 3];
                let mut last = f64::from_bits(0x7ff8_dead_beef_0001);
                let base = b.as_mut_ptr();
                let p = |i: usize| if i == k { std::ptr::null_mut() } else { base.wrapping_add(i).cast::<bool>() };
                let (p0, p1, p2) = (p(0), p(1), p(2));
                let pl: *mut f64 = if k == 3 { std::ptr::null_mut() } else { &mut last };
                // SAFETY: `c` is live; each out argument NULL or writable.
                let st = unsafe { (x.api().do_step)(x.c(), x.t(), x.step(), true, p0, p1, p2, pl) };
                unwritten.set(b == [UNWRITTEN; 3] && last.to_bits() == 0x7ff8_dead_beef_0001);
                st
            },
            |st, log, _| verify(&what, st, log, Want::Error, &text),
        );
        assert!(unwritten.get(), "{what}: a refused fmi3DoStep wrote its other out arguments");
    }
}

fn time_read(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let what = format!("{} [{}]", case.id, h.fut.id);
    sub_case(
        h,
        other,
        case.id,
        case.state,
        |x| {
            let (vr, n) = x.output();
            let mut v = vec![f64::NAN; 1 + n];
            let vrs = [x.time_vr(), vr];
            // SAFETY: `c` is live; the arrays have the lengths passed.
            let st = unsafe { (x.api().get_float64)(x.c(), vrs.as_ptr(), 2, v.as_mut_ptr(), 1 + n) };
            let (st2, alone) = x.inst.get_f64(&[vr]);
            assert_eq!(st2, OK);
            assert_eq!(v[0].to_bits(), x.t().to_bits(), "{what}: time = {} at t_K = {}", v[0], x.t());
            assert!(v[1..].iter().zip(&alone).all(|(a, b)| a.to_bits() == b.to_bits()), "{what}: {v:?} vs {alone:?}");
            st
        },
        |st, log, _| verify(&what, st, log, Want::Ok, ""),
    );
}

fn time_as_int32(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let text = fill(case.expect.log, &[("time", h.fmu().time_vr.to_string())]);
    checked(h, other, case.id, case.state, Want::Error, &text, |x| {
        let vr = x.time_vr();
        let mut v = [0i32];
        // SAFETY: `c` is live; one value reference, one value.
        unsafe { (x.api().get_int32)(x.c(), &vr, 1, v.as_mut_ptr(), 1) }
    });
}

fn z_rows(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let e = case.expect_for(h);
    match h.fmu().z_vr {
        Some(z) => {
            let n = h.fmu().n_event_indicators;
            let what = format!("{} read [{}]", case.id, h.fut.id);
            sub_case(
                h,
                other,
                &format!("{}-read", case.id),
                case.state,
                |x| {
                    let (st, v) = x.inst.get_f64(&[z]);
                    assert!(v.len() == n && v.iter().all(|x| x.is_finite()), "{what}: z = {v:?}");
                    st
                },
                |st, log, _| verify(&what, st, log, Want::Ok, ""),
            );
            checked(h, other, &format!("{}-set", case.id), case.state, Want::Error, e.log, move |x| {
                set_n(x, &[z], &vec![0.0; n])
            });
        }
        None => {
            checked(h, other, case.id, case.state, Want::Error, e.log, |x| get_n(x, &[x.time_vr() + 1], 3));
        }
    }
}

/// The getter and setter of one FMI 3.0 type, each called as `(x, value references,
/// nValues)` over 8-byte aligned storage (the Clock functions take no `nValues`).
struct Typed {
    ty: &'static str,
    get_name: &'static str,
    set_name: &'static str,
    get: fn(&Ctx<'_, '_>, &[u32], usize) -> u32,
    set: fn(&Ctx<'_, '_>, &[u32], usize) -> u32,
}

/// Every FMI 3.0 type but Float64.
fn typed_calls() -> Vec<Typed> {
    macro_rules! pair {
        ($t:literal, $get:ident, $set:ident) => {
            Typed {
                ty: $t,
                get_name: concat!("fmi3Get", $t),
                set_name: concat!("fmi3Set", $t),
                get: |x, vrs, n| {
                    let mut store = vec![0u64; n.max(1)];
                    // SAFETY: `c` is live; `store` has room for `n` values of any type.
                    unsafe { (x.api().$get)(x.c(), vrs.as_ptr(), vrs.len(), store.as_mut_ptr().cast(), n) }
                },
                set: |x, vrs, n| {
                    let store = vec![0u64; n.max(1)];
                    // SAFETY: as above.
                    unsafe { (x.api().$set)(x.c(), vrs.as_ptr(), vrs.len(), store.as_ptr().cast(), n) }
                },
            }
        };
    }
    vec![
        pair!("Float32", get_float32, set_float32),
        pair!("Int8", get_int8, set_int8),
        pair!("UInt8", get_uint8, set_uint8),
        pair!("Int16", get_int16, set_int16),
        pair!("UInt16", get_uint16, set_uint16),
        pair!("Int32", get_int32, set_int32),
        pair!("UInt32", get_uint32, set_uint32),
        pair!("Int64", get_int64, set_int64),
        pair!("UInt64", get_uint64, set_uint64),
        pair!("Boolean", get_boolean, set_boolean),
        pair!("String", get_string, set_string),
        Typed {
            ty: "Binary",
            get_name: "fmi3GetBinary",
            set_name: "fmi3SetBinary",
            get: |x, vrs, n| {
                let mut store = vec![0u64; n.max(1)];
                let mut sizes = vec![0usize; n.max(1)];
                // SAFETY: `c` is live; `store` and `sizes` have `n` elements.
                unsafe {
                    (x.api().get_binary)(
                        x.c(),
                        vrs.as_ptr(),
                        vrs.len(),
                        sizes.as_mut_ptr(),
                        store.as_mut_ptr().cast(),
                        n,
                    )
                }
            },
            set: |x, vrs, n| {
                let store = vec![0u64; n.max(1)];
                let sizes = vec![0usize; n.max(1)];
                // SAFETY: as above.
                unsafe {
                    (x.api().set_binary)(x.c(), vrs.as_ptr(), vrs.len(), sizes.as_ptr(), store.as_ptr().cast(), n)
                }
            },
        },
        Typed {
            ty: "Clock",
            get_name: "fmi3GetClock",
            set_name: "fmi3SetClock",
            get: |x, vrs, _| {
                let mut store = vec![0u64; vrs.len().max(1)];
                // SAFETY: `c` is live; room for one clock per value reference.
                unsafe { (x.api().get_clock)(x.c(), vrs.as_ptr(), vrs.len(), store.as_mut_ptr().cast()) }
            },
            set: |x, vrs, _| {
                let store = vec![0u64; vrs.len().max(1)];
                // SAFETY: as above.
                unsafe { (x.api().set_clock)(x.c(), vrs.as_ptr(), vrs.len(), store.as_ptr().cast()) }
            },
        },
    ]
}

fn each_type_mismatch(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let fmu = h.fmu();
    let out = h.fut.out_f64[0];
    let (name, n) = (fmu.var3(out).name.clone(), fmu.var3(out).len);
    for t in typed_calls() {
        let why = if matches!(t.ty, "Int32" | "Boolean") {
            format!(", not of type {}", t.ty)
        } else {
            format!("; this FMU has no {} variables", t.ty)
        };
        for (function, call) in [(t.get_name, t.get), (t.set_name, t.set)] {
            let pairs = [
                ("function", function.to_string()),
                ("vr", out.to_string()),
                ("type", "Float64".into()),
                ("name", name.clone()),
                ("why", why.clone()),
            ];
            let text = fill(case.expect.log, &pairs);
            checked(h, other, &format!("{}-{function}", case.id), case.state, Want::Error, &text, move |x| {
                call(x, &[out], n)
            });
        }
    }
    // Float64 with a Boolean variable.
    let b = fmu.vars.iter().find(|v| fmu.first(v.vr).ty == VarType::Boolean).expect("a Boolean variable");
    let (bvr, bn, bname) = (b.vr, b.len, b.name.clone());
    let float64: [(&str, fn(&Ctx<'_, '_>, u32, usize) -> u32); 2] = [
        ("fmi3GetFloat64", |x, vr, n| get_n(x, &[vr], n)),
        ("fmi3SetFloat64", |x, vr, n| set_n(x, &[vr], &vec![0.0; n])),
    ];
    for (function, call) in float64 {
        let pairs = [
            ("function", function.to_string()),
            ("vr", bvr.to_string()),
            ("type", "Boolean".into()),
            ("name", bname.clone()),
            ("why", ", not of type Float64".into()),
        ];
        let text = fill(case.expect.log, &pairs);
        checked(h, other, &format!("{}-{function}", case.id), case.state, Want::Error, &text, move |x| {
            call(x, bvr, bn)
        });
    }
}

/// The FMI 3.0 variables whose first table entry passes `keep`.
fn vars_where(h: &Harness<'_>, keep: impl Fn(&fmu_runtime::vars::Variable) -> bool) -> Vec<Variable3> {
    let fmu = h.fmu();
    fmu.vars.iter().filter(|v| keep(fmu.first(v.vr))).cloned().collect()
}

/// Sets the variable `v` to `values` with the setter of its type (Booleans as 0/1 bytes).
fn set_var(x: &Ctx<'_, '_>, v: &Variable3, values: &[f64]) -> u32 {
    match x.h.fmu().first(v.vr).ty {
        VarType::Real => set_n(x, &[v.vr], values),
        VarType::Boolean => {
            let bytes: Vec<u8> = values.iter().map(|&b| u8::from(b != 0.0)).collect();
            x.inst.set_bool_bytes(&[v.vr], &bytes)
        }
        VarType::Integer => {
            let ints: Vec<i32> = values.iter().map(|&i| i as i32).collect();
            // SAFETY: `c` is live; the arrays have the lengths passed.
            unsafe { (x.api().set_int32)(x.c(), &v.vr, 1, ints.as_ptr(), ints.len()) }
        }
    }
}

/// The start values of `v`'s elements.
fn starts(h: &Harness<'_>, v: &Variable3) -> Vec<f64> {
    h.fmu().table[v.elements()].iter().map(|e| e.start).collect()
}

/// The current values of `v` (in a state where it can be read).
fn current(x: &Ctx<'_, '_>, v: &Variable3) -> Vec<f64> {
    match x.h.fmu().first(v.vr).ty {
        VarType::Boolean => {
            let (st, b) = x.inst.get_bool(&[v.vr]);
            assert_eq!(st, OK, "{:#?}", x.inst.take_log());
            b.iter().map(|&b| f64::from(b)).collect()
        }
        _ => {
            let (st, r) = x.inst.get_f64(&[v.vr]);
            assert_eq!(st, OK, "{:#?}", x.inst.take_log());
            r
        }
    }
}

fn var_pairs(h: &Harness<'_>, v: &Variable3) -> Vec<(&'static str, String)> {
    let e = h.fmu().first(v.vr);
    vec![
        ("vr", v.vr.to_string()),
        ("element", e.name.to_string()),
        ("variability", e.variability.as_str().to_string()),
        ("causality", e.causality.as_str().to_string()),
    ]
}

fn each_computed_set(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let vars = vars_where(h, |e| matches!(e.causality, Causality::Output | Causality::Local));
    assert!(!vars.is_empty(), "{}: no outputs", h.fut.id);
    for v in vars {
        let text = fill(case.expect.log, &var_pairs(h, &v));
        let values = starts(h, &v);
        checked(h, other, &format!("{}-{}", case.id, v.name), case.state, Want::Error, &text, |x| {
            set_var(x, &v, &values)
        });
    }
}

fn each_fixed_after_init(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let vars = vars_where(h, |e| e.causality == Causality::Parameter && e.variability == Variability::Fixed);
    assert!(!vars.is_empty(), "{}: no fixed parameters", h.fut.id);
    for v in vars {
        let text = fill(case.expect.log, &var_pairs(h, &v));
        let values = starts(h, &v);
        checked(h, other, &format!("{}-{}", case.id, v.name), case.state, Want::Error, &text, |x| {
            set_var(x, &v, &values)
        });
    }
}

fn each_tunable_in_step(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let vars = vars_where(h, |e| e.causality == Causality::Parameter && e.variability == Variability::Tunable);
    assert!(!vars.is_empty(), "{}: no tunable parameters", h.fut.id);
    for v in vars {
        checked(h, other, &format!("{}-{}", case.id, v.name), case.state, Want::Ok, "", |x| {
            let now = current(x, &v);
            set_var(x, &v, &now)
        });
    }
}

fn each_nonfinite(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let vars =
        vars_where(h, |e| e.ty == VarType::Real && matches!(e.causality, Causality::Input | Causality::Parameter));
    for v in vars {
        let fixed = h.fmu().first(v.vr).variability == Variability::Fixed;
        let state = if fixed { Reach::I } else { Reach::S };
        let mut positions = vec![0, v.len - 1];
        positions.dedup();
        for k in positions {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut values = starts(h, &v);
                values[k] = bad;
                let element = h.fmu().table[v.vr as usize + k].name;
                let text = fill(
                    case.expect.log,
                    &[
                        ("vr", v.vr.to_string()),
                        ("k", k.to_string()),
                        ("element", element.into()),
                        ("value", format!("{bad}")),
                    ],
                );
                checked(h, other, &format!("{}-{}-{k}-{bad}", case.id, v.name), state, Want::Error, &text, |x| {
                    set_n(x, &[v.vr], &values)
                });
            }
        }
    }
}

fn each_out_of_range(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let vars = vars_where(h, |e| {
        (e.min.is_some() || e.max.is_some()) && matches!(e.causality, Causality::Input | Causality::Parameter)
    });
    assert!(!vars.is_empty(), "{}: no variable with a min or a max", h.fut.id);
    for v in vars {
        let e = h.fmu().first(v.vr);
        let state = if e.variability == Variability::Fixed { Reach::I } else { Reach::S };
        let bounds = [
            e.min.map(|lo| (lo - lo.abs().max(1.0), format!("below its min = {lo}"))),
            e.max.map(|hi| (hi + hi.abs().max(1.0), format!("above its max = {hi}"))),
        ];
        for (value, what) in bounds.into_iter().flatten() {
            let mut values = starts(h, &v);
            values[0] = value;
            let text = format!("valueReferences[0] = {}, values[0]: {} = {value} is {what}", v.vr, e.name);
            checked(h, other, &format!("{}-{}-{what}", case.id, v.name), state, Want::Error, &text, |x| {
                set_n(x, &[v.vr], &values)
            });
        }
    }
}

fn each_boolean_byte(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let vars =
        vars_where(h, |e| e.ty == VarType::Boolean && matches!(e.causality, Causality::Input | Causality::Parameter));
    assert!(!vars.is_empty(), "{}: no settable Boolean", h.fut.id);
    for v in vars {
        let what = format!("{} {} [{}]", case.id, v.name, h.fut.id);
        sub_case(
            h,
            other,
            &format!("{}-{}", case.id, v.name),
            case.state,
            |x| {
                let bytes: Vec<u8> = (0..v.len).map(|i| [2u8, 0x80, 0xff][i % 3]).collect();
                let st = x.inst.set_bool_bytes(&[v.vr], &bytes);
                assert_eq!(st, OK, "{what}: {:#?}", x.inst.take_log());
                let (st, back) = x.inst.get_bool(&[v.vr]);
                assert!(st == OK && back.iter().all(|&b| b == 1), "{what}: read back {back:?} ({st})");
                assert_eq!(x.inst.set_bool_bytes(&[v.vr], &vec![0; v.len]), OK);
                let (st, back) = x.inst.get_bool(&[v.vr]);
                assert!(st == OK && back.iter().all(|&b| b == 0), "{what}: read back {back:?} ({st})");
                st
            },
            |st, log, _| verify(&what, st, log, Want::Ok, ""),
        );
    }
}

/// `fmi3DoStep(t, h)` refused, with its out arguments: written, no event, `lastSuccessfulTime`
/// the unchanged time `t_K`.
fn refused_step(h: &Harness<'_>, other: &Harness<'_>, label: &str, text: &str, t: f64, step: f64) {
    let what = format!("{label} [{}]", h.fut.id);
    let out = Cell::new(None);
    sub_case(
        h,
        other,
        label,
        Reach::S,
        |x| {
            let (st, o) = x.inst.do_step(t, step);
            out.set(Some(o));
            st
        },
        |st, log, _| verify(&what, st, log, Want::Error, text),
    );
    let o = out.get().expect("the step ran");
    let t_k = h.fut.t(K);
    assert!(
        o.event_handling_needed == 0
            && o.terminate_simulation == 0
            && o.early_return == 0
            && o.last_successful_time.to_bits() == t_k.to_bits(),
        "{what}: out arguments of a refused fmi3DoStep {o:?} (expected lastSuccessfulTime = {t_k})"
    );
}

fn bad_step_sizes(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let t = h.fut.t(K);
    for step in [0.0, -0.0, -h.fut.h, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let text = fill(case.expect.log, &[("h", format!("{step}"))]);
        refused_step(h, other, &format!("{}-{step}", case.id), &text, t, step);
    }
}

fn bad_communication_points(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let t_k = h.fut.t(K);
    for t in [t_k + h.fut.h, t_k - h.fut.h, 0.0, f64::NAN] {
        let text = fill(case.expect.log, &[("t", format!("{t}"))]);
        refused_step(h, other, &format!("{}-{t}", case.id), &text, t, h.fut.h);
    }
}

fn past_stop_time(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    let fut = h.fut;
    let name = format!("{}.{}", fut.id, case.id);
    let inst = h.fmu().instantiate(&name, false);
    bump(&h.tally.instances);
    expect_ok(inst.enter_init(None, 0.0, Some(fut.t(K) + fut.h / 2.0)), &inst, "enter");
    set_inputs(fut, &inst, 0, &name);
    expect_ok(inst.exit_init(), &inst, "exit");
    for i in 0..K {
        if i > 0 {
            set_inputs(fut, &inst, i, &name);
        }
        step_ok(&inst, fut.t(i), fut.h, "step");
    }
    let _ = inst.take_log();
    let (st, out) = inst.do_step(fut.t(K), fut.h);
    let log = checked_log(&inst, &name);
    bump(&h.tally.calls);
    bump(&h.tally.errors);
    verify(&name, st, &log, Want::Error, case.expect.log);
    assert_eq!(out.last_successful_time.to_bits(), fut.t(K).to_bits(), "{name}: {out:?}");
    h.recover(&inst, &name);
}

fn fmi2_state_into_fmi3(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let two = h.fmi2_instance(&format!("{}.fmi2", h.fut.id));
    let mut s2 = std::ptr::null_mut();
    assert_eq!(two.get_fmu_state(Some(&mut s2)), OK);
    checked(h, other, case.id, case.state, Want::Error, case.expect.log, |x| x.inst.set_fmu_state(s2));
    assert_eq!(two.free_fmu_state(Some(&mut s2)), OK);
}

fn fmi2_bytes_into_fmi3(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let two = h.fmi2_instance(&format!("{}.fmi2", h.fut.id));
    let mut s2 = std::ptr::null_mut();
    let mut size = 0;
    assert_eq!(two.get_fmu_state(Some(&mut s2)), OK);
    assert_eq!(two.serialized_fmu_state_size(s2, Some(&mut size)), OK);
    let mut bytes = vec![0u8; size];
    assert_eq!(two.serialize_fmu_state(s2, Some(&mut bytes), size), OK);
    assert_eq!(two.free_fmu_state(Some(&mut s2)), OK);
    checked(h, other, case.id, case.state, Want::Error, case.expect.log, |x| deserialize(x, &bytes));
}

fn fmi3_state_into_fmi2(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    let name = format!("{}.fmi2-state3", h.fut.id);
    let two = h.fmi2_instance(&name);
    bump(&h.tally.instances);
    let st = two.set_fmu_state(h.saved);
    let log = two.take_log();
    assert_eq!(st, ERROR, "{name}: fmi2SetFMUstate of an FMI 3.0 state: {log:#?}");
    assert!(log.iter().any(|r| r.status == ERROR && r.text().contains(case.expect.log)), "{name}: {log:#?}");
    assert!(log.iter().all(|r| record_problem(r, &name).is_none()), "{name}: {log:#?}");
    let mut s = std::ptr::null_mut();
    assert_eq!(two.deserialize_fmu_state(&h.bytes, Some(&mut s)), ERROR, "{name}: FMI 3.0 bytes into FMI 2.0");
    assert!(s.is_null());
    let log = two.take_log();
    assert!(
        log.iter().any(|r| r.status == ERROR && r.text().starts_with("fmi2DeSerializeFMUstate: ")),
        "{name}: {log:#?}"
    );
    add(&h.tally.calls, 2);
    add(&h.tally.errors, 2);
    // The FMI 2.0 instance goes on.
    assert_eq!(two.reset(), OK);
    two.initialize(None);
    assert_eq!(two.do_step(0.0, h.fut.h), OK, "{:#?}", two.take_log());
}

/// Every FMI 2.0 instance function but fmi2FreeInstance, with valid arguments apart from
/// the instance.
fn instance_functions2() -> Vec<(&'static str, fn(&fmu_runtime::ffi::Functions, *mut c_void, &Harness<'_>) -> u32)> {
    use fmu_runtime::ffi::fmi2EventInfo;
    // SAFETY (every call): `c` is an instance the FMU must refuse before it reads any other
    // argument; the other pointers are valid anyway.
    vec![
        ("fmi2SetDebugLogging", |f, c, _| unsafe { (f.set_debug_logging)(c, 1, 0, std::ptr::null()) }),
        ("fmi2SetupExperiment", |f, c, _| unsafe { (f.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0) }),
        ("fmi2EnterInitializationMode", |f, c, _| unsafe { (f.enter_initialization_mode)(c) }),
        ("fmi2ExitInitializationMode", |f, c, _| unsafe { (f.exit_initialization_mode)(c) }),
        ("fmi2Terminate", |f, c, _| unsafe { (f.terminate)(c) }),
        ("fmi2Reset", |f, c, _| unsafe { (f.reset)(c) }),
        ("fmi2GetReal", |f, c, _| unsafe { (f.get_real)(c, [0].as_ptr(), 1, [0.0].as_mut_ptr()) }),
        ("fmi2GetInteger", |f, c, _| unsafe { (f.get_integer)(c, [0].as_ptr(), 1, [0].as_mut_ptr()) }),
        ("fmi2GetBoolean", |f, c, _| unsafe { (f.get_boolean)(c, [0].as_ptr(), 1, [0].as_mut_ptr()) }),
        ("fmi2GetString", |f, c, _| unsafe { (f.get_string)(c, [0].as_ptr(), 1, [std::ptr::null()].as_mut_ptr()) }),
        ("fmi2SetReal", |f, c, _| unsafe { (f.set_real)(c, [0].as_ptr(), 1, [0.0].as_ptr()) }),
        ("fmi2SetInteger", |f, c, _| unsafe { (f.set_integer)(c, [0].as_ptr(), 1, [0].as_ptr()) }),
        ("fmi2SetBoolean", |f, c, _| unsafe { (f.set_boolean)(c, [0].as_ptr(), 1, [0].as_ptr()) }),
        ("fmi2SetString", |f, c, _| unsafe { (f.set_string)(c, [0].as_ptr(), 1, [c"".as_ptr()].as_ptr()) }),
        ("fmi2GetFMUstate", |f, c, _| {
            let mut s = std::ptr::null_mut();
            let st = unsafe { (f.get_fmu_state)(c, &mut s) };
            assert!(s.is_null(), "fmi2GetFMUstate returned a state for a refused instance");
            st
        }),
        ("fmi2SetFMUstate", |f, c, h| unsafe { (f.set_fmu_state)(c, h.saved) }),
        ("fmi2FreeFMUstate", |f, c, h| {
            let mut s = h.temp_state();
            let st = unsafe { (f.free_fmu_state)(c, &mut s) };
            h.drop_state(s);
            st
        }),
        ("fmi2SerializedFMUstateSize", |f, c, h| unsafe { (f.serialized_fmu_state_size)(c, h.saved, &mut 0) }),
        ("fmi2SerializeFMUstate", |f, c, h| {
            let mut b = vec![0 as std::ffi::c_char; h.bytes.len()];
            unsafe { (f.serialize_fmu_state)(c, h.saved, b.as_mut_ptr(), b.len()) }
        }),
        ("fmi2DeSerializeFMUstate", |f, c, h| {
            let mut s = std::ptr::null_mut();
            let st = unsafe { (f.deserialize_fmu_state)(c, h.bytes.as_ptr().cast(), h.bytes.len(), &mut s) };
            assert!(s.is_null(), "a state came back from a refused instance");
            st
        }),
        ("fmi2GetDirectionalDerivative", |f, c, _| unsafe {
            (f.get_directional_derivative)(c, [0].as_ptr(), 1, [0].as_ptr(), 1, [1.0].as_ptr(), [0.0].as_mut_ptr())
        }),
        ("fmi2EnterEventMode", |f, c, _| unsafe { (f.enter_event_mode)(c) }),
        ("fmi2NewDiscreteStates", |f, c, _| unsafe { (f.new_discrete_states)(c, &mut fmi2EventInfo::default()) }),
        ("fmi2EnterContinuousTimeMode", |f, c, _| unsafe { (f.enter_continuous_time_mode)(c) }),
        ("fmi2CompletedIntegratorStep", |f, c, _| unsafe { (f.completed_integrator_step)(c, 1, &mut 0, &mut 0) }),
        ("fmi2SetTime", |f, c, _| unsafe { (f.set_time)(c, 0.0) }),
        ("fmi2SetContinuousStates", |f, c, _| unsafe { (f.set_continuous_states)(c, [0.0; 17].as_ptr(), 17) }),
        ("fmi2GetDerivatives", |f, c, _| unsafe { (f.get_derivatives)(c, [0.0; 17].as_mut_ptr(), 17) }),
        ("fmi2GetEventIndicators", |f, c, _| unsafe { (f.get_event_indicators)(c, [0.0; 3].as_mut_ptr(), 3) }),
        ("fmi2GetContinuousStates", |f, c, _| unsafe { (f.get_continuous_states)(c, [0.0; 17].as_mut_ptr(), 17) }),
        ("fmi2GetNominalsOfContinuousStates", |f, c, _| unsafe {
            (f.get_nominals_of_continuous_states)(c, [0.0; 17].as_mut_ptr(), 17)
        }),
        ("fmi2SetRealInputDerivatives", |f, c, _| unsafe {
            (f.set_real_input_derivatives)(c, [0].as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
        }),
        ("fmi2GetRealOutputDerivatives", |f, c, _| unsafe {
            (f.get_real_output_derivatives)(c, [0].as_ptr(), 1, [1].as_ptr(), [0.0].as_mut_ptr())
        }),
        ("fmi2DoStep", |f, c, _| unsafe { (f.do_step)(c, 0.0, 1e-3, 1) }),
        ("fmi2CancelStep", |f, c, _| unsafe { (f.cancel_step)(c) }),
        ("fmi2GetStatus", |f, c, _| unsafe { (f.get_status)(c, 0, &mut 0) }),
        ("fmi2GetRealStatus", |f, c, _| unsafe { (f.get_real_status)(c, 2, &mut 0.0) }),
        ("fmi2GetIntegerStatus", |f, c, _| unsafe { (f.get_integer_status)(c, 1, &mut 0) }),
        ("fmi2GetBooleanStatus", |f, c, _| unsafe { (f.get_boolean_status)(c, 3, &mut 0) }),
        ("fmi2GetStringStatus", |f, c, _| unsafe { (f.get_string_status)(c, 1, &mut std::ptr::null()) }),
    ]
}

fn fmi2_functions_on_fmi3(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let calls = instance_functions2();
    assert_eq!(calls.len(), 44 - 4, "every FMI 2.0 function but the 3 without an instance and fmi2FreeInstance");
    for (function, call) in calls {
        let text = fill(case.expect.log, &[("function", function.to_string())]);
        checked(h, other, &format!("{}-{function}", case.id), case.state, Want::Error, &text, |x| {
            call(&x.h.fmu().api2, x.c(), x.h)
        });
    }
}

fn fmi3_functions_on_fmi2(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    for (function, call) in instance_functions3() {
        let name = format!("{}.{}-{function}", h.fut.id, case.id);
        let two = h.fmi2_instance(&name);
        bump(&h.tally.instances);
        let st = call(&h.fmu().api, two.c, h);
        let log = two.take_log();
        bump(&h.tally.calls);
        bump(&h.tally.errors);
        add(&h.tally.records, log.len());
        let text = fill(case.expect.log, &[("function", function.to_string())]);
        assert_eq!(st, ERROR, "{name}: returned {}: {log:#?}", status_name3(st));
        assert!(log.iter().any(|r| r.status == ERROR && r.text().contains(&text)), "{name}: no {text:?} in {log:#?}");
        assert!(log.iter().all(|r| record_problem(r, &name).is_none()), "{name}: {log:#?}");
        // The FMI 2.0 instance goes on after fmi2Reset.
        assert_eq!(two.reset(), OK, "{name}");
        two.initialize(None);
        assert_eq!(two.do_step(0.0, h.fut.h), OK, "{name}: {:#?}", two.take_log());
    }
}

fn free_across_standards(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    let fmu = h.fmu();
    // An FMI 3.0 instance freed by fmi2FreeInstance.
    let sink = Sink3::new();
    let (name, token, res) =
        (c"across3", CString::new(fmu.token.clone()).unwrap(), CString::new(fmu.resource_path.clone()).unwrap());
    let a = CsArgs {
        name: Some(name),
        token: Some(&token),
        resource_path: Some(&res),
        logging_on: true,
        env: sink.env(),
        logger: Some(log_message),
        ..CsArgs::default()
    };
    let c3 = fmu.instantiate_cs_with(&a);
    assert!(!c3.is_null());
    let _ = sink.take();
    // SAFETY: a live instance of this library, not used again.
    unsafe { (fmu.api2.free_instance)(c3) };
    let log = sink.take();
    assert!(log.iter().any(|r| r.text().contains("fmi3FreeInstance: freed")), "{} {log:#?}", case.expect.log);
    assert!(log.iter().all(|r| r.status == OK && record_problem3(r).is_none()), "{log:#?}");
    // An FMI 2.0 instance freed by fmi3FreeInstance.
    let lsink = fmu_host::recording::LogSink::new();
    let guid = CString::new(fmu.guid2.clone()).unwrap();
    let args = fmu_host::raw::InstantiateArgs {
        name: Some(c"across2"),
        guid: Some(&guid),
        logging_on: 1,
        ..fmu_host::raw::InstantiateArgs::new(fmu_host::recording::callbacks(&lsink))
    };
    let c2 = h.fmi2.instantiate_with(&args);
    assert!(!c2.is_null());
    let _ = lsink.take();
    // SAFETY: a live instance of this library, not used again.
    unsafe { (fmu.api.free_instance)(c2) };
    let log = lsink.take();
    assert!(log.iter().any(|r| r.text().contains("fmi2FreeInstance: freed")), "{log:#?}");
    assert!(log.iter().all(|r| r.status == OK), "{log:#?}");
    add(&h.tally.calls, 2);
    add(&h.tally.instances, 2);
}

fn clock_functions(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let out = h.fut.out_f64[0];
    type ClockCall = (&'static str, fn(&Ctx<'_, '_>, u32) -> u32);
    // SAFETY (all): `c` is live; every array has room for one value.
    let calls: [ClockCall; 8] = [
        ("fmi3GetIntervalDecimal", |x, vr| unsafe { (x.api().get_interval_decimal)(x.c(), &vr, 1, &mut 0.0, &mut 0) }),
        ("fmi3GetIntervalFraction", |x, vr| unsafe {
            (x.api().get_interval_fraction)(x.c(), &vr, 1, &mut 0, &mut 0, &mut 0)
        }),
        ("fmi3GetShiftDecimal", |x, vr| unsafe { (x.api().get_shift_decimal)(x.c(), &vr, 1, &mut 0.0) }),
        ("fmi3GetShiftFraction", |x, vr| unsafe { (x.api().get_shift_fraction)(x.c(), &vr, 1, &mut 0, &mut 0) }),
        ("fmi3SetIntervalDecimal", |x, vr| unsafe { (x.api().set_interval_decimal)(x.c(), &vr, 1, &1.0) }),
        ("fmi3SetIntervalFraction", |x, vr| unsafe { (x.api().set_interval_fraction)(x.c(), &vr, 1, &1, &1) }),
        ("fmi3SetShiftDecimal", |x, vr| unsafe { (x.api().set_shift_decimal)(x.c(), &vr, 1, &0.0) }),
        ("fmi3SetShiftFraction", |x, vr| unsafe { (x.api().set_shift_fraction)(x.c(), &vr, 1, &0, &1) }),
    ];
    for (function, call) in calls {
        let text = format!("{function}: this FMU has no clocks");
        checked(h, other, &format!("{}-{function}", case.id), case.state, Want::Error, &text, move |x| call(x, out));
    }
    let clock = typed_calls().into_iter().find(|t| t.ty == "Clock").expect("Clock");
    let name = h.fmu().var3(out).name.clone();
    for (function, call) in [(clock.get_name, clock.get), (clock.set_name, clock.set)] {
        let text = format!(
            "{function}: valueReferences[0] = {out} is the Float64 variable {name}; this FMU has no Clock variables"
        );
        checked(h, other, &format!("{}-{function}", case.id), case.state, Want::Error, &text, move |x| {
            call(x, &[out], 1)
        });
    }
}

fn me_functions_on_cs(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let me = [
        "fmi3EnterEventMode",
        "fmi3UpdateDiscreteStates",
        "fmi3EnterContinuousTimeMode",
        "fmi3CompletedIntegratorStep",
        "fmi3SetTime",
        "fmi3SetContinuousStates",
        "fmi3GetContinuousStateDerivatives",
        "fmi3GetEventIndicators",
        "fmi3GetContinuousStates",
        "fmi3GetNominalsOfContinuousStates",
        "fmi3GetNumberOfEventIndicators",
        "fmi3GetNumberOfContinuousStates",
    ];
    let calls: Vec<Call3> = instance_functions3().into_iter().filter(|(n, _)| me.contains(n)).collect();
    assert_eq!(calls.len(), me.len());
    for (function, call) in calls {
        let text = fill(case.expect.log, &[("function", function.to_string())]);
        checked(h, other, &format!("{}-{function}", case.id), case.state, Want::Error, &text, |x| {
            call(x.api(), x.c(), x.h)
        });
    }
}

// ---- Model Exchange (the plant) --------------------------------------------------------------

/// Step of the Model Exchange reference run (explicit Euler by the master).
const HME: f64 = 0.01;
/// Steps of the Model Exchange reference run.
const NME: usize = 12;

/// The continuous states, their derivatives, the event indicators and the outputs, as bits.
fn me_row(h: &Harness<'_>, inst: &Instance3<'_>, name: &str) -> Row {
    let fmu = h.fmu();
    let (mut x, mut dx, mut z) = (vec![0.0; fmu.n_states], vec![0.0; fmu.n_states], vec![0.0; fmu.n_event_indicators]);
    expect_ok(inst.get_continuous_states(&mut x), inst, &format!("{name}: fmi3GetContinuousStates"));
    expect_ok(inst.get_derivatives(&mut dx), inst, &format!("{name}: fmi3GetContinuousStateDerivatives"));
    expect_ok(inst.get_event_indicators(&mut z), inst, &format!("{name}: fmi3GetEventIndicators"));
    let (st, out) = inst.get_f64(&h.fut.out_f64);
    expect_ok(st, inst, &format!("{name}: fmi3GetFloat64 of the outputs"));
    x.iter().chain(&dx).chain(&z).chain(&out).map(|v| v.to_bits()).collect()
}

/// One event iteration (Event Mode), then Continuous-Time Mode.
fn me_event(inst: &Instance3<'_>, name: &str) {
    let (st, d) = inst.update_discrete_states();
    expect_ok(st, inst, &format!("{name}: fmi3UpdateDiscreteStates"));
    assert!(
        d.discrete_states_need_update == 0 && d.terminate_simulation == 0 && d.next_event_time_defined == 0,
        "{name}: fmi3UpdateDiscreteStates wrote {d:?}"
    );
    expect_ok(inst.enter_continuous_time_mode(), inst, &format!("{name}: fmi3EnterContinuousTimeMode"));
}

/// One explicit Euler step of the master from `t_i` to `t_{i+1}`, an event handled when an
/// event indicator changes sign.
fn me_step(h: &Harness<'_>, inst: &Instance3<'_>, i: usize, name: &str) {
    let fmu = h.fmu();
    let (mut x, mut dx) = (vec![0.0; fmu.n_states], vec![0.0; fmu.n_states]);
    let (mut z0, mut z) = (vec![0.0; fmu.n_event_indicators], vec![0.0; fmu.n_event_indicators]);
    expect_ok(inst.get_continuous_states(&mut x), inst, name);
    expect_ok(inst.get_derivatives(&mut dx), inst, name);
    expect_ok(inst.get_event_indicators(&mut z0), inst, name);
    for (x, d) in x.iter_mut().zip(&dx) {
        *x += HME * d;
    }
    expect_ok(inst.set_time(time_at(0.0, HME, i + 1)), inst, name);
    expect_ok(inst.set_continuous_states(&x), inst, name);
    expect_ok(inst.get_event_indicators(&mut z), inst, name);
    let (st, enter, term) = inst.completed_integrator_step();
    expect_ok(st, inst, name);
    assert!(enter == 0 && term == 0, "{name}: fmi3CompletedIntegratorStep wrote {enter}, {term}");
    if z.iter().zip(&z0).any(|(a, b)| (*a > 0.0) != (*b > 0.0)) {
        expect_ok(inst.enter_event_mode(), inst, name);
        me_event(inst, name);
    }
}

/// The Model Exchange reference run: from a fresh or reset instance (`from == 0`: rows
/// `0..=NME`), or its rest from Continuous-Time Mode after step `from`.
fn me_run(h: &Harness<'_>, inst: &Instance3<'_>, from: usize, name: &str) -> Vec<Row> {
    let mut rows = Vec::with_capacity(NME + 1);
    if from == 0 {
        expect_ok(inst.enter_init(None, 0.0, None), inst, &format!("{name}: fmi3EnterInitializationMode"));
        set_inputs(h.fut, inst, 0, name);
        expect_ok(inst.exit_init(), inst, &format!("{name}: fmi3ExitInitializationMode"));
        me_event(inst, name);
        rows.push(me_row(h, inst, name));
    }
    for i in from..NME {
        me_step(h, inst, i, name);
        rows.push(me_row(h, inst, name));
    }
    rows
}

/// A fresh Model Exchange instance at step K of the reference run, in Continuous-Time Mode
/// or (`event`) in Event Mode.
fn me_reach(h: &Harness<'_>, inst: &Instance3<'_>, event: bool) {
    expect_ok(inst.enter_init(None, 0.0, None), inst, "enter");
    set_inputs(h.fut, inst, 0, "me");
    expect_ok(inst.exit_init(), inst, "exit");
    me_event(inst, "me");
    for i in 0..K {
        me_step(h, inst, i, "me");
    }
    if event {
        expect_ok(inst.enter_event_mode(), inst, "fmi3EnterEventMode");
    }
    let _ = inst.take_log();
}

/// The Model Exchange reference run and the state saved at step K (Continuous-Time Mode).
struct MeRef<'a> {
    reference: Vec<Row>,
    keeper: Instance3<'a>,
    saved: State,
}

impl<'a> MeRef<'a> {
    fn new(h: &Harness<'a>) -> MeRef<'a> {
        let fmu = h.fmu();
        let a = fmu.instantiate_me(&format!("{}.me-reference", h.fut.id), false);
        let reference = me_run(h, &a, 0, "me-reference");
        let b = fmu.instantiate_me(&format!("{}.me-reference2", h.fut.id), false);
        assert!(me_run(h, &b, 0, "me-reference2") == reference, "two Model Exchange runs differ");
        assert!(reference.windows(2).all(|w| w[0] != w[1]), "a Model Exchange run that stands still");
        let keeper = fmu.instantiate_me(&format!("{}.me-keeper", h.fut.id), false);
        me_reach(h, &keeper, false);
        let mut saved: State = std::ptr::null_mut();
        assert_eq!(keeper.get_fmu_state(Some(&mut saved)), OK);
        MeRef { reference, keeper, saved }
    }

    /// `fmi3SetFMUState(saved)` gives the rest of the Model Exchange reference run, and
    /// `fmi3Reset` all of it, both to the bit.
    fn recover(&self, h: &Harness<'_>, inst: &Instance3<'_>, name: &str) {
        let st = inst.set_fmu_state(self.saved);
        let log = checked_log(inst, name);
        assert_eq!(st, OK, "{name}: fmi3SetFMUState(saved) for recovery: {log:#?}");
        assert!(me_row(h, inst, name) == self.reference[K], "{name}: values right after fmi3SetFMUState");
        assert!(
            me_run(h, inst, K, name) == self.reference[K + 1..],
            "{name}: the Model Exchange run from the restored state differs"
        );
        bump(&h.tally.restores);
        expect_ok(inst.reset(), inst, &format!("{name}: fmi3Reset"));
        assert!(me_run(h, inst, 0, name) == self.reference, "{name}: the Model Exchange run after fmi3Reset differs");
        bump(&h.tally.resets);
    }
}

impl Drop for MeRef<'_> {
    fn drop(&mut self) {
        assert_eq!(self.keeper.free_fmu_state(Some(&mut self.saved)), OK);
    }
}

/// What a Model Exchange sub-case sees.
struct MeCtx<'h, 'a> {
    h: &'h Harness<'a>,
    inst: &'h Instance3<'a>,
}

impl MeCtx<'_, '_> {
    fn api(&self) -> &fmu_host::raw3::Functions3 {
        &self.h.fmu().api
    }
    fn c(&self) -> *mut c_void {
        self.inst.c
    }
    fn nx(&self) -> usize {
        self.h.fmu().n_states
    }
}

/// One Model Exchange misuse, on a fresh instance at step K (Continuous-Time Mode, or Event
/// Mode when `event`).
struct MeSub {
    id: &'static str,
    event: bool,
    call: &'static str,
    expect: Expect,
    run: fn(&MeCtx<'_, '_>) -> u32,
}

fn me_sub(id: &'static str, event: bool, call: &'static str, expect: Expect, run: fn(&MeCtx<'_, '_>) -> u32) -> MeSub {
    MeSub { id, event, call, expect, run }
}

/// `fmi3UpdateDiscreteStates` with out argument `k` NULL.
fn update_with_null(x: &MeCtx<'_, '_>, k: usize) -> u32 {
    let mut b = [UNWRITTEN; 5];
    let mut next = f64::NAN;
    let base = b.as_mut_ptr();
    let p = |i: usize| if i == k { std::ptr::null_mut() } else { base.wrapping_add(i).cast::<bool>() };
    let (p0, p1, p2, p3, p4) = (p(0), p(1), p(2), p(3), p(4));
    let pn: *mut f64 = if k == 5 { std::ptr::null_mut() } else { &mut next };
    // SAFETY: `c` is live; each out argument NULL or writable.
    let st = unsafe { (x.api().update_discrete_states)(x.c(), p0, p1, p2, p3, p4, pn) };
    assert!(b == [UNWRITTEN; 5] && next.is_nan(), "a refused fmi3UpdateDiscreteStates wrote {b:?} {next}");
    st
}

/// `fmi3CompletedIntegratorStep` with out argument `k` NULL.
fn completed_with_null(x: &MeCtx<'_, '_>, k: usize) -> u32 {
    let mut b = [UNWRITTEN; 2];
    let base = b.as_mut_ptr();
    let p = |i: usize| if i == k { std::ptr::null_mut() } else { base.wrapping_add(i).cast::<bool>() };
    let (p0, p1) = (p(0), p(1));
    // SAFETY: `c` is live; each out argument NULL or writable.
    let st = unsafe { (x.api().completed_integrator_step)(x.c(), true, p0, p1) };
    assert!(b == [UNWRITTEN; 2], "a refused fmi3CompletedIntegratorStep wrote {b:?}");
    st
}

/// The Model Exchange sub-cases of `me3-misuse`.
fn me_subcases() -> Vec<MeSub> {
    // SAFETY (all): `c` is a live Model Exchange instance; every array has its length.
    vec![
        me_sub(
            "set-states-in-event",
            true,
            "fmi3SetContinuousStates(c, x, nx)",
            err("fmi3SetContinuousStates: not allowed in state EventMode"),
            |x| x.inst.set_continuous_states(&vec![0.0; x.nx()]),
        ),
        me_sub(
            "update-in-ct",
            false,
            "fmi3UpdateDiscreteStates(c, ...)",
            err("fmi3UpdateDiscreteStates: not allowed in state ContinuousTimeMode"),
            |x| x.inst.update_discrete_states().0,
        ),
        me_sub(
            "enter-ct-in-ct",
            false,
            "fmi3EnterContinuousTimeMode(c)",
            err("fmi3EnterContinuousTimeMode: not allowed in state ContinuousTimeMode"),
            |x| x.inst.enter_continuous_time_mode(),
        ),
        me_sub(
            "completed-in-event",
            true,
            "fmi3CompletedIntegratorStep(c, true, &a, &b)",
            err("fmi3CompletedIntegratorStep: not allowed in state EventMode"),
            |x| x.inst.completed_integrator_step().0,
        ),
        me_sub(
            "do-step",
            false,
            "fmi3DoStep(c, t, h, ...)",
            err("fmi3DoStep: a function of Co-Simulation (fmi3InstantiateCoSimulation) only"),
            |x| x.inst.do_step(0.04, 0.01).0,
        ),
        me_sub(
            "output-derivatives",
            false,
            "fmi3GetOutputDerivatives(c, ...)",
            err("fmi3GetOutputDerivatives: a function of Co-Simulation (fmi3InstantiateCoSimulation) only"),
            |x| {
                let vr = x.h.fut.out_f64[0];
                unsafe { (x.api().get_output_derivatives)(x.c(), &vr, 1, [1].as_ptr(), [0.0; 4].as_mut_ptr(), 1) }
            },
        ),
        me_sub(
            "enter-step-mode",
            false,
            "fmi3EnterStepMode(c)",
            err("fmi3EnterStepMode: hasEventMode is false"),
            |x| unsafe { (x.api().enter_step_mode)(x.c()) },
        ),
        me_sub(
            "states-count",
            false,
            "fmi3GetContinuousStates(c, x, nx - 1)",
            err("fmi3GetContinuousStates: argument nx = 16 is not the number of continuous states (17"),
            |x| x.inst.get_continuous_states(&mut vec![0.0; x.nx() - 1]),
        ),
        me_sub(
            "derivatives-count",
            false,
            "fmi3GetContinuousStateDerivatives(c, dx, nx + 1)",
            err("argument nx = 18 is not the number of continuous states (17"),
            |x| x.inst.get_derivatives(&mut vec![0.0; x.nx() + 1]),
        ),
        me_sub(
            "indicators-count",
            false,
            "fmi3GetEventIndicators(c, z, nz - 1)",
            err("fmi3GetEventIndicators: argument ni = 2 is not the number of event indicators (3"),
            |x| x.inst.get_event_indicators(&mut [0.0; 2]),
        ),
        me_sub(
            "states-nan",
            false,
            "fmi3SetContinuousStates(c, {NaN, ...}, nx)",
            err("fmi3SetContinuousStates: x[0] ("),
            |x| {
                let mut v = vec![0.5; x.nx()];
                v[0] = f64::NAN;
                x.inst.set_continuous_states(&v)
            },
        ),
        me_sub("time-nan", false, "fmi3SetTime(c, NaN)", err("fmi3SetTime: argument time = NaN is not finite"), |x| {
            x.inst.set_time(f64::NAN)
        }),
        me_sub("time-inf", true, "fmi3SetTime(c, +Inf)", err("fmi3SetTime: argument time = inf is not finite"), |x| {
            x.inst.set_time(f64::INFINITY)
        }),
        me_sub(
            "update-null-0",
            true,
            "fmi3UpdateDiscreteStates(c, NULL, ...)",
            err("fmi3UpdateDiscreteStates: argument discreteStatesNeedUpdate is NULL although its length is 1"),
            |x| update_with_null(x, 0),
        ),
        me_sub(
            "update-null-1",
            true,
            "fmi3UpdateDiscreteStates(c, &a, NULL, ...)",
            err("fmi3UpdateDiscreteStates: argument terminateSimulation is NULL"),
            |x| update_with_null(x, 1),
        ),
        me_sub(
            "update-null-2",
            true,
            "fmi3UpdateDiscreteStates(c, .., NULL (nominalsOfContinuousStatesChanged), ..)",
            err("argument nominalsOfContinuousStatesChanged is NULL"),
            |x| update_with_null(x, 2),
        ),
        me_sub(
            "update-null-3",
            true,
            "fmi3UpdateDiscreteStates(c, .., NULL (valuesOfContinuousStatesChanged), ..)",
            err("argument valuesOfContinuousStatesChanged is NULL"),
            |x| update_with_null(x, 3),
        ),
        me_sub(
            "update-null-4",
            true,
            "fmi3UpdateDiscreteStates(c, .., NULL (nextEventTimeDefined), ..)",
            err("argument nextEventTimeDefined is NULL"),
            |x| update_with_null(x, 4),
        ),
        me_sub(
            "update-null-5",
            true,
            "fmi3UpdateDiscreteStates(c, ..., NULL)",
            err("argument nextEventTime is NULL"),
            |x| update_with_null(x, 5),
        ),
        me_sub(
            "completed-null-0",
            false,
            "fmi3CompletedIntegratorStep(c, true, NULL, &b)",
            err("fmi3CompletedIntegratorStep: argument enterEventMode is NULL although its length is 1"),
            |x| completed_with_null(x, 0),
        ),
        me_sub(
            "completed-null-1",
            false,
            "fmi3CompletedIntegratorStep(c, true, &a, NULL)",
            err("fmi3CompletedIntegratorStep: argument terminateSimulation is NULL"),
            |x| completed_with_null(x, 1),
        ),
        me_sub(
            "number-states-null",
            false,
            "fmi3GetNumberOfContinuousStates(c, NULL)",
            err("fmi3GetNumberOfContinuousStates: argument nContinuousStates is NULL although its length is 1"),
            |x| unsafe { (x.api().get_number_of_continuous_states)(x.c(), std::ptr::null_mut()) },
        ),
        me_sub(
            "number-indicators-null",
            false,
            "fmi3GetNumberOfEventIndicators(c, NULL)",
            err("fmi3GetNumberOfEventIndicators: argument nEventIndicators is NULL although its length is 1"),
            |x| unsafe { (x.api().get_number_of_event_indicators)(x.c(), std::ptr::null_mut()) },
        ),
        me_sub(
            "cs-state",
            false,
            "fmi3SetFMUState(c, a state saved in Step Mode by a Co-Simulation instance)",
            err(
                "fmi3SetFMUState: the state was saved in state StepMode by an instance of Co-Simulation (fmi3InstantiateCoSimulation); this instance is Model Exchange (fmi3InstantiateModelExchange)",
            ),
            |x| x.inst.set_fmu_state(x.h.saved),
        ),
        me_sub(
            "tunable-in-ct",
            false,
            "fmi3SetFloat64(c, {m}, 1, {current}, 1): a tunable parameter",
            err(
                "values[0]: m (tunable parameter) cannot be set in state ContinuousTimeMode (in Model Exchange only in Event Mode or before fmi3ExitInitializationMode)",
            ),
            |x| {
                let vr = x.h.fmu().vr("m");
                let (_, v) = x.inst.get_f64(&[vr]);
                x.inst.set_f64(&[vr], &v)
            },
        ),
        me_sub("tunable-in-event", true, "fmi3SetFloat64(c, {m}, 1, {current}, 1) in Event Mode", ok(), |x| {
            let vr = x.h.fmu().vr("m");
            let (_, v) = x.inst.get_f64(&[vr]);
            x.inst.set_f64(&[vr], &v)
        }),
        me_sub(
            "time-set",
            false,
            "fmi3SetFloat64(c, {time}, 1, {0.1}, 1)",
            err("is the independent variable time, which is set by fmi3SetTime"),
            |x| x.inst.set_f64(&[x.h.fmu().time_vr], &[0.1]),
        ),
        me_sub(
            "z-set",
            false,
            "fmi3SetFloat64(c, {z}, 1, v, nz)",
            err("is the calculated Float64 variable z (the event indicators), which cannot be set"),
            |x| {
                let fmu = x.h.fmu();
                x.inst.set_f64(&[fmu.z_vr.expect("z")], &vec![0.0; fmu.n_event_indicators])
            },
        ),
        me_sub("z-get", false, "fmi3GetFloat64(c, {z}, 1, v, nz) against fmi3GetEventIndicators", ok(), |x| {
            let fmu = x.h.fmu();
            let (st, z) = x.inst.get_f64(&[fmu.z_vr.expect("z")]);
            let mut e = vec![0.0; fmu.n_event_indicators];
            assert_eq!(x.inst.get_event_indicators(&mut e), OK);
            assert_eq!(
                z.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                e.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
            st
        }),
        me_sub("nominals", false, "fmi3GetNominalsOfContinuousStates(c, v, nx)", ok(), |x| {
            let mut v = vec![0.0; x.nx()];
            let st = x.inst.get_nominals(&mut v);
            assert!(v.iter().all(|&n| n > 0.0 && n.is_finite()), "nominals {v:?}");
            st
        }),
        me_sub(
            "directional-state",
            false,
            "fmi3GetDirectionalDerivative(c, {der(nu2)}, 1, {q}, 1, seed, 4, v, 3)",
            ok(),
            |x| {
                let fmu = x.h.fmu();
                let mut out = [0.0; 3];
                let st = x.inst.get_directional_derivative(
                    &[fmu.vr("der(nu2)")],
                    &[fmu.vr("q")],
                    &[0.3, -0.1, 0.2, 0.05],
                    &mut out,
                );
                assert!(out.iter().all(|v| v.is_finite()) && out.iter().any(|&v| v != 0.0), "{out:?}");
                st
            },
        ),
        me_sub(
            "directional-parameter",
            false,
            "fmi3GetDirectionalDerivative(c, {der(nu2)}, 1, {m}, 1, {1}, 1, v, 3)",
            err("is the parameter variable m; the Knowns are inputs and continuous states"),
            |x| {
                let fmu = x.h.fmu();
                x.inst.get_directional_derivative(&[fmu.vr("der(nu2)")], &[fmu.vr("m")], &[1.0], &mut [0.0; 3])
            },
        ),
        me_sub(
            "directional-unknown",
            false,
            "fmi3GetDirectionalDerivative(c, {m}, 1, {q}, 1, seed, 4, v, 1)",
            err(
                "is the parameter variable m, not an output or a state derivative (the Unknowns of a directional derivative)",
            ),
            |x| {
                let fmu = x.h.fmu();
                x.inst.get_directional_derivative(&[fmu.vr("m")], &[fmu.vr("q")], &[0.0; 4], &mut [0.0; 1])
            },
        ),
    ]
}

fn me_misuse(h: &Harness<'_>, _other: &Harness<'_>, case: &Case) {
    let fmu = h.fmu();
    if !fmu.model_exchange {
        let e = fmu.try_instantiate_me("me", false).err().expect("no Model Exchange instance of a Co-Simulation FMU");
        assert!(e.contains(case.expect.log), "{e}");
        bump(&h.tally.calls);
        bump(&h.tally.errors);
        return;
    }
    let me = MeRef::new(h);
    for sub in me_subcases() {
        let name = format!("{}.{}-{}", h.fut.id, case.id, sub.id);
        let inst = fmu.instantiate_me(&name, false);
        bump(&h.tally.instances);
        me_reach(h, &inst, sub.event);
        let st = (sub.run)(&MeCtx { h, inst: &inst });
        let log = checked_log(&inst, &name);
        add(&h.tally.records, log.len());
        bump(&h.tally.calls);
        if st == ERROR {
            bump(&h.tally.errors);
        }
        verify(&name, st, &log, sub.expect.want, sub.expect.log);
        me.recover(h, &inst, &name);
    }
}

fn me_state_into_cs(h: &Harness<'_>, other: &Harness<'_>, case: &Case) {
    let fmu = h.fmu();
    if !fmu.model_exchange {
        return;
    }
    let me = MeRef::new(h);
    let e = case.expect_for(h);
    checked(h, other, case.id, case.state, e.want, e.log, |x| x.inst.set_fmu_state(me.saved));
}

// ---- the function x state matrix ---------------------------------------------------------

/// One FMI 3.0 instance function, called with valid arguments in every state.
struct Function {
    name: &'static str,
    /// `in_allowed` for the plant where it differs (it provides directional derivatives).
    plant: Option<Expect>,
    /// Where the call succeeds (or fails for its own reason, `in_allowed`): letters of
    /// [`Reach::letter`]. Elsewhere: fmi3Error, "`<name>`: not allowed in state `<state>`".
    allowed: &'static str,
    in_allowed: Expect,
    call: &'static str,
    run: Box<dyn Fn(&Ctx<'_, '_>) -> u32>,
}

const ALL: &str = "INSTE";

/// The Model Exchange functions (refused in a Co-Simulation instance in every state).
const ME_FUNCTIONS: [&str; 12] = [
    "fmi3EnterEventMode",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
];

/// The allowed states of `fmu-runtime/src/instance/machine.rs` (`Func::allowed`), FMI 3.0's
/// state machine with this FMU's documented extensions (fmi3Terminate also in Instantiated
/// and Initialization Mode, the FMU state functions everywhere); the functions of an
/// undeclared capability and those of Model Exchange are refused for that reason in every
/// state of a Co-Simulation instance.
fn functions() -> Vec<Function> {
    fn f(
        name: &'static str,
        allowed: &'static str,
        in_allowed: Expect,
        call: &'static str,
        run: impl Fn(&Ctx<'_, '_>) -> u32 + 'static,
    ) -> Function {
        Function { name, plant: None, in_allowed, allowed, call, run: Box::new(run) }
    }
    // SAFETY (every `unsafe` block): `c` is live; every array has the length passed.
    let mut v = vec![
        f("fmi3SetDebugLogging", ALL, ok(), "(c, true, 1, {\"logEvents\"})", |x| {
            x.inst.set_debug_logging(true, &["logEvents"])
        }),
        f("fmi3EnterInitializationMode", "I", ok(), "(c, false, 0, 0, false, 0)", |x| {
            x.inst.enter_init(None, 0.0, None)
        }),
        f("fmi3ExitInitializationMode", "N", ok(), "(c)", |x| x.inst.exit_init()),
        f("fmi3Terminate", "INST", ok(), "(c)", |x| x.inst.terminate()),
        f("fmi3Reset", ALL, ok(), "(c)", |x| x.inst.reset()),
        f("fmi3GetFloat64", "NSTE", ok(), "(c, {output}, 1, v, n)", |x| get_n(x, &[x.output().0], x.output().1)),
        f("fmi3GetBoolean", "NSTE", ok(), "(c, {Boolean}, 1, v, n)", |x| {
            let (vr, n) = x.boolean();
            let mut v = vec![false; n];
            unsafe { (x.api().get_boolean)(x.c(), &vr, 1, v.as_mut_ptr(), n) }
        }),
        f("fmi3SetFloat64", "INS", ok(), "(c, {input}, 1, its values of step 0, n)", |x| {
            let (vrs, vals) = &x.h.fut.inputs[0];
            set_n(x, &vrs[..1], &vals[..x.input().1])
        }),
        f("fmi3GetFMUState", ALL, ok(), "(c, &s), s = NULL", |x| {
            let mut s: State = std::ptr::null_mut();
            let st = x.inst.get_fmu_state(Some(&mut s));
            x.h.drop_state(s);
            st
        }),
        f("fmi3SetFMUState", ALL, ok(), "(c, s saved at t_K)", |x| x.inst.set_fmu_state(x.h.saved)),
        f("fmi3FreeFMUState", ALL, ok(), "(c, &s), s a state", |x| {
            let mut s = x.h.temp_state();
            let st = x.inst.free_fmu_state(Some(&mut s));
            x.h.drop_state(s);
            st
        }),
        f("fmi3SerializedFMUStateSize", ALL, ok(), "(c, s, &n)", |x| {
            let mut n = 0;
            let st = x.inst.serialized_fmu_state_size(x.h.saved, Some(&mut n));
            assert!(st != OK || n == x.n_bytes(), "size {n}");
            st
        }),
        f("fmi3SerializeFMUState", ALL, ok(), "(c, s, buf, n)", |x| {
            let mut b = vec![0u8; x.n_bytes()];
            let st = x.inst.serialize_fmu_state(x.h.saved, &mut b);
            assert!(st != OK || b == x.h.bytes, "serialization differs");
            st
        }),
        f("fmi3DeserializeFMUState", ALL, ok(), "(c, bytes, n, &s)", |x| deserialize(x, &x.h.bytes)),
        f("fmi3GetNumberOfVariableDependencies", ALL, ok(), "(c, {output}, &n)", |x| {
            let mut n = 0;
            unsafe { (x.api().get_number_of_variable_dependencies)(x.c(), x.output().0, &mut n) }
        }),
        f("fmi3GetVariableDependencies", ALL, ok(), "(c, {output}, ..., n)", |x| {
            // The number of dependencies of an output is fixed: asked of the keeper.
            let mut n = 0;
            let st = unsafe { (x.api().get_number_of_variable_dependencies)(x.h.keeper.c, x.output().0, &mut n) };
            assert_eq!(st, OK);
            let (mut a, mut b, mut cc, mut d) = (vec![0usize; n], vec![0u32; n], vec![0usize; n], vec![0u32; n]);
            unsafe {
                (x.api().get_variable_dependencies)(
                    x.c(),
                    x.output().0,
                    a.as_mut_ptr(),
                    b.as_mut_ptr(),
                    cc.as_mut_ptr(),
                    d.as_mut_ptr(),
                    n,
                )
            }
        }),
        Function {
            name: "fmi3GetDirectionalDerivative",
            plant: Some(ok()),
            allowed: "NSTE",
            in_allowed: DD_OFF,
            call: "(c, {output}, 1, {input}, 1, seed, 4, v, n)",
            run: Box::new(|x| {
                let ((u, nu), (k, nk)) = (x.output(), x.input());
                let mut out = vec![0.0; nu];
                x.inst.get_directional_derivative(&[u], &[k], &vec![1.0; nk], &mut out)
            }),
        },
        f("fmi3DoStep", "S", ok(), "(c, t_K, h, true, &e, &t, &r, &l)", |x| x.inst.do_step(x.t(), x.step()).0),
        f(
            "fmi3GetOutputDerivatives",
            "STE",
            err("fmi3GetOutputDerivatives: maxOutputDerivativeOrder is 0"),
            "(c, {output}, 1, {1}, v, 1)",
            |x| {
                let vr = x.output().0;
                unsafe { (x.api().get_output_derivatives)(x.c(), &vr, 1, [1].as_ptr(), [0.0].as_mut_ptr(), 1) }
            },
        ),
    ];
    // The getters and setters of the other types, with the empty request (no value
    // reference, nValues = 0; the Clock functions take no nValues).
    for t in typed_calls() {
        let call = if t.ty == "Clock" { "(c, NULL, 0, NULL)" } else { "(c, NULL, 0, NULL, 0)" };
        let (get, set) = (t.get, t.set);
        // fmi3GetBoolean is above, with a variable.
        if t.ty != "Boolean" {
            v.push(f(t.get_name, "NSTE", ok(), call, move |x| get(x, &[], 0)));
        }
        v.push(f(t.set_name, "INS", ok(), call, move |x| set(x, &[], 0)));
    }
    // The functions of undeclared capabilities, allowed nowhere, refused with the reason.
    let nowhere: [(&str, &str); 14] = [
        ("fmi3EnterStepMode", "fmi3EnterStepMode: hasEventMode is false"),
        ("fmi3EnterConfigurationMode", "this FMU has no structural parameters, so no Configuration Mode"),
        ("fmi3ExitConfigurationMode", "this FMU has no structural parameters, so no Configuration Mode"),
        ("fmi3GetAdjointDerivative", "providesAdjointDerivatives is false"),
        ("fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates is false"),
        ("fmi3ActivateModelPartition", "declares no ScheduledExecution interface"),
        ("fmi3GetIntervalDecimal", "this FMU has no clocks"),
        ("fmi3GetIntervalFraction", "this FMU has no clocks"),
        ("fmi3GetShiftDecimal", "this FMU has no clocks"),
        ("fmi3GetShiftFraction", "this FMU has no clocks"),
        ("fmi3SetIntervalDecimal", "this FMU has no clocks"),
        ("fmi3SetIntervalFraction", "this FMU has no clocks"),
        ("fmi3SetShiftDecimal", "this FMU has no clocks"),
        ("fmi3SetShiftFraction", "this FMU has no clocks"),
    ];
    let table = instance_functions3();
    let by_name = |name: &str| table.iter().find(|(n, _)| *n == name).map(|(_, r)| *r).expect("a function of the list");
    for (name, why) in nowhere {
        let run = by_name(name);
        v.push(f(name, ALL, err(why), "(c, ...)", move |x| run(x.api(), x.c(), x.h)));
    }
    for name in ME_FUNCTIONS {
        let run = by_name(name);
        v.push(f(
            name,
            ALL,
            err("a function of Model Exchange (fmi3InstantiateModelExchange) only"),
            "(c, ...)",
            move |x| run(x.api(), x.c(), x.h),
        ));
    }
    v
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
            let what = format!("{} in {} [{}]", f.name, state.name(), h.fut.id);
            sub_case(h, other, &format!("matrix-{}-{}", f.name, state.letter()), state, &f.run, |st, log, _| {
                verify(&what, st, log, want, &text)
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
        "{} {what}: {} table rows, {} checked calls ({} fmi3Error, {} fmi3Warning), {} instances, {} log records, {} recoveries by fmi3SetFMUState and {} by fmi3Reset, all bit-identical to the reference",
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
}

fn assert_no_stray_records() {
    let stray = fmu_host::raw3::stray_records3();
    assert!(stray.is_empty(), "FMI 3.0 log records with an instanceEnvironment never handed out: {stray:#?}");
    let stray = fmu_host::recording::stray_records();
    assert!(stray.is_empty(), "FMI 2.0 log records with a componentEnvironment never handed out: {stray:#?}");
}

fn table_for(which: &str) {
    let plant = Fut3::plant();
    let controller = Fut3::controller();
    let hp = Harness::new(&plant);
    let hc = Harness::new(&controller);
    let (h, other) = if which == "plant" { (&hp, &hc) } else { (&hc, &hp) };
    for case in cases() {
        run_case(h, other, &case);
    }
    report(h, "FMI 3.0 misuse table");
    drop((hp, hc));
    assert_no_stray_records();
}

fn matrix_for(which: &str) {
    let plant = Fut3::plant();
    let controller = Fut3::controller();
    let hp = Harness::new(&plant);
    let hc = Harness::new(&controller);
    let (h, other) = if which == "plant" { (&hp, &hc) } else { (&hc, &hp) };
    let cells = run_matrix(h, other);
    eprintln!("{which}: {cells} FMI 3.0 function x state cells");
    report(h, "FMI 3.0 function x state matrix");
    drop((hp, hc));
    assert_no_stray_records();
}

#[test]
fn misuse_table3_plant() {
    table_for("plant");
}

#[test]
fn misuse_table3_controller() {
    table_for("controller");
}

#[test]
fn every_fmi3_function_in_every_state_plant() {
    matrix_for("plant");
}

#[test]
fn every_fmi3_function_in_every_state_controller() {
    matrix_for("controller");
}

#[test]
fn fmi3_case_ids_are_unique() {
    let mut seen = std::collections::BTreeSet::new();
    for case in cases() {
        assert!(seen.insert(case.id), "duplicate case id {}", case.id);
    }
    for sub in me_subcases() {
        assert!(seen.insert(sub.id), "duplicate Model Exchange sub-case id {}", sub.id);
    }
    let mut names = std::collections::BTreeSet::new();
    for f in functions() {
        assert!(names.insert(f.name), "duplicate function {}", f.name);
        assert!(f.allowed.chars().all(|ch| ALL.contains(ch)), "{}: {}", f.name, f.allowed);
    }
    // Every FMI 3.0 function with an instance is in the matrix but fmi3FreeInstance (its
    // own row) and those of Model Exchange only in Event or Continuous-Time Mode, which the
    // matrix has as refused in Co-Simulation.
    for (name, _) in instance_functions3() {
        assert!(names.contains(name), "{name} is missing from the function x state matrix");
    }
}

// ---- the document ------------------------------------------------------------------------

const BEGIN: &str = "<!-- BEGIN GENERATED misuse-table3: do not edit; `UPDATE_RELIABILITY_DOC=1 cargo test -p integration-tests --release --test misuse_table3 doc_table` rewrites it from tests/tests/misuse_table3.rs -->";
const END: &str = "<!-- END GENERATED misuse-table3 -->";

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn code(s: &str) -> String {
    if s.is_empty() {
        "(none)".into()
    } else if s.contains('`') {
        md_cell(s)
    } else {
        format!("`{}`", md_cell(s))
    }
}

fn expectation(e: Expect) -> (String, String) {
    (md_cell(&e.want.doc()), code(e.log))
}

/// The generated FMI 3.0 part of `docs/RELIABILITY.md`.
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
        "{} rows, each run against both FMUs through their `fmi3*` symbols. *State* is where the instance is \
         when the call is made (`t_K` = {K} steps into the FMI 3.0 reference run; StepMode is FMI 3.0's name of \
         the state after initialization); *Expected log text* must appear in a record of the expected status \
         (placeholders in braces are filled in per variable, type or argument); \"(none)\" means no record of \
         status Warning or worse. Where the plant's expectation differs it is given on a second line.",
        cases.len()
    );
    for family in families {
        let _ = writeln!(out, "\n#### FMI 3.0: {family}\n");
        let _ = writeln!(out, "| ID | State | Call | Expected status | Expected log text |");
        let _ = writeln!(out, "|---|---|---|---|---|");
        for c in cases.iter().filter(|c| c.family == family) {
            let (want, log) = expectation(c.expect);
            let (want, log) = match c.plant {
                Some(p) => {
                    let (pw, pl) = expectation(p);
                    (format!("controller: {want}<br>plant: {pw}"), format!("controller: {log}<br>plant: {pl}"))
                }
                Option::None => (want, log),
            };
            let _ = writeln!(out, "| `{}` | {} | {} | {want} | {log} |", c.id, c.state.name(), md_cell(c.call));
        }
    }
    let _ = writeln!(out, "\n#### FMI 3.0: the Model Exchange sub-cases of `me3-misuse` (the plant)\n");
    let _ = writeln!(
        out,
        "Each on a fresh Model Exchange instance at step {K} of a Model Exchange reference run (explicit Euler by the \
         master, h = {HME} s, {NME} steps, an event iteration where an event indicator changes sign), then \
         recovered: fmi3SetFMUState of a state saved in Continuous-Time Mode at step {K} gives the rest of that run \
         bit for bit (states, derivatives, event indicators, outputs), fmi3Reset the whole run.\n"
    );
    let _ = writeln!(out, "| ID | State | Call | Expected status | Expected log text |");
    let _ = writeln!(out, "|---|---|---|---|---|");
    for s in me_subcases() {
        let (want, log) = expectation(s.expect);
        let state = if s.event { "EventMode" } else { "ContinuousTimeMode" };
        let _ = writeln!(out, "| `{}` | {state} | {} | {want} | {log} |", s.id, md_cell(s.call));
    }
    let _ = writeln!(out, "\n#### FMI 3.0: every function in every state\n");
    let _ = writeln!(
        out,
        "Each FMI 3.0 instance function with valid arguments, on a fresh Co-Simulation instance in each state. \
         **OK**: fmi3OK with no warning or error logged; **E**: fmi3Error with \
         `<function>: not allowed in state <state>`; **E\\***: fmi3Error for the reason in the last column (a \
         capability the model description does not declare, or a function of Model Exchange only). Where the \
         plant differs (it provides directional derivatives) the cell shows controller / plant.\n"
    );
    let _ = write!(out, "| Function (arguments) |");
    for s in STATES {
        let _ = write!(out, " {} |", s.name());
    }
    let _ = writeln!(out, " Reason for E\\* |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    for f in functions() {
        let _ = write!(out, "| `{}` {} |", f.name, md_cell(f.call));
        let mark = |e: Expect| if matches!(e.want, Want::Ok) { "OK" } else { "E\\*" };
        for s in STATES {
            let cell = if !f.allowed.contains(s.letter()) {
                "E".to_string()
            } else {
                match f.plant {
                    Some(p) if mark(p) != mark(f.in_allowed) => format!("{} / {}", mark(f.in_allowed), mark(p)),
                    _ => mark(f.in_allowed).to_string(),
                }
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
fn fmi3_doc_table_is_generated_from_the_test_table() {
    fmu_host::doc_section::check_or_update(
        &fmu_host::paths::workspace_root().join("docs").join("RELIABILITY.md"),
        BEGIN,
        END,
        &render_doc(),
        "the FMI 3.0 misuse table of tests/tests/misuse_table3.rs",
        "cargo test -p integration-tests --release --test misuse_table3 doc_table",
    );
}

/// Pins that this table's harness opens the FMI 3.0 archives as a user does (it once opened
/// the FMI 2.0 archive and took its library from `binaries/linux64/`): the library comes
/// from an FMI 3.0 platform folder, and the FMI 2.0 archive is refused for what it is.
#[test]
fn fmu3_load_opens_the_fmi3_archive_not_the_fmi2_one() {
    const FMI3_PLATFORMS: [&str; 6] =
        ["x86_64-linux", "aarch64-linux", "x86_64-windows", "x86-windows", "x86_64-darwin", "aarch64-darwin"];
    for fmu in [Fmu3::plant(), Fmu3::controller()] {
        let folder = fmu.library_path.parent().and_then(|p| p.file_name()).and_then(|n| n.to_str());
        assert!(
            folder.is_some_and(|f| FMI3_PLATFORMS.contains(&f)),
            "{}: library {} is not in an FMI 3.0 platform folder",
            fmu.model_identifier,
            fmu.library_path.display()
        );
    }
    let fmi2 = fmu_host::paths::plant_fmu();
    let refused = Fmu3::load::<auv_cmg_plant::Plant>(&fmi2).err().unwrap_or_default();
    assert!(refused.contains("not an FMI 3.0 archive"), "the FMI 2.0 archive was not refused as such: {refused:?}");
}
