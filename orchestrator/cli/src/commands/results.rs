//! `fescycle results`: rerun every row of `orchestrator/results.toml` (the shipped scenarios
//! and experiments the README compares with the thesis; [`fescycle_experiments::results`])
//! and print the results tables, or write them into the README between its
//! `<!-- results:NAME -->` markers ([`crate::readme`]).
//!
//! Sections: `scenarios` (the scenario rows, deterministic: the test suite checks them),
//! `scenario-wall-times`, `experiments` (with the wall time of each row). With
//! `--section NAME=FILE`, a table made elsewhere (the Python package's comparisons) is
//! written between its markers instead, and nothing is run.

use crate::readme;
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
    /// Write FILE's text between the `<!-- results:NAME -->` markers of the --write file
    /// instead of rerunning the spec (repeatable). `python -m fescycle.compare` and
    /// `python -m fescycle.learn` write their tables this way.
    #[arg(long, value_name = "NAME=FILE", requires = "write", conflicts_with_all = ["spec", "scenarios_only", "out"], value_parser = name_and_file)]
    pub section: Vec<(String, PathBuf)>,
}

fn name_and_file(s: &str) -> std::result::Result<(String, PathBuf), String> {
    match s.split_once('=') {
        Some((name, file)) if !name.is_empty() && !file.is_empty() => Ok((name.to_string(), PathBuf::from(file))),
        _ => Err(format!("'{s}' is not NAME=FILE (e.g. python-moo=docs/results/python/moo.md)")),
    }
}

/// `--section`: each file's text (with a final newline) between its markers in `readme`.
fn write_given_sections(readme: &std::path::Path, given: &[(String, PathBuf)]) -> Result<()> {
    let mut sections = Vec::new();
    for (name, file) in given {
        let mut text = std::fs::read_to_string(file).map_err(|e| Error::io(file, "read the section's text", e))?;
        if !text.ends_with('\n') {
            text.push('\n');
        }
        sections.push((name.as_str(), text));
    }
    readme::write_sections(readme, &sections)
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
    if !args.section.is_empty() {
        let Some(readme) = &args.write else {
            return Err(Error::Tool { what: "results", message: "--section needs --write README".into() });
        };
        write_given_sections(readme, &args.section)?;
        println!("{}", readme.display());
        return Ok(());
    }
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
                let (open, close) = readme::markers(name);
                println!("{open}\n{text}{close}\n");
            }
        }
        Some(readme) => {
            readme::write_sections(readme, &sections)?;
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
