//! The field model: scalar and colour functions over 2D and 3D points.
//!
//! Every texture in proctex is a *field*: a pure, deterministic function of a
//! point. Scalar fields ([`Field2`], [`Field3`]) return `f32`; colour fields
//! ([`ColorField2`], [`ColorField3`]) return linear RGB as [`Vec3`].
//!
//! The required surface is tiny (one `sample` method). Everything else has a
//! default that fast implementations override:
//! - `sample64` takes `f64` coordinates; lattice noises override it to split
//!   the point into an integer cell and an f32 fraction in double precision
//!   (full detail at `|x| ~ 1e9`).
//! - `sample_grad` returns the value with its gradient. The default is a
//!   central finite difference; noises override it with the analytic gradient
//!   and report so through `has_analytic_gradient`.
//! - `fill_row` / `fill_grid` evaluate a regular row or grid; SIMD kernels
//!   override these without changing any caller.
//!
//! Fields are `Send + Sync` so a bake can run on any number of threads; since
//! a field is a pure function of its point, the output never depends on the
//! thread count.

use crate::seed::Seed;
use glam::{DVec2, DVec3, Vec2, Vec3};
use std::sync::Arc;

/// Step of the default central finite difference, in field units.
pub const FD_STEP: f64 = 1e-3;

/// A value with its gradient in 2D.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Grad2 {
    /// Field value.
    pub value: f32,
    /// Partial derivatives (d/dx, d/dy).
    pub grad: Vec2,
}

/// A value with its gradient in 3D.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Grad3 {
    /// Field value.
    pub value: f32,
    /// Partial derivatives (d/dx, d/dy, d/dz).
    pub grad: Vec3,
}

impl Grad2 {
    /// A value with the given gradient.
    #[must_use]
    pub const fn new(value: f32, grad: Vec2) -> Self {
        Grad2 { value, grad }
    }
    /// A value with zero gradient.
    #[must_use]
    pub const fn constant(value: f32) -> Self {
        Grad2 {
            value,
            grad: Vec2::ZERO,
        }
    }
}

impl Grad3 {
    /// A value with the given gradient.
    #[must_use]
    pub const fn new(value: f32, grad: Vec3) -> Self {
        Grad3 { value, grad }
    }
    /// A value with zero gradient.
    #[must_use]
    pub const fn constant(value: f32) -> Self {
        Grad3 {
            value,
            grad: Vec3::ZERO,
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

/// A scalar field over the plane.
pub trait Field2: Send + Sync {
    /// The value at `p`. See each implementation for its output range.
    fn sample(&self, p: Vec2) -> f32;

    /// The value at an `f64` point. Defaults to rounding `p` to f32; lattice
    /// noises override it to keep full detail at large coordinates.
    fn sample64(&self, p: DVec2) -> f32 {
        self.sample(p.as_vec2())
    }

    /// The value and its gradient at `p`. Defaults to a central finite
    /// difference of [`Field2::sample64`] with step [`FD_STEP`].
    fn sample_grad(&self, p: Vec2) -> Grad2 {
        self.sample_grad64(p.as_dvec2())
    }

    /// The value and its gradient at an `f64` point.
    fn sample_grad64(&self, p: DVec2) -> Grad2 {
        let h = FD_STEP;
        let gx = (self.sample64(p + DVec2::new(h, 0.0)) - self.sample64(p - DVec2::new(h, 0.0)))
            as f64
            / (2.0 * h);
        let gy = (self.sample64(p + DVec2::new(0.0, h)) - self.sample64(p - DVec2::new(0.0, h)))
            as f64
            / (2.0 * h);
        Grad2::new(self.sample64(p), Vec2::new(gx as f32, gy as f32))
    }

    /// True when `sample_grad` is analytic rather than a finite difference.
    fn has_analytic_gradient(&self) -> bool {
        false
    }

    /// Fills `out[i] = sample64(origin + i * (dx, 0))`.
    fn fill_row(&self, origin: DVec2, dx: f64, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y));
        }
    }

