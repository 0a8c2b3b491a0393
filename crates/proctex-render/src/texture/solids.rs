//! Solid (3D) textures by name. Filled from the core library's solid
//! textures as they become available.

use super::library::Tex3;
use proctex::Seed;

/// Every solid texture name.
pub(crate) const NAMES: &[&str] = &[];

/// Builds a solid texture by name.
pub(crate) fn build(name: &str, seed: Seed) -> Option<Tex3> {
    let _ = (name, seed);
    None
}
