//! The renderer's limits, in one place: the image loop checks its options
//! against them, the scene parser checks scene files against them, and the
//! CLI names them in its messages.

/// Largest accepted samples per pixel.
pub const MAX_SPP: u32 = 4096;

/// Largest image side (`render.size`) a scene file may ask for.
pub const MAX_SCENE_SIDE: u32 = 16384;

/// Largest number of fog ray-marching steps (`fog.steps`).
pub const MAX_FOG_STEPS: u32 = 1024;
