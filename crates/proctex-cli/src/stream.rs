//! Streaming image writers: evaluate and encode in row bands, so a bake's
//! memory does not grow with the image height (PNG 8/16-bit, NPY and EXR
//! all stream; EXR as tiles in increasing y through the `exr` crate's block
//! API).
//!
//! Files are written through [`AtomicFile`] (a temporary file beside the
//! target, renamed into place on success); a failed or interrupted bake
//! leaves nothing under the requested name. Sizes are checked with
//! [`crate::output::parse_size`] against [`Format::size_limit`].

use crate::error::CliError;
pub use crate::output::AtomicFile;
use crate::output::SizeLimit;
use glam::Vec3;
use proctex::encode::Layout;
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// Tile side of streamed EXR files (RLE-compressed 64 x 64 tiles, the
/// `exr` crate's default encoding).
pub const EXR_TILE: usize = 64;
/// Pixels evaluated per band (about 12 MiB of linear RGB).
pub const BAND_PIXELS: usize = 1 << 20;

/// Output file formats, from the extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// PNG, 8 or 16 bits per channel.
    Png,
    /// OpenEXR, 32-bit float.
    Exr,
    /// NumPy `.npy`, little-endian f32.
    Npy,
}

impl Format {
    /// The format of `path`.
    pub fn of(path: &Path) -> Result<Format, CliError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("exr") => Ok(Format::Exr),
            Some("npy") => Ok(Format::Npy),
            other => Err(CliError::Invalid {
                option: "-o",
                message: format!(
                    "'{}': unsupported output format {}; allowed: .png, .exr, .npy",
                    path.display(),
                    other
                        .map(|e| format!("'.{e}'"))
                        .unwrap_or_else(|| "(no extension)".into())
                ),
            }),
        }
    }

    /// The file extension of this format.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Exr => "exr",
            Format::Npy => "npy",
        }
    }

    /// The size limit of this format: every format streams in row bands,
    /// so [`SizeLimit::STREAMED`].
    pub fn size_limit(self) -> SizeLimit {
        SizeLimit::STREAMED
    }
}

pub use proctex_graph::Encoding;

/// Something that renders bands of rows.
pub trait BandSource: Sync {
    /// Image width.
    fn width(&self) -> usize;
    /// Image height.
    fn height(&self) -> usize;
    /// Linear RGB of rows `y0..y0 + out.len() / width`.
    fn band_rgb(&self, y0: usize, out: &mut [Vec3]);
    /// Scalar value of rows `y0..`.
    fn band_scalar(&self, y0: usize, out: &mut [f32]);
    /// Slices of a volume stacked along the rows (1 for an image): NPY
    /// files get the shape `(slices, height / slices, width)`.
    fn slices(&self) -> usize {
        1
    }
    /// Stored bytes of rows `y0..` in `layout` (one channel: the scalar;
    /// three: the colour), converted in parallel.
    fn band_bytes(&self, y0: usize, layout: Layout, out: &mut [u8]) {
        let w = self.width();
        let stride = w * layout.bytes_per_pixel();
        let n = out.len() / stride.max(1);
        if layout.channels == 1 {
            let mut v = vec![0.0; n * w];
            self.band_scalar(y0, &mut v);
            out.par_chunks_mut(stride)
                .zip(v.par_chunks(w))
                .for_each(|(o, s)| layout.encode_scalar(s, o));
        } else {
            let mut v = vec![Vec3::ZERO; n * w];
            self.band_rgb(y0, &mut v);
            out.par_chunks_mut(stride)
                .zip(v.par_chunks(w))
                .for_each(|(o, s)| layout.encode_rgb(s, o));
        }
    }
}

impl BandSource for proctex_graph::bake::Bake<'_> {
    fn width(&self) -> usize {
        proctex_graph::bake::Bake::width(self)
    }
    fn height(&self) -> usize {
        proctex_graph::bake::Bake::height(self)
    }
    fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        proctex_graph::bake::Bake::band_rgb(self, y0, out);
    }
    fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        proctex_graph::bake::Bake::band_scalar(self, y0, out);
    }
    fn band_bytes(&self, y0: usize, layout: Layout, out: &mut [u8]) {
        proctex_graph::bake::Bake::band_bytes(self, y0, layout, out);
    }
}

