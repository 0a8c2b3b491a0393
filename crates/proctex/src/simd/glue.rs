//! The bridge from the noise types' batch methods (`fill_row`,
//! `fill_row_grad`, `fill_row_affine`, `fill_grid`) to the row kernels:
//! picks the level, fetches the row's x plan ([`super::rows::plan`]),
//! builds the per-row node tables from node-data blocks (through a
//! per-thread cache shared by consecutive rows, octaves and calls), and
//! falls back to the scalar reference code where a kernel does not apply.

use super::perlin::{self as gk, grad_comps, node_block, Fixed, GRow, Out, Weights};
use super::rows::{self, with_scratch, RowRange, XKind};
use super::value::{self as vk, VRow};
use super::vector::{split_q, RowX};
use super::{active, Level};
use crate::field::{Field2, Field3, Grad2, Grad3};
use crate::hash::{to_signed_unit, PY, PZ};
use crate::interp::{self, Interp};
use crate::lattice::Period;
use crate::noise::common::hash_cell;
use crate::noise::improved::{gradient2, gradient3, ImprovedPerlin};
use crate::noise::perlin::{lecture_node, lecture_weights, Perlin};
use crate::noise::value::ValueNoise;
use crate::noise::white::WhiteNoise;
use glam::{DVec2, DVec3, Vec2, Vec3};
use std::cell::RefCell;

/// What a node-data block depends on, compared exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
struct BlockKey {
    noise: NoiseKey,
    range: RowRange,
    node: [i32; 2],
}

impl BlockKey {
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
    tag: u8,
    seed: u32,
    period: [u32; 3],
    amp: u32,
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
fn with_block(key: BlockKey, build: impl FnOnce() -> Vec<f32>, use_block: impl FnOnce(&[f32])) {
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

/// A row of sample points `p_i = ((x0 + i * dx, fixed..) * pre) * scale +
/// offset` (what `fill_row_affine` samples with `pre = 1`, and
/// `fill_row_affine_pre` with any `pre`; a plain row has pre and scale 1,
/// offset 0). `x * 1.0 == x` bit for bit, so `pre = 1` changes nothing.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Line<const D: usize> {
    pub origin: [f64; D],
    pub dx: f64,
    pub pre: f64,
    pub scale: f64,
    pub offset: [f64; D],
}

impl<const D: usize> Line<D> {
    fn point(&self, i: usize) -> [f64; D] {
        let mut p = self.origin;
        p[0] += i as f64 * self.dx;
        std::array::from_fn(|k| (p[k] * self.pre) * self.scale + self.offset[k])
    }

    fn rowx(&self, freq: f64) -> RowX {
        RowX {
            x0: self.origin[0],
            dx: self.dx,
            s: self.pre,
            a: self.scale,
            b: self.offset[0],
            c: freq,
        }
    }

    /// The split of fixed axis `k`, as the scalar path computes it.
    fn fixed(&self, k: usize, freq: f64) -> Option<(i32, f32)> {
        split_q(((self.origin[k] * self.pre) * self.scale + self.offset[k]) * freq)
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
    line2(origin, dx, 1.0, 1.0, DVec2::ZERO)
}

/// The 2D line `((origin + i dx e_x) * pre) * scale + offset`.
fn line2(origin: DVec2, dx: f64, pre: f64, scale: f64, offset: DVec2) -> Line<2> {
    Line {
        origin: origin.to_array(),
        dx,
        pre,
        scale,
        offset: offset.to_array(),
    }
}

/// Values of `line` through the 2D kernels at `level` into `out`; false
/// (nothing written) when they do not apply.
fn value_line2<N: Rows2>(f: &N, level: Level, line: &Line<2>, out: &mut [f32]) -> bool {
    let o = Out {
        v: out.as_mut_ptr(),
        g: None,
    };
    // SAFETY: `o` points into `out`, `out.len()` values.
    unsafe { f.rows2(level, line, out.len(), o) }
}

/// Values of `line` through the 3D kernels at `level` into `out`; false
/// (nothing written) when they do not apply.
fn value_line3<N: Rows3>(f: &N, level: Level, line: &Line<3>, out: &mut [f32]) -> bool {
    let o = Out {
        v: out.as_mut_ptr(),
        g: None,
    };
    // SAFETY: `o` points into `out`, `out.len()` values.
    unsafe { f.rows3(level, line, out.len(), o) }
}

/// `fill_row_affine` at `level` (the scalar reference loop for
/// `Level::Scalar` or where kernels do not apply).
pub(crate) fn fill_line2_at<N: Rows2>(f: &N, level: Level, line: &Line<2>, out: &mut [f32]) {
    if level > Level::Scalar && value_line2(f, level, line, out) {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(DVec2::from_array(line.point(i)));
    }
}

/// `fill_row` at `level`.
pub(crate) fn fill_row2_at<N: Rows2>(f: &N, level: Level, origin: DVec2, dx: f64, out: &mut [f32]) {
    if level > Level::Scalar && value_line2(f, level, &plain2(origin, dx), out) {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y));
    }
}

