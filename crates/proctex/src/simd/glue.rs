//! The bridge from the noise types' batch methods (`fill_row`,
//! `fill_row_grad`, `fill_grid`) to the row kernels: picks the level, builds
//! the per-row node tables (through a small cache shared by the rows of a
//! grid), and falls back to the scalar reference code where a kernel does
//! not apply.

use super::perlin::{self as gk, Fixed, NodeTables, Out, Row2, Row3, Weights};
use super::rows::RowRange;
use super::vector::split_q;
use super::{active, Level};
use crate::field::{Field2, Field3, Grad2, Grad3};
use crate::noise::common::hash_cell;
use crate::noise::perlin::{lecture_node, lecture_weights, Perlin};
use glam::{DVec2, DVec3, Vec2, Vec3};

/// Node-data blocks of recent fixed-axis node coordinates (`y` or `(y, z)`),
/// valid for one x range.
#[derive(Default)]
pub(crate) struct BlockCache {
    range: Option<RowRange>,
    blocks: Vec<([i32; 2], Vec<f32>)>,
}

impl BlockCache {
    /// The block for `key`, built by `build(range)` if not cached.
    fn get(&mut self, range: RowRange, key: [i32; 2], build: impl FnOnce() -> Vec<f32>) -> &[f32] {
        if self.range != Some(range) {
            self.range = Some(range);
            self.blocks.clear();
        }
        if let Some(i) = self.blocks.iter().position(|(k, _)| *k == key) {
            return &self.blocks[i].1;
        }
        if self.blocks.len() >= 8 {
            self.blocks.remove(0);
        }
        self.blocks.push((key, build()));
        &self.blocks.last().expect("just pushed").1
    }
}

/// A noise with 2D row kernels.
pub(crate) trait Rows2: Field2 {
    /// Fills `n` samples of the row through the kernels at `level`; false
    /// (and nothing written) when they do not apply.
    ///
    /// # Safety
    /// `out`'s pointers must be valid for `n` writes.
    unsafe fn rows2(
        &self,
        level: Level,
        origin: DVec2,
        dx: f64,
        n: usize,
        out: Out<2>,
        cache: &mut BlockCache,
    ) -> bool;
}

/// A noise with 3D row kernels (rows along x).
pub(crate) trait Rows3: Field3 {
    /// As [`Rows2::rows2`], for a row `origin + i * (dx, 0, 0)`.
    ///
    /// # Safety
    /// `out`'s pointers must be valid for `n` writes.
    unsafe fn rows3(
        &self,
        level: Level,
        origin: DVec3,
        dx: f64,
        n: usize,
        out: Out<3>,
        cache: &mut BlockCache,
    ) -> bool;
}

/// `fill_row` at `level` (the scalar reference loop for `Level::Scalar`).
pub(crate) fn fill_row2_at<N: Rows2>(
    f: &N,
    level: Level,
    origin: DVec2,
    dx: f64,
    out: &mut [f32],
    cache: &mut BlockCache,
) {
    let o = Out {
        v: out.as_mut_ptr(),
        g: None,
    };
    // SAFETY: `o` points into `out`, `out.len()` values.
    if level > Level::Scalar && unsafe { f.rows2(level, origin, dx, out.len(), o, cache) } {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y));
    }
}

/// `fill_row_grad` at `level`.
pub(crate) fn fill_row_grad2_at<N: Rows2>(
    f: &N,
    level: Level,
    origin: DVec2,
    dx: f64,
    out: &mut [Grad2],
) {
    let n = out.len();
    let mut buf = vec![0.0f32; 3 * n];
    let (v, g) = buf.split_at_mut(n);
    let (gx, gy) = g.split_at_mut(n);
    let o = Out {
        v: v.as_mut_ptr(),
        g: Some([gx.as_mut_ptr(), gy.as_mut_ptr()]),
    };
    let mut cache = BlockCache::default();
    // SAFETY: the pointers cover `n` values each.
    if level > Level::Scalar && unsafe { f.rows2(level, origin, dx, n, o, &mut cache) } {
        for (i, r) in out.iter_mut().enumerate() {
            *r = Grad2::new(v[i], Vec2::new(gx[i], gy[i]));
        }
        return;
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64(DVec2::new(origin.x + i as f64 * dx, origin.y));
    }
}

