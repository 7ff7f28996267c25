//! The fixed-step co-simulation master.
//!
//! [`System::build`] resolves a [`Scenario`] against the models once: every name becomes a
//! value reference, every connection a pair of slots in preallocated buffers, every recorded
//! variable an index. [`System::run`] then steps with no allocation and no name lookup:
//!
//! - **Initialisation** (FMI 2.0 section 4.2.4): every instance gets `fmi2SetupExperiment`,
//!   its parameters and `fmi2EnterInitializationMode`; then, in `order`, each instance gets
//!   the inputs whose sources already left initialisation (connections from instances
//!   earlier in the order, input tables), leaves initialisation, and its outputs are read.
//!   Inputs whose source is later in the order keep their start value until the first step.
//! - **Stepping**, at `t_k = start_time + k * h` (an integer step count times h, so 240,000
//!   steps do not accumulate rounding):
//!   - Gauss-Seidel: for each instance in `order`: set its inputs from the latest values
//!     (outputs of instances earlier in this step's order are already at `t_k + h`), step it,
//!     read its outputs;
//!   - Jacobi: set every instance's inputs from the values at `t_k`, step all, read all.
//!
//!   Input tables are evaluated once per step at `t_k` (or at their `x` variable's value at
//!   `t_k`).
//! - Each `record.every` steps the recorded values go to the [`Observer`]s.
//!
//! Values are exchanged by value reference in one `fmi2Get*`/`fmi2Set*` call per instance and
//! type per step; outputs are read straight into a shared value store laid out so each
//! instance's outputs of one type are contiguous.

use crate::error::{Error, Location, Result};
use crate::fmu::Fmu;
use crate::model_info::{causality_name, type_name, ModelInfo, VarInfo};
use crate::paths;
use crate::scenario::{Algorithm, Interpolation, ParamValue, Scenario, VarRef};
use crate::slave::{linked_model_info, linked_slave, Slave};
use fmi2_export::{Causality, Status, VarType, Variability};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How to build a system.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    /// Directory of the `.fmu` files (see [`paths::fmu_dir`]).
    pub fmu_dir: PathBuf,
    /// Link the model crates directly instead of loading FMUs.
    pub monolithic: bool,
    /// Record the variables the metrics need too ([`crate::metrics::add_to_record`]).
    pub metrics: bool,
}

/// A recorded column.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// `instance.variable`.
    pub name: String,
    pub ty: VarType,
    pub unit: String,
}

/// Receives the recorded samples of a run.
pub trait Observer {
    /// Before the first sample.
    fn start(&mut self, columns: &[Column]) -> Result<()>;
    /// One sample: `values[i]` is column `i` (Integer and Boolean as exact f64).
    fn sample(&mut self, t: f64, values: &[f64]) -> Result<()>;
    /// After the last sample, also after a failed or interrupted run.
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}

/// Knobs of one run.
#[derive(Default)]
pub struct RunControl<'a> {
    /// Called about every 1024 steps with (steps done, total steps).
    pub progress: Option<&'a mut dyn FnMut(u64, u64)>,
    /// Checked about every 1024 steps; when set, the run stops with [`Error::Interrupted`].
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
}

/// Warnings kept per run.
pub const MAX_WARNINGS: usize = 50;

