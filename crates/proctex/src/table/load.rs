//! Loading image files into texel tables: PNG (8 and 16 bit), JPEG,
//! OpenEXR (RGB, RGBA, or a single channel such as the `Y` of proctex's
//! scalar bakes) and NumPy `.npy` arrays (`(H, W)` or `(H, W, C)`, C = 1 to
//! 4, float32/float64 taken as they are, uint8/uint16 scaled to `[0, 1]`);
//! grey, grey+alpha, RGB and RGBA. Every file proctex writes reads back.
//!
//! # Colour space
//! Tables hold linear values. [`ColorSpace::Srgb`] decodes the colour
//! channels with the sRGB transfer function (alpha is always linear);
//! [`ColorSpace::Linear`] takes the stored values as they are, scaled to
//! `[0, 1]` (for data textures: height maps, masks, normal maps, which are
//! not colour). With `None` ("auto") JPEG is sRGB, and PNG is what the
//! file declares (an `sRGB` chunk or `gAMA`), else linear for 16-bit and
//! grey images (height maps, masks: every scalar PNG proctex writes) and
//! sRGB for 8-bit colour. OpenEXR is always linear (its values are
//! scene-referred floats by definition); a forced space is ignored for it;
//! NPY is linear unless forced.
//!
//! # Errors
//! A missing or unreadable file, an unsupported extension, bytes that do
//! not decode as the named format (corrupt, truncated, another kind of
//! file), and sizes outside [`super::texture::check_size`] are all
//! [`TableError`]s naming the file.
//!
//! # Budgets
//! Files are read through [`crate::input::read_capped`] (regular files
//! only, at most the memory budget in size). The size and channel count are
//! read from the header and the whole decode (file bytes, decoder buffer
//! and the `f32` table: `file + w * h * c * (bytes per sample + 4)`) is
//! checked against the [`MemoryBudget`] before any texel memory is
//! allocated, so a small file declaring a huge image is
//! [`TableError::OverBudget`], not an aborted process. PNG text (`tEXt`,
//! `zTXt`, `iTXt`) and ICC (`iCCP`) chunks are skipped without inflating
//! them: a compressed metadata bomb costs nothing. Allocations use
//! `try_reserve`, so a process memory cap below the budget is an error too.

use super::error::TableError;
use super::texture::Store;
use super::texture::{check_size, Texture, MAX_SIDE};
use crate::color::srgb::srgb_to_linear;
use crate::input::{read_capped, MemoryBudget};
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
    /// NumPy `.npy` (version 1-3, C order; `<f4`, `<f8`, `|u1`, `<u2`).
    Npy,
}

/// The file extensions accepted for image files.
pub const FORMAT_NAMES: &str = ".png, .jpg, .jpeg, .exr, .npy";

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
            Some("npy") => Ok(ImageFormat::Npy),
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
            ImageFormat::Npy => "NPY",
        }
    }

    /// The colour space "auto" picks: sRGB for PNG and JPEG, linear for
    /// OpenEXR and NPY.
    #[must_use]
    pub const fn default_space(self) -> ColorSpace {
        match self {
            ImageFormat::Png | ImageFormat::Jpeg => ColorSpace::Srgb,
            ImageFormat::Exr | ImageFormat::Npy => ColorSpace::Linear,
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

/// Loads an image file into a linear table, within the process's
/// [`MemoryBudget::from_env`].
///
/// `space`: `Some` forces sRGB decoding or linear data, `None` picks
/// [`ImageFormat::default_space`].
///
/// # Errors
/// See the module docs: every failure is a [`TableError`] naming `path`.
pub fn load(path: &Path, space: Option<ColorSpace>) -> Result<LoadedImage, TableError> {
    load_with(path, space, MemoryBudget::from_env())
}

/// [`load`] within `budget`.
///
/// # Errors
/// As [`load`].
pub fn load_with(
    path: &Path,
    space: Option<ColorSpace>,
    budget: MemoryBudget,
) -> Result<LoadedImage, TableError> {
    let format = ImageFormat::from_path(path)?;
    let bytes =
        read_capped(path, budget.bytes, "image files").map_err(|source| TableError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    decode_with(&bytes, format, space, path, budget)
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
    decode_with(bytes, format, space, path, MemoryBudget::from_env())
}

/// What a decode needs to know about its limits.
struct Guard<'a> {
    path: &'a Path,
    name: String,
    budget: MemoryBudget,
    /// Bytes already held (the file).
    held: u64,
}

impl Guard<'_> {
    /// Whether an image of `w x h x ch` integer samples of `sample_bytes`
    /// each is kept at its native depth: when its `f32` form would take
    /// more than a quarter of the budget (512 MiB of the default 2 GiB,
    /// e.g. 8192 x 8192 RGB). Smaller tables are `f32`, which the SIMD
    /// samplers read fastest; the values are the same either way.
    fn native(&self, w: u64, h: u64, ch: u64, sample_bytes: u64) -> bool {
        sample_bytes <= 2 && (w * h * ch).saturating_mul(4) > self.budget.bytes / 4
    }

    /// Checks the size, then that `w x h` texels of `ch` channels of
    /// `sample_bytes` each fit the budget: the file, the decoder's buffer
    /// (none when the samples are read from the file itself, `from_file`;
    /// none either for an 8-bit table kept native, which takes the
    /// buffer over) and the table (`f32`, or the native depth, see
    /// [`Guard::native`]).
    fn check(
        &self,
        (w, h, ch): (u64, u64, u64),
        sample_bytes: u64,
        from_file: bool,
    ) -> Result<(), TableError> {
        check_size(&self.name, w as usize, h as usize)?;
        let samples = w * h * ch;
        let native = self.native(w, h, ch, sample_bytes);
        let table = if native { sample_bytes } else { 4 };
        let buffer = if from_file || (native && sample_bytes == 1) {
            0
        } else {
            sample_bytes
        };
        let needed = self
            .held
            .saturating_add(samples.saturating_mul(buffer + table));
        if needed > self.budget.bytes {
            return Err(TableError::OverBudget {
                path: self.path.to_path_buf(),
                width: w as usize,
                height: h as usize,
                channels: ch as usize,
                needed,
                budget: self.budget.bytes,
            });
        }
        Ok(())
    }

    /// The decoder's share of the budget (what the file does not hold).
    fn decoder_bytes(&self) -> u64 {
        self.budget.bytes.saturating_sub(self.held)
    }
}

/// A zeroed-capacity buffer of `n` values, or an error instead of an abort.
fn try_vec<T>(n: usize, path: &Path) -> Result<Vec<T>, TableError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| TableError::Read {
        path: path.to_path_buf(),
        source: std::io::Error::from(std::io::ErrorKind::OutOfMemory),
    })?;
    Ok(v)
}

