//! The C ABI of a packaged FMU, for every master of this crate that calls it directly (the
//! closed loop, the benches, and the tests of what the `fmi` crate cannot express: NULL
//! pointers, wrong GUIDs, Model Exchange calls, calls on freed or NULL components, ...).
//!
//! [`RawFmu::load`] unzips the archive into a temporary directory, reads its model
//! description ([`crate::md`]), opens `binaries/<platform>/<id>.<ext>` with `libloading` and
//! resolves all 44 `fmi2*` functions into the runtime's [`Functions`]
//! ([`crate::table::resolve`]); [`RawFmu::linked`] takes the `FUNCTIONS` of a model crate
//! linked into the process instead. [`RawInstance`] wraps one component, with the
//! recording logger of [`crate::recording`] or none, and returns the plain `fmi2Status`
//! of every call. With [`crate::table`] and [`crate::recording`] this is the only module
//! of the crate with `unsafe`.

#![allow(unsafe_code)]

use std::ffi::{CStr, CString, c_void};
use std::path::{Path, PathBuf};

pub use fmu_runtime::ffi::{
    Functions, fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2EventInfo, fmi2FMUstate, fmi2Status, fmi2String,
    fmi2Type,
};

use crate::md::ModelDescription;
use crate::recording::{LogRecord, LogSink, callbacks};
use crate::table::no_callbacks;

pub const OK: fmi2Status = 0;
pub const WARNING: fmi2Status = 1;
pub const DISCARD: fmi2Status = 2;
pub const ERROR: fmi2Status = 3;
pub const FATAL: fmi2Status = 4;
/// `fmi2ModelExchange`.
pub const MODEL_EXCHANGE: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const CO_SIMULATION: fmi2Type = 1;
/// `fmi2LastSuccessfulTime`, the `fmi2StatusKind` of `fmi2GetRealStatus`.
pub const LAST_SUCCESSFUL_TIME: u32 = 2;

/// The name of an `fmi2Status`, for assertion messages.
pub fn status_name(s: u32) -> &'static str {
    match s {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "(not an fmi2Status)",
    }
}

/// The `binaries/` folder of this platform in an archive of the given standard, and the
/// library extension: the one platform rule of the loaders ([`RawFmu`] and
/// [`Fmu3`](crate::raw3::Fmu3)).
pub(crate) fn platform(standard: fmu_runtime::instance::Standard) -> (&'static str, &'static str) {
    use fmu_runtime::instance::Standard::{Fmi2, Fmi3};
    match (standard, std::env::consts::OS, std::env::consts::ARCH) {
        (Fmi2, "macos", _) => ("darwin64", "dylib"),
        (Fmi3, "macos", "aarch64") => ("aarch64-darwin", "dylib"),
        (Fmi3, "macos", _) => ("x86_64-darwin", "dylib"),
        (Fmi2, "windows", "x86") => ("win32", "dll"),
        (Fmi3, "windows", "x86") => ("x86-windows", "dll"),
        (Fmi2, "windows", _) => ("win64", "dll"),
        (Fmi3, "windows", _) => ("x86_64-windows", "dll"),
        // `linux64` is x86_64 only; the archives carry the arm64 library in `aarch64-linux`
        // (the folder's name in both standards).
        (_, "linux", "aarch64") => ("aarch64-linux", "so"),
        (Fmi2, _, _) => ("linux64", "so"),
        (Fmi3, _, _) => ("x86_64-linux", "so"),
    }
}

/// An FMU with its library loaded: unzipped from a `.fmu` ([`RawFmu::load`]) or a model
/// crate linked into this process ([`RawFmu::linked`]).
pub struct RawFmu {
    /// The `fmi2*` functions, resolved once.
    pub api: Functions,
    pub guid: String,
    pub model_identifier: String,
    /// `file:` URI of `resources/` in the unzipped FMU (empty for a linked model).
    pub resource_uri: String,
    pub library_path: PathBuf,
    /// The unzipped FMU (empty for a linked model).
    pub dir: PathBuf,
    // Declared in this order so that the library is closed before its directory is removed.
    _library: Option<libloading::Library>,
    _unzipped: Option<tempfile::TempDir>,
}

