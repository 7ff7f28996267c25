//! The figures of the experiments: sweeps (each metric against the swept parameter, and
//! against the referred flywheel inertia for gear-ratio sweeps), optimisations (convergence,
//! Pareto front), the crank-inertia table (Appendix B style) and the force-drop fit (Figure
//! 2.9 style).

use fescycle::scenario::ParamValue;
use fescycle::{Error, Result};
use fescycle_experiments::experiment::{Experiment, OptimizeSpec, SweepSpec};
use fescycle_experiments::fit::{Fit, Point};
use fescycle_experiments::inertia::{Series, Table};
use super::Marks;
use fes_optim::Run;
use std::path::{Path, PathBuf};

/// The figures of a finished sweep, drawn from its table into `dir`.
pub fn sweep(exp: &Experiment, spec: &SweepSpec, table: &Path, dir: &Path) -> Result<Vec<PathBuf>> {
    let header = fescycle_experiments::sweep::header(exp, spec);
    let mut f = draw_figures(spec, table, dir, &header)?;
    f.extend(draw_referred_inertia_figures(exp, spec, table, dir, &header)?);
    Ok(f)
}

/// The rows of a sweep table (`sweep.csv`) read back.
fn read_table(table: &Path) -> Result<Vec<csv::StringRecord>> {
    let mut rdr = csv::Reader::from_path(table)
        .map_err(|e| Error::Data { message: format!("{}: cannot read it back: {e}", table.display()) })?;
    Ok(rdr.records().filter_map(|r| r.ok()).collect())
}

/// A Real parameter of the experiment's base scenario (fixed overrides applied), in the
/// variable's own unit (values written with another unit are not used here).
fn base_real(exp: &Experiment, instance: &str, variable: &str) -> Option<f64> {
    exp.base.parameters.iter().rev().find(|p| p.target.instance == instance && p.target.variable == variable).and_then(|p| {
        match &p.value {
            ParamValue::Real(v, None) => Some(*v),
            ParamValue::Integer(i) => Some(*i as f64),
            _ => None,
        }
    })
}

/// When a sweep varies the bike's gear ratio, every metric is also drawn against the
/// flywheel's inertia referred to the crank, I_f / R^2 with I_f = m r^2 / 2 (thesis eqs. 5.5
/// and 5.11), the x axis of the thesis's chapter 5 figures. The flywheel mass and radius come
/// from the point when they are swept, else from the experiment's base scenario, else the
/// bike's defaults (5 kg, 0.2 m).
fn draw_referred_inertia_figures(
    exp: &Experiment,
    spec: &SweepSpec,
    table: &Path,
    dir: &Path,
    header: &[String],
) -> Result<Vec<PathBuf>> {
    let col = |v: &str| spec.parameters.iter().position(|p| p.instance == "bike" && p.variable == v && p.unit.is_none());
    let Some(ratio) = col("gear_ratio") else { return Ok(Vec::new()) };
    let (mass, radius) = (col("flywheel_mass"), col("flywheel_radius"));
    let m0 = base_real(exp, "bike", "flywheel_mass").unwrap_or(5.0);
    let r0 = base_real(exp, "bike", "flywheel_radius").unwrap_or(0.2);
    let rows = read_table(table)?;
    let np = spec.parameters.len();
    let cell = |r: &csv::StringRecord, k: Option<usize>, default: f64| {
        k.map_or(Some(default), |k| r.get(1 + k).and_then(|s| s.parse::<f64>().ok()))
    };
    let mut out = Vec::new();
    for (mi, name) in header.iter().enumerate().skip(np + 4) {
        let mut pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.get(1 + np) == Some("completed"))
            .filter_map(|r| {
                let (rr, m, rad) = (cell(r, Some(ratio), 0.0)?, cell(r, mass, m0)?, cell(r, radius, r0)?);
                let y = r.get(mi).and_then(|s| s.parse::<f64>().ok()).filter(|y| y.is_finite())?;
                (rr > 0.0).then(|| (0.5 * m * rad * rad / (rr * rr), y))
            })
            .collect();
        if pts.is_empty() {
            continue;
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let file = format!("{}_vs_referred_inertia", name.replace(['/', ' ', '[', ']'], "_"));
        for ext in ["svg", "png"] {
            let p = dir.join(format!("{file}.{ext}"));
            let x_label = "referred flywheel inertia I_f / R^2 (kg m^2)";
            super::xy_chart(&p, Marks::Points, name, x_label, name, &[(name.as_str(), pts.as_slice())])?;
            out.push(p);
        }
    }
    Ok(out)
}

