//! Cellular noise (Worley 1996) in 2D, 3D and 4D: distances to the nearest
//! feature points of a jittered grid, the nearest cell's random value, and
//! the distance to the cell edge.
//!
//! # Feature points
//! Every lattice cell holds exactly one feature point. Cell `c` (wrapped by
//! the period, so periodic variants repeat exactly) is hashed with the
//! seed (`hash_cell`, as the lattice noises); 16-bit fields of that hash
//! give `u` uniform in `[0, 1)` per axis and the point sits at
//! `c + 0.5 + jitter * (u - 0.5)`: jitter 0 is the regular grid of cell
//! centres, jitter 1 a point uniform in the whole cell (Worley's Poisson
//! process conditioned to one point per cell). All distances are in cell
//! units (multiply by `1 / frequency` for field units).
//!
//! # Outputs ([`CellularReturn`])
//! F1 and F2 are the distances to the nearest and second-nearest points;
//! the combinations are FastNoise2's `CellularDistance` return types plus
//! `F2 / F1`. `Value` is the nearest cell's random value in `[-1, 1]`
//! (FastNoise2's `CellularValue`); [`Cellular::nearest64`] returns the
//! nearest feature point itself (`CellularLookup`: sample another field
//! there for a different texture per cell). `Edge` is the Euclidean
//! distance to the nearest Voronoi edge, i.e. to the closest bisector
//! between the nearest point `x1` and any other point `xk`:
//! `min_k (|p - xk|^2 - |p - x1|^2) / (2 |xk - x1|)` (not `(F2 - F1) / 2`,
//! which only approximates it near the edge); it needs a Euclidean metric.
//!
//! # Metrics ([`Metric`])
//! Euclidean, Euclidean squared, Manhattan (L1), Chebyshev (L-infinity),
//! Minkowski `(sum |d|^p)^(1/p)` and FastNoise2's hybrid `sum d^2 + |d|`.
//!
//! # Exact search
//! The `3^D` cells around the sample are searched first, then shells of
//! cells farther out while a shell could still hold a closer point (the
//! nearest a shell-`r` point can be on some axis is `r - 0.5 - jitter/2 +
//! min_a min(f_a, 1 - f_a)`): the result equals a brute-force search over
//! all cells exactly, for every jitter (tested). The block alone is rarely
//! wrong: 5 of the tests' 40 000 random 2D samples (all metrics and
//! jitters) and 1 of 5 000 in 3D had a nearer point beyond it.
//!
//! # Output ranges
//! With `h = (1 + jitter) / 2` and `M(g_1, ..., g_D)` the metric of a
//! per-axis gap vector:
//! - **F1** in `[0, M(h, ..., h)]`, tight: the own cell's point is at most
//!   `h` away on each axis (`|f - 0.5| + jitter/2`), so `F1 <= M(h, ..)`;
//!   at jitter 0 the value is attained at every lattice corner, for
//!   jitter > 0 it is a supremum (all `2^D` cells at a corner with their
//!   points in their far corners).
//! - **F2** in `[0, max_t M(1 - t + j/2, t + j/2, ..., t + j/2)]` over `t`
//!   in `[0, 0.5]`, tight as a supremum: for `|f_a - 0.5| = u_a` the second
//!   nearest is at most the own cell with one axis moved to the neighbour
//!   on its near side (gap `1 - u_a + j/2` there, `u_b + j/2` elsewhere),
//!   every cell can have its point at its far corner at once, and the
//!   max-min over `u` is at equal `u_a = t` ([`Cellular::range`] computes
//!   it; the tests check it against random configurations).
//! - **F2 - F1** in `[0, F2max]`, **F1 + F2** in `[0, F1max + F2max]`,
//!   **F1 * F2** in `[0, F1max * F2max]`: safe bounds from the above (F2 -
//!   F1 is tight at jitter 0 in the Euclidean metric up to 4D, where both
//!   equal 1; the others are not tight: the tests record the observed
//!   maxima).
//! - **F1 / F2** in `[0, 1]`, tight (0 on a feature point, 1 on an edge).
//! - **F2 / F1** in `[1, f32::MAX]`: defined as `f32::MAX` where F1 = 0 (on
//!   a feature point, where the ratio diverges).
//! - **Value** in `[-1, 1]`, tight.
//! - **Edge** in `[0, (F1max + F2max) / 2]` (Euclidean cell units): the
//!   bisector of `x1, xk` is at most `(d1 + dk) / 2` away; safe, not tight.
//!
//! # Gradients
//! Analytic wherever the output is differentiable: F1 and F2 through the
//! metric's derivative at the nearest points (Chebyshev: along the largest
//! axis; Manhattan and hybrid: `sign` per axis), the combinations by the
//! sum, product and quotient rules, the edge distance as the unit normal
//! of the nearest bisector. Not defined on Voronoi edges (F1 and the value
//! jump there: the one-sided gradient is returned), at feature points for
//! the non-smooth metrics, and for the value, which is piecewise constant
//! (gradient 0). Non-finite input returns 0 with a zero gradient for every
//! output.

