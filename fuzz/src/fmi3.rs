//! The FMI 3.0 call-sequence harness ([`fmi3_calls`]): the input decoded into a sequence of
//! `fmi3*` calls on up to three instances (Co-Simulation, and Model Exchange where the
//! model has it), with a shadow of each instance's state machine kept by the harness
//! (Instantiated -> InitializationMode -> StepMode (Co-Simulation) or EventMode <->
//! ContinuousTimeMode (Model Exchange) -> Terminated, and Error after any refusal), so that
//! every call is checked against where it is allowed. After every call:
//!
//! - the status is fmi3OK or fmi3Error, fmi3Warning only from `fmi3SetFMUState` of a state
//!   saved in the Error state, fmi3Discard only in Event or Continuous-Time Mode; never
//!   fmi3Fatal;
//! - a call on NULL, a call not allowed in the shadow state or of the other interface, a
//!   function of a capability the FMU does not declare, and an FMI 2.0 function on an FMI
//!   3.0 instance return fmi3Error;
//! - every fmi3Error of an instance with a logger logged an error whose message starts with
//!   the function's name (`fmi3DoStep: ...`), through the instance's own
//!   `instanceEnvironment`; no other call logged an error;
//! - arrays: `nValues` must be the number of values the value references name (an array
//!   counts its elements); a wrong count, an element's value reference, an unknown one or
//!   one of another type is refused and nothing is written; an accepted read wrote every
//!   element, finite for Float64, 0 or 1 for Boolean (read back as bytes), `time` equal to
//!   the shadow's time; a setter's outcome is predicted exactly from the variable table
//!   (causality, variability, the state, finiteness, min and max), any non-zero byte being
//!   a true fmi3Boolean;
//! - `fmi3DoStep` writes all four out arguments, also when the step is refused
//!   (`lastSuccessfulTime` the end of an accepted step, the unchanged time of a refused
//!   one; no event, no termination, no early return), and none with a NULL out argument;
//!   `fmi3UpdateDiscreteStates` and `fmi3CompletedIntegratorStep` write theirs on success;
//! - FMU states: restoring gives the saved state's mode, a state of the other interface is
//!   refused, serialize(deserialize(bytes)) == bytes, modified bytes and FMI 2.0 states are
//!   refused.
//!
//! The harness never passes what the standard makes undefined (freed instances or states,
//! arrays shorter than their count), except counts no array can have (`SIZE_MAX`), which
//! the FMU must refuse before building a slice. The deserialization of FMI 3.0 states is
//! the FMI 2.0 code with the FMI 3.0 token (`deserialize_*` targets fuzz it); here states
//! are round-tripped, corrupted and crossed between instances and standards.

use std::cell::{Cell, RefCell};
use std::ffi::{CStr, CString, c_void};

use fmu_runtime::ffi::{
    Functions, Functions3, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi3Boolean, fmi3FMUState, fmi3Instance,
    fmi3LogMessageCallback, fmi3Status, fmi3String,
};
use fmu_runtime::vars::{Causality, VarType, Variability, Variable, Variable3};

use super::{CATEGORIES, DISCARD, ERROR, MAX_INSTANCES, MAX_STATES, OK, Reader, SUBSTEP_BUDGET, WARNING, broken};
use super::{step_size, time, value};

const FATAL: fmi3Status = 4;

type I3 = fmi3Instance;
type S3 = fmi3Status;
type Vector = unsafe extern "C" fn(I3, *mut f64, usize) -> S3;

/// The FMI 3.0 functions of one FMU, its FMI 2.0 functions (called on FMI 3.0 instances,
/// which must refuse them), and what the harness knows of the model.
pub struct Api3 {
    pub model_identifier: &'static str,
    pub token: String,
    /// The FMI 2.0 GUID (for the FMI 2.0 instance whose states must be refused).
    pub guid2: String,
    pub table: &'static [Variable],
    pub vars: Vec<Variable3>,
    pub time_vr: u32,
    pub z_vr: Option<u32>,
    pub n_z: usize,
    pub n_x: usize,
    pub model_exchange: bool,
    pub directional: bool,
    /// The value reference of the longest internal step (a scalar: the same in FMI 2.0).
    pub step_limit_vr: u32,
    pub f: Functions3,
    pub fmi2: Functions,
}

/// `api3!(model_crate, ModelType, "h_max")`: the [`Api3`] of a model crate's exports.
#[macro_export]
macro_rules! api3 {
    ($krate:ident, $model:ty, $limit:expr) => {{
        use $crate::fmu_runtime::Model as _;
        let table = <$model>::variables();
        let me = <$model>::INFO.model_exchange;
        $crate::fmi3::Api3 {
            model_identifier: <$model>::INFO.model_identifier,
            token: $crate::fmu_runtime::xml3::instantiation_token::<$model>(),
            guid2: $crate::fmu_runtime::xml::guid::<$model>(),
            table,
            vars: $crate::fmu_runtime::vars::variables3(table),
            time_vr: $crate::fmu_runtime::xml3::time_vr::<$model>(),
            z_vr: $crate::fmu_runtime::xml3::event_indicator_vr::<$model>(),
            n_z: me.map_or(0, |m| m.number_of_event_indicators),
            n_x: if me.is_some() { table.iter().filter(|v| v.derivative_of.is_some()).count() } else { 0 },
            model_exchange: me.is_some(),
            directional: <$model>::INFO.provides_directional_derivative,
            step_limit_vr: $crate::fmu_runtime::vars::index_of(table, $limit) as u32,
            fmi2: $krate::fmi2_exports::FUNCTIONS,
            f: $krate::fmi3_exports::FUNCTIONS,
        }
    }};
}

// ---- the strict FMI 3.0 logger --------------------------------------------------------------

const TOKEN3_MAGIC: u64 = 0x4655_5a5a_4c4f_4733;
const N_TOKENS: usize = 12;
/// Tokens `0..REAL_TOKENS` are for the instances an input creates; the others belong to the
/// pool ([`Pooled`]).
const REAL_TOKENS: usize = 6;
/// The `instanceEnvironment`s handed out: the addresses of these words.
static TOKENS3: [u64; N_TOKENS] = [TOKEN3_MAGIC; N_TOKENS];

#[derive(Clone, Default)]
struct TokenLog {
    errors: u64,
    last_error: String,
}

thread_local! {
    /// What each token's logger received.
    static LOG3: RefCell<Vec<TokenLog>> = RefCell::new(vec![TokenLog::default(); N_TOKENS]);
    /// The token of the instance being called (the only environment the FMU may hand back
    /// now), or `usize::MAX` for none.
    static CURRENT: Cell<usize> = const { Cell::new(usize::MAX) };
}

fn env3(i: usize) -> *mut c_void {
    (&TOKENS3[i] as *const u64).cast_mut().cast()
}

/// The `fmi3LogMessageCallback` of the harness: a strict host. The environment must be the
/// token of the instance being called; status an fmi3Status (never fmi3Fatal, never
/// fmi3Pending); category non-NULL and declared, errors in `logStatusError`, warnings and
/// discards in `logStatusWarning`; the message non-NULL UTF-8.
unsafe extern "C" fn fuzz_log3(env: *mut c_void, status: fmi3Status, category: fmi3String, message: fmi3String) {
    let base = TOKENS3.as_ptr() as usize;
    let p = env as usize;
    ensure!(
        p >= base && p < base + N_TOKENS * 8 && (p - base).is_multiple_of(8),
        "fmi3 logger: instanceEnvironment {env:p} is not a token handed out"
    );
    let token = (p - base) / 8;
    ensure!(CURRENT.get() == token, "fmi3 logger: token {token} logged during a call of token {}", CURRENT.get());
    ensure!(!category.is_null() && !message.is_null(), "fmi3 logger: NULL category or message");
    // SAFETY: both are non-NULL and, by the logger's contract, NUL-terminated.
    let (category, message) = unsafe { (CStr::from_ptr(category), CStr::from_ptr(message)) };
    let Ok(text) = message.to_str() else { broken(format_args!("fmi3 logger: message not UTF-8: {message:?}")) };
    let cat = category.to_bytes();
    ensure!(
        CATEGORIES[..4].iter().any(|c| c.to_bytes() == cat),
        "fmi3 logger: undeclared category {category:?} ({text})"
    );
    match status {
        OK => {}
        WARNING | DISCARD => ensure!(cat == b"logStatusWarning", "fmi3 logger: a warning in {category:?}: {text}"),
        ERROR => ensure!(cat == b"logStatusError", "fmi3 logger: an error in {category:?}: {text}"),
        FATAL => broken(format_args!("fmi3 logger: fmi3Fatal (a panic inside the FMU): {text}")),
        other => broken(format_args!("fmi3 logger: status {other} is not an fmi3Status: {text}")),
    }
    if status == ERROR {
        LOG3.with(|l| {
            let mut l = l.borrow_mut();
            l[token].errors += 1;
            l[token].last_error = text.to_owned();
        });
    }
}

fn errors_of(token: usize) -> u64 {
    LOG3.with(|l| l.borrow()[token].errors)
}

fn last_error_of(token: usize) -> String {
    LOG3.with(|l| l.borrow()[token].last_error.clone())
}

// ---- the shadow state machine ---------------------------------------------------------------

/// The state of an instance as the harness expects it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Instantiated,
    Initialization,
    Step,
    Event,
    ContinuousTime,
    Terminated,
    Error,
}

const I: u8 = 1;
const N: u8 = 2;
const S: u8 = 4;
const EV: u8 = 8;
const CT: u8 = 16;
const T: u8 = 32;
const E: u8 = 64;
const ANY: u8 = I | N | S | EV | CT | T | E;
/// Where the getters are allowed (FMI 3.0: not before Initialization Mode).
const GET: u8 = N | S | EV | CT | T | E;
/// Where the setters are allowed (which variable may be set is checked per variable).
const SET: u8 = I | N | S | EV | CT;

impl Mode {
    fn bit(self) -> u8 {
        match self {
            Mode::Instantiated => I,
            Mode::Initialization => N,
            Mode::Step => S,
            Mode::Event => EV,
            Mode::ContinuousTime => CT,
            Mode::Terminated => T,
            Mode::Error => E,
        }
    }
}

/// Which interface a function belongs to.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Iface {
    Both,
    Cs,
    Me,
}

/// One function as the harness checks it: its C name (the prefix of its error messages),
/// the states it is allowed in (FMI 3.0 §3.2, with this FMU's documented extensions:
/// `fmi3Terminate` also in Instantiated and Initialization Mode, the FMU state functions
/// everywhere, `fmi3Reset` in Error) and its interface.
#[derive(Clone, Copy)]
struct Call {
    name: &'static str,
    allowed: u8,
    iface: Iface,
}

const fn call(name: &'static str, allowed: u8, iface: Iface) -> Call {
    Call { name, allowed, iface }
}

/// What a saved state restores.
#[derive(Clone, Copy, Debug)]
struct Saved {
    mode: Mode,
    time: f64,
    stop: Option<f64>,
}

struct Live3 {
    c: fmi3Instance,
    token: usize,
    /// Taken from the pool (given back instead of freed).
    pooled: bool,
    me: bool,
    logger: bool,
    mode: Mode,
    time: f64,
    stop: Option<f64>,
}

