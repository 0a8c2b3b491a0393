//! Encoding texel tables as image files (the inverse of [`mod@super::load`]).
//!
//! PNG keeps 1 to 4 channels at 8 or 16 bits (through
//! [`crate::encode`], the one PNG writer); JPEG is 8-bit grey or RGB
//! (alpha dropped); OpenEXR stores 32-bit float RGB or RGBA (grey written
//! as equal RGB, always linear: `space` is ignored); NPY stores the linear
//! f32 values as they are (`space` ignored, nothing clamped). Integer formats clamp to `[0, 1]` (NaN -> 0) after the
//! optional sRGB encoding of the colour channels; alpha is never encoded.

use super::error::TableError;
use super::load::{BitDepth, ColorSpace, ImageFormat};
use super::texture::Texture;
use crate::color::srgb::linear_to_srgb;
use std::io::Cursor;
use std::path::Path;

/// How to store a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SaveOptions {
    /// The file format.
    pub format: ImageFormat,
    /// Channel precision (`U8`/`U16` for PNG; JPEG is always 8-bit, EXR
    /// always float).
    pub depth: BitDepth,
    /// Encode colour channels as sRGB, or store linear values.
    pub space: ColorSpace,
}

/// Encodes `tex` into the bytes of an image file. `path` names the target
/// in errors.
///
/// # Errors
/// [`TableError::Write`] when the encoder fails.
pub fn encode(tex: &Texture, opts: SaveOptions, path: &Path) -> Result<Vec<u8>, TableError> {
    let err = |message: String| TableError::Write {
        path: path.to_path_buf(),
        message,
    };
    let (w, h, ch) = (tex.width(), tex.height(), tex.channels());
    // A native-depth table is encoded from an `f32` copy (the encoders take
    // `f32` samples).
    let converted;
    let data = match tex.data() {
        Some(d) => d,
        None => {
            converted = tex.clone().to_f32();
            converted.data().unwrap_or_default()
        }
    };
    let colour = if ch == 2 || ch == 4 { ch - 1 } else { ch };
    let enc = |v: f32, c: usize| -> f32 {
        let v = if v.is_nan() { 0.0 } else { v };
        if opts.space == ColorSpace::Srgb && c < colour {
            linear_to_srgb(v)
        } else {
            v.clamp(0.0, 1.0)
        }
    };
    let mut buf = Vec::new();
    match opts.format {
        ImageFormat::Png => {
            let layout = crate::encode::Layout {
                channels: ch as u8,
                depth: if opts.depth == BitDepth::U8 { 8 } else { 16 },
                srgb: opts.space == ColorSpace::Srgb,
            };
            let mut bytes = vec![0u8; w * h * layout.bytes_per_pixel()];
            layout.encode_interleaved(data, &mut bytes);
            buf = crate::encode::png_bytes(w as u32, h as u32, layout, &bytes)
                .map_err(|e| err(e.to_string()))?;
        }
        ImageFormat::Jpeg => {
            use image::ImageEncoder;
            let keep = colour;
            let mut b = Vec::with_capacity(w * h * keep);
            for px in data.chunks_exact(ch) {
                for (c, &v) in px[..keep].iter().enumerate() {
                    b.push((enc(v, c) * 255.0 + 0.5) as u8);
                }
            }
            let color = if keep == 1 {
                image::ExtendedColorType::L8
            } else {
                image::ExtendedColorType::Rgb8
            };
            image::codecs::jpeg::JpegEncoder::new_with_quality(&mut buf, 92)
                .write_image(&b, w as u32, h as u32, color)
                .map_err(|e| err(e.to_string()))?;
        }
        ImageFormat::Npy => buf = super::load::npy_bytes(tex),
        ImageFormat::Exr => {
            use exr::prelude::*;
            let px = |x: usize, y: usize| {
                let v = tex.texel(x, y);
                match ch {
                    1 => (v.x, v.x, v.x, 1.0),
                    2 => (v.x, v.x, v.x, v.y),
                    3 => (v.x, v.y, v.z, 1.0),
                    _ => (v.x, v.y, v.z, v.w),
                }
            };
            let mut cur = Cursor::new(Vec::new());
            let res = if ch == 2 || ch == 4 {
                Image::from_channels((w, h), SpecificChannels::rgba(|Vec2(x, y)| px(x, y)))
                    .write()
                    .to_buffered(&mut cur)
            } else {
                Image::from_channels(
                    (w, h),
                    SpecificChannels::rgb(|Vec2(x, y)| {
                        let (r, g, b, _) = px(x, y);
                        (r, g, b)
                    }),
                )
                .write()
                .to_buffered(&mut cur)
            };
            res.map_err(|e| err(e.to_string()))?;
            buf = cur.into_inner();
        }
    }
    Ok(buf)
}

/// Encodes and writes `tex` to `path` (not atomic; the CLI writes through
/// a temporary file).
///
/// # Errors
/// [`TableError::Write`].
pub fn save(tex: &Texture, opts: SaveOptions, path: &Path) -> Result<(), TableError> {
    let bytes = encode(tex, opts, path)?;
    std::fs::write(path, bytes).map_err(|e| TableError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::load::decode;
    use glam::Vec4;

    fn table(ch: usize) -> Texture {
        Texture::from_fn(5, 3, ch, |x, y| {
            Vec4::new(x as f32 / 4.0, y as f32 / 2.0, 0.25, 0.5)
        })
        .unwrap()
    }

    #[test]
    fn round_trips_keep_channels_and_depth() {
        let p = Path::new("t");
        for ch in 1..=4 {
            let t = table(ch);
            for (format, depth, tol) in [
                (ImageFormat::Png, BitDepth::U8, 4e-3),
                (ImageFormat::Png, BitDepth::U16, 2e-5),
                (ImageFormat::Exr, BitDepth::F32, 0.0),
            ] {
                for space in [ColorSpace::Srgb, ColorSpace::Linear] {
                    let opts = SaveOptions {
                        format,
                        depth,
                        space,
                    };
                    let bytes = encode(&t, opts, p).unwrap();
                    let back = decode(&bytes, format, Some(space), p).unwrap();
                    assert_eq!(back.depth, depth);
                    let want_ch = if format == ImageFormat::Exr {
                        if ch % 2 == 0 {
                            4
                        } else {
                            3
                        }
                    } else {
                        ch
                    };
                    assert_eq!(back.texture.channels(), want_ch, "{format:?} {ch}");
                    for y in 0..3 {
                        for x in 0..5 {
                            let a = t.texel_rgba(x, y);
                            let b = back.texture.texel_rgba(x, y);
                            assert!(
                                (a - b).abs().max_element() <= tol,
                                "{format:?} {depth:?} {space:?} ch={ch} {a} {b}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn jpeg_round_trip_is_close() {
        let t = table(3);
        let opts = SaveOptions {
            format: ImageFormat::Jpeg,
            depth: BitDepth::U8,
            space: ColorSpace::Srgb,
        };
        let bytes = encode(&t, opts, Path::new("t.jpg")).unwrap();
        let back = decode(&bytes, ImageFormat::Jpeg, None, Path::new("t.jpg")).unwrap();
        assert_eq!(back.texture.channels(), 3);
        let err = (0..5)
            .map(|x| {
                (t.texel(x, 1) - back.texture.texel(x, 1))
                    .abs()
                    .max_element()
            })
            .fold(0.0f32, f32::max);
        assert!(err < 0.08, "{err}");
    }
}
