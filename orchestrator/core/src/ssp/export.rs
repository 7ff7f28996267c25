//! Writing a scenario as an SSP archive (see the [module documentation](super)).

use super::xml::*;
use crate::error::{Error, Result};
use crate::scenario::{Algorithm, Initialization, Interpolation, Scenario, TimeGrid};
use crate::system::{BuildOptions, ResolvedValue, System};
use fmi2_import::{Causality, ModelInfo, VarInfo, VarType};
use serde::Serialize;
use std::collections::{BTreeMap, HashSet};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What [`export`] wrote.
#[derive(Debug)]
pub struct Exported {
    pub path: PathBuf,
    pub components: usize,
    pub connectors: usize,
    pub connections: usize,
    pub parameters: usize,
    /// Input tables carried in the fescycle annotation (other tools do not apply them).
    pub tables: usize,
    /// What a reader of the file should know (e.g. which parts only fescycle reads).
    pub notes: Vec<String>,
}

/// A number as an XML attribute: the shortest text that reads back to the same f64.
fn number(x: f64) -> String {
    let mut b = ryu::Buffer::new();
    b.format(x).trim_end_matches(".0").to_string()
}

fn kind_of(v: &VarInfo) -> &'static str {
    match v.causality {
        Causality::Input => "input",
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        _ => "output",
    }
}

fn connector(v: &VarInfo) -> Connector {
    let mut k = Connector { name: v.name.clone(), kind: kind_of(v).into(), ..Default::default() };
    match v.ty {
        VarType::Real => k.real = Some(RealType { unit: (!v.unit.is_empty()).then(|| v.unit.clone()) }),
        // Enumerations too: FMI exchanges them as Integer (and libcosim 0.11 aborts on
        // ssc:Enumeration connectors).
        VarType::Integer => k.integer = Some(Empty {}),
        VarType::Boolean => k.boolean = Some(Empty {}),
        VarType::String => k.string = Some(Empty {}),
    }
    k
}

fn parameter(v: &VarInfo, value: &ResolvedValue) -> Parameter {
    let text = |s: String| Some(TextValue { value: s });
    let mut p = Parameter { name: v.name.clone(), ..Default::default() };
    match value {
        ResolvedValue::Real(x) => p.real = Some(RealValue { value: number(*x), unit: (!v.unit.is_empty()).then(|| v.unit.clone()) }),
        // Enumerations too, by the item's value: libcosim 0.11 aborts on ssv:Enumeration.
        ResolvedValue::Integer(k) => p.integer = text(k.to_string()),
        ResolvedValue::Boolean(b) => p.boolean = text(b.to_string()),
        ResolvedValue::String(s) => p.string = text(s.clone()),
    }
    p
}

/// Build `scenario` against the FMUs in `fmu_dir` (every name, type and unit checked) and
/// write it as the SSP archive `out`: `SystemStructure.ssd`, the FMUs and the input tables
/// under `resources/`. An existing `out` is refused ([`export_to`] replaces one).
pub fn export(scenario: &Scenario, fmu_dir: &Path, out: &Path) -> Result<Exported> {
    export_to(scenario, fmu_dir, out, false)
}

