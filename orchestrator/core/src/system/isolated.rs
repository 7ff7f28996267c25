//! Instances run in a worker process of their own (`[simulation] isolation`, see
//! [`crate::scenario::Isolation`]): the master reads only the FMU's modelDescription (to
//! resolve the scenario's names) and never loads its library; the instance is a
//! [`fmi2_import::remote::RemoteInstance`], the same [`Slave`] to the master as one loaded
//! here, so connections, recording and stepping do not change. A crash of the library is
//! an error of the call that was running ([`fmi2_import::Error::WorkerDied`]): the run ends
//! with status "failed", its rows kept.

use crate::error::Result;
use fmi2_import::{ModelInfo, Slave};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The model description of `path`, read once per file of a build (`cache`).
pub(super) fn model_info(path: &Path, cache: &mut HashMap<PathBuf, Arc<ModelInfo>>) -> Result<Arc<ModelInfo>> {
    let key = std::fs::canonicalize(path).unwrap_or(path.to_path_buf());
    if let Some(info) = cache.get(&key) {
        return Ok(info.clone());
    }
    let info = Arc::new(fmi2_import::read_model_info(path)?);
    cache.insert(key, info.clone());
    Ok(info)
}

/// Instance `name` of `path` in a new worker process.
pub(super) fn spawn(path: &Path, name: &str) -> Result<Box<dyn Slave>> {
    Ok(Box::new(fmi2_import::remote::RemoteInstance::spawn(path, name)?))
}

/// The FMU files of the isolated instances, each once, in order.
pub(super) fn files(isolated: &[Option<PathBuf>]) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = Vec::new();
    for p in isolated.iter().flatten() {
        if !out.contains(p) {
            out.push(p.clone());
        }
    }
    out
}