/// Values and gradients of `line` through the 2D kernels at `level` into
/// `out`; false (nothing written) when they do not apply.
fn grad_line2<N: Rows2>(f: &N, level: Level, line: &Line<2>, out: &mut [Grad2]) -> bool {
    let n = out.len();
    with_grad_buf(3 * n, |buf| {
        let (v, g) = buf.split_at_mut(n);
        let (gx, gy) = g.split_at_mut(n);
        let o = Out {
            v: v.as_mut_ptr(),
            g: Some([gx.as_mut_ptr(), gy.as_mut_ptr()]),
        };
        // SAFETY: the pointers cover `n` values each.
        if !unsafe { f.rows2(level, line, n, o) } {
            return false;
        }
        for (i, r) in out.iter_mut().enumerate() {
            *r = Grad2::new(v[i], Vec2::new(gx[i], gy[i]));
        }
        true
    })
}

thread_local! {
    /// The value and gradient planes of [`grad_line2`] / [`grad_line3`],
    /// reused across rows and octaves.
    static GRAD_BUF: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on a per-thread buffer of `len` floats (contents unspecified;
/// a fresh one if the buffer is in use).
fn with_grad_buf<R>(len: usize, f: impl FnOnce(&mut [f32]) -> R) -> R {
    let mut buf = GRAD_BUF
        .with(|b| b.try_borrow_mut().map(|mut b| std::mem::take(&mut *b)))
        .unwrap_or_default();
    if buf.len() < len {
        buf.resize(len, 0.0);
    }
    let r = f(&mut buf[..len]);
    GRAD_BUF.with(|b| {
        if let Ok(mut b) = b.try_borrow_mut() {
            if b.len() < buf.len() {
                *b = buf;
            }
        }
    });
    r
}

/// `fill_row_grad` at `level`.
pub(crate) fn fill_row_grad2_at<N: Rows2>(
    f: &N,
    level: Level,
    origin: DVec2,
    dx: f64,
    out: &mut [Grad2],
) {
    if level > Level::Scalar && grad_line2(f, level, &plain2(origin, dx), out) {
        return;
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64(DVec2::new(origin.x + i as f64 * dx, origin.y));
    }
}

/// `fill_row_grad_affine` at `level`: `sample_grad64` at each point of
/// `line` (the scalar reference loop for `Level::Scalar` or where kernels
/// do not apply).
pub(crate) fn fill_line_grad2_at<N: Rows2>(f: &N, level: Level, line: &Line<2>, out: &mut [Grad2]) {
    if level > Level::Scalar && grad_line2(f, level, line, out) {
        return;
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64(DVec2::from_array(line.point(i)));
    }
}

/// A 3D row along x, when `step` is one: y and z stay at `origin + 0.0`
/// (as `origin + step * i` computes them).
fn plain3(origin: DVec3, step: DVec3) -> Option<Line<3>> {
    line3(origin, step, 1.0, 1.0, DVec3::ZERO)
}

/// The 3D line `((origin + i step) * pre) * scale + offset`, when `step`
/// runs along x (as [`plain3`]).
fn line3(origin: DVec3, step: DVec3, pre: f64, scale: f64, offset: DVec3) -> Option<Line<3>> {
    (step.y == 0.0 && step.z == 0.0).then_some(Line {
        origin: [origin.x, origin.y + 0.0, origin.z + 0.0],
        dx: step.x,
        pre,
        scale,
        offset: offset.to_array(),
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
    if level > Level::Scalar
        && plain3(origin, step).is_some_and(|line| value_line3(f, level, &line, out))
    {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(origin + step * i as f64);
    }
}

/// `fill_row_affine_pre` at `level` for 3D rows (`pre = 1`:
/// `fill_row_affine`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn fill_line3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    pre: f64,
    scale: f64,
    offset: DVec3,
    out: &mut [f32],
) {
    if level > Level::Scalar
        && line3(origin, step, pre, scale, offset)
            .is_some_and(|line| value_line3(f, level, &line, out))
    {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(((origin + step * i as f64) * pre) * scale + offset);
    }
}

/// `fill_row_scaled` at `level`: the kernels see the line `((x * scale) *
/// 1 + 0) * freq`, which splits exactly as `(x * scale) * freq` (the `+ 0`
/// only turns `-0.0` into `+0.0`); the fallback samples
/// `sample64((origin + i * step) * scale)` itself.
pub(crate) fn fill_scaled3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    scale: f64,
    out: &mut [f32],
) {
    if level > Level::Scalar
        && line3(origin, step, scale, 1.0, DVec3::ZERO)
            .is_some_and(|line| value_line3(f, level, &line, out))
    {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64((origin + step * i as f64) * scale);
    }
}

/// 2D form of [`fill_scaled3_at`].
pub(crate) fn fill_scaled2_at<N: Rows2>(
    f: &N,
    level: Level,
    origin: DVec2,
    dx: f64,
    scale: f64,
    out: &mut [f32],
) {
    let line = line2(origin, dx, scale, 1.0, DVec2::ZERO);
    if level > Level::Scalar && value_line2(f, level, &line, out) {
        return;
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = f.sample64(DVec2::new(origin.x + i as f64 * dx, origin.y) * scale);
    }
}

/// Values and gradients of `line` through the 3D kernels at `level` into
/// `out`; false (nothing written) when they do not apply.
fn grad_line3<N: Rows3>(f: &N, level: Level, line: &Line<3>, out: &mut [Grad3]) -> bool {
    let n = out.len();
    with_grad_buf(4 * n, |buf| {
        let (v, g) = buf.split_at_mut(n);
        let (gx, g) = g.split_at_mut(n);
        let (gy, gz) = g.split_at_mut(n);
        let o = Out {
            v: v.as_mut_ptr(),
            g: Some([gx.as_mut_ptr(), gy.as_mut_ptr(), gz.as_mut_ptr()]),
        };
        // SAFETY: the pointers cover `n` values each.
        if !unsafe { f.rows3(level, line, n, o) } {
            return false;
        }
        for (i, r) in out.iter_mut().enumerate() {
            *r = Grad3::new(v[i], Vec3::new(gx[i], gy[i], gz[i]));
        }
        true
    })
}

/// `fill_row_grad` at `level` for a 3D row.
pub(crate) fn fill_row_grad3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    out: &mut [Grad3],
) {
    if level > Level::Scalar
        && plain3(origin, step).is_some_and(|line| grad_line3(f, level, &line, out))
    {
        return;
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64(origin + step * i as f64);
    }
}

/// `fill_row_grad_affine` at `level` for 3D rows (kernels for rows along x
/// only).
#[allow(clippy::too_many_arguments)]
pub(crate) fn fill_line_grad3_at<N: Rows3>(
    f: &N,
    level: Level,
    origin: DVec3,
    step: DVec3,
    scale: f64,
    offset: DVec3,
    out: &mut [Grad3],
) {
    if level > Level::Scalar
        && line3(origin, step, 1.0, scale, offset)
            .is_some_and(|line| grad_line3(f, level, &line, out))
    {
        return;
    }
    for (i, r) in out.iter_mut().enumerate() {
        *r = f.sample_grad64((origin + step * i as f64) * scale + offset);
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
    fill_line2_at(f, active(), &line2(origin, dx, 1.0, scale, offset), out);
}

/// `Field2::fill_row_affine_pre` of a kernel noise.
pub(crate) fn fill_row_affine_pre2<N: Rows2>(
    f: &N,
    origin: DVec2,
    dx: f64,
    pre: f64,
    scale: f64,
    offset: DVec2,
    out: &mut [f32],
) {
    fill_line2_at(f, active(), &line2(origin, dx, pre, scale, offset), out);
}

/// `Field2::fill_row_scaled` of a kernel noise.
pub(crate) fn fill_row_scaled2<N: Rows2>(
    f: &N,
    origin: DVec2,
    dx: f64,
    scale: f64,
    out: &mut [f32],
) {
    fill_scaled2_at(f, active(), origin, dx, scale, out);
}

/// `Field2::fill_row_grad` of a kernel noise.
pub(crate) fn fill_row_grad2<N: Rows2>(f: &N, origin: DVec2, dx: f64, out: &mut [Grad2]) {
    fill_row_grad2_at(f, active(), origin, dx, out);
}

/// `Field2::fill_row_grad_affine` of a kernel noise.
pub(crate) fn fill_row_grad_affine2<N: Rows2>(
    f: &N,
    origin: DVec2,
    dx: f64,
    scale: f64,
    offset: DVec2,
    out: &mut [Grad2],
) {
    fill_line_grad2_at(f, active(), &line2(origin, dx, 1.0, scale, offset), out);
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
    fill_line3_at(f, active(), origin, step, 1.0, scale, offset, out);
}

/// `Field3::fill_row_affine_pre` of a kernel noise.
pub(crate) fn fill_row_affine_pre3<N: Rows3>(
    f: &N,
    origin: DVec3,
    step: DVec3,
    pre: f64,
    scale: f64,
    offset: DVec3,
    out: &mut [f32],
) {
    fill_line3_at(f, active(), origin, step, pre, scale, offset, out);
}

/// `Field3::fill_row_scaled` of a kernel noise.
pub(crate) fn fill_row_scaled3<N: Rows3>(
    f: &N,
    origin: DVec3,
    step: DVec3,
    scale: f64,
    out: &mut [f32],
) {
    fill_scaled3_at(f, active(), origin, step, scale, out);
}

/// `Field3::fill_row_grad` of a kernel noise.
pub(crate) fn fill_row_grad3<N: Rows3>(f: &N, origin: DVec3, step: DVec3, out: &mut [Grad3]) {
    fill_row_grad3_at(f, active(), origin, step, out);
}

/// `Field3::fill_row_grad_affine` of a kernel noise.
pub(crate) fn fill_row_grad_affine3<N: Rows3>(
    f: &N,
    origin: DVec3,
    step: DVec3,
    scale: f64,
    offset: DVec3,
    out: &mut [Grad3],
) {
    fill_line_grad3_at(f, active(), origin, step, scale, offset, out);
}

fn fixed_lecture(f: f32) -> Fixed {
    let (w, dw) = lecture_weights(f);
    Fixed {
        w: [w[0], w[1], 0.0, 0.0],
        dw: [dw[0], dw[1], 0.0, 0.0],
        t: [f, f - 1.0],
    }
}

fn fixed_quintic(f: f32) -> Fixed {
    let (w, dw) = interp::quintic(f);
    Fixed {
        w: [w[0], w[1], 0.0, 0.0],
        dw: [dw[0], dw[1], 0.0, 0.0],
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
    /// Some node value is nonzero (the lecture's `d` term is present).
    has_d: bool,
}

impl<const D: usize> GradNoise<D> {
    fn fixed(&self, f: f32) -> Fixed {
        match self.kind {
            Weights::Lecture => fixed_lecture(f),
            _ => fixed_quintic(f),
        }
    }
}

/// The splits of a line's fixed axes (1 and 2), `None` outside the split
/// range.
fn fixed_axes<const D: usize>(line: &Line<D>, freq: f64) -> Option<[(i32, f32); 2]> {
    let mut fixed = [(0i32, 0.0f32); 2];
    for k in 1..D {
        fixed[k - 1] = line.fixed(k, freq)?;
    }
    Some(fixed)
}

fn copy(dst: &mut [f32], src: &[f32]) {
    dst.copy_from_slice(src);
}

/// `dst = src * t` (the products the scalar sum forms).
fn scale(dst: &mut [f32], src: &[f32], t: f32) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = s * t;
    }
}

/// A gradient-noise row (2D, or 3D along x): the plan, per-row tables from
/// the fixed-axis node blocks (`node(x, y, z) -> [ga, gb, gc, d]`), then the
/// kernel.
unsafe fn grad_rows<const D: usize>(
    g: &GradNoise<D>,
    level: Level,
    line: &Line<D>,
    n: usize,
    out: Out<3>,
    node: impl Fn(i32, i32, i32) -> [f32; 4],
) -> bool {
    let Some([(cy, fy), (cz, fz)]) = fixed_axes(line, g.freq) else {
        return false;
    };
    let x = line.rowx(g.freq);
    let Some(plan) = rows::plan(level, &x, n, XKind::Two(g.kind)) else {
        return false;
    };
    let range = plan.range;
    let len = range.table_len();
    let d3 = D == 3;
    let comps = grad_comps(d3);
    let combos = 1 << (D - 1);
    let (fyv, fzv) = (g.fixed(fy), g.fixed(fz));
    with_scratch(combos * comps * len, |tab| {
        for combo in 0..combos {
            let (o1, o2) = (combo & 1, combo >> 1);
            let y = g.period.wrap(1, cy.wrapping_add(o1 as i32));
            let z = if d3 {
                g.period.wrap(2, cz.wrapping_add(o2 as i32))
            } else {
                0
            };
            let key = BlockKey {
                noise: g.key,
                range,
                node: [y, z],
            };
            let build = || {
                node_block::<4>(range, |m| {
                    node(
                        g.period.wrap(0, range.cmin.wrapping_add(m as i32 - 1)),
                        y,
                        z,
                    )
                })
            };
            let (ty, tz) = (fyv.t[o1], fzv.t[o2]);
            let dst = &mut tab[combo * comps * len..(combo + 1) * comps * len];
            with_block(key, build, |b| {
                // Slice copies and products (vectorised): per row, the
                // nodes times the components.
                let nodes = range.nodes();
                let src = |c: usize| &b[c * len..c * len + nodes];
                let (ga, gb, gc, d) = (src(0), src(1), src(2), src(3));
                if d3 {
                    copy(&mut dst[..nodes], ga);
                    scale(&mut dst[len..len + nodes], gb, ty);
                    scale(&mut dst[2 * len..2 * len + nodes], gc, tz);
                    copy(&mut dst[3 * len..3 * len + nodes], d);
                    copy(&mut dst[4 * len..4 * len + nodes], gb);
                    copy(&mut dst[5 * len..5 * len + nodes], gc);
                } else {
                    copy(&mut dst[..nodes], ga);
                    scale(&mut dst[len..len + nodes], gb, ty);
                    copy(&mut dst[2 * len..2 * len + nodes], d);
                    copy(&mut dst[3 * len..3 * len + nodes], gb);
                }
            });
        }
        let r = GRow {
            plan: &plan,
            tab: tab.as_ptr(),
            len,
            y: fyv,
            z: fzv,
            norm: g.norm,
            freq32: g.freq32,
        };
        gk::grow(level, &r, out, d3, g.has_d);
    });
    true
}

fn period3<const D: usize>(p: &Period<D>) -> [u32; 3] {
    std::array::from_fn(|i| if i < D { p.0[i] } else { 0 })
}

fn out3(out: Out<2>) -> Out<3> {
    Out {
        v: out.v,
        g: out.g.map(|[a, b]| [a, b, std::ptr::null_mut()]),
    }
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
            has_d: self.params().value_amplitude != 0.0,
        }
    }

    unsafe fn perlin_rows(&self, level: Level, line: &Line<D>, n: usize, out: Out<3>) -> bool {
        let (seed, amp) = (self.seed32, self.params().value_amplitude);
        grad_rows(&self.grad_noise(), level, line, n, out, |x, y, z| {
            if D == 2 {
                let (g, d) = lecture_node::<2>(hash_cell(seed, [x, y]), amp);
                [g[0], g[1], 0.0, d]
            } else {
                let (g, d) = lecture_node::<3>(hash_cell(seed, [x, y, z]), amp);
                [g[0], g[1], g[2], d]
            }
        })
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
            has_d: false,
        }
    }

    unsafe fn improved_rows(&self, level: Level, line: &Line<D>, n: usize, out: Out<3>) -> bool {
        let seed = self.seed32;
        grad_rows(&self.grad_noise(), level, line, n, out, |x, y, z| {
            if D == 2 {
                let g = gradient2(hash_cell(seed, [x, y]));
                [g[0], g[1], 0.0, 0.0]
            } else {
                let g = gradient3(hash_cell(seed, [x, y, z]));
                [g[0], g[1], g[2], 0.0]
            }
        })
    }
}

