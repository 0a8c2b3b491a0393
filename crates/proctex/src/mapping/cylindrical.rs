//! Cylindrical mapping: the angle around the texture-space z axis and the
//! height along it.
//!
//! With `p_tex = (x, y, z)`, `phi = atan2(y, x)`:
//! `u = phi / (2 pi)` wrapped into `[0, 1)` (`u = 0` on +x, `0.25` on +y;
//! increasing counter-clockwise seen from +z, so the image is not mirrored
//! seen from outside), and `v = (1 - z) / 2` (the unit cylinder `z` in
//! `[-1, 1]` carries the image once, its top row at `z = 1`).
//!
//! # Seam
//! `u` jumps from 1 to 0 across the half-plane `y = 0, x > 0`; with a
//! `repeat` wrap on `u` the texture is continuous there, and so are the
//! gradients. On the axis (`x = y = 0`) `u = 0` and `du/dp = 0`.

use super::{finite, Mapping, TexCoord, Transform};
use glam::{DAffine3, DVec2, DVec3};
use std::f64::consts::TAU;

/// Cylindrical projection around the texture-space z axis.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cylindrical {
    /// World -> texture space (places, orients and scales the cylinder).
    pub transform: Transform,
}

impl Cylindrical {
    /// Around the world z axis, unit height scale.
    #[must_use]
    pub fn new() -> Self {
        Cylindrical::default()
    }

    /// With `texture_from_world`.
    #[must_use]
    pub fn with_transform(texture_from_world: DAffine3) -> Self {
        Cylindrical {
            transform: Transform::new(texture_from_world),
        }
    }

    /// The texture-space point on the unit-radius cylinder that maps to `uv`
    /// (`u` in `[0, 1)`).
    #[must_use]
    pub fn point(uv: DVec2) -> DVec3 {
        let phi = uv.x * TAU;
        DVec3::new(phi.cos(), phi.sin(), 1.0 - 2.0 * uv.y)
    }
}

/// `atan2(y, x) / 2 pi` in `[0, 1)` and its gradient; 0 on the axis.
#[inline]
pub(crate) fn azimuth(q: DVec3) -> (f64, DVec3) {
    let rho2 = q.x * q.x + q.y * q.y;
    if rho2 == 0.0 {
        return (0.0, DVec3::ZERO);
    }
    let mut u = (q.y.atan2(q.x) / TAU).rem_euclid(1.0);
    if u >= 1.0 {
        u = 0.0;
    }
    (u, DVec3::new(-q.y, q.x, 0.0) / (TAU * rho2))
}

impl Mapping for Cylindrical {
    /// Non-finite texture-space components count as 0.
    fn map(&self, p: DVec3, _n: DVec3) -> TexCoord {
        let q = finite(self.transform.point(p));
        let (u, du) = azimuth(q);
        TexCoord {
            uv: DVec2::new(u, 0.5 * (1.0 - q.z)),
            du_dp: self.transform.gradient(du),
            dv_dp: self.transform.gradient(DVec3::new(0.0, 0.0, -0.5)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::test_util::*;

    #[test]
    fn known_answers_on_the_axes() {
        let m = Cylindrical::new();
        let uv = |p: DVec3| m.map(p, DVec3::ZERO).uv;
        assert_eq!(uv(DVec3::new(2.0, 0.0, 1.0)), DVec2::new(0.0, 0.0));
        assert_eq!(uv(DVec3::new(0.0, 3.0, 0.0)), DVec2::new(0.25, 0.5));
        assert_eq!(uv(DVec3::new(-1.0, 0.0, -1.0)), DVec2::new(0.5, 1.0));
        assert_eq!(uv(DVec3::new(0.0, -1.0, 0.0)), DVec2::new(0.75, 0.5));
        let axis = m.map(DVec3::new(0.0, 0.0, 0.3), DVec3::ZERO);
        assert_eq!((axis.uv.x, axis.du_dp), (0.0, DVec3::ZERO));
    }

    #[test]
    fn round_trip() {
        let m = Cylindrical::with_transform(transform());
        let inv = transform().inverse();
        for q in points(60) {
            let uv = DVec2::new((q.x + 1.0) / 2.0 * 0.999, q.y);
            let p = inv.transform_point3(Cylindrical::point(uv));
            let back = m.map(p, DVec3::ZERO).uv;
            assert!((back - uv).length() < 1e-9, "{uv} -> {back}");
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let m = Cylindrical::with_transform(transform());
        for p in points(40) {
            check_gradients(&m, p, DVec3::Z, 1e-5);
        }
    }

    #[test]
    fn seam_is_continuous_with_repeat() {
        use crate::table::{Filter, TableTexture, Texture, WrapMode};
        let t = Texture::from_fn(16, 8, 1, |x, y| {
            glam::Vec4::splat(((x * 5 + y * 3) % 7) as f32)
        })
        .unwrap();
        let tex = TableTexture::new(t, Filter::Bicubic, WrapMode::default());
        let m = Cylindrical::new();
        for z in [-0.7, 0.0, 0.4] {
            let a = m.map(DVec3::new(1.0, -1e-9, z), DVec3::ZERO);
            let b = m.map(DVec3::new(1.0, 1e-9, z), DVec3::ZERO);
            assert!(a.uv.x > 0.99 && b.uv.x < 0.01);
            let (va, vb) = (tex.sample(a.uv).x, tex.sample(b.uv).x);
            assert!((va - vb).abs() < 1e-5, "{va} vs {vb}");
            assert!((a.du_dp - b.du_dp).length() < 1e-6);
        }
    }
}
