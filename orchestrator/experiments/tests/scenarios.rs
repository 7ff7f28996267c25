//! The shipped thesis scenarios: they validate, their reference data are current, the
//! co-simulation is accurate (FMU path = monolithic path; 5 ms vs 0.5 ms communication step),
//! and the trends the thesis reports hold in our runs.

// The core's test helpers (one copy for the three crates).
use crate::common;

use fescycle::TomlFile;
use common::{fmu_dir, run_memory};
use fescycle::system::{BuildOptions, System};
use fescycle::paths;
use fescycle_experiments::reference;
use fescycle::run::{run, RunOptions};
use fescycle::scenario::Scenario;
use serde_json::{Map, Value};

fn shipped(name: &str) -> Scenario {
    Scenario::from_file(&paths::scenarios_dir().join(format!("{name}.toml"))).unwrap_or_else(|e| panic!("{e}"))
}

/// Run a scenario (FMU path) and return its metrics.
fn metrics_of(s: &Scenario) -> Map<String, Value> {
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        build: BuildOptions { fmu_dir: fmu_dir(), monolithic: false, metrics: true },
    };
    let out = run(s, &opts, None, &()).unwrap_or_else(|e| panic!("{}: {e}", s.name));
    assert_eq!(out.summary.status, "completed");
    out.summary.metrics.clone()
}

fn num(m: &Map<String, Value>, key: &str) -> f64 {
    m.get(key).and_then(Value::as_f64).unwrap_or_else(|| panic!("metric {key} missing in {m:?}"))
}

const SHIPPED: &[&str] = &[
    "ch3.3",
    "ch3.4",
    "ch3.5-I",
    "ch3.5-II",
    "ch4.5.1",
    "ch4.5.2",
    "ch4.5.2-dwell",
    "ch6.2-ga11-thesis",
    "ch6.3-moga-thesis",
    "example",
];

#[test]
fn every_shipped_scenario_builds_and_initialises() {
    let listed: Vec<String> = paths::list_scenarios().into_iter().map(|(n, _)| n).collect();
    for name in SHIPPED {
        assert!(listed.iter().any(|l| l == name), "{name} is not listed by `fescycle list`: {listed:?}");
        let s = shipped(name);
        let mut sys = System::build(&s, &BuildOptions { fmu_dir: fmu_dir(), monolithic: false, metrics: true })
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        sys.initialize().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn shipped_knee_reference_is_a_fresh_recording() {
    let build = BuildOptions { fmu_dir: fmu_dir(), monolithic: false, metrics: false };
    let r = reference::record(35.0, &[], &build).unwrap();
    let fresh = reference::to_csv(&r, 35.0, 110.0);
    let shipped = std::fs::read_to_string(paths::scenarios_dir().join("knee_reference_35rpm.csv")).unwrap();
    assert_eq!(shipped, fresh, "orchestrator/scenarios/knee_reference_35rpm.csv is stale: rerun `fescycle reference --out orchestrator/scenarios/knee_reference_35rpm.csv`");
    // The right and left references are the same trajectory half a revolution apart (to the
    // interpolation error of the 1 ms drive samples).
    for deg in 0..360 {
        assert!((r.right[deg] - r.left[(deg + 180) % 360]).abs() < 1e-5, "{deg}: {} vs {}", r.right[deg], r.left[(deg + 180) % 360]);
    }
}

#[test]
fn ch4_5_2_fmu_path_equals_monolithic_path_to_1e9() {
    let mut s = shipped("ch4.5.2");
    s.set_stop_time(5.0).unwrap();
    let (a, b) = (run_memory(&s, false), run_memory(&s, true));
    assert_eq!(a.rows.len(), b.rows.len());
    let worst = a
        .rows
        .iter()
        .zip(&b.rows)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs() / (1.0 + p.abs())))
        .fold(0.0, f64::max);
    assert!(worst <= 1e-9, "FMU and monolithic paths differ by {worst}");
}

