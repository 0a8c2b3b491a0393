//! The parameters of a fractal sum: shape, octaves, frequency ratios,
//! offsets, and their ranges.

use crate::param::{Range, RangeError};
use glam::DVec3;

/// The largest number of octaves a [`super::Fractal`] accepts.
pub const MAX_OCTAVES: u32 = 16;

/// The shape of the fractal sum (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum FractalKind {
    /// Signed sum (fractional Brownian motion). Range `[-1, 1]`.
    #[default]
    Fbm,
    /// Sum of absolute values (Perlin's turbulence). Range `[0, 1]`.
    Turbulence,
    /// Musgrave's ridged multifractal. Range `[0, 1]`.
    Ridged,
    /// FastNoise2's ping-pong fractal: each octave folds `(n + 1) s`
    /// (`s` = [`FractalParams::ping_pong_strength`]) back and forth into
    /// `[0, 1]` by a triangle wave and contributes it remapped to
    /// `[-1, 1]`: banded, terraced contours. Range `[-1, 1]`.
    PingPong,
}

/// Per-octave shifts of the octave coordinates.
#[derive(Clone, Debug, PartialEq, Default)]
#[non_exhaustive]
pub enum Offsets {
    /// No shifts. Gradient noises are then 0 at every point where all octave
    /// lattices meet (integer points for lacunarity 2), which can show.
    Zero,
    /// Pseudo-random shifts derived from the seed, per axis in `[0, 256)` and
    /// multiples of 1/256 (exact in `f64`, so periodic sums stay bit-exact).
    /// Every octave is shifted, octave 0 included, so different seeds do
    /// not share a lattice (whose zeros would correlate turbulence and
    /// ridged sums of different seeds) and no two octaves share lattice
    /// lines.
    #[default]
    Random,
    /// Explicit shifts, one per octave (at least [`FractalParams::octaves`]
    /// entries; a 2D field uses `x, y`). Finite values only.
    Custom(Vec<DVec3>),
}

/// Parameters of a fractal sum.
///
/// Defaults: fBm, 6 octaves, base frequency 1, lacunarity 2, gain 0.5,
/// random offsets, ridge offset 1, ridge weight 2, ping-pong strength 2.
#[derive(Clone, Debug, PartialEq)]
pub struct FractalParams {
    /// fBm, turbulence or ridged.
    pub kind: FractalKind,
    /// Number of octaves, `1..=16` ([`MAX_OCTAVES`]).
    pub octaves: u32,
    /// Frequency of octave 0 (`f_0`), finite and `> 0`. Integer values keep
    /// periodic base noises periodic.
    pub frequency: f64,
    /// Lacunarity `F`: frequency ratio between octaves, in `(1, 16]`.
    /// Sensible: 2 (or about 1.9-2.1 to hide lattice alignment; integers keep
    /// periodic base noises periodic).
    pub lacunarity: f64,
    /// Gain `1/A`: amplitude ratio between octaves, in `(0, 1]`. 0.5 gives
    /// classic 1/f noise; larger is rougher.
    pub gain: f32,
    /// Per-octave coordinate shifts.
    pub offsets: Offsets,
    /// Ridged only: the offset `o` in `max(o - |n|, 0)`, in `[0.1, 2]`; the
    /// ridges are sharpest when `o` is about the base noise's typical peak
    /// `|n|` (1 for a noise spread over `[-1, 1]`, ~0.7 for Perlin noise).
    pub ridge_offset: f32,
    /// Ridged only: Musgrave's gain `g` feeding each octave's signal into the
    /// next octave's weight, in `[0, 8]`; 2 is his suggestion.
    pub ridge_weight: f32,
    /// Ping-pong only: the strength `s` scaling `n + 1` before the fold,
    /// in `(0, 16]`; FastNoise2's default 2 gives two bands per unit of
    /// noise, larger values more.
    pub ping_pong_strength: f32,
}

impl FractalParams {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        kind: FractalKind::Fbm,
        octaves: 6,
        frequency: 1.0,
        lacunarity: 2.0,
        gain: 0.5,
        offsets: Offsets::Random,
        ridge_offset: 1.0,
        ridge_weight: 2.0,
        ping_pong_strength: 2.0,
    };
}

impl Default for FractalParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl FractalParams {
    /// Default parameters for `kind` with `octaves` octaves.
    #[must_use]
    pub fn new(kind: FractalKind, octaves: u32) -> Self {
        FractalParams {
            kind,
            octaves,
            ..Default::default()
        }
    }