/// Where a value comes from when an input is set.
#[derive(Clone, Copy, Debug)]
enum Src {
    /// Store index of the type of the input, and the instance that produces it.
    Signal { index: usize, from: usize },
    /// Index into the evaluated table values.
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

#[derive(Default)]
struct Params {
    real: (Vec<u32>, Vec<f64>),
    int: (Vec<u32>, Vec<i32>),
    bool: (Vec<u32>, Vec<bool>),
    string: (Vec<u32>, Vec<String>),
}

struct Slot {
    name: String,
    slave: Box<dyn Slave>,
    info: Arc<ModelInfo>,
    params: Params,
    in_real: Inputs<f64>,
    in_int: Inputs<i32>,
    in_bool: Inputs<bool>,
    out_real: Outputs,
    out_int: Outputs,
    out_bool: Outputs,
}

/// The value store: every value that is read from an instance.
#[derive(Default)]
struct Store {
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
}

/// An input table (CSV), evaluated once per step.
struct Table {
    xs: Vec<f64>,
    /// Column-major values, one Vec per column.
    cols: Vec<Vec<f64>>,
    interpolation: Interpolation,
    /// Store index (Real) of the x variable; `None`: time.
    x: Option<usize>,
    period: Option<f64>,
    cursor: usize,
    /// Where this table's column values go in `table_values`.
    out_base: usize,
}

impl Table {
    fn eval(&mut self, x: f64, out: &mut [f64]) {
        let mut x = x;
        if let Some(p) = self.period {
            x = x.rem_euclid(p);
        }
        let n = self.xs.len();
        let (c, frac) = if n == 1 || x <= self.xs[0] {
            (0, 0.0)
        } else if x >= self.xs[n - 1] {
            (n - 1, 0.0)
        } else {
            // Move the cursor to the interval holding x (amortised O(1) for smooth x).
            let mut c = self.cursor.min(n - 2);
            while x < self.xs[c] {
                c -= 1;
            }
            while x >= self.xs[c + 1] {
                c += 1;
            }
            self.cursor = c;
            (c, (x - self.xs[c]) / (self.xs[c + 1] - self.xs[c]))
        };
        for (o, col) in out.iter_mut().zip(&self.cols) {
            *o = match self.interpolation {
                Interpolation::Hold => col[c],
                Interpolation::Linear if frac == 0.0 => col[c],
                Interpolation::Linear => col[c] + frac * (col[c + 1] - col[c]),
            };
        }
    }
}

/// Where a recorded value is in the store.
#[derive(Clone, Copy, Debug)]
enum Rec {
    Real(usize),
    Int(usize),
    Bool(usize),
}

/// A built co-simulation: instances, resolved connections, buffers.
pub struct System {
    scenario: Scenario,
    slots: Vec<Slot>,
    store: Store,
    tables: Vec<Table>,
    table_values: Vec<f64>,
    record: Vec<Rec>,
    columns: Vec<Column>,
    row: Vec<f64>,
    monolithic: bool,
    /// Loaded FMUs by file (kept alive with the system).
    fmus: Vec<Arc<Fmu>>,
    initialized: bool,
    warnings: Vec<String>,
    warning_count: u64,
    last_run: RunStats,
}

fn unknown_variable(r: &VarRef, info: &ModelInfo) -> Error {
    Error::UnknownVariable {
        at: r.at.clone(),
        instance: r.instance.clone(),
        variable: r.variable.clone(),
        model: info.model_identifier.clone(),
        hint: info.hint(&r.variable),
    }
}

/// Collects, per instance and type, the value references to read, deduplicated, in the
/// order first needed.
#[derive(Default)]
struct Needs {
    real: Vec<Vec<u32>>,
    int: Vec<Vec<u32>>,
    bool: Vec<Vec<u32>>,
}

impl Needs {
    fn add(&mut self, inst: usize, ty: VarType, vr: u32) {
        let v = match ty {
            VarType::Real => &mut self.real[inst],
            VarType::Integer => &mut self.int[inst],
            VarType::Boolean => &mut self.bool[inst],
            VarType::String => return,
        };
        if !v.contains(&vr) {
            v.push(vr);
        }
    }
}

impl System {
    /// Resolve a scenario: load (or link) the models, check every parameter, connection,
    /// input table and recorded variable, instantiate every instance.
    pub fn build(scenario: &Scenario, opts: &BuildOptions) -> Result<System> {
        let n = scenario.instances.len();
        // 1. models
        let mut infos: Vec<Arc<ModelInfo>> = Vec::with_capacity(n);
        let mut fmus: Vec<Arc<Fmu>> = Vec::new();
        let mut fmu_of: Vec<Option<Arc<Fmu>>> = Vec::with_capacity(n);
        let mut loaded: HashMap<PathBuf, (Arc<Fmu>, Arc<ModelInfo>)> = HashMap::new();
        for decl in &scenario.instances {
            if opts.monolithic {
                let id = Path::new(&decl.fmu)
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let info = linked_model_info(&id)
                    .ok_or_else(|| Error::UnknownModel { at: decl.at.clone(), model: id.clone() })?;
                infos.push(Arc::new(info));
                fmu_of.push(None);
            } else {
                let path = paths::resolve_fmu(&decl.fmu, &scenario.path, &opts.fmu_dir, &decl.at)?;
                let key = std::fs::canonicalize(&path).unwrap_or(path.clone());
                let (fmu, info) = match loaded.get(&key) {
                    Some(x) => x.clone(),
                    None => {
                        let fmu = Fmu::open(&path)?;
                        let info = Arc::new(fmu.info().clone());
                        fmus.push(fmu.clone());
                        loaded.insert(key, (fmu.clone(), info.clone()));
                        (fmu, info)
                    }
                };
                infos.push(info);
                fmu_of.push(Some(fmu));
            }
        }
        let with_metrics;
        let scenario: &Scenario = if opts.metrics {
            let mut s = scenario.clone();
            let refs: Vec<&ModelInfo> = infos.iter().map(|a| &**a).collect();
            crate::metrics::add_to_record(&mut s, &refs);
            with_metrics = s;
            &with_metrics
        } else {
            scenario
        };
        let inst = |name: &str| scenario.instance_index(name).expect("instance names were checked when parsing");
        let var = |r: &VarRef| -> Result<(usize, VarInfo)> {
            let i = inst(&r.instance);
            let v = infos[i].find(&r.variable).ok_or_else(|| unknown_variable(r, &infos[i]))?;
            Ok((i, v.clone()))
        };

        // 2. parameters
        let mut params: Vec<Params> = (0..n).map(|_| Params::default()).collect();
        for p in &scenario.parameters {
            let (i, v) = var(&p.target)?;
            if !matches!(v.causality, Causality::Parameter | Causality::Input) || v.variability == Variability::Constant {
                return Err(Error::Causality {
                    at: p.target.at.clone(),
                    variable: p.target.to_string(),
                    causality: format!("a {} {} variable", v.variability.xml_name(), causality_name(v.causality)),
                    why: "only parameters (and start values of inputs) can be set in [parameters]".into(),
                });
            }
            let bad = |message: String| Error::BadValue { at: p.value_at.clone(), variable: p.target.to_string(), message };
            let pp = &mut params[i];
            match (v.ty, &p.value) {
                (VarType::Real, value) => {
                    let x = match value {
                        ParamValue::Real(x, None) => *x,
                        ParamValue::Real(x, Some(u)) => convert(&infos[i], &v, *x, u, p)?,
                        ParamValue::Integer(k) => *k as f64,
                        ParamValue::Text(s) => match crate::scenario::parse_quantity(s) {
                            Some((x, None)) => x,
                            Some((x, Some(u))) => convert(&infos[i], &v, x, &u, p)?,
                            None => {
                                return Err(bad(format!(
                                    "\"{s}\" is not a number or \"<number> <unit>\" (accepted units: {})",
                                    infos[i].accepted_units(&v)
                                )))
                            }
                        },
                        ParamValue::Boolean(b) => return Err(bad(format!("{b} is a boolean, the variable is Real"))),
                    };
                    if !x.is_finite() {
                        return Err(bad(format!("{x} is not a finite number")));
                    }
                    pp.real.0.push(v.vr);
                    pp.real.1.push(x);
                }
                (VarType::Integer, ParamValue::Integer(k)) => {
                    let k = i32::try_from(*k).map_err(|_| bad(format!("{k} does not fit a 32-bit Integer")))?;
                    pp.int.0.push(v.vr);
                    pp.int.1.push(k);
                }
                (VarType::Integer, other) => {
                    return Err(bad(format!("the variable is an Integer; {} is not an integer", show(other))))
                }
                (VarType::Boolean, ParamValue::Boolean(b)) => {
                    pp.bool.0.push(v.vr);
                    pp.bool.1.push(*b);
                }
                (VarType::Boolean, other) => {
                    return Err(bad(format!("the variable is a Boolean; write true or false, not {}", show(other))))
                }
                (VarType::String, ParamValue::Text(s)) => {
                    pp.string.0.push(v.vr);
                    pp.string.1.push(s.clone());
                }
                (VarType::String, other) => {
                    return Err(bad(format!("the variable is a String; write it in quotes, not {}", show(other))))
                }
            }
        }

        // 3. connections, table inputs, records: collect what to read and what to set.
        let mut needs = Needs { real: vec![vec![]; n], int: vec![vec![]; n], bool: vec![vec![]; n] };
        // (to instance, to var, source description)
        enum PendingSrc {
            Signal(usize, VarType, u32),
            Table(usize),
        }
        let mut pending: Vec<(usize, VarInfo, PendingSrc)> = Vec::new();
        let mut set_by: HashMap<(usize, u32), String> = HashMap::new();
        for c in &scenario.connections {
            let (fi, fv) = var(&c.from)?;
            let (ti, tv) = var(&c.to)?;
            if fv.causality == Causality::Input {
                return Err(Error::Causality {
                    at: c.from.at.clone(),
                    variable: c.from.to_string(),
                    causality: "an input".into(),
                    why: "a connection goes from an output (or a parameter) to an input".into(),
                });
            }
            if tv.causality != Causality::Input {
                return Err(Error::Causality {
                    at: c.to.at.clone(),
                    variable: c.to.to_string(),
                    causality: format!("a {}", causality_name(tv.causality)),
                    why: "a connection must end at an input".into(),
                });
            }
            if fv.ty != tv.ty || fv.ty == VarType::String {
                return Err(Error::TypeMismatch {
                    at: c.to.at.clone(),
                    from: c.from.to_string(),
                    from_type: type_name(fv.ty),
                    to: c.to.to_string(),
                    to_type: type_name(tv.ty),
                });
            }
            if let Some(prev) = set_by.insert((ti, tv.vr), c.from.to_string()) {
                return Err(Error::Scenario {
                    at: c.to.at.clone(),
                    message: format!("{} is already driven by {prev}; an input takes one source", c.to),
                });
            }
            needs.add(fi, fv.ty, fv.vr);
            pending.push((ti, tv, PendingSrc::Signal(fi, fv.ty, fv.vr)));
        }
        let mut tables = Vec::new();
        let mut table_values_len = 0;
        let mut table_x: Vec<Option<(usize, u32)>> = Vec::new();
        for decl in &scenario.inputs {
            let (xs, mut cols) = read_table(decl)?;
            let x = match &decl.x {
                None => None,
                Some(r) => {
                    let (i, v) = var(r)?;
                    if v.ty != VarType::Real {
                        return Err(Error::TypeMismatch {
                            at: r.at.clone(),
                            from: r.to_string(),
                            from_type: type_name(v.ty),
                            to: "an input table's x".into(),
                            to_type: "Real",
                        });
                    }
                    needs.add(i, VarType::Real, v.vr);
                    Some((i, v.vr))
                }
            };
            for (k, (col, target, unit)) in decl.columns.iter().enumerate() {
                let (ti, tv) = var(target)?;
                if tv.causality != Causality::Input {
                    return Err(Error::Causality {
                        at: target.at.clone(),
                        variable: target.to_string(),
                        causality: format!("a {}", causality_name(tv.causality)),
                        why: "an input table drives inputs only".into(),
                    });
                }
                if tv.ty == VarType::String {
                    return Err(Error::TypeMismatch {
                        at: target.at.clone(),
                        from: format!("column '{col}'"),
                        from_type: "Real",
                        to: target.to_string(),
                        to_type: "String",
                    });
                }
                if let Some(u) = unit {
                    let factor = infos[ti].to_declared_unit(&tv, 1.0, u);
                    let zero = infos[ti].to_declared_unit(&tv, 0.0, u);
                    match (factor, zero) {
                        (Ok(a), Ok(b)) => cols[k].iter_mut().for_each(|x| *x = b + (a - b) * *x),
                        (Err(e), _) | (_, Err(e)) => {
                            return Err(Error::BadUnit {
                                at: decl.at.clone(),
                                variable: target.to_string(),
                                unit: u.clone(),
                                declared: tv.unit.clone(),
                                accepted: e.accepted,
                            })
                        }
                    }
                }
                if let Some(prev) = set_by.insert((ti, tv.vr), format!("column '{col}' of {}", decl.file.display())) {
                    return Err(Error::Scenario {
                        at: target.at.clone(),
                        message: format!("{target} is already driven by {prev}; an input takes one source"),
                    });
                }
                pending.push((ti, tv, PendingSrc::Table(table_values_len + k)));
            }
            let ncols = cols.len();
            tables.push(Table {
                xs,
                cols,
                interpolation: decl.interpolation,
                x: None,
                period: decl.period,
                cursor: 0,
                out_base: table_values_len,
            });
            table_x.push(x);
            table_values_len += ncols;
        }
        let mut columns = Vec::new();
        let mut rec_pending = Vec::new();
        for r in &scenario.record.variables {
            let (i, v) = var(r)?;
            if v.ty == VarType::String {
                return Err(Error::TypeMismatch {
                    at: r.at.clone(),
                    from: r.to_string(),
                    from_type: "String",
                    to: "a recorded column".into(),
                    to_type: "Real, Integer or Boolean",
                });
            }
            needs.add(i, v.ty, v.vr);
            columns.push(Column { name: r.to_string(), ty: v.ty, unit: v.unit.clone() });
            rec_pending.push((i, v.ty, v.vr));
        }

        // 4. store layout: instance i's outputs of one type are contiguous.
        let mut outs: Vec<[Outputs; 3]> = Vec::with_capacity(n);
        let (mut nr, mut ni, mut nb) = (0, 0, 0);
        for i in 0..n {
            let o = [
                Outputs { vrs: needs.real[i].clone(), base: nr },
                Outputs { vrs: needs.int[i].clone(), base: ni },
                Outputs { vrs: needs.bool[i].clone(), base: nb },
            ];
            nr += o[0].vrs.len();
            ni += o[1].vrs.len();
            nb += o[2].vrs.len();
            outs.push(o);
        }
        let index_of = |outs: &Vec<[Outputs; 3]>, i: usize, ty: VarType, vr: u32| -> usize {
            let o = &outs[i][match ty {
                VarType::Real => 0,
                VarType::Integer => 1,
                _ => 2,
            }];
            o.base + o.vrs.iter().position(|&x| x == vr).expect("every needed value was registered")
        };
        for (t, x) in tables.iter_mut().zip(&table_x) {
            t.x = x.map(|(i, vr)| index_of(&outs, i, VarType::Real, vr));
        }
        let record: Vec<Rec> = rec_pending
            .iter()
            .map(|&(i, ty, vr)| {
                let k = index_of(&outs, i, ty, vr);
                match ty {
                    VarType::Real => Rec::Real(k),
                    VarType::Integer => Rec::Int(k),
                    _ => Rec::Bool(k),
                }
            })
            .collect();

        // 5. instances
        let mut slots = Vec::with_capacity(n);
        for (i, ((decl, o), p)) in scenario.instances.iter().zip(outs).zip(params).enumerate() {
            let slave: Box<dyn Slave> = match &fmu_of[i] {
                Some(fmu) => Box::new(fmu.instantiate(&decl.name)?),
                None => linked_slave(&infos[i].model_identifier, &decl.name).expect("model checked above"),
            };
            let [out_real, out_int, out_bool] = o;
            slots.push(Slot {
                name: decl.name.clone(),
                slave,
                info: infos[i].clone(),
                params: p,
                in_real: Inputs::default(),
                in_int: Inputs::default(),
                in_bool: Inputs::default(),
                out_real,
                out_int,
                out_bool,
            });
        }
        for (ti, tv, src) in pending {
            let s = match src {
                PendingSrc::Signal(fi, ty, vr) => Src::Signal { index: index_of_slots(&slots, fi, ty, vr), from: fi },
                PendingSrc::Table(k) => Src::Table(k),
            };
            let slot = &mut slots[ti];
            match tv.ty {
                VarType::Real => {
                    slot.in_real.vrs.push(tv.vr);
                    slot.in_real.src.push(s);
                    slot.in_real.buf.push(0.0);
                }
                VarType::Integer => {
                    slot.in_int.vrs.push(tv.vr);
                    slot.in_int.src.push(s);
                    slot.in_int.buf.push(0);
                }
                VarType::Boolean => {
                    slot.in_bool.vrs.push(tv.vr);
                    slot.in_bool.src.push(s);
                    slot.in_bool.buf.push(false);
                }
                VarType::String => unreachable!("rejected above"),
            }
        }
        Ok(System {
            scenario: scenario.clone(),
            slots,
            store: Store { reals: vec![0.0; nr], ints: vec![0; ni], bools: vec![false; nb] },
            tables,
            table_values: vec![0.0; table_values_len],
            row: vec![0.0; record.len()],
            record,
            columns,
            monolithic: opts.monolithic,
            fmus,
            initialized: false,
            warnings: Vec::new(),
            warning_count: 0,
            last_run: RunStats::default(),
        })
    }

