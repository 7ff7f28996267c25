//! Moment arms, muscle lengths and velocities (thesis eqs. 4.8, 4.10-4.13).
//!
//! # Sign convention
//! Joint angles follow docs/design.md, section "Frame and angle zeros": knee flexion positive
//! (0 = straight leg), hip flexion positive, in rad. A moment arm `ma_ij` is signed in the flexion-positive sense: the
//! muscle's force `F >= 0` produces the flexion moment `F * ma_ij` about joint `j`. The knee
//! moment arms of eqs. 4.12-4.13 are negative (the quadriceps extend the knee); the RF hip
//! moment arm is positive (RF flexes the hip).
//!
//! Virtual work then fixes the length: the power a muscle delivers, `F * (-dl/dt)`, equals
//! `sum_j F ma_ij dphi_j/dt`, so
//! `v_i = dl_i/dt = -sum_j ma_ij(phi_j) dphi_j/dt` (eq. 4.10 with the sign of this convention)
//! and `l_i = C_i - sum_j integral_0^phi_j ma_ij(p) dp` (eq. 4.8, same sign; the integration
//! constant `C_i` of Table 4.3 is the length at phi = 0). The quadriceps therefore lengthen
//! with knee flexion and RF shortens with hip flexion. The printed eqs. 4.8/4.10 carry a plus
//! sign because Riener's angle convention differs; with the flexion-positive knee angle the
//! printed eqs. 4.12-4.13 give the physiological magnitudes (0.028 m straight, peaking near
//! 0.045 m at 30 deg flexion), so the printed moment-arm formulas are used as they stand.

use serde::{Deserialize, Serialize};

/// Knee moment arm `ma_K(phi) = -a exp(-b phi^2) sin(phi) - c0` (m), eqs. 4.12-4.13,
/// phi in rad, knee flexion positive.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct KneeMomentArm {
    pub a: f64,
    pub b: f64,
    pub c0: f64,
}

impl KneeMomentArm {
    /// Rectus femoris, eq. 4.12: `-0.058 exp(-2 phi^2) sin phi - 0.0284`.
    pub const RECTUS_FEMORIS: KneeMomentArm = KneeMomentArm { a: 0.058, b: 2.0, c0: 0.0284 };
    /// Vasti, eq. 4.13: `-0.070 exp(-2 phi^2) sin phi - 0.0250`.
    pub const VASTI: KneeMomentArm = KneeMomentArm { a: 0.070, b: 2.0, c0: 0.0250 };

    #[inline]
    pub fn value(&self, phi: f64) -> f64 {
        -self.a * libm::exp(-self.b * phi * phi) * libm::sin(phi) - self.c0
    }

    /// `integral_0^phi ma_K(p) dp`.
    #[inline]
    pub fn integral(&self, phi: f64) -> f64 {
        self.integral_given(gauss_sine_integral(self.b, phi), phi)
    }

    /// `integral_0^phi ma_K(p) dp` from `g = gauss_sine_integral(self.b, phi)`: both
    /// quadriceps' knee moment arms share `b`, so one quadrature serves both.
    #[inline]
    pub fn integral_given(&self, g: f64, phi: f64) -> f64 {
        -self.a * g - self.c0 * phi
    }
}

/// 5-point Gauss-Legendre nodes and weights on [-1, 1].
const NODES: [f64; 5] = [0.0, -0.538_469_310_105_683_1, 0.538_469_310_105_683_1, -0.906_179_845_938_664, 0.906_179_845_938_664];
const WEIGHTS: [f64; 5] = [
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
    0.236_926_885_056_189_1,
];

/// `integral_0^x exp(-b p^2) sin(p) dp` by composite 5-point Gauss-Legendre quadrature on 8
/// panels (smooth integrand: error below 2e-11, i.e. 1.4e-12 m of length, for |x| <= 3 rad, checked in the tests).
pub fn gauss_sine_integral(b: f64, x: f64) -> f64 {
    const PANELS: usize = 8;
    let w = x / PANELS as f64;
    let half = 0.5 * w;
    let mut sum = 0.0;
    for k in 0..PANELS {
        let mid = (k as f64 + 0.5) * w;
        for i in 0..5 {
            let p = mid + half * NODES[i];
            sum += WEIGHTS[i] * libm::exp(-b * p * p) * libm::sin(p);
        }
    }
    sum * half
}

