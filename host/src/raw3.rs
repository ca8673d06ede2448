//! The FMI 3.0 C ABI of a packaged FMU, for the masters of this crate that call it directly
//! (the valgrind workload, the FMI 3.0 misuse table): the same shared library as the FMI
//! 2.0 archive (`target/fmu/<Model>.fmu`; the FMI 3.0 archive holds the same file), opened
//! with `libloading`, with all 75 `fmi3*` functions resolved into [`Functions3`].
//!
//! - [`Fmu3`]: the library, the `instantiationToken` and the FMI 3.0 variables of the
//!   model (taken from the model crate linked into this process, which the library was
//!   built from: [`fmu_runtime::vars::variables3`], [`fmu_runtime::xml3`]);
//! - [`Sink3`] and [`log_message`]: a recording `fmi3LogMessageCallback` (FMI 3.0's logger
//!   is not variadic, so it is Rust); the `instanceEnvironment` is only a key, never
//!   dereferenced, and a record with an unknown one lands in [`stray_records3`];
//! - [`Instance3`]: one instance, every call returning its plain `fmi3Status`.
//!
//! With [`crate::raw`], [`crate::table`] and [`crate::recording`] the only modules of the
//! crate with `unsafe`.

#![allow(unsafe_code)]

use std::collections::BTreeMap;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

pub use fmu_runtime::ffi::{
    fmi3Binary, fmi3Boolean, fmi3Byte, fmi3Clock, fmi3ClockUpdateCallback, fmi3DependencyKind, fmi3FMUState,
    fmi3Float32, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Int8, fmi3Int16, fmi3Int32, fmi3Int64,
    fmi3IntermediateUpdateCallback, fmi3LockPreemptionCallback, fmi3LogMessageCallback, fmi3Status, fmi3String,
    fmi3UInt8, fmi3UInt16, fmi3UInt32, fmi3UInt64, fmi3UnlockPreemptionCallback, fmi3ValueReference,
};
use fmu_runtime::vars::{Variable, Variable3, variables3};

pub const OK: fmi3Status = 0;
pub const WARNING: fmi3Status = 1;
pub const DISCARD: fmi3Status = 2;
pub const ERROR: fmi3Status = 3;
pub const FATAL: fmi3Status = 4;

/// The name of an `fmi3Status`, for assertion messages.
pub fn status_name3(s: u32) -> &'static str {
    match s {
        OK => "fmi3OK",
        WARNING => "fmi3Warning",
        DISCARD => "fmi3Discard",
        ERROR => "fmi3Error",
        FATAL => "fmi3Fatal",
        _ => "(not an fmi3Status)",
    }
}

pub use crate::table::resolve3;
pub use fmu_runtime::ffi::{FUNCTION_COUNT3, Functions3};

// ---- the recording logger -------------------------------------------------------------------

/// One call of the `fmi3LogMessageCallback`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord3 {
    pub status: u32,
    /// `None` when the FMU passed NULL.
    pub category: Option<String>,
    /// `None` when the FMU passed NULL.
    pub message: Option<String>,
}

impl LogRecord3 {
    /// The message (empty for NULL).
    pub fn text(&self) -> &str {
        self.message.as_deref().unwrap_or("")
    }
}