    /// Fills `out[i] = sample_grad64(origin + i * (dx, 0))`: the batch form
    /// of [`Field2::sample_grad64`] (SIMD kernels override it).
    fn fill_row_grad(&self, origin: DVec2, dx: f64, out: &mut [Grad2]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample_grad64(DVec2::new(origin.x + i as f64 * dx, origin.y));
        }
    }

    /// Fills `out[i] = sample_grad64(q_i)` with `q_i = DVec2::new(origin.x +
    /// i * dx, origin.y) * scale + offset`: the gradient form of
    /// [`Field2::fill_row_affine`] (one octave of a fractal sum's gradient
    /// row, see [`Field2::fill_row_grad`] of `Fractal`). The gradient is
    /// with respect to `q_i` (no factor `scale`). Kernel noises override it
    /// with their SIMD kernels; the result is the per-point one bit for bit.
    fn fill_row_grad_affine(
        &self,
        origin: DVec2,
        dx: f64,
        scale: f64,
        offset: DVec2,
        out: &mut [Grad2],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            *o =
                self.sample_grad64(DVec2::new(origin.x + i as f64 * dx, origin.y) * scale + offset);
        }
    }

    /// Fills `out[i] = sample64(DVec2::new(origin.x + i * dx, origin.y) *
    /// scale + offset)`: a row seen through an affine map, e.g. one octave
    /// of a fractal sum (SIMD kernels override it).
    fn fill_row_affine(&self, origin: DVec2, dx: f64, scale: f64, offset: DVec2, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y) * scale + offset);
        }
    }

    /// Fills `out[i] = sample64(DVec2::new(origin.x + i * dx, origin.y) *
    /// scale)`: the row seen at frequency `scale`, as a cloud or solid
    /// texture samples its noise (`noise.sample64(p * f)`). Fractal sums and
    /// the kernel noises override it with their SIMD kernels; the result is
    /// the per-point one bit for bit. (Not `fill_row_affine` with offset 0:
    /// `x * s + 0.0` turns `-0.0` into `+0.0`.)
    fn fill_row_scaled(&self, origin: DVec2, dx: f64, scale: f64, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y) * scale);
        }
    }

    /// Fills `out[i] = sample64((DVec2::new(origin.x + i * dx, origin.y) *
    /// pre) * scale + offset)`, the two products rounded in that order:
    /// one octave of a fractal sum over a row seen at frequency `pre` (what
    /// a sum's [`Field2::fill_row_scaled`] asks of its base noise). With
    /// `pre = 1` it is [`Field2::fill_row_affine`] (`x * 1.0 == x`). Kernel
    /// noises override it.
    fn fill_row_affine_pre(
        &self,
        origin: DVec2,
        dx: f64,
        pre: f64,
        scale: f64,
        offset: DVec2,
        out: &mut [f32],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            let p = DVec2::new(origin.x + i as f64 * dx, origin.y) * pre;
            *o = self.sample64(p * scale + offset);
        }
    }

    /// Fills a row-major `width x (out.len() / width)` grid:
    /// `out[y * width + x] = sample64(origin + (x * step.x, y * step.y))`.
    fn fill_grid(&self, origin: DVec2, step: DVec2, width: usize, out: &mut [f32]) {
        if width == 0 {
            return;
        }
        for (y, row) in out.chunks_mut(width).enumerate() {
            self.fill_row(
                DVec2::new(origin.x, origin.y + y as f64 * step.y),
                step.x,
                row,
            );
        }
    }
}

/// A scalar field over space (a solid texture, a 3D noise).
pub trait Field3: Send + Sync {
    /// The value at `p`. See each implementation for its output range.
    fn sample(&self, p: Vec3) -> f32;

    /// The value at an `f64` point; see [`Field2::sample64`].
    fn sample64(&self, p: DVec3) -> f32 {
        self.sample(p.as_vec3())
    }

    /// The value and its gradient at `p` (default: central finite difference).
    fn sample_grad(&self, p: Vec3) -> Grad3 {
        self.sample_grad64(p.as_dvec3())
    }

