//! Presets of the pattern family.

use crate::Preset;

pub(crate) fn presets() -> Vec<Preset> {
    Vec::new()
}
