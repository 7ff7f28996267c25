//! Flywheel clutch engagement logic (thesis sections 3.5.1.1, 4.5.2, 5.4.1, 5.6, 6.2.2.2;
//! Tables 3.2 and 4.5; Figures 3.28-3.32, 3.38, 4.18-4.19, 5.28).
//!
//! Every logic returns a decision value in [0, 1]; the controller compares it with
//! `clutch_threshold`. The flywheel speed is multiplied by FAVSF (K5, chapter 5) before any
//! comparison.
//!
//! ## Reading of the printed tables
//! Both tables print a split header cell, "Crank Vel / Fly Vel" (Table 4.5) and
//! "Flywheel Knee Ang Vel" (Table 3.2). Read with the first name labelling the columns and
//! the second the rows, both tables agree exactly with the thesis's own prose ("engage when
//! the crank is above the reference and the flywheel slower, or below the reference and
//! the flywheel faster"; Table 3.2: "On if Err=Pos" exactly where the flywheel is faster
//! than the knee). Read the other way, Table 4.5 contradicts the prose in four cells
//! (e.g. crank VerySlow, flywheel Slow = Off although the flywheel could assist). So:
//! Table 4.5 rows = flywheel speed, columns = crank speed; Table 3.2 rows = knee speed,
//! columns = flywheel speed. With that reading Table 4.5 is the Boolean rule with the
//! reference between the Slow and Fast sets, so the crank and flywheel sets are placed
//! relative to the cadence reference (see [`ClutchSets`]).
//!
//! ## The diagonal: printed tables and the thesis's principle
//! Both tables put Off on their diagonal (crank and flywheel, or knee and flywheel, in the
//! same set), although the thesis's stated principle (the text before Table 4.5) is to assist
//! whenever the crank is below the reference and the flywheel faster, and to brake whenever
//! the crank is above it and the flywheel slower. Four coarse sets cannot tell a flywheel at
//! 30 rpm from a crank at 2 rpm: both are VerySlow, so the printed table never lets the
//! flywheel help a crank that is stalling (a 1200 s session with T_fat = 4 s stalls this
//! way). [`RuleTable::Principle`] (the default, `clutch_rule_table = 1`) keeps every printed
//! off-diagonal cell and decides the diagonal cells by the sign of the speed difference
//! (flywheel - crank, or flywheel - |knee speed|), through two PI-shaped sets Neg and Pos that
//! cross at 0.5 at equal speeds (full beyond -/+ half the set spacing). With it the logic
//! engages exactly where the principle says, everywhere in the speed plane (tests below);
//! [`RuleTable::Printed`] (`clutch_rule_table = 0`) is the tables as printed. At equal speeds
//! (a locked clutch) the diagonal decides 0.5, so the clutch releases, as the principle asks
//! (the energy exchange is over).

use crate::fuzzy::{sigma_for_half_overlap, AndOp, FuzzyInput, Mf, RuleBase, Sugeno, ANY};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

fmi2_export::modes! {
    /// `clutch_logic` parameter values.
    #[derive(Serialize, Deserialize)]
    pub enum ClutchLogic {
        /// no logic, the clutch stays released
        Off = 0 => "off",
        /// Boolean logic on crank and flywheel speed, ch. 3 scenario II, ch. 5
        BooleanCrank = 1 => "boolean_crank",
        /// Sugeno logic on crank and flywheel speed, Table 4.5 (ch. 4, 5.6, 6)
        FuzzyCrank = 2 => "fuzzy_crank",
        /// Sugeno logic on knee speed, flywheel speed, tracking-error sign and crank side, Table 3.2 (ch. 3 scenario I)
        FuzzyKnee = 3 => "fuzzy_knee",
    }
}

fmi2_export::modes! {
    /// `clutch_rule_table` values: the diagonal of Tables 4.5 and 3.2 (module docs).
    #[derive(Serialize, Deserialize)]
    pub enum RuleTable {
        /// Off on the diagonal, as printed
        Printed = 0 => "printed",
        /// decided by the sign of the speed difference (the thesis's principle: assist when the crank is slow and the flywheel faster, brake when fast and the flywheel slower)
        Principle = 1 => "principle",
    }
}

/// Speed terms, as set indices: VerySlow, Slow, Fast, VeryFast (Table 4.5) =
/// Low, Med, Fast, V.Fast (Table 3.2).
pub const SPEED_TERMS_4_5: [&str; 4] = ["VerySlow", "Slow", "Fast", "VeryFast"];
pub const SPEED_TERMS_3_2: [&str; 4] = ["Low", "Med", "Fast", "V.Fast"];

