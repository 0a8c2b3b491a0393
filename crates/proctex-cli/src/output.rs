//! Writing images atomically: encode into a temporary file in the target's
//! folder, then rename it over the target. A failed or interrupted run leaves
//! no partial file under the requested name.

use crate::error::CliError;
use glam::Vec3;
use proctex::color::linear_to_srgb8;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Largest accepted image side, in pixels.
pub const MAX_SIDE: u32 = 16_384;
/// Largest accepted pixel count (a 16384 x 16384 RGB f32 buffer is 3 GiB;
/// this limit keeps a bake under ~1.6 GiB of working memory).
pub const MAX_PIXELS: u64 = 1 << 27;

/// Parses `WxH` (or a single `N` for a square), validating the limits.
pub fn parse_size(s: &str) -> Result<(u32, u32), CliError> {
    let bad = |m: String| CliError::Invalid {
        option: "--size",
        message: m,
    };
    let (w, h) = match s.split_once(['x', 'X']) {
        Some((w, h)) => (w, h),
        None => (s, s),
    };
    let parse = |t: &str| -> Result<u32, CliError> {
        t.trim().parse::<u32>().map_err(|_| {
            bad(format!(
                "'{s}' is not WxH with positive integers (e.g. 512x512)"
            ))
        })
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if w == 0 || h == 0 {
        return Err(bad(format!("'{s}': width and height must be at least 1")));
    }
    if w > MAX_SIDE || h > MAX_SIDE || (w as u64) * (h as u64) > MAX_PIXELS {
        return Err(bad(format!(
            "'{s}' is too large: each side at most {MAX_SIDE} and at most {MAX_PIXELS} pixels in all"
        )));
    }
    Ok((w, h))
}

/// Converts a linear-RGB buffer to 8-bit sRGB bytes.
pub fn to_srgb8(pixels: &[Vec3]) -> Vec<u8> {
    let mut out = Vec::with_capacity(pixels.len() * 3);
    for p in pixels {
        out.extend([
            linear_to_srgb8(p.x),
            linear_to_srgb8(p.y),
            linear_to_srgb8(p.z),
        ]);
    }
    out
}

/// A temporary file that is removed unless committed.
pub struct AtomicFile {
    target: PathBuf,
    tmp: PathBuf,
    done: bool,
}

impl AtomicFile {
    /// Prepares to write `target`. Fails early if its folder does not exist
    /// or is not writable.
    pub fn new(target: &Path) -> Result<Self, CliError> {
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target.file_name().ok_or_else(|| CliError::Write {
            path: target.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
        })?;
        let tmp = dir.join(format!(
            ".{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        // Probe writability now, before any expensive work.
        std::fs::File::create(&tmp).map_err(|source| CliError::Write {
            path: target.to_path_buf(),
            source,
        })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            tmp,
            done: false,
        })
    }

    /// Writes `bytes` to the temporary file and renames it into place.
    pub fn commit(mut self, bytes: &[u8]) -> Result<(), CliError> {
        let w = |source| CliError::Write {
            path: self.target.clone(),
            source,
        };
        let mut f = std::fs::File::create(&self.tmp).map_err(w)?;
        f.write_all(bytes).map_err(w)?;
        f.sync_all().map_err(w)?;
        std::fs::rename(&self.tmp, &self.target).map_err(w)?;
        self.done = true;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Encodes 8-bit RGB as PNG in memory.
pub fn encode_png_rgb8(
    path: &Path,
    width: u32,
    height: u32,
    rgb: &[u8],
) -> Result<Vec<u8>, CliError> {
    use image::ImageEncoder;
    let mut buf = Vec::new();
    image::codecs::png::PngEncoder::new_with_quality(
        &mut buf,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Adaptive,
    )
    .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
    .map_err(|e| CliError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(buf)
}

/// Checks that `path` names a supported image format.
#[allow(dead_code)] // superseded by stream::Format::of (bake accepts .exr/.npy too)
pub fn check_png_path(path: &Path) -> Result<(), CliError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Ok(()),
        other => Err(CliError::Invalid {
            option: "-o",
            message: format!(
                "'{}': unsupported output format {}; allowed: .png",
                path.display(),
                other
                    .map(|e| format!("'.{e}'"))
                    .unwrap_or_else(|| "(no extension)".into())
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes() {
        assert_eq!(parse_size("64x32").unwrap(), (64, 32));
        assert_eq!(parse_size("128").unwrap(), (128, 128));
        assert!(parse_size("0x5").is_err());
        assert!(parse_size("axb").is_err());
        assert!(parse_size("-4x4").is_err());
        assert!(parse_size("20000x10").is_err());
        assert!(parse_size("16384x16384").is_err());
        assert!(parse_size("16384x8192").is_ok());
    }
}
