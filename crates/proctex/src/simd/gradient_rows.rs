//! Row kernels of the gradient noises: the lecture's Perlin noise (random
//! unit gradient plus node value) and improved Perlin (12 edge gradients),
//! in 2D and 3D, for rows along x.
//!
//! Both share `crate::kernel::gradient::gradient_core`'s sum; they differ in
//! the per-axis weights (the lecture's `2|t|^3 - 3t^2 + 1` or the quintic
//! fade) and in the node data, which the caller puts in per-row tables built from [`node_block`]s.
//! The lane code below mirrors `gradient_core` operation for operation.

use super::backend::Backend;
use super::entry;
use super::plan::{run, Chunk, Out, XPlan};
use super::taps::Fixed;

/// Components per fixed-axis combination in a gradient row's tables:
/// `[ga, gb*ty, d, gb]` in 2D, `[ga, gb*ty, gc*tz, d, gb, gc]` in 3D (the
/// y and z products are the ones the scalar sum forms, precomputed per row).
pub(crate) const fn grad_comps(d3: bool) -> usize {
    if d3 {
        6
    } else {
        4
    }
}

/// A gradient-noise row (2D, or 3D along x): the x plan, the per-row tables
/// (`combo * comps + comp` tables of `len`, indexed by the plan's `m`), the
/// fixed axes, and the scales.
pub(crate) struct GRow<'a> {
    pub plan: &'a XPlan,
    pub tab: *const f32,
    pub len: usize,
    pub y: Fixed,
    /// Unused in 2D.
    pub z: Fixed,
    /// Output scale of the value (`C`, the normalisation).
    pub norm: f32,
    /// Gradient scale after `norm` (the frequency, f32).
    pub freq32: f32,
}

struct KG<'a, 'b, const D3: bool, const HD: bool, const G: bool> {
    r: &'a GRow<'b>,
    out: Out<3>,
}

impl<const D3: bool, const HD: bool, const G: bool> Chunk for KG<'_, '_, D3, HD, G> {
    /// `gradient_core::<D>` on `LANES` samples, operation for operation,
    /// with the y (and z) axes broadcast. Corners run with axis 0 fastest;
    /// the leading `0.0 +` of each sum is applied once at the end (it only
    /// turns a final `-0.0` into `+0.0`), and with `HD` false the node value
    /// term (all `±0.0`) is left out, which changes no bit either: a sum
    /// started at `+0.0` never ends at `-0.0`, so the sign of a zero addend
    /// is invisible.
    #[inline(always)]
    unsafe fn chunk<B: Backend>(&mut self, i0: usize, m: usize, kl: B::I) {
        // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
        unsafe {
            let (r, out) = (self.r, self.out);
            let p = r.plan;
            let c = grad_comps(D3);
            let t = |combo: usize, comp: usize, o0: usize| {
                r.tab.add((combo * c + comp) * r.len + m + o0)
            };
            let one = B::splat(1.0);
            let fx = B::load(p.fx(i0));
            let tx = [fx, B::sub(fx, one)];
            let wx = [B::load(p.w(0, i0)), B::load(p.w(1, i0))];
            let dwx = if G {
                [B::load(p.dw(0, i0)), B::load(p.dw(1, i0))]
            } else {
                wx
            };
            let mut value = B::splat(0.0);
            let mut g = [B::splat(0.0); 3];
            let nz = if D3 { 2 } else { 1 };
            let d_comp = if D3 { 3 } else { 2 };
            let mut first = true;
            for o2 in 0..nz {
                let wz = B::splat(r.z.w[o2]);
                for o1 in 0..2 {
                    let combo = o1 + 2 * o2;
                    let wy = B::splat(r.y.w[o1]);
                    for o0 in 0..2 {
                        let ga = B::lookup(t(combo, 0, o0), kl);
                        let mut kn = B::mul(ga, tx[o0]);
                        if HD {
                            kn = B::add(B::lookup(t(combo, d_comp, o0), kl), kn);
                        }
                        kn = B::add(kn, B::lookup(t(combo, 1, o0), kl));
                        if D3 {
                            kn = B::add(kn, B::lookup(t(combo, 2, o0), kl));
                        }
                        let wxy = B::mul(wx[o0], wy);
                        let w = if D3 { B::mul(wxy, wz) } else { wxy };
                        let term = B::mul(w, kn);
                        value = if first { term } else { B::add(value, term) };
                        if G {
                            let gb = B::lookup(t(combo, d_comp + 1, o0), kl);
                            let mut terms = [B::splat(0.0); 3];
                            if D3 {
                                let gc = B::lookup(t(combo, 5, o0), kl);
                                let w0 = B::mul(B::mul(dwx[o0], wy), wz);
                                let w1 = B::mul(B::mul(wx[o0], B::splat(r.y.dw[o1])), wz);
                                let w2 = B::mul(wxy, B::splat(r.z.dw[o2]));
                                for (j, (wj, gj)) in
                                    [(w0, ga), (w1, gb), (w2, gc)].into_iter().enumerate()
                                {
                                    terms[j] = B::add(B::mul(wj, kn), B::mul(w, gj));
                                }
                            } else {
                                let w0 = B::mul(dwx[o0], wy);
                                let w1 = B::mul(wx[o0], B::splat(r.y.dw[o1]));
                                terms[0] = B::add(B::mul(w0, kn), B::mul(w, ga));
                                terms[1] = B::add(B::mul(w1, kn), B::mul(w, gb));
                            }
                            for j in 0..(if D3 { 3 } else { 2 }) {
                                g[j] = if first {
                                    terms[j]
                                } else {
                                    B::add(g[j], terms[j])
                                };
                            }
                        }
                        first = false;
                    }
                }
            }
            let zero = B::splat(0.0);
            let nv = B::splat(r.norm);
            B::store(out.v.add(i0), B::mul(B::add(value, zero), nv));
            if G {
                if let Some(gp) = out.g {
                    let fsv = B::splat(r.freq32);
                    for j in 0..(if D3 { 3 } else { 2 }) {
                        let gj = B::mul(B::mul(B::add(g[j], zero), nv), fsv);
                        B::store(gp[j].add(i0), gj);
                    }
                }
            }
        }
    }
}

#[inline(always)]
unsafe fn grow_impl<B: Backend>(r: &GRow, out: Out<3>, d3: bool, hd: bool) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        let p = r.plan;
        macro_rules! go {
            ($d3:literal, $hd:literal, $g:literal) => {
                run::<B, _>(p, &mut KG::<$d3, $hd, $g> { r, out })
            };
        }
        match (d3, hd, out.g.is_some()) {
            (false, false, false) => go!(false, false, false),
            (false, false, true) => go!(false, false, true),
            (false, true, false) => go!(false, true, false),
            (false, true, true) => go!(false, true, true),
            (true, false, false) => go!(true, false, false),
            (true, false, true) => go!(true, false, true),
            (true, true, false) => go!(true, true, false),
            (true, true, true) => go!(true, true, true),
        }
    }
}

entry!(
    /// A gradient-noise row at `level` (pointers valid for the plan's `n`
    /// values; `out.g[2]` unused in 2D). `d3`: 3D tables; `hd`: the node
    /// value term is present (some node value is not `±0`).
    pub(crate) fn grow = grow_impl(r: &GRow, out: Out<3>, d3: bool, hd: bool)
);
