//! The 2D preview: a compiled output evaluated row by row (checking its
//! [`Token`] before every row), stored exactly as an 8-bit `proctex bake`
//! PNG stores it, with a histogram and the share of clipped pixels.
//!
//! Rows are evaluated like [`proctex_graph::bake::Bake`] evaluates them
//! (the same pixel centres and step, so the same values bit for bit) but one
//! row per rayon task, so a superseded or over-long render stops within a
//! row.

use crate::cancel::{Stop, Token};
use crate::texture::{Compiled, Encoding};
use glam::Vec3;
use proctex::encode::Layout;
use rayon::prelude::*;
use serde::Serialize;

/// Per-channel statistics of a preview.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Stats {
    /// Channels stored (1 grey, 3 RGB).
    pub channels: usize,
    /// 256 bins per channel over the stored 8-bit codes.
    pub bins: Vec<Vec<u32>>,
    /// Pixels with a finite value outside `[0, 1]` in some channel: an 8-
    /// or 16-bit PNG clamps them (EXR and NPY keep them).
    pub clipped: u64,
    /// `clipped / pixels`.
    pub clipped_share: f64,
    /// Pixels with a NaN or infinite value (stored as 0).
    pub nonfinite: u64,
    /// Smallest finite value per channel (linear).
    pub min: Vec<f32>,
    /// Largest finite value per channel (linear).
    pub max: Vec<f32>,
}

/// A rendered preview.
pub struct Preview {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA, 8 bits a channel, row 0 on top.
    pub rgba: Vec<u8>,
    /// Histogram and clipping.
    pub stats: Stats,
}

#[derive(Clone, Copy)]
struct RowStats {
    clipped: u32,
    nonfinite: u32,
    min: [f32; 3],
    max: [f32; 3],
}

impl RowStats {
    const EMPTY: RowStats = RowStats {
        clipped: 0,
        nonfinite: 0,
        min: [f32::INFINITY; 3],
        max: [f32::NEG_INFINITY; 3],
    };

    fn add(&mut self, v: &[f32]) {
        if v.iter().any(|x| !x.is_finite()) {
            self.nonfinite += 1;
            return;
        }
        if v.iter().any(|x| !(0.0..=1.0).contains(x)) {
            self.clipped += 1;
        }
        for (k, &x) in v.iter().enumerate() {
            self.min[k] = self.min[k].min(x);
            self.max[k] = self.max[k].max(x);
        }
    }

    fn merge(mut self, o: RowStats) -> RowStats {
        self.clipped += o.clipped;
        self.nonfinite += o.nonfinite;
        for k in 0..3 {
            self.min[k] = self.min[k].min(o.min[k]);
            self.max[k] = self.max[k].max(o.max[k]);
        }
        self
    }
}

/// The 8-bit layout an output is shown with: what an 8-bit PNG stores.
#[must_use]
pub fn layout(enc: Encoding) -> Layout {
    Layout {
        channels: if enc == Encoding::Scalar { 1 } else { 3 },
        depth: 8,
        srgb: enc == Encoding::Color,
    }
}

