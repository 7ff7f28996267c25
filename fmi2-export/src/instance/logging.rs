//! Logging: the categories every modelDescription declares ([`LOG_CATEGORIES`]), where an
//! instance's messages go ([`LogSink`]), which are passed on (`fmi2SetDebugLogging`), and the
//! messages a model logged during a call.

use super::Instance;
use crate::model::{Level, Model};
use fmi2_spec::Status;

/// Log categories this glue declares (`<LogCategories>` of every modelDescription).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Informational messages of the model"),
    ("logStatusWarning", "Messages of calls that return fmi2Warning"),
    ("logStatusError", "Messages of calls that return fmi2Error"),
    ("logAll", "All of the above"),
];
/// Indices into [`LOG_CATEGORIES`].
pub(super) const CAT_EVENTS: usize = 0;
pub(super) const CAT_WARNING: usize = 1;
pub(super) const CAT_ERROR: usize = 2;

/// Where an instance's log messages go.
pub enum LogSink {
    /// Kept in memory (Rust use and tests): see [`Instance::log_messages`].
    Memory(Vec<(Status, String, String)>),
    /// Forwarded to a callback `(status, category, message)` (the C layer's fmi2CallbackLogger).
    Callback(Box<dyn FnMut(Status, &str, &str) + Send>),
}

impl<M: Model> Instance<M> {
    /// Messages logged so far, when the sink is [`LogSink::Memory`] (else empty).
    pub fn log_messages(&self) -> &[(Status, String, String)] {
        match &self.sink {
            LogSink::Memory(v) => v,
            LogSink::Callback(_) => &[],
        }
    }

    /// Pass a message to the sink: errors always, anything else if its category is on.
    pub(super) fn emit(&mut self, status: Status, category: usize, message: &str) {
        let always = matches!(status, Status::Error | Status::Fatal);
        if !always && !self.categories_on[category] {
            return;
        }
        let cat = LOG_CATEGORIES[category].0;
        match &mut self.sink {
            LogSink::Memory(v) => v.push((status, cat.to_string(), message.to_string())),
            LogSink::Callback(f) => f(status, cat, message),
        }
    }

    /// Forward what the model logged during a call; `Warning` if it warned.
    pub(super) fn flush_model_messages(&mut self) -> Status {
        let mut status = Status::Ok;
        let msgs: Vec<(Level, String)> = if self.ctx.messages().is_empty() {
            return Status::Ok;
        } else {
            self.ctx.take_messages().collect()
        };
        for (level, msg) in msgs {
            match level {
                Level::Info => self.emit(Status::Ok, CAT_EVENTS, &msg),
                Level::Warning => {
                    status = Status::Warning;
                    self.emit(Status::Warning, CAT_WARNING, &msg)
                }
            }
        }
        status
    }

    /// `fmi2SetDebugLogging`. An empty category list switches all categories.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Status {
        let r = (|| {
            if categories.is_empty() {
                self.categories_on = [logging_on; 3];
                return Ok(Status::Ok);
            }
            for c in categories {
                match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                    Some(3) => self.categories_on = [logging_on; 3],
                    Some(i) => self.categories_on[i] = logging_on,
                    None => {
                        return Err(format!(
                            "unknown log category '{c}' (known: {})",
                            LOG_CATEGORIES.iter().map(|c| c.0).collect::<Vec<_>>().join(", ")
                        ))
                    }
                }
            }
            Ok(Status::Ok)
        })();
        self.finish("fmi2SetDebugLogging", r)
    }
}