/// Records by the `instanceEnvironment` pointer value.
static RECORDS3: Mutex<BTreeMap<usize, Vec<LogRecord3>>> = Mutex::new(BTreeMap::new());
/// Records whose `instanceEnvironment` belongs to no live [`Sink3`].
static STRAY3: Mutex<Vec<(usize, LogRecord3)>> = Mutex::new(Vec::new());

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The recording `fmi3LogMessageCallback`.
///
/// # Safety
/// `category` and `message` are NULL or NUL-terminated strings valid for the call (what
/// the FMU must guarantee); `env` is only used as a key.
pub unsafe extern "C" fn log_message(env: *mut c_void, status: fmi3Status, category: fmi3String, message: fmi3String) {
    let text = |p: *const c_char| {
        // SAFETY: NULL or a NUL-terminated string, by the function's contract.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    };
    let record = LogRecord3 { status, category: text(category), message: text(message) };
    let key = env as usize;
    let mut all = lock(&RECORDS3);
    match all.get_mut(&key) {
        Some(list) => list.push(record),
        None => lock(&STRAY3).push((key, record)),
    }
}

/// A destination for log records: the address of a private allocation, passed to the FMU
/// as `instanceEnvironment`.
pub struct Sink3 {
    key: Box<u64>,
}

impl Default for Sink3 {
    fn default() -> Self {
        Self::new()
    }
}

impl Sink3 {
    pub fn new() -> Self {
        let key = Box::new(0x4649_4d33_4c4f_4753_u64);
        lock(&RECORDS3).insert(&*key as *const u64 as usize, Vec::new());
        Sink3 { key }
    }

    /// The `instanceEnvironment` to hand to the FMU.
    pub fn env(&self) -> *mut c_void {
        (&*self.key as *const u64).cast_mut().cast()
    }

    /// Everything recorded so far, and clears the list.
    pub fn take(&self) -> Vec<LogRecord3> {
        lock(&RECORDS3).get_mut(&(self.env() as usize)).map(std::mem::take).unwrap_or_default()
    }

    /// Everything recorded so far.
    pub fn records(&self) -> Vec<LogRecord3> {
        lock(&RECORDS3).get(&(self.env() as usize)).cloned().unwrap_or_default()
    }
}

impl Drop for Sink3 {
    fn drop(&mut self) {
        lock(&RECORDS3).remove(&(self.env() as usize));
    }
}

/// Records that arrived with an `instanceEnvironment` of no live [`Sink3`]: (pointer
/// value, record). Not cleared.
pub fn stray_records3() -> Vec<(usize, LogRecord3)> {
    lock(&STRAY3).clone()
}

/// What is wrong with a record, if anything: the rules every log call of this project's
/// FMUs follows in FMI 3.0 (a non-NULL declared category that matches an error or warning
/// status, an `fmi3Status`, a non-NULL message without NUL bytes in it).
pub fn record_problem3(r: &LogRecord3) -> Option<String> {
    let expected = match r.status {
        ERROR | FATAL => Some("logStatusError"),
        // fmi3Discard (a non-finite Model Exchange result) is logged as a warning.
        WARNING | DISCARD => Some("logStatusWarning"),
        _ => None,
    };
    let declared = crate::recording::DECLARED_CATEGORIES;
    if r.status > FATAL {
        Some(format!("status {} is not an fmi3Status: {r:?}", r.status))
    } else if !r.category.as_deref().is_some_and(|c| declared.contains(&c)) {
        Some(format!("undeclared or NULL category (declared: {declared:?}): {r:?}"))
    } else if r.message.is_none() {
        Some(format!("NULL message: {r:?}"))
    } else if expected.is_some() && r.category.as_deref() != expected {
        Some(format!("status {} logged under category {:?}: {r:?}", r.status, r.category))
    } else {
        None
    }
}

// ---- the library ----------------------------------------------------------------------------

/// A packaged FMU's library with its FMI 3.0 functions resolved, and what a master of FMI
/// 3.0 knows about the model.
pub struct Fmu3 {
    pub api: Functions3,
    /// The `fmi2*` functions of the same library (an instance of one standard must refuse
    /// the other's functions).
    pub api2: fmu_runtime::ffi::Functions,
    /// The FMI 2.0 GUID (for FMI 2.0 instances of the same library).
    pub guid2: String,
    pub model_identifier: String,
    /// The `instantiationToken` of the FMI 3.0 model description.
    pub token: String,
    /// `resourcePath` (a path, with a trailing separator, as FMI 3.0 passes it).
    pub resource_path: String,
    pub library_path: PathBuf,
    /// The variable table (FMI 2.0 value references = table indices).
    pub table: &'static [Variable],
    /// The FMI 3.0 variables (arrays whole).
    pub vars: Vec<Variable3>,
    /// The value reference of `time`.
    pub time_vr: u32,
    /// The value reference of the event indicators `z` (Model Exchange models).
    pub z_vr: Option<u32>,
    /// `numberOfEventIndicators` and the number of continuous states (0 for Co-Simulation
    /// only models).
    pub n_event_indicators: usize,
    pub n_states: usize,
    pub model_exchange: bool,
    // Declared in this order so that the library is closed before its directory is removed.
    _library: libloading::Library,
    _unzipped: Option<tempfile::TempDir>,
}

impl Fmu3 {
    /// The model `M`'s FMI 3.0 archive `fmu`, as a user opens it: unzipped, its library taken
    /// from `binaries/<FMI 3.0 platform>/`, its `instantiationToken` read from its model
    /// description (an error unless it is the linked model's: the archive must be of the
    /// build under test).
    pub fn load<M: fmu_runtime::Model>(fmu: &Path) -> Result<Fmu3, String> {
        let file = std::fs::File::open(fmu).map_err(|e| {
            format!("{}: {e} (package the FMUs first: cargo run --release -p packaging)", fmu.display())
        })?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
        let unzipped = tempfile::Builder::new()
            .prefix(&format!("{}-fmi3-", M::INFO.model_identifier))
            .tempdir()
            .map_err(|e| format!("temporary directory for {}: {e}", fmu.display()))?;
        zip.extract(unzipped.path()).map_err(|e| format!("unzip {}: {e}", fmu.display()))?;
        let dir = unzipped.path().to_path_buf();
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
        let doc =
            roxmltree::Document::parse(&xml).map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
        let root = doc.root_element();
        if root.attribute("fmiVersion").is_none_or(|v| !v.starts_with("3.")) {
            return Err(format!(
                "{}: not an FMI 3.0 archive (fmiVersion {:?})",
                fmu.display(),
                root.attribute("fmiVersion")
            ));
        }
        let token = root
            .attribute("instantiationToken")
            .ok_or_else(|| format!("{}: modelDescription.xml has no instantiationToken", fmu.display()))?;
        let (plat, ext) = crate::raw::platform(fmu_runtime::instance::Standard::Fmi3);
        let library = dir.join("binaries").join(plat).join(format!("{}.{ext}", M::INFO.model_identifier));
        let mut fmu3 = Self::open::<M>(&library, &dir.join("resources"))?;
        if token != fmu3.token {
            return Err(format!(
                "{}: instantiationToken {token} is not that of the linked {} ({}): package this build",
                fmu.display(),
                M::INFO.model_identifier,
                fmu3.token
            ));
        }
        fmu3._unzipped = Some(unzipped);
        Ok(fmu3)
    }

    /// The model `M`'s library at `library` (already unzipped), with `resources` as the
    /// resource folder.
    pub fn open<M: fmu_runtime::Model>(library: &Path, resources: &Path) -> Result<Fmu3, String> {
        // SAFETY: loading the FMU's own library runs no initialisation code of ours; it is
        // the library under test.
        let lib = unsafe { libloading::Library::new(library) }
            .map_err(|e| format!("cannot load {}: {e}", library.display()))?;
        let api = resolve3(&lib)?;
        let api2 = crate::table::resolve(&lib)?;
        let table = M::variables();
        let me = M::INFO.model_exchange;
        Ok(Fmu3 {
            api,
            api2,
            guid2: fmu_runtime::xml::guid::<M>(),
            model_identifier: M::INFO.model_identifier.to_string(),
            token: fmu_runtime::xml3::instantiation_token::<M>(),
            resource_path: format!("{}{}", resources.display(), std::path::MAIN_SEPARATOR),
            library_path: library.to_path_buf(),
            table,
            vars: variables3(table),
            time_vr: fmu_runtime::xml3::time_vr::<M>(),
            z_vr: fmu_runtime::xml3::event_indicator_vr::<M>(),
            n_event_indicators: me.map_or(0, |m| m.number_of_event_indicators),
            n_states: if me.is_some() { table.iter().filter(|v| v.derivative_of.is_some()).count() } else { 0 },
            model_exchange: me.is_some(),
            _library: lib,
            _unzipped: None,
        })
    }

    /// The packaged plant (`target/fmu/fmi3/AuvCmgPlant.fmu`); panics with the reason.
    pub fn plant() -> Fmu3 {
        Self::load::<auv_cmg_plant::Plant>(&crate::paths::require_fmu3(crate::paths::PLANT_ID))
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// The packaged controller; panics with the reason.
    pub fn controller() -> Fmu3 {
        Self::load::<ftceso_smc_controller::Controller>(&crate::paths::require_fmu3(crate::paths::CONTROLLER_ID))
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// The FMI 3.0 variable named `name` (`q`, `der(q)`, `J0`); panics if there is none.
    pub fn var(&self, name: &str) -> &Variable3 {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{}: no variable {name}", self.model_identifier))
    }

    /// The FMI 3.0 variable with value reference `vr`; panics if there is none.
    pub fn var3(&self, vr: u32) -> &Variable3 {
        self.vars
            .iter()
            .find(|v| v.vr == vr)
            .unwrap_or_else(|| panic!("{}: no value reference {vr}", self.model_identifier))
    }

    /// The value reference of the FMI 3.0 variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

    /// The table entry of the first element of the FMI 3.0 variable with value reference
    /// `vr` (type, causality, variability, min, max).
    pub fn first(&self, vr: u32) -> &'static Variable {
        &self.table[vr as usize]
    }

    /// The number of values the value references name (arrays count their elements).
    pub fn n_values(&self, vrs: &[u32]) -> usize {
        vrs.iter()
            .map(|&vr| match self.vars.iter().find(|v| v.vr == vr) {
                Some(v) => v.len,
                None if vr == self.time_vr => 1,
                None if Some(vr) == self.z_vr => self.n_event_indicators,
                None => 0,
            })
            .sum()
    }

    /// `fmi3InstantiateCoSimulation` with every argument given explicitly.
    pub fn instantiate_cs_with(&self, a: &CsArgs<'_>) -> fmi3Instance {
        let p = |s: Option<&CStr>| s.map_or(std::ptr::null(), CStr::as_ptr);
        // SAFETY: every pointer is NULL or valid for the duration of the call; the logger
        // is this module's, and its environment outlives the instance (the caller's).
        unsafe {
            (self.api.instantiate_co_simulation)(
                p(a.name),
                p(a.token),
                p(a.resource_path),
                a.visible,
                a.logging_on,
                a.event_mode_used,
                a.early_return_allowed,
                a.required.as_ptr(),
                a.required.len(),
                a.env,
                a.logger,
                None,
            )
        }
    }

    /// `fmi3InstantiateModelExchange` with every argument given explicitly.
    pub fn instantiate_me_with(&self, a: &CsArgs<'_>) -> fmi3Instance {
        let p = |s: Option<&CStr>| s.map_or(std::ptr::null(), CStr::as_ptr);
        // SAFETY: as in `instantiate_cs_with`.
        unsafe {
            (self.api.instantiate_model_exchange)(
                p(a.name),
                p(a.token),
                p(a.resource_path),
                a.visible,
                a.logging_on,
                a.env,
                a.logger,
            )
        }
    }

    fn instantiate_kind(&self, name: &str, logging_on: bool, me: bool, logger: bool) -> Result<Instance3<'_>, String> {
        let sink = Sink3::new();
        let cname = CString::new(name).map_err(|e| e.to_string())?;
        let token = CString::new(self.token.clone()).map_err(|e| e.to_string())?;
        let res = CString::new(self.resource_path.clone()).map_err(|e| e.to_string())?;
        let args = CsArgs {
            name: Some(&cname),
            token: Some(&token),
            resource_path: Some(&res),
            logging_on,
            env: sink.env(),
            logger: if logger { Some(log_message) } else { None },
            ..CsArgs::default()
        };
        let c = if me { self.instantiate_me_with(&args) } else { self.instantiate_cs_with(&args) };
        if c.is_null() {
            return Err(format!(
                "{}: instantiating \"{name}\" returned NULL: {:#?}",
                self.model_identifier,
                sink.take()
            ));
        }
        Ok(Instance3 { fmu: self, c, sink, model_exchange: me, freed: false })
    }

    /// A Co-Simulation instance with the recording logger, the right token and resource
    /// path; `Err` with the log if it is refused.
    pub fn try_instantiate(&self, name: &str, logging_on: bool) -> Result<Instance3<'_>, String> {
        self.instantiate_kind(name, logging_on, false, true)
    }

    /// [`Fmu3::try_instantiate`]; panics if refused.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Instance3<'_> {
        self.try_instantiate(name, logging_on).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A Co-Simulation instance without a logger (NULL `logMessage`).
    pub fn try_instantiate_quiet(&self, name: &str) -> Result<Instance3<'_>, String> {
        self.instantiate_kind(name, false, false, false)
    }

    /// A Model Exchange instance with the recording logger; `Err` with the log if refused.
    pub fn try_instantiate_me(&self, name: &str, logging_on: bool) -> Result<Instance3<'_>, String> {
        self.instantiate_kind(name, logging_on, true, true)
    }

    /// [`Fmu3::try_instantiate_me`]; panics if refused.
    pub fn instantiate_me(&self, name: &str, logging_on: bool) -> Instance3<'_> {
        self.try_instantiate_me(name, logging_on).unwrap_or_else(|e| panic!("{e}"))
    }
}

