//! Muscle activation of the Riener model (thesis chapter 4.2.1, Figure 4.1, Table 4.3):
//! recruitment (eq. 4.1), frequency factor (eq. 4.2), calcium dynamics (eq. 4.3), fitness with
//! fatigue and recovery (eqs. 4.4, 4.5) and the fatigued activation (eq. 4.6). The input delay
//! `T_del` is in [`crate::delay`].

use serde::{Deserialize, Serialize};

/// Activation parameters shared by rectus femoris and vasti (thesis Table 4.3, where both
/// muscles have the same values).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActivationParams {
    /// Threshold pulse width `d_thr` (us), Table 4.3: 122.
    pub d_thr: f64,
    /// Saturation pulse width `d_sat` (us), Table 4.3: 487.
    pub d_sat: f64,
    /// Smoothing slope `k_thr` of eq. 4.1 at the threshold (1/us).
    ///
    /// Correction: Table 4.3 prints `k_thr = 122`, `k_sat = 487`, which only repeat `d_thr` and
    /// `d_sat` (a table copying error: a slope of 122 per us would make the curve's corners
    /// sharp to within 0.01 us). We use 0.1 per us (docs/design.md, section "fes_muscle: Riener
    /// activation"), which rounds the corners over about +-10 us, as the smooth curve of thesis
    /// Figure 4.2 shows.
    pub k_thr: f64,
    /// Smoothing slope `k_sat` of eq. 4.1 at saturation (1/us); 0.1, see [`Self::k_thr`].
    pub k_sat: f64,
    /// Shape factor `alpha` of the frequency characteristic, eq. 4.2 (s), Table 4.3: 0.1.
    pub alpha: f64,
    /// Minimum fitness `fit_min`, eq. 4.4, Table 4.3: 0.
    pub fit_min: f64,
    /// Fatigue time constant `T_fat` (s), eq. 4.4, Table 4.3: 18.
    pub t_fat: f64,
    /// Recovery time constant `T_rec` (s), eq. 4.4, Table 4.3: 30.
    pub t_rec: f64,
    /// Shape factor `beta` of the fatigue frequency dependence, eq. 4.5, Table 4.3: 0.6.
    pub beta: f64,
    /// Activation delay `T_del` (s), chapter 4.2.1, Table 4.3: 0.025.
    pub t_del: f64,
}

impl Default for ActivationParams {
    /// The declared start values ([`crate::fmu`], Table 4.3 with the corrections above).
    fn default() -> Self {
        crate::fmu::MuscleParameters::default().riener.activation
    }
}

/// Push a message for `name = value` not satisfying `why` unless `ok`.
pub(crate) fn check(errors: &mut Vec<String>, ok: bool, name: &str, value: f64, why: &str) {
    if !ok || !value.is_finite() {
        errors.push(fmi2_export::check::invalid(name, value, "", &format!("must be {why}")));
    }
}

/// `Ok` when no check failed, else every message joined with "; ".
pub(crate) fn all_valid(errors: Vec<String>) -> Result<(), String> {
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors.join("; "))
    }
}

/// The shortest non-zero activation delay T_del (s): the delay line's cells are at most one
/// internal step long, so a shorter delay would shrink the internal step without bound.
pub const MIN_DELAY: f64 = 1e-3;

impl ActivationParams {
    /// Every violated rule across parameters or values, named: `d_sat > d_thr`, and a delay
    /// that is 0 or at least [`MIN_DELAY`] (each parameter's own range is declared in
    /// [`crate::fmu`] and checked by the FMI glue).
    pub fn check_into(&self, errors: &mut Vec<String>) {
        check(
            errors,
            self.d_sat > self.d_thr,
            "d_sat",
            self.d_sat,
            &format!("> d_thr = {} us", self.d_thr),
        );
        check(
            errors,
            self.t_del == 0.0 || (MIN_DELAY..=1.0).contains(&self.t_del),
            "t_del",
            self.t_del,
            "0 (no delay) or in [0.001, 1] s (the delay line holds one cell per internal step)",
        );
    }

    /// `Err` names every violated rule, the value and what it must be.
    pub fn validate(&self) -> Result<(), String> {
        let mut e = Vec::new();
        self.check_into(&mut e);
        crate::activation::all_valid(e)
    }
}

