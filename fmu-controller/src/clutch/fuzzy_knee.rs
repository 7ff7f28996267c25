//! `clutch_logic = 3`: the Sugeno logic on knee speed, flywheel speed, tracking-error sign and
//! crank side (thesis 3.5.1.1.1, Figures 3.28-3.32, Table 3.2), with the diagonal of
//! [`RuleTable`]. It ignores the hysteresis.

use super::sets::ClutchSets;
use super::{ClutchInputs, ClutchLogic, RuleTable};
use crate::controller::ControllerParams;
use crate::fuzzy::{AndOp, RuleBase, Sugeno, ANY};
use serde::{Deserialize, Serialize};

/// A cell of Table 3.2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum KneeCell {
    Off,
    /// On if the tracking error is positive (assist needed).
    OnIfPos,
    /// On if the tracking error is negative (surplus energy, brake).
    OnIfNeg,
}

/// Thesis Table 3.2, `TABLE_3_2[knee][flywheel]`, as printed (rows knee speed, columns
/// flywheel speed). The 16 cells; every combination not "On" is an explicit Off rule
/// (consequent 0), as a Sugeno weighted average needs.
pub const TABLE_3_2: [[KneeCell; 4]; 4] = {
    use KneeCell::*;
    [
        // flywheel: Low      Med      Fast     V.Fast     knee:
        [Off, OnIfPos, OnIfPos, OnIfPos],     // Low
        [OnIfNeg, Off, OnIfPos, OnIfPos],     // Med
        [OnIfNeg, OnIfNeg, Off, OnIfPos],     // Fast
        [OnIfNeg, OnIfNeg, OnIfNeg, Off],     // V.Fast
    ]
};

/// Indices of the fuzzy-knee inputs.
pub const FK_CRANK_ANGLE: usize = 0;
pub const FK_FLYWHEEL: usize = 1;
pub const FK_RIGHT_KNEE_SPEED: usize = 2;
pub const FK_RIGHT_ERROR: usize = 3;
pub const FK_LEFT_KNEE_SPEED: usize = 4;
pub const FK_LEFT_ERROR: usize = 5;
/// Scaled flywheel speed - |right knee speed|, - |left knee speed| ([`RuleTable::Principle`]).
pub const FK_RIGHT_DIFFERENCE: usize = 6;
pub const FK_LEFT_DIFFERENCE: usize = 7;

/// The chapter-3 scenario-I Sugeno logic (Figure 3.28) for both legs in one system: inputs
/// crank angle (Right/Left PI-shaped sets select the leg, the thesis's "crank angle is used
/// to differentiate between" the two engagement blocks), scaled flywheel speed, and per
/// leg |knee speed| and tracking error (knee angle - reference, rad; positive = behind in
/// push, assist needed), and per leg the difference scaled flywheel speed - |knee speed|.
/// For each side, knee set, flywheel set and error sign one rule (2 x 4 x 4 x 2 = 64),
/// consequent On (1) where `table` says so for that error sign, else Off (0). With
/// [`RuleTable::Principle`] each diagonal cell (knee and flywheel in the same set) and each
/// On cell is two rules on that leg's difference: On if the error is positive and the
/// flywheel faster, or negative and the flywheel slower (what Table 3.2's off-diagonal cells
/// say). Product AND, weighted average.
pub fn fuzzy_knee_system(sets: &ClutchSets, table: &[[KneeCell; 4]; 4], rules: RuleTable) -> Sugeno {
    let speeds = sets.knee_speed_sets();
    let diff = sets.difference_sets();
    let inputs = [sets.side_sets(), speeds, speeds, sets.error_sets(), speeds, sets.error_sets(), diff, diff];
    let mut base = RuleBase::new(&inputs, AndOp::Product);
    for side in 0..2u8 {
        for (k, row) in table.iter().enumerate() {
            for (f, &cell) in row.iter().enumerate() {
                for err in 0..2u8 {
                    let on = match cell {
                        KneeCell::Off => false,
                        KneeCell::OnIfPos => err == 1,
                        KneeCell::OnIfNeg => err == 0,
                    };
                    // The principle: diagonal cells, and On cells, by the difference's sign.
                    let by_difference = rules == RuleTable::Principle && (k == f || on);
                    let diffs: &[(u8, bool)] = if by_difference { &[(0, err == 0), (1, err == 1)] } else { &[(ANY, on)] };
                    for &(d, on) in diffs {
                        let (kr, er, kl, el, dr, dl) =
                            if side == 0 { (k as u8, err, ANY, ANY, d, ANY) } else { (ANY, ANY, k as u8, err, ANY, d) };
                        base.add_rule(&[side, f as u8, kr, er, kl, el, dr, dl], on as u8, 2).expect("the rules fit");
                    }
                }
            }
        }
    }
    Sugeno::new(base, &[0.0, 1.0])
}

/// The Sugeno knee logic built from `clutch_sets` and `clutch_rule_table`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FuzzyKnee {
    pub system: Sugeno,
}

impl ClutchLogic for FuzzyKnee {
    fn build(p: &ControllerParams) -> Self {
        FuzzyKnee { system: fuzzy_knee_system(&p.clutch_sets, &TABLE_3_2, p.clutch_rule_table) }
    }

