//! Planar closed-chain kinematics of the two legs and the crank (thesis chapters 2.3-2.4),
//! with the crank-referred inertia `I(theta)` (thesis eq. 5.3 measures it as 0.04 N m / crank
//! acceleration) and its exact derivative.
//!
//! Conventions: hip joint at the origin, x forward, y up. Right pedal
//! `P(theta) = C + r (-cos theta, sin theta)` (theta = 0: right crank arm pointing back toward
//! the hip, 90 deg top, 180 deg farthest forward); the left pedal is at theta + pi.
//! Each leg: thigh hip -> knee (length `L1`); a rigid shank-foot (ankle-foot orthosis) with
//! the pedal spindle on the shank axis at `Ls = shank length + foot height` from the knee,
//! plus `pedal_forward_offset` perpendicular to the shank toward the toes. The knee is on
//! the upper branch of the hip-pedal triangle.
//!
//! Angles: knee flexion (0 = straight, positive when the shank folds back); hip flexion,
//! the angle of the thigh from the downward extension of the trunk axis, the trunk reclined
//! back from vertical by `trunk_recline`.
//!
//! Everything is computed as [`Jet`]s in theta: closed form, no finite differences.

use crate::body::LegSegments;
use crate::jet::{JVec, Jet};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Largest knee flexion a leg may need (rad): 160 deg, where thigh and calf soft tissue
/// meet. Only crank circles that pass within about 0.18 m of the hip come near it.
pub const MAX_KNEE_FLEXION: f64 = 160.0 * PI / 180.0;

/// Geometry parameters of the humanoid and the crank (FMU parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Body height H (m), thesis 1.80.
    pub body_height: f64,
    /// Body mass M (kg), thesis 70.
    pub body_mass: f64,
    /// Trunk inclination back from vertical (rad). Default 60 deg: the semi-supine posture
    /// of the thesis's isometric experiment (45-60 deg, thesis 2.8.1; the recline of its
    /// cycling humanoid is not printed). It puts the hip at 58-95 deg flexion over the
    /// revolution at the default crank position (knee 57-109 deg), where the Edrich passive hip
    /// moment (eq. 4.14) is moderate; an upright trunk (0) gives 118-155 deg and the paraplegic
    /// hip moments stall the crank; 45 deg gives 73-110 deg.
    pub trunk_recline: f64,
    /// Crank centre relative to the hip (m), thesis best position (0.70, 0.00) (5.5.1.1, Table 5.1).
    pub crank_x: f64,
    pub crank_y: f64,
    /// Crank arm length r (m), 0.14 (ch. 2.4).
    pub crank_length: f64,
    /// Pedal spindle offset perpendicular to the shank axis, toward the toes (m), 0.
    pub pedal_forward_offset: f64,
    /// Crank, pedals and shaft about the crank axis (kg m^2), 0.01: this model's estimate (the
    /// thesis gives the parts' dimensions, ch. 2.4, not their inertia).
    pub crank_assembly_inertia: f64,
    /// Smallest knee flexion the leg may reach over the revolution (rad). Default 25 deg.
    ///
    /// The thesis (5.5.1) found crank_x = 0.80 m unpedallable with a 0.14 m crank and
    /// 0.75 m "almost extended". With the default geometry the leg reaches 0.954 m, so 0.80 m
    /// is geometrically reachable (knee 19.7 deg at 180 deg crank angle) but only near the
    /// fully-extended toggle position. 25 deg, the low end of the usual 25-35 deg knee
    /// flexion at bottom dead centre, reproduces the thesis's finding (0.75 m: 42 deg,
    /// accepted; 0.80 m: rejected). 0 gives the purely geometric limit.
    pub min_knee_flexion: f64,
}

impl Default for Geometry {
    /// The declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::dynamics::PlantParams::default().geometry
    }
}

impl Geometry {
    /// The reachability scan of the whole revolution, the rule across the geometry
    /// parameters (each one's own range is declared in [`crate::fmu`] and checked by the FMI
    /// glue).
    pub fn validate(&self) -> Result<(), String> {
        self.reachability()
    }

