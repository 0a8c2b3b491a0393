//! Line kernels of the simplex-lattice noises (simplex, OpenSimplex2,
//! OpenSimplex2S): chunks of [`LANES`] samples through the branch-free
//! lane body of `crate::kernel::simplex`, compiled once per SIMD level.
//!
//! Unlike the cube-lattice rows (`gradient_rows.rs`), a simplex row cannot
//! tabulate its nodes by x alone: the skew mixes every axis into every
//! skewed coordinate, so a row with fixed y still wanders through the
//! skewed cells of both axes. Each chunk therefore splits its points in f64
//! (exactly the per-point split), and the lane body evaluates every
//! candidate node with masks instead of branches. The body is safe code
//! the compiler vectorises under each level's `#[target_feature]`
//! ([`super::multiversion!`]): the `Backend` trait of the other kernels has
//! no f64 lanes for the skew. Since the per-point reference runs the same
//! body with one lane and Rust never contracts to FMA, every level gives
//! the reference's bits (tested at every level the CPU has).
#![allow(clippy::needless_range_loop)] // lane and axis loops index several arrays at once

use super::Level;
use crate::field::LineD;
use crate::kernel::simplex::{skew, split_lane, SimplexKernel, LANES};

/// Splits samples `base .. base + n` of `line` into lanes (non-finite
/// samples keep cell and fraction 0 and are flagged) and evaluates them.
/// The split runs branch-free over all lanes ([`split_lane`]); a chunk
/// with any sample the fast split does not cover (non-finite, or beyond
/// `2^51` lattice units) is split again sample by sample by the
/// reference's own [`SimplexKernel::split`], which the fast split equals
/// wherever it applies.
#[inline(always)]
fn chunk<const D: usize, const GRAD: bool>(
    k: &SimplexKernel<D>,
    line: &LineD<D>,
    base: usize,
    n: usize,
    val: &mut [f32; LANES],
    grad: &mut [[f32; LANES]; D],
) -> [bool; LANES] {
    let (cell, frac, ok) = split_chunk(k, line, base, n);
    k.eval_lanes::<LANES, GRAD>(&cell, &frac, val, grad);
    ok
}

/// The split of [`chunk`]: skewed cells and fractions of samples `base ..
/// base + n` of `line` (lanes from `n` on, and non-finite samples, keep
/// cell and fraction 0) and which lanes are valid samples.
#[allow(clippy::type_complexity)]
#[inline(always)]
fn split_chunk<const D: usize>(
    k: &SimplexKernel<D>,
    line: &LineD<D>,
    base: usize,
    n: usize,
) -> ([[i32; LANES]; D], [[f32; LANES]; D], [bool; LANES]) {
    let mut q = [[0.0f64; LANES]; D];
    for l in 0..n {
        let p = line.point(base + l);
        for a in 0..D {
            q[a][l] = p[a] * k.freq;
        }
    }
    let mut cell = [[0i32; LANES]; D];
    let mut frac = [[0.0f32; LANES]; D];
    let mut good = true;
    let mut sum = q[0];
    for qa in &q[1..] {
        for l in 0..LANES {
            sum[l] += qa[l];
        }
    }
    for a in 0..D {
        for l in 0..LANES {
            let (c, f, ok) = split_lane(q[a][l] + sum[l] * skew(D));
            cell[a][l] = c;
            frac[a][l] = f;
            good &= ok;
        }
    }
    let mut ok = [false; LANES];
    if good {
        ok[..n].fill(true);
    } else {
        cell = [[0; LANES]; D];
        frac = [[0.0; LANES]; D];
        for l in 0..n {
            if let Some((c, f)) = SimplexKernel::<D>::split(std::array::from_fn(|a| q[a][l])) {
                for a in 0..D {
                    cell[a][l] = c[a];
                    frac[a][l] = f[a];
                }
                ok[l] = true;
            }
        }
    }
    (cell, frac, ok)
}

#[inline(always)]
fn values<const D: usize>(k: &SimplexKernel<D>, line: &LineD<D>, out: &mut [f32]) {
    let mut val = [0.0; LANES];
    let mut grad = [[0.0; LANES]; D];
    for (ci, o) in out.chunks_mut(LANES).enumerate() {
        let ok = chunk::<D, false>(k, line, ci * LANES, o.len(), &mut val, &mut grad);
        for (l, x) in o.iter_mut().enumerate() {
            *x = if ok[l] { val[l] } else { 0.0 };
        }
    }
}

#[inline(always)]
fn grads<const D: usize, E: FnMut(usize, f32, [f32; D])>(
    k: &SimplexKernel<D>,
    line: &LineD<D>,
    n: usize,
    emit: &mut E,
) {
    let mut val = [0.0; LANES];
    let mut grad = [[0.0; LANES]; D];
    let mut base = 0;
    while base < n {
        let m = LANES.min(n - base);
        let ok = chunk::<D, true>(k, line, base, m, &mut val, &mut grad);
        for l in 0..m {
            if ok[l] {
                emit(
                    base + l,
                    val[l],
                    std::array::from_fn(|a| grad[a][l] * k.freq32),
                );
            } else {
                emit(base + l, 0.0, [0.0; D]);
            }
        }
        base += m;
    }
}

super::multiversion!(
    /// `out[i] = k.sample64(line.point(i))` at `level`.
    fn line_lanes[const D: usize] = values(k: &SimplexKernel<D>, line: &LineD<D>, out: &mut [f32])
);

super::multiversion!(
    /// `emit(i, value, gradient)` of `k.grad64(line.point(i))` for `i < n`
    /// at `level`.
    fn line_grad_lanes[const D: usize, E: FnMut(usize, f32, [f32; D])] = grads(k: &SimplexKernel<D>, line: &LineD<D>, n: usize, emit: &mut E)
);

/// `out[i] = k.sample64(line.point(i))` at `level`: the explicit AVX2 body
/// (`super::simplex_avx2`) from AVX2 up for non-periodic kernels, else the
/// compiler-vectorised lane body.
pub(crate) fn line<const D: usize>(
    level: Level,
    k: &SimplexKernel<D>,
    line: &LineD<D>,
    out: &mut [f32],
) {
    #[cfg(target_arch = "x86_64")]
    if super::simplex_avx2::applies(level, k) {
        // SAFETY: `applies` checked that the CPU has AVX2.
        unsafe { super::simplex_avx2::line(k, line, out) };
        return;
    }
    line_lanes(level, k, line, out);
}

/// `emit(i, value, gradient)` of `k.grad64(line.point(i))` for `i < n` at
/// `level`, dispatched as [`line`].
pub(crate) fn line_grad<const D: usize, E: FnMut(usize, f32, [f32; D])>(
    level: Level,
    k: &SimplexKernel<D>,
    line: &LineD<D>,
    n: usize,
    emit: &mut E,
) {
    #[cfg(target_arch = "x86_64")]
    if super::simplex_avx2::applies(level, k) {
        // SAFETY: `applies` checked that the CPU has AVX2.
        unsafe { super::simplex_avx2::line_grad(k, line, n, emit) };
        return;
    }
    line_grad_lanes(level, k, line, n, emit);
}

/// The level the line entries use.
#[inline]
pub(crate) fn level() -> Level {
    super::active()
}
