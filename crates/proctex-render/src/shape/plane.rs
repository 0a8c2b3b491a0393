//! The infinite plane `y = 0` of object space, facing `+y`.
//!
//! Parameterisation: `P(u, v) = (u, 0, -v)`, so `u` runs along `+x`, `v`
//! along `-z` (away from a camera on `+z`), and `dP/du x dP/dv = +y`.

use super::LocalHit;
use crate::geom::Ray;
use glam::{DVec2, DVec3};

/// The plane `y = 0` (unbounded; scale it with the object transform).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Plane;

impl Plane {
    /// The surface point at `(u, v)`.
    #[must_use]
    pub fn point(&self, uv: DVec2) -> DVec3 {
        DVec3::new(uv.x, 0.0, -uv.y)
    }

    /// The hit in `(t_min, t_max)`; rays parallel to the plane miss.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        if ray.dir.y == 0.0 {
            return None;
        }
        let t = -ray.origin.y / ray.dir.y;
        if !(t > t_min && t < t_max) {
            return None;
        }
        let mut p = ray.at(t);
        p.y = 0.0;
        Some(LocalHit {
            t,
            p,
            ng: DVec3::Y,
            ns: DVec3::Y,
            uv: DVec2::new(p.x, -p.z),
            dpdu: DVec3::X,
            dpdv: DVec3::NEG_Z,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::Shape;
    use super::*;

    #[test]
    fn known_answers() {
        let s = Shape::Plane(Plane);
        let h = hit_towards(&s, DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, 0.0, 1.0)).unwrap();
        assert!((h.t - 1.0).abs() < 1e-12);
        assert_eq!(h.uv, DVec2::new(2.0, -1.0));
        // From below it is hit too (the normal stays +y; shading flips it).
        let b = hit_towards(&s, DVec3::new(0.0, -1.0, 0.0), DVec3::new(0.5, 0.0, 0.0)).unwrap();
        assert_eq!(b.ng, DVec3::Y);
        // Parallel rays and rays going away miss.
        assert!(hit_towards(&s, DVec3::new(0.0, 1.0, 0.0), DVec3::new(5.0, 1.0, 0.0)).is_none());
        assert!(hit_towards(&s, DVec3::new(0.0, 1.0, 0.0), DVec3::new(0.0, 2.0, 0.0)).is_none());
        // A grazing ray hits far away, at the right place.
        let g = hit_towards(&s, DVec3::new(0.0, 1e-3, 0.0), DVec3::new(0.0, 0.0, -1.0)).unwrap();
        assert!((g.p.z + 1.0).abs() < 1e-9);
    }

    #[test]
    fn tangents_match_finite_differences() {
        let s = Shape::Plane(Plane);
        let h = hit_towards(&s, DVec3::new(0.3, 4.0, 2.0), DVec3::new(-1.0, 0.0, -3.0)).unwrap();
        check_tangents(&h, |uv| Plane.point(uv));
    }
}
