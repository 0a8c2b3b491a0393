//! Unser's recursive prefilter: texels -> cubic B-spline coefficients.
//!
//! An interpolating cubic B-spline needs coefficients `c` with
//! `sum_j c[j] B3(i - j) = s[i]` at every texel `i`, where `B3` has the
//! values `(1/6, 2/3, 1/6)` at the integers. The inverse of that
//! convolution factors into a causal and an anticausal first-order
//! recursion with the pole `z = sqrt(3) - 2` and gain `6` (Unser, Aldroubi,
//! Eden 1991; Unser 1999 "Splines: a perfect fit", Box 2):
//!
//! ```text
//! c+[k] = 6 s[k] + z c+[k-1]             (k = 1 .. n-1)
//! c-[k] = z (c-[k+1] - c+[k])            (k = n-2 .. 0),   c = c-
//! ```
//!
//! The boundary conditions follow the wrap mode, so the spline interpolates
//! the same infinite signal the wrap mode defines:
//! - `repeat`: the signal is periodic; both recursions start from the exact
//!   periodic sums (geometric series over one period, divided by
//!   `1 - z^n`);
//! - `mirror`: the signal is half-sample symmetric with period `2n`; it is
//!   filtered as that periodic signal (exact);
//! - `clamp` / `border`: the signal is constant beyond the edge (edge texel
//!   or border colour). The line is padded with [`PAD`] copies of that
//!   constant on each side and filtered with mirror boundaries; the
//!   coefficients are kept for the padded range, and beyond it the
//!   coefficient of a constant signal is the constant itself, which the
//!   sampler reads by clamping (or the border colour). The error this
//!   truncation makes is below `|z|^PAD ~ 1.4e-7` of the edge step.
//!
//! Computed in `f64`, separably (rows, then columns), once per table.

use super::texture::Texture;
use super::wrap::{Wrap, WrapMode};
use glam::Vec4;

/// The pole of the cubic B-spline prefilter, `sqrt(3) - 2`.
pub const POLE: f64 = -0.267_949_192_431_122_7;

/// Texels of constant padding added on each side of a `clamp` or `border`
/// axis (`|POLE|^12 ~ 1.4e-7`).
pub const PAD: usize = 12;

/// Number of geometric-series terms used for the periodic initial values
/// (`|POLE|^64 < 1e-36`: exact in f64).
const TERMS: usize = 64;

/// B-spline coefficients of a table, possibly padded on `clamp` / `border`
/// axes (see the module docs), with the index mapping that reads them.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficients {
    /// The coefficient grid (`n + 2 * pad` per padded axis).
    pub grid: Texture,
    /// Padding on x and y (0 or [`PAD`]).
    pub pad: [usize; 2],
}

/// The padding an axis with this wrap mode gets.
#[must_use]
pub const fn pad_for(w: Wrap) -> usize {
    match w {
        Wrap::Clamp | Wrap::Border => PAD,
        Wrap::Repeat | Wrap::Mirror => 0,
    }
}

/// The stored index read by logical index `i` on an axis of `n` logical
/// samples stored with `pad` extra on each side, or `None` for the border
/// colour. With `pad = 0` this is [`Wrap::index`].
#[inline]
#[must_use]
pub fn padded_index(w: Wrap, i: i64, n: usize, pad: usize) -> Option<usize> {
    match w {
        Wrap::Clamp | Wrap::Border => w.index(i.saturating_add(pad as i64), n + 2 * pad),
        Wrap::Repeat | Wrap::Mirror => w.index(i, n),
    }
}

/// Prefilters `tex` into B-spline coefficients for sampling with `wrap`.
#[must_use]
pub fn prefilter(tex: &Texture, wrap: WrapMode) -> Coefficients {
    let (w, h, ch) = (tex.width(), tex.height(), tex.channels());
    let (px, py) = (pad_for(wrap.u), pad_for(wrap.v));
    let (mw, mh) = (w + 2 * px, h + 2 * py);
    let border = wrap.border.to_array();
    let mut out = vec![0.0f64; mw * mh * ch];
    let mut line = Vec::with_capacity(2 * (mw.max(mh)));

    // Rows: fill the padded row, filter, store at row y + py.
    for y in 0..h {
        for c in 0..ch {
            line.clear();
            let src = |x: usize| tex.sample((y * w + x) * ch + c) as f64;
            let edge = |x: usize| match wrap.u {
                Wrap::Border => border[c] as f64,
                _ => src(x),
            };
            line.extend((0..px).map(|_| edge(0)));
            line.extend((0..w).map(src));
            line.extend((0..px).map(|_| edge(w - 1)));
            filter_line(&mut line, wrap.u);
            for (x, v) in line[..mw].iter().enumerate() {
                out[((y + py) * mw + x) * ch + c] = *v;
            }
        }
    }
    // Columns: padded rows get the constant the v wrap mode extends with.
    for x in 0..mw {
        for c in 0..ch {
            line.clear();
            let src = |y: usize| out[((y + py) * mw + x) * ch + c];
            let edge = |y: usize| match wrap.v {
                Wrap::Border => border[c] as f64,
                _ => src(y),
            };
            let (top, bottom) = (edge(0), edge(h - 1));
            line.extend((0..py).map(|_| top));
            line.extend((0..h).map(src));
            line.extend((0..py).map(|_| bottom));
            filter_line(&mut line, wrap.v);
            for (y, v) in line[..mh].iter().enumerate() {
                out[(y * mw + x) * ch + c] = *v;
            }
        }
    }
    let grid = Texture::new(mw, mh, ch, out.into_iter().map(|v| v as f32).collect())
        .expect("padded coefficient grid has a valid size");
    Coefficients {
        grid,
        pad: [px, py],
    }
}

