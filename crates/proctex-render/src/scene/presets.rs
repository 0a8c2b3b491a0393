//! Built-in scenes: `basic` (every shape, plain materials), `lecture`,
//! `mappings`, `aliasing`. Each builds with no files from the user.

use super::{Background, Object, Scene};
use crate::camera::Camera;
use crate::error::RenderError;
use crate::geom::Transform;
use crate::light::Light;
use crate::material::Material;
use crate::shape::{Cuboid, Cylinder, Mesh, Plane, Shape, Sphere};
use crate::texture::library::lookup_2d;
use crate::texture::{ColorParam, Mapping, MappingKind, ScalarParam};
use glam::{DAffine3, DMat3, DVec3, Vec3};
use proctex::Seed;
use std::sync::Arc;

/// A built-in scene.
#[derive(Clone, Copy, Debug)]
pub struct ScenePreset {
    /// Name (`lecture`).
    pub name: &'static str,
    /// One-line description.
    pub summary: &'static str,
    build: fn(Seed) -> Result<Scene, RenderError>,
}

impl ScenePreset {
    /// Builds the scene with `seed` for its textures.
    ///
    /// # Errors
    /// [`RenderError`] if a texture it uses fails to build.
    pub fn build(&self, seed: Seed) -> Result<Scene, RenderError> {
        (self.build)(seed)
    }
}

/// Every built-in scene.
#[must_use]
pub fn all() -> Vec<ScenePreset> {
    vec![
        ScenePreset {
            name: "lecture",
            summary:
                "one object per lecture idea: mapped colour, textured kD/kS, orange-peel bump, \
                      wood, marble, clouds, fog, a can label, reaction-diffusion skin, \
                      a normal map, nearest/bilinear/B-spline magnification",
            build: super::lecture::lecture,
        },
        ScenePreset {
            name: "mappings",
            summary: "the same uv-grid image on a quad, cylinder, sphere and box through the \
                      uv, planar, cylindrical, spherical and box mappings (rows)",
            build: super::lecture::mappings,
        },
        ScenePreset {
            name: "aliasing",
            summary: "a checkerboard to the horizon at 1 spp: point-sampled (left) vs mipmapped \
                      with the ray-differential footprint (right)",
            build: super::lecture::aliasing,
        },
        ScenePreset {
            name: "basic",
            summary:
                "every shape (sphere, plane, box, cylinder, mesh) with plain and mapped materials",
            build: basic,
        },
    ]
}

/// Finds a built-in scene by name.
///
/// # Errors
/// [`RenderError::UnknownScene`] with the closest name.
pub fn find(name: &str) -> Result<ScenePreset, RenderError> {
    let all = all();
    let names: Vec<&'static str> = all.iter().map(|p| p.name).collect();
    all.into_iter()
        .find(|p| p.name == name)
        .ok_or_else(|| RenderError::UnknownScene {
            name: name.to_owned(),
            suggestion: proctex_presets::closest(name, &names).map(str::to_owned),
            available: names,
        })
}

pub(crate) fn v3(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

pub(crate) fn srt(scale: f64, rot: DVec3, t: DVec3) -> Transform {
    Transform::try_from_srt(DVec3::splat(scale), rot, t).expect("preset transforms are valid")
}

pub(crate) fn plain(c: Vec3, ks: f32, shininess: f32) -> Material {
    Material {
        color: ColorParam::Const(c),
        ks: ScalarParam::Const(ks),
        shininess: ScalarParam::Const(shininess),
        ..Material::default()
    }
}

pub(crate) fn mapped(name: &str, mapping: Mapping, seed: Seed) -> Result<ColorParam, RenderError> {
    let t = lookup_2d(name, seed).map_err(|e| RenderError::Texture {
        name: name.to_owned(),
        source: e,
    })?;
    Ok(ColorParam::Mapped {
        mapping,
        tex: t.color,
    })
}

/// The floor: planar (top view) mapping `st = (x, z)` scaled by `scale`.
pub(crate) fn floor_mapping(scale: f64) -> Mapping {
    Mapping::new(MappingKind::Planar).with_transform(DAffine3::from_mat3(
        DMat3::from_cols(DVec3::X, DVec3::Z, DVec3::NEG_Y) * scale,
    ))
}

fn basic(seed: Seed) -> Result<Scene, RenderError> {
    let camera = Camera::try_new(v3(0.0, 2.2, 7.5), v3(0.0, 0.7, 0.0), DVec3::Y, 38.0)?;
    let mesh =
        Arc::new(Mesh::uv_sphere(48, 24).map_err(|e| RenderError::invalid("mesh", e.to_string()))?);
    let objects = vec![
        Object::new(
            "floor",
            Shape::Plane(Plane),
            Transform::IDENTITY,
            Material {
                color: mapped("checker", floor_mapping(1.0), seed)?,
                ks: ScalarParam::Const(0.0),
                ..Material::default()
            },
        ),
        Object::new(
            "sphere",
            Shape::Sphere(Sphere::try_new(0.8)?),
            Transform::translate(v3(-2.2, 0.8, 0.0)),
            Material {
                color: mapped("uv-grid", Mapping::UV, seed)?,
                ks: ScalarParam::Const(0.4),
                shininess: ScalarParam::Const(60.0),
                ..Material::default()
            },
        ),
        Object::new(
            "box",
            Shape::Cuboid(Cuboid::try_new(DVec3::splat(-0.6), DVec3::splat(0.6))?),
            srt(1.0, v3(0.0, 30.0, 0.0), v3(-0.4, 0.6, -0.8)),
            plain(Vec3::new(0.7, 0.25, 0.15), 0.3, 30.0),
        ),
        Object::new(
            "cylinder",
            Shape::Cylinder(Cylinder::try_new(0.5, 0.0, 1.4, true)?),
            Transform::translate(v3(1.0, 0.0, 0.6)),
            Material {
                color: mapped("uv-grid", Mapping::UV, seed)?,
                ..plain(Vec3::ONE, 0.2, 20.0)
            },
        ),
        Object::new(
            "mesh",
            Shape::Mesh(mesh),
            srt(0.7, DVec3::ZERO, v3(2.4, 0.7, -0.4)),
            Material {
                mirror: ScalarParam::Const(0.5),
                ..plain(Vec3::new(0.2, 0.3, 0.6), 0.6, 120.0)
            },
        ),
    ];
    Ok(Scene {
        camera,
        lights: vec![
            Light::try_point(v3(-3.0, 6.0, 5.0), Vec3::splat(45.0))?,
            Light::try_directional(v3(1.0, -1.5, -0.5), Vec3::splat(0.35))?,
        ],
        objects,
        ambient: Vec3::splat(0.08),
        background: Background {
            top: Vec3::new(0.25, 0.4, 0.8),
            bottom: Vec3::new(0.75, 0.8, 0.9),
        },
        fog: None,
        size: (640, 400),
        spp: 4,
    })
}