impl Live3 {
    fn saved(&self) -> Saved {
        Saved { mode: self.mode, time: self.time, stop: self.stop }
    }
}

/// The getters and setters of [`Session3::other_types`] (Float32 and Int8 twice, so that
/// they are drawn as often as the others).
const OTHER_NAMES: [[&str; 2]; 14] = [
    ["fmi3GetInt32", "fmi3SetInt32"],
    ["fmi3GetFloat32", "fmi3SetFloat32"],
    ["fmi3GetInt8", "fmi3SetInt8"],
    ["fmi3GetUInt8", "fmi3SetUInt8"],
    ["fmi3GetInt16", "fmi3SetInt16"],
    ["fmi3GetUInt16", "fmi3SetUInt16"],
    ["fmi3GetUInt32", "fmi3SetUInt32"],
    ["fmi3GetInt64", "fmi3SetInt64"],
    ["fmi3GetUInt64", "fmi3SetUInt64"],
    ["fmi3GetString", "fmi3SetString"],
    ["fmi3GetBinary", "fmi3SetBinary"],
    ["fmi3GetFloat32", "fmi3SetFloat32"],
    ["fmi3GetInt8", "fmi3SetInt8"],
    ["fmi3GetClock", "fmi3SetClock"],
];

/// An out byte not written yet (no `bool`).
const UNWRITTEN: u8 = 0xa5;
/// A Float64 not written yet.
const UNWRITTEN_F64: u64 = 0x7ff8_dead_beef_0003;

/// A count no array can have: `SIZE_MAX` elements of any type exceed `isize::MAX` bytes.
const NO_ARRAY: usize = usize::MAX;

struct Session3<'a, 'd> {
    api: &'a Api3,
    r: Reader<'d>,
    insts: Vec<Live3>,
    states: Vec<(fmi3FMUState, Saved)>,
    /// Serialized states (never corrupted in place) and what they restore.
    blobs: Vec<(Vec<u8>, Saved)>,
    tokens_used: [bool; N_TOKENS],
    serialized_size: Option<usize>,
    substeps: f64,
    /// `fmi3Instantiate*` calls of this input that reach the instantiation token check
    /// (each renders the FMI 3.0 model description: see [`Pooled`]).
    expensive_instantiations: usize,
}

/// An instance kept for the whole fuzzing process and handed to the inputs that
/// instantiate with valid arguments and a logger: `fmi3Reset` and `fmi3SetDebugLogging`
/// make it what `fmi3Instantiate*` would return (the Instantiated state, the start values,
/// the log filter of `loggingOn`), so an input behaves the same whichever it gets. Every
/// instantiation renders the FMI 3.0 model description to compute the token it checks
/// (about 1 ms in release, 20 ms with AddressSanitizer and coverage), which made a fresh
/// instance per input the whole cost of an input; real instantiations are still made for
/// the other arguments, at most [`EXPENSIVE_PER_INPUT`] per input that reach the token
/// check.
struct Pooled {
    c: usize,
    me: bool,
    token: usize,
    in_use: bool,
}

const EXPENSIVE_PER_INPUT: usize = 1;

/// The pool (process-wide statics, so that the sanitizer's leak check at exit sees the
/// instances as reachable).
static POOL: std::sync::Mutex<Vec<Pooled>> = std::sync::Mutex::new(Vec::new());
/// An FMI 2.0 instance of the model, kept likewise (reset before each use).
static FMI2_POOL: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn pool() -> std::sync::MutexGuard<'static, Vec<Pooled>> {
    POOL.lock().unwrap_or_else(|e| e.into_inner())
}

/// A pooled instance of the interface, reset, with the log filter of `logging_on`.
fn take_pooled(api: &Api3, me: bool, logging_on: bool) -> (fmi3Instance, usize) {
    let f = &api.f;
    let found = {
        let mut p = pool();
        let i = p.iter().position(|e| !e.in_use && e.me == me);
        i.map(|i| {
            p[i].in_use = true;
            (p[i].c as fmi3Instance, p[i].token)
        })
    };
    let (c, token) = found.unwrap_or_else(|| {
        let token = REAL_TOKENS + pool().len();
        ensure!(token < N_TOKENS, "the pool is full");
        let name = CString::new(format!("pool{token}")).unwrap();
        let tok = CString::new(api.token.clone()).unwrap();
        CURRENT.set(token);
        // SAFETY: valid strings; the harness's logger with the pool's own token.
        let c = unsafe {
            if me {
                (f.instantiate_model_exchange)(
                    name.as_ptr(),
                    tok.as_ptr(),
                    std::ptr::null(),
                    false,
                    false,
                    env3(token),
                    Some(fuzz_log3),
                )
            } else {
                (f.instantiate_co_simulation)(
                    name.as_ptr(),
                    tok.as_ptr(),
                    std::ptr::null(),
                    false,
                    false,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    env3(token),
                    Some(fuzz_log3),
                    None,
                )
            }
        };
        CURRENT.set(usize::MAX);
        ensure!(!c.is_null(), "fmi3Instantiate with valid arguments returned NULL");
        pool().push(Pooled { c: c as usize, me, token, in_use: true });
        (c, token)
    });
    CURRENT.set(token);
    // SAFETY: `c` is a live pooled instance; no categories.
    unsafe {
        ensure!((f.reset)(c) == OK, "fmi3Reset of a pooled instance");
        ensure!(
            (f.set_debug_logging)(c, logging_on, 0, std::ptr::null()) == OK,
            "fmi3SetDebugLogging of a pooled instance"
        );
    }
    CURRENT.set(usize::MAX);
    (c, token)
}

fn give_back(c: fmi3Instance) {
    let mut p = pool();
    let e = p.iter_mut().find(|e| e.c == c as usize).expect("a pooled instance");
    e.in_use = false;
}

/// The pooled FMI 2.0 instance, reset.
fn fmi2_instance(api: &Api3) -> fmi2Component {
    let f2 = &api.fmi2;
    let mut c = FMI2_POOL.load(std::sync::atomic::Ordering::Relaxed) as fmi2Component;
    if c.is_null() {
        let guid = CString::new(api.guid2.clone()).unwrap();
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        // SAFETY: valid strings and callbacks (no logger).
        c = unsafe { (f2.instantiate)(c"fmi2".as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0) };
        ensure!(!c.is_null(), "fmi2Instantiate with valid arguments returned NULL");
        FMI2_POOL.store(c as usize, std::sync::atomic::Ordering::Relaxed);
    }
    // SAFETY: `c` is a live FMI 2.0 instance.
    ensure!(unsafe { (f2.reset)(c) } == OK, "fmi2Reset of the pooled FMI 2.0 instance");
    c
}

/// Target 3: a random sequence of FMI 3.0 calls on one FMU.
pub fn fmi3_calls(api: &Api3, data: &[u8]) {
    let mut s = Session3 {
        api,
        r: Reader { data, pos: 0 },
        insts: Vec::new(),
        states: Vec::new(),
        blobs: Vec::new(),
        tokens_used: [false; N_TOKENS],
        serialized_size: None,
        substeps: 0.0,
        expensive_instantiations: 0,
    };
    let mut ops = 0;
    while !s.r.done() && ops < 96 {
        ops += 1;
        let op = s.r.u8() % 26;
        s.op(op);
    }
    s.cleanup();
}

/// A requested value reference and what the harness knows of it.
#[derive(Clone, Copy)]
enum Known {
    /// An FMI 3.0 variable: its table type, first table index and number of elements.
    Var(VarType, usize, usize),
    Time,
    Z,
    /// An element of an array, or no value reference of the FMU at all.
    Invalid,
}

/// `FUZZ3_TRACE=1`: every checked call, its instance (token, Model Exchange, shadow state)
/// and status on stderr, to read what an input does (`target/.../fmi3_calls_plant input`).
fn trace() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("FUZZ3_TRACE").is_some_and(|v| v == "1"))
}

fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

impl Session3<'_, '_> {
    // ---- choosing --------------------------------------------------------------------

    /// The instance of a call: a live one, or (when there is none, or now and then) NULL.
    fn pick(&mut self) -> Option<usize> {
        if self.insts.is_empty() || self.r.u8() == 0xff {
            return None;
        }
        Some(self.r.u8() as usize % self.insts.len())
    }

    fn c(&self, k: Option<usize>) -> fmi3Instance {
        k.map_or(std::ptr::null_mut(), |k| self.insts[k].c)
    }

    fn vr(&mut self) -> u32 {
        let api = self.api;
        let n = api.vars.len();
        match self.r.u8() {
            0..=191 => api.vars[self.r.u16() as usize % n].vr,
            192..=207 => {
                // An element other than the first of an array.
                let arrays: Vec<&Variable3> = api.vars.iter().filter(|v| v.len > 1).collect();
                let a = arrays[self.r.u8() as usize % arrays.len()];
                a.vr + 1 + u32::from(self.r.u8()) % (a.len as u32 - 1)
            }
            208..=215 => api.time_vr,
            216..=223 => api.z_vr.unwrap_or(api.time_vr + 1),
            b @ 224..=239 => api.time_vr + 2 + u32::from(b - 224),
            b @ 240..=247 => u32::MAX - u32::from(b - 240),
            _ => self.r.u32(),
        }
    }

    fn vrs(&mut self) -> Vec<u32> {
        let n = self.r.u8() as usize % 6;
        (0..n).map(|_| self.vr()).collect()
    }

    fn known(&self, vr: u32) -> Known {
        let api = self.api;
        if vr == api.time_vr {
            return Known::Time;
        }
        if Some(vr) == api.z_vr {
            return Known::Z;
        }
        match api.vars.iter().find(|v| v.vr == vr) {
            Some(v) => Known::Var(api.table[v.vr as usize].ty, v.vr as usize, v.len),
            None => Known::Invalid,
        }
    }

    /// The number of values `vrs` name when each is a valid value reference of type `ty`
    /// (`time` and `z` only for Float64 reads), else `None`.
    fn count(&self, vrs: &[u32], ty: VarType, reading: bool) -> Option<usize> {
        let mut n = 0;
        for &vr in vrs {
            n += match self.known(vr) {
                Known::Var(t, _, len) if t == ty => len,
                Known::Time if ty == VarType::Real && reading => 1,
                Known::Z if ty == VarType::Real && reading => self.api.n_z,
                _ => return None,
            };
        }
        Some(n)
    }

    /// The `nValues` of a call: mostly right, sometimes one off, 0, or no array's count.
    fn n_values(&mut self, expected: Option<usize>, nvr: usize) -> usize {
        let right = expected.unwrap_or(nvr);
        match self.r.u8() {
            0..=199 => right,
            200..=214 => right + 1,
            215..=229 => right.saturating_sub(1),
            230..=244 => 0,
            245..=254 => self.r.u8() as usize % 40,
            _ => NO_ARRAY,
        }
    }

    /// Whether a `values` buffer of `n` elements may be allocated (else the count is one no
    /// array can have, and a one-element buffer is passed).
    fn buffer_len(n: usize) -> usize {
        if n == NO_ARRAY { 1 } else { n }
    }

    /// NULL (now and then, or always for `NO_ARRAY`-free zero counts when the input says so)
    /// or the array.
    fn ptr<T>(&mut self, v: &[T]) -> *const T {
        if self.r.u8().is_multiple_of(8) { std::ptr::null() } else { v.as_ptr() }
    }

