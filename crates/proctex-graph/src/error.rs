//! Errors of the description format: every problem found in one pass, each
//! with its file, line, column and the offending span (rendered by miette).

use miette::{Diagnostic, NamedSource, SourceSpan};
use std::fmt;
use std::ops::Range;

/// What class of problem a [`Problem`] is (tests and tools match on it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file is not valid TOML.
    Syntax,
    /// `version` is missing or not a supported version.
    Version,
    /// A node's `type` names no node type.
    UnknownType,
    /// A key is not a parameter of the node (or of the file).
    UnknownKey,
    /// A value has the wrong TOML type, or a reference has the wrong value type.
    WrongType,
    /// A number is outside the parameter's range.
    OutOfRange,
    /// A required parameter is absent.
    MissingParam,
    /// A reference names no node.
    MissingReference,
    /// The references form a cycle.
    Cycle,
    /// The file declares no output, or `--output` names none.
    NoOutput,
    /// A node cannot be made periodic for `--tileable`.
    NotTileable,
    /// A library constructor rejected the node's parameters.
    Build,
    /// A `--set` override is malformed.
    Override,
}

/// Why a node's build function refused its arguments (see
/// [`crate::spec::BuildFn`]). The compiler turns it into a [`Problem`] at
/// the node: [`BuildError::NotTileable`] as [`ErrorKind::NotTileable`],
/// the others as [`ErrorKind::Build`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// A library constructor rejected the parameters; its error (a
    /// [`proctex::RangeError`] naming the parameter and range, a
    /// [`proctex::table::TableError`] naming the file, ...) is the source.
    #[error(transparent)]
    Library(Box<dyn std::error::Error + Send + Sync + 'static>),
    /// The node cannot be made periodic under `--tileable` (the reason).
    #[error("--tileable: {0}")]
    NotTileable(String),
    /// Any other refusal, named in words.
    #[error("{0}")]
    Invalid(String),
    /// The problem lies in the value of parameter `key` (the report points
    /// at that value rather than at the node).
    #[error("`{key}`: {source}")]
    At {
        /// The parameter.
        key: &'static str,
        /// What is wrong with it.
        source: Box<BuildError>,
    },
    /// A node this one reads failed and has been reported already.
    #[error("an input failed")]
    InputFailed,
}

impl BuildError {
    /// `self`, located at parameter `key`.
    #[must_use]
    pub fn at(self, key: &'static str) -> Self {
        BuildError::At {
            key,
            source: Box::new(self),
        }
    }
}

macro_rules! library_errors {
    ($($t:ty),*) => {$(
        impl From<$t> for BuildError {
            fn from(e: $t) -> Self {
                BuildError::Library(Box::new(e))
            }
        }
    )*};
}
library_errors!(
    proctex::RangeError,
    proctex::noise::NoiseError,
    proctex::pattern::PatternError,
    proctex::solid::SolidError,
    proctex::fractal::FractalError,
    proctex::fractal::escape::EscapeError,
    proctex::reaction::ReactionError,
    proctex::spectral::SpectralError,
    proctex::table::TableError,
    proctex::color::ramp::RampError
);

/// One problem in a description file.
#[derive(Debug, Clone, thiserror::Error, Diagnostic)]
#[error("{location}: {message}")]
pub struct Problem {
    /// The class of problem.
    pub kind: ErrorKind,
    /// `file:line:column` of the span start (1-based).
    pub location: String,
    /// What is wrong, naming the node and key.
    pub message: String,
    /// Byte span in the source.
    #[label("{label}")]
    pub span: SourceSpan,
    /// The label shown under the span.
    pub label: String,
    /// A suggestion ("did you mean ...?", the allowed range).
    #[help]
    pub help: Option<String>,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
}

/// Every problem found in a description file, with the file's text for
/// the report. `Display` gives a one-line summary; the miette report (or
/// [`GraphError::plain`]) lists every problem with its location.
#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("{file}: {} problem(s) found", problems.len())]
pub struct GraphError {
    /// The file name used in locations.
    pub file: String,
    #[source_code]
    src: NamedSource<String>,
    /// The problems, in source order.
    #[related]
    pub problems: Vec<Problem>,
}

