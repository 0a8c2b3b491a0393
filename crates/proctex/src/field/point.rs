//! The point and gradient vector types fields are generic over.

use glam::{DVec2, DVec3, DVec4, Vec2, Vec3, Vec4};
use std::fmt::Debug;
use std::ops::{Add, Mul, Sub};

/// An `f64` point a field is sampled at: [`DVec2`], [`DVec3`] or [`DVec4`].
///
/// Generic field code (fractal sums, wrappers, the graph's sampling ops) is
/// written once over `P: Point`; [`Point::F32`] is the matching `f32` point
/// of the fast entry points and [`Point::G`] the gradient vector.
pub trait Point:
    Copy
    + Debug
    + Default
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<f64, Output = Self>
{
    /// Number of axes.
    const DIM: usize;
    /// The `f32` point of the same dimension.
    type F32: GradVec;
    /// The gradient vector (`f32`) of the same dimension.
    type G: GradVec;

    /// Coordinate `k` (`k < DIM`).
    fn axis(self, k: usize) -> f64;
    /// The point with coordinates `f(0), .., f(DIM - 1)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// The unit vector along axis `k`.
    #[must_use]
    fn unit(k: usize) -> Self {
        Self::from_fn(|i| if i == k { 1.0 } else { 0.0 })
    }
    /// Every coordinate `v`.
    #[must_use]
    fn splat(v: f64) -> Self {
        Self::from_fn(|_| v)
    }
    /// The first `DIM` coordinates of a 4D vector (4D: all of them).
    #[must_use]
    fn from_dvec4(v: DVec4) -> Self {
        Self::from_fn(|k| v[k])
    }
    /// True when every coordinate is finite.
    fn is_finite(self) -> bool {
        (0..Self::DIM).all(|k| self.axis(k).is_finite())
    }
    /// Rounded to `f32`.
    fn to_f32(self) -> Self::F32;
    /// Widened from `f32` (exact).
    fn from_f32(p: Self::F32) -> Self;
}

/// A gradient vector: [`Vec2`], [`Vec3`] or [`Vec4`].
pub trait GradVec:
    Copy
    + Debug
    + Default
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Mul<f32, Output = Self>
{
    /// Number of axes.
    const DIM: usize;
    /// Component `k` (`k < DIM`).
    fn axis(self, k: usize) -> f32;
    /// The vector with components `f(0), .., f(DIM - 1)`.
    fn from_fn(f: impl FnMut(usize) -> f32) -> Self;
}

macro_rules! point {
    ($p:ident, $v:ident, $d:literal, $as32:ident, $as64:ident) => {
        impl Point for $p {
            const DIM: usize = $d;
            type F32 = $v;
            type G = $v;
            #[inline(always)]
            fn axis(self, k: usize) -> f64 {
                self[k]
            }
            #[inline(always)]
            fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
                $p::from_array(std::array::from_fn(|k| f(k)))
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                $p::is_finite(self)
            }
            #[inline(always)]
            fn to_f32(self) -> $v {
                self.$as32()
            }
            #[inline(always)]
            fn from_f32(p: $v) -> Self {
                p.$as64()
            }
        }

        impl GradVec for $v {
            const DIM: usize = $d;
            #[inline(always)]
            fn axis(self, k: usize) -> f32 {
                self[k]
            }
            #[inline(always)]
            fn from_fn(mut f: impl FnMut(usize) -> f32) -> Self {
                $v::from_array(std::array::from_fn(|k| f(k)))
            }
        }
    };
}
point!(DVec2, Vec2, 2, as_vec2, as_dvec2);
point!(DVec3, Vec3, 3, as_vec3, as_dvec3);
point!(DVec4, Vec4, 4, as_vec4, as_dvec4);

/// The dimension tag of [`Dims`]: `Dim<D>` names the point types of
/// dimension `D`, for code written once over a const dimension (the
/// lattice noises, sparse convolution implement `Field<PointOf<D>>` for
/// every `D` at once).
#[derive(Clone, Copy, Debug)]
pub struct Dim<const D: usize>;

/// The point type of a dimension (see [`Dim`]).
pub trait Dims {
    /// The `f64` point of this dimension.
    type P: Point;
}

impl Dims for Dim<2> {
    type P = DVec2;
}
impl Dims for Dim<3> {
    type P = DVec3;
}
impl Dims for Dim<4> {
    type P = DVec4;
}

/// The `f64` point of dimension `D` ([`DVec2`], [`DVec3`], [`DVec4`]).
pub type PointOf<const D: usize> = <Dim<D> as Dims>::P;

/// The coordinates of `p` as an array (`D == P::DIM`).
#[inline(always)]
pub(crate) fn arr<const D: usize, P: Point>(p: P) -> [f64; D] {
    debug_assert_eq!(D, P::DIM);
    std::array::from_fn(|k| p.axis(k))
}

/// The components of `v` as an array (`D == V::DIM`).
#[inline(always)]
pub(crate) fn arr32<const D: usize, V: GradVec>(v: V) -> [f32; D] {
    debug_assert_eq!(D, V::DIM);
    std::array::from_fn(|k| v.axis(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_round_trip() {
        let p = DVec4::new(1.0, -2.0, 3.5, f64::NAN);
        assert_eq!(DVec3::from_dvec4(p), DVec3::new(1.0, -2.0, 3.5));
        assert!(!Point::is_finite(p) && Point::is_finite(DVec3::from_dvec4(p)));
        assert_eq!(DVec2::unit(1), DVec2::Y);
        assert_eq!(<DVec3 as Point>::splat(2.0), DVec3::splat(2.0));
        assert_eq!(Vec3::from_fn(|k| k as f32).axis(2), 2.0);
        assert_eq!(
            DVec2::from_f32(Vec2::new(0.1, 0.2)).to_f32(),
            Vec2::new(0.1, 0.2)
        );
    }
}
