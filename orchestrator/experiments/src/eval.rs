//! Evaluating points: each point is a full run of the experiment's base scenario with the
//! point's parameter settings, reduced to its metrics (no CSV unless asked).
//!
//! Workers: evaluations run on a rayon pool of `jobs` threads, each evaluation on its own
//! [`System`] (its own FMU instances), so workers share nothing. A worker builds its system
//! once (the FMU archives extracted and loaded, the instances created) and evaluates every
//! later point through [`System::reparameterise`]: `fmi2Reset` and the point's parameter
//! values, which FMI 2.0 allows to be set again after a reset. A point whose settings equal
//! the previous one is only reset. A failed point drops the worker's system (the next point
//! builds afresh), so a failure never leaks into another point.

use super::experiment::Experiment;
use fescycle::values::Override;
use fescycle::{Error, Result};
use fescycle::observe::{Observer};
use fescycle::system::{BuildOptions, RunControl, System};
use fescycle::metrics::{Metrics, Roles};
use fescycle::run::{run_system, RunOptions};
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The result of one evaluation.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// Flattened metrics (`final.<instance>.<variable>` for the values at the end); NaN for a
    /// metric the summary holds as null.
    pub metrics: BTreeMap<String, f64>,
    /// `None` when the run completed; else the error message (build or FMU failure).
    pub error: Option<String>,
    /// The run was interrupted (Ctrl-C): the point is not done and must not be recorded.
    pub interrupted: bool,
    /// Wall time of the evaluation (build + run), s.
    pub wall_time_s: f64,
    /// Wall time of the build alone, s.
    pub build_time_s: f64,
}

impl Outcome {
    pub fn status(&self) -> &'static str {
        if self.error.is_some() {
            "failed"
        } else {
            "completed"
        }
    }
}

/// What a streamed evaluation of many items (a sweep's points, a batch's sets) did.
#[derive(Clone, Debug)]
pub struct Summary {
    /// The table the rows were written to.
    pub table: PathBuf,
    /// Items in all, of which `skipped` were in the table already and `ran` were evaluated now
    /// (`failed` of them failed).
    pub total: usize,
    pub skipped: usize,
    pub ran: usize,
    pub failed: usize,
    /// Stopped (Ctrl-C) before every item was evaluated.
    pub interrupted: bool,
    pub wall_time_s: f64,
    /// Mean system build (or reparameterisation) time per item evaluated, s.
    pub mean_build_time_s: f64,
}

impl Summary {
    /// Nothing evaluated yet of `total` items, `skipped` of them done already.
    pub fn new(table: &Path, total: usize, skipped: usize) -> Summary {
        Summary { table: table.to_path_buf(), total, skipped, ran: 0, failed: 0, interrupted: false, wall_time_s: 0.0, mean_build_time_s: 0.0 }
    }

    /// One more item evaluated.
    pub fn count(&mut self, o: &Outcome) {
        self.ran += 1;
        self.failed += o.error.is_some() as usize;
        self.mean_build_time_s += (o.build_time_s - self.mean_build_time_s) / self.ran as f64;
    }

    /// What was done, for people: `items` names the items (`"points"`), `ok` a success.
    pub fn line(&self, items: &str, ok: &str) -> String {
        format!(
            "{} {items}: {} run now ({} {ok}, {} failed), {} already in the table; {:.1} s wall, {:.2} {items}/s (system build {:.1} ms each)",
            self.total,
            self.ran,
            self.ran - self.failed,
            self.failed,
            self.skipped,
            self.wall_time_s,
            if self.wall_time_s > 0.0 { self.ran as f64 / self.wall_time_s } else { 0.0 },
            self.mean_build_time_s * 1e3
        )
    }
}

/// Flatten a summary's metrics object.
pub fn flatten(m: &Map<String, Value>) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for (k, v) in m {
        match v {
            Value::Number(n) if !matches!(k.as_str(), "samples" | "window_start" | "window_end") => {
                out.insert(k.clone(), n.as_f64().unwrap_or(f64::NAN));
            }
            Value::Null => {
                out.insert(k.clone(), f64::NAN);
            }
            Value::Object(o) => {
                for (k2, v2) in flatten(o) {
                    out.insert(format!("{k}.{k2}"), v2);
                }
            }
            _ => {}
        }
    }
    out
}

/// A worker's reusable state: the last system it built and the settings it was built with.
#[derive(Default)]
pub struct Worker {
    last: Option<(Vec<Override>, System)>,
}

/// Evaluates points of one experiment.
pub struct Evaluator<'a> {
    pub experiment: &'a Experiment,
    pub build: BuildOptions,
    /// Write each point's results.csv and summary.json under `<dir>/<point>/`.
    pub keep_runs: Option<PathBuf>,
    pub stop: Option<&'a AtomicBool>,
}

