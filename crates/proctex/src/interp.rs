//! 1D separable interpolation kernels with their derivatives (lecture 5 and
//! 8.3).
//!
//! A *kernel* reconstructs a function from samples `v[n]` at integer nodes:
//! for a point `x = n0 + t` (`n0 = floor(x)`, `t` in `[0, 1)`)
//!
//! ```text
//! f(x)  = sum_i  w[i](t) * v[n0 + first + i]     (i < taps)
//! f'(x) = sum_i dw[i](t) * v[n0 + first + i]
//! ```
//!
//! In more dimensions the kernels are applied separably (one axis at a time;
//! the weight of a node is the product of its per-axis weights), which is how
//! lattice value noise ([`crate::noise::value`]) combines 4 to 16 nodes in 2D
//! and 8 to 64 in 3D, and how table textures interpolate texels.
//!
//! | kernel | taps | nodes (`first..`) | continuity | interpolates | `sum |w|` max |
//! |---|---|---|---|---|---|
//! | [`Interp::Nearest`] | 1 | `0` or `1` (rounding) | discontinuous | yes | 1 |
//! | [`Interp::Linear`] | 2 | `0..=1` | C0 | yes | 1 |
//! | [`Interp::Smoothstep`] | 2 | `0..=1` | C1 | yes | 1 |
//! | [`Interp::Quintic`] | 2 | `0..=1` | C2 | yes | 1 |
//! | [`Interp::CatmullRom`] | 4 | `-1..=2` | C1 | yes | 1.25 |
//! | [`Interp::BSpline`] | 4 | `-1..=2` | C2 | no (approximates) | 1 |
//!
//! Smoothstep and quintic are the "Hermite with zero slopes" blends `3t^2 -
//! 2t^3` and `6t^5 - 15t^4 + 10t^3` used by Perlin noise; they interpolate but
//! flatten the function at every node (zero derivative there). Catmull-Rom
//! interpolates with slopes `(v[n+1] - v[n-1]) / 2` and overshoots: its
//! weights are partly negative, `sum |w| = 1 + t(1 - t) <= 1.25`. The cubic
//! B-spline has non-negative weights (a convex combination), is C2, and
//! reproduces linear functions, but smooths the samples instead of passing
//! through them (see lecture 5: prefiltering would make it interpolate).
//!
//! The kernels are straight-line polynomial arithmetic in a fixed order (no
//! fused multiply-add), so a SIMD port evaluates them bit-identically.

/// A separable 1D interpolation kernel. See the [module docs](self) for the
/// table of taps, continuity and bounds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interp {
    /// Nearest node (rounding, ties `t = 0.5` go to the upper node). 1 tap,
    /// piecewise constant, zero derivative.
    Nearest,
    /// Linear interpolation (`1 - t`, `t`). 2 taps, C0.
    Linear,
    /// Cubic Hermite blend `s = 3t^2 - 2t^3` (smoothstep). 2 taps, C1.
    Smoothstep,
    /// Quintic blend `s = 6t^5 - 15t^4 + 10t^3` (Perlin 2002). 2 taps, C2.
    #[default]
    Quintic,
    /// Catmull-Rom cubic spline. 4 taps, C1, interpolating, overshoots up to
    /// a factor 1.25 per axis.
    CatmullRom,
    /// Uniform cubic B-spline. 4 taps, C2, approximating, convex weights.
    BSpline,
}

/// The weights of one kernel at one fraction `t`.
///
/// Entry `i < taps` belongs to node `floor(x) + first + i`; entries past
/// `taps` are zero. `dw` holds the derivatives `d w[i] / dt` (per unit of `x`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Taps {
    /// Offset of the first node relative to the cell `floor(x)`: `-1` for the
    /// 4-tap kernels, `0` for the 2-tap ones, `0` or `1` for [`Interp::Nearest`].
    pub first: i32,
    /// Value weights.
    pub w: [f32; 4],
    /// Derivative weights.
    pub dw: [f32; 4],
}

/// Rounds to the nearest node: 1 tap at offset 0 (`t < 0.5`) or 1.
#[inline(always)]
#[must_use]
pub fn nearest(t: f32) -> (i32, [f32; 1], [f32; 1]) {
    (i32::from(t >= 0.5), [1.0], [0.0])
}

/// Linear weights `(1 - t, t)` and derivatives `(-1, 1)`.
#[inline(always)]
#[must_use]
pub fn linear(t: f32) -> ([f32; 2], [f32; 2]) {
    ([1.0 - t, t], [-1.0, 1.0])
}

