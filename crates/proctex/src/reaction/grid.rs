//! The periodic simulation grid: the isotropic 9-point Laplacian with
//! wrap-around neighbours and a parallel explicit-Euler stepper for
//! two-species systems.
//!
//! The Laplacian at texel `(x, y)` (unit spacing, indices mod the size):
//!
//! ```text
//!   L c = ( 4 (N + S + E + W) + (NE + NW + SE + SW) - 20 C ) / 6
//! ```
//!
//! second-order accurate and more isotropic than the 5-point stencil (spot
//! patterns show no preferred axis). Its eigenvalues lie in
//! `[-16/3, 0]` ([`LAPLACIAN_MIN_EIGENVALUE`]), giving the diffusion bound
//! `dt * D <= 3/8` of [`super`].

use super::ReactionError;
use rayon::prelude::*;

/// The most negative eigenvalue of the 9-point Laplacian (checkerboard
/// mode): `(-20 - 16 + 4) / 6 = -16/3`.
pub const LAPLACIAN_MIN_EIGENVALUE: f64 = -16.0 / 3.0;

/// The diffusion stability limit `dt * max(D) <= 2 / |lambda_min| = 3/8`.
pub const DIFFUSION_LIMIT: f64 = 2.0 / (16.0 / 3.0);

/// Steps between divergence checks (and progress reports).
pub const CHECK_EVERY: u32 = 256;

/// Largest grid side.
pub const MAX_SIDE: usize = 4096;

/// The 9-point Laplacian at column `x` of the middle row, given the three
/// rows (above, same, below; already wrapped) and the wrapped columns.
#[inline(always)]
fn lap(rows: [&[f32]; 3], xm: usize, x: usize, xp: usize) -> f32 {
    let [n, c, s] = rows;
    let edge = n[x] + s[x] + c[xm] + c[xp];
    let corner = n[xm] + n[xp] + s[xm] + s[xp];
    (4.0 * edge + corner - 20.0 * c[x]) * (1.0 / 6.0)
}

/// The three rows around `y` of a periodic row-major grid.
#[inline(always)]
fn rows_of(c: &[f32], w: usize, h: usize, y: usize) -> [&[f32]; 3] {
    let row = |r: usize| &c[r * w..(r + 1) * w];
    [row((y + h - 1) % h), row(y), row((y + 1) % h)]
}

/// The 9-point Laplacian from the nine values around a cell (north row
/// left/centre/right, centre row, south row): the sums of [`lap`], in its
/// order.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn lap9(nl: f32, nc: f32, nr: f32, cl: f32, cc: f32, cr: f32, sl: f32, sc: f32, sr: f32) -> f32 {
    let edge = nc + sc + cl + cr;
    let corner = nl + nr + sl + sr;
    (4.0 * edge + corner - 20.0 * cc) * (1.0 / 6.0)
}

/// One row of one step: the reference form, every column through the
/// wrapped neighbour indices (used for narrow grids and in tests).
#[inline(always)]
fn row_wrapped<F>(pa: [&[f32]; 3], pb: [&[f32]; 3], ra: &mut [f32], rb: &mut [f32], y: usize, f: &F)
where
    F: Fn(f32, f32, f32, f32, usize, usize) -> (f32, f32),
{
    let w = ra.len();
    for x in 0..w {
        let xm = if x == 0 { w - 1 } else { x - 1 };
        let xp = if x + 1 == w { 0 } else { x + 1 };
        cell(pa, pb, ra, rb, (xm, x, xp), y, f);
    }
}

/// Cell `x` of one step, its row neighbours at columns `xm` and `xp`.
#[inline(always)]
fn cell<F>(
    pa: [&[f32]; 3],
    pb: [&[f32]; 3],
    ra: &mut [f32],
    rb: &mut [f32],
    (xm, x, xp): (usize, usize, usize),
    y: usize,
    f: &F,
) where
    F: Fn(f32, f32, f32, f32, usize, usize) -> (f32, f32),
{
    let (va, vb) = f(
        pa[1][x],
        pb[1][x],
        lap(pa, xm, x, xp),
        lap(pb, xm, x, xp),
        x,
        y,
    );
    ra[x] = va;
    rb[x] = vb;
}

