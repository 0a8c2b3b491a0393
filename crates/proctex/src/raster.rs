//! Rasterising fields into pixel buffers, in parallel and deterministically.
//!
//! # Pixel convention
//! A [`Frame`] maps an image of `width x height` pixels onto a rectangle of
//! the field's domain. Pixel `(i, j)` (column `i`, row `j`, row 0 at the top)
//! samples the point at its centre:
//! `origin + ((i + 0.5) * size.x / width, (j + 0.5) * size.y / height)`,
//! so the domain's y grows downward with the rows, like texture `v`.
//!
//! Rows are distributed over rayon's threads; each pixel depends only on its
//! own coordinates, so the buffer is bit-identical for any thread count.

use crate::field::{ColorField, Field, Line};
use glam::{DVec2, Vec3};
use rayon::prelude::*;

/// The rectangle of the domain an image covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Domain point at the top-left corner of the image.
    pub origin: DVec2,
    /// Domain extent covered by the whole image.
    pub size: DVec2,
}

impl Frame {
    /// The unit square `[0, 1]^2` scaled by `scale`.
    #[must_use]
    pub fn unit(scale: f64) -> Self {
        Frame {
            origin: DVec2::ZERO,
            size: DVec2::splat(scale),
        }
    }

    /// The frame of a `width x height` image whose height spans `scale`
    /// (its width `scale * width / height`: square pixels), from the
    /// origin: what `proctex bake`, `gallery`, `spectrum`, the playground
    /// and the Python package show.
    #[must_use]
    pub fn of_image(scale: f64, width: u32, height: u32) -> Self {
        Frame {
            origin: DVec2::ZERO,
            size: DVec2::new(scale * f64::from(width) / f64::from(height.max(1)), scale),
        }
    }

    /// The domain point sampled by the centre of pixel `(i, j)`.
    #[must_use]
    pub fn pixel_center(&self, i: usize, j: usize, width: usize, height: usize) -> DVec2 {
        let step = self.step(width, height);
        self.origin + DVec2::new((i as f64 + 0.5) * step.x, (j as f64 + 0.5) * step.y)
    }

    /// Domain distance between neighbouring pixel centres.
    #[must_use]
    pub fn step(&self, width: usize, height: usize) -> DVec2 {
        DVec2::new(
            self.size.x / width.max(1) as f64,
            self.size.y / height.max(1) as f64,
        )
    }
}

/// The one parallel row loop every rasteriser runs on (these functions,
/// the graph's bakes, windows and the playground's previews): calls
/// `row(scratch, centre, dx, line)` for each row `y0 + k` of `out` (rows of
/// `stride` elements), where `centre` is the domain point of the row's
/// first pixel centre in the `width x height` image of `frame` and `dx` the
/// step between pixel centres. Every row is a task of its own, so work
/// stealing balances rows of unequal cost and bands of few expensive rows
/// (a fixed split into a few chunks per worker left one worker idle at the
/// end of each band while the other finished its last chunk: a map set
/// with ambient occlusion, 8 chunks of 8 rows per band, ran 10% slower than
/// its maps baked separately); rayon calls `scratch()` once per piece of
/// work it splits off, not per row. Every pixel is a pure function of its
/// position, so `out` is bit-identical for any thread count.
pub fn par_rows<T: Send, S>(
    frame: Frame,
    (width, height): (usize, usize),
    y0: usize,
    out: &mut [T],
    stride: usize,
    scratch: impl Fn() -> S + Sync + Send,
    row: impl Fn(&mut S, DVec2, f64, &mut [T]) + Sync,
) {
    if width == 0 || stride == 0 || out.is_empty() {
        return;
    }
    let step = frame.step(width, height);
    out.par_chunks_mut(stride)
        .enumerate()
        .for_each_init(scratch, |s, (k, line)| {
            let o = frame.pixel_center(0, y0 + k, width, height);
            row(s, o, step.x, line);
        });
}

/// Renders a scalar field into a row-major `width x height` buffer.
#[must_use]
pub fn render_scalar<F: Field<DVec2> + ?Sized>(
    field: &F,
    width: usize,
    height: usize,
    frame: Frame,
) -> Vec<f32> {
    render_lines(width, height, frame, 0.0, |line, row| {
        field.sample_line(line, row);
    })
}

/// Renders a colour field into a row-major `width x height` linear-RGB buffer.
#[must_use]
pub fn render_color<F: ColorField<DVec2> + ?Sized>(
    field: &F,
    width: usize,
    height: usize,
    frame: Frame,
) -> Vec<Vec3> {
    render_lines(width, height, frame, Vec3::ZERO, |line, row| {
        field.color_line(line, row);
    })
}

/// A row-major `width x height` buffer (starting as `zero`) whose rows
/// `fill` writes, each given as its [`Line`] through the pixel centres.
fn render_lines<T: Copy + Send + Sync>(
    width: usize,
    height: usize,
    frame: Frame,
    zero: T,
    fill: impl Fn(&Line<DVec2>, &mut [T]) + Sync,
) -> Vec<T> {
    let mut out = vec![zero; width * height];
    par_rows(
        frame,
        (width, height),
        0,
        &mut out,
        width,
        || (),
        |(), o, dx, row| fill(&Line::along_x(o, dx), row),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::FnField;

    #[test]
    fn pixel_centres() {
        let f = Frame::unit(1.0);
        assert_eq!(f.pixel_center(0, 0, 4, 2), DVec2::new(0.125, 0.25));
        assert_eq!(f.pixel_center(3, 1, 4, 2), DVec2::new(0.875, 0.75));
    }

    #[test]
    fn same_output_for_any_thread_count() {
        let f = FnField(|p: DVec2| (p.x.sin() * p.y.cos()) as f32);
        let a = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let b = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let ra = a.install(|| render_scalar(&f, 37, 23, Frame::unit(5.0)));
        let rb = b.install(|| render_scalar(&f, 37, 23, Frame::unit(5.0)));
        assert_eq!(
            ra.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            rb.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
}
