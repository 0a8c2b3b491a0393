//! The spectrum analyser: windowed 2D power spectra of sampled fields and
//! the measures that check a noise's spectral characteristic (lecture 8,
//! 8.2: "the required spectral characteristic").
//!
//! A [`PowerSpectrum`] is computed from an `n x n` grid of samples with
//! spacing `dx` field units: the mean is removed, a separable window (Hann by
//! default) tapers the edges so a non-periodic sample does not leak power
//! along the axes, and a 2D FFT (rustfft) gives `|X(k)|^2`. Bin `k` is the
//! frequency `k / (n dx)` cycles per field unit; the highest (Nyquist) is
//! `1 / (2 dx)`.
//!
//! Power is normalised per bin so that white noise of variance `s^2` has
//! expected power `s^2` in every bin, whatever the window.
//!
//! Measures (all exclude the DC bin):
//! - [`PowerSpectrum::radial_profile`]: mean power in rings of width one bin;
//! - [`PowerSpectrum::band_fraction`]: share of the power in a frequency band;
//! - [`PowerSpectrum::loglog_slope`]: least-squares slope of `log P` against
//!   `log f` (a `1/f^beta` spectrum has slope `-beta`);
//! - [`PowerSpectrum::anisotropy`]: coefficient of variation (std / mean) of
//!   the ring-relative power in angular sectors of a band: 0 for a perfectly
//!   isotropic spectrum, about `sqrt(sectors / bins in the band)` from
//!   estimation noise alone, large for oriented noise;
//! - [`PowerSpectrum::best_octave`]: the octave holding most power;
//! - [`PowerSpectrum::orientation_fraction`]: share of a band's power within
//!   an angle of a direction.
//!
//! Angles are measured in the field's own axes (x along the grid's rows, y
//! along its columns), counter-clockwise from +x, folded into `[0, pi)`
//! because the power spectrum of a real field is symmetric.

use crate::field::Field;
use crate::param::Range;
use crate::raster::{render_scalar, Frame};
use crate::spectral::error::SpectralError;
use glam::DVec2;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use std::f64::consts::PI;

/// Largest grid side the analyser accepts (a 4096^2 complex f64 grid is
/// 256 MiB).
pub const MAX_ANALYSIS_SIZE: usize = 4096;

/// Rings of smaller radius (in bins) are left out of the angular measures.
pub const MIN_RING: usize = 4;

/// The taper applied before the FFT.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Window {
    /// No taper: exact for periodic samples (one full tile), leaks for others.
    Rectangular,
    /// `w(i) = sin^2(pi (i + 0.5) / n)` on each axis.
    #[default]
    Hann,
}

impl Window {
    fn weights(self, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| match self {
                Window::Rectangular => 1.0,
                Window::Hann => (PI * (i as f64 + 0.5) / n as f64).sin().powi(2),
            })
            .collect()
    }
}

/// One ring of the radial profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadialBin {
    /// Ring centre in cycles per field unit.
    pub frequency: f64,
    /// Mean power per bin in the ring.
    pub power: f64,
    /// Number of FFT bins averaged.
    pub count: usize,
}

/// The power spectrum of an `n x n` sample. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct PowerSpectrum {
    n: usize,
    /// Cycles per field unit of one bin: `1 / (n dx)`.
    bin_frequency: f64,
    /// `power[ky * n + kx]` in FFT order (bin 0 first, negative frequencies
    /// in the upper half).
    power: Vec<f64>,
}

