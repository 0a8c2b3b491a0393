//! Row kernels of the gradient noises: the lecture's Perlin noise (random
//! unit gradient plus node value) and improved Perlin (12 edge gradients),
//! in 2D and 3D, for rows along x.
//!
//! Both share [`crate::noise::perlin::gradient_core`]'s sum; they differ in
//! the per-axis weights (the lecture's `2|t|^3 - 3t^2 + 1` or the quintic
//! fade) and in the node data, which the caller puts in a [`NodeTables`].
//! The lane code below mirrors `gradient_core` operation for operation.

#![allow(unsafe_op_in_unsafe_fn)]

use super::entry;
use super::rows::{for_chunks, Chunk, RowRange};
use super::vector::{Backend, RowX};

/// The per-axis weight function of a gradient noise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Weights {
    /// `w(t) = 2|t|^3 - 3t^2 + 1`, `w'(t) = 6t(|t| - 1)`, at `t = f`, `f - 1`.
    Lecture,
    /// Quintic fade `s = t^3 (t (6t - 15) + 10)`: weights `(1 - s, s)`,
    /// derivatives `(-ds, ds)` with `ds = 30 t^2 (t - 1)^2`.
    Quintic,
    /// `interp::linear`: `(1 - t, t)`, derivatives `(-1, 1)`.
    Linear,
    /// `interp::smoothstep`: `s = t^2 (3 - 2t)`, `ds = 6t(1 - t)`.
    Smoothstep,
}

/// Weights and derivative weights of nodes 0 and 1 on one axis, exactly as
/// the scalar code computes them.
#[inline(always)]
pub(crate) unsafe fn weights<B: Backend>(kind: Weights, f: B::F) -> ([B::F; 2], [B::F; 2]) {
    let one = B::splat(1.0);
    match kind {
        Weights::Lecture => {
            let (w0, d0) = lecture::<B>(f);
            let (w1, d1) = lecture::<B>(B::sub(f, one));
            ([w0, w1], [d0, d1])
        }
        Weights::Quintic => {
            let t2 = B::mul(f, f);
            let inner = B::add(
                B::mul(f, B::sub(B::mul(f, B::splat(6.0)), B::splat(15.0))),
                B::splat(10.0),
            );
            let s = B::mul(B::mul(t2, f), inner);
            let u = B::sub(f, one);
            let ds = B::mul(B::mul(B::splat(30.0), t2), B::mul(u, u));
            // `-ds` is a sign flip (not `0 - ds`, which differs at 0).
            ([B::sub(one, s), s], [B::mul(ds, B::splat(-1.0)), ds])
        }
        Weights::Linear => ([B::sub(one, f), f], [B::splat(-1.0), one]),
        Weights::Smoothstep => {
            let s = B::mul(
                B::mul(f, f),
                B::sub(B::splat(3.0), B::mul(B::splat(2.0), f)),
            );
            let ds = B::mul(B::mul(B::splat(6.0), f), B::sub(one, f));
            ([B::sub(one, s), s], [B::mul(ds, B::splat(-1.0)), ds])
        }
    }
}

/// The lecture weight `2|t|^3 - 3t^2 + 1` and its derivative `6t(|t| - 1)`.
#[inline(always)]
unsafe fn lecture<B: Backend>(t: B::F) -> (B::F, B::F) {
    let one = B::splat(1.0);
    let a = B::abs(t);
    let w = B::add(
        B::mul(
            B::mul(a, a),
            B::sub(B::mul(B::splat(2.0), a), B::splat(3.0)),
        ),
        one,
    );
    let d = B::mul(B::mul(B::splat(6.0), t), B::sub(a, one));
    (w, d)
}

/// Node data of one row: for each combination of the fixed axes' node
/// offsets (2 in 2D, 4 in 3D, first axis fastest) and each component
/// (gradient `0..D`, then the value `d`), a table over the row's x nodes
/// `cmin - 1 ..= cmax + 2` (index `m = x - cmin + 1`).
pub(crate) struct NodeTables {
    pub data: Vec<f32>,
    pub len: usize,
}

