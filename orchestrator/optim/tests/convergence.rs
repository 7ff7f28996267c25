//! Issue 7: "on standard test functions (sphere, Rastrigin for the GA; ZDT1 for MOGA and NSGA-II)
//! the algorithms converge within stated budgets (hypervolume thresholds for the multi-objective
//! ones)". All runs use the thesis's settings unless stated (GA/MOGA: 40 individuals, 20-bit Gray
//! genes, single-point crossover 0.8, bit mutation 0.01, roulette on rank-interpolated fitness, no
//! elitism). Thresholds were set from 30-seed surveys (numbers in each test) with margin; the
//! tests use fixed seeds, so they are deterministic.

use fes_optim::test_functions::{batch, rastrigin, sphere, zdt1, zdt1_front_hypervolume};
use fes_optim::{optimise, Config, Control, RunResult, Variable};
use rand::{Rng, SeedableRng};

fn vars(n: usize, lo: f64, hi: f64) -> Vec<Variable> {
    (0..n).map(|i| Variable::new(format!("x{i}"), lo, hi)).collect()
}

fn run(config: Config, seed: u64, f: fn(&[f64]) -> Vec<f64>) -> RunResult {
    optimise(config, seed, batch(f), |_, _| Control::Continue).unwrap()
}

fn random_search_best(n: usize, lo: f64, hi: f64, evals: usize, seed: u64, f: fn(&[f64]) -> f64) -> f64 {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1000 + seed);
    (0..evals)
        .map(|_| {
            let x: Vec<f64> = (0..n).map(|_| lo + (hi - lo) * rng.random::<f64>()).collect();
            f(&x)
        })
        .fold(f64::INFINITY, f64::min)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// 5-D sphere on [-5.12, 5.12]^5, 40 x 100 = 4000 evaluations. Survey over seeds 0..30:
/// best-so-far median 2.7e-4, worst 2.7e-3. Asserted: every seed of 0..6 below 5e-3, median
/// below 1e-3, and the convergence curve (best so far) monotone.
#[test]
fn ga_sphere_5d_40x100() {
    let mut finals = Vec::new();
    for seed in 0..6 {
        let r = run(Config::ga(vars(5, -5.12, 5.12), 100), seed, |x| vec![sphere(x)]);
        assert_eq!(r.evaluated.len(), 4000);
        let best = r.history.last().unwrap().best_so_far[0];
        assert!(best < 5e-3, "seed {seed}: best {best}");
        assert!(r.history.windows(2).all(|w| w[1].best_so_far[0] <= w[0].best_so_far[0]));
        assert_eq!(r.chosen.as_ref().unwrap().objectives[0], best);
        // random search with the same budget gets nowhere near
        assert!(random_search_best(5, -5.12, 5.12, 4000, seed, sphere) > 100.0 * best);
        finals.push(best);
    }
    let m = median(finals.clone());
    assert!(m < 1e-3, "median {m}, all {finals:?}");
}

/// 5-D Rastrigin on [-5.12, 5.12]^5, 40 x 100. Without elitism the thesis's GA usually ends in
/// a local basin near the optimum (value ~ 1-5, i.e. a few coordinates at +-1). Survey over seeds
/// 0..30: best-so-far median 4.0, worst 13.0. Asserted: each of seeds 0..6 below 15 and below the
/// best of 4000 random points, median below 6.
#[test]
fn ga_rastrigin_5d_40x100() {
    let mut finals = Vec::new();
    for seed in 0..6 {
        let r = run(Config::ga(vars(5, -5.12, 5.12), 100), seed, |x| vec![rastrigin(x)]);
        let best = r.history.last().unwrap().best_so_far[0];
        let rs = random_search_best(5, -5.12, 5.12, 4000, seed, rastrigin);
        assert!(best < 15.0 && best < rs, "seed {seed}: GA {best}, random search {rs}");
        finals.push(best);
    }
    let m = median(finals.clone());
    assert!(m < 6.0, "median {m}, all {finals:?}");
}

