//! The crank-referred inertia of the humanoid and bicycle against crank
//! angle, measured through the `fes_bike` FMU as the thesis measured it in Visual Nastran
//! (ch. 5.2, eq. 5.3, Appendix B); `fescycle inertia`.
//!
//! The thesis's procedure: gravity removed, every part at rest, a constant 0.04 N m applied
//! to the crank, "the movement is allowed for one crank angle each time and the resultant
//! crank acceleration (alpha) is recorded", and `I = 0.04 / alpha` (eq. 5.3) for each whole
//! degree 1..360. Here, for each angle, one `fes_bike` instance is reset and initialised with
//!
//! - `gravity = 0`, `passive_model = 0` (no passive joint moments, which the vN4D humanoid did
//!   not have), `flywheel_enabled = false` (Appendix B is the humanoid and bicycle only),
//!   `bearing_friction_coefficient = 0`;
//! - `initial_crank_angle` = the angle, `initial_crank_speed = 0`;
//! - the input `load_torque = -0.04` N m: `load_torque` opposes positive crank speed
//!   (`fes_bike` dynamics: crank torque `... - load_torque`), so -0.04 N m drives the crank
//!   forward with +0.04 N m;
//!
//! then one very short step `h` = 0.1 ms is taken. Starting from rest, the crank angle moves
//! by `alpha h^2 / 2` (to third order in `h`, and the inertia hardly changes over the 1e-6 rad
//! the crank turns), so `alpha = 2 (theta(h) - theta(0)) / h^2` and `I = 0.04 / alpha` — the
//! same measurement as `fmu-bike/tests/inertia.rs`. The FMU's analytic `crank_inertia`
//! output at the start, `I(theta)` of the Lagrangian model, is recorded beside it.
//!
//! Every `fes_bike` parameter other than those the measurement fixes can be changed
//! (`--set body_height=1.65`, `--set "crank_length=0.17"`, `--set "trunk_recline=50 deg"`).
//! A crank position whose geometry the FMU rejects (an unreachable pedal, e.g. x = 0.80 m) is
//! reported with the FMU's own message and skipped.
//!
//! Positions and angles are measured in parallel (rayon): each worker has its own instance of
//! the one loaded FMU.

use fescycle::{Error, Result};
use fmi2_import::{Causality, Fmu, FmuInstance, ModelInfo, Slave, VarInfo, VarType, Variability};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The torque the thesis applied to the crank (N m, eq. 5.3).
pub const TEST_TORQUE: f64 = 0.04;
/// The step over which the crank acceleration is taken (s).
pub const STEP: f64 = 1e-4;

/// The parameters (and the input) the measurement itself sets; `--set` may not change them.
const FIXED: [&str; 9] = [
    "gravity",
    "passive_model",
    "flywheel_enabled",
    "bearing_friction_coefficient",
    "initial_crank_angle",
    "initial_crank_speed",
    "load_torque",
    "crank_x",
    "crank_y",
];

/// A crank position: crank centre `x` m forward of and `y` m above the hip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position {
    pub x: f64,
    pub y: f64,
}

impl Position {
    /// The CSV column name, `x0.70_y0.00` (as in `fmu-bike/tests/data/crank_inertia_x0.70_y0.00.csv`).
    pub fn label(&self) -> String {
        // -0.00 prints as 0.00
        let z = |v: f64| if v.abs() < 5e-10 { 0.0 } else { v };
        format!("x{:.2}_y{:.2}", z(self.x), z(self.y))
    }
}

/// The 20 positions of the thesis's Appendix B: the 25 crank positions of ch. 5.5
/// (x 0.60..0.80 m, y -0.10..0.10 m, steps of 0.05 m) without x = 0.80 m, which the thesis
/// found unreachable with its 0.14 m crank.
pub fn appendix_b() -> Vec<Position> {
    let mut v = Vec::new();
    for i in 0..4 {
        for j in 0..5 {
            v.push(Position { x: 0.60 + 0.05 * i as f64, y: -0.10 + 0.05 * j as f64 });
        }
    }
    v
}

