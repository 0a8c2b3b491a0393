//! The impulses of a cell-based noise (sparse convolution, Gabor), either
//! drawn afresh per visit or cached across the points of a row.
//!
//! Sparse convolution and Gabor noise (lecture 8.5) visit, for every sample,
//! the 3x3 (3D: 3x3x3) block of cells around the sample's cell and draw each
//! cell's impulses from a generator seeded by the cell's hash. Neighbouring
//! samples of a row visit mostly the same cells, so a row drawing every
//! cell again spends most of its time in the hash, the Poisson count and the
//! random draws rather than in the kernel. [`Cached`] keeps the impulses of
//! the last cells visited (a direct-mapped cache of [`SLOTS`] cells keyed by
//! the raw cell index) and replays them.
//!
//! Both sources hand the impulses of a cell to the caller in the same order
//! with the same bits, so a noise evaluated through either gives identical
//! results: the row paths (`fill_row*`) are bit-identical to per-point
//! sampling (tested in each noise).

use crate::lattice::Cell;

/// Cells kept by a [`Cached`] source (a power of two).
pub(crate) const SLOTS: usize = 64;

/// A raw lattice cell index usable as a cache key.
pub(crate) trait CellKey: Copy + PartialEq {
    /// The cache slot of this cell, in `0..SLOTS`.
    fn slot(self) -> usize;
}

impl<const D: usize> CellKey for [i32; D] {
    #[inline(always)]
    fn slot(self) -> usize {
        // 2D: x + 21 y; 3D: x + 3 y + 9 z (the mixes the rows were tuned on).
        const MUL: [[u32; 3]; 2] = [[1, 21, 0], [1, 3, 9]];
        let m = &MUL[(D >= 3) as usize];
        let mut h = 0u32;
        for (a, &c) in self.iter().enumerate().take(3) {
            h = h.wrapping_add((c as u32).wrapping_mul(m[a]));
        }
        h as usize & (SLOTS - 1)
    }
}

/// A source of the impulses of a cell, `S` floats per impulse.
pub(crate) trait Impulses<K, const S: usize> {
    /// Calls `f` with each impulse of the cell with raw index `cell`, in
    /// generation order.
    fn each(&mut self, cell: K, f: impl FnMut(&[f32; S]));

    /// The most impulses a cell can hold.
    fn max_count(&self) -> usize;
}

/// Replays the impulses of recently visited cells from a cache, drawing a
/// cell from `G` only on a miss.
pub(crate) struct Cached<K, G, const S: usize> {
    gen: G,
    /// Floats per slot: `max_count * S`.
    cap: usize,
    keys: Vec<Option<K>>,
    /// Floats used in each slot.
    lens: Vec<usize>,
    data: Vec<[f32; S]>,
}

impl<K: CellKey, G: Impulses<K, S>, const S: usize> Cached<K, G, S> {
    /// An empty cache over the generator `gen`.
    pub(crate) fn new(gen: G) -> Self {
        let cap = gen.max_count();
        Cached {
            gen,
            cap,
            keys: vec![None; SLOTS],
            lens: vec![0; SLOTS],
            data: vec![[0.0; S]; SLOTS * cap],
        }
    }
}

impl<K: CellKey, G: Impulses<K, S>, const S: usize> Impulses<K, S> for Cached<K, G, S> {
    #[inline(always)]
    fn each(&mut self, cell: K, mut f: impl FnMut(&[f32; S])) {
        let slot = cell.slot();
        let start = slot * self.cap;
        if self.keys[slot] != Some(cell) {
            let mut n = 0;
            let (data, cap) = (&mut self.data[start..start + self.cap], self.cap);
            self.gen.each(cell, |imp| {
                // The generator never exceeds max_count; guard anyway.
                if n < cap {
                    data[n] = *imp;
                    n += 1;
                }
            });
            self.keys[slot] = Some(cell);
            self.lens[slot] = n;
        }
        for imp in &self.data[start..start + self.lens[slot]] {
            f(imp);
        }
    }

    fn max_count(&self) -> usize {
        self.cap
    }
}

