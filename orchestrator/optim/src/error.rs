//! The one error type of the crate, shared by the driver ([`crate::run`]) and the checkpoints
//! ([`crate::checkpoint`]); in a module of its own so neither has to use the other for it.

/// Errors of the driver and of checkpoints.
#[derive(Clone, Debug, PartialEq)]
pub enum OptimError {
    /// The configuration failed [`crate::run::Config::validate`].
    InvalidConfig(String),
    /// `step` was called on a run that has done all its generations.
    Finished,
    /// The batch callback returned the wrong number of results (the step was not applied).
    BatchLength { expected: usize, got: usize },
    /// A checkpoint could not be written, read or decoded.
    Checkpoint(String),
}

impl std::fmt::Display for OptimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OptimError::InvalidConfig(m) => write!(f, "invalid optimisation config: {m}"),
            OptimError::Finished => write!(f, "the run has completed all its generations"),
            OptimError::BatchLength { expected, got } => {
                write!(f, "the evaluation callback returned {got} results for {expected} candidates")
            }
            OptimError::Checkpoint(m) => write!(f, "checkpoint: {m}"),
        }
    }
}

impl std::error::Error for OptimError {}