    /// The scenario this system was built from.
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
        self.fmus.iter().map(|f| f.path().to_path_buf()).collect()
    }
    /// The model of each instance (name, model info).
    pub fn instances(&self) -> impl Iterator<Item = (&str, &ModelInfo)> {
        self.slots.iter().map(|s| (s.name.as_str(), &*s.info))
    }

    fn note(&mut self, slot: usize, status: Status) {
        if status == Status::Warning {
            let lines = self.slots[slot].slave.take_log();
            for l in lines {
                self.warning_count += 1;
                if self.warnings.len() < MAX_WARNINGS {
                    self.warnings.push(format!("{}: {}", self.slots[slot].name, l.message));
                }
            }
        }
    }

    /// Initialise every instance (see the module documentation); the outputs at the start
    /// time are then in the store.
    pub fn initialize(&mut self) -> Result<()> {
        let (t0, stop) = (self.scenario.start_time, self.scenario.start_time + self.scenario.steps as f64 * self.scenario.step);
        for i in 0..self.slots.len() {
            let s = &mut self.slots[i];
            let mut st = s.slave.setup_experiment(t0, Some(stop))?;
            let p = &s.params;
            st = st.max(s.slave.set_real(&p.real.0, &p.real.1)?);
            st = st.max(s.slave.set_integer(&p.int.0, &p.int.1)?);
            st = st.max(s.slave.set_boolean(&p.bool.0, &p.bool.1)?);
            let strs: Vec<&str> = p.string.1.iter().map(String::as_str).collect();
            st = st.max(s.slave.set_string(&p.string.0, &strs)?);
            st = st.max(s.slave.enter_initialization_mode()?);
            self.note(i, st);
        }
        self.eval_tables(t0, None);
        let mut exited = vec![false; self.slots.len()];
        for k in 0..self.scenario.order.len() {
            let i = self.scenario.order[k];
            // Inputs whose sources are available: tables (indexed by time, or by a variable
            // of an instance that already left initialisation) and instances before this one.
            self.eval_tables(t0, Some(&exited));
            let st = self.apply_inputs(i, Some(&exited))?;
            self.note(i, st);
            let st = self.slots[i].slave.exit_initialization_mode()?;
            self.note(i, st);
            let st = self.fetch_outputs(i)?;
            self.note(i, st);
            exited[i] = true;
        }
        self.initialized = true;
        Ok(())
    }

