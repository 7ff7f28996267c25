//! A co-simulation system: the instances of a [`Scenario`], their connections, input tables
//! and recorded variables, resolved once into value references and preallocated buffers, and
//! the fixed-step master that runs it.
//!
//! **Building** ([`System::build`], [`build`]) reads top to bottom:
//! 1. *resolve*: each instance's model ([`models`]: an FMU opened once per file, a model
//!    crate linked directly, or a worker process, [`isolated`]) and every name of the scenario: parameters typed and converted to the
//!    variable's unit, connections and input tables checked (causality, type, one source per
//!    input), recorded variables found; nothing is instantiated before all of it passed;
//! 2. *instantiate*: `fmi2Instantiate` of every instance;
//! 3. *connect*: the value store (each instance's outputs of one type contiguous), and per
//!    instance the batches of inputs with the store slot or table column each is set from.
//!
//! **Initialising** ([`System::initialize`], [`initialise`]), FMI 2.0 section 4.2.4:
//! 4. *parameterise*: every instance gets `fmi2SetupExperiment`, its parameters (and start
//!    values of inputs and states) and `fmi2EnterInitializationMode`;
//! 5. *exchange*: in Initialization Mode every output is read, then, in the dependency order
//!    the modelDescriptions' InitialUnknowns give ([`System::initialization_order`]), each
//!    instance gets its inputs from the values read so far and its outputs are read again,
//!    until no value changes; then every instance leaves Initialization Mode and its outputs
//!    are read. The t = 0 row is consistent: the controller sees the bike's initial crank
//!    speed. ([`Initialization::ZeroInputs`] skips the exchange, as FMPy's `simulate_ssp`.)
//!
//! **Stepping** ([`System::run`], [`step`]) at `t_k = start_time + k * h` (an integer step
//! count times h, so 240,000 steps do not accumulate rounding; or on libcosim's integer
//! nanosecond clock, [`TimeGrid::Nanoseconds`]):
//! - Gauss-Seidel: for each instance in `order`: set its inputs from the latest values
//!   (outputs of instances earlier in this step's order are already at `t_k + h`), step it,
//!   read its outputs;
//! - Jacobi: set every instance's inputs from the values at `t_k`, step all, read all.
//!
//! Input tables are evaluated once per step at `t_k` (or at their `x` variable's value at
//! `t_k`). Each `record.every` steps the recorded values go to the [`Observer`](crate::observe::Observer)s. An
//! instance that returns `fmi2Discard` and reports `fmi2Terminated` ends the run cleanly:
//! its last row is recorded at its last successful time and the run's status is
//! "terminated by the FMU". Values are
//! exchanged by value reference in one `fmi2Get*`/`fmi2Set*` call per instance and type per
//! step; nothing is allocated and nothing looked up by name while stepping.

mod build;
mod initialise;
mod isolated;
mod models;
mod step;
mod table;

use crate::error::Location;
use crate::observe::Column;
use crate::scenario::Scenario;
use fmi2_import::{Fmu, ModelInfo, Slave};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;
use table::Table;

pub use crate::scenario::{Initialization, TimeGrid};
pub use models::Catalogue;

/// How to build a system.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    /// Directory of the `.fmu` files (see [`crate::paths::fmu_dir`]).
    pub fmu_dir: PathBuf,
    /// Link the model crates directly instead of loading FMUs.
    pub monolithic: bool,
    /// Record the variables the metrics need too ([`crate::metrics::add_to_record`]).
    pub metrics: bool,
}

/// Knobs of one run.
#[derive(Default)]
pub struct RunControl<'a> {
    /// Called about every 1024 steps with (steps done, total steps).
    pub progress: Option<&'a mut dyn FnMut(u64, u64)>,
    /// Checked about every 1024 steps; when set, the run stops with
    /// [`crate::Error::Interrupted`].
    pub stop: Option<&'a AtomicBool>,
}

/// What a run did.
#[derive(Clone, Debug, Default)]
pub struct RunStats {
    /// Communication steps completed.
    pub steps: u64,
    /// Time reached.
    pub time: f64,
    /// Samples given to the observers.
    pub samples: u64,
    pub wall_time: Duration,
    /// Warnings the instances logged (at most [`MAX_WARNINGS`] kept).
    pub warnings: Vec<String>,
    pub warning_count: u64,
    /// The instance that ended the run by asking to terminate (fmi2Discard with
    /// fmi2Terminated), and when.
    pub terminated_by: Option<(String, f64)>,
}