mod kernel;
#[cfg(test)]
mod tests;

pub(crate) use kernel::{cell_value, finish_value, offset, unit_fields, CellKernel, MARGIN};

use super::{check_frequency, NoiseError};
use crate::field::{Dim, Dims, Field, GradVec, Line, Point, PointOf, Reseed, ValueGrad};
use crate::lattice::{Cell, Period};
use crate::param::Range;
use crate::seed::Seed;

/// A distance metric of [`Cellular`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Metric {
    /// `sqrt(sum d^2)`.
    Euclidean,
    /// `sum d^2` (the same cells as Euclidean, cheaper, a rounder profile).
    EuclideanSquared,
    /// `sum |d|` (L1: diamond-shaped falloff).
    Manhattan,
    /// `max |d|` (L-infinity: square falloff).
    Chebyshev,
    /// `(sum |d|^p)^(1/p)`, `p` in [`CellularParams::MINKOWSKI_P`] (p = 1
    /// Manhattan, 2 Euclidean, large p approaches Chebyshev).
    Minkowski(f32),
    /// FastNoise2's hybrid, `sum d^2 + |d|` (Euclidean squared plus
    /// Manhattan).
    Hybrid,
}

impl Metric {
    /// The metric names of the description format, in order.
    pub const NAMES: [&'static str; 6] = [
        "euclidean",
        "euclidean_sq",
        "manhattan",
        "chebyshev",
        "minkowski",
        "hybrid",
    ];

    /// Whether the cells are Euclidean Voronoi cells (the edge distance
    /// needs this).
    #[must_use]
    pub fn is_euclidean(self) -> bool {
        matches!(self, Metric::Euclidean | Metric::EuclideanSquared)
    }

    /// The metric `M(g, ..., g)` of `n` equal per-axis gaps `g` followed by
    /// a gap `first` (in f64, for the range bounds).
    fn of_gaps(self, first: f64, g: f64, n: usize) -> f64 {
        let n = n as f64;
        match self {
            Metric::Euclidean => (first * first + n * g * g).sqrt(),
            Metric::EuclideanSquared => first * first + n * g * g,
            Metric::Manhattan => first + n * g,
            Metric::Chebyshev => first.max(if n > 0.0 { g } else { 0.0 }),
            Metric::Minkowski(p) => {
                let p = f64::from(p);
                (first.powf(p) + n * g.powf(p)).powf(1.0 / p)
            }
            Metric::Hybrid => first * first + first + n * (g * g + g),
        }
    }
}

