//! The simplex-lattice line kernels written out in AVX2 intrinsics
//! (simplex, OpenSimplex2, OpenSimplex2S without a period), used from the
//! AVX2 level up by [`super::simplex_rows`].
//!
//! The compiler-vectorised lane body (`SimplexKernel::eval_lanes` over 16
//! lanes) leaves most of its work scalar: LLVM does not emit gathers for
//! the gradient rows under a plain `avx2` target, so every candidate node
//! went through scalar hashing, indexing and `vinsertps` lane by lane
//! (callgrind: 96 instructions per sample for 2D simplex, 511 for 3D
//! OpenSimplex2S, harness loop excluded). Here each step is 8-lane:
//! - the split: the line's points, the skew and the floor in f64, four
//!   lanes a vector, with the axes that do not move along the line scaled
//!   once per line (`LineD::point`'s own operations, so the same bits);
//! - the rank of each axis: one compare per axis pair, serving both axes
//!   (`f_b >= f_a` for `b < a` is `!(f_a > f_b)`, fractions are never NaN);
//! - a candidate's offsets: a permute of its offset table by rank
//!   (`Cand::off_f`); its node hash: the cell's share `b * M` once per
//!   chunk plus the offset's share `o * M` permuted from `Cand::off_mul`
//!   (the same wrapping product), [`lowbias32`]'s five steps, and the
//!   gradient row `((h >> 8) * n) >> 24`;
//! - the gradient: an in-register permute of the table's columns for
//!   `n <= 8` (2D simplex), two permutes and a blend for `n <= 16` (3D
//!   simplex), a gather for the larger OpenSimplex2 tables;
//! - OpenSimplex2 and 2S skip a candidate out of range in all 8 lanes
//!   (exactly: see [`eval8`]); neighbouring samples of a row mostly share
//!   their candidates, so most of the 6 / 16 / 30 are skipped.
//!
//! Every lane performs the reference's IEEE operations in its order and
//! without FMA, so the bits are the reference's (tested below against the
//! one-lane body, and by the line tests at every level).
//!
//! [`lowbias32`]: crate::hash::lowbias32
#![allow(clippy::needless_range_loop)] // lane and axis loops index several arrays at once

use super::Level;
use crate::field::LineD;
use crate::hash::AXIS_MUL;
use crate::kernel::simplex::{skew, unskew, SimplexKernel};
use crate::lattice::{FAST_SPLIT, MAGIC};
use std::arch::x86_64::*;

/// Whether the AVX2 body serves `k` at `level`: AVX2 present and asked
/// for, and no period (the periodic hash reduces 64-bit node sums).
#[inline]
pub(crate) fn applies<const D: usize>(level: Level, k: &SimplexKernel<D>) -> bool {
    level.min(super::detected()) >= Level::Avx2 && !k.period.is_periodic()
}

/// How the gradient of a hashed row is fetched (the `PICK` parameter of
/// the body): one permute of each column for `n <= 8` gradients, two
/// permutes and a blend for `n <= 16`, else a gather from the rows.
const PERM1: u8 = 0;
/// See [`PERM1`].
const PERM2: u8 = 1;
/// See [`PERM1`].
const GATHER: u8 = 2;

/// The per-kernel constants of the body, in registers.
#[derive(Clone, Copy)]
struct Consts<const D: usize> {
    pick: u8,
    /// Gradient columns of rows 0..8 and 8..16 (`PERM1`, `PERM2`).
    lo: [__m256; D],
    hi: [__m256; D],
    /// Whether a candidate out of range in all 8 lanes is skipped.
    skip: bool,
    seed: __m256i,
    n: __m256i,
    r2: __m256,
    g_un: __m256,
    norm: __m256,
}

#[target_feature(enable = "avx2")]
fn consts<const D: usize>(k: &SimplexKernel<D>) -> Consts<D> {
    let rows = &k.grads.rows;
    let col = |a: usize, from: usize| {
        let c: [f32; 8] = std::array::from_fn(|i| rows[from + i][a]);
        // SAFETY: `c` holds 8 floats.
        unsafe { _mm256_loadu_ps(c.as_ptr()) }
    };
    Consts {
        pick: match k.grads.n {
            0..=8 => PERM1,
            9..=16 => PERM2,
            _ => GATHER,
        },
        lo: std::array::from_fn(|a| col(a, 0)),
        hi: std::array::from_fn(|a| col(a, 8)),
        // The simplex's own vertices are nearly always in range.
        skip: k.cands.len() > D + 1,
        seed: _mm256_set1_epi32(k.seed as i32),
        n: _mm256_set1_epi32(k.grads.n as i32),
        r2: _mm256_set1_ps(k.r2),
        g_un: _mm256_set1_ps(unskew(D)),
        norm: _mm256_set1_ps(k.norm),
    }
}

