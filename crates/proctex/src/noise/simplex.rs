//! Simplex noise (Perlin 2001, "Noise hardware"; in Gustavson's 2005
//! formulation, "Simplex noise demystified"), 2D, 3D and 4D.
//!
//! The domain is cut into simplices (triangles, tetrahedra, 4-simplices)
//! by skewing the integer lattice; a point's value is the sum over the
//! `D + 1` vertices `v` of its simplex of a radial falloff times a gradient
//! ramp,
//!
//! ```text
//! N(p) = norm * sum_v max(1/2 - |p - v|^2, 0)^4 (g_v . (p - v)),
//! ```
//!
//! so it costs `D + 1` node evaluations instead of Perlin noise's `2^D`,
//! has no axis-aligned tensor-product artefacts, and is exactly 0 at every
//! vertex. Gradients are picked by the node hash ([`crate::hash`], our seed
//! and hash, no permutation table) from fixed sets: the 8 unit vectors at
//! multiples of 45° in 2D, the 12 cube-edge directions in 3D, the 32
//! hypercube-edge directions in 4D (Gustavson's sets, at unit length).
//!
//! **Radius.** The falloff radius is `r^2 = 1/2` in every dimension: the
//! distance from a simplex to the far vertex of its neighbour is exactly
//! `sqrt(1/2)`, so only the simplex's own vertices ever contribute and the
//! noise is C2 everywhere. Gustavson's code uses `0.6` in 3D and 4D, which
//! lets a vertex's falloff be cut off at simplex faces (visible
//! discontinuities); we do not copy that.
//!
//! **Skew.** `F = (sqrt(D + 1) - 1) / D`, unskew `G = (1 - 1/sqrt(D + 1)) /
//! D`; the f64 entry point skews and splits in double precision, so at
//! `|x| ~ 1e9` the fraction keeps ~24 bits. The shared kernel and the
//! exact lattice statements are in `crate::kernel::simplex`.
//!
//! # Output range
//! `[-1, 1]`, tight. The raw sum is bounded by `max_p sum_v w_v(p) max_g
//! g . (p - v)` (weights are non-negative), found by a grid search with
//! local refinement over the base simplex (a test repeats it):
//! [`RAW_BOUND_2D`], [`RAW_BOUND_3D`], [`RAW_BOUND_4D`]; the output is
//! divided by these, rounded up. Random fields come within a few percent
//! of the bound (tested).
//!
//! # Periodic variants
//! 3D only, with periods that are multiples of 3 lattice units on each
//! periodic axis (the translations that map the skewed lattice to itself);
//! 2D and 4D have none (irrational skew). Other periods are a
//! [`NoiseError::Period`]. Non-finite input (after scaling) returns `0`
//! with zero gradient.

use super::{check_frequency, NoiseError};
use crate::kernel::simplex::{self as k, SimplexKernel};
use crate::kernel::simplex_grads as gt;
use crate::lattice::Period;
use crate::seed::Seed;

/// Maximum of the raw 2D sum (see the module docs).
pub const RAW_BOUND_2D: f32 = 0.010_081_213;
/// Maximum of the raw 3D sum.
pub const RAW_BOUND_3D: f32 = 0.009_198_369;
/// Maximum of the raw 4D sum.
pub const RAW_BOUND_4D: f32 = 0.009_197_66;

/// Parameters of [`Simplex`], [`super::OpenSimplex2`] and
/// [`super::OpenSimplex2S`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimplexParams<const D: usize> {
    /// Source of randomness. Default `Seed(0)`.
    pub seed: Seed,
    /// Lattice units per field unit (features about `1 / frequency` wide;
    /// neighbouring lattice nodes are `sqrt(D / (D + 1))` units apart).
    /// Default 1; allowed `1.2e-38 ..= 3.4e38`.
    pub frequency: f64,
    /// Optional period per axis, in lattice units (0 = not periodic): 3D
    /// only, each a multiple of 3. Default none.
    pub period: Period<D>,
}

impl<const D: usize> Default for SimplexParams<D> {
    fn default() -> Self {
        SimplexParams {
            seed: Seed(0),
            frequency: 1.0,
            period: Period::NONE,
        }
    }
}

/// Which simplex-lattice noise a kernel evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Variant {
    /// Perlin / Gustavson simplex noise.
    Simplex,
    /// OpenSimplex2 ("fast").
    Fast,
    /// OpenSimplex2S ("smooth", SuperSimplex).
    Smooth,
}

impl Variant {
    /// The noise's name in messages.
    pub(crate) fn name(self, d: usize) -> String {
        let n = match self {
            Variant::Simplex => "simplex",
            Variant::Fast => "opensimplex2",
            Variant::Smooth => "opensimplex2s",
        };
        format!("{d}D {n} noise")
    }
}

