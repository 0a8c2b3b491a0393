//! One file per subcommand.

pub mod bake;
pub mod gallery;
pub mod list;
pub mod nodes;
pub mod normalmap;
pub mod render;
pub mod resample;
pub mod serve;
pub mod show;
pub mod spectrum;

use crate::error::CliError;
use glam::Vec3;
use proctex::raster::render_color;
use proctex_presets::{BuildCtx, Preset};

/// Validates `--scale`.
pub fn check_scale(scale: f64) -> Result<f64, CliError> {
    if scale.is_finite() && scale > 0.0 && scale <= 1e9 {
        Ok(scale)
    } else {
        Err(CliError::Invalid {
            option: "--scale",
            message: format!("{scale} is not in (0, 1e9]"),
        })
    }
}

/// Runs `f` on a rayon pool of `threads` threads (0 = all cores).
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T, CliError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Invalid {
            option: "--threads",
            message: e.to_string(),
        })?;
    Ok(pool.install(f))
}

/// Builds and renders a preset into linear RGB.
pub fn render_preset(
    preset: &Preset,
    seed: u64,
    width: u32,
    height: u32,
    scale: Option<f64>,
) -> Result<Vec<Vec3>, CliError> {
    let built = preset.instantiate(&BuildCtx {
        seed: proctex::Seed(seed),
    })?;
    let scale = check_scale(scale.unwrap_or(preset.scale))?;
    Ok(render_color(
        &*built.color,
        width as usize,
        height as usize,
        proctex::raster::Frame::of_image(scale, width, height),
    ))
}
