//! The binary GA operators of thesis 6.2.1.1 (selection, crossover, mutation; Figs. 6.2-6.3),
//! as in the Sheffield GA toolbox the thesis cites (Chipperfield and Fleming 1995: `rws`/`sus`,
//! `xovsp`, `mut`).

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Fitness-proportional selection scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Selection {
    /// Roulette wheel: each of the `k` picks spins independently (toolbox `rws`). The thesis says
    /// only "fitness-proportional"; this is the default.
    #[default]
    Roulette,
    /// Stochastic universal sampling (toolbox `sus`): one spin, `k` equally spaced pointers.
    /// Same expected counts, lower variance.
    StochasticUniversal,
}

/// Select `k` indices with probability proportional to `fitness` (all `>= 0`). If the total
/// fitness is zero or not finite, selection is uniform.
pub fn select(selection: Selection, fitness: &[f64], k: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let n = fitness.len();
    assert!(n > 0);
    let mut cum = Vec::with_capacity(n);
    let mut total = 0.0;
    for &f in fitness {
        total += if f.is_finite() && f > 0.0 { f } else { 0.0 };
        cum.push(total);
    }
    if total.is_nan() || total <= 0.0 || !total.is_finite() {
        return (0..k).map(|_| rng.random_range(0..n)).collect();
    }
    // first index whose cumulative fitness exceeds u (never an individual with zero fitness)
    let pick = |u: f64| -> usize { cum.partition_point(|&c| c <= u).min(n - 1) };
    match selection {
        Selection::Roulette => (0..k).map(|_| pick(rng.random::<f64>() * total)).collect(),
        Selection::StochasticUniversal => {
            let step = total / k as f64;
            let start = rng.random::<f64>() * step;
            (0..k).map(|i| pick(start + i as f64 * step)).collect()
        }
    }
}

/// Single-point crossover (Fig. 6.2): with probability `pc` cut both parents at the same point,
/// chosen uniformly in `1..len` (both children non-trivial), and swap the tails; otherwise the
/// children are copies of the parents.
pub fn single_point_crossover(a: &[bool], b: &[bool], pc: f64, rng: &mut ChaCha8Rng) -> (Vec<bool>, Vec<bool>) {
    let len = a.len();
    let mut c1 = a.to_vec();
    let mut c2 = b.to_vec();
    if len >= 2 && rng.random::<f64>() < pc {
        let cut = rng.random_range(1..len);
        c1[cut..].copy_from_slice(&b[cut..]);
        c2[cut..].copy_from_slice(&a[cut..]);
    }
    (c1, c2)
}

/// Bit mutation (Fig. 6.3): flip every bit independently with probability `pm` (the thesis's 0.01
/// is read as a per-bit probability, as in the toolbox's `mut`).
pub fn bit_mutation(chrom: &mut [bool], pm: f64, rng: &mut ChaCha8Rng) {
    for bit in chrom.iter_mut() {
        if rng.random::<f64>() < pm {
            *bit = !*bit;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn selection_is_fitness_proportional() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let fit = [1.0, 0.0, 3.0];
        for sel in [Selection::Roulette, Selection::StochasticUniversal] {
            let picks = select(sel, &fit, 40_000, &mut rng);
            let c0 = picks.iter().filter(|&&i| i == 0).count() as f64 / 40_000.0;
            let c1 = picks.iter().filter(|&&i| i == 1).count();
            assert_eq!(c1, 0);
            assert!((c0 - 0.25).abs() < 0.01, "{sel:?} {c0}");
        }
        let sus = select(Selection::StochasticUniversal, &[1.0, 1.0, 2.0], 4, &mut rng);
        let mut counts = [0; 3];
        sus.iter().for_each(|&i| counts[i] += 1);
        assert_eq!(counts, [1, 1, 2]);
    }

    #[test]
    fn crossover_swaps_tails() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let a = vec![false; 10];
        let b = vec![true; 10];
        let (c1, c2) = single_point_crossover(&a, &b, 1.0, &mut rng);
        let cut = c1.iter().position(|&x| x).unwrap();
        assert!((1..10).contains(&cut));
        assert!(c1[..cut].iter().all(|x| !x) && c1[cut..].iter().all(|&x| x));
        assert!(c2[..cut].iter().all(|&x| x) && c2[cut..].iter().all(|x| !x));
        let (d1, d2) = single_point_crossover(&a, &b, 0.0, &mut rng);
        assert_eq!((d1, d2), (a, b));
    }

    #[test]
    fn mutation_rate() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut c = vec![false; 100_000];
        bit_mutation(&mut c, 0.01, &mut rng);
        let flips = c.iter().filter(|&&x| x).count();
        assert!((flips as i64 - 1000).abs() < 150, "{flips}");
    }
}
