//! `fescycle batch`: one row per set with its status and metrics (a bad set is a row, not a
//! stop); the same metrics as a single run with those values; resumable after a kill that
//! tore the last line; bad sets files refused up front with the file, line and column.

#![allow(clippy::result_large_err)]
#[path = "../../core/tests/common/mod.rs"]
mod common;
use fescycle::TomlFile;
use std::path::Path;
use std::process::Command;

fn fescycle() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fescycle"))
}

fn rows(table: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(table).unwrap();
    let h = r.headers().unwrap().iter().map(str::to_string).collect();
    (h, r.records().map(|r| r.unwrap().iter().map(str::to_string).collect()).collect())
}

const SETS: &str = "id,bike.gear_ratio,controller.push_end\n\
a,0.6,130 deg\n\
b,0.83,140 deg\n\
c,-1.0,140 deg\n\
d,1.2,\n\
e,0.9,2.4\n";

#[test]
fn each_set_is_a_row_and_a_bad_set_does_not_stop_the_batch() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let sets = d.path().join("sets.csv");
    std::fs::write(&sets, SETS).unwrap();
    let out = d.path().join("out").join("results.csv");
    let run = || fescycle().args(["batch", "example", "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--jobs", "2"]).output().unwrap();
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, mut r) = rows(&out);
    assert_eq!(h[..5], ["id", "bike.gear_ratio", "controller.push_end", "status", "wall_time_s"]);
    r.sort();
    let ids: Vec<&str> = r.iter().map(|x| x[0].as_str()).collect();
    assert_eq!(ids, ["a", "b", "c", "d", "e"]);
    for x in &r {
        if x[0] == "c" {
            assert!(x[3].contains("gear_ratio") && x[3].contains("outside the declared range"), "{}", x[3]);
        } else {
            assert_eq!(x[3], "ok", "{x:?}");
        }
    }
    // set b equals a single run of the scenario with those values
    let m = h.iter().position(|c| c == "mean_cadence_rpm").unwrap();
    let mut s = fescycle::scenario::Scenario::from_file(&common::example_path()).unwrap();
    let set = |name: &str, value| fescycle::values::Override::new(name.parse().unwrap(), value);
    use fescycle::values::ParamValue::Real;
    s.apply(&[set("bike.gear_ratio", Real(0.83, None)), set("controller.push_end", Real(140.0, Some("deg".into())))]);
    let build = fescycle::system::BuildOptions { metrics: true, ..common::opts(false) };
    let single = fescycle::run::run(&s, &fescycle::run::RunOptions { out_dir: d.path().join("single"), build }, None, &()).unwrap();
    let want = single.summary.metrics["mean_cadence_rpm"].as_f64().unwrap();
    let b = r.iter().find(|x| x[0] == "b").unwrap();
    assert!((b[m].parse::<f64>().unwrap() - want).abs() <= 1e-9 * want.abs(), "{} vs {want}", b[m]);

    // resume: tear the last line and drop one row; the rerun completes exactly the missing
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let kept = format!("{}\n{}", lines[..lines.len() - 2].join("\n"), &lines[lines.len() - 2][..5]);
    std::fs::write(&out, kept).unwrap();
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, r2) = rows(&out);
    let mut ids2: Vec<String> = r2.iter().map(|x| x[0].clone()).collect();
    ids2.sort();
    assert_eq!(ids2, ["a", "b", "c", "d", "e"]);
}

#[test]
fn bad_sets_files_are_refused_before_any_work() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    for (text, want) in [
        ("", "the sets file is empty"),
        ("bike.gear_ratio\n", "has a header but no set"),
        ("bik.gear_ratio\n0.8\n", "sets.csv:1: key `bik.gear_ratio`: no instance 'bik' in the scenario"),
        ("gear_ratio\n0.8\n", "is not instance.variable"),
        ("bike.gear_ration\n0.8\n", "unknown variable 'gear_ration'"),
        ("controller.push_end\n130 kg\n", "push_end"),
        ("bike.gear_ratio,bike.crank_x\n0.8\n", "sets.csv:2: 1 cells, the header has 2"),
        ("id,bike.gear_ratio\nx,0.8\nx,0.9\n", "sets.csv:3: id \"x\" appears twice"),
    ] {
        let sets = d.path().join("sets.csv");
        std::fs::write(&sets, text).unwrap();
        let out = d.path().join("never.csv");
        let o = fescycle().args(["batch", "example", "--params", sets.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]).output().unwrap();
        assert!(!o.status.success(), "{text:?} was accepted");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(want), "{text:?}: {e}");
        assert!(e.lines().filter(|l| !l.trim().is_empty()).count() <= 3, "one clear message: {e}");
        assert!(!out.exists(), "{text:?}: work started");
    }
}