impl PowerSpectrum {
    /// The spectrum of row-major `samples` (`n x n`, spacing `dx`).
    ///
    /// # Errors
    /// [`SpectralError::BadShape`] if `samples.len() != n * n` or `n < 4`;
    /// [`SpectralError::TooLarge`] if `n > MAX_ANALYSIS_SIZE`;
    /// [`SpectralError::Range`] if `dx` is not positive and finite.
    pub fn from_samples(
        samples: &[f32],
        n: usize,
        dx: f64,
        window: Window,
    ) -> Result<Self, SpectralError> {
        if n > MAX_ANALYSIS_SIZE {
            return Err(SpectralError::TooLarge {
                param: "size",
                value: n as u64,
                bytes: (n as u64).pow(2) * 16,
                limit: (MAX_ANALYSIS_SIZE as u64).pow(2) * 16,
                range: "[4, 4096]",
            });
        }
        if n < 4 || samples.len() != n * n {
            return Err(SpectralError::BadShape {
                param: "samples",
                message: format!(
                    "{} samples for a {n} x {n} grid (n must be at least 4)",
                    samples.len()
                ),
            });
        }
        Range::open_closed(0.0, f64::MAX).check("dx", dx)?;
        // Non-finite samples count as the mean (they never propagate).
        let finite = samples.iter().filter(|v| v.is_finite());
        let count = finite.clone().count().max(1);
        let mean = finite.map(|&v| v as f64).sum::<f64>() / count as f64;
        let w = window.weights(n);
        let w2: f64 = w.iter().map(|v| v * v).sum::<f64>().powi(2);
        let mut buf: Vec<Complex<f64>> = samples
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                let (x, y) = (i % n, i / n);
                let s = if v.is_finite() { v as f64 - mean } else { 0.0 };
                Complex::new(s * w[x] * w[y], 0.0)
            })
            .collect();
        fft2(&mut buf, n, false);
        let power = buf.iter().map(|c| c.norm_sqr() / w2).collect();
        Ok(PowerSpectrum {
            n,
            bin_frequency: 1.0 / (n as f64 * dx),
            power,
        })
    }

    /// Samples `field` on the `n x n` pixel centres of `frame` (see
    /// [`crate::raster`]) and analyses the result. `frame` should be square.
    ///
    /// # Errors
    /// As [`PowerSpectrum::from_samples`].
    pub fn of_field<F: Field<DVec2> + ?Sized>(
        field: &F,
        frame: Frame,
        n: usize,
        window: Window,
    ) -> Result<Self, SpectralError> {
        if !(4..=MAX_ANALYSIS_SIZE).contains(&n) {
            return Self::from_samples(&[], n, 1.0, window);
        }
        let samples = render_scalar(field, n, n, frame);
        Self::from_samples(&samples, n, frame.size.x / n as f64, window)
    }

    /// The mean of several spectra of the same size and spacing (averaging
    /// realisations reduces the estimation noise of every measure).
    ///
    /// # Errors
    /// [`SpectralError::BadShape`] if `spectra` is empty or sizes differ.
    pub fn average(spectra: &[PowerSpectrum]) -> Result<Self, SpectralError> {
        let first = spectra.first().ok_or_else(|| SpectralError::BadShape {
            param: "spectra",
            message: "no spectrum to average".into(),
        })?;
        if spectra.iter().any(|s| s.n != first.n) {
            return Err(SpectralError::BadShape {
                param: "spectra",
                message: "spectra of different sizes".into(),
            });
        }
        let mut out = first.clone();
        for s in &spectra[1..] {
            for (a, b) in out.power.iter_mut().zip(&s.power) {
                *a += b;
            }
        }
        let k = spectra.len() as f64;
        out.power.iter_mut().for_each(|p| *p /= k);
        Ok(out)
    }

    /// Grid side `n`.
    #[must_use]
    pub fn size(&self) -> usize {
        self.n
    }

    /// Cycles per field unit of one bin.
    #[must_use]
    pub fn bin_frequency(&self) -> f64 {
        self.bin_frequency
    }

    /// The Nyquist frequency `n / 2` bins, in cycles per field unit.
    #[must_use]
    pub fn nyquist(&self) -> f64 {
        self.bin_frequency * (self.n / 2) as f64
    }

    /// Power at signed bin `(kx, ky)` (wrapped modulo `n`).
    #[must_use]
    pub fn power_at(&self, kx: i64, ky: i64) -> f64 {
        let n = self.n as i64;
        self.power[(ky.rem_euclid(n) * n + kx.rem_euclid(n)) as usize]
    }

    /// Every non-DC bin as (frequency vector in cycles per unit, power).
    fn bins(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let n = self.n;
        let bf = self.bin_frequency;
        self.power.iter().enumerate().filter_map(move |(i, &p)| {
            let signed = |k: usize| {
                if k >= n.div_ceil(2) {
                    k as f64 - n as f64
                } else {
                    k as f64
                }
            };
            let (kx, ky) = (signed(i % n), signed(i / n));
            (i != 0).then_some((kx * bf, ky * bf, p))
        })
    }

    /// Total power over all non-DC bins.
    #[must_use]
    pub fn total_power(&self) -> f64 {
        self.power[1..].iter().sum()
    }

    /// Mean power in rings of width one bin, for ring radii `1 ..= n / 2`
    /// bins (the rings beyond `n / 2` are cut by the grid's corners).
    #[must_use]
    pub fn radial_profile(&self) -> Vec<RadialBin> {
        let half = self.n / 2;
        let mut sum = vec![0.0; half + 1];
        let mut count = vec![0usize; half + 1];
        for (fx, fy, p) in self.bins() {
            let r = ((fx * fx + fy * fy).sqrt() / self.bin_frequency).round() as usize;
            if r <= half {
                sum[r] += p;
                count[r] += 1;
            }
        }
        (1..=half)
            .map(|r| RadialBin {
                frequency: r as f64 * self.bin_frequency,
                power: if count[r] > 0 {
                    sum[r] / count[r] as f64
                } else {
                    0.0
                },
                count: count[r],
            })
            .collect()
    }

    /// The frequency (cycles per unit) of the radial profile's maximum.
    #[must_use]
    pub fn peak_frequency(&self) -> f64 {
        self.radial_profile()
            .iter()
            .max_by(|a, b| a.power.total_cmp(&b.power))
            .map_or(0.0, |b| b.frequency)
    }

    /// Fraction of the total (non-DC) power at frequencies `lo <= |f| < hi`
    /// (cycles per unit). In `[0, 1]`; 0 when the spectrum is all zero.
    #[must_use]
    pub fn band_fraction(&self, lo: f64, hi: f64) -> f64 {
        let total = self.total_power();
        if total <= 0.0 {
            return 0.0;
        }
        let band: f64 = self
            .bins()
            .filter(|&(fx, fy, _)| {
                let f = (fx * fx + fy * fy).sqrt();
                f >= lo && f < hi
            })
            .map(|(_, _, p)| p)
            .sum();
        band / total
    }

    /// The band `[lo, hi)` holding the central 80 % of the power (from the
    /// 10th to the 90th percentile of power over `|f|`).
    #[must_use]
    pub fn main_band(&self) -> (f64, f64) {
        let mut v: Vec<(f64, f64)> = self
            .bins()
            .map(|(fx, fy, p)| ((fx * fx + fy * fy).sqrt(), p))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        let total: f64 = v.iter().map(|x| x.1).sum();
        let (mut acc, mut lo, mut hi) = (0.0, None, None);
        for &(f, p) in &v {
            acc += p;
            if lo.is_none() && acc >= 0.1 * total {
                lo = Some(f);
            }
            if hi.is_none() && acc >= 0.9 * total {
                hi = Some(f);
            }
        }
        let last = v.last().map_or(0.0, |x| x.0);
        (
            lo.unwrap_or(0.0),
            hi.unwrap_or(last).max(lo.unwrap_or(0.0)) + self.bin_frequency * 0.5,
        )
    }

    /// Least-squares slope of `log10 P` against `log10 f` over the radial
    /// profile's rings with `lo <= f <= hi` (NaN with fewer than 2 rings or
    /// a non-positive power).
    #[must_use]
    pub fn loglog_slope(&self, lo: f64, hi: f64) -> f64 {
        let pts: Vec<(f64, f64)> = self
            .radial_profile()
            .into_iter()
            .filter(|b| b.frequency >= lo && b.frequency <= hi && b.power > 0.0)
            .map(|b| (b.frequency.log10(), b.power.log10()))
            .collect();
        if pts.len() < 2 {
            return f64::NAN;
        }
        let m = pts.len() as f64;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
        let (mx, my) = (sx / m, sy / m);
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (x, y) in &pts {
            sxy += (x - mx) * (y - my);
            sxx += (x - mx) * (x - mx);
        }
        sxy / sxx
    }

    /// Mean *relative* power in `sectors` equal angular sectors of
    /// `[0, pi)`, over the bins with `lo <= |f| < hi`: each bin's power is
    /// divided by the mean of its ring (see [`PowerSpectrum::radial_profile`]),
    /// so every ring counts alike however steep the spectrum, and rings of
    /// radius below [`MIN_RING`] bins (too few bins to have a direction) are
    /// skipped. Sector `i` covers angles `[i pi / sectors, (i + 1) pi /
    /// sectors)`. An isotropic spectrum gives 1 in every sector.
    #[must_use]
    pub fn angular_profile(&self, lo: f64, hi: f64, sectors: usize) -> Vec<f64> {
        let sectors = sectors.max(1);
        let ring = self.radial_profile();
        let mut sum = vec![0.0; sectors];
        let mut count = vec![0usize; sectors];
        for (fx, fy, p) in self.bins() {
            let f = (fx * fx + fy * fy).sqrt();
            let r = (f / self.bin_frequency).round() as usize;
            if f < lo || f >= hi || r < MIN_RING || r > ring.len() {
                continue;
            }
            let mean = ring[r - 1].power;
            if mean <= 0.0 {
                continue;
            }
            let a = fy.atan2(fx).rem_euclid(PI);
            let i = ((a / PI * sectors as f64) as usize).min(sectors - 1);
            sum[i] += p / mean;
            count[i] += 1;
        }
        sum.iter()
            .zip(&count)
            .map(|(s, &c)| if c > 0 { s / c as f64 } else { 0.0 })
            .collect()
    }

    /// Anisotropy of the band `lo <= |f| < hi`: the coefficient of variation
    /// (standard deviation / mean) of [`PowerSpectrum::angular_profile`] over
    /// `sectors` sectors. 0 means isotropic; 0 as well if the band is empty.
    /// Estimation noise alone gives about `sqrt(sectors / bins)` for a
    /// Gaussian field (more with the Hann window, which correlates
    /// neighbouring bins), so compare values measured on similar bin counts.
    #[must_use]
    pub fn anisotropy(&self, lo: f64, hi: f64, sectors: usize) -> f64 {
        let a = self.angular_profile(lo, hi, sectors);
        let m = a.iter().sum::<f64>() / a.len() as f64;
        if m <= 0.0 {
            return 0.0;
        }
        let var = a.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / a.len() as f64;
        var.sqrt() / m
    }

    /// Mean power per bin over the bins with `lo <= |f| < hi` (0 if none).
    #[must_use]
    pub fn band_mean(&self, lo: f64, hi: f64) -> f64 {
        let (mut s, mut c) = (0.0, 0usize);
        for (fx, fy, p) in self.bins() {
            let f = (fx * fx + fy * fy).sqrt();
            if f >= lo && f < hi {
                s += p;
                c += 1;
            }
        }
        if c > 0 {
            s / c as f64
        } else {
            0.0
        }
    }

    /// The octave `[a, 2a)` holding the largest share of the power, with
    /// `a` on the ring radii: `(a, share)`. Measures the lecture's "spectrum
    /// limited to about one octave".
    #[must_use]
    pub fn best_octave(&self) -> (f64, f64) {
        let prof = self.radial_profile();
        let total = self.total_power();
        if total <= 0.0 {
            return (0.0, 0.0);
        }
        // Ring sums, then the best window of rings [r, 2r).
        let sums: Vec<f64> = prof.iter().map(|b| b.power * b.count as f64).collect();
        let mut best = (0.0, 0.0);
        for r in 1..=prof.len() / 2 {
            let share: f64 = sums[r - 1..2 * r - 1].iter().sum::<f64>() / total;
            if share > best.1 {
                best = (r as f64 * self.bin_frequency, share);
            }
        }
        best
    }

    /// Fraction of the power in the band `lo <= |f| < hi` whose direction is
    /// within `half_width` radians of `angle` (directions modulo pi).
    #[must_use]
    pub fn orientation_fraction(&self, angle: f64, half_width: f64, lo: f64, hi: f64) -> f64 {
        let (mut inside, mut total) = (0.0, 0.0);
        for (fx, fy, p) in self.bins() {
            let f = (fx * fx + fy * fy).sqrt();
            if f < lo || f >= hi {
                continue;
            }
            total += p;
            let d = (fy.atan2(fx) - angle).rem_euclid(PI);
            if d.min(PI - d) <= half_width {
                inside += p;
            }
        }
        if total > 0.0 {
            inside / total
        } else {
            0.0
        }
    }

    /// `log10` of the power with the DC bin at the centre (`n / 2, n / 2`),
    /// row-major, `kx` growing to the right and `ky` downward (the same
    /// orientation as the sample image). The DC bin itself is set to the
    /// minimum of the others.
    #[must_use]
    pub fn log_image(&self) -> Vec<f32> {
        let n = self.n as i64;
        let floor = self
            .power
            .iter()
            .skip(1)
            .copied()
            .filter(|p| *p > 0.0)
            .fold(f64::INFINITY, f64::min);
        let floor = if floor.is_finite() { floor } else { 1e-30 };
        let mut out = Vec::with_capacity(self.power.len());
        for y in 0..n {
            for x in 0..n {
                let (kx, ky) = (x - n / 2, y - n / 2);
                let p = if kx == 0 && ky == 0 {
                    floor
                } else {
                    self.power_at(kx, ky).max(floor)
                };
                out.push(p.log10() as f32);
            }
        }
        out
    }
}

