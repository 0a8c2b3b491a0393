//! The vector backends the kernels are written against: one zero-sized token
//! type per SIMD level, each implementing [`Backend`] with `std::arch`
//! intrinsics (or plain scalar code for [`Lane1`]).
//!
//! Every operation is a single IEEE-754 operation per lane (add, sub, mul,
//! abs, compare, select, exact conversions): no fused multiply-add and no
//! approximate reciprocals, so a kernel written once against [`Backend`]
//! gives the same bits at every level and equals the scalar reference code
//! that performs the same operations in the same order.
//!
//! Safety: the methods are `unsafe` because they execute instructions of the
//! token's level; callers must have checked that the CPU supports it (the
//! dispatcher in [`super`] does). Pointer arguments must be valid for
//! `LANES` elements.

/// One SIMD level's vector types and operations (see the module docs).
#[allow(dead_code)] // the full op set; each kernel uses a part
pub(crate) trait Backend: Copy {
    /// Number of f32/i32 lanes.
    const LANES: usize;
    /// `LANES` f32 values.
    type F: Copy;
    /// `LANES` i32 values.
    type I: Copy;
    /// A per-lane mask.
    type M: Copy;

    unsafe fn splat(x: f32) -> Self::F;
    unsafe fn load(p: *const f32) -> Self::F;
    unsafe fn store(p: *mut f32, v: Self::F);
    unsafe fn add(a: Self::F, b: Self::F) -> Self::F;
    unsafe fn sub(a: Self::F, b: Self::F) -> Self::F;
    unsafe fn mul(a: Self::F, b: Self::F) -> Self::F;
    unsafe fn abs(a: Self::F) -> Self::F;
    /// Lane-wise `a >= b` (false for NaN).
    unsafe fn ge(a: Self::F, b: Self::F) -> Self::M;
    /// Lane-wise `if m { a } else { b }`.
    unsafe fn select(m: Self::M, a: Self::F, b: Self::F) -> Self::F;
    /// Lane-wise `if m { a } else { b }` on integers.
    unsafe fn iselect(m: Self::M, a: Self::I, b: Self::I) -> Self::I;

    unsafe fn isplat(x: i32) -> Self::I;
    unsafe fn iadd(a: Self::I, b: Self::I) -> Self::I;
    unsafe fn isub(a: Self::I, b: Self::I) -> Self::I;
    /// Wrapping 32-bit multiply (low half).
    unsafe fn imul(a: Self::I, b: Self::I) -> Self::I;
    unsafe fn ixor(a: Self::I, b: Self::I) -> Self::I;
    unsafe fn iand(a: Self::I, b: Self::I) -> Self::I;
    /// Logical right shift.
    unsafe fn srl<const N: i32>(a: Self::I) -> Self::I;
    /// Exact conversion of integers in `[0, 2^24]` to f32.
    unsafe fn itof(a: Self::I) -> Self::F;
    /// Lane 0 and lane `LANES - 1`.
    unsafe fn first_last(a: Self::I) -> (i32, i32);
    /// Gathers `table[idx[lane]]` from a window of `LANES` floats; every
    /// index must lie in `0..LANES`.
    unsafe fn lookup(table: *const f32, idx: Self::I) -> Self::F;
    /// Gathers `table[idx[lane]]` for arbitrary in-bounds indices.
    unsafe fn gather(table: *const f32, idx: Self::I) -> Self::F;
    /// `0, 1, ..., LANES - 1`.
    unsafe fn iota() -> Self::I;
    /// Loads `LANES` i32 values.
    unsafe fn iload(p: *const i32) -> Self::I;
    /// Stores `LANES` i32 values.
    unsafe fn istore(p: *mut i32, v: Self::I);