/// One row of one step: the two wrapped edge columns as in
/// [`row_wrapped`], the interior as straight slices with no index
/// arithmetic, which the compiler vectorises (same operations per cell, so
/// the same bits).
#[inline(always)]
fn row_split<F>(pa: [&[f32]; 3], pb: [&[f32]; 3], ra: &mut [f32], rb: &mut [f32], y: usize, f: &F)
where
    F: Fn(f32, f32, f32, f32, usize, usize) -> (f32, f32),
{
    let w = ra.len();
    if w < 3 {
        return row_wrapped(pa, pb, ra, rb, y, f);
    }
    for (x, xm, xp) in [(0, w - 1, 1), (w - 1, w - 2, 0)] {
        cell(pa, pb, ra, rb, (xm, x, xp), y, f);
    }
    let n = w - 2;
    fn split(r: &[f32], n: usize) -> [&[f32]; 3] {
        [&r[..n], &r[1..n + 1], &r[2..n + 2]]
    }
    let [[anl, anc, anr], [acl, acc, acr], [asl, asc, asr]] = pa.map(|r| split(r, n));
    let [[bnl, bnc, bnr], [bcl, bcc, bcr], [bsl, bsc, bsr]] = pb.map(|r| split(r, n));
    let (oa, ob) = (&mut ra[1..n + 1], &mut rb[1..n + 1]);
    for i in 0..n {
        let la = lap9(
            anl[i], anc[i], anr[i], acl[i], acc[i], acr[i], asl[i], asc[i], asr[i],
        );
        let lb = lap9(
            bnl[i], bnc[i], bnr[i], bcl[i], bcc[i], bcr[i], bsl[i], bsc[i], bsr[i],
        );
        let (va, vb) = f(acc[i], bcc[i], la, lb, i + 1, y);
        oa[i] = va;
        ob[i] = vb;
    }
}

crate::simd::multiversion!(
    /// One row of one step at SIMD `level` (all levels give the same bits:
    /// IEEE operations per lane, no FMA contraction in Rust).
    fn step_row[F] = row_split(
        pa: [&[f32]; 3],
        pb: [&[f32]; 3],
        ra: &mut [f32],
        rb: &mut [f32],
        y: usize,
        f: &F,
    ) where [F: Fn(f32, f32, f32, f32, usize, usize) -> (f32, f32)]
);

/// Two species on a periodic `width x height` grid.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Grid width.
    pub width: usize,
    /// Grid height.
    pub height: usize,
    /// First species, row-major.
    pub a: Vec<f32>,
    /// Second species, row-major.
    pub b: Vec<f32>,
}

impl State {
    /// Runs `steps` explicit-Euler steps. `f(a, b, lap_a, lap_b, x, y)`
    /// returns the new `(a, b)` of one cell. Rows are updated in parallel
    /// from the previous state only, so the result does not depend on the
    /// thread count. `progress(done)` is called every [`CHECK_EVERY`] steps
    /// and at the end.
    ///
    /// # Errors
    /// [`ReactionError::Diverged`] when a value leaves `[-1e6, 1e6]` (or is
    /// NaN) at a check.
    pub fn run<F>(
        &mut self,
        steps: u32,
        f: F,
        progress: &(dyn Fn(u32) + Sync),
    ) -> Result<(), ReactionError>
    where
        F: Fn(f32, f32, f32, f32, usize, usize) -> (f32, f32) + Sync,
    {
        let (w, h) = (self.width, self.height);
        let mut na = vec![0.0f32; w * h];
        let mut nb = vec![0.0f32; w * h];
        // Bands of whole rows, a few per worker (work stealing evens out a
        // descheduled worker); each row reads the previous state only.
        let per = h.div_ceil(4 * rayon::current_num_threads().max(1)).max(1);
        let level = crate::simd::active();
        for step in 0..steps {
            let (a, b) = (&self.a, &self.b);
            na.par_chunks_mut(per * w)
                .zip(nb.par_chunks_mut(per * w))
                .enumerate()
                .for_each(|(band, (ba, bb))| {
                    for (k, (ra, rb)) in ba.chunks_mut(w).zip(bb.chunks_mut(w)).enumerate() {
                        let y = band * per + k;
                        let (pa, pb) = (rows_of(a, w, h, y), rows_of(b, w, h, y));
                        step_row(level, pa, pb, ra, rb, y, &f);
                    }
                });
            std::mem::swap(&mut self.a, &mut na);
            std::mem::swap(&mut self.b, &mut nb);
            let done = step + 1;
            if done % CHECK_EVERY == 0 || done == steps {
                let ok = |v: &Vec<f32>| v.par_iter().all(|x| x.abs() <= 1e6);
                if !(ok(&self.a) && ok(&self.b)) {
                    return Err(ReactionError::Diverged { step: done });
                }
                progress(done);
            }
        }
        Ok(())
    }
}

