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
//! An optional `[fog]` table: `min`, `max` (the world-space box), `density`
//! (a solid texture name), `scale`, `sigma` (extinction at density 1),
//! `color`, `steps`.
//!
//! Every key is checked: a misspelt key, shape type, mapping or texture name
//! is an error pointing at it, with the closest valid name.

use super::{Background, Fog, Object, Scene};
use crate::camera::Camera;
use crate::error::RenderError;
use crate::geom::{Aabb, Transform};
use crate::light::Light;
use crate::material::Material;
use crate::shape::{Cuboid, Cylinder, Mesh, Plane, Shape, Sphere};
use crate::texture::library::{self, lookup_2d, lookup_3d, LookupError};
use crate::texture::{Bump, ColorParam, Mapping, MappingKind, NormalMap, ScalarParam};
use glam::{DAffine3, DMat3, DQuat, DVec2, DVec3, EulerRot, Vec3};
use miette::{NamedSource, SourceSpan};
use proctex::Seed;
use serde::Deserialize;
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::Spanned;

/// A scene-file error at a place in the file.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("{location}: {message}")]
pub struct SceneDiagnostic {
    /// What is wrong (with a did-you-mean suggestion when there is one).
    pub message: String,
    /// `file:line:column` (1-based).
    pub location: String,
    #[source_code]
    src: NamedSource<String>,
    #[label("here")]
    span: SourceSpan,
    /// The allowed values, when the error is about a name.
    #[help]
    pub help: Option<String>,
}

/// Line and column (1-based, columns in characters) of byte `offset`.
fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

struct Ctx<'a> {
    name: &'a str,
    /// The scene file with its `--set` section appended.
    src: &'a str,
    base: PathBuf,
    seed: Seed,
    /// The scene's own texture descriptions (`[texture.NAME]`).
    graphs: HashMap<String, proctex_graph::Graph>,
    /// Every `--set` text, in command-line order.
    sets: Vec<&'a str>,
    /// Their spans in `src`.
    set_spans: Vec<Range<usize>>,
    /// The `--set texture.NAME.` overrides.
    tex_sets: Vec<TexSet>,
    /// Description files the scene refers to (for `--set` messages).
    files: std::cell::RefCell<Vec<String>>,
}

/// A `--set texture.NAME.NODE.KEY=VALUE` override.
struct TexSet {
    /// Index into [`Ctx::sets`].
    index: usize,
    /// The description it changes: an embedded name or a file reference.
    name: String,
    /// Where `NODE.KEY=VALUE` starts in the text.
    start: usize,
    /// The text's span in [`Ctx::src`].
    span: Range<usize>,
    /// Whether a description of that name took it.
    used: std::cell::Cell<bool>,
}

type Res<T> = Result<T, RenderError>;

impl Ctx<'_> {
    fn err(
        &self,
        span: Range<usize>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> RenderError {
        let (line, col) = line_col(self.src, span.start);
        let mut message = message.into();
        // A problem inside a `--set` text names the key it sets.
        if let Some(i) = self.set_spans.iter().position(|s| s.contains(&span.start)) {
            if !message.starts_with("--set") {
                let text = self.sets[i];
                let key = text.split_once('=').map_or(text, |(k, _)| k).trim();
                message = format!("--set `{key}`: {message}");
            }
        }
        RenderError::Scene(Box::new(SceneDiagnostic {
            message,
            location: format!("{}:{line}:{col}", self.name),
            src: NamedSource::new(self.name, self.src.to_owned()),
            span: (span.start, span.end.saturating_sub(span.start)).into(),
            help,
        }))
    }

    /// Wraps a library error (bad radius, degenerate camera) at `span`.
    fn at(&self, span: Range<usize>, e: RenderError) -> RenderError {
        match e {
            RenderError::Scene(_) => e,
            other => self.err(span, other.to_string(), None),
        }
    }

    fn lookup(
        &self,
        span: Range<usize>,
        r: Result<crate::texture::library::Tex2, LookupError>,
    ) -> Res<crate::texture::library::Tex2> {
        r.map_err(|e| self.lookup_err(span, e, HINT_2D))
    }

    fn lookup_err(&self, span: Range<usize>, e: LookupError, hint: &str) -> RenderError {
        let msg = match &e.suggestion {
            Some(s) => format!("{} (did you mean '{s}'?)", e.message),
            None => e.message.clone(),
        };
        self.err(span, msg, Some(hint.into()))
    }
}

/// Adds "did you mean" to toml's "unknown field `x`, expected one of `a`,
/// `b`" and "unknown variant" messages.
fn with_suggestion(message: &str) -> String {
    let mut msg = message.trim_end().to_owned();
    // serde names the private raw structs (`expected struct RawCamera`).
    while let Some(i) = msg.find("struct Raw") {
        let end = msg[i + 7..]
            .find(|c: char| !c.is_alphanumeric())
            .map_or(msg.len(), |j| i + 7 + j);
        msg.replace_range(i..end, "a table");
    }
    let Some(rest) = msg
        .strip_prefix("unknown field `")
        .or_else(|| msg.strip_prefix("unknown variant `"))
    else {
        return msg;
    };
    let Some((bad, tail)) = rest.split_once('`') else {
        return msg;
    };
    let cands: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
    match proctex_presets::closest(bad, &cands) {
        Some(s) => format!("{msg} (did you mean `{s}`?)"),
        None => msg,
    }
}

