//! The benchmark's report (`<out>/bench.json`) as a table for a terminal.

use serde_json::Value;
use std::fmt::Write as _;

/// The report as a table for a terminal: one row per path (median and minimum wall time,
/// steps per second, microseconds per step, real-time factor), then the FMI overhead, the
/// single-FMU comparison, each instance alone and the peak memory, when measured.
pub fn render(r: &Value) -> String {
    let mut out = String::new();
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    let _ = writeln!(out,
        "bench: {} ({})\n  {} s simulated at step {} s ({} steps), {} runs per path, {} build, one core",
        r["scenario"].as_str().unwrap_or(""),
        r["scenario_file"].as_str().unwrap_or(""),
        f(&r["seconds"]),
        f(&r["step"]),
        r["steps"],
        r["repeat"],
        r["build"].as_str().unwrap_or("")
    );
    let _ = writeln!(out, "  {:<34} {:>10} {:>10} {:>12} {:>9} {:>12}", "path", "median s", "min s", "steps/s", "us/step", "x real time");
    let row = |out: &mut String, name: &str, t: &Value| {
        let _ = writeln!(out,
            "  {:<34} {:>10.5} {:>10.5} {:>12.0} {:>9.2} {:>12.0}",
            name,
            f(&t["median_s"]),
            f(&t["min_s"]),
            f(&t["steps_per_s"]),
            f(&t["us_per_step"]),
            f(&t["real_time_factor"])
        );
    };
    row(&mut out, "FMUs (FMI 2.0 CS)", &r["fmu"]["timing"]);
    if r["fmu_exact"].is_object() {
        row(&mut out, "FMUs, kinematics = \"exact\"", &r["fmu_exact"]["timing"]);
    }
    if r["fmu_baseline"].is_object() {
        row(&mut out, "FMUs of the baseline build", &r["fmu_baseline"]["timing"]);
    }
    if r["fmu_isolated"].is_object() {
        row(&mut out, "FMUs, isolation = \"process\"", &r["fmu_isolated"]["timing"]);
    }
    row(&mut out, "monolithic (crates linked)", &r["monolithic"]["timing"]);
    row(&mut out, "FMUs + CSV + metrics + summary", &r["fmu_with_results"]["timing"]);
    let _ = writeln!(out,
        "  FMU / monolithic = {:.3} (median of per-run ratios, runs interleaved); FMI overhead {:+.1} %; FMU build (unzip, dlopen, instantiate) {:.3} s",
        f(&r["ratio_fmu_over_monolithic"]),
        100.0 * f(&r["fmi_overhead"]),
        f(&r["fmu"]["build_s"])
    );
    if r["speedup_over_baseline"].is_number() {
        let _ = writeln!(out, "  FMUs: {:.2}x the steps per second of the baseline build's FMUs ({})", f(&r["speedup_over_baseline"]), r["fmu_baseline"]["fmu_dir"].as_str().unwrap_or(""));
    }
    if r["speedup_over_exact"].is_number() {
        let _ = writeln!(out, "  FMUs: {:.2}x the steps per second of kinematics = \"exact\" (median of per-run ratios)", f(&r["speedup_over_exact"]));
    }
    let s = &r["single_fmu"];
    if s.get("ours").is_some() {
        let _ = writeln!(out, "  fes_bike alone with recorded inputs ({} steps, {}):", s["steps"], s["inputs_csv"].as_str().unwrap_or(""));
        row(&mut out, "  our master", &s["ours"]["timing"]);
        if s["fmpy"].is_object() {
            row(&mut out,
                &format!("  FMPy {} simulate_fmu", s["fmpy"]["fmpy_version"].as_str().unwrap_or("")),
                &s["fmpy"]["timing"],
            );
            let _ = writeln!(out,
                "    FMPy / ours = {:.1}; final crank angle: ours {:.9}, FMPy {:.9} (|diff| {:.2e}), co-simulation {:.9} (|diff| {:.2e})",
                f(&s["fmpy_over_ours"]),
                f(&s["ours"]["final"]["crank_angle"]),
                f(&s["fmpy"]["final"]["crank_angle"]),
                f(&s["fmpy_vs_ours_abs_diff_crank_angle"]),
                f(&s["cosimulation_final"]["crank_angle"]),
                f(&s["replay_vs_cosimulation_abs_diff_crank_angle"])
            );
        } else {
            let _ = writeln!(out, "    FMPy: skipped ({})", s["fmpy_skipped"].as_str().unwrap_or(""));
        }
    }
    if let Some(m) = r["per_instance_alone"].as_object() {
        let _ = writeln!(out, "  each instance alone through its FMU with its recorded inputs (input table, no other FMU):");
        let mut sum = 0.0;
        for (name, v) in m {
            sum += f(&v["timing"]["us_per_step"]);
            row(&mut out, &format!("  {name} ({})", v["model"].as_str().unwrap_or("")), &v["timing"]);
            if v["fmpy"].is_object() {
                let _ = writeln!(out, "      FMPy {:.2} us/step, FMPy / ours = {:.1}", f(&v["fmpy"]["timing"]["us_per_step"]), f(&v["fmpy_over_ours"]));
            }
        }
        let _ = writeln!(out,
            "    sum {:.2} us/step of {:.2} us/step in the co-simulation",
            sum,
            f(&r["fmu"]["timing"]["us_per_step"])
        );
    }
    if let Some(m) = r["peak_memory"].as_object() {
        let _ = writeln!(out,
            "  peak memory of a {} s run (child fescycle run --quiet --no-figures): {:.1} MB peak RSS, {:.1} s wall, {} rows, CSV {:.1} MB",
            f(&m["seconds"]),
            f(&m["peak_rss_mb"]),
            f(&m["wall_s"]),
            m["rows"],
            f(&m["csv_bytes"]) / 1e6
        );
    }
    out
}

