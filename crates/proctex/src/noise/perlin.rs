//! Perlin gradient noise in the lecture's form (lecture 8.4), 2D, 3D and 4D.
//!
//! Every lattice node `n` carries a random unit gradient `g` and a value `d`,
//! both drawn from a [`CellRng`] seeded with the node's hash: `g` by
//! rejection (draw components uniform in `[-1, 1]`, keep the vector if it lies
//! inside the unit disc/ball, normalise it; the distribution is uniform over
//! directions), then `d` uniform in `[-1, 1]` times
//! [`PerlinParams::value_amplitude`]. The node's linear function is
//!
//! ```text
//! K_n(q) = d_n + g_n . (q - n)
//! ```
//!
//! (the lecture precomputes `d' = d - g . n` to evaluate it in absolute
//! coordinates; the relative form used here is the same function and keeps
//! full precision far from the origin). The noise blends the `2^D` corner
//! functions with the cubic weights `w(t) = 2|t|^3 - 3t^2 + 1` (`|t| < 1`):
//!
//! ```text
//! Noise(q) = C * sum over the 2^D corners n of  prod_axis w(q_a - n_a) * K_n(q)
//! ```
//!
//! With `value_amplitude = 0` this is classic gradient noise: exactly zero at
//! every lattice node. With `d != 0` the lattice zeros disappear.
//!
//! # Output range
//! `[-1, 1]`, tight as a supremum. Since the weights are non-negative and sum
//! to one, `|Noise| <= C * max_q sum_n W_n(q) (a + |q - n|)` with
//! `a = value_amplitude`, and this is attained (gradients pointing along
//! `q - n`, `d = ±1`). The maximum of `sum_n W_n |q - n|` is at the cell
//! centre, `sqrt(D) / 2` (found by a grid search plus local refinement; see
//! the tests), so `C = 1 / (a + sqrt(D) / 2)`. A random field gets near the
//! bound only where all 2^D independent gradients line up (and, for `a > 0`,
//! the node values agree): 2D classic noise does within 10^5 cells (tested),
//! but for 3D the mean of 8 independent direction cosines must exceed 0.9, a
//! chance of about 10^-8 per cell, so no practical sample shows it. Observed
//! max over 10^6 grid samples of seed 1: 0.987 (2D) and 0.785 (3D) with
//! `a = 0`; 0.883 and 0.683 with `a = 0.5`. The bound itself is attained
//! exactly by the extreme configuration (tested).
//!
//! Non-finite input (after scaling) returns `0` with zero gradient.
//!
//! See also [`super::improved`] (Perlin 2002) for the faster, more common
//! variant.

use super::{check_frequency, lattice_field, NoiseError};
use crate::field::Reseed;
use crate::kernel::gradient::lecture_term_bound;
use crate::kernel::{Kind, Lattice};
use crate::lattice::Period;
use crate::param::Range;
use crate::seed::Seed;

/// Parameters of [`Perlin`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerlinParams<const D: usize> {
    /// Source of randomness. Default `Seed(0)`.
    pub seed: Seed,
    /// Lattice cells per field unit (features about `1 / frequency` wide).
    /// Default 1; allowed `1.2e-38 ..= 3.4e38`.
    pub frequency: f64,
    /// Optional period per axis, in cells (0 = not periodic). Default none.
    pub period: Period<D>,
    /// Scale `a` of the node values `d` (uniform in `[-a, a]`). `0` (the
    /// default) is classic gradient noise; `0.5` gives a visible value
    /// component without hiding the gradient structure. Allowed: finite,
    /// `0 ..= 1e6`.
    pub value_amplitude: f32,
}

impl<const D: usize> PerlinParams<D> {
    /// The range of [`PerlinParams::value_amplitude`].
    pub const VALUE_AMPLITUDE: Range = Range::closed(0.0, 1e6);
}

impl<const D: usize> Default for PerlinParams<D> {
    fn default() -> Self {
        PerlinParams {
            seed: Seed(0),
            frequency: 1.0,
            period: Period::NONE,
            value_amplitude: 0.0,
        }
    }
}

