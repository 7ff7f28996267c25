//! Whole runs: determinism, FMU path = monolithic path, Jacobi, input tables, reuse after
//! fmi2Reset, and runs that are killed or interrupted keeping a readable CSV prefix.

#![allow(clippy::result_large_err)]
// The core's test helpers (one copy for the three crates).
use crate::common;
use fescycle::TomlFile;
use common::*;
use fescycle::system::{RunControl, System};
use fescycle::run::{run, RunOptions};
use fescycle::scenario::Scenario;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn example(stop: f64) -> Scenario {
    let mut s = Scenario::from_file(&example_path()).unwrap();
    s.set_stop_time(stop).unwrap();
    s
}

fn max_diff(a: &Memory, b: &Memory) -> f64 {
    assert_eq!(a.times, b.times);
    assert_eq!(a.rows.len(), b.rows.len());
    a.rows
        .iter()
        .zip(&b.rows)
        .flat_map(|(r, s)| r.iter().zip(s).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn two_runs_give_byte_identical_csv() {
    let d = tempfile::tempdir().unwrap();
    let s = example(4.0);
    let mut outs = Vec::new();
    for k in 0..2 {
        let o = RunOptions { out_dir: d.path().join(format!("r{k}")), build: opts(false) };
        let out = run(&s, &o, None, &()).unwrap();
        assert_eq!(out.summary.status, "completed");
        assert_eq!(out.summary.rows, 801);
        outs.push(std::fs::read(out.csv).unwrap());
    }
    assert!(outs[0].len() > 10_000);
    assert!(outs[0] == outs[1], "the two CSV files differ");
}

#[test]
fn fmu_path_and_monolithic_path_agree_to_1e9() {
    let s = example(10.0);
    let fmu = run_memory(&s, false);
    let mono = run_memory(&s, true);
    assert_eq!(fmu.rows.len(), 2001);
    let d = max_diff(&fmu, &mono);
    assert!(d <= 1e-9, "max difference {d}");
    // The run did something: the crank moved and the controller stimulated.
    let col = |name: &str| fmu.columns.iter().position(|c| c.name == name).unwrap();
    let pw = col("controller.right_pulse_width");
    assert!(fmu.rows.iter().any(|r| r[pw] > 0.0));
    let ang = col("bike.crank_angle");
    assert!(fmu.rows.iter().any(|r| (r[ang] - fmu.rows[0][ang]).abs() > 0.1));
}

#[test]
fn jacobi_runs_on_both_paths_and_differs_from_gauss_seidel() {
    let gs = example(2.0);
    let mut j = gs.clone();
    j.algorithm = fescycle::scenario::Algorithm::Jacobi;
    let a = run_memory(&j, false);
    let b = run_memory(&j, true);
    assert!(max_diff(&a, &b) <= 1e-9);
    let c = run_memory(&gs, false);
    assert!(max_diff(&a, &c) > 0.0, "Jacobi and Gauss-Seidel should differ by the one-step delay");
}

#[test]
fn input_tables_drive_inputs_linear_and_hold() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("pw.csv"), "time,pw\n0,100\n0.1,300\n0.2,300\n").unwrap();
    let text = |interp: &str| {
        format!(
            r#"
name = "muscle alone"
[simulation]
stop_time = 0.25
step = 0.005
[instances]
m = "{}"
[[inputs]]
file = "pw.csv"
interpolation = "{interp}"
columns = {{ pw = "m.pulse_width" }}
[record]
variables = ["m.pulse_width", "m.applied_pulse_width"]
"#,
            fmu_dir().join("fes_muscle.fmu").display()
        )
    };
    for (interp, expect) in [
        ("linear", Box::new(|t: f64| if t < 0.1 { 100.0 + 2000.0 * t } else { 300.0 }) as Box<dyn Fn(f64) -> f64>),
        ("hold", Box::new(|t: f64| if t < 0.1 - 1e-12 { 100.0 } else { 300.0 })),
    ] {
        let s = scenario_in(d.path(), "m.toml", &text(interp)).unwrap();
        for mono in [false, true] {
            let m = run_memory(&s, mono);
            // Row k (t_k) holds the input set before step k-1, i.e. the table at t_{k-1}; row 0
            // the table at t_0 (set during initialisation).
            for (k, row) in m.rows.iter().enumerate() {
                let t_set = if k == 0 { 0.0 } else { m.times[k - 1] };
                assert!((row[0] - expect(t_set)).abs() < 1e-9, "{interp} k={k} t={t_set}: {} vs {}", row[0], expect(t_set));
            }
        }
    }
}

