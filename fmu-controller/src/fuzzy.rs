//! A small generic fuzzy-inference engine (thesis Appendix A.2).
//!
//! - membership functions ([`Mf`]): Gaussian, trapezoidal (the crank-phase sets of
//!   Figure 3.14 c), PI-shaped (the error-sign and crank-side sets of Figures 3.31-3.32) and
//!   the chapter-4 "modified Gaussian" (Figure 4.19, see [`Mf::ModifiedGaussian`]);
//! - input variables ([`FuzzyInput`]): up to [`MAX_SETS`] sets on a universe of discourse
//!   (inputs are saturated into it), optionally periodic (angles);
//! - rule tables ([`RuleBase`]): up to [`MAX_RULES`] rules over up to [`MAX_INPUTS`]
//!   inputs, each rule an antecedent set index per input ([`ANY`] = input not used) and a
//!   consequent index;
//! - [`Mamdani`] inference: AND = min, implication = min (clipping), aggregation = max,
//!   centroid defuzzification (eq. A.8, discrete case) over a fixed universe of
//!   [`UNIVERSE_POINTS`] points whose output-set memberships are tabulated at construction;
//! - [`Sugeno`] inference (zero-order TSK): constant consequents, weighted average (eq. A.9).
//!
//! Rule bases and membership parameters are data (tables and parameter structs built at
//! initialisation); evaluation uses fixed-size arrays only and never allocates.

use serde::{Deserialize, Serialize};

/// Most sets one variable may have.
pub const MAX_SETS: usize = 8;
/// Most inputs one system may have.
pub const MAX_INPUTS: usize = 8;
/// Most rules one system may have.
pub const MAX_RULES: usize = 128;
/// Resolution of the Mamdani output universe (points, both ends included).
pub const UNIVERSE_POINTS: usize = 201;
/// Antecedent marker: the rule does not look at this input.
pub const ANY: u8 = u8::MAX;

/// sigma of Gaussians spaced `spacing` apart that cross at membership 0.5 halfway between
/// their centres ("50 % overlap"): exp(-(spacing/2)^2 / (2 sigma^2)) = 1/2.
pub fn sigma_for_half_overlap(spacing: f64) -> f64 {
    spacing / (2.0 * (2.0 * std::f64::consts::LN_2).sqrt())
}

/// A membership function. Infinite breakpoints give open shoulders.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum Mf {
    /// Membership 0 everywhere (unused slot).
    #[default]
    Zero,
    /// exp(-(x - centre)^2 / (2 sigma^2)).
    Gaussian { centre: f64, sigma: f64 },
    /// 0 below a, rising linearly to 1 at b, 1 on [b, c], falling linearly to 0 at d.
    /// a = b = -inf (or c = d = +inf) gives a left (right) shoulder.
    Trapezoid { a: f64, b: f64, c: f64, d: f64 },
    /// PI-shaped (MATLAB `pimf`): spline S-curve rising over [a, b], 1 on [b, c], spline
    /// Z-curve falling over [c, d]; 0.5 at the middle of each ramp. Infinite a = b or
    /// c = d give shoulders.
    PiShaped { a: f64, b: f64, c: f64, d: f64 },
    /// The chapter-4 "modified Gaussian" (Figure 4.19; its formula is not printed). Read
    /// here as the two-sided Gaussian (MATLAB `gauss2mf`): a Gaussian flank of width
    /// `left_sigma` below `left_centre`, 1 on [left_centre, right_centre], a Gaussian flank
    /// of width `right_sigma` above `right_centre`. With `left_centre = -inf` it is a
    /// left shoulder (VerySlow), with `right_centre = +inf` a right shoulder (VeryFast),
    /// with both centres equal an ordinary Gaussian (Slow, Fast).
    ModifiedGaussian { left_sigma: f64, left_centre: f64, right_sigma: f64, right_centre: f64 },
}

#[inline]
fn gauss(x: f64, c: f64, s: f64) -> f64 {
    let z = (x - c) / s;
    libm::exp(-0.5 * z * z)
}