/// [`export`], replacing an existing regular file `out` when `replace` is set. Never written
/// through a symbolic link or into anything but a regular file; the archive is written
/// beside `out` and renamed into place, so a failed export leaves no partial file.
pub fn export_to(scenario: &Scenario, fmu_dir: &Path, out: &Path, replace: bool) -> Result<Exported> {
    check_destination(out, replace)?;
    let system = System::build(scenario, &BuildOptions { fmu_dir: fmu_dir.to_path_buf(), monolithic: false, metrics: false })?;
    let s = system.scenario();
    let infos: Vec<&ModelInfo> = system.instances().map(|(_, i)| i).collect();
    let var = |inst: &str, name: &str| -> &VarInfo {
        let i = s.instance_index(inst).expect("instances were checked when building");
        infos[i].find(name).expect("variables were checked when building")
    };
    let mut notes = Vec::new();

    // The FMUs under resources/, one file per FMU (names made unique).
    let mut resources: Vec<(String, PathBuf)> = Vec::new();
    let mut source_of = Vec::new();
    for f in system.instance_fmu_files() {
        let f = f.as_ref().expect("built from FMUs");
        let name = match resources.iter().find(|r| &r.1 == f) {
            Some(r) => r.0.clone(),
            None => {
                let file = f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "model.fmu".into());
                let mut name = format!("resources/{file}");
                let mut k = 2;
                while resources.iter().any(|r| r.0 == name) {
                    name = format!("resources/{k}-{file}");
                    k += 1;
                }
                resources.push((name.clone(), f.clone()));
                name
            }
        };
        source_of.push(name);
    }

    // Connectors: every variable a connection uses, every recorded output.
    let mut connectors: Vec<Vec<&VarInfo>> = vec![Vec::new(); s.instances.len()];
    fn add<'v>(s: &Scenario, inst: &str, v: &'v VarInfo, connectors: &mut [Vec<&'v VarInfo>]) {
        let i = s.instance_index(inst).expect("checked");
        if !connectors[i].iter().any(|k| k.name == v.name) {
            connectors[i].push(v);
        }
    }
    for c in &s.connections {
        let from = var(&c.from.instance, &c.from.variable);
        if from.causality != Causality::Output {
            notes.push(format!(
                "{} -> {}: the source is a {}; FMPy's simulate_ssp reads output connectors only",
                c.from,
                c.to,
                kind_of(from)
            ));
        }
        add(s, &c.from.instance, from, &mut connectors);
        add(s, &c.to.instance, var(&c.to.instance, &c.to.variable), &mut connectors);
    }
    for r in &s.record.variables {
        let v = var(&r.instance, &r.variable);
        if v.causality == Causality::Output {
            add(s, &r.instance, v, &mut connectors);
        }
    }

    // Units of the Real connectors, with their base units from the modelDescriptions.
    let mut units: BTreeMap<String, BaseUnit> = BTreeMap::new();
    for (i, ks) in connectors.iter().enumerate() {
        for k in ks.iter().filter(|k| k.ty == VarType::Real && !k.unit.is_empty()) {
            if let Some(b) = infos[i].base_units.get(&k.unit) {
                units.entry(k.unit.clone()).or_insert(BaseUnit {
                    kg: b.kg,
                    m: b.m,
                    s: b.s,
                    a: b.a,
                    k: b.k,
                    mol: b.mol,
                    cd: b.cd,
                    rad: b.rad,
                    factor: b.factor,
                    offset: b.offset,
                });
            }
        }
    }

    // Parameter values, one inline binding per component (libcosim reads the first only).
    let mut params: Vec<Vec<Parameter>> = (0..s.instances.len()).map(|_| Vec::new()).collect();
    let resolved = system.resolved_parameters();
    for (i, v, value) in &resolved {
        params[*i].push(parameter(v, value));
    }

    let components: Vec<Component> = s
        .instances
        .iter()
        .enumerate()
        .map(|(i, d)| Component {
            name: d.name.clone(),
            component_type: Some(FMU_TYPE.into()),
            source: source_of[i].clone(),
            implementation: Some("CoSimulation".into()),
            connectors: (!connectors[i].is_empty()).then(|| Connectors { connectors: connectors[i].iter().map(|v| connector(v)).collect() }),
            parameter_bindings: (!params[i].is_empty()).then(|| ParameterBindings {
                bindings: vec![ParameterBinding {
                    values: Some(ParameterValues {
                        set: Some(ParameterSet {
                            version: "1.0".into(),
                            name: format!("{} parameters", d.name),
                            parameters: Some(Parameters { parameters: std::mem::take(&mut params[i]) }),
                            ..Default::default()
                        }),
                    }),
                    ..Default::default()
                }],
            }),
        })
        .collect();
    let connections: Vec<Connection> = s
        .connections
        .iter()
        .map(|c| Connection {
            start_element: Some(c.from.instance.clone()),
            start_connector: c.from.variable.clone(),
            end_element: Some(c.to.instance.clone()),
            end_connector: c.to.variable.clone(),
            ..Default::default()
        })
        .collect();

    // Input tables: the CSV files into resources/, described in the fescycle annotation.
    let mut tables = Vec::new();
    let mut table_files: Vec<(String, PathBuf)> = Vec::new();
    let mut used: HashSet<String> = resources.iter().map(|r| r.0.clone()).collect();
    for t in &s.inputs {
        let file = t.file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "table.csv".into());
        let mut name = format!("resources/{file}");
        let mut k = 2;
        while !used.insert(name.clone()) {
            name = format!("resources/{k}-{file}");
            k += 1;
        }
        table_files.push((name.clone(), t.file.clone()));
        let targets: Vec<String> = t.columns.iter().map(|c| c.1.to_string()).collect();
        notes.push(format!(
            "the input table {} (driving {}) is carried in the fescycle annotation: libcosim and FMPy do not apply it",
            t.file.display(),
            targets.join(", ")
        ));
        tables.push(InputTable {
            file: name,
            x: t.x.as_ref().map(|x| x.to_string()),
            x_column: t.x_column.clone(),
            period: t.period,
            interpolation: match t.interpolation {
                Interpolation::Linear => "linear".into(),
                Interpolation::Hold => "hold".into(),
            },
            columns: t
                .columns
                .iter()
                .map(|(n, target, unit)| InputColumn { name: n.clone(), target: target.to_string(), unit: unit.clone() })
                .collect(),
        });
    }

    let fescycle = FescycleScenario {
        algorithm: match s.algorithm {
            Algorithm::GaussSeidel => "gauss-seidel".into(),
            Algorithm::Jacobi => "jacobi".into(),
        },
        order: s.order.iter().map(|&i| s.instances[i].name.as_str()).collect::<Vec<_>>().join(" "),
        initialization: Some(
            match s.initialization {
                Initialization::Exchange => "exchange",
                Initialization::ZeroInputs => "zero-inputs",
            }
            .into(),
        ),
        time_grid: Some(
            match s.time_grid {
                TimeGrid::StepCount => "step-count",
                TimeGrid::Nanoseconds => "nanoseconds",
            }
            .into(),
        ),
        step: s.step,
        record_every: (s.record.every != 1).then_some(s.record.every),
        metrics_from: (s.metrics.from_time != s.start_time).then_some(s.metrics.from_time),
        record: Record { variables: s.record.variables.iter().map(|v| NamedRef { name: v.to_string() }).collect() },
        inputs: tables,
    };
    let n_connectors = components.iter().map(|c| c.connectors.as_ref().map_or(0, |k| k.connectors.len())).sum();
    let ssd = Ssd {
        xmlns_ssd: SSD_NS,
        xmlns_ssc: SSC_NS,
        xmlns_ssv: SSV_NS,
        xmlns_osp: OSP_NS,
        xmlns_fescycle: FESCYCLE_NS,
        version: "1.0".into(),
        name: s.name.clone(),
        description: (!s.description.is_empty()).then(|| s.description.clone()),
        generation_tool: Some(format!("fescycle {}", env!("CARGO_PKG_VERSION"))),
        system: super::xml::System {
            name: s.name.clone(),
            description: None,
            connectors: None,
            parameter_bindings: None,
            elements: Some(Elements { components, ..Default::default() }),
            connections: (!connections.is_empty()).then(|| Connections { connections }),
        },
        units: (!units.is_empty())
            .then(|| Units { units: units.into_iter().map(|(name, base)| Unit { name, base }).collect() }),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(s.start_time),
            stop_time: Some(s.stop_time),
            annotations: Some(Annotations {
                annotations: vec![Annotation {
                    annotation_type: OSP_TYPE.into(),
                    algorithm: Some(OspAlgorithm { fixed_step: Some(FixedStep { base_step_size: s.step }) }),
                    scenario: None,
                }],
            }),
        }),
        annotations: Some(Annotations {
            annotations: vec![Annotation { annotation_type: FESCYCLE_TYPE.into(), algorithm: None, scenario: Some(fescycle) }],
        }),
    };
    let text = to_xml(&ssd)?;
    write_archive(out, replace, &text, resources.iter().chain(&table_files))?;
    Ok(Exported {
        path: out.to_path_buf(),
        components: s.instances.len(),
        connectors: n_connectors,
        connections: s.connections.len(),
        parameters: resolved.len(),
        tables: s.inputs.len(),
        notes,
    })
}

