//! Cellular noise at arbitrary points: the kernel behind
//! `Cellular::sample_points` (ray hits, warped points, mesh vertices).
//!
//! Points go in chunks: each point is scaled and split in f64 as the
//! reference splits it, and its per-axis hash contributions `wrap(c_a +
//! k_a) * P_a` for `k_a` in `-1..=1` are formed (the period's wrap is
//! scalar, per point and axis, not per cell). The vector loop then hashes
//! the `3^D` cells (`lowbias32` of the xor of contributions, lane by lane),
//! derives the feature offsets from the hash fields, forms the metric with
//! the reference's operations in its order and keeps the two smallest and
//! the nearest cell's hash. Points whose block may miss a nearer point
//! (the shell bound), non-finite or beyond `2^30` cells are recomputed by
//! the scalar reference. 4D, Minkowski, the edge distance and
//! `Level::Scalar` take the reference for every point.
#![allow(clippy::needless_range_loop)] // lane and axis loops index several arrays at once

use super::backend::{split_q, Backend};
use super::{active, Level};
use crate::field::Point;
use crate::hash::AXIS_MUL;
use crate::noise::cellular::{
    cell_value, finish_value, CellKernel, CellularReturn, Metric, MARGIN,
};

/// Points per chunk (a multiple of every level's lanes).
const CHUNK: usize = 64;
/// The largest |q| of the kernel: cells stay far from the i32 wrap.
const LIMIT: f64 = (1u64 << 30) as f64;

/// Values at arbitrary points (`out[i] = k.sample64(points[i])`) at the
/// active level.
pub(crate) fn points<const D: usize, P: Point>(k: &CellKernel<D>, points: &[P], out: &mut [f32]) {
    points_at(k, active(), points, out);
}

/// The metric term as the kernel computes it (0 square, 1 abs, 2 max, 3
/// hybrid), or `None` for Minkowski.
fn term_code(m: Metric) -> Option<u8> {
    match m {
        Metric::Euclidean | Metric::EuclideanSquared => Some(0),
        Metric::Manhattan => Some(1),
        Metric::Chebyshev => Some(2),
        Metric::Hybrid => Some(3),
        Metric::Minkowski(_) => None,
    }
}

/// One chunk's inputs and outputs (struct of arrays).
struct Chunk {
    /// `contrib[a * 3 + (k_a + 1)][i]`: the hash contribution of axis `a`.
    contrib: [[i32; CHUNK]; 9],
    frac: [[f32; CHUNK]; 3],
    d1: [f32; CHUNK],
    d2: [f32; CHUNK],
    h1: [i32; CHUNK],
    /// Nonzero: recompute with the reference.
    flag: [f32; CHUNK],
}

/// What the vector loop needs besides the chunk.
struct Params {
    seed: u32,
    jitter: f32,
    term: u8,
    gap_base: f32,
    need2: bool,
    dims: usize,
}

/// [`points`] at `level`.
pub(crate) fn points_at<const D: usize, P: Point>(
    k: &CellKernel<D>,
    level: Level,
    points: &[P],
    out: &mut [f32],
) {
    let term = term_code(k.metric);
    let fast = level > Level::Scalar && (D == 2 || D == 3) && k.output != CellularReturn::Edge;
    let (Some(term), true) = (term, fast) else {
        for (o, p) in out.iter_mut().zip(points) {
            *o = k.sample64(std::array::from_fn(|a| p.axis(a)));
        }
        return;
    };
    let prm = Params {
        seed: k.seed,
        jitter: k.jitter,
        term,
        gap_base: (2.0f32 - 0.5) - 0.5 * k.jitter,
        need2: k.needs_f2(),
        dims: D,
    };
    let mut c = Box::new(Chunk {
        contrib: [[0; CHUNK]; 9],
        frac: [[0.0; CHUNK]; 3],
        d1: [0.0; CHUNK],
        d2: [0.0; CHUNK],
        h1: [0; CHUNK],
        flag: [0.0; CHUNK],
    });
    let n = out.len().min(points.len());
    let want_value = k.output == CellularReturn::Value;
    for (pts, o) in points[..n].chunks(CHUNK).zip(out[..n].chunks_mut(CHUNK)) {
        for (i, p) in pts.iter().enumerate() {
            c.flag[i] = 0.0;
            for a in 0..D {
                let q = p.axis(a) * k.freq;
                match split_q(q) {
                    Some((cell, f)) if q.abs() < LIMIT => {
                        c.frac[a][i] = f;
                        for kk in 0..3 {
                            let w = k.period.wrap(a, cell.wrapping_add(kk as i32 - 1));
                            c.contrib[a * 3 + kk][i] = (w as u32).wrapping_mul(AXIS_MUL[a]) as i32;
                        }
                    }
                    _ => c.flag[i] = 1.0,
                }
            }
        }
        // SAFETY: every array of the chunk holds CHUNK values and the
        // kernel reads and writes whole vectors below CHUNK.
        unsafe { chunk_entry(level, &prm, &mut c) };
        for (i, (o, p)) in o.iter_mut().zip(pts).enumerate() {
            *o = if c.flag[i] != 0.0 {
                k.sample64(std::array::from_fn(|a| p.axis(a)))
            } else {
                let v = if want_value {
                    cell_value(c.h1[i] as u32)
                } else {
                    0.0
                };
                finish_value(k.metric, k.output, c.d1[i], c.d2[i], v)
            };
        }
    }
}

