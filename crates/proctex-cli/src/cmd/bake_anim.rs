//! `proctex bake` with `--frames`, `--time`, `--loop` or `--fps`: the frames
//! of an animation into one file, a file sequence or an animated PNG (see
//! [`crate::anim`]). The program is compiled once; each frame is the same
//! bake at its time.

use super::bake::{progress, window, write_into, Args};
use super::{check_scale, with_threads};
use crate::anim::{self, Output};
use crate::error::CliError;
use crate::output::PendingFile;
use crate::set::{report_clip, ClipTotal, Counting};
use crate::stream::{AtomicFile, BandSource, Encoding, Format};
use crate::texture;
use proctex::encode::Layout;
use proctex_graph::bake::Bake;

/// Bakes the frames `anim` asks for.
pub fn run(args: &Args, anim: &anim::Options) -> Result<(), CliError> {
    let graph = texture::open(&args.name, &args.set, args.engine, args.quiet)?;
    let plan = anim::plan(anim, &args.out, &graph)?;
    let format = match &plan.output {
        Output::Single(p) => Format::of(p)?,
        Output::Sequence(t) => Format::of(&t.path(0))?,
        Output::Apng(..) => Format::Png,
    };
    let (w, h) = crate::output::parse_size(&args.size, &format.size_limit())?;
    let depth = super::bake::png_depth(args.depth.as_deref(), format)?;
    let scale = check_scale(args.scale.unwrap_or(graph.scale))?;
    let window = window(args, format)?;
    let (vw, vh) = window.map_or((w, h), |(vw, vh, _)| (vw, vh));
    let frame = proctex::raster::Frame::of_image(scale, vw, vh);
    let tile = args.tileable.then_some(frame.size);
    let program = texture::compile(&graph, args.output.as_deref(), args.seed, tile)?;
    let bake = match window {
        Some((vw, vh, win)) => {
            Bake::window(&program, vw, vh, frame, win).map_err(|e| CliError::Invalid {
                option: "--window",
                message: e.to_string(),
            })?
        }
        None => Bake::new(&program, w, h, frame),
    };
    let enc = program.encoding();
    let frames = plan.frames;
    let at = |i: u32| bake.at_time(frames.time(i));
    let quiet = args.quiet;
    // Every PNG frame counts what it clips; the animation is reported as
    // one map (all frames together) before any file appears.
    let name = program
        .outputs()
        .first()
        .map_or_else(|| "color".to_owned(), |o| o.name.clone());
    let total = ClipTotal::default();
    let clipped = |path: &std::path::Path| report_clip(&name, path, total.get(), args.strict);
    let png = format == Format::Png;
    // Frame `i` into `out`, counted when it is a PNG.
    let frame_into = |i: u32, out: &mut AtomicFile| -> Result<(), CliError> {
        let b = at(i);
        if png {
            write_into(&Counting::new(&b, &total), enc, format, depth, out, quiet)
        } else {
            write_into(&b, enc, format, depth, out, quiet)
        }
    };
    match plan.output {
        Output::Single(path) => {
            let mut out = AtomicFile::create(&path)?;
            with_threads(args.threads, || frame_into(0, &mut out))??;
            clipped(&path)?;
            out.commit()
        }
        Output::Sequence(template) => {
            let pending = with_threads(args.threads, || {
                anim::write_sequence(&template, frames.count, frame_into)
            })??;
            if png {
                clipped(&template.path_pattern())?;
            }
            pending.into_iter().try_for_each(PendingFile::rename)
        }
        Output::Apng(path, delay) => {
            let mut out = AtomicFile::create(&path)?;
            let layout = Layout {
                channels: if enc == Encoding::Scalar { 1 } else { 3 },
                depth: depth.unwrap_or(if enc == Encoding::Color { 8 } else { 16 }),
                srgb: enc == Encoding::Color,
            };
            let bar = progress(u64::from(frames.count), quiet);
            let (bw, bh) = (bake.width() as u32, bake.height() as u32);
            let r = with_threads(args.threads, || {
                proctex::encode::write_apng(
                    out.writer(),
                    bw,
                    bh,
                    layout,
                    frames.count,
                    delay,
                    &mut |i, data| {
                        Counting::new(&at(i), &total).band_bytes(0, layout, data);
                        bar.inc(1);
                    },
                )
            })?;
            bar.finish_and_clear();
            r.map_err(|e| match e {
                png::EncodingError::IoError(source) => CliError::Write {
                    path: path.clone(),
                    source,
                },
                other => CliError::Encode {
                    path: path.clone(),
                    message: other.to_string(),
                },
            })?;
            clipped(&path)?;
            out.commit()
        }
    }
}
