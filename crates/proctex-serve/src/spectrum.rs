//! The power-spectrum view: the output's scalar value (a colour's
//! luminance) sampled on an `n x n` grid over the square the image height
//! spans, analysed by [`proctex::spectral::analysis::PowerSpectrum`] (Hann
//! window), shown as a log-power image and a radial profile.

use crate::cancel::{Stop, Token};
use crate::texture::Compiled;
use proctex::spectral::analysis::{PowerSpectrum, Window};
use rayon::prelude::*;
use serde::Serialize;

/// Grid side of the analysis.
pub const SIZE: usize = 256;

/// The spectrum's numbers, for the plot and the readout.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Grid side.
    pub n: usize,
    /// Cycles per domain unit of one frequency bin.
    pub bin_frequency: f64,
    /// The Nyquist frequency (cycles per domain unit).
    pub nyquist: f64,
    /// The radially averaged power: `[frequency, power]` per ring.
    pub profile: Vec<[f64; 2]>,
    /// The frequency of the strongest ring.
    pub peak: f64,
    /// Total power (the variance of the samples, windowed).
    pub total: f64,
}

/// The log-power image (RGBA, `n x n`, DC at the centre) and its summary.
///
/// # Errors
/// [`Stop`] when the token stops the sampling.
pub fn analyse(c: &Compiled, token: &Token) -> Result<(Vec<u8>, Summary), Stop> {
    let n = SIZE;
    let frame = proctex::raster::Frame {
        origin: glam::DVec2::ZERO,
        size: glam::DVec2::splat(c.scale),
    };
    let step = frame.step(n, n);
    let p = &c.program;
    let mut samples = vec![0.0f32; n * n];
    let done: Vec<bool> = samples
        .par_chunks_mut(n)
        .enumerate()
        .map_init(
            || p.scratch(n),
            |rows, (j, line)| {
                if token.stop().is_some() {
                    return false;
                }
                let o = frame.pixel_center(0, j, n, n);
                p.row_scalar(rows, o.x, step.x, o.y, line);
                true
            },
        )
        .collect();
    token.check()?;
    if done.iter().any(|d| !d) {
        return Err(Stop::Superseded);
    }
    let spectrum = PowerSpectrum::from_samples(&samples, n, step.x, Window::Hann)
        .map_err(|_| Stop::Superseded)?;
    let log = spectrum.log_image();
    let (lo, hi) = log
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    // Show the top 8 decades; a flat spectrum (a constant) is black.
    let lo = lo.max(hi - 8.0);
    let span = (hi - lo).max(1e-6);
    let mut rgba = Vec::with_capacity(n * n * 4);
    for v in log {
        let t = if hi > lo {
            ((v - lo) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        rgba.extend(inferno(t));
    }
    let profile: Vec<[f64; 2]> = spectrum
        .radial_profile()
        .iter()
        .filter(|b| b.count > 0)
        .map(|b| [b.frequency, b.power])
        .collect();
    Ok((
        rgba,
        Summary {
            n,
            bin_frequency: spectrum.bin_frequency(),
            nyquist: spectrum.nyquist(),
            peak: spectrum.peak_frequency(),
            total: spectrum.total_power(),
            profile,
        },
    ))
}

/// A perceptually ordered dark-to-bright colour map (an approximation of
/// matplotlib's "inferno" by a few linearly blended stops), `t` in `[0, 1]`.
fn inferno(t: f32) -> [u8; 4] {
    const STOPS: [[f32; 3]; 6] = [
        [0.0, 0.0, 4.0],
        [40.0, 11.0, 84.0],
        [101.0, 21.0, 110.0],
        [187.0, 55.0, 84.0],
        [249.0, 142.0, 9.0],
        [252.0, 255.0, 164.0],
    ];
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let c = |k: usize| (STOPS[i][k] + (STOPS[i + 1][k] - STOPS[i][k]) * f).round() as u8;
    [c(0), c(1), c(2), 255]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_map_runs_dark_to_bright() {
        let l = |c: [u8; 4]| u32::from(c[0]) + u32::from(c[1]) + u32::from(c[2]);
        let mut last = 0;
        for k in 0..=20 {
            let v = l(inferno(k as f32 / 20.0));
            assert!(v >= last, "{k}");
            last = v;
        }
        assert_eq!(inferno(0.0), [0, 0, 4, 255]);
        assert_eq!(inferno(1.0), [252, 255, 164, 255]);
    }
}
