//! Noise nodes (lecture 8.1-8.4) and fractal sums over them (lecture 8.6).
//!
//! Every noise node samples its `domain` (default: the image coordinates)
//! times `frequency`. A constant frequency is handed to the library noise
//! (bit-identical to calling it directly); a frequency driven by a node
//! scales the points instead (chain rule for the gradient). `dims = 3`
//! samples the solid noise at `(x, y, z)`; `dims = 2` ignores `z`; `dims =
//! 4` samples the 4D noise at `(x, y, z, w)` with `w` a constant, a scalar
//! node or the bake's time (`w = "time"`, see [`crate::time`]); giving `w`
//! implies `dims = 4`. Under `--tileable` the lattice gets the period
//! `frequency x image extent` on x and y (z and w are not periodic), which
//! must be a whole number of cells.

use super::field::{Sample2, Sample3};
use super::sample4::{Sample4, WSource};
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use proctex::field::{Dim, Dims, Line, Point, PointOf};
use proctex::interp::Interp;
use proctex::noise::improved::{ImprovedParams, ImprovedPerlin};
use proctex::noise::perlin::{Perlin, PerlinParams};
use proctex::noise::value::{ValueNoise, ValueParams};
use proctex::noise::white::{TableWhiteNoise, WhiteNoise, WhiteParams};
use proctex::{Field, Period, Reseed, Seed, ValueGrad};

/// Any lattice noise of dimension `D` (so fractal sums can take any basis).
#[derive(Clone, Debug)]
pub enum Basis<const D: usize> {
    /// The lecture's Perlin noise.
    Perlin(Perlin<D>),
    /// Improved Perlin noise (2002).
    Improved(ImprovedPerlin<D>),
    /// Lattice value noise.
    Value(ValueNoise<D>),
    /// Hash white noise.
    White(WhiteNoise<D>),
    /// The lecture's table white noise.
    Table(TableWhiteNoise<D>),
    /// Simplex noise (`nodes/simplex.rs`).
    Simplex(proctex::noise::Simplex<D>),
    /// OpenSimplex2 (fast).
    OpenSimplex2(proctex::noise::OpenSimplex2<D>),
    /// OpenSimplex2S (smooth).
    OpenSimplex2S(proctex::noise::OpenSimplex2S<D>),
}

macro_rules! each {
    ($s:expr, $n:ident => $e:expr) => {
        match $s {
            Basis::Perlin($n) => $e,
            Basis::Improved($n) => $e,
            Basis::Value($n) => $e,
            Basis::White($n) => $e,
            Basis::Table($n) => $e,
            Basis::Simplex($n) => $e,
            Basis::OpenSimplex2($n) => $e,
            Basis::OpenSimplex2S($n) => $e,
        }
    };
}

impl<const D: usize> Reseed for Basis<D> {
    fn reseed(&self, seed: Seed) -> Self {
        match self {
            Basis::Perlin(n) => Basis::Perlin(n.reseed(seed)),
            Basis::Improved(n) => Basis::Improved(n.reseed(seed)),
            Basis::Value(n) => Basis::Value(n.reseed(seed)),
            Basis::White(n) => Basis::White(n.reseed(seed)),
            Basis::Table(n) => Basis::Table(n.reseed(seed)),
            Basis::Simplex(n) => Basis::Simplex(n.reseed(seed)),
            Basis::OpenSimplex2(n) => Basis::OpenSimplex2(n.reseed(seed)),
            Basis::OpenSimplex2S(n) => Basis::OpenSimplex2S(n.reseed(seed)),
        }
    }
}

/// Every entry forwards to the variant, so the batch entries reach its
/// SIMD kernels with one dispatch per call.
impl<const D: usize> Field<PointOf<D>> for Basis<D>
where
    Dim<D>: Dims,
{
    fn sample(&self, p: <PointOf<D> as Point>::F32) -> f32 {
        each!(self, n => n.sample(p))
    }
    fn sample64(&self, p: PointOf<D>) -> f32 {
        each!(self, n => n.sample64(p))
    }
    fn sample_grad(&self, p: <PointOf<D> as Point>::F32) -> ValueGrad<<PointOf<D> as Point>::G> {
        each!(self, n => n.sample_grad(p))
    }
    fn sample_grad64(&self, p: PointOf<D>) -> ValueGrad<<PointOf<D> as Point>::G> {
        each!(self, n => n.sample_grad64(p))
    }
    fn has_analytic_gradient(&self) -> bool {
        each!(self, n => n.has_analytic_gradient())
    }
    fn sample_line(&self, line: &Line<PointOf<D>>, out: &mut [f32]) {
        each!(self, n => n.sample_line(line, out))
    }
    fn sample_line_grad(
        &self,
        line: &Line<PointOf<D>>,
        out: &mut [ValueGrad<<PointOf<D> as Point>::G>],
    ) {
        each!(self, n => n.sample_line_grad(line, out))
    }
    fn sample_points(&self, points: &[PointOf<D>], out: &mut [f32]) {
        each!(self, n => n.sample_points(points, out))
    }
    fn sample_points_grad(
        &self,
        points: &[PointOf<D>],
        out: &mut [ValueGrad<<PointOf<D> as Point>::G>],
    ) {
        each!(self, n => n.sample_points_grad(points, out))
    }
}

