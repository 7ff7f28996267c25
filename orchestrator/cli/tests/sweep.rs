//! `fescycle sweep`: a sweep killed mid-way and rerun completes only the missing points; a
//! failed point (unreachable crank position) is a row, not a crash; the shipped experiment
//! files expand to the thesis's point counts; experiment-file errors name file, line and key.

#![allow(clippy::result_large_err)]
// The core's test helpers (one copy for the three crates).
use crate::common;
use fescycle::TomlFile;
use fescycle::system::BuildOptions;
use fescycle_experiments::experiment::{self, Experiment, Kind};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

fn fescycle() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fescycle"))
}

fn data_rows(table: &Path) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(table).unwrap();
    r.records().map(|r| r.unwrap().iter().map(str::to_string).collect()).collect()
}

#[test]
fn killed_sweep_resumes_with_only_the_missing_points() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("eight.toml");
    // 8 points of a 20 s run each, one worker: rows appear one by one.
    std::fs::write(
        &exp,
        "base = \"example\"\nstop_time = 20.0\n[sweep.parameters]\n\"bike.gear_ratio\" = { from = 0.5, to = 1.2, count = 8 }\n",
    )
    .unwrap();
    let out = d.path().join("out");
    let table = out.join("sweep.csv");
    let mut child = fescycle()
        .args(["sweep", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill once the first rows are in the table.
    loop {
        if let Ok(text) = std::fs::read_to_string(&table) {
            if text.lines().count() >= 3 {
                break;
            }
        }
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before it could be killed");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = std::fs::read_to_string(&table).unwrap();
    let rows_before = data_rows(&table);
    assert!(rows_before.len() >= 2 && rows_before.len() < 8, "{} rows after the kill", rows_before.len());

    let st = fescycle()
        .args(["sweep", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2", "--quiet"])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success());
    let after = std::fs::read_to_string(&table).unwrap();
    // Earlier rows untouched (complete lines of the killed run are a prefix), nothing twice.
    let complete = &before[..before.rfind('\n').unwrap() + 1];
    assert!(after.starts_with(complete), "the rows of the first run were changed");
    let rows = data_rows(&table);
    assert_eq!(rows.len(), 8);
    let mut points: Vec<usize> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    points.sort();
    assert_eq!(points, (0..8).collect::<Vec<_>>());
    assert!(rows.iter().all(|r| r[2] == "completed"), "{rows:?}");

    // A third run has nothing to do and changes nothing.
    let st = fescycle()
        .args(["sweep", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(std::fs::read_to_string(&table).unwrap(), after);
}

#[test]
fn unreachable_crank_position_is_a_failed_row_not_a_crash() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("reach.toml");
    std::fs::write(
        &exp,
        "base = \"example\"\nstop_time = 1.0\nmetrics_from_time = 0.5\n[sweep.parameters]\n\"bike.crank_x\" = { values = [0.70, 0.80] }\n",
    )
    .unwrap();
    let out = d.path().join("out");
    let o = fescycle().args(["sweep", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rows = data_rows(&out.join("sweep.csv"));
    rows.sort_by(|a, b| a[0].cmp(&b[0]));
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0][1..3], ["0.7".to_string(), "completed".to_string()]);
    assert!(!rows[0][5].is_empty(), "metrics of the completed point: {:?}", rows[0]);
    assert_eq!(rows[1][1..3], ["0.8".to_string(), "failed".to_string()]);
    assert!(rows[1][3].contains("unreachable crank geometry"), "{}", rows[1][3]);
    assert!(rows[1][5].is_empty());
    assert!(out.join("figures").join("mean_cadence_rpm.svg").is_file());
}

fn shipped(name: &str) -> Experiment {
    Experiment::from_file(&experiment::shipped().dir.join(format!("{name}.toml"))).unwrap()
}

#[test]
fn shipped_sweeps_expand_to_the_thesis_point_counts() {
    for (name, n) in [("ch5.4", 58), ("ch5.5", 25), ("ch5.6", 17), ("example", 4)] {
        let e = shipped(name);
        let Kind::Sweep(s) = &e.kind else { panic!("{name} is not a sweep") };
        let pts = s.points();
        assert_eq!(pts.len(), n, "{name}");
        assert_eq!(e.base.stop_time, if name == "example" { 4.0 } else { 10.0 });
        if name != "ch5.5" && name != "example" {
            // FAVSF = R at every point
            assert!(pts.iter().all(|p| p.cells()[0] == p.cells()[1]), "{name}");
            let first: f64 = pts[0].cells()[0].parse().unwrap();
            let last: f64 = pts[n - 1].cells()[0].parse().unwrap();
            assert!((first - 0.33).abs() < 0.004 && last == 3.0, "{name}: {first}..{last}");
        }
    }
    let s = shipped("ch5.5");
    let Kind::Sweep(s) = &s.kind else { panic!() };
    let cells: Vec<Vec<String>> = s.points().iter().map(|p| p.cells()).collect();
    assert!(cells.contains(&vec!["0.8".into(), "0.1".into()]) && cells.contains(&vec!["0.6".into(), "-0.1".into()]));
    let s = shipped("ch5.6");
    let Kind::Sweep(s) = &s.kind else { panic!() };
    let r: Vec<String> = s.points().iter().map(|p| p.cells()[0].clone()).collect();
    assert!(r.contains(&"0.6666666666666666".to_string()) && r.contains(&"0.8333333333333334".to_string()));
}

#[test]
fn dry_run_checks_every_point_against_the_models() {
    common::fmu_dir();
    let o = fescycle().args(["sweep", "ch5.5", "--dry-run"]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("25 points") && text.contains("nothing run"), "{text}");
    // an unknown variable: named with the experiment file, line and key
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("bad.toml");
    std::fs::write(&exp, "base = \"example\"\n[sweep.parameters]\n\"bike.gear_ration\" = { values = [0.5] }\n").unwrap();
    let o = fescycle().args(["sweep", exp.to_str().unwrap(), "--dry-run"]).output().unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("bad.toml:3: key `sweep.parameters.\"bike.gear_ration\"`: unknown variable 'gear_ration'"),
        "{e}"
    );
    // the library check says the same
    let x = Experiment::from_file(&exp).unwrap();
    let Kind::Sweep(s) = &x.kind else { panic!() };
    let b = BuildOptions { fmu_dir: common::fmu_dir(), monolithic: false, metrics: true };
    let sets: Vec<_> = s.points().iter().map(|p| p.settings.clone()).collect();
    assert!(x.validate(&b, &sets).unwrap_err().to_string().contains("unknown variable"));
}

#[test]
fn unknown_key_in_an_experiment_file_names_line_and_key() {
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("typo.toml");
    std::fs::write(&exp, "base = \"example\"\n[sweep]\ncombine = \"zip\"\nparallel = true\n[sweep.parameters]\n\"bike.crank_x\" = { values = [0.7] }\n").unwrap();
    let o = fescycle().args(["sweep", exp.to_str().unwrap()]).output().unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("typo.toml:4: key `sweep.parallel`: unknown key"), "{e}");
}

/// A sweep over the gear ratio also draws every metric against the referred flywheel
/// inertia I_f / R^2 (the x axis of the thesis's chapter 5 figures), with the flywheel mass
/// and radius of the experiment (here 4 kg, 0.25 m: 0.125 / R^2).
#[test]
fn gear_ratio_sweeps_draw_metrics_against_referred_inertia() {
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("ratios.toml");
    std::fs::write(
        &exp,
        "base = \"example\"\nstop_time = 2.0\nmetrics_from_time = 0.5\n[parameters.bike]\nflywheel_mass = 4.0\nflywheel_radius = 0.25\n\
         [sweep.parameters]\n\"bike.gear_ratio\" = { values = [0.5, 1.0] }\n",
    )
    .unwrap();
    let out = d.path().join("out");
    let st = fescycle().args(["sweep", exp.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]).status().unwrap();
    assert!(st.success());
    let svg = std::fs::read_to_string(out.join("figures").join("mean_cadence_rpm_vs_referred_inertia.svg")).unwrap();
    assert!(svg.contains("referred flywheel inertia"), "axis label missing");
    // Not drawn when the gear ratio is not swept.
    let exp2 = d.path().join("push.toml");
    std::fs::write(&exp2, "base = \"example\"\nstop_time = 1.0\nmetrics_from_time = 0.5\n[sweep.parameters]\n\"controller.push_end\" = { values = [140, 150], unit = \"deg\" }\n").unwrap();
    let out2 = d.path().join("out2");
    assert!(fescycle().args(["sweep", exp2.to_str().unwrap(), "--out", out2.to_str().unwrap(), "--quiet"]).status().unwrap().success());
    assert!(!out2.join("figures").join("mean_cadence_rpm_vs_referred_inertia.svg").exists());
    assert!(out2.join("figures").join("mean_cadence_rpm.svg").exists());
}

/// `[tune]`: every point runs its own optimisation, the table carries the tuned values, and
/// the point's metrics are exactly those of a run with the tuned values (the best found);
/// the tuned objective is the best of the point's evaluations.
#[test]
fn a_tuned_sweep_reports_each_point_at_its_own_optimum() {
    use fescycle_experiments::sweep::{run_sweep, SweepOptions};
    common::fmu_dir();
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("tuned.toml");
    std::fs::write(
        &exp,
        "base = \"ch4.5.1\"\nstop_time = 3.0\n[sweep.parameters]\n\"bike.crank_x\" = { values = [0.70, 0.75, 0.80] }\n\
         [tune]\nalgorithm = \"ga\"\npopulation = 4\ngenerations = 2\nobjectives = [\"cadence_mse\"]\n\
         [tune.variables]\n\"controller.k4_reference_pulse_width\" = { from = 60, to = 250 }\n\"controller.push_end\" = { from = 120, to = 160, unit = \"deg\" }\n",
    )
    .unwrap();
    let e = Experiment::from_file(&exp).unwrap();
    let b = BuildOptions { fmu_dir: common::fmu_dir(), monolithic: false, metrics: true };
    let out = d.path().join("out");
    let s = run_sweep(&e, &SweepOptions { out: out.clone(), jobs: Some(2), build: b.clone(), keep_runs: false }, None, &()).unwrap();
    assert_eq!((s.ran, s.failed), (3, 1));
    let mut r = csv::Reader::from_path(&s.table).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap_or_else(|| panic!("no column {n} in {h:?}"));
    let (k4, pe, obj, evals) =
        (col("tuned controller.k4_reference_pulse_width"), col("tuned controller.push_end [deg]"), col("tuned cadence_mse"), col("tune_evaluations"));
    let mse = col("cadence_mse");
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let Kind::Sweep(spec) = &e.kind else { panic!() };
    let tune = spec.tune.as_ref().unwrap();
    for row in &rows {
        assert_eq!(&row[evals], "8");
        if &row[1] == "0.8" {
            assert_eq!(&row[2], "failed");
            assert!(row[3].contains("every one of the 8 tuning evaluations failed"), "{}", &row[3]);
            continue;
        }
        let x: Vec<f64> = [k4, pe].iter().map(|&c| row[c].parse().unwrap()).collect();
        assert!((60.0..=250.0).contains(&x[0]) && (120.0..=160.0).contains(&x[1]), "{x:?}");
        // the point's metrics are a run at its tuned values
        let mut settings = vec![fescycle::values::Override::new(
            "bike.crank_x".parse().unwrap(),
            fescycle::values::ParamValue::Real(row[1].parse().unwrap(), None),
        )];
        settings.extend(tune.variables.iter().zip(&x).map(|(v, &x)| v.setting(x)));
        let mut sys = fescycle::system::System::build(&e.scenario_for(&settings), &b).unwrap();
        let o = fescycle::run::run_system(&mut sys, &fescycle::run::RunOptions { out_dir: d.path().join(format!("check{}", &row[0])), build: b.clone() }, None, &()).unwrap();
        let m = o.summary.metrics["cadence_mse"].as_f64().unwrap();
        let cell: f64 = row[mse].parse().unwrap();
        assert!((m - cell).abs() <= 1e-9 * m.abs().max(1.0), "{m} vs {cell}");
        assert_eq!(row[obj].parse::<f64>().unwrap(), cell);
    }
    // a tuned variable may not also be swept
    std::fs::write(&exp, "base = \"ch4.5.1\"\n[sweep.parameters]\n\"controller.push_end\" = { values = [130.0] }\n[tune]\nalgorithm = \"ga\"\ngenerations = 1\nobjectives = [\"cadence_mse\"]\n[tune.variables]\n\"controller.push_end\" = { from = 120, to = 160 }\n").unwrap();
    let err = Experiment::from_file(&exp).unwrap_err().to_string();
    assert!(err.contains("tuned.toml") && err.contains("both swept and tuned"), "{err}");
}

/// Thesis 6.3.2: the shipped 1200 s sessions (with and without the flywheel, T_fat 18 s and
/// 4 s) hold every 10 s mean cadence within 30-40 rpm, the muscles end fitter with the
/// flywheel, and the sessions figure is drawn.
#[test]
fn the_long_sessions_hold_30_to_40_rpm() {
    use fescycle_experiments::sweep::{run_sweep, window_means, SweepOptions};
    let e = shipped("ch6.3-long");
    assert_eq!(e.base.stop_time, 1200.0);
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("long");
    let b = BuildOptions { fmu_dir: common::fmu_dir(), monolithic: false, metrics: true };
    let s = run_sweep(&e, &SweepOptions { out: out.clone(), jobs: Some(2), build: b, keep_runs: true }, None, &()).unwrap();
    assert_eq!((s.ran, s.failed), (4, 0));
    let mut r = csv::Reader::from_path(&s.table).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let mut fitness = std::collections::BTreeMap::new();
    for row in r.records().map(|x| x.unwrap()) {
        let w = window_means(&out.join("runs").join(&row[0]).join("results.csv"), 10.0, &["bike.crank_speed"]).unwrap();
        assert_eq!(w.len(), 120);
        for (t, m) in &w {
            let rpm = m[0] * 30.0 / std::f64::consts::PI;
            assert!((30.0..=40.0).contains(&rpm), "point {} (flywheel {}, T_fat {}): {rpm} rpm at {t} s", &row[0], &row[1], &row[4]);
        }
        fitness.insert((row[1].to_string(), row[4].to_string()), row[col("final.muscle_right.vs_fitness")].parse::<f64>().unwrap());
    }
    for tf in ["18", "4"] {
        assert!(fitness[&("true".to_string(), tf.to_string())] > fitness[&("false".to_string(), tf.to_string())], "{fitness:?}");
    }
    let f = fescycle_cli::figures::experiments::sessions(
        match &e.kind {
            Kind::Sweep(s) => s,
            _ => panic!(),
        },
        &s.table,
        &out.join("runs"),
        &out.join("figures"),
    )
    .unwrap();
    assert!(f.iter().all(|p| p.is_file()) && f.len() == 2);
}

#[test]
fn text_cells_a_spreadsheet_would_evaluate_are_guarded_and_a_rerun_still_resumes() {
    use fescycle_experiments::sweep::{run_sweep, SweepOptions};
    // feature_probe's String parameter `label`, swept over a formula and plain text
    let d = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/feature-probe/scenario");
    std::fs::copy(src.join("inputs.csv"), d.path().join("inputs.csv")).unwrap();
    std::fs::copy(src.join("probe.toml"), d.path().join("probe.toml")).unwrap();
    let exp = d.path().join("labels.toml");
    std::fs::write(&exp, "base = \"probe.toml\"\n[sweep.parameters]\n\"p.label\" = { values = [\"=HYPERLINK(1)\", \"P\"] }\n").unwrap();
    let e = Experiment::from_file(&exp).unwrap();
    let b = BuildOptions { fmu_dir: common::test_fmu_dir(), monolithic: false, metrics: false };
    let opts = SweepOptions { out: d.path().join("out"), jobs: Some(1), build: b, keep_runs: false };
    let s = run_sweep(&e, &opts, None, &()).unwrap();
    assert_eq!((s.ran, s.failed), (2, 0));
    let mut cells: Vec<String> = data_rows(&s.table).iter().map(|r| r[1].clone()).collect();
    cells.sort();
    assert_eq!(cells, ["'=HYPERLINK(1)", "P"], "the formula as text, for spreadsheets");
    let again = run_sweep(&e, &opts, None, &()).unwrap();
    assert_eq!((again.skipped, again.ran), (2, 0), "both points found in the table");
}
