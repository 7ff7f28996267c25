//! `isolation = "process"`: an FMU instance in a worker process of its own. Runs give the
//! same rows as in process; an FMU that aborts mid-run ends the run with status "failed",
//! the rows so far kept in results.csv and an error naming the FMU and the signal; one that
//! hangs, under `FESCYCLE_CALL_TIMEOUT`, the same with the limit named.

mod common;

use fescycle::TomlFile;
use common::*;
use fescycle::run::{run, RunOptions};
use fescycle::scenario::Scenario;
use fescycle::system::BuildOptions;
use std::path::Path;

/// The feature_probe scenario (tests/feature-probe/scenario) with `isolation` and the FMU
/// given by its path.
fn scenario(dir: &Path, isolation: &str) -> Scenario {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/feature-probe/scenario");
    std::fs::copy(src.join("inputs.csv"), dir.join("inputs.csv")).unwrap();
    let text = std::fs::read_to_string(src.join("probe.toml")).unwrap();
    let fmu = test_fmu("feature_probe.fmu");
    let text = text
        .replace("p = \"feature_probe.fmu\"", &format!("p = \"{}\"", fmu.display()))
        .replace("step = 0.1\n", &format!("step = 0.1\n{isolation}\n"));
    let path = dir.join("probe.toml");
    std::fs::write(&path, text).unwrap();
    Scenario::from_file(&path).unwrap()
}

fn opts(out: &Path) -> RunOptions {
    RunOptions { out_dir: out.to_path_buf(), build: BuildOptions { metrics: false, ..Default::default() } }
}

#[test]
fn an_isolated_fmu_runs_as_in_process_and_its_crash_ends_the_run_with_its_rows() {
    use_this_worker();
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    std::env::set_var("TMPDIR", tmp.path());

    // The same rows in process and out of process.
    let inproc = run(&scenario(dir.path(), ""), &opts(&dir.path().join("in")), None, &()).unwrap();
    let isolated = run(&scenario(dir.path(), "isolation = \"process\""), &opts(&dir.path().join("out")), None, &()).unwrap();
    assert_eq!(isolated.summary.status, "terminated by the FMU");
    assert_eq!(std::fs::read_to_string(&inproc.csv).unwrap(), std::fs::read_to_string(&isolated.csv).unwrap());
    let by_name = run(&scenario(dir.path(), "isolation = [\"p\"]"), &opts(&dir.path().join("named")), None, &()).unwrap();
    assert_eq!(std::fs::read_to_string(&inproc.csv).unwrap(), std::fs::read_to_string(&by_name.csv).unwrap());

    // The FMU aborts in the step that reaches 0.5 s.
    std::env::set_var("FEATURE_PROBE_ABORT_AT", "0.5");
    let out = dir.path().join("crash");
    let e = run(&scenario(dir.path(), "isolation = \"process\""), &opts(&out), None, &()).unwrap_err().to_string();
    std::env::remove_var("FEATURE_PROBE_ABORT_AT");
    assert!(e.contains("instance 'p' (") && e.contains("feature_probe.fmu, isolation = \"process\"): its process crashed (SIGABRT) during fmi2DoStep at t = 0.4 s"), "{e}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed", "{summary}");
    assert!(summary["error"].as_str().unwrap().contains("SIGABRT"), "{summary}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let full = std::fs::read_to_string(&inproc.csv).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 1 + 5, "the header and the rows of t = 0, 0.1, .., 0.4 s:\n{csv}");
    assert_eq!(rows, full.lines().take(rows.len()).collect::<Vec<_>>(), "the rows so far, as in process");

    // An FMU that stops answering mid-run, under FESCYCLE_CALL_TIMEOUT: killed, the run ends
    // as after a crash, and no limit set means none (a slow FMU is not cut off).
    std::env::set_var("FEATURE_PROBE_HANG_AT", "0.5");
    std::env::set_var("FESCYCLE_CALL_TIMEOUT", "0.5");
    let out = dir.path().join("hang");
    let e = run(&scenario(dir.path(), "isolation = \"process\""), &opts(&out), None, &()).unwrap_err().to_string();
    std::env::remove_var("FEATURE_PROBE_HANG_AT");
    std::env::remove_var("FESCYCLE_CALL_TIMEOUT");
    assert!(
        e.contains("feature_probe.fmu, isolation = \"process\"): its process did not answer within 0.5 s (FESCYCLE_CALL_TIMEOUT) and was killed during fmi2DoStep at t = 0.4 s"),
        "{e}"
    );
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed", "{summary}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().collect::<Vec<_>>(), full.lines().take(6).collect::<Vec<_>>(), "the rows of t = 0, .., 0.4 s");

    // The FMU's own errors come back as from an instance loaded here, with its log; a set
    // call's error (answered with the next call) names the set function.
    use fmi2_import::Slave;
    let mut p = fmi2_import::remote::RemoteInstance::spawn(&test_fmu("feature_probe.fmu"), "p").unwrap();
    assert_eq!(p.set_integer(&[0], &[3]).unwrap(), fmi2_import::Status::Ok, "sent, answered later");
    let e = p.get_real(&[200], &mut [0.0]).unwrap_err().to_string();
    assert!(e.starts_with("instance 'p': fmi2SetInteger returned fmi2Error; the FMU logged:"), "{e}");
    let mut x = [0.0];
    p.get_real(&[200], &mut x).unwrap();
    assert_eq!(x, [1.0], "the start value of x");
    let e = fmi2_import::remote::RemoteInstance::spawn(&dir.path().join("missing.fmu"), "q").err().unwrap().to_string();
    assert!(e.contains("missing.fmu") && e.contains("(in a worker process)"), "{e}");
    drop(p);
    assert_eq!(fmu_folders(tmp.path()), Vec::<String>::new(), "no temporary folder left");
}

#[test]
fn a_worker_from_another_build_says_so() {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_fescycle-fmu-worker"))
        .args(["serve", "x.fmu", "p", "1"])
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains(&format!("speaks protocol {}, the master 1: it is from another build", fmi2_import::remote::PROTOCOL)), "{text}");
}
