//! Presets of the reaction family.

use crate::Preset;

pub(crate) fn presets() -> Vec<Preset> {
    Vec::new()
}
