//! `fescycle`: the FES-cycling co-simulation master.
//!
//! - [`fmu`]: FMI 2.0 Co-Simulation import (zip + modelDescription + libloading);
//! - [`slave`]: the [`slave::Slave`] interface the master drives, implemented by imported FMU
//!   instances and by the model crates linked directly (the monolithic path);
//! - [`model_info`]: variables and units of a model, from either source;
//! - [`scenario`]: scenario files (TOML);
//! - [`master`]: the fixed-step master (Gauss-Seidel or Jacobi);
//! - [`metrics`]: the metrics of SPEC section 7, each defined precisely;
//! - [`results`]: streamed CSV results and the JSON summary;
//! - [`run`]: one scenario run end to end (CSV, summary, progress bar);
//! - [`paths`]: where FMUs and shipped scenarios are found;
//! - [`plots`]: the thesis's figure types for a run (PNG/SVG);
//! - [`bench`]: `fescycle bench`, FMU vs monolithic timing;
//! - [`reference`]: reference knee trajectories recorded in drive mode (chapter 3.2);
//! - [`sweep`], [`optimize`]: parameter sweeps and GA / MOGA / NSGA-II over scenario runs;
//! - [`inertia`]: crank-referred inertia tables (thesis eq. 5.3, Appendix B);
//! - [`force_drop_fit`]: the force-drop indicator fitted to isometric data (eq. 2.6).

// Errors carry file, line, key and log lines; they are cold paths, so their size is fine.
#![allow(clippy::result_large_err)]

pub mod bench;
pub mod error;
pub mod force_drop_fit;
pub mod inertia;
pub mod optimize;
pub mod plots;
pub mod reference;
pub mod sweep;
pub mod fmu;
pub mod master;
pub mod metrics;
pub mod model_info;
pub mod paths;
pub mod results;
pub mod run;
pub mod scenario;
pub mod slave;

pub use error::{Error, Result};
