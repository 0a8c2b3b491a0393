//! Improved Perlin noise (2D, 3D) at arbitrary points in AVX2 intrinsics:
//! the values of `ImprovedPerlin2/3::sample_points` without a period, from
//! the AVX2 level up (the other lattice noises, periods and gradients run
//! the lane body of [`super::points`]).
//!
//! Eight points a vector. Per chunk: the eight points' coordinates times the
//! frequency, the split in f64 (`lattice::split64`'s operations: `floor`,
//! the f32 fraction, the cell by `vcvttpd2dq`, exact below `2^31` cells,
//! the round-up fix), per axis the quintic weights and the hashed
//! node coordinates `c M`, `c M + M`; then per corner (axis 0 fastest, as
//! the reference) `lowbias32(seed ^ ...)`, the gradient and its dot product
//! with the corner offset, the weight product and the running corner sum.
//!
//! The 3D dot product with one of the 12 cube-edge gradients (two
//! components `±1`, one `0`) is the sum of two signed offsets, `±t_u ±
//! t_v`, instead of three products: the reference's `((0 + g_x t_x) + g_y
//! t_y) + g_z t_z` adds the same two nonzero terms and a zero, so the two
//! agree except in the sign of a zero result, and a zero corner term leaves
//! the corner sum (which starts at `+0`) unchanged either way. In 2D the
//! same holds with the offsets times `1 / sqrt 2` (computed once per chunk)
//! for the diagonal gradients. Every other
//! operation is the reference's, in its order, without fused multiply-add;
//! the batch tests of [`super::points`] compare it with the reference bit
//! for bit at every level.
//!
//! A chunk with a coordinate beyond `2^31` cells or non-finite, and the last
//! `n mod 8` points, go through the one-point body ([`super::one_avx2`],
//! the same bits).

#![allow(clippy::needless_range_loop)] // axis loops index several per-axis arrays at once

use super::one_avx2::{self, lowbias8};
use crate::field::Point;
use crate::hash::AXIS_MUL;
use crate::kernel::{Kind, Lattice};
use std::arch::x86_64::*;

/// Whether [`improved`] serves `k`: improved Perlin in 2D or 3D without a
/// period (the caller checks the level).
#[inline]
pub(crate) fn applies<const D: usize>(k: &Lattice<D>) -> bool {
    (D == 2 || D == 3) && matches!(k.kind, Kind::Improved) && !k.period.is_periodic()
}

/// `out[i] = k.sample64(points[i])` for a `k` that [`applies`] (as many
/// points as outputs).
#[target_feature(enable = "avx2")]
pub(crate) fn improved<const D: usize, P: Point>(k: &Lattice<D>, points: &[P], out: &mut [f32]) {
    debug_assert!(applies(k) && points.len() == out.len());
    let mut chunks = points.chunks_exact(8);
    let mut outs = out.chunks_exact_mut(8);
    for (ps, os) in (&mut chunks).zip(&mut outs) {
        let ps: &[P; 8] = ps.try_into().expect("chunks of 8");
        let os: &mut [f32; 8] = os.try_into().expect("chunks of 8");
        if !chunk(k, ps, os) {
            fallback(k, ps, os);
        }
    }
    for (p, o) in chunks.remainder().iter().zip(outs.into_remainder()) {
        *o = one(k, *p);
    }
}

/// A chunk out of the fast split's range, point by point (out of line, so
/// that the chunk loop does not keep the points' coordinates for it).
#[target_feature(enable = "avx2")]
#[cold]
#[inline(never)]
fn fallback<const D: usize, P: Point>(k: &Lattice<D>, ps: &[P], os: &mut [f32]) {
    for (p, o) in ps.iter().zip(os.iter_mut()) {
        *o = one(k, *p);
    }
}

/// One point through the one-point body.
#[target_feature(enable = "avx2")]
#[inline]
fn one<const D: usize, P: Point>(k: &Lattice<D>, p: P) -> f32 {
    let z = if D > 2 { p.axis(2) } else { 0.0 };
    one_avx2::improved64(k, p.axis(0), p.axis(1), z)
}

