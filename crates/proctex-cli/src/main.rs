//! The `proctex` command: list, bake and compare procedural textures.
//!
//! Exit codes: 0 success (also when the reader of standard output closed
//! the pipe early, as in `proctex list | head -1`), 2 bad input (unknown
//! preset, bad size, unwritable output, a failed write to standard
//! output, ...), with a message on stderr; 130, 143 or 129 after SIGINT,
//! SIGTERM or SIGHUP. Output files are written to a temporary file beside
//! the target and renamed into place, so an interrupted or failed run never
//! leaves a truncated image, nor its temporary file.

mod anim;
mod cleanup;
mod cmd;
mod console;
mod engine;
mod error;
mod output;
mod set;
mod stream;
mod texture;
mod volume;

use clap::{CommandFactory, Parser, Subcommand};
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
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(cmd::completions::Args),
    /// Print (or write) the man page, generated from these definitions.
    Man(cmd::man::Args),
}

impl Command {
    /// Whether the graph's progress bars (reaction-diffusion, erosion)
    /// stay off: `-q/--quiet`, and always for `serve` (a server's
    /// concurrent compiles would draw over each other).
    fn quiet(&self) -> bool {
        match self {
            Command::Bake(a) => a.quiet,
            Command::Normalmap(a) => a.quiet,
            Command::Gallery(a) => a.quiet,
            Command::Render(a) => a.quiet,
            Command::Spectrum(a) => a.quiet,
            Command::Serve(_) => true,
            Command::List(_)
            | Command::Nodes(_)
            | Command::Show(_)
            | Command::Resample(_)
            | Command::Completions(_)
            | Command::Man(_) => false,
        }
    }
}

fn main() -> ExitCode {
    cleanup::install();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    proctex_graph::progress::set_shown(!cli.command.quiet());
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
        Command::Completions(a) => cmd::completions::run(a, Cli::command()),
        Command::Man(a) => cmd::man::run(a, Cli::command()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error::CliError::Stdout(e)) if console::is_closed_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            console::err_text(&e.report(console::color_stderr()));
            ExitCode::from(2)
        }
    }
}

/// Prints clap's help, version or usage error and picks the exit code:
/// help and version are 0 only if they were written (a closed pipe also
/// counts as written), a usage error is 2.
fn clap_exit(e: &clap::Error) -> ExitCode {
    use std::io::Write;
    let printed = e.print().and_then(|()| std::io::stdout().flush());
    if e.exit_code() != 0 {
        return ExitCode::from(2);
    }
    match printed {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if console::is_closed_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            console::note!("error: cannot write to standard output: {e}");
            ExitCode::from(2)
        }
    }
}
