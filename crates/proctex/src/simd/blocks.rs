//! The per-thread cache of node-data blocks: the random data (gradients,
//! values) of the lattice nodes a row touches, keyed exactly by the noise,
//! the row's cell range and the fixed-axis node, so the rows of a grid and
//! the octaves of a fractal sum over it share them.

use super::plan::RowRange;
use std::cell::RefCell;

/// What a node-data block depends on, compared exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BlockKey {
    pub noise: NoiseKey,
    pub range: RowRange,
    pub node: [i32; 2],
}

impl BlockKey {
    #[inline(always)]
    fn slot(&self) -> usize {
        let n = &self.noise;
        let mut h = u64::from(n.tag) | u64::from(n.seed) << 8;
        for v in [
            u64::from(n.period[0]) | u64::from(n.period[1]) << 32,
            u64::from(n.period[2]) | u64::from(n.amp) << 32,
            u64::from(self.range.cmin as u32) | (self.range.span as u64) << 32,
            u64::from(self.node[0] as u32) | u64::from(self.node[1] as u32) << 32,
        ] {
            h = (h ^ v).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            h ^= h >> 29;
        }
        (h as usize) % CACHE_BLOCKS
    }
}

/// The parameters that determine a noise's node data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NoiseKey {
    pub tag: u8,
    pub seed: u32,
    pub period: [u32; 3],
    pub amp: u32,
}

/// Slots of the per-thread block cache (direct-mapped by a hash of the key).
const CACHE_BLOCKS: usize = 256;

/// A cache slot: the key and its block.
type Slot = Option<(BlockKey, Vec<f32>)>;

thread_local! {
    /// A per-thread cache of node-data blocks: rows of a grid (and the
    /// octaves of a fractal sum over it) share the blocks of their
    /// fixed-axis nodes.
    static CACHE: RefCell<Vec<Slot>> = const { RefCell::new(Vec::new()) };
}

/// Runs `use_block` on the block for `key`, built with `build` if it is not
/// cached.
#[inline(always)]
pub(crate) fn with_block(
    key: BlockKey,
    build: impl FnOnce() -> Vec<f32>,
    use_block: impl FnOnce(&[f32]),
) {
    let slot = key.slot();
    let hit = CACHE.with(|c| {
        let c = c.borrow();
        match c.get(slot) {
            Some(Some((k, b))) if *k == key => {
                use_block(b);
                None
            }
            _ => Some(use_block),
        }
    });
    let Some(use_block) = hit else {
        return;
    };
    let b = build();
    use_block(&b);
    CACHE.with(|c| {
        if let Ok(mut c) = c.try_borrow_mut() {
            if c.is_empty() {
                c.resize_with(CACHE_BLOCKS, || None);
            }
            c[slot] = Some((key, b));
        }
    });
}

/// A node-data block of one row and one fixed-axis node combination: for
/// each of `C` components, a table over the row's x nodes `cmin - 1 ..=
/// cmax + 2` (index `m = x - cmin + 1`, filled by `node(m)`), padded to
/// [`RowRange::table_len`].
#[inline]
pub(crate) fn node_block<const C: usize>(
    range: RowRange,
    mut node: impl FnMut(usize) -> [f32; C],
) -> Vec<f32> {
    let len = range.table_len();
    let mut data = vec![0.0f32; len * C];
    for m in 0..range.nodes() {
        for (c, x) in node(m).into_iter().enumerate() {
            data[c * len + m] = x;
        }
    }
    data
}
