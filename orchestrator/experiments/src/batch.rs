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
//! **Parallel, streamed, resumable, in bounded memory.** The sets file is read twice: once to
//! check it (keeping only a 16-byte hash of each id), then row by row as the workers take
//! sets, so a batch of 1e6 sets holds 16 MB of id hashes and the sets being run, not the
//! whole file.
//! Sets run on a rayon pool, each worker building its system once and reparameterising it
//! ([`crate::eval`]); each row is written and flushed as its set finishes. A rerun with the
//! same `--out` keeps the rows there (a torn last line is cut off first) and runs only the
//! sets whose id is not in it yet; a file with other columns is refused, never overwritten.
//! One batch writes a results file at a time (the file is locked while it writes).
//!
//! **Cells of text** (ids, values as written, error messages) that start with `= + - @`, a tab
//! or a carriage return are written with an apostrophe before them
//! ([`crate::experiment::guard_cell`]), so a spreadsheet shows them instead of evaluating
//! them; numbers are written as they are.

use crate::eval::{evaluate_stream, Evaluator, Outcome, Summary, Worker};
use crate::experiment::{self, guard_cell, number_cell, unguard_cell, Experiment, Kind, SweepSpec};
use fescycle::error::Location;
use fescycle::progress::Progress;
use fescycle::scenario::Scenario;
use fescycle::system::{BuildOptions, System};
use fescycle::values::{Override, ParamValue, VarRef};
use fescycle::{Error, Result};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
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

/// The sets file, checked against the scenario's instances (its header) and as a whole (every
/// row's cells, the ids), read again set by set by [`Sets::stream`].
#[derive(Clone, Debug)]
pub struct Sets {
    pub path: PathBuf,
    /// The parameter columns (`instance.variable`), in file order.
    pub columns: Vec<String>,
    /// (cell index, variable) of each parameter column.
    targets: Vec<(usize, VarRef)>,
    id_col: Option<usize>,
    width: usize,
    /// The number of sets.
    pub count: usize,
    /// The first set (checked against the models before any work).
    pub first: Set,
}

/// A set's id as the batch keeps it: a 128-bit hash (two SipHash passes), so the ids of a
/// million sets take 16 MB whatever their length (two different ids collide with a
/// probability of about n^2 / 2^129: never, in practice).
type IdKey = u128;

fn id_key(id: &str) -> IdKey {
    use std::hash::{Hash, Hasher};
    let half = |salt: u8| {
        let mut h = std::hash::DefaultHasher::new();
        salt.hash(&mut h);
        id.hash(&mut h);
        h.finish() as u128
    };
    (half(1) << 64) | half(2)
}

/// An error in the sets file (or a batch table to resume) at `line` (0: the whole file).
fn bad(path: &Path, line: usize, message: impl std::fmt::Display) -> Error {
    Error::Invalid { at: Location { file: path.to_path_buf(), line, key: String::new() }, message: message.to_string() }
}

fn reader(path: &Path) -> Result<csv::Reader<std::fs::File>> {
    csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_path(path)
        .map_err(|e| bad(path, 0, format!("cannot read the sets file: {e}")))
}

impl Sets {
    /// Read and check `path` against `scenario` (instances and column names only; values
    /// are checked by the models, see [`check`]): the header, then every row's number of
    /// cells and id, keeping only the ids. The first error returns at once.
    pub fn from_file(path: &Path, scenario: &Scenario) -> Result<Sets> {
        Sets::read_ids(path, scenario).map(|(s, _)| s)
    }

