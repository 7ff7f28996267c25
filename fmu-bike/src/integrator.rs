//! Fixed-step explicit Runge-Kutta integration of `y' = f(t, y)` on a state of `N` numbers.
//!
//! Two tableaus: the classic 4th-order method ([`RK4`], 4 stages) and the 5th-order solution
//! of Dormand & Prince (1980) RK5(4)7M used at a fixed step ([`DP5`], 6 stages; the FSAL 7th
//! stage has weight 0 and is not evaluated). [`step`] takes one step of either; it knows
//! nothing of the bike, so it is tested here on equations with known solutions. The plant
//! (`dynamics`) calls it once per internal step, or per part of one where the clutch switches.

use serde::{Deserialize, Serialize};

fmi2_export::modes! {
    /// Internal integrator (FMU parameter `integrator_order`).
    ///
    /// A 4th-order method changes by asymptotically exactly 1/16 when the step is halved, so
    /// "less than 1/16" (the convergence check) holds for RK4 only by the sign of its
    /// 5th-order error term (measured here: 0.0624 with damping, 0.0636-0.0651 without).
    /// The 5th-order default meets it with margin (about 1/32) for 1.5 times the work.
    #[derive(Serialize, Deserialize)]
    pub enum Order {
        /// classic 4th-order Runge-Kutta, 4 stages
        Rk4 = 4 => "rk4",
        /// Dormand-Prince 5th order at a fixed step, 6 stages
        Dp5 = 5 => "dp5",
    }
}

impl Order {
    /// The method's Butcher tableau.
    pub fn tableau(self) -> &'static Tableau {
        match self {
            Order::Rk4 => &RK4,
            Order::Dp5 => &DP5,
        }
    }
}

/// Most stages of a tableau here.
pub const MAX_STAGES: usize = 6;

/// An explicit Runge-Kutta (Butcher) tableau with up to [`MAX_STAGES`] stages: nodes `c`,
/// the strictly lower triangular matrix `a`, weights `b`.
#[derive(Debug)]
pub struct Tableau {
    pub stages: usize,
    pub c: [f64; MAX_STAGES],
    pub a: [[f64; MAX_STAGES]; MAX_STAGES],
    pub b: [f64; MAX_STAGES],
}

/// The classic 4th-order Runge-Kutta method.
pub const RK4: Tableau = Tableau {
    stages: 4,
    c: [0.0, 0.5, 0.5, 1.0, 0.0, 0.0],
    a: [
        [0.0; 6],
        [0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0; 6],
        [0.0; 6],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0, 0.0, 0.0],
};

/// Dormand & Prince (1980) RK5(4)7M, 5th-order weights (the 7th, FSAL stage has weight 0).
pub const DP5: Tableau = Tableau {
    stages: 6,
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0],
    a: [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    ],
    b: [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
};

