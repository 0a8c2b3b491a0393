//! Simplex-lattice noise nodes: `simplex` (Perlin 2001 / Gustavson),
//! `opensimplex2` and `opensimplex2s` (K.jpg's OpenSimplex2, fast and
//! smooth), and the same three as fractal bases (`basis = "simplex"`, ...).
//!
//! Three node types rather than one with a `variant` key: they are three
//! well-known noises with their own names in every other tool (FastNoise2's
//! Simplex / OpenSimplex2 / SuperSimplex), and a separate type gives each
//! its own summary and range line in `proctex nodes`.
//!
//! `--tileable`: the simplex lattice maps to itself under an axis-aligned
//! translation only in 3D, and only by multiples of 3 lattice units. So
//! `dims = 2` is never tileable (an error naming the node), and `dims = 3`
//! is tileable when `frequency x image extent` is a multiple of 3.

use super::noise::{sampled, Basis};
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, ParamSpec, Tiling, ValueType};
use proctex::noise::opensimplex2::{OpenSimplex2, OpenSimplex2S};
use proctex::noise::simplex::{Simplex, SimplexParams};
use proctex::noise::NoiseError;
use proctex::{Period, Seed};

/// The basis names of the simplex-lattice noises (fractal `basis` values).
pub const BASES: &[&str] = &["simplex", "opensimplex2", "opensimplex2s"];

/// Turns a lattice-period refusal into the error a user can act on: at the
/// `period` key when the node fixed one, else a `--tileable` refusal.
fn period_error(e: NoiseError, fixed: bool) -> BuildError {
    match e {
        NoiseError::Period { noise, reason } => {
            let msg = format!("{noise} {reason}");
            if fixed {
                BuildError::Invalid(msg).at("period")
            } else {
                BuildError::NotTileable(format!(
                    "{msg}; bake without --tileable, or use dims = 3 with frequency x extent a multiple of 3"
                ))
            }
        }
        e => e.into(),
    }
}

/// The simplex-lattice basis `kind` (one of [`BASES`]) with `seed`,
/// `frequency` and `period`; `fixed` says the period came from the
/// node's `period` key.
pub(crate) fn basis<const D: usize>(
    kind: &str,
    seed: Seed,
    frequency: f64,
    period: Period<D>,
    fixed: bool,
) -> Result<Basis<D>, BuildError> {
    let p = SimplexParams {
        seed,
        frequency,
        period,
    };
    let r = match kind {
        "simplex" => Simplex::new(p).map(Basis::Simplex),
        "opensimplex2" => OpenSimplex2::new(p).map(Basis::OpenSimplex2),
        _ => OpenSimplex2S::new(p).map(Basis::OpenSimplex2S),
    };
    r.map_err(|e| period_error(e, fixed))
}

fn build(kind: &'static str) -> impl Fn(&mut Builder, &Args) -> Result<usize, BuildError> {
    move |b, a| {
        let seed = a.seed();
        let fixed = a.int("period") != 0;
        sampled(
            b,
            a,
            &|f, per| Ok(Box::new(basis::<2>(kind, seed, f, per, fixed)?)),
            &|f, per| Ok(Box::new(basis::<3>(kind, seed, f, per, fixed)?)),
            Some(&|f, per| Ok(Box::new(basis::<4>(kind, seed, f, per, fixed)?))),
        )
    }
}

const PERIOD: ParamSpec = p::int(
    "period",
    0,
    1 << 30,
    0,
    "dims = 3 only: lattice period in lattice units on every axis, a multiple of 3 (0: none); 2D and 4D simplex lattices have no period",
);

macro_rules! spec {
    ($name:literal, $summary:literal) => {
        NodeSpec {
            name: $name,
            category: "noise",
            summary: $summary,
            output: ValueType::Scalar,
            params: &[
                p::DOMAIN,
                p::FREQUENCY,
                p::SEED,
                super::noise::DIMS,
                super::noise::W,
                PERIOD,
            ],
            tiling: Tiling::Variant,
            build: |b, a| build($name)(b, a),
        }
    };
}

