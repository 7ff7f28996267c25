//! The driver: configuration, a resumable run advanced one generation at a time, reports and
//! results. Algorithm-independent; the algorithms live in [`crate::ga`], [`crate::moga`] and
//! [`crate::nsga2`].
//!
//! The objective is a user-supplied *batch* callback, `FnMut(&[Vec<f64>]) -> Vec<Result<Vec<f64>,
//! String>>`: it receives the whole batch of candidate variable vectors of one generation (so the
//! caller can evaluate them in parallel) and returns one result per candidate, in order. All
//! objectives are minimised. A candidate whose result is `Err`, has the wrong number of objectives
//! or contains NaN counts as *failed*: its objectives are set to `+inf` (documented penalty), it
//! keeps its error message in the archive, gets the lowest GA/MOGA fitness (rank after every finite
//! point; zero fitness when it is alone in the last rank) and the last NSGA-II fronts, and is never
//! part of the non-dominated set, hypervolume or chosen solution. `+inf` objectives returned on
//! purpose are treated the same way in ranking but are not counted as failures.
//!
//! Determinism: the run holds a `ChaCha8Rng` seeded from the user's seed; given the same
//! objective values the same seed gives bit-identical runs, and a run restored from the checkpoint
//! taken after generation k continues exactly as the uninterrupted run (the checkpoint *is* the
//! complete run state, RNG included; a step that fails leaves the state untouched). Taking and
//! restoring checkpoints ([`Run::checkpoint`], [`Run::resume`]) lives in [`crate::checkpoint`],
//! the errors in [`crate::error`]; this module uses neither the checkpoint format nor its module.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::OptimError;
use crate::fitness::assign_fitness;
use crate::ga::{self, BinaryPopulation, GaConfig};
use crate::moga::moga_fitness;
use crate::nsga2::{self, Nsga2Config, RealPopulation};
use crate::pareto::{closest_to_ideal, dominates, hypervolume};

/// One decision variable with its range (for the thesis's K1..K11 see 6.2.2.4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    pub name: String,
    pub lower: f64,
    pub upper: f64,
}

impl Variable {
    pub fn new(name: impl Into<String>, lower: f64, upper: f64) -> Self {
        Variable { name: name.into(), lower, upper }
    }
}

/// Which algorithm, with its settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Algorithm {
    /// The thesis's single-objective binary GA (6.2); exactly one objective.
    Ga(GaConfig),
    /// The thesis's MOGA (6.3.1): Fonseca-Fleming ranking with the GA's operators.
    Moga(GaConfig),
    /// NSGA-II, real-coded (Deb 2002).
    Nsga2(Nsga2Config),
}

/// A complete optimisation set-up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub variables: Vec<Variable>,
    /// Objective names (all minimised); their number fixes the objective count.
    pub objectives: Vec<String>,
    /// Number of evaluated populations *including the initial one* (40 x 100 = 4000 evaluations
    /// for the GA with elitism 0). Can be raised on a resumed run with [`Run::set_generations`].
    pub generations: usize,
    pub algorithm: Algorithm,
    /// If given, every report carries the hypervolume of the non-dominated set of all points
    /// evaluated so far against this reference point (one value per objective).
    pub reference_point: Option<Vec<f64>>,
    /// If true, a candidate bit-identical to one evaluated before (in this run, or earlier in the
    /// same batch) is not passed to the callback again: it gets the stored objectives (or failure).
    /// Worth it for deterministic, expensive objectives (a converged GA without elitism breeds
    /// many copies). Off by default, so `evaluations` equals callback evaluations. Reused points
    /// still appear in the archive and in `GenerationReport::reused`.
    #[serde(default)]
    pub reuse_evaluations: bool,
}

