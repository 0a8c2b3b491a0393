//! Lattice noises over lines: the entry points the noise types' batch
//! methods call with their [`Lattice`] description. Each picks the level,
//! fetches the line's x plan ([`super::plan::plan`]), builds the per-row node
//! tables from node-data blocks ([`super::blocks`], shared by consecutive
//! rows, octaves and calls), runs the row kernel
//! ([`super::gradient_rows`], [`super::value_rows`]), and falls back to the
//! scalar reference ([`Lattice::grad64`]) sample by sample where a kernel
//! does not apply (`Level::Scalar`, lines not along x, 4D, coordinates
//! beyond the split range, non-finite input, rows stepping more than a cell
//! per sample).

use super::backend::{split_q, RowX};
use super::blocks::{node_block, with_block, BlockKey, NoiseKey};
use super::gradient_rows::{self as gk, grad_comps, GRow};
use super::plan::{self, with_scratch, Out, XKind};
use super::taps::{Fixed, Weights};
use super::value_rows::{self as vk, VRow};
use super::{active, Level};
use crate::field::{GradVec, LineD, Point, ValueGrad};
use crate::hash::{hash_cell, to_signed_unit, PY, PZ};
use crate::interp::{self, Interp};
use crate::kernel::gradient::{
    improved_gradient2, improved_gradient3, lecture_node, lecture_weights,
};
use crate::kernel::{Kind, Lattice};
use crate::lattice::Period;
use std::cell::RefCell;

/// Values of `line` (`out[i] = k.sample64(line.point(i))`) at the active
/// level.
pub(crate) fn line<const D: usize>(k: &Lattice<D>, line: &LineD<D>, out: &mut [f32]) {
    line_at(k, active(), line, out);
}

/// Values and gradients of `line` (`out[i] = k.grad64(line.point(i))`) at
/// the active level.
pub(crate) fn line_grad<const D: usize, G: GradVec>(
    k: &Lattice<D>,
    line: &LineD<D>,
    out: &mut [ValueGrad<G>],
) {
    line_grad_at(k, active(), line, out);
}

/// Values at arbitrary points (`out[i] = k.sample64(points[i])`): the
/// point kernels of [`super::points`].
pub(crate) fn points<const D: usize, P: Point>(k: &Lattice<D>, points: &[P], out: &mut [f32]) {
    super::points::values(k, points, out);
}

/// Values and gradients at arbitrary points (`out[i] = k.grad64(points[i])`).
pub(crate) fn points_grad<const D: usize, P: Point>(
    k: &Lattice<D>,
    points: &[P],
    out: &mut [ValueGrad<P::G>],
) {
    super::points::grads(k, points, out);
}

/// [`line`] at `level`.
pub(crate) fn line_at<const D: usize>(
    k: &Lattice<D>,
    level: Level,
    line: &LineD<D>,
    out: &mut [f32],
) {
    if kernels_apply(level, line) {
        let o = Out {
            v: out.as_mut_ptr(),
            g: None,
        };
        // SAFETY: `o.v` points into `out`, `out.len()` values.
        if unsafe { rows(k, level, line, out.len(), o) } {
            return;
        }
    }
    for (i, v) in out.iter_mut().enumerate() {
        *v = k.sample64(line.point(i));
    }
}

/// [`line_grad`] at `level`.
pub(crate) fn line_grad_at<const D: usize, G: GradVec>(
    k: &Lattice<D>,
    level: Level,
    line: &LineD<D>,
    out: &mut [ValueGrad<G>],
) {
    if kernels_apply(level, line) && grad_line(k, level, line, out) {
        return;
    }
    for (i, r) in out.iter_mut().enumerate() {
        let (v, g) = k.grad64(line.point(i));
        *r = ValueGrad::new(v, G::from_fn(|a| g[a]));
    }
}

