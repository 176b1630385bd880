//! The importer's `logMessage` callback, with the categories it enabled
//! (`loggingOn`, `fmi3SetDebugLogging`). Messages follow the standard's rules: `#` is
//! escaped as `##` (a `#` starts a value reference), no trailing line break, no call when
//! logging is off.

use crate::description::LOG_CATEGORIES;
use crate::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};
use std::ffi::CString;

/// Where messages go.
#[derive(Clone, Copy, Debug)]
pub struct Logger {
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    enabled: [bool; LOG_CATEGORIES.len()],
}

/// A log category, by its index in [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// `logEvents`.
    Events = 0,
    /// `logStatusError`.
    Error = 1,
}

impl Logger {
    /// The callback `callback` with `environment`, every category on or off.
    pub fn new(
        callback: fmi3LogMessageCallback,
        environment: fmi3InstanceEnvironment,
        on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            enabled: [on; LOG_CATEGORIES.len()],
        }
    }

    /// `fmi3SetDebugLogging`: `on` for the categories named (every one when `names` is
    /// empty); an unknown name is an error naming it and the known ones.
    pub fn set(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        for n in names {
            let Some(i) = LOG_CATEGORIES.iter().position(|(c, _)| c == n) else {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                return Err(format!(
                    "unknown log category `{n}` (this FMU has {})",
                    known.join(", ")
                ));
            };
            self.enabled[i] = on;
        }
        Ok(())
    }

    /// True when messages of `category` are sent.
    pub fn enabled(&self, category: Category) -> bool {
        self.callback.is_some() && self.enabled[category as usize]
    }

    /// Send `message` with `status` in `category`, if that category is on.
    pub fn log(&self, status: fmi3Status, category: Category, message: &str) {
        if self.enabled(category) {
            self.send(status, category, message);
        }
    }

    /// Send `message` whatever the categories say (an instantiation that fails, which the
    /// standard requires to be reported).
    pub fn send(&self, status: fmi3Status, category: Category, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let text = message.trim_end().replace('#', "##").replace('\0', " ");
        let (Ok(text), Ok(cat)) = (
            CString::new(text),
            CString::new(LOG_CATEGORIES[category as usize].0),
        ) else {
            return;
        };
        // SAFETY: the importer's callback, with the environment it gave and strings that
        // live until it returns (it must copy what it keeps).
        unsafe { callback(self.environment, status, cat.as_ptr(), text.as_ptr()) }
    }
}
