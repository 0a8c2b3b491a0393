//! The `erosion` table node: a height input evaluated on a `size x size`
//! grid over the domain square `[0, extent)^2`, eroded by
//! [`proctex::erosion`] (hydraulic drops, then thermal sweeps) once at
//! compile time with a progress bar, cached for every evaluation variant,
//! then sampled bicubically (Keys, `a = -0.5`) at the domain point.
//!
//! Grid texel `(i, j)` holds the height at `((i + 0.5), (j + 0.5)) extent /
//! size` (the file's `z`, time 0), so the table's texel centres are the
//! bake's pixel centres when `size` equals the image side. Under
//! `--tileable` the grid is periodic (drops and sweeps wrap), the input
//! must tile and `extent` must equal the (square) tile, and the table
//! repeats; otherwise the grid has edges and the table clamps outside the
//! square. The output is in the input's height units (not normalised), so
//! the node replaces the height it erodes; its gradient is the table's
//! analytic one.
//!
//! The talus angle is converted to a height step per texel with `scale`
//! (domain units per unit of height): `tan(angle) x (extent / size) /
//! scale`. Like a reaction-diffusion run, the result depends on `size`
//! (drops travel texels); it is a function of position in the domain at a
//! given `size`.

use crate::compile::{Args, Builder, Op, Program, Rows};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, ParamSpec, Tiling, ValueType};
use glam::{DVec2, DVec3, Vec2};
use proctex::erosion::Erosion;
use proctex::table::{Filter, TableTexture, Texture, Wrap, WrapMode};
use proctex::Range;
use rayon::prelude::*;
use std::sync::Arc;

/// Samples the eroded table at `domain / extent`.
struct SampleEroded {
    table: Arc<TableTexture>,
    pts: usize,
    out: usize,
    inv: f64,
}

impl Op for SampleEroded {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        for (o, q) in o.iter_mut().zip(&r.p[self.pts]) {
            *o = self
                .table
                .sample(DVec2::new(q.x * self.inv, q.y * self.inv))
                .x;
        }
        r.s[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        let mut g = r.take_sg(self.out);
        let inv = self.inv as f32;
        for ((o, g), (q, j)) in o
            .iter_mut()
            .zip(g.iter_mut())
            .zip(r.p[self.pts].iter().zip(&r.pj[self.pts]))
        {
            let t = self
                .table
                .sample_grad(DVec2::new(q.x * self.inv, q.y * self.inv));
            *o = t.value.x;
            let (du, dv) = (t.dx.x * inv, t.dy.x * inv);
            *g = Vec2::new(
                du * j[0].x as f32 + dv * j[0].y as f32,
                du * j[1].x as f32 + dv * j[1].y as f32,
            );
        }
        r.s[self.out] = o;
        r.sg[self.out] = g;
    }
    fn analytic(&self) -> bool {
        true
    }
}

/// The library parameters of a node.
fn params(a: &Args, talus: f64) -> Erosion {
    let n = |k: &str| a.constant(k).unwrap_or(0.0);
    let u = |k: &str| u32::try_from(a.int(k)).unwrap_or(0);
    Erosion {
        droplets: u("droplets"),
        lifetime: u("lifetime"),
        inertia: n("inertia"),
        capacity: n("capacity"),
        deposition: n("deposition"),
        erosion: n("erosion"),
        evaporation: n("evaporation"),
        radius: u("radius"),
        gravity: Erosion::DEFAULT.gravity,
        thermal_iterations: u("thermal_iterations"),
        talus,
    }
}

/// The input heights at the grid's texel centres (in parallel; each point
/// is evaluated alone, so the grid does not depend on threads).
fn grid(prog: &Program, side: usize, extent: f64) -> Vec<f32> {
    let step = extent / side as f64;
    let pts: Vec<DVec3> = (0..side * side)
        .map(|i| {
            let (x, y) = ((i % side) as f64, (i / side) as f64);
            DVec3::new((x + 0.5) * step, (y + 0.5) * step, 0.0)
        })
        .collect();
    let mut h = vec![0.0f32; pts.len()];
    pts.par_chunks(4096)
        .zip(h.par_chunks_mut(4096))
        .for_each(|(p, o)| prog.points_scalar(p, false, o));
    h
}

/// Runs `e` with a progress bar on stderr (see [`crate::progress`]).
fn with_progress(
    name: &str,
    e: &Erosion,
    h: &mut [f32],
    side: usize,
    periodic: bool,
    seed: proctex::Seed,
) -> Result<(), proctex::RangeError> {
    let bar = crate::progress::bar(name, e.work(), "drops + sweeps");
    let r = e.run(h, side, periodic, seed, &|d| bar.set_position(d));
    bar.finish_and_clear();
    r
}