impl Config {
    /// The thesis's GA (defaults of [`GaConfig`]) over `variables`, one objective.
    pub fn ga(variables: Vec<Variable>, generations: usize) -> Self {
        Config { variables, objectives: vec!["objective".into()], generations, algorithm: Algorithm::Ga(GaConfig::default()), reference_point: None, reuse_evaluations: false }
    }
    /// The thesis's MOGA over `variables` with the named objectives.
    pub fn moga(variables: Vec<Variable>, objectives: Vec<String>, generations: usize) -> Self {
        Config { variables, objectives, generations, algorithm: Algorithm::Moga(GaConfig::default()), reference_point: None, reuse_evaluations: false }
    }
    /// NSGA-II (defaults of [`Nsga2Config`]) over `variables` with the named objectives.
    pub fn nsga2(variables: Vec<Variable>, objectives: Vec<String>, generations: usize) -> Self {
        Config { variables, objectives, generations, algorithm: Algorithm::Nsga2(Nsga2Config::default()), reference_point: None, reuse_evaluations: false }
    }

    /// Checks everything; the message names the setting, its value and what is allowed.
    pub fn validate(&self) -> Result<(), String> {
        if self.variables.is_empty() {
            return Err("variables: at least one variable is needed".into());
        }
        for v in &self.variables {
            if !(v.lower.is_finite() && v.upper.is_finite() && v.lower < v.upper) {
                return Err(format!("variable {}: range [{}, {}] must be finite with lower < upper", v.name, v.lower, v.upper));
            }
        }
        if self.objectives.is_empty() {
            return Err("objectives: at least one objective is needed".into());
        }
        if self.generations == 0 {
            return Err("generations = 0 must be at least 1".into());
        }
        match &self.algorithm {
            Algorithm::Ga(c) => {
                if self.objectives.len() != 1 {
                    return Err(format!("objectives: the GA optimises exactly one objective, got {}", self.objectives.len()));
                }
                c.validate().map_err(|e| format!("ga: {e}"))?
            }
            Algorithm::Moga(c) => c.validate().map_err(|e| format!("moga: {e}"))?,
            Algorithm::Nsga2(c) => c.validate().map_err(|e| format!("nsga2: {e}"))?,
        }
        if let Some(r) = &self.reference_point {
            if r.len() != self.objectives.len() || r.iter().any(|x| !x.is_finite()) {
                return Err(format!("reference_point {:?}: needs {} finite values", r, self.objectives.len()));
            }
        }
        Ok(())
    }

    fn bounds(&self) -> Vec<(f64, f64)> {
        self.variables.iter().map(|v| (v.lower, v.upper)).collect()
    }
}

/// One evaluated candidate, as kept in the archive of all evaluations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluated {
    /// Index of the population (generation) it was evaluated in, 0 = initial.
    pub generation: usize,
    pub x: Vec<f64>,
    /// Objectives as used by the algorithm (`+inf` for a failed evaluation).
    pub objectives: Vec<f64>,
    /// The failure message for a failed evaluation.
    pub error: Option<String>,
}

/// A member of the current population.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    pub x: Vec<f64>,
    pub objectives: Vec<f64>,
}

/// What one generation did: one row of the convergence history.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationReport {
    /// Population index, 0 = initial population.
    pub generation: usize,
    /// Candidates evaluated in this generation.
    pub batch_size: usize,
    /// Cumulative evaluations.
    pub evaluations: usize,
    /// Failed evaluations in this generation.
    pub failures: usize,
    /// Candidates answered from earlier evaluations (`Config::reuse_evaluations`), not the callback.
    pub reused: usize,
    /// Per objective: minimum over the current population (`+inf` if none finite).
    pub best: Vec<f64>,
    /// Per objective: mean over the finite values of the current population (`+inf` if none).
    pub mean: Vec<f64>,
    /// Per objective: minimum over everything evaluated so far (for the GA, the thesis's
    /// convergence curve, Figs. 6.7 and 6.9).
    pub best_so_far: Vec<f64>,
    /// Size of the non-dominated set of everything evaluated so far.
    pub front_size: usize,
    /// Hypervolume of that set against `Config::reference_point`, if one is given.
    pub hypervolume: Option<f64>,
}

/// Everything a finished (or stopped) run produced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Convergence history, one report per generation.
    pub history: Vec<GenerationReport>,
    /// All evaluated points with their objectives (for Pareto plots), in evaluation order.
    pub evaluated: Vec<Evaluated>,
    /// The non-dominated subset of `evaluated` (finite points only), in evaluation order.
    pub non_dominated: Vec<Evaluated>,
    /// GA: the best point ever evaluated (first one on ties). MOGA/NSGA-II: the point of
    /// `non_dominated` closest to the ideal point after per-objective normalisation over that set
    /// ([`crate::pareto::closest_to_ideal`]; the thesis chose by judgement, 6.3.2.1.1).
    pub chosen: Option<Evaluated>,
    /// The last population.
    pub final_population: Vec<Individual>,
}

