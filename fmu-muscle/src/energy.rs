//! Muscle energy expenditure after Umberger et al. (2003), thesis chapter 4.3, eqs. 4.16-4.30,
//! Table 4.2.
//!
//! Per muscle, in W/kg of muscle mass:
//! `E' = h_AM A_AM S (length-scaled) + h_SL (activation- and length-scaled) S - F V / m`,
//! floored at 1 W/kg (resting rate), so the muscle's power is `m * max(E', 1)` W.
//!
//! Choices where the thesis is silent: `V_CE` is the muscle velocity of eq. 4.10 (the model
//! has no tendon); `L_CE` is the muscle length of eq. 4.8, normalised by this model's own
//! `L_CE(OPT)` of Table 4.2; `A` is the fatigued activation `a_fat` (eq. 4.6) that scales the
//! force; `F_ISO` (eq. 4.26) is clamped at 0 beyond `L_CE(OPT) (1 + width)`.

use serde::{Deserialize, Serialize};

/// Energy-model parameters of one muscle (thesis Table 4.2; their ranges are declared in
/// [`crate::fmu`] and checked by the FMI glue).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergyParams {
    /// Fast-twitch fibre percentage `%FT`: RF 65, VS 50.
    pub fast_twitch_percent: f64,
    /// Hill coefficient `A_REL` (normalised by F_max): RF 0.36, VS 0.3.
    pub a_rel: f64,
    /// Hill coefficient `B_REL` (L_CE(OPT)/s): RF 4.32, VS 3.6.
    pub b_rel: f64,
    /// `width` of eq. 4.27 (relative to L_CE(OPT)): RF 1.443, VS 0.627.
    pub width: f64,
    /// Optimal contractile-element length `L_CE(OPT)` (m): RF 0.084, VS 0.087.
    pub l_ce_opt: f64,
    /// Muscle mass `m` (kg): RF 0.0995, VS 0.1688 as printed. (Eq. 4.25 with the printed PCSA
    /// and density gives 0.0972 and 0.1708 kg; the printed masses are kept.)
    pub mass: f64,
}

impl EnergyParams {
    /// Rectus femoris: the declared start values ([`crate::fmu`], Table 4.2).
    pub fn rectus_femoris() -> Self {
        crate::fmu::MuscleParameters::default().riener.rf_energy
    }
    /// Vasti: the declared start values ([`crate::fmu`], Table 4.2).
    pub fn vasti() -> Self {
        crate::fmu::MuscleParameters::default().riener.vs_energy
    }

    /// Activation-maintenance heat rate `h_AM = 1.28 %FT + 25` (W/kg), eq. 4.17.
    pub fn h_am(&self) -> f64 {
        1.28 * self.fast_twitch_percent + 25.0
    }
    /// `V_CE(MAX-FT) = B_REL / A_REL` (L_CE(OPT)/s), eq. 4.20.
    pub fn v_max_ft(&self) -> f64 {
        self.b_rel / self.a_rel
    }
    /// `V_CE(MAX-ST) = V_CE(MAX-FT) / 2.5`, eq. 4.21.
    pub fn v_max_st(&self) -> f64 {
        self.v_max_ft() / 2.5
    }
    /// `alpha_S(ST) = 100 / V_CE(MAX-ST)`, eq. 4.18.
    pub fn alpha_s_st(&self) -> f64 {
        100.0 / self.v_max_st()
    }
    /// `alpha_S(FT) = 153 / V_CE(MAX-FT)`, eq. 4.19.
    pub fn alpha_s_ft(&self) -> f64 {
        153.0 / self.v_max_ft()
    }
}

/// The quantities of one muscle that the energy rate needs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MuscleWork {
    /// Activation `A` in [0, 1].
    pub activation: f64,
    /// Muscle length `L_CE` (m).
    pub length: f64,
    /// Muscle velocity `V_CE` (m/s, negative when shortening).
    pub velocity: f64,
    /// Muscle force `F_CE` (N).
    pub force: f64,
}

