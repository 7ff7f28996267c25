//! FMI 2.0 Co-Simulation export glue: a model written once in safe Rust becomes an FMU
//! (and, with the crate `fmi3-export`, an FMI 3.0 one from the same declarations).
//!
//! A model crate implements [`Model`] ([`model`]: its variables, initialisation and step);
//! this crate supplies everything FMI asks of an exporter:
//! - [`instance`]: [`Instance`], the FMI 2.0 state machine (legal calls, value storage and
//!   checks, time, logging, reset, FMU state) in safe Rust, usable directly (tests, the
//!   orchestrator's monolithic path);
//! - [`ffi`]: the C ABI over [`Instance`], one generic function per `fmi2*` symbol, with
//!   pointer checks and `catch_unwind` at every entry point; [`export_fmu!`] writes a model's
//!   34 `fmi2*` symbols as one-line calls into it;
//! - [`variables`]: the Rust side of a modelDescription, one [`Variable`] per scalar variable;
//! - [`fmu_variables!`] ([`declare`]): one declaration per variable (or per array of
//!   variables), from which a model's value references, variable table, parameter defaults and
//!   parameter/input binding come; [`modes!`] ([`modes`](mod@modes)): a mode parameter's enum and named
//!   values; [`blank`]: a parameter struct before its declared start values are bound;
//! - [`check`]: the one message of an invalid value, and the bound on the internal steps of
//!   one `fmi2DoStep`;
//! - [`md`]: drafting and checking the modelDescription XML against the Rust table.
//!
//! What every FMU built with it guarantees an importer: docs/design.md, section "FMI 2.0
//! behaviour of the FMUs" (of the workspace this crate comes from).
//!
//! # Example: a complete FMU
//!
//! Dahlquist's test equation, `examples/dahlquist.rs` of this crate: the whole model crate of
//! an FMU exported as FMI 2.0 and FMI 3.0 Co-Simulation. Its workspace builds it as the crate
//! `examples/dahlquist` (a `cdylib` with the `fmu` feature), packages both archives, and its
//! tests validate and simulate them with FMPy against the closed form.
//!
#![doc = concat!("```rust,ignore\n", include_str!("../examples/dahlquist.rs"), "```")]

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
