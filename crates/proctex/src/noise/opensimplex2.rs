//! OpenSimplex2 and OpenSimplex2S (K.jpg, 2019-2022; the patent-free
//! simplex-type noises most engines ship, FastNoise2's "Simplex" family and
//! "SuperSimplex"), 2D, 3D and 4D.
//!
//! Both are the simplex-lattice sum of [`super::simplex`]
//!
//! ```text
//! N(p) = norm * sum_v max(r^2 - |p - v|^2, 0)^4 (g_v . (p - v))
//! ```
//!
//! over **the same lattices, falloff radii and gradient sets as K.jpg's
//! reference implementation** (`github.com/KdotJPG/OpenSimplex2`,
//! `java/OpenSimplex2.java`, `java/OpenSimplex2S.java`):
//!
//! | variant | 2D | 3D | 4D |
//! |---|---|---|---|
//! | OpenSimplex2 (fast) `r^2` | 1/2 | 3/5 | 3/5 |
//! | OpenSimplex2S (smooth) `r^2` | 2/3 | 3/4 | 4/5 |
//! | gradients (both) | 24 directions | 48 | 160 |
//!
//! Lattices: 2D the triangular lattice with the standard skew
//! (`noise2`), 3D the body-centred cubic lattice in the reference's
//! fallback orientation (`noise3_Fallback`), 4D `A_4*` in the fallback
//! orientation (`noise4_Fallback`); `crate::kernel::simplex` shows that
//! these are exactly Gustavson's skewed lattices, which is how we evaluate
//! them. What differs from the reference: our integer hash and seeding
//! ([`crate::hash`]; the reference hashes with 64-bit primes), so the
//! gradient drawn at a node differs and values are not equal to the
//! reference's; the reference's 3D gradients (given in its rotated frame)
//! are carried into ours by the rotation, and scaled to unit length; and
//! the normalisation is our own measured bound instead of the reference's
//! empirical normaliser. The reference visits fewer nodes by finer case
//! analysis; we sum every node that can reach the base simplex, masked
//! (the same function: nodes outside the radius add exactly 0).
//!
//! Where they differ from [`super::Simplex`]: OpenSimplex2 2D is simplex
//! noise's lattice and kernel with a richer gradient set (24 directions
//! instead of 8, so less directional bias); in 3D and 4D it uses a larger
//! radius (more overlap, smoother, no simplex-face creases). OpenSimplex2S
//! uses the largest radius that still has a finite small neighbourhood:
//! the smoothest and most isotropic, and the slowest.
//!
//! # Output range
//! `[-1, 1]`, tight: the raw sum is divided by its maximum over the base
//! simplex with every node choosing its best gradient, found by a grid
//! search with refinement ([`RAW_BOUND_2D`] ... [`RAW_BOUND_4S`]; a test
//! repeats the search, and the constants carry a 1e-4 margin). Random
//! OpenSimplex2 fields come within 0.1% of it in 2D and 3D and 2.4% in 4D
//! (observed over 160 000 samples); OpenSimplex2S is tested above 0.75.
//!
//! # Periodic variants
//! As for simplex noise: 3D only, periods multiples of 3 lattice units;
//! none in 2D and 4D. Non-finite input returns `0` with zero gradient.

use super::simplex::{simplex_field, SimplexParams, Variant};
use super::NoiseError;
use crate::kernel::simplex::SimplexKernel;

/// Maximum of the raw OpenSimplex2 2D sum (see the module docs).
pub const RAW_BOUND_2D: f32 = 0.010_017_343;
/// Maximum of the raw OpenSimplex2 3D sum.
pub const RAW_BOUND_3D: f32 = 0.024_143_493;
/// Maximum of the raw OpenSimplex2 4D sum.
pub const RAW_BOUND_4D: f32 = 0.021_990_673;
/// Maximum of the raw OpenSimplex2S 2D sum.
pub const RAW_BOUND_2S: f32 = 0.054_824_16;
/// Maximum of the raw OpenSimplex2S 3D sum.
pub const RAW_BOUND_3S: f32 = 0.084_274_487;
/// Maximum of the raw OpenSimplex2S 4D sum.
pub const RAW_BOUND_4S: f32 = 0.111_285_16;

/// OpenSimplex2 ("fast"), `D = 2, 3, 4`. Range `[-1, 1]`. See the
/// [module docs](self).
///
/// ```
/// use proctex::noise::opensimplex2::OpenSimplex2;
/// use proctex::noise::simplex::SimplexParams;
/// use proctex::field::Field;
/// let n = OpenSimplex2::<3>::new(SimplexParams { frequency: 4.0, ..Default::default() }).unwrap();
/// assert!(n.sample64(glam::DVec3::new(0.3, 0.7, 0.1)).abs() <= 1.0);
/// ```
#[derive(Clone, Debug)]
pub struct OpenSimplex2<const D: usize> {
    params: SimplexParams<D>,
    kernel: SimplexKernel<D>,
}

/// OpenSimplex2S ("smooth", SuperSimplex), `D = 2, 3, 4`. Range `[-1,
/// 1]`. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct OpenSimplex2S<const D: usize> {
    params: SimplexParams<D>,
    kernel: SimplexKernel<D>,
}

