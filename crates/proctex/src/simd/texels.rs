//! Texel footprint kernels shared by the table samplers: a texel as a
//! 4-lane vector and the separable blend of an `N x N` footprint, in the
//! order of the per-point definition (rows along x first, then along y,
//! without the definition's `0 +` starts). The bounds of a whole block of
//! footprints are checked once, then the texels are read unchecked.

use super::backend::Backend;
use glam::Vec4;

/// The largest `|texel coordinate|` the batch samplers' periodic split
/// handles (`2^30`); beyond it a point takes the per-point path.
pub(crate) const FAST: f64 = 1_073_741_824.0;

/// The first `C` floats of `s` as a 4-lane vector (unused lanes 0).
///
/// # Panics
/// When `s` is shorter than `C`.
#[inline(always)]
pub(crate) fn load<const C: usize>(s: &[f32]) -> Vec4 {
    let mut v = [0.0f32; 4];
    v[..C].copy_from_slice(&s[..C]);
    Vec4::from_array(v)
}

/// `sum_j wy[j] * (sum_i wx[i] * tap(i, j))`: rows along x first, then
/// along y, in the order of the definition (without its `0 +` starts).
#[inline(always)]
pub(crate) fn weigh<const N: usize>(
    wx: [f32; N],
    wy: [f32; N],
    tap: impl Fn(usize, usize) -> Vec4,
) -> Vec4 {
    let row = |j: usize| {
        let mut acc = wx[0] * tap(0, j);
        for (i, wi) in wx.iter().enumerate().skip(1) {
            acc += *wi * tap(i, j);
        }
        acc
    };
    let mut acc = wy[0] * row(0);
    for (j, wj) in wy.iter().enumerate().skip(1) {
        acc += *wj * row(j);
    }
    acc
}

/// Floats an `N x N` footprint of `C`-channel texels spans from its first
/// texel, with rows `stride` floats apart.
#[inline(always)]
const fn span(c: usize, n: usize, stride: usize) -> usize {
    (n - 1) * stride + n * c
}

/// The `N x N` blend of the texels from `data[base]` (row stride `stride`
/// floats), see [`weigh`].
///
/// # Panics
/// When the footprint does not lie in `data`.
#[inline(always)]
pub(crate) fn blend<const C: usize, const N: usize>(
    data: &[f32],
    base: usize,
    stride: usize,
    wx: [f32; N],
    wy: [f32; N],
) -> Vec4 {
    assert!(
        base + span(C, N, stride) <= data.len(),
        "footprint past the table"
    );
    // SAFETY: the footprint lies in `data` (checked above).
    unsafe { blend_unchecked::<C, N>(data.as_ptr().add(base), stride, wx, wy) }
}

/// [`blend`] for `out.len()` points at once: point `l` has its footprint at
/// `data[offs[l]]` and weights `wx[k][l]`, `wy[k][l]`; the result gets the
/// definition's final `+ 0.0`. Bounds are checked once for the block.
///
/// # Panics
/// When a footprint does not lie in `data`, or `offs` or the weights are
/// shorter than `out`.
#[inline(always)]
pub(crate) fn blend_block<const C: usize, const N: usize, const B: usize>(
    data: &[f32],
    offs: &[u32; B],
    stride: usize,
    wx: &[[f32; B]; 4],
    wy: &[[f32; B]; 4],
    out: &mut [Vec4],
) {
    let n = out.len();
    let max = offs[..n].iter().copied().max().unwrap_or(0) as usize;
    assert!(
        n == 0 || max + span(C, N, stride) <= data.len(),
        "footprint past the table"
    );
    let p = data.as_ptr();
    for (l, o) in out.iter_mut().enumerate() {
        let wxl: [f32; N] = std::array::from_fn(|k| wx[k][l]);
        let wyl: [f32; N] = std::array::from_fn(|k| wy[k][l]);
        // SAFETY: every footprint lies in `data` (the largest offset was
        // checked above).
        let v = unsafe { blend_unchecked::<C, N>(p.add(offs[l] as usize), stride, wxl, wyl) };
        *o = v + Vec4::ZERO;
    }
}

/// The blend of the footprint at `p`.
///
/// # Safety
/// `p` must be valid for reads of the whole footprint ([`span`] floats).
#[inline(always)]
unsafe fn blend_unchecked<const C: usize, const N: usize>(
    p: *const f32,
    stride: usize,
    wx: [f32; N],
    wy: [f32; N],
) -> Vec4 {
    weigh(wx, wy, |i, j| {
        let mut v = [0.0f32; 4];
        // SAFETY: inside the footprint (the caller's contract).
        unsafe { std::ptr::copy_nonoverlapping(p.add(j * stride + i * C), v.as_mut_ptr(), C) };
        Vec4::from_array(v)
    })
}

/// Every output column's taps along x: stored column indices and weights
/// (`N` per column, `C` channels), and the row length they read.
pub(crate) struct Columns<const C: usize, const N: usize> {
    xs: Vec<usize>,
    wx: Vec<f32>,
    /// `(max index + 1) * C`: the floats of a row the columns read.
    end: usize,
}