/// What [`Cellular`] returns (FastNoise2's `CellularDistance` return
/// types, its `CellularValue`, `F2 / F1` and the edge distance).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CellularReturn {
    /// Distance to the nearest feature point.
    F1,
    /// Distance to the second nearest.
    F2,
    /// `F2 - F1`: zero on the cell edges (FastNoise2 `Index0Sub1`, swapped
    /// so that it is non-negative).
    F2MinusF1,
    /// `F1 + F2`.
    F1PlusF2,
    /// `F1 * F2`.
    F1TimesF2,
    /// `F1 / F2` in `[0, 1]` (FastNoise2 `Index0Div1`; 0 where both are 0).
    F1DivF2,
    /// `F2 / F1` in `[1, f32::MAX]`; `f32::MAX` where F1 = 0.
    F2DivF1,
    /// The nearest cell's random value in `[-1, 1]`.
    Value,
    /// The Euclidean distance to the nearest Voronoi edge (Euclidean
    /// metrics only).
    Edge,
}

impl CellularReturn {
    /// Every return type, in the order of [`CellularReturn::NAMES`].
    pub const ALL: [CellularReturn; 9] = [
        CellularReturn::F1,
        CellularReturn::F2,
        CellularReturn::F2MinusF1,
        CellularReturn::F1PlusF2,
        CellularReturn::F1TimesF2,
        CellularReturn::F1DivF2,
        CellularReturn::F2DivF1,
        CellularReturn::Value,
        CellularReturn::Edge,
    ];
    /// The names of the description format.
    pub const NAMES: [&'static str; 9] = [
        "f1",
        "f2",
        "f2_minus_f1",
        "f1_plus_f2",
        "f1_times_f2",
        "f1_div_f2",
        "f2_div_f1",
        "value",
        "edge",
    ];

    /// The description-format name.
    #[must_use]
    pub fn name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|&r| r == self).unwrap_or(0)]
    }

    /// The return type called `name` (see [`CellularReturn::NAMES`]).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .position(|&n| n == name)
            .map(|i| Self::ALL[i])
    }
}

/// Parameters of [`Cellular`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellularParams<const D: usize> {
    /// Source of randomness. Default `Seed(0)`.
    pub seed: Seed,
    /// Cells per field unit (about one feature point per `1 / frequency`
    /// units along each axis). Default 1; allowed `1.2e-38 ..= 3.4e38`.
    pub frequency: f64,
    /// Optional period per axis, in cells (0 = not periodic). Default none.
    pub period: Period<D>,
    /// How far feature points move from the cell centres: 0 is the regular
    /// grid, 1 (the default) a point anywhere in its cell. Allowed `0 ..=
    /// 1`.
    pub jitter: f32,
    /// The distance metric. Default [`Metric::Euclidean`].
    pub metric: Metric,
    /// What to return. Default [`CellularReturn::F1`].
    pub output: CellularReturn,
}

impl<const D: usize> CellularParams<D> {
    /// The range of [`CellularParams::jitter`].
    pub const JITTER: Range = Range::closed(0.0, 1.0);
    /// The range of the Minkowski exponent `p`. Below 1 the formula is no
    /// metric (no triangle inequality): the nearest points under it can lie
    /// hundreds of cells away along an axis (p = 0.1 puts F2 up to 880
    /// cells away in 2D), so no search is both exact and bounded; above 16
    /// small differences underflow f32.
    pub const MINKOWSKI_P: Range = Range::closed(1.0, 16.0);
    /// The default Minkowski exponent of the description format.
    pub const DEFAULT_MINKOWSKI_P: f64 = 1.5;
}

impl<const D: usize> Default for CellularParams<D> {
    fn default() -> Self {
        CellularParams {
            seed: Seed(0),
            frequency: 1.0,
            period: Period::NONE,
            jitter: 1.0,
            metric: Metric::Euclidean,
            output: CellularReturn::F1,
        }
    }
}

