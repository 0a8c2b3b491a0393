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
//! the result equals [`TableTexture::interpolate`] bit for bit (tested). A
//! point that is not finite, beyond `2^30` texels on a periodic axis, or
//! with a tap outside the table (wrapped, clamped or border: about 1.6% of
//! uniform points on a 256-texel axis) goes through the per-point path;
//! the tail of fewer than 16 points goes to the block code of the parent
//! module.
//! On a `clamp` or `border` axis no range test is needed: NaN, infinities
//! and huge values all fail the inside test (tables are narrower than
//! `2^29` texels, see [`applies`]).
//!
//! An AVX-512 split (8 points per register, masks in `k` registers) was
//! written and measured slower on the Zen 4 bench machine (6.4-7.5 ns per
//! point against 4.4-4.6 ns for this one, same run), so the AVX-512 level
//! runs this kernel too.

#![allow(unsafe_op_in_unsafe_fn)]

use super::{blocks, period, FAST, LINEAR};
use crate::table::sampler::TableTexture;
use glam::{DVec2, Vec4};
use std::arch::x86_64::*;

/// Groups of 4 points per block.
const GROUPS: usize = 4;

/// Whether the kernel applies: bilinear filter, 4 channels, and every texel
/// offset fits the 32-bit lanes (so tables are narrower than `2^29`).
pub(super) fn applies(t: &TableTexture) -> bool {
    t.filter() == crate::table::Filter::Bilinear
        && t.texels().channels() == 4
        && t.store().0.data().len() <= i32::MAX as usize
}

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
        let q = _mm256_round_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(_mm256_div_pd(
            first, per,
        ));
        first = _mm256_sub_pd(first, _mm256_mul_pd(per, q));
    }
    let inside = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_GE_OQ>(first, _mm256_setzero_pd()),
        _mm256_cmp_pd::<_CMP_LE_OQ>(first, _mm256_set1_pd(a.last)),
    );
    (first, frac, _mm256_and_pd(ok, inside))
}

/// Splits the 16 points at `p` (32 f64: x0 y0 x1 y1 ...) into `b`.
///
/// # Safety
/// The CPU must support AVX2; `p` must be valid for 32 reads.
#[inline(always)]
unsafe fn split<const PX: bool, const PY: bool>(p: *const f64, s: &Setup, b: &mut Block) {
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

/// Bilinear batch sampling of a 4-channel table at `pts * scale` (texel
/// coordinates) into `out`, equal bit for bit to the per-point path.
///
/// # Safety
/// The CPU must support AVX2; [`applies`] must hold; `pts.len() ==
/// out.len()`.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn rgba_avx2(t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]) {
    debug_assert!(applies(t) && pts.len() == out.len());
    let (tab, pad) = t.store();
    let [w, h] = t.size();
    let wrap = t.wrap();
    let stride = tab.width() * 4;
    let s = Setup {
        x: Axis {
            scale: scale[0],
            period: period(wrap.u, w),
            last: w as f64 - 2.0,
        },
        y: Axis {
            scale: scale[1],
            period: period(wrap.v, h),
            last: h as f64 - 2.0,
        },
        stride: stride as f64,
        base: (pad[1] * stride + pad[0] * 4) as f64,
    };
    match (s.x.period > 0.0, s.y.period > 0.0) {
        (false, false) => kernel::<false, false>(t, pts, &s, scale, out),
        (true, false) => kernel::<true, false>(t, pts, &s, scale, out),
        (false, true) => kernel::<false, true>(t, pts, &s, scale, out),
        (true, true) => kernel::<true, true>(t, pts, &s, scale, out),
    }
}

/// The kernel: splits and blends of whole blocks, the rest to the general
/// code.
#[inline(always)]
unsafe fn kernel<const PX: bool, const PY: bool>(
    t: &TableTexture,
    pts: &[DVec2],
    s: &Setup,
    scale: [f64; 2],
    out: &mut [Vec4],
) {
    let data = t.store().0.data().as_ptr();
    let stride = s.stride as usize;
    let zero = _mm256_setzero_ps();
    // Spreads lane l of `[w0 | w1]` as `[w0 x4 | w1 x4]`.
    let spread = [0, 1, 2, 3].map(|l| _mm256_setr_epi32(l, l, l, l, l + 4, l + 4, l + 4, l + 4));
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
            for (j, [la, lb]) in PAIRS.into_iter().enumerate() {
                let i = 4 * g + 2 * j;
                if ok >> la & ok >> lb & 1 == 0 {
                    // A point of the pair has a tap outside the table (or
                    // a coordinate out of range): the points one by one,
                    // those through the per-point path.
                    for (l, i) in [(la, i), (lb, i + 1)] {
                        let v = if ok >> l & 1 == 0 {
                            t.interpolate(pts[i].x * scale[0], pts[i].y * scale[1])
                        } else {
                            let q = lerp_rows(
                                data.add(b.off[k][l] as usize),
                                stride,
                                wx,
                                wy,
                                spread[l],
                            );
                            let v = _mm_add_ps(
                                _mm256_castps256_ps128(q),
                                _mm256_extractf128_ps::<1>(q),
                            );
                            Vec4::from(_mm_add_ps(v, _mm_setzero_ps()))
                        };
                        o.add(4 * i).cast::<Vec4>().write_unaligned(v);
                    }
                    continue;
                }
                let qa = lerp_rows(data.add(b.off[k][la] as usize), stride, wx, wy, spread[la]);
                let qb = lerp_rows(data.add(b.off[k][lb] as usize), stride, wx, wy, spread[lb]);
                // [qa.lo + qa.hi | qb.hi + qb.lo]: the two points.
                let v = _mm256_add_ps(
                    _mm256_blend_ps::<0xF0>(qa, qb),
                    _mm256_permute2f128_ps::<0x21>(qa, qb),
                );
                // The definition starts its sums at +0.0: this gives its bits.
                _mm256_storeu_ps(o.add(4 * i), _mm256_add_ps(v, zero));
            }
        }
    }
    let r = 4 * GROUPS * n..pts.len();
    general(t, &pts[r.clone()], scale, &mut out[r]);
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

