//! The 3D preview: the texture on a sphere, a plane or a cube, ray-traced
//! by `proctex-render` in progressive passes (a small image first, then
//! larger ones, the last with 4 samples per pixel).
//!
//! The colour comes from the shown output through a chosen mapping (or as a
//! solid texture at the object-space point); the bump height from the
//! description's height output (else the colour's luminance) with an
//! adjustable strength. The textures are wrapped so that once the request's
//! [`Token`] stops, every lookup returns 0 at once: the render then
//! finishes in the time its geometry takes and its image is dropped.

use crate::cancel::{Stop, Token};
use glam::{DAffine3, DVec2, DVec3, Vec3};
use proctex::field::{ValueGrad2, ValueGrad3};
use proctex_graph::Graph;
use proctex_render::camera::Camera;
use proctex_render::geom::Transform;
use proctex_render::light::Light;
use proctex_render::material::Material;
use proctex_render::scene::{Background, Object, Scene};
use proctex_render::shape::{Cuboid, Plane, Shape, Sphere};
use proctex_render::texture::library::{graph_2d, graph_3d, Tex2, Tex3};
use proctex_render::texture::{
    Bump, ColorParam, ColorTex2, ColorTex3, Mapping, MappingKind, ScalarParam, ScalarTex2,
    ScalarTex3, TexCoord2, TexCoord3,
};
use proctex_render::{render, RenderOptions};
use serde::Deserialize;
use std::sync::Arc;

/// The passes: width, height, samples per pixel.
pub const PASSES: [(u32, u32, u32); 4] =
    [(120, 90, 1), (240, 180, 1), (480, 360, 1), (480, 360, 4)];

/// The object shown.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Hash)]
#[serde(rename_all = "lowercase")]
pub enum ShapeKind {
    /// A unit sphere.
    Sphere,
    /// The infinite ground plane.
    Plane,
    /// A cube, turned to show three faces.
    Cube,
}

/// How the texture is put on the object.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Hash)]
#[serde(rename_all = "lowercase")]
pub enum MapKind {
    /// The shape's own `(u, v)`.
    Uv,
    /// Projection along the view axis (the ground's own plane for the plane).
    Planar,
    /// Around the vertical axis.
    Cylindrical,
    /// Longitude and latitude.
    Spherical,
    /// Planar per cube face.
    Box,
    /// A solid texture: the object carved from a block of it.
    Solid,
}

/// The 3D view's own options.
#[derive(Clone, Debug, Deserialize)]
pub struct Options3d {
    /// The object.
    pub shape: ShapeKind,
    /// The mapping.
    pub mapping: MapKind,
    /// Texture repeats across the object (multiplies the scale).
    #[serde(default = "one")]
    pub repeat: f64,
    /// Bump strength (0: no bump).
    #[serde(default)]
    pub bump: f64,
    /// Which pass, `0..PASSES.len()`.
    #[serde(default)]
    pub pass: usize,
}

fn one() -> f64 {
    1.0
}

/// The textures of one description (built once per edit).
pub struct Textures {
    flat: Option<(Tex2, Tex2)>,
    solid: Option<(Tex3, Tex3)>,
}

/// Builds the colour and height textures of `graph` (`output`: the shown
/// output; `height`: the bump's scalar output, if the description has one).
///
/// # Errors
/// A graph error's summary (an output that does not compile).
pub fn textures(
    graph: &Graph,
    output: Option<&str>,
    height: Option<&str>,
    seed: u64,
    solid: bool,
) -> Result<Textures, String> {
    let seed = proctex::Seed(seed);
    let err = |e: proctex_graph::GraphError| e.summary();
    let h = height.or(output);
    Ok(if solid {
        Textures {
            flat: None,
            solid: Some((
                graph_3d(graph, output, seed).map_err(err)?,
                graph_3d(graph, h, seed).map_err(err)?,
            )),
        }
    } else {
        Textures {
            flat: Some((
                graph_2d(graph, output, seed).map_err(err)?,
                graph_2d(graph, h, seed).map_err(err)?,
            )),
            solid: None,
        }
    })
}

