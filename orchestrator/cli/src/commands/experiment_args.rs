//! What `fescycle sweep` and `fescycle optimize` share: the experiment argument and options.

use fescycle::TomlFile;
use fescycle::paths;
use fescycle::system::BuildOptions;
use fescycle::Result;
use fescycle_experiments::experiment::{self, Experiment};
use std::path::{Path, PathBuf};

/// The command-line arguments `fescycle sweep` and `fescycle optimize` share.
#[derive(clap::Args, Debug)]
pub struct ExperimentArgs {
    /// An experiment file, or the name of a shipped experiment (orchestrator/experiments/shipped).
    pub experiment: String,
    /// Output directory [default: results/<experiment file stem>]. A sweep rerun into the
    /// same directory resumes: points already in <out>/sweep.csv are skipped.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub workers: WorkerArgs,
    /// Link the model crates directly instead of loading the FMUs.
    #[arg(long)]
    pub monolithic: bool,
    /// Expand and check the experiment (parameters, variables, ranges, units, objectives)
    /// against the models without running it.
    #[arg(long)]
    pub dry_run: bool,
    /// No progress bar and no messages.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Where the FMUs are and how many workers evaluate in parallel: what every command that
/// runs many evaluations (`sweep`, `optimize`, `batch`, `results`) takes.
#[derive(clap::Args, Debug)]
pub struct WorkerArgs {
    /// Parallel workers, each with its own FMU instances [default: the number of cores].
    #[arg(long, short, value_name = "N")]
    pub jobs: Option<usize>,
    /// Directory holding the .fmu files [default: <workspace>/target/fmu].
    #[arg(long, value_name = "DIR", env = fescycle::paths::FMU_DIR_ENV)]
    pub fmu_dir: Option<PathBuf>,
}

impl WorkerArgs {
    /// Build options for the FMU path (or the linked crates with `monolithic`), metrics on.
    pub fn build(&self, monolithic: bool) -> BuildOptions {
        BuildOptions { fmu_dir: paths::fmu_dir(self.fmu_dir.as_deref()), monolithic, metrics: true }
    }
}

impl ExperimentArgs {
    /// The experiment file, the parsed experiment and the build options.
    pub fn load(&self) -> Result<(PathBuf, Experiment, BuildOptions)> {
        let path = experiment::find_experiment(&self.experiment)?;
        let exp = Experiment::from_file(&path)?;
        Ok((path, exp, self.workers.build(self.monolithic)))
    }

    /// `--out`, else `results/<experiment file stem>`.
    pub fn out_dir(&self, path: &Path) -> PathBuf {
        self.out.clone().unwrap_or_else(|| fescycle_experiments::sweep::default_out_dir(path))
    }
}

/// The first lines of a dry run: the experiment and its base scenario's times.
pub fn print_base(exp: &Experiment) {
    println!("{}: {}", exp.path.display(), exp.name);
    println!(
        "  base scenario {} ({} s, step {} s, metrics from {} s)",
        exp.base.path.display(),
        exp.base.stop_time - exp.base.start_time,
        exp.base.step,
        exp.base.metrics.from_time
    );
}
