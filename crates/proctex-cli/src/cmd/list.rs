//! `proctex list`: the built-in presets.

use crate::error::CliError;
use std::fmt::Write as _;

/// Arguments of `proctex list`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print only the names, one a line.
    #[arg(long)]
    names: bool,
}

/// Prints `name  summary` per preset.
pub fn run(args: Args) -> Result<(), CliError> {
    let presets = proctex_presets::all();
    let width = presets.iter().map(|p| p.name.len()).max().unwrap_or(0);
    let mut text = String::new();
    for p in presets {
        if args.names {
            let _ = writeln!(text, "{}", p.name);
        } else {
            let _ = writeln!(text, "{:width$}  {}", p.name, p.summary);
        }
    }
    crate::console::out(&text)
}
