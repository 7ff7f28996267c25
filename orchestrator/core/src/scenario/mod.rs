//! Scenario files (TOML): what to simulate, written by hand.
//!
//! ```toml
//! name = "ch4.5.2 cadence control with the flywheel"
//! description = "optional free text"
//!
//! [simulation]
//! start_time = 0.0                 # s, default 0
//! stop_time = 10.0                 # s, required
//! step = 0.005                     # s, communication step, default 0.005 (200 Hz)
//! algorithm = "gauss-seidel"       # or "jacobi"; default gauss-seidel
//! order = ["controller", "muscle_right", "muscle_left", "bike"]   # default: [instances] order
//! initialization = "exchange"      # default: initial values exchanged in Initialization
//!                                  # Mode until consistent; "zero-inputs": none (connected
//!                                  # inputs 0 in the first step, as FMPy's simulate_ssp)
//! time_grid = "step-count"         # default: t_k = start + k step; "nanoseconds": integer
//!                                  # nanoseconds, libcosim's clock
//!
//! [instances]                      # name = FMU file
//! bike = "fes_bike.fmu"
//!
//! [parameters.bike]                # numbers, integers, booleans, strings,
//! gear_ratio = 0.83                # or "<number> <unit>" in the variable's unit or one of
//! initial_crank_angle = "110 deg"  # its display units ("10 deg", "35 rpm"); an
//!                                  # enumeration by item name ("grow") or value; also start
//!                                  # values of states (initial="exact")
//!
//! [[connections]]
//! from = "controller.right_pulse_width"
//! to = "muscle_right.pulse_width"
//!
//! [[inputs]]                       # a CSV table driving inputs
//! file = "knee_reference.csv"      # relative to the scenario file
//! x = "time"                       # what the table is indexed by: "time" (default) or an
//!                                  # "instance.variable" (e.g. "bike.crank_angle")
//! x_column = "time"                # the CSV column of x (default "time", or the variable's name)
//! period = 6.283185307179586       # optional: x is taken modulo period
//! interpolation = "linear"         # or "hold" (previous row); a repeated x writes a step;
//!                                  # Integer, Boolean, String and discrete Real inputs are
//!                                  # always held; String columns are read as text
//! columns = { right_knee = "controller.right_knee_reference" }
//! units = { right_knee = "deg" }   # optional: the columns' units (default the target's unit)
//!
//! [record]
//! variables = ["bike.crank_speed", "controller.right_pulse_width"]
//! interval = 0.005                 # s, a multiple of step; default every step
//!
//! [metrics]
//! from_time = 2.0                  # s: metrics are computed from this time on
//!
//! [parameter_files]                # instance = a TOML file (or a list of them) of flat
//! muscle_right = "force_drop_params.toml"  # `name = value` parameters, relative to the
//!                                  # scenario file (e.g. `fescycle fit force-drop` output);
//!                                  # [parameters.<instance>] entries override them
//! ```
//!
//! Parsing checks everything that does not need the FMUs (syntax, unknown keys, types, ranges,
//! instance names). Variables, units and connection types are checked against the
//! modelDescriptions when the system is built ([`crate::system::System::build`]). Every error
//! names the file, the line and the key.
//!
//! - [`types`]: the scenario and its parts, and the changes made to one in code;
//! - [`parse`]: the file read into them, one function per TOML section; [`parse::keys`] lists
//!   every key the file accepts, read from the sections' raw shapes (the shipped
//!   `orchestrator/scenarios/example.toml` is tested to show them all).
//!
//! Variable references, parameter values, overrides and the steps check are the core's one
//! way in for a value ([`crate::values`]); they are re-exported here as a scenario's parts.

pub mod parse;
pub mod types;

pub use crate::values::{parse_quantity, Override, ParamValue, VarRef};
pub use types::*;
