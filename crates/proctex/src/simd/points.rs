//! Lattice noises at arbitrary points: the kernels behind every lattice
//! noise's `sample_points` / `sample_points_grad` (ray hits, mesh vertices,
//! warped or rotated graph rows, octaves of a fractal sum at such points)
//! and, as their one-lane instantiation, behind the one-point entries
//! `sample` / `sample64` / `sample_grad*`.
//!
//! Points carry no row structure, so nothing is shared between samples:
//! each chunk of `L` points is split, hashed and blended lane by lane. The
//! code is written once over lane arrays (`[f32; L]`, one loop per
//! operation). The batch entries run it with [`LANES`] = 16 lanes, compiled
//! for every level by [`multiversion!`](super::multiversion), which lets
//! the compiler turn each loop into vector instructions (16 lanes are one
//! AVX-512 or two AVX2 registers); the one-point entries run it with one
//! lane as plain scalar code. Every lane performs exactly the IEEE
//! operations of the scalar reference ([`Lattice::grad64`],
//! [`Lattice::grad32`]) in its order, with no fused multiply-add (Rust
//! never contracts), so every level and both entries give the reference's
//! bits; the tests compare each level with it.
//!
//! Per chunk: `q = p * frequency` (the reference's product), the split
//! (`floor`, the f32 fraction, the wrapping i32 cell; in the batch through
//! the `1.5 * 2^52` trick, exact below `2^51`); per axis the hashed node
//! coordinates `wrap(cell + offset) * P_axis` (computed once per axis and
//! offset, not per corner; periodic axes wrap lane by lane); per corner
//! `lowbias32(seed ^ ...)` and the node data; the corner sum of
//! `kernel::gradient::gradient_core` or `kernel::value::value_core`. A
//! batch chunk with any coordinate that is non-finite or beyond `2^51`
//! cells runs the scalar reference point by point (same bits by
//! definition).
//!
//! Scope: the lecture's Perlin noise (in 3D batch chunks every
//! corner's rejection-sampled gradient at once, compacted, by
//! [`super::lecture_nodes`]; otherwise as masked lane loops: each lane
//! draws until every lane has accepted),
//! value noise with every interpolation kernel and white noise in 2D, 3D
//! and 4D; improved Perlin in 2D and 3D (a 4D improved Perlin runs the
//! scalar reference until its gradient set gets a lane form here).

// Lane and axis loops index several arrays in lock step, one loop per
// operation: the shape the compiler vectorises.
#![allow(clippy::needless_range_loop)]

use super::lecture_nodes::{lecture_nodes, Nodes, NODES};
use super::{active, multiversion, Level};
use crate::field::{GradVec, Point, ValueGrad};
use crate::hash::{lowbias32, to_signed_unit, AXIS_MUL};
use crate::interp::{self, Interp};
use crate::kernel::gradient::{lecture_weights, MAX_TRIES};
use crate::kernel::{Kind, Lattice};
use crate::lattice::{Cell, Period, FAST_SPLIT, MAGIC};

/// Points per chunk of the batch entries.
pub(crate) const LANES: usize = 16;

type F<const L: usize> = [f32; L];
type I<const L: usize> = [i32; L];
type U<const L: usize> = [u32; L];

/// Values at `points` (`out[i] = k.sample64(points[i])`) at the active level.
pub(crate) fn values<const D: usize, P: Point>(k: &Lattice<D>, points: &[P], out: &mut [f32]) {
    values_at(active(), k, points, out);
}

/// Values and gradients at `points` (`out[i] = k.grad64(points[i])`) at the
/// active level.
pub(crate) fn grads<const D: usize, P: Point>(
    k: &Lattice<D>,
    points: &[P],
    out: &mut [ValueGrad<P::G>],
) {
    grads_at(active(), k, points, out);
}

/// [`values`] at `level` for the first `min(len)` points (the `Field`
/// contract): improved Perlin 2D/3D without a period through the AVX2 body
/// ([`super::points_avx2`]) from AVX2 up, else the lane body.
pub(crate) fn values_at<const D: usize, P: Point>(
    level: Level,
    k: &Lattice<D>,
    points: &[P],
    out: &mut [f32],
) {
    let n = points.len().min(out.len());
    let (points, out) = (&points[..n], &mut out[..n]);
    #[cfg(target_arch = "x86_64")]
    if level.min(super::detected()) >= Level::Avx2 && super::points_avx2::applies(k) {
        // SAFETY: the CPU has AVX2 (the level is at most the detected one).
        return unsafe { super::points_avx2::improved(k, points, out) };
    }
    values_lanes_at(level, k, points, out);
}

multiversion! {
    /// [`values`] at `level` through the lane body.
    fn values_lanes_at[const D: usize, P: Point] = values_imp(k: &Lattice<D>, points: &[P], out: &mut [f32])
}

multiversion! {
    /// [`grads`] at `level`.
    pub(crate) fn grads_at[const D: usize, P: Point] = grads_imp(k: &Lattice<D>, points: &[P], out: &mut [ValueGrad<P::G>])
}

#[inline(always)]
fn values_imp<const D: usize, P: Point>(k: &Lattice<D>, points: &[P], out: &mut [f32]) {
    chunks::<D, false, P>(k, points, |i, v, _| out[i] = v);
}

