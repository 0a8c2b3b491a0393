//! The bridge from the noise types' batch methods (`fill_row`,
//! `fill_row_grad`, `fill_row_affine`, `fill_grid`) to the row kernels:
//! picks the level, builds the per-row node tables (through a per-thread
//! cache shared by consecutive rows and calls), and falls back to the scalar
//! reference code where a kernel does not apply.

use super::perlin::{self as gk, Fixed, NodeTables, Out, Row2, Row3, Weights};
use super::rows::RowRange;
use super::value::{self as vk, VRow};
use super::vector::{split_q, RowX};
use super::{active, Level};
use crate::field::{Field2, Field3, Grad2, Grad3};
use crate::hash::to_signed_unit;
use crate::interp;
use crate::interp::Interp;
use crate::lattice::Period;
use crate::noise::common::hash_cell;
use crate::noise::improved::{gradient2, gradient3, ImprovedPerlin};
use crate::noise::perlin::{lecture_node, lecture_weights, Perlin};
use crate::noise::value::ValueNoise;
use glam::{DVec2, DVec3, Vec2, Vec3};
use std::cell::RefCell;

/// What a node-data block depends on, compared exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
struct BlockKey {
    noise: NoiseKey,
    range: RowRange,
    node: [i32; 2],
}

/// The parameters that determine a noise's node data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NoiseKey {
    tag: u8,
    seed: u32,
    period: [u32; 3],
    amp: u32,
}

/// A per-thread cache of node-data blocks: rows of a grid (and the octaves
/// of a fractal sum over it) share the blocks of their fixed-axis nodes.
struct BlockCache {
    blocks: Vec<(BlockKey, Vec<f32>)>,
    next: usize,
}

const CACHE_BLOCKS: usize = 64;

thread_local! {
    static CACHE: RefCell<BlockCache> = const { RefCell::new(BlockCache { blocks: Vec::new(), next: 0 }) };
}

/// Appends the block for `key` to `dst`, building it with `build` if it is
/// not cached.
fn block(key: BlockKey, dst: &mut Vec<f32>, build: impl FnOnce() -> Vec<f32>) {
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if let Some((_, b)) = c.blocks.iter().find(|(k, _)| *k == key) {
            dst.extend_from_slice(b);
            return;
        }
        let b = build();
        dst.extend_from_slice(&b);
        if c.blocks.len() < CACHE_BLOCKS {
            c.blocks.push((key, b));
        } else {
            let i = c.next;
            c.blocks[i] = (key, b);
            c.next = (i + 1) % CACHE_BLOCKS;
        }
    });
}

/// A row of sample points `p_i = (x0 + i * dx, fixed..) * scale + offset`
/// (what `fill_row_affine` samples; a plain row has scale 1, offset 0).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Line<const D: usize> {
    pub origin: [f64; D],
    pub dx: f64,
    pub scale: f64,
    pub offset: [f64; D],
}

impl<const D: usize> Line<D> {
    fn point(&self, i: usize) -> [f64; D] {
        let mut p = self.origin;
        p[0] += i as f64 * self.dx;
        std::array::from_fn(|k| p[k] * self.scale + self.offset[k])
    }

    fn rowx(&self, freq: f64) -> RowX {
        RowX {
            x0: self.origin[0],
            dx: self.dx,
            a: self.scale,
            b: self.offset[0],
            c: freq,
        }
    }

    /// The split of fixed axis `k`, as the scalar path computes it.
    fn fixed(&self, k: usize, freq: f64) -> Option<(i32, f32)> {
        split_q((self.origin[k] * self.scale + self.offset[k]) * freq)
    }
}

/// A noise with 2D row kernels.
pub(crate) trait Rows2: Field2 {
    /// Fills `n` samples of `line` through the kernels at `level`; false
    /// (and nothing written) when they do not apply.
    ///
    /// # Safety
    /// `out`'s pointers must be valid for `n` writes.
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool;
}

