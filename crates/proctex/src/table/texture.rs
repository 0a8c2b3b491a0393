//! The texel table: a `width x height` grid of 1 to 4 `f32` channels.
//!
//! # Texel-centre convention
//! Texel `i` covers the interval `[i, i + 1)` of *texel coordinates*; its
//! centre is at `i + 0.5`. Texture coordinates `u, v` in `[0, 1)` map to
//! texel coordinates `x = u * width`, `y = v * height`. Row 0 is the top of
//! the image (`v = 0`), matching [`crate::raster`] where `y` grows downward.
//!
//! Values are linear (colour decoded from sRGB where the file was sRGB, see
//! [`mod@super::load`]); the table stores whatever the producer put in, HDR
//! included.

use super::error::TableError;
use glam::Vec4;

/// Largest accepted side of a table, in texels.
pub const MAX_SIDE: usize = 32_768;
/// Largest accepted texel count (2^28: a 4-channel f32 table of this size
/// is 4 GiB).
pub const MAX_TEXELS: usize = 1 << 28;

/// A row-major grid of texels with 1 to 4 interleaved `f32` channels.
///
/// Channel meaning: 1 = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    width: usize,
    height: usize,
    channels: usize,
    data: Vec<f32>,
}

/// Checks a table size against the limits; `name` is used in the message.
///
/// # Errors
/// [`TableError::ZeroSize`] or [`TableError::TooLarge`].
pub fn check_size(name: &str, width: usize, height: usize) -> Result<(), TableError> {
    if width == 0 || height == 0 {
        return Err(TableError::ZeroSize {
            name: name.to_owned(),
            width,
            height,
        });
    }
    if width > MAX_SIDE || height > MAX_SIDE || width.saturating_mul(height) > MAX_TEXELS {
        return Err(TableError::TooLarge {
            name: name.to_owned(),
            width,
            height,
            max_side: MAX_SIDE,
            max_texels: MAX_TEXELS,
        });
    }
    Ok(())
}

impl Texture {
    /// A table from interleaved row-major data (`data.len() == width *
    /// height * channels`).
    ///
    /// # Errors
    /// [`TableError::Channels`] unless `1 <= channels <= 4`;
    /// [`TableError::ZeroSize`] / [`TableError::TooLarge`] for a bad size;
    /// [`TableError::BufferSize`] when `data` has the wrong length.
    pub fn new(
        width: usize,
        height: usize,
        channels: usize,
        data: Vec<f32>,
    ) -> Result<Self, TableError> {
        if !(1..=4).contains(&channels) {
            return Err(TableError::Channels { channels });
        }
        check_size("table", width, height)?;
        let expected = width * height * channels;
        if data.len() != expected {
            return Err(TableError::BufferSize {
                found: data.len(),
                expected,
                width,
                height,
                channels,
            });
        }
        Ok(Texture {
            width,
            height,
            channels,
            data,
        })
    }

    /// A table whose texel `(x, y)` is `f(x, y)` (only the first `channels`
    /// components are kept).
    ///
    /// # Errors
    /// As [`Texture::new`].
    pub fn from_fn(
        width: usize,
        height: usize,
        channels: usize,
        mut f: impl FnMut(usize, usize) -> Vec4,
    ) -> Result<Self, TableError> {
        if !(1..=4).contains(&channels) {
            return Err(TableError::Channels { channels });
        }
        check_size("table", width, height)?;
        let mut data = Vec::with_capacity(width * height * channels);
        for y in 0..height {
            for x in 0..width {
                let v = f(x, y).to_array();
                data.extend_from_slice(&v[..channels]);
            }
        }
        Texture::new(width, height, channels, data)
    }

    /// A single-channel table from row-major values.
    ///
    /// # Errors
    /// As [`Texture::new`].
    pub fn from_grey(width: usize, height: usize, data: Vec<f32>) -> Result<Self, TableError> {
        Texture::new(width, height, 1, data)
    }

    /// Width in texels.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in texels.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// Channels per texel (1 to 4).
    #[must_use]
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// The interleaved row-major texel values.
    #[must_use]
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// Mutable access to the interleaved texel values.
    pub fn data_mut(&mut self) -> &mut [f32] {
        &mut self.data
    }

    /// Texel `(x, y)` as a `Vec4`, unused channels 0 (a grey texel `g` reads
    /// `(g, 0, 0, 0)`; see [`Texture::texel_rgba`] for display).
    ///
    /// # Panics
    /// If `x >= width` or `y >= height`.
    #[inline]
    #[must_use]
    pub fn texel(&self, x: usize, y: usize) -> Vec4 {
        assert!(x < self.width && y < self.height, "texel out of range");
        let i = (y * self.width + x) * self.channels;
        let mut v = [0.0f32; 4];
        v[..self.channels].copy_from_slice(&self.data[i..i + self.channels]);
        Vec4::from_array(v)
    }

    /// Texel `(x, y)` expanded to RGBA for display: grey `g` becomes
    /// `(g, g, g, 1)`, grey+alpha `(g, g, g, a)`, RGB gets alpha 1.
    ///
    /// # Panics
    /// If `x >= width` or `y >= height`.
    #[must_use]
    pub fn texel_rgba(&self, x: usize, y: usize) -> Vec4 {
        expand_rgba(self.texel(x, y), self.channels)
    }
}

/// Expands a `channels`-channel value (unused components ignored) to RGBA:
/// grey `g` -> `(g, g, g, 1)`, grey+alpha -> `(g, g, g, a)`, RGB -> alpha 1.
#[inline]
#[must_use]
pub fn expand_rgba(v: Vec4, channels: usize) -> Vec4 {
    match channels {
        1 => Vec4::new(v.x, v.x, v.x, 1.0),
        2 => Vec4::new(v.x, v.x, v.x, v.y),
        3 => v.truncate().extend(1.0),
        _ => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_row_major_interleaved() {
        let t = Texture::from_fn(3, 2, 2, |x, y| Vec4::new(x as f32, y as f32, 9.0, 9.0)).unwrap();
        assert_eq!(t.data().len(), 12);
        assert_eq!(t.texel(2, 1), Vec4::new(2.0, 1.0, 0.0, 0.0));
        assert_eq!(&t.data()[..4], &[0.0, 0.0, 1.0, 0.0]);
        assert_eq!(t.texel_rgba(2, 1), Vec4::new(2.0, 2.0, 2.0, 1.0));
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(matches!(
            Texture::new(0, 4, 1, vec![]),
            Err(TableError::ZeroSize { .. })
        ));
        assert!(matches!(
            Texture::new(MAX_SIDE + 1, 1, 1, vec![]),
            Err(TableError::TooLarge { .. })
        ));
        assert!(matches!(
            Texture::new(2, 2, 5, vec![0.0; 20]),
            Err(TableError::Channels { channels: 5 })
        ));
        let e = Texture::new(2, 2, 1, vec![0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("expected 4"), "{e}");
    }
}
