//! Experiment files (TOML): a base scenario, fixed overrides, and either a `[sweep]` or an
//! `[optimize]` table. See `orchestrator/experiments/shipped/example.toml` for a commented
//! example.
//!
//! ```toml
//! name = "ch5.4 gear ratios"
//! base = "example"              # a shipped scenario name, or a path relative to this file
//! stop_time = 10.0              # optional overrides of the base scenario
//! step = 0.005
//! metrics_from_time = 2.0
//!
//! [parameters.controller]       # fixed overrides, as in a scenario file
//! clutch_logic = "boolean_crank"   # a mode by item name (or its value, 1)
//!
//! [sweep]
//! combine = "grid"              # "grid" (default: every combination) or "zip" (i-th together)
//! [sweep.parameters]            # "instance.variable" = a list or a range
//! "bike.gear_ratio" = { from = 0.33, to = 3.0, count = 58, group = "r" }
//! "controller.favsf" = { from = 0.33, to = 3.0, count = 58, group = "r" }
//! "bike.crank_x" = { values = [0.65, 0.70] }
//! "controller.push_end" = { from = 120, to = 150, step = 10, unit = "deg" }
//! ```
//!
//! Parameters in the same `group` are zipped (equal lengths); groups and ungrouped parameters
//! are combined as a grid, the first one written varying slowest.
//!
//! ```toml
//! [optimize]
//! algorithm = "ga"              # "ga" | "moga" | "nsga2"
//! generations = 60              # evaluated populations, including the initial one
//! population = 40
//! seed = 1
//! objectives = ["cadence_mse"]  # metric names, or { metric = "...", transform = "1/x", scale = 100 }
//! [optimize.variables]
//! "controller.k1_error_gain" = { from = 0.0005, to = 0.05, label = "K1" }
//! "controller.push_start" = { from = 0, to = 60, unit = "deg", label = "K8" }
//! [optimize.ga]                 # optional; defaults are the thesis's (6.2.2.3)
//! crossover_probability = 0.8
//! ```
//!
//! Every error names the experiment file, the line and the key; variable names and units are
//! checked against the models when the system is built ([`Experiment::validate`]).
//!
//! - [`types`]: the experiment, its sweep or optimisation, and the table cells they write;
//! - [`parse`]: the file read into them (the top level and `[sweep]`), and
//!   [`optimize_table`]: its `[optimize]` or `[tune]` table.
//!
//! Values, overrides and `instance.variable` are read by the core ([`fescycle::values`]), the
//! same way as in scenario files.

pub mod optimize_table;
pub mod parse;
pub mod types;

pub use types::*;

