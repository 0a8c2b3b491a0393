//! Presets of the solid family.

use crate::Preset;

pub(crate) fn presets() -> Vec<Preset> {
    Vec::new()
}
