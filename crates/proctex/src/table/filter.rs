//! The interpolation filters of a table texture (lecture 5) and their 1D
//! tap weights.
//!
//! | name | kernel | taps | interpolates | continuity |
//! |---|---|---|---|---|
//! | `nearest` | box (the lecture's "no interpolation") | 1 | yes | none |
//! | `bilinear` | tent | 2 | yes | C0 |
//! | `bicubic` | Keys cubic convolution, `a = -0.5` (Catmull-Rom) | 4 | yes | C1 |
//! | `bspline` | cubic B-spline on prefiltered coefficients | 4 | yes | C2 |
//! | `bspline-approx` | cubic B-spline on the raw texels | 4 | no (smooths) | C2 |
//!
//! # Why `bspline` and `bspline-approx` differ
//! The cubic B-spline kernel is `2/3` at its centre and `1/6` at the
//! neighbours, so applied to the raw texels it blends each texel with its
//! neighbours: the curve passes *near* the samples, not through them (a
//! smoothing filter; Blender's and Dr.Jit's "cubic"). To interpolate, the
//! table is first turned into B-spline coefficients `c` with
//! `sum_j c[j] B(i - j) = texel[i]` at every centre, by Unser's recursive
//! filter ([`super::prefilter`]); then the same kernel through `c` passes
//! exactly through the texels and stays C2.
//!
//! # Tap convention
//! Filters act in texel coordinates (see [`super::texture`]): texel `i` has
//! its centre at `i + 0.5`. For the 2- and 4-tap kernels the coordinate
//! `x` is shifted to `t = x - 0.5`, split into `i0 = floor(t)` and
//! `f = t - i0` in `[0, 1)`; the taps are the texels `i0 + k` for `k` in
//! `0..2` (tent) or `-1..3` (cubics). `nearest` reads texel `floor(x)`.
//! Weights always sum to 1. The 1D kernels are those of [`crate::interp`]
//! (`linear`, `catmull_rom` = Keys with `a = -0.5`, `bspline`), shared with
//! lattice noise; this file adds the texel-centre shift and the tap range.

use super::error::TableError;
use crate::interp;
use std::fmt;
use std::str::FromStr;

/// An interpolation filter for table lookups.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    /// The texel containing the point; piecewise constant.
    Nearest,
    /// Bilinear (tensor tent); C0, reproduces linear functions.
    #[default]
    Bilinear,
    /// Keys cubic convolution with `a = -0.5` (Catmull-Rom); interpolating,
    /// C1, reproduces quadratics.
    Bicubic,
    /// Interpolating cubic B-spline (prefiltered coefficients); C2,
    /// reproduces cubics away from the border.
    BSpline,
    /// Cubic B-spline kernel on the raw texels: smoothing, not
    /// interpolating; C2.
    BSplineApprox,
}

/// The names [`Filter::from_str`] accepts.
pub const FILTER_NAMES: &str = "nearest, bilinear, bicubic, bspline, bspline-approx";

impl Filter {
    /// Every filter, in the order of [`FILTER_NAMES`].
    pub const ALL: [Filter; 5] = [
        Filter::Nearest,
        Filter::Bilinear,
        Filter::Bicubic,
        Filter::BSpline,
        Filter::BSplineApprox,
    ];

    /// The CLI name (`nearest`, `bilinear`, `bicubic`, `bspline`,
    /// `bspline-approx`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Filter::Nearest => "nearest",
            Filter::Bilinear => "bilinear",
            Filter::Bicubic => "bicubic",
            Filter::BSpline => "bspline",
            Filter::BSplineApprox => "bspline-approx",
        }
    }

    /// True for filters whose result equals the texel value at every texel
    /// centre (all but [`Filter::BSplineApprox`]).
    #[must_use]
    pub const fn interpolates(self) -> bool {
        !matches!(self, Filter::BSplineApprox)
    }

    /// True when the table must be prefiltered into B-spline coefficients.
    #[must_use]
    pub const fn needs_prefilter(self) -> bool {
        matches!(self, Filter::BSpline)
    }

    /// The 1D taps for texel coordinate `x`: the first texel index, the
    /// number of taps (1, 2 or 4), and the weights and their derivatives
    /// with respect to `x` (only the first `taps` entries are used).
    ///
    /// `x` must be finite (the sampler maps non-finite coordinates to 0
    /// first).
    #[inline(always)]
    #[must_use]
    pub fn taps(self, x: f64) -> Taps {
        match self {
            Filter::Nearest => Taps {
                first: floor(x) as i64,
                count: 1,
                w: [1.0, 0.0, 0.0, 0.0],
                dw: [0.0; 4],
            },
            Filter::Bilinear => {
                let (i0, f) = split(x - 0.5);
                let (w, dw) = interp::linear(f);
                Taps {
                    first: i0,
                    count: 2,
                    w: [w[0], w[1], 0.0, 0.0],
                    dw: [dw[0], dw[1], 0.0, 0.0],
                }
            }
            Filter::Bicubic => {
                let (i0, f) = split(x - 0.5);
                let (w, dw) = interp::catmull_rom(f);
                Taps {
                    first: i0 - 1,
                    count: 4,
                    w,
                    dw,
                }
            }
            Filter::BSpline | Filter::BSplineApprox => {
                let (i0, f) = split(x - 0.5);
                let (w, dw) = interp::bspline(f);
                Taps {
                    first: i0 - 1,
                    count: 4,
                    w,
                    dw,
                }
            }
        }
    }
}