impl Rows2 for Perlin<2> {
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool {
        self.perlin_rows(level, line, n, out3(out))
    }
}

impl Rows3 for Perlin<3> {
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool {
        self.perlin_rows(level, line, n, out)
    }
}

impl Rows2 for ImprovedPerlin<2> {
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool {
        self.improved_rows(level, line, n, out3(out))
    }
}

impl Rows3 for ImprovedPerlin<3> {
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool {
        self.improved_rows(level, line, n, out)
    }
}

/// The fixed-axis taps of a value-noise row: the first tap offset and the
/// tap weights, as `value_core` computes them.
fn value_fixed(interp: Option<Interp>, f: f32) -> (i32, Fixed) {
    let (first, w, dw) = match interp {
        Some(k) => {
            let t = k.weights(f);
            (t.first, t.w, t.dw)
        }
        // White noise: the cell itself, weight 1.
        None => (0, [1.0, 0.0, 0.0, 0.0], [0.0; 4]),
    };
    (first, Fixed { w, dw, t: [f, f] })
}

/// A value-noise row (value noise with any kernel, or white noise when
/// `interp` is `None`): node-value tables for the fixed-axis taps, then the
/// kernel.
#[allow(clippy::too_many_arguments)]
unsafe fn value_rows<const D: usize>(
    level: Level,
    line: &Line<D>,
    n: usize,
    out: Out<3>,
    interp: Option<Interp>,
    (seed, freq, freq32, period, tag): (u32, f64, f32, Period<D>, u8),
) -> bool {
    let kind = match interp {
        None => XKind::Cell,
        Some(Interp::Nearest) => XKind::Nearest,
        Some(Interp::Linear) => XKind::Two(Weights::Linear),
        Some(Interp::Smoothstep) => XKind::Two(Weights::Smoothstep),
        Some(Interp::Quintic) => XKind::Two(Weights::Quintic),
        Some(Interp::CatmullRom) => XKind::CatmullRom,
        Some(Interp::BSpline) => XKind::BSpline,
    };
    let Some([(cy, fy), (cz, fz)]) = fixed_axes(line, freq) else {
        return false;
    };
    let x = line.rowx(freq);
    let Some(plan) = rows::plan(level, &x, n, kind) else {
        return false;
    };
    let range = plan.range;
    let len = range.table_len();
    let taps = kind.taps();
    let d3 = D == 3;
    let combos = if d3 { taps * taps } else { taps };
    let (first_y, fyv) = value_fixed(interp, fy);
    let (first_z, fzv) = value_fixed(interp, fz);
    with_scratch(combos * len, |tab| {
        for combo in 0..combos {
            let (i1, i2) = (combo % taps, combo / taps);
            let y = period.wrap(1, cy.wrapping_add(first_y).wrapping_add(i1 as i32));
            let z = if d3 {
                period.wrap(2, cz.wrapping_add(first_z).wrapping_add(i2 as i32))
            } else {
                0
            };
            let key = BlockKey {
                noise: NoiseKey {
                    tag,
                    seed,
                    period: period3(&period),
                    amp: 0,
                },
                range,
                node: [y, z],
            };
            let build = || {
                if period.0[0] == 0 {
                    // Vectorised hashing (the one-cell-per-sample case
                    // builds a block per row).
                    let mut b = vec![0.0f32; len];
                    let mut yz = (y as u32).wrapping_mul(PY);
                    if d3 {
                        yz ^= (z as u32).wrapping_mul(PZ);
                    }
                    let x0 = range.cmin.wrapping_sub(1);
                    // SAFETY: writes only into `b`.
                    unsafe { vk::hash_block(level, seed, x0, yz, &mut b[..range.nodes()]) };
                    return b;
                }
                node_block::<1>(range, |m| {
                    let mut c = [0i32; D];
                    c[0] = period.wrap(0, range.cmin.wrapping_add(m as i32 - 1));
                    c[1] = y;
                    if d3 {
                        c[2] = z;
                    }
                    [to_signed_unit(hash_cell(seed, c))]
                })
            };
            let dst = &mut tab[combo * len..(combo + 1) * len];
            with_block(key, build, |b| {
                dst[..range.nodes()].copy_from_slice(&b[..range.nodes()]);
            });
        }
        let r = VRow {
            plan: &plan,
            tab: tab.as_ptr(),
            len,
            y: fyv,
            z: fzv,
            freq32,
        };
        vk::row(level, &r, out, taps, d3);
    });
    true
}

