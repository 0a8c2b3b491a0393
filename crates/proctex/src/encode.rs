//! The output stage: turning linear values into stored samples, and
//! streaming them into a PNG. Every PNG proctex writes (bakes, tables,
//! renders, galleries, spectra, the playground's exports) goes through
//! [`write_png`] or [`png_bytes`]; JPEG and OpenEXR go through the `image`
//! and `exr` crates.
//!
//! A bake spends most of its time evaluating the texture; the rest is
//! converting linear values to stored samples (sRGB or linear, 8 or 16
//! bits), PNG row filtering and compression. Conversion runs per row inside
//! the parallel evaluation (`proctex_graph::bake::Bake::band_bytes`). Filtering
//! and compression run in parallel too: a PNG's pixel data is one zlib
//! stream, but deflate lets it be cut into blocks that each end on a byte
//! boundary (a sync flush), and PNG filters look only at the row above, so
//! [`write_png`] filters and compresses fixed segments of rows
//! independently with `fdeflate` (the `png` crate's `Compression::Fast`),
//! concatenates them and combines their Adler-32 checksums, overlapping
//! band k's compression with the evaluation of band k + 1. The bytes
//! written depend only on the pixels, never on the thread count or band
//! size.

use crate::color::{linear_to_srgb, linear_to_srgb8};
use glam::Vec3;
use rayon::prelude::*;
use std::io::Write;

/// How linear values become stored samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Samples per pixel: 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGB +
    /// alpha). Alpha is always stored linearly.
    pub channels: u8,
    /// Bits per sample: 8 or 16 (16-bit samples are big-endian, as PNG
    /// stores them).
    pub depth: u8,
    /// Encode with the sRGB curve (colour) or store linearly (data,
    /// scalars).
    pub srgb: bool,
}

impl Layout {
    /// 8-bit sRGB RGB: colour pictures.
    pub const SRGB8: Layout = Layout {
        channels: 3,
        depth: 8,
        srgb: true,
    };

    /// Bytes per pixel (1 to 6).
    #[must_use]
    pub const fn bytes_per_pixel(&self) -> usize {
        self.channels as usize * if self.depth == 16 { 2 } else { 1 }
    }

    #[inline]
    fn put(&self, srgb8: &Srgb8, v: f32, out: &mut [u8]) -> usize {
        if self.depth == 16 {
            let v = if self.srgb { linear_to_srgb(v) } else { v };
            out[..2].copy_from_slice(&unorm16(v).to_be_bytes());
            2
        } else {
            out[0] = if self.srgb {
                srgb8.encode(v)
            } else {
                unorm8(v)
            };
            1
        }
    }

    /// Encodes a row of linear RGB into `out` (`src.len() *
    /// bytes_per_pixel()` bytes). With one channel only the red component is
    /// stored. Values are clamped to `[0, 1]` after the optional sRGB curve;
    /// NaN stores 0.
    ///
    /// # Panics
    /// If `out` is shorter than `src.len() * bytes_per_pixel()`.
    pub fn encode_rgb(&self, src: &[Vec3], out: &mut [u8]) {
        let t = Srgb8::get();
        let mut k = 0;
        for c in src {
            k += self.put(t, c.x, &mut out[k..]);
            if self.channels == 3 {
                k += self.put(t, c.y, &mut out[k..]);
                k += self.put(t, c.z, &mut out[k..]);
            }
        }
    }

    /// Encodes interleaved samples (`channels` per pixel, alpha last when
    /// there is one) into `out`: colour samples as [`Self::encode_rgb`]
    /// does, alpha linearly. Clamped to `[0, 1]`, NaN stores 0.
    ///
    /// # Panics
    /// If `src.len()` is not a multiple of `channels` or `out` is shorter
    /// than `src.len() / channels * bytes_per_pixel()`.
    pub fn encode_interleaved(&self, src: &[f32], out: &mut [u8]) {
        let t = Srgb8::get();
        let ch = usize::from(self.channels);
        assert!(
            ch > 0 && src.len().is_multiple_of(ch),
            "samples are whole pixels"
        );
        let alpha = if ch % 2 == 0 { ch - 1 } else { ch };
        let linear = Layout {
            srgb: false,
            ..*self
        };
        let mut k = 0;
        for (i, &v) in src.iter().enumerate() {
            let l = if i % ch < alpha { self } else { &linear };
            k += l.put(t, v, &mut out[k..]);
        }
    }

    /// Encodes a row of scalars into `out` (grey; with three channels the
    /// value is repeated). Clamped to `[0, 1]`, NaN stores 0.
    ///
    /// # Panics
    /// If `out` is shorter than `src.len() * bytes_per_pixel()`.
    pub fn encode_scalar(&self, src: &[f32], out: &mut [u8]) {
        let t = Srgb8::get();
        let mut k = 0;
        for &v in src {
            for _ in 0..self.channels {
                k += self.put(t, v, &mut out[k..]);
            }
        }
    }
}

/// [`linear_to_srgb8`] without a `powf` per call. Threshold `k` is the
/// smallest `f32` that `linear_to_srgb8` maps to `k` or more, found by
/// bisection over the bit patterns of `[0, 1]` with `linear_to_srgb8`
/// itself. A value, clamped to `[0, 1]`, is looked up by its top bits
/// (`bits >> 16`: buckets of 2^16 ulps): each bucket holds the code at its
/// start and the one threshold inside it, if any (adjacent thresholds are
/// at least ~2^17 ulps apart, checked when the table is built). The lookup
/// equals `linear_to_srgb8` exactly because that function is monotonic
/// (checked for every `f32` of its `powf` branch by the test
/// `srgb8_table_equals_linear_to_srgb8_everywhere`; below 0.0031308 it is
/// linear), and both give 0 for NaN and values below 0 and 255 above 1.
struct Srgb8 {
    /// `bits >> 16` of the first bucket that is not all code 0.
    base: u32,
    /// Per bucket from `base`: the code at the bucket's start, and the
    /// threshold to the next code inside it (`+inf` if none).
    buckets: Vec<(u8, f32)>,
}

