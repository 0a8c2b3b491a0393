//! Rays, bounding boxes and object transforms (all `f64`).
//!
//! Transforms are named destination-from-source, as in pbrt:
//! [`Transform::world_from_object`] takes object-space points to world space.
//! Rays are transformed into object space *without* renormalising their
//! direction, so the ray parameter `t` of a hit is the same in both spaces.

use crate::error::RenderError;
use glam::{DAffine3, DMat3, DQuat, DVec3, EulerRot};

/// A ray `origin + t * dir`, `t` in `[0, t_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start point.
    pub origin: DVec3,
    /// Direction (not necessarily unit length).
    pub dir: DVec3,
}

impl Ray {
    /// A ray from `origin` along `dir`.
    #[must_use]
    pub const fn new(origin: DVec3, dir: DVec3) -> Self {
        Ray { origin, dir }
    }

    /// The point at parameter `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
}

/// A ray with its two differential rays (the rays through the neighbouring
/// pixel positions in x and y), from which the pixel footprint at a hit is
/// computed (pbrt's ray differentials).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayDiff {
    /// The ray itself.
    pub ray: Ray,
    /// The ray offset by one (sub)pixel step in x.
    pub rx: Ray,
    /// The ray offset by one (sub)pixel step in y.
    pub ry: Ray,
}

/// An axis-aligned bounding box; `min > max` on some axis means empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
}

