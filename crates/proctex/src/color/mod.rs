//! Colour: linear RGB values, sRGB transfer functions and colour ramps.
//!
//! All colour arithmetic in proctex is in linear RGB (`glam::Vec3`); sRGB
//! encoding happens only when writing 8/16-bit images.

pub mod ramp;
pub mod srgb;

pub use srgb::{
    linear_rgb_to_srgb8, linear_to_srgb, linear_to_srgb8, srgb8_to_linear, srgb_to_linear,
};

use glam::Vec3;

/// Rec. 709 (sRGB primaries) luminance of a linear RGB colour:
/// `0.2126 r + 0.7152 g + 0.0722 b`, summed in that order. How a colour
/// texture is read as a scalar (a height, a reflectance).
///
/// ```
/// use proctex::color::luminance;
/// assert!((luminance(glam::Vec3::ONE) - 1.0).abs() <= f32::EPSILON);
/// assert_eq!(luminance(glam::Vec3::new(0.0, 1.0, 0.0)), 0.7152);
/// ```
#[inline]
#[must_use]
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn luminance_weights_sum_to_one_and_green_dominates() {
        assert!((luminance(Vec3::ONE) - 1.0).abs() <= f32::EPSILON);
        assert_eq!(luminance(Vec3::ZERO), 0.0);
        assert_eq!(luminance(Vec3::X), 0.2126);
        assert_eq!(luminance(Vec3::Z), 0.0722);
        let c = Vec3::new(0.3, 0.6, 0.1);
        assert_eq!(
            luminance(c).to_bits(),
            (0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z).to_bits()
        );
    }
}