/// Filters one (already padded) line in place with the boundary of `w`.
fn filter_line(line: &mut Vec<f64>, w: Wrap) {
    match w {
        Wrap::Repeat => periodic(line),
        Wrap::Mirror | Wrap::Clamp | Wrap::Border => {
            // Half-sample symmetric extension = periodic signal of period 2n.
            let n = line.len();
            line.extend_from_within(..n);
            line[n..].reverse();
            periodic(line);
            line.truncate(n);
        }
    }
}

/// The exact periodic cubic B-spline prefilter of one period.
fn periodic(c: &mut [f64]) {
    let n = c.len();
    let z = POLE;
    let zn = z.powi(n.min(4096) as i32);
    let terms = n.min(TERMS);
    for v in c.iter_mut() {
        *v *= 6.0;
    }
    // Causal initial value: sum_k z^k c[-k mod n] over all periods.
    let mut s = 0.0;
    let mut zk = 1.0;
    for k in 0..terms {
        s += zk * c[(n - k) % n];
        zk *= z;
    }
    c[0] = s / (1.0 - zn);
    for k in 1..n {
        c[k] += z * c[k - 1];
    }
    // Anticausal initial value: -z/(1-z^n) sum_j z^j c+[(n-1+j) mod n].
    let mut s = 0.0;
    let mut zj = 1.0;
    for j in 0..terms {
        s += zj * c[(n - 1 + j) % n];
        zj *= z;
    }
    c[n - 1] = -z * s / (1.0 - zn);
    for k in (0..n - 1).rev() {
        c[k] = z * (c[k + 1] - c[k]);
    }
}

/// Reads coefficient `(ix, iy)` (logical indices, before padding) as the
/// sampler does: wrapped per axis, border colour outside a `border` axis.
#[inline]
#[must_use]
pub fn coefficient(coef: &Coefficients, wrap: &WrapMode, n: [usize; 2], ix: i64, iy: i64) -> Vec4 {
    match (
        padded_index(wrap.u, ix, n[0], coef.pad[0]),
        padded_index(wrap.v, iy, n[1], coef.pad[1]),
    ) {
        (Some(x), Some(y)) => coef.grid.texel(x, y),
        _ => wrap.border,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// sum_j c[j] B3(i - j) at integer i, using the same index mapping.
    fn reconstruct(coef: &Coefficients, wrap: &WrapMode, n: [usize; 2], i: i64, j: i64) -> f32 {
        let b = [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0];
        let mut s = 0.0;
        for (dy, by) in b.iter().enumerate() {
            for (dx, bx) in b.iter().enumerate() {
                s += bx * by * coefficient(coef, wrap, n, i + dx as i64 - 1, j + dy as i64 - 1).x;
            }
        }
        s
    }

    #[test]
    fn coefficients_reproduce_texels_for_every_wrap() {
        let t = Texture::from_fn(7, 5, 1, |x, y| {
            Vec4::splat(((x * 13 + y * 7) % 11) as f32 / 10.0)
        })
        .unwrap();
        for wrap in Wrap::ALL {
            let mode = WrapMode::uniform(wrap).with_border(Vec4::splat(0.3));
            let c = prefilter(&t, mode);
            for j in -3..8i64 {
                for i in -3..10i64 {
                    let expect = match (wrap.index(i, 7), wrap.index(j, 5)) {
                        (Some(x), Some(y)) => t.texel(x, y).x,
                        _ => 0.3,
                    };
                    let got = reconstruct(&c, &mode, [7, 5], i, j);
                    assert!(
                        (got - expect).abs() < 2e-6,
                        "{wrap} ({i},{j}) {got} vs {expect}"
                    );
                }
            }
        }
    }

    #[test]
    fn constant_and_tiny_tables() {
        for n in 1..4 {
            let t = Texture::from_fn(n, 1, 1, |_, _| Vec4::splat(0.75)).unwrap();
            for wrap in Wrap::ALL {
                let c = prefilter(&t, WrapMode::uniform(wrap).with_border(Vec4::splat(0.75)));
                for v in c.grid.data().unwrap() {
                    assert!((v - 0.75).abs() < 1e-6, "{wrap} n={n} {v}");
                }
            }
        }
    }
}