    fn ptr_mut<T>(&mut self, v: &mut [T]) -> *mut T {
        if self.r.u8().is_multiple_of(8) { std::ptr::null_mut() } else { v.as_mut_ptr() }
    }

    /// The value-reference array and its count: mostly the array, NULL now and then, and
    /// `SIZE_MAX` (no array's count) rarely.
    fn vr_array(&mut self, vrs: &[u32]) -> (*const u32, usize) {
        match self.r.u8() {
            b if b.is_multiple_of(8) => (std::ptr::null(), vrs.len()),
            255 => (vrs.as_ptr(), NO_ARRAY),
            _ => (vrs.as_ptr(), vrs.len()),
        }
    }

    fn free_token(&mut self) -> Option<usize> {
        let t = self.tokens_used[..REAL_TOKENS].iter().position(|u| !u)?;
        self.tokens_used[t] = true;
        Some(t)
    }

    // ---- the checks around every call ------------------------------------------------------

    /// Makes one call of `f` on instance `k` (or on NULL) and checks what every call must
    /// satisfy; returns the status. `warning` and `discard` say whether those statuses may
    /// come back.
    fn call(&mut self, k: Option<usize>, f: Call, warning: bool, discard: bool, body: impl FnOnce() -> u32) -> u32 {
        let token = k.map(|k| self.insts[k].token);
        let before = token.map_or(0, errors_of);
        CURRENT.set(token.unwrap_or(usize::MAX));
        let st = body();
        CURRENT.set(usize::MAX);
        let name = f.name;
        if trace() {
            let at = k.map(|k| (self.insts[k].token, self.insts[k].me, self.insts[k].mode));
            eprintln!("fmi3 trace: {name} on {at:?} -> {st}");
        }
        ensure!(st != FATAL, "{name} returned fmi3Fatal");
        ensure!(
            st == OK || st == ERROR || (st == WARNING && warning) || (st == DISCARD && discard),
            "{name} returned {st}"
        );
        let Some(k) = k else {
            ensure!(st == ERROR, "{name}(NULL, ...) returned {st}");
            return st;
        };
        let live = &self.insts[k];
        let iface_ok = match f.iface {
            Iface::Both => true,
            Iface::Cs => !live.me,
            Iface::Me => live.me,
        };
        let permitted = iface_ok && f.allowed & live.mode.bit() != 0;
        ensure!(
            permitted || st == ERROR,
            "{name} on a {} instance in {:?} returned {st} (allowed in {:#09b})",
            if live.me { "Model Exchange" } else { "Co-Simulation" },
            live.mode,
            f.allowed
        );
        ensure!(
            st != DISCARD || matches!(live.mode, Mode::Event | Mode::ContinuousTime),
            "{name} returned fmi3Discard in {:?}",
            live.mode
        );
        if live.logger {
            let (after, last) = (errors_of(live.token), last_error_of(live.token));
            if st == ERROR {
                ensure!(
                    after > before && last.strip_prefix(name).is_some_and(|rest| rest.starts_with(": ")),
                    "{name} returned fmi3Error; the last error logged is {last:?} ({} new)",
                    after - before
                );
            } else {
                ensure!(after == before, "{name} returned {st} but logged the error {last:?}");
            }
        }
        if st == ERROR {
            self.insts[k].mode = Mode::Error;
        }
        st
    }

    // ---- the operations ----------------------------------------------------------------------

    fn op(&mut self, op: u8) {
        let api = self.api;
        let f = &api.f;
        match op {
            0 => self.instantiate(),
            1 => {
                if !self.insts.is_empty() {
                    let k = self.r.u8() as usize % self.insts.len();
                    let live = self.insts.swap_remove(k);
                    self.release(live);
                }
            }
            2 => {
                let k = self.pick();
                let c = self.c(k);
                let (tol_def, tol, start) = (self.r.bit(), value(&mut self.r), time(&mut self.r));
                let (stop_def, stop) = (self.r.bit(), time(&mut self.r));
                let valid = start.is_finite()
                    && (!stop_def || (stop.is_finite() && stop >= start))
                    && (!tol_def || (tol.is_finite() && tol > 0.0));
                let mode = k.map(|k| self.insts[k].mode);
                // SAFETY: `c` is NULL or live.
                let st = self.call(k, call("fmi3EnterInitializationMode", I, Iface::Both), false, false, || unsafe {
                    (f.enter_initialization_mode)(c, tol_def, tol, start, stop_def, stop)
                });
                if let Some(k) = k {
                    let predicted = mode == Some(Mode::Instantiated) && valid;
                    ensure!(
                        (st == OK) == predicted,
                        "fmi3EnterInitializationMode({start}, {stop_def}, {stop}, {tol_def}, {tol}) in {mode:?} returned {st}"
                    );
                    if st == OK {
                        let l = &mut self.insts[k];
                        l.mode = Mode::Initialization;
                        l.time = start;
                        l.stop = stop_def.then_some(stop);
                    }
                }
            }
            3 => {
                let k = self.pick();
                let c = self.c(k);
                // SAFETY: `c` is NULL or live.
                let st = self.call(k, call("fmi3ExitInitializationMode", N, Iface::Both), false, false, || unsafe {
                    (f.exit_initialization_mode)(c)
                });
                if let (Some(k), OK) = (k, st) {
                    let l = &mut self.insts[k];
                    l.mode = if l.me { Mode::Event } else { Mode::Step };
                }
            }
            4 => {
                let k = self.pick();
                let c = self.c(k);
                let allowed = I | N | S | EV | CT | T;
                let mode = k.map(|k| self.insts[k].mode);
                // SAFETY: `c` is NULL or live.
                let st = self
                    .call(k, call("fmi3Terminate", allowed, Iface::Both), false, false, || unsafe { (f.terminate)(c) });
                if let Some(k) = k {
                    ensure!((st == OK) == (mode != Some(Mode::Error)), "fmi3Terminate in {mode:?} returned {st}");
                    if st == OK {
                        self.insts[k].mode = Mode::Terminated;
                    }
                }
            }
            5 => {
                let k = self.pick();
                let c = self.c(k);
                // SAFETY: `c` is NULL or live.
                let st = self.call(k, call("fmi3Reset", ANY, Iface::Both), false, false, || unsafe { (f.reset)(c) });
                if let Some(k) = k {
                    ensure!(st == OK, "fmi3Reset of a live instance returned {st}");
                    let l = &mut self.insts[k];
                    (l.mode, l.time, l.stop) = (Mode::Instantiated, 0.0, None);
                }
            }
            6 => self.set_float64(),
            7 => self.get_float64(),
            8 => self.booleans(),
            9 => self.other_types(),
            10 => {
                let k = self.pick();
                let t = match (k, self.r.u8() % 8) {
                    (Some(k), 0..=4) => self.insts[k].time,
                    (Some(k), 5) => self.insts[k].time + 1e-15,
                    (_, 6) => time(&mut self.r),
                    _ => 0.0,
                };
                let h = step_size(&mut self.r);
                self.do_step(k, t, h, true);
            }
            11 => self.get_fmu_state(),
            12 => {
                let k = self.pick();
                if self.states.is_empty() || self.r.u8().is_multiple_of(8) {
                    let c = self.c(k);
                    // SAFETY: `c` is NULL or live; NULL is refused.
                    self.call(k, call("fmi3SetFMUState", ANY, Iface::Both), false, false, || unsafe {
                        (f.set_fmu_state)(c, std::ptr::null_mut())
                    });
                } else {
                    let i = self.r.u8() as usize % self.states.len();
                    self.set_fmu_state(k, i);
                }
            }
            13 => self.free_fmu_state(),
            14 => self.serialize(),
            15 => self.deserialize(),
            16 => {
                let k = self.pick();
                let c = self.c(k);
                let on = self.r.bit();
                let n = self.r.u8() as usize % 4;
                let mut known = true;
                let cats: Vec<fmi3String> = (0..n)
                    .map(|_| {
                        let i = self.r.u8() as usize % (CATEGORIES.len() + 1);
                        known &= i < 4;
                        CATEGORIES.get(i).map_or(std::ptr::null(), |c| c.as_ptr())
                    })
                    .collect();
                let p = self.ptr(&cats);
                let valid = known && (n == 0 || !p.is_null());
                // SAFETY: `c` is NULL or live; `p` is NULL or `n` strings.
                let st = self.call(k, call("fmi3SetDebugLogging", ANY, Iface::Both), false, false, || unsafe {
                    (f.set_debug_logging)(c, on, n, p)
                });
                if let Some(k) = k {
                    let mode = self.insts[k].mode;
                    ensure!(
                        (st == OK) == valid,
                        "fmi3SetDebugLogging (valid arguments: {valid}) in {mode:?} returned {st}"
                    );
                }
            }
            17 => self.model_exchange(),
            18 => self.directional(),
            19 => self.dependencies(),
            20 => self.capabilities(),
            21 => self.fmi2_on_fmi3(),
            22 => self.cross(),
            23 => {
                let k = self.pick();
                for _ in 0..self.r.u8() % 16 {
                    let t = k.map_or(0.0, |k| self.insts[k].time);
                    self.do_step(k, t, 1e-3, false);
                }
            }
            24 => self.euler_steps(),
            _ => {
                // SAFETY: a static string.
                ensure!(unsafe { CStr::from_ptr((f.get_version)()) } == c"3.0", "fmi3GetVersion");
                let t = self.free_token().expect("a token (at most 3 instances use them)");
                CURRENT.set(t);
                let before = errors_of(t);
                let name = CString::new(format!("se{t}")).unwrap();
                let token = CString::new(api.token.clone()).unwrap();
                // SAFETY: valid strings and the harness's logger.
                let c = unsafe {
                    (f.instantiate_scheduled_execution)(
                        name.as_ptr(),
                        token.as_ptr(),
                        std::ptr::null(),
                        false,
                        false,
                        env3(t),
                        Some(fuzz_log3),
                        None,
                        None,
                        None,
                    )
                };
                CURRENT.set(usize::MAX);
                self.tokens_used[t] = false;
                ensure!(c.is_null(), "fmi3InstantiateScheduledExecution returned an instance");
                ensure!(
                    errors_of(t) == before + 1 && last_error_of(t).starts_with("fmi3InstantiateScheduledExecution: "),
                    "fmi3InstantiateScheduledExecution logged {:?}",
                    last_error_of(t)
                );
            }
        }
    }

