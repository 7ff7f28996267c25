//! Reading an SSP system into a [`Scenario`] (see the [module documentation](super)).

use super::sources::{self, Sources};
use super::xml::{self, Component, Connector, Parameter, ParameterBinding, ParameterSet, Ssd};
use crate::error::{Error, Location, Result};
use crate::scenario::{
    whole_nanoseconds, Algorithm, ConnectionDecl, InputDecl, InstanceDecl, Initialization, Interpolation, MetricsDecl,
    RecordDecl, Scenario, TimeGrid, DEFAULT_STEP, MAX_INSTANCES, too_many_instances,
};
use crate::values::{clip, Override, ParamValue, VarRef};
use crate::Num;
use fmi2_import::unpack::{read_bounded, redacted, Limits, MAX_XML_ENV};
use fmi2_import::{Causality, ModelInfo, VarType};
use quick_xml::events::Event;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Whether `path` names an SSP system: an `.ssp` or `.ssd` file, or a directory (holding
/// `SystemStructure.ssd`).
pub fn is_ssp(path: &Path) -> bool {
    path.is_dir() || path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp") || e.eq_ignore_ascii_case("ssd"))
}

/// Read an `.ssp` archive, an `.ssd` file or a directory holding `SystemStructure.ssd` into a
/// scenario. The archive is extracted into a temporary directory that the scenario keeps
/// ([`Scenario::resources`]).
pub fn read(path: &Path) -> Result<Scenario> {
    let limits = limits(path)?;
    let (ssd_path, shown, base, extracted) = locate(path, &limits)?;
    let text = read_text(&ssd_path, &shown, &limits)?;
    let doc = Doc::new(shown.clone(), &text)?;
    let root = doc.elements.first().map(|e| e.local.as_str()).unwrap_or("");
    if root != "SystemStructureDescription" {
        return Err(doc.error(0, &format!("the root element is <{}>, not <ssd:SystemStructureDescription>: not an SSD file", clip(root))));
    }
    let ssd: Ssd = quick_xml::de::from_str(&text).map_err(|e| doc.error(0, &format!("not a readable SSP 1.0 SSD: {}", redacted(&e.to_string()))))?;
    if !ssd.version.trim().starts_with("1.") {
        return Err(doc.error(0, &format!("SSP version \"{}\" is not supported (fescycle reads SSP 1.0)", clip(&ssd.version))));
    }
    let scenario_path = if extracted.is_some() { path.to_path_buf() } else { ssd_path.clone() };
    let sources = Sources { base, archive: extracted.is_some(), allow_outside: sources::outside_allowed() };
    Reader { doc, sources, limits, counters: HashMap::new(), infos: HashMap::new() }.scenario(ssd, scenario_path, extracted)
}

/// The unpacking limits (environment variables), a bad one an error naming the file.
fn limits(path: &Path) -> Result<Limits> {
    Limits::from_env().map_err(|message| Error::Invalid { at: Location { file: path.to_path_buf(), line: 0, key: String::new() }, message })
}

/// (the SSD file, its name for messages, the directory relative paths resolve against, the
/// extracted archive).
fn locate(path: &Path, limits: &Limits) -> Result<(PathBuf, PathBuf, PathBuf, Option<Arc<tempfile::TempDir>>)> {
    let no_ssd = |dir: &Path| Error::Invalid {
        at: Location { file: path.to_path_buf(), line: 0, key: String::new() },
        message: format!(
            "there is no SystemStructure.ssd at its root (found: {})",
            listing(dir).unwrap_or_else(|| "nothing".into())
        ),
    };
    if path.is_dir() {
        let ssd = path.join("SystemStructure.ssd");
        if !ssd.is_file() {
            return Err(no_ssd(path));
        }
        // The folder's SSD is read only if it is inside the folder (not a link out of it).
        let sources = Sources { base: path.to_path_buf(), archive: false, allow_outside: sources::outside_allowed() };
        let ssd_in = sources.resolve("SystemStructure.ssd", "file").map_err(|message| Error::Invalid {
            at: Location { file: ssd.clone(), line: 0, key: String::new() },
            message: message.replacen("its file", "the file", 1),
        })?;
        return Ok((ssd_in, ssd, path.to_path_buf(), None));
    }
    let is_archive = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
    if !is_archive {
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        return Ok((path.to_path_buf(), path.to_path_buf(), base, None));
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, "open the SSP archive", e))?;
    let bad = |reason: String| Error::Invalid {
        at: Location { file: path.to_path_buf(), line: 0, key: String::new() },
        message: format!("not a readable SSP archive (zip): {reason}"),
    };
    let mut zip = zip::ZipArchive::new(std::io::BufReader::new(file)).map_err(|e| bad(e.to_string()))?;
    let dir = fmi2_import::unpack::unpack(&mut zip, "ssp", limits).map_err(|reason| Error::Invalid {
        at: Location { file: path.to_path_buf(), line: 0, key: String::new() },
        message: format!("cannot unpack the SSP archive: {reason}"),
    })?;
    let ssd = dir.path().join("SystemStructure.ssd");
    if !ssd.is_file() {
        return Err(no_ssd(dir.path()));
    }
    let shown = PathBuf::from(format!("{} (SystemStructure.ssd)", path.display()));
    Ok((ssd, shown, dir.path().to_path_buf(), Some(Arc::new(dir))))
}

