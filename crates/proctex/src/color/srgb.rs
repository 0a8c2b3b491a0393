//! The sRGB transfer function (IEC 61966-2-1), exact piecewise form.

/// Encodes a linear value in `[0, 1]` to sRGB in `[0, 1]`. Values outside are
/// clamped; NaN maps to 0.
#[must_use]
pub fn linear_to_srgb(x: f32) -> f32 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// Decodes an sRGB value in `[0, 1]` to linear. Values outside are clamped;
/// NaN maps to 0.
#[must_use]
pub fn srgb_to_linear(x: f32) -> f32 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    if x <= 0.040_45 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// Encodes linear `[0, 1]` to an 8-bit sRGB code (rounded to nearest).
#[must_use]
pub fn linear_to_srgb8(x: f32) -> u8 {
    (linear_to_srgb(x) * 255.0 + 0.5) as u8
}

/// Encodes linear RGB pixels as 8-bit sRGB bytes, `RGBRGB...` (each channel
/// as [`linear_to_srgb8`]: clamped to `[0, 1]`, NaN to 0).
#[must_use]
pub fn linear_rgb_to_srgb8(pixels: &[glam::Vec3]) -> Vec<u8> {
    pixels
        .iter()
        .flat_map(|c| {
            [
                linear_to_srgb8(c.x),
                linear_to_srgb8(c.y),
                linear_to_srgb8(c.z),
            ]
        })
        .collect()
}

/// Decodes an 8-bit sRGB code to linear.
#[must_use]
pub fn srgb8_to_linear(c: u8) -> f32 {
    srgb_to_linear(c as f32 / 255.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        // Linear 0.5 is sRGB 188 (0.7354).
        assert_eq!(linear_to_srgb8(0.5), 188);
        assert_eq!(linear_to_srgb8(f32::NAN), 0);
    }

    #[test]
    fn round_trip_all_codes() {
        for c in 0..=255u8 {
            assert_eq!(linear_to_srgb8(srgb8_to_linear(c)), c);
        }
    }
}
