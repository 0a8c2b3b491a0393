//! Distances that shape solid textures (lecture 9, 10): the distance `D` from
//! an ideal trunk axis (wood) and the signed distance from an ideal layer
//! plane (marble).

use super::SolidError;
use crate::field::{Field, ValueGrad3};
use glam::{DVec3, Vec3};

/// Distance from a line (the trunk axis of wood): `D(p) = |p - a - ((p - a) . d) d|`.
///
/// Output in `[0, inf)`, in domain units. The gradient is the unit vector
/// pointing away from the axis (0 on the axis itself, where `D` has a kink).
/// Non-finite input gives 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisDistance {
    point: DVec3,
    dir: DVec3,
}

impl AxisDistance {
    /// The line through `point` along `direction` (normalised internally).
    ///
    /// # Errors
    /// [`SolidError::Direction`] for a zero or non-finite direction,
    /// [`SolidError::Point`] for a non-finite point.
    pub fn new(point: DVec3, direction: DVec3) -> Result<Self, SolidError> {
        if !point.is_finite() {
            return Err(SolidError::Point("axis point"));
        }
        let dir = direction
            .try_normalize()
            .ok_or(SolidError::Direction("axis direction"))?;
        Ok(AxisDistance { point, dir })
    }

    /// The axis point.
    #[must_use]
    pub fn point(&self) -> DVec3 {
        self.point
    }

    /// The unit axis direction.
    #[must_use]
    pub fn direction(&self) -> DVec3 {
        self.dir
    }

    /// `(radial vector from the axis to p, distance)` in f64.
    #[inline]
    #[must_use]
    pub fn radial(&self, p: DVec3) -> (DVec3, f64) {
        let q = p - self.point;
        let r = q - self.dir * q.dot(self.dir);
        (r, r.length())
    }

    /// Distance and its gradient in f64.
    #[inline]
    #[must_use]
    pub fn eval(&self, p: DVec3) -> (f64, DVec3) {
        if !p.is_finite() {
            return (0.0, DVec3::ZERO);
        }
        let (r, d) = self.radial(p);
        (d, if d > 0.0 { r / d } else { DVec3::ZERO })
    }
}

impl Field<DVec3> for AxisDistance {
    fn sample(&self, p: Vec3) -> f32 {
        self.eval(p.as_dvec3()).0 as f32
    }
    fn sample64(&self, p: DVec3) -> f32 {
        self.eval(p).0 as f32
    }
    fn sample_grad(&self, p: Vec3) -> ValueGrad3 {
        self.sample_grad64(p.as_dvec3())
    }
    fn sample_grad64(&self, p: DVec3) -> ValueGrad3 {
        let (d, g) = self.eval(p);
        ValueGrad3::new(d as f32, g.as_vec3())
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

/// Signed distance from a plane (a geological layer of marble):
/// `D(p) = (p - a) . n`.
///
/// Output in `(-inf, inf)`, domain units, positive on the side `n` points
/// to. The gradient is `n` everywhere. Non-finite input gives 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneDistance {
    point: DVec3,
    normal: DVec3,
}

impl PlaneDistance {
    /// The plane through `point` with normal `normal` (normalised internally).
    ///
    /// # Errors
    /// [`SolidError::Direction`] for a zero or non-finite normal,
    /// [`SolidError::Point`] for a non-finite point.
    pub fn new(point: DVec3, normal: DVec3) -> Result<Self, SolidError> {
        if !point.is_finite() {
            return Err(SolidError::Point("plane point"));
        }
        let normal = normal
            .try_normalize()
            .ok_or(SolidError::Direction("plane normal"))?;
        Ok(PlaneDistance { point, normal })
    }

    /// The unit normal.
    #[must_use]
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// Signed distance in f64.
    #[inline]
    #[must_use]
    pub fn eval(&self, p: DVec3) -> f64 {
        if !p.is_finite() {
            return 0.0;
        }
        (p - self.point).dot(self.normal)
    }
}

impl Field<DVec3> for PlaneDistance {
    fn sample(&self, p: Vec3) -> f32 {
        self.eval(p.as_dvec3()) as f32
    }
    fn sample64(&self, p: DVec3) -> f32 {
        self.eval(p) as f32
    }
    fn sample_grad(&self, p: Vec3) -> ValueGrad3 {
        self.sample_grad64(p.as_dvec3())
    }
    fn sample_grad64(&self, p: DVec3) -> ValueGrad3 {
        if !p.is_finite() {
            return ValueGrad3::constant(0.0);
        }
        ValueGrad3::new(self.eval(p) as f32, self.normal.as_vec3())
    }
    fn has_analytic_gradient(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_distance_known_answers() {
        let a = AxisDistance::new(DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 5.0)).unwrap();
        assert_eq!(a.sample64(DVec3::new(4.0, 4.0, -7.0)), 5.0);
        assert_eq!(a.sample64(DVec3::new(1.0, 0.0, 3.0)), 0.0);
        assert_eq!(a.sample_grad64(DVec3::new(1.0, 0.0, 3.0)).grad, Vec3::ZERO);
        assert_eq!(
            a.sample_grad64(DVec3::new(4.0, 4.0, 2.0)).grad,
            Vec3::new(0.6, 0.8, 0.0)
        );
        assert_eq!(a.sample64(DVec3::NAN), 0.0);
        // Tilted axis: distance is invariant along the axis.
        let t = AxisDistance::new(DVec3::ZERO, DVec3::new(1.0, 2.0, 2.0)).unwrap();
        let p = DVec3::new(0.3, -1.0, 2.0);
        assert!((t.sample64(p) - t.sample64(p + DVec3::new(1.0, 2.0, 2.0) * 3.7)).abs() < 1e-5);
    }

    #[test]
    fn axis_gradient_matches_fd() {
        let a = AxisDistance::new(DVec3::new(0.2, -0.4, 0.0), DVec3::new(0.3, 1.0, -0.2)).unwrap();
        let h = 1e-4;
        for k in 0..100 {
            let p = DVec3::new(
                (k as f64 * 0.7).sin(),
                (k as f64 * 1.3).cos(),
                k as f64 * 0.01,
            ) * 3.0;
            let g = a.sample_grad64(p).grad;
            let d = |e: DVec3| (a.eval(p + e * h).0 - a.eval(p - e * h).0) / (2.0 * h);
            let fd = DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z));
            assert!((fd - g.as_dvec3()).length() < 1e-4, "{fd} {g}");
        }
    }

    #[test]
    fn plane_distance_is_signed() {
        let pl = PlaneDistance::new(DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, 0.0, -2.0)).unwrap();
        assert_eq!(pl.sample64(DVec3::new(5.0, 5.0, 3.0)), -2.0);
        assert_eq!(pl.sample64(DVec3::new(5.0, 5.0, 0.0)), 1.0);
        assert_eq!(
            pl.sample_grad64(DVec3::new(5.0, 5.0, 0.0)).grad,
            Vec3::new(0.0, 0.0, -1.0)
        );
        assert_eq!(pl.sample64(DVec3::new(f64::INFINITY, 0.0, 0.0)), 0.0);
    }

    #[test]
    fn bad_geometry_is_named() {
        assert_eq!(
            AxisDistance::new(DVec3::ZERO, DVec3::ZERO),
            Err(SolidError::Direction("axis direction"))
        );
        assert_eq!(
            PlaneDistance::new(DVec3::NAN, DVec3::X),
            Err(SolidError::Point("plane point"))
        );
        assert_eq!(
            PlaneDistance::new(DVec3::ZERO, DVec3::NAN),
            Err(SolidError::Direction("plane normal"))
        );
    }
}
