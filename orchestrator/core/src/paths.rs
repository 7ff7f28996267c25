//! Where FMUs and the shipped scenarios are found.

use crate::error::{Error, Location, Result};
use std::path::{Path, PathBuf};

/// Environment variable naming the directory of the `.fmu` files.
pub const FMU_DIR_ENV: &str = "FES_FMU_DIR";

/// The workspace this crate was built in (its source tree: where `cargo xtask package` puts
/// the FMUs and where the shipped scenario and experiment files are). Every default derived
/// from it can be overridden by a flag or an environment variable.
pub fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.ancestors().nth(2).unwrap_or(manifest).to_path_buf()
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

/// The directory a file's relative names resolve against: its parent, `.` for a bare file
/// name (`sc.toml`, whose parent is the empty path); `None` for a scenario built in code.
pub fn dir_of(file: &Path) -> Option<&Path> {
    if file.as_os_str().is_empty() {
        return None;
    }
    match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => Some(d),
        _ => Some(Path::new(".")),
    }
}

/// The file an `[instances]` entry names: an absolute path as is; a relative one next to the
/// scenario file when it exists there (`sc.toml` given as a bare name: in the current
/// directory), else in `fmu_dir`.
pub fn resolve_fmu(name: &str, scenario_file: &Path, fmu_dir: &Path, at: &Location) -> Result<PathBuf> {
    let p = Path::new(name);
    let mut searched = Vec::new();
    if p.is_absolute() {
        if p.is_file() {
            return Ok(p.to_path_buf());
        }
        searched.push(p.to_path_buf());
    } else {
        if let Some(dir) = dir_of(scenario_file) {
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

/// Environment variable naming the directory of the shipped scenarios.
pub const SCENARIO_DIR_ENV: &str = "FES_SCENARIO_DIR";

/// A directory of TOML files that commands accept by name (the file stem) as well as by path:
/// the shipped scenarios ([`scenarios`]), the shipped experiments (`fescycle-experiments`).
#[derive(Clone, Debug)]
pub struct Shipped {
    /// What the files are ("scenario", "experiment"), for messages.
    pub kind: &'static str,
    pub dir: PathBuf,
}

impl Shipped {
    /// `$env` when set, else `default`.
    pub fn from_env(kind: &'static str, env: &str, default: PathBuf) -> Shipped {
        let dir = std::env::var_os(env).filter(|p| !p.is_empty()).map(PathBuf::from).unwrap_or(default);
        Shipped { kind, dir }
    }

    /// An argument: an existing file, else a shipped file by name (with or without `.toml`).
    pub fn find(&self, arg: &str) -> Result<PathBuf> {
        let p = Path::new(arg);
        if p.is_file() || (self.kind == "scenario" && p.is_dir() && p.join("SystemStructure.ssd").is_file()) {
            return Ok(p.to_path_buf());
        }
        let stem = arg.strip_suffix(".toml").unwrap_or(arg);
        let shipped = self.dir.join(format!("{stem}.toml"));
        if !arg.contains('/') && shipped.is_file() {
            return Ok(shipped);
        }
        let names: Vec<String> = self.list().into_iter().map(|s| s.0).collect();
        Err(Error::io(
            p,
            if self.kind == "scenario" { "find the scenario" } else { "find the experiment" },
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!(
                    "no such file, and no shipped {} of that name in {} (shipped: {})",
                    self.kind,
                    self.dir.display(),
                    if names.is_empty() { "none".into() } else { names.join(", ") }
                ),
            ),
        ))
    }

    /// The shipped files: (name = file stem, path), sorted by name.
    pub fn list(&self) -> Vec<(String, PathBuf)> {
        let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(&self.dir)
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
}

/// The shipped scenarios: `$FES_SCENARIO_DIR`, else `<workspace>/orchestrator/scenarios`.
pub fn scenarios() -> Shipped {
    Shipped::from_env("scenario", SCENARIO_DIR_ENV, workspace_root().join("orchestrator").join("scenarios"))
}

/// The shipped scenarios' directory ([`scenarios`]).
pub fn scenarios_dir() -> PathBuf {
    scenarios().dir
}

/// A scenario argument: an existing file, else a shipped scenario by name (file stem).
pub fn find_scenario(arg: &str) -> Result<PathBuf> {
    scenarios().find(arg)
}

/// Shipped scenarios: (name = file stem, path), sorted by name.
pub fn list_scenarios() -> Vec<(String, PathBuf)> {
    scenarios().list()
}
