//! The hand-written kernel of bilinear RGBA batch sampling, the most
//! common batch case (a colour table magnified or warped at random
//! points): used at the AVX2 and AVX-512 levels for 4-channel tables with
//! the bilinear filter.
//!
//! Points go in blocks of 16, in two stages:
//! 1. *Split*, in registers, 4 points per 256-bit f64 register: scale,
//!    texel-centre shift, floor, the f32 fraction with its "rounded up to
//!    1" fix, for `repeat` and `mirror` the `|x| < 2^30` test and the
//!    period reduction, the inside test, and the texel offset
//!    `fy * stride + fx * 4` (exact in f64, then one conversion to 32-bit
//!    lanes). The weights of a group of 4 points are kept as two 256-bit
//!    registers `[1 - fx | fx]` and `[1 - fy | fy]`.
//! 2. *Blend*, per point: the two texels of a row are 8 adjacent floats,
//!    one 256-bit load per row; a lane shuffle spreads the point's weights
//!    as `[w0 x4 | w1 x4]`; one multiply per row, one add for both row
//!    sums, one multiply across the rows; two points share the last add,
//!    the `+ 0.0` and a 256-bit store.
//!
//! All splits of a block run before its blends, so that the texel loads of
//! one group do not wait at the end of its own long split chain (measured
//! about a quarter faster than splitting and blending one group at a
//! time).
//!
//! Every operation is the one of the definition (the same IEEE-754
//! operation on the same operands, no FMA; additions only commuted), so
//! the result equals `TableTexture::interpolate` bit for bit (tested in
//! `table::batch`). A
//! point that is not finite, beyond `2^30` texels on a periodic axis, or
//! with a tap outside the table (wrapped, clamped or border: about 1.6% of
//! uniform points on a 256-texel axis) goes through the per-point path;
//! the tail of fewer than 16 points goes to the caller's block code.
//! On a `clamp` or `border` axis no range test is needed: NaN, infinities
//! and huge values all fail the inside test (tables are narrower than
//! `2^29` texels: the offsets fit 32-bit lanes).
//!
//! An AVX-512 split (8 points per register, masks in `k` registers) was
//! written and measured slower on the Zen 4 bench machine (6.4-7.5 ns per
//! point against 4.4-4.6 ns for this one, same run), so the AVX-512 level
//! runs this kernel too.

use glam::{DVec2, Vec4};
use std::arch::x86_64::*;

use super::texels::FAST;

/// A 4-channel table as the kernel sees it: the stored texels (logical
/// texels plus padding on both sides of each axis), row-major RGBA.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rgba<'a> {
    /// The stored texels.
    pub data: &'a [f32],
    /// Floats per stored row.
    pub stride: usize,
    /// Padding texels before the logical texel 0 (x, y).
    pub pad: [usize; 2],
    /// Logical texels (x, y).
    pub size: [usize; 2],
    /// Per axis: `n` for `repeat`, `2n` for `mirror`, else 0.
    pub period: [f64; 2],
}

impl Rgba<'_> {
    /// Whether the stored texels cover the logical ones with their padding
    /// (so every footprint the kernel's inside test admits is readable)
    /// and every texel offset fits the kernel's 32-bit lanes.
    fn is_consistent(&self) -> bool {
        let [w, h] = self.size;
        self.data.len() <= i32::MAX as usize
            && (self.pad[0] + w) * 4 <= self.stride
            && (self.pad[1] + h) * self.stride <= self.data.len()
    }
}

/// Groups of 4 points per block.
const GROUPS: usize = 4;

/// One axis of the table.
#[derive(Clone, Copy)]
struct Axis {
    /// Coordinate scale (1 or the table side).
    scale: f64,
    /// `n` for `repeat`, `2n` for `mirror` (the periodic modes), else 0.
    period: f64,
    /// `n - 2`: the largest first tap with both taps inside.
    last: f64,
}

/// What the blend stage needs of the table.
#[derive(Clone, Copy)]
struct Setup {
    x: Axis,
    y: Axis,
    /// Floats per stored row.
    stride: f64,
    /// Offset of the logical texel (0, 0): `pad_y * stride + pad_x * 4`.
    base: f64,
}

/// The split of one block of 16 points: per group of 4, the texel offsets,
/// the weights `[1 - f | f]` per axis, and which points are inside (bit
/// `4k + l` for lane `l` of group `k`; lanes hold the group's points in
/// the order 0, 2, 1, 3, see [`PAIRS`]).
struct Block {
    off: [[i32; 4]; GROUPS],
    wx: [__m256; GROUPS],
    wy: [__m256; GROUPS],
    ok: u32,
}