/// A parameter value as set on an instance (see [`System::resolved_parameters`]).
#[derive(Clone, Debug, PartialEq)]
pub enum ResolvedValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// Warnings kept per run.
pub const MAX_WARNINGS: usize = 50;

/// Where a value comes from when an input is set.
#[derive(Clone, Copy, Debug)]
enum Src {
    /// Store index of the type of the input, and the instance that produces it.
    Signal { index: usize, from: usize },
    /// Index into the evaluated table values (numbers) or table texts (strings).
    Table(usize),
}

/// One typed group of inputs of an instance.
#[derive(Default)]
struct Inputs<T> {
    vrs: Vec<u32>,
    src: Vec<Src>,
    buf: Vec<T>,
}

/// One typed group of outputs read into the store at `base..base + vrs.len()`.
#[derive(Default)]
struct Outputs {
    vrs: Vec<u32>,
    base: usize,
}

/// An instance's parameter values, by type, as set at every initialisation.
#[derive(Default)]
struct Params {
    real: (Vec<u32>, Vec<f64>),
    int: (Vec<u32>, Vec<i32>),
    bool: (Vec<u32>, Vec<bool>),
    string: (Vec<u32>, Vec<String>),
}

/// One instance and everything the master exchanges with it.
struct Slot {
    name: String,
    slave: Box<dyn Slave>,
    info: Arc<ModelInfo>,
    params: Params,
    in_real: Inputs<f64>,
    in_int: Inputs<i32>,
    in_bool: Inputs<bool>,
    in_string: Inputs<String>,
    out_real: Outputs,
    out_int: Outputs,
    out_bool: Outputs,
    out_string: Outputs,
    /// Scratch for `fmi2GetString` (used only when String values are read).
    string_buf: Vec<String>,
}

/// The value store: every value that is read from an instance.
#[derive(Clone, Default)]
struct Store {
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
    strings: Vec<String>,
}

impl Store {
    /// Every value 0 (false, ""): the inputs of the first step under
    /// [`Initialization::ZeroInputs`].
    fn zero(&mut self) {
        self.reals.iter_mut().for_each(|x| *x = 0.0);
        self.ints.iter_mut().for_each(|x| *x = 0);
        self.bools.iter_mut().for_each(|x| *x = false);
        self.strings.iter_mut().for_each(String::clear);
    }
}

/// Where a recorded value is in the store.
#[derive(Clone, Copy, Debug)]
enum Rec {
    Real(usize),
    Int(usize),
    Bool(usize),
    Str(usize),
}

/// A built co-simulation: instances, resolved connections, buffers.
pub struct System {
    scenario: Scenario,
    slots: Vec<Slot>,
    store: Store,
    tables: Vec<Table>,
    table_values: Vec<f64>,
    table_texts: Vec<String>,
    record: Vec<Rec>,
    columns: Vec<Column>,
    row: Vec<f64>,
    /// The recorded String columns' values (empty when none is recorded).
    row_strings: Vec<String>,
    /// Instances in the order their initial values are exchanged (dependency order).
    init_order: Vec<usize>,
    /// Start time and step in integer nanoseconds (for [`TimeGrid::Nanoseconds`]).
    grid_ns: (i64, i64),
    monolithic: bool,
    /// Loaded FMUs by file (kept alive with the system).
    fmus: Vec<Arc<Fmu>>,
    /// The FMU file of each instance (`None` on the monolithic path).
    fmu_of: Vec<Option<PathBuf>>,
    /// The FMU files run in worker processes (`isolation`), each once.
    isolated_files: Vec<PathBuf>,
    initialized: bool,
    /// Set during a step when an instance asked to end the simulation: (instance, its last
    /// successful time).
    terminating: Option<(usize, f64)>,
    warnings: Vec<String>,
    warning_count: u64,
    last_run: RunStats,
    /// (`instance.variable`, slot in `table_values`) of each external input.
    externals: Vec<(String, usize, fmi2_import::VarType)>,
    /// The next communication point of interactive stepping ([`System::advance`]).
    cursor: u64,
}

