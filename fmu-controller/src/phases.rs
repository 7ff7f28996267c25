//! Stimulation phases on each leg's own crank angle (thesis sections 3.2 and 4.5.1,
//! Figures 3.3-3.5 and 4.17; Massoud 2007): push, optional resist, rest otherwise.
//!
//! The right leg's own angle is the crank angle theta, the left leg's theta + pi (thesis 3.3.1:
//! the same phases with a 180 deg shift; docs/design.md, section "Frame and angle zeros"), so
//! the same window means the same thing for both legs and the left leg's phases are the
//! right's shifted by 180 deg. A window [start, end) is half-open; when start > end it
//! wraps through 0 (360 deg): angle >= start or angle < end.

use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Wrap an angle into [0, 2 pi).
#[inline]
pub fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(TAU);
    // rem_euclid can return TAU itself for tiny negative inputs.
    if a >= TAU {
        0.0
    } else {
        a
    }
}

/// Right leg 0, left leg 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Leg {
    Right = 0,
    Left = 1,
}

/// The leg's own crank angle in [0, 2 pi).
#[inline]
pub fn own_angle(crank_angle: f64, leg: Leg) -> f64 {
    match leg {
        Leg::Right => wrap(crank_angle),
        Leg::Left => wrap(crank_angle + PI),
    }
}

/// A phase, encoded as the `right_phase` / `left_phase` outputs encode it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Phase {
    #[default]
    Rest = 0,
    Push = 1,
    Resist = 2,
}

/// An angular window [start, end) on a leg's own crank angle (rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Window {
    pub start: f64,
    pub end: f64,
}

impl Window {
    pub fn deg(start: f64, end: f64) -> Self {
        Window { start: start.to_radians(), end: end.to_radians() }
    }

    /// Checks: both ends in [0, 2 pi), non-zero length. `name` is the parameter prefix.
    pub fn validate(&self, name: &str) -> Result<(), String> {
        for (end, v) in [("start", self.start), ("end", self.end)] {
            if !(v.is_finite() && (0.0..TAU).contains(&v)) {
                return Err(format!(
                    "{name}_{end} = {v} rad ({:.4} deg) is outside [0, 2 pi) rad = [0, 360) deg",
                    v.to_degrees()
                ));
            }
        }
        if self.start == self.end {
            return Err(format!(
                "{name}_start = {name}_end = {} rad ({:.4} deg): the {name} window has zero length",
                self.start,
                self.start.to_degrees()
            ));
        }
        Ok(())
    }

    /// Whether the (wrapped) angle lies in the window.
    #[inline]
    pub fn contains(&self, angle: f64) -> bool {
        if self.start < self.end {
            angle >= self.start && angle < self.end
        } else {
            angle >= self.start || angle < self.end
        }
    }

    /// Length in rad (accounting for wrap).
    pub fn length(&self) -> f64 {
        wrap(self.end - self.start)
    }

    /// Whether two windows share any angle.
    pub fn overlaps(&self, other: &Window) -> bool {
        self.contains(other.start) || other.contains(self.start)
    }
}

/// Push and optional resist windows, the same for both legs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhasePlan {
    pub push: Window,
    pub resist: Option<Window>,
}

impl PhasePlan {
    pub fn validate(&self) -> Result<(), String> {
        self.push.validate("push")?;
        if let Some(r) = &self.resist {
            r.validate("resist")?;
            if r.overlaps(&self.push) {
                return Err(format!(
                    "resist window [{:.4}, {:.4}) deg overlaps the push window [{:.4}, {:.4}) deg of the same leg",
                    r.start.to_degrees(),
                    r.end.to_degrees(),
                    self.push.start.to_degrees(),
                    self.push.end.to_degrees()
                ));
            }
        }
        Ok(())
    }

    /// The phase of a leg whose own crank angle is `own` (wrapped).
    #[inline]
    pub fn phase(&self, own: f64) -> Phase {
        if self.push.contains(own) {
            Phase::Push
        } else if matches!(&self.resist, Some(r) if r.contains(own)) {
            Phase::Resist
        } else {
            Phase::Rest
        }
    }