/// The first non-finite sample of a band of rows starting at `y0`, as
/// `(x, y, value)`: `per_pixel` samples a pixel, `width` pixels a row.
fn first_non_finite(
    samples: impl Iterator<Item = f32>,
    per_pixel: usize,
    width: usize,
    y0: usize,
) -> Option<(usize, usize, f32)> {
    samples
        .enumerate()
        .find(|(_, v)| !v.is_finite())
        .map(|(i, v)| {
            let px = i / per_pixel.max(1);
            (px % width.max(1), y0 + px / width.max(1), v)
        })
}

fn non_finite(path: &Path, (x, y, v): (usize, usize, f32)) -> CliError {
    CliError::NonFinite {
        path: path.to_path_buf(),
        x,
        y,
        value: format!("{v}"),
    }
}

fn bands(width: usize, height: usize) -> impl Iterator<Item = (usize, usize)> {
    let rows = (BAND_PIXELS / width.max(1)).clamp(1, height.max(1));
    (0..height)
        .step_by(rows)
        .map(move |y| (y, rows.min(height - y)))
}

/// Streams a PNG of `depth` 8 or 16 bits: pixels are evaluated and
/// converted in parallel band by band ([`BandSource::band_bytes`]), and
/// each band is filtered and compressed in parallel segments (fdeflate, the
/// `png` crate's fast mode) while the next one is evaluated
/// ([`proctex::encode::write_png`]).
pub fn write_png(
    src: &dyn BandSource,
    enc: Encoding,
    depth: u8,
    out: &mut AtomicFile,
    progress: &dyn Fn(usize),
) -> Result<(), CliError> {
    let (w, h) = (src.width(), src.height());
    let path = out.target().to_path_buf();
    let layout = Layout {
        channels: if enc == Encoding::Scalar { 1 } else { 3 },
        depth: if depth == 16 { 16 } else { 8 },
        srgb: enc == Encoding::Color,
    };
    let rows = (BAND_PIXELS / w.max(1)).clamp(1, h.max(1));
    proctex::encode::write_png(
        out.writer(),
        w as u32,
        h as u32,
        layout,
        rows,
        &|y0, bytes| src.band_bytes(y0, layout, bytes),
        &mut |n| progress(n),
    )
    .map_err(|e| png_error(&path, e))
}

/// A PNG encoder's error for the file `path`: I/O as [`CliError::Write`],
/// the rest as [`CliError::Encode`].
pub fn png_error(path: &Path, e: png::EncodingError) -> CliError {
    match e {
        png::EncodingError::IoError(e) => CliError::Write {
            path: path.to_path_buf(),
            source: e,
        },
        other => CliError::Encode {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    }
}

/// Streams a NumPy `.npy` (version 1.0, `<f4`, C order): shape `(H, W)` for
/// scalars, `(H, W, 3)` for colours (linear values, unclamped); a volume of
/// `D` slices ([`BandSource::slices`]) `(D, H, W)` or `(D, H, W, 3)`.
///
/// # Errors
/// [`CliError::NonFinite`] at the first band holding a NaN or infinite
/// value (the caller's [`AtomicFile`] is then dropped: no file).
pub fn write_npy(
    src: &dyn BandSource,
    enc: Encoding,
    out: &mut AtomicFile,
    progress: &dyn Fn(usize),
) -> Result<(), CliError> {
    let (w, h) = (src.width(), src.height());
    let mut npy = NpyStream::new(out, enc, w, h, src.slices())?;
    let mut rgb = Vec::new();
    let mut grey = Vec::new();
    for (y0, n) in bands(w, h) {
        if enc == Encoding::Scalar {
            grey.resize(n * w, 0.0);
            src.band_scalar(y0, &mut grey);
            npy.push_scalar(&grey)?;
        } else {
            rgb.resize(n * w, Vec3::ZERO);
            src.band_rgb(y0, &mut rgb);
            npy.push_rgb(&rgb)?;
        }
        progress(n);
    }
    Ok(())
}

/// A `.npy` written by pushing its rows in order ([`write_npy`]'s format):
/// the header first, then each band's samples, refusing a NaN or infinite
/// value ([`CliError::NonFinite`], naming the pixel).
pub struct NpyStream<'a> {
    out: &'a mut AtomicFile,
    width: usize,
    /// Rows pushed so far.
    y: usize,
    bytes: Vec<u8>,
}