/// The recruitment curve of eq. 4.1 with its constants `c1`, `c2` derived from the other
/// parameters.
///
/// Correction: Table 4.3 prints `c1 = 0.00091`, `c2 = 0.4731`; these do not give a curve
/// from 0 to 1: with the printed slopes (and with 0.1/us alike) `a_r(0) = -0.049` and
/// `a_r(inf) = 0.995` (and `a_r(220 us) = 0.232` against 0.269 here).
/// We derive them (docs/design.md, section "fes_muscle: Riener activation") so that
/// `a_r(0) = 0` exactly and `a_r -> 1` for large pulse widths: the bracket `B(d)` of eq. 4.1 tends to `(d_sat - d_thr) pi / 2` as `d -> inf`, so
/// `c1 = 1 / ((d_sat - d_thr) pi / 2 - B(0))`, `c2 = -c1 B(0)`. With the defaults
/// `c1 = 8.72e-4`, `c2 = 0.4999`. The curve is strictly increasing (the derivative of
/// `x atan(k x)` increases with `x`), so it stays in [0, 1) for `d >= 0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recruitment {
    pub d_thr: f64,
    pub d_sat: f64,
    pub k_thr: f64,
    pub k_sat: f64,
    pub c1: f64,
    pub c2: f64,
}

impl Recruitment {
    pub fn new(p: &ActivationParams) -> Self {
        let mut r = Recruitment { d_thr: p.d_thr, d_sat: p.d_sat, k_thr: p.k_thr, k_sat: p.k_sat, c1: 0.0, c2: 0.0 };
        let b0 = r.bracket(0.0);
        let b_inf = (p.d_sat - p.d_thr) * std::f64::consts::FRAC_PI_2;
        r.c1 = 1.0 / (b_inf - b0);
        r.c2 = -r.c1 * b0;
        r
    }

    /// The curly bracket of eq. 4.1.
    #[inline]
    pub fn bracket(&self, d: f64) -> f64 {
        let x1 = d - self.d_thr;
        let x2 = d - self.d_sat;
        x1 * libm::atan(self.k_thr * x1) - x2 * libm::atan(self.k_sat * x2)
    }

    /// Recruitment level `a_r(d)` of eq. 4.1 for a pulse width `d` (us, clamped to >= 0).
    #[inline]
    pub fn level(&self, d: f64) -> f64 {
        let d = d.max(0.0);
        (self.c1 * self.bracket(d) + self.c2).clamp(0.0, 1.0)
    }
}

/// Frequency characteristic `a_f(f) = (alpha f)^2 / (1 + (alpha f)^2)`, eq. 4.2.
#[inline]
pub fn frequency_factor(frequency: f64, alpha: f64) -> f64 {
    let af = alpha * frequency;
    af * af / (1.0 + af * af)
}

/// Frequency dependence of fatigue `lambda(f) = 1 - beta + beta (f / 100)^2`, eq. 4.5
/// (defined for f < 100 Hz; the FMU accepts f <= 100 Hz).
#[inline]
pub fn fatigue_lambda(frequency: f64, beta: f64) -> f64 {
    let r = frequency / 100.0;
    1.0 - beta + beta * r * r
}

/// Right-hand side of the fitness ODE, eq. 4.4:
/// `dfit/dt = (fit_min - fit) a lambda / T_fat + (1 - fit)(1 - a lambda) / T_rec`,
/// where `a` is the calcium activation `a_cal` (eq. 4.4 names it "a"; docs/design.md,
/// section "fes_muscle: Riener activation").
#[inline]
pub fn fitness_rate(fit: f64, a_cal: f64, lambda: f64, p: &ActivationParams) -> f64 {
    let al = a_cal * lambda;
    (p.fit_min - fit) * al / p.t_fat + (1.0 - fit) * (1.0 - al) / p.t_rec
}

/// Closed-form fitness after time `t` at constant calcium activation `a_cal` (eq. 4.4 is then
/// linear in `fit`): `fit(t) = fit_inf + (fit0 - fit_inf) exp(-k t)` with
/// `k = a lambda / T_fat + (1 - a lambda) / T_rec`.
pub fn fitness_closed_form(fit0: f64, a_cal: f64, lambda: f64, p: &ActivationParams, t: f64) -> f64 {
    let al = a_cal * lambda;
    let k = al / p.t_fat + (1.0 - al) / p.t_rec;
    let fit_inf = (p.fit_min * al / p.t_fat + (1.0 - al) / p.t_rec) / k;
    fit_inf + (fit0 - fit_inf) * libm::exp(-k * t)
}

/// State of the calcium dynamics of eq. 4.3: two first-order lags in series, each with time
/// constant `tau_ca`, `a_cal = x2`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Calcium {
    pub x1: f64,
    pub x2: f64,
}