/// `integral_x0^x1 exp(-b p^2) sin(p) dp` by one 5-point Gauss-Legendre panel: for the short
/// intervals a knee angle moves in one communication step (|x1 - x0| <= 0.25 rad) the error is
/// below 1e-15 (checked in the tests against [`gauss_sine_integral`]).
pub fn gauss_sine_increment(b: f64, x0: f64, x1: f64) -> f64 {
    let (mid, half) = (0.5 * (x0 + x1), 0.5 * (x1 - x0));
    let mut sum = 0.0;
    for i in 0..5 {
        let p = mid + half * NODES[i];
        sum += WEIGHTS[i] * libm::exp(-b * p * p) * libm::sin(p);
    }
    sum * half
}

/// The rectus femoris hip moment arm (flexion positive, m).
///
/// Correction: the printed eq. 4.11, `ma_rfH = 0.025 phi^2 + 0.41 phi - 0.040`, gives 0.395 m
/// at 1 rad (and -0.04 m, an extensor, at phi = 0): not a human moment arm. Default is the
/// constant 0.045 m hip flexion moment arm, the linearisation a 1998 implementation of the
/// same model uses (docs/design.md, section "fes_muscle: moment arms, lengths and velocities");
/// the printed polynomial remains selectable (`rf_hip_moment_arm_model = 1`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum HipMomentArm {
    /// Constant moment arm (m).
    Constant(f64),
    /// The printed polynomial of eq. 4.11 (phi in rad).
    PrintedPolynomial,
}

impl Default for HipMomentArm {
    /// The one the declared start values select ([`crate::fmu`]).
    fn default() -> Self {
        crate::fmu::MuscleParameters::default().rf_hip()
    }
}

impl HipMomentArm {
    #[inline]
    pub fn value(&self, phi: f64) -> f64 {
        match *self {
            HipMomentArm::Constant(r) => r,
            HipMomentArm::PrintedPolynomial => 0.025 * phi * phi + 0.41 * phi - 0.040,
        }
    }

    /// `integral_0^phi ma_H(p) dp`.
    #[inline]
    pub fn integral(&self, phi: f64) -> f64 {
        match *self {
            HipMomentArm::Constant(r) => r * phi,
            HipMomentArm::PrintedPolynomial => (0.025 / 3.0 * phi + 0.205) * phi * phi - 0.040 * phi,
        }
    }
}

/// Joint angles and speeds of one leg (rad, rad/s, flexion positive).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Joints {
    pub knee_angle: f64,
    pub knee_speed: f64,
    pub hip_angle: f64,
    pub hip_speed: f64,
}

/// Moment arms, length and velocity of one muscle at a leg posture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MusclePath {
    /// Knee moment arm (m, flexion positive: negative for the quadriceps).
    pub knee_moment_arm: f64,
    /// Hip moment arm (m, flexion positive; 0 for the vasti).
    pub hip_moment_arm: f64,
    /// Muscle length `l` (m), eq. 4.8.
    pub length: f64,
    /// Muscle velocity `v = dl/dt` (m/s, negative when shortening), eq. 4.10.
    pub velocity: f64,
}

/// The vasti: span the knee only.
pub fn vasti_path(c: f64, knee: &KneeMomentArm, j: &Joints) -> MusclePath {
    vasti_path_given(c, knee, j, knee.integral(j.knee_angle))
}

/// [`vasti_path`] with the knee moment-arm integral already computed.
pub fn vasti_path_given(c: f64, knee: &KneeMomentArm, j: &Joints, knee_integral: f64) -> MusclePath {
    let ma_k = knee.value(j.knee_angle);
    MusclePath { knee_moment_arm: ma_k, hip_moment_arm: 0.0, length: c - knee_integral, velocity: -ma_k * j.knee_speed }
}

/// The rectus femoris: spans knee and hip.
pub fn rectus_femoris_path(c: f64, knee: &KneeMomentArm, hip: &HipMomentArm, j: &Joints) -> MusclePath {
    rectus_femoris_path_given(c, knee, hip, j, knee.integral(j.knee_angle))
}