impl RawFmu {
    /// Unzips `fmu` and loads this platform's library; panics with the reason if it cannot.
    pub fn load(fmu: &Path) -> RawFmu {
        Self::try_load(fmu).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`RawFmu::load`], the reason returned.
    pub fn try_load(fmu: &Path) -> Result<RawFmu, String> {
        Self::load_with_description(fmu).map(|(f, _)| f)
    }

    /// [`RawFmu::try_load`], with the model description it read.
    pub fn load_with_description(fmu: &Path) -> Result<(RawFmu, ModelDescription), String> {
        let file = std::fs::File::open(fmu).map_err(|e| {
            format!("{}: {e} (package the FMUs first: cargo run --release -p packaging)", fmu.display())
        })?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
        let stem = fmu.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let unzipped = tempfile::Builder::new()
            .prefix(&format!("{stem}-"))
            .tempdir()
            .map_err(|e| format!("temporary directory for {}: {e}", fmu.display()))?;
        let dir = unzipped.path().to_path_buf();
        zip.extract(&dir).map_err(|e| format!("unzip {}: {e}", fmu.display()))?;
        let (mut raw, md) = Self::load_unzipped(&dir)?;
        raw._unzipped = Some(unzipped);
        Ok((raw, md))
    }

    /// An FMU unzipped by someone else (FMPy's `extract`, a master's cache) in `dir`: its
    /// model description read and this platform's library loaded; the folder is left as
    /// it is, and must outlive the returned value.
    pub fn load_unzipped(dir: &Path) -> Result<(RawFmu, ModelDescription), String> {
        if !dir.join("modelDescription.xml").is_file() {
            return Err(format!("{}: no modelDescription.xml (not an unzipped FMU)", dir.display()));
        }
        let md = ModelDescription::read(dir);
        let model_identifier = md.model_identifier.clone();
        let (plat, ext) = platform(fmu_runtime::instance::Standard::Fmi2);
        let library_path = dir.join("binaries").join(plat).join(format!("{model_identifier}.{ext}"));
        // SAFETY: loading the FMU's own library runs no initialisation code of ours; it is
        // the library under test.
        let library = unsafe { libloading::Library::new(&library_path) }
            .map_err(|e| format!("cannot load {}: {e}", library_path.display()))?;
        let api = crate::table::resolve(&library)?;
        let resource_uri = url::Url::from_file_path(dir.join("resources"))
            .map_err(|()| format!("{}: no file URI", dir.display()))?
            .to_string();
        let raw = RawFmu {
            api,
            guid: md.guid.clone(),
            model_identifier,
            resource_uri,
            library_path,
            dir: dir.to_path_buf(),
            _library: Some(library),
            _unzipped: None,
        };
        Ok((raw, md))
    }

    /// A model crate linked into this process, e.g.
    /// `RawFmu::linked(auv_cmg_plant::fmi2_exports::FUNCTIONS, guid, "AuvCmgPlant")`.
    pub fn linked(api: Functions, guid: String, model_identifier: &str) -> RawFmu {
        RawFmu {
            api,
            guid,
            model_identifier: model_identifier.to_string(),
            resource_uri: String::new(),
            library_path: PathBuf::new(),
            dir: PathBuf::new(),
            _library: None,
            _unzipped: None,
        }
    }

