//! Power and efficiency (thesis 5.2 "Cycling power output", 5.3 "Cycling efficiency"; the
//! muscles' metabolic power is Umberger's model, 4.3).
//!
//! - `mean_muscle_power_w`: mean of bike `muscle_power` (muscle torques times joint speeds).
//! - `mean_metabolic_power_w`: mean of the sum over muscle instances of `metabolic_power`.
//! - `muscle_efficiency_percent`: `100 * mean_muscle_power / mean_metabolic_power`.
//! - `mean_crank_output_power_w`: the thesis's output power, eqs. 5.1-5.3: `P = T w` with
//!   `T = I(theta) alpha`, `I` the crank-referred inertia of legs and crank (bike
//!   `crank_inertia`, what eq. 5.3 and `fescycle inertia` measure), `alpha` bike
//!   `crank_acceleration`, `w` `crank_speed`; averaged over its positive part (the thesis does
//!   not say; the signed mean over whole revolutions is near 0 and cannot give its positive
//!   5-9.5 % at every gear ratio).
//! - `thesis_efficiency_percent`: `100 * mean_crank_output_power / mean_metabolic_power` (eq.
//!   5.7, gross efficiency, the definition the thesis uses, 5.3).

use super::{Family, Report, Roles, Sample, Signal};

#[derive(Clone, Debug, Default)]
pub(super) struct Power {
    sum_muscle_power: f64,
    /// Sum over samples of the sum over muscle instances.
    sum_metabolic: f64,
    /// Sum over samples of max(I alpha w, 0).
    sum_output_power: f64,
}

impl Family for Power {
    const NAMES: &'static [&'static str] = &[
        "mean_muscle_power_w",
        "mean_metabolic_power_w",
        "muscle_efficiency_percent",
        "mean_crank_output_power_w",
        "thesis_efficiency_percent",
    ];
    const NEEDS: &'static [Signal] =
        &[Signal::MusclePower, Signal::MetabolicPower, Signal::CrankInertia, Signal::CrankAcceleration, Signal::CrankSpeed];

    fn new(_roles: &Roles) -> Self {
        Self::default()
    }

    fn sample(&mut self, s: &Sample) {
        if let (Some(i), Some(alpha), Some(w)) = (s.get(Signal::CrankInertia), s.get(Signal::CrankAcceleration), s.get(Signal::CrankSpeed)) {
            self.sum_output_power += (i * alpha * w).max(0.0);
        }
        if let Some(p) = s.get(Signal::MusclePower) {
            self.sum_muscle_power += p;
        }
        for p in s.each(Signal::MetabolicPower) {
            self.sum_metabolic += p;
        }
    }

    fn report(&self, r: &mut Report) {
        let n = r.n();
        if r.has(Signal::MusclePower) {
            r.put("mean_muscle_power_w", self.sum_muscle_power / n);
        }
        let output_power = r.has(Signal::CrankInertia) && r.has(Signal::CrankAcceleration) && r.has(Signal::CrankSpeed);
        if output_power {
            r.put("mean_crank_output_power_w", self.sum_output_power / n);
        }
        if r.has(Signal::MetabolicPower) {
            r.put("mean_metabolic_power_w", self.sum_metabolic / n);
            if r.has(Signal::MusclePower) {
                r.put("muscle_efficiency_percent", 100.0 * self.sum_muscle_power / self.sum_metabolic);
            }
            if output_power {
                r.put("thesis_efficiency_percent", 100.0 * self.sum_output_power / self.sum_metabolic);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::synthetic::{num, run};
    use super::super::RPM;
    use std::f64::consts::PI;

    #[test]
    fn power_metrics() {
        let m = run(2.0);
        assert_eq!(num(&m, "mean_muscle_power_w"), 10.0);
        assert_eq!(num(&m, "mean_metabolic_power_w"), 200.0);
        assert!((num(&m, "muscle_efficiency_percent") - 5.0).abs() < 1e-12);
        // I alpha w = 0.3 sin(2 pi t) (w_ref - 0.5 sin(2 pi t)): the mean of its positive part
        // is 0.3 (w_ref / pi - 0.5 / 4).
        let w = 35.0 / RPM;
        let p = 0.3 * (w / PI - 0.125);
        assert!((num(&m, "mean_crank_output_power_w") - p).abs() < 2e-3 * p, "{} vs {p}", num(&m, "mean_crank_output_power_w"));
        assert!((num(&m, "thesis_efficiency_percent") - 100.0 * num(&m, "mean_crank_output_power_w") / 200.0).abs() < 1e-12);
    }
}
