//! Colour: linear RGB values, sRGB transfer functions and colour ramps.
//!
//! All colour arithmetic in proctex is in linear RGB (`glam::Vec3`); sRGB
//! encoding happens only when writing 8/16-bit images.

pub mod ramp;
pub mod srgb;

pub use srgb::{linear_to_srgb, linear_to_srgb8, srgb8_to_linear, srgb_to_linear};

use glam::Vec3;

/// The Rec. 709 luminance of a linear colour, `0.2126 r + 0.7152 g +
/// 0.0722 b`: the grey a colour becomes wherever proctex needs a scalar
/// (a colour output baked to a one-channel file, the `luminance` node,
/// spectra of colour textures, bump from a colour texture).
#[inline]
#[must_use]
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}