/// What the per-generation callback of [`optimise`] wants next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    Continue,
    Stop,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum PopState {
    Empty,
    Binary(BinaryPopulation),
    Real(RealPopulation),
}

enum Proposal {
    Binary(ga::BinaryProposal),
    Real(Vec<Vec<f64>>),
}

/// A resumable optimisation run. Serialisable: [`Run::checkpoint`] / [`Run::resume`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    config: Config,
    seed: u64,
    rng: ChaCha8Rng,
    /// Populations evaluated so far.
    generation: usize,
    pop: PopState,
    archive: Vec<Evaluated>,
    /// Indices into `archive` of its non-dominated finite points.
    front: Vec<usize>,
    history: Vec<GenerationReport>,
    best_so_far: Vec<f64>,
}

impl Run {
    /// A new run (nothing evaluated yet). The seed fixes every random choice.
    pub fn new(config: Config, seed: u64) -> Result<Run, OptimError> {
        config.validate().map_err(OptimError::InvalidConfig)?;
        let m = config.objectives.len();
        Ok(Run {
            config,
            seed,
            rng: ChaCha8Rng::seed_from_u64(seed),
            generation: 0,
            pop: PopState::Empty,
            archive: Vec::new(),
            front: Vec::new(),
            history: Vec::new(),
            best_so_far: vec![f64::INFINITY; m],
        })
    }

    pub fn config(&self) -> &Config {
        &self.config
    }
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Populations evaluated so far (the next `step` evaluates population number `generation()`).
    pub fn generation(&self) -> usize {
        self.generation
    }
    pub fn is_finished(&self) -> bool {
        self.generation >= self.config.generations
    }
    /// Change the total number of generations (e.g. extend a finished, resumed run).
    pub fn set_generations(&mut self, generations: usize) {
        self.config.generations = generations;
    }
    pub fn history(&self) -> &[GenerationReport] {
        &self.history
    }
    /// All evaluations so far.
    pub fn evaluated(&self) -> &[Evaluated] {
        &self.archive
    }
    /// The non-dominated set of all evaluations so far.
    pub fn non_dominated(&self) -> Vec<Evaluated> {
        self.front.iter().map(|&i| self.archive[i].clone()).collect()
    }
    /// The current population.
    pub fn population(&self) -> Vec<Individual> {
        let (x, o) = match &self.pop {
            PopState::Empty => return Vec::new(),
            PopState::Binary(p) => (&p.x, &p.objectives),
            PopState::Real(p) => (&p.x, &p.objectives),
        };
        x.iter().zip(o).map(|(x, o)| Individual { x: x.clone(), objectives: o.clone() }).collect()
    }

    /// The chosen solution: GA the best point ever, MOGA/NSGA-II the non-dominated point nearest
    /// the ideal point after normalisation, with optional per-objective `weights`
    /// ([`closest_to_ideal`]).
    pub fn choose(&self, weights: Option<&[f64]>) -> Option<Evaluated> {
        if self.front.is_empty() {
            return None;
        }
        match self.config.algorithm {
            Algorithm::Ga(_) => {
                // first archive point with the minimum objective
                let best = self.best_so_far[0];
                self.archive.iter().find(|e| e.objectives[0] == best).cloned()
            }
            _ => {
                let objs: Vec<Vec<f64>> = self.front.iter().map(|&i| self.archive[i].objectives.clone()).collect();
                closest_to_ideal(&objs, weights).map(|k| self.archive[self.front[k]].clone())
            }
        }
    }

    /// Everything produced so far.
    pub fn result(&self) -> RunResult {
        RunResult {
            history: self.history.clone(),
            evaluated: self.archive.clone(),
            non_dominated: self.non_dominated(),
            chosen: self.choose(None),
            final_population: self.population(),
        }
    }

