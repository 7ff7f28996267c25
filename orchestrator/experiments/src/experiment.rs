//! Experiment files (TOML): a base scenario, fixed overrides, and either a `[sweep]` or an
//! `[optimize]` table. See `orchestrator/experiments/shipped/example.toml` for a commented
//! example.
//!
//! ```toml
//! name = "ch5.4 gear ratios"
//! base = "example"              # a shipped scenario name, or a path relative to this file
//! stop_time = 10.0              # optional overrides of the base scenario
//! step = 0.005
//! metrics_from_time = 2.0
//!
//! [parameters.controller]       # fixed overrides, as in a scenario file
//! clutch_logic = 1
//!
//! [sweep]
//! combine = "grid"              # "grid" (default: every combination) or "zip" (i-th together)
//! [sweep.parameters]            # "instance.variable" = a list or a range
//! "bike.gear_ratio" = { from = 0.33, to = 3.0, count = 58, group = "r" }
//! "controller.favsf" = { from = 0.33, to = 3.0, count = 58, group = "r" }
//! "bike.crank_x" = { values = [0.65, 0.70] }
//! "controller.push_end" = { from = 120, to = 150, step = 10, unit = "deg" }
//! ```
//!
//! Parameters in the same `group` are zipped (equal lengths); groups and ungrouped parameters
//! are combined as a grid, the first one written varying slowest.
//!
//! ```toml
//! [optimize]
//! algorithm = "ga"              # "ga" | "moga" | "nsga2"
//! generations = 60              # evaluated populations, including the initial one
//! population = 40
//! seed = 1
//! objectives = ["cadence_mse"]  # metric names, or { metric = "...", transform = "1/x", scale = 100 }
//! [optimize.variables]
//! "controller.k1_error_gain" = { from = 0.0005, to = 0.05, label = "K1" }
//! "controller.push_start" = { from = 0, to = 60, unit = "deg", label = "K8" }
//! [optimize.ga]                 # optional; defaults are the thesis's (6.2.2.3)
//! crossover_probability = 0.8
//! ```
//!
//! Every error names the experiment file, the line and the key; variable names and units are
//! checked against the models when the system is built ([`Experiment::validate`]).

use fescycle::paths::Shipped;
use fescycle::scenario::{parse_quantity, Ordered, ParamValue, ParameterDecl, Scenario, VarRef};
use fescycle::system::{BuildOptions, System};
use fescycle::{Error, Location, Result};
use fescycle::Num;
use fes_optim::{Algorithm as OptAlgorithm, Config as OptConfig, GaConfig, Nsga2Config, Selection, Variable};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

type S<T> = Spanned<T>;

/// `[parameters.<instance>]`: variable name -> value.
type ParameterTable = Ordered<S<String>, S<toml::Value>>;


#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: Option<S<String>>,
    description: Option<S<String>>,
    base: S<String>,
    stop_time: Option<S<f64>>,
    step: Option<S<f64>>,
    metrics_from_time: Option<S<f64>>,
    parameters: Option<Ordered<S<String>, ParameterTable>>,
    sweep: Option<RawSweep>,
    optimize: Option<RawOptimize>,
    tune: Option<RawOptimize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    combine: Option<S<String>>,
    parameters: Ordered<S<String>, S<RawRange>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    values: Option<S<Vec<S<toml::Value>>>>,
    from: Option<S<toml::Value>>,
    to: Option<S<toml::Value>>,
    step: Option<S<toml::Value>>,
    count: Option<S<i64>>,
    unit: Option<S<String>>,
    group: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOptimize {
    algorithm: S<String>,
    generations: S<i64>,
    population: Option<S<i64>>,
    seed: Option<S<i64>>,
    objectives: S<Vec<S<toml::Value>>>,
    variables: Ordered<S<String>, S<RawVariable>>,
    reference_point: Option<S<Vec<f64>>>,
    reuse_evaluations: Option<S<bool>>,
    choose_weights: Option<S<Vec<f64>>>,
    constraints: Option<S<Vec<S<RawConstraint>>>>,
    ga: Option<RawGa>,
    moga: Option<RawGa>,
    nsga2: Option<RawNsga2>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariable {
    from: S<toml::Value>,
    to: S<toml::Value>,
    unit: Option<S<String>>,
    label: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConstraint {
    metric: String,
    min: Option<f64>,
    max: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGa {
    bits_per_variable: Option<S<i64>>,
    crossover_probability: Option<S<f64>>,
    mutation_probability: Option<S<f64>>,
    selection: Option<S<String>>,
    fitness: Option<S<String>>,
    elitism: Option<S<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNsga2 {
    crossover_probability: Option<S<f64>>,
    crossover_eta: Option<S<f64>>,
    mutation_probability: Option<S<f64>>,
    mutation_eta: Option<S<f64>>,
}

/// The experiment text, for turning byte spans into lines and keys.
struct Source<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Source<'_> {
    fn at<T>(&self, s: &Spanned<T>, key: impl Into<String>) -> Location {
        Location::at_offset(self.file, self.text, s.span().start, key)
    }
    fn err<T>(&self, s: &Spanned<T>, key: impl Into<String>, message: impl std::fmt::Display) -> Error {
        data_error(&self.at(s, key), message)
    }
    /// An error at the line of the `[table]` header (or the first line of a dotted key).
    fn err_table(&self, table: &str, key: impl Into<String>, message: impl std::fmt::Display) -> Error {
        let line = self
            .text
            .lines()
            .position(|l| {
                let t = l.trim_start();
                t.starts_with(&format!("[{table}")) || t.starts_with(&format!("{table}."))
            })
            .map(|i| i + 1)
            .unwrap_or(0);
        data_error(&Location { file: self.file.to_path_buf(), line, key: key.into() }, message)
    }

    /// The `[table]` header in force at `offset`.
    fn table_at(&self, offset: usize) -> String {
        let o = offset.min(self.text.len());
        let mut header = String::new();
        let mut pos = 0;
        for line in self.text.split_inclusive('\n') {
            if pos > o {
                break;
            }
            let t = line.trim();
            if let Some(inner) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
                header = inner.trim_start_matches('[').trim().to_string();
            }
            pos += line.len();
        }
        header
    }

    /// (line, key) of a TOML error: its table, the key written before `=` on its line, and
    /// the field named in an unknown / missing field message.
    fn key_of_error(&self, e: &toml::de::Error) -> (usize, String) {
        let span = e.span().unwrap_or(0..0);
        let line_no = Location::at_offset(self.file, self.text, span.start, "").line;
        let line = self.text.lines().nth(line_no.saturating_sub(1)).unwrap_or("");
        let msg = e.message();
        let field = msg.split('`').nth(1).map(str::to_string).unwrap_or_default();
        let on_header = line.trim_start().starts_with('[');
        let mut parts: Vec<String> = Vec::new();
        let table = self.table_at(span.start);
        if !table.is_empty() {
            parts.push(table);
        }
        if !on_header {
            if let Some((k, _)) = line.split_once('=') {
                parts.push(k.trim().to_string());
            }
        }
        if (msg.starts_with("unknown field") || msg.starts_with("missing field")) && parts.last() != Some(&field) {
            parts.push(field);
        }
        (line_no, parts.join("."))
    }
}

fn data_error(at: &Location, message: impl std::fmt::Display) -> Error {
    Error::Data { message: format!("{at}{message}") }
}

/// One parameter setting of a point: `instance.variable = value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    pub instance: String,
    pub variable: String,
    pub value: ParamValue,
    /// Where it was written in the experiment file.
    pub at: Location,
}

impl Setting {
    /// `instance.variable`.
    pub fn name(&self) -> String {
        format!("{}.{}", self.instance, self.variable)
    }
}

/// Text of a value for a table cell (numbers in their shortest round-trip form, without the
/// unit, which goes into the column header).
pub fn value_cell(v: &ParamValue) -> String {
    match v {
        ParamValue::Real(x, _) => number_cell(*x),
        ParamValue::Integer(k) => k.to_string(),
        ParamValue::Boolean(b) => b.to_string(),
        ParamValue::Text(s) => s.clone(),
    }
}

/// Shortest round-trip text of a number ("" for NaN).
pub fn number_cell(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else if x.is_finite() && x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        let mut b = ryu::Buffer::new();
        b.format(x).to_string()
    }
}

