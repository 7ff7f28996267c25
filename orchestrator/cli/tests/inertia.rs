//! `fescycle inertia` (thesis eq. 5.3, Appendix B) through the packaged fes_bike FMU.

// The core's test helpers (one copy for the three crates).
use crate::common;

use fescycle_experiments::inertia::{self, parse_grid, Position, Request};
use std::path::Path;

fn args(out: &Path) -> Request {
    Request {
        positions: vec![Position { x: 0.70, y: 0.0 }],
        sets: vec![],
        out: out.to_path_buf(),
        fmu_dir: common::fmu_dir(),
        reference: None,
    }
}

/// (header, rows) of a written CSV, `#` lines skipped.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    (header, rows)
}

#[test]
fn reproduces_the_thesis_table_at_070_000_and_agrees_with_the_analytic_inertia() {
    let dir = tempfile::tempdir().unwrap();
    let out = inertia::run(&args(dir.path())).unwrap_or_else(|e| panic!("{e}"));

    // The CSV in the layout of the thesis's Table B.3 file (fmu-bike/tests/data/).
    let (header, rows) = read_csv(&out.csv);
    assert_eq!(header, ["angle_deg", "x0.70_y0.00", "x0.70_y0.00_analytic"]);
    assert_eq!(rows.len(), 360);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], (k + 1) as f64);
    }

    // Compared here, independently of `inertia::compare`, with the thesis's Table B.3 column.
    let reference = inertia::read_reference(&inertia::default_reference()).unwrap();
    assert_eq!(reference.len(), 360);
    let meas: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    let refv: Vec<f64> = rows.iter().map(|r| reference.iter().find(|q| q.0 == r[0]).unwrap().1).collect();
    let n = 360.0;
    let (mx, my) = (meas.iter().sum::<f64>() / n, refv.iter().sum::<f64>() / n);
    let cov: f64 = meas.iter().zip(&refv).map(|(x, y)| (x - mx) * (y - my)).sum();
    let vx: f64 = meas.iter().map(|x| (x - mx).powi(2)).sum();
    let vy: f64 = refv.iter().map(|y| (y - my).powi(2)).sum();
    let corr = cov / (vx * vy).sqrt();
    let rms = (meas.iter().zip(&refv).map(|(x, y)| ((x - y) / y).powi(2)).sum::<f64>() / n).sqrt();
    let worst = rows.iter().map(|r| (r[1] - r[2]).abs() / r[2]).fold(0.0, f64::max);
    println!("correlation {corr:.4}, RMS relative difference {:.2} %, measured vs analytic {:.4} %", rms * 100.0, worst * 100.0);
    assert!(corr > 0.99, "correlation {corr}");
    assert!(rms < 0.08, "RMS relative difference {rms}");
    assert!(worst < 1e-3, "measured vs analytic {worst}");

    // The tool's own comparison says the same.
    let r = out.reference.clone().expect("the (0.70, 0.00) column is compared with the thesis's Table B.3 column");
    let (reference, c) = (r.table, r.comparison);
    assert_eq!(c.n, 360);
    assert!((c.correlation - corr).abs() < 1e-4 && (c.rms_relative_difference - rms).abs() < 1e-4, "{c:?}");
    let figure = dir.path().join("crank_inertia.svg");
    fescycle_cli::figures::experiments::inertia(&out.table, Some(&reference), &figure).unwrap();
    assert!(figure.is_file() && std::fs::metadata(&figure).unwrap().len() > 1000);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out.summary).unwrap()).unwrap();
    assert!(summary["reference"]["comparison"]["correlation"].as_f64().unwrap() > 0.99);
}

