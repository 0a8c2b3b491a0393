//! The presets' description files, embedded in the binary.

/// `(preset name, TOML source)`.
pub(crate) const SOURCES: &[(&str, &str)] = &[];
