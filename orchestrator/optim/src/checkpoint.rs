//! Checkpoints: the complete state of a [`Run`] after a generation (configuration, seed, RNG state,
//! current population with objective values, generation number, archive of all evaluations,
//! non-dominated set, best so far, history), serialised with postcard (compact and bit-exact for
//! f64, including the +inf of failed evaluations; JSON would not round-trip those).
//!
//! Resuming: `Run::resume(Checkpoint::load(path)?)` continues exactly like the uninterrupted run.
//! [`Run::checkpoint`] and [`Run::resume`] are defined here, beside the format they write and
//! check, so the driver ([`crate::run`]) does not depend on this module.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::OptimError;
use crate::run::Run;

/// Current checkpoint format.
pub const FORMAT: u32 = 1;

/// A serialisable snapshot of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`FORMAT`] of the writer.
    pub format: u32,
    /// Version of the fes-optim crate that wrote it.
    pub crate_version: String,
    pub run: Run,
}

impl Checkpoint {
    pub fn new(run: Run) -> Self {
        Checkpoint { format: FORMAT, crate_version: env!("CARGO_PKG_VERSION").into(), run }
    }

    /// Generations (populations) completed in this snapshot.
    pub fn generation(&self) -> usize {
        self.run.generation()
    }

    fn check_format(&self) -> Result<(), OptimError> {
        if self.format != FORMAT {
            return Err(OptimError::Checkpoint(format!("format {} is not the supported format {FORMAT}", self.format)));
        }
        Ok(())
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        postcard::to_stdvec(self).expect("a checkpoint always serialises")
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Checkpoint, OptimError> {
        let c: Checkpoint = postcard::from_bytes(bytes).map_err(|e| OptimError::Checkpoint(format!("cannot decode: {e}")))?;
        c.check_format()?;
        Ok(c)
    }

    /// Write atomically (temporary file in the same directory, then rename), so an interruption
    /// never leaves a torn checkpoint.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), OptimError> {
        let path = path.as_ref();
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = std::path::PathBuf::from(tmp);
        std::fs::write(&tmp, self.to_bytes()).map_err(|e| OptimError::Checkpoint(format!("cannot write {}: {e}", tmp.display())))?;
        std::fs::rename(&tmp, path).map_err(|e| OptimError::Checkpoint(format!("cannot rename to {}: {e}", path.display())))
    }

    pub fn load(path: impl AsRef<Path>) -> Result<Checkpoint, OptimError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| OptimError::Checkpoint(format!("cannot read {}: {e}", path.display())))?;
        Self::from_bytes(&bytes)
    }
}

impl Run {
    /// Restore a run from a checkpoint; continuing it gives the same results as the original run.
    pub fn resume(checkpoint: Checkpoint) -> Result<Run, OptimError> {
        checkpoint.check_format()?;
        let run = checkpoint.run;
        run.config().validate().map_err(OptimError::InvalidConfig)?;
        Ok(run)
    }

    /// The complete state after the last completed generation.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint::new(self.clone())
    }
}