/// The SSD as indented XML with its declaration.
pub(super) fn to_xml<T: Serialize>(value: &T) -> Result<String> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    value.serialize(ser).map_err(|e| Error::Tool { what: "export-ssp", message: format!("cannot write the SSD: {e}") })?;
    Ok(format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"))
}

/// `out` may be written: absent, or (with `replace`) a regular file; never a symbolic link.
fn check_destination(out: &Path, replace: bool) -> Result<()> {
    let refuse = |message: String| Error::Tool { what: "export-ssp", message: format!("{}: {message}", out.display()) };
    match std::fs::symlink_metadata(out) {
        Err(_) => Ok(()),
        Ok(m) if m.file_type().is_symlink() => {
            Err(refuse("is a symbolic link; export-ssp does not write through one (remove it, or choose another path)".into()))
        }
        Ok(m) if !m.is_file() => Err(refuse("exists and is not a regular file (a folder, a device, ...); choose another path".into())),
        Ok(_) if !replace => Err(refuse("already exists; pass --force to replace it".into())),
        Ok(_) => Ok(()),
    }
}

fn write_archive<'a>(out: &Path, replace: bool, ssd: &str, files: impl Iterator<Item = &'a (String, PathBuf)>) -> Result<()> {
    let dir = match out.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, "create the output directory", e))?;
            dir
        }
        None => Path::new("."),
    };
    // Built in memory (the FMUs are a few MB), so a write error is never a ZipWriter's
    // message on drop, then written beside `out` and renamed into place.
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let zerr = |e: zip::result::ZipError| Error::io(out, "write the SSP archive", std::io::Error::other(e));
    zip.start_file("SystemStructure.ssd", opts).map_err(zerr)?;
    zip.write_all(ssd.as_bytes()).map_err(|e| Error::io(out, "write the SSP archive", e))?;
    for (name, path) in files {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, "read a file for the SSP archive", e))?;
        zip.start_file(name.as_str(), opts).map_err(zerr)?;
        zip.write_all(&bytes).map_err(|e| Error::io(out, "write the SSP archive", e))?;
    }
    let bytes = zip.finish().map_err(zerr)?.into_inner();
    let mut tmp = tempfile::Builder::new()
        .prefix(".fescycle-export-")
        .suffix(".ssp")
        .tempfile_in(dir)
        .map_err(|e| Error::io(out, "create a temporary file beside it (the archive is written there, then renamed)", e))?;
    tmp.write_all(&bytes).and_then(|_| tmp.as_file().sync_all()).map_err(|e| Error::io(tmp.path().to_path_buf(), "write the SSP archive", e))?;
    #[cfg(unix)]
    {
        // A temporary file is private (0600); the archive is as readable as a created file.
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644));
    }
    // Checked again just before: `out` may have changed meanwhile (rename never follows a link).
    let replace = replace && std::fs::symlink_metadata(out).is_ok_and(|m| m.is_file());
    let persisted = if replace { tmp.persist(out) } else { tmp.persist_noclobber(out) };
    persisted.map_err(|e| Error::io(out, "write the SSP archive", e.error))?;
    Ok(())
}