/// Why a [`Cellular`] could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CellularError {
    /// A numeric parameter is out of range.
    #[error(transparent)]
    Noise(#[from] NoiseError),
    /// The edge distance was asked for with a non-Euclidean metric.
    #[error("the edge distance needs a Euclidean metric (euclidean or euclidean_sq), not {0}")]
    EdgeNeedsEuclidean(&'static str),
}

/// The nearest feature point of a sample ([`Cellular::nearest64`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest<P> {
    /// The nearest point's cell, wrapped into the period on periodic axes
    /// (the cell's identity: equal for every sample of that cell, and for
    /// every repeat of it).
    pub cell: P,
    /// The feature point of that (wrapped) cell in field units: inside the
    /// cell, so for a periodic noise inside the first tile. Sampling another
    /// field here gives one value per cell (FastNoise2's `CellularLookup`).
    pub point: P,
    /// F1 (cell units, in the noise's metric).
    pub distance: f32,
    /// The cell's random value in `[-1, 1]` (what `Value` returns).
    pub value: f32,
}

/// Cellular (Worley) noise over `D`-dimensional points. See the [module
/// docs](self) for the feature points, outputs, metrics and ranges.
///
/// ```
/// use proctex::noise::cellular::{Cellular2, CellularParams, CellularReturn};
/// use proctex::field::Field;
/// let n = Cellular2::new(CellularParams { frequency: 8.0, output: CellularReturn::F2MinusF1, ..Default::default() })
///     .unwrap();
/// let (lo, hi) = n.range();
/// let v = n.sample64(glam::DVec2::new(0.3, 0.7));
/// assert!(lo <= v && v <= hi);
/// ```
#[derive(Clone, Debug)]
pub struct Cellular<const D: usize> {
    params: CellularParams<D>,
    kernel: CellKernel<D>,
}

/// 2D cellular noise.
pub type Cellular2 = Cellular<2>;
/// 3D cellular noise.
pub type Cellular3 = Cellular<3>;
/// 4D cellular noise.
pub type Cellular4 = Cellular<4>;

impl<const D: usize> Cellular<D> {
    /// A cellular noise with the given parameters.
    ///
    /// # Errors
    /// [`CellularError::Noise`] when `frequency`, `jitter` or the Minkowski
    /// `p` is outside its range; [`CellularError::EdgeNeedsEuclidean`] for
    /// the edge distance with another metric.
    pub fn new(params: CellularParams<D>) -> Result<Self, CellularError> {
        check_frequency(params.frequency)?;
        CellularParams::<D>::JITTER
            .check("jitter", f64::from(params.jitter))
            .map_err(NoiseError::from)?;
        if let Metric::Minkowski(p) = params.metric {
            CellularParams::<D>::MINKOWSKI_P
                .check("minkowski_p", f64::from(p))
                .map_err(NoiseError::from)?;
        }
        if params.output == CellularReturn::Edge && !params.metric.is_euclidean() {
            let i = match params.metric {
                Metric::Manhattan => 2,
                Metric::Chebyshev => 3,
                Metric::Minkowski(_) => 4,
                _ => 5,
            };
            return Err(CellularError::EdgeNeedsEuclidean(Metric::NAMES[i]));
        }
        Ok(Self::build(params))
    }

    fn build(params: CellularParams<D>) -> Self {
        assert!((2..=4).contains(&D), "cellular noise is 2D, 3D or 4D");
        let kernel = CellKernel {
            seed: params.seed.hash32(),
            freq: params.frequency,
            freq32: params.frequency as f32,
            period: params.period,
            jitter: params.jitter,
            metric: params.metric,
            output: params.output,
        };
        Cellular { params, kernel }
    }

    /// The parameters this noise was built with.
    #[must_use]
    pub fn params(&self) -> &CellularParams<D> {
        &self.params
    }

    /// The kernel description (the tests read it).
    #[cfg(test)]
    pub(crate) fn kernel(&self) -> &CellKernel<D> {
        &self.kernel
    }