/// Whether the row kernels can take `line` at `level` (they may still
/// decline a line, e.g. one beyond the split range).
#[inline]
fn kernels_apply<const D: usize>(level: Level, line: &LineD<D>) -> bool {
    level > Level::Scalar && (D == 2 || D == 3) && line.is_along_x()
}

/// Values and gradients of `line` through the kernels into `out`; false
/// (nothing written) when they do not apply.
fn grad_line<const D: usize, G: GradVec>(
    k: &Lattice<D>,
    level: Level,
    line: &LineD<D>,
    out: &mut [ValueGrad<G>],
) -> bool {
    let n = out.len();
    with_grad_buf((D + 1) * n, |buf| {
        let (v, g) = buf.split_at_mut(n);
        let mut planes = g.chunks_mut(n.max(1));
        let gx = planes
            .next()
            .map_or(std::ptr::null_mut(), |p| p.as_mut_ptr());
        let gy = planes
            .next()
            .map_or(std::ptr::null_mut(), |p| p.as_mut_ptr());
        let gz = if D == 3 {
            planes
                .next()
                .map_or(std::ptr::null_mut(), |p| p.as_mut_ptr())
        } else {
            std::ptr::null_mut()
        };
        let o = Out {
            v: v.as_mut_ptr(),
            g: Some([gx, gy, gz]),
        };
        // SAFETY: the pointers cover `n` values each (`gz` only in 3D, the
        // only case the kernels write it).
        if !unsafe { rows(k, level, line, n, o) } {
            return false;
        }
        let (gx, rest) = g.split_at(n);
        let (gy, gz) = rest.split_at(n);
        if D == 2 {
            for (((r, &v), &x), &y) in out.iter_mut().zip(&*v).zip(gx).zip(gy) {
                *r = ValueGrad::new(v, G::from_fn(|a| if a == 0 { x } else { y }));
            }
        } else {
            for ((((r, &v), &x), &y), &z) in out.iter_mut().zip(&*v).zip(gx).zip(gy).zip(gz) {
                *r = ValueGrad::new(v, G::from_fn(|a| [x, y, z][a]));
            }
        }
        true
    })
}