impl<const D: usize> ValueNoise<D> {
    unsafe fn value_noise_rows(&self, level: Level, line: &Line<D>, n: usize, out: Out<3>) -> bool {
        let p = self.params();
        value_rows(
            level,
            line,
            n,
            out,
            Some(p.interp),
            (self.seed32, self.freq, self.freq32, p.period, 20 + D as u8),
        )
    }
}

impl<const D: usize> WhiteNoise<D> {
    unsafe fn white_rows(&self, level: Level, line: &Line<D>, n: usize, out: Out<3>) -> bool {
        let p = self.params();
        value_rows(
            level,
            line,
            n,
            out,
            None,
            (self.seed32, self.freq, self.freq32, p.period, 30 + D as u8),
        )
    }
}

impl Rows2 for ValueNoise<2> {
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool {
        self.value_noise_rows(level, line, n, out3(out))
    }
}

impl Rows3 for ValueNoise<3> {
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool {
        self.value_noise_rows(level, line, n, out)
    }
}

impl Rows2 for WhiteNoise<2> {
    unsafe fn rows2(&self, level: Level, line: &Line<2>, n: usize, out: Out<2>) -> bool {
        self.white_rows(level, line, n, out3(out))
    }
}

impl Rows3 for WhiteNoise<3> {
    unsafe fn rows3(&self, level: Level, line: &Line<3>, n: usize, out: Out<3>) -> bool {
        self.white_rows(level, line, n, out)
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
            kind in 0usize..3, ridge in 0.5f32..1.2,
        ) {
            let f2 = perlin::<2>(seed, 0.3, 0.7, 0);
            let f3 = improved::<3>(seed, 1.3, 0);
            let line = Line { origin: [x0, y], dx, pre: 1.0, scale, offset: [ox, -ox] };
            let r2: Vec<u32> = (0..n).map(|i| f2.sample64(DVec2::from_array(line.point(i))).to_bits()).collect();
            let (o3, s3, off3) = (DVec3::new(x0, y, -y), DVec3::new(dx, 0.0, 0.0), DVec3::new(ox, 1.5, -ox));
            let r3: Vec<u32> = (0..n).map(|i| f3.sample64((o3 + s3 * i as f64) * scale + off3).to_bits()).collect();
            for level in supported() {
                let mut out = vec![f32::NAN; n];
                fill_line2_at(&f2, level, &line, &mut out);
                prop_assert_eq!(&fbits(&out), &r2);
                fill_line3_at(&f3, level, o3, s3, 1.0, scale, off3, &mut out);
                prop_assert_eq!(&fbits(&out), &r3);
            }
            use crate::fractal::sum::{Fractal, FractalParams};
            let params = match kind {
                0 => FractalParams::fbm(5),
                1 => FractalParams::turbulence(5),
                _ => FractalParams { ridge_offset: ridge, ..FractalParams::ridged(5) },
            };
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
        /// Pre-scaled octave rows (`fill_row_affine_pre`) and scaled rows
        /// (`fill_row_scaled`) at every level equal the per-point
        /// reference, and so do scaled fBm/turbulence/ridged rows (what a
        /// solid texture samples: `sum.sample64(p * f)`).
        #[test]
        fn prescaled_and_scaled_rows_are_bit_identical(
            seed in 0u64..1000, (x0, dx, _f, n) in row_strategy(), y in -1e3f64..1e3,
            pre in prop_oneof![Just(1.0f64), Just(0.7), 0.01f64..40.0, -3.0f64..-0.1],
            scale in prop_oneof![Just(1.0f64), Just(2.0), 0.5f64..40.0], ox in -300.0f64..300.0,
            kind in 0usize..3, lac in prop_oneof![Just(2.0f64), 1.5f64..3.0],
            negzero in proptest::bool::weighted(0.2),
        ) {
            let y = if negzero { -0.0 } else { y };
            let f2 = perlin::<2>(seed, 0.3, 0.7, 0);
            let f3 = improved::<3>(seed, 1.3, 0);
            let line = Line { origin: [x0, y], dx, pre, scale, offset: [ox, -ox] };
            let r2: Vec<u32> = (0..n).map(|i| f2.sample64(DVec2::from_array(line.point(i))).to_bits()).collect();
            let (o3, s3, off3) = (DVec3::new(x0, y, -y), DVec3::new(dx, 0.0, 0.0), DVec3::new(ox, 1.5, -ox));
            let at3 = |i: usize| (o3 + s3 * i as f64) * pre;
            let r3: Vec<u32> = (0..n).map(|i| f3.sample64(at3(i) * scale + off3).to_bits()).collect();
            let s2: Vec<u32> = (0..n).map(|i| f2.sample64(DVec2::new(x0 + i as f64 * dx, y) * pre).to_bits()).collect();
            let sc3: Vec<u32> = (0..n).map(|i| f3.sample64(at3(i)).to_bits()).collect();
            for level in supported() {
                let mut out = vec![f32::NAN; n];
                fill_line2_at(&f2, level, &line, &mut out);
                prop_assert_eq!(&fbits(&out), &r2);
                fill_line3_at(&f3, level, o3, s3, pre, scale, off3, &mut out);
                prop_assert_eq!(&fbits(&out), &r3);
                fill_scaled2_at(&f2, level, DVec2::new(x0, y), dx, pre, &mut out);
                prop_assert_eq!(&fbits(&out), &s2);
                fill_scaled3_at(&f3, level, o3, s3, pre, &mut out);
                prop_assert_eq!(&fbits(&out), &sc3);
            }
            use crate::fractal::sum::{Fractal, FractalParams};
            let params = match kind {
                0 => FractalParams::fbm(5),
                1 => FractalParams::turbulence(5),
                _ => FractalParams::ridged(5),
            }.with_lacunarity(lac).with_frequency(0.37);
            let fr = Fractal::new(f2, Seed(seed), params.clone()).unwrap();
            let mut out = vec![f32::NAN; n];
            fr.fill_row_scaled(DVec2::new(x0, y), dx, pre, &mut out);
            let want: Vec<u32> = (0..n).map(|i| fr.sample64(DVec2::new(x0 + i as f64 * dx, y) * pre).to_bits()).collect();
            prop_assert_eq!(fbits(&out), want);
            let fr = Fractal::new(f3, Seed(seed), params).unwrap();
            fr.fill_row_scaled(o3, s3, pre, &mut out);
            let want: Vec<u32> = (0..n).map(|i| fr.sample64(at3(i)).to_bits()).collect();
            prop_assert_eq!(fbits(&out), want);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Affine gradient rows (`fill_row_grad_affine`, the octaves of a
        /// fractal sum's gradient row) at every level equal `sample_grad64`
        /// at each affine point, values and gradients.
        #[test]
        fn affine_grad_rows_are_bit_identical(
            seed in 0u64..1000, (x0, dx, _f, n) in row_strategy(), y in -1e3f64..1e3,
            scale in prop_oneof![Just(1.0f64), 0.5f64..40.0], ox in -300.0f64..300.0,
            negzero in proptest::bool::weighted(0.2), k in 0usize..6,
        ) {
            use crate::noise::value::ValueParams;
            let y = if negzero { -0.0 } else { y };
            let f2 = perlin::<2>(seed, 0.3, 0.7, 0);
            let v2 = ValueNoise::<2>::new(ValueParams { seed: Seed(seed), frequency: 1.1, period: Period::splat(0), interp: Interp::ALL[k] }).unwrap();
            let f3 = improved::<3>(seed, 1.3, 0);
            let line = Line { origin: [x0, y], dx, pre: 1.0, scale, offset: [ox, -ox] };
            let r2: Vec<_> = (0..n).map(|i| f2.sample_grad64(DVec2::from_array(line.point(i)))).collect();
            let rv: Vec<_> = (0..n).map(|i| v2.sample_grad64(DVec2::from_array(line.point(i)))).collect();
            let (o3, s3, off3) = (DVec3::new(x0, y, -y), DVec3::new(dx, 0.0, 0.0), DVec3::new(ox, 1.5, -ox));
            let r3: Vec<_> = (0..n).map(|i| f3.sample_grad64((o3 + s3 * i as f64) * scale + off3)).collect();
            for level in supported() {
                let mut g = vec![Grad2::default(); n];
                fill_line_grad2_at(&f2, level, &line, &mut g);
                prop_assert_eq!(bits2(&g), bits2(&r2), "{:?}", level);
                fill_line_grad2_at(&v2, level, &line, &mut g);
                prop_assert_eq!(bits2(&g), bits2(&rv), "{:?}", level);
                let mut g = vec![Grad3::default(); n];
                fill_line_grad3_at(&f3, level, o3, s3, scale, off3, &mut g);
                prop_assert_eq!(bits3(&g), bits3(&r3), "{:?}", level);
            }
        }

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

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn white_rows_are_bit_identical(
            seed in 0u64..1000, period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
            per_sample in proptest::bool::ANY,
        ) {
            use crate::noise::white::WhiteParams;
            // One cell per sample at frequency 1 and step 1 (pixels).
            let (dx, freq) = if per_sample { (1.0, 1.0) } else { (dx, freq) };
            let f2 = WhiteNoise::<2>::new(WhiteParams { seed: Seed(seed), frequency: freq, period: Period::splat(period) }).unwrap();
            let f3 = WhiteNoise::<3>::new(WhiteParams { seed: Seed(seed), frequency: freq, period: Period::splat(period) }).unwrap();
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