/// The 1D taps of a filter at one coordinate: texels `first ..
/// first + count` with weights `w` and derivatives `dw` (d/dx).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Taps {
    /// Index of the first texel (before wrapping).
    pub first: i64,
    /// Number of taps (1, 2 or 4).
    pub count: usize,
    /// Weights; the first `count` sum to 1.
    pub w: [f32; 4],
    /// Derivatives of the weights with respect to the texel coordinate; the
    /// first `count` sum to 0.
    pub dw: [f32; 4],
}

/// `floor(t)` for finite `|t| <= 2^52` without a libm call (baseline
/// x86-64 has no rounding instruction): truncate, then step down when the
/// truncation rounded up. Equal to `t.floor()` there, bit for bit.
#[inline(always)]
fn floor(t: f64) -> f64 {
    let i = t as i64 as f64;
    let f = if i > t { i - 1.0 } else { i };
    // The sign of zero: floor(-0.0) is -0.0.
    f.copysign(t)
}

#[inline(always)]
fn split(t: f64) -> (i64, f32) {
    let i = floor(t);
    // `+ 0.0` turns the -0.0 of `-0.0 - 0.0` into the +0.0 that
    // `t - t.floor()` gives.
    let f = (t - i + 0.0) as f32;
    // t - floor(t) can round to 1.0 in f32 just below an integer.
    if f >= 1.0 {
        (i as i64 + 1, 0.0)
    } else {
        (i as i64, f)
    }
}

impl fmt::Display for Filter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Filter {
    type Err = TableError;

    /// Parses a name of [`FILTER_NAMES`] (case-insensitive).
    fn from_str(s: &str) -> Result<Self, TableError> {
        Filter::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| TableError::UnknownName {
                what: "filter",
                name: s.to_owned(),
                allowed: FILTER_NAMES,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one_and_derivatives_to_zero() {
        for filter in Filter::ALL {
            for k in 0..=200 {
                let x = -3.0 + k as f64 * 0.0371;
                let t = filter.taps(x);
                let s: f32 = t.w[..t.count].iter().sum();
                let ds: f32 = t.dw[..t.count].iter().sum();
                assert!((s - 1.0).abs() < 1e-6, "{filter} x={x} sum={s}");
                assert!(ds.abs() < 1e-6, "{filter} x={x} dsum={ds}");
            }
        }
    }

    #[test]
    fn derivative_weights_match_finite_differences() {
        let h = 1e-3f32;
        for f in [0.1f32, 0.37, 0.5, 0.83] {
            for kern in [interp::catmull_rom, interp::bspline] {
                let (_, dw) = kern(f);
                let (wp, _) = kern(f + h);
                let (wm, _) = kern(f - h);
                for k in 0..4 {
                    let fd = (wp[k] - wm[k]) / (2.0 * h);
                    assert!((fd - dw[k]).abs() < 1e-3, "f={f} k={k} {fd} {}", dw[k]);
                }
            }
        }
    }

    #[test]
    fn kernels_at_texel_centres() {
        // At f = 0 Keys is (0, 1, 0, 0) and the B-spline (1/6, 2/3, 1/6, 0).
        let (k, _) = interp::catmull_rom(0.0);
        assert_eq!(k, [0.0, 1.0, 0.0, 0.0]);
        let (b, _) = interp::bspline(0.0);
        for (g, e) in b.iter().zip([1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0, 0.0]) {
            assert!((g - e).abs() < 1e-7, "{b:?}");
        }
    }

    #[test]
    fn tap_positions() {
        // x = 2.5 is the centre of texel 2.
        assert_eq!(Filter::Nearest.taps(2.99).first, 2);
        let t = Filter::Bilinear.taps(2.5);
        assert_eq!((t.first, t.w[0], t.w[1]), (2, 1.0, 0.0));
        let t = Filter::Bicubic.taps(2.75);
        assert_eq!(t.first, 1);
        assert!((t.w[1] - interp::catmull_rom(0.25).0[1]).abs() < 1e-7);
    }

    #[test]
    fn names_round_trip_and_unknown_lists_allowed() {
        for f in Filter::ALL {
            assert_eq!(f.name().parse::<Filter>().unwrap(), f);
        }
        let e = "cubic".parse::<Filter>().unwrap_err().to_string();
        assert!(e.contains("'cubic'") && e.contains(FILTER_NAMES), "{e}");
    }

    #[test]
    fn fast_floor_equals_floor() {
        let mut v = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.5,
            -2.5,
            1e15 + 0.5,
            -1e15 - 0.5,
        ];
        v.extend([
            4_503_599_627_370_496.0,
            -4_503_599_627_370_496.0,
            0.999_999_999_999,
            -1e-300,
        ]);
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..10_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            v.push((s as i64 as f64) / (1u64 << (s % 60)) as f64);
        }
        for t in v {
            assert_eq!(floor(t).to_bits(), t.floor().to_bits(), "{t}");
            let (i, f) = split(t);
            let g = (t - t.floor()) as f32;
            let want = if g >= 1.0 {
                (t.floor() as i64 + 1, 0.0f32)
            } else {
                (t.floor() as i64, g)
            };
            assert_eq!((i, f.to_bits()), (want.0, want.1.to_bits()), "{t}");
        }
    }
}