/// Smoothstep weights `(1 - s, s)`, `s = t^2 (3 - 2t)`, `ds = 6t(1 - t)`.
#[inline(always)]
#[must_use]
pub fn smoothstep(t: f32) -> ([f32; 2], [f32; 2]) {
    let s = t * t * (3.0 - 2.0 * t);
    let ds = 6.0 * t * (1.0 - t);
    ([1.0 - s, s], [-ds, ds])
}

/// Quintic weights `(1 - s, s)`, `s = t^3 (t (6t - 15) + 10)`,
/// `ds = 30 t^2 (t - 1)^2`.
#[inline(always)]
#[must_use]
pub fn quintic(t: f32) -> ([f32; 2], [f32; 2]) {
    let t2 = t * t;
    let s = t2 * t * (t * (t * 6.0 - 15.0) + 10.0);
    let u = t - 1.0;
    let ds = 30.0 * t2 * (u * u);
    ([1.0 - s, s], [-ds, ds])
}

/// Catmull-Rom weights for nodes `-1..=2` and their derivatives.
#[inline(always)]
#[must_use]
pub fn catmull_rom(t: f32) -> ([f32; 4], [f32; 4]) {
    let t2 = t * t;
    let t3 = t2 * t;
    let w = [
        0.5 * (2.0 * t2 - t3 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (4.0 * t2 + t - 3.0 * t3),
        0.5 * (t3 - t2),
    ];
    let dw = [
        0.5 * (4.0 * t - 3.0 * t2 - 1.0),
        0.5 * (9.0 * t2 - 10.0 * t),
        0.5 * (8.0 * t + 1.0 - 9.0 * t2),
        0.5 * (3.0 * t2 - 2.0 * t),
    ];
    (w, dw)
}

/// Uniform cubic B-spline weights for nodes `-1..=2` and their derivatives.
#[inline(always)]
#[must_use]
pub fn bspline(t: f32) -> ([f32; 4], [f32; 4]) {
    const SIXTH: f32 = 1.0 / 6.0;
    let u = 1.0 - t;
    let t2 = t * t;
    let t3 = t2 * t;
    let w = [
        SIXTH * (u * u * u),
        SIXTH * (3.0 * t3 - 6.0 * t2 + 4.0),
        SIXTH * (3.0 * (t + t2 - t3) + 1.0),
        SIXTH * t3,
    ];
    let dw = [
        -0.5 * (u * u),
        0.5 * (3.0 * t2 - 4.0 * t),
        0.5 * (1.0 + 2.0 * t - 3.0 * t2),
        0.5 * t2,
    ];
    (w, dw)
}

#[inline(always)]
fn pad<const N: usize>(first: i32, w: [f32; N], dw: [f32; N]) -> Taps {
    let mut t = Taps {
        first,
        ..Taps::default()
    };
    t.w[..N].copy_from_slice(&w);
    t.dw[..N].copy_from_slice(&dw);
    t
}

impl Interp {
    /// Every kernel, in declaration order (handy for tests and CLIs).
    pub const ALL: [Interp; 6] = [
        Interp::Nearest,
        Interp::Linear,
        Interp::Smoothstep,
        Interp::Quintic,
        Interp::CatmullRom,
        Interp::BSpline,
    ];

    /// Number of nodes per axis that contribute to a sample: 1, 2, 2, 2, 4, 4.
    #[must_use]
    pub const fn taps(self) -> usize {
        match self {
            Interp::Nearest => 1,
            Interp::Linear | Interp::Smoothstep | Interp::Quintic => 2,
            Interp::CatmullRom | Interp::BSpline => 4,
        }
    }

    /// The weights and derivative weights at fraction `t` (nominally in
    /// `[0, 1)`; other values evaluate the same polynomials, i.e. extrapolate).
    /// See [`Taps`] for the node convention.
    #[must_use]
    pub fn weights(self, t: f32) -> Taps {
        match self {
            Interp::Nearest => {
                let (first, w, dw) = nearest(t);
                pad(first, w, dw)
            }
            Interp::Linear => {
                let (w, dw) = linear(t);
                pad(0, w, dw)
            }
            Interp::Smoothstep => {
                let (w, dw) = smoothstep(t);
                pad(0, w, dw)
            }
            Interp::Quintic => {
                let (w, dw) = quintic(t);
                pad(0, w, dw)
            }
            Interp::CatmullRom => {
                let (w, dw) = catmull_rom(t);
                pad(-1, w, dw)
            }
            Interp::BSpline => {
                let (w, dw) = bspline(t);
                pad(-1, w, dw)
            }
        }
    }

    /// True when the reconstruction passes through the node values
    /// (`f(n) = v[n]`); false only for the B-spline.
    #[must_use]
    pub const fn is_interpolating(self) -> bool {
        !matches!(self, Interp::BSpline)
    }

    /// The continuity class: `None` for the discontinuous nearest kernel,
    /// `Some(k)` for C^k.
    #[must_use]
    pub const fn continuity(self) -> Option<u32> {
        match self {
            Interp::Nearest => None,
            Interp::Linear => Some(0),
            Interp::Smoothstep | Interp::CatmullRom => Some(1),
            Interp::Quintic | Interp::BSpline => Some(2),
        }
    }

    /// The supremum over `t` of `sum |w[i](t)|`: the factor by which a
    /// reconstruction can exceed the largest `|v|`, per axis. 1 for the convex
    /// kernels, 1.25 for Catmull-Rom (at `t = 0.5`). Tight: reached when the
    /// node values are `sign(w[i])`.
    #[must_use]
    pub const fn overshoot(self) -> f32 {
        match self {
            Interp::CatmullRom => 1.25,
            _ => 1.0,
        }
    }

    /// The kernel's lower-case name (`"nearest"`, `"linear"`, `"smoothstep"`,
    /// `"quintic"`, `"catmull-rom"`, `"bspline"`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Interp::Nearest => "nearest",
            Interp::Linear => "linear",
            Interp::Smoothstep => "smoothstep",
            Interp::Quintic => "quintic",
            Interp::CatmullRom => "catmull-rom",
            Interp::BSpline => "bspline",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed, non-degenerate node values (second differences never zero).
    const NODES: [f64; 12] = [
        0.3, -0.8, 0.9, -0.2, 0.5, 0.1, -0.7, 0.6, -0.4, 0.95, -0.15, 0.2,
    ];

    /// 1D reconstruction of `NODES` in cell `n0` (2..8) at fraction `t`
    /// (f64 accumulation of f32 weights), with its derivative.
    fn recon_at(k: Interp, n0: i32, t: f32) -> (f64, f64) {
        let taps = k.weights(t);
        let (mut v, mut d) = (0.0, 0.0);
        for i in 0..k.taps() {
            let n = (n0 + taps.first + i as i32) as usize;
            v += taps.w[i] as f64 * NODES[n];
            d += taps.dw[i] as f64 * NODES[n];
        }
        (v, d)
    }

    fn ts() -> impl Iterator<Item = f32> {
        (0..100).map(|i| i as f32 / 100.0)
    }

    #[test]
    fn taps_and_padding() {
        for k in Interp::ALL {
            for t in ts() {
                let w = k.weights(t);
                for i in k.taps()..4 {
                    assert_eq!((w.w[i], w.dw[i]), (0.0, 0.0), "{k:?}");
                }
            }
        }
        assert_eq!(
            Interp::ALL.map(Interp::taps),
            [1, 2, 2, 2, 4, 4],
            "lecture node counts"
        );
    }

    #[test]
    fn partition_of_unity() {
        for k in Interp::ALL {
            for t in ts() {
                let w = k.weights(t);
                let s: f32 = w.w.iter().sum();
                let ds: f32 = w.dw.iter().sum();
                assert!((s - 1.0).abs() < 1e-6, "{k:?} t={t} sum={s}");
                assert!(ds.abs() < 1e-5, "{k:?} t={t} dsum={ds}");
            }
        }
    }

    #[test]
    fn interpolating_kernels_hit_node_values_exactly() {
        for k in Interp::ALL {
            for n0 in 2..8 {
                let (v, _) = recon_at(k, n0, 0.0);
                if k.is_interpolating() {
                    assert_eq!(v, NODES[n0 as usize], "{k:?}");
                } else {
                    // B-spline at a node: (v[-1] + 4 v[0] + v[1]) / 6.
                    let n = n0 as usize;
                    let want = (NODES[n - 1] + 4.0 * NODES[n] + NODES[n + 1]) / 6.0;
                    assert!((v - want).abs() < 1e-6, "{k:?} {v} {want}");
                    assert!((v - NODES[n]).abs() > 0.01, "B-spline must not interpolate");
                }
            }
        }
    }

    #[test]
    fn derivative_weights_match_finite_differences() {
        let h = 1e-3f64;
        for k in Interp::ALL {
            for t in (1..99).map(|i| i as f64 / 100.0) {
                let wp = k.weights((t + h) as f32);
                let wm = k.weights((t - h) as f32);
                let w = k.weights(t as f32);
                if wp.first != wm.first {
                    continue; // nearest switching node
                }
                for i in 0..4 {
                    let fd = (wp.w[i] as f64 - wm.w[i] as f64) / (2.0 * h);
                    assert!(
                        (fd - w.dw[i] as f64).abs() < 2e-3,
                        "{k:?} t={t} i={i} fd={fd} dw={}",
                        w.dw[i]
                    );
                }
            }
        }
    }

    /// The reconstruction just left (`side = -1`) or right (`+1`) of the
    /// kernel's breakpoint near node 5, at distance `off`. The polynomial
    /// pieces are evaluated in their own cell (t up to 1.0 on the left), so
    /// `off = 0` gives the one-sided limits exactly.
    fn side(k: Interp, side: i32, off: f32) -> (f64, f64) {
        match (k, side) {
            (Interp::Nearest, -1) => recon_at(k, 5, (0.5 - off).min(0.499_999_97)),
            (Interp::Nearest, _) => recon_at(k, 5, 0.5 + off),
            (_, -1) => recon_at(k, 4, 1.0 - off),
            _ => recon_at(k, 5, off),
        }
    }

    /// Jumps of the value, first and second derivative of the reconstruction
    /// across its breakpoint (node 5; 5.5 for nearest). Second derivatives are
    /// second-order one-sided differences of the analytic first derivative.
    fn jumps(k: Interp) -> [f64; 3] {
        let h = 1e-3f32;
        let (vl, dl) = side(k, -1, 0.0);
        let (vr, dr) = side(k, 1, 0.0);
        let d2 = |s: i32, d0: f64| {
            let d1 = side(k, s, h).1;
            let d2 = side(k, s, 2.0 * h).1;
            f64::from(s) * (-3.0 * d0 + 4.0 * d1 - d2) / (2.0 * f64::from(h))
        };
        [
            (vr - vl).abs(),
            (dr - dl).abs(),
            (d2(1, dr) - d2(-1, dl)).abs(),
        ]
    }

    #[test]
    fn continuity_is_as_claimed() {
        for k in Interp::ALL {
            let j = jumps(k);
            let c = k.continuity();
            for (order, jump) in j.iter().enumerate() {
                let claimed = c.is_some_and(|c| order as u32 <= c);
                if claimed {
                    assert!(*jump < 0.05, "{k:?} C{order} jump {jump}");
                } else if order == 0 || c.is_some_and(|c| order as u32 == c + 1) {
                    // The first order beyond the claim really does jump.
                    assert!(*jump > 0.2, "{k:?} order {order} should jump: {jump}");
                }
            }
        }
    }

    #[test]
    fn linear_functions_are_reproduced() {
        for k in [Interp::Linear, Interp::CatmullRom, Interp::BSpline] {
            for t in ts() {
                let w = k.weights(t);
                let (mut v, mut d) = (0.0f64, 0.0f64);
                for i in 0..k.taps() {
                    let x = (w.first + i as i32) as f64;
                    v += w.w[i] as f64 * (0.25 + 0.75 * x);
                    d += w.dw[i] as f64 * (0.25 + 0.75 * x);
                }
                assert!((v - (0.25 + 0.75 * t as f64)).abs() < 1e-6, "{k:?} t={t}");
                assert!((d - 0.75).abs() < 1e-5, "{k:?} t={t}");
            }
        }
    }

    #[test]
    fn overshoot_is_the_tight_sup_of_abs_weights() {
        for k in Interp::ALL {
            let mut max = 0.0f32;
            for t in ts() {
                let w = k.weights(t);
                max = max.max(w.w.iter().map(|x| x.abs()).sum());
                assert!(w.w.iter().all(|&x| x >= 0.0) || k == Interp::CatmullRom);
            }
            assert!(max <= k.overshoot() + 1e-6, "{k:?} {max}");
            assert!(max >= k.overshoot() - 1e-6, "{k:?} {max}");
        }
        // Catmull-Rom at the midpoint: (-1, 9, 9, -1) / 16.
        let w = Interp::CatmullRom.weights(0.5).w;
        assert_eq!(w, [-0.0625, 0.5625, 0.5625, -0.0625]);
    }

    #[test]
    fn nearest_rounds() {
        assert_eq!(Interp::Nearest.weights(0.49).first, 0);
        assert_eq!(Interp::Nearest.weights(0.5).first, 1);
        assert_eq!(recon_at(Interp::Nearest, 4, 0.7).0, NODES[5]);
    }
}
