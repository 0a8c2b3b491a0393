//! The parameters of a domain warp, their ranges and defaults.

use crate::fractal::FractalParams;
use crate::param::{Range, RangeError};

/// How the octaves of a [`super::FractalWarp`] combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum WarpMode {
    /// Each octave displaces the point the previous octaves already
    /// displaced: `x_{i+1} = x_i + d_i(x_i)` (FastNoise2's
    /// DomainWarpFractalProgressive). Swirlier: fine octaves follow the
    /// coarse ones' flow.
    #[default]
    Progressive,
    /// Every octave displaces the original point and the displacements add:
    /// `p + sum_i d_i(p)` (FastNoise2's DomainWarpFractalIndependent): a
    /// displacement by a vector fBm.
    Independent,
}

/// Parameters of a [`super::FractalWarp`]: `octaves` vector-noise octaves
/// at frequencies `frequency * lacunarity^i`, amplitudes proportional to
/// `gain^i` and normalised so that they sum to `amplitude`.
///
/// Defaults: progressive, amplitude 0.5, frequency 1, 1 octave (a single
/// gradient warp), lacunarity 2, gain 0.5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WarpParams {
    /// How octaves combine (irrelevant for one octave).
    pub mode: WarpMode,
    /// Largest displacement per axis, in domain units, `[0, 1e6]`
    /// ([`WarpParams::AMPLITUDE`]): for a basis in `[-1, 1]` every
    /// coordinate moves by at most this much. About one feature size
    /// (`1 / frequency`) gives strong but readable swirls.
    pub amplitude: f64,
    /// Frequency of octave 0 (cells of the displacement noise per domain
    /// unit), finite and `> 0`. Integers keep periodic bases periodic.
    pub frequency: f64,
    /// Number of octaves, `1..=16` (as [`FractalParams::OCTAVES`]).
    pub octaves: u32,
    /// Frequency ratio between octaves, `(1, 16]`; integers keep periodic
    /// bases periodic.
    pub lacunarity: f64,
    /// Amplitude ratio between octaves, `(0, 1]`.
    pub gain: f64,
}

impl WarpParams {
    /// The defaults ([`Default::default`] returns them), a constant so that
    /// the description format's node specs read them.
    pub const DEFAULT: Self = Self {
        mode: WarpMode::Progressive,
        amplitude: 0.5,
        frequency: 1.0,
        octaves: 1,
        lacunarity: 2.0,
        gain: 0.5,
    };

    /// The defaults of a fractal warp: [`WarpParams::DEFAULT`] with 4
    /// octaves.
    pub const FRACTAL: Self = Self {
        octaves: 4,
        ..Self::DEFAULT
    };

    /// The range of [`WarpParams::amplitude`]: `[0, 1e6]`. The bound keeps
    /// the 2^-32 rounding of displacements exact (`1e6 * 2^32 < 2^53`).
    pub const AMPLITUDE: Range = Range::closed(0.0, 1e6);
    /// The range of [`WarpParams::frequency`]: finite and positive.
    pub const FREQUENCY: Range = Range::positive();
    /// The range of [`WarpParams::octaves`] (that of fractal sums).
    pub const OCTAVES: Range = FractalParams::OCTAVES;
    /// The range of [`WarpParams::lacunarity`] (that of fractal sums).
    pub const LACUNARITY: Range = FractalParams::LACUNARITY;
    /// The range of [`WarpParams::gain`] (that of fractal sums).
    pub const GAIN: Range = FractalParams::GAIN;

    /// One octave (a plain gradient warp) of `amplitude` at `frequency`.
    #[must_use]
    pub fn single(amplitude: f64, frequency: f64) -> Self {
        WarpParams {
            amplitude,
            frequency,
            ..Self::DEFAULT
        }
    }

    /// `octaves` octaves combined by `mode`, other parameters default.
    #[must_use]
    pub fn fractal(mode: WarpMode, octaves: u32) -> Self {
        WarpParams {
            mode,
            octaves,
            ..Self::DEFAULT
        }
    }

    /// Checks every parameter against its documented range.
    ///
    /// # Errors
    /// The first parameter out of range, as a [`RangeError`].
    pub fn validate(&self) -> Result<(), RangeError> {
        Self::AMPLITUDE.check("amplitude", self.amplitude)?;
        Self::FREQUENCY.check("frequency", self.frequency)?;
        Self::OCTAVES.check("octaves", f64::from(self.octaves))?;
        Self::LACUNARITY.check("lacunarity", self.lacunarity)?;
        Self::GAIN.check("gain", self.gain)?;
        Ok(())
    }
}

impl Default for WarpParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Parameters of a [`super::NestedWarp`], Quilez's
/// `p + a * fbm(p + b * fbm(p))` (both `fbm`s vector valued, independent
/// fractal sums with the shared `frequency`, `octaves`, `lacunarity` and
/// `gain`).
///
/// Defaults: `a = b = 1`, frequency 1, 4 octaves, lacunarity 2, gain 0.5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NestedParams {
    /// Outer displacement scale `a` (domain units), range as
    /// [`WarpParams::AMPLITUDE`].
    pub a: f64,
    /// Inner displacement scale `b` (domain units), range as
    /// [`WarpParams::AMPLITUDE`].
    pub b: f64,
    /// Frequency of octave 0 of both vector fBms.
    pub frequency: f64,
    /// Octaves of both vector fBms.
    pub octaves: u32,
    /// Frequency ratio between octaves.
    pub lacunarity: f64,
    /// Amplitude ratio between octaves.
    pub gain: f64,
}

impl NestedParams {
    /// The defaults.
    pub const DEFAULT: Self = Self {
        a: 1.0,
        b: 1.0,
        frequency: 1.0,
        octaves: 4,
        lacunarity: 2.0,
        gain: 0.5,
    };

    /// The independent fractal warp of one level with amplitude `amp`.
    pub(super) fn level(&self, amp: f64) -> WarpParams {
        WarpParams {
            mode: WarpMode::Independent,
            amplitude: amp,
            frequency: self.frequency,
            octaves: self.octaves,
            lacunarity: self.lacunarity,
            gain: self.gain,
        }
    }

    /// Checks every parameter against its documented range (`a` and `b`
    /// against [`WarpParams::AMPLITUDE`]).
    ///
    /// # Errors
    /// The first parameter out of range, as a [`RangeError`].
    pub fn validate(&self) -> Result<(), RangeError> {
        WarpParams::AMPLITUDE.check("a", self.a)?;
        WarpParams::AMPLITUDE.check("b", self.b)?;
        self.level(0.0).validate()
    }
}

impl Default for NestedParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}