/// Checks the parameters of any simplex-lattice noise.
pub(crate) fn check<const D: usize>(v: Variant, p: &SimplexParams<D>) -> Result<(), NoiseError> {
    check_frequency(p.frequency)?;
    if !p.period.is_periodic() {
        return Ok(());
    }
    let reason = if D != 3 {
        "has no periodic variant (its lattice maps to itself under no axis-aligned translation)"
            .to_owned()
    } else if let Some(bad) = p.period.0.iter().find(|&&q| q % 3 != 0) {
        format!("is periodic only with periods that are multiples of 3 lattice units, not {bad}")
    } else {
        return Ok(());
    };
    Err(NoiseError::Period {
        noise: v.name(D),
        reason,
    })
}

/// The kernel of a checked noise.
pub(crate) fn kernel<const D: usize>(v: Variant, p: &SimplexParams<D>) -> SimplexKernel<D> {
    use super::opensimplex2 as os;
    let (r2, cands, grads, raw): (f32, &'static [k::Cand], &'static gt::GradTable, f32) =
        match (v, D) {
            (Variant::Simplex, 2) => (0.5, k::VERTICES_2D, &gt::SIMPLEX_2D, RAW_BOUND_2D),
            (Variant::Simplex, 3) => (0.5, k::VERTICES_3D, &gt::SIMPLEX_3D, RAW_BOUND_3D),
            (Variant::Simplex, _) => (0.5, k::VERTICES_4D, &gt::SIMPLEX_4D, RAW_BOUND_4D),
            (Variant::Fast, 2) => (0.5, k::VERTICES_2D, &gt::OPENSIMPLEX2_2D, os::RAW_BOUND_2D),
            (Variant::Fast, 3) => (0.6, k::R60_3D, &gt::OPENSIMPLEX2_3D, os::RAW_BOUND_3D),
            (Variant::Fast, _) => (0.6, k::R60_4D, &gt::OPENSIMPLEX2_4D, os::RAW_BOUND_4D),
            (Variant::Smooth, 2) => (2.0 / 3.0, k::R67_2D, &gt::OPENSIMPLEX2_2D, os::RAW_BOUND_2S),
            (Variant::Smooth, 3) => (0.75, k::R75_3D, &gt::OPENSIMPLEX2_3D, os::RAW_BOUND_3S),
            (Variant::Smooth, _) => (0.8, k::R80_4D, &gt::OPENSIMPLEX2_4D, os::RAW_BOUND_4S),
        };
    SimplexKernel {
        seed: p.seed.hash32(),
        freq: p.frequency,
        freq32: p.frequency as f32,
        r2,
        cands,
        grads,
        norm: 1.0 / raw,
        period: p.period,
    }
}

/// Implements `Field<PointOf<D>>` (every dimension) and `Reseed` for a
/// simplex-lattice noise `$t<D>` with fields `params` and `kernel`: the
/// per-point entries go to the kernel's reference, the line entries to
/// the row kernels (`crate::simd::simplex_rows`); the point entries are
/// the per-point loops.
macro_rules! simplex_field {
    ($t:ident, $variant:expr) => {
        impl<const D: usize> $t<D> {
            /// A noise with the given parameters.
            ///
            /// # Errors
            /// [`NoiseError::Range`] when `frequency` is outside its range;
            /// [`NoiseError::Period`] for a period the lattice does not
            /// allow (any in 2D and 4D; one not a multiple of 3 in 3D).
            pub fn new(params: SimplexParams<D>) -> Result<Self, NoiseError> {
                $crate::noise::simplex::check($variant, &params)?;
                Ok(Self::build(params))
            }

            fn build(params: SimplexParams<D>) -> Self {
                let kernel = $crate::noise::simplex::kernel($variant, &params);
                $t { params, kernel }
            }

            /// The parameters this noise was built with.
            #[must_use]
            pub fn params(&self) -> &SimplexParams<D> {
                &self.params
            }

            /// The kernel description (tests compare levels on it).
            #[allow(dead_code)]
            pub(crate) fn kernel(&self) -> &$crate::kernel::simplex::SimplexKernel<D> {
                &self.kernel
            }
        }

        impl<const D: usize> $crate::field::Reseed for $t<D> {
            fn reseed(&self, seed: $crate::seed::Seed) -> Self {
                Self::build(SimplexParams {
                    seed,
                    ..self.params
                })
            }
        }

        impl<const D: usize> $crate::field::Field<$crate::field::PointOf<D>> for $t<D>
        where
            $crate::field::Dim<D>: $crate::field::Dims,
        {
            #[inline]
            fn sample(&self, p: <$crate::field::PointOf<D> as $crate::field::Point>::F32) -> f32 {
                self.kernel.sample32($crate::field::arr32(p))
            }
            #[inline]
            fn sample64(&self, p: $crate::field::PointOf<D>) -> f32 {
                self.kernel.sample64($crate::field::arr(p))
            }
            #[inline]
            fn sample_grad(
                &self,
                p: <$crate::field::PointOf<D> as $crate::field::Point>::F32,
            ) -> $crate::field::ValueGrad<<$crate::field::PointOf<D> as $crate::field::Point>::G>
            {
                let (v, g) = self.kernel.grad32($crate::field::arr32(p));
                $crate::field::ValueGrad::new(v, $crate::field::GradVec::from_fn(|a| g[a]))
            }
            #[inline]
            fn sample_grad64(
                &self,
                p: $crate::field::PointOf<D>,
            ) -> $crate::field::ValueGrad<<$crate::field::PointOf<D> as $crate::field::Point>::G>
            {
                let (v, g) = self.kernel.grad64($crate::field::arr(p));
                $crate::field::ValueGrad::new(v, $crate::field::GradVec::from_fn(|a| g[a]))
            }
            fn has_analytic_gradient(&self) -> bool {
                true
            }
            fn sample_line(
                &self,
                line: &$crate::field::Line<$crate::field::PointOf<D>>,
                out: &mut [f32],
            ) {
                $crate::simd::simplex_rows::line(
                    $crate::simd::simplex_rows::level(),
                    &self.kernel,
                    &line.to_d(),
                    out,
                );
            }
            fn sample_line_grad(
                &self,
                line: &$crate::field::Line<$crate::field::PointOf<D>>,
                out: &mut [$crate::field::ValueGrad<
                    <$crate::field::PointOf<D> as $crate::field::Point>::G,
                >],
            ) {
                let n = out.len();
                $crate::simd::simplex_rows::line_grad(
                    $crate::simd::simplex_rows::level(),
                    &self.kernel,
                    &line.to_d(),
                    n,
                    &mut |i, v, g: [f32; D]| {
                        out[i] = $crate::field::ValueGrad::new(
                            v,
                            $crate::field::GradVec::from_fn(|a| g[a]),
                        );
                    },
                );
            }
        }
    };
}
pub(crate) use simplex_field;

