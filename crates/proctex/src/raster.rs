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

/// Renders a scalar field into a row-major `width x height` buffer.
#[must_use]
pub fn render_scalar<F: Field<DVec2> + ?Sized>(
    field: &F,
    width: usize,
    height: usize,
    frame: Frame,
) -> Vec<f32> {
    let mut out = vec![0.0f32; width * height];
    if width == 0 {
        return out;
    }
    let step = frame.step(width, height);
    out.par_chunks_mut(width).enumerate().for_each(|(j, row)| {
        let o = frame.pixel_center(0, j, width, height);
        field.sample_line(&Line::along_x(o, step.x), row);
    });
    out
}

/// Renders a colour field into a row-major `width x height` linear-RGB buffer.
#[must_use]
pub fn render_color<F: ColorField<DVec2> + ?Sized>(
    field: &F,
    width: usize,
    height: usize,
    frame: Frame,
) -> Vec<Vec3> {
    let mut out = vec![Vec3::ZERO; width * height];
    if width == 0 {
        return out;
    }
    let step = frame.step(width, height);
    out.par_chunks_mut(width).enumerate().for_each(|(j, row)| {
        let o = frame.pixel_center(0, j, width, height);
        field.color_line(&Line::along_x(o, step.x), row);
    });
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
