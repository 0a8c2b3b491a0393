//! The row driver shared by the lattice kernels: the row's cell range, the
//! chunk loop with its per-chunk fast-path checks, and the fallbacks.
//!
//! A row is `q_i = (x0 + i * dx) * freq`, `i in 0..n` (f64, each step
//! rounded), split into cells `c_i` and fractions. `q_i` and `c_i` are
//! monotone in `i` (rounding and floor are monotone), so the cells of the
//! first and last sample bound the whole row.

#![allow(unsafe_op_in_unsafe_fn)]

use super::vector::{split_one, Backend, Lane1, RowX, SPLIT_LIMIT};

/// The lattice cells a row of `n` samples touches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RowRange {
    /// The smallest cell, wrapped to i32 as the scalar path wraps it.
    pub cmin: i32,
    /// `cmax - cmin` (exact, computed in i64).
    pub span: usize,
}

fn cell64(r: &RowX, i: usize) -> Option<i64> {
    let q = r.q(i);
    if q.is_nan() || q.abs() >= SPLIT_LIMIT {
        return None;
    }
    let f = q.floor();
    let fr = (q - f) as f32;
    Some(f as i64 + i64::from(fr >= 1.0))
}

impl RowRange {
    /// The range of a row, or `None` when the fast path does not apply: a
    /// non-finite or huge coordinate, or more cells than `n + 2` (a row
    /// stepping more than a cell per sample, where tables do not pay).
    pub(crate) fn new(r: &RowX, n: usize) -> Option<RowRange> {
        if n == 0 {
            return None;
        }
        let a = cell64(r, 0)?;
        let b = cell64(r, n - 1)?;
        let (lo, hi) = (a.min(b), a.max(b));
        let span = usize::try_from(hi - lo).ok()?;
        if span > n + 2 {
            return None;
        }
        Some(RowRange {
            cmin: lo as i32,
            span,
        })
    }

    /// Table length per component: nodes `cmin - 1 ..= cmax + 2` plus a
    /// vector of padding for the windowed loads.
    pub(crate) fn table_len(&self) -> usize {
        self.span + 4 + 16
    }
}

/// A kernel run by [`for_chunks`]: `chunk::<B>(i0, base, kl, frac)` fills
/// samples `i0 .. i0 + B::LANES`, where `k = cell - cmin`, `base = min k`
/// over the chunk and `kl = k - base` in `0..LANES`.
pub(crate) trait Chunk {
    /// One chunk of `B::LANES` samples.
    unsafe fn chunk<B: Backend>(&mut self, i0: usize, base: usize, kl: B::I, frac: B::F);
}

/// Runs `k` over the row in chunks of `B::LANES`. Chunks where the fast
/// path fails (a coordinate out of the split range, more than `LANES` cells
/// in one chunk) and the tail run the one-lane kernel sample by sample
/// (the same code with [`Lane1`]). A trait rather than closures, so that
/// everything inlines into the `#[target_feature]` entry point.
#[inline(always)]
pub(crate) unsafe fn for_chunks<B: Backend, K: Chunk>(
    r: &RowX,
    n: usize,
    range: RowRange,
    k: &mut K,
) {
    let lanes = B::LANES;
    let cmin = B::isplat(range.cmin);
    let mut i0 = 0;
    while i0 + lanes <= n {
        if let Some((c, f)) = B::split_row(r, i0) {
            let kk = B::isub(c, cmin);
            let (a, b) = B::first_last(kk);
            let base = a.min(b);
            if a.abs_diff(b) < lanes as u32 {
                let kl = B::isub(kk, B::isplat(base));
                k.chunk::<B>(i0, base as usize, kl, f);
                i0 += lanes;
                continue;
            }
        }
        slow(r, range, i0, lanes, k);
        i0 += lanes;
    }
    slow(r, range, i0, n - i0, k);
}

/// Samples `i0 .. i0 + m` one by one through the one-lane kernel.
#[inline(never)]
unsafe fn slow<K: Chunk>(r: &RowX, range: RowRange, i0: usize, m: usize, k: &mut K) {
    for i in i0..i0 + m {
        // Inside the row's range, so the split succeeds (monotone row).
        let (c, f) = split_one(r, i).unwrap_or((range.cmin, 0.0));
        let kk = c.wrapping_sub(range.cmin);
        k.chunk::<Lane1>(i, kk as usize, 0, f);
    }
}