    /// Breed (or initialise) one population, evaluate it with one call of `eval`, and update the
    /// run. On error the run is unchanged.
    pub fn step<E>(&mut self, eval: &mut E) -> Result<GenerationReport, OptimError>
    where
        E: FnMut(&[Vec<f64>]) -> Vec<Result<Vec<f64>, String>>,
    {
        if self.is_finished() {
            return Err(OptimError::Finished);
        }
        let bounds = self.config.bounds();
        let mut rng = self.rng.clone();
        let proposal = match (&self.config.algorithm, &self.pop) {
            (Algorithm::Ga(c) | Algorithm::Moga(c), PopState::Empty) => Proposal::Binary(ga::initial(c, &bounds, &mut rng)),
            (Algorithm::Ga(c), PopState::Binary(p)) => {
                let fit = assign_fitness(c.fitness, &p.objectives);
                Proposal::Binary(ga::breed(c, &bounds, p, &fit, &mut rng))
            }
            (Algorithm::Moga(c), PopState::Binary(p)) => {
                let fit = moga_fitness(&p.objectives);
                Proposal::Binary(ga::breed(c, &bounds, p, &fit, &mut rng))
            }
            (Algorithm::Nsga2(c), PopState::Empty) => Proposal::Real(nsga2::initial(c, &bounds, &mut rng)),
            (Algorithm::Nsga2(c), PopState::Real(p)) => Proposal::Real(nsga2::offspring(c, &bounds, p, &mut rng)),
            _ => return Err(OptimError::InvalidConfig("population does not match the algorithm".into())),
        };
        let xs: &[Vec<f64>] = match &proposal {
            Proposal::Binary(b) => &b.x,
            Proposal::Real(x) => x,
        };
        // Which candidates go to the callback: all, or (reuse_evaluations) only new ones.
        // source[i] = Ok(position in the callback batch) or Err(archive index) or, for a repeat
        // inside this batch, Ok(position of its first occurrence).
        let key = |x: &[f64]| -> Vec<u64> { x.iter().map(|v| v.to_bits()).collect() };
        let mut source: Vec<Result<usize, usize>> = Vec::with_capacity(xs.len());
        let mut to_eval: Vec<Vec<f64>> = Vec::new();
        if self.config.reuse_evaluations {
            let mut seen: std::collections::HashMap<Vec<u64>, Result<usize, usize>> =
                self.archive.iter().enumerate().map(|(i, e)| (key(&e.x), Err(i))).collect();
            for x in xs {
                let s = *seen.entry(key(x)).or_insert_with(|| {
                    to_eval.push(x.clone());
                    Ok(to_eval.len() - 1)
                });
                source.push(s);
            }
        } else {
            to_eval = xs.to_vec();
            source.extend((0..xs.len()).map(Ok));
        }
        let results = eval(&to_eval);
        if results.len() != to_eval.len() {
            return Err(OptimError::BatchLength { expected: to_eval.len(), got: results.len() });
        }
        // Sanitise.
        let m = self.config.objectives.len();
        let fresh: Vec<(Vec<f64>, Option<String>)> = results
            .into_iter()
            .map(|r| match r {
                Ok(v) if v.len() != m => (vec![f64::INFINITY; m], Some(format!("expected {m} objectives, got {}", v.len()))),
                Ok(v) if v.iter().any(|x| x.is_nan()) => (vec![f64::INFINITY; m], Some(format!("objective is NaN: {v:?}"))),
                Ok(v) => (v, None),
                Err(e) => (vec![f64::INFINITY; m], Some(e)),
            })
            .collect();
        let mut objectives = Vec::with_capacity(xs.len());
        let mut errors = Vec::with_capacity(xs.len());
        for s in &source {
            let (o, e) = match *s {
                Ok(p) => fresh[p].clone(),
                Err(a) => (self.archive[a].objectives.clone(), self.archive[a].error.clone()),
            };
            objectives.push(o);
            errors.push(e);
        }
        let reused = xs.len() - to_eval.len();
        // Commit.
        let g = self.generation;
        let batch = xs.len();
        let failures = errors.iter().filter(|e| e.is_some()).count();
        for ((x, o), e) in xs.iter().zip(&objectives).zip(errors) {
            self.add_to_archive(Evaluated { generation: g, x: x.clone(), objectives: o.clone(), error: e });
        }
        let pop = std::mem::replace(&mut self.pop, PopState::Empty);
        self.pop = match (&self.config.algorithm, pop, proposal) {
            (Algorithm::Nsga2(_), PopState::Empty, Proposal::Real(x)) => PopState::Real(nsga2::rank_population(x, objectives)),
            (Algorithm::Nsga2(c), PopState::Real(p), Proposal::Real(x)) => PopState::Real(nsga2::survive(c, p, x, objectives)),
            (_, PopState::Binary(p), Proposal::Binary(b)) => PopState::Binary(ga::accept(Some(&p), b, objectives)),
            (_, PopState::Empty, Proposal::Binary(b)) => PopState::Binary(ga::accept(None, b, objectives)),
            _ => unreachable!("proposal kind follows the algorithm"),
        };
        self.rng = rng;
        self.generation += 1;
        let report = self.report(g, batch, failures, reused);
        self.history.push(report.clone());
        Ok(report)
    }