/// `fill_row` at `level` for a 3D row along any direction (kernels for rows
/// along x only).
pub(crate) fn fill_row3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    out: &mut [f32],
    cache: &mut BlockCache,
) {
    let o = Out {
        v: out.as_mut_ptr(),
        g: None,
    };
    if level > Level::Scalar && step.y == 0.0 && step.z == 0.0 {
        // `origin + step * i` keeps y and z at `origin + 0.0`.
        let origin = DVec3::new(origin.x, origin.y + 0.0, origin.z + 0.0);
        // SAFETY: `o` points into `out`.
        if unsafe { f.rows3(level, origin, step.x, out.len(), o, cache) } {
            return;
        }
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(origin + step * i as f64);
    }
}

/// `fill_row_grad` at `level` for a 3D row.
pub(crate) fn fill_row_grad3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    out: &mut [Grad3],
) {
    let n = out.len();
    if level > Level::Scalar && step.y == 0.0 && step.z == 0.0 {
        let o3 = DVec3::new(origin.x, origin.y + 0.0, origin.z + 0.0);
        let mut buf = vec![0.0f32; 4 * n];
        let (v, g) = buf.split_at_mut(n);
        let (gx, g) = g.split_at_mut(n);
        let (gy, gz) = g.split_at_mut(n);
        let o = Out {
            v: v.as_mut_ptr(),
            g: Some([gx.as_mut_ptr(), gy.as_mut_ptr(), gz.as_mut_ptr()]),
        };
        let mut cache = BlockCache::default();
        // SAFETY: the pointers cover `n` values each.
        if unsafe { f.rows3(level, o3, step.x, n, o, &mut cache) } {
            for (i, r) in out.iter_mut().enumerate() {
                *r = Grad3::new(v[i], Vec3::new(gx[i], gy[i], gz[i]));
            }
            return;
        }
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64(origin + step * i as f64);
    }
}

/// `Field2::fill_row` of a kernel noise.
pub(crate) fn fill_row2<N: Rows2>(f: &N, origin: DVec2, dx: f64, out: &mut [f32]) {
    fill_row2_at(f, active(), origin, dx, out, &mut BlockCache::default());
}

/// `Field2::fill_row_grad` of a kernel noise.
pub(crate) fn fill_row_grad2<N: Rows2>(f: &N, origin: DVec2, dx: f64, out: &mut [Grad2]) {
    fill_row_grad2_at(f, active(), origin, dx, out);
}

/// `Field2::fill_grid` of a kernel noise: rows share one node cache.
pub(crate) fn fill_grid2<N: Rows2>(
    f: &N,
    origin: DVec2,
    step: DVec2,
    width: usize,
    out: &mut [f32],
) {
    if width == 0 {
        return;
    }
    let level = active();
    let mut cache = BlockCache::default();
    for (y, row) in out.chunks_mut(width).enumerate() {
        let o = DVec2::new(origin.x, origin.y + y as f64 * step.y);
        fill_row2_at(f, level, o, step.x, row, &mut cache);
    }
}

/// `Field3::fill_row` of a kernel noise.
pub(crate) fn fill_row3<N: Rows3>(f: &N, origin: DVec3, step: DVec3, out: &mut [f32]) {
    fill_row3_at(f, active(), origin, step, out, &mut BlockCache::default());
}

/// `Field3::fill_row_grad` of a kernel noise.
pub(crate) fn fill_row_grad3<N: Rows3>(f: &N, origin: DVec3, step: DVec3, out: &mut [Grad3]) {
    fill_row_grad3_at(f, active(), origin, step, out);
}

/// `Field3::fill_grid` of a kernel noise: rows share one node cache.
pub(crate) fn fill_grid3<N: Rows3>(
    f: &N,
    origin: DVec3,
    du: DVec3,
    dv: DVec3,
    width: usize,
    out: &mut [f32],
) {
    if width == 0 {
        return;
    }
    let level = active();
    let mut cache = BlockCache::default();
    for (y, row) in out.chunks_mut(width).enumerate() {
        fill_row3_at(f, level, origin + dv * y as f64, du, row, &mut cache);
    }
}

/// Per-axis quantities of a fixed axis for the lecture weights.
fn fixed_lecture(f: f32) -> Fixed {
    let (w, dw) = lecture_weights(f);
    Fixed {
        w,
        dw,
        t: [f, f - 1.0],
    }
}

/// Assembles the row's tables from per-key blocks.
fn assemble(blocks: &[&[f32]]) -> NodeTables {
    let mut data = Vec::with_capacity(blocks.iter().map(|b| b.len()).sum());
    for b in blocks {
        data.extend_from_slice(b);
    }
    NodeTables {
        data,
        len: 0, // set by the caller
    }
}

