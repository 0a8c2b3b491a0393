//! One point of improved Perlin noise (2D, 3D) in AVX2 intrinsics: the
//! one-point value entries `sample` / `sample64` of `ImprovedPerlin2/3`
//! from the AVX2 level up (a renderer or a game calls a field one point at
//! a time).
//!
//! The `2^D` lattice corners of the point are the lanes of one vector
//! (four of an SSE register in 2D, eight of an AVX register in 3D): each
//! corner's hash `lowbias32(seed ^ x M_x ^ y M_y [^ z M_z])`, its gradient
//! (selects on the index bits, no table), the dot product with the corner's
//! offset and the product of the axis weights are one instruction for all
//! corners. The compiler-vectorised lane body this replaces
//! (`points::corner_value_imp`, still the SSE4.1 path) gathered each
//! corner's offsets and weights lane by lane: 588 instructions a 3D point
//! against 155 here, 346 against 121 in 2D (callgrind, `kcount
//! one-improved3d`, the call and the split included; see docs/bench.md).
//! The split is done here too, so `floor` is the `roundpd` instruction
//! instead of the baseline target's libm call.
//!
//! Every lane performs the reference's IEEE operations in its order
//! (`kernel::gradient::gradient_core` via `Lattice::sample64` /
//! `sample32`): the dot product `((0 + g_x t_x) + g_y t_y) + g_z t_z`, the
//! weight product `(w_x w_y) w_z`, and the corner sum `0 + c_0 + ... + c_7`
//! in corner order, sequentially, then times `norm`. No fused multiply-add.
//! The tests compare it with the reference bit for bit.

use crate::hash::AXIS_MUL;
use crate::kernel::Lattice;
use crate::lattice::{split32, split64, FAST_SPLIT, MAGIC};
use std::arch::x86_64::*;

/// `k.sample64(p)` for an improved Perlin noise `k` with `D = 2` or `3`,
/// at `p = (x, y)` or `(x, y, z)` (`z` is ignored in 2D).
///
/// The coordinates come as scalars (in registers): a point that the caller
/// has just written to the stack and this function read back as one vector
/// load would miss store-to-load forwarding, which stalled each call until
/// the stores had retired (41 ns a 3D point instead of 20.6).
#[target_feature(enable = "avx2")]
pub(crate) fn improved64<const D: usize>(k: &Lattice<D>, x: f64, y: f64, z: f64) -> f32 {
    let p = [x, y, z];
    // `q = p * frequency` on lanes 0..D (the rest 0), split in f64 as
    // `lattice::split64` does when every |q| is below 2^51 (so finite).
    let pv = _mm256_setr_pd(x, y, if D == 3 { z } else { 0.0 }, 0.0);
    let q = _mm256_mul_pd(pv, _mm256_set1_pd(k.freq));
    let mag = _mm256_andnot_pd(_mm256_set1_pd(-0.0), q);
    let fits = _mm256_cmp_pd::<_CMP_LT_OQ>(mag, _mm256_set1_pd(FAST_SPLIT));
    let (cell, frac) = if _mm256_movemask_pd(fits) == 0xF {
        let f = _mm256_floor_pd(q);
        // `(q - floor q) as f32`; `floor q as i64 as i32` from the low
        // mantissa bits of `floor q + MAGIC`; a fraction that rounded up to
        // 1.0 is 0.0 in the next cell.
        let frac = _mm256_cvtpd_ps(_mm256_sub_pd(q, f));
        let bits = _mm256_castpd_si256(_mm256_add_pd(f, _mm256_set1_pd(MAGIC)));
        let low = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
        let cell = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(bits, low));
        let up = _mm_cmp_ps::<_CMP_GE_OQ>(frac, _mm_set1_ps(1.0));
        (
            _mm_sub_epi32(cell, _mm_castps_si128(up)),
            _mm_andnot_ps(up, frac),
        )
    } else {
        // Non-finite (the reference returns 0) or beyond 2^51 cells.
        let mut cell = [0i32; 4];
        let mut frac = [0.0f32; 4];
        for a in 0..D {
            let q = p[a] * k.freq;
            if !q.is_finite() {
                return 0.0;
            }
            (cell[a], frac[a]) = split64(q);
        }
        // SAFETY: both arrays hold 4 lanes.
        unsafe {
            (
                _mm_loadu_si128(cell.as_ptr().cast()),
                _mm_loadu_ps(frac.as_ptr()),
            )
        }
    };
    corners(k, cell, frac)
}