    /// [`Sets::from_file`], and the sets' ids.
    fn read_ids(path: &Path, scenario: &Scenario) -> Result<(Sets, HashSet<IdKey>)> {
        let mut rdr = reader(path)?;
        let header: Vec<String> =
            rdr.headers().map_err(|e| bad(path, 1, format!("cannot read the header: {e}")))?.iter().map(|h| h.trim().to_string()).collect();
        if header.iter().all(|h| h.is_empty()) {
            return Err(bad(path, 1, "the sets file is empty: it needs a header of instance.variable columns and one row per set"));
        }
        let id_col = header.iter().position(|h| h == "id");
        let mut columns = Vec::new();
        let mut seen = HashSet::new();
        let mut targets = Vec::new();
        for (k, h) in header.iter().enumerate() {
            if Some(k) == id_col {
                continue;
            }
            let target = scenario.var_ref(h, Location { file: path.to_path_buf(), line: 1, key: h.clone() })?;
            if !seen.insert(h.as_str()) {
                return Err(bad(path, 1, format!("column \"{}\" appears twice", fescycle::values::clip(h))));
            }
            columns.push(h.clone());
            targets.push((k, target));
        }
        if columns.is_empty() {
            return Err(bad(path, 1, "no parameter column (instance.variable) in the header"));
        }
        let mut sets = Sets { path: path.to_path_buf(), columns, targets, id_col, width: header.len(), count: 0, first: Set { id: String::new(), cells: Vec::new(), settings: Vec::new() } };
        let mut ids = HashSet::new();
        let mut rec = csv::StringRecord::new();
        let mut i = 0;
        while rdr.read_record(&mut rec).map_err(|e| bad(path, i + 2, e))? {
            let set = sets.set(i, &rec)?;
            if !ids.insert(id_key(&set.id)) {
                return Err(bad(path, i + 2, format!("id \"{}\" appears twice", fescycle::values::clip(&set.id))));
            }
            if i == 0 {
                sets.first = set;
            }
            i += 1;
        }
        if i == 0 {
            return Err(bad(path, 0, "the sets file has a header but no set (row)"));
        }
        sets.count = i;
        Ok((sets, ids))
    }

    /// Data row `i` (0-based) as a set.
    fn set(&self, i: usize, rec: &csv::StringRecord) -> Result<Set> {
        let (path, line) = (&self.path, i + 2);
        if rec.len() != self.width {
            return Err(bad(path, line, format!("{} cells, the header has {}", rec.len(), self.width)));
        }
        let id = match self.id_col {
            Some(c) => rec[c].trim().to_string(),
            None => (i + 1).to_string(),
        };
        if id.is_empty() {
            return Err(bad(path, line, "empty id"));
        }
        let mut cells = Vec::with_capacity(self.targets.len());
        let mut settings = Vec::new();
        for (k, target) in &self.targets {
            let cell = rec[*k].trim();
            cells.push(cell.to_string());
            if cell.is_empty() {
                continue;
            }
            let target = VarRef { at: Location { line, ..target.at.clone() }, ..target.clone() };
            settings.push(Override::new(target, ParamValue::from_text(cell)));
        }
        Ok(Set { id, cells, settings })
    }

    /// The sets, read from the file again one by one, those whose id is in `skip` left out. A
    /// row that no longer reads as it did when checked (the file changed) ends the stream,
    /// its error in `failure`.
    pub fn stream<'a>(&'a self, skip: &'a HashSet<IdKey>, failure: &'a Mutex<Option<Error>>) -> Result<impl Iterator<Item = Set> + Send + 'a> {
        let mut rdr = reader(&self.path)?;
        rdr.headers().map_err(|e| bad(&self.path, 1, e))?;
        let mut i = 0;
        let mut rec = csv::StringRecord::new();
        Ok(std::iter::from_fn(move || loop {
            let fail = |e: Error| {
                *failure.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                None
            };
            match rdr.read_record(&mut rec) {
                Ok(false) => return None,
                Err(e) => return fail(bad(&self.path, i + 2, e)),
                Ok(true) => {}
            }
            let set = match self.set(i, &rec) {
                Ok(s) => s,
                Err(e) => return fail(e),
            };
            i += 1;
            if i > self.count {
                return fail(bad(&self.path, i + 1, "the sets file changed while the batch ran (more rows than when it was checked)"));
            }
            if !skip.contains(&id_key(&set.id)) {
                return Some(set);
            }
        }))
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
    System::build(&exp.scenario_for(&sets.first.settings), build).map(|_| ())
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
fn done_ids(out: &Path, header: &[String]) -> Result<HashSet<IdKey>> {
    let what = "resume from the batch results";
    let mut ids = HashSet::new();
    if cut_torn_line(out).map_err(|e| Error::io(out, what, e))? == 0 {
        return Ok(ids);
    }
    let file = std::fs::File::open(out).map_err(|e| Error::io(out, what, e))?;
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).from_reader(std::io::BufReader::new(file));
    let h: Vec<String> = rdr.headers().map_err(|e| bad(out, 1, e))?.iter().map(str::to_string).collect();
    if h != header {
        return Err(bad(out, 1, "written by a different batch (other columns): choose another --out or move it away"));
    }
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad(out, i + 2, e))?;
        ids.insert(id_key(unguard_cell(rec.get(0).unwrap_or(""))));
    }
    Ok(ids)
}

