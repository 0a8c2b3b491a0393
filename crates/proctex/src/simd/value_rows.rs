//! Row kernels of lattice value noise (every interpolation kernel: 1, 2 or
//! 4 taps per axis) and white noise (one tap, weight 1), 2D and 3D rows
//! along x, mirroring `crate::kernel::value::value_core` operation for
//! operation (nodes with axis 0 fastest, weights multiplied from axis 0 up).
//! The node tables hold one component, the node value; the x taps come from
//! the row's plan.

use super::backend::Backend;
use super::entry;
use super::plan::{run, Chunk, Out, XPlan};
use super::taps::Fixed;

/// A value-noise row: the plan, the tables (`T^(D-1)` combinations of the
/// fixed axes' taps, `y` tap fastest, each of `len`), the fixed axes' tap
/// weights, and the gradient scale.
pub(crate) struct VRow<'a> {
    pub plan: &'a XPlan,
    pub tab: *const f32,
    pub len: usize,
    pub y: Fixed,
    /// Unused in 2D.
    pub z: Fixed,
    pub freq32: f32,
}

struct KV<'a, 'b, const T: usize, const D3: bool, const G: bool> {
    r: &'a VRow<'b>,
    out: Out<3>,
}

impl<const T: usize, const D3: bool, const G: bool> Chunk for KV<'_, '_, T, D3, G> {
    /// `value_core::<D, T>` on `LANES` samples. As in the gradient kernels
    /// the leading `0.0 +` of each sum is applied once at the end.
    #[inline(always)]
    unsafe fn chunk<B: Backend>(&mut self, i0: usize, m: usize, kl: B::I) {
        // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
        unsafe {
            let (r, out) = (self.r, self.out);
            let p = r.plan;
            let wx: [B::F; T] = std::array::from_fn(|t| B::load(p.w(t, i0)));
            let dwx: [B::F; T] = if G {
                std::array::from_fn(|t| B::load(p.dw(t, i0)))
            } else {
                wx
            };
            let mut value = B::splat(0.0);
            let mut g = [B::splat(0.0); 3];
            let nz = if D3 { T } else { 1 };
            let mut first = true;
            for i2 in 0..nz {
                let wz = B::splat(r.z.w[i2]);
                for i1 in 0..T {
                    let combo = i1 + T * i2;
                    let wy = B::splat(r.y.w[i1]);
                    for i0x in 0..T {
                        let v = B::lookup(r.tab.add(combo * r.len + m + i0x), kl);
                        let wxy = B::mul(wx[i0x], wy);
                        let w = if D3 { B::mul(wxy, wz) } else { wxy };
                        let term = B::mul(w, v);
                        value = if first { term } else { B::add(value, term) };
                        if G {
                            let mut terms = [B::splat(0.0); 3];
                            if D3 {
                                let w0 = B::mul(B::mul(dwx[i0x], wy), wz);
                                let w1 = B::mul(B::mul(wx[i0x], B::splat(r.y.dw[i1])), wz);
                                let w2 = B::mul(wxy, B::splat(r.z.dw[i2]));
                                terms = [B::mul(w0, v), B::mul(w1, v), B::mul(w2, v)];
                            } else {
                                let w0 = B::mul(dwx[i0x], wy);
                                let w1 = B::mul(wx[i0x], B::splat(r.y.dw[i1]));
                                terms[0] = B::mul(w0, v);
                                terms[1] = B::mul(w1, v);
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
            B::store(out.v.add(i0), B::add(value, zero));
            if G {
                if let Some(gp) = out.g {
                    let fsv = B::splat(r.freq32);
                    for j in 0..(if D3 { 3 } else { 2 }) {
                        B::store(gp[j].add(i0), B::mul(B::add(g[j], zero), fsv));
                    }
                }
            }
        }
    }
}

#[inline(always)]
unsafe fn row_impl<B: Backend>(r: &VRow, out: Out<3>, taps: usize, d3: bool) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        let p = r.plan;
        macro_rules! go {
            ($t:literal, $d3:literal, $g:literal) => {
                run::<B, _>(p, &mut KV::<$t, $d3, $g> { r, out })
            };
        }
        match (taps, d3, out.g.is_some()) {
            (1, false, false) => go!(1, false, false),
            (1, false, true) => go!(1, false, true),
            (1, true, false) => go!(1, true, false),
            (1, true, true) => go!(1, true, true),
            (2, false, false) => go!(2, false, false),
            (2, false, true) => go!(2, false, true),
            (2, true, false) => go!(2, true, false),
            (2, true, true) => go!(2, true, true),
            (_, false, false) => go!(4, false, false),
            (_, false, true) => go!(4, false, true),
            (_, true, false) => go!(4, true, false),
            (_, true, true) => go!(4, true, true),
        }
    }
}

entry!(
    /// A value-noise row at `level` with `taps` (1, 2 or 4) taps per axis
    /// (`out.g[2]` unused in 2D).
    pub(crate) fn row = row_impl(r: &VRow, out: Out<3>, taps: usize, d3: bool)
);

/// `hash::lowbias32` lane by lane.
#[inline(always)]
unsafe fn lowbias32<B: Backend>(mut h: B::I) -> B::I {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        h = B::ixor(h, B::srl::<16>(h));
        h = B::imul(h, B::isplat(0x7FEB_352D));
        h = B::ixor(h, B::srl::<15>(h));
        h = B::imul(h, B::isplat(0x846C_A68Bu32 as i32));
        B::ixor(h, B::srl::<16>(h))
    }
}

/// Node values `to_signed_unit(hash_cell(seed, [x0 + m, y(, z)]))` for
/// `m in 0..out.len()` (x wrapping, not periodic), with `yz = y * PY (^ z *
/// PZ)` precomputed: `hash_cell`'s xors commute, so the bits are the same.
#[inline(always)]
unsafe fn hash_block_impl<B: Backend>(seed: u32, x0: i32, yz: u32, out: &mut [f32]) {
    // SAFETY: the caller's contract: the CPU supports the backend's level and the plan, tables and outputs cover every sample accessed.
    unsafe {
        let base = B::isplat((seed ^ yz) as i32);
        let px = B::isplat(crate::hash::PX as i32);
        let scale = B::splat(2.0 / 16_777_215.0);
        let one = B::splat(1.0);
        let mut i = 0;
        while i + B::LANES <= out.len() {
            let x = B::iadd(B::isplat(x0.wrapping_add(i as i32)), B::iota());
            let h = lowbias32::<B>(B::ixor(base, B::imul(x, px)));
            let v = B::sub(B::mul(B::itof(B::srl::<8>(h)), scale), one);
            B::store(out.as_mut_ptr().add(i), v);
            i += B::LANES;
        }
        if i < out.len() {
            hash_block_impl::<super::backend::Lane1>(
                seed,
                x0.wrapping_add(i as i32),
                yz,
                &mut out[i..],
            );
        }
    }
}

entry!(
    /// Value-noise node values of a row block at `level` (see
    /// [`hash_block_impl`]).
    pub(crate) fn hash_block = hash_block_impl(seed: u32, x0: i32, yz: u32, out: &mut [f32])
);