impl Srgb8 {
    fn get() -> &'static Srgb8 {
        static T: std::sync::OnceLock<Srgb8> = std::sync::OnceLock::new();
        T.get_or_init(|| {
            let mut t = [0u32; 256];
            for (k, t) in t.iter_mut().enumerate().skip(1) {
                // Smallest bits in [0, 1.0] with code >= k (1.0 gives 255).
                let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
                while lo < hi {
                    let mid = lo + (hi - lo) / 2;
                    if usize::from(linear_to_srgb8(f32::from_bits(mid))) >= k {
                        hi = mid;
                    } else {
                        lo = mid + 1;
                    }
                }
                *t = lo;
            }
            let base = t[1] >> 16;
            let last = 1.0f32.to_bits() >> 16;
            let mut buckets = vec![(0u8, f32::INFINITY); (last - base + 1) as usize];
            let mut code = 0usize;
            for (i, b) in buckets.iter_mut().enumerate() {
                let start = (base + i as u32) << 16;
                while code < 255 && t[code + 1] <= start {
                    code += 1;
                }
                let mut thr = f32::INFINITY;
                if code < 255 && t[code + 1] >> 16 == start >> 16 {
                    thr = f32::from_bits(t[code + 1]);
                    // Two thresholds in one bucket would need a finer table.
                    assert!(code + 2 > 255 || t[code + 2] >> 16 != start >> 16);
                }
                *b = (code as u8, thr);
            }
            Srgb8 { base, buckets }
        })
    }

    #[inline]
    fn encode(&self, v: f32) -> u8 {
        // NaN and negatives to 0, above 1 to 1.
        let v = if v >= 0.0 { v.min(1.0) } else { 0.0 };
        // Below the first threshold the subtraction wraps: no bucket, 0.
        match self
            .buckets
            .get((v.to_bits() >> 16).wrapping_sub(self.base) as usize)
        {
            Some(&(code, thr)) => code + u8::from(v >= thr),
            None => 0,
        }
    }
}

/// `[0, 1]` to an 8-bit code, rounded to nearest (NaN -> 0).
#[inline]
#[must_use]
pub fn unorm8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// `[0, 1]` to a 16-bit code, rounded to nearest (NaN -> 0).
#[inline]
#[must_use]
pub fn unorm16(v: f32) -> u16 {
    (v.clamp(0.0, 1.0) * 65535.0).round() as u16
}

/// Raw bytes (whole rows, at least one) per compressed segment: the unit of
/// parallel compression. A segment's framing (fdeflate's 53-byte block
/// header, a 5-byte sync flush, a 12-byte chunk) is ~0.3 % of its output at
/// typical ratios, and a 256-row band of a 4096-wide image has 8-24
/// segments to spread over the workers.
const SEGMENT_BYTES: usize = 1 << 18;

/// Streams a `width x height` PNG of `layout` into `writer`, asking
/// `fill(y0, bytes)` for the stored bytes of rows `y0 .. y0 + bytes.len() /
/// (width * bytes_per_pixel)` in bands of about `band_rows` rows (rounded up
/// to whole compression segments). `fill` should be parallel itself: band
/// k is compressed, in parallel segments, while band k + 1 is filled.
/// `progress(rows)` is called after each band is written. An sRGB chunk is
/// written when `layout.srgb`.
///
/// Compression: each segment of rows (about 256 KiB, a fixed function of
/// the row size, so independent of bands and threads) is row-filtered
/// (adaptive: the filter of least absolute sum, as the `png` crate's
/// `Filter::Adaptive`) and compressed with `fdeflate` (the `png` crate's
/// `Compression::Fast`) as one non-final deflate block ended by a sync
/// flush; the blocks concatenate into the image's single zlib stream, whose
/// Adler-32 is combined from the segments'. One IDAT chunk per segment. The
/// bytes written depend only on the pixels, never on the thread count or
/// band size.
///
/// # Errors
/// The encoder's error (I/O errors as [`png::EncodingError::IoError`]).
pub fn write_png<W: Write + Send>(
    writer: W,
    width: u32,
    height: u32,
    layout: Layout,
    band_rows: usize,
    fill: &(dyn Fn(usize, &mut [u8]) + Sync),
    progress: &mut dyn FnMut(usize),
) -> Result<(), png::EncodingError> {
    let stride = width as usize * layout.bytes_per_pixel();
    let seg_rows = (SEGMENT_BYTES / stride.max(1)).max(1);
    write_png_segmented(
        writer, width, height, layout, band_rows, seg_rows, fill, progress,
    )
}

/// A whole PNG in memory from stored samples (`width * height *
/// layout.bytes_per_pixel()` bytes, as [`Layout`]'s encoders write them):
/// for the small images (renders, galleries, spectra, tables) that need no
/// streaming.
///
/// # Errors
/// The encoder's error, or a `data` of the wrong length.
pub fn png_bytes(
    width: u32,
    height: u32,
    layout: Layout,
    data: &[u8],
) -> Result<Vec<u8>, png::EncodingError> {
    let stride = width as usize * layout.bytes_per_pixel();
    if data.len() != stride * height as usize {
        return Err(png::EncodingError::IoError(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!(
                "{} bytes of samples for a {width} x {height} image of {} bytes a pixel",
                data.len(),
                layout.bytes_per_pixel()
            ),
        )));
    }
    let mut out = Vec::new();
    write_png(
        &mut out,
        width,
        height,
        layout,
        256,
        &|y0, rows| rows.copy_from_slice(&data[y0 * stride..y0 * stride + rows.len()]),
        &mut |_| {},
    )?;
    Ok(out)
}

/// A linear-RGB image as an 8-bit sRGB PNG in memory.
///
/// # Errors
/// As [`png_bytes`].
pub fn png_srgb8(width: u32, height: u32, pixels: &[Vec3]) -> Result<Vec<u8>, png::EncodingError> {
    let layout = Layout::SRGB8;
    let mut data = vec![0u8; pixels.len() * 3];
    layout.encode_rgb(pixels, &mut data);
    png_bytes(width, height, layout, &data)
}

/// The PNG header chunks of `layout`.
fn png_header<W: Write>(
    writer: W,
    width: u32,
    height: u32,
    layout: Layout,
) -> Result<png::Writer<W>, png::EncodingError> {
    png_encoder(writer, width, height, layout).write_header()
}

