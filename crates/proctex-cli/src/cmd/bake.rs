//! `proctex bake`: render a description file or a preset into an image.

use super::{check_scale, with_threads};
use crate::error::CliError;
use crate::set;
use crate::stream::{self, AtomicFile, BandSource, Encoding, Format};
use crate::texture;
use proctex_graph::Program;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `proctex bake`.
///
/// A 2D preset samples the plane. A 3D noise preset (name ending in `-3d`)
/// samples the slice z = 0.37 (off the lattice planes, so gradient noise shows
/// no zero plane); the solid textures wood and marble sample the slice z = 0
/// through their block, the plane their trunk axis and layer plane are set up
/// for. A description file samples the plane given by its `z` key (default 0).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A description file (FILE.toml, see docs/format.md) or a preset name
    /// (see `proctex list`).
    pub name: String,
    /// Output file: .png (8-bit sRGB colour; 16-bit for scalar and data
    /// outputs), .exr (32-bit float, linear) or .npy (f32, shape (H, W) or
    /// (H, W, 3), linear). With `{output}` in the name, a map set: every
    /// output (or those of --outputs) baked in one pass, `{output}`
    /// replaced by each output's name.
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// Bake these outputs (comma-separated) in one pass into the files -o
    /// names, `{output}` replaced by each name; nodes they share are
    /// evaluated once per pixel.
    #[arg(
        long,
        value_name = "NAMES",
        value_delimiter = ',',
        conflicts_with_all = ["output", "all_outputs", "frames", "slices"]
    )]
    pub outputs: Vec<String>,
    /// Bake every output of the description in one pass (see --outputs).
    #[arg(long = "all-outputs", conflicts_with_all = ["output", "frames", "slices"])]
    pub all_outputs: bool,
    /// One map's format: NAME=png8|png16|exr|npy (repeatable; the file's
    /// extension follows). Default: the extension of -o, PNG 8-bit for
    /// colours and 16-bit for scalars and normal maps.
    #[arg(long = "map", value_name = "NAME=FORMAT", conflicts_with_all = ["frames", "slices"])]
    pub map: Vec<String>,
    /// Map every scalar output's values onto [0, 1]: its own range
    /// (measured in a first pass), or --normalize=MIN..MAX for a fixed one
    /// (needed with --window, so that tiles agree). Colours and normal
    /// maps are left alone.
    #[arg(
        long,
        value_name = "MIN..MAX",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = "auto",
        allow_hyphen_values = true,
        conflicts_with_all = ["frames", "slices"]
    )]
    pub normalize: Option<String>,
    /// Conventions of a game engine or DCC tool: the normal maps' green
    /// channel (unreal: DirectX; unity, godot, blender: OpenGL) and, for a
    /// set, scalar maps packed into one texture (unreal, godot: `orm` =
    /// occlusion, roughness, metallic; unity: HDRP `mask` = metallic,
    /// occlusion, detail mask, smoothness). See docs/materials.md.
    #[arg(long, value_enum, conflicts_with = "slices")]
    pub engine: Option<crate::engine::Engine>,
    /// Fail (exit 2, no file written) when an 8/16-bit PNG map clips more
    /// than 0.1% of its pixels (of an animation: of all its frames),
    /// instead of warning.
    #[arg(long, conflicts_with = "slices")]
    pub strict: bool,
    /// Image size as WxH (or N for NxN). Every format streams in row bands:
    /// each side 1..=65536, at most 2^32 pixels.
    #[arg(long, default_value = "512x512", allow_hyphen_values = true)]
    pub size: String,
    /// Seed: the same seed gives bit-identical output.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (0 = all cores). The output does not depend on it.
    #[arg(long, default_value_t = 0, value_parser = super::parse_threads)]
    pub threads: usize,
    /// Domain extent shown by the image height (default: the texture's own).
    #[arg(long, allow_hyphen_values = true)]
    pub scale: Option<f64>,
    /// Make the image tile exactly when repeated (periodic variants of every
    /// node; fails naming a node that cannot be periodic).
    #[arg(long)]
    pub tileable: bool,
    /// Override a parameter: --set node.key=value (TOML value; repeatable).
    #[arg(long = "set", value_name = "NODE.KEY=VALUE")]
    pub set: Vec<String>,
    /// Which named output of the description to bake (default: `color`,
    /// else the first). The file is -o/--out.
    #[arg(long = "output-name", value_name = "NAME")]
    pub output: Option<String>,
    /// The old name of --output-name: refused with an explanation.
    #[arg(long = "output", value_name = "NAME", hide = true)]
    pub renamed_output: Option<String>,
    /// PNG bit depth, 8 or 16 (default: 8 for colour, 16 for scalar/data).
    #[arg(long, value_parser = ["8", "16"])]
    pub depth: Option<String>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
    /// Most work allowed, in samples (about one noise evaluation each;
    /// estimated from the description before anything runs, see
    /// docs/format.md): a positive number or `none`.
    #[arg(long, default_value = "1e11", value_parser = proctex_graph::cost::parse_budget)]
    pub budget: f64,
    /// Bake only the pixels X0..X0+W, Y0..Y0+H (row 0 at the top) of the
    /// --virtual-size image, bit-identical to the same pixels of the full
    /// bake (for tiles baked by separate jobs); needs --virtual-size.
    #[arg(long, value_name = "X0,Y0,W,H", requires = "virtual_size")]
    pub window: Option<String>,
    /// Size WxH of the whole (virtual) image a --window is cut from; each
    /// side up to 4294967295 (the window itself as --size).
    #[arg(
        long = "virtual-size",
        value_name = "WxH",
        requires = "window",
        conflicts_with = "size"
    )]
    pub virtual_size: Option<String>,
    /// Bake N frames over --time (default 0..1), frame i at T0 + i (T1 -
    /// T0) / N (the end excluded): into files named by a template in -o
    /// (`frame_{:04}.png`, `{}` for the bare number) or, for -o NAME.png
    /// without one, an animated PNG. All files appear only once every
    /// frame is written.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// The time the description's `time` input reads (`w = "time"`): T for
    /// one frame, T0..T1 for --frames.
    #[arg(long, value_name = "T0..T1", allow_hyphen_values = true)]
    pub time: Option<String>,
    /// Seamless loop: time goes round a circle of period T1 - T0 through
    /// (z, w) of the 4D noise, so the frame after the last is the first.
    #[arg(long = "loop")]
    pub looped: bool,
    /// Frames per second of an animated PNG (default 30).
    #[arg(long)]
    pub fps: Option<f64>,
    /// Bake a volume of D slices (cubic voxels, z from the description's
    /// `z` down the pixel step) into .npy of shape (D, H, W) or .exr D x H
    /// rows high; with --tileable it tiles in z too.
    #[arg(long, value_name = "D", conflicts_with_all = ["window", "frames"])]
    pub slices: Option<u32>,
}