/// The ch4.5.2 run at a 5 ms communication step against the same run at 0.5 ms (bike and
/// muscles stepping 10x finer; the controller keeps its 5 ms sample period). The trajectory
/// itself is not comparable after the first clutch switching events (the rigid clutch and
/// the phase windows are discontinuous, so a sample shifted by a step changes the
/// sequence of events), so the tolerance is stated on the metrics: mean pulse width within
/// 3 %, mean cadence within 2 %, cadence RMS error within 10 % and engagement frequency within
/// 10 % (measured: 1.5 %, 0.2 %, 1.2 %, 2.2 %; the runs at 2.5 ms, 1 ms and 0.5 ms differ
/// from each other by as much, which is the event sensitivity, not a step-size trend).
#[test]
fn ch4_5_2_at_5ms_stays_within_tolerance_of_0_5ms() {
    let coarse = shipped("ch4.5.2");
    let mut fine = coarse.clone();
    fine.set_step(0.0005).unwrap();
    fine.set_parameter("bike", "max_internal_step", fescycle::scenario::ParamValue::Real(0.0005, None)).unwrap();
    let (a, b) = (metrics_of(&coarse), metrics_of(&fine));
    let rel = |k: &str| (num(&a, k) - num(&b, k)).abs() / num(&b, k).abs();
    assert!(rel("thesis_mean_pulse_width_us") < 0.03, "mean PW {} vs {}", num(&a, "thesis_mean_pulse_width_us"), num(&b, "thesis_mean_pulse_width_us"));
    assert!(rel("mean_cadence_rpm") < 0.02, "mean cadence {} vs {}", num(&a, "mean_cadence_rpm"), num(&b, "mean_cadence_rpm"));
    assert!(rel("cadence_rmse_rpm") < 0.10, "cadence RMSE {} vs {}", num(&a, "cadence_rmse_rpm"), num(&b, "cadence_rmse_rpm"));
    assert!(
        rel("clutch_engagement_frequency_hz") < 0.10,
        "engagement {} vs {}",
        num(&a, "clutch_engagement_frequency_hz"),
        num(&b, "clutch_engagement_frequency_hz")
    );
}

/// Thesis ch. 4.5: the flywheel replaces the resist-phase stimulation (one burst per leg per
/// revolution instead of two), lowers the mean pulse width, smooths the cadence, and the
/// muscles fatigue less.
#[test]
fn chapter_4_trends_hold_flywheel_against_no_assistance() {
    let (i, ii) = (metrics_of(&shipped("ch4.5.1")), metrics_of(&shipped("ch4.5.2")));
    assert!(num(&ii, "cadence_rmse_rpm") < 0.85 * num(&i, "cadence_rmse_rpm"), "cadence error I {i:?} II {ii:?}");
    assert!(num(&ii, "thesis_mean_pulse_width_us") < 0.97 * num(&i, "thesis_mean_pulse_width_us"), "mean PW I {i:?} II {ii:?}");
    assert!(num(&ii, "stimulated_fraction") < 0.8 * num(&i, "stimulated_fraction"), "stimulated fraction");
    let fd = |m: &Map<String, Value>| num(m["final"].as_object().unwrap(), "muscle_right.force_drop");
    let fit = |m: &Map<String, Value>| num(m["final"].as_object().unwrap(), "muscle_right.vs_fitness");
    assert!(fd(&ii) > fd(&i), "force drop I {} II {}", fd(&i), fd(&ii));
    assert!(fit(&ii) > fit(&i), "fitness I {} II {}", fit(&i), fit(&ii));
    assert!(num(&ii, "clutch_engagement_frequency_hz") > 1.0);
    // Bursts per leg per revolution: the muscle's stimulus counter over the revolutions.
    let bursts = |name: &str| {
        let s = shipped(name);
        let m = run_memory(&s, false);
        let col = |c: &str| m.columns.iter().position(|x| x.name == c).unwrap();
        let (count, angle) = (col("muscle_right.stimulus_count"), col("bike.crank_angle_unwrapped"));
        let (first, last) = (&m.rows[400], m.rows.last().unwrap());
        (last[count] - first[count]) / ((last[angle] - first[angle]) / std::f64::consts::TAU)
    };
    let (b1, b2) = (bursts("ch4.5.1"), bursts("ch4.5.2"));
    assert!(b1 > 1.5 && b2 < 1.2, "bursts per revolution: I {b1}, II {b2}");
}

/// Thesis ch. 3: knee-trajectory tracking works with PID and fuzzy control (knee MSE of
/// the thesis's order, 0.024 rad^2), and the flywheel (push only) lowers the force drop
/// against push + resist without assistance.
#[test]
fn chapter_3_tracking_and_force_drop() {
    let pid = metrics_of(&shipped("ch3.3"));
    let flc = metrics_of(&shipped("ch3.4"));
    let fly = metrics_of(&shipped("ch3.5-II"));
    for (n, m) in [("ch3.3", &pid), ("ch3.4", &flc), ("ch3.5-II", &fly)] {
        assert!(num(m, "knee_mse") < 0.05, "{n}: knee MSE {}", num(m, "knee_mse"));
        assert!((num(m, "mean_cadence_rpm") - 35.0).abs() < 3.0, "{n}: mean cadence {}", num(m, "mean_cadence_rpm"));
    }
    let fd = |m: &Map<String, Value>| num(m["final"].as_object().unwrap(), "muscle_right.force_drop");
    assert!(fd(&fly) > fd(&flc), "force drop without assistance {} with the flywheel {}", fd(&flc), fd(&fly));
}