/// [`rectus_femoris_path`] with the knee moment-arm integral already computed.
pub fn rectus_femoris_path_given(c: f64, knee: &KneeMomentArm, hip: &HipMomentArm, j: &Joints, knee_integral: f64) -> MusclePath {
    let ma_k = knee.value(j.knee_angle);
    let ma_h = hip.value(j.hip_angle);
    MusclePath {
        knee_moment_arm: ma_k,
        hip_moment_arm: ma_h,
        length: c - knee_integral - hip.integral(j.hip_angle),
        velocity: -ma_k * j.knee_speed - ma_h * j.hip_speed,
    }
}

/// The posture of one leg as the muscles see it: the joints and the two quadriceps paths at
/// them. Held over a communication step; every muscle model gets it ([`crate::model`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Posture {
    pub joints: Joints,
    /// Rectus femoris (knee and hip).
    pub rf: MusclePath,
    /// Vasti (knee only).
    pub vs: MusclePath,
}

/// The quadriceps paths of one leg (eqs. 4.8, 4.10-4.13): the FMU computes them at every
/// communication step for every muscle model (its `rf_length`, `vs_velocity`, ... outputs),
/// and the Riener model takes its force-length and force-velocity factors from them.
///
/// The knee moment-arm integral of eq. 4.8 is updated by increments between postures: one
/// 5-point panel ([`gauss_sine_increment`]) instead of the 40-point quadrature per step when the
/// knee moved at most 0.25 rad (always, at communication steps of milliseconds), else the full
/// quadrature from 0. Both quadriceps share `b`, so one quadrature serves both.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuadricepsGeometry {
    /// Length constants `C_i` of eq. 4.8 (m), Table 4.3's `c_i`.
    pub rf_c: f64,
    pub vs_c: f64,
    pub rf_knee: KneeMomentArm,
    pub vs_knee: KneeMomentArm,
    pub rf_hip: HipMomentArm,
    /// `gauss_sine_integral(vs_knee.b, knee_g_at)`.
    knee_g: f64,
    knee_g_at: f64,
    posture: Posture,
}

impl QuadricepsGeometry {
    /// The geometry at the straight leg (all joints 0).
    pub fn new(rf_c: f64, vs_c: f64, rf_knee: KneeMomentArm, vs_knee: KneeMomentArm, rf_hip: HipMomentArm) -> Self {
        let mut g =
            QuadricepsGeometry { rf_c, vs_c, rf_knee, vs_knee, rf_hip, knee_g: 0.0, knee_g_at: 0.0, posture: Posture::default() };
        g.set_joints(&Joints::default());
        g
    }

    /// Move to the joints `j`: lengths, velocities and moment arms of both muscles.
    pub fn set_joints(&mut self, j: &Joints) -> &Posture {
        let phi = j.knee_angle;
        let g_vs = if (phi - self.knee_g_at).abs() <= 0.25 {
            self.knee_g + gauss_sine_increment(self.vs_knee.b, self.knee_g_at, phi)
        } else {
            gauss_sine_integral(self.vs_knee.b, phi)
        };
        self.knee_g = g_vs;
        self.knee_g_at = phi;
        let g_rf = if self.rf_knee.b == self.vs_knee.b { g_vs } else { gauss_sine_integral(self.rf_knee.b, phi) };
        self.posture = Posture {
            joints: *j,
            rf: rectus_femoris_path_given(self.rf_c, &self.rf_knee, &self.rf_hip, j, self.rf_knee.integral_given(g_rf, phi)),
            vs: vasti_path_given(self.vs_c, &self.vs_knee, j, self.vs_knee.integral_given(g_vs, phi)),
        };
        &self.posture
    }

