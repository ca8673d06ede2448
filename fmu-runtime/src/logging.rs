//! Logging through the host's callback only.
//!
//! The instance never prints. Messages go to a [`Logger`] (in the C ABI, a wrapper of the
//! host's `fmi2CallbackLogger`, see [`crate::ffi`]); the FMU filters by category and by
//! `loggingOn`, as the host does not (FMPy#538).

use crate::vars::{Category, LOG_CATEGORIES};

/// FMI 2.0 status codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// Where log messages go. Implemented by the C ABI wrapper and by test loggers.
pub trait Logger: Send {
    /// Delivers one message. `message` is plain text; the C wrapper escapes `%`.
    fn log(&self, status: Status, category: Category, message: &str);
}

/// A logger that drops everything (a host that passed no logger callback).
#[derive(Debug, Default)]
pub struct NullLogger;

impl Logger for NullLogger {
    fn log(&self, _status: Status, _category: Category, _message: &str) {}
}

/// Which categories are enabled, and whether debug logging is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogFilter {
    pub logging_on: bool,
    pub enabled: [bool; LOG_CATEGORIES.len()],
}

impl LogFilter {
    /// The filter after `fmi2Instantiate(..., loggingOn)`: all categories enabled.
    pub fn new(logging_on: bool) -> Self {
        Self { logging_on, enabled: [true; LOG_CATEGORIES.len()] }
    }

    /// Whether a message of this status and category reaches the host. Errors and
    /// warnings always do (they explain a failing call even with logging off); everything
    /// else only with logging on and its category enabled.
    pub fn passes(&self, status: Status, category: Category) -> bool {
        if status >= Status::Warning && status != Status::Pending {
            return true;
        }
        self.logging_on && self.enabled[category as usize]
    }

    /// Applies `fmi2SetDebugLogging`. An empty list enables all categories. Unknown names
    /// are refused (the filter is then unchanged) and returned.
    pub fn set(&mut self, logging_on: bool, categories: &[&str]) -> Result<(), String> {
        let mut enabled = [categories.is_empty(); LOG_CATEGORIES.len()];
        for name in categories {
            match LOG_CATEGORIES.iter().position(|c| c.name == *name) {
                Some(i) => enabled[i] = true,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.name).collect();
                    return Err(format!("unknown log category \"{name}\" (declared: {})", known.join(", ")));
                }
            }
        }
        self.logging_on = logging_on;
        self.enabled = enabled;
        Ok(())
    }
}

/// Escapes `%` as `%%`, because hosts pass the message to `vsnprintf` as a format string
/// (FMPy#115), and truncates to keep messages below FMPy's 2048-byte buffer.
pub fn escape_percent(message: &str) -> String {
    const MAX: usize = 1800;
    let mut out = String::with_capacity(message.len() + 8);
    for ch in message.chars() {
        if out.len() >= MAX {
            out.push_str(" [...]");
            break;
        }
        if ch == '%' {
            out.push_str("%%");
        } else if ch == '\0' {
            out.push_str("\\0");
        } else {
            out.push(ch);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_is_doubled_and_nul_removed() {
        assert_eq!(escape_percent("100% of %s\0x"), "100%% of %%s\\0x");
    }

    #[test]
    fn long_messages_are_truncated_below_fmpy_buffer() {
        let long = "%".repeat(5000);
        let e = escape_percent(&long);
        assert!(e.len() < 2048, "{}", e.len());
        assert!(e.ends_with(" [...]"));
    }

    #[test]
    fn filter_rules() {
        let mut f = LogFilter::new(false);
        assert!(f.passes(Status::Error, Category::Calls));
        assert!(f.passes(Status::Warning, Category::Events));
        assert!(!f.passes(Status::Ok, Category::Events));
        f.set(true, &["logEvents"]).unwrap();
        assert!(f.passes(Status::Ok, Category::Events));
        assert!(!f.passes(Status::Ok, Category::Calls));
        f.set(true, &[]).unwrap();
        assert!(f.passes(Status::Ok, Category::Calls));
        let before = f;
        assert!(f.set(true, &["nope"]).unwrap_err().contains("nope"));
        assert_eq!(f, before);
    }
}
