//! The CLI's error type: everything that can go wrong, each carrying what
//! the user needs to fix it.

use std::path::PathBuf;

/// A failed command. Every variant maps to exit code 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A preset lookup or build failed.
    #[error(transparent)]
    Preset(#[from] proctex_presets::PresetError),
    /// Loading, resampling or encoding a table texture failed.
    #[error(transparent)]
    Table(#[from] proctex::table::TableError),
    /// A command-line value is out of range or malformed.
    #[error("invalid value for {option}: {message}")]
    Invalid {
        /// The option (`--size`).
        option: &'static str,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// Writing an output file failed.
    #[error("cannot write '{}': {source}", path.display())]
    Write {
        /// The output path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A description file has problems (printed as a miette report).
    #[error(transparent)]
    Graph(Box<proctex_graph::GraphError>),
    /// Reading an input file failed.
    #[error("cannot read '{}': {source}", path.display())]
    Read {
        /// The input path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Image encoding failed.
    #[error("cannot encode '{}': {message}", path.display())]
    Encode {
        /// The output path.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}

impl CliError {
    /// The message with its cause chain on one line.
    pub fn chain_message(&self) -> String {
        use std::error::Error;
        let mut s = self.to_string();
        let mut src = self.source();
        // `transparent` and `{source}`-formatted variants already show their
        // source; only append causes that are not already in the text.
        while let Some(e) = src {
            let t = e.to_string();
            if !s.contains(&t) {
                s.push_str(": ");
                s.push_str(&t);
            }
            src = e.source();
        }
        s
    }
}
