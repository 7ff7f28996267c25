//! Figures of a run, in the thesis's figure types (the table below names the thesis figures
//! each follows), and chart helpers for sweeps and optimisations with the same style.
//!
//! **Figures of a run** ([`draw_run`], drawn by `fescycle run` after the run, and by
//! `fescycle plot DIR` to redraw): read back from `<out>/results.csv`, one file per figure
//! type in `<out>/figures/`, SVG always and PNG too (text is rendered with DejaVu Sans
//! embedded in the binary, so no system font or fontconfig is needed). A figure is drawn only
//! when its variables were recorded; columns are matched on the variable part of
//! `instance.variable`, the instance's model being known from its FMU file name:
//!
//! | file | figure (thesis) | columns |
//! |---|---|---|
//! | `cadence` | crank speed with the reference (Figures 4.12, 4.20) | bike `crank_speed`, controller `cadence_reference` |
//! | `cadence_error` | cadence error, cadence mode only (Figures 4.13, 4.21) | controller `cadence_error` |
//! | `knee_angles` | knee angle vs reference per leg (Figures 3.7, 3.16, 3.33, 3.39) | bike `*_knee_angle`, controller `*_knee_reference` or `*_tracking_error` (reference = angle - error) |
//! | `pulse_widths` | stimulation pulse width per leg (Figures 3.9-3.12, 3.21-3.24, 3.47-3.48, 4.14-4.15, 4.24-4.25) | controller `right/left_pulse_width` |
//! | `muscle_torques` | knee-extension and hip-flexion torque per muscle (Figures 3.19-3.20, 3.45-3.46) | muscle `knee_extension_torque`, `hip_flexion_torque` |
//! | `flywheel` | flywheel speed referred to the crank vs crank speed, engaged periods shaded (Figures 3.36-3.37, 3.43-3.44, 4.22) | bike `flywheel_speed_referred` (or `flywheel_speed` times the gear ratio), `crank_speed`, `clutch_engaged` |
//! | `clutch` | clutch engagement periods, step trace (Figures 3.35, 3.41-3.42, 4.23) | bike `clutch_engaged`, `clutch_engagement`, controller `clutch_command` |
//! | `fitness` | RF and VS fitness per muscle (eq. 4.4; Figure 6.15) | muscle `rf_fitness`, `vs_fitness` |
//! | `force_drop` | force-drop indicator (eq. 2.6) per muscle (Figure 3.49) | muscle `force_drop` |
//!
//! The flywheel and clutch figures are left out when the flywheel never turns and the clutch
//! never engages (a run without assistance).
//!
//! **Memory.** The CSV is streamed row by row and each column is decimated into
//! [`BUCKETS`] time buckets keeping, per bucket, the first, last, minimum and maximum sample
//! ("M4" decimation: the drawn line at pixel resolution is the same as with every sample, and
//! no peak is lost). A 1200 s run at 5 ms (240,000 rows) costs about 70 bytes per bucket and
//! column, about 2 MB, whatever its length.
//!
//! **Helpers**: [`xy_chart`] writes one panel of lines or of markers ([`Marks`]; markers for
//! e.g. Pareto fronts) to an SVG or PNG file, chosen by the file's extension; [`Chart`] for
//! several panels. The figures of
//! the experiments (sweeps, optimisations, inertia, the force-drop fit) are in
//! [`experiments`].

pub mod experiments;

use fescycle::scenario::{ParamValue, Scenario};
use fescycle::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Time buckets of the decimation (about one per horizontal pixel of a figure).
pub const BUCKETS: usize = 1000;

/// Figure width in pixels (SVG user units).
const WIDTH: u32 = 1100;
/// Height of one panel.
const PANEL_HEIGHT: u32 = 300;
/// Height of the title strip.
const TITLE_HEIGHT: u32 = 46;

const RPM: f64 = 30.0 / std::f64::consts::PI;
const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Line colours (the matplotlib "tab10" palette, which the thesis's MATLAB figures resemble).
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];
/// Shaded bands (clutch engaged).
const BAND: RGBColor = RGBColor(255, 214, 153);

// ---------------------------------------------------------------------------------------
// Charts

/// One line (or set of markers) of a panel.
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed in black (references).
    pub reference: bool,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), points, reference: false }
    }
    /// A reference line: dashed, black.
    pub fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), points, reference: true }
    }
}

