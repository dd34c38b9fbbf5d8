//! Log categories and the call into the importer's logger: FMI 2.0's `fmi2CallbackLogger`
//! (variadic, the message a printf format) or FMI 3.0's `fmi3LogMessageCallback`.

use crate::fmi2::{Status, fmi2CallbackLogger};
use crate::fmi3::fmi3LogMessageCallback;
use crate::state_machine::Version;
use std::ffi::{CStr, CString, c_void};

/// The `<LogCategories>` of the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Every call that returns fmi2Error or fmi2Fatal, with the reason.
    StatusError,
    /// Calls that return fmi2Warning or fmi2Discard, with the reason.
    StatusWarning,
    /// Every event of the model (start, hand-over, mode switch, deposit) with its time.
    Events,
    /// Validity warnings (docs/model.md section 7): the run goes on, but the similarity assumptions fail.
    Validity,
}

impl Category {
    pub const ALL: [Category; 4] =
        [Category::StatusError, Category::StatusWarning, Category::Events, Category::Validity];

    pub fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusWarning => "logStatusWarning",
            Category::Events => "logEvents",
            Category::Validity => "logValidity",
        }
    }

    /// What the category logs, with the status names of version `v`.
    pub fn description(self, v: Version) -> String {
        let p = match v {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        };
        match self {
            Category::StatusError => {
                format!("calls that return {p}Error or {p}Fatal, with the reason (on unless switched off)")
            }
            Category::StatusWarning => format!("calls that return {p}Discard, with the reason"),
            Category::Events => {
                "model events: start from rest, series hand-over, mode switches, deposit, with their times".into()
            }
            Category::Validity => {
                "validity warnings: the similarity assumptions (docs/model.md section 7) fail, the run goes on".into()
            }
        }
    }

    pub fn from_name(s: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == s)
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Which categories are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Flags([bool; 4]);

impl Flags {
    /// The categories at instantiation: errors always, the rest when `loggingOn` was true.
    pub fn at_instantiation(logging_on: bool) -> Flags {
        let mut f = Flags([logging_on; 4]);
        f.set(Category::StatusError, true);
        f
    }
    pub fn all(on: bool) -> Flags {
        Flags([on; 4])
    }
    pub fn set(&mut self, c: Category, on: bool) {
        self.0[c.index()] = on;
    }
    pub fn on(&self, c: Category) -> bool {
        self.0[c.index()]
    }
}

/// The importer's logging function, of either version.
#[derive(Debug, Clone, Copy)]
pub enum Callback {
    Fmi2(fmi2CallbackLogger),
    Fmi3(fmi3LogMessageCallback),
}

/// The importer's logger, its environment and the instance name.
#[derive(Debug)]
pub struct Logger {
    pub callback: Callback,
    pub env: *mut c_void,
    pub instance_name: CString,
    pub flags: Flags,
}

/// A C string of `msg` with `%` doubled (the logger's message is a printf format) and interior
/// NULs replaced.
pub fn c_message(msg: &str) -> CString {
    let escaped = msg.replace('%', "%%").replace('\0', "\\0");
    CString::new(escaped).unwrap_or_default()
}

impl Logger {
    /// Logs `msg` when category `cat` is on.
    pub fn log(&self, status: Status, cat: Category, msg: &str) {
        if self.flags.on(cat) {
            Self::send(self.callback, self.env, &self.instance_name, status, cat, msg);
        }
    }

    /// Calls the logger directly (also before an instance exists).
    #[allow(clippy::not_unsafe_ptr_arg_deref)] // `env` is opaque here: only handed back to the importer
    pub fn send(callback: Callback, env: *mut c_void, name: &CStr, status: Status, cat: Category, msg: &str) {
        let c = CString::new(cat.name()).unwrap_or_default();
        match callback {
            Callback::Fmi2(Some(f)) => {
                let m = c_message(msg);
                // SAFETY: the importer gave us this logger for this purpose; every string is
                // NUL-terminated and outlives the call.
                unsafe { f(env, name.as_ptr(), status.code(), c.as_ptr(), m.as_ptr()) };
            }
            Callback::Fmi3(Some(f)) => {
                // FMI 3.0's message is plain text, with `#` the escape of value references.
                let m = CString::new(msg.replace('#', "##").replace('\0', "\\0")).unwrap_or_default();
                // SAFETY: as above.
                unsafe { f(env, status.code(), c.as_ptr(), m.as_ptr()) };
            }
            Callback::Fmi2(None) | Callback::Fmi3(None) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_safe_printf_formats() {
        assert_eq!(c_message("50% done").to_str().unwrap(), "50%% done");
        assert_eq!(c_message("a\0b").to_str().unwrap(), "a\\0b");
    }

    #[test]
    fn errors_are_on_at_instantiation() {
        let f = Flags::at_instantiation(false);
        assert!(f.on(Category::StatusError));
        assert!(!f.on(Category::Events));
        assert!(Flags::at_instantiation(true).on(Category::Validity));
        assert_eq!(Category::from_name("logEvents"), Some(Category::Events));
        assert_eq!(Category::from_name("nope"), None);
    }
}
