//! The catalogue of built-in textures ("presets") that `proctex list`,
//! `proctex bake` and `proctex gallery` show.
//!
//! Every preset is a description file, `presets/NAME.toml`, embedded in the
//! binary: its `name`, `summary` and `scale` keys are the catalogue entry,
//! and building it compiles the file through [`proctex_graph`], so baking
//! the file `proctex show NAME` prints gives exactly the preset's pixels.
//! The catalogue order (that of `proctex list`) is the lecture's: patterns,
//! noises, fractal sums, solids, spectral noises, tables, reaction-diffusion,
//! then the material sets (`mat-*`: `albedo`, `height`, `normal`,
//! `roughness` and `ao` outputs, tileable).

#![warn(missing_docs)]

use glam::{DVec2, DVec3};
use proctex::{ColorField, Field, Seed};
use proctex_graph::{Graph, GraphError, Options, Program, Solid, ValueType};
use std::sync::OnceLock;

macro_rules! sources {
    ($($name:literal),* $(,)?) => {
        /// `(preset name, TOML source)`, in catalogue order.
        const SOURCES: &[(&str, &str)] = &[$(($name, include_str!(concat!("../presets/", $name, ".toml")))),*];
    };
}

sources!(
    "checker",
    "stripes",
    "bricks",
    "white-noise",
    "white-noise-table",
    "value-noise",
    "value-noise-bspline",
    "perlin",
    "perlin-value",
    "perlin-3d",
    "improved-perlin",
    "improved-perlin-3d",
    "simplex",
    "opensimplex2",
    "cellular",
    "cellular-f2-f1",
    "cracks",
    "cobblestone",
    "fbm",
    "turbulence",
    "ridged",
    "fbm-tileable",
    "terrace",
    "warp-nested",
    "fbm-loop",
    "mandelbrot",
    "julia",
    "clouds",
    "wood",
    "marble",
    "sparse-convolution",
    "sparse-convolution-tileable",
    "gabor",
    "gabor-anisotropic",
    "spectral",
    "spectral-band",
    "table-nearest",
    "table-bilinear",
    "table-bicubic",
    "table-bspline",
    "table-bspline-approx",
    "reaction-spots",
    "reaction-stripes",
    "reaction-labyrinth",
    "reaction-leopard",
    "mat-stone",
    "mat-cobblestone",
    "mat-cracked-earth",
    "mat-sand-dunes",
    "mat-bark",
    "mat-planks",
    "mat-rust",
    "mat-lava",
    "mat-moss",
    "mat-marble-tiles",
    "mat-terrain",
    "mat-clouds",
);

/// What building a preset takes.
#[derive(Clone, Copy, Debug, Default)]
pub struct BuildCtx {
    /// The seed (CLI `--seed`, default 0).
    pub seed: Seed,
}

/// Why a preset could not be found or built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PresetError {
    /// No preset has this name.
    #[error("unknown preset '{name}'{}", suggestion.as_ref().map(|s| format!(" (did you mean '{s}'?)")).unwrap_or_default())]
    Unknown {
        /// The requested name.
        name: String,
        /// The closest existing name, if any is close.
        suggestion: Option<String>,
    },
    /// The preset's description failed to compile.
    #[error("preset '{name}' does not build")]
    Build {
        /// The preset.
        name: String,
        /// The description's problems.
        #[source]
        source: Box<GraphError>,
    },
}

/// A built preset: its colour output and, when it has one, its scalar field.
pub struct Built {
    /// The colour texture (linear RGB).
    pub color: Box<dyn ColorField<DVec2>>,
    /// The first scalar output (noise value, height), when the description
    /// has one.
    pub scalar: Option<Box<dyn Field<DVec2>>>,
}

/// A preset built as a solid (3D) texture: evaluated at 3D points, so an
/// object looks carved from a block of it (lecture 3). See
/// [`Preset::instantiate_solid`].
pub struct BuiltSolid {
    /// The colour texture (linear RGB) at a 3D point.
    pub color: Box<dyn ColorField<DVec3>>,
    /// The first scalar output, when the description has one.
    pub scalar: Option<Box<dyn Field<DVec3>>>,
}

/// A built-in texture: a description file with its catalogue entry.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// Unique name, lowercase with dashes (`improved-perlin-3d`).
    pub name: &'static str,
    /// One-line description for `proctex list`.
    pub summary: &'static str,
    /// The image covers the domain square `[0, scale]^2` by default
    /// (CLI `--scale` overrides).
    pub scale: f64,
    /// The description file (TOML): what `proctex show` prints.
    pub source: &'static str,
}

/// The parsed catalogue, built on first use.
fn catalogue() -> &'static [Preset] {
    static CATALOGUE: OnceLock<Vec<Preset>> = OnceLock::new();
    CATALOGUE.get_or_init(|| {
        SOURCES
            .iter()
            .map(|&(name, source)| {
                let g = Graph::parse(&format!("{name}.toml"), source, &[])
                    .unwrap_or_else(|e| panic!("built-in preset {name}: {}", e.plain()));
                let summary = g.summary.unwrap_or_default();
                Preset {
                    name,
                    summary: Box::leak(summary.into_boxed_str()),
                    scale: g.scale,
                    source,
                }
            })
            .collect()
    })
}

/// Every preset, in catalogue order (the order of `proctex list`).
#[must_use]
pub fn all() -> Vec<Preset> {
    catalogue().to_vec()
}

