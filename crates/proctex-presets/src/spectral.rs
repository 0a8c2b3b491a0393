//! Presets of the spectral family.

use crate::Preset;

pub(crate) fn presets() -> Vec<Preset> {
    Vec::new()
}
