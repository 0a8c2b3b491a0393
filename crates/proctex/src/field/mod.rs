//! The field model: scalar and colour functions over 2D, 3D and 4D points.
//!
//! Every texture in proctex is a *field*: a pure, deterministic function of a
//! point. [`Field<P>`] returns `f32` at a point `P` ([`DVec2`], [`DVec3`] or
//! [`DVec4`]); [`ColorField<P>`] returns linear RGB as [`Vec3`].
//!
//! # The interface
//! One required method, `sample` (the value at an `f32` point). Everything
//! else has a default that fast implementations override:
//! - `sample64` takes `f64` coordinates; lattice noises override it to split
//!   the point into an integer cell and an f32 fraction in double precision
//!   (full detail at `|x| ~ 1e9`).
//! - `sample_grad64` returns the value with its gradient. The default is a
//!   central finite difference; noises override it with the analytic gradient
//!   and report so through `has_analytic_gradient`.
//! - Four batch entries evaluate many points at once; SIMD kernels override
//!   them without changing any caller:
//!   [`Field::sample_line`] and [`Field::sample_line_grad`] take a [`Line`]
//!   (points `origin + i * step` seen through an affine map: a row of a
//!   grid, or one octave of a fractal sum over it), and
//!   [`Field::sample_points`] and [`Field::sample_points_grad`] take an
//!   arbitrary slice of points (ray hits, mesh vertices, particles).
//!
//! `fill_row` and `fill_grid` are conveniences over `sample_line`.
//!
//! **Rule for every batch override:** it equals its per-point method bit for
//! bit for every input, including lines along any direction, `-0.0`, huge
//! and non-finite coordinates (each override has such a test).
//!
//! Fields are `Send + Sync` so a bake can run on any number of threads; since
//! a field is a pure function of its point, the output never depends on the
//! thread count.

mod adapt;
mod fd;
mod line;
mod point;

pub use adapt::{Extend, FnField, Grey, Slice};
pub use fd::central_difference_points;
pub use line::Line;
pub(crate) use line::LineD;
pub(crate) use point::{arr, arr32};
pub use point::{Dim, Dims, GradVec, Point, PointOf};

use crate::seed::Seed;
#[cfg(test)]
use glam::{DVec2, DVec3, DVec4};
use glam::{Vec2, Vec3, Vec4};
use std::sync::Arc;

/// Step of the default central finite difference, in field units.
pub const FD_STEP: f64 = 1e-3;

/// A field value with its gradient (`G` is [`Vec2`], [`Vec3`] or [`Vec4`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ValueGrad<G> {
    /// Field value.
    pub value: f32,
    /// Partial derivatives, one per axis.
    pub grad: G,
}

/// A value with its gradient in 2D.
pub type ValueGrad2 = ValueGrad<Vec2>;
/// A value with its gradient in 3D.
pub type ValueGrad3 = ValueGrad<Vec3>;
/// A value with its gradient in 4D.
pub type ValueGrad4 = ValueGrad<Vec4>;

impl<G: GradVec> ValueGrad<G> {
    /// A value with the given gradient.
    #[must_use]
    pub const fn new(value: f32, grad: G) -> Self {
        ValueGrad { value, grad }
    }

    /// A value with zero gradient.
    #[must_use]
    pub fn constant(value: f32) -> Self {
        ValueGrad {
            value,
            grad: G::default(),
        }
    }
}

/// A field that can be rebuilt with another seed but otherwise identical
/// parameters. Fractal sums use it to give every octave its own seed
/// (`seed.derive(octave)`), so octaves are decorrelated without offsets and
/// periodic variants stay exactly periodic.
pub trait Reseed: Sized {
    /// A copy of `self` drawing its randomness from `seed`.
    #[must_use]
    fn reseed(&self, seed: Seed) -> Self;
}

/// A scalar field over points `P` ([`DVec2`], [`DVec3`], [`DVec4`]).
///
/// See the [module docs](self) for the interface and the rule every batch
/// override follows.
pub trait Field<P: Point>: Send + Sync {
    /// The value at an `f32` point. See each implementation for its output
    /// range.
    fn sample(&self, p: P::F32) -> f32;

    /// The value at an `f64` point. Defaults to rounding `p` to f32; lattice
    /// noises override it to keep full detail at large coordinates.
    fn sample64(&self, p: P) -> f32 {
        self.sample(p.to_f32())
    }

    /// The value and its gradient at an `f32` point (default: the `f64`
    /// entry point).
    fn sample_grad(&self, p: P::F32) -> ValueGrad<P::G> {
        self.sample_grad64(P::from_f32(p))
    }