/// The description file (TOML) of preset `name`: what `proctex show`
/// prints.
#[must_use]
pub fn source(name: &str) -> Option<&'static str> {
    SOURCES.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// Finds a preset by name.
///
/// # Errors
/// [`PresetError::Unknown`] with the closest name when there is a near miss.
pub fn find(name: &str) -> Result<Preset, PresetError> {
    let presets = catalogue();
    presets
        .iter()
        .find(|p| p.name == name)
        .copied()
        .ok_or_else(|| {
            let names: Vec<&str> = presets.iter().map(|p| p.name).collect();
            PresetError::Unknown {
                name: name.to_owned(),
                suggestion: closest(name, &names).map(str::to_owned),
            }
        })
}

impl Preset {
    /// The preset's description, parsed.
    #[must_use]
    pub fn graph(&self) -> Graph {
        Graph::parse(&format!("{}.toml", self.name), self.source, &[])
            .expect("built-in presets parse (checked when the catalogue is built)")
    }

    /// The compiled default output and first scalar output.
    fn programs(&self, ctx: &BuildCtx) -> Result<(Program, Option<Program>), PresetError> {
        let err = |e: GraphError| PresetError::Build {
            name: self.name.to_owned(),
            source: Box::new(e),
        };
        let graph = self.graph();
        let opts = Options {
            seed: ctx.seed,
            tile: None,
        };
        let color = Program::compile(&graph, None, opts).map_err(err)?;
        let scalar = match graph.outputs.iter().find(|o| o.ty == ValueType::Scalar) {
            Some(o) => Some(Program::compile(&graph, Some(&o.name), opts).map_err(err)?),
            None => None,
        };
        Ok((color, scalar))
    }

    /// Builds this preset as an image texture: its default output (colour,
    /// scalars as grey) and first scalar output over the plane.
    ///
    /// # Errors
    /// [`PresetError::Build`] when the description fails to compile.
    pub fn instantiate(&self, ctx: &BuildCtx) -> Result<Built, PresetError> {
        let (color, scalar) = self.programs(ctx)?;
        Ok(Built {
            color: Box::new(color),
            scalar: scalar.map(|s| Box::new(s) as Box<dyn Field<DVec2>>),
        })
    }

    /// Builds this preset as a solid texture: its description file's
    /// outputs evaluated at 3D points ([`proctex_graph::Solid`]; the file's
    /// slicing plane `z` is ignored). 3D nodes (wood, marble, 3D noise) vary
    /// along all axes; 2D nodes are constant along z.
    ///
    /// # Errors
    /// [`PresetError::Build`] when the description fails to compile.
    pub fn instantiate_solid(&self, ctx: &BuildCtx) -> Result<BuiltSolid, PresetError> {
        let (color, scalar) = self.programs(ctx)?;
        Ok(BuiltSolid {
            color: Box::new(Solid(color)),
            scalar: scalar.map(|s| Box::new(Solid(s)) as Box<dyn Field<DVec3>>),
        })
    }
}

/// The candidate with the smallest edit distance to `name`, if it is within
/// a third of the name's length (at least 2 edits).
#[must_use]
pub fn closest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    proctex_graph::error::did_you_mean(name, candidates.iter().copied())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_well_formed_and_match_their_files() {
        let p = all();
        let mut names: Vec<&str> = p.iter().map(|p| p.name).collect();
        for p in &p {
            assert!(
                p.name
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
                "{}",
                p.name
            );
            let g = p.graph();
            assert_eq!(
                g.name.as_deref(),
                Some(p.name),
                "name key of {}.toml",
                p.name
            );
            assert!(!p.summary.is_empty() && p.scale > 0.0, "{}", p.name);
        }
        let len = names.len();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), len, "duplicate preset names");
        // Every file in presets/ is listed.
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/presets");
        for e in std::fs::read_dir(dir).unwrap() {
            let path = e.unwrap().path();
            if path.extension().is_some_and(|x| x == "toml") {
                let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
                assert!(
                    source(&stem).is_some(),
                    "presets/{stem}.toml is not in the catalogue"
                );
            }
        }
    }

    #[test]
    fn solids_match_the_core_solids_and_their_slices() {
        let ctx = BuildCtx { seed: Seed(3) };
        let wood = find("wood").unwrap().instantiate_solid(&ctx).unwrap();
        let core = proctex::solid::wood::Wood::classic(Seed(3));
        let flat = find("wood").unwrap().instantiate(&ctx).unwrap();
        for p in [DVec3::new(0.3, 0.7, -0.4), DVec3::new(-1.2, 0.1, 2.5)] {
            assert_eq!(wood.color.color(p), core.color(p));
            // The 2D preset is the solid's slice z = 0.
            let q = DVec3::new(p.x, p.y, 0.0);
            assert_eq!(flat.color.color(DVec2::new(p.x, p.y)), wood.color.color(q));
        }
        assert!(find("julia").unwrap().instantiate_solid(&ctx).is_ok());
    }

    #[test]
    fn unknown_names_suggest_the_nearest() {
        assert_eq!(closest("marbel", &["marble", "wood"]), Some("marble"));
        assert_eq!(closest("zzzzzzzz", &["marble", "wood"]), None);
        match find("marbel") {
            Err(PresetError::Unknown { suggestion, .. }) => {
                assert_eq!(suggestion.as_deref(), Some("marble"));
            }
            _ => panic!("marbel should be unknown"),
        }
    }
}
