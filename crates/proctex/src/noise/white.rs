//! White noise (lecture 8.1): one independent random value per lattice cell.
//!
//! White noise has an unbounded spectrum: values in different cells are
//! uncorrelated. It is piecewise constant (constant inside each cell of side
//! `1 / frequency`, discontinuous across cell faces), so its gradient is zero
//! almost everywhere; [`Field::<DVec2>::sample_grad`](crate::field::Field<DVec2>::sample_grad)
//! returns exactly that (zero), and `has_analytic_gradient()` is `true`.
//!
//! Two implementations:
//!
//! - [`TableWhiteNoise`]: the lecture's table method. Precomputed tables
//!   `RandomTab` ([`RANDOMTABLEN`] values uniform in `[-1, 1]`) and one random
//!   permutation `Ind[axis]` of `0..ILEN` per axis, all drawn from the seed at
//!   construction. For the scaled point `q = p * frequency` with cell
//!   `c = floor(q)`, `LOWBITS(q)` is `c mod ILEN`: the k = 8 lowest bits of the
//!   two's-complement cell index (with `frequency = 2^s` this is the
//!   fixed-point value of `p` with `s` fractional bits, bits `s .. s+8`).
//!   Then `i = HASH(Indx[LOWBITS(x)], Indy[LOWBITS(y)], Indz[LOWBITS(z)])`
//!   with `HASH(a, b, c) = a + 97 b + 9973 c` and the value is
//!   `RandomTab[i mod RANDOMTABLEN]`. Only the low bits of the cell enter, so
//!   **the field repeats with period [`ILEN`] cells along every axis**.
//! - [`WhiteNoise`]: a modern integer-hash white noise,
//!   `to_signed_unit(hash(seed, cell))` ([`crate::hash`]): no tables, every
//!   bit of the cell index enters, so it does not repeat before the cell
//!   index wraps at 2^32.
//!
//! Output range of both: `[-1, 1]`, tight (values are uniform over the range;
//! the hash version reaches both ends).
//!
//! Non-finite input (after scaling) returns `0` with zero gradient.

use super::{check_frequency, lattice_field, NoiseError};
use crate::field::{arr, arr32, Dim, Dims, Field, GradVec, Point, PointOf, Reseed, ValueGrad};
use crate::hash::CellRng;
use crate::kernel::{node, Kind, Lattice};
use crate::lattice::{Cell, Period};
use crate::seed::Seed;

/// Length of each permutation table `Ind[axis]` of the table method (2^8, so
/// `LOWBITS` keeps 8 bits); the table white noise repeats every `ILEN` cells.
pub const ILEN: usize = 256;
/// Length of the table of random values `RandomTab`.
pub const RANDOMTABLEN: usize = 1024;
/// Per-axis multipliers of the table method's `HASH(a, b, c) = a + 97 b + 9973 c`.
pub const TABLE_HASH_MUL: [u32; 3] = [1, 97, 9973];

/// Parameters of both white noises.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhiteParams<const D: usize> {
    /// Source of randomness. Default `Seed(0)`.
    pub seed: Seed,
    /// Cells per field unit (a cell is `1 / frequency` wide). Default 1;
    /// allowed `1.2e-38 ..= 3.4e38`.
    pub frequency: f64,
    /// Optional period per axis, in cells (0 = not periodic). Default none.
    pub period: Period<D>,
}

impl<const D: usize> Default for WhiteParams<D> {
    fn default() -> Self {
        WhiteParams {
            seed: Seed(0),
            frequency: 1.0,
            period: Period::NONE,
        }
    }
}

/// Integer-hash white noise: value `to_signed_unit(hash(seed, cell))` in
/// `[-1, 1]`, constant per cell. See the [module docs](self).
///
/// ```
/// use proctex::noise::white::{WhiteNoise2, WhiteParams};
/// use proctex::field::Field;
/// let n = WhiteNoise2::new(WhiteParams { frequency: 8.0, ..Default::default() }).unwrap();
/// let v = n.sample(glam::Vec2::new(0.3, 0.7));
/// assert!((-1.0..=1.0).contains(&v));
/// ```
#[derive(Clone, Debug)]
pub struct WhiteNoise<const D: usize> {
    params: WhiteParams<D>,
    kernel: Lattice<D>,
}

