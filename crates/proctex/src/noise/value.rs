//! Lattice value noise (lecture 8.2, 8.3): random values at the integer
//! lattice nodes, interpolated separably.
//!
//! Node `n` carries `v[n] = to_signed_unit(hash(seed, n))`, uniform in
//! `[-1, 1]` (the same value [`super::white::WhiteNoise`] gives cell `n`).
//! The noise at `q = p * frequency` is the tensor-product reconstruction
//!
//! ```text
//! N(q) = sum over nodes n of  prod_axis w_axis[n_axis](frac_axis) * v[n]
//! ```
//!
//! with the 1D kernel chosen by [`ValueParams::interp`] ([`Interp`]): 1, 2 or
//! 4 taps per axis, i.e. 1, 4 or 16 nodes in 2D and 1, 8 or 64 in 3D (the
//! lecture's "4 to 16 / 8 to 64 nodes"; nearest uses one). The gradient is
//! the same sum with one factor replaced by its derivative weight.
//!
//! # Output range
//! - nearest, linear, smoothstep, quintic: `[-1, 1]`; tight (they interpolate,
//!   so every node value, uniform in `[-1, 1]`, is attained).
//! - B-spline: `[-1, 1]` (convex weights); the bound is a supremum, attained
//!   only where all 4^D nodes are near the same extreme, so a sample stays
//!   inside (observed max over 10^6 samples of seed 1: 0.904 in 2D, 0.728
//!   in 3D).
//! - Catmull-Rom: `[-1.25^D, 1.25^D]` (±1.5625 in 2D, ±1.953 in 3D): its
//!   weights are partly negative with `sum |w| <= 1.25` per axis, attained at
//!   `frac = 0.5` with node values `sign(w)`. Not normalised, so node values
//!   are kept exactly (observed max over 10^6 samples: 1.287 in 2D, 1.357
//!   in 3D).
//!
//! [`ValueNoise::bound`] returns the documented bound. Non-finite input
//! (after scaling) returns `0` with zero gradient.

use super::{check_frequency, lattice_field, NoiseError};
use crate::field::Reseed;
use crate::interp::Interp;
use crate::kernel::{Kind, Lattice};
use crate::lattice::Period;
use crate::seed::Seed;

/// Parameters of [`ValueNoise`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValueParams<const D: usize> {
    /// Source of randomness. Default `Seed(0)`.
    pub seed: Seed,
    /// Lattice cells per field unit (feature size `1 / frequency`). Default
    /// 1; allowed `1.2e-38 ..= 3.4e38`.
    pub frequency: f64,
    /// Optional period per axis, in cells (0 = not periodic). Default none.
    pub period: Period<D>,
    /// The separable interpolation kernel. Default [`Interp::Quintic`].
    pub interp: Interp,
}

impl<const D: usize> Default for ValueParams<D> {
    fn default() -> Self {
        ValueParams {
            seed: Seed(0),
            frequency: 1.0,
            period: Period::NONE,
            interp: Interp::Quintic,
        }
    }
}

/// Lattice value noise with a selectable kernel; range `±ValueNoise::bound()`
/// (1 except Catmull-Rom). See the [module docs](self).
///
/// ```
/// use proctex::noise::value::{ValueNoise2, ValueParams};
/// use proctex::interp::Interp;
/// use proctex::field::Field;
/// let n = ValueNoise2::new(ValueParams { interp: Interp::BSpline, frequency: 4.0, ..Default::default() })
///     .unwrap();
/// let g = n.sample_grad(glam::Vec2::new(0.3, 0.7));
/// assert!(g.value.abs() <= n.bound());
/// ```
#[derive(Clone, Debug)]
pub struct ValueNoise<const D: usize> {
    params: ValueParams<D>,
    kernel: Lattice<D>,
}

/// 2D lattice value noise.
pub type ValueNoise2 = ValueNoise<2>;
/// 3D lattice value noise.
pub type ValueNoise3 = ValueNoise<3>;
/// 4D value noise (3D plus time, or seamless loops).
pub type ValueNoise4 = ValueNoise<4>;

impl<const D: usize> ValueNoise<D> {
    /// A value noise with the given parameters.
    ///
    /// # Errors
    /// [`NoiseError::Range`] when `frequency` is outside its range.
    pub fn new(params: ValueParams<D>) -> Result<Self, NoiseError> {
        check_frequency(params.frequency)?;
        Ok(Self::build(params))
    }