/// The interpolation names accepted by `value` noise.
pub const INTERPS: &[&str] = &[
    "nearest",
    "linear",
    "smoothstep",
    "quintic",
    "catmull_rom",
    "bspline",
];
/// The basis names accepted by fractal sums.
pub const BASES: &[&str] = &[
    "perlin",
    "improved",
    "value",
    "white",
    "white_table",
    "simplex",
    "opensimplex2",
    "opensimplex2s",
];

fn interp(s: &str) -> Interp {
    match s {
        "nearest" => Interp::Nearest,
        "linear" => Interp::Linear,
        "smoothstep" => Interp::Smoothstep,
        "catmull_rom" => Interp::CatmullRom,
        "bspline" => Interp::BSpline,
        _ => Interp::Quintic,
    }
}

/// Builds the basis named `kind` with `seed`, `frequency` and `period`.
pub(crate) fn basis<const D: usize>(
    kind: &str,
    a: &Args,
    seed: Seed,
    frequency: f64,
    period: Period<D>,
) -> Result<Basis<D>, BuildError> {
    if D == 4 && kind == "white_table" {
        return Err(BuildError::Invalid(
            "the lecture's table white noise has no 4D form (its table hash has three axes); use `white`, or dims = 2 or 3".into(),
        ));
    }
    Ok(match kind {
        "perlin" => Basis::Perlin(Perlin::new(PerlinParams {
            seed,
            frequency,
            period,
            value_amplitude: a.constant("value_amplitude").unwrap_or(0.0) as f32,
        })?),
        "improved" => Basis::Improved(ImprovedPerlin::new(ImprovedParams {
            seed,
            frequency,
            period,
        })?),
        "value" => Basis::Value(ValueNoise::new(ValueParams {
            seed,
            frequency,
            period,
            interp: interp(a.text("interp")),
        })?),
        k if super::simplex::BASES.contains(&k) => {
            super::simplex::basis(k, seed, frequency, period, a.int("period") != 0)?
        }
        "white" => Basis::White(WhiteNoise::new(WhiteParams {
            seed,
            frequency,
            period,
        })?),
        _ => Basis::Table(TableWhiteNoise::new(WhiteParams {
            seed,
            frequency,
            period,
        })?),
    })
}

/// Builds a node's field of dimension `D` from its constant frequency
/// (1 when a node drives it) and lattice period.
pub type Make<'a, const D: usize> =
    &'a dyn Fn(f64, Period<D>) -> Result<Box<dyn Field<PointOf<D>>>, BuildError>;

/// Common build of a noise or fractal node: a constant frequency goes to
/// the library, a varying one scales the points. `make4` is the node's 4D
/// form (None: `dims = 4` and `w` are refused, naming the key).
///
/// A noise node of another file takes `w` with its spec listing [`DIMS`]
/// and [`W`] and its build passing its 4D constructor as `make4`.
///
/// # Errors
/// The constructors' errors; `--tileable` problems; `w` with `dims` 2 or
/// 3; a 4D request without a 4D form.
pub fn sampled(
    b: &mut Builder,
    a: &Args,
    make2: Make<2>,
    make3: Make<3>,
    make4: Option<Make<4>>,
) -> Result<usize, BuildError> {
    let w_given = !a.is_absent("w");
    let dims = if w_given && !a.is_given("dims") {
        4
    } else {
        a.int("dims")
    };
    if w_given && dims != 4 {
        return Err(BuildError::Invalid(format!(
            "`w` is the fourth coordinate, but dims = {dims}; set dims = 4 or leave dims out"
        ))
        .at("w"));
    }
    let key = if a.is_given("dims") { "dims" } else { "w" };
    if dims == 4 && make4.is_none() {
        return Err(BuildError::Invalid(format!(
            "`{}` has no 4D form; use dims = 2 or 3",
            a.type_name()
        ))
        .at(key));
    }
    let pts = a.slot("domain")?;
    let (freq, scale_slot) = match a.constant("frequency") {
        Some(f) => (f, None),
        None => (1.0, Some(a.slot("frequency")?)),
    };
    let out = b.scalar();
    let fixed = a.int("period");
    let fixed = u32::try_from(fixed).unwrap_or(0);
    if fixed != 0 && b.tiling() {
        return Err(BuildError::NotTileable("this node has a fixed `period`; remove it (--tileable chooses the period) or bake without --tileable".into()));
    }
    if let (4, Some(make4)) = (dims, make4) {
        let per = if fixed != 0 {
            Period::splat(fixed)
        } else {
            let p3 = b.period3(a, pts)?;
            Period([p3.0[0], p3.0[1], p3.0[2], 0])
        };
        let w = if let Some(c) = a.constant("w") {
            WSource::Const(c)
        } else if w_given && b.reads_time(a, "w") {
            WSource::Time
        } else if w_given {
            WSource::Slot(a.slot("w")?)
        } else {
            WSource::Const(0.0)
        };
        let field = make4(freq, per)?;
        b.push(Sample4 {
            field,
            pts,
            w,
            freq: scale_slot,
            out,
        });
    } else if dims == 3 {
        let per = if fixed != 0 {
            Period::splat(fixed)
        } else {
            b.period3(a, pts)?
        };
        let field = make3(freq, per)?;
        b.push(Sample3 {
            field,
            pts,
            freq: scale_slot,
            out,
        });
    } else {
        let per = if fixed != 0 {
            Period::splat(fixed)
        } else {
            b.period2(a, pts)?
        };
        let field = make2(freq, per)?;
        b.push(Sample2 {
            field,
            pts,
            freq: scale_slot,
            out,
        });
    }
    Ok(out)
}

