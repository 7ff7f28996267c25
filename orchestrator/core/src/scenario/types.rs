//! What a scenario is: its instances, parameters, connections, input tables, recording and
//! metrics, and its time grid; and the changes made to one in code (overrides, stop time,
//! step).

use crate::error::{Error, Location, Result};
use crate::values::{self, steps_for, Override, ParamValue, StepsError, VarRef};
use std::path::{Path, PathBuf};

/// Default communication step: 5 ms, the thesis's 200 Hz.
pub const DEFAULT_STEP: f64 = 0.005;

/// The most instances one system may have: far beyond any co-simulation of a few FMUs, and
/// small enough that a scenario listing more is refused at once instead of instantiating them
/// all (each FMU instance takes tens of kB).
pub const MAX_INSTANCES: usize = 1000;

/// The message for a system of `n` (more than [`MAX_INSTANCES`]) instances.
pub fn too_many_instances(n: usize) -> String {
    format!("{n} instances, more than the {MAX_INSTANCES} one system may have")
}

/// Master algorithm.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Sequential: each instance steps with the outputs its predecessors in `order` produced
    /// in this same step.
    #[default]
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

/// Which instances run in a worker process of their own (`[simulation] isolation`), through
/// [`fmi2_import::remote::RemoteInstance`]: a crash of their library ends the run with an
/// error naming them instead of ending the master.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Isolation {
    /// Every FMU in the master's process (`"none"`, the default).
    #[default]
    None,
    /// Every instance in a process of its own (`"process"`).
    Process,
    /// These instances (by index) in a process of their own (a list of instance names).
    Instances(Vec<usize>),
}

