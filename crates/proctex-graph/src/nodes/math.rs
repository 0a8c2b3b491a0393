//! Math nodes: constant, arithmetic, min/max, abs, pow, clamp, remap, mix
//! and select-by-threshold. Every input is a number or a scalar node; all of
//! them carry analytic gradients (almost everywhere: `abs`, `min`, `max`,
//! `clamp` take the one-sided derivative of the branch they pick).

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, Tiling, ValueType};
use glam::Vec2;
use proctex::Range;
use std::marker::PhantomData;

/// A pointwise function of `N` scalars with its partial derivatives.
pub trait Kernel<const N: usize>: Send + Sync + 'static {
    /// The value.
    fn f(x: [f32; N]) -> f32;
    /// The partial derivatives.
    fn d(x: [f32; N]) -> [f32; N];
}

/// Applies kernel `K` to `N` scalar slots.
pub struct NAry<K, const N: usize> {
    /// Input slots.
    pub inputs: [usize; N],
    /// Output slot.
    pub out: usize,
    _k: PhantomData<K>,
}

impl<K: Kernel<N>, const N: usize> NAry<K, N> {
    /// The op over `inputs` writing `out`.
    #[must_use]
    pub fn new(inputs: [usize; N], out: usize) -> Self {
        NAry {
            inputs,
            out,
            _k: PhantomData,
        }
    }
}

impl<K: Kernel<N>, const N: usize> Op for NAry<K, N> {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let ins = self.inputs.map(|i| &r.s[i]);
        for (j, v) in o.iter_mut().enumerate() {
            *v = K::f(ins.map(|s| s[j]));
        }
        r.s[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        let mut g = r.take_sg(self.out);
        let ins = self.inputs.map(|i| &r.s[i]);
        let gs = self.inputs.map(|i| &r.sg[i]);
        for (j, gj) in g.iter_mut().enumerate() {
            let d = K::d(ins.map(|s| s[j]));
            let mut acc = Vec2::ZERO;
            for k in 0..N {
                acc += d[k] * gs[k][j];
            }
            *gj = acc;
        }
        r.sg[self.out] = g;
    }
    fn analytic(&self) -> bool {
        true
    }
}

/// `clamp`: constant bounds must be ordered (with varying ones, where
/// `min > max` the result is `max`: the kernel is `max(x, min).min(max)`).
fn build_clamp(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    if let (Some(lo), Some(hi)) = (a.constant("min"), a.constant("max")) {
        if lo > hi {
            return Err(BuildError::Invalid(format!(
                "`min` = {} is greater than `max` = {}; clamp needs min <= max",
                proctex::param::fmt_num(lo),
                proctex::param::fmt_num(hi)
            ))
            .at("min"));
        }
    }
    nary::<Clamp, 3>(b, a, ["input", "min", "max"])
}

pub(crate) fn nary<K: Kernel<N>, const N: usize>(
    b: &mut Builder,
    a: &Args,
    names: [&str; N],
) -> Result<usize, BuildError> {
    let mut inputs = [0; N];
    for (i, n) in names.iter().enumerate() {
        inputs[i] = a.slot(n)?;
    }
    let out = b.scalar();
    b.push(NAry::<K, N>::new(inputs, out));
    Ok(out)
}

macro_rules! kernel {
    ($name:ident, $n:literal, |$x:ident| $f:expr, $d:expr) => {
        #[doc = concat!("Kernel of the `", stringify!($name), "` node.")]
        pub struct $name;
        impl Kernel<$n> for $name {
            #[inline(always)]
            fn f($x: [f32; $n]) -> f32 {
                $f
            }
            #[inline(always)]
            #[allow(unused_variables)]
            fn d($x: [f32; $n]) -> [f32; $n] {
                $d
            }
        }
    };
}

