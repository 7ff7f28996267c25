//! `fes-optim`: the optimisation algorithms of the thesis's chapter 6 and a modern reference,
//! as a pure library (no simulation). `fescycle optimize` supplies the objective as a batch
//! callback that evaluates a whole population (in parallel, each candidate a scenario run).
//!
//! | module | what | thesis |
//! |---|---|---|
//! | [`gray`] | binary <-> Gray code, gene decoding onto a range | 6.2.2.3 ("20 bits, Gray coding") |
//! | [`operators`] | roulette/SUS selection, single-point crossover, bit mutation | 6.2.1.1, Figs. 6.2-6.3 |
//! | [`fitness`] | Fonseca-Fleming rank, rank-interpolated fitness | eq. 6.2, 6.3.1.2 |
//! | [`ga`] | the binary GA (40 individuals, crossover 0.8, mutation 0.01) | 6.2.1, 6.2.2.3-6.2.2.4 |
//! | [`moga`] | MOGA = the GA with Fonseca-Fleming fitness | 6.3.1 |
//! | [`nsga2`] | NSGA-II (Deb 2002), real-coded, SBX + polynomial mutation | - (modern reference) |
//! | [`pareto`] | dominance, non-dominated sort, hypervolume, choice rule | 6.3, Fig. 6.12 |
//! | [`run`] | config, resumable run, reports, results, [`optimise`] | Figs. 6.1, 6.11 |
//! | [`checkpoint`] | serialisable snapshot of a run, [`Run::checkpoint`] / [`Run::resume`] | - |
//! | [`error`] | [`OptimError`], the one error type (driver and checkpoints) | - |
//! | [`test_functions`] | sphere, Rastrigin, ZDT1 | - |
//!
//! Minimisation throughout. The thesis's objectives are already minimisations (eq. 6.1 cadence
//! MSE; eq. 6.3 percentage error; eq. 6.4 `1 / efficiency`, i.e. maximal efficiency); the mapping
//! to the roulette wheel's fitness is documented in [`fitness`].
//!
//! How the GA and MOGA follow thesis 6.2-6.3 and where they had to choose: docs/design.md,
//! section "Master: optimisation algorithms".
//!
//! ```
//! use fes_optim::{optimise, Config, Control, Variable, test_functions::{batch, sphere}};
//! let vars = (0..3).map(|i| Variable::new(format!("x{i}"), -5.0, 5.0)).collect();
//! let res = optimise(Config::ga(vars, 20), 7, batch(|x| vec![sphere(x)]), |_, _| Control::Continue).unwrap();
//! assert_eq!(res.history.len(), 20);
//! assert_eq!(res.evaluated.len(), 800);
//! ```

pub mod checkpoint;
pub mod error;
pub mod fitness;
pub mod ga;
pub mod gray;
pub mod moga;
pub mod nsga2;
pub mod operators;
pub mod pareto;
pub mod run;
pub mod test_functions;

pub use checkpoint::Checkpoint;
pub use error::OptimError;
pub use fitness::FitnessAssignment;
pub use ga::GaConfig;
pub use nsga2::Nsga2Config;
pub use operators::Selection;
pub use run::{optimise, Algorithm, Config, Control, Evaluated, GenerationReport, Individual, Run, RunResult, Variable};
