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
        Some(o) => Some(Box::new(
            proctex_graph::Program::compile(&graph, Some(&o.name), opts).map_err(|e| e.plain())?,
        ) as Box<dyn Field2>),
        None => None,
    };
    Ok(Built {
        color: Box::new(color),
        scalar,
    })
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
    fn suggestion_for_near_miss() {
        assert_eq!(closest("marbel", &["marble", "wood"]), Some("marble"));
        assert_eq!(closest("zzzzzzzz", &["marble", "wood"]), None);
    }
}