impl NodeTables {
    /// Tables for `combos` fixed-axis combinations of `comps` components,
    /// filled by `node(combo, m) -> [components]`.
    pub(crate) fn build<const C: usize>(
        range: RowRange,
        combos: usize,
        mut node: impl FnMut(usize, usize) -> [f32; C],
    ) -> NodeTables {
        let len = range.table_len();
        let mut data = vec![0.0f32; len * combos * C];
        for j in 0..combos {
            for m in 0..range.span + 4 {
                let v = node(j, m);
                for (c, x) in v.into_iter().enumerate() {
                    data[(j * C + c) * len + m] = x;
                }
            }
        }
        NodeTables { data, len }
    }

    #[inline(always)]
    pub(crate) fn ptr(&self, combo: usize, comp: usize, comps: usize, m: usize) -> *const f32 {
        debug_assert!(m + 16 <= self.len);
        // SAFETY (of later reads): m + LANES <= len by construction.
        unsafe {
            self.data
                .as_ptr()
                .add((combo * comps + comp) * self.len + m)
        }
    }
}

/// The fixed-axis quantities of a row, per node offset `o` of each fixed
/// axis: weight, derivative weight, and `frac - o`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fixed {
    pub w: [f32; 2],
    pub dw: [f32; 2],
    pub t: [f32; 2],
}

/// Everything a 2D row kernel needs besides the output.
pub(crate) struct Row2<'a> {
    pub n: usize,
    pub x: RowX,
    pub range: RowRange,
    pub tables: &'a NodeTables,
    pub y: Fixed,
    pub kind: Weights,
    /// Output scale of the value (`C`, the normalisation).
    pub norm: f32,
    /// Gradient scale after `norm` (the frequency, f32).
    pub freq32: f32,
}

/// Value (and lattice-unit gradient) of `L` lanes of a 2D gradient-noise row:
/// `gradient_core::<2>` with the y axis broadcast.
#[inline(always)]
unsafe fn lanes2<B: Backend, const G: bool>(
    r: &Row2,
    base: usize,
    kl: B::I,
    fx: B::F,
) -> (B::F, B::F, B::F) {
    let (wx, dwx) = weights::<B>(r.kind, fx);
    let tx = [fx, B::sub(fx, B::splat(1.0))];
    let mut value = B::splat(0.0);
    let mut g0 = B::splat(0.0);
    let mut g1 = B::splat(0.0);
    for c in 0..4 {
        let (o0, o1) = (c & 1, c >> 1);
        let m = base + 1 + o0;
        let ga = B::lookup(r.tables.ptr(o1, 0, 3, m), kl);
        let gb = B::lookup(r.tables.ptr(o1, 1, 3, m), kl);
        let d = B::lookup(r.tables.ptr(o1, 2, 3, m), kl);
        let kn = B::add(
            B::add(d, B::mul(ga, tx[o0])),
            B::mul(gb, B::splat(r.y.t[o1])),
        );
        let wy = B::splat(r.y.w[o1]);
        let w = B::mul(wx[o0], wy);
        value = B::add(value, B::mul(w, kn));
        if G {
            let w0 = B::mul(dwx[o0], wy);
            let w1 = B::mul(wx[o0], B::splat(r.y.dw[o1]));
            g0 = B::add(g0, B::add(B::mul(w0, kn), B::mul(w, ga)));
            g1 = B::add(g1, B::add(B::mul(w1, kn), B::mul(w, gb)));
        }
    }
    (value, g0, g1)
}

/// Value (and lattice-unit gradient) of `L` lanes of a 3D gradient-noise row
/// along x: `gradient_core::<3>` with the y and z axes broadcast.
#[inline(always)]
unsafe fn lanes3<B: Backend, const G: bool>(
    r: &Row3,
    base: usize,
    kl: B::I,
    fx: B::F,
) -> (B::F, [B::F; 3]) {
    let (wx, dwx) = weights::<B>(r.kind, fx);
    let tx = [fx, B::sub(fx, B::splat(1.0))];
    let mut value = B::splat(0.0);
    let mut g = [B::splat(0.0); 3];
    for c in 0..8 {
        let (o0, o1, o2) = (c & 1, (c >> 1) & 1, c >> 2);
        let combo = o1 + 2 * o2;
        let m = base + 1 + o0;
        let ga = B::lookup(r.tables.ptr(combo, 0, 4, m), kl);
        let gb = B::lookup(r.tables.ptr(combo, 1, 4, m), kl);
        let gc = B::lookup(r.tables.ptr(combo, 2, 4, m), kl);
        let d = B::lookup(r.tables.ptr(combo, 3, 4, m), kl);
        let kn = B::add(
            B::add(
                B::add(d, B::mul(ga, tx[o0])),
                B::mul(gb, B::splat(r.y.t[o1])),
            ),
            B::mul(gc, B::splat(r.z.t[o2])),
        );
        let (wy, wz) = (B::splat(r.y.w[o1]), B::splat(r.z.w[o2]));
        let wxy = B::mul(wx[o0], wy);
        let w = B::mul(wxy, wz);
        value = B::add(value, B::mul(w, kn));
        if G {
            let w0 = B::mul(B::mul(dwx[o0], wy), wz);
            let w1 = B::mul(B::mul(wx[o0], B::splat(r.y.dw[o1])), wz);
            let w2 = B::mul(wxy, B::splat(r.z.dw[o2]));
            let gs = [ga, gb, gc];
            for (j, wj) in [w0, w1, w2].into_iter().enumerate() {
                g[j] = B::add(g[j], B::add(B::mul(wj, kn), B::mul(w, gs[j])));
            }
        }
    }
    (value, g)
}

