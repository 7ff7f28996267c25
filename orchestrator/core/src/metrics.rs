//! The metrics of SPEC section 7, computed as the run goes (an [`Observer`]: sums and counts,
//! no series kept, so a 1200 s run costs no memory).
//!
//! **Window.** Every metric uses the recorded samples at `t >= from_time` (`[metrics]
//! from_time`, default the start time). Samples are equally spaced (every `record.every`
//! steps), so a mean over samples is a time average.
//!
//! **Signals.** The metrics read variables of the first `fes_bike` instance (the *bike*), the
//! first `fes_controller` instance (the *controller*) and every `fes_muscle` instance. When
//! the system is built with [`crate::system::BuildOptions::metrics`], the variables they need
//! are appended to the recorded columns (so the CSV holds exactly what the metrics were
//! computed from). A metric whose variables do not exist is left out.
//!
//! **Definitions** (key in the JSON summary: definition). Where the thesis defines a metric
//! differently from the natural one, both are computed: the thesis's under a `thesis_` name,
//! found in its text and checked against its printed pairs (see each entry).
//! - `mean_cadence_rpm`: mean of bike `crank_speed`, in rpm.
//! - `cadence_mse`: mean of `e^2` with `e` = controller `cadence_error` (rad/s), in (rad/s)^2.
//! - `cadence_rmse_rpm`: `sqrt(cadence_mse)` in rpm; `cadence_rmse_rpm_whole_run`: the same
//!   over every sample from the start time (the thesis's printed RMSEs appear to include the
//!   start-up, see below).
//! - `cadence_rmse_percent`: `100 * cadence_rmse / reference`, the reference being the mean of
//!   controller `cadence_reference` over the window.
//! - `thesis_percentage_error`: the thesis's "percentage error in cadence", its eq. 6.3 as
//!   printed, `mean(e^2) / y_ref` with cadence in rpm, over the window, times 100. Chapter 5
//!   prints it as a fraction ("0.1542", "0.1086"), chapter 6 as a percentage ("9.9 %"). No
//!   formula reproduces chapter 6's pair (3.24 rpm RMSE, 9.9 %) from the same samples:
//!   RMSE/ref gives 9.26 %, eq. 6.3 in rad/s 3.1 %, in rpm 30 %. The reading that fits all of
//!   chapter 6 (the GA objectives 3.12 and 3.06 rpm^2 too) is eq. 6.3 in rpm over the window
//!   after the clutch activation and the printed RMSE over the whole record from standstill;
//!   this key is that eq. 6.3 value.
//! - `knee_mse`, `knee_rmse` (rad^2, rad): mean over samples of the mean over both legs of
//!   the squared tracking error (controller `right_tracking_error`, `left_tracking_error`:
//!   reference minus knee angle); also per leg (`right_knee_mse`, `left_knee_mse`). Reported
//!   only when the controller tracks knee trajectories (`reference_mode` = 1); the cadence
//!   metrics only when it tracks cadence (`reference_mode` = 2).
//! - `thesis_mean_pulse_width_us`: the thesis's "average stimulation intensity on both legs":
//!   the time mean of right plus left pulse width over the window. The thesis's chapter 6
//!   numbers need it: its GA11 push law has a 149 us floor but a reported mean of 138 us,
//!   which no per-stimulated-sample mean can give; the time mean of R + L fits GA11 and the
//!   MOGA solution (mean push pulse 191 and 218 us, about K4) with their push arcs.
//! - `mean_pulse_width_stimulated_us`: mean pulse width over the stimulated (leg, sample)
//!   pairs (pulse width > 0); `stimulated_fraction`: their share of all (leg, sample) pairs.
//! - `mean_pulse_width_recruiting_us`, `recruiting_fraction`: the same over the pairs whose
//!   pulse width exceeds the first muscle's recruitment threshold `d_thr` (eq. 4.1): pulses
//!   below it recruit nothing.
//! - `clutch_engagement_frequency_hz`: physical engagements of the clutch per second in
//!   `[t_a, t_end]`, `t_a = max(from_time, controller clutch_activation_time)`, counted exactly
//!   from bike `clutch_engagements` as `(count(t_end) - count(t_a)) / (t_end - t_a)` (the
//!   thesis's printed frequencies are all whole counts over the 8 s after a 2 s activation);
//!   `clutch_engagements_per_revolution`: the same count per crank revolution (bike
//!   `crank_angle_unwrapped`); `clutch_shortest_engagement_s`: the shortest run of samples
//!   with bike `clutch_engaged` inside the window (resolution: the recording interval);
//!   `clutch_engaged_fraction`: share of window samples with the clutch engaged.
//! - `mean_flywheel_power_engaged_w`: mean of bike `flywheel_power` over the window samples
//!   with the clutch engaged (null when it never engages; the thesis's Figure 5.20 averages
//!   it over engagement periods only).
//! - `mean_muscle_power_w`: mean of bike `muscle_power` (muscle torques times joint speeds);
//!   `mean_metabolic_power_w`: mean of the sum over muscle instances of `metabolic_power`
//!   (Umberger, thesis ch. 4.3); `muscle_efficiency_percent`: `100 * mean_muscle_power /
//!   mean_metabolic_power`.
//! - `mean_crank_output_power_w`: the thesis's output power, eqs. 5.1-5.3: `P = T w` with
//!   `T = I(theta) alpha`, `I` the crank-referred inertia of legs and crank (bike
//!   `crank_inertia`, what eq. 5.3 and `fescycle inertia` measure), `alpha` bike
//!   `crank_acceleration`, `w` `crank_speed`; averaged over its positive part (the thesis does
//!   not say; the signed mean over whole revolutions is near 0 and cannot give its positive
//!   5-9.5 % at every gear ratio); `thesis_efficiency_percent`: `100 * mean_crank_output_power
//!   / mean_metabolic_power` (eq. 5.7, gross efficiency).
//! - `final`: at the last sample, per muscle instance, `rf_fitness`, `vs_fitness` and
//!   `force_drop` (keys `<instance>.<variable>`).

