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
use crate::geom::RayDiff;
use crate::integrator::radiance_with;
use crate::scene::Scene;
use glam::{DVec2, Vec3};
use proctex::hash::{hash3, to_unit};
use rayon::prelude::*;

pub use crate::limits::MAX_SPP;

mod batch;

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
        proctex::color::linear_rgb_to_srgb8(&self.pixels)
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

/// Camera samples per material batch: a row is shaded in groups of whole
/// pixels holding about this many samples (at least one pixel), so a
/// batch's memory stays bounded at any width and `spp`.
const BATCH_SAMPLES: usize = 1024;

/// Where the camera samples of an image come from: the stratification,
/// the differential spacing and the jitter hash of [`render`].
struct Sampler {
    width: u32,
    height: u32,
    spp: u32,
    strata: (u32, u32),
    spacing: f64,
    seed32: u32,
}

impl Sampler {
    fn new(opts: &RenderOptions) -> Self {
        Sampler {
            width: opts.width,
            height: opts.height,
            spp: opts.spp,
            strata: strata(opts.spp),
            spacing: 1.0 / (opts.spp as f64).sqrt(),
            seed32: proctex::Seed(opts.seed).hash32(),
        }
    }

    /// The camera ray of sample `s` of pixel `(x, y)` and its fog jitter.
    fn ray(&self, scene: &Scene, x: usize, y: usize, s: u32) -> (RayDiff, f64) {
        let (a, b) = self.strata;
        let (xi, yi) = (x as i32, y as i32);
        let (jx, jy, jf) = if self.spp == 1 {
            (0.5, 0.5, 0.5)
        } else {
            let h = |salt: u32| to_unit(hash3(self.seed32 ^ salt, xi, yi, s as i32)) as f64;
            (h(0x9E37_79B9), h(0x85EB_CA6B), h(0xC2B2_AE35))
        };
        let (i, j) = (s % a, s / a);
        let sub = DVec2::new((i as f64 + jx) / a as f64, (j as f64 + jy) / b as f64);
        let film = DVec2::new(x as f64, y as f64) + sub;
        let rd = scene
            .camera
            .ray(film, self.width, self.height, self.spacing);
        (rd, jf)
    }
}

/// Renders `scene`; `progress`, if given, is called with `1` after each
/// finished row (from any thread).
///
/// Each row is traced in groups of pixels; the hits of a group are shaded
/// after one material batch per object ([`batch`]), which gives the image
/// that shading each sample alone gives, bit for bit.
///
/// # Errors
/// [`RenderError::Invalid`] for a zero size or `spp` outside `1..=MAX_SPP`.
pub fn render(
    scene: &Scene,
    opts: &RenderOptions,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<Image, RenderError> {
    render_batched(scene, opts, progress, BATCH_SAMPLES)
}

/// [`render`] with material batches of about `batch_samples` samples.
fn render_batched(
    scene: &Scene,
    opts: &RenderOptions,
    progress: Option<&(dyn Fn(u64) + Sync)>,
    batch_samples: usize,
) -> Result<Image, RenderError> {
    let RenderOptions {
        width, height, spp, ..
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
    let sampler = Sampler::new(opts);
    let spp_n = spp as usize;
    let group = (batch_samples / spp_n).max(1);
    let mut pixels = vec![Vec3::ZERO; width as usize * height as usize];
    pixels
        .par_chunks_mut(width as usize)
        .enumerate()
        .for_each(|(y, row)| {
            let mut samples = Vec::with_capacity(group.min(row.len()) * spp_n);
            for (g, pxs) in row.chunks_mut(group).enumerate() {
                // Camera rays and hits of every sample of the group.
                samples.clear();
                let x0 = g * group;
                for x in x0..x0 + pxs.len() {
                    for s in 0..spp {
                        let (rd, jf) = sampler.ray(scene, x, y, s);
                        let hit = scene.intersect(&rd.ray, 0.0, f64::INFINITY);
                        samples.push((rd, hit, jf));
                    }
                }
                let shaded = batch::materials(scene, &samples);
                // Shading in the per-sample order of `radiance`.
                for (px, (pixel_samples, pixel_shaded)) in pxs
                    .iter_mut()
                    .zip(samples.chunks(spp_n).zip(shaded.chunks(spp_n)))
                {
                    let mut sum = Vec3::ZERO;
                    for ((rd, hit, jf), sh) in pixel_samples.iter().zip(pixel_shaded) {
                        let h = hit.as_ref().zip(sh.as_ref()).map(|(h, (p, m))| (h, p, m));
                        let l = radiance_with(scene, rd, h, *jf);
                        sum += if l.is_finite() { l } else { Vec3::ZERO };
                    }
                    *px = sum / spp as f32;
                }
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

    /// The image the per-sample path gives (`radiance` for each sample,
    /// every material evaluated alone at its hit), from the same camera
    /// samples as [`render`].
    fn per_sample(scene: &Scene, opts: &RenderOptions) -> Vec<Vec3> {
        let sampler = Sampler::new(opts);
        let mut px = Vec::new();
        for y in 0..opts.height as usize {
            for x in 0..opts.width as usize {
                let mut sum = Vec3::ZERO;
                for s in 0..opts.spp {
                    let (rd, jf) = sampler.ray(scene, x, y, s);
                    let l = crate::integrator::radiance(scene, &rd, 0, jf);
                    sum += if l.is_finite() { l } else { Vec3::ZERO };
                }
                px.push(sum / opts.spp as f32);
            }
        }
        px
    }

    fn bits(v: &[Vec3]) -> Vec<[u32; 3]> {
        v.iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
            .collect()
    }

    /// The batched image loop (a group's hits shaded after one material
    /// batch per object) gives the per-sample image bit for bit: on the
    /// docs scene with description textures (solids for colour and bump,
    /// a 2D height map as kD and bump) and on every built-in scene (the
    /// lecture scene has mapped and solid textures, textured kD/kS, bump
    /// and normal maps, image tables, a mirror and fog), at 1 and 3 spp,
    /// with groups that split rows (7 samples, not a divisor of the
    /// width) and the default group size.
    #[test]
    fn batched_rows_equal_per_sample_shading() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples");
        let mut scenes = vec![(
            "carved".to_owned(),
            crate::scene::file::load(&dir.join("carved.toml")).unwrap(),
        )];
        for p in crate::scene::presets::all() {
            scenes.push((p.name.to_owned(), p.build(proctex::Seed(0)).unwrap()));
        }
        assert!(scenes.len() >= 5);
        for (name, scene) in &scenes {
            for (spp, batch) in [(1, 7), (3, 7), (3, BATCH_SAMPLES)] {
                let opts = RenderOptions {
                    width: 41,
                    height: 23,
                    spp,
                    seed: 3,
                };
                let img = render_batched(scene, &opts, None, batch).unwrap();
                let want = per_sample(scene, &opts);
                assert!(
                    bits(&img.pixels) == bits(&want),
                    "{name}, spp {spp}, batch {batch}: the batched image differs"
                );
            }
        }
    }

    #[test]
    fn strata_factor_spp() {
        assert_eq!(strata(1), (1, 1));
        assert_eq!(strata(4), (2, 2));
        assert_eq!(strata(8), (2, 4));
        assert_eq!(strata(16), (4, 4));
        assert_eq!(strata(7), (1, 7));
    }
}
