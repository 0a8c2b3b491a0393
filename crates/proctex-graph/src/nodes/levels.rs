//! The `levels` node: an image editor's levels control for a scalar.
//!
//! ```text
//! t   = (input - in_min) / (in_max - in_min)         (clamped to [0, 1] unless clamp = false)
//! y   = sign(t) |t|^(1 / gamma)                      (gamma > 1 brightens the midtones)
//! out = out_min + y (out_max - out_min)
//! ```
//!
//! It is how a signed noise (fBm spans about [-0.6, 0.6]) becomes a height
//! map in [0, 1] without the bottom half clipping to black when it is
//! written to an 8- or 16-bit file. `in_min = in_max` is an error (no
//! range to map from). Every parameter may be a node; the gradient is
//! analytic (zero where `t` is clamped, and at `t = 0` when `gamma > 1`,
//! where the true slope is infinite).

use super::math::{nary, Kernel};
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, ParamSpec, Tiling, ValueType};
use proctex::Range;

/// The range of `gamma`.
pub const GAMMA: Range = Range::closed(0.01, 100.0);

const ANY: Range = Range::closed(f64::NEG_INFINITY, f64::INFINITY);

/// `(t, dt/dx, dt/dmin, dt/dmax)` for the input range, clamped or not.
#[inline]
fn unit(x: f32, a: f32, b: f32, clamp: bool) -> (f32, [f32; 3]) {
    let w = b - a;
    if w == 0.0 {
        return (0.0, [0.0; 3]);
    }
    let t = (x - a) / w;
    if clamp && !(0.0..=1.0).contains(&t) {
        return (t.clamp(0.0, 1.0), [0.0; 3]);
    }
    (t, [1.0 / w, (t - 1.0) / w, -t / w])
}

/// `(y, dy/dt, dy/dgamma)` for `y = sign(t) |t|^(1/gamma)`.
#[inline]
fn curve(t: f32, gamma: f32) -> (f32, f32, f32) {
    if t == 0.0 || gamma <= 0.0 || !gamma.is_finite() {
        return (0.0, 0.0, 0.0);
    }
    let e = 1.0 / gamma;
    let m = t.abs();
    let y = m.powf(e).copysign(t);
    let dt = e * m.powf(e - 1.0);
    let dg = -y * m.ln() * e * e;
    let finite = |v: f32| if v.is_finite() { v } else { 0.0 };
    (finite(y), finite(dt), finite(dg))
}

#[inline]
fn levels(x: [f32; 6], clamp: bool) -> f32 {
    let (t, _) = unit(x[0], x[1], x[2], clamp);
    let (y, _, _) = curve(t, x[3]);
    x[4] + y * (x[5] - x[4])
}

#[inline]
fn dlevels(x: [f32; 6], clamp: bool) -> [f32; 6] {
    let (t, dt) = unit(x[0], x[1], x[2], clamp);
    let (y, dydt, dydg) = curve(t, x[3]);
    let s = x[5] - x[4];
    [
        s * dydt * dt[0],
        s * dydt * dt[1],
        s * dydt * dt[2],
        s * dydg,
        1.0 - y,
        y,
    ]
}

/// Kernel of `levels` with `clamp = true`.
pub struct Levels;
impl Kernel<6> for Levels {
    fn f(x: [f32; 6]) -> f32 {
        levels(x, true)
    }
    fn d(x: [f32; 6]) -> [f32; 6] {
        dlevels(x, true)
    }
}

/// Kernel of `levels` with `clamp = false`.
pub struct LevelsOpen;
impl Kernel<6> for LevelsOpen {
    fn f(x: [f32; 6]) -> f32 {
        levels(x, false)
    }
    fn d(x: [f32; 6]) -> [f32; 6] {
        dlevels(x, false)
    }
}

const NAMES: [&str; 6] = ["input", "in_min", "in_max", "gamma", "out_min", "out_max"];

fn build(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    if let (Some(lo), Some(hi)) = (a.constant("in_min"), a.constant("in_max")) {
        if lo == hi {
            return Err(BuildError::Invalid(format!(
                "`in_min` and `in_max` are both {lo}: the input range must not be empty"
            ))
            .at("in_max"));
        }
    }
    if a.flag("clamp") {
        nary::<Levels, 6>(b, a, NAMES)
    } else {
        nary::<LevelsOpen, 6>(b, a, NAMES)
    }
}