/// A swept parameter with its expanded values.
#[derive(Clone, Debug)]
pub struct SweptParameter {
    pub instance: String,
    pub variable: String,
    /// The unit its values are written in (all the same), if any.
    pub unit: Option<String>,
    pub values: Vec<ParamValue>,
    /// Zip group (parameters of one group advance together).
    pub group: usize,
    pub at: Location,
}

impl SweptParameter {
    /// The table column: `instance.variable` or `instance.variable [unit]`.
    pub fn column(&self) -> String {
        match &self.unit {
            Some(u) => format!("{}.{} [{u}]", self.instance, self.variable),
            None => format!("{}.{}", self.instance, self.variable),
        }
    }
}

/// `[sweep]`.
#[derive(Clone, Debug)]
pub struct SweepSpec {
    pub parameters: Vec<SweptParameter>,
    /// Number of zip groups (each a grid axis).
    pub groups: usize,
    /// `[tune]`: an optimisation run at every point (its settings fixed) before the point's
    /// metrics are taken from the best solution found (thesis 5.5: phases and gains tuned
    /// per seat position).
    pub tune: Option<OptimizeSpec>,
}

/// One point of a sweep: its index in the expansion and its settings (one per swept parameter,
/// in the parameters' order).
#[derive(Clone, Debug)]
pub struct Point {
    pub index: usize,
    pub settings: Vec<Setting>,
}

impl Point {
    /// The cells identifying this point in the table.
    pub fn cells(&self) -> Vec<String> {
        self.settings.iter().map(|s| value_cell(&s.value)).collect()
    }
}

/// The most values one swept parameter may take.
pub const MAX_VALUES: usize = 1_000_000;
/// The most points a sweep may have (each a full run).
pub const MAX_POINTS: usize = 1_000_000;
/// The largest population an optimisation may have.
pub const MAX_POPULATION: usize = 100_000;
/// The most generations an optimisation may have.
pub const MAX_GENERATIONS: usize = 100_000;
/// The most evaluations (population times generations) an optimisation may have.
pub const MAX_EVALUATIONS: usize = 10_000_000;

impl SweepSpec {
    /// The number of points (the product of the groups' lengths), as a float so that a
    /// grid too large to count in `usize` still gets a number.
    pub fn point_count(&self) -> f64 {
        let mut len = vec![0.0f64; self.groups];
        for p in &self.parameters {
            len[p.group] = p.values.len() as f64;
        }
        len.iter().product()
    }

    /// Every point: the grid over the zip groups, the first group varying slowest.
    pub fn points(&self) -> Vec<Point> {
        // length of each group (validated equal within a group)
        let mut len = vec![0usize; self.groups];
        for p in &self.parameters {
            len[p.group] = p.values.len();
        }
        let total: usize = len.iter().product();
        let mut out = Vec::with_capacity(total);
        for index in 0..total {
            // mixed-radix digits, last group fastest
            let mut digit = vec![0usize; self.groups];
            let mut r = index;
            for g in (0..self.groups).rev() {
                digit[g] = r % len[g];
                r /= len[g];
            }
            let settings = self
                .parameters
                .iter()
                .map(|p| Setting {
                    instance: p.instance.clone(),
                    variable: p.variable.clone(),
                    value: p.values[digit[p.group]].clone(),
                    at: p.at.clone(),
                })
                .collect();
            out.push(Point { index, settings });
        }
        out
    }
}

/// How an objective is computed from a metric (all objectives are minimised).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Transform {
    /// `scale * x`
    Identity,
    /// `scale / x` (x must be > 0: e.g. 1 / efficiency, thesis eq. 6.4)
    Inverse,
    /// `-scale * x` (maximise x)
    Negate,
}

/// One objective.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Objective {
    /// Column name in the outputs.
    pub name: String,
    /// A metric name of the run's summary ([`METRIC_NAMES`] or `final.<instance>.<variable>`).
    pub metric: String,
    pub transform: Transform,
    pub scale: f64,
}

impl Objective {
    /// The objective from the metric value; an error message when it cannot be computed.
    pub fn apply(&self, x: Option<f64>) -> std::result::Result<f64, String> {
        let x = match x {
            Some(x) if x.is_finite() => x,
            Some(x) => return Err(format!("metric {} is {x}", self.metric)),
            None => return Err(format!("the run produced no metric {}", self.metric)),
        };
        match self.transform {
            Transform::Identity => Ok(self.scale * x),
            Transform::Negate => Ok(-self.scale * x),
            Transform::Inverse if x > 0.0 => Ok(self.scale / x),
            Transform::Inverse => Err(format!("objective {} = 1/x needs {} > 0, got {x}", self.name, self.metric)),
        }
    }
}

