//! What an instance logs: the logger callback of [`crate::FmuInstance`] writes into a
//! bounded [`LogBuffer`], and failed calls quote it.

use crate::error::LogLines;
use fmi2_spec::types::status_name;
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

/// One log message of an instance.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    /// The `fmi2Status` (`fmi3Status`) the FMU logged with.
    pub status: i32,
    pub category: String,
    pub message: String,
    /// Logged by an FMI 3.0 FMU: the status is named `fmi3...`.
    pub fmi3: bool,
}

impl std::fmt::Display for LogLine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let status = if self.fmi3 { fmi3_spec::c::status_name(self.status) } else { status_name(self.status) };
        write!(f, "[{status}] {}: {}", self.category, self.message)
    }
}

/// At most this many log lines are kept per instance (the oldest are dropped), so an FMU
/// that logs every step cannot grow memory without bound.
pub const LOG_CAPACITY: usize = 200;

/// A bounded log buffer (the logger callback writes, the importer reads).
#[derive(Default)]
pub struct LogBuffer {
    lines: VecDeque<LogLine>,
    dropped: usize,
}

impl LogBuffer {
    pub fn push(&mut self, line: LogLine) {
        if self.lines.len() == LOG_CAPACITY {
            self.lines.pop_front();
            self.dropped += 1;
        }
        self.lines.push_back(line);
    }
    /// Take everything logged so far (with a first line saying how many were dropped).
    pub fn take(&mut self) -> Vec<LogLine> {
        let mut out = Vec::with_capacity(self.lines.len() + 1);
        if self.dropped > 0 {
            out.push(LogLine {
                status: 0,
                category: "importer".into(),
                message: format!("({} earlier log lines dropped)", self.dropped),
                fmi3: false,
            });
            self.dropped = 0;
        }
        out.extend(self.lines.drain(..));
        out
    }
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty() && self.dropped == 0
    }
}

/// A log buffer shared between the logger callback and its instance.
pub type SharedLog = Arc<Mutex<LogBuffer>>;

/// Take the lines of a shared log as text for an error message.
pub fn take_lines(log: &SharedLog) -> LogLines {
    let lines = log.lock().map(|mut l| l.take()).unwrap_or_default();
    LogLines(lines.iter().map(|l| l.to_string()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_buffer_is_bounded_and_says_what_it_dropped() {
        let mut b = LogBuffer::default();
        for k in 0..LOG_CAPACITY + 5 {
            b.push(LogLine { status: 1, category: "c".into(), message: k.to_string(), fmi3: false });
        }
        let lines = b.take();
        assert_eq!(lines.len(), LOG_CAPACITY + 1);
        assert_eq!(lines[0].message, "(5 earlier log lines dropped)");
        assert_eq!(lines[1].message, "5");
        assert_eq!(lines[1].to_string(), "[fmi2Warning] c: 5");
        assert!(b.is_empty());
    }
}
