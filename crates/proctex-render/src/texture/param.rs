//! Material parameters that are constants or textures (lecture 1: a texture
//! modulates the colour, changes the lighting model's parameters, or
//! modifies the normal).

use super::{
    solid_coord, ColorTex2, ColorTex3, Mapping, ScalarTex2, ScalarTex3, TexCoord2, TexCoord3,
    TexCtx,
};
use glam::{DAffine3, DVec2, DVec3, Vec3};
use proctex::bump::{apply_normal_map, blinn_normal_with, decode_normal_rgb};
use proctex::field::{ValueGrad2, ValueGrad3};
use std::sync::Arc;

/// A colour: constant, a 2D texture through a mapping, or a solid texture at
/// the object-space point.
#[derive(Clone)]
pub enum ColorParam {
    /// The same colour everywhere (linear RGB).
    Const(Vec3),
    /// A 2D texture through an inverse mapping.
    Mapped {
        /// How surface points find texture coordinates.
        mapping: Mapping,
        /// The texture.
        tex: Arc<dyn ColorTex2>,
    },
    /// A solid texture (the object looks carved from a block of it).
    Solid {
        /// Object space to texture space.
        texture_from_object: DAffine3,
        /// The texture.
        tex: Arc<dyn ColorTex3>,
    },
}

impl std::fmt::Debug for ColorParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ColorParam::Const(c) => write!(f, "Const({c})"),
            ColorParam::Mapped { mapping, .. } => write!(f, "Mapped({})", mapping.name()),
            ColorParam::Solid { .. } => write!(f, "Solid"),
        }
    }
}

impl ColorParam {
    /// The colour at a shading point.
    #[must_use]
    pub fn eval(&self, ctx: &TexCtx) -> Vec3 {
        match self {
            ColorParam::Const(c) => *c,
            ColorParam::Mapped { mapping, tex } => tex.color(&mapping.map(ctx)),
            ColorParam::Solid {
                texture_from_object,
                tex,
            } => tex.color(&solid_coord(texture_from_object, ctx)),
        }
    }

    /// [`ColorParam::eval`] at every context (`out[i]` for `ctxs[i]`), the
    /// texture evaluated as one batch; the same values.
    pub fn eval_batch(&self, ctxs: &[TexCtx], out: &mut [Vec3]) {
        match self {
            ColorParam::Const(c) => out.fill(*c),
            ColorParam::Mapped { mapping, tex } => {
                let tcs: Vec<TexCoord2> = ctxs.iter().map(|c| mapping.map(c)).collect();
                tex.color_batch(&tcs, out);
            }
            ColorParam::Solid {
                texture_from_object,
                tex,
            } => {
                let tcs: Vec<TexCoord3> = ctxs
                    .iter()
                    .map(|c| solid_coord(texture_from_object, c))
                    .collect();
                tex.color_batch(&tcs, out);
            }
        }
    }
}

/// A scalar (kD, kS, shininess, mirror reflectance): constant or a texture
/// value remapped linearly, `lo + (hi - lo) * value`.
#[derive(Clone)]
pub enum ScalarParam {
    /// The same value everywhere.
    Const(f32),
    /// A 2D texture through a mapping.
    Mapped {
        /// How surface points find texture coordinates.
        mapping: Mapping,
        /// The texture.
        tex: Arc<dyn ScalarTex2>,
        /// Output at texture value 0 and 1.
        range: (f32, f32),
    },
    /// A solid texture.
    Solid {
        /// Object space to texture space.
        texture_from_object: DAffine3,
        /// The texture.
        tex: Arc<dyn ScalarTex3>,
        /// Output at texture value 0 and 1.
        range: (f32, f32),
    },
}

impl std::fmt::Debug for ScalarParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScalarParam::Const(c) => write!(f, "Const({c})"),
            ScalarParam::Mapped { mapping, range, .. } => {
                write!(f, "Mapped({}, {range:?})", mapping.name())
            }
            ScalarParam::Solid { range, .. } => write!(f, "Solid({range:?})"),
        }
    }
}

impl ScalarParam {
    /// The value at a shading point (not clamped; the material clamps).
    #[must_use]
    pub fn eval(&self, ctx: &TexCtx) -> f32 {
        match self {
            ScalarParam::Const(c) => *c,
            ScalarParam::Mapped {
                mapping,
                tex,
                range,
            } => range.0 + (range.1 - range.0) * tex.value(&mapping.map(ctx)),
            ScalarParam::Solid {
                texture_from_object,
                tex,
                range,
            } => range.0 + (range.1 - range.0) * tex.value(&solid_coord(texture_from_object, ctx)),
        }
    }

