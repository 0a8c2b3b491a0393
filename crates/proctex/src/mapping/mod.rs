//! Inverse mapping functions `[x, y, z] -> [u, v]` (lecture 2): how a 2D
//! texture is wrapped onto a surface.
//!
//! A mapping takes a surface point `p` (and its normal `n`, which the box
//! and triplanar mappings use to pick a face) in *world* space, moves it
//! into *texture* space with the affine transform `texture_from_world`
//! (named destination-from-source, as in pbrt), and there computes `(u, v)`
//! together with the gradients `du/dp`, `dv/dp` with respect to the world
//! point ([`TexCoord`]). Those gradients give the texture-space footprint
//! of a pixel ([`TexCoord::footprint`], for [`crate::table::MipMap`]) and
//! the tangent frame for bump mapping.
//!
//! - [`planar`]: `u = s . p + ds`, `v = t . p + dt` (any plane);
//! - [`cylindrical`]: angle around the texture-space z axis, height along it;
//! - [`spherical`]: longitude / latitude around the texture-space origin;
//! - [`cube`]: box mapping, one planar projection per face chosen by the
//!   dominant normal axis;
//! - [`triplanar`]: three planar projections blended by the normal (not a
//!   single `(u, v)`, so it samples the texture itself).
//!
//! Texture space conventions: z is the axis of the cylinder and the polar
//! axis of the sphere; `v` grows downward in images, so `v = 0` is the top
//! (the sphere's +z pole, the top `z = 1` of the unit cylinder and of the
//! cube's side faces).

pub mod cube;
pub mod cylindrical;
pub mod planar;
pub mod spherical;
pub mod triplanar;

pub use cube::BoxMapping;
pub use cylindrical::Cylindrical;
pub use planar::Planar;
pub use spherical::Spherical;
pub use triplanar::Triplanar;

use glam::{DAffine3, DMat3, DVec2, DVec3};

/// Texture coordinates with their gradients with respect to the world
/// point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoord {
    /// `(u, v)`; `[0, 1)` covers the texture once (mappings that tile may
    /// go outside; the texture's wrap mode decides).
    pub uv: DVec2,
    /// Gradient of `u` with respect to the world point (per world unit).
    pub du_dp: DVec3,
    /// Gradient of `v` with respect to the world point.
    pub dv_dp: DVec3,
}

impl TexCoord {
    /// The texture-space footprint `(dudx, dvdx, dudy, dvdy)` of a pixel
    /// whose surface point moves by `dpdx` / `dpdy` per screen pixel (the
    /// arguments of [`crate::table::MipMap::sample`]).
    #[must_use]
    pub fn footprint(&self, dpdx: DVec3, dpdy: DVec3) -> [f64; 4] {
        let (x, y) = (self.along(dpdx), self.along(dpdy));
        [x.x, x.y, y.x, y.y]
    }

    /// The change of `(u, v)` when the world point moves by `w` (the chain
    /// rule: `(du/dp . w, dv/dp . w)`): with `w = dP/dx` a pixel's
    /// footprint, with `w = dP/du` a surface tangent's image in texture
    /// space.
    #[inline]
    #[must_use]
    pub fn along(&self, w: DVec3) -> DVec2 {
        DVec2::new(self.du_dp.dot(w), self.dv_dp.dot(w))
    }
}

/// An inverse mapping function.
pub trait Mapping: Send + Sync {
    /// `(u, v)` and their gradients at world point `p` with world normal `n`
    /// (`n` need not be unit length; mappings that ignore it accept zero).
    fn map(&self, p: DVec3, n: DVec3) -> TexCoord;
}

/// The world <-> texture transform shared by the mappings, with the
/// matrices its derivatives need, computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// World point -> texture-space point.
    pub texture_from_world: DAffine3,
    /// Transposed linear part: maps a texture-space gradient to a world
    /// gradient (`grad_world = L^T grad_tex`).
    grad_to_world: DMat3,
    /// Inverse transpose of the linear part: maps world normals to texture
    /// space.
    normal_to_texture: DMat3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::new(DAffine3::IDENTITY)
    }
}

impl Transform {
    /// Wraps `texture_from_world`. A singular linear part gives zero
    /// normals (faces then fall back to +z).
    #[must_use]
    pub fn new(texture_from_world: DAffine3) -> Self {
        let l = texture_from_world.matrix3;
        let inv = if l.determinant().abs() > 1e-300 {
            l.inverse()
        } else {
            DMat3::ZERO
        };
        Transform {
            texture_from_world,
            grad_to_world: l.transpose(),
            normal_to_texture: inv.transpose(),
        }
    }