/// The impulses of the `3^D` cells around a centre cell, gathered into
/// columns (structure of arrays) in visiting order, so that the distances
/// from a point to all of them are computed in one vectorisable pass.
///
/// Visiting order is the per-point loops' order: `z` outermost (3D), then
/// `y`, then `x`, each over offsets `-1, 0, 1`; within a cell, generation
/// order. Summing the hits in this order keeps per-point results bit for
/// bit.
pub(crate) struct Block<K, const S: usize, const D: usize> {
    centre: Option<K>,
    /// Impulse floats by column (`cols[c][j]` = float `c` of impulse `j`).
    pub(crate) cols: [Vec<f32>; S],
    /// The impulse's cell offset from the centre per axis (-1, 0 or 1).
    pub(crate) off: [Vec<f32>; D],
    /// The impulse's neighbour index in visiting order (`0..3^D`).
    pub(crate) cell: Vec<u8>,
}

impl<K: CellKey, const S: usize, const D: usize> Block<K, S, D> {
    /// An empty block.
    pub(crate) fn new() -> Self {
        Block {
            centre: None,
            cols: std::array::from_fn(|_| Vec::new()),
            off: std::array::from_fn(|_| Vec::new()),
            cell: Vec::new(),
        }
    }

    /// Number of impulses held.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.cell.len()
    }

    /// Makes the block hold the neighbourhood of `centre` (a no-op when it
    /// already does). `neighbour(k)` is the raw index and the offsets of
    /// neighbour `k` in visiting order.
    #[inline]
    pub(crate) fn gather(
        &mut self,
        centre: K,
        neighbour: impl Fn(usize) -> (K, [i32; D]),
        src: &mut impl Impulses<K, S>,
    ) {
        if self.centre == Some(centre) {
            return;
        }
        self.centre = Some(centre);
        for c in &mut self.cols {
            c.clear();
        }
        for o in &mut self.off {
            o.clear();
        }
        self.cell.clear();
        let cells = 3usize.pow(D as u32);
        for k in 0..cells {
            let (key, off) = neighbour(k);
            let Block {
                cols,
                off: offs,
                cell,
                ..
            } = self;
            src.each(key, |imp| {
                for (col, v) in cols.iter_mut().zip(imp) {
                    col.push(*v);
                }
                for (o, d) in offs.iter_mut().zip(off) {
                    o.push(d as f32);
                }
                cell.push(k as u8);
            });
        }
    }
}

/// Visits every impulse within reach (distance below 1 cell) of the point
/// split as `c`: the `3^D` cells around it (axis 0 fastest), skipping cells
/// entirely out of reach, calling `f(d, |d|^2, impulse)` with the offset `d`
/// from the impulse to the point (cell units). Sums run in axis order, so
/// every caller's result is fixed bit for bit.
#[inline(always)]
pub(crate) fn visit<const D: usize, const S: usize>(
    c: Cell<D>,
    src: &mut impl Impulses<[i32; D], S>,
    mut f: impl FnMut([f32; D], f32, &[f32; S]),
) {
    let fr = c.frac;
    let skip = out_of_reach(fr);
    for (k, &far) in skip[..cells(D)].iter().enumerate() {
        if far {
            continue;
        }
        let (cell, off) = neighbour(c.cell, k);
        // Offset of the point from the neighbouring cell's corner.
        let base: [f32; D] = std::array::from_fn(|a| fr[a] - off[a] as f32);
        src.each(cell, |imp| {
            let d: [f32; D] = std::array::from_fn(|a| base[a] - imp[a]);
            let mut s = d[0] * d[0];
            for x in &d[1..] {
                s += x * x;
            }
            if s < 1.0 {
                f(d, s, imp);
            }
        });
    }
}

/// Squared distance from a fraction `f` in `[0, 1)` to the neighbouring cell
/// at offset `o` in `{-1, 0, 1}` along one axis.
#[inline(always)]
pub(crate) fn axis_gap2(f: f32, o: i32) -> f32 {
    match o {
        -1 => f * f,
        0 => 0.0,
        _ => (1.0 - f) * (1.0 - f),
    }
}

/// The cells visited around a point: `3^D` (axis 0 fastest).
#[inline(always)]
pub(crate) const fn cells(d: usize) -> usize {
    3usize.pow(d as u32)
}

