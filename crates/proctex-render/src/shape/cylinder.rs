//! A finite cylinder of radius `r` around the object-space `y` axis,
//! `y` in `[y0, y1]`, with optional flat caps.
//!
//! Side: `P(u, v) = (r sin ph, y0 + v (y1 - y0), r cos ph)`, `ph = 2 pi (u - 1/2)`
//! (seam at the back, `-z`; `u = 1/2` faces `+z`). Caps: planar,
//! `u = (x + r) / 2r`, and `v = (r - z) / 2r` on the top, `(z + r) / 2r` on
//! the bottom, so each reads correctly from outside.

use super::{quadratic, LocalHit};
use crate::error::RenderError;
use crate::geom::{Aabb, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

/// A finite cylinder along `y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    radius: f64,
    y0: f64,
    y1: f64,
    caps: bool,
}

impl Cylinder {
    /// A cylinder of `radius` between heights `y0 < y1`, closed by caps if
    /// `caps`.
    ///
    /// # Errors
    /// [`RenderError::Invalid`] unless `radius > 0`, `y0 < y1`, all finite.
    pub fn try_new(radius: f64, y0: f64, y1: f64, caps: bool) -> Result<Self, RenderError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(RenderError::invalid(
                "cylinder.radius",
                format!("must be finite and > 0, got {radius}"),
            ));
        }
        if !(y0.is_finite() && y1.is_finite() && y0 < y1) {
            return Err(RenderError::invalid(
                "cylinder.height",
                format!("needs finite y0 < y1, got [{y0}, {y1}]"),
            ));
        }
        Ok(Cylinder {
            radius,
            y0,
            y1,
            caps,
        })
    }

    /// The side surface point at `(u, v)`.
    #[must_use]
    pub fn side_point(&self, uv: DVec2) -> DVec3 {
        let ph = TAU * (uv.x - 0.5);
        DVec3::new(
            self.radius * ph.sin(),
            self.y0 + uv.y * (self.y1 - self.y0),
            self.radius * ph.cos(),
        )
    }

    /// Object-space bounds.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: DVec3::new(-self.radius, self.y0, -self.radius),
            max: DVec3::new(self.radius, self.y1, self.radius),
        }
    }

    /// Nearest hit in `(t_min, t_max)` on the side or a cap.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let (o, d, r) = (ray.origin, ray.dir, self.radius);
        let mut best: Option<LocalHit> = None;
        let mut t_best = t_max;
        if let Some((t0, t1)) = quadratic(
            d.x * d.x + d.z * d.z,
            o.x * d.x + o.z * d.z,
            o.x * o.x + o.z * o.z - r * r,
        ) {
            for t in [t0, t1] {
                if t > t_min && t < t_best {
                    let p = ray.at(t);
                    if p.y >= self.y0 && p.y <= self.y1 {
                        t_best = t;
                        best = Some(self.side_hit(t, p));
                        break;
                    }
                }
            }
        }
        if self.caps && d.y != 0.0 {
            for (y, top) in [(self.y1, true), (self.y0, false)] {
                let t = (y - o.y) / d.y;
                if t > t_min && t < t_best {
                    let mut p = ray.at(t);
                    if p.x * p.x + p.z * p.z <= r * r {
                        p.y = y;
                        t_best = t;
                        best = Some(self.cap_hit(t, p, top));
                    }
                }
            }
        }
        best
    }

    fn side_hit(&self, t: f64, p: DVec3) -> LocalHit {
        let r = self.radius;
        let ph = p.x.atan2(p.z);
        let (sp, cp) = ph.sin_cos();
        // Project onto the exact surface.
        let p = DVec3::new(r * sp, p.y, r * cp);
        let h = self.y1 - self.y0;
        let n = DVec3::new(sp, 0.0, cp);
        LocalHit {
            t,
            p,
            ng: n,
            ns: n,
            uv: DVec2::new(ph / TAU + 0.5, (p.y - self.y0) / h),
            dpdu: DVec3::new(cp, 0.0, -sp) * (r * TAU),
            dpdv: DVec3::new(0.0, h, 0.0),
        }
    }

    fn cap_hit(&self, t: f64, p: DVec3, top: bool) -> LocalHit {
        let r = self.radius;
        let u = (p.x + r) / (2.0 * r);
        let (v, dpdv, n) = if top {
            (
                (r - p.z) / (2.0 * r),
                DVec3::new(0.0, 0.0, -2.0 * r),
                DVec3::Y,
            )
        } else {
            (
                (p.z + r) / (2.0 * r),
                DVec3::new(0.0, 0.0, 2.0 * r),
                DVec3::NEG_Y,
            )
        };
        LocalHit {
            t,
            p,
            ng: n,
            ns: n,
            uv: DVec2::new(u, v),
            dpdu: DVec3::new(2.0 * r, 0.0, 0.0),
            dpdv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::Shape;
    use super::*;

    fn cyl(caps: bool) -> Cylinder {
        Cylinder::try_new(1.5, -1.0, 2.0, caps).unwrap()
    }

    #[test]
    fn known_answers() {
        let s = Shape::Cylinder(cyl(true));
        let h = hit_towards(&s, DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO).unwrap();
        assert!((h.p - DVec3::new(0.0, 0.0, 1.5)).length() < 1e-12);
        assert!((h.uv - DVec2::new(0.5, 1.0 / 3.0)).length() < 1e-12);
        // Top cap from above.
        let c = hit_towards(&s, DVec3::new(0.3, 10.0, 0.2), DVec3::new(0.3, 0.0, 0.2)).unwrap();
        assert!((c.p.y - 2.0).abs() < 1e-12 && c.ng == DVec3::Y);
        // Without caps the same axis-parallel ray runs down the open tube
        // and out of the bottom: a miss.
        let open = Shape::Cylinder(cyl(false));
        assert!(
            hit_towards(&open, DVec3::new(0.3, 10.0, 0.2), DVec3::new(0.3, 0.0, 0.2)).is_none()
        );
        // Above the top, a horizontal ray misses.
        assert!(hit_towards(&s, DVec3::new(0.0, 2.5, 10.0), DVec3::new(0.0, 2.5, 0.0)).is_none());
        // Inside: the far wall, outward normal.
        let i = hit_towards(&s, DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0)).unwrap();
        assert!((i.p.x - 1.5).abs() < 1e-12 && i.ng.x > 0.99);
        // A grazing ray tangent to the side.
        let g = hit_towards(&s, DVec3::new(1.5, 0.0, 10.0), DVec3::new(1.5, 0.0, 0.0));
        assert!(g.is_none_or(|g| (g.p.x - 1.5).abs() < 1e-6));
    }

    #[test]
    fn tangents_match_finite_differences() {
        let c = cyl(true);
        let s = Shape::Cylinder(c);
        for target in [
            DVec3::new(0.3, 0.5, 0.0),
            DVec3::new(-0.9, -0.5, 0.0),
            DVec3::new(1.2, 1.7, 0.0),
        ] {
            let h = hit_towards(&s, DVec3::new(0.1, 0.2, 9.0), target).unwrap();
            check_tangents(&h, |uv| c.side_point(uv));
        }
        let r = 1.5;
        let top = hit_towards(&s, DVec3::new(0.3, 10.0, 0.2), DVec3::new(0.1, 0.0, -0.3)).unwrap();
        check_tangents(&top, |uv| {
            DVec3::new(uv.x * 2.0 * r - r, 2.0, r - uv.y * 2.0 * r)
        });
        let bot = hit_towards(&s, DVec3::new(0.3, -10.0, 0.2), DVec3::new(0.1, 0.0, -0.3)).unwrap();
        check_tangents(&bot, |uv| {
            DVec3::new(uv.x * 2.0 * r - r, -1.0, uv.y * 2.0 * r - r)
        });
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(Cylinder::try_new(0.0, 0.0, 1.0, true).is_err());
        assert!(Cylinder::try_new(1.0, 1.0, 1.0, true).is_err());
        assert!(Cylinder::try_new(1.0, f64::NAN, 1.0, true).is_err());
    }
}