/// The files under `dir` (relative, sorted), for messages.
fn listing(dir: &Path) -> Option<String> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, root, out);
            } else if let Ok(r) = p.strip_prefix(root) {
                out.push(r.display().to_string());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    (!out.is_empty()).then(|| out.join(", "))
}

/// An XML file of the system, read whole up to [`Limits::max_xml`] bytes.
fn read_text(path: &Path, shown: &Path, limits: &Limits) -> Result<String> {
    let invalid = |message: String| Error::Invalid { at: Location { file: shown.to_path_buf(), line: 0, key: String::new() }, message };
    let bytes = read_bounded(path, limits.max_xml, MAX_XML_ENV).map_err(invalid)?;
    String::from_utf8(bytes).map_err(|_| invalid("it is not UTF-8 text".into()))
}

/// One element of an XML text as written: for locating what a message is about.
struct ElementPos {
    qname: String,
    local: String,
    attrs: Vec<(String, String)>,
    line: usize,
}

impl ElementPos {
    /// `<ssd:Component name="bike">`: the element with its identifying attributes.
    fn describe(&self) -> String {
        let keys = ["name", "startElement", "startConnector", "endElement", "endConnector", "source", "type"];
        let mut s = format!("<{}", self.qname);
        for (k, v) in &self.attrs {
            if keys.contains(&k.as_str()) {
                s.push_str(&format!(" {k}=\"{}\"", clip(v)));
            }
        }
        s.push('>');
        s
    }
}

/// An XML file (the SSD or an `.ssv`) with every element's position, checked well-formed.
struct Doc {
    file: PathBuf,
    elements: Vec<ElementPos>,
    /// The indices into `elements` of each local name's elements, in document order.
    by_local: HashMap<String, Vec<usize>>,
}

