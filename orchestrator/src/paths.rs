//! Where FMUs and the shipped scenarios are found.

use crate::error::{Error, Location, Result};
use std::path::{Path, PathBuf};

/// Environment variable naming the directory of the `.fmu` files.
pub const FMU_DIR_ENV: &str = "FES_FMU_DIR";

/// The workspace root this crate was built in.
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// The FMU directory: `explicit` (`--fmu-dir`), else `$FES_FMU_DIR`, else
/// `<workspace>/target/fmu` (where `cargo xtask package` writes them).
pub fn fmu_dir(explicit: Option<&Path>) -> PathBuf {
    if let Some(p) = explicit {
        return p.to_path_buf();
    }
    if let Some(p) = std::env::var_os(FMU_DIR_ENV).filter(|p| !p.is_empty()) {
        return PathBuf::from(p);
    }
    workspace_root().join("target").join("fmu")
}

/// The file an `[instances]` entry names: an absolute path as is; a relative one next to the
/// scenario file when it exists there, else in `fmu_dir`.
pub fn resolve_fmu(name: &str, scenario_file: &Path, fmu_dir: &Path, at: &Location) -> Result<PathBuf> {
    let p = Path::new(name);
    let mut searched = Vec::new();
    if p.is_absolute() {
        if p.is_file() {
            return Ok(p.to_path_buf());
        }
        searched.push(p.to_path_buf());
    } else {
        if let Some(dir) = scenario_file.parent().filter(|d| !d.as_os_str().is_empty()) {
            let c = dir.join(p);
            if c.is_file() {
                return Ok(c);
            }
            searched.push(c);
        }
        let c = fmu_dir.join(p);
        if c.is_file() {
            return Ok(c);
        }
        searched.push(c);
    }
    Err(Error::MissingFmu {
        at: at.clone(),
        name: name.to_string(),
        searched: searched.iter().map(|s| s.display().to_string()).collect::<Vec<_>>().join(" and "),
    })
}

/// The shipped scenarios' directory (`orchestrator/scenarios`).
pub fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// A scenario argument: an existing file, else a shipped scenario by name (file stem).
pub fn find_scenario(arg: &str) -> Result<PathBuf> {
    let p = Path::new(arg);
    if p.is_file() {
        return Ok(p.to_path_buf());
    }
    let stem = arg.strip_suffix(".toml").unwrap_or(arg);
    let shipped = scenarios_dir().join(format!("{stem}.toml"));
    if !arg.contains('/') && shipped.is_file() {
        return Ok(shipped);
    }
    let names: Vec<String> = list_scenarios().into_iter().map(|s| s.0).collect();
    Err(Error::Io {
        path: p.to_path_buf(),
        what: "find the scenario",
        source: std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!(
                "no such file, and no shipped scenario of that name (shipped: {})",
                if names.is_empty() { "none".into() } else { names.join(", ") }
            ),
        ),
    })
}

/// Shipped scenarios: (name = file stem, path), sorted by name.
pub fn list_scenarios() -> Vec<(String, PathBuf)> {
    let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(scenarios_dir())
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter_map(|p| Some((p.file_stem()?.to_string_lossy().into_owned(), p)))
        .collect();
    v.sort();
    v
}
