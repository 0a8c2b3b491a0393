//! Ready-made fractal sums of the lecture's Perlin noise, for presets.
//!
//! All use Perlin gradient noise ([`Perlin2`]/[`Perlin3`], frequency 1,
//! classic `d = 0`), lacunarity 2, gain 0.5 and random per-octave offsets.
//! Features are about one domain unit wide at octave 0: show about `[0, 4]^2`.
//!
//! [`Perlin2`]: crate::noise::perlin::Perlin2
//! [`Perlin3`]: crate::noise::perlin::Perlin3
use super::{Fractal, FractalError, FractalKind, FractalParams, Offsets, MAX_OCTAVES};
use crate::lattice::Period;
use crate::noise::perlin::{Perlin, PerlinParams};
use crate::seed::Seed;

fn perlin<const D: usize>(period: Period<D>) -> Perlin<D> {
    Perlin::new(PerlinParams {
        period,
        ..Default::default()
    })
    .expect("valid constant parameters")
}

/// A fractal sum of 2D Perlin noise with `params`.
///
/// # Errors
/// [`FractalError`] for bad parameters.
pub fn perlin2(seed: Seed, params: FractalParams) -> Result<Fractal<Perlin<2>>, FractalError> {
    Fractal::new(perlin(Period::NONE), seed, params)
}

/// A fractal sum of 3D Perlin noise with `params`.
///
/// # Errors
/// [`FractalError`] for bad parameters.
pub fn perlin3(seed: Seed, params: FractalParams) -> Result<Fractal<Perlin<3>>, FractalError> {
    Fractal::new(perlin(Period::NONE), seed, params)
}

fn kind2(kind: FractalKind, octaves: u32, seed: Seed) -> Fractal<Perlin<2>> {
    perlin2(seed, FractalParams::new(kind, octaves)).expect("valid constant parameters")
}

/// 2D fBm, 6 octaves, in `[-1, 1]` (typically within `[-0.6, 0.6]`).
#[must_use]
pub fn fbm2(seed: Seed) -> Fractal<Perlin<2>> {
    kind2(FractalKind::Fbm, 6, seed)
}

/// 2D turbulence, 6 octaves, in `[0, 1]` (typically below 0.6).
#[must_use]
pub fn turbulence2(seed: Seed) -> Fractal<Perlin<2>> {
    kind2(FractalKind::Turbulence, 6, seed)
}

/// 2D ridged multifractal, 6 octaves, ridge offset 0.7 (matched to
/// Perlin noise's typical peak), in `[0, 1]`.
#[must_use]
pub fn ridged2(seed: Seed) -> Fractal<Perlin<2>> {
    let mut params = FractalParams::ridged(6);
    params.ridge_offset = 0.7;
    perlin2(seed, params).expect("valid constant parameters")
}

/// 2D fBm, 6 octaves, tileable with period `period` domain units on both
/// axes (integer, `>= 1`; 0 is taken as 1): an image of `[0, period]^2`
/// tiles seamlessly, and `f(p + period) == f(p)` bit for bit wherever the
/// octave coordinates are exact in `f64` (e.g. pixel centres of a
/// power-of-two image).
#[must_use]
pub fn fbm2_tileable(seed: Seed, period: u32) -> Fractal<Perlin<2>> {
    let params = FractalParams::fbm(6).with_offsets(Offsets::Random);
    Fractal::new(perlin(Period::splat(period.max(1))), seed, params)
        .expect("valid constant parameters")
}

/// 3D fBm, `octaves` octaves (clamped to `1..=16`).
#[must_use]
pub fn fbm3(seed: Seed, octaves: u32) -> Fractal<Perlin<3>> {
    perlin3(seed, FractalParams::fbm(octaves.clamp(1, MAX_OCTAVES))).expect("valid parameters")
}

/// 3D turbulence, `octaves` octaves (clamped to `1..=16`).
#[must_use]
pub fn turbulence3(seed: Seed, octaves: u32) -> Fractal<Perlin<3>> {
    perlin3(
        seed,
        FractalParams::turbulence(octaves.clamp(1, MAX_OCTAVES)),
    )
    .expect("valid parameters")
}
