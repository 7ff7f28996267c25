//! Driver behaviour: batch sizes, failure penalty, sanitising, errors, chosen solution.

use fes_optim::test_functions::{batch, sphere};
use fes_optim::*;

fn vars(n: usize) -> Vec<Variable> {
    (0..n).map(|i| Variable::new(format!("x{i}"), -1.0, 2.0)).collect()
}

#[test]
fn batches_are_whole_populations_and_lie_on_the_gray_grid() {
    let mut sizes = Vec::new();
    let mut cfg = Config::ga(vars(3), 5);
    if let Algorithm::Ga(g) = &mut cfg.algorithm {
        g.elitism = 3;
    }
    let res = optimise(
        cfg,
        1,
        |xs: &[Vec<f64>]| {
            sizes.push(xs.len());
            xs.iter().map(|x| Ok(vec![sphere(x)])).collect()
        },
        |_, _| Control::Continue,
    )
    .unwrap();
    // initial 40, then 37 offspring + 3 elites
    assert_eq!(sizes, vec![40, 37, 37, 37, 37]);
    assert_eq!(res.final_population.len(), 40);
    let m = ((1u64 << 20) - 1) as f64;
    for e in &res.evaluated {
        for &v in &e.x {
            assert!((-1.0..=2.0).contains(&v));
            let k = (v + 1.0) / 3.0 * m;
            assert!((k - k.round()).abs() < 1e-6, "{v} is not on the 20-bit grid");
        }
    }
    // best-so-far never worsens, and with elitism neither does the population's best
    assert!(res.history.windows(2).all(|w| w[1].best[0] <= w[0].best[0]));
}

#[test]
fn failures_get_infinite_objectives_and_are_never_chosen() {
    let cfg = Config::nsga2(vars(2), vec!["a".into(), "b".into()], 4);
    let res = optimise(
        cfg,
        3,
        |xs: &[Vec<f64>]| {
            xs.iter()
                .map(|x| {
                    if x[0] < 0.0 {
                        Err("diverged".to_string())
                    } else if x[0] < 0.2 {
                        Ok(vec![f64::NAN, 1.0])
                    } else if x[0] < 0.4 {
                        Ok(vec![1.0])
                    } else {
                        Ok(vec![x[0], (x[1] - 0.5).abs() + 1.0 / x[0]])
                    }
                })
                .collect()
        },
        |_, _| Control::Continue,
    )
    .unwrap();
    let failed: Vec<&Evaluated> = res.evaluated.iter().filter(|e| e.error.is_some()).collect();
    assert!(!failed.is_empty());
    assert!(failed.iter().all(|e| e.objectives.iter().all(|v| *v == f64::INFINITY)));
    assert!(failed.iter().any(|e| e.error.as_deref() == Some("diverged")));
    assert!(failed.iter().any(|e| e.error.as_deref().unwrap().contains("NaN")));
    assert!(failed.iter().any(|e| e.error.as_deref().unwrap().contains("expected 2 objectives")));
    assert_eq!(res.history.iter().map(|h| h.failures).sum::<usize>(), failed.len());
    assert!(res.non_dominated.iter().all(|e| e.error.is_none() && e.objectives.iter().all(|v| v.is_finite())));
    assert!(res.chosen.unwrap().error.is_none());
    assert!(res.history.iter().all(|h| h.mean.iter().all(|v| v.is_finite())));
}

#[test]
fn all_failures_give_zero_fitness_roulette_without_panic() {
    let res = optimise(Config::moga(vars(2), vec!["a".into(), "b".into()], 3), 0, |xs: &[Vec<f64>]| {
        xs.iter().map(|_| Err("no".to_string())).collect()
    }, |_, _| Control::Continue)
    .unwrap();
    assert_eq!(res.evaluated.len(), 120);
    assert!(res.non_dominated.is_empty() && res.chosen.is_none());
    assert_eq!(res.history[2].best, vec![f64::INFINITY; 2]);
}

#[test]
fn wrong_batch_length_is_an_error_and_leaves_the_run_unchanged() {
    let mut run = Run::new(Config::ga(vars(2), 5), 9).unwrap();
    run.step(&mut batch(|x| vec![sphere(x)])).unwrap();
    let before = run.clone();
    let err = run.step(&mut |_: &[Vec<f64>]| vec![Ok(vec![1.0])]).unwrap_err();
    assert_eq!(err, OptimError::BatchLength { expected: 40, got: 1 });
    assert_eq!(run, before);
}

#[test]
fn invalid_configs_name_the_setting() {
    let bad = |c: Config| match Run::new(c, 0) {
        Err(OptimError::InvalidConfig(m)) => m,
        _ => panic!("accepted"),
    };
    let mut c = Config::ga(vec![Variable::new("K5", 0.99, 0.1)], 10);
    assert!(bad(c.clone()).contains("K5"));
    c.variables = vars(1);
    c.objectives.push("second".into());
    assert!(bad(c.clone()).contains("exactly one objective"));
    let mut c = Config::ga(vars(1), 10);
    if let Algorithm::Ga(g) = &mut c.algorithm {
        g.mutation_probability = 1.5;
    }
    assert!(bad(c).contains("mutation_probability = 1.5"));
    let mut c = Config::nsga2(vars(1), vec!["a".into(), "b".into()], 10);
    c.reference_point = Some(vec![1.0]);
    assert!(bad(c).contains("reference_point"));
}

#[test]
fn thesis_defaults() {
    let g = GaConfig::default();
    assert_eq!((g.population, g.bits_per_variable, g.elitism), (40, 20, 0));
    assert_eq!((g.crossover_probability, g.mutation_probability), (0.8, 0.01));
    assert_eq!(g.selection, Selection::Roulette);
    assert_eq!(g.fitness, FitnessAssignment::RankInterpolated);
}

#[test]
fn moga_choice_is_closest_to_ideal_over_the_archive_front() {
    let cfg = Config::moga(vars(2), vec!["a".into(), "b".into()], 10);
    let res = optimise(cfg, 5, batch(|x: &[f64]| vec![x[0] * x[0], (x[0] - 1.0).powi(2) + x[1] * x[1]]), |_, _| Control::Continue).unwrap();
    let front: Vec<Vec<f64>> = res.non_dominated.iter().map(|e| e.objectives.clone()).collect();
    let k = pareto::closest_to_ideal(&front, None).unwrap();
    assert_eq!(res.chosen.as_ref().unwrap(), &res.non_dominated[k]);
    // the front is mutually non-dominated and nothing evaluated dominates it
    for p in &front {
        assert!(res.evaluated.iter().all(|e| !pareto::dominates(&e.objectives, p)));
    }
}

#[test]
fn reusing_evaluations_changes_nothing_but_the_callback_count() {
    let f = |x: &[f64]| vec![fes_optim::test_functions::rastrigin(x)];
    let cfg = Config::ga(vars(2), 60);
    let plain = optimise(cfg.clone(), 4, batch(f), |_, _| Control::Continue).unwrap();
    let mut calls = 0;
    let mut cfg2 = cfg;
    cfg2.reuse_evaluations = true;
    let mut cached = optimise(
        cfg2,
        4,
        |xs: &[Vec<f64>]| {
            calls += xs.len();
            xs.iter().map(|x| Ok(f(x))).collect()
        },
        |_, _| Control::Continue,
    )
    .unwrap();
    let reused: usize = cached.history.iter().map(|h| h.reused).sum();
    assert!(reused > 0);
    assert_eq!(calls + reused, 2400);
    cached.history.iter_mut().for_each(|h| h.reused = 0);
    assert_eq!(cached, plain);
}
