//! Noise functions (lecture 8): white noise, lattice value noise, Perlin
//! gradient noise (the lecture's form and Perlin 2002), Lewis sparse
//! convolution and Gabor noise.
//!
//! The lattice noises (white, value, Perlin, improved Perlin) validate their
//! parameters and hand a small description of themselves
//! (`crate::kernel::Lattice`) down to the kernel layer, which evaluates it
//! per point (the scalar reference) and over lines and point sets (the SIMD
//! kernels of `crate::simd`, bit-identical to the reference).

pub mod cellular;
pub mod gabor;
pub mod improved;
pub(crate) mod impulses;
pub mod opensimplex2;
pub mod perlin;
pub mod simplex;
pub mod sparse;
pub mod value;
pub mod white;

#[cfg(test)]
mod dim4;
#[cfg(test)]
mod golden;
#[cfg(test)]
pub(crate) mod testutil;

use crate::param::{Range, RangeError};
pub use cellular::{
    Cellular, Cellular2, Cellular3, Cellular4, CellularError, CellularParams, CellularReturn,
    Metric,
};
pub use gabor::{GaborNoise2, GaborParams};
pub use improved::{
    ImprovedParams, ImprovedPerlin, ImprovedPerlin2, ImprovedPerlin3, ImprovedPerlin4,
};
pub use opensimplex2::{OpenSimplex2, OpenSimplex2S};
pub use perlin::{Perlin, Perlin2, Perlin3, Perlin4, PerlinParams};
pub use simplex::{Simplex, Simplex2, Simplex3, Simplex4, SimplexParams};
pub use sparse::{KernelEval, RadialKernel, SparseNoise2, SparseNoise3, SparseParams};
pub use value::{ValueNoise, ValueNoise2, ValueNoise3, ValueNoise4, ValueParams};

pub use white::{
    TableWhiteNoise, TableWhiteNoise2, TableWhiteNoise3, WhiteNoise, WhiteNoise2, WhiteNoise3,
    WhiteNoise4, WhiteParams,
};

/// An invalid noise parameter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NoiseError {
    /// A numeric parameter is outside its allowed range.
    #[error(transparent)]
    Range(#[from] RangeError),
    /// The noise has no form in this many dimensions (the lecture's table
    /// white noise is 2D and 3D only).
    #[error("{noise} has no {dims}D form")]
    Dimension {
        /// The noise's name.
        noise: &'static str,
        /// The dimension asked for.
        dims: usize,
    },
    /// A period the noise's lattice does not allow (simplex-lattice noises
    /// are periodic only in 3D, with periods that are multiples of 3).
    #[error("{noise} {reason}")]
    Period {
        /// The noise, e.g. "2D simplex noise".
        noise: String,
        /// Why, e.g. "has no periodic variant ...".
        reason: String,
    },
}

/// The frequency range of every lattice noise (lattice cells per field
/// unit): the positive normal f32 values, so the f32 entry point's scale is
/// neither 0 nor infinite.
pub const FREQUENCY: Range = Range::closed(f32::MIN_POSITIVE as f64, f32::MAX as f64);

/// Checks a frequency (domain scale, lattice cells per field unit).
pub(crate) fn check_frequency(frequency: f64) -> Result<(), NoiseError> {
    Ok(FREQUENCY.check("frequency", frequency)?)
}

/// Implements `Field<PointOf<D>>` for a lattice noise `$t<D>` (every
/// dimension at once) from its field `kernel: Lattice<D>`: the per-point
/// entries go to the one-lane point kernel (`crate::simd::points`, equal to
/// the kernel's scalar reference bit for bit), the batch entries to the
/// SIMD layer (`crate::simd::lattice`, `crate::simd::points`).
macro_rules! lattice_field {
    ($t:ident) => {
        impl<const D: usize> $crate::field::Field<$crate::field::PointOf<D>> for $t<D>
        where
            $crate::field::Dim<D>: $crate::field::Dims,
        {
            #[inline]
            fn sample(&self, p: <$crate::field::PointOf<D> as $crate::field::Point>::F32) -> f32 {
                $crate::simd::points::one32::<D, false>(&self.kernel, $crate::field::arr32(p)).0
            }
            #[inline]
            fn sample64(&self, p: $crate::field::PointOf<D>) -> f32 {
                $crate::simd::points::one64::<D, false>(&self.kernel, $crate::field::arr(p)).0
            }
            #[inline]
            fn sample_grad(
                &self,
                p: <$crate::field::PointOf<D> as $crate::field::Point>::F32,
            ) -> $crate::field::ValueGrad<<$crate::field::PointOf<D> as $crate::field::Point>::G>
            {
                let (v, g) =
                    $crate::simd::points::one32::<D, true>(&self.kernel, $crate::field::arr32(p));
                $crate::field::ValueGrad::new(v, $crate::field::GradVec::from_fn(|a| g[a]))
            }
            #[inline]
            fn sample_grad64(
                &self,
                p: $crate::field::PointOf<D>,
            ) -> $crate::field::ValueGrad<<$crate::field::PointOf<D> as $crate::field::Point>::G>
            {
                let (v, g) =
                    $crate::simd::points::one64::<D, true>(&self.kernel, $crate::field::arr(p));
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
                $crate::simd::lattice::line(&self.kernel, &line.to_d(), out);
            }
            fn sample_line_grad(
                &self,
                line: &$crate::field::Line<$crate::field::PointOf<D>>,
                out: &mut [$crate::field::ValueGrad<
                    <$crate::field::PointOf<D> as $crate::field::Point>::G,
                >],
            ) {
                $crate::simd::lattice::line_grad(&self.kernel, &line.to_d(), out);
            }
            fn sample_points(&self, points: &[$crate::field::PointOf<D>], out: &mut [f32]) {
                $crate::simd::lattice::points(&self.kernel, points, out);
            }
            fn sample_points_grad(
                &self,
                points: &[$crate::field::PointOf<D>],
                out: &mut [$crate::field::ValueGrad<
                    <$crate::field::PointOf<D> as $crate::field::Point>::G,
                >],
            ) {
                $crate::simd::lattice::points_grad(&self.kernel, points, out);
            }
        }

        impl<const D: usize> $t<D> {
            /// The kernel description (tests compare levels on it).
            #[allow(dead_code)]
            pub(crate) fn kernel(&self) -> &$crate::kernel::Lattice<D> {
                &self.kernel
            }
        }
    };
}
pub(crate) use lattice_field;
