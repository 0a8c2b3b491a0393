//! `proctex normalmap`: the tangent-space normal map of a height output.

use super::{check_scale, with_threads};
use crate::error::CliError;
use crate::stream::{AtomicFile, Format};
use crate::texture;
use std::path::PathBuf;

/// Arguments of `proctex normalmap`.
///
/// The normal is `normalize(-strength * dh/dx, ±strength * dh/dy, 1)` with
/// x right, y down the image, in domain units; stored as `0.5 * n + 0.5`,
/// linearly (not sRGB). Gradients are analytic where every node under the
/// height supports it, else central differences.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A description file (FILE.toml) or a preset with a scalar output.
    pub name: String,
    /// Output file (.png, .exr or .npy).
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// The height output of the description (default: `height`, else the
    /// first scalar output). The file is -o/--out.
    #[arg(long = "output-name", value_name = "NAME")]
    pub output: Option<String>,
    /// The old name of --output-name: refused with an explanation.
    #[arg(long = "output", value_name = "NAME", hide = true)]
    pub renamed_output: Option<String>,
    /// Bump strength (multiplies the slope).
    #[arg(long, default_value_t = 1.0)]
    pub strength: f64,
    /// Green-channel convention: opengl (+Y up) or directx (-Y). Default:
    /// the --engine's, else opengl.
    #[arg(long, value_parser = ["opengl", "directx"])]
    pub convention: Option<String>,
    /// Take the normal-map convention of this engine or DCC tool (unreal:
    /// directx; unity, godot, blender: opengl; see docs/materials.md).
    #[arg(long, value_enum)]
    pub engine: Option<crate::engine::Engine>,
    /// Image size as WxH or N.
    #[arg(long, default_value = "512x512")]
    pub size: String,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0, value_parser = super::parse_threads)]
    pub threads: usize,
    /// Domain extent shown by the image height (default: the texture's own).
    #[arg(long)]
    pub scale: Option<f64>,
    /// Make the normal map tile exactly.
    #[arg(long)]
    pub tileable: bool,
    /// Override a parameter: --set node.key=value (repeatable).
    #[arg(long = "set", value_name = "NODE.KEY=VALUE")]
    pub set: Vec<String>,
    /// PNG bit depth, 8 or 16 (default 16).
    #[arg(long, value_parser = ["8", "16"])]
    pub depth: Option<String>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
    /// Most work allowed, in samples (as for `proctex bake --budget`; a
    /// normal map counts its height four times): a positive number or
    /// `none`.
    #[arg(long, default_value = "1e11", value_parser = proctex_graph::cost::parse_budget)]
    pub budget: f64,
}

/// Bakes the normal map.
pub fn run(args: Args) -> Result<(), CliError> {
    super::renamed_output(args.renamed_output.as_deref())?;
    let format = Format::of(&args.out)?;
    let (w, h) = crate::output::parse_size(&args.size, &format.size_limit())?;
    let convention = convention(args.convention.as_deref(), args.engine)?;
    let mut graph = texture::open(&args.name, &args.set, args.engine, args.quiet)?;
    let name = graph
        .add_normal_map(
            args.output.as_deref(),
            args.strength,
            convention == "opengl",
        )
        .map_err(|e| CliError::Graph(Box::new(e)))?;
    super::check_budget(
        &graph,
        Some(&name),
        f64::from(w) * f64::from(h),
        4.0,
        args.budget,
    )?;
    let scale = check_scale(args.scale.unwrap_or(graph.scale))?;
    let frame = proctex::raster::Frame::of_image(scale, w, h);
    let program = texture::compile(
        &graph,
        Some(&name),
        args.seed,
        args.tileable.then_some(frame.size),
    )?;
    let out = AtomicFile::create(&args.out)?;
    let bake = proctex_graph::bake::Bake::new(&program, w, h, frame);
    let depth = super::bake::depth_bits(args.depth.as_deref());
    with_threads(args.threads, || {
        super::bake::write(&bake, program.encoding(), format, depth, out, args.quiet)
    })?
}

/// The green-channel convention: `--convention`, else the engine's, else
/// OpenGL.
///
/// # Errors
/// A `--convention` that contradicts `--engine`.
fn convention(
    given: Option<&str>,
    engine: Option<crate::engine::Engine>,
) -> Result<&str, CliError> {
    match (given, engine) {
        (Some(c), Some(e)) if c != e.normal_convention() => Err(CliError::Invalid {
            option: "--convention",
            message: format!(
                "{c} contradicts --engine {} (whose normal maps are {}); give one of them",
                clap::ValueEnum::to_possible_value(&e)
                    .map_or_else(String::new, |v| v.get_name().to_owned()),
                e.normal_convention()
            ),
        }),
        (Some(c), _) => Ok(c),
        (None, Some(e)) => Ok(e.normal_convention()),
        (None, None) => Ok("opengl"),
    }
}