    /// The value and its gradient at an `f64` point.
    fn sample_grad64(&self, p: DVec3) -> Grad3 {
        let h = FD_STEP;
        let d = |e: DVec3| {
            ((self.sample64(p + e * h) - self.sample64(p - e * h)) as f64 / (2.0 * h)) as f32
        };
        Grad3::new(
            self.sample64(p),
            Vec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z)),
        )
    }

    /// True when `sample_grad` is analytic rather than a finite difference.
    fn has_analytic_gradient(&self) -> bool {
        false
    }

    /// Fills `out[i] = sample64(origin + i * step)` (a row along any direction).
    fn fill_row(&self, origin: DVec3, step: DVec3, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64(origin + step * i as f64);
        }
    }

    /// Fills `out[i] = sample_grad64(origin + i * step)`: the batch form of
    /// [`Field3::sample_grad64`] (SIMD kernels override it).
    fn fill_row_grad(&self, origin: DVec3, step: DVec3, out: &mut [Grad3]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample_grad64(origin + step * i as f64);
        }
    }

    /// Fills `out[i] = sample_grad64((origin + i * step) * scale + offset)`;
    /// see [`Field2::fill_row_grad_affine`].
    fn fill_row_grad_affine(
        &self,
        origin: DVec3,
        step: DVec3,
        scale: f64,
        offset: DVec3,
        out: &mut [Grad3],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample_grad64((origin + step * i as f64) * scale + offset);
        }
    }

    /// Fills `out[i] = sample64((origin + i * step) * scale + offset)`: a row
    /// seen through an affine map, e.g. one octave of a fractal sum.
    fn fill_row_affine(
        &self,
        origin: DVec3,
        step: DVec3,
        scale: f64,
        offset: DVec3,
        out: &mut [f32],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64((origin + step * i as f64) * scale + offset);
        }
    }

    /// Fills `out[i] = sample64((origin + i * step) * scale)`; see
    /// [`Field2::fill_row_scaled`].
    fn fill_row_scaled(&self, origin: DVec3, step: DVec3, scale: f64, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64((origin + step * i as f64) * scale);
        }
    }

    /// Fills `out[i] = sample64(((origin + i * step) * pre) * scale +
    /// offset)`; see [`Field2::fill_row_affine_pre`].
    fn fill_row_affine_pre(
        &self,
        origin: DVec3,
        step: DVec3,
        pre: f64,
        scale: f64,
        offset: DVec3,
        out: &mut [f32],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.sample64(((origin + step * i as f64) * pre) * scale + offset);
        }
    }

    /// Fills a row-major planar slice: `out[y * width + x] = sample64(origin +
    /// x * du + y * dv)`.
    fn fill_grid(&self, origin: DVec3, du: DVec3, dv: DVec3, width: usize, out: &mut [f32]) {
        if width == 0 {
            return;
        }
        for (y, row) in out.chunks_mut(width).enumerate() {
            self.fill_row(origin + dv * y as f64, du, row);
        }
    }
}

/// A colour field over the plane: linear RGB, nominally in `[0, 1]` per
/// channel (HDR values are allowed; output stages clamp).
pub trait ColorField2: Send + Sync {
    /// Linear RGB at `p`.
    fn color(&self, p: DVec2) -> Vec3;

    /// Fills `out[i] = color(origin + i * (dx, 0))`.
    fn fill_row_rgb(&self, origin: DVec2, dx: f64, out: &mut [Vec3]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.color(DVec2::new(origin.x + i as f64 * dx, origin.y));
        }
    }
}

/// A colour field over space (e.g. wood, marble): linear RGB.
pub trait ColorField3: Send + Sync {
    /// Linear RGB at `p`.
    fn color(&self, p: DVec3) -> Vec3;

    /// Fills `out[i] = color(origin + i * step)`.
    fn fill_row_rgb(&self, origin: DVec3, step: DVec3, out: &mut [Vec3]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.color(origin + step * i as f64);
        }
    }
}

macro_rules! forward_field {
    ($tr:ident, $v:ty, $dv:ty, $step:ty, $g:ty, $($wrapper:ty),*) => {$(
        impl<T: $tr + ?Sized> $tr for $wrapper {
            #[inline]
            fn sample(&self, p: $v) -> f32 { (**self).sample(p) }
            #[inline]
            fn sample64(&self, p: $dv) -> f32 { (**self).sample64(p) }
            #[inline]
            fn sample_grad(&self, p: $v) -> $g { (**self).sample_grad(p) }
            #[inline]
            fn sample_grad64(&self, p: $dv) -> $g { (**self).sample_grad64(p) }
            fn has_analytic_gradient(&self) -> bool { (**self).has_analytic_gradient() }
            #[inline]
            fn fill_row(&self, origin: $dv, step: $step, out: &mut [f32]) {
                (**self).fill_row(origin, step, out)
            }
            #[inline]
            fn fill_row_grad(&self, origin: $dv, step: $step, out: &mut [$g]) {
                (**self).fill_row_grad(origin, step, out)
            }
            #[inline]
            fn fill_row_grad_affine(&self, origin: $dv, step: $step, scale: f64, offset: $dv, out: &mut [$g]) {
                (**self).fill_row_grad_affine(origin, step, scale, offset, out)
            }
            #[inline]
            fn fill_row_affine(&self, origin: $dv, step: $step, scale: f64, offset: $dv, out: &mut [f32]) {
                (**self).fill_row_affine(origin, step, scale, offset, out)
            }
            #[inline]
            fn fill_row_scaled(&self, origin: $dv, step: $step, scale: f64, out: &mut [f32]) {
                (**self).fill_row_scaled(origin, step, scale, out)
            }
            #[inline]
            fn fill_row_affine_pre(&self, origin: $dv, step: $step, pre: f64, scale: f64, offset: $dv, out: &mut [f32]) {
                (**self).fill_row_affine_pre(origin, step, pre, scale, offset, out)
            }
        }
    )*};
}
forward_field!(Field2, Vec2, DVec2, f64, Grad2, &T, Box<T>, Arc<T>);
forward_field!(Field3, Vec3, DVec3, DVec3, Grad3, &T, Box<T>, Arc<T>);

