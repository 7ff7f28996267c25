//! Scenario files (TOML): what to simulate, written by hand.
//!
//! ```toml
//! name = "ch4.5.2 cadence control with the flywheel"
//! description = "optional free text"
//!
//! [simulation]
//! start_time = 0.0                 # s, default 0
//! stop_time = 10.0                 # s, required
//! step = 0.005                     # s, communication step, default 0.005 (200 Hz)
//! algorithm = "gauss-seidel"       # or "jacobi"; default gauss-seidel
//! order = ["controller", "muscle_right", "muscle_left", "bike"]   # default: [instances] order
//! initialization = "exchange"      # default: initial values exchanged in Initialization
//!                                  # Mode until consistent; "zero-inputs": none (connected
//!                                  # inputs 0 in the first step, as FMPy's simulate_ssp)
//! time_grid = "step-count"         # default: t_k = start + k step; "nanoseconds": integer
//!                                  # nanoseconds, libcosim's clock
//!
//! [instances]                      # name = FMU file
//! bike = "fes_bike.fmu"
//!
//! [parameters.bike]                # numbers, integers, booleans, strings,
//! gear_ratio = 0.83                # or "<number> <unit>" in the variable's unit or one of
//! initial_crank_angle = "110 deg"  # its display units ("10 deg", "35 rpm"); an
//!                                  # enumeration by item name ("grow") or value; also start
//!                                  # values of states (initial="exact")
//!
//! [[connections]]
//! from = "controller.right_pulse_width"
//! to = "muscle_right.pulse_width"
//!
//! [[inputs]]                       # a CSV table driving inputs
//! file = "knee_reference.csv"      # relative to the scenario file
//! x = "time"                       # what the table is indexed by: "time" (default) or an
//!                                  # "instance.variable" (e.g. "bike.crank_angle")
//! x_column = "time"                # the CSV column of x (default "time", or the variable's name)
//! period = 6.283185307179586       # optional: x is taken modulo period
//! interpolation = "linear"         # or "hold" (previous row); a repeated x writes a step;
//!                                  # Integer, Boolean, String and discrete Real inputs are
//!                                  # always held; String columns are read as text
//! columns = { right_knee = "controller.right_knee_reference" }
//! units = { right_knee = "deg" }   # optional: the columns' units (default the target's unit)
//!
//! [record]
//! variables = ["bike.crank_speed", "controller.right_pulse_width"]
//! interval = 0.005                 # s, a multiple of step; default every step
//!
//! [metrics]
//! from_time = 2.0                  # s: metrics are computed from this time on
//!
//! [parameter_files]                # instance = a TOML file (or a list of them) of flat
//! muscle_right = "force_drop_params.toml"  # `name = value` parameters, relative to the
//!                                  # scenario file (e.g. `fescycle fit force-drop` output);
//!                                  # [parameters.<instance>] entries override them
//! ```
//!
//! Parsing checks everything that does not need the FMUs (syntax, unknown keys, types, ranges,
//! instance names). Variables, units and connection types are checked against the
//! modelDescriptions when the system is built ([`crate::system::System::build`]). Every error
//! names the file, the line and the key.

use crate::error::{Error, Location, Result};
use crate::Num;
use serde::de::{Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// Default communication step: 5 ms, the thesis's 200 Hz.
pub const DEFAULT_STEP: f64 = 0.005;
/// The shortest communication step: 1 us (the results file writes time to the nanosecond,
/// and no model here needs a finer exchange).
pub const MIN_STEP: f64 = 1e-6;
/// The most communication steps one run may take (a 20 minute session at 1 ms is 1.2e6).
pub const MAX_STEPS: f64 = 1e9;

/// Master algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Sequential: each instance steps with the outputs its predecessors in `order` produced
    /// in this same step.
    GaussSeidel,
    /// Parallel in principle: every instance steps with the outputs of the previous step.
    Jacobi,
}

/// How the connected system is initialised (`[simulation] initialization`; see
/// [`crate::system::System::initialize`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Initialization {
    /// In Initialization Mode, outputs are read and fed to the connected inputs in dependency
    /// order (from the modelDescriptions' InitialUnknowns), repeated until nothing changes;
    /// the first step starts from consistent values.
    #[default]
    Exchange,
    /// No exchange: every instance is initialised with its inputs at their start values, and
    /// every connected input is 0 (false, "") in the first step; what FMPy's `simulate_ssp`
    /// does, for comparisons with it.
    ZeroInputs,
}

/// How the communication points are computed (`[simulation] time_grid`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimeGrid {
    /// `t_k = start + k h` in floating point, every step of exactly `h`.
    #[default]
    StepCount,
    /// Time kept in integer nanoseconds, as libcosim keeps it: `t_k = (start_ns + k h_ns) /
    /// 1e9` and each step `t_{k+1} - t_k` (which differs from `h` in the last bit).
    Nanoseconds,
}

