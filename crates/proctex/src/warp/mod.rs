//! Domain warping: fields sampled at displaced points, `f(W(p))`.
//!
//! A *warp* `W` maps a point to a point; [`WarpedField`] samples any field
//! at `W(p)`. The warps here displace `p` by vector noise, the family
//! FastNoise2 and Inigo Quilez made standard:
//!
//! - **gradient warp** (FastNoise2's DomainWarpGradient): `p + a V(f p)`
//!   where `V` is a vector of `D` independent lattice noises; with
//!   [`gradient_basis`] (value noise with smoothstep interpolation: a
//!   random vector per lattice node, Hermite-interpolated) it is
//!   FastNoise2's warp exactly in structure. [`FractalWarp`] with one
//!   octave.
//! - **any basis** (simplex warp, Perlin warp, ...): [`FractalWarp`] is
//!   generic over the basis `N: Field + Reseed`, so a simplex warp is
//!   `FractalWarp::new(simplex_noise, seed, params)` as soon as the simplex
//!   noise implements those two traits (no change here).
//! - **fractal warps** ([`WarpMode`]): *progressive* (each octave warps the
//!   already-warped point) and *independent* (each octave warps the
//!   original point; the displacements add).
//! - **nested** ([`NestedWarp`]): Quilez's `p + a fbm(p + b fbm(p))`.
//!
//! # Displacement and its range
//! Octave `i` moves each axis by `a_i n_{i,k}(f_i x + o_i)`, with
//! `a_i = amplitude gain^i / sum_j gain^j` (the amplitudes sum to
//! `amplitude`), `f_i = frequency lacunarity^i`, a seed-derived offset
//! `o_i` (multiples of 1/256, so lattices of different octaves and seeds do
//! not line up) and `n_{i,k}` the basis reseeded per octave and axis. For a
//! basis in `[-1, 1]` no coordinate moves by more than `amplitude` (tested).
//!
//! Each displacement is rounded to a multiple of 2^-32 domain units
//! (2.3e-10) before it is added, so on grids of such multiples (every
//! dyadic bake, |p| < 2^20) `p + d` is exact: with a periodic basis,
//! integer frequencies and lacunarity, `W(p + P) == W(p) + P` bit for bit
//! and a periodic field sampled through the warp stays exactly periodic
//! (tested). The Jacobian is that of the unrounded function.
//!
//! # Gradients
//! [`DomainWarp::warp_jacobian`] returns `J[k][j] = d W_k / d p_j`,
//! analytic when the basis gradient is (chain rule through the octaves:
//! `J = prod_i (I + a_i f_i G_i)` progressive, `I + sum_i a_i f_i G_i`
//! independent); [`WarpedField`] gives `grad f(W(p)) = J^T grad f`.
//! Tested against finite differences.
//!
//! # Batches
//! `warp_points` evaluates each octave's noise over the whole slice with
//! the basis's point batch (its SIMD kernels), in the per-point order of
//! operations, so it equals `warp` point by point bit for bit (tested,
//! with `-0.0`, huge and non-finite coordinates).
//!
//! # Non-finite input
//! A NaN or infinite coordinate gets a zero displacement (lattice noises
//! give 0 there), so it passes through unchanged, and lattice fields then
//! read 0.
//!
//! ```
//! use proctex::field::Field;
//! use proctex::noise::perlin::{Perlin2, PerlinParams};
//! use proctex::warp::{gradient_basis, FractalWarp, WarpParams, WarpedField};
//! use proctex::{Period, Seed};
//! let warp = FractalWarp::<_, 2>::new(gradient_basis::<2>(Period::NONE), Seed(1), WarpParams::single(0.4, 2.0)).unwrap();
//! let f = WarpedField { field: Perlin2::new(PerlinParams::default()).unwrap(), warp };
//! let g = f.sample_grad64(glam::DVec2::new(0.3, 0.7));
//! assert!((-1.0..=1.0).contains(&g.value));
//! ```

mod fractal;
mod nested;
mod params;

pub use fractal::{gradient_basis, FractalWarp};
pub use nested::NestedWarp;
pub use params::{NestedParams, WarpMode, WarpParams};

use crate::field::{Dim, Dims, Field, GradVec, Line, Point, PointOf, ValueGrad};

use crate::param::RangeError;

/// The Jacobian of a warp: `J[k][j] = d W_k / d p_j`.
pub type Jacobian<const D: usize> = [[f64; D]; D];

/// The identity Jacobian.
#[must_use]
pub fn identity<const D: usize>() -> Jacobian<D> {
    std::array::from_fn(|k| std::array::from_fn(|j| if j == k { 1.0 } else { 0.0 }))
}

/// `a * b` for Jacobians.
#[must_use]
pub fn compose<const D: usize>(a: &Jacobian<D>, b: &Jacobian<D>) -> Jacobian<D> {
    std::array::from_fn(|k| std::array::from_fn(|j| (0..D).map(|m| a[k][m] * b[m][j]).sum()))
}