/// A texture that reads 0 once its token stops.
struct Stoppable<T: ?Sized> {
    inner: Arc<T>,
    token: Token,
}

impl<T: ColorTex2 + ?Sized> ColorTex2 for Stoppable<T> {
    fn color(&self, tc: &TexCoord2) -> Vec3 {
        if self.token.stop().is_some() {
            return Vec3::ZERO;
        }
        self.inner.color(tc)
    }
}

impl<T: ScalarTex2 + ?Sized> ScalarTex2 for Stoppable<T> {
    fn value(&self, tc: &TexCoord2) -> f32 {
        if self.token.stop().is_some() {
            return 0.0;
        }
        self.inner.value(tc)
    }
    fn grad(&self, tc: &TexCoord2) -> ValueGrad2 {
        if self.token.stop().is_some() {
            return ValueGrad2::default();
        }
        self.inner.grad(tc)
    }
}

impl<T: ColorTex3 + ?Sized> ColorTex3 for Stoppable<T> {
    fn color(&self, tc: &TexCoord3) -> Vec3 {
        if self.token.stop().is_some() {
            return Vec3::ZERO;
        }
        self.inner.color(tc)
    }
}

impl<T: ScalarTex3 + ?Sized> ScalarTex3 for Stoppable<T> {
    fn value(&self, tc: &TexCoord3) -> f32 {
        if self.token.stop().is_some() {
            return 0.0;
        }
        self.inner.value(tc)
    }
    fn grad(&self, tc: &TexCoord3) -> ValueGrad3 {
        if self.token.stop().is_some() {
            return ValueGrad3::default();
        }
        self.inner.grad(tc)
    }
}

fn wrap<T: ?Sized>(inner: &Arc<T>, token: &Token) -> Stoppable<T> {
    Stoppable {
        inner: inner.clone(),
        token: token.clone(),
    }
}

fn rerr(e: proctex_render::RenderError) -> String {
    e.to_string()
}

