//! The importer's errors. Each message names the file, the instance, the function and the
//! value, and quotes what the FMU itself logged, since that is where an FMU says *why*.

use fmi2_spec::types::status_name;
use fmi2_spec::Status;
use std::fmt;
use std::path::PathBuf;

/// Log lines an FMU wrote, shown indented under an error (or a note that there were none).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LogLines(pub Vec<String>);

impl fmt::Display for LogLines {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return write!(f, " (the FMU logged nothing)");
        }
        write!(f, "; the FMU logged:")?;
        for l in &self.0 {
            write!(f, "\n    {l}")?;
        }
        Ok(())
    }
}

/// A file that could not be read or written, or a directory not created: the path, what was
/// being done and the system's reason, as `path: cannot <what>: <reason>`. The importer's
/// [`Error::Io`]; the master's errors (crate `fescycle`) use it too.
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot {what}: {source}", path.display())]
pub struct IoError {
    pub path: PathBuf,
    pub what: &'static str,
    #[source]
    pub source: std::io::Error,
}

impl IoError {
    pub fn new(path: impl Into<PathBuf>, what: &'static str, source: std::io::Error) -> Self {
        IoError { path: path.into(), what, source }
    }
}

/// Every way importing or calling an FMU fails.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read, or a temporary directory created.
    #[error(transparent)]
    Io(#[from] IoError),

    /// The `.fmu` is not a zip archive (or a damaged one).
    #[error("{}: not a readable FMU: the file is not a valid zip archive ({reason})", path.display())]
    BadZip { path: PathBuf, reason: String },

    /// The archive holds what an FMU may not (a symbolic link, a device, an entry outside its
    /// folder) or more than the unpacking limits allow ([`crate::unpack::Limits`]).
    #[error("{}: cannot unpack it: {reason}", path.display())]
    Unpack { path: PathBuf, reason: String },

    /// The archive has no shared library for this platform; `available` says which platforms
    /// it has libraries for.
    #[error("{}: no binary for this platform ({platform}): the archive has no `{expected}`; {available}", fmu.display())]
    MissingBinary { fmu: PathBuf, platform: String, expected: String, available: String },

    /// `dlopen` failed.
    #[error("{}: cannot load its shared library `{library}`: {reason}", fmu.display())]
    LoadLibrary { fmu: PathBuf, library: String, reason: String },

    /// A required `fmi2*` function is not exported by the shared library.
    #[error("{}: the shared library `{library}` does not export `{symbol}`, which an FMI {} Co-Simulation FMU must provide ({reason})", fmu.display(), if symbol.starts_with("fmi3") { "3.0" } else { "2.0" })]
    MissingSymbol { fmu: PathBuf, library: String, symbol: &'static str, reason: String },

    /// `modelDescription.xml` is missing, not XML, or not an FMI 2.0 Co-Simulation description.
    #[error("{}: cannot read its modelDescription.xml: {reason}", fmu.display())]
    ModelDescription { fmu: PathBuf, reason: String },

    /// The binary rejected the GUID of the modelDescription it ships with.
    #[error("{}: GUID mismatch: fmi2Instantiate of '{instance}' rejected the modelDescription's GUID {guid} (the binary was built for another modelDescription){log}", fmu.display())]
    GuidMismatch { fmu: PathBuf, instance: String, guid: String, log: LogLines },

    /// `fmi2Instantiate` returned NULL for another reason.
    #[error("{}: fmi2Instantiate of instance '{instance}' failed (returned NULL){log}", fmu.display())]
    Instantiate { fmu: PathBuf, instance: String, log: LogLines },

    /// The library crashed (a signal), hung or exited when a child process loaded it and
    /// instantiated it once before this process would ([`crate::probe`]): it was not loaded here.
    #[error("{}: its library `{library}` {how} when probed in a child process, so it was not loaded into this one ({hint})", fmu.display())]
    ProbeFailed { fmu: PathBuf, library: String, how: String, hint: &'static str },

    /// The worker process that probes libraries or runs an isolated FMU could not be used.
    #[error("{}: {message}", fmu.display())]
    Worker { fmu: PathBuf, message: String },

    /// The worker process running an instance (`isolation = "process"`) died during a call.
    #[error("instance '{instance}' ({}, isolation = \"process\"): its process {how} during {function}{}", fmu.display(), time.map(|t| format!(" at t = {t} s")).unwrap_or_default())]
    WorkerDied { fmu: PathBuf, instance: String, function: &'static str, time: Option<f64>, how: String },

    /// An FMU call returned fmi2Error, fmi2Fatal, fmi2Discard or fmi2Pending.
    #[error("instance '{instance}': {function} returned {}{}{log}", if function.starts_with("fmi3") { fmi3_spec::c::status_name(*status as i32) } else { status_name(*status as i32) }, time.map(|t| format!(" at t = {t} s")).unwrap_or_default())]
    FmuCall { instance: String, function: &'static str, status: Status, time: Option<f64>, log: LogLines },
}

impl Error {
    pub(crate) fn io(path: impl Into<PathBuf>, what: &'static str, source: std::io::Error) -> Self {
        Error::Io(IoError::new(path, what, source))
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