/// The constants of [`energy_rate`] derived from one muscle's [`EnergyParams`] (eqs. 4.17-4.21
/// and the reciprocals of the lengths and the mass), computed once per model instead of in
/// every evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergyCoefficients {
    ft: f64,
    h_am: f64,
    alpha_st: f64,
    alpha_ft: f64,
    inv_l_ce_opt: f64,
    inv_width: f64,
    inv_mass: f64,
    mass: f64,
}

/// `a^0.6` for an activation `a` in [0, 1] (eqs. 4.17, 4.28), as `exp(0.6 ln a)`: `libm`'s
/// `pow` (fdlibm's, exact to the last bit) costs about 85 ns here, four times the C library's,
/// and the muscle calls it in every internal step; `exp` and `log` together cost half that.
/// The result is within 1e-13 relative of `pow` over the whole range (test below); `a = 0`
/// gives `exp(-inf) = 0` and `a = 1` gives 1 exactly.
#[inline]
pub fn pow_0_6(a: f64) -> f64 {
    libm::exp(0.6 * libm::log(a))
}

impl EnergyCoefficients {
    pub fn new(p: &EnergyParams) -> Self {
        EnergyCoefficients {
            ft: p.fast_twitch_percent / 100.0,
            h_am: p.h_am(),
            alpha_st: p.alpha_s_st(),
            alpha_ft: p.alpha_s_ft(),
            inv_l_ce_opt: 1.0 / p.l_ce_opt,
            inv_width: 1.0 / p.width,
            inv_mass: 1.0 / p.mass,
            mass: p.mass,
        }
    }

    /// Energy rate of the muscle (W/kg), eq. 4.30 with the 1 W/kg floor; `s` is the aerobic
    /// factor `S` (1.5 aerobic, 1 anaerobic).
    #[inline]
    pub fn rate(&self, s: f64, w: &MuscleWork) -> f64 {
        let a = w.activation.clamp(0.0, 1.0);
        let l_rel = w.length * self.inv_l_ce_opt;
        let v_rel = w.velocity * self.inv_l_ce_opt;
        // Length dependence (eqs. 4.26-4.27) only beyond the optimal length.
        let (am_len, sl_len) = if l_rel > 1.0 {
            let x = (l_rel - 1.0) * self.inv_width;
            let f_iso = (1.0 - x * x).max(0.0); // = C l^2 - 2 C l + C + 1, C = -1/width^2
            (0.4 + 0.6 * f_iso, f_iso)
        } else {
            (1.0, 1.0)
        };
        // Activation and maintenance, eqs. 4.17, 4.28.
        let am = self.h_am * am_len * pow_0_6(a) * s;
        // Shortening (eq. 4.22, A_S = A^2, eq. 4.29) or lengthening (eq. 4.23, scaled by A).
        let sl = if v_rel <= 0.0 {
            let st = (-self.alpha_st * v_rel).min(100.0); // alpha_S(ST) V cannot exceed 100 W/kg
            let fast = -self.alpha_ft * v_rel;
            (st * (1.0 - self.ft) + fast * self.ft) * sl_len * a * a * s
        } else {
            4.0 * self.alpha_st * v_rel * sl_len * a * s
        };
        // Mechanical work rate, eq. 4.24.
        let work = -w.force * w.velocity * self.inv_mass;
        (am + sl + work).max(1.0)
    }

    /// Metabolic power of the muscle (W): `mass * rate`.
    #[inline]
    pub fn power(&self, s: f64, w: &MuscleWork) -> f64 {
        self.mass * self.rate(s, w)
    }
}

/// Energy rate of one muscle (W/kg), eq. 4.30 with the 1 W/kg floor; `s` is the aerobic
/// factor `S` (1.5 aerobic, 1 anaerobic). (A model evaluates it through its
/// [`EnergyCoefficients`].)
pub fn energy_rate(p: &EnergyParams, s: f64, w: &MuscleWork) -> f64 {
    EnergyCoefficients::new(p).rate(s, w)
}