    /// Evaluate the input tables at time `t` (or at their x variable). During
    /// initialisation (`exited` given) a table whose x instance has not left initialisation
    /// yet keeps its previous values.
    fn eval_tables(&mut self, t: f64, exited: Option<&[bool]>) {
        for tb in &mut self.tables {
            let n = tb.cols.len();
            let out = &mut self.table_values[tb.out_base..tb.out_base + n];
            match tb.x {
                None => tb.eval(t, out),
                Some(k) => {
                    if let Some(ex) = exited {
                        // The x variable's instance: find it by its store range.
                        let owner = self.slots.iter().position(|s| k >= s.out_real.base && k < s.out_real.base + s.out_real.vrs.len());
                        if owner.is_some_and(|o| !ex[o]) {
                            continue;
                        }
                    }
                    tb.eval(self.store.reals[k], out)
                }
            }
        }
    }

    /// Gather and set instance `i`'s inputs (all of them, or during initialisation only
    /// those whose source is available).
    fn apply_inputs(&mut self, i: usize, exited: Option<&[bool]>) -> Result<Status> {
        let store = &self.store;
        let tv = &self.table_values;
        let slot = &mut self.slots[i];
        let mut st = Status::Ok;
        if let Some(ex) = exited {
            // Initialisation: set the available ones one by one (allocation is fine here).
            let avail = |s: &Src| match s {
                Src::Signal { from, .. } => ex[*from],
                Src::Table(_) => true,
            };
            for (k, s) in slot.in_real.src.iter().enumerate() {
                if avail(s) {
                    let v = match *s {
                        Src::Signal { index, .. } => store.reals[index],
                        Src::Table(j) => tv[j],
                    };
                    st = st.max(slot.slave.set_real(&slot.in_real.vrs[k..k + 1], &[v])?);
                }
            }
            for (k, s) in slot.in_int.src.iter().enumerate() {
                if avail(s) {
                    let v = match *s {
                        Src::Signal { index, .. } => store.ints[index],
                        Src::Table(j) => tv[j].round() as i32,
                    };
                    st = st.max(slot.slave.set_integer(&slot.in_int.vrs[k..k + 1], &[v])?);
                }
            }
            for (k, s) in slot.in_bool.src.iter().enumerate() {
                if avail(s) {
                    let v = match *s {
                        Src::Signal { index, .. } => store.bools[index],
                        Src::Table(j) => tv[j] != 0.0,
                    };
                    st = st.max(slot.slave.set_boolean(&slot.in_bool.vrs[k..k + 1], &[v])?);
                }
            }
            return Ok(st);
        }
        if !slot.in_real.vrs.is_empty() {
            for (b, s) in slot.in_real.buf.iter_mut().zip(&slot.in_real.src) {
                *b = match *s {
                    Src::Signal { index, .. } => store.reals[index],
                    Src::Table(j) => tv[j],
                };
            }
            st = st.max(slot.slave.set_real(&slot.in_real.vrs, &slot.in_real.buf)?);
        }
        if !slot.in_int.vrs.is_empty() {
            for (b, s) in slot.in_int.buf.iter_mut().zip(&slot.in_int.src) {
                *b = match *s {
                    Src::Signal { index, .. } => store.ints[index],
                    Src::Table(j) => tv[j].round() as i32,
                };
            }
            st = st.max(slot.slave.set_integer(&slot.in_int.vrs, &slot.in_int.buf)?);
        }
        if !slot.in_bool.vrs.is_empty() {
            for (b, s) in slot.in_bool.buf.iter_mut().zip(&slot.in_bool.src) {
                *b = match *s {
                    Src::Signal { index, .. } => store.bools[index],
                    Src::Table(j) => tv[j] != 0.0,
                };
            }
            st = st.max(slot.slave.set_boolean(&slot.in_bool.vrs, &slot.in_bool.buf)?);
        }
        Ok(st)
    }