#[inline(always)]
fn grads_imp<const D: usize, P: Point>(k: &Lattice<D>, points: &[P], out: &mut [ValueGrad<P::G>]) {
    let points = &points[..points.len().min(out.len())];
    chunks::<D, true, P>(k, points, |i, v, g| {
        out[i] = ValueGrad::new(v, P::G::from_fn(|a| g[a]));
    });
}

/// `k.grad64(p)` (gradient only when `G`, else zeros) through the one-lane
/// kernel: the one-point f64 entries of every lattice noise.
#[inline(always)]
pub(crate) fn one64<const D: usize, const G: bool>(k: &Lattice<D>, p: [f64; D]) -> (f32, [f32; D]) {
    #[cfg(target_arch = "x86_64")]
    if one_avx2_applies::<D, G>(k) {
        // SAFETY: `one_avx2_applies` checked that the CPU has AVX2.
        let z = if D > 2 { p[D - 1] } else { 0.0 };
        return (
            unsafe { super::one_avx2::improved64(k, p[0], p[1], z) },
            [0.0; D],
        );
    }
    if !lanes_apply(k) {
        return k.grad64(p);
    }
    let q = p.map(|x| x * k.freq);
    if !q.iter().all(|x| x.is_finite()) {
        return (0.0, [0.0; D]);
    }
    one_lane::<D, G>(k, Cell::from_f64(q))
}

/// `k.grad32(p)` through the one-lane kernel: the f32 entries.
#[inline(always)]
pub(crate) fn one32<const D: usize, const G: bool>(k: &Lattice<D>, p: [f32; D]) -> (f32, [f32; D]) {
    #[cfg(target_arch = "x86_64")]
    if one_avx2_applies::<D, G>(k) {
        // SAFETY: `one_avx2_applies` checked that the CPU has AVX2.
        let z = if D > 2 { p[D - 1] } else { 0.0 };
        return (
            unsafe { super::one_avx2::improved32(k, p[0], p[1], z) },
            [0.0; D],
        );
    }
    if !lanes_apply(k) {
        return k.grad32(p);
    }
    let q = p.map(|x| x * k.freq32);
    if !q.iter().all(|x| x.is_finite()) {
        return (0.0, [0.0; D]);
    }
    one_lane::<D, G>(k, Cell::from_f32(q))
}

#[inline(always)]
fn one_lane<const D: usize, const G: bool>(k: &Lattice<D>, c: Cell<D>) -> (f32, [f32; D]) {
    if !G && (D == 2 || D == 3) && matches!(k.kind, Kind::Perlin { .. } | Kind::Improved) {
        let level = active();
        if level > Level::Scalar {
            return (corner_value_at(level, k, c.cell, c.frac), [0.0; D]);
        }
    }
    let s = Split::<D, 1> {
        cell: c.cell.map(|x| [x]),
        frac: c.frac.map(|x| [x]),
    };
    let (v, g) = eval::<D, 1, G>(k, &s);
    (v[0], g.map(|x| x[0]))
}

/// Whether the one-point AVX2 body ([`super::one_avx2`]) serves a value
/// of `k`: an improved Perlin noise in 2D or 3D, at the AVX2 level or above.
#[inline(always)]
fn one_avx2_applies<const D: usize, const G: bool>(k: &Lattice<D>) -> bool {
    !G && (D == 2 || D == 3) && matches!(k.kind, Kind::Improved) && active() >= Level::Avx2
}

/// Whether the lane kernels cover `k` (all but a 4D improved Perlin).
#[inline(always)]
fn lanes_apply<const D: usize>(k: &Lattice<D>) -> bool {
    !(matches!(k.kind, Kind::Improved) && D > 3)
}

/// One chunk's lattice coordinates: the split cell and fraction per axis.
struct Split<const D: usize, const L: usize> {
    cell: [I<L>; D],
    frac: [F<L>; D],
}

/// The reference at `points`, numbered from `first`.
#[inline(always)]
fn scalar<const D: usize, P: Point>(
    k: &Lattice<D>,
    points: &[P],
    first: usize,
    mut put: impl FnMut(usize, f32, [f32; D]),
) {
    for (j, p) in points.iter().enumerate() {
        let (v, g) = k.grad64(std::array::from_fn(|a| p.axis(a)));
        put(first + j, v, g);
    }
}

/// The batch loop: load and split [`LANES`] points, run the kernel, hand
/// `put(index, value, gradient)` the live lanes.
#[inline(always)]
fn chunks<const D: usize, const G: bool, P: Point>(
    k: &Lattice<D>,
    points: &[P],
    mut put: impl FnMut(usize, f32, [f32; D]),
) {
    debug_assert_eq!(P::DIM, D);
    if !lanes_apply(k) {
        return scalar(k, points, 0, put);
    }
    for (c, chunk) in points.chunks(LANES).enumerate() {
        let base = c * LANES;
        // `q = p * freq`, the reference's product; padding lanes are 0.
        let mut q = [[0.0f64; LANES]; D];
        let mut fast = true;
        for (l, p) in chunk.iter().enumerate() {
            for (a, qa) in q.iter_mut().enumerate() {
                let x = p.axis(a) * k.freq;
                qa[l] = x;
                // False for NaN too.
                fast &= x.abs() < FAST_SPLIT;
            }
        }
        if !fast {
            scalar(k, chunk, base, &mut put);
            continue;
        }
        let s = split(&q);
        let (v, g) = eval::<D, LANES, G>(k, &s);
        for l in 0..chunk.len() {
            let mut gl = [0.0f32; D];
            for a in 0..D {
                gl[a] = g[a][l];
            }
            put(base + l, v[l], gl);
        }
    }
}