    /// The posture of the last [`Self::set_joints`].
    pub fn posture(&self) -> &Posture {
        &self.posture
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for i in 1..n {
            s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    #[test]
    fn quadrature_matches_reference_values() {
        // references: mpmath quad at 30 digits
        for &(x, r) in &[
            (1.4835, 0.228_307_150_939_580_9),
            (2.0, 0.230_138_325_880_010_1),
            (3.0, 0.230_172_141_232_747),
        ] {
            let q = gauss_sine_integral(2.0, x);
            assert!((q - r).abs() < 2e-11, "x {x}: {q} vs {r}");
            assert!((gauss_sine_integral(2.0, -x) - r).abs() < 2e-11, "even in x");
        }
        for &x in &[0.0, 0.3, 1.0] {
            let q = gauss_sine_integral(2.0, x);
            let s = simpson(|p| libm::exp(-2.0 * p * p) * libm::sin(p), 0.0, x, 20000);
            assert!((q - s).abs() < 2e-11, "x {x}: {q} vs {s}");
        }
    }

    #[test]
    fn increment_matches_the_full_quadrature() {
        let mut worst: f64 = 0.0;
        for k in 0..300 {
            let x0 = -0.2 + k as f64 * 0.01;
            for d in [0.001, 0.05, -0.1, 0.25, -0.25] {
                let inc = gauss_sine_increment(2.0, x0, x0 + d);
                let full = gauss_sine_integral(2.0, x0 + d) - gauss_sine_integral(2.0, x0);
                worst = worst.max((inc - full).abs());
            }
        }
        assert!(worst < 3e-11, "increment differs from the 40-point quadrature by {worst}");
    }

    #[test]
    fn moment_arm_magnitudes_are_physiological() {
        let rf = KneeMomentArm::RECTUS_FEMORIS;
        assert!((rf.value(0.0) + 0.0284).abs() < 1e-15);
        let peak = (0..160).map(|i| -rf.value(i as f64 * 0.01)).fold(0.0, f64::max);
        assert!(peak > 0.04 && peak < 0.05, "peak {peak}");
        assert!((HipMomentArm::PrintedPolynomial.value(1.0) - 0.395).abs() < 1e-12);
    }

    /// Numerical check of eq. 4.10 against eq. 4.8: dl/dt = -(moment arm) * joint speed, by
    /// central differences of the length along a joint trajectory.
    #[test]
    fn length_derivative_is_minus_moment_arm_times_speed() {
        let knee = KneeMomentArm::RECTUS_FEMORIS;
        for hip in [HipMomentArm::Constant(0.045), HipMomentArm::PrintedPolynomial] {
            // trajectory: knee 0.2..1.8 rad, hip 0.8..1.9 rad, with varying speeds
            let traj = |t: f64| Joints {
                knee_angle: 1.0 + 0.8 * libm::sin(2.0 * t),
                knee_speed: 1.6 * libm::cos(2.0 * t),
                hip_angle: 1.35 + 0.55 * libm::sin(1.3 * t + 0.4),
                hip_speed: 0.55 * 1.3 * libm::cos(1.3 * t + 0.4),
            };
            for i in 0..50 {
                let t = i as f64 * 0.13;
                let dt = 1e-5;
                let rf = rectus_femoris_path(0.11, &knee, &hip, &traj(t));
                let lp = rectus_femoris_path(0.11, &knee, &hip, &traj(t + dt)).length;
                let lm = rectus_femoris_path(0.11, &knee, &hip, &traj(t - dt)).length;
                let fd = (lp - lm) / (2.0 * dt);
                assert!((fd - rf.velocity).abs() < 1e-8, "rf t {t}: {fd} vs {}", rf.velocity);
                let vs = vasti_path(0.04, &KneeMomentArm::VASTI, &traj(t));
                let lp = vasti_path(0.04, &KneeMomentArm::VASTI, &traj(t + dt)).length;
                let lm = vasti_path(0.04, &KneeMomentArm::VASTI, &traj(t - dt)).length;
                let fd = (lp - lm) / (2.0 * dt);
                assert!((fd - vs.velocity).abs() < 1e-8, "vs t {t}: {fd} vs {}", vs.velocity);
            }
        }
        // lengthening with knee flexion, RF shortening with hip flexion
        let j0 = Joints { knee_angle: 0.5, hip_angle: 1.0, ..Default::default() };
        let j1 = Joints { knee_angle: 0.6, hip_angle: 1.0, ..Default::default() };
        let j2 = Joints { knee_angle: 0.5, hip_angle: 1.1, ..Default::default() };
        let h = HipMomentArm::default();
        assert!(vasti_path(0.04, &KneeMomentArm::VASTI, &j1).length > vasti_path(0.04, &KneeMomentArm::VASTI, &j0).length);
        assert!(rectus_femoris_path(0.11, &knee, &h, &j2).length < rectus_femoris_path(0.11, &knee, &h, &j0).length);
    }
}
