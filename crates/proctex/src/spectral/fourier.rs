//! Fourier (spectral) synthesis (lecture 8.2: "exact control of the frequency
//! characteristic").
//!
//! A random field with a prescribed power spectrum is built directly in the
//! frequency domain: every frequency `k` of an `n x n` grid gets the
//! amplitude `sqrt(P(|f|))` of the chosen [`SpectrumShape`] and a random
//! phase, `X(-k)` is set to the complex conjugate of `X(k)` so the result is
//! real, and one inverse FFT (rustfft) gives the table. The table is a
//! *precomputed* texture: it tiles by construction (period
//! [`FourierParams::period`] field units) and is sampled by bilinear or cubic
//! B-spline interpolation.
//!
//! Phases come from `hash(kx, ky, seed)` of the *signed* frequency, so a
//! bigger grid with the same seed and period is the same texture with more
//! detail: the shared low frequencies keep their phases.
//!
//! # Conventions
//! - Frequencies are in cycles per field unit: bin `k` is `|k| / period`.
//! - `P` is the 2D power spectral density; the radially averaged profile of
//!   [`SpectrumShape::PowerLaw`] therefore has log-log slope `-beta`. A 1D
//!   cross-section of a 2D field with slope `-beta` has slope `-(beta - 1)`:
//!   `beta = 2` gives `1/f` profiles; `beta = 3` gives Brownian (`1/f^2`)
//!   profiles, the classic fractal-terrain setting (fBm with `H = 0.5`).
//! - The DC bin and the Nyquist row and column are zero.
//! - The table is normalised to mean 0 and standard deviation 1/3 (like the
//!   sparse convolution noises); its exact extremes are
//!   [`FourierTexture2::min_max`].
//!
//! # Memory
//! Synthesis needs `12 n^2` bytes (an `f32` complex grid plus the `f32`
//! table; the table alone stays). The limit is [`MAX_SYNTHESIS_BYTES`]
//! (1 GiB, so `n <= 9459`); larger grids are refused with
//! [`SpectralError::TooLarge`]. (3D grids are not offered: a 512^3 grid would
//! need 1.5 GiB.)

use crate::field::{Field, Reseed, ValueGrad2};
use crate::hash::{hash2, to_unit};
use crate::param::Range;
use crate::seed::Seed;
use crate::spectral::analysis::fft2;
use crate::spectral::error::SpectralError;
use glam::{DVec2, Vec2};
use rustfft::num_complex::Complex;
use std::sync::Arc;

/// Memory limit of one synthesis, in bytes (1 GiB).
pub const MAX_SYNTHESIS_BYTES: u64 = 1 << 30;

/// Smallest grid side.
pub const MIN_GRID: usize = 4;

/// The power spectrum to synthesise, as a function of `f = |frequency|` in
/// cycles per field unit.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SpectrumShape {
    /// `P(f) = f^-beta` for `f > 0`. `beta` in `[0, 6]`: 0 is white, 2 has
    /// `1/f` profiles, 3 Brownian profiles.
    PowerLaw {
        /// Spectral exponent, `[0, 6]`.
        beta: f32,
    },
    /// Band-pass: `P = 1` for `f_lo <= f <= f_hi`, 0 elsewhere.
    /// `0 <= f_lo < f_hi`, both finite.
    Annulus {
        /// Lower edge, cycles per unit.
        f_lo: f32,
        /// Upper edge, cycles per unit.
        f_hi: f32,
    },
    /// A Gaussian bump `P(f) = exp(-(f - f0)^2 / (2 sigma^2))` (a ring of
    /// radius `f0` in the plane). `f0 >= 0`, `sigma > 0`, both finite.
    Gaussian {
        /// Centre frequency, cycles per unit.
        f0: f32,
        /// Standard deviation, cycles per unit.
        sigma: f32,
    },
}