/// A progress bar over image rows (hidden when stderr is not a terminal).
pub fn progress(rows: u64, quiet: bool) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(rows),
        indicatif::ProgressDrawTarget::stderr_with_hz(4),
    );
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows {elapsed}/{duration}")
    {
        bar.set_style(style);
    }
    bar
}

/// The PNG bit depth `--depth` asks for (`"8"` or `"16"`; clap allows
/// only those).
pub(crate) fn depth_bits(depth: Option<&str>) -> Option<u8> {
    depth.map(|d| if d == "16" { 16 } else { 8 })
}

/// [`depth_bits`] for an output in `format`.
///
/// # Errors
/// A depth for an EXR or NPY output (always 32-bit float).
pub(crate) fn png_depth(depth: Option<&str>, format: Format) -> Result<Option<u8>, CliError> {
    let bits = depth_bits(depth);
    if bits.is_some() && format != Format::Png {
        return Err(CliError::Invalid {
            option: "--depth",
            message: "only PNG output has a bit depth (EXR and NPY are 32-bit float)".into(),
        });
    }
    Ok(bits)
}

/// Writes `src` to `out` in `format`.
pub fn write(
    src: &dyn BandSource,
    enc: Encoding,
    format: Format,
    depth: Option<u8>,
    out: AtomicFile,
    quiet: bool,
) -> Result<(), CliError> {
    let mut out = out;
    write_into(src, enc, format, depth, &mut out, quiet)?;
    out.commit()
}

