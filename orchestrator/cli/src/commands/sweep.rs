//! `fescycle sweep EXPERIMENT`: a parameter sweep ([`fescycle_experiments::sweep`]), with a
//! progress bar, then its figures.

use super::experiment_args::ExperimentArgs;
use fescycle::system::BuildOptions;
use fescycle::{Error, Result};
use fescycle_experiments::experiment::{self, Experiment, Kind, Point, SweepSpec};
use fescycle_experiments::sweep::{run_sweep, SweepOptions};
use std::path::Path;

/// Command-line arguments of `fescycle sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub common: ExperimentArgs,
    /// Also write every point's results.csv and summary.json to <out>/runs/<point>/.
    #[arg(long)]
    pub keep_runs: bool,
}

/// Entry point of `fescycle sweep`.
pub fn main(args: Args) -> Result<()> {
    let (path, exp, build) = args.common.load()?;
    let Kind::Sweep(spec) = &exp.kind else {
        let at = fescycle::Location { file: path.clone(), ..Default::default() };
        return Err(Error::Invalid { at, message: "this experiment has an [optimize] table: run it with `fescycle optimize`".into() });
    };
    let points = spec.points();
    if args.common.dry_run {
        return dry_run(&exp, spec, &points, &build);
    }
    let c = &args.common;
    let opts = SweepOptions { out: c.out_dir(&path), jobs: c.workers.jobs, build, keep_runs: args.keep_runs };
    let stop = crate::signals::stop_flag();
    let progress = crate::progress::or_quiet(c.quiet, crate::progress::Bar::points);
    let summary = run_sweep(&exp, &opts, Some(&stop), &*progress)?;
    let figures = if summary.interrupted {
        Vec::new()
    } else {
        let mut f = crate::figures::experiments::sweep(&exp, spec, &summary.table, &opts.out.join("figures"))?;
        if args.keep_runs {
            f.extend(crate::figures::experiments::sessions(spec, &summary.table, &opts.out.join("runs"), &opts.out.join("figures"))?);
        }
        f
    };
    if !c.quiet {
        eprintln!("{}", summary.line("points", "completed"));
        if let Some(f) = figures.first() {
            eprintln!("{} figures in {}", figures.len(), f.parent().unwrap_or(Path::new(".")).display());
        }
    }
    println!("{}", summary.table.display());
    if summary.interrupted {
        return Err(Error::Interrupted { time: 0.0 });
    }
    Ok(())
}

fn dry_run(exp: &Experiment, spec: &SweepSpec, points: &[Point], build: &BuildOptions) -> Result<()> {
    super::experiment_args::print_base(exp);
    for p in &spec.parameters {
        let vals: Vec<String> = p.values.iter().map(experiment::value_cell).collect();
        let shown = if vals.len() > 8 {
            format!("{} ... {} ", vals[..4].join(", "), vals[vals.len() - 2..].join(", "))
        } else {
            vals.join(", ")
        };
        println!("  {} : {} values (group {}): {}", p.column(), p.values.len(), p.group, shown.trim_end());
    }
    println!("  {} points", points.len());
    if let Some(tune) = &spec.tune {
        let names: Vec<String> = tune.variables.iter().map(|v| v.column()).collect();
        let (alg, pop) = tune.algorithm();
        println!(
            "  each point tuned first: {alg}, population {pop} x {} generations, minimising {}, over {}",
            tune.config.generations,
            tune.objectives[0].name,
            names.join(", ")
        );
    }
    let sets: Vec<_> = points.iter().map(|p| p.settings.clone()).collect();
    let n = exp.validate(build, &sets)?;
    println!("  OK: {n} systems built (every point's parameters resolved against the models); nothing run");
    Ok(())
}

