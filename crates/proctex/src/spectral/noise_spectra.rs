//! Tests of every noise's spectral characteristic, computed at test time with
//! the analyser from real samples (nothing stored). `docs/spectra.md` quotes
//! the measured values (the ignored `spectral_report` test prints them); each
//! assertion's bound is the measured value with a stated margin.
//!
//! Every test samples 256 x 256 points and averages the spectra of 4 seeds.
//! Two domains are used: 16 feature sizes across for band shares (fine
//! frequency steps of 1/16 cycle per feature), 64 across for the angular
//! measures (many bins per sector, and many kernels per sample for the
//! sparse noises, whose angular spectrum is otherwise dominated by the few
//! random kernels a small sample holds).

use crate::field::Field;
use crate::noise::cellular::{Cellular2, CellularParams, CellularReturn};
use crate::noise::gabor::{GaborNoise2, GaborOrientation, GaborParams};
use crate::noise::perlin::{Perlin2, PerlinParams};
use crate::noise::sparse::{SparseNoise2, SparseParams};
use crate::noise::value::{ValueNoise2, ValueParams};
use crate::noise::white::{WhiteNoise2, WhiteParams};
use crate::raster::Frame;
use crate::seed::Seed;
use crate::spectral::analysis::{PowerSpectrum, Window};
use crate::spectral::fourier::{FourierParams, FourierTexture2, SpectrumShape};
use glam::DVec2;

const N: usize = 256;
const SEEDS: u64 = 4;
/// Domain of the band-share tests, in feature sizes (lattice cells, filter
/// radii).
pub(super) const BAND_EXTENT: f64 = 16.0;
/// Domain of the angular tests (Nyquist: 2 cycles per feature, so the Gabor
/// noise tested there peaks at 1 cycle per unit, well below it).
pub(super) const ANGLE_EXTENT: f64 = 64.0;
/// Sectors of the anisotropy measure.
const SECTORS: usize = 16;

/// The mean spectrum over `SEEDS` seeds of the `N x N` sample of `[0, extent]^2`.
pub(super) fn spectrum<F: Field<DVec2>>(extent: f64, make: impl Fn(Seed) -> F) -> PowerSpectrum {
    let v: Vec<_> = (0..SEEDS)
        .map(|s| {
            PowerSpectrum::of_field(&make(Seed(s + 1)), Frame::unit(extent), N, Window::Hann)
                .unwrap()
        })
        .collect();
    PowerSpectrum::average(&v).unwrap()
}

fn cellular(seed: Seed, output: CellularReturn) -> Cellular2 {
    Cellular2::new(CellularParams {
        seed,
        output,
        ..Default::default()
    })
    .unwrap()
}

fn white(seed: Seed) -> WhiteNoise2 {
    WhiteNoise2::new(WhiteParams {
        seed,
        ..Default::default()
    })
    .unwrap()
}

pub(super) fn perlin(seed: Seed) -> Perlin2 {
    Perlin2::new(PerlinParams {
        seed,
        ..Default::default()
    })
    .unwrap()
}

fn value(seed: Seed) -> ValueNoise2 {
    ValueNoise2::new(ValueParams {
        seed,
        ..Default::default()
    })
    .unwrap()
}

fn sparse(seed: Seed, density: f32) -> SparseNoise2 {
    SparseNoise2::new(SparseParams {
        seed,
        density,
        ..Default::default()
    })
    .unwrap()
}

/// Gabor noise with peak `f0` and bandwidth `a`.
fn gabor(seed: Seed, f0: f32, a: f32, orientation: GaborOrientation) -> GaborNoise2 {
    GaborNoise2::new(GaborParams {
        seed,
        frequency: f0,
        bandwidth: a,
        orientation,
        density: 16.0,
        ..Default::default()
    })
    .unwrap()
}

fn fourier(seed: Seed, beta: f32) -> FourierTexture2 {
    FourierTexture2::new(FourierParams {
        seed,
        shape: SpectrumShape::PowerLaw { beta },
        ..Default::default()
    })
    .unwrap()
}

/// Anisotropy in the spectrum's main band.
pub(super) fn main_band_anisotropy(ps: &PowerSpectrum) -> f64 {
    let (lo, hi) = ps.main_band();
    ps.anisotropy(lo, hi, SECTORS)
}

#[test]
fn white_noise_is_flat() {
    // One sample per cell: the hash white noise is a discrete white noise.
    let ps = spectrum(N as f64, white);
    let prof = ps.radial_profile();
    let level = ps.total_power() / (N * N - 1) as f64;
    // Every ring from bin 16 on within 20 % of the mean level; octave bands
    // within 5 % (measured: see the report).
    for r in &prof[15..] {
        assert!((r.power / level - 1.0).abs() < 0.2, "{r:?} vs {level}");
    }
    for lo in [8.0, 16.0, 32.0, 64.0] {
        let m = ps.band_mean(lo / N as f64, 2.0 * lo / N as f64);
        assert!(
            (m / level - 1.0).abs() < 0.05,
            "band from bin {lo}: {m} vs {level}"
        );
    }
    assert!(ps.loglog_slope(4.0 / N as f64, 0.5).abs() < 0.05);
}