    /// The documented output range `(lo, hi)` of this noise's output (see
    /// the module docs for which bounds are tight).
    #[must_use]
    pub fn range(&self) -> (f32, f32) {
        let (j, m) = (f64::from(self.params.jitter), self.params.metric);
        let h = 0.5 * (1.0 + j);
        let f1 = m.of_gaps(h, h, D - 1);
        // The max-min over the per-axis offsets u is at equal u = t; the
        // profile is convex in t for every metric here, so the maximum is at
        // an end, and sampling it finely costs nothing.
        let f2 = (0..=4096)
            .map(|i| {
                let t = 0.5 * f64::from(i) / 4096.0;
                m.of_gaps(1.0 - t + 0.5 * j, t + 0.5 * j, D - 1)
            })
            .fold(0.0f64, f64::max);
        let up = |x: f64| (x * (1.0 + 1e-6)) as f32;
        match self.params.output {
            CellularReturn::F1 => (0.0, up(f1)),
            CellularReturn::F2 | CellularReturn::F2MinusF1 => (0.0, up(f2)),
            CellularReturn::F1PlusF2 => (0.0, up(f1 + f2)),
            CellularReturn::F1TimesF2 => (0.0, up(f1 * f2)),
            CellularReturn::F1DivF2 => (0.0, 1.0),
            CellularReturn::F2DivF1 => (1.0, f32::MAX),
            CellularReturn::Value => (-1.0, 1.0),
            CellularReturn::Edge => {
                let e = |x: f64| {
                    if m == Metric::EuclideanSquared {
                        x.sqrt()
                    } else {
                        x
                    }
                };
                (0.0, up(0.5 * (e(f1) + e(f2))))
            }
        }
    }

    /// The nearest feature point of an f64 point (FastNoise2's
    /// `CellularLookup`): its cell, position, F1 and value. Non-finite
    /// input gives the nearest point of the origin's split (cell 0,
    /// fraction 0), like the lattice noises.
    #[must_use]
    pub fn nearest64(&self, p: PointOf<D>) -> Nearest<PointOf<D>>
    where
        Dim<D>: Dims,
    {
        let k = &self.kernel;
        let q: [f64; D] = std::array::from_fn(|a| p.axis(a) * k.freq);
        let c = Cell::from_f64(q);
        let near = k.search(&c.cell, &c.frac);
        let u = kernel::unit_fields::<D>(near.h1);
        let wc: [i32; D] =
            std::array::from_fn(|a| k.period.wrap(a, c.cell[a].wrapping_add(near.k1[a])));
        Nearest {
            cell: <PointOf<D> as Point>::from_fn(|a| f64::from(wc[a])),
            point: <PointOf<D> as Point>::from_fn(|a| {
                (f64::from(wc[a]) + f64::from(kernel::offset(u[a], k.jitter))) / k.freq
            }),
            distance: k.metric.finish(near.d1),
            value: kernel::cell_value(near.h1),
        }
    }
}

impl<const D: usize> Reseed for Cellular<D> {
    fn reseed(&self, seed: Seed) -> Self {
        Self::build(CellularParams {
            seed,
            ..self.params
        })
    }
}

impl<const D: usize> Field<PointOf<D>> for Cellular<D>
where
    Dim<D>: Dims,
{
    #[inline]
    fn sample(&self, p: <PointOf<D> as Point>::F32) -> f32 {
        self.kernel.sample32(crate::field::arr32(p))
    }
    #[inline]
    fn sample64(&self, p: PointOf<D>) -> f32 {
        self.kernel.sample64(crate::field::arr(p))
    }
    fn sample_grad(&self, p: <PointOf<D> as Point>::F32) -> ValueGrad<<PointOf<D> as Point>::G> {
        let (v, g) = self.kernel.grad32(crate::field::arr32(p));
        ValueGrad::new(v, GradVec::from_fn(|a| g[a]))
    }
    fn sample_grad64(&self, p: PointOf<D>) -> ValueGrad<<PointOf<D> as Point>::G> {
        let (v, g) = self.kernel.grad64(crate::field::arr(p));
        ValueGrad::new(v, GradVec::from_fn(|a| g[a]))
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
    fn sample_line(&self, line: &Line<PointOf<D>>, out: &mut [f32]) {
        crate::simd::cellular_rows::line(&self.kernel, &line.to_d(), out);
    }
    fn sample_points(&self, points: &[PointOf<D>], out: &mut [f32]) {
        crate::simd::cellular_points::points(&self.kernel, points, out);
    }
}
