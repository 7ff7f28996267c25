//! `clutch_logic = 2`: the Sugeno logic on crank and flywheel speed (thesis 4.5.2, Figures
//! 4.18-4.19, Table 4.5; also 5.6, 6.2.2.2), with the diagonal of [`RuleTable`].

use super::sets::ClutchSets;
use super::{ClutchInputs, ClutchLogic, RuleTable};
use crate::controller::ControllerParams;
use crate::fuzzy::{AndOp, RuleBase, Sugeno, ANY};
use serde::{Deserialize, Serialize};

/// Thesis Table 4.5, `TABLE_4_5[flywheel][crank]` (true = On), as printed with rows read as
/// the flywheel speed and columns as the crank speed (module docs).
pub const TABLE_4_5: [[bool; 4]; 4] = [
    // crank:  VS     S      F      VF        flywheel:
    [false, false, true, true],  // VerySlow
    [true, false, true, true],   // Slow
    [true, true, false, true],   // Fast
    [true, true, false, false],  // VeryFast
];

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

/// The Sugeno crank logic built from `clutch_sets` and `clutch_rule_table`; it sees the crank
/// and scaled flywheel speeds moved by the hysteresis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FuzzyCrank {
    pub system: Sugeno,
}

impl ClutchLogic for FuzzyCrank {
    fn build(p: &ControllerParams) -> Self {
        FuzzyCrank { system: fuzzy_crank_system(&p.clutch_sets, &TABLE_4_5, p.clutch_rule_table) }
    }

    #[inline]
    fn decide(&mut self, x: &ClutchInputs) -> f64 {
        let (c, f) = x.speeds_with_hysteresis();
        self.system.eval(&[c - x.reference, f - x.reference, f - c])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clutch::boolean_crank::boolean_crank;
    use crate::clutch::sets::SPEED_TERMS_4_5;
    use std::f64::consts::PI;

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
}
