//! Planar mapping: project onto a plane spanned by two texture-space
//! vectors (pbrt's `PlanarMapping`).
//!
//! `u = s . p_tex + offset.x`, `v = t . p_tex + offset.y` with
//! `p_tex = texture_from_world(p)`. The lengths of `s` and `t` set the
//! scale (texture repeats per world unit), `offset` shifts it. Gradients are
//! constant: `du/dp = L^T s`, `dv/dp = L^T t` (L the linear part of the
//! transform). Invertible within the plane when `s` and `t` are
//! independent: [`Planar::point`].

use super::{finite, Mapping, TexCoord, Transform};
use glam::{DAffine3, DVec2, DVec3};

/// Planar projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planar {
    /// World -> texture space.
    pub transform: Transform,
    /// Texture-space direction of increasing `u` (its length is the scale).
    pub s: DVec3,
    /// Texture-space direction of increasing `v`.
    pub t: DVec3,
    /// Added to `(u, v)`.
    pub offset: DVec2,
}

impl Planar {
    /// Projection with directions `s`, `t`, identity transform, no offset.
    #[must_use]
    pub fn new(s: DVec3, t: DVec3) -> Self {
        Planar {
            transform: Transform::default(),
            s,
            t,
            offset: DVec2::ZERO,
        }
    }

    /// The xy plane: `u = x`, `v = y`.
    #[must_use]
    pub fn xy() -> Self {
        Planar::new(DVec3::X, DVec3::Y)
    }

    /// This mapping with another `texture_from_world`.
    #[must_use]
    pub fn with_transform(mut self, texture_from_world: DAffine3) -> Self {
        self.transform = Transform::new(texture_from_world);
        self
    }

    /// This mapping with an offset.
    #[must_use]
    pub fn with_offset(mut self, offset: DVec2) -> Self {
        self.offset = offset;
        self
    }

    /// The texture-space point on the plane through the origin spanned by
    /// `s` and `t` that maps to `uv` (the inverse within the plane); `None`
    /// when `s` and `t` are parallel.
    #[must_use]
    pub fn point(&self, uv: DVec2) -> Option<DVec3> {
        // p = a s + b t with s.p = u', t.p = v': a 2x2 Gram system.
        let (u, v) = (uv.x - self.offset.x, uv.y - self.offset.y);
        let (ss, st, tt) = (self.s.dot(self.s), self.s.dot(self.t), self.t.dot(self.t));
        let det = ss * tt - st * st;
        if det.abs() < 1e-300 {
            return None;
        }
        let a = (u * tt - v * st) / det;
        let b = (v * ss - u * st) / det;
        Some(self.s * a + self.t * b)
    }
}

impl Mapping for Planar {
    /// Non-finite point components count as 0.
    fn map(&self, p: DVec3, _n: DVec3) -> TexCoord {
        let q = finite(self.transform.point(p));
        TexCoord {
            uv: DVec2::new(self.s.dot(q), self.t.dot(q)) + self.offset,
            du_dp: self.transform.gradient(self.s),
            dv_dp: self.transform.gradient(self.t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::test_util::*;

    #[test]
    fn known_answers_and_round_trip() {
        let m = Planar::new(DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.0, 0.0, -1.0))
            .with_offset(DVec2::new(0.5, 0.25));
        assert_eq!(
            m.map(DVec3::new(1.0, 7.0, 3.0), DVec3::ZERO).uv,
            DVec2::new(2.5, -2.75)
        );
        let m = m.with_transform(transform());
        for q in points(50) {
            let uv = q.truncate() * 3.0;
            let p_tex = m.point(uv).unwrap();
            let p = m
                .transform
                .texture_from_world
                .inverse()
                .transform_point3(p_tex);
            let back = m.map(p, DVec3::ZERO).uv;
            assert!((back - uv).length() < 1e-9, "{uv} -> {back}");
        }
        assert!(Planar::new(DVec3::X, DVec3::X * 2.0)
            .point(DVec2::ONE)
            .is_none());
    }

    #[test]
    fn gradients_match_finite_differences() {
        let m = Planar::new(DVec3::new(1.0, 0.5, 0.0), DVec3::new(0.0, 0.3, 2.0))
            .with_transform(transform());
        for p in points(30) {
            check_gradients(&m, p, DVec3::Z, 1e-6);
        }
    }

    #[test]
    fn non_finite_is_defined() {
        let m = Planar::xy();
        assert_eq!(
            m.map(DVec3::new(f64::NAN, 2.0, 0.0), DVec3::Z).uv,
            DVec2::new(0.0, 2.0)
        );
    }
}
