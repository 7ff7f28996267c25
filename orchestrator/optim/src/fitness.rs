//! Fitness assignment for the binary GA and MOGA (thesis 6.3.1.1-6.3.1.2, after Fonseca and
//! Fleming 1993).
//!
//! Everything in this library *minimises* objectives; the GA's roulette wheel needs a fitness to
//! *maximise*. The thesis states its objectives as minimisations (eq. 6.1 "min MSE", eq. 6.3 "min
//! percentage error", eq. 6.4 "min 1/efficiency": efficiency is maximised by minimising its
//! inverse) and does not print the single-objective GA's fitness transform. Its MOGA "differs from
//! the standard GA by the way the fitness of each individual is assigned" (6.3.1) and uses ranking
//! (eq. 6.2) plus linear rank interpolation; its GA reference (Chipperfield and Fleming 1995, the
//! Sheffield GA toolbox) also assigns fitness by linear ranking of the objective. So the default
//! here ([`FitnessAssignment::RankInterpolated`]) uses the same rank-interpolated fitness for both:
//! for one objective, "rank = 1 + number of individuals that dominate it" reduces to 1 + number of
//! strictly better individuals. It is invariant to monotone transforms of the objective, so
//! "min J" and "max 1/J" give the same search. [`FitnessAssignment::Inverse`], `1 / (1 + J)` for
//! `J >= 0`, is offered for comparison (fitness-proportional on the raw objective; weak selection
//! pressure once the population has converged).

use serde::{Deserialize, Serialize};

use crate::pareto::domination_counts;

/// How the GA turns objective values into roulette-wheel fitness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum FitnessAssignment {
    /// Fonseca-Fleming rank (eq. 6.2) + linear interpolation N..0 over the sorted ranks,
    /// averaged within a rank (6.3.1.2). For one objective this is linear ranking.
    #[default]
    RankInterpolated,
    /// `1 / (1 + J)` (single objective only; `J < 0` is clamped to 0; failed evaluations get 0).
    Inverse,
}

/// Fonseca-Fleming rank, thesis eq. 6.2: `rank(x_i) = 1 + P_i`, `P_i` = number of individuals in
/// the population that dominate `x_i`. Non-dominated individuals have rank 1.
pub fn fonseca_fleming_ranks(objectives: &[Vec<f64>]) -> Vec<usize> {
    domination_counts(objectives).into_iter().map(|p| p + 1).collect()
}

/// Rank-interpolated fitness (thesis 6.3.1.2, Fonseca and Fleming 1993):
/// I. sort the population by rank (ties kept in index order);
/// II. assign the linear fitness `N * (N - 1 - p) / (N - 1)` to sorted position `p = 0..N-1`,
///     i.e. `N` for the best-ranked and `0` for the worst-ranked;
/// III. average the fitness within each rank, so individuals of equal rank are sampled at the same
///     rate and the total fitness stays `N^2 / 2`.
/// With `N = 1` the single individual gets fitness 1.
pub fn rank_interpolated_fitness(ranks: &[usize]) -> Vec<f64> {
    let n = ranks.len();
    if n == 0 {
        return Vec::new();
    }
    if n == 1 {
        return vec![1.0];
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (ranks[i], i));
    let nf = n as f64;
    let mut fit = vec![0.0; n];
    let mut p = 0;
    while p < n {
        let r = ranks[order[p]];
        let mut q = p;
        while q < n && ranks[order[q]] == r {
            q += 1;
        }
        // mean of N (N-1-s)/(N-1) for s in p..q
        let mean_s = (p + q - 1) as f64 / 2.0;
        let f = nf * (nf - 1.0 - mean_s) / (nf - 1.0);
        for &i in &order[p..q] {
            fit[i] = f;
        }
        p = q;
    }
    fit
}

/// Fitness of a population under `assignment` (objectives already sanitised: failures are +inf).
pub fn assign_fitness(assignment: FitnessAssignment, objectives: &[Vec<f64>]) -> Vec<f64> {
    match assignment {
        FitnessAssignment::RankInterpolated => rank_interpolated_fitness(&fonseca_fleming_ranks(objectives)),
        FitnessAssignment::Inverse => objectives
            .iter()
            .map(|o| {
                let j = o[0];
                if j.is_finite() {
                    1.0 / (1.0 + j.max(0.0))
                } else {
                    0.0
                }
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand-computed example, in the spirit of thesis Fig. 6.12 (minimise both objectives):
    ///
    /// | point | f1 | f2 | dominated by      | rank |
    /// |-------|----|----|-------------------|------|
    /// | A     | 1  | 8  | -                 | 1    |
    /// | B     | 3  | 7  | C                 | 2    |
    /// | C     | 2  | 4  | -                 | 1    |
    /// | D     | 6  | 6  | C, E, G           | 4    |
    /// | E     | 4  | 3  | -                 | 1    |
    /// | F     | 7  | 9  | A, B, C, D, E, G  | 7    |
    /// | G     | 5  | 5  | C, E              | 3    |
    /// | H     | 8  | 1  | -                 | 1    |
    ///
    /// (B is not dominated by A since 8 > 7, nor by E since 4 > 3; F is not dominated by H since
    /// 8 > 7.)
    #[test]
    fn fonseca_fleming_ranks_hand_example() {
        let pts = vec![
            vec![1.0, 8.0], // A
            vec![3.0, 7.0], // B
            vec![2.0, 4.0], // C
            vec![6.0, 6.0], // D
            vec![4.0, 3.0], // E
            vec![7.0, 9.0], // F
            vec![5.0, 5.0], // G
            vec![8.0, 1.0], // H
        ];
        let ranks = fonseca_fleming_ranks(&pts);
        assert_eq!(ranks, vec![1, 2, 1, 4, 1, 7, 3, 1]);

        // Fitness: N = 8, linear N*(7-p)/7 over sorted positions p:
        // p:      0     1     2     3     4     5     6     7
        // f:      8   48/7  40/7  32/7  24/7  16/7   8/7    0
        // rank 1 = A, C, E, H (p 0..3): mean = (8 + 48/7 + 40/7 + 32/7)/4 = 176/28 = 44/7
        // rank 2 = B (p 4): 24/7; rank 3 = G (p 5): 16/7; rank 4 = D (p 6): 8/7; rank 7 = F: 0
        let fit = rank_interpolated_fitness(&ranks);
        let want = [44.0 / 7.0, 24.0 / 7.0, 44.0 / 7.0, 8.0 / 7.0, 44.0 / 7.0, 0.0, 16.0 / 7.0, 44.0 / 7.0];
        for (f, w) in fit.iter().zip(want) {
            assert!((f - w).abs() < 1e-12, "{fit:?}");
        }
        // total fitness is N^2/2 = 32 regardless of ties
        assert!((fit.iter().sum::<f64>() - 32.0).abs() < 1e-12);
    }

    #[test]
    fn single_objective_rank_is_linear_ranking_with_ties() {
        let objs = vec![vec![3.0], vec![1.0], vec![3.0], vec![f64::INFINITY]];
        assert_eq!(fonseca_fleming_ranks(&objs), vec![2, 1, 2, 4]);
        let fit = assign_fitness(FitnessAssignment::RankInterpolated, &objs);
        // N = 4: positions 0..3 -> 4, 8/3, 4/3, 0; the two 3.0s share (8/3 + 4/3)/2 = 2
        assert_eq!(fit, vec![2.0, 4.0, 2.0, 0.0]);
        let inv = assign_fitness(FitnessAssignment::Inverse, &objs);
        assert_eq!(inv, vec![0.25, 0.5, 0.25, 0.0]);
    }
}
