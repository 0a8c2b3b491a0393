//! Presets of the fractal family: fractal sums of noise (lecture 8.6) and
//! deterministic escape-time fractals (lecture 1).

use crate::{grey_affine, Built, Preset};
use proctex::fractal::escape::EscapeColor;
use proctex::fractal::sum::presets as fp;

pub(crate) fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "fbm",
            summary: "fractional Brownian motion: 6 octaves of Perlin noise, lacunarity 2, gain 0.5 (signed sum)",
            scale: 4.0,
            build: |c| Ok(grey_affine(fp::fbm2(c.seed), 0.75, 0.5)),
        },
        Preset {
            name: "turbulence",
            summary: "Perlin's turbulence: sum of |Noise| over 6 octaves, f_i = 2^i, a_i = 2^-i",
            scale: 4.0,
            build: |c| Ok(grey_affine(fp::turbulence2(c.seed), 1.6, 0.0)),
        },
        Preset {
            name: "ridged",
            summary: "Musgrave's ridged multifractal over 6 octaves of Perlin noise",
            scale: 4.0,
            build: |c| Ok(grey_affine(fp::ridged2(c.seed), 1.3, 0.0)),
        },
        Preset {
            name: "fbm-tileable",
            summary: "fBm with period 4 on both axes: the [0, 4]^2 tile repeats exactly (shown 2 x 2)",
            scale: 8.0,
            build: |c| Ok(grey_affine(fp::fbm2_tileable(c.seed, 4), 0.75, 0.5)),
        },
        Preset {
            name: "mandelbrot",
            summary: "the Mandelbrot set, smooth (continuous) escape-time colouring",
            scale: 1.0,
            build: |_| {
                Ok(Built {
                    color: Box::new(EscapeColor::mandelbrot_classic()),
                    scalar: None,
                })
            },
        },
        Preset {
            name: "julia",
            summary: "a Julia set (c = -0.8 + 0.156i), smooth escape-time colouring",
            scale: 1.0,
            build: |_| {
                Ok(Built {
                    color: Box::new(EscapeColor::julia_classic()),
                    scalar: None,
                })
            },
        },
    ]
}
