//! Batch sampling of a [`TableTexture`] at many arbitrary points
//! ([`TableTexture::interpolate_many`], [`TableTexture::sample_many`]):
//! the same filtered values as one [`TableTexture::interpolate`] /
//! [`TableTexture::sample`] per point, **bit for bit**, for every filter,
//! wrap mode and channel count, at every SIMD level (lecture 5: the
//! interpolation of a table at points the mapping produces, e.g. after a
//! warp, so no row structure is assumed).
//!
//! # How
//! Points go in blocks of 16, in two stages:
//! 1. *Split* (per axis, the whole block at once): scale, the coordinate
//!    policy (non-finite -> 0), the texel-centre shift, `floor`, the f32
//!    fraction with its "rounded up to 1" fix, the first tap index (for
//!    `repeat` reduced modulo `n`, for `mirror` modulo `2n`, in exact f64
//!    arithmetic) and the *value* weights only (no weight derivatives).
//!    This is straight-line code over fixed-size arrays, compiled once per
//!    SIMD level of [`crate::simd`] (`#[target_feature]`, chosen at run time
//!    and forced with `PROCTEX_SIMD`), so the compiler vectorises it with
//!    that level's instructions (`vroundpd`, `vdivpd`, `vcvtpd2ps`, 4-16
//!    lanes); the scalar level uses the truncating `floor` of
//!    [`super::filter`]. Every step is one IEEE-754 operation per lane, no
//!    FMA, so all levels give the same bits.
//! 2. *Gather and blend* (per point): when every tap lies inside the table,
//!    the `N x N` texels are read with straight 128-bit loads (an RGBA f32
//!    texel is one 4-lane vector; 1-3 channel texels are loaded into the low
//!    lanes, the rest 0) and blended with 4-lane multiplies and adds, rows
//!    first, in the order of the definition. Otherwise the taps are resolved
//!    through the wrap mode (border colour included) once per axis.
//!
//! Bilinear sampling of 4-channel tables at the AVX2 and AVX-512 levels
//! has its own hand-written kernel (`simd/bilinear.rs`): the split
//! in registers (4 points per f64 register), the offsets computed exactly
//! in f64, and the two texels of a row blended as one 256-bit vector;
//! points with a tap outside the table or a non-finite or huge coordinate
//! take the per-point path. It is bit-identical as well.
//!
//! The definition sums from 0 (`0 + w0 t0 + w1 t1 + ...`); the batch path
//! starts from the first product and adds `+0.0` at the end instead. The two
//! differ only in the sign of a zero partial sum, and the definition's
//! result is never `-0.0` (it starts at `+0.0`), so `+0.0` at the end gives
//! the same bits (tested, zero texels included).
//!
//! # Coordinate range
//! As the per-point path ([`super::sampler`]): NaN or infinite coordinates
//! read as 0; finite coordinates beyond `+-2^52` texels clamp. Points with
//! a texel coordinate of magnitude `2^30` or more take the per-point path
//! (the batch split keeps tap indices in `i32`).

use super::sampler::TableTexture;
use super::wrap::Wrap;
use crate::interp;
use crate::lattice::MAGIC;
use crate::simd::texels::{blend, blend_block, load, weigh, FAST};
use crate::simd::{self, Level};
use glam::{DVec2, Vec4};

/// Points per block of the split stage.
const BLOCK: usize = 16;

/// Filter kinds of the split stage (const generic parameter).
const NEAREST: u8 = 0;
const LINEAR: u8 = 1;
const CATMULL_ROM: u8 = 2;
const BSPLINE: u8 = 3;

impl TableTexture {
    /// [`TableTexture::interpolate`] at every texel coordinate `xy[i]`,
    /// written to `out[i]`: the same bits as one call per point, faster
    /// (see the module docs). Output range as `interpolate`.
    ///
    /// # Panics
    /// When `out.len() != xy.len()`.
    ///
    /// See also [`TableTexture::sample_many`].
    pub fn interpolate_many(&self, xy: &[DVec2], out: &mut [Vec4]) {
        self.many(xy, [1.0, 1.0], out);
    }

