//! An axis-aligned box `[min, max]` in object space.
//!
//! Each face has its own parameterisation with `(u, v)` in `[0, 1]^2`,
//! oriented so that `u` runs right and `v` up when the face is seen from
//! outside (for the top and bottom faces, `v` runs towards `-z` and `+z`).

use super::LocalHit;
use crate::error::RenderError;
use crate::geom::{Aabb, Ray};
use glam::{DVec2, DVec3};

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    bounds: Aabb,
}

/// The six faces (`+x, -x, +y, -y, +z, -z`): the core's cube-mapping
/// faces, so a box's faces and a box mapping's name the same thing. With
/// the renderer's y up, `PosY` is the top face and `PosZ` faces a camera
/// on `+z`.
pub use proctex::mapping::cube::Face;

impl Cuboid {
    /// The box between corners `min` and `max`.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] unless every coordinate is finite and
    /// `min < max` on every axis.
    pub fn try_new(min: DVec3, max: DVec3) -> Result<Self, RenderError> {
        if !(min.is_finite() && max.is_finite() && min.cmplt(max).all()) {
            return Err(RenderError::invalid(
                "box",
                format!(
                    "needs finite corners with min < max on every axis, got min {min}, max {max}"
                ),
            ));
        }
        Ok(Cuboid {
            bounds: Aabb { min, max },
        })
    }

    /// Object-space bounds.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Origin, `dP/du` and `dP/dv` of a face's parameterisation.
    #[must_use]
    pub fn face_frame(&self, face: Face) -> (DVec3, DVec3, DVec3) {
        let (lo, hi) = (self.bounds.min, self.bounds.max);
        let d = hi - lo;
        match face {
            Face::PosX => (
                DVec3::new(hi.x, lo.y, hi.z),
                DVec3::new(0.0, 0.0, -d.z),
                DVec3::new(0.0, d.y, 0.0),
            ),
            Face::NegX => (lo, DVec3::new(0.0, 0.0, d.z), DVec3::new(0.0, d.y, 0.0)),
            Face::PosY => (
                DVec3::new(lo.x, hi.y, hi.z),
                DVec3::new(d.x, 0.0, 0.0),
                DVec3::new(0.0, 0.0, -d.z),
            ),
            Face::NegY => (lo, DVec3::new(d.x, 0.0, 0.0), DVec3::new(0.0, 0.0, d.z)),
            Face::PosZ => (
                DVec3::new(lo.x, lo.y, hi.z),
                DVec3::new(d.x, 0.0, 0.0),
                DVec3::new(0.0, d.y, 0.0),
            ),
            Face::NegZ => (
                DVec3::new(hi.x, lo.y, lo.z),
                DVec3::new(-d.x, 0.0, 0.0),
                DVec3::new(0.0, d.y, 0.0),
            ),
        }
    }

    /// The face a surface point lies on (the nearest face plane).
    #[must_use]
    pub fn face_of(&self, p: DVec3) -> Face {
        let (lo, hi) = (self.bounds.min, self.bounds.max);
        let cands = [
            ((p.x - hi.x).abs(), Face::PosX),
            ((p.x - lo.x).abs(), Face::NegX),
            ((p.y - hi.y).abs(), Face::PosY),
            ((p.y - lo.y).abs(), Face::NegY),
            ((p.z - hi.z).abs(), Face::PosZ),
            ((p.z - lo.z).abs(), Face::NegZ),
        ];
        let mut best = cands[0];
        for c in &cands[1..] {
            if c.0 < best.0 {
                best = *c;
            }
        }
        best.1
    }

    /// Nearest hit in `(t_min, t_max)`; from inside, the exit face is hit.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let (t0, t1) = self
            .bounds
            .hit(ray.origin, ray.dir.recip(), f64::INFINITY)?;
        let t = if t0 > t_min && t0 < t_max {
            t0
        } else if t1 > t_min && t1 < t_max {
            t1
        } else {
            return None;
        };
        let p = ray.at(t).clamp(self.bounds.min, self.bounds.max);
        let face = self.face_of(p);
        let (o, dpdu, dpdv) = self.face_frame(face);
        let rel = p - o;
        let uv = DVec2::new(
            rel.dot(dpdu) / dpdu.length_squared(),
            rel.dot(dpdv) / dpdv.length_squared(),
        );
        let n = dpdu.cross(dpdv).normalize();
        Some(LocalHit {
            t,
            p,
            ng: n,
            ns: n,
            uv,
            dpdu,
            dpdv,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::Shape;
    use super::*;

    fn unit() -> Cuboid {
        Cuboid::try_new(DVec3::new(-1.0, -2.0, -3.0), DVec3::new(1.0, 2.0, 3.0)).unwrap()
    }

    #[test]
    fn known_answers() {
        let s = Shape::Cuboid(unit());
        let h = hit_towards(&s, DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO).unwrap();
        assert!((h.t - 0.7).abs() < 1e-12);
        assert_eq!(h.ng, DVec3::Z);
        assert!((h.uv - DVec2::new(0.5, 0.5)).length() < 1e-12);
        let top = hit_towards(&s, DVec3::new(0.5, 10.0, 0.0), DVec3::new(0.5, 0.0, 0.0)).unwrap();
        assert_eq!(top.ng, DVec3::Y);
        // Inside: the exit face.
        let i = hit_towards(&s, DVec3::ZERO, DVec3::new(-1.0, 0.0, 0.0)).unwrap();
        assert_eq!(i.ng, DVec3::NEG_X);
        assert!((i.p.x + 1.0).abs() < 1e-12);
        // Miss, and a grazing ray along the top face plane is not a crash.
        assert!(hit_towards(&s, DVec3::new(5.0, 0.0, 10.0), DVec3::new(5.0, 0.0, 0.0)).is_none());
        let _ = hit_towards(&s, DVec3::new(0.0, 2.0, 10.0), DVec3::new(0.0, 2.0, 0.0));
    }

    #[test]
    fn tangents_match_finite_differences_on_every_face() {
        let c = unit();
        let s = Shape::Cuboid(c);
        let targets = [
            (DVec3::new(10.0, 0.3, 0.2), Face::PosX),
            (DVec3::new(-10.0, 0.3, 0.2), Face::NegX),
            (DVec3::new(0.2, 10.0, 0.4), Face::PosY),
            (DVec3::new(0.2, -10.0, 0.4), Face::NegY),
            (DVec3::new(0.2, 0.3, 10.0), Face::PosZ),
            (DVec3::new(0.2, 0.3, -10.0), Face::NegZ),
        ];
        for (from, face) in targets {
            let h = hit_towards(&s, from, DVec3::new(0.1, -0.2, 0.3)).unwrap();
            assert_eq!(c.face_of(h.p), face);
            assert!(h.uv.min_element() >= 0.0 && h.uv.max_element() <= 1.0);
            // The outward normal faces the ray origin.
            assert!(h.ng.dot(from) > 0.0);
            let (o, du, dv) = c.face_frame(face);
            check_tangents(&h, |uv| o + du * uv.x + dv * uv.y);
        }
    }

    #[test]
    fn bad_corners_are_rejected() {
        assert!(Cuboid::try_new(DVec3::ONE, DVec3::ONE).is_err());
        assert!(Cuboid::try_new(DVec3::ZERO, DVec3::new(1.0, f64::NAN, 1.0)).is_err());
    }
}
