//! `proctex man [SUBCOMMAND]`: man pages (roff) generated from the clap
//! definitions (`clap_mangen`), so they never drift from `--help`:
//! `proctex man | man -l -` reads the main page, `proctex man bake -o
//! proctex-bake.1` writes a subcommand's page for installing.

use crate::error::CliError;
use crate::output::AtomicFile;
use std::path::PathBuf;

/// Arguments of `proctex man`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The page of this subcommand (`proctex-SUBCOMMAND(1)`); default: the
    /// main page, `proctex(1)`, which lists the subcommands.
    pub subcommand: Option<String>,
    /// Write the page to this file (e.g. proctex.1) instead of standard
    /// output.
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
}

/// The roff page of `cli`, or of its subcommand `sub`.
fn page(cli: clap::Command, sub: Option<&str>) -> Result<Vec<u8>, CliError> {
    let version = env!("CARGO_PKG_VERSION");
    let cmd = match sub {
        None => cli.version(version),
        Some(name) => {
            let names: Vec<String> = cli
                .get_subcommands()
                .map(|s| s.get_name().to_owned())
                .collect();
            let found = cli.find_subcommand(name).cloned();
            let Some(s) = found else {
                let hint =
                    proctex_graph::error::did_you_mean(name, names.iter().map(String::as_str))
                        .map(|s| format!(" (did you mean '{s}'?)"))
                        .unwrap_or_default();
                return Err(CliError::Invalid {
                    option: "SUBCOMMAND",
                    message: format!(
                        "unknown subcommand '{name}'{hint}; allowed: {}",
                        names.join(", ")
                    ),
                });
            };
            // clap names are `&'static str` (without its `string` feature);
            // one page per run, so leaking the name is harmless.
            let full: &'static str = Box::leak(format!("proctex-{name}").into_boxed_str());
            s.name(full)
                .bin_name(format!("proctex {name}"))
                .version(version)
        }
    };
    let mut buf = Vec::new();
    clap_mangen::Man::new(cmd)
        .render(&mut buf)
        .map_err(CliError::Stdout)?;
    Ok(buf)
}

/// Prints or writes a man page.
pub fn run(args: Args, cli: clap::Command) -> Result<(), CliError> {
    let bytes = page(cli, args.subcommand.as_deref())?;
    match args.out {
        None => crate::console::out(&String::from_utf8_lossy(&bytes)),
        Some(path) => AtomicFile::create(&path)?.commit_bytes(&bytes),
    }
}
