//! Reading a scenario file: the raw TOML shape of each section, and one function per section
//! turning it into the [`Scenario`]'s parts, checking what can be checked without the models
//! (syntax, unknown keys, types, ranges, instance names). Every error names the file, the line
//! and the key.

use super::types::*;
use crate::error::{Error, Location, Result};
use crate::toml_file::{Ordered, ParameterTable, Source, TomlFile};
use crate::values::{self, whole_multiple, Override, ParamValue, VarRef};
use crate::Num;
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

type S<T> = Spanned<T>;

/// `[parameters.<instance>]` and a parameter file: variable name -> value.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Raw {
    name: Option<S<String>>,
    description: Option<S<String>>,
    simulation: S<RawSimulation>,
    instances: S<Ordered<S<String>, S<String>>>,
    parameters: Option<Ordered<S<String>, ParameterTable>>,
    parameter_files: Option<S<Ordered<S<String>, S<toml::Value>>>>,
    #[serde(default)]
    connections: Vec<S<RawConnection>>,
    #[serde(default)]
    inputs: Vec<S<RawInput>>,
    record: Option<S<RawRecord>>,
    metrics: Option<S<RawMetrics>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSimulation {
    start_time: Option<S<f64>>,
    stop_time: S<f64>,
    step: Option<S<f64>>,
    algorithm: Option<S<String>>,
    order: Option<S<Vec<S<String>>>>,
    initialization: Option<S<String>>,
    time_grid: Option<S<String>>,
    isolation: Option<S<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConnection {
    from: S<String>,
    to: S<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInput {
    file: S<String>,
    x: Option<S<String>>,
    x_column: Option<S<String>>,
    period: Option<S<f64>>,
    interpolation: Option<S<String>>,
    columns: S<Ordered<S<String>, S<String>>>,
    units: Option<S<Ordered<S<String>, S<String>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRecord {
    variables: S<Vec<S<String>>>,
    interval: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMetrics {
    from_time: Option<S<f64>>,
}

/// Every key a scenario file accepts, dotted from the top (`simulation.step`,
/// `inputs.columns`), read from the parser's own shapes ([`crate::toml_file::keys`]).
pub fn keys() -> Vec<String> {
    crate::toml_file::keys::<Raw>()
}

impl TomlFile for Scenario {
    type Raw = Raw;
    const READ: &'static str = "read the scenario file";

    /// The scenario a file's sections describe, section by section.
    fn build(src: &Source, raw: Raw) -> Result<Scenario> {
        let mut s = simulation(src, name(src, &raw)?, &raw.simulation)?;
        s.description = raw.description.as_ref().map(|d| d.get_ref().clone()).unwrap_or_default();
        s.instances = instances(src, &raw.instances)?;
        s.order = order(src, &s, raw.simulation.get_ref().order.as_ref())?;
        if let Some(i) = &raw.simulation.get_ref().isolation {
            s.isolation = isolation(src, &s, i)?;
        }
        s.parameters = parameters(src, &s, raw.parameters.as_ref())?;
        if let Some(files) = &raw.parameter_files {
            let written = std::mem::take(&mut s.parameters);
            s.parameters = parameter_files(src, &s, files, written)?;
        }
        s.connections = connections(src, &s, &raw.connections)?;
        s.inputs = inputs(src, &s, &raw.inputs)?;
        if let Some(r) = &raw.record {
            s.record = record(src, &s, r.get_ref())?;
        }
        if let Some(m) = &raw.metrics {
            s.metrics = metrics(src, &s, m.get_ref())?;
        }
        Ok(s)
    }
}


/// `name`: not empty; default the file name.
fn name(src: &Source, raw: &Raw) -> Result<String> {
    match &raw.name {
        Some(n) if !n.get_ref().trim().is_empty() => Ok(n.get_ref().trim().to_string()),
        Some(n) => Err(src.err(n, "name", "the name must not be empty")),
        None => Ok(src.file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scenario".into())),
    }
}

/// `[simulation]` but `order`: the times (a whole number of steps), the algorithm, the
/// initialisation and the time grid, in a scenario with nothing else yet.
fn simulation(src: &Source, name: String, raw: &S<RawSimulation>) -> Result<Scenario> {
    let sim = raw.get_ref();
    let start = sim.start_time.as_ref().map_or(0.0, |s| *s.get_ref());
    let step = sim.step.as_ref().map_or(DEFAULT_STEP, |s| *s.get_ref());
    let mut s = Scenario::new(src.file, name, start, *sim.stop_time.get_ref(), step).map_err(|e| {
        // blame the key at fault where it was written; a step left at its default, the stop time
        let written = match e.key {
            "start_time" => sim.start_time.as_ref(),
            "step" => sim.step.as_ref(),
            _ => None,
        };
        match written {
            Some(w) => src.err(w, format!("simulation.{}", e.key), e.message),
            None => src.err(&sim.stop_time, "simulation.stop_time", e.message),
        }
    })?;
    if let Some(a) = &sim.algorithm {
        let options = [(&["gauss-seidel", "gaussseidel", "sequential"][..], Algorithm::GaussSeidel), (&["jacobi", "parallel"], Algorithm::Jacobi)];
        s.algorithm = choice(src, a, "simulation.algorithm", "algorithm", &options)?;
    }
    if let Some(i) = &sim.initialization {
        let options = [(&["exchange"][..], Initialization::Exchange), (&["zero-inputs"], Initialization::ZeroInputs)];
        s.initialization = choice(src, i, "simulation.initialization", "initialization", &options)?;
    }
    if let Some(g) = &sim.time_grid {
        let options = [(&["step-count"][..], TimeGrid::StepCount), (&["nanoseconds"], TimeGrid::Nanoseconds)];
        s.time_grid = choice(src, g, "simulation.time_grid", "time_grid", &options)?;
        if s.time_grid == TimeGrid::Nanoseconds && !(whole_nanoseconds(s.step) && whole_nanoseconds(s.start_time)) {
            return Err(src.err(
                g,
                "simulation.time_grid",
                format!(
                    "a nanosecond time grid needs a step and a start time in whole nanoseconds, not {} s and {} s",
                    Num(s.step),
                    Num(s.start_time)
                ),
            ));
        }
    }
    Ok(s)
}

/// Which of `options` (each a value's names, the first the one to write) `s` names: case,
/// spaces and `_` versus `-` are not told apart.
fn choice<T: Copy>(src: &Source, s: &S<String>, key: &str, what: &str, options: &[(&[&str], T)]) -> Result<T> {
    let text = s.get_ref().trim().to_ascii_lowercase().replace(['_', ' '], "-");
    if let Some((_, v)) = options.iter().find(|(names, _)| names.contains(&text.as_str())) {
        return Ok(*v);
    }
    let names: Vec<String> = options.iter().map(|(n, _)| format!("\"{}\"", n[0])).collect();
    let (last, rest) = names.split_last().expect("options");
    let hint = if rest.is_empty() { last.clone() } else { format!("{} or {last}", rest.join(", ")) };
    Err(src.err(s, key, format!("unknown {what} \"{text}\" (use {hint})")))
}

/// `[instances]`: name = FMU file, at least one.
fn instances(src: &Source, raw: &S<Ordered<S<String>, S<String>>>) -> Result<Vec<InstanceDecl>> {
    if raw.get_ref().0.len() > MAX_INSTANCES {
        return Err(src.err(raw, "instances", too_many_instances(raw.get_ref().0.len())));
    }
    let mut instances = Vec::new();
    for (k, v) in &raw.get_ref().0 {
        let name = k.get_ref().clone();
        let key = format!("instances.{name}");
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return Err(src.err(k, key, "instance names are letters, digits, '_' and '-' (no dots)"));
        }
        if v.get_ref().trim().is_empty() {
            return Err(src.err(v, key, "the FMU file name is empty"));
        }
        instances.push(InstanceDecl { name, fmu: v.get_ref().trim().to_string(), at: src.at(k, key) });
    }
    if instances.is_empty() {
        return Err(src.err(raw, "instances", "the scenario has no instances"));
    }
    Ok(instances)
}

/// `[simulation] order`: every instance once; default the order of `[instances]`.
fn order(src: &Source, s: &Scenario, raw: Option<&S<Vec<S<String>>>>) -> Result<Vec<usize>> {
    let Some(o) = raw else {
        return Ok((0..s.instances.len()).collect());
    };
    let mut order = Vec::new();
    for (i, name) in o.get_ref().iter().enumerate() {
        let at = src.at(name, format!("simulation.order[{i}]"));
        s.check_instance(name.get_ref(), &at)?;
        let ix = s.instance_index(name.get_ref()).expect("checked");
        if order.contains(&ix) {
            return Err(Error::Invalid { at, message: format!("'{}' is listed twice in order", name.get_ref()) });
        }
        order.push(ix);
    }
    let missing: Vec<&str> = (0..s.instances.len()).filter(|i| !order.contains(i)).map(|i| s.instances[i].name.as_str()).collect();
    if !missing.is_empty() {
        return Err(src.err(o, "simulation.order", format!("order must list every instance once; missing: {}", missing.join(", "))));
    }
    Ok(order)
}

/// `[simulation] isolation`: "none", "process" (every instance) or a list of the instances
/// to run in a worker process of their own.
fn isolation(src: &Source, s: &Scenario, raw: &S<toml::Value>) -> Result<Isolation> {
    let key = "simulation.isolation";
    match raw.get_ref() {
        toml::Value::String(t) => match t.trim().to_ascii_lowercase().as_str() {
            "none" => Ok(Isolation::None),
            "process" => Ok(Isolation::Process),
            _ => Err(src.err(raw, key, format!("unknown isolation \"{}\" (use \"none\", \"process\" or a list of instance names)", short(t)))),
        },
        toml::Value::Array(a) => {
            let mut out = Vec::with_capacity(a.len());
            for (k, v) in a.iter().enumerate() {
                let at = src.at(raw, format!("{key}[{k}]"));
                let name = v.as_str().ok_or_else(|| Error::Invalid { at: at.clone(), message: "an instance name is a string".into() })?;
                s.check_instance(name, &at)?;
                out.push(s.instance_index(name).expect("checked"));
            }
            Ok(Isolation::Instances(out))
        }
        _ => Err(src.err(raw, key, "isolation is \"none\", \"process\" or a list of instance names")),
    }
}

/// `t` cut to 60 characters ("..." after), for messages.
fn short(t: &str) -> String {
    match t.char_indices().nth(60) {
        Some((i, _)) => format!("{}...", &t[..i]),
        None => t.to_string(),
    }
}

/// `[parameters.<instance>]`: the instances checked, the values as written.
fn parameters(src: &Source, s: &Scenario, raw: Option<&Ordered<S<String>, ParameterTable>>) -> Result<Vec<Override>> {
    let mut out = Vec::new();
    for (inst, table) in raw.iter().flat_map(|p| &p.0) {
        let ikey = format!("parameters.{}", inst.get_ref());
        s.check_instance(inst.get_ref(), &src.at(inst, &ikey))?;
        out.extend(overrides(src, inst.get_ref(), table, &format!("{ikey}."), "")?);
    }
    Ok(out)
}

/// A table of `variable = value` of `instance` as overrides, keyed `<prefix><variable>`; a
/// value's error starts with `explain`.
fn overrides(src: &Source, instance: &str, table: &ParameterTable, prefix: &str, explain: &str) -> Result<Vec<Override>> {
    let mut out = Vec::new();
    for (var, value) in &table.0 {
        let key = format!("{prefix}{}", var.get_ref());
        let v = ParamValue::from_toml(value.get_ref(), None).map_err(|m| src.err(value, &key, format!("{explain}{m}")))?;
        out.push(Override {
            target: VarRef { instance: instance.to_string(), variable: var.get_ref().clone(), at: src.at(var, &key) },
            value: v,
            at: src.at(value, key),
        });
    }
    Ok(out)
}

/// `[parameter_files]`: instance = a file (or a list of files) of `name = value` parameters,
/// later files replacing earlier ones; `[parameters]` (`written`) replaces them all.
fn parameter_files(src: &Source, s: &Scenario, raw: &S<Ordered<S<String>, S<toml::Value>>>, written: Vec<Override>) -> Result<Vec<Override>> {
    let mut from_files = Vec::new();
    for (inst, files) in &raw.get_ref().0 {
        let key = format!("parameter_files.{}", inst.get_ref());
        s.check_instance(inst.get_ref(), &src.at(inst, &key))?;
        let names: Vec<&str> = match files.get_ref() {
            toml::Value::String(f) => vec![f.as_str()],
            toml::Value::Array(a) if a.iter().all(|v| v.is_str()) => a.iter().filter_map(|v| v.as_str()).collect(),
            _ => return Err(src.err(files, key, "a parameter file is a file name or a list of file names")),
        };
        for name in names {
            values::apply(&mut from_files, parameter_file(src.file, name, inst.get_ref(), &src.at(files, &key))?);
        }
    }
    values::apply(&mut from_files, written);
    Ok(from_files)
}

/// Read a `[parameter_files]` file: a flat TOML table `name = value` of parameters of
/// `instance` (values as in `[parameters]`). `file` is relative to the scenario file `scenario`;
/// errors name the parameter file, its line and key (or, when it cannot be read, the scenario's
/// `parameter_files` entry `at`).
fn parameter_file(scenario: &Path, file: &str, instance: &str, at: &Location) -> Result<Vec<Override>> {
    let p = Path::new(file);
    let path = match scenario.parent() {
        Some(dir) if p.is_relative() && !dir.as_os_str().is_empty() => dir.join(p),
        _ => p.to_path_buf(),
    };
    let text = std::fs::read_to_string(&path).map_err(|e| Error::Invalid {
        at: at.clone(),
        message: format!("cannot read the parameter file {}: {e}", path.display()),
    })?;
    let src = Source::new(&path, &text);
    let table: ParameterTable = src.parse()?;
    let explain = format!("a parameter file holds `name = value` lines for instance '{instance}'; ");
    overrides(&src, instance, &table, "", &explain)
}

/// `instance.variable` written as `key`, of one of the scenario's instances.
fn var_ref(src: &Source, s: &Scenario, text: &S<String>, key: &str) -> Result<VarRef> {
    s.var_ref(text.get_ref(), src.at(text, key))
}

/// `[[connections]]`.
fn connections(src: &Source, s: &Scenario, raw: &[S<RawConnection>]) -> Result<Vec<ConnectionDecl>> {
    let mut out = Vec::new();
    for (i, c) in raw.iter().enumerate() {
        let from = var_ref(src, s, &c.get_ref().from, &format!("connections[{i}].from"))?;
        let to = var_ref(src, s, &c.get_ref().to, &format!("connections[{i}].to"))?;
        out.push(ConnectionDecl { from, to, at: src.at(c, format!("connections[{i}]")) });
    }
    Ok(out)
}

/// `[[inputs]]`: CSV tables driving inputs (the files are read when the system is built).
fn inputs(src: &Source, s: &Scenario, raw: &[S<RawInput>]) -> Result<Vec<InputDecl>> {
    let base = src.file.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for (i, t) in raw.iter().enumerate() {
        let r = t.get_ref();
        let key = |k: &str| format!("inputs[{i}].{k}");
        let x = match &r.x {
            Some(x) if x.get_ref().trim() != "time" => Some(var_ref(src, s, x, &key("x"))?),
            _ => None,
        };
        let x_column = match &r.x_column {
            Some(c) => c.get_ref().clone(),
            None => x.as_ref().map(|v| v.variable.clone()).unwrap_or_else(|| "time".into()),
        };
        let period = r.period.as_ref().map(|p| positive_finite(src, p, &key("period"), "period")).transpose()?;
        let interpolation = match &r.interpolation {
            None => Interpolation::Linear,
            Some(m) => {
                let options = [(&["linear"][..], Interpolation::Linear), (&["hold", "previous", "zoh"], Interpolation::Hold)];
                choice(src, m, &key("interpolation"), "interpolation", &options)?
            }
        };
        let units: Vec<(String, String, Location)> = r
            .units
            .iter()
            .flat_map(|u| u.get_ref().0.iter())
            .map(|(c, u)| (c.get_ref().clone(), u.get_ref().clone(), src.at(c, key(&format!("units.{}", c.get_ref())))))
            .collect();
        let mut columns = Vec::new();
        let unit_of: std::collections::HashMap<&str, &str> = units.iter().map(|u| (u.0.as_str(), u.1.as_str())).collect();
        for (col, target) in &r.columns.get_ref().0 {
            let v = var_ref(src, s, target, &key(&format!("columns.{}", col.get_ref())))?;
            let unit = unit_of.get(col.get_ref().as_str()).map(|u| u.to_string());
            columns.push((col.get_ref().clone(), v, unit));
        }
        let named: std::collections::HashSet<&str> = columns.iter().map(|x| x.0.as_str()).collect();
        if let Some((c, _, at)) = units.iter().find(|(c, ..)| !named.contains(c.as_str())) {
            return Err(Error::Invalid { at: at.clone(), message: format!("column '{c}' has a unit but is not in columns") });
        }
        if columns.is_empty() {
            return Err(src.err(&r.columns, key("columns"), "an input table needs at least one column"));
        }
        let file = base.join(r.file.get_ref().trim());
        out.push(InputDecl { file, x, x_column, period, interpolation, columns, at: src.at(&r.file, key("file")) });
    }
    Ok(out)
}

/// `[record]`: the variables (each once) and the interval, a whole number of steps.
fn record(src: &Source, s: &Scenario, r: &RawRecord) -> Result<RecordDecl> {
    let mut record = RecordDecl { variables: Vec::new(), every: 1 };
    let mut seen = std::collections::HashSet::new();
    for (i, name) in r.variables.get_ref().iter().enumerate() {
        let key = format!("record.variables[{i}]");
        let v = var_ref(src, s, name, &key)?;
        if !seen.insert((v.instance.clone(), v.variable.clone())) {
            return Err(src.err(name, key, format!("{v} is recorded twice")));
        }
        record.variables.push(v);
    }
    if let Some(iv) = &r.interval {
        let x = positive_finite(src, iv, "record.interval", "interval")?;
        record.every = whole_multiple(x, s.step).ok_or_else(|| {
            src.err(iv, "record.interval", format!("interval {} s is not a multiple of the step {} s", Num(x), Num(s.step)))
        })?;
    }
    Ok(record)
}

/// `[metrics]`: `from_time` within the run.
fn metrics(src: &Source, s: &Scenario, m: &RawMetrics) -> Result<MetricsDecl> {
    let Some(f) = &m.from_time else {
        return Ok(MetricsDecl { from_time: s.start_time });
    };
    let x = *f.get_ref();
    if !x.is_finite() || x < s.start_time || x >= s.stop_time {
        return Err(src.err(
            f,
            "metrics.from_time",
            format!("from_time {} s must lie in [start_time, stop_time) = [{}, {})", Num(x), Num(s.start_time), Num(s.stop_time)),
        ));
    }
    Ok(MetricsDecl { from_time: x })
}

fn positive_finite(src: &Source, s: &S<f64>, key: &str, what: &str) -> Result<f64> {
    let x = *s.get_ref();
    if !(x.is_finite() && x > 0.0) {
        return Err(src.err(s, key, format!("{what} must be a finite number > 0, not {}", Num(x))));
    }
    Ok(x)
}

#[cfg(test)]
mod tests;
