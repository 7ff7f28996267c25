//! The one error type of the fescycle core (the experiments and the CLI use it too).
//!
//! Every message names what it is about: the file (and, for what a person wrote, the line and
//! the key), the instance, the variable and the value. Failed FMU calls quote the FMU's own log
//! lines, since that is where an FMU says *why*.

use std::fmt;
use std::path::PathBuf;

/// Where something was written: `file:line` and the key (of a scenario, experiment, parameter
/// or SSP file; the column of a sets file; the name of a program's override).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    pub file: PathBuf,
    /// 1-based; 0 when unknown.
    pub line: usize,
    /// Dotted key path, e.g. `parameters.bike.crank_x`, or `connections[3].to`; in an SSP
    /// file the element as written, e.g. `<ssd:Component name="bike">`.
    pub key: String,
}

impl Location {
    /// The location of byte `offset` of `text` (the contents of `file`): its 1-based line.
    pub fn at_offset(file: &std::path::Path, text: &str, offset: usize, key: impl Into<String>) -> Location {
        let o = offset.min(text.len());
        let line = text[..o].bytes().filter(|&b| b == b'\n').count() + 1;
        Location { file: file.to_path_buf(), line, key: key.into() }
    }
}

/// Where each line of a text starts: the line of any byte offset by binary search, so a file
/// with many entries is located in linear time overall, not rescanned from its start for each.
#[derive(Clone, Debug, Default)]
pub struct Lines {
    /// Offsets of the bytes after each `\n`.
    starts: Vec<usize>,
    len: usize,
}

impl Lines {
    pub fn new(text: &str) -> Lines {
        let starts = text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i + 1).collect();
        Lines { starts, len: text.len() }
    }

    /// The 1-based line of byte `offset` (past the end: the last line).
    pub fn line_of(&self, offset: usize) -> usize {
        let o = offset.min(self.len);
        self.starts.partition_point(|&s| s <= o) + 1
    }
}

impl fmt::Display for Location {
    /// `file:line: key `k`: ` (a prefix for a message); empty when nothing is known.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.file.as_os_str().is_empty() {
            write!(f, "{}", self.file.display())?;
            if self.line > 0 {
                write!(f, ":{}", self.line)?;
            }
            write!(f, ": ")?;
        }
        if self.key.starts_with('<') {
            write!(f, "element {}: ", self.key)?;
        } else if !self.key.is_empty() {
            // a key is what someone wrote (a sets file's column, a program's override name):
            // shown whole up to 200 characters, a 10 MB one clipped
            match self.key.char_indices().nth(200) {
                None => write!(f, "key `{}`: ", self.key)?,
                Some((end, _)) => write!(f, "key `{}...`: ", &self.key[..end])?,
            }
        }
        Ok(())
    }
}

pub use fmi2_import::error::{IoError, LogLines};
pub use fmi2_import::Status;

/// Every way the master, the experiments and the CLI fail.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error(transparent)]
    Io(#[from] IoError),

    /// Loading an FMU or one of its calls failed (bad archive, missing binary or symbol,
    /// GUID mismatch, an `fmi2*` call returning an error, with the FMU's log).
    #[error(transparent)]
    Fmu(#[from] fmi2_import::Error),

    /// What a person wrote that cannot be used: in a scenario, experiment, parameter, sets or
    /// SSP file, or a program's override (a TOML error, an unknown key, a value of the wrong
    /// type or range, times that are not a whole number of steps, an input that cannot be
    /// driven as asked). `at` names the file, the line and the key.
    #[error("{at}{message}")]
    Invalid { at: Location, message: String },

    /// A name that is not one of the scenario's `[instances]`.
    #[error("{at}no instance '{instance}' in the scenario (its instances: {known})")]
    UnknownInstance { at: Location, instance: String, known: String },

    /// A variable that the instance's modelDescription does not declare.
    #[error("{at}unknown variable '{variable}' of instance '{instance}' ({model}){hint}")]
    UnknownVariable { at: Location, instance: String, variable: String, model: String, hint: String },

    /// The two ends of a connection have different base types.
    #[error("{at}type mismatch: {from} is {from_type} but {to} is {to_type} (a connection needs the same base type on both ends)")]
    TypeMismatch { at: Location, from: String, from_type: &'static str, to: String, to_type: &'static str },

    /// The two ends of a connection have different declared units.
    #[error("{at}unit mismatch: {from} is in {} but {to} is in {} (a connection needs the same unit on both ends; convert in the model or connect matching variables)", unit_text(from_unit), unit_text(to_unit))]
    UnitMismatch { at: Location, from: String, from_unit: String, to: String, to_unit: String },

    /// An instance produced a value that is not a finite number and the master fed it to an
    /// input: the message blames the producer, with the receiver's own error below.
    #[error("{from} = {value} at t = {} s is not a finite number: instance '{producer}' produced it and it was fed to {to}, which refused it ({source})", crate::Num(*time))]
    NonFinite { from: String, producer: String, value: f64, to: String, time: f64, source: Box<Error> },

    /// A variable used in a role its causality does not allow (e.g. a connection into an output).
    #[error("{at}{variable} is {causality}: {why}")]
    Causality { at: Location, variable: String, causality: String, why: String },

    /// A parameter value whose unit is not the variable's unit or one of its display units.
    #[error("{at}bad unit '{unit}' for {variable}: its unit is '{declared}'; accepted: {accepted}")]
    BadUnit { at: Location, variable: String, unit: String, declared: String, accepted: String },

    /// A value that does not fit the variable (type or range).
    #[error("{at}bad value for {variable}: {message}")]
    BadValue { at: Location, variable: String, message: String },

    /// The `.fmu` file an instance names does not exist.
    #[error("{at}FMU file not found: '{name}' (looked for {searched}); run `cargo xtask package` to build the FMUs, or pass --fmu-dir / set FES_FMU_DIR")]
    MissingFmu { at: Location, name: String, searched: String },

    /// An input table (CSV) that cannot be used.
    #[error("{at}input table {}: {message}", file.display())]
    InputTable { at: Location, file: PathBuf, message: String },

    /// The monolithic path knows only the project's own three models.
    #[error("{at}the monolithic path links fes_bike, fes_muscle and fes_controller only, not '{model}'")]
    UnknownModel { at: Location, model: String },

    /// Initial values exchanged in Initialization Mode that keep changing (an algebraic loop
    /// through outputs that depend on their inputs at the start time).
    #[error("initialisation did not converge in {rounds} rounds of exchanging initial values; still changing: {changing}")]
    Initialization { rounds: usize, changing: String },

    /// The run was interrupted (Ctrl-C).
    #[error("interrupted at t = {time} s")]
    Interrupted { time: f64 },

    /// A data file an analysis tool reads or resumes (fit data, a sweep or evaluations table,
    /// a checkpoint, a results file to plot) that cannot be used; the message names the file,
    /// row and column. What a person wrote to describe the work is [`Error::Invalid`].
    #[error("{message}")]
    Data { message: String },

    /// An analysis, sweep or optimisation step that failed; `what` names the tool.
    #[error("{what}: {message}")]
    Tool { what: &'static str, message: String },
}

fn unit_text(u: &str) -> String {
    if u.is_empty() {
        "no unit".into()
    } else {
        format!("'{u}'")
    }
}

impl Error {
    pub fn io(path: impl Into<PathBuf>, what: &'static str, source: std::io::Error) -> Self {
        Error::Io(IoError::new(path, what, source))
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

