//! Muscle contraction of the Riener model (thesis chapter 4.2.2, Figure 4.3, Table 4.3):
//! force-length (eq. 4.7), force-velocity (eq. 4.9) and
//! `F = F_max * a_fat * f_fl * f_fv`.

use serde::{Deserialize, Serialize};

/// Per-muscle parameters of the Riener model (thesis Table 4.3; their ranges are declared in
/// [`crate::fmu`] and checked by the FMI glue).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleParams {
    /// Calcium time constant `tau_ca` (s), eq. 4.3: RF 0.03, VS 0.04.
    pub tau_ca: f64,
    /// Optimal muscle length `l_opt` (m), eq. 4.7: 0.086 for both.
    pub l_opt: f64,
    /// Force-length shape factor `epsilon`, eq. 4.7: RF 0.4, VS 0.45.
    pub epsilon: f64,
    /// Integration constant `C_i` of the muscle length, eq. 4.8 (m): RF 0.11, VS 0.04 (Table
    /// 4.3's `c_i`). Lengths here are `l = C - integral_0^phi ma(phi) dphi` over each spanned
    /// joint from 0 (see [`crate::geometry`]).
    pub c: f64,
    /// Maximum shortening velocity `v_m` (m/s), eq. 4.9: RF 0.51, VS 0.48.
    pub v_max: f64,
    /// Maximum isometric force `F_max` (N): RF 450, VS 2340.
    pub f_max: f64,
}

impl MuscleParams {
    /// Rectus femoris: the declared start values ([`crate::fmu`], Table 4.3).
    pub fn rectus_femoris() -> Self {
        crate::fmu::MuscleParameters::default().riener.rf
    }
    /// Vasti: the declared start values ([`crate::fmu`], Table 4.3).
    pub fn vasti() -> Self {
        crate::fmu::MuscleParameters::default().riener.vs
    }
}

/// Force-length relation, eq. 4.7: `f_fl = exp(-((l / l_opt - 1) / epsilon)^2)`.
#[inline]
pub fn force_length(length: f64, l_opt: f64, epsilon: f64) -> f64 {
    let x = (length / l_opt - 1.0) / epsilon;
    libm::exp(-x * x)
}

/// Force-velocity relation, eq. 4.9: `f_fv = 0.54 atan(5.69 v/|v_m| + 0.51) + 0.745`, with
/// `v = dl/dt < 0` in shortening.
///
/// The printed fit gives 0.99959 at `v = 0` and -0.00022 at `v = -v_m`; it is kept as
/// printed, but clamped at 0 for `v < -v_m` (a muscle cannot push).
#[inline]
pub fn force_velocity(velocity: f64, v_max: f64) -> f64 {
    let vn = velocity / v_max.abs();
    (0.54 * libm::atan(5.69 * vn + 0.51) + 0.745).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_velocity_closed_form() {
        // = 1 at zero velocity, 0 at maximum shortening velocity (to the printed fit's 4
        // digits), exactly the printed formula in between.
        assert!((force_velocity(0.0, 0.51) - 1.0).abs() < 5e-4);
        assert!((force_velocity(0.0, 0.51) - (0.54 * libm::atan(0.51f64) + 0.745)).abs() < 1e-15);
        assert!(force_velocity(-0.51, 0.51).abs() < 5e-4);
        assert_eq!(force_velocity(-2.0, 0.51), 0.0);
        for i in -100..=300 {
            let v = i as f64 * 0.01;
            let expect = (0.54 * libm::atan(5.69 * v / 0.48 + 0.51) + 0.745).max(0.0);
            assert!((force_velocity(v, 0.48) - expect).abs() < 1e-15);
        }
        // lengthening saturates at 0.745 + 0.54 pi / 2
        assert!((force_velocity(1e6, 0.5) - (0.745 + 0.54 * std::f64::consts::FRAC_PI_2)).abs() < 1e-5);
        // monotone
        let mut prev = -1.0;
        for i in -60..=300 {
            let f = force_velocity(i as f64 * 0.01, 0.51);
            assert!(f >= prev);
            prev = f;
        }
    }

    #[test]
    fn force_length_closed_form() {
        assert_eq!(force_length(0.086, 0.086, 0.4), 1.0);
        let l: f64 = 0.086 * 1.2;
        assert!((force_length(l, 0.086, 0.4) - libm::exp(-(0.2f64 / 0.4).powi(2))).abs() < 1e-14);
        assert!((force_length(0.086 * 0.8, 0.086, 0.45) - libm::exp(-(0.2f64 / 0.45).powi(2))).abs() < 1e-14);
    }
}