impl<'a> NpyStream<'a> {
    /// Writes the header of a `width x height` array (`(H, W)` for a
    /// scalar, `(H, W, 3)` for colours; `slices > 1` stacks a volume of
    /// `height / slices`-row slices).
    ///
    /// # Errors
    /// [`CliError::Write`] when writing fails.
    pub fn new(
        out: &'a mut AtomicFile,
        enc: Encoding,
        width: usize,
        height: usize,
        slices: usize,
    ) -> Result<Self, CliError> {
        let d = slices.max(1);
        let mut shape = if d > 1 {
            vec![d, height / d, width]
        } else {
            vec![height, width]
        };
        if enc != Encoding::Scalar {
            shape.push(3);
        }
        let bytes = proctex::table::load::npy_header(&shape);
        let mut s = NpyStream {
            out,
            width,
            y: 0,
            bytes,
        };
        s.flush()?;
        Ok(s)
    }

    /// The file being written.
    pub fn target(&self) -> &Path {
        self.out.target()
    }

    fn flush(&mut self) -> Result<(), CliError> {
        let r = self.out.writer().write_all(&self.bytes);
        self.bytes.clear();
        r.map_err(|e| self.out.err(e))
    }

    /// Appends rows of a scalar array.
    ///
    /// # Errors
    /// [`CliError::NonFinite`] or [`CliError::Write`].
    pub fn push_scalar(&mut self, rows: &[f32]) -> Result<(), CliError> {
        if let Some(bad) = first_non_finite(rows.iter().copied(), 1, self.width, self.y) {
            return Err(non_finite(self.out.target(), bad));
        }
        self.bytes.extend(rows.iter().flat_map(|v| v.to_le_bytes()));
        self.y += rows.len() / self.width.max(1);
        self.flush()
    }

    /// Appends rows of a colour array.
    ///
    /// # Errors
    /// [`CliError::NonFinite`] or [`CliError::Write`].
    pub fn push_rgb(&mut self, rows: &[Vec3]) -> Result<(), CliError> {
        let samples = rows.iter().flat_map(|c| [c.x, c.y, c.z]);
        if let Some(bad) = first_non_finite(samples, 3, self.width, self.y) {
            return Err(non_finite(self.out.target(), bad));
        }
        self.bytes.extend(
            rows.iter()
                .flat_map(|c| [c.x, c.y, c.z])
                .flat_map(f32::to_le_bytes),
        );
        self.y += rows.len() / self.width.max(1);
        self.flush()
    }
}

/// Rows per band of a streamed EXR of width `w`: a whole number of tile
/// rows, about [`BAND_PIXELS`] pixels (a map set bakes all its maps in
/// these bands, see [`crate::set`]).
pub fn exr_band_rows(w: usize) -> usize {
    (BAND_PIXELS / w.max(1)).max(1).next_multiple_of(EXR_TILE)
}