    /// [`TableTexture::sample`] at every texture coordinate `uv[i]` (`[0,
    /// 1)^2` covers the table once), written to `out[i]`: the same bits as
    /// one call per point, faster (see the module docs).
    ///
    /// # Panics
    /// When `out.len() != uv.len()`.
    pub fn sample_many(&self, uv: &[DVec2], out: &mut [Vec4]) {
        let [w, h] = self.size();
        self.many(uv, [w as f64, h as f64], out);
    }

    /// Texel coordinates `p * scale` (the multiply is exact for 1.0).
    fn many(&self, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]) {
        assert_eq!(pts.len(), out.len(), "points and output differ in length");
        many_at(simd::active(), self, pts, scale, out);
    }
}

/// The batch kernel at `level` (lowered to what the CPU supports): the
/// hand-written bilinear RGBA kernel where it applies, else the block code
/// compiled for the level.
pub(crate) fn many_at(
    level: Level,
    t: &TableTexture,
    pts: &[DVec2],
    scale: [f64; 2],
    out: &mut [Vec4],
) {
    let (tab, _) = t.store();
    let Some(data) = tab.data() else {
        // A native-depth (8/16-bit) table: the per-point kernel, which
        // reads through the lookup tables (the same bits, not the SIMD
        // loads of `f32` rows).
        for (p, o) in pts.iter().zip(out.iter_mut()) {
            *o = t.interpolate(p.x * scale[0], p.y * scale[1]);
        }
        return;
    };
    #[cfg(target_arch = "x86_64")]
    if t.filter() == crate::table::Filter::Bilinear && t.texels().channels() == 4 {
        let (tab, pad) = t.store();
        let [w, h] = t.size();
        let wrap = t.wrap();
        let rgba = simd::bilinear::Rgba {
            data,
            stride: tab.width() * 4,
            pad,
            size: [w, h],
            period: [period(wrap.u, w), period(wrap.v, h)],
        };
        let point = |i: usize| t.interpolate(pts[i].x * scale[0], pts[i].y * scale[1]);
        let mut tail = |p: &[DVec2], o: &mut [Vec4]| bilinear_tail(level, t, p, scale, o);
        if simd::bilinear::rgba(level, &rgba, pts, scale, out, &point, &mut tail) {
            return;
        }
    }
    run_at(level, t, pts, scale, out);
}

/// `run::<true>` (rounded block sizes) at a SIMD level, `run::<false>` on
/// the scalar path.
#[inline(always)]
fn run_level(t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4], vector: bool) {
    if vector {
        run::<true>(t, pts, scale, out);
    } else {
        run::<false>(t, pts, scale, out);
    }
}

simd::multiversion!(
    /// The block code compiled for `level`.
    fn run_simd[] = run_level(t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4], vector: bool)
);

/// The block code at `level`.
fn run_at(level: Level, t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]) {
    let vector = level.min(simd::detected()) > Level::Scalar;
    run_simd(level, t, pts, scale, out, vector);
}

/// The bilinear block code for the points the kernel leaves (compiled for
/// AVX2, the kernel's level).
#[cfg(target_arch = "x86_64")]
fn bilinear_tail(level: Level, t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]) {
    #[inline(always)]
    fn tail(t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]) {
        blocks::<4, LINEAR, 2, true>(t, pts, scale, out);
    }
    simd::multiversion!(fn tail_at[] = tail(t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]));
    tail_at(level, t, pts, scale, out);
}

/// The period the first tap index of an axis of `n` texels is reduced by:
/// `n` for `repeat`, `2n` for `mirror`, 0 (none) otherwise.
fn period(m: Wrap, n: usize) -> f64 {
    match m {
        Wrap::Repeat => n as f64,
        Wrap::Mirror => 2.0 * n as f64,
        _ => 0.0,
    }
}

