//! Knee-trajectory tracking (thesis chapter 3: the controller tracks recorded knee angle
//! trajectories, 3.2; the thesis prints a "mean square tracking error" of 0.024 rad for its
//! PID and fuzzy laws, 3.3.1.1 and 3.4.1.1).
//!
//! - `knee_mse`, `knee_rmse` (rad^2, rad): mean over samples of the mean over both legs of
//!   the squared tracking error (controller `right_tracking_error`, `left_tracking_error`:
//!   knee angle minus reference); also per leg (`right_knee_mse`, `left_knee_mse`).
//!
//! Reported only when the controller tracks knee trajectories (`reference_mode` = 1, or no
//! mode recorded).

use super::{Family, Report, Roles, Sample, Signal};

#[derive(Clone, Debug, Default)]
pub(super) struct Knee {
    sum_r: f64,
    sum_l: f64,
}

impl Family for Knee {
    const NAMES: &'static [&'static str] = &["knee_mse", "knee_rmse", "right_knee_mse", "left_knee_mse"];
    const NEEDS: &'static [Signal] = &[Signal::ReferenceMode, Signal::RightTrackingError, Signal::LeftTrackingError];

    fn new(_roles: &Roles) -> Self {
        Self::default()
    }

    fn sample(&mut self, s: &Sample) {
        if let Some(e) = s.get(Signal::RightTrackingError) {
            self.sum_r += e * e;
        }
        if let Some(e) = s.get(Signal::LeftTrackingError) {
            self.sum_l += e * e;
        }
    }

    fn report(&self, r: &mut Report) {
        if r.has(Signal::RightTrackingError) && r.has(Signal::LeftTrackingError) && r.window.tracks(1) {
            let n = r.n();
            let (mr, ml) = (self.sum_r / n, self.sum_l / n);
            r.put("knee_mse", 0.5 * (mr + ml));
            r.put("knee_rmse", (0.5 * (mr + ml)).sqrt());
            r.put("right_knee_mse", mr);
            r.put("left_knee_mse", ml);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::synthetic::{num, run};

    #[test]
    fn knee_metrics_only_in_trajectory_mode() {
        let m = run(1.0);
        assert!((num(&m, "knee_mse") - 0.5 * (0.04 + 0.01)).abs() < 1e-12);
        assert!((num(&m, "knee_rmse") - 0.025f64.sqrt()).abs() < 1e-12);
        assert!((num(&m, "right_knee_mse") - 0.04).abs() < 1e-12);
        assert!(m.get("cadence_mse").is_none());
    }
}
