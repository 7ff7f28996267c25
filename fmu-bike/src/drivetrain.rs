//! Bearing friction, flywheel and gear parameters (thesis chapters 2.4, 5.2, 5.4, Appendix
//! A.3.1, A.4).
//!
//! - Crank bearing: the thesis's vN4D ball-bearing friction, rotational coefficient 0.0015 at
//!   an effective radius 0.01 m (ch. 2.4): `T = mu * r_b * F_n`. vN4D used the bearing
//!   reaction force as F_n; this model uses a constant `bearing_load` (default 200 N: the
//!   weight of both shank-feet and half the thighs resting on the pedals, about 150 N, plus
//!   the crank assembly), giving 0.003 N m. Regularised as `T tanh(w / w_s)` so the integrator
//!   stays smooth (`friction_smoothing_speed` w_s, default 0.01 rad/s = 0.1 rpm).
//! - Flywheel: solid disc, `I_f = m r^2 / 2` (eq. 5.5); chapters 5-6 use 5 kg, 0.2 m.
//!   Bearing friction `flywheel_friction_torque` default 0.005 N m (not in the thesis, whose
//!   flywheel was frictionless; a ball-bearing disc of this size spins down from 60 rpm in
//!   about two minutes with it), same regularisation.
//! - Gear ratio R = crank speed / flywheel speed (eq. A.16 with the crank as input gear);
//!   ideal gear (efficiency h = 1, as the thesis assumes), referred inertia `I_f / R^2`
//!   (eq. 5.11 / A.25). The flywheel torque is `R` times the crank-side clutch torque
//!   (eq. A.17-A.18).
//!
//! The clutch between crank and flywheel, with its parameters, is in [`crate::clutch`].

use serde::{Deserialize, Serialize};

/// Regularised Coulomb friction torque `t0 * tanh(w / ws)`.
///
/// Beyond |w / ws| = 20, tanh is 1 to the last bit (1 - tanh(20) = 8.5e-18, below half a unit
/// in the last place of 1, 5.6e-17), so the call is skipped there: the pedalling crank is
/// always there (ws = 0.01 rad/s by default).
#[inline]
pub fn smooth_friction(t0: f64, w: f64, ws: f64) -> f64 {
    let x = w / ws;
    if t0 == 0.0 {
        0.0
    } else if x.abs() > 20.0 {
        t0 * 1f64.copysign(x)
    } else {
        t0 * libm::tanh(x)
    }
}

/// Crank bearing friction (FMU parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BearingParams {
    /// Rotational friction coefficient (-), 0.0015 (ch. 2.4).
    pub coefficient: f64,
    /// Effective radius (m), 0.01 (ch. 2.4).
    pub radius: f64,
    /// Normal load on the bearing (N), 200 (see module docs).
    pub load: f64,
    /// Regularisation speed w_s of all Coulomb friction (rad/s), 0.01.
    pub smoothing_speed: f64,
}

impl Default for BearingParams {
    /// The declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::dynamics::PlantParams::default().bearing
    }
}

impl BearingParams {
    pub fn torque(&self) -> f64 {
        self.coefficient * self.radius * self.load
    }
}

/// Flywheel and gear (FMU parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlywheelParams {
    /// false: no flywheel, the clutch command is ignored.
    pub enabled: bool,
    /// Disc mass (kg), 5 (ch. 5-6; GA parameter K10).
    pub mass: f64,
    /// Disc radius (m), 0.2.
    pub radius: f64,
    /// R = crank speed / flywheel speed, 0.83 (best of ch. 5.6).
    pub gear_ratio: f64,
    /// Flywheel bearing friction (N m), 0.005.
    pub friction_torque: f64,
}

impl Default for FlywheelParams {
    /// The declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::dynamics::PlantParams::default().flywheel
    }
}

impl FlywheelParams {
    /// Solid-disc inertia `m r^2 / 2` (eq. 5.5).
    pub fn inertia(&self) -> f64 {
        0.5 * self.mass * self.radius * self.radius
    }
    /// Inertia referred to the crank, `I_f / R^2` (eq. 5.11 with h = 1).
    pub fn referred_inertia(&self) -> f64 {
        self.inertia() / (self.gear_ratio * self.gear_ratio)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_saturated_friction_is_tanh_to_the_last_bit() {
        for k in 0..20000 {
            let x = 19.0 + k as f64 * 1e-3;
            for w in [x, -x] {
                assert_eq!(smooth_friction(0.3, w * 0.01, 0.01), 0.3 * libm::tanh(w * 0.01 / 0.01), "w/ws = {w}");
            }
        }
        assert_eq!(smooth_friction(0.3, f64::INFINITY, 0.01), 0.3);
        assert!(smooth_friction(0.3, f64::NAN, 0.01).is_nan());
        assert_eq!(smooth_friction(0.0, 5.0, 0.01), 0.0);
    }
}
