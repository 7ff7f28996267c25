//! The thesis's single-objective genetic algorithm (6.2.1, Fig. 6.1; settings of 6.2.2.3 and
//! 6.2.2.4), and the generational binary engine it shares with the MOGA ([`crate::moga`]).
//!
//! * Chromosome: one 20-bit Gray-coded gene per variable, concatenated (6.2.2.3: "100 binary bits,
//!   i.e. five variables of 20 bits long strings, with each variable coded in Gray coding");
//!   decoded by [`crate::gray`].
//! * Population 40, initialised with uniformly random bits (toolbox `crtbp`).
//! * Every generation: fitness from the objectives ([`crate::fitness`]), fitness-proportional
//!   selection of a full mating pool ([`crate::operators::select`]), consecutive pairs recombined by
//!   single-point crossover with probability 0.8, then every bit of every offspring flipped with
//!   probability 0.01. The offspring replace the parents.
//! * Elitism: the thesis does not mention any (nor a generation gap), so the default is none
//!   (`elitism = 0`, pure generational replacement). `elitism = e` copies the `e` fittest parents
//!   unchanged (and unevaluated again) into the next population in place of `e` offspring. The
//!   convergence curve reports the best-so-far objective too, which is monotone in either case
//!   (the thesis's Figs. 6.7 and 6.9 are monotone; they may show best-so-far).
//! * Generations: `Config::generations` counts evaluated populations including the initial one,
//!   so 40 x 100 is 4000 evaluations (issue 7's count for the 11-parameter run).

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::fitness::FitnessAssignment;
use crate::gray::decode_chromosome;
use crate::operators::{bit_mutation, select, single_point_crossover, Selection};

/// Settings of the binary GA and MOGA. `Default` = the thesis's values (6.2.2.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaConfig {
    /// Individuals per generation (thesis: 40).
    pub population: usize,
    /// Bits per variable (thesis: 20).
    pub bits_per_variable: usize,
    /// Probability that a mating pair is recombined by single-point crossover (thesis: 0.8).
    pub crossover_probability: f64,
    /// Per-bit flip probability (thesis: 0.01).
    pub mutation_probability: f64,
    /// Roulette (default) or stochastic universal sampling.
    pub selection: Selection,
    /// Objective -> fitness transform for the single-objective GA (ignored by the MOGA, which
    /// always uses Fonseca-Fleming ranks).
    pub fitness: FitnessAssignment,
    /// Number of fittest parents copied unchanged into the next generation (thesis: none, 0).
    pub elitism: usize,
}

impl Default for GaConfig {
    fn default() -> Self {
        GaConfig {
            population: 40,
            bits_per_variable: 20,
            crossover_probability: 0.8,
            mutation_probability: 0.01,
            selection: Selection::Roulette,
            fitness: FitnessAssignment::RankInterpolated,
            elitism: 0,
        }
    }
}

impl GaConfig {
    /// Range checks; the message names the setting, its value and the allowed range.
    pub fn validate(&self) -> Result<(), String> {
        if self.population < 2 {
            return Err(format!("population = {} must be at least 2", self.population));
        }
        if self.bits_per_variable == 0 || self.bits_per_variable > 52 {
            return Err(format!("bits_per_variable = {} must be in 1..=52", self.bits_per_variable));
        }
        if !(0.0..=1.0).contains(&self.crossover_probability) {
            return Err(format!("crossover_probability = {} must be in [0, 1]", self.crossover_probability));
        }
        if !(0.0..=1.0).contains(&self.mutation_probability) {
            return Err(format!("mutation_probability = {} must be in [0, 1]", self.mutation_probability));
        }
        if self.elitism >= self.population {
            return Err(format!("elitism = {} must be less than population = {}", self.elitism, self.population));
        }
        Ok(())
    }
}

/// The current population of a binary GA/MOGA run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BinaryPopulation {
    pub chromosomes: Vec<Vec<bool>>,
    /// Decoded variables of each chromosome.
    pub x: Vec<Vec<f64>>,
    /// Sanitised objectives (failed evaluations are +inf).
    pub objectives: Vec<Vec<f64>>,
}

/// Offspring proposed for the next generation, awaiting evaluation.
#[derive(Clone, Debug)]
pub struct BinaryProposal {
    /// Parents carried over unchanged (elitism), by index into the current population.
    pub elites: Vec<usize>,
    pub chromosomes: Vec<Vec<bool>>,
    pub x: Vec<Vec<f64>>,
}

/// Random initial population: uniformly random bits.
pub fn initial(cfg: &GaConfig, bounds: &[(f64, f64)], rng: &mut ChaCha8Rng) -> BinaryProposal {
    let len = cfg.bits_per_variable * bounds.len();
    let chromosomes: Vec<Vec<bool>> =
        (0..cfg.population).map(|_| (0..len).map(|_| rng.random::<bool>()).collect()).collect();
    let x = chromosomes.iter().map(|c| decode_chromosome(c, bounds, cfg.bits_per_variable)).collect();
    BinaryProposal { elites: Vec::new(), chromosomes, x }
}

/// Breed the next generation from `pop` given its `fitness` (larger is better, `>= 0`):
/// elites, then selection of an even mating pool, pairwise single-point crossover, bit mutation.
pub fn breed(
    cfg: &GaConfig,
    bounds: &[(f64, f64)],
    pop: &BinaryPopulation,
    fitness: &[f64],
    rng: &mut ChaCha8Rng,
) -> BinaryProposal {
    let n = cfg.population;
    let mut order: Vec<usize> = (0..pop.chromosomes.len()).collect();
    order.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]).then(a.cmp(&b)));
    let elites: Vec<usize> = order[..cfg.elitism].to_vec();
    let need = n - cfg.elitism;
    let pool = select(cfg.selection, fitness, need + need % 2, rng);
    let mut chromosomes = Vec::with_capacity(need + 1);
    for pair in pool.chunks(2) {
        let (mut c1, mut c2) = single_point_crossover(
            &pop.chromosomes[pair[0]],
            &pop.chromosomes[pair[1]],
            cfg.crossover_probability,
            rng,
        );
        bit_mutation(&mut c1, cfg.mutation_probability, rng);
        bit_mutation(&mut c2, cfg.mutation_probability, rng);
        chromosomes.push(c1);
        chromosomes.push(c2);
    }
    chromosomes.truncate(need);
    let x = chromosomes.iter().map(|c| decode_chromosome(c, bounds, cfg.bits_per_variable)).collect();
    BinaryProposal { elites, chromosomes, x }
}

/// Form the next population: elites (with their known objectives) followed by the evaluated
/// offspring.
pub fn accept(prev: Option<&BinaryPopulation>, proposal: BinaryProposal, objectives: Vec<Vec<f64>>) -> BinaryPopulation {
    let mut next = BinaryPopulation { chromosomes: Vec::new(), x: Vec::new(), objectives: Vec::new() };
    if let Some(p) = prev {
        for &e in &proposal.elites {
            next.chromosomes.push(p.chromosomes[e].clone());
            next.x.push(p.x[e].clone());
            next.objectives.push(p.objectives[e].clone());
        }
    }
    next.chromosomes.extend(proposal.chromosomes);
    next.x.extend(proposal.x);
    next.objectives.extend(objectives);
    next
}
