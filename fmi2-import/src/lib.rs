//! An FMI 2.0 and FMI 3.0 Co-Simulation importer: everything a Rust program needs to load `.fmu` files
//! and drive their instances, with no C toolchain or libclang (the C API is declared by hand
//! from the standard's headers, see [`fmi2_spec::c`] and [`fmi2_spec::functions`]).
//!
//! ```no_run
//! use fmi2_import::{Fmu, Slave};
//! // FMI 2.0 or 3.0: the version is read from the modelDescription.
//! let fmu = Fmu::open("dahlquist.fmu".as_ref())?;                     // unzip, parse, probe, dlopen
//! let (k, x) = (fmu.info().find("k").unwrap().vr, fmu.info().find("x").unwrap().vr); // names -> vrs
//! let mut s = fmu.instantiate("d")?;                                  // fmi2Instantiate / fmi3InstantiateCoSimulation
//! s.setup_experiment(0.0, Some(1.0))?;
//! s.set_real(&[k], &[2.0])?;
//! s.enter_initialization_mode()?;
//! s.exit_initialization_mode()?;
//! let mut y = [0.0];
//! for n in 0..100 {
//!     s.do_step(n as f64 * 0.01, 0.01)?;                              // fmi2DoStep / fmi3DoStep
//!     s.get_real(&[x], &mut y)?;
//! }
//! s.terminate()?;
//! # Ok::<(), fmi2_import::Error>(())
//! ```
//!
//! - [`Fmu`] ([`archive`]): an opened `.fmu`: extracted to a temporary directory, its
//!   modelDescription read into a [`ModelInfo`], its shared library loaded and the `fmi2*`
//!   functions resolved once ([`Fmi2Api`], [`api`]); any number of instances share it;
//! - [`FmuInstance`] ([`instance`]): one `fmi2Component`, with the FMU's log messages kept
//!   in a bounded buffer ([`log`]) so a failed call can say *why*;
//! - [`Slave`] ([`slave`]): the calls a co-simulation master makes, as a trait that
//!   [`FmuInstance`] implements and that other slaves (a model linked directly, a test
//!   double) can implement too;
//! - [`ModelInfo`] ([`model_info`]): the variables, their units and display units, name
//!   lookup with "did you mean" hints, unit conversion;
//! - [`unpack`]: archives unpacked confined (regular files and folders only, nothing outside)
//!   and bounded ([`unpack::Limits`]), into folders of [`temp`] that name their owner
//!   process, so a later run removes those a crashed one left;
//! - [`Error`]: every failure, naming the file, instance, function and the FMU's log lines;
//!   a name or value from a file shown in it as [`clip`] shows it.
//!
//! Shared with the project's exporter (`fmi2-export`) is only what both read from the
//! standard, in the crate `fmi2-spec`: the C types of the API and of its functions, the base
//! types, causality, variability and status codes, and the modelDescription.xml schema.

pub mod api;
pub mod archive;
pub mod clip;
pub mod error;
pub mod fmi3;
pub mod instance;
pub mod log;
pub mod model_info;
pub mod probe;
pub mod remote;
pub mod slave;
pub mod temp;
pub mod unpack;

pub use api::Fmi2Api;
pub use archive::{file_uri, read_model_info, Api, Fmu, PLATFORM, PLATFORM3};
pub use error::{Error, LogLines, Result};
pub use fmi2_spec::{Causality, Status, VarType, Variability};
pub use instance::{Fmi2Instance, FmuInstance};
pub use fmi3::Fmi3Instance;
pub use log::{LogBuffer, LogLine, SharedLog, LOG_CAPACITY};
pub use model_info::{DisplayUnit, ModelInfo, UnitError, VarInfo};
pub use slave::Slave;
