//! The status family (`fmi2GetRealStatus`, `fmi2GetBooleanStatus`, ...): legal after
//! initialisation; `fmi2DoStep` is synchronous, so only `fmi2LastSuccessfulTime` and
//! `fmi2Terminated` have answers.

use super::logging::CAT_WARNING;
use super::{Instance, State};
use crate::model::Model;
use fmi2_spec::Status;

impl<M: Model> Instance<M> {

    fn status_allowed(&mut self, function: &str) -> Result<(), Status> {
        match self.expect_state(&[State::StepComplete, State::Terminated]) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.fail(function, &e)),
        }
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the end of the last completed step.
    pub fn last_successful_time(&mut self) -> Result<f64, Status> {
        self.status_allowed("fmi2GetRealStatus")?;
        Ok(self.time)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: whether the model asked to end the simulation.
    pub fn terminated_status(&mut self) -> Result<bool, Status> {
        self.status_allowed("fmi2GetBooleanStatus")?;
        Ok(self.terminate_requested)
    }

    /// A status query that has no answer here (`fmi2Discard`, as FMI 2.0 prescribes for
    /// status kinds that are not available), logged as a warning.
    pub fn status_unavailable(&mut self, function: &str, what: &str) -> Status {
        if let Err(s) = self.status_allowed(function) {
            return s;
        }
        self.emit(
            Status::Discard,
            CAT_WARNING,
            &format!("{function}: {what} is not available (fmi2DoStep is synchronous)"),
        );
        Status::Discard
    }
}