/// Monomorphises per channel count, filter kind and tap count.
#[inline(always)]
fn run<const ROUND: bool>(t: &TableTexture, pts: &[DVec2], scale: [f64; 2], out: &mut [Vec4]) {
    use super::filter::Filter as F;
    macro_rules! go {
        ($c:literal) => {
            match t.filter() {
                F::Nearest => blocks::<$c, NEAREST, 1, ROUND>(t, pts, scale, out),
                F::Bilinear => blocks::<$c, LINEAR, 2, ROUND>(t, pts, scale, out),
                F::Bicubic => blocks::<$c, CATMULL_ROM, 4, ROUND>(t, pts, scale, out),
                F::BSpline | F::BSplineApprox => {
                    blocks::<$c, BSPLINE, 4, ROUND>(t, pts, scale, out)
                }
            }
        };
    }
    match t.texels().channels() {
        1 => go!(1),
        2 => go!(2),
        3 => go!(3),
        _ => go!(4),
    }
}

/// One axis of the table as the split stage sees it.
#[derive(Clone, Copy)]
struct Axis {
    /// Coordinate scale (1 or the table side).
    scale: f64,
    /// `n` for `repeat`, `2n` for `mirror`, 0 otherwise: the period the
    /// first tap index is reduced by.
    period: f64,
}

/// The split of one axis for a block: first tap index (reduced by the
/// period) and value weights, per point.
struct Split {
    first: [i32; BLOCK],
    w: [[f32; BLOCK]; 4],
}

/// `floor(t)` for `|t| < 2^30`: `roundpd` where SSE4.1 exists, else the
/// truncating floor of the filter module (equal bit for bit).
#[inline(always)]
fn floor<const ROUND: bool>(t: f64) -> f64 {
    if ROUND {
        t.floor()
    } else {
        let i = t as i64 as f64;
        let f = if i > t { i - 1.0 } else { i };
        f.copysign(t)
    }
}

/// The value weights of kind `K` at fraction `f` (those of
/// [`super::filter::Filter::taps`], without derivatives).
#[inline(always)]
fn weights<const K: u8>(f: f32) -> [f32; 4] {
    match K {
        NEAREST => [1.0, 0.0, 0.0, 0.0],
        LINEAR => {
            let w = interp::linear(f).0;
            [w[0], w[1], 0.0, 0.0]
        }
        CATMULL_ROM => interp::catmull_rom(f).0,
        _ => interp::bspline(f).0,
    }
}

/// The split stage for one axis of a block: `c[l]` are the raw
/// coordinates; `slow[l]` is set where the point needs the per-point path.
#[inline(always)]
fn split<const K: u8, const ROUND: bool>(
    c: &[f64; BLOCK],
    a: Axis,
    slow: &mut [bool; BLOCK],
    s: &mut Split,
) {
    for l in 0..BLOCK {
        let x = c[l] * a.scale;
        let m = x.abs();
        let fast = m < FAST;
        // Finite and beyond 2^30: the per-point path (NaN and inf read 0).
        slow[l] |= !fast & (m <= f64::MAX);
        let t = if fast { x } else { 0.0 };
        let (first, w) = if K == NEAREST {
            (floor::<ROUND>(t), weights::<K>(0.0))
        } else {
            let t = t - 0.5;
            let i = floor::<ROUND>(t);
            let f = (t - i + 0.0) as f32;
            let up = f >= 1.0;
            let i = if up { i + 1.0 } else { i };
            let f = if up { 0.0 } else { f };
            let first = if K == LINEAR { i } else { i - 1.0 };
            (first, weights::<K>(f))
        };
        // Exact: |first| < 2^31 and period <= 2^16, so first / period is
        // never rounded across an integer and every product is exact.
        let first = if a.period > 0.0 {
            first - a.period * floor::<ROUND>(first / a.period)
        } else {
            first
        };
        s.first[l] = (first + MAGIC).to_bits() as u32 as i32;
        for (k, wk) in w.iter().enumerate() {
            s.w[k][l] = *wk;
        }
    }
}