impl Mf {
    /// Membership of `x`, in [0, 1].
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Mf::Zero => 0.0,
            Mf::Gaussian { centre, sigma } => gauss(x, centre, sigma),
            Mf::Trapezoid { a, b, c, d } => {
                if x < b {
                    if x <= a {
                        0.0
                    } else {
                        (x - a) / (b - a)
                    }
                } else if x <= c {
                    1.0
                } else if x < d {
                    (d - x) / (d - c)
                } else {
                    0.0
                }
            }
            Mf::PiShaped { a, b, c, d } => smf(x, a, b) * zmf(x, c, d),
            Mf::ModifiedGaussian { left_sigma, left_centre, right_sigma, right_centre } => {
                let l = if x < left_centre { gauss(x, left_centre, left_sigma) } else { 1.0 };
                let r = if x > right_centre { gauss(x, right_centre, right_sigma) } else { 1.0 };
                l * r
            }
        }
    }

    /// The point the set stands for (its peak, or the middle of its plateau; for a
    /// shoulder, the finite edge of the plateau).
    pub fn centre(&self) -> f64 {
        fn mid(lo: f64, hi: f64) -> f64 {
            match (lo.is_finite(), hi.is_finite()) {
                (true, true) => 0.5 * (lo + hi),
                (true, false) => lo,
                (false, true) => hi,
                (false, false) => 0.0,
            }
        }
        match *self {
            Mf::Zero => 0.0,
            Mf::Gaussian { centre, .. } => centre,
            Mf::Trapezoid { b, c, .. } | Mf::PiShaped { b, c, .. } => mid(b, c),
            Mf::ModifiedGaussian { left_centre, right_centre, .. } => mid(left_centre, right_centre),
        }
    }
}

/// S-shaped spline rising from 0 at a to 1 at b.
#[inline]
fn smf(x: f64, a: f64, b: f64) -> f64 {
    if x >= b {
        1.0
    } else if x <= a {
        0.0
    } else {
        let m = 0.5 * (a + b);
        let t = (x - a) / (b - a);
        if x <= m {
            2.0 * t * t
        } else {
            let u = (x - b) / (b - a);
            1.0 - 2.0 * u * u
        }
    }
}

/// Z-shaped spline falling from 1 at c to 0 at d.
#[inline]
fn zmf(x: f64, c: f64, d: f64) -> f64 {
    if x <= c {
        1.0
    } else if x >= d {
        0.0
    } else {
        let m = 0.5 * (c + d);
        if x <= m {
            let t = (x - c) / (d - c);
            1.0 - 2.0 * t * t
        } else {
            let u = (x - d) / (d - c);
            2.0 * u * u
        }
    }
}

/// One linguistic variable: its sets and its universe of discourse.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct FuzzyInput {
    pub sets: [Mf; MAX_SETS],
    /// Number of sets in use.
    pub n: usize,
    /// Universe of discourse: inputs are saturated into [lo, hi] before fuzzification
    /// (the usual convention of normalised fuzzy controllers, so a large error keeps
    /// firing the outermost set instead of none). Infinite bounds: no saturation.
    pub lo: f64,
    pub hi: f64,
    /// Period of an angular variable (0 = not periodic); each set sees the input moved
    /// into [centre - period/2, centre + period/2).
    pub period: f64,
}

impl FuzzyInput {
    /// A variable from a list of sets (at most [`MAX_SETS`]).
    pub fn new(sets: &[Mf], lo: f64, hi: f64) -> Self {
        assert!(sets.len() <= MAX_SETS, "at most {MAX_SETS} sets");
        let mut s = [Mf::Zero; MAX_SETS];
        s[..sets.len()].copy_from_slice(sets);
        FuzzyInput { sets: s, n: sets.len(), lo, hi, period: 0.0 }
    }

    /// Mark the variable periodic (angles).
    pub fn periodic(mut self, period: f64) -> Self {
        self.period = period;
        self
    }

