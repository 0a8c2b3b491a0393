//! Loading image files into texel tables: PNG (8 and 16 bit), JPEG and
//! OpenEXR; grey, grey+alpha, RGB and RGBA.
//!
//! # Colour space
//! Tables hold linear values. [`ColorSpace::Srgb`] decodes the colour
//! channels with the sRGB transfer function (alpha is always linear);
//! [`ColorSpace::Linear`] takes the stored values as they are, scaled to
//! `[0, 1]` (for data textures: height maps, masks, normal maps, which are
//! not colour). With `None` ("auto") PNG and JPEG are sRGB. OpenEXR is
//! always linear (its values are scene-referred floats by definition); a
//! forced space is ignored for it.
//!
//! # Errors
//! A missing or unreadable file, an unsupported extension, bytes that do
//! not decode as the named format (corrupt, truncated, another kind of
//! file), and sizes outside [`super::texture::check_size`] are all
//! [`TableError`]s naming the file. Sizes are checked from the header
//! before any texel memory is allocated.

use super::error::TableError;
use super::texture::{check_size, Texture, MAX_SIDE, MAX_TEXELS};
use crate::color::srgb::srgb_to_linear;
use std::io::Cursor;
use std::path::Path;

/// How stored values map to linear values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// Colour channels are sRGB-encoded (decode on load, encode on save).
    Srgb,
    /// Values are linear data (scaled to `[0, 1]` for integer formats).
    Linear,
}

/// An image file format proctex reads and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ImageFormat {
    /// PNG, 8 or 16 bits per channel.
    Png,
    /// JPEG (baseline/progressive), 8 bits.
    Jpeg,
    /// OpenEXR, half or float channels.
    Exr,
}

/// The file extensions accepted for image files.
pub const FORMAT_NAMES: &str = ".png, .jpg, .jpeg, .exr";

impl ImageFormat {
    /// The format named by `path`'s extension (case-insensitive).
    ///
    /// # Errors
    /// [`TableError::UnsupportedFormat`] listing [`FORMAT_NAMES`].
    pub fn from_path(path: &Path) -> Result<Self, TableError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(ImageFormat::Png),
            Some("jpg" | "jpeg") => Ok(ImageFormat::Jpeg),
            Some("exr") => Ok(ImageFormat::Exr),
            other => Err(TableError::UnsupportedFormat {
                path: path.to_path_buf(),
                found: other.map_or_else(|| "(no extension)".to_owned(), |e| format!("'.{e}'")),
                allowed: FORMAT_NAMES,
            }),
        }
    }

    /// The format's display name (`PNG`, `JPEG`, `OpenEXR`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ImageFormat::Png => "PNG",
            ImageFormat::Jpeg => "JPEG",
            ImageFormat::Exr => "OpenEXR",
        }
    }

    /// The colour space "auto" picks: sRGB for PNG and JPEG, linear for
    /// OpenEXR.
    #[must_use]
    pub const fn default_space(self) -> ColorSpace {
        match self {
            ImageFormat::Png | ImageFormat::Jpeg => ColorSpace::Srgb,
            ImageFormat::Exr => ColorSpace::Linear,
        }
    }
}

/// Storage precision of an image file's channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BitDepth {
    /// 8-bit integers.
    U8,
    /// 16-bit integers.
    U16,
    /// Floating point (OpenEXR half or float).
    F32,
}

/// A loaded image: its table and what the file stored, so a round trip can
/// keep the bit depth, channels and colour space.
#[derive(Clone, Debug)]
pub struct LoadedImage {
    /// Linear texels.
    pub texture: Texture,
    /// The file's format.
    pub format: ImageFormat,
    /// The file's channel precision.
    pub depth: BitDepth,
    /// The colour space the values were decoded from.
    pub space: ColorSpace,
}

/// Loads an image file into a linear table.
///
/// `space`: `Some` forces sRGB decoding or linear data, `None` picks
/// [`ImageFormat::default_space`].
///
/// # Errors
/// See the module docs: every failure is a [`TableError`] naming `path`.
pub fn load(path: &Path, space: Option<ColorSpace>) -> Result<LoadedImage, TableError> {
    let format = ImageFormat::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| TableError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    decode(&bytes, format, space, path)
}

