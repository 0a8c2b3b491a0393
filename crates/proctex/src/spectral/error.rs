//! The error type of the spectral-control stage:
//! Fourier synthesis and the spectrum analyser (sparse convolution and
//! Gabor noise report `NoiseError`).

use crate::param::RangeError;

/// A rejected parameter of a spectral-control constructor.
///
/// Every variant names the parameter and the range it must lie in, so the
/// message alone tells a user what to change.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SpectralError {
    /// A parameter is NaN/infinite or lies outside its allowed range.
    #[error(transparent)]
    Range(#[from] RangeError),
    /// A grid would need more memory than the documented limit.
    #[error(
        "parameter `{param}` = {value} needs {bytes} bytes, over the limit of {limit} bytes \
         (allowed {range})"
    )]
    TooLarge {
        /// The parameter's name.
        param: &'static str,
        /// The rejected value.
        value: u64,
        /// Memory the request would need.
        bytes: u64,
        /// The memory limit.
        limit: u64,
        /// The allowed range of the parameter.
        range: &'static str,
    },
    /// Input data has the wrong shape (e.g. a sample buffer whose length is
    /// not `n * n`).
    #[error("parameter `{param}`: {message}")]
    BadShape {
        /// The parameter's name.
        param: &'static str,
        /// What is wrong.
        message: String,
    },
}