    /// The value and its derivatives `(d/du, d/dv)` along the surface
    /// parameters (chain rule through the mapping).
    #[must_use]
    pub fn eval_duv(&self, ctx: &TexCtx) -> (f64, DVec2) {
        match self {
            ScalarParam::Const(c) => (*c as f64, DVec2::ZERO),
            ScalarParam::Mapped {
                mapping,
                tex,
                range,
            } => {
                let tc = mapping.map(ctx);
                duv_mapped(*range, &tc, tex.grad(&tc))
            }
            ScalarParam::Solid {
                texture_from_object,
                tex,
                range,
            } => {
                let tc = solid_coord(texture_from_object, ctx);
                duv_solid(*range, texture_from_object, ctx, tex.grad(&tc))
            }
        }
    }

    /// [`ScalarParam::eval`] at every context, the texture evaluated as one
    /// batch; the same values.
    pub fn eval_batch(&self, ctxs: &[TexCtx], out: &mut [f32]) {
        let (tex_out, range) = match self {
            ScalarParam::Const(c) => return out.fill(*c),
            ScalarParam::Mapped {
                mapping,
                tex,
                range,
            } => {
                let tcs: Vec<TexCoord2> = ctxs.iter().map(|c| mapping.map(c)).collect();
                tex.value_batch(&tcs, out);
                (out, range)
            }
            ScalarParam::Solid {
                texture_from_object,
                tex,
                range,
            } => {
                let tcs: Vec<TexCoord3> = ctxs
                    .iter()
                    .map(|c| solid_coord(texture_from_object, c))
                    .collect();
                tex.value_batch(&tcs, out);
                (out, range)
            }
        };
        for v in tex_out.iter_mut() {
            *v = range.0 + (range.1 - range.0) * *v;
        }
    }

    /// [`ScalarParam::eval_duv`] at every context, the texture's gradients
    /// evaluated as one batch; the same values.
    pub fn eval_duv_batch(&self, ctxs: &[TexCtx], out: &mut [(f64, DVec2)]) {
        let n = ctxs.len().min(out.len());
        match self {
            ScalarParam::Const(c) => out.fill((*c as f64, DVec2::ZERO)),
            ScalarParam::Mapped {
                mapping,
                tex,
                range,
            } => {
                let tcs: Vec<TexCoord2> = ctxs[..n].iter().map(|c| mapping.map(c)).collect();
                let mut g = vec![ValueGrad2::default(); n];
                tex.grad_batch(&tcs, &mut g);
                for ((o, tc), g) in out.iter_mut().zip(&tcs).zip(g) {
                    *o = duv_mapped(*range, tc, g);
                }
            }
            ScalarParam::Solid {
                texture_from_object,
                tex,
                range,
            } => {
                let tcs: Vec<TexCoord3> = ctxs[..n]
                    .iter()
                    .map(|c| solid_coord(texture_from_object, c))
                    .collect();
                let mut g = vec![ValueGrad3::default(); n];
                tex.grad_batch(&tcs, &mut g);
                for ((o, ctx), g) in out.iter_mut().zip(ctxs).zip(g) {
                    *o = duv_solid(*range, texture_from_object, ctx, g);
                }
            }
        }
    }
}

/// A mapped height's remapped value and `(d/du, d/dv)` from its gradient
/// in `st`.
fn duv_mapped(range: (f32, f32), tc: &TexCoord2, g: ValueGrad2) -> (f64, DVec2) {
    let k = (range.1 - range.0) as f64;
    let gst = g.grad.as_dvec2();
    (
        range.0 as f64 + k * g.value as f64,
        DVec2::new(gst.dot(tc.dstdu), gst.dot(tc.dstdv)) * k,
    )
}

/// A solid height's remapped value and `(d/du, d/dv)` from its gradient in
/// texture space.
fn duv_solid(
    range: (f32, f32),
    texture_from_object: &DAffine3,
    ctx: &TexCtx,
    g: ValueGrad3,
) -> (f64, DVec2) {
    let k = (range.1 - range.0) as f64;
    let l = texture_from_object.matrix3;
    let gp = g.grad.as_dvec3();
    (
        range.0 as f64 + k * g.value as f64,
        DVec2::new(gp.dot(l * ctx.dpdu), gp.dot(l * ctx.dpdv)) * k,
    )
}

/// A bump map (lecture 7): the height `B = strength * height` (object-space
/// length units) displaces the surface along its normal; Blinn's formula
/// turns its derivatives into a perturbed normal.
#[derive(Clone, Debug)]
pub struct Bump {
    /// The height texture (its `range` gives the height per texture value).
    pub height: ScalarParam,
    /// Multiplies the height.
    pub strength: f64,
}

