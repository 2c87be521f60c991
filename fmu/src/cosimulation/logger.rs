//! An instance's log: the importer's logger callbacks of both versions, and the categories.

use super::state::Status;
use std::ffi::{c_char, c_void, CString};

/// The log categories every model offers, with what they carry: the one table the model
/// description and the logger (which indexes it by [`Category`]) read.
pub const LOG_CATEGORIES: [(&std::ffi::CStr, &str); 4] = [
    (c"logEvents", "Calls that change the instance's state"),
    (
        c"logStatusWarning",
        "Calls that returned fmi2Warning or fmi2Discard",
    ),
    (
        c"logStatusError",
        "Calls that returned fmi2Error, with the reason",
    ),
    (c"logAll", "Every message"),
];

/// The log categories, indices into [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// `logEvents`: calls that change the instance's state.
    Events = 0,
    /// `logStatusWarning`: calls that returned Warning or Discard.
    StatusWarning = 1,
    /// `logStatusError`: calls that returned Error, with the reason.
    StatusError = 2,
    /// `logAll`: every message.
    All = 3,
}

/// `fmi2CallbackLogger`: environment, instance name, status, category, printf-style message
/// and its arguments.
pub type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);
/// `fmi3LogMessageCallback`: instance environment, status, category, message.
pub type Fmi3Logger = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

/// Where log messages go: FMI 2.0's printf-style callback with the instance name, or FMI
/// 3.0's (which may be absent).
pub enum Sink {
    /// The `logger` of FMI 2.0's `fmi2CallbackFunctions`.
    Fmi2 {
        /// The importer's logger.
        callback: Fmi2Logger,
        /// `componentEnvironment`, passed back to the logger.
        environment: *mut c_void,
        /// The instance name, passed to the logger.
        name: CString,
    },
    /// FMI 3.0's `logMessage`.
    Fmi3 {
        /// The importer's logger, if it gave one.
        callback: Option<Fmi3Logger>,
        /// `instanceEnvironment`, passed back to the logger.
        environment: *mut c_void,
    },
}

/// An instance's log: where messages go and which categories are on.
pub struct Logger {
    /// Where messages go.
    pub sink: Sink,
    /// Whether each [`Category`] (by index) is logged.
    pub enabled: [bool; 4],
}

impl Logger {
    /// Without logging on, rejected calls still say why (the master can switch that off).
    pub fn new(sink: Sink, logging_on: bool) -> Logger {
        Logger {
            sink,
            enabled: [logging_on, true, true, logging_on],
        }
    }

    /// Sends `message` to the importer's logger if `category` (or `logAll`) is on.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !(self.enabled[category as usize] || self.enabled[Category::All as usize]) {
            return;
        }
        let text = CString::new(message.replace('\0', " ")).expect("NULs were replaced");
        let category = LOG_CATEGORIES[category as usize].0.as_ptr();
        match &self.sink {
            // The message goes in as the argument of "%s", so a '%' in it is never a directive.
            Sink::Fmi2 {
                callback,
                environment,
                name,
            } => {
                // SAFETY: `callback` is the importer's fmi2CallbackLogger, which fmi2Instantiate's
                // contract keeps callable, with its componentEnvironment, while this logger
                // lives; every string is a live NUL-terminated CStr (the owned name and text, a
                // static category name, the literal "%s"), and the one variadic argument is the
                // `const char*` that "%s" reads.
                unsafe {
                    callback(
                        *environment,
                        name.as_ptr(),
                        status,
                        category,
                        c"%s".as_ptr(),
                        text.as_ptr(),
                    )
                }
            }
            Sink::Fmi3 {
                callback: Some(callback),
                environment,
            } => {
                // SAFETY: `callback` is the importer's fmi3LogMessageCallback, which the contract
                // of the fmi3Instantiate* function that made this logger keeps callable, with its
                // instanceEnvironment, while this logger lives; the category and message are
                // live NUL-terminated CStrs.
                unsafe { callback(*environment, status, category, text.as_ptr()) }
            }
            Sink::Fmi3 { callback: None, .. } => {}
        }
    }

    /// Logs `function: message` under `logStatusError` and returns Error.
    pub fn error(&self, function: &str, message: &str) -> Status {
        self.log(
            Status::Error,
            Category::StatusError,
            &format!("{function}: {message}"),
        );
        Status::Error
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_category_indexes_its_name_in_the_one_table() {
        let names: Vec<&str> = [
            Category::Events,
            Category::StatusWarning,
            Category::StatusError,
            Category::All,
        ]
        .iter()
        .map(|&c| LOG_CATEGORIES[c as usize].0.to_str().unwrap())
        .collect();
        assert_eq!(
            names,
            ["logEvents", "logStatusWarning", "logStatusError", "logAll"]
        );
        assert_eq!(LOG_CATEGORIES.len(), Category::All as usize + 1);
    }
}
