//! Value-shaping nodes FastNoise2 users expect: `terrace` (steps with a
//! smooth ramp), `smooth_min` / `smooth_max` (Quilez's polynomial smooth
//! minimum) and `modulus`. Pointwise functions of scalars, so periodic
//! whenever their inputs are; each has analytic partial derivatives
//! (tested against finite differences).

use super::math::{nary, Kernel};
use crate::spec::{p, NodeSpec, Tiling, ValueType};
use proctex::Range;

/// The terrace of `v` with `n` steps per unit and ramp width `w` (a
/// fraction of a step), and its derivative by `v`.
///
/// `s = v n` keeps the level `round(s)` on plateaus; between levels `k`
/// and `k + 1` a smoothstep ramp of width `w` centred on `s = k + 1/2`
/// climbs from one to the other. `w = 0` gives hard steps (`round(s) /
/// n`), `w = 1` a C1 curve through every level. The result is within
/// `1 / (2 n)` of `v`. A non-finite `v` is returned as it is.
#[inline]
pub fn terrace(v: f32, n: f32, w: f32) -> (f32, f32) {
    let s = v * n;
    if !s.is_finite() || n <= 0.0 {
        return (v, 1.0);
    }
    let k = s.floor();
    let u = s - k;
    let (h, dh) = if w <= 0.0 {
        (if u >= 0.5 { 1.0 } else { 0.0 }, 0.0)
    } else {
        let t = ((u - 0.5) / w + 0.5).clamp(0.0, 1.0);
        let inside = t > 0.0 && t < 1.0;
        (
            t * t * (3.0 - 2.0 * t),
            if inside { 6.0 * t * (1.0 - t) / w } else { 0.0 },
        )
    };
    // d/dv [(k + h(u)) / n] = h'(u) (du/dv = n) / n.
    ((k + h) / n, dh)
}

/// Quilez's quadratic smooth minimum of `a` and `b` with smoothing width
/// `k` and its partials `[d/da, d/db, d/dk]`:
/// `h = clamp(1/2 + (b - a) / (2k), 0, 1)`, `mix(b, a, h) - k h (1 - h)`.
/// Equals `min(a, b)` where `|a - b| >= k` (and for `k <= 0`), is at most
/// `k / 4` below it (at `a = b`), and is C1.
#[inline]
pub fn smooth_min(a: f32, b: f32, k: f32) -> (f32, [f32; 3]) {
    if k <= 0.0 || k.is_nan() {
        return if a <= b {
            (a, [1.0, 0.0, 0.0])
        } else {
            (b, [0.0, 1.0, 0.0])
        };
    }
    let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
    (
        b + (a - b) * h - k * h * (1.0 - h),
        [h, 1.0 - h, -h * (1.0 - h)],
    )
}

struct Terrace;
impl Kernel<3> for Terrace {
    fn f(x: [f32; 3]) -> f32 {
        terrace(x[0], x[1], x[2]).0
    }
    /// By the input only: `steps` and `smoothness` are constants.
    fn d(x: [f32; 3]) -> [f32; 3] {
        [terrace(x[0], x[1], x[2]).1, 0.0, 0.0]
    }
}

struct SmoothMin;
impl Kernel<3> for SmoothMin {
    fn f(x: [f32; 3]) -> f32 {
        smooth_min(x[0], x[1], x[2]).0
    }
    fn d(x: [f32; 3]) -> [f32; 3] {
        smooth_min(x[0], x[1], x[2]).1
    }
}

/// `smooth_max(a, b, k) = -smooth_min(-a, -b, k)`.
struct SmoothMax;
impl Kernel<3> for SmoothMax {
    fn f(x: [f32; 3]) -> f32 {
        -smooth_min(-x[0], -x[1], x[2]).0
    }
    fn d(x: [f32; 3]) -> [f32; 3] {
        let d = smooth_min(-x[0], -x[1], x[2]).1;
        [d[0], d[1], -d[2]]
    }
}

