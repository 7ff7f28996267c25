//! The co-simulation slave interface the master drives: implemented by an imported FMU
//! instance ([`crate::fmu::FmuInstance`], through the C ABI) and by the model crates linked
//! directly ([`fmi2_export::Instance`], the monolithic path). The same master code drives both.
//!
//! Calls take batches of value references and preallocated slices. A successful call returns
//! `Ok(Status::Ok)` or `Ok(Status::Warning)`; anything else is an [`Error::FmuCall`] that
//! quotes the instance's log.

use crate::error::{Error, LogLines, Result};
use fmi2_export::{Instance, LogSink, Model, Status};
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

/// One log message of an instance.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    pub status: i32,
    pub category: String,
    pub message: String,
}

impl std::fmt::Display for LogLine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}] {}: {}", crate::error::status_name(self.status), self.category, self.message)
    }
}

/// At most this many log lines are kept per instance (the oldest are dropped), so an FMU
/// that logs every step cannot grow memory without bound.
pub const LOG_CAPACITY: usize = 200;

/// A bounded, shared log buffer (the logger callback writes, the slave reads).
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
                category: "fescycle".into(),
                message: format!("({} earlier log lines dropped)", self.dropped),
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

pub type SharedLog = Arc<Mutex<LogBuffer>>;

/// Take the lines of a shared log as text for an error message.
pub fn take_lines(log: &SharedLog) -> LogLines {
    let lines = log.lock().map(|mut l| l.take()).unwrap_or_default();
    LogLines(lines.iter().map(|l| l.to_string()).collect())
}

/// An FMI 2.0 Co-Simulation slave, as the master sees it.
pub trait Slave: Send {
    /// The instance name (as given at instantiation).
    fn instance_name(&self) -> &str;
    /// `fmi2SetupExperiment` (no tolerance).
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<Status>;
    fn enter_initialization_mode(&mut self) -> Result<Status>;
    fn exit_initialization_mode(&mut self) -> Result<Status>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status>;
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status>;
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status>;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Status>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Status>;
    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<Status>;
    /// `fmi2Reset`: back to the instantiated state, for another run with the same instance.
    fn reset(&mut self) -> Result<Status>;
    fn terminate(&mut self) -> Result<Status>;
    /// The log lines collected since the last call.
    fn take_log(&mut self) -> Vec<LogLine>;
}

/// Map a status to `Ok` (Ok, Warning) or an [`Error::FmuCall`] with the instance's log.
pub(crate) fn check(
    status: Status,
    instance: &str,
    function: &'static str,
    time: Option<f64>,
    log: &SharedLog,
) -> Result<Status> {
    if status.is_success() {
        Ok(status)
    } else {
        Err(Error::FmuCall { instance: instance.to_string(), function, status, time, log: take_lines(log) })
    }
}

/// A model crate linked directly: [`fmi2_export::Instance`] with its log in a [`LogBuffer`].
pub struct Linked<M: Model> {
    inst: Instance<M>,
    log: SharedLog,
    name: String,
}

impl<M: Model> Linked<M> {
    /// A new instance (logging of informational messages off, as for the FMU path).
    pub fn new(name: &str) -> Self {
        let log: SharedLog = Arc::default();
        let sink_log = log.clone();
        let sink = LogSink::Callback(Box::new(move |status: Status, category: &str, message: &str| {
            if let Ok(mut l) = sink_log.lock() {
                l.push(LogLine { status: status as i32, category: category.to_string(), message: message.to_string() });
            }
        }));
        Linked { inst: Instance::with_sink(name, None, sink, false), log, name: name.to_string() }
    }
    /// The wrapped instance.
    pub fn instance(&self) -> &Instance<M> {
        &self.inst
    }
}

impl<M: Model> Slave for Linked<M> {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<Status> {
        let s = self.inst.setup_experiment(start_time, stop_time);
        check(s, &self.name, "fmi2SetupExperiment", None, &self.log)
    }
    fn enter_initialization_mode(&mut self) -> Result<Status> {
        let s = self.inst.enter_initialization_mode();
        check(s, &self.name, "fmi2EnterInitializationMode", None, &self.log)
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        let s = self.inst.exit_initialization_mode();
        check(s, &self.name, "fmi2ExitInitializationMode", None, &self.log)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        let s = self.inst.set_real(vrs, values);
        check(s, &self.name, "fmi2SetReal", None, &self.log)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        let s = self.inst.set_integer(vrs, values);
        check(s, &self.name, "fmi2SetInteger", None, &self.log)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        let s = self.inst.set_boolean(vrs, values);
        check(s, &self.name, "fmi2SetBoolean", None, &self.log)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        let s = self.inst.set_string(vrs, values);
        check(s, &self.name, "fmi2SetString", None, &self.log)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status> {
        let s = self.inst.get_real(vrs, out);
        check(s, &self.name, "fmi2GetReal", None, &self.log)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Status> {
        let s = self.inst.get_integer(vrs, out);
        check(s, &self.name, "fmi2GetInteger", None, &self.log)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Status> {
        let s = self.inst.get_boolean(vrs, out);
        check(s, &self.name, "fmi2GetBoolean", None, &self.log)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        let s = self.inst.do_step(t, h);
        if s == Status::Ok {
            return Ok(s);
        }
        check(s, &self.name, "fmi2DoStep", Some(t), &self.log)
    }
    fn reset(&mut self) -> Result<Status> {
        let s = self.inst.reset();
        check(s, &self.name, "fmi2Reset", None, &self.log)
    }
    fn terminate(&mut self) -> Result<Status> {
        let s = self.inst.terminate();
        check(s, &self.name, "fmi2Terminate", None, &self.log)
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        self.log.lock().map(|mut l| l.take()).unwrap_or_default()
    }
}

/// The project's models by modelIdentifier, for the monolithic path.
pub fn linked_model_info(model_identifier: &str) -> Option<crate::model_info::ModelInfo> {
    use crate::model_info::ModelInfo;
    Some(match model_identifier {
        "fes_bike" => ModelInfo::from_model::<fmu_bike::fmu::BikeFmu>(),
        "fes_muscle" => ModelInfo::from_model::<fmu_muscle::fmu::MuscleFmu>(),
        "fes_controller" => ModelInfo::from_model::<fmu_controller::fmu::ControllerFmu>(),
        _ => return None,
    })
}

/// A linked (monolithic) instance of one of the project's models.
pub fn linked_slave(model_identifier: &str, instance_name: &str) -> Option<Box<dyn Slave>> {
    Some(match model_identifier {
        "fes_bike" => Box::new(Linked::<fmu_bike::fmu::BikeFmu>::new(instance_name)),
        "fes_muscle" => Box::new(Linked::<fmu_muscle::fmu::MuscleFmu>::new(instance_name)),
        "fes_controller" => Box::new(Linked::<fmu_controller::fmu::ControllerFmu>::new(instance_name)),
        _ => return None,
    })
}