/// Each metric against the first swept parameter, one line per combination of the others.
fn draw_figures(spec: &SweepSpec, table: &Path, dir: &Path, header: &[String]) -> Result<Vec<PathBuf>> {
    let rows = read_table(table)?;
    let np = spec.parameters.len();
    let status_col = 1 + np;
    let first_metric = np + 4;
    // x: the first parameter; other parameters not zipped with it name the lines.
    let g0 = spec.parameters[0].group;
    let others: Vec<usize> = (1..np).filter(|&k| spec.parameters[k].group != g0).collect();
    let x_of = |r: &csv::StringRecord| r.get(1).and_then(|s| s.parse::<f64>().ok());
    if rows.iter().all(|r| x_of(r).is_none()) {
        return Ok(Vec::new()); // a non-numeric first parameter: no figure
    }
    let mut out = Vec::new();
    for (mi, name) in header.iter().enumerate().skip(first_metric) {
        let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for r in rows.iter().filter(|r| r.get(status_col) == Some("completed")) {
            let (Some(x), Some(y)) = (x_of(r), r.get(mi).and_then(|s| s.parse::<f64>().ok())) else { continue };
            if !y.is_finite() {
                continue;
            }
            let label: Vec<String> =
                others.iter().map(|&k| format!("{} = {}", spec.parameters[k].column(), r.get(1 + k).unwrap_or(""))).collect();
            let label = label.join(", ");
            match lines.iter_mut().find(|l| l.0 == label) {
                Some(l) => l.1.push((x, y)),
                None => lines.push((label, vec![(x, y)])),
            }
        }
        if lines.is_empty() {
            continue;
        }
        for l in &mut lines {
            l.1.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let series: Vec<(&str, &[(f64, f64)])> = lines.iter().map(|(l, p)| (l.as_str(), p.as_slice())).collect();
        let file = name.replace(['/', ' ', '[', ']'], "_");
        let x_label = spec.parameters[0].column();
        for ext in ["svg", "png"] {
            let p = dir.join(format!("{file}.{ext}"));
            let single = series.len() == 1 && series[0].1.len() == 1;
            super::xy_chart(&p, if single { Marks::Points } else { Marks::Lines }, name, &x_label, name, &series)?;
            out.push(p);
        }
    }
    Ok(out)
}

/// The convergence curve of each objective (best so far, population best and mean per
/// generation) and, with two objectives, the Pareto front (every evaluated point, the
/// non-dominated set, the chosen point).
pub fn optimize(spec: &OptimizeSpec, run: &Run, dir: &Path) -> Result<()> {
    let h = run.history();
    for (j, o) in spec.objectives.iter().enumerate() {
        let so_far: Vec<(f64, f64)> = h.iter().map(|r| (r.generation as f64, r.best_so_far[j])).collect();
        let best: Vec<(f64, f64)> = h.iter().map(|r| (r.generation as f64, r.best[j])).collect();
        let mean: Vec<(f64, f64)> = h.iter().map(|r| (r.generation as f64, r.mean[j])).collect();
        let file = format!("convergence_{}", o.name.replace(['/', '*', ' '], "_"));
        for ext in ["svg", "png"] {
            super::xy_chart(
                &dir.join(format!("{file}.{ext}")),
                Marks::Lines,
                &format!("convergence: {}", o.name),
                "generation",
                &o.name,
                &[("best so far", &so_far), ("population best", &best), ("population mean", &mean)],
            )?;
        }
    }
    if spec.objectives.len() == 2 {
        let all: Vec<(f64, f64)> = run
            .evaluated()
            .iter()
            .filter(|e| e.objectives.iter().all(|x| x.is_finite()))
            .map(|e| (e.objectives[0], e.objectives[1]))
            .collect();
        let mut front: Vec<(f64, f64)> = run.non_dominated().iter().map(|e| (e.objectives[0], e.objectives[1])).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        let chosen: Vec<(f64, f64)> =
            run.choose(spec.choose_weights.as_deref()).map(|c| vec![(c.objectives[0], c.objectives[1])]).unwrap_or_default();
        for ext in ["svg", "png"] {
            super::xy_chart(
                &dir.join(format!("pareto.{ext}")),
                Marks::Points,
                "Pareto front",
                &spec.objectives[0].name,
                &spec.objectives[1].name,
                &[("all evaluated", &all), ("non-dominated", &front), ("chosen", &chosen)],
            )?;
        }
    }
    Ok(())
}

/// Figure (Appendix B style): inertia against crank angle, one line per position (the
/// measured 0.04/alpha), one panel per crank x; for a single position also the FMU's
/// I(theta) (dashed) and the reference table when it was compared. Drawn with
/// [`super::Chart`].
pub fn inertia(table: &Table, reference: Option<&[(f64, f64)]>, path: &Path) -> Result<()> {
    use super::{Chart, Panel, Series as Line};
    let pts = |v: &[f64]| -> Vec<(f64, f64)> { table.angles_deg.iter().copied().zip(v.iter().copied()).collect() };
    let mut panels: Vec<Panel> = Vec::new();
    if let [s] = table.series.as_slice() {
        let mut series = vec![Line::new(format!("{} measured 0.04/alpha", s.position.label()), pts(&s.measured))];
        if let Some(r) = reference {
            series.push(Line::new("thesis Table B.3 (vN4D)", r.to_vec()));
        }
        series.push(Line::reference(format!("{} FMU I(theta)", s.position.label()), pts(&s.analytic)));
        panels.push(Panel { y_label: "inertia (kg m2)".into(), series, ..Panel::default() });
    } else {
        // one panel per crank x, one line per y
        let mut xs: Vec<f64> = Vec::new();
        for s in &table.series {
            if !xs.iter().any(|x| (x - s.position.x).abs() < 1e-9) {
                xs.push(s.position.x);
            }
        }
        for x in xs {
            let series = table
                .series
                .iter()
                .filter(|s| (s.position.x - x).abs() < 1e-9)
                .map(|s| Line::new(format!("y = {:.2} m", s.position.y + 0.0), pts(&s.measured)))
                .collect();
            panels.push(Panel { y_label: format!("x = {x:.2} m: I (kg m2)"), series, ..Panel::default() });
        }
    }
    let worst = table.series.iter().map(Series::worst_self_difference).fold(0.0, f64::max);
    let chart = Chart {
        title: format!(
            "Crank-referred inertia, humanoid + bicycle (eq. 5.3); measured vs FMU I(theta) within {:.4} %",
            worst * 100.0
        ),
        x_label: "crank angle (deg)".into(),
        panels,
    };
    chart.write(path)
}


/// Figure 2.9 style: normalised force drop against stimulus number, one colour per pulse
/// width, the data as points and the fitted surface's section at that pulse width as a line.
pub fn force_drop_fit(fit: &Fit, points: &[Point], path: &Path) -> Result<()> {
    use plotters::prelude::*;
    let tool = |m: String| Error::Tool { what: "fit", message: format!("{}: cannot draw the figure: {m}", path.display()) };
    super::fonts()?;
    let mut widths: Vec<f64> = points.iter().map(|q| q.y).collect();
    widths.sort_by(|a, b| a.total_cmp(b));
    widths.dedup();
    let (x0, x1) = (fit.range.0, fit.range.1);
    let samples = 200;
    let curve = |y: f64| -> Vec<(f64, f64)> {
        (0..=samples).map(|k| x0 + (x1 - x0) * k as f64 / samples as f64).map(|x| (x, fit.eval(x, y))).collect()
    };
    let all_y = points.iter().map(|q| q.f).chain(widths.iter().flat_map(|&w| curve(w).into_iter().map(|p| p.1)));
    let (lo, hi) = all_y.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let pad = ((hi - lo) * 0.05).max(1e-3);
    let render = || -> Result<(), String> {
        let root = SVGBackend::new(path, (1000, 620)).into_drawing_area();
        let e = |x: plotters::drawing::DrawingAreaErrorKind<std::io::Error>| x.to_string();
        root.fill(&WHITE).map_err(e)?;
        let title = format!(
            "Force drop (eq. 2.6) fitted: R^2 = {:.4}, RMSE = {:.4} (data: points, fit: lines)",
            fit.r_squared, fit.rmse
        );
        let root = root.titled(&title, ("sans-serif", 19).into_font().style(FontStyle::Bold)).map_err(e)?;
        let xpad = (x1 - x0).max(1.0) * 0.02;
        let mut c = ChartBuilder::on(&root)
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(72)
            .build_cartesian_2d((x0 - xpad)..(x1 + xpad), (lo - pad)..(hi + pad))
            .map_err(e)?;
        c.configure_mesh()
            .x_desc("stimulus number X")
            .y_desc("normalised force drop (F - Fmax) / Fmax")
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .bold_line_style(RGBColor(205, 205, 205))
            .light_line_style(RGBColor(240, 240, 240))
            .draw()
            .map_err(e)?;
        for (k, &w) in widths.iter().enumerate() {
            let color = super::PALETTE[k % super::PALETTE.len()];
            c.draw_series(points.iter().filter(|q| q.y == w).map(|q| Circle::new((q.x, q.f), 2, color.mix(0.6).filled())))
                .map_err(e)?;
            c.draw_series(LineSeries::new(curve(w), color.stroke_width(2)))
                .map_err(e)?
                .label(format!("{w} us"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        super::draw_legend(&mut c, SeriesLabelPosition::LowerLeft).map_err(e)?;
        root.present().map_err(e)
    };
    render().map_err(tool)
}

/// The sessions of a sweep whose runs were kept (`--keep-runs`; thesis Figs. 6.14-6.17): the
/// 10 s mean cadence with the thesis's 30-40 rpm band (dashed), and the mean vasti fitness of
/// both legs, over each completed point's session, one line per point named by the first
/// parameter of each zip group. Written to `<dir>/sessions.svg|png`.
pub fn sessions(spec: &SweepSpec, table: &Path, runs: &Path, dir: &Path) -> Result<Vec<PathBuf>> {
    use super::{Chart, Panel, Series};
    let rows = read_table(table)?;
    let np = spec.parameters.len();
    // the first parameter of each group names a line
    let namers: Vec<usize> = (0..np).filter(|&k| spec.parameters[..k].iter().all(|p| p.group != spec.parameters[k].group)).collect();
    let mut rows: Vec<&csv::StringRecord> = rows.iter().filter(|r| r.get(1 + np) == Some("completed")).collect();
    rows.sort_by_key(|r| r.get(0).and_then(|p| p.parse::<usize>().ok()).unwrap_or(usize::MAX));
    let columns = ["bike.crank_speed", "muscle_right.vs_fitness", "muscle_left.vs_fitness"];
    let (mut cadence, mut fitness) = (Vec::new(), Vec::new());
    let mut t_end: f64 = 0.0;
    for r in rows {
        let point = r.get(0).unwrap_or("");
        let csv = runs.join(point).join("results.csv");
        if !csv.is_file() {
            continue;
        }
        let w = fescycle_experiments::sweep::window_means(&csv, 10.0, &columns)?;
        let label: Vec<String> =
            namers.iter().map(|&k| format!("{} = {}", spec.parameters[k].variable, r.get(1 + k).unwrap_or(""))).collect();
        let label = label.join(", ");
        t_end = t_end.max(w.last().map_or(0.0, |(t, _)| *t));
        cadence.push(Series::new(label.clone(), w.iter().map(|(t, m)| (*t, m[0] * 30.0 / std::f64::consts::PI)).collect()));
        fitness.push(Series::new(label, w.iter().map(|(t, m)| (*t, 0.5 * (m[1] + m[2]))).filter(|p| p.1.is_finite()).collect()));
    }
    if cadence.is_empty() {
        return Ok(Vec::new());
    }
    for bound in [30.0, 40.0] {
        cadence.push(Series::reference(if bound == 30.0 { "30-40 rpm (thesis)" } else { "" }, vec![(0.0, bound), (t_end, bound)]));
    }
    let chart = Chart {
        title: "sessions: 10 s means".into(),
        x_label: "time (s)".into(),
        panels: vec![
            Panel { y_label: "cadence (rpm)".into(), series: cadence, ..Panel::default() },
            Panel { y_label: "vasti fitness (mean of both legs)".into(), series: fitness, ..Panel::default() },
        ],
    };
    let mut out = Vec::new();
    for ext in ["svg", "png"] {
        let p = dir.join(format!("sessions.{ext}"));
        chart.write(&p)?;
        out.push(p);
    }
    Ok(out)
}