/// A feasibility constraint of an optimisation: an evaluation whose `metric` lies outside
/// `[min, max]` counts as failed (`+inf` objectives, "infeasible: ..." in `evaluations.csv`),
/// e.g. a stalled crank (`mean_cadence_rpm` far below the reference), whose rocking would
/// otherwise look efficient by the thesis's crank-power definition.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Constraint {
    pub metric: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl Constraint {
    /// `Err` with the reason when `x` violates the constraint.
    pub fn check(&self, x: Option<f64>) -> std::result::Result<(), String> {
        let Some(x) = x.filter(|x| x.is_finite()) else {
            return Err(format!("infeasible: no finite {}", self.metric));
        };
        if self.min.is_some_and(|m| x < m) || self.max.is_some_and(|m| x > m) {
            let bound = match (self.min, self.max) {
                (Some(a), Some(b)) => format!("in [{a}, {b}]"),
                (Some(a), None) => format!(">= {a}"),
                (None, Some(b)) => format!("<= {b}"),
                (None, None) => unreachable!("a constraint has a bound"),
            };
            return Err(format!("infeasible: {} = {} must be {bound}", self.metric, number_cell(x)));
        }
        Ok(())
    }
}

/// An optimisation variable: `instance.variable` over [lower, upper] in `unit`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct OptVariable {
    pub instance: String,
    pub variable: String,
    pub unit: Option<String>,
    pub label: Option<String>,
    pub lower: f64,
    pub upper: f64,
    #[serde(skip)]
    pub at: Location,
}

impl OptVariable {
    pub fn name(&self) -> String {
        format!("{}.{}", self.instance, self.variable)
    }
    /// Column header: `instance.variable [unit]`.
    pub fn column(&self) -> String {
        match &self.unit {
            Some(u) => format!("{} [{u}]", self.name()),
            None => self.name(),
        }
    }
    pub fn setting(&self, x: f64) -> Setting {
        Setting {
            instance: self.instance.clone(),
            variable: self.variable.clone(),
            value: ParamValue::Real(x, self.unit.clone()),
            at: self.at.clone(),
        }
    }
}

/// `[optimize]`.
#[derive(Clone, Debug)]
pub struct OptimizeSpec {
    pub variables: Vec<OptVariable>,
    pub objectives: Vec<Objective>,
    pub config: OptConfig,
    pub seed: u64,
    pub choose_weights: Option<Vec<f64>>,
    /// Feasibility constraints on the run's metrics.
    pub constraints: Vec<Constraint>,
}

/// What an experiment does.
#[derive(Clone, Debug)]
pub enum Kind {
    Sweep(SweepSpec),
    Optimize(OptimizeSpec),
}

/// A parsed experiment.
#[derive(Clone, Debug)]
pub struct Experiment {
    pub path: PathBuf,
    pub name: String,
    pub description: String,
    /// The base scenario with the experiment's fixed overrides applied.
    pub base: Scenario,
    pub kind: Kind,
}

/// The scalar metric names a run's summary can hold (see [`fescycle::metrics`]); per-muscle
/// values at the end are `final.<instance>.rf_fitness`, `.vs_fitness`, `.force_drop`.
pub const METRIC_NAMES: &[&str] = fescycle::metrics::NAMES;

/// The `final.*` variables per muscle instance.
pub const FINAL_VARIABLES: &[&str] = &["rf_fitness", "vs_fitness", "force_drop"];

/// Every metric column for a scenario: [`METRIC_NAMES`] then `final.<m>.<v>` for each
/// fes_muscle instance (by its FMU file name).
pub fn metric_columns(s: &Scenario) -> Vec<String> {
    let mut v: Vec<String> = METRIC_NAMES.iter().map(|s| s.to_string()).collect();
    for i in &s.instances {
        if is_muscle(&i.fmu) {
            for f in FINAL_VARIABLES {
                v.push(format!("final.{}.{f}", i.name));
            }
        }
    }
    v
}

fn is_muscle(fmu: &str) -> bool {
    Path::new(fmu).file_stem().is_some_and(|s| s == "fes_muscle")
}

/// Environment variable naming the directory of the shipped experiments.
pub const EXPERIMENT_DIR_ENV: &str = "FES_EXPERIMENT_DIR";

/// The shipped experiments: `$FES_EXPERIMENT_DIR`, else
/// `<workspace>/orchestrator/experiments/shipped`.
pub fn shipped() -> Shipped {
    let default = Path::new(env!("CARGO_MANIFEST_DIR")).join("shipped");
    Shipped::from_env("experiment", EXPERIMENT_DIR_ENV, default)
}

/// An experiment argument: an existing file, else a shipped experiment by name.
pub fn find_experiment(arg: &str) -> Result<PathBuf> {
    shipped().find(arg)
}

fn split_target(src: &Source, s: &Spanned<String>, key: &str) -> Result<(String, String)> {
    let t = s.get_ref().trim();
    match t.split_once('.') {
        Some((i, v)) if !i.is_empty() && !v.is_empty() && !v.contains('.') => Ok((i.to_string(), v.to_string())),
        _ => Err(src.err(s, key, format!("\"{t}\" is not of the form \"instance.variable\""))),
    }
}

/// A number written as a TOML number or as "<number> <unit>": (value, unit).
fn quantity(src: &Source, v: &Spanned<toml::Value>, key: &str) -> Result<(f64, Option<String>)> {
    match v.get_ref() {
        toml::Value::Float(x) => Ok((*x, None)),
        toml::Value::Integer(k) => Ok((*k as f64, None)),
        toml::Value::String(s) => {
            parse_quantity(s).ok_or_else(|| src.err(v, key, format!("\"{s}\" is not a number or \"<number> <unit>\"")))
        }
        other => Err(src.err(v, key, format!("expected a number or \"<number> <unit>\", not a {}", other.type_str()))),
    }
}

/// Merge a unit written with a value into the parameter's unit (all must agree).
fn same_unit(
    src: &Source,
    at: &Spanned<toml::Value>,
    key: &str,
    unit: &mut Option<String>,
    u: Option<String>,
    unit_key_given: bool,
) -> Result<()> {
    match (unit.as_ref(), u) {
        (_, None) if unit_key_given => Ok(()),
        (None, None) => Ok(()),
        (None, Some(u)) => {
            *unit = Some(u);
            Ok(())
        }
        (Some(a), Some(b)) if *a == b => Ok(()),
        (Some(a), b) => Err(src.err(
            at,
            key,
            format!(
                "all values of one parameter must be in one unit: '{}' here, '{a}' elsewhere",
                b.unwrap_or_else(|| "no unit".into())
            ),
        )),
    }
}

