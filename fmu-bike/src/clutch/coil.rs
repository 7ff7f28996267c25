//! The clutch's engagement lag, the electromagnetic clutch's armature and the capacity.
//!
//! Over an interval with the command `u` (0 or 1) held, the engagement (friction clutch) or
//! coil current (electromagnetic clutch) follows `e' = (u - e) / tau` exactly:
//! `e(s) = u + (e0 - u) exp(-s / tau)`, with `tau` the energising time constant, or for the
//! electromagnetic clutch with the command off its de-energising one. The armature switches
//! where `e` crosses its pull-in or drop-out current, at
//! `s = tau ln((e0 - u) / (threshold - u))`. The capacity is `e * clutch_torque_capacity`
//! (the electromagnetic clutch: 0 while the armature is out).

use super::{Clutch, ClutchModel, ClutchParams};

impl Clutch {
    /// Engagement (coil current) at time `s` into an interval starting with `e0`, under the
    /// current command.
    pub fn engagement_after(&self, p: &ClutchParams, e0: f64, s: f64) -> f64 {
        let cmd = if self.command { 1.0 } else { 0.0 };
        cmd + (e0 - cmd) * libm::exp(-s / p.coil_time_constant(self.command))
    }

    /// Capacity of the clutch at time `s` into an interval starting with engagement `e0`
    /// (with the armature as it is: the caller splits intervals where it switches).
    #[inline]
    pub fn capacity(&self, p: &ClutchParams, e0: f64, s: f64) -> f64 {
        if p.clutch_model == ClutchModel::Electromagnetic && !self.armature {
            return 0.0;
        }
        self.engagement_after(p, e0, s) * p.clutch_torque_capacity
    }

    /// Electromagnetic clutch: time from now (coil current `e0`) until the armature pulls in
    /// or drops out under the current command, if it does.
    pub fn armature_switch_in(&self, p: &ClutchParams, e0: f64) -> Option<f64> {
        if p.clutch_model != ClutchModel::Electromagnetic {
            return None;
        }
        let u = if self.command { 1.0 } else { 0.0 };
        // Pulled in, the armature drops out only as the current decays (command off); open, it
        // pulls in only as the current rises (command on).
        if self.armature == self.command {
            return None;
        }
        let thr = if self.armature { p.clutch_drop_out_current } else { p.clutch_pull_in_current };
        let past = if self.armature { e0 <= thr } else { e0 >= thr };
        Some(if past { 0.0 } else { p.coil_time_constant(self.command) * libm::log((e0 - u) / (thr - u)) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clutch(command: bool, armature: bool) -> Clutch {
        Clutch { command, armature, ..Clutch::released() }
    }

    fn params(model: ClutchModel) -> ClutchParams {
        ClutchParams { clutch_model: model, ..ClutchParams::default() }
    }

    /// `e(s) = u + (e0 - u) exp(-s / tau)`: one time constant after switching on from 0 the
    /// engagement is `1 - 1/e`; the electromagnetic coil decays with its own (slower) time
    /// constant, the friction clutch's lag is symmetric.
    #[test]
    fn engagement_follows_the_first_order_lag() {
        let em = params(ClutchModel::Electromagnetic);
        let fr = params(ClutchModel::Friction);
        let (on, off) = (clutch(true, false), clutch(false, true));
        for p in [&em, &fr] {
            let e = on.engagement_after(p, 0.0, 0.02);
            assert!((e - (1.0 - libm::exp(-1f64))).abs() < 1e-15, "{e}");
            assert!((on.engagement_after(p, 0.3, 0.0) - 0.3).abs() < 1e-15);
        }
        let e = off.engagement_after(&em, 1.0, 0.03);
        assert!((e - libm::exp(-1f64)).abs() < 1e-15, "{e}");
        let e = off.engagement_after(&fr, 1.0, 0.02);
        assert!((e - libm::exp(-1f64)).abs() < 1e-15, "{e}");
    }

    /// The data-sheet times of the module docs: pull-in `tau_on ln 2` = 13.9 ms after the
    /// command from a de-energised coil (the response time), drop-out `tau_off ln 4` = 41.6 ms
    /// after it ends from full current, `tau_off ln 2` = 20.8 ms from the pull-in current (the
    /// shortest engagement). The current is at the threshold there.
    #[test]
    fn armature_switches_at_the_closed_form_times() {
        let p = params(ClutchModel::Electromagnetic);
        let pull_in = clutch(true, false).armature_switch_in(&p, 0.0).unwrap();
        assert!((pull_in - 0.02 * libm::log(2f64)).abs() < 1e-15, "{pull_in}");
        assert!((pull_in - p.clutch_response_time()).abs() < 1e-15);
        assert!((clutch(true, false).engagement_after(&p, 0.0, pull_in) - 0.5).abs() < 1e-15);
        let release = clutch(false, true).armature_switch_in(&p, 1.0).unwrap();
        assert!((release - 0.03 * libm::log(4f64)).abs() < 1e-15, "{release}");
        assert!((clutch(false, true).engagement_after(&p, 1.0, release) - 0.25).abs() < 1e-15);
        let shortest = clutch(false, true).armature_switch_in(&p, 0.5).unwrap();
        assert!((shortest - 0.03 * libm::log(2f64)).abs() < 1e-15, "{shortest}");
        // already past the threshold: now; command and armature agree: never
        assert_eq!(clutch(true, false).armature_switch_in(&p, 0.7), Some(0.0));
        assert_eq!(clutch(false, true).armature_switch_in(&p, 0.1), Some(0.0));
        assert_eq!(clutch(true, true).armature_switch_in(&p, 0.7), None);
        assert_eq!(clutch(false, false).armature_switch_in(&p, 0.7), None);
        // only the electromagnetic clutch has an armature
        assert_eq!(clutch(true, false).armature_switch_in(&params(ClutchModel::Friction), 0.0), None);
    }

    /// The friction clutch's response time is when its engagement reaches 0.5, where it
    /// starts to count as engaged.
    #[test]
    fn friction_response_time_is_half_engagement() {
        let p = params(ClutchModel::Friction);
        let t = p.clutch_response_time();
        let on = clutch(true, false);
        assert!((on.engagement_after(&p, 0.0, t) - 0.5).abs() < 1e-15);
        assert!(!Clutch { engagement: on.engagement_after(&p, 0.0, 0.99 * t), ..on }.engaged(&p));
        assert!(Clutch { engagement: on.engagement_after(&p, 0.0, 1.01 * t), ..on }.engaged(&p));
        assert_eq!(params(ClutchModel::Rigid).clutch_response_time(), 0.0);
    }

    /// Capacity `e * clutch_torque_capacity`; the electromagnetic clutch's is 0 until the
    /// armature pulls in, whatever the current.
    #[test]
    fn capacity_follows_the_engagement_and_the_armature() {
        let em = params(ClutchModel::Electromagnetic);
        let fr = params(ClutchModel::Friction);
        assert_eq!(clutch(true, false).capacity(&em, 0.9, 0.0), 0.0);
        assert_eq!(clutch(true, true).capacity(&em, 0.9, 0.0), 0.9 * 10.0);
        assert_eq!(clutch(true, false).capacity(&fr, 0.9, 0.0), 0.9 * 10.0);
        let on = clutch(true, true);
        let c = on.capacity(&em, 0.5, 0.01);
        assert!((c - on.engagement_after(&em, 0.5, 0.01) * 10.0).abs() < 1e-15 && c > 5.0, "{c}");
    }
}
