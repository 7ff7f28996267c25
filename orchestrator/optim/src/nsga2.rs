//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002), the modern reference beside the thesis's
//! MOGA. Real-coded, following Deb's reference C implementation (nsga2-v1.1):
//!
//! * initial population uniform in the bounds;
//! * mating selection: binary tournaments with the crowded-comparison operator (lower front rank
//!   wins, then larger crowding distance, then a coin flip) over consecutive entries of random
//!   permutations of the population (each individual takes part in two tournaments per
//!   permutation pair when the population is a multiple of 4, as in Deb's code);
//! * simulated binary crossover (SBX, bounded form) with probability 0.9 per pair, each variable
//!   crossed with probability 0.5, distribution index eta_c = 20;
//! * polynomial mutation (bounded form) with probability 1/n per variable, eta_m = 20;
//! * environmental selection from parents + offspring (2N) by fast non-dominated sorting and
//!   crowding distance ([`crate::pareto::fast_non_dominated_sort`], [`crowding_distance`]).
//!
//! Failed evaluations carry +inf objectives: every finite point dominates them, so they sink to
//! the last fronts and leave at the next environmental selection.
//!
//! Why not the `moors` crate (v0.2.11, the Rust NSGA-II/III crate): its fitness
//! callback is a `Fn(&Array2<f64>) -> Array2<f64>` (no `FnMut`, no per-individual failure), its
//! RNG is `rand::rngs::StdRng` held inside the algorithm with no way to serialise or restore it and
//! no per-generation state export, so checkpoint/resume with identical results is impossible
//! without forking it; it also needs edition 2024 (this workspace promises Rust 1.80) and pulls in
//! faer, ndarray, ndarray-stats, rand_distr and derive_builder. NSGA-II is ~200 lines here.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::pareto::fast_non_dominated_sort;

/// NSGA-II settings. `Default` = Deb et al. (2002) / pymoo defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Nsga2Config {
    /// Population size N (parents; N offspring per generation). Default 100.
    pub population: usize,
    /// SBX probability per mating pair. Default 0.9.
    pub crossover_probability: f64,
    /// SBX distribution index eta_c. Default 20.
    pub crossover_eta: f64,
    /// Polynomial-mutation probability per variable; `None` = 1 / number of variables.
    pub mutation_probability: Option<f64>,
    /// Polynomial-mutation distribution index eta_m. Default 20.
    pub mutation_eta: f64,
}

impl Default for Nsga2Config {
    fn default() -> Self {
        Nsga2Config {
            population: 100,
            crossover_probability: 0.9,
            crossover_eta: 20.0,
            mutation_probability: None,
            mutation_eta: 20.0,
        }
    }
}

impl Nsga2Config {
    /// Range checks; the message names the setting, its value and the allowed range.
    pub fn validate(&self) -> Result<(), String> {
        if self.population < 2 {
            return Err(format!("population = {} must be at least 2", self.population));
        }
        if !(0.0..=1.0).contains(&self.crossover_probability) {
            return Err(format!("crossover_probability = {} must be in [0, 1]", self.crossover_probability));
        }
        if let Some(p) = self.mutation_probability {
            if !(0.0..=1.0).contains(&p) {
                return Err(format!("mutation_probability = {p} must be in [0, 1]"));
            }
        }
        for (name, eta) in [("crossover_eta", self.crossover_eta), ("mutation_eta", self.mutation_eta)] {
            if !(eta.is_finite() && eta >= 0.0) {
                return Err(format!("{name} = {eta} must be finite and >= 0"));
            }
        }
        Ok(())
    }
}

/// The current NSGA-II population with its front ranks (1 = non-dominated) and crowding distances.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RealPopulation {
    pub x: Vec<Vec<f64>>,
    pub objectives: Vec<Vec<f64>>,
    pub rank: Vec<usize>,
    pub crowding: Vec<f64>,
}

/// Crowding distance of the members of one front (Deb 2002, sec. III-B): boundary points get
/// +inf, interior points the sum over objectives of the normalised gap between their neighbours.
/// An objective with zero or non-finite range adds nothing to interior points. Sorting ties are
/// broken by index so the result is deterministic.
pub fn crowding_distance(objectives: &[Vec<f64>], front: &[usize]) -> Vec<f64> {
    let k = front.len();
    let mut d = vec![0.0; k];
    if k == 0 {
        return d;
    }
    if k <= 2 {
        return vec![f64::INFINITY; k];
    }
    let m = objectives[front[0]].len();
    #[allow(clippy::needless_range_loop)]
    for j in 0..m {
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&a, &b| objectives[front[a]][j].total_cmp(&objectives[front[b]][j]).then(a.cmp(&b)));
        d[order[0]] = f64::INFINITY;
        d[order[k - 1]] = f64::INFINITY;
        let range = objectives[front[order[k - 1]]][j] - objectives[front[order[0]]][j];
        if !(range.is_finite() && range > 0.0) {
            continue;
        }
        for p in 1..k - 1 {
            let gap = objectives[front[order[p + 1]]][j] - objectives[front[order[p - 1]]][j];
            if gap.is_finite() {
                d[order[p]] += gap / range;
            }
        }
    }
    d
}

