//! Figures: written for a scenario run (SVG that parses as XML, with the titles and axis
//! labels; PNG beside it), only for what was recorded, and the decimation that keeps them
//! small keeps every bucket's extrema.

#![allow(clippy::result_large_err)]
// The core's test helpers (one copy for the three crates).
use crate::common;
use fescycle::TomlFile;
use common::*;
use fescycle::system::{BuildOptions, System};
use fescycle::run::{run_system, RunOptions};
use fescycle_cli::figures::{self as plots, draw_run, Decimator, FigureOptions, Marks};
use fescycle::scenario::{ParamValue, Scenario};
use std::path::Path;

fn example(stop: f64) -> Scenario {
    let mut s = Scenario::from_file(&example_path()).unwrap();
    s.set_stop_time(stop).unwrap();
    s
}

fn run_with_figures(s: &Scenario, out: &Path) -> Vec<String> {
    let build = BuildOptions { fmu_dir: fmu_dir(), monolithic: false, metrics: true };
    let mut system = System::build(s, &build).unwrap();
    let o = RunOptions { out_dir: out.to_path_buf(), build };
    let r = run_system(&mut system, &o, None, &()).unwrap();
    assert_eq!(r.summary.status, "completed");
    let figures = draw_run(out, system.scenario(), r.summary.start_time, r.summary.time_reached, &FigureOptions::default()).unwrap();
    for f in &figures {
        assert!(f.is_file(), "{} was listed but not written", f.display());
        assert!(f.starts_with(out.join("figures")), "{}", f.display());
    }
    let mut stems: Vec<String> = figures
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "svg"))
        .map(|f| f.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    stems
}

/// Every text node of an SVG file, after checking the whole file parses as XML with an
/// `<svg>` root.
fn svg_texts(path: &Path) -> Vec<String> {
    use quick_xml::events::Event;
    let text = std::fs::read_to_string(path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut texts = Vec::new();
    let mut root = None;
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => {
                if root.is_none() {
                    root = Some(String::from_utf8_lossy(e.name().as_ref()).into_owned());
                }
            }
            Ok(Event::Text(t)) => texts.push(t.unescape().unwrap().into_owned()),
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("{}: not well-formed XML at {}: {e}", path.display(), reader.buffer_position()),
        }
    }
    assert_eq!(root.as_deref(), Some("svg"), "{}", path.display());
    texts
}

fn has(texts: &[String], needle: &str, file: &Path) {
    assert!(texts.iter().any(|t| t.contains(needle)), "{}: no text containing {needle:?} in {texts:?}", file.display());
}

#[test]
fn a_scenario_run_writes_its_figures() {
    let d = tempfile::tempdir().unwrap();
    let s = example(3.0);
    let stems = run_with_figures(&s, d.path());
    let expected =
        ["cadence", "cadence_error", "clutch", "fitness", "flywheel", "force_drop", "muscle_torques", "pulse_widths"];
    assert_eq!(stems, expected, "the example records no knee angles, so no knee figure");
    let fig = d.path().join("figures");
    for stem in expected {
        let png = fig.join(format!("{stem}.png"));
        let bytes = std::fs::read(&png).unwrap();
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 5000, "{}", png.display());
        let svg = fig.join(format!("{stem}.svg"));
        let texts = svg_texts(&svg);
        has(&texts, &s.name, &svg);
        has(&texts, "time (s)", &svg);
    }
    let labels = [
        ("cadence", vec!["Crank speed", "crank speed (rpm)", "reference"]),
        ("cadence_error", vec!["Cadence error", "cadence error (rpm)"]),
        ("pulse_widths", vec!["right pulse width (µs)", "left pulse width (µs)"]),
        ("muscle_torques", vec!["muscle_right torque (N·m)", "muscle_left torque (N·m)", "knee extension"]),
        ("flywheel", vec!["speed (rpm)", "clutch engaged", "flywheel speed"]),
        ("clutch", vec!["Clutch engagement"]),
        ("fitness", vec!["fitness (-)", "muscle_left VS"]),
        ("force_drop", vec!["force drop F(X, Y) (%)"]),
    ];
    for (stem, want) in labels {
        let svg = fig.join(format!("{stem}.svg"));
        let texts = svg_texts(&svg);
        for w in want {
            has(&texts, w, &svg);
        }
    }
}

#[test]
fn a_run_without_the_flywheel_draws_no_flywheel_figure() {
    let d = tempfile::tempdir().unwrap();
    let mut s = example(2.0);
    s.set_parameter("bike", "flywheel_enabled", ParamValue::Boolean(false)).unwrap();
    s.set_parameter("controller", "clutch_logic", ParamValue::Integer(0)).unwrap();
    let stems = run_with_figures(&s, d.path());
    assert!(stems.contains(&"cadence".to_string()) && stems.contains(&"pulse_widths".to_string()), "{stems:?}");
    assert!(!stems.contains(&"flywheel".to_string()) && !stems.contains(&"clutch".to_string()), "{stems:?}");
    assert!(!d.path().join("figures/flywheel.svg").exists());
}

#[test]
fn knee_figure_when_knee_angles_are_recorded() {
    let d = tempfile::tempdir().unwrap();
    let text = example_text().replace(
        "    \"bike.crank_angle\",\n",
        "    \"bike.crank_angle\",\n    \"bike.right_knee_angle\",\n    \"bike.left_knee_angle\",\n",
    );
    assert!(text.contains("bike.right_knee_angle"));
    let mut s = scenario_in(d.path(), "knees.toml", &text).unwrap();
    s.set_stop_time(1.0).unwrap();
    let stems = run_with_figures(&s, &d.path().join("out"));
    assert!(stems.contains(&"knee_angles".to_string()), "{stems:?}");
    let svg = d.path().join("out/figures/knee_angles.svg");
    let texts = svg_texts(&svg);
    has(&texts, "right knee angle (deg)", &svg);
    has(&texts, "left knee angle (deg)", &svg);
}

