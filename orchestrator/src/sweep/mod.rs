//! `fescycle sweep EXPERIMENT`: parameter sweeps, each point a full scenario run (thesis
//! chapter 5: 5.4 gear ratios, 5.5 crank positions, 5.6 gear ratios with the fuzzy clutch).
//!
//! - [`experiment`]: experiment files (shared with [`crate::optimize`]);
//! - [`eval`]: evaluating a point on a worker (its own FMU instances).
//!
//! **The table** `<out>/sweep.csv`: one row per finished point, written and flushed as each
//! point finishes (in finishing order): `point` (its index in the expansion), one column per
//! swept parameter (`instance.variable`, with ` [unit]` when the values carry one; the cells
//! are the values as written), `status` (`completed` or `failed`), `error` (the message of a
//! failed point, e.g. the FMU's own log lines for an unreachable crank position), `wall_time_s`,
//! then every metric of [`experiment::metric_columns`] (empty when a run does not produce it).
//!
//! **Resuming.** A rerun with the same `--out` reads the table, keeps its rows untouched and
//! runs only the points whose parameter values are not in it yet (a failed point counts as
//! done: its failure is deterministic). A torn last line (a process killed mid-write) is cut
//! off first. A table written by a different experiment (other columns) is an error, never
//! overwritten. Ctrl-C stops at once; the points running then are not recorded.
//!
//! **Figures** (`<out>/figures/<metric>.svg` and `.png`), drawn at the end from the table:
//! each metric against the first swept parameter, one line per combination of the other
//! parameters' values (failed points left out).

pub mod eval;
pub mod experiment;

use crate::error::{Error, Result};
use crate::master::BuildOptions;
use crate::paths;
use crate::scenario::ParamValue;
use eval::{Evaluator, Outcome, Worker};
use experiment::{number_cell, Experiment, Kind, Point, SweepSpec};
use rayon::prelude::*;
use std::collections::HashSet;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// The command-line arguments `fescycle sweep` and `fescycle optimize` share.
#[derive(clap::Args, Debug)]
pub struct ExperimentArgs {
    /// An experiment file, or the name of a shipped experiment (orchestrator/experiments).
    pub experiment: String,
    /// Output directory [default: results/<experiment file stem>]. A sweep rerun into the
    /// same directory resumes: points already in <out>/sweep.csv are skipped.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Parallel workers, each with its own FMU instances [default: the number of cores].
    #[arg(long, short, value_name = "N")]
    pub jobs: Option<usize>,
    /// Directory holding the .fmu files [default: $FES_FMU_DIR, else <workspace>/target/fmu].
    #[arg(long, value_name = "DIR")]
    pub fmu_dir: Option<PathBuf>,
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

impl ExperimentArgs {
    /// The experiment file, the parsed experiment and the build options.
    pub fn load(&self) -> Result<(PathBuf, Experiment, BuildOptions)> {
        let path = experiment::find_experiment(&self.experiment)?;
        let exp = Experiment::from_file(&path)?;
        let build = BuildOptions { fmu_dir: paths::fmu_dir(self.fmu_dir.as_deref()), monolithic: self.monolithic, metrics: true };
        Ok((path, exp, build))
    }

    /// `--out`, else `results/<experiment file stem>`.
    pub fn out_dir(&self, path: &Path) -> PathBuf {
        self.out.clone().unwrap_or_else(|| default_out_dir(path))
    }
}

/// Command-line arguments of `fescycle sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub common: ExperimentArgs,
    /// Also write every point's results.csv and summary.json to <out>/runs/<point>/.
    #[arg(long)]
    pub keep_runs: bool,
}

/// The default output directory of an experiment: `results/<file stem>`.
pub fn default_out_dir(experiment: &Path) -> PathBuf {
    let stem = experiment.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "experiment".into());
    PathBuf::from("results").join(stem)
}

/// Install a Ctrl-C handler setting the returned flag (a second Ctrl-C exits at once).
pub(crate) fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    let _ = ctrlc::set_handler(move || {
        if s.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    stop
}

/// A rayon pool of `jobs` threads (default: the number of cores).
pub(crate) fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool> {
    let n = jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)).max(1);
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| Error::Tool { what: "sweep", message: format!("cannot start {n} worker threads: {e}") })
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
    let opts = SweepOptions { out: c.out_dir(&path), jobs: c.jobs, build, keep_runs: args.keep_runs, quiet: c.quiet };
    let stop = stop_flag();
    let summary = run_sweep(&exp, &opts, Some(&stop))?;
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
        if let Some(f) = summary.figures.first() {
            eprintln!("{} figures in {}", summary.figures.len(), f.parent().unwrap_or(Path::new(".")).display());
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
    let sets: Vec<_> = points.iter().map(|p| p.settings.clone()).collect();
    let n = exp.validate(build, &sets)?;
    println!("  OK: {n} systems built (every point's parameters resolved against the models); nothing run");
    Ok(())
}