    /// Phase of `leg` at crank angle `crank_angle` (any value, wrapped here).
    #[inline]
    pub fn leg_phase(&self, crank_angle: f64, leg: Leg) -> Phase {
        self.phase(own_angle(crank_angle, leg))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STEPS: usize = 36_000; // 0.01 deg

    /// Samples at the middle of each 0.01 deg cell, so none sits on a window edge.
    fn sweep(plan: &PhasePlan, leg: Leg) -> Vec<Phase> {
        (0..STEPS).map(|k| plan.leg_phase(((k as f64 + 0.5) * 0.01).to_radians(), leg)).collect()
    }

    fn count(v: &[Phase], p: Phase) -> usize {
        v.iter().filter(|&&x| x == p).count()
    }

    #[test]
    fn push_exactly_over_window_each_leg_and_left_is_right_shifted_180() {
        let plan = PhasePlan { push: Window::deg(10.0, 122.0), resist: Some(Window::deg(300.0, 350.0)) };
        plan.validate().unwrap();
        let right = sweep(&plan, Leg::Right);
        let left = sweep(&plan, Leg::Left);
        for k in 0..STEPS {
            let deg = (k as f64 + 0.5) * 0.01;
            let expect_push = (1_000..12_200).contains(&k);
            let expect_resist = (30_000..35_000).contains(&k);
            let e = if expect_push { Phase::Push } else if expect_resist { Phase::Resist } else { Phase::Rest };
            assert_eq!(right[k], e, "right at {deg} deg");
            // Left at crank angle theta equals right at theta + 180 deg.
            assert_eq!(left[k], right[(k + STEPS / 2) % STEPS], "left at {deg} deg");
        }
        assert_eq!(count(&right, Phase::Push), 11_200);
        assert_eq!(count(&left, Phase::Push), 11_200);
        assert_eq!(count(&right, Phase::Resist), 5_000);
        // Left push spans crank angles [190, 302) deg.
        assert_eq!(left[19_000], Phase::Push);
        assert_eq!(left[18_999], Phase::Rest);
        assert_eq!(left[30_199], Phase::Push);
        assert_eq!(left[30_200], Phase::Rest);
    }

    #[test]
    fn window_wrapping_through_360() {
        let plan = PhasePlan { push: Window::deg(330.0, 40.0), resist: None };
        plan.validate().unwrap();
        let right = sweep(&plan, Leg::Right);
        assert_eq!(count(&right, Phase::Push), 7_000);
        for k in 0..STEPS {
            assert_eq!(right[k] == Phase::Push, !(4_000..33_000).contains(&k), "at cell {k}");
        }
        assert!((plan.push.length().to_degrees() - 70.0).abs() < 1e-9);
        // Unwrapped and negative crank angles are wrapped first.
        assert_eq!(plan.leg_phase((350.0f64 + 720.0).to_radians(), Leg::Right), Phase::Push);
        assert_eq!(plan.leg_phase((-10.0f64).to_radians(), Leg::Right), Phase::Push);
        assert_eq!(plan.leg_phase((160.0f64).to_radians(), Leg::Left), Phase::Push);
    }

    #[test]
    fn invalid_windows() {
        assert!(Window::deg(10.0, 10.0).validate("push").unwrap_err().contains("zero length"));
        assert!(Window::deg(-5.0, 10.0).validate("push").unwrap_err().contains("push_start"));
        assert!(Window::deg(10.0, 360.0).validate("push").unwrap_err().contains("push_end"));
        let plan = PhasePlan { push: Window::deg(10.0, 122.0), resist: Some(Window::deg(100.0, 200.0)) };
        assert!(plan.validate().unwrap_err().contains("overlaps"));
        let plan = PhasePlan { push: Window::deg(300.0, 20.0), resist: Some(Window::deg(10.0, 200.0)) };
        assert!(plan.validate().is_err());
    }
}