/// The report as the README's performance table (markdown), with the command that made it.
pub fn markdown(r: &Value) -> String {
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    let mut out = String::new();
    let _ = writeln!(out,
        "`fescycle bench {} --seconds {} --repeat {}{}` ({} s simulated at {} s steps, {} steps; one core; \
         the FMU, monolithic, exact and baseline paths run interleaved, ratios the median of per-run ratios):\n",
        r["scenario_arg"].as_str().unwrap_or(""),
        f(&r["seconds"]),
        r["repeat"],
        if r["fmu_baseline"].is_object() { " --baseline-fmu-dir DIR" } else { "" },
        f(&r["seconds"]),
        f(&r["step"]),
        r["steps"],
    );
    out.push_str("| path | median wall | per step | x real time |\n|---|---|---|---|\n");
    let row = |out: &mut String, name: &str, t: &Value| {
        let _ = writeln!(out,
            "| {name} | {:.1} ms | {:.2} us | {:.0} |",
            1e3 * f(&t["median_s"]),
            f(&t["us_per_step"]),
            f(&t["real_time_factor"])
        );
    };
    row(&mut out, "FMUs (FMI 2.0 CS, our importer)", &r["fmu"]["timing"]);
    if r["fmu_exact"].is_object() {
        row(&mut out, "FMUs, `kinematics = \"exact\"` on the bike", &r["fmu_exact"]["timing"]);
    }
    if r["fmu_baseline"].is_object() {
        row(&mut out, "FMUs of the baseline build (DIR)", &r["fmu_baseline"]["timing"]);
    }
    row(&mut out, "monolithic (model crates linked)", &r["monolithic"]["timing"]);
    row(&mut out, "FMUs + streamed CSV + metrics + summary", &r["fmu_with_results"]["timing"]);
    row(&mut out, "FMUs, each in a worker process (`isolation = \"process\"`)", &r["fmu_isolated"]["timing"]);
    let s = &r["single_fmu"];
    if s.get("ours").is_some() {
        row(&mut out, "fes_bike alone, our master", &s["ours"]["timing"]);
        if s["fmpy"].is_object() {
            row(&mut out, &format!("fes_bike alone, FMPy {} `simulate_fmu`", s["fmpy"]["fmpy_version"].as_str().unwrap_or("")), &s["fmpy"]["timing"]);
        }
    }
    out.push('\n');
    let _ = writeln!(out, "- FMU / monolithic: {:.3} (FMI overhead {:+.1} %)", f(&r["ratio_fmu_over_monolithic"]), 100.0 * f(&r["fmi_overhead"]));
    if r["speedup_over_exact"].is_number() {
        let _ = writeln!(out, "- FMU path over the same with `kinematics = \"exact\"`: {:.2}x the steps per second", f(&r["speedup_over_exact"]));
    }
    if r["speedup_over_baseline"].is_number() {
        let _ = writeln!(out, "- FMU path over the baseline build's FMUs: {:.2}x the steps per second", f(&r["speedup_over_baseline"]));
    }
    if s["fmpy_over_ours"].is_number() {
        let _ = writeln!(out, "- fes_bike alone, FMPy / ours: {:.1}", f(&s["fmpy_over_ours"]));
    }
    if let Some(m) = r["per_instance_alone"].as_object() {
        let parts: Vec<String> = m
            .iter()
            .map(|(name, v)| {
                let fmpy = if v["fmpy_over_ours"].is_number() { format!(", FMPy / ours {:.1}", f(&v["fmpy_over_ours"])) } else { String::new() };
                format!("{name} {:.2} us{fmpy}", f(&v["timing"]["us_per_step"]))
            })
            .collect();
        let _ = writeln!(out, "- each instance alone with its recorded inputs, per {} s step: {}", f(&r["step"]), parts.join("; "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_table_has_one_aligned_row_per_path_and_says_what_was_skipped() {
        let t = |median: f64| json!({ "median_s": median, "min_s": median / 2.0, "steps_per_s": 200.0 / median, "us_per_step": 5e3 * median, "real_time_factor": 1.0 / median });
        let r = json!({
            "scenario": "s", "scenario_file": "/x/s.toml", "seconds": 1.0, "step": 0.005, "steps": 200, "repeat": 3, "build": "release",
            "fmu": { "build_s": 0.25, "timing": t(0.02) },
            "monolithic": { "timing": t(0.01) },
            "fmu_with_results": { "timing": t(0.04) },
            "ratio_fmu_over_monolithic": 2.0, "fmi_overhead": 1.0, "fmi_overhead_min": 0.5,
            "single_fmu": { "steps": 200, "inputs_csv": "/o/bike_inputs.csv", "ours": { "timing": t(0.001) }, "fmpy": null, "fmpy_skipped": "--no-fmpy" },
            "per_instance_alone": { "bike": { "model": "fes_bike", "timing": t(0.001), "fmpy": { "timing": t(0.01) }, "fmpy_over_ours": 10.0 }, "muscle": { "model": "fes_muscle", "timing": t(0.0005) } },
            "peak_memory": null,
        });
        let lines: Vec<String> = render(&r).lines().map(str::to_string).collect();
        assert_eq!(
            lines,
            [
                "bench: s (/x/s.toml)",
                "  1 s simulated at step 0.005 s (200 steps), 3 runs per path, release build, one core",
                "  path                                 median s      min s      steps/s   us/step  x real time",
                "  FMUs (FMI 2.0 CS)                     0.02000    0.01000        10000    100.00           50",
                "  monolithic (crates linked)            0.01000    0.00500        20000     50.00          100",
                "  FMUs + CSV + metrics + summary        0.04000    0.02000         5000    200.00           25",
                "  FMU / monolithic = 2.000 (median of per-run ratios, runs interleaved); FMI overhead +100.0 %; FMU build (unzip, dlopen, instantiate) 0.250 s",
                "  fes_bike alone with recorded inputs (200 steps, /o/bike_inputs.csv):",
                "    our master                          0.00100    0.00050       200000      5.00         1000",
                "    FMPy: skipped (--no-fmpy)",
                "  each instance alone through its FMU with its recorded inputs (input table, no other FMU):",
                "    bike (fes_bike)                     0.00100    0.00050       200000      5.00         1000",
                "      FMPy 50.00 us/step, FMPy / ours = 10.0",
                "    muscle (fes_muscle)                 0.00050    0.00025       400000      2.50         2000",
                "    sum 7.50 us/step of 100.00 us/step in the co-simulation",
            ]
        );
    }
}