fn build(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let pts = a.slot("domain")?;
    let side = usize::try_from(a.int("size")).unwrap_or(4);
    let extent = a.num("extent")?;
    let periodic = b.tiling();
    if let Some(t) = b.options().tile {
        let close = |v: f64| (v - extent).abs() <= 1e-9 * extent;
        if !close(t.x) || !close(t.y) {
            return Err(BuildError::NotTileable(format!(
                "the grid covers [0, {extent})^2 but the tile is [0, {}] x [0, {}]; set extent = {} (a square tile)",
                t.x, t.y, t.x
            ))
            .at("extent"));
        }
        b.periodic_extent(pts)?;
    }
    let talus =
        a.num("talus_angle")?.to_radians().tan() * (extent / side as f64) / a.num("scale")?;
    let e = params(a, talus);
    e.validate()?;
    let prog = b
        .input_field(a, "height", false)?
        .ok_or_else(|| BuildError::Invalid("`height` must name a scalar node".into()))?;
    let (seed, name) = (a.seed(), a.name().to_owned());
    let table = b.cached(|| -> Result<TableTexture, BuildError> {
        let mut h = grid(&prog, side, extent);
        with_progress(&name, &e, &mut h, side, periodic, seed)?;
        let wrap = if periodic { Wrap::Repeat } else { Wrap::Clamp };
        Ok(TableTexture::new(
            Texture::from_grey(side, side, h)?,
            Filter::Bicubic,
            WrapMode::uniform(wrap),
        ))
    })?;
    let out = b.scalar();
    b.push(SampleEroded {
        table,
        pts,
        out,
        inv: 1.0 / extent,
    });
    Ok(out)
}

const E: Erosion = Erosion::DEFAULT;

const fn fraction(name: &'static str, default: f64, doc: &'static str) -> ParamSpec {
    p::cnum(name, Erosion::FRACTION, default, doc)
}