/// Everything a 3D row kernel (rows along x) needs besides the output.
pub(crate) struct Row3<'a> {
    pub n: usize,
    pub x: RowX,
    pub range: RowRange,
    pub tables: &'a NodeTables,
    pub y: Fixed,
    pub z: Fixed,
    pub kind: Weights,
    pub norm: f32,
    pub freq32: f32,
}

/// Output pointers: values, and optionally the gradient components.
#[derive(Clone, Copy)]
pub(crate) struct Out<const D: usize> {
    pub v: *mut f32,
    pub g: Option<[*mut f32; D]>,
}

struct K2<'a, 'b> {
    r: &'a Row2<'b>,
    out: Out<2>,
}

impl Chunk for K2<'_, '_> {
    #[inline(always)]
    unsafe fn chunk<B: Backend>(&mut self, i0: usize, base: usize, kl: B::I, fx: B::F) {
        let (r, out) = (self.r, self.out);
        let nv = B::splat(r.norm);
        if let Some([gx, gy]) = out.g {
            let (v, a, b) = lanes2::<B, true>(r, base, kl, fx);
            B::store(out.v.add(i0), B::mul(v, nv));
            let fsv = B::splat(r.freq32);
            B::store(gx.add(i0), B::mul(B::mul(a, nv), fsv));
            B::store(gy.add(i0), B::mul(B::mul(b, nv), fsv));
        } else {
            let (v, _, _) = lanes2::<B, false>(r, base, kl, fx);
            B::store(out.v.add(i0), B::mul(v, nv));
        }
    }
}

struct K3<'a, 'b> {
    r: &'a Row3<'b>,
    out: Out<3>,
}

impl Chunk for K3<'_, '_> {
    #[inline(always)]
    unsafe fn chunk<B: Backend>(&mut self, i0: usize, base: usize, kl: B::I, fx: B::F) {
        let (r, out) = (self.r, self.out);
        let nv = B::splat(r.norm);
        if let Some(gp) = out.g {
            let (v, g) = lanes3::<B, true>(r, base, kl, fx);
            B::store(out.v.add(i0), B::mul(v, nv));
            let fsv = B::splat(r.freq32);
            for j in 0..3 {
                B::store(gp[j].add(i0), B::mul(B::mul(g[j], nv), fsv));
            }
        } else {
            let (v, _) = lanes3::<B, false>(r, base, kl, fx);
            B::store(out.v.add(i0), B::mul(v, nv));
        }
    }
}

#[inline(always)]
unsafe fn row2_impl<B: Backend>(r: &Row2, out: Out<2>) {
    for_chunks::<B, _>(&r.x, r.n, r.range, &mut K2 { r, out });
}

#[inline(always)]
unsafe fn row3_impl<B: Backend>(r: &Row3, out: Out<3>) {
    for_chunks::<B, _>(&r.x, r.n, r.range, &mut K3 { r, out });
}

entry!(
    /// A 2D gradient-noise row at `level` (pointers valid for `r.n` values).
    pub(crate) fn row2 = row2_impl(r: &Row2, out: Out<2>)
);
entry!(
    /// A 3D gradient-noise row along x at `level`.
    pub(crate) fn row3 = row3_impl(r: &Row3, out: Out<3>)
);
