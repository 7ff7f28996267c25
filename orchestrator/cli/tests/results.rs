//! The README's scenario results cannot drift: every scenario row of
//! `orchestrator/results.toml` is run again through the packaged FMUs and rendered as
//! `fescycle results` renders it, and the table must equal the one between the README's
//! `<!-- results:scenarios -->` markers. After a change of the models or the scenarios,
//! `cargo xtask results --scenarios-only` (or `cargo xtask results`) rewrites it.

#![allow(clippy::result_large_err)]
#[path = "../../core/tests/common/mod.rs"]
mod common;
use common::*;
use fescycle_experiments::results::{self, Options, Spec};

#[test]
fn the_readme_scenario_table_is_what_the_scenarios_give() {
    let spec = Spec::from_file(&results::spec_path()).unwrap();
    assert!(spec.scenarios.len() >= 9, "the spec lost its scenario rows");
    let d = tempfile::tempdir().unwrap();
    let rows = results::scenario_rows(&spec, &Options { out: d.path().to_path_buf(), build: fescycle::system::BuildOptions { metrics: true, ..opts(false) }, jobs: Some(1) }).unwrap();
    let table = fescycle_cli::commands::results::scenario_table(&rows);
    // every placeholder was filled with a number
    assert!(!table.contains('{') && !table.contains("NaN"), "{table}");
    let readme_path = fescycle::paths::workspace_root().join("README.md");
    let readme = std::fs::read_to_string(&readme_path).unwrap();
    let committed = results::section(&readme, "scenarios").expect("README: no <!-- results:scenarios --> markers");
    if committed != table {
        let diff: Vec<String> = committed
            .lines()
            .zip(table.lines())
            .filter(|(a, b)| a != b)
            .map(|(a, b)| format!("README:   {a}\nnow gives: {b}"))
            .collect();
        panic!(
            "the README's scenario results differ from what the scenarios give now; run `cargo xtask results --scenarios-only` (or `cargo xtask results`) and commit README.md\n{}",
            diff.join("\n")
        );
    }
}
