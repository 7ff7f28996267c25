//! FMU states (FMI 2.0 section 2.1.8): [`Snapshot`], everything needed to continue from a
//! point, taken (`fmi2GetFMUstate`), restored (`fmi2SetFMUstate`) and serialised.

use super::{Instance, State};
use crate::model::Model;
use crate::variables::Values;
use fmi2_spec::Status;
use serde::{Deserialize, Serialize};

/// A saved FMU state (`fmi2FMUstate`): everything needed to continue from this point.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    guid: String,
    state: State,
    start_time: f64,
    time: f64,
    stop_time: Option<f64>,
    values: Values,
    parameters_dirty: bool,
    model: M,
    terminate_requested: bool,
}

impl<M: Model> Instance<M> {
    /// `fmi2GetFMUstate`: a copy of everything needed to continue from here.
    pub fn get_fmu_state(&mut self) -> Result<Snapshot<M>, Status> {
        if self.state == State::Error {
            return Err(self.fail("fmi2GetFMUstate", "cannot save the state of an instance in the Error state"));
        }
        Ok(Snapshot {
            guid: M::GUID.to_string(),
            state: self.state,
            start_time: self.start_time,
            time: self.time,
            stop_time: self.stop_time,
            values: self.values.clone(),
            parameters_dirty: self.parameters_dirty,
            model: self.model.clone(),
            terminate_requested: self.terminate_requested,
        })
    }

    /// `fmi2GetFMUstate` into an existing snapshot (reuses its allocations).
    pub fn update_fmu_state(&mut self, snapshot: &mut Snapshot<M>) -> Status {
        if self.state == State::Error {
            return self.fail("fmi2GetFMUstate", "cannot save the state of an instance in the Error state");
        }
        snapshot.state = self.state;
        snapshot.start_time = self.start_time;
        snapshot.time = self.time;
        snapshot.stop_time = self.stop_time;
        snapshot.values.clone_from(&self.values);
        snapshot.parameters_dirty = self.parameters_dirty;
        snapshot.model.clone_from(&self.model);
        snapshot.terminate_requested = self.terminate_requested;
        Status::Ok
    }

    /// `fmi2SetFMUstate`: continue from a saved state. Legal in every state (FMI 2.0 section
    /// 4.2.4), so also the way out of `Error`.
    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<M>) -> Status {
        self.state = snapshot.state;
        self.start_time = snapshot.start_time;
        self.time = snapshot.time;
        self.stop_time = snapshot.stop_time;
        self.values.clone_from(&snapshot.values);
        self.parameters_dirty = snapshot.parameters_dirty;
        self.model.clone_from(&snapshot.model);
        self.terminate_requested = snapshot.terminate_requested;
        self.initial_outputs_stale = true;
        Status::Ok
    }

    /// `fmi2SerializeFMUstate` of a snapshot.
    pub fn serialize_fmu_state(snapshot: &Snapshot<M>) -> Result<Vec<u8>, String> {
        postcard::to_stdvec(snapshot).map_err(|e| format!("cannot serialize the FMU state: {e}"))
    }

    /// `fmi2DeSerializeFMUstate`: bytes from [`Instance::serialize_fmu_state`] of this model.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<Snapshot<M>, Status> {
        match postcard::from_bytes::<Snapshot<M>>(bytes) {
            Ok(s) if s.guid == M::GUID => Ok(s),
            Ok(s) => Err(self.fail(
                "fmi2DeSerializeFMUstate",
                &format!("the state belongs to an FMU with GUID {}, not {}", s.guid, M::GUID),
            )),
            Err(e) => Err(self.fail(
                "fmi2DeSerializeFMUstate",
                &format!("the {} bytes are not a serialized state of {}: {e}", bytes.len(), M::MODEL_IDENTIFIER),
            )),
        }
    }
}