/// `Cell::from_f64` lane by lane for `|q| < 2^51`: `floor`, the f32
/// fraction `(q - floor) as f32`, the cell `floor as i64 as i32` (the low
/// 32 bits of the magic sum), and cell + 1 with fraction 0 where the
/// fraction rounded up to 1.
#[inline(always)]
fn split<const D: usize, const L: usize>(q: &[[f64; L]; D]) -> Split<D, L> {
    let mut cell = [[0i32; L]; D];
    let mut frac = [[0.0f32; L]; D];
    for a in 0..D {
        for l in 0..L {
            let x = q[a][l];
            let f = x.floor();
            let fr = (x - f) as f32;
            let c = (f + MAGIC).to_bits() as u32 as i32;
            let up = fr >= 1.0;
            frac[a][l] = if up { 0.0 } else { fr };
            cell[a][l] = if up { c.wrapping_add(1) } else { c };
        }
    }
    Split { cell, frac }
}

/// The kernel of `k` on one split chunk: value and field-unit gradient
/// (the lattice gradient times the frequency, as the reference; only when
/// `G`) per lane. `k` must be covered ([`lanes_apply`]).
#[inline(always)]
fn eval<const D: usize, const L: usize, const G: bool>(
    k: &Lattice<D>,
    s: &Split<D, L>,
) -> (F<L>, [F<L>; D]) {
    let (v, mut g) = match k.kind {
        Kind::Perlin { amp } if L == LANES && D == 3 => {
            // The 3D batch chunk: every corner's node at once, with the
            // rejection compacted (`lecture_nodes`). In 2D (`pi / 4`
            // accepted per draw) the masked lane loop wastes less than the
            // compaction costs.
            let hx = node_axes(k, s);
            let mut st = [0u32; NODES];
            for c in 0..(1usize << D) {
                let h = corner_hash(k.seed, &hx, corner_offsets(c));
                st[c * L..(c + 1) * L].copy_from_slice(&h);
            }
            let mut corners = NodeCorners {
                nodes: Nodes::new(),
            };
            lecture_nodes::<D>(&st, (1 << D) * L, amp, &mut corners.nodes);
            gradient_sum::<D, L, G>(&s.frac, lecture_weights, &corners, amp != 0.0, k.norm)
        }
        Kind::Perlin { amp } => {
            let corners = LectureCorners {
                seed: k.seed,
                amp,
                hx: node_axes(k, s),
            };
            gradient_sum::<D, L, G>(&s.frac, lecture_weights, &corners, amp != 0.0, k.norm)
        }
        Kind::Improved => {
            let corners = ImprovedCorners {
                seed: k.seed,
                hx: node_axes(k, s),
            };
            gradient_sum::<D, L, G>(&s.frac, interp::quintic, &corners, false, k.norm)
        }
        Kind::Value(i) => value_sum::<D, L, G>(k, i, s),
        Kind::White => {
            let mut hx = [[[0u32; L]; 1]; D];
            for a in 0..D {
                hx[a][0] = node_axis(k, a, &s.cell[a], 0);
            }
            let h = corner_hash(k.seed, &hx, [0; D]);
            let mut v = [0.0f32; L];
            for l in 0..L {
                v[l] = to_signed_unit(h[l]);
            }
            (v, [[0.0; L]; D])
        }
    };
    if G {
        for ga in g.iter_mut() {
            for x in ga.iter_mut() {
                *x *= k.freq32;
            }
        }
    }
    (v, g)
}

/// The hashed coordinate `wrap(cell + off) * P_axis` of the nodes at
/// offset `off` on `axis` (the factor the reference's hash xors in).
#[inline(always)]
fn node_axis<const D: usize, const L: usize>(
    k: &Lattice<D>,
    axis: usize,
    cell: &I<L>,
    off: i32,
) -> U<L> {
    node_axis_lanes(&k.period, axis, cell, &[off; L])
}

/// [`node_axis`] with a per-lane offset.
#[inline(always)]
fn node_axis_lanes<const D: usize, const L: usize>(
    period: &Period<D>,
    axis: usize,
    cell: &I<L>,
    off: &I<L>,
) -> U<L> {
    let mul = AXIS_MUL[axis];
    let mut h = [0u32; L];
    if period.0[axis] == 0 {
        for l in 0..L {
            h[l] = (cell[l].wrapping_add(off[l]) as u32).wrapping_mul(mul);
        }
    } else {
        for l in 0..L {
            let c = period.wrap(axis, cell[l].wrapping_add(off[l]));
            h[l] = (c as u32).wrapping_mul(mul);
        }
    }
    h
}

/// `hash_cell` of the corner picking `hx[a][pick[a]]` on each axis (xor
/// is associative and commutative, so the order of the axes is free).
#[inline(always)]
fn corner_hash<const D: usize, const T: usize, const L: usize>(
    seed: u32,
    hx: &[[U<L>; T]; D],
    pick: [usize; D],
) -> U<L> {
    let mut h = [seed; L];
    for a in 0..D {
        let x = &hx[a][pick[a]];
        for l in 0..L {
            h[l] ^= x[l];
        }
    }
    for x in h.iter_mut() {
        *x = lowbias32(*x);
    }
    h
}