/// Floored modulus (GLSL `mod`) and its partials: `a - b floor(a / b)`,
/// in `[0, b)` for `b > 0` and `(b, 0]` for `b < 0`; 0 where `b = 0` or
/// the result is not finite.
#[inline]
pub fn modulus(a: f32, b: f32) -> (f32, [f32; 2]) {
    if b == 0.0 || !a.is_finite() || !b.is_finite() {
        return (0.0, [0.0, 0.0]);
    }
    let q = (a / b).floor();
    let mut r = if b > 0.0 {
        a.rem_euclid(b)
    } else {
        -(-a).rem_euclid(-b)
    };
    // `rem_euclid` may round up to |b| itself for tiny negative remainders.
    if r.abs() >= b.abs() {
        r = 0.0;
    }
    (r, [1.0, if q.is_finite() { -q } else { 0.0 }])
}

struct Modulus;
impl Kernel<2> for Modulus {
    fn f(x: [f32; 2]) -> f32 {
        modulus(x[0], x[1]).0
    }
    fn d(x: [f32; 2]) -> [f32; 2] {
        modulus(x[0], x[1]).1
    }
}

const INPUT: crate::spec::ParamSpec = p::num_req("input", "the value");
const A: crate::spec::ParamSpec = p::num_req("a", "first operand");
const B: crate::spec::ParamSpec = p::num_req("b", "second operand");
const K: crate::spec::ParamSpec = p::num(
    "k",
    Range::closed(0.0, 1e9),
    0.1,
    "smoothing width: a and b closer than k blend (0: the plain min/max)",
);