/// The lecture's Perlin noise: random unit gradients plus node values,
/// blended with `w(t) = 2|t|^3 - 3t^2 + 1`. Range `[-1, 1]`. See the
/// [module docs](self).
///
/// ```
/// use proctex::noise::perlin::{Perlin3, PerlinParams};
/// use proctex::field::Field;
/// let n = Perlin3::new(PerlinParams { frequency: 4.0, ..Default::default() }).unwrap();
/// // Classic gradient noise vanishes at the lattice nodes.
/// assert_eq!(n.sample(glam::Vec3::new(0.25, 0.5, 1.0)), 0.0);
/// ```
#[derive(Clone, Debug)]
pub struct Perlin<const D: usize> {
    params: PerlinParams<D>,
    kernel: Lattice<D>,
}

/// 2D lecture Perlin noise.
pub type Perlin2 = Perlin<2>;
/// 3D lecture Perlin noise.
pub type Perlin3 = Perlin<3>;
/// 4D lecture Perlin noise (3D plus time, or seamless loops).
pub type Perlin4 = Perlin<4>;

impl<const D: usize> Perlin<D> {
    /// A lecture Perlin noise with the given parameters.
    ///
    /// # Errors
    /// [`NoiseError::Range`] when `frequency` or `value_amplitude` is
    /// outside its range.
    pub fn new(params: PerlinParams<D>) -> Result<Self, NoiseError> {
        check_frequency(params.frequency)?;
        PerlinParams::<D>::VALUE_AMPLITUDE
            .check("value_amplitude", f64::from(params.value_amplitude))?;
        Ok(Self::build(params))
    }

    fn build(params: PerlinParams<D>) -> Self {
        let kernel = Lattice {
            kind: Kind::Perlin {
                amp: params.value_amplitude,
            },
            seed: params.seed.hash32(),
            freq: params.frequency,
            freq32: params.frequency as f32,
            period: params.period,
            norm: 1.0 / (params.value_amplitude + lecture_term_bound(D)),
        };
        Perlin { params, kernel }
    }

    /// The parameters this noise was built with.
    #[must_use]
    pub fn params(&self) -> &PerlinParams<D> {
        &self.params
    }

    /// The factor `C = 1 / (value_amplitude + sqrt(D) / 2)` that maps the raw
    /// sum onto `[-1, 1]`.
    #[must_use]
    pub fn normalisation(&self) -> f32 {
        self.kernel.norm
    }
}

impl<const D: usize> Reseed for Perlin<D> {
    fn reseed(&self, seed: Seed) -> Self {
        Self::build(PerlinParams {
            seed,
            ..self.params
        })
    }
}

lattice_field!(Perlin);

/// Shared tests of the two gradient noises (used by `improved` too).
#[cfg(test)]
pub(crate) mod gradient_tests {
    use crate::field::{Field, Reseed};
    use crate::noise::testutil::*;
    use crate::seed::Seed;
    use glam::{DVec2, DVec3, Vec2, Vec3};