impl System {
    /// The scenario this system was built from (with the metrics' variables added to its
    /// record list when built with [`BuildOptions::metrics`]).
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    /// The recorded columns.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }
    /// Whether the model crates are linked directly.
    pub fn is_monolithic(&self) -> bool {
        self.monolithic
    }
    /// The loaded FMU files.
    pub fn fmu_files(&self) -> Vec<PathBuf> {
        self.fmus.iter().map(|f| f.path().to_path_buf()).chain(self.isolated_files.iter().filter(|p| !self.fmus.iter().any(|f| f.path() == p.as_path())).cloned()).collect()
    }
    /// The FMU file of each instance (`None` on the monolithic path).
    pub fn instance_fmu_files(&self) -> &[Option<PathBuf>] {
        &self.fmu_of
    }
    /// Every parameter value the scenario sets, resolved: (instance index, the variable, its
    /// value in the variable's own unit), per instance and type.
    pub fn resolved_parameters(&self) -> Vec<(usize, &fmi2_import::VarInfo, ResolvedValue)> {
        let mut out = Vec::new();
        for (i, s) in self.slots.iter().enumerate() {
            let var = |vr: u32, ty: fmi2_import::VarType| {
                s.info.variables.iter().find(|v| v.vr == vr && v.ty == ty).expect("parameters were resolved by name")
            };
            let p = &s.params;
            use fmi2_import::VarType as T;
            out.extend(p.real.0.iter().zip(&p.real.1).map(|(&vr, &x)| (i, var(vr, T::Real), ResolvedValue::Real(x))));
            out.extend(p.int.0.iter().zip(&p.int.1).map(|(&vr, &x)| (i, var(vr, T::Integer), ResolvedValue::Integer(x))));
            out.extend(p.bool.0.iter().zip(&p.bool.1).map(|(&vr, &x)| (i, var(vr, T::Boolean), ResolvedValue::Boolean(x))));
            out.extend(
                p.string.0.iter().zip(&p.string.1).map(|(&vr, x)| (i, var(vr, T::String), ResolvedValue::String(x.clone()))),
            );
        }
        out
    }
    /// The model of each instance (name, model info).
    pub fn instances(&self) -> impl Iterator<Item = (&str, &ModelInfo)> {
        self.slots.iter().map(|s| (s.name.as_str(), &*s.info))
    }
    /// (instance name, model identifier) of each instance.
    pub fn models(&self) -> Vec<(String, String)> {
        self.instances().map(|(n, i)| (n.to_string(), i.model_identifier.clone())).collect()
    }
    /// Instances in the order initial values are exchanged (the dependency order of
    /// [`Initialization::Exchange`]).
    pub fn initialization_order(&self) -> Vec<&str> {
        self.init_order.iter().map(|&i| self.slots[i].name.as_str()).collect()
    }
    /// Statistics of the last run, also when it failed or was interrupted.
    pub fn last_run(&self) -> &RunStats {
        &self.last_run
    }
    /// Current value of a recorded column (after initialisation or a run).
    pub fn recorded_value(&mut self, column: usize) -> Option<f64> {
        self.fill_row();
        self.row.get(column).copied()
    }
    /// Location of the scenario's first line (for messages).
    pub fn location(&self) -> Location {
        Location { file: self.scenario.path.clone(), line: 0, key: String::new() }
    }
    /// `fmi2Reset` every instance so the system can run again (same parameters).
    pub fn reset(&mut self) -> crate::Result<()> {
        for s in &mut self.slots {
            s.slave.reset()?;
        }
        for t in &mut self.tables {
            t.cursor = 0;
        }
        self.initialized = false;
        Ok(())
    }

    /// Keep the warnings an instance logged with a call that returned `status`.
    fn note(&mut self, slot: usize, status: fmi2_import::Status) {
        if status == fmi2_import::Status::Warning {
            let lines = self.slots[slot].slave.take_log();
            for l in lines {
                self.warning_count += 1;
                if self.warnings.len() < MAX_WARNINGS {
                    self.warnings.push(format!("{}: {}", self.slots[slot].name, l.message));
                }
            }
        }
    }
}
