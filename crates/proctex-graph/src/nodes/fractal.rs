//! Fractal nodes (lecture 8.6 and 1): stochastic sums of any lattice or
//! simplex basis over octaves (`fbm`, `turbulence`, `ridged`, `ping_pong`,
//! [`proctex::fractal::Fractal`]), and the deterministic escape-time sets
//! (`mandelbrot`, `julia`, [`proctex::fractal::escape`]).
//!
//! The sums sample their `domain` like the noise nodes (`nodes/noise.rs`:
//! `frequency`, `dims`, `w`, `period`, the basis names); under `--tileable`
//! a whole-number lacunarity lets every octave share the period. The
//! escape-time sets colour smooth iteration counts through a ramp
//! (`nodes/solid.rs`'s `stops`, `space`, `interpolation`) and are never
//! periodic.

use super::field::sample_color;
use super::noise::{basis, sampled, BASES, DIMS, INTERP, PERIOD, VALUE_AMPLITUDE, W};
use super::solid::{ramp, INTERPOLATION, SPACE, STOPS};
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::DVec2;
use proctex::fractal::escape::{classic_palette, EscapeColor, EscapeParams, Julia, Mandelbrot};
use proctex::fractal::{Fractal, FractalKind, FractalParams, Offsets};
use proctex::noise::perlin::PerlinParams;
use proctex::Range;

fn fractal_params(kind: FractalKind, a: &Args, frequency: f64) -> FractalParams {
    let mut fp = FractalParams::new(kind, a.int("octaves") as u32);
    fp.frequency = frequency;
    fp.lacunarity = a.constant("lacunarity").unwrap_or(2.0);
    fp.gain = a.constant("gain").unwrap_or(0.5) as f32;
    fp.offsets = if a.flag("offsets") {
        Offsets::Random
    } else {
        Offsets::Zero
    };
    if let Some(o) = a.constant("ridge_offset") {
        fp.ridge_offset = o as f32;
    }
    if let Some(w) = a.constant("ridge_weight") {
        fp.ridge_weight = w as f32;
    }
    if let Some(s) = a.constant("ping_pong_strength") {
        fp.ping_pong_strength = s as f32;
    }
    fp
}

fn build_fractal(kind: FractalKind) -> impl Fn(&mut Builder, &Args) -> Result<usize, BuildError> {
    move |b, a| {
        let seed = a.seed();
        let lac = a.constant("lacunarity").unwrap_or(2.0);
        if b.tiling() && lac.fract() != 0.0 {
            return Err(BuildError::NotTileable(format!(
                "lacunarity {lac} is not a whole number, so the octaves cannot share a period"
            )));
        }
        let name = a.text("basis").to_owned();
        sampled(
            b,
            a,
            &|f, per| {
                Ok(Box::new(Fractal::new(
                    basis::<2>(&name, a, seed, 1.0, per)?,
                    seed,
                    fractal_params(kind, a, f),
                )?))
            },
            &|f, per| {
                Ok(Box::new(Fractal::new(
                    basis::<3>(&name, a, seed, 1.0, per)?,
                    seed,
                    fractal_params(kind, a, f),
                )?))
            },
            Some(&|f, per| {
                let base = basis::<4>(&name, a, seed, 1.0, per).map_err(|e| e.at("basis"))?;
                Ok(Box::new(Fractal::new(
                    base,
                    seed,
                    fractal_params(kind, a, f),
                )?))
            }),
        )
    }
}

/// The ridged sum's `value_amplitude`: 0.5 by default, not 0. Ridges sit
/// on the zero set of the basis, and classic gradient noise (no node
/// values) has its lowest variance along the lattice lines, where the
/// corner functions vanish: on an edge whose two gradients are nearly
/// perpendicular to it the zero set hugs the edge for a whole cell, a
/// straight, lattice-aligned crease in a normal map. Node values lift the
/// lattice lines off zero and the ridges curve (tests/creases.rs).
const RIDGED_VALUE_AMPLITUDE: ParamSpec = p::cnum("value_amplitude", PerlinParams::<2>::VALUE_AMPLITUDE,
    0.5,
    "perlin basis: scale a of the node values d in [-a, a]; the default 0.5 keeps ridges off the lattice lines (0 is classic gradient noise, whose ridges show straight lattice-aligned creases)",
);

macro_rules! fractal_spec {
    ($name:literal, $summary:literal, $kind:expr) => {
        fractal_spec!($name, $summary, $kind, VALUE_AMPLITUDE)
    };
    ($name:literal, $summary:literal, $kind:expr, $va:expr) => {
        NodeSpec {
            name: $name,
            category: "fractal",
            summary: $summary,
            output: ValueType::Scalar,
            params: &[
                p::DOMAIN,
                p::FREQUENCY,
                p::SEED,
                DIMS,
                W,
                PERIOD,
                p::choice("basis", BASES, "perlin", "the noise summed over octaves"),
                p::int_in(
                    "octaves",
                    FractalParams::OCTAVES,
                    FractalParams::DEFAULT.octaves as i64,
                    "number of octaves",
                ),
                p::cnum(
                    "lacunarity",
                    FractalParams::LACUNARITY,
                    FractalParams::DEFAULT.lacunarity,
                    "frequency ratio F between octaves (whole numbers keep --tileable possible)",
                ),
                p::cnum(
                    "gain",
                    FractalParams::GAIN,
                    FractalParams::DEFAULT.gain as f64,
                    "amplitude ratio 1/A between octaves (0.5: classic 1/f)",
                ),
                p::flag(
                    "offsets",
                    true,
                    "pseudo-random per-octave shifts (hide the lattice alignment)",
                ),
                p::cnum(
                    "ridge_offset",
                    FractalParams::RIDGE_OFFSET,
                    FractalParams::DEFAULT.ridge_offset as f64,
                    "ridged only: o in max(o - |n|, 0); about 0.7 for Perlin noise",
                ),
                p::cnum(
                    "ridge_weight",
                    FractalParams::RIDGE_WEIGHT,
                    FractalParams::DEFAULT.ridge_weight as f64,
                    "ridged only: Musgrave's signal feedback gain",
                ),
                p::cnum(
                    "ping_pong_strength",
                    FractalParams::PING_PONG_STRENGTH,
                    FractalParams::DEFAULT.ping_pong_strength as f64,
                    "ping_pong only: s in the fold of (n + 1) s; larger gives more bands",
                ),
                $va,
                INTERP,
            ],
            tiling: Tiling::Variant,
            build: |b, a| build_fractal($kind)(b, a),
        }
    };
}