impl Doc {
    /// Linear in the text: lines are found by binary search, elements indexed by name.
    fn new(file: PathBuf, text: &str) -> Result<Doc> {
        let lines = crate::error::Lines::new(text);
        let line_of = |offset: u64| lines.line_of(usize::try_from(offset).unwrap_or(usize::MAX));
        let mut r = quick_xml::Reader::from_str(text);
        let mut elements = Vec::new();
        let mut open: Vec<String> = Vec::new();
        loop {
            let pos = r.buffer_position();
            match r.read_event() {
                Ok(ev @ (Event::Start(_) | Event::Empty(_))) => {
                    let (e, is_start) = match ev {
                        Event::Start(e) => (e, true),
                        Event::Empty(e) => (e, false),
                        _ => unreachable!(),
                    };
                    let qname = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                    let local = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                    let mut attrs = Vec::new();
                    for a in e.attributes() {
                        let a = a.map_err(|err| malformed(&file, line_of(pos), &redacted(&err.to_string())))?;
                        let v = a.unescape_value().map_err(|err| malformed(&file, line_of(pos), &redacted(&err.to_string())))?;
                        attrs.push((String::from_utf8_lossy(a.key.as_ref()).into_owned(), v.into_owned()));
                    }
                    if is_start {
                        open.push(qname.clone());
                    }
                    elements.push(ElementPos { qname, local, attrs, line: line_of(pos) });
                }
                Ok(Event::End(_)) => {
                    open.pop();
                }
                Ok(Event::Eof) => break,
                Ok(_) => {}
                Err(e) => return Err(malformed(&file, line_of(r.error_position()), &redacted(&e.to_string()))),
            }
        }
        if let Some(unclosed) = open.last() {
            return Err(malformed(&file, text.lines().count(), &format!("the file ends inside <{}>", clip(unclosed))));
        }
        if elements.is_empty() {
            return Err(malformed(&file, 1, "it has no elements"));
        }
        let mut by_local: HashMap<String, Vec<usize>> = HashMap::new();
        for (k, e) in elements.iter().enumerate() {
            by_local.entry(e.local.clone()).or_default().push(k);
        }
        Ok(Doc { file, elements, by_local })
    }

    fn at(&self, k: usize) -> Location {
        match self.elements.get(k) {
            Some(e) => Location { file: self.file.clone(), line: e.line, key: e.describe() },
            None => Location { file: self.file.clone(), line: 0, key: String::new() },
        }
    }

    fn error(&self, k: usize, message: &str) -> Error {
        Error::Invalid { at: self.at(k), message: message.to_string() }
    }

    /// Index of the `n`-th (0-based) element with this local name.
    fn nth(&self, local: &str, n: usize) -> Option<usize> {
        self.by_local.get(local).and_then(|v| v.get(n)).copied()
    }
}

fn malformed(file: &Path, line: usize, why: &str) -> Error {
    Error::Invalid { at: Location { file: file.to_path_buf(), line, key: String::new() }, message: format!("malformed XML: {why}") }
}

/// Walks the parsed SSD in document order, keeping per-element-name counters so each
/// message can point at the element's line.
struct Reader {
    doc: Doc,
    sources: Sources,
    limits: Limits,
    counters: HashMap<&'static str, usize>,
    /// modelDescription of each FMU file.
    infos: HashMap<PathBuf, Arc<ModelInfo>>,
}

/// A component's connectors by name: (kind, type, unit, location).
type ConnectorMap = HashMap<String, (String, VarType, String, Location)>;

impl Reader {
    /// The location of the next `local` element in document order.
    fn next(&mut self, local: &'static str) -> Location {
        let n = self.counters.entry(local).or_insert(0);
        let k = self.doc.nth(local, *n);
        *n += 1;
        k.map(|k| self.doc.at(k)).unwrap_or_else(|| Location { file: self.doc.file.clone(), line: 0, key: format!("<{local}>") })
    }

    fn first(&self, local: &str) -> Location {
        self.doc.nth(local, 0).map(|k| self.doc.at(k)).unwrap_or_else(|| self.doc.at(0))
    }

