//! One scenario run end to end: build, run with the CSV streamed and progress reported,
//! write the JSON summary (also when the run fails or is interrupted).

use crate::error::{Error, Result};
use crate::lock::OutputLock;
use crate::metrics::{Metrics, Roles};
use crate::observe::{LastSample, Observer};
use crate::progress::Progress;
use crate::results::{json_number, CsvWriter, Summary};
use crate::scenario::Scenario;
use crate::system::{BuildOptions, RunControl, RunStats, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// Options of [`run`].
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Directory for `results.csv` and `summary.json` (created).
    pub out_dir: PathBuf,
    pub build: BuildOptions,
}

/// What [`run`] wrote.
#[derive(Debug)]
pub struct RunOutput {
    pub csv: PathBuf,
    pub summary_file: PathBuf,
    pub summary: Summary,
    /// The output folder's lock, still held: a caller that reads the files back keeps it until
    /// it has (another run into the folder is refused meanwhile).
    pub lock: OutputLock,
}

/// The simulated time a run has reached, as progress shows it.
struct SimTime(f64);

impl std::fmt::Display for SimTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "t = {:.1} s", self.0)
    }
}

/// Build and run `scenario`, writing `<out_dir>/results.csv` and `<out_dir>/summary.json`,
/// holding the folder's lock ([`OutputLock`]) while it writes.
///
/// On failure or interruption the CSV keeps every row recorded and the summary says what
/// happened; the error is returned after both are written. A build error (bad scenario,
/// missing FMU) is returned before anything is written.
pub fn run(scenario: &Scenario, opts: &RunOptions, stop: Option<&AtomicBool>, progress: &dyn Progress) -> Result<RunOutput> {
    let mut system = System::build(scenario, &opts.build)?;
    run_system(&mut system, opts, stop, progress)
}

/// [`run`] for a system already built (its scenario is the one it was built from).
pub fn run_system(
    system: &mut System,
    opts: &RunOptions,
    stop: Option<&AtomicBool>,
    progress: &dyn Progress,
) -> Result<RunOutput> {
    // One writer per folder: a second run into it is refused before anything is written.
    let lock = OutputLock::acquire(&opts.out_dir)?;
    run_system_locked(system, opts, lock, stop, progress)
}

/// [`run_system`] with the output folder's lock already taken (by a caller that prepares the
/// folder first); `lock` must hold `opts.out_dir`.
pub fn run_system_locked(
    system: &mut System,
    opts: &RunOptions,
    lock: OutputLock,
    stop: Option<&AtomicBool>,
    progress: &dyn Progress,
) -> Result<RunOutput> {
    debug_assert_eq!(lock.dir(), opts.out_dir.as_path());
    let scenario = &system.scenario().clone();
    let csv_path = opts.out_dir.join("results.csv");
    let summary_path = opts.out_dir.join("summary.json");
    // Flush about every 0.5 s of simulated time.
    let sample_dt = scenario.step * scenario.record.every as f64;
    let flush_rows = ((0.5 / sample_dt).round() as u64).max(1);
    // A summary saying "running" replaces any previous run's before the first row is written,
    // so a run that dies never leaves an older "completed" summary beside its partial CSV.
    let fmus = system.fmu_files().iter().map(|p| p.display().to_string()).collect();
    let mut summary = Summary::running(scenario, system.is_monolithic(), fmus, &csv_path);
    summary.write(&summary_path)?;
    let mut csv = CsvWriter::create(&csv_path, flush_rows)?;
    let mut last = LastSample::default();
    let mut metrics = Metrics::new(Roles::from_columns(system.columns(), &system.models()), scenario.metrics.from_time);

    let started = Instant::now();
    let h = scenario.step;
    let t0 = scenario.start_time;
    progress.start(scenario.steps, 0);
    let mut report = |k: u64, _n: u64| progress.set(k, &SimTime(t0 + k as f64 * h));
    let control = RunControl { progress: Some(&mut report), stop };
    let result = {
        let mut observers: Vec<&mut dyn Observer> = vec![&mut csv, &mut last, &mut metrics];
        system.run(&mut observers, control)
    };
    progress.finish();

    let stats: RunStats = system.last_run().clone();
    let (status, error) = match &result {
        Ok(_) if stats.terminated_by.is_some() => ("terminated by the FMU", None),
        Ok(_) => ("completed", None),
        Err(e @ Error::Interrupted { .. }) => ("interrupted", Some(e.to_string())),
        Err(e) => ("failed", Some(e.to_string())),
    };
    let wall = started.elapsed().as_secs_f64();
    summary.status = status;
    summary.error = error;
    summary.steps = stats.steps;
    summary.time_reached = stats.time;
    summary.wall_time_s = wall;
    summary.real_time_factor = if wall > 0.0 { (stats.time - t0) / wall } else { 0.0 };
    summary.rows = csv.rows();
    summary.warning_count = stats.warning_count;
    summary.warnings = stats.warnings.clone();
    summary.terminated_by = stats.terminated_by.as_ref().map(|(i, t)| crate::results::TerminatedBy { instance: i.clone(), time: *t });
    for (n, v) in last.names.iter().zip(&last.values) {
        summary.final_values.insert(n.clone(), json_number(*v));
    }
    summary.metrics = metrics.results();
    summary.write(&summary_path)?;
    result?;
    Ok(RunOutput { csv: csv_path, summary_file: summary_path, summary, lock })
}

/// The default output directory of a scenario: `results/<file stem>`.
pub fn default_out_dir(scenario_file: &Path) -> PathBuf {
    let stem = scenario_file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    PathBuf::from("results").join(stem)
}