/// An animated PNG (APNG) of `frames` frames shown `delay = (num, den)`
/// seconds each, looping forever: `fill(i, samples)` writes frame `i`'s
/// stored samples (`width * height * layout.bytes_per_pixel()` bytes, as
/// [`Layout`]'s encoders write them). Frame 0 is also the still image a
/// viewer without APNG support shows. Frames are compressed one after the
/// other (the `png` crate's `Compression::Fast`), holding one frame.
///
/// # Errors
/// The encoder's error (I/O errors as [`png::EncodingError::IoError`]);
/// `frames == 0` or a zero `delay.1` is a parameter error.
pub fn write_apng<W: Write>(
    writer: W,
    width: u32,
    height: u32,
    layout: Layout,
    frames: u32,
    delay: (u16, u16),
    fill: &mut dyn FnMut(u32, &mut [u8]),
) -> Result<(), png::EncodingError> {
    let mut e = png_encoder(writer, width, height, layout);
    e.set_animated(frames, 0)?;
    e.set_frame_delay(delay.0, delay.1)?;
    let mut w = e.write_header()?;
    let mut data = vec![0u8; width as usize * height as usize * layout.bytes_per_pixel()];
    for i in 0..frames {
        fill(i, &mut data);
        w.write_image_data(&data)?;
    }
    w.finish()
}

/// A PNG encoder set up for `layout` (colour type, depth, sRGB chunk).
fn png_encoder<W: Write>(
    writer: W,
    width: u32,
    height: u32,
    layout: Layout,
) -> png::Encoder<'static, W> {
    let mut e = png::Encoder::new(writer, width, height);
    e.set_color(match layout.channels {
        1 => png::ColorType::Grayscale,
        2 => png::ColorType::GrayscaleAlpha,
        4 => png::ColorType::Rgba,
        _ => png::ColorType::Rgb,
    });
    e.set_depth(if layout.depth == 16 {
        png::BitDepth::Sixteen
    } else {
        png::BitDepth::Eight
    });
    e.set_compression(png::Compression::Fast);
    if layout.srgb {
        e.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    }
    e
}

/// The `(first row, rows)` bands of a `height`-row image.
fn bands(height: usize, rows: usize) -> Vec<(usize, usize)> {
    (0..height)
        .step_by(rows.max(1))
        .map(|y| (y, rows.min(height - y)))
        .collect()
}

/// Fills a `height`-row image of `stride`-byte rows in bands of `rows`
/// rows and hands each band to `write` in order, band k written while
/// band k + 1 is filled; `progress` hears the rows of each written band.
fn pipeline_bands<E: Send>(
    height: usize,
    rows: usize,
    stride: usize,
    fill: &(dyn Fn(usize, &mut [u8]) + Sync),
    progress: &mut dyn FnMut(usize),
    mut write: impl FnMut(&[u8]) -> Result<(), E> + Send,
) -> Result<(), E> {
    let bands = bands(height, rows);
    let mut cur = vec![0u8; rows * stride];
    let mut next = vec![0u8; rows * stride];
    if let Some(&(y0, n)) = bands.first() {
        fill(y0, &mut cur[..n * stride]);
    }
    for (k, &(_, n)) in bands.iter().enumerate() {
        let following = bands.get(k + 1).copied();
        let (written, ()) = rayon::join(
            || write(&cur[..n * stride]),
            || {
                if let Some((y1, n1)) = following {
                    fill(y1, &mut next[..n1 * stride]);
                }
            },
        );
        written?;
        progress(n);
        std::mem::swap(&mut cur, &mut next);
    }
    Ok(())
}

/// [`write_png`] with `seg_rows` rows per compressed segment: the bands
/// are pushed into a [`PngStream`], band k compressed while band k + 1 is
/// filled.
#[allow(clippy::too_many_arguments)]
fn write_png_segmented<W: Write + Send>(
    writer: W,
    width: u32,
    height: u32,
    layout: Layout,
    band_rows: usize,
    seg_rows: usize,
    fill: &(dyn Fn(usize, &mut [u8]) + Sync),
    progress: &mut dyn FnMut(usize),
) -> Result<(), png::EncodingError> {
    let stored = !deflate::segments_join();
    let mut png = PngStream::segmented(writer, width, height, layout, seg_rows, stored)?;
    let stride = width as usize * layout.bytes_per_pixel();
    let h = height as usize;
    // Bands of whole segments: each push compresses all it is given.
    let rows = band_rows.max(1).next_multiple_of(seg_rows).min(h.max(1));
    pipeline_bands(h, rows, stride, fill, progress, |band| png.push(band))?;
    png.finish()
}

/// A PNG written by pushing its stored rows in order, in bands of any
/// size: the push counterpart of [`write_png`], for callers that produce
/// several images at once (a material's map set, one band of every map at
/// a time). The bytes equal [`write_png`]'s for the same pixels whatever
/// the band sizes: rows are cut into the same fixed segments (rows left
/// over from a push wait for the next one), each compressed in parallel.
pub struct PngStream<W: Write> {
    inner: StreamInner<W>,
}

enum StreamInner<W: Write> {
    Segmented {
        w: png::Writer<W>,
        stride: usize,
        bpp: usize,
        seg_rows: usize,
        /// Rows compressed so far, and rows of the image.
        done: usize,
        height: usize,
        /// Rows pushed but not yet compressed (less than a segment).
        pending: Vec<u8>,
        /// The last compressed row (zeros above the image).
        above: Vec<u8>,
        adler: u32,
        /// Stored (uncompressed) deflate blocks: the fallback when the
        /// installed `fdeflate` does not give joinable segments.
        stored: bool,
    },
}

impl<W: Write + Send> PngStream<W> {
    /// Writes the header of a `width x height` PNG of `layout`.
    ///
    /// # Errors
    /// The encoder's error.
    pub fn new(
        writer: W,
        width: u32,
        height: u32,
        layout: Layout,
    ) -> Result<Self, png::EncodingError> {
        let stride = width as usize * layout.bytes_per_pixel();
        let seg_rows = (SEGMENT_BYTES / stride.max(1)).max(1);
        Self::segmented(
            writer,
            width,
            height,
            layout,
            seg_rows,
            !deflate::segments_join(),
        )
    }

    fn segmented(
        writer: W,
        width: u32,
        height: u32,
        layout: Layout,
        seg_rows: usize,
        stored: bool,
    ) -> Result<Self, png::EncodingError> {
        let bpp = layout.bytes_per_pixel();
        let stride = width as usize * bpp;
        Ok(PngStream {
            inner: StreamInner::Segmented {
                w: png_header(writer, width, height, layout)?,
                stride,
                bpp,
                seg_rows,
                done: 0,
                height: height as usize,
                pending: Vec::new(),
                above: vec![0u8; stride],
                adler: 1,
                stored,
            },
        })
    }

