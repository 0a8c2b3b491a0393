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
//!
//! # Storage
//! A table holds `f32` samples, or, for an image whose `f32` form would be
//! large ([`super::load`] decides), its file's 8- or 16-bit integers with
//! one lookup table per channel (integer -> the `f32` the decoder would
//! have stored, sRGB decoding included): a quarter or half of the memory,
//! and every read gives **the same `f32` bits** as the `f32` table would
//! (tested). [`Texture::depth`] says which; [`Texture::data`] is the `f32`
//! slice of an `f32` table.

use super::error::TableError;
use super::load::BitDepth;
use glam::Vec4;

/// Largest accepted side of a table, in texels.
pub const MAX_SIDE: usize = 32_768;
/// Largest accepted texel count (2^28: a 4-channel f32 table of this size
/// is 4 GiB).
pub const MAX_TEXELS: usize = 1 << 28;

/// A row-major grid of texels with 1 to 4 interleaved channels, read as
/// `f32` (see the module docs for native-depth storage).
///
/// Channel meaning: 1 = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA.
#[derive(Clone, Debug)]
pub struct Texture {
    width: usize,
    height: usize,
    channels: usize,
    store: Store,
}

/// The samples of a table.
#[derive(Clone, Debug)]
pub(crate) enum Store {
    /// `f32` samples.
    F32(Vec<f32>),
    /// 8-bit samples; channel `c`'s value `v` reads `lut[c * 256 + v]`.
    U8 { data: Vec<u8>, lut: Vec<f32> },
    /// 16-bit samples; channel `c`'s value `v` reads `lut[c * 65536 + v]`.
    U16 { data: Vec<u16>, lut: Vec<f32> },
}

/// Read access to a table's samples, whatever the storage: kernels are
/// written once over it and monomorphised per storage.
pub(crate) trait Samples: Sync {
    /// Texel of `C` channels starting at sample `o` (unused lanes 0).
    fn texel<const C: usize>(&self, o: usize) -> Vec4;
}

impl Samples for [f32] {
    #[inline(always)]
    fn texel<const C: usize>(&self, o: usize) -> Vec4 {
        let mut v = [0.0f32; 4];
        v[..C].copy_from_slice(&self[o..o + C]);
        Vec4::from_array(v)
    }
}

/// Integer samples with their per-channel lookup table (`K` entries a
/// channel).
pub(crate) struct Native<'a, T, const K: usize> {
    pub data: &'a [T],
    pub lut: &'a [f32],
}

impl<T: Copy + Into<usize> + Sync, const K: usize> Samples for Native<'_, T, K> {
    #[inline(always)]
    fn texel<const C: usize>(&self, o: usize) -> Vec4 {
        let t = &self.data[o..o + C];
        let mut v = [0.0f32; 4];
        for c in 0..C {
            v[c] = self.lut[c * K + t[c].into()];
        }
        Vec4::from_array(v)
    }
}

