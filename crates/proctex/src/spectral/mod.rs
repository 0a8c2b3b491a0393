//! Spectral control (lecture 8.2): Fourier synthesis and the spectrum analyser.
//!
//! - [`fourier`]: spectral synthesis of tileable table textures with a chosen
//!   power spectrum (1/f^beta, annulus, Gaussian bump);
//! - [`analysis`]: windowed 2D power spectra, radial profiles, band fractions,
//!   log-log slopes and anisotropy measures, used by `proctex spectrum` and by
//!   the tests that check every noise's spectrum;
//! - [`error`]: the [`SpectralError`] shared with the sparse convolution and
//!   Gabor noises.

pub mod analysis;
pub mod error;
pub mod fourier;

pub use error::SpectralError;

#[cfg(test)]
mod noise_spectra;
#[cfg(test)]
mod simplex_spectra;