impl Evaluator<'_> {
    /// Run one point on `worker`; `id` names its directory when runs are kept.
    pub fn evaluate(&self, worker: &mut Worker, id: &str, settings: &[Override]) -> Outcome {
        let t0 = Instant::now();
        let mut out = Outcome::default();
        let same = matches!(&worker.last, Some((s, _)) if s.as_slice() == settings);
        if worker.last.is_some() && !same {
            // Another point of the same experiment: same instances and connections, other
            // parameter values. Reparameterise the worker's system instead of building anew.
            let parameters = self.experiment.parameters_for(settings);
            let (last, sys) = worker.last.as_mut().expect("checked");
            match sys.reparameterise(&parameters) {
                Ok(()) => *last = settings.to_vec(),
                Err(e) => {
                    // a bad value of this point (the same message a build gives) or a failed
                    // fmi2Reset: the point failed, and the next one builds afresh
                    worker.last = None;
                    out.error = Some(e.to_string());
                    out.wall_time_s = t0.elapsed().as_secs_f64();
                    out.build_time_s = out.wall_time_s;
                    return out;
                }
            }
        } else if same {
            let (_, sys) = worker.last.as_mut().expect("checked");
            if let Err(e) = sys.reset() {
                worker.last = None;
                out.error = Some(e.to_string());
                out.wall_time_s = t0.elapsed().as_secs_f64();
                return out;
            }
        }
        let system = if let Some((_, sys)) = worker.last.as_mut() {
            sys
        } else {
            let scenario = self.experiment.scenario_for(settings);
            match System::build(&scenario, &BuildOptions { metrics: true, ..self.build.clone() }) {
                Ok(sys) => {
                    worker.last = Some((settings.to_vec(), sys));
                    &mut worker.last.as_mut().expect("just set").1
                }
                Err(e) => {
                    out.error = Some(e.to_string());
                    out.wall_time_s = t0.elapsed().as_secs_f64();
                    out.build_time_s = out.wall_time_s;
                    return out;
                }
            }
        };
        out.build_time_s = t0.elapsed().as_secs_f64();
        let r = match &self.keep_runs {
            Some(dir) => {
                let opts = RunOptions { out_dir: dir.join(id), build: self.build.clone() };
                let r = run_system(system, &opts, self.stop, &());
                match r {
                    Ok(o) => {
                        out.metrics = flatten(&o.summary.metrics);
                        Ok(())
                    }
                    Err(e) => Err(e),
                }
            }
            None => metrics_only(system, self.stop).map(|m| out.metrics = flatten(&m)),
        };
        match r {
            Ok(()) => {}
            Err(Error::Interrupted { .. }) => out.interrupted = true,
            Err(e) => out.error = Some(e.to_string()),
        }
        if out.error.is_some() || out.interrupted {
            // A failed system is not reused.
            worker.last = None;
        }
        out.wall_time_s = t0.elapsed().as_secs_f64();
        out
    }
}

/// Run a built system with the metrics as the only observer.
fn metrics_only(system: &mut System, stop: Option<&AtomicBool>) -> Result<Map<String, Value>> {
    let from = system.scenario().metrics.from_time;
    let mut metrics = Metrics::new(Roles::from_columns(system.columns(), &system.models()), from);
    {
        let mut observers: [&mut dyn Observer; 1] = [&mut metrics];
        system.run(&mut observers, RunControl { progress: None, stop })?;
    }
    Ok(metrics.results())
}

/// Evaluate `items` in parallel on `pool`, each worker thread with its own [`Worker`] (built
/// once, reparameterised for later items), and hand every result to `done` on the calling
/// thread as it finishes (in finishing order, with the item's index), so tables can be
/// streamed row by row. Once `stop` is set no further item starts.
pub fn evaluate_streamed<T: Sync, R: Send>(
    pool: &rayon::ThreadPool,
    items: &[T],
    stop: Option<&AtomicBool>,
    eval: impl Fn(&mut Worker, &T) -> R + Sync,
    mut done: impl FnMut(usize, R),
) {
    use rayon::prelude::*;
    use std::sync::atomic::Ordering;
    let (tx, rx) = std::sync::mpsc::channel::<(usize, R)>();
    std::thread::scope(|s| {
        let eval = &eval;
        s.spawn(move || {
            pool.install(|| {
                items.par_iter().enumerate().for_each_init(
                    || (Worker::default(), tx.clone()),
                    |(worker, tx), (k, item)| {
                        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                            return;
                        }
                        let _ = tx.send((k, eval(worker, item)));
                    },
                )
            });
            drop(tx);
        });
        for (k, r) in rx {
            done(k, r);
        }
    });
}

/// [`evaluate_streamed`] over items an iterator yields as the workers take them (a sets file
/// read row by row), so that only the items being evaluated and the results not yet handed on
/// are held: memory does not grow with the number of items. `done` gets each item back with
/// its result, in finishing order. Once `stop` is set no further item starts.
pub fn evaluate_stream<T: Send, R: Send>(
    pool: &rayon::ThreadPool,
    items: impl Iterator<Item = T> + Send,
    stop: Option<&AtomicBool>,
    eval: impl Fn(&mut Worker, &T) -> R + Sync,
    mut done: impl FnMut(T, R),
) {
    use rayon::iter::{ParallelBridge, ParallelIterator};
    use std::sync::atomic::Ordering;
    // results wait here for the writer: at most a few per worker
    let (tx, rx) = std::sync::mpsc::sync_channel::<(T, R)>(2 * pool.current_num_threads().max(1));
    let stopped = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    // an iterator that ends once stop is set, so the workers ask for no further item
    let items = items.take_while(|_| !stopped());
    std::thread::scope(|s| {
        let eval = &eval;
        s.spawn(move || {
            pool.install(|| {
                items.par_bridge().for_each_init(
                    || (Worker::default(), tx.clone()),
                    |(worker, tx), item| {
                        if stopped() {
                            return;
                        }
                        let r = eval(worker, &item);
                        let _ = tx.send((item, r));
                    },
                )
            });
            drop(tx);
        });
        for (item, r) in rx {
            done(item, r);
        }
    });
}
