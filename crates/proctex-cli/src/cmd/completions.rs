//! `proctex completions SHELL`: a completion script generated from the
//! clap definitions (`clap_complete`), so it never drifts from the CLI.

use crate::error::CliError;

/// Arguments of `proctex completions`.
///
/// Install, e.g.: `proctex completions bash > ~/.local/share/bash-completion/completions/proctex`,
/// `proctex completions zsh > ~/.zfunc/_proctex`,
/// `proctex completions fish > ~/.config/fish/completions/proctex.fish`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The shell: bash, zsh, fish, elvish or powershell.
    pub shell: clap_complete::Shell,
}

/// Prints the script for `args.shell` to standard output.
pub fn run(args: Args, mut cli: clap::Command) -> Result<(), CliError> {
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, &mut cli, "proctex", &mut buf);
    crate::console::out(&String::from_utf8_lossy(&buf))
}
