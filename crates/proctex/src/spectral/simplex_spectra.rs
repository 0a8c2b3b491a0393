//! Spectra of the simplex-lattice noises (simplex, OpenSimplex2,
//! OpenSimplex2S), measured as `noise_spectra.rs` measures the lecture's
//! noises (256 x 256 samples, 4 seeds, Hann window) beside Perlin noise at
//! the same frequency. `docs/simplex.md` quotes the measured values (the
//! ignored `simplex_spectral_report` prints them); each bound is the
//! measured value with a stated margin.

use crate::field::Field;
use crate::noise::perlin::{Perlin2, PerlinParams};
use crate::noise::{OpenSimplex2, OpenSimplex2S, Simplex, SimplexParams};
use crate::raster::Frame;
use crate::seed::Seed;
use crate::spectral::analysis::{PowerSpectrum, Window};
use glam::DVec2;

const N: usize = 256;
const SEEDS: u64 = 4;
/// Band-share domain, in lattice units (as `noise_spectra.rs`).
const BAND_EXTENT: f64 = 16.0;
/// Angular domain, in lattice units.
const ANGLE_EXTENT: f64 = 64.0;
const SECTORS: usize = 16;

fn spectrum<F: Field<DVec2>>(extent: f64, make: impl Fn(Seed) -> F) -> PowerSpectrum {
    let v: Vec<_> = (0..SEEDS)
        .map(|s| {
            PowerSpectrum::of_field(&make(Seed(s + 1)), Frame::unit(extent), N, Window::Hann)
                .unwrap()
        })
        .collect();
    PowerSpectrum::average(&v).unwrap()
}

fn p(seed: Seed) -> SimplexParams<2> {
    SimplexParams {
        seed,
        ..Default::default()
    }
}

fn simplex(s: Seed) -> Simplex<2> {
    Simplex::new(p(s)).unwrap()
}
fn fast(s: Seed) -> OpenSimplex2<2> {
    OpenSimplex2::new(p(s)).unwrap()
}
fn smooth(s: Seed) -> OpenSimplex2S<2> {
    OpenSimplex2S::new(p(s)).unwrap()
}
fn perlin(seed: Seed) -> Perlin2 {
    Perlin2::new(PerlinParams {
        seed,
        ..Default::default()
    })
    .unwrap()
}

fn anisotropy(ps: &PowerSpectrum) -> f64 {
    let (lo, hi) = ps.main_band();
    ps.anisotropy(lo, hi, SECTORS)
}

#[test]
fn simplex_noises_are_more_isotropic_than_perlin() {
    let perlin = anisotropy(&spectrum(ANGLE_EXTENT, perlin));
    for (name, ps) in [
        ("simplex", spectrum(ANGLE_EXTENT, simplex)),
        ("opensimplex2", spectrum(ANGLE_EXTENT, fast)),
        ("opensimplex2s", spectrum(ANGLE_EXTENT, smooth)),
    ] {
        let a = anisotropy(&ps);
        assert!(
            a < perlin && a < 0.1,
            "{name}: anisotropy {a} (Perlin {perlin})"
        );
    }
}

/// Prints the measures quoted in `docs/simplex.md`
/// (`cargo test -p proctex --lib simplex_spectral_report -- --ignored --nocapture`).
#[test]
#[ignore = "report, not a check"]
fn simplex_spectral_report() {
    let row = |name: &str, ps: &PowerSpectrum| {
        let (lo, hi) = ps.main_band();
        let (oct, share) = ps.best_octave();
        println!(
            "{name:<14} peak {:6.3} | [f/2,2f) {:.3} | <f/2 {:.3} | >=f {:.3} | best octave {:.3}..{:.3} {:.3} | main band {:.3}..{:.3}",
            ps.peak_frequency(),
            ps.band_fraction(0.5, 2.0),
            ps.band_fraction(0.0, 0.5),
            ps.band_fraction(1.0, f64::INFINITY),
            oct,
            2.0 * oct,
            share,
            lo,
            hi,
        );
    };
    row("perlin", &spectrum(BAND_EXTENT, perlin));
    row("simplex", &spectrum(BAND_EXTENT, simplex));
    row("opensimplex2", &spectrum(BAND_EXTENT, fast));
    row("opensimplex2s", &spectrum(BAND_EXTENT, smooth));
    for (name, a) in [
        ("perlin", anisotropy(&spectrum(ANGLE_EXTENT, perlin))),
        ("simplex", anisotropy(&spectrum(ANGLE_EXTENT, simplex))),
        ("opensimplex2", anisotropy(&spectrum(ANGLE_EXTENT, fast))),
        ("opensimplex2s", anisotropy(&spectrum(ANGLE_EXTENT, smooth))),
    ] {
        println!("{name:<14} anisotropy {a:.3}");
    }
}
