//! Scene files in TOML, validated with file/line/column errors and
//! did-you-mean suggestions.
//!
//! ```toml
//! [camera]
//! position = [0, 1.5, 6]     # world units
//! look_at = [0, 0.5, 0]
//! up = [0, 1, 0]             # optional, default +y
//! fov = 40                   # vertical field of view, degrees, (0, 179]
//!
//! [render]                   # optional
//! size = [640, 360]          # default image size (the CLI's --size wins)
//! spp = 4                    # default samples per pixel (--spp wins)
//! seed = 0                   # seed for textures and sample jitter
//! ambient = 0.1              # ambient light: number or [r, g, b]
//! background = { top = [0.5, 0.6, 0.9], bottom = [0.8, 0.8, 0.8] }  # or a colour
//!
//! [[light]]
//! type = "point"             # or "directional"
//! position = [3, 5, 4]       # point lights
//! # direction = [-1, -2, -1] # directional lights: the direction light travels
//! intensity = 40             # number or [r, g, b]; point: W/sr, falls off as 1/d^2
//!
//! [[object]]
//! name = "ball"
//! shape = { type = "sphere", radius = 1 }
//! #   { type = "plane" } | { type = "box", min = [..], max = [..] }
//! #   { type = "cylinder", radius = 1, height = [0, 2], caps = true }
//! #   { type = "mesh", file = "bunny.obj" }   (relative to the scene file)
//! transform = { translate = [0, 1, 0], rotate = [0, 30, 0], scale = 1 }
//! material = { color = [0.8, 0.2, 0.1], kd = 0.8, ks = 0.3, shininess = 60 }
//! ```
//!
//! Material parameters (`color`, `kd`, `ks`, `shininess`, `mirror`) take a
//! constant or a texture table:
//! - `{ texture = "uv-grid", mapping = "uv", scale = [4, 2] }`: a 2D texture
//!   (see [`crate::texture::library`]; or an image file `*.png|jpg|exr`
//!   with `filter`, `wrap`, `border`, `mipmap`, `data`) through a mapping:
//!   `uv`, `planar`, `cylindrical`, `spherical` or `box`. Every mapping takes
//!   `scale` (texture repeats, number or `[ss, st]`) and `offset`
//!   (`[ds, dt]`) applied to the texture coordinates; the 3D mappings also
//!   place texture space on the object with `axis` (`"x"|"y"|"z"`, the
//!   projection axis of planar, the pole axis of cylindrical/spherical),
//!   `rotate` (degrees) and `translate`;
//! - `{ solid = "marble", scale = 2 }`: a solid texture at the object-space
//!   point (`scale`: number or 3-vector, multiplies the point; `rotate`,
//!   `translate`);
//! - scalar parameters also take `range = [lo, hi]` (texture 0 -> lo,
//!   1 -> hi).
//!
//! `bump = { texture = "perlin", mapping = "spherical", scale = 8, strength = 0.02 }`
//! (or `solid = ...`) adds a bump map; `normal_map = { texture = ..., mapping
//! = "uv", strength = 1 }` a tangent-space normal map.
//!
//! A material set (the `albedo`, `normal`, `roughness`, `ao` outputs of a
//! `mat-*` preset or any description) drives a material with two more
//! scalar keys: `roughness` (0 polished .. 1 matte) sets kd, ks and
//! shininess at every point ([`crate::material::gloss_from_roughness`]; `kd`,
//! `ks` or `shininess` beside it is an error), and `ao` (ambient occlusion,
//! 1 open) multiplies the ambient term. A preset used by name takes
//! `output` like a description does:
//!
//! ```toml
//! [[object]]
//! shape = { type = "sphere", radius = 1 }
//! material.color = { texture = "mat-stone", output = "albedo", mapping = "spherical", scale = [4, 2] }
//! material.roughness = { texture = "mat-stone", output = "roughness", mapping = "spherical", scale = [4, 2] }
//! material.ao = { texture = "mat-stone", output = "ao", mapping = "spherical", scale = [4, 2] }
//! material.normal_map = { texture = "mat-stone", output = "normal", mapping = "spherical", scale = [4, 2] }
//! ```
//!
//! An optional `[fog]` table: `min`, `max` (the world-space box), `density`
//! (a solid texture name), `scale`, `sigma` (extinction at density 1),
//! `color`, `steps`.
//!
//! Every key is checked: a misspelt key, shape type, mapping or texture name
//! is an error pointing at it, with the closest valid name.