use crate::error::Result;
use crate::observe::{Column, Observer};
use fmi2_import::ModelInfo;
use crate::results::json_number;
use crate::scenario::{Scenario, VarRef};
use serde_json::{Map, Value};

const RPM: f64 = 30.0 / std::f64::consts::PI;

/// Every scalar metric a summary can hold, in the order of the definitions above (sweep and
/// optimisation tables use this order); per-muscle values at the end are in `final`.
pub const NAMES: &[&str] = &[
    "mean_cadence_rpm",
    "cadence_mse",
    "cadence_rmse_rpm",
    "cadence_rmse_rpm_whole_run",
    "cadence_rmse_percent",
    "thesis_percentage_error",
    "knee_mse",
    "knee_rmse",
    "right_knee_mse",
    "left_knee_mse",
    "thesis_mean_pulse_width_us",
    "mean_pulse_width_stimulated_us",
    "stimulated_fraction",
    "mean_pulse_width_recruiting_us",
    "recruiting_fraction",
    "clutch_engagement_frequency_hz",
    "clutch_engagements_per_revolution",
    "clutch_shortest_engagement_s",
    "clutch_engaged_fraction",
    "mean_flywheel_power_engaged_w",
    "mean_muscle_power_w",
    "mean_metabolic_power_w",
    "muscle_efficiency_percent",
    "mean_crank_output_power_w",
    "thesis_efficiency_percent",
];

/// What each metric reads: column indices of the recorded samples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Roles {
    pub crank_speed: Option<usize>,
    pub cadence_error: Option<usize>,
    pub cadence_reference: Option<usize>,
    pub reference_mode: Option<usize>,
    pub right_tracking_error: Option<usize>,
    pub left_tracking_error: Option<usize>,
    pub right_pulse_width: Option<usize>,
    pub left_pulse_width: Option<usize>,
    pub clutch_engaged: Option<usize>,
    pub clutch_engagements: Option<usize>,
    pub clutch_activation_time: Option<usize>,
    pub flywheel_power: Option<usize>,
    pub muscle_power: Option<usize>,
    pub crank_angle_unwrapped: Option<usize>,
    pub crank_inertia: Option<usize>,
    pub crank_acceleration: Option<usize>,
    /// The first muscle's recruitment threshold `d_thr` (us).
    pub recruitment_threshold: Option<usize>,
    /// Per muscle instance.
    pub metabolic_power: Vec<usize>,
    /// (name `instance.variable`, column) of the values reported at the end.
    pub finals: Vec<(String, usize)>,
}