/// One panel: axes sharing the chart's x axis.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// With the unit, e.g. "crank speed (rpm)".
    pub y_label: String,
    pub series: Vec<Series>,
    /// Shaded x intervals (e.g. clutch engaged), with their legend text.
    pub bands: Vec<(f64, f64)>,
    pub band_label: String,
    /// Dotted vertical lines (e.g. the clutch activation time).
    pub vlines: Vec<f64>,
    /// Fixed y range; default: the data's range with a 5 % margin.
    pub y_range: Option<(f64, f64)>,
    /// Markers instead of lines.
    pub scatter: bool,
}

/// A figure: a title, a common x axis and one or more panels stacked vertically.
#[derive(Clone, Debug, Default)]
pub struct Chart {
    pub title: String,
    /// With the unit, e.g. "time (s)".
    pub x_label: String,
    pub panels: Vec<Panel>,
}

/// Register DejaVu Sans (embedded) as plotters' "sans-serif" font, once.
pub(crate) fn fonts() -> Result<()> {
    static OK: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *OK.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Tool { what: "plots", message: "the embedded DejaVu Sans font does not parse".into() })
    }
}

/// The legend of a chart in the figures' style, at `position`.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    c: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    c.configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.35))
        .label_font(("sans-serif", 13))
        .draw()
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for v in values.filter(|v| v.is_finite()) {
        r = Some(match r {
            None => (v, v),
            Some((a, b)) => (a.min(v), b.max(v)),
        });
    }
    r
}

/// The range with a margin; a flat or empty range gets a visible height.
fn padded((a, b): (f64, f64), margin: f64) -> (f64, f64) {
    if b > a {
        let m = (b - a) * margin;
        (a - m, b + m)
    } else {
        let m = if a == 0.0 { 1.0 } else { a.abs() * 0.1 };
        (a - m, a + m)
    }
}

impl Chart {
    /// Write the chart to `path`: SVG or PNG by its extension (`.svg`, `.png`).
    pub fn write(&self, path: &Path) -> Result<()> {
        fonts()?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, "create the figures directory", e))?;
        }
        let n = self.panels.len().max(1) as u32;
        let size = (WIDTH, TITLE_HEIGHT + n * PANEL_HEIGHT);
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        let r = match ext.as_str() {
            "svg" => self.render(SVGBackend::new(path, size).into_drawing_area(), 2),
            // plotters' raster lines wider than one pixel leave spikes outside the plot area
            // on near-vertical segments (pulse-width edges), so PNG lines are one pixel.
            "png" => self.render(BitMapBackend::new(path, size).into_drawing_area(), 1),
            _ => {
                return Err(Error::Tool {
                    what: "plots",
                    message: format!("{}: a figure file must end in .svg or .png", path.display()),
                })
            }
        };
        r.map_err(|m| Error::Tool { what: "plots", message: format!("{}: cannot draw the figure: {m}", path.display()) })
    }

    fn x_range(&self) -> (f64, f64) {
        let xs = self.panels.iter().flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
        let r = finite_range(xs).unwrap_or((0.0, 1.0));
        if self.panels.iter().any(|p| p.scatter) {
            padded(r, 0.04)
        } else {
            padded(r, 0.0)
        }
    }

    fn render<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>, width: u32) -> std::result::Result<(), String> {
        let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(&self.title, ("sans-serif", 20).into_font().style(FontStyle::Bold)).map_err(e)?;
        let (x0, x1) = self.x_range();
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        let last = self.panels.len().saturating_sub(1);
        for (k, (area, p)) in areas.iter().zip(&self.panels).enumerate() {
            let ys = p.series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
            let (y0, y1) = p.y_range.unwrap_or_else(|| padded(finite_range(ys).unwrap_or((0.0, 1.0)), 0.05));
            let mut c = ChartBuilder::on(area)
                .margin_left(12)
                .margin_right(24)
                .margin_top(6)
                .margin_bottom(6)
                .x_label_area_size(if k == last { 44 } else { 26 })
                .y_label_area_size(78)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(e)?;
            let mut mesh = c.configure_mesh();
            mesh.y_desc(p.y_label.as_str())
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 15))
                .bold_line_style(RGBColor(205, 205, 205))
                .light_line_style(RGBColor(240, 240, 240));
            if k == last {
                mesh.x_desc(self.x_label.as_str());
            }
            mesh.draw().map_err(e)?;
            let mut legend = false;
            for (j, &(a, b)) in p.bands.iter().enumerate() {
                let r = c
                    .draw_series(std::iter::once(Rectangle::new([(a, y0), (b, y1)], BAND.mix(0.55).filled())))
                    .map_err(e)?;
                if j == 0 && !p.band_label.is_empty() {
                    legend = true;
                    r.label(p.band_label.as_str())
                        .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], BAND.mix(0.55).filled()));
                }
            }
            for &v in &p.vlines {
                c.draw_series(DashedLineSeries::new(vec![(v, y0), (v, y1)], 3, 4, BLACK.mix(0.6).stroke_width(1)))
                    .map_err(e)?;
            }
            let mut color_k = 0;
            for s in &p.series {
                let color = if s.reference {
                    BLACK
                } else {
                    color_k += 1;
                    PALETTE[(color_k - 1) % PALETTE.len()]
                };
                let pts = s.points.iter().copied().filter(|q| q.0.is_finite() && q.1.is_finite());
                let r = if p.scatter {
                    c.draw_series(pts.map(move |q| Circle::new(q, 3, color.filled()))).map_err(e)?
                } else if s.reference {
                    c.draw_series(DashedLineSeries::new(pts, 8, 5, color.stroke_width(width))).map_err(e)?
                } else {
                    c.draw_series(LineSeries::new(pts, color.stroke_width(width))).map_err(e)?
                };
                if !s.label.is_empty() {
                    legend = true;
                    if p.scatter {
                        r.label(s.label.as_str()).legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
                    } else {
                        r.label(s.label.as_str())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                    }
                }
            }
            if legend {
                draw_legend(&mut c, SeriesLabelPosition::UpperRight).map_err(e)?;
            }
        }
        root.present().map_err(e)
    }
}

