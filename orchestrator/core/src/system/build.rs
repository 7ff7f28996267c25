//! Building a [`System`] from a [`Scenario`]: resolve, instantiate, connect (phases 1-3 of
//! the [module documentation](super)).

use super::table::{read_table, ColumnKind, Table};
use super::models::Models;
use super::{BuildOptions, Inputs, Outputs, Params, Rec, Slot, Src, Store, System};
use crate::error::{Error, Result};
use crate::observe::Column;
use crate::scenario::{InputDecl, Scenario};
use crate::values::{clip, Override, ParamValue, VarRef};
use fmi2_import::model_info::{causality_name, type_name};
use crate::Num;
use fmi2_import::{Causality, ModelInfo, Slave, VarInfo, VarType, Variability};
use std::collections::HashMap;

impl System {
    /// Resolve a scenario against its models, instantiate every instance and lay out the
    /// buffers the master steps with. Every name, unit, type and causality is checked before
    /// anything is instantiated; the errors name the scenario file, line and key.
    pub fn build(scenario: &Scenario, opts: &BuildOptions) -> Result<System> {
        let models = Models::resolve(scenario, opts)?;
        // every parameter's variable, before the scenario is copied: the first unknown one of
        // a million is named at once
        for p in &scenario.parameters {
            models.find(scenario, &p.target)?;
        }
        let scenario = if opts.metrics { models.with_metric_variables(scenario) } else { scenario.clone() };
        let plan = Plan::resolve(&scenario, &models)?;
        let slaves = models.instantiate(&scenario)?;
        Ok(System::connect(scenario, models, plan, slaves, opts.monolithic))
    }
}

impl System {
    /// The same system with other parameter values: `parameters` replaces the scenario's
    /// whole `[parameters]` list (resolved, typed, converted and range-checked exactly as
    /// [`System::build`] does; on an error the system is left as it was), then every instance is
    /// `fmi2Reset` (FMI 2.0 section 4.2.4: back to the instantiated state, every variable at
    /// its start value) and the new values are set at the next [`System::initialize`]. The
    /// instances, connections, tables and recorded variables stay as built, so no FMU is
    /// unpacked, loaded or instantiated again: a sweep or optimisation worker builds once and
    /// reparameterises for every later point.
    pub fn reparameterise(&mut self, parameters: &[Override]) -> Result<()> {
        let models = Models {
            infos: self.slots.iter().map(|s| s.info.clone()).collect(),
            fmu_of: vec![None; self.slots.len()],
            fmus: Vec::new(),
            isolated: vec![None; self.slots.len()],
        };
        let mut plan = Plan::empty(self.slots.len());
        for p in parameters {
            plan.parameter(&self.scenario, &models, p)?;
        }
        self.reset()?;
        for (s, params) in self.slots.iter_mut().zip(plan.params) {
            s.params = params;
        }
        self.scenario.parameters = parameters.to_vec();
        Ok(())
    }
}

/// "a parameter", "an input", "an output".
fn with_article(word: &str) -> String {
    let vowel = word.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {word}", if vowel { "an" } else { "a" })
}

// ----- 1. resolve: every name of the scenario -----

/// Where an input's value comes from, before the store is laid out.
enum PendingSrc {
    /// (instance, type, value reference) of the output (or parameter) it is connected to.
    Signal(usize, VarType, u32),
    /// Numeric column `k` of all tables' values.
    Table(usize),
    /// Text column `k` of all tables' texts.
    Text(usize),
}

/// Everything the scenario names, resolved to value references and checked.
struct Plan {
    params: Vec<Params>,
    /// Per instance and type: the value references to read after each step, deduplicated,
    /// in the order first needed.
    needs: Needs,
    /// (instance, input, source) of every driven input.
    inputs: Vec<(usize, VarInfo, PendingSrc)>,
    /// Each table with the (instance, value reference) of its x variable, if any.
    tables: Vec<(Table, Option<(usize, u32)>)>,
    table_values: usize,
    table_texts: usize,
    /// (from, to) instances of every connection whose source's initial value depends on the
    /// source's inputs: `from` must be initialised before `to`.
    init_edges: Vec<(usize, usize)>,
    /// (instance, type, value reference) of each recorded column.
    record: Vec<(usize, VarType, u32)>,
    columns: Vec<Column>,
    /// (`instance.variable`, slot in the table values, type) of each external input.
    externals: Vec<(String, usize, VarType)>,
}