#[test]
fn decimation_keeps_the_extrema_of_each_bucket() {
    // A noisy signal with spikes, 100 samples per bucket.
    let (n, buckets) = (50_000usize, 500usize);
    let mut x: u64 = 12345;
    let mut samples = Vec::with_capacity(n);
    for k in 0..n {
        x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let noise = ((x >> 33) as f64 / (1u64 << 31) as f64) - 0.5;
        let spike = if k % 7919 == 0 { 50.0 } else { 0.0 };
        let t = k as f64 * 0.001;
        samples.push((t, (t * 3.0).sin() + noise + spike));
    }
    let (t0, t1) = (0.0, n as f64 * 0.001);
    let mut d = Decimator::new(t0, t1, buckets);
    for &(t, v) in &samples {
        d.push(t, v);
    }
    let pts = d.points();
    assert!(pts.len() <= 4 * buckets, "{} points", pts.len());
    assert!(pts.windows(2).all(|w| w[0].0 < w[1].0), "points in time order");
    // The bucket of a time as the decimator computes it (t * buckets / span, floored).
    let scale = buckets as f64 / (t1 - t0);
    for b in 0..buckets {
        let inb = |t: f64| ((t - t0) * scale).floor() as usize == b;
        let raw: Vec<&(f64, f64)> = samples.iter().filter(|s| inb(s.0)).collect();
        let kept: Vec<&(f64, f64)> = pts.iter().filter(|s| inb(s.0)).collect();
        let max = raw.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        let min = raw.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        assert!(kept.contains(max) && kept.contains(min), "bucket {b}: extrema {min:?} {max:?} not in {kept:?}");
        assert!(kept.contains(&raw[0]) && kept.contains(raw.last().unwrap()), "bucket {b}: first/last kept");
    }
    // Every spike survives.
    assert_eq!(pts.iter().filter(|p| p.1 > 40.0).count(), samples.iter().filter(|p| p.1 > 40.0).count());
    // Few samples: all kept.
    let mut d = Decimator::new(0.0, 1.0, 100);
    for k in 0..50 {
        d.push(k as f64 / 50.0, k as f64);
    }
    assert_eq!(d.points().len(), 50);
}

#[test]
fn read_decimated_streams_a_long_csv() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("results.csv");
    let mut text = String::from("time,a.x,a.y\n");
    let rows = 240_001; // 1200 s at 5 ms
    for k in 0..rows {
        let t = k as f64 * 0.005;
        let y = if k == 123_457 { -7.0 } else { (t * 0.1).cos() };
        text.push_str(&format!("{t},{},{y}\n", k % 3));
    }
    std::fs::write(&p, text).unwrap();
    let r = plots::read_decimated(&p, &["a.y", "a.missing", "a.x"], 0.0, 1200.0, 1000).unwrap();
    assert!(r[1].is_none());
    let y = r[0].as_ref().unwrap();
    assert!(y.len() <= 4000, "{}", y.len());
    assert!(y.iter().any(|p| p.1 == -7.0), "the one low sample is kept");
    assert_eq!(y.first().unwrap().0, 0.0);
    assert_eq!(y.last().unwrap().0, 1200.0);
    let x = r[2].as_ref().unwrap();
    assert!(x.iter().all(|p| p.1 == 0.0 || p.1 == 1.0 || p.1 == 2.0));

    std::fs::write(&p, "time,a.x\n0,1\n0.005,oops\n").unwrap();
    let e = plots::read_decimated(&p, &["a.x"], 0.0, 1.0, 10).unwrap_err().to_string();
    assert!(e.contains("line 3") && e.contains("a.x") && e.contains("oops"), "{e}");
}

#[test]
fn line_and_scatter_charts_for_other_modules() {
    let d = tempfile::tempdir().unwrap();
    let a: Vec<(f64, f64)> = (0..20).map(|k| (k as f64 * 0.1, (k as f64 * 0.3).sin())).collect();
    let b: Vec<(f64, f64)> = a.iter().map(|p| (p.0, p.1 * 0.5)).collect();
    let svg = d.path().join("sweep/rmse.svg");
    plots::xy_chart(&svg, Marks::Lines, "Cadence RMSE vs gear ratio", "gear ratio R (-)", "cadence RMSE (rpm)", &[("fuzzy", &a), ("boolean", &b)])
        .unwrap();
    let texts = svg_texts(&svg);
    for w in ["Cadence RMSE vs gear ratio", "gear ratio R (-)", "cadence RMSE (rpm)", "fuzzy", "boolean"] {
        has(&texts, w, &svg);
    }
    assert_eq!(std::fs::read_to_string(&svg).unwrap().matches("<circle").count(), 0, "lines draw no markers");
    let png = d.path().join("pareto.png");
    plots::xy_chart(&png, Marks::Points, "Pareto front", "1 / efficiency (-)", "cadence RMSE (rpm)", &[("front", &a)]).unwrap();
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let svg = d.path().join("pareto.svg");
    plots::xy_chart(&svg, Marks::Points, "Pareto front", "1 / efficiency (-)", "cadence RMSE (rpm)", &[("front", &a)]).unwrap();
    let circles = std::fs::read_to_string(&svg).unwrap().matches("<circle").count();
    assert!(circles >= a.len(), "{circles} markers");
    let e = plots::xy_chart(&d.path().join("x.pdf"), Marks::Lines, "t", "x", "y", &[("a", &a)]).unwrap_err().to_string();
    assert!(e.contains("x.pdf") && e.contains(".svg or .png"), "{e}");
}
