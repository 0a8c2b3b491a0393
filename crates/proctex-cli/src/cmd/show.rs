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
    let preset = proctex_presets::find(&args.name)?;
    match proctex_presets::source(preset.name) {
        Some(src) => {
            print!("{src}");
            Ok(())
        }
        None => Err(CliError::Invalid {
            option: "NAME",
            message: format!("preset '{}' has no description file yet", preset.name),
        }),
    }
}
