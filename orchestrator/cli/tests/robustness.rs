//! `fescycle` against an adversarial user (issue 13): bounded work with a clear message before
//! anything runs, signals that still leave a summary and no temporary directories, output
//! directories never mixing two runs or two sweeps, failures that are failures, and messages
//! with readable numbers.

#![allow(clippy::result_large_err)]
// The core's test helpers (one copy for the three crates).
use crate::common;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn fescycle() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_fescycle"));
    c.env("FES_FMU_DIR", common::fmu_dir());
    c
}

fn run(args: &[&str]) -> Output {
    fescycle().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The example scenario with another `[simulation]` head, written to `dir/name`.
fn example_with(dir: &Path, name: &str, simulation: &str) -> PathBuf {
    let text = common::example_text().replace("from_time = 2.0", "from_time = 0.0").replace("interval = 0.005 ", "# interval ");
    let start = text.find("[simulation]").unwrap();
    let end = start + text[start..].find("\n[instances]").unwrap();
    let p = dir.join(name);
    std::fs::write(&p, format!("{}[simulation]\n{simulation}\norder = [\"controller\", \"muscle_right\", \"muscle_left\", \"bike\"]{}", &text[..start], &text[end..])).unwrap();
    p
}

fn summary_status(dir: &Path) -> String {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    v["status"].as_str().unwrap().to_string()
}

#[test]
fn finding_4_work_sizes_are_bounded_before_anything_runs() {
    let d = tempfile::tempdir().unwrap();
    let grid = d.path().join("grid.toml");
    std::fs::write(
        &grid,
        "base = \"example\"\n[sweep.parameters]\n\"bike.gear_ratio\" = { from = 0.5, to = 1.5, count = 100000 }\n\"controller.favsf\" = { from = 0.5, to = 1.5, count = 100000 }\n",
    )
    .unwrap();
    let t = Instant::now();
    let o = run(&["sweep", grid.to_str().unwrap(), "--dry-run"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("grid.toml") && e.contains("the sweep has 1e10 points, more than the 1000000"), "{e}");
    assert!(t.elapsed() < Duration::from_secs(5));

    let pop = d.path().join("pop.toml");
    std::fs::write(
        &pop,
        "base = \"example\"\n[optimize]\nalgorithm = \"ga\"\ngenerations = 2\npopulation = 100000000\nobjectives = [\"cadence_mse\"]\n[optimize.variables]\n\"controller.favsf\" = { from = 0.1, to = 0.99 }\n",
    )
    .unwrap();
    let o = run(&["optimize", pop.to_str().unwrap(), "--dry-run"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("pop.toml") && e.contains("population 100000000") && e.contains("at most 100000 per population"), "{e}");

    // The messages of the old bugs: a huge count, a tiny step.
    let big = d.path().join("big.toml");
    std::fs::write(&big, "base = \"example\"\n[sweep.parameters]\n\"bike.gear_ratio\" = { from = 0.5, to = 1.5, count = 1000000000 }\n").unwrap();
    let e = stderr(&run(&["sweep", big.to_str().unwrap(), "--dry-run"]));
    assert!(e.contains("count = 1000000000 must be in [1, 1000000]"), "{e}");
    let tiny = d.path().join("tiny.toml");
    std::fs::write(&tiny, "base = \"example\"\n[sweep.parameters]\n\"bike.gear_ratio\" = { from = 0.5, to = 1.5, step = 1e-300 }\n").unwrap();
    let e = stderr(&run(&["sweep", tiny.to_str().unwrap(), "--dry-run"]));
    assert!(e.contains("step 1e-300 from 0.5 to 1.5 gives 1e300 values, more than the 1000000"), "{e}");
}

#[test]
fn findings_8_and_11_the_communication_step_is_bounded_below() {
    let d = tempfile::tempdir().unwrap();
    for (step, ok) in [("1e-300", false), ("1e-7", false), ("1e-6", true)] {
        let p = example_with(d.path(), "s.toml", &format!("stop_time = 0.001\nstep = {step}"));
        let o = run(&["validate", p.to_str().unwrap()]);
        assert_eq!(o.status.success(), ok, "step {step}: {}", stderr(&o));
        if !ok {
            let e = stderr(&o);
            assert!(e.contains("key `simulation.step`") && e.contains("below the shortest communication step, 0.000001 s"), "{e}");
        }
    }
    // At the shortest step the time column is exact to the microsecond grid.
    let p = example_with(d.path(), "us.toml", "stop_time = 0.00001\nstep = 0.000001");
    let out = d.path().join("us");
    assert!(run(&["run", p.to_str().unwrap(), "--quiet", "--no-figures", "--out", out.to_str().unwrap()]).status.success());
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let times: Vec<f64> = csv.lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
    assert_eq!(times.len(), 11);
    for (k, t) in times.iter().enumerate() {
        assert!((t * 1e6 - k as f64).abs() < 1e-9, "row {k}: {t} is not the time grid's {k} us");
    }
}

/// A run long enough to be signalled mid-way (about 5 s of wall time here).
fn long_scenario(dir: &Path) -> PathBuf {
    example_with(dir, "long.toml", "stop_time = 4000.0\nstep = 0.005")
}

fn leftover_fmu_dirs(tmp: &Path) -> Vec<String> {
    std::fs::read_dir(tmp)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("fescycle-"))
        .collect()
}

#[test]
fn finding_12_two_termination_signals_still_write_the_summary_and_clean_up() {
    let d = tempfile::tempdir().unwrap();
    let tmp = d.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let p = long_scenario(d.path());
    let out = d.path().join("out");
    let child = fescycle()
        .args(["run", p.to_str().unwrap(), "--quiet", "--no-figures", "--out", out.to_str().unwrap()])
        .env("TMPDIR", &tmp)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while !out.join("results.csv").is_file() || std::fs::metadata(out.join("results.csv")).unwrap().len() < 100_000 {
        assert!(t.elapsed() < Duration::from_secs(20), "the run did not start");
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(leftover_fmu_dirs(&tmp).len(), 3, "the run extracted its three FMUs into TMPDIR");
    // As GNU `timeout` does: SIGTERM to the process, then again.
    for _ in 0..2 {
        Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    }
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert_eq!(summary_status(&out), "interrupted");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let rows = v["rows"].as_u64().unwrap();
    let lines = std::fs::read_to_string(out.join("results.csv")).unwrap().lines().count() as u64;
    assert_eq!(lines, rows + 1, "the summary counts exactly the rows the CSV holds");
    assert!(leftover_fmu_dirs(&tmp).is_empty(), "temporary FMU directories left: {:?}", leftover_fmu_dirs(&tmp));
}

#[test]
fn finding_13_a_run_that_dies_never_leaves_an_older_completed_summary() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let short = example_with(d.path(), "short.toml", "stop_time = 1.0\nstep = 0.005");
    assert!(run(&["run", short.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]).status.success());
    assert_eq!(summary_status(&out), "completed");
    assert!(out.join("figures").join("cadence.svg").is_file());
    let mut child = fescycle()
        .args(["run", long_scenario(d.path()).to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while std::fs::metadata(out.join("results.csv")).map(|m| m.len()).unwrap_or(0) < 200_000 {
        assert!(t.elapsed() < Duration::from_secs(20), "the second run did not start");
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL: nothing can be written at the end
    child.wait().unwrap();
    assert_eq!(summary_status(&out), "running", "the summary of a run that died says so, not the last run's \"completed\"");
    assert!(!out.join("figures").join("cadence.svg").exists(), "the old run's figures were removed");
}

#[test]
fn finding_14_a_changed_sweep_refuses_to_resume_into_the_old_output() {
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("sweep.toml");
    let write = |count: u32| {
        std::fs::write(&exp, format!("base = \"example\"\nstop_time = 0.5\nmetrics_from_time = 0.0\n[sweep.parameters]\n\"bike.gear_ratio\" = {{ from = 0.5, to = 1.0, count = {count} }}\n")).unwrap()
    };
    write(3);
    let out = d.path().join("out");
    let args = ["sweep", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--jobs", "1"];
    assert!(run(&args).status.success());
    // Rerunning the same sweep resumes (nothing to do).
    assert!(run(&args).status.success());
    write(4);
    let o = run(&args);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("written by a different sweep"), "{}", stderr(&o));
    let rows = std::fs::read_to_string(out.join("sweep.csv")).unwrap().lines().count();
    assert_eq!(rows, 4, "the old table is untouched (header + 3 rows)");
}

#[test]
fn finding_15_an_optimisation_without_a_successful_evaluation_fails_and_dry_run_checks_ranges() {
    let d = tempfile::tempdir().unwrap();
    // Every crank position in this box is unreachable for the default body: every run fails.
    let exp = d.path().join("fail.toml");
    std::fs::write(
        &exp,
        "base = \"example\"\nstop_time = 0.1\nmetrics_from_time = 0.0\n[optimize]\nalgorithm = \"ga\"\ngenerations = 2\npopulation = 4\nobjectives = [\"cadence_mse\"]\n[optimize.variables]\n\"bike.crank_x\" = { from = 1.5, to = 2.0 }\n",
    )
    .unwrap();
    let out = d.path().join("out");
    let o = run(&["optimize", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--jobs", "1"]);
    assert!(!o.status.success(), "no evaluation succeeded: the exit status says so");
    assert!(stderr(&o).contains("every one of the 8 evaluations failed"), "{}", stderr(&o));

    let range = d.path().join("range.toml");
    std::fs::write(
        &range,
        "base = \"example\"\n[optimize]\nalgorithm = \"ga\"\ngenerations = 2\npopulation = 4\nobjectives = [\"cadence_mse\"]\n[optimize.variables]\n\"bike.gear_ratio\" = { from = 0.5, to = 500.0 }\n",
    )
    .unwrap();
    let o = run(&["optimize", range.to_str().unwrap(), "--dry-run"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("bike.gear_ratio") && e.contains("500") && e.contains("outside the declared range [0.01, 100]"), "{e}");
}

#[test]
fn connections_need_matching_units_and_big_numbers_read_well() {
    let d = tempfile::tempdir().unwrap();
    let text = common::example_text().replace(
        "from = \"bike.right_knee_speed\"\nto = \"muscle_right.knee_speed\"",
        "from = \"bike.right_knee_speed\"\nto = \"muscle_right.knee_angle\"",
    );
    let text = text.replace("from = \"bike.right_knee_angle\"\nto = \"muscle_right.knee_angle\"", "from = \"bike.right_knee_angle\"\nto = \"muscle_right.knee_speed\"");
    let p = d.path().join("units.toml");
    std::fs::write(&p, text).unwrap();
    let e = stderr(&run(&["validate", p.to_str().unwrap()]));
    assert!(e.contains("unit mismatch: bike.right_knee_angle is in 'rad' but muscle_right.knee_speed is in 'rad/s'"), "{e}");

    let p = example_with(d.path(), "big.toml", "stop_time = 1e300\nstep = 0.005");
    let e = stderr(&run(&["validate", p.to_str().unwrap()]));
    assert!(e.contains("1e300") && !e.contains("000000000000000000000"), "{e}");
}