/// Below this `|q|` (2^31) the floor converts to the i32 cell directly
/// (`vcvttpd2dq`); a chunk beyond it takes the one-point body.
const LIMIT: f64 = 2_147_483_648.0;

/// The eight points' coordinates on axis `a` times `freq` (the
/// reference's f64 product), points 0..4 and 4..8.
#[target_feature(enable = "avx2")]
#[inline]
fn scaled<P: Point>(ps: &[P; 8], a: usize, freq: f64) -> [__m256d; 2] {
    let f = _mm256_set1_pd(freq);
    [
        _mm256_mul_pd(
            _mm256_setr_pd(ps[0].axis(a), ps[1].axis(a), ps[2].axis(a), ps[3].axis(a)),
            f,
        ),
        _mm256_mul_pd(
            _mm256_setr_pd(ps[4].axis(a), ps[5].axis(a), ps[6].axis(a), ps[7].axis(a)),
            f,
        ),
    ]
}

/// All-ones lanes where `|q| <` [`LIMIT`] (false for NaN and infinities).
#[target_feature(enable = "avx2")]
#[inline]
fn fits(q: __m256d) -> __m256d {
    let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), q);
    _mm256_cmp_pd::<_CMP_LT_OQ>(abs, _mm256_set1_pd(LIMIT))
}

/// `lattice::split64` of eight scaled coordinates below [`LIMIT`]: the
/// wrapping i32 cell and the f32 fraction.
#[target_feature(enable = "avx2")]
#[inline]
fn split(q: [__m256d; 2]) -> (__m256i, __m256) {
    let (flo, fhi) = (_mm256_floor_pd(q[0]), _mm256_floor_pd(q[1]));
    let frac = _mm256_set_m128(
        _mm256_cvtpd_ps(_mm256_sub_pd(q[1], fhi)),
        _mm256_cvtpd_ps(_mm256_sub_pd(q[0], flo)),
    );
    let cell = _mm256_set_m128i(_mm256_cvttpd_epi32(fhi), _mm256_cvttpd_epi32(flo));
    // A fraction that rounded up to 1.0 is 0.0 in the next cell.
    let up = _mm256_cmp_ps::<_CMP_GE_OQ>(frac, _mm256_set1_ps(1.0));
    (
        _mm256_sub_epi32(cell, _mm256_castps_si256(up)),
        _mm256_andnot_ps(up, frac),
    )
}