const BIKE_VARS: &[&str] = &[
    "crank_speed",
    "clutch_engaged",
    "clutch_engagements",
    "flywheel_power",
    "muscle_power",
    "crank_angle_unwrapped",
    "crank_inertia",
    "crank_acceleration",
];
const CONTROLLER_VARS: &[&str] = &[
    "reference_mode",
    "cadence_error",
    "cadence_reference",
    "right_tracking_error",
    "left_tracking_error",
    "right_pulse_width",
    "left_pulse_width",
    "clutch_activation_time",
];
const MUSCLE_VARS: &[&str] = &["metabolic_power", "rf_fitness", "vs_fitness", "force_drop"];
/// Read from the first muscle instance only.
const FIRST_MUSCLE_VARS: &[&str] = &["d_thr"];

/// (instance, variable) pairs the metrics read, for the scenario's instances and models
/// (`infos[i]` is instance `i`'s model). Only variables that exist are listed.
pub fn required(scenario: &Scenario, infos: &[&ModelInfo]) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let first = |id: &str| infos.iter().position(|m| m.model_identifier == id);
    let mut add = |i: usize, vars: &[&str]| {
        for v in vars {
            if infos[i].find(v).is_some() {
                out.push((scenario.instances[i].name.clone(), v.to_string()));
            }
        }
    };
    if let Some(i) = first("fes_bike") {
        add(i, BIKE_VARS);
    }
    if let Some(i) = first("fes_controller") {
        add(i, CONTROLLER_VARS);
    }
    if let Some(i) = first("fes_muscle") {
        add(i, FIRST_MUSCLE_VARS);
    }
    for (i, m) in infos.iter().enumerate() {
        if m.model_identifier == "fes_muscle" {
            add(i, MUSCLE_VARS);
        }
    }
    out
}

/// Append the variables the metrics read to the scenario's record list (those not recorded
/// already).
pub fn add_to_record(scenario: &mut Scenario, infos: &[&ModelInfo]) {
    for (inst, var) in required(scenario, infos) {
        if !scenario.record.variables.iter().any(|r| r.instance == inst && r.variable == var) {
            let at = crate::error::Location { file: scenario.path.clone(), line: 0, key: "metrics".into() };
            scenario.record.variables.push(VarRef { instance: inst, variable: var, at });
        }
    }
}

impl Roles {
    /// Find the roles among recorded columns, given each instance's model identifier.
    pub fn from_columns(columns: &[Column], models: &[(String, String)]) -> Roles {
        let model_of = |inst: &str| models.iter().find(|m| m.0 == inst).map(|m| m.1.as_str());
        let first_of = |id: &str| models.iter().find(|m| m.1 == id).map(|m| m.0.clone());
        let bike = first_of("fes_bike");
        let ctl = first_of("fes_controller");
        let muscle = first_of("fes_muscle");
        let col = |inst: &Option<String>, var: &str| {
            inst.as_ref().and_then(|i| columns.iter().position(|c| c.name == format!("{i}.{var}")))
        };
        let mut r = Roles {
            crank_speed: col(&bike, "crank_speed"),
            clutch_engaged: col(&bike, "clutch_engaged"),
            clutch_engagements: col(&bike, "clutch_engagements"),
            flywheel_power: col(&bike, "flywheel_power"),
            muscle_power: col(&bike, "muscle_power"),
            crank_angle_unwrapped: col(&bike, "crank_angle_unwrapped"),
            crank_inertia: col(&bike, "crank_inertia"),
            crank_acceleration: col(&bike, "crank_acceleration"),
            recruitment_threshold: col(&muscle, "d_thr"),
            reference_mode: col(&ctl, "reference_mode"),
            cadence_error: col(&ctl, "cadence_error"),
            cadence_reference: col(&ctl, "cadence_reference"),
            right_tracking_error: col(&ctl, "right_tracking_error"),
            left_tracking_error: col(&ctl, "left_tracking_error"),
            right_pulse_width: col(&ctl, "right_pulse_width"),
            left_pulse_width: col(&ctl, "left_pulse_width"),
            clutch_activation_time: col(&ctl, "clutch_activation_time"),
            ..Roles::default()
        };
        for (k, c) in columns.iter().enumerate() {
            let Some((inst, var)) = c.name.split_once('.') else { continue };
            if model_of(inst) != Some("fes_muscle") {
                continue;
            }
            match var {
                "metabolic_power" => r.metabolic_power.push(k),
                "rf_fitness" | "vs_fitness" | "force_drop" => r.finals.push((c.name.clone(), k)),
                _ => {}
            }
        }
        r
    }
}