/// The fractal-sum node types.
pub const SPECS: &[NodeSpec] = &[
    fractal_spec!(
        "fbm",
        "fractional Brownian motion: signed sum of octaves, in [-1, 1]",
        FractalKind::Fbm
    ),
    fractal_spec!(
        "turbulence",
        "Perlin's turbulence: sum of |noise| over octaves, in [0, 1]",
        FractalKind::Turbulence
    ),
    fractal_spec!(
        "ridged",
        "Musgrave's ridged multifractal, in [0, 1]",
        FractalKind::Ridged,
        RIDGED_VALUE_AMPLITUDE
    ),
    fractal_spec!(
        "ping_pong",
        "FastNoise2's ping-pong fractal: each octave's (n + 1) * strength folded into [0, 1] by a triangle wave, summed, in [-1, 1]",
        FractalKind::PingPong
    ),
];

fn escape_params(a: &Args) -> Result<EscapeParams, BuildError> {
    let c = a.vec3("center");
    Ok(EscapeParams {
        max_iter: a.int("max_iter") as u32,
        bailout: a.num("bailout")?,
        plane_from_domain: EscapeParams::unit_square_view(DVec2::new(c.x, c.y), a.num("span")?),
    })
}

fn build_mandelbrot(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("an escape-time fractal is not periodic")?;
    let set = Mandelbrot::new(escape_params(a)?)?;
    let interior = a.vec3("interior").as_vec3();
    let c = EscapeColor::new(set, ramp(a, classic_palette)?, interior, a.num("cycle")?)?;
    sample_color::<DVec2>(b, a, Box::new(c))
}

fn build_julia(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    b.not_tileable("an escape-time fractal is not periodic")?;
    let k = a.vec3("c");
    let set = Julia::new(DVec2::new(k.x, k.y), escape_params(a)?)?;
    let interior = a.vec3("interior").as_vec3();
    let c = EscapeColor::new(set, ramp(a, classic_palette)?, interior, a.num("cycle")?)?;
    sample_color::<DVec2>(b, a, Box::new(c))
}

const INTERIOR: ParamSpec = ParamSpec {
    name: "interior",
    kind: ParamKind::Vec3,
    default: DefaultValue::Vec3([0.0; 3]),
    doc: "linear colour of points that never escape",
};

macro_rules! escape_common {
    () => {
        [
            p::int_in(
                "max_iter",
                EscapeParams::MAX_ITER,
                EscapeParams::DEFAULT.max_iter as i64,
                "iteration limit",
            ),
            p::cnum(
                "bailout",
                EscapeParams::BAILOUT,
                256.0,
                "escape radius (256 gives smooth colouring)",
            ),
            p::cnum(
                "span",
                Range::closed(1e-300, 1e300),
                3.0,
                "side of the complex-plane square shown by the unit square of the domain",
            ),
            p::cnum(
                "cycle",
                EscapeParams::CYCLE,
                32.0,
                "iterations per ramp cycle",
            ),
            STOPS,
            SPACE,
            INTERPOLATION,
            p::flag("periodic", true, "repeat the ramp every `cycle` iterations"),
        ]
    };
}

const MANDEL_PARAMS: &[ParamSpec] = &{
    let e = escape_common!();
    [
        p::DOMAIN,
        p::vec3(
            "center",
            [-0.6, 0.0, 0.0],
            "centre of the view in the complex plane [re, im, 0]",
        ),
        e[0],
        e[1],
        e[2],
        e[3],
        e[4],
        e[5],
        e[6],
        e[7],
        INTERIOR,
    ]
};
const JULIA_PARAMS: &[ParamSpec] = &{
    let e = escape_common!();
    [
        p::DOMAIN,
        p::vec3(
            "center",
            [0.0, 0.0, 0.0],
            "centre of the view in the complex plane [re, im, 0]",
        ),
        p::vec3("c", [-0.8, 0.156, 0.0], "the Julia constant [re, im, 0]"),
        ParamSpec {
            name: "span",
            kind: ParamKind::Number {
                range: Range::closed(1e-300, 1e300),
                varying: false,
            },
            default: DefaultValue::Num(3.2),
            doc: "side of the complex-plane square shown by the unit square of the domain",
        },
        e[0],
        e[1],
        e[3],
        e[4],
        e[5],
        e[6],
        e[7],
        INTERIOR,
    ]
};

/// The escape-time fractal node types.
pub const ESCAPE_SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "mandelbrot",
        category: "fractal",
        summary: "the Mandelbrot set with smooth escape-time colouring (the unit square of the domain shows `span` of the plane)",
        output: ValueType::Color,
        params: MANDEL_PARAMS,
        tiling: Tiling::Never,
        build: build_mandelbrot,
    },
    NodeSpec {
        name: "julia",
        category: "fractal",
        summary: "a Julia set with smooth escape-time colouring",
        output: ValueType::Color,
        params: JULIA_PARAMS,
        tiling: Tiling::Never,
        build: build_julia,
    },
];