impl Bump {
    /// The perturbed unit shading normal (object space) for unit shading
    /// normal `ns`. Degenerate tangents (a sphere's poles) leave `ns`.
    #[must_use]
    pub fn apply(&self, ctx: &TexCtx, ns: DVec3) -> DVec3 {
        let (_, d) = self.height.eval_duv(ctx);
        self.apply_duv(ctx, ns, d)
    }

    /// [`Bump::apply`] at every context, `ns[i]` replaced by its bumped
    /// normal; the height's gradients evaluated as one batch.
    pub fn apply_batch(&self, ctxs: &[TexCtx], ns: &mut [DVec3]) {
        let mut d = vec![(0.0, DVec2::ZERO); ctxs.len().min(ns.len())];
        self.height.eval_duv_batch(ctxs, &mut d);
        for ((n, ctx), (_, d)) in ns.iter_mut().zip(ctxs).zip(d) {
            *n = self.apply_duv(ctx, *n, d);
        }
    }

    /// The bumped normal from the height's `(d/du, d/dv)`.
    fn apply_duv(&self, ctx: &TexCtx, ns: DVec3, d: DVec2) -> DVec3 {
        let (bu, bv) = (d.x * self.strength, d.y * self.strength);
        let len = ctx.dpdu.cross(ctx.dpdv).length();
        if !(len > 0.0) || !bu.is_finite() || !bv.is_finite() {
            return ns;
        }
        let n = blinn_normal_with(ns * len, ctx.dpdu, ctx.dpdv, bu, bv);
        let n = n.normalize_or_zero();
        if n == DVec3::ZERO {
            ns
        } else {
            n
        }
    }
}

/// A tangent-space normal map: an RGB texture read as data (`rgb * 2 - 1`),
/// tilted by `strength` (1 = as stored, 0 = flat).
#[derive(Clone)]
pub struct NormalMap {
    /// How surface points find texture coordinates.
    pub mapping: Mapping,
    /// The normal texture (linear RGB in `[0, 1]`).
    pub tex: Arc<dyn ColorTex2>,
    /// Scales the tangential components.
    pub strength: f64,
}

impl std::fmt::Debug for NormalMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "NormalMap({}, {})", self.mapping.name(), self.strength)
    }
}

impl NormalMap {
    /// The perturbed unit shading normal (object space).
    #[must_use]
    pub fn apply(&self, ctx: &TexCtx, ns: DVec3) -> DVec3 {
        let tc = self.mapping.map(ctx);
        self.apply_texel(ctx, &tc, self.tex.color(&tc), ns)
    }

    /// [`NormalMap::apply`] at every context, the map's texels read as one
    /// batch.
    pub fn apply_batch(&self, ctxs: &[TexCtx], ns: &mut [DVec3]) {
        let n = ctxs.len().min(ns.len());
        let tcs: Vec<TexCoord2> = ctxs[..n].iter().map(|c| self.mapping.map(c)).collect();
        let mut rgb = vec![Vec3::ZERO; n];
        self.tex.color_batch(&tcs, &mut rgb);
        for (((n, ctx), tc), c) in ns.iter_mut().zip(ctxs).zip(&tcs).zip(rgb) {
            *n = self.apply_texel(ctx, tc, c, *n);
        }
    }

    /// The mapped normal from the texel `rgb` at `tc`.
    fn apply_texel(&self, ctx: &TexCtx, tc: &TexCoord2, rgb: Vec3, ns: DVec3) -> DVec3 {
        let t = decode_normal_rgb(rgb.as_dvec3());
        let t = DVec3::new(t.x * self.strength, t.y * self.strength, t.z);
        // The map's tangent frame follows the texture's s and -t (image up)
        // directions on the surface: dP/ds and -dP/dt from the mapping.
        let (ds, dt) = surface_from_st(tc, ctx);
        apply_normal_map(ns, ds, -dt, t)
    }
}

/// The surface directions `dP/ds`, `dP/dt` of a mapping, from the inverse of
/// its `(u, v)` Jacobian; falls back to `dP/du`, `-dP/dv`.
fn surface_from_st(tc: &super::TexCoord2, ctx: &TexCtx) -> (DVec3, DVec3) {
    let (a, b) = (tc.dstdu, tc.dstdv);
    let det = a.x * b.y - a.y * b.x;
    if det.abs() < 1e-14 || !det.is_finite() {
        return (ctx.dpdu, -ctx.dpdv);
    }
    // [du/ds du/dt; dv/ds dv/dt] = inverse of [ds/du ds/dv; dt/du dt/dv].
    let inv = 1.0 / det;
    let (duds, dudt) = (b.y * inv, -b.x * inv);
    let (dvds, dvdt) = (-a.y * inv, a.x * inv);
    (
        ctx.dpdu * duds + ctx.dpdv * dvds,
        ctx.dpdu * dudt + ctx.dpdv * dvdt,
    )
}