kernel!(Add, 2, |x| x[0] + x[1], [1.0, 1.0]);
kernel!(Sub, 2, |x| x[0] - x[1], [1.0, -1.0]);
kernel!(Mul, 2, |x| x[0] * x[1], [x[1], x[0]]);
kernel!(
    Div,
    2,
    |x| if x[1] == 0.0 { 0.0 } else { x[0] / x[1] },
    if x[1] == 0.0 {
        [0.0, 0.0]
    } else {
        [1.0 / x[1], -x[0] / (x[1] * x[1])]
    }
);
kernel!(
    Min,
    2,
    |x| x[0].min(x[1]),
    if x[0] <= x[1] { [1.0, 0.0] } else { [0.0, 1.0] }
);
kernel!(
    Max,
    2,
    |x| x[0].max(x[1]),
    if x[0] >= x[1] { [1.0, 0.0] } else { [0.0, 1.0] }
);
kernel!(
    Abs,
    1,
    |x| x[0].abs(),
    [if x[0] < 0.0 { -1.0 } else { 1.0 }]
);
kernel!(Pow, 2, |x| pow(x[0], x[1]), dpow(x[0], x[1]));
kernel!(
    Clamp,
    3,
    |x| x[0].max(x[1]).min(x[2]),
    if x[0] < x[1] {
        [0.0, 1.0, 0.0]
    } else if x[0] > x[2] {
        [0.0, 0.0, 1.0]
    } else {
        [1.0, 0.0, 0.0]
    }
);
kernel!(
    Mix,
    3,
    |x| x[0] + (x[1] - x[0]) * x[2],
    [1.0 - x[2], x[2], x[1] - x[0]]
);
kernel!(Remap, 5, |x| remap(x), dremap(x));
kernel!(Select, 5, |x| select(x), dselect(x));
kernel!(Copy1, 1, |x| x[0], [1.0]);
kernel!(Sin, 1, |x| x[0].sin(), [x[0].cos()]);
kernel!(Neg, 1, |x| -x[0], [-1.0]);