    /// The lattice split of `LANES` consecutive row samples, exactly as the
    /// scalar `Cell2::from_f64` path computes it: lane `l` takes
    /// `q = ((x0 + (i0 + l) as f64 * dx) * r.a + r.b) * r.c` (each step
    /// rounded in f64; see [`RowX`]),
    /// then `floor`, the f32 fraction `(q - floor) as f32`, and the wrapping
    /// i32 cell (`floor as i64 as i32`, plus one where the fraction rounded up
    /// to 1, with fraction 0). Every `|q|` must be below `2^51` (finite and
    /// in the range where the fast integer conversion is exact): callers
    /// check the row's first and last sample ([`super::rows::RowRange`];
    /// the row is monotone).
    unsafe fn split_row(r: &RowX, i0: usize) -> (Self::I, Self::F);
}

/// The f64 coordinate of a row sample before its split:
/// `q_i = (((x0 + i * dx) * s) * a + b) * c`. A plain row of a noise with
/// frequency `f` is `s = 1, a = 1, b = 0, c = f` (adding `+0.0` and
/// multiplying by 1 change no split: they only turn `-0.0` into `+0.0`,
/// which splits the same); an octave of a fractal sum is `a = f_i,
/// b = offset_i, c = f`, and `s` is the frequency of a solid texture that
/// samples the sum at `p * s` (`x * 1.0 == x` bit for bit, so `s = 1`
/// changes nothing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RowX {
    pub x0: f64,
    pub dx: f64,
    pub s: f64,
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl RowX {
    /// The unsplit coordinate of sample `i`.
    #[inline(always)]
    pub(crate) fn q(&self, i: usize) -> f64 {
        (((self.x0 + i as f64 * self.dx) * self.s) * self.a + self.b) * self.c
    }
}

/// The scalar split of one row sample (reference for [`Backend::split_row`]).
#[inline(always)]
pub(crate) fn split_one(r: &RowX, i: usize) -> Option<(i32, f32)> {
    split_q(r.q(i))
}

/// `Cell*::from_f64`'s split of one scaled coordinate, `None` unless
/// `|q| < 2^51`.
#[inline(always)]
pub(crate) fn split_q(q: f64) -> Option<(i32, f32)> {
    if q.is_nan() || q.abs() >= crate::lattice::FAST_SPLIT {
        return None;
    }
    let f = q.floor();
    let mut fr = (q - f) as f32;
    let mut c = f as i64;
    if fr >= 1.0 {
        fr = 0.0;
        c = c.wrapping_add(1);
    }
    Some((c as i32, fr))
}

/// The scalar "vector" of one lane: the same kernels run sample by sample.
#[derive(Clone, Copy)]
pub(crate) struct Lane1;