/// The arguments of `fmi3InstantiateCoSimulation` (and, without the Co-Simulation flags, of
/// `fmi3InstantiateModelExchange`); `None` passes NULL.
#[derive(Clone, Copy)]
pub struct CsArgs<'a> {
    pub name: Option<&'a CStr>,
    pub token: Option<&'a CStr>,
    pub resource_path: Option<&'a CStr>,
    pub visible: bool,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub required: &'a [u32],
    pub env: *mut c_void,
    pub logger: fmi3LogMessageCallback,
}

impl Default for CsArgs<'_> {
    /// Every string NULL, every flag false, no logger.
    fn default() -> Self {
        CsArgs {
            name: None,
            token: None,
            resource_path: None,
            visible: false,
            logging_on: false,
            event_mode_used: false,
            early_return_allowed: false,
            required: &[],
            env: std::ptr::null_mut(),
            logger: None,
        }
    }
}

/// The out arguments of `fmi3DoStep`, as the FMU wrote them (read as bytes: an FMU that
/// wrote something other than 0 or 1 shows as such).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOut3 {
    pub event_handling_needed: u8,
    pub terminate_simulation: u8,
    pub early_return: u8,
    pub last_successful_time: f64,
}

/// The out arguments of `fmi3UpdateDiscreteStates`, as bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrete3 {
    pub discrete_states_need_update: u8,
    pub terminate_simulation: u8,
    pub nominals_changed: u8,
    pub values_changed: u8,
    pub next_event_time_defined: u8,
    pub next_event_time: f64,
}