    /// `n` Gaussian sets equally spaced over [lo, hi] (the first at lo, the last at hi),
    /// crossing at 0.5 halfway between neighbours (50 % overlap). The centres are placed from
    /// the middle out, `(lo + hi) / 2 + (i - (n - 1) / 2) spacing`, so a symmetric universe has
    /// exactly mirrored sets.
    pub fn gaussian_partition(n: usize, lo: f64, hi: f64) -> Self {
        assert!((2..=MAX_SETS).contains(&n));
        let spacing = (hi - lo) / (n - 1) as f64;
        let sigma = sigma_for_half_overlap(spacing);
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (n - 1) as f64);
        let mut sets = [Mf::Zero; MAX_SETS];
        for (i, s) in sets.iter_mut().enumerate().take(n) {
            *s = Mf::Gaussian { centre: mid + (i as f64 - half) * spacing, sigma };
        }
        FuzzyInput { sets, n, lo, hi, period: 0.0 }
    }

    /// Membership of `x` in every set (slots past `n` are 0).
    #[inline]
    pub fn fuzzify(&self, x: f64, out: &mut [f64; MAX_SETS]) {
        let x = x.clamp(self.lo, self.hi);
        for (i, o) in out.iter_mut().enumerate() {
            *o = if i < self.n {
                let set = &self.sets[i];
                let xi = if self.period > 0.0 {
                    let c = set.centre();
                    c + (x - c + 0.5 * self.period).rem_euclid(self.period) - 0.5 * self.period
                } else {
                    x
                };
                set.eval(xi)
            } else {
                0.0
            };
        }
    }
}

/// How the antecedents of a rule combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum AndOp {
    #[default]
    Min,
    Product,
}

/// IF input_0 is set `antecedent[0]` AND ... THEN consequent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Rule {
    /// Set index per input, [`ANY`] where the rule ignores that input.
    pub antecedent: [u8; MAX_INPUTS],
    /// Output set index (Mamdani) or consequent constant index (Sugeno).
    pub consequent: u8,
}

/// Inputs and rules, shared by both inference types.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RuleBase {
    pub inputs: [FuzzyInput; MAX_INPUTS],
    pub n_inputs: usize,
    #[serde(with = "crate::serde_arr")]
    pub rules: [Rule; MAX_RULES],
    pub n_rules: usize,
    pub and: AndOp,
}

impl RuleBase {
    pub fn new(inputs: &[FuzzyInput], and: AndOp) -> Self {
        assert!(inputs.len() <= MAX_INPUTS, "at most {MAX_INPUTS} inputs");
        let mut ins = [FuzzyInput::default(); MAX_INPUTS];
        ins[..inputs.len()].copy_from_slice(inputs);
        RuleBase { inputs: ins, n_inputs: inputs.len(), rules: [Rule::default(); MAX_RULES], n_rules: 0, and }
    }

    /// Add a rule: one antecedent per input (`ANY` to skip one), and a consequent index
    /// (checked against `n_consequents`).
    pub fn add_rule(&mut self, antecedent: &[u8], consequent: u8, n_consequents: usize) -> Result<(), String> {
        if self.n_rules >= MAX_RULES {
            return Err(format!("more than {MAX_RULES} rules"));
        }
        if antecedent.len() != self.n_inputs {
            return Err(format!("rule has {} antecedents, system has {} inputs", antecedent.len(), self.n_inputs));
        }
        let mut a = [ANY; MAX_INPUTS];
        for (i, &s) in antecedent.iter().enumerate() {
            if s != ANY && s as usize >= self.inputs[i].n {
                return Err(format!("rule antecedent {s} for input {i} which has {} sets", self.inputs[i].n));
            }
            a[i] = s;
        }
        if consequent as usize >= n_consequents {
            return Err(format!("rule consequent {consequent} but only {n_consequents} outputs"));
        }
        self.rules[self.n_rules] = Rule { antecedent: a, consequent };
        self.n_rules += 1;
        Ok(())
    }

    /// Firing strength of every rule for crisp inputs `x` (length `n_inputs`), handed to
    /// `each(rule, strength)` in rule order (no array of strengths to fill and read back).
    #[inline]
    fn fire_each(&self, x: &[f64], mut each: impl FnMut(&Rule, f64)) {
        let mut mu = [[0.0; MAX_SETS]; MAX_INPUTS];
        for i in 0..self.n_inputs {
            self.inputs[i].fuzzify(x[i], &mut mu[i]);
        }
        for rule in &self.rules[..self.n_rules] {
            let mut s = 1.0_f64;
            for (&a, mu_i) in rule.antecedent.iter().zip(mu.iter()).take(self.n_inputs) {
                if a != ANY {
                    let m = mu_i[a as usize];
                    s = match self.and {
                        AndOp::Min => s.min(m),
                        AndOp::Product => s * m,
                    };
                }
            }
            each(rule, s);
        }
    }

    /// Firing strength of every rule for crisp inputs `x`, into `w`.
    #[cfg(test)]
    fn fire(&self, x: &[f64], w: &mut [f64; MAX_RULES]) {
        let mut r = 0;
        self.fire_each(x, |_, s| {
            w[r] = s;
            r += 1;
        });
    }
}