/// `|a|^b` carrying the sign of `a` (so odd powers of signed noise stay
/// signed); 0 where `a = 0`. Non-finite results become 0.
#[inline]
fn pow(a: f32, b: f32) -> f32 {
    if a == 0.0 {
        return 0.0;
    }
    let v = a.abs().powf(b).copysign(a);
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

#[inline]
fn dpow(a: f32, b: f32) -> [f32; 2] {
    if a == 0.0 {
        return [0.0, 0.0];
    }
    let m = a.abs();
    let v = m.powf(b);
    let da = b * m.powf(b - 1.0);
    let db = v.copysign(a) * m.ln();
    [
        if da.is_finite() { da } else { 0.0 },
        if db.is_finite() { db } else { 0.0 },
    ]
}

/// `[from_min, from_max] -> [to_min, to_max]` affinely (no clamping); a
/// zero-width source range maps everything to `to_min`.
#[inline]
fn remap(x: [f32; 5]) -> f32 {
    let w = x[2] - x[1];
    if w == 0.0 {
        return x[3];
    }
    x[3] + (x[0] - x[1]) / w * (x[4] - x[3])
}

#[inline]
fn dremap(x: [f32; 5]) -> [f32; 5] {
    let w = x[2] - x[1];
    if w == 0.0 {
        return [0.0, 0.0, 0.0, 1.0, 0.0];
    }
    let t = (x[0] - x[1]) / w;
    let s = (x[4] - x[3]) / w;
    [s, -s + t * s, -t * s, 1.0 - t, t]
}

/// Smoothstep of `x` across `[threshold - edge, threshold + edge]`, with
/// its derivatives by x and by edge.
#[inline]
fn step(x: f32, t: f32, e: f32) -> (f32, f32, f32) {
    if e <= 0.0 {
        return (if x >= t { 1.0 } else { 0.0 }, 0.0, 0.0);
    }
    let u = ((x - t + e) / (2.0 * e)).clamp(0.0, 1.0);
    let inside = u > 0.0 && u < 1.0;
    let du = if inside { 1.0 / (2.0 * e) } else { 0.0 };
    let due = if inside { -(u - 0.5) / e } else { 0.0 };
    let k = 6.0 * u * (1.0 - u);
    (u * u * (3.0 - 2.0 * u), k * du, k * due)
}

/// `mix(below, above, smoothstep)`: `below` where `x < threshold - edge`,
/// `above` where `x > threshold + edge`.
#[inline]
fn select(x: [f32; 5]) -> f32 {
    let (s, _, _) = step(x[0], x[1], x[2]);
    x[3] + (x[4] - x[3]) * s
}

#[inline]
fn dselect(x: [f32; 5]) -> [f32; 5] {
    let (s, ds, dse) = step(x[0], x[1], x[2]);
    let k = (x[4] - x[3]) * ds;
    [k, -k, (x[4] - x[3]) * dse, 1.0 - s, s]
}

const A: crate::spec::ParamSpec = p::num_req("a", "first operand");
const B: crate::spec::ParamSpec = p::num_req("b", "second operand");
const X: crate::spec::ParamSpec = p::num_req("input", "the value");

macro_rules! binary_spec {
    ($name:literal, $summary:literal, $k:ty) => {
        NodeSpec {
            name: $name,
            category: "math",
            summary: $summary,
            output: ValueType::Scalar,
            params: &[A, B],
            tiling: Tiling::Transparent,
            build: |b, a| nary::<$k, 2>(b, a, ["a", "b"]),
        }
    };
}

/// The math node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "constant",
        category: "math",
        summary: "a constant (or a copy of another scalar)",
        output: ValueType::Scalar,
        params: &[p::num("value", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 0.0, "the value")],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Copy1, 1>(b, a, ["value"]),
    },
    binary_spec!("add", "a + b", Add),
    binary_spec!("sub", "a - b", Sub),
    binary_spec!("mul", "a * b", Mul),
    binary_spec!("div", "a / b (0 where b = 0)", Div),
    binary_spec!("min", "the smaller of a and b", Min),
    binary_spec!("max", "the larger of a and b", Max),
    NodeSpec {
        name: "pow",
        category: "math",
        summary: "sign(a) |a|^b (0 where a = 0; non-finite results become 0)",
        output: ValueType::Scalar,
        params: &[A, B],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Pow, 2>(b, a, ["a", "b"]),
    },
    NodeSpec {
        name: "abs",
        category: "math",
        summary: "|input|",
        output: ValueType::Scalar,
        params: &[X],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Abs, 1>(b, a, ["input"]),
    },
    NodeSpec {
        name: "sin",
        category: "math",
        summary: "sin(input), input in radians",
        output: ValueType::Scalar,
        params: &[X],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Sin, 1>(b, a, ["input"]),
    },
    NodeSpec {
        name: "neg",
        category: "math",
        summary: "-input",
        output: ValueType::Scalar,
        params: &[X],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Neg, 1>(b, a, ["input"]),
    },
    NodeSpec {
        name: "clamp",
        category: "math",
        summary: "input limited to [min, max]",
        output: ValueType::Scalar,
        params: &[X, p::num("min", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 0.0, "lower bound"), p::num("max", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 1.0, "upper bound")],
        tiling: Tiling::Transparent,
        build: build_clamp,
    },
    NodeSpec {
        name: "remap",
        category: "math",
        summary: "affine map of [from_min, from_max] onto [to_min, to_max] (no clamping)",
        output: ValueType::Scalar,
        params: &[
            X,
            p::num("from_min", Range::closed(f64::NEG_INFINITY, f64::INFINITY), -1.0, "source range start (e.g. -1 for signed noise)"),
            p::num("from_max", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 1.0, "source range end"),
            p::num("to_min", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 0.0, "target range start"),
            p::num("to_max", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 1.0, "target range end"),
        ],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Remap, 5>(b, a, ["input", "from_min", "from_max", "to_min", "to_max"]),
    },
    NodeSpec {
        name: "mix",
        category: "math",
        summary: "a + (b - a) * t (linear interpolation; t is not clamped)",
        output: ValueType::Scalar,
        params: &[A, B, p::num("t", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 0.5, "blend factor: 0 gives a, 1 gives b")],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Mix, 3>(b, a, ["a", "b", "t"]),
    },
    NodeSpec {
        name: "select",
        category: "math",
        summary: "`below` where input < threshold, `above` where it is larger, blended by a smoothstep of half-width `edge`",
        output: ValueType::Scalar,
        params: &[
            X,
            p::num("threshold", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 0.0, "where the switch happens"),
            p::num("edge", Range::closed(0.0, 1e6), 0.0, "half-width of the smooth transition (0 = hard step)"),
            p::num("below", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 0.0, "value below the threshold"),
            p::num("above", Range::closed(f64::NEG_INFINITY, f64::INFINITY), 1.0, "value above the threshold"),
        ],
        tiling: Tiling::Transparent,
        build: |b, a| nary::<Select, 5>(b, a, ["input", "threshold", "edge", "below", "above"]),
    },
];

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Asserts that `K`'s derivatives match central differences at `x`.
    pub(crate) fn fd<K: Kernel<N>, const N: usize>(x: [f32; N]) {
        fd_args::<K, N>(x, &(0..N).collect::<Vec<_>>());
    }

    /// As [`fd`], for the arguments `which` only (the others may have no
    /// derivative there).
    pub(crate) fn fd_args<K: Kernel<N>, const N: usize>(x: [f32; N], which: &[usize]) {
        let d = K::d(x);
        for &k in which {
            let h = 1e-3;
            let (mut a, mut b) = (x, x);
            a[k] += h;
            b[k] -= h;
            let n = (K::f(a) - K::f(b)) / (2.0 * h);
            assert!(
                (n - d[k]).abs() < 2e-2 * (1.0 + n.abs()),
                "arg {k}: analytic {} vs fd {n} at {x:?}",
                d[k]
            );
        }
    }

    #[test]
    fn kernels_match_finite_differences() {
        fd::<Add, 2>([0.3, -1.2]);
        fd::<Sub, 2>([0.3, -1.2]);
        fd::<Mul, 2>([0.3, -1.2]);
        fd::<Div, 2>([0.3, -1.2]);
        fd::<Min, 2>([0.3, -1.2]);
        fd::<Max, 2>([0.3, -1.2]);
        fd::<Abs, 1>([-0.7]);
        fd::<Sin, 1>([0.7]);
        fd::<Neg, 1>([0.7]);
        fd::<Pow, 2>([0.6, 2.5]);
        fd::<Pow, 2>([-0.6, 3.0]);
        fd::<Clamp, 3>([0.5, 0.0, 1.0]);
        fd::<Mix, 3>([0.2, 0.9, 0.3]);
        fd::<Remap, 5>([0.2, -1.0, 1.0, 0.0, 4.0]);
        fd::<Select, 5>([0.1, 0.0, 0.5, 2.0, -1.0]);
    }

    #[test]
    fn known_values() {
        assert_eq!(Remap::f([0.0, -1.0, 1.0, 0.0, 1.0]), 0.5);
        assert_eq!(Div::f([1.0, 0.0]), 0.0);
        assert_eq!(Pow::f([-2.0, 2.0]), -4.0);
        assert_eq!(Select::f([0.5, 0.0, 0.0, 3.0, 7.0]), 7.0);
        assert_eq!(Select::f([-0.5, 0.0, 0.0, 3.0, 7.0]), 3.0);
        assert_eq!(Select::f([0.0, 0.0, 0.5, 3.0, 7.0]), 5.0);
        assert_eq!(Clamp::f([2.0, 0.0, 1.0]), 1.0);
    }
}