impl SpectrumShape {
    /// `P(f)`.
    #[must_use]
    pub fn power(&self, f: f64) -> f64 {
        match *self {
            SpectrumShape::PowerLaw { beta } => {
                if f > 0.0 {
                    f.powf(-beta as f64)
                } else {
                    0.0
                }
            }
            SpectrumShape::Annulus { f_lo, f_hi } => {
                if f >= f_lo as f64 && f <= f_hi as f64 {
                    1.0
                } else {
                    0.0
                }
            }
            SpectrumShape::Gaussian { f0, sigma } => {
                let d = (f - f0 as f64) / sigma as f64;
                (-0.5 * d * d).exp()
            }
        }
    }

    /// The range of the power-law exponent `beta`.
    pub const BETA: Range = Range::closed(0.0, 6.0);
    /// The range of the band edges and centres, cycles per unit.
    pub const FREQUENCY: Range = Range::closed(0.0, 1e9);
    /// The range of the Gaussian's width, cycles per unit.
    pub const SIGMA: Range = Range::open_closed(0.0, 1e9);

    fn validate(&self) -> Result<(), SpectralError> {
        match *self {
            SpectrumShape::PowerLaw { beta } => Ok(Self::BETA.check("beta", beta as f64)?),
            SpectrumShape::Annulus { f_lo, f_hi } => {
                Self::FREQUENCY.check("f_lo", f_lo as f64)?;
                // (f_lo, 1e9]
                Ok(Range::open_closed(f_lo as f64, Self::FREQUENCY.max)
                    .check("f_hi", f_hi as f64)?)
            }
            SpectrumShape::Gaussian { f0, sigma } => {
                Self::FREQUENCY.check("f0", f0 as f64)?;
                Ok(Self::SIGMA.check("sigma", sigma as f64)?)
            }
        }
    }
}

/// How the table is interpolated between texel centres.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum TableFilter {
    /// Bilinear over 2x2 texels: C0, reproduces every texel value.
    #[default]
    Bilinear,
    /// Uniform cubic B-spline over 4x4 texels: C2, smoother but slightly
    /// low-passing (does not reproduce texel values).
    BSpline,
}

/// Parameters of a Fourier-synthesised table texture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FourierParams {
    /// Source of the random phases. Default `Seed(0)`.
    pub seed: Seed,
    /// Grid side `n` in texels, `[4, 9459]` (see [`MAX_SYNTHESIS_BYTES`]);
    /// default 256. Any size works; powers of two are fastest.
    pub size: usize,
    /// Field units covered by one tile, `(0, 1e9]`; default 1.
    pub period: f64,
    /// The power spectrum. Default `PowerLaw { beta: 2 }`.
    pub shape: SpectrumShape,
    /// Interpolation. Default bilinear.
    pub filter: TableFilter,
}

impl Default for FourierParams {
    fn default() -> Self {
        FourierParams {
            seed: Seed(0),
            size: 256,
            period: 1.0,
            shape: SpectrumShape::PowerLaw { beta: 2.0 },
            filter: TableFilter::Bilinear,
        }
    }
}

impl FourierParams {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`SpectralError::TooLarge`] for a grid over the memory limit;
    /// [`SpectralError::Range`] naming `size`, `period`, `beta`,
    /// `f_lo`, `f_hi`, `f0` or `sigma`.
    pub fn validate(&self) -> Result<(), SpectralError> {
        let bytes = (self.size as u64)
            .saturating_mul(self.size as u64)
            .saturating_mul(12);
        if bytes > MAX_SYNTHESIS_BYTES {
            return Err(SpectralError::TooLarge {
                param: "size",
                value: self.size as u64,
                bytes,
                limit: MAX_SYNTHESIS_BYTES,
                range: "[4, 9459]",
            });
        }
        Range::closed(MIN_GRID as f64, 9459.0).check("size", self.size as f64)?;
        Range::open_closed(0.0, 1e9).check("period", self.period)?;
        self.shape.validate()
    }
}