/// Thesis Table 4.5, `TABLE_4_5[flywheel][crank]` (true = On), as printed with rows read as
/// the flywheel speed and columns as the crank speed (module docs).
pub const TABLE_4_5: [[bool; 4]; 4] = [
    // crank:  VS     S      F      VF        flywheel:
    [false, false, true, true],  // VerySlow
    [true, false, true, true],   // Slow
    [true, true, false, true],   // Fast
    [true, true, false, false],  // VeryFast
];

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

/// Chapter 3 scenario II / chapter 5 Boolean logic (Figure 3.38): engage when the crank is
/// above the reference and the scaled flywheel slower than the crank (brake), or the crank
/// below the reference and the scaled flywheel faster (assist). Returns 1 or 0.
#[inline]
pub fn boolean_crank(crank_speed: f64, flywheel_scaled: f64, reference: f64) -> f64 {
    let brake = crank_speed > reference && flywheel_scaled < crank_speed;
    let assist = crank_speed < reference && flywheel_scaled > crank_speed;
    if brake || assist {
        1.0
    } else {
        0.0
    }
}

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
        let w = 0.5 * self.spacing;
        let inf = f64::INFINITY;
        FuzzyInput::new(
            &[Mf::PiShaped { a: -inf, b: -inf, c: -w, d: w }, Mf::PiShaped { a: -w, b: w, c: inf, d: inf }],
            -inf,
            inf,
        )
    }

    pub fn knee_speed_sets(&self) -> FuzzyInput {
        FuzzyInput::gaussian_partition(4, 0.0, self.knee_speed_max)
    }

    pub fn error_sets(&self) -> FuzzyInput {
        let w = self.knee_error_width;
        let inf = f64::INFINITY;
        FuzzyInput::new(
            &[Mf::PiShaped { a: -inf, b: -inf, c: -w, d: w }, Mf::PiShaped { a: -w, b: w, c: inf, d: inf }],
            -inf,
            inf,
        )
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

/// Indices of the fuzzy-crank inputs.
pub const FC_CRANK: usize = 0;
pub const FC_FLYWHEEL: usize = 1;
/// Scaled flywheel speed - crank speed (used by [`RuleTable::Principle`]).
pub const FC_DIFFERENCE: usize = 2;

/// The chapter-4 Sugeno logic: inputs (crank speed - reference, scaled flywheel speed -
/// reference, scaled flywheel speed - crank speed), four modified-Gaussian sets on each
/// speed, the 16 cells of `table` (`table[flywheel][crank]`), consequents Off = 0 and On = 1,
/// product AND, weighted average (eq. A.9). With [`RuleTable::Principle`] each diagonal cell
/// is two rules on the difference: below the reference (VerySlow, Slow) On if the flywheel
/// is faster, above it (Fast, VeryFast) On if it is slower; printed, the difference is unused.
pub fn fuzzy_crank_system(sets: &ClutchSets, table: &[[bool; 4]; 4], rules: RuleTable) -> Sugeno {
    let v = sets.crank_speed_sets();
    let mut base = RuleBase::new(&[v, v, sets.difference_sets()], AndOp::Product);
    for (f, row) in table.iter().enumerate() {
        for (c, &on) in row.iter().enumerate() {
            if rules == RuleTable::Principle && (on || c == f) {
                // Assist below the reference (VerySlow, Slow) needs a faster flywheel, brake
                // above it a slower one.
                let below = c < 2;
                for (d, flywheel_faster) in [(0u8, false), (1, true)] {
                    base.add_rule(&[c as u8, f as u8, d], (below == flywheel_faster) as u8, 2).expect("30 rules fit");
                }
            } else {
                base.add_rule(&[c as u8, f as u8, ANY], on as u8, 2).expect("30 rules fit");
            }
        }
    }
    Sugeno::new(base, &[0.0, 1.0])
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn boolean_truth_table_four_quadrants() {
        let r = 3.665;
        // crank above reference x flywheel slower / faster
        assert_eq!(boolean_crank(r + 0.5, r, r), 1.0); // above, slower: brake
        assert_eq!(boolean_crank(r + 0.5, r + 1.0, r), 0.0); // above, faster: no
        assert_eq!(boolean_crank(r - 0.5, r - 1.0, r), 0.0); // below, slower: no
        assert_eq!(boolean_crank(r - 0.5, r, r), 1.0); // below, faster: assist
        // Equal speeds (locked rigid clutch) or crank at the reference: release.
        assert_eq!(boolean_crank(r + 0.5, r + 0.5, r), 0.0);
        assert_eq!(boolean_crank(r, 0.0, r), 0.0);
    }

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

    #[test]
    fn table_4_5_agrees_with_the_boolean_rule() {
        // Crank sets VS, S lie below the reference, F, VF above; compare set orders.
        for (f, row) in TABLE_4_5.iter().enumerate() {
            for (c, &on) in row.iter().enumerate() {
                let above = c >= 2;
                let expect = (above && f < c) || (!above && f > c);
                assert_eq!(on, expect, "flywheel {f} crank {c}");
            }
        }
    }

    #[test]
    fn fuzzy_crank_reproduces_table_4_5_at_set_centres() {
        let sets = ClutchSets::default();
        let sys = fuzzy_crank_system(&sets, &TABLE_4_5, RuleTable::Printed);
        let v = sets.crank_speed_sets();
        for (f, row) in TABLE_4_5.iter().enumerate() {
            for (c, &on) in row.iter().enumerate() {
                let x = [v.sets[c].centre(), v.sets[f].centre(), v.sets[f].centre() - v.sets[c].centre()];
                let d = sys.eval(&x);
                if on {
                    assert!(d > 0.75, "{} crank / {} flywheel: {d}", SPEED_TERMS_4_5[c], SPEED_TERMS_4_5[f]);
                } else {
                    assert!(d < 0.25, "{} crank / {} flywheel: {d}", SPEED_TERMS_4_5[c], SPEED_TERMS_4_5[f]);
                }
            }
        }
    }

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

    /// The principle, for a crank at `c` and a (scaled) flywheel at `f` against `r`: assist
    /// when the crank is slow and the flywheel faster, brake when the crank is fast and the
    /// flywheel slower.
    fn principle(c: f64, f: f64, r: f64) -> bool {
        (c < r && f > c) || (c > r && f < c)
    }

    /// Every region of the speed plane: crank 0..70 rpm, flywheel 0..100 rpm (referred and
    /// scaled) against a 35 rpm reference, on a 0.5 rpm grid, away from the boundaries
    /// (1 rpm from the reference and from equal speeds). The Boolean logic and the Sugeno
    /// crank logic with the principle's diagonal agree with the principle everywhere; the
    /// printed Table 4.5 does not (its VerySlow/VerySlow blind spot is shown).
    #[test]
    fn crank_logics_follow_the_principle_everywhere_in_the_speed_plane() {
        let rpm = PI / 30.0;
        let r = 35.0 * rpm;
        let sets = ClutchSets::default();
        let sugeno = fuzzy_crank_system(&sets, &TABLE_4_5, RuleTable::Principle);
        let printed = fuzzy_crank_system(&sets, &TABLE_4_5, RuleTable::Printed);
        let (mut checked, mut printed_wrong) = (0, 0);
        for ci in 0..=140 {
            for fi in 0..=200 {
                let (c, f) = (ci as f64 * 0.5 * rpm, fi as f64 * 0.5 * rpm);
                if (c - r).abs() < 1.0 * rpm || (f - c).abs() < 1.0 * rpm {
                    continue;
                }
                let want = principle(c, f, r);
                assert_eq!(boolean_crank(c, f, r) > 0.5, want, "Boolean at crank {} rpm, flywheel {} rpm", c / rpm, f / rpm);
                let d = sugeno.eval(&[c - r, f - r, f - c]);
                assert_eq!(d > 0.5, want, "Sugeno {d} at crank {} rpm, flywheel {} rpm", c / rpm, f / rpm);
                if (printed.eval(&[c - r, f - r, f - c]) > 0.5) != want {
                    printed_wrong += 1;
                }
                checked += 1;
            }
        }
        assert!(checked > 20000, "{checked}");
        // The printed table: a crank at 2 rpm and a flywheel at 20 rpm (scaled) are both
        // VerySlow: Off, although the flywheel could assist.
        assert!(printed.eval(&[2.0 * rpm - r, 20.0 * rpm - r, 18.0 * rpm]) < 0.01);
        assert!(sugeno.eval(&[2.0 * rpm - r, 20.0 * rpm - r, 18.0 * rpm]) > 0.99);
        assert!(printed_wrong > 1000, "the printed table disagrees in {printed_wrong} points");
        // Equal speeds (a locked clutch): at most 0.5, the clutch releases.
        for ci in 0..=140 {
            let x = ci as f64 * 0.5 * rpm;
            assert!(sugeno.eval(&[x - r, x - r, 0.0]) <= 0.5 + 1e-12, "locked at {} rpm", x / rpm);
        }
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
