//! Textures on surfaces: what a texture sees of a shading point, inverse
//! mappings to texture space, and adapters from proctex fields.
//!
//! Evaluation runs in typed stages, as in pbrt: a [`TexCtx`] (object-space
//! point, normal, `(u, v)`, tangents, and the pixel footprint `dP/dx`,
//! `dP/dy`) goes through a [`Mapping`] to a [`TexCoord2`] (texture
//! coordinates with their screen and surface derivatives), then into a 2D
//! texture; solid textures take a [`TexCoord3`] (the point in texture space
//! and its footprint) directly, with no mapping (lecture 3).
//!
//! The texture traits here ([`ColorTex2`], [`ColorTex3`], [`ScalarTex2`],
//! [`ScalarTex3`]) take the footprint, so filtered textures (mipmapped tables,
//! fractal sums that drop octaves finer than the footprint, the analytic
//! core checker box-filtered as [`FilteredChecker`]) can use it. Any plain proctex field
//! becomes such a texture through [`PointSampled`], which ignores the
//! footprint (supersampling is then the only anti-aliasing).

mod checker;
pub mod library;
mod mapping;
mod param;
mod solids;
mod table;
mod uvgrid;

pub use checker::FilteredChecker;
pub use mapping::{Mapping, MappingKind};
pub use param::{Bump, ColorParam, NormalMap, ScalarParam};
pub use table::ImageTexture;
pub use uvgrid::UvGrid;

use glam::{DAffine3, DVec2, DVec3, Vec3};
use proctex::color::luminance;
use proctex::field::{ColorField, Field, ValueGrad2, ValueGrad3};

/// What a texture sees of a shading point, all in object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexCtx {
    /// Surface point.
    pub p: DVec3,
    /// Unit geometric normal (outward).
    pub n: DVec3,
    /// Surface parameters.
    pub uv: DVec2,
    /// Tangent `dP/du`.
    pub dpdu: DVec3,
    /// Tangent `dP/dv`.
    pub dpdv: DVec3,
    /// Change of the surface point from one pixel (sample spacing) to the
    /// next in x; zero when unknown.
    pub dpdx: DVec3,
    /// The same in y.
    pub dpdy: DVec3,
    /// `(du/dx, dv/dx)`.
    pub duvdx: DVec2,
    /// `(du/dy, dv/dy)`.
    pub duvdy: DVec2,
}

impl TexCtx {
    /// A context with no footprint (zero screen derivatives), for tests and
    /// for rays without differentials.
    #[must_use]
    pub fn point(p: DVec3, n: DVec3, uv: DVec2, dpdu: DVec3, dpdv: DVec3) -> Self {
        TexCtx {
            p,
            n,
            uv,
            dpdu,
            dpdv,
            dpdx: DVec3::ZERO,
            dpdy: DVec3::ZERO,
            duvdx: DVec2::ZERO,
            duvdy: DVec2::ZERO,
        }
    }
}

/// 2D texture coordinates `st` and their derivatives: with respect to the
/// screen (`dx`, `dy`, the footprint) and to the surface parameters (`du`,
/// `dv`, for bump mapping).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoord2 {
    /// Texture coordinates.
    pub st: DVec2,
    /// `d(s, t)/dx`.
    pub dstdx: DVec2,
    /// `d(s, t)/dy`.
    pub dstdy: DVec2,
    /// `d(s, t)/du`.
    pub dstdu: DVec2,
    /// `d(s, t)/dv`.
    pub dstdv: DVec2,
}

impl TexCoord2 {
    /// The footprint's extent along s and t: the larger of the x and y
    /// screen derivatives per axis (texture units, >= 0).
    #[must_use]
    pub fn width(&self) -> DVec2 {
        self.dstdx.abs().max(self.dstdy.abs())
    }
}

/// A point in a solid texture's space with its footprint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoord3 {
    /// The point.
    pub p: DVec3,
    /// `dp/dx`.
    pub dpdx: DVec3,
    /// `dp/dy`.
    pub dpdy: DVec3,
}

impl TexCoord3 {
    /// The footprint's diameter: the larger screen derivative's length.
    #[must_use]
    pub fn width(&self) -> f64 {
        self.dpdx.length().max(self.dpdy.length())
    }
}

/// A 2D colour texture that may use the footprint.
pub trait ColorTex2: Send + Sync {
    /// Linear RGB at `tc`.
    fn color(&self, tc: &TexCoord2) -> Vec3;
    /// `out[i] = self.color(&tcs[i])` (up to the shorter length): the
    /// renderer evaluates a row's hits at once. Textures over a proctex
    /// field override it with the field's point batch (its SIMD kernels),
    /// which gives the same bits.
    fn color_batch(&self, tcs: &[TexCoord2], out: &mut [Vec3]) {
        for (o, tc) in out.iter_mut().zip(tcs) {
            *o = self.color(tc);
        }
    }
}