    /// The point in texture space. Non-finite components of `p` (and of the
    /// result) count as 0, so every mapping is defined everywhere.
    #[inline]
    #[must_use]
    pub fn point(&self, p: DVec3) -> DVec3 {
        finite(self.texture_from_world.transform_point3(finite(p)))
    }

    /// A texture-space gradient as a world-space gradient.
    #[inline]
    #[must_use]
    pub fn gradient(&self, g: DVec3) -> DVec3 {
        self.grad_to_world * g
    }

    /// A world normal in texture space (not normalised).
    #[inline]
    #[must_use]
    pub fn normal(&self, n: DVec3) -> DVec3 {
        self.normal_to_texture * n
    }
}

/// Replaces non-finite components by 0 (mappings document that a
/// non-finite point maps like the texture-space origin's component).
#[inline]
pub(crate) fn finite(p: DVec3) -> DVec3 {
    DVec3::new(
        if p.x.is_finite() { p.x } else { 0.0 },
        if p.y.is_finite() { p.y } else { 0.0 },
        if p.z.is_finite() { p.z } else { 0.0 },
    )
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::*;

    /// A fixed, non-trivial texture_from_world (rotation, scale, shift).
    pub fn transform() -> DAffine3 {
        DAffine3::from_scale_rotation_translation(
            DVec3::new(1.5, 0.8, 1.2),
            glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1),
            DVec3::new(0.2, -0.4, 0.1),
        )
    }

    /// Checks du/dp and dv/dp against central differences at `p`, skipping
    /// points within `h` of a seam (u jump).
    pub fn check_gradients(m: &dyn Mapping, p: DVec3, n: DVec3, tol: f64) {
        let h = 1e-6;
        let tc = m.map(p, n);
        for (k, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
            let a = m.map(p + e * h, n).uv;
            let b = m.map(p - e * h, n).uv;
            let d = (a - b) / (2.0 * h);
            if (a.x - b.x).abs() > 0.5 {
                continue; // straddles the u seam
            }
            assert!(
                (d.x - tc.du_dp[k]).abs() < tol,
                "du/dp{k} at {p}: fd {} vs {}",
                d.x,
                tc.du_dp[k]
            );
            assert!(
                (d.y - tc.dv_dp[k]).abs() < tol,
                "dv/dp{k} at {p}: fd {} vs {}",
                d.y,
                tc.dv_dp[k]
            );
        }
    }

    /// Deterministic pseudo-random points in [-1, 1]^3.
    pub fn points(n: usize) -> Vec<DVec3> {
        (0..n)
            .map(|i| {
                let f = |a: f64| ((i as f64 + 1.0) * a).fract() * 2.0 - 1.0;
                DVec3::new(f(0.618_034), f(0.754_877_7), f(0.569_840_3))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_is_the_chain_rule() {
        let m = Planar::new(DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.0, 0.5, 0.0));
        let tc = m.map(DVec3::ZERO, DVec3::Z);
        assert_eq!(
            tc.footprint(DVec3::new(0.1, 0.2, 0.0), DVec3::new(0.0, 0.4, 1.0)),
            [0.2, 0.1, 0.0, 0.2]
        );
        assert_eq!(tc.along(DVec3::new(0.1, 0.2, 5.0)), DVec2::new(0.2, 0.1));
    }

    #[test]
    fn transform_maps_gradients_and_normals() {
        let t = Transform::new(test_util::transform());
        // A tangent vector stays orthogonal to the normal after mapping.
        let n = DVec3::new(0.3, -0.5, 0.8).normalize();
        let tangent = n.any_orthonormal_vector();
        let tn = t.normal(n);
        let tt = t.texture_from_world.transform_vector3(tangent);
        assert!(tn.dot(tt).abs() < 1e-12);
        // grad of (c . p_tex) in world = L^T c.
        let c = DVec3::new(1.0, 2.0, -1.0);
        let p = DVec3::new(0.3, 0.1, -0.2);
        let h = 1e-6;
        let g = t.gradient(c);
        for (k, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
            let fd = (c.dot(t.point(p + e * h)) - c.dot(t.point(p - e * h))) / (2.0 * h);
            assert!((fd - g[k]).abs() < 1e-8);
        }
    }
}
