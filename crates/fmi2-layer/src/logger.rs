//! Forwards messages to the importer's `fmi2CallbackLogger`, by log category.
//!
//! Messages with a status other than fmi2OK (the categories `logStatusWarning`,
//! `logStatusDiscard`, `logStatusError`, `logStatusFatal`) are always passed on,
//! whatever `loggingOn` or fmi2SetDebugLogging say, as the Reference FMUs do: a
//! refused value or a discarded step always says why, also after an importer
//! switched "all categories" off (fmpy and others do that to silence debug output).
//! The debug categories (`logEvents`, `logCalls`) follow `loggingOn` and
//! fmi2SetDebugLogging (no categories named: all of them).

use fmi_sys::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use std::ffi::CString;

use super::Status;

pub use super::log_categories::*;

pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    /// (category, on)
    enabled: Vec<(String, bool)>,
}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

impl Logger {
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        categories: &[(&str, &str)],
        logging_on: bool,
    ) -> Logger {
        let mut enabled: Vec<(String, bool)> =
            categories.iter().map(|(c, _)| (c.to_string(), !matches!(*c, LOG_EVENTS | LOG_CALLS) || logging_on)).collect();
        for c in CATEGORIES {
            if !enabled.iter().any(|(n, _)| n == c) {
                enabled.push((c.to_string(), !matches!(c, LOG_EVENTS | LOG_CALLS) || logging_on));
            }
        }
        Logger { callback, environment, instance_name: c_text(instance_name), enabled }
    }

    /// A logger that goes nowhere (for unit tests of a model).
    pub fn silent() -> Logger {
        Logger::new(None, std::ptr::null_mut(), "test", &[], false)
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// Whether a category is switched on (for fmi2OK messages; the status
    /// categories are reported whatever this says).
    pub fn is_enabled(&self, category: &str) -> bool {
        self.enabled.iter().any(|(c, on)| c == category && *on)
    }

    /// fmi2SetDebugLogging: no categories = all of them; an unknown name is an error.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        if categories.is_empty() {
            for (_, e) in self.enabled.iter_mut() {
                *e = on;
            }
            return Ok(());
        }
        if let Some(bad) = categories.iter().find(|c| !self.enabled.iter().any(|(n, _)| n == *c)) {
            let known: Vec<&str> = self.enabled.iter().map(|(n, _)| n.as_str()).collect();
            return Err(format!("unknown log category {bad:?}: the categories are {}", known.join(", ")));
        }
        for (n, e) in self.enabled.iter_mut() {
            if categories.iter().any(|c| c == n) {
                *e = on;
            }
        }
        Ok(())
    }

    /// Logs under `category` if it is on; a status other than fmi2OK always.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        if status == Status::Ok && !self.is_enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let category = c_text(category);
        let message = c_text(&super::text::cap(message));
        // The logger is printf-like: pass the text as an argument of "%s" so that a
        // '%' in a message (a file name, say) is printed, not interpreted.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status.to_c(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    /// Logs a failure under its status category.
    pub fn status(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok => LOG_EVENTS,
            Status::Warning => LOG_STATUS_WARNING,
            Status::Discard => LOG_STATUS_DISCARD,
            Status::Error => LOG_STATUS_ERROR,
            Status::Fatal => LOG_STATUS_FATAL,
        };
        self.log(status, category, message);
    }

    pub fn error(&self, message: &str) {
        self.status(Status::Error, message);
    }

    /// Initialization, retries, restores (debug category `logEvents`).
    pub fn event(&self, message: &str) {
        self.log(Status::Ok, LOG_EVENTS, message);
    }

    /// One FMI call (debug category `logCalls`); the text is only built when it is on.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.callback.is_some() && self.is_enabled(LOG_CALLS) {
            self.log(Status::Ok, LOG_CALLS, &message());
        }
    }
}
