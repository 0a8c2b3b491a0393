//! [`Line`]: the row description every batch entry takes.

use super::point::Point;
#[cfg(test)]
use glam::{DVec2, DVec3};

/// A line of sample points seen through an affine map: point `i` is
///
/// ```text
/// b_i        = origin + i * step     (per axis; an axis with step 0 stays
///                                     exactly at origin, `-0.0` included)
/// point(i)   = (b_i * pre) * scale + offset
/// ```
///
/// each operation rounded in `f64`, in that order. A row of a grid is
/// [`Line::new`] (`pre = scale = 1`, offset `-0.0`, which adds nothing: `x +
/// (-0.0) == x` bit for bit, also for `x = -0.0`). A field seen at frequency
/// `f` samples [`Line::then_affine`]`(f, -0.0)`, one octave of a fractal sum
/// `then_affine(f_i, offset_i)`; `pre` lets both compose exactly. Batch
/// overrides must give `sample64(line.point(i))` bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line<P> {
    /// The first base point.
    pub origin: P,
    /// Step between base points.
    pub step: P,
    /// First scale applied to each base point.
    pub pre: f64,
    /// Second scale.
    pub scale: f64,
    /// Added last (`-0.0` for none).
    pub offset: P,
}

impl<P: Point> Line<P> {
    /// The plain line `origin + i * step`.
    #[must_use]
    pub fn new(origin: P, step: P) -> Self {
        Line {
            origin,
            step,
            pre: 1.0,
            scale: 1.0,
            offset: P::splat(-0.0),
        }
    }

    /// The plain line from `origin` along axis 0 with step `dx` (a row of an
    /// image).
    #[must_use]
    pub fn along_x(origin: P, dx: f64) -> Self {
        Self::new(origin, P::from_fn(|k| if k == 0 { dx } else { 0.0 }))
    }

    /// Point `i` (see the type docs for the exact formula).
    #[inline]
    #[must_use]
    pub fn point(&self, i: usize) -> P {
        let t = i as f64;
        P::from_fn(|k| {
            let (o, s) = (self.origin.axis(k), self.step.axis(k));
            let b = if s == 0.0 { o } else { o + t * s };
            (b * self.pre) * self.scale + self.offset.axis(k)
        })
    }

    /// True when the offset adds nothing (every component `-0.0`).
    #[must_use]
    pub fn offset_is_none(&self) -> bool {
        (0..P::DIM).all(|k| self.offset.axis(k).to_bits() == (-0.0f64).to_bits())
    }

    /// The line whose points are `point(i) * scale + offset`, when that
    /// composition is exact in the line's form: the original offset is none
    /// and `pre` or `scale` is 1 (else `None`; sample `point(i)` then).
    /// Pass `-0.0` offsets for a pure scale.
    #[must_use]
    pub fn then_affine(&self, scale: f64, offset: P) -> Option<Self> {
        if !self.offset_is_none() {
            return None;
        }
        let pre = if self.scale == 1.0 {
            self.pre
        } else if self.pre == 1.0 {
            self.scale
        } else {
            return None;
        };
        Some(Line {
            pre,
            scale,
            offset,
            ..*self
        })
    }

    /// True when only axis 0 varies (`step` is zero on every other axis):
    /// the rows the lattice kernels take.
    #[must_use]
    pub fn is_along_x(&self) -> bool {
        (1..P::DIM).all(|k| self.step.axis(k) == 0.0)
    }
}

/// [`Line`] with array coordinates, for code written once over a const
/// dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LineD<const D: usize> {
    pub origin: [f64; D],
    pub step: [f64; D],
    pub pre: f64,
    pub scale: f64,
    pub offset: [f64; D],
}

impl<const D: usize> LineD<D> {
    /// Point `i`, as [`Line::point`].
    #[inline]
    pub(crate) fn point(&self, i: usize) -> [f64; D] {
        let t = i as f64;
        std::array::from_fn(|k| {
            let (o, s) = (self.origin[k], self.step[k]);
            let b = if s == 0.0 { o } else { o + t * s };
            (b * self.pre) * self.scale + self.offset[k]
        })
    }

    /// As [`Line::is_along_x`].
    pub(crate) fn is_along_x(&self) -> bool {
        self.step[1..].iter().all(|&s| s == 0.0)
    }
}

impl<P: Point> Line<P> {
    /// The same line with array coordinates (`D == P::DIM`).
    pub(crate) fn to_d<const D: usize>(self) -> LineD<D> {
        LineD {
            origin: super::point::arr(self.origin),
            step: super::point::arr(self.step),
            pre: self.pre,
            scale: self.scale,
            offset: super::point::arr(self.offset),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_follow_the_formula() {
        let l = Line::new(DVec2::new(1.0, -0.0), DVec2::new(0.5, 0.0));
        assert_eq!(l.point(3), DVec2::new(2.5, -0.0));
        assert_eq!(l.point(3).y.to_bits(), (-0.0f64).to_bits());
        let s = l.then_affine(3.0, DVec2::new(-0.0, -0.0)).unwrap();
        assert_eq!(s.point(2), l.point(2) * 3.0);
        let o = s.then_affine(2.0, DVec2::new(0.25, 1.0)).unwrap();
        assert_eq!(o.point(5), (l.point(5) * 3.0) * 2.0 + DVec2::new(0.25, 1.0));
        assert_eq!(o.then_affine(2.0, DVec2::ZERO), None);
        assert_eq!(l.to_d::<2>().point(7), l.point(7).to_array());
        assert!(l.is_along_x() && !Line::new(DVec3::ZERO, DVec3::ONE).is_along_x());
        let x = Line::along_x(DVec3::new(0.0, 1.0, 2.0), 0.1);
        assert_eq!(x.point(10), DVec3::new(1.0, 1.0, 2.0));
        assert_eq!(x.step, DVec3::new(0.1, 0.0, 0.0));
    }
}