simplex_field!(OpenSimplex2, Variant::Fast);
simplex_field!(OpenSimplex2S, Variant::Smooth);

#[cfg(test)]
mod tests {
    use super::super::simplex::simplex_tests::*;
    use super::*;

    fn fast<const D: usize>(seed: u64, freq: f64) -> OpenSimplex2<D> {
        make(OpenSimplex2::new, seed, freq)
    }

    fn smooth<const D: usize>(seed: u64, freq: f64) -> OpenSimplex2S<D> {
        make(OpenSimplex2S::new, seed, freq)
    }

    #[test]
    fn raw_bounds_are_the_searched_maxima() {
        check_raw_bound(&fast::<2>(0, 1.0), RAW_BOUND_2D);
        check_raw_bound(&fast::<3>(0, 1.0), RAW_BOUND_3D);
        check_raw_bound(&fast::<4>(0, 1.0), RAW_BOUND_4D);
        check_raw_bound(&smooth::<2>(0, 1.0), RAW_BOUND_2S);
        check_raw_bound(&smooth::<3>(0, 1.0), RAW_BOUND_3S);
        check_raw_bound(&smooth::<4>(0, 1.0), RAW_BOUND_4S);
    }

    #[test]
    fn candidate_lists_are_exactly_the_reachable_nodes() {
        all_candidates_are_needed_and_enough(&fast::<2>(3, 1.0));
        all_candidates_are_needed_and_enough(&fast::<3>(3, 1.0));
        all_candidates_are_needed_and_enough(&fast::<4>(3, 1.0));
        all_candidates_are_needed_and_enough(&smooth::<2>(3, 1.0));
        all_candidates_are_needed_and_enough(&smooth::<3>(3, 1.0));
        all_candidates_are_needed_and_enough(&smooth::<4>(3, 1.0));
    }

    #[test]
    fn nearly_zero_at_every_node() {
        zero_at_nodes(&fast::<2>(5, 1.0), true);
        zero_at_nodes(&fast::<3>(5, 1.0), true);
        zero_at_nodes(&fast::<4>(5, 1.0), true);
        zero_at_nodes(&smooth::<2>(5, 1.0), false);
        zero_at_nodes(&smooth::<3>(5, 1.0), false);
        zero_at_nodes(&smooth::<4>(5, 1.0), false);
    }

    #[test]
    fn gradient_tables_are_the_reference_directions() {
        gradient_table_checks();
    }

    #[test]
    fn common_properties_hold() {
        let (m2, m3, m4) = common(
            |s| fast::<2>(s, 1.0),
            |s| fast::<3>(s, 1.0),
            |s| fast::<4>(s, 1.0),
        );
        assert!(
            m2 > 0.99 && m3 > 0.99 && m4 > 0.95,
            "fast: observed max {m2} {m3} {m4}"
        );
        let (m2, m3, m4) = common(
            |s| smooth::<2>(s, 1.0),
            |s| smooth::<3>(s, 1.0),
            |s| smooth::<4>(s, 1.0),
        );
        assert!(
            m2 > 0.75 && m3 > 0.75 && m4 > 0.75,
            "smooth: observed max {m2} {m3} {m4}"
        );
    }

    #[test]
    fn gradients_match_finite_differences() {
        gradients(&fast::<2>(7, 1.3), &fast::<3>(7, 1.3), &fast::<4>(7, 1.3));
        gradients(
            &smooth::<2>(7, 1.3),
            &smooth::<3>(7, 1.3),
            &smooth::<4>(7, 1.3),
        );
    }

    #[test]
    fn lines_equal_points_at_every_level() {
        lines(
            &fast::<2>(11, 0.37),
            &fast::<3>(11, 0.37),
            &fast::<4>(11, 0.37),
        );
        lines(
            &smooth::<2>(11, 0.37),
            &smooth::<3>(11, 0.37),
            &smooth::<4>(11, 0.37),
        );
    }

    #[test]
    fn periodic_3d_tiles_and_others_are_refused() {
        periodic(
            Variant::Fast,
            OpenSimplex2::<3>::new,
            OpenSimplex2::<2>::new,
            OpenSimplex2::<4>::new,
        );
        periodic(
            Variant::Smooth,
            OpenSimplex2S::<3>::new,
            OpenSimplex2S::<2>::new,
            OpenSimplex2S::<4>::new,
        );
    }

    #[test]
    fn the_variants_differ_and_fast_2d_is_simplex_with_other_gradients() {
        use crate::field::Field;
        let s = super::super::Simplex::<2>::new(SimplexParams::default()).unwrap();
        let f = fast::<2>(0, 1.0);
        let m = smooth::<2>(0, 1.0);
        let (ks, kf) = (s.kernel(), f.kernel());
        assert_eq!((ks.r2, ks.cands), (kf.r2, kf.cands));
        let p = glam::DVec2::new(0.3, 0.8);
        assert_ne!(s.sample64(p), f.sample64(p));
        assert_ne!(f.sample64(p), m.sample64(p));
    }
}