/// The simplex-lattice noise node types.
pub const SPECS: &[NodeSpec] = &[
    spec!(
        "simplex",
        "simplex noise (Perlin 2001, Gustavson): D + 1 vertices, falloff (1/2 - r^2)^4, 8 / 12 edge gradients, in [-1, 1]; --tileable only with dims = 3"
    ),
    spec!(
        "opensimplex2",
        "OpenSimplex2 (K.jpg, fast): the simplex lattice with the reference's radii and 24 / 48 gradients, in [-1, 1]; --tileable only with dims = 3"
    ),
    spec!(
        "opensimplex2s",
        "OpenSimplex2S / SuperSimplex (K.jpg, smooth): larger falloff radius, smoother and more isotropic, in [-1, 1]; --tileable only with dims = 3"
    ),
];

#[cfg(test)]
mod tests {
    use crate::bake::Bake;
    use crate::{ErrorKind, Graph, GraphError, Options, Program};
    use glam::DVec2;
    use proctex::raster::Frame;
    use proctex::Seed;

    fn compile(body: &str, tile: bool) -> Result<Program, GraphError> {
        let src = format!("version = 1\noutput = \"h\"\n[nodes.h]\n{body}\n");
        let g = Graph::parse("t.toml", &src, &[])?;
        Program::compile(
            &g,
            None,
            Options {
                seed: Seed(3),
                tile: tile.then_some(DVec2::splat(1.0)),
            },
        )
    }

    fn message(r: Result<Program, GraphError>, kind: ErrorKind) -> String {
        let e = r.err().expect("must fail");
        assert!(e.has(kind), "{}", e.plain());
        e.problems[0].message.clone()
    }

    #[test]
    fn tileable_2d_is_refused_naming_the_node() {
        for ty in ["simplex", "opensimplex2", "opensimplex2s"] {
            let m = message(
                compile(&format!("type = \"{ty}\"\nfrequency = 3"), true),
                ErrorKind::NotTileable,
            );
            assert!(
                m.contains(&format!("`h` ({ty})")) && m.contains("no periodic variant"),
                "{m}"
            );
            let m = message(
                compile(
                    &format!("type = \"fbm\"\nbasis = \"{ty}\"\nfrequency = 3"),
                    true,
                ),
                ErrorKind::NotTileable,
            );
            assert!(
                m.contains("`h` (fbm)") && m.contains("no periodic variant"),
                "{m}"
            );
            // Without --tileable the same nodes build.
            compile(&format!("type = \"{ty}\"\nfrequency = 3"), false).unwrap();
        }
    }

    #[test]
    fn tileable_3d_needs_a_multiple_of_3_and_then_tiles() {
        let m = message(
            compile("type = \"simplex\"\ndims = 3\nfrequency = 2", true),
            ErrorKind::NotTileable,
        );
        assert!(m.contains("multiples of 3"), "{m}");
        for ty in ["simplex", "opensimplex2", "opensimplex2s"] {
            let p = compile(&format!("type = \"{ty}\"\ndims = 3\nfrequency = 6"), true).unwrap();
            let n = 48;
            let fr = Frame::of_image(1.0, n, n);
            let a = Bake::new(&p, n, n, fr).image_scalar();
            let shifted = Frame {
                origin: DVec2::new(1.0, -2.0),
                size: fr.size,
            };
            let b = Bake::new(&p, n, n, shifted).image_scalar();
            assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5), "{ty}");
            assert!(a.iter().any(|&x| x.abs() > 0.2), "{ty}: flat");
        }
    }

    #[test]
    fn a_fixed_period_is_checked_at_its_key() {
        let m = message(
            compile("type = \"simplex\"\nperiod = 6", false),
            ErrorKind::Build,
        );
        assert!(
            m.contains("period") && m.contains("no periodic variant"),
            "{m}"
        );
        let m = message(
            compile("type = \"opensimplex2\"\ndims = 3\nperiod = 4", false),
            ErrorKind::Build,
        );
        assert!(m.contains("multiples of 3"), "{m}");
        compile("type = \"opensimplex2\"\ndims = 3\nperiod = 9", false).unwrap();
    }
}