/// Simplex noise (Perlin 2001 / Gustavson), `D = 2, 3, 4`. Range `[-1,
/// 1]`. See the [module docs](self).
///
/// ```
/// use proctex::noise::simplex::{Simplex2, SimplexParams};
/// use proctex::field::Field;
/// let n = Simplex2::new(SimplexParams { frequency: 8.0, ..Default::default() }).unwrap();
/// let g = n.sample_grad(glam::Vec2::new(0.3, 0.7));
/// assert!(g.value.abs() <= 1.0);
/// ```
#[derive(Clone, Debug)]
pub struct Simplex<const D: usize> {
    params: SimplexParams<D>,
    kernel: SimplexKernel<D>,
}

/// 2D simplex noise.
pub type Simplex2 = Simplex<2>;
/// 3D simplex noise.
pub type Simplex3 = Simplex<3>;
/// 4D simplex noise.
pub type Simplex4 = Simplex<4>;

simplex_field!(Simplex, Variant::Simplex);

#[cfg(test)]
pub(crate) mod simplex_tests;

#[cfg(test)]
mod tests {
    use super::simplex_tests::*;
    use super::*;

    fn mk<const D: usize>(seed: u64, freq: f64) -> Simplex<D> {
        make(Simplex::new, seed, freq)
    }

    #[test]
    fn raw_bounds_are_the_searched_maxima() {
        check_raw_bound(&mk::<2>(0, 1.0), RAW_BOUND_2D);
        check_raw_bound(&mk::<3>(0, 1.0), RAW_BOUND_3D);
        check_raw_bound(&mk::<4>(0, 1.0), RAW_BOUND_4D);
    }

    #[test]
    fn zero_at_every_vertex() {
        zero_at_nodes(&mk::<2>(5, 1.0), true);
        zero_at_nodes(&mk::<3>(5, 1.0), true);
        zero_at_nodes(&mk::<4>(5, 1.0), true);
    }

    #[test]
    fn only_the_simplex_vertices_contribute() {
        all_candidates_are_needed_and_enough(&mk::<2>(3, 1.0));
        all_candidates_are_needed_and_enough(&mk::<3>(3, 1.0));
        all_candidates_are_needed_and_enough(&mk::<4>(3, 1.0));
    }

    #[test]
    fn common_properties_hold() {
        let (m2, m3, m4) = common(
            |s| mk::<2>(s, 1.0),
            |s| mk::<3>(s, 1.0),
            |s| mk::<4>(s, 1.0),
        );
        assert!(
            m2 > 0.99 && m3 > 0.99 && m4 > 0.99,
            "observed max {m2} {m3} {m4}"
        );
    }

    #[test]
    fn gradients_match_finite_differences() {
        gradients(&mk::<2>(7, 1.3), &mk::<3>(7, 1.3), &mk::<4>(7, 1.3));
    }

    #[test]
    fn lines_equal_points_at_every_level() {
        lines(&mk::<2>(11, 0.37), &mk::<3>(11, 0.37), &mk::<4>(11, 0.37));
    }

    #[test]
    fn periodic_3d_tiles_and_others_are_refused() {
        periodic(
            Variant::Simplex,
            Simplex::<3>::new,
            Simplex::<2>::new,
            Simplex::<4>::new,
        );
    }
}