/// Neighbour `k` of `cell` (axis 0 fastest) and its offset.
#[inline(always)]
pub(crate) fn neighbour<const D: usize>(cell: [i32; D], k: usize) -> ([i32; D], [i32; D]) {
    // Plain loops, not `array::from_fn` (which can stay out of line) or a
    // power per axis: this runs for every cell of every point visited.
    let (mut key, mut off, mut r) = (cell, [0i32; D], k);
    for a in 0..D {
        off[a] = (r % 3) as i32 - 1;
        key[a] = cell[a].wrapping_add(off[a]);
        r /= 3;
    }
    (key, off)
}

/// Which of the `3^D` neighbours (`D` 2 or 3; axis 0 fastest) of a point
/// at fraction `fr` lie entirely out of reach: squared gaps summed from the
/// last axis down, `gap_0 + (gap_1 + (.. gap_{D-1}))`, at least 1. Each
/// axis' three gaps are computed once, and the sum over axes 1.. once per
/// three neighbours (they share it). Every caller skips the same cells, so
/// rows, points and gradients agree bit for bit.
#[inline(always)]
pub(crate) fn out_of_reach<const D: usize>(fr: [f32; D]) -> [bool; 27] {
    debug_assert!((2..=3).contains(&D));
    let gaps: [[f32; 3]; D] =
        std::array::from_fn(|a| [axis_gap2(fr[a], -1), 0.0, axis_gap2(fr[a], 1)]);
    let nb = cells(D);
    let mut tail = [0.0f32; 9];
    for (j, t) in tail[..nb / 3].iter_mut().enumerate() {
        let off = neighbour([0; D], 3 * j).1;
        let mut g = gaps[D - 1][(off[D - 1] + 1) as usize];
        for a in (1..D - 1).rev() {
            // (IEEE addition commutes: the same bits as `gap_a + g`.)
            g += gaps[a][(off[a] + 1) as usize];
        }
        *t = g;
    }
    let mut skip = [false; 27];
    for (k, sk) in skip[..nb].iter_mut().enumerate() {
        *sk = gaps[0][k % 3] + tail[k / 3] >= 1.0;
    }
    skip
}

/// Calls `f(j)` for every `j` with `dist[j] < 1`, in increasing order: a
/// branch-free compare into 32-bit masks, then one call per set bit (most
/// impulses of a block miss).
#[inline(always)]
pub(crate) fn for_hits(dist: &[f32], mut f: impl FnMut(usize)) {
    for (c, chunk) in dist.chunks(32).enumerate() {
        let mut bits = 0u32;
        for (l, &s) in chunk.iter().enumerate() {
            bits |= u32::from(s < 1.0) << l;
        }
        while bits != 0 {
            f(c * 32 + bits.trailing_zeros() as usize);
            bits &= bits - 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cell `c` holds `c.x mod 5` impulses `[c.x, c.y, k]`; counts visits.
    struct Counting {
        draws: usize,
    }

    impl Impulses<[i32; 2], 3> for Counting {
        fn each(&mut self, cell: [i32; 2], mut f: impl FnMut(&[f32; 3])) {
            self.draws += 1;
            for k in 0..cell[0].rem_euclid(5) {
                f(&[cell[0] as f32, cell[1] as f32, k as f32]);
            }
        }
        fn max_count(&self) -> usize {
            4
        }
    }

    fn collect(src: &mut impl Impulses<[i32; 2], 3>, cell: [i32; 2]) -> Vec<[f32; 3]> {
        let mut v = Vec::new();
        src.each(cell, |i| v.push(*i));
        v
    }

    #[test]
    fn cache_replays_exactly_what_the_generator_draws() {
        let mut direct = Counting { draws: 0 };
        let mut cached = Cached::new(Counting { draws: 0 });
        // A row's access pattern, then jumps that collide in the table.
        let mut cells: Vec<[i32; 2]> = (0..200)
            .flat_map(|i| (-1..=1).map(move |d| [i / 3 + d, 7]))
            .collect();
        cells.extend((0..50).map(|i| [i * SLOTS as i32, i % 3]));
        cells.extend([[i32::MIN, i32::MAX], [i32::MAX, 0]]);
        for &c in &cells {
            assert_eq!(collect(&mut cached, c), collect(&mut direct, c), "{c:?}");
        }
        // The row part hit the cache: far fewer draws than visits.
        assert_eq!(direct.draws, cells.len());
        assert!(cached.gen.draws < 130, "{}", cached.gen.draws);
    }
}
