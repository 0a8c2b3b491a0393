//! Sparse-convolution noise nodes (lecture 8.5): Lewis sparse convolution
//! noise and Gabor noise, both sums of kernels at random impulses
//! ([`proctex::noise::sparse`], [`proctex::noise::gabor`]).
//!
//! Both sample their `domain` (default: the image coordinates) directly:
//! their scale is set by the filter (`radius`, or Gabor's `frequency` and
//! `bandwidth`), not by a lattice frequency. Under `--tileable` the impulse
//! grid gets the period `extent / cell side` (cell side `radius` for sparse
//! noise, `sqrt(2) / bandwidth` for Gabor noise), which must be a whole
//! number of cells.

use super::field::sample;
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, ParamSpec, Tiling, ValueType};
use glam::{DVec2, DVec3};
use proctex::noise::gabor::{GaborNoise2, GaborOrientation, GaborParams};
use proctex::noise::sparse::{KernelEval, RadialKernel, SparseNoise2, SparseNoise3, SparseParams};
use proctex::Period;
use proctex::Range;

/// The filter profile names accepted by `sparse`.
pub const KERNELS: &[&str] = &["bump2", "bump3", "gaussian"];

fn kernel(s: &str) -> RadialKernel {
    match s {
        "bump2" => RadialKernel::Bump2,
        "gaussian" => RadialKernel::Gaussian,
        _ => RadialKernel::Bump3,
    }
}

/// The impulse-grid period under `--tileable` for cells of side `cell`
/// (`Period::NONE` otherwise), or the fixed `period` parameter.
fn grid_period(b: &Builder, a: &Args, pts: usize, cell: f64) -> Result<Period<2>, BuildError> {
    let fixed = u32::try_from(a.int("period")).unwrap_or(0);
    if !b.tiling() {
        return Ok(if fixed != 0 {
            Period::splat(fixed)
        } else {
            Period::NONE
        });
    }
    if fixed != 0 {
        return Err(BuildError::NotTileable("this node has a fixed `period`; remove it (--tileable chooses the period) or bake without --tileable".into()));
    }
    let ext = b.periodic_extent(pts)?;
    let mut out = [0u32; 2];
    for (k, e) in [ext.x, ext.y].into_iter().enumerate() {
        let cells = e / cell;
        let r = cells.round();
        if (cells - r).abs() > 1e-6 * r.max(1.0) || !(1.0..=f64::from(u32::MAX)).contains(&r) {
            return Err(BuildError::NotTileable(format!(
                "domain extent {e} / cell side {cell} = {cells} impulse cells is not a whole number; choose a cell side that makes it one"
            )));
        }
        out[k] = r as u32;
    }
    Ok(Period(out))
}

fn build_sparse(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let pts = a.slot("domain")?;
    let radius = a.constant("radius").unwrap_or(1.0);
    let per = grid_period(b, a, pts, f64::from(radius as f32))?;
    let base = |period: Period<2>| SparseParams::<2> {
        seed: a.seed(),
        density: a.constant("density").unwrap_or(10.0) as f32,
        radius: radius as f32,
        kernel: kernel(a.text("kernel")),
        eval: if a.text("eval") == "direct" {
            KernelEval::Direct
        } else {
            KernelEval::Table
        },
        period,
    };
    if a.int("dims") == 3 {
        let q = base(per);
        let field = SparseNoise3::new(SparseParams::<3> {
            seed: q.seed,
            density: q.density,
            radius: q.radius,
            kernel: q.kernel,
            eval: q.eval,
            period: Period([per.0[0], per.0[1], if b.tiling() { 0 } else { per.0[0] }]),
        })?;
        sample::<DVec3>(b, a, Box::new(field))
    } else {
        let field = SparseNoise2::new(base(per))?;
        sample::<DVec2>(b, a, Box::new(field))
    }
}

fn build_gabor(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let pts = a.slot("domain")?;
    let mut params = GaborParams {
        seed: a.seed(),
        frequency: a.constant("frequency").unwrap_or(4.0) as f32,
        bandwidth: a.constant("bandwidth").unwrap_or(2.0) as f32,
        orientation: if a.text("orientation") == "fixed" {
            GaborOrientation::Fixed(a.constant("angle").unwrap_or(0.0) as f32)
        } else {
            GaborOrientation::Isotropic
        },
        density: a.constant("density").unwrap_or(16.0) as f32,
        period: Period::NONE,
    };
    params.period = grid_period(b, a, pts, f64::from(params.radius()))?;
    let field = GaborNoise2::new(params)?;
    sample::<DVec2>(b, a, Box::new(field))
}

const PERIOD: ParamSpec = p::int(
    "period",
    0,
    1 << 30,
    0,
    "impulse-grid period in cells on every axis (0: none); the field repeats every period x cell side domain units",
);

/// The sparse and Gabor noise node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "sparse",
        category: "spectral",
        summary: "Lewis sparse convolution noise: random impulses convolved with a radial filter, mean 0, standard deviation 1/3",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::SEED,
            p::int(
                "dims",
                2,
                3,
                2,
                "2 samples (x, y); 3 samples the solid noise at (x, y, z)",
            ),
            PERIOD,
            p::cnum("density", SparseParams::<2>::DENSITY,
                10.0,
                "mean impulses per filter area (disc, or ball in 3D, of radius `radius`); 10 is the lecture's quality threshold",
            ),
            p::cnum("radius", SparseParams::<2>::RADIUS,
                1.0,
                "filter radius R in domain units, also the impulse cell side",
            ),
            p::choice(
                "kernel",
                KERNELS,
                "bump3",
                "filter profile of s = (d/R)^2: bump2 (1-s)^2 (C1), bump3 (1-s)^3 (C2), gaussian exp(-4s)(1-s)^2 (C1)",
            ),
            p::choice(
                "eval",
                &["table", "direct"],
                "table",
                "filter evaluation: a 1024-interval table (error < 5e-6) or the formula",
            ),
        ],
        tiling: Tiling::Variant,
        build: build_sparse,
    },
    NodeSpec {
        name: "gabor",
        category: "spectral",
        summary: "Gabor noise: sparse convolution with Gabor kernels; a band-limited spectrum (ring or two bumps at `frequency`), standard deviation 1/3",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::SEED,
            PERIOD,
            p::cnum("frequency", Range::closed(0.0, 1e8),
                4.0,
                "peak frequency F0 in cycles per domain unit (at most 100 x bandwidth)",
            ),
            p::cnum("bandwidth", GaborParams::BANDWIDTH,
                2.0,
                "bandwidth a (inverse Gaussian width) in cycles per unit; the kernel radius is sqrt(2)/a",
            ),
            p::choice(
                "orientation",
                &["isotropic", "fixed"],
                "isotropic",
                "isotropic: each impulse draws its own direction; fixed: every kernel oscillates along `angle`",
            ),
            p::cnum("angle", GaborParams::ORIENTATION,
                0.0,
                "fixed orientation only: direction in radians, counter-clockwise from +x",
            ),
            p::cnum("density", GaborParams::DENSITY,
                16.0,
                "mean impulses per kernel disc",
            ),
        ],
        tiling: Tiling::Variant,
        build: build_gabor,
    },
];