/// `eval_lanes::<8, GRAD>` (non-periodic) of skewed fractions `f` and
/// cells `cl`: the value and, if `GRAD`, the lattice-unit gradient, both
/// times `norm`. `PICK` must be `c.pick`.
///
/// A candidate whose falloff is 0 in all 8 lanes may be skipped: its terms
/// are then `±0`, and adding `±0` to an accumulator that started at `+0`
/// changes nothing (round-to-nearest never yields `-0` from `+0 + x`, so
/// the accumulators are never `-0`, and `x + ±0 = x` for every other `x`).
#[target_feature(enable = "avx2")]
#[inline]
fn eval8<const D: usize, const GRAD: bool, const PICK: u8>(
    k: &SimplexKernel<D>,
    c: &Consts<D>,
    f: &[__m256; D],
    cl: &[__m256i; D],
) -> (__m256, [__m256; D]) {
    // Rank of each axis in the fraction's descending order (ties: lower
    // axis first). For `b < a`, `f_b >= f_a` puts `b` first (mask -1),
    // else `a`; `rank[b]` starts at the count of axes above `b`.
    let mut rank: [__m256i; D] = std::array::from_fn(|b| _mm256_set1_epi32((D - 1 - b) as i32));
    for a in 0..D {
        for b in 0..a {
            let m = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_GE_OQ>(f[b], f[a]));
            rank[a] = _mm256_sub_epi32(rank[a], m);
            rank[b] = _mm256_add_epi32(rank[b], m);
        }
    }
    let mut sumf = f[0];
    for a in 1..D {
        sumf = _mm256_add_ps(sumf, f[a]);
    }
    // The cell's share of each node hash, `b * M` (wrapping).
    let cm: [__m256i; D] =
        std::array::from_fn(|a| _mm256_mullo_epi32(cl[a], _mm256_set1_epi32(AXIS_MUL[a] as i32)));
    let zero = _mm256_setzero_ps();
    let mut v = zero;
    let mut gr = [zero; D];
    for cand in k.cands {
        let t = _mm256_mul_ps(_mm256_sub_ps(sumf, _mm256_set1_ps(cand.sum)), c.g_un);
        // SAFETY: `off_f` and each row of `off_mul` hold 8 entries.
        let off_f = unsafe { _mm256_loadu_ps(cand.off_f.as_ptr()) };
        let mut d = [zero; D];
        for a in 0..D {
            let o = _mm256_permutevar8x32_ps(off_f, rank[a]);
            d[a] = _mm256_sub_ps(_mm256_sub_ps(f[a], o), t);
        }
        let mut dd = _mm256_mul_ps(d[0], d[0]);
        for a in 1..D {
            dd = _mm256_add_ps(dd, _mm256_mul_ps(d[a], d[a]));
        }
        let w = _mm256_max_ps(_mm256_sub_ps(c.r2, dd), zero);
        if c.skip && _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(w, zero)) == 0 {
            continue;
        }
        // The node hash `lowbias32(seed ^ xor_a (b_a + o_a) * M_a)`.
        let mut hs = c.seed;
        for a in 0..D {
            // SAFETY: as above.
            let om = unsafe { _mm256_loadu_si256(cand.off_mul[a].as_ptr().cast::<__m256i>()) };
            let part = _mm256_add_epi32(cm[a], _mm256_permutevar8x32_epi32(om, rank[a]));
            hs = _mm256_xor_si256(hs, part);
        }
        hs = _mm256_xor_si256(hs, _mm256_srli_epi32::<16>(hs));
        hs = _mm256_mullo_epi32(hs, _mm256_set1_epi32(0x7FEB_352D));
        hs = _mm256_xor_si256(hs, _mm256_srli_epi32::<15>(hs));
        hs = _mm256_mullo_epi32(hs, _mm256_set1_epi32(0x846C_A68B_u32 as i32));
        hs = _mm256_xor_si256(hs, _mm256_srli_epi32::<16>(hs));
        // The gradient row `((h >> 8) * n) >> 24`.
        let idx = _mm256_srli_epi32::<24>(_mm256_mullo_epi32(_mm256_srli_epi32::<8>(hs), c.n));
        let g: [__m256; D] = match PICK {
            PERM1 => std::array::from_fn(|a| _mm256_permutevar8x32_ps(c.lo[a], idx)),
            PERM2 => {
                let sel = _mm256_castsi256_ps(_mm256_slli_epi32::<28>(idx));
                std::array::from_fn(|a| {
                    _mm256_blendv_ps(
                        _mm256_permutevar8x32_ps(c.lo[a], idx),
                        _mm256_permutevar8x32_ps(c.hi[a], idx),
                        sel,
                    )
                })
            }
            _ => {
                let at = _mm256_slli_epi32::<2>(idx);
                let base = k.grads.rows.as_ptr().cast::<f32>();
                // SAFETY: `idx < n <= 256`, so row `idx`, float `a < 4`
                // lies within the 256-row table.
                std::array::from_fn(|a| unsafe { _mm256_i32gather_ps::<4>(base.add(a), at) })
            }
        };
        let mut gd = _mm256_mul_ps(g[0], d[0]);
        for a in 1..D {
            gd = _mm256_add_ps(gd, _mm256_mul_ps(g[a], d[a]));
        }
        let w2 = _mm256_mul_ps(w, w);
        let w4 = _mm256_mul_ps(w2, w2);
        v = _mm256_add_ps(v, _mm256_mul_ps(w4, gd));
        if GRAD {
            let kk = _mm256_mul_ps(
                _mm256_mul_ps(_mm256_set1_ps(-8.0), _mm256_mul_ps(w2, w)),
                gd,
            );
            for a in 0..D {
                let term = _mm256_add_ps(_mm256_mul_ps(w4, g[a]), _mm256_mul_ps(kk, d[a]));
                gr[a] = _mm256_add_ps(gr[a], term);
            }
        }
    }
    let v = _mm256_mul_ps(v, c.norm);
    if GRAD {
        for a in 0..D {
            gr[a] = _mm256_mul_ps(gr[a], c.norm);
        }
    }
    (v, gr)
}

