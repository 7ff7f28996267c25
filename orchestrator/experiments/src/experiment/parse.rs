//! Reading an experiment file: the top level (the base scenario, its time overrides, the fixed
//! parameters) and `[sweep]` (each parameter's values, listed or a range, and its zip group);
//! `[optimize]` and `[tune]` are read by [`super::optimize_table`]. Every error names the
//! experiment file, the line and the key.

use super::optimize_table::{self, RawOptimize};
use super::types::*;
use fescycle::scenario::Scenario;
use fescycle::toml_file::{Ordered, ParameterTable, Source, TomlFile};
use fescycle::values::{quantity, Override, ParamValue, VarRef};
use fescycle::{Error, Num, Result};
use serde::Deserialize;
use std::collections::{HashMap, HashSet};
use std::path::Path;
use toml::Spanned;

pub(super) type S<T> = Spanned<T>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Raw {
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

/// An experiment file: syntax, keys, ranges and objective names are checked on reading; model
/// variables and units by [`Experiment::validate`].
impl TomlFile for Experiment {
    type Raw = Raw;
    const READ: &'static str = "read the experiment file";

    /// The experiment a file describes: its base scenario with the fixed parameters applied, and
    /// what it does.
    fn build(src: &Source, raw: Raw) -> Result<Experiment> {
        let path = src.file;
        let name = raw
            .name
            .as_ref()
            .map(|n| n.get_ref().trim().to_string())
            .filter(|n| !n.is_empty())
            .unwrap_or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default());
        let description = raw.description.as_ref().map(|d| d.get_ref().clone()).unwrap_or_default();
        let mut base = base(src, &raw)?;
        let fixed = fixed_parameters(src, &base, raw.parameters.as_ref())?;
        base.apply(&fixed);
        let kind = kind(src, &raw, &base)?;
        Ok(Experiment { path: path.to_path_buf(), name, description, base, kind })
    }
}


/// `base` (relative to this file, else a shipped scenario or a path) with `step`, `stop_time`
/// and `metrics_from_time` applied.
fn base(src: &Source, raw: &Raw) -> Result<Scenario> {
    let b = raw.base.get_ref().trim();
    let dir = src.file.parent().unwrap_or(Path::new("."));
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
        return Err(src.err_file(
            "stop_time",
            format!(
                "the base scenario's metrics start at {} s, at or after the stop time {} s (set metrics_from_time)",
                base.metrics.from_time, base.stop_time
            ),
        ));
    }
    Ok(base)
}

/// `[parameters.<instance>]`: fixed overrides of the base scenario, as in a scenario file.
fn fixed_parameters(src: &Source, base: &Scenario, raw: Option<&Ordered<S<String>, ParameterTable>>) -> Result<Vec<Override>> {
    let mut out = Vec::new();
    for (inst, table) in raw.iter().flat_map(|p| &p.0) {
        let ikey = format!("parameters.{}", inst.get_ref());
        base.check_instance(inst.get_ref(), &src.at(inst, &ikey))?;
        for (var, value) in &table.0 {
            let key = format!("{ikey}.{}", var.get_ref());
            let v = ParamValue::from_toml(value.get_ref(), None).map_err(|m| src.err(value, &key, m))?;
            let target = VarRef { instance: inst.get_ref().clone(), variable: var.get_ref().clone(), at: src.at(var, &key) };
            out.push(Override { target, value: v, at: src.at(value, key) });
        }
    }
    Ok(out)
}

/// A `[sweep]` (with an optional `[tune]`) or an `[optimize]`.
fn kind(src: &Source, raw: &Raw, base: &Scenario) -> Result<Kind> {
    match (&raw.sweep, &raw.optimize) {
        (Some(_), Some(_)) => Err(src.err_table("optimize", "optimize", "an experiment has either [sweep] or [optimize], not both")),
        (None, None) => Err(src.err_file("", "the experiment needs a [sweep] or an [optimize] table")),
        (Some(s), None) => {
            let mut spec = sweep(src, s, base)?;
            if let Some(t) = &raw.tune {
                spec.tune = Some(tune(src, t, base, &spec)?);
            }
            Ok(Kind::Sweep(spec))
        }
        (None, Some(o)) => {
            if raw.tune.is_some() {
                return Err(src.err_table("tune", "tune", "[tune] belongs to a [sweep] (it tunes each point); an [optimize] experiment needs none"));
            }
            Ok(Kind::Optimize(optimize_table::optimize(src, "optimize", o, base)?))
        }
    }
}