    /// Appends whole rows (`bytes.len()` a multiple of the row size, as
    /// [`Layout`]'s encoders write them) and compresses every whole
    /// segment now available, in parallel.
    ///
    /// # Errors
    /// The encoder's error; more rows than the image has.
    pub fn push(&mut self, bytes: &[u8]) -> Result<(), png::EncodingError> {
        match &mut self.inner {
            StreamInner::Segmented {
                w,
                stride,
                bpp,
                seg_rows,
                done,
                height,
                pending,
                above,
                adler,
                stored,
            } => {
                let (stride, bpp, seg_rows, stored) = (*stride, *bpp, *seg_rows, *stored);
                let too_many = || {
                    png::EncodingError::IoError(std::io::Error::new(
                        std::io::ErrorKind::InvalidInput,
                        "more rows pushed than the PNG has",
                    ))
                };
                if stride == 0 || !bytes.len().is_multiple_of(stride) {
                    return Err(png::EncodingError::IoError(std::io::Error::new(
                        std::io::ErrorKind::InvalidInput,
                        "a push of part of a row",
                    )));
                }
                let held = pending.len() / stride;
                let rows = held + bytes.len() / stride;
                if *done + rows > *height {
                    return Err(too_many());
                }
                // Whole segments, or everything when the image ends here.
                let last = *done + rows == *height;
                let take = if last {
                    rows
                } else {
                    rows / seg_rows * seg_rows
                };
                if take == 0 {
                    pending.extend_from_slice(bytes);
                    return Ok(());
                }
                let joined;
                let all: &[u8] = if held == 0 {
                    bytes
                } else {
                    pending.extend_from_slice(bytes);
                    joined = std::mem::take(pending);
                    &joined
                };
                let cur = &all[..take * stride];
                let mut segments = (0..take.div_ceil(seg_rows))
                    .into_par_iter()
                    .map(|s| {
                        let r0 = s * seg_rows;
                        let r1 = (r0 + seg_rows).min(take);
                        let prev = if r0 == 0 {
                            &above[..]
                        } else {
                            &cur[(r0 - 1) * stride..r0 * stride]
                        };
                        let rows = &cur[r0 * stride..r1 * stride];
                        if stored {
                            Ok(deflate::segment_stored(prev, rows, stride, bpp))
                        } else {
                            deflate::segment(prev, rows, stride, bpp)
                        }
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                let count = segments.len();
                for (i, seg) in segments.iter_mut().enumerate() {
                    *adler = deflate::adler32_combine(*adler, seg.adler, seg.raw_len);
                    if last && i + 1 == count {
                        seg.bytes.extend_from_slice(&deflate::FINAL_BLOCK);
                        seg.bytes.extend_from_slice(&adler.to_be_bytes());
                    }
                    // Only the image's first segment keeps fdeflate's zlib header.
                    let skip = if *done == 0 && i == 0 {
                        0
                    } else {
                        deflate::ZLIB_HEADER.len()
                    };
                    w.write_chunk(png::chunk::IDAT, &seg.bytes[skip..])?;
                }
                above.copy_from_slice(&cur[(take - 1) * stride..take * stride]);
                *done += take;
                let rest = all[take * stride..].to_vec();
                *pending = rest;
                Ok(())
            }
        }
    }

    /// Ends the image.
    ///
    /// # Errors
    /// The encoder's error; fewer rows pushed than the image has.
    pub fn finish(self) -> Result<(), png::EncodingError> {
        match self.inner {
            StreamInner::Segmented {
                mut w,
                done,
                height,
                adler,
                ..
            } => {
                if done != height {
                    return Err(png::EncodingError::IoError(std::io::Error::new(
                        std::io::ErrorKind::InvalidInput,
                        format!("{done} of the PNG's {height} rows were pushed"),
                    )));
                }
                if height == 0 {
                    let mut z = deflate::ZLIB_HEADER.to_vec();
                    z.extend_from_slice(&deflate::FINAL_BLOCK);
                    z.extend_from_slice(&adler.to_be_bytes());
                    w.write_chunk(png::chunk::IDAT, &z)?;
                }
                w.finish()
            }
        }
    }
}

/// The serial writer: the `png` crate's stream writer (`Compression::Fast`,
/// adaptive filters), band k compressed while band k + 1 is filled. Same
/// arguments and pixels as [`write_png`]. `write_png` uses it only if the
/// installed `fdeflate` does not produce the stream shape that
/// `deflate::segment` relies on; public as the reference the parallel
/// writer is measured against.
///
/// # Errors
/// As [`write_png`].
pub fn write_png_serial<W: Write + Send>(
    writer: W,
    width: u32,
    height: u32,
    layout: Layout,
    band_rows: usize,
    fill: &(dyn Fn(usize, &mut [u8]) + Sync),
    progress: &mut dyn FnMut(usize),
) -> Result<(), png::EncodingError> {
    let mut w = png_header(writer, width, height, layout)?;
    {
        let mut stream = w.stream_writer_with_size(1 << 20)?;
        let stride = width as usize * layout.bytes_per_pixel();
        let h = height as usize;
        let rows = band_rows.clamp(1, h.max(1));
        pipeline_bands(h, rows, stride, fill, progress, |band| {
            stream.write_all(band)
        })?;
        stream.finish()?;
    }
    w.finish()
}

/// PNG row filtering (PNG spec, section 9) and the deflate segments.
mod deflate {
    use std::io;
    use std::sync::OnceLock;

    /// fdeflate's zlib header (deflate, 32 KiB window, fastest level).
    pub(super) const ZLIB_HEADER: [u8; 2] = [0x78, 0x01];

    /// A final fixed-Huffman block holding only end-of-block: BFINAL = 1,
    /// BTYPE = 01, then the 7-bit code 0, padded (what zlib writes for an
    /// empty final flush).
    pub(super) const FINAL_BLOCK: [u8; 2] = [0x03, 0x00];

    /// One compressed segment.
    pub(super) struct Segment {
        /// fdeflate's zlib header, then a non-final deflate block ended by
        /// a sync flush (an empty stored block), byte-aligned.
        pub bytes: Vec<u8>,
        /// Adler-32 of the segment's filtered bytes.
        pub adler: u32,
        /// Number of filtered bytes (rows times `1 + stride`).
        pub raw_len: usize,
    }

    /// Filters the rows of `band` (`stride` bytes each; `prev` is the row
    /// above the first) and compresses them into a [`Segment`].
    pub(super) fn segment(
        prev: &[u8],
        band: &[u8],
        stride: usize,
        bpp: usize,
    ) -> io::Result<Segment> {
        let n = band.len().checked_div(stride).unwrap_or(0);
        let mut z = fdeflate::Compressor::new(Vec::with_capacity(band.len() / 4 + 64))?;
        let mut best = vec![0u8; stride + 1];
        let mut trial = vec![0u8; stride + 1];
        let mut above = prev;
        for r in 0..n {
            let row = &band[r * stride..(r + 1) * stride];
            filter_adaptive(bpp, above, row, &mut best, &mut trial);
            z.write_data(&best)?;
            above = row;
        }
        if stride == 0 {
            // Rows of no pixels are just their filter-type bytes.
            z.write_data(&vec![0u8; n])?;
        }
        let (bytes, adler) = unfinal(z.finish()?).ok_or_else(|| {
            io::Error::other("fdeflate stream not in the single-block form expected")
        })?;
        Ok(Segment {
            bytes,
            adler,
            raw_len: n * (stride + 1),
        })
    }

    /// [`segment`] with the filtered rows in stored (uncompressed) deflate
    /// blocks: always joinable, for an `fdeflate` whose streams
    /// [`segments_join`] rejects. Starts with the zlib header like
    /// [`segment`]'s output.
    pub(super) fn segment_stored(prev: &[u8], band: &[u8], stride: usize, bpp: usize) -> Segment {
        let n = band.len().checked_div(stride).unwrap_or(0);
        let mut raw = Vec::with_capacity(n * (stride + 1));
        let mut best = vec![0u8; stride + 1];
        let mut trial = vec![0u8; stride + 1];
        let mut above = prev;
        for r in 0..n {
            let row = &band[r * stride..(r + 1) * stride];
            filter_adaptive(bpp, above, row, &mut best, &mut trial);
            raw.extend_from_slice(&best);
            above = row;
        }
        if stride == 0 {
            raw.resize(n, 0);
        }
        let mut bytes = ZLIB_HEADER.to_vec();
        for block in raw.chunks(0xffff) {
            let len = block.len() as u16;
            bytes.push(0);
            bytes.extend_from_slice(&len.to_le_bytes());
            bytes.extend_from_slice(&(!len).to_le_bytes());
            bytes.extend_from_slice(block);
        }
        Segment {
            bytes,
            adler: adler32(&raw),
            raw_len: raw.len(),
        }
    }

    /// Adler-32 of `data` (RFC 1950).
    pub(super) fn adler32(data: &[u8]) -> u32 {
        const BASE: u32 = 65521;
        let (mut a, mut b) = (1u32, 0u32);
        // 5552 bytes keep the sums below 2^32 between reductions (zlib's NMAX).
        for chunk in data.chunks(5552) {
            for &x in chunk {
                a += u32::from(x);
                b += a;
            }
            a %= BASE;
            b %= BASE;
        }
        (b << 16) | a
    }

    /// Turns a complete fdeflate zlib stream into a joinable segment:
    /// returns the header and the block with its BFINAL bit cleared and a
    /// sync flush appended, and the stream's Adler-32.
    ///
    /// fdeflate 0.3 writes one dynamic-Huffman block with a fixed code
    /// (BFINAL = 1 in the first bit after the zlib header), then
    /// end-of-block, zero padding and the Adler-32. The code of
    /// end-of-block ends in a 1 bit, so the last set bit of the last block
    /// byte marks the block's end; the sync flush (BFINAL = 0, BTYPE = 00,
    /// padding, LEN = 0, NLEN = 0xffff) starts right after it, reusing the
    /// padding when at least 3 bits are free. [`segments_join`] checks
    /// these facts once at run time.
    fn unfinal(mut v: Vec<u8>) -> Option<(Vec<u8>, u32)> {
        let n = v.len();
        if n < ZLIB_HEADER.len() + 1 + 4 || v[..2] != ZLIB_HEADER || v[2] & 0b111 != 0b101 {
            return None;
        }
        let adler = u32::from_be_bytes(v[n - 4..].try_into().ok()?);
        v.truncate(n - 4);
        let end = *v.last()?;
        if end == 0 || v.len() < 3 {
            return None;
        }
        let used = 8 - end.leading_zeros();
        v[2] &= !1;
        if used > 5 {
            v.push(0);
        }
        v.extend_from_slice(&[0, 0, 0xff, 0xff]);
        Some((v, adler))
    }

    /// Whether segments built from this `fdeflate` join into a valid zlib
    /// stream: checked once, on segments of every length 0..64 (so every
    /// bit alignment of the block end occurs), decoded by fdeflate's own
    /// decompressor (which checks the Adler-32).
    pub(super) fn segments_join() -> bool {
        static OK: OnceLock<bool> = OnceLock::new();
        *OK.get_or_init(|| {
            let mut stream = ZLIB_HEADER.to_vec();
            let mut raw = Vec::new();
            let mut adler = 1;
            for len in 0..64usize {
                let data: Vec<u8> = (0..len)
                    .map(|i| if i % 5 < 2 { 0 } else { (i * 37 + len) as u8 })
                    .collect();
                let Ok(mut z) = fdeflate::Compressor::new(Vec::new()) else {
                    return false;
                };
                if z.write_data(&data).is_err() {
                    return false;
                }
                let Some((seg, a)) = z.finish().ok().and_then(unfinal) else {
                    return false;
                };
                stream.extend_from_slice(&seg[ZLIB_HEADER.len()..]);
                adler = adler32_combine(adler, a, len);
                raw.extend_from_slice(&data);
            }
            stream.extend_from_slice(&FINAL_BLOCK);
            stream.extend_from_slice(&u32::to_be_bytes(adler));
            fdeflate::decompress_to_vec(&stream).is_ok_and(|d| d == raw)
        })
    }

    /// The Adler-32 of `A ++ B` from `adler(A)`, `adler(B)` and `B`'s length
    /// (zlib's `adler32_combine`).
    pub(super) fn adler32_combine(a: u32, b: u32, len_b: usize) -> u32 {
        const BASE: u64 = 65521;
        let rem = len_b as u64 % BASE;
        let (a1, a2) = (u64::from(a & 0xffff), u64::from(a >> 16));
        let (b1, b2) = (u64::from(b & 0xffff), u64::from(b >> 16));
        let s1 = (a1 + b1 + BASE - 1) % BASE;
        let s2 = (rem * a1 % BASE + a2 + b2 + BASE - rem) % BASE;
        (s1 | (s2 << 16)) as u32
    }

    /// Filters `cur` (previous row `prev`, `bpp` bytes per pixel) into
    /// `best` (`1 + cur.len()` bytes: filter type, then the filtered row)
    /// with the filter of least sum of absolute signed bytes, trying Up,
    /// Sub, Avg, Paeth in this order, later winning ties, stopping at a
    /// zero sum (the `png` crate's `Filter::Adaptive`). `trial` is scratch
    /// of the same length.
    pub(super) fn filter_adaptive(
        bpp: usize,
        prev: &[u8],
        cur: &[u8],
        best: &mut Vec<u8>,
        trial: &mut Vec<u8>,
    ) {
        let mut min = u64::MAX;
        for kind in [UP, SUB, AVG, PAETH] {
            trial[0] = kind;
            filter(kind, bpp, prev, cur, &mut trial[1..]);
            let cost = cost(&trial[1..]);
            if cost <= min {
                min = cost;
                std::mem::swap(best, trial);
                if cost == 0 {
                    return;
                }
            }
        }
    }

    pub(super) const SUB: u8 = 1;
    pub(super) const UP: u8 = 2;
    pub(super) const AVG: u8 = 3;
    pub(super) const PAETH: u8 = 4;

    /// Bytes per inner loop of the filters: fixed-size loops the compiler
    /// turns into vector code.
    const CHUNK: usize = 32;

    /// Sum of the bytes read as signed, absolute.
    fn cost(row: &[u8]) -> u64 {
        let mut chunks = row.chunks_exact(CHUNK);
        let mut sum = 0u64;
        for c in &mut chunks {
            // At most 32 * 128: no overflow.
            let mut acc = 0u32;
            for &b in c {
                acc += u32::from((b as i8).unsigned_abs());
            }
            sum += u64::from(acc);
        }
        for &b in chunks.remainder() {
            sum += u64::from((b as i8).unsigned_abs());
        }
        sum
    }

    /// The Paeth predictor (PNG spec 9.4), in fpnge's all-`u8` form.
    #[inline(always)]
    fn paeth(a: u8, b: u8, c: u8) -> u8 {
        let pa = b.max(c) - b.min(c);
        let pb = a.max(c) - a.min(c);
        let pc = if (a < c) == (c < b) {
            pa.max(pb) - pa.min(pb)
        } else {
            255
        };
        if pa <= pb && pa <= pc {
            a
        } else if pb <= pc {
            b
        } else {
            c
        }
    }

    /// Applies filter `kind` (1-4) to `cur` into `out` (`prev`, `cur` and
    /// `out` of one length). Loops over fixed-size chunks of zipped slices
    /// (no indexing), which the compiler turns into vector code.
    pub(super) fn filter(kind: u8, bpp: usize, prev: &[u8], cur: &[u8], out: &mut [u8]) {
        let len = cur.len().min(prev.len()).min(out.len());
        let (prev, cur, out) = (&prev[..len], &cur[..len], &mut out[..len]);
        let k = bpp.min(len);
        let (head, tail) = out.split_at_mut(k);
        // x: the byte, a: left of it, b: above, c: above left.
        let (x, a) = (&cur[k..], &cur[..len - k]);
        let (b, c) = (&prev[k..], &prev[..len - k]);
        let avg = |a: u8, b: u8| (a & b) + ((a ^ b) >> 1);
        match kind {
            SUB => {
                head.copy_from_slice(&cur[..k]);
                predict(tail, x, a, a, a, |a, _, _| a);
            }
            UP => predict(out, cur, prev, prev, prev, |_, b, _| b),
            AVG => {
                for ((o, x), b) in head.iter_mut().zip(cur).zip(prev) {
                    *o = x.wrapping_sub(b >> 1);
                }
                predict(tail, x, a, b, b, |a, b, _| avg(a, b));
            }
            _ => {
                // With no left neighbour the predictor is the byte above.
                for ((o, x), b) in head.iter_mut().zip(cur).zip(prev) {
                    *o = x.wrapping_sub(*b);
                }
                predict(tail, x, a, b, c, paeth);
            }
        }
    }

    /// `o[i] = x[i] - pred(a[i], b[i], c[i])` (wrapping) over fixed-size
    /// chunks of zipped slices (no indexing), which the compiler turns into
    /// vector code for each predictor; unused inputs are never loaded.
    #[inline(always)]
    fn predict(
        o: &mut [u8],
        x: &[u8],
        a: &[u8],
        b: &[u8],
        c: &[u8],
        pred: impl Fn(u8, u8, u8) -> u8,
    ) {
        let mut os = o.chunks_exact_mut(CHUNK);
        let mut xs = x.chunks_exact(CHUNK);
        let mut as_ = a.chunks_exact(CHUNK);
        let mut bs = b.chunks_exact(CHUNK);
        let mut cs = c.chunks_exact(CHUNK);
        for ((((o, x), a), b), c) in (&mut os)
            .zip(&mut xs)
            .zip(&mut as_)
            .zip(&mut bs)
            .zip(&mut cs)
        {
            for i in 0..CHUNK {
                o[i] = x[i].wrapping_sub(pred(a[i], b[i], c[i]));
            }
        }
        for ((((o, x), a), b), c) in os
            .into_remainder()
            .iter_mut()
            .zip(xs.remainder())
            .zip(as_.remainder())
            .zip(bs.remainder())
            .zip(cs.remainder())
        {
            *o = x.wrapping_sub(pred(*a, *b, *c));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_codes() {
        let srgb = Layout {
            channels: 3,
            depth: 8,
            srgb: true,
        };
        let mut b = [0u8; 6];
        srgb.encode_rgb(
            &[Vec3::new(0.0, 0.5, 1.0), Vec3::new(f32::NAN, 2.0, -1.0)],
            &mut b,
        );
        assert_eq!(b, [0, 188, 255, 0, 255, 0]);
        let grey16 = Layout {
            channels: 1,
            depth: 16,
            srgb: false,
        };
        let mut b = [0u8; 4];
        grey16.encode_scalar(&[0.5, 1.0], &mut b);
        assert_eq!(b, [0x80, 0x00, 0xff, 0xff]);
        assert_eq!(grey16.bytes_per_pixel(), 2);
        let lin8 = Layout {
            channels: 3,
            depth: 8,
            srgb: false,
        };
        let mut b = [0u8; 3];
        lin8.encode_scalar(&[0.5], &mut b);
        assert_eq!(b, [128; 3]);
    }

    /// The banded, overlapped writer produces a valid PNG that decodes to
    /// exactly the filled bytes, for band sizes that do and do not divide
    /// the height, and the same file for any band size and thread count.
    #[test]
    fn banded_png_round_trips_and_does_not_depend_on_bands_or_threads() {
        let (w, h) = (37u32, 23u32);
        let layout = Layout {
            channels: 3,
            depth: 16,
            srgb: false,
        };
        let stride = w as usize * layout.bytes_per_pixel();
        let pixel = |y: usize, i: usize| ((y * 131 + i * 7) ^ (i >> 3)) as u8;
        let fill = |y0: usize, out: &mut [u8]| {
            for (r, line) in out.chunks_mut(stride).enumerate() {
                for (i, b) in line.iter_mut().enumerate() {
                    *b = pixel(y0 + r, i);
                }
            }
        };
        let mut files = Vec::new();
        for (rows, threads) in [(1, 1), (5, 2), (23, 2), (100, 3)] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut out = Vec::new();
            let mut seen = 0;
            pool.install(|| {
                write_png(&mut out, w, h, layout, rows, &fill, &mut |n| seen += n).unwrap();
            });
            assert_eq!(seen, h as usize);
            files.push(out);
        }
        assert!(files.windows(2).all(|f| f[0] == f[1]));
        let mut r = png::Decoder::new(std::io::Cursor::new(&files[0]))
            .read_info()
            .unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(info.bit_depth, png::BitDepth::Sixteen);
        for (y, line) in buf.chunks(stride).enumerate() {
            for (i, b) in line.iter().enumerate() {
                assert_eq!(*b, pixel(y, i), "({y}, {i})");
            }
        }
    }

    /// Concatenated IDAT data and decoded pixels of a PNG file.
    fn idat_and_pixels(file: &[u8]) -> (Vec<u8>, Vec<u8>) {
        let mut idat = Vec::new();
        let mut at = 8;
        while at + 12 <= file.len() {
            let len = u32::from_be_bytes(file[at..at + 4].try_into().unwrap()) as usize;
            if &file[at + 4..at + 8] == b"IDAT" {
                idat.extend_from_slice(&file[at + 8..at + 8 + len]);
            }
            at += 12 + len;
        }
        let mut r = png::Decoder::new(std::io::Cursor::new(file))
            .read_info()
            .unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        r.next_frame(&mut buf).unwrap();
        (idat, buf)
    }

    /// The spec's unfiltering (PNG 9.2-9.4, textbook Paeth), as reference.
    fn unfilter(bpp: usize, prev: &[u8], filtered: &[u8]) -> Vec<u8> {
        let (kind, f) = (filtered[0], &filtered[1..]);
        let mut out = vec![0u8; f.len()];
        for i in 0..f.len() {
            let a = if i >= bpp { i16::from(out[i - bpp]) } else { 0 };
            let b = i16::from(prev[i]);
            let c = if i >= bpp {
                i16::from(prev[i - bpp])
            } else {
                0
            };
            let pred = match kind {
                0 => 0,
                1 => a,
                2 => b,
                3 => (a + b) / 2,
                4 => {
                    let p = a + b - c;
                    let (pa, pb, pc) = ((p - a).abs(), (p - b).abs(), (p - c).abs());
                    if pa <= pb && pa <= pc {
                        a
                    } else if pb <= pc {
                        b
                    } else {
                        c
                    }
                }
                _ => panic!("filter type {kind}"),
            };
            out[i] = f[i].wrapping_add(pred as u8);
        }
        out
    }

    proptest::proptest! {
        /// Adaptive filtering inverts exactly under the spec's unfiltering
        /// and picks a filter of least cost among Up, Sub, Avg, Paeth.
        #[test]
        fn adaptive_filter_inverts_and_is_minimal(
            bpp in proptest::sample::select(vec![1usize, 2, 3, 6]),
            prev in proptest::collection::vec(0u8..=255, 0..40),
            seed in 0u64..1000,
            smooth in proptest::bool::ANY,
        ) {
            let cur: Vec<u8> = (0..prev.len())
                .map(|i| {
                    let h = (seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (i % 50)) as u8;
                    if smooth { prev[i].wrapping_add((i / bpp) as u8 & 3) } else { h ^ (i as u8) }
                })
                .collect();
            let cost = |r: &[u8]| r.iter().map(|&b| u64::from((b as i8).unsigned_abs())).sum::<u64>();
            let mut best = vec![0u8; cur.len() + 1];
            let mut trial = vec![0u8; cur.len() + 1];
            deflate::filter_adaptive(bpp, &prev, &cur, &mut best, &mut trial);
            proptest::prop_assert_eq!(unfilter(bpp, &prev, &best), cur.clone());
            for kind in 1..=4u8 {
                let mut alt = vec![kind; cur.len() + 1];
                deflate::filter(kind, bpp, &prev, &cur, &mut alt[1..]);
                proptest::prop_assert_eq!(unfilter(bpp, &prev, &alt), cur.clone());
                proptest::prop_assert!(cost(&best[1..]) <= cost(&alt[1..]));
            }
            proptest::prop_assert!((1..=4).contains(&best[0]));
        }

        /// zlib's Adler-32 combination equals the checksum of the
        /// concatenation.
        #[test]
        fn adler_combines(data in proptest::collection::vec(0u8..=255, 0..3000), cut in 0usize..3000) {
            let adler = |d: &[u8]| {
                let (mut a, mut b) = (1u32, 0u32);
                for &x in d {
                    a = (a + u32::from(x)) % 65521;
                    b = (b + a) % 65521;
                }
                (b << 16) | a
            };
            let cut = cut.min(data.len());
            let (x, y) = data.split_at(cut);
            proptest::prop_assert_eq!(deflate::adler32_combine(adler(x), adler(y), y.len()), adler(&data));
        }
    }

    /// The installed fdeflate produces segments that join.
    #[test]
    fn fdeflate_segments_join() {
        assert!(deflate::segments_join());
    }

    /// Segmented compression, with segments of 1 to 50 rows: the file is
    /// identical for any band size and thread count (for one segment size),
    /// its IDAT data is one valid zlib stream with a correct Adler-32 (fdeflate's
    /// decoder checks it; png's does not), and the pixels decode exactly, in
    /// 8-bit grey, 8-bit RGB and 16-bit RGB.
    #[test]
    fn segmented_png_is_valid_and_independent_of_bands_and_threads() {
        let (w, h) = (29u32, 41u32);
        for layout in [
            Layout {
                channels: 1,
                depth: 8,
                srgb: false,
            },
            Layout {
                channels: 3,
                depth: 8,
                srgb: true,
            },
            Layout {
                channels: 3,
                depth: 16,
                srgb: false,
            },
        ] {
            let stride = w as usize * layout.bytes_per_pixel();
            // Smooth areas, noise and zero runs, so every filter and the
            // zero-run code of fdeflate occur.
            let pixel = |y: usize, i: usize| match y % 4 {
                0 => 0,
                1 => (i / 3 + y) as u8,
                _ => ((y * 131 + i * 7) ^ (i >> 2) ^ (y * i)) as u8,
            };
            let fill = |y0: usize, out: &mut [u8]| {
                for (r, line) in out.chunks_mut(stride).enumerate() {
                    for (i, b) in line.iter_mut().enumerate() {
                        *b = pixel(y0 + r, i);
                    }
                }
            };
            for seg_rows in [1usize, 3, 7, 50] {
                let mut files = Vec::new();
                for (rows, threads) in [(1, 1), (5, 2), (8, 3), (41, 2), (100, 1)] {
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .unwrap();
                    let mut out = Vec::new();
                    let mut seen = 0;
                    pool.install(|| {
                        write_png_segmented(
                            &mut out,
                            w,
                            h,
                            layout,
                            rows,
                            seg_rows,
                            &fill,
                            &mut |n| seen += n,
                        )
                        .unwrap();
                    });
                    assert_eq!(seen, h as usize);
                    files.push(out);
                }
                assert!(
                    files.windows(2).all(|f| f[0] == f[1]),
                    "seg_rows {seg_rows}"
                );
                let (idat, pixels) = idat_and_pixels(&files[0]);
                let raw = fdeflate::decompress_to_vec(&idat).expect("valid zlib, adler checked");
                assert_eq!(raw.len(), h as usize * (stride + 1));
                for (y, line) in pixels.chunks(stride).enumerate() {
                    for (i, b) in line.iter().enumerate() {
                        assert_eq!(*b, pixel(y, i), "({y}, {i}) seg_rows {seg_rows}");
                    }
                }
                // The serial fallback decodes to the same pixels.
                let mut serial = Vec::new();
                write_png_serial(&mut serial, w, h, layout, 9, &fill, &mut |_| {}).unwrap();
                assert_eq!(idat_and_pixels(&serial).1, pixels);
            }
        }
    }

    /// A [`PngStream`] fed in pushes of 0 to 13 rows (whole segments
    /// compressed as they fill, the rest held) writes the same file as
    /// [`write_png`]; its stored-block fallback is one valid zlib stream
    /// (Adler-32 checked) of the same pixels; pushing too many or too few
    /// rows is an error.
    #[test]
    fn pushed_png_equals_pulled_png_for_any_pushes() {
        let (w, h) = (300u32, 2100u32);
        for layout in [
            Layout {
                channels: 1,
                depth: 16,
                srgb: false,
            },
            Layout::SRGB8,
        ] {
            let stride = w as usize * layout.bytes_per_pixel();
            let pixel = |y: usize, i: usize| ((y * 131 + i * 7) ^ (i >> 3) ^ (y / 5)) as u8;
            let fill = |y0: usize, out: &mut [u8]| {
                for (r, line) in out.chunks_mut(stride).enumerate() {
                    for (i, b) in line.iter_mut().enumerate() {
                        *b = pixel(y0 + r, i);
                    }
                }
            };
            let mut pulled = Vec::new();
            write_png(&mut pulled, w, h, layout, 64, &fill, &mut |_| {}).unwrap();
            for stored in [false, true] {
                let mut pushed = Vec::new();
                let seg_rows = (SEGMENT_BYTES / stride).max(1);
                let mut png =
                    PngStream::segmented(&mut pushed, w, h, layout, seg_rows, stored).unwrap();
                let mut y = 0usize;
                let mut k = 0usize;
                while y < h as usize {
                    let n = (k * 7 % 14).min(h as usize - y);
                    let mut band = vec![0u8; n * stride];
                    fill(y, &mut band);
                    png.push(&band).unwrap();
                    y += n;
                    k += 1;
                }
                png.finish().unwrap();
                if stored {
                    let (idat, pixels) = idat_and_pixels(&pushed);
                    fdeflate::decompress_to_vec(&idat).expect("valid zlib, adler checked");
                    assert_eq!(pixels, idat_and_pixels(&pulled).1);
                } else {
                    assert!(pushed == pulled, "{layout:?}");
                }
            }
            let mut sink = Vec::new();
            let mut png = PngStream::new(&mut sink, w, 2, layout).unwrap();
            assert!(png.push(&vec![0u8; 3 * stride]).is_err());
            png.push(&vec![0u8; stride]).unwrap();
            assert!(png.push(&[0u8; 1]).is_err());
            assert!(png.finish().is_err());
        }
    }

    /// The threshold search equals `linear_to_srgb8` for every `f32` in
    /// `[0.0031308, 1]` (the `powf` branch; below, it is linear) and for
    /// the out-of-range and non-finite values.
    #[test]
    fn srgb8_table_equals_linear_to_srgb8_everywhere() {
        use rayon::prelude::*;
        let t = Srgb8::get();
        let (lo, hi) = (0.003_130_8f32.to_bits() - 64, 1.0f32.to_bits());
        let bad = (lo..hi + 1)
            .into_par_iter()
            .with_min_len(1 << 16)
            .filter(|&b| {
                let v = f32::from_bits(b);
                t.encode(v) != linear_to_srgb8(v)
            })
            .count();
        assert_eq!(bad, 0);
        for v in [
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.0,
            -1.0,
            1e-30,
            1e-3,
            1.5,
            f32::MAX,
        ] {
            assert_eq!(t.encode(v), linear_to_srgb8(v), "{v}");
        }
        // The linear branch (monotonic: products of correctly rounded
        // operations): a sample, and both sides of every threshold.
        let edges = t
            .buckets
            .iter()
            .filter(|b| b.1.is_finite())
            .flat_map(|b| [b.1.to_bits() - 1, b.1.to_bits()]);
        for b in (0..lo).step_by(997).chain(edges) {
            let v = f32::from_bits(b);
            assert_eq!(t.encode(v), linear_to_srgb8(v), "{v}");
        }
    }
}
