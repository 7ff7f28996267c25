//! The trait a model crate implements to become an FMI 2.0 Co-Simulation slave.

use crate::variables::{Values, Variable};
use serde::{de::DeserializeOwned, Serialize};

/// Severity of a message a model reports during a call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Informational (`logEvents` category).
    Info,
    /// The call still succeeds but returns `fmi2Warning` (`logStatusWarning`).
    Warning,
}

/// What a model can use during a call: logging, and facts about its instance.
///
/// The glue creates one per instance and reuses it (no allocation per call unless a
/// message is logged). Model code and plain-Rust tests can make one with [`Context::new`].
#[derive(Clone, Debug, Default)]
pub struct Context {
    instance_name: String,
    resource_location: Option<String>,
    messages: Vec<(Level, String)>,
    /// Set by [`Context::request_termination`] during a step.
    termination: Option<String>,
}

impl Context {
    /// A context for use outside FMI (tests, the monolithic path).
    pub fn new(instance_name: &str, resource_location: Option<&str>) -> Self {
        Context {
            instance_name: instance_name.to_string(),
            resource_location: resource_location.map(str::to_string),
            messages: Vec::new(),
            termination: None,
        }
    }

    /// Log an informational message.
    pub fn info(&mut self, message: impl Into<String>) {
        self.messages.push((Level::Info, message.into()));
    }

    /// Log a warning; the FMI call that is running returns `fmi2Warning`.
    pub fn warning(&mut self, message: impl Into<String>) {
        self.messages.push((Level::Warning, message.into()));
    }

    pub fn instance_name(&self) -> &str {
        &self.instance_name
    }

    /// The `fmuResourceLocation` the importer passed (may be absent).
    pub fn resource_location(&self) -> Option<&str> {
        self.resource_location.as_deref()
    }

    /// Messages logged since the last [`Context::take_messages`].
    pub fn messages(&self) -> &[(Level, String)] {
        &self.messages
    }

    /// Ask the master to end the simulation after this step (FMI 2.0 section 4.2.3): the
    /// step completes, `fmi2DoStep` returns `fmi2Discard`, `fmi2GetBooleanStatus(fmi2Terminated)`
    /// answers true and no further step is taken. `why` is logged.
    pub fn request_termination(&mut self, why: impl Into<String>) {
        self.termination = Some(why.into());
    }

    /// The termination request of the last call, if any (taken).
    pub fn take_termination(&mut self) -> Option<String> {
        self.termination.take()
    }

    /// Remove and return the logged messages.
    pub fn take_messages(&mut self) -> std::vec::Drain<'_, (Level, String)> {
        self.messages.drain(..)
    }
}

/// A model that the glue in this crate turns into an FMI 2.0 Co-Simulation FMU.
///
/// The glue owns the FMI state machine, the [`Values`] of every variable (set and get are
/// indexing by value reference), validation of what an importer sets (type, causality,
/// variability, NaN/infinity, a parameter's declared range and items, refused at the call
/// that sets it), time bookkeeping and FMU state. The model only
/// reads its parameters and inputs from `values` and writes its outputs there.
///
/// `Clone + Serialize + DeserializeOwned` give fmi2Get/SetFMUstate and
/// fmi2Serialize/DeSerializeFMUstate: the model's whole internal state must be in its fields.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// `modelIdentifier` of the modelDescription (also the shared library's name).
    const MODEL_IDENTIFIER: &'static str;
    /// `guid` of the modelDescription.
    const GUID: &'static str;
    /// The one-line `description` of the modelDescription (what the FMU models).
    const DESCRIPTION: &'static str;
    /// Every scalar variable. Value references must be unique.
    const VARIABLES: &'static [Variable];

    /// The model before initialisation (called at fmi2Instantiate; fmi2Reset calls
    /// [`Model::reset`]).
    fn new() -> Self;

    /// fmi2Reset: back to the model before initialisation. By default [`Model::new`]; a model
    /// may keep what depends on nothing but parameters it checks again at the next
    /// initialisation (a table built from them, say).
    fn reset(&mut self) {
        *self = Self::new();
    }

    /// fmi2ExitInitializationMode: validate the parameters (an `Err` names the parameter,
    /// its value and why it is invalid), build what stepping needs, and write every output
    /// for `start_time` so the outputs are readable right away.
    fn initialize(
        &mut self,
        values: &mut Values,
        start_time: f64,
        ctx: &mut Context,
    ) -> Result<(), String>;

    /// fmi2DoStep: advance from `t` to `t + h` (h > 0) with the inputs in `values`, then
    /// write the outputs at `t + h`. Must not allocate.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        ctx: &mut Context,
    ) -> Result<(), String>;

    /// Called before the next step after an importer changed a tunable parameter.
    fn parameters_changed(&mut self, _values: &mut Values, _ctx: &mut Context) -> Result<(), String> {
        Ok(())
    }
}