    /// The value and its gradient at an `f64` point. Defaults to a central
    /// finite difference of [`Field::sample64`] with step [`FD_STEP`].
    fn sample_grad64(&self, p: P) -> ValueGrad<P::G> {
        let h = FD_STEP;
        let g = P::G::from_fn(|k| {
            let e = P::unit(k) * h;
            ((self.sample64(p + e) - self.sample64(p - e)) as f64 / (2.0 * h)) as f32
        });
        ValueGrad::new(self.sample64(p), g)
    }

    /// True when `sample_grad` is analytic rather than a finite difference.
    fn has_analytic_gradient(&self) -> bool {
        false
    }

    /// Fills `out[i] = sample64(line.point(i))`.
    fn sample_line(&self, line: &Line<P>, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64(line.point(i));
        }
    }

    /// Fills `out[i] = sample_grad64(line.point(i))`: the gradient is with
    /// respect to the point itself (no factor of the line's scale).
    fn sample_line_grad(&self, line: &Line<P>, out: &mut [ValueGrad<P::G>]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample_grad64(line.point(i));
        }
    }

    /// Fills `out[i] = sample64(points[i])` for `i < min(len)`.
    fn sample_points(&self, points: &[P], out: &mut [f32]) {
        for (o, &p) in out.iter_mut().zip(points) {
            *o = self.sample64(p);
        }
    }

    /// Fills `out[i] = sample_grad64(points[i])` for `i < min(len)`.
    fn sample_points_grad(&self, points: &[P], out: &mut [ValueGrad<P::G>]) {
        for (o, &p) in out.iter_mut().zip(points) {
            *o = self.sample_grad64(p);
        }
    }

    /// Fills `out[i] = sample64(origin + i * step)` (see [`Line::new`] for
    /// the exact point formula): [`Field::sample_line`] on a plain line.
    fn fill_row(&self, origin: P, step: P, out: &mut [f32]) {
        self.sample_line(&Line::new(origin, step), out);
    }

    /// Fills a row-major grid `width` wide: `out[y * width + x] =
    /// sample64(origin + x * du + y * dv)`, a row at a time through
    /// [`Field::sample_line`] (the row origins `origin + y * dv` rounded
    /// once per row).
    fn fill_grid(&self, origin: P, du: P, dv: P, width: usize, out: &mut [f32]) {
        if width == 0 {
            return;
        }
        for (y, row) in out.chunks_mut(width).enumerate() {
            self.sample_line(&Line::new(Line::new(origin, dv).point(y), du), row);
        }
    }
}

/// A colour field over points `P`: linear RGB, nominally in `[0, 1]` per
/// channel (HDR values are allowed; output stages clamp).
pub trait ColorField<P: Point>: Send + Sync {
    /// Linear RGB at `p`.
    fn color(&self, p: P) -> Vec3;

    /// Fills `out[i] = color(line.point(i))`.
    fn color_line(&self, line: &Line<P>, out: &mut [Vec3]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.color(line.point(i));
        }
    }

    /// Fills `out[i] = color(points[i])` for `i < min(len)`.
    fn color_points(&self, points: &[P], out: &mut [Vec3]) {
        for (o, &p) in out.iter_mut().zip(points) {
            *o = self.color(p);
        }
    }

    /// Fills `out[i] = color(origin + i * step)`: [`ColorField::color_line`]
    /// on a plain line.
    fn fill_row_rgb(&self, origin: P, step: P, out: &mut [Vec3]) {
        self.color_line(&Line::new(origin, step), out);
    }
}

/// `out[i] = field.sample64(line.point(i) * s)`: a field seen at frequency
/// `s` (how solid textures and clouds sample their noise), through the
/// field's own line when the scale composes exactly
/// ([`Line::then_affine`]) and its point batch otherwise.
pub(crate) fn sample_line_scaled<P: Point, F: Field<P> + ?Sized>(
    field: &F,
    line: &Line<P>,
    s: f64,
    out: &mut [f32],
) {
    match line.then_affine(s, P::splat(-0.0)) {
        Some(l) => field.sample_line(&l, out),
        None => {
            let q: Vec<P> = (0..out.len()).map(|i| line.point(i) * s).collect();
            field.sample_points(&q, out);
        }
    }
}

