//! `proctex bake NAME --slices D`: a volume of `D` slices into one `.npy`
//! (shape `(D, H, W)`) or `.exr` (`D * H` rows); see [`crate::volume`].
//! `--time T` bakes the volume at that time; `--tileable` makes it tile
//! in x, y and z.

use super::bake::{write, Args};
use super::{check_scale, with_threads};
use crate::error::CliError;
use crate::stream::{AtomicFile, Format};
use crate::texture;
use crate::volume::{Volume, MAX_SLICES};
use proctex_graph::bake::Bake;
use proctex_graph::{Options, Program};

/// Bakes a volume of `slices` slices.
pub fn run(args: &Args, anim: &crate::anim::Options, slices: u32) -> Result<(), CliError> {
    let bad = |option, message: String| CliError::Invalid { option, message };
    if slices == 0 || slices > MAX_SLICES {
        return Err(bad(
            "--slices",
            format!("{slices} slices: give 1 to {MAX_SLICES}"),
        ));
    }
    let format = Format::of(&args.out)?;
    if format == Format::Png {
        return Err(bad(
            "-o",
            format!(
                "'{}': a volume is written as .npy (shape (D, H, W)) or .exr (D x H rows), not .png",
                args.out.display()
            ),
        ));
    }
    if anim.looped || anim.fps.is_some() {
        return Err(bad(
            "--slices",
            "a volume is one frame: --loop and --fps do not apply (--time T does)".into(),
        ));
    }
    let (w, h) = crate::output::parse_size(&args.size, &format.size_limit())?;
    if u64::from(w) * u64::from(h) * u64::from(slices) > 1 << 32 {
        return Err(bad(
            "--slices",
            format!("{w} x {h} x {slices} voxels: at most 2^32"),
        ));
    }
    if args.depth.is_some() {
        return Err(bad(
            "--depth",
            "only PNG output has a bit depth (EXR and NPY are 32-bit float)".into(),
        ));
    }
    let graph = texture::open(&args.name, &args.set, None, args.quiet)?;
    let time = match anim.time {
        None => proctex_graph::time::Time::ZERO,
        Some(t) => {
            let plan = crate::anim::plan(
                &crate::anim::Options {
                    frames: None,
                    time: Some(t),
                    looped: false,
                    fps: None,
                },
                std::path::Path::new("volume.npy"),
                &graph,
            )?;
            plan.frames.time(0)
        }
    };
    let scale = check_scale(args.scale.unwrap_or(graph.scale))?;
    let frame = proctex::raster::Frame::of_image(scale, w, h);
    let dz = frame.size.y / f64::from(h);
    let tile = args.tileable.then_some(frame.size);
    let program = Program::compile_volume(
        &graph,
        args.output.as_deref(),
        Options {
            seed: proctex::Seed(args.seed),
            tile,
        },
        Some(dz * f64::from(slices)),
    )
    .map_err(|e| CliError::Graph(Box::new(e)))?;
    let out = AtomicFile::create(&args.out)?;
    let vol = Volume {
        bake: Bake::new(&program, w, h, frame).at_time(time),
        slices: slices as usize,
        z0: graph.z,
        dz,
    };
    let enc = program.encoding();
    with_threads(args.threads, || {
        write(&vol, enc, format, None, out, args.quiet)
    })?
}
