//! The sphere of radius `r` centred at the object-space origin, poles on `y`.
//!
//! Parameterisation (`u` around, `v` from the south pole up):
//! `P(u, v) = r (sin th sin ph, -cos th, sin th cos ph)` with
//! `ph = 2 pi (u - 1/2)`, `th = pi v`. The seam `u = 0 | 1` faces `-z` (the
//! back, for a camera on `+z`); `u = 1/2` faces `+z`.

use super::{quadratic, LocalHit};
use crate::error::RenderError;
use crate::geom::{Aabb, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::{PI, TAU};

/// A sphere centred at the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    radius: f64,
}

impl Sphere {
    /// A sphere of radius `radius`.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] unless `radius` is finite and > 0.
    pub fn try_new(radius: f64) -> Result<Self, RenderError> {
        if radius.is_finite() && radius > 0.0 {
            Ok(Sphere { radius })
        } else {
            Err(RenderError::invalid(
                "sphere.radius",
                format!("must be finite and > 0, got {radius}"),
            ))
        }
    }

    /// The radius.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The surface point at `(u, v)`.
    #[must_use]
    pub fn point(&self, uv: DVec2) -> DVec3 {
        let (ph, th) = (TAU * (uv.x - 0.5), PI * uv.y);
        DVec3::new(th.sin() * ph.sin(), -th.cos(), th.sin() * ph.cos()) * self.radius
    }

    /// Object-space bounds.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: DVec3::splat(-self.radius),
            max: DVec3::splat(self.radius),
        }
    }

    /// Nearest hit in `(t_min, t_max)`; from inside, the far side is hit.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let (o, d, r) = (ray.origin, ray.dir, self.radius);
        let (t0, t1) = quadratic(d.dot(d), o.dot(d), o.dot(o) - r * r)?;
        let t = if t0 > t_min && t0 < t_max {
            t0
        } else if t1 > t_min && t1 < t_max {
            t1
        } else {
            return None;
        };
        // Project back onto the sphere to remove the root's rounding error.
        let p = ray.at(t);
        let p = p * (r / p.length());
        Some(self.local_hit(t, p))
    }

    fn local_hit(&self, t: f64, p: DVec3) -> LocalHit {
        let r = self.radius;
        let ph = p.x.atan2(p.z);
        let th = (-p.y / r).clamp(-1.0, 1.0).acos();
        let uv = DVec2::new(ph / TAU + 0.5, th / PI);
        let (sp, cp) = ph.sin_cos();
        let (st, ct) = th.sin_cos();
        let dpdu = DVec3::new(st * cp, 0.0, -st * sp) * (r * TAU);
        let dpdv = DVec3::new(ct * sp, st, ct * cp) * (r * PI);
        let n = p / r;
        LocalHit {
            t,
            p,
            ng: n,
            ns: n,
            uv,
            dpdu,
            dpdv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::Shape;
    use super::*;

    fn unit() -> Shape {
        Shape::Sphere(Sphere::try_new(2.0).unwrap())
    }

    #[test]
    fn known_answers() {
        let s = unit();
        let h = hit_towards(&s, DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO).unwrap();
        assert!((h.t - 0.8).abs() < 1e-12, "{}", h.t); // dir length 10, hit at z = 2
        assert!((h.p - DVec3::new(0.0, 0.0, 2.0)).length() < 1e-12);
        assert!((h.uv - DVec2::new(0.5, 0.5)).length() < 1e-12);
        assert_eq!(h.ng, DVec3::Z);
        // Miss, and a grazing ray (tangent at x = 2) that touches once.
        assert!(hit_towards(&s, DVec3::new(2.1, 0.0, 10.0), DVec3::new(2.1, 0.0, 0.0)).is_none());
        let g = hit_towards(&s, DVec3::new(2.0, 0.0, 10.0), DVec3::new(2.0, 0.0, 0.0)).unwrap();
        assert!((g.p - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-6, "{}", g.p);
        // From inside: the far side, normal still outward.
        let i = hit_towards(&s, DVec3::ZERO, DVec3::new(0.0, 1.0, 0.0)).unwrap();
        assert!((i.p - DVec3::new(0.0, 2.0, 0.0)).length() < 1e-12);
        assert!(i.ng.y > 0.99);
        // Behind the ray: no hit.
        assert!(hit_towards(&s, DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, 10.0)).is_none());
        // Degenerate rays never panic.
        assert!(s
            .intersect(&Ray::new(DVec3::splat(f64::NAN), DVec3::Z), 0.0, 1e30)
            .is_none());
        assert!(s
            .intersect(&Ray::new(DVec3::Z * 5.0, DVec3::ZERO), 0.0, 1e30)
            .is_none());
    }

    #[test]
    fn tangents_match_finite_differences() {
        let sphere = Sphere::try_new(2.0).unwrap();
        let s = Shape::Sphere(sphere);
        for target in [
            DVec3::new(0.3, 0.2, 0.0),
            DVec3::new(-0.5, 1.5, 0.1),
            DVec3::new(0.9, -1.2, -0.4),
            DVec3::new(-1.0, -0.3, 0.7),
        ] {
            let h = hit_towards(&s, DVec3::new(0.5, 0.3, 9.0), target).unwrap();
            check_tangents(&h, |uv| sphere.point(uv));
        }
    }

    #[test]
    fn zero_and_nan_radius_are_rejected() {
        assert!(Sphere::try_new(0.0).is_err());
        assert!(Sphere::try_new(-1.0).is_err());
        assert!(Sphere::try_new(f64::NAN).is_err());
        assert!(Sphere::try_new(f64::INFINITY).is_err());
    }
}