/// `k.sample32(p)` (the f32 entry) for an improved Perlin noise `k` with
/// `D = 2` or `3`, at `(x, y)` or `(x, y, z)` (as [`improved64`]).
#[target_feature(enable = "avx2")]
pub(crate) fn improved32<const D: usize>(k: &Lattice<D>, x: f32, y: f32, z: f32) -> f32 {
    let p = [x, y, z];
    // As `improved64`, in f32 (`lattice::split32`) when every |q| is below
    // 2^31, so that the cell converts exactly.
    let pv = _mm_setr_ps(x, y, if D == 3 { z } else { 0.0 }, 0.0);
    let q = _mm_mul_ps(pv, _mm_set1_ps(k.freq32));
    let mag = _mm_andnot_ps(_mm_set1_ps(-0.0), q);
    let fits = _mm_cmp_ps::<_CMP_LT_OQ>(mag, _mm_set1_ps(2147483648.0));
    let (cell, frac) = if _mm_movemask_ps(fits) == 0xF {
        let f = _mm_floor_ps(q);
        let frac = _mm_sub_ps(q, f);
        let up = _mm_cmp_ps::<_CMP_GE_OQ>(frac, _mm_set1_ps(1.0));
        let cell = _mm_sub_epi32(_mm_cvttps_epi32(f), _mm_castps_si128(up));
        (cell, _mm_andnot_ps(up, frac))
    } else {
        let mut cell = [0i32; 4];
        let mut frac = [0.0f32; 4];
        for a in 0..D {
            let q = p[a] * k.freq32;
            if !q.is_finite() {
                return 0.0;
            }
            (cell[a], frac[a]) = split32(q);
        }
        // SAFETY: both arrays hold 4 lanes.
        unsafe {
            (
                _mm_loadu_si128(cell.as_ptr().cast()),
                _mm_loadu_ps(frac.as_ptr()),
            )
        }
    };
    corners(k, cell, frac)
}

/// The corner sum of a split point (`cell`, `frac` on lanes 0..D).
#[target_feature(enable = "avx2")]
#[inline]
fn corners<const D: usize>(k: &Lattice<D>, cell: __m128i, frac: __m128) -> f32 {
    // Per axis the hashed node coordinates `wrap(cell + o) * M_axis` of the
    // offsets o = 0 (`h0`) and 1 (`h1`).
    let m = _mm_setr_epi32(
        AXIS_MUL[0] as i32,
        AXIS_MUL[1] as i32,
        AXIS_MUL[2] as i32,
        AXIS_MUL[3] as i32,
    );
    let (h0, h1) = if k.period.is_periodic() {
        let mut c = [0i32; 4];
        // SAFETY: `c` holds 4 lanes.
        unsafe { _mm_storeu_si128(c.as_mut_ptr().cast(), cell) };
        let mut h = [[0i32; 4]; 2];
        for a in 0..D {
            for (o, ho) in h.iter_mut().enumerate() {
                ho[a] = k.period.wrap(a, c[a].wrapping_add(o as i32));
            }
        }
        // SAFETY: each row holds 4 lanes.
        let (h0, h1) = unsafe {
            (
                _mm_loadu_si128(h[0].as_ptr().cast()),
                _mm_loadu_si128(h[1].as_ptr().cast()),
            )
        };
        (_mm_mullo_epi32(h0, m), _mm_mullo_epi32(h1, m))
    } else {
        // `(c + 1) M = c M + M`, wrapping.
        let h0 = _mm_mullo_epi32(cell, m);
        (h0, _mm_add_epi32(h0, m))
    };
    // Per axis the corner offsets `frac - o` and the quintic weights
    // `1 - s`, `s` (`interp::quintic`'s operations).
    let t = frac;
    let t1 = _mm_sub_ps(t, _mm_set1_ps(1.0));
    let t2 = _mm_mul_ps(t, t);
    let poly = _mm_add_ps(
        _mm_mul_ps(
            t,
            _mm_sub_ps(_mm_mul_ps(t, _mm_set1_ps(6.0)), _mm_set1_ps(15.0)),
        ),
        _mm_set1_ps(10.0),
    );
    let s = _mm_mul_ps(_mm_mul_ps(t2, t), poly);
    let w0 = _mm_sub_ps(_mm_set1_ps(1.0), s);
    let seed = k.seed as i32;
    if D == 2 {
        corners2(seed, k.norm, [h0, h1], [t, t1], [w0, s])
    } else {
        corners3(seed, k.norm, [h0, h1], [t, t1], [w0, s])
    }
}

