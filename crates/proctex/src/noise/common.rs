//! Glue shared by the lattice noises (white, value, Perlin, improved Perlin):
//! the D-dimensional cell hash, cell wrapping for periodic variants,
//! parameter validation, the `Field2`/`Field3` entry points, and the test
//! helpers every noise runs.
//!
//! # Entry points (the same for every lattice noise)
//! `sample(p)` scales `p` by the frequency in f32, `sample64(p)` in f64; the
//! scaled point `q` is split into a wrapping `i32` cell and an f32 fraction
//! ([`crate::lattice`]) and the noise kernel works on `(cell, frac)` only. If
//! any component of `q` is NaN or infinite the result is exactly `0` with a
//! zero gradient. Gradients are analytic, in field units (chain rule: the
//! lattice gradient times the frequency).

use crate::hash::{lowbias32, PX, PY, PZ};
use crate::lattice::Period;

/// An invalid noise parameter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NoiseError {
    /// A numeric parameter is outside its allowed range.
    #[error("noise parameter `{name}` = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// The parameter's field name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
}

/// Smallest and largest accepted frequency: the range of positive normal f32
/// values, so the f32 entry point's scale is neither 0 nor infinite.
pub(crate) const FREQ_RANGE: (f64, f64) = (f32::MIN_POSITIVE as f64, f32::MAX as f64);

/// Checks a frequency (domain scale, lattice cells per field unit).
pub(crate) fn check_frequency(frequency: f64) -> Result<(), NoiseError> {
    if (FREQ_RANGE.0..=FREQ_RANGE.1).contains(&frequency) {
        Ok(())
    } else {
        Err(NoiseError::OutOfRange {
            name: "frequency",
            value: frequency,
            allowed: "finite, 1.2e-38 <= frequency <= 3.4e38",
        })
    }
}

/// Hash of a D-dimensional cell: `lowbias32(seed ^ x*PX ^ y*PY ^ z*PZ)`,
/// identical to [`crate::hash::hash2`] / [`crate::hash::hash3`].
#[inline(always)]
pub(crate) fn hash_cell<const D: usize>(seed: u32, c: [i32; D]) -> u32 {
    const P: [u32; 3] = [PX, PY, PZ];
    let mut h = seed;
    for i in 0..D {
        h ^= (c[i] as u32).wrapping_mul(P[i]);
    }
    lowbias32(h)
}

/// The node `cell + offset` (wrapping), reduced by the period on each
/// periodic axis.
#[inline(always)]
pub(crate) fn node<const D: usize>(period: &Period<D>, cell: [i32; D], off: [i32; D]) -> [i32; D] {
    std::array::from_fn(|i| period.wrap(i, cell[i].wrapping_add(off[i])))
}