/// Whether a time is a whole number of nanoseconds, up to the rounding of its decimal value
/// (0.005 s is 5000000.000000001 ns in binary): what [`TimeGrid::Nanoseconds`] needs.
pub fn whole_nanoseconds(x: f64) -> bool {
    (x * 1e9 - (x * 1e9).round()).abs() <= 1e-3
}

/// `instance.variable` as written, with where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct VarRef {
    pub instance: String,
    pub variable: String,
    pub at: Location,
}

impl std::fmt::Display for VarRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.instance, self.variable)
    }
}

/// One entry of `[instances]`.
#[derive(Clone, Debug)]
pub struct InstanceDecl {
    pub name: String,
    /// The FMU file as written (resolved by [`crate::paths::resolve_fmu`]).
    pub fmu: String,
    pub at: Location,
}

/// A parameter value as written.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// A number with an optional unit (`"10 deg"`; `None` means the variable's own unit).
    Real(f64, Option<String>),
    Integer(i64),
    Boolean(bool),
    /// Text for a String variable (or a number with a unit, decided by the variable's type).
    Text(String),
}

/// One `[parameters.<instance>]` entry.
#[derive(Clone, Debug)]
pub struct ParameterDecl {
    pub target: VarRef,
    pub value: ParamValue,
    /// Where the value was written.
    pub value_at: Location,
}

/// One `[[connections]]` entry.
#[derive(Clone, Debug)]
pub struct ConnectionDecl {
    pub from: VarRef,
    pub to: VarRef,
    pub at: Location,
}

/// Interpolation of an input table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    Linear,
    /// The previous row's value (zero-order hold).
    Hold,
}

/// One `[[inputs]]` table.
#[derive(Clone, Debug)]
pub struct InputDecl {
    /// The CSV file, resolved against the scenario's directory.
    pub file: PathBuf,
    /// `None`: indexed by time; else by this variable's current value.
    pub x: Option<VarRef>,
    pub x_column: String,
    pub period: Option<f64>,
    pub interpolation: Interpolation,
    /// (CSV column, target input, unit of the column or None for the target's own unit).
    pub columns: Vec<(String, VarRef, Option<String>)>,
    pub at: Location,
}

/// `[record]`.
#[derive(Clone, Debug, Default)]
pub struct RecordDecl {
    pub variables: Vec<VarRef>,
    /// Record every this many communication steps (>= 1).
    pub every: u64,
}

/// `[metrics]`.
#[derive(Clone, Debug, Default)]
pub struct MetricsDecl {
    /// Metrics use samples at t >= from_time.
    pub from_time: f64,
}

/// A parsed scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The file it was read from ("" when built in code).
    pub path: PathBuf,
    pub name: String,
    pub description: String,
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    /// Number of communication steps: (stop - start) / step, an integer.
    pub steps: u64,
    pub algorithm: Algorithm,
    pub initialization: Initialization,
    pub time_grid: TimeGrid,
    /// Indices into `instances`, in stepping order (Gauss-Seidel) / initialisation order.
    pub order: Vec<usize>,
    pub instances: Vec<InstanceDecl>,
    pub parameters: Vec<ParameterDecl>,
    pub connections: Vec<ConnectionDecl>,
    pub inputs: Vec<InputDecl>,
    pub record: RecordDecl,
    pub metrics: MetricsDecl,
    /// The extracted files of an `.ssp` archive this scenario was read from (its FMUs and
    /// tables), kept while the scenario (or a clone) exists.
    pub resources: Option<std::sync::Arc<tempfile::TempDir>>,
    /// Inputs a program drives step by step ([`crate::system::System::set_external`]), such
    /// as a learning agent's stimulation commands; set in code, not in scenario files. Each
    /// must be an unconnected Real, Integer or Boolean input; it holds 0 until set.
    pub external: Vec<VarRef>,
}

// ----- raw TOML shape -----

/// A table whose entries keep their order in the file (also used by experiment files).
pub struct Ordered<K, V>(pub Vec<(K, V)>);

impl<'de, K: Deserialize<'de>, V: Deserialize<'de>> Deserialize<'de> for Ordered<K, V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Vis<K, V>(PhantomData<(K, V)>);
        impl<'de, K: Deserialize<'de>, V: Deserialize<'de>> Visitor<'de> for Vis<K, V> {
            type Value = Ordered<K, V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> std::result::Result<Self::Value, A::Error> {
                let mut v = Vec::new();
                while let Some(e) = m.next_entry()? {
                    v.push(e);
                }
                Ok(Ordered(v))
            }
        }
        d.deserialize_map(Vis(PhantomData))
    }
}

type S<T> = Spanned<T>;

/// `[parameters.<instance>]`: variable name -> value.
type ParameterTable = Ordered<S<String>, S<toml::Value>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: Option<S<String>>,
    description: Option<S<String>>,
    simulation: S<RawSimulation>,
    instances: S<Ordered<S<String>, S<String>>>,
    parameters: Option<Ordered<S<String>, ParameterTable>>,
    #[serde(default)]
    connections: Vec<S<RawConnection>>,
    #[serde(default)]
    inputs: Vec<S<RawInput>>,
    record: Option<S<RawRecord>>,
    metrics: Option<S<RawMetrics>>,
    parameter_files: Option<S<Ordered<S<String>, S<toml::Value>>>>,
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