/// The lanes of a group's point pairs (0, 1) and (2, 3): `[x0 y0 x1 y1]`,
/// `[x2 y2 x3 y3]` unpack to `[x0 x2 x1 x3]`, `[y0 y2 y1 y3]`.
const PAIRS: [[usize; 2]; 2] = [[0, 2], [1, 3]];

/// One axis of 4 points: the first tap (f64), the fraction, and the
/// lanes that are inside (with `|x| < 2^30` when `P`, periodic).
#[inline(always)]
unsafe fn axis<const P: bool>(c: __m256d, a: &Axis) -> (__m256d, __m128, __m256d) {
    // SAFETY: the caller's contract: the CPU supports AVX2 and every pointer is valid for the lanes accessed (the table is consistent, see `Rgba`).
    unsafe {
        let one = _mm_set1_ps(1.0);
        let x = _mm256_mul_pd(c, _mm256_set1_pd(a.scale));
        let t = _mm256_sub_pd(x, _mm256_set1_pd(0.5));
        let i = _mm256_round_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(t);
        let f = _mm256_cvtpd_ps(_mm256_add_pd(_mm256_sub_pd(t, i), _mm256_setzero_pd()));
        // Rounded up to 1 in f32: the next tap with fraction 0.
        let up = _mm_cmp_ps::<_CMP_GE_OQ>(f, one);
        let frac = _mm_andnot_ps(up, f);
        let up64 = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_castps_si128(up)));
        let mut first = _mm256_blendv_pd(i, _mm256_add_pd(i, _mm256_set1_pd(1.0)), up64);
        let mut ok = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        if P {
            // False for NaN.
            let m = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
            ok = _mm256_cmp_pd::<_CMP_LT_OQ>(m, _mm256_set1_pd(FAST));
            // Exact (|first| < 2^31, period <= 2^30): as the general split.
            // (A conditional add/subtract for [-period, 2 period) with this
            // division as the fallback measured slower.)
            let per = _mm256_set1_pd(a.period);
            let q = _mm256_round_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(
                _mm256_div_pd(first, per),
            );
            first = _mm256_sub_pd(first, _mm256_mul_pd(per, q));
        }
        let inside = _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_GE_OQ>(first, _mm256_setzero_pd()),
            _mm256_cmp_pd::<_CMP_LE_OQ>(first, _mm256_set1_pd(a.last)),
        );
        (first, frac, _mm256_and_pd(ok, inside))
    }
}

/// Splits the 16 points at `p` (32 f64: x0 y0 x1 y1 ...) into `b`.
///
/// # Safety
/// The CPU must support AVX2; `p` must be valid for 32 reads.
#[inline(always)]
unsafe fn split<const PX: bool, const PY: bool>(p: *const f64, s: &Setup, b: &mut Block) {
    // SAFETY: the caller's contract: the CPU supports AVX2 and every pointer is valid for the lanes accessed (the table is consistent, see `Rgba`).
    unsafe {
        let one = _mm_set1_ps(1.0);
        for k in 0..GROUPS {
            let a = _mm256_loadu_pd(p.add(8 * k));
            let c = _mm256_loadu_pd(p.add(8 * k + 4));
            let (fx, wx, okx) = axis::<PX>(_mm256_unpacklo_pd(a, c), &s.x);
            let (fy, wy, oky) = axis::<PY>(_mm256_unpackhi_pd(a, c), &s.y);
            let ok = _mm256_movemask_pd(_mm256_and_pd(okx, oky)) as u32;
            b.ok = if k == 0 { ok } else { b.ok | ok << (4 * k) };
            // Exact in f64 (below 2^31 where inside, by `applies`).
            let off = _mm256_add_pd(
                _mm256_mul_pd(fy, _mm256_set1_pd(s.stride)),
                _mm256_add_pd(
                    _mm256_mul_pd(fx, _mm256_set1_pd(4.0)),
                    _mm256_set1_pd(s.base),
                ),
            );
            _mm_storeu_si128(b.off[k].as_mut_ptr().cast(), _mm256_cvttpd_epi32(off));
            // [1 - f | f] (interp::linear).
            b.wx[k] = _mm256_set_m128(wx, _mm_sub_ps(one, wx));
            b.wy[k] = _mm256_set_m128(wy, _mm_sub_ps(one, wy));
        }
    }
}

