//! The `proctex` command: list, bake and compare procedural textures.
//!
//! Exit codes: 0 success, 2 bad input (unknown preset, bad size, unwritable
//! output, ...), with a one-line message on stderr. Output files are written
//! to a temporary file beside the target and renamed into place, so an
//! interrupted or failed run never leaves a truncated image.

mod cmd;
mod error;
mod output;
mod stream;
mod texture;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Procedural, solid and table textures.
#[derive(Parser, Debug)]
#[command(name = "proctex", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the built-in presets, one a line, with a one-line description.
    List(cmd::list::Args),
    /// Render a description file (FILE.toml) or a preset into an image file.
    Bake(cmd::bake::Args),
    /// Print every node type of the description format with its parameters.
    Nodes(cmd::nodes::Args),
    /// Print a preset's description file (TOML), ready to copy and edit.
    Show(cmd::show::Args),
    /// Bake the tangent-space normal map of a height output.
    Normalmap(cmd::normalmap::Args),
    /// Bake every preset into a folder with an index.html contact sheet.
    Gallery(cmd::gallery::Args),
    /// Magnify or minify an image with a chosen interpolation filter.
    Resample(cmd::resample::Args),
    /// Ray-trace a scene (TOML file or built-in scene) into an image file.
    Render(cmd::render::Args),
    /// Analyse presets' power spectra: sample, log spectrum, radial profile.
    Spectrum(cmd::spectrum::Args),
    /// Edit a description in the browser with a live preview (local web app).
    Serve(cmd::serve::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::List(a) => cmd::list::run(a),
        Command::Bake(a) => cmd::bake::run(a),
        Command::Nodes(a) => cmd::nodes::run(a),
        Command::Show(a) => cmd::show::run(a),
        Command::Normalmap(a) => cmd::normalmap::run(a),
        Command::Gallery(a) => cmd::gallery::run(a),
        Command::Resample(a) => cmd::resample::run(a),
        Command::Render(a) => cmd::render::run(a),
        Command::Spectrum(a) => cmd::spectrum::run(a),
        Command::Serve(a) => cmd::serve::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            use std::io::IsTerminal;
            eprint!("{}", e.report(std::io::stderr().is_terminal()));
            ExitCode::from(2)
        }
    }
}