/// One step of length `h` from `x` with tableau `tab`: `f(s, y)` is the derivative at time
/// `s` into the step (`c_i h`, in stage order) and state `y`. No allocation.
pub fn step<const N: usize>(tab: &Tableau, x: &[f64; N], h: f64, mut f: impl FnMut(f64, &[f64; N]) -> [f64; N]) -> [f64; N] {
    let mut k = [[0.0; N]; MAX_STAGES];
    let mut xt = [0.0; N];
    for st in 0..tab.stages {
        xt.copy_from_slice(x);
        for j in 0..st {
            let a = tab.a[st][j];
            if a != 0.0 {
                for i in 0..N {
                    xt[i] += h * a * k[j][i];
                }
            }
        }
        k[st] = f(tab.c[st] * h, &xt);
    }
    let mut out = *x;
    for st in 0..tab.stages {
        let b = tab.b[st];
        if b != 0.0 {
            for i in 0..N {
                out[i] += h * b * k[st][i];
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrate `f` from `(0, y0)` to `t_end` in `n` equal steps.
    fn integrate<const N: usize>(order: Order, y0: [f64; N], t_end: f64, n: usize, f: impl Fn(f64, &[f64; N]) -> [f64; N]) -> [f64; N] {
        let h = t_end / n as f64;
        let mut y = y0;
        for k in 0..n {
            let t0 = k as f64 * h;
            y = step(order.tableau(), &y, h, |s, y| f(t0 + s, y));
        }
        y
    }

    /// Observed orders log2(e(h) / e(h/2)) over three halvings of `n0` steps, with `err` the
    /// error of the solution after `n` steps.
    fn observed_orders(n0: usize, err: impl Fn(usize) -> f64) -> Vec<f64> {
        let e: Vec<f64> = (0..4).map(|k| err(n0 << k)).collect();
        e.windows(2).map(|w| libm::log2(w[0] / w[1])).collect()
    }

    #[test]
    fn tableaus_are_consistent() {
        for order in [Order::Rk4, Order::Dp5] {
            let tab = order.tableau();
            let sum_b: f64 = tab.b[..tab.stages].iter().sum();
            assert!((sum_b - 1.0).abs() < 1e-15, "{order:?}: sum b = {sum_b}");
            for st in 0..tab.stages {
                let row: f64 = tab.a[st][..st].iter().sum();
                assert!((row - tab.c[st]).abs() < 1e-15, "{order:?} stage {st}: row sum {row} vs c {}", tab.c[st]);
                assert!(tab.a[st][st..].iter().all(|&a| a == 0.0), "{order:?}: not explicit");
            }
        }
    }

    /// Harmonic oscillator `x'' = -x` from (1, 0) over 10 s: exactly (cos t, -sin t). RK4 is
    /// 4th order, DP5 5th order.
    #[test]
    fn harmonic_oscillator_converges_at_the_methods_order() {
        for (order, p, n0) in [(Order::Rk4, 4.0, 50), (Order::Dp5, 5.0, 25)] {
            let err = |n: usize| {
                let y = integrate(order, [1.0, 0.0], 10.0, n, |_, y| [y[1], -y[0]]);
                libm::hypot(y[0] - libm::cos(10f64), y[1] + libm::sin(10f64))
            };
            let orders = observed_orders(n0, err);
            println!("{order:?}: observed orders {orders:?}");
            for o in orders {
                assert!((o - p).abs() < 0.15, "{order:?}: observed order {o}, expected {p}");
            }
        }
    }

    /// A non-autonomous equation checks the stage times: `y' = -2 t y`, `y(0) = 1` has
    /// `y = exp(-t^2)`; a method that evaluated every stage at the step's start would be first
    /// order.
    #[test]
    fn stage_times_follow_the_nodes() {
        for (order, p) in [(Order::Rk4, 4.0), (Order::Dp5, 5.0)] {
            let err = |n: usize| (integrate(order, [1.0], 2.0, n, |t, y| [-2.0 * t * y[0]])[0] - libm::exp(-4f64)).abs();
            let orders = observed_orders(80, err);
            println!("{order:?}: observed orders {orders:?}");
            for o in orders {
                assert!((o - p).abs() < 0.2, "{order:?}: observed order {o}, expected {p}");
            }
        }
    }

    /// Both methods integrate polynomials of degree up to their order exactly: `y' = 5 t^4`
    /// (DP5) and `y' = 4 t^3` (RK4) in one step of 1.3 give `1.3^5`, `1.3^4` to round-off.
    #[test]
    fn polynomials_up_to_the_order_are_exact() {
        let h = 1.3f64;
        let y4 = step(&RK4, &[0.0], h, |t, _| [4.0 * t.powi(3)])[0];
        assert!((y4 - h.powi(4)).abs() < 1e-14, "{y4} vs {}", h.powi(4));
        let y5 = step(&DP5, &[0.0], h, |t, _| [5.0 * t.powi(4)])[0];
        assert!((y5 - h.powi(5)).abs() < 1e-14, "{y5} vs {}", h.powi(5));
        // and one degree more is not (the order is not higher than claimed)
        let y5 = step(&RK4, &[0.0], h, |t, _| [5.0 * t.powi(4)])[0];
        assert!((y5 - h.powi(5)).abs() > 1e-3);
    }
}
