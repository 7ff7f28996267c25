//! Locating an event inside a step: the time at which an event function turns positive.
//!
//! The clutch (`clutch::switching`) asks two questions inside an internal step: when does the
//! locked clutch's constraint torque exceed its capacity (break-away), and when does the slip
//! of a slipping clutch reach zero. Both are an event function `g(s)` of the length `s` of a
//! trial step, with `g(0) <= 0 < g(h)`; [`crossing`] brackets its sign change by the Illinois
//! variant of regula falsi. It knows nothing of the clutch and is tested here on functions
//! with known roots.

/// Most iterations of the event search (break-away, slip reaching zero).
pub const EVENT_ITERATIONS: usize = 60;
/// Event times are located to within this (s): far below the 1 ms internal steps.
pub const EVENT_TOLERANCE: f64 = 1e-10;

/// The result of [`crossing`]: `g(lo) <= 0 < g(hi)` and, unless [`EVENT_ITERATIONS`] ran out
/// first, `hi - lo <= EVENT_TOLERANCE`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bracket<P> {
    /// The last length found with `g <= 0` (0 if none was tried there).
    pub lo: f64,
    /// The payload `g` returned at `lo` (`None` for 0).
    pub p_lo: Option<P>,
    /// The first length found with `g > 0`.
    pub hi: f64,
    /// The payload at `hi` (`p_h` for `h`).
    pub p_hi: P,
}

