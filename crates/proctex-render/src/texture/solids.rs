//! Solid (3D) textures built in code: 3D clouds (lecture 8.7) and the
//! core's 3D fractal sums filtered by the footprint
//! ([`Fractal::sample_filtered`] / [`Fractal::sample_grad_filtered`] drop
//! the octaves finer than it), so distant solid surfaces and fog do not
//! alias (the adapter here only hands them the footprint's width). Wood,
//! marble and every other preset come from `proctex-presets`
//! ([`super::library::lookup_3d`]); the presets' `clouds` description is a
//! 2D node, so the 3D clouds stay here.

use super::library::Tex3;
use super::{ColorTex3, PointSampled, ScalarTex3, TexCoord3};
use glam::{DVec3, Vec3};
use proctex::color::luminance;
use proctex::field::{ColorField, ValueGrad3};
use proctex::fractal::{presets, Fractal};
use proctex::noise::perlin::Perlin3;
use proctex::solid::clouds::{sky_ramp, CloudParams, Clouds};
use proctex::Seed;
use std::sync::Arc;

/// Every solid texture name.
pub(crate) const NAMES: &[&str] = &["clouds", "turbulence", "fbm"];

/// A 3D fractal sum that keeps only the octaves the footprint resolves,
/// remapped `value * scale + offset` (scalar) and shown as grey (colour).
struct FilteredFractal {
    f: Fractal<Perlin3>,
    scale: f32,
    offset: f32,
}

impl ScalarTex3 for FilteredFractal {
    fn value(&self, tc: &TexCoord3) -> f32 {
        self.f.sample_filtered(tc.p, tc.width()) * self.scale + self.offset
    }
    fn grad(&self, tc: &TexCoord3) -> ValueGrad3 {
        let g = self.f.sample_grad_filtered(tc.p, tc.width());
        ValueGrad3::new(g.value * self.scale + self.offset, g.grad * self.scale)
    }
}

impl ColorTex3 for FilteredFractal {
    fn color(&self, tc: &TexCoord3) -> Vec3 {
        Vec3::splat(self.value(tc))
    }
}

/// A colour solid texture read as a scalar: its Rec. 709 luminance, with a
/// central-difference gradient.
pub(crate) struct LuminanceSolid<T: ?Sized>(pub Arc<T>);

impl<T: ColorTex3 + ?Sized> ScalarTex3 for LuminanceSolid<T> {
    fn value(&self, tc: &TexCoord3) -> f32 {
        luminance(self.0.color(tc))
    }
    fn grad(&self, tc: &TexCoord3) -> ValueGrad3 {
        let lum = |p| {
            let mut c = *tc;
            c.p = p;
            luminance(self.0.color(&c)) as f64
        };
        let h = proctex::field::FD_STEP;
        let d = |e: glam::DVec3| ((lum(tc.p + e * h) - lum(tc.p - e * h)) / (2.0 * h)) as f32;
        ValueGrad3::new(
            self.value(tc),
            Vec3::new(d(glam::DVec3::X), d(glam::DVec3::Y), d(glam::DVec3::Z)),
        )
    }
    fn value_batch(&self, tcs: &[TexCoord3], out: &mut [f32]) {
        let mut c = vec![Vec3::ZERO; tcs.len().min(out.len())];
        self.0.color_batch(tcs, &mut c);
        for (o, c) in out.iter_mut().zip(&c) {
            *o = luminance(*c);
        }
    }
    /// [`ScalarTex3::grad`] with each of the six shifted point sets as one
    /// colour batch (the same points and formula, so the same bits).
    fn grad_batch(&self, tcs: &[TexCoord3], out: &mut [ValueGrad3]) {
        let n = tcs.len().min(out.len());
        let h = proctex::field::FD_STEP;
        let mut v = vec![0.0; n];
        self.value_batch(&tcs[..n], &mut v);
        let mut c = vec![Vec3::ZERO; n];
        let mut lum = |shift: &dyn Fn(glam::DVec3) -> glam::DVec3| -> Vec<f64> {
            let shifted: Vec<TexCoord3> = tcs[..n]
                .iter()
                .map(|tc| TexCoord3 {
                    p: shift(tc.p),
                    ..*tc
                })
                .collect();
            self.0.color_batch(&shifted, &mut c);
            c.iter().map(|c| luminance(*c) as f64).collect()
        };
        let mut axes: Vec<Vec<f32>> = Vec::with_capacity(3);
        for e in [glam::DVec3::X, glam::DVec3::Y, glam::DVec3::Z] {
            let plus = lum(&|p| p + e * h);
            let minus = lum(&|p| p - e * h);
            axes.push(
                plus.iter()
                    .zip(&minus)
                    .map(|(a, b)| ((a - b) / (2.0 * h)) as f32)
                    .collect(),
            );
        }
        for (k, o) in out[..n].iter_mut().enumerate() {
            *o = ValueGrad3::new(v[k], Vec3::new(axes[0][k], axes[1][k], axes[2][k]));
        }
    }
}

/// A colour-only solid field as a texture; its scalar is the luminance.
fn colour<C: ColorField<DVec3> + 'static>(c: C) -> Tex3 {
    let color = Arc::new(PointSampled(c));
    Tex3 {
        color: color.clone(),
        scalar: Arc::new(LuminanceSolid(color)),
    }
}

/// Builds a solid texture by name.
pub(crate) fn build(name: &str, seed: Seed) -> Option<Tex3> {
    Some(match name {
        "clouds" => colour(
            Clouds::new(CloudParams::default(), presets::fbm3(seed, 7), sky_ramp())
                .expect("valid constant parameters"),
        ),
        "turbulence" => {
            let t = Arc::new(FilteredFractal {
                f: presets::turbulence3(seed, 6),
                scale: 1.0,
                offset: 0.0,
            });
            Tex3 {
                color: t.clone(),
                scalar: t,
            }
        }
        "fbm" => {
            let t = Arc::new(FilteredFractal {
                f: presets::fbm3(seed, 6),
                scale: 0.5,
                offset: 0.5,
            });
            Tex3 {
                color: t.clone(),
                scalar: t,
            }
        }
        _ => return None,
    })
}
