//! `proctex bake`: render a preset into an image.

use super::{render_preset, with_threads};
use crate::error::CliError;
use crate::output::{check_png_path, encode_png_rgb8, parse_size, to_srgb8, AtomicFile};
use std::path::PathBuf;

/// Arguments of `proctex bake`.
///
/// A 2D preset samples the plane; a 3D preset (names ending in `-3d`, and the
/// solid textures wood and marble) samples the slice z = 0.37 through its
/// block (off the lattice planes, so gradient noise shows no zero-plane).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Preset name (see `proctex list`).
    pub name: String,
    /// Output image (.png, 8-bit sRGB).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Image size as WxH (or N for NxN); each side 1..=16384, at most 2^27 pixels.
    #[arg(long, default_value = "512x512")]
    pub size: String,
    /// Seed: the same seed gives bit-identical output.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (0 = all cores). The output does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Domain extent shown by the image height (default: the preset's own).
    #[arg(long)]
    pub scale: Option<f64>,
}

/// Bakes one preset.
pub fn run(args: Args) -> Result<(), CliError> {
    let (w, h) = parse_size(&args.size)?;
    check_png_path(&args.output)?;
    let preset = proctex_presets::find(&args.name)?;
    // Create (and so validate) the output path before the expensive work.
    let file = AtomicFile::new(&args.output)?;
    let pixels = with_threads(args.threads, || {
        render_preset(&preset, args.seed, w, h, args.scale)
    })??;
    let png = encode_png_rgb8(&args.output, w, h, &to_srgb8(&pixels))?;
    file.commit(&png)
}