//!
//! # Layout
//! [`load`] / [`parse_with`] here drive the stages, one file each:
//! `schema` (the serde structure of the file, toml's messages with
//! suggestions), `set` (`--set` overrides applied to the parsed document),
//! `ctx` (the source and its spans, and errors at a span), `values`
//! (numbers, vectors, colours), `build` (camera-independent scene parts:
//! lights, objects, shapes, transforms, materials, fog) and `textures`
//! (texture tables: presets, images, descriptions, mappings, solids).

mod build;
mod ctx;
mod schema;
mod set;
#[cfg(test)]
mod tests;
mod textures;
mod values;

use super::{Background, Scene};
use crate::camera::Camera;
use crate::error::RenderError;
use crate::limits::{MAX_SCENE_SIDE, MAX_SPP};
use ctx::{Ctx, Res};
use glam::{DVec3, Vec3};
use proctex::Seed;
use schema::{with_suggestion, RawScene};
use serde::Deserialize;
use set::{shifted, SetTarget, TexSet};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

// ---- entry points -------------------------------------------------------

/// Loads a scene file. Mesh paths are relative to the file's folder.
///
/// # Errors
/// [`RenderError::Io`] if the file cannot be read; [`RenderError::Scene`]
/// (with file, line, column) for anything malformed or invalid, including
/// missing mesh files and unknown textures.
pub fn load(path: &Path) -> Result<Scene, RenderError> {
    load_with(path, &[])
}

