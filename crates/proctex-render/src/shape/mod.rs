//! Shapes in their own object space, and what a hit tells the textures.
//!
//! Every shape is intersected in object space (the object's transform moves
//! the ray there) and reports a [`LocalHit`]: the object-space point, the
//! geometric and shading normals, the parametric `(u, v)` and the tangents
//! `dP/du`, `dP/dv` that bump mapping (lecture 7) and footprints need.
//!
//! Orientation convention, shared by every shape: `dP/du x dP/dv` points to
//! the outside (the side of the geometric normal), `u` runs to the right and
//! `v` upward as seen from outside, so an image mapped through `(u, v)` reads
//! correctly (image rows run downward: the texture lookup flips `v`).

mod bvh;
mod cuboid;
mod cylinder;
mod mesh;
mod plane;
mod sphere;

pub use bvh::Bvh;
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use mesh::{Mesh, MeshError};
pub use plane::Plane;
pub use sphere::Sphere;

use crate::geom::{Aabb, Ray};
use glam::{DVec2, DVec3};
use std::sync::Arc;

/// A ray-shape intersection in object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// Hit point, object space.
    pub p: DVec3,
    /// Unit geometric normal, outward (side of `dpdu x dpdv` except where
    /// the tangents degenerate, e.g. at a sphere's poles).
    pub ng: DVec3,
    /// Unit shading normal (interpolated on meshes; `ng` elsewhere), on the
    /// same side as `ng`.
    pub ns: DVec3,
    /// Surface parameters, each in `[0, 1]` for bounded parameterisations
    /// (the plane's are its coordinates).
    pub uv: DVec2,
    /// Tangent `dP/du`, object space.
    pub dpdu: DVec3,
    /// Tangent `dP/dv`, object space.
    pub dpdv: DVec3,
}

/// A shape in its own object space.
#[derive(Clone, Debug)]
pub enum Shape {
    /// A sphere centred at the origin.
    Sphere(Sphere),
    /// The infinite plane `y = 0`.
    Plane(Plane),
    /// An axis-aligned box.
    Cuboid(Cuboid),
    /// A finite cylinder along `y`.
    Cylinder(Cylinder),
    /// A triangle mesh with its BVH.
    Mesh(Arc<Mesh>),
}

impl Shape {
    /// The nearest hit with `t` in `(t_min, t_max)`, or `None`.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        match self {
            Shape::Sphere(s) => s.intersect(ray, t_min, t_max),
            Shape::Plane(s) => s.intersect(ray, t_min, t_max),
            Shape::Cuboid(s) => s.intersect(ray, t_min, t_max),
            Shape::Cylinder(s) => s.intersect(ray, t_min, t_max),
            Shape::Mesh(s) => s.intersect(ray, t_min, t_max),
        }
    }

    /// The object-space bounds, or `None` for an unbounded shape (plane).
    #[must_use]
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Sphere(s) => Some(s.bounds()),
            Shape::Plane(_) => None,
            Shape::Cuboid(s) => Some(s.bounds()),
            Shape::Cylinder(s) => Some(s.bounds()),
            Shape::Mesh(s) => Some(s.bounds()),
        }
    }
}

/// The roots of `a t^2 + 2 b t + c = 0` in ascending order (the half-`b`
/// form, computed without cancellation), or `None` if there are none.
pub(crate) fn quadratic(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        return None;
    }
    let disc = b * b - a * c;
    if !(disc >= 0.0) {
        return None;
    }
    let q = -(b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q / a, c / q);
    Some(if t0 < t1 { (t0, t1) } else { (t1, t0) })
}

#[cfg(test)]
pub(crate) mod testutil {
    //! Shared checks: tangents against finite differences of the
    //! parameterisation, and orientation.
    use super::*;

    /// Hits `shape` with a ray from `origin` towards `target`.
    pub fn hit_towards(shape: &Shape, origin: DVec3, target: DVec3) -> Option<LocalHit> {
        shape.intersect(&Ray::new(origin, target - origin), 1e-9, f64::INFINITY)
    }

    /// Checks `dpdu`, `dpdv` at `hit` against central differences of the
    /// surface parameterisation `param(u, v)`, the outward orientation of
    /// `dpdu x dpdv`, and that `param(uv) == p`.
    pub fn check_tangents(hit: &LocalHit, param: impl Fn(DVec2) -> DVec3) {
        let h = 1e-6;
        let p = param(hit.uv);
        assert!(
            (p - hit.p).length() < 1e-7,
            "param(uv) {p} != hit {}",
            hit.p
        );
        let fu =
            (param(hit.uv + DVec2::new(h, 0.0)) - param(hit.uv - DVec2::new(h, 0.0))) / (2.0 * h);
        let fv =
            (param(hit.uv + DVec2::new(0.0, h)) - param(hit.uv - DVec2::new(0.0, h))) / (2.0 * h);
        let tol = 1e-5 * (1.0 + fu.length().max(fv.length()));
        assert!(
            (fu - hit.dpdu).length() < tol,
            "dpdu {} vs fd {fu}",
            hit.dpdu
        );
        assert!(
            (fv - hit.dpdv).length() < tol,
            "dpdv {} vs fd {fv}",
            hit.dpdv
        );
        let n = hit.dpdu.cross(hit.dpdv).normalize();
        assert!(
            (n - hit.ng).length() < 1e-9,
            "dpdu x dpdv {n} vs ng {}",
            hit.ng
        );
        assert!((hit.ng.length() - 1.0).abs() < 1e-12);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_roots() {
        // (t - 1)(t - 3) = t^2 - 4t + 3: a = 1, 2b = -4.
        assert_eq!(quadratic(1.0, -2.0, 3.0), Some((1.0, 3.0)));
        assert_eq!(quadratic(1.0, 0.0, 1.0), None);
        assert_eq!(quadratic(0.0, 1.0, 1.0), None);
        assert_eq!(quadratic(1.0, f64::NAN, 1.0), None);
        // Cancellation-prone: roots 1e-8 and 1e8.
        let (a, b) = quadratic(1.0, -(1e8 + 1e-8) / 2.0, 1.0).unwrap();
        assert!(
            (a - 1e-8).abs() < 1e-20 && (b - 1e8).abs() < 1e-4,
            "{a} {b}"
        );
    }
}