/// Decodes an in-memory image of `format`; `path` names it in errors.
///
/// # Errors
/// As [`load`].
pub fn decode(
    bytes: &[u8],
    format: ImageFormat,
    space: Option<ColorSpace>,
    path: &Path,
) -> Result<LoadedImage, TableError> {
    // OpenEXR stores linear scene values by definition.
    let space = match format {
        ImageFormat::Exr => ColorSpace::Linear,
        _ => space.unwrap_or(format.default_space()),
    };
    let name = path.display().to_string();
    let bad = |message: String| TableError::Decode {
        path: path.to_path_buf(),
        format: format.name(),
        message,
    };
    let (texture, depth) = match format {
        ImageFormat::Exr => decode_exr(bytes, &name, &bad)?,
        ImageFormat::Png | ImageFormat::Jpeg => {
            let fmt = match format {
                ImageFormat::Png => image::ImageFormat::Png,
                _ => image::ImageFormat::Jpeg,
            };
            let reader = || {
                let mut r = image::ImageReader::with_format(Cursor::new(bytes), fmt);
                let mut limits = image::Limits::default();
                limits.max_image_width = Some(MAX_SIDE as u32);
                limits.max_image_height = Some(MAX_SIDE as u32);
                limits.max_alloc = Some(4 * MAX_TEXELS as u64 * 2);
                r.limits(limits);
                r
            };
            let (w, h) = reader()
                .into_dimensions()
                .map_err(|e| too_large_or(e, &name, &bad))?;
            check_size(&name, w as usize, h as usize)?;
            let img = reader()
                .decode()
                .map_err(|e| too_large_or(e, &name, &bad))?;
            from_dynamic(img, &name)?
        }
    };
    let texture = if space == ColorSpace::Srgb {
        srgb_decode(texture, depth)
    } else {
        texture
    };
    Ok(LoadedImage {
        texture,
        format,
        depth,
        space,
    })
}

fn too_large_or(
    e: image::ImageError,
    name: &str,
    bad: &dyn Fn(String) -> TableError,
) -> TableError {
    match e {
        image::ImageError::Limits(_) => TableError::TooLarge {
            name: name.to_owned(),
            width: 0,
            height: 0,
            max_side: MAX_SIDE,
            max_texels: MAX_TEXELS,
        },
        other => bad(other.to_string()),
    }
}

fn from_dynamic(img: image::DynamicImage, name: &str) -> Result<(Texture, BitDepth), TableError> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    check_size(name, w, h)?;
    let ch = img.color().channel_count() as usize;
    let (data, depth): (Vec<f32>, BitDepth) = if let Some(s) = img.as_flat_samples_u8() {
        (
            s.samples.iter().map(|&v| v as f32 / 255.0).collect(),
            BitDepth::U8,
        )
    } else if let Some(s) = img.as_flat_samples_u16() {
        (
            s.samples.iter().map(|&v| v as f32 / 65535.0).collect(),
            BitDepth::U16,
        )
    } else if let Some(s) = img.as_flat_samples_f32() {
        (s.samples.to_vec(), BitDepth::F32)
    } else {
        // Any other layout the decoder might produce: go through RGBA f32.
        (img.to_rgba32f().into_raw(), BitDepth::F32)
    };
    let ch = if data.len() == w * h * ch { ch } else { 4 };
    Ok((Texture::new(w, h, ch, data)?, depth))
}

fn decode_exr(
    bytes: &[u8],
    name: &str,
    bad: &dyn Fn(String) -> TableError,
) -> Result<(Texture, BitDepth), TableError> {
    use exr::prelude::*;
    let meta =
        MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(|e| bad(e.to_string()))?;
    let header = meta.headers.first().ok_or_else(|| bad("no layer".into()))?;
    check_size(name, header.layer_size.width(), header.layer_size.height())?;
    let has_alpha = header
        .channels
        .list
        .iter()
        .any(|c| c.name.eq_case_insensitive("A"));
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res: Vec2<usize>, _: &RgbaChannels| {
                (res.width(), vec![0.0f32; res.width() * res.height() * 4])
            },
            |px: &mut (usize, Vec<f32>), pos: Vec2<usize>, (r, g, b, a): (f32, f32, f32, f32)| {
                let i = (pos.y() * px.0 + pos.x()) * 4;
                px.1[i..i + 4].copy_from_slice(&[r, g, b, a]);
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| bad(e.to_string()))?;
    let size = img.layer_data.size;
    let rgba = img.layer_data.channel_data.pixels.1;
    let (w, h) = (size.width(), size.height());
    let tex = if has_alpha {
        Texture::new(w, h, 4, rgba)?
    } else {
        let rgb = rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Texture::new(w, h, 3, rgb)?
    };
    Ok((tex, BitDepth::F32))
}