/// [`decode`] within `budget` (which also counts `bytes`).
///
/// # Errors
/// As [`load`].
pub fn decode_with(
    bytes: &[u8],
    format: ImageFormat,
    space: Option<ColorSpace>,
    path: &Path,
    budget: MemoryBudget,
) -> Result<LoadedImage, TableError> {
    // OpenEXR stores linear scene values by definition.
    let forced = match format {
        ImageFormat::Exr => Some(ColorSpace::Linear),
        _ => space,
    };
    let guard = Guard {
        path,
        name: path.display().to_string(),
        budget,
        held: bytes.len() as u64,
    };
    let bad = |message: String| TableError::Decode {
        path: path.to_path_buf(),
        format: format.name(),
        message,
    };
    let mut auto = format.default_space();
    let (texture, depth) = match format {
        ImageFormat::Exr => decode_exr(bytes, &guard, &bad)?,
        ImageFormat::Png => {
            let (t, d, space) = decode_png(bytes, &guard, &bad)?;
            auto = space;
            (t, d)
        }
        ImageFormat::Jpeg => decode_jpeg(bytes, &guard, &bad)?,
        ImageFormat::Npy => decode_npy(bytes, &guard, &bad)?,
    };
    let space = forced.unwrap_or(auto);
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

/// PNG through the `png` crate: palettes, low bit depths and `tRNS`
/// expanded (8 or 16 bits of grey, grey + alpha, RGB or RGBA), metadata
/// chunks skipped, the pixel buffer checked against the budget first.
/// PNG's "auto" colour space: what the file declares (an `sRGB` chunk, or
/// `gAMA` of 1/2.2 for sRGB and 1.0 for linear); without a declaration,
/// linear for 16-bit and grey images (height maps, masks: proctex's scalar
/// and 16-bit data bakes, which carry no `sRGB` chunk), sRGB for 8-bit
/// colour (photographs).
fn png_space(info: &png::Info, color: png::ColorType, wide: bool) -> ColorSpace {
    if info.srgb.is_some() {
        return ColorSpace::Srgb;
    }
    if let Some(g) = info.source_gamma {
        let g = g.into_value();
        if (g - 1.0).abs() < 0.01 {
            return ColorSpace::Linear;
        }
        if (g - 1.0 / 2.2).abs() < 0.01 {
            return ColorSpace::Srgb;
        }
    }
    let grey = matches!(
        color,
        png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha
    );
    if wide || grey {
        ColorSpace::Linear
    } else {
        ColorSpace::Srgb
    }
}

fn decode_png(
    bytes: &[u8],
    guard: &Guard,
    bad: &dyn Fn(String) -> TableError,
) -> Result<(Texture, BitDepth, ColorSpace), TableError> {
    let limits = png::Limits {
        bytes: usize::try_from(guard.decoder_bytes()).unwrap_or(usize::MAX),
    };
    let mut d = png::Decoder::new_with_limits(Cursor::new(bytes), limits);
    d.set_ignore_text_chunk(true);
    d.set_ignore_iccp_chunk(true);
    d.set_transformations(png::Transformations::EXPAND);
    let png_err = |e: png::DecodingError| match e {
        png::DecodingError::LimitsExceeded => bad(format!(
            "the decoder needs more than the {} memory limit ({})",
            crate::input::human_bytes(guard.budget.bytes),
            MemoryBudget::ENV
        )),
        other => bad(other.to_string()),
    };
    let mut reader = d.read_info().map_err(png_err)?;
    let (w, h) = (reader.info().width, reader.info().height);
    let (color, depth) = reader.output_color_type();
    let ch = color.samples();
    let wide = depth == png::BitDepth::Sixteen;
    guard.check(
        (u64::from(w), u64::from(h), ch as u64),
        if wide { 2 } else { 1 },
        false,
    )?;
    let len = reader
        .output_buffer_size()
        .ok_or_else(|| bad("the image is too large for this platform".into()))?;
    let mut buf: Vec<u8> = try_vec(len, guard.path)?;
    buf.resize(len, 0);
    let space = png_space(reader.info(), color, wide);
    let info = reader.next_frame(&mut buf).map_err(png_err)?;
    let (w, h) = (info.width as usize, info.height as usize);
    let n = w * h * ch;
    let depth = if wide { BitDepth::U16 } else { BitDepth::U8 };
    if guard.native(w as u64, h as u64, ch as u64, if wide { 2 } else { 1 }) {
        let rows = buf.chunks_exact(info.line_size).take(h);
        let store = if wide {
            let mut data: Vec<u16> = try_vec(n, guard.path)?;
            for row in rows {
                data.extend(
                    row[..w * ch * 2]
                        .chunks_exact(2)
                        .map(|b| u16::from_be_bytes([b[0], b[1]])),
                );
            }
            Store::U16 {
                data,
                lut: linear_lut(ch, 65536),
            }
        } else if info.line_size == w * ch {
            buf.truncate(n);
            Store::U8 {
                data: buf,
                lut: linear_lut(ch, 256),
            }
        } else {
            let mut data: Vec<u8> = try_vec(n, guard.path)?;
            for row in rows {
                data.extend_from_slice(&row[..w * ch]);
            }
            Store::U8 {
                data,
                lut: linear_lut(ch, 256),
            }
        };
        return Ok((Texture::with_store(w, h, ch, store)?, depth, space));
    }
    let mut data: Vec<f32> = try_vec(n, guard.path)?;
    // Rows are `line_size` bytes apart, exactly `w * ch` samples each.
    for row in buf.chunks_exact(info.line_size).take(h) {
        if wide {
            data.extend(
                row[..w * ch * 2]
                    .chunks_exact(2)
                    .map(|b| u16::from_be_bytes([b[0], b[1]]) as f32 / 65535.0),
            );
        } else {
            data.extend(row[..w * ch].iter().map(|&v| v as f32 / 255.0));
        }
    }
    drop(buf);
    Ok((Texture::new(w, h, ch, data)?, depth, space))
}

/// JPEG through the `image` crate, its size read from the header and
/// checked before decoding.
fn decode_jpeg(
    bytes: &[u8],
    guard: &Guard,
    bad: &dyn Fn(String) -> TableError,
) -> Result<(Texture, BitDepth), TableError> {
    use image::ImageDecoder;
    let reader = || {
        let mut r = image::ImageReader::with_format(Cursor::new(bytes), image::ImageFormat::Jpeg);
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_SIDE as u32);
        limits.max_image_height = Some(MAX_SIDE as u32);
        limits.max_alloc = Some(guard.decoder_bytes());
        r.limits(limits);
        r
    };
    let decoder = reader()
        .into_decoder()
        .map_err(|e| too_large_or(e, guard, (0, 0), bad))?;
    let (w, h) = decoder.dimensions();
    let color = decoder.color_type();
    drop(decoder);
    guard.check(
        (u64::from(w), u64::from(h), u64::from(color.channel_count())),
        u64::from(color.bytes_per_pixel() / color.channel_count().max(1)),
        false,
    )?;
    let img = reader()
        .decode()
        .map_err(|e| too_large_or(e, guard, (w, h), bad))?;
    from_dynamic(img, guard)
}