/// `[a0, b0, a1, b1, a2, b2, a3, b3]`: axis `x`'s offset-0 and offset-1
/// entries side by side.
#[target_feature(enable = "avx2")]
#[inline]
fn pairs(v: [__m128i; 2]) -> __m256i {
    _mm256_set_m128i(
        _mm_unpackhi_epi32(v[0], v[1]),
        _mm_unpacklo_epi32(v[0], v[1]),
    )
}

/// [`pairs`] of floats.
#[target_feature(enable = "avx2")]
#[inline]
fn pairs_ps(v: [__m128; 2]) -> __m256 {
    _mm256_set_m128(_mm_unpackhi_ps(v[0], v[1]), _mm_unpacklo_ps(v[0], v[1]))
}

/// [`crate::hash::lowbias32`] of every lane (also the point batches').
#[target_feature(enable = "avx2")]
#[inline]
pub(super) fn lowbias8(mut h: __m256i) -> __m256i {
    h = _mm256_xor_si256(h, _mm256_srli_epi32::<16>(h));
    h = _mm256_mullo_epi32(h, _mm256_set1_epi32(0x7FEB_352D));
    h = _mm256_xor_si256(h, _mm256_srli_epi32::<15>(h));
    h = _mm256_mullo_epi32(h, _mm256_set1_epi32(0x846C_A68B_u32 as i32));
    _mm256_xor_si256(h, _mm256_srli_epi32::<16>(h))
}

/// [`crate::hash::lowbias32`] of every lane (four lanes).
#[target_feature(enable = "avx2")]
#[inline]
fn lowbias4(mut h: __m128i) -> __m128i {
    h = _mm_xor_si128(h, _mm_srli_epi32::<16>(h));
    h = _mm_mullo_epi32(h, _mm_set1_epi32(0x7FEB_352D));
    h = _mm_xor_si128(h, _mm_srli_epi32::<15>(h));
    h = _mm_mullo_epi32(h, _mm_set1_epi32(0x846C_A68B_u32 as i32));
    _mm_xor_si128(h, _mm_srli_epi32::<16>(h))
}

/// `1.0` with the sign bit set where bit `B` of the lane is set
/// (`points::sign_of`).
#[target_feature(enable = "avx2")]
#[inline]
fn sign8<const B: i32>(i: __m256i) -> __m256 {
    let bit = _mm256_slli_epi32::<31>(_mm256_srli_epi32::<B>(i));
    _mm256_castsi256_ps(_mm256_or_si256(bit, _mm256_set1_epi32(0x3F80_0000)))
}

/// As [`sign8`], four lanes.
#[target_feature(enable = "avx2")]
#[inline]
fn sign4<const B: i32>(i: __m128i) -> __m128 {
    let bit = _mm_slli_epi32::<31>(_mm_srli_epi32::<B>(i));
    _mm_castsi128_ps(_mm_or_si128(bit, _mm_set1_epi32(0x3F80_0000)))
}

