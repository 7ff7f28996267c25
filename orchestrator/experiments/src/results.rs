//! The README's results tables, regenerated from runs: this module runs every row of
//! `orchestrator/results.toml` and renders the tables; `fescycle results --write README.md`
//! (and `cargo xtask results`, which packages the FMUs first) writes them between the
//! README's `<!-- results:NAME -->` and `<!-- /results:NAME -->` markers (crate
//! `fescycle-cli`, module `readme`). No number in them is typed by hand: each "ours" cell is
//! a template filled from the run's metrics.
//!
//! `orchestrator/results.toml` has `[[scenarios]]` rows (a shipped scenario, run whole) and
//! `[[experiments]]` rows (a shipped sweep or optimisation), each with a `label`, the
//! `thesis` cell (quoted from the thesis, with the place it is printed) and an `ours`
//! template. Placeholders are `{function:arguments...:digits}` (digits: decimals shown):
//!
//! - scenarios: `{metric:N}` a summary metric (`final.<instance>.<variable>` too);
//!   `{pct:metric:other:N}` the percent change of `metric` against scenario row `other`;
//!   `{radps:metric:N}` an rpm metric in rad/s; `{ms:metric:N}` a time metric in ms;
//!   `{of:other:metric:N}` a metric of scenario row `other`;
//! - sweeps (the rows of `sweep.csv`): `{min:metric:N}`, `{max:metric:N}`,
//!   `{argmin:metric:column:N}` (the column's value at the row minimising the metric),
//!   `{argmax:metric:column:N}`, `{at:metric:column=value&...:N}` (the row matching every
//!   condition), `{count}`, `{failed}`; with `keep_runs = true`, from a point's own results:
//!   `{wmin:conditions:N}` / `{wmax:conditions:N}` the lowest / highest 10 s mean cadence
//!   (rpm) over the session, `{last:conditions:column:N}` a recorded column's last value;
//! - optimisations: `{chosen:metric:N}` the chosen solution's metric, `{var:column:N}` its
//!   variable, `{hv:N}` the final hypervolume, `{evals}` the evaluations.
//!
//! Scenario rows are deterministic: the test suite renders them again and fails when the
//! README differs (`fescycle-cli`'s `tests/results.rs`). Experiment rows take minutes; their
//! wall time is shown.

use fescycle::TomlFile;
use crate::experiment::{find_experiment, Experiment, Kind};
use crate::optimize::{optimize, OptimizeOptions};
use crate::sweep::{run_sweep, SweepOptions};
use fescycle::error::{Error, Result};
use fescycle::run::{run, RunOptions};
use fescycle::system::BuildOptions;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `orchestrator/results.toml`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    #[serde(default)]
    pub scenarios: Vec<Row>,
    #[serde(default)]
    pub experiments: Vec<ExperimentRow>,
}

/// A scenario row.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    pub scenario: String,
    pub label: String,
    pub thesis: String,
    pub ours: String,
}

/// An experiment row.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentRow {
    pub experiment: String,
    pub label: String,
    pub thesis: String,
    pub ours: String,
    /// Keep each sweep point's results (for `wmin`, `wmax`, `last`).
    #[serde(default)]
    pub keep_runs: bool,
    /// Figures of the experiment (files in its `figures/`) the README shows: `fescycle
    /// results --write` copies them to `docs/results/<experiment>/`.
    #[serde(default)]
    pub figures: Vec<String>,
}

/// The spec file shipped with the repository.
pub fn spec_path() -> PathBuf {
    fescycle::paths::workspace_root().join("orchestrator").join("results.toml")
}

impl Spec {
    pub fn from_file(path: &Path) -> Result<Spec> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, "read the results spec", e))?;
        toml::from_str(&text).map_err(|e| Error::Data { message: format!("{}: {e}", path.display()) })
    }
}

/// One rendered row: label, thesis, ours, wall time (s).
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    pub label: String,
    pub thesis: String,
    pub ours: String,
    pub wall_time_s: f64,
}

/// Where runs go and how they are built.
#[derive(Clone, Debug)]
pub struct Options {
    /// Runs are written to `<out>/<scenario or experiment>/` (replaced).
    pub out: PathBuf,
    pub build: BuildOptions,
    pub jobs: Option<usize>,
}

