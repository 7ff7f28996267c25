//! The thesis's multi-objective GA (6.3.1, Fig. 6.11): Fonseca and Fleming's (1993) MOGA.
//!
//! "MOGA differs from the standard GA by the way the fitness of each individual is assigned.
//! Other parts, operators, of the algorithm such as selection, crossover and mutation are the same
//! as those in GA." So this module only supplies the fitness; breeding is [`crate::ga::breed`]
//! with the same [`crate::ga::GaConfig`] (40 individuals, 20-bit Gray genes, single-point crossover
//! 0.8, bit mutation 0.01, roulette, no elitism by default).
//!
//! * Ranking, eq. 6.2: `rank = 1 + number of individuals that dominate it`
//!   ([`crate::fitness::fonseca_fleming_ranks`]).
//! * Fitness, 6.3.1.2: sort by rank, interpolate linearly from N (best) to 0 (worst), average within
//!   each rank ([`crate::fitness::rank_interpolated_fitness`]).
//! * Niche sharing (fitness sharing in objective space, part of Fonseca and Fleming's original
//!   paper) is not described in the thesis and is not implemented.
//! * The thesis's Fig. 6.13 shows "the non-dominated solutions obtained from MOGA after 100
//!   iterations"; without elitism the final population may lose front members, so the library's
//!   non-dominated set is taken over *all evaluated points* (the archive), and the hypervolume
//!   history is the archive's.

use crate::fitness::{fonseca_fleming_ranks, rank_interpolated_fitness};

/// MOGA fitness of a population (objectives sanitised, failures +inf so they rank last).
pub fn moga_fitness(objectives: &[Vec<f64>]) -> Vec<f64> {
    rank_interpolated_fitness(&fonseca_fleming_ranks(objectives))
}
