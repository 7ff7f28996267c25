//! Fitting the force-drop indicator to a user's own isometric data (thesis ch. 2.8,
//! eq. 2.6, Tables 2.5 and 2.6).
//!
//! The thesis's protocol (ch. 2.8.1): one 3 s stimulus every 10 s at 30 Hz, 40 mA, pulse
//! widths 200-400 us, peak isometric force recorded per stimulus. Ch. 2.8.2 normalises each
//! pulse width's series as `(F - F_max) / F_max` (`F_max` the largest force of that pulse
//! width), so the result is the relative force drop in [-1, 0], and fits the cubic surface
//!
//! `F(X, Y) = p00 + p10 X + p01 Y + p20 X^2 + p11 X Y + p02 Y^2 + p30 X^3 + p21 X^2 Y + p12 X Y^2`
//!
//! (eq. 2.6) in stimulus number X and pulse width Y (us) by linear least squares. This module
//! does the same with `faer` (Householder QR of the column-scaled design matrix) and reports
//! the statistics of Table 2.6 with the definitions of MATLAB's Curve Fitting Toolbox, which
//! the thesis used: SSE = sum of squared residuals; R^2 = 1 - SSE/SST; adjusted
//! R^2 = 1 - (1 - R^2)(n - 1)/(n - p); RMSE = sqrt(SSE/(n - p)) (the standard error of the
//! fit: Table 2.6's 0.06512 = sqrt(1.552 / 366) for n = 375 = 75 stimuli x 5 pulse widths).
//! Each coefficient's 95 % confidence interval is `c +- t(0.975, n - p) * se(c)`, with
//! `se` from `(X^T X)^-1 * SSE/(n - p)`.

use faer::prelude::*;
use faer::Mat;
use statrs::distribution::{ContinuousCDF, StudentsT};
use std::fmt;
use std::path::{Path, PathBuf};

/// Names of the nine coefficients in eq. 2.6 order (the `fes_muscle` parameters `fd_<name>`).
pub const TERMS: [&str; 9] = ["p00", "p10", "p01", "p20", "p11", "p02", "p30", "p21", "p12"];
/// Exponents (of X, of Y) of each term.
const POWERS: [(i32, i32); 9] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2), (3, 0), (2, 1), (1, 2)];

/// One row of isometric test data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// Stimulus number (1, 2, ...).
    pub stimulus: f64,
    /// Pulse width (us).
    pub pulse_width: f64,
    /// Peak force of that stimulus (N).
    pub force: f64,
}

/// What went wrong, with the file, row and column where that applies.
#[derive(Debug, Clone, PartialEq)]
pub enum FitError {
    Io { file: PathBuf, message: String },
    MissingColumn { file: PathBuf, column: &'static str, found: Vec<String> },
    BadCell { file: PathBuf, row: usize, column: String, text: String },
    TooFewRows { file: PathBuf, rows: usize },
    SinglePulseWidth { file: PathBuf, pulse_width: f64 },
    NonPositiveMaximum { file: PathBuf, pulse_width: f64 },
    RankDeficient { file: PathBuf },
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitError::Io { file, message } => write!(f, "{}: {message}", file.display()),
            FitError::MissingColumn { file, column, found } => write!(
                f,
                "{}: no column '{column}' (the header has: {}); expected columns stimulus, pulse_width_us, peak_force_n",
                file.display(),
                found.join(", ")
            ),
            FitError::BadCell { file, row, column, text } => write!(
                f,
                "{}: row {row}, column '{column}': '{text}' is not a finite number",
                file.display()
            ),
            FitError::TooFewRows { file, rows } => write!(
                f,
                "{}: {rows} data rows, but eq. 2.6 has 9 coefficients: at least 10 rows are needed",
                file.display()
            ),
            FitError::SinglePulseWidth { file, pulse_width } => write!(
                f,
                "{}: every row has pulse width {pulse_width} us; the pulse-width terms of eq. 2.6 need at least 3 different pulse widths",
                file.display()
            ),
            FitError::NonPositiveMaximum { file, pulse_width } => write!(
                f,
                "{}: the largest force at pulse width {pulse_width} us is not positive, so it cannot be normalised",
                file.display()
            ),
            FitError::RankDeficient { file } => write!(
                f,
                "{}: the data do not determine all 9 coefficients (too few distinct stimulus numbers or pulse widths)",
                file.display()
            ),
        }
    }
}