    fn instantiate(&mut self) {
        if self.insts.len() >= MAX_INSTANCES {
            return;
        }
        let Some(token) = self.free_token() else { return };
        self.tokens_used[token] = false;
        let api = self.api;
        let f = &api.f;
        let (flags, more) = (self.r.u8(), self.r.u8());
        let long = "n".repeat(3000);
        let (name, name_ok): (Option<CString>, bool) = match flags & 3 {
            0 => (Some(CString::new(format!("fuzz{token}")).unwrap()), true),
            1 => (Some(CString::default()), false),
            2 => (None, false),
            _ => (Some(CString::new(if more & 8 != 0 { long } else { "50% %s%n%x %".into() }).unwrap()), true),
        };
        let (tok, token_ok): (Option<CString>, bool) = match (flags >> 2) & 3 {
            0 | 1 => (Some(CString::new(api.token.clone()).unwrap()), true),
            2 => (Some(CString::new(api.guid2.clone()).unwrap()), false),
            _ => (None, false),
        };
        let resource: Option<&CStr> = match (flags >> 4) & 3 {
            0 => Some(c"/fuzz/resources/"),
            1 => None,
            2 => Some(c"not a path %s"),
            _ => Some(c"\xff\xfe"),
        };
        let me = (flags >> 6) & 1 == 1;
        let event_mode_used = !me && (flags >> 7) & 1 == 1 && more & 1 == 1;
        let required = [0u32, 1, 2];
        let n_required = if more & 2 != 0 { 3 } else { 0 };
        let logger = !more.is_multiple_of(8);
        let valid = name_ok && token_ok && !event_mode_used && (!me || api.model_exchange);
        if valid && logger && more & 0x80 == 0 {
            let (c, token) = take_pooled(api, me, more & 32 != 0);
            self.insts.push(Live3 {
                c,
                token,
                pooled: true,
                me,
                logger,
                mode: Mode::Instantiated,
                time: 0.0,
                stop: None,
            });
            return;
        }
        let expensive = name_ok && tok.is_some() && !event_mode_used;
        if expensive {
            if self.expensive_instantiations >= EXPENSIVE_PER_INPUT {
                return;
            }
            self.expensive_instantiations += 1;
        }
        self.tokens_used[token] = true;
        let p = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
        let log: fmi3LogMessageCallback = if logger { Some(fuzz_log3) } else { None };
        let before = errors_of(token);
        CURRENT.set(token);
        // SAFETY: every pointer is NULL or valid for the duration of the call; the logger
        // and its environment outlive the instance.
        let c = unsafe {
            let res = resource.map_or(std::ptr::null(), CStr::as_ptr);
            if me {
                (f.instantiate_model_exchange)(p(&name), p(&tok), res, more & 16 != 0, more & 32 != 0, env3(token), log)
            } else {
                (f.instantiate_co_simulation)(
                    p(&name),
                    p(&tok),
                    res,
                    more & 16 != 0,
                    more & 32 != 0,
                    event_mode_used,
                    more & 64 != 0,
                    required.as_ptr(),
                    n_required,
                    env3(token),
                    log,
                    None,
                )
            }
        };
        CURRENT.set(usize::MAX);
        let what = if me { "fmi3InstantiateModelExchange" } else { "fmi3InstantiateCoSimulation" };
        ensure!(c.is_null() != valid, "{what}: valid arguments = {valid}, instance = {c:p}");
        if logger {
            let (after, last) = (errors_of(token), last_error_of(token));
            if valid {
                ensure!(after == before, "{what} succeeded but logged the error {last:?}");
            } else {
                ensure!(
                    after == before + 1 && last.starts_with(&format!("{what}: ")),
                    "{what} refused: the error logged is {last:?}"
                );
            }
        }
        if c.is_null() {
            self.tokens_used[token] = false;
        } else {
            self.insts.push(Live3 {
                c,
                token,
                pooled: false,
                me,
                logger,
                mode: Mode::Instantiated,
                time: 0.0,
                stop: None,
            });
        }
    }

    // ---- values --------------------------------------------------------------------------

    /// Whether setting the table entry `i` to `x` is accepted in `mode` (causality,
    /// variability, finiteness, min and max), as the variable table says.
    fn settable(&self, i: usize, x: f64, mode: Mode) -> bool {
        let v = &self.api.table[i];
        let when = match (v.causality, v.variability) {
            (Causality::Input, Variability::Continuous) => I | N | EV | CT | S,
            (Causality::Input, _) => I | N | EV | S,
            (Causality::Parameter, Variability::Tunable) => I | N | EV | S,
            (Causality::Parameter, Variability::Fixed) => I | N,
            _ => 0,
        };
        when & mode.bit() != 0 && x.is_finite() && v.min.is_none_or(|lo| x >= lo) && v.max.is_none_or(|hi| x <= hi)
    }

    /// Whether a setter of type `ty` on instance `k` (in its current shadow state) with
    /// valid arrays succeeds: every value reference a variable of that type, `nValues` the
    /// number of values they name, every value acceptable for its variable now.
    fn predict_set(&self, k: usize, ty: VarType, vrs: &[u32], values: &[f64], n: usize) -> bool {
        let mode = self.insts[k].mode;
        if SET & mode.bit() == 0 || self.count(vrs, ty, false) != Some(n) {
            return false;
        }
        let mut at = 0;
        for &vr in vrs {
            let Known::Var(_, first, len) = self.known(vr) else { return false };
            for i in first..first + len {
                if !self.settable(i, values[at], mode) {
                    return false;
                }
                at += 1;
            }
        }
        true
    }

    fn set_float64(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let vrs = self.vrs();
        let n = self.n_values(self.count(&vrs, VarType::Real, false), vrs.len());
        let vals: Vec<f64> = (0..Self::buffer_len(n)).map(|_| value(&mut self.r)).collect();
        let (pv, nvr) = self.vr_array(&vrs);
        let px = self.ptr(&vals);
        let arrays_ok = nvr == vrs.len() && (vrs.is_empty() || !pv.is_null()) && (n == 0 || !px.is_null());
        let predicted = k.map(|k| arrays_ok && n != NO_ARRAY && self.predict_set(k, VarType::Real, &vrs, &vals, n));
        // SAFETY: `c` is NULL or live; each array has its count (or NO_ARRAY).
        let st = self.call(k, call("fmi3SetFloat64", SET, Iface::Both), false, false, || unsafe {
            (f.set_float64)(c, pv, nvr, px, n)
        });
        if let Some(p) = predicted {
            ensure!(
                (st == OK) == p,
                "fmi3SetFloat64({vrs:?}, nValues = {n}, {vals:?}) returned {st}, predicted OK = {p}"
            );
        }
    }

    fn get_float64(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let vrs = self.vrs();
        let expected = self.count(&vrs, VarType::Real, true);
        let n = self.n_values(expected, vrs.len());
        let mut out = vec![f64::from_bits(UNWRITTEN_F64); Self::buffer_len(n)];
        let (pv, nvr) = self.vr_array(&vrs);
        let px = self.ptr_mut(&mut out);
        let valid =
            nvr == vrs.len() && expected == Some(n) && (vrs.is_empty() || !pv.is_null()) && (n == 0 || !px.is_null());
        let now = k.map(|k| self.insts[k].time);
        // SAFETY: `c` is NULL or live; each array has its count (or NO_ARRAY).
        let st = self.call(k, call("fmi3GetFloat64", GET, Iface::Both), false, true, || unsafe {
            (f.get_float64)(c, pv, nvr, px, n)
        });
        ensure!(valid || st == ERROR, "fmi3GetFloat64({vrs:?}, nValues = {n}) returned {st} (a wrong request)");
        if st != OK {
            ensure!(out.iter().all(|x| x.to_bits() == UNWRITTEN_F64), "fmi3GetFloat64 returned {st} but wrote {out:?}");
            return;
        }
        ensure!(out.iter().all(|x| x.is_finite()), "fmi3GetFloat64({vrs:?}) OK with non-finite values {out:?}");
        let mut at = 0;
        for &vr in &vrs {
            match self.known(vr) {
                Known::Time => {
                    let t = now.unwrap_or(f64::NAN);
                    ensure!(same_bits(out[at], t), "fmi3GetFloat64(time) = {} but the time is {t}", out[at]);
                    at += 1;
                }
                Known::Z => at += api.n_z,
                Known::Var(_, _, len) => at += len,
                Known::Invalid => broken(format_args!("fmi3GetFloat64 accepted the value reference {vr}")),
            }
        }
    }

    fn booleans(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let vrs = self.vrs();
        let expected = self.count(&vrs, VarType::Boolean, false);
        let n = self.n_values(expected, vrs.len());
        let (pv, nvr) = self.vr_array(&vrs);
        if self.r.bit() {
            // Any byte is an fmi3Boolean a C host may pass; every non-zero one is true.
            let bytes: Vec<u8> =
                (0..Self::buffer_len(n)).map(|_| [0, 1, 2, 0x80, 0xff][self.r.u8() as usize % 5]).collect();
            let px = self.ptr(&bytes);
            let as_f64: Vec<f64> = bytes.iter().map(|&b| if b != 0 { 1.0 } else { 0.0 }).collect();
            let arrays_ok = nvr == vrs.len() && (vrs.is_empty() || !pv.is_null()) && (n == 0 || !px.is_null());
            let predicted =
                k.map(|k| arrays_ok && n != NO_ARRAY && self.predict_set(k, VarType::Boolean, &vrs, &as_f64, n));
            // SAFETY: `c` is NULL or live; `px` has `n` bytes (or NO_ARRAY), read as bytes.
            let st = self.call(k, call("fmi3SetBoolean", SET, Iface::Both), false, false, || unsafe {
                (f.set_boolean)(c, pv, nvr, px.cast::<fmi3Boolean>(), n)
            });
            if let Some(p) = predicted {
                ensure!(
                    (st == OK) == p,
                    "fmi3SetBoolean({vrs:?}, nValues = {n}, {bytes:?}) returned {st}, predicted OK = {p}"
                );
            }
        } else {
            let mut out = vec![UNWRITTEN; Self::buffer_len(n)];
            let px = self.ptr_mut(&mut out);
            let valid = nvr == vrs.len()
                && self.count(&vrs, VarType::Boolean, true) == Some(n)
                && (vrs.is_empty() || !pv.is_null())
                && (n == 0 || !px.is_null());
            // SAFETY: `c` is NULL or live; `px` has `n` writable bytes (or NO_ARRAY).
            let st = self.call(k, call("fmi3GetBoolean", GET, Iface::Both), false, true, || unsafe {
                (f.get_boolean)(c, pv, nvr, px.cast::<fmi3Boolean>(), n)
            });
            ensure!(valid || st == ERROR, "fmi3GetBoolean({vrs:?}, nValues = {n}) returned {st} (a wrong request)");
            if st == OK {
                ensure!(out.iter().all(|&b| b <= 1), "fmi3GetBoolean wrote bytes other than 0 and 1: {out:?}");
            } else {
                ensure!(out.iter().all(|&b| b == UNWRITTEN), "fmi3GetBoolean returned {st} but wrote {out:?}");
            }
        }
    }