/// Streams a 32-bit float OpenEXR (RGB, or one `Y` channel for scalars),
/// linear values, in row bands: RLE-compressed 64 x 64 tiles written in
/// increasing y through the `exr` crate's block API, each band of rows
/// evaluated once when the first tile that needs it is encoded. Memory is
/// one band of pixels plus the tile offset table (8 bytes a tile), not the
/// image.
///
/// # Errors
/// [`CliError::NonFinite`] for a NaN or infinite value (found while
/// encoding, reported once the stream ends: the file is not committed).
pub fn write_exr(
    src: &dyn BandSource,
    enc: Encoding,
    out: &mut AtomicFile,
    progress: &dyn Fn(usize),
) -> Result<(), CliError> {
    use exr::block::{writer::ChunksWriter, BlockIndex, UncompressedBlock};
    use exr::meta::attribute::{ChannelDescription, LevelMode, SampleType, Text, TileDescription};
    use exr::meta::header::Header;
    use exr::meta::BlockDescription;
    use exr::prelude::{Compression, LineOrder, Vec2};
    let (w, h) = (src.width(), src.height());
    let path = out.target().to_path_buf();
    let fail = |e: exr::error::Error| match e {
        exr::error::Error::Io(e) => CliError::Write {
            path: path.clone(),
            source: e,
        },
        other => CliError::Encode {
            path: path.clone(),
            message: other.to_string(),
        },
    };
    let scalar = enc == Encoding::Scalar;
    // Channels in the file's (alphabetical) order.
    let names: &[&str] = if scalar { &["Y"] } else { &["B", "G", "R"] };
    let channels = names
        .iter()
        .map(|n| ChannelDescription::new(*n, SampleType::F32, true))
        .collect();
    let header = Header::new(Text::from("proctex"), (w, h), channels).with_encoding(
        Compression::RLE,
        BlockDescription::Tiles(TileDescription {
            tile_size: Vec2(EXR_TILE, EXR_TILE),
            level_mode: LevelMode::Singular,
            rounding_mode: exr::math::RoundingMode::Down,
        }),
        LineOrder::Increasing,
    );
    let band_rows = exr_band_rows(w);
    let mut band_y0 = 0usize;
    let mut band_n = 0usize;
    let mut rgb: Vec<Vec3> = Vec::new();
    let mut grey: Vec<f32> = Vec::new();
    let mut bad: Option<(usize, usize, f32)> = None;
    let mut block = |meta_channels: &exr::meta::attribute::ChannelList, index: BlockIndex| {
        let (y0, bh) = (index.pixel_position.y(), index.pixel_size.y());
        if y0 < band_y0 || y0 + bh > band_y0 + band_n {
            // The band of whole tile rows starting at this tile's row.
            band_y0 = y0;
            band_n = band_rows.max(bh).min(h - y0);
            if scalar {
                grey.resize(band_n * w, 0.0);
                src.band_scalar(band_y0, &mut grey);
                if bad.is_none() {
                    bad = first_non_finite(grey.iter().copied(), 1, w, band_y0);
                }
            } else {
                rgb.resize(band_n * w, Vec3::ZERO);
                src.band_rgb(band_y0, &mut rgb);
                if bad.is_none() {
                    let samples = rgb.iter().flat_map(|c| [c.x, c.y, c.z]);
                    bad = first_non_finite(samples, 3, w, band_y0);
                }
            }
            progress(band_n);
        }
        UncompressedBlock::from_lines(meta_channels, index, |line| {
            let (x, y) = (line.location.position.x(), line.location.position.y());
            let row = (y - band_y0) * w + x;
            let n = line.location.sample_count;
            let ch = line.location.channel;
            // `write_samples` fails only on a length mismatch, which the
            // block layout rules out.
            let _ = if scalar {
                line.write_samples_from_slice(&grey[row..row + n])
            } else {
                let c = &rgb[row..row + n];
                line.write_samples(|i| match ch {
                    0 => c[i].z,
                    1 => c[i].y,
                    _ => c[i].x,
                })
            };
        })
    };
    exr::block::write(
        out.writer(),
        exr::meta::Headers::from_vec(vec![header]),
        true,
        |meta, chunks| {
            let list = meta.headers[0].channels.clone();
            let blocks = meta.collect_ordered_blocks(|index| block(&list, index));
            chunks
                .on_progress(|_| {})
                .compress_all_blocks_sequential(&meta, blocks)
        },
    )
    .map_err(fail)?;
    match bad {
        Some(b) => Err(non_finite(&path, b)),
        None => Ok(()),
    }
}