impl std::error::Error for FitError {}

/// Accepted header names (case-insensitive) of each column.
const COLUMNS: [(&str, &[&str]); 3] = [
    ("stimulus", &["stimulus", "stimulus_number", "stimulus_count", "x"]),
    ("pulse_width_us", &["pulse_width_us", "pulse_width", "pw", "y"]),
    ("peak_force_n", &["peak_force_n", "peak_force", "force", "force_n"]),
];

/// Read a CSV of isometric data (header row with the three columns, any order; other
/// columns ignored; `#` lines are comments).
pub fn read_csv(path: &Path) -> Result<Vec<Observation>, FitError> {
    let file = path.to_path_buf();
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| FitError::Io { file: file.clone(), message: e.to_string() })?;
    let headers: Vec<String> = reader
        .headers()
        .map_err(|e| FitError::Io { file: file.clone(), message: e.to_string() })?
        .iter()
        .map(|h| h.to_string())
        .collect();
    let mut index = [0usize; 3];
    for (k, (name, aliases)) in COLUMNS.iter().enumerate() {
        index[k] = headers
            .iter()
            .position(|h| aliases.iter().any(|a| h.eq_ignore_ascii_case(a)))
            .ok_or_else(|| FitError::MissingColumn { file: file.clone(), column: name, found: headers.clone() })?;
    }
    let mut rows = Vec::new();
    for (i, rec) in reader.records().enumerate() {
        // row numbers as a person counts them in the file: header is row 1
        let row = rec.as_ref().ok().and_then(|r| r.position()).map(|p| p.line() as usize).unwrap_or(i + 2);
        let rec = rec.map_err(|e| FitError::Io { file: file.clone(), message: e.to_string() })?;
        let mut v = [0.0; 3];
        for k in 0..3 {
            let text = rec.get(index[k]).unwrap_or("");
            v[k] = text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| FitError::BadCell {
                file: file.clone(),
                row,
                column: headers[index[k]].clone(),
                text: text.to_string(),
            })?;
        }
        rows.push(Observation { stimulus: v[0], pulse_width: v[1], force: v[2] });
    }
    Ok(rows)
}

/// A normalised point: stimulus number X, pulse width Y, relative force drop F.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub f: f64,
}

/// Normalise each pulse width's series as ch. 2.8.2 does: `(F - F_max) / F_max`.
pub fn normalise(file: &Path, data: &[Observation]) -> Result<Vec<Point>, FitError> {
    let mut widths: Vec<f64> = data.iter().map(|o| o.pulse_width).collect();
    widths.sort_by(|a, b| a.total_cmp(b));
    widths.dedup();
    let mut out = Vec::with_capacity(data.len());
    for &w in &widths {
        let max = data.iter().filter(|o| o.pulse_width == w).map(|o| o.force).fold(f64::NEG_INFINITY, f64::max);
        if max.is_nan() || max <= 0.0 {
            return Err(FitError::NonPositiveMaximum { file: file.to_path_buf(), pulse_width: w });
        }
        out.extend(
            data.iter().filter(|o| o.pulse_width == w).map(|o| Point { x: o.stimulus, y: w, f: (o.force - max) / max }),
        );
    }
    Ok(out)
}