#[derive(Default)]
struct Needs {
    real: Vec<Vec<u32>>,
    int: Vec<Vec<u32>>,
    bool: Vec<Vec<u32>>,
    string: Vec<Vec<u32>>,
}

impl Needs {
    fn new(n: usize) -> Needs {
        Needs { real: vec![vec![]; n], int: vec![vec![]; n], bool: vec![vec![]; n], string: vec![vec![]; n] }
    }
    fn add(&mut self, inst: usize, ty: VarType, vr: u32) {
        let v = match ty {
            VarType::Real => &mut self.real[inst],
            VarType::Integer => &mut self.int[inst],
            VarType::Boolean => &mut self.bool[inst],
            VarType::String => &mut self.string[inst],
        };
        if !v.contains(&vr) {
            v.push(vr);
        }
    }
}

impl Plan {
    /// A plan for `n` instances with nothing in it yet.
    fn empty(n: usize) -> Plan {
        Plan {
            params: (0..n).map(|_| Params::default()).collect(),
            needs: Needs::new(n),
            inputs: Vec::new(),
            tables: Vec::new(),
            table_values: 0,
            table_texts: 0,
            init_edges: Vec::new(),
            record: Vec::new(),
            columns: Vec::new(),
            externals: Vec::new(),
        }
    }

    fn resolve(scenario: &Scenario, models: &Models) -> Result<Plan> {
        let n = scenario.instances.len();
        let mut plan = Plan::empty(n);
        for p in &scenario.parameters {
            plan.parameter(scenario, models, p)?;
        }
        // Which source drives each input, for the "driven twice" check.
        let mut set_by: HashMap<(usize, u32), String> = HashMap::new();
        for c in &scenario.connections {
            plan.connection(scenario, models, c, &mut set_by)?;
        }
        for decl in &scenario.inputs {
            plan.table(scenario, models, decl, &mut set_by)?;
        }
        for r in &scenario.external {
            plan.external(scenario, models, r, &mut set_by)?;
        }
        for r in &scenario.record.variables {
            plan.recorded(scenario, models, r)?;
        }
        Ok(plan)
    }