/// The erosion node type.
pub const SPECS: &[NodeSpec] = &[NodeSpec {
    name: "erosion",
    category: "table",
    summary: "a height field eroded on a size x size grid over [0, extent)^2 (hydraulic drops, then thermal sweeps), computed once, sampled bicubically; periodic under --tileable",
    output: ValueType::Scalar,
    params: &[
        p::input("height", ValueType::Scalar, "the height to erode (a scalar node), sampled at the grid's texel centres"),
        ParamSpec {
            doc: "the points where the eroded table is read (divided by `extent`); default: the image coordinates",
            ..p::DOMAIN
        },
        p::SEED,
        p::int_in("size", Erosion::SIDE, 256, "grid side in texels (cost grows with size^2 x thermal_iterations and with droplets x lifetime)"),
        p::cnum("extent", Range::open_closed(0.0, 1e6), 1.0, "side of the domain square the grid covers, in domain units; under --tileable it must equal the tile"),
        p::cnum("scale", Range::open_closed(0.0, 1e9), 0.1, "domain units per unit of height (as for slope and ambient_occlusion), to turn the talus angle into a height step"),
        p::cnum("talus_angle", Range::closed(0.0, 89.0), 30.0, "degrees: steeper slopes crumble in the thermal sweeps"),
        p::int_in("thermal_iterations", Erosion::THERMAL_ITERATIONS, E.thermal_iterations as i64, "thermal sweeps (0: none)"),
        p::int_in("droplets", Erosion::DROPLETS, 50_000, "water drops (0: no hydraulic erosion; about one per texel for visible channels)"),
        p::int_in("lifetime", Erosion::LIFETIME, E.lifetime as i64, "steps (texels) a drop lives at most"),
        fraction("inertia", E.inertia, "how much a drop keeps its direction (0: follows the slope)"),
        p::cnum("capacity", Erosion::FACTOR, E.capacity, "sediment a drop can carry, per unit of slope, speed and water"),
        fraction("deposition", E.deposition, "fraction of excess sediment dropped per step"),
        fraction("erosion", E.erosion, "fraction of the free capacity eroded per step"),
        fraction("evaporation", E.evaporation, "fraction of water lost per step"),
        p::int_in("radius", Erosion::RADIUS, E.radius as i64, "erosion brush radius in texels"),
    ],
    tiling: Tiling::Variant,
    build,
}];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Graph, Options};

    const FBM: &str = "[nodes.h]\ntype = \"fbm\"\nfrequency = 3.0\noctaves = 5\n";

    fn compile(body: &str, tile: Option<f64>) -> Result<Program, crate::GraphError> {
        let g = Graph::parse(
            "e.toml",
            &format!("version = 1\noutput = \"o\"\n{FBM}{body}"),
            &[],
        )?;
        Program::compile(
            &g,
            None,
            Options {
                tile: tile.map(DVec2::splat),
                ..Options::default()
            },
        )
    }

    fn at(p: &Program, pts: &[DVec2]) -> Vec<f32> {
        let q: Vec<DVec3> = pts.iter().map(|p| p.extend(0.0)).collect();
        let mut out = vec![0.0; q.len()];
        p.points_scalar(&q, false, &mut out);
        out
    }

    const NODE: &str = "[nodes.o]\ntype = \"erosion\"\nheight = \"h\"\nsize = 32\ndroplets = 2000\nthermal_iterations = 5\nseed = 2\n";

    /// At the texel centres the node reads the library's eroded grid of
    /// the input's values there.
    #[test]
    fn texel_centres_hold_the_library_grid() {
        let p = compile(NODE, None).unwrap();
        let h = compile("[nodes.o]\ntype = \"constant\"\nvalue = \"h\"\n", None).unwrap();
        let n = 32;
        let centres: Vec<DVec2> = (0..n * n)
            .map(|i| {
                DVec2::new(
                    (0.5 + (i % n) as f64) / n as f64,
                    (0.5 + (i / n) as f64) / n as f64,
                )
            })
            .collect();
        let mut want = at(&h, &centres);
        let e = Erosion {
            droplets: 2000,
            thermal_iterations: 5,
            talus: 30f64.to_radians().tan() / 32.0 / 0.1,
            ..Erosion::DEFAULT
        };
        e.run(&mut want, n, false, proctex::Seed(2), &|_| {})
            .unwrap();
        let got = at(&p, &centres);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!((g - w).abs() < 1e-6, "{i}: {g} vs {w}");
        }
        assert_ne!(got, at(&h, &centres), "nothing eroded");
    }

    #[test]
    fn tileable_erosion_tiles_and_rows_equal_points() {
        let p = compile(NODE, Some(1.0)).unwrap();
        let pts: Vec<DVec2> = (0..200)
            .map(|i| DVec2::new(f64::from(i) * 0.0371 % 1.0, f64::from(i) * 0.0173 % 1.0))
            .collect();
        let base = at(&p, &pts);
        for s in [DVec2::X, DVec2::new(-1.0, 2.0)] {
            let moved: Vec<DVec2> = pts.iter().map(|q| *q + s).collect();
            for (a, b) in base.iter().zip(at(&p, &moved)) {
                assert!((a - b).abs() < 1e-5, "{a} vs {b}");
            }
        }
        let n = 50;
        let mut r = p.scratch(n);
        let mut row = vec![0.0; n];
        p.row_scalar(&mut r, 0.01, 0.02, 0.37, &mut row);
        let q: Vec<DVec2> = (0..n)
            .map(|i| DVec2::new(0.01 + i as f64 * 0.02, 0.37))
            .collect();
        for (a, b) in row.iter().zip(q.iter().map(|q| at(&p, &[*q])[0])) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        // Deterministic across compilations; the seed matters.
        assert_eq!(base, at(&compile(NODE, Some(1.0)).unwrap(), &pts));
        let other = compile(&NODE.replace("seed = 2", "seed = 3"), Some(1.0)).unwrap();
        assert_ne!(base, at(&other, &pts));
    }

    #[test]
    fn bad_parameters_and_tiles_are_named() {
        let e = compile(&format!("{NODE}extent = 2.0\n"), Some(1.0))
            .err()
            .unwrap()
            .plain();
        assert!(e.contains("extent") && e.contains("tile"), "{e}");
        let e = compile(&format!("{NODE}inertia = 2.0\n"), None)
            .err()
            .unwrap()
            .plain();
        assert!(e.contains("inertia") && e.contains("[0, 1]"), "{e}");
        let e = compile(&NODE.replace("size = 32", "size = 2"), None)
            .err()
            .unwrap()
            .plain();
        assert!(e.contains("size") && e.contains("4096"), "{e}");
    }

    /// A normal map of the eroded height uses the table's analytic
    /// gradient, which agrees with a central difference of the map.
    #[test]
    fn gradients_are_analytic_and_match_differences() {
        let g = Graph::parse(
            "e.toml",
            &format!("version = 1\n[output]\nn = \"n\"\no = \"o\"\n{FBM}{NODE}[nodes.n]\ntype = \"normal_map\"\nheight = \"o\"\n"),
            &[],
        )
        .unwrap();
        let nm = Program::compile(&g, Some("n"), Options::default()).unwrap();
        let h = Program::compile(&g, Some("o"), Options::default()).unwrap();
        let e = 1e-4;
        let mut tilted = 0;
        for k in 0..40 {
            let q = DVec2::new(0.05 + 0.022 * f64::from(k), 0.9 - 0.019 * f64::from(k));
            let f = |d: DVec2| f64::from(at(&h, &[q + d])[0]);
            let gx = (f(DVec2::X * e) - f(-DVec2::X * e)) / (2.0 * e);
            let gy = (f(DVec2::Y * e) - f(-DVec2::Y * e)) / (2.0 * e);
            let want = glam::Vec3::new(-gx as f32, gy as f32, 1.0).normalize() * 0.5
                + glam::Vec3::splat(0.5);
            let mut out = [glam::Vec3::ZERO];
            nm.points_rgb(&[q.extend(0.0)], false, &mut out);
            assert!(
                (out[0] - want).abs().max_element() < 2e-3,
                "{q}: {} vs {want}",
                out[0]
            );
            tilted += usize::from(gx.hypot(gy) > 0.05);
        }
        assert!(tilted > 30, "{tilted}");
    }
}