/// Bilinear batch sampling of a 4-channel table at `pts * scale` (texel
/// coordinates) into `out`, equal bit for bit to the per-point path:
/// `point(i)` is that path for point `i` (taps outside the table, huge or
/// non-finite coordinates), `tail` the block code for the last points that
/// fill no block of 16. Returns false (nothing written) when the CPU (or
/// `level`) lacks AVX2 or the table does not fit the kernel.
///
/// # Panics
/// When `pts` and `out` differ in length.
pub(crate) fn rgba(
    level: crate::simd::Level,
    t: &Rgba,
    pts: &[DVec2],
    scale: [f64; 2],
    out: &mut [Vec4],
    point: &dyn Fn(usize) -> Vec4,
    tail: &mut dyn FnMut(&[DVec2], &mut [Vec4]),
) -> bool {
    assert_eq!(pts.len(), out.len(), "points and output differ in length");
    if level.min(crate::simd::detected()) < crate::simd::Level::Avx2 || !t.is_consistent() {
        return false;
    }
    // SAFETY: the CPU has AVX2 (checked above); the table is consistent
    // and the lengths agree.
    unsafe { rgba_avx2(t, pts, scale, out, point, tail) };
    true
}

/// [`rgba`] once checked.
///
/// # Safety
/// The CPU must support AVX2; `t.is_consistent()`; `pts.len() ==
/// out.len()`.
#[target_feature(enable = "avx2")]
unsafe fn rgba_avx2(
    t: &Rgba,
    pts: &[DVec2],
    scale: [f64; 2],
    out: &mut [Vec4],
    point: &dyn Fn(usize) -> Vec4,
    tail: &mut dyn FnMut(&[DVec2], &mut [Vec4]),
) {
    let [w, h] = t.size;
    let stride = t.stride;
    let s = Setup {
        x: Axis {
            scale: scale[0],
            period: t.period[0],
            last: w as f64 - 2.0,
        },
        y: Axis {
            scale: scale[1],
            period: t.period[1],
            last: h as f64 - 2.0,
        },
        stride: stride as f64,
        base: (t.pad[1] * stride + t.pad[0] * 4) as f64,
    };
    // SAFETY: forwarded from the caller.
    unsafe {
        match (s.x.period > 0.0, s.y.period > 0.0) {
            (false, false) => kernel::<false, false>(t.data, pts, &s, out, point, tail),
            (true, false) => kernel::<true, false>(t.data, pts, &s, out, point, tail),
            (false, true) => kernel::<false, true>(t.data, pts, &s, out, point, tail),
            (true, true) => kernel::<true, true>(t.data, pts, &s, out, point, tail),
        }
    }
}

/// The kernel: splits and blends of whole blocks, the rest to the general
/// code.
#[inline(always)]
unsafe fn kernel<const PX: bool, const PY: bool>(
    data: &[f32],
    pts: &[DVec2],
    s: &Setup,
    out: &mut [Vec4],
    point: &dyn Fn(usize) -> Vec4,
    tail: &mut dyn FnMut(&[DVec2], &mut [Vec4]),
) {
    // SAFETY: the caller's contract: the CPU supports AVX2 and every pointer is valid for the lanes accessed (the table is consistent, see `Rgba`).
    unsafe {
        let data = data.as_ptr();
        let stride = s.stride as usize;
        let zero = _mm256_setzero_ps();
        // Spreads lane l of `[w0 | w1]` as `[w0 x4 | w1 x4]`.
        let spread =
            [0, 1, 2, 3].map(|l| _mm256_setr_epi32(l, l, l, l, l + 4, l + 4, l + 4, l + 4));
        let p = pts.as_ptr().cast::<f64>();
        let o = out.as_mut_ptr().cast::<f32>();
        let mut b = Block {
            off: [[0; 4]; GROUPS],
            wx: [zero; GROUPS],
            wy: [zero; GROUPS],
            ok: 0,
        };
        let n = pts.len() / (4 * GROUPS);
        for blk in 0..n {
            split::<PX, PY>(p.add(8 * GROUPS * blk), s, &mut b);
            for k in 0..GROUPS {
                let g = blk * GROUPS + k;
                let ok = (b.ok >> (4 * k)) & 0xF;
                let (wx, wy) = (b.wx[k], b.wy[k]);
                // The two pairs of the group, unrolled so that the lanes are
                // constants (`PAIRS`).
                macro_rules! pair {
                    ($j:literal, $la:literal, $lb:literal) => {{
                        let i = 4 * g + 2 * $j;
                        if ok >> $la & ok >> $lb & 1 == 0 {
                            // A point of the pair has a tap outside the table (or
                            // a coordinate out of range): the points one by one,
                            // those through the per-point path.
                            let offs = [b.off[k][$la], b.off[k][$lb]];
                            let spreads = [spread[$la], spread[$lb]];
                            one_by_one(
                                data,
                                stride,
                                ok,
                                [$la, $lb],
                                offs,
                                spreads,
                                wx,
                                wy,
                                i,
                                o,
                                point,
                            );
                        } else {
                            let qa = lerp_rows(
                                data.add(b.off[k][$la] as usize),
                                stride,
                                wx,
                                wy,
                                spread[$la],
                            );
                            let qb = lerp_rows(
                                data.add(b.off[k][$lb] as usize),
                                stride,
                                wx,
                                wy,
                                spread[$lb],
                            );
                            // [qa.lo + qa.hi | qb.hi + qb.lo]: the two points.
                            let v = _mm256_add_ps(
                                _mm256_blend_ps::<0xF0>(qa, qb),
                                _mm256_permute2f128_ps::<0x21>(qa, qb),
                            );
                            // The definition starts its sums at +0.0: this gives its bits.
                            _mm256_storeu_ps(o.add(4 * i), _mm256_add_ps(v, zero));
                        }
                    }};
                }
                const _: () = assert!(PAIRS[0][0] == 0 && PAIRS[0][1] == 2);
                const _: () = assert!(PAIRS[1][0] == 1 && PAIRS[1][1] == 3);
                pair!(0, 0, 2);
                pair!(1, 1, 3);
            }
        }
        let r = 4 * GROUPS * n..pts.len();
        tail(&pts[r.clone()], &mut out[r]);
    }
}