/// Cut a torn last line off `path` (a row a killed batch did not finish), reading only the
/// file's tail; returns the length left.
fn cut_torn_line(path: &Path) -> std::io::Result<u64> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = std::fs::OpenOptions::new().read(true).write(true).open(path)?;
    let len = f.metadata()?.len();
    let mut end = len;
    let mut buf = vec![0u8; 64 * 1024];
    while end > 0 {
        let start = end.saturating_sub(buf.len() as u64);
        let chunk = &mut buf[..(end - start) as usize];
        f.seek(SeekFrom::Start(start))?;
        f.read_exact(chunk)?;
        if let Some(i) = chunk.iter().rposition(|&b| b == b'\n') {
            end = start + i as u64 + 1;
            break;
        }
        end = start;
    }
    if end != len {
        f.set_len(end)?;
    }
    Ok(end)
}

fn row(set: &Set, o: &Outcome, metric_cols: &[String]) -> Vec<String> {
    let mut r = vec![guard_cell(&set.id).into_owned()];
    r.extend(set.cells.iter().map(|c| guard_cell(c).into_owned()));
    r.push(match &o.error {
        None => "ok".to_string(),
        Some(e) => guard_cell(&e.replace('\n', " | ")).into_owned(),
    });
    r.push(format!("{:.4}", o.wall_time_s));
    r.extend(metric_cols.iter().map(|m| o.metrics.get(m).map(|x| number_cell(*x)).unwrap_or_default()));
    r
}

/// Run (or resume) a batch; `progress` counts sets.
pub fn run_batch(scenario: &Scenario, opts: &BatchOptions, stop: Option<&AtomicBool>, progress: &dyn Progress) -> Result<Summary> {
    let started = Instant::now();
    let (sets, ids) = Sets::read_ids(&opts.params, scenario)?;
    check(scenario, &sets, &BuildOptions { metrics: true, ..opts.build.clone() })?;
    let header = header(scenario, &sets);
    let metric_cols = experiment::metric_columns(scenario);
    if let Some(dir) = opts.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, "create the output directory", e))?;
    }
    let out = &opts.out;
    let file = std::fs::OpenOptions::new().create(true).append(true).open(out).map_err(|e| Error::io(out, "open the batch results", e))?;
    // one batch writes a results file at a time (released when the file is closed)
    file.try_lock().map_err(|e| match e {
        std::fs::TryLockError::WouldBlock => bad(out, 0, "another fescycle batch is writing this results file; wait for it to end or choose another --out"),
        std::fs::TryLockError::Error(e) => Error::io(out, "lock the batch results", e),
    })?;
    let done = done_ids(out, &header)?;
    let fresh = file.metadata().map(|m| m.len() == 0).unwrap_or(true);
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(file);
    let csv_err = |e: csv::Error| Error::Tool { what: "batch", message: format!("{}: cannot write: {e}", out.display()) };
    if fresh {
        w.write_record(&header).map_err(csv_err)?;
        w.flush().map_err(|e| Error::io(out, "write the batch results", e))?;
    }
    // the sets already in the results file; the ids are dropped before the work starts
    let skipped = ids.iter().filter(|id| done.contains(*id)).count();
    drop(ids);
    let failure = Mutex::new(None);
    let todo = sets.stream(&done, &failure)?;
    progress.start((sets.count - skipped) as u64, 0);
    let exp = as_experiment(scenario);
    let ev = Evaluator { experiment: &exp, build: opts.build.clone(), keep_runs: None, stop };
    let pool = crate::pool(opts.jobs)?;
    let mut summary = Summary::new(out, sets.count, skipped);
    let mut write_result: Result<()> = Ok(());
    let evaluate = |worker: &mut Worker, set: &Set| ev.evaluate(worker, &set.id, &set.settings);
    evaluate_stream(&pool, todo, stop, evaluate, |set: Set, o: Outcome| {
        if o.interrupted {
            summary.interrupted = true;
            return;
        }
        if write_result.is_err() {
            return;
        }
        summary.count(&o);
        write_result = w
            .write_record(row(&set, &o, &metric_cols))
            .map_err(csv_err)
            .and_then(|_| w.flush().map_err(|e| Error::io(out, "write the batch results", e)));
        progress.set(summary.ran as u64, &format_args!("{} {}", set.id, if o.error.is_some() { "failed" } else { "ok" }));
    });
    progress.finish();
    write_result?;
    if let Some(e) = failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    summary.interrupted |= stop.is_some_and(|s| s.load(Ordering::Relaxed));
    summary.wall_time_s = started.elapsed().as_secs_f64();
    Ok(summary)
}