/// Uniform random initial population.
pub fn initial(cfg: &Nsga2Config, bounds: &[(f64, f64)], rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    (0..cfg.population)
        .map(|_| bounds.iter().map(|&(lo, hi)| lo + (hi - lo) * rng.random::<f64>()).collect())
        .collect()
}

/// Rank and crowding of a whole population (used for the initial one).
pub fn rank_population(x: Vec<Vec<f64>>, objectives: Vec<Vec<f64>>) -> RealPopulation {
    let n = x.len();
    let mut rank = vec![0; n];
    let mut crowding = vec![0.0; n];
    for (r, front) in fast_non_dominated_sort(&objectives).iter().enumerate() {
        let d = crowding_distance(&objectives, front);
        for (p, &i) in front.iter().enumerate() {
            rank[i] = r + 1;
            crowding[i] = d[p];
        }
    }
    RealPopulation { x, objectives, rank, crowding }
}

fn shuffled(n: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = rng.random_range(0..=i);
        v.swap(i, j);
    }
    v
}

/// Crowded-comparison binary tournament.
fn tournament(pop: &RealPopulation, a: usize, b: usize, rng: &mut ChaCha8Rng) -> usize {
    if pop.rank[a] != pop.rank[b] {
        return if pop.rank[a] < pop.rank[b] { a } else { b };
    }
    if pop.crowding[a] > pop.crowding[b] {
        return a;
    }
    if pop.crowding[b] > pop.crowding[a] {
        return b;
    }
    if rng.random::<f64>() <= 0.5 {
        a
    } else {
        b
    }
}

/// Bounded SBX of Deb's nsga2 code (realcross).
fn sbx(cfg: &Nsga2Config, bounds: &[(f64, f64)], p1: &[f64], p2: &[f64], rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let mut c1 = p1.to_vec();
    let mut c2 = p2.to_vec();
    if rng.random::<f64>() > cfg.crossover_probability {
        return (c1, c2);
    }
    let eta = cfg.crossover_eta;
    for i in 0..p1.len() {
        if rng.random::<f64>() > 0.5 {
            continue;
        }
        if (p1[i] - p2[i]).abs() <= 1e-14 {
            continue;
        }
        let (yl, yu) = bounds[i];
        let (y1, y2) = if p1[i] < p2[i] { (p1[i], p2[i]) } else { (p2[i], p1[i]) };
        let u = rng.random::<f64>();
        let betaq = |beta: f64| -> f64 {
            let alpha = 2.0 - libm::pow(beta, -(eta + 1.0));
            if u <= 1.0 / alpha {
                libm::pow(u * alpha, 1.0 / (eta + 1.0))
            } else {
                libm::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0))
            }
        };
        let b1 = betaq(1.0 + 2.0 * (y1 - yl) / (y2 - y1));
        let mut a = 0.5 * ((y1 + y2) - b1 * (y2 - y1));
        let b2 = betaq(1.0 + 2.0 * (yu - y2) / (y2 - y1));
        let mut b = 0.5 * ((y1 + y2) + b2 * (y2 - y1));
        a = a.clamp(yl, yu);
        b = b.clamp(yl, yu);
        if rng.random::<f64>() <= 0.5 {
            c1[i] = b;
            c2[i] = a;
        } else {
            c1[i] = a;
            c2[i] = b;
        }
    }
    (c1, c2)
}

/// Bounded polynomial mutation of Deb's nsga2 code (real_mutate_ind).
fn polynomial_mutation(cfg: &Nsga2Config, bounds: &[(f64, f64)], x: &mut [f64], rng: &mut ChaCha8Rng) {
    let pm = cfg.mutation_probability.unwrap_or(1.0 / x.len() as f64);
    let eta = cfg.mutation_eta;
    for i in 0..x.len() {
        if rng.random::<f64>() > pm {
            continue;
        }
        let (yl, yu) = bounds[i];
        let y = x[i];
        let d1 = (y - yl) / (yu - yl);
        let d2 = (yu - y) / (yu - yl);
        let u = rng.random::<f64>();
        let pow = 1.0 / (eta + 1.0);
        let dq = if u <= 0.5 {
            let val = 2.0 * u + (1.0 - 2.0 * u) * libm::pow(1.0 - d1, eta + 1.0);
            libm::pow(val, pow) - 1.0
        } else {
            let val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * libm::pow(1.0 - d2, eta + 1.0);
            1.0 - libm::pow(val, pow)
        };
        x[i] = (y + dq * (yu - yl)).clamp(yl, yu);
    }
}