/// Round a generated range value to 12 significant digits, so 0.1 + 2 * 0.05 reads 0.2.
fn tidy(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

impl Experiment {
    /// Read and check an experiment file (syntax, keys, ranges, objective names). Model
    /// variables and units are checked by [`Experiment::validate`].
    pub fn from_file(path: &Path) -> Result<Experiment> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, "read the experiment file", e))?;
        Experiment::from_str(&text, path)
    }

    /// Parse experiment text; `path` names it in messages and anchors a relative `base`.
    pub fn from_str(text: &str, path: &Path) -> Result<Experiment> {
        let src = Source { file: path, text };
        let raw: Raw = toml::from_str(text).map_err(|e| {
            let (line, key) = src.key_of_error(&e);
            let mut message = e.message().to_string();
            if message.starts_with("unknown field") {
                message = format!("unknown key: {message}");
            }
            data_error(&Location { file: path.to_path_buf(), line, key }, message)
        })?;
        let name = raw
            .name
            .as_ref()
            .map(|n| n.get_ref().trim().to_string())
            .filter(|n| !n.is_empty())
            .unwrap_or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default());
        let description = raw.description.as_ref().map(|d| d.get_ref().clone()).unwrap_or_default();

        // base scenario: relative to this file, else a shipped scenario / path
        let b = raw.base.get_ref().trim();
        let dir = path.parent().unwrap_or(Path::new("."));
        let rel = dir.join(b);
        let base_path = if rel.is_file() {
            rel
        } else if dir.join(format!("{b}.toml")).is_file() && b.contains('/') {
            dir.join(format!("{b}.toml"))
        } else {
            fescycle::paths::find_scenario(b).map_err(|e| src.err(&raw.base, "base", format!("base scenario \"{b}\": {e}")))?
        };
        let mut base = Scenario::from_file(&base_path)?;
        if let Some(s) = &raw.step {
            base.set_step(*s.get_ref()).map_err(|e| src.err(s, "step", e))?;
        }
        if let Some(s) = &raw.stop_time {
            base.set_stop_time(*s.get_ref()).map_err(|e| src.err(s, "stop_time", e))?;
        }
        if let Some(f) = &raw.metrics_from_time {
            let x = *f.get_ref();
            if !(x.is_finite() && x >= base.start_time && x < base.stop_time) {
                return Err(src.err(
                    f,
                    "metrics_from_time",
                    format!("{x} s must lie in [start_time, stop_time) = [{}, {})", base.start_time, base.stop_time),
                ));
            }
            base.metrics.from_time = x;
        }
        if base.metrics.from_time >= base.stop_time {
            return Err(data_error(
                &Location { file: path.to_path_buf(), line: 0, key: "stop_time".into() },
                format!(
                    "the base scenario's metrics start at {} s, at or after the stop time {} s (set metrics_from_time)",
                    base.metrics.from_time, base.stop_time
                ),
            ));
        }
        let names: Vec<String> = base.instances.iter().map(|i| i.name.clone()).collect();
        let known = names.join(", ");
        let check_instance = |inst: &str, at: Location| -> Result<()> {
            if !names.iter().any(|n| n == inst) {
                return Err(Error::UnknownInstance { at, instance: inst.to_string(), known: known.clone() });
            }
            Ok(())
        };

        // fixed overrides
        let mut overrides = Vec::new();
        if let Some(p) = &raw.parameters {
            for (inst, table) in &p.0 {
                let ikey = format!("parameters.{}", inst.get_ref());
                check_instance(inst.get_ref(), src.at(inst, ikey.clone()))?;
                for (var, value) in &table.0 {
                    let key = format!("{ikey}.{}", var.get_ref());
                    let v = param_value(&src, value, &key, None)?;
                    overrides.push(Setting {
                        instance: inst.get_ref().clone(),
                        variable: var.get_ref().clone(),
                        value: v,
                        at: src.at(var, key),
                    });
                }
            }
        }
        apply(&mut base, &overrides);

        let kind = match (&raw.sweep, &raw.optimize) {
            (Some(_), Some(_)) => {
                return Err(src.err_table("optimize", "optimize", "an experiment has either [sweep] or [optimize], not both"))
            }
            (None, None) => {
                return Err(data_error(
                    &Location { file: path.to_path_buf(), line: 0, key: String::new() },
                    "the experiment needs a [sweep] or an [optimize] table",
                ))
            }
            (Some(s), None) => {
                let mut spec = parse_sweep(&src, s, &check_instance)?;
                if let Some(t) = &raw.tune {
                    let tune = parse_optimize(&src, "tune", t, &base, &check_instance)?;
                    if tune.objectives.len() != 1 {
                        return Err(src.err_table("tune", "tune.objectives", "[tune] takes one objective (the best solution is kept at each point)"));
                    }
                    if let Some(v) = tune.variables.iter().find(|v| spec.parameters.iter().any(|p| p.instance == v.instance && p.variable == v.variable)) {
                        return Err(data_error(&v.at, format!("{} is both swept and tuned", v.name())));
                    }
                    spec.tune = Some(tune);
                }
                Kind::Sweep(spec)
            }
            (None, Some(o)) => {
                if raw.tune.is_some() {
                    return Err(src.err_table("tune", "tune", "[tune] belongs to a [sweep] (it tunes each point); an [optimize] experiment needs none"));
                }
                Kind::Optimize(parse_optimize(&src, "optimize", o, &base, &check_instance)?)
            }
        };
        Ok(Experiment { path: path.to_path_buf(), name, description, base, kind })
    }

    /// The base scenario with `settings` applied.
    pub fn scenario_for(&self, settings: &[Setting]) -> Scenario {
        let mut s = self.base.clone();
        apply(&mut s, settings);
        s
    }

    /// The base scenario's `[parameters]` with `settings` applied (what
    /// [`System::reparameterise`] takes), without copying the rest of the scenario.
    pub fn parameters_for(&self, settings: &[Setting]) -> Vec<ParameterDecl> {
        let mut p = self.base.parameters.clone();
        apply_to(&mut p, settings);
        p
    }

    /// Check the experiment against the models without running: build the system (which
    /// resolves every variable and unit) for each of `settings_sets`. Returns how many were
    /// built.
    pub fn validate(&self, build: &BuildOptions, settings_sets: &[Vec<Setting>]) -> Result<usize> {
        // The base alone first, so an error in the base is reported as such.
        System::build(&self.base, build)?;
        for s in settings_sets {
            System::build(&self.scenario_for(s), build)?;
        }
        Ok(settings_sets.len() + 1)
    }
}

/// Apply settings to a scenario (replacing earlier values of the same variable).
pub fn apply(s: &mut Scenario, settings: &[Setting]) {
    apply_to(&mut s.parameters, settings);
}

