//! Shared code of the fuzz targets: the FMI 2.0 functions of one FMU as a table of
//! function pointers ([`Api`], filled from a model crate's `fmi2_exports` by [`api!`]), and
//! the two harnesses:
//!
//! - [`fmi_calls`]: decodes the input into a sequence of FMI calls with random arguments
//!   (function, value references in and out of range, NaN/Inf/huge values, step sizes,
//!   times, NULL or valid pointers where the ABI allows NULL, FMU states saved, restored,
//!   serialized, corrupted and freed) on up to three instances, and checks invariants
//!   after every call;
//! - [`deserialize`]: feeds the input to `fmi2DeSerializeFMUstate` three ways (as is, with
//!   the checksum recomputed, and as byte patches over a real serialized state with the
//!   checksum recomputed) and, when it is accepted, checks that it re-serializes to the
//!   same bytes and can be restored and stepped;
//! - [`fmi3::fmi3_calls`]: the FMI 3.0 C ABI of the same FMU (`<crate>::fmi3_exports`,
//!   [`api3!`]): call sequences checked against a shadow of each instance's state machine
//!   (see the module).
//!
//! A broken invariant aborts (a crash for libFuzzer), and so does any panic (libfuzzer-sys
//! aborts in its panic hook, before the FMU's `catch_unwind` could turn it into fmi2Fatal).
//! The logger is the strict C logger of `src/logger.c`.
//!
//! The harnesses never pass what the standard makes undefined: pointers to freed
//! components or states, or arrays shorter than their length argument, except for counts
//! no array can have (`n * size_of::<T>() > isize::MAX`), which the FMU must refuse before
//! building a slice (`fmi2GetReal`, `fmi2SetReal` with `n = SIZE_MAX / 2`).

use std::ffi::{CStr, CString, c_char, c_uint, c_void};

pub use fmu_runtime;
use fmu_runtime::ffi::{
    Functions, fmi2CallbackFunctions, fmi2Component, fmi2EventInfo, fmi2FMUstate, fmi2Status, fmi2String,
    fmi2ValueReference,
};
use fmu_runtime::vars::{VarType, Variable};

const OK: fmi2Status = 0;
const WARNING: fmi2Status = 1;
const DISCARD: fmi2Status = 2;
const ERROR: fmi2Status = 3;

unsafe extern "C" {
    fn fuzz_logger(env: *mut c_void, name: fmi2String, status: c_uint, category: fmi2String, message: fmi2String, ...);
    static mut fuzz_logger_tokens: [u64; 8];
}

/// The FMI functions of one FMU, and what the harness needs to know about it.
pub struct Api {
    pub model_identifier: &'static str,
    pub guid: String,
    pub vars: &'static [Variable],
    /// The value reference of the longest internal step (`h_max`, `h_int`), to keep the
    /// cost of one `fmi2DoStep` bounded.
    pub step_limit_vr: u32,
    /// The model declares Model Exchange: `fmuType = fmi2ModelExchange` is then valid.
    pub model_exchange: bool,
    /// `providesDirectionalDerivative`: `fmi2GetDirectionalDerivative` may then succeed.
    pub directional: bool,
    /// The FMU's functions: the runtime's one function table, from the model crate's
    /// `fmi2_exports::FUNCTIONS` (reached through `Deref`: `(api.do_step)(..)`).
    pub functions: Functions,
}

impl std::ops::Deref for Api {
    type Target = Functions;
    fn deref(&self) -> &Functions {
        &self.functions
    }
}

/// `api!(model_crate, ModelType, "h_max")`: the [`Api`] of a model crate's exports.
#[macro_export]
macro_rules! api {
    ($krate:ident, $model:ty, $limit:expr) => {{
        use $crate::fmu_runtime::Model as _;
        let vars = <$model>::variables();
        $crate::Api {
            model_identifier: <$model>::INFO.model_identifier,
            guid: $crate::fmu_runtime::xml::guid::<$model>(),
            vars,
            step_limit_vr: $crate::fmu_runtime::vars::index_of(vars, $limit) as u32,
            model_exchange: <$model>::INFO.model_exchange.is_some(),
            directional: <$model>::INFO.provides_directional_derivative,
            functions: $krate::fmi2_exports::FUNCTIONS,
        }
    }};
}

/// Aborts with a message: a broken invariant is a crash for libFuzzer.
#[track_caller]
fn broken(what: std::fmt::Arguments<'_>) -> ! {
    eprintln!("invariant broken: {what}");
    std::process::abort()
}

macro_rules! ensure {
    ($cond:expr, $($arg:tt)*) => {
        if !$cond {
            broken(format_args!($($arg)*))
        }
    };
}

/// A status that an FMI function of these FMUs may return: fmi2OK, fmi2Warning (only
/// `fmi2SetFMUstate` of a state saved in Error), fmi2Discard (only a status query of a kind
/// the FMU cannot give) or fmi2Error. Never fmi2Fatal (a panic inside) or fmi2Pending.
#[track_caller]
fn status(st: fmi2Status, what: &str) -> fmi2Status {
    ensure!(
        st == OK
            || st == ERROR
            || (st == WARNING && what == "fmi2SetFMUstate")
            || (st == DISCARD && what == "fmi2Get*Status"),
        "{what} returned {st}"
    );
    st
}

