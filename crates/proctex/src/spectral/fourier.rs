//! Fourier (spectral) synthesis. (Being written.)
