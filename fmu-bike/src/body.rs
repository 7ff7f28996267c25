//! Winter anthropometrics of the seated humanoid's legs (thesis chapter 2.3, Tables 2.1-2.3).
//!
//! Lengths are fractions of body height H, masses fractions of body mass M:
//! thigh 0.245 H / 0.100 M (Table 2.1 "pelvis and thigh"), shank 0.246 H / 0.0465 M,
//! foot height 0.039 H, foot length 0.152 H, foot 0.0145 M. Centre of mass 0.433 of the
//! segment length from the proximal joint for thigh and shank (Table 2.3). Radii of gyration
//! about the centre of mass 0.323 (thigh), 0.302 (shank), 0.475 (foot) of the segment length
//! (Winter 1990, the source of the thesis's tables, which do not print them).
//!
//! The foot is rigid with the shank at 90 deg (the ankle-foot orthosis of thesis ch. 2.3).
//! Its centre of mass is placed 0.25 foot length forward of the ankle along the foot.
//! Table 2.3 lists 0.5 S for the foot, measured along the heel-toe line from the heel; with
//! the ankle about a quarter foot length ahead of the heel these are nearly the same point,
//! and the ankle-referred placement is what is implemented.

use serde::{Deserialize, Serialize};

/// Winter segment fractions (thesis Tables 2.1-2.3).
pub mod winter {
    pub const THIGH_LENGTH: f64 = 0.245;
    pub const SHANK_LENGTH: f64 = 0.246;
    pub const FOOT_HEIGHT: f64 = 0.039;
    pub const FOOT_LENGTH: f64 = 0.152;
    pub const THIGH_MASS: f64 = 0.100;
    pub const SHANK_MASS: f64 = 0.0465;
    pub const FOOT_MASS: f64 = 0.0145;
    /// Centre of mass from the proximal joint, fraction of segment length (Table 2.3).
    pub const THIGH_COM: f64 = 0.433;
    pub const SHANK_COM: f64 = 0.433;
    /// Foot centre of mass forward of the ankle along the foot, fraction of foot length.
    pub const FOOT_COM_FORWARD: f64 = 0.25;
    /// Radii of gyration about the centre of mass, fraction of segment length (Winter 1990).
    pub const THIGH_GYRATION: f64 = 0.323;
    pub const SHANK_GYRATION: f64 = 0.302;
    pub const FOOT_GYRATION: f64 = 0.475;
}

/// Segment properties of one leg derived from height and mass.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegSegments {
    pub thigh_length: f64,
    pub shank_length: f64,
    pub foot_height: f64,
    pub foot_length: f64,
    pub thigh_mass: f64,
    pub shank_mass: f64,
    pub foot_mass: f64,
    /// Distance hip -> thigh centre of mass.
    pub thigh_com: f64,
    /// Distance knee -> shank centre of mass along the shank.
    pub shank_com: f64,
    /// Distance ankle -> foot centre of mass along the foot (perpendicular to the shank).
    pub foot_com_forward: f64,
    /// Moments of inertia about each segment's own centre of mass (kg m^2).
    pub thigh_inertia: f64,
    pub shank_inertia: f64,
    pub foot_inertia: f64,
}

impl LegSegments {
    /// Winter anthropometrics for body height `h` (m) and mass `m` (kg).
    pub fn winter(h: f64, m: f64) -> Self {
        use winter::*;
        let l1 = THIGH_LENGTH * h;
        let l2 = SHANK_LENGTH * h;
        let lf = FOOT_LENGTH * h;
        let m1 = THIGH_MASS * m;
        let m2 = SHANK_MASS * m;
        let m3 = FOOT_MASS * m;
        let sq = |x: f64| x * x;
        LegSegments {
            thigh_length: l1,
            shank_length: l2,
            foot_height: FOOT_HEIGHT * h,
            foot_length: lf,
            thigh_mass: m1,
            shank_mass: m2,
            foot_mass: m3,
            thigh_com: THIGH_COM * l1,
            shank_com: SHANK_COM * l2,
            foot_com_forward: FOOT_COM_FORWARD * lf,
            thigh_inertia: m1 * sq(THIGH_GYRATION * l1),
            shank_inertia: m2 * sq(SHANK_GYRATION * l2),
            foot_inertia: m3 * sq(FOOT_GYRATION * lf),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_table_2_1_and_2_2_values() {
        let s = LegSegments::winter(1.80, 70.0);
        // Table 2.1 / 2.2 print these values for H = 1.80 m, M = 70 kg.
        assert!((s.thigh_length - 0.441).abs() < 1e-12);
        assert!((s.shank_length - 0.4428).abs() < 1e-12);
        assert!((s.foot_height - 0.0702).abs() < 1e-12);
        assert!((s.foot_length - 0.2736).abs() < 1e-12);
        assert!((s.thigh_mass - 7.0).abs() < 1e-12);
        assert!((s.shank_mass - 3.255).abs() < 1e-12);
        assert!((s.foot_mass - 1.015).abs() < 1e-12);
    }
}