    fn build(params: ValueParams<D>) -> Self {
        let kernel = Lattice {
            kind: Kind::Value(params.interp),
            seed: params.seed.hash32(),
            freq: params.frequency,
            freq32: params.frequency as f32,
            period: params.period,
            norm: 1.0,
        };
        ValueNoise { params, kernel }
    }

    /// The parameters this noise was built with.
    #[must_use]
    pub fn params(&self) -> &ValueParams<D> {
        &self.params
    }

    /// The documented output bound `B`: every value lies in `[-B, B]`.
    /// `1.25^D` for Catmull-Rom, 1 for the other kernels.
    #[must_use]
    pub fn bound(&self) -> f32 {
        self.params.interp.overshoot().powi(D as i32)
    }
}

impl<const D: usize> Reseed for ValueNoise<D> {
    fn reseed(&self, seed: Seed) -> Self {
        Self::build(ValueParams {
            seed,
            ..self.params
        })
    }
}

lattice_field!(ValueNoise);

#[cfg(test)]
mod tests {
    use super::super::white::{WhiteNoise2, WhiteParams};
    use super::*;
    use crate::field::Field;
    use crate::noise::testutil::*;
    use glam::{DVec2, DVec3};
    use proptest::prelude::*;

    fn n2(seed: u64, interp: Interp, freq: f64) -> ValueNoise2 {
        ValueNoise2::new(ValueParams {
            seed: Seed(seed),
            frequency: freq,
            interp,
            ..Default::default()
        })
        .unwrap()
    }
    fn n3(seed: u64, interp: Interp, freq: f64) -> ValueNoise3 {
        ValueNoise3::new(ValueParams {
            seed: Seed(seed),
            frequency: freq,
            interp,
            ..Default::default()
        })
        .unwrap()
    }

    #[test]
    fn nearest_is_white_noise_shifted_by_half_a_cell() {
        let v = n2(11, Interp::Nearest, 1.0);
        let w = WhiteNoise2::new(WhiteParams {
            seed: Seed(11),
            ..Default::default()
        })
        .unwrap();
        for i in 0..500 {
            let p = DVec2::new(i as f64 * 0.375 - 50.0, i as f64 * 0.625);
            assert_eq!(v.sample64(p), w.sample64(p + DVec2::splat(0.5)));
        }
    }

    #[test]
    fn interpolating_kernels_pass_through_node_values() {
        let w = WhiteNoise2::new(WhiteParams {
            seed: Seed(3),
            ..Default::default()
        })
        .unwrap();
        for k in Interp::ALL.into_iter().filter(|k| k.is_interpolating()) {
            let v = n2(3, k, 1.0);
            for i in -20..20 {
                let p = DVec2::new(i as f64, (i * 7 % 13) as f64);
                assert_eq!(v.sample64(p), w.sample64(p + DVec2::splat(0.5)), "{k:?}");
            }
        }
        // The B-spline smooths: at a node it differs from the node value.
        let b = n2(3, Interp::BSpline, 1.0);
        let differs = (0..20)
            .filter(|&i| {
                let p = DVec2::new(i as f64, 0.0);
                b.sample64(p) != w.sample64(p + DVec2::splat(0.5))
            })
            .count();
        assert_eq!(differs, 20);
    }

    #[test]
    fn ranges_hold_and_are_tight() {
        for k in Interp::ALL {
            let (a, b) = (n2(1, k, 1.0), n3(1, k, 1.0));
            let m2 = check_range(&grid2(&a, 256, 0.61), a.bound(), k.name());
            let m3 = check_range(&grid3(&b, 256, 0.61), b.bound(), k.name());
            if k.is_interpolating() {
                assert!(m2 > 0.9 * a.bound().min(1.0), "{k:?} 2D max {m2}");
                assert!(m3 > 0.9 * b.bound().min(1.0), "{k:?} 3D max {m3}");
            }
            // Catmull-Rom overshoots the node range in practice too.
            if k == Interp::CatmullRom {
                assert!(m2 > 1.0 && m3 > 1.0, "{m2} {m3}");
            }
        }
    }