thread_local! {
    /// The value and gradient planes of [`grad_line`], reused across rows
    /// and octaves.
    static GRAD_BUF: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on a per-thread buffer of `len` floats (contents unspecified;
/// a fresh one if the buffer is in use).
#[inline(always)]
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

/// The row kernel of `k` on a line along x (2D or 3D); false (nothing
/// written) when it does not apply.
///
/// # Safety
/// `out.v` (and `out.g`'s first `D` pointers, if any) must be valid for `n`
/// writes.
unsafe fn rows<const D: usize>(
    k: &Lattice<D>,
    level: Level,
    line: &LineD<D>,
    n: usize,
    out: Out<3>,
) -> bool {
    let seed = k.seed;
    // SAFETY: forwarded from the caller.
    unsafe {
        match k.kind {
            Kind::Perlin { amp } => grad_rows(
                &GradNoise::new(k, Weights::Lecture, amp),
                level,
                line,
                n,
                out,
                |x, y, z| {
                    if D == 2 {
                        let (g, d) = lecture_node::<2>(hash_cell(seed, [x, y]), amp);
                        [g[0], g[1], 0.0, d]
                    } else {
                        let (g, d) = lecture_node::<3>(hash_cell(seed, [x, y, z]), amp);
                        [g[0], g[1], g[2], d]
                    }
                },
            ),
            Kind::Improved => grad_rows(
                &GradNoise::new(k, Weights::Quintic, 0.0),
                level,
                line,
                n,
                out,
                |x, y, z| {
                    if D == 2 {
                        let g = improved_gradient2(hash_cell(seed, [x, y]));
                        [g[0], g[1], 0.0, 0.0]
                    } else {
                        let g = improved_gradient3(hash_cell(seed, [x, y, z]));
                        [g[0], g[1], g[2], 0.0]
                    }
                },
            ),
            Kind::Value(i) => value_rows(k, level, line, n, out, Some(i), 20),
            Kind::White => value_rows(k, level, line, n, out, None, 30),
        }
    }
}

/// The splits of a line's fixed axes (1 and 2) as the scalar path computes
/// them, `None` outside the split range.
#[inline]
fn fixed_axes<const D: usize>(line: &LineD<D>, freq: f64) -> Option<[(i32, f32); 2]> {
    let mut fixed = [(0i32, 0.0f32); 2];
    for k in 1..D {
        fixed[k - 1] = split_q(((line.origin[k] * line.pre) * line.scale + line.offset[k]) * freq)?;
    }
    Some(fixed)
}

/// The x coordinate of a line's samples before the split.
#[inline]
fn rowx<const D: usize>(line: &LineD<D>, freq: f64) -> RowX {
    RowX {
        x0: line.origin[0],
        dx: line.step[0],
        s: line.pre,
        a: line.scale,
        b: line.offset[0],
        c: freq,
    }
}

#[inline]
fn fixed_lecture(f: f32) -> Fixed {
    let (w, dw) = lecture_weights(f);
    Fixed {
        w: [w[0], w[1], 0.0, 0.0],
        dw: [dw[0], dw[1], 0.0, 0.0],
        t: [f, f - 1.0],
    }
}

#[inline]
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
    #[inline]
    fn new(k: &Lattice<D>, kind: Weights, amp: f32) -> Self {
        GradNoise {
            key: NoiseKey {
                tag: D as u8 + if kind == Weights::Lecture { 0 } else { 10 },
                seed: k.seed,
                period: period3(&k.period),
                amp: amp.to_bits(),
            },
            freq: k.freq,
            freq32: k.freq32,
            norm: k.norm,
            period: k.period,
            kind,
            has_d: amp != 0.0,
        }
    }

    #[inline]
    fn fixed(&self, f: f32) -> Fixed {
        match self.kind {
            Weights::Lecture => fixed_lecture(f),
            _ => fixed_quintic(f),
        }
    }
}

#[inline]
fn copy(dst: &mut [f32], src: &[f32]) {
    dst.copy_from_slice(src);
}

/// `dst = src * t` (the products the scalar sum forms).
#[inline]
fn scale(dst: &mut [f32], src: &[f32], t: f32) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = s * t;
    }
}

