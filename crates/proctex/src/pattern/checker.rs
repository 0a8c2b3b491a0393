//! Checkerboard in 2D and 3D (lecture 6).

use super::stripes::SquareWave;
use super::PatternError;
use crate::field::{Field, ValueGrad2, ValueGrad3};
use crate::param::Range;
use glam::{DVec2, DVec3, Vec2, Vec3};

/// A checkerboard of cubes (3D) or squares (2D, the plane `z = 0` of the 3D
/// one is *not* used: the 2D field has its own two-axis parity).
///
/// Cell `(i, j[, k]) = floor(p / size)`; the value is 1 when `i + j (+ k)` is
/// even and 0 when it is odd, so the cell at the origin is 1. Output in
/// `[0, 1]`. With a positive edge width each axis' parity becomes a smooth
/// square wave `b` and the cells are combined with the smooth exclusive-or
/// `a + b - 2ab` (exact XOR on `{0, 1}`), giving an analytic gradient; with
/// hard edges the gradient is 0.
///
/// ```
/// use proctex::pattern::Checker;
/// use proctex::field::Field;
/// use glam::{DVec2, DVec3};
/// let c = Checker::new(1.0, 0.0).unwrap();
/// // A checker is a field of 2D and of 3D points: the point type says which.
/// assert_eq!(c.sample64(DVec2::new(0.5, 0.5)), 1.0);
/// assert_eq!(c.sample64(DVec3::new(1.5, 0.5, 0.5)), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker {
    size: f64,
    wave: SquareWave,
}

impl Checker {
    /// The range of the edge width, in cells.
    pub const EDGE: Range = Range::closed(0.0, 1.0);

    /// Cells of side `size` (domain units, `> 0`), with smooth edges `edge`
    /// cells wide (`[0, 1]`; `0` = hard edges).
    ///
    /// # Errors
    /// [`PatternError::Range`] for a bad size or edge width.
    pub fn new(size: f64, edge: f64) -> Result<Self, PatternError> {
        Range::positive().check("size", size)?;
        Self::EDGE.check("edge", edge)?;
        // One wave period covers two cells.
        let wave = SquareWave::new(0.5, edge * 0.5)?;
        Ok(Checker { size, wave })
    }

    /// Unit cells with hard edges.
    #[must_use]
    pub fn classic() -> Self {
        Checker::new(1.0, 0.0).expect("valid constants")
    }

    /// Parity of one axis: 1 on odd cells, 0 on even, with its derivative.
    #[inline]
    fn odd(&self, x: f64) -> (f64, f64) {
        let (v, d) = self.wave.eval(x / (2.0 * self.size));
        (1.0 - f64::from(v), -f64::from(d) / (2.0 * self.size))
    }
}

/// Box filtering (lecture 4: the exact pre-filter of a pattern over a
/// pixel's footprint).
impl Checker {
    /// The mean of the hard-edged 2D checker (1 on even cells, 0 on odd)
    /// over the axis-aligned box of extent `width` (domain units per axis,
    /// the footprint) centred on `p`, in `[0, 1]`.
    ///
    /// Exact: the checker is `1/2 + 1/2 q(x) q(y)` with the square wave
    /// `q = +1` on even cells and `-1` on odd ones; `q` integrates to the
    /// triangle wave `Q`, so its mean over `[x - w/2, x + w/2]` is
    /// `(Q(x + w/2) - Q(x - w/2)) / w`, and the separable product is the
    /// product of the means. A width below `1e-9` cells (or non-finite)
    /// on an axis samples that axis at `p`; a non-finite `p` gives the
    /// mean, 1/2. The smooth edges of [`Checker::new`]'s `edge` are not
    /// applied: the box already smooths every edge it covers.
    ///
    /// ```
    /// use proctex::pattern::Checker;
    /// use glam::DVec2;
    /// let c = Checker::classic();
    /// assert_eq!(c.box_filtered(DVec2::new(0.5, 0.5), DVec2::ZERO), 1.0);
    /// // Two whole cells along x: half of each.
    /// assert_eq!(c.box_filtered(DVec2::new(1.0, 0.5), DVec2::new(2.0, 0.0)), 0.5);
    /// ```
    #[must_use]
    pub fn box_filtered(&self, p: DVec2, width: DVec2) -> f64 {
        if !p.is_finite() {
            return 0.5;
        }
        let (p, w) = (p / self.size, width / self.size);
        0.5 + 0.5 * mean_square(p.x, w.x) * mean_square(p.y, w.y)
    }
}

