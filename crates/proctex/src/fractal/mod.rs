//! Fractal textures (lecture 1, 8.6): stochastic fractal sums of noise (fBm,
//! turbulence, ridged multifractal) and deterministic escape-time fractals.

pub mod escape;
pub mod sum;
