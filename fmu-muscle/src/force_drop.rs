//! The force-drop indicator (thesis chapter 2.8, eq. 2.6, Tables 2.5 and 2.6).
//!
//! `F(X, Y) = p00 + p10 X + p01 Y + p20 X^2 + p11 X Y + p02 Y^2 + p30 X^3 + p21 X^2 Y
//! + p12 X Y^2`, with X the number of stimuli and Y the pulse width (us); `pij` multiplies
//! `X^i Y^j`. F is the normalised change of peak isometric force, `(F - F_max) / F_max`, so it
//! is <= 0 in the fitted range (about -0.06 at the first stimulus, -0.647 at the 75th at
//! 300 us). It was fitted to 75 stimuli of 200-400 us (R^2 = 0.8531, RMSE 0.06512, Table 2.6):
//! outside X in [1, 75] or Y in [200, 400] us it is an extrapolation, which
//! [`ForceDrop::in_range`] flags.
//!
//! What a stimulus is ([`StimulusCount`], FMU parameter `stimulus_count_mode`):
//! - `Bursts` (0): a run of consecutive samples (communication steps) with a pulse width > 0;
//! - `PhaseEntries` (1, what the shipped scenarios use): one stimulation phase of the
//!   controller (input `stimulation_phase` != 0) in which the leg received a pulse. In
//!   cycling each push (or resist) phase is one stimulus, as each clinical stimulus of the
//!   fit was; a push law whose output touches 0 inside a phase would otherwise count one
//!   phase as several bursts (ch3.4 counted 34 bursts for 23 phase entries).
//!
//! `Y` is the mean over stimuli of each stimulus's mean pulse width over its samples with a
//! pulse (each clinical stimulus had one pulse width), including the running stimulus.

use serde::{Deserialize, Serialize};

/// Coefficients of eq. 2.6 (Table 2.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForceDropCoefficients {
    pub p00: f64,
    pub p10: f64,
    pub p01: f64,
    pub p20: f64,
    pub p11: f64,
    pub p02: f64,
    pub p30: f64,
    pub p21: f64,
    pub p12: f64,
}

impl Default for ForceDropCoefficients {
    /// Thesis Table 2.5: the declared start values ([`crate::fmu`]).
    fn default() -> Self {
        crate::fmu::MuscleParameters::default().force_drop
    }
}

impl ForceDropCoefficients {
    /// Eq. 2.6.
    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        self.p00
            + self.p10 * x
            + self.p01 * y
            + self.p20 * x * x
            + self.p11 * x * y
            + self.p02 * y * y
            + self.p30 * x * x * x
            + self.p21 * x * x * y
            + self.p12 * x * y * y
    }
}

fmi2_export::modes! {
    /// What counts as one stimulus (X of eq. 2.6); see the module docs.
    #[derive(Serialize, Deserialize)]
    pub enum StimulusCount {
        /// a burst of consecutive steps with a pulse
        Bursts = 0 => "burst",
        /// a stimulation phase (input stimulation_phase != 0) with a pulse
        PhaseEntries = 1 => "phase",
    }
}

impl Default for StimulusCount {
    /// The declared start value of `stimulus_count_mode` ([`crate::fmu`]).
    fn default() -> Self {
        crate::fmu::MuscleParameters::default().stimulus_count
    }
}

/// Stimulus counter and the indicator's inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ForceDrop {
    pub coefficients: ForceDropCoefficients,
    pub mode: StimulusCount,
    /// Bursts started so far (X).
    pub bursts: u32,
    /// Sum of the mean pulse widths of the completed bursts.
    completed_sum: f64,
    in_burst: bool,
    burst_sum: f64,
    burst_samples: u32,
}

impl ForceDrop {
    pub fn new(coefficients: ForceDropCoefficients) -> Self {
        ForceDrop { coefficients, ..Default::default() }
    }

    /// Counting phase entries of the controller's stimulation phase instead of bursts.
    pub fn with_mode(mut self, mode: StimulusCount) -> Self {
        self.mode = mode;
        self
    }

    /// One sample of the applied pulse width (us) and whether the leg is in a stimulation
    /// phase (used by [`StimulusCount::PhaseEntries`]).
    #[inline]
    pub fn sample_in_phase(&mut self, pulse_width: f64, in_phase: bool) {
        if self.mode == StimulusCount::Bursts {
            return self.sample(pulse_width);
        }
        if !in_phase {
            self.end_burst();
        } else if pulse_width > 0.0 {
            self.add_pulse(pulse_width);
        }
    }

    #[inline]
    fn add_pulse(&mut self, pulse_width: f64) {
        if !self.in_burst {
            self.in_burst = true;
            self.bursts = self.bursts.saturating_add(1);
            self.burst_sum = 0.0;
            self.burst_samples = 0;
        }
        self.burst_sum += pulse_width;
        self.burst_samples += 1;
    }

    #[inline]
    fn end_burst(&mut self) {
        if self.in_burst {
            self.in_burst = false;
            self.completed_sum += self.burst_sum / self.burst_samples as f64;
        }
    }

    /// One sample of the applied pulse width (us), counting bursts.
    #[inline]
    pub fn sample(&mut self, pulse_width: f64) {
        if pulse_width > 0.0 {
            self.add_pulse(pulse_width);
        } else {
            self.end_burst();
        }
    }

