//! Capturing what an FMU logs.
//!
//! - [`LogSink`] + [`callbacks`]: an `fmi2CallbackFunctions` whose logger is the C variadic
//!   function of `src/c/recording_logger.c`. Every call is recorded raw: instance name,
//!   status, category (NULL kept as `None`), the message as the format string it is, whether
//!   that format is safe (every `%` part of `%%`), and the text after formatting. The
//!   `componentEnvironment` pointer is only used as a key, never dereferenced, so an FMU
//!   handing back a wrong pointer shows up as a record in [`stray_records`] instead of a
//!   crash in the test.
//! - [`FmiLogCapture`]: the `fmi` crate passes its own logger (fmi-sys's, which formats the
//!   message and forwards it to the `log` crate with the instance name as target, dropping
//!   the category); this captures those records per instance name.

use std::collections::BTreeMap;
use std::ffi::{CStr, c_char, c_int, c_uint, c_void};
use std::sync::{Mutex, MutexGuard, OnceLock};

use fmu_runtime::ffi::{fmi2CallbackFunctions, fmi2CallbackLogger};

/// The log categories the plant declares in `<LogCategories>`.
pub const DECLARED_CATEGORIES: [&str; 4] = ["logStatusError", "logStatusWarning", "logEvents", "logCalls"];

/// One call of the logger callback.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord {
    pub instance_name: Option<String>,
    pub status: u32,
    /// `None` when the FMU passed NULL.
    pub category: Option<String>,
    /// The message as passed (a printf format string); empty for NULL.
    pub message: String,
    pub message_is_null: bool,
    /// Every `%` of `message` is part of a `%%`.
    pub format_safe: bool,
    /// `message` formatted with no arguments (only when `format_safe`).
    pub formatted: Option<String>,
}

impl LogRecord {
    /// The text a user sees.
    pub fn text(&self) -> &str {
        self.formatted.as_deref().unwrap_or(&self.message)
    }

    /// Whether the category is non-NULL and declared.
    pub fn category_declared(&self) -> bool {
        self.category.as_deref().is_some_and(|c| DECLARED_CATEGORIES.contains(&c))
    }
}

type SinkFn = extern "C" fn(*mut c_void, *const c_char, c_uint, *const c_char, *const c_char, *const c_char, c_int);

unsafe extern "C" {
    /// The recording logger (C, variadic).
    fn it_recording_logger(
        env: *mut c_void,
        instance_name: *const c_char,
        status: c_uint,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn it_logger_set_sink(sink: SinkFn);
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(obj: *mut c_void);
}

/// Records by the `componentEnvironment` pointer value.
static RECORDS: Mutex<BTreeMap<usize, Vec<LogRecord>>> = Mutex::new(BTreeMap::new());
/// Records whose `componentEnvironment` belongs to no live sink.
static STRAY: Mutex<Vec<(usize, LogRecord)>> = Mutex::new(Vec::new());

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// # Safety
/// Pointers are NULL or NUL-terminated strings valid for the call (the C side guarantees
/// this for `formatted`; for the others it is what the FMU must guarantee).
unsafe fn opt_string(p: *const c_char) -> Option<String> {
    // SAFETY: see the function's contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

extern "C" fn sink(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_uint,
    category: *const c_char,
    message: *const c_char,
    formatted: *const c_char,
    format_safe: c_int,
) {
    // SAFETY: the strings are the FMU's arguments to the logger and the C formatter's
    // buffer, valid for this call.
    let record = unsafe {
        LogRecord {
            instance_name: opt_string(instance_name),
            status,
            category: opt_string(category),
            message: opt_string(message).unwrap_or_default(),
            message_is_null: message.is_null(),
            format_safe: format_safe != 0,
            formatted: opt_string(formatted),
        }
    };
    let key = env as usize;
    let mut all = lock(&RECORDS);
    match all.get_mut(&key) {
        Some(list) => list.push(record),
        None => lock(&STRAY).push((key, record)),
    }
}

fn install_sink() {
    static ONCE: OnceLock<()> = OnceLock::new();
    // SAFETY: registers a function pointer that lives for the whole process.
    ONCE.get_or_init(|| unsafe { it_logger_set_sink(sink) });
}

/// A destination for log records, identified by the address of a private allocation that
/// is passed to the FMU as `componentEnvironment`.
pub struct LogSink {
    key: Box<u64>,
}

impl Default for LogSink {
    fn default() -> Self {
        Self::new()
    }
}

impl LogSink {
    pub fn new() -> Self {
        install_sink();
        let key = Box::new(0x4954_4c4f_4753_494e_u64);
        lock(&RECORDS).insert(&*key as *const u64 as usize, Vec::new());
        LogSink { key }
    }

    /// The `componentEnvironment` to hand to the FMU.
    pub fn env(&self) -> *mut c_void {
        (&*self.key as *const u64).cast_mut().cast()
    }

    /// Everything recorded so far.
    pub fn records(&self) -> Vec<LogRecord> {
        lock(&RECORDS).get(&(self.env() as usize)).cloned().unwrap_or_default()
    }

    /// Everything recorded so far, and clears the list.
    pub fn take(&self) -> Vec<LogRecord> {
        lock(&RECORDS).get_mut(&(self.env() as usize)).map(std::mem::take).unwrap_or_default()
    }
}

impl Drop for LogSink {
    fn drop(&mut self) {
        lock(&RECORDS).remove(&(self.env() as usize));
    }
}

/// Records that arrived with a `componentEnvironment` of no live [`LogSink`] (NULL included):
/// (pointer value, record). Not cleared.
pub fn stray_records() -> Vec<(usize, LogRecord)> {
    lock(&STRAY).clone()
}

/// The recording logger as an `fmi2CallbackLogger`.
pub fn recording_logger() -> fmi2CallbackLogger {
    Some(it_recording_logger)
}

/// `fmi2CallbackFunctions` with the recording logger, `calloc`/`free` and `sink` as the
/// environment.
pub fn callbacks(sink: &LogSink) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: recording_logger(),
        allocateMemory: Some(calloc),
        freeMemory: Some(free),
        stepFinished: None,
        componentEnvironment: sink.env(),
    }
}