#[test]
fn perlin_noise_power_is_within_about_one_octave() {
    // Lattice frequency f = 1 cell per unit. Measured: 67 % of the power in
    // [f/2, 2f), 2 % above f, peak at f/2; the best octave holds 58 %.
    let ps = spectrum(BAND_EXTENT, perlin);
    let wide = ps.band_fraction(0.5, 2.0);
    assert!(wide > 0.6, "f/2..2f share {wide}");
    assert!(ps.band_fraction(1.0, f64::INFINITY) < 0.05);
    let peak = ps.peak_frequency();
    assert!((0.35..=0.65).contains(&peak), "peak {peak}");
    let (_, octave) = ps.best_octave();
    assert!(octave > 0.5, "best octave share {octave}");
}

#[test]
fn value_noise_power_sits_lower_than_perlins() {
    // Value noise has no zero at the nodes forcing an oscillation per cell:
    // measured 36 % in [f/2, 2f) and 64 % below f/2.
    let ps = spectrum(BAND_EXTENT, value);
    let wide = ps.band_fraction(0.5, 2.0);
    assert!((0.28..0.45).contains(&wide), "f/2..2f share {wide}");
    assert!(ps.band_fraction(0.0, 0.5) > 0.55);
    assert!(ps.peak_frequency() < 0.35, "{}", ps.peak_frequency());
}

#[test]
fn gabor_peaks_at_f0_and_anisotropic_gabor_points_its_way() {
    // F0 = 8 cycles per unit over 4 units: ring 32 of 128 (bin 0.25),
    // bandwidth 2 (spectral bump of standard deviation 0.56 cycles per unit).
    let f0 = 8.0f64;
    let iso = spectrum(4.0, |s| {
        gabor(s, f0 as f32, 2.0, GaborOrientation::Isotropic)
    });
    let bin = iso.bin_frequency();
    assert!(
        (iso.peak_frequency() - f0).abs() <= bin + 1e-9,
        "{}",
        iso.peak_frequency()
    );
    let angle = 0.6f64;
    let aniso = spectrum(4.0, |s| {
        gabor(s, f0 as f32, 2.0, GaborOrientation::Fixed(angle as f32))
    });
    assert!(
        (aniso.peak_frequency() - f0).abs() <= bin + 1e-9,
        "{}",
        aniso.peak_frequency()
    );
    // Share of the band f0 +- 2 within 15 degrees of the chosen direction:
    // measured ~1.0; an isotropic spectrum gives 30/180 = 0.167.
    let hw = 15f64.to_radians();
    let within = aniso.orientation_fraction(angle, hw, f0 - 2.0, f0 + 2.0);
    assert!(within > 0.9, "{within}");
    let within = aniso.orientation_fraction(angle + 1.0, hw, f0 - 2.0, f0 + 2.0);
    assert!(within < 0.02, "off-axis {within}");
    assert!(main_band_anisotropy(&aniso) > 2.0);
}

#[test]
fn isotropic_noises_have_low_anisotropy() {
    // Measured values (report) with margin; white noise shows the floor of
    // the estimator on this many bins. Perlin and value noise are measurably
    // less isotropic than the sparse noises: their lattice leaves more power
    // along the axes.
    let cases: Vec<(&str, PowerSpectrum, f64)> = vec![
        ("white", spectrum(N as f64, white), 0.06),
        ("perlin", spectrum(ANGLE_EXTENT, perlin), 0.15),
        ("value", spectrum(ANGLE_EXTENT, value), 0.15),
        (
            "sparse-10",
            spectrum(ANGLE_EXTENT, |s| sparse(s, 10.0)),
            0.1,
        ),
        (
            "gabor",
            spectrum(ANGLE_EXTENT, |s| {
                gabor(s, 1.0, 0.5, GaborOrientation::Isotropic)
            }),
            0.1,
        ),
        ("fourier", spectrum(1.0, |s| fourier(s, 2.0)), 0.1),
    ];
    for (name, ps, bound) in cases {
        let a = main_band_anisotropy(&ps);
        assert!(a < bound, "{name}: anisotropy {a} in {:?}", ps.main_band());
    }
}

