//! Where a run finds its FMUs and where it writes (issue 23, findings 7 and 10): a scenario
//! given by its bare file name finds the FMUs beside it; one writer per output folder, so
//! concurrent runs into one folder never leave a truncated table.

#![allow(clippy::result_large_err)]
use crate::common;
use fescycle::TomlFile;
use std::path::Path;
use std::process::Command;

fn fescycle() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fescycle"))
}

const SC: &str = "[simulation]\nstop_time = 0.05\nstep = 0.005\n[instances]\nbike = \"evil.fmu\"\n";

#[test]
fn a_bare_scenario_file_name_finds_the_fmus_beside_it() {
    let fmus = common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    std::fs::copy(fmus.join("fes_bike.fmu"), d.path().join("evil.fmu")).unwrap();
    std::fs::write(d.path().join("sc.toml"), SC).unwrap();
    let empty = d.path().join("no-fmus-here");
    std::fs::create_dir(&empty).unwrap();
    for arg in ["sc.toml", "./sc.toml"] {
        // the FMU directory holds nothing: only the scenario's own folder (the current one) can
        let o = fescycle().current_dir(d.path()).args(["validate", arg]).env("FES_FMU_DIR", &empty).output().unwrap();
        assert!(o.status.success(), "{arg}: {}", String::from_utf8_lossy(&o.stderr));
    }
    // and a bare name of a file that is not there still says where it looked
    std::fs::remove_file(d.path().join("evil.fmu")).unwrap();
    let o = fescycle().current_dir(d.path()).args(["validate", "sc.toml"]).env("FES_FMU_DIR", &empty).output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("looked for ./evil.fmu and "), "{e}");
}

/// The data rows of a results table.
fn data_rows(csv: &Path) -> usize {
    std::fs::read_to_string(csv).unwrap().lines().count() - 1
}

#[test]
fn concurrent_runs_into_one_folder_each_complete_or_are_refused() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("same");
    // ch4.5.2 for 200 s (about 0.6 s of work each), 4 runs started together into one folder
    let text = std::fs::read_to_string(fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    let sc = d.path().join("long.toml");
    std::fs::write(&sc, text.replacen("stop_time = 20.0", "stop_time = 200.0", 1)).unwrap();
    let run = || fescycle().args(["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--no-figures"]).output().unwrap();
    let children: Vec<_> = (0..4)
        .map(|_| {
            fescycle()
                .args(["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--no-figures"])
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut completed = 0;
    for c in children {
        let o = c.wait_with_output().unwrap();
        if o.status.success() {
            completed += 1;
        } else {
            let e = String::from_utf8_lossy(&o.stderr);
            assert!(e.contains(&format!("{}: another fescycle run is writing into this output folder", out.display())), "{e}");
        }
    }
    assert!(completed >= 1, "at least the first run completes");
    eprintln!("{completed} of 4 concurrent runs completed, the others were refused");
    // the runs that completed left a whole table and a completed summary: 200 s of 5 ms
    let whole = |what: &str| {
        assert_eq!(data_rows(&out.join("results.csv")), 40_001, "{what}");
        let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!((summary["status"].as_str(), summary["rows"].as_u64()), (Some("completed"), Some(40_001)), "{what}");
    };
    whole("after the concurrent runs");
    // the folder is free again once the runs ended
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    whole("after a later run");
}

#[test]
fn a_run_in_process_holds_its_folder_until_its_output_is_dropped() {
    let fmus = common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let mut s = fescycle::scenario::Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    s.set_stop_time(0.1).unwrap();
    let opts = fescycle::run::RunOptions {
        out_dir: d.path().join("o"),
        build: fescycle::system::BuildOptions { fmu_dir: fmus, monolithic: false, metrics: true },
    };
    let first = fescycle::run::run(&s, &opts, None, &()).unwrap();
    // a reader of the first run's table holds the folder: a second run is refused, naming it
    let e = fescycle::run::run(&s, &opts, None, &()).unwrap_err().to_string();
    assert!(e.contains("another fescycle run is writing into this output folder"), "{e}");
    assert_eq!(data_rows(&first.csv), 21, "the first run's table is whole");
    drop(first);
    fescycle::run::run(&s, &opts, None, &()).expect("free once the first output is dropped");
}