/// Apply settings to a parameter list (replacing earlier values of the same variable).
pub fn apply_to(parameters: &mut Vec<ParameterDecl>, settings: &[Setting]) {
    for st in settings {
        parameters.retain(|p| !(p.target.instance == st.instance && p.target.variable == st.variable));
        parameters.push(ParameterDecl {
            target: VarRef { instance: st.instance.clone(), variable: st.variable.clone(), at: st.at.clone() },
            value: st.value.clone(),
            value_at: st.at.clone(),
        });
    }
}

/// A TOML value as a parameter value; `unit` (from a `unit` key) applies to numbers.
fn param_value(src: &Source, v: &Spanned<toml::Value>, key: &str, unit: Option<&str>) -> Result<ParamValue> {
    Ok(match (v.get_ref(), unit) {
        (toml::Value::Float(x), u) => ParamValue::Real(*x, u.map(str::to_string)),
        (toml::Value::Integer(k), None) => ParamValue::Integer(*k),
        (toml::Value::Integer(k), Some(u)) => ParamValue::Real(*k as f64, Some(u.to_string())),
        (toml::Value::Boolean(b), None) => ParamValue::Boolean(*b),
        (toml::Value::String(s), u) => match parse_quantity(s) {
            Some((x, Some(su))) => {
                if let Some(u) = u.filter(|u| *u != su) {
                    return Err(src.err(v, key, format!("\"{s}\" is in '{su}' but the parameter's unit is '{u}'")));
                }
                ParamValue::Real(x, Some(su))
            }
            Some((x, None)) => ParamValue::Real(x, u.map(str::to_string)),
            None if u.is_none() => ParamValue::Text(s.clone()),
            None => return Err(src.err(v, key, format!("\"{s}\" is not a number"))),
        },
        (other, _) => {
            return Err(src.err(
                v,
                key,
                format!("a value is a number, an integer, a boolean or a string (\"10 deg\"), not a {}", other.type_str()),
            ))
        }
    })
}

fn unit_of(v: &ParamValue) -> Option<String> {
    match v {
        ParamValue::Real(_, u) => u.clone(),
        _ => None,
    }
}

fn parse_sweep(src: &Source, s: &RawSweep, check_instance: &dyn Fn(&str, Location) -> Result<()>) -> Result<SweepSpec> {
    let zip_all = match &s.combine {
        None => false,
        Some(c) => match c.get_ref().trim() {
            "grid" => false,
            "zip" => true,
            other => return Err(src.err(c, "sweep.combine", format!("unknown combine \"{other}\" (use \"grid\" or \"zip\")"))),
        },
    };
    let mut groups: Vec<String> = Vec::new();
    let mut params: Vec<SweptParameter> = Vec::new();
    if s.parameters.0.is_empty() {
        return Err(src.err_table("sweep", "sweep.parameters", "a sweep needs at least one parameter"));
    }
    for (target, range) in &s.parameters.0 {
        let key = format!("sweep.parameters.\"{}\"", target.get_ref());
        let (instance, variable) = split_target(src, target, &key)?;
        check_instance(&instance, src.at(target, key.clone()))?;
        if params.iter().any(|p| p.instance == instance && p.variable == variable) {
            return Err(src.err(target, &key, "this parameter is swept twice"));
        }
        let r = range.get_ref();
        let unit_key = r.unit.as_ref().map(|u| u.get_ref().trim().to_string());
        let mut unit = unit_key.clone();
        let values: Vec<ParamValue> = if let Some(vals) = &r.values {
            if r.from.is_some() || r.to.is_some() || r.step.is_some() || r.count.is_some() {
                return Err(src.err(range, &key, "give either values = [...] or from/to with step or count, not both"));
            }
            let mut out = Vec::new();
            for (i, v) in vals.get_ref().iter().enumerate() {
                let k = format!("{key}.values[{i}]");
                let pv = param_value(src, v, &k, unit_key.as_deref())?;
                same_unit(src, v, &k, &mut unit, unit_of(&pv), unit_key.is_some())?;
                out.push(pv);
            }
            if out.iter().any(|v| matches!(v, ParamValue::Real(_, None))) && unit.is_some() {
                return Err(src.err(vals, format!("{key}.values"), "mix of values with and without a unit"));
            }
            if out.is_empty() {
                return Err(src.err(vals, format!("{key}.values"), "values must not be empty"));
            }
            out
        } else {
            let (Some(from), Some(to)) = (&r.from, &r.to) else {
                return Err(src.err(range, &key, "give values = [...], or from and to with step or count"));
            };
            let (a, ua) = quantity(src, from, &format!("{key}.from"))?;
            same_unit(src, from, &format!("{key}.from"), &mut unit, ua, unit_key.is_some())?;
            let (b, ub) = quantity(src, to, &format!("{key}.to"))?;
            same_unit(src, to, &format!("{key}.to"), &mut unit, ub, unit_key.is_some())?;
            if !(a.is_finite() && b.is_finite()) {
                return Err(src.err(range, &key, "from and to must be finite"));
            }
            let integers = matches!(from.get_ref(), toml::Value::Integer(_))
                && matches!(to.get_ref(), toml::Value::Integer(_))
                && matches!(r.step.as_ref().map(|s| s.get_ref()), Some(toml::Value::Integer(_)))
                && unit.is_none();
            let xs: Vec<f64> = match (&r.step, &r.count) {
                (Some(_), Some(c)) => return Err(src.err(c, format!("{key}.count"), "give step or count, not both")),
                (None, None) => return Err(src.err(range, &key, "a range needs step or count")),
                (Some(st), None) => {
                    let (h, uh) = quantity(src, st, &format!("{key}.step"))?;
                    same_unit(src, st, &format!("{key}.step"), &mut unit, uh, unit_key.is_some())?;
                    if !(h.is_finite() && h != 0.0) || (b - a) * h < 0.0 {
                        return Err(src.err(st, format!("{key}.step"), format!("step {h} does not lead from {a} to {b}")));
                    }
                    let n = ((b - a) / h + 1e-9).floor();
                    if !(n < MAX_VALUES as f64) {
                        return Err(src.err(
                            st,
                            format!("{key}.step"),
                            format!(
                                "step {} from {} to {} gives {} values, more than the {MAX_VALUES} one swept parameter may take",
                                Num(h),
                                Num(a),
                                Num(b),
                                Num(n + 1.0)
                            ),
                        ));
                    }
                    (0..=n as usize).map(|i| tidy(a + i as f64 * h)).collect()
                }
                (None, Some(c)) => {
                    let n = *c.get_ref();
                    if !(1..=MAX_VALUES as i64).contains(&n) {
                        return Err(src.err(c, format!("{key}.count"), format!("count = {n} must be in [1, {MAX_VALUES}]")));
                    }
                    if n == 1 {
                        vec![a]
                    } else {
                        let n = n as usize;
                        (0..n).map(|i| if i == n - 1 { b } else { tidy(a + (b - a) * i as f64 / (n - 1) as f64) }).collect()
                    }
                }
            };
            xs.into_iter()
                .map(|x| if integers { ParamValue::Integer(x.round() as i64) } else { ParamValue::Real(x, unit.clone()) })
                .collect()
        };
        let group = if zip_all {
            0
        } else if let Some(g) = &r.group {
            match groups.iter().position(|x| x == g.get_ref()) {
                Some(i) => i,
                None => {
                    groups.push(g.get_ref().clone());
                    groups.len() - 1
                }
            }
        } else {
            groups.push(format!("\u{0}{}", params.len()));
            groups.len() - 1
        };
        if let Some(first) = params.iter().find(|p| p.group == group) {
            if first.values.len() != values.len() {
                return Err(src.err(
                    range,
                    &key,
                    format!(
                        "zipped parameters need equal lengths: {} values here, {} for {}.{}",
                        values.len(),
                        first.values.len(),
                        first.instance,
                        first.variable
                    ),
                ));
            }
        }
        params.push(SweptParameter { instance, variable, unit, values, group, at: src.at(target, key) });
    }
    let groups = if zip_all { 1 } else { groups.len() };
    let spec = SweepSpec { parameters: params, groups, tune: None };
    let n = spec.point_count();
    if n > MAX_POINTS as f64 {
        return Err(src.err_table(
            "sweep",
            "sweep",
            format!("the sweep has {} points, more than the {MAX_POINTS} a sweep may have: split it or zip parameters", Num(n)),
        ));
    }
    Ok(spec)
}

