//! Turning baked rows into stored pixels, and streaming them into a PNG.
//!
//! A bake spends almost all its time evaluating the texture; the rest is
//! converting linear values to stored samples (sRGB or linear, 8 or 16
//! bits) and compressing them. Conversion runs per row inside the parallel
//! evaluation ([`crate::bake::Bake::band_bytes`]). Compression uses the
//! `png` crate's fast mode (`fdeflate`, adaptive row filters): one zlib
//! stream for the whole image, so it is inherently serial, and
//! [`write_png`] overlaps it with the evaluation of the next band
//! (`rayon::join`) instead of leaving the other workers idle. The bytes
//! written depend only on the pixels, never on the thread count.

use glam::Vec3;
use proctex::color::{linear_to_srgb, linear_to_srgb8};
use std::io::Write;

/// How linear values become stored samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Samples per pixel: 1 (grey) or 3 (RGB).
    pub channels: u8,
    /// Bits per sample: 8 or 16 (16-bit samples are big-endian, as PNG
    /// stores them).
    pub depth: u8,
    /// Encode with the sRGB curve (colour) or store linearly (data,
    /// scalars).
    pub srgb: bool,
}

impl Layout {
    /// Bytes per pixel (1 to 6).
    #[must_use]
    pub const fn bytes_per_pixel(&self) -> usize {
        self.channels as usize * if self.depth == 16 { 2 } else { 1 }
    }

    #[inline]
    fn put(&self, v: f32, out: &mut [u8]) -> usize {
        if self.depth == 16 {
            let v = if self.srgb { linear_to_srgb(v) } else { v };
            out[..2].copy_from_slice(&unorm16(v).to_be_bytes());
            2
        } else {
            out[0] = if self.srgb {
                linear_to_srgb8(v)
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
        let mut k = 0;
        for c in src {
            k += self.put(c.x, &mut out[k..]);
            if self.channels == 3 {
                k += self.put(c.y, &mut out[k..]);
                k += self.put(c.z, &mut out[k..]);
            }
        }
    }

    /// Encodes a row of scalars into `out` (grey; with three channels the
    /// value is repeated). Clamped to `[0, 1]`, NaN stores 0.
    ///
    /// # Panics
    /// If `out` is shorter than `src.len() * bytes_per_pixel()`.
    pub fn encode_scalar(&self, src: &[f32], out: &mut [u8]) {
        let mut k = 0;
        for &v in src {
            for _ in 0..self.channels {
                k += self.put(v, &mut out[k..]);
            }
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

/// Streams a `width x height` PNG of `layout` into `writer`, asking
/// `fill(y0, bytes)` for the stored bytes of rows `y0 .. y0 + bytes.len() /
/// (width * bytes_per_pixel)` in bands of `band_rows` rows. The band after
/// the one being compressed is filled meanwhile (on the other rayon
/// workers), so `fill` should be parallel itself. `progress(rows)` is called
/// after each band is compressed. Compression: the `png` crate's fast mode,
/// adaptive filters; an sRGB chunk is written when `layout.srgb`.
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
    let mut e = png::Encoder::new(writer, width, height);
    e.set_color(if layout.channels == 1 {
        png::ColorType::Grayscale
    } else {
        png::ColorType::Rgb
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
    let mut w = e.write_header()?;
    {
        let mut stream = w.stream_writer_with_size(1 << 20)?;
        let stride = width as usize * layout.bytes_per_pixel();
        let h = height as usize;
        let rows = band_rows.clamp(1, h.max(1));
        let bands: Vec<(usize, usize)> =
            (0..h).step_by(rows).map(|y| (y, rows.min(h - y))).collect();
        let mut cur = vec![0u8; rows * stride];
        let mut next = vec![0u8; rows * stride];
        if let Some(&(y0, n)) = bands.first() {
            fill(y0, &mut cur[..n * stride]);
        }
        for (k, &(_, n)) in bands.iter().enumerate() {
            let following = bands.get(k + 1).copied();
            let (written, ()) = rayon::join(
                || stream.write_all(&cur[..n * stride]),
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
        stream.finish()?;
    }
    w.finish()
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
}