#[test]
fn input_table_indexed_by_a_variable_with_period_and_units() {
    // load_torque = f(crank angle), periodic, in a column written in degrees -> N.m (unit
    // conversion of the x column is not done: x is the variable's own value, rad).
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("ref.csv"), "crank_angle,deg\n0,0\n3.14159,180\n6.28318530717958,360\n").unwrap();
    let text = format!(
        r#"
[simulation]
stop_time = 0.5
[instances]
bike = "{bike}"
c = "{ctl}"
[parameters.bike]
initial_crank_speed = "60 rpm"
[[connections]]
from = "bike.crank_angle"
to = "c.crank_angle"
[[inputs]]
file = "ref.csv"
x = "bike.crank_angle"
period = 6.283185307179586
columns = {{ deg = "c.right_knee_reference" }}
units = {{ deg = "deg" }}
[record]
variables = ["bike.crank_angle", "c.right_knee_reference"]
"#,
        bike = fmu_dir().join("fes_bike.fmu").display(),
        ctl = fmu_dir().join("fes_controller.fmu").display()
    );
    let s = scenario_in(d.path(), "r.toml", &text).unwrap();
    let m = run_memory(&s, false);
    // The reference is the crank angle (deg -> rad) of the previous sample (set before the step).
    for k in 1..m.rows.len() {
        let theta_prev = m.rows[k - 1][0];
        assert!((m.rows[k][1] - theta_prev).abs() < 1e-4, "k={k}: {} vs {}", m.rows[k][1], theta_prev);
    }
}

#[test]
fn a_system_runs_again_after_reset_with_the_same_result() {
    let s = example(2.0);
    for mono in [false, true] {
        let mut sys = System::build(&s, &opts(mono)).unwrap();
        let mut a = Memory::default();
        sys.run(&mut [&mut a], RunControl::default()).unwrap();
        sys.reset().unwrap();
        let mut b = Memory::default();
        sys.run(&mut [&mut b], RunControl::default()).unwrap();
        assert_eq!(max_diff(&a, &b), 0.0);
    }
}

#[test]
fn several_instances_of_one_fmu_are_independent() {
    // muscle_left and muscle_right are two instances of one loaded fes_muscle.fmu, with
    // different inputs: their outputs differ, and match the monolithic run.
    let s = example(3.0);
    let m = run_memory(&s, false);
    let r = m.columns.iter().position(|c| c.name == "muscle_right.knee_extension_torque").unwrap();
    let l = m.columns.iter().position(|c| c.name == "muscle_left.knee_extension_torque").unwrap();
    assert!(m.rows.iter().any(|row| row[r] != row[l]));
}

/// Lines of a CSV file, checked: header + complete rows, times increasing by the step. A
/// killed run may end in a torn batch (see core's results.rs): with `torn_tail_ok`, a last
/// line without its newline is allowed if it is the start of a row, and not counted.
fn check_csv_prefix(text: &str, torn_tail_ok: bool) -> usize {
    let text = match text.rfind('\n') {
        Some(end) if torn_tail_ok && end + 1 < text.len() => {
            let tail = &text[end + 1..];
            let header_columns = text.lines().next().map_or(0, |h| h.split(',').count());
            assert!(tail.split(',').count() <= header_columns && !tail.contains('\r'), "a torn tail that is no row's start: {tail:?}");
            &text[..end + 1]
        }
        _ => text,
    };
    let mut lines = text.lines();
    let header = lines.next().expect("a header");
    assert!(header.starts_with("time,bike.crank_angle"), "{header}");
    // The 14 recorded variables, then those the metrics read (appended by the CLI).
    let columns = header.split(',').count();
    assert!(columns > 15 && header.contains("muscle_left.force_drop"), "{header}");
    let mut n = 0;
    let mut last = -1.0;
    for l in lines {
        let f: Vec<f64> = l.split(',').map(|x| x.parse::<f64>().unwrap_or_else(|_| panic!("bad field in {l:?}"))).collect();
        assert_eq!(f.len(), columns, "incomplete row {l:?}");
        assert!(f[0] > last);
        last = f[0];
        n += 1;
    }
    assert!(text.ends_with('\n'), "the last row is incomplete");
    n
}