    /// Read instance `i`'s needed values into the store.
    #[inline]
    fn fetch_outputs(&mut self, i: usize) -> Result<Status> {
        let slot = &mut self.slots[i];
        let mut st = Status::Ok;
        let o = &slot.out_real;
        if !o.vrs.is_empty() {
            st = st.max(slot.slave.get_real(&o.vrs, &mut self.store.reals[o.base..o.base + o.vrs.len()])?);
        }
        let o = &slot.out_int;
        if !o.vrs.is_empty() {
            st = st.max(slot.slave.get_integer(&o.vrs, &mut self.store.ints[o.base..o.base + o.vrs.len()])?);
        }
        let o = &slot.out_bool;
        if !o.vrs.is_empty() {
            st = st.max(slot.slave.get_boolean(&o.vrs, &mut self.store.bools[o.base..o.base + o.vrs.len()])?);
        }
        Ok(st)
    }

    fn fill_row(&mut self) {
        for (r, x) in self.record.iter().zip(self.row.iter_mut()) {
            *x = match *r {
                Rec::Real(k) => self.store.reals[k],
                Rec::Int(k) => self.store.ints[k] as f64,
                Rec::Bool(k) => self.store.bools[k] as i32 as f64,
            };
        }
    }

    /// One communication step from `t` (Gauss-Seidel or Jacobi).
    #[inline]
    fn step(&mut self, t: f64, h: f64) -> Result<()> {
        if !self.tables.is_empty() {
            self.eval_tables(t, None);
        }
        match self.scenario.algorithm {
            Algorithm::GaussSeidel => {
                for k in 0..self.scenario.order.len() {
                    let i = self.scenario.order[k];
                    let mut st = self.apply_inputs(i, None)?;
                    st = st.max(self.slots[i].slave.do_step(t, h)?);
                    st = st.max(self.fetch_outputs(i)?);
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                }
            }
            Algorithm::Jacobi => {
                for i in 0..self.slots.len() {
                    let st = self.apply_inputs(i, None)?;
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                }
                for i in 0..self.slots.len() {
                    let st = self.slots[i].slave.do_step(t, h)?;
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                }
                for i in 0..self.slots.len() {
                    let st = self.fetch_outputs(i)?;
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                }
            }
        }
        Ok(())
    }