/// `[tune]`: an optimisation of one objective over variables the sweep does not sweep.
fn tune(src: &Source, raw: &RawOptimize, base: &Scenario, sweep: &SweepSpec) -> Result<OptimizeSpec> {
    let tune = optimize_table::optimize(src, "tune", raw, base)?;
    if tune.objectives.len() != 1 {
        return Err(src.err_table("tune", "tune.objectives", "[tune] takes one objective (the best solution is kept at each point)"));
    }
    if let Some(v) = tune.variables.iter().find(|v| sweep.parameters.iter().any(|p| p.instance == v.instance && p.variable == v.variable)) {
        return Err(Error::Invalid { at: v.at.clone(), message: format!("{} is both swept and tuned", v.name()) });
    }
    Ok(tune)
}

/// `[sweep]`: the parameters, their values and zip groups, at most [`MAX_POINTS`] points.
fn sweep(src: &Source, s: &RawSweep, base: &Scenario) -> Result<SweepSpec> {
    let zip_all = match &s.combine {
        None => false,
        Some(c) => match c.get_ref().trim() {
            "grid" => false,
            "zip" => true,
            other => return Err(src.err(c, "sweep.combine", format!("unknown combine \"{other}\" (use \"grid\" or \"zip\")"))),
        },
    };
    if s.parameters.0.is_empty() {
        return Err(src.err_table("sweep", "sweep.parameters", "a sweep needs at least one parameter"));
    }
    // names, groups and each group's first parameter by hash: linear in the parameters
    let mut groups: HashMap<String, usize> = HashMap::new();
    let mut first_of: HashMap<usize, usize> = HashMap::new();
    let mut swept = HashSet::new();
    let mut params: Vec<SweptParameter> = Vec::new();
    for (target, range) in &s.parameters.0 {
        let key = format!("sweep.parameters.\"{}\"", target.get_ref());
        let r = base.var_ref(target.get_ref(), src.at(target, &key))?;
        if !swept.insert((r.instance.clone(), r.variable.clone())) {
            return Err(src.err(target, &key, "this parameter is swept twice"));
        }
        let (unit, values) = swept_values(src, range, &key)?;
        let group = if zip_all { 0 } else { group(&mut groups, range.get_ref().group.as_ref(), params.len()) };
        let first = *first_of.entry(group).or_insert(params.len());
        if let Some(first) = params.get(first).filter(|p| p.values.len() != values.len()) {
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
        params.push(SweptParameter { instance: r.instance, variable: r.variable, unit, values, group, at: r.at });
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

/// The zip group of the parameter numbered `index`: its `group`'s (a new one the first time
/// the name is seen), else a group of its own.
fn group(groups: &mut HashMap<String, usize>, name: Option<&S<String>>, index: usize) -> usize {
    let name = name.map(|g| g.get_ref().clone()).unwrap_or_else(|| format!("\u{0}{index}"));
    let next = groups.len();
    *groups.entry(name).or_insert(next)
}

/// A swept parameter's unit and values: `values = [...]`, or a range `from`/`to` with `step`
/// or `count`.
fn swept_values(src: &Source, range: &S<RawRange>, key: &str) -> Result<(Option<String>, Vec<ParamValue>)> {
    let r = range.get_ref();
    let mut unit = Unit::new(r.unit.as_ref());
    let values = match &r.values {
        Some(_) if r.from.is_some() || r.to.is_some() || r.step.is_some() || r.count.is_some() => {
            return Err(src.err(range, key, "give either values = [...] or from/to with step or count, not both"))
        }
        Some(vals) => listed(src, vals, key, &mut unit)?,
        None => ranged(src, range, key, &mut unit)?,
    };
    Ok((unit.unit, values))
}

/// `values = [...]`: as written (numbers written with a unit carry it to the column).
fn listed(src: &Source, vals: &S<Vec<S<toml::Value>>>, key: &str, unit: &mut Unit) -> Result<Vec<ParamValue>> {
    let mut out = Vec::new();
    for (i, v) in vals.get_ref().iter().enumerate() {
        let k = format!("{key}.values[{i}]");
        let pv = ParamValue::from_toml(v.get_ref(), unit.key.as_deref())
            .map_err(|m| src.err(v, &k, m))?
            .as_number();
        unit.merge(src, v, &k, pv.unit())?;
        out.push(pv);
    }
    if out.iter().any(|v| matches!(v, ParamValue::Real(_, None))) && unit.unit.is_some() {
        return Err(src.err(vals, format!("{key}.values"), "mix of values with and without a unit"));
    }
    if out.is_empty() {
        return Err(src.err(vals, format!("{key}.values"), "values must not be empty"));
    }
    Ok(out)
}

/// `from`/`to` with `step` (up to `to` inclusive) or `count` (both ends included); integers
/// when from, to and step are integers without a unit.
fn ranged(src: &Source, range: &S<RawRange>, key: &str, unit: &mut Unit) -> Result<Vec<ParamValue>> {
    let r = range.get_ref();
    let (Some(from), Some(to)) = (&r.from, &r.to) else {
        return Err(src.err(range, key, "give values = [...], or from and to with step or count"));
    };
    let a = unit.number(src, from, &format!("{key}.from"))?;
    let b = unit.number(src, to, &format!("{key}.to"))?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(src.err(range, key, "from and to must be finite"));
    }
    let xs: Vec<f64> = match (&r.step, &r.count) {
        (Some(_), Some(c)) => return Err(src.err(c, format!("{key}.count"), "give step or count, not both")),
        (None, None) => return Err(src.err(range, key, "a range needs step or count")),
        (Some(st), None) => {
            let h = unit.number(src, st, &format!("{key}.step"))?;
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
    let integer = |v: &Option<S<toml::Value>>| matches!(v.as_ref().map(|s| s.get_ref()), Some(toml::Value::Integer(_)));
    let integers = integer(&r.from) && integer(&r.to) && integer(&r.step) && unit.unit.is_none();
    Ok(xs.into_iter().map(|x| if integers { ParamValue::Integer(x.round() as i64) } else { ParamValue::Real(x, unit.unit.clone()) }).collect())
}

/// Round a generated range value to 12 significant digits, so 0.1 + 2 * 0.05 reads 0.2.
fn tidy(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// The one unit of a parameter's values (a swept parameter's, an optimisation variable's
/// bounds): its `unit` key, else the unit written with its first value; every other value
/// written with a unit must agree.
pub(super) struct Unit {
    /// The `unit` key (values written without a unit are in it).
    pub key: Option<String>,
    pub unit: Option<String>,
}

impl Unit {
    pub fn new(key: Option<&S<String>>) -> Unit {
        let key = key.map(|u| u.get_ref().trim().to_string());
        Unit { unit: key.clone(), key }
    }

    /// A value written at `at` (as `key`) with unit `u`, or none.
    pub fn merge<T>(&mut self, src: &Source, at: &S<T>, key: &str, u: Option<&str>) -> Result<()> {
        match (self.unit.as_deref(), u) {
            (_, None) if self.key.is_some() => Ok(()),
            (None, None) => Ok(()),
            (None, Some(u)) => {
                self.unit = Some(u.to_string());
                Ok(())
            }
            (Some(a), Some(b)) if a == b => Ok(()),
            (Some(a), b) => Err(src.err(
                at,
                key,
                format!("all values of one parameter must be in one unit: '{}' here, '{a}' elsewhere", b.unwrap_or("no unit")),
            )),
        }
    }

    /// A bound or step: a TOML number or `"<number> <unit>"`, its unit merged.
    pub fn number(&mut self, src: &Source, v: &S<toml::Value>, key: &str) -> Result<f64> {
        let (x, u) = quantity(v.get_ref()).map_err(|m| src.err(v, key, m))?;
        self.merge(src, v, key, u.as_deref())?;
        Ok(x)
    }
}

#[cfg(test)]
mod tests;