impl GraphError {
    /// One line: the first problem and how many more there are.
    #[must_use]
    pub fn summary(&self) -> String {
        match self.problems.as_slice() {
            [] => format!("{}: invalid description", self.file),
            [p] => p.to_string(),
            [p, rest @ ..] => format!("{p} (and {} more problem(s))", rest.len()),
        }
    }

    /// Every problem on its own line, `file:line:col: message (help)`.
    #[must_use]
    pub fn plain(&self) -> String {
        let mut s = String::new();
        for p in &self.problems {
            s.push_str(&p.to_string());
            if let Some(h) = &p.help {
                s.push_str(" (");
                s.push_str(h);
                s.push(')');
            }
            s.push('\n');
        }
        s
    }

    /// The full miette report (no colours), as the CLI prints it.
    #[must_use]
    pub fn report(&self, color: bool) -> String {
        let handler = if color {
            miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode())
        } else {
            miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor())
        };
        let mut out = String::new();
        if handler.render_report(&mut out, self).is_err() {
            return self.plain();
        }
        out
    }

    /// Whether any problem is of `kind`.
    #[must_use]
    pub fn has(&self, kind: ErrorKind) -> bool {
        self.problems.iter().any(|p| p.kind == kind)
    }
}

/// Collects problems against one source text.
#[derive(Debug)]
pub(crate) struct Diags<'s> {
    pub file: String,
    pub src: &'s str,
    pub problems: Vec<Problem>,
}

impl<'s> Diags<'s> {
    pub fn new(file: &str, src: &'s str) -> Self {
        Diags {
            file: file.to_owned(),
            src,
            problems: Vec::new(),
        }
    }

    /// Records a problem at `span`.
    pub fn push(
        &mut self,
        kind: ErrorKind,
        span: Range<usize>,
        message: impl fmt::Display,
        label: impl fmt::Display,
        help: Option<String>,
    ) {
        let start = span.start.min(self.src.len());
        let end = span.end.clamp(start, self.src.len());
        let (line, column) = line_col(self.src, start);
        self.problems.push(Problem {
            kind,
            location: format!("{}:{line}:{column}", self.file),
            message: message.to_string(),
            span: (start, end - start).into(),
            label: label.to_string(),
            help,
            line,
            column,
        });
    }

    pub fn is_empty(&self) -> bool {
        self.problems.is_empty()
    }

    /// The collected problems as an error, sorted by position (stable).
    pub fn into_error(mut self) -> GraphError {
        self.problems.sort_by_key(|p| p.span.offset());
        GraphError {
            src: NamedSource::new(self.file.clone(), self.src.to_owned()),
            file: self.file,
            problems: self.problems,
        }
    }
}

/// 1-based line and column (in chars) of byte `offset`: an offset past the
/// end counts as the end, one inside a multi-byte character as that
/// character's start.
#[must_use]
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let mut off = offset.min(src.len());
    while !src.is_char_boundary(off) {
        off -= 1;
    }
    let before = &src[..off];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before, |i| &before[i + 1..])
        .chars()
        .count()
        + 1;
    (line, col)
}

/// The candidate closest to `name` by edit distance, if it is close enough
/// to be a plausible misspelling.
#[must_use]
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    candidates
        .into_iter()
        .map(|c| (levenshtein(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column() {
        let s = "ab\ncdé\nf";
        assert_eq!(line_col(s, 0), (1, 1));
        assert_eq!(line_col(s, 3), (2, 1));
        assert_eq!(line_col(s, 7), (2, 4));
        assert_eq!(line_col(s, 8), (3, 1));
        // Inside `é` (bytes 5..7): the character's start.
        assert_eq!(line_col(s, 6), (2, 3));
        assert_eq!(line_col(s, 100), (3, 2));
    }

    #[test]
    fn suggestions() {
        assert_eq!(did_you_mean("octavs", ["octaves", "gain"]), Some("octaves"));
        assert_eq!(did_you_mean("zzzzzz", ["octaves", "gain"]), None);
    }
}