    /// Time of the end of communication step `k` (exact integer bookkeeping).
    #[inline]
    pub fn time_at(&self, k: u64) -> f64 {
        self.scenario.start_time + k as f64 * self.scenario.step
    }

    /// Initialise (unless done) and run to the stop time, giving every `record.every`-th
    /// sample (and the one at the start time) to the observers. A failure or interruption
    /// still calls `finish` on every observer, so what was recorded stays on disk.
    pub fn run(&mut self, observers: &mut [&mut dyn Observer], mut control: RunControl) -> Result<RunStats> {
        let wall = Instant::now();
        let mut stats = RunStats::default();
        for o in observers.iter_mut() {
            o.start(&self.columns)?;
        }
        let r = self.run_inner(observers, &mut control, &mut stats);
        let mut fin = Ok(());
        for o in observers.iter_mut() {
            let f = o.finish();
            if fin.is_ok() {
                fin = f;
            }
        }
        stats.wall_time = wall.elapsed();
        stats.warnings = std::mem::take(&mut self.warnings);
        stats.warning_count = std::mem::take(&mut self.warning_count);
        self.last_run = stats.clone();
        r?;
        fin?;
        Ok(stats)
    }

    fn run_inner(
        &mut self,
        observers: &mut [&mut dyn Observer],
        control: &mut RunControl,
        stats: &mut RunStats,
    ) -> Result<()> {
        if !self.initialized {
            self.initialize()?;
        }
        let h = self.scenario.step;
        let n = self.scenario.steps;
        let every = self.scenario.record.every.max(1);
        stats.time = self.time_at(0);
        self.fill_row();
        for o in observers.iter_mut() {
            o.sample(stats.time, &self.row)?;
        }
        stats.samples += 1;
        for k in 0..n {
            if k % 1024 == 0 && k > 0 {
                if let Some(p) = control.progress.as_mut() {
                    p(k, n);
                }
                if control.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                    return Err(Error::Interrupted { time: stats.time });
                }
            }
            let t = self.time_at(k);
            self.step(t, h)?;
            stats.steps = k + 1;
            stats.time = self.time_at(k + 1);
            if (k + 1) % every == 0 {
                self.fill_row();
                for o in observers.iter_mut() {
                    o.sample(stats.time, &self.row)?;
                }
                stats.samples += 1;
            }
        }
        if let Some(p) = control.progress.as_mut() {
            p(n, n);
        }
        for i in 0..self.slots.len() {
            let st = self.slots[i].slave.terminate()?;
            self.note(i, st);
        }
        Ok(())
    }

    /// Statistics of the last run, also when it failed or was interrupted.
    pub fn last_run(&self) -> &RunStats {
        &self.last_run
    }

    /// `fmi2Reset` every instance so the system can run again (same parameters).
    pub fn reset(&mut self) -> Result<()> {
        for s in &mut self.slots {
            s.slave.reset()?;
        }
        for t in &mut self.tables {
            t.cursor = 0;
        }
        self.initialized = false;
        Ok(())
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
}

