//! `proctex render`: ray-trace a scene (a TOML file or a built-in scene) to
//! a PNG.

use super::with_threads;
use crate::error::CliError;
use crate::output::{check_png_path, parse_size, png_srgb8, AtomicFile, SizeLimit};
use proctex_render::{render, RenderError, RenderOptions};
use std::path::PathBuf;

/// Arguments of `proctex render`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A scene file (.toml) or a built-in scene: basic, lecture, mappings, aliasing.
    pub scene: String,
    /// Output image (.png, 8-bit sRGB).
    #[arg(short = 'o', long = "out", alias = "output")]
    pub output: PathBuf,
    /// Image size as WxH (or N for NxN); default: the scene's own.
    #[arg(long)]
    pub size: Option<String>,
    /// Samples per pixel (stratified), 1..=4096; default: the scene's own.
    #[arg(long)]
    pub spp: Option<u32>,
    /// Seed for the built-in scenes' textures and the sample jitter.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (0 = all cores). The output does not depend on it.
    #[arg(long, default_value_t = 0, value_parser = super::parse_threads)]
    pub threads: usize,
    /// Override a key of the scene file: KEY=VALUE, repeatable, applied in
    /// order (a later one wins). VALUE is TOML, or a bare word taken as a
    /// string, as for `proctex bake --set`.
    ///
    /// texture.NAME.NODE.KEY=VALUE sets parameter KEY of node NODE of the
    /// scene's texture description NAME: an embedded [texture.NAME] table,
    /// or a description file as the scene refers to it, in TOML quotes
    /// (--set 'texture."marble.toml".turb.octaves=3'; the file is not
    /// changed). NODE.KEY=VALUE is checked exactly as `proctex bake FILE
    /// --set NODE.KEY=VALUE` checks it; the full path
    /// texture.NAME.nodes.NODE.KEY works too. Presets used by name are not
    /// descriptions of the scene: write one out with `proctex show NAME`
    /// and refer to the file.
    ///
    /// Any other KEY is a dotted key of the scene file, set as if written
    /// there, then checked like the file: camera.fov=30,
    /// render.background=[0,0,0], fog.sigma=2; [[object]] and [[light]]
    /// entries by 0-based index or `name`: object.ball.material.ks=0.8,
    /// light.0.intensity=60. --size and --spp win over render.size and
    /// render.spp. Built-in scenes take no --set.
    ///
    /// A bad override exits with code 2, naming the key, the allowed
    /// values or range, and its place (shown as a `# --set` line after the
    /// file's end); no image is written.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Do not draw a progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

fn scene_error(e: RenderError) -> CliError {
    if let RenderError::Invalid { what, message } = &e {
        if what == "--set" {
            return CliError::Invalid {
                option: "--set",
                message: message.clone(),
            };
        }
    }
    // Printed once, by `main` (`CliError::report`).
    CliError::Render(Box::new(e))
}

/// Renders one scene.
pub fn run(args: Args) -> Result<(), CliError> {
    let size = args
        .size
        .as_deref()
        .map(|s| parse_size(s, &SizeLimit::IN_MEMORY))
        .transpose()?;
    check_png_path(&args.output)?;
    let scene = proctex_render::load_scene_with(&args.scene, proctex::Seed(args.seed), &args.set)
        .map_err(scene_error)?;
    let (w, h) = size.unwrap_or(scene.size);
    let opts = RenderOptions {
        width: w,
        height: h,
        spp: args.spp.unwrap_or(scene.spp),
        seed: args.seed,
    };
    // Validate the options and the output path before the expensive work.
    let max_spp = proctex_render::limits::MAX_SPP;
    if opts.spp == 0 || opts.spp > max_spp {
        return Err(CliError::Invalid {
            option: "--spp",
            message: format!("{} is not in 1..={max_spp}", opts.spp),
        });
    }
    let file = AtomicFile::create(&args.output)?;
    let bar = if args.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(h as u64)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} rendering [{bar:40}] {pos}/{len} rows, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let inc = |n: u64| bar.inc(n);
    let img =
        with_threads(args.threads, || render(&scene, &opts, Some(&inc)))?.map_err(scene_error)?;
    bar.finish_and_clear();
    let png = png_srgb8(&args.output, w, h, &img.pixels)?;
    file.commit_bytes(&png)
}
