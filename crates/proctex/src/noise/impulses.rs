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
