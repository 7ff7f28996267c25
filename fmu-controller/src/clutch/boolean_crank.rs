//! `clutch_logic = 1`: the Boolean logic on crank and flywheel speed (thesis 3.5.1.1.2,
//! Figure 3.38; 5.4.1).

use super::{ClutchInputs, ClutchLogic};
use crate::controller::ControllerParams;
use serde::{Deserialize, Serialize};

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

/// The Boolean logic on the crank and scaled flywheel speeds moved by the hysteresis; no state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BooleanCrank;

impl ClutchLogic for BooleanCrank {
    fn build(_p: &ControllerParams) -> Self {
        BooleanCrank
    }

    #[inline]
    fn decide(&mut self, x: &ClutchInputs) -> f64 {
        let (c, f) = x.speeds_with_hysteresis();
        boolean_crank(c, f, x.reference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