/// A solid colour texture that may use the footprint.
pub trait ColorTex3: Send + Sync {
    /// Linear RGB at `tc`.
    fn color(&self, tc: &TexCoord3) -> Vec3;
    /// `out[i] = self.color(&tcs[i])`, as [`ColorTex2::color_batch`].
    fn color_batch(&self, tcs: &[TexCoord3], out: &mut [Vec3]) {
        for (o, tc) in out.iter_mut().zip(tcs) {
            *o = self.color(tc);
        }
    }
}

/// A 2D scalar texture (a height, a reflectance) that may use the footprint.
pub trait ScalarTex2: Send + Sync {
    /// The value at `tc`.
    fn value(&self, tc: &TexCoord2) -> f32;
    /// The value and its gradient with respect to `st` (analytic when the
    /// underlying field has one, else a finite difference).
    fn grad(&self, tc: &TexCoord2) -> ValueGrad2;
    /// `out[i] = self.value(&tcs[i])`, as [`ColorTex2::color_batch`].
    fn value_batch(&self, tcs: &[TexCoord2], out: &mut [f32]) {
        for (o, tc) in out.iter_mut().zip(tcs) {
            *o = self.value(tc);
        }
    }
    /// `out[i] = self.grad(&tcs[i])`, as [`ColorTex2::color_batch`].
    fn grad_batch(&self, tcs: &[TexCoord2], out: &mut [ValueGrad2]) {
        for (o, tc) in out.iter_mut().zip(tcs) {
            *o = self.grad(tc);
        }
    }
}

/// A solid scalar texture.
pub trait ScalarTex3: Send + Sync {
    /// The value at `tc`.
    fn value(&self, tc: &TexCoord3) -> f32;
    /// The value and its gradient with respect to the point.
    fn grad(&self, tc: &TexCoord3) -> ValueGrad3;
    /// `out[i] = self.value(&tcs[i])`, as [`ColorTex2::color_batch`].
    fn value_batch(&self, tcs: &[TexCoord3], out: &mut [f32]) {
        for (o, tc) in out.iter_mut().zip(tcs) {
            *o = self.value(tc);
        }
    }
    /// `out[i] = self.grad(&tcs[i])`, as [`ColorTex2::color_batch`].
    fn grad_batch(&self, tcs: &[TexCoord3], out: &mut [ValueGrad3]) {
        for (o, tc) in out.iter_mut().zip(tcs) {
            *o = self.grad(tc);
        }
    }
}

/// A plain proctex field used as a surface texture, sampled at the centre of
/// the footprint (no filtering).
#[derive(Clone, Debug)]
pub struct PointSampled<F>(pub F);

impl<F: ColorField<DVec2>> ColorTex2 for PointSampled<F> {
    fn color(&self, tc: &TexCoord2) -> Vec3 {
        self.0.color(tc.st)
    }
    fn color_batch(&self, tcs: &[TexCoord2], out: &mut [Vec3]) {
        let st: Vec<DVec2> = tcs.iter().map(|t| t.st).collect();
        let n = st.len().min(out.len());
        self.0.color_points(&st[..n], &mut out[..n]);
    }
}

impl<F: ColorField<DVec3>> ColorTex3 for PointSampled<F> {
    fn color(&self, tc: &TexCoord3) -> Vec3 {
        self.0.color(tc.p)
    }
    fn color_batch(&self, tcs: &[TexCoord3], out: &mut [Vec3]) {
        let p: Vec<DVec3> = tcs.iter().map(|t| t.p).collect();
        let n = p.len().min(out.len());
        self.0.color_points(&p[..n], &mut out[..n]);
    }
}

impl<F: Field<DVec2>> ScalarTex2 for PointSampled<F> {
    fn value(&self, tc: &TexCoord2) -> f32 {
        self.0.sample64(tc.st)
    }
    fn grad(&self, tc: &TexCoord2) -> ValueGrad2 {
        self.0.sample_grad64(tc.st)
    }
    fn value_batch(&self, tcs: &[TexCoord2], out: &mut [f32]) {
        let st: Vec<DVec2> = tcs.iter().map(|t| t.st).collect();
        let n = st.len().min(out.len());
        self.0.sample_points(&st[..n], &mut out[..n]);
    }
    fn grad_batch(&self, tcs: &[TexCoord2], out: &mut [ValueGrad2]) {
        let st: Vec<DVec2> = tcs.iter().map(|t| t.st).collect();
        let n = st.len().min(out.len());
        self.0.sample_points_grad(&st[..n], &mut out[..n]);
    }
}

