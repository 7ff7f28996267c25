//! The FMI 2.0 Co-Simulation state machine in safe Rust.
//!
//! [`Instance`] is what an `fmi2Component` points to (the C layer in [`crate::ffi`] only
//! converts arguments), and what the orchestrator's monolithic path drives directly. It owns
//! the legal-call checks of FMI 2.0 section 4.2.4, value storage and validation, time
//! bookkeeping of `fmi2DoStep`, logging with categories, reset and FMU state.
//!
//! Every `fmi2Error` puts the instance into the `Error` state (FMI 2.0 section 2.1.3: "the
//! simulation cannot be continued"); from there only getters (for diagnosis),
//! `fmi2SetFMUstate`, `fmi2Reset` and `fmi2FreeInstance` are legal, and `fmi2Reset` makes the
//! instance usable again.
//!
//! This module holds the instance itself, its states and the frame every call runs in (the
//! legal-state check, the model call behind `catch_unwind`, errors into the `Error` state);
//! the calls are grouped by job:
//! - [`lifecycle`]: set-up, initialisation, `fmi2DoStep`, termination, reset;
//! - [`values`]: get and set of the four base types, with the checks on value references,
//!   causality, values (finite, a parameter's range and items, refused at the set call) and
//!   finite outputs;
//! - [`logging`]: the log categories, where messages go ([`LogSink`]), `fmi2SetDebugLogging`;
//! - [`fmu_state`]: saved FMU states ([`Snapshot`]) and their serialisation;
//! - [`status`]: the status family (`fmi2GetRealStatus`, ...).

pub mod fmu_state;
pub mod lifecycle;
pub mod logging;
pub mod status;
pub mod values;

use crate::model::{Context, Model};
use crate::variables::Values;
use logging::CAT_ERROR;
use serde::{Deserialize, Serialize};
use std::panic::{catch_unwind, AssertUnwindSafe};
use values::VarIndex;

pub use fmi2_spec::Status;
pub use fmu_state::Snapshot;
pub use logging::{LogSink, LOG_CATEGORIES};

/// FMI 2.0 Co-Simulation states (section 4.2.4). `stepInProgress`, `stepFailed` and
/// `stepCanceled` never occur: `fmi2DoStep` is synchronous and never returns `fmi2Pending` or
/// `fmi2Discard`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
}

impl State {
    fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::Terminated => "Terminated",
            State::Error => "Error",
        }
    }
}

/// One FMU instance: the FMI 2.0 state machine around a [`Model`].
pub struct Instance<M: Model> {
    name: String,
    state: State,
    start_time: f64,
    time: f64,
    stop_time: Option<f64>,
    values: Values,
    model: M,
    parameters_dirty: bool,
    ctx: Context,
    index: VarIndex,
    sink: LogSink,
    /// Which categories are logged (order of [`LOG_CATEGORIES`] without `logAll`).
    categories_on: [bool; 3],
    /// In Initialization Mode: a parameter or input changed since the outputs were last
    /// computed, so the next get computes them again.
    initial_outputs_stale: bool,
    /// The model asked to end the simulation (fmi2Terminated).
    terminate_requested: bool,
}

type Res = Result<Status, String>;

impl<M: Model> Instance<M> {
    /// An instance that keeps its log in memory (see [`Instance::log_messages`]).
    pub fn new(name: &str) -> Self {
        Self::with_sink(name, None, LogSink::Memory(Vec::new()), true)
    }

    /// An instance with a given resource location, log sink and initial `loggingOn`.
    /// Errors and warnings are always logged; informational messages only with logging on.
    pub fn with_sink(
        name: &str,
        resource_location: Option<&str>,
        sink: LogSink,
        logging_on: bool,
    ) -> Self {
        Instance {
            name: name.to_string(),
            state: State::Instantiated,
            start_time: 0.0,
            time: 0.0,
            stop_time: None,
            values: Values::from_variables(M::VARIABLES),
            model: M::new(),
            parameters_dirty: false,
            ctx: Context::new(name, resource_location),
            index: VarIndex::new::<M>(),
            sink,
            categories_on: [logging_on, true, true],
            initial_outputs_stale: true,
            terminate_requested: false,
        }
    }

    pub fn instance_name(&self) -> &str {
        &self.name
    }

    pub fn state(&self) -> State {
        self.state
    }

    /// Current simulation time (the end of the last completed step).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// All current values, indexed by value reference (read-only).
    pub fn values(&self) -> &Values {
        &self.values
    }

    /// The model (read-only), e.g. for diagnostics in tests.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Log an error from the glue or the model and enter the `Error` state.
    fn fail(&mut self, function: &str, message: &str) -> Status {
        let text = format!("{function}: {message}");
        self.emit(Status::Error, CAT_ERROR, &text);
        self.state = State::Error;
        Status::Error
    }

    /// Turn a result into a status, logging an error (and entering `Error`).
    fn finish(&mut self, function: &str, r: Res) -> Status {
        match r {
            Ok(s) => s,
            Err(msg) => self.fail(function, &msg),
        }
    }

    /// `Ok` in one of the `allowed` states, else the message naming the state and those allowed.
    fn expect_state(&self, allowed: &[State]) -> Result<(), String> {
        if allowed.contains(&self.state) {
            Ok(())
        } else {
            Err(format!(
                "not allowed in state {} (allowed in: {})",
                self.state.name(),
                allowed.iter().map(|s| s.name()).collect::<Vec<_>>().join(", ")
            ))
        }
    }

    /// Run a model callback, catching panics so that none crosses the C ABI.
    fn call_model<F>(&mut self, f: F) -> Result<Status, String>
    where
        F: FnOnce(&mut M, &mut Values, &mut Context) -> Result<(), String>,
    {
        let model = &mut self.model;
        let values = &mut self.values;
        let ctx = &mut self.ctx;
        let r = catch_unwind(AssertUnwindSafe(|| f(model, values, ctx)));
        let warned = self.flush_model_messages();
        match r {
            Ok(Ok(())) => Ok(warned),
            Ok(Err(msg)) => Err(msg),
            Err(panic) => Err(format!("internal error in the model: {}", panic_text(&panic))),
        }
    }

    /// For calls this FMU does not support (directional and input/output derivatives):
    /// `fmi2Error` with a message.
    pub fn unsupported(&mut self, function: &str, why: &str) -> Status {
        self.fail(function, &format!("not supported: {why}"))
    }

    /// Log an error that is not tied to the state machine (the C layer's argument checks).
    pub fn error(&mut self, function: &str, message: &str) -> Status {
        self.fail(function, message)
    }
}

/// The text of a panic payload.
pub fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_string()
    }
}
