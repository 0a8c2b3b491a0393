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
//!
//! A material set (a `mat-*` preset's maps) drives the same model: `roughness`
//! `r` replaces `kD`, `kS` and `n` by [`gloss_from_roughness`], and `ao`
//! (ambient occlusion, 1 open) multiplies the ambient term, which is the
//! only term standing for light from the whole hemisphere:
//! `Lo = ka ao A kD C + ...`.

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
    /// Optional roughness `r` in `[0, 1]` (clamped): when present it sets
    /// `kd`, `ks` and `shininess` at every point by
    /// [`gloss_from_roughness`], and those three fields are ignored.
    pub roughness: Option<ScalarParam>,
    /// Ambient occlusion in `[0, 1]` (clamped; 1: fully open, the default),
    /// multiplying the ambient term.
    pub ao: ScalarParam,
}

/// Blinn-Phong `(kd, ks, shininess)` for a roughness `r` (clamped to
/// `[0, 1]`, NaN as 1): the exponent is the usual match of a Beckmann/GGX
/// lobe of width `alpha = r^2`, `n = 2 / alpha^2 - 2` clamped to
/// `[1, 10000]`; the specular reflectance falls from 0.5 (polished) to 0.04
/// (a dielectric's grazing-free minimum), `ks = 0.04 + 0.46 (1 - r)^2`, and
/// the diffuse takes the rest, `kd = 1 - ks`, so `kd + ks = 1`.
#[must_use]
pub fn gloss_from_roughness(r: f32) -> (f32, f32, f32) {
    let r = if r.is_nan() { 1.0 } else { r.clamp(0.0, 1.0) };
    let alpha2 = (r * r * r * r).max(1e-8);
    let shininess = (2.0 / alpha2 - 2.0).clamp(1.0, 1e4);
    let ks = 0.04 + 0.46 * (1.0 - r) * (1.0 - r);
    (1.0 - ks, ks, shininess)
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
            roughness: None,
            ao: ScalarParam::Const(1.0),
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
    /// Ambient occlusion in `[0, 1]`.
    pub ao: f32,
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
        let (kd, ks, shininess) = match &self.roughness {
            Some(r) => gloss_from_roughness(r.eval(ctx)),
            None => (
                clamp_or(self.kd.eval(ctx), 0.0, 1.0),
                clamp_or(self.ks.eval(ctx), 0.0, 1.0),
                clamp_or(self.shininess.eval(ctx), 1.0, 1e4),
            ),
        };
        Evaluated {
            color: c,
            kd,
            ks,
            shininess,
            mirror: clamp_or(self.mirror.eval(ctx), 0.0, 1.0),
            normal: n,
            ao: clamp_or(self.ao.eval(ctx), 0.0, 1.0),
        }
    }

    /// [`Material::eval`] at every context (`ns[i]` the unperturbed normal
    /// at `ctxs[i]`), each parameter's texture evaluated as one batch (its
    /// point kernels); the same values as evaluating each context alone.
    #[must_use]
    pub fn eval_batch(&self, ctxs: &[TexCtx], ns: &[DVec3]) -> Vec<Evaluated> {
        let k = ctxs.len().min(ns.len());
        let ctxs = &ctxs[..k];
        let mut n = ns[..k].to_vec();
        if let Some(b) = &self.bump {
            b.apply_batch(ctxs, &mut n);
        }
        if let Some(m) = &self.normal_map {
            m.apply_batch(ctxs, &mut n);
        }
        let mut c = vec![Vec3::ZERO; k];
        self.color.eval_batch(ctxs, &mut c);
        let scalar = |p: &ScalarParam| {
            let mut v = vec![0.0; k];
            p.eval_batch(ctxs, &mut v);
            v
        };
        let gloss: Vec<(f32, f32, f32)> = match &self.roughness {
            Some(r) => scalar(r).into_iter().map(gloss_from_roughness).collect(),
            None => {
                let (kd, ks) = (scalar(&self.kd), scalar(&self.ks));
                let shininess = scalar(&self.shininess);
                (0..k)
                    .map(|i| {
                        (
                            clamp_or(kd[i], 0.0, 1.0),
                            clamp_or(ks[i], 0.0, 1.0),
                            clamp_or(shininess[i], 1.0, 1e4),
                        )
                    })
                    .collect()
            }
        };
        let (mirror, ao) = (scalar(&self.mirror), scalar(&self.ao));
        (0..k)
            .map(|i| Evaluated {
                color: Vec3::new(
                    clamp_or(c[i].x, 0.0, 1e4),
                    clamp_or(c[i].y, 0.0, 1e4),
                    clamp_or(c[i].z, 0.0, 1e4),
                ),
                kd: gloss[i].0,
                ks: gloss[i].1,
                shininess: gloss[i].2,
                mirror: clamp_or(mirror[i], 0.0, 1.0),
                normal: n[i],
                ao: clamp_or(ao[i], 0.0, 1.0),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::library::{lookup_2d, lookup_3d, names_2d, solid_names};
    use crate::texture::{Mapping, MappingKind};
    use glam::{DAffine3, DVec2};
    use proctex::hash::{hash3, to_unit};
    use proctex::Seed;

    /// `n` shading contexts spread over `[-3, 3]^3` with varied normals,
    /// uv, tangents (some degenerate) and footprints (some zero).
    fn contexts(n: usize) -> Vec<TexCtx> {
        let r = |i: usize, k: i32| f64::from(to_unit(hash3(0x51DE, i as i32, k, 0))) * 2.0 - 1.0;
        let v = |i: usize, k: i32| DVec3::new(r(i, k), r(i, k + 1), r(i, k + 2));
        (0..n)
            .map(|i| {
                let (footprint, tangents) = (i % 5 != 0, i % 11 != 3);
                TexCtx {
                    p: v(i, 0) * 3.0,
                    n: v(i, 3).normalize_or(DVec3::Y),
                    uv: DVec2::new(r(i, 6), r(i, 7)) * 0.5 + 0.5,
                    dpdu: if tangents { v(i, 8) } else { DVec3::ZERO },
                    dpdv: v(i, 11),
                    dpdx: v(i, 14) * 0.01 * f64::from(u8::from(footprint)),
                    dpdy: v(i, 17) * 0.01 * f64::from(u8::from(footprint)),
                    duvdx: DVec2::new(r(i, 20), r(i, 21)) * 0.01,
                    duvdy: DVec2::new(r(i, 22), r(i, 23)) * 0.01,
                }
            })
            .collect()
    }

    fn bits_v3(v: Vec3) -> [u32; 3] {
        [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
    }

    fn bits_d3(v: DVec3) -> [u64; 3] {
        [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
    }

    fn bits_eval(e: &Evaluated) -> ([u32; 3], [u32; 5], [u64; 3]) {
        (
            bits_v3(e.color),
            [e.kd, e.ks, e.shininess, e.mirror, e.ao].map(f32::to_bits),
            bits_d3(e.normal),
        )
    }

    /// Every batch entry of the parameters, bump and normal map equals its
    /// per-context entry bit for bit.
    fn check_params(
        what: &str,
        color: &crate::texture::ColorParam,
        scalar: &ScalarParam,
        normal_map: Option<&NormalMap>,
        ctxs: &[TexCtx],
    ) {
        let ns: Vec<DVec3> = ctxs.iter().map(|c| c.n).collect();
        let mut c = vec![Vec3::ZERO; ctxs.len()];
        color.eval_batch(ctxs, &mut c);
        let mut v = vec![0.0f32; ctxs.len()];
        scalar.eval_batch(ctxs, &mut v);
        let mut d = vec![(0.0, DVec2::ZERO); ctxs.len()];
        scalar.eval_duv_batch(ctxs, &mut d);
        let bump = Bump {
            height: scalar.clone(),
            strength: 0.05,
        };
        let mut bumped = ns.clone();
        bump.apply_batch(ctxs, &mut bumped);
        let mut mapped = ns.clone();
        if let Some(m) = normal_map {
            m.apply_batch(ctxs, &mut mapped);
        }
        for (i, ctx) in ctxs.iter().enumerate() {
            assert_eq!(
                bits_v3(c[i]),
                bits_v3(color.eval(ctx)),
                "{what}: colour {i}"
            );
            assert_eq!(
                v[i].to_bits(),
                scalar.eval(ctx).to_bits(),
                "{what}: scalar {i}"
            );
            let (h, g) = scalar.eval_duv(ctx);
            assert_eq!(
                [d[i].0, d[i].1.x, d[i].1.y].map(f64::to_bits),
                [h, g.x, g.y].map(f64::to_bits),
                "{what}: duv {i}"
            );
            assert_eq!(
                bits_d3(bumped[i]),
                bits_d3(bump.apply(ctx, ns[i])),
                "{what}: bump {i}"
            );
            if let Some(m) = normal_map {
                assert_eq!(
                    bits_d3(mapped[i]),
                    bits_d3(m.apply(ctx, ns[i])),
                    "{what}: normal map {i}"
                );
            }
        }
    }

    /// The batch paths of parameters, bump and normal maps and whole
    /// materials give the per-context values bit for bit, for every 2D
    /// texture name (the renderer's own, every preset: core fields, graph
    /// programs, luminance of colour-only ones) through three mappings and
    /// every solid name (filtered fractals, clouds, programs at 3D points,
    /// luminance solids), at 67 contexts (not a multiple of the point
    /// kernels' 16 lanes).
    #[test]
    fn batches_equal_per_context_evaluation_for_every_texture() {
        let ctxs = contexts(67);
        let ns: Vec<DVec3> = ctxs.iter().map(|c| c.n).collect();
        let placement = DAffine3::from_scale_rotation_translation(
            DVec3::new(1.5, 0.7, 2.0),
            glam::DQuat::from_rotation_y(0.4),
            DVec3::new(0.3, -1.0, 0.2),
        );
        let uv_grid = lookup_2d("uv-grid", Seed(0)).unwrap();
        let names = names_2d();
        assert!(names.len() > 10, "{names:?}");
        for name in names {
            let t = lookup_2d(name, Seed(7)).unwrap();
            for kind in [MappingKind::Uv, MappingKind::Spherical, MappingKind::Box] {
                let mapping = Mapping::new(kind)
                    .with_transform(placement)
                    .with_st(DVec2::new(3.0, 2.0), DVec2::new(0.25, -0.5));
                let color = crate::texture::ColorParam::Mapped {
                    mapping: mapping.clone(),
                    tex: t.color.clone(),
                };
                let scalar = ScalarParam::Mapped {
                    mapping: mapping.clone(),
                    tex: t.scalar.clone(),
                    range: (0.2, 1.7),
                };
                let normal_map = NormalMap {
                    mapping: mapping.clone(),
                    tex: t.color.clone(),
                    strength: 0.8,
                };
                let what = format!("{name} ({})", mapping.name());
                check_params(&what, &color, &scalar, Some(&normal_map), &ctxs);
                let m = Material {
                    color,
                    kd: scalar.clone(),
                    ks: ScalarParam::Mapped {
                        mapping: mapping.clone(),
                        tex: t.scalar.clone(),
                        range: (1.0, -0.5),
                    },
                    shininess: ScalarParam::Mapped {
                        mapping: mapping.clone(),
                        tex: t.scalar.clone(),
                        range: (-5.0, 200.0),
                    },
                    mirror: scalar.clone(),
                    bump: Some(Bump {
                        height: scalar,
                        strength: 0.02,
                    }),
                    normal_map: Some(normal_map),
                    ..Material::default()
                };
                let batch = m.eval_batch(&ctxs, &ns);
                assert_eq!(batch.len(), ctxs.len());
                for (i, (b, ctx)) in batch.iter().zip(&ctxs).enumerate() {
                    assert_eq!(bits_eval(b), bits_eval(&m.eval(ctx, ns[i])), "{what}: {i}");
                }
            }
        }
        let names = solid_names();
        assert!(names.len() > 3, "{names:?}");
        for name in names {
            let t = lookup_3d(name, Seed(7)).unwrap();
            let color = crate::texture::ColorParam::Solid {
                texture_from_object: placement,
                tex: t.color.clone(),
            };
            let scalar = ScalarParam::Solid {
                texture_from_object: placement,
                tex: t.scalar.clone(),
                range: (0.2, 1.7),
            };
            check_params(name, &color, &scalar, None, &ctxs);
            let m = Material {
                color,
                kd: scalar.clone(),
                ks: ScalarParam::Const(0.3),
                shininess: ScalarParam::Solid {
                    texture_from_object: placement,
                    tex: t.scalar.clone(),
                    range: (1.0, 90.0),
                },
                mirror: ScalarParam::Const(0.1),
                bump: Some(Bump {
                    height: scalar,
                    strength: 0.02,
                }),
                normal_map: Some(NormalMap {
                    mapping: Mapping::new(MappingKind::Spherical),
                    tex: uv_grid.color.clone(),
                    strength: 1.0,
                }),
                ..Material::default()
            };
            let batch = m.eval_batch(&ctxs, &ns);
            for (i, (b, ctx)) in batch.iter().zip(&ctxs).enumerate() {
                assert_eq!(bits_eval(b), bits_eval(&m.eval(ctx, ns[i])), "{name}: {i}");
            }
        }
    }

    #[test]
    fn roughness_splits_kd_and_ks_and_narrows_the_lobe_as_it_falls() {
        assert_eq!(gloss_from_roughness(0.0), (0.5, 0.5, 1e4));
        let (kd, ks, n) = gloss_from_roughness(1.0);
        assert!((kd - 0.96).abs() < 1e-6 && (ks - 0.04).abs() < 1e-6 && n == 1.0);
        // Out of range and NaN clamp (NaN reads as fully rough).
        assert_eq!(gloss_from_roughness(-3.0), gloss_from_roughness(0.0));
        assert_eq!(gloss_from_roughness(7.0), gloss_from_roughness(1.0));
        assert_eq!(gloss_from_roughness(f32::NAN), gloss_from_roughness(1.0));
        // r = 0.5: alpha = 0.25, n = 2 / 0.0625 - 2 = 30.
        assert!((gloss_from_roughness(0.5).2 - 30.0).abs() < 1e-4);
        let mut last = gloss_from_roughness(0.0);
        for i in 1..=100 {
            let g = gloss_from_roughness(i as f32 / 100.0);
            assert!((g.0 + g.1 - 1.0).abs() < 1e-6, "kd + ks = 1 at {i}");
            assert!(g.1 < last.1 && g.2 <= last.2, "ks and n fall with r at {i}");
            last = g;
        }
    }

    /// A material set: roughness and ao read from a description's outputs
    /// replace kd/ks/shininess and scale the ambient factor, batch equal to
    /// per-context bit for bit; a constant ao clamps into [0, 1].
    #[test]
    fn roughness_and_ao_params_evaluate_in_batches_as_alone() {
        let ctxs = contexts(37);
        let ns: Vec<DVec3> = ctxs.iter().map(|c| c.n).collect();
        // mat-stone's first scalar output, its height in [0, 1].
        let t = lookup_2d("mat-stone", Seed(2)).unwrap();
        let mapped = |range| ScalarParam::Mapped {
            mapping: Mapping::new(MappingKind::Spherical),
            tex: t.scalar.clone(),
            range,
        };
        let m = Material {
            roughness: Some(mapped((-0.2, 1.2))),
            ao: mapped((0.3, 1.1)),
            ..Material::default()
        };
        let batch = m.eval_batch(&ctxs, &ns);
        let mut spread = (f32::INFINITY, f32::NEG_INFINITY);
        for (i, (b, ctx)) in batch.iter().zip(&ctxs).enumerate() {
            let one = m.eval(ctx, ns[i]);
            assert_eq!(bits_eval(b), bits_eval(&one), "{i}");
            assert!((b.kd + b.ks - 1.0).abs() < 1e-6 && (0.0..=1.0).contains(&b.ao));
            spread = (spread.0.min(b.ks), spread.1.max(b.ks));
        }
        assert!(
            spread.1 - spread.0 > 0.05,
            "ks follows the texture: {spread:?}"
        );
        let dark = Material {
            ao: ScalarParam::Const(-2.0),
            ..Material::default()
        };
        assert_eq!(dark.eval(&ctxs[0], ns[0]).ao, 0.0);
        assert_eq!(Material::default().eval(&ctxs[0], ns[0]).ao, 1.0);
    }
}
