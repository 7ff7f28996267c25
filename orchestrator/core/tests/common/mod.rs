//! Shared helpers of the integration tests.
#![allow(dead_code, clippy::result_large_err)]

use fescycle::TomlFile;
use fescycle::observe::{Column, Observer};
use fescycle::system::{BuildOptions, RunControl, System};
use fescycle::scenario::Scenario;
use std::path::{Path, PathBuf};

/// The packaged FMUs' directory ($FES_FMU_DIR or <workspace>/target/fmu). Panics (the test
/// fails, it is not skipped) when they are missing.
pub fn fmu_dir() -> PathBuf {
    let dir = fescycle::paths::fmu_dir(None);
    for f in ["fes_bike.fmu", "fes_muscle.fmu", "fes_controller.fmu"] {
        assert!(
            dir.join(f).is_file(),
            "{} is missing: run `cargo xtask package` (from the workspace root) to build the FMUs, or set FES_FMU_DIR",
            dir.join(f).display()
        );
    }
    dir
}

/// The FMI 3.0 archives ($FES_FMU3_DIR, else the FMI 2.0 folder's name with "3":
/// target/fmu3). Panics (the test fails) when they are missing.
pub fn fmu3_dir() -> PathBuf {
    let dir = std::env::var_os("FES_FMU3_DIR").map(PathBuf::from).unwrap_or_else(|| {
        let d = fmu_dir();
        let name = d.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        d.with_file_name(format!("{name}3"))
    });
    for f in ["fes_bike.fmu", "fes_muscle.fmu", "fes_controller.fmu"] {
        assert!(dir.join(f).is_file(), "{} is missing: run `cargo xtask package`, or set FES_FMU3_DIR", dir.join(f).display());
    }
    dir
}

/// The packaged test FMUs' directory ($FES_TEST_FMU_DIR or <workspace>/target/fmu-test).
/// Panics (the test fails) when feature_probe.fmu is missing.
pub fn test_fmu_dir() -> PathBuf {
    let dir = std::env::var_os("FES_TEST_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu-test"));
    let f = dir.join("feature_probe.fmu");
    assert!(
        f.is_file(),
        "{} is missing: run `cargo xtask package --tests` (from the workspace root), or set FES_TEST_FMU_DIR",
        f.display()
    );
    dir
}

pub fn example_path() -> PathBuf {
    fescycle::paths::scenarios_dir().join("example.toml")
}

/// The shipped example scenario's text.
pub fn example_text() -> String {
    std::fs::read_to_string(example_path()).unwrap()
}

/// Parse scenario text as if it were the file `dir/name`, written there (so relative files
/// resolve against `dir`).
pub fn scenario_in(dir: &Path, name: &str, text: &str) -> fescycle::Result<Scenario> {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    Scenario::from_file(&p)
}

/// Build options for the FMU path or the monolithic path.
pub fn opts(monolithic: bool) -> BuildOptions {
    BuildOptions { fmu_dir: fmu_dir(), monolithic, metrics: false }
}

/// Records every sample in memory.
#[derive(Default)]
pub struct Memory {
    pub columns: Vec<Column>,
    pub times: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
    /// The String columns of each row (in column order).
    pub texts: Vec<Vec<String>>,
}

impl Observer for Memory {
    fn start(&mut self, columns: &[Column]) -> fescycle::Result<()> {
        self.columns = columns.to_vec();
        Ok(())
    }
    fn texts(&mut self, texts: &[String]) -> fescycle::Result<()> {
        self.texts.push(texts.to_vec());
        Ok(())
    }
    fn sample(&mut self, t: f64, values: &[f64]) -> fescycle::Result<()> {
        self.times.push(t);
        self.rows.push(values.to_vec());
        Ok(())
    }
}

/// Build and run a scenario, returning the samples.
pub fn run_memory(s: &Scenario, monolithic: bool) -> Memory {
    let mut sys = System::build(s, &opts(monolithic)).unwrap_or_else(|e| panic!("{e}"));
    let mut m = Memory::default();
    sys.run(&mut [&mut m], RunControl::default()).unwrap_or_else(|e| panic!("{e}"));
    m
}

/// The error message of building `text` (as file `dir/t.toml`) against the FMUs.
pub fn build_error(dir: &Path, text: &str) -> String {
    let s = match scenario_in(dir, "t.toml", text) {
        Ok(s) => s,
        Err(e) => return e.to_string(),
    };
    match System::build(&s, &opts(false)).and_then(|mut sys| sys.initialize()) {
        Ok(()) => panic!("the scenario was expected to fail:\n{text}"),
        Err(e) => e.to_string(),
    }
}