#[test]
fn sparse_convolution_spectrum_does_not_depend_on_density() {
    // Campbell: the power spectrum of shot noise is density * |H(f)|^2, so
    // after normalisation the shape must not depend on the density.
    let a = spectrum(ANGLE_EXTENT, |s| sparse(s, 3.0));
    let b = spectrum(ANGLE_EXTENT, |s| sparse(s, 30.0));
    for (lo, hi) in [(0.05, 0.25), (0.25, 0.5), (0.5, 1.0), (1.0, 2.0)] {
        let (fa, fb) = (a.band_fraction(lo, hi), b.band_fraction(lo, hi));
        assert!((fa - fb).abs() < 0.03, "{lo}..{hi}: {fa} vs {fb}");
    }
}

#[test]
fn fourier_power_law_slope_within_a_tenth() {
    for beta in [1.0f32, 2.0, 3.0] {
        let ps = spectrum(1.0, |s| fourier(s, beta));
        let slope = ps.loglog_slope(4.0, 64.0);
        assert!(
            (slope + beta as f64).abs() < 0.1,
            "beta {beta}: slope {slope}"
        );
    }
}

/// The cellular outputs the report measures.
const CELLULAR: [(&str, CellularReturn); 3] = [
    ("cellular-f1", CellularReturn::F1),
    ("cellular-f2-f1", CellularReturn::F2MinusF1),
    ("cellular-value", CellularReturn::Value),
];

/// Prints every measure quoted in `docs/spectra.md`
/// (`cargo test -p proctex --lib spectral_report -- --ignored --nocapture`).
#[test]
#[ignore = "report, not a check"]
fn spectral_report() {
    let row = |name: &str, ps: &PowerSpectrum| {
        let (lo, hi) = ps.main_band();
        let (oct, share) = ps.best_octave();
        println!(
            "{name:<14} peak {:7.3} | [f/2,2f) {:.3} | <f/2 {:.3} | >=f {:.3} | best octave {:.3}..{:.3} {:.3} | main band {:.3}..{:.3} aniso {:.3} | slope {:.2}",
            ps.peak_frequency(),
            ps.band_fraction(0.5, 2.0),
            ps.band_fraction(0.0, 0.5),
            ps.band_fraction(1.0, f64::INFINITY),
            oct,
            2.0 * oct,
            share,
            lo,
            hi,
            ps.anisotropy(lo, hi, SECTORS),
            ps.loglog_slope(4.0 * ps.bin_frequency(), 64.0 * ps.bin_frequency()),
        );
    };
    println!("-- band domain ({BAND_EXTENT} features); f = 1 cycle per feature");
    row("white", &spectrum(N as f64, white));
    row("value", &spectrum(BAND_EXTENT, value));
    row("perlin", &spectrum(BAND_EXTENT, perlin));
    for d in [1.0, 3.0, 10.0, 30.0] {
        row(
            &format!("sparse-{d}"),
            &spectrum(BAND_EXTENT, |s| sparse(s, d)),
        );
    }
    for (name, out) in CELLULAR {
        row(name, &spectrum(BAND_EXTENT, |s| cellular(s, out)));
    }
    println!("-- angle domain ({ANGLE_EXTENT} features)");
    for (name, out) in CELLULAR {
        row(name, &spectrum(ANGLE_EXTENT, |s| cellular(s, out)));
    }
    row("value", &spectrum(ANGLE_EXTENT, value));
    row("perlin", &spectrum(ANGLE_EXTENT, perlin));
    for d in [1.0, 3.0, 10.0, 30.0] {
        row(
            &format!("sparse-{d}"),
            &spectrum(ANGLE_EXTENT, |s| sparse(s, d)),
        );
    }
    row(
        "gabor-iso-2",
        &spectrum(ANGLE_EXTENT, |s| {
            gabor(s, 1.0, 0.5, GaborOrientation::Isotropic)
        }),
    );
    let g = spectrum(ANGLE_EXTENT, |s| {
        gabor(s, 1.0, 0.5, GaborOrientation::Fixed(0.6))
    });
    row("gabor-0.6-1", &g);
    for beta in [1.0, 2.0, 3.0] {
        row(
            &format!("fourier-b{beta}"),
            &spectrum(1.0, |s| fourier(s, beta)),
        );
    }
    let iso = spectrum(4.0, |s| gabor(s, 8.0, 2.0, GaborOrientation::Isotropic));
    let an = spectrum(4.0, |s| gabor(s, 8.0, 2.0, GaborOrientation::Fixed(0.6)));
    row("gabor-iso-8", &iso);
    row("gabor-0.6-8", &an);
    let hw = 15f64.to_radians();
    println!(
        "gabor F0=8 share within 15 deg of 0.6 rad: fixed {:.3}, isotropic {:.3}",
        an.orientation_fraction(0.6, hw, 6.0, 10.0),
        iso.orientation_fraction(0.6, hw, 6.0, 10.0)
    );
}