/// A point-to-point map of `D`-dimensional space with its Jacobian.
///
/// **Rule for batch overrides** (as for [`Field`]): `warp_points` and
/// `warp_points_jacobian` equal `warp` / `warp_jacobian` point by point,
/// bit for bit.
pub trait DomainWarp<const D: usize>: Send + Sync
where
    Dim<D>: Dims,
{
    /// The warped point `W(p)`.
    fn warp(&self, p: PointOf<D>) -> PointOf<D>;

    /// `W(p)` and its Jacobian at `p`.
    fn warp_jacobian(&self, p: PointOf<D>) -> (PointOf<D>, Jacobian<D>);

    /// Whether [`DomainWarp::warp_jacobian`] is analytic (else it is a
    /// finite difference of the basis).
    fn has_analytic_jacobian(&self) -> bool;

    /// `out[i] = warp(points[i])` for `i < min(len)`.
    fn warp_points(&self, points: &[PointOf<D>], out: &mut [PointOf<D>]) {
        for (o, &p) in out.iter_mut().zip(points) {
            *o = self.warp(p);
        }
    }

    /// `(out[i], jac[i]) = warp_jacobian(points[i])` for `i < min(len)`.
    fn warp_points_jacobian(
        &self,
        points: &[PointOf<D>],
        out: &mut [PointOf<D>],
        jac: &mut [Jacobian<D>],
    ) {
        for ((o, j), &p) in out.iter_mut().zip(jac.iter_mut()).zip(points) {
            (*o, *j) = self.warp_jacobian(p);
        }
    }
}

/// A field sampled through a warp: `field(warp(p))`.
///
/// Range: the field's. Gradient: `J^T grad field(W(p))` (analytic when
/// both parts are). Batches warp the whole slice, then sample the field's
/// point batch, so they equal the per-point entries bit for bit.
#[derive(Clone, Debug)]
pub struct WarpedField<F, W> {
    /// The field that is sampled.
    pub field: F,
    /// The warp applied to the points first.
    pub warp: W,
}

/// Implements `Field<$p>` for `WarpedField<F, W>` with `W: DomainWarp<$d>`
/// (one impl per dimension: the point type fixes the warp's).
macro_rules! warped_field {
    ($d:literal, $p:ty) => {
        impl<F: Field<$p>, W: DomainWarp<$d>> Field<$p> for WarpedField<F, W> {
            fn sample(&self, p: <$p as Point>::F32) -> f32 {
                self.sample64(<$p as Point>::from_f32(p))
            }
            fn sample64(&self, p: $p) -> f32 {
                self.field.sample64(self.warp.warp(p))
            }
            fn sample_grad(&self, p: <$p as Point>::F32) -> ValueGrad<<$p as Point>::G> {
                self.sample_grad64(<$p as Point>::from_f32(p))
            }
            fn sample_grad64(&self, p: $p) -> ValueGrad<<$p as Point>::G> {
                let (q, j) = self.warp.warp_jacobian(p);
                chain(self.field.sample_grad64(q), &j)
            }
            fn has_analytic_gradient(&self) -> bool {
                self.field.has_analytic_gradient() && self.warp.has_analytic_jacobian()
            }
            fn sample_line(&self, line: &Line<$p>, out: &mut [f32]) {
                let pts: Vec<$p> = (0..out.len()).map(|i| line.point(i)).collect();
                self.sample_points(&pts, out);
            }
            fn sample_line_grad(&self, line: &Line<$p>, out: &mut [ValueGrad<<$p as Point>::G>]) {
                let pts: Vec<$p> = (0..out.len()).map(|i| line.point(i)).collect();
                self.sample_points_grad(&pts, out);
            }
            fn sample_points(&self, points: &[$p], out: &mut [f32]) {
                let n = points.len().min(out.len());
                let mut q = vec![<$p>::default(); n];
                self.warp.warp_points(&points[..n], &mut q);
                self.field.sample_points(&q, &mut out[..n]);
            }
            fn sample_points_grad(&self, points: &[$p], out: &mut [ValueGrad<<$p as Point>::G>]) {
                let n = points.len().min(out.len());
                let mut q = vec![<$p>::default(); n];
                let mut jac = vec![[[0.0; $d]; $d]; n];
                self.warp
                    .warp_points_jacobian(&points[..n], &mut q, &mut jac);
                self.field.sample_points_grad(&q, &mut out[..n]);
                for (o, j) in out.iter_mut().zip(&jac) {
                    *o = chain(*o, j);
                }
            }
        }
    };
}
warped_field!(2, glam::DVec2);
warped_field!(3, glam::DVec3);
warped_field!(4, glam::DVec4);

/// `grad (f o W) = J^T grad f`, in f64, rounded once.
#[inline]
fn chain<G: GradVec, const D: usize>(g: ValueGrad<G>, j: &Jacobian<D>) -> ValueGrad<G> {
    let grad = G::from_fn(|c| {
        (0..D)
            .map(|k| f64::from(g.grad.axis(k)) * j[k][c])
            .sum::<f64>() as f32
    });
    ValueGrad::new(g.value, grad)
}

/// An invalid warp parameter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WarpError {
    /// A numeric parameter is outside its range (see the [`WarpParams`]
    /// range constants).
    #[error(transparent)]
    Range(#[from] RangeError),
}