impl Aabb {
    /// The empty box (union identity).
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// The smallest box holding both.
    #[must_use]
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// The box grown to hold `p`.
    #[must_use]
    pub fn with_point(self, p: DVec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// Centre point.
    #[must_use]
    pub fn center(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    /// Surface area (0 for an empty box).
    #[must_use]
    pub fn area(&self) -> f64 {
        let d = (self.max - self.min).max(DVec3::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }

    /// The box holding this box after an affine transform (its 8 corners).
    #[must_use]
    pub fn transformed(&self, m: &DAffine3) -> Aabb {
        let mut b = Aabb::EMPTY;
        for i in 0..8 {
            let c = DVec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            );
            b = b.with_point(m.transform_point3(c));
        }
        b
    }

    /// Slab test: the entry and exit parameters of the ray through the box,
    /// clipped to `[0, t_max]`, or `None` if it misses. `inv_dir` is
    /// `1 / ray.dir` per component (infinite for zero components).
    #[must_use]
    pub fn hit(&self, origin: DVec3, inv_dir: DVec3, t_max: f64) -> Option<(f64, f64)> {
        let t0 = (self.min - origin) * inv_dir;
        let t1 = (self.max - origin) * inv_dir;
        let tmin = t0.min(t1);
        let tmax = t0.max(t1);
        // Fold with explicit comparisons so a NaN slab (0 * inf, a ray lying
        // in a slab plane) never widens the interval.
        let mut lo = 0.0f64;
        let mut hi = t_max;
        for k in 0..3 {
            if tmin[k] > lo {
                lo = tmin[k];
            }
            if tmax[k] < hi {
                hi = tmax[k];
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// An object's placement: scale, then rotate, then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Object space to world space.
    pub world_from_object: DAffine3,
    /// World space to object space.
    pub object_from_world: DAffine3,
    /// Takes object-space normals to world space (inverse transpose).
    pub normal_to_world: DMat3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        world_from_object: DAffine3::IDENTITY,
        object_from_world: DAffine3::IDENTITY,
        normal_to_world: DMat3::IDENTITY,
    };

    /// From an affine `world_from_object` matrix.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] when the matrix has a non-finite entry or is
    /// singular (|det| < 1e-12).
    pub fn try_from_affine(world_from_object: DAffine3) -> Result<Self, RenderError> {
        let m = world_from_object.matrix3;
        let finite = m.is_finite() && world_from_object.translation.is_finite();
        if !finite {
            return Err(RenderError::invalid(
                "transform",
                "has a NaN or infinite entry",
            ));
        }
        let det = m.determinant();
        if det.abs() < 1e-12 {
            return Err(RenderError::invalid(
                "transform",
                format!("is singular (determinant {det:e}); scale must be non-zero"),
            ));
        }
        Ok(Transform {
            world_from_object,
            object_from_world: world_from_object.inverse(),
            normal_to_world: m.inverse().transpose(),
        })
    }

    /// Scale (per axis), then rotate (Euler angles in degrees about x, then
    /// y, then z), then translate.
    ///
    /// # Errors
    /// As [`Transform::try_from_affine`].
    pub fn try_from_srt(
        scale: DVec3,
        rotate_deg: DVec3,
        translate: DVec3,
    ) -> Result<Self, RenderError> {
        if !(scale.is_finite() && rotate_deg.is_finite() && translate.is_finite()) {
            return Err(RenderError::invalid(
                "transform",
                "has a NaN or infinite entry",
            ));
        }
        let r = rotate_deg * (std::f64::consts::PI / 180.0);
        // Extrinsic x, then y, then z  ==  intrinsic Z-Y-X composition.
        let q = DQuat::from_euler(EulerRot::ZYX, r.z, r.y, r.x);
        Transform::try_from_affine(DAffine3::from_scale_rotation_translation(
            scale, q, translate,
        ))
    }

    /// A translation.
    #[must_use]
    pub fn translate(t: DVec3) -> Self {
        Transform::try_from_affine(DAffine3::from_translation(t)).unwrap_or(Transform::IDENTITY)
    }

    /// The ray in object space (same `t` parameterisation).
    #[must_use]
    pub fn ray_to_object(&self, r: &Ray) -> Ray {
        Ray {
            origin: self.object_from_world.transform_point3(r.origin),
            dir: self.object_from_world.transform_vector3(r.dir),
        }
    }

    /// An object-space point in world space.
    #[must_use]
    pub fn point_to_world(&self, p: DVec3) -> DVec3 {
        self.world_from_object.transform_point3(p)
    }

    /// An object-space vector (tangent) in world space.
    #[must_use]
    pub fn vector_to_world(&self, v: DVec3) -> DVec3 {
        self.world_from_object.transform_vector3(v)
    }

    /// A world-space vector in object space.
    #[must_use]
    pub fn vector_to_object(&self, v: DVec3) -> DVec3 {
        self.object_from_world.transform_vector3(v)
    }

    /// An object-space normal in world space (unit length).
    #[must_use]
    pub fn normal_to_world(&self, n: DVec3) -> DVec3 {
        (self.normal_to_world * n).normalize_or_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srt_order_is_scale_rotate_translate() {
        let t = Transform::try_from_srt(
            DVec3::new(2.0, 1.0, 1.0),
            DVec3::new(0.0, 0.0, 90.0),
            DVec3::new(10.0, 0.0, 0.0),
        )
        .unwrap();
        // (1,0,0) -> scaled (2,0,0) -> rotated about z (0,2,0) -> (10,2,0).
        let p = t.point_to_world(DVec3::X);
        assert!((p - DVec3::new(10.0, 2.0, 0.0)).length() < 1e-12, "{p}");
        let back = t.object_from_world.transform_point3(p);
        assert!((back - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let t = Transform::try_from_srt(
            DVec3::new(3.0, 1.0, 0.5),
            DVec3::new(20.0, 30.0, 40.0),
            DVec3::ZERO,
        )
        .unwrap();
        let tangent = DVec3::new(1.0, -1.0, 0.0);
        let normal = DVec3::new(1.0, 1.0, 0.0);
        let dot = t.vector_to_world(tangent).dot(t.normal_to_world(normal));
        assert!(dot.abs() < 1e-12, "{dot}");
    }

    #[test]
    fn bad_transforms_are_rejected() {
        assert!(Transform::try_from_srt(DVec3::ZERO, DVec3::ZERO, DVec3::ZERO).is_err());
        assert!(
            Transform::try_from_srt(DVec3::ONE, DVec3::new(f64::NAN, 0.0, 0.0), DVec3::ZERO)
                .is_err()
        );
        assert!(
            Transform::try_from_srt(DVec3::ONE, DVec3::ZERO, DVec3::splat(f64::INFINITY)).is_err()
        );
    }

    #[test]
    fn slab_test() {
        let b = Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::splat(1.0),
        };
        let o = DVec3::new(0.0, 0.0, -5.0);
        let d = DVec3::Z;
        assert_eq!(b.hit(o, d.recip(), 100.0), Some((4.0, 6.0)));
        // Missing (an axis-parallel ray beside the box).
        assert_eq!(b.hit(DVec3::new(2.0, 0.0, -5.0), d.recip(), 100.0), None);
        // Too short.
        assert_eq!(b.hit(o, d.recip(), 3.0), None);
    }
}