/// Eight points into `os`; false (nothing written) when a coordinate is out
/// of the fast split's range.
#[target_feature(enable = "avx2")]
#[inline]
fn chunk<const D: usize, P: Point>(k: &Lattice<D>, ps: &[P; 8], os: &mut [f32; 8]) -> bool {
    let one = _mm256_set1_ps(1.0);
    let mut t = [[_mm256_setzero_ps(); 2]; 3];
    let mut w = [[_mm256_setzero_ps(); 2]; 3];
    let mut hx = [[_mm256_setzero_si256(); 2]; 3];
    let mut q = [[_mm256_setzero_pd(); 2]; 3];
    let mut ok = _mm256_castsi256_pd(_mm256_set1_epi32(-1));
    for a in 0..D {
        q[a] = scaled(ps, a, k.freq);
        ok = _mm256_and_pd(ok, _mm256_and_pd(fits(q[a][0]), fits(q[a][1])));
    }
    if _mm256_movemask_pd(ok) != 0xF {
        return false;
    }
    for a in 0..D {
        let (cell, frac) = split(q[a]);
        // `interp::quintic`: s = t^2 t (t (6 t - 15) + 10), weights 1 - s, s.
        let tt = _mm256_mul_ps(frac, frac);
        let poly = _mm256_add_ps(
            _mm256_mul_ps(
                frac,
                _mm256_sub_ps(
                    _mm256_mul_ps(frac, _mm256_set1_ps(6.0)),
                    _mm256_set1_ps(15.0),
                ),
            ),
            _mm256_set1_ps(10.0),
        );
        let s = _mm256_mul_ps(_mm256_mul_ps(tt, frac), poly);
        w[a] = [_mm256_sub_ps(one, s), s];
        t[a] = [frac, _mm256_sub_ps(frac, one)];
        let m = _mm256_set1_epi32(AXIS_MUL[a] as i32);
        let h0 = _mm256_mullo_epi32(cell, m);
        hx[a] = [h0, _mm256_add_epi32(h0, m)];
    }
    let seed = _mm256_set1_epi32(k.seed as i32);
    let mut v = _mm256_setzero_ps();
    if D == 2 {
        // The offsets times `1 / sqrt 2`, once per axis and offset.
        let r = _mm256_set1_ps(std::f32::consts::FRAC_1_SQRT_2);
        let rt = [
            [_mm256_mul_ps(r, t[0][0]), _mm256_mul_ps(r, t[0][1])],
            [_mm256_mul_ps(r, t[1][0]), _mm256_mul_ps(r, t[1][1])],
        ];
        let signs = _mm256_set1_epi32(i32::MIN);
        for c in 0..4 {
            let (x, y) = (c & 1, c >> 1);
            let h = lowbias8(_mm256_xor_si256(_mm256_xor_si256(seed, hx[0][x]), hx[1][y]));
            // `kernel::gradient::improved_gradient2` by `i = h >> 29`: bit
            // 2 diagonal `(s0, s1) / sqrt 2`, else bit 1 clear `(s0, 0)`,
            // set `(0, s0)`, with `s_b` the sign by bit b. The reference's
            // `(0 + g_x t_x) + g_y t_y` is then `s0 (r t_x) + s1 (r t_y)`
            // (`(s r) t = s (r t)` exactly), `s0 t_x` or `s0 t_y` plus a
            // zero: the same bits but for the sign of a zero (see the
            // module docs). `blendv` reads the sign bit: bit 2 or 1
            // shifted there.
            let i = _mm256_srli_epi32::<29>(h);
            let diag = _mm256_castsi256_ps(_mm256_slli_epi32::<29>(i));
            let ax1 = _mm256_castsi256_ps(_mm256_slli_epi32::<30>(i));
            let a = _mm256_blendv_ps(_mm256_blendv_ps(t[0][x], t[1][y], ax1), rt[0][x], diag);
            let b = _mm256_blendv_ps(_mm256_setzero_ps(), rt[1][y], diag);
            let s0 = _mm256_castsi256_ps(_mm256_slli_epi32::<31>(i));
            let s1 = _mm256_castsi256_ps(_mm256_and_si256(_mm256_slli_epi32::<30>(i), signs));
            let kn = _mm256_add_ps(_mm256_xor_ps(a, s0), _mm256_xor_ps(b, s1));
            let wc = _mm256_mul_ps(w[0][x], w[1][y]);
            v = _mm256_add_ps(v, _mm256_mul_ps(wc, kn));
        }
    } else {
        let eight = _mm256_set1_epi32(8);
        let four = _mm256_set1_epi32(4);
        let signs = _mm256_set1_epi32(i32::MIN);
        // The x-y shares of the four corners of a z layer, computed once:
        // `seed ^ x M_x ^ y M_y` and `w_x w_y` (the reference's product
        // order, then times `w_z`).
        let xy = |c: usize| (c & 1, c >> 1);
        let hxy: [__m256i; 4] = std::array::from_fn(|c| {
            let (x, y) = xy(c);
            _mm256_xor_si256(_mm256_xor_si256(seed, hx[0][x]), hx[1][y])
        });
        let wxy: [__m256; 4] = std::array::from_fn(|c| {
            let (x, y) = xy(c);
            _mm256_mul_ps(w[0][x], w[1][y])
        });
        for z in 0..2 {
            for c in 0..4 {
                let (x, y) = xy(c);
                let h = lowbias8(_mm256_xor_si256(hxy[c], hx[2][z]));
                // `i = ((h >> 8) * 12) >> 24`; the gradient's nonzero
                // components: x (below 8) or y, then y (below 4) or z,
                // signed by bits 0 and 1 of `i`.
                let i = _mm256_srli_epi32::<24>(_mm256_mullo_epi32(
                    _mm256_srli_epi32::<8>(h),
                    _mm256_set1_epi32(12),
                ));
                let lt8 = _mm256_castsi256_ps(_mm256_cmpgt_epi32(eight, i));
                let lt4 = _mm256_castsi256_ps(_mm256_cmpgt_epi32(four, i));
                let u = _mm256_blendv_ps(t[1][y], t[0][x], lt8);
                let vv = _mm256_blendv_ps(t[2][z], t[1][y], lt4);
                let su = _mm256_castsi256_ps(_mm256_slli_epi32::<31>(i));
                let sv = _mm256_castsi256_ps(_mm256_and_si256(_mm256_slli_epi32::<30>(i), signs));
                let kn = _mm256_add_ps(_mm256_xor_ps(u, su), _mm256_xor_ps(vv, sv));
                let wc = _mm256_mul_ps(wxy[c], w[2][z]);
                v = _mm256_add_ps(v, _mm256_mul_ps(wc, kn));
            }
        }
    }
    let v = _mm256_mul_ps(v, _mm256_set1_ps(k.norm));
    // SAFETY: `os` holds 8 floats.
    unsafe { _mm256_storeu_ps(os.as_mut_ptr(), v) };
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::PointOf;
    use crate::noise::improved::{ImprovedParams, ImprovedPerlin};
    use crate::seed::Seed;
    use crate::simd::{detected, Level};

    /// Whole chunks of every kind: fractional, on lattice nodes and lines
    /// (zero offsets, where the two-term dot product differs from the
    /// reference in the sign of a zero), signed zeros, beyond 2^31 cells.
    fn check<const D: usize>(seed: u64, freq: f64)
    where
        crate::field::Dim<D>: crate::field::Dims,
    {
        let k = *ImprovedPerlin::<D>::new(ImprovedParams {
            seed: Seed(seed),
            frequency: freq,
            ..Default::default()
        })
        .unwrap()
        .kernel();
        let mut s = 0x9e37_79b9_7f4a_7c15u64 ^ seed;
        let mut r = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let pts: Vec<PointOf<D>> = (0..4099)
            .map(|j| {
                PointOf::<D>::from_fn(|_| match (j / 8) % 5 {
                    0 => (r() - 0.5) * 2000.0,
                    1 => ((r() - 0.5) * 64.0).round() / freq,
                    2 => {
                        if r() < 0.5 {
                            -0.0
                        } else {
                            ((r() - 0.5) * 8.0).round() / freq
                        }
                    }
                    3 => (r() - 0.5) * 8e11,
                    _ => -1e-300 * r(),
                })
            })
            .collect();
        let mut out = vec![f32::NAN; pts.len()];
        // SAFETY: the caller checked AVX2.
        unsafe { improved(&k, &pts, &mut out) };
        for (p, o) in pts.iter().zip(&out) {
            let want = k.sample64(std::array::from_fn(|a| p.axis(a)));
            assert_eq!(o.to_bits(), want.to_bits(), "{D}D seed {seed} at {p:?}");
        }
    }

    #[test]
    fn equals_the_reference_bit_for_bit() {
        if detected() < Level::Avx2 {
            eprintln!("points_avx2: CPU lacks AVX2, not compared");
            return;
        }
        for seed in [0, 1, 42, u64::MAX] {
            for freq in [1.0, 0.01, 0.37] {
                check::<2>(seed, freq);
                check::<3>(seed, freq);
            }
        }
    }
}
