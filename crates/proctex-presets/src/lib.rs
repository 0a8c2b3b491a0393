//! The catalogue of built-in textures ("presets") that `proctex list`,
//! `proctex bake` and `proctex gallery` show.
//!
//! A preset is a name, a one-line summary, the default domain it shows, and a
//! builder that turns a [`BuildCtx`] (seed, tileable flag) into a colour field
//! (and, for scalar textures, the underlying scalar field, used by the
//! spectrum analyser and height-map outputs).
//!
//! Each family lives in its own file and contributes its list to [`all`].

#![warn(missing_docs)]

use glam::{DVec2, Vec3};
use proctex::color::ramp::Ramp;
use proctex::color::srgb_to_linear;
use proctex::{ColorField2, Field2, Seed};
use std::sync::Arc;

mod fractal;
mod noise;
mod pattern;
mod reaction;
mod solid;
mod sources;
mod spectral;
mod table;

/// What a preset builder gets.
#[derive(Clone, Copy, Debug, Default)]
pub struct BuildCtx {
    /// The seed (CLI `--seed`, default 0).
    pub seed: Seed,
}

/// Why a preset could not be built.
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
    /// The builder failed (bad parameters, missing data).
    #[error("preset '{name}': {message}")]
    Build {
        /// The preset.
        name: String,
        /// What went wrong.
        message: String,
    },
}

/// A built preset: its colour output and, when it has one, its scalar field.
pub struct Built {
    /// The colour texture (linear RGB).
    pub color: Box<dyn ColorField2>,
    /// The scalar field behind it (noise value, height), when the preset is
    /// a scalar texture shown through a grey or colour ramp.
    pub scalar: Option<Box<dyn Field2>>,
}

/// A preset built as a solid (3D) texture: evaluated at 3D points, so an
/// object looks carved from a block of it (lecture 3). See
/// [`Preset::instantiate_solid`].
pub struct BuiltSolid {
    /// The colour texture (linear RGB) at a 3D point.
    pub color: Box<dyn proctex::ColorField3>,
    /// The first scalar output, when the description has one.
    pub scalar: Option<Box<dyn proctex::Field3>>,
}

/// A built-in texture.
pub struct Preset {
    /// Unique name, lowercase with dashes (`improved-perlin-3d`).
    pub name: &'static str,
    /// One-line description for `proctex list`.
    pub summary: &'static str,
    /// The image covers the domain square `[0, scale]^2` by default
    /// (CLI `--scale` overrides).
    pub scale: f64,
    /// Builds the texture.
    pub build: fn(&BuildCtx) -> Result<Built, String>,
}

/// A scalar field shown through a colour ramp: `color(p) = ramp(field(p))`.
struct Ramped<F> {
    field: Arc<F>,
    ramp: Ramp,
}

impl<F: Field2> ColorField2 for Ramped<F> {
    fn color(&self, p: DVec2) -> Vec3 {
        self.ramp.eval(self.field.sample64(p))
    }
    fn fill_row_rgb(&self, origin: DVec2, dx: f64, out: &mut [Vec3]) {
        // Evaluate the scalar row through the (possibly SIMD) batch path.
        let mut row = vec![0.0f32; out.len()];
        self.field.fill_row(origin, dx, &mut row);
        for (o, v) in out.iter_mut().zip(row) {
            *o = self.ramp.eval(v);
        }
    }
}

/// A scalar preset: `field` through `ramp`, with the scalar kept for
/// analysis.
fn ramped<F: Field2 + 'static>(field: F, ramp: Ramp) -> Built {
    let field = Arc::new(field);
    Built {
        color: Box::new(Ramped {
            field: field.clone(),
            ramp,
        }),
        scalar: Some(Box::new(field)),
    }
}

/// A scalar field shown as grey whose *displayed* (sRGB-encoded) level is
/// `value * scale + offset`, so a noise in `[-1, 1]` with `scale = offset =
/// 0.5` spans black to white perceptually evenly.
struct Grey<F> {
    field: Arc<F>,
    scale: f32,
    offset: f32,
}

impl<F: Field2> ColorField2 for Grey<F> {
    fn color(&self, p: DVec2) -> Vec3 {
        Vec3::splat(srgb_to_linear(
            self.field.sample64(p) * self.scale + self.offset,
        ))
    }
    fn fill_row_rgb(&self, origin: DVec2, dx: f64, out: &mut [Vec3]) {
        let mut row = vec![0.0f32; out.len()];
        self.field.fill_row(origin, dx, &mut row);
        for (o, v) in out.iter_mut().zip(row) {
            *o = Vec3::splat(srgb_to_linear(v * self.scale + self.offset));
        }
    }
}

/// A signed scalar preset in `[-1, 1]` shown as grey (see [`Grey`]).
fn grey<F: Field2 + 'static>(field: F) -> Built {
    grey_affine(field, 0.5, 0.5)
}

/// A scalar preset shown as grey with `level = value * scale + offset`.
fn grey_affine<F: Field2 + 'static>(field: F, scale: f32, offset: f32) -> Built {
    let field = Arc::new(field);
    Built {
        color: Box::new(Grey {
            field: field.clone(),
            scale,
            offset,
        }),
        scalar: Some(Box::new(field)),
    }
}

/// The slicing plane `z` of 3D presets shown as images: off the integer
/// lattice planes, so gradient noise shows no zero plane.
pub const SLICE_Z: f64 = 0.37;

/// The description file (TOML) of preset `name`, when it has one: what
/// `proctex show` prints. Baking it gives exactly the preset's pixels.
#[must_use]
pub fn source(name: &str) -> Option<&'static str> {
    sources::SOURCES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
}