/// One entry of `[instances]`.
#[derive(Clone, Debug)]
pub struct InstanceDecl {
    pub name: String,
    /// The FMU file as written (resolved by [`crate::paths::resolve_fmu`]).
    pub fmu: String,
    pub at: Location,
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
    /// Instances run out of process.
    pub isolation: Isolation,
    /// Indices into `instances`, in stepping order (Gauss-Seidel) / initialisation order.
    pub order: Vec<usize>,
    pub instances: Vec<InstanceDecl>,
    /// `[parameters]` (after `[parameter_files]`), each variable once, set in this order.
    pub parameters: Vec<Override>,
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

impl Scenario {
    /// A scenario of `path` named `name` running from `start_time` to `stop_time` in steps of
    /// `step` (checked by [`steps_for`]), with nothing in it yet: no instances, the default
    /// algorithm, initialisation and time grid, every step recorded, metrics from the start.
    pub fn new(path: &Path, name: String, start_time: f64, stop_time: f64, step: f64) -> std::result::Result<Scenario, StepsError> {
        Ok(Scenario {
            path: path.to_path_buf(),
            name,
            description: String::new(),
            start_time,
            stop_time,
            step,
            steps: steps_for(start_time, stop_time, step)?,
            algorithm: Algorithm::default(),
            initialization: Initialization::default(),
            time_grid: TimeGrid::default(),
            isolation: Isolation::None,
            order: Vec::new(),
            instances: Vec::new(),
            parameters: Vec::new(),
            connections: Vec::new(),
            inputs: Vec::new(),
            record: RecordDecl { variables: Vec::new(), every: 1 },
            metrics: MetricsDecl { from_time: start_time },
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

    /// Whether instance `i` runs in a worker process of its own ([`Isolation`]).
    pub fn isolated(&self, i: usize) -> bool {
        match &self.isolation {
            Isolation::None => false,
            Isolation::Process => true,
            Isolation::Instances(v) => v.contains(&i),
        }
    }

    /// Index of an instance by name.
    pub fn instance_index(&self, name: &str) -> Option<usize> {
        self.instances.iter().position(|i| i.name == name)
    }

    /// An error unless `instance` is one of the scenario's instances (written at `at`).
    pub fn check_instance(&self, instance: &str, at: &Location) -> Result<()> {
        if self.instance_index(instance).is_none() {
            return Err(Error::UnknownInstance {
                at: at.clone(),
                instance: values::clip(instance).into_owned(),
                known: self.instances.iter().map(|i| i.name.as_str()).collect::<Vec<_>>().join(", "),
            });
        }
        Ok(())
    }

    /// `text` as `instance.variable` of one of the scenario's instances, written at `at`. The
    /// variable is checked when the system is built.
    pub fn var_ref(&self, text: &str, at: Location) -> Result<VarRef> {
        let r = VarRef::parse(text, at)?;
        self.check_instance(&r.instance, &r.at)?;
        Ok(r)
    }

    /// One override `name = value` written at `at` (a sets file's cell, a program's override
    /// such as the Python package's `fescycle.run(scenario, **overrides)`): `name` is
    /// `instance.variable` of one of the scenario's instances; the variable and the value's
    /// type and unit are checked when the system is built.
    pub fn override_of(&self, name: &str, value: ParamValue, at: Location) -> Result<Override> {
        Ok(Override::new(self.var_ref(name, at)?, value))
    }

    /// Set `overrides`, each replacing an earlier value of its variable.
    pub fn apply(&mut self, overrides: &[Override]) {
        values::apply(&mut self.parameters, overrides.iter().cloned());
    }

    /// The scenario's parameters with `overrides` applied (what
    /// [`crate::system::System::reparameterise`] takes), the scenario left as it is.
    pub fn parameters_with(&self, overrides: &[Override]) -> Vec<Override> {
        let mut p = self.parameters.clone();
        values::apply(&mut p, overrides.iter().cloned());
        p
    }

    /// Set (or replace) a parameter in code, e.g. for a sweep: `set_parameter("bike",
    /// "gear_ratio", ParamValue::Real(0.5, None))`.
    pub fn set_parameter(&mut self, instance: &str, variable: &str, value: ParamValue) -> Result<()> {
        let at = Location { key: format!("parameters.{instance}.{variable}"), ..Location::default() };
        self.check_instance(instance, &at)?;
        let target = VarRef { instance: instance.to_string(), variable: variable.to_string(), at };
        self.apply(&[Override::new(target, value)]);
        Ok(())
    }

    /// Change the stop time in code (keeps the step): the run must still be a whole number of
    /// steps ([`steps_for`]; the error's key is `stop_time`).
    pub fn set_stop_time(&mut self, stop_time: f64) -> std::result::Result<(), StepsError> {
        self.steps = steps_for(self.start_time, stop_time, self.step).map_err(|e| StepsError { key: "stop_time", ..e })?;
        self.stop_time = stop_time;
        Ok(())
    }

    /// Change the communication step in code (keeps the stop time and the recording interval
    /// in seconds): it must divide the run ([`steps_for`]; the error's key is `step`) and a
    /// recording interval longer than itself (key `record.interval`); a step at least as long
    /// as the interval records every step. Nothing changes on an error.
    pub fn set_step(&mut self, step: f64) -> std::result::Result<(), StepsError> {
        let steps = steps_for(self.start_time, self.stop_time, step).map_err(|e| StepsError { key: "step", ..e })?;
        let every_s = self.record.every as f64 * self.step;
        // A step at least as long as the interval records every step; a shorter one must
        // divide the interval (it is not rounded to another interval).
        let every = if every_s <= step * (1.0 + 1e-6) {
            1
        } else {
            values::whole_multiple(every_s, step).ok_or_else(|| StepsError {
                key: "record.interval",
                message: format!(
                    "the recording interval {} s is not a whole number of steps of {} s: set [record] interval too",
                    fmi2_export::Num(every_s),
                    fmi2_export::Num(step)
                ),
            })?
        };
        (self.steps, self.step, self.record.every) = (steps, step, every);
        Ok(())
    }
}