/// Running sums of the metrics.
#[derive(Clone, Debug)]
pub struct Metrics {
    roles: Roles,
    from_time: f64,
    n: u64,
    t_first: f64,
    t_last: f64,
    reference_mode: Option<i64>,
    sum_speed: f64,
    sum_e2: f64,
    sum_ref: f64,
    /// Every sample from the start (not only the window): count and sum of e^2.
    n_all: u64,
    sum_e2_all: f64,
    /// Sum over the window of (right + left) pulse width.
    sum_pw_both: f64,
    recruit_pairs: u64,
    recruit_sum: f64,
    sum_output_power: f64,
    /// Engaged samples in the current run and the shortest completed run.
    engaged_run: u64,
    run_from_window_start: bool,
    /// Shortest completed run of engaged samples (runs still going at the end, or going at
    /// the window's start, are not whole engagements).
    shortest_run: Option<u64>,
    sample_interval: f64,
    /// Crank angle at the activation sample and the last one.
    angle_at_activation: Option<f64>,
    angle_last: f64,
    sum_knee_r: f64,
    sum_knee_l: f64,
    stim_pairs: u64,
    stim_sum: f64,
    pairs: u64,
    engaged_samples: u64,
    sum_fly_engaged: f64,
    sum_muscle_power: f64,
    sum_metabolic: f64,
    /// (time, engagement count) at the first sample at or after the activation time.
    count_at_activation: Option<(f64, f64)>,
    count_last: f64,
    finals: Vec<f64>,
}

impl Metrics {
    pub fn new(roles: Roles, from_time: f64) -> Metrics {
        let nf = roles.finals.len();
        Metrics {
            roles,
            from_time,
            n: 0,
            t_first: f64::NAN,
            t_last: f64::NAN,
            reference_mode: None,
            sum_speed: 0.0,
            sum_e2: 0.0,
            sum_ref: 0.0,
            n_all: 0,
            sum_e2_all: 0.0,
            sum_pw_both: 0.0,
            recruit_pairs: 0,
            recruit_sum: 0.0,
            sum_output_power: 0.0,
            engaged_run: 0,
            run_from_window_start: false,
            shortest_run: None,
            sample_interval: f64::NAN,
            angle_at_activation: None,
            angle_last: f64::NAN,
            sum_knee_r: 0.0,
            sum_knee_l: 0.0,
            stim_pairs: 0,
            stim_sum: 0.0,
            pairs: 0,
            engaged_samples: 0,
            sum_fly_engaged: 0.0,
            sum_muscle_power: 0.0,
            sum_metabolic: 0.0,
            count_at_activation: None,
            count_last: 0.0,
            finals: vec![f64::NAN; nf],
        }
    }

    pub fn roles(&self) -> &Roles {
        &self.roles
    }