    /// `fmi3Get/SetInt32` (no Int32 variables here) and the getters and setters of the
    /// types without variables: only the empty request (no value reference, `nValues` 0)
    /// succeeds; NULL and misaligned value arrays are refused.
    fn other_types(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let vrs: Vec<u32> = match self.r.u8() % 4 {
            0 | 1 => Vec::new(),
            _ => self.vrs(),
        };
        let which = self.r.u8() % 28;
        let clock = which / 2 == 13;
        let n = if clock { vrs.len() } else { self.n_values(if vrs.is_empty() { Some(0) } else { None }, vrs.len()) };
        // 8-byte aligned storage for any element type, one more element for the misaligned
        // pointer.
        let mut store = vec![0u64; Self::buffer_len(n) + 1];
        let misaligned = self.r.u8() % 8 == 1 && n > 0;
        let base = if self.r.u8().is_multiple_of(8) { std::ptr::null_mut() } else { store.as_mut_ptr().cast::<u8>() };
        let p = if misaligned && !base.is_null() { base.wrapping_add(1) } else { base };
        let (pv, nvr) = self.vr_array(&vrs);
        let mut sizes = vec![0usize; Self::buffer_len(n)];
        let getter = which.is_multiple_of(2);
        let fname = OTHER_NAMES[which as usize / 2][usize::from(!getter)];
        let valid = nvr == vrs.len() && vrs.is_empty() && n == 0;
        let allowed = if getter { GET } else { SET };
        let predicted = k.map(|k| valid && allowed & self.insts[k].mode.bit() != 0);
        let ps = sizes.as_mut_ptr();
        // SAFETY: `c` is NULL or live; `p` is NULL or has room for `n` elements of any of
        // these types (8 bytes each at most) after the misalignment, or `n` is NO_ARRAY;
        // `ps` has `n` sizes.
        let st = self.call(k, call(fname, allowed, Iface::Both), false, false, || unsafe {
            match (which / 2, getter) {
                (0, true) => (f.get_int32)(c, pv, nvr, p.cast(), n),
                (0, false) => (f.set_int32)(c, pv, nvr, p.cast_const().cast(), n),
                (1 | 11, true) => (f.get_float32)(c, pv, nvr, p.cast(), n),
                (1 | 11, false) => (f.set_float32)(c, pv, nvr, p.cast_const().cast(), n),
                (2 | 12, true) => (f.get_int8)(c, pv, nvr, p.cast(), n),
                (2 | 12, false) => (f.set_int8)(c, pv, nvr, p.cast_const().cast(), n),
                (3, true) => (f.get_uint8)(c, pv, nvr, p, n),
                (3, false) => (f.set_uint8)(c, pv, nvr, p.cast_const(), n),
                (4, true) => (f.get_int16)(c, pv, nvr, p.cast(), n),
                (4, false) => (f.set_int16)(c, pv, nvr, p.cast_const().cast(), n),
                (5, true) => (f.get_uint16)(c, pv, nvr, p.cast(), n),
                (5, false) => (f.set_uint16)(c, pv, nvr, p.cast_const().cast(), n),
                (6, true) => (f.get_uint32)(c, pv, nvr, p.cast(), n),
                (6, false) => (f.set_uint32)(c, pv, nvr, p.cast_const().cast(), n),
                (7, true) => (f.get_int64)(c, pv, nvr, p.cast(), n),
                (7, false) => (f.set_int64)(c, pv, nvr, p.cast_const().cast(), n),
                (8, true) => (f.get_uint64)(c, pv, nvr, p.cast(), n),
                (8, false) => (f.set_uint64)(c, pv, nvr, p.cast_const().cast(), n),
                (9, true) => (f.get_string)(c, pv, nvr, p.cast(), n),
                (9, false) => (f.set_string)(c, pv, nvr, p.cast_const().cast(), n),
                (10, true) => (f.get_binary)(c, pv, nvr, ps, p.cast(), n),
                (10, false) => (f.set_binary)(c, pv, nvr, ps.cast_const(), p.cast_const().cast(), n),
                (_, true) => (f.get_clock)(c, pv, nvr, p.cast()),
                (_, false) => (f.set_clock)(c, pv, nvr, p.cast_const().cast()),
            }
        });
        if let Some(p) = predicted {
            ensure!(
                (st == OK) == p,
                "{fname}({vrs:?}, nValues = {n}) returned {st}, predicted OK = {p} (no variables of this type)"
            );
        }
        ensure!(store.iter().all(|&w| w == 0), "{fname} wrote into the values");
    }
}

impl Session3<'_, '_> {
    // ---- stepping ------------------------------------------------------------------------

    /// `fmi3DoStep(t, h)` on `k` (or NULL), skipped when it would take more internal steps
    /// than the budget allows (the step limit is read through `fmi3GetFloat64`, itself a
    /// checked call); with `nulls`, an out argument is NULL now and then.
    fn do_step(&mut self, k: Option<usize>, t: f64, h: f64, nulls: bool) {
        let api = self.api;
        let f = &api.f;
        if let Some(kk) = k
            && h.is_finite()
            && h > 0.0
            && self.insts[kk].mode == Mode::Step
        {
            let c = self.insts[kk].c;
            let mut limit = f64::NAN;
            let vr = api.step_limit_vr;
            // SAFETY: `c` is live; one value reference, one value.
            let st = self.call(k, call("fmi3GetFloat64", GET, Iface::Both), false, true, || unsafe {
                (f.get_float64)(c, &vr, 1, &mut limit, 1)
            });
            if st == OK {
                let n = (h / limit).ceil();
                let refused_cheaply = n > 1.1e7;
                if !refused_cheaply && self.substeps + n > SUBSTEP_BUDGET {
                    return;
                }
                if !refused_cheaply {
                    self.substeps += n;
                }
            }
        }
        let c = self.c(k);
        let (mut ev, mut term, mut early, mut last) = (UNWRITTEN, UNWRITTEN, UNWRITTEN, f64::from_bits(UNWRITTEN_F64));
        let null = [0; 4].map(|_: u8| nulls && self.r.u8().is_multiple_of(16));
        let pick = |p: *mut u8, null: bool| if null { std::ptr::null_mut() } else { p.cast::<fmi3Boolean>() };
        let (pev, pterm, pearly) =
            (pick(&raw mut ev, null[0]), pick(&raw mut term, null[1]), pick(&raw mut early, null[2]));
        let plast: *mut f64 = if null[3] { std::ptr::null_mut() } else { &raw mut last };
        let no_set_prior = self.r.bit();
        let before = k.map(|k| self.insts[k].time);
        // SAFETY: `c` is NULL or live; each out argument is NULL or a writable byte (written
        // as a bool) or f64.
        let st = self.call(k, call("fmi3DoStep", S, Iface::Cs), false, false, || unsafe {
            (f.do_step)(c, t, h, no_set_prior, pev, pterm, pearly, plast)
        });
        ensure!((h.is_finite() && h > 0.0 && t.is_finite()) || st == ERROR, "fmi3DoStep({t}, {h}) returned {st}");
        let Some(k) = k else {
            ensure!([ev, term, early] == [UNWRITTEN; 3] && last.to_bits() == UNWRITTEN_F64, "fmi3DoStep(NULL) wrote");
            return;
        };
        if null.iter().any(|&n| n) {
            ensure!(st == ERROR, "fmi3DoStep with a NULL out argument returned {st}");
            ensure!(
                [ev, term, early] == [UNWRITTEN; 3] && last.to_bits() == UNWRITTEN_F64,
                "fmi3DoStep with a NULL out argument wrote the others: {ev} {term} {early} {last}"
            );
            return;
        }
        // Every out argument is written, refused or not.
        let want = if st == OK { t + h } else { before.unwrap_or(f64::NAN) };
        ensure!(
            [ev, term, early] == [0; 3] && same_bits(last, want),
            "fmi3DoStep({t}, {h}) returned {st} with eventHandlingNeeded {ev}, terminateSimulation {term}, earlyReturn {early}, lastSuccessfulTime {last} (expected {want})"
        );
        if st == OK {
            self.insts[k].time = t + h;
        }
    }

    // ---- FMU states ----------------------------------------------------------------------

    fn get_fmu_state(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let get = call("fmi3GetFMUState", ANY, Iface::Both);
        match self.r.u8() % 8 {
            0 => {
                // SAFETY: `c` is NULL or live; NULL is refused.
                self.call(k, get, false, false, || unsafe { (f.get_fmu_state)(c, std::ptr::null_mut()) });
            }
            1..=4 if self.states.len() < MAX_STATES => {
                let mut s: fmi3FMUState = std::ptr::null_mut();
                let saved = k.map(|k| self.insts[k].saved());
                // SAFETY: `c` is NULL or live; `s` is a writable NULL.
                let st = self.call(k, get, false, false, || unsafe { (f.get_fmu_state)(c, &mut s) });
                ensure!((st == OK) == !s.is_null(), "fmi3GetFMUState: status {st}, state {s:p}");
                ensure!(k.is_none() || st == OK, "fmi3GetFMUState of a live instance returned {st}");
                if let Some(saved) = saved.filter(|_| st == OK) {
                    self.states.push((s, saved));
                }
            }
            _ if !self.states.is_empty() => {
                let i = self.r.u8() as usize % self.states.len();
                let mut s = self.states[i].0;
                let saved = k.map(|k| self.insts[k].saved());
                // SAFETY: `c` is NULL or live; `s` is a live state of this FMU.
                let st = self.call(k, get, false, false, || unsafe { (f.get_fmu_state)(c, &mut s) });
                ensure!(s == self.states[i].0, "fmi3GetFMUState into a state replaced the pointer");
                if let Some(saved) = saved.filter(|_| st == OK) {
                    self.states[i].1 = saved;
                }
            }
            _ => {}
        }
    }

    /// `fmi3SetFMUState` of state `i` into `k`, with the predicted outcome: a state saved in
    /// Step Mode only into Co-Simulation, one saved in Event or Continuous-Time Mode only
    /// into Model Exchange, one saved in Error with fmi3Warning.
    fn set_fmu_state(&mut self, k: Option<usize>, i: usize) {
        let api = self.api;
        let f = &api.f;
        let c = self.c(k);
        let (s, saved) = self.states[i];
        let predicted = k.map(|k| {
            let me = self.insts[k].me;
            match saved.mode {
                Mode::Step if me => ERROR,
                Mode::Event | Mode::ContinuousTime if !me => ERROR,
                Mode::Error => WARNING,
                _ => OK,
            }
        });
        // SAFETY: `c` is NULL or live; `s` is a live state of this FMU.
        let st =
            self.call(k, call("fmi3SetFMUState", ANY, Iface::Both), true, false, || unsafe { (f.set_fmu_state)(c, s) });
        if let (Some(k), Some(p)) = (k, predicted) {
            ensure!(st == p, "fmi3SetFMUState of a state saved in {:?} returned {st}, expected {p}", saved.mode);
            if st != ERROR {
                let l = &mut self.insts[k];
                (l.mode, l.time, l.stop) = (saved.mode, saved.time, saved.stop);
            }
        }
    }

    fn free_fmu_state(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let free = call("fmi3FreeFMUState", ANY, Iface::Both);
        match self.r.u8() % 4 {
            0 => {
                // SAFETY: `c` is NULL or live; NULL is refused.
                self.call(k, free, false, false, || unsafe { (f.free_fmu_state)(c, std::ptr::null_mut()) });
            }
            1 => {
                let mut s: fmi3FMUState = std::ptr::null_mut();
                // SAFETY: `c` is NULL or live; a NULL state is a no-op.
                let st = self.call(k, free, false, false, || unsafe { (f.free_fmu_state)(c, &mut s) });
                ensure!(k.is_none() || st == OK, "fmi3FreeFMUState of NULL returned {st}");
            }
            _ if !self.states.is_empty() => {
                let i = self.r.u8() as usize % self.states.len();
                let mut s = self.states[i].0;
                // SAFETY: `c` is NULL or live; `s` is a live state of this FMU.
                let st = self.call(k, free, false, false, || unsafe { (f.free_fmu_state)(c, &mut s) });
                ensure!(k.is_none() || st == OK, "fmi3FreeFMUState of a live instance returned {st}");
                ensure!((st == OK) == s.is_null(), "fmi3FreeFMUState: status {st}, pointer {s:p}");
                if st == OK {
                    self.states.swap_remove(i);
                }
            }
            _ => {}
        }
    }

