//! `proctex show`: print a preset's description file.

use crate::error::CliError;

/// Arguments of `proctex show`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Preset name (see `proctex list`).
    pub name: String,
}

/// Prints the preset's TOML.
pub fn run(args: Args) -> Result<(), CliError> {
    let (_, src) = crate::texture::preset_source(&args.name)?;
    crate::console::out(src)
}