/// Independent partial sums of the centroid (the reduction's lanes).
const LANES: usize = 8;
/// A row of the membership table: the universe padded with zero membership to whole lanes.
const ROW: usize = UNIVERSE_POINTS.div_ceil(LANES) * LANES;
/// The middle point `M = (N - 1) / 2` of the output universe.
const MID: usize = (UNIVERSE_POINTS - 1) / 2;

/// Mamdani system: min implication, max aggregation, centroid defuzzification.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mamdani {
    pub base: RuleBase,
    /// Output sets; `lo`, `hi` are the output universe.
    pub output: FuzzyInput,
    /// Membership of each output set at each universe point, row-major by set, each row
    /// padded with zeros to [`ROW`] points.
    #[serde(with = "crate::serde_arr")]
    table: [f64; MAX_SETS * ROW],
}

impl Mamdani {
    pub fn new(base: RuleBase, output: FuzzyInput) -> Self {
        assert!(output.lo.is_finite() && output.hi.is_finite() && output.hi > output.lo);
        let mut table = [0.0; MAX_SETS * ROW];
        for k in 0..output.n {
            for n in 0..UNIVERSE_POINTS {
                table[k * ROW + n] = output.sets[k].eval(Self::point(&output, n));
            }
        }
        Mamdani { base, output, table }
    }

    /// Universe point `n`, as `(lo + hi) / 2 + (n - M) (hi - lo) / (N - 1)`: mirror points of
    /// a symmetric universe are exact negatives.
    #[inline]
    fn point(output: &FuzzyInput, n: usize) -> f64 {
        let step = (output.hi - output.lo) / (UNIVERSE_POINTS - 1) as f64;
        0.5 * (output.lo + output.hi) + (n as f64 - MID as f64) * step
    }

    /// Clip level of each output set for crisp inputs `x`: the max over the rules concluding
    /// it of their firing strengths.
    #[inline]
    fn clip_levels(&self, x: &[f64]) -> [f64; MAX_SETS] {
        let mut clip = [0.0_f64; MAX_SETS];
        self.base.fire_each(x, |rule, s| {
            let k = rule.consequent as usize;
            clip[k] = clip[k].max(s);
        });
        clip
    }

    /// Crisp output for crisp inputs `x`: the discrete centroid (eq. A.8) of the aggregated
    /// set over the universe's points `y_n = lo + n (hi - lo) / (N - 1)`, computed about the
    /// middle point `M`: `(lo + hi) / 2 + (hi - lo) / (N - 1) * sum_k k (mu_{M+k} - mu_{M-k}) /
    /// sum_n mu_n`, with [`LANES`] independent partial sums (the point-by-point sums
    /// rearranged: the same value to within a few units in the last place, test
    /// `the_lane_sums_match_the_sequential_centroid`; and exactly the middle for an aggregate
    /// symmetric about it, where the point-by-point sum leaves a rounding residue of either
    /// sign). When no rule fires the output is the middle of the universe.
    pub fn eval(&self, x: &[f64]) -> f64 {
        let clip = self.clip_levels(x);
        // the sets that fire: clip level and first row of the table
        let (mut sets, mut active) = ([(0.0_f64, 0_usize); MAX_SETS], 0);
        for (k, &c) in clip[..self.output.n].iter().enumerate() {
            if c > 0.0 {
                sets[active] = (c, k * ROW);
                active += 1;
            }
        }
        let sets = &sets[..active];
        // Lane by lane, the aggregated membership max_k min(c_k, mu_k(y_n)) of a block of
        // points stays in registers while the sets are folded in; the comparisons are written
        // out so they compile to plain min/max instructions (the memberships and clip levels
        // are finite, so f64::min's NaN rule is not needed).
        let mut agg = [0.0_f64; ROW];
        for (b, block) in agg.chunks_exact_mut(LANES).enumerate() {
            for &(c, row) in sets {
                let t = &self.table[row + b * LANES..row + (b + 1) * LANES];
                for l in 0..LANES {
                    let v = if t[l] < c { t[l] } else { c };
                    block[l] = if block[l] > v { block[l] } else { v };
                }
            }
        }
        // The first moment about the middle point M = (N - 1) / 2, paired:
        // sum_k k (mu_{M+k} - mu_{M-k}): an aggregate symmetric about the middle (both inputs
        // at the middle of their universes) gives exactly the middle of the output universe,
        // whatever the rounding, so an output that is 0 by symmetry is 0.
        let (mut mass, mut moment) = ([0.0; LANES], [0.0; LANES]);
        for a in agg.chunks_exact(LANES) {
            for j in 0..LANES {
                mass[j] += a[j];
            }
        }
        for k in 1..=MID {
            moment[k % LANES] += k as f64 * (agg[MID + k] - agg[MID - k]);
        }
        let (den, first) = (mass.iter().sum::<f64>(), moment.iter().sum::<f64>());
        let (lo, hi) = (self.output.lo, self.output.hi);
        if den > 0.0 {
            0.5 * (lo + hi) + (hi - lo) / (UNIVERSE_POINTS - 1) as f64 * (first / den)
        } else {
            0.5 * (lo + hi)
        }
    }

