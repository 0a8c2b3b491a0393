//! A filtered table evaluated on a regular grid, separably: the
//! magnification path of [`super::resample`] and
//! [`super::TableTexture::interpolate_grid`] (lecture 5's table
//! interpolation, a grid at a time).
//!
//! Output texel `(i, j)` of a `new_w x new_h` grid is the filtered value at
//! texel coordinates `((i + 0.5) sx, (j + 0.5) sy)`.
//!
//! # Same bits as one point at a time
//! [`super::TableTexture::interpolate`] is defined as, for each tap row `k`,
//! `row_k = 0 + wx_0 t_0k + wx_1 t_1k + ...` and then `0 + wy_0 row_0 + wy_1
//! row_1 + ...`, in f32, left to right, without fused multiply-add. The
//! `row_k` of a point depend only on its column and the stored row, so a
//! grid computes them once per (output column, stored row) and combines
//! them along `y`, with the same operations in the same order: the grid is
//! bit-identical to one `interpolate` per point, at every SIMD level (tests
//! `grid_equals_pointwise_bit_for_bit` in the sampler and
//! `grid_is_the_same_at_every_level_and_band_size` here).
//!
//! # Plan
//! - **Columns**, once per call: each output column's stored column indices
//!   (wrap resolved) and weights. A `border` tap points one texel past the
//!   stored row, where a copy of the row gets the border colour appended, so
//!   the `x` pass has no wrap logic and no branches.
//! - **Bands** of output rows run in parallel (rayon). Each band keeps a
//!   small cache of `x`-filtered stored rows (taps + 2 slots, least recently
//!   used evicted): a stored row is filtered along `x` once per band and
//!   stays in the core's L2 cache for the output rows that read it, instead
//!   of a full-size intermediate image going through memory. Rows at a band
//!   start are filtered again by the next band (a few percent of the `x`
//!   work); the output does not depend on the banding.
//! - **`y` pass**: each output row is the weighted sum of 1, 2 or 4 cached
//!   rows, an explicit SIMD kernel at the level [`crate::simd::active`]
//!   picks (no FMA, so every level gives the same bits). It writes the
//!   output once, which is the memory traffic that bounds the whole
//!   resample.

use super::filter::Taps;
use super::prefilter::padded_index;
use super::texture::Texture;
use super::wrap::WrapMode;
use crate::simd::texels::{combine, filter_row, Columns};
use crate::simd::{self, Level};
use rayon::prelude::*;

/// What a grid reads: the stored table (the texels, or B-spline
/// coefficients), its padding per axis, the logical size and the wrap mode.
pub(super) struct Source<'a> {
    /// The stored table (`size + 2 pad` per axis).
    pub tab: &'a Texture,
    /// Padding per axis (0 unless B-spline coefficients on clamp/border).
    pub pad: [usize; 2],
    /// Logical width and height in texels.
    pub size: [usize; 2],
    /// Wrap modes and border colour.
    pub wrap: WrapMode,
}

/// The taps of the filter at a texel coordinate (the sampler's, with its
/// non-finite and range policy).
pub(super) type TapsFn<'a> = &'a (dyn Fn(f64) -> Taps + Sync);

/// Fills `out` (interleaved rows of `src.tab.channels()` floats, `new_w x
/// new_h`) with the filtered values at `((i + 0.5) sx, (j + 0.5) sy)`; see
/// the module docs.
///
/// # Panics
/// If `out.len() != new_w * new_h * channels`.
pub(super) fn grid_into(
    src: &Source<'_>,
    taps: TapsFn<'_>,
    new_w: usize,
    new_h: usize,
    [sx, sy]: [f64; 2],
    out: &mut [f32],
) {
    grid_rows_into(src, taps, new_w, new_h, [sx, sy], 0, out);
}

/// Rows `y0..` of [`grid_into`]'s grid (as many as `out` holds), the same
/// bits as the whole grid's rows: for output computed band by band.
///
/// # Panics
/// If `out` is not whole rows, or the rows pass `new_h`.
pub(super) fn grid_rows_into(
    src: &Source<'_>,
    taps: TapsFn<'_>,
    new_w: usize,
    new_h: usize,
    step: [f64; 2],
    y0: usize,
    out: &mut [f32],
) {
    let band = new_h
        .div_ceil(4 * rayon::current_num_threads())
        .clamp(16, 256);
    grid_at_rows(
        simd::active(),
        band,
        src,
        taps,
        [new_w, new_h],
        step,
        y0,
        out,
    );
}