/// Integral of the checker's square wave (`+1` on even cells, `-1` on odd)
/// from 0 to `x` cells: the triangle wave of period 2, range `[0, 1]`.
fn tri(x: f64) -> f64 {
    let u = x.rem_euclid(2.0);
    if u < 1.0 {
        u
    } else {
        2.0 - u
    }
}

/// Mean of the square wave over `[x - w/2, x + w/2]` (cells), in `[-1, 1]`.
fn mean_square(x: f64, w: f64) -> f64 {
    if !(w.is_finite() && w > 1e-9) {
        return if x.rem_euclid(2.0) < 1.0 { 1.0 } else { -1.0 };
    }
    ((tri(x + 0.5 * w) - tri(x - 0.5 * w)) / w).clamp(-1.0, 1.0)
}

#[inline]
fn xor(a: (f64, f64), b: (f64, f64)) -> (f64, f64, f64) {
    // value, d/da, d/db
    (
        a.0 + b.0 - 2.0 * a.0 * b.0,
        1.0 - 2.0 * b.0,
        1.0 - 2.0 * a.0,
    )
}

impl Field<DVec2> for Checker {
    fn sample(&self, p: Vec2) -> f32 {
        Field::<DVec2>::sample_grad64(self, p.as_dvec2()).value
    }
    fn sample64(&self, p: DVec2) -> f32 {
        Field::<DVec2>::sample_grad64(self, p).value
    }
    fn sample_grad(&self, p: Vec2) -> ValueGrad2 {
        Field::<DVec2>::sample_grad64(self, p.as_dvec2())
    }
    fn sample_grad64(&self, p: DVec2) -> ValueGrad2 {
        if !p.is_finite() {
            return ValueGrad2::constant(0.0);
        }
        let (a, b) = (self.odd(p.x), self.odd(p.y));
        let (v, da, db) = xor(a, b);
        ValueGrad2::new((1.0 - v) as f32, -DVec2::new(da * a.1, db * b.1).as_vec2())
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

impl Field<DVec3> for Checker {
    fn sample(&self, p: Vec3) -> f32 {
        Field::<DVec3>::sample_grad64(self, p.as_dvec3()).value
    }
    fn sample64(&self, p: DVec3) -> f32 {
        Field::<DVec3>::sample_grad64(self, p).value
    }
    fn sample_grad(&self, p: Vec3) -> ValueGrad3 {
        Field::<DVec3>::sample_grad64(self, p.as_dvec3())
    }
    fn sample_grad64(&self, p: DVec3) -> ValueGrad3 {
        if !p.is_finite() {
            return ValueGrad3::constant(0.0);
        }
        let (a, b, c) = (self.odd(p.x), self.odd(p.y), self.odd(p.z));
        let (ab, dab_a, dab_b) = xor(a, b);
        let (v, dv_ab, dv_c) = xor((ab, 0.0), c);
        let g = DVec3::new(dv_ab * dab_a * a.1, dv_ab * dab_b * b.1, dv_c * c.1);
        ValueGrad3::new((1.0 - v) as f32, (-g).as_vec3())
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_parity_2d_and_3d() {
        let c = Checker::new(0.5, 0.0).unwrap();
        for j in -6..6 {
            for i in -6..6 {
                let p = DVec2::new((i as f64 + 0.3) * 0.5, (j as f64 + 0.8) * 0.5);
                let want = if (i + j) % 2 == 0 { 1.0 } else { 0.0 };
                assert_eq!(Field::<DVec2>::sample64(&c, p), want, "{i} {j}");
                assert_eq!(Field::<DVec2>::sample_grad64(&c, p).grad, Vec2::ZERO);
                for k in -3..3 {
                    let q = p.extend((k as f64 + 0.5) * 0.5);
                    let want = if (i + j + k) % 2 == 0 { 1.0 } else { 0.0 };
                    assert_eq!(Field::<DVec3>::sample64(&c, q), want, "{i} {j} {k}");
                }
            }
        }
    }

    #[test]
    fn edges_nan_and_errors() {
        let c = Checker::classic();
        // Cells are half-open: [0, 1) belongs to cell 0.
        assert_eq!(Field::<DVec2>::sample64(&c, DVec2::new(0.0, 0.0)), 1.0);
        assert_eq!(Field::<DVec2>::sample64(&c, DVec2::new(1.0, 0.0)), 0.0);
        assert_eq!(Field::<DVec2>::sample64(&c, DVec2::new(-1e-9, 0.5)), 0.0);
        assert_eq!(Field::<DVec2>::sample64(&c, DVec2::new(f64::NAN, 0.5)), 0.0);
        assert_eq!(Field::<DVec3>::sample64(&c, DVec3::INFINITY), 0.0);
        assert!(matches!(
            Checker::new(0.0, 0.0),
            Err(PatternError::Range(_))
        ));
        assert!(matches!(
            Checker::new(1.0, 1.5),
            Err(PatternError::Range(_))
        ));
        // Large coordinates: cells still alternate.
        let x = 1e9;
        assert_ne!(
            Field::<DVec2>::sample64(&c, DVec2::new(x + 0.5, 0.5)),
            Field::<DVec2>::sample64(&c, DVec2::new(x + 1.5, 0.5))
        );
    }

    #[test]
    fn box_filter_matches_brute_force_box_averages() {
        for size in [1.0, 0.25] {
            let c = Checker::new(size, 0.0).unwrap();
            let n = 400;
            for &(s, t, w) in &[
                (0.3, 0.7, 0.5),
                (1.9, -0.2, 1.3),
                (5.5, 2.25, 3.7),
                (0.1, 0.1, 0.05),
            ] {
                let (s, t, w) = (s * size, t * size, w * size);
                let mut sum = 0.0;
                for i in 0..n {
                    for j in 0..n {
                        let p = DVec2::new(
                            s - w / 2.0 + (i as f64 + 0.5) * w / n as f64,
                            t - w / 2.0 + (j as f64 + 0.5) * w / n as f64,
                        );
                        sum += f64::from(Field::<DVec2>::sample64(&c, p));
                    }
                }
                let brute = sum / (n * n) as f64;
                let exact = c.box_filtered(DVec2::new(s, t), DVec2::splat(w));
                assert!(
                    (exact - brute).abs() < 5e-3,
                    "size {size} ({s}, {t}, {w}): {exact} vs {brute}"
                );
            }
        }
    }

    #[test]
    fn box_filter_limits() {
        let c = Checker::classic();
        // Wide boxes average to 1/2, a zero box is the point sample.
        assert!((c.box_filtered(DVec2::new(0.37, 0.81), DVec2::splat(40.0)) - 0.5).abs() < 0.02);
        for p in [
            DVec2::new(0.5, 0.5),
            DVec2::new(1.5, 0.5),
            DVec2::new(-0.5, 2.5),
        ] {
            assert_eq!(
                c.box_filtered(p, DVec2::ZERO),
                f64::from(Field::<DVec2>::sample64(&c, p)),
                "{p}"
            );
        }
        // A box only along x: y is point-sampled.
        assert_eq!(
            c.box_filtered(DVec2::new(1.0, 1.5), DVec2::new(2.0, 0.0)),
            0.5
        );
        assert_eq!(c.box_filtered(DVec2::splat(f64::NAN), DVec2::ONE), 0.5);
        assert_eq!(
            c.box_filtered(DVec2::new(0.5, 0.5), DVec2::splat(f64::INFINITY)),
            1.0
        );
    }

    #[test]
    fn smooth_checker_is_in_range_symmetric_and_has_fd_gradient() {
        let c = Checker::new(1.0, 0.3).unwrap();
        // At a corner all four cells meet: value 1/2.
        assert!((Field::<DVec2>::sample64(&c, DVec2::ZERO) - 0.5).abs() < 1e-6);
        assert_eq!(Field::<DVec2>::sample64(&c, DVec2::new(0.5, 0.5)), 1.0);
        assert_eq!(Field::<DVec2>::sample64(&c, DVec2::new(1.5, 0.5)), 0.0);
        let h = 1e-4;
        for k in 0..300 {
            let p = DVec3::new(
                k as f64 * 0.0173 - 2.0,
                (k as f64 * 0.61).sin() * 2.0,
                (k as f64 * 0.29).cos(),
            );
            let g = Field::<DVec3>::sample_grad64(&c, p);
            assert!((0.0..=1.0).contains(&g.value));
            for (e, gi) in [
                (DVec3::X, g.grad.x),
                (DVec3::Y, g.grad.y),
                (DVec3::Z, g.grad.z),
            ] {
                let fd = (f64::from(Field::<DVec3>::sample64(&c, p + e * h))
                    - f64::from(Field::<DVec3>::sample64(&c, p - e * h)))
                    / (2.0 * h);
                assert!(
                    (fd - f64::from(gi)).abs() < 1e-2 * (1.0 + fd.abs()),
                    "{p} {fd} {gi}"
                );
            }
            let g2 = Field::<DVec2>::sample_grad64(&c, p.truncate());
            let fd = (f64::from(Field::<DVec2>::sample64(&c, p.truncate() + DVec2::X * h))
                - f64::from(Field::<DVec2>::sample64(&c, p.truncate() - DVec2::X * h)))
                / (2.0 * h);
            assert!((fd - f64::from(g2.grad.x)).abs() < 1e-2 * (1.0 + fd.abs()));
        }
    }
}
