//! Triplanar mapping: three planar projections (along texture-space x, y
//! and z, oriented like the [`super::cube`] faces on the normal's side)
//! blended by the normal, `w_i = |n_i|^k / sum_j |n_j|^k`.
//!
//! Not a single `(u, v)`: [`Triplanar::projections`] returns the three
//! coordinates with their weights, and [`Triplanar::color`] samples a
//! texture with them. Sharpness `k` (typically 2 to 8) narrows the blend
//! zones; with `k -> infinity` it becomes the box mapping.

use super::cube::Face;
use super::{finite, TexCoord, Transform};
use crate::field::ColorField;
use glam::{DAffine3, DVec2, DVec3, Vec3};

/// Triplanar blending of three planar projections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triplanar {
    /// World -> texture space (the projections see `[-1, 1]` as one image).
    pub transform: Transform,
    /// Blend exponent `k` (>= 1; default 4).
    pub sharpness: f64,
}

impl Default for Triplanar {
    fn default() -> Self {
        Triplanar {
            transform: Transform::default(),
            sharpness: 4.0,
        }
    }
}

impl Triplanar {
    /// With `texture_from_world` and sharpness `k` (clamped to `[1, 64]`;
    /// NaN -> 4).
    #[must_use]
    pub fn new(texture_from_world: DAffine3, sharpness: f64) -> Self {
        Triplanar {
            transform: Transform::new(texture_from_world),
            sharpness: if sharpness.is_nan() {
                4.0
            } else {
                sharpness.clamp(1.0, 64.0)
            },
        }
    }

    /// The blend weights for world normal `n` (non-negative, sum 1; a zero
    /// or non-finite normal gives `(1/3, 1/3, 1/3)`).
    #[must_use]
    pub fn weights(&self, n: DVec3) -> DVec3 {
        let a = self.transform.normal(n).abs();
        let w = DVec3::new(
            a.x.powf(self.sharpness),
            a.y.powf(self.sharpness),
            a.z.powf(self.sharpness),
        );
        let s = w.x + w.y + w.z;
        if s.is_finite() && s > 0.0 {
            w / s
        } else {
            DVec3::splat(1.0 / 3.0)
        }
    }

    /// The x, y and z projections of world point `p` (each with its
    /// gradients) and their weights.
    #[must_use]
    pub fn projections(&self, p: DVec3, n: DVec3) -> [(TexCoord, f64); 3] {
        let q = finite(self.transform.point(p));
        let nt = self.transform.normal(n);
        let w = self.weights(n);
        let pick = |pos: Face, neg: Face, s: f64| if s < 0.0 { neg } else { pos };
        let faces = [
            pick(Face::PosX, Face::NegX, nt.x),
            pick(Face::PosY, Face::NegY, nt.y),
            pick(Face::PosZ, Face::NegZ, nt.z),
        ];
        let mut out = [(TexCoord::default(), 0.0); 3];
        for (i, f) in faces.into_iter().enumerate() {
            let (uv, du, dv) = f.project(q);
            out[i] = (
                TexCoord {
                    uv,
                    du_dp: self.transform.gradient(du),
                    dv_dp: self.transform.gradient(dv),
                },
                w[i],
            );
        }
        out
    }

    /// The blended colour of `tex` (sampled at each projection's `uv`).
    #[must_use]
    pub fn color<T: ColorField<DVec2> + ?Sized>(&self, tex: &T, p: DVec3, n: DVec3) -> Vec3 {
        self.projections(p, n)
            .iter()
            .filter(|(_, w)| *w > 0.0)
            .map(|(tc, w)| tex.color(tc.uv) * *w as f32)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::{BoxMapping, Mapping};
    use glam::DVec2;

    #[test]
    fn weights_sum_to_one_and_follow_the_normal() {
        let t = Triplanar::default();
        for n in [
            DVec3::new(0.3, -0.4, 0.8),
            DVec3::X,
            DVec3::ZERO,
            DVec3::splat(f64::NAN),
        ] {
            let w = t.weights(n);
            assert!(
                (w.x + w.y + w.z - 1.0).abs() < 1e-12 && w.min_element() >= 0.0,
                "{n} {w}"
            );
        }
        assert_eq!(t.weights(DVec3::Z), DVec3::Z);
        let w = t.weights(DVec3::new(0.1, 0.2, 0.9));
        assert!(w.z > 0.99);
    }

    #[test]
    fn axis_normal_equals_box_mapping() {
        struct Uv;
        impl ColorField<DVec2> for Uv {
            fn color(&self, p: DVec2) -> Vec3 {
                Vec3::new(p.x as f32, p.y as f32, 0.0)
            }
        }
        let t = Triplanar::default();
        let b = BoxMapping::new();
        let p = DVec3::new(0.3, -0.2, 0.7);
        for n in [DVec3::X, -DVec3::Y, DVec3::Z, -DVec3::Z] {
            let c = t.color(&Uv, p, n);
            let uv = b.map(p, n).uv;
            assert!(
                (c - Vec3::new(uv.x as f32, uv.y as f32, 0.0)).length() < 1e-6,
                "{n}"
            );
        }
    }

    #[test]
    fn blend_is_continuous_in_the_normal() {
        let tex = crate::field::Grey {
            field: crate::field::FnField(|p: DVec2| (p.x * 3.0).sin() as f32 + p.y as f32),
            scale: 1.0,
            offset: 0.0,
        };
        let t = Triplanar::new(DAffine3::IDENTITY, 4.0);
        let p = DVec3::new(0.2, 0.4, -0.1);
        let mut prev = t.color(&tex, p, DVec3::X);
        for k in 1..=100 {
            let a = k as f64 * std::f64::consts::FRAC_PI_2 / 100.0;
            let c = t.color(&tex, p, DVec3::new(a.cos(), 0.0, a.sin()));
            assert!((c - prev).length() < 0.1, "step {k}");
            prev = c;
        }
    }
}