/// The hashed node coordinates of a gradient noise's chunk: [`node_axis`]
/// per axis and node offset 0/1, once per chunk (explicit loops, not
/// `array::from_fn`: its closures are not always inlined, and an
/// out-of-line copy runs without the caller's target features).
#[inline(always)]
fn node_axes<const D: usize, const L: usize>(k: &Lattice<D>, s: &Split<D, L>) -> [[U<L>; 2]; D] {
    let mut hx = [[[0u32; L]; 2]; D];
    for a in 0..D {
        for o in 0..2 {
            hx[a][o] = node_axis(k, a, &s.cell[a], o as i32);
        }
    }
    hx
}

/// Node data of the `2^D` corners of a gradient noise's chunk.
trait Corners<const D: usize, const L: usize> {
    /// Gradient components and node value of corner `o` (offsets 0/1 per
    /// axis) in every lane.
    fn corner(&self, o: [usize; D], g: &mut [F<L>; D], d: &mut F<L>);
}

/// The lecture's nodes (`kernel::gradient::lecture_node` lane by lane): a
/// unit gradient by rejection from the node's `CellRng` stream, then the
/// node value.
struct LectureCorners<const D: usize, const L: usize> {
    seed: u32,
    amp: f32,
    hx: [[U<L>; 2]; D],
}

/// The node offsets (0/1 per axis, axis 0 fastest) of corner `c`.
#[inline(always)]
fn corner_offsets<const D: usize>(c: usize) -> [usize; D] {
    let mut o = [0usize; D];
    for (a, x) in o.iter_mut().enumerate() {
        *x = (c >> a) & 1;
    }
    o
}

/// A batch chunk's lecture nodes, computed up front: node `c * L + l` of
/// [`Nodes`] for corner `c` of lane `l`.
struct NodeCorners<const D: usize> {
    nodes: Nodes<D>,
}

impl<const D: usize, const L: usize> Corners<D, L> for NodeCorners<D> {
    #[inline(always)]
    fn corner(&self, o: [usize; D], g: &mut [F<L>; D], d: &mut F<L>) {
        let mut c = 0;
        for (a, x) in o.iter().enumerate() {
            c |= x << a;
        }
        for a in 0..D {
            g[a].copy_from_slice(&self.nodes.g[a][c * L..(c + 1) * L]);
        }
        d.copy_from_slice(&self.nodes.d[c * L..(c + 1) * L]);
    }
}

/// `CellRng::next_signed` of the state `s` (advanced in place).
#[inline(always)]
fn next_signed(s: &mut u32) -> f32 {
    *s = s.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    to_signed_unit(lowbias32(*s))
}

impl<const D: usize, const L: usize> Corners<D, L> for LectureCorners<D, L> {
    #[inline(always)]
    fn corner(&self, o: [usize; D], g: &mut [F<L>; D], d: &mut F<L>) {
        let state = corner_hash(self.seed, &self.hx, o);
        lecture_lanes(state, self.amp, g, d);
    }
}

/// `kernel::gradient::lecture_node` lane by lane from the node hashes
/// `state`: every lane draws until all have accepted (or `MAX_TRIES`); the
/// node values only when `amp != 0`.
#[inline(always)]
fn lecture_lanes<const D: usize, const L: usize>(
    mut state: U<L>,
    amp: f32,
    g: &mut [F<L>; D],
    d: &mut F<L>,
) {
    let mut found = [false; L];
    for _ in 0..MAX_TRIES {
        // One draw in every lane; lanes that accepted earlier keep their
        // state and gradient.
        for l in 0..L {
            let mut st = state[l];
            let mut cand = [0.0f32; D];
            for x in cand.iter_mut() {
                *x = next_signed(&mut st);
            }
            let mut r2 = cand[0] * cand[0];
            for x in &cand[1..] {
                r2 += x * x;
            }
            let ok = r2 <= 1.0 && r2 > 1e-6;
            let inv = 1.0 / r2.sqrt();
            let live = !found[l];
            if live {
                state[l] = st;
            }
            for a in 0..D {
                let v = if ok { cand[a] * inv } else { cand[a] };
                g[a][l] = if live { v } else { g[a][l] };
            }
            found[l] |= ok;
        }
        if found.iter().all(|&f| f) {
            break;
        }
    }
    for l in 0..L {
        if !found[l] {
            for (a, ga) in g.iter_mut().enumerate() {
                ga[l] = if a == 0 { 1.0 } else { 0.0 };
            }
        }
    }
    if amp != 0.0 {
        for l in 0..L {
            d[l] = next_signed(&mut state[l]) * amp;
        }
    }
}

/// Improved Perlin's nodes: the fixed gradient sets of
/// `kernel::gradient::improved_gradient2/3` as selects.
struct ImprovedCorners<const D: usize, const L: usize> {
    seed: u32,
    hx: [[U<L>; 2]; D],
}

/// `1.0` or `-1.0` as bit `b` of `i` is clear or set (exact).
#[inline(always)]
fn sign_of(i: u32, b: u32) -> f32 {
    f32::from_bits(0x3F80_0000 | (((i >> b) & 1) << 31))
}

/// `improved_gradient3` by index `i = ((h >> 8) * 12) >> 24`.
const IMPROVED3: [[f32; 3]; 12] = {
    let mut t = [[0.0f32; 3]; 12];
    let mut i = 0;
    while i < 12 {
        let s0 = if i & 1 == 0 { 1.0 } else { -1.0 };
        let s1 = if i & 2 == 0 { 1.0 } else { -1.0 };
        t[i] = if i < 4 {
            [s0, s1, 0.0]
        } else if i < 8 {
            [s0, 0.0, s1]
        } else {
            [0.0, s0, s1]
        };
        i += 1;
    }
    t
};