/// In-place 2D FFT of a row-major `n x n` grid (`inverse`: unnormalised
/// inverse transform).
pub(crate) fn fft2<T: rustfft::FftNum>(buf: &mut [Complex<T>], n: usize, inverse: bool) {
    let mut planner = FftPlanner::new();
    let fft = if inverse {
        planner.plan_fft_inverse(n)
    } else {
        planner.plan_fft_forward(n)
    };
    // Rows, then columns via a transpose.
    fft.process(buf);
    let mut t = vec![Complex::new(T::zero(), T::zero()); n * n];
    transpose(buf, &mut t, n);
    fft.process(&mut t);
    transpose(&t, buf, n);
}

fn transpose<T: Copy>(src: &[T], dst: &mut [T], n: usize) {
    const B: usize = 32;
    for by in (0..n).step_by(B) {
        for bx in (0..n).step_by(B) {
            for y in by..(by + B).min(n) {
                for x in bx..(bx + B).min(n) {
                    dst[x * n + y] = src[y * n + x];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::FnField;
    use crate::hash::{hash2, to_signed_unit};
    use glam::DVec2;

    fn white(seed: u32, n: usize) -> Vec<f32> {
        (0..n * n)
            .map(|i| to_signed_unit(hash2(seed, (i % n) as i32, (i / n) as i32)))
            .collect()
    }

    #[test]
    fn a_cosine_puts_its_power_in_one_bin() {
        let n = 64;
        // 5 cycles along x and 3 along y over the tile: bin (5, 3) and (-5, -3).
        let s: Vec<f32> = (0..n * n)
            .map(|i| {
                let (x, y) = ((i % n) as f64, (i / n) as f64);
                (2.0 * PI * (5.0 * x + 3.0 * y) / n as f64).cos() as f32
            })
            .collect();
        let ps = PowerSpectrum::from_samples(&s, n, 0.5, Window::Rectangular).unwrap();
        let total = ps.total_power();
        assert!((ps.power_at(5, 3) + ps.power_at(-5, -3)) / total > 0.999999);
        assert!((ps.bin_frequency() - 1.0 / 32.0).abs() < 1e-15);
        let f = (34.0f64).sqrt() / 32.0;
        assert!(ps.band_fraction(f - 0.01, f + 0.01) > 0.999999);
        let angle = 3.0f64.atan2(5.0);
        assert!(ps.orientation_fraction(angle, 0.01, 0.0, 10.0) > 0.999999);
        // With the Hann window the power spreads over the neighbouring bins only.
        let ps = PowerSpectrum::from_samples(&s, n, 0.5, Window::Hann).unwrap();
        let near: f64 = (-1..=1)
            .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
            .map(|(dx, dy)| ps.power_at(5 + dx, 3 + dy) + ps.power_at(-5 + dx, -3 + dy))
            .sum();
        assert!(near / ps.total_power() > 0.999);
    }

    #[test]
    fn parseval_white_noise_has_power_equal_to_its_variance() {
        let n = 128;
        let s = white(1, n);
        let var = s.iter().map(|&v| (v as f64).powi(2)).sum::<f64>() / (n * n) as f64;
        let ps = PowerSpectrum::from_samples(&s, n, 1.0, Window::Rectangular).unwrap();
        let mean_power = ps.total_power() / (n * n - 1) as f64;
        assert!(
            (mean_power / var - 1.0).abs() < 0.01,
            "{mean_power} vs {var}"
        );
        // The Hann normalisation keeps the expected level.
        let ps = PowerSpectrum::from_samples(&s, n, 1.0, Window::Hann).unwrap();
        let mean_power = ps.total_power() / (n * n - 1) as f64;
        assert!(
            (mean_power / var - 1.0).abs() < 0.05,
            "{mean_power} vs {var}"
        );
    }

    #[test]
    fn integer_hash_white_noise_is_flat_and_isotropic() {
        // 4 realisations of 256^2: every octave band within 5 % of the mean
        // level, every ring from bin 16 on within 25 %.
        let n = 256;
        let spectra: Vec<_> = (0..4)
            .map(|s| PowerSpectrum::from_samples(&white(s, n), n, 1.0, Window::Hann).unwrap())
            .collect();
        let ps = PowerSpectrum::average(&spectra).unwrap();
        let prof = ps.radial_profile();
        let level = prof.iter().map(|b| b.power * b.count as f64).sum::<f64>()
            / prof.iter().map(|b| b.count as f64).sum::<f64>();
        for r in &prof[15..] {
            assert!((r.power / level - 1.0).abs() < 0.25, "{r:?} vs {level}");
        }
        let slope = ps.loglog_slope(4.0 / 256.0, 0.5);
        assert!(slope.abs() < 0.05, "slope {slope}");
        let an = ps.anisotropy(0.05, 0.5, 16);
        assert!(an < 0.05, "anisotropy {an}");
    }

    #[test]
    fn slope_of_a_power_law_is_recovered() {
        // Synthesise |X| = f^-1 exactly (beta = 2) with random phases.
        let n = 128;
        let mut buf = vec![Complex::new(0.0f64, 0.0); n * n];
        for ky in 0..n {
            for kx in 0..n {
                let sx = if kx > n / 2 {
                    kx as f64 - n as f64
                } else {
                    kx as f64
                };
                let sy = if ky > n / 2 {
                    ky as f64 - n as f64
                } else {
                    ky as f64
                };
                let f = (sx * sx + sy * sy).sqrt();
                if f > 0.0 {
                    let ph = 2.0 * PI * crate::hash::to_unit(hash2(3, kx as i32, ky as i32)) as f64;
                    buf[ky * n + kx] = Complex::from_polar(1.0 / f, ph);
                }
            }
        }
        fft2(&mut buf, n, true);
        let s: Vec<f32> = buf.iter().map(|c| c.re as f32).collect();
        let ps = PowerSpectrum::from_samples(&s, n, 1.0 / n as f64, Window::Rectangular).unwrap();
        let slope = ps.loglog_slope(2.0, 60.0);
        assert!((slope + 2.0).abs() < 0.05, "{slope}");
    }

    #[test]
    fn of_field_samples_pixel_centres() {
        let f = FnField(|p: DVec2| (2.0 * PI * 4.0 * p.x).sin() as f32);
        let ps = PowerSpectrum::of_field(&f, Frame::unit(2.0), 64, Window::Rectangular).unwrap();
        // 4 cycles per unit over 2 units: bin 8.
        assert!((ps.peak_frequency() - 4.0).abs() < 1e-9);
        assert!(ps.anisotropy(3.0, 5.0, 8) > 2.0);
        let (lo, hi) = ps.main_band();
        assert!(lo <= 4.0 && hi > 4.0, "{lo} {hi}");
    }

    #[test]
    fn bad_shapes_are_errors() {
        assert!(matches!(
            PowerSpectrum::from_samples(&[0.0; 10], 4, 1.0, Window::Hann),
            Err(SpectralError::BadShape { .. })
        ));
        assert!(matches!(
            PowerSpectrum::from_samples(&[], 5000, 1.0, Window::Hann),
            Err(SpectralError::TooLarge { .. })
        ));
        assert!(PowerSpectrum::from_samples(&[0.0; 16], 4, 0.0, Window::Hann).is_err());
        assert!(PowerSpectrum::average(&[]).is_err());
        // A NaN sample is treated as the mean, never propagated.
        let mut s = white(2, 16);
        s[5] = f32::NAN;
        let ps = PowerSpectrum::from_samples(&s, 16, 1.0, Window::Hann).unwrap();
        assert!(ps.total_power().is_finite());
    }
}