/// The fuzz input, read as a stream of bytes (zeros once it is exhausted).
struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn done(&self) -> bool {
        self.pos >= self.data.len()
    }
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }
    fn bit(&mut self) -> bool {
        self.u8() & 1 == 1
    }
}

/// A value for a variable: ordinary, boundary, absurd or arbitrary bits.
fn value(r: &mut Reader<'_>) -> f64 {
    match r.u8() % 24 {
        0 => 0.0,
        1 => -0.0,
        2 => 1.0,
        3 => -1.0,
        4 => 0.5,
        5 => 1e-3,
        6 => 1e-7,
        7 => 2.0,
        8 => 100.0,
        9 => 1e300,
        10 => -1e300,
        11 => f64::NAN,
        12 => f64::INFINITY,
        13 => f64::NEG_INFINITY,
        14 => 5e-324,
        15 => f64::MAX,
        16 => 0.1,
        17 => -0.25,
        18 => 0.7,
        19 => 1e-12,
        20 => -f64::NAN,
        21 => 0.955_316_618_124_509_2,
        _ => f64::from_bits(r.u64()),
    }
}

fn time(r: &mut Reader<'_>) -> f64 {
    match r.u8() % 12 {
        0 => 0.0,
        1 => 0.001,
        2 => 0.01,
        3 => 1.0,
        4 => -1.0,
        5 => f64::NAN,
        6 => f64::INFINITY,
        7 => 1e300,
        8 => 5e-324,
        9 => 60.0,
        10 => -0.0,
        _ => f64::from_bits(r.u64()),
    }
}

fn step_size(r: &mut Reader<'_>) -> f64 {
    match r.u8() % 16 {
        0..=3 => 1e-3,
        4 => 1e-2,
        5 => 0.1,
        6 => 0.5,
        7 => 0.0,
        8 => -0.0,
        9 => -1e-3,
        10 => f64::NAN,
        11 => f64::INFINITY,
        12 => 1e300,
        13 => 5e-324,
        14 => 1e-12,
        _ => f64::from_bits(r.u64()),
    }
}

fn integer(r: &mut Reader<'_>) -> i32 {
    match r.u8() % 8 {
        0 => 0,
        1 => 1,
        2 => -1,
        3 => 2,
        4 => i32::MIN,
        5 => i32::MAX,
        _ => r.u32() as i32,
    }
}

const CATEGORIES: [&CStr; 7] =
    [c"logStatusError", c"logStatusWarning", c"logEvents", c"logCalls", c"nope", c"%s%n%x", c"\xff\xfe"];
const STRINGS: [&CStr; 3] = [c"", c"text", c"%s%n"];

/// Per-input limit on internal integration steps, so that one input runs in milliseconds.
const SUBSTEP_BUDGET: f64 = 20_000.0;
const MAX_INSTANCES: usize = 3;
const MAX_STATES: usize = 4;

struct Live {
    c: fmi2Component,
    token: usize,
}

struct Session<'a, 'd> {
    api: &'a Api,
    r: Reader<'d>,
    insts: Vec<Live>,
    states: Vec<fmi2FMUstate>,
    blobs: Vec<Vec<c_char>>,
    tokens_used: [bool; 8],
    serialized_size: Option<usize>,
    substeps: f64,
}

fn token_ptr(i: usize) -> *mut c_void {
    // SAFETY: only the address of an element is taken; the C side never writes it.
    unsafe { (&raw mut fuzz_logger_tokens).cast::<u64>().add(i).cast::<c_void>() }
}

fn callbacks(token: usize, logger: bool) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: if logger { Some(fuzz_logger) } else { None },
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: token_ptr(token),
    }
}

/// Instantiates with valid arguments and the strict logger (panics if refused).
///
/// # Safety
/// `token` is not used by a live instance.
unsafe fn instantiate_valid(api: &Api, token: usize, name: &CStr, logging: bool) -> fmi2Component {
    let guid = CString::new(api.guid.clone()).unwrap();
    let cb = callbacks(token, true);
    // SAFETY: valid strings and callbacks for the duration of the call.
    let c = unsafe {
        (api.instantiate)(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            c"file:///fuzz/resources".as_ptr(),
            &cb,
            0,
            i32::from(logging),
        )
    };
    ensure!(!c.is_null(), "fmi2Instantiate with valid arguments returned NULL");
    c
}

impl Session<'_, '_> {
    /// The component of a call: a live instance, or NULL when there is none (every
    /// instance function must then return fmi2Error).
    fn comp(&mut self) -> fmi2Component {
        if self.insts.is_empty() {
            return std::ptr::null_mut();
        }
        let i = self.r.u8() as usize % self.insts.len();
        self.insts[i].c
    }

    fn vr(&mut self) -> fmi2ValueReference {
        let n = self.api.vars.len() as u32;
        match self.r.u8() {
            0..=223 => u32::from(self.r.u16()) % n,
            b @ 224..=239 => n + u32::from(b - 224),
            b @ 240..=247 => u32::MAX - u32::from(b - 240),
            _ => self.r.u32(),
        }
    }

    fn vrs(&mut self) -> Vec<fmi2ValueReference> {
        let n = self.r.u8() as usize % 9;
        (0..n).map(|_| self.vr()).collect()
    }

    /// An array pointer: NULL (when the input says so) or the array.
    fn ptr<T>(&mut self, v: &[T]) -> *const T {
        if self.r.u8().is_multiple_of(8) { std::ptr::null() } else { v.as_ptr() }
    }

