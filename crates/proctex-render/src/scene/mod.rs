//! A scene: camera, lights, objects (shape + transform + material), the
//! background, the ambient light, optional fog, and render defaults.
//!
//! Scenes come from TOML files ([`mod@file`]) or are built in code
//! ([`presets`]: `lecture`, `mappings`, `aliasing`, `basic`).

pub mod file;
mod lecture;
pub mod presets;

use crate::camera::Camera;
use crate::geom::{Aabb, Ray, Transform};
use crate::light::Light;
use crate::material::Material;
use crate::shape::{LocalHit, Shape};
use glam::{DAffine3, DVec3, Vec3};
use proctex::field::Field;
use std::sync::Arc;

/// One object: a shape placed by a transform, with a material.
#[derive(Clone, Debug)]
pub struct Object {
    /// Name (for messages).
    pub name: String,
    /// The shape in object space.
    pub shape: Shape,
    /// Placement.
    pub transform: Transform,
    /// Surface material.
    pub material: Material,
    world_bounds: Option<Aabb>,
}

impl Object {
    /// An object; its world bounds are computed here.
    #[must_use]
    pub fn new(
        name: impl Into<String>,
        shape: Shape,
        transform: Transform,
        material: Material,
    ) -> Self {
        let world_bounds = shape
            .bounds()
            .map(|b| b.transformed(&transform.world_from_object));
        Object {
            name: name.into(),
            shape,
            transform,
            material,
            world_bounds,
        }
    }
}

/// The colour of rays that hit nothing: a vertical gradient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Background {
    /// Colour looking straight up (linear RGB).
    pub top: Vec3,
    /// Colour at and below the horizon.
    pub bottom: Vec3,
}

impl Background {
    /// The colour along unit direction `d`.
    #[must_use]
    pub fn eval(&self, d: DVec3) -> Vec3 {
        let k = (d.y.max(0.0) as f32).sqrt();
        self.bottom + (self.top - self.bottom) * k
    }
}

/// A box of turbulent fog, ray-marched with a bounded number of steps.
#[derive(Clone)]
pub struct Fog {
    /// The region (world space).
    pub region: Aabb,
    /// Density at a point (values below 0 count as 0).
    pub density: Arc<dyn Field<DVec3>>,
    /// World space to the density field's space.
    pub texture_from_world: DAffine3,
    /// Extinction per world unit at density 1.
    pub sigma: f32,
    /// Radiance the fog scatters towards the eye (linear RGB).
    pub color: Vec3,
    /// Ray-marching steps through the region (1..=1024).
    pub steps: u32,
}

impl std::fmt::Debug for Fog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Fog({:?}, sigma {}, {} steps)",
            self.region, self.sigma, self.steps
        )
    }
}

/// A complete scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// Light sources.
    pub lights: Vec<Light>,
    /// Objects.
    pub objects: Vec<Object>,
    /// Ambient light `A` (linear RGB).
    pub ambient: Vec3,
    /// Colour of rays that escape.
    pub background: Background,
    /// Optional fog volume.
    pub fog: Option<Fog>,
    /// Default image size when none is asked for.
    pub size: (u32, u32),
    /// Default samples per pixel.
    pub spp: u32,
}

/// The nearest hit in a scene.
#[derive(Clone, Copy, Debug)]
pub struct SceneHit {
    /// Index into [`Scene::objects`].
    pub object: usize,
    /// The object-space hit.
    pub local: LocalHit,
}

impl Scene {
    /// The nearest hit with `t` in `(t_min, t_max)`.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, mut t_max: f64) -> Option<SceneHit> {
        let inv = ray.dir.recip();
        let mut best = None;
        for (i, o) in self.objects.iter().enumerate() {
            if let Some(b) = &o.world_bounds {
                if b.hit(ray.origin, inv, t_max).is_none() {
                    continue;
                }
            }
            let r = o.transform.ray_to_object(ray);
            if let Some(h) = o.shape.intersect(&r, t_min, t_max) {
                t_max = h.t;
                best = Some(SceneHit {
                    object: i,
                    local: h,
                });
            }
        }
        best
    }

    /// True if anything blocks the segment `origin + t dir`, `t` in
    /// `(0, t_max)`.
    #[must_use]
    pub fn occluded(&self, ray: &Ray, t_max: f64) -> bool {
        let inv = ray.dir.recip();
        self.objects.iter().any(|o| {
            if let Some(b) = &o.world_bounds {
                if b.hit(ray.origin, inv, t_max).is_none() {
                    return false;
                }
            }
            o.shape
                .intersect(&o.transform.ray_to_object(ray), 0.0, t_max)
                .is_some()
        })
    }
}