const PARAMS: &[ParamSpec] = &[
    p::num_req("input", "the value"),
    p::num(
        "in_min",
        ANY,
        0.0,
        "input value that maps to out_min (e.g. -0.6 for fBm)",
    ),
    p::num("in_max", ANY, 1.0, "input value that maps to out_max"),
    p::num(
        "gamma",
        GAMMA,
        1.0,
        "midtone curve y = t^(1/gamma): 1 is linear, > 1 brightens, < 1 darkens",
    ),
    p::num("out_min", ANY, 0.0, "output at in_min"),
    p::num("out_max", ANY, 1.0, "output at in_max"),
    p::flag(
        "clamp",
        true,
        "limit the input to [in_min, in_max] first (false: extrapolate, odd-symmetric gamma)",
    ),
];

/// The `levels` node.
pub const SPECS: &[NodeSpec] = &[NodeSpec {
    name: "levels",
    category: "math",
    summary: "levels: [in_min, in_max] onto [out_min, out_max] with a gamma midtone curve, clamped by default",
    output: ValueType::Scalar,
    params: PARAMS,
    tiling: Tiling::Transparent,
    build,
}];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nodes::math::tests::fd;

    #[test]
    fn gradients_match_finite_differences() {
        fd::<Levels, 6>([0.1, -0.6, 0.6, 1.0, 0.0, 1.0]);
        fd::<Levels, 6>([0.3, -0.6, 0.6, 2.2, 0.0, 1.0]);
        fd::<Levels, 6>([-0.2, -0.6, 0.6, 0.5, 0.2, 0.9]);
        fd::<LevelsOpen, 6>([0.9, -0.6, 0.6, 1.8, 0.0, 1.0]);
        fd::<LevelsOpen, 6>([-0.9, -0.6, 0.6, 1.8, 0.0, 1.0]);
        // Clamped outside the range: flat.
        assert_eq!(Levels::d([2.0, 0.0, 1.0, 1.0, 0.0, 1.0])[0], 0.0);
    }

    #[test]
    fn known_values() {
        // Identity with the defaults.
        for x in [0.0f32, 0.25, 0.5, 1.0] {
            assert_eq!(Levels::f([x, 0.0, 1.0, 1.0, 0.0, 1.0]), x);
        }
        // Signed noise range onto [0, 1]: the ends and the middle exactly.
        assert_eq!(Levels::f([-0.6, -0.6, 0.6, 1.0, 0.0, 1.0]), 0.0);
        assert_eq!(Levels::f([0.6, -0.6, 0.6, 1.0, 0.0, 1.0]), 1.0);
        assert_eq!(Levels::f([0.0, -0.6, 0.6, 1.0, 0.0, 1.0]), 0.5);
        // Clamping, and extrapolation without it.
        assert_eq!(Levels::f([-1.0, -0.6, 0.6, 1.0, 0.0, 1.0]), 0.0);
        assert_eq!(Levels::f([5.0, 0.0, 1.0, 1.0, 0.0, 1.0]), 1.0);
        assert_eq!(LevelsOpen::f([2.0, 0.0, 1.0, 1.0, 0.0, 1.0]), 2.0);
        // gamma 2 lifts the midtone to sqrt(0.25) = 0.5; the ends stay.
        assert_eq!(Levels::f([0.25, 0.0, 1.0, 2.0, 0.0, 1.0]), 0.5);
        assert_eq!(Levels::f([1.0, 0.0, 1.0, 2.0, 0.0, 1.0]), 1.0);
        // An inverted output range flips the map.
        assert_eq!(Levels::f([0.25, 0.0, 1.0, 1.0, 1.0, 0.0]), 0.75);
        // Unclamped gamma is odd-symmetric: -0.25 -> -0.5.
        assert_eq!(LevelsOpen::f([-0.25, 0.0, 1.0, 2.0, 0.0, 1.0]), -0.5);
        // NaN input gives out_min (documented in the module docs).
        assert_eq!(Levels::f([f32::NAN, 0.0, 1.0, 2.0, 0.25, 1.0]), 0.25);
        assert_eq!(LevelsOpen::f([f32::NAN, 0.0, 1.0, 2.0, 0.25, 1.0]), 0.25);
    }
}