    /// The centroid summed point by point in order (the form before the lane sums), the
    /// reference of the tests.
    #[cfg(test)]
    fn eval_sequential(&self, x: &[f64]) -> f64 {
        let clip = self.clip_levels(x);
        let (mut num, mut den) = (0.0, 0.0);
        for n in 0..UNIVERSE_POINTS {
            let mut m = 0.0_f64;
            for (k, &c) in clip[..self.output.n].iter().enumerate() {
                if c > 0.0 {
                    m = m.max(c.min(self.table[k * ROW + n]));
                }
            }
            num += m * Self::point(&self.output, n);
            den += m;
        }
        if den > 0.0 {
            num / den
        } else {
            0.5 * (self.output.lo + self.output.hi)
        }
    }
}

/// Zero-order Sugeno system: constant consequents, weighted-average defuzzification.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sugeno {
    pub base: RuleBase,
    /// Consequent constants, indexed by a rule's `consequent`.
    pub consequents: [f64; MAX_SETS],
    pub n_consequents: usize,
}

impl Sugeno {
    pub fn new(base: RuleBase, consequents: &[f64]) -> Self {
        assert!(consequents.len() <= MAX_SETS);
        let mut c = [0.0; MAX_SETS];
        c[..consequents.len()].copy_from_slice(consequents);
        Sugeno { base, consequents: c, n_consequents: consequents.len() }
    }