    /// Check that each leg reaches its pedal over the whole revolution.
    ///
    /// The hip-pedal distance `D(theta)` must lie in `[D_min, D_max]`: `D_max` is where the
    /// knee is at `min_knee_flexion`, `D_min` where the knee folds to within 1 deg of the
    /// thigh. `D(theta)^2 = |C|^2 + r^2 - 2 r |C| cos(theta + psi)`, psi = atan2(cy, cx), so
    /// the failing crank angles form an arc found in closed form (the exact version of a scan
    /// of the revolution). The message names the parameters and the angles.
    pub fn reachability(&self) -> Result<(), String> {
        let k = LegKinematics::new(self);
        let (cx, cy, r) = (self.crank_x, self.crank_y, self.crank_length);
        let c = (cx * cx + cy * cy).sqrt();
        let psi = libm::atan2(cy, cx);
        let d_far = c + r;
        let d_near = (c - r).abs();
        let describe = |lo: f64, hi: f64| -> String {
            // arc of right-leg crank angles [lo, hi] (rad, lo may be negative)
            let w = |a: f64| a.to_degrees().rem_euclid(360.0);
            format!(
                "right leg at crank angles {:.1}..{:.1} deg, left leg at {:.1}..{:.1} deg",
                w(lo),
                w(hi),
                w(lo + PI),
                w(hi + PI)
            )
        };
        let params = format!(
            "crank_x = {cx} m, crank_y = {cy} m, crank_length = {r} m, body_height = {} m, \
             pedal_forward_offset = {} m, min_knee_flexion = {:.1} deg",
            self.body_height,
            self.pedal_forward_offset,
            self.min_knee_flexion.to_degrees()
        );
        if d_far > k.d_max {
            // cos(theta + psi) < kappa fails
            let kappa = ((c * c + r * r - k.d_max * k.d_max) / (2.0 * r * c)).clamp(-1.0, 1.0);
            let a = libm::acos(kappa);
            return Err(format!(
                "unreachable crank geometry ({params}): the leg cannot reach the pedal with \
                 the knee flexed at least min_knee_flexion (hip-pedal distance up to {d_far:.4} m, \
                 leg reach {:.4} m): {}",
                k.d_max,
                describe(a - psi, 2.0 * PI - a - psi)
            ));
        }
        if d_near < k.d_min {
            let kappa = ((c * c + r * r - k.d_min * k.d_min) / (2.0 * r * c)).clamp(-1.0, 1.0);
            let a = libm::acos(kappa); // fails where cos(theta + psi) > kappa
            return Err(format!(
                "unreachable crank geometry ({params}): the pedal comes closer to the hip \
                 ({d_near:.4} m) than the folded leg allows ({:.4} m, knee flexion 160 deg): {}",
                k.d_min,
                describe(-a - psi, a - psi)
            ));
        }
        Ok(())
    }
}

/// Kinematic quantities of one leg at one crank angle, as jets in theta.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegPose {
    /// Knee flexion (rad) and its first/second derivative w.r.t. theta.
    pub knee: Jet,
    /// Hip flexion (rad).
    pub hip: Jet,
    /// Knee and pedal positions (m), for plots and tests.
    pub knee_pos: (f64, f64),
    pub pedal_pos: (f64, f64),
    /// This leg's contribution to I(theta) and dI/dtheta (kg m^2).
    pub inertia: f64,
    pub inertia_d: f64,
    /// Sum of segment mass times centre-of-mass height (kg m), as a jet.
    pub mass_height: Jet,
}

/// Both legs and the crank at one crank angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub right: LegPose,
    pub left: LegPose,
    /// I(theta) of legs + crank assembly, without the flywheel (kg m^2).
    pub inertia: f64,
    /// dI/dtheta (kg m^2/rad), exact.
    pub inertia_d: f64,
    /// Sum of m * y_com over both legs (kg m) and its theta derivatives.
    pub mass_height: Jet,
}

/// Constants of the leg/crank kinematics, precomputed from [`Geometry`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegKinematics {
    pub seg: LegSegments,
    l1: f64,
    /// knee -> pedal distance and the angle of the pedal off the shank axis
    l2e: f64,
    cos_delta: f64,
    sin_delta: f64,
    cx: f64,
    cy: f64,
    r: f64,
    /// downward trunk axis (sin beta, -cos beta)
    trunk_down: (f64, f64),
    /// thigh moment of inertia about the hip
    thigh_hip_inertia: f64,
    crank_inertia: f64,
    /// reach limits of the hip-pedal distance
    pub d_max: f64,
    pub d_min: f64,
}

