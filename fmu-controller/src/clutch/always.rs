//! `clutch_logic = 4`: the clutch engaged from `clutch_activation_time` on, whatever the
//! speeds: a fixed flywheel, as on a conventional cycling ergometer (thesis 5.2: "a cycling
//! ergometer, equipped with a fixed flywheel"). The baseline a clutch logic has to beat; with
//! `clutch_logic = 0` (or the flywheel disabled in `fes_bike`) the other one, no flywheel.

use super::{ClutchInputs, ClutchLogic};
use crate::controller::ControllerParams;
use serde::{Deserialize, Serialize};

/// Decision 1 at every tick (above any `clutch_threshold`, which is below 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Always;

impl ClutchLogic for Always {
    fn build(_p: &ControllerParams) -> Self {
        Always
    }

    #[inline]
    fn decide(&mut self, _x: &ClutchInputs) -> f64 {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::super::ClutchLogicKind;
    use crate::controller::{Controller, ControllerParams, Inputs};

    #[test]
    fn engaged_from_the_activation_time_whatever_the_speeds() {
        let p = ControllerParams {
            clutch_logic: ClutchLogicKind::Always,
            clutch_activation_time: 0.5,
            clutch_threshold: 0.999,
            clutch_min_dwell: 0.1,
            ..Default::default()
        };
        let mut c = Controller::new(p, 0.0).unwrap();
        let r = p.cadence_reference;
        for k in 0..400 {
            // Crank and flywheel speeds sweeping every case the speed logics tell apart.
            let crank_speed = r + 0.8 * ((k % 7) as f64 - 3.0);
            let flywheel_speed = r + 1.1 * ((k % 5) as f64 - 2.0) / p.favsf;
            let o = *c.tick(&Inputs { crank_angle: 0.01 * k as f64, crank_speed, flywheel_speed, ..Inputs::default() });
            assert_eq!(o.clutch_decision, 1.0);
            let active = k >= 100; // 0.5 s at 5 ms
            assert_eq!((o.clutch_active, o.clutch_command), (active, active), "tick {k}");
        }
    }
}
