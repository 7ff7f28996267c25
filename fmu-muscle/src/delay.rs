//! The activation delay `T_del` of the Riener model (thesis chapter 4.2.1, Table 4.3:
//! 0.025 s), "introduced to account for finite conduction velocities in the membrane system
//! and the delays from the involved chemical reactions".
//!
//! It delays the input of the calcium dynamics, `a_rf = a_r(d) a_f(f)` (thesis 4.2.1, Figure
//! 4.1; docs/design.md, section "fes_muscle: Riener activation"). The delay line works on a fixed grid of cells of the internal step `dt`,
//! chosen so that `T_del = n dt` exactly: it stores the time average of `a_rf` over each of
//! the last `n` cells in a ring buffer allocated once (at initialisation) and returns, during
//! cell `k`, the average of cell `k - n`. When communication points fall on the cell grid
//! (e.g. 5 ms steps with a 1 ms grid) this is an exact delay of the zero-order-held input;
//! otherwise a change of input inside a cell is smeared over that cell (at most `dt`).

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DelayLine {
    /// Averages of the last `n` completed cells; `buf[head]` is the oldest.
    buf: Vec<f64>,
    head: usize,
    /// Integral of the input over the current cell so far.
    integral: f64,
}

impl DelayLine {
    /// A delay of `n` cells holding `initial` (allocates; call at initialisation only).
    pub fn new(n: usize, initial: f64) -> Self {
        DelayLine { buf: vec![initial; n], head: 0, integral: 0.0 }
    }

    /// Number of cells of delay.
    pub fn cells(&self) -> usize {
        self.buf.len()
    }

    /// The delayed input during the current cell (the input itself when `n = 0`).
    #[inline]
    pub fn output(&self, input: f64) -> f64 {
        if self.buf.is_empty() {
            input
        } else {
            self.buf[self.head]
        }
    }

    /// Account `input` held for `s` seconds in the current cell.
    #[inline]
    pub fn accumulate(&mut self, input: f64, s: f64) {
        self.integral += input * s;
    }

    /// Close the current cell of length `len`: its average becomes the newest entry.
    #[inline]
    pub fn complete_cell(&mut self, len: f64) {
        if !self.buf.is_empty() {
            self.buf[self.head] = if len > 0.0 { self.integral / len } else { 0.0 };
            self.head += 1;
            if self.head == self.buf.len() {
                self.head = 0;
            }
        }
        self.integral = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_by_n_cells() {
        let mut d = DelayLine::new(3, 0.0);
        let mut out = Vec::new();
        for k in 0..8 {
            let u = k as f64;
            out.push(d.output(u));
            d.accumulate(u, 0.25);
            d.accumulate(u, 0.75);
            d.complete_cell(1.0);
        }
        assert_eq!(out, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
        let z = DelayLine::new(0, 0.0);
        assert_eq!(z.output(5.0), 5.0);
    }
}