impl LegKinematics {
    pub fn new(g: &Geometry) -> Self {
        let seg = LegSegments::winter(g.body_height, g.body_mass);
        let l1 = seg.thigh_length;
        let ls = seg.shank_length + seg.foot_height;
        let d = g.pedal_forward_offset;
        let l2e = (ls * ls + d * d).sqrt();
        let delta = libm::atan2(d, ls);
        // knee flexion = pi - gamma + delta, gamma the hip-knee-pedal angle (see `reachability`)
        let gamma_max = (PI - g.min_knee_flexion + delta).min(PI);
        let gamma_min = (PI - MAX_KNEE_FLEXION + delta).max(1f64.to_radians());
        let law = |gamma: f64| (l1 * l1 + l2e * l2e - 2.0 * l1 * l2e * libm::cos(gamma)).sqrt();
        LegKinematics {
            seg,
            l1,
            l2e,
            cos_delta: libm::cos(delta),
            sin_delta: libm::sin(delta),
            cx: g.crank_x,
            cy: g.crank_y,
            r: g.crank_length,
            trunk_down: (libm::sin(g.trunk_recline), -libm::cos(g.trunk_recline)),
            thigh_hip_inertia: seg.thigh_inertia + seg.thigh_mass * seg.thigh_com * seg.thigh_com,
            crank_inertia: g.crank_assembly_inertia,
            d_max: law(gamma_max),
            d_min: law(gamma_min),
        }
    }

    /// One leg at its own crank angle `own` (theta for the right, theta + pi for the left).
    /// Derivatives are with respect to theta (d own / d theta = 1).
    pub fn leg(&self, own: f64) -> LegPose {
        let s = &self.seg;
        let th = Jet::var(own);
        let p = JVec::new(
            Jet::c(self.cx) - th.cos().scale(self.r),
            Jet::c(self.cy) + th.sin().scale(self.r),
        );
        let d2 = p.x * p.x + p.y * p.y;
        let d = d2.sqrt();
        let l1s = self.l1 * self.l1;
        let a = (Jet::c(l1s - self.l2e * self.l2e) + d2) / d.scale(2.0);
        let h = (Jet::c(l1s) - a * a).sqrt();
        // knee on the upper branch: K = (a/D) P + (h/D) P_perp
        let knee_pos = p.mul(a / d).add(p.perp().mul(h / d));
        let w = p.sub(knee_pos).scale(1.0 / self.l2e);
        let (cd, sd) = (self.cos_delta, self.sin_delta);
        // shank unit vector u = rot(-delta) w; n = toward the toes
        let u = JVec::new(w.x.scale(cd) + w.y.scale(sd), w.y.scale(cd) - w.x.scale(sd));
        let n = u.perp();
        let t = knee_pos.scale(1.0 / self.l1);
        let knee = Jet::atan2(t.y * u.x - t.x * u.y, t.x * u.x + t.y * u.y);
        let (dx, dy) = self.trunk_down;
        let hip = Jet::atan2(t.y.scale(dx) - t.x.scale(dy), t.x.scale(dx) + t.y.scale(dy));
        // absolute angles: thigh phi_t = hip + const; shank phi_s = phi_t - knee
        let phi_t = hip;
        let phi_s = hip - knee;
        let c_shank = knee_pos.add(u.scale(s.shank_com));
        let c_foot = knee_pos.add(u.scale(s.shank_length)).add(n.scale(s.foot_com_forward));
        let (v2s, v2s_d) = c_shank.speed2();
        let (v2f, v2f_d) = c_foot.speed2();
        let rot_s = s.shank_inertia + s.foot_inertia;
        let inertia = self.thigh_hip_inertia * phi_t.d * phi_t.d
            + s.shank_mass * v2s
            + s.foot_mass * v2f
            + rot_s * phi_s.d * phi_s.d;
        let inertia_d = 2.0 * self.thigh_hip_inertia * phi_t.d * phi_t.dd
            + s.shank_mass * v2s_d
            + s.foot_mass * v2f_d
            + 2.0 * rot_s * phi_s.d * phi_s.dd;
        let mass_height = knee_pos.y.scale(s.thigh_mass * s.thigh_com / self.l1)
            + c_shank.y.scale(s.shank_mass)
            + c_foot.y.scale(s.foot_mass);
        LegPose {
            knee,
            hip,
            knee_pos: (knee_pos.x.v, knee_pos.y.v),
            pedal_pos: (p.x.v, p.y.v),
            inertia,
            inertia_d,
            mass_height,
        }
    }

