//! Issue 7: "a run stopped after generation k and resumed equals the uninterrupted run", for the
//! GA, the MOGA and NSGA-II, with failing evaluations in the mix.

use fes_optim::test_functions::{rastrigin, zdt1};
use fes_optim::*;

fn vars(n: usize) -> Vec<Variable> {
    (0..n).map(|i| Variable::new(format!("x{i}"), 0.0, 1.0)).collect()
}

/// Deterministic objective that fails for some points (x0 in (0.80, 0.93)).
fn eval(m: usize) -> impl FnMut(&[Vec<f64>]) -> Vec<Result<Vec<f64>, String>> {
    move |xs: &[Vec<f64>]| {
        xs.iter()
            .map(|x| {
                if x[0] > 0.80 && x[0] < 0.93 {
                    Err(format!("simulation diverged at x0 = {}", x[0]))
                } else if m == 1 {
                    Ok(vec![rastrigin(&x.iter().map(|v| 10.24 * v - 5.12).collect::<Vec<_>>())])
                } else {
                    Ok(zdt1(x))
                }
            })
            .collect()
    }
}

fn configs() -> Vec<(&'static str, Config)> {
    let mut ga = Config::ga(vars(4), 12);
    ga.reference_point = Some(vec![100.0]);
    let mut ga_elite = Config::ga(vars(4), 12);
    if let Algorithm::Ga(g) = &mut ga_elite.algorithm {
        g.elitism = 2;
        g.selection = Selection::StochasticUniversal;
    }
    let mut moga = Config::moga(vars(6), vec!["f1".into(), "f2".into()], 12);
    moga.reference_point = Some(vec![1.1, 10.0]);
    let mut nsga = Config::nsga2(vars(6), vec!["f1".into(), "f2".into()], 12);
    if let Algorithm::Nsga2(n) = &mut nsga.algorithm {
        n.population = 30;
    }
    nsga.reference_point = Some(vec![1.1, 10.0]);
    vec![("ga", ga), ("ga-elitism-sus", ga_elite), ("moga", moga), ("nsga2", nsga)]
}

#[test]
fn resumed_run_equals_uninterrupted_run() {
    for (name, config) in configs() {
        let m = config.objectives.len();
        let full = optimise(config.clone(), 42, eval(m), |_, _| Control::Continue).unwrap();
        assert_eq!(full.history.len(), 12);
        assert!(full.evaluated.iter().any(|e| e.error.is_some()), "{name}: the test should include failures");
        for k in [1, 5, 11] {
            // Stop after generation k, keeping the checkpoint bytes.
            let mut saved = None;
            let partial = optimise(config.clone(), 42, eval(m), |rep, run| {
                if rep.generation + 1 == k {
                    saved = Some(run.checkpoint().to_bytes());
                    Control::Stop
                } else {
                    Control::Continue
                }
            })
            .unwrap();
            assert_eq!(partial.history.len(), k);
            assert_eq!(partial.history[..], full.history[..k], "{name}");
            let cp = Checkpoint::from_bytes(&saved.unwrap()).unwrap();
            assert_eq!(cp.generation(), k);
            let mut resumed = Run::resume(cp).unwrap();
            let rest = resumed.run_to_end(eval(m), |_, _| Control::Continue).unwrap();
            assert_eq!(rest, full, "{name}: resumed after {k} differs");
            // and the final states are bit-identical
            let mut straight = Run::new(config.clone(), 42).unwrap();
            straight.run_to_end(eval(m), |_, _| Control::Continue).unwrap();
            assert_eq!(resumed.checkpoint().to_bytes(), straight.checkpoint().to_bytes(), "{name}");
        }
    }
}

#[test]
fn checkpoint_file_round_trip_and_extension() {
    let dir = std::env::temp_dir().join(format!("fes-optim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.ckpt");
    let (_, config) = configs().remove(3);
    let mut run = Run::new(config.clone(), 7).unwrap();
    let mut ev = eval(2);
    for _ in 0..4 {
        run.step(&mut ev).unwrap();
    }
    run.checkpoint().save(&path).unwrap();
    let loaded = Checkpoint::load(&path).unwrap();
    assert_eq!(loaded.run, run);
    // a finished run can be extended; the extension matches a longer uninterrupted run
    let mut resumed = Run::resume(loaded).unwrap();
    resumed.run_to_end(eval(2), |_, _| Control::Continue).unwrap();
    assert!(resumed.is_finished());
    assert_eq!(resumed.step(&mut eval(2)), Err(OptimError::Finished));
    resumed.set_generations(15);
    let extended = resumed.run_to_end(eval(2), |_, _| Control::Continue).unwrap();
    let mut longer = config;
    longer.generations = 15;
    let straight = optimise(longer, 7, eval(2), |_, _| Control::Continue).unwrap();
    assert_eq!(extended, straight);
    // corrupt checkpoints are reported, not panicked on
    std::fs::write(&path, b"not a checkpoint").unwrap();
    assert!(matches!(Checkpoint::load(&path), Err(OptimError::Checkpoint(_))));
    std::fs::remove_dir_all(&dir).ok();
}