impl PartialEq for Texture {
    /// Same size, channels and sample values (compared as `f32` with `==`,
    /// like the derived comparison of `f32` tables before, whatever the
    /// storage).
    fn eq(&self, other: &Self) -> bool {
        (self.width, self.height, self.channels) == (other.width, other.height, other.channels)
            && (0..self.store_len()).all(|i| self.sample(i) == other.sample(i))
    }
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
        Texture::with_store(width, height, channels, Store::F32(data))
    }

    /// A table of any storage: `f32` samples, or integer samples
    /// ([`Store::U8`] / [`Store::U16`]) read through their lookup table
    /// (`channels` tables of `2^bits` entries, channel after channel).
    ///
    /// # Errors
    /// As [`Texture::new`].
    pub(crate) fn with_store(
        width: usize,
        height: usize,
        channels: usize,
        store: Store,
    ) -> Result<Self, TableError> {
        if !(1..=4).contains(&channels) {
            return Err(TableError::Channels { channels });
        }
        check_size("table", width, height)?;
        let expected = width * height * channels;
        let (found, lut, k) = match &store {
            Store::F32(d) => (d.len(), 0, 0),
            Store::U8 { data, lut } => (data.len(), lut.len(), 256),
            Store::U16 { data, lut } => (data.len(), lut.len(), 65536),
        };
        if found != expected {
            return Err(TableError::BufferSize {
                found,
                expected,
                width,
                height,
                channels,
            });
        }
        assert_eq!(lut, k * channels, "one lookup table a channel");
        Ok(Texture {
            width,
            height,
            channels,
            store,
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

    /// The interleaved row-major `f32` samples, or `None` for a table kept
    /// at its image's 8- or 16-bit depth (read it with [`Texture::texel`],
    /// [`Texture::sample`], or convert it with [`Texture::to_f32`]).
    #[must_use]
    pub fn data(&self) -> Option<&[f32]> {
        match &self.store {
            Store::F32(d) => Some(d),
            _ => None,
        }
    }

    /// Mutable access to the interleaved `f32` samples (a native-depth
    /// table is converted to `f32` first: same values, four bytes a sample).
    pub fn data_mut(&mut self) -> &mut [f32] {
        if !matches!(self.store, Store::F32(_)) {
            let data = (0..self.store_len()).map(|i| self.sample(i)).collect();
            self.store = Store::F32(data);
        }
        match &mut self.store {
            Store::F32(d) => d,
            _ => unreachable!("converted above"),
        }
    }

    /// The same table with `f32` storage.
    #[must_use]
    pub fn to_f32(mut self) -> Self {
        self.data_mut();
        self
    }

    /// How the samples are stored: [`BitDepth::F32`], or the image's
    /// [`BitDepth::U8`] / [`BitDepth::U16`] for a native-depth table.
    #[must_use]
    pub fn depth(&self) -> BitDepth {
        match self.store {
            Store::F32(_) => BitDepth::F32,
            Store::U8 { .. } => BitDepth::U8,
            Store::U16 { .. } => BitDepth::U16,
        }
    }

    /// Bytes the samples take (lookup tables included).
    #[must_use]
    pub fn bytes(&self) -> usize {
        match &self.store {
            Store::F32(d) => d.len() * 4,
            Store::U8 { data, lut } => data.len() + lut.len() * 4,
            Store::U16 { data, lut } => data.len() * 2 + lut.len() * 4,
        }
    }

    /// Number of samples (`width * height * channels`).
    fn store_len(&self) -> usize {
        self.width * self.height * self.channels
    }

    /// Sample `i` of the interleaved row-major layout, as `f32`.
    ///
    /// # Panics
    /// If `i >= width * height * channels`.
    #[inline]
    #[must_use]
    pub fn sample(&self, i: usize) -> f32 {
        match &self.store {
            Store::F32(d) => d[i],
            Store::U8 { data, lut } => lut[(i % self.channels) * 256 + usize::from(data[i])],
            Store::U16 { data, lut } => lut[(i % self.channels) * 65536 + usize::from(data[i])],
        }
    }

    /// Copies samples `start..start + out.len()` (starting on a texel) to
    /// `out` as `f32`.
    ///
    /// # Panics
    /// If the range is past the table.
    pub fn samples_into(&self, start: usize, out: &mut [f32]) {
        match &self.store {
            Store::F32(d) => out.copy_from_slice(&d[start..start + out.len()]),
            _ => {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = self.sample(start + k);
                }
            }
        }
    }

    /// The samples' storage (the kernels match on it with
    /// [`on_samples!`](crate::table::texture::on_samples)).
    #[inline(always)]
    pub(crate) fn store(&self) -> &Store {
        &self.store
    }

    /// Mutable storage (the decoder rewrites lookup tables for sRGB).
    pub(crate) fn store_mut(&mut self) -> &mut Store {
        &mut self.store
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
        match &self.store {
            Store::F32(d) => v[..self.channels].copy_from_slice(&d[i..i + self.channels]),
            _ => {
                for (c, o) in v[..self.channels].iter_mut().enumerate() {
                    *o = self.sample(i + c);
                }
            }
        }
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

/// `on_samples!(tex, |s| body)`: `body` with `s` bound to `tex`'s samples
/// behind the [`Samples`] interface of their storage (the body is
/// monomorphised per storage; the `f32` one is today's code).
macro_rules! on_samples {
    ($tex:expr, |$s:ident| $body:expr) => {
        match $tex.store() {
            $crate::table::texture::Store::F32(d) => {
                let $s: &[f32] = d.as_slice();
                $body
            }
            $crate::table::texture::Store::U8 { data, lut } => {
                let $s = &$crate::table::texture::Native::<u8, 256> { data, lut };
                $body
            }
            $crate::table::texture::Store::U16 { data, lut } => {
                let $s = &$crate::table::texture::Native::<u16, 65536> { data, lut };
                $body
            }
        }
    };
}
pub(crate) use on_samples;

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
        let data = t.data().unwrap();
        assert_eq!(data.len(), 12);
        assert_eq!(t.texel(2, 1), Vec4::new(2.0, 1.0, 0.0, 0.0));
        assert_eq!(&data[..4], &[0.0, 0.0, 1.0, 0.0]);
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
