//! The scene's parts from their tables: lights, objects (shape, transform,
//! material) and fog.

use super::ctx::{Ctx, Res};
use super::schema::{RawFog, RawLight, RawMaterial, RawObject, RawShape, RawTransform};
use super::values::as_scale3;
use crate::error::RenderError;
use crate::geom::{Aabb, Transform};
use crate::light::Light;
use crate::limits::MAX_FOG_STEPS;
use crate::material::Material;
use crate::scene::{Fog, Object};
use crate::shape::{Cuboid, Cylinder, Mesh, Plane, Shape, Sphere};
use glam::{DAffine3, DVec3, Vec3};
use std::ops::Range;
use std::sync::Arc;
use toml::Spanned;

pub(super) const SHAPES: [&str; 5] = ["sphere", "plane", "box", "cylinder", "mesh"];

impl Ctx<'_> {
    pub(super) fn light(&self, l: &Spanned<RawLight>) -> Res<Light> {
        let r = l.get_ref();
        let intensity = self.color(&r.intensity)?;
        match r.kind.get_ref().as_str() {
            // The other kind's key is an error, not silently ignored.
            "point" if r.direction.is_some() => Err(self.err(
                r.direction.as_ref().map_or(l.span(), Spanned::span),
                "a point light takes `position`, not `direction`",
                None,
            )),
            "directional" if r.position.is_some() => Err(self.err(
                r.position.as_ref().map_or(l.span(), Spanned::span),
                "a directional light takes `direction`, not `position`",
                None,
            )),
            "point" => {
                let p = r
                    .position
                    .as_ref()
                    .ok_or_else(|| self.err(l.span(), "a point light needs `position`", None))?;
                Light::try_point(DVec3::from_array(*p.get_ref()), intensity)
                    .map_err(|e| self.at(p.span(), e))
            }
            "directional" => {
                let d = r.direction.as_ref().ok_or_else(|| {
                    self.err(l.span(), "a directional light needs `direction`", None)
                })?;
                Light::try_directional(DVec3::from_array(*d.get_ref()), intensity)
                    .map_err(|e| self.at(d.span(), e))
            }
            other => Err(self.name_err(
                r.kind.span(),
                "light type",
                other,
                &["point", "directional"],
            )),
        }
    }

    pub(super) fn object(&self, index: usize, o: &Spanned<RawObject>) -> Res<Object> {
        let r = o.get_ref();
        let name = r
            .name
            .clone()
            .unwrap_or_else(|| format!("object {}", index + 1));
        let shape = self.shape(&r.shape)?;
        let transform = match &r.transform {
            Some(t) => self.transform(t)?,
            None => Transform::IDENTITY,
        };
        let material = match &r.material {
            Some(m) => self.material(m)?,
            None => Material::default(),
        };
        Ok(Object::new(name, shape, transform, material))
    }

    pub(super) fn shape(&self, s: &Spanned<RawShape>) -> Res<Shape> {
        let r = s.get_ref();
        let kind = r.kind.get_ref().as_str();
        // Which optional keys each type takes.
        let allowed: &[&str] = match kind {
            "sphere" => &["radius"],
            "plane" => &[],
            "box" => &["min", "max"],
            "cylinder" => &["radius", "height", "caps"],
            "mesh" => &["file"],
            other => return Err(self.name_err(r.kind.span(), "shape type", other, &SHAPES)),
        };
        let present: [(&str, Option<Range<usize>>); 6] = [
            ("radius", r.radius.as_ref().map(Spanned::span)),
            ("min", r.min.as_ref().map(Spanned::span)),
            ("max", r.max.as_ref().map(Spanned::span)),
            ("height", r.height.as_ref().map(Spanned::span)),
            ("caps", r.caps.as_ref().map(Spanned::span)),
            ("file", r.file.as_ref().map(Spanned::span)),
        ];
        for (k, sp) in present {
            if let Some(sp) = sp {
                if !allowed.contains(&k) {
                    return Err(self.err(
                        sp,
                        format!("`{k}` does not apply to a {kind}"),
                        Some(format!(
                            "a {kind} takes: {}",
                            if allowed.is_empty() {
                                "no parameters".to_owned()
                            } else {
                                allowed.join(", ")
                            }
                        )),
                    ));
                }
            }
        }
        let need = |k: &str| self.err(s.span(), format!("a {kind} needs `{k}`"), None);
        Ok(match kind {
            "sphere" => {
                let rad = r.radius.as_ref().ok_or_else(|| need("radius"))?;
                Shape::Sphere(Sphere::try_new(*rad.get_ref()).map_err(|e| self.at(rad.span(), e))?)
            }
            "plane" => Shape::Plane(Plane),
            "box" => {
                let (lo, hi) = (
                    r.min.as_ref().ok_or_else(|| need("min"))?,
                    r.max.as_ref().ok_or_else(|| need("max"))?,
                );
                Shape::Cuboid(
                    Cuboid::try_new(
                        DVec3::from_array(*lo.get_ref()),
                        DVec3::from_array(*hi.get_ref()),
                    )
                    .map_err(|e| self.at(lo.span().start..hi.span().end, e))?,
                )
            }
            "cylinder" => {
                let rad = r.radius.as_ref().ok_or_else(|| need("radius"))?;
                let [y0, y1] = r.height.as_ref().map_or([0.0, 1.0], |h| *h.get_ref());
                Shape::Cylinder(
                    Cylinder::try_new(
                        *rad.get_ref(),
                        y0,
                        y1,
                        r.caps.as_ref().is_none_or(|c| *c.get_ref()),
                    )
                    .map_err(|e| self.at(s.span(), e))?,
                )
            }
            _ => {
                let f = r.file.as_ref().ok_or_else(|| need("file"))?;
                let path = self.base.join(f.get_ref());
                let mesh = Mesh::load_obj(&path).map_err(|source| {
                    let e = RenderError::Mesh { path, source };
                    self.err_caused(f.span(), format!("`shape.file`: {e}"), None, Some(e.into()))
                })?;
                Shape::Mesh(Arc::new(mesh))
            }
        })
    }

    pub(super) fn transform(&self, t: &Spanned<RawTransform>) -> Res<Transform> {
        let r = t.get_ref();
        let scale = match &r.scale {
            None => DVec3::ONE,
            Some(v) => as_scale3(v.get_ref()).ok_or_else(|| {
                self.err(
                    v.span(),
                    "`transform.scale` must be a number or [x, y, z]",
                    None,
                )
            })?,
        };
        let vec = |k: &str, v: &Option<Spanned<[f64; 3]>>| -> Res<DVec3> {
            match v {
                None => Ok(DVec3::ZERO),
                Some(v) => {
                    let x = DVec3::from_array(*v.get_ref());
                    if x.is_finite() {
                        Ok(x)
                    } else {
                        Err(self.err(
                            v.span(),
                            format!("`transform.{k}` = {x} has a NaN or infinite entry"),
                            None,
                        ))
                    }
                }
            }
        };
        let rotate = vec("rotate", &r.rotate)?;
        let translate = vec("translate", &r.translate)?;
        let scale_span = r.scale.as_ref().map_or_else(|| t.span(), Spanned::span);
        if !scale.is_finite() {
            return Err(self.err(
                scale_span,
                format!("`transform.scale` = {scale} has a NaN or infinite entry"),
                None,
            ));
        }
        Transform::try_from_srt(scale, rotate, translate).map_err(|e| self.at(scale_span, e))
    }

    pub(super) fn material(&self, m: &Spanned<RawMaterial>) -> Res<Material> {
        let r = m.get_ref();
        let mut out = Material::default();
        if let Some(c) = &r.color {
            out.color = self.color_param(c, "material.color")?;
        }
        if let Some(v) = &r.kd {
            out.kd = self.scalar_param(v, "material.kd", (0.0, 1.0))?;
        }
        if let Some(v) = &r.ks {
            out.ks = self.scalar_param(v, "material.ks", (0.0, 1.0))?;
        }
        if let Some(v) = &r.shininess {
            out.shininess = self.scalar_param(v, "material.shininess", (1.0, 200.0))?;
        }
        if let Some(v) = &r.mirror {
            out.mirror = self.scalar_param(v, "material.mirror", (0.0, 1.0))?;
        }
        if let Some(v) = &r.roughness {
            // Roughness decides kd, ks and the exponent; a second source
            // for them would be silently ignored, so it is refused.
            let given = [("kd", &r.kd), ("ks", &r.ks), ("shininess", &r.shininess)];
            if let Some((k, Some(other))) = given.iter().find(|(_, x)| x.is_some()) {
                return Err(self.err(
                    other.span(),
                    format!(
                        "`{k}` cannot be given with `roughness`, which sets kd, ks and shininess"
                    ),
                    Some("drop one of them".into()),
                ));
            }
            out.roughness = Some(self.scalar_param(v, "material.roughness", (0.0, 1.0))?);
        }
        if let Some(v) = &r.ao {
            out.ao = self.scalar_param(v, "material.ao", (0.0, 1.0))?;
        }
        for (k, v, dst) in [
            ("ambient", &r.ambient, &mut out.ambient),
            ("emission", &r.emission, &mut out.emission),
        ] {
            if let Some(v) = v {
                let x = *v.get_ref();
                if !(x.is_finite() && x >= 0.0) {
                    return Err(self.err(v.span(), format!("`{k}` must be finite and >= 0"), None));
                }
                *dst = x;
            }
        }
        if let Some(b) = &r.bump {
            out.bump = Some(self.bump(b)?);
        }
        if let Some(n) = &r.normal_map {
            out.normal_map = Some(self.normal_map(n)?);
        }
        Ok(out)
    }

    pub(super) fn fog(&self, f: &Spanned<RawFog>) -> Res<Fog> {
        let r = f.get_ref();
        let (lo, hi) = (DVec3::from_array(r.min), DVec3::from_array(r.max));
        if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
            return Err(self.err(
                f.span(),
                "fog needs finite `min` < `max` on every axis",
                None,
            ));
        }
        let name = r.density.get_ref();
        let tex = self.solid(r.density.span(), name, &toml::Table::new(), "fog.density")?;
        let scale = r.scale.unwrap_or(1.0);
        if !(scale.is_finite() && scale > 0.0) {
            return Err(self.err(f.span(), "fog `scale` must be finite and > 0", None));
        }
        let sigma = r.sigma.as_ref().map_or(Ok(1.0), |s| {
            let x = *s.get_ref();
            if x.is_finite() && x >= 0.0 {
                Ok(x)
            } else {
                Err(self.err(s.span(), "`sigma` must be finite and >= 0", None))
            }
        })?;
        let steps = r.steps.as_ref().map_or(Ok(48), |s| {
            let x = *s.get_ref();
            if (1..=MAX_FOG_STEPS).contains(&x) {
                Ok(x)
            } else {
                Err(self.err(
                    s.span(),
                    format!("`steps` must be in 1..={MAX_FOG_STEPS}"),
                    None,
                ))
            }
        })?;
        let color = r
            .color
            .as_ref()
            .map_or(Ok(Vec3::splat(0.8)), |c| self.color(c))?;
        Ok(Fog {
            region: Aabb { min: lo, max: hi },
            density: Arc::new(ScalarAsField(tex.scalar)),
            texture_from_world: DAffine3::from_scale(DVec3::splat(scale)),
            sigma,
            color,
            steps,
        })
    }
}

/// A solid scalar texture read as a plain field (no footprint), for fog.
pub(super) struct ScalarAsField(Arc<dyn crate::texture::ScalarTex3>);

impl proctex::field::Field<DVec3> for ScalarAsField {
    fn sample(&self, p: glam::Vec3) -> f32 {
        self.sample64(p.as_dvec3())
    }
    fn sample64(&self, p: DVec3) -> f32 {
        self.0.value(&crate::texture::TexCoord3 {
            p,
            ..Default::default()
        })
    }
}