/// Options of [`run_sweep`].
#[derive(Clone, Debug)]
pub struct SweepOptions {
    pub out: PathBuf,
    pub jobs: Option<usize>,
    pub build: BuildOptions,
    pub keep_runs: bool,
    pub quiet: bool,
}

/// What [`run_sweep`] did.
#[derive(Clone, Debug)]
pub struct SweepSummary {
    pub table: PathBuf,
    pub total: usize,
    pub skipped: usize,
    pub ran: usize,
    pub failed: usize,
    pub interrupted: bool,
    pub wall_time_s: f64,
    /// Mean build time per point, s.
    pub mean_build_time_s: f64,
    pub figures: Vec<PathBuf>,
}

/// The table's header for a sweep.
pub fn header(exp: &Experiment, spec: &SweepSpec) -> Vec<String> {
    let mut h = vec!["point".to_string()];
    h.extend(spec.parameters.iter().map(|p| p.column()));
    h.extend(["status", "error", "wall_time_s"].map(String::from));
    h.extend(experiment::metric_columns(&exp.base));
    h
}

/// Read an existing table: cut a torn last line, check the header, return the parameter
/// cells of the rows in it.
fn read_done(table: &Path, header: &[String], nparams: usize) -> Result<HashSet<Vec<String>>> {
    let mut f = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(table)
        .map_err(|e| Error::io(table, "open the sweep table", e))?;
    let mut bytes = Vec::new();
    f.read_to_end(&mut bytes).map_err(|e| Error::io(table, "read the sweep table", e))?;
    if !bytes.is_empty() && !bytes.ends_with(b"\n") {
        let keep = bytes.iter().rposition(|&b| b == b'\n').map(|i| i + 1).unwrap_or(0);
        f.set_len(keep as u64).map_err(|e| Error::io(table, "cut the torn last line of the sweep table", e))?;
        f.seek(SeekFrom::Start(keep as u64)).map_err(|e| Error::io(table, "seek in the sweep table", e))?;
        bytes.truncate(keep);
    }
    let mut done = HashSet::new();
    if bytes.is_empty() {
        return Ok(done);
    }
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).from_reader(bytes.as_slice());
    let h: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::Data { message: format!("{}: cannot read its header: {e}", table.display()) })?
        .iter()
        .map(str::to_string)
        .collect();
    if h != header {
        return Err(Error::Data {
            message: format!(
                "{}: the table was written by a different sweep (its columns are {}; this sweep's are {}); choose another --out or move it away",
                table.display(),
                h.join(","),
                header.join(",")
            ),
        });
    }
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| Error::Data { message: format!("{}: line {}: {e}", table.display(), i + 2) })?;
        done.insert((1..=nparams).map(|k| rec.get(k).unwrap_or("").to_string()).collect());
    }
    Ok(done)
}

fn row(point: &Point, o: &Outcome, metric_cols: &[String]) -> Vec<String> {
    let mut r = vec![point.index.to_string()];
    r.extend(point.cells());
    r.push(o.status().to_string());
    r.push(o.error.clone().unwrap_or_default());
    r.push(format!("{:.4}", o.wall_time_s));
    for m in metric_cols {
        r.push(o.metrics.get(m).map(|x| number_cell(*x)).unwrap_or_default());
    }
    r
}

