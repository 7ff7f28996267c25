//! Batch evaluation: `fescycle batch SCENARIO --params sets.csv --out results.csv`. Each row
//! of `sets.csv` is one set of parameter values for the scenario; each output row holds the
//! set's id, its values as written, a `status` (`ok`, or the error message of a failed run:
//! one bad set never stops the batch), the wall time and every metric.
//!
//! **The sets file.** A header of `instance.variable` columns (and optionally an `id`
//! column: unique, non-empty; without it a set's id is its data row number, 1-based). Cells
//! are read as text values ([`ParamValue::from_text`]): numbers, `true`/`false`, text
//! (an enumeration item's name, a String value) and numbers with a unit (`"35 rpm"`,
//! `"120 deg"`), converted with the FMU's declared units. An empty cell leaves the variable
//! at the scenario's value for that set.
//!
//! **Checked before any work starts:** the file reads as CSV, has a header and at least one
//! row, names no column twice, every column names an instance of the scenario and one of its
//! variables (the first set is resolved against the models, so an unknown variable or a bad
//! unit in it is an error naming the column); ids are unique. A value that is bad in a later
//! set is that set's failure.
//!
//! **Parallel, streamed, resumable.** Sets run on a rayon pool, each worker building its
//! system once and reparameterising it ([`crate::eval`]); each row is written and flushed as
//! its set finishes. A rerun with the same `--out` keeps the rows there (a torn last line is
//! cut off first) and runs only the sets whose id is not in it yet; a file with other
//! columns is refused, never overwritten.

use crate::eval::{evaluate_streamed, Evaluator, Outcome, Summary, Worker};
use crate::experiment::{self, number_cell, Experiment, Kind, SweepSpec};
use fescycle::error::Location;
use fescycle::progress::Progress;
use fescycle::scenario::Scenario;
use fescycle::system::{BuildOptions, System};
use fescycle::values::{Override, ParamValue, VarRef};
use fescycle::{Error, Result};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Options of [`run_batch`].
#[derive(Clone, Debug)]
pub struct BatchOptions {
    pub params: PathBuf,
    pub out: PathBuf,
    pub jobs: Option<usize>,
    pub build: BuildOptions,
}

/// One set of the sets file.
#[derive(Clone, Debug)]
pub struct Set {
    pub id: String,
    /// The cells as written, one per parameter column.
    pub cells: Vec<String>,
    pub settings: Vec<Override>,
}

/// The sets file, parsed and checked against the scenario's instances.
#[derive(Clone, Debug)]
pub struct Sets {
    /// The parameter columns (`instance.variable`), in file order.
    pub columns: Vec<String>,
    pub sets: Vec<Set>,
}

/// An error in the sets file (or a batch table to resume) at `line` (0: the whole file).
fn bad(path: &Path, line: usize, message: impl std::fmt::Display) -> Error {
    Error::Invalid { at: Location { file: path.to_path_buf(), line, key: String::new() }, message: message.to_string() }
}

impl Sets {
    /// Read and check `path` against `scenario` (instances and column names only; values
    /// are checked by the models, see [`check`]).
    pub fn from_file(path: &Path, scenario: &Scenario) -> Result<Sets> {
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_path(path)
            .map_err(|e| bad(path, 0, format!("cannot read the sets file: {e}")))?;
        let header: Vec<String> =
            rdr.headers().map_err(|e| bad(path, 1, format!("cannot read the header: {e}")))?.iter().map(|h| h.trim().to_string()).collect();
        if header.iter().all(|h| h.is_empty()) {
            return Err(bad(path, 1, "the sets file is empty: it needs a header of instance.variable columns and one row per set"));
        }
        let id_col = header.iter().position(|h| h == "id");
        let mut columns = Vec::new();
        let mut targets = Vec::new();
        for (k, h) in header.iter().enumerate() {
            if Some(k) == id_col {
                continue;
            }
            let target = scenario.var_ref(h, Location { file: path.to_path_buf(), line: 1, key: h.clone() })?;
            if columns.contains(h) {
                return Err(bad(path, 1, format!("column \"{h}\" appears twice")));
            }
            columns.push(h.clone());
            targets.push((k, target));
        }
        if columns.is_empty() {
            return Err(bad(path, 1, "no parameter column (instance.variable) in the header"));
        }
        let mut sets = Vec::new();
        let mut ids = HashSet::new();
        for (i, rec) in rdr.records().enumerate() {
            let line = i + 2;
            let rec = rec.map_err(|e| bad(path, line, e))?;
            if rec.len() != header.len() {
                return Err(bad(path, line, format!("{} cells, the header has {}", rec.len(), header.len())));
            }
            let id = match id_col {
                Some(c) => rec[c].trim().to_string(),
                None => (i + 1).to_string(),
            };
            if id.is_empty() {
                return Err(bad(path, line, "empty id"));
            }
            if !ids.insert(id.clone()) {
                return Err(bad(path, line, format!("id \"{id}\" appears twice")));
            }
            let mut cells = Vec::new();
            let mut settings = Vec::new();
            for (k, target) in &targets {
                let cell = rec[*k].trim();
                cells.push(cell.to_string());
                if cell.is_empty() {
                    continue;
                }
                let target = VarRef { at: Location { line, ..target.at.clone() }, ..target.clone() };
                settings.push(Override::new(target, ParamValue::from_text(cell)));
            }
            sets.push(Set { id, cells, settings });
        }
        if sets.is_empty() {
            return Err(bad(path, 0, "the sets file has a header but no set (row)"));
        }
        Ok(Sets { columns, sets })
    }
}