    /// Calls `fmi2Instantiate` with every argument given explicitly. The callbacks struct
    /// is a local that is overwritten with zeros right after the call, so an FMU that kept
    /// the pointer instead of copying the callbacks (fmi-standard#1923) would crash later.
    pub fn instantiate_with(&self, args: &InstantiateArgs<'_>) -> fmi2Component {
        let mut functions = args.callbacks;
        let p_functions: *const fmi2CallbackFunctions = if args.null_callbacks { std::ptr::null() } else { &functions };
        let name = args.name.map_or(std::ptr::null(), CStr::as_ptr);
        let guid = args.guid.map_or(std::ptr::null(), CStr::as_ptr);
        let res = args.resource_location.map_or(std::ptr::null(), CStr::as_ptr);
        // SAFETY: every pointer is NULL or valid for the duration of the call.
        let c = unsafe {
            (self.api.instantiate)(name, args.fmu_type, guid, res, p_functions, args.visible, args.logging_on)
        };
        // SAFETY: `functions` is a plain local; zeroing it is always valid for this POD.
        unsafe { std::ptr::write_volatile(&mut functions, std::mem::zeroed()) };
        c
    }

    /// Instantiates a Co-Simulation component with the recording logger, the right GUID
    /// and resource URI; panics if that fails.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> RawInstance<'_> {
        let sink = LogSink::new();
        self.instantiate_checked(name, logging_on, callbacks(&sink), sink)
    }

    /// Instantiates a Model Exchange component with the recording logger, the right GUID
    /// and resource URI; panics if that fails.
    pub fn instantiate_me(&self, name: &str, logging_on: bool) -> RawInstance<'_> {
        let sink = LogSink::new();
        self.instantiate_typed(name, MODEL_EXCHANGE, logging_on, callbacks(&sink), sink)
    }

    /// Instantiates a Co-Simulation component without any callback (the runtime's
    /// `NullLogger` path, what the benchmarks measure); panics if that fails.
    pub fn instantiate_quiet(&self, name: &str) -> RawInstance<'_> {
        self.instantiate_checked(name, false, no_callbacks(), LogSink::new())
    }

    fn instantiate_checked(
        &self,
        name: &str,
        logging_on: bool,
        callbacks: fmi2CallbackFunctions,
        sink: LogSink,
    ) -> RawInstance<'_> {
        self.instantiate_typed(name, CO_SIMULATION, logging_on, callbacks, sink)
    }

    fn instantiate_typed(
        &self,
        name: &str,
        fmu_type: fmi2Type,
        logging_on: bool,
        callbacks: fmi2CallbackFunctions,
        sink: LogSink,
    ) -> RawInstance<'_> {
        let cname = CString::new(name).expect("name");
        let guid = CString::new(self.guid.clone()).expect("guid");
        let res = CString::new(self.resource_uri.clone()).expect("uri");
        let args = InstantiateArgs {
            name: Some(&cname),
            guid: Some(&guid),
            resource_location: (!self.resource_uri.is_empty()).then_some(res.as_c_str()),
            logging_on: i32::from(logging_on),
            fmu_type,
            ..InstantiateArgs::new(callbacks)
        };
        let c = self.instantiate_with(&args);
        assert!(!c.is_null(), "fmi2Instantiate(\"{name}\") returned NULL; log: {:#?}", sink.records());
        RawInstance { fmu: self, c, sink, freed: false }
    }
}

/// The arguments of `fmi2Instantiate`; `None` passes NULL.
#[derive(Clone, Copy)]
pub struct InstantiateArgs<'a> {
    pub name: Option<&'a CStr>,
    pub fmu_type: fmi2Type,
    pub guid: Option<&'a CStr>,
    pub resource_location: Option<&'a CStr>,
    pub callbacks: fmi2CallbackFunctions,
    /// Pass NULL instead of a pointer to `callbacks`.
    pub null_callbacks: bool,
    pub visible: fmi2Boolean,
    pub logging_on: fmi2Boolean,
}

