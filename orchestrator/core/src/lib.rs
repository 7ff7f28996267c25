//! `fescycle`: the FES-cycling co-simulation master as a library.
//!
//! The modules, in dependency order (each uses only those above it; `tests/module_graph.rs`
//! checks there is no cycle):
//! - [`error`]: the one error type, every message naming file, line, key, instance, value;
//! - [`paths`]: where FMUs and the shipped scenarios are found (flag, environment, workspace);
//! - [`lock`]: one writer per output folder (a lock file the operating system releases);
//! - [`progress`]: how long work reports its progress;
//! - [`toml_file`]: TOML files people write: where each value was written (file, line, table
//!   and key), ordered tables, the keys a file's shape accepts;
//! - [`values`]: the one way in for a value: `instance.variable`, parameter values (from TOML
//!   or text), overrides, the whole-number-of-steps check;
//! - [`scenario`]: scenario files (TOML), parsed and checked without the models;
//! - [`linked`]: the monolithic path: the model crates linked directly behind the same
//!   [`fmi2_import::Slave`] trait as an imported FMU;
//! - [`observe`]: the recorded columns and the [`observe::Observer`]s that receive samples;
//! - [`results`]: the streamed CSV and the JSON summary;
//! - [`metrics`]: the thesis's metrics, computed as the run goes;
//! - [`system`]: a scenario built into instances, connections and buffers (resolve,
//!   instantiate, connect), initialised (parameterise, initialise) and stepped
//!   (Gauss-Seidel or Jacobi);
//! - [`ssp`]: the system as SSP 1.0 (export for libcosim, FMPy, OMSimulator; read back, or
//!   any flat SSP of FMI 2.0 FMUs, as a scenario);
//! - [`run`]: one scenario run end to end: CSV, metrics, summary, progress.
//!
//! FMI import is the crate [`fmi2_import`]; the experiments (sweeps, optimisation, inertia,
//! fits, reference trajectories, the benchmark, the README's results tables) are
//! `fescycle-experiments`; the command line and the figures are `fescycle-cli`.
//!
//! Design of the master and the metrics' definitions: docs/design.md, sections "The master"
//! and "Metrics".

// Errors carry file, line, key and log lines; they are cold paths, so their size is fine.
#![allow(clippy::result_large_err)]

pub mod error;
pub mod linked;
pub mod lock;
pub mod metrics;
pub mod observe;
pub mod paths;
pub mod progress;
pub mod results;
pub mod run;
pub mod scenario;
pub mod system;
pub mod ssp;
pub mod toml_file;
pub mod values;

pub use error::{Error, Location, Result};
pub use fmi2_export::Num;
pub use fmi2_import;
pub use system::{BuildOptions, ResolvedValue, RunControl, RunStats, System};
pub use toml_file::TomlFile;
