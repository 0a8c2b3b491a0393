//! The simplex-lattice kernel: simplex noise (Perlin 2001, in Gustavson's
//! formulation) and OpenSimplex2 / OpenSimplex2S (K.jpg) are all one sum
//! over the lattice `A_D*` (the simplex lattice),
//!
//! ```text
//! N(p) = norm * sum_v max(r^2 - |p - v|^2, 0)^4 (g_v . (p - v))
//! ```
//!
//! differing only in the radius `r^2`, the gradient set and the
//! normalisation. This module evaluates that sum; the noise types
//! (`noise::simplex`, `noise::opensimplex2`) choose the constants.
//!
//! # Lattice
//! Gustavson's skew `s = q + F * sum(q)` (`F = (sqrt(D + 1) - 1) / D`) maps
//! the lattice to the integers; a point splits into its skewed cell `b =
//! floor(s)` and fraction `f = s - b` (in f64, so detail survives at `|q| ~
//! 1e9`, then rounded to f32), and a lattice node `b + o` lies at
//! `d = (f - o) - G * sum(f - o)` (`G = (1 - 1 / sqrt(D + 1)) / D`) from the
//! point, in unskewed units. The lattices of K.jpg's reference are this
//! one: its 2D and 4D skews are Gustavson's (the 4D "fast" variant's five
//! shifted `A_4` copies are the five cosets of `A_4` in `A_4*`), and its 3D
//! body-centred cubic lattice, seen through its fallback rotation `M = (2/3)
//! J - I`, is the 3D skewed lattice node for node (`M (1, 0, 0) = (-1/3,
//! 2/3, 2/3)` is node `(0, 1, 1)`, `M (1/2, 1/2, 1/2)` node `(1, 1, 1)`, and
//! both have cell volume 1/2).
//!
//! # Candidates
//! The fraction's descending order picks one of the `D!` simplices of the
//! skewed cell; by symmetry every simplex is the base one `f_0 >= f_1 >= ...
//! >= f_{D-1}` with axes permuted. For each radius a constant list holds
//! every node offset (in rank order) that can lie strictly within `r` of the
//! base simplex (found by an exhaustive search over offsets in `-2..=3`,
//! verified by a brute-force test over all nearby nodes), and the kernel
//! sums them all, masked by the falloff: no branches, so the same code runs
//! one point at a time (the reference) and 16 lanes at a time (the rows),
//! giving the same bits. Counts: 3/4/5 nodes for simplex noise (the
//! simplex's vertices, `r^2 = 1/2`), 3/8/10 for OpenSimplex2
//! (`r^2 = 1/2, 3/5, 3/5`), 6/16/30 for OpenSimplex2S
//! (`r^2 = 2/3, 3/4, 4/5`), in 2D/3D/4D.
//! Nodes at distance exactly `r` contribute 0 and are left out.
//!
//! # Periodic variants
//! A translation by `P` along an axis maps the lattice to itself only if
//! it is a lattice vector. In 3D, `P e_x` is the node `(4P, P, P) / 3`, a
//! node exactly when `P` is a multiple of 3; the periodic variant then
//! hashes the node by its unskewed coordinates times 6, `m = 6 k - sum(k)`,
//! reduced modulo `6 P` per axis. In 2D and 4D the skew constants are
//! irrational, so no axis-aligned translation maps the lattice to itself
//! and there is no periodic variant (the constructors refuse one).

use super::simplex_grads::GradTable;
use crate::hash::{lowbias32, AXIS_MUL};
use crate::lattice::{split64, Period, FAST_SPLIT, MAGIC};

/// Lanes of the row kernels (and the chunk size of a row).
pub(crate) const LANES: usize = 16;

/// One candidate node offset, by rank: axis `a` of the node is offset by
/// `off[rank(a)]`, where `rank(a)` is `a`'s position in the fraction's
/// descending order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cand {
    /// `off[j] + 1` in byte `j` (so a per-lane shift selects it).
    pub(crate) packed: u32,
    /// `sum(off)`.
    pub(crate) sum: f32,
    /// `off[j]` as f32 at `j < 4` (8 entries, so a vector permute by rank
    /// selects it; the AVX2 rows).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    pub(crate) off_f: [f32; 8],
    /// `off[j] * AXIS_MUL[a]` (wrapping) at `[a][j]`: axis `a`'s share of
    /// the node hash, `(b + o) * M = b * M + o * M` (the AVX2 rows).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    pub(crate) off_mul: [[u32; 8]; 4],
}