/// Run (or resume) a sweep, streaming `<out>/sweep.csv`, then draw the figures.
pub fn run_sweep(exp: &Experiment, opts: &SweepOptions, stop: Option<&AtomicBool>) -> Result<SweepSummary> {
    let Kind::Sweep(spec) = &exp.kind else {
        return Err(Error::Tool { what: "sweep", message: "not a sweep experiment".into() });
    };
    let started = Instant::now();
    std::fs::create_dir_all(&opts.out).map_err(|e| Error::io(&opts.out, "create the output directory", e))?;
    let _ = std::fs::copy(&exp.path, opts.out.join("experiment.toml"));
    let table = opts.out.join("sweep.csv");
    let header = header(exp, spec);
    let metric_cols = experiment::metric_columns(&exp.base);
    let points = spec.points();
    let done = if table.is_file() { read_done(&table, &header, spec.parameters.len())? } else { HashSet::new() };
    let todo: Vec<&Point> = points.iter().filter(|p| !done.contains(&p.cells())).collect();
    let skipped = points.len() - todo.len();

    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&table)
        .map_err(|e| Error::io(&table, "open the sweep table", e))?;
    let fresh = file.metadata().map(|m| m.len() == 0).unwrap_or(true);
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(file);
    let csv_err = |e: csv::Error| Error::Tool { what: "sweep", message: format!("{}: cannot write: {e}", table.display()) };
    if fresh {
        w.write_record(&header).map_err(csv_err)?;
        w.flush().map_err(|e| Error::io(&table, "write the sweep table", e))?;
    }

    let bar = if opts.quiet || todo.is_empty() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(todo.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{spinner} [{bar:30}] {pos}/{len} points, eta {eta} {wide_msg}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        b
    };
    let keep_runs = opts.keep_runs.then(|| opts.out.join("runs"));
    let ev = Evaluator { experiment: exp, build: opts.build.clone(), keep_runs, stop };
    let pool = pool(opts.jobs)?;
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Outcome)>();
    let mut ran = 0;
    let mut failed = 0;
    let mut interrupted = false;
    let mut build_time = 0.0;
    let mut write_result: Result<()> = Ok(());
    std::thread::scope(|s| {
        let todo = &todo;
        let ev = &ev;
        s.spawn(move || {
            pool.install(|| {
                todo.par_iter().enumerate().for_each_init(
                    || (Worker::default(), tx.clone()),
                    |(worker, tx), (k, p)| {
                        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                            return;
                        }
                        let o = ev.evaluate(worker, &p.index.to_string(), &p.settings);
                        let _ = tx.send((k, o));
                    },
                )
            });
            drop(tx);
        });
        for (k, o) in rx {
            if o.interrupted {
                interrupted = true;
                continue;
            }
            if write_result.is_err() {
                continue;
            }
            let p = todo[k];
            ran += 1;
            build_time += o.build_time_s;
            if o.error.is_some() {
                failed += 1;
            }
            write_result = w
                .write_record(row(p, &o, &metric_cols))
                .map_err(csv_err)
                .and_then(|_| w.flush().map_err(|e| Error::io(&table, "write the sweep table", e)));
            let label: Vec<String> = p.settings.iter().map(|s| format!("{}={}", s.variable, experiment::value_cell(&s.value))).collect();
            bar.set_message(format!("{} {}", label.join(" "), o.status()));
            bar.inc(1);
        }
    });
    bar.finish_and_clear();
    write_result?;
    interrupted |= stop.is_some_and(|s| s.load(Ordering::Relaxed));
    let figures = if interrupted {
        Vec::new()
    } else {
        let mut f = draw_figures(spec, &table, &opts.out.join("figures"), &header)?;
        f.extend(draw_referred_inertia_figures(exp, spec, &table, &opts.out.join("figures"), &header)?);
        f
    };
    Ok(SweepSummary {
        table,
        total: points.len(),
        skipped,
        ran,
        failed,
        interrupted,
        wall_time_s: started.elapsed().as_secs_f64(),
        mean_build_time_s: if ran > 0 { build_time / ran as f64 } else { 0.0 },
        figures,
    })
}

/// Each metric against the first swept parameter, one line per combination of the others.
/// A Real parameter of the experiment's base scenario (fixed overrides applied), in the
/// variable's own unit (values written with another unit are not used here).
fn base_real(exp: &Experiment, instance: &str, variable: &str) -> Option<f64> {
    exp.base.parameters.iter().rev().find(|p| p.target.instance == instance && p.target.variable == variable).and_then(|p| {
        match &p.value {
            ParamValue::Real(v, None) => Some(*v),
            ParamValue::Integer(i) => Some(*i as f64),
            _ => None,
        }
    })
}