fn too_large_or(
    e: image::ImageError,
    guard: &Guard,
    (w, h): (u32, u32),
    bad: &dyn Fn(String) -> TableError,
) -> TableError {
    match e {
        image::ImageError::Limits(l) => bad(format!(
            "{l}{} (memory limit {}, see {})",
            if w > 0 {
                format!(" at {w}x{h}")
            } else {
                String::new()
            },
            crate::input::human_bytes(guard.budget.bytes),
            MemoryBudget::ENV
        )),
        other => bad(other.to_string()),
    }
}

fn from_dynamic(
    img: image::DynamicImage,
    guard: &Guard,
) -> Result<(Texture, BitDepth), TableError> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    check_size(&guard.name, w, h)?;
    let ch = img.color().channel_count() as usize;
    let n = w * h * ch;
    let bytes = u64::from(img.color().bytes_per_pixel()) / ch as u64;
    if guard.native(w as u64, h as u64, ch as u64, bytes) {
        if img
            .as_flat_samples_u8()
            .is_some_and(|s| s.samples.len() == n)
        {
            let data = img.into_bytes();
            let lut = linear_lut(ch, 256);
            return Ok((
                Texture::with_store(w, h, ch, Store::U8 { data, lut })?,
                BitDepth::U8,
            ));
        }
        if let Some(s) = img.as_flat_samples_u16().filter(|s| s.samples.len() == n) {
            let data = s.samples.to_vec();
            let lut = linear_lut(ch, 65536);
            return Ok((
                Texture::with_store(w, h, ch, Store::U16 { data, lut })?,
                BitDepth::U16,
            ));
        }
    }
    let mut data: Vec<f32> = try_vec(n, guard.path)?;
    let depth = if let Some(s) = img.as_flat_samples_u8() {
        data.extend(s.samples.iter().map(|&v| v as f32 / 255.0));
        BitDepth::U8
    } else if let Some(s) = img.as_flat_samples_u16() {
        data.extend(s.samples.iter().map(|&v| v as f32 / 65535.0));
        BitDepth::U16
    } else if let Some(s) = img.as_flat_samples_f32() {
        data.extend_from_slice(s.samples);
        BitDepth::F32
    } else {
        // Any other layout the decoder might produce: go through RGBA f32.
        return Ok((
            Texture::new(w, h, 4, img.to_rgba32f().into_raw())?,
            BitDepth::F32,
        ));
    };
    let ch = if data.len() == n { ch } else { 4 };
    Ok((Texture::new(w, h, ch, data)?, depth))
}

/// Checks that one OpenEXR layer fits the budget: decoded as RGBA f32 (4
/// bytes a sample, then kept as RGB or RGBA), and its largest block: the
/// decoder preallocates each block at the size the header implies (a tile
/// may be declared far larger than the image: a 482-byte file declaring
/// 64 x 3211328 tiles made it fill 1.9 GB) and decodes several at once,
/// so the largest must fit a quarter of the decoder's budget.
fn exr_fits(
    header: &exr::meta::header::Header,
    guard: &Guard,
    bad: &dyn Fn(String) -> TableError,
) -> Result<(), TableError> {
    guard.check(
        (
            header.layer_size.width() as u64,
            header.layer_size.height() as u64,
            4,
        ),
        4,
        false,
    )?;
    let block = header.max_block_byte_size() as u64;
    if block > guard.decoder_bytes() / 4 {
        return Err(bad(format!(
            "one block of the file would need {} to decode ({}), more than the memory limit allows ({}, see {})",
            crate::input::human_bytes(block),
            match header.blocks {
                exr::meta::BlockDescription::Tiles(t) => format!("tiles of {} x {}", t.tile_size.width(), t.tile_size.height()),
                exr::meta::BlockDescription::ScanLines => format!("{} scan lines of {} pixels", header.compression.scan_lines_per_block(), header.layer_size.width()),
            },
            crate::input::human_bytes(guard.budget.bytes),
            MemoryBudget::ENV
        )));
    }
    Ok(())
}