impl Calcium {
    /// The exact solution after `s` seconds with constant input `u`, given `e = exp(-s/tau)`
    /// and `r = s / tau`: `x1 = u + (x1 - u) e`, `x2 = u + ((x2 - u) + (x1 - u) r) e`.
    #[inline]
    pub fn propagated(&self, u: f64, e: f64, r: f64) -> Calcium {
        let e1 = self.x1 - u;
        let e2 = self.x2 - u;
        Calcium { x1: u + e1 * e, x2: u + (e2 + e1 * r) * e }
    }

    /// Calcium activation `a_cal`.
    #[inline]
    pub fn activation(&self) -> f64 {
        self.x2
    }
}

/// Analytic critically damped step response of eq. 4.3 from rest:
/// `a_cal(t) = u (1 - (1 + t / tau) exp(-t / tau))`.
pub fn calcium_step_response(u: f64, tau: f64, t: f64) -> f64 {
    if t <= 0.0 {
        return 0.0;
    }
    u * (1.0 - (1.0 + t / tau) * libm::exp(-t / tau))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recruitment_zero_below_threshold_one_above_saturation_monotone() {
        let p = ActivationParams::default();
        let r = Recruitment::new(&p);
        assert_eq!(r.level(0.0), 0.0);
        assert!(r.level(-50.0) == 0.0);
        // Below threshold: the smoothing (0.1/us) leaves at most 0.9 % at d_thr itself and
        // less than 0.1 % from 20 us below it.
        assert!(r.level(p.d_thr) < 0.01, "a_r(d_thr) = {}", r.level(p.d_thr));
        for d in 0..=(p.d_thr as i32 - 20) {
            assert!(r.level(d as f64) < 1e-3, "a_r({d}) = {}", r.level(d as f64));
        }
        // Above saturation: within 0.9 % at d_sat, within 0.1 % from 20 us above.
        assert!(r.level(p.d_sat) > 0.99);
        for d in (p.d_sat as i32 + 20)..2000 {
            assert!(r.level(d as f64) > 0.999 && r.level(d as f64) <= 1.0);
        }
        assert!((r.level(1e9) - 1.0).abs() < 1e-6);
        // Monotone and linear in the middle: (d - d_thr) / (d_sat - d_thr).
        let mut prev = -1.0;
        for i in 0..=6000 {
            let d = i as f64 * 0.1;
            let a = r.level(d);
            assert!(a > prev || (a == prev && a == 0.0), "not monotone at {d}");
            prev = a;
        }
        let mid = r.level(0.5 * (p.d_thr + p.d_sat));
        assert!((mid - 0.5).abs() < 1e-3, "midpoint {mid}");
        assert!((r.level(220.0) - (220.0 - 122.0) / 365.0).abs() < 2e-3);
        // Derived constants (documented in the doc comment).
        assert!((r.c1 - 8.72e-4).abs() < 1e-6, "c1 {}", r.c1);
        assert!((r.c2 - 0.4999).abs() < 1e-3, "c2 {}", r.c2);
    }

    #[test]
    fn frequency_factor_and_lambda_closed_forms() {
        // a_f(33 Hz, alpha 0.1) = 3.3^2 / (1 + 3.3^2)
        assert!((frequency_factor(33.0, 0.1) - 10.89 / 11.89).abs() < 1e-15);
        assert_eq!(frequency_factor(0.0, 0.1), 0.0);
        for f in [1.0, 10.0, 20.0, 50.0, 100.0] {
            let x: f64 = 0.1 * f;
            assert!((frequency_factor(f, 0.1) - x.powi(2) / (1.0 + x.powi(2))).abs() < 1e-15);
        }
        assert!((fatigue_lambda(33.0, 0.6) - (0.4 + 0.6 * 0.1089)).abs() < 1e-15);
        assert!((fatigue_lambda(100.0, 0.6) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn calcium_propagation_composes() {
        // Two half steps equal one full step (exactness of the closed form).
        let c = Calcium { x1: 0.3, x2: 0.1 };
        let tau: f64 = 0.03;
        let s: f64 = 0.0037;
        let full = c.propagated(0.7, libm::exp(-s / tau), s / tau);
        let h = c.propagated(0.7, libm::exp(-s / 2.0 / tau), s / 2.0 / tau);
        let two = h.propagated(0.7, libm::exp(-s / 2.0 / tau), s / 2.0 / tau);
        assert!((full.x1 - two.x1).abs() < 1e-15 && (full.x2 - two.x2).abs() < 1e-15);
    }
}