fn fail(row: &str, message: String) -> Error {
    Error::Data { message: format!("results row '{row}': {message}") }
}

/// A number with `digits` decimals ("-" for NaN).
fn show(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "-".into()
    }
}

/// Fill the placeholders of `template`; `eval` gets the placeholder's parts (without the
/// digits) and returns a number or text.
fn fill(row: &str, template: &str, eval: &mut dyn FnMut(&[&str]) -> std::result::Result<Value, String>) -> Result<String> {
    let mut out = String::new();
    let mut rest = template;
    while let Some(i) = rest.find('{') {
        out.push_str(&rest[..i]);
        let j = rest[i..].find('}').ok_or_else(|| fail(row, format!("unclosed placeholder in \"{template}\"")))? + i;
        let inner = &rest[i + 1..j];
        let mut parts: Vec<&str> = inner.split(':').collect();
        let digits = match parts.last().and_then(|d| d.parse::<usize>().ok()) {
            Some(d) if parts.len() > 1 => {
                parts.pop();
                d
            }
            _ => 0,
        };
        match eval(&parts).map_err(|m| fail(row, format!("{{{inner}}}: {m}")))? {
            Value::Number(x) => out.push_str(&show(x, digits)),
            Value::Text(t) => out.push_str(&t),
        }
        rest = &rest[j + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// What a placeholder evaluates to.
pub enum Value {
    Number(f64),
    Text(String),
}

fn get(m: &BTreeMap<String, f64>, k: &str) -> std::result::Result<f64, String> {
    m.get(k).copied().ok_or_else(|| format!("no metric '{k}'"))
}

/// Run every scenario row and render it.
pub fn scenario_rows(spec: &Spec, opts: &Options) -> Result<Vec<Rendered>> {
    let mut runs = Vec::new();
    for r in &spec.scenarios {
        if spec.scenarios.iter().filter(|x| x.scenario == r.scenario).count() > 1 {
            return Err(fail(&r.scenario, "the scenario has more than one row".into()));
        }
        let path = fescycle::paths::find_scenario(&r.scenario)?;
        let scenario = fescycle::ssp::load(&path)?;
        let started = Instant::now();
        let out = run(&scenario, &RunOptions { out_dir: opts.out.join(&r.scenario), build: opts.build.clone() }, None, &())?;
        runs.push((crate::eval::flatten(&out.summary.metrics), started.elapsed().as_secs_f64()));
    }
    let by_name: BTreeMap<&str, &BTreeMap<String, f64>> =
        spec.scenarios.iter().zip(&runs).map(|(r, (m, _))| (r.scenario.as_str(), m)).collect();
    let mut rows = Vec::new();
    for (r, (m, wall)) in spec.scenarios.iter().zip(&runs) {
        let ours = fill(&r.scenario, &r.ours, &mut |p: &[&str]| {
            Ok(Value::Number(match p {
                ["pct", metric, other] => {
                    let o = by_name.get(other).ok_or_else(|| format!("no scenario row '{other}'"))?;
                    100.0 * (get(m, metric)? / get(o, metric)? - 1.0)
                }
                ["radps", metric] => get(m, metric)? * std::f64::consts::PI / 30.0,
                ["ms", metric] => get(m, metric)? * 1e3,
                ["of", other, metric] => get(by_name.get(other).ok_or_else(|| format!("no scenario row '{other}'"))?, metric)?,
                [metric] => get(m, metric)?,
                _ => return Err("unknown placeholder".into()),
            }))
        })?;
        rows.push(Rendered { label: r.label.clone(), thesis: r.thesis.clone(), ours, wall_time_s: *wall });
    }
    Ok(rows)
}

/// A table read as rows of `column -> cell`.
fn read_rows(path: &Path) -> Result<Vec<BTreeMap<String, String>>> {
    let mut rdr = csv::Reader::from_path(path).map_err(|e| Error::Data { message: format!("{}: {e}", path.display()) })?;
    let headers = rdr.headers().map_err(|e| Error::Data { message: format!("{}: {e}", path.display()) })?.clone();
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| Error::Data { message: format!("{}: {e}", path.display()) })?;
        rows.push(headers.iter().zip(rec.iter()).map(|(h, v)| (h.to_string(), v.to_string())).collect());
    }
    Ok(rows)
}

fn num(row: &BTreeMap<String, String>, col: &str) -> std::result::Result<f64, String> {
    let cell = row.get(col).ok_or_else(|| format!("no column '{col}'"))?;
    Ok(cell.trim().parse::<f64>().unwrap_or(f64::NAN))
}

/// The rows matching `col=value&col2=value2` (numbers compared as numbers).
fn matching<'a>(rows: &'a [BTreeMap<String, String>], conds: &str) -> std::result::Result<Vec<&'a BTreeMap<String, String>>, String> {
    let conds: Vec<(&str, &str)> =
        conds.split('&').map(|c| c.split_once('=').ok_or_else(|| format!("condition '{c}' is not column=value"))).collect::<std::result::Result<_, _>>()?;
    let same = |cell: &str, want: &str| match (cell.trim().parse::<f64>(), want.trim().parse::<f64>()) {
        (Ok(a), Ok(b)) => (a - b).abs() <= 1e-9 * b.abs().max(1.0),
        _ => cell.trim() == want.trim(),
    };
    let out: Vec<_> = rows.iter().filter(|r| conds.iter().all(|(c, v)| r.get(*c).is_some_and(|cell| same(cell, v)))).collect();
    if out.is_empty() {
        return Err(format!("no row matches {conds:?}"));
    }
    Ok(out)
}

