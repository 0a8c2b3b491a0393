//! The scalar reference of cellular noise: feature points, the exact
//! nearest-two search, the edge distance and the outputs with their
//! gradients. The SIMD row kernel (`crate::simd::cellular_rows`) performs
//! the same IEEE operations in the same order and falls back to this code
//! for every sample it does not handle.
//!
//! # Arithmetic (shared with the SIMD kernel)
//! A point splits into a cell `c` and a fraction `f` in `[0, 1)^D`. The
//! cell `c + k` (offset `k`) has its feature point at `k_a + o_a` per axis,
//! relative to `c`, with `o_a = (u_a - 0.5) * jitter + 0.5` and `u_a` a
//! 16-bit field of the cell's hash divided by 65536; the difference vector
//! is `delta_a = f_a - ((k_a as f32) + o_a)`. A metric's raw distance is
//! `combine(term(delta_0), rest)` with `rest` the left fold of
//! `combine(term(delta_1), term(delta_2), ...)`; the finished distance
//! applies `sqrt` (Euclidean) or `powf(1 / p)` (Minkowski) once, to F1 and
//! F2 only (both are monotone, so the raw order is the distance order).
//!
//! # Search order and ties
//! First the `3^D` block of offsets in `-1..=1` (axis 0 fastest), then
//! shells of Chebyshev radius `r = 2, 3, ...` (offsets with `max |k_a| =
//! r`, same order) while a shell could still hold a closer point. A point
//! replaces F1 only when strictly closer, so ties go to the first in that
//! order.

use super::{CellularReturn, Metric};
use crate::hash::{hash_cell, lowbias32, to_signed_unit};
use crate::lattice::{Cell, Period};

/// Salt of the second hash (feature coordinates of axes 2 and 3).
const SALT_ZW: u32 = 0x68E3_1DA4;
/// Salt of a cell's random value.
const SALT_VALUE: u32 = 0xB529_7A4D;
/// Safety margin of the shell bound, in cells: far larger than any f32
/// rounding of distances below 8 cells, so a skipped shell never held a
/// point that would change the result.
pub(crate) const MARGIN: f32 = 1.0 / 1024.0;

/// Everything a cellular noise's value depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CellKernel<const D: usize> {
    /// The seed hashed to 32 bits.
    pub seed: u32,
    /// Cells per field unit.
    pub freq: f64,
    /// The same in f32 (f32 entry, gradient scale).
    pub freq32: f32,
    /// Periods per axis (0 = none).
    pub period: Period<D>,
    /// Feature point jitter in `[0, 1]`.
    pub jitter: f32,
    /// Distance metric.
    pub metric: Metric,
    /// What the noise returns.
    pub output: CellularReturn,
}

/// The two nearest feature points of a sample (raw metric distances).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Found<const D: usize> {
    /// Raw distance of the nearest point.
    pub d1: f32,
    /// Raw distance of the second nearest.
    pub d2: f32,
    /// Offset of the nearest point's cell from the sample's cell.
    pub k1: [i32; D],
    /// Hash of the nearest point's (wrapped) cell.
    pub h1: u32,
    /// `f - feature` of the nearest point (cell units).
    pub delta1: [f32; D],
    /// Offset of the second nearest point's cell.
    pub k2: [i32; D],
    /// `f - feature` of the second nearest.
    pub delta2: [f32; D],
}

/// The 16-bit uniform fields of a cell hash, as offsets in `[0, 1)`.
#[inline(always)]
pub(crate) fn unit_fields<const D: usize>(h: u32) -> [f32; D] {
    let h2 = if D > 2 { lowbias32(h ^ SALT_ZW) } else { 0 };
    std::array::from_fn(|a| {
        let w = if a < 2 { h } else { h2 };
        let bits = if a % 2 == 0 { w & 0xFFFF } else { w >> 16 };
        bits as f32 * (1.0 / 65536.0)
    })
}

/// The random value of a cell, uniform in `[-1, 1]`.
#[inline(always)]
pub(crate) fn cell_value(h: u32) -> f32 {
    to_signed_unit(lowbias32(h ^ SALT_VALUE))
}

/// The feature offset inside its cell for a uniform field `u`.
#[inline(always)]
pub(crate) fn offset(u: f32, jitter: f32) -> f32 {
    (u - 0.5) * jitter + 0.5
}

impl Metric {
    /// The per-axis term of a difference `d`.
    #[inline(always)]
    pub(crate) fn term(self, d: f32) -> f32 {
        match self {
            Metric::Euclidean | Metric::EuclideanSquared => d * d,
            Metric::Manhattan | Metric::Chebyshev => d.abs(),
            Metric::Minkowski(p) => d.abs().powf(p),
            Metric::Hybrid => d * d + d.abs(),
        }
    }

