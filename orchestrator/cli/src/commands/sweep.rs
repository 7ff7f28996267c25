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
        return Err(Error::Data {
            message: format!("{}: this experiment has an [optimize] table: run it with `fescycle optimize`", path.display()),
        });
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
        eprintln!(
            "{} points: {} run now ({} completed, {} failed), {} already in the table; {:.1} s wall, {:.2} points/s (system build {:.1} ms per point)",
            summary.total,
            summary.ran,
            summary.ran - summary.failed,
            summary.failed,
            summary.skipped,
            summary.wall_time_s,
            if summary.wall_time_s > 0.0 { summary.ran as f64 / summary.wall_time_s } else { 0.0 },
            summary.mean_build_time_s * 1e3
        );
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
    println!("{}: {}", exp.path.display(), exp.name);
    println!(
        "  base scenario {} ({} s, step {} s, metrics from {} s)",
        exp.base.path.display(),
        exp.base.stop_time - exp.base.start_time,
        exp.base.step,
        exp.base.metrics.from_time
    );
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
        let (alg, pop) = match &tune.config.algorithm {
            fes_optim::Algorithm::Ga(g) => ("GA", g.population),
            fes_optim::Algorithm::Moga(g) => ("MOGA", g.population),
            fes_optim::Algorithm::Nsga2(n) => ("NSGA-II", n.population),
        };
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

