//! Rendering a [`Program`] into pixel rows, in bands, in parallel.
//!
//! The image of `width x height` pixels shows the domain rectangle
//! `[0, scale * width / height] x [0, scale]` (square pixels, y down),
//! sampled at pixel centres, exactly as [`proctex::raster`] does. A band of
//! rows is split into one contiguous chunk per worker thread, each with its
//! own scratch; every pixel is a pure function of its position, so the
//! output is bit-identical for any thread count.

use crate::compile::Program;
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

    fn rows<T: Send + Clone + Default>(
        &self,
        y0: usize,
        out: &mut [T],
        row: impl Fn(&Program, &mut crate::compile::Rows, f64, f64, f64, &mut [T]) + Sync,
    ) {
        let w = self.width;
        if w == 0 || out.is_empty() {
            return;
        }
        let n = out.len() / w;
        let threads = rayon::current_num_threads().max(1);
        let per = n.div_ceil(threads).max(1);
        let step = self.frame.step(self.width, self.height);
        out.par_chunks_mut(per * w)
            .enumerate()
            .for_each(|(c, chunk)| {
                let mut scratch = self.program.scratch(w);
                for (k, line) in chunk.chunks_mut(w).enumerate() {
                    let j = y0 + c * per + k;
                    let o = self.frame.pixel_center(0, j, self.width, self.height);
                    row(self.program, &mut scratch, o.x, step.x, o.y, line);
                }
            });
    }

    /// Fills `out` (a multiple of `width` long) with linear RGB of rows
    /// `y0..`, scalar outputs as grey.
    pub fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        self.rows(y0, out, |p, s, x, dx, y, line| p.row_rgb(s, x, dx, y, line));
    }

    /// Fills `out` with the scalar output of rows `y0..` (colours give
    /// their luminance).
    pub fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        self.rows(y0, out, |p, s, x, dx, y, line| {
            p.row_scalar(s, x, dx, y, line)
        });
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