fn index_of_slots(slots: &[Slot], i: usize, ty: VarType, vr: u32) -> usize {
    let o = match ty {
        VarType::Real => &slots[i].out_real,
        VarType::Integer => &slots[i].out_int,
        _ => &slots[i].out_bool,
    };
    o.base + o.vrs.iter().position(|&x| x == vr).expect("every connection source was registered")
}

fn show(v: &ParamValue) -> String {
    match v {
        ParamValue::Real(x, None) => format!("{x:?}"),
        ParamValue::Real(x, Some(u)) => format!("\"{x} {u}\""),
        ParamValue::Integer(k) => k.to_string(),
        ParamValue::Boolean(b) => b.to_string(),
        ParamValue::Text(s) => format!("\"{s}\""),
    }
}

fn convert(info: &ModelInfo, v: &VarInfo, x: f64, unit: &str, p: &crate::scenario::ParameterDecl) -> Result<f64> {
    info.to_declared_unit(v, x, unit).map_err(|e| Error::BadUnit {
        at: p.value_at.clone(),
        variable: p.target.to_string(),
        unit: unit.to_string(),
        declared: v.unit.clone(),
        accepted: e.accepted,
    })
}

/// Read an input table: the x column and the named columns, as numbers; x strictly
/// increasing.
fn read_table(decl: &crate::scenario::InputDecl) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let err = |message: String| Error::InputTable { at: decl.at.clone(), file: decl.file.clone(), message };
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(&decl.file)
        .map_err(|e| err(format!("cannot open it: {e}")))?;
    let headers = rdr.headers().map_err(|e| err(format!("cannot read its header: {e}")))?.clone();
    let col = |name: &str| -> Result<usize> {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            err(format!("no column '{name}' (columns: {})", headers.iter().collect::<Vec<_>>().join(", ")))
        })
    };
    let xi = col(&decl.x_column)?;
    let idx: Vec<usize> = decl.columns.iter().map(|c| col(&c.0)).collect::<Result<_>>()?;
    let mut xs = Vec::new();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); idx.len()];
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| err(format!("row {}: {e}", row + 2)))?;
        let num = |i: usize, name: &str| -> Result<f64> {
            let s = rec.get(i).unwrap_or("");
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| err(format!("line {}: column '{name}': \"{s}\" is not a finite number", row + 2)))
        };
        let x = num(xi, &decl.x_column)?;
        if let Some(&last) = xs.last() {
            if x <= last {
                return Err(err(format!(
                    "line {}: column '{}' must increase strictly ({x} after {last})",
                    row + 2,
                    decl.x_column
                )));
            }
        }
        xs.push(x);
        for (c, (&i, decl_col)) in idx.iter().zip(&decl.columns).enumerate() {
            cols[c].push(num(i, &decl_col.0)?);
        }
    }
    if xs.is_empty() {
        return Err(err("it has no data rows".into()));
    }
    Ok((xs, cols))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_step_count_time_does_not_drift() {
        // 20 minutes at 5 ms: t_k = k * h is within one rounding of the exact k/200, where
        // accumulating t += h drifts by orders of magnitude more.
        let h = 0.005;
        let mut acc = 0.0;
        let mut worst: f64 = 0.0;
        for k in 1..=240_000u64 {
            acc += h;
            let t = k as f64 * h;
            let exact = k as f64 / 200.0;
            assert!((t - exact).abs() <= exact * f64::EPSILON, "k={k}");
            worst = worst.max((acc - exact).abs());
        }
        assert_eq!(240_000f64 * h, 1200.0);
        assert!(worst > 1e-10, "accumulation drifts ({worst}), the step count does not");
    }

    fn table(interp: Interpolation, period: Option<f64>) -> Table {
        Table {
            xs: vec![0.0, 1.0, 3.0],
            cols: vec![vec![0.0, 10.0, 30.0], vec![1.0, 1.0, -1.0]],
            interpolation: interp,
            x: None,
            period,
            cursor: 0,
            out_base: 0,
        }
    }

    #[test]
    fn table_linear_hold_clamp_period_and_cursor_moving_back() {
        let mut t = table(Interpolation::Linear, None);
        let mut o = [0.0; 2];
        t.eval(0.5, &mut o);
        assert_eq!(o, [5.0, 1.0]);
        t.eval(2.0, &mut o);
        assert_eq!(o, [20.0, 0.0]);
        t.eval(0.25, &mut o); // backwards
        assert_eq!(o, [2.5, 1.0]);
        t.eval(-1.0, &mut o);
        assert_eq!(o, [0.0, 1.0]);
        t.eval(7.0, &mut o);
        assert_eq!(o, [30.0, -1.0]);
        let mut t = table(Interpolation::Hold, None);
        t.eval(2.9, &mut o);
        assert_eq!(o, [10.0, 1.0]);
        t.eval(1.0, &mut o);
        assert_eq!(o, [10.0, 1.0]);
        let mut t = table(Interpolation::Linear, Some(4.0));
        t.eval(4.5, &mut o);
        assert_eq!(o, [5.0, 1.0]);
        t.eval(-3.5, &mut o);
        assert_eq!(o, [5.0, 1.0]);
    }
}