/// Parse one axis of `--grid`: `a:b:d` (a to b inclusive in steps of d) or a single value.
fn parse_axis(text: &str, axis: &str) -> Result<Vec<f64>> {
    let bad = |why: &str| Error::Tool {
        what: "inertia",
        message: format!("--grid: the {axis} range '{text}' {why} (write start:stop:step in m, e.g. 0.60:0.75:0.05, or one value)"),
    };
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let nums: Vec<f64> = parts
        .iter()
        .map(|p| p.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| bad("is not made of numbers"))?;
    match nums.as_slice() {
        [a] => Ok(vec![*a]),
        [a, b, d] => {
            if *d <= 0.0 {
                return Err(bad("has a step that is not > 0"));
            }
            if b < a {
                return Err(bad("ends before it starts"));
            }
            let n = ((b - a) / d + 1e-9).floor() as usize;
            if n > 10_000 {
                return Err(bad("has more than 10000 values"));
            }
            // rounded to 1e-9 m so 0.70 + 2 * 0.05 is 0.80, not 0.7999999999999999
            Ok((0..=n).map(|k| ((a + d * k as f64) * 1e9).round() / 1e9).collect())
        }
        _ => Err(bad("does not have the form start:stop:step")),
    }
}

/// Parse `--grid x0:x1:dx,y0:y1:dy` into positions (x outer, y inner, as Appendix B).
pub fn parse_grid(text: &str) -> Result<Vec<Position>> {
    let Some((xs, ys)) = text.split_once(',') else {
        return Err(Error::Tool {
            what: "inertia",
            message: format!("--grid '{text}': expected x0:x1:dx,y0:y1:dy (e.g. 0.60:0.80:0.05,-0.10:0.10:0.05)"),
        });
    };
    let (xs, ys) = (parse_axis(xs, "x")?, parse_axis(ys, "y")?);
    Ok(xs.iter().flat_map(|&x| ys.iter().map(move |&y| Position { x, y })).collect())
}

/// A value for one `fes_bike` variable, resolved to its value reference.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    Real(u32, f64),
    Integer(u32, i32),
    Boolean(u32, bool),
}

/// Resolve `name=value` (`--set`) against the model: the name must be a settable parameter
/// not fixed by the measurement; the value a number (optionally with a unit the variable
/// accepts: "50 deg"), an integer, or true/false.
fn resolve_set(info: &ModelInfo, text: &str) -> Result<Value> {
    let tool = |message: String| Error::Tool { what: "inertia", message };
    let (name, value) =
        text.split_once('=').ok_or_else(|| tool(format!("--set '{text}': expected name=value (e.g. body_height=1.65)")))?;
    let (name, value) = (name.trim(), value.trim());
    let var: &VarInfo = info.find(name).ok_or_else(|| {
        tool(format!("--set {name}: fes_bike has no parameter '{name}'{}", info.hint(name)))
    })?;
    if FIXED.contains(&name) {
        return Err(tool(format!(
            "--set {name}: the inertia measurement sets {name} itself (gravity 0, passive_model 0, no flywheel, no bearing \
             friction, at rest at each angle, 0.04 N m on the crank); use --crank-x/--crank-y/--grid for the crank position"
        )));
    }
    if var.causality != Causality::Parameter || var.variability == Variability::Constant {
        return Err(tool(format!("--set {name}: '{name}' is not a parameter of fes_bike (it is an {})", var.causality.xml_name())));
    }
    let bad = |why: String| tool(format!("--set {name}={value}: {why}"));
    Ok(match var.ty {
        VarType::Real => {
            let (x, unit) = fescycle::scenario::parse_quantity(value).ok_or_else(|| {
                bad(format!("not a number or \"<number> <unit>\" (accepted units: {})", info.accepted_units(var)))
            })?;
            let x = match unit {
                None => x,
                Some(u) => info.to_declared_unit(var, x, &u).map_err(|e| {
                    bad(format!("unit '{u}' does not fit {name} (its unit is '{}'; accepted: {})", var.unit, e.accepted))
                })?,
            };
            if !x.is_finite() {
                return Err(bad("not a finite number".into()));
            }
            Value::Real(var.vr, x)
        }
        VarType::Integer => Value::Integer(
            var.vr,
            value.parse::<i32>().map_err(|_| bad(format!("{name} is an Integer; '{value}' is not an integer")))?,
        ),
        VarType::Boolean => Value::Boolean(
            var.vr,
            match value.to_ascii_lowercase().as_str() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad(format!("{name} is a Boolean; write true or false, not '{value}'"))),
            },
        ),
        VarType::String => return Err(bad(format!("{name} is a String parameter, which this tool does not set"))),
    })
}

