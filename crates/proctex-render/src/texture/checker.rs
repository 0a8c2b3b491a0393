//! A checkerboard with an exact box filter over the footprint.
//!
//! The 1D square wave `q(x) = +1` on even cells, `-1` on odd ones integrates
//! to the triangle wave `Q(x)`; its mean over `[x - w/2, x + w/2]` is
//! `(Q(x + w/2) - Q(x - w/2)) / w`. The checker is separable,
//! `c = (a + b)/2 + (a - b)/2 q(s) q(t)`, so its box-filtered value is the
//! same expression with each `q` replaced by its mean. The box is the
//! footprint's axis-aligned extent in texture space ([`TexCoord2::width`]).
//! With zero footprint it is the plain point-sampled checker.

use super::{ColorTex2, ScalarTex2, TexCoord2};
use glam::{DVec2, Vec2, Vec3};
use proctex::field::Grad2;

/// A box-filtered checkerboard of unit cells in `st`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilteredChecker {
    /// Colour of the cell at the origin (even `floor(s) + floor(t)`).
    pub a: Vec3,
    /// Colour of the odd cells.
    pub b: Vec3,
    /// When false, the footprint is ignored (point sampling, aliases).
    pub filtered: bool,
}

/// Integral of the square wave from 0 to `x` (period 2, range `[0, 1]`).
fn tri(x: f64) -> f64 {
    let u = x.rem_euclid(2.0);
    if u < 1.0 {
        u
    } else {
        2.0 - u
    }
}

/// Mean of the square wave over `[x - w/2, x + w/2]`, in `[-1, 1]`.
fn mean_square(x: f64, w: f64) -> f64 {
    if !(w > 1e-9) || !w.is_finite() {
        return if x.rem_euclid(2.0) < 1.0 { 1.0 } else { -1.0 };
    }
    ((tri(x + 0.5 * w) - tri(x - 0.5 * w)) / w).clamp(-1.0, 1.0)
}

impl FilteredChecker {
    /// The mix weight of colour `a` in `[0, 1]` (1 on `a` cells).
    #[must_use]
    pub fn weight(&self, tc: &TexCoord2) -> f64 {
        let st = tc.st;
        if !st.is_finite() {
            return 0.5;
        }
        let w = if self.filtered {
            tc.width()
        } else {
            DVec2::ZERO
        };
        0.5 + 0.5 * mean_square(st.x, w.x) * mean_square(st.y, w.y)
    }
}

impl ColorTex2 for FilteredChecker {
    fn color(&self, tc: &TexCoord2) -> Vec3 {
        let k = self.weight(tc) as f32;
        self.b + (self.a - self.b) * k
    }
}

impl ScalarTex2 for FilteredChecker {
    fn value(&self, tc: &TexCoord2) -> f32 {
        self.weight(tc) as f32
    }
    fn grad(&self, tc: &TexCoord2) -> Grad2 {
        // Piecewise constant: zero gradient almost everywhere.
        Grad2::new(self.value(tc), Vec2::ZERO)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(st: DVec2, w: f64) -> TexCoord2 {
        TexCoord2 {
            st,
            dstdx: DVec2::new(w, 0.0),
            dstdy: DVec2::new(0.0, w),
            ..TexCoord2::default()
        }
    }

    #[test]
    fn filtered_checker_matches_brute_force_box_averages() {
        let c = FilteredChecker {
            a: Vec3::ONE,
            b: Vec3::ZERO,
            filtered: true,
        };
        let n = 400;
        for &(s, t, w) in &[
            (0.3, 0.7, 0.5),
            (1.9, -0.2, 1.3),
            (5.5, 2.25, 3.7),
            (0.1, 0.1, 0.05),
        ] {
            let mut sum = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let p = DVec2::new(
                        s - w / 2.0 + (i as f64 + 0.5) * w / n as f64,
                        t - w / 2.0 + (j as f64 + 0.5) * w / n as f64,
                    );
                    let even = (p.x.floor() + p.y.floor()).rem_euclid(2.0) == 0.0;
                    sum += if even { 1.0 } else { 0.0 };
                }
            }
            let brute = sum / (n * n) as f64;
            let exact = c.weight(&at(DVec2::new(s, t), w));
            assert!(
                (exact - brute).abs() < 5e-3,
                "({s}, {t}, {w}): {exact} vs {brute}"
            );
        }
    }

    #[test]
    fn wide_footprints_average_to_grey_and_zero_footprint_is_exact() {
        let c = FilteredChecker {
            a: Vec3::ONE,
            b: Vec3::ZERO,
            filtered: true,
        };
        assert!((c.weight(&at(DVec2::new(0.37, 0.81), 40.0)) - 0.5).abs() < 0.02);
        assert_eq!(c.weight(&at(DVec2::new(0.5, 0.5), 0.0)), 1.0);
        assert_eq!(c.weight(&at(DVec2::new(1.5, 0.5), 0.0)), 0.0);
        let un = FilteredChecker {
            filtered: false,
            ..c
        };
        assert_eq!(un.weight(&at(DVec2::new(0.5, 0.5), 40.0)), 1.0);
        assert_eq!(c.weight(&at(DVec2::splat(f64::NAN), 1.0)), 0.5);
    }
}
