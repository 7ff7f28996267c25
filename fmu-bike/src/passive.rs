//! Passive joint moments (thesis chapter 4.2.3, eq. 4.14-4.15, Table 4.1).
//!
//! - Elastic: the paraplegic double-exponential model of Edrich et al. (2000), thesis
//!   eq. 4.14 with the coefficients of Table 4.1. Angles in degrees (flexion positive,
//!   ankle 0 for the orthosis), result in N m, positive in flexion:
//!   `M = exp(e1 + e2 phi_dist + e3 phi + e4 phi_prox) - exp(e5 + e6 phi_dist + e7 phi +
//!   e8 phi_prox) + e9 (+ exp(e10 + e11 phi) for the knee)`.
//!   For the knee the distal joint is the ankle and the proximal joint the hip; for the hip
//!   the distal joint is the knee (its coefficients e2, e6 are 0, so it depends on the hip
//!   angle alone). With flexion positive the knee moment restores toward about 90 deg and
//!   the hip moment toward about 70 deg; that is the sign convention under which Table 4.1
//!   is physically sensible, and the one used here.
//! - Viscous: `M = -k_j phi_j'` (eq. 4.15), knee 1.0 and hip 2.0 N m s/rad in chapter 4;
//!   chapter 3 used knee 0.287 and hip 0.
//!
//! The knee moment depends on the hip angle (e8), so the elastic field is not a gradient:
//! "elastic energy" is the integrated work done against the elastic moments (see
//! `energy`), not a potential function of the angles.

use serde::{Deserialize, Serialize};

fmi2_export::modes! {
    /// Passive model selector (FMU parameter `passive_model`).
    #[derive(Serialize, Deserialize)]
    pub enum PassiveModel {
        /// no passive moments at all, no damping either
        None = 0 => "none",
        /// viscous damping only, knee_damping and hip_damping
        Viscous = 1 => "viscous",
        /// Edrich elastic moments, thesis eq. 4.14, Table 4.1, plus viscous damping
        Edrich = 2 => "edrich",
    }
}

/// Coefficients e1..e11 of eq. 4.14 for one joint (Table 4.1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EdrichCoefficients {
    pub e: [f64; 11],
}

/// Table 4.1, knee joint (paraplegics).
pub const EDRICH_KNEE: EdrichCoefficients = EdrichCoefficients {
    e: [2.2, -0.017, -0.05, 0.0, -6.4, 0.0, 0.067, -0.009, 0.0, 1.2, -0.2],
};
/// Table 4.1, hip joint (paraplegics); e10, e11 are not used ("-" in the table).
pub const EDRICH_HIP: EdrichCoefficients = EdrichCoefficients {
    e: [1.9, 0.0, -0.09, 0.0, 0.95, 0.0, 0.024, 0.0, 14.0, 0.0, 0.0],
};

impl EdrichCoefficients {
    /// Eq. 4.14: moment (N m, flexion positive) from angles in degrees.
    #[inline]
    pub fn moment(&self, phi: f64, phi_dist: f64, phi_prox: f64, knee_term: bool) -> f64 {
        let e = &self.e;
        let mut m = libm::exp(e[0] + e[1] * phi_dist + e[2] * phi + e[3] * phi_prox)
            - libm::exp(e[4] + e[5] * phi_dist + e[6] * phi + e[7] * phi_prox)
            + e[8];
        if knee_term {
            m += libm::exp(e[9] + e[10] * phi);
        }
        m
    }
}

/// Passive joint moment parameters (FMU parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PassiveParams {
    pub model: PassiveModel,
    /// Knee viscous coefficient (N m s/rad), 1.0 (ch. 4, eq. 4.15).
    pub knee_damping: f64,
    /// Hip viscous coefficient (N m s/rad), 2.0 (ch. 4, eq. 4.15).
    pub hip_damping: f64,
}

impl Default for PassiveParams {
    /// The declared start values ([`crate::fmu`]; their ranges checked by the FMI glue).
    fn default() -> Self {
        crate::dynamics::PlantParams::default().passive
    }
}

impl PassiveParams {
    /// Elastic (knee, hip) moments in N m, flexion positive, from knee and hip flexion in rad.
    #[inline]
    pub fn elastic(&self, knee: f64, hip: f64) -> (f64, f64) {
        match self.model {
            PassiveModel::Edrich => {
                let k = knee.to_degrees();
                let h = hip.to_degrees();
                (EDRICH_KNEE.moment(k, 0.0, h, true), EDRICH_HIP.moment(h, k, 0.0, false))
            }
            _ => (0.0, 0.0),
        }
    }

    /// Viscous damping coefficients (knee, hip) in effect.
    #[inline]
    pub fn damping(&self) -> (f64, f64) {
        match self.model {
            PassiveModel::None => (0.0, 0.0),
            _ => (self.knee_damping, self.hip_damping),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edrich_signs_and_equilibria() {
        let p = PassiveParams::default();
        // knee: flexing near extension, extending at deep flexion
        assert!(p.elastic(10f64.to_radians(), 70f64.to_radians()).0 > 3.0);
        assert!(p.elastic(120f64.to_radians(), 70f64.to_radians()).0 < -1.0);
        // hip: eq. 4.14 by hand at 90 deg: exp(1.9-8.1) - exp(0.95+2.16) + 14
        let h = p.elastic(1.0, 90f64.to_radians()).1;
        let by_hand = libm::exp(1.9f64 - 8.1) - libm::exp(0.95f64 + 2.16) + 14.0;
        assert!((h - by_hand).abs() < 1e-9);
        assert!(h < 0.0);
        assert!(p.elastic(1.0, 40f64.to_radians()).1 > 0.0);
        let v = PassiveParams { model: PassiveModel::Viscous, ..Default::default() };
        assert_eq!(v.elastic(0.3, 0.3), (0.0, 0.0));
        assert_eq!(v.damping(), (1.0, 2.0));
    }
}