/// Validates a grid size.
pub(crate) fn check_size(width: usize, height: usize) -> Result<(), ReactionError> {
    super::SIDE.check("width", width as f64)?;
    Ok(super::SIDE.check("height", height as f64)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lap_at(c: &[f32], w: usize, h: usize, x: usize, y: usize) -> f32 {
        lap(rows_of(c, w, h, y), (x + w - 1) % w, x, (x + 1) % w)
    }

    #[test]
    fn laplacian_of_quadratic_and_checkerboard() {
        // x^2 + y^2 has Laplacian 4 (away from the wrap).
        let (w, h) = (9usize, 9usize);
        let c: Vec<f32> = (0..w * h)
            .map(|i| ((i % w).pow(2) + (i / w).pow(2)) as f32)
            .collect();
        assert_eq!(lap_at(&c, w, h, 4, 4), 4.0);
        // The checkerboard is the eigenvector of the most negative eigenvalue.
        let (w, h) = (8, 8);
        let c: Vec<f32> = (0..w * h)
            .map(|i| if (i % w + i / w) % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let l = lap_at(&c, w, h, 3, 5) / c[5 * w + 3];
        assert!((l as f64 - LAPLACIAN_MIN_EIGENVALUE).abs() < 1e-6, "{l}");
        // Periodic: a constant has zero Laplacian at the corners too.
        assert_eq!(lap_at(&vec![2.5; 64], 8, 8, 0, 7), 0.0);
    }

    #[test]
    fn pure_diffusion_conserves_mass_and_stays_bounded_at_the_limit() {
        let (w, h) = (16, 12);
        let a: Vec<f32> = (0..w * h)
            .map(|i| if (i % w + i / w) % 2 == 0 { 1.0 } else { 0.0 })
            .collect();
        let mut s = State {
            width: w,
            height: h,
            a: a.clone(),
            b: a,
        };
        let d = DIFFUSION_LIMIT as f32;
        s.run(50, |a, b, la, lb, _, _| (a + d * la, b + 0.1 * lb), &|_| {})
            .unwrap();
        let mass: f64 = s.a.iter().map(|&v| v as f64).sum();
        assert!((mass - (w * h / 2) as f64).abs() < 1e-2, "{mass}");
        assert!(s.a.iter().all(|v| (-1e-3..=1.001).contains(v)));
        // Beyond the limit the checkerboard mode grows and the guard trips.
        let a: Vec<f32> = (0..w * h)
            .map(|i| if (i % w + i / w) % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let mut s = State {
            width: w,
            height: h,
            a: a.clone(),
            b: a,
        };
        let d = 1.5 * DIFFUSION_LIMIT as f32;
        let e = s
            .run(2000, |a, b, la, _, _, _| (a + d * la, b), &|_| {})
            .unwrap_err();
        assert!(matches!(e, ReactionError::Diverged { .. }), "{e}");
    }

    /// The banded, split-row stepper at every SIMD level gives the same bits
    /// as the reference (every cell through wrapped indices), including
    /// narrow grids and position-dependent updates.
    #[test]
    fn stepper_equals_the_wrapped_reference_bit_for_bit() {
        let upd = |a: f32, b: f32, la: f32, lb: f32, x: usize, y: usize| {
            let r = a * b * b;
            (
                a + 0.9 * (0.2 * la - r + 0.035 * (1.0 - a)),
                (b + 0.9 * (0.1 * lb + r - 0.1 * b) + 1e-3 * ((x * 3 + y) % 5) as f32).max(0.0),
            )
        };
        for (w, h) in [(3, 3), (1, 4), (2, 5), (17, 9), (64, 7)] {
            let init = |k: u32| -> Vec<f32> {
                (0..w * h)
                    .map(|i| {
                        (((i as u32).wrapping_mul(2_654_435_761) ^ k) >> 8) as f32
                            / (1 << 24) as f32
                    })
                    .collect()
            };
            let (a0, b0) = (init(1), init(2));
            // Reference: 5 steps of the wrapped form.
            let (mut a, mut b) = (a0.clone(), b0.clone());
            for _ in 0..5 {
                let (mut na, mut nb) = (vec![0.0; w * h], vec![0.0; w * h]);
                for y in 0..h {
                    let (pa, pb) = (rows_of(&a, w, h, y), rows_of(&b, w, h, y));
                    row_wrapped(
                        pa,
                        pb,
                        &mut na[y * w..(y + 1) * w],
                        &mut nb[y * w..(y + 1) * w],
                        y,
                        &upd,
                    );
                }
                (a, b) = (na, nb);
            }
            for level in crate::simd::tested_levels() {
                let (pa, pb) = (rows_of(&a0, w, h, 1 % h), rows_of(&b0, w, h, 1 % h));
                let (mut ra, mut rb) = (vec![0.0; w], vec![0.0; w]);
                let (mut qa, mut qb) = (vec![0.0; w], vec![0.0; w]);
                step_row(level, pa, pb, &mut ra, &mut rb, 1 % h, &upd);
                row_wrapped(pa, pb, &mut qa, &mut qb, 1 % h, &upd);
                assert_eq!(
                    ra.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    qa.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    "{level:?} {w}x{h}"
                );
                assert_eq!(
                    rb.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    qb.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    "{level:?} {w}x{h}"
                );
            }
            for threads in [1, 3] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let mut s = State {
                    width: w,
                    height: h,
                    a: a0.clone(),
                    b: b0.clone(),
                };
                pool.install(|| s.run(5, upd, &|_| {})).unwrap();
                assert!(
                    s.a.iter().zip(&a).all(|(p, q)| p.to_bits() == q.to_bits()),
                    "{w}x{h} a"
                );
                assert!(
                    s.b.iter().zip(&b).all(|(p, q)| p.to_bits() == q.to_bits()),
                    "{w}x{h} b"
                );
            }
        }
    }
}
