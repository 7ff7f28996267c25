//! `cargo xtask wheel`: the Python package `fescycle` as a wheel in `target/wheels/`, built
//! by maturin from `python/` (its native module compiled against the dependency tree
//! `cargo xtask package` built, the FMUs, scenarios and experiments as package data).

use crate::{package, root, target_dir};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Build the wheel with `python`'s maturin; returns the wheel file. With `package_first`,
/// packages the FMUs first (incremental), which also copies them and the shipped files into
/// `python/fescycle/data` (`cargo xtask test` has packaged them already).
pub fn build(python: &Path, package_first: bool) -> Result<PathBuf, String> {
    if package_first {
        package::package(&target_dir().join("fmu"), package::Platforms::choose(false))?;
    }
    let out = target_dir().join("wheels");
    // a stale wheel of another version must not be the one installed
    if out.is_dir() {
        for e in std::fs::read_dir(&out).map_err(|e| format!("cannot read {}: {e}", out.display()))?.flatten() {
            if e.path().extension().is_some_and(|x| x == "whl") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    eprintln!("==> maturin build --release (python/Cargo.toml) into {}", out.display());
    let status = Command::new(python)
        .current_dir(root())
        .args(["-m", "maturin", "build", "--release", "--quiet", "-m", "python/Cargo.toml", "--out"])
        .arg(&out)
        .env("CARGO_TARGET_DIR", target_dir())
        .status()
        .map_err(|e| format!("cannot run {} -m maturin: {e}", python.display()))?;
    if !status.success() {
        return Err(format!("maturin build failed ({status}); is maturin installed in {}? (pip install maturin)", python.display()));
    }
    let wheels: Vec<PathBuf> = std::fs::read_dir(&out)
        .map_err(|e| format!("cannot read {}: {e}", out.display()))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "whl"))
        .collect();
    match wheels.as_slice() {
        [one] => Ok(one.clone()),
        [] => Err(format!("maturin wrote no wheel into {}", out.display())),
        many => Err(format!("maturin wrote {} wheels into {}", many.len(), out.display())),
    }
}

/// Install `wheel` into `python`'s environment (its dependencies are the venv's already).
pub fn install(python: &Path, wheel: &Path) -> Result<(), String> {
    let status = Command::new(python)
        .args(["-m", "pip", "install", "--quiet", "--force-reinstall", "--no-deps"])
        .arg(wheel)
        .status()
        .map_err(|e| format!("cannot run pip: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("pip install {} failed ({status})", wheel.display()))
    }
}