/// Renders `c` at `width x height`; with `auto_range`, a scalar output is
/// shown stretched from its smallest to its largest finite value (the
/// statistics still describe the stored values).
///
/// # Errors
/// [`Stop`] when the token stops the render.
pub fn render(
    c: &Compiled,
    width: u32,
    height: u32,
    token: &Token,
    auto_range: bool,
) -> Result<Preview, Stop> {
    let (w, h) = (width as usize, height as usize);
    let frame = c.frame(width, height);
    let step = frame.step(w, h);
    let enc = c.encoding;
    let lay = layout(enc);
    let p = &c.program;
    let mut rgba = vec![255u8; w * h * 4];
    let merge = |stats: Vec<Option<RowStats>>| -> Result<RowStats, Stop> {
        token.check()?;
        stats
            .into_iter()
            .map(|s| s.ok_or(Stop::Superseded))
            .try_fold(RowStats::EMPTY, |a, s| s.map(|s| a.merge(s)))
    };
    let total = if enc == Encoding::Scalar {
        // Values first (the stretch needs their range), then the bytes.
        let mut vals = vec![0.0f32; w * h];
        let stats: Vec<Option<RowStats>> = vals
            .par_chunks_mut(w)
            .enumerate()
            .map_init(
                || p.scratch(w),
                |rows, (j, line)| {
                    if token.stop().is_some() {
                        return None;
                    }
                    let o = frame.pixel_center(0, j, w, h);
                    p.row_scalar(rows, o.x, step.x, o.y, line);
                    let mut st = RowStats::EMPTY;
                    for &v in line.iter() {
                        st.add(&[v]);
                    }
                    Some(st)
                },
            )
            .collect();
        let total = merge(stats)?;
        let stretch = (auto_range && total.max[0] > total.min[0])
            .then(|| (total.min[0], 1.0 / (total.max[0] - total.min[0])));
        rgba.par_chunks_mut(w * 4)
            .zip(vals.par_chunks(w))
            .for_each_init(
                || vec![0u8; w],
                |bytes, (line, v)| {
                    match stretch {
                        Some((lo, k)) => {
                            for (b, &x) in bytes.iter_mut().zip(v) {
                                *b = proctex::encode::unorm8((x - lo) * k);
                            }
                        }
                        None => lay.encode_scalar(v, bytes),
                    }
                    for (px, &b) in line.chunks_exact_mut(4).zip(bytes.iter()) {
                        px[..3].fill(b);
                    }
                },
            );
        total
    } else {
        let stats: Vec<Option<RowStats>> = rgba
            .par_chunks_mut(w * 4)
            .enumerate()
            .map_init(
                || (p.scratch(w), vec![Vec3::ZERO; w], vec![0u8; w * 3]),
                |(rows, rgb, bytes), (j, line)| {
                    if token.stop().is_some() {
                        return None;
                    }
                    let o = frame.pixel_center(0, j, w, h);
                    p.row_rgb(rows, o.x, step.x, o.y, rgb);
                    lay.encode_rgb(rgb, bytes);
                    let mut st = RowStats::EMPTY;
                    for (px, (b, v)) in line
                        .chunks_exact_mut(4)
                        .zip(bytes.chunks_exact(3).zip(rgb.iter()))
                    {
                        px[..3].copy_from_slice(b);
                        st.add(&[v.x, v.y, v.z]);
                    }
                    Some(st)
                },
            )
            .collect();
        merge(stats)?
    };
    let channels = lay.channels as usize;
    let mut bins = vec![vec![0u32; 256]; channels];
    for px in rgba.chunks_exact(4) {
        for (k, b) in bins.iter_mut().enumerate() {
            b[px[k] as usize] += 1;
        }
    }
    let pixels = (w * h).max(1) as f64;
    let finite = |v: &[f32; 3]| -> Vec<f32> {
        v[..channels]
            .iter()
            .map(|x| if x.is_finite() { *x } else { 0.0 })
            .collect()
    };
    Ok(Preview {
        width,
        height,
        stats: Stats {
            channels,
            bins,
            clipped: u64::from(total.clipped),
            clipped_share: f64::from(total.clipped) / pixels,
            nonfinite: u64::from(total.nonfinite),
            min: finite(&total.min),
            max: finite(&total.max),
        },
        rgba,
    })
}

/// The value of `c` at pixel `(x, y)` of a `width x height` image: linear
/// RGB (a scalar repeated) and the stored 8-bit codes.
#[must_use]
pub fn probe(c: &Compiled, width: u32, height: u32, x: u32, y: u32) -> (Vec<f32>, Vec<u8>) {
    let (w, h) = (width as usize, height as usize);
    let frame = c.frame(width, height);
    let step = frame.step(w, h);
    let o = frame.pixel_center(x as usize, y as usize, w, h);
    let p = &c.program;
    let mut rows = p.scratch(1);
    let lay = layout(c.encoding);
    if c.encoding == Encoding::Scalar {
        let mut v = [0.0f32];
        p.row_scalar(&mut rows, o.x, step.x, o.y, &mut v);
        let mut b = [0u8];
        lay.encode_scalar(&v, &mut b);
        (v.to_vec(), b.to_vec())
    } else {
        let mut v = [Vec3::ZERO];
        p.row_rgb(&mut rows, o.x, step.x, o.y, &mut v);
        let mut b = [0u8; 3];
        lay.encode_rgb(&v, &mut b);
        (vec![v[0].x, v[0].y, v[0].z], b.to_vec())
    }
}

/// The domain point of pixel `(x, y)`'s centre.
#[must_use]
pub fn pixel_point(c: &Compiled, width: u32, height: u32, x: u32, y: u32) -> [f64; 2] {
    let o = c.frame(width, height).pixel_center(
        x as usize,
        y as usize,
        width as usize,
        height as usize,
    );
    [o.x, o.y]
}