// ---- the fmi crate's logger -----------------------------------------------------------------

/// One record forwarded by fmi-sys's logger to the `log` crate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FmiLogRecord {
    pub level: log::Level,
    pub message: String,
}

/// A `log::Log` that keeps every record, by target (fmi-sys uses the instance name).
pub struct FmiLogCapture {
    records: Mutex<BTreeMap<String, Vec<FmiLogRecord>>>,
}

static FMI_LOG: FmiLogCapture = FmiLogCapture { records: Mutex::new(BTreeMap::new()) };

impl log::Log for FmiLogCapture {
    fn enabled(&self, _metadata: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() != Some("logger") {
            return; // not from fmi-sys's callback
        }
        let entry = FmiLogRecord { level: record.level(), message: record.args().to_string() };
        lock(&self.records).entry(record.target().to_string()).or_default().push(entry);
    }

    fn flush(&self) {}
}

impl FmiLogCapture {
    /// Installs the capture as the process's logger (once; later calls do nothing).
    pub fn install() {
        static ONCE: OnceLock<()> = OnceLock::new();
        ONCE.get_or_init(|| {
            if log::set_logger(&FMI_LOG).is_ok() {
                log::set_max_level(log::LevelFilter::Trace);
            }
        });
    }

    /// Takes the records of one instance name.
    pub fn take(instance_name: &str) -> Vec<FmiLogRecord> {
        lock(&FMI_LOG.records).remove(instance_name).unwrap_or_default()
    }
}

/// What is wrong with a record of the recording logger, if anything: the rules every log
/// call of this project's FMUs must follow (non-NULL declared category, the category that
/// matches an error or warning status, a non-NULL message that is a safe printf format
/// below FMPy's 2048-byte buffer, the instance name handed back).
pub fn record_problem(r: &LogRecord, instance_name: &str) -> Option<String> {
    let expected_category = match r.status {
        3 | 4 => Some("logStatusError"),
        // fmi2Discard (a status query the FMU cannot answer) is logged as a warning.
        1 | 2 => Some("logStatusWarning"),
        _ => None,
    };
    if !r.category_declared() {
        Some(format!("undeclared or NULL category (declared: {DECLARED_CATEGORIES:?}): {r:?}"))
    } else if r.message_is_null {
        Some(format!("NULL message: {r:?}"))
    } else if !r.format_safe {
        Some(format!("unescaped % in the message (the host formats it with vsnprintf): {r:?}"))
    } else if r.message.len() >= 2048 {
        Some(format!("message of {} bytes (FMPy's buffer is 2048)", r.message.len()))
    } else if r.instance_name.as_deref() != Some(instance_name) {
        Some(format!("instanceName not handed back (expected {instance_name:?}): {r:?}"))
    } else if expected_category.is_some() && r.category.as_deref() != expected_category {
        Some(format!("status {} logged under category {:?}: {r:?}", r.status, r.category))
    } else {
        None
    }
}
