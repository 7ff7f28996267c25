//! The README's scenario results cannot drift: every scenario row of
//! `orchestrator/results.toml` is run again through the packaged FMUs and rendered as
//! `fescycle results` renders it, and the table must equal the one between the README's
//! `<!-- results:scenarios -->` markers. After a change of the models or the scenarios,
//! `cargo xtask results --scenarios-only` (or `cargo xtask results`) rewrites it.

#![allow(clippy::result_large_err)]
use crate::common;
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
    let committed = fescycle_cli::readme::section(&readme, "scenarios").expect("README: no <!-- results:scenarios --> markers");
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

/// `fescycle results --write FILE --section NAME=TEXT_FILE` (what the Python package's
/// comparisons call) writes a table made elsewhere between its markers and runs nothing.
#[test]
fn results_writes_a_given_section_between_its_markers() {
    let d = tempfile::tempdir().unwrap();
    let readme = d.path().join("README.md").display().to_string();
    std::fs::write(&readme, "# r\n<!-- results:python-moo -->\nold\n<!-- /results:python-moo -->\nrest\n").unwrap();
    let table = d.path().join("moo.md").display().to_string();
    std::fs::write(&table, "| a |\n|---|").unwrap();
    let fescycle = |args: &[&str]| std::process::Command::new(env!("CARGO_BIN_EXE_fescycle")).arg("results").args(args).output().unwrap();
    let o = fescycle(&["--write", &readme, "--section", &format!("python-moo={table}")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the file's text with a final newline, the rest of the file as it was
    assert_eq!(std::fs::read_to_string(&readme).unwrap(), "# r\n<!-- results:python-moo -->\n| a |\n|---|\n<!-- /results:python-moo -->\nrest\n");

    let o = fescycle(&["--write", &readme, "--section", &format!("learning={table}")]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("README.md") && err.contains("no <!-- results:learning -->"), "{err}");
    let o = fescycle(&["--write", &readme, "--section", "python-moo"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("is not NAME=FILE"));
    let o = fescycle(&["--section", &format!("python-moo={table}")]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--write"), "--section needs --write");
}