fn long_example(dir: &std::path::Path) -> std::path::PathBuf {
    let text = example_text().replace("stop_time = 10.0 ", "stop_time = 3000.0 ");
    let p = dir.join("long.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn wait_for_rows(csv: &std::path::Path, rows: usize) {
    let t = Instant::now();
    while std::fs::read_to_string(csv).map(|s| s.lines().count()).unwrap_or(0) < rows + 1 {
        assert!(t.elapsed() < Duration::from_secs(120), "the run did not write {rows} rows in 120 s");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_killed_run_leaves_a_readable_csv_prefix() {
    let d = tempfile::tempdir().unwrap();
    let scen = long_example(d.path());
    let out = d.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_fescycle"))
        .args(["run", scen.to_str().unwrap(), "--quiet", "--fmu-dir", fmu_dir().to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_rows(&out.join("results.csv"), 1000);
    child.kill().unwrap(); // SIGKILL: nothing runs after this
    child.wait().unwrap();
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows = check_csv_prefix(&text, true);
    assert!((1000..600_001).contains(&rows), "{rows}");
    // Rows are written out 100 at a time (0.5 s at 5 ms); only a kill during that write
    // leaves part of a batch, ending in a torn line.
    if text.ends_with('\n') {
        assert_eq!(rows % 100, 0, "{rows} rows");
    }
    // The summary written when the run started says so: a killed run is never "completed".
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "running");
}

#[test]
fn an_interrupted_run_keeps_its_rows_and_says_so() {
    let d = tempfile::tempdir().unwrap();
    let scen = long_example(d.path());
    let out = d.path().join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_fescycle"))
        .args(["run", scen.to_str().unwrap(), "--quiet", "--fmu-dir", fmu_dir().to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_rows(&out.join("results.csv"), 500);
    let st = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(st.success());
    let res = child.wait_with_output().unwrap();
    assert_eq!(res.status.code(), Some(130), "an interrupted run exits as interrupted commands do");
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert!(stderr.contains("interrupted at t = "), "{stderr}");
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows = check_csv_prefix(&text, false);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert_eq!(summary["rows"].as_u64().unwrap() as usize, rows, "every recorded row is on disk");
    let t_last: f64 = text.lines().last().unwrap().split(',').next().unwrap().parse().unwrap();
    assert_eq!(summary["time_reached"].as_f64().unwrap(), t_last);
}

#[test]
fn cli_run_validate_list() {
    let d = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_fescycle");
    let fmus = fmu_dir();
    let out = Command::new(bin).args(["list"]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("example"), "{out:?}");
    let out = Command::new(bin).args(["validate", "example", "--fmu-dir", fmus.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success(), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("24 connections"), "{out:?}");
    let o = d.path().join("o");
    let out = Command::new(bin)
        .args(["run", "example", "-q", "--monolithic", "--out", o.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    assert!(out.stderr.is_empty(), "quiet: {}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(o.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["path"], "monolithic");
    assert_eq!(summary["steps"], 2000);
    // A failing scenario exits non-zero with the message on stderr.
    let bad = d.path().join("bad.toml");
    std::fs::write(&bad, example_text().replace("[metrics]", "[metrics]\nbogus = 1")).unwrap();
    let out = Command::new(bin).args(["validate", bad.to_str().unwrap()]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("key `metrics.bogus`: unknown key"), "{out:?}");
}