/// The 3D corner sum: corner `c` (lane `c`) takes offset `(c >> a) & 1` on
/// axis `a`. `h`, `t`, `w`: per offset, the axes' hashed coordinates,
/// corner offsets and weights on lanes 0..3.
#[target_feature(enable = "avx2")]
#[inline]
fn corners3(seed: i32, norm: f32, h: [__m128i; 2], t: [__m128; 2], w: [__m128; 2]) -> f32 {
    // Lane indices into `pairs` of axis 0, 1, 2 for the eight corners.
    let ax = [
        _mm256_setr_epi32(0, 1, 0, 1, 0, 1, 0, 1),
        _mm256_setr_epi32(2, 2, 3, 3, 2, 2, 3, 3),
        _mm256_setr_epi32(4, 4, 4, 4, 5, 5, 5, 5),
    ];
    let hp = pairs(h);
    let hc = _mm256_xor_si256(
        _mm256_xor_si256(
            _mm256_set1_epi32(seed),
            _mm256_permutevar8x32_epi32(hp, ax[0]),
        ),
        _mm256_xor_si256(
            _mm256_permutevar8x32_epi32(hp, ax[1]),
            _mm256_permutevar8x32_epi32(hp, ax[2]),
        ),
    );
    let hc = lowbias8(hc);
    // `i = ((h >> 8) * 12) >> 24`, the 12 cube-edge gradients
    // (`kernel::gradient::improved_gradient3`): x is `s0` below 8, y is `s1`
    // below 4 and `s0` from 8, z is `s1` from 4, the rest `+0.0`.
    // (`x * 12` as `8x + 4x`, the same wrapping product.)
    let x = _mm256_srli_epi32::<8>(hc);
    let i = _mm256_srli_epi32::<24>(_mm256_add_epi32(
        _mm256_slli_epi32::<3>(x),
        _mm256_slli_epi32::<2>(x),
    ));
    let (s0, s1) = (sign8::<0>(i), sign8::<1>(i));
    let lt8 = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(8), i));
    let lt4 = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(4), i));
    let g = [
        _mm256_and_ps(lt8, s0),
        _mm256_blendv_ps(_mm256_andnot_ps(lt8, s0), s1, lt4),
        _mm256_andnot_ps(lt4, s1),
    ];
    let tp = pairs_ps(t);
    let wp = pairs_ps(w);
    let mut kn = _mm256_setzero_ps();
    let mut wc = _mm256_permutevar8x32_ps(wp, ax[0]);
    for a in 0..3 {
        let ta = _mm256_permutevar8x32_ps(tp, ax[a]);
        kn = _mm256_add_ps(kn, _mm256_mul_ps(g[a], ta));
        if a > 0 {
            wc = _mm256_mul_ps(wc, _mm256_permutevar8x32_ps(wp, ax[a]));
        }
    }
    let mut c = [0.0f32; 8];
    // SAFETY: `c` holds 8 floats.
    unsafe { _mm256_storeu_ps(c.as_mut_ptr(), _mm256_mul_ps(wc, kn)) };
    let mut v = 0.0f32;
    for x in c {
        v += x;
    }
    v * norm
}