    /// Step until finished or until `on_generation` returns [`Control::Stop`]; then the results.
    /// The callback sees each report and the run (e.g. to write `run.checkpoint()` to disk).
    pub fn run_to_end<E, C>(&mut self, mut eval: E, mut on_generation: C) -> Result<RunResult, OptimError>
    where
        E: FnMut(&[Vec<f64>]) -> Vec<Result<Vec<f64>, String>>,
        C: FnMut(&GenerationReport, &Run) -> Control,
    {
        while !self.is_finished() {
            let report = self.step(&mut eval)?;
            if on_generation(&report, self) == Control::Stop {
                break;
            }
        }
        Ok(self.result())
    }

    fn add_to_archive(&mut self, e: Evaluated) {
        let idx = self.archive.len();
        let finite = e.objectives.iter().all(|x| x.is_finite());
        for (b, &v) in self.best_so_far.iter_mut().zip(&e.objectives) {
            if v < *b {
                *b = v;
            }
        }
        if finite {
            let o = &e.objectives;
            if !self.front.iter().any(|&i| dominates(&self.archive[i].objectives, o)) {
                let archive = &self.archive;
                self.front.retain(|&i| !dominates(o, &archive[i].objectives));
                self.front.push(idx);
            }
        }
        self.archive.push(e);
    }

    fn report(&self, generation: usize, batch_size: usize, failures: usize, reused: usize) -> GenerationReport {
        let m = self.config.objectives.len();
        let objs: Vec<&Vec<f64>> = match &self.pop {
            PopState::Empty => Vec::new(),
            PopState::Binary(p) => p.objectives.iter().collect(),
            PopState::Real(p) => p.objectives.iter().collect(),
        };
        let mut best = vec![f64::INFINITY; m];
        let mut mean = vec![f64::INFINITY; m];
        for j in 0..m {
            let vals: Vec<f64> = objs.iter().map(|o| o[j]).filter(|v| v.is_finite()).collect();
            if !vals.is_empty() {
                best[j] = vals.iter().copied().fold(f64::INFINITY, f64::min);
                mean[j] = vals.iter().sum::<f64>() / vals.len() as f64;
            }
        }
        let hypervolume = self.config.reference_point.as_ref().map(|r| {
            let pts: Vec<Vec<f64>> = self.front.iter().map(|&i| self.archive[i].objectives.clone()).collect();
            hypervolume(&pts, r)
        });
        GenerationReport {
            generation,
            batch_size,
            evaluations: self.archive.len(),
            failures,
            reused,
            best,
            mean,
            best_so_far: self.best_so_far.clone(),
            front_size: self.front.len(),
            hypervolume,
        }
    }
}

/// Convenience: a new run driven to the end. `on_generation` is called after every generation
/// with its report and the run; return [`Control::Stop`] to stop early (the result then holds what
/// was done). To resume, `Run::resume(checkpoint)?.run_to_end(eval, on_generation)`.
pub fn optimise<E, C>(config: Config, seed: u64, eval: E, on_generation: C) -> Result<RunResult, OptimError>
where
    E: FnMut(&[Vec<f64>]) -> Vec<Result<Vec<f64>, String>>,
    C: FnMut(&GenerationReport, &Run) -> Control,
{
    Run::new(config, seed)?.run_to_end(eval, on_generation)
}