/// N offspring of `pop`: tournaments, SBX, polynomial mutation.
pub fn offspring(cfg: &Nsga2Config, bounds: &[(f64, f64)], pop: &RealPopulation, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let n = pop.x.len();
    let need = cfg.population;
    let mut stream: Vec<usize> = Vec::new();
    let mut pos = 0;
    let mut next = |rng: &mut ChaCha8Rng| -> usize {
        if pos >= stream.len() {
            stream = shuffled(n, rng);
            pos = 0;
        }
        pos += 1;
        stream[pos - 1]
    };
    let mut children = Vec::with_capacity(need + 1);
    while children.len() < need {
        let (a, b) = (next(rng), next(rng));
        let p1 = tournament(pop, a, b, rng);
        let (a, b) = (next(rng), next(rng));
        let p2 = tournament(pop, a, b, rng);
        let (mut c1, mut c2) = sbx(cfg, bounds, &pop.x[p1], &pop.x[p2], rng);
        polynomial_mutation(cfg, bounds, &mut c1, rng);
        polynomial_mutation(cfg, bounds, &mut c2, rng);
        children.push(c1);
        children.push(c2);
    }
    children.truncate(need);
    children
}

/// Environmental selection: the best N of parents + offspring by front, then crowding.
pub fn survive(cfg: &Nsga2Config, pop: RealPopulation, x: Vec<Vec<f64>>, objectives: Vec<Vec<f64>>) -> RealPopulation {
    let mut all_x = pop.x;
    all_x.extend(x);
    let mut all_o = pop.objectives;
    all_o.extend(objectives);
    let n = cfg.population;
    let mut out = RealPopulation { x: Vec::new(), objectives: Vec::new(), rank: Vec::new(), crowding: Vec::new() };
    for (r, front) in fast_non_dominated_sort(&all_o).iter().enumerate() {
        if out.x.len() >= n {
            break;
        }
        let d = crowding_distance(&all_o, front);
        let mut order: Vec<usize> = (0..front.len()).collect();
        if out.x.len() + front.len() > n {
            order.sort_by(|&a, &b| d[b].total_cmp(&d[a]).then(a.cmp(&b)));
            order.truncate(n - out.x.len());
        }
        for p in order {
            let i = front[p];
            out.x.push(all_x[i].clone());
            out.objectives.push(all_o[i].clone());
            out.rank.push(r + 1);
            out.crowding.push(d[p]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn crowding_distance_hand_example() {
        // front on a line: (0,4), (1,3), (3,1), (4,0): ranges 4 and 4
        let o = vec![vec![0.0, 4.0], vec![1.0, 3.0], vec![3.0, 1.0], vec![4.0, 0.0]];
        let d = crowding_distance(&o, &[0, 1, 2, 3]);
        assert_eq!(d[0], f64::INFINITY);
        assert_eq!(d[3], f64::INFINITY);
        // (1,3): neighbours (0,4),(3,1): 3/4 + 3/4 = 1.5; (3,1): (1,3),(4,0): 3/4 + 3/4
        assert!((d[1] - 1.5).abs() < 1e-12 && (d[2] - 1.5).abs() < 1e-12);
    }

    #[test]
    fn operators_stay_in_bounds() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let cfg = Nsga2Config { crossover_probability: 1.0, mutation_probability: Some(1.0), ..Default::default() };
        let bounds = vec![(0.0, 1.0), (-2.0, 3.0)];
        for _ in 0..2000 {
            let p1 = vec![rng.random::<f64>(), -2.0 + 5.0 * rng.random::<f64>()];
            let p2 = vec![rng.random::<f64>(), -2.0 + 5.0 * rng.random::<f64>()];
            let (mut c1, mut c2) = sbx(&cfg, &bounds, &p1, &p2, &mut rng);
            polynomial_mutation(&cfg, &bounds, &mut c1, &mut rng);
            polynomial_mutation(&cfg, &bounds, &mut c2, &mut rng);
            for c in [&c1, &c2] {
                for (v, &(lo, hi)) in c.iter().zip(&bounds) {
                    assert!(v.is_finite() && *v >= lo && *v <= hi);
                }
            }
        }
    }

    #[test]
    fn survival_keeps_first_fronts_and_extremes() {
        let cfg = Nsga2Config { population: 3, ..Default::default() };
        let pop = rank_population(
            vec![vec![0.0], vec![1.0], vec![2.0]],
            vec![vec![0.0, 3.0], vec![1.0, 1.9], vec![5.0, 5.0]],
        );
        assert_eq!(pop.rank, vec![1, 1, 2]);
        let next = survive(
            &cfg,
            pop,
            vec![vec![3.0], vec![4.0]],
            vec![vec![3.0, 0.0], vec![f64::INFINITY, f64::INFINITY]],
        );
        // front 1 = (0,3), (1,1.9), (3,0): all three kept, the rest dropped
        assert_eq!(next.x, vec![vec![0.0], vec![1.0], vec![3.0]]);
        assert_eq!(next.rank, vec![1, 1, 1]);
    }
}
