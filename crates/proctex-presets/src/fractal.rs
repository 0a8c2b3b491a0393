//! Presets of the fractal family: fractal sums of noise (lecture 8.6) and
//! deterministic escape-time fractals (lecture 1).

use crate::{Built, Preset};
use proctex::fractal::escape::EscapeColor;

pub(crate) fn presets() -> Vec<Preset> {
    vec![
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