macro_rules! forward_color {
    ($tr:ident, $dv:ty, $step:ty, $($wrapper:ty),*) => {$(
        impl<T: $tr + ?Sized> $tr for $wrapper {
            #[inline]
            fn color(&self, p: $dv) -> Vec3 { (**self).color(p) }
            #[inline]
            fn fill_row_rgb(&self, origin: $dv, step: $step, out: &mut [Vec3]) {
                (**self).fill_row_rgb(origin, step, out)
            }
        }
    )*};
}
forward_color!(ColorField2, DVec2, f64, &T, Box<T>, Arc<T>);
forward_color!(ColorField3, DVec3, DVec3, &T, Box<T>, Arc<T>);

/// Whether `v + 0.0` is `v` bit for bit (false only for `-0.0`): then the
/// fixed coordinate `v + 0.0 * i` of a row along x is `v` for every `i`.
#[inline]
fn keeps_sign(v: f64) -> bool {
    (v + 0.0).to_bits() == v.to_bits()
}

/// A scalar field from a closure (handy in tests and examples).
///
/// ```
/// use proctex::field::{Field2, FnField2};
/// let f = FnField2(|p: glam::DVec2| (p.x * p.y) as f32);
/// assert_eq!(f.sample(glam::Vec2::new(2.0, 3.0)), 6.0);
/// ```
pub struct FnField2<F>(pub F);

impl<F: Fn(DVec2) -> f32 + Send + Sync> Field2 for FnField2<F> {
    fn sample(&self, p: Vec2) -> f32 {
        (self.0)(p.as_dvec2())
    }
    fn sample64(&self, p: DVec2) -> f32 {
        (self.0)(p)
    }
}

/// A 3D scalar field from a closure.
pub struct FnField3<F>(pub F);

impl<F: Fn(DVec3) -> f32 + Send + Sync> Field3 for FnField3<F> {
    fn sample(&self, p: Vec3) -> f32 {
        (self.0)(p.as_dvec3())
    }
    fn sample64(&self, p: DVec3) -> f32 {
        (self.0)(p)
    }
}

/// A 2D view of a 3D field: the plane `z = z0` (how `-3d` presets and solid
/// textures are shown as images).
#[derive(Clone, Debug)]
pub struct Slice<F> {
    /// The solid field.
    pub field: F,
    /// The height of the slicing plane.
    pub z: f64,
}

impl<F: Field3> Field2 for Slice<F> {
    fn sample(&self, p: Vec2) -> f32 {
        self.field
            .sample64(DVec3::new(p.x as f64, p.y as f64, self.z))
    }
    fn sample64(&self, p: DVec2) -> f32 {
        self.field.sample64(p.extend(self.z))
    }
    fn sample_grad64(&self, p: DVec2) -> Grad2 {
        let g = self.field.sample_grad64(p.extend(self.z));
        Grad2::new(g.value, g.grad.truncate())
    }
    fn has_analytic_gradient(&self) -> bool {
        self.field.has_analytic_gradient()
    }
    // The batch forms hand the row to the solid's (a row along x at
    // `(origin.y, z)`). The solid's row formula gives `y + 0.0 * i` and
    // `z + 0.0 * i`, which is `y` and `z` bit for bit unless one is `-0.0`:
    // such rows are sampled point by point, so the result always equals
    // `sample64` per point.
    fn fill_row(&self, origin: DVec2, dx: f64, out: &mut [f32]) {
        if keeps_sign(origin.y) && keeps_sign(self.z) {
            self.field
                .fill_row(origin.extend(self.z), DVec3::new(dx, 0.0, 0.0), out);
        } else {
            for (i, o) in out.iter_mut().enumerate() {
                *o = self.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y));
            }
        }
    }
    fn fill_row_grad(&self, origin: DVec2, dx: f64, out: &mut [Grad2]) {
        if keeps_sign(origin.y) && keeps_sign(self.z) {
            let mut g = vec![Grad3::default(); out.len()];
            self.field
                .fill_row_grad(origin.extend(self.z), DVec3::new(dx, 0.0, 0.0), &mut g);
            for (o, g) in out.iter_mut().zip(g) {
                *o = Grad2::new(g.value, g.grad.truncate());
            }
        } else {
            for (i, o) in out.iter_mut().enumerate() {
                *o = self.sample_grad64(DVec2::new(origin.x + i as f64 * dx, origin.y));
            }
        }
    }
}

