//! The life of an instance (FMI 2.0 section 4.2.4): `fmi2SetupExperiment`, Initialization
//! Mode, `fmi2DoStep` with its time bookkeeping, `fmi2Terminate` and `fmi2Reset`.

use super::logging::CAT_WARNING;
use super::{panic_text, Instance, State};
use crate::model::Model;
use crate::variables::{Num, Values};
use fmi2_spec::Status;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Tolerance on `currentCommunicationPoint` continuity and on the stop time: a master that
/// accumulates `t += h` in floating point drifts by about n * eps * t; 1e-9 relative (and 1e-6
/// of the step) covers millions of steps while still catching a skipped or repeated step.
fn time_tolerance(t: f64, h: f64) -> f64 {
    1e-9 * t.abs().max(1.0) + 1e-6 * h.abs()
}

impl<M: Model> Instance<M> {
    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        let r = (|| {
            self.expect_state(&[State::Instantiated])?;
            if !start_time.is_finite() {
                return Err(format!("startTime {start_time} is not finite"));
            }
            if let Some(stop) = stop_time {
                if !stop.is_finite() || stop < start_time {
                    return Err(format!("stopTime {stop} is not a finite time >= startTime {start_time}"));
                }
            }
            self.start_time = start_time;
            self.time = start_time;
            self.stop_time = stop_time;
            Ok(Status::Ok)
        })();
        self.finish("fmi2SetupExperiment", r)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        let r = self.expect_state(&[State::Instantiated]).map(|_| {
            self.state = State::InitializationMode;
            self.initial_outputs_stale = true;
            Status::Ok
        });
        self.finish("fmi2EnterInitializationMode", r)
    }

    /// `fmi2ExitInitializationMode`: the model validates its parameters and computes its
    /// initial outputs.
    pub fn exit_initialization_mode(&mut self) -> Status {
        let r = (|| {
            self.expect_state(&[State::InitializationMode])?;
            self.check_parameter_ranges()?;
            let t0 = self.start_time;
            let s = self.call_model(|m, v, c| m.initialize(v, t0, c))?;
            self.check_outputs_finite(t0)?;
            self.time = t0;
            self.parameters_dirty = false;
            self.state = State::StepComplete;
            Ok(s)
        })();
        self.finish("fmi2ExitInitializationMode", r)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        let r = self.expect_state(&[State::StepComplete]).map(|_| {
            self.state = State::Terminated;
            Status::Ok
        });
        self.finish("fmi2Terminate", r)
    }

    /// `fmi2Reset`: back to the state right after instantiation, keeping the instance name,
    /// resource location, log sink and categories.
    pub fn reset(&mut self) -> Status {
        let r = catch_unwind(AssertUnwindSafe(|| {
            self.values = Values::from_variables(M::VARIABLES);
            self.model.reset();
        }));
        self.state = State::Instantiated;
        self.start_time = 0.0;
        self.time = 0.0;
        self.stop_time = None;
        self.parameters_dirty = false;
        self.initial_outputs_stale = true;
        self.terminate_requested = false;
        self.ctx.take_messages();
        match r {
            Ok(()) => Status::Ok,
            Err(p) => self.fail("fmi2Reset", &format!("internal error in the model: {}", panic_text(&p))),
        }
    }

    // ----- stepping -----

    /// `fmi2DoStep` from `t` over `h`. `t` must continue the last step (within a tolerance of
    /// 1e-9 relative), `h` must be > 0 and the step must not pass the stop time.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let r = (|| {
            self.expect_state(&[State::StepComplete])?;
            if self.terminate_requested {
                return Err("the model asked to end the simulation (fmi2Terminated): call fmi2Terminate".into());
            }
            if !(h > 0.0) || !h.is_finite() {
                return Err(format!("communicationStepSize {h} must be a finite number > 0"));
            }
            if !t.is_finite() || (t - self.time).abs() > time_tolerance(self.time, h) {
                return Err(format!(
                    "currentCommunicationPoint {t} does not continue the last step, which ended at {}",
                    self.time
                ));
            }
            if let Some(stop) = self.stop_time {
                if t + h > stop + time_tolerance(stop, h) {
                    return Err(format!("the step to {} passes the stop time {}", Num(t + h), Num(stop)));
                }
            }
            if t + h == t {
                return Err(format!(
                    "communicationStepSize {} is below the resolution of time at t = {} (t + h == t): time would not advance",
                    Num(h),
                    Num(t)
                ));
            }
            let mut status = Status::Ok;
            if self.parameters_dirty {
                status = status.max(self.call_model(|m, v, c| m.parameters_changed(v, c))?);
                self.parameters_dirty = false;
            }
            status = status.max(self.call_model(|m, v, c| m.do_step(v, t, h, c))?);
            self.check_outputs_finite(t + h)?;
            self.time = t + h;
            if let Some(why) = self.ctx.take_termination() {
                self.terminate_requested = true;
                self.emit(Status::Discard, CAT_WARNING, &format!("fmi2DoStep: the model ends the simulation at t = {}: {why}", Num(t + h)));
                status = Status::Discard;
            }
            Ok(status)
        })();
        self.finish("fmi2DoStep", r)
    }

    /// `fmi2CancelStep`: never legal, `fmi2DoStep` does not return `fmi2Pending`.
    pub fn cancel_step(&mut self) -> Status {
        self.fail("fmi2CancelStep", "not supported: fmi2DoStep never returns fmi2Pending")
    }
}