    /// X: the number of stimuli (bursts) so far.
    pub fn stimulus_count(&self) -> u32 {
        self.bursts
    }

    /// Y: mean burst pulse width (us), 0 before the first burst.
    pub fn mean_pulse_width(&self) -> f64 {
        if self.bursts == 0 {
            return 0.0;
        }
        let mut sum = self.completed_sum;
        if self.in_burst {
            sum += self.burst_sum / self.burst_samples as f64;
        }
        sum / self.bursts as f64
    }

    /// The indicator, eq. 2.6 at (X, Y); 0 before the first stimulus.
    pub fn value(&self) -> f64 {
        if self.bursts == 0 {
            0.0
        } else {
            self.coefficients.eval(self.bursts as f64, self.mean_pulse_width())
        }
    }

    /// X in [1, 75] and Y in [200, 400] us: the range eq. 2.6 was fitted on.
    pub fn in_range(&self) -> bool {
        let y = self.mean_pulse_width();
        (1..=75).contains(&self.bursts) && (200.0..=400.0).contains(&y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_2_6_at_chosen_points() {
        let c = ForceDropCoefficients::default();
        // hand-evaluated with the Table 2.5 values
        let f = |x: f64, y: f64| {
            0.01435 - 0.02739 * x - 0.0004771 * y + 0.0004631 * x * x + 2.976e-6 * x * y + 1.176e-6 * y * y
                - 3.052e-6 * x * x * x
                - 2.456e-8 * x * x * y
                + 1.291e-8 * x * y * y
        };
        for (x, y) in [(1.0, 200.0), (10.0, 250.0), (40.0, 300.0), (75.0, 400.0), (75.0, 300.0)] {
            assert!((c.eval(x, y) - f(x, y)).abs() < 1e-12);
        }
        assert!((c.eval(1.0, 200.0) - (-0.059854)).abs() < 1e-5, "{}", c.eval(1.0, 200.0));
        assert!((c.eval(75.0, 300.0) - (-0.647158)).abs() < 1e-6, "{}", c.eval(75.0, 300.0));
        assert_eq!(c.eval(0.0, 0.0), 0.01435);
    }

    #[test]
    fn phase_entries_count_one_stimulus_per_phase_with_a_pulse() {
        let mut fd = ForceDrop::new(ForceDropCoefficients::default()).with_mode(StimulusCount::PhaseEntries);
        // phase 1: pulses 200, 0, 300 (a gap inside the phase); phase 2: no pulse; phase 3: 400
        let pattern = [
            (0.0, false),
            (200.0, true),
            (0.0, true),
            (300.0, true),
            (0.0, false),
            (0.0, true),
            (0.0, true),
            (0.0, false),
            (400.0, true),
            (400.0, true),
        ];
        let mut counts = Vec::new();
        for &(p, ph) in &pattern {
            fd.sample_in_phase(p, ph);
            counts.push(fd.stimulus_count());
        }
        assert_eq!(counts, vec![0, 1, 1, 1, 1, 1, 1, 1, 2, 2]);
        assert!((fd.mean_pulse_width() - (250.0 + 400.0) / 2.0).abs() < 1e-12);
        // The same pulses counted as bursts: three stimuli.
        let mut b = ForceDrop::new(ForceDropCoefficients::default());
        for &(p, ph) in &pattern {
            b.sample_in_phase(p, ph);
        }
        assert_eq!(b.stimulus_count(), 3);
    }

    #[test]
    fn bursts_counted_on_synthetic_pattern() {
        let mut fd = ForceDrop::new(ForceDropCoefficients::default());
        assert_eq!(fd.value(), 0.0);
        assert!(!fd.in_range());
        // burst 1: 200, 300 (mean 250); gap; burst 2: 400 x3 (mean 400); gap x2; burst 3: 100
        let pattern = [0.0, 200.0, 300.0, 0.0, 400.0, 400.0, 400.0, 0.0, 0.0, 100.0];
        let mut counts = Vec::new();
        for &p in &pattern {
            fd.sample(p);
            counts.push(fd.stimulus_count());
        }
        assert_eq!(counts, vec![0, 1, 1, 1, 2, 2, 2, 2, 2, 3]);
        assert!((fd.mean_pulse_width() - (250.0 + 400.0 + 100.0) / 3.0).abs() < 1e-12);
        assert!((fd.value() - fd.coefficients.eval(3.0, 250.0)).abs() < 1e-12);
        assert!(fd.in_range());
        fd.sample(0.0);
        assert_eq!(fd.stimulus_count(), 3);
        // 80 one-sample bursts of 300 us, separated by one zero sample: leave the range at 76
        let mut fd = ForceDrop::new(ForceDropCoefficients::default());
        for k in 0..80 {
            fd.sample(300.0);
            fd.sample(0.0);
            assert_eq!(fd.stimulus_count(), k + 1);
            assert_eq!(fd.in_range(), k < 75);
        }
        assert_eq!(fd.mean_pulse_width(), 300.0);
        // Y out of range
        let mut fd = ForceDrop::new(ForceDropCoefficients::default());
        fd.sample(150.0);
        assert!(!fd.in_range());
    }
}