/// The two points `i`, `i + 1` of a pair one by one (lanes `lanes`, inside
/// where their bit in `ok` is set), the outside ones through `point`; out
/// of line, off the kernel's fast path.
///
/// # Safety
/// As [`kernel`]: AVX2, footprints of the inside lanes readable, `o` valid
/// for the pair's 8 floats.
#[cold]
#[inline(never)]
#[allow(clippy::too_many_arguments)]
#[target_feature(enable = "avx2")]
unsafe fn one_by_one(
    data: *const f32,
    stride: usize,
    ok: u32,
    lanes: [u32; 2],
    offs: [i32; 2],
    spreads: [__m256i; 2],
    wx: __m256,
    wy: __m256,
    i: usize,
    o: *mut f32,
    point: &dyn Fn(usize) -> Vec4,
) {
    for k in 0..2 {
        let v = if ok >> lanes[k] & 1 == 0 {
            point(i + k)
        } else {
            // SAFETY: an inside lane's footprint is readable (the caller).
            let q = unsafe { lerp_rows(data.add(offs[k] as usize), stride, wx, wy, spreads[k]) };
            let v = _mm_add_ps(_mm256_castps256_ps128(q), _mm256_extractf128_ps::<1>(q));
            Vec4::from(_mm_add_ps(v, _mm_setzero_ps()))
        };
        // SAFETY: `o` covers the pair (the caller).
        unsafe { o.add(4 * (i + k)).cast::<Vec4>().write_unaligned(v) };
    }
}

/// The blend of one point from its footprint at `base` (row stride
/// `stride` floats) and the weights of its group, spread by `spread`,
/// without the final add: `[wy0 row0 | wy1 row1]`.
#[inline(always)]
unsafe fn lerp_rows(
    base: *const f32,
    stride: usize,
    wx: __m256,
    wy: __m256,
    spread: __m256i,
) -> __m256 {
    // SAFETY: the caller's contract: the CPU supports AVX2 and every pointer is valid for the lanes accessed (the table is consistent, see `Rgba`).
    unsafe {
        // [t00 | t10] and [t01 | t11].
        let r0 = _mm256_loadu_ps(base);
        let r1 = _mm256_loadu_ps(base.add(stride));
        let wxl = _mm256_permutevar8x32_ps(wx, spread);
        let p0 = _mm256_mul_ps(wxl, r0);
        let p1 = _mm256_mul_ps(wxl, r1);
        // [p0.lo | p1.hi] + [p0.hi | p1.lo]
        // = [wx0 t00 + wx1 t10 | wx0 t01 + wx1 t11] (commuted).
        let rows = _mm256_add_ps(
            _mm256_blend_ps::<0xF0>(p0, p1),
            _mm256_permute2f128_ps::<0x21>(p0, p1),
        );
        _mm256_mul_ps(_mm256_permutevar8x32_ps(wy, spread), rows)
    }
}