/// A tileable table texture with a prescribed power spectrum.
///
/// Output: mean 0, standard deviation 1/3 over the tile; values within
/// [`FourierTexture2::min_max`] (bilinear) or slightly inside it (B-spline).
/// The field repeats with period [`FourierParams::period`] on both axes.
/// NaN/infinite input gives 0.
///
/// ```
/// use proctex::spectral::fourier::{FourierParams, FourierTexture2};
/// use proctex::{Field, Seed};
/// let t = FourierTexture2::new(FourierParams { size: 64, seed: Seed(1), ..Default::default() })
///     .unwrap();
/// let (lo, hi) = t.min_max();
/// let v = t.sample(glam::Vec2::new(0.25, 0.75));
/// assert!(v >= lo && v <= hi);
/// // Exactly periodic on points whose shifted coordinates are exact in f32.
/// assert_eq!(v, t.sample(glam::Vec2::new(1.25, -0.25)));
/// ```
#[derive(Clone, Debug)]
pub struct FourierTexture2 {
    params: FourierParams,
    texels: Arc<[f32]>,
    min_max: (f32, f32),
}

impl FourierTexture2 {
    /// Synthesises the table.
    ///
    /// # Errors
    /// As [`FourierParams::validate`].
    pub fn new(params: FourierParams) -> Result<Self, SpectralError> {
        params.validate()?;
        let texels = synthesize(&params);
        let min_max = texels
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        Ok(FourierTexture2 {
            params,
            texels: texels.into(),
            min_max,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &FourierParams {
        &self.params
    }

    /// The table, row-major `size x size`; texel `(i, j)` sits at the field
    /// point `((i + 0.5), (j + 0.5)) * period / size`.
    #[must_use]
    pub fn texels(&self) -> &[f32] {
        &self.texels
    }

    /// Smallest and largest texel value.
    #[must_use]
    pub fn min_max(&self) -> (f32, f32) {
        self.min_max
    }

    #[inline]
    fn texel(&self, i: i64, j: i64) -> f32 {
        let n = self.params.size as i64;
        self.texels[(j.rem_euclid(n) * n + i.rem_euclid(n)) as usize]
    }

    /// Value and gradient (in value per field unit).
    fn eval(&self, p: DVec2) -> ValueGrad2 {
        if !p.is_finite() {
            return ValueGrad2::constant(0.0);
        }
        let n = self.params.size as f64;
        let scale = n / self.params.period;
        // Texel coordinates in [0, n), texel centres at integers.
        let u = (p.x / self.params.period).rem_euclid(1.0) * n - 0.5;
        let v = (p.y / self.params.period).rem_euclid(1.0) * n - 0.5;
        let (iu, iv) = (u.floor(), v.floor());
        let (tu, tv) = ((u - iu) as f32, (v - iv) as f32);
        let (iu, iv) = (iu as i64, iv as i64);
        match self.params.filter {
            TableFilter::Bilinear => {
                let a = self.texel(iu, iv);
                let b = self.texel(iu + 1, iv);
                let c = self.texel(iu, iv + 1);
                let d = self.texel(iu + 1, iv + 1);
                let top = a + tu * (b - a);
                let bot = c + tu * (d - c);
                let value = top + tv * (bot - top);
                let gx = (b - a) + tv * ((d - c) - (b - a));
                let gy = bot - top;
                ValueGrad2::new(value, Vec2::new(gx, gy) * scale as f32)
            }
            TableFilter::BSpline => {
                let (wu, du) = bspline_weights(tu);
                let (wv, dv) = bspline_weights(tv);
                let (mut value, mut gx, mut gy) = (0.0, 0.0, 0.0);
                for (j, (&wj, &dj)) in wv.iter().zip(&dv).enumerate() {
                    let (mut row, mut drow) = (0.0, 0.0);
                    for (i, (&wi, &di)) in wu.iter().zip(&du).enumerate() {
                        let t = self.texel(iu - 1 + i as i64, iv - 1 + j as i64);
                        row += wi * t;
                        drow += di * t;
                    }
                    value += wj * row;
                    gx += wj * drow;
                    gy += dj * row;
                }
                ValueGrad2::new(value, Vec2::new(gx, gy) * scale as f32)
            }
        }
    }
}

/// Uniform cubic B-spline weights of the 4 texels around `t` in `[0, 1)`
/// (nodes at `-1, 0, 1, 2`) and their derivatives.
fn bspline_weights(t: f32) -> ([f32; 4], [f32; 4]) {
    let s = 1.0 - t;
    let t2 = t * t;
    let t3 = t2 * t;
    (
        [
            s * s * s / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ],
        [
            -s * s / 2.0,
            (3.0 * t2 - 4.0 * t) / 2.0,
            (-3.0 * t2 + 2.0 * t + 1.0) / 2.0,
            t2 / 2.0,
        ],
    )
}

/// The random-phase table, normalised to standard deviation 1/3.
fn synthesize(params: &FourierParams) -> Vec<f32> {
    let n = params.size;
    let seed32 = params.seed.hash32();
    let signed = |k: usize| k as i64 - if k > n / 2 { n as i64 } else { 0 };
    let nyquist = |k: usize| n.is_multiple_of(2) && k == n / 2;
    let mut buf = vec![Complex::new(0.0f32, 0.0); n * n];
    for iy in 0..n {
        for ix in 0..n {
            if nyquist(ix) || nyquist(iy) {
                continue;
            }
            let (kx, ky) = (signed(ix), signed(iy));
            // One of each conjugate pair: the upper half plane plus the
            // positive x axis; its partner gets the conjugate.
            if !(ky > 0 || (ky == 0 && kx > 0)) {
                continue;
            }
            let f = ((kx * kx + ky * ky) as f64).sqrt() / params.period;
            let amp = params.shape.power(f).sqrt();
            if !(amp > 0.0 && amp.is_finite()) {
                continue;
            }
            // Random phase, plus the half-texel shift that puts texel (i, j)
            // at the field point ((i, j) + 0.5) * period / n.
            let phase = std::f64::consts::TAU * to_unit(hash2(seed32, kx as i32, ky as i32)) as f64
                + std::f64::consts::PI * (kx + ky) as f64 / n as f64;
            let c = Complex::from_polar(amp, phase);
            let c = Complex::new(c.re as f32, c.im as f32);
            buf[iy * n + ix] = c;
            let (px, py) = ((n - ix) % n, (n - iy) % n);
            buf[py * n + px] = c.conj();
        }
    }
    fft2(&mut buf, n, true);
    let mut out: Vec<f32> = buf.into_iter().map(|c| c.re).collect();
    let rms = (out.iter().map(|&v| (v as f64) * (v as f64)).sum::<f64>() / (n * n) as f64).sqrt();
    if rms > 0.0 {
        let k = (1.0 / 3.0 / rms) as f32;
        out.iter_mut().for_each(|v| *v *= k);
    }
    out
}

impl Field<DVec2> for FourierTexture2 {
    fn sample(&self, p: Vec2) -> f32 {
        self.eval(p.as_dvec2()).value
    }
    fn sample64(&self, p: DVec2) -> f32 {
        self.eval(p).value
    }
    fn sample_grad(&self, p: Vec2) -> ValueGrad2 {
        self.eval(p.as_dvec2())
    }
    fn sample_grad64(&self, p: DVec2) -> ValueGrad2 {
        self.eval(p)
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

impl Reseed for FourierTexture2 {
    /// Re-synthesises the table with `seed` (cost: one inverse FFT).
    fn reseed(&self, seed: Seed) -> Self {
        let params = FourierParams {
            seed,
            ..self.params
        };
        let texels = synthesize(&params);
        let min_max = texels
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        FourierTexture2 {
            params,
            texels: texels.into(),
            min_max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::{render_scalar, Frame};
    use crate::spectral::analysis::{PowerSpectrum, Window};

    fn tex(size: usize, shape: SpectrumShape, seed: u64) -> FourierTexture2 {
        FourierTexture2::new(FourierParams {
            size,
            shape,
            seed: Seed(seed),
            ..FourierParams::default()
        })
        .unwrap()
    }

    #[test]
    fn bilinear_reproduces_texels_and_the_table_is_normalised() {
        let t = tex(32, SpectrumShape::PowerLaw { beta: 2.0 }, 4);
        let grid = render_scalar(&t, 32, 32, Frame::unit(1.0));
        assert_eq!(grid, t.texels());
        let n = t.texels().len() as f64;
        let mean = t.texels().iter().map(|&v| v as f64).sum::<f64>() / n;
        let var = t
            .texels()
            .iter()
            .map(|&v| (v as f64 - mean).powi(2))
            .sum::<f64>()
            / n;
        assert!(mean.abs() < 1e-6, "{mean}");
        assert!((var.sqrt() - 1.0 / 3.0).abs() < 1e-4, "{var}");
    }

    #[test]
    fn tiles_exactly_and_stays_in_range() {
        for filter in [TableFilter::Bilinear, TableFilter::BSpline] {
            let t = FourierTexture2::new(FourierParams {
                size: 64,
                period: 2.0,
                filter,
                seed: Seed(1),
                ..FourierParams::default()
            })
            .unwrap();
            let (lo, hi) = t.min_max();
            for i in 0..500 {
                let p = DVec2::new(i as f64 * 0.0173, (i % 37) as f64 * 0.05);
                let a = t.sample_grad64(p);
                let b = t.sample_grad64(p + DVec2::new(2.0, -4.0));
                assert_eq!(a, b);
                assert!(a.value >= lo - 1e-6 && a.value <= hi + 1e-6);
            }
        }
    }

    #[test]
    fn power_law_slope_is_minus_beta() {
        for beta in [1.0f32, 2.0, 3.0] {
            let t = tex(256, SpectrumShape::PowerLaw { beta }, 7);
            // One full tile, analysed with the default Hann window.
            let ps = PowerSpectrum::of_field(&t, Frame::unit(1.0), 256, Window::Hann).unwrap();
            let slope = ps.loglog_slope(4.0, 64.0);
            assert!(
                (slope + beta as f64).abs() < 0.1,
                "beta {beta}: slope {slope}"
            );
        }
    }

    #[test]
    fn annulus_and_gaussian_put_the_power_where_asked() {
        let t = tex(
            128,
            SpectrumShape::Annulus {
                f_lo: 10.0,
                f_hi: 20.0,
            },
            3,
        );
        let ps = PowerSpectrum::of_field(&t, Frame::unit(1.0), 128, Window::Rectangular).unwrap();
        assert!(
            ps.band_fraction(9.5, 20.5) > 0.999999,
            "{}",
            ps.band_fraction(9.5, 20.5)
        );
        let t = tex(
            128,
            SpectrumShape::Gaussian {
                f0: 16.0,
                sigma: 2.0,
            },
            3,
        );
        let ps = PowerSpectrum::of_field(&t, Frame::unit(1.0), 128, Window::Rectangular).unwrap();
        assert!(
            (ps.peak_frequency() - 16.0).abs() <= 1.0,
            "{}",
            ps.peak_frequency()
        );
        assert!(ps.band_fraction(10.0, 22.0) > 0.98);
        assert!(ps.anisotropy(12.0, 20.0, 8) < 0.1);
    }

    #[test]
    fn bigger_grids_keep_the_low_frequencies() {
        // Same seed and period: the 192 grid is the 64 grid plus detail. The
        // band lies inside both grids, so both tables sample the same
        // trigonometric polynomial; the 64 grid's texel centres are texel
        // centres of the 192 grid too, where the two must agree.
        let a = tex(
            64,
            SpectrumShape::Annulus {
                f_lo: 1.0,
                f_hi: 8.0,
            },
            5,
        );
        let b = tex(
            192,
            SpectrumShape::Annulus {
                f_lo: 1.0,
                f_hi: 8.0,
            },
            5,
        );
        for j in 0..64 {
            for i in 0..64 {
                let p = DVec2::new((i as f64 + 0.5) / 64.0, (j as f64 + 0.5) / 64.0);
                let (va, vb) = (a.sample64(p), b.sample64(p));
                assert!((va - vb).abs() < 1e-5, "{p}: {va} vs {vb}");
            }
        }
    }

    #[test]
    fn gradient_matches_finite_differences_inside_texels() {
        for filter in [TableFilter::Bilinear, TableFilter::BSpline] {
            let t = FourierTexture2::new(FourierParams {
                size: 32,
                filter,
                seed: Seed(2),
                ..Default::default()
            })
            .unwrap();
            for i in 0..32 {
                // Points a quarter texel off the centres: away from texel edges.
                let p = DVec2::new(
                    (i as f64 + 0.75) / 32.0,
                    ((i * 7 % 32) as f64 + 0.25) / 32.0,
                );
                let h = 1e-5;
                let g = t.sample_grad64(p);
                let fx = (t.sample64(p + DVec2::X * h) - t.sample64(p - DVec2::X * h)) as f64
                    / (2.0 * h);
                let fy = (t.sample64(p + DVec2::Y * h) - t.sample64(p - DVec2::Y * h)) as f64
                    / (2.0 * h);
                let tol = 2e-2 * (1.0 + g.grad.length() as f64);
                assert!((g.grad.x as f64 - fx).abs() < tol, "{filter:?} {g:?} {fx}");
                assert!((g.grad.y as f64 - fy).abs() < tol, "{filter:?} {g:?} {fy}");
            }
        }
    }

    #[test]
    fn bad_parameters_name_themselves() {
        let d = FourierParams::default();
        let cases = [
            (FourierParams { size: 2, ..d }, "size"),
            (FourierParams { period: 0.0, ..d }, "period"),
            (
                FourierParams {
                    period: f64::NAN,
                    ..d
                },
                "period",
            ),
            (
                FourierParams {
                    shape: SpectrumShape::PowerLaw { beta: 7.0 },
                    ..d
                },
                "beta",
            ),
            (
                FourierParams {
                    shape: SpectrumShape::PowerLaw { beta: -0.5 },
                    ..d
                },
                "beta",
            ),
            (
                FourierParams {
                    shape: SpectrumShape::Annulus {
                        f_lo: 5.0,
                        f_hi: 5.0,
                    },
                    ..d
                },
                "f_hi",
            ),
            (
                FourierParams {
                    shape: SpectrumShape::Annulus {
                        f_lo: -1.0,
                        f_hi: 5.0,
                    },
                    ..d
                },
                "f_lo",
            ),
            (
                FourierParams {
                    shape: SpectrumShape::Gaussian {
                        f0: 4.0,
                        sigma: 0.0,
                    },
                    ..d
                },
                "sigma",
            ),
            (
                FourierParams {
                    shape: SpectrumShape::Gaussian {
                        f0: f32::NAN,
                        sigma: 1.0,
                    },
                    ..d
                },
                "f0",
            ),
        ];
        for (p, name) in cases {
            let e = FourierTexture2::new(p).unwrap_err();
            assert!(e.to_string().contains(&format!("`{name}`")), "{e}");
        }
        let e = FourierTexture2::new(FourierParams { size: 20_000, ..d }).unwrap_err();
        assert!(matches!(e, SpectralError::TooLarge { .. }), "{e}");
        assert!(e.to_string().contains("`size`") && e.to_string().contains("limit"));
        let t = tex(8, SpectrumShape::PowerLaw { beta: 1.0 }, 0);
        assert_eq!(t.sample64(DVec2::new(f64::NAN, 0.0)), 0.0);
    }
}
