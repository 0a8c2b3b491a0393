//! Test helpers shared by the noises' unit tests.
use crate::field::Field;
use glam::{DVec2, DVec3};

/// Pearson correlation of two equally long samples.
pub fn pearson(a: &[f32], b: &[f32]) -> f64 {
    let n = a.len() as f64;
    let ma = a.iter().map(|&x| x as f64).sum::<f64>() / n;
    let mb = b.iter().map(|&x| x as f64).sum::<f64>() / n;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (&x, &y) in a.iter().zip(b) {
        let (x, y) = (x as f64 - ma, y as f64 - mb);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    sab / (saa * sbb).sqrt()
}

/// `n x n` samples of a 2D field on a grid with spacing `step`.
pub fn grid2(f: &impl Field<DVec2>, n: usize, step: f64) -> Vec<f32> {
    let mut out = vec![0.0; n * n];
    f.fill_grid(
        DVec2::splat(0.123),
        DVec2::new(step, 0.0),
        DVec2::new(0.0, step),
        n,
        &mut out,
    );
    out
}

/// `n x n` samples of a 3D field on an oblique plane (all axes vary).
pub fn grid3(f: &impl Field<DVec3>, n: usize, step: f64) -> Vec<f32> {
    let mut out = vec![0.0; n * n];
    f.fill_grid(
        DVec3::new(0.123, 0.456, 0.789),
        DVec3::new(step, 0.0, 0.37 * step),
        DVec3::new(0.0, step, 0.61 * step),
        n,
        &mut out,
    );
    out
}

/// Max |v| of a sample, asserting every value lies in `[-bound, bound]`.
pub fn check_range(vals: &[f32], bound: f32, what: &str) -> f32 {
    let mut max = 0.0f32;
    for &v in vals {
        assert!(
            v.is_finite() && v.abs() <= bound,
            "{what}: {v} outside ±{bound}"
        );
        max = max.max(v.abs());
    }
    max
}

/// Values along x at `x0 + k * 0.01` (f64 path) vary continuously: no NaN,
/// steps no larger than `max_step`, and at most 5% of steps exactly flat.
pub fn check_continuous_run(vals: &[f32], max_step: f32, what: &str) {
    let mut flat = 0;
    for w in vals.windows(2) {
        assert!(w[0].is_finite() && w[1].is_finite(), "{what}: NaN");
        let d = (w[1] - w[0]).abs();
        assert!(d <= max_step, "{what}: jump {d}");
        flat += usize::from(d == 0.0);
    }
    assert!(
        flat * 20 < vals.len(),
        "{what}: {flat} flat steps of {}",
        vals.len()
    );
}

/// Step of [`check_derivative`], in field units.
pub const FD_H: f64 = 1e-2;

/// True when the whole stencil `p ± 2 FD_H` (every axis) stays inside one
/// lattice cell of `q = p * freq`, at least `1e-3` from its faces (and
/// from the midpoint when `avoid_mid`, for the nearest kernel): there
/// every noise is a polynomial, so the finite difference is exact to
/// O(h^4). Across faces C1 noises have second-derivative kinks.
pub fn stencil_inside(p: &[f64], freq: f64, avoid_mid: bool) -> bool {
    let m = 2.0 * FD_H * freq + 1e-3;
    p.iter().all(|&x| {
        let f = x * freq - (x * freq).floor();
        f > m && f < 1.0 - m && (!avoid_mid || (f - 0.5).abs() > m)
    })
}

/// Asserts the analytic directional derivative `g(0)` of `f(s)` along a
/// line matches the fourth-order central difference
/// `(8 (f(h) - f(-h)) - (f(2h) - f(-2h))) / 12h` (`h = FD_H`; use
/// [`stencil_inside`] to pick points). Its truncation error is O(h^4) and
/// the f32 rounding of the values contributes about `1.5e-6 / h`.
pub fn check_derivative(f: impl Fn(f64) -> (f32, f32), what: &str) {
    let h = FD_H;
    let v = |s: f64| f(s).0 as f64;
    let fd = (8.0 * (v(h) - v(-h)) - (v(2.0 * h) - v(-2.0 * h))) / (12.0 * h);
    let g0 = f(0.0).1;
    assert!(
        (g0 as f64 - fd).abs() <= 5e-4 * (1.0 + g0.abs() as f64),
        "{what}: analytic {g0} vs fd {fd}"
    );
}
