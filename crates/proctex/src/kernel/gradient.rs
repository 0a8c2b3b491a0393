//! The gradient-noise kernels: the corner sum shared by the lecture's Perlin
//! noise and improved Perlin noise, their per-axis weights and their node
//! data (random unit gradients with node values; fixed gradient sets).
//!
//! Every function here is the scalar reference a SIMD port reproduces bit
//! for bit, so operation order is fixed and documented.

use crate::hash::CellRng;

/// Rejection draws before giving up on a gradient (probability of reaching it
/// is below 1e-40; then the gradient is the x axis).
pub(crate) const MAX_TRIES: usize = 64;

/// The maximum over the cell of `sum_n W_n(q) |q - n|` for the lecture's
/// weights: `sqrt(D) / 2` (see `noise::perlin`'s range docs).
pub(crate) fn lecture_term_bound(d: usize) -> f32 {
    (d as f32).sqrt() * 0.5
}

/// The lecture's weight `w(t) = 2|t|^3 - 3t^2 + 1` and its derivative
/// `6 t (|t| - 1)`, for `|t| <= 1`.
#[inline(always)]
pub(crate) fn lecture_weight(t: f32) -> (f32, f32) {
    let a = t.abs();
    (a * a * (2.0 * a - 3.0) + 1.0, 6.0 * t * (a - 1.0))
}

/// Weights of the two nodes (offsets 0 and 1) on one axis at fraction `f`.
#[inline(always)]
pub(crate) fn lecture_weights(f: f32) -> ([f32; 2], [f32; 2]) {
    let (w0, d0) = lecture_weight(f);
    let (w1, d1) = lecture_weight(f - 1.0);
    ([w0, w1], [d0, d1])
}

/// A node's unit gradient (by rejection in the unit ball) and value
/// (`amplitude * uniform[-1, 1]`), drawn from the stream seeded by `h`.
#[inline(always)]
pub(crate) fn lecture_node<const D: usize>(h: u32, amplitude: f32) -> ([f32; D], f32) {
    let mut rng = CellRng::new(h);
    let mut g = [0.0f32; D];
    let mut found = false;
    for _ in 0..MAX_TRIES {
        for x in g.iter_mut() {
            *x = rng.next_signed();
        }
        let mut r2 = g[0] * g[0];
        for x in &g[1..] {
            r2 += x * x;
        }
        // Rejecting a tiny ball around 0 too keeps the directions uniform
        // and the normalisation accurate.
        if r2 <= 1.0 && r2 > 1e-6 {
            let inv = 1.0 / r2.sqrt();
            for x in g.iter_mut() {
                *x *= inv;
            }
            found = true;
            break;
        }
    }
    if !found {
        g = [0.0; D];
        g[0] = 1.0;
    }
    (g, rng.next_signed() * amplitude)
}

#[inline(always)]
fn sign(bit: u32) -> f32 {
    if bit == 0 {
        1.0
    } else {
        -1.0
    }
}

/// The 2D gradient of a node hash: index `i = h >> 29`; bit 2 picks axis
/// (`(s, 0)` / `(0, s)` by bit 1) or diagonal (`(s0, s1) / sqrt 2`), bits 0
/// and 1 the signs.
#[inline(always)]
pub(crate) fn improved_gradient2(h: u32) -> [f32; 2] {
    let i = h >> 29;
    let (s0, s1) = (sign(i & 1), sign(i & 2));
    if i & 4 == 0 {
        if i & 2 == 0 {
            [s0, 0.0]
        } else {
            [0.0, s0]
        }
    } else {
        let r = std::f32::consts::FRAC_1_SQRT_2;
        [s0 * r, s1 * r]
    }
}

/// The 3D gradient of a node hash: index `i = ((h >> 8) * 12) >> 24` in
/// `0..12`; `i < 4`: `(s0, s1, 0)`, `i < 8`: `(s0, 0, s1)`, else
/// `(0, s0, s1)`, with signs from bits 0 and 1 of `i`.
#[inline(always)]
pub(crate) fn improved_gradient3(h: u32) -> [f32; 3] {
    let i = ((h >> 8) * 12) >> 24;
    let (s0, s1) = (sign(i & 1), sign(i & 2));
    if i < 4 {
        [s0, s1, 0.0]
    } else if i < 8 {
        [s0, 0.0, s1]
    } else {
        [0.0, s0, s1]
    }
}

/// The 4D gradient of a node hash (Perlin's 4D set, as in his 2002
/// reference and Gustavson's 4D noise): the 32 vectors with one zero
/// component and `±1` in the other three (length `sqrt 3`). Index `i = h >>
/// 27` in `0..32`: the zero axis is `i >> 3`, the signs of the other three
/// axes (in axis order) are bits 0, 1 and 2 of `i`.
#[inline(always)]
pub(crate) fn improved_gradient4(h: u32) -> [f32; 4] {
    let i = h >> 27;
    let zero = (i >> 3) as usize;
    let mut g = [0.0f32; 4];
    let mut bit = 0;
    for (a, x) in g.iter_mut().enumerate() {
        if a != zero {
            *x = sign(i & (1 << bit));
            bit += 1;
        }
    }
    g
}

/// The improved-Perlin gradient of a node hash in `D = 2, 3, 4` dimensions.
#[inline(always)]
pub(crate) fn improved_gradient<const D: usize>(h: u32) -> [f32; D] {
    let mut g = [0.0; D];
    match D {
        2 => g.copy_from_slice(&improved_gradient2(h)),
        3 => g.copy_from_slice(&improved_gradient3(h)),
        _ => g.copy_from_slice(&improved_gradient4(h)[..D]),
    }
    g
}

/// The gradient-noise sum on one cell: value and lattice-unit gradient of
/// `sum_c W_c (d_c + g_c . (frac - c))` over the `2^D` corners `c`, where
/// `weights(f)` gives the two per-axis weights (for offsets 0 and 1) with
/// their derivatives and `corner(c)` the corner's gradient and value.
/// Corners are visited with axis 0 fastest; all sums and products run in
/// axis order (fixed, for bit-identical SIMD ports).
#[inline(always)]
pub(crate) fn gradient_core<const D: usize>(
    frac: [f32; D],
    weights: impl Fn(f32) -> ([f32; 2], [f32; 2]),
    corner: impl Fn([i32; D]) -> ([f32; D], f32),
) -> (f32, [f32; D]) {
    let k: [([f32; 2], [f32; 2]); D] = std::array::from_fn(|a| weights(frac[a]));
    let mut value = 0.0f32;
    let mut grad = [0.0f32; D];
    for c in 0..(1usize << D) {
        let o: [usize; D] = std::array::from_fn(|a| (c >> a) & 1);
        let (g, d) = corner(std::array::from_fn(|a| o[a] as i32));
        let mut kn = d;
        for a in 0..D {
            kn += g[a] * (frac[a] - o[a] as f32);
        }
        let mut w = k[0].0[o[0]];
        for a in 1..D {
            w *= k[a].0[o[a]];
        }
        value += w * kn;
        for (j, gj) in grad.iter_mut().enumerate() {
            let mut wj = if j == 0 { k[0].1[o[0]] } else { k[0].0[o[0]] };
            for a in 1..D {
                wj *= if a == j { k[a].1[o[a]] } else { k[a].0[o[a]] };
            }
            *gj += wj * kn + w * g[j];
        }
    }
    (value, grad)
}