    fn ptr_mut<T>(&mut self, v: &mut [T]) -> *mut T {
        if self.r.u8().is_multiple_of(8) { std::ptr::null_mut() } else { v.as_mut_ptr() }
    }

    /// A value-reference array pointer as [`Session::ptr`] (from the same input byte), and
    /// the count to pass with it: the length, or, when the byte is 255, `SIZE_MAX / 2`: a
    /// count no array of `fmi2ValueReference` can have (more than `isize::MAX` bytes),
    /// which the FMU must refuse with fmi2Error before reading or writing any element.
    fn vrs_ptr_and_count(&mut self, vrs: &[fmi2ValueReference]) -> (*const fmi2ValueReference, usize) {
        match self.r.u8() {
            b if b.is_multiple_of(8) => (std::ptr::null(), vrs.len()),
            255 => (vrs.as_ptr(), usize::MAX / 2),
            _ => (vrs.as_ptr(), vrs.len()),
        }
    }

    fn free_token(&mut self) -> Option<usize> {
        let t = self.tokens_used.iter().position(|u| !u)?;
        self.tokens_used[t] = true;
        Some(t)
    }

    fn run(&mut self) {
        let mut ops = 0;
        while !self.r.done() && ops < 96 {
            ops += 1;
            let op = self.r.u8() % 26;
            // SAFETY (every call below): the component is NULL or live, states are live
            // states of this FMU, and every non-NULL array has the length passed with it
            // (or a length no array can have, refused before any element is touched).
            unsafe { self.op(op) };
        }
    }