/// What to measure.
#[derive(Clone, Debug)]
pub struct Options {
    /// The directory holding `fes_bike.fmu`.
    pub fmu_dir: PathBuf,
    pub positions: Vec<Position>,
    /// `name=value` settings of other `fes_bike` parameters.
    pub sets: Vec<String>,
    /// Crank angles in degrees (the thesis: 1..360).
    pub angles_deg: Vec<f64>,
}

/// The measurement at one reachable position.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub position: Position,
    /// 0.04 / alpha (kg m^2), one per angle.
    pub measured: Vec<f64>,
    /// The FMU's `crank_inertia` output at the angle (kg m^2).
    pub analytic: Vec<f64>,
}

impl Series {
    /// Largest `|measured - analytic| / analytic` over the angles.
    pub fn worst_self_difference(&self) -> f64 {
        self.measured.iter().zip(&self.analytic).map(|(m, a)| (m - a).abs() / a.abs()).fold(0.0, f64::max)
    }
}

/// The result of [`measure`].
#[derive(Clone, Debug)]
pub struct Table {
    pub angles_deg: Vec<f64>,
    /// Reachable positions, in the order asked.
    pub series: Vec<Series>,
    /// Positions the FMU rejected, with its message.
    pub skipped: Vec<(Position, String)>,
    /// The `--set` settings used.
    pub sets: Vec<String>,
}

/// The variables the measurement uses, resolved once.
struct Vrs {
    fixed_real: Vec<u32>,
    crank_x: u32,
    crank_y: u32,
    angle: u32,
    passive: u32,
    flywheel: u32,
    theta: u32,
    inertia: u32,
}

fn vr_of(info: &ModelInfo, name: &str) -> Result<u32> {
    info.find(name).map(|v| v.vr).ok_or_else(|| Error::Tool {
        what: "inertia",
        message: format!("the FMU ({}) has no variable '{name}': is it fes_bike?", info.model_identifier),
    })
}

impl Vrs {
    fn new(info: &ModelInfo) -> Result<Self> {
        Ok(Vrs {
            // gravity, bearing friction, initial speed, load torque (values in `FIXED_VALUES`)
            fixed_real: vec![
                vr_of(info, "gravity")?,
                vr_of(info, "bearing_friction_coefficient")?,
                vr_of(info, "initial_crank_speed")?,
                vr_of(info, "load_torque")?,
            ],
            crank_x: vr_of(info, "crank_x")?,
            crank_y: vr_of(info, "crank_y")?,
            angle: vr_of(info, "initial_crank_angle")?,
            passive: vr_of(info, "passive_model")?,
            flywheel: vr_of(info, "flywheel_enabled")?,
            theta: vr_of(info, "crank_angle_unwrapped")?,
            inertia: vr_of(info, "crank_inertia")?,
        })
    }
}

/// Values of `Vrs::fixed_real`: no gravity, no bearing friction, at rest, -0.04 N m of load
/// torque (= +0.04 N m driving the crank).
const FIXED_VALUES: [f64; 4] = [0.0, 0.0, 0.0, -TEST_TORQUE];

/// One worker's instance and settings.
struct Rig<'a> {
    inst: FmuInstance,
    vrs: &'a Vrs,
    sets: &'a [Value],
    fresh: bool,
}

