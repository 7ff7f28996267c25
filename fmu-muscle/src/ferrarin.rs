//! Ferrarin and Pedotti's (2000) quadriceps model (thesis chapter 2.6.1, eq. 2.5):
//! pulse width to active knee extension torque through a single-pole transfer function,
//! `H(s) = G / (1 + s tau)`, i.e. `tau dT/dt + T = G d`, with `G = 0.04 N m/us` (at 33 Hz)
//! and `tau = 0.45 s`. No hip torque, no fatigue: the FMU writes the per-muscle outputs as
//! not modelled ([`PerMuscle::NOT_MODELLED`](crate::model::PerMuscle::NOT_MODELLED)).

use crate::fmu::MuscleParameters;
use crate::geometry::Posture;
use crate::model::{MuscleModel, MuscleOutputs};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FerrarinParams {
    /// Static gain `G` (N m/us), thesis chapter 2.6.1: 0.04 (identified at 33 Hz).
    pub gain: f64,
    /// Time constant `tau` (s): 0.45.
    pub time_constant: f64,
}

impl Default for FerrarinParams {
    /// The declared start values ([`crate::fmu`]; ranges checked by the FMI glue).
    fn default() -> Self {
        crate::fmu::MuscleParameters::default().ferrarin
    }
}

/// State: the knee extension torque (N m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Ferrarin {
    pub params: FerrarinParams,
    pub torque: f64,
}

impl Ferrarin {
    pub fn new(params: FerrarinParams) -> Self {
        Ferrarin { params, torque: 0.0 }
    }

    /// Advance by `h` with the pulse width `d` (us) held: the exact solution of the lag,
    /// `T(t + h) = G d + (T(t) - G d) exp(-h / tau)`.
    #[inline]
    pub fn advance(&mut self, d: f64, h: f64) {
        let target = self.params.gain * d;
        self.torque = target + (self.torque - target) * libm::exp(-h / self.params.time_constant);
    }
}

/// `model = 1`: the knee torque of the lag, whatever the posture.
impl MuscleModel for Ferrarin {
    fn build(p: &MuscleParameters) -> Result<Self, String> {
        Ok(Ferrarin::new(p.ferrarin))
    }

    #[inline]
    fn advance(&mut self, d: f64, h: f64, _posture: &Posture) {
        Ferrarin::advance(self, d, h);
    }

    #[inline]
    fn outputs(&self) -> MuscleOutputs {
        MuscleOutputs::torques_only(self.torque, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_is_one_minus_exp() {
        let mut m = Ferrarin::new(FerrarinParams::default());
        let mut t = 0.0;
        // uneven steps
        for i in 0..2000 {
            let h = 0.001 + 0.004 * ((i % 7) as f64 / 7.0);
            m.advance(220.0, h);
            t += h;
            let expect = 0.04 * 220.0 * (1.0 - libm::exp(-t / 0.45f64));
            assert!((m.torque - expect).abs() < 1e-12, "t {t}: {} vs {expect}", m.torque);
        }
        assert!((m.torque - 8.8).abs() < 1e-3);
    }
}
