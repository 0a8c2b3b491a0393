//! Fractal textures (lecture 1, 8.6): stochastic fractal sums of noise (fBm,
//! turbulence, ridged multifractal) and deterministic escape-time fractals.
//!
//! - [`params`]: [`FractalParams`], [`FractalKind`], [`Offsets`] and their
//!   ranges;
//! - [`sum`]: [`Fractal`], the sum over any base noise, per point and
//!   footprint-filtered; `rows.rs` its batch paths;
//! - [`presets`]: ready-made sums of Perlin noise;
//! - [`escape`]: Mandelbrot and Julia sets.

pub mod escape;
pub mod params;
pub mod presets;
mod rows;
pub mod sum;

pub use params::{FractalError, FractalKind, FractalParams, Offsets, MAX_OCTAVES};
pub use sum::Fractal;
