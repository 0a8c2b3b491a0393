//! Presets of the noise family (lecture 8.1-8.4): white, value, Perlin.
//!
//! Noises are shown as grey, `0.5 + 0.5 n` (displayed level), over `[0, 8]^2`
//! at frequency 1, i.e. eight lattice cells across the image (white noise:
//! 64 cells). `-3d` presets show the slice `z = SLICE_Z`.

use crate::{grey, Preset, SLICE_Z};
use proctex::field::Slice;
use proctex::interp::Interp;
use proctex::noise::improved::{ImprovedParams, ImprovedPerlin2, ImprovedPerlin3};
use proctex::noise::perlin::{Perlin2, Perlin3, PerlinParams};
use proctex::noise::value::{ValueNoise2, ValueParams};
use proctex::noise::white::{TableWhiteNoise2, WhiteNoise2, WhiteParams};

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

pub(crate) fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "white-noise",
            summary: "white noise from the integer lattice hash: one uncorrelated value per cell",
            scale: 64.0,
            build: |c| Ok(grey(WhiteNoise2::new(WhiteParams { seed: c.seed, ..Default::default() }).map_err(err)?)),
        },
        Preset {
            name: "white-noise-table",
            summary: "the lecture's table white noise (RandomTab, Indx/Indy, LOWBITS, HASH); repeats every ILEN cells",
            scale: 64.0,
            build: |c| {
                Ok(grey(TableWhiteNoise2::new(WhiteParams { seed: c.seed, ..Default::default() }).map_err(err)?))
            },
        },
        Preset {
            name: "value-noise",
            summary: "lattice value noise, quintic (C2) interpolation of random node values",
            scale: 8.0,
            build: |c| {
                Ok(grey(
                    ValueNoise2::new(ValueParams { seed: c.seed, interp: Interp::Quintic, ..Default::default() })
                        .map_err(err)?,
                ))
            },
        },
        Preset {
            name: "value-noise-bspline",
            summary: "lattice value noise, cubic B-spline over 4x4 nodes (C2, smoothing)",
            scale: 8.0,
            build: |c| {
                Ok(grey(
                    ValueNoise2::new(ValueParams { seed: c.seed, interp: Interp::BSpline, ..Default::default() })
                        .map_err(err)?,
                ))
            },
        },
        Preset {
            name: "perlin",
            summary: "the lecture's Perlin gradient noise (d = 0): zero at every lattice node",
            scale: 8.0,
            build: |c| Ok(grey(Perlin2::new(PerlinParams { seed: c.seed, ..Default::default() }).map_err(err)?)),
        },
        Preset {
            name: "perlin-value",
            summary: "the lecture's Perlin noise with node values d (value_amplitude 0.5): no lattice zeros",
            scale: 8.0,
            build: |c| {
                Ok(grey(
                    Perlin2::new(PerlinParams { seed: c.seed, value_amplitude: 0.5, ..Default::default() })
                        .map_err(err)?,
                ))
            },
        },
        Preset {
            name: "perlin-3d",
            summary: "the lecture's 3D Perlin gradient noise, slice z = 0.37",
            scale: 8.0,
            build: |c| {
                let n = Perlin3::new(PerlinParams { seed: c.seed, ..Default::default() }).map_err(err)?;
                Ok(grey(Slice { field: n, z: SLICE_Z }))
            },
        },
        Preset {
            name: "improved-perlin",
            summary: "Perlin's improved noise (2002): quintic fade, a fixed set of 8 gradients in 2D",
            scale: 8.0,
            build: |c| {
                Ok(grey(ImprovedPerlin2::new(ImprovedParams { seed: c.seed, ..Default::default() }).map_err(err)?))
            },
        },
        Preset {
            name: "improved-perlin-3d",
            summary: "Perlin's improved noise (2002) in 3D: 12 cube-edge gradients, slice z = 0.37",
            scale: 8.0,
            build: |c| {
                let n = ImprovedPerlin3::new(ImprovedParams { seed: c.seed, ..Default::default() }).map_err(err)?;
                Ok(grey(Slice { field: n, z: SLICE_Z }))
            },
        },
    ]
}
