//! Colour: linear RGB values, sRGB transfer functions and colour ramps.
//!
//! All colour arithmetic in proctex is in linear RGB (`glam::Vec3`); sRGB
//! encoding happens only when writing 8/16-bit images.

pub mod ramp;
pub mod srgb;

pub use srgb::{linear_to_srgb, linear_to_srgb8, srgb8_to_linear, srgb_to_linear};
