//! The adapter from the runtime's [`Logger`] to the host's `fmi2CallbackLogger`.

use std::ffi::{CStr, CString};

use super::types::*;
use super::types3::*;
use crate::instance::Status;
use crate::logging::{Logger, escape_percent};
use crate::vars::Category;

/// The declared log categories as C strings (same order as [`crate::vars::LOG_CATEGORIES`]).
pub(super) const CATEGORY_CSTR: [&CStr; 4] = [c"logStatusError", c"logStatusWarning", c"logEvents", c"logCalls"];

/// The host's logger callback, with the environment pointer and the instance name it gets
/// back on every call (cppfmu#5; the callbacks struct itself is not kept: fmi-standard#1923).
pub(super) struct CLogger {
    pub(super) logger:
        unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
    pub(super) env: fmi2ComponentEnvironment,
    pub(super) name: CString,
}

// SAFETY: the standard allows an instance to be used from different threads as long as
// calls are not concurrent; the host's logger and environment pointer are then used from
// whichever thread calls, which is what the host agreed to by handing them over.
unsafe impl Send for CLogger {}

impl Logger for CLogger {
    fn log(&self, status: Status, category: Category, message: &str) {
        // Interior NULs were replaced by escape_percent, so CString::new cannot fail.
        let Ok(msg) = CString::new(escape_percent(message)) else { return };
        let cat = CATEGORY_CSTR[category as usize];
        // SAFETY: the pointer came from the host's fmi2CallbackFunctions; all string
        // arguments are valid NUL-terminated strings that outlive the call, the category
        // is never NULL and declared, and `%` is escaped so the host's vsnprintf reads no
        // variadic arguments.
        unsafe { (self.logger)(self.env, self.name.as_ptr(), status as fmi2Status, cat.as_ptr(), msg.as_ptr()) }
    }
}

/// The host's `fmi3LogMessageCallback` with its `instanceEnvironment`. FMI 3.0 messages are
/// plain strings (no format, so no `%` escaping); interior NULs are replaced.
pub(super) struct C3Logger {
    pub(super) logger: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
    pub(super) env: fmi3InstanceEnvironment,
}

// SAFETY: as for [`CLogger`]: the standard allows an instance to be used from different
// threads as long as calls are not concurrent.
unsafe impl Send for C3Logger {}

impl Logger for C3Logger {
    fn log(&self, status: Status, category: Category, message: &str) {
        let Ok(msg) = CString::new(message.replace('\0', "\\0")) else { return };
        let cat = CATEGORY_CSTR[category as usize];
        // SAFETY: the pointer came from the host's fmi3Instantiate* call; both strings are
        // valid NUL-terminated strings that outlive the call, the category is declared.
        unsafe { (self.logger)(self.env, status as fmi3Status, cat.as_ptr(), msg.as_ptr()) }
    }
}
