//! Reference knee trajectories (thesis ch. 3.2): the thesis turned the crank with a motor at
//! 35 rpm and recorded both knee angles with goniometers; the chapter 3 controllers track
//! them. `fescycle reference` does the same with `fes_bike` in drive mode (`drive_mode = 1`,
//! `drive_cadence`), through the FMU and the ordinary master, for one revolution, and writes
//! the knee angles against the crank angle at every whole degree:
//!
//! `time` (s), `crank_angle` (rad), `crank_angle_deg`, `right_knee_angle`, `left_knee_angle`
//! (rad), `right_knee_angle_deg`, `left_knee_angle_deg`
//!
//! The references are functions of time, as the thesis's recordings were: `time` is when the
//! motor-driven crank passes each angle, counted from `--start-angle-deg` (the scenario's
//! initial crank angle), rows in time order over one period 60 / cadence. (Indexed by the
//! crank angle instead, a reference would equal the knee angle of the one-degree-of-freedom
//! chain at every instant and the tracking error would be zero by construction.) A scenario
//! feeds them to `fes_controller` with an input table indexed by time with `period` = one
//! revolution, as the shipped chapter 3 scenarios do
//! (`orchestrator/scenarios/knee_reference_35rpm.csv`; a test checks that file against a
//! fresh recording). Any `fes_bike` parameter (body, seat geometry) can be set, so a
//! researcher records the references of their own set-up.

use fescycle::TomlFile;
use fescycle::observe::{Column, Observer};
use fescycle::scenario::Scenario;
use fescycle::system::{BuildOptions, RunControl, System};
use fescycle::{Error, Result};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

/// Knee angles (rad) at crank angles 0, 1, ..., 359 deg.
#[derive(Clone, Debug, PartialEq)]
pub struct KneeReference {
    pub right: Vec<f64>,
    pub left: Vec<f64>,
}

/// Samples of the drive run: (unwrapped crank angle, right knee, left knee).
#[derive(Default)]
struct Recorder {
    rows: Vec<[f64; 3]>,
}

impl Observer for Recorder {
    fn start(&mut self, columns: &[Column]) -> Result<()> {
        let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
        if names != ["bike.crank_angle_unwrapped", "bike.right_knee_angle", "bike.left_knee_angle"] {
            return Err(Error::Tool { what: "reference", message: format!("unexpected columns {names:?}") });
        }
        Ok(())
    }
    fn sample(&mut self, _t: f64, v: &[f64]) -> Result<()> {
        self.rows.push([v[0], v[1], v[2]]);
        Ok(())
    }
}

/// The scenario that drives the bike for a little more than one revolution from 0 deg.
fn drive_scenario(cadence_rpm: f64, set: &[String]) -> Result<Scenario> {
    if !(cadence_rpm.is_finite() && cadence_rpm > 0.0 && cadence_rpm <= 200.0) {
        return Err(Error::Tool {
            what: "reference",
            message: format!("--cadence-rpm {cadence_rpm} must be in (0, 200] rpm"),
        });
    }
    let step = 0.001;
    let period = 60.0 / cadence_rpm;
    let stop = ((period * 1.02) / step).ceil() * step;
    let mut params = String::new();
    for s in set {
        let (k, v) = s.split_once('=').ok_or_else(|| Error::Tool {
            what: "reference",
            message: format!("--set '{s}' is not NAME=VALUE"),
        })?;
        let v = v.trim();
        let value = if v.parse::<f64>().is_ok() || v == "true" || v == "false" { v.to_string() } else { format!("{v:?}") };
        let _ = writeln!(params, "{} = {value}", k.trim());
    }
    let text = format!(
        r#"name = "reference knee trajectories at {cadence_rpm} rpm (drive mode)"
[simulation]
stop_time = {stop}
step = {step}
[instances]
bike = "fes_bike.fmu"
[parameters.bike]
{params}drive_mode = 1
drive_cadence = "{cadence_rpm} rpm"
initial_crank_angle = 0.0
flywheel_enabled = false
[record]
variables = ["bike.crank_angle_unwrapped", "bike.right_knee_angle", "bike.left_knee_angle"]
"#
    );
    Scenario::from_str(&text, Path::new("<fescycle reference>"))
}

/// Record the knee angles of one revolution at `cadence_rpm`, through the FMU (or linked).
pub fn record(cadence_rpm: f64, set: &[String], build: &BuildOptions) -> Result<KneeReference> {
    let scenario = drive_scenario(cadence_rpm, set)?;
    let mut system = System::build(&scenario, &BuildOptions { metrics: false, ..build.clone() })?;
    system.initialize()?;
    let mut rec = Recorder::default();
    system.run(&mut [&mut rec], RunControl::default())?;
    resample(&rec.rows)
}

/// Linear interpolation of the samples (increasing crank angle) at every whole degree.
fn resample(rows: &[[f64; 3]]) -> Result<KneeReference> {
    let mut right = Vec::with_capacity(360);
    let mut left = Vec::with_capacity(360);
    let mut j = 0;
    for deg in 0..360 {
        let a = (deg as f64).to_radians();
        while j + 1 < rows.len() && rows[j + 1][0] < a {
            j += 1;
        }
        if j + 1 >= rows.len() || rows[j][0] > a {
            return Err(Error::Tool { what: "reference", message: format!("the drive did not cover {deg} deg") });
        }
        let (r0, r1) = (rows[j], rows[j + 1]);
        let w = (a - r0[0]) / (r1[0] - r0[0]);
        right.push(r0[1] + w * (r1[1] - r0[1]));
        left.push(r0[2] + w * (r1[2] - r0[2]));
    }
    Ok(KneeReference { right, left })
}

/// The CSV text (header + 360 rows in time order, time 0 at `start_deg`).
pub fn to_csv(r: &KneeReference, cadence_rpm: f64, start_deg: f64) -> String {
    let period = 60.0 / cadence_rpm;
    let mut s = format!(
        "# Reference knee trajectories (thesis ch. 3.2): fes_bike driven at {cadence_rpm} rpm from {start_deg} deg at time 0, \
         period {period} s, written by `fescycle reference`\n\
         time,crank_angle,crank_angle_deg,right_knee_angle,left_knee_angle,right_knee_angle_deg,left_knee_angle_deg\n"
    );
    let mut rows: Vec<(f64, usize)> =
        (0..360).map(|deg| (((deg as f64 - start_deg) / 360.0).rem_euclid(1.0) * period, deg)).collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (t, deg) in rows {
        let a = deg as f64 * PI / 180.0;
        let (kr, kl) = (r.right[deg], r.left[deg]);
        let _ = writeln!(s, "{t:.12},{a:.12},{deg},{kr:.12},{kl:.12},{:.6},{:.6}", kr.to_degrees(), kl.to_degrees());
    }
    s
}