/// The scene for `opts`: the object, a key and a fill light, a dark
/// backdrop. `scale` is the texture's domain extent (the 2D view's height).
fn scene(tex: &Textures, opts: &Options3d, scale: f64, token: &Token) -> Result<Scene, String> {
    let k = scale * opts.repeat;
    let (shape, transform, camera) = match opts.shape {
        ShapeKind::Sphere => (
            Shape::Sphere(Sphere::try_new(1.0).map_err(rerr)?),
            Transform::IDENTITY,
            Camera::try_new(DVec3::new(0.0, 0.9, 3.6), DVec3::ZERO, DVec3::Y, 36.0),
        ),
        ShapeKind::Plane => (
            Shape::Plane(Plane),
            Transform::IDENTITY,
            Camera::try_new(
                DVec3::new(0.0, 1.3, 2.6),
                DVec3::new(0.0, 0.0, -0.6),
                DVec3::Y,
                50.0,
            ),
        ),
        ShapeKind::Cube => (
            Shape::Cuboid(Cuboid::try_new(DVec3::splat(-0.75), DVec3::splat(0.75)).map_err(rerr)?),
            Transform::try_from_srt(DVec3::ONE, DVec3::new(-20.0, 35.0, 0.0), DVec3::ZERO)
                .map_err(rerr)?,
            Camera::try_new(DVec3::new(0.0, 0.9, 3.8), DVec3::ZERO, DVec3::Y, 36.0),
        ),
    };
    let camera = camera.map_err(rerr)?;
    // Object space to texture space: the object's 2-unit extent spans the
    // texture's `k`; the plane's texture lies in its own x-z plane.
    let place = if opts.shape == ShapeKind::Plane {
        DAffine3::from_mat3(glam::DMat3::from_cols(DVec3::X, DVec3::Z, DVec3::NEG_Y) * (k / 2.0))
    } else {
        DAffine3::from_scale(DVec3::splat(k / 2.0))
    };
    let mapping = |kind: MapKind| -> Mapping {
        match kind {
            MapKind::Uv => {
                // The sphere's u runs around (2 pi), v pole to pole (pi).
                let s = match opts.shape {
                    ShapeKind::Sphere => DVec2::new(2.0 * k, k),
                    ShapeKind::Plane => DVec2::splat(k / 2.0),
                    ShapeKind::Cube => DVec2::splat(k),
                };
                Mapping::UV.with_st(s, DVec2::ZERO)
            }
            MapKind::Planar => Mapping::new(MappingKind::Planar).with_transform(place),
            MapKind::Cylindrical => Mapping::new(MappingKind::Cylindrical).with_transform(place),
            MapKind::Spherical => Mapping::new(MappingKind::Spherical).with_transform(place),
            MapKind::Box | MapKind::Solid => Mapping::new(MappingKind::Box).with_transform(place),
        }
    };
    let (color, height) = match (&tex.flat, &tex.solid) {
        (_, Some((c, h))) => (
            ColorParam::Solid {
                texture_from_object: place,
                tex: Arc::new(wrap(&c.color, token)),
            },
            ScalarParam::Solid {
                texture_from_object: place,
                tex: Arc::new(wrap(&h.scalar, token)),
                range: (0.0, 1.0),
            },
        ),
        (Some((c, h)), None) => {
            let m = mapping(opts.mapping);
            (
                ColorParam::Mapped {
                    mapping: m.clone(),
                    tex: Arc::new(wrap(&c.color, token)),
                },
                ScalarParam::Mapped {
                    mapping: m,
                    tex: Arc::new(wrap(&h.scalar, token)),
                    range: (0.0, 1.0),
                },
            )
        }
        (None, None) => return Err("no texture".into()),
    };
    let material = Material {
        color,
        kd: ScalarParam::Const(0.9),
        ks: ScalarParam::Const(0.25),
        shininess: ScalarParam::Const(48.0),
        ambient: 1.0,
        bump: (opts.bump > 0.0).then(|| Bump {
            height,
            strength: opts.bump * 0.05,
        }),
        ..Material::default()
    };
    Ok(Scene {
        camera,
        lights: vec![
            Light::try_point(DVec3::new(-3.0, 4.5, 4.5), Vec3::splat(38.0)).map_err(rerr)?,
            Light::try_directional(DVec3::new(1.0, -0.6, -1.0), Vec3::splat(0.25)).map_err(rerr)?,
        ],
        objects: vec![Object::new("object", shape, transform, material)],
        ambient: Vec3::splat(0.06),
        background: Background {
            top: Vec3::new(0.05, 0.055, 0.07),
            bottom: Vec3::new(0.012, 0.013, 0.016),
        },
        fog: None,
        size: (PASSES[3].0, PASSES[3].1),
        spp: 1,
    })
}

/// One rendered pass.
pub struct Pass {
    /// RGBA bytes, row 0 on top.
    pub rgba: Vec<u8>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// Why a pass has no picture.
#[derive(Debug)]
pub enum PassError {
    /// Stopped by its token.
    Stopped(Stop),
    /// The scene could not be built (a message).
    Scene(String),
}

/// Renders pass `opts.pass`.
///
/// # Errors
/// [`PassError::Stopped`] when the token stopped it, [`PassError::Scene`]
/// for a scene that cannot be built.
pub fn render_pass(
    tex: &Textures,
    opts: &Options3d,
    scale: f64,
    token: &Token,
) -> Result<Pass, PassError> {
    let (w, h, spp) = PASSES[opts.pass.min(PASSES.len() - 1)];
    let scene = scene(tex, opts, scale, token).map_err(PassError::Scene)?;
    let img = render(
        &scene,
        &RenderOptions {
            width: w,
            height: h,
            spp,
            seed: 0,
        },
        None,
    )
    .map_err(|e| PassError::Scene(rerr(e)))?;
    if let Some(stop) = token.stop() {
        return Err(PassError::Stopped(stop));
    }
    let rgb = img.to_srgb8();
    let mut rgba = Vec::with_capacity(rgb.len() / 3 * 4);
    for px in rgb.chunks_exact(3) {
        rgba.extend_from_slice(px);
        rgba.push(255);
    }
    Ok(Pass {
        rgba,
        width: w,
        height: h,
    })
}