    /// fBm with `octaves` octaves and the other defaults.
    #[must_use]
    pub fn fbm(octaves: u32) -> Self {
        Self::new(FractalKind::Fbm, octaves)
    }

    /// Turbulence with `octaves` octaves and the other defaults.
    #[must_use]
    pub fn turbulence(octaves: u32) -> Self {
        Self::new(FractalKind::Turbulence, octaves)
    }

    /// Ridged multifractal with `octaves` octaves and the other defaults.
    #[must_use]
    pub fn ridged(octaves: u32) -> Self {
        Self::new(FractalKind::Ridged, octaves)
    }

    /// The same parameters with another base frequency.
    #[must_use]
    pub fn with_frequency(mut self, frequency: f64) -> Self {
        self.frequency = frequency;
        self
    }

    /// The same parameters with other offsets.
    #[must_use]
    pub fn with_offsets(mut self, offsets: Offsets) -> Self {
        self.offsets = offsets;
        self
    }

    /// The same parameters with another lacunarity.
    #[must_use]
    pub fn with_lacunarity(mut self, lacunarity: f64) -> Self {
        self.lacunarity = lacunarity;
        self
    }

    /// The same parameters with another gain.
    #[must_use]
    pub fn with_gain(mut self, gain: f32) -> Self {
        self.gain = gain;
        self
    }

    /// The range of [`FractalParams::octaves`]: `1..=16` ([`MAX_OCTAVES`]).
    pub const OCTAVES: Range = Range::closed(1.0, MAX_OCTAVES as f64);
    /// The range of [`FractalParams::frequency`]: finite and positive.
    pub const FREQUENCY: Range = Range::positive();
    /// The range of [`FractalParams::lacunarity`]: `(1, 16]`.
    pub const LACUNARITY: Range = Range::open_closed(1.0, 16.0);
    /// The range of [`FractalParams::gain`]: `(0, 1]`.
    pub const GAIN: Range = Range::open_closed(0.0, 1.0);
    /// The range of [`FractalParams::ridge_offset`]: `[0.1, 2]`.
    pub const RIDGE_OFFSET: Range = Range::closed(0.1, 2.0);
    /// The range of [`FractalParams::ridge_weight`]: `[0, 8]`.
    pub const RIDGE_WEIGHT: Range = Range::closed(0.0, 8.0);
    /// The range of [`FractalParams::ping_pong_strength`]: `(0, 16]`.
    pub const PING_PONG_STRENGTH: Range = Range::open_closed(0.0, 16.0);

    /// Checks every parameter against its documented range.
    ///
    /// # Errors
    /// The first parameter out of range, as a [`FractalError`].
    pub fn validate(&self) -> Result<(), FractalError> {
        Self::OCTAVES.check("octaves", f64::from(self.octaves))?;
        Self::FREQUENCY.check("frequency", self.frequency)?;
        Self::LACUNARITY.check("lacunarity", self.lacunarity)?;
        Self::GAIN.check("gain", f64::from(self.gain))?;
        Self::RIDGE_OFFSET.check("ridge_offset", f64::from(self.ridge_offset))?;
        Self::RIDGE_WEIGHT.check("ridge_weight", f64::from(self.ridge_weight))?;
        Self::PING_PONG_STRENGTH.check("ping_pong_strength", f64::from(self.ping_pong_strength))?;
        if let Offsets::Custom(v) = &self.offsets {
            if v.len() < self.octaves as usize {
                return Err(FractalError::TooFewOffsets {
                    given: v.len(),
                    octaves: self.octaves,
                });
            }
            if let Some(i) = v.iter().position(|o| !o.is_finite()) {
                return Err(FractalError::NonFiniteOffset(i));
            }
        }
        Ok(())
    }
}

/// A fractal-sum parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FractalError {
    /// A numeric parameter is outside its range (see the `FractalParams`
    /// range constants).
    #[error(transparent)]
    Range(#[from] RangeError),
    /// Custom offsets need one entry per octave.
    #[error("offsets: {given} given, need one per octave ({octaves})")]
    TooFewOffsets {
        /// Number of offsets given.
        given: usize,
        /// Number of octaves.
        octaves: u32,
    },
    /// A custom offset is NaN or infinite.
    #[error("offsets[{0}] is not finite")]
    NonFiniteOffset(usize),
}