/// Writes `src` to `out` in `format`, leaving the commit to the caller.
pub fn write_into(
    src: &dyn BandSource,
    enc: Encoding,
    format: Format,
    depth: Option<u8>,
    out: &mut AtomicFile,
    quiet: bool,
) -> Result<(), CliError> {
    let bar = progress(src.height() as u64, quiet);
    let tick = |n: usize| bar.inc(n as u64);
    match format {
        Format::Png => {
            let depth = depth.unwrap_or(enc.default_depth());
            stream::write_png(src, enc, depth, out, &tick)?;
        }
        Format::Npy => stream::write_npy(src, enc, out, &tick)?,
        Format::Exr => stream::write_exr(src, enc, out, &tick)?,
    }
    bar.finish_and_clear();
    Ok(())
}

/// Bakes one texture.
pub fn run(args: Args) -> Result<(), CliError> {
    super::renamed_output(args.renamed_output.as_deref())?;
    let anim = crate::anim::Options {
        frames: args.frames,
        time: args.time.as_deref(),
        looped: args.looped,
        fps: args.fps,
    };
    if let Some(d) = args.slices {
        return crate::cmd::bake_volume::run(&args, &anim, d);
    }
    if anim.any() {
        return crate::cmd::bake_anim::run(&args, &anim);
    }
    let format = Format::of(&args.out)?;
    let (w, h) = crate::output::parse_size(&args.size, &format.size_limit())?;
    let graph = texture::open(&args.name, &args.set, args.engine, args.quiet)?;
    let names = select_outputs(&args, &graph)?;
    let templated = args.out.to_string_lossy().contains(set::PLACEHOLDER);
    let packing = args
        .engine
        .and_then(crate::engine::Engine::packing)
        .filter(|p| templated && !p.sources(&names).is_empty());
    let scale = check_scale(args.scale.unwrap_or(graph.scale))?;
    let window = window(&args, format)?;
    let normalize = normalize(args.normalize.as_deref(), window.is_some())?;
    let pixels = window.map_or(f64::from(w) * f64::from(h), |(_, _, win)| {
        f64::from(win.width) * f64::from(win.height)
    });
    let budget_names: Vec<Option<&str>> = names.iter().map(|n| Some(n.as_str())).collect();
    super::check_budget_set(&graph, &budget_names, pixels, 1.0, args.budget)?;
    // A window's frame and tile extent are those of the virtual image.
    let (vw, vh) = window.map_or((w, h), |(vw, vh, _)| (vw, vh));
    let frame = proctex::raster::Frame::of_image(scale, vw, vh);
    let tile = args.tileable.then_some(frame.size);
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let program = Program::compile_set(
        &graph,
        &refs,
        proctex_graph::Options {
            seed: proctex::Seed(args.seed),
            tile,
        },
    )
    .map_err(|e| CliError::Graph(Box::new(e)))?;
    let maps = plan_maps(&args, &program, format, packing)?;
    if normalize != set::Normalize::Off && !maps.iter().any(|m| m.enc == Encoding::Scalar) {
        return Err(CliError::Invalid {
            option: "--normalize",
            message: format!(
                "it remaps scalar outputs, and {} has none ({}); a colour's levels are set in the description (a `levels` node before the ramp)",
                if maps.len() == 1 { "this bake" } else { "this set" },
                names.join(", ")
            ),
        });
    }
    let labels: Vec<(&'static str, &std::path::Path)> =
        maps.iter().map(|m| ("-o", m.path.as_path())).collect();
    crate::output::distinct_outputs(&labels)?;
    let files = maps
        .iter()
        .map(|m| AtomicFile::create(&m.path))
        .collect::<Result<Vec<_>, _>>()?;
    let bake = match window {
        Some((vw, vh, win)) => proctex_graph::bake::Bake::window(&program, vw, vh, frame, win)
            .map_err(|e| CliError::Invalid {
                option: "--window",
                message: e.to_string(),
            })?,
        None => proctex_graph::bake::Bake::new(&program, w, h, frame),
    };
    let passes = if normalize == set::Normalize::Measured {
        2
    } else {
        1
    };
    let bar = progress(passes * bake.height() as u64, args.quiet);
    let baked = with_threads(args.threads, || {
        set::bake(&program, &bake, &maps, files, normalize, &bar)
    })??;
    bar.finish_and_clear();
    if !args.quiet {
        for &(k, lo, hi) in &baked.normalized {
            crate::console::note!(
                "note: output `{}` normalised from {}..{} onto 0..1",
                program.outputs()[k].name,
                set::short(lo),
                set::short(hi)
            );
        }
    }
    set::report_clipping(&maps, &baked.clips, args.strict)?;
    for f in baked.files {
        f.rename()?;
    }
    Ok(())
}

/// The outputs a bake writes: with `{output}` in -o, those of --outputs,
/// else --output-name, else all of them; without, one output (--outputs
/// or --output-name naming it, else `color`, else the first).
///
/// # Errors
/// An unknown or repeated name (with a suggestion and the file's outputs),
/// or several outputs for a file name without `{output}`.
fn select_outputs(args: &Args, graph: &proctex_graph::Graph) -> Result<Vec<String>, CliError> {
    let all: Vec<&str> = graph.outputs.iter().map(|o| o.name.as_str()).collect();
    let templated = args.out.to_string_lossy().contains(set::PLACEHOLDER);
    let names: Vec<String> = if !args.outputs.is_empty() {
        args.outputs.iter().map(|s| s.trim().to_owned()).collect()
    } else if let Some(o) = &args.output {
        vec![o.clone()]
    } else if args.all_outputs || templated {
        all.iter().map(|s| (*s).to_owned()).collect()
    } else {
        // As Program::compile: `color`, else the first.
        let first = all
            .iter()
            .find(|n| **n == "color")
            .or(all.first())
            .copied()
            .unwrap_or("color");
        vec![first.to_owned()]
    };
    let option = if args.outputs.is_empty() {
        "--output-name"
    } else {
        "--outputs"
    };
    for (i, n) in names.iter().enumerate() {
        if !all.contains(&n.as_str()) {
            let hint = proctex_graph::error::did_you_mean(n, all.iter().copied())
                .map(|s| format!(" (did you mean '{s}'?)"))
                .unwrap_or_default();
            return Err(CliError::Invalid {
                option,
                message: format!(
                    "no output named '{n}'{hint}; this description's outputs: {}",
                    all.join(", ")
                ),
            });
        }
        if names[..i].contains(n) {
            return Err(CliError::Invalid {
                option,
                message: format!("output '{n}' is named twice"),
            });
        }
    }
    if names.len() > 1 && !templated {
        return Err(CliError::Invalid {
            option: "-o",
            message: format!(
                "'{}' names one file, but {} outputs are baked ({}); put {} in the name, e.g. -o 'maps/{}_{}.png'",
                args.out.display(),
                names.len(),
                names.join(", "),
                set::PLACEHOLDER,
                args.out
                    .file_stem()
                    .map_or("texture".into(), |s| s.to_string_lossy()),
                set::PLACEHOLDER
            ),
        });
    }
    Ok(names)
}

/// The maps of a set: each output's file (the -o template filled in, its
/// extension following a --map format), format, encoding and PNG depth;
/// with an engine's `packing`, the outputs it packs become one packed map.
///
/// # Errors
/// A malformed or conflicting --map, a --map naming a map not baked, a
/// --depth with no PNG map, a packed map that is not PNG or packs a
/// colour.
fn plan_maps(
    args: &Args,
    program: &Program,
    format: Format,
    packing: Option<crate::engine::Packing>,
) -> Result<Vec<set::Map>, CliError> {
    let bad = |message: String| CliError::Invalid {
        option: "--map",
        message,
    };
    let outputs = program.outputs();
    let names: Vec<String> = outputs.iter().map(|o| o.name.clone()).collect();
    let packed = packing.map(|p| p.sources(&names)).unwrap_or_default();
    // (name, source, encoding) of every map written.
    let mut entries: Vec<(String, set::Source, Encoding)> = outputs
        .iter()
        .enumerate()
        .filter(|(_, o)| !packed.contains(&o.name.as_str()))
        .map(|(k, o)| (o.name.clone(), set::Source::Output(k), o.encoding()))
        .collect();
    if let (Some(p), false) = (packing, packed.is_empty()) {
        let index = |alias: &[&str]| -> Result<Option<usize>, CliError> {
            let Some(k) = names.iter().position(|n| alias.contains(&n.as_str())) else {
                return Ok(None);
            };
            if outputs[k].is_color() {
                return Err(CliError::Invalid {
                    option: "--engine",
                    message: format!(
                        "output `{}` is a colour, but the {} map packs it into one channel; make it a scalar",
                        names[k], p.name
                    ),
                });
            }
            Ok(Some(k))
        };
        let mut channels = Vec::new();
        for c in p.channels {
            channels.push(match *c {
                crate::engine::Channel::Output(alias, d) => {
                    index(alias)?.map_or(set::Pack::Const(d), set::Pack::Out)
                }
                crate::engine::Channel::OneMinus(alias, d) => {
                    index(alias)?.map_or(set::Pack::Const(d), set::Pack::OneMinus)
                }
                crate::engine::Channel::Const(v) => set::Pack::Const(v),
            });
        }
        entries.push((
            p.name.to_owned(),
            set::Source::Packed(channels),
            Encoding::Data,
        ));
    }
    let mut chosen: Vec<Option<(Format, Option<u8>, &str)>> = vec![None; entries.len()];
    for m in &args.map {
        let Some((name, spec)) = m.split_once('=') else {
            return Err(bad(format!(
                "'{m}' is not NAME=FORMAT (FORMAT: png8, png16, exr, npy)"
            )));
        };
        let (name, spec) = (name.trim(), spec.trim());
        let f = match spec {
            "png8" => (Format::Png, Some(8)),
            "png16" => (Format::Png, Some(16)),
            "png" => (Format::Png, None),
            "exr" => (Format::Exr, None),
            "npy" => (Format::Npy, None),
            _ => {
                return Err(bad(format!(
                    "'{spec}' in '{m}' is not a format; allowed: png8, png16, png, exr, npy"
                )))
            }
        };
        let Some(k) = entries.iter().position(|e| e.0 == name) else {
            let baked: Vec<&str> = entries.iter().map(|e| e.0.as_str()).collect();
            let why = if packed.contains(&name) {
                " (it is packed into the engine's map)"
            } else {
                ""
            };
            return Err(bad(format!(
                "'{m}': output '{name}' is not baked here{why} (baked: {})",
                baked.join(", ")
            )));
        };
        match chosen[k] {
            Some((pf, pd, prev)) if (pf, pd) != f => {
                return Err(bad(format!(
                    "'{m}' conflicts with '{name}={prev}' given before"
                )))
            }
            _ => chosen[k] = Some((f.0, f.1, spec)),
        }
    }
    let global = depth_bits(args.depth.as_deref());
    let template = args.out.to_string_lossy().into_owned();
    let mut maps = Vec::with_capacity(entries.len());
    for ((name, source, enc), c) in entries.into_iter().zip(&chosen) {
        let (fmt, depth) = c.map_or((format, None), |(f, d, _)| (f, d));
        let is_packed = matches!(source, set::Source::Packed(_));
        if is_packed && fmt != Format::Png {
            return Err(bad(format!(
                "the packed map `{name}` is written as PNG (8 or 16-bit linear channels); give it png8 or png16"
            )));
        }
        // Packed maps default to 8 bits, as engines import them.
        let fallback = if enc == Encoding::Color || is_packed {
            8
        } else {
            16
        };
        let depth = depth.or(global).unwrap_or(fallback);
        let mut path = PathBuf::from(template.replace(set::PLACEHOLDER, &name));
        if fmt != format {
            path.set_extension(fmt.extension());
        }
        maps.push(set::Map {
            name,
            source,
            path,
            format: fmt,
            enc,
            depth,
        });
    }
    if global.is_some() && !maps.iter().any(|m| m.format == Format::Png) {
        return Err(CliError::Invalid {
            option: "--depth",
            message: "only PNG output has a bit depth (EXR and NPY are 32-bit float)".into(),
        });
    }
    Ok(maps)
}

/// `--normalize[=MIN..MAX]`.
///
/// # Errors
/// A malformed range, or the measured form with `--window` (each tile
/// would get its own range).
fn normalize(text: Option<&str>, windowed: bool) -> Result<set::Normalize, CliError> {
    let bad = |message: String| CliError::Invalid {
        option: "--normalize",
        message,
    };
    match text {
        None => Ok(set::Normalize::Off),
        Some("auto") if windowed => Err(bad(
            "a --window tile would be normalised to its own range, unlike its neighbours; give the range of the whole image: --normalize=MIN..MAX".into(),
        )),
        Some("auto") => Ok(set::Normalize::Measured),
        Some(t) => {
            let parsed = t
                .split_once("..")
                .and_then(|(a, b)| Some((a.trim().parse::<f32>().ok()?, b.trim().parse::<f32>().ok()?)));
            match parsed {
                Some((lo, hi)) if lo.is_finite() && hi.is_finite() && lo < hi => {
                    Ok(set::Normalize::Range(lo, hi))
                }
                _ => Err(bad(format!(
                    "'{t}' is not MIN..MAX with finite MIN < MAX (e.g. --normalize=-1..1), or give no value to measure the range"
                ))),
            }
        }
    }
}

/// `--window X0,Y0,W,H` of `--virtual-size WxH`: the virtual size and the
/// window, checked (the window lies inside and fits the format like a
/// `--size`).
pub(crate) fn window(
    args: &Args,
    format: Format,
) -> Result<Option<(u32, u32, proctex_graph::window::Window)>, CliError> {
    let (Some(text), Some(vsize)) = (&args.window, &args.virtual_size) else {
        return Ok(None);
    };
    let unbounded = crate::output::SizeLimit {
        max_side: u32::MAX,
        max_pixels: u64::MAX,
        bytes_per_pixel: 0,
        reason: "",
    };
    let (vw, vh) = crate::output::parse_size(vsize, &unbounded).map_err(|e| match e {
        CliError::Invalid { message, .. } => CliError::Invalid {
            option: "--virtual-size",
            message,
        },
        e => e,
    })?;
    let bad = |message: String| CliError::Invalid {
        option: "--window",
        message,
    };
    let v: Vec<u32> = text
        .split(',')
        .map(|t| t.trim().parse::<u32>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            bad(format!(
                "'{text}' is not X0,Y0,W,H with non-negative integers"
            ))
        })?;
    let [x0, y0, width, height] = v[..] else {
        return Err(bad(format!("'{text}' is not X0,Y0,W,H (four numbers)")));
    };
    let win = proctex_graph::window::Window {
        x0,
        y0,
        width,
        height,
    };
    win.check(vw, vh).map_err(|e| bad(e.to_string()))?;
    crate::output::parse_size(&format!("{width}x{height}"), &format.size_limit()).map_err(|e| {
        match e {
            CliError::Invalid { message, .. } => bad(message),
            e => e,
        }
    })?;
    Ok(Some((vw, vh, win)))
}