    fn scenario(mut self, ssd: Ssd, path: PathBuf, extracted: Option<Arc<tempfile::TempDir>>) -> Result<Scenario> {
        let system = &ssd.system;
        let sys_at = self.next("System");
        // Document order: the system's connectors and bindings, its elements, its connections.
        for _ in system.connectors.iter().flat_map(|c| c.connectors.iter()) {
            self.next("Connector");
        }
        let mut system_params = Vec::new();
        for b in system.parameter_bindings.iter().flat_map(|b| b.bindings.iter()) {
            system_params.extend(self.binding(b, None)?);
        }
        let elements = system.elements.as_ref();
        if let Some(e) = elements {
            if !e.systems.is_empty() {
                let at = self.doc.nth("System", 1).map(|k| self.doc.at(k)).unwrap_or(sys_at.clone());
                return Err(Error::Invalid { at, message: "nested systems are not supported: fescycle runs one flat system of FMUs".into() });
            }
            if !e.signal_dictionary_references.is_empty() {
                return Err(Error::Invalid {
                    at: self.first("SignalDictionaryReference"),
                    message: "signal dictionaries are not supported: connect component connectors directly".into(),
                });
            }
        }
        let components: &[Component] = elements.map(|e| e.components.as_slice()).unwrap_or(&[]);
        if components.is_empty() {
            return Err(Error::Invalid { at: sys_at, message: "the system has no components".into() });
        }
        if components.len() > MAX_INSTANCES {
            return Err(Error::Invalid { at: sys_at, message: too_many_instances(components.len()) });
        }
        let mut index: HashMap<&str, usize> = HashMap::new();

        // Components: instances, their connectors (checked against the FMUs), their bindings.
        let mut instances: Vec<InstanceDecl> = Vec::new();
        let mut connectors: Vec<ConnectorMap> = Vec::new();
        let mut parameters = Vec::new();
        for c in components {
            let at = self.next("Component");
            if let Some(&first) = index.get(c.name.as_str()) {
                return Err(Error::Invalid {
                    at,
                    message: format!(
                        "a second component named '{}' (the first is on line {}); component names must be unique",
                        clip(&c.name),
                        instances[first].at.line
                    ),
                });
            }
            index.insert(&c.name, instances.len());
            if c.name.is_empty() || !c.name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-') {
                return Err(Error::Invalid {
                    at,
                    message: format!("component name '{}': fescycle's instance names are letters, digits, '_' and '-'", c.name),
                });
            }
            let ty = c.component_type.as_deref().unwrap_or(xml::FMU_TYPE);
            if ty != xml::FMU_TYPE {
                return Err(Error::Invalid { at, message: format!("component type \"{ty}\" is not supported (only FMUs, {})", xml::FMU_TYPE) });
            }
            let fmu = self.resolve(&c.source, "source", &at)?;
            if !fmu.is_file() {
                return Err(Error::Invalid {
                    at,
                    message: format!(
                        "its FMU {} is missing (files: {})",
                        clip(&c.source),
                        listing(&self.sources.base).unwrap_or_else(|| "none".into())
                    ),
                });
            }
            let info = self.info(&fmu, &at)?;
            let mut map = ConnectorMap::new();
            for k in c.connectors.iter().flat_map(|k| k.connectors.iter()) {
                let kat = self.next("Connector");
                let (ty, unit) = connector_type(k).map_err(|m| Error::Invalid { at: kat.clone(), message: m })?;
                check_connector(&info, c, k, ty, &unit).map_err(|m| Error::Invalid { at: kat.clone(), message: m })?;
                if map.insert(k.name.clone(), (k.kind.clone(), ty, unit, kat.clone())).is_some() {
                    return Err(Error::Invalid { at: kat, message: format!("a second connector named '{}' in component '{}'", k.name, c.name) });
                }
            }
            for b in c.parameter_bindings.iter().flat_map(|b| b.bindings.iter()) {
                for (name, value, pat) in self.binding(b, Some(&c.name))? {
                    parameters.push(decl(&c.name, &name, value, pat));
                }
            }
            let fmu = std::fs::canonicalize(&fmu).unwrap_or(fmu);
            instances.push(InstanceDecl { name: c.name.clone(), fmu: fmu.display().to_string(), at });
            connectors.push(map);
        }
        // System-level bindings name `component.variable`.
        for (name, value, at) in system_params {
            let Some((inst, var)) = name.split_once('.').filter(|(i, _)| instances.iter().any(|x| &x.name == i)) else {
                return Err(Error::Invalid {
                    at,
                    message: format!(
                        "a system-level parameter is named <component>.<variable>; '{name}' names no component (components: {})",
                        instances.iter().map(|i| i.name.as_str()).collect::<Vec<_>>().join(", ")
                    ),
                });
            };
            parameters.push(decl(inst, var, value, at));
        }