/// How a one-panel chart draws its series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marks {
    /// Lines through the points.
    Lines,
    /// Markers only, e.g. a Pareto front: each series in its own colour (the first front
    /// first, then the dominated points, say).
    Points,
}

/// A chart of one or more series in one panel, written as SVG or PNG by `path`'s extension.
/// Labels should carry units, e.g. `"gear ratio R (-)"`, `"cadence RMSE (rpm)"`.
pub fn xy_chart(path: &Path, marks: Marks, title: &str, x_label: &str, y_label: &str, series: &[(&str, &[(f64, f64)])]) -> Result<()> {
    let chart = Chart {
        title: title.to_string(),
        x_label: x_label.to_string(),
        panels: vec![Panel {
            y_label: y_label.to_string(),
            series: series.iter().map(|(l, p)| Series::new(*l, p.to_vec())).collect(),
            scatter: marks == Marks::Points,
            ..Panel::default()
        }],
    };
    chart.write(path)
}

// ---------------------------------------------------------------------------------------
// Decimation and reading results back

#[derive(Clone, Copy, Debug)]
struct Bucket {
    n: u32,
    first: (f64, f64),
    last: (f64, f64),
    min: (f64, f64),
    max: (f64, f64),
}

const EMPTY: Bucket = Bucket { n: 0, first: (0.0, 0.0), last: (0.0, 0.0), min: (0.0, 0.0), max: (0.0, 0.0) };

/// Min/max ("M4") decimation of one signal into equal time buckets over `[t0, t1]`: per
/// bucket the first, last, smallest and largest sample are kept, in time order. Non-finite
/// values are skipped. Memory is fixed by the bucket count, not by the number of samples.
#[derive(Clone, Debug)]
pub struct Decimator {
    t0: f64,
    scale: f64,
    buckets: Vec<Bucket>,
}

impl Decimator {
    /// `buckets` time buckets over `[t0, t1]` (samples outside go to the end buckets).
    pub fn new(t0: f64, t1: f64, buckets: usize) -> Self {
        let n = buckets.max(1);
        let span = if t1 > t0 { t1 - t0 } else { 1.0 };
        Decimator { t0, scale: n as f64 / span, buckets: vec![EMPTY; n] }
    }