    /// The metrics so far, as the JSON summary holds them.
    pub fn results(&self) -> Map<String, Value> {
        let mut m = Map::new();
        let n = self.n as f64;
        let r = &self.roles;
        m.insert("samples".into(), Value::from(self.n));
        m.insert("window_start".into(), json_number(self.t_first));
        m.insert("window_end".into(), json_number(self.t_last));
        if self.n == 0 {
            return m;
        }
        let put = |m: &mut Map<String, Value>, k: &str, x: f64| {
            m.insert(k.into(), json_number(x));
        };
        let mode = self.reference_mode;
        if r.crank_speed.is_some() {
            put(&mut m, "mean_cadence_rpm", self.sum_speed / n * RPM);
        }
        if r.cadence_error.is_some() && mode.is_none_or(|x| x == 2) {
            let mse = self.sum_e2 / n;
            put(&mut m, "cadence_mse", mse);
            put(&mut m, "cadence_rmse_rpm", mse.sqrt() * RPM);
            put(&mut m, "cadence_rmse_rpm_whole_run", (self.sum_e2_all / self.n_all as f64).sqrt() * RPM);
            if r.cadence_reference.is_some() {
                let reference = self.sum_ref / n;
                put(&mut m, "cadence_rmse_percent", 100.0 * mse.sqrt() / reference);
                put(&mut m, "thesis_percentage_error", 100.0 * mse * RPM * RPM / (reference * RPM));
            }
        }
        if r.right_tracking_error.is_some() && r.left_tracking_error.is_some() && mode.is_none_or(|x| x == 1) {
            let (mr, ml) = (self.sum_knee_r / n, self.sum_knee_l / n);
            put(&mut m, "knee_mse", 0.5 * (mr + ml));
            put(&mut m, "knee_rmse", (0.5 * (mr + ml)).sqrt());
            put(&mut m, "right_knee_mse", mr);
            put(&mut m, "left_knee_mse", ml);
        }
        if self.pairs > 0 {
            let mean = |sum: f64, k: u64| if k > 0 { sum / k as f64 } else { f64::NAN };
            if r.right_pulse_width.is_some() && r.left_pulse_width.is_some() {
                put(&mut m, "thesis_mean_pulse_width_us", self.sum_pw_both / n);
            }
            put(&mut m, "mean_pulse_width_stimulated_us", mean(self.stim_sum, self.stim_pairs));
            put(&mut m, "stimulated_fraction", self.stim_pairs as f64 / self.pairs as f64);
            if r.recruitment_threshold.is_some() {
                put(&mut m, "mean_pulse_width_recruiting_us", mean(self.recruit_sum, self.recruit_pairs));
                put(&mut m, "recruiting_fraction", self.recruit_pairs as f64 / self.pairs as f64);
            }
        }
        if r.clutch_engaged.is_some() {
            put(&mut m, "clutch_engaged_fraction", self.engaged_samples as f64 / n);
            put(&mut m, "clutch_shortest_engagement_s", self.shortest_run.map_or(f64::NAN, |k| k as f64 * self.sample_interval));
            if r.flywheel_power.is_some() {
                let x = if self.engaged_samples > 0 { self.sum_fly_engaged / self.engaged_samples as f64 } else { f64::NAN };
                put(&mut m, "mean_flywheel_power_engaged_w", x);
            }
        }
        if r.clutch_engagements.is_some() {
            let f = match self.count_at_activation {
                Some((ta, ca)) if self.t_last > ta => (self.count_last - ca) / (self.t_last - ta),
                _ => f64::NAN,
            };
            put(&mut m, "clutch_engagement_frequency_hz", f);
            if r.crank_angle_unwrapped.is_some() {
                let per_rev = match (self.count_at_activation, self.angle_at_activation) {
                    (Some((_, ca)), Some(a0)) if self.angle_last != a0 => {
                        (self.count_last - ca) / ((self.angle_last - a0).abs() / std::f64::consts::TAU)
                    }
                    _ => f64::NAN,
                };
                put(&mut m, "clutch_engagements_per_revolution", per_rev);
            }
        }
        if r.muscle_power.is_some() {
            put(&mut m, "mean_muscle_power_w", self.sum_muscle_power / n);
        }
        let output_power = r.crank_inertia.is_some() && r.crank_acceleration.is_some() && r.crank_speed.is_some();
        if output_power {
            put(&mut m, "mean_crank_output_power_w", self.sum_output_power / n);
        }
        if !r.metabolic_power.is_empty() {
            put(&mut m, "mean_metabolic_power_w", self.sum_metabolic / n);
            if r.muscle_power.is_some() {
                put(&mut m, "muscle_efficiency_percent", 100.0 * self.sum_muscle_power / self.sum_metabolic);
            }
            if output_power {
                put(&mut m, "thesis_efficiency_percent", 100.0 * self.sum_output_power / self.sum_metabolic);
            }
        }
        if !r.finals.is_empty() {
            let mut f = Map::new();
            for ((name, _), x) in r.finals.iter().zip(&self.finals) {
                f.insert(name.clone(), json_number(*x));
            }
            m.insert("final".into(), Value::Object(f));
        }
        m
    }
}

impl Observer for Metrics {
    fn start(&mut self, _columns: &[Column]) -> Result<()> {
        Ok(())
    }