/// Decodes the colour channels (not alpha) from sRGB.
fn srgb_decode(mut t: Texture, depth: BitDepth) -> Texture {
    let ch = t.channels();
    let colour = if ch == 2 || ch == 4 { ch - 1 } else { ch };
    let lut: Vec<f32> = (0..256).map(|c| srgb_to_linear(c as f32 / 255.0)).collect();
    for px in t.data_mut().chunks_exact_mut(ch) {
        for v in &mut px[..colour] {
            *v = match depth {
                BitDepth::U8 => lut[(*v * 255.0).round().clamp(0.0, 255.0) as usize],
                _ => srgb_to_linear(*v),
            };
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png_bytes(w: u32, h: u32, color: image::ExtendedColorType, data: &[u8]) -> Vec<u8> {
        use image::ImageEncoder;
        let mut buf = Vec::new();
        image::codecs::png::PngEncoder::new(&mut buf)
            .write_image(data, w, h, color)
            .unwrap();
        buf
    }

    #[test]
    fn png8_grey_srgb_and_linear() {
        let bytes = png_bytes(2, 1, image::ExtendedColorType::L8, &[0, 188]);
        let p = Path::new("a.png");
        let s = decode(&bytes, ImageFormat::Png, None, p).unwrap();
        assert_eq!(
            (s.texture.channels(), s.depth, s.space),
            (1, BitDepth::U8, ColorSpace::Srgb)
        );
        assert!((s.texture.texel(1, 0).x - 0.5029).abs() < 1e-3);
        let l = decode(&bytes, ImageFormat::Png, Some(ColorSpace::Linear), p).unwrap();
        assert!((l.texture.texel(1, 0).x - 188.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn png16_rgba_keeps_depth_and_linear_alpha() {
        let px: [u16; 4] = [65535, 0, 32768, 32768];
        let bytes: Vec<u8> = px.iter().flat_map(|v| v.to_ne_bytes()).collect();
        let png = png_bytes(1, 1, image::ExtendedColorType::Rgba16, &bytes);
        let t = decode(&png, ImageFormat::Png, None, Path::new("b.png")).unwrap();
        assert_eq!((t.texture.channels(), t.depth), (4, BitDepth::U16));
        let v = t.texture.texel(0, 0);
        assert!((v.x - 1.0).abs() < 1e-6 && v.y == 0.0);
        assert!((v.z - srgb_to_linear(32768.0 / 65535.0)).abs() < 1e-6);
        assert!((v.w - 32768.0 / 65535.0).abs() < 1e-6, "alpha stays linear");
    }

    #[test]
    fn bad_bytes_are_decode_errors_naming_the_file() {
        let good = png_bytes(4, 4, image::ExtendedColorType::Rgb8, &[7; 48]);
        let cases: [(&[u8], &str); 3] = [
            (&good[..good.len() / 2], "truncated"),
            (&[0x13, 0x37, 0xfe, 0x00, 0x42, 0x99, 0x01, 0x02], "random"),
            (&[], "empty"),
        ];
        for (bytes, what) in cases {
            for f in [ImageFormat::Png, ImageFormat::Jpeg, ImageFormat::Exr] {
                let e = decode(bytes, f, None, Path::new("x/broken.png")).unwrap_err();
                let m = e.to_string();
                assert!(m.contains("x/broken.png"), "{what} {f:?}: {m}");
                assert!(matches!(e, TableError::Decode { .. }), "{what} {f:?}: {m}");
            }
        }
    }

    #[test]
    fn extensions() {
        assert_eq!(
            ImageFormat::from_path(Path::new("a.JPG")).unwrap(),
            ImageFormat::Jpeg
        );
        let e = ImageFormat::from_path(Path::new("a.bmp"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("'.bmp'") && e.contains(FORMAT_NAMES), "{e}");
        let e = ImageFormat::from_path(Path::new("noext"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no extension"), "{e}");
        let e = load(Path::new("/nonexistent/dir/a.png"), None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/dir/a.png"), "{e}");
    }
}