impl Rig<'_> {
    /// Initialise at (position, angle); `Err` carries the FMU's error (e.g. unreachable).
    fn init(&mut self, p: Position, angle_deg: f64) -> Result<()> {
        if !self.fresh {
            self.inst.reset()?;
        }
        self.fresh = false;
        for s in self.sets {
            match *s {
                Value::Real(vr, x) => self.inst.set_real(&[vr], &[x])?,
                Value::Integer(vr, k) => self.inst.set_integer(&[vr], &[k])?,
                Value::Boolean(vr, b) => self.inst.set_boolean(&[vr], &[b])?,
            };
        }
        let v = self.vrs;
        self.inst.set_real(&v.fixed_real, &FIXED_VALUES)?;
        self.inst.set_real(&[v.crank_x, v.crank_y, v.angle], &[p.x, p.y, angle_deg.to_radians()])?;
        self.inst.set_integer(&[v.passive], &[0])?;
        self.inst.set_boolean(&[v.flywheel], &[false])?;
        self.inst.setup_experiment(0.0, None)?;
        self.inst.enter_initialization_mode()?;
        self.inst.exit_initialization_mode()?;
        Ok(())
    }

    /// (0.04 / alpha, crank_inertia output) at one angle.
    fn measure(&mut self, p: Position, angle_deg: f64) -> Result<(f64, f64)> {
        self.init(p, angle_deg)?;
        let v = self.vrs;
        let mut out = [0.0; 2];
        self.inst.get_real(&[v.theta, v.inertia], &mut out)?;
        let (th0, analytic) = (out[0], out[1]);
        self.inst.do_step(0.0, STEP)?;
        let mut th = [0.0];
        self.inst.get_real(&[v.theta], &mut th)?;
        let alpha = 2.0 * (th[0] - th0) / (STEP * STEP);
        if !alpha.is_finite() || alpha <= 0.0 {
            return Err(Error::Tool {
                what: "inertia",
                message: format!(
                    "at {} and {angle_deg} deg the crank did not accelerate forward under 0.04 N m (alpha = {alpha} rad/s2)",
                    p.label()
                ),
            });
        }
        Ok((TEST_TORQUE / alpha, analytic))
    }
}

/// The FMU's message for a failed initialisation (its log lines, else the error).
fn fmu_message(e: &Error) -> String {
    match e {
        Error::Fmu(fmi2_import::Error::FmuCall { log, .. }) if !log.0.is_empty() => log.0.join("; "),
        other => other.to_string(),
    }
}

/// Measure the inertia at every position and angle.
pub fn measure(opts: &Options) -> Result<Table> {
    let path = opts.fmu_dir.join("fes_bike.fmu");
    if !path.is_file() {
        return Err(Error::MissingFmu {
            at: Default::default(),
            name: "fes_bike.fmu".into(),
            searched: path.display().to_string(),
        });
    }
    let fmu: Arc<Fmu> = Fmu::open(&path)?;
    let info = fmu.info();
    let vrs = Vrs::new(info)?;
    let sets: Vec<Value> = opts.sets.iter().map(|s| resolve_set(info, s)).collect::<Result<_>>()?;
    let new_rig = || -> Result<Rig<'_>> {
        Ok(Rig { inst: fmu.instantiate("bike")?, vrs: &vrs, sets: &sets, fresh: true })
    };

    // Reachability (and every other parameter check) once per position, at the first angle.
    let first = *opts.angles_deg.first().ok_or_else(|| Error::Tool { what: "inertia", message: "no angles".into() })?;
    let checks: Vec<Result<Option<String>>> = opts
        .positions
        .par_iter()
        .map(|&p| {
            let mut rig = new_rig()?;
            Ok(rig.init(p, first).err().map(|e| fmu_message(&e)))
        })
        .collect();
    let mut reachable = Vec::new();
    let mut skipped = Vec::new();
    for (&p, c) in opts.positions.iter().zip(checks) {
        match c? {
            None => reachable.push(p),
            Some(msg) => skipped.push((p, msg)),
        }
    }
    // If every position fails the same way, the cause is likely a --set value: say so.
    if reachable.is_empty() && !skipped.is_empty() {
        let list: Vec<String> = skipped.iter().map(|(p, m)| format!("{}: {m}", p.label())).collect();
        return Err(Error::Tool {
            what: "inertia",
            message: format!("fes_bike rejected every crank position:\n  {}", list.join("\n  ")),
        });
    }

    // Every (position, angle) in parallel, each worker with its own instance.
    let jobs: Vec<(usize, usize)> =
        (0..reachable.len()).flat_map(|i| (0..opts.angles_deg.len()).map(move |k| (i, k))).collect();
    let results: Vec<Result<(f64, f64)>> = jobs
        .par_iter()
        .map_init(new_rig, |rig, &(i, k)| match rig {
            Ok(rig) => rig.measure(reachable[i], opts.angles_deg[k]),
            Err(e) => Err(Error::Tool { what: "inertia", message: format!("cannot instantiate fes_bike: {e}") }),
        })
        .collect();
    let n = opts.angles_deg.len();
    let mut series: Vec<Series> = reachable
        .iter()
        .map(|&position| Series { position, measured: vec![0.0; n], analytic: vec![0.0; n] })
        .collect();
    for (&(i, k), r) in jobs.iter().zip(results) {
        let (m, a) = r.map_err(|e| match e {
            e @ Error::Tool { .. } => e,
            e => Error::Tool {
                what: "inertia",
                message: format!("{} at {} deg: {}", reachable[i].label(), opts.angles_deg[k], fmu_message(&e)),
            },
        })?;
        series[i].measured[k] = m;
        series[i].analytic[k] = a;
    }
    Ok(Table { angles_deg: opts.angles_deg.clone(), series, skipped, sets: opts.sets.clone() })
}

