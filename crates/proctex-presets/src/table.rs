//! Presets of the table family.

use crate::Preset;

pub(crate) fn presets() -> Vec<Preset> {
    Vec::new()
}