impl<const D: usize, const L: usize> Corners<D, L> for ImprovedCorners<D, L> {
    #[inline(always)]
    fn corner(&self, o: [usize; D], g: &mut [F<L>; D], _d: &mut F<L>) {
        let h = corner_hash(self.seed, &self.hx, o);
        improved_lanes(&h, g);
    }
}

/// `kernel::gradient::improved_gradient2/3` of the node hashes `h` lane by
/// lane (`D = 2, 3`).
#[inline(always)]
fn improved_lanes<const D: usize, const L: usize>(h: &U<L>, g: &mut [F<L>; D]) {
    if D == 2 {
        let r = std::f32::consts::FRAC_1_SQRT_2;
        for l in 0..L {
            let i = h[l] >> 29;
            let (s0, s1) = (sign_of(i, 0), sign_of(i, 1));
            let diag = i & 4 != 0;
            let ax0 = i & 2 == 0;
            g[0][l] = if diag {
                s0 * r
            } else if ax0 {
                s0
            } else {
                0.0
            };
            g[1][l] = if diag {
                s1 * r
            } else if ax0 {
                0.0
            } else {
                s0
            };
        }
    } else if D == 3 && L == 1 {
        // One lane: the 12 gradients from a table (a load beats the
        // selects when nothing is vectorised).
        let gi = &IMPROVED3[(((h[0] >> 8) * 12) >> 24) as usize];
        for a in 0..3 {
            g[a][0] = gi[a];
        }
    } else if D == 3 {
        for l in 0..L {
            let i = ((h[l] >> 8) * 12) >> 24;
            let (s0, s1) = (sign_of(i, 0), sign_of(i, 1));
            g[0][l] = if i < 8 { s0 } else { 0.0 };
            g[1][l] = if i < 4 {
                s1
            } else if i < 8 {
                0.0
            } else {
                s0
            };
            g[2][l] = if i < 4 { 0.0 } else { s1 };
        }
    }
}

/// Corners per lane vector of [`corner_value_at`] (`2^D <= 8`).
const C: usize = 8;

multiversion! {
    /// The value of a 2D or 3D gradient noise (lecture or improved Perlin)
    /// at one split point with the `2^D` corners as lanes (one AVX2
    /// register), summed in the reference's corner order at the end:
    /// `Lattice::sample*`'s bits, for the one-point value entries.
    pub(crate) fn corner_value_at[const D: usize] = corner_value_imp(k: &Lattice<D>, cell: [i32; D], frac: [f32; D]) -> f32
}

#[inline(always)]
fn corner_value_imp<const D: usize>(k: &Lattice<D>, cell: [i32; D], frac: [f32; D]) -> f32 {
    debug_assert!(D == 2 || D == 3);
    // Per axis and node offset 0/1: hashed coordinate, weight, `frac - o`.
    let mut hx = [[0u32; 2]; D];
    let mut w = [[0.0f32; 2]; D];
    let mut t = [[0.0f32; 2]; D];
    let quintic = matches!(k.kind, Kind::Improved);
    for a in 0..D {
        for o in 0..2 {
            let c = k.period.wrap(a, cell[a].wrapping_add(o as i32));
            hx[a][o] = (c as u32).wrapping_mul(AXIS_MUL[a]);
            t[a][o] = frac[a] - o as f32;
        }
        w[a] = if quintic {
            interp::quintic(frac[a]).0
        } else {
            lecture_weights(frac[a]).0
        };
    }
    let pick = |c: usize, a: usize| (c >> a) & 1;
    let mut h = [k.seed; C];
    for a in 0..D {
        for (c, x) in h.iter_mut().enumerate() {
            *x ^= hx[a][pick(c, a)];
        }
    }
    for x in h.iter_mut() {
        *x = lowbias32(*x);
    }
    let mut g = [[0.0f32; C]; D];
    let mut d = [0.0f32; C];
    let has_d = match k.kind {
        Kind::Perlin { amp } => {
            lecture_lanes(h, amp, &mut g, &mut d);
            amp != 0.0
        }
        _ => {
            improved_lanes(&h, &mut g);
            false
        }
    };
    let mut kn = if has_d { d } else { [0.0; C] };
    for a in 0..D {
        for (c, x) in kn.iter_mut().enumerate() {
            *x += g[a][c] * t[a][pick(c, a)];
        }
    }
    let mut wc = [0.0f32; C];
    for (c, x) in wc.iter_mut().enumerate() {
        *x = w[0][pick(c, 0)];
    }
    for a in 1..D {
        for (c, x) in wc.iter_mut().enumerate() {
            *x *= w[a][pick(c, a)];
        }
    }
    let mut value = 0.0f32;
    for c in 0..(1usize << D).min(C) {
        value += wc[c] * kn[c];
    }
    value * k.norm
}