// ----- source positions -----

/// The scenario text, for turning byte spans into lines and keys.
struct Source<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Source<'_> {
    fn at(&self, span: std::ops::Range<usize>, key: impl Into<String>) -> Location {
        Location::at_offset(self.file, self.text, span.start, key)
    }
    fn at_s<T>(&self, s: &Spanned<T>, key: impl Into<String>) -> Location {
        self.at(s.span(), key)
    }
    fn err<T>(&self, s: &Spanned<T>, key: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Scenario { at: self.at_s(s, key), message: message.into() }
    }

    /// The table header (`simulation`, `connections[2]`, `parameters.bike`) in force at
    /// `offset`: the last `[...]` line before it, with array-of-tables entries numbered.
    fn table_at(&self, offset: usize) -> String {
        let o = offset.min(self.text.len());
        let mut header = String::new();
        let mut counts: Vec<(String, usize)> = Vec::new();
        let mut pos = 0;
        for line in self.text.split_inclusive('\n') {
            if pos > o {
                break;
            }
            let t = line.trim();
            if let Some(inner) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
                let name = inner.trim().to_string();
                let n = match counts.iter_mut().find(|c| c.0 == name) {
                    Some(c) => {
                        c.1 += 1;
                        c.1
                    }
                    None => {
                        counts.push((name.clone(), 0));
                        0
                    }
                };
                header = format!("{name}[{n}]");
            } else if let Some(inner) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
                header = inner.trim().to_string();
            }
            pos += line.len();
        }
        header
    }

    /// The key a TOML error is about: the field named in the message (unknown / missing
    /// field), else the key written before `=` on the error's line; prefixed by its table.
    fn key_of_error(&self, e: &toml::de::Error) -> (usize, String) {
        let span = e.span().unwrap_or(0..0);
        let line_no = Location::at_offset(self.file, self.text, span.start, "").line;
        let line = self.text.lines().nth(line_no.saturating_sub(1)).unwrap_or("");
        let msg = e.message();
        let backticked = msg.split('`').nth(1).map(str::to_string);
        let trimmed = line.trim_start();
        let on_header = trimmed.starts_with('[');
        let table = self.table_at(span.start);
        let key = if msg.starts_with("unknown field") || msg.starts_with("missing field") {
            backticked.unwrap_or_default()
        } else if let Some((k, _)) = line.split_once('=').filter(|_| !on_header) {
            k.trim().to_string()
        } else {
            String::new()
        };
        // Keys written with dots on the header line itself ([parameters.bike]) or in an inline
        // table are reported as they are.
        let full = match (table.is_empty(), key.is_empty()) {
            (_, true) => table,
            (true, false) => key,
            (false, false) if on_header && msg.starts_with("missing field") => format!("{table}.{key}"),
            (false, false) if on_header => key,
            (false, false) => format!("{table}.{key}"),
        };
        (line_no, full)
    }
}

fn var_ref(src: &Source, s: &Spanned<String>, key: &str) -> Result<VarRef> {
    let text = s.get_ref().trim();
    match text.split_once('.') {
        Some((i, v)) if !i.is_empty() && !v.is_empty() && !v.contains('.') => Ok(VarRef {
            instance: i.to_string(),
            variable: v.to_string(),
            at: src.at_s(s, key),
        }),
        _ => Err(src.err(
            s,
            key,
            format!("\"{text}\" is not of the form \"instance.variable\" (one dot: variable names are flat)"),
        )),
    }
}

/// Read a `[parameter_files]` file: a flat TOML table `name = value` of parameters of
/// `instance` (values as in `[parameters]`). `file` is relative to the scenario file `scenario`;
/// errors name the parameter file, its line and key (or, when it cannot be read, the scenario's
/// `parameter_files` entry `at`).
fn parameter_file(scenario: &Path, file: &str, instance: &str, at: &Location) -> Result<Vec<ParameterDecl>> {
    let p = Path::new(file);
    let path = match scenario.parent() {
        Some(dir) if p.is_relative() && !dir.as_os_str().is_empty() => dir.join(p),
        _ => p.to_path_buf(),
    };
    let text = std::fs::read_to_string(&path).map_err(|e| Error::Scenario {
        at: at.clone(),
        message: format!("cannot read the parameter file {}: {e}", path.display()),
    })?;
    let src = Source { file: &path, text: &text };
    let table: Ordered<S<String>, S<toml::Value>> = toml::from_str(&text).map_err(|e| {
        let (line, key) = src.key_of_error(&e);
        Error::Scenario { at: Location { file: path.clone(), line, key }, message: e.message().to_string() }
    })?;
    let mut out = Vec::new();
    for (var, value) in &table.0 {
        let key = var.get_ref().clone();
        let v = match value.get_ref() {
            toml::Value::Float(x) => ParamValue::Real(*x, None),
            toml::Value::Integer(i) => ParamValue::Integer(*i),
            toml::Value::Boolean(b) => ParamValue::Boolean(*b),
            toml::Value::String(s) => ParamValue::Text(s.clone()),
            other => {
                return Err(src.err(
                    value,
                    key,
                    format!(
                        "a parameter file holds `name = value` lines for instance '{instance}'; a value is a number, an \
                         integer, a boolean or a string (\"10 deg\"), not a {}",
                        other.type_str()
                    ),
                ))
            }
        };
        out.push(ParameterDecl {
            target: VarRef { instance: instance.to_string(), variable: key.clone(), at: src.at_s(var, key.clone()) },
            value: v,
            value_at: src.at_s(value, key),
        });
    }
    Ok(out)
}

