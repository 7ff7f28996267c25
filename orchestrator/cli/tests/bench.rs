//! `fescycle bench` runs on a short scenario and writes bench.json with its keys. No timed
//! assertions: the numbers are measured (and recorded in the README), not tested.

// The core's test helpers (one copy for the three crates).
use crate::common;
use common::*;
use serde_json::Value;
use std::process::Command;

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for k in path {
        x = &x[*k];
    }
    x.as_f64().unwrap_or_else(|| panic!("{} is not a number in {v:#}", path.join(".")))
}

#[test]
fn bench_command_writes_its_json() {
    let dir = fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("bench");
    let md = d.path().join("README.md");
    std::fs::write(&md, "# t\n<!-- results:performance -->\nold\n<!-- /results:performance -->\nafter\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_fescycle"))
        .args(["bench", "example", "--seconds", "1", "--repeat", "3", "--long", "--long-seconds", "3", "--out"])
        .arg(&out)
        .arg("--fmu-dir")
        .arg(&dir)
        .arg("--baseline-fmu-dir")
        .arg(&dir)
        .arg("--write")
        .arg(&md)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "stdout:\n{stdout}\nstderr:\n{}", String::from_utf8_lossy(&o.stderr));
    for w in ["FMUs (FMI 2.0 CS)", "monolithic", "FMI overhead", "fes_bike alone", "peak memory", "bench.json"] {
        assert!(stdout.contains(w), "no {w:?} in\n{stdout}");
    }
    let r: Value = serde_json::from_str(&std::fs::read_to_string(out.join("bench.json")).unwrap()).unwrap();
    assert_eq!(r["steps"], 200);
    assert_eq!(r["repeat"], 3);
    assert_eq!(r["seconds"], 1.0);
    for path in ["fmu", "fmu_exact", "fmu_baseline", "monolithic", "fmu_with_results"] {
        for k in ["median_s", "min_s", "steps_per_s", "us_per_step", "real_time_factor"] {
            assert!(num(&r, &[path, "timing", k]) > 0.0, "{path}.timing.{k}");
        }
        assert_eq!(r[path]["timing"]["runs_s"].as_array().unwrap().len(), 3);
    }
    // the ratios are medians of the per-run ratios of the interleaved runs
    let runs = |path: &str| -> Vec<f64> { r[path]["timing"]["runs_s"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect() };
    let median_ratio = |a: &str, b: &str| {
        let mut q: Vec<f64> = runs(a).iter().zip(runs(b)).map(|(x, y)| x / y).collect();
        q.sort_by(f64::total_cmp);
        q[1]
    };
    // (to 1e-12: serde_json's default float parsing may be a unit in the last place off)
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(close(num(&r, &["ratio_fmu_over_monolithic"]), median_ratio("fmu", "monolithic")), "{r:#}");
    assert!(close(num(&r, &["speedup_over_exact"]), median_ratio("fmu_exact", "fmu")), "{r:#}");
    assert!(close(num(&r, &["speedup_over_baseline"]), median_ratio("fmu_baseline", "fmu")), "{r:#}");
    assert_eq!(r["fmu_exact"]["overrides"], "kinematics = \"exact\" on every fes_bike instance");
    // the README section: the table between the markers, the rest of the file kept
    let text = std::fs::read_to_string(&md).unwrap();
    assert!(text.starts_with("# t\n<!-- results:performance -->\n`fescycle bench example --seconds 1 --repeat 3 --baseline-fmu-dir DIR`"), "{text}");
    assert!(text.contains("| FMUs, `kinematics = \"exact\"` on the bike |") && text.contains("- FMU / monolithic: "), "{text}");
    assert!(text.ends_with("<!-- /results:performance -->\nafter\n") && !text.contains("old"), "{text}");
    assert!(num(&r, &["fmu", "build_s"]) > 0.0);
    let ratio = num(&r, &["ratio_fmu_over_monolithic"]);
    assert!((num(&r, &["fmi_overhead"]) - (ratio - 1.0)).abs() < 1e-12);
    assert!(r["fmi_overhead_min"].is_number());

    // The bike alone replays its recorded inputs: the same trajectory as in the co-simulation.
    let s = &r["single_fmu"];
    assert_eq!(s["steps"], 200);
    assert!(num(s, &["ours", "timing", "median_s"]) > 0.0);
    assert!(num(s, &["replay_vs_cosimulation_abs_diff_crank_angle"]) < 1e-9, "{s:#}");
    let csv = std::fs::read_to_string(s["inputs_csv"].as_str().unwrap()).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("time,") && header.contains("right_knee_extension_torque") && header.contains("clutch_command"), "{header}");
    assert_eq!(csv.lines().count(), 202, "a header and one row per sample 0..=200");
    if s["fmpy"].is_object() {
        assert!(num(s, &["fmpy", "timing", "median_s"]) > 0.0);
        assert!(num(s, &["fmpy_over_ours"]) > 0.0);
        assert!(num(s, &["fmpy_vs_ours_abs_diff_crank_angle"]) < 1e-6, "{s:#}");
    } else {
        assert!(s["fmpy_skipped"].as_str().is_some_and(|w| w.contains("FMPy")), "{s:#}");
    }

    let per = r["per_instance_alone"].as_object().unwrap();
    let mut names: Vec<&str> = per.keys().map(String::as_str).collect();
    names.sort();
    assert_eq!(names, ["bike", "controller", "muscle_left", "muscle_right"]);
    for (name, v) in per {
        assert!(num(v, &["timing", "us_per_step"]) > 0.0, "{name}");
        // FMPy times every instance alone too, when it ran the bike
        if s["fmpy"].is_object() {
            assert!(num(v, &["fmpy", "timing", "us_per_step"]) > 0.0 && num(v, &["fmpy_over_ours"]) > 0.0, "{name}: {v:#}");
        }
    }

    let m = &r["peak_memory"];
    assert_eq!(m["status"], "completed");
    assert_eq!(m["steps"], 600);
    assert!(num(m, &["peak_rss_bytes"]) > 1e6, "{m:#}");
    assert!(num(m, &["csv_bytes"]) > 0.0);
}

#[test]
fn bench_rejects_zero_repeats() {
    let o = Command::new(env!("CARGO_BIN_EXE_fescycle")).args(["bench", "example", "--repeat", "0"]).output().unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--repeat must be at least 1"));
}