// ---- raw file structure -------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    camera: Spanned<RawCamera>,
    #[serde(default)]
    render: RawRender,
    #[serde(default)]
    light: Vec<Spanned<RawLight>>,
    #[serde(default)]
    object: Vec<Spanned<RawObject>>,
    fog: Option<Spanned<RawFog>>,
    /// Texture descriptions in the proctex-graph format, checked by
    /// `proctex_graph::Graph::parse_table`.
    #[serde(default)]
    texture: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    position: Spanned<[f64; 3]>,
    look_at: Spanned<[f64; 3]>,
    up: Option<Spanned<[f64; 3]>>,
    fov: Spanned<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawRender {
    size: Option<Spanned<[u32; 2]>>,
    spp: Option<Spanned<u32>>,
    seed: Option<u64>,
    ambient: Option<Spanned<toml::Value>>,
    background: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLight {
    #[serde(rename = "type")]
    kind: Spanned<String>,
    position: Option<Spanned<[f64; 3]>>,
    direction: Option<Spanned<[f64; 3]>>,
    intensity: Spanned<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    name: Option<String>,
    shape: Spanned<RawShape>,
    transform: Option<Spanned<RawTransform>>,
    material: Option<Spanned<RawMaterial>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShape {
    #[serde(rename = "type")]
    kind: Spanned<String>,
    radius: Option<Spanned<f64>>,
    min: Option<Spanned<[f64; 3]>>,
    max: Option<Spanned<[f64; 3]>>,
    height: Option<Spanned<[f64; 2]>>,
    caps: Option<Spanned<bool>>,
    file: Option<Spanned<String>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawTransform {
    translate: Option<Spanned<[f64; 3]>>,
    rotate: Option<Spanned<[f64; 3]>>,
    scale: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    color: Option<Spanned<toml::Value>>,
    kd: Option<Spanned<toml::Value>>,
    ks: Option<Spanned<toml::Value>>,
    shininess: Option<Spanned<toml::Value>>,
    mirror: Option<Spanned<toml::Value>>,
    ambient: Option<Spanned<f32>>,
    emission: Option<Spanned<f32>>,
    bump: Option<Spanned<toml::Value>>,
    normal_map: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFog {
    min: [f64; 3],
    max: [f64; 3],
    density: Spanned<String>,
    scale: Option<f64>,
    sigma: Option<Spanned<f32>>,
    color: Option<Spanned<toml::Value>>,
    steps: Option<Spanned<u32>>,
}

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
    let src = std::fs::read_to_string(path).map_err(|source| RenderError::Io {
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
            if w == 0 || h == 0 || w > 16384 || h > 16384 {
                return Err(cx.err(
                    s.span(),
                    format!("size must be in 1..=16384 per side, got {w}x{h}"),
                    None,
                ));
            }
            (w, h)
        }
        None => (640, 480),
    };
    let spp = match &r.spp {
        Some(s) if *s.get_ref() == 0 || *s.get_ref() > crate::render::MAX_SPP => {
            return Err(cx.err(
                s.span(),
                format!("spp must be in 1..={}", crate::render::MAX_SPP),
                None,
            ))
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

// ---- --set overrides ----------------------------------------------------

/// What one `--set` changes.
enum SetTarget<'a> {
    /// A texture description's parameter (`texture.NAME.NODE.KEY=VALUE`).
    Texture {
        /// The description's name or file reference.
        name: String,
        /// Where `NODE.KEY=VALUE` starts in the text.
        start: usize,
    },
    /// A scene key: its path segments (each with its span in the source)
    /// and the value (spans relative to the override text).
    Scene {
        path: Vec<(String, Range<usize>)>,
        value: Spanned<toml::de::DeValue<'a>>,
    },
}

/// The segments of the dotted TOML key `key` (quoted segments allowed),
/// each with its span in `key`.
fn key_segments(key: &str) -> Option<Vec<(String, Range<usize>)>> {
    use toml::de::{DeTable, DeValue};
    let doc = format!("{key} = 0");
    let t = DeTable::parse(&doc).ok()?;
    let mut out = Vec::new();
    let mut cur: &DeTable<'_> = t.get_ref();
    loop {
        let mut it = cur.iter();
        let (k, v) = it.next()?;
        if it.next().is_some() {
            return None;
        }
        out.push((k.get_ref().to_string(), k.span()));
        match v.get_ref() {
            DeValue::Table(t) if out.len() < 64 => cur = t,
            DeValue::Integer(_) => return Some(out),
            _ => return None,
        }
    }
}

/// `v` with every span moved by `off` bytes.
fn shifted(v: Spanned<toml::de::DeValue<'_>>, off: usize) -> Spanned<toml::de::DeValue<'_>> {
    use toml::de::DeValue;
    let span = v.span();
    let inner = match v.into_inner() {
        DeValue::Array(a) => DeValue::Array(a.into_iter().map(|e| shifted(e, off)).collect()),
        DeValue::Table(t) => DeValue::Table(
            t.into_iter()
                .map(|(k, v)| {
                    let ks = k.span();
                    (
                        Spanned::new(ks.start + off..ks.end + off, k.into_inner()),
                        shifted(v, off),
                    )
                })
                .collect(),
        ),
        other => other,
    };
    Spanned::new(span.start + off..span.end + off, inner)
}

const SET_HELP: &str = "--set texture.NAME.NODE.KEY=VALUE changes a texture description of the \
scene; any other KEY=VALUE a scene key (camera.fov=30, object.NAME.material.ks=0.5)";

impl<'a> Ctx<'a> {
    /// Reads the `--set` text at `span`: a texture override or a scene key.
    fn classify_set(&self, span: Range<usize>) -> Res<SetTarget<'a>> {
        let text: &'a str = &self.src[span.clone()];
        let malformed = || {
            self.err(
                span.clone(),
                format!("--set expects KEY=VALUE, got `{text}`"),
                Some(SET_HELP.into()),
            )
        };
        let lhs = text.split_once('=').map_or(text, |(l, _)| l);
        let segs = key_segments(lhs).ok_or_else(malformed)?;
        if segs[0].0 == "texture" {
            let Some((name, nspan)) = segs.get(1) else {
                return Err(malformed());
            };
            // `NODE.KEY=VALUE` starts after the dot that follows the name,
            // and after `nodes.` when the full TOML path is written.
            let mut start = lhs[nspan.end..]
                .find('.')
                .map(|i| nspan.end + i + 1)
                .filter(|_| segs.len() >= 3)
                .ok_or_else(|| {
                    self.err(
                        span.clone(),
                        format!("--set `{}` must be texture.NAME.NODE.KEY=VALUE", lhs.trim()),
                        Some("e.g. --set texture.rings.wood.frequency=8".into()),
                    )
                })?;
            if segs.len() >= 5 && segs[2].0 == "nodes" {
                if let Some(i) = lhs[segs[2].1.end..].find('.') {
                    start = segs[2].1.end + i + 1;
                }
            }
            return Ok(SetTarget::Texture {
                name: name.clone(),
                start,
            });
        }
        let parts = proctex_graph::parse::split_set(text).ok_or_else(malformed)?;
        let value = shifted(parts.value, parts.value_start);
        let path = segs
            .into_iter()
            .map(|(s, r)| (s, span.start + r.start..span.start + r.end))
            .collect();
        Ok(SetTarget::Scene { path, value })
    }

    /// Sets the scene key `path` (below `table`) to `value`, creating
    /// missing tables; `whole` is the override's text.
    fn set_key(
        &self,
        table: &mut toml::de::DeTable<'a>,
        path: &[(String, Range<usize>)],
        value: Spanned<toml::de::DeValue<'a>>,
        whole: Range<usize>,
    ) -> Res<()> {
        use toml::de::{DeTable, DeValue};
        let key = |i: usize| -> String {
            path[..=i]
                .iter()
                .map(|(s, _)| s.as_str())
                .collect::<Vec<_>>()
                .join(".")
        };
        let Some(((first, first_span), _)) = path.split_first() else {
            return Ok(());
        };
        if path.len() == 1 {
            table.insert(
                Spanned::new(first_span.clone(), first.clone().into()),
                value,
            );
            return Ok(());
        }
        if !table.contains_key(first.as_str()) {
            table.insert(
                Spanned::new(first_span.clone(), first.clone().into()),
                Spanned::new(whole.clone(), DeValue::Table(DeTable::new())),
            );
        }
        let mut cur = table
            .get_mut(first.as_str())
            .map(Spanned::get_mut)
            .ok_or_else(|| self.err(first_span.clone(), "cannot set this key", None))?;
        for (i, (seg, seg_span)) in path.iter().enumerate().skip(1) {
            let last = i + 1 == path.len();
            let here = key(i - 1);
            cur = match cur {
                DeValue::Table(t) => {
                    if last {
                        t.insert(Spanned::new(seg_span.clone(), seg.clone().into()), value);
                        return Ok(());
                    }
                    if !t.contains_key(seg.as_str()) {
                        t.insert(
                            Spanned::new(seg_span.clone(), seg.clone().into()),
                            Spanned::new(whole.clone(), DeValue::Table(DeTable::new())),
                        );
                    }
                    match t.get_mut(seg.as_str()) {
                        Some(v) => v.get_mut(),
                        None => {
                            return Err(self.err(seg_span.clone(), "cannot set this key", None))
                        }
                    }
                }
                DeValue::Array(a) => {
                    // An entry of [[object]] / [[light]]: by index or name.
                    let name_of = |e: &Spanned<DeValue<'_>>| {
                        e.get_ref()
                            .as_table()
                            .and_then(|t| t.get("name"))
                            .and_then(|n| n.get_ref().as_str().map(str::to_owned))
                    };
                    let found = seg
                        .parse::<usize>()
                        .ok()
                        .filter(|&k| k < a.len())
                        .or_else(|| a.iter().position(|e| name_of(e).as_deref() == Some(seg)));
                    let Some(k) = found else {
                        let names: Vec<String> = a.iter().filter_map(name_of).collect();
                        let allowed = if a.is_empty() {
                            "it has no entries".to_owned()
                        } else if names.is_empty() {
                            format!("entries: 0..={}", a.len() - 1)
                        } else {
                            format!(
                                "entries: 0..={}, or by name: {}",
                                a.len() - 1,
                                names.join(", ")
                            )
                        };
                        return Err(self.err(
                            seg_span.clone(),
                            format!(
                                "--set `{}`: `{here}` has no entry `{seg}` ({allowed})",
                                key(path.len() - 1)
                            ),
                            Some("pick an entry by its 0-based index or its `name`".into()),
                        ));
                    };
                    let items: &mut [Spanned<DeValue<'a>>] = a.as_mut();
                    if last {
                        items[k] = value;
                        return Ok(());
                    }
                    items[k].get_mut()
                }
                other => {
                    return Err(self.err(
                        seg_span.clone(),
                        format!(
                            "--set `{}`: `{here}` is a value ({}), not a table",
                            key(path.len() - 1),
                            other.type_str()
                        ),
                        None,
                    ))
                }
            };
        }
        Ok(())
    }

    /// Every `--set` as [`proctex_graph::Graph::parse_with`] takes it for
    /// description `name`: its own applied, the others only listed.
    fn graph_overrides(&self, name: &str) -> Vec<proctex_graph::Override<'a>> {
        self.sets
            .iter()
            .enumerate()
            .map(|(i, text)| {
                let mine = self
                    .tex_sets
                    .iter()
                    .find(|t| t.index == i && t.name == name);
                if let Some(t) = mine {
                    t.used.set(true);
                }
                proctex_graph::Override {
                    text,
                    start: mine.map(|t| t.start),
                }
            })
            .collect()
    }

    /// An error for the first `--set texture.NAME.` naming no description.
    fn check_tex_sets_used(&self) -> Res<()> {
        let Some(t) = self.tex_sets.iter().find(|t| !t.used.get()) else {
            return Ok(());
        };
        let mut names: Vec<String> = self.graphs.keys().cloned().collect();
        names.sort();
        let mut files = self.files.borrow().clone();
        files.sort();
        files.dedup();
        let all: Vec<&str> = names.iter().chain(&files).map(String::as_str).collect();
        // A file is also suggested by its stem (`marble` for "marble.toml").
        let stems: Vec<&str> = files
            .iter()
            .map(|f| f.rsplit(['/', '\\']).next().unwrap_or(f))
            .map(|f| f.strip_suffix(".toml").unwrap_or(f))
            .collect();
        let sugg = proctex_presets::closest(&t.name, &all)
            .map(|s| {
                if files.iter().any(|f| f == s) {
                    format!("\"{s}\"")
                } else {
                    s.to_owned()
                }
            })
            .or_else(|| {
                let stem = proctex_presets::closest(&t.name, &stems)?;
                let i = stems.iter().position(|s| *s == stem)?;
                Some(format!("\"{}\"", files[i]))
            })
            .map(|s| format!(" (did you mean `texture.{s}`?)"))
            .unwrap_or_default();
        let list = names
            .iter()
            .cloned()
            .chain(files.iter().map(|f| format!("\"{f}\"")))
            .collect::<Vec<_>>();
        Err(self.err(
            t.span.clone(),
            format!(
                "--set: the scene has no texture description `{}`{sugg}",
                t.name
            ),
            Some(if list.is_empty() {
                "the scene embeds no [texture.NAME] table and refers to no description file \
                 (*.toml); presets used by name cannot be changed with --set (write one out \
                 with `proctex show NAME > NAME.toml` and refer to the file)"
                    .into()
            } else {
                format!(
                    "descriptions of this scene: {} (presets used by name cannot be changed with \
                     --set; write one out with `proctex show NAME > NAME.toml`)",
                    list.join(", ")
                )
            }),
        ))
    }
}

// ---- pieces -------------------------------------------------------------

fn as_f64(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn as_vec(v: &toml::Value, n: usize) -> Option<Vec<f64>> {
    let a = v.as_array()?;
    (a.len() == n).then(|| a.iter().map(as_f64).collect::<Option<Vec<_>>>())?
}

fn as_vec3(v: &toml::Value) -> Option<DVec3> {
    as_vec(v, 3).map(|a| DVec3::new(a[0], a[1], a[2]))
}

/// A number or a 3-vector.
fn as_scale3(v: &toml::Value) -> Option<DVec3> {
    as_f64(v).map(DVec3::splat).or_else(|| as_vec3(v))
}

const MAPPINGS: [&str; 5] = ["uv", "planar", "cylindrical", "spherical", "box"];
const SHAPES: [&str; 5] = ["sphere", "plane", "box", "cylinder", "mesh"];

/// The rotation taking `axis` (`x`, `y`, `z`) of object space to the
/// texture-space axis a mapping projects along.
fn axis_frame(axis: &str, planar: bool) -> Option<DMat3> {
    // Columns: where object x, y, z go in texture space.
    Some(match (axis, planar) {
        // Planar projects onto texture z = 0 (st = (x, -y)).
        ("z", true) => DMat3::IDENTITY,
        // Floor: st = (x, z).
        ("y", true) => DMat3::from_cols(DVec3::X, DVec3::Z, DVec3::NEG_Y),
        // Wall facing +x: st = (-z, -y).
        ("x", true) => DMat3::from_cols(DVec3::Z, DVec3::Y, DVec3::NEG_X),
        // Cylindrical / spherical run around texture y.
        ("y", false) => DMat3::IDENTITY,
        ("z", false) => DMat3::from_cols(DVec3::X, DVec3::NEG_Z, DVec3::Y),
        ("x", false) => DMat3::from_cols(DVec3::Y, DVec3::NEG_X, DVec3::Z),
        _ => return None,
    })
}

impl Ctx<'_> {
    fn color(&self, v: &Spanned<toml::Value>) -> Res<Vec3> {
        let c = as_f64(v.get_ref())
            .map(DVec3::splat)
            .or_else(|| as_vec3(v.get_ref()))
            .ok_or_else(|| self.err(v.span(), "expected a number or [r, g, b]", None))?
            .as_vec3();
        crate::light::check_color("colour", c).map_err(|e| self.at(v.span(), e))?;
        Ok(c)
    }

    fn background(&self, v: &Spanned<toml::Value>) -> Res<Background> {
        if let Some(t) = v.get_ref().as_table() {
            self.check_keys(v.span(), t, &["top", "bottom"])?;
            let get = |k: &str| -> Res<Vec3> {
                let x = t
                    .get(k)
                    .ok_or_else(|| self.err(v.span(), format!("background needs `{k}`"), None))?;
                self.color(&Spanned::new(v.span(), x.clone()))
            };
            Ok(Background {
                top: get("top")?,
                bottom: get("bottom")?,
            })
        } else {
            let c = self.color(v)?;
            Ok(Background { top: c, bottom: c })
        }
    }

    fn check_keys(&self, span: Range<usize>, t: &toml::Table, allowed: &[&str]) -> Res<()> {
        for k in t.keys() {
            if !allowed.contains(&k.as_str()) {
                let sugg = proctex_presets::closest(k, allowed)
                    .map(|s| format!(" (did you mean `{s}`?)"))
                    .unwrap_or_default();
                return Err(self.err(
                    self.key_span(span.clone(), k),
                    format!("unknown key `{k}`{sugg}"),
                    Some(format!("allowed keys: {}", allowed.join(", "))),
                ));
            }
        }
        Ok(())
    }

    /// The span of key `k` inside the table spanning `span`, or `span`.
    fn key_span(&self, span: Range<usize>, k: &str) -> Range<usize> {
        let s = &self.src[span.clone()];
        s.find(k)
            .map_or(span.clone(), |i| span.start + i..span.start + i + k.len())
    }

    fn light(&self, l: &Spanned<RawLight>) -> Res<Light> {
        let r = l.get_ref();
        let intensity = self.color(&r.intensity)?;
        match r.kind.get_ref().as_str() {
            // The other kind's key is an error, not silently ignored.
            "point" if r.direction.is_some() => Err(self.err(
                r.direction.as_ref().map_or(l.span(), Spanned::span),
                "a point light takes `position`, not `direction`",
                None,
            )),
            "directional" if r.position.is_some() => Err(self.err(
                r.position.as_ref().map_or(l.span(), Spanned::span),
                "a directional light takes `direction`, not `position`",
                None,
            )),
            "point" => {
                let p = r
                    .position
                    .as_ref()
                    .ok_or_else(|| self.err(l.span(), "a point light needs `position`", None))?;
                Light::try_point(DVec3::from_array(*p.get_ref()), intensity)
                    .map_err(|e| self.at(p.span(), e))
            }
            "directional" => {
                let d = r.direction.as_ref().ok_or_else(|| {
                    self.err(l.span(), "a directional light needs `direction`", None)
                })?;
                Light::try_directional(DVec3::from_array(*d.get_ref()), intensity)
                    .map_err(|e| self.at(d.span(), e))
            }
            other => Err(self.name_err(
                r.kind.span(),
                "light type",
                other,
                &["point", "directional"],
            )),
        }
    }

    fn name_err(&self, span: Range<usize>, what: &str, got: &str, allowed: &[&str]) -> RenderError {
        let sugg = proctex_presets::closest(got, allowed)
            .map(|s| format!(" (did you mean '{s}'?)"))
            .unwrap_or_default();
        self.err(
            span,
            format!("unknown {what} '{got}'{sugg}"),
            Some(format!("allowed: {}", allowed.join(", "))),
        )
    }

    fn object(&self, index: usize, o: &Spanned<RawObject>) -> Res<Object> {
        let r = o.get_ref();
        let name = r
            .name
            .clone()
            .unwrap_or_else(|| format!("object {}", index + 1));
        let shape = self.shape(&r.shape)?;
        let transform = match &r.transform {
            Some(t) => self.transform(t)?,
            None => Transform::IDENTITY,
        };
        let material = match &r.material {
            Some(m) => self.material(m)?,
            None => Material::default(),
        };
        Ok(Object::new(name, shape, transform, material))
    }

    fn shape(&self, s: &Spanned<RawShape>) -> Res<Shape> {
        let r = s.get_ref();
        let kind = r.kind.get_ref().as_str();
        // Which optional keys each type takes.
        let allowed: &[&str] = match kind {
            "sphere" => &["radius"],
            "plane" => &[],
            "box" => &["min", "max"],
            "cylinder" => &["radius", "height", "caps"],
            "mesh" => &["file"],
            other => return Err(self.name_err(r.kind.span(), "shape type", other, &SHAPES)),
        };
        let present: [(&str, Option<Range<usize>>); 6] = [
            ("radius", r.radius.as_ref().map(Spanned::span)),
            ("min", r.min.as_ref().map(Spanned::span)),
            ("max", r.max.as_ref().map(Spanned::span)),
            ("height", r.height.as_ref().map(Spanned::span)),
            ("caps", r.caps.as_ref().map(Spanned::span)),
            ("file", r.file.as_ref().map(Spanned::span)),
        ];
        for (k, sp) in present {
            if let Some(sp) = sp {
                if !allowed.contains(&k) {
                    return Err(self.err(
                        sp,
                        format!("`{k}` does not apply to a {kind}"),
                        Some(format!(
                            "a {kind} takes: {}",
                            if allowed.is_empty() {
                                "no parameters".to_owned()
                            } else {
                                allowed.join(", ")
                            }
                        )),
                    ));
                }
            }
        }
        let need = |k: &str| self.err(s.span(), format!("a {kind} needs `{k}`"), None);
        Ok(match kind {
            "sphere" => {
                let rad = r.radius.as_ref().ok_or_else(|| need("radius"))?;
                Shape::Sphere(Sphere::try_new(*rad.get_ref()).map_err(|e| self.at(rad.span(), e))?)
            }
            "plane" => Shape::Plane(Plane),
            "box" => {
                let (lo, hi) = (
                    r.min.as_ref().ok_or_else(|| need("min"))?,
                    r.max.as_ref().ok_or_else(|| need("max"))?,
                );
                Shape::Cuboid(
                    Cuboid::try_new(
                        DVec3::from_array(*lo.get_ref()),
                        DVec3::from_array(*hi.get_ref()),
                    )
                    .map_err(|e| self.at(lo.span().start..hi.span().end, e))?,
                )
            }
            "cylinder" => {
                let rad = r.radius.as_ref().ok_or_else(|| need("radius"))?;
                let [y0, y1] = r.height.as_ref().map_or([0.0, 1.0], |h| *h.get_ref());
                Shape::Cylinder(
                    Cylinder::try_new(
                        *rad.get_ref(),
                        y0,
                        y1,
                        r.caps.as_ref().is_none_or(|c| *c.get_ref()),
                    )
                    .map_err(|e| self.at(s.span(), e))?,
                )
            }
            _ => {
                let f = r.file.as_ref().ok_or_else(|| need("file"))?;
                let path = self.base.join(f.get_ref());
                let mesh = Mesh::load_obj(&path).map_err(|e| {
                    self.err(
                        f.span(),
                        format!("`shape.file`: cannot load mesh '{}': {e}", path.display()),
                        None,
                    )
                })?;
                Shape::Mesh(Arc::new(mesh))
            }
        })
    }

    fn transform(&self, t: &Spanned<RawTransform>) -> Res<Transform> {
        let r = t.get_ref();
        let scale = match &r.scale {
            None => DVec3::ONE,
            Some(v) => as_scale3(v.get_ref()).ok_or_else(|| {
                self.err(
                    v.span(),
                    "`transform.scale` must be a number or [x, y, z]",
                    None,
                )
            })?,
        };
        let vec = |k: &str, v: &Option<Spanned<[f64; 3]>>| -> Res<DVec3> {
            match v {
                None => Ok(DVec3::ZERO),
                Some(v) => {
                    let x = DVec3::from_array(*v.get_ref());
                    if x.is_finite() {
                        Ok(x)
                    } else {
                        Err(self.err(
                            v.span(),
                            format!("`transform.{k}` = {x} has a NaN or infinite entry"),
                            None,
                        ))
                    }
                }
            }
        };
        let rotate = vec("rotate", &r.rotate)?;
        let translate = vec("translate", &r.translate)?;
        let scale_span = r.scale.as_ref().map_or_else(|| t.span(), Spanned::span);
        if !scale.is_finite() {
            return Err(self.err(
                scale_span,
                format!("`transform.scale` = {scale} has a NaN or infinite entry"),
                None,
            ));
        }
        Transform::try_from_srt(scale, rotate, translate).map_err(|e| self.at(scale_span, e))
    }

    fn material(&self, m: &Spanned<RawMaterial>) -> Res<Material> {
        let r = m.get_ref();
        let mut out = Material::default();
        if let Some(c) = &r.color {
            out.color = self.color_param(c, "material.color")?;
        }
        if let Some(v) = &r.kd {
            out.kd = self.scalar_param(v, "material.kd", (0.0, 1.0))?;
        }
        if let Some(v) = &r.ks {
            out.ks = self.scalar_param(v, "material.ks", (0.0, 1.0))?;
        }
        if let Some(v) = &r.shininess {
            out.shininess = self.scalar_param(v, "material.shininess", (1.0, 200.0))?;
        }
        if let Some(v) = &r.mirror {
            out.mirror = self.scalar_param(v, "material.mirror", (0.0, 1.0))?;
        }
        for (k, v, dst) in [
            ("ambient", &r.ambient, &mut out.ambient),
            ("emission", &r.emission, &mut out.emission),
        ] {
            if let Some(v) = v {
                let x = *v.get_ref();
                if !(x.is_finite() && x >= 0.0) {
                    return Err(self.err(v.span(), format!("`{k}` must be finite and >= 0"), None));
                }
                *dst = x;
            }
        }
        if let Some(b) = &r.bump {
            out.bump = Some(self.bump(b)?);
        }
        if let Some(n) = &r.normal_map {
            out.normal_map = Some(self.normal_map(n)?);
        }
        Ok(out)
    }

    fn color_param(&self, v: &Spanned<toml::Value>, key: &str) -> Res<ColorParam> {
        if v.get_ref().is_table() {
            let (src, _) = self.tex_source(v, &[], key)?;
            Ok(match src {
                Source::Mapped(mapping, t) => ColorParam::Mapped {
                    mapping,
                    tex: t.color,
                },
                Source::Solid(m, t) => ColorParam::Solid {
                    texture_from_object: m,
                    tex: t.color,
                },
            })
        } else {
            Ok(ColorParam::Const(self.color(v)?))
        }
    }

    fn scalar_param(
        &self,
        v: &Spanned<toml::Value>,
        key: &str,
        default_range: (f32, f32),
    ) -> Res<ScalarParam> {
        if let Some(x) = as_f64(v.get_ref()) {
            if !x.is_finite() {
                return Err(self.err(v.span(), "must be finite", None));
            }
            return Ok(ScalarParam::Const(x as f32));
        }
        if !v.get_ref().is_table() {
            return Err(self.err(v.span(), "expected a number or a texture table", None));
        }
        let (src, t) = self.tex_source(v, &["range"], key)?;
        let range = match t.get("range") {
            Some(r) => {
                let a = as_vec(r, 2)
                    .ok_or_else(|| self.err(v.span(), "`range` must be [lo, hi]", None))?;
                if !a.iter().all(|x| x.is_finite()) {
                    return Err(self.err(v.span(), "`range` must be finite", None));
                }
                (a[0] as f32, a[1] as f32)
            }
            None => default_range,
        };
        Ok(match src {
            Source::Mapped(mapping, t) => ScalarParam::Mapped {
                mapping,
                tex: t.scalar,
                range,
            },
            Source::Solid(m, t) => ScalarParam::Solid {
                texture_from_object: m,
                tex: t.scalar,
                range,
            },
        })
    }

    fn bump(&self, v: &Spanned<toml::Value>) -> Res<Bump> {
        if !v.get_ref().is_table() {
            return Err(self.err(
                v.span(),
                "`bump` must be a texture table with `strength`",
                None,
            ));
        }
        let t = v.get_ref().as_table().expect("checked");
        let strength = match t.get("strength") {
            Some(s) => as_f64(s)
                .filter(|x| x.is_finite())
                .ok_or_else(|| self.err(v.span(), "`strength` must be a finite number", None))?,
            None => 0.05,
        };
        let mut stripped = v.get_ref().clone();
        stripped.as_table_mut().expect("table").remove("strength");
        let height = self.scalar_param(
            &Spanned::new(v.span(), stripped),
            "material.bump",
            (0.0, 1.0),
        )?;
        Ok(Bump { height, strength })
    }

    fn normal_map(&self, v: &Spanned<toml::Value>) -> Res<NormalMap> {
        let (src, t) = self.tex_source(v, &["strength"], "material.normal_map")?;
        let strength = match t.get("strength") {
            Some(s) => as_f64(s)
                .filter(|x| x.is_finite())
                .ok_or_else(|| self.err(v.span(), "`strength` must be a finite number", None))?,
            None => 1.0,
        };
        match src {
            Source::Mapped(mapping, t) => Ok(NormalMap {
                mapping,
                tex: t.color,
                strength,
            }),
            Source::Solid(..) => Err(self.err(
                v.span(),
                "a normal map needs a 2D `texture`, not a `solid`",
                None,
            )),
        }
    }

    /// Interprets a texture table: `texture` + mapping keys, or `solid` +
    /// placement keys. `extra` lists the caller's own keys.
    fn tex_source<'t>(
        &self,
        v: &'t Spanned<toml::Value>,
        extra: &[&str],
        key: &str,
    ) -> Res<(Source, &'t toml::Table)> {
        let span = v.span();
        let t = v
            .get_ref()
            .as_table()
            .ok_or_else(|| self.err(span.clone(), "expected a texture table", None))?;
        let str_of = |k: &str| -> Res<Option<&str>> {
            match t.get(k) {
                None => Ok(None),
                Some(toml::Value::String(s)) => Ok(Some(s.as_str())),
                Some(_) => Err(self.err(
                    self.key_span(span.clone(), k),
                    format!("`{k}` must be a string"),
                    None,
                )),
            }
        };
        let placement = |planar_axis: Option<&str>, planar: bool, scaled: bool| -> Res<DAffine3> {
            let scale = match t.get("scale").filter(|_| scaled) {
                None => DVec3::ONE,
                Some(s) => as_scale3(s)
                    .filter(|s| s.is_finite() && s.cmpne(DVec3::ZERO).all())
                    .ok_or_else(|| {
                        self.err(
                            self.key_span(span.clone(), "scale"),
                            "`scale` must be a non-zero number or [x, y, z]",
                            None,
                        )
                    })?,
            };
            let rot = match t.get("rotate") {
                None => DVec3::ZERO,
                Some(r) => as_vec3(r).ok_or_else(|| {
                    self.err(span.clone(), "`rotate` must be [x, y, z] degrees", None)
                })?,
            };
            let tr = match t.get("translate") {
                None => DVec3::ZERO,
                Some(r) => as_vec3(r)
                    .ok_or_else(|| self.err(span.clone(), "`translate` must be [x, y, z]", None))?,
            };
            if !(rot.is_finite() && tr.is_finite()) {
                return Err(self.err(
                    span.clone(),
                    "texture placement has a NaN or infinite entry",
                    None,
                ));
            }
            let r = rot * (std::f64::consts::PI / 180.0);
            let q = DQuat::from_euler(EulerRot::ZYX, r.z, r.y, r.x);
            let frame = match planar_axis {
                Some(a) => axis_frame(a, planar).ok_or_else(|| {
                    self.err(
                        self.key_span(span.clone(), "axis"),
                        format!("`axis` must be \"x\", \"y\" or \"z\", got '{a}'"),
                        None,
                    )
                })?,
                None => DMat3::IDENTITY,
            };
            Ok(DAffine3::from_translation(tr)
                * DAffine3::from_mat3(frame * DMat3::from_diagonal(scale) * DMat3::from_quat(q)))
        };
        match (str_of("texture")?, str_of("solid")?) {
            (Some(_), Some(_)) => Err(self.err(
                span,
                "give either `texture` (2D) or `solid` (3D), not both",
                None,
            )),
            (None, None) => Err(self.err(
                span,
                "a texture table needs `texture = NAME` (2D) or `solid = NAME` (3D)",
                None,
            )),
            (Some(name), None) => {
                let mapping_name = str_of("mapping")?.unwrap_or("uv");
                let is_uv = mapping_name == "uv";
                let is_image = is_image_path(name);
                let is_graph = self.is_graph(name);
                let mut allowed: Vec<&str> = vec!["texture", "mapping", "scale", "offset"];
                if is_image {
                    allowed.extend(["filter", "wrap", "border", "mipmap", "data"]);
                }
                if is_graph {
                    allowed.push("output");
                }
                if !is_uv {
                    allowed.extend(["rotate", "translate", "axis"]);
                }
                allowed.extend_from_slice(extra);
                self.check_keys(span.clone(), t, &allowed)?;
                let axis = str_of("axis")?;
                let st_scale = match t.get("scale") {
                    None => DVec2::ONE,
                    Some(s) => as_f64(s)
                        .map(DVec2::splat)
                        .or_else(|| as_vec(s, 2).map(|a| DVec2::new(a[0], a[1])))
                        .filter(|s| s.is_finite())
                        .ok_or_else(|| {
                            self.err(
                                self.key_span(span.clone(), "scale"),
                                "`scale` (texture repeats) must be a number or [ss, st]",
                                None,
                            )
                        })?,
                };
                let st_offset = match t.get("offset") {
                    None => DVec2::ZERO,
                    Some(s) => as_vec(s, 2)
                        .map(|a| DVec2::new(a[0], a[1]))
                        .filter(|s| s.is_finite())
                        .ok_or_else(|| {
                            self.err(
                                self.key_span(span.clone(), "offset"),
                                "`offset` must be [ds, dt]",
                                None,
                            )
                        })?,
                };
                let kind = match MappingKind::ALL.iter().find(|k| k.name() == mapping_name) {
                    Some(k) => *k,
                    None => {
                        return Err(self.name_err(
                            self.key_span(span.clone(), "mapping"),
                            "mapping",
                            mapping_name,
                            &MAPPINGS,
                        ))
                    }
                };
                let placed = match kind {
                    MappingKind::Uv => DAffine3::IDENTITY,
                    MappingKind::Planar => placement(Some(axis.unwrap_or("z")), true, false)?,
                    MappingKind::Cylindrical | MappingKind::Spherical => {
                        placement(Some(axis.unwrap_or("y")), false, false)?
                    }
                    MappingKind::Box => placement(None, false, false)?,
                };
                let mapping = Mapping::new(kind)
                    .with_transform(placed)
                    .with_st(st_scale, st_offset);
                let name_span = self.value_span(span.clone(), name);
                let tex = if is_image {
                    self.image_texture(name_span, name, t, &format!("{key}.texture"))?
                } else if is_graph {
                    let (g, output) =
                        self.graph(name_span.clone(), name, t, &format!("{key}.texture"))?;
                    library::graph_2d(&g, output, self.seed).map_err(|e| {
                        self.graph_err(name_span, &format!("{key}.texture"), name, e)
                    })?
                } else {
                    self.lookup(name_span, lookup_2d(name, self.seed))?
                };
                Ok((Source::Mapped(mapping, tex), t))
            }
            (None, Some(name)) => {
                let mut allowed = vec!["solid", "scale", "rotate", "translate"];
                if self.is_graph(name) {
                    allowed.push("output");
                }
                allowed.extend_from_slice(extra);
                self.check_keys(span.clone(), t, &allowed)?;
                let m = placement(None, false, true)?;
                let tex = self.solid(
                    self.value_span(span.clone(), name),
                    name,
                    t,
                    &format!("{key}.solid"),
                )?;
                Ok((Source::Solid(m, tex), t))
            }
        }
    }

    /// An image file as a table texture: `filter` (default bilinear), `wrap`
    /// (default repeat), `border` colour, `mipmap` (default true), `data`
    /// (default false: decode sRGB; true: the texels are linear data).
    fn image_texture(
        &self,
        span: Range<usize>,
        name: &str,
        t: &toml::Table,
        key: &str,
    ) -> Res<crate::texture::library::Tex2> {
        use proctex::table::{ColorSpace, Filter, Wrap, WrapMode, FILTER_NAMES, WRAP_NAMES};
        let get_str = |k: &str, default: &'static str| -> Res<String> {
            match t.get(k) {
                None => Ok(default.to_owned()),
                Some(toml::Value::String(s)) => Ok(s.clone()),
                Some(_) => Err(self.err(span.clone(), format!("`{k}` must be a string"), None)),
            }
        };
        let get_bool = |k: &str, default: bool| -> Res<bool> {
            match t.get(k) {
                None => Ok(default),
                Some(toml::Value::Boolean(b)) => Ok(*b),
                Some(_) => {
                    Err(self.err(span.clone(), format!("`{k}` must be true or false"), None))
                }
            }
        };
        let filter_name = get_str("filter", "bilinear")?;
        let filter: Filter = filter_name.parse().map_err(|_| {
            let names: Vec<&str> = FILTER_NAMES.split(", ").collect();
            self.name_err(span.clone(), "filter", &filter_name, &names)
        })?;
        let wrap_name = get_str("wrap", "repeat")?;
        let wrap: Wrap = wrap_name.parse().map_err(|_| {
            let names: Vec<&str> = WRAP_NAMES.split(", ").collect();
            self.name_err(span.clone(), "wrap mode", &wrap_name, &names)
        })?;
        let border = match t.get("border") {
            None => Vec3::ZERO,
            Some(b) => self.color(&Spanned::new(span.clone(), b.clone()))?,
        };
        let space = if get_bool("data", false)? {
            ColorSpace::Linear
        } else {
            ColorSpace::Srgb
        };
        let path = self.base.join(name);
        let img = proctex::table::load(&path, Some(space)).map_err(|e| {
            self.err(
                span.clone(),
                format!("`{key}`: texture '{name}' fails to load: {e}"),
                None,
            )
        })?;
        let tex = Arc::new(crate::texture::TableTex::new(
            img.texture,
            filter,
            WrapMode::uniform(wrap).with_border(border.extend(1.0)),
            get_bool("mipmap", true)?,
        ));
        Ok(crate::texture::library::Tex2 {
            color: tex.clone(),
            scalar: tex,
        })
    }

    /// Whether texture `name` is a description: embedded in the scene
    /// (`[texture.NAME]`, which shadows a preset of the same name) or a
    /// `.toml` file.
    fn is_graph(&self, name: &str) -> bool {
        self.graphs.contains_key(name) || name.to_ascii_lowercase().ends_with(".toml")
    }

    /// The checked description `name` (embedded or a file relative to the
    /// scene) and the `output` the table picks.
    fn graph<'t>(
        &self,
        span: Range<usize>,
        name: &str,
        t: &'t toml::Table,
        key: &str,
    ) -> Res<(std::borrow::Cow<'_, proctex_graph::Graph>, Option<&'t str>)> {
        let output = match t.get("output") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.as_str()),
            Some(_) => {
                return Err(self.err(
                    self.key_span(span, "output"),
                    "`output` must be a string (an output name of the description)",
                    None,
                ))
            }
        };
        if let Some(g) = self.graphs.get(name) {
            return Ok((std::borrow::Cow::Borrowed(g), output));
        }
        let path = self.base.join(name);
        let src = std::fs::read_to_string(&path).map_err(|e| {
            self.err(
                span.clone(),
                format!(
                    "`{key}`: cannot read texture file '{}': {e}",
                    path.display()
                ),
                Some("description paths are relative to the scene file".into()),
            )
        })?;
        self.files.borrow_mut().push(name.to_owned());
        let ovr: Vec<_> = self
            .graph_overrides(name)
            .into_iter()
            .filter(|o| o.start.is_some())
            .collect();
        let mut g = proctex_graph::Graph::parse_with(&path.display().to_string(), &src, &[], &ovr)
            .map_err(|e| self.graph_err(span, key, name, e))?;
        // The description's own relative paths (image nodes) are relative
        // to its folder.
        g.base_dir = Some(proctex_graph::parse::base_dir_of(&path));
        Ok((std::borrow::Cow::Owned(g), output))
    }

    fn graph_err(
        &self,
        span: Range<usize>,
        key: &str,
        name: &str,
        e: proctex_graph::GraphError,
    ) -> RenderError {
        let (line, col) = line_col(self.src, span.start);
        RenderError::TextureGraph {
            location: format!("{}:{line}:{col}", self.name),
            key: key.to_owned(),
            name: name.to_owned(),
            source: Box::new(e),
        }
    }

    /// A solid texture: an embedded or file description evaluated at 3D
    /// points, else a name from [`library::lookup_3d`].
    fn solid(
        &self,
        span: Range<usize>,
        name: &str,
        t: &toml::Table,
        key: &str,
    ) -> Res<crate::texture::library::Tex3> {
        if self.is_graph(name) {
            let (g, output) = self.graph(span.clone(), name, t, key)?;
            return library::graph_3d(&g, output, self.seed)
                .map_err(|e| self.graph_err(span, key, name, e));
        }
        lookup_3d(name, self.seed).map_err(|e| self.lookup_err(span, e, HINT_3D))
    }

    /// The span of the string value `"name"` inside `span`, or `span`.
    fn value_span(&self, span: Range<usize>, name: &str) -> Range<usize> {
        let s = &self.src[span.clone()];
        let quoted = format!("\"{name}\"");
        s.find(&quoted).map_or(span.clone(), |i| {
            span.start + i..span.start + i + quoted.len()
        })
    }

    fn fog(&self, f: &Spanned<RawFog>) -> Res<Fog> {
        let r = f.get_ref();
        let (lo, hi) = (DVec3::from_array(r.min), DVec3::from_array(r.max));
        if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
            return Err(self.err(
                f.span(),
                "fog needs finite `min` < `max` on every axis",
                None,
            ));
        }
        let name = r.density.get_ref();
        let tex = self.solid(r.density.span(), name, &toml::Table::new(), "fog.density")?;
        let scale = r.scale.unwrap_or(1.0);
        if !(scale.is_finite() && scale > 0.0) {
            return Err(self.err(f.span(), "fog `scale` must be finite and > 0", None));
        }
        let sigma = r.sigma.as_ref().map_or(Ok(1.0), |s| {
            let x = *s.get_ref();
            if x.is_finite() && x >= 0.0 {
                Ok(x)
            } else {
                Err(self.err(s.span(), "`sigma` must be finite and >= 0", None))
            }
        })?;
        let steps = r.steps.as_ref().map_or(Ok(48), |s| {
            let x = *s.get_ref();
            if (1..=1024).contains(&x) {
                Ok(x)
            } else {
                Err(self.err(s.span(), "`steps` must be in 1..=1024", None))
            }
        })?;
        let color = r
            .color
            .as_ref()
            .map_or(Ok(Vec3::splat(0.8)), |c| self.color(c))?;
        Ok(Fog {
            region: Aabb { min: lo, max: hi },
            density: Arc::new(ScalarAsField(tex.scalar)),
            texture_from_world: DAffine3::from_scale(DVec3::splat(scale)),
            sigma,
            color,
            steps,
        })
    }
}