    /// How terms combine (`max` for Chebyshev, `+` otherwise).
    #[inline(always)]
    pub(crate) fn combine(self, a: f32, b: f32) -> f32 {
        match self {
            Metric::Chebyshev => {
                if a >= b {
                    a
                } else {
                    b
                }
            }
            _ => a + b,
        }
    }

    /// The raw distance of a difference vector (see the module docs for the
    /// association).
    #[inline(always)]
    pub(crate) fn raw<const D: usize>(self, delta: &[f32; D]) -> f32 {
        let mut rest = self.term(delta[1]);
        for &d in &delta[2..] {
            rest = self.combine(rest, self.term(d));
        }
        self.combine(self.term(delta[0]), rest)
    }

    /// The distance from a raw distance.
    #[inline(always)]
    pub(crate) fn finish(self, raw: f32) -> f32 {
        match self {
            Metric::Euclidean => raw.sqrt(),
            Metric::Minkowski(p) => raw.powf(1.0 / p),
            _ => raw,
        }
    }

    /// The gradient of the finished distance `dist` with respect to the
    /// sample, at difference vector `delta` (cell units).
    pub(crate) fn gradient<const D: usize>(self, delta: &[f32; D], dist: f32) -> [f32; D] {
        let sign = |d: f32| {
            if d > 0.0 {
                1.0
            } else if d < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        match self {
            Metric::Euclidean => {
                if dist > 0.0 {
                    delta.map(|d| d / dist)
                } else {
                    [0.0; D]
                }
            }
            Metric::EuclideanSquared => delta.map(|d| 2.0 * d),
            Metric::Manhattan => delta.map(sign),
            Metric::Chebyshev => {
                let mut g = [0.0; D];
                let mut best = 0;
                for a in 1..D {
                    if delta[a].abs() > delta[best].abs() {
                        best = a;
                    }
                }
                g[best] = sign(delta[best]);
                g
            }
            Metric::Minkowski(p) => {
                if dist > 0.0 {
                    let s = dist.powf(1.0 - p);
                    delta.map(|d| sign(d) * d.abs().powf(p - 1.0) * s)
                } else {
                    [0.0; D]
                }
            }
            Metric::Hybrid => delta.map(|d| 2.0 * d + sign(d)),
        }
    }

    /// The raw distance of the vector with one axis `l` and the others 0
    /// (the nearest a point in a shell can be).
    #[inline(always)]
    pub(crate) fn axis_raw(self, l: f32) -> f32 {
        self.term(l)
    }
}

/// The smallest `min(f_a, 1 - f_a)` over the axes.
#[inline(always)]
pub(crate) fn margin_to_faces<const D: usize>(frac: &[f32; D]) -> f32 {
    let mut m = f32::INFINITY;
    for &f in frac {
        let e = if f <= 1.0 - f { f } else { 1.0 - f };
        if e < m {
            m = e;
        }
    }
    m
}

/// The per-axis gap lower bound of shell `r` minus the margin: every point
/// of a cell with `max |k_a| = r` is at least this far on some axis.
#[inline(always)]
pub(crate) fn shell_gap(r: i32, jitter: f32, m: f32) -> f32 {
    (((r as f32 - 0.5) - 0.5 * jitter) + m) - MARGIN
}

/// Calls `visit(k)` for every offset of Chebyshev radius exactly `r`, axis
/// 0 fastest (`r = 1` with the centre gives the `3^D` block).
#[inline(always)]
pub(crate) fn for_shell<const D: usize>(r: i32, block: bool, mut visit: impl FnMut([i32; D])) {
    let side = (2 * r + 1) as usize;
    let total = side.pow(D as u32);
    for idx in 0..total {
        let mut k = [0i32; D];
        let mut rem = idx;
        let mut on_shell = false;
        for ka in k.iter_mut() {
            *ka = (rem % side) as i32 - r;
            rem /= side;
            on_shell |= ka.abs() == r;
        }
        if block || on_shell {
            visit(k);
        }
    }
}

impl<const D: usize> CellKernel<D> {
    /// The hash of the cell at offset `k` from `cell` (wrapped by the
    /// period).
    #[inline(always)]
    pub(crate) fn hash(&self, cell: &[i32; D], k: &[i32; D]) -> u32 {
        let c: [i32; D] = std::array::from_fn(|a| self.period.wrap(a, cell[a].wrapping_add(k[a])));
        hash_cell(self.seed, c)
    }

    /// `f - feature` for the cell at offset `k` with hash `h`.
    #[inline(always)]
    pub(crate) fn delta(&self, frac: &[f32; D], k: &[i32; D], h: u32) -> [f32; D] {
        let u = unit_fields::<D>(h);
        std::array::from_fn(|a| frac[a] - ((k[a] as f32) + offset(u[a], self.jitter)))
    }