/// The 2D corner sum (corner `c` at offset `(c & 1, c >> 1)`, four lanes).
#[target_feature(enable = "avx2")]
#[inline]
fn corners2(seed: i32, norm: f32, h: [__m128i; 2], t: [__m128; 2], w: [__m128; 2]) -> f32 {
    // `[x0, x1, y0, y1]`, then lanes (0, 1, 0, 1) for x and (2, 2, 3, 3)
    // for y.
    const X: i32 = 0b01_00_01_00;
    const Y: i32 = 0b11_11_10_10;
    let hp = _mm_unpacklo_epi32(h[0], h[1]);
    let hc = _mm_xor_si128(
        _mm_set1_epi32(seed),
        _mm_xor_si128(_mm_shuffle_epi32::<X>(hp), _mm_shuffle_epi32::<Y>(hp)),
    );
    let hc = lowbias4(hc);
    // `i = h >> 29`, the 8 directions at multiples of 45 degrees
    // (`kernel::gradient::improved_gradient2`): bit 2 diagonal
    // `(s0, s1) / sqrt 2`, else bit 1 clear `(s0, 0)`, set `(0, s0)`.
    let i = _mm_srli_epi32::<29>(hc);
    let (s0, s1) = (sign4::<0>(i), sign4::<1>(i));
    let r = _mm_set1_ps(std::f32::consts::FRAC_1_SQRT_2);
    let four = _mm_set1_epi32(4);
    let diag = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(i, four), four));
    let ax0 = _mm_castsi128_ps(_mm_cmpeq_epi32(
        _mm_and_si128(i, _mm_set1_epi32(2)),
        _mm_setzero_si128(),
    ));
    let gx = _mm_blendv_ps(_mm_and_ps(ax0, s0), _mm_mul_ps(s0, r), diag);
    let gy = _mm_blendv_ps(_mm_andnot_ps(ax0, s0), _mm_mul_ps(s1, r), diag);
    let tp = _mm_unpacklo_ps(t[0], t[1]);
    let wp = _mm_unpacklo_ps(w[0], w[1]);
    let mut kn = _mm_add_ps(_mm_setzero_ps(), _mm_mul_ps(gx, _mm_permute_ps::<X>(tp)));
    kn = _mm_add_ps(kn, _mm_mul_ps(gy, _mm_permute_ps::<Y>(tp)));
    let wc = _mm_mul_ps(_mm_permute_ps::<X>(wp), _mm_permute_ps::<Y>(wp));
    let mut c = [0.0f32; 4];
    // SAFETY: `c` holds 4 floats.
    unsafe { _mm_storeu_ps(c.as_mut_ptr(), _mm_mul_ps(wc, kn)) };
    let mut v = 0.0f32;
    for x in c {
        v += x;
    }
    v * norm
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Period;
    use crate::noise::improved::{ImprovedParams, ImprovedPerlin};
    use crate::seed::Seed;
    use crate::simd::{detected, Level};

    fn kernel<const D: usize>(seed: u64, freq: f64, period: Period<D>) -> Lattice<D> {
        *ImprovedPerlin::<D>::new(ImprovedParams {
            seed: Seed(seed),
            frequency: freq,
            period,
        })
        .unwrap()
        .kernel()
    }

    /// Points of every kind: ordinary, negative, on nodes, just below
    /// nodes, huge (beyond 2^31 cells, where the cell wraps), non-finite.
    fn points(n: usize) -> Vec<[f64; 4]> {
        let mut s = 0x1234_5678_9abc_def0u64;
        let mut r = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut v = Vec::new();
        for j in 0..n {
            let p = std::array::from_fn(|_| {
                let u = (r() >> 11) as f64 / (1u64 << 53) as f64;
                match j % 7 {
                    0 => (u - 0.5) * 40.0,
                    1 => (u - 0.5) * 1e12,
                    2 => ((u - 0.5) * 64.0).round(),
                    3 => ((u - 0.5) * 64.0).round() - 1e-9,
                    4 => (u - 0.5) * 4e9,
                    5 => -1e-30 * u,
                    _ => (u - 0.5) * 2000.0,
                }
            });
            v.push(p);
        }
        v.push([f64::NAN, 0.5, 0.5, 0.5]);
        v.push([0.5, f64::INFINITY, 0.5, 0.5]);
        v.push([0.5, 0.5, f64::NEG_INFINITY, 0.5]);
        v.push([1e300, 0.5, 0.5, 0.5]);
        v
    }

    fn compare<const D: usize>(k: &Lattice<D>) {
        for p in points(4000) {
            let p: [f64; D] = std::array::from_fn(|a| p[a]);
            // SAFETY: the caller checked AVX2.
            let got = unsafe { improved64(k, p[0], p[1], p.get(2).copied().unwrap_or(0.0)) };
            assert_eq!(got.to_bits(), k.sample64(p).to_bits(), "{D}D f64 at {p:?}");
            let p32 = p.map(|x| x as f32);
            // SAFETY: as above.
            let got = unsafe { improved32(k, p32[0], p32[1], p32.get(2).copied().unwrap_or(0.0)) };
            assert_eq!(
                got.to_bits(),
                k.sample32(p32).to_bits(),
                "{D}D f32 at {p32:?}"
            );
        }
    }

    #[test]
    fn equals_the_reference_bit_for_bit() {
        if detected() < Level::Avx2 {
            eprintln!("one_avx2: CPU lacks AVX2, not compared");
            return;
        }
        for seed in [0, 1, 77, u64::MAX] {
            for freq in [1.0, 0.01, 3.7] {
                compare(&kernel::<2>(seed, freq, Period::NONE));
                compare(&kernel::<3>(seed, freq, Period::NONE));
                compare(&kernel::<2>(seed, freq, Period([5, 0])));
                compare(&kernel::<3>(seed, freq, Period([3, 0, 256])));
            }
        }
    }
}