/// `gradient_core` over the chunk (corners with axis 0 fastest, every sum
/// and product in the reference's order), then times `norm`. With `has_d`
/// false the node values are left out: they are all `±0.0`, and a sum that
/// starts at `+0.0` cannot end at `-0.0` through zero addends, so no bit
/// changes.
#[inline(always)]
fn gradient_sum<const D: usize, const L: usize, const G: bool>(
    frac: &[F<L>; D],
    weights: impl Fn(f32) -> ([f32; 2], [f32; 2]),
    corners: &impl Corners<D, L>,
    has_d: bool,
    norm: f32,
) -> (F<L>, [F<L>; D]) {
    // Per axis and node offset: weight and its derivative.
    let mut w = [[[0.0f32; L]; 2]; D];
    let mut dw = [[[0.0f32; L]; 2]; D];
    for a in 0..D {
        for l in 0..L {
            let (k, dk) = weights(frac[a][l]);
            w[a][0][l] = k[0];
            w[a][1][l] = k[1];
            dw[a][0][l] = dk[0];
            dw[a][1][l] = dk[1];
        }
    }
    let mut value = [0.0f32; L];
    let mut grad = [[0.0f32; L]; D];
    let mut g = [[0.0f32; L]; D];
    let mut d = [0.0f32; L];
    for c in 0..(1usize << D) {
        let o = corner_offsets::<D>(c);
        corners.corner(o, &mut g, &mut d);
        let mut kn = if has_d { d } else { [0.0; L] };
        for a in 0..D {
            let off = o[a] as f32;
            for l in 0..L {
                kn[l] += g[a][l] * (frac[a][l] - off);
            }
        }
        let mut wc = w[0][o[0]];
        for a in 1..D {
            for l in 0..L {
                wc[l] *= w[a][o[a]][l];
            }
        }
        for l in 0..L {
            value[l] += wc[l] * kn[l];
        }
        if G {
            for j in 0..D {
                let mut wj = if j == 0 { dw[0][o[0]] } else { w[0][o[0]] };
                for a in 1..D {
                    let src = if a == j { &dw[a][o[a]] } else { &w[a][o[a]] };
                    for l in 0..L {
                        wj[l] *= src[l];
                    }
                }
                for l in 0..L {
                    grad[j][l] += wj[l] * kn[l] + wc[l] * g[j][l];
                }
            }
        }
    }
    for x in value.iter_mut() {
        *x *= norm;
    }
    if G {
        for ga in grad.iter_mut() {
            for x in ga.iter_mut() {
                *x *= norm;
            }
        }
    }
    (value, grad)
}

/// Value noise over the chunk with the kernel `interp` (the taps of
/// `kernel::value::value_interp`).
#[inline(always)]
fn value_sum<const D: usize, const L: usize, const G: bool>(
    k: &Lattice<D>,
    interp: Interp,
    s: &Split<D, L>,
) -> (F<L>, [F<L>; D]) {
    match interp {
        Interp::Nearest => value_core::<D, 1, L, G>(k, s, interp::nearest),
        Interp::Linear => value_core::<D, 2, L, G>(k, s, |t| {
            let (w, d) = interp::linear(t);
            (0, w, d)
        }),
        Interp::Smoothstep => value_core::<D, 2, L, G>(k, s, |t| {
            let (w, d) = interp::smoothstep(t);
            (0, w, d)
        }),
        Interp::Quintic => value_core::<D, 2, L, G>(k, s, |t| {
            let (w, d) = interp::quintic(t);
            (0, w, d)
        }),
        Interp::CatmullRom => value_core::<D, 4, L, G>(k, s, |t| {
            let (w, d) = interp::catmull_rom(t);
            (-1, w, d)
        }),
        Interp::BSpline => value_core::<D, 4, L, G>(k, s, |t| {
            let (w, d) = interp::bspline(t);
            (-1, w, d)
        }),
    }
}