/// Implements `Field2` for `$t<2>` and `Field3` for `$t<3>` from the inherent
/// methods `eval_grad(&self, [i32; D], [f32; D]) -> (f32, [f32; D])` (value
/// and gradient in lattice units) and the fields `freq: f64`, `freq32: f32`.
/// `lattice_field!($t, rows)` also routes the batch methods (`fill_row`,
/// `fill_row_grad`, `fill_row_grad_affine`, `fill_row_affine`,
/// `fill_row_scaled`, `fill_row_affine_pre`) through the SIMD row kernels of
/// `crate::simd::glue`.
macro_rules! lattice_field {
    ($t:ident) => {
        $crate::noise::common::lattice_field!(
            @one $t, 2, Field2, Vec2, DVec2, Cell2, Grad2
        );
        $crate::noise::common::lattice_field!(
            @one $t, 3, Field3, Vec3, DVec3, Cell3, Grad3
        );
    };
    ($t:ident, rows) => {
        $crate::noise::common::lattice_field!(
            @one $t, 2, Field2, Vec2, DVec2, Cell2, Grad2, {
                fn fill_row(&self, origin: ::glam::DVec2, dx: f64, out: &mut [f32]) {
                    $crate::simd::glue::fill_row2(self, origin, dx, out)
                }
                fn fill_row_grad(
                    &self,
                    origin: ::glam::DVec2,
                    dx: f64,
                    out: &mut [$crate::field::Grad2],
                ) {
                    $crate::simd::glue::fill_row_grad2(self, origin, dx, out)
                }
                fn fill_row_grad_affine(
                    &self,
                    origin: ::glam::DVec2,
                    dx: f64,
                    scale: f64,
                    offset: ::glam::DVec2,
                    out: &mut [$crate::field::Grad2],
                ) {
                    $crate::simd::glue::fill_row_grad_affine2(self, origin, dx, scale, offset, out)
                }
                fn fill_row_affine(
                    &self,
                    origin: ::glam::DVec2,
                    dx: f64,
                    scale: f64,
                    offset: ::glam::DVec2,
                    out: &mut [f32],
                ) {
                    $crate::simd::glue::fill_row_affine2(self, origin, dx, scale, offset, out)
                }
                fn fill_row_scaled(
                    &self,
                    origin: ::glam::DVec2,
                    dx: f64,
                    scale: f64,
                    out: &mut [f32],
                ) {
                    $crate::simd::glue::fill_row_scaled2(self, origin, dx, scale, out)
                }
                fn fill_row_affine_pre(
                    &self,
                    origin: ::glam::DVec2,
                    dx: f64,
                    pre: f64,
                    scale: f64,
                    offset: ::glam::DVec2,
                    out: &mut [f32],
                ) {
                    $crate::simd::glue::fill_row_affine_pre2(
                        self, origin, dx, pre, scale, offset, out,
                    )
                }
            }
        );
        $crate::noise::common::lattice_field!(
            @one $t, 3, Field3, Vec3, DVec3, Cell3, Grad3, {
                fn fill_row(&self, origin: ::glam::DVec3, step: ::glam::DVec3, out: &mut [f32]) {
                    $crate::simd::glue::fill_row3(self, origin, step, out)
                }
                fn fill_row_grad(
                    &self,
                    origin: ::glam::DVec3,
                    step: ::glam::DVec3,
                    out: &mut [$crate::field::Grad3],
                ) {
                    $crate::simd::glue::fill_row_grad3(self, origin, step, out)
                }
                fn fill_row_grad_affine(
                    &self,
                    origin: ::glam::DVec3,
                    step: ::glam::DVec3,
                    scale: f64,
                    offset: ::glam::DVec3,
                    out: &mut [$crate::field::Grad3],
                ) {
                    $crate::simd::glue::fill_row_grad_affine3(self, origin, step, scale, offset, out)
                }
                fn fill_row_affine(
                    &self,
                    origin: ::glam::DVec3,
                    step: ::glam::DVec3,
                    scale: f64,
                    offset: ::glam::DVec3,
                    out: &mut [f32],
                ) {
                    $crate::simd::glue::fill_row_affine3(self, origin, step, scale, offset, out)
                }
                fn fill_row_scaled(
                    &self,
                    origin: ::glam::DVec3,
                    step: ::glam::DVec3,
                    scale: f64,
                    out: &mut [f32],
                ) {
                    $crate::simd::glue::fill_row_scaled3(self, origin, step, scale, out)
                }
                fn fill_row_affine_pre(
                    &self,
                    origin: ::glam::DVec3,
                    step: ::glam::DVec3,
                    pre: f64,
                    scale: f64,
                    offset: ::glam::DVec3,
                    out: &mut [f32],
                ) {
                    $crate::simd::glue::fill_row_affine_pre3(
                        self, origin, step, pre, scale, offset, out,
                    )
                }
            }
        );
    };
    (@one $t:ident, $d:literal, $field:ident, $v:ident, $dv:ident, $cell:ident, $grad:ident) => {
        $crate::noise::common::lattice_field!(@one $t, $d, $field, $v, $dv, $cell, $grad, {});
    };
    (@one $t:ident, $d:literal, $field:ident, $v:ident, $dv:ident, $cell:ident, $grad:ident,
     { $($extra:item)* }) => {
        impl $crate::field::$field for $t<$d> {
            $($extra)*

            #[inline]
            fn sample(&self, p: ::glam::$v) -> f32 {
                let q = p * self.freq32;
                if !q.is_finite() {
                    return 0.0;
                }
                let c = $crate::lattice::$cell::from_f32(q);
                self.eval_grad(c.cell.to_array(), c.frac.to_array()).0
            }

            #[inline]
            fn sample64(&self, p: ::glam::$dv) -> f32 {
                let q = p * self.freq;
                if !q.is_finite() {
                    return 0.0;
                }
                let c = $crate::lattice::$cell::from_f64(q);
                self.eval_grad(c.cell.to_array(), c.frac.to_array()).0
            }

            #[inline]
            fn sample_grad(&self, p: ::glam::$v) -> $crate::field::$grad {
                let q = p * self.freq32;
                if !q.is_finite() {
                    return $crate::field::$grad::default();
                }
                let c = $crate::lattice::$cell::from_f32(q);
                let (v, g) = self.eval_grad(c.cell.to_array(), c.frac.to_array());
                $crate::field::$grad::new(v, ::glam::$v::from_array(g) * self.freq32)
            }

            #[inline]
            fn sample_grad64(&self, p: ::glam::$dv) -> $crate::field::$grad {
                let q = p * self.freq;
                if !q.is_finite() {
                    return $crate::field::$grad::default();
                }
                let c = $crate::lattice::$cell::from_f64(q);
                let (v, g) = self.eval_grad(c.cell.to_array(), c.frac.to_array());
                $crate::field::$grad::new(v, ::glam::$v::from_array(g) * self.freq32)
            }

            fn has_analytic_gradient(&self) -> bool {
                true
            }
        }
    };
}
pub(crate) use lattice_field;

