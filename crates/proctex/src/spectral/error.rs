//! The error type of the spectral-control stage: sparse convolution noise,
//! Gabor noise, Fourier synthesis and the spectrum analyser.

/// A rejected parameter of a spectral-control constructor.
///
/// Every variant names the parameter and the range it must lie in, so the
/// message alone tells a user what to change.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SpectralError {
    /// A parameter is NaN/infinite or lies outside its allowed range.
    #[error("parameter `{param}` = {value} is out of range: allowed {range}")]
    OutOfRange {
        /// The parameter's name (as in the params struct or CLI).
        param: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, human readable (e.g. `(0, 100]`).
        range: &'static str,
    },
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

/// Checks `lo < value <= hi` (`lo_open`) or `lo <= value <= hi` and finiteness.
pub(crate) fn check_range(
    param: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    lo_open: bool,
    range: &'static str,
) -> Result<(), SpectralError> {
    let ok = value.is_finite() && value <= hi && if lo_open { value > lo } else { value >= lo };
    if ok {
        Ok(())
    } else {
        Err(SpectralError::OutOfRange {
            param,
            value,
            range,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_check_names_parameter_and_range() {
        assert!(check_range("density", 1.0, 0.0, 100.0, true, "(0, 100]").is_ok());
        assert!(check_range("density", 100.0, 0.0, 100.0, true, "(0, 100]").is_ok());
        for v in [0.0, -1.0, 100.5, f64::NAN, f64::INFINITY] {
            let e = check_range("density", v, 0.0, 100.0, true, "(0, 100]").unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.contains("`density`") && msg.contains("(0, 100]"),
                "{msg}"
            );
        }
        assert!(check_range("beta", 0.0, 0.0, 5.0, false, "[0, 5]").is_ok());
    }
}