    /// Add one sample (in increasing time).
    #[inline]
    pub fn push(&mut self, t: f64, v: f64) {
        if !v.is_finite() || !t.is_finite() {
            return;
        }
        let k = (((t - self.t0) * self.scale).floor().max(0.0) as usize).min(self.buckets.len() - 1);
        let b = &mut self.buckets[k];
        if b.n == 0 {
            *b = Bucket { n: 1, first: (t, v), last: (t, v), min: (t, v), max: (t, v) };
            return;
        }
        b.n += 1;
        b.last = (t, v);
        if v < b.min.1 {
            b.min = (t, v);
        }
        if v > b.max.1 {
            b.max = (t, v);
        }
    }

    /// The kept samples, in time order (at most 4 per bucket).
    pub fn points(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(self.buckets.len() * 4);
        for b in self.buckets.iter().filter(|b| b.n > 0) {
            let mut q = [b.first, b.min, b.max, b.last];
            q.sort_by(|a, b| a.0.total_cmp(&b.0));
            for p in q {
                if out.last().is_none_or(|l: &(f64, f64)| l.0 != p.0) {
                    out.push(p);
                }
            }
        }
        out
    }
}

/// Stream `csv` (a `results.csv`: a `time` column first) and decimate the named columns over
/// `[t0, t1]`. Returns, per name, `None` when the file has no such column.
pub fn read_decimated(csv: &Path, names: &[&str], t0: f64, t1: f64, buckets: usize) -> Result<Vec<Option<Vec<(f64, f64)>>>> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(csv)
        .map_err(|e| Error::Data { message: format!("{}: cannot read the results: {e}", csv.display()) })?;
    let headers = rdr
        .headers()
        .map_err(|e| Error::Data { message: format!("{}: cannot read the header: {e}", csv.display()) })?
        .clone();
    if headers.get(0) != Some("time") {
        return Err(Error::Data { message: format!("{}: the first column is not `time`", csv.display()) });
    }
    let idx: Vec<Option<usize>> = names.iter().map(|n| headers.iter().position(|h| h == *n)).collect();
    let mut decs: Vec<Option<Decimator>> = idx.iter().map(|i| i.map(|_| Decimator::new(t0, t1, buckets))).collect();
    let mut rec = csv::ByteRecord::new();
    let mut line = 1u64;
    let num = |field: Option<&[u8]>, line: u64, col: &str| -> Result<f64> {
        let s = field.and_then(|f| std::str::from_utf8(f).ok()).unwrap_or("");
        s.parse::<f64>().map_err(|_| Error::Data {
            message: format!("{}: line {line}: column `{col}`: \"{s}\" is not a number", csv.display()),
        })
    };
    loop {
        match rdr.read_byte_record(&mut rec) {
            Ok(true) => {}
            Ok(false) => break,
            // A run killed mid-write may leave a partial last line: use what is complete.
            Err(e) if matches!(e.kind(), csv::ErrorKind::UnequalLengths { .. }) => break,
            Err(e) => return Err(Error::Data { message: format!("{}: line {}: {e}", csv.display(), line + 1) }),
        }
        line += 1;
        let t = num(rec.get(0), line, "time")?;
        for (k, i) in idx.iter().enumerate() {
            if let (Some(i), Some(d)) = (i, decs[k].as_mut()) {
                d.push(t, num(rec.get(*i), line, names[k])?);
            }
        }
    }
    Ok(decs.iter_mut().map(|d| d.take().map(|d| d.points())).collect())
}

// ---------------------------------------------------------------------------------------
// Figures of a run

/// What [`draw_run`] draws.
#[derive(Clone, Debug)]
pub struct FigureOptions {
    /// PNG beside each SVG.
    pub png: bool,
    pub buckets: usize,
}

impl Default for FigureOptions {
    fn default() -> Self {
        FigureOptions { png: true, buckets: BUCKETS }
    }
}

