//! Second-order forward-mode dual numbers ("jets") in one variable, the crank angle.
//!
//! A [`Jet`] carries `f(theta)`, `f'(theta)` and `f''(theta)`. Every kinematic quantity of
//! the legs is computed once as a jet from `theta`, so the joint Jacobians
//! `d(phi)/d(theta)`, the crank-referred inertia `I(theta)` and its exact derivative
//! `I'(theta)` come out of the closed-form kinematics without finite differences. The
//! exactness of `I'` is what makes the integrated energy balance close (see `energy`).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `f`, `f'`, `f''` of one function of the crank angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    pub v: f64,
    pub d: f64,
    pub dd: f64,
}

impl Jet {
    #[inline]
    pub const fn new(v: f64, d: f64, dd: f64) -> Self {
        Jet { v, d, dd }
    }
    /// A constant (zero derivatives).
    #[inline]
    pub const fn c(v: f64) -> Self {
        Jet { v, d: 0.0, dd: 0.0 }
    }
    /// The independent variable itself (`d = 1`).
    #[inline]
    pub const fn var(v: f64) -> Self {
        Jet { v, d: 1.0, dd: 0.0 }
    }
    #[inline]
    pub fn scale(self, k: f64) -> Self {
        Jet::new(self.v * k, self.d * k, self.dd * k)
    }
    #[inline]
    pub fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        let d = self.d / (2.0 * s);
        // (sqrt f)'' = f''/(2 s) - f'^2/(4 s^3)
        let dd = self.dd / (2.0 * s) - self.d * self.d / (4.0 * s * s * s);
        Jet::new(s, d, dd)
    }
    #[inline]
    pub fn sin(self) -> Self {
        let (s, c) = libm::sincos(self.v);
        Jet::new(s, c * self.d, c * self.dd - s * self.d * self.d)
    }
    #[inline]
    pub fn cos(self) -> Self {
        let (s, c) = libm::sincos(self.v);
        Jet::new(c, -s * self.d, -s * self.dd - c * self.d * self.d)
    }
    #[inline]
    pub fn exp(self) -> Self {
        let e = libm::exp(self.v);
        Jet::new(e, e * self.d, e * (self.dd + self.d * self.d))
    }
    /// `atan2(y, x)` with its first and second derivatives.
    #[inline]
    pub fn atan2(y: Jet, x: Jet) -> Jet {
        let r2 = x.v * x.v + y.v * y.v;
        let num = x.v * y.d - y.v * x.d; // x y' - y x'
        let d = num / r2;
        // num' = x y'' - y x'' (the x' y' terms cancel); r2' = 2 (x x' + y y')
        let num_d = x.v * y.dd - y.v * x.dd;
        let r2_d = 2.0 * (x.v * x.d + y.v * y.d);
        let dd = (num_d * r2 - num * r2_d) / (r2 * r2);
        Jet::new(libm::atan2(y.v, x.v), d, dd)
    }
}

impl Add for Jet {
    type Output = Jet;
    #[inline]
    fn add(self, o: Jet) -> Jet {
        Jet::new(self.v + o.v, self.d + o.d, self.dd + o.dd)
    }
}
impl Sub for Jet {
    type Output = Jet;
    #[inline]
    fn sub(self, o: Jet) -> Jet {
        Jet::new(self.v - o.v, self.d - o.d, self.dd - o.dd)
    }
}
impl Neg for Jet {
    type Output = Jet;
    #[inline]
    fn neg(self) -> Jet {
        Jet::new(-self.v, -self.d, -self.dd)
    }
}
impl Mul for Jet {
    type Output = Jet;
    #[inline]
    fn mul(self, o: Jet) -> Jet {
        Jet::new(
            self.v * o.v,
            self.d * o.v + self.v * o.d,
            self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        )
    }
}
impl Div for Jet {
    type Output = Jet;
    #[inline]
    fn div(self, o: Jet) -> Jet {
        let q = self.v / o.v;
        let d = (self.d - q * o.d) / o.v;
        // q'' = (f'' - 2 q' g' - q g'') / g
        let dd = (self.dd - 2.0 * d * o.d - q * o.dd) / o.v;
        Jet::new(q, d, dd)
    }
}

/// A planar vector of jets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JVec {
    pub x: Jet,
    pub y: Jet,
}

impl JVec {
    #[inline]
    pub const fn new(x: Jet, y: Jet) -> Self {
        JVec { x, y }
    }
    #[inline]
    pub fn add(self, o: JVec) -> JVec {
        JVec::new(self.x + o.x, self.y + o.y)
    }
    #[inline]
    pub fn sub(self, o: JVec) -> JVec {
        JVec::new(self.x - o.x, self.y - o.y)
    }
    #[inline]
    pub fn scale(self, k: f64) -> JVec {
        JVec::new(self.x.scale(k), self.y.scale(k))
    }
    #[inline]
    pub fn mul(self, k: Jet) -> JVec {
        JVec::new(self.x * k, self.y * k)
    }
    /// Rotated by +90 deg (counter-clockwise).
    #[inline]
    pub fn perp(self) -> JVec {
        JVec::new(-self.y, self.x)
    }
    /// Squared speed `|p'|^2` and its derivative `2 p'.p''`.
    #[inline]
    pub fn speed2(self) -> (f64, f64) {
        (
            self.x.d * self.x.d + self.y.d * self.y.d,
            2.0 * (self.x.d * self.x.dd + self.y.d * self.y.dd),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Compare a jet with central differences of its value function (tests only).
    fn check(f: impl Fn(Jet) -> Jet, x: f64) {
        let j = f(Jet::var(x));
        let h = 1e-4;
        let v = |x: f64| f(Jet::var(x)).v;
        let d = (v(x + h) - v(x - h)) / (2.0 * h);
        let dd = (v(x + h) - 2.0 * v(x) + v(x - h)) / (h * h);
        assert!((j.d - d).abs() < 1e-6 * (1.0 + d.abs()), "d {} vs {}", j.d, d);
        assert!((j.dd - dd).abs() < 1e-4 * (1.0 + dd.abs()), "dd {} vs {}", j.dd, dd);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for &x in &[0.3, 1.1, 2.5, -0.7] {
            check(|t| t.sin() * t.cos() + t * t, x);
            check(|t| (t * t + Jet::c(1.0)).sqrt() / (t.cos() + Jet::c(2.0)), x);
            check(|t| Jet::atan2(t.sin() + Jet::c(0.2), t.cos().scale(2.0) - Jet::c(0.1)), x);
            check(|t| (t.scale(0.5)).exp() - t.cos().exp(), x);
        }
    }
}