impl Rows2 for Perlin<2> {
    unsafe fn rows2(
        &self,
        level: Level,
        origin: DVec2,
        dx: f64,
        n: usize,
        out: Out<2>,
        cache: &mut BlockCache,
    ) -> bool {
        let Some((cy, fy)) = split_q(origin.y * self.freq) else {
            return false;
        };
        let Some(range) = RowRange::new(origin.x, dx, self.freq, n) else {
            return false;
        };
        let (seed, period, amp) = (
            self.seed32,
            self.params().period,
            self.params().value_amplitude,
        );
        let len = range.table_len();
        let mut blocks: Vec<Vec<f32>> = Vec::with_capacity(2);
        for o1 in 0..2 {
            let y = period.wrap(1, cy.wrapping_add(o1));
            let b = cache.get(range, [y, 0], || {
                NodeTables::build::<3>(range, 1, |_, m| {
                    let x = period.wrap(0, range.cmin.wrapping_add(m as i32 - 1));
                    let (g, d) = lecture_node::<2>(hash_cell(seed, [x, y]), amp);
                    [g[0], g[1], d]
                })
                .data
            });
            blocks.push(b.to_vec());
        }
        let refs: Vec<&[f32]> = blocks.iter().map(|b| b.as_slice()).collect();
        let mut tables = assemble(&refs);
        tables.len = len;
        let r = Row2 {
            n,
            x0: origin.x,
            dx,
            freq: self.freq,
            range,
            tables: &tables,
            y: fixed_lecture(fy),
            kind: Weights::Lecture,
            norm: self.norm,
            freq32: self.freq32,
        };
        gk::row2(level, &r, out);
        true
    }
}

