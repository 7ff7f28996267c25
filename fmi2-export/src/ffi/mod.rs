//! The FMI 2.0 C ABI over [`Instance`](crate::Instance): one generic function per `fmi2*`
//! symbol.
//!
//! [`crate::export_fmu!`] writes the 34 `#[no_mangle] extern "C"` symbols of a model's cdylib,
//! each a one-line call into this module, so the three FMUs share one copy of this code.
//! Every entry point:
//! - checks the `fmi2Component` pointer (non-NULL and carrying this model's magic number)
//!   and returns `fmi2Error` otherwise;
//! - runs inside `catch_unwind`, so no panic crosses the C ABI (a panic becomes `fmi2Error`);
//! - checks its pointer arguments before reading or writing through them.
//!
//! The callbacks struct and the instance name are copied at `fmi2Instantiate` (importers may
//! free them afterwards); messages go to the logger with `"%s"` as the format and the
//! caller's `componentEnvironment`. `allocateMemory`/`freeMemory` are never used (the
//! modelDescriptions declare `canNotUseMemoryManagementFunctions="true"`).
//!
//! - [`handle`]: what an `fmi2Component` points to, its check, and [`with`], the
//!   `catch_unwind` every entry point on an instance runs in;
//! - [`args`]: reading the C arguments (strings, arrays) safely;
//! - [`lifecycle`]: instantiation, set-up, initialisation, stepping, termination, reset,
//!   debug logging;
//! - [`values`]: `fmi2Get*`/`fmi2Set*` of the four base types;
//! - [`fmu_state`]: what an `fmi2FMUstate` points to; get, set, free and (de)serialise it;
//! - [`status`]: the `fmi2Get*Status` family;
//! - `export`: the [`crate::export_fmu!`] macro, each symbol checked against its type in
//!   [`functions`] (the standard's `fmi2FunctionTypes.h`).

pub mod args;
mod export;
pub mod fmu_state;
pub mod handle;
pub mod lifecycle;
pub mod status;
pub mod values;

/// The C types of the API and the types of its functions, from `fmi2-spec` (what
/// [`crate::export_fmu!`] writes its symbols with, for crates that depend on this one only).
pub use fmi2_spec::{c, functions};

pub use fmi2_spec::c::{Fmi2Boolean, Fmi2CallbackFunctions, Fmi2CallbackLogger};
pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_fmu_state_size,
    set_fmu_state, StateHandle,
};
pub use handle::{with, Handle};
pub use lifecycle::{
    cancel_step, do_step, enter_initialization_mode, exit_initialization_mode, free_instance, instantiate, reset,
    set_debug_logging, setup_experiment, terminate, unsupported,
};
pub use status::{get_boolean_status, get_integer_status, get_real_status, get_status, get_string_status};
pub use values::{get_boolean, get_integer, get_real, get_string, set_boolean, set_integer, set_real, set_string};