/// A gradient-noise row (2D, or 3D along x): the plan, per-row tables from
/// the fixed-axis node blocks (`node(x, y, z) -> [ga, gb, gc, d]`), then the
/// kernel.
///
/// # Safety
/// As [`rows`].
unsafe fn grad_rows<const D: usize>(
    g: &GradNoise<D>,
    level: Level,
    line: &LineD<D>,
    n: usize,
    out: Out<3>,
    node: impl Fn(i32, i32, i32) -> [f32; 4],
) -> bool {
    // SAFETY: forwarded from the caller (see `# Safety`).
    unsafe {
        let Some([(cy, fy), (cz, fz)]) = fixed_axes(line, g.freq) else {
            return false;
        };
        let x = rowx(line, g.freq);
        let Some(plan) = plan::plan(level, &x, n, XKind::Two(g.kind)) else {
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
}

#[inline]
fn period3<const D: usize>(p: &Period<D>) -> [u32; 3] {
    std::array::from_fn(|i| if i < D { p.0[i] } else { 0 })
}

/// The fixed-axis taps of a value-noise row: the first tap offset and the
/// tap weights, as `value_core` computes them.
#[inline]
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
///
/// # Safety
/// As [`rows`].
unsafe fn value_rows<const D: usize>(
    k: &Lattice<D>,
    level: Level,
    line: &LineD<D>,
    n: usize,
    out: Out<3>,
    interp: Option<Interp>,
    tag: u8,
) -> bool {
    // SAFETY: forwarded from the caller (see `# Safety`).
    unsafe {
        let (seed, freq, freq32, period, tag) = (k.seed, k.freq, k.freq32, k.period, tag + D as u8);
        let noise_key = NoiseKey {
            tag,
            seed,
            period: period3(&period),
            amp: 0,
        };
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
        let x = rowx(line, freq);
        let Some(plan) = plan::plan(level, &x, n, kind) else {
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
                    noise: noise_key,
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
                        vk::hash_block(level, seed, x0, yz, &mut b[..range.nodes()]);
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
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::field::{Field, Line};
    use crate::fractal::{Fractal, FractalParams};
    use crate::noise::{
        ImprovedParams, ImprovedPerlin, Perlin, PerlinParams, ValueNoise, ValueParams, WhiteNoise,
        WhiteParams,
    };
    use crate::seed::Seed;
    use glam::{DVec2, DVec3, Vec2, Vec3};
    use proptest::prelude::*;

    fn bits<G: GradVec>(v: &[ValueGrad<G>]) -> Vec<Vec<u32>> {
        v.iter()
            .map(|g| {
                std::iter::once(g.value.to_bits())
                    .chain((0..G::DIM).map(|a| g.grad.axis(a).to_bits()))
                    .collect()
            })
            .collect()
    }

    fn fbits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Every level's line (values and gradients) equals the scalar
    /// reference at each point, bit for bit.
    pub(crate) fn check_line<const D: usize, G: GradVec>(
        k: &Lattice<D>,
        line: &LineD<D>,
        n: usize,
    ) {
        assert_eq!(G::DIM, D);
        let reference: Vec<u32> = (0..n)
            .map(|i| k.sample64(line.point(i)).to_bits())
            .collect();
        let ref_g: Vec<ValueGrad<G>> = (0..n)
            .map(|i| {
                let (v, g) = k.grad64(line.point(i));
                ValueGrad::new(v, G::from_fn(|a| g[a]))
            })
            .collect();
        for level in crate::simd::tested_levels() {
            let mut out = vec![f32::NAN; n];
            line_at(k, level, line, &mut out);
            assert_eq!(fbits(&out), reference, "{level:?} values");
            let mut g = vec![ValueGrad::<G>::default(); n];
            line_grad_at(k, level, line, &mut g);
            assert_eq!(bits(&g), bits(&ref_g), "{level:?} gradients");
        }
    }

    fn line2(origin: DVec2, dx: f64) -> LineD<2> {
        Line::along_x(origin, dx).to_d()
    }

    fn line3(origin: DVec3, step: DVec3) -> LineD<3> {
        Line::new(origin, step).to_d()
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

    fn perlin<const D: usize>(seed: u64, amp: f32, freq: f64, period: u32) -> Lattice<D> {
        *Perlin::new(PerlinParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::splat(period),
            value_amplitude: amp,
        })
        .unwrap()
        .kernel()
    }

    fn improved<const D: usize>(seed: u64, freq: f64, period: u32) -> Lattice<D> {
        *ImprovedPerlin::new(ImprovedParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::splat(period),
        })
        .unwrap()
        .kernel()
    }

    fn value<const D: usize>(seed: u64, freq: f64, period: u32, k: usize) -> Lattice<D> {
        *ValueNoise::new(ValueParams {
            seed: Seed(seed),
            frequency: freq,
            period: Period::splat(period),
            interp: Interp::ALL[k],
        })
        .unwrap()
        .kernel()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]
        #[test]
        fn perlin2_rows_are_bit_identical(
            seed in 0u64..1000, amp in prop_oneof![Just(0.0f32), 0.0f32..2.0],
            period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3,
        ) {
            check_line::<2, Vec2>(&perlin(seed, amp, freq, period), &line2(DVec2::new(x0, y), dx), n);
        }

        #[test]
        fn perlin3_rows_are_bit_identical(
            seed in 0u64..1000, amp in prop_oneof![Just(0.0f32), 0.0f32..2.0],
            period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
            oblique in proptest::bool::weighted(0.1),
        ) {
            let step = if oblique { DVec3::new(dx, 0.1, -0.2) } else { DVec3::new(dx, 0.0, 0.0) };
            check_line::<3, Vec3>(&perlin(seed, amp, freq, period), &line3(DVec3::new(x0, y, z), step), n);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn improved_rows_are_bit_identical(
            seed in 0u64..1000, period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
        ) {
            check_line::<2, Vec2>(&improved(seed, freq, period), &line2(DVec2::new(x0, y), dx), n);
            let l = line3(DVec3::new(x0, y, z), DVec3::new(dx, 0.0, 0.0));
            check_line::<3, Vec3>(&improved(seed, freq, period), &l, n);
        }

        /// Lines seen through a pre-scale, a scale and an offset (octave
        /// rows, solid textures' noise rows) at every level equal the
        /// reference, values and gradients; `-0.0` fixed coordinates too.
        #[test]
        fn affine_lines_are_bit_identical(
            seed in 0u64..1000, (x0, dx, _f, n) in row_strategy(), y in -1e3f64..1e3,
            pre in prop_oneof![Just(1.0f64), Just(0.7), 0.01f64..40.0, -3.0f64..-0.1],
            scale in prop_oneof![Just(1.0f64), Just(2.0), 0.5f64..40.0], ox in -300.0f64..300.0,
            negzero in proptest::bool::weighted(0.2), none in proptest::bool::weighted(0.2),
            k in 0usize..6,
        ) {
            let y = if negzero { -0.0 } else { y };
            let off2 = if none { [-0.0; 2] } else { [ox, -ox] };
            let off3 = if none { [-0.0; 3] } else { [ox, 1.5, -ox] };
            let l2 = LineD { origin: [x0, y], step: [dx, 0.0], pre, scale, offset: off2 };
            let l3 = LineD { origin: [x0, y, -y], step: [dx, 0.0, 0.0], pre, scale, offset: off3 };
            check_line::<2, Vec2>(&perlin(seed, 0.3, 0.7, 0), &l2, n);
            check_line::<2, Vec2>(&value(seed, 1.1, 0, k), &l2, n);
            check_line::<3, Vec3>(&improved(seed, 1.3, 0), &l3, n);
        }

        #[test]
        fn value_rows_are_bit_identical(
            seed in 0u64..1000, period in prop_oneof![Just(0u32), 1u32..9],
            (x0, dx, freq, n) in row_strategy(), y in -1e3f64..1e3, z in -1e3f64..1e3,
            k in 0usize..6,
        ) {
            check_line::<2, Vec2>(&value(seed, freq, period, k), &line2(DVec2::new(x0, y), dx), n);
            let l = line3(DVec3::new(x0, y, z), DVec3::new(dx, 0.0, 0.0));
            check_line::<3, Vec3>(&value(seed, freq, period, k), &l, n);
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
            // One cell per sample at frequency 1 and step 1 (pixels).
            let (dx, freq) = if per_sample { (1.0, 1.0) } else { (dx, freq) };
            let k2 = *WhiteNoise::<2>::new(WhiteParams { seed: Seed(seed), frequency: freq, period: Period::splat(period) }).unwrap().kernel();
            let k3 = *WhiteNoise::<3>::new(WhiteParams { seed: Seed(seed), frequency: freq, period: Period::splat(period) }).unwrap().kernel();
            check_line::<2, Vec2>(&k2, &line2(DVec2::new(x0, y), dx), n);
            check_line::<3, Vec3>(&k3, &line3(DVec3::new(x0, y, z), DVec3::new(dx, 0.0, 0.0)), n);
        }

        /// fBm/turbulence/ridged lines (plain and scaled, as a solid
        /// texture samples `sum.sample64(p * f)`) equal their per-point
        /// path, values and gradients.
        #[test]
        fn fractal_lines_are_bit_identical(
            seed in 0u64..1000, (x0, dx, _f, n) in row_strategy(), y in -1e3f64..1e3,
            pre in prop_oneof![Just(1.0f64), 0.01f64..40.0, -3.0f64..-0.1],
            kind in 0usize..3, lac in prop_oneof![Just(2.0f64), 1.5f64..3.0],
            ridge in 0.5f32..1.2,
        ) {
            let params = match kind {
                0 => FractalParams::fbm(5),
                1 => FractalParams::turbulence(5),
                _ => FractalParams { ridge_offset: ridge, ..FractalParams::ridged(5) },
            }.with_lacunarity(lac).with_frequency(0.37);
            let base2 = Perlin::<2>::new(PerlinParams { seed: Seed(seed), frequency: 0.7, value_amplitude: 0.3, ..Default::default() }).unwrap();
            let base3 = ImprovedPerlin::<3>::new(ImprovedParams { seed: Seed(seed), frequency: 1.3, ..Default::default() }).unwrap();
            let f2 = Fractal::new(base2, Seed(seed), params.clone()).unwrap();
            let f3 = Fractal::new(base3, Seed(seed), params).unwrap();
            let l2 = Line::along_x(DVec2::new(x0, y), dx).then_affine(pre, DVec2::splat(-0.0)).unwrap();
            let l3 = Line::along_x(DVec3::new(x0, y, -y), dx).then_affine(pre, DVec3::splat(-0.0)).unwrap();
            let mut out = vec![f32::NAN; n];
            f2.sample_line(&l2, &mut out);
            let want: Vec<u32> = (0..n).map(|i| f2.sample64(l2.point(i)).to_bits()).collect();
            prop_assert_eq!(fbits(&out), want);
            f3.sample_line(&l3, &mut out);
            let want: Vec<u32> = (0..n).map(|i| f3.sample64(l3.point(i)).to_bits()).collect();
            prop_assert_eq!(fbits(&out), want);
            let mut g = vec![ValueGrad::<Vec2>::default(); n];
            f2.sample_line_grad(&l2, &mut g);
            let want: Vec<_> = (0..n).map(|i| f2.sample_grad64(l2.point(i))).collect();
            prop_assert_eq!(bits(&g), bits(&want));
        }
    }

    #[test]
    fn grids_match_points() {
        let f = Perlin::<2>::new(PerlinParams {
            seed: Seed(3),
            frequency: 0.05,
            value_amplitude: 0.5,
            ..Default::default()
        })
        .unwrap();
        let mut g = vec![0.0; 37 * 9];
        let (o, du, dv) = (
            DVec2::new(-3.3, 7.1),
            DVec2::new(0.7, 0.0),
            DVec2::new(0.0, 1.9),
        );
        f.fill_grid(o, du, dv, 37, &mut g);
        for (y, row) in g.chunks(37).enumerate() {
            for (x, v) in row.iter().enumerate() {
                let p = DVec2::new(-3.3 + x as f64 * 0.7, 7.1 + y as f64 * 1.9);
                assert_eq!(v.to_bits(), f.sample64(p).to_bits());
            }
        }
        let f = Perlin::<3>::new(PerlinParams {
            seed: Seed(4),
            frequency: 0.05,
            ..Default::default()
        })
        .unwrap();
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
        let k = perlin::<2>(1, 0.5, 1.0, 0);
        check_line::<2, Vec2>(&k, &line2(DVec2::new(f64::NAN, 0.5), 0.1), 20);
        check_line::<2, Vec2>(&k, &line2(DVec2::new(0.5, f64::INFINITY), 0.1), 20);
        check_line::<2, Vec2>(&k, &line2(DVec2::new(1e300, 0.5), 1e300), 20);
        check_line::<2, Vec2>(&k, &line2(DVec2::new(-2f64.powi(51), 0.5), 0.37), 40);
    }
}