const fn cand(o: [i8; 4]) -> Cand {
    let mut packed = 0u32;
    let mut sum = 0i32;
    let mut off_f = [0.0f32; 8];
    let mut off_mul = [[0u32; 8]; 4];
    let mut j = 0;
    while j < 4 {
        packed |= ((o[j] + 1) as u32) << (8 * j);
        sum += o[j] as i32;
        off_f[j] = o[j] as f32;
        let mut a = 0;
        while a < 4 {
            off_mul[a][j] = (o[j] as i32 as u32).wrapping_mul(AXIS_MUL[a]);
            a += 1;
        }
        j += 1;
    }
    Cand {
        packed,
        sum: sum as f32,
        off_f,
        off_mul,
    }
}

macro_rules! cands {
    ($($a:expr),* $(,)?) => { &[$(cand(pad($a))),*] };
}

const fn pad<const N: usize>(o: [i8; N]) -> [i8; 4] {
    let mut r = [0i8; 4];
    let mut j = 0;
    while j < N {
        r[j] = o[j];
        j += 1;
    }
    r
}

/// The base simplex's vertices (simplex noise, `r^2 = 1/2`, any `D`).
pub(crate) const VERTICES_2D: &[Cand] = cands![[0, 0], [1, 0], [1, 1]];
/// As [`VERTICES_2D`] in 3D.
pub(crate) const VERTICES_3D: &[Cand] = cands![[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]];
/// As [`VERTICES_2D`] in 4D.
pub(crate) const VERTICES_4D: &[Cand] = cands![
    [0, 0, 0, 0],
    [1, 0, 0, 0],
    [1, 1, 0, 0],
    [1, 1, 1, 0],
    [1, 1, 1, 1]
];
/// Nodes within `sqrt(3/5)` of the base simplex, 3D.
pub(crate) const R60_3D: &[Cand] = cands![
    [0, 0, -1],
    [0, 0, 0],
    [0, 1, 0],
    [1, 0, 0],
    [1, 0, 1],
    [1, 1, 0],
    [1, 1, 1],
    [2, 1, 1],
];
/// Nodes within `sqrt(3/5)` of the base simplex, 4D.
pub(crate) const R60_4D: &[Cand] = cands![
    [0, 0, 0, -1],
    [0, 0, 0, 0],
    [0, 1, 0, 0],
    [1, 0, 0, 0],
    [1, 0, 1, 0],
    [1, 1, 0, 0],
    [1, 1, 0, 1],
    [1, 1, 1, 0],
    [1, 1, 1, 1],
    [2, 1, 1, 1],
];
/// Nodes within `sqrt(2/3)` of the base simplex, 2D.
pub(crate) const R67_2D: &[Cand] = cands![[0, -1], [0, 0], [0, 1], [1, 0], [1, 1], [2, 1]];
/// Nodes within `sqrt(3/4)` of the base simplex, 3D.
pub(crate) const R75_3D: &[Cand] = cands![
    [0, -1, -1],
    [0, -1, 0],
    [0, 0, -1],
    [0, 0, 0],
    [1, 0, -1],
    [0, 0, 1],
    [0, 1, 0],
    [1, 0, 0],
    [0, 1, 1],
    [1, 0, 1],
    [1, 1, 0],
    [1, 1, 1],
    [2, 1, 0],
    [1, 2, 1],
    [2, 1, 1],
    [2, 2, 1],
];
/// Nodes within `sqrt(4/5)` of the base simplex, 4D.
pub(crate) const R80_4D: &[Cand] = cands![
    [0, -1, -1, -1],
    [0, 0, -1, -1],
    [0, -1, 0, 0],
    [0, 0, -1, 0],
    [0, 0, 0, -1],
    [0, 0, 0, 0],
    [1, 0, -1, 0],
    [1, 0, 0, -1],
    [0, 0, 0, 1],
    [0, 0, 1, 0],
    [0, 1, 0, 0],
    [1, 0, 0, 0],
    [1, 1, 0, -1],
    [0, 1, 1, 0],
    [1, 0, 0, 1],
    [1, 0, 1, 0],
    [1, 1, 0, 0],
    [0, 1, 1, 1],
    [1, 0, 1, 1],
    [1, 1, 0, 1],
    [1, 1, 1, 0],
    [2, 1, 0, 0],
    [1, 1, 1, 1],
    [1, 2, 1, 0],
    [2, 1, 1, 0],
    [1, 1, 2, 1],
    [1, 2, 1, 1],
    [2, 1, 1, 1],
    [2, 2, 1, 1],
    [2, 2, 2, 1],
];

/// Gustavson's skew factor `F = (sqrt(D + 1) - 1) / D` (f64: the split).
#[must_use]
pub(crate) const fn skew(d: usize) -> f64 {
    match d {
        2 => 0.366_025_403_784_438_6,
        3 => 1.0 / 3.0,
        _ => 0.309_016_994_374_947_45,
    }
}