    #[inline]
    fn decide(&mut self, x: &ClutchInputs) -> f64 {
        let fly = x.flywheel_speed;
        let mut v = [0.0; 8];
        v[FK_CRANK_ANGLE] = x.crank_angle;
        v[FK_FLYWHEEL] = fly;
        v[FK_RIGHT_KNEE_SPEED] = x.knee_speed[0].abs();
        v[FK_RIGHT_ERROR] = x.tracking_error[0];
        v[FK_LEFT_KNEE_SPEED] = x.knee_speed[1].abs();
        v[FK_LEFT_ERROR] = x.tracking_error[1];
        v[FK_RIGHT_DIFFERENCE] = fly - x.knee_speed[0].abs();
        v[FK_LEFT_DIFFERENCE] = fly - x.knee_speed[1].abs();
        self.system.eval(&v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn fuzzy_knee_reproduces_table_3_2_at_set_centres() {
        let sets = ClutchSets::default();
        let sys = fuzzy_knee_system(&sets, &TABLE_3_2, RuleTable::Printed);
        let speeds = sets.knee_speed_sets();
        let w = sets.knee_error_width;
        for (side, angle) in [(0usize, sets.knee_right_centre), (1, sets.knee_right_centre + PI)] {
            for (k, row) in TABLE_3_2.iter().enumerate() {
                for (f, &cell) in row.iter().enumerate() {
                    for (err, e) in [(0u8, -2.0 * w), (1, 2.0 * w)] {
                        let mut x = [0.0; 8];
                        x[FK_CRANK_ANGLE] = angle;
                        x[FK_FLYWHEEL] = speeds.sets[f].centre();
                        // The selected leg at the set centre; the other leg's inputs are
                        // set to the opposite case to show they are ignored.
                        let (ks, es, ko, eo) = if side == 0 {
                            (FK_RIGHT_KNEE_SPEED, FK_RIGHT_ERROR, FK_LEFT_KNEE_SPEED, FK_LEFT_ERROR)
                        } else {
                            (FK_LEFT_KNEE_SPEED, FK_LEFT_ERROR, FK_RIGHT_KNEE_SPEED, FK_RIGHT_ERROR)
                        };
                        x[ks] = speeds.sets[k].centre();
                        x[es] = e;
                        x[ko] = speeds.sets[(k + 2) % 4].centre();
                        x[eo] = -e;
                        let on = match cell {
                            KneeCell::Off => false,
                            KneeCell::OnIfPos => err == 1,
                            KneeCell::OnIfNeg => err == 0,
                        };
                        let d = sys.eval(&x);
                        if on {
                            assert!(d > 0.75, "side {side} knee {k} fly {f} err {err}: {d}");
                        } else {
                            assert!(d < 0.25, "side {side} knee {k} fly {f} err {err}: {d}");
                        }
                    }
                }
            }
        }
        // Negative knee speeds (extension) are compared by magnitude by the caller; the
        // flywheel-vs-knee ordering also holds off centre.
        let mut x = [0.0; 8];
        x[FK_CRANK_ANGLE] = sets.knee_right_centre;
        x[FK_FLYWHEEL] = 5.0;
        x[FK_RIGHT_KNEE_SPEED] = 1.0;
        x[FK_RIGHT_ERROR] = 1.0;
        assert!(sys.eval(&x) > 0.9);
        x[FK_RIGHT_ERROR] = -1.0;
        assert!(sys.eval(&x) < 0.1);
    }

    /// The knee logic with the principle's diagonal engages, for the leg the crank angle
    /// selects, exactly when the tracking error asks for assistance (positive) and the
    /// flywheel is faster than the knee, or for braking (negative) and it is slower;
    /// everywhere on a grid of knee and flywheel speeds 0..6 rad/s, away from equal speeds.
    #[test]
    fn knee_logic_follows_the_principle_everywhere() {
        let sets = ClutchSets::default();
        let sys = fuzzy_knee_system(&sets, &TABLE_3_2, RuleTable::Principle);
        let printed = fuzzy_knee_system(&sets, &TABLE_3_2, RuleTable::Printed);
        let mut printed_wrong = 0;
        for (angle, right) in [(sets.knee_right_centre, true), (sets.knee_right_centre + PI, false)] {
            for ki in 0..=60 {
                for fi in 0..=60 {
                    let (k, f) = (ki as f64 * 0.1, fi as f64 * 0.1);
                    if (f - k).abs() < 0.3 {
                        continue;
                    }
                    for e in [-0.2, 0.2] {
                        let mut x = [0.0; 8];
                        x[FK_CRANK_ANGLE] = angle;
                        x[FK_FLYWHEEL] = f;
                        let (ks, es, ds) = if right {
                            (FK_RIGHT_KNEE_SPEED, FK_RIGHT_ERROR, FK_RIGHT_DIFFERENCE)
                        } else {
                            (FK_LEFT_KNEE_SPEED, FK_LEFT_ERROR, FK_LEFT_DIFFERENCE)
                        };
                        x[ks] = k;
                        x[es] = e;
                        x[ds] = f - k;
                        let want = (e > 0.0 && f > k) || (e < 0.0 && f < k);
                        let d = sys.eval(&x);
                        assert_eq!(d > 0.5, want, "{d}: right {right} knee {k} flywheel {f} error {e}");
                        if (printed.eval(&x) > 0.5) != want {
                            printed_wrong += 1;
                        }
                    }
                }
            }
        }
        assert!(printed_wrong > 100, "the printed Table 3.2 disagrees on its diagonal ({printed_wrong} points)");
    }
}