/// A parameter's value in the scenario (a plain number), else the model's start value.
fn parameter(scenario: &Scenario, instance: &str, model: &str, variable: &str) -> Option<f64> {
    for p in scenario.parameters.iter().rev() {
        if p.target.instance == instance && p.target.variable == variable {
            return match &p.value {
                ParamValue::Real(x, None) => Some(*x),
                ParamValue::Integer(k) => Some(*k as f64),
                ParamValue::Boolean(b) => Some(*b as i32 as f64),
                ParamValue::Text(s) => fescycle::scenario::parse_quantity(s).filter(|q| q.1.is_none()).map(|q| q.0),
                ParamValue::Real(_, Some(_)) => None,
            };
        }
    }
    let info = fescycle::linked::linked_model_info(model)?;
    let v = info.find(variable)?;
    match v.start.as_deref()? {
        "true" => Some(1.0),
        "false" => Some(0.0),
        s => s.parse().ok(),
    }
}

/// Intervals where a 0/1 signal (decimated) is on, merged.
fn on_intervals(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut start: Option<f64> = None;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        match (start, a.1 > 0.5) {
            (None, true) => start = Some(a.0),
            (Some(s), false) => {
                out.push((s, a.0));
                start = None;
            }
            _ => {}
        }
        let _ = b;
    }
    if let (Some(s), Some(l)) = (start, points.last()) {
        out.push((s, l.0));
    }
    out
}

fn scaled(p: &[(f64, f64)], k: f64) -> Vec<(f64, f64)> {
    p.iter().map(|&(t, v)| (t, v * k)).collect()
}

