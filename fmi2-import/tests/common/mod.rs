//! Shared helpers of `fmi2-import`'s tests: the packaged FMUs and edited copies of them.
#![allow(dead_code)]

pub mod rezip;

use std::path::{Path, PathBuf};

/// The packaged FMUs' directory ($FES_FMU_DIR or <workspace>/target/fmu). Panics (the test
/// fails, it is not skipped) when `fes_bike.fmu` is missing.
pub fn fmu_dir() -> PathBuf {
    let dir = std::env::var_os("FES_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu"));
    assert!(
        dir.join("fes_bike.fmu").is_file(),
        "{} is missing: run `cargo xtask package` first (or set FES_FMU_DIR)",
        dir.join("fes_bike.fmu").display()
    );
    dir
}

/// The FMI 3.0 archives ($FES_FMU3_DIR or the FMI 2.0 folder's name with "3": target/fmu3).
pub fn fmu3_dir() -> PathBuf {
    let dir = std::env::var_os("FES_FMU3_DIR").map(PathBuf::from).unwrap_or_else(|| {
        let d = fmu_dir();
        d.with_file_name(format!("{}3", d.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()))
    });
    assert!(
        dir.join("fes_bike.fmu").is_file(),
        "{} is missing: run `cargo xtask package` first (or set FES_FMU3_DIR)",
        dir.join("fes_bike.fmu").display()
    );
    dir
}