/// [`load`] with `--set` overrides, as [`parse_with`] applies them.
///
/// # Errors
/// As [`load`] and [`parse_with`].
pub fn load_with(path: &Path, overrides: &[String]) -> Result<Scene, RenderError> {
    let src = proctex::input::read_text_capped(path, proctex::input::TEXT_CAP, "scene files")
        .map_err(|source| RenderError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_with(&src, &path.display().to_string(), &base, overrides)
}

/// Parses scene TOML `src`; `name` is shown in messages, `base` resolves
/// relative mesh paths.
///
/// # Errors
/// As [`load`].
pub fn parse(src: &str, name: &str, base: &Path) -> Result<Scene, RenderError> {
    parse_with(src, name, base, &[])
}

/// [`parse`] with `--set KEY=VALUE` overrides, applied in order (a later
/// one wins), each value TOML or a bare word taken as a string (the rule
/// of `proctex bake --set`, [`proctex_graph::parse::split_set`]):
///
/// - `texture.NAME.NODE.KEY=VALUE` sets parameter `KEY` of node `NODE` of
///   the texture description `NAME`: an embedded `[texture.NAME]` table or
///   a description file as the scene refers to it, quoted
///   (`texture."marble.toml".turb.octaves=3`). `NODE.KEY=VALUE` is exactly
///   `proctex bake --set`, checked by the same code with the same
///   messages; the full TOML path `texture.NAME.nodes.NODE.KEY` is
///   accepted too. Presets used by name are not descriptions of the scene
///   (bake one with `proctex show NAME` into a file and refer to that).
/// - any other dotted key sets that key of the scene file, as if written
///   there: `camera.fov=30`, `render.background=[0, 0, 0]`,
///   `fog.sigma=2`; an `[[object]]` or `[[light]]` entry is picked by its
///   0-based index or its `name` (`object.ball.material.ks=0.8`,
///   `light.0.intensity=60`). Missing tables and keys are created, then
///   every key and value is checked as in the file.
///
/// The overrides are appended to the source as a commented section, so a
/// problem with one points at its text there (a line past the file's end).
///
/// # Errors
/// As [`load`]; a malformed override, a path through a non-table, an
/// entry index or name that does not exist, or a texture `NAME` the scene
/// has no description of is a [`RenderError::Scene`] at the override's
/// text; a bad texture parameter is a [`RenderError::TextureGraph`].
pub fn parse_with(
    src: &str,
    name: &str,
    base: &Path,
    overrides: &[String],
) -> Result<Scene, RenderError> {
    let (combined, spans) =
        proctex_graph::parse::append_overrides(src, overrides.iter().map(String::as_str));
    let mut cx = Ctx {
        name,
        src: &combined,
        base: base.to_path_buf(),
        seed: Seed(0),
        graphs: HashMap::new(),
        sets: spans.iter().map(|s| &combined[s.clone()]).collect(),
        set_spans: spans.clone(),
        tex_sets: Vec::new(),
        files: std::cell::RefCell::new(Vec::new()),
    };
    let toml_err = |cx: &Ctx<'_>, e: toml::de::Error| {
        let span = e.span().unwrap_or(0..0);
        cx.err(span, with_suggestion(e.message()), None)
    };
    let mut doc = toml::de::DeTable::parse(&combined).map_err(|e| toml_err(&cx, e))?;
    for (index, span) in spans.iter().enumerate() {
        match cx.classify_set(span.clone())? {
            SetTarget::Texture { name, start } => cx.tex_sets.push(TexSet {
                index,
                name,
                start,
                span: span.clone(),
                used: std::cell::Cell::new(false),
            }),
            SetTarget::Scene { path, value } => {
                let value = shifted(value, span.start);
                cx.set_key(doc.get_mut(), &path, value, span.clone())?;
            }
        }
    }
    let raw =
        RawScene::deserialize(toml::de::Deserializer::from(doc)).map_err(|e| toml_err(&cx, e))?;
    cx.seed = Seed(raw.render.seed.unwrap_or(0));
    // Every embedded description is checked, used or not.
    for key in raw.texture.keys() {
        let ovr = cx.graph_overrides(key);
        let mut g =
            proctex_graph::Graph::parse_with(name, src, &["texture", key], &ovr).map_err(|e| {
                RenderError::TextureGraph {
                    location: name.to_owned(),
                    key: format!("texture.{key}"),
                    name: key.clone(),
                    source: Box::new(e),
                }
            })?;
        // Embedded descriptions resolve relative paths from the scene's folder.
        g.base_dir = Some(if base.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            base.to_path_buf()
        });
        cx.graphs.insert(key.clone(), g);
    }
    let cam = raw.camera.get_ref();
    for (k, v) in [
        ("position", Some(&cam.position)),
        ("look_at", Some(&cam.look_at)),
        ("up", cam.up.as_ref()),
    ] {
        if let Some(v) = v {
            if !DVec3::from_array(*v.get_ref()).is_finite() {
                return Err(cx.err(
                    v.span(),
                    format!("`camera.{k}` has a NaN or infinite coordinate"),
                    None,
                ));
            }
        }
    }
    let camera = Camera::try_new(
        DVec3::from_array(*cam.position.get_ref()),
        DVec3::from_array(*cam.look_at.get_ref()),
        cam.up
            .as_ref()
            .map_or(DVec3::Y, |u| DVec3::from_array(*u.get_ref())),
        *cam.fov.get_ref(),
    )
    .map_err(|e| {
        // Point at the key the problem is about.
        let span = match &e {
            RenderError::Invalid { what, .. } if what == "camera.fov" => cam.fov.span(),
            RenderError::Invalid { what, .. } if what == "camera.up" => cam
                .up
                .as_ref()
                .map_or_else(|| raw.camera.span(), Spanned::span),
            _ => cam.look_at.span(),
        };
        cx.at(span, e)
    })?;
    let r = &raw.render;
    let size = match &r.size {
        Some(s) => {
            let [w, h] = *s.get_ref();
            if w == 0 || h == 0 || w > MAX_SCENE_SIDE || h > MAX_SCENE_SIDE {
                return Err(cx.err(
                    s.span(),
                    format!("size must be in 1..={MAX_SCENE_SIDE} per side, got {w}x{h}"),
                    None,
                ));
            }
            (w, h)
        }
        None => (640, 480),
    };
    let spp = match &r.spp {
        Some(s) if *s.get_ref() == 0 || *s.get_ref() > MAX_SPP => {
            return Err(cx.err(s.span(), format!("spp must be in 1..={MAX_SPP}"), None))
        }
        Some(s) => *s.get_ref(),
        None => 4,
    };
    let ambient = match &r.ambient {
        Some(a) => cx.color(a)?,
        None => Vec3::splat(0.08),
    };
    let background = match &r.background {
        None => Background {
            top: Vec3::new(0.35, 0.5, 0.85),
            bottom: Vec3::new(0.8, 0.82, 0.85),
        },
        Some(b) => cx.background(b)?,
    };
    let lights = raw
        .light
        .iter()
        .map(|l| cx.light(l))
        .collect::<Res<Vec<_>>>()?;
    let objects = raw
        .object
        .iter()
        .enumerate()
        .map(|(i, o)| cx.object(i, o))
        .collect::<Res<Vec<_>>>()?;
    let fog = raw.fog.as_ref().map(|f| cx.fog(f)).transpose()?;
    cx.check_tex_sets_used()?;
    Ok(Scene {
        camera,
        lights,
        objects,
        ambient,
        background,
        fog,
        size,
        spp,
    })
}