/// Where `g` turns positive in `(0, h]`, given `g(0) = g0 <= 0 < g(h) = g_h` (a `g0` above 0 by
/// round-off counts as 0): a bracket `[lo, hi]` with `g(lo) <= 0 < g(hi)`, shrunk until it is
/// no longer than [`EVENT_TOLERANCE`] or [`EVENT_ITERATIONS`] trials are spent. Trials are
/// placed by the Illinois variant of regula falsi; one that falls within 1 % of an end of the
/// bracket is replaced by its midpoint (bisection). On a smooth event function the
/// interpolated trials come within 1e-6 of the step of the event in at most ten
/// evaluations; the interpolation then lands on the near end, so the far end closes by
/// bisection, and the whole search costs about as many evaluations as bisection alone,
/// `log2(h / EVENT_TOLERANCE)` (24 for a 1 ms step). With several sign changes in `(0, h]`
/// it finds one of them; the event functions here change sign once in an internal step.
/// `g(s)` returns the event function's value at `s` and a payload (the state there), so the
/// caller gets the state at each end without integrating again.
pub fn crossing<P>(h: f64, g0: f64, g_h: f64, p_h: P, mut g: impl FnMut(f64) -> (f64, P)) -> Bracket<P> {
    let (mut lo, mut hi) = (0.0, h);
    let (mut g_lo, mut g_hi) = (g0.min(0.0), g_h);
    let mut p_hi = p_h;
    let mut p_lo = None;
    let mut side = 0i8;
    for _ in 0..EVENT_ITERATIONS {
        if hi - lo <= EVENT_TOLERANCE {
            break;
        }
        let mut mid = if g_hi > g_lo { lo + (hi - lo) * (-g_lo) / (g_hi - g_lo) } else { 0.5 * (lo + hi) };
        // keep the trial strictly inside, and bisect if it hugs an end
        let margin = 0.01 * (hi - lo);
        if !(mid > lo + margin && mid < hi - margin) {
            mid = 0.5 * (lo + hi);
        }
        let (gm, pm) = g(mid);
        if gm <= 0.0 {
            lo = mid;
            g_lo = gm;
            p_lo = Some(pm);
            // the same end moved twice: halve the other end's value (Illinois)
            if side == -1 {
                g_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = mid;
            g_hi = gm;
            p_hi = pm;
            if side == 1 {
                g_lo *= 0.5;
            }
            side = 1;
        }
    }
    Bracket { lo, p_lo, hi, p_hi }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Run [`crossing`] on `g` over `(0, h]` with the trial length as payload; returns the
    /// bracket and the number of evaluations.
    fn locate(h: f64, g: impl Fn(f64) -> f64) -> (Bracket<f64>, usize) {
        let (b, trials) = trials(h, g);
        (b, trials.len())
    }

    /// The same with the trial lengths in order.
    fn trials(h: f64, g: impl Fn(f64) -> f64) -> (Bracket<f64>, Vec<f64>) {
        let mut trials = Vec::new();
        let b = crossing(h, g(0.0), g(h), h, |s| {
            trials.push(s);
            (g(s), s)
        });
        (b, trials)
    }

    /// `root` (to round-off in its formula) is in the bracket, which is no wider than the
    /// tolerance, and `g` has the bracket's signs at its ends.
    fn check(b: &Bracket<f64>, root: f64, g: impl Fn(f64) -> f64) {
        let ulps = 4.0 * f64::EPSILON * root.abs();
        assert!(b.lo <= root + ulps && root - ulps <= b.hi, "{root} outside [{}, {}]", b.lo, b.hi);
        assert!(b.hi - b.lo <= EVENT_TOLERANCE, "bracket {} wide", b.hi - b.lo);
        assert!(g(b.lo) <= 0.0 && g(b.hi) > 0.0);
        // the payloads are those returned at the ends
        assert_eq!(b.p_hi, b.hi);
        assert_eq!(b.p_lo.unwrap_or(0.0), b.lo);
    }

    /// Smooth functions with known roots, on the scale of an internal step (1 ms) and of a
    /// whole second: a trial comes within 1e-6 h of the root in the first ten evaluations,
    /// and the root is bracketed to the tolerance in no more evaluations than bisection
    /// needs, ceil(log2(h / EVENT_TOLERANCE)) (24 for 1 ms, 34 for 1 s), plus one.
    #[test]
    fn smooth_roots_are_bracketed_to_the_tolerance() {
        let cases: [(f64, f64, &dyn Fn(f64) -> f64); 5] = [
            (1e-3, 0.3e-3, &|s: f64| s - 0.3e-3),
            (1e-3, libm::log(2f64) * 1e-3, &|s: f64| libm::exp(s * 1e3) - 2.0),
            (1.0, libm::cbrt(0.1f64), &|s: f64| s.powi(3) - 0.1),
            (1.0, std::f64::consts::FRAC_PI_2 - 0.6, &|s: f64| -libm::cos(s + 0.6)),
            (1.0, 0.999, &|s: f64| (s - 0.999) * (1.0 + 50.0 * s * s)),
        ];
        for (h, root, g) in cases {
            let (b, trials) = trials(h, g);
            let calls = trials.len();
            let bisection = libm::log2(h / EVENT_TOLERANCE).ceil() as usize;
            let near = trials.iter().take(10).map(|s| (s - root).abs()).fold(f64::MAX, f64::min);
            println!("root {root:.6e} in {calls} evaluations (bisection {bisection}); nearest of the first ten {near:.1e}");
            check(&b, root, g);
            assert!(near <= 1e-6 * h, "root {root}: nearest of the first ten trials {near}");
            assert!(calls <= bisection + 1, "root {root}: {calls} evaluations, bisection {bisection}");
        }
    }

    /// A jump (no interpolation helps): the bisection fallback still brackets it to the
    /// tolerance within the iteration limit.
    #[test]
    fn a_discontinuous_event_is_bracketed_by_bisection() {
        let root = 0.123456789e-3;
        let g = |s: f64| if s < root { -1.0 } else { 2.0 };
        let (b, calls) = locate(1e-3, g);
        check(&b, root, g);
        assert!(calls <= EVENT_ITERATIONS);
    }

    /// An event within the tolerance of the start leaves `lo` at 0 with no payload; a start
    /// value slightly above 0 (round-off) is taken as 0.
    #[test]
    fn an_event_at_the_start_has_no_lower_payload() {
        let g = |s: f64| s - 1e-11;
        let (b, _) = locate(1e-3, g);
        assert!(b.hi <= EVENT_TOLERANCE && b.hi >= 1e-11, "hi = {}", b.hi);
        assert!(b.lo == 0.0 && b.p_lo.is_none(), "lo = {}", b.lo);
        let b = crossing(1.0, 1e-15, 1.0, 1.0, |s| (s - 0.25, s));
        assert!((b.lo - 0.25).abs() <= EVENT_TOLERANCE && b.hi - b.lo <= EVENT_TOLERANCE, "{b:?}");
    }

    /// When the iterations run out first, the bracket is still valid (the limit is what
    /// bounds the work on a pathological function).
    #[test]
    fn the_iteration_limit_keeps_a_valid_bracket() {
        // 1e200 s down to 1e-10 s: more than 60 trials can do, as a trial never keeps more
        // than 99 % nor less than 1 % of the bracket
        let root = 0.3e200;
        let g = |s: f64| if s < root { -1.0 } else { 1.0 };
        let (b, calls) = locate(1e200, g);
        assert_eq!(calls, EVENT_ITERATIONS);
        assert!(b.lo <= root && root <= b.hi && b.hi - b.lo > EVENT_TOLERANCE);
        assert!(g(b.lo) <= 0.0 && g(b.hi) > 0.0);
    }
}