impl Backend for Lane1 {
    const LANES: usize = 1;
    type F = f32;
    type I = i32;
    type M = bool;
    #[inline(always)]
    unsafe fn splat(x: f32) -> f32 {
        x
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> f32 {
        // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn store(p: *mut f32, v: f32) {
        // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
        unsafe {
            *p = v;
        }
    }
    #[inline(always)]
    unsafe fn add(a: f32, b: f32) -> f32 {
        a + b
    }
    #[inline(always)]
    unsafe fn sub(a: f32, b: f32) -> f32 {
        a - b
    }
    #[inline(always)]
    unsafe fn mul(a: f32, b: f32) -> f32 {
        a * b
    }
    #[inline(always)]
    unsafe fn abs(a: f32) -> f32 {
        a.abs()
    }
    #[inline(always)]
    unsafe fn ge(a: f32, b: f32) -> bool {
        a >= b
    }
    #[inline(always)]
    unsafe fn select(m: bool, a: f32, b: f32) -> f32 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    unsafe fn iselect(m: bool, a: i32, b: i32) -> i32 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    unsafe fn isplat(x: i32) -> i32 {
        x
    }
    #[inline(always)]
    unsafe fn iadd(a: i32, b: i32) -> i32 {
        a.wrapping_add(b)
    }
    #[inline(always)]
    unsafe fn isub(a: i32, b: i32) -> i32 {
        a.wrapping_sub(b)
    }
    #[inline(always)]
    unsafe fn imul(a: i32, b: i32) -> i32 {
        a.wrapping_mul(b)
    }
    #[inline(always)]
    unsafe fn ixor(a: i32, b: i32) -> i32 {
        a ^ b
    }
    #[inline(always)]
    unsafe fn iand(a: i32, b: i32) -> i32 {
        a & b
    }
    #[inline(always)]
    unsafe fn srl<const N: i32>(a: i32) -> i32 {
        ((a as u32) >> N) as i32
    }
    #[inline(always)]
    unsafe fn itof(a: i32) -> f32 {
        a as f32
    }
    #[inline(always)]
    unsafe fn first_last(a: i32) -> (i32, i32) {
        (a, a)
    }
    #[inline(always)]
    unsafe fn lookup(table: *const f32, idx: i32) -> f32 {
        // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
        unsafe { *table.add(idx as usize) }
    }
    #[inline(always)]
    unsafe fn gather(table: *const f32, idx: i32) -> f32 {
        // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
        unsafe { *table.add(idx as usize) }
    }
    #[inline(always)]
    unsafe fn iota() -> i32 {
        0
    }
    #[inline(always)]
    unsafe fn iload(p: *const i32) -> i32 {
        // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn istore(p: *mut i32, v: i32) {
        // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
        unsafe {
            *p = v;
        }
    }
    #[inline(always)]
    unsafe fn split_row(r: &RowX, i0: usize) -> (i32, f32) {
        split_one(r, i0).unwrap_or((0, 0.0))
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512, Sse41};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{Backend, RowX};
    use crate::lattice::MAGIC;
    use std::arch::x86_64::*;

    /// SSE4.1: 4 lanes.
    #[derive(Clone, Copy)]
    pub(crate) struct Sse41;
    /// AVX2 (+FMA present, unused): 8 lanes.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx2;
    /// AVX-512F: 16 lanes.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx512;

    impl Backend for Sse41 {
        const LANES: usize = 4;
        type F = __m128;
        type I = __m128i;
        type M = __m128;
        #[inline(always)]
        unsafe fn splat(x: f32) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_set1_ps(x) }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_loadu_ps(p) }
        }
        #[inline(always)]
        unsafe fn store(p: *mut f32, v: __m128) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_storeu_ps(p, v) }
        }
        #[inline(always)]
        unsafe fn add(a: __m128, b: __m128) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_add_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn sub(a: __m128, b: __m128) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_sub_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn mul(a: __m128, b: __m128) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_mul_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn abs(a: __m128) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_andnot_ps(_mm_set1_ps(-0.0), a) }
        }
        #[inline(always)]
        unsafe fn ge(a: __m128, b: __m128) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_cmpge_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn select(m: __m128, a: __m128, b: __m128) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_blendv_ps(b, a, m) }
        }
        #[inline(always)]
        unsafe fn iselect(m: __m128, a: __m128i, b: __m128i) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_castps_si128(_mm_blendv_ps(_mm_castsi128_ps(b), _mm_castsi128_ps(a), m)) }
        }
        #[inline(always)]
        unsafe fn isplat(x: i32) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_set1_epi32(x) }
        }
        #[inline(always)]
        unsafe fn iadd(a: __m128i, b: __m128i) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_add_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn isub(a: __m128i, b: __m128i) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_sub_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn imul(a: __m128i, b: __m128i) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_mullo_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn ixor(a: __m128i, b: __m128i) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_xor_si128(a, b) }
        }
        #[inline(always)]
        unsafe fn iand(a: __m128i, b: __m128i) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_and_si128(a, b) }
        }
        #[inline(always)]
        unsafe fn srl<const N: i32>(a: __m128i) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_srli_epi32::<N>(a) }
        }
        #[inline(always)]
        unsafe fn itof(a: __m128i) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_cvtepi32_ps(a) }
        }
        #[inline(always)]
        unsafe fn first_last(a: __m128i) -> (i32, i32) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { (_mm_cvtsi128_si32(a), _mm_extract_epi32::<3>(a)) }
        }
        #[inline(always)]
        unsafe fn lookup(table: *const f32, idx: __m128i) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe {
                // Byte shuffle: lane l takes bytes 4*idx[l] .. 4*idx[l] + 3.
                let b = _mm_mullo_epi32(idx, _mm_set1_epi32(0x0404_0404));
                let b = _mm_add_epi32(b, _mm_set1_epi32(0x0302_0100));
                let t = _mm_loadu_si128(table as *const __m128i);
                _mm_castsi128_ps(_mm_shuffle_epi8(t, b))
            }
        }
        #[inline(always)]
        unsafe fn gather(table: *const f32, idx: __m128i) -> __m128 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe {
                let mut i = [0i32; 4];
                _mm_storeu_si128(i.as_mut_ptr() as *mut __m128i, idx);
                _mm_setr_ps(
                    *table.add(i[0] as usize),
                    *table.add(i[1] as usize),
                    *table.add(i[2] as usize),
                    *table.add(i[3] as usize),
                )
            }
        }
        #[inline(always)]
        unsafe fn iota() -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_setr_epi32(0, 1, 2, 3) }
        }
        #[inline(always)]
        unsafe fn iload(p: *const i32) -> __m128i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_loadu_si128(p as *const __m128i) }
        }
        #[inline(always)]
        unsafe fn istore(p: *mut i32, v: __m128i) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm_storeu_si128(p as *mut __m128i, v) }
        }
        #[inline(always)]
        unsafe fn split_row(r: &RowX, i0: usize) -> (__m128i, __m128) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe {
                let base = _mm_set1_pd(i0 as f64);
                let i_lo = _mm_add_pd(base, _mm_setr_pd(0.0, 1.0));
                let i_hi = _mm_add_pd(base, _mm_setr_pd(2.0, 3.0));
                let (x0v, dxv, sv) = (_mm_set1_pd(r.x0), _mm_set1_pd(r.dx), _mm_set1_pd(r.s));
                let (av, bv, cv) = (_mm_set1_pd(r.a), _mm_set1_pd(r.b), _mm_set1_pd(r.c));
                #[inline(always)]
                unsafe fn q(
                    i: __m128d,
                    x0v: __m128d,
                    dxv: __m128d,
                    sv: __m128d,
                    av: __m128d,
                    bv: __m128d,
                    cv: __m128d,
                ) -> __m128d {
                    // SAFETY: the enclosing function's contract (the CPU supports this level).
                    unsafe {
                        let x = _mm_mul_pd(_mm_add_pd(x0v, _mm_mul_pd(i, dxv)), sv);
                        _mm_mul_pd(_mm_add_pd(_mm_mul_pd(x, av), bv), cv)
                    }
                }
                let q_lo = q(i_lo, x0v, dxv, sv, av, bv, cv);
                let q_hi = q(i_hi, x0v, dxv, sv, av, bv, cv);
                let f_lo = _mm_floor_pd(q_lo);
                let f_hi = _mm_floor_pd(q_hi);
                let fr = _mm_movelh_ps(
                    _mm_cvtpd_ps(_mm_sub_pd(q_lo, f_lo)),
                    _mm_cvtpd_ps(_mm_sub_pd(q_hi, f_hi)),
                );
                let m = _mm_set1_pd(MAGIC);
                let c = _mm_shuffle_ps::<0b10_00_10_00>(
                    _mm_castpd_ps(_mm_add_pd(f_lo, m)),
                    _mm_castpd_ps(_mm_add_pd(f_hi, m)),
                );
                let c = _mm_castps_si128(c);
                let up = _mm_cmpge_ps(fr, _mm_set1_ps(1.0));
                let fr = _mm_andnot_ps(up, fr);
                let c = _mm_sub_epi32(c, _mm_castps_si128(up));
                (c, fr)
            }
        }
    }

    impl Backend for Avx2 {
        const LANES: usize = 8;
        type F = __m256;
        type I = __m256i;
        type M = __m256;
        #[inline(always)]
        unsafe fn splat(x: f32) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_set1_ps(x) }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_loadu_ps(p) }
        }
        #[inline(always)]
        unsafe fn store(p: *mut f32, v: __m256) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_storeu_ps(p, v) }
        }
        #[inline(always)]
        unsafe fn add(a: __m256, b: __m256) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_add_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn sub(a: __m256, b: __m256) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_sub_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn mul(a: __m256, b: __m256) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_mul_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn abs(a: __m256) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), a) }
        }
        #[inline(always)]
        unsafe fn ge(a: __m256, b: __m256) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(a, b) }
        }
        #[inline(always)]
        unsafe fn select(m: __m256, a: __m256, b: __m256) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_blendv_ps(b, a, m) }
        }
        #[inline(always)]
        unsafe fn iselect(m: __m256, a: __m256i, b: __m256i) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe {
                _mm256_castps_si256(_mm256_blendv_ps(
                    _mm256_castsi256_ps(b),
                    _mm256_castsi256_ps(a),
                    m,
                ))
            }
        }
        #[inline(always)]
        unsafe fn isplat(x: i32) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_set1_epi32(x) }
        }
        #[inline(always)]
        unsafe fn iadd(a: __m256i, b: __m256i) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_add_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn isub(a: __m256i, b: __m256i) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_sub_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn imul(a: __m256i, b: __m256i) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_mullo_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn ixor(a: __m256i, b: __m256i) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_xor_si256(a, b) }
        }
        #[inline(always)]
        unsafe fn iand(a: __m256i, b: __m256i) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_and_si256(a, b) }
        }
        #[inline(always)]
        unsafe fn srl<const N: i32>(a: __m256i) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_srli_epi32::<N>(a) }
        }
        #[inline(always)]
        unsafe fn itof(a: __m256i) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_cvtepi32_ps(a) }
        }
        #[inline(always)]
        unsafe fn first_last(a: __m256i) -> (i32, i32) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { (_mm256_extract_epi32::<0>(a), _mm256_extract_epi32::<7>(a)) }
        }
        #[inline(always)]
        unsafe fn lookup(table: *const f32, idx: __m256i) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_permutevar8x32_ps(_mm256_loadu_ps(table), idx) }
        }
        #[inline(always)]
        unsafe fn gather(table: *const f32, idx: __m256i) -> __m256 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_i32gather_ps::<4>(table, idx) }
        }
        #[inline(always)]
        unsafe fn iota() -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7) }
        }
        #[inline(always)]
        unsafe fn iload(p: *const i32) -> __m256i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_loadu_si256(p as *const __m256i) }
        }
        #[inline(always)]
        unsafe fn istore(p: *mut i32, v: __m256i) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm256_storeu_si256(p as *mut __m256i, v) }
        }
        #[inline(always)]
        unsafe fn split_row(r: &RowX, i0: usize) -> (__m256i, __m256) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe {
                let base = _mm256_set1_pd(i0 as f64);
                let i_lo = _mm256_add_pd(base, _mm256_setr_pd(0.0, 1.0, 2.0, 3.0));
                let i_hi = _mm256_add_pd(base, _mm256_setr_pd(4.0, 5.0, 6.0, 7.0));
                let (x0v, dxv, sv) = (
                    _mm256_set1_pd(r.x0),
                    _mm256_set1_pd(r.dx),
                    _mm256_set1_pd(r.s),
                );
                let (av, bv, cv) = (
                    _mm256_set1_pd(r.a),
                    _mm256_set1_pd(r.b),
                    _mm256_set1_pd(r.c),
                );
                #[inline(always)]
                unsafe fn q(
                    i: __m256d,
                    x0v: __m256d,
                    dxv: __m256d,
                    sv: __m256d,
                    av: __m256d,
                    bv: __m256d,
                    cv: __m256d,
                ) -> __m256d {
                    // SAFETY: the enclosing function's contract (the CPU supports this level).
                    unsafe {
                        let x = _mm256_mul_pd(_mm256_add_pd(x0v, _mm256_mul_pd(i, dxv)), sv);
                        _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(x, av), bv), cv)
                    }
                }
                let q_lo = q(i_lo, x0v, dxv, sv, av, bv, cv);
                let q_hi = q(i_hi, x0v, dxv, sv, av, bv, cv);
                let f_lo = _mm256_floor_pd(q_lo);
                let f_hi = _mm256_floor_pd(q_hi);
                let fr = _mm256_set_m128(
                    _mm256_cvtpd_ps(_mm256_sub_pd(q_hi, f_hi)),
                    _mm256_cvtpd_ps(_mm256_sub_pd(q_lo, f_lo)),
                );
                let m = _mm256_set1_pd(MAGIC);
                // Even dwords of both halves, then the 64-bit chunks in order.
                let c = _mm256_shuffle_ps::<0b10_00_10_00>(
                    _mm256_castpd_ps(_mm256_add_pd(f_lo, m)),
                    _mm256_castpd_ps(_mm256_add_pd(f_hi, m)),
                );
                let c = _mm256_castpd_si256(_mm256_permute4x64_pd::<0b11_01_10_00>(
                    _mm256_castps_pd(c),
                ));
                let up = _mm256_cmp_ps::<_CMP_GE_OQ>(fr, _mm256_set1_ps(1.0));
                let fr = _mm256_andnot_ps(up, fr);
                let c = _mm256_sub_epi32(c, _mm256_castps_si256(up));
                (c, fr)
            }
        }
    }

    impl Backend for Avx512 {
        const LANES: usize = 16;
        type F = __m512;
        type I = __m512i;
        type M = __mmask16;
        #[inline(always)]
        unsafe fn splat(x: f32) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_set1_ps(x) }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_loadu_ps(p) }
        }
        #[inline(always)]
        unsafe fn store(p: *mut f32, v: __m512) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_storeu_ps(p, v) }
        }
        #[inline(always)]
        unsafe fn add(a: __m512, b: __m512) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_add_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn sub(a: __m512, b: __m512) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_sub_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn mul(a: __m512, b: __m512) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_mul_ps(a, b) }
        }
        #[inline(always)]
        unsafe fn abs(a: __m512) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_abs_ps(a) }
        }
        #[inline(always)]
        unsafe fn ge(a: __m512, b: __m512) -> __mmask16 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_cmp_ps_mask::<_CMP_GE_OQ>(a, b) }
        }
        #[inline(always)]
        unsafe fn select(m: __mmask16, a: __m512, b: __m512) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_mask_blend_ps(m, b, a) }
        }
        #[inline(always)]
        unsafe fn iselect(m: __mmask16, a: __m512i, b: __m512i) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_mask_blend_epi32(m, b, a) }
        }
        #[inline(always)]
        unsafe fn isplat(x: i32) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_set1_epi32(x) }
        }
        #[inline(always)]
        unsafe fn iadd(a: __m512i, b: __m512i) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_add_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn isub(a: __m512i, b: __m512i) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_sub_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn imul(a: __m512i, b: __m512i) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_mullo_epi32(a, b) }
        }
        #[inline(always)]
        unsafe fn ixor(a: __m512i, b: __m512i) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_xor_si512(a, b) }
        }
        #[inline(always)]
        unsafe fn iand(a: __m512i, b: __m512i) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_and_si512(a, b) }
        }
        #[inline(always)]
        unsafe fn srl<const N: i32>(a: __m512i) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_srl_epi32(a, _mm_cvtsi32_si128(N)) }
        }
        #[inline(always)]
        unsafe fn itof(a: __m512i) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_cvtepi32_ps(a) }
        }
        #[inline(always)]
        unsafe fn first_last(a: __m512i) -> (i32, i32) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe {
                let lo = _mm512_castsi512_si128(a);
                let hi = _mm512_extracti32x4_epi32::<3>(a);
                (_mm_cvtsi128_si32(lo), _mm_extract_epi32::<3>(hi))
            }
        }
        #[inline(always)]
        unsafe fn lookup(table: *const f32, idx: __m512i) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_permutexvar_ps(idx, _mm512_loadu_ps(table)) }
        }
        #[inline(always)]
        unsafe fn gather(table: *const f32, idx: __m512i) -> __m512 {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_i32gather_ps::<4>(idx, table) }
        }
        #[inline(always)]
        unsafe fn iota() -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15) }
        }
        #[inline(always)]
        unsafe fn iload(p: *const i32) -> __m512i {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_loadu_si512(p as *const _) }
        }
        #[inline(always)]
        unsafe fn istore(p: *mut i32, v: __m512i) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe { _mm512_storeu_si512(p as *mut _, v) }
        }
        #[inline(always)]
        unsafe fn split_row(r: &RowX, i0: usize) -> (__m512i, __m512) {
            // SAFETY: the trait's contract: the CPU supports this backend's level and every pointer is valid for the lanes accessed.
            unsafe {
                let base = _mm512_set1_pd(i0 as f64);
                let i_lo =
                    _mm512_add_pd(base, _mm512_setr_pd(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0));
                let i_hi = _mm512_add_pd(
                    base,
                    _mm512_setr_pd(8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0),
                );
                let (x0v, dxv, sv) = (
                    _mm512_set1_pd(r.x0),
                    _mm512_set1_pd(r.dx),
                    _mm512_set1_pd(r.s),
                );
                let (av, bv, cv) = (
                    _mm512_set1_pd(r.a),
                    _mm512_set1_pd(r.b),
                    _mm512_set1_pd(r.c),
                );
                #[inline(always)]
                unsafe fn q(
                    i: __m512d,
                    x0v: __m512d,
                    dxv: __m512d,
                    sv: __m512d,
                    av: __m512d,
                    bv: __m512d,
                    cv: __m512d,
                ) -> __m512d {
                    // SAFETY: the enclosing function's contract (the CPU supports this level).
                    unsafe {
                        let x = _mm512_mul_pd(_mm512_add_pd(x0v, _mm512_mul_pd(i, dxv)), sv);
                        _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(x, av), bv), cv)
                    }
                }
                let q_lo = q(i_lo, x0v, dxv, sv, av, bv, cv);
                let q_hi = q(i_hi, x0v, dxv, sv, av, bv, cv);
                const DOWN: i32 = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
                let f_lo = _mm512_roundscale_pd::<DOWN>(q_lo);
                let f_hi = _mm512_roundscale_pd::<DOWN>(q_hi);
                let fr_lo = _mm512_cvtpd_ps(_mm512_sub_pd(q_lo, f_lo));
                let fr_hi = _mm512_cvtpd_ps(_mm512_sub_pd(q_hi, f_hi));
                let fr = _mm512_castpd_ps(_mm512_insertf64x4::<1>(
                    _mm512_castpd256_pd512(_mm256_castps_pd(fr_lo)),
                    _mm256_castps_pd(fr_hi),
                ));
                let m = _mm512_set1_pd(MAGIC);
                let c_lo = _mm512_cvtepi64_epi32(_mm512_castpd_si512(_mm512_add_pd(f_lo, m)));
                let c_hi = _mm512_cvtepi64_epi32(_mm512_castpd_si512(_mm512_add_pd(f_hi, m)));
                let c = _mm512_inserti64x4::<1>(_mm512_castsi256_si512(c_lo), c_hi);
                let up = _mm512_cmp_ps_mask::<_CMP_GE_OQ>(fr, _mm512_set1_ps(1.0));
                let fr = _mm512_mask_blend_ps(up, fr, _mm512_setzero_ps());
                let c = _mm512_mask_add_epi32(c, up, c, _mm512_set1_epi32(1));
                (c, fr)
            }
        }
    }
}