/// Every preset, in catalogue order (the order of `proctex list`).
///
/// A preset with a description file (`presets/NAME.toml`, see [`source`])
/// is built through the graph from that file, so baking the file that
/// `proctex show NAME` prints gives exactly the preset's pixels.
#[must_use]
pub fn all() -> Vec<Preset> {
    let mut v = rust_presets();
    for p in &mut v {
        if let Some(b) = sources::builder(p.name) {
            p.build = b;
        }
    }
    v
}

/// The presets with their hand-written Rust builders (the reference the
/// description files are tested against).
#[must_use]
fn rust_presets() -> Vec<Preset> {
    let mut v = Vec::new();
    v.extend(pattern::presets());
    v.extend(noise::presets());
    v.extend(fractal::presets());
    v.extend(solid::presets());
    v.extend(spectral::presets());
    v.extend(table::presets());
    v.extend(reaction::presets());
    v
}

/// Builds preset `name` from its embedded description file: the colour
/// output (default output) and the first scalar output.
fn graph_build(name: &str, ctx: &BuildCtx) -> Result<Built, String> {
    let (color, scalar) = graph_programs(name, ctx)?;
    Ok(Built {
        color: Box::new(color),
        scalar: scalar.map(|s| Box::new(s) as Box<dyn Field2>),
    })
}

/// The compiled default output and first scalar output of preset `name`'s
/// description file.
fn graph_programs(
    name: &str,
    ctx: &BuildCtx,
) -> Result<(proctex_graph::Program, Option<proctex_graph::Program>), String> {
    let src = source(name).ok_or_else(|| format!("no description file for '{name}'"))?;
    let file = format!("{name}.toml");
    let graph = proctex_graph::Graph::parse(&file, src, &[]).map_err(|e| e.plain())?;
    let opts = proctex_graph::Options {
        seed: ctx.seed,
        tile: None,
    };
    let color = proctex_graph::Program::compile(&graph, None, opts).map_err(|e| e.plain())?;
    let scalar = match graph
        .outputs
        .iter()
        .find(|o| o.ty == proctex_graph::ValueType::Scalar)
    {
        Some(o) => Some(
            proctex_graph::Program::compile(&graph, Some(&o.name), opts).map_err(|e| e.plain())?,
        ),
        None => None,
    };
    Ok((color, scalar))
}

/// Finds a preset by name.
///
/// # Errors
/// [`PresetError::Unknown`] with the closest name when there is a near miss.
pub fn find(name: &str) -> Result<Preset, PresetError> {
    let presets = all();
    let names: Vec<&str> = presets.iter().map(|p| p.name).collect();
    let suggestion = closest(name, &names).map(str::to_owned);
    presets
        .into_iter()
        .find(|p| p.name == name)
        .ok_or_else(|| PresetError::Unknown {
            name: name.to_owned(),
            suggestion,
        })
}

impl Preset {
    /// Builds this preset.
    ///
    /// # Errors
    /// [`PresetError::Build`] when the builder rejects its parameters.
    pub fn instantiate(&self, ctx: &BuildCtx) -> Result<Built, PresetError> {
        (self.build)(ctx).map_err(|message| PresetError::Build {
            name: self.name.to_owned(),
            message,
        })
    }

    /// Builds this preset as a solid texture: its description file's
    /// outputs evaluated at 3D points ([`proctex_graph::Solid`]; the file's
    /// slicing plane `z` is ignored). 3D nodes (wood, marble, 3D noise) vary
    /// along all axes; 2D nodes are constant along z.
    ///
    /// # Errors
    /// [`PresetError::Build`] when the preset has no description file (its
    /// Rust builder only makes a 2D field) or the description fails to
    /// build.
    pub fn instantiate_solid(&self, ctx: &BuildCtx) -> Result<BuiltSolid, PresetError> {
        let err = |message: String| PresetError::Build {
            name: self.name.to_owned(),
            message,
        };
        if source(self.name).is_none() {
            return Err(err(
                "has no description file, so it has no solid (3D) form".into()
            ));
        }
        let (color, scalar) = graph_programs(self.name, ctx).map_err(err)?;
        Ok(BuiltSolid {
            color: Box::new(proctex_graph::Solid(color)),
            scalar: scalar.map(|s| Box::new(proctex_graph::Solid(s)) as Box<dyn proctex::Field3>),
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
    fn names_are_unique_and_well_formed() {
        let p = all();
        let mut names: Vec<&str> = p.iter().map(|p| p.name).collect();
        for n in &names {
            assert!(
                n.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
                "{n}"
            );
        }
        let len = names.len();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), len, "duplicate preset names");
    }

    #[test]
    fn solids_match_the_core_solids_and_their_slices() {
        use proctex::ColorField3;
        let ctx = BuildCtx { seed: Seed(3) };
        let wood = find("wood").unwrap().instantiate_solid(&ctx).unwrap();
        let core = proctex::solid::wood::Wood::classic(Seed(3));
        let flat = find("wood").unwrap().instantiate(&ctx).unwrap();
        for p in [
            glam::DVec3::new(0.3, 0.7, -0.4),
            glam::DVec3::new(-1.2, 0.1, 2.5),
        ] {
            assert_eq!(wood.color.color(p), core.color(p));
            // The 2D preset is the solid's slice z = 0.
            let q = glam::DVec3::new(p.x, p.y, 0.0);
            assert_eq!(flat.color.color(DVec2::new(p.x, p.y)), wood.color.color(q));
        }
        assert!(find("julia").unwrap().instantiate_solid(&ctx).is_ok());
    }

    #[test]
    fn suggestion_for_near_miss() {
        assert_eq!(closest("marbel", &["marble", "wood"]), Some("marble"));
        assert_eq!(closest("zzzzzzzz", &["marble", "wood"]), None);
    }
}