/// [`grid_into`] at a given SIMD level and band height (for tests).
#[cfg(test)]
fn grid_at(
    level: Level,
    band: usize,
    src: &Source<'_>,
    taps: TapsFn<'_>,
    size: [usize; 2],
    step: [f64; 2],
    out: &mut [f32],
) {
    let ch = src.tab.channels();
    assert_eq!(out.len(), size[0] * size[1] * ch, "grid output length");
    grid_at_rows(level, band, src, taps, size, step, 0, out);
}

/// [`grid_rows_into`] at a given SIMD level and band height.
#[allow(clippy::too_many_arguments)]
fn grid_at_rows(
    level: Level,
    band: usize,
    src: &Source<'_>,
    taps: TapsFn<'_>,
    size: [usize; 2],
    step: [f64; 2],
    y0: usize,
    out: &mut [f32],
) {
    let ch = src.tab.channels();
    let line = size[0] * ch;
    assert!(
        out.len().is_multiple_of(line.max(1)) && y0 + out.len() / line.max(1) <= size[1],
        "grid output rows"
    );
    if out.is_empty() {
        return;
    }
    // Every coordinate of a filter has the same tap count.
    let g = Grid {
        src,
        taps,
        size,
        step,
        level,
        band,
        y0,
    };
    match (ch, taps(0.5).count) {
        (1, 1) => g.run::<1, 1>(out),
        (1, 2) => g.run::<1, 2>(out),
        (1, _) => g.run::<1, 4>(out),
        (2, 1) => g.run::<2, 1>(out),
        (2, 2) => g.run::<2, 2>(out),
        (2, _) => g.run::<2, 4>(out),
        (3, 1) => g.run::<3, 1>(out),
        (3, 2) => g.run::<3, 2>(out),
        (3, _) => g.run::<3, 4>(out),
        (_, 1) => g.run::<4, 1>(out),
        (_, 2) => g.run::<4, 2>(out),
        (_, _) => g.run::<4, 4>(out),
    }
}

/// Row key of the all-border row (a `None` row tap).
const BORDER: usize = usize::MAX;

struct Grid<'a, 'b> {
    src: &'a Source<'b>,
    taps: TapsFn<'a>,
    size: [usize; 2],
    step: [f64; 2],
    level: Level,
    band: usize,
    /// The output row `out` starts at.
    y0: usize,
}

impl Grid<'_, '_> {
    /// `C` channels, `N` taps per axis.
    fn run<const C: usize, const N: usize>(&self, out: &mut [f32]) {
        let src = self.src;
        let new_w = self.size[0];
        let stored_w = src.tab.width();
        let border = src.wrap.border.to_array();
        // Columns: stored index (`stored_w` = the appended border texel)
        // and weight of every tap.
        let mut xs = vec![0usize; new_w * N];
        let mut wx = vec![0.0f32; new_w * N];
        let mut any_border = false;
        for (i, (x, w)) in xs
            .chunks_exact_mut(N)
            .zip(wx.chunks_exact_mut(N))
            .enumerate()
        {
            let t = (self.taps)((i as f64 + 0.5) * self.step[0]);
            debug_assert_eq!(t.count, N);
            for k in 0..N {
                x[k] = padded_index(src.wrap.u, t.first + k as i64, src.size[0], src.pad[0])
                    .unwrap_or_else(|| {
                        any_border = true;
                        stored_w
                    });
                w[k] = t.w[k];
            }
        }
        let cols = Columns::<C, N>::new(xs, wx);
        // A stored row with one border texel appended, and the all-border row.
        let ext_len = (stored_w + 1) * C;
        let border_row: Vec<f32> = (0..ext_len).map(|e| border[e % C]).collect();
        let line = new_w * C;
        let stride = stored_w * C;
        // `f32` rows are read in place unless a border texel must be
        // appended; native-depth rows are converted into `ext`.
        let data = src.tab.data().filter(|_| !any_border);
        let band = self.band.max(1);
        out.par_chunks_mut(band * line)
            .enumerate()
            .for_each(|(b, chunk)| {
                let mut cache = RowCache::new(N + 2, line);
                let mut ext = if data.is_none() {
                    border_row.clone()
                } else {
                    Vec::new()
                };
                for (jj, orow) in chunk.chunks_exact_mut(line).enumerate() {
                    let j = self.y0 + b * band + jj;
                    let t = (self.taps)((j as f64 + 0.5) * self.step[1]);
                    debug_assert_eq!(t.count, N);
                    let mut slots = [0usize; N];
                    for (k, slot) in slots.iter_mut().enumerate() {
                        let key =
                            padded_index(src.wrap.v, t.first + k as i64, src.size[1], src.pad[1])
                                .unwrap_or(BORDER);
                        *slot = cache.slot(key, j + 1, |dst| {
                            let row: &[f32] = if key == BORDER {
                                &border_row
                            } else if let Some(data) = data {
                                &data[key * stride..][..stride]
                            } else {
                                src.tab.samples_into(key * stride, &mut ext[..stride]);
                                &ext
                            };
                            filter_row(row, &cols, dst);
                        });
                    }
                    let rows: [&[f32]; N] = std::array::from_fn(|k| cache.row(slots[k]));
                    let mut w = [0.0f32; N];
                    w.copy_from_slice(&t.w[..N]);
                    combine(self.level, orow, &rows, &w);
                }
            });
    }
}