/// The extreme (`min` or not) finite value of `metric` over the completed rows, and its row.
fn extreme<'a>(rows: &'a [BTreeMap<String, String>], metric: &str, min: bool) -> std::result::Result<(f64, &'a BTreeMap<String, String>), String> {
    let mut best: Option<(f64, &BTreeMap<String, String>)> = None;
    for r in rows {
        let x = num(r, metric)?;
        if !x.is_finite() {
            continue;
        }
        if best.is_none_or(|(b, _)| if min { x < b } else { x > b }) {
            best = Some((x, r));
        }
    }
    best.ok_or_else(|| format!("no finite '{metric}' in any row"))
}

/// Lowest and highest 10 s mean cadence (rpm) of a kept run.
fn window_means(run_dir: &Path) -> std::result::Result<(f64, f64), String> {
    let w = crate::sweep::window_means(&run_dir.join("results.csv"), 10.0, &["bike.crank_speed"]).map_err(|e| e.to_string())?;
    let rpm = w.iter().map(|(_, m)| m[0] * 30.0 / std::f64::consts::PI);
    let (lo, hi) = rpm.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if w.is_empty() {
        return Err(format!("{}: no whole 10 s window", run_dir.display()));
    }
    Ok((lo, hi))
}

/// Run every experiment row and render it; `after` is called with each finished experiment
/// and its output directory, with the run of an optimisation (the command line draws the
/// figures there).
pub fn experiment_rows(spec: &Spec, opts: &Options, after: &dyn Fn(&Experiment, &Path, Option<&fes_optim::Run>) -> Result<()>) -> Result<Vec<Rendered>> {
    let mut rendered = Vec::new();
    for r in &spec.experiments {
        let path = find_experiment(&r.experiment)?;
        let exp = Experiment::from_file(&path)?;
        let out = opts.out.join(&r.experiment);
        if out.exists() {
            std::fs::remove_dir_all(&out).map_err(|e| Error::io(&out, "remove the previous results", e))?;
        }
        let started = Instant::now();
        let ours = match &exp.kind {
            Kind::Sweep(_) => {
                let so = SweepOptions { out: out.clone(), jobs: opts.jobs, build: opts.build.clone(), keep_runs: r.keep_runs };
                let s = run_sweep(&exp, &so, None, &())?;
                after(&exp, &out, None)?;
                let rows = read_rows(&s.table)?;
                let done: Vec<BTreeMap<String, String>> = rows.iter().filter(|x| x.get("status").is_some_and(|s| s == "completed")).cloned().collect();
                fill(&r.experiment, &r.ours, &mut |p: &[&str]| {
                    Ok(match p {
                        ["min", m] => Value::Number(extreme(&done, m, true)?.0),
                        ["max", m] => Value::Number(extreme(&done, m, false)?.0),
                        ["argmin", m, c] => Value::Number(num(extreme(&done, m, true)?.1, c)?),
                        ["argmax", m, c] => Value::Number(num(extreme(&done, m, false)?.1, c)?),
                        ["at", m, conds] => Value::Number(num(matching(&rows, conds)?[0], m)?),
                        ["count"] => Value::Number(rows.len() as f64),
                        ["failed"] => Value::Number((rows.len() - done.len()) as f64),
                        ["wmin" | "wmax", conds] => {
                            let point = matching(&rows, conds)?[0].get("point").cloned().unwrap_or_default();
                            let (lo, hi) = window_means(&out.join("runs").join(point))?;
                            Value::Number(if p[0] == "wmin" { lo } else { hi })
                        }
                        ["last", conds, col] => {
                            let point = matching(&rows, conds)?[0].get("point").cloned().unwrap_or_default();
                            let run = read_rows(&out.join("runs").join(point).join("results.csv")).map_err(|e| e.to_string())?;
                            Value::Number(num(run.last().ok_or("an empty run")?, col)?)
                        }
                        _ => return Err("unknown placeholder for a sweep".into()),
                    })
                })?
            }
            Kind::Optimize(_) => {
                let oo = OptimizeOptions { out: out.clone(), jobs: opts.jobs, build: opts.build.clone(), resume: false, generations: None, stop_after: None };
                let s = optimize(&exp, &oo, None, &())?;
                after(&exp, &out, Some(&s.run))?;
                let file = s.result_file.ok_or_else(|| fail(&r.experiment, "the optimisation wrote no result".into()))?;
                let text = std::fs::read_to_string(&file).map_err(|e| Error::io(&file, "read the result", e))?;
                let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| fail(&r.experiment, e.to_string()))?;
                let f = |x: &serde_json::Value| x.as_f64().unwrap_or(f64::NAN);
                fill(&r.experiment, &r.ours, &mut |p: &[&str]| {
                    Ok(Value::Number(match p {
                        ["chosen", m] => f(v["chosen_metrics"].get(*m).ok_or_else(|| format!("no chosen metric '{m}'"))?),
                        ["var", c] => f(v["chosen"]["variables"].get(*c).ok_or_else(|| format!("no variable '{c}'"))?),
                        ["hv"] => f(&v["final_hypervolume"]),
                        ["evals"] => f(&v["evaluations"]),
                        _ => return Err("unknown placeholder for an optimisation".into()),
                    }))
                })?
            }
        };
        rendered.push(Rendered { label: r.label.clone(), thesis: r.thesis.clone(), ours, wall_time_s: started.elapsed().as_secs_f64() });
    }
    Ok(rendered)
}

