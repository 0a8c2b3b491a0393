//! Presets of the spectral family: sparse convolution noise (Lewis), Gabor
//! noise and Fourier-synthesised tables, each a scalar field shown in grey
//! (displayed level `0.5 + 0.5 * value`; all of them have standard deviation
//! 1/3, so about 99.7 % of values fall inside the displayed range).

use crate::{grey, BuildCtx, Built, Preset};
use proctex::noise::gabor::{GaborNoise2, GaborOrientation, GaborParams};
use proctex::noise::sparse::{SparseNoise2, SparseParams};
use proctex::spectral::fourier::{FourierParams, FourierTexture2, SpectrumShape};
use proctex::Period;

/// Period (in filter radii) of `sparse-convolution-tileable`; equal to its
/// scale, so the default image is exactly one tile.
const TILE: u32 = 8;

fn sparse(ctx: &BuildCtx) -> Result<Built, String> {
    let n = SparseNoise2::new(SparseParams {
        seed: ctx.seed,
        ..SparseParams::default()
    })
    .map_err(|e| e.to_string())?;
    Ok(grey(n))
}

fn sparse_tileable(ctx: &BuildCtx) -> Result<Built, String> {
    let n = SparseNoise2::new(SparseParams {
        seed: ctx.seed,
        period: Period::splat(TILE),
        ..SparseParams::default()
    })
    .map_err(|e| e.to_string())?;
    Ok(grey(n))
}

fn gabor_with(ctx: &BuildCtx, orientation: GaborOrientation) -> Result<Built, String> {
    let p = GaborParams {
        frequency: 4.0,
        bandwidth: 1.5,
        orientation,
        density: 16.0,
        seed: ctx.seed,
        ..GaborParams::default()
    };
    Ok(grey(GaborNoise2::new(p).map_err(|e| e.to_string())?))
}

fn gabor(ctx: &BuildCtx) -> Result<Built, String> {
    gabor_with(ctx, GaborOrientation::Isotropic)
}

fn gabor_anisotropic(ctx: &BuildCtx) -> Result<Built, String> {
    gabor_with(ctx, GaborOrientation::Fixed(std::f32::consts::FRAC_PI_4))
}

fn fourier(ctx: &BuildCtx, shape: SpectrumShape) -> Result<Built, String> {
    let p = FourierParams {
        size: 512,
        period: 1.0,
        shape,
        seed: ctx.seed,
        ..FourierParams::default()
    };
    Ok(grey(FourierTexture2::new(p).map_err(|e| e.to_string())?))
}

fn spectral(ctx: &BuildCtx) -> Result<Built, String> {
    fourier(ctx, SpectrumShape::PowerLaw { beta: 3.0 })
}

fn spectral_band(ctx: &BuildCtx) -> Result<Built, String> {
    fourier(
        ctx,
        SpectrumShape::Annulus {
            f_lo: 12.0,
            f_hi: 24.0,
        },
    )
}

pub(crate) fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "sparse-convolution",
            summary: "Lewis sparse convolution noise: 10 impulses per filter area, C2 radial bump",
            scale: 8.0,
            build: sparse,
        },
        Preset {
            name: "sparse-convolution-tileable",
            summary: "sparse convolution noise with an 8 x 8 cell period (the image is one tile)",
            scale: TILE as f64,
            build: sparse_tileable,
        },
        Preset {
            name: "gabor",
            summary: "isotropic Gabor noise: a ring of power at 4 cycles per unit",
            scale: 4.0,
            build: gabor,
        },
        Preset {
            name: "gabor-anisotropic",
            summary: "anisotropic Gabor noise: 4 cycles per unit along 45 degrees",
            scale: 4.0,
            build: gabor_anisotropic,
        },
        Preset {
            name: "spectral",
            summary: "Fourier synthesis, 1/f^3 power spectrum (Brownian profiles), tileable table",
            scale: 1.0,
            build: spectral,
        },
        Preset {
            name: "spectral-band",
            summary: "Fourier synthesis, band-pass annulus 12..24 cycles per unit, tileable table",
            scale: 1.0,
            build: spectral_band,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use proctex::Seed;

    #[test]
    fn every_spectral_preset_builds_with_a_scalar_field() {
        for p in presets() {
            let b = (p.build)(&BuildCtx { seed: Seed(3) }).unwrap();
            let s = b.scalar.expect("scalar field");
            let v = s.sample(glam::Vec2::new(0.3, 0.6));
            assert!(v.is_finite() && v.abs() < 3.0, "{}: {v}", p.name);
        }
    }

    #[test]
    fn the_tileable_preset_tiles_over_its_scale() {
        let p = presets()
            .into_iter()
            .find(|p| p.name == "sparse-convolution-tileable")
            .unwrap();
        let s = (p.build)(&BuildCtx::default()).unwrap().scalar.unwrap();
        for i in 0..64 {
            let q = glam::DVec2::new(i as f64 * 0.125, 0.25 * (i % 8) as f64);
            assert_eq!(
                s.sample64(q),
                s.sample64(q + glam::DVec2::new(p.scale, 0.0))
            );
        }
    }
}
