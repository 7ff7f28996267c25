//! `law = 3`: a learned stimulation pattern (not in the thesis; issue 16). Each leg's pulse
//! width is a function of its own crank angle and of the error the other laws see:
//!
//! ```text
//! PW(theta, e) = clamp(B(theta) + G(theta) * e, 0, pulse_width_max)
//! ```
//!
//! with `theta` the leg's own crank angle (right: the crank angle; left: 180 deg later),
//! `e` the error in deg/s of cadence (cadence mode; deg of knee angle in knee mode) and `B`
//! (us) and `G` (us per deg/s) periodic piecewise-linear curves through [`NODES`] values at
//! `0, 30, ..., 330` deg (`pattern_base_1` .. `pattern_base_12`, `pattern_gain_1` ..
//! `pattern_gain_12`). Neither windows nor the fuzzy or PID laws take part; a leg's phase is
//! push while its pulse width is above 0. `fescycle.learn` trains the 24 values with the
//! cross-entropy method on `fescycle.gym`'s vectorised environment, whose policy is this same
//! formula evaluated in numpy, and writes them as this law's parameters.

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Nodes per curve, equally spaced over one revolution.
pub const NODES: usize = 12;

/// The two curves of the pattern.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pattern {
    /// B at `k * 360 / NODES` deg (us).
    pub base: [f64; NODES],
    /// G at `k * 360 / NODES` deg (us per deg/s of cadence error).
    pub gain: [f64; NODES],
}

/// The periodic piecewise-linear interpolation of `nodes` at angle `own` (rad, in [0, 2 pi)).
fn interpolate(nodes: &[f64; NODES], own: f64) -> f64 {
    let x = (own / TAU * NODES as f64).clamp(0.0, NODES as f64);
    let i = (x.floor() as usize).min(NODES - 1);
    let f = x - i as f64;
    nodes[i] * (1.0 - f) + nodes[(i + 1) % NODES] * f
}

impl Pattern {
    /// The pulse width before saturation at the leg's own angle `own` (rad, in [0, 2 pi))
    /// and error `e` (deg/s or deg).
    pub fn unsaturated(&self, own: f64, e: f64) -> f64 {
        interpolate(&self.base, own) + interpolate(&self.gain, own) * e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn ramp() -> Pattern {
        let mut p = Pattern::default();
        for k in 0..NODES {
            p.base[k] = 10.0 * k as f64;
            p.gain[k] = 1.0 + k as f64;
        }
        p
    }

    #[test]
    fn passes_through_its_nodes_and_is_linear_between() {
        let p = ramp();
        for k in 0..NODES {
            let a = k as f64 * TAU / NODES as f64;
            assert!((p.unsaturated(a, 0.0) - 10.0 * k as f64).abs() < 1e-9);
            assert!((p.unsaturated(a, 2.0) - (10.0 * k as f64 + 2.0 * (1.0 + k as f64))).abs() < 1e-9);
        }
        // Half-way between nodes 2 and 3 (75 deg).
        assert!((p.unsaturated(75.0 * PI / 180.0, 0.0) - 25.0).abs() < 1e-9);
    }

    #[test]
    fn is_periodic() {
        let p = ramp();
        // Between the last node (330 deg, 110 us) and node 0 (360 deg, 0 us).
        assert!((p.unsaturated(345.0 * PI / 180.0, 0.0) - 55.0).abs() < 1e-9);
        assert!((p.unsaturated(TAU - 1e-12, 0.0)).abs() < 1e-6);
        assert!((p.unsaturated(0.0, 0.0)).abs() < 1e-12);
    }
}