/// The scenario as an experiment whose points are the sets.
pub fn as_experiment(scenario: &Scenario) -> Experiment {
    Experiment {
        path: scenario.path.clone(),
        name: scenario.name.clone(),
        description: scenario.description.clone(),
        base: scenario.clone(),
        kind: Kind::Sweep(SweepSpec { parameters: Vec::new(), groups: 0, tune: None }),
    }
}

/// Check the first set against the models: every column's variable exists and takes a
/// value of that kind (build only, nothing run).
pub fn check(scenario: &Scenario, sets: &Sets, build: &BuildOptions) -> Result<()> {
    let exp = as_experiment(scenario);
    System::build(&exp.scenario_for(&sets.sets[0].settings), build).map(|_| ())
}

/// The output header.
pub fn header(scenario: &Scenario, sets: &Sets) -> Vec<String> {
    let mut h = vec!["id".to_string()];
    h.extend(sets.columns.iter().cloned());
    h.extend(["status", "wall_time_s"].map(String::from));
    h.extend(experiment::metric_columns(scenario));
    h
}

/// Cut a torn last line, check the header, return the ids already in `out`.
fn done_ids(out: &Path, header: &[String]) -> Result<HashSet<String>> {
    let bytes = crate::sweep::read_cutting_torn_line(out, "resume from the batch results")?;
    let mut ids = HashSet::new();
    if bytes.is_empty() {
        return Ok(ids);
    }
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).from_reader(bytes.as_slice());
    let h: Vec<String> = rdr.headers().map_err(|e| bad(out, 1, e))?.iter().map(str::to_string).collect();
    if h != header {
        return Err(bad(out, 1, "written by a different batch (other columns): choose another --out or move it away"));
    }
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad(out, i + 2, e))?;
        ids.insert(rec.get(0).unwrap_or("").to_string());
    }
    Ok(ids)
}

fn row(set: &Set, o: &Outcome, metric_cols: &[String]) -> Vec<String> {
    let mut r = vec![set.id.clone()];
    r.extend(set.cells.iter().cloned());
    r.push(match &o.error {
        None => "ok".to_string(),
        Some(e) => e.replace('\n', " | "),
    });
    r.push(format!("{:.4}", o.wall_time_s));
    r.extend(metric_cols.iter().map(|m| o.metrics.get(m).map(|x| number_cell(*x)).unwrap_or_default()));
    r
}

/// Run (or resume) a batch; `progress` counts sets.
pub fn run_batch(scenario: &Scenario, opts: &BatchOptions, stop: Option<&AtomicBool>, progress: &dyn Progress) -> Result<Summary> {
    let started = Instant::now();
    let sets = Sets::from_file(&opts.params, scenario)?;
    check(scenario, &sets, &BuildOptions { metrics: true, ..opts.build.clone() })?;
    let header = header(scenario, &sets);
    let metric_cols = experiment::metric_columns(scenario);
    if let Some(dir) = opts.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, "create the output directory", e))?;
    }
    let done = if opts.out.is_file() { done_ids(&opts.out, &header)? } else { HashSet::new() };
    let todo: Vec<&Set> = sets.sets.iter().filter(|s| !done.contains(&s.id)).collect();
    let file = std::fs::OpenOptions::new().create(true).append(true).open(&opts.out).map_err(|e| Error::io(&opts.out, "open the batch results", e))?;
    let fresh = file.metadata().map(|m| m.len() == 0).unwrap_or(true);
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(file);
    let out = &opts.out;
    let csv_err = |e: csv::Error| Error::Tool { what: "batch", message: format!("{}: cannot write: {e}", out.display()) };
    if fresh {
        w.write_record(&header).map_err(csv_err)?;
        w.flush().map_err(|e| Error::io(out, "write the batch results", e))?;
    }
    progress.start(todo.len() as u64, 0);
    let exp = as_experiment(scenario);
    let ev = Evaluator { experiment: &exp, build: opts.build.clone(), keep_runs: None, stop };
    let pool = crate::pool(opts.jobs)?;
    let mut summary = Summary::new(out, sets.sets.len(), sets.sets.len() - todo.len());
    let mut write_result: Result<()> = Ok(());
    let evaluate = |worker: &mut Worker, set: &&Set| ev.evaluate(worker, &set.id, &set.settings);
    evaluate_streamed(&pool, &todo, stop, evaluate, |k, o: Outcome| {
        if o.interrupted {
            summary.interrupted = true;
            return;
        }
        if write_result.is_err() {
            return;
        }
        summary.count(&o);
        write_result = w
            .write_record(row(todo[k], &o, &metric_cols))
            .map_err(csv_err)
            .and_then(|_| w.flush().map_err(|e| Error::io(out, "write the batch results", e)));
        progress.set(summary.ran as u64, &format_args!("{} {}", todo[k].id, if o.error.is_some() { "failed" } else { "ok" }));
    });
    progress.finish();
    write_result?;
    summary.interrupted |= stop.is_some_and(|s| s.load(Ordering::Relaxed));
    summary.wall_time_s = started.elapsed().as_secs_f64();
    Ok(summary)
}