#[cfg(test)]
mod tests {
    use super::super::PointSampled;
    use super::*;
    use proctex::field::FnField;

    fn plane_ctx(u: f64, v: f64) -> TexCtx {
        // The renderer's plane: P = (u, 0, -v), normal +y.
        TexCtx::point(
            DVec3::new(u, 0.0, -v),
            DVec3::Y,
            DVec2::new(u, v),
            DVec3::X,
            DVec3::NEG_Z,
        )
    }

    #[test]
    fn bump_on_the_plane_matches_blinn_b_equal_u() {
        // Height B = s through the uv mapping (s = u): the normal tilts to -u.
        let bump = Bump {
            height: ScalarParam::Mapped {
                mapping: Mapping::UV,
                tex: Arc::new(PointSampled(FnField(|p: DVec2| p.x as f32))),
                range: (0.0, 1.0),
            },
            strength: 1.0,
        };
        let n = bump.apply(&plane_ctx(0.3, 0.4), DVec3::Y);
        let want = DVec3::new(-1.0, 1.0, 0.0).normalize();
        assert!((n - want).length() < 1e-3, "{n}");
        // B = t = 1 - v rises towards -v (+z): the normal tilts to +v = -z.
        let bump_t = Bump {
            height: ScalarParam::Mapped {
                mapping: Mapping::UV,
                tex: Arc::new(PointSampled(FnField(|p: DVec2| p.y as f32))),
                range: (0.0, 1.0),
            },
            strength: 1.0,
        };
        let n = bump_t.apply(&plane_ctx(0.3, 0.4), DVec3::Y);
        let want = DVec3::new(0.0, 1.0, -1.0).normalize();
        assert!((n - want).length() < 1e-3, "{n}");
    }

    #[test]
    fn solid_bump_uses_the_3d_gradient() {
        // B(x, y, z) = x on the plane: same tilt as B = u.
        let bump = Bump {
            height: ScalarParam::Solid {
                texture_from_object: DAffine3::IDENTITY,
                tex: Arc::new(PointSampled(proctex::field::FnField(|p: DVec3| p.x as f32))),
                range: (0.0, 1.0),
            },
            strength: 0.5,
        };
        let n = bump.apply(&plane_ctx(0.1, 0.2), DVec3::Y);
        let want = DVec3::new(-0.5, 1.0, 0.0).normalize();
        assert!((n - want).length() < 1e-3, "{n}");
    }

    #[test]
    fn normal_map_on_the_plane_reads_image_axes() {
        // A texel tilted towards +s (image right) tilts the normal to +x; one
        // tilted towards image up (+y in tangent space) tilts to -z (+v).
        let s = 0.5f64.sqrt();
        let right = Vec3::new((s * 0.5 + 0.5) as f32, 0.5, (s * 0.5 + 0.5) as f32);
        let nm = NormalMap {
            mapping: Mapping::UV,
            tex: Arc::new(PointSampled(ConstColor(right))),
            strength: 1.0,
        };
        let n = nm.apply(&plane_ctx(0.2, 0.2), DVec3::Y);
        assert!((n - DVec3::new(s, s, 0.0)).length() < 1e-2, "{n}");
        let up = Vec3::new(0.5, (s * 0.5 + 0.5) as f32, (s * 0.5 + 0.5) as f32);
        let nm = NormalMap {
            tex: Arc::new(PointSampled(ConstColor(up))),
            ..nm
        };
        let n = nm.apply(&plane_ctx(0.2, 0.2), DVec3::Y);
        assert!((n - DVec3::new(0.0, s, -s)).length() < 1e-2, "{n}");
    }

    struct ConstColor(Vec3);
    impl proctex::field::ColorField<DVec2> for ConstColor {
        fn color(&self, _: DVec2) -> Vec3 {
            self.0
        }
    }

    #[test]
    fn remapped_scalars() {
        let p = ScalarParam::Mapped {
            mapping: Mapping::UV,
            tex: Arc::new(PointSampled(FnField(|p: DVec2| p.x as f32))),
            range: (0.2, 0.6),
        };
        let c = plane_ctx(0.5, 0.0);
        assert!((p.eval(&c) - 0.4).abs() < 1e-6);
        let (v, d) = p.eval_duv(&c);
        assert!((v - 0.4).abs() < 1e-6 && (d.x - 0.4).abs() < 1e-3 && d.y.abs() < 1e-6);
    }
}
