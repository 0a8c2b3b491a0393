//! # proctex-render: a preview ray tracer for proctex textures
//!
//! A texture only shows what it does on a rendered object (lecture 1): it
//! modulates the colour, changes the lighting model's parameters (`kD`,
//! `kS`, shininess), or modifies the normal (bump and normal maps, lecture
//! 7). This crate is a small, deterministic Whitted ray tracer that makes all
//! three visible.
//!
//! - [`shape`]: sphere, plane, box, cylinder, triangle meshes (OBJ, BVH),
//!   each reporting object-space point, normals, `(u, v)`, `dP/du`, `dP/dv`;
//! - [`texture`]: mappings (uv, planar, cylindrical, spherical, box), the
//!   footprint, and adapters from proctex fields;
//! - [`material`]: Blinn-Phong with textured parameters, bump, normal maps;
//! - [`scene`]: scenes from TOML files or built in; [`render()`] renders one.
//!
//! ```
//! use proctex_render::{render, scene::presets, RenderOptions};
//! let scene = presets::find("basic")?.build(proctex::Seed(0))?;
//! let img = render(&scene, &RenderOptions { width: 32, height: 20, spp: 1, seed: 0 }, None)?;
//! assert_eq!(img.pixels.len(), 32 * 20);
//! # Ok::<(), proctex_render::RenderError>(())
//! ```

#![warn(missing_docs)]
// `GraphError` (source text, every problem, the count of omitted ones) is
// 128+ bytes and returned only on the cold error path; boxing it is a
// follow-up of issue 13's error redesign.
#![allow(clippy::result_large_err)]
// `!(x > 0.0)` is used on purpose: it is true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod assets;
pub mod camera;
pub mod error;
pub mod geom;
mod integrator;
pub mod light;
pub mod limits;
pub mod material;
pub mod render;
pub mod scene;
pub mod shape;
pub mod texture;

pub use error::RenderError;
pub use render::{render, Image, RenderOptions};
pub use scene::Scene;

/// Whether `arg` names a scene file rather than a built-in scene: it ends
/// in `.toml` or names an existing file.
#[must_use]
pub fn is_scene_file(arg: &str) -> bool {
    arg.ends_with(".toml") || std::path::Path::new(arg).is_file()
}

/// A scene by built-in name or from a TOML file: arguments ending in
/// `.toml` (or naming an existing file) are loaded as files, anything else
/// is looked up among the built-in scenes.
///
/// # Errors
/// As [`scene::file::load`] and [`scene::presets::find`].
pub fn load_scene(arg: &str, seed: proctex::Seed) -> Result<Scene, RenderError> {
    load_scene_with(arg, seed, &[])
}

/// [`load_scene`] with `--set` overrides of a scene file (see
/// [`scene::file::parse_with`]).
///
/// # Errors
/// As [`load_scene`]; overrides given with a built-in scene are a
/// [`RenderError::Invalid`] for `--set` (built-in scenes are built in code
/// and have no keys).
pub fn load_scene_with(
    arg: &str,
    seed: proctex::Seed,
    overrides: &[String],
) -> Result<Scene, RenderError> {
    if is_scene_file(arg) {
        scene::file::load_with(std::path::Path::new(arg), overrides)
    } else {
        let preset = scene::presets::find(arg)?;
        if !overrides.is_empty() {
            return Err(RenderError::invalid(
                "--set",
                format!(
                    "changes scene files only; `{arg}` is a built-in scene, built in code \
                     (write a scene file, see docs/render.md)"
                ),
            ));
        }
        preset.build(seed)
    }
}