/// The unskew factor `G = (1 - 1 / sqrt(D + 1)) / D` (f32: the fractions).
#[must_use]
pub(crate) const fn unskew(d: usize) -> f32 {
    match d {
        2 => 0.211_324_87,
        3 => 1.0 / 6.0,
        _ => 0.138_196_6,
    }
}

/// [`split64`] for `|x| < 2^51` (`None` otherwise, NaN included), without
/// branches or the saturating conversion, so a loop of it vectorises; equal
/// to `split64` bit for bit where it answers (`floor as i64 as i32` is the
/// low 32 bits of the integer).
#[inline(always)]
pub(crate) fn split_fast(x: f64) -> Option<(i32, f32)> {
    let (c, fr, ok) = split_lane(x);
    if ok {
        Some((c, fr))
    } else {
        None
    }
}

/// [`split_fast`] as plain values: cell, fraction and whether they are
/// valid (`|x| < 2^51`).
#[inline(always)]
pub(crate) fn split_lane(x: f64) -> (i32, f32, bool) {
    let f = x.floor();
    let fr = (x - f) as f32;
    let c = (f + MAGIC).to_bits() as u32 as i32;
    let up = fr >= 1.0;
    let fr = if up { 0.0 } else { fr };
    let c = if up { c.wrapping_add(1) } else { c };
    (c, fr, x.abs() < FAST_SPLIT)
}

/// A simplex-lattice noise's description: everything its value depends on.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SimplexKernel<const D: usize> {
    /// The seed hashed to 32 bits.
    pub seed: u32,
    /// Lattice units per field unit (f64 entry points).
    pub freq: f64,
    /// The same in f32 (f32 entry points, gradient scale).
    pub freq32: f32,
    /// Squared falloff radius.
    pub r2: f32,
    /// Every node that can be within `r` of the base simplex.
    pub cands: &'static [Cand],
    /// The gradient set.
    pub grads: &'static GradTable,
    /// Output scale of the raw sum.
    pub norm: f32,
    /// Periods in lattice units (3D only; each a multiple of 3, or 0).
    pub period: Period<D>,
}

impl<const D: usize> SimplexKernel<D> {
    /// The node hash: the node itself, or for a periodic 3D variant its
    /// reduced unskewed coordinates times 6 (see the module docs).
    #[inline(always)]
    fn hash(&self, node: [i32; D], periodic: bool) -> u32 {
        let mut h = self.seed;
        if periodic {
            let mut s = 0i64;
            for &k in &node {
                s += i64::from(k);
            }
            for (a, &k) in node.iter().enumerate() {
                let mut m = 6 * i64::from(k) - s;
                let p = self.period.0[a];
                if p != 0 {
                    m = m.rem_euclid(6 * i64::from(p));
                }
                h ^= (m as u32).wrapping_mul(AXIS_MUL[a]);
            }
        } else {
            for (a, &k) in node.iter().enumerate() {
                h ^= (k as u32).wrapping_mul(AXIS_MUL[a]);
            }
        }
        lowbias32(h)
    }

    /// The hash of lattice node `node` (skewed coordinates) as the kernel
    /// computes it (tests rebuild the sum from it).
    #[cfg(test)]
    pub(crate) fn node_hash(&self, node: [i32; D]) -> u32 {
        self.hash(node, self.period.is_periodic())
    }

    /// The offsets of a candidate, by rank.
    #[cfg(test)]
    pub(crate) fn offsets(c: &Cand) -> [i32; 4] {
        std::array::from_fn(|j| ((c.packed >> (8 * j)) & 0xff) as i32 - 1)
    }

    /// Value and lattice-unit gradient (both times `norm`) of `L` split
    /// points at once: lane `l` has skewed cell `cell[a][l]` and fraction
    /// `frac[a][l]`. Every lane performs the same IEEE operations in the
    /// same order whatever `L` is, so `L = 1` is the scalar reference and
    /// `L = LANES` the row kernels' vector body.
    #[inline(always)]
    pub(crate) fn eval_lanes<const L: usize, const GRAD: bool>(
        &self,
        cell: &[[i32; L]; D],
        frac: &[[f32; L]; D],
        val: &mut [f32; L],
        grad: &mut [[f32; L]; D],
    ) {
        if self.period.is_periodic() {
            self.eval_inner::<L, GRAD, true>(cell, frac, val, grad);
        } else {
            self.eval_inner::<L, GRAD, false>(cell, frac, val, grad);
        }
    }

