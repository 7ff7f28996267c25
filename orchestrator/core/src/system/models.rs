//! Phase 1 of building a [`super::System`], the models: each instance's model description
//! and how it is instantiated (an FMU opened once per file and process, a model crate linked
//! directly, or a worker process for `isolation`), and `instance.variable` looked up in them.

use super::BuildOptions;
use crate::error::{Error, Result};
use crate::linked::{linked_model_info, linked_slave};
use crate::paths;
use crate::scenario::Scenario;
use crate::values::{clip, VarRef};
use fmi2_import::{Fmu, ModelInfo, Slave, VarInfo};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Each instance's model: an FMU (opened once per file) or a model crate linked directly.
pub(super) struct Models {
    pub(super) infos: Vec<Arc<ModelInfo>>,
    /// The FMU of each instance (`None` on the monolithic path).
    pub(super) fmu_of: Vec<Option<Arc<Fmu>>>,
    /// The FMU files opened, each once.
    pub(super) fmus: Vec<Arc<Fmu>>,
    /// The FMU file of each instance run in a worker process (`isolation`), else `None`.
    pub(super) isolated: Vec<Option<PathBuf>>,
}

impl Models {
    pub(super) fn resolve(scenario: &Scenario, opts: &BuildOptions) -> Result<Models> {
        let n = scenario.instances.len();
        let mut m = Models { infos: Vec::with_capacity(n), fmu_of: Vec::with_capacity(n), fmus: Vec::new(), isolated: vec![None; n] };
        let mut loaded: HashMap<PathBuf, (Arc<Fmu>, Arc<ModelInfo>)> = HashMap::new();
        let mut described: HashMap<PathBuf, Arc<ModelInfo>> = HashMap::new();
        for (i, decl) in scenario.instances.iter().enumerate() {
            if !opts.monolithic && scenario.isolated(i) {
                // Run in a worker process: only its modelDescription is read here.
                let path = paths::resolve_fmu(&decl.fmu, &scenario.path, &opts.fmu_dir, &decl.at)?;
                m.infos.push(super::isolated::model_info(&path, &mut described)?);
                m.fmu_of.push(None);
                m.isolated[i] = Some(path);
            } else if opts.monolithic {
                let id = Path::new(&decl.fmu).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                let info =
                    linked_model_info(&id).ok_or_else(|| Error::UnknownModel { at: decl.at.clone(), model: id.clone() })?;
                m.infos.push(Arc::new(info));
                m.fmu_of.push(None);
            } else {
                let path = paths::resolve_fmu(&decl.fmu, &scenario.path, &opts.fmu_dir, &decl.at)?;
                let key = std::fs::canonicalize(&path).unwrap_or(path.clone());
                let (fmu, info) = match loaded.get(&key) {
                    Some(x) => x.clone(),
                    None => {
                        let fmu = open_shared(&path, &key)?;
                        let info = Arc::new(fmu.info().clone());
                        m.fmus.push(fmu.clone());
                        loaded.insert(key, (fmu.clone(), info.clone()));
                        (fmu, info)
                    }
                };
                m.infos.push(info);
                m.fmu_of.push(Some(fmu));
            }
        }
        Ok(m)
    }

    /// The scenario with the variables the metrics read appended to its record list.
    pub(super) fn with_metric_variables(&self, scenario: &Scenario) -> Scenario {
        let mut s = scenario.clone();
        let refs: Vec<&ModelInfo> = self.infos.iter().map(|a| &**a).collect();
        crate::metrics::add_to_record(&mut s, &refs);
        s
    }

    /// `instance.variable` resolved: the instance's index and the variable.
    pub(super) fn var(&self, scenario: &Scenario, r: &VarRef) -> Result<(usize, VarInfo)> {
        self.find(scenario, r).map(|(i, v)| (i, v.clone()))
    }

    /// [`Models::var`], borrowed.
    pub(super) fn find<'a>(&'a self, scenario: &Scenario, r: &VarRef) -> Result<(usize, &'a VarInfo)> {
        let i = scenario.instance_index(&r.instance).expect("instance names were checked when parsing");
        let info = &self.infos[i];
        let v = info.find(&r.variable).ok_or_else(|| Error::UnknownVariable {
            at: r.at.clone(),
            instance: r.instance.clone(),
            variable: clip(&r.variable).into_owned(),
            model: info.model_identifier.clone(),
            hint: info.hint(&r.variable),
        })?;
        Ok((i, v))
    }

    /// Phase 2: one instance of each model.
    pub(super) fn instantiate(&self, scenario: &Scenario) -> Result<Vec<Box<dyn Slave>>> {
        let mut slaves = Vec::with_capacity(scenario.instances.len());
        for (i, decl) in scenario.instances.iter().enumerate() {
            slaves.push(match (&self.fmu_of[i], &self.isolated[i]) {
                (Some(fmu), _) => Box::new(fmu.instantiate(&decl.name)?) as Box<dyn Slave>,
                (None, Some(path)) => super::isolated::spawn(path, &decl.name)?,
                (None, None) => linked_slave(&self.infos[i].model_identifier, &decl.name).expect("model checked when resolving"),
            });
        }
        Ok(slaves)
    }
}

/// The variables of a scenario's models, to check `instance.variable` names as a program
/// hands them over, before a system is built: of a million overrides the first unknown name
/// is an error at once, not after every one was read. Held, it keeps the FMUs open, so a
/// [`super::System::build`] of the same scenario meanwhile reuses them.
pub struct Catalogue(Models);

impl Catalogue {
    /// Open (or read the modelDescription of) every instance's model, as the build does.
    pub fn of(scenario: &Scenario, opts: &BuildOptions) -> Result<Catalogue> {
        Models::resolve(scenario, opts).map(Catalogue)
    }

    /// `r` names a variable of its instance's model; the error is the one the build gives.
    pub fn check(&self, scenario: &Scenario, r: &VarRef) -> Result<()> {
        self.0.find(scenario, r).map(|_| ())
    }
}

/// An FMU archive opened once per process while any system uses it: systems built from the
/// same file (unchanged since: same length and modification time) share its extracted folder
/// and loaded library, each with its own instances (our FMUs and FMI 2.0 allow several
/// instances of one loaded library). N systems of one scenario (a vectorised learning
/// environment, the workers of a sweep) so cost one unzip and one `dlopen` per FMU, not N.
fn open_shared(path: &Path, key: &Path) -> Result<Arc<Fmu>> {
    use std::sync::{Mutex, OnceLock, Weak};
    type Key = (PathBuf, u64, Option<std::time::SystemTime>);
    static OPEN: OnceLock<Mutex<HashMap<Key, Weak<Fmu>>>> = OnceLock::new();
    let meta = std::fs::metadata(path).ok();
    let k: Key = (key.to_path_buf(), meta.as_ref().map(|m| m.len()).unwrap_or(0), meta.and_then(|m| m.modified().ok()));
    let open = OPEN.get_or_init(|| Mutex::new(HashMap::new()));
    let mut map = open.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(fmu) = map.get(&k).and_then(Weak::upgrade) {
        return Ok(fmu);
    }
    let fmu = Fmu::open(path)?;
    map.retain(|_, w| w.strong_count() > 0);
    map.insert(k, Arc::downgrade(&fmu));
    Ok(fmu)
}
