//! FMI 3.0 Co-Simulation export glue: the same [`Model`](fmi2_export::Model) that
//! `fmi2-export` turns into an FMI 2.0 FMU becomes an FMI 3.0 one, from the same one
//! declaration per variable and through the same state machine
//! ([`fmi2_export::Instance`]), so the two versions of an FMU cannot drift apart.
//!
//! - [`ffi`]: one generic function per `fmi3*` symbol over the FMI 2.0 glue's handle and
//!   instance: the checks where the standards agree (legal calls per state, value references,
//!   ranges, finite values and outputs, FMU state) are that glue's; what FMI 3.0 changes is
//!   here: `fmi3EnterInitializationMode` carrying the experiment, C `bool` Booleans, Int64
//!   enumerations, the `time` variable FMI 3.0 requires, `fmi3DoStep`'s out-arguments, the
//!   non-variadic logger and the function names in messages;
//! - [`export_fmu3!`]: the 83 `fmi3*` C symbols of a model's cdylib, each checked against its
//!   type in [`fmi3_spec::functions`]; they sit beside `fmi2_export::export_fmu!`'s 34 in the
//!   same library, so one binary serves both archives;
//! - [`md`]: the FMI 3.0 modelDescription.xml drafted from the model's variable table.
//!
//! What FMI 3.0 adds and these FMUs do not use (and say so in the modelDescription): Event
//! Mode (`hasEventMode="false"`: the clutch's switching happens inside `fmi3DoStep`, see
//! docs/design.md), early return and intermediate update, arrays, clocks, the 8-, 16- and
//! 64-bit integer, Float32 and Binary types, Model Exchange and Scheduled Execution.

mod export;
pub mod ffi;
pub mod md;

pub use ffi::time_vr;

#[doc(hidden)]
pub use fmi2_export;
#[doc(hidden)]
pub use fmi3_spec;
