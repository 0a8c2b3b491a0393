//! Pattern nodes (lecture 6): checkerboard, stripes, bricks. Values in
//! `[0, 1]` (1 inside a cell / stripe / brick).

use super::field::sample;
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, Tiling, ValueType};
use glam::{DVec2, DVec3};
use proctex::pattern::{Bricks, Checker, SquareWave, Stripes};
use proctex::Range;

/// Fails under `--tileable` unless the domain's extent is a whole number
/// of pattern periods on both axes.
fn check_period(b: &Builder, a: &Args, period: DVec2) -> Result<(), BuildError> {
    if !b.tiling() {
        return Ok(());
    }
    let ext = b
        .extent(a.slot("domain")?)
        .ok_or_else(|| BuildError::NotTileable("its domain is not periodic".into()))?;
    for (e, per) in [(ext.x, period.x), (ext.y, period.y)] {
        let n = e / per;
        if (n - n.round()).abs() > 1e-9 * n.abs().max(1.0) || n.round() < 1.0 {
            return Err(BuildError::NotTileable(format!(
                "the image extent {e} is not a whole number of pattern periods ({per})"
            )));
        }
    }
    Ok(())
}

fn build_checker(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let size = a.num("size")?;
    let c = Checker::new(size, a.num("edge")?)?;
    check_period(b, a, DVec2::splat(2.0 * size))?;
    if a.int("dims") == 3 {
        sample::<DVec3>(b, a, Box::new(c))
    } else {
        sample::<DVec2>(b, a, Box::new(c))
    }
}

fn build_stripes(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let dir = a.vec3("direction");
    let period = a.num("period")?;
    let s = Stripes::new(dir, period, a.num("duty")? as f32, a.num("edge")?)?
        .with_phase(a.num("phase")?);
    if b.tiling() {
        // Axis-aligned stripes tile when the extent holds whole periods.
        let ext = b.extent(a.slot("domain")?).unwrap_or(DVec2::ONE);
        let d = dir.normalize_or_zero();
        if d.y == 0.0 && d.z == 0.0 {
            check_period(b, a, DVec2::new(period, ext.y))?;
        } else if d.x == 0.0 && d.z == 0.0 {
            check_period(b, a, DVec2::new(ext.x, period))?;
        } else {
            return Err(BuildError::NotTileable(
                "only stripes along x or y can tile".into(),
            ));
        }
    }
    if a.int("dims") == 3 {
        sample::<DVec3>(b, a, Box::new(s))
    } else {
        sample::<DVec2>(b, a, Box::new(s))
    }
}

fn build_bricks(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let size = DVec2::new(a.num("width")?, a.num("height")?);
    let bricks = Bricks::new(size, a.num("mortar")?, a.num("row_offset")?, a.num("edge")?)?;
    check_period(b, a, DVec2::new(size.x, 2.0 * size.y))?;
    sample::<DVec2>(b, a, Box::new(bricks))
}

/// The pattern node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "checker",
        category: "pattern",
        summary: "checkerboard: 1 on cells where floor(x/size) + floor(y/size) (+ floor(z/size)) is even, else 0",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::cnum("size", Range::positive(), 1.0, "cell side in domain units"),
            p::cnum("edge", Checker::EDGE, 0.0, "smooth edge width as a fraction of a cell (0 = hard)"),
            p::int("dims", 2, 3, 2, "2: squares in the plane; 3: cubes in space"),
        ],
        tiling: Tiling::Variant,
        build: build_checker,
    },
    NodeSpec {
        name: "stripes",
        category: "pattern",
        summary: "regular stripes: a square wave along `direction`, 1 on the stripe, 0 between",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::vec3("direction", [1.0, 0.0, 0.0], "the wave direction (normalised)"),
            p::cnum("period", Range::positive(), 1.0, "stripe period in domain units"),
            p::cnum("duty", SquareWave::DUTY, 0.5, "fraction of a period covered by the stripe"),
            p::cnum("edge", Range::closed(0.0, 0.5), 0.0, "smooth edge width as a fraction of a period"),
            p::cnum("phase", Range::finite(), 0.0, "shift along the direction, in periods"),
            p::int("dims", 2, 3, 2, "2: uses (x, y); 3: uses (x, y, z)"),
        ],
        tiling: Tiling::Variant,
        build: build_stripes,
    },
    NodeSpec {
        name: "bricks",
        category: "pattern",
        summary: "running-bond bricks: 1 on a brick, 0 in the mortar joints",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::cnum("width", Range::positive(), 1.0, "brick width in domain units"),
            p::cnum("height", Range::positive(), 0.5, "brick height"),
            p::cnum("mortar", Range::closed(0.0, 1e9), 0.05, "joint width (less than both sides)"),
            p::cnum("row_offset", Bricks::ROW_OFFSET, 0.5, "row shift in brick widths (0.5: running bond)"),
            p::cnum("edge", Range::closed(0.0, 1e9), 0.0, "joint edge softness in domain units (at most `mortar`)"),
        ],
        tiling: Tiling::Variant,
        build: build_bricks,
    },
];
