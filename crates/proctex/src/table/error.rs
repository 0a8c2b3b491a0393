//! The error type of the table stage: loading, validating and configuring
//! table textures.

use std::path::PathBuf;

/// Why a table texture could not be loaded, built or configured.
///
/// Every variant names the file or option at fault and, where there is a
/// closed set of choices, the allowed values.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// The file could not be opened or read.
    #[error("cannot read '{}': {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file's extension names no supported image format.
    #[error("'{}': unsupported image format {found}; allowed: {allowed}", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
        /// The extension found (`'.bmp'`) or `(no extension)`.
        found: String,
        /// The supported extensions.
        allowed: &'static str,
    },
    /// The file is not a valid image of its format (corrupt, truncated,
    /// or another kind of file).
    #[error("cannot decode '{}' as {format}: {message}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// The format it was read as (`PNG`, `JPEG`, `OpenEXR`).
        format: &'static str,
        /// The decoder's message.
        message: String,
    },
    /// The image has a zero width or height.
    #[error("'{name}' has zero size ({width}x{height}); width and height must be at least 1")]
    ZeroSize {
        /// The file or table name.
        name: String,
        /// Width in texels.
        width: usize,
        /// Height in texels.
        height: usize,
    },
    /// The image or requested size exceeds the limits.
    #[error("'{name}' is too large ({width}x{height}); each side at most {max_side} and at most {max_texels} texels in all")]
    TooLarge {
        /// The file, table or option name.
        name: String,
        /// Width in texels.
        width: usize,
        /// Height in texels.
        height: usize,
        /// Largest side allowed.
        max_side: usize,
        /// Largest texel count allowed.
        max_texels: usize,
    },
    /// Decoding the image would take more memory than the budget allows
    /// (see [`crate::input::MemoryBudget`]); found from the header, before
    /// anything is allocated.
    #[error(
        "'{}' ({width}x{height}, {channels} channel(s)) needs {} to decode, above the {} memory limit for one image; raise it with {}=SIZE (e.g. {}=8G)",
        path.display(),
        crate::input::human_bytes(*needed),
        crate::input::human_bytes(*budget),
        crate::input::MemoryBudget::ENV,
        crate::input::MemoryBudget::ENV
    )]
    OverBudget {
        /// The file.
        path: PathBuf,
        /// Width in texels.
        width: usize,
        /// Height in texels.
        height: usize,
        /// Channels per texel.
        channels: usize,
        /// Bytes the decode needs (file, decoder buffer and table).
        needed: u64,
        /// Bytes allowed.
        budget: u64,
    },
    /// A texel buffer does not match its declared size.
    #[error("texel buffer has {found} values, expected {expected} ({width}x{height}x{channels})")]
    BufferSize {
        /// Values given.
        found: usize,
        /// Values needed.
        expected: usize,
        /// Width in texels.
        width: usize,
        /// Height in texels.
        height: usize,
        /// Channels per texel.
        channels: usize,
    },
    /// The channel count is not 1 to 4.
    #[error("{channels} channels per texel; allowed: 1 (grey), 2 (grey+alpha), 3 (RGB), 4 (RGBA)")]
    Channels {
        /// The count given.
        channels: usize,
    },
    /// An output table has another channel count than its input.
    #[error("output has {got} channels per texel; it must match the input's {expected}")]
    ChannelMismatch {
        /// The input's channel count.
        expected: usize,
        /// The output's channel count.
        got: usize,
    },
    /// An unknown name for a closed set of choices (filter, wrap mode).
    #[error("unknown {what} '{name}'; allowed: {allowed}")]
    UnknownName {
        /// What was being named (`filter`, `wrap mode`).
        what: &'static str,
        /// The name given.
        name: String,
        /// The allowed names.
        allowed: &'static str,
    },
    /// Encoding or writing an output image failed.
    #[error("cannot write '{}': {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}