/// Test helpers shared by the noises' unit tests.
#[cfg(test)]
pub(crate) mod testutil {
    use crate::field::{Field2, Field3};
    use glam::{DVec2, DVec3};

    /// Pearson correlation of two equally long samples.
    pub fn pearson(a: &[f32], b: &[f32]) -> f64 {
        let n = a.len() as f64;
        let ma = a.iter().map(|&x| x as f64).sum::<f64>() / n;
        let mb = b.iter().map(|&x| x as f64).sum::<f64>() / n;
        let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
        for (&x, &y) in a.iter().zip(b) {
            let (x, y) = (x as f64 - ma, y as f64 - mb);
            sab += x * y;
            saa += x * x;
            sbb += y * y;
        }
        sab / (saa * sbb).sqrt()
    }

    /// `n x n` samples of a 2D field on a grid with spacing `step`.
    pub fn grid2(f: &impl Field2, n: usize, step: f64) -> Vec<f32> {
        let mut out = vec![0.0; n * n];
        f.fill_grid(DVec2::splat(0.123), DVec2::splat(step), n, &mut out);
        out
    }

    /// `n x n` samples of a 3D field on an oblique plane (all axes vary).
    pub fn grid3(f: &impl Field3, n: usize, step: f64) -> Vec<f32> {
        let mut out = vec![0.0; n * n];
        f.fill_grid(
            DVec3::new(0.123, 0.456, 0.789),
            DVec3::new(step, 0.0, 0.37 * step),
            DVec3::new(0.0, step, 0.61 * step),
            n,
            &mut out,
        );
        out
    }

    /// Max |v| of a sample, asserting every value lies in `[-bound, bound]`.
    pub fn check_range(vals: &[f32], bound: f32, what: &str) -> f32 {
        let mut max = 0.0f32;
        for &v in vals {
            assert!(
                v.is_finite() && v.abs() <= bound,
                "{what}: {v} outside ±{bound}"
            );
            max = max.max(v.abs());
        }
        max
    }

    /// Values along x at `x0 + k * 0.01` (f64 path) vary continuously: no NaN,
    /// steps no larger than `max_step`, and at most 5% of steps exactly flat.
    pub fn check_continuous_run(vals: &[f32], max_step: f32, what: &str) {
        let mut flat = 0;
        for w in vals.windows(2) {
            assert!(w[0].is_finite() && w[1].is_finite(), "{what}: NaN");
            let d = (w[1] - w[0]).abs();
            assert!(d <= max_step, "{what}: jump {d}");
            flat += usize::from(d == 0.0);
        }
        assert!(
            flat * 20 < vals.len(),
            "{what}: {flat} flat steps of {}",
            vals.len()
        );
    }