#[test]
fn an_unreachable_grid_point_is_reported_and_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = args(dir.path());
    a.positions = parse_grid("0.75:0.80:0.05,0:0:1").unwrap();
    let out = inertia::run(&a).unwrap_or_else(|e| panic!("{e}"));
    let labels: Vec<String> = out.table.series.iter().map(|s| s.position.label()).collect();
    assert_eq!(labels, ["x0.75_y0.00"]);
    assert_eq!(out.table.skipped.len(), 1);
    let (p, msg) = &out.table.skipped[0];
    assert_eq!(*p, Position { x: 0.80, y: 0.0 });
    assert!(msg.contains("unreachable crank geometry"), "{msg}");
    let text = std::fs::read_to_string(&out.csv).unwrap();
    assert!(text.contains("# skipped x0.80_y0.00"), "{text}");
    let (header, rows) = read_csv(&out.csv);
    assert_eq!(header, ["angle_deg", "x0.75_y0.00", "x0.75_y0.00_analytic"]);
    assert_eq!(rows.len(), 360);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out.summary).unwrap()).unwrap();
    assert_eq!(summary["skipped"][0]["label"], "x0.80_y0.00");
    // no (0.70, 0.00) column, so no comparison
    assert!(out.reference.is_none());
}

#[test]
fn set_changes_the_model_and_rejects_unknown_or_fixed_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let base = inertia::run(&args(dir.path())).unwrap();
    let mut a = args(dir.path());
    a.sets = vec!["body_mass=90".into(), "crank_length=0.15".into(), "trunk_recline=60 deg".into()];
    let heavier = inertia::run(&a).unwrap_or_else(|e| panic!("{e}"));
    let (b, h) = (&base.table.series[0], &heavier.table.series[0]);
    assert!(h.measured.iter().zip(&b.measured).all(|(h, b)| h > b), "a heavier rider with a longer crank has more inertia");
    assert!(h.worst_self_difference() < 1e-3);
    assert!(std::fs::read_to_string(&heavier.csv).unwrap().contains("# fes_bike parameters set: body_mass=90, crank_length=0.15, trunk_recline=60 deg"));

    let err = |set: &str| {
        let mut a = args(dir.path());
        a.sets = vec![set.into()];
        inertia::run(&a).unwrap_err().to_string()
    };
    let e = err("body_heigth=1.7");
    assert!(e.contains("no parameter 'body_heigth'") && e.contains("did you mean 'body_height'"), "{e}");
    let e = err("gravity=9.81");
    assert!(e.contains("the inertia measurement sets gravity itself"), "{e}");
    let e = err("body_mass=heavy");
    assert!(e.contains("--set body_mass=heavy") && e.contains("not a number"), "{e}");
    let e = err("trunk_recline=50 furlongs");
    assert!(e.contains("unit 'furlongs'") && e.contains("'deg'"), "{e}");
    let e = err("crank_inertia=1");
    assert!(e.contains("not a parameter"), "{e}");
    let e = err("body_height");
    assert!(e.contains("expected name=value"), "{e}");
}

#[test]
fn the_command_line_reports_an_unknown_parameter_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fescycle"))
        .args(["inertia", "--set", "saddle_height=0.9", "--out"])
        .arg(dir.path())
        .arg("--fmu-dir")
        .arg(common::fmu_dir())
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("error: inertia: --set saddle_height: fes_bike has no parameter 'saddle_height'"), "{stderr}");
}

#[test]
fn appendix_b_is_the_20_reachable_positions_of_chapter_5_5() {
    let p = inertia::appendix_b();
    assert_eq!(p.len(), 20);
    let labels: Vec<String> = p.iter().map(Position::label).collect();
    assert_eq!(labels[0], "x0.60_y-0.10");
    assert_eq!(labels[19], "x0.75_y0.10");
    assert!(labels.iter().all(|l| !l.starts_with("x0.80")));
    assert!(labels.contains(&"x0.70_y0.00".to_string()));
    // the same positions as the grid of ch. 5.5 without x = 0.80
    let g = inertia::parse_grid("0.60:0.75:0.05,-0.10:0.10:0.05").unwrap();
    assert_eq!(g.iter().map(Position::label).collect::<Vec<_>>(), labels);
    assert!(inertia::parse_grid("0.6:0.8").unwrap_err().to_string().contains("x0:x1:dx,y0:y1:dy"));
    assert!(inertia::parse_grid("0.6:0.5:0.05,0").unwrap_err().to_string().contains("ends before it starts"));
}