fn build_noise(kind: &'static str) -> impl Fn(&mut Builder, &Args) -> Result<usize, BuildError> {
    move |b, a| {
        let seed = a.seed();
        let make4: Make<4> = &|f, per| Ok(Box::new(basis::<4>(kind, a, seed, f, per)?));
        sampled(
            b,
            a,
            &|f, per| Ok(Box::new(basis::<2>(kind, a, seed, f, per)?)),
            &|f, per| Ok(Box::new(basis::<3>(kind, a, seed, f, per)?)),
            (kind != "white_table").then_some(make4),
        )
    }
}

pub(crate) const PERIOD: ParamSpec = p::int(
    "period",
    0,
    1 << 30,
    0,
    "lattice period in cells on every axis (0: none); the field repeats every period / frequency domain units",
);
/// The `dims` key of the noise and fractal nodes.
pub const DIMS: ParamSpec = p::int(
    "dims",
    2,
    4,
    2,
    "2 samples (x, y); 3 samples the solid noise at (x, y, z); 4 samples the 4D noise at (x, y, z, w) (implied by `w`)",
);
/// The `w` key of the noise and fractal nodes: the fourth coordinate.
pub const W: ParamSpec = ParamSpec {
    name: "w",
    kind: ParamKind::Number {
        range: W_RANGE,
        varying: true,
    },
    default: DefaultValue::Absent,
    doc: "the fourth coordinate (dims = 4, implied): a number, a scalar node, or \"time\" (the bake's --time; under --loop a circle through (z, w)); absent: 0",
};
/// The constants `w` accepts (the lattice wraps beyond, so the noise stays
/// defined, but f64 keeps cell detail only up to about 1e9 cells).
const W_RANGE: proctex::Range = proctex::Range::closed(-1e12, 1e12);
pub(crate) const VALUE_AMPLITUDE: ParamSpec = p::cnum("value_amplitude", PerlinParams::<2>::VALUE_AMPLITUDE,
    0.0,
    "perlin basis: scale a of the node values d in [-a, a]; 0 is classic gradient noise (zero at the nodes)",
);
pub(crate) const INTERP: ParamSpec = p::choice(
    "interp",
    INTERPS,
    "quintic",
    "value basis: the separable interpolation kernel",
);

macro_rules! noise_spec {
    ($name:literal, $summary:literal, [$($extra:expr),*]) => {
        NodeSpec {
            name: $name,
            category: "noise",
            summary: $summary,
            output: ValueType::Scalar,
            params: &[p::DOMAIN, p::FREQUENCY, p::SEED, DIMS, W, PERIOD, $($extra),*],
            tiling: Tiling::Variant,
            build: |b, a| build_noise($name)(b, a),
        }
    };
}

/// The lattice noise node types.
pub const SPECS: &[NodeSpec] = &[
    noise_spec!("white", "white noise from the integer lattice hash: one uncorrelated value per cell, in [-1, 1]", []),
    noise_spec!(
        "white_table",
        "the lecture's table white noise (RandomTab, Indx/Indy, LOWBITS, HASH), in [-1, 1]; repeats every 256 cells",
        []
    ),
    noise_spec!("value", "lattice value noise: random node values interpolated by `interp`, in [-1, 1]", [INTERP]),
    noise_spec!(
        "perlin",
        "the lecture's Perlin noise: unit gradients plus node values d (value_amplitude), normalised to [-1, 1]",
        [VALUE_AMPLITUDE]
    ),
    noise_spec!("improved", "improved Perlin noise (Perlin 2002: quintic fade, 12 edge gradients), in [-1, 1]", []),
];