/// The row constants of the split: per axis the scaled coordinate if the
/// axis does not move along the line, else the line's terms.
#[derive(Clone, Copy)]
struct Row<const D: usize> {
    moving: [bool; D],
    q: [__m256d; D],
    origin: [__m256d; D],
    step: [__m256d; D],
    pre: __m256d,
    scale: __m256d,
    offset: [__m256d; D],
    freq: __m256d,
}

#[target_feature(enable = "avx2")]
fn row<const D: usize>(k: &SimplexKernel<D>, line: &LineD<D>) -> Row<D> {
    let moving = line.step.map(|s| s != 0.0);
    // A fixed axis: `LineD::point`'s terms and the split's scale, once.
    let q = std::array::from_fn(|a| {
        _mm256_set1_pd(((line.origin[a] * line.pre) * line.scale + line.offset[a]) * k.freq)
    });
    Row {
        moving,
        q,
        origin: line.origin.map(|x| _mm256_set1_pd(x)),
        step: line.step.map(|x| _mm256_set1_pd(x)),
        pre: _mm256_set1_pd(line.pre),
        scale: _mm256_set1_pd(line.scale),
        offset: line.offset.map(|x| _mm256_set1_pd(x)),
        freq: _mm256_set1_pd(k.freq),
    }
}

/// [`split_lane`](crate::kernel::simplex::split_lane) of 4 skewed
/// coordinates: the cell's low 32 bits (in the low dwords, before the
/// fraction's round-up fix), the fraction in f32, and which are `< 2^51`
/// in magnitude (a 4-bit mask).
#[target_feature(enable = "avx2")]
#[inline]
fn split4(x: __m256d) -> (__m128i, __m128, i32) {
    let f = _mm256_floor_pd(x);
    let fr = _mm256_cvtpd_ps(_mm256_sub_pd(x, f));
    let bits = _mm256_castpd_si256(_mm256_add_pd(f, _mm256_set1_pd(MAGIC)));
    let low = _mm256_permutevar8x32_epi32(bits, _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7));
    let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
    let ok = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(abs, _mm256_set1_pd(FAST_SPLIT)));
    (_mm256_castsi256_si128(low), fr, ok)
}