    /// Whether the output needs F2 (else only the nearest point).
    pub(crate) fn needs_f2(&self) -> bool {
        !matches!(
            self.output,
            CellularReturn::F1 | CellularReturn::Value | CellularReturn::Edge
        )
    }

    /// Updates the nearest two with the cell at offset `k`.
    #[inline(always)]
    fn consider(&self, f: &mut Found<D>, cell: &[i32; D], frac: &[f32; D], k: [i32; D]) {
        let h = self.hash(cell, &k);
        let delta = self.delta(frac, &k, h);
        let d = self.metric.raw(&delta);
        if d < f.d1 {
            f.d2 = f.d1;
            f.k2 = f.k1;
            f.delta2 = f.delta1;
            f.d1 = d;
            f.k1 = k;
            f.h1 = h;
            f.delta1 = delta;
        } else if d < f.d2 {
            f.d2 = d;
            f.k2 = k;
            f.delta2 = delta;
        }
    }

    /// The two nearest points of a sample (exact: see the module docs).
    pub(crate) fn search(&self, cell: &[i32; D], frac: &[f32; D]) -> Found<D> {
        let mut f = Found {
            d1: f32::INFINITY,
            d2: f32::INFINITY,
            k1: [0; D],
            h1: 0,
            delta1: [0.0; D],
            k2: [0; D],
            delta2: [0.0; D],
        };
        for_shell(1, true, |k| self.consider(&mut f, cell, frac, k));
        let m = margin_to_faces(frac);
        let need2 = self.needs_f2();
        for r in 2.. {
            let need = if need2 { f.d2 } else { f.d1 };
            if self.metric.axis_raw(shell_gap(r, self.jitter, m)) >= need {
                break;
            }
            for_shell(r, false, |k| self.consider(&mut f, cell, frac, k));
        }
        f
    }

    /// Updates the edge distance `e` (and its gradient) with the bisector
    /// between the nearest point and the cell at offset `k`.
    #[inline(always)]
    fn consider_edge(
        &self,
        e: &mut (f32, [f32; D]),
        near: &Found<D>,
        cell: &[i32; D],
        frac: &[f32; D],
        k: [i32; D],
    ) {
        if k == near.k1 {
            return;
        }
        let h = self.hash(cell, &k);
        let dk = self.delta(frac, &k, h);
        // w = x1 - xk; the bisector distance (|p-xk|^2 - |p-x1|^2) / (2|w|)
        // as w . (dk + d1) / (2|w|), free of the squares' cancellation.
        let w: [f32; D] = std::array::from_fn(|a| dk[a] - near.delta1[a]);
        let (mut ww, mut num) = (0.0f32, 0.0f32);
        for a in 0..D {
            ww += w[a] * w[a];
            num += w[a] * (dk[a] + near.delta1[a]);
        }
        let len = ww.sqrt();
        if len > 0.0 {
            let ek = num / (2.0 * len);
            if ek < e.0 {
                *e = (ek, w.map(|x| x / len));
            }
        }
    }

    /// The Euclidean distance (cell units) from the sample to the nearest
    /// Voronoi edge, i.e. to the closest bisector between the nearest point
    /// and any other, with its gradient (cell units).
    pub(crate) fn edge(
        &self,
        cell: &[i32; D],
        frac: &[f32; D],
        near: &Found<D>,
    ) -> (f32, [f32; D]) {
        let d1 = near.d1.sqrt();
        let mut e = (f32::INFINITY, [0.0f32; D]);
        for_shell(1, true, |k| self.consider_edge(&mut e, near, cell, frac, k));
        let m = margin_to_faces(frac);
        for r in 2.. {
            // A point at distance d_k has its bisector at least
            // (d_k - d1) / 2 away, so only d_k < d1 + 2e can improve e.
            if shell_gap(r, self.jitter, m) >= d1 + 2.0 * e.0 {
                break;
            }
            for_shell(r, false, |k| {
                self.consider_edge(&mut e, near, cell, frac, k)
            });
        }
        if e.0.is_finite() {
            // Rounding can give -0.0 or a tiny negative on an edge: +0.0 there.
            (if e.0 > 0.0 { e.0 } else { 0.0 }, e.1)
        } else {
            (0.0, [0.0; D])
        }
    }

    /// Value and cell-unit gradient on one split point.
    pub(crate) fn eval(&self, cell: &[i32; D], frac: &[f32; D]) -> (f32, [f32; D]) {
        let near = self.search(cell, frac);
        if self.output == CellularReturn::Edge {
            return self.edge(cell, frac, &near);
        }
        let v = output_value(self.metric, self.output, near.d1, near.d2, near.h1);
        let g = output_gradient(self.metric, self.output, &near);
        (v, g)
    }

