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
    /// A scene could not be loaded or rendered; [`CliError::report`] prints
    /// a scene file's problem with the offending source.
    #[error(transparent)]
    Render(Box<proctex_render::RenderError>),
    /// Writing to standard output failed (a closed pipe ends the command
    /// quietly instead, see [`crate::console`]).
    #[error("cannot write to standard output: {0}")]
    Stdout(#[source] std::io::Error),
    /// A float output (EXR, NPY) would store a NaN or infinite value.
    #[error(
        "cannot write '{}': pixel ({x}, {y}) is {value}; EXR and NPY outputs must be finite \
         (a value overflowed, e.g. `mul` by a huge constant or `sin` of a huge argument); \
         no file was written. PNG clamps to [0, 1] and stores NaN as 0",
        path.display()
    )]
    NonFinite {
        /// The output path.
        path: PathBuf,
        /// Column of the first such pixel.
        x: usize,
        /// Row of the first such pixel (0 at the top).
        y: usize,
        /// `NaN`, `inf` or `-inf`.
        value: String,
    },
    /// Image encoding failed.
    #[error("cannot encode '{}': {message}", path.display())]
    Encode {
        /// The output path.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// An 8/16-bit map clipped more than 0.1 % of its pixels (an error
    /// under `--strict`, else printed as a warning).
    #[error(
        "output `{output}` ('{}'): {percent}% of the pixels lie outside [0, 1] (range {range}) \
         and are clipped in the PNG; remap them with --normalize or a `levels` node, or write \
         EXR or NPY (32-bit float)",
        path.display()
    )]
    Clipped {
        /// The output's name.
        output: String,
        /// Its file.
        path: PathBuf,
        /// The share of pixels clipped, in percent (one decimal).
        percent: String,
        /// The range of its values.
        range: String,
    },
}

impl CliError {
    /// What `main` prints for this error: a report with the source text
    /// for a problem in a scene or description file (the problem once,
    /// with its file, line and column), else `error: ` and
    /// [`CliError::chain_message`].
    pub fn report(&self, color: bool) -> String {
        use proctex_render::RenderError;
        let theme = if color {
            miette::GraphicalTheme::unicode()
        } else {
            miette::GraphicalTheme::unicode_nocolor()
        };
        match self {
            CliError::Graph(e) => {
                let mut s = e.report(color);
                // Problems in a built-in preset point into its source, which
                // is not a file the user has: say how to get one.
                if let Some(name) = e
                    .file
                    .strip_prefix("built-in preset `")
                    .and_then(|r| r.strip_suffix('`'))
                {
                    s.push_str(&format!(
                        "note: `{name}` is a built-in preset, not a file; \
                         `proctex show {name} > {name}.toml` writes its description to edit\n"
                    ));
                }
                s
            }
            CliError::Render(e) => match e.as_ref() {
                RenderError::Scene(d) => {
                    // The header is the one-line message (`error: FILE:LINE:COL:
                    // ...`), unwrapped; the cause's text is part of it.
                    let mut theme = theme;
                    theme.characters.error = "error:".into();
                    let mut s = String::new();
                    let ok = miette::GraphicalReportHandler::new_themed(theme)
                        .with_wrap_lines(false)
                        .without_cause_chain()
                        .render_report(&mut s, d.as_ref())
                        .is_ok();
                    if ok {
                        s.trim_start().to_owned()
                    } else {
                        format!("error: {d}\n")
                    }
                }
                RenderError::TextureGraph {
                    location,
                    key,
                    name,
                    source,
                } => format!(
                    "error: {location}: `{key}` = '{name}': the texture description has {} \
                     problem(s):\n{}",
                    source.problems.len().max(1),
                    source.report(color)
                ),
                _ => format!("error: {}\n", self.chain_message()),
            },
            _ => format!("error: {}\n", self.chain_message()),
        }
    }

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