/// The split of samples `base .. base + m` (`m <= 8`) of the line, as
/// `simplex_rows::split_chunk` splits them (lanes from `m` on: whatever the
/// line gives there, or 0), and which lanes are valid samples (bit `l`).
#[target_feature(enable = "avx2")]
#[inline]
fn split8<const D: usize>(
    k: &SimplexKernel<D>,
    r: &Row<D>,
    line: &LineD<D>,
    base: usize,
    m: usize,
) -> ([__m256; D], [__m256i; D], u32) {
    let t0 = _mm256_add_pd(
        _mm256_set1_pd(base as f64),
        _mm256_setr_pd(0.0, 1.0, 2.0, 3.0),
    );
    let t = [t0, _mm256_add_pd(t0, _mm256_set1_pd(4.0))];
    let mut q = [[_mm256_setzero_pd(); D]; 2];
    for h in 0..2 {
        for a in 0..D {
            q[h][a] = if r.moving[a] {
                let b = _mm256_add_pd(r.origin[a], _mm256_mul_pd(t[h], r.step[a]));
                let p = _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(b, r.pre), r.scale), r.offset[a]);
                _mm256_mul_pd(p, r.freq)
            } else {
                r.q[a]
            };
        }
    }
    let want = (1u32 << m) - 1;
    let mut good = want;
    let mut f = [_mm256_setzero_ps(); D];
    let mut cl = [_mm256_setzero_si256(); D];
    let sk = _mm256_set1_pd(skew(D));
    let mut parts = [[(_mm_setzero_si128(), _mm_setzero_ps()); 2]; D];
    for h in 0..2 {
        let mut sum = q[h][0];
        for a in 1..D {
            sum = _mm256_add_pd(sum, q[h][a]);
        }
        let s = _mm256_mul_pd(sum, sk);
        for a in 0..D {
            let (c, fr, ok) = split4(_mm256_add_pd(q[h][a], s));
            parts[a][h] = (c, fr);
            good &= (ok as u32) << (4 * h) | !(0xf << (4 * h));
        }
    }
    if good == want {
        for a in 0..D {
            let fr = _mm256_set_m128(parts[a][1].1, parts[a][0].1);
            let c = _mm256_set_m128i(parts[a][1].0, parts[a][0].0);
            // The fraction can round up to 1: next cell, fraction 0.
            let up = _mm256_cmp_ps::<_CMP_GE_OQ>(fr, _mm256_set1_ps(1.0));
            f[a] = _mm256_andnot_ps(up, fr);
            cl[a] = _mm256_sub_epi32(c, _mm256_castps_si256(up));
        }
        return (f, cl, want);
    }
    // Some sample is beyond 2^51 lattice units or not finite: the
    // reference's own split, sample by sample.
    let mut fa = [[0.0f32; 8]; D];
    let mut ca = [[0i32; 8]; D];
    let mut valid = 0;
    for l in 0..m {
        let p = line.point(base + l);
        if let Some((c, fr)) = SimplexKernel::<D>::split(p.map(|x| x * k.freq)) {
            for a in 0..D {
                ca[a][l] = c[a];
                fa[a][l] = fr[a];
            }
            valid |= 1 << l;
        }
    }
    for a in 0..D {
        // SAFETY: each row holds 8 lanes.
        unsafe {
            f[a] = _mm256_loadu_ps(fa[a].as_ptr());
            cl[a] = _mm256_loadu_si256(ca[a].as_ptr().cast::<__m256i>());
        }
    }
    (f, cl, valid)
}

/// `out[i] = k.sample64(line.point(i))` (`k` not periodic).
#[target_feature(enable = "avx2")]
pub(crate) fn line<const D: usize>(k: &SimplexKernel<D>, line: &LineD<D>, out: &mut [f32]) {
    let c = consts(k);
    match c.pick {
        PERM1 => values::<D, PERM1>(k, &c, line, out),
        PERM2 => values::<D, PERM2>(k, &c, line, out),
        _ => values::<D, GATHER>(k, &c, line, out),
    }
}

