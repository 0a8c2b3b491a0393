//! Rendering a [`Program`] into pixel rows, in bands, in parallel.
//!
//! The image of `width x height` pixels shows the domain rectangle
//! `[0, scale * width / height] x [0, scale]` (square pixels, y down),
//! sampled at pixel centres, exactly as [`proctex::raster`] does. A band of
//! rows is split into contiguous chunks (a few per worker thread, so work
//! stealing evens out rows of unequal cost and a worker busy compressing),
//! each with its own scratch; every pixel is a pure function of its
//! position, so the output is bit-identical for any thread count.

use crate::compile::{Program, Rows};
use crate::encode::Layout;
use glam::{DVec2, Vec3};
use proctex::raster::Frame;
use rayon::prelude::*;

/// The frame the CLI uses: height spans `scale`, width `scale * w / h`.
#[must_use]
pub fn frame(scale: f64, width: u32, height: u32) -> Frame {
    Frame {
        origin: DVec2::ZERO,
        size: DVec2::new(scale * f64::from(width) / f64::from(height.max(1)), scale),
    }
}

/// One worker's buffers: the program's row scratch and an output row.
struct Scratch {
    rows: Rows,
    rgb: Vec<Vec3>,
    grey: Vec<f32>,
}

/// A program bound to an image size.
pub struct Bake<'p> {
    program: &'p Program,
    width: usize,
    height: usize,
    frame: Frame,
}

impl<'p> Bake<'p> {
    /// Bakes `program` at `width x height` over `frame`.
    #[must_use]
    pub fn new(program: &'p Program, width: u32, height: u32, frame: Frame) -> Self {
        Bake {
            program,
            width: width as usize,
            height: height as usize,
            frame,
        }
    }

    /// Image width in pixels.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image height in pixels.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// Runs `row(scratch, x0, dx, y, line)` for rows `y0..` of `out`, whose
    /// rows are `stride` elements long, in parallel chunks of whole rows.
    fn rows<T: Send>(
        &self,
        y0: usize,
        out: &mut [T],
        stride: usize,
        row: impl Fn(&mut Scratch, f64, f64, f64, &mut [T]) + Sync,
    ) {
        if self.width == 0 || stride == 0 || out.is_empty() {
            return;
        }
        let n = out.len() / stride;
        // A few chunks per worker: an even split, yet small enough for work
        // stealing to balance unequal rows and a worker that is compressing.
        let chunks = 4 * rayon::current_num_threads().max(1);
        let per = n.div_ceil(chunks).max(1);
        let step = self.frame.step(self.width, self.height);
        out.par_chunks_mut(per * stride)
            .enumerate()
            .for_each(|(c, chunk)| {
                let mut scratch = Scratch {
                    rows: self.program.scratch(self.width),
                    rgb: Vec::new(),
                    grey: Vec::new(),
                };
                for (k, line) in chunk.chunks_mut(stride).enumerate() {
                    let j = y0 + c * per + k;
                    let o = self.frame.pixel_center(0, j, self.width, self.height);
                    row(&mut scratch, o.x, step.x, o.y, line);
                }
            });
    }

    /// Fills `out` (a multiple of `width` long) with linear RGB of rows
    /// `y0..`, scalar outputs as grey.
    pub fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        let p = self.program;
        self.rows(y0, out, self.width, |s, x, dx, y, line| {
            p.row_rgb(&mut s.rows, x, dx, y, line);
        });
    }

    /// Fills `out` with the scalar output of rows `y0..` (colours give
    /// their luminance).
    pub fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        let p = self.program;
        self.rows(y0, out, self.width, |s, x, dx, y, line| {
            p.row_scalar(&mut s.rows, x, dx, y, line);
        });
    }

    /// Fills `out` with the stored bytes of rows `y0..` in `layout`
    /// (`width * layout.bytes_per_pixel()` bytes a row): an RGB layout
    /// stores the colour output (scalars as grey), a one-channel layout the
    /// scalar output (colours give their luminance). Evaluation and
    /// conversion run together, row by row, on every worker.
    pub fn band_bytes(&self, y0: usize, layout: Layout, out: &mut [u8]) {
        let p = self.program;
        let stride = self.width * layout.bytes_per_pixel();
        if layout.channels == 1 {
            self.rows(y0, out, stride, |s, x, dx, y, line| {
                s.grey.resize(self.width, 0.0);
                p.row_scalar(&mut s.rows, x, dx, y, &mut s.grey);
                layout.encode_scalar(&s.grey, line);
            });
        } else {
            self.rows(y0, out, stride, |s, x, dx, y, line| {
                s.rgb.resize(self.width, Vec3::ZERO);
                p.row_rgb(&mut s.rows, x, dx, y, &mut s.rgb);
                layout.encode_rgb(&s.rgb, line);
            });
        }
    }

    /// The whole image as linear RGB.
    #[must_use]
    pub fn image_rgb(&self) -> Vec<Vec3> {
        let mut v = vec![Vec3::ZERO; self.width * self.height];
        self.band_rgb(0, &mut v);
        v
    }

    /// The whole image as scalars.
    #[must_use]
    pub fn image_scalar(&self) -> Vec<f32> {
        let mut v = vec![0.0; self.width * self.height];
        self.band_scalar(0, &mut v);
        v
    }
}
