//! Row kernels of lattice value noise with the 2-tap kernels (linear,
//! smoothstep, quintic), 2D and 3D rows along x, mirroring
//! [`crate::noise::value::value_core`] operation for operation (nodes with
//! axis 0 fastest, weights multiplied from axis 0 up). The node tables hold
//! one component, the node value.

#![allow(unsafe_op_in_unsafe_fn)]

use super::entry;
use super::perlin::{weights, Fixed, NodeTables, Out, Weights};
use super::rows::{for_chunks, Chunk, RowRange};
use super::vector::{Backend, RowX};

/// A value-noise row (2D when `z` is `None`).
pub(crate) struct VRow<'a> {
    pub n: usize,
    pub x: RowX,
    pub range: RowRange,
    pub tables: &'a NodeTables,
    pub y: Fixed,
    pub z: Option<Fixed>,
    pub kind: Weights,
    pub freq32: f32,
}

#[inline(always)]
unsafe fn lanes<B: Backend, const G: bool>(
    r: &VRow,
    base: usize,
    kl: B::I,
    fx: B::F,
) -> (B::F, [B::F; 3]) {
    let (wx, dwx) = weights::<B>(r.kind, fx);
    let mut value = B::splat(0.0);
    let mut g = [B::splat(0.0); 3];
    let nodes = if r.z.is_some() { 8 } else { 4 };
    for j in 0..nodes {
        let (i0, i1, i2) = (j & 1, (j >> 1) & 1, j >> 2);
        let v = B::lookup(r.tables.ptr(i1 + 2 * i2, 0, 1, base + 1 + i0), kl);
        let wy = B::splat(r.y.w[i1]);
        let wxy = B::mul(wx[i0], wy);
        match r.z {
            None => {
                value = B::add(value, B::mul(wxy, v));
                if G {
                    let w0 = B::mul(dwx[i0], wy);
                    let w1 = B::mul(wx[i0], B::splat(r.y.dw[i1]));
                    g[0] = B::add(g[0], B::mul(w0, v));
                    g[1] = B::add(g[1], B::mul(w1, v));
                }
            }
            Some(z) => {
                let wz = B::splat(z.w[i2]);
                value = B::add(value, B::mul(B::mul(wxy, wz), v));
                if G {
                    let w0 = B::mul(B::mul(dwx[i0], wy), wz);
                    let w1 = B::mul(B::mul(wx[i0], B::splat(r.y.dw[i1])), wz);
                    let w2 = B::mul(wxy, B::splat(z.dw[i2]));
                    g[0] = B::add(g[0], B::mul(w0, v));
                    g[1] = B::add(g[1], B::mul(w1, v));
                    g[2] = B::add(g[2], B::mul(w2, v));
                }
            }
        }
    }
    (value, g)
}

struct KV<'a, 'b> {
    r: &'a VRow<'b>,
    out: Out<3>,
}

impl Chunk for KV<'_, '_> {
    #[inline(always)]
    unsafe fn chunk<B: Backend>(&mut self, i0: usize, base: usize, kl: B::I, fx: B::F) {
        let (r, out) = (self.r, self.out);
        let d = if r.z.is_some() { 3 } else { 2 };
        if let Some(gp) = out.g {
            let (v, g) = lanes::<B, true>(r, base, kl, fx);
            B::store(out.v.add(i0), v);
            for j in 0..d {
                B::store(gp[j].add(i0), B::mul(g[j], B::splat(r.freq32)));
            }
        } else {
            let (v, _) = lanes::<B, false>(r, base, kl, fx);
            B::store(out.v.add(i0), v);
        }
    }
}

#[inline(always)]
unsafe fn row_impl<B: Backend>(r: &VRow, out: Out<3>) {
    for_chunks::<B, _>(&r.x, r.n, r.range, &mut KV { r, out });
}

entry!(
    /// A value-noise row at `level` (`out.g[2]` unused in 2D).
    pub(crate) fn row = row_impl(r: &VRow, out: Out<3>)
);
