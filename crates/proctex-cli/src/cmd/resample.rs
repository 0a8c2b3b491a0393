//! `proctex resample`: magnify or minify an image with a chosen filter.

use super::with_threads;
use crate::error::CliError;
use crate::output::{parse_size, AtomicFile, SizeLimit};
use proctex::table::{
    self, BitDepth, ColorSpace, Filter, ImageFormat, Resampler, SaveOptions, Wrap, WrapMode,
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
    /// Input image (.png 8/16-bit, .jpg/.jpeg, .exr RGB(A) or one
    /// channel, .npy (H, W) or (H, W, C)).
    pub input: PathBuf,
    /// Output image (.png, .jpg/.jpeg, .exr, .npy).
    #[arg(short = 'o', long = "out", alias = "output")]
    pub output: PathBuf,
    /// Output size as WxH (or N for NxN). PNG output is resampled and
    /// written in row bands: each side 1..=65536, at most 2^32 pixels;
    /// JPEG, EXR and NPY output is held in memory: each side 1..=16384, at most
    /// 2^27 pixels.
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
    #[arg(long, default_value_t = 0, value_parser = super::parse_threads)]
    pub threads: usize,
}

/// Resamples one image.
pub fn run(args: Args) -> Result<(), CliError> {
    let out_format = ImageFormat::from_path(&args.output).map_err(|e| invalid("-o", e))?;
    let limit = if out_format == ImageFormat::Png {
        SizeLimit::STREAMED
    } else {
        SizeLimit::IN_MEMORY
    };
    let (w, h) = parse_size(&args.size, &limit)?;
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
    let space = args.linear.then_some(ColorSpace::Linear);
    let img = table::load(&args.input, space)?;
    // Create (and so validate) the output path before the expensive work.
    let mut file = AtomicFile::create(&args.output)?;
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
    let wrap = WrapMode::uniform(wrap);
    if out_format == ImageFormat::Png {
        // Streamed: output rows are resampled and compressed band by band,
        // so the output image is never held whole.
        with_threads(args.threads, || {
            let rs = Resampler::new(&img.texture, w as usize, h as usize, filter, wrap)?;
            write_png_streamed(&rs, opts, &mut file)
        })??;
        return file.commit();
    }
    let out = with_threads(args.threads, || {
        table::resample(&img.texture, w as usize, h as usize, filter, wrap)
    })??;
    let bytes = table::encode(&out, opts, &args.output)?;
    file.commit_bytes(&bytes)
}

/// The PNG `table::encode` writes for the resampled image, the same bytes,
/// streamed through [`proctex::encode::write_png`] in bands of rows.
fn write_png_streamed(
    rs: &Resampler<'_>,
    opts: SaveOptions,
    file: &mut AtomicFile,
) -> Result<(), CliError> {
    let [w, h] = rs.size();
    let ch = rs.channels();
    let layout = proctex::encode::Layout {
        channels: ch as u8,
        depth: if opts.depth == BitDepth::U8 { 8 } else { 16 },
        srgb: opts.space == ColorSpace::Srgb,
    };
    let rows = (crate::stream::BAND_PIXELS / w.max(1)).clamp(1, h.max(1));
    let fill = |y0: usize, bytes: &mut [u8]| {
        let n = bytes.len() / (w * layout.bytes_per_pixel());
        let mut texels = vec![0.0f32; n * w * ch];
        rs.rows_into(y0, &mut texels);
        layout.encode_interleaved(&texels, bytes);
    };
    let path = file.target().to_path_buf();
    proctex::encode::write_png(
        file.writer(),
        w as u32,
        h as u32,
        layout,
        rows,
        &fill,
        &mut |_| {},
    )
    .map_err(|e| match e {
        png::EncodingError::IoError(e) => CliError::Write { path, source: e },
        other => CliError::Encode {
            path,
            message: other.to_string(),
        },
    })
}

fn invalid(option: &'static str, e: table::TableError) -> CliError {
    CliError::Invalid {
        option,
        message: e.to_string(),
    }
}