/// A few `x`-filtered rows keyed by stored row index, least recently used
/// replaced.
struct RowCache {
    data: Vec<f32>,
    keys: Vec<Option<usize>>,
    used: Vec<usize>,
    line: usize,
}

impl RowCache {
    fn new(slots: usize, line: usize) -> Self {
        RowCache {
            data: vec![0.0; slots * line],
            keys: vec![None; slots],
            used: vec![0; slots],
            line,
        }
    }

    /// The slot holding row `key`, filled by `fill` if absent. `now` must
    /// grow from call to call of different output rows (and be > 0), and
    /// fewer rows than slots may be live at one `now`.
    fn slot(&mut self, key: usize, now: usize, fill: impl FnOnce(&mut [f32])) -> usize {
        let s = match self.keys.iter().position(|&k| k == Some(key)) {
            Some(s) => s,
            None => {
                let s = (0..self.keys.len()).min_by_key(|&s| self.used[s]).unwrap();
                debug_assert!(self.used[s] < now);
                fill(&mut self.data[s * self.line..][..self.line]);
                self.keys[s] = Some(key);
                s
            }
        };
        self.used[s] = now;
        s
    }

    fn row(&self, s: usize) -> &[f32] {
        &self.data[s * self.line..][..self.line]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::filter::Filter;
    use crate::table::prefilter::prefilter;
    use crate::table::wrap::Wrap;
    use glam::Vec4;

    /// Every SIMD level and band height (including bands of 1 row and
    /// caches that evict) gives the bits of the scalar level with one band.
    #[test]
    fn grid_is_the_same_at_every_level_and_band_size() {
        let t = Texture::from_fn(7, 6, 4, |x, y| {
            Vec4::new(x as f32 * 0.3 - 1.0, (x * y) as f32 * 0.11, y as f32, -0.0)
        })
        .unwrap();
        for wrap in Wrap::ALL {
            let mode = WrapMode::uniform(wrap).with_border(Vec4::new(0.2, -0.7, 0.9, 1.0));
            for filter in Filter::ALL {
                let coef = filter.needs_prefilter().then(|| prefilter(&t, mode));
                let (tab, pad) = coef.as_ref().map_or((&t, [0, 0]), |c| (&c.grid, c.pad));
                let src = Source {
                    tab,
                    pad,
                    size: [7, 6],
                    wrap: mode,
                };
                // 37 columns: a vector tail at every level; 29 rows.
                let (nw, nh) = (37, 29);
                let step = [7.0 / nw as f64, 6.0 / nh as f64];
                let taps = |x: f64| filter.taps(x);
                let mut want = vec![0.0; nw * nh * 4];
                grid_at(Level::Scalar, nh, &src, &taps, [nw, nh], step, &mut want);
                for level in crate::simd::tested_levels() {
                    for band in [1, 3, 16] {
                        let mut got = vec![1.0; nw * nh * 4];
                        grid_at(level, band, &src, &taps, [nw, nh], step, &mut got);
                        let same = got
                            .iter()
                            .zip(&want)
                            .all(|(a, b)| a.to_bits() == b.to_bits());
                        assert!(same, "{filter} {wrap} {level:?} band {band}");
                    }
                }
            }
        }
    }

    #[test]
    fn row_cache_reuses_and_evicts_the_oldest() {
        let mut c = RowCache::new(3, 2);
        let mut fills = 0;
        let mut get = |c: &mut RowCache, key: usize, now: usize| {
            c.slot(key, now, |d| {
                fills += 1;
                d.fill(key as f32);
            })
        };
        let a = get(&mut c, 5, 1);
        let b = get(&mut c, 6, 1);
        assert_eq!(get(&mut c, 5, 2), a);
        let d = get(&mut c, 7, 2);
        // Row 6 (last used at 1) is the oldest.
        assert_eq!(get(&mut c, 8, 3), b);
        assert_eq!(c.row(b), [8.0, 8.0]);
        assert_eq!(c.row(d), [7.0, 7.0]);
        assert_eq!(fills, 4);
    }
}