/// Help line for an unknown 2D texture name.
const HINT_2D: &str = "`proctex list` shows the 2D textures; a `[texture.NAME]` table or a .toml/.png path also works";
/// Help line for an unknown solid texture name.
const HINT_3D: &str = "a solid is one of the names above, a `[texture.NAME]` table or a .toml description file evaluated at 3D points";

fn is_image_path(name: &str) -> bool {
    let l = name.to_ascii_lowercase();
    [".png", ".jpg", ".jpeg", ".exr"]
        .iter()
        .any(|e| l.ends_with(e))
}

enum Source {
    Mapped(Mapping, crate::texture::library::Tex2),
    Solid(DAffine3, crate::texture::library::Tex3),
}

/// A solid scalar texture read as a plain field (no footprint), for fog.
struct ScalarAsField(Arc<dyn crate::texture::ScalarTex3>);

impl proctex::field::Field<DVec3> for ScalarAsField {
    fn sample(&self, p: glam::Vec3) -> f32 {
        self.sample64(p.as_dvec3())
    }
    fn sample64(&self, p: DVec3) -> f32 {
        self.0.value(&crate::texture::TexCoord3 {
            p,
            ..Default::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
fov = 40

[render]
size = [64, 48]
spp = 2
ambient = 0.1

[[light]]
type = "point"
position = [2, 4, 3]
intensity = [30, 30, 30]

[[object]]
name = "floor"
shape = { type = "plane" }
material = { color = { texture = "checker", mapping = "planar", axis = "y" }, kd = 0.9 }

[[object]]
name = "ball"
shape = { type = "sphere", radius = 0.5 }
transform = { translate = [0, 0.5, 0] }
material = { color = { texture = "uv-grid", mapping = "uv", scale = [2, 1] }, ks = { texture = "checker", range = [0.1, 0.9] }, bump = { texture = "checker", strength = 0.01 } }
"#;

    fn parse_str(s: &str) -> Result<Scene, RenderError> {
        parse(s, "test.toml", Path::new("."))
    }

    fn message(s: &str) -> String {
        match parse_str(s) {
            Ok(_) => panic!("expected an error"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn a_good_scene_parses() {
        let s = parse_str(GOOD).unwrap();
        assert_eq!(s.objects.len(), 2);
        assert_eq!(s.size, (64, 48));
        assert_eq!(s.spp, 2);
        assert_eq!(s.objects[1].name, "ball");
    }

    #[test]
    fn locations_and_suggestions() {
        let m = message(&GOOD.replace("radius = 0.5", "radus = 0.5"));
        assert!(m.starts_with("test.toml:24:"), "{m}");
        assert!(m.contains("did you mean `radius`?"), "{m}");
        let m = message(&GOOD.replace("\"uv-grid\"", "\"uv-gird\""));
        assert!(
            m.contains("did you mean 'uv-grid'?") && m.starts_with("test.toml:26:"),
            "{m}"
        );
        let m = message(&GOOD.replace("type = \"sphere\"", "type = \"sphear\""));
        assert!(m.contains("did you mean 'sphere'?"), "{m}");
        let m = message(&GOOD.replace("mapping = \"planar\"", "mapping = \"plnar\""));
        assert!(m.contains("did you mean 'planar'?"), "{m}");
        let m = message(&GOOD.replace("[camera]", "[camra]"));
        assert!(
            m.contains("did you mean `camera`?") || m.contains("missing field"),
            "{m}"
        );
    }

    #[test]
    fn invalid_values_are_errors_at_their_place() {
        let m = message(&GOOD.replace("radius = 0.5", "radius = 0"));
        assert!(
            m.contains("sphere.radius") && m.starts_with("test.toml:24:"),
            "{m}"
        );
        let m = message(&GOOD.replace("look_at = [0, 0.5, 0]", "look_at = [0, 1, 5]"));
        assert!(m.contains("degenerate"), "{m}");
        let m = message(&GOOD.replace("translate = [0, 0.5, 0]", "translate = [0, nan, 0]"));
        assert!(m.contains("NaN"), "{m}");
        let m = message(&GOOD.replace(
            "type = \"plane\"",
            "type = \"mesh\", file = \"missing.obj\"",
        ));
        assert!(
            m.contains("cannot load mesh") && m.contains("missing.obj"),
            "{m}"
        );
        let m = message(&GOOD.replace("type = \"plane\"", "type = \"plane\", radius = 2"));
        assert!(m.contains("does not apply to a plane"), "{m}");
        let m = message(&GOOD.replace("scale = [2, 1] }", "scale = [2, 1], rotate = [0, 0, 0] }"));
        assert!(m.contains("unknown key `rotate`"), "{m}");
        let m = message(&GOOD.replace("position = [2, 4, 3]", "position = [2, 4]"));
        assert!(m.starts_with("test.toml:"), "{m}");
    }

    /// A scene whose ball uses an embedded description (`[texture.ramp]`)
    /// as colour and as solid kD.
    const EMBEDDED: &str = r#"
[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
fov = 40

[[object]]
name = "ball"
shape = { type = "sphere", radius = 0.5 }
material = { color = { texture = "ramp" }, kd = { solid = "ramp", output = "height" } }

[texture.ramp]
version = 1
[texture.ramp.output]
color = "grey"
height = "x"
[texture.ramp.nodes.x]
type = "coordinate"
axis = "x"
[texture.ramp.nodes.grey]
type = "grey"
input = "x"
"#;

    fn ctx_uv(u: f64, v: f64, p: DVec3) -> crate::texture::TexCtx {
        crate::texture::TexCtx::point(p, DVec3::Z, DVec2::new(u, v), DVec3::X, DVec3::Y)
    }

    #[test]
    fn embedded_descriptions_are_textures_and_solids() {
        let s = parse_str(EMBEDDED).unwrap();
        let m = &s.objects[0].material;
        // uv mapping: st = (u, 1 - v); the graph's x coordinate shown as grey.
        let c = m.color.eval(&ctx_uv(0.25, 0.5, DVec3::ZERO));
        assert!((c - Vec3::splat(0.25)).abs().max_element() < 1e-6, "{c}");
        // As a solid, the `height` output at the object-space point, in the
        // default kD range [0, 1].
        let kd = m.kd.eval(&ctx_uv(0.0, 0.0, DVec3::new(0.375, 0.1, 0.2)));
        assert!((kd - 0.375).abs() < 1e-6, "{kd}");
    }

    #[test]
    fn embedded_description_errors_point_into_the_scene() {
        let bad = EMBEDDED.replace("axis = \"x\"", "axsi = \"x\"");
        let e = parse_str(&bad).err().unwrap();
        let m = e.to_string();
        // `axsi` is on line 19, column 1 of the scene.
        assert!(
            m.contains("test.toml:19:1") && m.contains("did you mean `axis`?"),
            "{m}"
        );
        assert!(matches!(e, RenderError::TextureGraph { .. }), "{m}");
        // An `output` the description does not have.
        let m = message(&EMBEDDED.replace("output = \"height\"", "output = \"heigth\""));
        assert!(
            m.contains("heigth") && m.starts_with("test.toml:10:"),
            "{m}"
        );
        // `output` on a preset texture is an unknown key.
        let m = message(&EMBEDDED.replace("solid = \"ramp\"", "solid = \"wood\""));
        assert!(m.contains("unknown key `output`"), "{m}");
    }

    #[test]
    fn description_files_relative_to_the_scene() {
        let dir = tempfile::tempdir().unwrap();
        let tex = "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"perlin\"\nfrequency = 4\n";
        std::fs::create_dir(dir.path().join("tex")).unwrap();
        std::fs::write(dir.path().join("tex/noise.toml"), tex).unwrap();
        let scene = GOOD.replace("texture = \"uv-grid\"", "texture = \"tex/noise.toml\"");
        let path = dir.path().join("scene.toml");
        std::fs::write(&path, &scene).unwrap();
        assert!(load(&path).is_ok());
        // Also as a solid.
        std::fs::write(
            &path,
            GOOD.replace(
                "texture = \"uv-grid\", mapping = \"uv\", scale = [2, 1]",
                "solid = \"tex/noise.toml\"",
            ),
        )
        .unwrap();
        assert!(load(&path).is_ok());
        // A missing file names the path and the scene key, at the reference.
        std::fs::write(&path, scene.replace("noise.toml", "nosie.toml")).unwrap();
        let m = load(&path).err().unwrap().to_string();
        assert!(
            m.contains("scene.toml:26:")
                && m.contains("material.color.texture")
                && m.contains("nosie.toml"),
            "{m}"
        );
        // A broken description keeps its own file, line, column and
        // suggestion.
        std::fs::write(
            dir.path().join("tex/noise.toml"),
            tex.replace("frequency", "frequncy"),
        )
        .unwrap();
        std::fs::write(&path, &scene).unwrap();
        let m = load(&path).err().unwrap().to_string();
        assert!(
            m.contains("scene.toml:26:")
                && m.contains("noise.toml:5:1")
                && m.contains("did you mean `frequency`?"),
            "{m}"
        );
    }

    #[test]
    fn line_columns() {
        assert_eq!(line_col("ab\ncd\nef", 0), (1, 1));
        assert_eq!(line_col("ab\ncd\nef", 4), (2, 2));
        assert_eq!(line_col("ab\ncd\nef", 100), (3, 3));
    }

    #[test]
    fn suggestions_from_toml_messages() {
        assert_eq!(
            with_suggestion("unknown field `radus`, expected one of `type`, `radius`, `min`"),
            "unknown field `radus`, expected one of `type`, `radius`, `min` (did you mean `radius`?)"
        );
        assert_eq!(with_suggestion("invalid type"), "invalid type");
    }

    fn parse_set(src: &str, sets: &[&str]) -> Result<Scene, RenderError> {
        let sets: Vec<String> = sets.iter().map(|s| (*s).to_owned()).collect();
        parse_with(src, "test.toml", Path::new("."), &sets)
    }

    fn set_message(src: &str, sets: &[&str]) -> String {
        match parse_set(src, sets) {
            Ok(_) => panic!("expected an error for {sets:?}"),
            Err(e) => e.to_string(),
        }
    }

    /// A 12x8, 1 spp rendering (for comparing scenes).
    fn pixels(s: &Scene) -> Vec<Vec3> {
        let opts = crate::RenderOptions {
            width: 12,
            height: 8,
            spp: 1,
            seed: 0,
        };
        crate::render(s, &opts, None).unwrap().pixels
    }

    /// Scene keys set with `--set` give the scene the edited file gives,
    /// entries picked by index or by name alike.
    #[test]
    fn set_scene_keys_equal_the_edited_file() {
        let edited = GOOD
            .replace("fov = 40", "fov = 30")
            .replace("kd = 0.9", "kd = 0.4");
        let want = pixels(&parse_str(&edited).unwrap());
        assert_ne!(want, pixels(&parse_str(GOOD).unwrap()));
        for sets in [
            ["camera.fov=30", "object.floor.material.kd=0.4"],
            ["camera.fov = 30", "object.0.material.kd=0.4"],
        ] {
            assert!(pixels(&parse_set(GOOD, &sets).unwrap()) == want, "{sets:?}");
        }
        // A later override wins; a missing table is created.
        let s = parse_set(GOOD, &["render.spp=3", "render.spp=5"]).unwrap();
        assert_eq!(s.spp, 5);
        let s = parse_set(EMBEDDED, &["render.size=[8, 4]"]).unwrap();
        assert_eq!(s.size, (8, 4));
    }

    /// `texture.NAME.NODE.KEY` changes an embedded description as editing
    /// it does; the full TOML path (with `nodes.`) is the same override.
    #[test]
    fn set_texture_parameters() {
        let edited = EMBEDDED.replace("axis = \"x\"", "axis = \"y\"");
        let want = pixels(&parse_str(&edited).unwrap());
        assert_ne!(want, pixels(&parse_str(EMBEDDED).unwrap()));
        for set in ["texture.ramp.x.axis=y", "texture.ramp.nodes.x.axis=\"y\""] {
            assert!(
                pixels(&parse_set(EMBEDDED, &[set]).unwrap()) == want,
                "{set}"
            );
        }
        // A bad value: the description's own message, at the override.
        let e = parse_set(EMBEDDED, &["camera.fov=41", "texture.ramp.x.axis=w"]).unwrap_err();
        let RenderError::TextureGraph { source, key, .. } = &e else {
            panic!("{e}");
        };
        assert_eq!(key, "texture.ramp");
        let p = &source.problems[0];
        assert_eq!(p.kind, proctex_graph::ErrorKind::OutOfRange, "{e}");
        // Both overrides are listed after the 22 lines of the file and the
        // section's header: the second is on line 25.
        assert_eq!(p.line, 25, "{e}");
        let m = set_message(EMBEDDED, &["texture.ramp.x.axsi=y"]);
        assert!(
            m.contains("unknown key `axsi`") && m.contains("did you mean `axis`?"),
            "{m}"
        );
        let m = set_message(EMBEDDED, &["texture.rmap.x.axis=y"]);
        assert!(
            m.contains("no texture description `rmap`")
                && m.contains("did you mean `texture.ramp`?"),
            "{m}"
        );
    }

    #[test]
    fn bad_set_overrides_name_the_key() {
        // Values are checked as in the file, the message naming the key.
        let m = set_message(GOOD, &["camera.fov=500"]);
        assert!(
            m.contains("--set `camera.fov`") && m.contains("(0, 179]"),
            "{m}"
        );
        // The location is the override's line (past the file's 26 lines).
        assert!(m.starts_with("test.toml:28:"), "{m}");
        let m = set_message(GOOD, &["camera.fvo=30"]);
        assert!(
            m.contains("unknown field `fvo`") && m.contains("did you mean `fov`?"),
            "{m}"
        );
        let m = set_message(GOOD, &["object.2.material.kd=1"]);
        assert!(
            m.contains("no entry `2`") && m.contains("0..=1") && m.contains("floor, ball"),
            "{m}"
        );
        let m = set_message(GOOD, &["light.0.direction=[0, -1, 0]"]);
        assert!(
            m.contains("--set `light.0.direction`: a point light takes `position`"),
            "{m}"
        );
        let m = set_message(GOOD, &["camera=5"]);
        assert!(
            m.ends_with("invalid type: integer `5`, expected a table"),
            "{m}"
        );
        let m = set_message(GOOD, &["camera.fov.x=1"]);
        assert!(
            m.contains("`camera.fov` is a value (integer), not a table"),
            "{m}"
        );
        for bad in [
            "camera.fov",
            "=1",
            "camera..fov=1",
            "camera.fov=a b",
            "texture.ramp",
        ] {
            let m = set_message(GOOD, &[bad]);
            assert!(m.contains("--set"), "{bad}: {m}");
        }
    }
}