    /// Step of [`check_derivative`], in field units.
    pub const FD_H: f64 = 1e-2;

    /// True when the whole stencil `p ± 2 FD_H` (every axis) stays inside one
    /// lattice cell of `q = p * freq`, at least `1e-3` from its faces (and
    /// from the midpoint when `avoid_mid`, for the nearest kernel): there
    /// every noise is a polynomial, so the finite difference is exact to
    /// O(h^4). Across faces C1 noises have second-derivative kinks.
    pub fn stencil_inside(p: &[f64], freq: f64, avoid_mid: bool) -> bool {
        let m = 2.0 * FD_H * freq + 1e-3;
        p.iter().all(|&x| {
            let f = x * freq - (x * freq).floor();
            f > m && f < 1.0 - m && (!avoid_mid || (f - 0.5).abs() > m)
        })
    }

    /// Asserts the analytic directional derivative `g(0)` of `f(s)` along a
    /// line matches the fourth-order central difference
    /// `(8 (f(h) - f(-h)) - (f(2h) - f(-2h))) / 12h` (`h = FD_H`; use
    /// [`stencil_inside`] to pick points). Its truncation error is O(h^4) and
    /// the f32 rounding of the values contributes about `1.5e-6 / h`.
    pub fn check_derivative(f: impl Fn(f64) -> (f32, f32), what: &str) {
        let h = FD_H;
        let v = |s: f64| f(s).0 as f64;
        let fd = (8.0 * (v(h) - v(-h)) - (v(2.0 * h) - v(-2.0 * h))) / (12.0 * h);
        let g0 = f(0.0).1;
        assert!(
            (g0 as f64 - fd).abs() <= 5e-4 * (1.0 + g0.abs() as f64),
            "{what}: analytic {g0} vs fd {fd}"
        );
    }
}

#[cfg(test)]
mod golden {
    use crate::field::{Field2, Field3};
    use crate::interp::Interp;
    use crate::noise::{improved::*, perlin::*, value::*, white::*};
    use crate::seed::Seed;
    use glam::{DVec2, DVec3};