    /// Size, serialize (into buffers of the right size, too small, too large or NULL) and,
    /// when that succeeds, deserialize and serialize again: the same bytes.
    fn serialize(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let (s, saved) = if self.states.is_empty() || self.r.u8().is_multiple_of(8) {
            (std::ptr::null_mut(), None)
        } else {
            let (s, saved) = self.states[self.r.u8() as usize % self.states.len()];
            (s, Some(saved))
        };
        let serializable = k.is_some() && saved.is_some_and(|v| v.mode != Mode::Error);
        let mut size = 0usize;
        let null_size = self.r.u8().is_multiple_of(8);
        let psize: *mut usize = if null_size { std::ptr::null_mut() } else { &raw mut size };
        // SAFETY: `c` is NULL or live; `s` is NULL or a live state; `psize` NULL or writable.
        let st = self.call(k, call("fmi3SerializedFMUStateSize", ANY, Iface::Both), false, false, || unsafe {
            (f.serialized_fmu_state_size)(c, s, psize)
        });
        ensure!((st == OK) == (serializable && !null_size), "fmi3SerializedFMUStateSize returned {st}");
        if st != OK {
            return;
        }
        ensure!(*self.serialized_size.get_or_insert(size) == size, "the serialized size changed to {size}");
        let (len, null) = match self.r.u8() % 6 {
            0 => (size - 1, false),
            1 => (size + 7, false),
            2 => (size, true),
            _ => (size, false),
        };
        let mut buf = vec![0x5au8; len];
        let p = if null { std::ptr::null_mut() } else { buf.as_mut_ptr() };
        let ser = call("fmi3SerializeFMUState", ANY, Iface::Both);
        // SAFETY: `buf` has `len` bytes.
        let st = self.call(k, ser, false, false, || unsafe { (f.serialize_fmu_state)(c, s, p, len) });
        ensure!(
            (st == OK) == (!null && len >= size),
            "fmi3SerializeFMUState into {len} bytes (NULL: {null}) returned {st}"
        );
        if st != OK {
            return;
        }
        ensure!(buf[size..].iter().all(|&b| b == 0x5a), "fmi3SerializeFMUState wrote past the serialized size");
        buf.truncate(size);
        let mut copy: fmi3FMUState = std::ptr::null_mut();
        let de = call("fmi3DeserializeFMUState", ANY, Iface::Both);
        // SAFETY: `buf` has `size` bytes; `copy` is a writable NULL.
        let st =
            self.call(k, de, false, false, || unsafe { (f.deserialize_fmu_state)(c, buf.as_ptr(), size, &mut copy) });
        ensure!(st == OK && !copy.is_null(), "the bytes of fmi3SerializeFMUState were refused: {st}");
        let mut again = vec![0u8; size];
        // SAFETY: as above.
        let st =
            self.call(k, ser, false, false, || unsafe { (f.serialize_fmu_state)(c, copy, again.as_mut_ptr(), size) });
        ensure!(st == OK && again == buf, "serialize(deserialize(bytes)) != bytes");
        // SAFETY: `copy` is a live state.
        let st = self.call(k, call("fmi3FreeFMUState", ANY, Iface::Both), false, false, || unsafe {
            (f.free_fmu_state)(c, &mut copy)
        });
        ensure!(st == OK && copy.is_null(), "fmi3FreeFMUState of a fresh copy");
        let saved = saved.expect("a serializable state");
        if self.blobs.len() < 2 {
            self.blobs.push((buf, saved));
        } else {
            let i = self.r.u8() as usize % 2;
            self.blobs[i] = (buf, saved);
        }
    }

    /// Deserializes a stored blob (maybe corrupted), bytes from the input, or NULL, into a
    /// new or an existing state: accepted exactly when the bytes are a blob unchanged.
    fn deserialize(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let mut source = None;
        let mut bytes: Vec<u8> = match self.r.u8() % 4 {
            0 | 1 if !self.blobs.is_empty() => {
                let j = self.r.u8() as usize % self.blobs.len();
                source = Some(j);
                self.blobs[j].0.clone()
            }
            2 => (0..self.r.u8()).map(|_| self.r.u8()).collect(),
            _ => Vec::new(),
        };
        for _ in 0..self.r.u8() % 3 {
            if !bytes.is_empty() {
                let i = self.r.u16() as usize % bytes.len();
                bytes[i] ^= self.r.u8();
            }
        }
        let null = bytes.is_empty() && self.r.bit();
        let len = if null { self.r.u8() as usize } else { bytes.len() };
        let p = if null { std::ptr::null() } else { bytes.as_ptr() };
        let genuine = source.filter(|&j| !null && self.blobs[j].0 == bytes);
        let de = call("fmi3DeserializeFMUState", ANY, Iface::Both);
        let into = !self.states.is_empty() && self.r.u8().is_multiple_of(4);
        if into {
            let i = self.r.u8() as usize % self.states.len();
            let mut s = self.states[i].0;
            // SAFETY: `c` is NULL or live; `p` is NULL or `len` bytes; `s` a live state.
            let st = self.call(k, de, false, false, || unsafe { (f.deserialize_fmu_state)(c, p, len, &mut s) });
            ensure!(s == self.states[i].0, "fmi3DeserializeFMUState into a state replaced the pointer");
            ensure!(
                k.is_none() || (st == OK) == genuine.is_some(),
                "fmi3DeserializeFMUState (genuine bytes: {}) returned {st}",
                genuine.is_some()
            );
            if let (OK, Some(j)) = (st, genuine) {
                self.states[i].1 = self.blobs[j].1;
            }
        } else {
            let mut s: fmi3FMUState = std::ptr::null_mut();
            // SAFETY: as above; `s` is a writable NULL.
            let st = self.call(k, de, false, false, || unsafe { (f.deserialize_fmu_state)(c, p, len, &mut s) });
            ensure!((st == OK) == !s.is_null(), "fmi3DeserializeFMUState: status {st}, state {s:p}");
            ensure!(
                k.is_none() || (st == OK) == genuine.is_some(),
                "fmi3DeserializeFMUState (genuine bytes: {}) returned {st}",
                genuine.is_some()
            );
            if let (OK, Some(j)) = (st, genuine) {
                if self.states.len() < MAX_STATES {
                    self.states.push((s, self.blobs[j].1));
                } else {
                    // SAFETY: `c` is live (a state came back) and `s` is a live state.
                    let st = self.call(k, call("fmi3FreeFMUState", ANY, Iface::Both), false, false, || unsafe {
                        (f.free_fmu_state)(c, &mut s)
                    });
                    ensure!(st == OK, "fmi3FreeFMUState of a fresh state");
                }
            }
        }
    }

    // ---- Model Exchange ------------------------------------------------------------------

    /// A vector function of Model Exchange (`fmi3GetContinuousStates` and the rest) with a
    /// right or a wrong length; an accepted call wrote every element, finite.
    fn vector(
        &mut self,
        k: Option<usize>,
        name: &'static str,
        allowed: u8,
        g: Vector,
        n: usize,
        discard: bool,
    ) -> (u32, Vec<f64>) {
        let c = self.c(k);
        let mut out = vec![f64::from_bits(UNWRITTEN_F64); Self::buffer_len(n)];
        let p = if n > 0 && self.r.u8().is_multiple_of(16) { std::ptr::null_mut() } else { out.as_mut_ptr() };
        // SAFETY: `c` is NULL or live; `p` is NULL or has `n` writable elements (or NO_ARRAY).
        let st = self.call(k, call(name, allowed, Iface::Me), false, discard, || unsafe { g(c, p, n) });
        if st == OK {
            ensure!(out.len() == n && out.iter().all(|x| x.is_finite()), "{name} OK with {out:?}");
        } else {
            ensure!(out.iter().all(|x| x.to_bits() == UNWRITTEN_F64), "{name} returned {st} but wrote {out:?}");
        }
        (st, out)
    }

    fn count_arg(&mut self, right: usize) -> usize {
        match self.r.u8() % 16 {
            0 => right + 1,
            1 => right.saturating_sub(1),
            2 => 0,
            3 => NO_ARRAY,
            _ => right,
        }
    }

    fn model_exchange(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let (nx, nz) = (api.n_x.max(17), api.n_z.max(3));
        match self.r.u8() % 12 {
            0 => {
                // SAFETY: `c` is NULL or live.
                let st = self.call(k, call("fmi3EnterEventMode", EV | CT, Iface::Me), false, false, || unsafe {
                    (f.enter_event_mode)(c)
                });
                if let (Some(k), OK) = (k, st) {
                    self.insts[k].mode = Mode::Event;
                }
            }
            1 => {
                self.update_discrete_states(k, true);
            }
            2 => {
                // SAFETY: `c` is NULL or live.
                let st = self.call(k, call("fmi3EnterContinuousTimeMode", EV, Iface::Me), false, false, || unsafe {
                    (f.enter_continuous_time_mode)(c)
                });
                if let (Some(k), OK) = (k, st) {
                    self.insts[k].mode = Mode::ContinuousTime;
                }
            }
            3 => {
                self.completed_integrator_step(k, true);
            }
            4 => {
                let t = value(&mut self.r);
                self.set_time(k, t);
            }
            5 => {
                let n = self.count_arg(nx);
                let x: Vec<f64> = (0..Self::buffer_len(n)).map(|_| value(&mut self.r)).collect();
                self.set_states(k, &x, n);
            }
            6 => {
                let n = self.count_arg(nx);
                let (st, _) = self.vector(
                    k,
                    "fmi3GetContinuousStateDerivatives",
                    EV | CT | T | E,
                    f.get_continuous_state_derivatives,
                    n,
                    true,
                );
                ensure!(
                    k.is_none() || st == ERROR || n == api.n_x,
                    "fmi3GetContinuousStateDerivatives with n = {n} returned {st}"
                );
            }
            7 => {
                let n = self.count_arg(nz);
                let (st, _) =
                    self.vector(k, "fmi3GetEventIndicators", N | EV | CT | T | E, f.get_event_indicators, n, true);
                ensure!(
                    k.is_none() || st == ERROR || n == api.n_z,
                    "fmi3GetEventIndicators with n = {n} returned {st}"
                );
            }
            8 => {
                let n = self.count_arg(nx);
                let (st, _) =
                    self.vector(k, "fmi3GetContinuousStates", N | EV | CT | T | E, f.get_continuous_states, n, false);
                ensure!(
                    k.is_none() || st == ERROR || n == api.n_x,
                    "fmi3GetContinuousStates with n = {n} returned {st}"
                );
            }
            9 => {
                let n = self.count_arg(nx);
                let (st, v) = self.vector(
                    k,
                    "fmi3GetNominalsOfContinuousStates",
                    I | EV | CT | T | E,
                    f.get_nominals_of_continuous_states,
                    n,
                    false,
                );
                ensure!(
                    st != OK || (n == api.n_x && v.iter().all(|&x| x > 0.0)),
                    "fmi3GetNominalsOfContinuousStates gave {v:?}"
                );
            }
            b => {
                let mut n = usize::MAX;
                let p: *mut usize = if self.r.u8().is_multiple_of(8) { std::ptr::null_mut() } else { &raw mut n };
                let (name, g, right) = if b == 10 {
                    ("fmi3GetNumberOfEventIndicators", f.get_number_of_event_indicators, api.n_z)
                } else {
                    ("fmi3GetNumberOfContinuousStates", f.get_number_of_continuous_states, api.n_x)
                };
                let predicted = k.map(|k| self.insts[k].me && !p.is_null());
                // SAFETY: `c` is NULL or live; `p` is NULL or writable.
                let st = self.call(k, call(name, ANY, Iface::Me), false, false, || unsafe { g(c, p) });
                ensure!(st != OK || n == right, "{name} gave {n}, expected {right}");
                if let Some(p) = predicted {
                    ensure!((st == OK) == p, "{name} returned {st}, predicted OK = {p}");
                }
            }
        }
    }