/// A noise with 3D row kernels (rows along x).
pub(crate) trait Rows3: Field3 {
    /// As [`Rows2::rows2`].
    ///
    /// # Safety
    /// `out`'s pointers must be valid for `n` writes.
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool;
}

fn plain2(origin: DVec2, dx: f64) -> Line<2> {
    Line {
        origin: origin.to_array(),
        dx,
        scale: 1.0,
        offset: [0.0; 2],
    }
}

/// `fill_row_affine` at `level` (the scalar reference loop for
/// `Level::Scalar` or where kernels do not apply).
pub(crate) fn fill_line2_at<N: Rows2>(f: &N, level: Level, line: &Line<2>, out: &mut [f32]) {
    let o = Out {
        v: out.as_mut_ptr(),
        g: None,
    };
    // SAFETY: `o` points into `out`, `out.len()` values.
    if level > Level::Scalar && unsafe { f.rows2(level, line, out.len(), o) } {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(DVec2::from_array(line.point(i)));
    }
}

/// `fill_row` at `level`.
pub(crate) fn fill_row2_at<N: Rows2>(f: &N, level: Level, origin: DVec2, dx: f64, out: &mut [f32]) {
    let o = Out {
        v: out.as_mut_ptr(),
        g: None,
    };
    // SAFETY: as above.
    if level > Level::Scalar && unsafe { f.rows2(level, &plain2(origin, dx), out.len(), o) } {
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
    if level > Level::Scalar {
        let mut buf = vec![0.0f32; 3 * n];
        let (v, g) = buf.split_at_mut(n);
        let (gx, gy) = g.split_at_mut(n);
        let o = Out {
            v: v.as_mut_ptr(),
            g: Some([gx.as_mut_ptr(), gy.as_mut_ptr()]),
        };
        // SAFETY: the pointers cover `n` values each.
        if unsafe { f.rows2(level, &plain2(origin, dx), n, o) } {
            for (i, r) in out.iter_mut().enumerate() {
                *r = Grad2::new(v[i], Vec2::new(gx[i], gy[i]));
            }
            return;
        }
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64(DVec2::new(origin.x + i as f64 * dx, origin.y));
    }
}

/// A 3D row along x, when `step` is one: y and z stay at `origin + 0.0`
/// (as `origin + step * i` computes them).
fn plain3(origin: DVec3, step: DVec3) -> Option<Line<3>> {
    (step.y == 0.0 && step.z == 0.0).then_some(Line {
        origin: [origin.x, origin.y + 0.0, origin.z + 0.0],
        dx: step.x,
        scale: 1.0,
        offset: [0.0; 3],
    })
}

/// `fill_row` at `level` for a 3D row along any direction (kernels for rows
/// along x only).
pub(crate) fn fill_row3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    out: &mut [f32],
) {
    if level > Level::Scalar {
        if let Some(line) = plain3(origin, step) {
            let o = Out {
                v: out.as_mut_ptr(),
                g: None,
            };
            // SAFETY: `o` points into `out`.
            if unsafe { f.rows3(level, &line, out.len(), o) } {
                return;
            }
        }
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(origin + step * i as f64);
    }
}