    /// Bits of each noise at three points (value, then gradient components),
    /// seed 7, frequency 1.5, default parameters otherwise.
    fn all() -> Vec<(String, Vec<u32>)> {
        let pts2 = [
            DVec2::new(0.3, 0.7),
            DVec2::new(-12.25, 3.1),
            DVec2::new(1e6 + 0.4, -7.9),
        ];
        let pts3 = [
            DVec3::new(0.3, 0.7, 0.2),
            DVec3::new(-12.25, 3.1, 5.5),
            DVec3::new(1e6 + 0.4, -7.9, 2.2),
        ];
        let mut out = Vec::new();
        let mut push2 = |name: String, f: &dyn Field2| {
            let mut v = Vec::new();
            for p in pts2 {
                let g = f.sample_grad64(p);
                v.extend([g.value.to_bits(), g.grad.x.to_bits(), g.grad.y.to_bits()]);
            }
            out.push((name, v));
        };
        let s = Seed(7);
        let f = 1.5;
        push2(
            "white2".into(),
            &WhiteNoise2::new(WhiteParams {
                seed: s,
                frequency: f,
                ..Default::default()
            })
            .unwrap(),
        );
        push2(
            "table2".into(),
            &TableWhiteNoise2::new(WhiteParams {
                seed: s,
                frequency: f,
                ..Default::default()
            })
            .unwrap(),
        );
        for k in Interp::ALL {
            push2(
                format!("value2 {}", k.name()),
                &ValueNoise2::new(ValueParams {
                    seed: s,
                    frequency: f,
                    interp: k,
                    ..Default::default()
                })
                .unwrap(),
            );
        }
        push2(
            "perlin2".into(),
            &Perlin2::new(PerlinParams {
                seed: s,
                frequency: f,
                value_amplitude: 0.5,
                ..Default::default()
            })
            .unwrap(),
        );
        push2(
            "improved2".into(),
            &ImprovedPerlin2::new(ImprovedParams {
                seed: s,
                frequency: f,
                ..Default::default()
            })
            .unwrap(),
        );
        let mut push3 = |name: String, f: &dyn Field3| {
            let mut v = Vec::new();
            for p in pts3 {
                let g = f.sample_grad64(p);
                v.extend([
                    g.value.to_bits(),
                    g.grad.x.to_bits(),
                    g.grad.y.to_bits(),
                    g.grad.z.to_bits(),
                ]);
            }
            out.push((name, v));
        };
        push3(
            "white3".into(),
            &WhiteNoise3::new(WhiteParams {
                seed: s,
                frequency: f,
                ..Default::default()
            })
            .unwrap(),
        );
        push3(
            "table3".into(),
            &TableWhiteNoise3::new(WhiteParams {
                seed: s,
                frequency: f,
                ..Default::default()
            })
            .unwrap(),
        );
        for k in Interp::ALL {
            push3(
                format!("value3 {}", k.name()),
                &ValueNoise3::new(ValueParams {
                    seed: s,
                    frequency: f,
                    interp: k,
                    ..Default::default()
                })
                .unwrap(),
            );
        }
        push3(
            "perlin3".into(),
            &Perlin3::new(PerlinParams {
                seed: s,
                frequency: f,
                value_amplitude: 0.5,
                ..Default::default()
            })
            .unwrap(),
        );
        push3(
            "improved3".into(),
            &ImprovedPerlin3::new(ImprovedParams {
                seed: s,
                frequency: f,
                ..Default::default()
            })
            .unwrap(),
        );
        out
    }

    /// FNV-1a hashes of the bits above. They pin every kernel bit for bit
    /// (the reference a SIMD port must reproduce). Regenerating them is a
    /// deliberate act: run with `PROCTEX_PRINT_NOISE_GOLDEN=1 -- --nocapture`
    /// and paste the printed table.
    const EXPECTED: [(&str, u64); 20] = [
        ("white2", 0x0ca50c7208e70bd0),
        ("table2", 0xb2c9abdc92900d85),
        ("value2 nearest", 0x3b9dafa03136d963),
        ("value2 linear", 0x388c1f6eb2f4a821),
        ("value2 smoothstep", 0x488ddb4f610c1d72),
        ("value2 quintic", 0x933f3de4b9b3dbcf),
        ("value2 catmull-rom", 0x310483df20cbaa54),
        ("value2 bspline", 0x748685b400c28f56),
        ("perlin2", 0x923993846f9930f3),
        ("improved2", 0x016008a415bd5f09),
        ("white3", 0x79fd673743d529c0),
        ("table3", 0x7d06fdd02259f088),
        ("value3 nearest", 0xf8096cc963c9169c),
        ("value3 linear", 0x22d85ab7fbea04ac),
        ("value3 smoothstep", 0x836daf9bd02d9438),
        ("value3 quintic", 0x8d170021861d1ee7),
        ("value3 catmull-rom", 0xb0d6d3835aa1232a),
        ("value3 bspline", 0xcbe42441fc3b9c70),
        ("perlin3", 0x3fa8bb9a00abe4bb),
        ("improved3", 0x7d026fb8f067f317),
    ];

    #[test]
    fn kernels_are_pinned_bit_for_bit() {
        let got: Vec<(String, u64)> = all()
            .into_iter()
            .map(|(n, v)| {
                let h = v.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
                    (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
                });
                (n, h)
            })
            .collect();
        if std::env::var_os("PROCTEX_PRINT_NOISE_GOLDEN").is_some() {
            for (n, h) in &got {
                println!("(\"{n}\", 0x{h:016x}),");
            }
        }
        assert_eq!(got.len(), EXPECTED.len());
        for ((n, h), (en, eh)) in got.iter().zip(EXPECTED) {
            assert_eq!((n.as_str(), *h), (en, eh), "noise {n} changed");
        }
    }
}