/// A byte that is no `bool`: an out argument still holding it was not written.
pub const UNWRITTEN: u8 = 0xa5;

/// One instance, freed on drop unless [`Instance3::free`] was called.
pub struct Instance3<'a> {
    pub fmu: &'a Fmu3,
    pub c: fmi3Instance,
    pub sink: Sink3,
    pub model_exchange: bool,
    freed: bool,
}

impl<'a> Instance3<'a> {
    /// Takes ownership of an instance made with [`Fmu3::instantiate_cs_with`] (or
    /// `_me_with`) whose logger records into `sink`.
    pub fn adopt(fmu: &'a Fmu3, c: fmi3Instance, sink: Sink3, model_exchange: bool) -> Instance3<'a> {
        assert!(!c.is_null(), "adopt: NULL instance");
        Instance3 { fmu, c, sink, model_exchange, freed: false }
    }
}

impl Instance3<'_> {
    fn api(&self) -> &Functions3 {
        &self.fmu.api
    }

    /// Records logged so far (cleared).
    pub fn take_log(&self) -> Vec<LogRecord3> {
        self.sink.take()
    }

    /// `fmi3EnterInitializationMode(tolerance, startTime, stopTime)`.
    pub fn enter_init(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> u32 {
        // SAFETY: `c` is a live instance of this library.
        unsafe {
            (self.api().enter_initialization_mode)(
                self.c,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn exit_init(&self) -> u32 {
        // SAFETY: `c` is a live instance of this library.
        unsafe { (self.api().exit_initialization_mode)(self.c) }
    }

    pub fn terminate(&self) -> u32 {
        // SAFETY: `c` is a live instance of this library.
        unsafe { (self.api().terminate)(self.c) }
    }

    pub fn reset(&self) -> u32 {
        // SAFETY: `c` is a live instance of this library.
        unsafe { (self.api().reset)(self.c) }
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> u32 {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).expect("category")).collect();
        let ptrs: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `c` is live; `ptrs` holds `len` valid strings.
        unsafe { (self.api().set_debug_logging)(self.c, on, ptrs.len(), ptrs.as_ptr()) }
    }

    /// `fmi3GetFloat64(vrs)` with `nValues` = the number of values they name.
    pub fn get_f64(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        let mut v = vec![f64::NAN; self.fmu.n_values(vrs)];
        let s = self.get_f64_into(vrs, &mut v);
        (s, v)
    }

    /// `fmi3GetFloat64(vrs)` into `out` (`nValues` = its length; no allocation).
    #[inline]
    pub fn get_f64_into(&self, vrs: &[u32], out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; both arrays have the lengths passed.
        unsafe { (self.api().get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }
    }

    /// `fmi3SetFloat64(vrs, values)` (`nValues` = `values.len()`).
    #[inline]
    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> u32 {
        // SAFETY: `c` is live; both arrays have the lengths passed.
        unsafe { (self.api().set_float64)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }

    /// `fmi3GetBoolean(vrs)`, the values as the bytes the FMU wrote.
    pub fn get_bool(&self, vrs: &[u32]) -> (u32, Vec<u8>) {
        let mut v = vec![UNWRITTEN; self.fmu.n_values(vrs)];
        // SAFETY: `c` is live; `v` has `len` writable bytes, each the size and alignment of
        // an fmi3Boolean (the FMU writes bools; they are only read back as bytes here).
        let s = unsafe {
            (self.api().get_boolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr().cast::<fmi3Boolean>(), v.len())
        };
        (s, v)
    }

    /// `fmi3SetBoolean(vrs, bytes)`: any byte, as a C host may pass it.
    pub fn set_bool_bytes(&self, vrs: &[u32], bytes: &[u8]) -> u32 {
        // SAFETY: `c` is live; `bytes` has `len` readable bytes, which the FMU reads as bytes
        // (fmi3BooleanByte), never as Rust bools.
        unsafe {
            (self.api().set_boolean)(self.c, vrs.as_ptr(), vrs.len(), bytes.as_ptr().cast::<fmi3Boolean>(), bytes.len())
        }
    }

    /// `fmi3DoStep(t, h)` with every out argument.
    pub fn do_step(&self, t: f64, h: f64) -> (u32, StepOut3) {
        let (mut ev, mut term, mut early, mut last) = (UNWRITTEN, UNWRITTEN, UNWRITTEN, f64::NAN);
        // SAFETY: `c` is live; each out argument is a writable byte (the FMU writes a bool)
        // or f64.
        let s = unsafe {
            (self.api().do_step)(
                self.c,
                t,
                h,
                true,
                (&raw mut ev).cast::<fmi3Boolean>(),
                (&raw mut term).cast::<fmi3Boolean>(),
                (&raw mut early).cast::<fmi3Boolean>(),
                &mut last,
            )
        };
        (
            s,
            StepOut3 {
                event_handling_needed: ev,
                terminate_simulation: term,
                early_return: early,
                last_successful_time: last,
            },
        )
    }

    /// `fmi3GetFMUState` into `*state` (NULL passed for `None`).
    pub fn get_fmu_state(&self, state: Option<&mut fmi3FMUState>) -> u32 {
        let p = state.map_or(std::ptr::null_mut(), |s| s as *mut fmi3FMUState);
        // SAFETY: `c` is live; `p` is NULL or a writable local of the caller.
        unsafe { (self.api().get_fmu_state)(self.c, p) }
    }

    /// `fmi3SetFMUState`; the FMU checks the state's header before it uses it.
    // `state` is an opaque handle this crate never dereferences (see raw::set_fmu_state).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_fmu_state(&self, state: fmi3FMUState) -> u32 {
        // SAFETY: `c` is live; the FMU checks the state's header before it uses it.
        unsafe { (self.api().set_fmu_state)(self.c, state) }
    }

    /// `fmi3FreeFMUState` of `*state` (NULL passed for `None`).
    pub fn free_fmu_state(&self, state: Option<&mut fmi3FMUState>) -> u32 {
        let p = state.map_or(std::ptr::null_mut(), |s| s as *mut fmi3FMUState);
        // SAFETY: `c` is live; `p` is NULL or a writable local of the caller.
        unsafe { (self.api().free_fmu_state)(self.c, p) }
    }

    /// `fmi3SerializedFMUStateSize` into `*size` (NULL passed for `None`).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialized_fmu_state_size(&self, state: fmi3FMUState, size: Option<&mut usize>) -> u32 {
        let p = size.map_or(std::ptr::null_mut(), |s| s as *mut usize);
        // SAFETY: `c` is live; `p` is NULL or a writable local of the caller.
        unsafe { (self.api().serialized_fmu_state_size)(self.c, state, p) }
    }

    /// `fmi3SerializeFMUState` into `buffer` (its whole length).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize_fmu_state(&self, state: fmi3FMUState, buffer: &mut [u8]) -> u32 {
        // SAFETY: `c` is live; `buffer` has `len` writable bytes.
        unsafe { (self.api().serialize_fmu_state)(self.c, state, buffer.as_mut_ptr(), buffer.len()) }
    }

    /// `fmi3DeserializeFMUState` of `bytes` into `*state` (NULL passed for `None`).
    pub fn deserialize_fmu_state(&self, bytes: &[u8], state: Option<&mut fmi3FMUState>) -> u32 {
        let p = state.map_or(std::ptr::null_mut(), |s| s as *mut fmi3FMUState);
        // SAFETY: `c` is live; `bytes` is a valid slice; `p` is NULL or a writable local.
        unsafe { (self.api().deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), p) }
    }

    // ---- Model Exchange ------------------------------------------------------------------

    pub fn enter_event_mode(&self) -> u32 {
        // SAFETY: `c` is a live instance of this library.
        unsafe { (self.api().enter_event_mode)(self.c) }
    }

    pub fn enter_continuous_time_mode(&self) -> u32 {
        // SAFETY: `c` is a live instance of this library.
        unsafe { (self.api().enter_continuous_time_mode)(self.c) }
    }

    /// `fmi3UpdateDiscreteStates` with every out argument.
    pub fn update_discrete_states(&self) -> (u32, Discrete3) {
        let mut b = [UNWRITTEN; 5];
        let mut next = f64::NAN;
        let p = b.as_mut_ptr().cast::<fmi3Boolean>();
        // SAFETY: `c` is live; five writable bytes (each written as a bool) and an f64.
        let s = unsafe {
            (self.api().update_discrete_states)(self.c, p, p.add(1), p.add(2), p.add(3), p.add(4), &mut next)
        };
        let d = Discrete3 {
            discrete_states_need_update: b[0],
            terminate_simulation: b[1],
            nominals_changed: b[2],
            values_changed: b[3],
            next_event_time_defined: b[4],
            next_event_time: next,
        };
        (s, d)
    }

    /// `fmi3CompletedIntegratorStep`: `(status, enterEventMode, terminateSimulation)` as bytes.
    pub fn completed_integrator_step(&self) -> (u32, u8, u8) {
        let mut b = [UNWRITTEN; 2];
        let p = b.as_mut_ptr().cast::<fmi3Boolean>();
        // SAFETY: `c` is live; two writable bytes.
        let s = unsafe { (self.api().completed_integrator_step)(self.c, true, p, p.add(1)) };
        (s, b[0], b[1])
    }

    pub fn set_time(&self, t: f64) -> u32 {
        // SAFETY: `c` is a live instance of this library.
        unsafe { (self.api().set_time)(self.c, t) }
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> u32 {
        // SAFETY: `c` is live; `x` has `len` elements.
        unsafe { (self.api().set_continuous_states)(self.c, x.as_ptr(), x.len()) }
    }

    pub fn get_continuous_states(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `len` writable elements.
        unsafe { (self.api().get_continuous_states)(self.c, out.as_mut_ptr(), out.len()) }
    }

    pub fn get_derivatives(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `len` writable elements.
        unsafe { (self.api().get_continuous_state_derivatives)(self.c, out.as_mut_ptr(), out.len()) }
    }

    pub fn get_event_indicators(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `len` writable elements.
        unsafe { (self.api().get_event_indicators)(self.c, out.as_mut_ptr(), out.len()) }
    }

    pub fn get_nominals(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `len` writable elements.
        unsafe { (self.api().get_nominals_of_continuous_states)(self.c, out.as_mut_ptr(), out.len()) }
    }

    /// `fmi3GetDirectionalDerivative` (unknowns and knowns by FMI 3.0 value reference).
    pub fn get_directional_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; every array has the length passed with it.
        unsafe {
            (self.api().get_directional_derivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                seed.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        }
    }

    /// `fmi3FreeInstance`; returns what was logged since the last [`Instance3::take_log`].
    pub fn free(mut self) -> Vec<LogRecord3> {
        self.freed = true;
        // SAFETY: `c` is live and not used again.
        unsafe { (self.api().free_instance)(self.c) };
        self.sink.take()
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        if !self.freed {
            // SAFETY: `c` is live and not used again.
            unsafe { (self.fmu.api.free_instance)(self.c) };
        }
    }
}

// ---- the Case 1 loop through FMI 3.0 --------------------------------------------------------

/// The Case 1 closed loop through FMI 3.0, on arrays: one `fmi3GetFloat64` of the plant's
/// `q`, `nu1`, `nu2`, `delta` (14 values), one `fmi3SetFloat64` of the controller's same
/// inputs, one get of `delta_dot_cmd` (4 values) and one set of the plant's; the same
/// Gauss-Seidel order as [`crate::closed_loop::ClosedLoop`], so the same numbers bit for
/// bit. No allocation per step.
pub struct ClosedLoop3<'a> {
    pub plant: Instance3<'a>,
    pub controller: Instance3<'a>,
    p_out: [u32; 4],
    c_in: [u32; 4],
    c_out: [u32; 1],
    p_in: [u32; 1],
    meas: [f64; 14],
    cmd: [f64; 4],
}

impl<'a> ClosedLoop3<'a> {
    /// Both instantiated (`<tag>.plant`, `<tag>.controller`, with the recording logger),
    /// Initialization Mode entered with stop time `stop`, the first exchange, Initialization
    /// Mode left and the second exchange: Step Mode at t = 0.
    pub fn case1(plant: &'a Fmu3, controller: &'a Fmu3, tag: &str, stop: f64) -> Result<Self, String> {
        let arrays = ["q", "nu1", "nu2", "delta"];
        let mut cl = ClosedLoop3 {
            plant: plant.try_instantiate(&format!("{tag}.plant"), false)?,
            controller: controller.try_instantiate(&format!("{tag}.controller"), false)?,
            p_out: arrays.map(|n| plant.vr(n)),
            c_in: arrays.map(|n| controller.vr(n)),
            c_out: [controller.vr("delta_dot_cmd")],
            p_in: [plant.vr("delta_dot_cmd")],
            meas: [0.0; 14],
            cmd: [0.0; 4],
        };
        for (inst, what) in [(&cl.plant, "plant"), (&cl.controller, "controller")] {
            ok3(inst.enter_init(None, 0.0, Some(stop)), inst, || format!("{what} fmi3EnterInitializationMode"))?;
        }
        cl.exchange()?;
        ok3(cl.plant.exit_init(), &cl.plant, || "plant fmi3ExitInitializationMode".into())?;
        ok3(cl.controller.exit_init(), &cl.controller, || "controller fmi3ExitInitializationMode".into())?;
        cl.exchange()?;
        Ok(cl)
    }

