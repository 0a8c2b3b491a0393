//! Blinn-Phong materials whose every parameter can be a texture.
//!
//! Outgoing radiance at a point with unit shading normal `N`, view direction
//! `V`, and per light the direction `L`, half vector `H = (L + V) / |L + V|`
//! and irradiance `E` (zero when shadowed):
//!
//! ```text
//! Lo = ka A kD C + e C + sum_lights E ( kD C max(0, N.L) + kS max(0, N.H)^n ) + m Lr
//! ```
//!
//! with `C` the colour, `A` the scene's ambient light, `ka` the material's
//! ambient factor, `e` its emission, `n` the shininess, `m` the mirror
//! reflectance and `Lr` the radiance along the mirror direction (one level).
//! All in linear light.

use crate::texture::{Bump, ColorParam, NormalMap, ScalarParam, TexCtx};
use glam::{DVec3, Vec3};

/// A surface material.
#[derive(Clone, Debug)]
pub struct Material {
    /// Surface colour `C` (linear RGB).
    pub color: ColorParam,
    /// Diffuse reflectance, clamped to `[0, 1]`.
    pub kd: ScalarParam,
    /// Specular reflectance, clamped to `[0, 1]`.
    pub ks: ScalarParam,
    /// Blinn-Phong exponent, clamped to `[1, 10000]`.
    pub shininess: ScalarParam,
    /// Ambient factor `ka` (>= 0).
    pub ambient: f32,
    /// Emission `e` (>= 0): the colour shown without any light.
    pub emission: f32,
    /// Mirror reflectance `m` in `[0, 1]`.
    pub mirror: ScalarParam,
    /// Optional bump map.
    pub bump: Option<Bump>,
    /// Optional tangent-space normal map (applied after the bump).
    pub normal_map: Option<NormalMap>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            color: ColorParam::Const(Vec3::splat(0.7)),
            kd: ScalarParam::Const(0.8),
            ks: ScalarParam::Const(0.2),
            shininess: ScalarParam::Const(40.0),
            ambient: 1.0,
            emission: 0.0,
            mirror: ScalarParam::Const(0.0),
            bump: None,
            normal_map: None,
        }
    }
}

/// A material evaluated at one shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluated {
    /// Colour.
    pub color: Vec3,
    /// Diffuse reflectance in `[0, 1]`.
    pub kd: f32,
    /// Specular reflectance in `[0, 1]`.
    pub ks: f32,
    /// Exponent in `[1, 10000]`.
    pub shininess: f32,
    /// Mirror reflectance in `[0, 1]`.
    pub mirror: f32,
    /// Unit shading normal (object space) after bump and normal maps.
    pub normal: DVec3,
}

fn clamp_or(v: f32, lo: f32, hi: f32) -> f32 {
    if v.is_nan() {
        lo
    } else {
        v.clamp(lo, hi)
    }
}

impl Material {
    /// Evaluates every parameter at `ctx`; `ns` is the unperturbed unit
    /// shading normal in object space. NaN texture values clamp to the
    /// range's lower end (colour NaN to 0).
    #[must_use]
    pub fn eval(&self, ctx: &TexCtx, ns: DVec3) -> Evaluated {
        let mut n = ns;
        if let Some(b) = &self.bump {
            n = b.apply(ctx, n);
        }
        if let Some(m) = &self.normal_map {
            n = m.apply(ctx, n);
        }
        let c = self.color.eval(ctx);
        let c = Vec3::new(
            clamp_or(c.x, 0.0, 1e4),
            clamp_or(c.y, 0.0, 1e4),
            clamp_or(c.z, 0.0, 1e4),
        );
        Evaluated {
            color: c,
            kd: clamp_or(self.kd.eval(ctx), 0.0, 1.0),
            ks: clamp_or(self.ks.eval(ctx), 0.0, 1.0),
            shininess: clamp_or(self.shininess.eval(ctx), 1.0, 1e4),
            mirror: clamp_or(self.mirror.eval(ctx), 0.0, 1.0),
            normal: n,
        }
    }
}
