//! The value-noise kernel: the separable reconstruction of node values with
//! any interpolation kernel of [`crate::interp`].

use crate::interp::{self, Interp};

/// The tensor-product reconstruction on one cell: value and gradient (in
/// lattice units) of `sum_n prod_a w_a * v(n)`, where `kernel(t)` gives a
/// kernel's first-node offset, weights and derivative weights, and
/// `node_value(off)` the value of node `cell + off`.
///
/// Nodes are visited with axis 0 fastest; products run from axis 0 up. The
/// order is fixed so a SIMD port reproduces it bit for bit.
#[inline(always)]
pub(crate) fn value_core<const D: usize, const T: usize>(
    frac: [f32; D],
    kernel: impl Fn(f32) -> (i32, [f32; T], [f32; T]),
    node_value: impl Fn([i32; D]) -> f32,
) -> (f32, [f32; D]) {
    let k: [(i32, [f32; T], [f32; T]); D] = std::array::from_fn(|a| kernel(frac[a]));
    let mut value = 0.0f32;
    let mut grad = [0.0f32; D];
    for j in 0..T.pow(D as u32) {
        let mut idx = [0usize; D];
        let mut r = j;
        for i in idx.iter_mut() {
            *i = r % T;
            r /= T;
        }
        let v = node_value(std::array::from_fn(|a| k[a].0 + idx[a] as i32));
        let mut w = k[0].1[idx[0]];
        for a in 1..D {
            w *= k[a].1[idx[a]];
        }
        value += w * v;
        for (g, gs) in grad.iter_mut().enumerate() {
            let mut wg = if g == 0 {
                k[0].2[idx[0]]
            } else {
                k[0].1[idx[0]]
            };
            for a in 1..D {
                wg *= if a == g {
                    k[a].2[idx[a]]
                } else {
                    k[a].1[idx[a]]
                };
            }
            *gs += wg * v;
        }
    }
    (value, grad)
}

/// [`value_core`] with the kernel `interp`, each in the `(first, w, dw)` form.
#[inline(always)]
pub(crate) fn value_interp<const D: usize>(
    interp: Interp,
    frac: [f32; D],
    node_value: impl Fn([i32; D]) -> f32,
) -> (f32, [f32; D]) {
    let two = |f: fn(f32) -> ([f32; 2], [f32; 2])| {
        move |t| {
            let (w, d) = f(t);
            (0, w, d)
        }
    };
    let four = |f: fn(f32) -> ([f32; 4], [f32; 4])| {
        move |t| {
            let (w, d) = f(t);
            (-1, w, d)
        }
    };
    match interp {
        Interp::Nearest => value_core::<D, 1>(frac, interp::nearest, node_value),
        Interp::Linear => value_core::<D, 2>(frac, two(interp::linear), node_value),
        Interp::Smoothstep => value_core::<D, 2>(frac, two(interp::smoothstep), node_value),
        Interp::Quintic => value_core::<D, 2>(frac, two(interp::quintic), node_value),
        Interp::CatmullRom => value_core::<D, 4>(frac, four(interp::catmull_rom), node_value),
        Interp::BSpline => value_core::<D, 4>(frac, four(interp::bspline), node_value),
    }
}