impl<const C: usize, const N: usize> Columns<C, N> {
    /// The columns `xs` (`N` per output column) with weights `wx`.
    ///
    /// # Panics
    /// When `xs` and `wx` differ in length or are not whole columns.
    pub(crate) fn new(xs: Vec<usize>, wx: Vec<f32>) -> Self {
        assert!(
            xs.len() == wx.len() && xs.len().is_multiple_of(N),
            "columns of {N} taps"
        );
        let end = xs.iter().map(|&x| (x + 1) * C).max().unwrap_or(0);
        Columns { xs, wx, end }
    }
}

/// `out[i] = 0 + wx[i][0] row[xs[i][0]] + wx[i][1] row[xs[i][1]] + ...` per
/// channel, for every output column `i` (the definition's per-row sum; for
/// four channels in the `Vec4` operations of the per-point kernel).
///
/// # Panics
/// If the columns read past `row`.
#[inline]
pub(crate) fn filter_row<const C: usize, const N: usize>(
    row: &[f32],
    cols: &Columns<C, N>,
    out: &mut [f32],
) {
    let (xs, wx, end) = (&cols.xs[..], &cols.wx[..], cols.end);
    // One bounds check for the row instead of one per tap (every index is
    // below `end` by construction).
    assert!(end <= row.len(), "column index past the row");
    let row = row.as_ptr();
    for ((o, x), w) in out
        .chunks_exact_mut(C)
        .zip(xs.chunks_exact(N))
        .zip(wx.chunks_exact(N))
    {
        if C == 4 {
            let mut acc = Vec4::ZERO;
            for k in 0..N {
                // SAFETY: `x[k] * 4 + 4 <= end <= row.len()` (the columns
                // read at most `end` floats, checked above).
                let t = unsafe { std::ptr::read_unaligned(row.add(x[k] * 4).cast::<[f32; 4]>()) };
                acc += w[k] * Vec4::from_array(t);
            }
            o.copy_from_slice(&acc.to_array()[..C]);
        } else {
            let mut acc = [0.0f32; C];
            for k in 0..N {
                for (c, a) in acc.iter_mut().enumerate() {
                    // SAFETY: `x[k] * C + c < end <= row.len()`.
                    *a += w[k] * unsafe { *row.add(x[k] * C + c) };
                }
            }
            o.copy_from_slice(&acc);
        }
    }
}

crate::simd::entry!(
    /// `out[e] = 0 + w[0] rows[0][e] + ...` at `level`; see [`combine`].
    fn combine_at = combine_impl(out: &mut [f32], rows: &[&[f32]], w: &[f32])
);

/// `out[e] = 0 + w[0] rows[0][e] + w[1] rows[1][e] + ...` (1, 2 or 4 rows)
/// at `level`: the weighted sum of x-filtered rows that makes an output row
/// of a separable magnification.
///
/// # Panics
/// When a row is shorter than `out`, or `w` has fewer weights than rows, or
/// there are not 1, 2 or 4 rows.
pub(crate) fn combine(level: crate::simd::Level, out: &mut [f32], rows: &[&[f32]], w: &[f32]) {
    assert!(matches!(rows.len(), 1 | 2 | 4) && w.len() >= rows.len());
    assert!(
        rows.iter().all(|r| r.len() >= out.len()),
        "a row shorter than the output"
    );
    // SAFETY: the kernel reads `out.len()` floats of each row and writes
    // `out` (checked above).
    unsafe { combine_at(level, out, rows, w) }
}

#[inline(always)]
unsafe fn combine_impl<B: Backend>(out: &mut [f32], rows: &[&[f32]], w: &[f32]) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and every row holds `out.len()` floats.
    unsafe {
        match rows.len() {
            1 => combine_n::<B, 1>(out, rows, w),
            2 => combine_n::<B, 2>(out, rows, w),
            _ => combine_n::<B, 4>(out, rows, w),
        }
    }
}

#[inline(always)]
unsafe fn combine_n<B: Backend, const N: usize>(out: &mut [f32], rows: &[&[f32]], w: &[f32]) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and every row holds `out.len()` floats.
    unsafe {
        let n = out.len();
        let mut p = [std::ptr::null::<f32>(); N];
        let mut wv = [B::splat(0.0); N];
        for k in 0..N {
            assert!(rows[k].len() >= n);
            p[k] = rows[k].as_ptr();
            wv[k] = B::splat(w[k]);
        }
        let o = out.as_mut_ptr();
        let zero = B::splat(0.0);
        let mut e = 0;
        while e + 2 * B::LANES <= n {
            let (mut a, mut b) = (zero, zero);
            for k in 0..N {
                a = B::add(a, B::mul(wv[k], B::load(p[k].add(e))));
                b = B::add(b, B::mul(wv[k], B::load(p[k].add(e + B::LANES))));
            }
            B::store(o.add(e), a);
            B::store(o.add(e + B::LANES), b);
            e += 2 * B::LANES;
        }
        while e < n {
            let mut a = 0.0f32;
            for k in 0..N {
                a += w[k] * *p[k].add(e);
            }
            *o.add(e) = a;
            e += 1;
        }
    }
}
