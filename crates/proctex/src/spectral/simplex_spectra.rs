//! Spectra of the simplex-lattice noises (simplex, OpenSimplex2,
//! OpenSimplex2S), measured as `noise_spectra.rs` measures the lecture's
//! noises (256 x 256 samples, 4 seeds, Hann window) beside Perlin noise at
//! the same frequency. `docs/simplex.md` quotes the measured values (the
//! ignored `simplex_spectral_report` prints them); each bound is the
//! measured value with a stated margin.

use super::noise_spectra::{
    main_band_anisotropy as anisotropy, perlin, spectrum, ANGLE_EXTENT, BAND_EXTENT,
};
use crate::noise::{OpenSimplex2, OpenSimplex2S, Simplex, SimplexParams};
use crate::seed::Seed;
use crate::spectral::analysis::PowerSpectrum;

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
