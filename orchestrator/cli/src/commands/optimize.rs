//! `fescycle optimize EXPERIMENT`: the thesis's GA and MOGA, or NSGA-II
//! ([`fescycle_experiments::optimize`]), checkpointed, with a progress bar, then the
//! convergence and Pareto-front figures.

use fescycle::system::BuildOptions;
use fescycle::{Error, Result};
use fescycle::values::Override;
use fescycle_experiments::experiment::{number_cell, Experiment, Kind, OptimizeSpec};
use fescycle_experiments::optimize::{optimize, OptimizeOptions};
use std::sync::atomic::Ordering;

/// Command-line arguments of `fescycle optimize`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub common: super::experiment_args::ExperimentArgs,
    /// Continue from <out>/checkpoint.bin (same results as an uninterrupted run).
    #[arg(long)]
    pub resume: bool,
    /// Number of generations (evaluated populations, including the initial one)
    /// [default: the experiment's]; with --resume, extends a finished run.
    #[arg(long, value_name = "N")]
    pub generations: Option<usize>,
    /// Stop after this many generations of this invocation (the checkpoint allows resuming).
    #[arg(long, value_name = "N", hide = true)]
    pub stop_after: Option<usize>,
}

/// Entry point of `fescycle optimize`.
pub fn main(args: Args) -> Result<()> {
    let (path, exp, build) = args.common.load()?;
    let Kind::Optimize(spec) = &exp.kind else {
        let at = fescycle::Location { file: path.clone(), ..Default::default() };
        return Err(Error::Invalid { at, message: "this experiment has a [sweep] table: run it with `fescycle sweep`".into() });
    };
    if args.common.dry_run {
        return dry_run(&exp, spec, &build, args.generations);
    }
    let opts = OptimizeOptions {
        out: args.common.out_dir(&path),
        jobs: args.common.workers.jobs,
        build,
        resume: args.resume,
        generations: args.generations,
        stop_after: args.stop_after,
    };
    let stop = crate::signals::stop_flag();
    let progress = crate::progress::or_quiet(args.common.quiet, crate::progress::Bar::generations);
    let s = optimize(&exp, &opts, Some(&stop), &*progress)?;
    if s.finished {
        crate::figures::experiments::optimize(spec, &s.run, &opts.out.join("figures"))?;
    }
    if !args.common.quiet {
        eprintln!(
            "{} generations, {} evaluations ({} now, {:.1} s wall, {:.2} evaluations/s)",
            s.generations,
            s.evaluations,
            s.evaluated_now,
            s.wall_time_s,
            if s.wall_time_s > 0.0 { s.evaluated_now as f64 / s.wall_time_s } else { 0.0 }
        );
    }
    match &s.result_file {
        Some(f) => println!("{}", f.display()),
        None => {
            eprintln!("stopped after generation {}; continue with --resume", s.generations);
            if stop.load(Ordering::SeqCst) {
                return Err(Error::Interrupted { time: 0.0 });
            }
        }
    }
    Ok(())
}

fn dry_run(exp: &Experiment, spec: &OptimizeSpec, build: &BuildOptions, generations: Option<usize>) -> Result<()> {
    let c = &spec.config;
    let generations = generations.unwrap_or(c.generations);
    let (alg, pop) = spec.algorithm();
    super::experiment_args::print_base(exp);
    println!("  {alg}: population {pop} x {generations} generations = {} evaluations, seed {}", pop * generations, spec.seed);
    println!("  settings: {:?}", c.algorithm);
    for v in &spec.variables {
        println!(
            "  variable {:<4} {} in [{}, {}]{}",
            v.label.as_deref().unwrap_or(""),
            v.name(),
            number_cell(v.lower),
            number_cell(v.upper),
            v.unit.as_ref().map(|u| format!(" {u}")).unwrap_or_default()
        );
    }
    for o in &spec.objectives {
        println!("  objective {} (metric {}, {:?}, scale {})", o.name, o.metric, o.transform, o.scale);
    }
    let lo: Vec<Override> = spec.variables.iter().map(|v| v.setting(v.lower)).collect();
    let hi: Vec<Override> = spec.variables.iter().map(|v| v.setting(v.upper)).collect();
    let n = exp.validate(build, &[lo, hi])?;
    println!("  OK: {n} systems built (base, all variables at their lower and at their upper bounds); nothing run");
    Ok(())
}