/// The shaping node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "terrace",
        category: "math",
        summary: "steps: round(input * steps) / steps with smoothstep ramps of width `smoothness` (a fraction of a step) between levels",
        output: ValueType::Scalar,
        params: &[
            INPUT,
            p::cnum("steps", Range::open_closed(0.0, 1e6), 4.0, "levels per unit of input (4 on [0, 1] gives 5 plateaus)"),
            p::cnum("smoothness", Range::closed(0.0, 1.0), 0.0, "ramp width between levels as a fraction of a step: 0 hard steps, 1 a smooth curve through the levels"),
        ],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Terrace, 3>(b, a, ["input", "steps", "smoothness"]),
    },
    NodeSpec {
        name: "smooth_min",
        category: "math",
        summary: "polynomial smooth minimum of a and b (Quilez): min(a, b) where |a - b| >= k, at most k/4 below it, C1",
        output: ValueType::Scalar,
        params: &[A, B, K],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<SmoothMin, 3>(b, a, ["a", "b", "k"]),
    },
    NodeSpec {
        name: "smooth_max",
        category: "math",
        summary: "polynomial smooth maximum of a and b: -smooth_min(-a, -b, k)",
        output: ValueType::Scalar,
        params: &[A, B, K],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<SmoothMax, 3>(b, a, ["a", "b", "k"]),
    },
    NodeSpec {
        name: "modulus",
        category: "math",
        summary: "floored modulus a - b * floor(a / b) (GLSL mod: in [0, b) for b > 0; 0 where b = 0)",
        output: ValueType::Scalar,
        params: &[A, B],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Modulus, 2>(b, a, ["a", "b"]),
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    use crate::nodes::math::tests::fd_args as fd;

    #[test]
    fn partials_match_finite_differences() {
        for v in [-0.83, -0.2, 0.07, 0.31, 0.62, 0.9] {
            for w in [0.25, 0.6, 1.0] {
                fd::<Terrace, 3>([v, 4.0, w], &[0]);
            }
            fd::<Terrace, 3>([v, 4.0, 0.0], &[0]);
        }
        for (a, b, k) in [
            (0.3, 0.35, 0.2),
            (-1.0, 0.4, 0.5),
            (0.9, 0.1, 1.0),
            (2.0, 0.0, 0.5),
        ] {
            fd::<SmoothMin, 3>([a, b, k], &[0, 1, 2]);
            fd::<SmoothMax, 3>([a, b, k], &[0, 1, 2]);
        }
        fd::<Modulus, 2>([2.7, 1.0], &[0, 1]);
        fd::<Modulus, 2>([-2.7, 0.8], &[0, 1]);
        fd::<Modulus, 2>([2.7, -1.1], &[0, 1]);
    }

    #[test]
    fn terrace_known_values_and_bounds() {
        // Hard steps: round(4 v) / 4.
        assert_eq!(terrace(0.3, 4.0, 0.0).0, 0.25);
        assert_eq!(terrace(0.4, 4.0, 0.0).0, 0.5);
        assert_eq!(terrace(-0.3, 4.0, 0.0).0, -0.25);
        // Plateau centres keep their level for any smoothness < 1; ramp
        // centres are halfway.
        for w in [0.0, 0.3, 0.9] {
            assert_eq!(terrace(0.5, 4.0, w).0, 0.5);
            assert_eq!(terrace(0.5, 4.0, w).1, 0.0);
        }
        assert_eq!(terrace(0.375, 4.0, 0.5).0, 0.375);
        assert_eq!(terrace(0.375, 4.0, 0.5).1, 3.0);
        // Monotone, within half a step of the input, continuous for w > 0.
        for w in [0.0f32, 0.2, 0.5, 1.0] {
            let mut prev = f32::NEG_INFINITY;
            for i in 0..=4000 {
                let v = -1.0 + i as f32 * 0.0005;
                let (t, _) = terrace(v, 4.0, w);
                assert!(t >= prev, "{w} {v}");
                assert!((t - v).abs() <= 0.125 + 1e-6, "{w} {v} {t}");
                if w > 0.0 && prev.is_finite() {
                    assert!(t - prev < 0.01, "jump at {v}");
                }
                prev = t;
            }
        }
        assert!(terrace(f32::NAN, 4.0, 0.5).0.is_nan());
        assert_eq!(terrace(f32::INFINITY, 4.0, 0.5).0, f32::INFINITY);
    }

    #[test]
    fn smooth_min_max_known_values() {
        assert_eq!(smooth_min(0.0, 0.0, 1.0).0, -0.25);
        assert_eq!(smooth_min(0.0, 2.0, 1.0).0, 0.0);
        assert_eq!(smooth_min(3.0, 1.0, 0.5).0, 1.0);
        assert_eq!(smooth_min(0.2, 0.7, 0.0).0, 0.2);
        assert_eq!(SmoothMax::f([0.0, 0.0, 1.0]), 0.25);
        assert_eq!(SmoothMax::f([0.0, 2.0, 1.0]), 2.0);
        // Between min - k/4 and min; symmetric in a and b.
        for i in 0..200 {
            let a = (i as f32 * 0.37).sin();
            let b = (i as f32 * 0.91).cos();
            let k = 0.05 + (i % 7) as f32 * 0.1;
            let s = smooth_min(a, b, k).0;
            assert!(s <= a.min(b) + 1e-7 && s >= a.min(b) - k / 4.0 - 1e-7);
            assert!((s - smooth_min(b, a, k).0).abs() < 1e-6);
        }
    }

    #[test]
    fn modulus_known_values() {
        assert_eq!(modulus(5.5, 2.0).0, 1.5);
        assert_eq!(modulus(-0.5, 2.0).0, 1.5);
        assert_eq!(modulus(-4.0, 2.0).0, 0.0);
        assert_eq!(modulus(5.5, -2.0).0, -0.5);
        assert_eq!(modulus(1.0, 0.0).0, 0.0);
        assert_eq!(modulus(f32::INFINITY, 2.0).0, 0.0);
        // Tiny negative remainders never round up to b itself.
        assert_eq!(modulus(-1e-10, 1.0).0, 0.0);
        for i in 0..1000 {
            let a = (i as f32 - 500.0) * 0.0731;
            let r = modulus(a, 0.7).0;
            assert!((0.0..0.7).contains(&r), "{a} {r}");
        }
    }
}