/// Write the table in the layout of `fmu-bike/tests/data/crank_inertia_x0.70_y0.00.csv` (the
/// thesis's Table B.3 column): `#` comments, then `angle_deg`, one column per position
/// (`x0.70_y0.00`, measured 0.04/alpha), then the FMU's `I(theta)` of each position
/// (`x0.70_y0.00_analytic`).
pub fn write_csv(table: &Table, path: &Path) -> Result<()> {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Crank-referred inertia of the humanoid and bicycle (no flywheel), kg m2, measured through fes_bike by `fescycle inertia`."
    );
    let _ = writeln!(
        s,
        "# Thesis eq. 5.3: gravity 0, at rest, 0.04 N m on the crank, I = 0.04 / crank acceleration (over one {} ms step);",
        STEP * 1e3
    );
    let _ = writeln!(s, "# columns x<forward>_y<up> (crank centre relative to the hip, m); *_analytic: the FMU's crank_inertia output.");
    if !table.sets.is_empty() {
        let _ = writeln!(s, "# fes_bike parameters set: {}", table.sets.join(", "));
    }
    for (p, msg) in &table.skipped {
        let _ = writeln!(s, "# skipped {} (unreachable or rejected): {}", p.label(), msg.replace('\n', " "));
    }
    s.push_str("angle_deg");
    for se in &table.series {
        let _ = write!(s, ",{}", se.position.label());
    }
    for se in &table.series {
        let _ = write!(s, ",{}_analytic", se.position.label());
    }
    s.push('\n');
    for (k, a) in table.angles_deg.iter().enumerate() {
        let _ = write!(s, "{a}");
        for se in &table.series {
            let _ = write!(s, ",{:.6}", se.measured[k]);
        }
        for se in &table.series {
            let _ = write!(s, ",{:.6}", se.analytic[k]);
        }
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| Error::io(path, "write the inertia table", e))
}

/// Read a two-column reference table (angle_deg, inertia) such as the thesis's Table B.3 column
/// in `fmu-bike/tests/data/`.
pub fn read_reference(path: &Path) -> Result<Vec<(f64, f64)>> {
    let data_err = |message: String| Error::Data { message: format!("{}: {message}", path.display()) };
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| data_err(format!("cannot read it: {e}")))?;
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| data_err(e.to_string()))?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        let num = |k: usize| -> Result<f64> {
            let t = rec.get(k).unwrap_or("");
            t.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                data_err(format!("line {line}, column {}: '{t}' is not a finite number", k + 1))
            })
        };
        out.push((num(0)?, num(1)?));
    }
    Ok(out)
}

/// Measured inertia against a reference series.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// Angles compared (those in both).
    pub n: usize,
    /// Pearson correlation of measured and reference.
    pub correlation: f64,
    /// sqrt(mean(((measured - reference) / reference)^2)).
    pub rms_relative_difference: f64,
    /// max |measured - analytic| / analytic of the measured series itself.
    pub max_measured_vs_analytic: f64,
}

/// Compare a series with a reference table, angle by angle (whole degrees).
pub fn compare(table: &Table, series: &Series, reference: &[(f64, f64)]) -> Comparison {
    let mut pairs = Vec::new();
    for (k, a) in table.angles_deg.iter().enumerate() {
        if let Some(r) = reference.iter().find(|r| (r.0 - a).abs() < 1e-9) {
            pairs.push((series.measured[k], r.1));
        }
    }
    let n = pairs.len() as f64;
    let (mx, my) = (pairs.iter().map(|p| p.0).sum::<f64>() / n, pairs.iter().map(|p| p.1).sum::<f64>() / n);
    let cov: f64 = pairs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let vx: f64 = pairs.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let vy: f64 = pairs.iter().map(|(_, y)| (y - my).powi(2)).sum();
    let rms = (pairs.iter().map(|(x, y)| ((x - y) / y).powi(2)).sum::<f64>() / n).sqrt();
    Comparison {
        n: pairs.len(),
        correlation: cov / (vx * vy).sqrt(),
        rms_relative_difference: rms,
        max_measured_vs_analytic: series.worst_self_difference(),
    }
}