    /// Range, decorrelation, 1e9 detail, non-finite input, determinism.
    /// Returns the observed max |n| in 2D and 3D.
    pub fn common_properties<A, B>(mk2: impl Fn(u64) -> A, mk3: impl Fn(u64) -> B) -> (f32, f32)
    where
        A: Field<DVec2> + Reseed,
        B: Field<DVec3> + Reseed,
    {
        let (a1, a2, b1, b2) = (mk2(1), mk2(2), mk3(1), mk3(2));
        let (g1, g2) = (grid2(&a1, 256, 0.71), grid2(&a2, 256, 0.71));
        let (h1, h2) = (grid3(&b1, 256, 0.71), grid3(&b2, 256, 0.71));
        let r = pearson(&g1, &g2);
        assert!(r.abs() < 0.05, "2D seeds 1, 2: r = {r}");
        let r = pearson(&h1, &h2);
        assert!(r.abs() < 0.05, "3D seeds 1, 2: r = {r}");
        let m2 = check_range(&g1, 1.0, "2D");
        let m3 = check_range(&h1, 1.0, "3D");
        // Full detail at 1e9 on the f64 path.
        let r2: Vec<f32> = (0..1000)
            .map(|i| a1.sample64(DVec2::new(1e9 + i as f64 * 0.01, 3e8 + 0.3)))
            .collect();
        let r3: Vec<f32> = (0..1000)
            .map(|i| b1.sample64(DVec3::new(-1e9, 1e9 + i as f64 * 0.01, 0.3)))
            .collect();
        check_continuous_run(&r2, 0.1, "2D at 1e9");
        check_continuous_run(&r3, 0.1, "3D at 1e9");
        // Non-finite input.
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(a1.sample64(DVec2::new(0.3, v)), 0.0);
            assert_eq!(a1.sample(Vec2::new(v as f32, 0.3)), 0.0);
            let g = b1.sample_grad64(DVec3::new(v, 0.3, 0.4));
            assert_eq!((g.value, g.grad), (0.0, Vec3::ZERO));
            assert_eq!(b1.sample_grad(Vec3::new(0.1, 0.3, v as f32)).value, 0.0);
        }
        // Determinism, also through reseed.
        assert_eq!(g1, grid2(&mk2(9).reseed(Seed(1)), 256, 0.71));
        assert_eq!(grid3(&b2, 32, 0.3), grid3(&mk3(5).reseed(Seed(2)), 32, 0.3));
        assert!(a1.has_analytic_gradient() && b1.has_analytic_gradient());
        (m2, m3)
    }

    /// Analytic gradient vs a central difference (f64 path) at `p`, in 2D
    /// and 3D, plus value/gradient consistency between entry points. The
    /// caller picks `p` with [`stencil_inside`].
    pub fn gradient_matches(f2: &impl Field<DVec2>, f3: &impl Field<DVec3>, p: DVec3) {
        let g = f3.sample_grad64(p);
        assert_eq!(g.value, f3.sample64(p));
        for (a, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
            check_derivative(
                |s| {
                    let g = f3.sample_grad64(p + e * s);
                    (g.value, g.grad[a])
                },
                "3D",
            );
        }
        let p2 = p.truncate();
        let g = f2.sample_grad64(p2);
        assert_eq!(g.value, f2.sample64(p2));
        for (a, e) in [DVec2::X, DVec2::Y].into_iter().enumerate() {
            check_derivative(
                |s| {
                    let g = f2.sample_grad64(p2 + e * s);
                    (g.value, g.grad[a])
                },
                "2D",
            );
        }
        let g32 = f3.sample_grad(p.as_vec3());
        assert!((g32.value - f3.sample64(p.as_vec3().as_dvec3())).abs() < 2e-4);
    }

    /// Periodic variants: bit-identical value and gradient one period away,
    /// on a dyadic (lattice-aligned) grid. `shift2`/`shift3` are the periods
    /// in field units.
    pub fn tiles(
        f2: &impl Field<DVec2>,
        shift2: [f64; 2],
        f3: &impl Field<DVec3>,
        shift3: [f64; 3],
    ) {
        for i in 0..200 {
            let p = DVec2::new((i % 37) as f64 / 16.0 - 1.0, (i * 5 % 64) as f64 / 32.0);
            for (a, s) in shift2.iter().enumerate() {
                let mut q = p;
                q[a] += s;
                assert_eq!(f2.sample_grad64(p), f2.sample_grad64(q));
                assert_eq!(f2.sample(p.as_vec2()), f2.sample(q.as_vec2()));
            }
            let p3 = DVec3::new(p.x, p.y, (i * 3 % 64) as f64 / 32.0 - 0.5);
            for (a, s) in shift3.iter().enumerate() {
                let mut q = p3;
                q[a] += s;
                assert_eq!(f3.sample_grad64(p3), f3.sample_grad64(q));
                assert_eq!(f3.sample_grad(p3.as_vec3()), f3.sample_grad(q.as_vec3()));
            }
        }
    }

    /// Grid search plus coordinate-wise refinement of `f` over the unit cell
    /// (the maximum of a bound function `sum_n W_n(q) best_n(q)`).
    pub fn maximise<const D: usize>(f: impl Fn([f64; D]) -> f64, n: usize) -> (f64, [f64; D]) {
        let mut best = (f64::MIN, [0.0; D]);
        for k in 0..(n + 1).pow(D as u32) {
            let mut r = k;
            let p: [f64; D] = std::array::from_fn(|_| {
                let i = r % (n + 1);
                r /= n + 1;
                i as f64 / n as f64
            });
            let v = f(p);
            if v > best.0 {
                best = (v, p);
            }
        }
        let mut h = 1.0 / n as f64;
        while h > 1e-9 {
            let mut improved = false;
            for a in 0..D {
                for s in [h, -h] {
                    let mut q = best.1;
                    q[a] = (q[a] + s).clamp(0.0, 1.0);
                    let v = f(q);
                    if v > best.0 {
                        best = (v, q);
                        improved = true;
                    }
                }
            }
            if !improved {
                h *= 0.5;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::gradient_tests::*;
    use super::*;
    use crate::field::Field;
    use crate::hash::hash_cell;
    use crate::kernel::gradient::{
        gradient_core, lecture_node, lecture_term_bound as gradient_term_bound, lecture_weight,
        lecture_weights,
    };
    use crate::noise::testutil::stencil_inside;
    use crate::param::RangeError;
    use glam::{DVec2, DVec3, Vec2, Vec3};
    use proptest::prelude::*;

    fn mk<const D: usize>(seed: u64, amp: f32, freq: f64) -> Perlin<D> {
        Perlin::new(PerlinParams {
            seed: Seed(seed),
            frequency: freq,
            value_amplitude: amp,
            ..Default::default()
        })
        .unwrap()
    }

    #[test]
    fn classic_noise_is_exactly_zero_at_every_node() {
        let (a, b) = (mk::<2>(3, 0.0, 1.0), mk::<3>(3, 0.0, 1.0));
        for i in -30..30 {
            for j in -30..30 {
                assert_eq!(a.sample(Vec2::new(i as f32, j as f32)), 0.0);
                assert_eq!(a.sample64(DVec2::new(i as f64 + 1e9, j as f64)), 0.0);
                assert_eq!(b.sample(Vec3::new(i as f32, j as f32, (i - j) as f32)), 0.0);
                assert_eq!(b.sample64(DVec3::new(i as f64, -1e9, j as f64)), 0.0);
            }
        }
    }

    #[test]
    fn node_values_remove_the_lattice_zeros() {
        let (a, b) = (mk::<2>(3, 0.5, 1.0), mk::<3>(3, 0.5, 1.0));
        let (mut nz, mut n) = (0, 0);
        for i in -20..20 {
            for j in -20..20 {
                let v = a.sample(Vec2::new(i as f32, j as f32));
                let w = b.sample(Vec3::new(i as f32, j as f32, 7.0));
                nz += usize::from(v != 0.0) + usize::from(w != 0.0);
                n += 2;
                // At a node only d survives: |Noise| <= C * a.
                assert!(v.abs() <= 0.5 * a.normalisation() + 1e-6);
            }
        }
        assert_eq!(nz, n);
        // The node value is the corner's d: read it back through the core.
        let h = hash_cell(a.kernel().seed, [4, -2]);
        let (_, d) = lecture_node::<2>(h, 0.5);
        assert_eq!(a.sample(Vec2::new(4.0, -2.0)), d * a.normalisation());
    }

    #[test]
    fn gradients_are_unit_and_isotropic() {
        let mut sum = [0.0f64; 3];
        let mut quad = [0i32; 8];
        for h in 0..20_000u32 {
            let (g, d) = lecture_node::<3>(crate::hash::lowbias32(h), 1.0);
            let len = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
            assert!((len - 1.0).abs() < 1e-6);
            assert!((-1.0..=1.0).contains(&d));
            for a in 0..3 {
                sum[a] += g[a] as f64;
            }
            let o =
                usize::from(g[0] > 0.0) + 2 * usize::from(g[1] > 0.0) + 4 * usize::from(g[2] > 0.0);
            quad[o] += 1;
        }
        assert!(sum.iter().all(|s| s.abs() / 20_000.0 < 0.02), "{sum:?}");
        assert!(quad.iter().all(|&q| (2250..2750).contains(&q)), "{quad:?}");
    }

    #[test]
    fn common_properties_hold() {
        for amp in [0.0, 0.5] {
            let (m2, m3) = common_properties(|s| mk::<2>(s, amp, 1.0), |s| mk::<3>(s, amp, 1.0));
            assert!(m2 > 0.5 && m3 > 0.4, "amp {amp}: observed max {m2} {m3}");
        }
    }

    /// The documented constant `sqrt(D)/2` is the maximum of the bound
    /// function, and extreme gradient configurations reach it exactly.
    #[test]
    fn normalisation_is_tight() {
        let bound = |p: &[f64]| -> f64 {
            let d = p.len();
            (0..1usize << d)
                .map(|c| {
                    let mut w = 1.0;
                    let mut r2 = 0.0;
                    for (a, &x) in p.iter().enumerate() {
                        let t = x - ((c >> a) & 1) as f64;
                        w *= lecture_weight(t as f32).0 as f64;
                        r2 += t * t;
                    }
                    w * r2.sqrt()
                })
                .sum()
        };
        let (m2, at2) = maximise::<2>(|p| bound(&p), 40);
        let (m3, at3) = maximise::<3>(|p| bound(&p), 16);
        assert!(
            (m2 - gradient_term_bound(2) as f64).abs() < 1e-6,
            "{m2} at {at2:?}"
        );
        assert!(
            (m3 - gradient_term_bound(3) as f64).abs() < 1e-6,
            "{m3} at {at3:?}"
        );
        // Gradients along q - n and d = 1 at the centre give exactly +1.
        for amp in [0.0f32, 0.5, 3.0] {
            let norm = 1.0 / (amp + gradient_term_bound(3));
            let (v, g) = gradient_core([0.5f32; 3], lecture_weights, |o: [i32; 3]| {
                let dir = o.map(|c| (0.5 - c as f32) / gradient_term_bound(3));
                (dir, amp)
            });
            assert!((v * norm - 1.0).abs() < 1e-6, "amp {amp}: {}", v * norm);
            assert!(
                g.iter().all(|x| x.abs() < 1e-6),
                "a maximum has zero gradient"
            );
        }
        // 2D classic noise gets within 10% of the bound on a random field:
        // search the cell centres (where the maximum sits) of 256x1024 cells.
        let a = mk::<2>(1, 0.0, 1.0);
        let mut max = 0.0f32;
        for j in 0..1024 {
            for i in 0..256 {
                let v = a.sample(Vec2::new(i as f32 + 0.5, j as f32 + 0.5));
                max = max.max(v.abs());
            }
        }
        assert!((0.9..=1.0).contains(&max), "2D max {max}");
    }

    #[test]
    fn periodic_variants_tile() {
        let a = Perlin2::new(PerlinParams {
            seed: Seed(4),
            frequency: 2.0,
            period: Period([4, 2]),
            value_amplitude: 0.5,
        })
        .unwrap();
        let b = Perlin3::new(PerlinParams {
            seed: Seed(4),
            frequency: 4.0,
            period: Period([3, 5, 8]),
            value_amplitude: 0.0,
        })
        .unwrap();
        tiles(&a, [2.0, 1.0], &b, [0.75, 1.25, 2.0]);
    }

    #[test]
    fn invalid_params_are_rejected() {
        for a in [-0.1f32, f32::NAN, f32::INFINITY, 2e6] {
            let e = Perlin2::new(PerlinParams {
                value_amplitude: a,
                ..Default::default()
            })
            .unwrap_err();
            assert!(matches!(
                e,
                NoiseError::Range(RangeError {
                    name: "value_amplitude",
                    ..
                })
            ));
        }
        assert!(Perlin3::new(PerlinParams {
            frequency: 0.0,
            ..Default::default()
        })
        .is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn analytic_gradient_matches_finite_differences(
            seed in 0u64..1000, amp in 0.0f32..2.0,
            x in -50.0f64..50.0, y in -50.0f64..50.0, z in -50.0f64..50.0,
        ) {
            prop_assume!(stencil_inside(&[x, y, z], 1.7, false));
            let (a, b) = (mk::<2>(seed, amp, 1.7), mk::<3>(seed, amp, 1.7));
            gradient_matches(&a, &b, DVec3::new(x, y, z));
        }

        #[test]
        fn batch_equals_pointwise(seed in 0u64..1000, ox in -9.0f64..9.0, step in 0.01f64..0.4) {
            let (a, b) = (mk::<2>(seed, 0.3, 2.0), mk::<3>(seed, 0.3, 2.0));
            let mut out = vec![0.0; 20];
            a.fill_grid(DVec2::new(ox, -ox), DVec2::new(step, 0.0), DVec2::new(0.0, step), 5, &mut out);
            for (i, v) in out.iter().enumerate() {
                let p = DVec2::new(ox + (i % 5) as f64 * step, -ox + (i / 5) as f64 * step);
                prop_assert_eq!(*v, a.sample64(p));
            }
            b.fill_grid(DVec3::splat(ox), DVec3::X * step, DVec3::Z * step, 5, &mut out);
            for (i, v) in out.iter().enumerate() {
                let p = DVec3::splat(ox) + DVec3::new((i % 5) as f64 * step, 0.0, (i / 5) as f64 * step);
                prop_assert_eq!(*v, b.sample64(p));
            }
        }
    }
}