/// The stored indices of the `N` taps from `first` (already reduced by the
/// axis period) on an axis of `n` logical texels; `index` maps a logical
/// index for `clamp` and `border` (with the B-spline padding).
#[inline(always)]
fn resolve<const N: usize>(
    wrap: Wrap,
    first: i32,
    n: usize,
    index: impl Fn(i64) -> Option<usize>,
) -> [Option<usize>; N] {
    let mut out = [None; N];
    let n = n as i64;
    match wrap {
        Wrap::Repeat => {
            // first in [0, n).
            for (k, o) in out.iter_mut().enumerate() {
                let mut i = i64::from(first) + k as i64;
                while i >= n {
                    i -= n;
                }
                *o = Some(i as usize);
            }
        }
        Wrap::Mirror => {
            // first in [0, 2n).
            for (k, o) in out.iter_mut().enumerate() {
                let mut i = i64::from(first) + k as i64;
                while i >= 2 * n {
                    i -= 2 * n;
                }
                *o = Some(if i >= n { 2 * n - 1 - i } else { i } as usize);
            }
        }
        _ => {
            for (k, o) in out.iter_mut().enumerate() {
                *o = index(i64::from(first) + k as i64);
            }
        }
    }
    out
}

/// The batch kernel for `C` channels, filter kind `K` with `N` taps.
#[inline(always)]
fn blocks<const C: usize, const K: u8, const N: usize, const ROUND: bool>(
    t: &TableTexture,
    pts: &[DVec2],
    scale: [f64; 2],
    out: &mut [Vec4],
) {
    let (tab, pad) = t.store();
    let [w, h] = t.size();
    let wrap = t.wrap();
    let data = tab
        .data()
        .expect("native-depth tables take the per-point path (many_at)");
    let stride = tab.width() * C;
    let ax = Axis {
        scale: scale[0],
        period: period(wrap.u, w),
    };
    let ay = Axis {
        scale: scale[1],
        period: period(wrap.v, h),
    };
    // Largest first tap index with every tap inside (-1: none).
    let lim = |n: usize| n as i64 - N as i64;
    let (lx, ly) = (lim(w), lim(h));
    let border = wrap.border;
    let mut sx = Split {
        first: [0; BLOCK],
        w: [[0.0; BLOCK]; 4],
    };
    let mut sy = Split {
        first: [0; BLOCK],
        w: [[0.0; BLOCK]; 4],
    };
    let (px, py) = (pad[0] as u32, pad[1] as u32);
    let (stride32, c32) = (stride as u32, C as u32);
    for (pts, out) in pts.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
        let mut cx = [0.0f64; BLOCK];
        let mut cy = [0.0f64; BLOCK];
        for (l, p) in pts.iter().enumerate() {
            cx[l] = p.x;
            cy[l] = p.y;
        }
        let mut slow = [false; BLOCK];
        split::<K, ROUND>(&cx, ax, &mut slow, &mut sx);
        split::<K, ROUND>(&cy, ay, &mut slow, &mut sy);
        // Texel offsets of the first taps (meaningful where inside) and
        // whether the whole block is inside.
        let mut off = [0u32; BLOCK];
        let mut all = pts.len() == BLOCK;
        for l in 0..BLOCK {
            let (fx, fy) = (sx.first[l], sy.first[l]);
            let inside =
                !slow[l] & (fx >= 0) & (i64::from(fx) <= lx) & (fy >= 0) & (i64::from(fy) <= ly);
            all &= inside;
            off[l] = (fy as u32)
                .wrapping_add(py)
                .wrapping_mul(stride32)
                .wrapping_add((fx as u32).wrapping_add(px).wrapping_mul(c32));
        }
        if all {
            // Every first tap satisfies `0 <= first <= n - N` on both axes,
            // so each point's N x N footprint lies in the stored table
            // (whose sides are the logical ones plus twice the padding);
            // `blend_block` checks the block's bounds once.
            blend_block::<C, N, BLOCK>(data, &off, stride, &sx.w, &sy.w, out);
            continue;
        }
        for (l, o) in out.iter_mut().enumerate() {
            if slow[l] {
                *o = t.interpolate(cx[l] * scale[0], cy[l] * scale[1]);
                continue;
            }
            let (fx, fy) = (sx.first[l], sy.first[l]);
            let wx: [f32; N] = std::array::from_fn(|k| sx.w[k][l]);
            let wy: [f32; N] = std::array::from_fn(|k| sy.w[k][l]);
            let v = if (0..=lx).contains(&i64::from(fx)) && (0..=ly).contains(&i64::from(fy)) {
                // Every tap inside: straight loads.
                let base = (fy as usize + pad[1]) * stride + (fx as usize + pad[0]) * C;
                blend::<C, N>(data, base, stride, wx, wy)
            } else {
                let xs: [Option<usize>; N] = resolve(wrap.u, fx, w, |i| t.column(i, pad[0]));
                let ys: [Option<usize>; N] = resolve(wrap.v, fy, h, |i| t.row(i, pad[1]));
                let tap = |i: usize, j: usize| match (xs[i], ys[j]) {
                    (Some(x), Some(y)) => {
                        let o = y * stride + x * C;
                        load::<C>(&data[o..o + C])
                    }
                    _ => border,
                };
                weigh(wx, wy, tap)
            };
            // The definition starts its sums at +0.0: this gives its bits.
            *o = v + Vec4::ZERO;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{Filter, Texture, WrapMode};

    fn rng(seed: u64) -> impl FnMut() -> u64 {
        let mut s = seed | 1;
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        }
    }

    /// Coordinates around and far outside a table of side `n`: random
    /// reals, texel centres and edges (exact halves and integers), the
    /// neighbours of both in f64, -0.0, NaN, infinities, and values around
    /// the batch limit 2^30 and the clamp limit 2^52.
    fn coords(n: usize, next: &mut impl FnMut() -> u64) -> Vec<f64> {
        let n = n as f64;
        let mut v = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            n,
            n - 0.5,
            n + 0.5,
            -n,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            FAST,
            -FAST,
            FAST - 0.5,
            -FAST + 0.25,
            FAST * 2.0 + 0.5,
            4_503_599_627_370_496.0,
            -4_503_599_627_370_496.0,
            1e300,
            -1e300,
            f64::MIN_POSITIVE,
            -1e-310,
        ];
        for k in -6..(n as i64 + 6) {
            let k = k as f64;
            for b in [k, k + 0.5] {
                v.extend([b, b.next_up(), b.next_down()]);
            }
        }
        for _ in 0..300 {
            let r = (next() >> 11) as f64 / (1u64 << 53) as f64;
            v.push(r * 3.0 * n - n);
        }
        v
    }

    fn table(w: usize, h: usize, ch: usize, next: &mut impl FnMut() -> u64) -> Texture {
        Texture::from_fn(w, h, ch, |_, _| {
            // Zeros of both signs and values of mixed sign.
            let mut c = || match next() % 8 {
                0 => 0.0,
                1 => -0.0,
                k => (next() >> 40) as f32 / (1u32 << 24) as f32 * 4.0 - 2.0 + k as f32 * 0.0,
            };
            Vec4::new(c(), c(), c(), c())
        })
        .unwrap()
    }

    fn bits(v: Vec4) -> [u32; 4] {
        v.to_array().map(f32::to_bits)
    }

    /// Batch equals per-point, bit for bit, for every filter, wrap pair,
    /// channel count and SIMD level this CPU supports, on tables of 1 to 16
    /// texels per side, the coordinates of [`coords`] and whole blocks of
    /// points inside the table.
    #[test]
    fn batch_equals_pointwise_bit_for_bit_at_every_level() {
        let mut next = rng(0x5EED_1234);
        let border = Vec4::new(0.25, -0.5, -0.0, 1.0);
        for (w, h) in [(7, 5), (1, 1), (2, 3), (4, 6), (16, 13)] {
            for ch in 1..=4 {
                let tex = table(w, h, ch, &mut next);
                let (xs, ys) = (coords(w, &mut next), coords(h, &mut next));
                // Pair every x with a y (cycling), plus a shuffled pairing.
                let mut pts: Vec<DVec2> = (0..xs.len().max(ys.len()))
                    .map(|i| DVec2::new(xs[i % xs.len()], ys[i % ys.len()]))
                    .collect();
                for i in 0..pts.len() {
                    let j = next() as usize % pts.len();
                    let y = pts[j].y;
                    pts.push(DVec2::new(pts[i].x, y));
                }
                // Whole blocks inside the table (the all-inside path).
                let r = |next: &mut dyn FnMut() -> u64, n: usize| {
                    let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
                    1.5 + u * (n as f64 - 3.0).max(0.0)
                };
                for _ in 0..64 {
                    pts.push(DVec2::new(r(&mut next, w), r(&mut next, h)));
                }
                for u in Wrap::ALL {
                    for v in Wrap::ALL {
                        let mode = WrapMode { u, v, border };
                        for filter in Filter::ALL {
                            let tt = TableTexture::new(tex.clone(), filter, mode);
                            let want: Vec<[u32; 4]> =
                                pts.iter().map(|p| bits(tt.interpolate(p.x, p.y))).collect();
                            for level in crate::simd::tested_levels() {
                                let mut out = vec![Vec4::splat(9.0); pts.len()];
                                many_at(level, &tt, &pts, [1.0, 1.0], &mut out);
                                for (i, o) in out.iter().enumerate() {
                                    assert_eq!(
                                        bits(*o),
                                        want[i],
                                        "{w}x{h} {ch} ch {filter} {u}/{v} {level:?} at {:?}",
                                        pts[i]
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// `sample_many` equals `sample` (texture coordinates, scaled by the
    /// table size inside) and the public entry points handle short and
    /// empty slices.
    #[test]
    fn sample_many_equals_sample() {
        let mut next = rng(77);
        let tex = table(9, 4, 4, &mut next);
        for filter in Filter::ALL {
            let tt = TableTexture::new(tex.clone(), filter, WrapMode::uniform(Wrap::Repeat));
            let uv: Vec<DVec2> = (0..203)
                .map(|_| {
                    let r = |x: u64| (x >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0;
                    DVec2::new(r(next()), r(next()))
                })
                .collect();
            let mut out = vec![Vec4::ZERO; uv.len()];
            tt.sample_many(&uv, &mut out);
            for (p, o) in uv.iter().zip(&out) {
                assert_eq!(bits(*o), bits(tt.sample(*p)), "{filter} {p}");
            }
            let mut xy = vec![Vec4::ZERO; 3];
            tt.interpolate_many(&uv[..3], &mut xy);
            for (p, o) in uv.iter().zip(&xy) {
                assert_eq!(bits(*o), bits(tt.interpolate(p.x, p.y)));
            }
            tt.sample_many(&[], &mut []);
        }
    }

    #[test]
    #[should_panic(expected = "differ in length")]
    fn mismatched_lengths_panic() {
        let tt = TableTexture::new(
            Texture::from_grey(1, 1, vec![1.0]).unwrap(),
            Filter::Bilinear,
            WrapMode::default(),
        );
        tt.sample_many(&[DVec2::ZERO], &mut []);
    }

    /// The hand-written bilinear RGBA kernel (`simd::bilinear`).
    mod bilinear {
        use super::super::*;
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
        fn bilinear_kernel_equals_pointwise_bit_for_bit() {
            if !Level::Avx2.is_supported() {
                eprintln!("bilinear kernel test skipped: this CPU has no AVX2");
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
                            many_at(Level::Avx2, &tt, &q, scale, &mut out);
                            for (i, o) in out.iter().enumerate() {
                                assert_eq!(bits(*o), want[i], "{w}x{h} {u}/{v} at {}", q[i]);
                            }
                        }
                    }
                }
            }
        }
    }
}