        // Connections.
        let mut connections = Vec::new();
        for c in system.connections.iter().flat_map(|c| c.connections.iter()) {
            let at = self.next("Connection");
            let err = |m: String| Error::Invalid { at: at.clone(), message: m };
            if c.linear_transformation.is_some() || c.boolean_mapping.is_some() || c.integer_mapping.is_some() || c.enumeration_mapping.is_some() {
                return Err(err("connection transformations are not supported: connect variables of the same unit".into()));
            }
            let end = |el: &Option<String>, conn: &str, side: &str| -> Result<(usize, &(String, VarType, String, Location))> {
                let Some(el) = el else {
                    return Err(err(format!("its {side} is a connector of the system ('{conn}'); fescycle connects component connectors only")));
                };
                let i = index.get(el.as_str()).copied().ok_or_else(|| {
                    err(format!(
                        "{side}Element '{el}' is not a component (components: {})",
                        instances.iter().map(|x| x.name.as_str()).collect::<Vec<_>>().join(", ")
                    ))
                })?;
                let k = connectors[i].get(conn).ok_or_else(|| {
                    let mut known: Vec<&str> = connectors[i].keys().map(String::as_str).collect();
                    known.sort();
                    err(format!("component '{el}' has no connector '{conn}' (its connectors: {})", if known.is_empty() { "none".into() } else { known.join(", ") }))
                })?;
                Ok((i, k))
            };
            let (fi, from) = end(&c.start_element, &c.start_connector, "start")?;
            let (ti, to) = end(&c.end_element, &c.end_connector, "end")?;
            if from.1 != to.1 {
                return Err(err(format!(
                    "the connectors' types differ: {}.{} is {} but {}.{} is {}",
                    instances[fi].name,
                    c.start_connector,
                    from.1.xml_name(),
                    instances[ti].name,
                    c.end_connector,
                    to.1.xml_name()
                )));
            }
            if from.2 != to.2 {
                return Err(err(format!(
                    "the connectors' units differ ({}.{} in '{}', {}.{} in '{}'); fescycle does not convert units along connections",
                    instances[fi].name, c.start_connector, from.2, instances[ti].name, c.end_connector, to.2
                )));
            }
            let vr = |i: usize, v: &str| VarRef { instance: instances[i].name.clone(), variable: v.to_string(), at: at.clone() };
            connections.push(ConnectionDecl { from: vr(fi, &c.start_connector), to: vr(ti, &c.end_connector), at: at.clone() });
        }

        // Time: the default experiment and the step (osp annotation, else fescycle's).
        let de_at = self.first("DefaultExperiment");
        let de = ssd.default_experiment.as_ref();
        let start_time = de.and_then(|d| d.start_time).unwrap_or(0.0);
        let Some(stop_time) = de.and_then(|d| d.stop_time) else {
            return Err(Error::Invalid {
                at: if de.is_some() { de_at } else { self.doc.at(0) },
                message: "no stop time: fescycle needs <ssd:DefaultExperiment stopTime=\"...\">".into(),
            });
        };
        let all: Vec<&xml::Annotation> = de
            .and_then(|d| d.annotations.as_ref())
            .into_iter()
            .chain(ssd.annotations.as_ref())
            .flat_map(|a| a.annotations.iter())
            .collect();
        let osp_step = all.iter().filter_map(|a| a.algorithm.as_ref()?.fixed_step.as_ref()).map(|f| f.base_step_size).next();
        let fes = all.iter().filter(|a| a.annotation_type == xml::FESCYCLE_TYPE).find_map(|a| a.scenario.as_ref());
        let fes_at = self.first("Scenario");
        let step = osp_step.or(fes.map(|f| f.step)).unwrap_or(DEFAULT_STEP);
        let mut s = Scenario::new(&path, ssd.name.clone(), start_time, stop_time, step)
            .map_err(|e| Error::Invalid { at: de_at.clone(), message: e.message })?;

