//! `fescycle results`: rerun every row of `orchestrator/results.toml` (the shipped scenarios
//! and experiments the README compares with the thesis) and print the results tables, or
//! write them into the README between its `<!-- results:NAME -->` markers
//! ([`fescycle_experiments::results`]).
//!
//! Sections: `scenarios` (the scenario rows, deterministic: the test suite checks them),
//! `scenario-wall-times`, `experiments` (with the wall time of each row).

use fescycle::{Error, Result};
use fescycle_experiments::experiment::Kind;
use fescycle_experiments::results::{self, Options, Rendered, Spec};
use std::path::PathBuf;

/// Command-line arguments of `fescycle results`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The results spec [default: <workspace>/orchestrator/results.toml].
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// Write the tables into this markdown file (between its `<!-- results:NAME -->`
    /// markers) and copy the figures the spec lists to `docs/results/` beside it.
    #[arg(long, value_name = "README")]
    pub write: Option<PathBuf>,
    /// Only the scenario rows (seconds; the experiments take minutes).
    #[arg(long)]
    pub scenarios_only: bool,
    /// Where the runs go [default: results/readme].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub workers: super::experiment_args::WorkerArgs,
}

/// The scenario table as the README shows it.
pub fn scenario_table(rows: &[Rendered]) -> String {
    results::table(["scenario", "thesis", "ours"], rows, false)
}

fn wall_times(rows: &[Rendered]) -> String {
    let cells: Vec<String> = rows.iter().map(|r| format!("{} {:.2} s", r.label, r.wall_time_s)).collect();
    format!("Wall time per scenario run (release build, this machine): {}.\n", cells.join("; "))
}

/// Entry point of `fescycle results`.
pub fn main(args: Args) -> Result<()> {
    let spec_path = args.spec.clone().unwrap_or_else(results::spec_path);
    let spec = Spec::from_file(&spec_path)?;
    let opts = Options {
        out: args.out.clone().unwrap_or_else(|| PathBuf::from("results").join("readme")),
        build: args.workers.build(false),
        jobs: args.workers.jobs,
    };
    let scen = results::scenario_rows(&spec, &opts)?;
    let mut sections = vec![("scenarios", scenario_table(&scen)), ("scenario-wall-times", wall_times(&scen))];
    if !args.scenarios_only {
        let draw = |exp: &fescycle_experiments::experiment::Experiment, out: &std::path::Path, run: Option<&fes_optim::Run>| -> Result<()> {
            let figures = out.join("figures");
            match (&exp.kind, run) {
                (Kind::Sweep(s), _) => {
                    crate::figures::experiments::sweep(exp, s, &out.join("sweep.csv"), &figures)?;
                    if out.join("runs").is_dir() {
                        crate::figures::experiments::sessions(s, &out.join("sweep.csv"), &out.join("runs"), &figures)?;
                    }
                }
                (Kind::Optimize(s), Some(run)) => crate::figures::experiments::optimize(s, run, &figures)?,
                (Kind::Optimize(_), None) => {}
            }
            eprintln!("{}: done", exp.name);
            Ok(())
        };
        let exps = results::experiment_rows(&spec, &opts, &draw)?;
        sections.push(("experiments", results::table(["experiment", "thesis", "ours"], &exps, true)));
    }
    match &args.write {
        None => {
            for (name, text) in &sections {
                println!("<!-- results:{name} -->\n{text}<!-- /results:{name} -->\n");
            }
        }
        Some(readme) => {
            let mut text = std::fs::read_to_string(readme).map_err(|e| Error::io(readme, "read", e))?;
            for (name, content) in &sections {
                text = results::splice(&text, name, content).map_err(|e| Error::Data { message: format!("{}: {e}", readme.display()) })?;
            }
            std::fs::write(readme, text).map_err(|e| Error::io(readme, "write", e))?;
            if !args.scenarios_only {
                let docs = readme.parent().unwrap_or(std::path::Path::new(".")).join("docs").join("results");
                for r in &spec.experiments {
                    for f in &r.figures {
                        let from = opts.out.join(&r.experiment).join("figures").join(f);
                        let to_dir = docs.join(&r.experiment);
                        std::fs::create_dir_all(&to_dir).map_err(|e| Error::io(&to_dir, "create", e))?;
                        std::fs::copy(&from, to_dir.join(f)).map_err(|e| Error::io(&from, "copy the figure", e))?;
                    }
                }
            }
            println!("{}", readme.display());
        }
    }
    Ok(())
}