    /// The bounds are suprema: the kernels reach them for adversarial node
    /// values (all 1 for the convex kernels, sign(w) for Catmull-Rom at 0.5).
    #[test]
    fn bounds_are_attained_by_extreme_node_values() {
        let frac2 = [0.5f32, 0.5];
        let frac3 = [0.5f32; 3];
        let ones2 = |_: [i32; 2]| 1.0;
        let ones3 = |_: [i32; 3]| 1.0;
        for k in Interp::ALL {
            let (v2, _) = dispatch_test2(k, frac2, ones2);
            let (v3, _) = dispatch_test3(k, frac3, ones3);
            assert!((v2 - 1.0).abs() < 1e-6 && (v3 - 1.0).abs() < 1e-6, "{k:?}");
        }
        // sign(w) of Catmull-Rom at t = 0.5 is (-, +, +, -) for offsets -1..=2.
        let s = |o: i32| if o == 0 || o == 1 { 1.0 } else { -1.0 };
        let (v2, _) = dispatch_test2(Interp::CatmullRom, frac2, |o| s(o[0]) * s(o[1]));
        let (v3, _) = dispatch_test3(Interp::CatmullRom, frac3, |o| s(o[0]) * s(o[1]) * s(o[2]));
        assert!((v2 - 1.5625).abs() < 1e-6, "{v2}");
        assert!((v3 - 1.953_125).abs() < 1e-6, "{v3}");
    }

    fn dispatch_test2(k: Interp, frac: [f32; 2], f: impl Fn([i32; 2]) -> f32) -> (f32, [f32; 2]) {
        crate::kernel::value::value_interp(k, frac, f)
    }
    fn dispatch_test3(k: Interp, frac: [f32; 3], f: impl Fn([i32; 3]) -> f32) -> (f32, [f32; 3]) {
        crate::kernel::value::value_interp(k, frac, f)
    }

    #[test]
    fn seeds_decorrelate() {
        for k in [
            Interp::Linear,
            Interp::Quintic,
            Interp::CatmullRom,
            Interp::BSpline,
        ] {
            let r = pearson(
                &grid2(&n2(1, k, 1.0), 256, 0.71),
                &grid2(&n2(2, k, 1.0), 256, 0.71),
            );
            assert!(r.abs() < 0.05, "{k:?} 2D r = {r}");
            let r = pearson(
                &grid3(&n3(1, k, 1.0), 256, 0.71),
                &grid3(&n3(2, k, 1.0), 256, 0.71),
            );
            assert!(r.abs() < 0.05, "{k:?} 3D r = {r}");
        }
    }

    #[test]
    fn full_detail_at_1e9() {
        for k in [Interp::Quintic, Interp::CatmullRom, Interp::BSpline] {
            let (a, b) = (n2(4, k, 1.0), n3(4, k, 1.0));
            let r2: Vec<f32> = (0..1000)
                .map(|i| a.sample64(DVec2::new(1e9 + i as f64 * 0.01, -1e9 + 0.3)))
                .collect();
            let r3: Vec<f32> = (0..1000)
                .map(|i| b.sample64(DVec3::new(1e9 + i as f64 * 0.01, 0.3, -1e9)))
                .collect();
            check_continuous_run(&r2, 0.1, k.name());
            check_continuous_run(&r3, 0.1, k.name());
        }
    }

