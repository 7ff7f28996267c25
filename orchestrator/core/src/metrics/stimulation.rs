//! Stimulation: how much the controller stimulates, as the thesis reports it and per
//! stimulated or recruiting pulse. A (leg, sample) pair is one leg's pulse width (controller
//! `right_pulse_width`, `left_pulse_width`, us) at one window sample.
//!
//! - `thesis_mean_pulse_width_us`: the thesis's "average stimulation intensity on both legs"
//!   (4.5.2.1, 6.2.2.3.1, 6.2.2.4.1, 6.3.2.1.1): the time mean of right plus left pulse width
//!   over the window. The thesis's chapter 6 numbers need it: its GA11 push law has a 149 us
//!   floor but a reported mean of 138 us (6.2.2.4.1), which no per-stimulated-sample mean can
//!   give; the time mean of R + L fits GA11 and the MOGA solution (mean push pulse 191 and
//!   218 us, about K4) with their push arcs.
//! - `mean_pulse_width_stimulated_us`: mean pulse width over the stimulated (leg, sample)
//!   pairs (pulse width > 0); `stimulated_fraction`: their share of all (leg, sample) pairs.
//! - `mean_pulse_width_recruiting_us`, `recruiting_fraction`: the same over the pairs whose
//!   pulse width exceeds the first muscle's recruitment threshold `d_thr` (thesis eq. 4.1):
//!   pulses below it recruit nothing.

use super::{Family, Report, Roles, Sample, Signal};

#[derive(Clone, Debug, Default)]
pub(super) struct Stimulation {
    /// (leg, sample) pairs.
    pairs: u64,
    /// Sum over the window of (right + left) pulse width.
    sum_pw_both: f64,
    stim_pairs: u64,
    stim_sum: f64,
    recruit_pairs: u64,
    recruit_sum: f64,
}

impl Family for Stimulation {
    const NAMES: &'static [&'static str] = &[
        "thesis_mean_pulse_width_us",
        "mean_pulse_width_stimulated_us",
        "stimulated_fraction",
        "mean_pulse_width_recruiting_us",
        "recruiting_fraction",
    ];
    const NEEDS: &'static [Signal] = &[Signal::RightPulseWidth, Signal::LeftPulseWidth, Signal::RecruitmentThreshold];

    fn new(_roles: &Roles) -> Self {
        Self::default()
    }

    fn sample(&mut self, s: &Sample) {
        let threshold = s.get(Signal::RecruitmentThreshold);
        for pw in [s.get(Signal::RightPulseWidth), s.get(Signal::LeftPulseWidth)].into_iter().flatten() {
            self.pairs += 1;
            self.sum_pw_both += pw;
            if pw > 0.0 {
                self.stim_pairs += 1;
                self.stim_sum += pw;
            }
            if threshold.is_some_and(|d| pw > d) {
                self.recruit_pairs += 1;
                self.recruit_sum += pw;
            }
        }
    }

    fn report(&self, r: &mut Report) {
        if self.pairs == 0 {
            return;
        }
        let mean = |sum: f64, k: u64| if k > 0 { sum / k as f64 } else { f64::NAN };
        if r.has(Signal::RightPulseWidth) && r.has(Signal::LeftPulseWidth) {
            r.put("thesis_mean_pulse_width_us", self.sum_pw_both / r.n());
        }
        r.put("mean_pulse_width_stimulated_us", mean(self.stim_sum, self.stim_pairs));
        r.put("stimulated_fraction", self.stim_pairs as f64 / self.pairs as f64);
        if r.has(Signal::RecruitmentThreshold) {
            r.put("mean_pulse_width_recruiting_us", mean(self.recruit_sum, self.recruit_pairs));
            r.put("recruiting_fraction", self.recruit_pairs as f64 / self.pairs as f64);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::synthetic::{num, run};

    #[test]
    fn stimulation_metrics() {
        let m = run(2.0);
        // Stimulated pairs: right 1/4 of samples at 200, left 1/4 at 100 -> mean 150 us,
        // fraction (1/4 + 1/4) / 2 = 0.25.
        assert!((num(&m, "mean_pulse_width_stimulated_us") - 150.0).abs() < 0.5, "{}", num(&m, "mean_pulse_width_stimulated_us"));
        assert!((num(&m, "stimulated_fraction") - 0.25).abs() < 2e-3);
        // Above d_thr = 150 us: only the right leg's 200 us pulses.
        assert!((num(&m, "mean_pulse_width_recruiting_us") - 200.0).abs() < 1e-9);
        assert!((num(&m, "recruiting_fraction") - 0.125).abs() < 2e-3);
        // The thesis's time mean of R + L: 200/4 + 100/4 = 75 us.
        assert!((num(&m, "thesis_mean_pulse_width_us") - 75.0).abs() < 0.1, "{}", num(&m, "thesis_mean_pulse_width_us"));
    }
}
