//! One module per `fescycle` command: its arguments (clap) and what it does with them, on top
//! of the core (`fescycle`) and the experiments (`fescycle-experiments`).

pub mod batch;
pub mod bench;
pub mod experiment_args;
pub mod fit;
pub mod inertia;
pub mod optimize;
pub mod reference;
pub mod results;
pub mod run;
pub mod ssp;
pub mod sweep;