impl Rows3 for Perlin<3> {
    unsafe fn rows3(
        &self,
        level: Level,
        origin: DVec3,
        dx: f64,
        n: usize,
        out: Out<3>,
        cache: &mut BlockCache,
    ) -> bool {
        let (Some((cy, fy)), Some((cz, fz))) =
            (split_q(origin.y * self.freq), split_q(origin.z * self.freq))
        else {
            return false;
        };
        let Some(range) = RowRange::new(origin.x, dx, self.freq, n) else {
            return false;
        };
        let (seed, period, amp) = (
            self.seed32,
            self.params().period,
            self.params().value_amplitude,
        );
        let len = range.table_len();
        let mut blocks: Vec<Vec<f32>> = Vec::with_capacity(4);
        for combo in 0..4 {
            let y = period.wrap(1, cy.wrapping_add(combo & 1));
            let z = period.wrap(2, cz.wrapping_add(combo >> 1));
            let b = cache.get(range, [y, z], || {
                NodeTables::build::<4>(range, 1, |_, m| {
                    let x = period.wrap(0, range.cmin.wrapping_add(m as i32 - 1));
                    let (g, d) = lecture_node::<3>(hash_cell(seed, [x, y, z]), amp);
                    [g[0], g[1], g[2], d]
                })
                .data
            });
            blocks.push(b.to_vec());
        }
        let refs: Vec<&[f32]> = blocks.iter().map(|b| b.as_slice()).collect();
        let mut tables = assemble(&refs);
        tables.len = len;
        let r = Row3 {
            n,
            x0: origin.x,
            dx,
            freq: self.freq,
            range,
            tables: &tables,
            y: fixed_lecture(fy),
            z: fixed_lecture(fz),
            kind: Weights::Lecture,
            norm: self.norm,
            freq32: self.freq32,
        };
        gk::row3(level, &r, out);
        true
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::lattice::Period;
    use crate::noise::perlin::PerlinParams;
    use crate::seed::Seed;
    use crate::simd::supported;
    use proptest::prelude::*;

    fn bits2(v: &[Grad2]) -> Vec<[u32; 3]> {
        v.iter()
            .map(|g| [g.value.to_bits(), g.grad.x.to_bits(), g.grad.y.to_bits()])
            .collect()
    }

    fn bits3(v: &[Grad3]) -> Vec<[u32; 4]> {
        v.iter()
            .map(|g| {
                [
                    g.value.to_bits(),
                    g.grad.x.to_bits(),
                    g.grad.y.to_bits(),
                    g.grad.z.to_bits(),
                ]
            })
            .collect()
    }

    fn fbits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Every level's row (values and gradients) equals the scalar reference
    /// sample by sample, bit for bit.
    pub(crate) fn check_rows2<N: Rows2>(f: &N, origin: DVec2, dx: f64, n: usize) {
        let reference: Vec<f32> = (0..n)
            .map(|i| f.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y)))
            .collect();
        let ref_g: Vec<Grad2> = (0..n)
            .map(|i| f.sample_grad64(DVec2::new(origin.x + i as f64 * dx, origin.y)))
            .collect();
        for level in supported() {
            let mut out = vec![f32::NAN; n];
            fill_row2_at(f, level, origin, dx, &mut out, &mut BlockCache::default());
            assert_eq!(fbits(&out), fbits(&reference), "{level:?} values");
            let mut g = vec![Grad2::default(); n];
            fill_row_grad2_at(f, level, origin, dx, &mut g);
            assert_eq!(bits2(&g), bits2(&ref_g), "{level:?} gradients");
        }
    }

    /// As [`check_rows2`] for 3D rows along `step`.
    pub(crate) fn check_rows3<N: Rows3>(f: &N, origin: DVec3, step: DVec3, n: usize) {
        let reference: Vec<f32> = (0..n)
            .map(|i| f.sample64(origin + step * i as f64))
            .collect();
        let ref_g: Vec<Grad3> = (0..n)
            .map(|i| f.sample_grad64(origin + step * i as f64))
            .collect();
        for level in supported() {
            let mut out = vec![f32::NAN; n];
            fill_row3_at(f, level, origin, step, &mut out, &mut BlockCache::default());
            assert_eq!(fbits(&out), fbits(&reference), "{level:?} values");
            let mut g = vec![Grad3::default(); n];
            fill_row_grad3_at(f, level, origin, step, &mut g);
            assert_eq!(bits3(&g), bits3(&ref_g), "{level:?} gradients");
        }
    }

    /// Row origins and steps that exercise the fast path, chunk fallbacks
    /// (many cells per chunk), tails, negative steps and large coordinates.
    pub(crate) fn row_strategy() -> impl Strategy<Value = (f64, f64, f64, usize)> {
        (
            prop_oneof![-50.0f64..50.0, -3e9f64..3e9, Just(0.0)],
            prop_oneof![-0.3f64..0.3, 0.001f64..0.02, -2.0f64..2.0, Just(0.0)],
            prop_oneof![0.5f64..4.0, Just(1.0), 0.01f64..0.1],
            0usize..70,
        )
    }

    fn perlin<const D: usize>(seed: u64, amp: f32, freq: f64, period: u32) -> Perlin<D> {
        Perlin::new(PerlinParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::splat(period),
            value_amplitude: amp,
        })
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]
        #[test]
        fn perlin2_rows_are_bit_identical(
            seed in 0u64..1000, amp in prop_oneof![Just(0.0f32), 0.0f32..2.0],
            period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3,
        ) {
            check_rows2(&perlin::<2>(seed, amp, freq, period), DVec2::new(x0, y), dx, n);
        }

        #[test]
        fn perlin3_rows_are_bit_identical(
            seed in 0u64..1000, amp in prop_oneof![Just(0.0f32), 0.0f32..2.0],
            period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
            oblique in proptest::bool::weighted(0.1),
        ) {
            let step = if oblique { DVec3::new(dx, 0.1, -0.2) } else { DVec3::new(dx, 0.0, 0.0) };
            check_rows3(&perlin::<3>(seed, amp, freq, period), DVec3::new(x0, y, z), step, n);
        }
    }

    #[test]
    fn perlin_grids_match_rows() {
        let f = perlin::<2>(3, 0.5, 0.05, 0);
        let mut g = vec![0.0; 37 * 9];
        f.fill_grid(DVec2::new(-3.3, 7.1), DVec2::new(0.7, 1.9), 37, &mut g);
        for (y, row) in g.chunks(37).enumerate() {
            for (x, v) in row.iter().enumerate() {
                let p = DVec2::new(-3.3 + x as f64 * 0.7, 7.1 + y as f64 * 1.9);
                assert_eq!(v.to_bits(), f.sample64(p).to_bits());
            }
        }
        let f = perlin::<3>(4, 0.0, 0.05, 0);
        let (o, du, dv) = (DVec3::new(1.0, 2.0, 3.0), DVec3::X * 0.9, DVec3::Y * 1.3);
        f.fill_grid(o, du, dv, 37, &mut g);
        for (y, row) in g.chunks(37).enumerate() {
            for (x, v) in row.iter().enumerate() {
                let p = o + du * x as f64 + dv * y as f64;
                assert_eq!(v.to_bits(), f.sample64(p).to_bits());
            }
        }
    }

    #[test]
    fn non_finite_rows_fall_back() {
        let f = perlin::<2>(1, 0.5, 1.0, 0);
        check_rows2(&f, DVec2::new(f64::NAN, 0.5), 0.1, 20);
        check_rows2(&f, DVec2::new(0.5, f64::INFINITY), 0.1, 20);
        check_rows2(&f, DVec2::new(1e300, 0.5), 1e300, 20);
        check_rows2(&f, DVec2::new(-2f64.powi(51), 0.5), 0.37, 40);
    }
}