/// `fill_row_affine` at `level` for 3D rows.
pub(crate) fn fill_line3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    scale: f64,
    offset: DVec3,
    out: &mut [f32],
) {
    if level > Level::Scalar {
        if let Some(mut line) = plain3(origin, step) {
            line.scale = scale;
            line.offset = offset.to_array();
            let o = Out {
                v: out.as_mut_ptr(),
                g: None,
            };
            // SAFETY: `o` points into `out`.
            if unsafe { f.rows3(level, &line, out.len(), o) } {
                return;
            }
        }
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64((origin + step * i as f64) * scale + offset);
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
    if level > Level::Scalar {
        if let Some(line) = plain3(origin, step) {
            let mut buf = vec![0.0f32; 4 * n];
            let (v, g) = buf.split_at_mut(n);
            let (gx, g) = g.split_at_mut(n);
            let (gy, gz) = g.split_at_mut(n);
            let o = Out {
                v: v.as_mut_ptr(),
                g: Some([gx.as_mut_ptr(), gy.as_mut_ptr(), gz.as_mut_ptr()]),
            };
            // SAFETY: the pointers cover `n` values each.
            if unsafe { f.rows3(level, &line, n, o) } {
                for (i, r) in out.iter_mut().enumerate() {
                    *r = Grad3::new(v[i], Vec3::new(gx[i], gy[i], gz[i]));
                }
                return;
            }
        }
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64(origin + step * i as f64);
    }
}

/// `Field2::fill_row` of a kernel noise.
pub(crate) fn fill_row2<N: Rows2>(f: &N, origin: DVec2, dx: f64, out: &mut [f32]) {
    fill_row2_at(f, active(), origin, dx, out);
}

/// `Field2::fill_row_affine` of a kernel noise.
pub(crate) fn fill_row_affine2<N: Rows2>(
    f: &N,
    origin: DVec2,
    dx: f64,
    scale: f64,
    offset: DVec2,
    out: &mut [f32],
) {
    let line = Line {
        origin: origin.to_array(),
        dx,
        scale,
        offset: offset.to_array(),
    };
    fill_line2_at(f, active(), &line, out);
}

/// `Field2::fill_row_grad` of a kernel noise.
pub(crate) fn fill_row_grad2<N: Rows2>(f: &N, origin: DVec2, dx: f64, out: &mut [Grad2]) {
    fill_row_grad2_at(f, active(), origin, dx, out);
}

/// `Field3::fill_row` of a kernel noise.
pub(crate) fn fill_row3<N: Rows3>(f: &N, origin: DVec3, step: DVec3, out: &mut [f32]) {
    fill_row3_at(f, active(), origin, step, out);
}

/// `Field3::fill_row_affine` of a kernel noise.
pub(crate) fn fill_row_affine3<N: Rows3>(
    f: &N,
    origin: DVec3,
    step: DVec3,
    scale: f64,
    offset: DVec3,
    out: &mut [f32],
) {
    fill_line3_at(f, active(), origin, step, scale, offset, out);
}

/// `Field3::fill_row_grad` of a kernel noise.
pub(crate) fn fill_row_grad3<N: Rows3>(f: &N, origin: DVec3, step: DVec3, out: &mut [Grad3]) {
    fill_row_grad3_at(f, active(), origin, step, out);
}

fn fixed_lecture(f: f32) -> Fixed {
    let (w, dw) = lecture_weights(f);
    Fixed {
        w,
        dw,
        t: [f, f - 1.0],
    }
}

fn fixed_quintic(f: f32) -> Fixed {
    let (w, dw) = interp::quintic(f);
    Fixed {
        w,
        dw,
        t: [f, f - 1.0],
    }
}

/// The common parameters of a gradient noise's row kernel.
struct GradNoise<const D: usize> {
    key: NoiseKey,
    freq: f64,
    freq32: f32,
    norm: f32,
    period: Period<D>,
    kind: Weights,
}

impl<const D: usize> GradNoise<D> {
    fn fixed(&self, f: f32) -> Fixed {
        match self.kind {
            Weights::Lecture => fixed_lecture(f),
            _ => fixed_quintic(f),
        }
    }
}

/// A 2D gradient-noise row: tables for the two y nodes, then the kernel.
unsafe fn grad_rows2(
    g: &GradNoise<2>,
    level: Level,
    line: &Line<2>,
    n: usize,
    out: Out<2>,
    node: impl Fn(i32, i32) -> [f32; 3],
) -> bool {
    let Some((cy, fy)) = line.fixed(1, g.freq) else {
        return false;
    };
    let x = line.rowx(g.freq);
    let Some(range) = RowRange::new(&x, n) else {
        return false;
    };
    let len = range.table_len();
    let mut data = Vec::with_capacity(len * 6);
    for o1 in 0..2 {
        let y = g.period.wrap(1, cy.wrapping_add(o1));
        let key = BlockKey {
            noise: g.key,
            range,
            node: [y, 0],
        };
        block(key, &mut data, || {
            NodeTables::build::<3>(range, 1, |_, m| {
                node(g.period.wrap(0, range.cmin.wrapping_add(m as i32 - 1)), y)
            })
            .data
        });
    }
    let tables = NodeTables { data, len };
    let r = Row2 {
        n,
        x,
        range,
        tables: &tables,
        y: g.fixed(fy),
        kind: g.kind,
        norm: g.norm,
        freq32: g.freq32,
    };
    gk::row2(level, &r, out);
    true
}

/// A 3D gradient-noise row along x: tables for the four (y, z) nodes.
unsafe fn grad_rows3(
    g: &GradNoise<3>,
    level: Level,
    line: &Line<3>,
    n: usize,
    out: Out<3>,
    node: impl Fn(i32, i32, i32) -> [f32; 4],
) -> bool {
    let (Some((cy, fy)), Some((cz, fz))) = (line.fixed(1, g.freq), line.fixed(2, g.freq)) else {
        return false;
    };
    let x = line.rowx(g.freq);
    let Some(range) = RowRange::new(&x, n) else {
        return false;
    };
    let len = range.table_len();
    let mut data = Vec::with_capacity(len * 16);
    for combo in 0..4 {
        let y = g.period.wrap(1, cy.wrapping_add(combo & 1));
        let z = g.period.wrap(2, cz.wrapping_add(combo >> 1));
        let key = BlockKey {
            noise: g.key,
            range,
            node: [y, z],
        };
        block(key, &mut data, || {
            NodeTables::build::<4>(range, 1, |_, m| {
                node(
                    g.period.wrap(0, range.cmin.wrapping_add(m as i32 - 1)),
                    y,
                    z,
                )
            })
            .data
        });
    }
    let tables = NodeTables { data, len };
    let r = Row3 {
        n,
        x,
        range,
        tables: &tables,
        y: g.fixed(fy),
        z: g.fixed(fz),
        kind: g.kind,
        norm: g.norm,
        freq32: g.freq32,
    };
    gk::row3(level, &r, out);
    true
}

fn period3<const D: usize>(p: &Period<D>) -> [u32; 3] {
    std::array::from_fn(|i| if i < D { p.0[i] } else { 0 })
}

impl<const D: usize> Perlin<D> {
    fn grad_noise(&self) -> GradNoise<D> {
        GradNoise {
            key: NoiseKey {
                tag: D as u8,
                seed: self.seed32,
                period: period3(&self.params().period),
                amp: self.params().value_amplitude.to_bits(),
            },
            freq: self.freq,
            freq32: self.freq32,
            norm: self.norm,
            period: self.params().period,
            kind: Weights::Lecture,
        }
    }
}

impl<const D: usize> ImprovedPerlin<D> {
    fn grad_noise(&self) -> GradNoise<D> {
        GradNoise {
            key: NoiseKey {
                tag: 10 + D as u8,
                seed: self.seed32,
                period: period3(&self.params().period),
                amp: 0,
            },
            freq: self.freq,
            freq32: self.freq32,
            norm: self.norm,
            period: self.params().period,
            kind: Weights::Quintic,
        }
    }
}

impl Rows2 for Perlin<2> {
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool {
        let (seed, amp) = (self.seed32, self.params().value_amplitude);
        grad_rows2(&self.grad_noise(), level, line, n, out, |x, y| {
            let (g, d) = lecture_node::<2>(hash_cell(seed, [x, y]), amp);
            [g[0], g[1], d]
        })
    }
}

impl Rows3 for Perlin<3> {
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool {
        let (seed, amp) = (self.seed32, self.params().value_amplitude);
        grad_rows3(&self.grad_noise(), level, line, n, out, |x, y, z| {
            let (g, d) = lecture_node::<3>(hash_cell(seed, [x, y, z]), amp);
            [g[0], g[1], g[2], d]
        })
    }
}

impl Rows2 for ImprovedPerlin<2> {
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool {
        let seed = self.seed32;
        grad_rows2(&self.grad_noise(), level, line, n, out, |x, y| {
            let g = gradient2(hash_cell(seed, [x, y]));
            [g[0], g[1], 0.0]
        })
    }
}

impl Rows3 for ImprovedPerlin<3> {
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool {
        let seed = self.seed32;
        grad_rows3(&self.grad_noise(), level, line, n, out, |x, y, z| {
            let g = gradient3(hash_cell(seed, [x, y, z]));
            [g[0], g[1], g[2], 0.0]
        })
    }
}

impl<const D: usize> ValueNoise<D> {
    /// The row kernel's weights, for the 2-tap kernels.
    fn row_kind(&self) -> Option<Weights> {
        match self.params().interp {
            Interp::Linear => Some(Weights::Linear),
            Interp::Smoothstep => Some(Weights::Smoothstep),
            Interp::Quintic => Some(Weights::Quintic),
            _ => None,
        }
    }

    fn fixed_value(&self, f: f32) -> Fixed {
        let (w, dw) = match self.params().interp {
            Interp::Linear => interp::linear(f),
            Interp::Smoothstep => interp::smoothstep(f),
            _ => interp::quintic(f),
        };
        Fixed { w, dw, t: [f, f] }
    }

    /// A value-noise row: tables of node values for the fixed-axis nodes.
    unsafe fn value_rows(&self, level: Level, line: &Line<D>, n: usize, out: Out<3>) -> bool {
        let Some(kind) = self.row_kind() else {
            return false;
        };
        let mut fixed = [(0i32, 0.0f32); 2];
        for k in 1..D {
            let Some(c) = line.fixed(k, self.freq) else {
                return false;
            };
            fixed[k - 1] = c;
        }
        let x = line.rowx(self.freq);
        let Some(range) = RowRange::new(&x, n) else {
            return false;
        };
        let (seed, period) = (self.seed32, self.params().period);
        let len = range.table_len();
        let combos = 1 << (D - 1);
        let mut data = Vec::with_capacity(len * combos);
        for combo in 0..combos {
            let mut node = [0i32; 3];
            for k in 1..D {
                node[k] = period.wrap(
                    k,
                    fixed[k - 1].0.wrapping_add(((combo >> (k - 1)) & 1) as i32),
                );
            }
            let key = BlockKey {
                noise: NoiseKey {
                    tag: 20 + D as u8,
                    seed,
                    period: period3(&period),
                    amp: 0,
                },
                range,
                node: [node[1], node[2]],
            };
            block(key, &mut data, || {
                NodeTables::build::<1>(range, 1, |_, m| {
                    let mut c = [0i32; D];
                    c[0] = period.wrap(0, range.cmin.wrapping_add(m as i32 - 1));
                    c[1..D].copy_from_slice(&node[1..D]);
                    [to_signed_unit(hash_cell(seed, c))]
                })
                .data
            });
        }
        let tables = NodeTables { data, len };
        let r = VRow {
            n,
            x,
            range,
            tables: &tables,
            y: self.fixed_value(fixed[0].1),
            z: (D == 3).then(|| self.fixed_value(fixed[1].1)),
            kind,
            freq32: self.freq32,
        };
        vk::row(level, &r, out);
        true
    }
}

impl Rows2 for ValueNoise<2> {
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool {
        let out3 = Out {
            v: out.v,
            g: out.g.map(|[a, b]| [a, b, std::ptr::null_mut()]),
        };
        self.value_rows(level, line, n, out3)
    }
}

impl Rows3 for ValueNoise<3> {
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool {
        self.value_rows(level, line, n, out)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::lattice::Period;
    use crate::noise::improved::ImprovedParams;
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
            fill_row2_at(f, level, origin, dx, &mut out);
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
            fill_row3_at(f, level, origin, step, &mut out);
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

    fn improved<const D: usize>(seed: u64, freq: f64, period: u32) -> ImprovedPerlin<D> {
        ImprovedPerlin::new(ImprovedParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::splat(period),
        })
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn improved_rows_are_bit_identical(
            seed in 0u64..1000, period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
        ) {
            check_rows2(&improved::<2>(seed, freq, period), DVec2::new(x0, y), dx, n);
            let step = DVec3::new(dx, 0.0, 0.0);
            check_rows3(&improved::<3>(seed, freq, period), DVec3::new(x0, y, z), step, n);
        }

        /// Octave rows (`fill_row_affine`) at every level equal the
        /// reference, and fBm/turbulence rows equal their per-sample path.
        #[test]
        fn affine_and_fractal_rows_are_bit_identical(
            seed in 0u64..1000, (x0, dx, _f, n) in row_strategy(), y in -1e3f64..1e3,
            scale in prop_oneof![Just(1.0f64), 0.5f64..40.0], ox in -300.0f64..300.0,
            turb in proptest::bool::ANY,
        ) {
            let f2 = perlin::<2>(seed, 0.3, 0.7, 0);
            let f3 = improved::<3>(seed, 1.3, 0);
            let line = Line { origin: [x0, y], dx, scale, offset: [ox, -ox] };
            let r2: Vec<u32> = (0..n).map(|i| f2.sample64(DVec2::from_array(line.point(i))).to_bits()).collect();
            let (o3, s3, off3) = (DVec3::new(x0, y, -y), DVec3::new(dx, 0.0, 0.0), DVec3::new(ox, 1.5, -ox));
            let r3: Vec<u32> = (0..n).map(|i| f3.sample64((o3 + s3 * i as f64) * scale + off3).to_bits()).collect();
            for level in supported() {
                let mut out = vec![f32::NAN; n];
                fill_line2_at(&f2, level, &line, &mut out);
                prop_assert_eq!(&fbits(&out), &r2);
                fill_line3_at(&f3, level, o3, s3, scale, off3, &mut out);
                prop_assert_eq!(&fbits(&out), &r3);
            }
            use crate::fractal::sum::{Fractal, FractalParams};
            let params = if turb { FractalParams::turbulence(5) } else { FractalParams::fbm(5) };
            let fr = Fractal::new(f2, Seed(seed), params.clone().with_frequency(0.37)).unwrap();
            let mut out = vec![f32::NAN; n];
            fr.fill_row(DVec2::new(x0, y), dx, &mut out);
            let want: Vec<u32> = (0..n).map(|i| fr.sample64(DVec2::new(x0 + i as f64 * dx, y)).to_bits()).collect();
            prop_assert_eq!(fbits(&out), want);
            let fr = Fractal::new(f3, Seed(seed), params.with_frequency(0.37)).unwrap();
            fr.fill_row(o3, s3, &mut out);
            let want: Vec<u32> = (0..n).map(|i| fr.sample64(o3 + s3 * i as f64).to_bits()).collect();
            prop_assert_eq!(fbits(&out), want);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn value_rows_are_bit_identical(
            seed in 0u64..1000, period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
            k in 0usize..6,
        ) {
            use crate::noise::value::ValueParams;
            let f2 = ValueNoise::<2>::new(ValueParams { seed: Seed(seed), frequency: freq, period: Period::splat(period), interp: Interp::ALL[k] }).unwrap();
            let f3 = ValueNoise::<3>::new(ValueParams { seed: Seed(seed), frequency: freq, period: Period::splat(period), interp: Interp::ALL[k] }).unwrap();
            check_rows2(&f2, DVec2::new(x0, y), dx, n);
            check_rows3(&f3, DVec3::new(x0, y, z), DVec3::new(dx, 0.0, 0.0), n);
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
