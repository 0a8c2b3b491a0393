//! Spherical (longitude / latitude) mapping around the texture-space
//! origin, with z the polar axis.
//!
//! With `p_tex = (x, y, z)`, `r = |p_tex|`: `u = atan2(y, x) / (2 pi)` in
//! `[0, 1)` (as [`super::cylindrical`]), `v = theta / pi` with
//! `theta = acos(z / r)`: `v = 0` at the +z pole (the image's top row),
//! `v = 1` at -z. An equirectangular image therefore covers the sphere
//! once.
//!
//! Gradients: `du/dp = (-y, x, 0) / (2 pi rho^2)`,
//! `dv/dp = (x z / rho, y z / rho, -rho) / (pi r^2)`, `rho^2 = x^2 + y^2`.
//! At the poles (`rho = 0`) both are singular; there `u = 0` and both
//! gradients are 0. At the centre (`r = 0`) `uv = (0, 0.5)`, gradients 0.

use super::cylindrical::azimuth;
use super::{finite, Mapping, TexCoord, Transform};
use glam::{DAffine3, DVec2, DVec3};
use std::f64::consts::{PI, TAU};

/// Longitude / latitude mapping.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spherical {
    /// World -> texture space (centre and orientation of the sphere).
    pub transform: Transform,
}

impl Spherical {
    /// Centred on the world origin, pole +z.
    #[must_use]
    pub fn new() -> Self {
        Spherical::default()
    }

    /// With `texture_from_world`.
    #[must_use]
    pub fn with_transform(texture_from_world: DAffine3) -> Self {
        Spherical {
            transform: Transform::new(texture_from_world),
        }
    }

    /// The texture-space unit direction that maps to `uv`.
    #[must_use]
    pub fn direction(uv: DVec2) -> DVec3 {
        let (phi, theta) = (uv.x * TAU, uv.y * PI);
        DVec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        )
    }
}

impl Mapping for Spherical {
    /// Non-finite texture-space components count as 0.
    fn map(&self, p: DVec3, _n: DVec3) -> TexCoord {
        let q = finite(self.transform.point(p));
        let r2 = q.length_squared();
        if r2 == 0.0 {
            return TexCoord {
                uv: DVec2::new(0.0, 0.5),
                ..TexCoord::default()
            };
        }
        let rho = (q.x * q.x + q.y * q.y).sqrt();
        let (u, du) = azimuth(q);
        let theta = rho.atan2(q.z);
        let dv = if rho == 0.0 {
            DVec3::ZERO
        } else {
            DVec3::new(q.x * q.z / rho, q.y * q.z / rho, -rho) / (PI * r2)
        };
        TexCoord {
            uv: DVec2::new(u, theta / PI),
            du_dp: self.transform.gradient(du),
            dv_dp: self.transform.gradient(dv),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::test_util::*;

    #[test]
    fn poles_axes_and_centre() {
        let m = Spherical::new();
        let uv = |p: DVec3| m.map(p, DVec3::ZERO).uv;
        assert_eq!(uv(DVec3::new(0.0, 0.0, 2.0)), DVec2::new(0.0, 0.0));
        assert_eq!(uv(DVec3::new(0.0, 0.0, -0.5)), DVec2::new(0.0, 1.0));
        assert_eq!(uv(DVec3::new(1.0, 0.0, 0.0)), DVec2::new(0.0, 0.5));
        assert_eq!(uv(DVec3::new(0.0, 1.0, 0.0)), DVec2::new(0.25, 0.5));
        assert_eq!(uv(DVec3::new(-1.0, 0.0, 0.0)), DVec2::new(0.5, 0.5));
        assert_eq!(uv(DVec3::ZERO), DVec2::new(0.0, 0.5));
        let pole = m.map(DVec3::Z, DVec3::ZERO);
        assert_eq!((pole.du_dp, pole.dv_dp), (DVec3::ZERO, DVec3::ZERO));
        // Near the pole the value converges to the pole's row for any u.
        for k in 0..8 {
            let a = k as f64 * 0.785;
            let near = uv(DVec3::new(1e-9 * a.cos(), 1e-9 * a.sin(), 1.0));
            assert!(near.y < 1e-9);
        }
        assert!(m.map(DVec3::splat(f64::NAN), DVec3::ZERO).uv.is_finite());
    }

    #[test]
    fn round_trip() {
        let m = Spherical::with_transform(transform());
        let inv = transform().inverse();
        for q in points(60) {
            let uv = DVec2::new((q.x + 1.0) / 2.0 * 0.999, (q.y + 1.0) / 2.0 * 0.98 + 0.01);
            let p = inv.transform_point3(Spherical::direction(uv) * 1.7);
            let back = m.map(p, DVec3::ZERO).uv;
            assert!((back - uv).length() < 1e-9, "{uv} -> {back}");
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let m = Spherical::with_transform(transform());
        for p in points(40) {
            check_gradients(&m, p, DVec3::Z, 1e-4);
        }
    }

    #[test]
    fn seam_is_continuous_with_repeat() {
        use crate::table::{Filter, TableTexture, Texture, WrapMode};
        let t = Texture::from_fn(16, 8, 1, |x, y| {
            glam::Vec4::splat(((x * 5 + y * 3) % 7) as f32)
        })
        .unwrap();
        let tex = TableTexture::new(t, Filter::BSpline, WrapMode::default());
        let m = Spherical::new();
        for z in [-0.7, 0.0, 0.4] {
            let a = m.map(DVec3::new(1.0, -1e-9, z), DVec3::ZERO);
            let b = m.map(DVec3::new(1.0, 1e-9, z), DVec3::ZERO);
            assert!(a.uv.x > 0.99 && b.uv.x < 0.01);
            assert!((tex.sample(a.uv).x - tex.sample(b.uv).x).abs() < 1e-5);
            assert!((a.du_dp - b.du_dp).length() < 1e-6 && (a.dv_dp - b.dv_dp).length() < 1e-6);
        }
    }
}