fn decode_exr(
    bytes: &[u8],
    guard: &Guard,
    bad: &dyn Fn(String) -> TableError,
) -> Result<(Texture, BitDepth), TableError> {
    use exr::prelude::*;
    let meta =
        MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(|e| bad(e.to_string()))?;
    let header = meta.headers.first().ok_or_else(|| bad("no layer".into()))?;
    // Every layer is checked, not only the first: the reader decodes the
    // first layer holding the channels asked for, which may be any (a
    // fuzzed 864-byte multi-part file had a small first part and a second
    // one of 38 G pixels, which aborted on a 618 GB allocation).
    for h in &meta.headers {
        exr_fits(h, guard, bad)?;
    }
    let names: Vec<String> = header
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    let has = |n: &str| names.iter().any(|c| c.eq_ignore_ascii_case(n));
    if !(has("R") || has("G") || has("B")) {
        // One channel (`Y`, `Z`, a height...): a grey table.
        let [only] = &names[..] else {
            return Err(bad(format!(
                "no R, G, B channels and {} others ({}); proctex reads RGB(A) or a single channel",
                names.len(),
                names.join(", ")
            )));
        };
        let img = read()
            .no_deep_data()
            .largest_resolution_level()
            .specific_channels()
            .required(only.as_str())
            .collect_pixels(
                |res: Vec2<usize>, _| (res.width(), vec![0.0f32; res.width() * res.height()]),
                |px: &mut (usize, Vec<f32>), pos: Vec2<usize>, (v,): (f32,)| {
                    px.1[pos.y() * px.0 + pos.x()] = v;
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(Cursor::new(bytes))
            .map_err(|e| bad(e.to_string()))?;
        let size = img.layer_data.size;
        let grey = img.layer_data.channel_data.pixels.1;
        return Ok((
            Texture::new(size.width(), size.height(), 1, grey)?,
            BitDepth::F32,
        ));
    }
    let has_alpha = has("A");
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

/// A NumPy `.npy` array as a table: version 1, 2 or 3 headers, C order,
/// shape `(H, W)` or `(H, W, C)` with C = 1 to 4; `<f4` and `<f8` values
/// are taken as they are (f64 rounded to f32), `|u1` and `<u2` scaled to
/// `[0, 1]` like PNG samples. Non-finite floats are refused (a table must
/// be finite to be sampled).
fn decode_npy(
    bytes: &[u8],
    guard: &Guard,
    bad: &dyn Fn(String) -> TableError,
) -> Result<(Texture, BitDepth), TableError> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("not an .npy file (no \\x93NUMPY magic)".into()));
    }
    let (len, start): (usize, usize) = match bytes[6] {
        1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        v => return Err(bad(format!("unsupported .npy version {v}"))),
    };
    let header = bytes
        .get(start..start.saturating_add(len))
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or_else(|| bad("truncated or non-text header".into()))?;
    let field = |key: &str| -> Option<&str> {
        let at = header.find(&format!("'{key}':"))? + key.len() + 3;
        Some(header[at..].trim_start())
    };
    let descr = field("descr")
        .and_then(|d| d.strip_prefix('\''))
        .and_then(|d| d.split('\'').next())
        .ok_or_else(|| bad("no 'descr' in the header".into()))?;
    let (size, depth) = match descr {
        "<f4" => (4, BitDepth::F32),
        "<f8" => (8, BitDepth::F32),
        "|u1" | "<u1" => (1, BitDepth::U8),
        "<u2" => (2, BitDepth::U16),
        other => {
            return Err(bad(format!(
                "dtype '{other}' is not supported; allowed: float32 '<f4', float64 '<f8', uint8 '|u1', uint16 '<u2' (little-endian)"
            )))
        }
    };
    if field("fortran_order").is_some_and(|f| f.starts_with("True")) {
        return Err(bad(
            "Fortran-order arrays are not supported; save with np.ascontiguousarray".into(),
        ));
    }
    let shape: Vec<usize> = field("shape")
        .and_then(|s| s.strip_prefix('('))
        .and_then(|s| s.split(')').next())
        .map(|s| {
            s.split(',')
                .map(str::trim)
                .filter(|t| !t.is_empty())
                .map(str::parse)
                .collect::<Result<_, _>>()
        })
        .and_then(Result::ok)
        .ok_or_else(|| bad("no readable 'shape' in the header".into()))?;
    let (h, w, ch) = match shape[..] {
        [h, w] => (h, w, 1),
        [h, w, c] if (1..=4).contains(&c) => (h, w, c),
        _ => {
            return Err(bad(format!(
                "shape {shape:?} is not (H, W) or (H, W, C) with C = 1 to 4"
            )))
        }
    };
    guard.check((w as u64, h as u64, ch as u64), size as u64, true)?;
    let n = w * h * ch;
    let data = &bytes[start + len..];
    if data.len() < n * size {
        return Err(bad(format!(
            "{} bytes of data for shape {shape:?} of {descr} ({} needed)",
            data.len(),
            n * size
        )));
    }
    let data = &data[..n * size];
    if guard.native(w as u64, h as u64, ch as u64, size as u64) {
        let store = if size == 2 {
            let mut v: Vec<u16> = try_vec(n, guard.path)?;
            v.extend(
                data.chunks_exact(2)
                    .map(|c| u16::from_le_bytes([c[0], c[1]])),
            );
            Store::U16 {
                data: v,
                lut: linear_lut(ch, 65536),
            }
        } else {
            let mut v: Vec<u8> = try_vec(n, guard.path)?;
            v.extend_from_slice(data);
            Store::U8 {
                data: v,
                lut: linear_lut(ch, 256),
            }
        };
        return Ok((Texture::with_store(w, h, ch, store)?, depth));
    }
    let mut out: Vec<f32> = try_vec(n, guard.path)?;
    match descr {
        "<f4" => out.extend(
            data.chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
        ),
        "<f8" => {
            out.extend(data.chunks_exact(8).map(|c| {
                f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]) as f32
            }))
        }
        "<u2" => out.extend(
            data.chunks_exact(2)
                .map(|c| f32::from(u16::from_le_bytes([c[0], c[1]])) / 65535.0),
        ),
        _ => out.extend(data.iter().map(|&b| f32::from(b) / 255.0)),
    }
    if let Some(i) = out.iter().position(|v| !v.is_finite()) {
        let px = i / ch;
        return Err(bad(format!(
            "element ({}, {}) is {}; a table must be finite",
            px / w.max(1),
            px % w.max(1),
            out[i]
        )));
    }
    Ok((Texture::new(w, h, ch, out)?, depth))
}