super::entry!(
    /// Dispatches [`chunk`] at `level`.
    ///
    /// # Safety
    /// As [`chunk`].
    fn chunk_entry = chunk(p: &Params, c: &mut Chunk)
);

/// `lowbias32` lane by lane.
#[inline(always)]
unsafe fn lowbias<B: Backend>(h: B::I) -> B::I {
    // SAFETY: the caller's level.
    unsafe {
        let h = B::ixor(h, B::srl::<16>(h));
        let h = B::imul(h, B::isplat(0x7FEB_352D));
        let h = B::ixor(h, B::srl::<15>(h));
        let h = B::imul(h, B::isplat(0x846C_A68Bu32 as i32));
        B::ixor(h, B::srl::<16>(h))
    }
}

/// The vector loop over one chunk (see the module docs).
///
/// # Safety
/// The CPU supports `B`'s level (the dispatcher checks).
unsafe fn chunk<B: Backend>(p: &Params, c: &mut Chunk) {
    // SAFETY: every load and store covers `LANES` values at `base < CHUNK`,
    // `CHUNK` a multiple of `LANES`.
    unsafe {
        let lanes = B::LANES;
        let one = B::splat(1.0);
        let half = B::splat(0.5);
        let inv = B::splat(1.0 / 65536.0);
        let jit = B::splat(p.jitter);
        let low = B::isplat(0xFFFF);
        let salt = B::isplat(0x68E3_1DA4);
        let ks = [B::splat(-1.0), B::splat(0.0), B::splat(1.0)];
        let term = |d: B::F| match p.term {
            0 => B::mul(d, d),
            1 | 2 => B::abs(d),
            _ => B::add(B::mul(d, d), B::abs(d)),
        };
        let combine = |a: B::F, b: B::F| {
            if p.term == 2 {
                B::select(B::ge(a, b), a, b)
            } else {
                B::add(a, b)
            }
        };
        let d3 = p.dims == 3;
        let cells = if d3 { 27 } else { 9 };
        let mut base = 0;
        while base < CHUNK {
            let f = [
                B::load(c.frac[0].as_ptr().add(base)),
                B::load(c.frac[1].as_ptr().add(base)),
                B::load(c.frac[2].as_ptr().add(base)),
            ];
            let mut d1 = B::splat(f32::INFINITY);
            let mut d2 = d1;
            let mut h1 = B::isplat(0);
            for idx in 0..cells {
                let k = [idx % 3, idx / 3 % 3, idx / 9];
                let mut h = B::isplat(p.seed as i32);
                for (a, &ka) in k.iter().enumerate().take(p.dims) {
                    h = B::ixor(h, B::iload(c.contrib[a * 3 + ka].as_ptr().add(base)));
                }
                let h = lowbias::<B>(h);
                let field = |w: B::I, hi: bool| {
                    let bits = if hi { B::srl::<16>(w) } else { B::iand(w, low) };
                    let u = B::mul(B::itof(bits), inv);
                    B::add(B::mul(B::sub(u, half), jit), half)
                };
                let delta = |a: usize, o: B::F| B::sub(f[a], B::add(ks[k[a]], o));
                let t0 = term(delta(0, field(h, false)));
                let mut rest = term(delta(1, field(h, true)));
                if d3 {
                    let h2 = lowbias::<B>(B::ixor(h, salt));
                    rest = combine(rest, term(delta(2, field(h2, false))));
                }
                let d = combine(t0, rest);
                let g1 = B::ge(d, d1);
                let second = B::select(B::ge(d, d2), d2, d);
                d2 = B::select(g1, second, d1);
                h1 = B::iselect(g1, h1, h);
                d1 = B::select(g1, d1, d);
            }
            // The shell-2 bound, as `margin_to_faces` and `shell_gap` form it.
            let mut m = B::splat(f32::INFINITY);
            for fa in f.iter().take(p.dims) {
                let e = B::sub(one, *fa);
                let e = B::select(B::ge(e, *fa), *fa, e);
                m = B::select(B::ge(e, m), m, e);
            }
            let gap = B::sub(B::add(B::splat(p.gap_base), m), B::splat(MARGIN));
            let need = if p.need2 { d2 } else { d1 };
            let fine = B::ge(term(gap), need);
            let old = B::load(c.flag.as_ptr().add(base));
            let flag = B::select(fine, old, one);
            B::store(c.d1.as_mut_ptr().add(base), d1);
            B::store(c.d2.as_mut_ptr().add(base), d2);
            B::istore(c.h1.as_mut_ptr().add(base), h1);
            B::store(c.flag.as_mut_ptr().add(base), flag);
            base += lanes;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Period;
    use crate::noise::cellular::{Cellular, CellularParams};
    use crate::seed::Seed;
    use glam::{DVec2, DVec3};
    use proptest::prelude::*;

    fn check<const D: usize, P: Point>(k: &CellKernel<D>, pts: &[P]) {
        let want: Vec<u32> = pts
            .iter()
            .map(|p| k.sample64(std::array::from_fn(|a| p.axis(a))).to_bits())
            .collect();
        for level in crate::simd::tested_levels() {
            let mut out = vec![f32::NAN; pts.len()];
            points_at(k, level, pts, &mut out);
            let got: Vec<u32> = out.iter().map(|x| x.to_bits()).collect();
            assert_eq!(got, want, "{level:?}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]
        #[test]
        fn points_are_bit_identical(
            seed in 0u64..1000, period in prop_oneof![Just(0u32), 1u32..9],
            jitter in prop_oneof![Just(0.0f32), Just(1.0f32), 0.0f32..1.0],
            m in 0usize..6, out in 0usize..9, freq in prop_oneof![Just(1.0f64), 0.01f64..5.0],
            raw in proptest::collection::vec((-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3), 0..150),
            special in proptest::bool::weighted(0.2),
        ) {
            let metric = [Metric::Euclidean, Metric::EuclideanSquared, Metric::Manhattan, Metric::Chebyshev, Metric::Hybrid, Metric::Minkowski(2.5)][m];
            let mut output = CellularReturn::ALL[out];
            if output == CellularReturn::Edge && !metric.is_euclidean() {
                output = CellularReturn::F2;
            }
            let k2 = *Cellular::<2>::new(CellularParams { seed: Seed(seed), frequency: freq, period: Period::splat(period), jitter, metric, output }).unwrap().kernel();
            let k3 = *Cellular::<3>::new(CellularParams { seed: Seed(seed), frequency: freq, period: Period::splat(period), jitter, metric, output }).unwrap().kernel();
            let mut p2: Vec<DVec2> = raw.iter().map(|r| DVec2::new(r.0, r.1)).collect();
            let mut p3: Vec<DVec3> = raw.iter().map(|r| DVec3::new(r.0, r.1, r.2)).collect();
            if special && !p2.is_empty() {
                p2[0].x = f64::NAN;
                p3[0].z = f64::INFINITY;
                let l = p2.len() - 1;
                p2[l].y = 3e9;
                p3[l].x = -0.0;
            }
            check(&k2, &p2);
            check(&k3, &p3);
        }
    }
}