impl<'a> InstantiateArgs<'a> {
    /// Co-Simulation, all strings NULL, not visible, logging off.
    pub fn new(callbacks: fmi2CallbackFunctions) -> Self {
        InstantiateArgs {
            name: None,
            fmu_type: CO_SIMULATION,
            guid: None,
            resource_location: None,
            callbacks,
            null_callbacks: false,
            visible: 0,
            logging_on: 0,
        }
    }
}

/// One component, freed on drop unless [`RawInstance::free`] was called.
pub struct RawInstance<'a> {
    pub fmu: &'a RawFmu,
    pub c: fmi2Component,
    pub sink: LogSink,
    freed: bool,
}

impl<'a> RawInstance<'a> {
    /// Takes ownership of a component returned by [`RawFmu::instantiate_with`] whose
    /// callbacks log into `sink` (it is freed on drop).
    pub fn adopt(fmu: &'a RawFmu, c: fmi2Component, sink: LogSink) -> RawInstance<'a> {
        assert!(!c.is_null(), "adopt: NULL component");
        RawInstance { fmu, c, sink, freed: false }
    }
}

impl RawInstance<'_> {
    fn api(&self) -> &Functions {
        &self.fmu.api
    }

    /// Records logged so far (cleared).
    pub fn take_log(&self) -> Vec<LogRecord> {
        self.sink.take()
    }

    pub fn setup(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe {
            (self.api().setup_experiment)(
                self.c,
                i32::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_init(&self) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().enter_initialization_mode)(self.c) }
    }