/// The fitted indicator and its statistics (Tables 2.5 and 2.6).
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// Coefficients in [`TERMS`] order.
    pub coefficients: [f64; 9],
    /// Standard errors of the coefficients.
    pub std_errors: [f64; 9],
    /// 95 % confidence intervals (lower, upper).
    pub ci95: [(f64, f64); 9],
    pub sse: f64,
    pub r_squared: f64,
    pub adjusted_r_squared: f64,
    pub rmse: f64,
    /// Number of points and degrees of freedom of the error (n - 9).
    pub n: usize,
    pub dfe: usize,
    /// Range of the data: (X min, X max, Y min, Y max).
    pub range: (f64, f64, f64, f64),
}

impl Fit {
    /// Evaluate eq. 2.6.
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        evaluate(&self.coefficients, x, y)
    }
}

/// Eq. 2.6 for given coefficients.
pub fn evaluate(p: &[f64; 9], x: f64, y: f64) -> f64 {
    POWERS.iter().zip(p).map(|(&(a, b), c)| c * x.powi(a) * y.powi(b)).sum()
}

/// Least-squares fit of eq. 2.6 to normalised points.
pub fn fit(file: &Path, points: &[Point]) -> Result<Fit, FitError> {
    let n = points.len();
    let p = TERMS.len();
    if n <= p {
        return Err(FitError::TooFewRows { file: file.to_path_buf(), rows: n });
    }
    let first_y = points[0].y;
    if points.iter().all(|q| q.y == first_y) {
        return Err(FitError::SinglePulseWidth { file: file.to_path_buf(), pulse_width: first_y });
    }
    // Scale X and Y to [-1, 1] so the cubic columns are of similar size (X^3 ~ 4e5 and
    // X Y^2 ~ 1e7 unscaled); coefficients are unscaled afterwards.
    let sx = points.iter().map(|q| q.x.abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let sy = points.iter().map(|q| q.y.abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let a = Mat::from_fn(n, p, |i, j| {
        let (ea, eb) = POWERS[j];
        (points[i].x / sx).powi(ea) * (points[i].y / sy).powi(eb)
    });
    let b = Mat::from_fn(n, 1, |i, _| points[i].f);
    let qr = a.qr();
    let r = qr.thin_R();
    // Rank check on R's diagonal relative to its largest entry.
    let dmax = (0..p).map(|k| r[(k, k)].abs()).fold(0.0, f64::max);
    if (0..p).any(|k| r[(k, k)].abs() <= 1e-10 * dmax) {
        return Err(FitError::RankDeficient { file: file.to_path_buf() });
    }
    let coef_scaled = qr.solve_lstsq(&b);
    let mut sse = 0.0;
    for i in 0..n {
        let pred: f64 = (0..p).map(|j| a[(i, j)] * coef_scaled[(j, 0)]).sum();
        sse += (points[i].f - pred).powi(2);
    }
    let mean = points.iter().map(|q| q.f).sum::<f64>() / n as f64;
    let sst: f64 = points.iter().map(|q| (q.f - mean).powi(2)).sum();
    let dfe = n - p;
    let sigma2 = sse / dfe as f64;
    // (A^T A)^-1 = R^-1 R^-T: invert the 9x9 upper-triangular R by back substitution.
    let mut rinv = [[0.0f64; 9]; 9];
    #[allow(clippy::needless_range_loop)] // triangular back substitution reads best with indices
    for col in 0..p {
        for row in (0..=col).rev() {
            let mut s = if row == col { 1.0 } else { 0.0 };
            for k in row + 1..=col {
                s -= r[(row, k)] * rinv[k][col];
            }
            rinv[row][col] = s / r[(row, row)];
        }
    }
    let t = StudentsT::new(0.0, 1.0, dfe as f64).map(|d| d.inverse_cdf(0.975)).unwrap_or(f64::NAN);
    let mut coefficients = [0.0; 9];
    let mut std_errors = [0.0; 9];
    let mut ci95 = [(0.0, 0.0); 9];
    for j in 0..p {
        let (ea, eb) = POWERS[j];
        let scale = sx.powi(ea) * sy.powi(eb);
        let var_scaled: f64 = (j..p).map(|k| rinv[j][k] * rinv[j][k]).sum::<f64>() * sigma2;
        coefficients[j] = coef_scaled[(j, 0)] / scale;
        std_errors[j] = var_scaled.sqrt() / scale;
        ci95[j] = (coefficients[j] - t * std_errors[j], coefficients[j] + t * std_errors[j]);
    }
    let r_squared = if sst > 0.0 { 1.0 - sse / sst } else { f64::NAN };
    let range = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |r, q| {
        (r.0.min(q.x), r.1.max(q.x), r.2.min(q.y), r.3.max(q.y))
    });
    Ok(Fit {
        coefficients,
        std_errors,
        ci95,
        sse,
        r_squared,
        adjusted_r_squared: 1.0 - (1.0 - r_squared) * (n - 1) as f64 / dfe as f64,
        rmse: sigma2.sqrt(),
        n,
        dfe,
        range,
    })
}

/// Read, normalise and fit a data file.
pub fn fit_file(path: &Path) -> Result<Fit, FitError> {
    let data = read_csv(path)?;
    if data.len() <= TERMS.len() {
        return Err(FitError::TooFewRows { file: path.to_path_buf(), rows: data.len() });
    }
    let points = normalise(path, &data)?;
    fit(path, &points)
}

/// The fitted coefficients as `fes_muscle` parameters (`fd_p00 = ...`), a TOML table a
/// scenario can load into a muscle instance.
pub fn parameter_file(fit: &Fit, source: &Path) -> String {
    let mut s = format!(
        "# Force-drop indicator (thesis eq. 2.6) fitted to {} by `fescycle fit force-drop`:\n\
         # n = {}, SSE = {:.6}, R^2 = {:.4}, adjusted R^2 = {:.4}, RMSE = {:.5}; data range X {}..{}, Y {}..{} us\n",
        source.display(),
        fit.n,
        fit.sse,
        fit.r_squared,
        fit.adjusted_r_squared,
        fit.rmse,
        fit.range.0,
        fit.range.1,
        fit.range.2,
        fit.range.3
    );
    for (name, c) in TERMS.iter().zip(fit.coefficients) {
        s.push_str(&format!("fd_{name} = {c:e}\n"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_2_5_is_the_muscle_fmus_default() {
        let d = fmu_muscle::force_drop::ForceDropCoefficients::default();
        assert_eq!(TABLE_2_5, [d.p00, d.p10, d.p01, d.p20, d.p11, d.p02, d.p30, d.p21, d.p12]);
    }

    fn synthetic(sigma: f64, seed: u64) -> Vec<Point> {
        let e = normal_noise(375, seed);
        let mut pts = Vec::new();
        let mut k = 0;
        for y in [200.0, 250.0, 300.0, 350.0, 400.0] {
            for x in 1..=75 {
                let x = x as f64;
                pts.push(Point { x, y, f: evaluate(&TABLE_2_5, x, y) + sigma * e[k] });
                k += 1;
            }
        }
        pts
    }

    #[test]
    fn recovers_table_2_5_from_synthetic_data_with_statistics() {
        let f = Path::new("synthetic.csv");
        let sigma = 0.0651;
        let pts = synthetic(sigma, 7);
        let fit = fit(f, &pts).unwrap();
        for j in 0..9 {
            let (lo, hi) = fit.ci95[j];
            assert!(lo <= TABLE_2_5[j] && TABLE_2_5[j] <= hi, "{}: {} not in [{lo}, {hi}]", TERMS[j], TABLE_2_5[j]);
        }
        // Statistics recomputed independently from the residuals.
        let sse: f64 = pts.iter().map(|q| (q.f - fit.eval(q.x, q.y)).powi(2)).sum();
        let mean = pts.iter().map(|q| q.f).sum::<f64>() / pts.len() as f64;
        let sst: f64 = pts.iter().map(|q| (q.f - mean).powi(2)).sum();
        assert!((fit.sse - sse).abs() < 1e-9 * sse);
        assert!((fit.r_squared - (1.0 - sse / sst)).abs() < 1e-12);
        assert!((fit.rmse - (sse / 366.0).sqrt()).abs() < 1e-12);
        assert!((fit.adjusted_r_squared - (1.0 - (1.0 - fit.r_squared) * 374.0 / 366.0)).abs() < 1e-12);
        // The noise level is recovered.
        assert!((fit.rmse - sigma).abs() < 0.1 * sigma, "rmse {}", fit.rmse);
    }

    #[test]
    fn exact_data_gives_exact_coefficients() {
        let pts = synthetic(0.0, 1);
        let fit = fit(Path::new("exact.csv"), &pts).unwrap();
        for j in 0..9 {
            assert!((fit.coefficients[j] - TABLE_2_5[j]).abs() <= 1e-9 * TABLE_2_5[j].abs().max(1e-6), "{}", TERMS[j]);
        }
        assert!(fit.sse < 1e-20);
    }

    #[test]
    fn normalisation_is_relative_to_each_pulse_widths_maximum() {
        let data = [
            Observation { stimulus: 1.0, pulse_width: 200.0, force: 50.0 },
            Observation { stimulus: 2.0, pulse_width: 200.0, force: 40.0 },
            Observation { stimulus: 1.0, pulse_width: 300.0, force: 80.0 },
            Observation { stimulus: 2.0, pulse_width: 300.0, force: 100.0 },
        ];
        let p = normalise(Path::new("d.csv"), &data).unwrap();
        let fs: Vec<f64> = p.iter().map(|q| q.f).collect();
        assert_eq!(fs, vec![0.0, -0.2, -0.2, 0.0]);
    }

    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fd-fit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn bad_files_give_errors_naming_file_row_and_column() {
        let few = write("few.csv", "stimulus,pulse_width_us,peak_force_n\n1,200,50\n2,200,49\n3,300,60\n");
        let e = fit_file(&few).unwrap_err().to_string();
        assert!(e.contains("few.csv") && e.contains("3 data rows") && e.contains("9 coefficients"), "{e}");

        let mut one = String::from("stimulus,pulse_width_us,peak_force_n\n");
        for k in 1..=20 {
            one.push_str(&format!("{k},250,{}\n", 60.0 - k as f64));
        }
        let e = fit_file(&write("one.csv", &one)).unwrap_err().to_string();
        assert!(e.contains("one.csv") && e.contains("250"), "{e}");

        let nan = write("nan.csv", "stimulus,pulse_width_us,peak_force_n\n1,200,50\n2,200,NaN\n");
        let e = fit_file(&nan).unwrap_err().to_string();
        assert!(e.contains("nan.csv") && e.contains("row 3") && e.contains("peak_force_n") && e.contains("NaN"), "{e}");

        let text = write("text.csv", "stimulus,pulse_width_us,peak_force_n\n1,abc,50\n");
        let e = fit_file(&text).unwrap_err().to_string();
        assert!(e.contains("row 2") && e.contains("pulse_width_us") && e.contains("abc"), "{e}");

        let missing = write("missing.csv", "stimulus,peak_force_n\n1,50\n");
        let e = fit_file(&missing).unwrap_err().to_string();
        assert!(e.contains("missing.csv") && e.contains("pulse_width_us"), "{e}");
    }

    #[test]
    fn parameter_file_lists_fd_coefficients() {
        let fit = fit(Path::new("x.csv"), &synthetic(0.01, 3)).unwrap();
        let text = parameter_file(&fit, Path::new("x.csv"));
        for t in TERMS {
            assert!(text.contains(&format!("fd_{t} = ")), "{text}");
        }
    }
}

// ----- example data -----

/// Pulse widths of the thesis's protocol (us) and stimuli per pulse width (ch. 2.8.1).
pub const EXAMPLE_PULSE_WIDTHS: [f64; 5] = [200.0, 250.0, 300.0, 350.0, 400.0];
pub const EXAMPLE_STIMULI: u32 = 75;
/// Seed and relative noise of the shipped `orchestrator/data/isometric_example.csv`.
pub const EXAMPLE_SEED: u64 = 2008;
pub const EXAMPLE_NOISE: f64 = 0.04;

/// Deterministic standard-normal numbers: SplitMix64 and Box-Muller (no RNG crate, so the
/// example file is reproducible bit for bit).
pub fn normal_noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let (u1, u2) = (next().max(1e-300), next());
            (-2.0 * libm::log(u1)).sqrt() * libm::cos(2.0 * std::f64::consts::PI * u2)
        })
        .collect()
}

/// Synthetic isometric test data in the thesis's protocol: 75 stimuli at each of 200, 250,
/// 300, 350, 400 us; the peak force of stimulus X at pulse width Y is
/// `F = F0(Y) (1 + F26(X, Y) + sigma e)` with `F26` eq. 2.6 with the coefficients `p`
/// (Table 2.5 for the shipped example), `F0(Y) = 0.25 N/us * Y` (50 N at 200 us, 100 N at 400
/// us: any positive scale, the normalisation removes it), and `e` standard-normal numbers of
/// [`normal_noise`]`(375, seed)` in row order, forces rounded to 0.01 N.
/// Normalising each series by its observed largest force (ch. 2.8.2) shifts it slightly
/// (eq. 2.6 is about -0.06 at the first stimulus and the noise moves the maximum), so a fit
/// of such data recovers Table 2.5 only approximately, as for real data.
pub fn example_data(p: &[f64; 9], sigma: f64, seed: u64) -> Vec<Observation> {
    let e = normal_noise(EXAMPLE_PULSE_WIDTHS.len() * EXAMPLE_STIMULI as usize, seed);
    let mut out = Vec::with_capacity(e.len());
    let mut k = 0;
    for &y in &EXAMPLE_PULSE_WIDTHS {
        for x in 1..=EXAMPLE_STIMULI {
            let x = x as f64;
            let f = 0.25 * y * (1.0 + evaluate(p, x, y) + sigma * e[k]);
            out.push(Observation { stimulus: x, pulse_width: y, force: (f * 100.0).round() / 100.0 });
            k += 1;
        }
    }
    out
}

/// Table 2.5 of the thesis, in [`TERMS`] order.
pub const TABLE_2_5: [f64; 9] =
    [0.01435, -0.02739, -0.0004771, 0.0004631, 2.976e-6, 1.176e-6, -3.052e-6, -2.456e-8, 1.291e-8];

/// The text of `orchestrator/data/isometric_example.csv` (a test checks that the shipped
/// file is exactly this).
pub fn example_csv() -> String {
    let mut s = format!(
        "# Example isometric test data for `fescycle fit force-drop` (synthetic, not measured).\n\
         # Protocol of thesis ch. 2.8.1: 75 stimuli (3 s on / 7 s off, 30 Hz, 40 mA) at each pulse width 200..400 us.\n\
         # Generated by orchestrator::force_drop_fit::example_data(TABLE_2_5, sigma = {EXAMPLE_NOISE}, seed = {EXAMPLE_SEED}):\n\
         # peak force = 0.25 N/us * pulse width * (1 + eq. 2.6 with Table 2.5 + {EXAMPLE_NOISE} * N(0,1) noise), rounded to 0.01 N;\n\
         # the noise is SplitMix64 + Box-Muller, so the file is reproducible (force_drop_fit::example_csv()).\n\
         stimulus,pulse_width_us,peak_force_n\n"
    );
    for o in example_data(&TABLE_2_5, EXAMPLE_NOISE, EXAMPLE_SEED) {
        s.push_str(&format!("{},{},{:.2}\n", o.stimulus, o.pulse_width, o.force));
    }
    s
}

// ----- report -----

/// The fit in Table 2.6's layout (MATLAB's: coefficients with 95 % confidence bounds, then
/// the goodness of fit).
pub fn report(fit: &Fit, source: &Path) -> String {
    let mut s = format!(
        "Force-drop indicator fitted to {} (thesis eq. 2.6, ch. 2.8.2)\n\
         Linear model Poly32:\n  f(x,y) = p00 + p10*x + p01*y + p20*x^2 + p11*x*y + p02*y^2 + p30*x^3 + p21*x^2*y + p12*x*y^2\n  \
         x: stimulus number ({} .. {}), y: pulse width ({} .. {} us), f: (F - F_max) / F_max\n\
         Coefficients (with 95% confidence bounds):\n",
        source.display(),
        fit.range.0,
        fit.range.1,
        fit.range.2,
        fit.range.3
    );
    for (j, t) in TERMS.iter().enumerate() {
        s.push_str(&format!("  {t} = {:>11.4e}  ({:.4e}, {:.4e})\n", fit.coefficients[j], fit.ci95[j].0, fit.ci95[j].1));
    }
    s.push_str(&format!(
        "Goodness of fit ({} points, {} degrees of freedom):\n  SSE: {:.4}\n  R-square: {:.4}\n  Adjusted R-square: {:.4}\n  RMSE: {:.5}\n",
        fit.n, fit.dfe, fit.sse, fit.r_squared, fit.adjusted_r_squared, fit.rmse
    ));
    s
}

/// The fit as JSON (`force_drop_fit.json`).
pub fn to_json(fit: &Fit, source: &Path) -> serde_json::Value {
    serde_json::json!({
        "source": source.display().to_string(),
        "model": "eq. 2.6: f(X,Y) = p00 + p10 X + p01 Y + p20 X^2 + p11 X Y + p02 Y^2 + p30 X^3 + p21 X^2 Y + p12 X Y^2",
        "normalisation": "(F - F_max) / F_max per pulse width (ch. 2.8.2)",
        "coefficients": TERMS.iter().enumerate().map(|(j, t)| serde_json::json!({
            "name": t,
            "parameter": format!("fd_{t}"),
            "value": fit.coefficients[j],
            "std_error": fit.std_errors[j],
            "ci95": [fit.ci95[j].0, fit.ci95[j].1],
        })).collect::<Vec<_>>(),
        "sse": fit.sse,
        "r_squared": fit.r_squared,
        "adjusted_r_squared": fit.adjusted_r_squared,
        "rmse": fit.rmse,
        "n": fit.n,
        "dfe": fit.dfe,
        "range": { "stimulus": [fit.range.0, fit.range.1], "pulse_width_us": [fit.range.2, fit.range.3] },
    })
}

/// What [`run_force_drop`] wrote.
#[derive(Debug)]
pub struct FitOutput {
    pub fit: Fit,
    /// The normalised data points the fit used (for a figure).
    pub points: Vec<Point>,
    /// The fit as text (coefficients with intervals, statistics).
    pub report: String,
    pub json: PathBuf,
    pub params: PathBuf,
}

/// Fit a data file and write `<out>/force_drop_fit.json` and `<out>/force_drop_params.toml`.
pub fn run_force_drop(data: &Path, out: &Path) -> fescycle::Result<FitOutput> {
    use fescycle::Error;
    let data_err = |e: FitError| Error::Data { message: e.to_string() };
    let fit = fit_file(data).map_err(data_err)?;
    let points = read_csv(data).and_then(|d| normalise(data, &d)).map_err(data_err)?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, "create the output directory", e))?;
    let report = report(&fit, data);
    let json = out.join("force_drop_fit.json");
    let text = serde_json::to_string_pretty(&to_json(&fit, data)).unwrap_or_default();
    std::fs::write(&json, text).map_err(|e| Error::io(&json, "write the fit", e))?;
    let params = out.join("force_drop_params.toml");
    std::fs::write(&params, parameter_file(&fit, data)).map_err(|e| Error::io(&params, "write the parameter file", e))?;
    Ok(FitOutput { fit, points, report, json, params })
}