    unsafe fn op(&mut self, op: u8) {
        let api = self.api;
        match op {
            0 => self.instantiate(),
            1 => {
                if !self.insts.is_empty() {
                    let i = self.r.u8() as usize % self.insts.len();
                    let live = self.insts.swap_remove(i);
                    // SAFETY: a live component, not used again.
                    unsafe { (api.free_instance)(live.c) };
                    self.tokens_used[live.token] = false;
                }
            }
            2 => {
                let c = self.comp();
                let (tol_def, tol, start) = (self.r.u8(), value(&mut self.r), time(&mut self.r));
                let (stop_def, stop) = (self.r.u8(), time(&mut self.r));
                // SAFETY: see `run`.
                let st = unsafe {
                    (api.setup_experiment)(c, i32::from(tol_def & 1), tol, start, i32::from(stop_def & 1), stop)
                };
                status(st, "fmi2SetupExperiment");
            }
            3 => {
                let c = self.comp();
                status(unsafe { (api.enter_initialization_mode)(c) }, "fmi2EnterInitializationMode");
            }
            4 => {
                let c = self.comp();
                status(unsafe { (api.exit_initialization_mode)(c) }, "fmi2ExitInitializationMode");
            }
            5 => {
                let c = self.comp();
                status(unsafe { (api.terminate)(c) }, "fmi2Terminate");
            }
            6 => {
                let c = self.comp();
                let st = status(unsafe { (api.reset)(c) }, "fmi2Reset");
                ensure!(c.is_null() || st == OK, "fmi2Reset of a live instance returned {st}");
            }
            7 => {
                let c = self.comp();
                status(unsafe { (api.cancel_step)(c) }, "fmi2CancelStep");
            }
            8 => {
                let c = self.comp();
                let vrs = self.vrs();
                let vals: Vec<f64> = (0..vrs.len()).map(|_| value(&mut self.r)).collect();
                let ((pv, n), px) = (self.vrs_ptr_and_count(&vrs), self.ptr(&vals));
                let st = status(unsafe { (api.set_real)(c, pv, n, px) }, "fmi2SetReal");
                ensure!(n == vrs.len() || st == ERROR, "fmi2SetReal with n = {n} returned {st}");
            }
            9 => {
                let c = self.comp();
                let vrs = self.vrs();
                let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0000); vrs.len()];
                let ((pv, n), px) = (self.vrs_ptr_and_count(&vrs), self.ptr_mut(&mut out));
                let st = status(unsafe { (api.get_real)(c, pv, n, px) }, "fmi2GetReal");
                ensure!(
                    n == vrs.len() || (st == ERROR && out.iter().all(|x| x.to_bits() == 0x7ff8_dead_beef_0000)),
                    "fmi2GetReal with n = {n} returned {st} or wrote {out:?}"
                );
                if st == OK {
                    // Every value the FMU holds is finite: inputs and parameters are checked
                    // when set, outputs when computed.
                    ensure!(
                        out.iter().all(|x| x.is_finite()),
                        "fmi2GetReal OK with non-finite values {out:?} for {vrs:?}"
                    );
                }
            }
            10 => {
                let c = self.comp();
                let vrs = self.vrs();
                let vals: Vec<i32> = (0..vrs.len()).map(|_| integer(&mut self.r)).collect();
                let (pv, px) = (self.ptr(&vrs), self.ptr(&vals));
                if self.r.bit() {
                    status(unsafe { (api.set_integer)(c, pv, vrs.len(), px) }, "fmi2SetInteger");
                } else {
                    status(unsafe { (api.set_boolean)(c, pv, vrs.len(), px) }, "fmi2SetBoolean");
                }
            }
            11 => {
                let c = self.comp();
                let vrs = self.vrs();
                let mut out = vec![7i32; vrs.len()];
                let (pv, px) = (self.ptr(&vrs), self.ptr_mut(&mut out));
                if self.r.bit() {
                    status(unsafe { (api.get_integer)(c, pv, vrs.len(), px) }, "fmi2GetInteger");
                } else {
                    let st = status(unsafe { (api.get_boolean)(c, pv, vrs.len(), px) }, "fmi2GetBoolean");
                    ensure!(st != OK || out.iter().all(|&b| b == 0 || b == 1), "fmi2GetBoolean gave {out:?}");
                }
            }
            12 => {
                let c = self.comp();
                let vrs: Vec<u32> = (0..self.r.u8() % 3).map(|_| self.vr()).collect();
                if self.r.bit() {
                    let vals: Vec<fmi2String> =
                        vrs.iter().map(|_| STRINGS[self.r.u8() as usize % STRINGS.len()].as_ptr()).collect();
                    let (pv, px) = (self.ptr(&vrs), self.ptr(&vals));
                    status(unsafe { (api.set_string)(c, pv, vrs.len(), px) }, "fmi2SetString");
                } else {
                    let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
                    let (pv, px) = (self.ptr(&vrs), self.ptr_mut(&mut out));
                    status(unsafe { (api.get_string)(c, pv, vrs.len(), px) }, "fmi2GetString");
                }
            }
            13 => {
                let c = self.comp();
                let t = match self.r.u8() % 8 {
                    0..=3 => self.now(c),
                    4 => 0.0,
                    5 => time(&mut self.r),
                    6 => self.now(c) + 1e-15,
                    _ => self.now(c) * (1.0 + 1e-10),
                };
                let h = step_size(&mut self.r);
                unsafe { self.do_step(c, t, h) };
            }
            14 => {
                let c = self.comp();
                match self.r.u8() % 8 {
                    0 => {
                        status(unsafe { (api.get_fmu_state)(c, std::ptr::null_mut()) }, "fmi2GetFMUstate");
                    }
                    1..=4 if self.states.len() < MAX_STATES => {
                        let mut s: fmi2FMUstate = std::ptr::null_mut();
                        let st = status(unsafe { (api.get_fmu_state)(c, &mut s) }, "fmi2GetFMUstate");
                        ensure!((st == OK) == !s.is_null(), "fmi2GetFMUstate: status {st}, state {s:p}");
                        if !s.is_null() {
                            self.states.push(s);
                        }
                    }
                    _ if !self.states.is_empty() => {
                        let i = self.r.u8() as usize % self.states.len();
                        let before = self.states[i];
                        status(unsafe { (api.get_fmu_state)(c, &mut self.states[i]) }, "fmi2GetFMUstate");
                        ensure!(self.states[i] == before, "fmi2GetFMUstate into a state replaced the pointer");
                    }
                    _ => {}
                }
            }
            15 => {
                let c = self.comp();
                let s = if self.states.is_empty() || self.r.u8().is_multiple_of(8) {
                    std::ptr::null_mut()
                } else {
                    self.states[self.r.u8() as usize % self.states.len()]
                };
                status(unsafe { (api.set_fmu_state)(c, s) }, "fmi2SetFMUstate");
            }
            16 => {
                let c = self.comp();
                match self.r.u8() % 4 {
                    0 => {
                        status(unsafe { (api.free_fmu_state)(c, std::ptr::null_mut()) }, "fmi2FreeFMUstate");
                    }
                    1 => {
                        let mut s: fmi2FMUstate = std::ptr::null_mut();
                        status(unsafe { (api.free_fmu_state)(c, &mut s) }, "fmi2FreeFMUstate");
                    }
                    _ if !self.states.is_empty() => {
                        let i = self.r.u8() as usize % self.states.len();
                        let st = status(unsafe { (api.free_fmu_state)(c, &mut self.states[i]) }, "fmi2FreeFMUstate");
                        ensure!((st == OK) == self.states[i].is_null(), "fmi2FreeFMUstate: status {st}, pointer left");
                        if st == OK {
                            self.states.swap_remove(i);
                        }
                    }
                    _ => {}
                }
            }
            17 => unsafe { self.serialize() },
            18 => unsafe { self.deserialize() },
            19 => {
                let c = self.comp();
                let which = self.r.u8() % 5;
                let kind = match self.r.u8() % 8 {
                    k @ 0..=4 => u32::from(k),
                    5 => u32::MAX,
                    _ => self.r.u32(),
                };
                let null = self.r.u8().is_multiple_of(8);
                let (mut st_out, mut real, mut int, mut s) = (0u32, f64::NAN, 0i32, std::ptr::null::<c_char>());
                let st = unsafe {
                    match which {
                        0 => (api.get_status)(c, kind, if null { std::ptr::null_mut() } else { &mut st_out }),
                        1 => (api.get_real_status)(c, kind, if null { std::ptr::null_mut() } else { &mut real }),
                        2 => (api.get_integer_status)(c, kind, if null { std::ptr::null_mut() } else { &mut int }),
                        3 => (api.get_boolean_status)(c, kind, if null { std::ptr::null_mut() } else { &mut int }),
                        _ => (api.get_string_status)(c, kind, if null { std::ptr::null_mut() } else { &mut s }),
                    }
                };
                status(st, "fmi2Get*Status");
                ensure!(!(st == OK && which == 1) || real.is_finite(), "LastSuccessfulTime {real}");
                ensure!(!(st == OK && which == 3) || int == 0, "fmi2Terminated {int}");
            }
            20 => {
                let c = self.comp();
                let on = self.r.bit();
                let n = self.r.u8() as usize % 4;
                let cats: Vec<fmi2String> = (0..n)
                    .map(|_| {
                        let k = self.r.u8() as usize % (CATEGORIES.len() + 1);
                        CATEGORIES.get(k).map_or(std::ptr::null(), |c| c.as_ptr())
                    })
                    .collect();
                let p = self.ptr(&cats);
                status(unsafe { (api.set_debug_logging)(c, i32::from(on), n, p) }, "fmi2SetDebugLogging");
            }
            21 => {
                let c = self.comp();
                let mut x = [0.0f64; 17];
                let n = self.r.u8() as usize % 18;
                let px = self.ptr_mut(&mut x);
                let (mut a, mut b) = (0, 0);
                let mut ev = fmi2EventInfo {
                    newDiscreteStatesNeeded: 0,
                    terminateSimulation: 0,
                    nominalsOfContinuousStatesChanged: 0,
                    valuesOfContinuousStatesChanged: 0,
                    nextEventTimeDefined: 0,
                    nextEventTime: 0.0,
                };
                let st = unsafe {
                    match self.r.u8() % 10 {
                        0 => (api.enter_event_mode)(c),
                        1 => (api.new_discrete_states)(c, &mut ev),
                        2 => (api.enter_continuous_time_mode)(c),
                        3 => (api.completed_integrator_step)(c, 1, &mut a, &mut b),
                        4 => (api.set_time)(c, value(&mut self.r)),
                        5 => (api.set_continuous_states)(c, px, n),
                        6 => (api.get_derivatives)(c, px, n),
                        7 => (api.get_event_indicators)(c, px, n),
                        8 => (api.get_continuous_states)(c, px, n),
                        _ => (api.get_nominals_of_continuous_states)(c, px, n),
                    }
                };
                ensure!(status(st, "Model Exchange function") == ERROR, "a Model Exchange function returned {st}");
            }
            22 => {
                let c = self.comp();
                let vrs = self.vrs();
                let n = vrs.len();
                let (orders, vals) = (vec![1i32; n], vec![1.0f64; n]);
                let mut out = vec![0.0f64; n];
                let (pv, po, px, pout) = (self.ptr(&vrs), self.ptr(&orders), self.ptr(&vals), self.ptr_mut(&mut out));
                let which = self.r.u8() % 3;
                let st = unsafe {
                    match which {
                        0 => (api.get_directional_derivative)(c, pv, n, pv, n, px, pout),
                        1 => (api.set_real_input_derivatives)(c, pv, n, po, px),
                        _ => (api.get_real_output_derivatives)(c, pv, n, po, pout),
                    }
                };
                if which == 0 && api.directional {
                    // Provided: refused (fmi2Error) or answered with finite values.
                    let st = status(st, "fmi2GetDirectionalDerivative");
                    ensure!(st == ERROR || st == OK, "fmi2GetDirectionalDerivative returned {st}");
                    ensure!(st != OK || out.iter().all(|v| v.is_finite()), "a non-finite directional derivative");
                } else {
                    ensure!(status(st, "unsupported function") == ERROR, "an unsupported function returned {st}");
                }
            }
            23 => {
                // SAFETY: both return static strings.
                unsafe {
                    ensure!(CStr::from_ptr((api.get_version)()) == c"2.0", "fmi2GetVersion");
                    ensure!(CStr::from_ptr((api.get_types_platform)()) == c"default", "fmi2GetTypesPlatform");
                }
            }
            24 => {
                // Save in one instance, restore into another.
                if self.insts.len() >= 2 && self.states.len() < MAX_STATES {
                    let (a, b) = (self.comp(), self.comp());
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    if status(unsafe { (api.get_fmu_state)(a, &mut s) }, "fmi2GetFMUstate") == OK {
                        self.states.push(s);
                        status(unsafe { (api.set_fmu_state)(b, s) }, "fmi2SetFMUstate");
                    }
                }
            }
            _ => {
                // Several ordinary steps, to get deep into a run.
                let c = self.comp();
                for _ in 0..self.r.u8() % 16 {
                    let t = self.now(c);
                    unsafe { self.do_step(c, t, 1e-3) };
                }
            }
        }
    }

    fn instantiate(&mut self) {
        if self.insts.len() >= MAX_INSTANCES {
            return;
        }
        let Some(token) = self.free_token() else { return };
        let (flags, more) = (self.r.u8(), self.r.u8());
        let long = "n".repeat(3000);
        let (name, name_ok): (Option<CString>, bool) = match flags & 3 {
            0 => (Some(CString::new(format!("fuzz{token}")).unwrap()), true),
            1 => (Some(CString::default()), false),
            2 => (None, false),
            _ => (Some(CString::new(if more & 8 != 0 { long } else { "50%% %s%n%x %".into() }).unwrap()), true),
        };
        let (guid, guid_ok): (Option<CString>, bool) = match (flags >> 2) & 3 {
            0 | 1 => (Some(CString::new(self.api.guid.clone()).unwrap()), true),
            2 => (Some(c"{00000000-0000-0000-0000-000000000000}".to_owned()), false),
            _ => (None, false),
        };
        let resource: Option<&CStr> = match (flags >> 4) & 3 {
            0 => Some(c"file:///fuzz/a%20b/resources"),
            1 => None,
            2 => Some(c"not a uri %s"),
            _ => Some(c"\xff\xfe"),
        };
        let me = self.api.model_exchange;
        let (ty, ty_ok) = match flags >> 6 {
            0 | 1 => (1, true),
            2 => (0, me),
            _ => (u32::from(more), more == 1 || (more == 0 && me)),
        };
        let functions = match more % 8 {
            0 => None,
            1 => Some(callbacks(token, false)),
            _ => Some(callbacks(token, true)),
        };
        let valid = name_ok && guid_ok && ty_ok && functions.is_some();
        let p = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
        let pf = functions.as_ref().map_or(std::ptr::null(), |f| f as *const fmi2CallbackFunctions);
        // SAFETY: every pointer is NULL or valid for the duration of the call.
        let c = unsafe {
            (self.api.instantiate)(
                p(&name),
                ty,
                p(&guid),
                resource.map_or(std::ptr::null(), CStr::as_ptr),
                pf,
                i32::from(more & 16 != 0),
                i32::from(more & 32 != 0),
            )
        };
        ensure!(c.is_null() != valid, "fmi2Instantiate: valid arguments = {valid}, component = {c:p}");
        if c.is_null() {
            self.tokens_used[token] = false;
        } else if ty == 0 {
            // A Model Exchange instance: its call sequences are checked by the Model Exchange
            // tests (tests/tests/model_exchange.rs); the sessions here drive Co-Simulation.
            // SAFETY: `c` was just returned by fmi2Instantiate and is not used afterwards.
            unsafe { (self.api.free_instance)(c) };
            self.tokens_used[token] = false;
        } else {
            self.insts.push(Live { c, token });
        }
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, or 0 where it is refused.
    fn now(&mut self, c: fmi2Component) -> f64 {
        let mut t = 0.0;
        // SAFETY: `c` is NULL or live; `t` is writable.
        let st = status(unsafe { (self.api.get_real_status)(c, 2, &mut t) }, "fmi2GetRealStatus");
        if st == OK { t } else { 0.0 }
    }

    /// `fmi2DoStep`, skipped when it would take more internal steps than the budget allows
    /// (an absurd h is refused cheaply and is not skipped).
    ///
    /// # Safety
    /// `c` is NULL or live.
    unsafe fn do_step(&mut self, c: fmi2Component, t: f64, h: f64) {
        let api = self.api;
        if h.is_finite() && h > 0.0 {
            let mut limit = f64::NAN;
            // SAFETY: `c` is NULL or live; one element each.
            let st = unsafe { (api.get_real)(c, &self.api.step_limit_vr, 1, &mut limit) };
            if status(st, "fmi2GetReal") == OK {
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
        // SAFETY: as above.
        let st = status(unsafe { (api.do_step)(c, t, h, 1) }, "fmi2DoStep");
        if st == OK {
            let mut lst = f64::NAN;
            // SAFETY: `c` is live; `lst` is writable.
            let st2 = unsafe { (api.get_real_status)(c, 2, &mut lst) };
            ensure!(
                st2 == OK && lst.to_bits() == (t + h).to_bits(),
                "after fmi2DoStep({t}, {h}): LastSuccessfulTime {lst}"
            );
        }
    }

    /// Size, serialize (into buffers of the right size, too small, too large or NULL) and,
    /// when that succeeds, deserialize and serialize again: the same bytes.
    unsafe fn serialize(&mut self) {
        let api = self.api;
        let c = self.comp();
        let s = if self.states.is_empty() || self.r.u8().is_multiple_of(8) {
            std::ptr::null_mut()
        } else {
            self.states[self.r.u8() as usize % self.states.len()]
        };
        let mut size = 0usize;
        let null_size = self.r.u8().is_multiple_of(8);
        // SAFETY: see `run`.
        let st =
            unsafe { (api.serialized_fmu_state_size)(c, s, if null_size { std::ptr::null_mut() } else { &mut size }) };
        if status(st, "fmi2SerializedFMUstateSize") != OK {
            return;
        }
        ensure!(*self.serialized_size.get_or_insert(size) == size, "the serialized size changed to {size}");
        let (len, null) = match self.r.u8() % 6 {
            0 => (size - 1, false),
            1 => (size + 7, false),
            2 => (size, true),
            _ => (size, false),
        };
        let mut buf = vec![0x5a as c_char; len];
        let p = if null { std::ptr::null_mut() } else { buf.as_mut_ptr() };
        // SAFETY: `buf` has `len` bytes.
        let st = status(unsafe { (api.serialize_fmu_state)(c, s, p, len) }, "fmi2SerializeFMUstate");
        ensure!(st != OK || len >= size, "fmi2SerializeFMUstate OK into {len} < {size} bytes");
        if st != OK {
            return;
        }
        buf.truncate(size);
        let mut copy: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `buf` has `size` bytes; `copy` is a valid out pointer.
        let st = unsafe { (api.deserialize_fmu_state)(c, buf.as_ptr(), size, &mut copy) };
        ensure!(status(st, "fmi2DeSerializeFMUstate") == OK, "the bytes of fmi2SerializeFMUstate were refused");
        let mut again = vec![0 as c_char; size];
        // SAFETY: as above.
        let st = unsafe { (api.serialize_fmu_state)(c, copy, again.as_mut_ptr(), size) };
        ensure!(st == OK && again == buf, "serialize(deserialize(bytes)) != bytes");
        // SAFETY: `copy` is a live state.
        let st = unsafe { (api.free_fmu_state)(c, &mut copy) };
        ensure!(st == OK && copy.is_null(), "fmi2FreeFMUstate of a fresh copy");
        if self.blobs.len() < 2 {
            self.blobs.push(buf);
        } else {
            let i = self.r.u8() as usize % 2;
            self.blobs[i] = buf;
        }
    }

    /// Deserializes a stored blob (maybe corrupted), bytes from the input, or NULL, into a
    /// new or an existing state.
    unsafe fn deserialize(&mut self) {
        let api = self.api;
        let c = self.comp();
        let mut bytes: Vec<c_char> = match self.r.u8() % 4 {
            0 | 1 if !self.blobs.is_empty() => self.blobs[self.r.u8() as usize % self.blobs.len()].clone(),
            2 => (0..self.r.u8()).map(|_| self.r.u8() as c_char).collect(),
            _ => Vec::new(),
        };
        for _ in 0..self.r.u8() % 3 {
            if !bytes.is_empty() {
                let i = self.r.u16() as usize % bytes.len();
                bytes[i] ^= self.r.u8() as c_char;
            }
        }
        let null = bytes.is_empty() && self.r.bit();
        let len = if null { self.r.u8() as usize } else { bytes.len() };
        let p = if null { std::ptr::null() } else { bytes.as_ptr() };
        let into = !self.states.is_empty() && self.r.u8().is_multiple_of(4);
        if into {
            let i = self.r.u8() as usize % self.states.len();
            let before = self.states[i];
            // SAFETY: see `run`.
            status(unsafe { (api.deserialize_fmu_state)(c, p, len, &mut self.states[i]) }, "fmi2DeSerializeFMUstate");
            ensure!(self.states[i] == before, "fmi2DeSerializeFMUstate into a state replaced the pointer");
        } else {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: see `run`.
            let st = status(unsafe { (api.deserialize_fmu_state)(c, p, len, &mut s) }, "fmi2DeSerializeFMUstate");
            ensure!((st == OK) == !s.is_null(), "fmi2DeSerializeFMUstate: status {st}, state {s:p}");
            if !s.is_null() {
                if self.states.len() < MAX_STATES {
                    self.states.push(s);
                } else {
                    // SAFETY: `c` is live (a state came back) and `s` is a live state.
                    let st = unsafe { (api.free_fmu_state)(c, &mut s) };
                    ensure!(st == OK, "fmi2FreeFMUstate of a fresh state");
                }
            }
        }
    }

    /// Frees every state (through a live instance, or a helper) and every instance.
    fn cleanup(&mut self) {
        let api = self.api;
        if !self.states.is_empty() {
            let (c, helper) = match self.insts.first() {
                Some(l) => (l.c, false),
                None => {
                    let t = self.free_token().expect("a free token");
                    // SAFETY: token `t` is unused.
                    (unsafe { instantiate_valid(api, t, c"cleanup", false) }, true)
                }
            };
            for mut s in std::mem::take(&mut self.states) {
                // SAFETY: `c` is live and `s` is a live state of this FMU.
                let st = unsafe { (api.free_fmu_state)(c, &mut s) };
                ensure!(st == OK && s.is_null(), "fmi2FreeFMUstate in the cleanup returned {st}");
            }
            if helper {
                // SAFETY: the helper is live and not used again.
                unsafe { (api.free_instance)(c) };
            }
        }
        for live in std::mem::take(&mut self.insts) {
            // SAFETY: a live component, not used again.
            unsafe { (api.free_instance)(live.c) };
        }
    }
}

/// Target 1: a random sequence of FMI calls on one FMU.
pub fn fmi_calls(api: &Api, data: &[u8]) {
    let mut s = Session {
        api,
        r: Reader { data, pos: 0 },
        insts: Vec::new(),
        states: Vec::new(),
        blobs: Vec::new(),
        tokens_used: [false; 8],
        serialized_size: None,
        substeps: 0.0,
    };
    s.run();
    s.cleanup();
}

// ---- target 2 ----------------------------------------------------------------------------

/// One instance kept for a whole fuzzing process (reset before every input), and real
/// serialized states of this build in each mode.
pub struct Deserializer {
    c: usize,
    /// Serialized in Instantiated, InitializationMode, StepComplete and Terminated.
    pub bases: Vec<Vec<u8>>,
}

impl Deserializer {
    pub fn new(api: &Api) -> Deserializer {
        // SAFETY: token 0 is only used by this instance.
        let c = unsafe { instantiate_valid(api, 0, c"deserialize", false) };
        let mut bases = Vec::new();
        for stage in 0..4 {
            // SAFETY: `c` is live; every pointer is valid.
            unsafe {
                ensure!((api.reset)(c) == OK, "reset");
                if stage >= 1 {
                    ensure!((api.setup_experiment)(c, 0, 0.0, 0.0, i32::from(stage == 3), 10.0) == OK, "setup");
                    ensure!((api.enter_initialization_mode)(c) == OK, "enter");
                }
                if stage >= 2 {
                    ensure!((api.exit_initialization_mode)(c) == OK, "exit");
                    for k in 0..3 {
                        ensure!((api.do_step)(c, f64::from(k) * 1e-3, 1e-3, 1) == OK, "step");
                    }
                }
                if stage == 3 {
                    ensure!((api.terminate)(c) == OK, "terminate");
                }
                bases.push(serialize_now(api, c));
            }
        }
        Deserializer { c: c as usize, bases }
    }

    fn c(&self) -> fmi2Component {
        self.c as fmi2Component
    }
}

/// The current state of `c`, serialized.
///
/// # Safety
/// `c` is live and not in the Error state.
pub unsafe fn serialize_now(api: &Api, c: fmi2Component) -> Vec<u8> {
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0;
    // SAFETY: by the contract; the buffer has `size` bytes.
    unsafe {
        ensure!((api.get_fmu_state)(c, &mut s) == OK, "fmi2GetFMUstate");
        ensure!((api.serialized_fmu_state_size)(c, s, &mut size) == OK, "size");
        let mut buf = vec![0u8; size];
        ensure!((api.serialize_fmu_state)(c, s, buf.as_mut_ptr().cast(), size) == OK, "serialize");
        ensure!((api.free_fmu_state)(c, &mut s) == OK, "free");
        buf
    }
}

/// Replaces the trailing SHA-256 with the hash of the bytes before it.
fn fix_checksum(bytes: &mut [u8]) {
    use sha2::Digest;
    if bytes.len() >= 32 {
        let n = bytes.len() - 32;
        let digest = sha2::Sha256::digest(&bytes[..n]);
        bytes[n..].copy_from_slice(&digest);
    }
}

/// Deserializes `bytes`; if accepted, checks the round trip, restores, reads and steps.
fn try_deserialize(api: &Api, d: &Deserializer, bytes: &[u8]) {
    let c = d.c();
    // SAFETY: `c` is live; every pointer is valid for what is passed with it.
    unsafe {
        ensure!((api.reset)(c) == OK, "fmi2Reset");
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = status(
            (api.deserialize_fmu_state)(c, bytes.as_ptr().cast(), bytes.len(), &mut s),
            "fmi2DeSerializeFMUstate",
        );
        ensure!((st == OK) == !s.is_null(), "status {st}, state {s:p}");
        if st != OK {
            return;
        }
        // Accepted bytes are exactly what this build writes for that state.
        let mut size = 0;
        ensure!((api.serialized_fmu_state_size)(c, s, &mut size) == OK && size == bytes.len(), "size {size}");
        let mut again = vec![0u8; size];
        ensure!((api.serialize_fmu_state)(c, s, again.as_mut_ptr().cast(), size) == OK, "re-serialize");
        if again != bytes {
            let at = again.iter().zip(bytes).position(|(a, b)| a != b).unwrap_or(0);
            broken(format_args!(
                "accepted bytes that are not canonical: serialize(deserialize(b)) differs from b at offset {at} of {size}"
            ));
        }
        // A state saved in Event or Continuous-Time Mode (mode byte 4 or 5, after the magic,
        // version, GUID and model identifier) belongs to a Model Exchange instance: this
        // Co-Simulation instance must refuse it.
        let st = status((api.set_fmu_state)(c, s), "fmi2SetFMUstate");
        if matches!(bytes.get(20 + api.guid.len() + api.model_identifier.len()), Some(4 | 5)) {
            ensure!(st == ERROR, "a Co-Simulation instance took a Model Exchange state: {st}");
            ensure!((api.free_fmu_state)(c, &mut s) == OK && s.is_null(), "fmi2FreeFMUstate");
            return;
        }
        // Restore, read every Real variable, and step.
        ensure!(st == OK, "fmi2SetFMUstate of a deserialized state");
        let reals: Vec<u32> = api.vars.iter().filter(|v| v.ty == VarType::Real).map(|v| v.vr).collect();
        let mut out = vec![0.0; reals.len()];
        let st = status((api.get_real)(c, reals.as_ptr(), reals.len(), out.as_mut_ptr()), "fmi2GetReal");
        ensure!(st != OK || out.iter().all(|x| x.is_finite()), "non-finite values after restoring a state");
        let mut t = 0.0;
        if (api.get_real_status)(c, 2, &mut t) == OK {
            let mut limit = f64::NAN;
            if (api.get_real)(c, &api.step_limit_vr, 1, &mut limit) == OK && 1e-3 / limit <= 1e4 {
                status((api.do_step)(c, t, 1e-3, 1), "fmi2DoStep");
            }
        }
        ensure!((api.free_fmu_state)(c, &mut s) == OK && s.is_null(), "fmi2FreeFMUstate");
    }
}

/// Target 2: `data` as serialized bytes, three ways.
pub fn deserialize(api: &Api, d: &Deserializer, data: &[u8]) {
    // 1. As is (a real state from the corpus, or anything).
    try_deserialize(api, d, data);
    // 2. With a valid checksum, so that the field checks behind it are reached.
    if data.len() >= 32 {
        let mut fixed = data.to_vec();
        fix_checksum(&mut fixed);
        try_deserialize(api, d, &fixed);
    }
    // 3. As patches (offset, xor) over a real state of this build, with a valid checksum.
    if let Some((&which, rest)) = data.split_first() {
        let mut bytes = d.bases[which as usize % d.bases.len()].clone();
        let n = bytes.len() - 32;
        for p in rest.chunks_exact(3).take(16) {
            let at = usize::from(u16::from_le_bytes([p[0], p[1]])) % n;
            bytes[at] ^= p[2];
        }
        fix_checksum(&mut bytes);
        try_deserialize(api, d, &bytes);
    }
}

// ---- target 3 ----------------------------------------------------------------------------

pub mod fmi3;