    /// The exchange: 18 values through 4 calls of arrays.
    pub fn exchange(&mut self) -> Result<(), String> {
        let (p, c) = (&self.plant, &self.controller);
        ok3(p.get_f64_into(&self.p_out, &mut self.meas), p, || "plant fmi3GetFloat64".into())?;
        ok3(c.set_f64(&self.c_in, &self.meas), c, || "controller fmi3SetFloat64".into())?;
        ok3(c.get_f64_into(&self.c_out, &mut self.cmd), c, || "controller fmi3GetFloat64".into())?;
        ok3(p.set_f64(&self.p_in, &self.cmd), p, || "plant fmi3SetFloat64".into())
    }

    /// Communication step `i` of `h`: both step (plant first; every out argument of
    /// `fmi3DoStep` checked: no event, no termination, no early return, `lastSuccessfulTime`
    /// the end of the step), then the exchange.
    pub fn step(&mut self, i: usize, h: f64) -> Result<(), String> {
        let t = crate::sim::time_at(0.0, h, i);
        for (inst, what) in [(&self.plant, "plant"), (&self.controller, "controller")] {
            let (st, out) = inst.do_step(t, h);
            ok3(st, inst, || format!("{what} fmi3DoStep({t}, {h})"))?;
            let want = StepOut3 {
                event_handling_needed: 0,
                terminate_simulation: 0,
                early_return: 0,
                last_successful_time: t + h,
            };
            if out.event_handling_needed != 0
                || out.terminate_simulation != 0
                || out.early_return != 0
                || out.last_successful_time.to_bits() != want.last_successful_time.to_bits()
            {
                return Err(format!("{what} fmi3DoStep({t}, {h}): out arguments {out:?}, expected {want:?}"));
            }
        }
        self.exchange()
    }

    /// The plant outputs the controller read last (`q`, `nu1`, `nu2`, `delta`).
    pub fn measurement(&self) -> [f64; 14] {
        self.meas
    }

    /// `fmi3Terminate` and `fmi3FreeInstance` of both.
    pub fn terminate(self) -> Result<(), String> {
        ok3(self.plant.terminate(), &self.plant, || "plant fmi3Terminate".into())?;
        ok3(self.controller.terminate(), &self.controller, || "controller fmi3Terminate".into())?;
        self.plant.free();
        self.controller.free();
        Ok(())
    }
}

/// `Ok` for fmi3OK; otherwise the call, the status and the instance's log.
fn ok3(st: u32, inst: &Instance3<'_>, what: impl FnOnce() -> String) -> Result<(), String> {
    if st == OK { Ok(()) } else { Err(format!("{}: {} ({:#?})", what(), status_name3(st), inst.take_log())) }
}