    /// A `[parameters]` value: typed, converted to the variable's unit.
    fn parameter(&mut self, scenario: &Scenario, models: &Models, p: &Override) -> Result<()> {
        let (i, v) = models.var(scenario, &p.target)?;
        if !v.is_settable_before_init() || v.variability == Variability::Constant {
            let initial = v.initial.as_deref().map(|i| format!(" initial=\"{i}\"")).unwrap_or_default();
            return Err(Error::Causality {
                at: p.target.at.clone(),
                variable: p.target.to_string(),
                causality: format!("a {} {} variable{initial}", v.variability.xml_name(), causality_name(v.causality)),
                why: "[parameters] sets parameters, start values of inputs, and start values of variables with \
                      initial=\"exact\" or \"approx\" (such as states)"
                    .into(),
            });
        }
        let info = &models.infos[i];
        let bad = |message: String| Error::BadValue { at: p.at.clone(), variable: p.target.to_string(), message };
        let pp = &mut self.params[i];
        match (v.ty, &p.value) {
            (VarType::Real, value) => {
                let x = match value {
                    ParamValue::Real(x, None) => *x,
                    ParamValue::Real(x, Some(u)) => convert(info, &v, *x, u, p)?,
                    ParamValue::Integer(k) => *k as f64,
                    ParamValue::Text(s) => match crate::values::parse_quantity(s) {
                        Some((x, _)) if !x.is_finite() && crate::values::overflows(s) => {
                            return Err(bad(crate::values::out_of_range(s)));
                        }
                        Some((x, None)) => x,
                        Some((x, Some(u))) => convert(info, &v, x, &u, p)?,
                        None => {
                            return Err(bad(format!(
                                "\"{}\" is not a number or \"<number> <unit>\" (accepted units: {})",
                                clip(s),
                                info.accepted_units(&v)
                            )))
                        }
                    },
                    ParamValue::Boolean(b) => return Err(bad(format!("{b} is a boolean, the variable is Real"))),
                };
                if !x.is_finite() {
                    return Err(bad(format!("{} is not a finite number", Num(x))));
                }
                if !v.in_range(x) {
                    let unit = if v.unit.is_empty() { String::new() } else { format!(" {}", v.unit) };
                    return Err(bad(format!("{}{unit} is outside the declared range {}", Num(x), v.range_text())));
                }
                pp.real.0.push(v.vr);
                pp.real.1.push(x);
            }
            (VarType::Integer, ParamValue::Text(name)) if !v.items.is_empty() => {
                let k = v.item(name).ok_or_else(|| bad(format!("\"{}\" is not an item of its enumeration ({})", clip(name), items_text(&v))))?;
                pp.int.0.push(v.vr);
                pp.int.1.push(k);
            }
            (VarType::Integer, ParamValue::Integer(k)) if !v.items.is_empty() => {
                let k = i32::try_from(*k)
                    .ok()
                    .filter(|k| v.items.iter().any(|i| i.1 == *k))
                    .ok_or_else(|| bad(format!("{k} is not the value of an item of its enumeration ({})", items_text(&v))))?;
                pp.int.0.push(v.vr);
                pp.int.1.push(k);
            }
            (VarType::Integer, ParamValue::Integer(k)) => {
                let k = i32::try_from(*k).map_err(|_| bad(format!("{k} does not fit a 32-bit Integer")))?;
                if !v.in_range(k as f64) {
                    return Err(bad(format!("{k} is outside the declared range {}", v.range_text())));
                }
                pp.int.0.push(v.vr);
                pp.int.1.push(k);
            }
            (VarType::Integer, other) => return Err(bad(format!("the variable is an Integer; {} is not an integer", show(other)))),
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
        Ok(())
    }

    /// A `[[connections]]` entry: from an output (or parameter) to an input of the same type.
    fn connection(
        &mut self,
        scenario: &Scenario,
        models: &Models,
        c: &crate::scenario::ConnectionDecl,
        set_by: &mut HashMap<(usize, u32), String>,
    ) -> Result<()> {
        let (fi, fv) = models.var(scenario, &c.from)?;
        let (ti, tv) = models.var(scenario, &c.to)?;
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
                causality: with_article(causality_name(tv.causality)),
                why: "a connection must end at an input".into(),
            });
        }
        if fv.ty != tv.ty {
            return Err(Error::TypeMismatch {
                at: c.to.at.clone(),
                from: c.from.to_string(),
                from_type: type_name(fv.ty),
                to: c.to.to_string(),
                to_type: type_name(tv.ty),
            });
        }
        if fv.unit != tv.unit {
            return Err(Error::UnitMismatch {
                at: c.to.at.clone(),
                from: c.from.to_string(),
                from_unit: fv.unit.clone(),
                to: c.to.to_string(),
                to_unit: tv.unit.clone(),
            });
        }
        if !fv.items.is_empty() && !tv.items.is_empty() && fv.items != tv.items {
            return Err(Error::Invalid {
                at: c.to.at.clone(),
                message: format!(
                    "{} and {} are enumerations with different items ({} / {})",
                    c.from,
                    c.to,
                    items_text(&fv),
                    items_text(&tv)
                ),
            });
        }
        if let Some(prev) = set_by.insert((ti, tv.vr), c.from.to_string()) {
            return Err(Error::Invalid {
                at: c.to.at.clone(),
                message: format!("{} is already driven by {prev}; an input takes one source", c.to),
            });
        }
        if fi != ti && initial_value_depends_on_inputs(&models.infos[fi], &fv) {
            self.init_edges.push((fi, ti));
        }
        self.needs.add(fi, fv.ty, fv.vr);
        self.inputs.push((ti, tv, PendingSrc::Signal(fi, fv.ty, fv.vr)));
        Ok(())
    }

    /// An external input: a slot after the tables' values that no table writes, set by the
    /// program ([`System::set_external`]) and applied like a table column.
    fn external(&mut self, scenario: &Scenario, models: &Models, r: &VarRef, set_by: &mut HashMap<(usize, u32), String>) -> Result<()> {
        let (ti, tv) = models.var(scenario, r)?;
        if tv.causality != Causality::Input {
            return Err(Error::Causality {
                at: r.at.clone(),
                variable: r.to_string(),
                causality: with_article(causality_name(tv.causality)),
                why: "an external input must be an input".into(),
            });
        }
        if tv.ty == VarType::String {
            return Err(Error::Invalid { at: r.at.clone(), message: format!("{r} is a String input; external inputs are numbers") });
        }
        if let Some(prev) = set_by.insert((ti, tv.vr), "the program (an external input)".into()) {
            return Err(Error::Invalid { at: r.at.clone(), message: format!("{r} is already driven by {prev}; an external input takes no other source") });
        }
        let slot = self.table_values;
        self.table_values += 1;
        self.externals.push((r.to_string(), slot, tv.ty));
        self.inputs.push((ti, tv, PendingSrc::Table(slot)));
        Ok(())
    }

    /// An `[[inputs]]` table: read, its columns converted to their targets' units. Columns
    /// that drive String inputs are read as text; columns that drive Integer, Boolean or
    /// discrete Real inputs are held between rows.
    fn table(
        &mut self,
        scenario: &Scenario,
        models: &Models,
        decl: &InputDecl,
        set_by: &mut HashMap<(usize, u32), String>,
    ) -> Result<()> {
        let mut targets = Vec::with_capacity(decl.columns.len());
        let mut kinds = Vec::with_capacity(decl.columns.len());
        for (col, target, unit) in &decl.columns {
            let (ti, tv) = models.var(scenario, target)?;
            if tv.causality != Causality::Input {
                return Err(Error::Causality {
                    at: target.at.clone(),
                    variable: target.to_string(),
                    causality: with_article(causality_name(tv.causality)),
                    why: "an input table drives inputs only".into(),
                });
            }
            let kind = match (tv.ty, tv.variability) {
                (VarType::String, _) => ColumnKind::Text,
                (VarType::Real, Variability::Continuous) => ColumnKind::Continuous,
                _ => ColumnKind::Discrete,
            };
            if kind == ColumnKind::Text && unit.is_some() {
                return Err(Error::Invalid {
                    at: target.at.clone(),
                    message: format!("column '{col}' drives the String input {target}, which has no unit"),
                });
            }
            targets.push((ti, tv));
            kinds.push(kind);
        }
        let read = read_table(decl, &kinds)?;
        let mut cols = read.numbers;
        let x = match &decl.x {
            None => None,
            Some(r) => {
                let (i, v) = models.var(scenario, r)?;
                if v.ty != VarType::Real {
                    return Err(Error::TypeMismatch {
                        at: r.at.clone(),
                        from: r.to_string(),
                        from_type: type_name(v.ty),
                        to: "an input table's x".into(),
                        to_type: "Real",
                    });
                }
                self.needs.add(i, VarType::Real, v.vr);
                Some((i, v.vr))
            }
        };
        let (mut n, mut t) = (0, 0);
        let mut held = Vec::with_capacity(cols.len());
        for (((col, target, unit), (ti, tv)), kind) in decl.columns.iter().zip(targets).zip(&kinds) {
            if let Some(prev) = set_by.insert((ti, tv.vr), format!("column '{col}' of {}", decl.file.display())) {
                return Err(Error::Invalid {
                    at: target.at.clone(),
                    message: format!("{target} is already driven by {prev}; an input takes one source"),
                });
            }
            if *kind == ColumnKind::Text {
                self.inputs.push((ti, tv, PendingSrc::Text(self.table_texts + t)));
                t += 1;
                continue;
            }
            if let Some(u) = unit {
                let info = &models.infos[ti];
                match (info.to_declared_unit(&tv, 1.0, u), info.to_declared_unit(&tv, 0.0, u)) {
                    (Ok(a), Ok(b)) => cols[n].iter_mut().for_each(|x| *x = b + (a - b) * *x),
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
            held.push(*kind == ColumnKind::Discrete);
            self.inputs.push((ti, tv, PendingSrc::Table(self.table_values + n)));
            n += 1;
        }
        let table = Table {
            xs: read.xs,
            cols,
            held,
            texts: read.texts,
            interpolation: decl.interpolation,
            x: None,
            period: decl.period,
            cursor: 0,
            out_base: self.table_values,
            text_base: self.table_texts,
        };
        self.tables.push((table, x));
        self.table_values += n;
        self.table_texts += t;
        Ok(())
    }

    /// A `[record]` variable.
    fn recorded(&mut self, scenario: &Scenario, models: &Models, r: &VarRef) -> Result<()> {
        let (i, v) = models.var(scenario, r)?;
        self.needs.add(i, v.ty, v.vr);
        self.columns.push(Column { name: r.to_string(), ty: v.ty, unit: v.unit.clone() });
        self.record.push((i, v.ty, v.vr));
        Ok(())
    }
}

// ----- 3. connect -----

impl System {
    /// Lay out the store (instance i's outputs of one type contiguous) and give each input
    /// its source's slot.
    fn connect(scenario: Scenario, models: Models, plan: Plan, slaves: Vec<Box<dyn Slave>>, monolithic: bool) -> System {
        let n = slaves.len();
        let mut sizes = [0usize; 4];
        let mut outs: Vec<[Outputs; 4]> = Vec::with_capacity(n);
        for i in 0..n {
            let needs = [&plan.needs.real[i], &plan.needs.int[i], &plan.needs.bool[i], &plan.needs.string[i]];
            let o = std::array::from_fn(|t| {
                let o = Outputs { vrs: needs[t].clone(), base: sizes[t] };
                sizes[t] += o.vrs.len();
                o
            });
            outs.push(o);
        }
        let index_of = |i: usize, ty: VarType, vr: u32| -> usize {
            let o = &outs[i][ty.index()];
            o.base + o.vrs.iter().position(|&x| x == vr).expect("every needed value was registered")
        };
        let tables: Vec<Table> = plan
            .tables
            .into_iter()
            .map(|(mut t, x)| {
                t.x = x.map(|(i, vr)| index_of(i, VarType::Real, vr));
                t
            })
            .collect();
        let record: Vec<Rec> = plan
            .record
            .iter()
            .map(|&(i, ty, vr)| {
                let k = index_of(i, ty, vr);
                match ty {
                    VarType::Real => Rec::Real(k),
                    VarType::Integer => Rec::Int(k),
                    VarType::Boolean => Rec::Bool(k),
                    VarType::String => Rec::Str(k),
                }
            })
            .collect();
        let sources: Vec<(usize, VarInfo, Src)> = plan
            .inputs
            .into_iter()
            .map(|(ti, tv, src)| {
                let s = match src {
                    PendingSrc::Signal(fi, ty, vr) => Src::Signal { index: index_of(fi, ty, vr), from: fi },
                    PendingSrc::Table(k) | PendingSrc::Text(k) => Src::Table(k),
                };
                (ti, tv, s)
            })
            .collect();
        let mut slots: Vec<Slot> = scenario
            .instances
            .iter()
            .zip(slaves)
            .zip(outs)
            .zip(plan.params)
            .enumerate()
            .map(|(i, (((decl, slave), [out_real, out_int, out_bool, out_string]), params))| Slot {
                name: decl.name.clone(),
                slave,
                info: models.infos[i].clone(),
                params,
                in_real: Inputs::default(),
                in_int: Inputs::default(),
                in_bool: Inputs::default(),
                in_string: Inputs::default(),
                out_real,
                out_int,
                out_bool,
                out_string,
                string_buf: Vec::new(),
            })
            .collect();
        for (ti, tv, s) in sources {
            let slot = &mut slots[ti];
            match tv.ty {
                VarType::Real => push_input(&mut slot.in_real, tv.vr, s, 0.0),
                VarType::Integer => push_input(&mut slot.in_int, tv.vr, s, 0),
                VarType::Boolean => push_input(&mut slot.in_bool, tv.vr, s, false),
                VarType::String => push_input(&mut slot.in_string, tv.vr, s, String::new()),
            }
        }
        let init_order = initialization_order(n, &scenario.order, &plan.init_edges);
        let warnings: Vec<String> = scenario
            .instances
            .iter()
            .zip(&models.infos)
            .filter(|(_, info)| info.needs_execution_tool)
            .map(|(decl, info)| {
                format!(
                    "{}: its model {} declares needsExecutionTool=\"true\": it runs only where that tool is installed",
                    decl.name, info.model_identifier
                )
            })
            .collect();
        let strings = record.iter().filter(|r| matches!(r, Rec::Str(_))).count();
        let (t0_ns, h_ns) = ((scenario.start_time * 1e9).round() as i64, (scenario.step * 1e9).round() as i64);
        System {
            slots,
            store: Store {
                reals: vec![0.0; sizes[0]],
                ints: vec![0; sizes[1]],
                bools: vec![false; sizes[2]],
                strings: vec![String::new(); sizes[3]],
            },
            tables,
            table_values: vec![0.0; plan.table_values],
            table_texts: vec![String::new(); plan.table_texts],
            row: vec![0.0; record.len()],
            row_strings: vec![String::new(); strings],
            record,
            columns: plan.columns,
            init_order,
            grid_ns: (t0_ns, h_ns),
            monolithic,
            fmu_of: models.fmu_of.iter().zip(&models.isolated).map(|(f, i)| f.as_ref().map(|f| f.path().to_path_buf()).or(i.clone())).collect(),
            isolated_files: super::isolated::files(&models.isolated),
            fmus: models.fmus,
            initialized: false,
            terminating: None,
            warning_count: warnings.len() as u64,
            warnings,
            last_run: Default::default(),
            externals: plan.externals,
            cursor: 0,
            scenario,
        }
    }
}


/// Whether an output's value in Initialization Mode depends on its instance's inputs (from
/// its InitialUnknowns `dependencies`; no attribute means all of them). Parameters and
/// values with `initial="exact"` do not.
fn initial_value_depends_on_inputs(info: &ModelInfo, v: &VarInfo) -> bool {
    if v.causality != Causality::Output || v.initial.as_deref() == Some("exact") {
        return false;
    }
    let is_input = |name: &str| info.find(name).is_some_and(|d| d.causality == Causality::Input);
    match &v.initial_dependencies {
        None => info.variables.iter().any(|d| d.causality == Causality::Input),
        Some(deps) => deps.iter().any(|d| is_input(d)),
    }
}

/// The order initial values are exchanged in: a topological order of `edges` (from before
/// to), ties broken by the scenario's `order`; instances on a cycle (an algebraic loop at
/// the start time) follow in the scenario's order, and the exchange iterates over them.
fn initialization_order(n: usize, order: &[usize], edges: &[(usize, usize)]) -> Vec<usize> {
    let mut indegree = vec![0usize; n];
    for &(_, to) in edges {
        indegree[to] += 1;
    }
    let mut done = vec![false; n];
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        match order.iter().copied().find(|&i| !done[i] && indegree[i] == 0) {
            Some(i) => {
                done[i] = true;
                out.push(i);
                for &(from, to) in edges {
                    if from == i {
                        indegree[to] -= 1;
                    }
                }
            }
            None => {
                out.extend(order.iter().copied().filter(|&i| !done[i]));
                break;
            }
        }
    }
    out
}