    /// sum(w_i z_i) / sum(w_i) (eq. A.9); 0 when no rule fires.
    pub fn eval(&self, x: &[f64]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        self.base.fire_each(x, |rule, s| {
            num += s * self.consequents[rule.consequent as usize];
            den += s;
        });
        if den > 0.0 {
            num / den
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn tri(a: f64, b: f64, c: f64) -> Mf {
        Mf::Trapezoid { a, b, c: b, d: c }
    }

    #[test]
    fn membership_shapes() {
        let g = Mf::Gaussian { centre: 1.0, sigma: 0.5 };
        assert_abs_diff_eq!(g.eval(1.0), 1.0);
        assert_abs_diff_eq!(g.eval(1.5), libm::exp(-0.5f64), epsilon = 1e-15);
        let t = Mf::Trapezoid { a: 0.0, b: 1.0, c: 2.0, d: 4.0 };
        assert_eq!(t.eval(-1.0), 0.0);
        assert_abs_diff_eq!(t.eval(0.25), 0.25);
        assert_eq!(t.eval(1.5), 1.0);
        assert_abs_diff_eq!(t.eval(3.0), 0.5);
        assert_eq!(t.eval(5.0), 0.0);
        let sh = Mf::Trapezoid { a: f64::NEG_INFINITY, b: f64::NEG_INFINITY, c: 0.0, d: 1.0 };
        assert_eq!(sh.eval(-1e9), 1.0);
        assert_abs_diff_eq!(sh.eval(0.5), 0.5);
        let p = Mf::PiShaped { a: 0.0, b: 2.0, c: 4.0, d: 8.0 };
        assert_abs_diff_eq!(p.eval(1.0), 0.5); // middle of the rising ramp
        assert_abs_diff_eq!(p.eval(0.5), 2.0 * 0.25f64.powi(2));
        assert_eq!(p.eval(3.0), 1.0);
        assert_abs_diff_eq!(p.eval(6.0), 0.5);
        assert_abs_diff_eq!(p.eval(7.0), 2.0 * 0.25f64.powi(2));
        assert_eq!(p.eval(9.0), 0.0);
        let m = Mf::ModifiedGaussian { left_sigma: 1.0, left_centre: 0.0, right_sigma: 2.0, right_centre: 1.0 };
        assert_eq!(m.eval(0.5), 1.0);
        assert_abs_diff_eq!(m.eval(-1.0), libm::exp(-0.5f64), epsilon = 1e-15);
        assert_abs_diff_eq!(m.eval(3.0), libm::exp(-0.5f64), epsilon = 1e-15);
        let vs = Mf::ModifiedGaussian { left_sigma: 1.0, left_centre: f64::NEG_INFINITY, right_sigma: 1.0, right_centre: 0.0 };
        assert_eq!(vs.eval(-100.0), 1.0);
        assert_eq!(vs.centre(), 0.0);
    }

    #[test]
    fn gaussian_partition_overlaps_by_half() {
        let v = FuzzyInput::gaussian_partition(5, -1.0, 1.0);
        let mut mu = [0.0; MAX_SETS];
        for k in 0..4 {
            let mid = -0.75 + 0.5 * k as f64;
            v.fuzzify(mid, &mut mu);
            assert_abs_diff_eq!(mu[k], 0.5, epsilon = 1e-12);
            assert_abs_diff_eq!(mu[k + 1], 0.5, epsilon = 1e-12);
        }
    }

    #[test]
    fn periodic_input_wraps() {
        let v = FuzzyInput::new(&[Mf::Gaussian { centre: 0.0, sigma: 0.3 }], f64::NEG_INFINITY, f64::INFINITY)
            .periodic(std::f64::consts::TAU);
        let mut a = [0.0; MAX_SETS];
        let mut b = [0.0; MAX_SETS];
        v.fuzzify(0.2, &mut a);
        v.fuzzify(0.2 + std::f64::consts::TAU, &mut b);
        assert_abs_diff_eq!(a[0], b[0], epsilon = 1e-12);
        v.fuzzify(std::f64::consts::TAU - 0.2, &mut b);
        assert_abs_diff_eq!(a[0], b[0], epsilon = 1e-12);
    }

    /// One input with two triangular sets whose memberships at x = 0.25 are 0.5 and 0.25
    /// (hand-chosen so the clipped output triangles have their corners on universe points,
    /// where the discrete centroid equals the continuous one).
    fn two_rule_base() -> RuleBase {
        // A1: triangle 0..1 peak 0.5 -> mu(0.25) = 0.5; A2: triangle 0.1875..1 peak 0.4375 -> mu(0.25) = 0.25.
        let input = FuzzyInput::new(&[tri(0.0, 0.5, 1.0), tri(0.1875, 0.4375, 1.0)], 0.0, 1.0);
        let mut base = RuleBase::new(&[input], AndOp::Min);
        base.add_rule(&[0], 0, 2).unwrap();
        base.add_rule(&[1], 1, 2).unwrap();
        base
    }

    #[test]
    fn mamdani_single_rule_centroid() {
        let out = FuzzyInput::new(&[tri(0.2, 0.6, 1.0)], 0.0, 1.0);
        let mut base = two_rule_base();
        base.n_rules = 1;
        let m = Mamdani::new(base, out);
        // Clipped symmetric triangle: centroid at its peak 0.6.
        assert_abs_diff_eq!(m.eval(&[0.25]), 0.6, epsilon = 1e-12);
    }

    #[test]
    fn mamdani_two_rule_centroid_hand_computed() {
        // Output B1: triangle 0..0.4 (peak 0.2), B2: triangle 0.6..1.0 (peak 0.8).
        // Rule 1 clips B1 at 0.5: area = 0.2 - 0.2*0.25 = 0.15, centroid 0.2.
        // Rule 2 clips B2 at 0.25: area = 0.2 - 0.2*0.75^2 = 0.0875, centroid 0.8.
        // Centroid = (0.15*0.2 + 0.0875*0.8) / 0.2375 = 0.1 / 0.2375.
        let out = FuzzyInput::new(&[tri(0.0, 0.2, 0.4), tri(0.6, 0.8, 1.0)], 0.0, 1.0);
        let m = Mamdani::new(two_rule_base(), out);
        let mut mu = [0.0; MAX_SETS];
        m.base.inputs[0].fuzzify(0.25, &mut mu);
        assert_abs_diff_eq!(mu[0], 0.5, epsilon = 1e-15);
        assert_abs_diff_eq!(mu[1], 0.25, epsilon = 1e-15);
        assert_abs_diff_eq!(m.eval(&[0.25]), 0.1 / 0.2375, epsilon = 1e-12);
    }

    /// Two inputs of 7 Gaussian sets on [-20, 20] and [-5, 5], 49 rules concluding
    /// `consequent(i, j)`, a 7-set Gaussian output on [lo, hi].
    fn seven_by_seven(consequent: impl Fn(u8, u8) -> u8, lo: f64, hi: f64) -> Mamdani {
        let inputs = [FuzzyInput::gaussian_partition(7, -20.0, 20.0), FuzzyInput::gaussian_partition(7, -5.0, 5.0)];
        let mut base = RuleBase::new(&inputs, AndOp::Min);
        for i in 0..7u8 {
            for j in 0..7u8 {
                base.add_rule(&[i, j], consequent(i, j), 7).unwrap();
            }
        }
        Mamdani::new(base, FuzzyInput::gaussian_partition(7, lo, hi))
    }

    #[test]
    fn the_lane_sums_match_the_sequential_centroid() {
        // an asymmetric output universe
        let m = seven_by_seven(|i, j| ((i + j) / 2).min(6), -3.0, 500.0);
        let mut worst = 0.0_f64;
        for a in -25..=25 {
            for b in -12..=12 {
                let x = [a as f64 * 0.93, b as f64 * 0.47];
                let (fast, reference) = (m.eval(&x), m.eval_sequential(&x));
                worst = worst.max((fast - reference).abs() / reference.abs().max(1.0));
            }
        }
        assert!(worst < 1e-13, "largest relative difference {worst:e}");
    }

    #[test]
    fn a_symmetric_aggregate_gives_exactly_the_middle() {
        // consequent = the first input's set: mirror-symmetric rules on symmetric universes
        let m = seven_by_seven(|i, _| i, -1.0, 1.0);
        assert_eq!(m.eval(&[0.0, 0.0]), 0.0);
        assert_eq!(m.eval(&[0.0, 3.7]), 0.0);
        // and the point-by-point sum leaves a residue here, or does not: either way within 1e-15
        assert!(m.eval_sequential(&[0.0, 0.0]).abs() < 1e-15);
        // off the middle, odd in the first input
        let (a, b) = (m.eval(&[4.2, 0.0]), m.eval(&[-4.2, 0.0]));
        assert!(a > 0.1 && (a + b).abs() < 1e-15, "{a} {b}");
    }

    #[test]
    fn sugeno_single_and_two_rule_weighted_average() {
        let s = Sugeno::new(two_rule_base(), &[0.2, 0.8]);
        // (0.5*0.2 + 0.25*0.8) / 0.75 = 0.4
        assert_abs_diff_eq!(s.eval(&[0.25]), 0.4, epsilon = 1e-15);
        let mut base = two_rule_base();
        base.n_rules = 1;
        let s1 = Sugeno::new(base, &[0.7, 0.8]);
        assert_abs_diff_eq!(s1.eval(&[0.25]), 0.7, epsilon = 1e-15);
        // No rule fires: 0.
        assert_eq!(s1.eval(&[1.0]), 0.0);
    }

    #[test]
    fn product_and() {
        let a = FuzzyInput::new(&[tri(0.0, 0.5, 1.0)], 0.0, 1.0);
        let mut base = RuleBase::new(&[a, a], AndOp::Product);
        base.add_rule(&[0, 0], 0, 1).unwrap();
        let mut w = [0.0; MAX_RULES];
        base.fire(&[0.25, 0.75], &mut w);
        assert_abs_diff_eq!(w[0], 0.25, epsilon = 1e-15);
        base.and = AndOp::Min;
        base.fire(&[0.25, 0.125], &mut w);
        assert_abs_diff_eq!(w[0], 0.25, epsilon = 1e-15);
    }

    #[test]
    fn bad_rules_rejected() {
        let mut base = two_rule_base();
        assert!(base.add_rule(&[2], 0, 2).is_err());
        assert!(base.add_rule(&[0], 2, 2).is_err());
        assert!(base.add_rule(&[0, 0], 0, 2).is_err());
    }
}