/// A markdown table: `| label | thesis | ours |` and, with `wall`, a wall-time column.
pub fn table(header: [&str; 3], rows: &[Rendered], wall: bool) -> String {
    let mut s = format!("| {} | {} | {} |", header[0], header[1], header[2]);
    s.push_str(if wall { " wall time |\n|---|---|---|---|\n" } else { "\n|---|---|---|\n" });
    for r in rows {
        s.push_str(&format!("| {} | {} | {} |", r.label, r.thesis, r.ours));
        if wall {
            s.push_str(&format!(" {:.1} s |", r.wall_time_s));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placeholders_and_row_selection() {
        let mut calls = Vec::new();
        let s = fill("r", "a {x:2} b {pct:y:z:0} c {n}", &mut |p: &[&str]| {
            calls.push(p.join("|"));
            Ok(Value::Number(1.23456))
        })
        .unwrap();
        assert_eq!(s, "a 1.23 b 1 c 1");
        assert_eq!(calls, ["x", "pct|y|z", "n"]);
        assert!(fill("r", "a {x", &mut |_: &[&str]| Ok(Value::Number(0.0))).is_err());
        let rows = vec![
            [("a", "1"), ("m", "5")].into_iter().map(|(k, v)| (k.to_string(), v.to_string())).collect::<BTreeMap<_, _>>(),
            [("a", "2"), ("m", "3")].into_iter().map(|(k, v)| (k.to_string(), v.to_string())).collect(),
        ];
        assert_eq!(extreme(&rows, "m", true).unwrap().0, 3.0);
        assert_eq!(num(extreme(&rows, "m", false).unwrap().1, "a").unwrap(), 1.0);
        assert_eq!(matching(&rows, "a=2.0").unwrap().len(), 1);
        assert!(matching(&rows, "a=3").is_err());
    }
}