#[target_feature(enable = "avx2")]
fn values<const D: usize, const PICK: u8>(
    k: &SimplexKernel<D>,
    c: &Consts<D>,
    line: &LineD<D>,
    out: &mut [f32],
) {
    let r = row(k, line);
    for (ci, o) in out.chunks_mut(8).enumerate() {
        let (f, cl, valid) = split8(k, &r, line, ci * 8, o.len());
        let (v, _) = eval8::<D, false, PICK>(k, c, &f, &cl);
        if o.len() == 8 && valid == 0xff {
            // SAFETY: `o` holds 8 floats.
            unsafe { _mm256_storeu_ps(o.as_mut_ptr(), v) };
        } else {
            let mut va = [0.0f32; 8];
            // SAFETY: `va` holds 8 floats.
            unsafe { _mm256_storeu_ps(va.as_mut_ptr(), v) };
            for (l, x) in o.iter_mut().enumerate() {
                *x = if valid >> l & 1 != 0 { va[l] } else { 0.0 };
            }
        }
    }
}

/// `emit(i, value, gradient)` of `k.grad64(line.point(i))` for `i < n`
/// (`k` not periodic).
#[target_feature(enable = "avx2")]
pub(crate) fn line_grad<const D: usize, E: FnMut(usize, f32, [f32; D])>(
    k: &SimplexKernel<D>,
    line: &LineD<D>,
    n: usize,
    emit: &mut E,
) {
    let c = consts(k);
    match c.pick {
        PERM1 => grads::<D, E, PERM1>(k, &c, line, n, emit),
        PERM2 => grads::<D, E, PERM2>(k, &c, line, n, emit),
        _ => grads::<D, E, GATHER>(k, &c, line, n, emit),
    }
}

