//! The image loop: stratified supersampling, rows in parallel on rayon, a
//! progress callback.
//!
//! Each pixel's `spp` samples are stratified on an `a x b` grid (`a * b =
//! spp`, `a` the largest divisor of `spp` not above its square root) and
//! jittered inside their cells by an integer hash of (seed, pixel, sample),
//! so the image is bit-identical for any thread count. With `spp = 1` the
//! sample is the pixel centre. Ray differentials are spaced
//! `1 / sqrt(spp)` pixels apart (pbrt), so textures filter over the area one
//! sample stands for.

use crate::error::RenderError;
use crate::integrator::radiance;
use crate::scene::Scene;
use glam::{DVec2, Vec3};
use proctex::hash::{hash3, to_unit};
use rayon::prelude::*;

pub use crate::limits::MAX_SPP;

/// What to render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    /// Image width in pixels (>= 1).
    pub width: u32,
    /// Image height in pixels (>= 1).
    pub height: u32,
    /// Samples per pixel, `1..=MAX_SPP`.
    pub spp: u32,
    /// Seed of the sample jitter.
    pub seed: u64,
}

/// A rendered image: linear RGB, row-major, row 0 on top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` linear-RGB pixels.
    pub pixels: Vec<Vec3>,
}

impl Image {
    /// 8-bit sRGB bytes, RGBRGB... (values clamped to `[0, 1]`, NaN to 0).
    #[must_use]
    pub fn to_srgb8(&self) -> Vec<u8> {
        use proctex::color::linear_to_srgb8;
        self.pixels
            .iter()
            .flat_map(|p| {
                [
                    linear_to_srgb8(p.x),
                    linear_to_srgb8(p.y),
                    linear_to_srgb8(p.z),
                ]
            })
            .collect()
    }
}

/// The stratification grid `(a, b)` for `spp` samples.
fn strata(spp: u32) -> (u32, u32) {
    let mut a = (spp as f64).sqrt() as u32;
    while a > 1 && !spp.is_multiple_of(a) {
        a -= 1;
    }
    let a = a.max(1);
    (a, spp / a)
}

/// Renders `scene`; `progress`, if given, is called with `1` after each
/// finished row (from any thread).
///
/// # Errors
/// [`RenderError::Invalid`] for a zero size or `spp` outside `1..=MAX_SPP`.
pub fn render(
    scene: &Scene,
    opts: &RenderOptions,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<Image, RenderError> {
    let RenderOptions {
        width,
        height,
        spp,
        seed,
    } = *opts;
    if width == 0 || height == 0 {
        return Err(RenderError::invalid(
            "size",
            format!("must be at least 1x1, got {width}x{height}"),
        ));
    }
    if spp == 0 || spp > MAX_SPP {
        return Err(RenderError::invalid(
            "spp",
            format!("must be in 1..={MAX_SPP}, got {spp}"),
        ));
    }
    let (a, b) = strata(spp);
    let spacing = 1.0 / (spp as f64).sqrt();
    let seed32 = proctex::Seed(seed).hash32();
    let mut pixels = vec![Vec3::ZERO; width as usize * height as usize];
    pixels
        .par_chunks_mut(width as usize)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, px) in row.iter_mut().enumerate() {
                let mut sum = Vec3::ZERO;
                for s in 0..spp {
                    let (xi, yi) = (x as i32, y as i32);
                    let (jx, jy, jf) = if spp == 1 {
                        (0.5, 0.5, 0.5)
                    } else {
                        let h = |salt: u32| to_unit(hash3(seed32 ^ salt, xi, yi, s as i32)) as f64;
                        (h(0x9E37_79B9), h(0x85EB_CA6B), h(0xC2B2_AE35))
                    };
                    let (i, j) = (s % a, s / a);
                    let sub = DVec2::new((i as f64 + jx) / a as f64, (j as f64 + jy) / b as f64);
                    let film = DVec2::new(x as f64, y as f64) + sub;
                    let rd = scene.camera.ray(film, width, height, spacing);
                    let l = radiance(scene, &rd, 0, jf);
                    sum += if l.is_finite() { l } else { Vec3::ZERO };
                }
                *px = sum / spp as f32;
            }
            if let Some(p) = progress {
                p(1);
            }
        });
    Ok(Image {
        width,
        height,
        pixels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strata_factor_spp() {
        assert_eq!(strata(1), (1, 1));
        assert_eq!(strata(4), (2, 2));
        assert_eq!(strata(8), (2, 4));
        assert_eq!(strata(16), (4, 4));
        assert_eq!(strata(7), (1, 7));
    }
}