        // fescycle's annotation, or what a plain SSP implies.
        let fes_err = |m: String| Error::Invalid { at: fes_at.clone(), message: m };
        let index_of = |name: &str| instances.iter().position(|i| i.name == name);
        let var_ref = |text: &str, at: &Location| -> Result<VarRef> {
            let r = VarRef::parse(text, at.clone())?;
            if index_of(&r.instance).is_none() {
                return Err(fes_err(format!("'{text}': no component '{}'", r.instance)));
            }
            Ok(r)
        };
        (s.algorithm, s.order, s.initialization, s.time_grid, s.record, s.metrics, s.inputs) = match fes {
            None => {
                let mut record = RecordDecl { variables: Vec::new(), every: 1 };
                for (i, map) in connectors.iter().enumerate() {
                    let mut outs: Vec<(&String, &Location)> =
                        map.iter().filter(|(_, k)| k.0 == "output").map(|(n, k)| (n, &k.3)).collect();
                    outs.sort_by_key(|(_, at)| at.line);
                    for (n, at) in outs {
                        record.variables.push(VarRef { instance: instances[i].name.clone(), variable: n.clone(), at: at.clone() });
                    }
                }
                let metrics = MetricsDecl { from_time: start_time };
                (Algorithm::Jacobi, (0..instances.len()).collect(), Initialization::Exchange, TimeGrid::StepCount, record, metrics, Vec::new())
            }
            Some(f) => {
                let algorithm = match f.algorithm.as_str() {
                    "gauss-seidel" => Algorithm::GaussSeidel,
                    "jacobi" => Algorithm::Jacobi,
                    other => return Err(fes_err(format!("algorithm \"{other}\" (use gauss-seidel or jacobi)"))),
                };
                let mut order = Vec::new();
                for n in f.order.split_whitespace() {
                    let i = index_of(n).ok_or_else(|| fes_err(format!("order names '{n}', which is not a component")))?;
                    if order.contains(&i) {
                        return Err(fes_err(format!("order lists '{n}' twice")));
                    }
                    order.push(i);
                }
                if order.len() != instances.len() {
                    return Err(fes_err("order must list every component once".into()));
                }
                let initialization = match f.initialization.as_deref() {
                    None | Some("exchange") => Initialization::Exchange,
                    Some("zero-inputs") => Initialization::ZeroInputs,
                    Some(o) => return Err(fes_err(format!("initialization \"{o}\" (use exchange or zero-inputs)"))),
                };
                let time_grid = match f.time_grid.as_deref() {
                    None | Some("step-count") => TimeGrid::StepCount,
                    Some("nanoseconds") if whole_nanoseconds(step) && whole_nanoseconds(start_time) => TimeGrid::Nanoseconds,
                    Some("nanoseconds") => return Err(fes_err(format!("a nanosecond time grid needs whole nanoseconds, not step {} s", Num(step)))),
                    Some(o) => return Err(fes_err(format!("timeGrid \"{o}\" (use step-count or nanoseconds)"))),
                };
                let every = f.record_every.unwrap_or(1);
                if every == 0 {
                    return Err(fes_err("recordEvery must be at least 1".into()));
                }
                let mut record = RecordDecl { variables: Vec::new(), every };
                for v in &f.record.variables {
                    let at = self.next("Variable");
                    record.variables.push(var_ref(&v.name, &at)?);
                }
                let metrics = MetricsDecl { from_time: f.metrics_from.unwrap_or(start_time) };
                let mut inputs = Vec::new();
                for t in &f.inputs {
                    let at = self.next("Input");
                    let interpolation = match t.interpolation.as_str() {
                        "linear" => Interpolation::Linear,
                        "hold" => Interpolation::Hold,
                        o => return Err(Error::Invalid { at, message: format!("interpolation \"{o}\" (use linear or hold)") }),
                    };
                    let mut columns = Vec::new();
                    for c in &t.columns {
                        let cat = self.next("Column");
                        columns.push((c.name.clone(), var_ref(&c.target, &cat)?, c.unit.clone()));
                    }
                    let x = t.x.as_deref().map(|x| var_ref(x, &at)).transpose()?;
                    inputs.push(InputDecl {
                        file: self.resolve(&t.file, "file", &at)?,
                        x,
                        x_column: t.x_column.clone(),
                        period: t.period,
                        interpolation,
                        columns,
                        at,
                    });
                }
                (algorithm, order, initialization, time_grid, record, metrics, inputs)
            }
        };
        s.description = ssd.description.clone().or(system.description.clone()).unwrap_or_default();
        s.instances = instances;
        s.parameters = parameters;
        s.connections = connections;
        s.resources = extracted;
        Ok(s)
    }

    /// A path of the SSD (`resources/x.fmu`, maybe `./`-prefixed) inside the archive or the
    /// SSD's folder ([`Sources::resolve`]); `attr` and `at` name where it was written.
    fn resolve(&self, reference: &str, attr: &str, at: &Location) -> Result<PathBuf> {
        self.sources.resolve(reference, attr).map_err(|message| Error::Invalid { at: at.clone(), message })
    }

    fn info(&mut self, fmu: &Path, at: &Location) -> Result<Arc<ModelInfo>> {
        if let Some(i) = self.infos.get(fmu) {
            return Ok(i.clone());
        }
        let info = Arc::new(fmi2_import::read_model_info(fmu).map_err(|e| Error::Invalid { at: at.clone(), message: e.to_string() })?);
        self.infos.insert(fmu.to_path_buf(), info.clone());
        Ok(info)
    }

    /// The (name without the prefix, value, location) of each parameter of a binding.
    fn binding(&mut self, b: &ParameterBinding, component: Option<&str>) -> Result<Vec<(String, ParamValue, Location)>> {
        let at = self.next("ParameterBinding");
        let err = |m: String| Error::Invalid { at: at.clone(), message: m };
        if let Some(t) = b.binding_type.as_deref().filter(|t| *t != "application/x-ssp-parameter-set") {
            return Err(err(format!("parameter binding type \"{t}\" is not supported (only application/x-ssp-parameter-set)")));
        }
        if b.mapping.is_some() {
            return Err(err("parameter mappings are not supported: name the variables in the parameter set".into()));
        }
        let prefix = b.prefix.as_deref().unwrap_or("");
        let who = component.map(|c| format!("component '{c}'")).unwrap_or_else(|| "the system".into());
        let mut out = Vec::new();
        match (&b.source, &b.values) {
            (Some(_), Some(_)) => return Err(err("a parameter binding has either a source or inline ParameterValues, not both".into())),
            (None, None) => return Err(err("a parameter binding needs a source (.ssv) or inline ParameterValues".into())),
            (None, Some(v)) => {
                self.next("ParameterValues");
                if let Some(set) = &v.set {
                    self.next("ParameterSet");
                    for p in set.parameters.iter().flat_map(|p| p.parameters.iter()) {
                        let pat = self.next("Parameter");
                        out.push(parameter(p, prefix, &who, pat)?);
                    }
                }
            }
            (Some(src), None) => {
                let path = self.resolve(src, "source", &at)?;
                if !path.is_file() {
                    return Err(err(format!("its parameter file {} is missing", clip(src))));
                }
                let shown = PathBuf::from(format!("{} ({})", self.doc.file.display(), clip(src)));
                let text = read_text(&path, &shown, &self.limits)?;
                let doc = Doc::new(shown, &text)?;
                let set: ParameterSet =
                    quick_xml::de::from_str(&text).map_err(|e| doc.error(0, &format!("not a readable SSP 1.0 parameter set (.ssv): {}", redacted(&e.to_string()))))?;
                for (n, p) in set.parameters.iter().flat_map(|p| p.parameters.iter()).enumerate() {
                    let pat = doc.nth("Parameter", n).map(|k| doc.at(k)).unwrap_or_else(|| doc.at(0));
                    out.push(parameter(p, prefix, &who, pat)?);
                }
            }
        }
        Ok(out)
    }
}