#[target_feature(enable = "avx2")]
fn grads<const D: usize, E: FnMut(usize, f32, [f32; D]), const PICK: u8>(
    k: &SimplexKernel<D>,
    c: &Consts<D>,
    line: &LineD<D>,
    n: usize,
    emit: &mut E,
) {
    let r = row(k, line);
    let freq = _mm256_set1_ps(k.freq32);
    let mut base = 0;
    while base < n {
        let m = 8.min(n - base);
        let (f, cl, valid) = split8(k, &r, line, base, m);
        let (v, g) = eval8::<D, true, PICK>(k, c, &f, &cl);
        let mut va = [0.0f32; 8];
        let mut ga = [[0.0f32; 8]; D];
        // SAFETY: `va` and each row of `ga` hold 8 floats.
        unsafe {
            _mm256_storeu_ps(va.as_mut_ptr(), v);
            for a in 0..D {
                _mm256_storeu_ps(ga[a].as_mut_ptr(), _mm256_mul_ps(g[a], freq));
            }
        }
        for l in 0..m {
            if valid >> l & 1 != 0 {
                emit(base + l, va[l], std::array::from_fn(|a| ga[a][l]));
            } else {
                emit(base + l, 0.0, [0.0; D]);
            }
        }
        base += m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::simplex::LANES;
    use crate::noise::{OpenSimplex2, OpenSimplex2S, Simplex, SimplexParams};

    /// The 8-lane body against the one-lane reference body on cells and
    /// fractions the row split never makes together (cells next to the
    /// i32 wrap, fractions at 0 and just below 1, exact ties, -0.0), so
    /// hashing, ranking and tie rules are compared lane by lane.
    fn body_matches<const D: usize>(k: &SimplexKernel<D>) {
        if !applies(Level::Avx2, k) {
            eprintln!("simplex_avx2: CPU lacks AVX2, {D}D body not compared");
            return;
        }
        let fr = [0.0f32, -0.0, 0.5, 0.5, 0.999_999_94, 0.25, 1e-7, 0.75];
        let cells = [0i32, -1, 1, i32::MAX, i32::MIN, 12345, -777, 1 << 30];
        let mut state = 0x9E37_79B9u32;
        let mut next = || {
            state = state.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
            crate::hash::lowbias32(state)
        };
        for round in 0..400 {
            let mut cell = [[0i32; LANES]; D];
            let mut frac = [[0.0f32; LANES]; D];
            for a in 0..D {
                for l in 0..LANES {
                    let r = next();
                    cell[a][l] = if round % 2 == 0 {
                        cells[(r % 8) as usize].wrapping_add((r >> 8) as i32 % 3)
                    } else {
                        r as i32
                    };
                    frac[a][l] = if round % 4 == 3 {
                        // Neighbouring samples: candidates are skipped.
                        (((a as u32 * 7 + round) % 13) as f32 + l as f32 * 0.01) / 13.5
                    } else if r & 0x100 != 0 {
                        fr[((r >> 9) % 8) as usize]
                    } else {
                        (next() >> 8) as f32 / 16_777_216.0
                    };
                }
            }
            // SAFETY: `applies` checked AVX2.
            let c = unsafe { consts(k) };
            for grad_too in [false, true] {
                let mut val = [f32::NAN; LANES];
                let mut grad = [[f32::NAN; LANES]; D];
                for h in [0, 8] {
                    // SAFETY: `applies` checked AVX2; lanes `h .. h + 8`
                    // lie within each 16-lane row.
                    unsafe {
                        let f = std::array::from_fn(|a| _mm256_loadu_ps(frac[a][h..].as_ptr()));
                        let cl = std::array::from_fn(|a| {
                            _mm256_loadu_si256(cell[a][h..].as_ptr().cast::<__m256i>())
                        });
                        let (v, g) = match (grad_too, c.pick) {
                            (true, PERM1) => eval8::<D, true, PERM1>(k, &c, &f, &cl),
                            (true, PERM2) => eval8::<D, true, PERM2>(k, &c, &f, &cl),
                            (true, _) => eval8::<D, true, GATHER>(k, &c, &f, &cl),
                            (false, PERM1) => eval8::<D, false, PERM1>(k, &c, &f, &cl),
                            (false, PERM2) => eval8::<D, false, PERM2>(k, &c, &f, &cl),
                            (false, _) => eval8::<D, false, GATHER>(k, &c, &f, &cl),
                        };
                        _mm256_storeu_ps(val[h..].as_mut_ptr(), v);
                        for a in 0..D {
                            _mm256_storeu_ps(grad[a][h..].as_mut_ptr(), g[a]);
                        }
                    }
                }
                for l in 0..LANES {
                    let mut v1 = [0.0f32; 1];
                    let mut g1 = [[0.0f32; 1]; D];
                    let c1 = std::array::from_fn(|a| [cell[a][l]]);
                    let f1 = std::array::from_fn(|a| [frac[a][l]]);
                    k.eval_lanes::<1, true>(&c1, &f1, &mut v1, &mut g1);
                    let what = format!("{D}D n={} lane {l}: cell {c1:?} frac {f1:?}", k.grads.n);
                    assert_eq!(val[l].to_bits(), v1[0].to_bits(), "value, {what}");
                    if grad_too {
                        for a in 0..D {
                            assert_eq!(
                                grad[a][l].to_bits(),
                                g1[a][0].to_bits(),
                                "grad {a}, {what}"
                            );
                        }
                    }
                }
            }
        }
    }

    fn p<const D: usize>(seed: u64) -> SimplexParams<D> {
        SimplexParams {
            seed: crate::seed::Seed::new(seed),
            ..Default::default()
        }
    }

    #[test]
    fn body_equals_reference_every_variant() {
        for seed in [0, 1, 0xDEAD_BEEF] {
            body_matches(Simplex::<2>::new(p(seed)).unwrap().kernel());
            body_matches(Simplex::<3>::new(p(seed)).unwrap().kernel());
            body_matches(Simplex::<4>::new(p(seed)).unwrap().kernel());
            body_matches(OpenSimplex2::<2>::new(p(seed)).unwrap().kernel());
            body_matches(OpenSimplex2::<3>::new(p(seed)).unwrap().kernel());
            body_matches(OpenSimplex2::<4>::new(p(seed)).unwrap().kernel());
            body_matches(OpenSimplex2S::<2>::new(p(seed)).unwrap().kernel());
            body_matches(OpenSimplex2S::<3>::new(p(seed)).unwrap().kernel());
            body_matches(OpenSimplex2S::<4>::new(p(seed)).unwrap().kernel());
        }
    }

    /// Every gradient-fetch path is exercised by the variants above.
    #[test]
    fn every_pick_path_is_used() {
        let n = |k: &SimplexKernel<2>| k.grads.n;
        assert!(n(Simplex::<2>::new(p(1)).unwrap().kernel()) <= 8);
        let n3 = Simplex::<3>::new(p(1)).unwrap().kernel().grads.n;
        assert!((9..=16).contains(&n3));
        assert!(n(OpenSimplex2S::<2>::new(p(1)).unwrap().kernel()) > 16);
    }
}