    fn sample(&mut self, t: f64, v: &[f64]) -> Result<()> {
        let r = &self.roles;
        let get = |c: Option<usize>| c.map(|c| v[c]);
        if let Some(e) = get(r.cadence_error) {
            self.n_all += 1;
            self.sum_e2_all += e * e;
        }
        // Window test with a little slack for the rounding of t = k * h.
        if t < self.from_time - 1e-9 {
            return Ok(());
        }
        if self.n == 0 {
            self.t_first = t;
            self.reference_mode = get(r.reference_mode).map(|x| x as i64);
        } else if self.n == 1 {
            self.sample_interval = t - self.t_first;
        }
        self.n += 1;
        self.t_last = t;
        if let Some(x) = get(r.crank_speed) {
            self.sum_speed += x;
        }
        if let Some(e) = get(r.cadence_error) {
            self.sum_e2 += e * e;
        }
        if let Some(x) = get(r.cadence_reference) {
            self.sum_ref += x;
        }
        if let Some(e) = get(r.right_tracking_error) {
            self.sum_knee_r += e * e;
        }
        if let Some(e) = get(r.left_tracking_error) {
            self.sum_knee_l += e * e;
        }
        let threshold = get(r.recruitment_threshold);
        for pw in [get(r.right_pulse_width), get(r.left_pulse_width)].into_iter().flatten() {
            self.pairs += 1;
            self.sum_pw_both += pw;
            if pw > 0.0 {
                self.stim_pairs += 1;
                self.stim_sum += pw;
            }
            if threshold.is_some_and(|d| pw > d) {
                self.recruit_pairs += 1;
                self.recruit_sum += pw;
            }
        }
        if let Some(e) = get(r.clutch_engaged) {
            if e != 0.0 {
                if self.engaged_run == 0 {
                    self.run_from_window_start = self.n == 1;
                }
                self.engaged_samples += 1;
                self.engaged_run += 1;
                if let Some(p) = get(r.flywheel_power) {
                    self.sum_fly_engaged += p;
                }
            } else if self.engaged_run > 0 {
                // A run that was going at the window's first sample may have started before.
                if !self.run_from_window_start {
                    self.shortest_run = Some(self.shortest_run.map_or(self.engaged_run, |s| s.min(self.engaged_run)));
                }
                self.engaged_run = 0;
            }
        }
        if let Some(c) = get(r.clutch_engagements) {
            let ta = get(r.clutch_activation_time).unwrap_or(f64::NEG_INFINITY);
            if self.count_at_activation.is_none() && t >= ta - 1e-9 {
                self.count_at_activation = Some((t, c));
                self.angle_at_activation = get(r.crank_angle_unwrapped);
            }
            self.count_last = c;
        }
        if let Some(a) = get(r.crank_angle_unwrapped) {
            self.angle_last = a;
        }
        if let (Some(i), Some(alpha), Some(w)) = (get(r.crank_inertia), get(r.crank_acceleration), get(r.crank_speed)) {
            self.sum_output_power += (i * alpha * w).max(0.0);
        }
        if let Some(p) = get(r.muscle_power) {
            self.sum_muscle_power += p;
        }
        for &k in &r.metabolic_power {
            self.sum_metabolic += v[k];
        }
        for (x, (_, k)) in self.finals.iter_mut().zip(&r.finals) {
            *x = v[*k];
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Columns: 0 crank_speed, 1 cadence_error, 2 cadence_reference, 3 reference_mode,
    /// 4 right_pw, 5 left_pw, 6 engaged, 7 engagements, 8 activation, 9 flywheel_power,
    /// 10 muscle_power, 11 metabolic m1, 12 metabolic m2, 13 m1.rf_fitness,
    /// 14 right_tracking, 15 left_tracking, 16 crank_angle_unwrapped, 17 crank_inertia,
    /// 18 crank_acceleration, 19 d_thr.
    fn roles() -> Roles {
        Roles {
            crank_speed: Some(0),
            cadence_error: Some(1),
            cadence_reference: Some(2),
            reference_mode: Some(3),
            right_pulse_width: Some(4),
            left_pulse_width: Some(5),
            clutch_engaged: Some(6),
            clutch_engagements: Some(7),
            clutch_activation_time: Some(8),
            flywheel_power: Some(9),
            muscle_power: Some(10),
            metabolic_power: vec![11, 12],
            finals: vec![("m1.rf_fitness".into(), 13)],
            right_tracking_error: Some(14),
            left_tracking_error: Some(15),
            crank_angle_unwrapped: Some(16),
            crank_inertia: Some(17),
            crank_acceleration: Some(18),
            recruitment_threshold: Some(19),
        }
    }

    fn num(m: &Map<String, Value>, k: &str) -> f64 {
        m.get(k).and_then(Value::as_f64).unwrap_or_else(|| panic!("no {k} in {m:?}"))
    }

    /// 10 s at 5 ms of synthetic signals; the window starts at 2 s.
    fn synthetic(mode: f64) -> Map<String, Value> {
        let mut m = Metrics::new(roles(), 2.0);
        let h = 0.005;
        let w_ref = 35.0 / RPM;
        for k in 0..=2000u64 {
            let t = k as f64 * h;
            // Cadence error: 0.5 sin(2 pi t) rad/s (whole periods in [2, 10)), plus a big
            // error before the window that must not count.
            let e = if t < 2.0 { 100.0 } else { 0.5 * (2.0 * PI * t).sin() };
            // Right leg stimulated at 200 us for the first quarter of each second, left at
            // 100 us for the second quarter.
            let ph = k % 200;
            let rpw = if ph < 50 { 200.0 } else { 0.0 };
            let lpw = if (50..100).contains(&ph) { 100.0 } else { 0.0 };
            // Clutch engaged for the first 0.1 s of every 0.2 s from 3 s: 5 engagements per
            // second, counted by the bike from 3 s on; activation at 3 s.
            let engaged = k >= 600 && (k - 600) % 40 < 20;
            let count = if k >= 600 { ((k - 600) / 40 + 1) as f64 } else { 0.0 };
            let v = [
                w_ref - e,
                e,
                w_ref,
                mode,
                rpw,
                lpw,
                engaged as i32 as f64,
                count,
                3.0,
                if engaged { -4.0 } else { 7.0 },
                10.0,
                120.0,
                80.0,
                1.0 - 0.01 * t,
                0.2,
                -0.1,
                // one revolution per second
                std::f64::consts::TAU * t,
                0.15,
                // alpha = 2 sin(2 pi t): I alpha w positive half of the time
                2.0 * (2.0 * PI * t).sin(),
                150.0,
            ];
            m.sample(t, &v).unwrap();
        }
        m.results()
    }

    #[test]
    fn cadence_metrics_on_a_sine_error() {
        let m = synthetic(2.0);
        assert_eq!(num(&m, "samples"), 1601.0);
        let mse = 0.125; // (0.5)^2 / 2
        assert!((num(&m, "cadence_mse") - mse).abs() < 1e-3 * mse, "{}", num(&m, "cadence_mse"));
        let rmse = mse.sqrt();
        assert!((num(&m, "cadence_rmse_rpm") - rmse * RPM).abs() < 1e-3 * rmse * RPM);
        assert!((num(&m, "cadence_rmse_percent") - 100.0 * rmse / (35.0 / RPM)).abs() < 0.01);
        // eq. 6.3 in rpm: mean(e_rpm^2) / 35 rpm
        let eq63 = 100.0 * mse * RPM * RPM / 35.0;
        assert!((num(&m, "thesis_percentage_error") - eq63).abs() < 1e-3 * eq63);
        // the whole run includes the 100 rad/s error before the window
        assert!(num(&m, "cadence_rmse_rpm_whole_run") > 40.0 * RPM);
        assert!((num(&m, "mean_cadence_rpm") - 35.0).abs() < 1e-3);
        assert!(m.get("knee_mse").is_none(), "knee metrics only in knee-trajectory mode");
    }

    #[test]
    fn knee_metrics_only_in_trajectory_mode() {
        let m = synthetic(1.0);
        assert!((num(&m, "knee_mse") - 0.5 * (0.04 + 0.01)).abs() < 1e-12);
        assert!((num(&m, "knee_rmse") - 0.025f64.sqrt()).abs() < 1e-12);
        assert!((num(&m, "right_knee_mse") - 0.04).abs() < 1e-12);
        assert!(m.get("cadence_mse").is_none());
    }

    #[test]
    fn stimulation_metrics() {
        let m = synthetic(2.0);
        // Stimulated pairs: right 1/4 of samples at 200, left 1/4 at 100 -> mean 150 us,
        // fraction (1/4 + 1/4) / 2 = 0.25.
        assert!((num(&m, "mean_pulse_width_stimulated_us") - 150.0).abs() < 0.5, "{}", num(&m, "mean_pulse_width_stimulated_us"));
        assert!((num(&m, "stimulated_fraction") - 0.25).abs() < 2e-3);
        // Above d_thr = 150 us: only the right leg's 200 us pulses.
        assert!((num(&m, "mean_pulse_width_recruiting_us") - 200.0).abs() < 1e-9);
        assert!((num(&m, "recruiting_fraction") - 0.125).abs() < 2e-3);
        // The thesis's time mean of R + L: 200/4 + 100/4 = 75 us.
        assert!((num(&m, "thesis_mean_pulse_width_us") - 75.0).abs() < 0.1, "{}", num(&m, "thesis_mean_pulse_width_us"));
    }

    #[test]
    fn clutch_and_power_metrics() {
        let m = synthetic(2.0);
        assert!((num(&m, "clutch_engagement_frequency_hz") - 5.0).abs() < 0.01, "{}", num(&m, "clutch_engagement_frequency_hz"));
        // Engaged half the time from 3 s: 3.5 s of 8 s.
        assert!((num(&m, "clutch_engaged_fraction") - 3.5 / 8.0).abs() < 2e-3);
        assert_eq!(num(&m, "mean_flywheel_power_engaged_w"), -4.0);
        assert_eq!(num(&m, "mean_muscle_power_w"), 10.0);
        assert_eq!(num(&m, "mean_metabolic_power_w"), 200.0);
        assert!((num(&m, "muscle_efficiency_percent") - 5.0).abs() < 1e-12);
        // I alpha w = 0.3 sin(2 pi t) (w_ref - 0.5 sin(2 pi t)): the mean of its positive part
        // is 0.3 (w_ref / pi - 0.5 / 4).
        let w = 35.0 / RPM;
        let p = 0.3 * (w / PI - 0.125);
        assert!((num(&m, "mean_crank_output_power_w") - p).abs() < 2e-3 * p, "{} vs {p}", num(&m, "mean_crank_output_power_w"));
        assert!((num(&m, "thesis_efficiency_percent") - 100.0 * num(&m, "mean_crank_output_power_w") / 200.0).abs() < 1e-12);
        // 5 engagements per second, one revolution per second.
        assert!((num(&m, "clutch_engagements_per_revolution") - 5.0).abs() < 0.01);
        // Every engagement lasts 20 samples of 5 ms.
        assert!((num(&m, "clutch_shortest_engagement_s") - 0.1).abs() < 1e-9, "{}", num(&m, "clutch_shortest_engagement_s"));
        let f = m["final"].as_object().unwrap();
        assert!((f["m1.rf_fitness"].as_f64().unwrap() - 0.9).abs() < 1e-12);
    }

    #[test]
    fn roles_from_columns_and_required() {
        use fmi2_import::VarType;
        let col = |n: &str| Column { name: n.into(), ty: VarType::Real, unit: String::new() };
        let cols = vec![col("b.crank_speed"), col("c.cadence_error"), col("m1.metabolic_power"), col("m2.metabolic_power"), col("m2.force_drop")];
        let models = vec![
            ("b".to_string(), "fes_bike".to_string()),
            ("c".to_string(), "fes_controller".to_string()),
            ("m1".to_string(), "fes_muscle".to_string()),
            ("m2".to_string(), "fes_muscle".to_string()),
        ];
        let r = Roles::from_columns(&cols, &models);
        assert_eq!(r.crank_speed, Some(0));
        assert_eq!(r.cadence_error, Some(1));
        assert_eq!(r.metabolic_power, vec![2, 3]);
        assert_eq!(r.finals, vec![("m2.force_drop".to_string(), 4)]);
        assert_eq!(r.muscle_power, None);

        let text = "[simulation]\nstop_time = 1\n[instances]\nb = \"fes_bike.fmu\"\nm = \"fes_muscle.fmu\"\n";
        let mut s = Scenario::from_str(text, std::path::Path::new("x.toml")).unwrap();
        let bike = crate::linked::linked_model_info("fes_bike").unwrap();
        let muscle = crate::linked::linked_model_info("fes_muscle").unwrap();
        add_to_record(&mut s, &[&bike, &muscle]);
        let names: Vec<String> = s.record.variables.iter().map(|v| v.to_string()).collect();
        assert!(names.contains(&"b.crank_speed".to_string()) && names.contains(&"m.metabolic_power".to_string()), "{names:?}");
    }

    #[test]
    fn every_metric_is_listed_in_names() {
        for mode in [1.0, 2.0] {
            for k in synthetic(mode).keys() {
                if !["samples", "window_start", "window_end", "final"].contains(&k.as_str()) {
                    assert!(NAMES.contains(&k.as_str()), "{k} is not in NAMES");
                }
            }
        }
    }

    #[test]
    fn empty_window_gives_only_counts() {
        let m = Metrics::new(roles(), 5.0).results();
        assert_eq!(num(&m, "samples"), 0.0);
        assert!(m.get("cadence_mse").is_none());
    }
}