    fn update_discrete_states(&mut self, k: Option<usize>, nulls: bool) -> u32 {
        let f = &self.api.f;
        let c = self.c(k);
        let mut b = [UNWRITTEN; 5];
        let mut next = f64::from_bits(UNWRITTEN_F64);
        let null: [bool; 6] = [0u8; 6].map(|_| nulls && self.r.u8().is_multiple_of(16));
        let base = b.as_mut_ptr();
        let pb = |i: usize| if null[i] { std::ptr::null_mut() } else { base.wrapping_add(i).cast::<fmi3Boolean>() };
        let pn: *mut f64 = if null[5] { std::ptr::null_mut() } else { &raw mut next };
        let (p0, p1, p2, p3, p4) = (pb(0), pb(1), pb(2), pb(3), pb(4));
        // SAFETY: `c` is NULL or live; each out argument NULL or writable.
        let st = self.call(k, call("fmi3UpdateDiscreteStates", EV, Iface::Me), false, false, || unsafe {
            (f.update_discrete_states)(c, p0, p1, p2, p3, p4, pn)
        });
        if st == OK {
            ensure!(!null.iter().any(|&n| n), "fmi3UpdateDiscreteStates OK with a NULL out argument");
            ensure!(
                b == [0; 5] && next.is_finite(),
                "fmi3UpdateDiscreteStates wrote {b:?}, nextEventTime {next} (no discrete-state iteration, no termination, no time event)"
            );
        } else {
            ensure!(
                b == [UNWRITTEN; 5] && next.to_bits() == UNWRITTEN_F64,
                "fmi3UpdateDiscreteStates returned {st} but wrote {b:?}"
            );
        }
        st
    }

    fn completed_integrator_step(&mut self, k: Option<usize>, nulls: bool) -> u32 {
        let f = &self.api.f;
        let c = self.c(k);
        let mut b = [UNWRITTEN; 2];
        let null = [nulls && self.r.u8().is_multiple_of(16), nulls && self.r.u8().is_multiple_of(16)];
        let base = b.as_mut_ptr();
        let pb = |i: usize| if null[i] { std::ptr::null_mut() } else { base.wrapping_add(i).cast::<fmi3Boolean>() };
        let (p0, p1) = (pb(0), pb(1));
        let no_set_prior = self.r.bit();
        // SAFETY: `c` is NULL or live; each out argument NULL or a writable byte.
        let st = self.call(k, call("fmi3CompletedIntegratorStep", CT, Iface::Me), false, false, || unsafe {
            (f.completed_integrator_step)(c, no_set_prior, p0, p1)
        });
        if st == OK {
            ensure!(b == [0, 0], "fmi3CompletedIntegratorStep wrote {b:?} (no step events, never terminates)");
        } else {
            ensure!(b == [UNWRITTEN; 2], "fmi3CompletedIntegratorStep returned {st} but wrote {b:?}");
        }
        st
    }

    fn set_time(&mut self, k: Option<usize>, t: f64) -> u32 {
        let f = &self.api.f;
        let c = self.c(k);
        // SAFETY: `c` is NULL or live.
        let st = self.call(k, call("fmi3SetTime", EV | CT, Iface::Me), false, false, || unsafe { (f.set_time)(c, t) });
        ensure!(t.is_finite() || st == ERROR, "fmi3SetTime({t}) returned {st}");
        if let (Some(k), OK) = (k, st) {
            self.insts[k].time = t;
        }
        st
    }

    fn set_states(&mut self, k: Option<usize>, x: &[f64], n: usize) -> u32 {
        let api = self.api;
        let f = &api.f;
        let c = self.c(k);
        let p = if n > 0 && self.r.u8().is_multiple_of(16) { std::ptr::null() } else { x.as_ptr() };
        // SAFETY: `c` is NULL or live; `p` is NULL or has `n` elements (or NO_ARRAY).
        let st = self.call(k, call("fmi3SetContinuousStates", CT, Iface::Me), false, false, || unsafe {
            (f.set_continuous_states)(c, p, n)
        });
        ensure!(
            st == ERROR || (n == api.n_x && !p.is_null() && x.iter().all(|v| v.is_finite())),
            "fmi3SetContinuousStates(n = {n}, {x:?}) returned {st}"
        );
        st
    }

    /// A Model Exchange instance integrated by explicit Euler: the event iteration if in
    /// Event Mode, then a few steps (derivatives, time, states, event indicators, completed
    /// step), an event handled when an indicator changes sign.
    fn euler_steps(&mut self) {
        let api = self.api;
        let f = &api.f;
        let Some(k) = self.pick() else { return };
        if !self.insts[k].me {
            return;
        }
        let (nx, nz) = (api.n_x, api.n_z);
        let h = [1e-3, 1e-2, 0.1, -1e-3][self.r.u8() as usize % 4];
        if self.insts[k].mode == Mode::Event {
            if self.update_discrete_states(Some(k), false) != OK {
                return;
            }
            let c = self.insts[k].c;
            // SAFETY: `c` is live.
            let st = self.call(Some(k), call("fmi3EnterContinuousTimeMode", EV, Iface::Me), false, false, || unsafe {
                (f.enter_continuous_time_mode)(c)
            });
            if st != OK {
                return;
            }
            self.insts[k].mode = Mode::ContinuousTime;
        }
        if self.insts[k].mode != Mode::ContinuousTime {
            return;
        }
        let (st, mut z0) =
            self.vector(Some(k), "fmi3GetEventIndicators", N | EV | CT | T | E, f.get_event_indicators, nz, true);
        if st != OK {
            return;
        }
        for _ in 0..self.r.u8() % 8 {
            let (st, mut x) = self.vector(
                Some(k),
                "fmi3GetContinuousStates",
                N | EV | CT | T | E,
                f.get_continuous_states,
                nx,
                false,
            );
            if st != OK {
                return;
            }
            let (st, dx) = self.vector(
                Some(k),
                "fmi3GetContinuousStateDerivatives",
                EV | CT | T | E,
                f.get_continuous_state_derivatives,
                nx,
                true,
            );
            if st != OK {
                return;
            }
            for (x, d) in x.iter_mut().zip(&dx) {
                *x += h * d;
            }
            let t = self.insts[k].time + h;
            if self.set_time(Some(k), t) != OK || self.set_states(Some(k), &x, nx) != OK {
                return;
            }
            let (st, z) =
                self.vector(Some(k), "fmi3GetEventIndicators", N | EV | CT | T | E, f.get_event_indicators, nz, true);
            if st != OK || self.completed_integrator_step(Some(k), false) != OK {
                return;
            }
            if z.iter().zip(&z0).any(|(a, b)| (*a > 0.0) != (*b > 0.0)) {
                let c = self.insts[k].c;
                // SAFETY: `c` is live.
                let st = self.call(Some(k), call("fmi3EnterEventMode", EV | CT, Iface::Me), false, false, || unsafe {
                    (f.enter_event_mode)(c)
                });
                ensure!(st == OK, "fmi3EnterEventMode in Continuous-Time Mode returned {st}");
                self.insts[k].mode = Mode::Event;
                return;
            }
            z0 = z;
        }
    }

    // ---- derivatives and dependencies ------------------------------------------------------

    fn directional(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let (unknowns, knowns) = (self.vrs(), self.vrs());
        let nu = self.count(&unknowns, VarType::Real, false);
        let nk = self.count(&knowns, VarType::Real, false);
        let n_sens = self.n_values(nu, unknowns.len());
        let n_seed = self.n_values(nk, knowns.len());
        let seed: Vec<f64> = (0..Self::buffer_len(n_seed)).map(|_| value(&mut self.r)).collect();
        let mut out = vec![f64::from_bits(UNWRITTEN_F64); Self::buffer_len(n_sens)];
        let (pu, pk) = (unknowns.as_ptr(), knowns.as_ptr());
        let (ps, po) = (self.ptr(&seed), self.ptr_mut(&mut out));
        let allowed = if api.directional { GET } else { 0 };
        let (lu, lk) = (unknowns.len(), knowns.len());
        // SAFETY: `c` is NULL or live; each array has the count passed with it (or NO_ARRAY).
        let st = self.call(k, call("fmi3GetDirectionalDerivative", allowed, Iface::Both), false, true, || unsafe {
            (f.get_directional_derivative)(c, pu, lu, pk, lk, ps, n_seed, po, n_sens)
        });
        if st == OK {
            ensure!(nu == Some(n_sens) && nk == Some(n_seed), "fmi3GetDirectionalDerivative OK with wrong counts");
            ensure!(out.iter().all(|x| x.is_finite()), "fmi3GetDirectionalDerivative OK with {out:?}");
            ensure!(
                seed.iter().all(|x| x.is_finite()),
                "fmi3GetDirectionalDerivative OK with a non-finite seed {seed:?}"
            );
        } else {
            ensure!(
                out.iter().all(|x| x.to_bits() == UNWRITTEN_F64),
                "fmi3GetDirectionalDerivative returned {st} but wrote"
            );
        }
    }

