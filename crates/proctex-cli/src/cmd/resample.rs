//! `proctex resample`: magnify or minify an image with a chosen filter.

use super::with_threads;
use crate::error::CliError;
use crate::output::{parse_size, AtomicFile, SizeLimit};
use proctex::table::{
    self, BitDepth, ColorSpace, Filter, ImageFormat, SaveOptions, Wrap, WrapMode,
};
use std::path::PathBuf;

/// Arguments of `proctex resample`.
///
/// Growing axes are sampled with `--filter`; shrinking axes use the exact
/// area (box) filter, as a mipmap level does. The output keeps the input's
/// channels and bit depth (a 16-bit PNG stays 16-bit; float EXR becomes
/// 16-bit in a PNG; JPEG is always 8-bit) unless `--depth` says otherwise.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input image (.png 8/16-bit, .jpg/.jpeg, .exr).
    pub input: PathBuf,
    /// Output image (.png, .jpg/.jpeg, .exr).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Output size as WxH (or N for NxN); each side 1..=16384, at most 2^27 pixels.
    #[arg(long)]
    pub size: String,
    /// Interpolation: nearest, bilinear, bicubic, bspline, bspline-approx.
    #[arg(long, default_value = "bicubic")]
    pub filter: String,
    /// Wrap mode beyond the edges: repeat, clamp, mirror, border (transparent black).
    #[arg(long, default_value = "clamp")]
    pub wrap: String,
    /// Output bit depth for PNG: 8 or 16 (default: the input's).
    #[arg(long)]
    pub depth: Option<u8>,
    /// Treat the image as linear data (height map, normal map): no sRGB
    /// decoding or encoding.
    #[arg(long)]
    pub linear: bool,
    /// Worker threads (0 = all cores). The output does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

/// Resamples one image.
pub fn run(args: Args) -> Result<(), CliError> {
    let (w, h) = parse_size(&args.size, &SizeLimit::IN_MEMORY)?;
    let filter: Filter = args.filter.parse().map_err(|e| invalid("--filter", e))?;
    let wrap: Wrap = args.wrap.parse().map_err(|e| invalid("--wrap", e))?;
    let depth = match args.depth {
        None => None,
        Some(8) => Some(BitDepth::U8),
        Some(16) => Some(BitDepth::U16),
        Some(d) => {
            return Err(CliError::Invalid {
                option: "--depth",
                message: format!("{d}; allowed: 8, 16"),
            })
        }
    };
    let out_format = ImageFormat::from_path(&args.output).map_err(|e| invalid("-o", e))?;
    let space = args.linear.then_some(ColorSpace::Linear);
    let img = table::load(&args.input, space)?;
    // Create (and so validate) the output path before the expensive work.
    let file = AtomicFile::create(&args.output)?;
    let out = with_threads(args.threads, || {
        table::resample(
            &img.texture,
            w as usize,
            h as usize,
            filter,
            WrapMode::uniform(wrap),
        )
    })??;
    let opts = SaveOptions {
        format: out_format,
        depth: depth.unwrap_or(match img.depth {
            BitDepth::U8 => BitDepth::U8,
            _ => BitDepth::U16,
        }),
        space: if args.linear {
            ColorSpace::Linear
        } else if img.format == ImageFormat::Exr {
            ColorSpace::Srgb
        } else {
            img.space
        },
    };
    let bytes = table::encode(&out, opts, &args.output)?;
    file.commit_bytes(&bytes)
}

fn invalid(option: &'static str, e: table::TableError) -> CliError {
    CliError::Invalid {
        option,
        message: e.to_string(),
    }
}