fn positive_finite(src: &Source, s: &Spanned<f64>, key: &str, what: &str) -> Result<f64> {
    let x = *s.get_ref();
    if !(x.is_finite() && x > 0.0) {
        return Err(src.err(s, key, format!("{what} must be a finite number > 0, not {}", Num(x))));
    }
    Ok(x)
}

/// Split "10 deg" into (10, Some("deg")); "10" into (10, None). `None` when not a number.
pub fn parse_quantity(text: &str) -> Option<(f64, Option<String>)> {
    let t = text.trim();
    let split = t.find(|c: char| c.is_whitespace()).unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let x: f64 = num.parse().ok()?;
    let unit = unit.trim();
    Some((x, (!unit.is_empty()).then(|| unit.to_string())))
}

impl Scenario {
    /// Read and check a scenario file.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, "read the scenario file", e))?;
        Scenario::from_str(&text, path)
    }

    /// Parse scenario text; `path` names it in messages and anchors relative file names.
    pub fn from_str(text: &str, path: &Path) -> Result<Scenario> {
        let src = Source { file: path, text };
        let raw: Raw = toml::from_str(text).map_err(|e| {
            let (line, key) = src.key_of_error(&e);
            let mut message = e.message().to_string();
            if message.starts_with("unknown field") {
                message = format!("unknown key: {message}");
            }
            Error::Scenario { at: Location { file: path.to_path_buf(), line, key }, message }
        })?;

        let name = match &raw.name {
            Some(n) if !n.get_ref().trim().is_empty() => n.get_ref().trim().to_string(),
            Some(n) => return Err(src.err(n, "name", "the name must not be empty")),
            None => path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scenario".into()),
        };
        let description = raw.description.as_ref().map(|d| d.get_ref().clone()).unwrap_or_default();

        // [simulation]
        let sim = raw.simulation.get_ref();
        let start_time = match &sim.start_time {
            Some(s) if !s.get_ref().is_finite() => {
                return Err(src.err(s, "simulation.start_time", "start_time must be a finite number"))
            }
            Some(s) => *s.get_ref(),
            None => 0.0,
        };
        let stop_time = *sim.stop_time.get_ref();
        if !stop_time.is_finite() || stop_time <= start_time {
            return Err(src.err(
                &sim.stop_time,
                "simulation.stop_time",
                format!("stop_time must be a finite time after start_time ({} s), not {}", Num(start_time), Num(stop_time)),
            ));
        }
        let step = match &sim.step {
            Some(s) => {
                let h = positive_finite(&src, s, "simulation.step", "step")?;
                if h < MIN_STEP {
                    return Err(src.err(s, "simulation.step", format!("step {} s is below the shortest communication step, {MIN_STEP} s", Num(h))));
                }
                h
            }
            None => DEFAULT_STEP,
        };
        let n = (stop_time - start_time) / step;
        let steps = n.round();
        if !(steps <= MAX_STEPS) {
            return Err(src.err(
                &sim.stop_time,
                "simulation.stop_time",
                format!("the run from {} s to {} s takes {} steps of {} s, more than {}", Num(start_time), Num(stop_time), Num(steps), Num(step), Num(MAX_STEPS)),
            ));
        }
        if (n - steps).abs() > 1e-6 * n.max(1.0) || steps < 1.0 {
            let at = sim.step.as_ref().map(|s| src.at_s(s, "simulation.step"))
                .unwrap_or_else(|| src.at_s(&sim.stop_time, "simulation.stop_time"));
            return Err(Error::Scenario {
                at,
                message: format!(
                    "the run from {} s to {} s is not a whole number of steps of {} s ({} steps)",
                    Num(start_time),
                    Num(stop_time),
                    Num(step),
                    Num(n)
                ),
            });
        }
        let steps = steps as u64;
        let algorithm = match &sim.algorithm {
            None => Algorithm::GaussSeidel,
            Some(a) => match a.get_ref().trim().to_ascii_lowercase().replace(['_', ' '], "-").as_str() {
                "gauss-seidel" | "gaussseidel" | "sequential" => Algorithm::GaussSeidel,
                "jacobi" | "parallel" => Algorithm::Jacobi,
                other => {
                    return Err(src.err(
                        a,
                        "simulation.algorithm",
                        format!("unknown algorithm \"{other}\" (use \"gauss-seidel\" or \"jacobi\")"),
                    ))
                }
            },
        };

        let initialization = match &sim.initialization {
            None => Initialization::Exchange,
            Some(a) => match a.get_ref().trim() {
                "exchange" => Initialization::Exchange,
                "zero-inputs" => Initialization::ZeroInputs,
                other => {
                    return Err(src.err(
                        a,
                        "simulation.initialization",
                        format!("unknown initialization \"{other}\" (use \"exchange\" or \"zero-inputs\")"),
                    ))
                }
            },
        };
        let time_grid = match &sim.time_grid {
            None => TimeGrid::StepCount,
            Some(a) => match a.get_ref().trim() {
                "step-count" => TimeGrid::StepCount,
                "nanoseconds" => {
                    if !whole_nanoseconds(step) || !whole_nanoseconds(start_time) {
                        return Err(src.err(
                            a,
                            "simulation.time_grid",
                            format!(
                                "a nanosecond time grid needs a step and a start time in whole nanoseconds, not {} s and {} s",
                                Num(step),
                                Num(start_time)
                            ),
                        ));
                    }
                    TimeGrid::Nanoseconds
                }
                other => {
                    return Err(src.err(
                        a,
                        "simulation.time_grid",
                        format!("unknown time_grid \"{other}\" (use \"step-count\" or \"nanoseconds\")"),
                    ))
                }
            },
        };

        // [instances]
        let mut instances: Vec<InstanceDecl> = Vec::new();
        for (k, v) in &raw.instances.get_ref().0 {
            let name = k.get_ref().clone();
            let key = format!("instances.{name}");
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                return Err(src.err(k, key, "instance names are letters, digits, '_' and '-' (no dots)"));
            }
            if v.get_ref().trim().is_empty() {
                return Err(src.err(v, key, "the FMU file name is empty"));
            }
            instances.push(InstanceDecl { name, fmu: v.get_ref().trim().to_string(), at: src.at_s(k, key) });
        }
        if instances.is_empty() {
            return Err(src.err(&raw.instances, "instances", "the scenario has no instances"));
        }
        let known = instances.iter().map(|i| i.name.as_str()).collect::<Vec<_>>().join(", ");
        let index_of = |name: &str| instances.iter().position(|i| i.name == name);
        let check_instance = |r: &VarRef| -> Result<()> {
            if index_of(&r.instance).is_none() {
                return Err(Error::UnknownInstance { at: r.at.clone(), instance: r.instance.clone(), known: known.clone() });
            }
            Ok(())
        };

        // order
        let order = match &sim.order {
            None => (0..instances.len()).collect(),
            Some(o) => {
                let mut order = Vec::new();
                for (i, s) in o.get_ref().iter().enumerate() {
                    let key = format!("simulation.order[{i}]");
                    let Some(ix) = index_of(s.get_ref()) else {
                        return Err(Error::UnknownInstance {
                            at: src.at_s(s, key),
                            instance: s.get_ref().clone(),
                            known: known.clone(),
                        });
                    };
                    if order.contains(&ix) {
                        return Err(src.err(s, key, format!("'{}' is listed twice in order", s.get_ref())));
                    }
                    order.push(ix);
                }
                let missing: Vec<&str> =
                    (0..instances.len()).filter(|i| !order.contains(i)).map(|i| instances[i].name.as_str()).collect();
                if !missing.is_empty() {
                    return Err(src.err(
                        o,
                        "simulation.order",
                        format!("order must list every instance once; missing: {}", missing.join(", ")),
                    ));
                }
                order
            }
        };

        // [parameters.<instance>]
        let mut parameters = Vec::new();
        if let Some(p) = &raw.parameters {
            for (inst, table) in &p.0 {
                let ikey = format!("parameters.{}", inst.get_ref());
                if index_of(inst.get_ref()).is_none() {
                    return Err(Error::UnknownInstance {
                        at: src.at_s(inst, ikey),
                        instance: inst.get_ref().clone(),
                        known: known.clone(),
                    });
                }
                for (var, value) in &table.0 {
                    let key = format!("{ikey}.{}", var.get_ref());
                    let v = match value.get_ref() {
                        toml::Value::Float(x) => ParamValue::Real(*x, None),
                        toml::Value::Integer(i) => ParamValue::Integer(*i),
                        toml::Value::Boolean(b) => ParamValue::Boolean(*b),
                        toml::Value::String(s) => ParamValue::Text(s.clone()),
                        other => {
                            return Err(src.err(
                                value,
                                key,
                                format!(
                                    "a parameter value is a number, an integer, a boolean or a string (\"10 deg\"), not a {}",
                                    other.type_str()
                                ),
                            ))
                        }
                    };
                    parameters.push(ParameterDecl {
                        target: VarRef {
                            instance: inst.get_ref().clone(),
                            variable: var.get_ref().clone(),
                            at: src.at_s(var, key.clone()),
                        },
                        value: v,
                        value_at: src.at_s(value, key),
                    });
                }
            }
        }

        // [parameter_files]
        if let Some(pf) = &raw.parameter_files {
            let mut from_files: Vec<ParameterDecl> = Vec::new();
            for (inst, files) in &pf.get_ref().0 {
                let key = format!("parameter_files.{}", inst.get_ref());
                if index_of(inst.get_ref()).is_none() {
                    return Err(Error::UnknownInstance {
                        at: src.at_s(inst, key),
                        instance: inst.get_ref().clone(),
                        known: known.clone(),
                    });
                }
                let names: Vec<&str> = match files.get_ref() {
                    toml::Value::String(f) => vec![f.as_str()],
                    toml::Value::Array(a) if a.iter().all(|v| v.is_str()) => a.iter().filter_map(|v| v.as_str()).collect(),
                    _ => return Err(src.err(files, key, "a parameter file is a file name or a list of file names")),
                };
                for name in names {
                    let decls = parameter_file(path, name, inst.get_ref(), &src.at_s(files, key.clone()))?;
                    for d in decls {
                        from_files.retain(|p| !(p.target.instance == d.target.instance && p.target.variable == d.target.variable));
                        from_files.push(d);
                    }
                }
            }
            from_files.retain(|f| {
                !parameters.iter().any(|p: &ParameterDecl| p.target.instance == f.target.instance && p.target.variable == f.target.variable)
            });
            from_files.append(&mut parameters);
            parameters = from_files;
        }

        // [[connections]]
        let mut connections = Vec::new();
        for (i, c) in raw.connections.iter().enumerate() {
            let from = var_ref(&src, &c.get_ref().from, &format!("connections[{i}].from"))?;
            let to = var_ref(&src, &c.get_ref().to, &format!("connections[{i}].to"))?;
            check_instance(&from)?;
            check_instance(&to)?;
            connections.push(ConnectionDecl { from, to, at: src.at_s(c, format!("connections[{i}]")) });
        }

        // [[inputs]]
        let base = path.parent().unwrap_or(Path::new("."));
        let mut inputs = Vec::new();
        for (i, t) in raw.inputs.iter().enumerate() {
            let r = t.get_ref();
            let key = |k: &str| format!("inputs[{i}].{k}");
            let x = match &r.x {
                None => None,
                Some(s) if s.get_ref().trim() == "time" => None,
                Some(s) => {
                    let v = var_ref(&src, s, &key("x"))?;
                    check_instance(&v)?;
                    Some(v)
                }
            };
            let x_column = match &r.x_column {
                Some(c) => c.get_ref().clone(),
                None => x.as_ref().map(|v| v.variable.clone()).unwrap_or_else(|| "time".into()),
            };
            let period = match &r.period {
                Some(p) => Some(positive_finite(&src, p, &key("period"), "period")?),
                None => None,
            };
            let interpolation = match &r.interpolation {
                None => Interpolation::Linear,
                Some(s) => match s.get_ref().trim() {
                    "linear" => Interpolation::Linear,
                    "hold" | "previous" | "zoh" => Interpolation::Hold,
                    other => {
                        return Err(src.err(
                            s,
                            key("interpolation"),
                            format!("unknown interpolation \"{other}\" (use \"linear\" or \"hold\")"),
                        ))
                    }
                },
            };
            let units: Vec<(String, String, Location)> = r
                .units
                .iter()
                .flat_map(|u| u.get_ref().0.iter())
                .map(|(c, u)| (c.get_ref().clone(), u.get_ref().clone(), src.at_s(c, key(&format!("units.{}", c.get_ref())))))
                .collect();
            let mut columns = Vec::new();
            for (col, target) in &r.columns.get_ref().0 {
                let v = var_ref(&src, target, &key(&format!("columns.{}", col.get_ref())))?;
                check_instance(&v)?;
                let unit = units.iter().find(|u| &u.0 == col.get_ref()).map(|u| u.1.clone());
                columns.push((col.get_ref().clone(), v, unit));
            }
            for (c, _, at) in &units {
                if !columns.iter().any(|x| &x.0 == c) {
                    return Err(Error::Scenario { at: at.clone(), message: format!("column '{c}' has a unit but is not in columns") });
                }
            }
            if columns.is_empty() {
                return Err(src.err(&r.columns, key("columns"), "an input table needs at least one column"));
            }
            let file = base.join(r.file.get_ref().trim());
            inputs.push(InputDecl {
                file,
                x,
                x_column,
                period,
                interpolation,
                columns,
                at: src.at_s(&r.file, key("file")),
            });
        }

        // [record]
        let mut record = RecordDecl { variables: Vec::new(), every: 1 };
        if let Some(r) = &raw.record {
            for (i, s) in r.get_ref().variables.get_ref().iter().enumerate() {
                let v = var_ref(&src, s, &format!("record.variables[{i}]"))?;
                check_instance(&v)?;
                if record.variables.iter().any(|x: &VarRef| x.instance == v.instance && x.variable == v.variable) {
                    return Err(src.err(s, format!("record.variables[{i}]"), format!("{v} is recorded twice")));
                }
                record.variables.push(v);
            }
            if let Some(iv) = &r.get_ref().interval {
                let x = positive_finite(&src, iv, "record.interval", "interval")?;
                let k = (x / step).round();
                if k < 1.0 || (x / step - k).abs() > 1e-6 * k {
                    return Err(src.err(iv, "record.interval", format!("interval {} s is not a multiple of the step {} s", Num(x), Num(step))));
                }
                record.every = k as u64;
            }
        }

        // [metrics]
        let mut metrics = MetricsDecl { from_time: start_time };
        if let Some(m) = &raw.metrics {
            if let Some(f) = &m.get_ref().from_time {
                let x = *f.get_ref();
                if !x.is_finite() || x < start_time || x >= stop_time {
                    return Err(src.err(
                        f,
                        "metrics.from_time",
                        format!("from_time {} s must lie in [start_time, stop_time) = [{}, {})", Num(x), Num(start_time), Num(stop_time)),
                    ));
                }
                metrics.from_time = x;
            }
        }

        Ok(Scenario {
            path: path.to_path_buf(),
            name,
            description,
            start_time,
            stop_time,
            step,
            steps,
            algorithm,
            initialization,
            time_grid,
            order,
            instances,
            parameters,
            connections,
            inputs,
            record,
            metrics,
            resources: None,
            external: Vec::new(),
        })
    }

    /// (instance name, model identifier) of each instance, the identifier taken from the FMU
    /// file name (`fes_bike.fmu` -> `fes_bike`), before any FMU is opened.
    pub fn models(&self) -> Vec<(String, String)> {
        self.instances
            .iter()
            .map(|d| {
                let id = Path::new(&d.fmu).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                (d.name.clone(), id)
            })
            .collect()
    }

    /// Index of an instance by name.
    pub fn instance_index(&self, name: &str) -> Option<usize> {
        self.instances.iter().position(|i| i.name == name)
    }

    /// Set (or replace) a parameter in code, e.g. for a sweep: `set_parameter("bike",
    /// "gear_ratio", ParamValue::Real(0.5, None))`.
    pub fn set_parameter(&mut self, instance: &str, variable: &str, value: ParamValue) -> Result<()> {
        if self.instance_index(instance).is_none() {
            return Err(Error::UnknownInstance {
                at: Location::default(),
                instance: instance.to_string(),
                known: self.instances.iter().map(|i| i.name.as_str()).collect::<Vec<_>>().join(", "),
            });
        }
        let at = Location { file: PathBuf::new(), line: 0, key: format!("parameters.{instance}.{variable}") };
        self.parameters.retain(|p| !(p.target.instance == instance && p.target.variable == variable));
        self.parameters.push(ParameterDecl {
            target: VarRef { instance: instance.to_string(), variable: variable.to_string(), at: at.clone() },
            value,
            value_at: at,
        });
        Ok(())
    }

    /// The number of steps of `step` from `start` to `stop`, checked as a scenario file's
    /// `[simulation]` is (finite times, stop after start, a whole number of 1 to
    /// [`MAX_STEPS`] steps of at least [`MIN_STEP`]); the error says which.
    pub fn steps_for(start: f64, stop: f64, step: f64) -> std::result::Result<u64, String> {
        if !start.is_finite() || !stop.is_finite() || stop <= start {
            return Err(format!("the stop time ({} s) must be a finite time after the start time ({} s)", Num(stop), Num(start)));
        }
        if !(step.is_finite() && step >= MIN_STEP) {
            return Err(format!("the step {} s must be a finite time of at least {MIN_STEP} s", Num(step)));
        }
        let n = (stop - start) / step;
        if !(n.round() <= MAX_STEPS) || (n - n.round()).abs() > 1e-6 * n.max(1.0) || n.round() < 1.0 {
            return Err(format!(
                "the run from {} s to {} s is not a whole number of 1 to {} steps of {} s ({} steps)",
                Num(start),
                Num(stop),
                Num(MAX_STEPS),
                Num(step),
                Num(n)
            ));
        }
        Ok(n.round() as u64)
    }

    /// Change the stop time in code (keeps the step).
    pub fn set_stop_time(&mut self, stop_time: f64) -> Result<()> {
        let n = ((stop_time - self.start_time) / self.step).round();
        if n.is_nan() || n < 1.0 || n > MAX_STEPS {
            return Err(Error::Scenario {
                at: Location::default(),
                message: format!("stop_time {} s does not give 1 to {} steps of {} s", Num(stop_time), Num(MAX_STEPS), Num(self.step)),
            });
        }
        self.stop_time = stop_time;
        self.steps = n as u64;
        Ok(())
    }

    /// Change the communication step in code (keeps the stop time; must divide the run).
    pub fn set_step(&mut self, step: f64) -> Result<()> {
        let n = (self.stop_time - self.start_time) / step;
        if !(step >= MIN_STEP) || !(n.round() <= MAX_STEPS) || (n - n.round()).abs() > 1e-6 * n.max(1.0) {
            return Err(Error::Scenario {
                at: Location::default(),
                message: format!("step {} s does not divide the run of {} s into 1 to {} steps", Num(step), Num(self.stop_time - self.start_time), Num(MAX_STEPS)),
            });
        }
        let every_s = self.record.every as f64 * self.step;
        self.step = step;
        self.steps = n.round() as u64;
        self.record.every = ((every_s / step).round() as u64).max(1);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scenario> {
        Scenario::from_str(text, Path::new("test.toml"))
    }

    const OK: &str = r#"
name = "t"
[simulation]
stop_time = 1.0
[instances]
a = "fes_bike.fmu"
b = "fes_controller.fmu"
[parameters.a]
gear_ratio = 0.5
initial_crank_angle = "10 deg"
[[connections]]
from = "a.crank_angle"
to = "b.crank_angle"
[record]
variables = ["a.crank_speed"]
"#;

    #[test]
    fn parses_a_small_scenario() {
        let s = parse(OK).unwrap();
        assert_eq!(s.steps, 200);
        assert_eq!(s.step, DEFAULT_STEP);
        assert_eq!(s.order, vec![0, 1]);
        assert_eq!(s.parameters.len(), 2);
        assert_eq!(s.parameters[1].value, ParamValue::Text("10 deg".into()));
        assert_eq!(s.parameters[1].value_at.line, 10);
        assert_eq!(s.connections[0].to.variable, "crank_angle");
    }

    #[test]
    fn unknown_key_names_file_line_and_key() {
        let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nstop_tim = 2")).unwrap_err().to_string();
        assert!(e.starts_with("test.toml:5: key `simulation.stop_tim`: unknown key"), "{e}");
    }

    #[test]
    fn unknown_key_in_array_table() {
        let e = parse(&OK.replace("to = \"b.crank_angle\"", "to = \"b.crank_angle\"\ngain = 2")).unwrap_err().to_string();
        assert!(e.starts_with("test.toml:14: key `connections[0].gain`: unknown key"), "{e}");
    }

    #[test]
    fn wrong_type_names_the_key() {
        let e = parse(&OK.replace("stop_time = 1.0", "stop_time = \"soon\"")).unwrap_err().to_string();
        assert!(e.starts_with("test.toml:4: key `simulation.stop_time`: invalid type"), "{e}");
    }

    #[test]
    fn missing_field_names_the_key() {
        let e = parse(&OK.replace("stop_time = 1.0", "step = 0.01")).unwrap_err().to_string();
        assert!(e.contains("test.toml:3: key `simulation.stop_time`: missing field"), "{e}");
    }

    #[test]
    fn unknown_instance_in_connection() {
        let e = parse(&OK.replace("to = \"b.crank_angle\"", "to = \"c.crank_angle\"")).unwrap_err().to_string();
        assert_eq!(e, "test.toml:13: key `connections[0].to`: unknown instance 'c' (the scenario's [instances] are: a, b)");
    }

    #[test]
    fn bad_algorithm_and_step() {
        let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nalgorithm = \"euler\"")).unwrap_err().to_string();
        assert!(e.contains("unknown algorithm \"euler\""), "{e}");
        let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nstep = 0.3")).unwrap_err().to_string();
        assert!(e.contains("not a whole number of steps"), "{e}");
        let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nstep = -1")).unwrap_err().to_string();
        assert!(e.contains("key `simulation.step`: step must be a finite number > 0"), "{e}");
    }

    #[test]
    fn order_must_be_complete() {
        let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\norder = [\"a\"]")).unwrap_err().to_string();
        assert!(e.contains("missing: b"), "{e}");
        let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\norder = [\"a\", \"x\"]")).unwrap_err().to_string();
        assert!(e.contains("key `simulation.order[1]`: unknown instance 'x'"), "{e}");
    }

    #[test]
    fn toml_syntax_error_has_a_line() {
        let e = parse("name = \"x\"\n[simulation\n").unwrap_err().to_string();
        assert!(e.starts_with("test.toml:2:"), "{e}");
    }

    #[test]
    fn quantities() {
        assert_eq!(parse_quantity("10 deg"), Some((10.0, Some("deg".into()))));
        assert_eq!(parse_quantity(" 3.5 "), Some((3.5, None)));
        assert_eq!(parse_quantity("-1e-3  rad/s"), Some((-1e-3, Some("rad/s".into()))));
        assert_eq!(parse_quantity("deg"), None);
    }

    #[test]
    fn set_step_keeps_record_interval() {
        let mut s = parse(OK).unwrap();
        s.record.every = 2;
        s.set_step(0.0005).unwrap();
        assert_eq!(s.steps, 2000);
        assert_eq!(s.record.every, 20);
    }
}