    fn dependencies(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let dependent = self.vr();
        let mut n = usize::MAX;
        let pn: *mut usize = if self.r.u8().is_multiple_of(16) { std::ptr::null_mut() } else { &raw mut n };
        // SAFETY: `c` is NULL or live; `pn` is NULL or writable.
        let st = self.call(k, call("fmi3GetNumberOfVariableDependencies", ANY, Iface::Both), false, false, || unsafe {
            (f.get_number_of_variable_dependencies)(c, dependent, pn)
        });
        if st != OK {
            return;
        }
        ensure!(n < 10_000, "fmi3GetNumberOfVariableDependencies gave {n}");
        let m = self.count_arg(n).min(10_000);
        let mut ed = vec![usize::MAX; m];
        let mut ind = vec![u32::MAX; m];
        let mut ei = vec![usize::MAX; m];
        let mut kinds = vec![u32::MAX; m];
        let (a, b, cc, d) = (ed.as_mut_ptr(), ind.as_mut_ptr(), ei.as_mut_ptr(), kinds.as_mut_ptr());
        // SAFETY: `c` is live; each array has `m` writable elements.
        let st = self.call(k, call("fmi3GetVariableDependencies", ANY, Iface::Both), false, false, || unsafe {
            (f.get_variable_dependencies)(c, dependent, a, b, cc, d, m)
        });
        ensure!(st == ERROR || m == n, "fmi3GetVariableDependencies with {m} of {n} returned {st}");
        if st == OK {
            let dep = api.vars.iter().find(|v| v.vr == dependent).expect("a dependent accepted is a variable");
            for i in 0..m {
                ensure!(kinds[i] == 5, "dependency kind {} (expected fmi3Dependent)", kinds[i]);
                let Some(iv) = api.vars.iter().find(|v| v.vr == ind[i]) else {
                    broken(format_args!("the independent {} is no value reference", ind[i]))
                };
                ensure!(
                    ed[i] <= dep.len && (ed[i] == 0) == !dep.is_array,
                    "elementIndicesOfDependent[{i}] = {} for {} of {} elements",
                    ed[i],
                    dep.name,
                    dep.len
                );
                ensure!(
                    ei[i] <= iv.len && (ei[i] == 0) == !iv.is_array,
                    "elementIndicesOfIndependents[{i}] = {} for {} of {} elements",
                    ei[i],
                    iv.name,
                    iv.len
                );
            }
        }
    }

    // ---- what this FMU does not have --------------------------------------------------------

    fn capabilities(&mut self) {
        let api = self.api;
        let f = &api.f;
        let k = self.pick();
        let c = self.c(k);
        let vr = [self.vr()];
        let (mut a, mut b, mut q) = ([0.0f64; 2], [0u64; 2], [0u32; 2]);
        let (pa, pb, pq) = (a.as_mut_ptr(), b.as_mut_ptr(), q.as_mut_ptr());
        let pv = vr.as_ptr();
        let which = self.r.u8() % 16;
        let name = [
            "fmi3GetAdjointDerivative",
            "fmi3EnterConfigurationMode",
            "fmi3ExitConfigurationMode",
            "fmi3GetIntervalDecimal",
            "fmi3GetIntervalFraction",
            "fmi3GetShiftDecimal",
            "fmi3GetShiftFraction",
            "fmi3SetIntervalDecimal",
            "fmi3SetIntervalFraction",
            "fmi3SetShiftDecimal",
            "fmi3SetShiftFraction",
            "fmi3EvaluateDiscreteStates",
            "fmi3EnterStepMode",
            "fmi3GetOutputDerivatives",
            "fmi3ActivateModelPartition",
            "fmi3GetAdjointDerivative",
        ][which as usize];
        let orders = [1i32];
        // SAFETY: `c` is NULL or live; every array has room for what is passed.
        let st = self.call(k, call(name, 0, Iface::Both), false, false, || unsafe {
            match which {
                0 | 15 => (f.get_adjoint_derivative)(c, pv, 1, pv, 1, pa, 1, pa.add(1), 1),
                1 => (f.enter_configuration_mode)(c),
                2 => (f.exit_configuration_mode)(c),
                3 => (f.get_interval_decimal)(c, pv, 1, pa, pq),
                4 => (f.get_interval_fraction)(c, pv, 1, pb, pb.add(1), pq),
                5 => (f.get_shift_decimal)(c, pv, 1, pa),
                6 => (f.get_shift_fraction)(c, pv, 1, pb, pb.add(1)),
                7 => (f.set_interval_decimal)(c, pv, 1, pa),
                8 => (f.set_interval_fraction)(c, pv, 1, pb, pb.add(1)),
                9 => (f.set_shift_decimal)(c, pv, 1, pa),
                10 => (f.set_shift_fraction)(c, pv, 1, pb, pb.add(1)),
                11 => (f.evaluate_discrete_states)(c),
                12 => (f.enter_step_mode)(c),
                13 => (f.get_output_derivatives)(c, pv, 1, orders.as_ptr(), pa, 1),
                _ => (f.activate_model_partition)(c, vr[0], 0.0),
            }
        });
        ensure!(st == ERROR, "{name} returned {st}");
        ensure!(a == [0.0; 2] && b == [0; 2] && q == [0; 2], "{name} wrote into its out arguments");
    }

    /// An FMI 2.0 function on an FMI 3.0 instance: refused, the instance in Error.
    fn fmi2_on_fmi3(&mut self) {
        let api = self.api;
        let f2 = &api.fmi2;
        let k = self.pick();
        let c = self.c(k);
        let vr = [0u32];
        let mut v = [0.0f64; 2];
        let mut iv = [0i32; 2];
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        let pv = v.as_mut_ptr();
        let which = self.r.u8() % 14;
        let name = [
            "fmi2SetupExperiment",
            "fmi2EnterInitializationMode",
            "fmi2ExitInitializationMode",
            "fmi2Terminate",
            "fmi2Reset",
            "fmi2GetReal",
            "fmi2SetReal",
            "fmi2DoStep",
            "fmi2GetFMUstate",
            "fmi2SetDebugLogging",
            "fmi2GetRealStatus",
            "fmi2GetBoolean",
            "fmi2SetTime",
            "fmi2GetDerivatives",
        ][which as usize];
        // SAFETY: `c` is NULL or live; every array is valid for what is passed.
        let st = self.call(k, call(name, 0, Iface::Both), false, false, || unsafe {
            match which {
                0 => (f2.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                1 => (f2.enter_initialization_mode)(c),
                2 => (f2.exit_initialization_mode)(c),
                3 => (f2.terminate)(c),
                4 => (f2.reset)(c),
                5 => (f2.get_real)(c, vr.as_ptr(), 1, pv),
                6 => (f2.set_real)(c, vr.as_ptr(), 1, pv),
                7 => (f2.do_step)(c, 0.0, 1e-3, 1),
                8 => (f2.get_fmu_state)(c, &mut s2),
                9 => (f2.set_debug_logging)(c, 1, 0, std::ptr::null()),
                10 => (f2.get_real_status)(c, 2, pv),
                11 => (f2.get_boolean)(c, vr.as_ptr(), 1, iv.as_mut_ptr()),
                12 => (f2.set_time)(c, 0.0),
                _ => (f2.get_derivatives)(c, pv, 1),
            }
        });
        ensure!(st == ERROR, "{name} on an FMI 3.0 instance returned {st}");
        ensure!(s2.is_null() && v == [0.0; 2] && iv == [0; 2], "{name} on an FMI 3.0 instance wrote");
    }

    /// A state saved in one instance restored into another; then the other standard: an FMI
    /// 2.0 instance of the same model, whose state (pointer and bytes) every FMI 3.0
    /// instance must refuse, and which must refuse the FMI 3.0 functions and states.
    fn cross(&mut self) {
        let api = self.api;
        let (f, f2) = (&api.f, &api.fmi2);
        if self.insts.len() >= 2 && self.states.len() < MAX_STATES && self.r.bit() {
            let (a, b) = (self.pick(), self.pick());
            let c = self.c(a);
            let mut s: fmi3FMUState = std::ptr::null_mut();
            let saved = a.map(|a| self.insts[a].saved());
            // SAFETY: `c` is NULL or live; `s` a writable NULL.
            let st = self.call(a, call("fmi3GetFMUState", ANY, Iface::Both), false, false, || unsafe {
                (f.get_fmu_state)(c, &mut s)
            });
            if let (OK, Some(saved)) = (st, saved) {
                self.states.push((s, saved));
                let i = self.states.len() - 1;
                self.set_fmu_state(b, i);
            }
            return;
        }
        let k = self.pick();
        let c = self.c(k);
        let c2 = fmi2_instance(api);
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        let mut size = 0usize;
        // SAFETY: `c2` is live; the out pointers are writable.
        unsafe {
            ensure!((f2.get_fmu_state)(c2, &mut s2) == OK, "fmi2GetFMUstate");
            ensure!((f2.serialized_fmu_state_size)(c2, s2, &mut size) == OK, "fmi2SerializedFMUstateSize");
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` has `size` bytes.
        ensure!(
            unsafe { (f2.serialize_fmu_state)(c2, s2, bytes.as_mut_ptr().cast(), size) } == OK,
            "fmi2SerializeFMUstate"
        );
        // SAFETY (the calls below): `c` is NULL or live, `c2` live; every pointer valid.
        let st =
            self.call(k, call("fmi3SetFMUState", 0, Iface::Both), false, false, || unsafe { (f.set_fmu_state)(c, s2) });
        ensure!(st == ERROR, "fmi3SetFMUState of an FMI 2.0 state returned {st}");
        let mut s: fmi3FMUState = std::ptr::null_mut();
        let st = self.call(k, call("fmi3DeserializeFMUState", 0, Iface::Both), false, false, || unsafe {
            (f.deserialize_fmu_state)(c, bytes.as_ptr(), size, &mut s)
        });
        ensure!(st == ERROR && s.is_null(), "fmi3DeserializeFMUState of FMI 2.0 bytes returned {st}");
        // The reverse: FMI 3.0 states and functions on the FMI 2.0 instance.
        let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
        let mut v = [0.0];
        // SAFETY: as above; the FMU must refuse before it looks at anything but the handle.
        unsafe {
            if let Some(&(s3, _)) = self.states.first() {
                ensure!((f2.set_fmu_state)(c2, s3) == ERROR, "fmi2SetFMUstate of an FMI 3.0 state");
            }
            ensure!(
                (f.do_step)(c2, 0.0, 1e-3, true, &mut ev, &mut term, &mut early, &mut last) == ERROR,
                "fmi3DoStep on FMI 2.0"
            );
            ensure!((f.get_float64)(c2, [0u32].as_ptr(), 1, v.as_mut_ptr(), 1) == ERROR, "fmi3GetFloat64 on FMI 2.0");
            ensure!((f.reset)(c2) == ERROR, "fmi3Reset on an FMI 2.0 instance");
            ensure!((f2.free_fmu_state)(c2, &mut s2) == OK && s2.is_null(), "fmi2FreeFMUstate in Error");
        }
    }

    /// Frees an instance of this input, or gives a pooled one back.
    fn release(&mut self, live: Live3) {
        if live.pooled {
            give_back(live.c);
            return;
        }
        CURRENT.set(live.token);
        // SAFETY: a live instance, not used again.
        unsafe { (self.api.f.free_instance)(live.c) };
        CURRENT.set(usize::MAX);
        self.tokens_used[live.token] = false;
    }

    /// Frees every state (through a live instance, or a pooled one) and every instance.
    fn cleanup(&mut self) {
        let api = self.api;
        let f = &api.f;
        if !self.states.is_empty() {
            let (c, helper, token) = match self.insts.first() {
                Some(l) => (l.c, false, l.token),
                None => {
                    let (c, t) = take_pooled(api, false, false);
                    (c, true, t)
                }
            };
            CURRENT.set(token);
            for (mut s, _) in std::mem::take(&mut self.states) {
                // SAFETY: `c` is live and `s` is a live state of this FMU.
                let st = unsafe { (f.free_fmu_state)(c, &mut s) };
                ensure!(st == OK && s.is_null(), "fmi3FreeFMUState in the cleanup returned {st}");
            }
            CURRENT.set(usize::MAX);
            if helper {
                give_back(c);
            }
        }
        for live in std::mem::take(&mut self.insts) {
            self.release(live);
        }
    }
}
