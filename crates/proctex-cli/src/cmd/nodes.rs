//! `proctex nodes`: the node types of the description format.

use crate::error::CliError;

/// Arguments of `proctex nodes`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Show only this node type.
    pub name: Option<String>,
    /// Print the Markdown reference (docs/nodes.md) instead.
    #[arg(long)]
    pub markdown: bool,
}

/// Prints the node reference.
pub fn run(args: Args) -> Result<(), CliError> {
    if args.markdown {
        return crate::console::out(&proctex_graph::node_docs::markdown());
    }
    match args.name {
        None => crate::console::out(&proctex_graph::node_docs::text()),
        Some(n) => match proctex_graph::registry::find(&n) {
            Some(spec) => crate::console::out(&proctex_graph::node_docs::text_one(spec)),
            None => {
                let hint = proctex_graph::error::did_you_mean(
                    &n,
                    proctex_graph::registry::all().iter().map(|s| s.name),
                )
                .map(|s| format!(" (did you mean '{s}'?)"))
                .unwrap_or_default();
                Err(CliError::Invalid {
                    option: "NAME",
                    message: format!("unknown node type '{n}'{hint}"),
                })
            }
        },
    }
}