fn push_input<T>(inputs: &mut Inputs<T>, vr: u32, src: Src, zero: T) {
    inputs.vrs.push(vr);
    inputs.src.push(src);
    inputs.buf.push(zero);
}

fn items_text(v: &VarInfo) -> String {
    v.items.iter().map(|(n, k)| format!("{n} = {k}")).collect::<Vec<_>>().join(", ")
}

fn show(v: &ParamValue) -> String {
    match v {
        ParamValue::Real(x, None) => format!("{x:?}"),
        ParamValue::Real(x, Some(u)) => format!("\"{x} {}\"", clip(u)),
        ParamValue::Integer(k) => k.to_string(),
        ParamValue::Boolean(b) => b.to_string(),
        ParamValue::Text(s) => format!("\"{}\"", clip(s)),
    }
}

fn convert(info: &ModelInfo, v: &VarInfo, x: f64, unit: &str, p: &Override) -> Result<f64> {
    info.to_declared_unit(v, x, unit).map_err(|e| Error::BadUnit {
        at: p.at.clone(),
        variable: p.target.to_string(),
        unit: clip(unit).into_owned(),
        declared: v.unit.clone(),
        accepted: e.accepted,
    })
}

#[cfg(test)]
mod tests {
    use super::initialization_order;

    #[test]
    fn initialization_order_follows_dependencies_then_the_scenario() {
        // bike 0, controller 1, muscle 2: controller -> muscle -> bike.
        assert_eq!(initialization_order(3, &[0, 1, 2], &[(1, 2), (2, 0)]), vec![1, 2, 0]);
        // No dependencies: the scenario's order.
        assert_eq!(initialization_order(3, &[2, 0, 1], &[]), vec![2, 0, 1]);
        // A loop 0 -> 1 -> 0 with 2 free: 2 first, then the loop in the scenario's order.
        assert_eq!(initialization_order(3, &[0, 1, 2], &[(0, 1), (1, 0)]), vec![2, 0, 1]);
        // Duplicate edges count twice and are removed twice.
        assert_eq!(initialization_order(2, &[1, 0], &[(0, 1), (0, 1)]), vec![0, 1]);
    }
}