/// 2D integer-hash white noise.
pub type WhiteNoise2 = WhiteNoise<2>;
/// 3D integer-hash white noise.
pub type WhiteNoise3 = WhiteNoise<3>;
/// 4D hash white noise.
pub type WhiteNoise4 = WhiteNoise<4>;

impl<const D: usize> WhiteNoise<D> {
    /// A white noise with the given parameters.
    ///
    /// # Errors
    /// [`NoiseError::Range`] when `frequency` is outside its range.
    pub fn new(params: WhiteParams<D>) -> Result<Self, NoiseError> {
        check_frequency(params.frequency)?;
        Ok(Self::build(params))
    }

    fn build(params: WhiteParams<D>) -> Self {
        let kernel = Lattice {
            kind: Kind::White,
            seed: params.seed.hash32(),
            freq: params.frequency,
            freq32: params.frequency as f32,
            period: params.period,
            norm: 1.0,
        };
        WhiteNoise { params, kernel }
    }

    /// The parameters this noise was built with.
    #[must_use]
    pub fn params(&self) -> &WhiteParams<D> {
        &self.params
    }
}

impl<const D: usize> Reseed for WhiteNoise<D> {
    fn reseed(&self, seed: Seed) -> Self {
        Self::build(WhiteParams {
            seed,
            ..self.params
        })
    }
}

/// The lecture's table white noise (RandomTab, Ind permutations, LOWBITS,
/// HASH): value in `[-1, 1]`, constant per cell, periodic with [`ILEN`]
/// cells on every axis. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct TableWhiteNoise<const D: usize> {
    params: WhiteParams<D>,
    freq: f64,
    freq32: f32,
    random_tab: Box<[f32; RANDOMTABLEN]>,
    ind: [[u16; ILEN]; D],
}

/// 2D table white noise.
pub type TableWhiteNoise2 = TableWhiteNoise<2>;
/// 3D table white noise.
pub type TableWhiteNoise3 = TableWhiteNoise<3>;

impl<const D: usize> TableWhiteNoise<D> {
    /// A table white noise; the tables are drawn from `params.seed`.
    ///
    /// # Errors
    /// [`NoiseError::Range`] when `frequency` is outside its range;
    /// [`NoiseError::Dimension`] for `D = 4` (the lecture's table hash has
    /// multipliers for three axes).
    pub fn new(params: WhiteParams<D>) -> Result<Self, NoiseError> {
        if D > TABLE_HASH_MUL.len() {
            return Err(NoiseError::Dimension {
                noise: "table white noise",
                dims: D,
            });
        }
        check_frequency(params.frequency)?;
        Ok(Self::build(params))
    }

    fn build(params: WhiteParams<D>) -> Self {
        let mut rng = CellRng::new(params.seed.hash32());
        let mut random_tab = Box::new([0.0f32; RANDOMTABLEN]);
        for v in random_tab.iter_mut() {
            *v = rng.next_signed();
        }
        // Fisher-Yates shuffles of the identity.
        let ind = std::array::from_fn(|_| {
            let mut p: [u16; ILEN] = std::array::from_fn(|i| i as u16);
            for i in (1..ILEN).rev() {
                let j = ((u64::from(rng.next_u32()) * (i as u64 + 1)) >> 32) as usize;
                p.swap(i, j);
            }
            p
        });
        TableWhiteNoise {
            params,
            freq: params.frequency,
            freq32: params.frequency as f32,
            random_tab,
            ind,
        }
    }

    /// The parameters this noise was built with.
    #[must_use]
    pub fn params(&self) -> &WhiteParams<D> {
        &self.params
    }