/// When a sweep varies the bike's gear ratio, every metric is also drawn against the
/// flywheel's inertia referred to the crank, I_f / R^2 with I_f = m r^2 / 2 (thesis eqs. 5.5
/// and 5.11), the x axis of the thesis's chapter 5 figures. The flywheel mass and radius come
/// from the point when they are swept, else from the experiment's base scenario, else the
/// bike's defaults (5 kg, 0.2 m).
fn draw_referred_inertia_figures(
    exp: &Experiment,
    spec: &SweepSpec,
    table: &Path,
    dir: &Path,
    header: &[String],
) -> Result<Vec<PathBuf>> {
    let col = |v: &str| spec.parameters.iter().position(|p| p.instance == "bike" && p.variable == v && p.unit.is_none());
    let Some(ratio) = col("gear_ratio") else { return Ok(Vec::new()) };
    let (mass, radius) = (col("flywheel_mass"), col("flywheel_radius"));
    let m0 = base_real(exp, "bike", "flywheel_mass").unwrap_or(5.0);
    let r0 = base_real(exp, "bike", "flywheel_radius").unwrap_or(0.2);
    let mut rdr = csv::Reader::from_path(table)
        .map_err(|e| Error::Data { message: format!("{}: cannot read it back: {e}", table.display()) })?;
    let rows: Vec<csv::StringRecord> = rdr.records().filter_map(|r| r.ok()).collect();
    let np = spec.parameters.len();
    let cell = |r: &csv::StringRecord, k: Option<usize>, default: f64| {
        k.map_or(Some(default), |k| r.get(1 + k).and_then(|s| s.parse::<f64>().ok()))
    };
    let mut out = Vec::new();
    for (mi, name) in header.iter().enumerate().skip(np + 4) {
        let mut pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.get(1 + np) == Some("completed"))
            .filter_map(|r| {
                let (rr, m, rad) = (cell(r, Some(ratio), 0.0)?, cell(r, mass, m0)?, cell(r, radius, r0)?);
                let y = r.get(mi).and_then(|s| s.parse::<f64>().ok()).filter(|y| y.is_finite())?;
                (rr > 0.0).then(|| (0.5 * m * rad * rad / (rr * rr), y))
            })
            .collect();
        if pts.is_empty() {
            continue;
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let file = format!("{}_vs_referred_inertia", name.replace(['/', ' ', '[', ']'], "_"));
        for ext in ["svg", "png"] {
            let p = dir.join(format!("{file}.{ext}"));
            crate::plots::scatter_chart(&p, name, "referred flywheel inertia I_f / R^2 (kg m^2)", name, &[(name.as_str(), pts.as_slice())])?;
            out.push(p);
        }
    }
    Ok(out)
}

fn draw_figures(spec: &SweepSpec, table: &Path, dir: &Path, header: &[String]) -> Result<Vec<PathBuf>> {
    let mut rdr = csv::Reader::from_path(table)
        .map_err(|e| Error::Data { message: format!("{}: cannot read it back: {e}", table.display()) })?;
    let rows: Vec<csv::StringRecord> = rdr.records().filter_map(|r| r.ok()).collect();
    let np = spec.parameters.len();
    let status_col = 1 + np;
    let first_metric = np + 4;
    // x: the first parameter; other parameters not zipped with it name the lines.
    let g0 = spec.parameters[0].group;
    let others: Vec<usize> = (1..np).filter(|&k| spec.parameters[k].group != g0).collect();
    let x_of = |r: &csv::StringRecord| r.get(1).and_then(|s| s.parse::<f64>().ok());
    if rows.iter().all(|r| x_of(r).is_none()) {
        return Ok(Vec::new()); // a non-numeric first parameter: no figure
    }
    let mut out = Vec::new();
    for (mi, name) in header.iter().enumerate().skip(first_metric) {
        let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for r in rows.iter().filter(|r| r.get(status_col) == Some("completed")) {
            let (Some(x), Some(y)) = (x_of(r), r.get(mi).and_then(|s| s.parse::<f64>().ok())) else { continue };
            if !y.is_finite() {
                continue;
            }
            let label: Vec<String> =
                others.iter().map(|&k| format!("{} = {}", spec.parameters[k].column(), r.get(1 + k).unwrap_or(""))).collect();
            let label = label.join(", ");
            match lines.iter_mut().find(|l| l.0 == label) {
                Some(l) => l.1.push((x, y)),
                None => lines.push((label, vec![(x, y)])),
            }
        }
        if lines.is_empty() {
            continue;
        }
        for l in &mut lines {
            l.1.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let series: Vec<(&str, &[(f64, f64)])> = lines.iter().map(|(l, p)| (l.as_str(), p.as_slice())).collect();
        let file = name.replace(['/', ' ', '[', ']'], "_");
        let x_label = spec.parameters[0].column();
        for ext in ["svg", "png"] {
            let p = dir.join(format!("{file}.{ext}"));
            let single = series.len() == 1 && series[0].1.len() == 1;
            if single {
                crate::plots::scatter_chart(&p, name, &x_label, name, &series)?;
            } else {
                crate::plots::line_chart(&p, name, &x_label, name, &series)?;
            }
            out.push(p);
        }
    }
    Ok(out)
}