    pub fn exit_init(&self) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().exit_initialization_mode)(self.c) }
    }

    /// setupExperiment(start 0, no stop), enter and exit Initialization Mode; panics unless
    /// all return fmi2OK.
    pub fn initialize(&self, stop: Option<f64>) {
        assert_eq!(self.setup(None, 0.0, stop), OK, "{:#?}", self.sink.records());
        assert_eq!(self.enter_init(), OK, "{:#?}", self.sink.records());
        assert_eq!(self.exit_init(), OK, "{:#?}", self.sink.records());
    }

    #[inline]
    pub fn do_step(&self, t: f64, h: f64) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().do_step)(self.c, t, h, 1) }
    }

    pub fn terminate(&self) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().terminate)(self.c) }
    }

    pub fn reset(&self) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().reset)(self.c) }
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> u32 {
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).expect("category")).collect();
        let ptrs: Vec<*const std::ffi::c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `c` is live; `ptrs` holds `len` valid strings.
        unsafe { (self.api().set_debug_logging)(self.c, i32::from(on), ptrs.len(), ptrs.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        let s = unsafe { (self.api().get_real)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    /// `fmi2GetReal` into `out` (no allocation, for timed loops).
    #[inline]
    pub fn get_real_into(&self, vrs: &[u32], out: &mut [f64]) -> u32 {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        unsafe { (self.api().get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    #[inline]
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> u32 {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        unsafe { (self.api().set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_integer(&self, vrs: &[u32]) -> (u32, Vec<i32>) {
        let mut v = vec![i32::MIN; vrs.len()];
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        let s = unsafe { (self.api().get_integer)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> u32 {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        unsafe { (self.api().set_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_boolean(&self, vrs: &[u32]) -> (u32, Vec<i32>) {
        let mut v = vec![-7; vrs.len()];
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        let s = unsafe { (self.api().get_boolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn set_boolean(&self, vrs: &[u32], values: &[i32]) -> u32 {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        unsafe { (self.api().set_boolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_string(&self, vrs: &[u32]) -> u32 {
        let mut v: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        unsafe { (self.api().get_string)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) }
    }

    pub fn set_string(&self, vrs: &[u32], values: &[&CStr]) -> u32 {
        assert_eq!(vrs.len(), values.len());
        let ptrs: Vec<fmi2String> = values.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: `c` is live; both arrays have `vrs.len()` elements.
        unsafe { (self.api().set_string)(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
    }

    pub fn last_successful_time(&self) -> (u32, f64) {
        let mut t = f64::NAN;
        // SAFETY: `c` is live; `t` is writable.
        let s = unsafe { (self.api().get_real_status)(self.c, LAST_SUCCESSFUL_TIME, &mut t) };
        (s, t)
    }

    /// `fmi2GetFMUstate` into `*state` (NULL passed for `None`).
    pub fn get_fmu_state(&self, state: Option<&mut fmi2FMUstate>) -> u32 {
        let p = state.map_or(std::ptr::null_mut(), |s| s as *mut fmi2FMUstate);
        // SAFETY: `c` is live; `p` is NULL or a writable local of the caller.
        unsafe { (self.api().get_fmu_state)(self.c, p) }
    }

    /// `fmi2SetFMUstate`; `state` is NULL or one this FMU returned and not yet freed.
    // `state` is an opaque handle that this crate never dereferences; the FMU checks its
    // header (magic number, GUID) before it uses it, and refuses NULL, freed and foreign
    // states (the misuse table tests exactly that).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_fmu_state(&self, state: fmi2FMUstate) -> u32 {
        // SAFETY: `c` is live; the FMU checks the state's header before it uses it.
        unsafe { (self.api().set_fmu_state)(self.c, state) }
    }

    /// `fmi2FreeFMUstate` of `*state` (NULL passed for `None`).
    pub fn free_fmu_state(&self, state: Option<&mut fmi2FMUstate>) -> u32 {
        let p = state.map_or(std::ptr::null_mut(), |s| s as *mut fmi2FMUstate);
        // SAFETY: `c` is live; `p` is NULL or a writable local of the caller.
        unsafe { (self.api().free_fmu_state)(self.c, p) }
    }

    /// `fmi2SerializedFMUstateSize` into `*size` (NULL passed for `None`).
    // `state` is an opaque handle that this crate never dereferences; the FMU checks its
    // header (magic number, GUID) before it uses it, and refuses NULL, freed and foreign
    // states (the misuse table tests exactly that).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialized_fmu_state_size(&self, state: fmi2FMUstate, size: Option<&mut usize>) -> u32 {
        let p = size.map_or(std::ptr::null_mut(), |s| s as *mut usize);
        // SAFETY: `c` is live; `p` is NULL or a writable local of the caller.
        unsafe { (self.api().serialized_fmu_state_size)(self.c, state, p) }
    }

    /// `fmi2SerializeFMUstate` into the first `size` bytes of `buffer` (NULL passed for
    /// `None`); `size` may not exceed the buffer.
    // `state` is an opaque handle that this crate never dereferences; the FMU checks its
    // header (magic number, GUID) before it uses it, and refuses NULL, freed and foreign
    // states (the misuse table tests exactly that).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize_fmu_state(&self, state: fmi2FMUstate, buffer: Option<&mut [u8]>, size: usize) -> u32 {
        let p = match buffer {
            Some(b) => {
                assert!(size <= b.len(), "serialize_fmu_state: size {size} > buffer {}", b.len());
                b.as_mut_ptr().cast()
            }
            None => std::ptr::null_mut(),
        };
        // SAFETY: `c` is live; `p` is NULL or has at least `size` writable bytes.
        unsafe { (self.api().serialize_fmu_state)(self.c, state, p, size) }
    }

    /// `fmi2DeSerializeFMUstate` of `bytes` into `*state` (NULL passed for `None`).
    pub fn deserialize_fmu_state(&self, bytes: &[u8], state: Option<&mut fmi2FMUstate>) -> u32 {
        let p = state.map_or(std::ptr::null_mut(), |s| s as *mut fmi2FMUstate);
        // SAFETY: `c` is live; `bytes` is a valid slice; `p` is NULL or a writable local.
        unsafe { (self.api().deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), p) }
    }

    // ---- Model Exchange ------------------------------------------------------------------

    pub fn enter_event_mode(&self) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().enter_event_mode)(self.c) }
    }

    /// `fmi2NewDiscreteStates`; the event info as the FMU wrote it (all fields NaN-free
    /// zeros before the call, so an unwritten field shows as false / 0).
    pub fn new_discrete_states(&self) -> (u32, fmi2EventInfo) {
        let mut e = fmi2EventInfo::default();
        // SAFETY: `c` is live; `e` is a writable local.
        let s = unsafe { (self.api().new_discrete_states)(self.c, &mut e) };
        (s, e)
    }

    pub fn enter_continuous_time_mode(&self) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().enter_continuous_time_mode)(self.c) }
    }

    /// `fmi2CompletedIntegratorStep`: `(status, enterEventMode, terminateSimulation)`.
    pub fn completed_integrator_step(&self) -> (u32, bool, bool) {
        let (mut e, mut t) = (2, 2);
        // SAFETY: `c` is live; both flags are writable locals.
        let s = unsafe { (self.api().completed_integrator_step)(self.c, 1, &mut e, &mut t) };
        (s, e != 0, t != 0)
    }

    pub fn set_time(&self, t: f64) -> u32 {
        // SAFETY: `c` is a live component of this library.
        unsafe { (self.api().set_time)(self.c, t) }
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> u32 {
        // SAFETY: `c` is live; `x` has `x.len()` elements.
        unsafe { (self.api().set_continuous_states)(self.c, x.as_ptr(), x.len()) }
    }

    pub fn get_continuous_states(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `out.len()` writable elements.
        unsafe { (self.api().get_continuous_states)(self.c, out.as_mut_ptr(), out.len()) }
    }

    pub fn get_derivatives(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `out.len()` writable elements.
        unsafe { (self.api().get_derivatives)(self.c, out.as_mut_ptr(), out.len()) }
    }

    pub fn get_event_indicators(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `out.len()` writable elements.
        unsafe { (self.api().get_event_indicators)(self.c, out.as_mut_ptr(), out.len()) }
    }

    pub fn get_nominals_of_continuous_states(&self, out: &mut [f64]) -> u32 {
        // SAFETY: `c` is live; `out` has `out.len()` writable elements.
        unsafe { (self.api().get_nominals_of_continuous_states)(self.c, out.as_mut_ptr(), out.len()) }
    }

    /// `fmi2GetDirectionalDerivative(c, unknowns, knowns, seed)` into `out` (one value
    /// per unknown).
    pub fn get_directional_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> u32 {
        assert_eq!(knowns.len(), seed.len());
        assert_eq!(unknowns.len(), out.len());
        // SAFETY: `c` is live; every array has the length passed with it.
        unsafe {
            (self.api().get_directional_derivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        }
    }

    /// setupExperiment(start 0), Initialization Mode, the first event iteration, then
    /// Continuous-Time Mode (a Model Exchange component); panics unless all return fmi2OK.
    pub fn initialize_me(&self, stop: Option<f64>) {
        self.initialize(stop);
        let (s, e) = self.new_discrete_states();
        assert_eq!((s, e.newDiscreteStatesNeeded), (OK, 0), "{:#?}", self.sink.records());
        assert_eq!(self.enter_continuous_time_mode(), OK, "{:#?}", self.sink.records());
    }

    /// `fmi2FreeInstance`; returns what was logged since the last [`RawInstance::take_log`],
    /// the messages of the free itself included.
    pub fn free(mut self) -> Vec<LogRecord> {
        self.freed = true;
        // SAFETY: `c` is live and not used again.
        unsafe { (self.api().free_instance)(self.c) };
        self.sink.take()
    }

    /// The raw component pointer as `*mut c_void`.
    pub fn component(&self) -> *mut c_void {
        self.c
    }
}

impl Drop for RawInstance<'_> {
    fn drop(&mut self) {
        if !self.freed {
            // SAFETY: `c` is live and not used again.
            unsafe { (self.fmu.api.free_instance)(self.c) };
        }
    }
}