    #[test]
    fn non_finite_input_gives_zero() {
        for k in Interp::ALL {
            let (a, b) = (n2(4, k, 1.0), n3(4, k, 1.0));
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(a.sample64(DVec2::new(v, 0.5)), 0.0);
                let g = b.sample_grad64(DVec3::new(0.5, v, 0.5));
                assert_eq!((g.value, g.grad), (0.0, glam::Vec3::ZERO));
                assert_eq!(b.sample(glam::Vec3::new(0.5, 0.5, v as f32)), 0.0);
            }
        }
    }

    #[test]
    fn periodic_variants_tile_bit_for_bit() {
        for k in Interp::ALL {
            let a = ValueNoise2::new(ValueParams {
                seed: Seed(6),
                frequency: 2.0,
                period: Period([4, 6]),
                interp: k,
            })
            .unwrap();
            let b = ValueNoise3::new(ValueParams {
                seed: Seed(6),
                frequency: 4.0,
                period: Period([3, 5, 2]),
                interp: k,
            })
            .unwrap();
            for i in 0..64 {
                let p = DVec2::new(i as f64 / 16.0 - 2.0, (i * 5 % 64) as f64 / 16.0);
                for s in [DVec2::new(2.0, 0.0), DVec2::new(0.0, 3.0)] {
                    assert_eq!(a.sample_grad64(p), a.sample_grad64(p + s), "{k:?}");
                    assert_eq!(a.sample(p.as_vec2()), a.sample((p + s).as_vec2()), "{k:?}");
                }
                let q = DVec3::new(p.x, p.y, (i * 3 % 64) as f64 / 32.0);
                for s in [DVec3::X * 0.75, DVec3::Y * 1.25, DVec3::Z * 0.5] {
                    assert_eq!(b.sample_grad64(q), b.sample_grad64(q + s), "{k:?}");
                }
            }
        }
    }

    #[test]
    fn nearest_has_zero_gradient() {
        let a = n3(2, Interp::Nearest, 3.0);
        assert!(a.has_analytic_gradient());
        let g = a.sample_grad64(DVec3::new(0.1, 0.2, 0.3));
        assert_eq!(g.grad, glam::Vec3::ZERO);
        assert_eq!(g.value, a.sample64(DVec3::new(0.1, 0.2, 0.3)));
    }

    #[test]
    fn invalid_params_are_rejected() {
        assert!(ValueNoise2::new(ValueParams {
            frequency: f64::NAN,
            ..Default::default()
        })
        .is_err());
    }

    fn interp_strategy() -> impl Strategy<Value = Interp> {
        prop::sample::select(Interp::ALL.to_vec())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn gradient_matches_central_differences(
            k in interp_strategy(),
            seed in 0u64..1000,
            x in -50.0f64..50.0, y in -50.0f64..50.0, z in -50.0f64..50.0,
        ) {
            let freq = 1.7;
            prop_assume!(stencil_inside(&[x, y, z], freq, k == Interp::Nearest));
            let b = n3(seed, k, freq);
            let p = DVec3::new(x, y, z);
            let g = b.sample_grad64(p);
            prop_assert_eq!(g.value, b.sample64(p));
            for (a, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
                check_derivative(|s| {
                    let g = b.sample_grad64(p + e * s);
                    (g.value, g.grad[a])
                }, k.name());
            }
            let a2 = n2(seed, k, freq);
            let p2 = p.truncate();
            for (a, e) in [DVec2::X, DVec2::Y].into_iter().enumerate() {
                check_derivative(|s| {
                    let g = a2.sample_grad64(p2 + e * s);
                    (g.value, g.grad[a])
                }, k.name());
            }
            // The f32 entry point agrees with the f64 one at moderate |p|.
            let g32 = b.sample_grad(p.as_vec3());
            prop_assert!((g32.value - b.sample64(p.as_vec3().as_dvec3())).abs() < 2e-4);
        }

        #[test]
        fn batch_equals_pointwise_and_is_deterministic(
            k in interp_strategy(), seed in 0u64..1000,
            ox in -10.0f64..10.0, oy in -10.0f64..10.0, step in 0.01f64..0.5,
        ) {
            let a = n2(seed, k, 1.3);
            let a2 = n2(seed + 1, k, 1.3).reseed(Seed(seed));
            let mut out = vec![0.0; 24];
            a.fill_grid(DVec2::new(ox, oy), DVec2::new(step, 0.0), DVec2::new(0.0, step), 6, &mut out);
            for (i, v) in out.iter().enumerate() {
                let p = DVec2::new(ox + (i % 6) as f64 * step, oy + (i / 6) as f64 * step);
                prop_assert_eq!(*v, a.sample64(p));
                prop_assert_eq!(*v, a2.sample64(p));
            }
            let b = n3(seed, k, 1.3);
            let mut out3 = vec![0.0; 8];
            b.fill_row(DVec3::new(ox, oy, 0.5), DVec3::new(step, 0.0, step), &mut out3);
            for (i, v) in out3.iter().enumerate() {
                let p = DVec3::new(ox + i as f64 * step, oy, 0.5 + i as f64 * step);
                prop_assert_eq!(*v, b.sample64(p));
            }
        }
    }
}
