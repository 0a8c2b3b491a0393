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

use glam::{IVec2, IVec3};

/// Cells kept by a [`Cached`] source (a power of two).
pub(crate) const SLOTS: usize = 64;

/// A raw lattice cell index usable as a cache key.
pub(crate) trait CellKey: Copy + PartialEq {
    /// The cache slot of this cell, in `0..SLOTS`.
    fn slot(self) -> usize;
}

impl CellKey for IVec2 {
    #[inline(always)]
    fn slot(self) -> usize {
        // Consecutive x (a row) map to consecutive slots; rows above and
        // below land a third of the table away.
        (self.x as u32).wrapping_add((self.y as u32).wrapping_mul(21)) as usize & (SLOTS - 1)
    }
}

impl CellKey for IVec3 {
    #[inline(always)]
    fn slot(self) -> usize {
        // Base 3: the 27 cells around a point get 27 distinct slots, and a
        // step of one cell along any axis only reuses slots of cells the
        // block has left.
        (self.x as u32)
            .wrapping_add((self.y as u32).wrapping_mul(3))
            .wrapping_add((self.z as u32).wrapping_mul(9)) as usize
            & (SLOTS - 1)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Cell `c` holds `c.x mod 5` impulses `[c.x, c.y, k]`; counts visits.
    struct Counting {
        draws: usize,
    }

    impl Impulses<IVec2, 3> for Counting {
        fn each(&mut self, cell: IVec2, mut f: impl FnMut(&[f32; 3])) {
            self.draws += 1;
            for k in 0..cell.x.rem_euclid(5) {
                f(&[cell.x as f32, cell.y as f32, k as f32]);
            }
        }
        fn max_count(&self) -> usize {
            4
        }
    }

    fn collect(src: &mut impl Impulses<IVec2, 3>, cell: IVec2) -> Vec<[f32; 3]> {
        let mut v = Vec::new();
        src.each(cell, |i| v.push(*i));
        v
    }

    #[test]
    fn cache_replays_exactly_what_the_generator_draws() {
        let mut direct = Counting { draws: 0 };
        let mut cached = Cached::new(Counting { draws: 0 });
        // A row's access pattern, then jumps that collide in the table.
        let mut cells: Vec<IVec2> = (0..200)
            .flat_map(|i| (-1..=1).map(move |d| IVec2::new(i / 3 + d, 7)))
            .collect();
        cells.extend((0..50).map(|i| IVec2::new(i * SLOTS as i32, i % 3)));
        cells.extend([IVec2::new(i32::MIN, i32::MAX), IVec2::new(i32::MAX, 0)]);
        for &c in &cells {
            assert_eq!(collect(&mut cached, c), collect(&mut direct, c), "{c}");
        }
        // The row part hit the cache: far fewer draws than visits.
        assert_eq!(direct.draws, cells.len());
        assert!(cached.gen.draws < 130, "{}", cached.gen.draws);
    }
}