/// `out[i] = field.sample64(points[i] * s)` through the point batch.
pub(crate) fn sample_points_scaled<P: Point, F: Field<P> + ?Sized>(
    field: &F,
    points: &[P],
    s: f64,
    out: &mut [f32],
) {
    let q: Vec<P> = points.iter().map(|&p| p * s).collect();
    field.sample_points(&q, out);
}

macro_rules! forward {
    ($($wrapper:ty),*) => {$(
        impl<P: Point, T: Field<P> + ?Sized> Field<P> for $wrapper {
            #[inline]
            fn sample(&self, p: P::F32) -> f32 { (**self).sample(p) }
            #[inline]
            fn sample64(&self, p: P) -> f32 { (**self).sample64(p) }
            #[inline]
            fn sample_grad(&self, p: P::F32) -> ValueGrad<P::G> { (**self).sample_grad(p) }
            #[inline]
            fn sample_grad64(&self, p: P) -> ValueGrad<P::G> { (**self).sample_grad64(p) }
            fn has_analytic_gradient(&self) -> bool { (**self).has_analytic_gradient() }
            fn sample_line(&self, line: &Line<P>, out: &mut [f32]) {
                (**self).sample_line(line, out)
            }
            fn sample_line_grad(&self, line: &Line<P>, out: &mut [ValueGrad<P::G>]) {
                (**self).sample_line_grad(line, out)
            }
            fn sample_points(&self, points: &[P], out: &mut [f32]) {
                (**self).sample_points(points, out)
            }
            fn sample_points_grad(&self, points: &[P], out: &mut [ValueGrad<P::G>]) {
                (**self).sample_points_grad(points, out)
            }
        }

        impl<P: Point, T: ColorField<P> + ?Sized> ColorField<P> for $wrapper {
            #[inline]
            fn color(&self, p: P) -> Vec3 { (**self).color(p) }
            fn color_line(&self, line: &Line<P>, out: &mut [Vec3]) {
                (**self).color_line(line, out)
            }
            fn color_points(&self, points: &[P], out: &mut [Vec3]) {
                (**self).color_points(points, out)
            }
        }
    )*};
}
forward!(&T, Box<T>, Arc<T>);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_gradient_is_a_central_difference() {
        let f = FnField(|p: DVec2| (p.x * p.x + 3.0 * p.y) as f32);
        let g = f.sample_grad(Vec2::new(2.0, 1.0));
        assert!((g.grad.x - 4.0).abs() < 1e-2, "{g:?}");
        assert!((g.grad.y - 3.0).abs() < 1e-2, "{g:?}");
        assert!(!f.has_analytic_gradient());
        let f = FnField(|p: DVec4| (p.w * 2.0) as f32);
        let g = f.sample_grad64(DVec4::new(0.0, 1.0, 2.0, 3.0));
        assert_eq!(g.value, 6.0);
        assert!((g.grad - Vec4::new(0.0, 0.0, 0.0, 2.0)).abs().max_element() < 1e-3);
    }

    #[test]
    fn grid_matches_pointwise() {
        let f = FnField(|p: DVec2| (p.x * 10.0 + p.y) as f32);
        let mut out = vec![0.0; 12];
        let (o, du, dv) = (
            DVec2::new(1.0, 2.0),
            DVec2::new(0.5, 0.0),
            DVec2::new(0.0, 0.25),
        );
        f.fill_grid(o, du, dv, 4, &mut out);
        for y in 0..3 {
            for x in 0..4 {
                let p = DVec2::new(1.0 + x as f64 * 0.5, 2.0 + y as f64 * 0.25);
                assert_eq!(out[y * 4 + x], f.sample64(p));
            }
        }
        f.fill_grid(o, du, dv, 0, &mut out);
    }

    #[test]
    fn wrappers_forward_every_batch_entry() {
        let f: Box<dyn Field<DVec3>> = Box::new(FnField(|p: DVec3| (p.x - p.z) as f32));
        let pts = [DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.0, 0.0, 0.5)];
        let mut out = [0.0; 2];
        f.sample_points(&pts, &mut out);
        assert_eq!(out, [-2.0, -1.5]);
        let mut g = [ValueGrad3::default(); 2];
        fn through<F: Field<DVec3>>(f: F, p: &[DVec3], g: &mut [ValueGrad3]) {
            f.sample_points_grad(p, g);
        }
        through(&f, &pts, &mut g);
        assert_eq!(g[1].value, -1.5);
        let a: Arc<dyn Field<DVec3>> = Arc::from(f);
        a.fill_row(DVec3::ZERO, DVec3::X, &mut out);
        assert_eq!(out, [0.0, 1.0]);
    }
}