/// Draw the figures of a finished (or interrupted) run from `<out_dir>/results.csv` into
/// `<out_dir>/figures/`, for the samples in `[t0, t1]`; returns the files written.
pub fn draw_run(out_dir: &Path, scenario: &Scenario, t0: f64, t1: f64, opts: &FigureOptions) -> Result<Vec<PathBuf>> {
    let csv = out_dir.join("results.csv");
    let models = scenario.models();
    let first = |id: &str| models.iter().find(|m| m.1 == id).map(|m| m.0.clone());
    let bike = first("fes_bike");
    let ctl = first("fes_controller");
    let muscles: Vec<String> = models.iter().filter(|m| m.1 == "fes_muscle").map(|m| m.0.clone()).collect();

    // The columns any figure could use.
    let mut names: Vec<String> = Vec::new();
    let mut want = |inst: &Option<String>, var: &str| -> Option<usize> {
        let inst = inst.as_ref()?;
        names.push(format!("{inst}.{var}"));
        Some(names.len() - 1)
    };
    let crank = want(&bike, "crank_speed");
    let fly_ref = want(&bike, "flywheel_speed_referred");
    let fly = want(&bike, "flywheel_speed");
    let engaged = want(&bike, "clutch_engaged");
    let engagement = want(&bike, "clutch_engagement");
    let knee = [want(&bike, "right_knee_angle"), want(&bike, "left_knee_angle")];
    let mode = want(&ctl, "reference_mode");
    let cad_ref = want(&ctl, "cadence_reference");
    let cad_ref_sig = want(&ctl, "cadence_reference_signal");
    let cad_err = want(&ctl, "cadence_error");
    let knee_ref = [want(&ctl, "right_knee_reference"), want(&ctl, "left_knee_reference")];
    let track = [want(&ctl, "right_tracking_error"), want(&ctl, "left_tracking_error")];
    let pw = [want(&ctl, "right_pulse_width"), want(&ctl, "left_pulse_width")];
    let command = want(&ctl, "clutch_command");
    let activation = want(&ctl, "clutch_activation_time");
    let per_muscle = |vars: &[&str], names: &mut Vec<String>| -> Vec<Vec<usize>> {
        muscles
            .iter()
            .map(|m| {
                vars.iter()
                    .map(|v| {
                        names.push(format!("{m}.{v}"));
                        names.len() - 1
                    })
                    .collect()
            })
            .collect()
    };
    let torques = per_muscle(&["knee_extension_torque", "hip_flexion_torque"], &mut names);
    let fitness = per_muscle(&["rf_fitness", "vs_fitness"], &mut names);
    let drop = per_muscle(&["force_drop"], &mut names);

    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let data = read_decimated(&csv, &refs, t0, t1, opts.buckets)?;
    let col = |i: Option<usize>| i.and_then(|i| data[i].as_deref()).filter(|p| !p.is_empty());
    let max_of = |i: Option<usize>| col(i).and_then(|p| finite_range(p.iter().map(|q| q.1))).map(|r| r.1);
    let mode = max_of(mode);
    let cadence_mode = mode.is_none_or(|m| m == 2.0);
    let knee_mode = mode == Some(1.0);
    let time = "time (s)";
    let title = |what: &str| format!("{what}: {}", scenario.name);
    let mut charts: Vec<(&str, Chart)> = Vec::new();
    let activation_lines: Vec<f64> = max_of(activation).filter(|a| *a > t0 && *a < t1).into_iter().collect();

    // Crank speed with the reference.
    if let Some(c) = col(crank) {
        let mut series = vec![Series::new("crank speed", scaled(c, RPM))];
        if cadence_mode {
            if let Some(r) = col(cad_ref_sig).or(col(cad_ref)) {
                series.push(Series::reference("reference", scaled(r, RPM)));
            }
        }
        let panel = Panel { y_label: "crank speed (rpm)".into(), series, vlines: activation_lines.clone(), ..Panel::default() };
        charts.push(("cadence", Chart { title: title("Crank speed"), x_label: time.into(), panels: vec![panel] }));
    }
    if cadence_mode {
        if let Some(c) = col(cad_err) {
            let panel = Panel {
                y_label: "cadence error (rpm)".into(),
                series: vec![Series::new("reference - crank speed", scaled(c, RPM))],
                vlines: activation_lines.clone(),
                ..Panel::default()
            };
            charts.push(("cadence_error", Chart { title: title("Cadence error"), x_label: time.into(), panels: vec![panel] }));
        }
    }
    // Knee angles vs reference.
    let mut panels = Vec::new();
    for (leg, k) in ["right", "left"].iter().enumerate() {
        let Some(angle) = col(knee[leg]) else { continue };
        let mut series = vec![Series::new(format!("{k} knee angle"), scaled(angle, DEG))];
        if let Some(r) = col(knee_ref[leg]) {
            series.push(Series::reference("reference", scaled(r, DEG)));
        } else if let (true, Some(e)) = (knee_mode, col(track[leg])) {
            // reference = knee angle - tracking error (the controller's error is knee angle -
            // reference), where both samples share a time.
            let mut j = 0;
            let mut r = Vec::new();
            for &(t, a) in angle {
                while j < e.len() && e[j].0 < t {
                    j += 1;
                }
                if j < e.len() && e[j].0 == t {
                    r.push((t, (a - e[j].1) * DEG));
                }
            }
            series.push(Series::reference("reference", r));
        }
        panels.push(Panel { y_label: format!("{k} knee angle (deg)"), series, ..Panel::default() });
    }
    if !panels.is_empty() {
        charts.push(("knee_angles", Chart { title: title("Knee angles"), x_label: time.into(), panels }));
    }
    // Pulse widths per leg.
    let panels: Vec<Panel> = ["right", "left"]
        .iter()
        .enumerate()
        .filter_map(|(leg, k)| {
            col(pw[leg]).map(|p| Panel {
                y_label: format!("{k} pulse width (µs)"),
                series: vec![Series::new(format!("{k} quadriceps"), p.to_vec())],
                ..Panel::default()
            })
        })
        .collect();
    if !panels.is_empty() {
        charts.push(("pulse_widths", Chart { title: title("Stimulation pulse width"), x_label: time.into(), panels }));
    }
    // Muscle torques.
    let panels: Vec<Panel> = muscles
        .iter()
        .zip(&torques)
        .filter_map(|(m, ix)| {
            let series: Vec<Series> = ["knee extension", "hip flexion"]
                .iter()
                .zip(ix)
                .filter_map(|(l, &i)| col(Some(i)).map(|p| Series::new(*l, p.to_vec())))
                .collect();
            (!series.is_empty()).then(|| Panel { y_label: format!("{m} torque (N·m)"), series, ..Panel::default() })
        })
        .collect();
    if !panels.is_empty() {
        charts.push(("muscle_torques", Chart { title: title("Muscle torques"), x_label: time.into(), panels }));
    }
    // Flywheel speed (referred) vs crank speed, engaged periods shaded; clutch trace.
    let gear = bike.as_ref().and_then(|b| parameter(scenario, b, "fes_bike", "gear_ratio"));
    let flywheel: Option<(Vec<(f64, f64)>, &str)> = match (col(fly_ref), col(fly), gear) {
        (Some(f), _, _) => Some((scaled(f, RPM), "flywheel speed referred to the crank")),
        (None, Some(f), Some(r)) => Some((scaled(f, RPM * r), "flywheel speed x R (referred)")),
        (None, Some(f), None) => Some((scaled(f, RPM), "flywheel speed (not referred)")),
        _ => None,
    };
    let engaged_pts = col(engaged);
    let ever_engaged = engaged_pts.is_some_and(|p| p.iter().any(|q| q.1 > 0.5));
    let turns = flywheel.as_ref().is_some_and(|f| f.0.iter().any(|q| q.1 != 0.0));
    if turns || ever_engaged {
        let bands = engaged_pts.map(on_intervals).unwrap_or_default();
        if let Some((f, label)) = flywheel {
            let mut series = Vec::new();
            if let Some(c) = col(crank) {
                series.push(Series::new("crank speed", scaled(c, RPM)));
            }
            series.push(Series::new(label, f));
            let panel = Panel {
                y_label: "speed (rpm)".into(),
                series,
                bands: bands.clone(),
                band_label: if engaged_pts.is_some() { "clutch engaged".into() } else { String::new() },
                vlines: activation_lines.clone(),
                ..Panel::default()
            };
            charts.push(("flywheel", Chart { title: title("Flywheel and crank speed"), x_label: time.into(), panels: vec![panel] }));
        }
        let mut series = Vec::new();
        if let Some(p) = engaged_pts {
            series.push(Series::new("clutch engaged", p.to_vec()));
        }
        if let Some(p) = col(engagement) {
            series.push(Series::new("engagement (0..1)", p.to_vec()));
        }
        if let Some(p) = col(command) {
            series.push(Series::reference("command", p.to_vec()));
        }
        if !series.is_empty() {
            let panel = Panel {
                y_label: "clutch (0 = free, 1 = engaged)".into(),
                series,
                y_range: Some((-0.1, 1.25)),
                vlines: activation_lines.clone(),
                ..Panel::default()
            };
            charts.push(("clutch", Chart { title: title("Clutch engagement"), x_label: time.into(), panels: vec![panel] }));
        }
    }
    // Fitness per muscle.
    let series: Vec<Series> = muscles
        .iter()
        .zip(&fitness)
        .flat_map(|(m, ix)| {
            ["RF", "VS"].iter().zip(ix).filter_map(move |(l, &i)| col(Some(i)).map(|p| Series::new(format!("{m} {l}"), p.to_vec())))
        })
        .collect();
    if !series.is_empty() {
        let panel = Panel { y_label: "fitness (-)".into(), series, ..Panel::default() };
        charts.push(("fitness", Chart { title: title("Muscle fitness"), x_label: time.into(), panels: vec![panel] }));
    }
    // Force drop per muscle.
    let series: Vec<Series> = muscles
        .iter()
        .zip(&drop)
        .filter_map(|(m, ix)| col(Some(ix[0])).map(|p| Series::new(m.clone(), scaled(p, 100.0))))
        .collect();
    if !series.is_empty() {
        let panel = Panel { y_label: "force drop F(X, Y) (%)".into(), series, ..Panel::default() };
        charts.push(("force_drop", Chart { title: title("Force drop"), x_label: time.into(), panels: vec![panel] }));
    }

    let dir = out_dir.join("figures");
    let mut written = Vec::new();
    for (stem, chart) in &charts {
        let svg = dir.join(format!("{stem}.svg"));
        chart.write(&svg)?;
        written.push(svg);
        if opts.png {
            let png = dir.join(format!("{stem}.png"));
            chart.write(&png)?;
            written.push(png);
        }
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_intervals_merge_runs() {
        let p = [(0.0, 0.0), (1.0, 1.0), (2.0, 1.0), (3.0, 0.0), (4.0, 1.0), (5.0, 1.0)];
        assert_eq!(on_intervals(&p), vec![(1.0, 3.0), (4.0, 5.0)]);
    }

    #[test]
    fn padded_ranges() {
        assert_eq!(padded((0.0, 10.0), 0.1), (-1.0, 11.0));
        assert_eq!(padded((0.0, 0.0), 0.1), (-1.0, 1.0));
        assert_eq!(padded((5.0, 5.0), 0.1), (4.5, 5.5));
    }
}