/// The header of a `.npy` (version 1.0, `<f4`, C order) of `shape`,
/// padded so the data starts at a multiple of 64 bytes: the one header
/// every NPY proctex writes has (tables here, bakes in the CLI).
#[must_use]
pub fn npy_header(shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n': a multiple of 64.
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat(total.next_multiple_of(64) - total));
    header.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(header.len() as u16).to_le_bytes());
    b.extend_from_slice(header.as_bytes());
    b
}

/// The bytes of a `.npy` of `tex` ([`npy_header`]): shape `(H, W)` for
/// one channel, `(H, W, C)` otherwise; values as they are.
#[must_use]
pub fn npy_bytes(tex: &Texture) -> Vec<u8> {
    let (w, h, ch) = (tex.width(), tex.height(), tex.channels());
    let mut b = if ch == 1 {
        npy_header(&[h, w])
    } else {
        npy_header(&[h, w, ch])
    };
    match tex.data() {
        Some(d) => b.extend(d.iter().flat_map(|v| v.to_le_bytes())),
        None => {
            let n = tex.width() * tex.height() * tex.channels();
            b.extend((0..n).flat_map(|i| tex.sample(i).to_le_bytes()));
        }
    }
    b
}

/// Lookup tables of `ch` channels for `k`-level integers: `v / (k - 1)`,
/// the value the `f32` decoders compute (`v as f32 / 255.0` or
/// `/ 65535.0`).
fn linear_lut(ch: usize, k: usize) -> Vec<f32> {
    let max = (k - 1) as f32;
    (0..ch)
        .flat_map(|_| (0..k).map(move |v| v as f32 / max))
        .collect()
}

