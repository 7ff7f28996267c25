//! The membership sets of the Sugeno clutch logics ([`ClutchSets`]), shared by
//! [`super::fuzzy_crank`] and [`super::fuzzy_knee`].

use crate::fuzzy::{sigma_for_half_overlap, FuzzyInput, Mf};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Speed terms, as set indices: VerySlow, Slow, Fast, VeryFast (Table 4.5) =
/// Low, Med, Fast, V.Fast (Table 3.2).
pub const SPEED_TERMS_4_5: [&str; 4] = ["VerySlow", "Slow", "Fast", "VeryFast"];
pub const SPEED_TERMS_3_2: [&str; 4] = ["Low", "Med", "Fast", "V.Fast"];

/// Membership-function parameters of the clutch logics (Figures 3.29-3.32, 4.19, 6.6 are
/// not reproduced in the text; these are the documented choices).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClutchSets {
    /// Fuzzy crank logic: distance between neighbouring set centres (rad/s). The four
    /// modified-Gaussian sets VerySlow, Slow, Fast, VeryFast are centred at
    /// reference + (-1.5, -0.5, 0.5, 1.5) * spacing, each Gaussian flank with the sigma
    /// that makes neighbours cross at 0.5 (50 % overlap); VerySlow and VeryFast are open
    /// shoulders. Default 5 rpm.
    pub spacing: f64,
    /// Fuzzy knee logic: the four Gaussian sets Low..V.Fast are equally spaced over
    /// [0, speed_max] (rad/s) with 50 % overlap; |knee speed| and the scaled flywheel
    /// speed are saturated into that range. Default 6 rad/s.
    pub knee_speed_max: f64,
    /// Fuzzy knee logic: the PI-shaped error sets Neg and Pos cross at 0.5 at zero error
    /// and are fully on beyond -/+ this (rad). Default 2 deg.
    pub knee_error_width: f64,
    /// Fuzzy knee logic: centre of the PI-shaped Right set on the crank angle (rad); Left
    /// is centred 180 deg later. Each is 1 over +-45 deg about its centre and falls to 0 at
    /// +-135 deg, so they cross at 0.5 90 deg from each centre (50 % overlap). Default
    /// 90 deg (right pedal at the top, mid-push).
    pub knee_right_centre: f64,
}

impl Default for ClutchSets {
    /// The declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::controller::ControllerParams::default().clutch_sets
    }
}

impl ClutchSets {
    /// The Right set's centre lies in [0, 2 pi) (its declared range includes 2 pi, the same
    /// angle); the other ranges are declared in [`crate::fmu`] and checked by the FMI glue.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.knee_right_centre.is_finite() && (0.0..TAU).contains(&self.knee_right_centre)) {
            return Err(format!(
                "knee_logic_right_centre = {} rad is outside [0, 2 pi)",
                self.knee_right_centre
            ));
        }
        Ok(())
    }

    /// The four crank/flywheel sets on speed relative to the reference (rad/s).
    pub fn crank_speed_sets(&self) -> FuzzyInput {
        let d = self.spacing;
        let s = sigma_for_half_overlap(d);
        let c = [-1.5 * d, -0.5 * d, 0.5 * d, 1.5 * d];
        FuzzyInput::new(
            &[
                Mf::ModifiedGaussian { left_sigma: s, left_centre: f64::NEG_INFINITY, right_sigma: s, right_centre: c[0] },
                Mf::ModifiedGaussian { left_sigma: s, left_centre: c[1], right_sigma: s, right_centre: c[1] },
                Mf::ModifiedGaussian { left_sigma: s, left_centre: c[2], right_sigma: s, right_centre: c[2] },
                Mf::ModifiedGaussian { left_sigma: s, left_centre: c[3], right_sigma: s, right_centre: f64::INFINITY },
            ],
            f64::NEG_INFINITY,
            f64::INFINITY,
        )
    }

    /// Neg / Pos on a speed difference (rad/s): PI-shaped, crossing at 0.5 at 0, full beyond
    /// -/+ half the crank set spacing.
    pub fn difference_sets(&self) -> FuzzyInput {
        neg_pos(0.5 * self.spacing)
    }

    pub fn knee_speed_sets(&self) -> FuzzyInput {
        FuzzyInput::gaussian_partition(4, 0.0, self.knee_speed_max)
    }

    /// Neg / Pos on the tracking error (rad): crossing at 0.5 at 0, full beyond -/+
    /// `knee_error_width`.
    pub fn error_sets(&self) -> FuzzyInput {
        neg_pos(self.knee_error_width)
    }

    pub fn side_sets(&self) -> FuzzyInput {
        let q = 45.0f64.to_radians();
        let pi_set = |c: f64| Mf::PiShaped { a: c - 3.0 * q, b: c - q, c: c + q, d: c + 3.0 * q };
        FuzzyInput::new(
            &[pi_set(self.knee_right_centre), pi_set(self.knee_right_centre + PI)],
            f64::NEG_INFINITY,
            f64::INFINITY,
        )
        .periodic(TAU)
    }
}

/// Two PI-shaped sets Neg and Pos on the real line, crossing at 0.5 at 0 and full beyond -/+ `w`.
fn neg_pos(w: f64) -> FuzzyInput {
    let inf = f64::INFINITY;
    FuzzyInput::new(&[Mf::PiShaped { a: -inf, b: -inf, c: -w, d: w }, Mf::PiShaped { a: -w, b: w, c: inf, d: inf }], -inf, inf)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn crank_sets_overlap_by_half() {
        let s = ClutchSets::default();
        let v = s.crank_speed_sets();
        let mut mu = [0.0; crate::fuzzy::MAX_SETS];
        for k in 0..3 {
            let mid = (-1.0 + k as f64) * s.spacing;
            v.fuzzify(mid, &mut mu);
            assert_abs_diff_eq!(mu[k], 0.5, epsilon = 1e-12);
            assert_abs_diff_eq!(mu[k + 1], 0.5, epsilon = 1e-12);
        }
        // Shoulders stay at 1 far out.
        v.fuzzify(-100.0, &mut mu);
        assert_eq!(mu[0], 1.0);
        v.fuzzify(100.0, &mut mu);
        assert_eq!(mu[3], 1.0);
        // Knee-logic speed and side sets too.
        let k = s.knee_speed_sets();
        k.fuzzify(1.0, &mut mu);
        assert_abs_diff_eq!(mu[0], 0.5, epsilon = 1e-12);
        assert_abs_diff_eq!(mu[1], 0.5, epsilon = 1e-12);
        let e = s.error_sets();
        e.fuzzify(0.0, &mut mu);
        assert_abs_diff_eq!(mu[0], 0.5, epsilon = 1e-12);
        assert_abs_diff_eq!(mu[1], 0.5, epsilon = 1e-12);
        let side = s.side_sets();
        for deg in [0.0f64, 180.0, 360.0] {
            side.fuzzify(deg.to_radians(), &mut mu);
            assert_abs_diff_eq!(mu[0], 0.5, epsilon = 1e-12);
            assert_abs_diff_eq!(mu[1], 0.5, epsilon = 1e-12);
        }
        side.fuzzify(90f64.to_radians(), &mut mu);
        assert_eq!((mu[0], mu[1]), (1.0, 0.0));
        side.fuzzify(270f64.to_radians(), &mut mu);
        assert_eq!((mu[0], mu[1]), (0.0, 1.0));
    }
}