fn zdt1_hv_ratio(config: Config, seed: u64) -> (f64, RunResult) {
    let mut config = config;
    config.reference_point = Some(vec![1.1, 1.1]);
    let r = run(config, seed, zdt1);
    let hv = r.history.last().unwrap().hypervolume.unwrap();
    // history's hypervolume is the archive's non-dominated set, non-decreasing
    assert!(r.history.windows(2).all(|w| w[1].hypervolume.unwrap() >= w[0].hypervolume.unwrap() - 1e-15));
    (hv / zdt1_front_hypervolume(1.1, 1.1), r)
}

fn two() -> Vec<String> {
    vec!["f1".into(), "f2".into()]
}

/// The true ZDT1 hypervolume against (1.1, 1.1), closed form vs. a dense sample of the front.
#[test]
fn zdt1_true_hypervolume() {
    let exact = zdt1_front_hypervolume(1.1, 1.1);
    assert!((exact - (1.1 - 1.0 / 3.0 + 0.11)).abs() < 1e-15);
    let n = 100_000;
    let front: Vec<Vec<f64>> = (0..=n).map(|i| i as f64 / n as f64).map(|f1| vec![f1, 1.0 - f1.sqrt()]).collect();
    let sampled = fes_optim::pareto::hypervolume_2d(&front, [1.1, 1.1]);
    assert!(sampled < exact && exact - sampled < 1e-4, "{sampled} vs {exact}");
}

/// NSGA-II on 30-variable ZDT1, 100 x 250 = 25,000 evaluations. Survey over seeds 0..8:
/// hypervolume ratio 0.997-0.998 (0.96-0.98 after 100 generations). Asserted: > 0.99 for seeds
/// 0..3, and the non-dominated set lies near the true front (mean g - 1 below 0.01).
#[test]
fn nsga2_zdt1_30d_100x250() {
    for seed in 0..3 {
        let (ratio, r) = zdt1_hv_ratio(Config::nsga2(vars(30, 0.0, 1.0), two(), 250), seed);
        assert!(ratio > 0.99, "seed {seed}: HV ratio {ratio}");
        assert_eq!(r.evaluated.len(), 25_000);
        let pop_g: f64 = r
            .final_population
            .iter()
            .map(|i| 9.0 * i.x[1..].iter().sum::<f64>() / 29.0)
            .sum::<f64>()
            / r.final_population.len() as f64;
        assert!(pop_g < 0.01, "seed {seed}: mean g-1 {pop_g}");
        let c = r.chosen.unwrap();
        assert!(c.objectives[0] > 0.1 && c.objectives[0] < 0.6, "chosen {:?}", c.objectives);
    }
}

/// The thesis's MOGA on ZDT1 with 11 variables (the size of the thesis's K1..K11 problem, 220-bit
/// chromosome) at the thesis's budget, 40 x 100 = 4000 evaluations. Survey over seeds 0..30:
/// hypervolume ratio 0.56-0.78 (0.83-0.89 after 250 generations). Asserted: > 0.45 for each of
/// seeds 0..5 and mean > 0.6. Against NSGA-II at the same 4000 evaluations (100 x 40; survey
/// 0.96-0.98) the MOGA is always worse, and NSGA-II exceeds 0.95.
///
/// (On the standard 30-variable ZDT1 the MOGA with per-bit mutation 0.01 on its 600-bit
/// chromosome, ~6 flips per child, only reaches 0.05-0.23 at 40 x 100 and ~0.4 at 40 x 600;
/// with mutation 0.002 it reaches 0.84-0.92 at 40 x 600. Not asserted, only recorded.)
#[test]
fn moga_vs_nsga2_zdt1_11d_4000_evaluations() {
    let mut sum = 0.0;
    let seeds = 0..5;
    for seed in seeds.clone() {
        let (moga, r) = zdt1_hv_ratio(Config::moga(vars(11, 0.0, 1.0), two(), 100), seed);
        assert_eq!(r.evaluated.len(), 4000);
        assert!(moga > 0.45, "seed {seed}: MOGA HV ratio {moga}");
        let (nsga, r2) = zdt1_hv_ratio(Config::nsga2(vars(11, 0.0, 1.0), two(), 40), seed);
        assert_eq!(r2.evaluated.len(), 4000);
        assert!(nsga > 0.95 && nsga > moga, "seed {seed}: NSGA-II {nsga} vs MOGA {moga}");
        sum += moga;
    }
    let mean = sum / seeds.count() as f64;
    assert!(mean > 0.6, "MOGA mean HV ratio {mean}");
}
