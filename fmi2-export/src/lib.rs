//! FMI 2.0 Co-Simulation export glue shared by `fes_bike`, `fes_muscle` and `fes_controller`.
//!
//! A model crate implements [`Model`] (its variables, initialisation and step); this crate
//! supplies everything FMI asks of an exporter:
//! - [`Instance`]: the FMI 2.0 state machine, value storage and checks, in safe Rust, usable
//!   directly (tests, the orchestrator's monolithic path);
//! - [`export_fmu!`]: the 34 `fmi2*` C symbols over [`Instance`], with pointer checks and
//!   `catch_unwind` at every entry point;
//! - [`md`]: drafting and checking the modelDescription XML against the Rust table;
//! - [`fmu_variables!`]: one declaration per variable (or per array of variables), from which a
//!   model's value references, variable table, parameter defaults and parameter/input binding
//!   come ([`declare`]); [`modes!`]: a mode parameter's enum and named values ([`modes`]).

pub mod blank;
pub mod declare;
pub mod model;
pub mod modes;
pub mod variables;

pub use declare::Bind;
pub use modes::{Item, Modes};
pub use model::{Context, Level, Model};
pub use variables::{by_name, Causality, EnumerationType, Num, Start, Values, VarType, Variability, Variable};
pub mod check;
pub mod ffi;
pub mod instance;
pub mod md;

pub use instance::{Instance, LogSink, Snapshot, State, Status, LOG_CATEGORIES};