    /// `LOWBITS`: the cell index modulo [`ILEN`] (its 8 low bits).
    #[inline(always)]
    #[must_use]
    pub const fn lowbits(cell: i32) -> usize {
        (cell as u32 as usize) & (ILEN - 1)
    }

    /// Value (in `[-1, 1]`) and zero gradient of the cell.
    #[inline(always)]
    fn eval_grad(&self, cell: [i32; D], _frac: [f32; D]) -> (f32, [f32; D]) {
        let c = node(&self.params.period, cell, [0; D]);
        let mut i = 0u32;
        for a in 0..D {
            let perm = u32::from(self.ind[a][Self::lowbits(c[a])]);
            i = i.wrapping_add(TABLE_HASH_MUL[a].wrapping_mul(perm));
        }
        (self.random_tab[i as usize % RANDOMTABLEN], [0.0; D])
    }
}

impl<const D: usize> Reseed for TableWhiteNoise<D> {
    fn reseed(&self, seed: Seed) -> Self {
        Self::build(WhiteParams {
            seed,
            ..self.params
        })
    }
}

lattice_field!(WhiteNoise);

/// The table method has no kernel: every entry point samples per point
/// (the batch entries are the trait's defaults).
impl<const D: usize> Field<PointOf<D>> for TableWhiteNoise<D>
where
    Dim<D>: Dims,
{
    fn sample(&self, p: <PointOf<D> as Point>::F32) -> f32 {
        let q: [f32; D] = arr32(p).map(|x| x * self.freq32);
        if !q.iter().all(|x| x.is_finite()) {
            return 0.0;
        }
        self.eval_grad(Cell::from_f32(q).cell, [0.0; D]).0
    }
    fn sample64(&self, p: PointOf<D>) -> f32 {
        let q: [f64; D] = arr(p).map(|x| x * self.freq);
        if !q.iter().all(|x| x.is_finite()) {
            return 0.0;
        }
        self.eval_grad(Cell::from_f64(q).cell, [0.0; D]).0
    }
    fn sample_grad64(&self, p: PointOf<D>) -> ValueGrad<<PointOf<D> as Point>::G> {
        ValueGrad::new(self.sample64(p), GradVec::from_fn(|_| 0.0))
    }
    fn sample_grad(&self, p: <PointOf<D> as Point>::F32) -> ValueGrad<<PointOf<D> as Point>::G> {
        ValueGrad::new(self.sample(p), GradVec::from_fn(|_| 0.0))
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Field;
    use crate::noise::testutil::*;
    use glam::{DVec2, DVec3, Vec2, Vec3};

    fn p2(seed: u64, freq: f64) -> WhiteParams<2> {
        WhiteParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::NONE,
        }
    }
    fn p3(seed: u64, freq: f64) -> WhiteParams<3> {
        WhiteParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::NONE,
        }
    }

    #[test]
    fn ranges_are_tight() {
        let h2 = WhiteNoise2::new(p2(1, 1.0)).unwrap();
        let t2 = TableWhiteNoise2::new(p2(1, 1.0)).unwrap();
        let h3 = WhiteNoise3::new(p3(1, 1.0)).unwrap();
        let t3 = TableWhiteNoise3::new(p3(1, 1.0)).unwrap();
        for (name, v) in [
            ("hash2", grid2(&h2, 256, 1.0)),
            ("table2", grid2(&t2, 256, 1.0)),
            ("hash3", grid3(&h3, 256, 1.0)),
            ("table3", grid3(&t3, 256, 1.0)),
        ] {
            let max = check_range(&v, 1.0, name);
            assert!(max > 0.99, "{name}: max {max}");
            let mean = v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
            // The table method's mean is that of its 1024 table entries.
            let tol = if name.starts_with("table") {
                0.06
            } else {
                0.02
            };
            assert!(mean.abs() < tol, "{name}: mean {mean}");
        }
    }

    #[test]
    fn table_method_repeats_with_period_ilen_hash_does_not() {
        let l = ILEN as f64;
        let t2 = TableWhiteNoise2::new(p2(5, 1.0)).unwrap();
        let h2 = WhiteNoise2::new(p2(5, 1.0)).unwrap();
        let t3 = TableWhiteNoise3::new(p3(5, 1.0)).unwrap();
        let h3 = WhiteNoise3::new(p3(5, 1.0)).unwrap();
        let (mut hash_same, mut half_same, mut n) = (0, 0, 0);
        for j in 0..40 {
            for i in 0..40 {
                let p = DVec2::new(i as f64 * 7.3 - 100.0, j as f64 * 5.1 + 3.0);
                for e in [DVec2::X, DVec2::Y] {
                    assert_eq!(t2.sample64(p), t2.sample64(p + e * l));
                    hash_same += usize::from(h2.sample64(p) == h2.sample64(p + e * l));
                    half_same += usize::from(t2.sample64(p) == t2.sample64(p + e * l / 2.0));
                    n += 1;
                }
                let q = DVec3::new(p.x, p.y, (i * j) as f64 * 0.37);
                for e in [DVec3::X, DVec3::Y, DVec3::Z] {
                    assert_eq!(t3.sample64(q), t3.sample64(q + e * l));
                    hash_same += usize::from(h3.sample64(q) == h3.sample64(q + e * l));
                }
            }
        }
        // Any coincidences are ties among 2^24 (hash) or 1024 (table) values.
        assert!(hash_same <= 2, "hash noise repeated {hash_same} times");
        assert!(
            half_same * 50 < n,
            "table noise repeats at ILEN/2: {half_same}/{n}"
        );
        // The hash noise does not repeat at 2^16 either, only at 2^32.
        let far = 65_536.0;
        let same = (0..1000)
            .filter(|&i| {
                let p = DVec2::new(i as f64, 0.5);
                h2.sample64(p) == h2.sample64(p + DVec2::X * far)
            })
            .count();
        assert!(same <= 1);
        let p = DVec2::new(3.5, 0.5);
        assert_eq!(h2.sample64(p), h2.sample64(p + DVec2::X * 4_294_967_296.0));
    }

    #[test]
    fn lowbits_takes_the_cell_index_mod_ilen() {
        assert_eq!(TableWhiteNoise2::lowbits(0), 0);
        assert_eq!(TableWhiteNoise2::lowbits(255), 255);
        assert_eq!(TableWhiteNoise2::lowbits(256), 0);
        assert_eq!(TableWhiteNoise2::lowbits(-1), 255);
        // With frequency 2^s the cell index is x's fixed-point value with s
        // fractional bits: at frequency 4, x and x + 64 share LOWBITS.
        let t = TableWhiteNoise2::new(p2(2, 4.0)).unwrap();
        let p = Vec2::new(1.3, 2.9);
        assert_eq!(t.sample(p), t.sample(p + Vec2::new(64.0, 0.0)));
        assert_ne!(t.sample(p), t.sample(p + Vec2::new(0.25, 0.0)));
    }

    #[test]
    fn constant_per_cell_with_zero_gradient() {
        let h = WhiteNoise3::new(p3(9, 2.0)).unwrap();
        let t = TableWhiteNoise2::new(p2(9, 2.0)).unwrap();
        assert!(h.has_analytic_gradient() && t.has_analytic_gradient());
        for i in 0..50 {
            let c = DVec3::new(i as f64, (i * 3) as f64, -(i as f64)) * 0.5;
            let v = h.sample64(c + DVec3::splat(0.01));
            assert_eq!(v, h.sample64(c + DVec3::new(0.49, 0.2, 0.3)));
            let g = h.sample_grad64(c + DVec3::splat(0.25));
            assert_eq!((g.value, g.grad), (v, Vec3::ZERO));
            let c2 = c.truncate();
            let g = t.sample_grad64(c2 + DVec2::splat(0.25));
            assert_eq!(g.value, t.sample64(c2 + DVec2::splat(0.01)));
            assert_eq!(g.grad, Vec2::ZERO);
        }
    }

    #[test]
    fn seeds_decorrelate() {
        for (a, b) in [
            (
                grid2(&WhiteNoise2::new(p2(1, 1.0)).unwrap(), 256, 1.0),
                grid2(&WhiteNoise2::new(p2(2, 1.0)).unwrap(), 256, 1.0),
            ),
            (
                grid2(&TableWhiteNoise2::new(p2(1, 1.0)).unwrap(), 256, 1.0),
                grid2(&TableWhiteNoise2::new(p2(2, 1.0)).unwrap(), 256, 1.0),
            ),
            (
                grid3(&TableWhiteNoise3::new(p3(1, 1.0)).unwrap(), 256, 1.0),
                grid3(&TableWhiteNoise3::new(p3(2, 1.0)).unwrap(), 256, 1.0),
            ),
        ] {
            let r = pearson(&a, &b);
            assert!(r.abs() < 0.05, "r = {r}");
            // Neighbouring cells are uncorrelated too (white spectrum).
            let r1 = pearson(&a[..a.len() - 1], &a[1..]);
            assert!(r1.abs() < 0.05, "lag-1 r = {r1}");
        }
    }

    #[test]
    fn periodic_variants_tile() {
        let per = Period([3, 5, 7]);
        let h = WhiteNoise3::new(WhiteParams {
            period: per,
            ..p3(4, 2.0)
        })
        .unwrap();
        let t = TableWhiteNoise3::new(WhiteParams {
            period: per,
            ..p3(4, 2.0)
        })
        .unwrap();
        for i in 0..300 {
            let p = Vec3::new(
                i as f32 * 0.375,
                i as f32 * 0.218_75 - 30.0,
                i as f32 * 0.125,
            );
            for (a, pa) in [(0, 1.5f32), (1, 2.5), (2, 3.5)] {
                let mut q = p;
                q[a] += pa;
                assert_eq!(h.sample(p), h.sample(q));
                assert_eq!(t.sample(p), t.sample(q));
            }
        }
    }

    #[test]
    fn non_finite_and_huge_input() {
        let h = WhiteNoise2::new(p2(3, 1.0)).unwrap();
        let t = TableWhiteNoise3::new(p3(3, 1.0)).unwrap();
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(h.sample64(DVec2::new(v, 1.0)), 0.0);
            assert_eq!(t.sample64(DVec3::new(1.0, 2.0, v)), 0.0);
            assert_eq!(h.sample(Vec2::new(v as f32, 1.0)), 0.0);
        }
        // Scaling overflow in f32 is non-finite too.
        let big = WhiteNoise2::new(p2(3, 1e30)).unwrap();
        assert_eq!(big.sample(Vec2::new(1e10, 0.0)), 0.0);
        // At 1e9 the f64 path still resolves single cells.
        let vals: Vec<f32> = (0..200)
            .map(|k| h.sample64(DVec2::new(1e9 + k as f64 + 0.5, -1e9)))
            .collect();
        let distinct = vals.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(distinct >= 198);
    }

    #[test]
    fn invalid_frequency_is_rejected() {
        for f in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
            let e = WhiteNoise2::new(p2(0, f)).unwrap_err();
            assert!(matches!(
                e,
                NoiseError::Range(crate::param::RangeError {
                    name: "frequency",
                    ..
                })
            ));
            assert!(TableWhiteNoise3::new(p3(0, f)).is_err());
        }
    }

    #[test]
    fn deterministic_and_reseedable() {
        let a = TableWhiteNoise2::new(p2(8, 3.0)).unwrap();
        let b = TableWhiteNoise2::new(p2(7, 3.0)).unwrap().reseed(Seed(8));
        assert_eq!(grid2(&a, 32, 0.3), grid2(&b, 32, 0.3));
        let a = WhiteNoise3::new(p3(8, 3.0)).unwrap();
        let b = WhiteNoise3::new(p3(7, 3.0)).unwrap().reseed(Seed(8));
        assert_eq!(grid3(&a, 32, 0.3), grid3(&b, 32, 0.3));
    }
}
