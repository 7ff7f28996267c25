//! `clutch_logic = 0`: no logic. The clutch stays released and `clutch_active` reads false: the
//! thesis's runs without the assist mechanism (e.g. 4.5.1), the baseline without a flywheel
//! ([`super::always`] is the one with a fixed flywheel).

use super::{ClutchInputs, ClutchLogic};
use crate::controller::ControllerParams;
use serde::{Deserialize, Serialize};

/// No logic: decision 0, never active.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Off;

impl ClutchLogic for Off {
    fn build(_p: &ControllerParams) -> Self {
        Off
    }

    fn acts(&self) -> bool {
        false
    }

    #[inline]
    fn decide(&mut self, _x: &ClutchInputs) -> f64 {
        0.0
    }
}