impl<F: Field<DVec3>> ScalarTex3 for PointSampled<F> {
    fn value(&self, tc: &TexCoord3) -> f32 {
        self.0.sample64(tc.p)
    }
    fn grad(&self, tc: &TexCoord3) -> ValueGrad3 {
        self.0.sample_grad64(tc.p)
    }
    fn value_batch(&self, tcs: &[TexCoord3], out: &mut [f32]) {
        let p: Vec<DVec3> = tcs.iter().map(|t| t.p).collect();
        let n = p.len().min(out.len());
        self.0.sample_points(&p[..n], &mut out[..n]);
    }
    fn grad_batch(&self, tcs: &[TexCoord3], out: &mut [ValueGrad3]) {
        let p: Vec<DVec3> = tcs.iter().map(|t| t.p).collect();
        let n = p.len().min(out.len());
        self.0.sample_points_grad(&p[..n], &mut out[..n]);
    }
}

/// A colour texture read as a scalar: its Rec. 709 luminance.
#[derive(Clone, Debug)]
pub struct Luminance<T>(pub T);

/// The four st shifts of [`Luminance`]'s central difference: +x, -x, +y, -y.
fn lum_shifts() -> [DVec2; 4] {
    let h = proctex::field::FD_STEP;
    [
        DVec2::new(h, 0.0),
        DVec2::new(-h, 0.0),
        DVec2::new(0.0, h),
        DVec2::new(0.0, -h),
    ]
}

/// [`Luminance`]'s gradient from the value and the luminances at the four
/// [`lum_shifts`].
fn lum_grad(v: f32, at: [f64; 4]) -> ValueGrad2 {
    let h = proctex::field::FD_STEP;
    let gx = (at[0] - at[1]) / (2.0 * h);
    let gy = (at[2] - at[3]) / (2.0 * h);
    ValueGrad2::new(v, glam::Vec2::new(gx as f32, gy as f32))
}

impl<T: ColorTex2> ScalarTex2 for Luminance<T> {
    fn value(&self, tc: &TexCoord2) -> f32 {
        luminance(self.0.color(tc))
    }
    fn grad(&self, tc: &TexCoord2) -> ValueGrad2 {
        let at = lum_shifts().map(|d| {
            let mut c = *tc;
            c.st += d;
            luminance(self.0.color(&c)) as f64
        });
        lum_grad(self.value(tc), at)
    }
    fn value_batch(&self, tcs: &[TexCoord2], out: &mut [f32]) {
        let mut c = vec![Vec3::ZERO; tcs.len().min(out.len())];
        self.0.color_batch(tcs, &mut c);
        for (o, c) in out.iter_mut().zip(&c) {
            *o = luminance(*c);
        }
    }
    fn grad_batch(&self, tcs: &[TexCoord2], out: &mut [ValueGrad2]) {
        let n = tcs.len().min(out.len());
        let mut v = vec![0.0; n];
        self.value_batch(&tcs[..n], &mut v);
        let mut at = vec![[0.0f64; 4]; n];
        let mut c = vec![Vec3::ZERO; n];
        for (k, d) in lum_shifts().into_iter().enumerate() {
            let shifted: Vec<TexCoord2> = tcs[..n]
                .iter()
                .map(|tc| {
                    let mut t = *tc;
                    t.st += d;
                    t
                })
                .collect();
            self.0.color_batch(&shifted, &mut c);
            for (a, c) in at.iter_mut().zip(&c) {
                a[k] = luminance(*c) as f64;
            }
        }
        for ((o, &v), at) in out.iter_mut().zip(&v).zip(&at) {
            *o = lum_grad(v, *at);
        }
    }
}

/// The solid-texture coordinates of a shading point: `texture_from_object`
/// applied to the point and its footprint.
#[must_use]
pub fn solid_coord(texture_from_object: &DAffine3, ctx: &TexCtx) -> TexCoord3 {
    TexCoord3 {
        p: texture_from_object.transform_point3(ctx.p),
        dpdx: texture_from_object.transform_vector3(ctx.dpdx),
        dpdy: texture_from_object.transform_vector3(ctx.dpdy),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proctex::field::FnField;

    #[test]
    fn point_sampling_reads_the_field_at_st() {
        let f = PointSampled(FnField(|p: DVec2| (p.x * 2.0 + p.y) as f32));
        let tc = TexCoord2 {
            st: DVec2::new(1.0, 3.0),
            ..TexCoord2::default()
        };
        assert_eq!(f.value(&tc), 5.0);
        let g = f.grad(&tc);
        assert!((g.grad.x - 2.0).abs() < 1e-3 && (g.grad.y - 1.0).abs() < 1e-3);
    }
}
