//! Spectral control (lecture 8.2): Fourier synthesis and the spectrum analyser.

pub mod analysis;
pub mod fourier;
