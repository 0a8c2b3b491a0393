//! Fourier synthesis (the spectral-synthesis notes): a table of random
//! phases under a chosen power spectrum, inverse-transformed once at
//! compile time ([`proctex::spectral::fourier`]); periodic by construction.

use super::field::sample;
use crate::compile::{Args, Builder};
use crate::error::BuildError;
use crate::spec::{p, NodeSpec, Tiling, ValueType};
use glam::DVec2;
use proctex::spectral::fourier::{FourierParams, FourierTexture2, SpectrumShape, TableFilter};
use proctex::Range;

fn build_fourier(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let pts = a.slot("domain")?;
    let c = |k: &str, d: f64| a.constant(k).unwrap_or(d) as f32;
    let shape = match a.text("shape") {
        "annulus" => SpectrumShape::Annulus {
            f_lo: c("f_lo", 4.0),
            f_hi: c("f_hi", 16.0),
        },
        "gaussian" => SpectrumShape::Gaussian {
            f0: c("f0", 8.0),
            sigma: c("sigma", 2.0),
        },
        _ => SpectrumShape::PowerLaw {
            beta: c("beta", 2.0),
        },
    };
    let period = a.constant("tile").unwrap_or(1.0);
    if b.tiling() {
        // Periodic by construction; the image must hold whole tiles.
        let ext = b.periodic_extent(pts)?;
        for e in [ext.x, ext.y] {
            let t = e / period;
            if (t - t.round()).abs() > 1e-6 * t.round().max(1.0) || t.round() < 1.0 {
                return Err(BuildError::NotTileable(format!(
                    "domain extent {e} / tile {period} = {t} is not a whole number of tiles"
                )));
            }
        }
    }
    let params = FourierParams {
        seed: a.seed(),
        size: usize::try_from(a.int("size")).unwrap_or(256),
        period,
        shape,
        filter: if a.text("filter") == "bspline" {
            TableFilter::BSpline
        } else {
            TableFilter::Bilinear
        },
    };
    // The inverse FFT runs once per node, not once per compiled variant
    // (value, gradient, colour).
    let field = b.cached(|| FourierTexture2::new(params))?;
    sample::<DVec2>(b, a, Box::new(field))
}

/// The Fourier synthesis node type.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "fourier",
        category: "spectral",
        summary: "Fourier synthesis: a size x size table with random phases and a chosen power spectrum (inverse FFT), tileable by construction, standard deviation 1/3",
        output: ValueType::Scalar,
        params: &[
            p::DOMAIN,
            p::SEED,
            // The library's smallest grid; 4096 keeps a table under 200 MB.
            p::int("size", proctex::spectral::fourier::MIN_GRID as i64, 4096, 256, "table side in samples"),
            p::cnum("tile", Range::closed(1e-6, 1e6), 1.0, "the table's period in domain units"),
            p::choice(
                "shape",
                &["power_law", "annulus", "gaussian"],
                "power_law",
                "power spectrum: power_law 1/f^beta, annulus f_lo..f_hi, gaussian bump at f0 of width sigma (cycles per tile)",
            ),
            p::cnum("beta", SpectrumShape::BETA, 2.0, "power_law: spectral exponent beta"),
            p::cnum("f_lo", SpectrumShape::FREQUENCY, 4.0, "annulus: inner radius (cycles per tile)"),
            p::cnum("f_hi", SpectrumShape::FREQUENCY, 16.0, "annulus: outer radius (cycles per tile)"),
            p::cnum("f0", SpectrumShape::FREQUENCY, 8.0, "gaussian: centre frequency (cycles per tile)"),
            p::cnum("sigma", SpectrumShape::SIGMA, 2.0, "gaussian: width (cycles per tile)"),
            p::choice(
                "filter",
                &["bilinear", "bspline"],
                "bilinear",
                "table interpolation",
            ),
        ],
        tiling: Tiling::Variant,
        build: build_fourier,
    },
];
