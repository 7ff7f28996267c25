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
    let dir = tempfile::tempdir().unwrap();
    let mut changed = Vec::new();
    for (name, digest) in committed() {
        let s = Scenario::from_file(&fescycle::paths::find_scenario(&name).unwrap()).unwrap();
        let opts = RunOptions { out_dir: dir.path().join(&name), build: BuildOptions { fmu_dir: common::fmu_dir(), monolithic: false, metrics: true } };
        let out = run(&s, &opts, None, &()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let bytes = std::fs::read(&out.csv).unwrap();
        let now = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect::<String>();
        if now != digest {
            changed.push(format!("{name}: {now} (recorded {digest})"));
        }
    }
    assert!(
        changed.is_empty(),
        "results.csv changed for:\n  {}\nIf the change is intended, run `cargo xtask digests` and commit orchestrator/scenarios/results.sha256",
        changed.join("\n  ")
    );
}