fn parse_optimize(
    src: &Source,
    table: &str,
    r: &RawOptimize,
    base: &Scenario,
    check_instance: &dyn Fn(&str, Location) -> Result<()>,
) -> Result<OptimizeSpec> {
    let pos = |s: &Spanned<i64>, key: &str, min: i64| -> Result<usize> {
        let v = *s.get_ref();
        if v < min {
            return Err(src.err(s, key, format!("{key} = {v} must be at least {min}")));
        }
        Ok(v as usize)
    };
    let generations = pos(&r.generations, &format!("{table}.generations"), 1)?;
    let seed = match &r.seed {
        Some(s) if *s.get_ref() < 0 => return Err(src.err(s, &format!("{table}.seed"), "seed must be >= 0")),
        Some(s) => *s.get_ref() as u64,
        None => 1,
    };

    // variables
    let mut variables = Vec::new();
    for (target, v) in &r.variables.0 {
        let key = format!("{table}.variables.\"{}\"", target.get_ref());
        let (instance, variable) = split_target(src, target, &key)?;
        check_instance(&instance, src.at(target, key.clone()))?;
        if variables.iter().any(|x: &OptVariable| x.instance == instance && x.variable == variable) {
            return Err(src.err(target, &key, "this variable is listed twice"));
        }
        let vr = v.get_ref();
        let unit_key = vr.unit.as_ref().map(|u| u.get_ref().trim().to_string());
        let mut unit = unit_key.clone();
        let (lower, ul) = quantity(src, &vr.from, &format!("{key}.from"))?;
        same_unit(src, &vr.from, &format!("{key}.from"), &mut unit, ul, unit_key.is_some())?;
        let (upper, uu) = quantity(src, &vr.to, &format!("{key}.to"))?;
        same_unit(src, &vr.to, &format!("{key}.to"), &mut unit, uu, unit_key.is_some())?;
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(src.err(v, &key, format!("the range [{lower}, {upper}] must be finite with from < to")));
        }
        variables.push(OptVariable {
            instance,
            variable,
            unit,
            label: vr.label.as_ref().map(|l| l.get_ref().clone()),
            lower,
            upper,
            at: src.at(target, key),
        });
    }
    if variables.is_empty() {
        return Err(src.err_table(table, format!("{table}.variables"), "at least one variable is needed"));
    }

    // objectives
    let mut objectives = Vec::new();
    for (i, ov) in r.objectives.get_ref().iter().enumerate() {
        let key = format!("{table}.objectives[{i}]");
        let (metric_v, transform, scale, name) = match ov.get_ref() {
            toml::Value::String(s) => (s.trim().to_string(), Transform::Identity, 1.0, None),
            toml::Value::Table(t) => {
                let mut metric = None;
                let mut transform = Transform::Identity;
                let mut scale = 1.0;
                let mut name = None;
                for (k, v) in t {
                    match (k.as_str(), v) {
                        ("metric", toml::Value::String(s)) => metric = Some(s.trim().to_string()),
                        ("transform", toml::Value::String(s)) => {
                            transform = match s.replace(' ', "").as_str() {
                                "x" => Transform::Identity,
                                "1/x" => Transform::Inverse,
                                "-x" => Transform::Negate,
                                other => {
                                    return Err(src.err(
                                        ov,
                                        format!("{key}.transform"),
                                        format!("unknown transform \"{other}\" (use \"x\", \"1/x\" or \"-x\")"),
                                    ))
                                }
                            }
                        }
                        ("scale", toml::Value::Float(x)) => scale = *x,
                        ("scale", toml::Value::Integer(x)) => scale = *x as f64,
                        ("name", toml::Value::String(s)) => name = Some(s.clone()),
                        ("metric" | "transform" | "scale" | "name", v) => {
                            return Err(src.err(ov, format!("{key}.{k}"), format!("invalid type: {}", v.type_str())))
                        }
                        _ => {
                            return Err(src.err(
                                ov,
                                format!("{key}.{k}"),
                                format!("unknown key: unknown field `{k}`, expected one of `metric`, `transform`, `scale`, `name`"),
                            ))
                        }
                    }
                }
                let Some(m) = metric else {
                    return Err(src.err(ov, format!("{key}.metric"), "missing field `metric`"));
                };
                (m, transform, scale, name)
            }
            other => {
                return Err(src.err(ov, &key, format!("an objective is a metric name or a table, not a {}", other.type_str())))
            }
        };
        if !(scale.is_finite() && scale > 0.0) {
            return Err(src.err(ov, format!("{key}.scale"), format!("scale = {scale} must be > 0")));
        }
        let known = metric_columns(base);
        if !known.contains(&metric_v) {
            return Err(src.err(
                ov,
                &key,
                format!("unknown metric \"{metric_v}\"; the metrics are: {}", known.join(", ")),
            ));
        }
        let name = name.unwrap_or_else(|| {
            let t = match transform {
                Transform::Identity => metric_v.clone(),
                Transform::Inverse => format!("1/{metric_v}"),
                Transform::Negate => format!("-{metric_v}"),
            };
            if scale == 1.0 {
                t
            } else {
                format!("{}*{t}", number_cell(scale))
            }
        });
        objectives.push(Objective { name, metric: metric_v, transform, scale });
    }
    if objectives.is_empty() {
        return Err(src.err(&r.objectives, format!("{table}.objectives"), "at least one objective is needed"));
    }

    // algorithm
    let population = r.population.as_ref().map(|p| pos(p, &format!("{table}.population"), 2)).transpose()?;
    let alg_name = r.algorithm.get_ref().trim().to_lowercase();
    let ga_settings = |g: Option<&RawGa>, sub: &str| -> Result<GaConfig> {
        let mut c = GaConfig::default();
        if let Some(p) = population {
            c.population = p;
        }
        if let Some(g) = g {
            if let Some(b) = &g.bits_per_variable {
                c.bits_per_variable = pos(b, &format!("{table}.{sub}.bits_per_variable"), 1)?;
            }
            if let Some(x) = &g.crossover_probability {
                c.crossover_probability = *x.get_ref();
            }
            if let Some(x) = &g.mutation_probability {
                c.mutation_probability = *x.get_ref();
            }
            if let Some(x) = &g.elitism {
                c.elitism = pos(x, &format!("{table}.{sub}.elitism"), 0)?;
            }
            if let Some(s) = &g.selection {
                c.selection = match s.get_ref().trim() {
                    "roulette" => Selection::Roulette,
                    "sus" | "stochastic-universal" => Selection::StochasticUniversal,
                    other => {
                        return Err(src.err(
                            s,
                            format!("{table}.{sub}.selection"),
                            format!("unknown selection \"{other}\" (use \"roulette\" or \"sus\")"),
                        ))
                    }
                };
            }
            if let Some(f) = &g.fitness {
                c.fitness = match f.get_ref().trim() {
                    "rank" => fes_optim::FitnessAssignment::RankInterpolated,
                    "inverse" => fes_optim::FitnessAssignment::Inverse,
                    other => {
                        return Err(src.err(
                            f,
                            format!("{table}.{sub}.fitness"),
                            format!("unknown fitness \"{other}\" (use \"rank\" or \"inverse\")"),
                        ))
                    }
                };
            }
        }
        Ok(c)
    };
    let misplaced = |name: &str, present: bool| -> Result<()> {
        if present {
            return Err(src.err_table(
                &format!("{table}.{name}"),
                format!("{table}.{name}"),
                format!("[{table}.{name}] settings do not apply to algorithm \"{alg_name}\""),
            ));
        }
        Ok(())
    };
    let algorithm = match alg_name.as_str() {
        "ga" => {
            misplaced("moga", r.moga.is_some())?;
            misplaced("nsga2", r.nsga2.is_some())?;
            OptAlgorithm::Ga(ga_settings(r.ga.as_ref(), "ga")?)
        }
        "moga" => {
            misplaced("ga", r.ga.is_some())?;
            misplaced("nsga2", r.nsga2.is_some())?;
            OptAlgorithm::Moga(ga_settings(r.moga.as_ref(), "moga")?)
        }
        "nsga2" | "nsga-ii" => {
            misplaced("ga", r.ga.is_some())?;
            misplaced("moga", r.moga.is_some())?;
            let mut c = Nsga2Config::default();
            if let Some(p) = population {
                c.population = p;
            }
            if let Some(n) = &r.nsga2 {
                if let Some(x) = &n.crossover_probability {
                    c.crossover_probability = *x.get_ref();
                }
                if let Some(x) = &n.crossover_eta {
                    c.crossover_eta = *x.get_ref();
                }
                if let Some(x) = &n.mutation_probability {
                    c.mutation_probability = Some(*x.get_ref());
                }
                if let Some(x) = &n.mutation_eta {
                    c.mutation_eta = *x.get_ref();
                }
            }
            OptAlgorithm::Nsga2(c)
        }
        other => {
            return Err(src.err(
                &r.algorithm,
                format!("{table}.algorithm"),
                format!("unknown algorithm \"{other}\" (use \"ga\", \"moga\" or \"nsga2\")"),
            ))
        }
    };
    let config = OptConfig {
        variables: variables.iter().map(|v| Variable::new(v.name(), v.lower, v.upper)).collect(),
        objectives: objectives.iter().map(|o| o.name.clone()).collect(),
        generations,
        algorithm,
        reference_point: r.reference_point.as_ref().map(|p| p.get_ref().clone()),
        reuse_evaluations: r.reuse_evaluations.as_ref().map(|b| *b.get_ref()).unwrap_or(false),
    };
    config.validate().map_err(|e| src.err_table(table, table, e))?;
    let population = match &config.algorithm {
        OptAlgorithm::Ga(g) | OptAlgorithm::Moga(g) => g.population,
        OptAlgorithm::Nsga2(n) => n.population,
    };
    let evaluations = population as f64 * generations as f64;
    if population > MAX_POPULATION || generations > MAX_GENERATIONS || evaluations > MAX_EVALUATIONS as f64 {
        return Err(src.err_table(
            table,
            table,
            format!(
                "population {population} x {generations} generations = {} evaluations: at most {MAX_POPULATION} per population, {MAX_GENERATIONS} generations and {MAX_EVALUATIONS} evaluations",
                Num(evaluations)
            ),
        ));
    }
    let choose_weights = r.choose_weights.as_ref().map(|w| w.get_ref().clone());
    if let Some(w) = &choose_weights {
        if w.len() != objectives.len() || w.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
            return Err(src.err(
                r.choose_weights.as_ref().expect("some"),
                format!("{table}.choose_weights"),
                format!("needs {} finite weights >= 0", objectives.len()),
            ));
        }
    }
    let mut constraints = Vec::new();
    if let Some(cs) = &r.constraints {
        let known = metric_columns(base);
        for (i, c) in cs.get_ref().iter().enumerate() {
            let key = format!("{table}.constraints[{i}]");
            let cr = c.get_ref();
            if !known.contains(&cr.metric) {
                return Err(src.err(c, &key, format!("unknown metric \"{}\"; the metrics are: {}", cr.metric, known.join(", "))));
            }
            let finite = |x: Option<f64>| x.is_none_or(f64::is_finite);
            if (cr.min.is_none() && cr.max.is_none()) || !finite(cr.min) || !finite(cr.max) || matches!((cr.min, cr.max), (Some(a), Some(b)) if a > b) {
                return Err(src.err(c, &key, "a constraint needs a finite min, max or both, with min <= max"));
            }
            constraints.push(Constraint { metric: cr.metric.clone(), min: cr.min, max: cr.max });
        }
    }
    Ok(OptimizeSpec { variables, objectives, config, seed, choose_weights, constraints })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Experiment> {
        let dir = fescycle::paths::scenarios_dir();
        Experiment::from_str(text, &dir.join("test-experiment.toml"))
    }

    fn sweep(text: &str) -> SweepSpec {
        match parse(text).unwrap().kind {
            Kind::Sweep(s) => s,
            _ => panic!("not a sweep"),
        }
    }

    #[test]
    fn grid_zip_and_ranges_expand() {
        let s = sweep(
            "base = \"example\"\n[sweep.parameters]\n\"bike.crank_x\" = { from = 0.6, to = 0.8, step = 0.05 }\n\"bike.crank_y\" = { from = -0.1, to = 0.1, step = 0.05 }\n",
        );
        let p = s.points();
        assert_eq!(p.len(), 25);
        assert_eq!(p[0].cells(), vec!["0.6", "-0.1"]);
        assert_eq!(p[1].cells(), vec!["0.6", "-0.05"]);
        assert_eq!(p[7].cells(), vec!["0.65", "0"]);
        assert_eq!(p[24].cells(), vec!["0.8", "0.1"]);

        let s = sweep(
            "base = \"example\"\n[sweep]\ncombine = \"zip\"\n[sweep.parameters]\n\"bike.gear_ratio\" = { from = 0.33, to = 3, count = 58 }\n\"controller.favsf\" = { from = 0.33, to = 3, count = 58 }\n",
        );
        let p = s.points();
        assert_eq!(p.len(), 58);
        assert!(p.iter().all(|p| p.cells()[0] == p.cells()[1]));
        assert_eq!(p[0].cells()[0], "0.33");
        assert_eq!(p[57].cells()[0], "3");

        // groups: a zipped pair times a list
        let s = sweep(
            "base = \"example\"\n[sweep.parameters]\n\"bike.gear_ratio\" = { values = [0.5, 1.0], group = \"r\" }\n\"controller.push_end\" = { values = [\"120 deg\", \"150 deg\", \"160 deg\"] }\n\"controller.favsf\" = { values = [0.5, 1.0], group = \"r\" }\n",
        );
        let p = s.points();
        assert_eq!(p.len(), 6);
        assert_eq!(s.parameters[1].column(), "controller.push_end [deg]");
        assert_eq!(p[0].cells(), vec!["0.5", "120", "0.5"]);
        assert_eq!(p[2].cells(), vec!["0.5", "160", "0.5"]);
        assert_eq!(p[3].cells(), vec!["1", "120", "1"]);
        assert_eq!(p[0].settings[1].value, ParamValue::Real(120.0, Some("deg".into())));

        // integer range, unit key on a range
        let s = sweep("base = \"example\"\n[sweep.parameters]\n\"controller.clutch_logic\" = { from = 0, to = 2, step = 1 }\n");
        assert_eq!(s.points()[2].settings[0].value, ParamValue::Integer(2));
        let s = sweep("base = \"example\"\n[sweep.parameters]\n\"controller.push_end\" = { from = 100, to = 150, count = 3, unit = \"deg\" }\n");
        assert_eq!(s.points()[1].settings[0].value, ParamValue::Real(125.0, Some("deg".into())));
    }

    #[test]
    fn experiment_errors_name_file_line_and_key() {
        let e = parse("base = \"example\"\n[sweep.parameters]\n\"bike.crank_x\" = { values = [0.6], sstep = 1 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("test-experiment.toml:3: key `sweep.parameters.\"bike.crank_x\".sstep`: unknown key"), "{e}");
        let e = parse("base = \"example\"\nstoptime = 3\n[sweep.parameters]\n\"bike.crank_x\" = { values = [0.6] }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("test-experiment.toml:2: key `stoptime`: unknown key"), "{e}");
        let e = parse("base = \"example\"\n[sweep.parameters]\n\"bike.gear_ratio\" = { values = [1, 2], group = \"g\" }\n\"controller.favsf\" = { values = [1], group = \"g\" }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains(":4:") && e.contains("equal lengths"), "{e}");
        let e = parse("base = \"example\"\n[sweep.parameters]\n\"bik.crank_x\" = { values = [0.6] }\n").unwrap_err().to_string();
        assert!(e.contains(":3:") && e.contains("unknown instance 'bik'"), "{e}");
        let e = parse("base = \"example\"\n[optimize]\nalgorithm = \"ga\"\ngenerations = 2\nobjectives = [\"cadence_msee\"]\n[optimize.variables]\n\"controller.favsf\" = { from = 0.1, to = 0.99 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("test-experiment.toml:5: key `optimize.objectives[0]`: unknown metric \"cadence_msee\""), "{e}");
        let e = parse("base = \"example\"\n[optimize]\nalgorithm = \"ga\"\ngenerations = 2\nobjectives = [\"cadence_mse\", \"thesis_mean_pulse_width_us\"]\n[optimize.variables]\n\"controller.favsf\" = { from = 0.1, to = 0.99 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("exactly one objective"), "{e}");
        let e = parse("base = \"example\"\n[sweep.parameters]\n\"bike.crank_x\" = { from = 0.6, to = 0.8 }\n").unwrap_err().to_string();
        assert!(e.contains("needs step or count"), "{e}");
    }

    #[test]
    fn objectives_and_transforms() {
        let x = parse("base = \"example\"\n[optimize]\nalgorithm = \"moga\"\ngenerations = 2\npopulation = 6\nobjectives = [\"thesis_percentage_error\", { metric = \"thesis_efficiency_percent\", transform = \"1/x\", scale = 100 }]\n[optimize.variables]\n\"controller.push_start\" = { from = 0, to = 60, unit = \"deg\", label = \"K8\" }\n").unwrap();
        let Kind::Optimize(o) = x.kind else { panic!() };
        assert_eq!(o.objectives[1].name, "100*1/thesis_efficiency_percent");
        assert_eq!(o.objectives[1].apply(Some(8.0)), Ok(12.5));
        assert!(o.objectives[1].apply(Some(0.0)).is_err());
        assert!(o.objectives[0].apply(None).is_err());
        assert_eq!(o.variables[0].column(), "controller.push_start [deg]");
        assert_eq!(o.variables[0].setting(10.0).value, ParamValue::Real(10.0, Some("deg".into())));
        match o.config.algorithm {
            OptAlgorithm::Moga(c) => assert_eq!(c.population, 6),
            _ => panic!(),
        }
    }
}