/// The general block code for the points the kernel leaves (out of line:
/// keeps the kernel's registers free).
#[inline(never)]
#[target_feature(enable = "avx2")]
unsafe fn general(t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]) {
    blocks::<4, LINEAR, 2, true>(t, pts, scale, out);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{Filter, Texture, Wrap, WrapMode};

    fn bits(v: Vec4) -> [u32; 4] {
        v.to_array().map(f32::to_bits)
    }

    /// The kernel (where the CPU has AVX2) equals the per-point path bit
    /// for bit on points over several periods, on blocks that take the
    /// fast path (every point inside,
    /// including texel centres and edges, their f64 neighbours and
    /// fractions that round up to 1 in f32), on blocks with one point
    /// outside, huge or not finite among inside ones (in every lane), and
    /// on lengths that leave a tail; for every wrap mode pair, on tables
    /// with zeros of both signs, with texel and texture coordinates (scale
    /// 1 and the table size).
    #[test]
    fn kernel_equals_pointwise_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        for (w, h) in [(16, 13), (2, 2), (300, 5), (3, 64)] {
            let tex = Texture::from_fn(w, h, 4, |x, y| {
                let k = (x * 7 + y * 13) % 11;
                let v = |c: usize| match (k + c) % 5 {
                    0 => 0.0,
                    1 => -0.0,
                    j => (x as f32 - y as f32 * 0.37) * j as f32 * 0.125,
                };
                Vec4::new(v(0), v(1), v(2), v(3))
            })
            .unwrap();
            let inside = |u: f64, n: usize| 0.5 + u * (n as f64 - 1.0);
            let mut pts = Vec::new();
            // Random points inside (the fast path when the group is).
            for _ in 0..256 {
                pts.push(DVec2::new(inside(unit(), w), inside(unit(), h)));
            }
            // Random points over several periods (the periodic modes'
            // conditional reduction and their floor division), and near
            // [0, n) (edge taps wrap or clamp).
            for span in [6.0, 1.1] {
                for _ in 0..256 {
                    let c = |u: f64, n: usize| (u - 0.5) * span * n as f64 + 0.5 * n as f64;
                    pts.push(DVec2::new(c(unit(), w), c(unit(), h)));
                }
            }
            // Texel centres and edges inside, and their f64 neighbours;
            // just below a centre, t - floor(t) rounds up to 1 in f32.
            let mut special = Vec::new();
            for k in 0..w.max(h) {
                let b = k as f64 + 0.5;
                special.extend([b, b.next_up(), b.next_down(), k as f64 + 1.0, b - 1e-12]);
            }
            for (i, &x) in special.iter().enumerate() {
                let y = special[(i * 7 + 3) % special.len()];
                pts.push(DVec2::new(x.min(w as f64 - 0.5), y.min(h as f64 - 0.5)));
            }
            // One bad point among inside ones, in every lane of a block.
            let bad = [
                -3.0,
                w as f64 + 4.0,
                f64::NAN,
                f64::INFINITY,
                2e9,
                -0.0,
                f64::NEG_INFINITY,
                1e300,
                FAST + 0.75,
                -FAST * 4.0,
            ];
            for (i, &b) in bad.iter().enumerate() {
                for lane in 0..16 {
                    let mut blk: Vec<DVec2> = (0..16)
                        .map(|_| DVec2::new(inside(unit(), w), inside(unit(), h)))
                        .collect();
                    blk[lane] = if i % 2 == 0 {
                        DVec2::new(b, blk[lane].y)
                    } else {
                        DVec2::new(blk[lane].x, b)
                    };
                    pts.extend(blk);
                }
            }
            pts.extend((0..7).map(|_| DVec2::new(inside(unit(), w), inside(unit(), h))));
            for u in Wrap::ALL {
                for v in Wrap::ALL {
                    let mode = WrapMode {
                        u,
                        v,
                        border: Vec4::new(0.5, -0.0, 2.0, -1.0),
                    };
                    let tt = TableTexture::new(tex.clone(), Filter::Bilinear, mode);
                    assert!(applies(&tt));
                    for scale in [[1.0, 1.0], [w as f64, h as f64]] {
                        let q: Vec<DVec2> = pts
                            .iter()
                            .map(|p| DVec2::new(p.x / scale[0], p.y / scale[1]))
                            .collect();
                        let want: Vec<[u32; 4]> = q
                            .iter()
                            .map(|p| bits(tt.interpolate(p.x * scale[0], p.y * scale[1])))
                            .collect();
                        let mut out = vec![Vec4::splat(7.0); q.len()];
                        // SAFETY: AVX2 detected, `applies` holds, equal
                        // lengths.
                        unsafe { rgba_avx2(&tt, &q, scale, &mut out) };
                        for (i, o) in out.iter().enumerate() {
                            assert_eq!(bits(*o), want[i], "{w}x{h} {u}/{v} at {}", q[i]);
                        }
                    }
                }
            }
        }
    }
}