/// Decodes the colour channels (not alpha) from sRGB.
fn srgb_decode(mut t: Texture, depth: BitDepth) -> Texture {
    let ch = t.channels();
    let colour = if ch == 2 || ch == 4 { ch - 1 } else { ch };
    // A native-depth table: decode its lookup tables (the same function of
    // the same `f32` value as below, so the same bits).
    if let Store::U8 { lut, .. } | Store::U16 { lut, .. } = t.store_mut() {
        let k = lut.len() / ch;
        for v in &mut lut[..colour * k] {
            *v = srgb_to_linear(*v);
        }
        return t;
    }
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

    /// "auto" follows the file: an `sRGB` chunk decodes sRGB; a grey PNG
    /// without one is data (linear), like every scalar PNG proctex writes.
    #[test]
    fn png8_grey_auto_follows_the_file() {
        let bytes = png_bytes(2, 1, image::ExtendedColorType::L8, &[0, 188]);
        let p = Path::new("a.png");
        let l = decode(&bytes, ImageFormat::Png, None, p).unwrap();
        assert_eq!(
            (l.texture.channels(), l.depth, l.space),
            (1, BitDepth::U8, ColorSpace::Linear)
        );
        assert!((l.texture.texel(1, 0).x - 188.0 / 255.0).abs() < 1e-6);
        let s = decode(&bytes, ImageFormat::Png, Some(ColorSpace::Srgb), p).unwrap();
        assert!((s.texture.texel(1, 0).x - 0.5029).abs() < 1e-3);
        let layout = crate::encode::Layout {
            channels: 1,
            depth: 8,
            srgb: true,
        };
        let tagged = crate::encode::png_bytes(2, 1, layout, &[0, 188]).unwrap();
        let t = decode(&tagged, ImageFormat::Png, None, p).unwrap();
        assert_eq!(t.space, ColorSpace::Srgb);
        assert!((t.texture.texel(1, 0).x - 0.5029).abs() < 1e-3);
        // 8-bit colour without a chunk: a photograph, sRGB.
        let rgb = png_bytes(1, 1, image::ExtendedColorType::Rgb8, &[188, 188, 188]);
        assert_eq!(
            decode(&rgb, ImageFormat::Png, None, p).unwrap().space,
            ColorSpace::Srgb
        );
    }

    /// 16 bits without a colour-space chunk are data: linear, exact to
    /// 1/65535, alpha linear.
    #[test]
    fn png16_rgba_keeps_depth_and_linear_alpha() {
        let px: [u16; 4] = [65535, 0, 32768, 32768];
        let bytes: Vec<u8> = px.iter().flat_map(|v| v.to_ne_bytes()).collect();
        let png = png_bytes(1, 1, image::ExtendedColorType::Rgba16, &bytes);
        let t = decode(&png, ImageFormat::Png, None, Path::new("b.png")).unwrap();
        assert_eq!(
            (t.texture.channels(), t.depth, t.space),
            (4, BitDepth::U16, ColorSpace::Linear)
        );
        let v = t.texture.texel(0, 0);
        assert!((v.x - 1.0).abs() < 1e-6 && v.y == 0.0);
        assert!((v.z - 32768.0 / 65535.0).abs() < 1e-6);
        assert!((v.w - 32768.0 / 65535.0).abs() < 1e-6, "alpha stays linear");
        let s = decode(
            &png,
            ImageFormat::Png,
            Some(ColorSpace::Srgb),
            Path::new("b.png"),
        )
        .unwrap();
        assert!((s.texture.texel(0, 0).z - srgb_to_linear(32768.0 / 65535.0)).abs() < 1e-6);
    }

    /// NPY arrays of every supported dtype and shape read back; a bad
    /// header, dtype, shape, short data or a NaN is an error naming it.
    #[test]
    fn npy_arrays_read_back_and_bad_ones_are_named() {
        let npy = |descr: &str, shape: &str, data: &[u8]| -> Vec<u8> {
            let mut h =
                format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
            let total = 10 + h.len() + 1;
            h.push_str(&" ".repeat(total.next_multiple_of(64) - total));
            h.push('\n');
            let mut b = b"\x93NUMPY\x01\x00".to_vec();
            b.extend_from_slice(&(h.len() as u16).to_le_bytes());
            b.extend_from_slice(h.as_bytes());
            b.extend_from_slice(data);
            b
        };
        let p = Path::new("a.npy");
        let f4: Vec<u8> = [0.25f32, -1.5, 3.0, 7.0, 0.0, 1e-3]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let t = decode(&npy("<f4", "(2, 3)", &f4), ImageFormat::Npy, None, p).unwrap();
        assert_eq!(
            (t.texture.width(), t.texture.height(), t.texture.channels()),
            (3, 2, 1)
        );
        assert_eq!((t.space, t.depth), (ColorSpace::Linear, BitDepth::F32));
        assert_eq!(t.texture.texel(1, 0).x, -1.5);
        assert_eq!(t.texture.texel(0, 1).x, 7.0);
        // Our own writer's bytes read back exactly.
        let again = decode(&npy_bytes(&t.texture), ImageFormat::Npy, None, p).unwrap();
        assert_eq!(again.texture.data(), t.texture.data());
        let f8: Vec<u8> = [0.5f64, 2.0].iter().flat_map(|v| v.to_le_bytes()).collect();
        let t = decode(&npy("<f8", "(1, 1, 2)", &f8), ImageFormat::Npy, None, p).unwrap();
        assert_eq!(t.texture.channels(), 2);
        assert_eq!(t.texture.data().unwrap(), &[0.5, 2.0]);
        let t = decode(&npy("|u1", "(1, 2)", &[0, 255]), ImageFormat::Npy, None, p).unwrap();
        assert_eq!(
            (t.texture.data().unwrap(), t.depth),
            (&[0.0, 1.0][..], BitDepth::U8)
        );
        let u2: Vec<u8> = [0u16, 65535].iter().flat_map(|v| v.to_le_bytes()).collect();
        let t = decode(&npy("<u2", "(2, 1)", &u2), ImageFormat::Npy, None, p).unwrap();
        assert_eq!(t.texture.data().unwrap(), &[0.0, 1.0]);
        let nan: Vec<u8> = f32::NAN.to_le_bytes().to_vec();
        for (bytes, want) in [
            (b"PK\x03\x04not an npy".to_vec(), "magic"),
            (npy(">f4", "(1, 1)", &f4[..4]), "'>f4' is not supported"),
            (npy("<i8", "(1, 1)", &[0; 8]), "'<i8' is not supported"),
            (npy("<f4", "(2, 2, 5)", &[0; 80]), "C = 1 to 4"),
            (npy("<f4", "(7,)", &[0; 28]), "(H, W)"),
            (npy("<f4", "(4, 4)", &f4), "bytes of data"),
            (npy("<f4", "(1, 1)", &nan), "finite"),
        ] {
            let e = decode(&bytes, ImageFormat::Npy, None, p)
                .unwrap_err()
                .to_string();
            assert!(e.contains(want) && e.contains("a.npy"), "{want}: {e}");
        }
    }

    /// A single-channel OpenEXR (proctex's scalar bakes write `Y`) reads
    /// back as a grey table, exactly.
    #[test]
    fn single_channel_exr_reads_back() {
        use exr::prelude::*;
        let (w, h) = (5usize, 3usize);
        let v = |x: usize, y: usize| x as f32 * 0.5 - y as f32;
        let ch = AnyChannels::sort(SmallVec::from_vec(vec![AnyChannel::new(
            "Y",
            FlatSamples::F32((0..h).flat_map(|y| (0..w).map(move |x| v(x, y))).collect()),
        )]));
        let img = Image::from_layer(Layer::new(
            (w, h),
            LayerAttributes::default(),
            Encoding::FAST_LOSSLESS,
            ch,
        ));
        let mut cur = Cursor::new(Vec::new());
        img.write().to_buffered(&mut cur).unwrap();
        let t = decode(cur.get_ref(), ImageFormat::Exr, None, Path::new("y.exr")).unwrap();
        assert_eq!(
            (t.texture.width(), t.texture.height(), t.texture.channels()),
            (w, h, 1)
        );
        for y in 0..h {
            for x in 0..w {
                assert_eq!(t.texture.texel(x, y).x, v(x, y));
            }
        }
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
    /// A PNG built chunk by chunk (for crafted files): signature, IHDR of
    /// `w x h` with `color` and `depth`, the `extra` chunks, IDAT holding
    /// `idat` (zlib), IEND.
    fn png_chunks(
        w: u32,
        h: u32,
        color: u8,
        depth: u8,
        extra: &[(&[u8; 4], Vec<u8>)],
        idat: &[u8],
    ) -> Vec<u8> {
        fn crc32(data: &[u8]) -> u32 {
            let mut c = !0u32;
            for &b in data {
                c ^= u32::from(b);
                for _ in 0..8 {
                    c = if c & 1 != 0 {
                        0xEDB8_8320 ^ (c >> 1)
                    } else {
                        c >> 1
                    };
                }
            }
            !c
        }
        let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
        let mut chunk = |kind: &[u8; 4], data: &[u8]| {
            out.extend((data.len() as u32).to_be_bytes());
            let mut body = kind.to_vec();
            body.extend_from_slice(data);
            out.extend_from_slice(&body);
            out.extend(crc32(&body).to_be_bytes());
        };
        let mut ihdr = w.to_be_bytes().to_vec();
        ihdr.extend(h.to_be_bytes());
        ihdr.extend([depth, color, 0, 0, 0]);
        chunk(b"IHDR", &ihdr);
        for (kind, data) in extra {
            chunk(kind, data);
        }
        chunk(b"IDAT", idat);
        chunk(b"IEND", &[]);
        out
    }

    /// A fuzzing finding: a 482-byte EXR of 4 x 4 pixels declaring tiles of
    /// 64 x 3211328 made the decoder preallocate and clear 1.9 GB (10 s)
    /// inside a 64 MiB budget. The block size is checked first now.
    #[test]
    fn every_part_of_a_multipart_exr_is_checked_against_the_budget() {
        // Found by the `image` fuzz target: the reader decodes the first
        // part holding R, G and B, here not the first, and a part of 38 G
        // pixels aborted the process on a 618 GB allocation.
        let bytes =
            include_bytes!("../../../../fuzz/corpus/image/exr-multipart-huge-second-part.exr");
        let budget = MemoryBudget { bytes: 64 << 20 };
        let p = Path::new("dir/parts.exr");
        let e = decode_with(bytes, ImageFormat::Exr, None, p, budget).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("dir/parts.exr"), "{m}");
        // The default budget refuses it too (it is the size, not the limit).
        let e = decode_with(bytes, ImageFormat::Exr, None, p, MemoryBudget::DEFAULT).unwrap_err();
        assert!(e.to_string().contains("dir/parts.exr"), "{e}");
    }

    #[test]
    fn an_exr_declaring_huge_tiles_is_refused_before_decoding() {
        let bytes = include_bytes!("../../../../fuzz/corpus/image/exr-huge-tile-declared.exr");
        let budget = MemoryBudget { bytes: 64 << 20 };
        let p = Path::new("dir/tiles.exr");
        let e = decode_with(bytes, ImageFormat::Exr, None, p, budget).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("dir/tiles.exr") && m.contains("tiles of 64 x 3211328"),
            "{m}"
        );
        assert!(m.contains("64 MiB") && m.contains(MemoryBudget::ENV), "{m}");
    }

    #[test]
    fn a_small_png_declaring_a_huge_image_is_over_budget_before_allocating() {
        // 16384 x 16384 16-bit RGBA (inside the size limits): 2 GiB of
        // samples even at native depth, 4 GiB with the decoder's buffer.
        // The IDAT is a token: the header alone decides.
        let zeros = fdeflate::compress_to_vec(&[0u8; 1000]);
        let bomb = png_chunks(16384, 16384, 6, 16, &[], &zeros);
        assert!(bomb.len() < 2000);
        let p = Path::new("dir/bomb.png");
        let e = decode_with(&bomb, ImageFormat::Png, None, p, MemoryBudget::DEFAULT).unwrap_err();
        let m = e.to_string();
        assert!(
            matches!(
                e,
                TableError::OverBudget {
                    width: 16384,
                    height: 16384,
                    channels: 4,
                    ..
                }
            ),
            "{m}"
        );
        assert!(
            m.contains("dir/bomb.png") && m.contains("4.0 GiB") && m.contains("2.0 GiB"),
            "{m}"
        );
        assert!(m.contains(MemoryBudget::ENV), "{m}");
        // A header that fits the budget reaches the (truncated) data.
        let fits = png_chunks(2048, 2048, 2, 8, &[], &zeros);
        let e = decode_with(&fits, ImageFormat::Png, None, p, MemoryBudget::DEFAULT).unwrap_err();
        assert!(matches!(e, TableError::Decode { .. }), "{e}");
        // An 8-bit table kept native takes the decoder's buffer over: in
        // 64 MiB, 4096 x 2048 RGBA (32 MiB of samples, counted once)
        // reaches the data; the same at 16 bits (buffer and table,
        // 128 MiB) and 4096 x 4096 at 8 bits (64 MiB and the file) are
        // over the budget.
        let small = MemoryBudget { bytes: 64 << 20 };
        let decode = |w, h, depth| {
            let png = png_chunks(w, h, 6, depth, &[], &zeros);
            decode_with(&png, ImageFormat::Png, None, p, small).unwrap_err()
        };
        let e = decode(4096, 2048, 8);
        assert!(matches!(e, TableError::Decode { .. }), "{e}");
        for (w, h, depth) in [(4096, 2048, 16), (4096, 4096, 8)] {
            let e = decode(w, h, depth);
            assert!(
                matches!(e, TableError::OverBudget { .. }),
                "{w}x{h}x{depth}: {e}"
            );
        }
        // Beyond the size limits: the message states the declared size.
        let big = MemoryBudget { bytes: 1 << 40 };
        let huge = png_chunks(60000, 60000, 0, 8, &[], &zeros);
        let e = decode_with(&huge, ImageFormat::Png, None, p, big)
            .unwrap_err()
            .to_string();
        assert!(e.contains("60000x60000") && e.contains("too large"), "{e}");
    }

    #[test]
    fn png_metadata_bombs_are_not_inflated() {
        // 64 MiB of zeros compress to ~64 KiB: as iCCP, zTXt and iTXt.
        let inflated = fdeflate::compress_to_vec(&vec![0u8; 64 << 20]);
        let mut iccp = b"icc\0\0".to_vec();
        iccp.extend_from_slice(&inflated);
        let mut ztxt = b"Comment\0\0".to_vec();
        ztxt.extend_from_slice(&inflated);
        let mut itxt = b"Comment\0\x01\0\0\0".to_vec();
        itxt.extend_from_slice(&inflated);
        // A 2 x 1 grey image: filter byte 0, then 0 and 255.
        let idat = fdeflate::compress_to_vec(&[0, 0, 255]);
        let png = png_chunks(
            2,
            1,
            0,
            8,
            &[(b"iCCP", iccp), (b"zTXt", ztxt), (b"iTXt", itxt)],
            &idat,
        );
        // A budget of 1 MiB: inflating any of the chunks would exceed it.
        let tight = MemoryBudget { bytes: 1 << 20 };
        let img = decode_with(
            &png,
            ImageFormat::Png,
            Some(ColorSpace::Linear),
            Path::new("m.png"),
            tight,
        )
        .unwrap();
        assert_eq!((img.texture.width(), img.texture.height()), (2, 1));
        assert_eq!(img.texture.texel(0, 0).x, 0.0);
        assert_eq!(img.texture.texel(1, 0).x, 1.0);
    }

    #[test]
    fn png_palettes_and_low_depths_expand_as_before() {
        use image::ImageEncoder;
        // 1-bit grey through the `image` encoder's L8 is not available;
        // a palette image built by hand: 2 x 1, palette (red, blue), tRNS
        // making blue half transparent.
        let idat = fdeflate::compress_to_vec(&[0, 0b0100_0000]);
        let png = png_chunks(
            2,
            1,
            3,
            1,
            &[
                (b"PLTE", vec![255, 0, 0, 0, 0, 255]),
                (b"tRNS", vec![255, 128]),
            ],
            &idat,
        );
        let img = decode_with(
            &png,
            ImageFormat::Png,
            Some(ColorSpace::Linear),
            Path::new("p.png"),
            MemoryBudget::DEFAULT,
        )
        .unwrap();
        assert_eq!((img.texture.channels(), img.depth), (4, BitDepth::U8));
        assert_eq!(img.texture.texel(0, 0), glam::Vec4::new(1.0, 0.0, 0.0, 1.0));
        assert_eq!(
            img.texture.texel(1, 0),
            glam::Vec4::new(0.0, 0.0, 1.0, 128.0 / 255.0)
        );
        // 16-bit grey+alpha keeps 16 bits.
        let px: [u16; 2] = [1000, 65535];
        let bytes: Vec<u8> = px.iter().flat_map(|v| v.to_ne_bytes()).collect();
        let mut buf = Vec::new();
        image::codecs::png::PngEncoder::new(&mut buf)
            .write_image(&bytes, 1, 1, image::ExtendedColorType::La16)
            .unwrap();
        let img = decode_with(
            &buf,
            ImageFormat::Png,
            Some(ColorSpace::Linear),
            Path::new("g.png"),
            MemoryBudget::DEFAULT,
        )
        .unwrap();
        assert_eq!((img.texture.channels(), img.depth), (2, BitDepth::U16));
        assert_eq!(img.texture.texel(0, 0).x, 1000.0 / 65535.0);
    }

    #[test]
    fn an_exr_declaring_a_huge_image_is_over_budget() {
        let small = Texture::new(8, 8, 3, vec![0.5; 8 * 8 * 3]).unwrap();
        let opts = crate::table::SaveOptions {
            format: ImageFormat::Exr,
            depth: BitDepth::F32,
            space: ColorSpace::Linear,
        };
        let mut exr = crate::table::encode(&small, opts, Path::new("s.exr")).unwrap();
        let ok = decode_with(
            &exr,
            ImageFormat::Exr,
            None,
            Path::new("s.exr"),
            MemoryBudget::DEFAULT,
        )
        .unwrap();
        assert_eq!(ok.texture.width(), 8);
        // Patch the data window (box2i: xmin, ymin, xmax, ymax) to 16000^2:
        // inside the size limits (256M texels), over the 2 GiB budget.
        let key = b"dataWindow\0box2i\0";
        let at = exr.windows(key.len()).position(|w| w == key).unwrap() + key.len() + 4;
        exr[at + 8..at + 12].copy_from_slice(&15_999i32.to_le_bytes());
        exr[at + 12..at + 16].copy_from_slice(&15_999i32.to_le_bytes());
        let e = decode_with(
            &exr,
            ImageFormat::Exr,
            None,
            Path::new("b.exr"),
            MemoryBudget::DEFAULT,
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                TableError::OverBudget {
                    width: 16000,
                    height: 16000,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn devices_and_folders_are_refused_by_load() {
        let dir = std::env::temp_dir().join(format!("proctex-dev-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("folder.png")).unwrap();
        let e = load(&dir.join("folder.png"), None).unwrap_err().to_string();
        assert!(e.contains("folder.png") && e.contains("a folder"), "{e}");
        // A device under an image name.
        let link = dir.join("zero.png");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let e = load(&link, None).unwrap_err().to_string();
        assert!(e.contains("zero.png") && e.contains("a device"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