    /// Both legs and the crank assembly at crank angle `theta`.
    pub fn pose(&self, theta: f64) -> Pose {
        let right = self.leg(theta);
        let left = self.leg(theta + PI);
        Pose {
            right,
            left,
            inertia: self.crank_inertia + right.inertia + left.inertia,
            inertia_d: right.inertia_d + left.inertia_d,
            mass_height: right.mass_height + left.mass_height,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin() -> LegKinematics {
        LegKinematics::new(&Geometry::default())
    }

    #[test]
    fn closure_and_segment_lengths_hold() {
        let k = kin();
        let g = Geometry::default();
        for i in 0..360 {
            let th = (i as f64).to_radians();
            let leg = k.leg(th);
            let (kx, ky) = leg.knee_pos;
            let (px, py) = leg.pedal_pos;
            assert!(((kx * kx + ky * ky).sqrt() - k.l1).abs() < 1e-12);
            assert!((((px - kx).powi(2) + (py - ky).powi(2)).sqrt() - k.l2e).abs() < 1e-12);
            assert!((px - (g.crank_x - g.crank_length * libm::cos(th))).abs() < 1e-12);
            assert!((py - (g.crank_y + g.crank_length * libm::sin(th))).abs() < 1e-12);
            // upper branch: knee above the hip-pedal line
            assert!(px * ky - py * kx > 0.0);
            assert!(leg.knee.v > 0.0 && leg.knee.v < PI);
        }
    }

    #[test]
    fn inertia_derivative_is_the_exact_derivative() {
        let k = kin();
        for i in 0..72 {
            let th = (i as f64 * 5.0 + 0.3).to_radians();
            let h = 1e-5;
            let fd = (k.pose(th + h).inertia - k.pose(th - h).inertia) / (2.0 * h);
            let p = k.pose(th);
            assert!((p.inertia_d - fd).abs() < 1e-7, "{} vs {}", p.inertia_d, fd);
            let fdk = (k.leg(th + h).knee.v - k.leg(th - h).knee.v) / (2.0 * h);
            assert!((p.right.knee.d - fdk).abs() < 1e-7);
        }
    }

    #[test]
    fn hip_flexion_ranges_follow_trunk_recline() {
        let range = |recline_deg: f64| {
            let g = Geometry { trunk_recline: recline_deg.to_radians(), ..Default::default() };
            let k = LegKinematics::new(&g);
            let (mut lo, mut hi) = (f64::MAX, f64::MIN);
            for i in 0..360 {
                let h = k.leg((i as f64).to_radians()).hip.v.to_degrees();
                lo = lo.min(h);
                hi = hi.max(h);
            }
            (lo, hi)
        };
        let (lo0, hi0) = range(0.0);
        // upright trunk: 118-155 deg (see `Geometry::trunk_recline`)
        assert!(lo0 > 110.0 && hi0 < 160.0, "{lo0} {hi0}");
        let (lo60, hi60) = range(60.0);
        assert!(lo60 > 50.0 && hi60 < 110.0, "{lo60} {hi60}");
        assert!(((lo0 - lo60) - 60.0).abs() < 1e-9);
    }

    #[test]
    fn default_geometry_is_reachable_and_far_crank_is_not() {
        assert!(Geometry::default().validate().is_ok());
        for y in [-0.10, -0.05, 0.0, 0.05, 0.10] {
            for x in [0.60, 0.65, 0.70, 0.75] {
                let g = Geometry { crank_x: x, crank_y: y, ..Default::default() };
                assert!(g.validate().is_ok(), "({x}, {y}): {:?}", g.validate());
            }
        }
        let g = Geometry { crank_x: 0.80, ..Default::default() };
        let e = g.validate().unwrap_err();
        assert!(e.contains("crank_x = 0.8") && e.contains("crank_length = 0.14"), "{e}");
        assert!(e.contains("crank angles"), "{e}");
        // the reported arc brackets 180 deg (the pedal farthest forward)
        assert!(e.contains("right leg at crank angles 15"), "{e}");
    }

    #[test]
    fn reported_arc_matches_a_scan_of_the_revolution() {
        let g = Geometry { crank_x: 0.80, crank_y: 0.05, ..Default::default() };
        let k = LegKinematics::new(&g);
        let e = g.validate().unwrap_err();
        // scan in 0.1 deg steps: angles where the knee would flex less than the minimum
        let mut fail = Vec::new();
        for i in 0..3600 {
            let th = (i as f64 / 10.0).to_radians();
            let px = g.crank_x - g.crank_length * libm::cos(th);
            let py = g.crank_y + g.crank_length * libm::sin(th);
            if (px * px + py * py).sqrt() > k.d_max {
                fail.push(i as f64 / 10.0);
            }
        }
        let (lo, hi) = (fail[0], *fail.last().unwrap());
        let text = format!("right leg at crank angles {:.1}", lo);
        assert!(e.contains(&text[..text.len() - 2]), "{e} vs scan {lo}..{hi}");
        // at the reach limit the knee flexion equals min_knee_flexion
        let g0 = Geometry { crank_x: 0.80, min_knee_flexion: 0.0, ..Default::default() };
        assert!(g0.validate().is_ok());
        let k0 = LegKinematics::new(&g0);
        let kmin = (0..360).map(|i| k0.leg((i as f64).to_radians()).knee.v).fold(9.0, f64::min);
        assert!((kmin.to_degrees() - 19.7).abs() < 0.2, "{}", kmin.to_degrees());
    }

}