    /// Value and field-unit gradient at an f64 point.
    pub(crate) fn grad64(&self, p: [f64; D]) -> (f32, [f32; D]) {
        let q = p.map(|x| x * self.freq);
        if !q.iter().all(|x| x.is_finite()) {
            return (0.0, [0.0; D]);
        }
        let c = Cell::from_f64(q);
        let (v, g) = self.eval(&c.cell, &c.frac);
        (v, g.map(|x| x * self.freq32))
    }

    /// Value and field-unit gradient at an f32 point.
    pub(crate) fn grad32(&self, p: [f32; D]) -> (f32, [f32; D]) {
        let q = p.map(|x| x * self.freq32);
        if !q.iter().all(|x| x.is_finite()) {
            return (0.0, [0.0; D]);
        }
        let c = Cell::from_f32(q);
        let (v, g) = self.eval(&c.cell, &c.frac);
        (v, g.map(|x| x * self.freq32))
    }

    /// The value at an f64 point (no gradient work).
    pub(crate) fn sample64(&self, p: [f64; D]) -> f32 {
        let q = p.map(|x| x * self.freq);
        if !q.iter().all(|x| x.is_finite()) {
            return 0.0;
        }
        let c = Cell::from_f64(q);
        self.value_at(&c.cell, &c.frac)
    }

    /// The value at an f32 point.
    pub(crate) fn sample32(&self, p: [f32; D]) -> f32 {
        let q = p.map(|x| x * self.freq32);
        if !q.iter().all(|x| x.is_finite()) {
            return 0.0;
        }
        let c = Cell::from_f32(q);
        self.value_at(&c.cell, &c.frac)
    }

    /// The value on one split point.
    #[inline]
    pub(crate) fn value_at(&self, cell: &[i32; D], frac: &[f32; D]) -> f32 {
        let near = self.search(cell, frac);
        if self.output == CellularReturn::Edge {
            return self.edge(cell, frac, &near).0;
        }
        output_value(self.metric, self.output, near.d1, near.d2, near.h1)
    }
}

/// An output from the raw nearest distances and the nearest cell's hash
/// (shared by the reference and the SIMD kernel's finishing pass).
#[inline(always)]
pub(crate) fn output_value(metric: Metric, out: CellularReturn, r1: f32, r2: f32, h1: u32) -> f32 {
    if out == CellularReturn::Value {
        return cell_value(h1);
    }
    finish_value(metric, out, r1, r2, cell_value(h1))
}

/// [`output_value`] with the nearest cell's value already computed.
#[inline(always)]
pub(crate) fn finish_value(metric: Metric, out: CellularReturn, r1: f32, r2: f32, v1: f32) -> f32 {
    let f1 = || metric.finish(r1);
    let f2 = || metric.finish(r2);
    match out {
        CellularReturn::F1 => f1(),
        CellularReturn::F2 => f2(),
        CellularReturn::F2MinusF1 => f2() - f1(),
        CellularReturn::F1PlusF2 => f1() + f2(),
        CellularReturn::F1TimesF2 => f1() * f2(),
        CellularReturn::F1DivF2 => {
            let (a, b) = (f1(), f2());
            if b > 0.0 {
                a / b
            } else {
                0.0
            }
        }
        CellularReturn::F2DivF1 => {
            let (a, b) = (f1(), f2());
            if a > 0.0 {
                (b / a).min(f32::MAX)
            } else {
                f32::MAX
            }
        }
        CellularReturn::Value => v1,
        // The edge distance needs the second search (never reaches here
        // from the kernels: they do not take edge noises).
        CellularReturn::Edge => 0.0,
    }
}

/// The cell-unit gradient of an output (zero for the value).
fn output_gradient<const D: usize>(
    metric: Metric,
    out: CellularReturn,
    near: &Found<D>,
) -> [f32; D] {
    let (f1, f2) = (metric.finish(near.d1), metric.finish(near.d2));
    let g1 = || metric.gradient(&near.delta1, f1);
    let g2 = || metric.gradient(&near.delta2, f2);
    let lin = |a: f32, b: f32| -> [f32; D] {
        let (x, y) = (g1(), g2());
        std::array::from_fn(|i| a * x[i] + b * y[i])
    };
    match out {
        CellularReturn::F1 => g1(),
        CellularReturn::F2 => g2(),
        CellularReturn::F2MinusF1 => lin(-1.0, 1.0),
        CellularReturn::F1PlusF2 => lin(1.0, 1.0),
        CellularReturn::F1TimesF2 => lin(f2, f1),
        CellularReturn::F1DivF2 if f2 > 0.0 => lin(1.0 / f2, -f1 / (f2 * f2)),
        CellularReturn::F2DivF1 if f1 > 0.0 && f2 / f1 < f32::MAX => lin(-f2 / (f1 * f1), 1.0 / f1),
        _ => [0.0; D],
    }
}
