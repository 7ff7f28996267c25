//! Every shipped scenario's `results.csv` is byte for byte what `orchestrator/scenarios/
//! results.sha256` records (the FMU path). A change of behaviour anywhere (a model, the
//! glue, the importer, the master, the results writer) shows here as a changed digest; when
//! the change is intended, `cargo xtask digests` records the new ones, and the diff of that
//! file is part of the change.

use crate::common;

use fescycle::TomlFile;
use fescycle::run::{run, RunOptions};
use fescycle::scenario::Scenario;
use fescycle::system::BuildOptions;
use sha2::{Digest, Sha256};

fn committed() -> Vec<(String, String)> {
    let path = fescycle::paths::scenarios_dir().join("results.sha256");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let (d, n) = l.split_once("  ").unwrap_or_else(|| panic!("{}: bad line {l:?}", path.display()));
            (n.trim().to_string(), d.trim().to_string())
        })
        .collect()
}

#[test]
fn every_shipped_scenario_has_a_recorded_digest() {
    let recorded: Vec<String> = committed().into_iter().map(|c| c.0).collect();
    let shipped: Vec<String> = fescycle::paths::list_scenarios().into_iter().map(|s| s.0).collect();
    assert_eq!(recorded.iter().collect::<std::collections::BTreeSet<_>>(), shipped.iter().collect(), "results.sha256 lists every shipped scenario");
}

#[test]
fn shipped_results_are_byte_identical_to_the_recorded_digests() {
    same_digests(common::fmu_dir(), "");
}

/// The FMI 3.0 archives (`target/fmu3`) give every shipped scenario the results of the FMI
/// 2.0 ones, byte for byte (issue 28).
#[test]
fn shipped_results_on_the_fmi3_fmus_are_the_recorded_digests() {
    same_digests(common::fmu3_dir(), " (FMI 3.0 FMUs)");
}

fn same_digests(fmu_dir: std::path::PathBuf, what: &str) {
    let dir = tempfile::tempdir().unwrap();
    let mut changed = Vec::new();
    for (name, digest) in committed() {
        let s = Scenario::from_file(&fescycle::paths::find_scenario(&name).unwrap()).unwrap();
        let opts = RunOptions { out_dir: dir.path().join(&name), build: BuildOptions { fmu_dir: fmu_dir.clone(), monolithic: false, metrics: true } };
        let out = run(&s, &opts, None, &()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let bytes = std::fs::read(&out.csv).unwrap();
        let now = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect::<String>();
        if now != digest {
            changed.push(format!("{name}: {now} (recorded {digest})"));
        }
    }
    assert!(
        changed.is_empty(),
        "results.csv{what} changed for:\n  {}\nIf the change is intended, run `cargo xtask digests` and commit orchestrator/scenarios/results.sha256",
        changed.join("\n  ")
    );
}

/// Every numeric leaf of `a` and `b` (two summaries' `metrics`) with its path.
fn leaves(v: &serde_json::Value, path: String, out: &mut Vec<(String, f64)>) {
    match v {
        serde_json::Value::Number(n) => out.push((path, n.as_f64().unwrap_or(f64::NAN))),
        serde_json::Value::Object(m) => m.iter().for_each(|(k, x)| leaves(x, format!("{path}.{k}"), out)),
        serde_json::Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| leaves(x, format!("{path}[{i}]"), out)),
        _ => {}
    }
}

/// The bike's crank-angle table (`kinematics = "tabulated"`, the default) against the exact
/// closed-chain solution in every stage: every metric of every shipped scenario agrees to
/// 1e-6 relative (a metric that is zero in one path is zero in the other to 1e-12).
#[test]
fn the_crank_table_moves_no_shipped_metric_by_more_than_1e_6() {
    let dir = tempfile::tempdir().unwrap();
    let mut worst = (0.0f64, String::new());
    for (name, _) in fescycle::paths::list_scenarios() {
        let tabulated = Scenario::from_file(&fescycle::paths::find_scenario(&name).unwrap()).unwrap();
        let mut exact = tabulated.clone();
        let bikes: Vec<String> = tabulated.models().into_iter().filter(|m| m.1 == "fes_bike").map(|m| m.0).collect();
        for b in &bikes {
            let target = fescycle::scenario::VarRef { instance: b.clone(), variable: "kinematics".into(), at: Default::default() };
            exact.parameters.push(fescycle::scenario::Override::new(target, fescycle::scenario::ParamValue::Text("exact".into())));
        }
        let metrics = |s: &Scenario, tag: &str| {
            let opts = RunOptions { out_dir: dir.path().join(format!("{name}-{tag}")), build: BuildOptions { fmu_dir: common::fmu_dir(), monolithic: false, metrics: true } };
            let out = run(s, &opts, None, &()).unwrap_or_else(|e| panic!("{name} ({tag}): {e}"));
            let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out.summary_file).unwrap()).unwrap();
            let mut v = Vec::new();
            leaves(&summary["metrics"], String::new(), &mut v);
            v
        };
        let (t, e) = (metrics(&tabulated, "tabulated"), metrics(&exact, "exact"));
        assert_eq!(t.len(), e.len(), "{name}: the same metrics");
        assert!(!t.is_empty(), "{name}: no metrics");
        for ((path, a), (_, b)) in t.iter().zip(&e) {
            let scale = a.abs().max(b.abs());
            let rel = if scale < 1e-12 { 0.0 } else { (a - b).abs() / scale };
            assert!(rel <= 1e-6 || (a - b).abs() <= 1e-12, "{name}{path}: tabulated {a} vs exact {b} ({rel:e} relative)");
            if rel > worst.0 {
                worst = (rel, format!("{name}{path}: {a} vs {b}"));
            }
        }
    }
    println!("largest relative difference tabulated vs exact: {:e} ({})", worst.0, worst.1);
}