/// Metabolic power of one muscle (W): `mass * energy_rate`.
pub fn metabolic_power(p: &EnergyParams, s: f64, w: &MuscleWork) -> f64 {
    EnergyCoefficients::new(p).power(s, w)
}

#[cfg(test)]
mod tests {

    #[test]
    fn pow_0_6_is_pow_within_1e_13() {
        assert_eq!(pow_0_6(0.0), 0.0);
        assert_eq!(pow_0_6(1.0), 1.0);
        for k in 0..=100_000 {
            let a = k as f64 / 100_000.0;
            let (got, want) = (pow_0_6(a), libm::pow(a, 0.6));
            assert!((got - want).abs() <= 1e-13 * want, "{a}: {got} vs {want}");
        }
        for e in 1..=300 {
            let a = 10f64.powi(-e);
            let (got, want) = (pow_0_6(a), libm::pow(a, 0.6));
            assert!((got - want).abs() <= 1e-13 * want, "{a}: {got} vs {want}");
        }
    }
    use super::*;

    #[test]
    fn derived_coefficients() {
        let rf = EnergyParams::rectus_femoris();
        assert!((rf.h_am() - 108.2).abs() < 1e-12);
        assert!((rf.v_max_ft() - 12.0).abs() < 1e-12);
        assert!((rf.alpha_s_st() - 100.0 / 4.8).abs() < 1e-12);
        assert!((rf.alpha_s_ft() - 12.75).abs() < 1e-12);
        let vs = EnergyParams::vasti();
        assert!((vs.h_am() - 89.0).abs() < 1e-12);
    }

    #[test]
    fn never_below_one_watt_per_kg() {
        for p in [EnergyParams::rectus_femoris(), EnergyParams::vasti()] {
            for ia in 0..=10 {
                for il in 0..=10 {
                    for iv in -10..=10 {
                        for force in [0.0, 100.0, 2000.0] {
                            let w = MuscleWork {
                                activation: ia as f64 * 0.1,
                                length: 0.04 + il as f64 * 0.02,
                                velocity: iv as f64 * 0.1,
                                force,
                            };
                            let r = energy_rate(&p, 1.5, &w);
                            assert!(r >= 1.0, "{r} at {w:?}");
                            assert!(metabolic_power(&p, 1.5, &w) >= p.mass - 1e-15);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn isometric_closed_form() {
        let p = EnergyParams::vasti();
        // at or below optimal length: h_AM A^0.6 S
        let w = MuscleWork { activation: 0.25, length: 0.08, velocity: 0.0, force: 500.0 };
        assert!((energy_rate(&p, 1.5, &w) - 89.0 * libm::pow(0.25f64, 0.6) * 1.5).abs() < 1e-12);
        // beyond: (0.4 + 0.6 F_ISO) h_AM A^0.6 S
        let l = 0.087 * 1.3;
        let w = MuscleWork { activation: 0.25, length: l, velocity: 0.0, force: 500.0 };
        let c = -1.0 / (0.627f64 * 0.627);
        let lr = l / 0.087;
        let f_iso = c * lr * lr - 2.0 * c * lr + c + 1.0;
        assert!((energy_rate(&p, 1.5, &w) - (0.4 + 0.6 * f_iso) * 89.0 * libm::pow(0.25f64, 0.6) * 1.5).abs() < 1e-12);
    }

    #[test]
    fn shortening_adds_heat_and_work() {
        let p = EnergyParams::rectus_femoris();
        let v = -0.1; // m/s
        let w = MuscleWork { activation: 0.5, length: 0.08, velocity: v, force: 100.0 };
        let vr = v / 0.084;
        let expect = 108.2 * libm::pow(0.5f64, 0.6) * 1.5
            + ((-p.alpha_s_st() * vr) * 0.35 + (-p.alpha_s_ft() * vr) * 0.65) * 0.25 * 1.5
            + 100.0 * 0.1 / 0.0995;
        assert!((energy_rate(&p, 1.5, &w) - expect).abs() < 1e-9);
    }
}
