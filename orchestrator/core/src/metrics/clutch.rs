//! The clutch: how often and how long the flywheel is engaged after the clutch logic is
//! activated, and what the flywheel gives while engaged (thesis 4.5.2.1: "engagement frequency
//! of the flywheel" 6.25 Hz; 5.4.3, Figures 5.19-5.20; 6.2.2.4.1, 3.75 Hz).
//!
//! - `clutch_engagement_frequency_hz`: physical engagements of the clutch per second in
//!   `[t_a, t_end]`, `t_a = max(from_time, controller clutch_activation_time)`, counted exactly
//!   from bike `clutch_engagements` as `(count(t_end) - count(t_a)) / (t_end - t_a)` (the
//!   thesis's printed frequencies are all whole counts over the 8 s after a 2 s activation).
//! - `clutch_engagements_per_revolution`: the same count per crank revolution (bike
//!   `crank_angle_unwrapped`).
//! - `clutch_shortest_engagement_s`: the shortest run of samples with bike `clutch_engaged`
//!   inside the window (resolution: the recording interval); a run still going at the end, or
//!   already going at the window's first sample, is not a whole engagement.
//! - `clutch_engaged_fraction`: share of window samples with the clutch engaged.
//! - `mean_flywheel_power_engaged_w`: mean of bike `flywheel_power` over the window samples
//!   with the clutch engaged (null when it never engages; the thesis's Figure 5.20 averages
//!   it "during flywheel's engagement periods only", 5.4.3).

use super::{Family, Report, Roles, Sample, Signal};

#[derive(Clone, Debug)]
pub(super) struct Clutch {
    engaged_samples: u64,
    sum_fly_engaged: f64,
    /// Engaged samples in the current run, and whether it was going at the window's first
    /// sample (so may have started before).
    engaged_run: u64,
    run_from_window_start: bool,
    /// Shortest completed run of engaged samples.
    shortest_run: Option<u64>,
    /// (time, engagement count) at the first sample at or after the activation time, and the
    /// crank angle there.
    count_at_activation: Option<(f64, f64)>,
    angle_at_activation: Option<f64>,
    /// Engagement count and crank angle at the last sample.
    count_last: f64,
    angle_last: f64,
}

impl Family for Clutch {
    const NAMES: &'static [&'static str] = &[
        "clutch_engagement_frequency_hz",
        "clutch_engagements_per_revolution",
        "clutch_shortest_engagement_s",
        "clutch_engaged_fraction",
        "mean_flywheel_power_engaged_w",
    ];
    const NEEDS: &'static [Signal] = &[
        Signal::ClutchEngaged,
        Signal::ClutchEngagements,
        Signal::ClutchActivationTime,
        Signal::CrankAngleUnwrapped,
        Signal::FlywheelPower,
    ];

    fn new(_roles: &Roles) -> Self {
        Clutch {
            engaged_samples: 0,
            sum_fly_engaged: 0.0,
            engaged_run: 0,
            run_from_window_start: false,
            shortest_run: None,
            count_at_activation: None,
            angle_at_activation: None,
            count_last: 0.0,
            angle_last: f64::NAN,
        }
    }

    fn sample(&mut self, s: &Sample) {
        if let Some(e) = s.get(Signal::ClutchEngaged) {
            if e != 0.0 {
                if self.engaged_run == 0 {
                    self.run_from_window_start = s.window.n == 1;
                }
                self.engaged_samples += 1;
                self.engaged_run += 1;
                if let Some(p) = s.get(Signal::FlywheelPower) {
                    self.sum_fly_engaged += p;
                }
            } else if self.engaged_run > 0 {
                // A run that was going at the window's first sample may have started before.
                if !self.run_from_window_start {
                    self.shortest_run = Some(self.shortest_run.map_or(self.engaged_run, |k| k.min(self.engaged_run)));
                }
                self.engaged_run = 0;
            }
        }
        if let Some(c) = s.get(Signal::ClutchEngagements) {
            let ta = s.get(Signal::ClutchActivationTime).unwrap_or(f64::NEG_INFINITY);
            if self.count_at_activation.is_none() && s.t >= ta - 1e-9 {
                self.count_at_activation = Some((s.t, c));
                self.angle_at_activation = s.get(Signal::CrankAngleUnwrapped);
            }
            self.count_last = c;
        }
        if let Some(a) = s.get(Signal::CrankAngleUnwrapped) {
            self.angle_last = a;
        }
    }

    fn report(&self, r: &mut Report) {
        if r.has(Signal::ClutchEngaged) {
            r.put("clutch_engaged_fraction", self.engaged_samples as f64 / r.n());
            let interval = r.window.sample_interval;
            r.put("clutch_shortest_engagement_s", self.shortest_run.map_or(f64::NAN, |k| k as f64 * interval));
            if r.has(Signal::FlywheelPower) {
                let x = if self.engaged_samples > 0 { self.sum_fly_engaged / self.engaged_samples as f64 } else { f64::NAN };
                r.put("mean_flywheel_power_engaged_w", x);
            }
        }
        if r.has(Signal::ClutchEngagements) {
            let t_end = r.window.t_last;
            let f = match self.count_at_activation {
                Some((ta, ca)) if t_end > ta => (self.count_last - ca) / (t_end - ta),
                _ => f64::NAN,
            };
            r.put("clutch_engagement_frequency_hz", f);
            if r.has(Signal::CrankAngleUnwrapped) {
                let per_rev = match (self.count_at_activation, self.angle_at_activation) {
                    (Some((_, ca)), Some(a0)) if self.angle_last != a0 => {
                        (self.count_last - ca) / ((self.angle_last - a0).abs() / std::f64::consts::TAU)
                    }
                    _ => f64::NAN,
                };
                r.put("clutch_engagements_per_revolution", per_rev);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::synthetic::{num, run};

    #[test]
    fn clutch_metrics() {
        let m = run(2.0);
        assert!((num(&m, "clutch_engagement_frequency_hz") - 5.0).abs() < 0.01, "{}", num(&m, "clutch_engagement_frequency_hz"));
        // Engaged half the time from 3 s: 3.5 s of 8 s.
        assert!((num(&m, "clutch_engaged_fraction") - 3.5 / 8.0).abs() < 2e-3);
        assert_eq!(num(&m, "mean_flywheel_power_engaged_w"), -4.0);
        // 5 engagements per second, one revolution per second.
        assert!((num(&m, "clutch_engagements_per_revolution") - 5.0).abs() < 0.01);
        // Every engagement lasts 20 samples of 5 ms.
        assert!((num(&m, "clutch_shortest_engagement_s") - 0.1).abs() < 1e-9, "{}", num(&m, "clutch_shortest_engagement_s"));
    }
}