/// `kernel::value::value_core` over the chunk: `T` taps per axis from
/// `kernel(t) -> (first, w, dw)`, nodes with axis 0 fastest, products from
/// axis 0 up.
#[inline(always)]
fn value_core<const D: usize, const T: usize, const L: usize, const G: bool>(
    k: &Lattice<D>,
    s: &Split<D, L>,
    kernel: impl Fn(f32) -> (i32, [f32; T], [f32; T]),
) -> (F<L>, [F<L>; D]) {
    let mut w = [[[0.0f32; L]; T]; D];
    let mut dw = [[[0.0f32; L]; T]; D];
    let mut first = [[0i32; L]; D];
    for a in 0..D {
        for l in 0..L {
            let (f0, ka, dka) = kernel(s.frac[a][l]);
            first[a][l] = f0;
            for t in 0..T {
                w[a][t][l] = ka[t];
                dw[a][t][l] = dka[t];
            }
        }
    }
    // Hashed node coordinates per axis and tap.
    let mut hx = [[[0u32; L]; T]; D];
    for a in 0..D {
        for t in 0..T {
            let mut off = first[a];
            for x in off.iter_mut() {
                *x = x.wrapping_add(t as i32);
            }
            hx[a][t] = node_axis_lanes(&k.period, a, &s.cell[a], &off);
        }
    }
    let mut value = [0.0f32; L];
    let mut grad = [[0.0f32; L]; D];
    for j in 0..T.pow(D as u32) {
        let mut idx = [0usize; D];
        let mut r = j;
        for i in idx.iter_mut() {
            *i = r % T;
            r /= T;
        }
        let h = corner_hash(k.seed, &hx, idx);
        let mut v = [0.0f32; L];
        for l in 0..L {
            v[l] = to_signed_unit(h[l]);
        }
        let mut wc = w[0][idx[0]];
        for a in 1..D {
            for l in 0..L {
                wc[l] *= w[a][idx[a]][l];
            }
        }
        for l in 0..L {
            value[l] += wc[l] * v[l];
        }
        if G {
            for (gi, gs) in grad.iter_mut().enumerate() {
                let mut wg = if gi == 0 { dw[0][idx[0]] } else { w[0][idx[0]] };
                for a in 1..D {
                    let src = if a == gi {
                        &dw[a][idx[a]]
                    } else {
                        &w[a][idx[a]]
                    };
                    for l in 0..L {
                        wg[l] *= src[l];
                    }
                }
                for l in 0..L {
                    gs[l] += wg[l] * v[l];
                }
            }
        }
    }
    (value, grad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{Field, ValueGrad};
    use crate::fractal::{Fractal, FractalParams};
    use crate::noise::{
        ImprovedParams, ImprovedPerlin, Perlin, PerlinParams, ValueNoise, ValueParams, WhiteNoise,
        WhiteParams,
    };
    use crate::seed::Seed;
    use crate::simd::tested_levels;
    use glam::{DVec2, DVec3, DVec4};
    use proptest::prelude::*;

    fn gbits<G: GradVec>(g: &ValueGrad<G>) -> Vec<u32> {
        std::iter::once(g.value.to_bits())
            .chain((0..G::DIM).map(|a| g.grad.axis(a).to_bits()))
            .collect()
    }

    /// Every level's values and gradients at `pts` equal the reference's
    /// bits at each point.
    fn check<const D: usize, P: Point>(k: &Lattice<D>, pts: &[P]) {
        let arr = |p: &P| -> [f64; D] { std::array::from_fn(|a| p.axis(a)) };
        let want_v: Vec<u32> = pts.iter().map(|p| k.sample64(arr(p)).to_bits()).collect();
        let want_g: Vec<Vec<u32>> = pts
            .iter()
            .map(|p| {
                let (v, g) = k.grad64(arr(p));
                gbits(&ValueGrad::new(v, P::G::from_fn(|a| g[a])))
            })
            .collect();
        // The one-lane entries (`sample64`, `sample_grad64`, and the f32
        // ones at the points rounded to f32) equal the reference too.
        for (p, (wv, wg)) in pts.iter().zip(want_v.iter().zip(&want_g)) {
            let (v, g) = one64::<D, true>(k, arr(p));
            assert_eq!(
                gbits(&ValueGrad::new(v, P::G::from_fn(|a| g[a]))),
                *wg,
                "one64 {p:?}"
            );
            assert_eq!(
                one64::<D, false>(k, arr(p)).0.to_bits(),
                *wv,
                "one64 value {p:?}"
            );
            let p32: [f32; D] = arr(p).map(|x| x as f32);
            let (rv, rg) = k.grad32(p32);
            let (v, g) = one32::<D, true>(k, p32);
            assert_eq!(
                (v.to_bits(), g.map(f32::to_bits)),
                (rv.to_bits(), rg.map(f32::to_bits)),
                "one32 {p:?}"
            );
            assert_eq!(
                one32::<D, false>(k, p32).0.to_bits(),
                k.sample32(p32).to_bits()
            );
        }
        // The corners-as-lanes value kernel at every level, on each split.
        if (D == 2 || D == 3) && matches!(k.kind, Kind::Perlin { .. } | Kind::Improved) {
            for p in pts {
                let q = arr(p).map(|x| x * k.freq);
                if !q.iter().all(|x| x.is_finite()) {
                    continue;
                }
                let c = Cell::from_f64(q);
                let want = k.eval(c.cell, c.frac).0.to_bits();
                for level in tested_levels() {
                    let got = corner_value_at(level, k, c.cell, c.frac).to_bits();
                    assert_eq!(got, want, "{level:?} corners {:?} at {p:?}", k.kind);
                }
            }
        }
        for level in tested_levels() {
            let mut out = vec![f32::NAN; pts.len()];
            values_at(level, k, pts, &mut out);
            let got: Vec<u32> = out.iter().map(|x| x.to_bits()).collect();
            assert_eq!(got, want_v, "{level:?} values of {:?}", k.kind);
            let mut g = vec![ValueGrad::<P::G>::default(); pts.len()];
            grads_at(level, k, pts, &mut g);
            let got: Vec<Vec<u32>> = g.iter().map(gbits).collect();
            assert_eq!(got, want_g, "{level:?} gradients of {:?}", k.kind);
        }
    }

    /// Every lattice kind of dimension `D` with the given seed, frequency
    /// and period.
    fn kernels<const D: usize>(seed: u64, freq: f64, period: u32) -> Vec<Lattice<D>>
    where
        crate::field::Dim<D>: crate::field::Dims,
    {
        let seed = Seed(seed);
        let period = Period::splat(period);
        let mut v = Vec::new();
        for amp in [0.0, 0.6] {
            let p = Perlin::<D>::new(PerlinParams {
                seed,
                frequency: freq,
                period,
                value_amplitude: amp,
            });
            v.push(*p.unwrap().kernel());
        }
        if D <= 3 {
            let p = ImprovedPerlin::<D>::new(ImprovedParams {
                seed,
                frequency: freq,
                period,
            });
            v.push(*p.unwrap().kernel());
        }
        for interp in Interp::ALL {
            let p = ValueNoise::<D>::new(ValueParams {
                seed,
                frequency: freq,
                period,
                interp,
            });
            v.push(*p.unwrap().kernel());
        }
        let w = WhiteNoise::<D>::new(WhiteParams {
            seed,
            frequency: freq,
            period,
        });
        v.push(*w.unwrap().kernel());
        v
    }

    /// Coordinates: ordinary, large (near the split limit), `-0.0`, exact
    /// lattice nodes, and occasionally non-finite or huge.
    fn coord() -> impl Strategy<Value = f64> {
        prop_oneof![
            8 => -1e3f64..1e3,
            2 => -3e9f64..3e9,
            1 => Just(-0.0f64),
            1 => (-20i32..20).prop_map(f64::from),
            1 => prop_oneof![
                Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY),
                Just(1e300), Just(-2f64.powi(51)), Just(2f64.powi(52) + 0.5)
            ],
        ]
    }

    fn pts<P: Point>(raw: &[[f64; 4]], dim: usize) -> Vec<P> {
        raw.iter()
            .map(|r| P::from_fn(|a| r[a.min(dim - 1)]))
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        #[test]
        fn points_are_bit_identical_at_every_level(
            seed in 0u64..1000,
            freq in prop_oneof![Just(1.0f64), 0.003f64..3.0, Just(0.01)],
            period in prop_oneof![3 => Just(0u32), 1 => 1u32..9],
            raw in proptest::collection::vec(proptest::array::uniform4(coord()), 0..40),
        ) {
            let p2: Vec<DVec2> = pts(&raw, 2);
            let p3: Vec<DVec3> = pts(&raw, 3);
            let p4: Vec<DVec4> = pts(&raw, 4);
            for k in kernels::<2>(seed, freq, period) {
                check(&k, &p2);
            }
            for k in kernels::<3>(seed, freq, period) {
                check(&k, &p3);
            }
            for k in kernels::<4>(seed, freq, period) {
                check(&k, &p4);
            }
        }

        /// fBm, turbulence and ridged at arbitrary points (each octave's
        /// points through the kernels) equal `sample64` / `sample_grad64`.
        #[test]
        fn fractal_points_are_bit_identical(
            seed in 0u64..1000, kind in 0usize..3,
            raw in proptest::collection::vec(proptest::array::uniform4(coord()), 0..40),
        ) {
            let params = match kind {
                0 => FractalParams::fbm(5),
                1 => FractalParams::turbulence(5),
                _ => FractalParams::ridged(5),
            }.with_frequency(0.37);
            let f3 = Fractal::new(
                ImprovedPerlin::<3>::new(ImprovedParams { seed: Seed(seed), ..Default::default() }).unwrap(),
                Seed(seed), params.clone()).unwrap();
            let f2 = Fractal::new(
                Perlin::<2>::new(PerlinParams { seed: Seed(seed), ..Default::default() }).unwrap(),
                Seed(seed), params).unwrap();
            let p3: Vec<DVec3> = pts(&raw, 3);
            let p2: Vec<DVec2> = pts(&raw, 2);
            let mut out = vec![f32::NAN; raw.len()];
            f3.sample_points(&p3, &mut out);
            for (o, p) in out.iter().zip(&p3) {
                prop_assert_eq!(o.to_bits(), f3.sample64(*p).to_bits());
            }
            let mut g = vec![ValueGrad::default(); raw.len()];
            f2.sample_points_grad(&p2, &mut g);
            for (o, p) in g.iter().zip(&p2) {
                prop_assert_eq!(gbits(o), gbits(&f2.sample_grad64(*p)));
            }
        }
    }

    /// Outputs and points of different lengths: the first `min(len)` are
    /// filled (the `Field` contract), the rest of `out` is untouched, at
    /// every level (the lane bodies had indexed `out` by point).
    #[test]
    fn lengths_differ() {
        let p3: Vec<DVec3> = (0..37)
            .map(|i| DVec3::new(i as f64 * 1.7, 0.3, -(i as f64) * 0.9))
            .collect();
        for k in kernels::<3>(5, 0.5, 0) {
            let want: Vec<u32> = p3
                .iter()
                .map(|p| k.sample64(p.to_array()).to_bits())
                .collect();
            for level in tested_levels() {
                let mut short = vec![f32::NAN; 20];
                values_at(level, &k, &p3, &mut short);
                let got: Vec<u32> = short.iter().map(|x| x.to_bits()).collect();
                assert_eq!(got, want[..20], "{level:?} short values of {:?}", k.kind);
                let mut g = vec![ValueGrad::<<DVec3 as Point>::G>::default(); 20];
                grads_at(level, &k, &p3, &mut g);
                let gv: Vec<u32> = g.iter().map(|g| g.value.to_bits()).collect();
                assert_eq!(gv, want[..20], "{level:?} short gradients of {:?}", k.kind);
                let mut long = vec![7.0f32; 50];
                values_at(level, &k, &p3, &mut long);
                let got: Vec<u32> = long[..37].iter().map(|x| x.to_bits()).collect();
                assert_eq!(got, want, "{level:?} long values of {:?}", k.kind);
                assert!(
                    long[37..].iter().all(|&x| x == 7.0),
                    "{level:?} wrote past the points"
                );
            }
        }
    }

    #[test]
    fn rejection_paths_and_tails() {
        // Many points in one cell and its neighbours (every lane of a chunk
        // draws a different number of times), lengths around the chunk size.
        for n in [1, 15, 16, 17, 33] {
            let p3: Vec<DVec3> = (0..n)
                .map(|i| DVec3::new(i as f64 * 0.37, -(i as f64) * 0.21, 0.5))
                .collect();
            for k in kernels::<3>(7, 1.0, 0) {
                check(&k, &p3);
            }
        }
    }
}