/// A parameter's value as a scenario value.
fn parameter(p: &Parameter, prefix: &str, who: &str, at: Location) -> Result<(String, ParamValue, Location)> {
    let err = |m: String| Error::Invalid { at: at.clone(), message: m };
    let name = p
        .name
        .strip_prefix(prefix)
        .ok_or_else(|| err(format!("parameter '{}' of {who} does not start with the binding's prefix '{prefix}'", p.name)))?
        .to_string();
    let value = if let Some(r) = &p.real {
        let x: f64 = r.value.trim().parse().map_err(|_| err(format!("Real value \"{}\" is not a number", clip(&r.value))))?;
        ParamValue::Real(x, r.unit.clone().filter(|u| !u.is_empty()))
    } else if let Some(i) = &p.integer {
        ParamValue::Integer(i.value.trim().parse().map_err(|_| err(format!("Integer value \"{}\" is not an integer", clip(&i.value))))?)
    } else if let Some(b) = &p.boolean {
        ParamValue::Boolean(match b.value.trim() {
            "true" | "1" => true,
            "false" | "0" => false,
            o => return Err(err(format!("Boolean value \"{}\" is not true, false, 1 or 0", clip(o)))),
        })
    } else if let Some(s) = &p.string {
        ParamValue::Text(s.value.clone())
    } else if let Some(e) = &p.enumeration {
        match e.value.trim().parse::<i64>() {
            Ok(k) => ParamValue::Integer(k),
            Err(_) => ParamValue::Text(e.value.clone()),
        }
    } else if p.binary.is_some() {
        return Err(err("Binary parameter values are not supported".into()));
    } else {
        return Err(err(format!("parameter '{}' has no Real, Integer, Boolean, String or Enumeration value", p.name)));
    };
    Ok((name, value, at))
}