    #[inline(always)]
    fn eval_inner<const L: usize, const GRAD: bool, const PER: bool>(
        &self,
        cell: &[[i32; L]; D],
        frac: &[[f32; L]; D],
        val: &mut [f32; L],
        grad: &mut [[f32; L]; D],
    ) {
        let g_un = unskew(D);
        // Rank of each axis in the descending order of the fraction (ties:
        // lower axis first), as a bit shift selecting its offset byte.
        let mut shift = [[0u32; L]; D];
        for a in 0..D {
            for b in 0..D {
                for l in 0..L {
                    let before = if b < a {
                        frac[b][l] >= frac[a][l]
                    } else {
                        b > a && frac[b][l] > frac[a][l]
                    };
                    shift[a][l] += if before { 8 } else { 0 };
                }
            }
        }
        let mut sumf = frac[0];
        for fa in &frac[1..] {
            for l in 0..L {
                sumf[l] += fa[l];
            }
        }
        *val = [0.0; L];
        *grad = [[0.0; L]; D];
        for c in self.cands {
            for l in 0..L {
                let t = (sumf[l] - c.sum) * g_un;
                let mut d = [0.0f32; D];
                let mut node = [0i32; D];
                for a in 0..D {
                    let o = ((c.packed >> shift[a][l]) & 0xff) as i32 - 1;
                    d[a] = (frac[a][l] - o as f32) - t;
                    node[a] = cell[a][l].wrapping_add(o);
                }
                let mut dd = d[0] * d[0];
                for x in &d[1..] {
                    dd += x * x;
                }
                let w = self.r2 - dd;
                let w = if w > 0.0 { w } else { 0.0 };
                let g = self.grads.pick(self.hash(node, PER));
                let mut gd = g[0] * d[0];
                for a in 1..D {
                    gd += g[a] * d[a];
                }
                let w2 = w * w;
                let w4 = w2 * w2;
                val[l] += w4 * gd;
                if GRAD {
                    // d/dp of w^4 (g . d) with w = r^2 - |d|^2, d = p - v.
                    let k = -8.0 * (w2 * w) * gd;
                    for a in 0..D {
                        grad[a][l] += w4 * g[a] + k * d[a];
                    }
                }
            }
        }
        for l in 0..L {
            val[l] *= self.norm;
            if GRAD {
                for ga in grad.iter_mut() {
                    ga[l] *= self.norm;
                }
            }
        }
    }

    /// The skewed split of a scaled point (`None` if a coordinate is not
    /// finite): the skew and the floor in f64, the fraction rounded to f32.
    #[inline(always)]
    pub(crate) fn split(q: [f64; D]) -> Option<([i32; D], [f32; D])> {
        if !q.iter().all(|x| x.is_finite()) {
            return None;
        }
        let mut sum = q[0];
        for x in &q[1..] {
            sum += x;
        }
        let s = sum * skew(D);
        let mut cell = [0i32; D];
        let mut frac = [0.0f32; D];
        for a in 0..D {
            (cell[a], frac[a]) = split_fast(q[a] + s).unwrap_or_else(|| split64(q[a] + s));
        }
        Some((cell, frac))
    }

    /// Value and lattice-unit gradient at a scaled point (0 for
    /// non-finite input).
    #[inline(always)]
    fn at(&self, q: [f64; D]) -> (f32, [f32; D]) {
        let Some((cell, frac)) = Self::split(q) else {
            return (0.0, [0.0; D]);
        };
        let mut v = [0.0f32; 1];
        let mut g = [[0.0f32; 1]; D];
        self.eval_lanes::<1, true>(&cell.map(|c| [c]), &frac.map(|f| [f]), &mut v, &mut g);
        (v[0], g.map(|x| x[0]))
    }

    /// Value and field-unit gradient at an f64 point.
    #[inline(always)]
    pub(crate) fn grad64(&self, p: [f64; D]) -> (f32, [f32; D]) {
        let (v, g) = self.at(p.map(|x| x * self.freq));
        (v, g.map(|x| x * self.freq32))
    }

    /// Value and field-unit gradient at an f32 point: scaled in f32, then
    /// split as [`Self::grad64`] splits.
    #[inline(always)]
    pub(crate) fn grad32(&self, p: [f32; D]) -> (f32, [f32; D]) {
        let (v, g) = self.at(p.map(|x| f64::from(x * self.freq32)));
        (v, g.map(|x| x * self.freq32))
    }

    /// The value at an f64 point.
    #[inline(always)]
    pub(crate) fn sample64(&self, p: [f64; D]) -> f32 {
        let Some((cell, frac)) = Self::split(p.map(|x| x * self.freq)) else {
            return 0.0;
        };
        let mut v = [0.0f32; 1];
        let mut g = [[0.0f32; 1]; D];
        self.eval_lanes::<1, false>(&cell.map(|c| [c]), &frac.map(|f| [f]), &mut v, &mut g);
        v[0]
    }

    /// The value at an f32 point.
    #[inline(always)]
    pub(crate) fn sample32(&self, p: [f32; D]) -> f32 {
        self.grad32(p).0
    }
}
