//! Standard test problems (for this crate's tests and for a quick `fescycle optimize` smoke test).

/// Sphere, `sum x_i^2`; minimum 0 at the origin.
pub fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// Rastrigin, `10 n + sum (x_i^2 - 10 cos 2 pi x_i)`, usually on `[-5.12, 5.12]^n`; minimum 0 at
/// the origin, local minima near every integer point (value about `sum k_i^2` there).
pub fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64 + x.iter().map(|v| v * v - 10.0 * libm::cos(2.0 * std::f64::consts::PI * v)).sum::<f64>()
}

/// ZDT1 (Zitzler, Deb and Thiele 2000) on `[0, 1]^n` (n = 30 usually): `f1 = x1`,
/// `g = 1 + 9 sum_{i>1} x_i / (n-1)`, `f2 = g (1 - sqrt(f1 / g))`. True front: `g = 1`,
/// `f2 = 1 - sqrt(f1)`, `f1` in [0, 1].
pub fn zdt1(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let f1 = x[0];
    let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (n - 1) as f64;
    vec![f1, g * (1.0 - (f1 / g).sqrt())]
}

/// Hypervolume of the true ZDT1 front against a reference `(r1, r2)` with `r1, r2 >= 1`:
/// `int_0^1 (r2 - 1 + sqrt f1) df1 + (r1 - 1) r2 = r2 - 1/3 + (r1 - 1) r2`
/// (0.876666... for the usual (1.1, 1.1)).
pub fn zdt1_front_hypervolume(r1: f64, r2: f64) -> f64 {
    assert!(r1 >= 1.0 && r2 >= 1.0);
    r2 - 1.0 / 3.0 + (r1 - 1.0) * r2
}

/// Wrap a plain per-point objective function into the batch callback the driver wants.
pub fn batch<F>(f: F) -> impl FnMut(&[Vec<f64>]) -> Vec<Result<Vec<f64>, String>>
where
    F: Fn(&[f64]) -> Vec<f64>,
{
    move |xs: &[Vec<f64>]| xs.iter().map(|x| Ok(f(x))).collect()
}