fn decl(instance: &str, variable: &str, value: ParamValue, at: Location) -> Override {
    Override::new(VarRef { instance: instance.to_string(), variable: variable.to_string(), at }, value)
}

/// A connector's type and unit ("" for none).
fn connector_type(k: &Connector) -> std::result::Result<(VarType, String), String> {
    let types = [
        k.real.as_ref().map(|r| (VarType::Real, r.unit.clone().unwrap_or_default())),
        k.integer.as_ref().map(|_| (VarType::Integer, String::new())),
        k.boolean.as_ref().map(|_| (VarType::Boolean, String::new())),
        k.string.as_ref().map(|_| (VarType::String, String::new())),
        k.enumeration.as_ref().map(|_| (VarType::Integer, String::new())),
    ];
    if k.binary.is_some() {
        return Err(format!("connector '{}' is Binary, which FMI 2.0 has no type for", k.name));
    }
    let mut found = types.into_iter().flatten();
    match (found.next(), found.next()) {
        (Some(t), None) => Ok(t),
        (None, _) => Err(format!("connector '{}' has no type element (ssc:Real, ssc:Integer, ssc:Boolean, ssc:String or ssc:Enumeration)", k.name)),
        (Some(_), Some(_)) => Err(format!("connector '{}' has more than one type element", k.name)),
    }
}

/// The connector names a variable of the component's FMU with the same type and a causality
/// its kind allows.
fn check_connector(info: &ModelInfo, c: &Component, k: &Connector, ty: VarType, unit: &str) -> std::result::Result<(), String> {
    let v = info.find(&k.name).ok_or_else(|| {
        format!("component '{}' ({}) has no variable '{}'{}", c.name, info.model_identifier, k.name, info.hint(&k.name))
    })?;
    let kinds: &[&str] = match v.causality {
        Causality::Input => &["input"],
        Causality::Output => &["output"],
        Causality::Parameter => &["parameter", "input"],
        Causality::CalculatedParameter => &["calculatedParameter", "output"],
        _ => &["output"],
    };
    if !kinds.contains(&k.kind.as_str()) {
        return Err(format!(
            "connector '{}' is of kind \"{}\" but the FMU's variable is a{} {} ({})",
            k.name,
            k.kind,
            if matches!(v.causality, Causality::Input | Causality::Output) { "n" } else { "" },
            fmi2_import::model_info::causality_name(v.causality),
            kinds.iter().map(|k| format!("kind \"{k}\"")).collect::<Vec<_>>().join(" or ")
        ));
    }
    if v.ty != ty {
        return Err(format!(
            "connector '{}' is {} in the SSD but the FMU's variable is {}",
            k.name,
            ty.xml_name(),
            if v.items.is_empty() { v.ty.xml_name() } else { "an Enumeration (Integer)" }
        ));
    }
    if ty == VarType::Real && !unit.is_empty() && unit != v.unit {
        return Err(format!("connector '{}' has unit '{unit}' but the FMU's variable is in '{}'", k.name, v.unit));
    }
    Ok(())
}