impl<F: ColorField3> ColorField2 for Slice<F> {
    fn color(&self, p: DVec2) -> Vec3 {
        self.field.color(p.extend(self.z))
    }
    /// As [`Slice`]'s `fill_row`: the solid's row when that gives the
    /// per-point colours bit for bit.
    fn fill_row_rgb(&self, origin: DVec2, dx: f64, out: &mut [Vec3]) {
        if keeps_sign(origin.y) && keeps_sign(self.z) {
            self.field
                .fill_row_rgb(origin.extend(self.z), DVec3::new(dx, 0.0, 0.0), out);
        } else {
            for (i, o) in out.iter_mut().enumerate() {
                *o = self.color(DVec2::new(origin.x + i as f64 * dx, origin.y));
            }
        }
    }
}

/// A scalar field shown as grey: `rgb = (v, v, v)` after the affine remap
/// `v = value * scale + offset` (e.g. `scale = 0.5, offset = 0.5` maps a
/// signed noise in `[-1, 1]` to `[0, 1]`).
#[derive(Clone, Debug)]
pub struct Grey<F> {
    /// The scalar field.
    pub field: F,
    /// Multiplier applied to the value.
    pub scale: f32,
    /// Offset added after scaling.
    pub offset: f32,
}

impl<F> Grey<F> {
    /// `out[i] = grey(v[i])`.
    fn remap(&self, out: &mut [Vec3], v: &[f32]) {
        for (o, v) in out.iter_mut().zip(v) {
            *o = Vec3::splat(v * self.scale + self.offset);
        }
    }
}

impl<F: Field2> ColorField2 for Grey<F> {
    fn color(&self, p: DVec2) -> Vec3 {
        Vec3::splat(self.field.sample64(p) * self.scale + self.offset)
    }
    fn fill_row_rgb(&self, origin: DVec2, dx: f64, out: &mut [Vec3]) {
        let mut v = vec![0.0; out.len()];
        self.field.fill_row(origin, dx, &mut v);
        self.remap(out, &v);
    }
}

impl<F: Field3> ColorField3 for Grey<F> {
    fn color(&self, p: DVec3) -> Vec3 {
        Vec3::splat(self.field.sample64(p) * self.scale + self.offset)
    }
    fn fill_row_rgb(&self, origin: DVec3, step: DVec3, out: &mut [Vec3]) {
        let mut v = vec![0.0; out.len()];
        self.field.fill_row(origin, step, &mut v);
        self.remap(out, &v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_gradient_is_a_central_difference() {
        let f = FnField2(|p: DVec2| (p.x * p.x + 3.0 * p.y) as f32);
        let g = f.sample_grad(Vec2::new(2.0, 1.0));
        assert!((g.grad.x - 4.0).abs() < 1e-2, "{g:?}");
        assert!((g.grad.y - 3.0).abs() < 1e-2, "{g:?}");
        assert!(!f.has_analytic_gradient());
    }

    #[test]
    fn grid_matches_pointwise() {
        let f = FnField2(|p: DVec2| (p.x * 10.0 + p.y) as f32);
        let mut out = vec![0.0; 12];
        f.fill_grid(DVec2::new(1.0, 2.0), DVec2::new(0.5, 0.25), 4, &mut out);
        for y in 0..3 {
            for x in 0..4 {
                let p = DVec2::new(1.0 + x as f64 * 0.5, 2.0 + y as f64 * 0.25);
                assert_eq!(out[y * 4 + x], f.sample64(p));
            }
        }
    }

    #[test]
    fn slice_reads_the_plane() {
        let f = FnField3(|p: DVec3| p.z as f32);
        let s = Slice { field: f, z: 0.25 };
        assert_eq!(s.sample(Vec2::new(5.0, 7.0)), 0.25);
    }
}