/// The thesis's (0.70, 0.00) column (Appendix B, Table B.3):
/// `fmu-bike/tests/data/crank_inertia_x0.70_y0.00.csv`.
pub fn default_reference() -> PathBuf {
    fescycle::paths::workspace_root().join("fmu-bike").join("tests").join("data").join("crank_inertia_x0.70_y0.00.csv")
}

/// What [`run`] does: where to measure, with which settings, and where to write.
#[derive(Clone, Debug)]
pub struct Request {
    pub positions: Vec<Position>,
    /// `name=value` settings of other `fes_bike` parameters.
    pub sets: Vec<String>,
    /// Output directory.
    pub out: PathBuf,
    /// The directory holding `fes_bike.fmu`.
    pub fmu_dir: PathBuf,
    /// Reference table to compare the (0.70, 0.00) column with; `None`: [`default_reference`]
    /// when it exists.
    pub reference: Option<PathBuf>,
}

/// What `fescycle inertia` wrote.
#[derive(Debug)]
pub struct Output {
    pub table: Table,
    pub csv: PathBuf,
    pub summary: PathBuf,
    /// The reference table and the comparison of the (0.70, 0.00) column with it, when both
    /// exist.
    pub reference: Option<Reference>,
}

/// A reference table and how the measurement compares with it.
#[derive(Debug, Clone)]
pub struct Reference {
    pub file: PathBuf,
    /// (angle in degrees, inertia in kg m^2).
    pub table: Vec<(f64, f64)>,
    pub comparison: Comparison,
}

/// Measure, write `<out>/crank_inertia.csv` and `<out>/inertia_summary.json`, and compare
/// the (0.70, 0.00) column with the reference table.
pub fn run(req: &Request) -> Result<Output> {
    let opts = Options {
        fmu_dir: req.fmu_dir.clone(),
        positions: req.positions.clone(),
        sets: req.sets.clone(),
        angles_deg: (1..=360).map(f64::from).collect(),
    };
    let table = measure(&opts)?;
    let out = &req.out;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, "create the output directory", e))?;
    let csv = out.join("crank_inertia.csv");
    write_csv(&table, &csv)?;
    let reference = req.reference.clone().unwrap_or_else(default_reference);
    let reference = std::fs::canonicalize(&reference).unwrap_or(reference);
    let centre = Position { x: 0.70, y: 0.0 };
    let mut compared = None;
    if let Some(se) = table.series.iter().find(|s| s.position.label() == centre.label()) {
        if reference.is_file() || req.reference.is_some() {
            let r = read_reference(&reference)?;
            let c = compare(&table, se, &r);
            compared = Some(Reference { file: reference.clone(), table: r, comparison: c });
        }
    }
    let summary = out.join("inertia_summary.json");
    let json = serde_json::json!({
        "method": "thesis eq. 5.3: gravity 0, passive_model 0, no flywheel, no bearing friction, at rest, load_torque = -0.04 N m, alpha = 2 dtheta / h^2 over one step",
        "step_s": STEP,
        "torque_nm": TEST_TORQUE,
        "sets": table.sets,
        "positions": table.series.iter().map(|s| serde_json::json!({
            "label": s.position.label(), "crank_x": s.position.x, "crank_y": s.position.y,
            "min_kgm2": s.measured.iter().cloned().fold(f64::MAX, f64::min),
            "max_kgm2": s.measured.iter().cloned().fold(f64::MIN, f64::max),
            "max_measured_vs_analytic": s.worst_self_difference(),
        })).collect::<Vec<_>>(),
        "skipped": table.skipped.iter().map(|(p, m)| serde_json::json!({
            "label": p.label(), "crank_x": p.x, "crank_y": p.y, "message": m,
        })).collect::<Vec<_>>(),
        "reference": compared.as_ref().map(|r| serde_json::json!({ "file": r.file.display().to_string(), "comparison": r.comparison })),
        "csv": csv.display().to_string(),
    });
    std::fs::write(&summary, serde_json::to_string_pretty(&json).unwrap_or_default())
        .map_err(|e| Error::io(&summary, "write the summary", e))?;
    Ok(Output { table, csv, summary, reference: compared })
}

