//! The lecture's node data (`kernel::gradient::lecture_node`: a unit
//! gradient by rejection in the unit ball, then a node value) for every
//! corner of a point chunk at once, with the rejection loop compacted.
//!
//! Why: a node accepts its first draw with probability `pi / 4` (2D) or
//! `pi / 6` (3D), 1.3 or 1.9 draws on average, but a lane loop that runs
//! until all of its lanes have accepted pays for the slowest lane: about 6
//! draws per node for 16 lanes in 3D. Here the `2^D * L` nodes of a chunk
//! form one dense list of (node index, stream state): each round draws
//! once for every listed node in blocks of [`BLOCK`] lanes (the accept
//! test only), records each node's state before the draw, and keeps the
//! rejected nodes, in order, for the next round, until none is left (or
//! [`MAX_TRIES`]). A final pass replays every node's accepted draw from
//! its recorded state, normalises it (`cand * (1 / sqrt(r2))`) and draws
//! the node value: the reference's operations on the reference's inputs,
//! so every bit is the reference's.

// Lane and axis loops index several arrays in lock step, one loop per
// operation: the shape the compiler vectorises.
#![allow(clippy::needless_range_loop)]

use crate::hash::{lowbias32, to_signed_unit};
use crate::kernel::gradient::MAX_TRIES;

/// Nodes of one chunk at most: `2^3` corners of [`super::points::LANES`]
/// points (2D chunks use the first half). A power of two below 256 (node
/// indices are `u8`, masked).
pub(super) const NODES: usize = 8 * super::points::LANES;

/// Lanes per draw block (one AVX2 register of u32 / f32).
const BLOCK: usize = 8;

/// The node data of a chunk, node `c * L + l` for corner `c` (axis 0
/// fastest) of lane `l`.
pub(super) struct Nodes<const D: usize> {
    /// Unit gradient components per axis.
    pub g: [[f32; NODES]; D],
    /// Node values (`amp * uniform[-1, 1]`; zeros when `amp == 0`).
    pub d: [f32; NODES],
}

impl<const D: usize> Nodes<D> {
    /// All zeros.
    pub(super) fn new() -> Self {
        Nodes {
            g: [[0.0; NODES]; D],
            d: [0.0; NODES],
        }
    }
}

/// `CellRng`'s state step.
#[inline(always)]
fn step(s: u32) -> u32 {
    s.wrapping_mul(747_796_405).wrapping_add(2_891_336_453)
}

/// One rejection draw per node in the first `blocks` blocks of `cur`: the
/// state after the draw into `next`, 1 into `ok` where the candidate
/// (`D` `next_signed` values) lies in the reference's accepted shell.
/// (One loop over the lanes with the axes inside, the shape the compiler
/// vectorises; fixed 8-lane blocks were unrolled and left scalar.)
#[inline(always)]
fn accept<const D: usize>(
    cur: &[u32; NODES],
    next: &mut [u32; NODES],
    ok: &mut [u32; NODES],
    blocks: usize,
) {
    let m = (blocks * BLOCK).min(NODES);
    for l in 0..m {
        let mut s = cur[l];
        let mut q = 0.0f32;
        for a in 0..D {
            s = step(s);
            let x = to_signed_unit(lowbias32(s));
            q = if a == 0 { x * x } else { q + x * x };
        }
        ok[l] = u32::from(q <= 1.0 && q > 1e-6);
        next[l] = s;
    }
}

/// `lecture_node(seeds[i], amp)` for the first `n` nodes (`n` at most
/// [`NODES`]) into `out`.
#[inline(always)]
pub(super) fn lecture_nodes<const D: usize>(
    seeds: &[u32; NODES],
    n: usize,
    amp: f32,
    out: &mut Nodes<D>,
) {
    let n = n.min(NODES);
    // Per node: the stream state before its accepted draw.
    let mut acc = *seeds;
    // The nodes still drawing, densely: node index and current state.
    let mut idx = [0u8; NODES];
    let mut cur = *seeds;
    let mut next = [0u32; NODES];
    let mut ok = [0u32; NODES];
    // The first round lists every node in order: its pre-draw state is
    // already in `acc`.
    accept::<D>(&cur, &mut next, &mut ok, n.div_ceil(BLOCK));
    let mut np = 0;
    for j in 0..n {
        idx[np & (NODES - 1)] = j as u8;
        cur[np & (NODES - 1)] = next[j];
        np += (ok[j] ^ 1) as usize;
    }
    let mut tries = 1;
    while np > 0 && tries < MAX_TRIES {
        accept::<D>(&cur, &mut next, &mut ok, np.div_ceil(BLOCK));
        // Record every listed node's pre-draw state (final for the
        // accepted ones) and keep the rejected ones, in order.
        let mut left = 0;
        for j in 0..np.min(NODES) {
            let i = idx[j];
            acc[usize::from(i) & (NODES - 1)] = cur[j];
            idx[left & (NODES - 1)] = i;
            cur[left & (NODES - 1)] = next[j];
            left += (ok[j] ^ 1) as usize;
        }
        np = left;
        tries += 1;
    }
    // Nodes that never accepted take the reference's fallback `(1, 0, ..)`.
    let mut failed = [0u32; NODES];
    for &i in &idx[..np.min(NODES)] {
        failed[usize::from(i) & (NODES - 1)] = 1;
    }
    // The accepted draw again, normalised as the reference does, then the
    // value draw from the state after it.
    let m = (n.div_ceil(BLOCK) * BLOCK).min(NODES);
    for l in 0..m {
        let mut s = acc[l];
        let mut c = [0.0f32; D];
        let mut q = 0.0f32;
        for (a, x) in c.iter_mut().enumerate() {
            s = step(s);
            *x = to_signed_unit(lowbias32(s));
            q = if a == 0 { *x * *x } else { q + *x * *x };
        }
        let inv = 1.0 / q.sqrt();
        for a in 0..D {
            let fallback = if a == 0 { 1.0 } else { 0.0 };
            out.g[a][l] = if failed[l] != 0 { fallback } else { c[a] * inv };
        }
        if amp != 0.0 {
            out.d[l] = to_signed_unit(lowbias32(step(s))) * amp;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::gradient::lecture_node;

    /// Every node equals `lecture_node` bit for bit, including streams that
    /// need many draws (a chunk of mixed seeds) and every fallback-free
    /// acceptance count; both dimensions, with and without node values.
    #[test]
    fn nodes_equal_the_reference() {
        for seed in 0..64u32 {
            let mut st = [0u32; NODES];
            for (i, s) in st.iter_mut().enumerate() {
                *s = lowbias32(seed.wrapping_mul(977).wrapping_add(i as u32));
            }
            for amp in [0.0f32, 0.6] {
                check::<2>(st, 4 * super::super::points::LANES, amp);
                check::<3>(st, NODES, amp);
            }
        }
    }

    fn check<const D: usize>(st: [u32; NODES], n: usize, amp: f32) {
        let mut got = Nodes::<D>::new();
        lecture_nodes::<D>(&st, n, amp, &mut got);
        for i in 0..n {
            let (g, d) = lecture_node::<D>(st[i], amp);
            for a in 0..D {
                assert_eq!(got.g[a][i].to_bits(), g[a].to_bits(), "node {i} axis {a}");
            }
            // With `amp == 0` the reference's value is `±0.0` and unused.
            if amp != 0.0 {
                assert_eq!(got.d[i].to_bits(), d.to_bits(), "node {i} value");
            }
        }
    }
}
