//! The thesis's experiments, on top of the [`fescycle`] core. Each module is a library
//! function that takes its options, does the work (in parallel where the points are
//! independent, each evaluation with its own FMU instances), streams its tables to disk and
//! returns what it found; the `fescycle` command line (crate `fescycle-cli`) parses the
//! arguments, shows progress and draws the figures.
//!
//! - [`experiment`]: experiment files (a base scenario, fixed overrides, a `[sweep]` or an
//!   `[optimize]` table), shipped in `orchestrator/experiments/shipped/`;
//! - [`eval`]: evaluating one point of an experiment (a full run reduced to its metrics);
//! - [`sweep`]: parameter sweeps (thesis chapter 5), resumable;
//! - [`batch`]: one run per row of a CSV file of parameter sets, resumable;
//! - [`optimize`]: the thesis's GA and MOGA, and NSGA-II ([`fes_optim`]), checkpointed;
//! - [`inertia`]: crank-referred inertia tables measured through `fes_bike` (eq. 5.3,
//!   Appendix B);
//! - [`fit`]: the force-drop indicator fitted to isometric data (eq. 2.6, Table 2.6);
//! - [`reference`](mod@reference): reference knee trajectories recorded in drive mode (chapter 3.2);
//! - [`bench`](mod@bench): how fast the co-simulation is, and what the FMI boundary costs, measured in
//!   this process (the command line adds FMPy's time and a child run's peak memory);
//! - [`results`]: the README's results tables, every row of `orchestrator/results.toml` run
//!   and rendered (`fescycle results`).
//!
//! Design: docs/design.md, section "Master: experiments".

// Errors carry file, line, key and log lines; they are cold paths, so their size is fine.
#![allow(clippy::result_large_err)]

pub mod batch;
pub mod bench;
pub mod eval;
pub mod experiment;
pub mod fit;
pub mod inertia;
pub mod optimize;
pub mod reference;
pub mod results;
pub mod sweep;

/// The most worker threads [`pool`] starts (each costs a stack and a start-up; more than a
/// machine's cores only adds switching).
pub const MAX_JOBS: usize = 1024;

/// A rayon pool of `jobs` threads (default: the number of cores); 0 or more than
/// [`MAX_JOBS`] is refused.
pub fn pool(jobs: Option<usize>) -> fescycle::Result<rayon::ThreadPool> {
    if let Some(j) = jobs.filter(|&j| j == 0 || j > MAX_JOBS) {
        return Err(fescycle::Error::Tool { what: "experiment", message: format!("jobs = {j}: give 1 to {MAX_JOBS} worker threads") });
    }
    let n = jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)).max(1);
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| fescycle::Error::Tool { what: "experiment", message: format!("cannot start {n} worker threads: {e}") })
}