/// The electromagnetic clutch (fes_bike's default, issue #12): in every shipped scenario with
/// a flywheel no engagement is shorter than the clutch's own response, the shortest interval
/// its coil allows once pulled in (`tau_off ln(pull-in / drop-out)` = 20.8 ms with the
/// defaults, so 25 ms at a 5 ms step); ch4.5.2's engagement rate and cadence error are within
/// 2x of the thesis's 6.25 Hz and 3.63 rpm (0.38 rad/s); the thesis's printed optima run
/// 20 s without stalling (every 1 s mean above 25 rpm) and the chapter 4 summaries carry both
/// definitions of pulse width and efficiency.
#[test]
fn the_clutch_engages_no_shorter_than_it_can_and_the_thesis_optima_run() {
    let min_engagement = 0.03 * (0.5f64 / 0.25).ln();
    for name in SHIPPED {
        let s = shipped(name);
        let m = metrics_of(&s);
        let hz = num(&m, "clutch_engagement_frequency_hz");
        if hz == 0.0 {
            continue;
        }
        let shortest = num(&m, "clutch_shortest_engagement_s");
        assert!(shortest >= min_engagement, "{name}: an engagement of {shortest} s, shorter than the clutch's {min_engagement} s");
        assert!(num(&m, "clutch_engagements_per_revolution") > 0.0, "{name}");
    }
    let ii = metrics_of(&shipped("ch4.5.2"));
    let (hz, rmse) = (num(&ii, "clutch_engagement_frequency_hz"), num(&ii, "cadence_rmse_rpm"));
    assert!((6.25 / 2.0..=12.5).contains(&hz), "ch4.5.2 engagement {hz} Hz (thesis 6.25 Hz)");
    assert!((3.63 / 2.0..=7.26).contains(&rmse), "ch4.5.2 RMSE {rmse} rpm (thesis 3.63 rpm)");
    for key in ["thesis_mean_pulse_width_us", "mean_pulse_width_stimulated_us", "thesis_efficiency_percent", "muscle_efficiency_percent"] {
        assert!(num(&ii, key).is_finite() && num(&ii, key) > 0.0, "{key}");
    }
    for name in ["ch6.2-ga11-thesis", "ch6.3-moga-thesis"] {
        let mem = run_memory(&shipped(name), false);
        let w = mem.columns.iter().position(|c| c.name == "bike.crank_speed").unwrap();
        for k in 0..20 {
            let window: Vec<f64> = mem.times.iter().zip(&mem.rows).filter(|(tt, _)| **tt > k as f64 && **tt <= k as f64 + 1.0).map(|(_, r)| r[w]).collect();
            let mean_rpm = window.iter().sum::<f64>() / window.len() as f64 * 30.0 / std::f64::consts::PI;
            assert!(mean_rpm > 25.0, "{name}: 1 s mean cadence {mean_rpm} rpm in [{k}, {}] s", k + 1);
        }
    }
}

/// A sweep over a mode parameter by item names: the points' cells show the names as written,
/// both points validate against the FMUs' items and run, and they differ (PID and Mamdani are
/// different laws); a name that is no item is refused by the validation, naming it.
#[test]
fn a_sweep_over_named_modes_runs_each_item() {
    use fescycle_experiments::experiment::{Experiment, Kind};
    use fescycle_experiments::sweep::{run_sweep, SweepOptions};
    let dir = tempfile::tempdir().unwrap();
    let text = |values: &str| {
        format!("base = \"example\"\nstop_time = 2.0\nmetrics_from_time = 1.0\n[sweep.parameters]\n\"controller.law\" = {{ values = {values} }}\n")
    };
    let path = dir.path().join("laws.toml");
    std::fs::write(&path, text("[\"pid\", \"mamdani\"]")).unwrap();
    let exp = Experiment::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let Kind::Sweep(spec) = &exp.kind else { panic!("a sweep") };
    let points = spec.points();
    assert_eq!(points.iter().map(|p| p.cells()).collect::<Vec<_>>(), [vec!["pid".to_string()], vec!["mamdani".to_string()]]);
    let build = BuildOptions { fmu_dir: fmu_dir(), monolithic: false, metrics: true };
    let sets: Vec<_> = points.iter().map(|p| p.settings.clone()).collect();
    assert_eq!(exp.validate(&build, &sets).unwrap_or_else(|e| panic!("{e}")), 3);
    let opts = SweepOptions { out: dir.path().join("out"), jobs: Some(1), build: build.clone(), keep_runs: false };
    run_sweep(&exp, &opts, None, &()).unwrap_or_else(|e| panic!("{e}"));
    let table = std::fs::read_to_string(opts.out.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = table.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{table}");
    assert!(rows[0].starts_with("0,pid,") && rows[1].starts_with("1,mamdani,"), "{table}");
    assert_ne!(rows[0].split_once(",pid,").unwrap().1, rows[1].split_once(",mamdani,").unwrap().1, "the two laws run differently");

    let bad = Experiment::from_str(&text("[\"pid\", \"fuzzy\"]"), &path).unwrap();
    let Kind::Sweep(spec) = &bad.kind else { panic!("a sweep") };
    let sets: Vec<_> = spec.points().iter().map(|p| p.settings.clone()).collect();
    let e = bad.validate(&build, &sets).unwrap_err().to_string();
    assert!(e.contains("\"fuzzy\" is not an item") && e.contains("pid = 1, mamdani = 2, pattern = 3"), "{e}");
}
